"""Random sequences of public Set* calls against an independent model of D3D9 state.

The runtime turns the device state into the `StateSnapshot` (and the stream, index and
declaration fields) of the `DrawPacket` each draw hands to a backend.  Both devices read that
same packet, so a mistake in building it (a viewport's MinZ forced to 0, a transposed
matrix, a render state read from the wrong slot) makes REF and HAL agree on the wrong
picture: the differential tests cannot see it.  This test looks at the packet exactly as a
backend gets it (the device's backend `draw` is replaced by a recorder) and compares it with
a plain-dict model of what each call does, whose defaults are written here from the tables
of spec §8 — nothing is taken from the runtime's own state or snapshot code.

The model is a dict (kind, key) → value.  Set* writes one entry, or, between BeginStateBlock
and EndStateBlock, writes it into the recording only (spec §1).  A D3DSBT_ALL block holds a
copy of every entry; a recorded block the entries set while recording.  Capture re-reads a
block's entries from the device (an ALL block also picks up lights created since); Apply sets
them again through the normal Set path (so an Apply while recording is recorded).

Each example ends the same way: end any recording, compare the shaders through
Get*Shader, make the state drawable with ordinary Set* calls the model also applies
(lighting, fog, vertex blending and shaders off; texture stage 0 disabled if a bound texture
would be sampled), then
1. DrawIndexedPrimitive with a probe declaration that reads one FLOAT1 from each of the 16
   streams: its packet shows every stream binding (buffer, offset, stride, frequency), the
   index buffer's indices and the instance count (or, with stream 0 or the index buffer
   unbound, no packet at all);
2. the model's own FVF or declaration is set again and DrawPrimitiveUP draws one triangle
   (with neither it must be INVALIDCALL, and XYZRHW|DIFFUSE is set first): its packet shows
   the declared elements, the FVF and whether the vertices are pre-transformed.
Both packets' snapshots must equal the model field for field.

MultiplyTransform is only issued outside a recording: inside one, what it multiplies is
outside the scope of this model.
"""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyd3d9.errors import InvalidCallError
from pyd3d9.state import MAX_CLIP_PLANES
from pyd3d9.structs import (D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVECTOR,
                            D3DVERTEXELEMENT9, D3DVIEWPORT9, RECT)
from pyd3d9.testing import HeadlessDevice

REF, HAL = 2, 1
W = H = 16                       # the target the devices are created with
INDEXEDDATA, INSTANCEDATA = 1 << 30, 2 << 30


def f2dw(x: float) -> int:
    return struct.unpack("<I", struct.pack("<f", x))[0]


# --- D3D9's defaults (spec §8.1 – §8.3) ----------------------------------------------------
RS_DEFAULTS = {
    7: 1,  # ZENABLE: the device has an auto depth-stencil
    8: 3, 9: 2, 14: 1, 15: 0, 16: 1, 19: 2, 20: 1, 22: 3, 23: 4, 24: 0, 25: 8, 26: 0, 27: 0,
    28: 0, 29: 0, 34: 0, 35: 0, 36: f2dw(0.0), 37: f2dw(1.0), 38: f2dw(1.0), 48: 0, 52: 0,
    53: 1, 54: 1, 55: 1, 56: 8, 57: 0, 58: 0xFFFFFFFF, 59: 0xFFFFFFFF, 60: 0xFFFFFFFF,
    **{128 + n: 0 for n in range(8)},
    136: 1, 137: 1, 139: 0, 140: 0, 141: 1, 142: 1, 143: 0, 145: 1, 146: 2, 147: 0, 148: 0,
    151: 0, 152: 0, 154: f2dw(1.0), 155: f2dw(1.0), 156: 0, 157: 0, 158: f2dw(1.0),
    159: f2dw(0.0), 160: f2dw(0.0), 161: 1, 162: 0xFFFFFFFF, 163: 0, 165: 0,
    166: None,  # POINTSIZE_MAX = caps.MaxPointSize, filled in per device
    167: 0, 168: 0xF, 170: f2dw(0.0), 171: 1, 172: 3, 173: 1, 174: 0, 175: f2dw(0.0), 176: 0,
    178: f2dw(1.0), 179: f2dw(1.0), 180: f2dw(0.0), 181: f2dw(0.0), 182: f2dw(1.0),
    183: f2dw(0.0), 184: 0, 185: 0, 186: 1, 187: 1, 188: 1, 189: 8, 190: 0xF, 191: 0xF,
    192: 0xF, 193: 0xFFFFFFFF, 194: 0, 195: f2dw(0.0), **{198 + n: 0 for n in range(8)},
    206: 0, 207: 2, 208: 1, 209: 1,
}
RS_IDS = sorted(RS_DEFAULTS)
# BOOL render states: the values set here are 0 and 1 only (what other values read back as is
# not this test's business).
RS_BOOLS = {14, 15, 16, 26, 27, 28, 29, 48, 52, 136, 137, 141, 142, 143, 156, 157, 161, 167,
            174, 176, 184, 185, 194, 206}
RS_FLOATS = {36, 37, 38, 154, 155, 158, 159, 160, 166, 170, 175, 178, 179, 180, 181, 182, 183, 195}


def tss_default(stage: int, t: int) -> int:
    return {1: 4 if stage == 0 else 1, 2: 2, 3: 1, 4: 2 if stage == 0 else 1, 5: 2, 6: 1,
            11: stage, 26: 1, 27: 1, 28: 1}.get(t, 0)


TSS_IDS = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 22, 23, 24, 26, 27, 28, 32]
TSS_FLOATS = {7, 8, 9, 10, 22, 23}
SS_DEFAULTS = {1: 1, 2: 1, 3: 1, 4: 0, 5: 1, 6: 1, 7: 0, 8: 0, 9: 0, 10: 1, 11: 0, 12: 0, 13: 0}
SAMPLERS = list(range(16)) + list(range(256, 261))
TRANSFORM_IDS = [2, 3] + list(range(16, 24)) + list(range(256, 512))
SOME_TRANSFORMS = [2, 3, 16, 17, 23, 256, 257, 300, 511]
IDENTITY = tuple(float(v) for v in np.eye(4).reshape(-1))

# D3DFVF codes and the declarations D3D9 defines for them (position, normal, diffuse,
# specular, texture coordinates, in that order): (Stream, Offset, Type, Method, Usage, Index).
FVF_ELEMENTS = {
    0x042: [(0, 0, 2, 0, 0, 0), (0, 12, 4, 0, 10, 0)],                        # XYZ|DIFFUSE
    0x044: [(0, 0, 3, 0, 9, 0), (0, 16, 4, 0, 10, 0)],                        # XYZRHW|DIFFUSE
    0x112: [(0, 0, 2, 0, 0, 0), (0, 12, 2, 0, 3, 0), (0, 24, 1, 0, 5, 0)],    # XYZ|NORMAL|TEX1
    0x1C4: [(0, 0, 3, 0, 9, 0), (0, 16, 4, 0, 10, 0), (0, 20, 4, 0, 10, 1),
            (0, 24, 1, 0, 5, 0)],                                             # XYZRHW|DIFFUSE|SPECULAR|TEX1
}
FVF_PRETRANSFORMED = {0x042: False, 0x044: True, 0x112: False, 0x1C4: True}
DECL_ELEMENTS = [
    [(0, 0, 2, 0, 0, 0), (0, 12, 4, 0, 10, 0)],          # POSITION float3, COLOR
    [(0, 0, 3, 0, 9, 0), (0, 16, 1, 0, 5, 0)],           # POSITIONT float4, TEXCOORD float2
    [(0, 4, 2, 0, 0, 0), (0, 16, 3, 0, 5, 3)],           # POSITION at 4, TEXCOORD3 float4
]
VB_SIZES = (256, 260, 264)      # the buffers are told apart by their sizes
IB_CONTENT = ((101, [0, 1, 2]), (102, [2, 0, 1]), (101, [1, 2, 2]))
TEX_SIZES = (4, 8, 16)
UP_STRIDE = 64

_END = (0xFF, 0, 17, 0, 0, 0)


def default_light() -> tuple:
    """LightEnable of an index never set creates this light (spec §5)."""
    return (3, (1.0, 1.0, 1.0, 0.0), (0.0,) * 4, (0.0,) * 4, (0.0,) * 3, (0.0, 0.0, 1.0),
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def f32(x) -> float:
    return float(np.float32(x))


# --- the model ------------------------------------------------------------------------------
class Model:
    """D3D9 state as a dict (kind, key) → value, with the state-block rules."""

    def __init__(self, max_point_size: float):
        s = {}
        for rs, v in RS_DEFAULTS.items():
            s["rs", rs] = f2dw(max_point_size) if v is None else v
        for stage in range(8):
            for t in TSS_IDS:
                s["tss", (stage, t)] = tss_default(stage, t)
        for sampler in SAMPLERS:
            for t, v in SS_DEFAULTS.items():
                s["ss", (sampler, t)] = v
        for t in TRANSFORM_IDS:
            s["xform", t] = IDENTITY
        s["viewport", 0] = (0, 0, W, H, 0.0, 1.0)
        s["scissor", 0] = (0, 0, W, H)
        for i in range(MAX_CLIP_PLANES):
            s["clip", i] = (0.0,) * 4
        s["material", 0] = ((0.0,) * 4,) * 4 + (0.0,)
        for sampler in SAMPLERS:
            s["texture", sampler] = None
        s["vdecl", 0] = (None, 0)        # (declaration index, FVF)
        for n in range(16):
            s["stream", n] = None         # (buffer index, offset, stride) or None
            s["freq", n] = 1
        s["indices", 0] = None
        s["vs", 0] = s["ps", 0] = None
        for kind, count, zero in (("vsf", 256, (0.0,) * 4), ("psf", 224, (0.0,) * 4),
                                  ("vsi", 16, (0,) * 4), ("psi", 16, (0,) * 4),
                                  ("vsb", 16, 0), ("psb", 16, 0)):
            for r in range(count):
                s[kind, r] = zero
        self.state = s
        self.recording = None          # dict while BeginStateBlock is active
        self.blocks = []               # [(is_all, dict)]

    def set(self, kind, key, value):
        if self.recording is not None:
            self.recording[kind, key] = value
        else:
            self.write(kind, key, value)

    def write(self, kind, key, value):
        s = self.state
        if kind == "light" and ("enable", key) not in s:
            s["enable", key] = False
        if kind == "enable" and ("light", key) not in s:
            s["light", key] = default_light()
        s[kind, key] = value

    # state blocks
    def create_all(self):
        self.blocks.append((True, dict(self.state)))

    def end(self):
        self.blocks.append((False, self.recording))
        self.recording = None

    def capture(self, i):
        is_all, block = self.blocks[i]
        keys = set(block) | (set(self.state) if is_all else set())
        for k in keys:
            # A recorded light that the device never had stays "nothing" (Apply skips it).
            block[k] = self.state.get(k, _ABSENT)

    def apply(self, i):
        for (kind, key), value in list(self.blocks[i][1].items()):
            if value is not _ABSENT:
                self.set(kind, key, value)


_ABSENT = object()


# --- the operations -------------------------------------------------------------------------
u32 = st.integers(0, 0xFFFFFFFF)
dword = st.one_of(u32, st.integers(-(1 << 31), -1), st.sampled_from([0, 1, 2, 0xFFFFFFFF]))
# Numbers exact in float32 and free of rounding under x2 / x0.5 (see MultiplyTransform).
exact = st.integers(-(1 << 20), 1 << 20).map(lambda i: i / 64.0)
anyf32 = st.floats(-2.0 ** 100, 2.0 ** 100, width=32, allow_subnormal=False)
unit = st.floats(0.0, 1.0, width=32)
colour = st.tuples(anyf32, anyf32, anyf32, anyf32)
vec3 = st.tuples(anyf32, anyf32, anyf32)


@st.composite
def rs_op(draw):
    state = draw(st.sampled_from(RS_IDS + [0, 1, 2, 99, 255]))   # unknown ids are ignored
    if state in RS_BOOLS:
        value = draw(st.sampled_from([0, 1]))
    elif state in RS_FLOATS and draw(st.booleans()):
        value = draw(anyf32)                                     # a Python float: stored as F2DW
    else:
        value = draw(dword)
    return ("rs", state, value)


@st.composite
def tss_op(draw):
    stage = draw(st.integers(0, 8))                              # 8 is INVALIDCALL
    t = draw(st.sampled_from(TSS_IDS + [0, 12, 25, 33]))
    value = draw(anyf32) if t in TSS_FLOATS and draw(st.booleans()) else draw(dword)
    return ("tss", stage, t, value)


@st.composite
def ss_op(draw):
    sampler = draw(st.sampled_from(SAMPLERS + [16, 255, 261]))   # 16, 255, 261: INVALIDCALL
    t = draw(st.integers(0, 14))
    if t == 11:
        value = draw(st.sampled_from([0, 1]))
    elif t == 8 and draw(st.booleans()):
        value = draw(anyf32)
    else:
        value = draw(dword)
    return ("ss", sampler, t, value)


matrix = st.lists(exact, min_size=16, max_size=16).map(tuple)


@st.composite
def scaled_signed_permutation(draw):
    perm = draw(st.permutations(range(4)))
    signs = draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=4, max_size=4))
    scale = draw(st.sampled_from([0.5, 1.0, 2.0]))
    m = np.zeros((4, 4))
    for r in range(4):
        m[r, perm[r]] = signs[r] * scale
    return tuple(m.reshape(-1))


light = st.builds(
    lambda t, d, s, a, p, di, rng, fo, a0, a1, a2, th, ph: (
        t, d, s, a, p, di, rng, fo, a0, a1, a2, min(th, ph), max(th, ph)),
    st.sampled_from([1, 2, 3]), colour, colour, colour, vec3, vec3,
    st.floats(0.0, 1e4, width=32), anyf32, anyf32, anyf32, anyf32,
    st.floats(0.0, 3.140625, width=32), st.floats(0.0, 3.140625, width=32))


@st.composite
def const_op(draw):
    kind = draw(st.sampled_from(["vsf", "psf", "vsi", "psi", "vsb", "psb"]))
    limit = {"vsf": 256, "psf": 224}.get(kind, 16)
    start = draw(st.integers(0, limit - 1))
    count = draw(st.integers(0, min(4, limit - start)))
    if kind.endswith("f"):
        data = draw(st.lists(anyf32, min_size=4 * count, max_size=4 * count))
    elif kind.endswith("i"):
        data = draw(st.lists(st.integers(-(1 << 31), (1 << 31) - 1), min_size=4 * count,
                             max_size=4 * count))
    else:
        data = draw(st.lists(st.sampled_from([0, 1]), min_size=count, max_size=count))
    return ("const", kind, start, data, count)


@st.composite
def freq_op(draw):
    n = draw(st.integers(0, 15))
    setting = draw(st.one_of(
        st.sampled_from([1, 2, 0, INDEXEDDATA | INSTANCEDATA | 1]),     # 0 and both flags: INVALIDCALL
        st.integers(1, 3).map(lambda k: INDEXEDDATA | k),
        st.integers(0, 3).map(lambda k: INSTANCEDATA | k)))             # stream 0 / 0 divisor: INVALIDCALL
    return ("freq", n, setting)


ops = st.one_of(
    rs_op(), rs_op(), tss_op(), ss_op(),
    st.tuples(st.just("xform"), st.sampled_from(SOME_TRANSFORMS), matrix),
    st.tuples(st.just("multiply"), st.sampled_from(SOME_TRANSFORMS), scaled_signed_permutation()),
    st.tuples(st.just("viewport"), st.integers(0, 100), st.integers(0, 100), st.integers(0, 100),
              st.integers(0, 100), unit, unit),
    st.tuples(st.just("scissor"), st.integers(-50, 50), st.integers(-50, 50),
              st.integers(-50, 50), st.integers(-50, 50)),
    st.tuples(st.just("clip"), st.integers(0, MAX_CLIP_PLANES - 1), st.tuples(anyf32, anyf32, anyf32, anyf32)),
    st.tuples(st.just("material"), colour, colour, colour, colour, anyf32),
    st.tuples(st.just("light"), st.integers(0, 9), light),
    st.tuples(st.just("enable"), st.integers(0, 9), st.booleans()),
    st.tuples(st.just("stream"), st.integers(0, 15), st.sampled_from([None, 0, 1, 2]),
              st.integers(0, 16).map(lambda k: 4 * k), st.sampled_from([0, 4, 12, 32])),
    freq_op(),
    st.tuples(st.just("indices"), st.sampled_from([None, 0, 1, 2])),
    st.tuples(st.just("fvf"), st.sampled_from([0] + sorted(FVF_ELEMENTS))),
    st.tuples(st.just("decl"), st.sampled_from([None, 0, 1, 2])),
    st.tuples(st.just("texture"), st.sampled_from([0, 1, 2, 7, 15, 256, 257, 260]),
              st.sampled_from([None, 0, 1, 2])),
    st.tuples(st.just("shader"), st.sampled_from(["vs", "ps"]), st.sampled_from([None, 0, 1])),
    const_op(),
    st.tuples(st.just("begin")), st.tuples(st.just("end")), st.tuples(st.just("create")),
    st.tuples(st.just("capture"), st.integers(0, 7)), st.tuples(st.just("apply"), st.integers(0, 7)),
)


# --- running a sequence on a device and on the model ------------------------------------------
class Objects:
    """The buffers, textures, declarations and shaders the operations bind (index → object)."""

    def __init__(self, device):
        self.vbs = [device.CreateVertexBuffer(size, 0, 0, 1, None) for size in VB_SIZES]
        self.ibs = []
        for fmt, values in IB_CONTENT:
            ib = device.CreateIndexBuffer(len(values) * (2 if fmt == 101 else 4), 0, fmt, 1, None)
            data = ib.Lock(0, 0, 0)
            data[:] = np.array(values, "<u2" if fmt == 101 else "<u4").view(np.uint8)
            ib.Unlock()
            self.ibs.append(ib)
        self.textures = [device.CreateTexture(n, n, 1, 0, 21, 1, None) for n in TEX_SIZES]
        self.decls = [device.CreateVertexDeclaration([D3DVERTEXELEMENT9(*e) for e in els] + [
            D3DVERTEXELEMENT9(*_END)]) for els in DECL_ELEMENTS]
        self.vs = [device.CreateVertexShader(np.array([0xFFFE0200, 0x0000FFFF], np.uint32)),
                   device.CreateVertexShader(np.array([0xFFFE0300, 0x0000FFFF], np.uint32))]
        self.ps = [device.CreatePixelShader(np.array([0xFFFF0200, 0x0000FFFF], np.uint32)),
                   device.CreatePixelShader(np.array([0xFFFF0300, 0x0000FFFF], np.uint32))]
        probe = [(0, 0, 0, 0, 0, 0)] + [(n, 0, 0, 0, 5, n) for n in range(1, 16)]
        self.probe = device.CreateVertexDeclaration([D3DVERTEXELEMENT9(*e) for e in probe]
                                                    + [D3DVERTEXELEMENT9(*_END)])

    def release(self):
        for group in (self.vbs, self.ibs, self.textures, self.decls, self.vs, self.ps):
            for obj in group:
                obj.Release()
        self.probe.Release()


def _pick(pool, i):
    return None if i is None else pool[i]


def _expect_invalid(call) -> None:
    with pytest.raises(InvalidCallError):
        call()


def run_op(op, dev, model: Model, objs: Objects, blocks: list) -> None:
    """Issue `op` on the device and apply it to the model."""
    name = op[0]
    if name == "rs":
        _, state, value = op
        dev.SetRenderState(state, value)
        if state in RS_DEFAULTS:
            model.set("rs", state, f2dw(value) if isinstance(value, float) else value & 0xFFFFFFFF)
    elif name == "tss":
        _, stage, t, value = op
        if stage >= 8:
            return _expect_invalid(lambda: dev.SetTextureStageState(stage, t, value))
        dev.SetTextureStageState(stage, t, value)
        if t in TSS_IDS:
            model.set("tss", (stage, t), f2dw(value) if isinstance(value, float) else value & 0xFFFFFFFF)
    elif name == "ss":
        _, sampler, t, value = op
        if sampler not in SAMPLERS:
            return _expect_invalid(lambda: dev.SetSamplerState(sampler, t, value))
        dev.SetSamplerState(sampler, t, value)
        if t in SS_DEFAULTS:
            model.set("ss", (sampler, t), f2dw(value) if isinstance(value, float) else value & 0xFFFFFFFF)
    elif name == "xform":
        _, t, m = op
        dev.SetTransform(t, np.array(m, np.float32).reshape(4, 4))
        model.set("xform", t, m)
    elif name == "multiply":
        _, t, m = op
        if model.recording is not None:
            return
        dev.MultiplyTransform(t, np.array(m, np.float32).reshape(4, 4))
        product = np.array(model.state["xform", t]).reshape(4, 4) @ np.array(m).reshape(4, 4)
        model.set("xform", t, tuple(float(v) for v in product.reshape(-1)))
    elif name == "viewport":
        _, x, y, w, h, zn, zf = op
        dev.SetViewport(D3DVIEWPORT9(x, y, w, h, zn, zf))
        model.set("viewport", 0, (x, y, w, h, f32(zn), f32(zf)))
    elif name == "scissor":
        _, left, top, right, bottom = op
        dev.SetScissorRect(RECT(left, top, right, bottom))
        model.set("scissor", 0, (left, top, right, bottom))
    elif name == "clip":
        _, i, plane = op
        dev.SetClipPlane(i, list(plane))
        model.set("clip", i, tuple(f32(v) for v in plane))
    elif name == "material":
        _, d, a, s, e, p = op
        dev.SetMaterial(D3DMATERIAL9(*(D3DCOLORVALUE(*c) for c in (d, a, s, e)), p))
        model.set("material", 0, (d, a, s, e, p))
    elif name == "light":
        _, i, L = op
        t, d, s, a, pos, di, *scalars = L
        dev.SetLight(i, D3DLIGHT9(t, D3DCOLORVALUE(*d), D3DCOLORVALUE(*s), D3DCOLORVALUE(*a),
                                  D3DVECTOR(*pos), D3DVECTOR(*di), *scalars))
        model.set("light", i, L)
    elif name == "enable":
        _, i, on = op
        dev.LightEnable(i, on)
        model.set("enable", i, on)
    elif name == "stream":
        _, n, vb, offset, stride = op
        dev.SetStreamSource(n, _pick(objs.vbs, vb), offset, stride)
        model.set("stream", n, None if vb is None else (vb, offset, stride))
    elif name == "freq":
        _, n, setting = op
        flags = setting & (INDEXEDDATA | INSTANCEDATA)
        if (flags == INDEXEDDATA | INSTANCEDATA or setting & 0x3FFFFFFF == 0
                or (n == 0 and flags == INSTANCEDATA)):
            return _expect_invalid(lambda: dev.SetStreamSourceFreq(n, setting))
        dev.SetStreamSourceFreq(n, setting)
        model.set("freq", n, setting)
    elif name == "indices":
        dev.SetIndices(_pick(objs.ibs, op[1]))
        model.set("indices", 0, op[1])
    elif name == "fvf":
        dev.SetFVF(op[1])
        if op[1]:                         # SetFVF(0) does nothing
            model.set("vdecl", 0, (None, op[1]))
    elif name == "decl":
        dev.SetVertexDeclaration(_pick(objs.decls, op[1]))
        model.set("vdecl", 0, (op[1], 0))
    elif name == "texture":
        _, sampler, tex = op
        dev.SetTexture(sampler, _pick(objs.textures, tex))
        model.set("texture", sampler, tex)
    elif name == "shader":
        _, which, i = op
        if which == "vs":
            dev.SetVertexShader(_pick(objs.vs, i))
        else:
            dev.SetPixelShader(_pick(objs.ps, i))
        model.set(which, 0, i)
    elif name == "const":
        _, kind, start, data, count = op
        setter = {"vsf": dev.SetVertexShaderConstantF, "psf": dev.SetPixelShaderConstantF,
                  "vsi": dev.SetVertexShaderConstantI, "psi": dev.SetPixelShaderConstantI,
                  "vsb": dev.SetVertexShaderConstantB, "psb": dev.SetPixelShaderConstantB}[kind]
        setter(start, data, count)
        for r in range(count):
            if kind.endswith("b"):
                model.set(kind, start + r, data[r])
            elif kind.endswith("f"):
                model.set(kind, start + r, tuple(f32(v) for v in data[4 * r:4 * r + 4]))
            else:
                model.set(kind, start + r, tuple(data[4 * r:4 * r + 4]))
    elif name == "begin":
        if model.recording is not None:
            return _expect_invalid(dev.BeginStateBlock)
        dev.BeginStateBlock()
        model.recording = {}
    elif name == "end":
        if model.recording is None:
            return _expect_invalid(dev.EndStateBlock)
        blocks.append(dev.EndStateBlock())
        model.end()
    elif name == "create":
        if model.recording is not None:
            return _expect_invalid(lambda: dev.CreateStateBlock(1))
        blocks.append(dev.CreateStateBlock(1))
        model.create_all()
    elif name == "capture":
        if not blocks:
            return
        i = op[1] % len(blocks)
        if model.recording is not None:
            return _expect_invalid(blocks[i].Capture)
        blocks[i].Capture()
        model.capture(i)
    elif name == "apply":
        if not blocks:
            return
        i = op[1] % len(blocks)
        blocks[i].Apply()
        model.apply(i)
    else:  # pragma: no cover - the strategy has no other names
        raise AssertionError(op)


def make_drawable(dev, model: Model, objs: Objects, blocks: list) -> None:
    """Public calls (applied to the model as well) that let the draws below be made."""
    for state in (137, 28, 151, 167):        # LIGHTING, FOGENABLE, VERTEXBLEND, INDEXEDVERTEXBLENDENABLE
        run_op(("rs", state, 0), dev, model, objs, blocks)
    run_op(("shader", "vs", None), dev, model, objs, blocks)
    run_op(("shader", "ps", None), dev, model, objs, blocks)
    for stage in range(8):                    # the stages the fixed-function cascade reaches
        if model.state["tss", (stage, 1)] == 1:
            break
        if model.state["texture", stage] is not None:
            run_op(("tss", 0, 1, 1), dev, model, objs, blocks)
            break


# --- the expected packet ----------------------------------------------------------------------
def check_snapshot(snap, model: Model, objs: Objects, max_point_size: float) -> None:
    s = model.state
    rs = np.zeros(256, np.uint32)
    for state in RS_DEFAULTS:
        rs[state] = s["rs", state]
    np.testing.assert_array_equal(snap.rs, rs, err_msg="render states")
    assert snap.tss.shape[0] == 8
    for stage in range(8):
        for t in TSS_IDS:
            assert int(snap.tss[stage, t]) == s["tss", (stage, t)], f"stage {stage} state {t}"
    for row, sampler in enumerate(SAMPLERS):
        for t in SS_DEFAULTS:
            assert int(snap.ss[row, t]) == s["ss", (sampler, t)], f"sampler {sampler} state {t}"

    def matrix(t):
        return np.array(s["xform", t], np.float32).reshape(4, 4)

    np.testing.assert_array_equal(snap.view, matrix(2), err_msg="VIEW")
    np.testing.assert_array_equal(snap.projection, matrix(3), err_msg="PROJECTION")
    for k in range(8):
        np.testing.assert_array_equal(snap.texture_transforms[k], matrix(16 + k), err_msg=f"TEXTURE{k}")
    for k in range(256):
        np.testing.assert_array_equal(snap.world[k], matrix(256 + k), err_msg=f"WORLDMATRIX({k})")
    assert tuple(snap.viewport) == s["viewport", 0]
    assert tuple(snap.scissor) == s["scissor", 0]
    np.testing.assert_array_equal(snap.clip_planes,
                                  np.array([s["clip", i] for i in range(MAX_CLIP_PLANES)], np.float32))
    d, a, sp, e, p = s["material", 0]
    assert snap.material == (tuple(map(f32, d)), tuple(map(f32, a)), tuple(map(f32, sp)),
                             tuple(map(f32, e)), f32(p))
    enabled = sorted(i for (kind, i), on in s.items() if kind == "enable" and on)
    assert [L.index for L in snap.lights] == enabled
    for L in snap.lights:
        t, dif, spe, amb, pos, di, *scalars = s["light", L.index]
        assert (L.Type, L.Diffuse, L.Specular, L.Ambient, L.Position, L.Direction) == (
            t, tuple(map(f32, dif)), tuple(map(f32, spe)), tuple(map(f32, amb)),
            tuple(map(f32, pos)), tuple(map(f32, di)))
        assert (L.Range, L.Falloff, L.Attenuation0, L.Attenuation1, L.Attenuation2, L.Theta,
                L.Phi) == tuple(map(f32, scalars))
    bound = {sampler: s["texture", sampler] for sampler in SAMPLERS if s["texture", sampler] is not None}
    assert sorted(snap.textures) == sorted(bound)
    for sampler, tex in bound.items():
        level = snap.textures[sampler].levels[0][0]
        assert (level.width, level.height) == (TEX_SIZES[tex], TEX_SIZES[tex]), f"sampler {sampler}"
    # No shader is bound for the draws, so the snapshot carries no program and no constants
    # (they are checked by `check_constants`).
    assert snap.vertex_program is None and snap.pixel_program is None
    assert snap.vs_constants is None and snap.ps_constants is None


def check_constants(dev, model: Model) -> None:
    """The ShaderConstants a snapshot would carry with a shader bound: the model's registers
    (trailing zero registers left out, which read 0 all the same)."""
    import dataclasses
    from types import SimpleNamespace
    from pyd3d9.runtime.snapshot import SNAPSHOT_BUILDERS
    s = model.state
    bound = dataclasses.replace(dev._state, vertex_shader=SimpleNamespace(program="vs"),
                                pixel_shader=SimpleNamespace(program="ps"))
    for prefix, field in (("vs", "vertex_program"), ("ps", "pixel_program")):
        built = SNAPSHOT_BUILDERS[prefix](bound)
        assert built[field] == prefix
        consts = built[f"{prefix}_constants"]
        for t, count, have in (("f", 256 if prefix == "vs" else 224, consts.f),
                               ("i", 16, consts.i), ("b", 16, consts.b)):
            kind = prefix + t
            expected = [s[kind, r] for r in range(count)]
            got = [have[r] if r < len(have) else (0 if t == "b" else (0,) * 4)
                   for r in range(count)]
            norm = (lambda v: bool(v)) if t == "b" else (lambda v: [float(x) for x in v])
            assert [norm(v) for v in got] == [norm(v) for v in expected], kind
            assert not have or norm(have[-1]) not in (False, [0.0] * 4), f"{kind}: trailing zeros"


class Recorder:
    """Stands in for the backend's `draw`: keeps the packets, draws nothing."""

    def __init__(self):
        self.packets = []

    def __call__(self, packet, defer=False):
        self.packets.append(packet)
        return 0


def check_probe_draw(dev, model: Model, objs: Objects, recorder: Recorder, mps: float) -> None:
    """DrawIndexedPrimitive reading every stream: the stream and index fields of its packet."""
    s = model.state
    dev.SetVertexDeclaration(objs.probe)
    before = len(recorder.packets)
    dev.DrawIndexedPrimitive(4, 0, 0, 8, 0, 1)
    if s["stream", 0] is None or s["indices", 0] is None:
        assert len(recorder.packets) == before, "a draw without stream 0 or indices draws nothing"
        return
    (packet,) = recorder.packets[before:]
    freq0 = s["freq", 0]
    instances = freq0 & 0x3FFFFFFF if freq0 & INDEXEDDATA else 1
    assert packet.instance_count == instances
    fmt, values = IB_CONTENT[s["indices", 0]]
    assert packet.indices.tolist() == values
    assert (packet.primitive_type, packet.primitive_count, packet.base_vertex_index) == (4, 1, 0)
    for n in range(16):
        binding, bound = packet.streams[n], s["stream", n]
        if bound is None:
            assert binding is None, f"stream {n}"
            continue
        vb, offset, stride = bound
        assert (binding.data.size, binding.offset, binding.stride, binding.frequency) == (
            VB_SIZES[vb], offset, stride, s["freq", n]), f"stream {n}"
    assert not packet.pretransformed and packet.fvf == 0
    check_snapshot(packet.state, model, objs, mps)


def check_up_draw(dev, model: Model, objs: Objects, recorder: Recorder, mps: float) -> None:
    """DrawPrimitiveUP with the model's FVF or declaration: the input fields of its packet."""
    decl, fvf = model.state["vdecl", 0]
    if fvf:
        dev.SetFVF(fvf)
    else:
        dev.SetVertexDeclaration(_pick(objs.decls, decl))
    vertices = np.zeros(3 * UP_STRIDE, np.uint8)
    if decl is None and not fvf:
        # No declaration and no FVF: INVALIDCALL; then draw with an FVF to see the state.
        _expect_invalid(lambda: dev.DrawPrimitiveUP(4, 1, vertices, UP_STRIDE))
        fvf = 0x044
        run_op(("fvf", fvf), dev, model, objs, [])
    before = len(recorder.packets)
    dev.DrawPrimitiveUP(4, 1, vertices, UP_STRIDE)
    (packet,) = recorder.packets[before:]
    elements = FVF_ELEMENTS[fvf] if fvf else DECL_ELEMENTS[decl]
    assert [tuple(e) for e in packet.elements] == elements
    assert packet.fvf == fvf
    assert packet.pretransformed == (FVF_PRETRANSFORMED[fvf] if fvf else
                                     any(e[4] == 9 for e in elements))
    assert (packet.primitive_type, packet.primitive_count, packet.start_vertex) == (4, 1, 0)
    assert packet.indices is None and packet.instance_count == 1
    zero = packet.streams[0]
    assert (zero.data.size, zero.offset, zero.stride, zero.frequency) == (3 * UP_STRIDE, 0, UP_STRIDE, 1)
    assert all(b is None for b in packet.streams[1:])
    check_snapshot(packet.state, model, objs, mps)


def run_sequence(devtype: int, sequence) -> None:
    with HeadlessDevice(devtype, W, H) as target:
        dev = target.device
        mps = dev.GetDeviceCaps().MaxPointSize
        model = Model(mps)
        objs = Objects(dev)
        blocks = []
        recorder = Recorder()
        dev._backend.draw = recorder       # the packets exactly as the backend would get them
        try:
            dev.BeginScene()
            for op in sequence:
                run_op(op, dev, model, objs, blocks)
            if model.recording is not None:
                run_op(("end",), dev, model, objs, blocks)
            for which, get, pool in (("vs", dev.GetVertexShader, objs.vs),
                                     ("ps", dev.GetPixelShader, objs.ps)):
                shader = get()
                expected = _pick(pool, model.state[which, 0])
                assert shader is expected, f"{which}: {shader!r}, expected {expected!r}"
                if shader is not None:
                    shader.Release()
            make_drawable(dev, model, objs, blocks)
            check_probe_draw(dev, model, objs, recorder, mps)
            check_up_draw(dev, model, objs, recorder, mps)
            check_constants(dev, model)
            dev.EndScene()
        finally:
            for block in blocks:
                block.Release()
            objs.release()


@pytest.mark.parametrize("devtype", [REF, HAL], ids=["REF", "HAL"])
@settings(max_examples=30, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(sequence=st.lists(ops, max_size=40))
def test_random_set_calls_give_the_modelled_snapshot(devtype, sequence):
    run_sequence(devtype, sequence)


# Sequences that the random search must never lose: each was the smallest case of a mistake
# the snapshot or the state blocks could make.
_KNOWN = {
    "viewport depth range": [("viewport", 1, 2, 3, 4, 0.25, 0.75)],
    "transposed world": [("xform", 256, tuple(float(i) for i in range(16)))],
    "multiply order": [("xform", 2, tuple(float(i) for i in range(16))),
                       ("multiply", 2, (0.0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0))],
    "render state slots": [("rs", 34, 0x12345678), ("rs", 35, 3), ("rs", 139, 0xFF00FF00)],
    "state block of nothing": [("create",), ("texture", 0, 1), ("indices", 1), ("apply", 0)],
    "recorded unbinding": [("texture", 3, 0), ("begin",), ("texture", 3, None), ("end",),
                           ("texture", 3, 2), ("apply", 0)],
    "recorded light capture": [("begin",), ("enable", 4, True), ("end",), ("capture", 0),
                               ("enable", 4, True), ("enable", 4, False), ("apply", 0)],
}


@pytest.mark.parametrize("devtype", [REF, HAL], ids=["REF", "HAL"])
@pytest.mark.parametrize("name", sorted(_KNOWN))
def test_known_sequences(devtype, name):
    run_sequence(devtype, _KNOWN[name])
