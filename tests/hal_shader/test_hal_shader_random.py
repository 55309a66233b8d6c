"""Random valid SM3 programs (arithmetic, flow, predication, relative addressing) on HAL and
REF: the same bits for every vertex, every pixel and every kill."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hs_helpers import PS_HEAD, SPECIALS, VS_HEAD, diff_quads, diff_vertices, program, values
from pyd3d9.shader import ShaderConstants

COMPARE = ("gt", "lt", "ge", "le", "eq", "ne")
#: instructions of both kinds, and those only vertex shaders have.
COMPONENTWISE = ("add", "sub", "mul", "min", "max")
UNARY = ("mov", "frc", "abs")
SCALAR = ("rcp", "rsq", "exp", "log")
VS_ONLY = {"componentwise": ("slt", "sge"), "unary": ("sgn",), "scalar": ("expp", "logp"),
           "pair": ("dst",), "vector": ("lit",)}
XYZW = "xyzw"


@st.composite
def masks(draw):
    bits = draw(st.integers(1, 15))
    return "" if bits == 15 else "." + "".join(XYZW[c] for c in range(4) if bits >> c & 1)


@st.composite
def swizzles(draw):
    kind = draw(st.integers(0, 2))
    if kind == 0:
        return ""
    if kind == 1:
        return "." + draw(st.sampled_from(XYZW))
    return "." + "".join(draw(st.sampled_from(XYZW)) for _ in range(4))


class Shape:
    """What the program being drawn may use at this point."""

    def __init__(self, kind, loops=0, in_loop_al=False):
        self.kind, self.loops, self.al = kind, loops, in_loop_al


@st.composite
def register(draw, shape: Shape):
    pick = draw(st.integers(0, 9))
    if pick < 4:
        return f"r{pick}"
    if pick < 7:
        return f"v{draw(st.integers(0, 3))}"
    if shape.al and draw(st.booleans()):
        return f"c[aL + {draw(st.integers(0, 6))}]" if shape.kind == "vs" and \
            draw(st.booleans()) else "v[aL]"
    if shape.kind == "vs" and draw(st.integers(0, 3)) == 0:
        return f"c[a0.{draw(st.sampled_from(XYZW))} + {draw(st.integers(0, 14))}]"
    return f"c{draw(st.integers(0, 15))}"


@st.composite
def source(draw, shape: Shape, scalar=False):
    reg = draw(register(shape))
    swz = "." + draw(st.sampled_from(XYZW)) if scalar else draw(swizzles())
    mod = draw(st.integers(0, 3))
    text = reg + swz
    if mod == 1:
        return "-" + text
    if mod == 2:
        return reg + "_abs" + swz
    if mod == 3:
        return "-" + reg + "_abs" + swz
    return text


@st.composite
def arithmetic(draw, shape: Shape):
    dst = f"r{draw(st.integers(0, 3))}"
    sat = "_sat" if draw(st.integers(0, 5)) == 0 else ""
    pred = draw(st.sampled_from(("", "", "", "(p0) ", "(!p0) ", "(p0.y) ")))
    kind = draw(st.integers(0, 10 if shape.kind == "ps" else 8))
    src = lambda scalar=False: draw(source(shape, scalar))  # noqa: E731
    extra = VS_ONLY if shape.kind == "vs" else {}
    ops = lambda group, base: draw(st.sampled_from(base + extra.get(group, ())))  # noqa: E731
    if kind == 0:
        op, args = ops("componentwise", COMPONENTWISE), [src(), src()]
    elif kind == 1:
        op, args = ops("unary", UNARY), [src()]
    elif kind == 2:
        op, args = ops("scalar", SCALAR), [src(True)]
    elif kind == 3:
        op, args = draw(st.sampled_from(("mad", "lrp"))), [src(), src(), src()]
    elif kind == 4:
        op, args = ops("pair", ("dp3", "dp4")), [src(), src()]
    elif kind == 5:
        op, args = "pow", [src(True), src(True)]
    elif kind == 6:
        op = ops("vector", ("nrm", "crs", "sincos"))
        args = [src()] + ([src()] if op == "crs" else [])
        if op == "sincos":
            args = [src(True)]
        mask = {"crs": ".xyz", "sincos": draw(st.sampled_from((".x", ".y", ".xy"))),
                "nrm": ".xyz"}.get(op, draw(masks()))
        return f"{pred}{op}{sat} {dst}{mask}, {', '.join(args)}"
    elif kind == 7:
        return f"{pred}setp_{draw(st.sampled_from(COMPARE))} p0{draw(masks())}, {src()}, {src()}"
    elif kind == 8 and shape.kind == "vs":
        return f"mova a0{draw(masks())}, {src()}"
    elif kind == 8:
        op, args = draw(st.sampled_from(("dsx", "dsy"))), [src()]
    elif kind == 9:
        op, args = draw(st.sampled_from(("cmp", "dp2add"))), [src(), src(), src(True)]
    else:
        tex = draw(st.sampled_from(("texld", "texldp", "texldb", "texldl")))
        return f"{tex} {dst}{draw(masks())}, {src()}, s{draw(st.integers(0, 1))}"
    return f"{pred}{op}{sat} {dst}{draw(masks())}, {', '.join(args)}"


@st.composite
def block(draw, shape: Shape, depth: int):
    lines = []
    for _ in range(draw(st.integers(1, 5))):
        pick = draw(st.integers(0, 9)) if depth < 2 else 0
        if pick <= 4:
            lines.append(draw(arithmetic(shape)))
        elif pick == 5:
            cond = draw(st.sampled_from(("cmp", "b", "p")))
            if cond == "cmp":
                head = (f"if_{draw(st.sampled_from(COMPARE))} {draw(source(shape, True))}, "
                        f"{draw(source(shape, True))}")
            elif cond == "b":
                head = f"if b{draw(st.integers(0, 3))}"
            else:
                head = f"if {draw(st.sampled_from(('', '!')))}p0.{draw(st.sampled_from(XYZW))}"
            lines.append(head)
            lines += draw(block(shape, depth + 1))
            if draw(st.booleans()):
                lines.append("else")
                lines += draw(block(shape, depth + 1))
            lines.append("endif")
        elif pick == 6 and shape.loops < 2:
            is_loop = draw(st.booleans())
            lines.append(f"loop aL, i{draw(st.integers(0, 3))}" if is_loop
                         else f"rep i{draw(st.integers(0, 3))}")
            inner = Shape(shape.kind, shape.loops + 1, shape.al or is_loop)
            lines += draw(block(inner, depth + 1))
            lines.append("endloop" if is_loop else "endrep")
        elif pick == 7 and shape.loops:
            which = draw(st.integers(0, 2))
            if which == 0:
                lines += [f"if_{draw(st.sampled_from(COMPARE))} {draw(source(shape, True))}, "
                          f"{draw(source(shape, True))}", "break", "endif"]
            elif which == 1:
                lines.append(f"break_{draw(st.sampled_from(COMPARE))} "
                             f"{draw(source(shape, True))}, {draw(source(shape, True))}")
            else:
                lines.append(f"breakp {draw(st.sampled_from(('', '!')))}p0."
                             f"{draw(st.sampled_from(XYZW))}")
        elif pick == 8 and shape.kind == "ps":
            lines.append(f"texkill r{draw(st.integers(0, 3))}{draw(masks())}")
        else:
            lines.append(draw(arithmetic(shape)))
    return lines


@st.composite
def programs(draw, kind):
    shape = Shape(kind)
    init = [f"mov r{k}, v{k}" for k in range(4)]
    body = draw(block(shape, 0))
    if kind == "vs":
        return VS_HEAD + "\n".join(init + body + ["mov o1, r0", "mov o2, r1", "mov o3, r2"])
    return PS_HEAD + "dcl_2d s0\ndcl_2d s1\n" + "\n".join(init + body + ["mov oC0, r0",
                                                                           "mov oC1, r1"])


def _constants(seed):
    rng = np.random.RandomState(seed)
    f = [tuple(values(rng, 4, 0.15)) for _ in range(16)]
    ints = [(int(rng.randint(0, 5)), int(rng.randint(-2, 6)), int(rng.randint(-1, 3)), 0)
            for _ in range(4)]
    return ShaderConstants(f=f, i=ints, b=[bool(rng.randint(2)) for _ in range(4)])


def _inputs(seed, shape):
    rng = np.random.RandomState(seed)
    ins = {(1, k): values(rng, shape + (4,), 0.15) for k in range(4)}
    ins[(1, 3)][..., 0] = rng.randint(-2, 18, shape)         # whole numbers for mova
    return ins


@settings(max_examples=60)
@given(programs("vs"), st.integers(0, 2 ** 16))
def test_random_vertex_programs_match_ref(text, seed):
    out = diff_vertices(program(text), _inputs(seed, (8,)), _constants(seed))
    assert (6, 1) in out


@settings(max_examples=60)
@given(programs("ps"), st.integers(0, 2 ** 16))
def test_random_pixel_programs_match_ref(text, seed):
    out, _ = diff_quads(program(text), _inputs(seed, (3, 4)), _constants(seed))
    assert (8, 0) in out


def test_specials_cover_nan_inf_zero_and_denormals():
    bits = set(np.asarray(SPECIALS, np.float32).view(np.uint32).tolist())
    assert {0x7FC00000, 0x7F800000, 0xFF800000, 0x80000000, 0x00000001} <= bits
