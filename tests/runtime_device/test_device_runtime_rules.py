"""Runtime rules on both devices, each through the public API:

- SetStreamSource(n, NULL, …) keeps the stream's previous offset and stride (Wine's
  test_set_stream_source: after (vb, 4, 32), NULL gives (NULL, 4, 32));
- vertex shader float constants: 256 with hardware vertex processing, 8192 with software
  (spec §2); a MIXED device reports 256 and accepts 8192 in either mode (Wine's
  test_vertex_shader_constant, run on Windows);
- MultiplyTransform during BeginStateBlock changes the device at once and is not recorded
  (Wine's test_multiply_transform);
- render, texture-stage and sampler states store any DWORD verbatim; only their use
  interprets them (a BOOL is "nonzero");
- D3DRS_SRGBWRITEENABLE applies to Clear colours;
- both devices report D3DPMISCCAPS_CLIPTLVERTS.

Expected values come from the rules and from float64 formulas written out here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError

from device_test_helpers import present_params


def hr(fn, *args):
    try:
        fn(*args)
    except D3DError as e:
        return e.hresult
    return D3D_OK


# -- SetStreamSource(NULL) -------------------------------------------------------------------

def test_null_stream_keeps_offset_and_stride(device):
    vb = device.CreateVertexBuffer(512, 0, 0, D3DPOOL_DEFAULT)
    device.SetStreamSource(0, vb, 4, 32)
    device.SetStreamSource(0, None, 0, 0)
    assert device.GetStreamSource(0) == (None, 4, 32)
    device.SetStreamSource(0, vb, 0, 0)
    got = device.GetStreamSource(0)
    assert got == (vb, 0, 0)
    got[0].Release()
    # NULL with other values: still the last bound offset and stride
    device.SetStreamSource(3, vb, 8, 24)
    device.SetStreamSource(3, None, 4, 12)
    assert device.GetStreamSource(3) == (None, 8, 24)
    # never bound: (NULL, 0, 0)
    assert device.GetStreamSource(5) == (None, 0, 0)
    assert vb.Release() == 0


def test_null_stream_offset_survives_a_state_block(device):
    vb = device.CreateVertexBuffer(512, 0, 0, D3DPOOL_MANAGED)
    device.SetStreamSource(1, vb, 12, 20)
    device.SetStreamSource(1, None, 0, 0)
    sb = device.CreateStateBlock(D3DSBT_ALL)
    device.SetStreamSource(1, vb, 16, 40)
    sb.Apply()
    assert device.GetStreamSource(1) == (None, 12, 20)
    sb.Release()
    vb.Release()


# -- vertex shader constants -----------------------------------------------------------------

VS_CONSTANT = [1.0, 2.0, 3.0, 4.0]


def _check_constant_bound(device, limit):
    assert device.SetVertexShaderConstantF(limit - 1, VS_CONSTANT, 1) == D3D_OK
    assert device.GetVertexShaderConstantF(limit - 1, 1) == VS_CONSTANT
    assert hr(device.SetVertexShaderConstantF, limit, VS_CONSTANT, 1) == D3DERR_INVALIDCALL
    assert hr(device.SetVertexShaderConstantF, limit - 1, VS_CONSTANT * 4, 4) == D3DERR_INVALIDCALL
    assert hr(device.GetVertexShaderConstantF, limit, 1) == D3DERR_INVALIDCALL


def test_hardware_vp_has_256_vs_constants(make_device):
    device = make_device(flags=D3DCREATE_HARDWARE_VERTEXPROCESSING)
    assert device.GetDeviceCaps().MaxVertexShaderConst == 256
    _check_constant_bound(device, 256)


def test_software_vp_has_8192_vs_constants(make_device, d3d, devtype):
    device = make_device(flags=D3DCREATE_SOFTWARE_VERTEXPROCESSING)
    assert device.GetDeviceCaps().MaxVertexShaderConst == 8192
    assert d3d.GetDeviceCaps(0, devtype).MaxVertexShaderConst == 256    # not a device's caps
    _check_constant_bound(device, 8192)
    values = np.arange(4 * 8, dtype=np.float32)
    assert device.SetVertexShaderConstantF(8184, values, 8) == D3D_OK
    assert device.GetVertexShaderConstantF(8184, 8) == values.tolist()


def test_mixed_vp_reports_256_and_accepts_8192_in_both_modes(make_device):
    """Windows (Wine's test_vertex_shader_constant): a MIXED device's caps say 256, and
    registers 256 and 8191 are accepted with software vertex processing off and on."""
    device = make_device(flags=D3DCREATE_MIXED_VERTEXPROCESSING)
    assert device.GetDeviceCaps().MaxVertexShaderConst == 256
    assert device.GetSoftwareVertexProcessing() == 0
    _check_constant_bound(device, 8192)
    assert device.SetVertexShaderConstantF(256, VS_CONSTANT, 1) == D3D_OK
    device.SetSoftwareVertexProcessing(1)
    assert device.GetDeviceCaps().MaxVertexShaderConst == 256
    _check_constant_bound(device, 8192)
    device.SetSoftwareVertexProcessing(0)
    assert device.GetVertexShaderConstantF(8191, 1) == VS_CONSTANT


# -- MultiplyTransform and state blocks ------------------------------------------------------

M1 = np.array([[2, 0, 0, 0], [0, 3, 0, 0], [0, 0, 4, 0], [1, 2, 3, 1]], dtype=np.float64)
M2 = np.array([[0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 1, 0], [5, 6, 7, 1]], dtype=np.float64)
M3 = np.diag([7.0, 7.0, 7.0, 1.0])


@pytest.mark.parametrize("state", [D3DTS_WORLD, D3DTS_VIEW, D3DTS_PROJECTION, D3DTS_TEXTURE3,
                                   D3DTS_WORLDMATRIX(200)])
def test_multiply_transform_is_not_recorded(device, state):
    device.SetTransform(state, M1)
    device.BeginStateBlock()
    device.MultiplyTransform(state, M2)
    # the device changed at once: M1 · M2
    assert np.array_equal(np.array(device.GetTransform(state)), M1 @ M2)
    sb = device.EndStateBlock()
    device.SetTransform(state, M3)
    sb.Apply()                                  # the block holds nothing for it
    assert np.array_equal(np.array(device.GetTransform(state)), M3)
    sb.Capture()
    device.SetTransform(state, M1)
    sb.Apply()
    assert np.array_equal(np.array(device.GetTransform(state)), M1)
    sb.Release()


def test_multiply_transform_uses_the_device_value_not_the_recorded_one(device):
    device.SetTransform(D3DTS_WORLD, M1)
    device.BeginStateBlock()
    device.SetTransform(D3DTS_WORLD, M3)        # recorded only: the device keeps M1
    device.MultiplyTransform(D3DTS_WORLD, M2)
    assert np.array_equal(np.array(device.GetTransform(D3DTS_WORLD)), M1 @ M2)
    sb = device.EndStateBlock()
    sb.Apply()
    assert np.array_equal(np.array(device.GetTransform(D3DTS_WORLD)), M3)
    sb.Release()


# -- verbatim state DWORDs ------------------------------------------------------------------

#: (setter, getter, leading arguments, state) for one state of each family and kind.
BOOL_STATES = [
    ("rs", (), D3DRS_ZWRITEENABLE), ("rs", (), D3DRS_ALPHABLENDENABLE),
    ("rs", (), D3DRS_SRGBWRITEENABLE), ("rs", (), D3DRS_LIGHTING),
    ("rs", (), D3DRS_SCISSORTESTENABLE), ("rs", (), D3DRS_TWOSIDEDSTENCILMODE),
    ("ss", (0,), D3DSAMP_SRGBTEXTURE), ("ss", (257,), D3DSAMP_SRGBTEXTURE),
    ("tss", (2,), D3DTSS_COLOROP), ("tss", (7,), D3DTSS_TEXCOORDINDEX),
    ("ss", (3,), D3DSAMP_ADDRESSU), ("rs", (), D3DRS_CULLMODE),
]


def _set(device, family, lead, state, value):
    return {"rs": device.SetRenderState, "ss": device.SetSamplerState,
            "tss": device.SetTextureStageState}[family](*lead, state, value)


def _get(device, family, lead, state):
    return {"rs": device.GetRenderState, "ss": device.GetSamplerState,
            "tss": device.GetTextureStageState}[family](*lead, state)


@pytest.mark.parametrize("family,lead,state", BOOL_STATES)
@pytest.mark.parametrize("value", [100, 2, 0xFFFFFFFF, 0x80000000, 1, 0])
def test_state_dwords_are_stored_verbatim(device, family, lead, state, value):
    assert _set(device, family, lead, state, value) == D3D_OK
    assert _get(device, family, lead, state) == value


def test_sampler_srgbtexture_100_reads_back_100(device):
    device.SetSamplerState(0, D3DSAMP_SRGBTEXTURE, 100)
    assert device.GetSamplerState(0, D3DSAMP_SRGBTEXTURE) == 100


def test_verbatim_states_survive_state_blocks(device):
    device.BeginStateBlock()
    device.SetRenderState(D3DRS_ZWRITEENABLE, 100)
    device.SetSamplerState(4, D3DSAMP_SRGBTEXTURE, 7)
    sb = device.EndStateBlock()
    sb.Apply()
    assert device.GetRenderState(D3DRS_ZWRITEENABLE) == 100
    assert device.GetSamplerState(4, D3DSAMP_SRGBTEXTURE) == 7
    sb.Release()


def _pixel(device, x, y):
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    lr = bb.LockRect(None, D3DLOCK_READONLY)
    px = bytes(lr.pBits[y, 4 * x:4 * x + 4])
    bb.UnlockRect()
    bb.Release()
    return px


def test_a_nonzero_bool_state_acts_as_true(device):
    """SCISSORTESTENABLE = 100 clips Clear like TRUE does (spec §11.5)."""
    from pyd3d9.structs import RECT
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
    device.SetScissorRect(RECT(0, 0, 8, 8))
    device.SetRenderState(D3DRS_SCISSORTESTENABLE, 100)
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF00FF00, 1.0, 0)
    assert _pixel(device, 7, 7) == bytes([0, 0xFF, 0, 0xFF])
    assert _pixel(device, 8, 7) == bytes([0, 0, 0, 0xFF])


def _tl_quad(color):
    """Two pretransformed triangles covering the 64×48 back buffer, XYZRHW | DIFFUSE."""
    import struct
    corners = [(0, 0), (64, 0), (0, 48), (64, 0), (64, 48), (0, 48)]
    return b"".join(struct.pack("<4fI", x, y, 0.5, 1.0, color) for x, y in corners)


def test_alpha_blend_enable_100_blends_like_1(device):
    """The same pixels as with TRUE: SRCALPHA/INVSRCALPHA of 0x80FF0000 over 0xFF0000FF."""
    def draw(enable):
        device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
        device.SetRenderState(D3DRS_ALPHABLENDENABLE, enable)
        device.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPHA)
        device.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_INVSRCALPHA)
        device.SetRenderState(D3DRS_LIGHTING, 0)
        device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
        device.BeginScene()
        device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, _tl_quad(0x80FF0000), 20)
        device.EndScene()
        return _pixel(device, 10, 10)
    # a = 128/255: red = a·1 → 128; blue = (1 − a)·1 → 127; alpha = a·a + (1 − a)·1 =
    # 0.750004 → 191 (each ·255 + 0.5, truncated). Bytes B, G, R, A.
    assert draw(1) == bytes([127, 0, 128, 191])
    assert draw(100) == bytes([127, 0, 128, 191])
    assert draw(0) == bytes([0, 0, 0xFF, 0x80])


# -- SRGBWRITEENABLE on Clear ----------------------------------------------------------------

def _srgb_byte(v: int) -> int:
    """sRGB encoding of the UNORM8 value v, in float64, then the UNORM write rule."""
    c = v / 255.0
    s = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1.0 / 2.4) - 0.055
    return int(math.floor(min(max(s, 0.0), 1.0) * 255.0 + 0.5))


def test_srgb_formula_reference_values():
    assert _srgb_byte(0x7F) == 0xBB and _srgb_byte(0) == 0 and _srgb_byte(255) == 255


def test_srgb_clear_of_grey(device):
    device.SetRenderState(D3DRS_SRGBWRITEENABLE, 1)
    device.Clear(0, None, D3DCLEAR_TARGET, 0x407F7F7F, 1.0, 0)
    assert _pixel(device, 0, 0) == bytes([0xBB, 0xBB, 0xBB, 0x40])     # alpha stays linear
    assert _pixel(device, 63, 47) == bytes([0xBB, 0xBB, 0xBB, 0x40])
    device.SetRenderState(D3DRS_SRGBWRITEENABLE, 0)
    device.Clear(0, None, D3DCLEAR_TARGET, 0x407F7F7F, 1.0, 0)
    assert _pixel(device, 0, 0) == bytes([0x7F, 0x7F, 0x7F, 0x40])


def test_srgb_clear_every_channel_value(device):
    """All 256 values of each channel, three per Clear (R, G, B differ), against float64."""
    device.SetRenderState(D3DRS_SRGBWRITEENABLE, 100)        # nonzero: TRUE
    for i in range(0, 256):
        r, g, b = i, (i + 85) % 256, (i + 170) % 256
        device.Clear(0, None, D3DCLEAR_TARGET, D3DCOLOR_ARGB(i, r, g, b), 1.0, 0)
        assert _pixel(device, 5, 5) == bytes([_srgb_byte(b), _srgb_byte(g), _srgb_byte(r), i]), i


def test_srgb_clear_matches_an_srgb_draw(device):
    """Clear and a pixel write of the same colour agree (one sRGB formula on both paths)."""
    device.SetRenderState(D3DRS_SRGBWRITEENABLE, 1)
    device.SetRenderState(D3DRS_LIGHTING, 0)
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF7F3F1F, 1.0, 0)
    cleared = _pixel(device, 3, 3)
    device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    device.BeginScene()
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, _tl_quad(0xFF7F3F1F), 20)
    device.EndScene()
    assert _pixel(device, 3, 3) == cleared == bytes([_srgb_byte(0x1F), _srgb_byte(0x3F),
                                                     _srgb_byte(0x7F), 0xFF])


def test_srgb_clear_leaves_depth_alone(make_device):
    device = make_device(AutoDepthStencilFormat=D3DFMT_D16_LOCKABLE)
    device.SetRenderState(D3DRS_SRGBWRITEENABLE, 1)
    device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF7F7F7F, 0.5, 0)
    ds = device.GetDepthStencilSurface()
    lr = ds.LockRect(None, D3DLOCK_READONLY)
    assert int(lr.pBits[0, :2].view(np.uint16)[0]) == 32768     # floor(0.5 · 65535 + 0.5)
    ds.UnlockRect()
    ds.Release()
    assert _pixel(device, 0, 0) == bytes([0xBB, 0xBB, 0xBB, 0xFF])


# -- caps: CLIPTLVERTS --------------------------------------------------------------------------

def test_both_devices_report_cliptlverts(device, d3d, devtype):
    assert D3DPMISCCAPS_CLIPTLVERTS == 0x200
    assert device.GetDeviceCaps().PrimitiveMiscCaps & 0x200 == 0x200
    assert d3d.GetDeviceCaps(0, devtype).PrimitiveMiscCaps & 0x200 == 0x200
