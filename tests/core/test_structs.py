"""pyd3d9.structs: C field order, positional/keyword construction, zero defaults, D3DMATRIX
views and the argument coercions."""

import dataclasses

import numpy as np
import pytest

from pyd3d9.constants import D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, D3DLIGHT_POINT
from pyd3d9.errors import D3DERR_INVALIDCALL, InvalidCallError
from pyd3d9.structs import (
    D3DADAPTER_IDENTIFIER9, D3DCAPS9, D3DCOLORVALUE, D3DDEVINFO_RESOURCEMANAGER, D3DGAMMARAMP,
    D3DLIGHT9, D3DLOCKED_BOX, D3DLOCKED_RECT, D3DMATERIAL9, D3DMATRIX, D3DPRESENT_PARAMETERS,
    D3DPSHADERCAPS2_0, D3DRECT, D3DSURFACE_DESC, D3DVECTOR, D3DVERTEXELEMENT9, D3DVIEWPORT9,
    D3DVSHADERCAPS2_0, RECT, as_color_value, as_matrix, as_vector,
)

# d3d9caps.h, struct _D3DCAPS9, in declaration order.
CAPS9_FIELDS = [
    "DeviceType", "AdapterOrdinal", "Caps", "Caps2", "Caps3", "PresentationIntervals",
    "CursorCaps", "DevCaps", "PrimitiveMiscCaps", "RasterCaps", "ZCmpCaps", "SrcBlendCaps",
    "DestBlendCaps", "AlphaCmpCaps", "ShadeCaps", "TextureCaps", "TextureFilterCaps",
    "CubeTextureFilterCaps", "VolumeTextureFilterCaps", "TextureAddressCaps",
    "VolumeTextureAddressCaps", "LineCaps", "MaxTextureWidth", "MaxTextureHeight",
    "MaxVolumeExtent", "MaxTextureRepeat", "MaxTextureAspectRatio", "MaxAnisotropy", "MaxVertexW",
    "GuardBandLeft", "GuardBandTop", "GuardBandRight", "GuardBandBottom", "ExtentsAdjust",
    "StencilCaps", "FVFCaps", "TextureOpCaps", "MaxTextureBlendStages", "MaxSimultaneousTextures",
    "VertexProcessingCaps", "MaxActiveLights", "MaxUserClipPlanes", "MaxVertexBlendMatrices",
    "MaxVertexBlendMatrixIndex", "MaxPointSize", "MaxPrimitiveCount", "MaxVertexIndex",
    "MaxStreams", "MaxStreamStride", "VertexShaderVersion", "MaxVertexShaderConst",
    "PixelShaderVersion", "PixelShader1xMaxValue", "DevCaps2", "MaxNpatchTessellationLevel",
    "Reserved5", "MasterAdapterOrdinal", "AdapterOrdinalInGroup", "NumberOfAdaptersInGroup",
    "DeclTypes", "NumSimultaneousRTs", "StretchRectFilterCaps", "VS20Caps", "PS20Caps",
    "VertexTextureFilterCaps", "MaxVShaderInstructionsExecuted", "MaxPShaderInstructionsExecuted",
    "MaxVertexShader30InstructionSlots", "MaxPixelShader30InstructionSlots",
]

FIELD_ORDERS = [
    (D3DCAPS9, CAPS9_FIELDS),
    (D3DVSHADERCAPS2_0, ["Caps", "DynamicFlowControlDepth", "NumTemps", "StaticFlowControlDepth"]),
    (D3DPSHADERCAPS2_0, ["Caps", "DynamicFlowControlDepth", "NumTemps", "StaticFlowControlDepth",
                         "NumInstructionSlots"]),
    (D3DPRESENT_PARAMETERS, ["BackBufferWidth", "BackBufferHeight", "BackBufferFormat",
                             "BackBufferCount", "MultiSampleType", "MultiSampleQuality", "SwapEffect",
                             "hDeviceWindow", "Windowed", "EnableAutoDepthStencil",
                             "AutoDepthStencilFormat", "Flags", "FullScreen_RefreshRateInHz",
                             "PresentationInterval"]),
    (D3DLIGHT9, ["Type", "Diffuse", "Specular", "Ambient", "Position", "Direction", "Range",
                 "Falloff", "Attenuation0", "Attenuation1", "Attenuation2", "Theta", "Phi"]),
    (D3DMATERIAL9, ["Diffuse", "Ambient", "Specular", "Emissive", "Power"]),
    (D3DSURFACE_DESC, ["Format", "Type", "Usage", "Pool", "MultiSampleType", "MultiSampleQuality",
                       "Width", "Height"]),
    (D3DADAPTER_IDENTIFIER9, ["Driver", "Description", "DeviceName", "DriverVersion", "VendorId",
                              "DeviceId", "SubSysId", "Revision", "DeviceIdentifier", "WHQLLevel"]),
    (D3DVERTEXELEMENT9, ["Stream", "Offset", "Type", "Method", "Usage", "UsageIndex"]),
    (D3DMATRIX, [f"_{r}{c}" for r in range(1, 5) for c in range(1, 5)]),
]


@pytest.mark.parametrize("cls,names", FIELD_ORDERS, ids=lambda v: getattr(v, "__name__", ""))
def test_field_order_matches_header(cls, names):
    assert [f.name for f in dataclasses.fields(cls)] == names


def test_caps9_defaults_are_zero_with_fresh_nested_caps():
    a, b = D3DCAPS9(), D3DCAPS9()
    assert a.MaxTextureWidth == 0 and a.MaxVertexW == 0.0
    assert a.VS20Caps == D3DVSHADERCAPS2_0(0, 0, 0, 0)
    assert a.PS20Caps == D3DPSHADERCAPS2_0(0, 0, 0, 0, 0)
    a.PS20Caps.NumTemps = 32
    assert b.PS20Caps.NumTemps == 0


def test_positional_and_keyword_construction_agree():
    assert D3DVIEWPORT9(0, 0, 64, 32, 0.0, 1.0) == D3DVIEWPORT9(X=0, Y=0, Width=64, Height=32,
                                                                MinZ=0.0, MaxZ=1.0)
    assert D3DRECT(1, 2, 3, 4) == D3DRECT(x1=1, y1=2, x2=3, y2=4)
    assert RECT(1, 2, 3, 4).bottom == 4
    e = D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0)
    assert (e.Offset, e.Type, e.Usage) == (12, 2, 0)
    assert D3DVERTEXELEMENT9(0, 12, 2, 0, 0, 0) != D3DVERTEXELEMENT9(0, 16, 2, 0, 0, 0)


def test_present_parameters_defaults():
    pp = D3DPRESENT_PARAMETERS()
    assert pp.hDeviceWindow is None
    assert (pp.BackBufferWidth, pp.Windowed, pp.SwapEffect, pp.PresentationInterval) == (0, 0, 0, 0)
    pp.Windowed = 1
    assert D3DPRESENT_PARAMETERS(Windowed=1) == pp


def test_misspelt_field_raises():
    pp = D3DPRESENT_PARAMETERS()
    with pytest.raises(AttributeError):
        pp.BackBufferWidht = 640


def test_nested_defaults_are_independent():
    a, b = D3DLIGHT9(), D3DLIGHT9()
    a.Diffuse.r = 1.0
    a.Position.z = 5.0
    assert b.Diffuse == D3DCOLORVALUE(0.0, 0.0, 0.0, 0.0)
    assert b.Position == D3DVECTOR(0.0, 0.0, 0.0)
    light = D3DLIGHT9(D3DLIGHT_POINT, D3DCOLORVALUE(1, 1, 1, 1), Range=10.0)
    assert light.Type == 1 and light.Diffuse.g == 1 and light.Range == 10.0 and light.Specular.r == 0.0
    assert D3DMATERIAL9().Power == 0.0


def test_gamma_ramp_and_resource_manager_tables():
    ramp = D3DGAMMARAMP()
    assert len(ramp.red) == len(ramp.green) == len(ramp.blue) == 256 and set(ramp.red) == {0}
    ramp.red[5] = 1
    assert D3DGAMMARAMP().red[5] == 0
    assert len(D3DDEVINFO_RESOURCEMANAGER().stats) == 8


def test_lock_structs():
    assert D3DLOCKED_RECT() == D3DLOCKED_RECT(0, None)
    box = D3DLOCKED_BOX(16, 256, None)
    assert (box.RowPitch, box.SlicePitch, box.pBits) == (16, 256, None)


def test_adapter_identifier_driver_version_halves():
    ident = D3DADAPTER_IDENTIFIER9(DriverVersion=0x0006000E000A1234)
    assert ident.DriverVersionHighPart == 0x0006000E
    assert ident.DriverVersionLowPart == 0x000A1234
    assert ident.DeviceIdentifier.int == 0


def test_matrix_defaults_rows_and_array():
    m = D3DMATRIX()
    assert np.array_equal(np.asarray(m), np.zeros((4, 4), np.float32))
    m = D3DMATRIX(*range(1, 17))
    assert m._23 == 7 and m.m[1][2] == 7 and m.m[3][0] == 13
    a = np.asarray(m)
    assert a.dtype == np.float32 and a.shape == (4, 4) and a[3, 3] == 16.0
    m.m[3][0] = 42.0
    assert m._41 == 42.0
    m.m = np.eye(4)
    assert m == D3DMATRIX.identity()
    with pytest.raises(IndexError):
        m.m[4]


def test_matrix_from_array():
    src = np.arange(16, dtype=np.float64).reshape(4, 4)
    m = D3DMATRIX.from_array(src)
    assert m._12 == 1.0 and m._44 == 15.0
    assert D3DMATRIX.from_array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) == D3DMATRIX.identity()


class _HasArray:
    """Stands in for a D3DXMATRIX: anything exposing __array__."""

    def __array__(self, dtype=None, copy=None):
        return np.full((4, 4), 2.0)


@pytest.mark.parametrize("value", [
    D3DMATRIX(*([2.0] * 16)), _HasArray(), [2.0] * 16, [[2.0] * 4] * 4, np.full(16, 2, np.int32),
])
def test_as_matrix_accepts(value):
    a = as_matrix(value)
    assert a.dtype == np.float32 and a.shape == (4, 4)
    assert np.array_equal(a, np.full((4, 4), 2.0, np.float32))


def test_as_matrix_copies():
    src = np.eye(4, dtype=np.float32)
    a = as_matrix(src)
    a[0, 0] = 9.0
    assert src[0, 0] == 1.0


@pytest.mark.parametrize("value", [None, [1.0] * 15, np.zeros((3, 3)), "matrix", [[1, 2], [3, 4]], 1.0])
def test_as_matrix_rejects_with_invalidcall(value):
    with pytest.raises(InvalidCallError) as info:
        as_matrix(value, "pMatrix")
    assert info.value.hresult == D3DERR_INVALIDCALL
    assert "pMatrix" in info.value.message


class _XColor:
    def __init__(self):
        self.r, self.g, self.b, self.a = 0.25, 0.5, 0.75, 1.0


def test_as_color_value():
    expected = D3DCOLORVALUE(0.25, 0.5, 0.75, 1.0)
    assert as_color_value(expected) == expected and as_color_value(expected) is not expected
    assert as_color_value(_XColor()) == expected
    assert as_color_value((0.25, 0.5, 0.75, 1.0)) == expected
    assert as_color_value(np.array([0.25, 0.5, 0.75, 1.0], np.float32)) == expected
    with pytest.raises(InvalidCallError, match="Diffuse"):
        as_color_value((1.0, 1.0, 1.0), "Diffuse")
    with pytest.raises(InvalidCallError):
        as_color_value(None)


def test_as_vector():
    assert as_vector(D3DVECTOR(1, 2, 3)) == D3DVECTOR(1.0, 2.0, 3.0)
    assert as_vector([1, 2, 3]) == D3DVECTOR(1.0, 2.0, 3.0)
    assert type(as_vector([1, 2, 3]).x) is float
    with pytest.raises(InvalidCallError, match="Direction"):
        as_vector([1, 2, 3, 4], "Direction")
    with pytest.raises(InvalidCallError):
        as_vector("xyz")
