"""REF's interpreter of ps_1_1 … ps_1_4: texture-address instructions and register combiners.

Pixel shaders before 2.0 are not the machine of :mod:`.shader_vm`: they have no flow
control, their registers hold a limited range, a texture register t# means a texture
coordinate set and a sampled colour at once in ps_1_1-1_3 but only a coordinate in ps_1_4,
some instructions read texture-stage states, and two instructions may be co-issued. The
rules are docs/pipeline-contract.md §16.1; the arithmetic the versions share (mov, add,
sub, mul, mad, lrp, dp3, dp4, cmp, source modifiers) is :mod:`.shader_ops`'.

Interface (``shader_vm.run_quad`` passes a ps_1_x program here; the draw supplies):

- ``inputs``: four dicts, one per pixel in §10's quad order, (type, index) -> 4 floats:
  (1, k) the colour v#k as interpolated, (3, k) texture coordinate set k (the coordinate
  of stage k, unclamped). Missing registers read (0, 0, 0, 0).
- ``constants``: the application's :class:`ShaderConstants` (c0-c7; the program's def
  override them).
- ``sample(stage, coord, ddx, ddy, bias, lod)`` -> RGBA, SM2's callback: ``coord`` the
  coordinate the instruction computed, ``ddx``/``ddy`` its differences across the quad
  (pixel 1 − pixel 0, pixel 2 − pixel 0), ``bias`` 0, ``lod`` None.
- ``stages``: a sequence of :class:`StageInputs` indexed by texture stage; a stage the
  sequence does not reach has the D3D defaults (all zero).

``run_ps1x`` returns per pixel the outputs {(8, 0): r0} (and (9, 0), the depth, when the
program has texdepth or texm3x2depth) and the per-pixel texkill flags. Every pixel runs
every instruction (a killed one too), so that the quad differences always exist.
"""

from __future__ import annotations

import numpy as np

from ..constants import D3DTTFF_PROJECTED
from ..errors import InvalidCallError
from ..shader.constants import ShaderConstants
from ..shader.program import Program
from ..shader.ps1x import CONSTANT_RANGE, MAX_VALUE, StageInputs, stage_inputs
from ..shader.registers import COLOROUT, CONST, DEPTHOUT, INPUT, TEMP, TEXTURE
from .arith import sat
from .shader_ops import F, VECTOR_OPS, ZERO4, dot, source_modifier, vec4

__all__ = ["StageInputs", "stage_inputs", "run_ps1x", "MAX_VALUE", "CONSTANT_RANGE"]

_ZERO, _ONE, _HALF, _TWO = F(0.0), F(1.0), F(0.5), F(2.0)
_SKIPPED = frozenset(("nop", "def"))
_DEPTH_OPS = frozenset(("texdepth", "texm3x2depth"))
_ARITHMETIC = frozenset(("mov", "add", "sub", "mul", "mad", "lrp", "dp3", "dp4", "cmp", "cnd",
                         "bem"))
_DEFAULT_STAGE = StageInputs()


def _clamp(x, limit):
    """x clamped to [−limit, limit]; NaN gives 0 (the registers of ps_1_x hold no NaN)."""
    if x != x:
        return _ZERO
    if x > limit:
        return limit
    if x < -limit:
        return -limit
    return x


def _reflect(n, e):
    """texm3x3spec's reflection 2·((N·E)/(N·N))·N − E, each step one float32 operation."""
    f = _TWO * (dot(n, e, 3) / dot(n, n, 3))
    return (f * n[0] - e[0], f * n[1] - e[1], f * n[2] - e[2], _ZERO)


def run_ps1x(program: Program, inputs, constants: ShaderConstants, sample, stages=()):
    """Run a ps_1_x program on one quad: (outputs per pixel, texkill flags per pixel)."""
    if program.kind != "ps" or program.version >= (2, 0):
        raise InvalidCallError(f"run_ps1x: {program.profile} is not a ps_1_x program")
    stages = tuple(stages or ())
    for s in stages:
        if not isinstance(s, StageInputs):
            raise InvalidCallError(f"run_ps1x: stages holds StageInputs, got {type(s).__name__}")
    lanes = [{key: vec4(v) for key, v in lane.items()} for lane in inputs]
    quad = _Quad(program, lanes, constants, sample, stages)
    quad.run()
    return quad.outputs(), quad.killed


class _Quad:
    """The registers of the four pixels of a quad and the per-pixel texture-address state."""

    def __init__(self, program, inputs, constants, sample, stages):
        self.program = program
        self.ps14 = program.version == (1, 4)
        self.inputs = inputs
        self.sample = sample
        self.stages = stages
        defs = dict(program.float_defs)
        app = constants.f
        self.consts = tuple(
            tuple(_clamp(F(x), CONSTANT_RANGE)
                  for x in (defs[k] if k in defs else app[k] if k < len(app) else ZERO4))
            for k in range(8))
        self.regs = [{} for _ in range(4)]
        self.pads = [{} for _ in range(4)]
        self.depth = [None] * 4
        self.killed = [False] * 4

    # -- registers ----------------------------------------------------------------------

    def coordinate(self, lane, stage):
        """Texture coordinate set `stage` of a pixel, as interpolated."""
        return self.inputs[lane].get((TEXTURE, stage), ZERO4)

    def fetch(self, lane, type_, index):
        if type_ == CONST:
            return self.consts[index] if index < len(self.consts) else ZERO4
        if type_ == INPUT:
            return tuple(sat(x) for x in self.inputs[lane].get((INPUT, index), ZERO4))
        if type_ == TEXTURE and self.ps14:
            return self.coordinate(lane, index)
        if type_ in (TEMP, TEXTURE):
            return tuple(self.regs[lane].get((type_, index), ZERO4))
        raise InvalidCallError(f"{self.program.profile}: "
                               f"{self.program.register(type_, index)} cannot be read here")

    def src(self, lane, param):
        v = self.fetch(lane, param.type, param.index)
        s = param.swizzle
        return source_modifier((v[s[0]], v[s[1]], v[s[2]], v[s[3]]), param.modifier)

    def stage(self, index):
        return self.stages[index] if index < len(self.stages) else _DEFAULT_STAGE

    @staticmethod
    def result(dst, value):
        """The register value of a result: × 2^shift, then _sat or the ±MAX_VALUE range."""
        if dst.shift:
            scale = F(2.0 ** dst.shift)
            value = tuple(x * scale for x in value)
        if dst.saturate:
            return tuple(sat(x) for x in value)
        return tuple(_clamp(x, MAX_VALUE) for x in value)

    def store(self, lane, dst, value):
        reg = self.regs[lane].setdefault((dst.type, dst.index), list(ZERO4))
        for c in range(4):
            if dst.mask >> c & 1:
                reg[c] = value[c]

    def outputs(self):
        depth = any(i.name in _DEPTH_OPS for i in self.program.instructions)
        out = []
        for lane in range(4):
            o = {(COLOROUT, 0): tuple(self.regs[lane].get((TEMP, 0), ZERO4))}
            if depth:
                d = self.depth[lane]
                o[(DEPTHOUT, 0)] = (_ZERO if d is None else d, _ZERO, _ZERO, _ZERO)
            out.append(o)
        return out

    # -- execution ----------------------------------------------------------------------

    def run(self):
        """Every instruction in order; a co-issued pair reads all its sources before
        either writes (the colour and alpha halves of one combiner step)."""
        instructions = self.program.instructions
        k = 0
        with np.errstate(all="ignore"):
            while k < len(instructions):
                group = [instructions[k]]
                while k + len(group) < len(instructions) and \
                        instructions[k + len(group)].coissue:
                    group.append(instructions[k + len(group)])
                writes = [w for ins in group for w in self.execute(ins)]
                for lane, dst, value in writes:
                    self.store(lane, dst, value)
                k += len(group)

    def execute(self, ins):
        """The instruction's register writes [(lane, dst, value)]; other effects at once."""
        name = ins.name
        if name in _SKIPPED:
            return []
        if name == "phase":
            for regs in self.regs:
                for (type_, _), reg in regs.items():
                    if type_ == TEMP:
                        reg[3] = _ZERO
            return []
        if name in _ARITHMETIC:
            return [(lane, ins.dst, self.result(ins.dst, self.arithmetic(lane, ins)))
                    for lane in range(4)]
        op = _TEXTURE_OPS.get(name)
        if op is None:
            raise InvalidCallError(f"{self.program.profile}: {name} is not interpreted by REF")
        return op(self, ins)

    def arithmetic(self, lane, ins):
        srcs = [self.src(lane, s) for s in ins.srcs]
        if ins.name == "cnd":
            a, b, c = srcs
            if self.ps14:
                return tuple(b[k] if a[k] > _HALF else c[k] for k in range(4))
            if ins.coissue:
                return b
            return b if a[3] > _HALF else c
        if ins.name == "bem":
            a, b = srcs
            m00, m01, m10, m11 = self.stage(ins.dst.index).bump_env_mat
            return (a[0] + (m00 * b[0] + m10 * b[1]), a[1] + (m01 * b[0] + m11 * b[1]),
                    _ZERO, _ZERO)
        return VECTOR_OPS[ins.name](*srcs)

    # -- texture instructions -----------------------------------------------------------

    def sampled(self, ins, stage, coords, after=None):
        """Sample `stage` at each pixel's coordinate; the quad differences are the LOD's."""
        if self.sample is None:
            raise InvalidCallError(f"{self.program.profile}: {ins.name} needs a sampler "
                                   "callback")
        ddx = tuple(coords[1][c] - coords[0][c] for c in range(4))
        ddy = tuple(coords[2][c] - coords[0][c] for c in range(4))
        writes = []
        for lane in range(4):
            rgba = vec4(self.sample(stage, coords[lane], ddx, ddy, _ZERO, None))
            if after is not None:
                rgba = after(lane, rgba)
            writes.append((lane, ins.dst, self.result(ins.dst, rgba)))
        return writes

    def projected(self, coord, stage):
        """D3DTTFF_PROJECTED with COUNT 2-4: x, y, z divided by component COUNT − 1."""
        flags = self.stage(stage).texture_transform_flags
        count = flags & 0xFF
        if not flags & D3DTTFF_PROJECTED or not 2 <= count <= 4:
            return coord
        q = coord[count - 1]
        return (coord[0] / q, coord[1] / q, coord[2] / q, coord[3])

    def _tex(self, ins):
        m = ins.dst.index
        if self.ps14:
            coords = [self.src(lane, ins.srcs[0]) for lane in range(4)]
        else:
            coords = [self.projected(self.coordinate(lane, m), m) for lane in range(4)]
        return self.sampled(ins, m, coords)

    def _texcoord(self, ins):
        if self.ps14:
            values = [self.src(lane, ins.srcs[0]) for lane in range(4)]
        else:
            values = [tuple(sat(x) for x in self.coordinate(lane, ins.dst.index)[:3]) + (_ONE,)
                      for lane in range(4)]
        return [(lane, ins.dst, self.result(ins.dst, values[lane])) for lane in range(4)]

    def _texkill(self, ins):
        dst = ins.dst
        for lane in range(4):
            v = self.coordinate(lane, dst.index) if dst.type == TEXTURE \
                else self.fetch(lane, dst.type, dst.index)
            if any(dst.mask >> c & 1 and v[c] < 0 for c in range(3)):
                self.killed[lane] = True
        return []

    def _texbem(self, ins):
        m = ins.dst.index
        st = self.stage(m)
        m00, m01, m10, m11 = st.bump_env_mat
        coords, lum = [], []
        for lane in range(4):
            s = self.src(lane, ins.srcs[0])
            c = self.projected(self.coordinate(lane, m), m)
            coords.append((c[0] + (m00 * s[0] + m10 * s[1]), c[1] + (m01 * s[0] + m11 * s[1]),
                           c[2], c[3]))
            lum.append(s[2] * st.bump_env_lscale + st.bump_env_loffset)
        if ins.name == "texbem":
            return self.sampled(ins, m, coords)
        return self.sampled(ins, m, coords, lambda lane, t: (t[0] * lum[lane], t[1] * lum[lane],
                                                             t[2] * lum[lane], t[3]))

    def _texreg2(self, ins):
        pick = {"texreg2ar": (3, 0), "texreg2gb": (1, 2), "texreg2rgb": (0, 1, 2)}[ins.name]
        coords = []
        for lane in range(4):
            s = self.src(lane, ins.srcs[0])
            coords.append(tuple(s[k] for k in pick) + (_ZERO,) * (4 - len(pick)))
        return self.sampled(ins, ins.dst.index, coords)

    def row(self, lane, ins):
        """One matrix row: coordinate set m (of the destination) · the source's xyz."""
        return dot(self.coordinate(lane, ins.dst.index), self.src(lane, ins.srcs[0]), 3)

    def _pad(self, ins):
        for lane in range(4):
            self.pads[lane][ins.dst.index] = self.row(lane, ins)
        return []

    def _rows(self, lane, ins, n):
        """The n dot products of a texm3x2 / texm3x3 sequence ending at this instruction."""
        m = ins.dst.index
        pads = self.pads[lane]
        return tuple(pads.get(m - n + 1 + k, _ZERO) for k in range(n - 1)) + \
            (self.row(lane, ins),)

    def _texm3x2tex(self, ins):
        coords = [self._rows(lane, ins, 2) + (_ZERO, _ZERO) for lane in range(4)]
        return self.sampled(ins, ins.dst.index, coords)

    def _texm3x2depth(self, ins):
        for lane in range(4):
            z, w = self._rows(lane, ins, 2)
            self.depth[lane] = _ONE if w == 0 else sat(z / w)
        return []

    def _texm3x3(self, ins):
        vectors = [self._rows(lane, ins, 3) for lane in range(4)]
        if ins.name == "texm3x3":
            return [(lane, ins.dst, self.result(ins.dst, vectors[lane] + (_ONE,)))
                    for lane in range(4)]
        if ins.name == "texm3x3tex":
            return self.sampled(ins, ins.dst.index, [v + (_ZERO,) for v in vectors])
        m = ins.dst.index
        coords = []
        for lane in range(4):
            if ins.name == "texm3x3spec":
                eye = self.src(lane, ins.srcs[1])
            else:
                eye = tuple(self.coordinate(lane, m - 2 + k)[3] for k in range(3))
            coords.append(_reflect(vectors[lane], eye))
        return self.sampled(ins, m, coords)

    def _texdp3(self, ins):
        rows = [self.row(lane, ins) for lane in range(4)]
        if ins.name == "texdp3tex":
            return self.sampled(ins, ins.dst.index, [(r, _ZERO, _ZERO, _ZERO) for r in rows])
        return [(lane, ins.dst, self.result(ins.dst, (rows[lane],) * 4)) for lane in range(4)]

    def _texdepth(self, ins):
        for lane in range(4):
            r, g = self.fetch(lane, TEMP, ins.dst.index)[:2]
            self.depth[lane] = _ONE if g == 0 else sat(r / g)
        return []


_TEXTURE_OPS = {
    "tex": _Quad._tex, "texld": _Quad._tex, "texcoord": _Quad._texcoord,
    "texcrd": _Quad._texcoord, "texkill": _Quad._texkill, "texbem": _Quad._texbem,
    "texbeml": _Quad._texbem, "texreg2ar": _Quad._texreg2, "texreg2gb": _Quad._texreg2,
    "texreg2rgb": _Quad._texreg2, "texm3x2pad": _Quad._pad, "texm3x3pad": _Quad._pad,
    "texm3x2tex": _Quad._texm3x2tex, "texm3x2depth": _Quad._texm3x2depth,
    "texm3x3": _Quad._texm3x3, "texm3x3tex": _Quad._texm3x3, "texm3x3spec": _Quad._texm3x3,
    "texm3x3vspec": _Quad._texm3x3, "texdp3": _Quad._texdp3, "texdp3tex": _Quad._texdp3,
    "texdepth": _Quad._texdepth,
}
