"""State blocks: recording does not touch the device, Capture/Apply, the ALL/PIXEL/VERTEX sets."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError
from pyd3d9.structs import D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVIEWPORT9


def test_recording_goes_only_into_the_block(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    device.BeginStateBlock()
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    device.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD)
    device.SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR)
    device.SetTransform(D3DTS_VIEW, np.diag([2.0, 2, 2, 1]))
    device.MultiplyTransform(D3DTS_VIEW, np.diag([3.0, 1, 1, 1]))
    device.SetViewport(D3DVIEWPORT9(1, 1, 2, 2, 0.0, 1.0))
    device.SetTexture(0, tex)
    device.SetLight(2, D3DLIGHT9(Type=D3DLIGHT_DIRECTIONAL, Diffuse=D3DCOLORVALUE(1, 0, 0, 1)))
    device.LightEnable(2, True)
    device.SetFVF(D3DFVF_XYZRHW)
    device.SetVertexShaderConstantF(3, [1, 2, 3, 4], 1)
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CCW
    assert device.GetTextureStageState(0, D3DTSS_COLOROP) == D3DTOP_MODULATE
    assert device.GetSamplerState(0, D3DSAMP_MAGFILTER) == D3DTEXF_POINT
    # MultiplyTransform is the exception: it reaches the device at once (identity · diag 3)
    assert np.array_equal(np.array(device.GetTransform(D3DTS_VIEW)), np.diag([3.0, 1, 1, 1]))
    assert device.GetViewport().Width == 64
    assert device.GetTexture(0) is None
    with pytest.raises(InvalidCallError):
        device.GetLight(2)
    assert device.GetFVF() == 0
    assert device.GetVertexShaderConstantF(3, 1) == [0.0] * 4
    with pytest.raises(InvalidCallError):
        device.BeginStateBlock()
    with pytest.raises(InvalidCallError):
        device.CreateStateBlock(D3DSBT_ALL)
    sb = device.EndStateBlock()
    assert sb.refcount == 1 and device.refcount == 3
    with pytest.raises(InvalidCallError):
        device.EndStateBlock()
    sb.Apply()
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_NONE
    assert device.GetTextureStageState(0, D3DTSS_COLOROP) == D3DTOP_ADD
    assert device.GetSamplerState(0, D3DSAMP_MAGFILTER) == D3DTEXF_LINEAR
    # the block holds the SetTransform only, not the product
    assert np.array_equal(np.array(device.GetTransform(D3DTS_VIEW)), np.diag([2.0, 2, 2, 1]))
    assert device.GetViewport().Width == 2
    got = device.GetTexture(0)
    assert got is tex
    got.Release()
    assert device.GetLightEnable(2) == 128
    assert device.GetFVF() == D3DFVF_XYZRHW
    assert device.GetVertexShaderConstantF(3, 1) == [1.0, 2.0, 3.0, 4.0]
    # only the recorded states: ZFUNC was not recorded
    device.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    sb.Apply()
    assert device.GetRenderState(D3DRS_ZFUNC) == D3DCMP_ALWAYS


def test_capture_rereads_recorded_states(device):
    device.BeginStateBlock()
    device.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
    sb = device.EndStateBlock()
    device.SetRenderState(D3DRS_FILLMODE, D3DFILL_POINT)
    device.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
    sb.Capture()
    device.SetRenderState(D3DRS_FILLMODE, D3DFILL_SOLID)
    device.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_GOURAUD)
    sb.Apply()
    assert device.GetRenderState(D3DRS_FILLMODE) == D3DFILL_POINT
    assert device.GetRenderState(D3DRS_SHADEMODE) == D3DSHADE_GOURAUD


def _change_everything(device):
    device.SetRenderState(D3DRS_ZFUNC, D3DCMP_NEVER)          # pixel
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)         # vertex
    device.SetRenderState(D3DRS_FOGSTART, 0.5)                # both
    device.SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADD)           # pixel
    device.SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 5)              # both
    device.SetSamplerState(2, D3DSAMP_ADDRESSU, D3DTADDRESS_CLAMP)       # pixel
    device.SetSamplerState(2, D3DSAMP_DMAPOFFSET, 7)                     # vertex
    device.SetTransform(D3DTS_WORLD, np.diag([5.0, 5, 5, 1]))            # all only
    device.SetViewport(D3DVIEWPORT9(0, 0, 8, 8, 0.0, 1.0))               # all only
    device.SetMaterial(D3DMATERIAL9(Power=3.0))                          # all only
    device.SetVertexShaderConstantF(0, [9, 9, 9, 9], 1)                  # vertex
    device.SetPixelShaderConstantF(0, [8, 8, 8, 8], 1)                   # pixel
    device.SetFVF(D3DFVF_XYZ)                                            # vertex
    device.LightEnable(0, True)                                          # vertex


def _snapshot(device):
    return (device.GetRenderState(D3DRS_ZFUNC), device.GetRenderState(D3DRS_CULLMODE),
            device.GetRenderState(D3DRS_FOGSTART),
            device.GetTextureStageState(1, D3DTSS_COLOROP),
            device.GetTextureStageState(1, D3DTSS_TEXCOORDINDEX),
            device.GetSamplerState(2, D3DSAMP_ADDRESSU), device.GetSamplerState(2, D3DSAMP_DMAPOFFSET),
            float(np.array(device.GetTransform(D3DTS_WORLD))[0, 0]), device.GetViewport().Width,
            device.GetMaterial().Power, device.GetVertexShaderConstantF(0, 1)[0],
            device.GetPixelShaderConstantF(0, 1)[0], device.GetFVF(), device.GetLightEnable(0))


# Which of the 14 probes of _snapshot each block type restores: ZFUNC (pixel), CULLMODE
# (vertex), FOGSTART (both), COLOROP (pixel), TEXCOORDINDEX (both), ADDRESSU (pixel),
# DMAPOFFSET (vertex), world, viewport, material (all only), VS constant (vertex), PS constant
# (pixel), FVF (vertex), light enable (vertex).
@pytest.mark.parametrize("sbt,restored", [
    (D3DSBT_ALL, [1] * 14),
    (D3DSBT_PIXELSTATE, [1, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 1, 0, 0]),
    (D3DSBT_VERTEXSTATE, [0, 1, 1, 0, 1, 0, 1, 0, 0, 0, 1, 0, 1, 1]),
])
def test_predefined_sets(device, sbt, restored):
    device.LightEnable(0, False)
    defaults = _snapshot(device)
    sb = device.CreateStateBlock(sbt)
    _change_everything(device)
    changed = _snapshot(device)
    assert all(d != c for d, c in zip(defaults, changed))
    sb.Apply()
    expected = tuple(d if r else c for d, c, r in zip(defaults, changed, restored))
    assert _snapshot(device) == expected
    sb.Release()


def test_capture_of_all_block_picks_up_new_lights(device):
    sb = device.CreateStateBlock(D3DSBT_ALL)
    device.LightEnable(4, True)
    sb.Capture()
    device.LightEnable(4, False)
    sb.Apply()
    assert device.GetLightEnable(4) == 128
    with pytest.raises(InvalidCallError):
        device.BeginStateBlock() or sb.Capture()
    device.EndStateBlock().Release()
    sb.Release()
