"""REF's shader interpreter: one decoded Program, run one invocation (or one 2×2 quad) at a time.

``run_vertex`` runs a vertex shader for one vertex; ``run_quad`` runs a pixel shader for
the four pixels of a quad in lockstep, because ``dsx``/``dsy`` and the implicit derivatives
of ``texld`` are differences between the pixels of the quad (contract §10). The rules —
precision of each instruction, register defaults, out-of-range relative reads, loop
limits, what inactive pixels contribute to derivatives — are the contract's §16; the
per-instruction arithmetic is :mod:`.shader_ops`.

Lockstep execution keeps one register file per pixel ("lane") and an active mask:
``if``/``else``, ``break`` and predicated ``callnz`` switch lanes off and on, loops run until
their count is exhausted or no lane is left in them, and an instruction changes only the
active lanes. Derivative instructions read their source in all four lanes as the registers
stand, active or not, as SIMD hardware does.

Only SM2+ programs (vs_2_0, vs_2_x, vs_3_0, ps_2_0, ps_2_x, ps_3_0) are interpreted.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidCallError
from ..shader.opcodes import OPCODES
from ..shader.constants import ShaderConstants
from ..shader.program import Program
from ..shader.registers import (ATTROUT, COLOROUT, CONST, CONSTBOOL, DEPTHOUT, INPUT,
                                LOOP, MISCTYPE, OUTPUT, PREDICATE, RASTOUT, TEMP, TEXCRDOUT,
                                TEXTURE, register_file)
from .arith import sat
from .shader_ops import F, VECTOR_OPS, ZERO4, compare, dot, source_modifier

__all__ = ["QuadResult", "run_vertex", "run_quad", "MAX_LOOP_COUNT",
           "MAX_CALL_DEPTH"]

#: The iteration count of rep and loop is clamped to [0, MAX_LOOP_COUNT] (asm reference).
MAX_LOOP_COUNT = 255
#: A call made at this many nested calls already open is skipped (the SM3 nesting limit).
MAX_CALL_DEPTH = 4
#: a0 after mova of NaN, inf or a value beyond int32: outside every register file.
_FAR = 1 << 31
_QNAN = np.uint32(0x7FC00000).view(np.float32)

_SETUP = frozenset(("nop", "dcl", "def", "defi", "defb", "label"))
_MATRIX = {"m4x4": (4, 4), "m4x3": (4, 3), "m3x4": (3, 4), "m3x3": (3, 3), "m3x2": (3, 2)}
_VS_OUTPUTS = frozenset((RASTOUT, ATTROUT, TEXCRDOUT))
_PS_OUTPUTS = frozenset((COLOROUT, DEPTHOUT))


@dataclass(frozen=True)
class QuadResult:
    """A quad's results: per pixel the output registers ((type, index) -> 4 float32), kills."""
    outputs: tuple
    killed: tuple = field(default=(False, False, False, False))


def run_vertex(program: Program, inputs: dict, constants: ShaderConstants,
               sample=None) -> dict:
    """Run a vertex shader for one vertex.

    `inputs` maps (D3DSPR type, index) -> 4 floats (v# is (1, k)); `sample` is the texldl
    callback of vs_3_0 (see run_quad). Returns (type, index) -> 4 float32 for every output
    register the program writes (oPos is (4, 0), oD# (5, k), oT# (6, k), vs_3_0 o# (6, k)).
    """
    if program.kind != "vs":
        raise InvalidCallError(f"run_vertex: a {program.profile} program is not a vertex shader")
    machine = _Machine(program, [inputs], constants, sample)
    machine.run()
    return machine.outputs()[0]


def run_quad(program: Program, inputs, constants: ShaderConstants, sample) -> QuadResult:
    """Run a pixel shader for the four pixels of a 2×2 quad in lockstep.

    `inputs` is four dicts (type, index) -> 4 floats, in the order (qx, qy), (qx+1, qy),
    (qx, qy+1), (qx+1, qy+1): v# (1, k), t# (3, k), vPos (17, 0), vFace (17, 1).
    `sample(sampler, coord, ddx, ddy, bias, lod)` returns RGBA for sampler stage
    `sampler`: coord, ddx, ddy are 4-tuples of float32 (texldl passes ddx = ddy = None),
    bias a float32 (0 unless texldb), lod the float32 LOD of texldl or None.
    """
    if program.kind != "ps":
        raise InvalidCallError(f"run_quad: a {program.profile} program is not a pixel shader")
    if len(inputs) != 4:
        raise InvalidCallError(f"run_quad: a quad has 4 pixels, {len(inputs)} inputs given")
    machine = _Machine(program, list(inputs), constants, sample)
    machine.run()
    return QuadResult(tuple(machine.outputs()), tuple(machine.killed))


@dataclass(frozen=True)
class _Plan:
    """What a program's runs share: where each block ends, its def/defi/defb registers.

    ``blocks`` maps the index of an if/ifc/loop/rep to (index of its else or None, index of
    its end); ``floats`` / ``ints`` / ``bools`` are the program's own constants by register.
    """
    blocks: dict
    floats: dict
    ints: dict
    bools: dict


#: id(program) -> its plan, dropped when the program is collected.
_plans: dict = {}


def _plan(program: Program) -> _Plan:
    """The block structure of a program, computed once per program object."""
    plan = _plans.get(id(program))
    if plan is not None:
        return plan
    blocks, stack = {}, []
    for pc, ins in enumerate(program.instructions):
        name = OPCODES[ins.opcode].name
        if name in ("if", "ifc", "loop", "rep"):
            stack.append([pc, None])
        elif name == "else":
            stack[-1][1] = pc
        elif name in ("endif", "endloop", "endrep"):
            start, other = stack.pop()
            blocks[start] = (other, pc)
    plan = _plans[id(program)] = _Plan(
        blocks, {k: _vec(v) for k, v in program.float_defs},
        {k: tuple(int(x) for x in v) for k, v in program.int_defs},
        {k: bool(v) for k, v in program.bool_defs})
    weakref.finalize(program, _plans.pop, id(program), None)
    return plan


def _vec(values):
    v = tuple(F(x) for x in values)
    if len(v) != 4:
        raise InvalidCallError(f"shader register values need 4 components, got {len(v)}")
    return v


class _Machine:
    """The register files of 1 (vertex) or 4 (quad) lanes and the control state."""

    def __init__(self, program: Program, inputs, constants: ShaderConstants, sample):
        if program.version < (2, 0):
            raise InvalidCallError(f"{program.profile}: the REF interpreter runs shader model "
                                   "2.0 and later programs only")
        self.program = program
        self.plan = _plan(program)
        self.lanes = len(inputs)
        self.sample = sample
        self.inputs = [{key: _vec(v) for key, v in lane.items()} for lane in inputs]
        files = register_file(program.kind, program.version)
        self.const_count = files[CONST].count
        self.counts = {t: files[t].count for t in files}
        self.constants = constants
        out_types = _PS_OUTPUTS if program.kind == "ps" else (
            frozenset((OUTPUT,)) if program.version >= (3, 0) else _VS_OUTPUTS)
        self.out_types = out_types
        self.regs = [{k: list(ZERO4) for k in program.writes if k[0] in out_types}
                     for _ in range(self.lanes)]
        self.a0 = [[0, 0, 0, 0] for _ in range(self.lanes)]
        self.p0 = [[False] * 4 for _ in range(self.lanes)]
        self.aL = 0
        self.active = [True] * self.lanes
        self.killed = [False] * self.lanes
        self.frames = []

    # -- registers ----------------------------------------------------------------------

    def _offset(self, lane, relative) -> int:
        if relative is None:
            return 0
        if relative.type == LOOP:
            return self.aL
        return self.a0[lane][relative.component]

    def _fetch(self, lane, type_, index):
        if type_ == CONST:
            if not 0 <= index < self.const_count:
                return ZERO4
            v = self.plan.floats.get(index)
            if v is not None:
                return v
            f = self.constants.f
            return f[index] if index < len(f) else ZERO4
        if type_ == TEMP:
            reg = self.regs[lane].get((TEMP, index))
            return tuple(reg) if reg is not None else ZERO4
        if type_ in (INPUT, MISCTYPE) or (type_ == TEXTURE and self.program.kind == "ps"):
            if not 0 <= index < self.counts[type_]:
                return ZERO4
            return self.inputs[lane].get((type_, index), ZERO4)
        raise InvalidCallError(f"{self.program.profile}: "
                               f"{self.program.register(type_, index)} cannot be read here")

    def src(self, lane, param, row=0):
        """A source operand's value: register (relative, + row), swizzle, modifier."""
        index = param.index + row + self._offset(lane, param.relative)
        v = self._fetch(lane, param.type, index)
        s = param.swizzle
        return source_modifier((v[s[0]], v[s[1]], v[s[2]], v[s[3]]), param.modifier)

    def _predicate(self, lane, param):
        p = self.p0[lane]
        bits = [p[param.swizzle[c]] for c in range(4)]
        return [not b for b in bits] if param.modifier == 13 else bits

    def write(self, lane, ins, value):
        """Write a result: write mask, _sat, predicate; relative o# out of range is dropped."""
        dst = ins.dst
        mask = [bool(dst.mask >> c & 1) for c in range(4)]
        if ins.predicate is not None:
            mask = [m and p for m, p in zip(mask, self._predicate(lane, ins.predicate))]
        if dst.saturate:
            value = tuple(sat(x) for x in value)
        index = dst.index + self._offset(lane, dst.relative)
        if dst.type == PREDICATE:
            reg = self.p0[lane]
        else:
            if not 0 <= index < self.counts[dst.type]:
                return
            reg = self.regs[lane].setdefault((dst.type, index), list(ZERO4))
        for c in range(4):
            if mask[c]:
                reg[c] = value[c]

    def outputs(self):
        """Per lane, every output register the program writes (relative writes included);
        a NaN component is the quiet NaN 0x7FC00000 (contract §16, NaN results)."""
        keys = sorted({k for regs in self.regs for k in regs if k[0] in self.out_types})
        return [{k: tuple(_QNAN if x != x else x for x in regs.get(k, ZERO4)) for k in keys}
                for regs in self.regs]

    # -- execution ----------------------------------------------------------------------

    def run(self):
        instructions = self.program.instructions
        pc = 0
        with np.errstate(all="ignore"):
            while pc < len(instructions):
                ins = instructions[pc]
                name = OPCODES[ins.opcode].name
                flow = _FLOW.get(name)
                if flow is not None:
                    pc = flow(self, ins, pc)
                    continue
                if name not in _SETUP:
                    self.execute(name, ins)
                pc += 1

    def live(self):
        return [lane for lane in range(self.lanes) if self.active[lane]]

    def execute(self, name, ins):
        op = VECTOR_OPS.get(name)
        if op is not None:
            for lane in self.live():
                self.write(lane, ins, op(*[self.src(lane, s) for s in ins.srcs]))
        elif name in _MATRIX:
            n, rows = _MATRIX[name]
            for lane in self.live():
                v = self.src(lane, ins.srcs[0])
                r = [dot(v, self.src(lane, ins.srcs[1], k), n) for k in range(rows)]
                self.write(lane, ins, tuple(r) + ZERO4[rows:])
        elif name == "mova":
            for lane in self.live():
                self._mova(lane, ins)
        elif name == "setp":
            for lane in self.live():
                a, b = (self.src(lane, s) for s in ins.srcs)
                self.write(lane, ins, tuple(compare(ins.control, a[c], b[c]) for c in range(4)))
        elif name in ("dsx", "dsy"):
            values = [self.src(lane, ins.srcs[0]) for lane in range(self.lanes)]
            other = values[1] if name == "dsx" else values[2]
            d = tuple(other[c] - values[0][c] for c in range(4))
            for lane in self.live():
                self.write(lane, ins, d)
        elif name == "texkill":
            self._texkill(ins)
        elif name in ("texld", "texldl", "texldd"):
            self._texld(name, ins)
        else:
            raise InvalidCallError(f"{self.program.profile}: {ins.name} is not interpreted "
                                   "by REF")

    def _mova(self, lane, ins):
        v = self.src(lane, ins.srcs[0])
        mask = [bool(ins.dst.mask >> c & 1) for c in range(4)]
        if ins.predicate is not None:
            mask = [m and p for m, p in zip(mask, self._predicate(lane, ins.predicate))]
        for c in range(4):
            if mask[c]:
                x = np.floor(np.float64(v[c]) + 0.5)
                self.a0[lane][c] = int(x) if np.isfinite(x) and abs(x) < _FAR else _FAR

    def _texkill(self, ins):
        dst = ins.dst
        for lane in self.live():
            v = self._fetch(lane, dst.type, dst.index)
            mask = [bool(dst.mask >> c & 1) for c in range(4)]
            if ins.predicate is not None:
                mask = [m and p for m, p in zip(mask, self._predicate(lane, ins.predicate))]
            if any(mask[c] and v[c] < 0 for c in range(4)):
                self.killed[lane] = True

    def _texld(self, name, ins):
        if self.sample is None:
            raise InvalidCallError(f"{self.program.profile}: {ins.name} needs a sampler "
                                   "callback")
        sampler = ins.srcs[1]
        coords = [self.src(lane, ins.srcs[0]) for lane in range(self.lanes)]
        if ins.name == "texldp":
            coords = [(c[0] / c[3], c[1] / c[3], c[2] / c[3], c[3]) for c in coords]
        if name == "texld" and self.lanes == 4:
            ddx = tuple(coords[1][c] - coords[0][c] for c in range(4))
            ddy = tuple(coords[2][c] - coords[0][c] for c in range(4))
        for lane in self.live():
            coord, bias, lod = coords[lane], F(0.0), None
            if name == "texldl":
                lane_ddx = lane_ddy = None
                lod = coord[3]
            elif name == "texldd":
                lane_ddx, lane_ddy = self.src(lane, ins.srcs[2]), self.src(lane, ins.srcs[3])
            else:
                lane_ddx, lane_ddy = ddx, ddy
                if ins.name == "texldb":
                    bias = coord[3]
            rgba = _vec(self.sample(sampler.index, coord, lane_ddx, lane_ddy, bias, lod))
            s = sampler.swizzle
            self.write(lane, ins, (rgba[s[0]], rgba[s[1]], rgba[s[2]], rgba[s[3]]))

    # -- flow control -------------------------------------------------------------------

    def _loop_frame(self):
        return next((f for f in reversed(self.frames) if f["kind"] == "loop"), None)

    def _broken(self):
        frame = self._loop_frame()
        return frame["broken"] if frame else [False] * self.lanes

    def _condition(self, lane, ins):
        """The per-lane condition of if / ifc / breakc / breakp / callnz."""
        name = OPCODES[ins.opcode].name
        if name in ("ifc", "breakc"):
            a, b = (self.src(lane, s)[0] for s in ins.srcs)
            return compare(ins.control, a, b)
        param = ins.srcs[-1]
        if param.type == CONSTBOOL:
            b = self.plan.bools.get(param.index)
            if b is None:
                b = param.index < len(self.constants.b) and self.constants.b[param.index]
            return b
        return self._predicate(lane, param)[0]

    def _integer(self, index):
        v = self.plan.ints.get(index)
        if v is None:
            ints = self.constants.i
            v = ints[index] if index < len(ints) else (0, 0, 0, 0)
        return v

    def _if(self, ins, pc):
        cond = [self._condition(lane, ins) if self.active[lane] else False
                for lane in range(self.lanes)]
        self.frames.append({"kind": "if", "saved": self.active, "cond": cond})
        self.active = cond
        return pc + 1

    def _else(self, ins, pc):
        frame = self.frames[-1]
        broken = self._broken()
        self.active = [s and not c and not b
                       for s, c, b in zip(frame["saved"], frame["cond"], broken)]
        return pc + 1

    def _endif(self, ins, pc):
        frame = self.frames.pop()
        broken = self._broken()
        self.active = [s and not b for s, b in zip(frame["saved"], broken)]
        return pc + 1

    def _loop(self, ins, pc):
        counter = self._integer(ins.srcs[-1].index)
        count = min(max(counter[0], 0), MAX_LOOP_COUNT)
        end = self.plan.blocks[pc][1]
        if count == 0 or not any(self.active):
            return end + 1
        is_loop = OPCODES[ins.opcode].name == "loop"
        self.frames.append({"kind": "loop", "start": pc + 1, "left": count,
                            "saved": self.active, "broken": [False] * self.lanes,
                            "aL": self.aL, "step": counter[2] if is_loop else 0,
                            "sets_aL": is_loop})
        if is_loop:
            self.aL = counter[1]
        return pc + 1

    def _endloop(self, ins, pc):
        frame = self.frames[-1]
        frame["left"] -= 1
        self.aL += frame["step"]
        if frame["left"] > 0 and any(self.active):
            return frame["start"]
        self.frames.pop()
        self.active = frame["saved"]
        if frame["sets_aL"]:
            self.aL = frame["aL"]
        return pc + 1

    def _break(self, ins, pc):
        frame = self._loop_frame()
        name = OPCODES[ins.opcode].name
        for lane in self.live():
            if name == "break" or self._condition(lane, ins):
                frame["broken"][lane] = True
        self.active = [a and not b for a, b in zip(self.active, frame["broken"])]
        return pc + 1

    def _call(self, ins, pc):
        name = OPCODES[ins.opcode].name
        depth = sum(1 for f in self.frames if f["kind"] == "call")
        enter = [a and (name == "call" or self._condition(lane, ins))
                 for lane, a in enumerate(self.active)]
        if depth >= MAX_CALL_DEPTH or not any(enter):
            return pc + 1
        self.frames.append({"kind": "call", "return": pc + 1, "saved": self.active})
        self.active = enter
        return dict(self.program.labels)[ins.srcs[0].index] + 1

    def _ret(self, ins, pc):
        if not self.frames:
            return len(self.program.instructions)
        frame = self.frames.pop()
        self.active = frame["saved"]
        return frame["return"]


_FLOW = {"if": _Machine._if, "ifc": _Machine._if, "else": _Machine._else,
         "endif": _Machine._endif, "loop": _Machine._loop, "rep": _Machine._loop,
         "endloop": _Machine._endloop, "endrep": _Machine._endloop, "break": _Machine._break,
         "breakc": _Machine._break, "breakp": _Machine._break, "call": _Machine._call,
         "callnz": _Machine._call, "ret": _Machine._ret}
