"""Helpers of the HAL shader translator tests: assemble, run on HAL and on REF, compare bits."""

from __future__ import annotations

import numpy as np

from d3dx import D3DXAssembleShader
from pyd3d9.hal.shader_translate import translate
from pyd3d9.ref.shader_vm import run_quad, run_vertex
from pyd3d9.shader import ShaderConstants, decode_program

F = np.float32
NAN, INF = F(np.nan), F(np.inf)
#: values that exercise the §16 special cases: signed zeros, infinities, NaN, denormals,
#: halves (mova rounding), big and tiny magnitudes.
SPECIALS = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, 1e-45, -1e-45, 1e-39, 0.5, -0.5,
                     1.5, -1.5, 2.5, 1.0, -1.0, 3e38, -3e38, 1e-30, 127.9961, 200.0],
                    np.float32)


def program(text: str):
    """Assemble `text` with D3DXAssembleShader and decode it as the runtime does."""
    code, _ = D3DXAssembleShader(text, None, None, 0)
    kind = "vs" if text.lstrip().startswith("vs") else "ps"
    return decode_program(np.frombuffer(code.GetBufferPointer(), "<u4"), kind, "test")


def values(rng, shape, specials=0.2):
    """Random float32 in [-4, 4) with a fraction of SPECIALS mixed in."""
    v = rng.uniform(-4, 4, shape).astype(F)
    pick = rng.random_sample(shape) < specials
    v[pick] = rng.choice(SPECIALS, int(pick.sum()))
    return v


def bits(a):
    """float32 bit patterns (NaN, -0 and inf compare exactly)."""
    return np.asarray(a, F).view(np.uint32)


# -- a pure test sampler, in REF's scalar form and HAL's array form -------------------------

def ref_sample(stage, coord, ddx, ddy, bias, lod):
    """A sampler REF can call: one pixel's RGBA from coordinate, derivatives, bias, LOD."""
    r = coord[0] + (ddx[0] if ddx is not None else F(0)) + F(stage)
    g = coord[1] - (ddy[1] if ddy is not None else F(0))
    b = coord[2] * F(2) + bias
    a = lod if lod is not None else coord[3]
    return (F(r), F(g), F(b), F(a))


class ArraySampler:
    """The same sampler on arrays, counting its calls and lanes (HAL's callback form)."""

    def __init__(self):
        self.calls = []

    def __call__(self, stage, coords, ddx, ddy, bias, lod):
        self.calls.append((stage, len(coords)))
        r = coords[:, 0] + (ddx[:, 0] if ddx is not None else F(0)) + F(stage)
        g = coords[:, 1] - (ddy[:, 1] if ddy is not None else F(0))
        b = coords[:, 2] * F(2) + bias
        a = lod if lod is not None else coords[:, 3]
        return np.stack([r, g, b, a], axis=1).astype(F)


# -- running both devices ---------------------------------------------------------------------

def ref_vertices(p, inputs, constants, count):
    """REF's run_vertex for each vertex: (type, index) -> (count, 4), the union of keys."""
    runs = [run_vertex(p, {k: tuple(v[n]) for k, v in inputs.items()}, constants, ref_sample)
            for n in range(count)]
    keys = sorted({k for r in runs for k in r})
    return {k: np.array([r.get(k, (F(0),) * 4) for r in runs], F) for k in keys}


def ref_quads(p, inputs, constants, quads):
    """REF's run_quad for each quad: ((type, index) -> (Q, 4, 4), killed (Q, 4))."""
    runs = [run_quad(p, [{k: tuple(v[q, px]) for k, v in inputs.items()} for px in range(4)],
                     constants, ref_sample) for q in range(quads)]
    keys = sorted({k for r in runs for lane in r.outputs for k in lane})
    out = {k: np.array([[lane.get(k, (F(0),) * 4) for lane in r.outputs] for r in runs], F)
           for k in keys}
    return out, np.array([r.killed for r in runs], bool).reshape(quads, 4)


def assert_same(ref_out, hal_out):
    """Every output REF returns has HAL's bits; outputs only HAL returns are 0."""
    for key, a in ref_out.items():
        assert key in hal_out, f"HAL lacks output {key}"
        b = hal_out[key]
        for device, v in (("REF", a), ("HAL", b)):
            assert (bits(v)[np.isnan(v)] == 0x7FC00000).all(), \
                f"{device} output {key}: a NaN is not 0x7FC00000 (contract §16)"
        same = bits(a) == bits(b)
        assert same.all(), (f"output {key} differs at {np.argwhere(~same)[:5].tolist()}: "
                            f"REF {a[~same][:5]} HAL {b[~same][:5]}")
    for key in set(hal_out) - set(ref_out):
        assert not bits(hal_out[key]).any(), f"HAL output {key} is not 0"


def diff_vertices(text_or_program, inputs, constants=ShaderConstants(), count=None):
    """Run a vertex shader on REF and HAL and assert the same bits; HAL's outputs."""
    p = program(text_or_program) if isinstance(text_or_program, str) else text_or_program
    count = count if count is not None else len(next(iter(inputs.values())))
    hal = translate(p).run_vertices(inputs, constants, count, ArraySampler())
    assert_same(ref_vertices(p, inputs, constants, count), hal)
    return hal


def diff_quads(text_or_program, inputs, constants=ShaderConstants(), quads=None):
    """Run a pixel shader on REF and HAL, assert the same bits and kills; HAL's result."""
    p = program(text_or_program) if isinstance(text_or_program, str) else text_or_program
    quads = quads if quads is not None else len(next(iter(inputs.values())))
    hal, killed = translate(p).run_quads(inputs, constants, quads, ArraySampler())
    ref, ref_killed = ref_quads(p, inputs, constants, quads)
    assert_same(ref, hal)
    assert (killed == ref_killed).all(), (killed, ref_killed)
    return hal, killed


VS_HEAD = "vs_3_0\n" + "".join(f"dcl_texcoord{k} v{k}\n" for k in range(4)) + \
    "dcl_position o0\n" + "".join(f"dcl_texcoord{k} o{k + 1}\n" for k in range(3))
PS_HEAD = "ps_3_0\n" + "".join(f"dcl_texcoord{k} v{k}\n" for k in range(4))


def hal_vs(body, inputs=None, f=(), i=(), b=(), count=1, head=VS_HEAD):
    """HAL alone: a vs_3_0 body (v0-v3, o0-o3 declared) over `count` vertices."""
    p = program(head + body)
    ins = {(1, k): np.broadcast_to(np.asarray(v, F), (count, 4)) for k, v in
           (inputs or {}).items()}
    return translate(p).run_vertices(ins, ShaderConstants(f=f, i=i, b=b), count,
                                     ArraySampler())


def hal_o(outputs, index=1, vertex=0):
    """Output o# of vertex `vertex` as a tuple of Python floats."""
    return tuple(float(x) for x in outputs[(6, index)][vertex])
