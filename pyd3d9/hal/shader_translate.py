"""HAL's shader translator: a Program becomes one generated numpy function over a batch.

A program is translated once per (program bytes, kind, wanted outputs) — never per constant
set — into Python source whose statements call numpy on whole arrays, so the cost of a run
grows with the instruction count, not with the number of vertices or pixels. The rules
are contract §16, the same bits as REF's interpreter (``ref/shader_vm.py``):

- every register component is its own variable: an array over the lanes (vertices (N,), or
  quads × pixels (Q, 4)), or a numpy scalar while the value is the same in all lanes. A
  swizzle is then only a choice of variables, a write mask only which ones are assigned.
- flow control is masked vector code with §16's lockstep rules: a per-lane ``if`` narrows
  the active mask, ``break`` adds lanes to the innermost loop's broken mask, a loop repeats
  while its (uniform) count lasts and a lane is left in it, ``callnz`` on p0 enters with the
  lanes whose predicate is set. ``if b#``, ``callnz b#`` and loop counts come from
  constants and are plain Python control flow. Subroutines are inlined at their calls,
  which makes the call depth a translation-time number (a call with 4 open is skipped).
- an instruction assigns ``np.where(mask, new, old)`` only where the mask can be partial
  (inside divergent flow, or predicated); elsewhere it assigns the new value.
- only the destination components that reach a wanted output (or a condition, address,
  predicate or texkill) are computed (:mod:`.shader_liveness`).

Pixel shaders run in quads: `dsx`/`dsy` and texld's implicit derivatives are the pixel 1 /
pixel 2 minus pixel 0 differences of each quad, taken of all four pixels as they stand. The
sampler is a callback on arrays, `sample(stage, coords (K, 4), ddx, ddy, bias (K,), lod)`
→ (K, 4) float32, called with every lane of the batch in order (ddx = ddy = None for
texldl; lod None except for texldl), so a device hands its vectorized sampler to it.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidCallError
from ..shader.constants import ShaderConstants
from ..shader.program import Program
from ..shader.registers import (ADDR, ATTROUT, COLOROUT, CONST, CONSTBOOL, DEPTHOUT, INPUT,
                                LOOP, MISCTYPE, OUTPUT, PREDICATE, RASTOUT, TEMP, TEXCRDOUT,
                                TEXTURE, register_file)
from . import shader_ops
from .shader_liveness import MATRIX, SCALAR, live_components
from .shader_structure import Break, Call, If, Loop, Op, base_name, structure

__all__ = ["ShaderFunction", "translate", "MAX_LOOP_COUNT", "MAX_CALL_DEPTH"]

#: rep / loop counts are clamped to [0, MAX_LOOP_COUNT] (contract §16).
MAX_LOOP_COUNT = 255
#: a call made with this many calls open is skipped (contract §16).
MAX_CALL_DEPTH = 4
_COMPARE = {1: ">", 2: "==", 3: ">=", 4: "<", 5: "!=", 6: "<="}
_MODIFIERS = {0: "{}", 1: "(-{})", 11: "np.abs({})", 12: "(-np.abs({}))"}
_CACHE_SIZE = 256
#: lanes per call of the generated function: its arrays stay in the processor's cache.
_BATCH_LANES = 32768
#: every NaN of an output register (contract §16).
_QNAN = np.uint32(0x7FC00000).view(np.float32)


@dataclass(frozen=True)
class _Layout:
    """What the generated code is called with and returns."""
    inputs: tuple          # (type, index) the code reads, each bound from the caller's arrays
    outputs: tuple         # (type, index) it returns
    const_count: int


class ShaderFunction:
    """A translated program: call `run_vertices` (vs) or `run_quads` (ps).

    ``source`` is the generated Python, ``outputs`` the output registers computed.
    """

    def __init__(self, program: Program, outputs: tuple, source: str, layout: _Layout):
        self.program = program
        self.outputs = outputs
        self.source = source
        self._layout = layout
        namespace = {"np": np, "O": shader_ops, "Z": shader_ops.Z}
        exec(compile(source, f"<{program.profile} shader>", "exec"), namespace)
        self._fn = namespace["shader"]
        self._tables_for = None
        self._tables = None

    def _constant_tables(self, constants: ShaderConstants):
        """The float table (count + 1 rows, the last one 0), ints and bools, defs applied."""
        if constants is self._tables_for:
            return self._tables
        p, count = self.program, self._layout.const_count
        table = np.zeros((count + 1, 4), np.float32)
        given = constants.f[:count]
        if given:
            table[:len(given)] = np.array(given, np.float32)
        for k, values in p.float_defs:
            table[k] = np.array(values, np.float32)
        ints = [tuple(v) for v in constants.i[:16]] + [(0, 0, 0, 0)] * (16 - min(16, len(
            constants.i)))
        for k, values in p.int_defs:
            ints[k] = tuple(int(x) for x in values)
        bools = [bool(v) for v in constants.b[:16]] + [False] * (16 - min(16, len(constants.b)))
        for k, value in p.bool_defs:
            bools[k] = bool(value)
        self._tables_for, self._tables = constants, (table, ints, bools)
        return self._tables

    def _run(self, inputs, constants, sample, shape, planar):
        """Run over `shape` lanes in batches of whole quads / vertices that stay in cache.
        Arrays are lane-major (shape + (4,)) or, `planar`, component-major ((4,) + shape)."""
        tables = self._constant_tables(constants)
        full = (4,) + shape if planar else shape + (4,)
        arrays = {}
        for key in self._layout.inputs:
            value = inputs.get(key)
            if value is not None:
                value = np.asarray(value, np.float32)
                if value.shape != full:
                    raise InvalidCallError(f"{self.program.profile}: input "
                                           f"{self.program.register(*key)} has shape "
                                           f"{value.shape}, expected {full}")
                arrays[key] = value
        out = {key: np.empty(full, np.float32) for key in self._layout.outputs}
        killed = np.zeros(shape, bool)
        step = max(1, _BATCH_LANES // int(np.prod(shape[1:], dtype=int)))
        for start in range(0, shape[0], step):
            rows = slice(start, min(start + step, shape[0]))
            part = (rows.stop - rows.start,) + shape[1:]
            if planar:
                bound = {key: [a[c, rows] for c in range(4)] for key, a in arrays.items()}
            else:
                bound = {key: [np.ascontiguousarray(a[rows, ..., c]) for c in range(4)]
                         for key, a in arrays.items()}
            with np.errstate(all="ignore"):
                regs, kill = self._fn(bound, *tables, sample, part)
            for key, comps in regs.items():
                for c in range(4):
                    if planar:
                        out[key][c, rows] = comps[c]
                    else:
                        out[key][rows, ..., c] = comps[c]
            killed[rows] = kill
        for a in out.values():
            nan = np.isnan(a)
            if nan.any():
                a[nan] = _QNAN
        return out, killed

    def run_vertices(self, inputs: dict, constants: ShaderConstants, count: int,
                     sample=None, planar: bool = False) -> dict:
        """Run a vertex shader over `count` vertices.

        `inputs` maps (type, index) (v# is (1, k)) to (count, 4) float32 arrays; a missing
        input reads 0. Returns (type, index) -> (count, 4) float32 for the translated outputs
        the program writes. `sample` serves vs_3_0's texldl (see the module docstring).
        `planar`: inputs and outputs are component-major, (4, count).
        """
        if self.program.kind != "vs":
            raise InvalidCallError(f"run_vertices: {self.program.profile} is not a vertex "
                                   "shader")
        return self._run(inputs, constants, sample, (int(count),), planar)[0]

    def run_quads(self, inputs: dict, constants: ShaderConstants, quads: int, sample=None,
                  planar: bool = False):
        """Run a pixel shader over `quads` 2×2 quads in lockstep.

        `inputs` maps (type, index) — v# (1, k), t# (3, k), vPos (17, 0), vFace (17, 1) — to
        (quads, 4, 4) float32 arrays: quad, pixel in the order (qx, qy), (qx+1, qy),
        (qx, qy+1), (qx+1, qy+1), component. Returns (outputs, killed): (type, index) ->
        (quads, 4, 4) float32, and the (quads, 4) texkill mask. `planar`: inputs and
        outputs are component-major, (4, quads, 4) (no interleaving copies).
        """
        if self.program.kind != "ps":
            raise InvalidCallError(f"run_quads: {self.program.profile} is not a pixel shader")
        return self._run(inputs, constants, sample, (int(quads), 4), planar)


_cache: OrderedDict = OrderedDict()


def output_types(program: Program) -> frozenset:
    """The register types that are outputs of this program's kind and version."""
    if program.kind == "ps":
        return frozenset((COLOROUT, DEPTHOUT))
    if program.version >= (3, 0):
        return frozenset((OUTPUT,))
    return frozenset((RASTOUT, ATTROUT, TEXCRDOUT))


def translate(program: Program, outputs=None) -> ShaderFunction:
    """The translated function of `program` computing the output registers `outputs`
    (an iterable of (type, index); None: every output the program writes). Cached."""
    types = output_types(program)
    if outputs is None:
        wanted = _writable(program, types)
    else:
        wanted = frozenset(outputs) & _writable(program, types)
    key = (program.kind, program.tokens, wanted)
    fn = _cache.get(key)
    if fn is not None:
        _cache.move_to_end(key)
        return fn
    if program.version < (2, 0):
        raise InvalidCallError(f"{program.profile}: HAL translates shader model 2.0 and "
                               "later programs only")
    source, layout = _Generator(program, wanted).generate()
    fn = ShaderFunction(program, tuple(sorted(wanted)), source, layout)
    _cache[key] = fn
    if len(_cache) > _CACHE_SIZE:
        _cache.popitem(last=False)
    return fn


def _relative_types(program: Program) -> frozenset:
    return frozenset(ins.dst.type for ins in program.instructions
                     if ins.dst is not None and ins.dst.relative is not None)


def _writable(program: Program, types) -> frozenset:
    """Output registers the program can write (a relatively written file: all of it)."""
    keys = {k for k in program.writes if k[0] in types}
    files = register_file(program.kind, program.version)
    for t in _relative_types(program) & types:
        keys |= {(t, i) for i in range(files[t].count)}
    return frozenset(keys)


class _Generator:
    """Writes the source of one program's function."""

    def __init__(self, program: Program, wanted: frozenset):
        self.p = program
        self.files = register_file(program.kind, program.version)
        self.wanted = wanted
        self.tree = structure(program)
        self.relative_out = _relative_types(program)
        self.listed_inputs = frozenset(
            s.type for ins in program.instructions for s in ins.srcs
            if s.relative is not None and s.type != CONST)
        self.live = live_components(self.tree, wanted, self.relative_out)
        self.lines = []
        self.indent = 1
        self.serial = 0
        self.consts = set()        # (index, component) read directly
        self.inputs = set()        # (type, index) read
        self.registers = set()     # variable names of computed registers

    # -- output ---------------------------------------------------------------------------

    def emit(self, line: str):
        self.lines.append("    " * self.indent + line)

    def fresh(self, prefix: str) -> str:
        self.serial += 1
        return f"{prefix}{self.serial}"

    def generate(self):
        self.block(self.tree.main, _Context(None, None, 0))
        code = self.lines
        head = ["def shader(IN, CT, IC, BC, SAMPLE, SHAPE):", "    aL = 0",
                "    KILL = np.False_"]
        for index, c in sorted(self.consts):
            head.append(f"    K{index}_{c} = CT[{index}, {c}]")
        for t in sorted(self.listed_inputs):
            count = self.files[t].count
            head.append(f"    L{t} = [IN.get(({t}, k), [Z, Z, Z, Z]) for k in range({count})]")
            self.inputs |= {(t, k) for k in range(count)}
        for t, i in sorted(k for k in self.inputs if k[0] not in self.listed_inputs):
            head.append(f"    _v = IN.get(({t}, {i}), [Z, Z, Z, Z])")
            head.append("    " + ", ".join(f"V{t}_{i}_{c}" for c in range(4)) + " = _v")
        for t in sorted(self.relative_out):
            head.append(f"    L{t} = [[Z, Z, Z, Z] for _ in range({self.files[t].count})]")
        outs = []
        for t, i in sorted(self.wanted):
            comps = [f"L{t}[{i}][{c}]" if t in self.relative_out else self.reg_name(t, i, c)
                     for c in range(4)]
            outs.append(f"({t}, {i}): [{', '.join(comps)}]")
            if t not in self.relative_out:
                self.registers.update(comps)
        for name in sorted(self.registers):
            init = {"A": "np.int64(0)", "P": "np.False_"}.get(name[0], "Z")
            head.append(f"    {name} = {init}")
        tail = ["    return {" + ", ".join(outs) + "}, KILL"]
        source = "\n".join(head + code + tail) + "\n"
        layout = _Layout(tuple(sorted(self.inputs)), tuple(sorted(self.wanted)),
                         self.files[CONST].count)
        return source, layout

    # -- registers ------------------------------------------------------------------------

    def reg_name(self, t: int, i: int, c: int) -> str:
        if t == ADDR and self.p.kind == "vs":
            return f"A{c}"
        if t == PREDICATE:
            return f"P{c}"
        return f"R{t}_{i}_{c}"

    def _is_input(self, t: int) -> bool:
        return t in (INPUT, MISCTYPE) or (t == TEXTURE and self.p.kind == "ps")

    def read_register(self, t: int, i: int, c: int) -> str:
        """The expression of one component of a register read without relative address."""
        if t == CONST:
            self.consts.add((i, c))
            return f"K{i}_{c}"
        if self._is_input(t):
            if not 0 <= i < self.files[t].count:
                return "Z"
            if t in self.listed_inputs:
                return f"L{t}[{i}][{c}]"
            self.inputs.add((t, i))
            return f"V{t}_{i}_{c}"
        if t in (TEMP, PREDICATE) or (t == ADDR and self.p.kind == "vs"):
            name = self.reg_name(t, i, c)
            self.registers.add(name)
            return name
        raise InvalidCallError(f"{self.p.profile}: {self.p.register(t, i)} cannot be read here")

    def offset(self, relative) -> str:
        if relative.type == LOOP:
            return "aL"
        self.registers.add(f"A{relative.component}")
        return f"A{relative.component}"

    # -- blocks ---------------------------------------------------------------------------

    def block(self, nodes, ctx: "_Context") -> "_Context":
        for node in nodes:
            if isinstance(node, Op):
                self.op(node, ctx)
            elif isinstance(node, If):
                ctx = self.if_(node, ctx)
            elif isinstance(node, Loop):
                self.loop(node, ctx)
            elif isinstance(node, Break):
                ctx = self.break_(node, ctx)
            elif isinstance(node, Call):
                self.call(node, ctx)
        return ctx

    def body(self, nodes, ctx):
        """A nested Python block (never empty)."""
        self.indent += 1
        start = len(self.lines)
        self.block(nodes, ctx)
        if len(self.lines) == start:
            self.emit("pass")
        self.indent -= 1

    def condition(self, ins) -> str:
        """The per-lane condition of ifc / breakc / if p0 / breakp / callnz p0."""
        name = base_name(ins)
        if name in ("ifc", "breakc"):
            src = _Sources(self, ins)
            return f"({src.get(0, 0, 0)} {_COMPARE[ins.control]} {src.get(1, 0, 0)})"
        param = ins.srcs[-1]
        p = self.read_register(PREDICATE, 0, param.swizzle[0])
        return f"(~{p})" if param.modifier == 13 else p

    def _uniform(self, ins):
        """The b# index of a condition on a boolean constant, or None."""
        param = ins.srcs[-1] if ins.srcs else None
        return param.index if param is not None and param.type == CONSTBOOL else None

    def _after_block(self, saved, ctx):
        """The mask after an if/else block: the saved one less the innermost loop's breaks."""
        if ctx.broken is None:
            return ctx.with_active(saved)
        m = self.fresh("m")
        self.emit(f"{m} = {saved} & ~{ctx.broken}")
        return ctx.with_active(m)

    def if_(self, node: If, ctx):
        act = ctx.active
        b = self._uniform(node.ins)
        if b is not None:
            self.emit(f"if BC[{b}]:")
            self.body(node.then, ctx)
            if node.other is not None:
                self.emit("else:")
                self.body(node.other, ctx)
            return self._after_block(act, ctx) if ctx.broken else ctx
        cond = self.fresh("c")
        self.emit(f"{cond} = {self.condition(node.ins)}")
        m = self.fresh("m")
        self.emit(f"{m} = {cond}" if act is None else f"{m} = {act} & {cond}")
        self.block(node.then, ctx.with_active(m))
        if node.other is not None:
            e = self.fresh("m")
            expr = f"~{cond}" if act is None else f"{act} & ~{cond}"
            if ctx.broken is not None:
                expr += f" & ~{ctx.broken}"
            self.emit(f"{e} = {expr}")
            self.block(node.other, ctx.with_active(e))
        return self._after_block(act, ctx) if ctx.broken else ctx

    def loop(self, node: Loop, ctx):
        ins = node.ins
        is_loop = base_name(ins) == "loop"
        k = ins.srcs[-1].index
        n = self.fresh("n")
        self.emit(f"{n} = min(max(IC[{k}][0], 0), {MAX_LOOP_COUNT})")
        guard = f"{n} > 0" if ctx.active is None else f"{n} > 0 and {ctx.active}.any()"
        self.emit(f"if {guard}:")
        self.indent += 1
        if is_loop:
            saved_al, step = self.fresh("al"), self.fresh("st")
            self.emit(f"{saved_al}, {step}, aL = aL, IC[{k}][2], IC[{k}][1]")
        breaks = _has_break(node.body, self.tree, ctx.depth)
        if breaks:
            brk, m = self.fresh("brk"), self.fresh("m")
            self.emit(f"{brk} = np.zeros(SHAPE, bool)")
            self.emit(f"{m} = " + ("np.ones(SHAPE, bool)" if ctx.active is None
                                   else f"{ctx.active}"))
            inner = _Context(m, brk, ctx.depth)
        else:
            inner = _Context(ctx.active, None, ctx.depth)
        self.emit(f"for _ in range({n}):")
        self.indent += 1
        start = len(self.lines)
        end = self.block(node.body, inner)
        if len(self.lines) == start:
            self.emit("pass")
        if breaks and end.active != m:
            self.emit(f"{m} = {end.active}")
        if is_loop:
            self.emit(f"aL += {step}")
        if breaks:
            self.emit(f"if not {m}.any():")
            self.emit("    break")
        self.indent -= 1
        if is_loop:
            self.emit(f"aL = {saved_al}")
        self.indent -= 1

    def break_(self, node: Break, ctx):
        if ctx.broken is None:
            raise InvalidCallError(f"{self.p.profile}: {node.ins.name} outside a loop")
        name = base_name(node.ins)
        hit = ctx.active
        if name != "break":
            hit = f"{ctx.active} & {self.condition(node.ins)}"
        self.emit(f"{ctx.broken} = {ctx.broken} | {hit}")
        m = self.fresh("m")
        self.emit(f"{m} = {ctx.active} & ~{ctx.broken}")
        return ctx.with_active(m)

    def call(self, node: Call, ctx):
        if ctx.depth >= MAX_CALL_DEPTH:
            return
        ins = node.ins
        body = self.tree.subroutines[ins.srcs[0].index]
        inner = _Context(ctx.active, ctx.broken, ctx.depth + 1)
        if base_name(ins) == "call":
            if ctx.active is None:
                self.block(body, inner)
                return
            self.emit(f"if {ctx.active}.any():")
        else:
            b = self._uniform(ins)
            if b is not None:
                self.emit(f"if BC[{b}]" + ("" if ctx.active is None
                                            else f" and {ctx.active}.any()") + ":")
            else:
                e = self.fresh("m")
                cond = self.condition(ins)
                self.emit(f"{e} = {cond}" if ctx.active is None
                          else f"{e} = {ctx.active} & {cond}")
                self.emit(f"if {e}.any():")
                inner = _Context(e, ctx.broken, ctx.depth + 1)
        self.body(body, inner)

    # -- instructions ---------------------------------------------------------------------

    def op(self, node: Op, ctx):
        ins = node.ins
        name = base_name(ins)
        comps = self.live.get(node.pc)
        if not comps:
            return
        if name == "texkill":
            self.texkill(ins, comps, ctx)
            return
        src = _Sources(self, ins)
        values = self.compute(name, ins, src, comps, ctx)
        for k in comps:
            self.emit(f"_d{k} = {values[k]}")
        for k in comps:
            self.write(ins, k, f"_d{k}", ctx)

    def compute(self, name, ins, src, comps, ctx) -> dict:
        """Expressions of the result components `comps` (sources emitted as temporaries)."""
        g = src.get
        n = len(ins.srcs)
        binary = {"add": "{} + {}", "sub": "{} - {}", "mul": "{} * {}", "min": "O.vmin({}, {})",
                  "max": "O.vmax({}, {})", "slt": "O.slt({}, {})", "sge": "O.sge({}, {})"}
        if name in binary:
            return {k: binary[name].format(g(0, 0, k), g(1, 0, k)) for k in comps}
        if name == "mov":
            return {k: g(0, 0, k) for k in comps}
        if name == "mad":
            return {k: f"{g(0, 0, k)} * {g(1, 0, k)} + {g(2, 0, k)}" for k in comps}
        if name == "lrp":
            return {k: f"{g(0, 0, k)} * ({g(1, 0, k)} - {g(2, 0, k)}) + {g(2, 0, k)}"
                    for k in comps}
        if name == "cmp":
            return {k: f"O.cmp({g(0, 0, k)}, {g(1, 0, k)}, {g(2, 0, k)})" for k in comps}
        if name in ("sgn", "abs", "frc"):
            fn = {"sgn": "O.sgn", "abs": "np.abs", "frc": "O.frc"}[name]
            return {k: f"{fn}({g(0, 0, k)})" for k in comps}
        if name in ("dsx", "dsy"):
            return {k: f"O.{name}({g(0, 0, k)})" for k in comps}
        if name in ("dp3", "dp4", "dp2add"):
            terms = {"dp3": 3, "dp4": 4, "dp2add": 2}[name]
            expr = " + ".join(f"{g(0, 0, c)} * {g(1, 0, c)}" for c in range(terms))
            if name == "dp2add":
                expr += f" + {g(2, 0, 0)}"
            return self._replicate(expr, comps)
        if name in SCALAR:
            fn = {"rcp": "O.rcp", "rsq": "O.rsq", "exp": "O.exp2", "expp": "O.exp2",
                  "log": "O.log2", "logp": "O.log2", "pow": "O.power"}[name]
            args = ", ".join(g(j, 0, 0) for j in range(n))
            return self._replicate(f"{fn}({args})", comps)
        if name in MATRIX:
            size, rows = MATRIX[name]
            return {k: (" + ".join(f"{g(0, 0, c)} * {g(1, k, c)}" for c in range(size))
                        if k < rows else "Z") for k in comps}
        if name == "crs":
            pairs = {0: (1, 2), 1: (2, 0), 2: (0, 1)}
            return {k: (f"{g(0, 0, pairs[k][0])} * {g(1, 0, pairs[k][1])} - "
                        f"{g(0, 0, pairs[k][1])} * {g(1, 0, pairs[k][0])}" if k < 3 else "Z")
                    for k in comps}
        if name == "nrm":
            f = self.fresh("_f")
            dot = " + ".join(f"{g(0, 0, c)} * {g(0, 0, c)}" for c in range(3))
            self.emit(f"{f} = O.rsq({dot})")
            return {k: f"{g(0, 0, k)} * {f}" for k in comps}
        if name == "sincos":
            x = g(0, 0, 0)
            return {k: {0: f"O.cos({x})", 1: f"O.sin({x})"}.get(k, "Z") for k in comps}
        if name == "lit":
            lit = self.fresh("_lit")
            self.emit(f"{lit} = O.lit({g(0, 0, 0)}, {g(0, 0, 1)}, {g(0, 0, 3)})")
            return {k: f"{lit}[{k}]" for k in comps}
        if name == "dst":
            return {k: {0: "O.ONE", 1: f"{g(0, 0, 1)} * {g(1, 0, 1)}", 2: g(0, 0, 2),
                        3: g(1, 0, 3)}[k] for k in comps}
        if name == "mova":
            return {k: f"O.mova({g(0, 0, k)})" for k in comps}
        if name == "setp":
            return {k: f"({g(0, 0, k)} {_COMPARE[ins.control]} {g(1, 0, k)})" for k in comps}
        if name in ("texld", "texldl", "texldd"):
            return self.texture(name, ins, src, comps, ctx)
        raise InvalidCallError(f"{self.p.profile}: {ins.name} is not translated by HAL")

    def _replicate(self, expr, comps):
        t = self.fresh("_r")
        self.emit(f"{t} = {expr}")
        return {k: t for k in comps}

    def texture(self, name, ins, src, comps, ctx) -> dict:
        g = src.get
        coord = [g(0, 0, c) for c in range(4)]
        if ins.name == "texldp":
            projected = []
            for c in range(3):
                t = self.fresh("_p")
                self.emit(f"{t} = {coord[c]} / {coord[3]}")
                projected.append(t)
            coord = projected + [coord[3]]
        ddx = ddy = "None"
        if name == "texldd":
            ddx = "(" + ", ".join(g(2, 0, c) for c in range(4)) + ")"
            ddy = "(" + ", ".join(g(3, 0, c) for c in range(4)) + ")"
        elif name == "texld":
            ddx = "(" + ", ".join(f"O.dsx({c})" for c in coord) + ")"
            ddy = "(" + ", ".join(f"O.dsy({c})" for c in coord) + ")"
        bias = coord[3] if ins.name == "texldb" else "None"
        lod = coord[3] if name == "texldl" else "None"
        sampler = ins.srcs[1]
        rgba = self.fresh("_tex")
        self.emit(f"{rgba} = O.sample_lanes(SAMPLE, {sampler.index}, {ctx.active}, SHAPE, "
                  f"({', '.join(coord)}), {ddx}, {ddy}, {bias}, {lod})")
        return {k: f"{rgba}[{sampler.swizzle[k]}]" for k in comps}

    def _mask(self, ins, k, ctx):
        """The lanes a write of component k changes: active mask and predicate, or None."""
        parts = [] if ctx.active is None else [ctx.active]
        if ins.predicate is not None:
            p = self.read_register(PREDICATE, 0, ins.predicate.swizzle[k])
            parts.append(f"(~{p})" if ins.predicate.modifier == 13 else p)
        return " & ".join(parts) if parts else None

    def write(self, ins, k, value, ctx):
        dst = ins.dst
        if dst.saturate:
            value = f"O.sat({value})"
        mask = self._mask(ins, k, ctx)
        if dst.relative is not None:
            index = f"{self.offset(dst.relative)} + {dst.index}"
            self.emit(f"O.list_scatter(L{dst.type}, {index}, {k}, {value}, {mask})")
            return
        if not 0 <= dst.index < self.files[dst.type].count:
            return
        if dst.type in self.relative_out:
            target = f"L{dst.type}[{dst.index}][{k}]"
        else:
            target = self.reg_name(dst.type, dst.index, k)
            self.registers.add(target)
        self.emit(f"{target} = {value}" if mask is None
                  else f"{target} = np.where({mask}, {value}, {target})")

    def texkill(self, ins, comps, ctx):
        dst = ins.dst
        tests = []
        for c in comps:
            v = self.read_register(dst.type, dst.index, c)
            test = f"({v} < Z)"
            if ins.predicate is not None:
                p = self.read_register(PREDICATE, 0, ins.predicate.swizzle[c])
                test += f" & (~{p})" if ins.predicate.modifier == 13 else f" & {p}"
            tests.append(f"({test})")
        hit = " | ".join(tests)
        if ctx.active is not None:
            hit = f"{ctx.active} & ({hit})"
        self.emit(f"KILL = KILL | {hit}")


@dataclass(frozen=True)
class _Context:
    """Where code is being generated: the active-mask variable (None: every lane), the
    innermost loop's broken-mask variable (None: no loop, or one without break) and the
    number of open calls."""
    active: str | None
    broken: str | None
    depth: int

    def with_active(self, active):
        return _Context(active, self.broken, self.depth)


class _Sources:
    """One instruction's source components, each emitted once as a temporary."""

    def __init__(self, gen: _Generator, ins):
        self.gen = gen
        self.ins = ins
        self.names = {}
        self.gathers = {}

    def get(self, j: int, row: int, k: int) -> str:
        key = (j, row, k)
        name = self.names.get(key)
        if name is not None:
            return name
        param = self.ins.srcs[j]
        if param.modifier not in _MODIFIERS:
            raise InvalidCallError(f"{self.gen.p.profile}: source modifier {param.modifier} "
                                   "is not translated by HAL")
        comp = param.swizzle[k]
        if param.relative is None:
            value = self.gen.read_register(param.type, param.index + row, comp)
        else:
            value = f"{self._gather(param, row)}[..., {comp}]" if param.type == CONST \
                else f"{self._gather(param, row)}[{comp}]"
        value = _MODIFIERS[param.modifier].format(value)
        if param.modifier == 0 and param.relative is None:
            self.names[key] = value
            return value
        name = f"_s{j}_{row}_{k}"
        self.gen.emit(f"{name} = {value}")
        self.names[key] = name
        return name

    def _gather(self, param, row):
        key = (param.type, param.index + row, param.relative)
        name = self.gathers.get(key)
        if name is not None:
            return name
        gen = self.gen
        index = f"{gen.offset(param.relative)} + {param.index + row}"
        name = gen.fresh("_g")
        if param.type == CONST:
            gen.emit(f"{name} = O.const_gather(CT, {index}, {gen.files[CONST].count})")
        else:
            gen.inputs |= {(param.type, k) for k in range(gen.files[param.type].count)}
            gen.emit(f"{name} = O.list_gather(L{param.type}, {index})")
        self.gathers[key] = name
        return name


def _has_break(nodes, tree, depth) -> bool:
    """Whether a loop body breaks (its own breaks, also those in subroutines it calls)."""
    for node in nodes:
        if isinstance(node, Break):
            return True
        if isinstance(node, If):
            if _has_break(node.then, tree, depth) or _has_break(node.other or (), tree, depth):
                return True
        elif isinstance(node, Call) and depth < MAX_CALL_DEPTH:
            if _has_break(tree.subroutines[node.ins.srcs[0].index], tree, depth + 1):
                return True
    return False
