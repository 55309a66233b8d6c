"""REF and HAL report the same D3DCAPS9 except for the fields that describe the device type,
and both report the values of the spec's §2 table.

Why: the REF-vs-HAL promise (spec §2, binding decision) is that any scene one device accepts
the other accepts and draws identically; every cap that changes what a legal scene draws or
which calls succeed (point size, primitive and index limits, FVF caps, streams, texture
limits, clip planes, shader versions and constants, blend/stencil/texture-op caps …) must
therefore be equal. The allowed differences are listed here, short and explicit, and the
expected values are the spec table copied out, independent of `pyd3d9.caps`.
"""

from __future__ import annotations

import dataclasses

import pytest

from pyd3d9.constants import (D3D_SDK_VERSION, D3DCREATE_HARDWARE_VERTEXPROCESSING,
                              D3DCREATE_MIXED_VERTEXPROCESSING,
                              D3DCREATE_SOFTWARE_VERTEXPROCESSING, D3DDEVTYPE_HAL, D3DDEVTYPE_REF,
                              D3DFMT_A8R8G8B8, D3DSWAPEFFECT_DISCARD)
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from pyd3d9.structs import D3DCAPS9, D3DPRESENT_PARAMETERS

#: The only fields allowed to differ between REF and HAL.
DEVICE_TYPE_FIELDS = {"DeviceType", "DevCaps"}
#: ... and within DevCaps only these bits: HWTRANSFORMANDLIGHT, HWRASTERIZATION, PUREDEVICE.
DEVICE_TYPE_DEVCAPS_BITS = 0x00010000 | 0x00080000 | 0x00100000


def _flat(caps: D3DCAPS9) -> dict:
    """Every field, the nested VS20Caps / PS20Caps structures field by field."""
    out = {}
    for f in dataclasses.fields(caps):
        value = getattr(caps, f.name)
        if dataclasses.is_dataclass(value):
            for sub in dataclasses.fields(value):
                out[f"{f.name}.{sub.name}"] = getattr(value, sub.name)
        else:
            out[f.name] = value
    return out


def _assert_agree(ref: D3DCAPS9, hal: D3DCAPS9) -> None:
    r, h = _flat(ref), _flat(hal)
    assert r.keys() == h.keys()
    assert len(r) == 69 - 2 + 4 + 5            # 69 fields, VS20Caps and PS20Caps expanded
    differing = {name for name in r if r[name] != h[name]}
    assert differing <= DEVICE_TYPE_FIELDS, {n: (r[n], h[n]) for n in differing - DEVICE_TYPE_FIELDS}
    assert (r["DeviceType"], h["DeviceType"]) == (D3DDEVTYPE_REF, D3DDEVTYPE_HAL)
    assert r["DevCaps"] & ~DEVICE_TYPE_DEVCAPS_BITS == h["DevCaps"] & ~DEVICE_TYPE_DEVCAPS_BITS


def test_direct3d9_caps_of_ref_and_hal_agree():
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    _assert_agree(d3d.GetDeviceCaps(0, D3DDEVTYPE_REF), d3d.GetDeviceCaps(0, D3DDEVTYPE_HAL))


@pytest.mark.parametrize("flags", [D3DCREATE_SOFTWARE_VERTEXPROCESSING,
                                   D3DCREATE_HARDWARE_VERTEXPROCESSING,
                                   D3DCREATE_MIXED_VERTEXPROCESSING])
def test_device_caps_of_ref_and_hal_agree(flags):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    caps = []
    for devtype in (D3DDEVTYPE_REF, D3DDEVTYPE_HAL):
        pp = D3DPRESENT_PARAMETERS(BackBufferWidth=8, BackBufferHeight=8,
                                   BackBufferFormat=D3DFMT_A8R8G8B8, SwapEffect=D3DSWAPEFFECT_DISCARD,
                                   Windowed=1)
        device = d3d.CreateDevice(0, devtype, None, flags, pp)
        caps.append(device.GetDeviceCaps())
        assert device.Release() == 0
    _assert_agree(*caps)


def test_the_agreement_check_catches_a_difference():
    """The comparison is not vacuous: a changed limit or a changed non-type DevCaps bit fails."""
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    ref, hal = d3d.GetDeviceCaps(0, D3DDEVTYPE_REF), d3d.GetDeviceCaps(0, D3DDEVTYPE_HAL)
    for field, value in (("MaxPointSize", 64.0), ("FVFCaps", 0x8), ("DevCaps", hal.DevCaps ^ 0x20)):
        changed = dataclasses.replace(hal, **{field: value})
        with pytest.raises(AssertionError):
            _assert_agree(ref, changed)
    hal.PS20Caps.NumTemps = 12
    with pytest.raises(AssertionError):
        _assert_agree(ref, hal)


# -- the spec §2 table ---------------------------------------------------------------------------

#: d3d9-spec.md §2 "Suggested caps", the values both devices share ("same" in the HAL column,
#: MaxUserClipPlanes 8, the top of the HAL's 6-8).
SPEC_TABLE = {
    "PrimitiveMiscCaps": 0x1FCFF2, "RasterCaps": 0x7772191,
    "ZCmpCaps": 0xFF, "AlphaCmpCaps": 0xFF, "SrcBlendCaps": 0x3FFF, "DestBlendCaps": 0x3FFF,
    "StencilCaps": 0x1FF, "TextureOpCaps": 0x3FFFFFF,
    "TextureCaps": 0x1EC05, "TextureAddressCaps": 0x3F,
    "TextureFilterCaps": 0x7030700, "CubeTextureFilterCaps": 0x7030700,
    "VolumeTextureFilterCaps": 0x7030700,
    "MaxTextureWidth": 8192, "MaxTextureHeight": 8192, "MaxVolumeExtent": 2048,
    "MaxTextureRepeat": 8192, "MaxTextureAspectRatio": 8192, "MaxAnisotropy": 16,
    "MaxVertexW": 1e10, "GuardBandLeft": -32768.0, "GuardBandTop": -32768.0,
    "GuardBandRight": 32768.0, "GuardBandBottom": 32768.0,
    "FVFCaps": 0x100008, "MaxTextureBlendStages": 8, "MaxSimultaneousTextures": 8,
    "VertexProcessingCaps": 0x17B, "MaxActiveLights": 8, "MaxUserClipPlanes": 8,
    "MaxVertexBlendMatrices": 4, "MaxVertexBlendMatrixIndex": 255, "MaxPointSize": 256.0,
    "MaxPrimitiveCount": 0x555555, "MaxVertexIndex": 0xFFFFFF,
    "MaxStreams": 16, "MaxStreamStride": 508,
    "VertexShaderVersion": 0xFFFE0300, "MaxVertexShaderConst": 256,
    "PixelShaderVersion": 0xFFFF0300, "PixelShader1xMaxValue": 8.0,
    "DevCaps2": 0x51, "DeclTypes": 0x3FF, "NumSimultaneousRTs": 4,
    "StretchRectFilterCaps": 0x03000300, "VertexTextureFilterCaps": 0x03000300,
    "VS20Caps.Caps": 1, "VS20Caps.DynamicFlowControlDepth": 24, "VS20Caps.NumTemps": 32,
    "VS20Caps.StaticFlowControlDepth": 4,
    "PS20Caps.Caps": 0x1F, "PS20Caps.DynamicFlowControlDepth": 24, "PS20Caps.NumTemps": 32,
    "PS20Caps.StaticFlowControlDepth": 4, "PS20Caps.NumInstructionSlots": 512,
    "MaxVShaderInstructionsExecuted": 65535, "MaxPShaderInstructionsExecuted": 65535,
    "MaxVertexShader30InstructionSlots": 32768, "MaxPixelShader30InstructionSlots": 32768,
    "PresentationIntervals": 0x80000001, "ShadeCaps": 0x84208, "LineCaps": 0x1F,
    "Caps2": 0x60020000, "Caps3": 0x320,
}

#: DevCaps: the table's HAL 0x19BFF0; REF 0xBFF0 plus HWTRANSFORMANDLIGHT (0x10000), the one
#: documented departure (pyd3d9/caps.py): without it CreateDevice would refuse
#: D3DCREATE_HARDWARE_VERTEXPROCESSING on REF, which HAL accepts.
SPEC_DEVCAPS = {D3DDEVTYPE_REF: 0xBFF0 | 0x10000, D3DDEVTYPE_HAL: 0x19BFF0}


@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def test_caps_are_the_spec_table(devtype):
    caps = _flat(Direct3DCreate9(D3D_SDK_VERSION).GetDeviceCaps(0, devtype))
    wrong = {name: (caps[name], want) for name, want in SPEC_TABLE.items() if caps[name] != want}
    assert not wrong
    assert caps["DevCaps"] == SPEC_DEVCAPS[devtype]
    assert caps["PrimitiveMiscCaps"] & 0x200          # D3DPMISCCAPS_CLIPTLVERTS
