"""DESIGN §3: every D3D9 method is spelled as in d3d9.h and keeps its in-parameters' C names
in C order (out-parameters become return values). Names the header leaves unnamed take the
documentation's (MultiplyTransform's State/pMatrix, SetLight's pLight,
DrawIndexedPrimitive's PrimitiveType). Calls by keyword with those names must work."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.runtime.buffer9 import IDirect3DIndexBuffer9, IDirect3DVertexBuffer9
from pyd3d9.runtime.device9 import IDirect3DDevice9
from pyd3d9.runtime.direct3d9 import IDirect3D9
from pyd3d9.runtime.query9 import IDirect3DQuery9
from pyd3d9.runtime.shader9 import IDirect3DPixelShader9, IDirect3DVertexShader9
from pyd3d9.runtime.stateblock9 import IDirect3DStateBlock9
from pyd3d9.runtime.surface9 import IDirect3DSurface9
from pyd3d9.runtime.swapchain9 import IDirect3DSwapChain9
from pyd3d9.runtime.texture9 import IDirect3DCubeTexture9, IDirect3DTexture9
from pyd3d9.runtime.vertexdeclaration9 import IDirect3DVertexDeclaration9
from pyd3d9.runtime.volume9 import IDirect3DVolume9
from pyd3d9.runtime.volumetexture9 import IDirect3DVolumeTexture9
from pyd3d9.structs import D3DVIEWPORT9

_IUNKNOWN = {"QueryInterface": "riid", "AddRef": "", "Release": ""}

_DIRECT3D9 = {
    "RegisterSoftwareDevice": "pInitializeFunction", "GetAdapterCount": "",
    "GetAdapterIdentifier": "Adapter Flags", "GetAdapterModeCount": "Adapter Format",
    "EnumAdapterModes": "Adapter Format Mode", "GetAdapterDisplayMode": "Adapter",
    "CheckDeviceType": "Adapter DevType AdapterFormat BackBufferFormat bWindowed",
    "CheckDeviceFormat": "Adapter DeviceType AdapterFormat Usage RType CheckFormat",
    "CheckDeviceMultiSampleType": "Adapter DeviceType SurfaceFormat Windowed MultiSampleType",
    "CheckDepthStencilMatch": "Adapter DeviceType AdapterFormat RenderTargetFormat DepthStencilFormat",
    "CheckDeviceFormatConversion": "Adapter DeviceType SourceFormat TargetFormat",
    "GetDeviceCaps": "Adapter DeviceType", "GetAdapterMonitor": "Adapter",
    "CreateDevice": "Adapter DeviceType hFocusWindow BehaviorFlags pPresentationParameters",
}

_CONSTANTS = {}
for _stage in ("Vertex", "Pixel"):
    for _kind, _count in (("F", "Vector4fCount"), ("I", "Vector4iCount"), ("B", "BoolCount")):
        _CONSTANTS[f"Set{_stage}ShaderConstant{_kind}"] = f"StartRegister pConstantData {_count}"
        _CONSTANTS[f"Get{_stage}ShaderConstant{_kind}"] = f"StartRegister {_count}"

_DEVICE = {
    "TestCooperativeLevel": "", "GetAvailableTextureMem": "", "EvictManagedResources": "",
    "GetDirect3D": "", "GetDeviceCaps": "", "GetDisplayMode": "iSwapChain",
    "GetCreationParameters": "", "SetCursorProperties": "XHotSpot YHotSpot pCursorBitmap",
    "SetCursorPosition": "X Y Flags", "ShowCursor": "bShow",
    "CreateAdditionalSwapChain": "pPresentationParameters", "GetSwapChain": "iSwapChain",
    "GetNumberOfSwapChains": "", "Reset": "pPresentationParameters",
    "Present": "pSourceRect pDestRect hDestWindowOverride pDirtyRegion",
    "GetBackBuffer": "iSwapChain iBackBuffer Type", "GetRasterStatus": "iSwapChain",
    "SetDialogBoxMode": "bEnableDialogs", "SetGammaRamp": "iSwapChain Flags pRamp",
    "GetGammaRamp": "iSwapChain",
    "CreateTexture": "Width Height Levels Usage Format Pool pSharedHandle",
    "CreateVolumeTexture": "Width Height Depth Levels Usage Format Pool pSharedHandle",
    "CreateCubeTexture": "EdgeLength Levels Usage Format Pool pSharedHandle",
    "CreateVertexBuffer": "Length Usage FVF Pool pSharedHandle",
    "CreateIndexBuffer": "Length Usage Format Pool pSharedHandle",
    "CreateRenderTarget": "Width Height Format MultiSample MultisampleQuality Lockable pSharedHandle",
    "CreateDepthStencilSurface":
        "Width Height Format MultiSample MultisampleQuality Discard pSharedHandle",
    "UpdateSurface": "pSourceSurface pSourceRect pDestinationSurface pDestPoint",
    "UpdateTexture": "pSourceTexture pDestinationTexture",
    "GetRenderTargetData": "pRenderTarget pDestSurface",
    "GetFrontBufferData": "iSwapChain pDestSurface",
    "StretchRect": "pSourceSurface pSourceRect pDestSurface pDestRect Filter",
    "ColorFill": "pSurface pRect color",
    "CreateOffscreenPlainSurface": "Width Height Format Pool pSharedHandle",
    "SetRenderTarget": "RenderTargetIndex pRenderTarget", "GetRenderTarget": "RenderTargetIndex",
    "SetDepthStencilSurface": "pNewZStencil", "GetDepthStencilSurface": "",
    "BeginScene": "", "EndScene": "", "Clear": "Count pRects Flags Color Z Stencil",
    "SetTransform": "State pMatrix", "GetTransform": "State", "MultiplyTransform": "State pMatrix",
    "SetViewport": "pViewport", "GetViewport": "", "SetMaterial": "pMaterial", "GetMaterial": "",
    "SetLight": "Index pLight", "GetLight": "Index", "LightEnable": "Index Enable",
    "GetLightEnable": "Index", "SetClipPlane": "Index pPlane", "GetClipPlane": "Index",
    "SetRenderState": "State Value", "GetRenderState": "State", "CreateStateBlock": "Type",
    "BeginStateBlock": "", "EndStateBlock": "", "SetClipStatus": "pClipStatus",
    "GetClipStatus": "", "GetTexture": "Stage", "SetTexture": "Stage pTexture",
    "GetTextureStageState": "Stage Type", "SetTextureStageState": "Stage Type Value",
    "GetSamplerState": "Sampler Type", "SetSamplerState": "Sampler Type Value",
    "ValidateDevice": "", "SetPaletteEntries": "PaletteNumber pEntries",
    "GetPaletteEntries": "PaletteNumber", "SetCurrentTexturePalette": "PaletteNumber",
    "GetCurrentTexturePalette": "", "SetScissorRect": "pRect", "GetScissorRect": "",
    "SetSoftwareVertexProcessing": "bSoftware", "GetSoftwareVertexProcessing": "",
    "SetNPatchMode": "nSegments", "GetNPatchMode": "",
    "DrawPrimitive": "PrimitiveType StartVertex PrimitiveCount",
    "DrawIndexedPrimitive":
        "PrimitiveType BaseVertexIndex MinVertexIndex NumVertices startIndex primCount",
    "DrawPrimitiveUP": "PrimitiveType PrimitiveCount pVertexStreamZeroData VertexStreamZeroStride",
    "DrawIndexedPrimitiveUP": "PrimitiveType MinVertexIndex NumVertices PrimitiveCount pIndexData "
                              "IndexDataFormat pVertexStreamZeroData VertexStreamZeroStride",
    "ProcessVertices": "SrcStartIndex DestIndex VertexCount pDestBuffer pVertexDecl Flags",
    "CreateVertexDeclaration": "pVertexElements", "SetVertexDeclaration": "pDecl",
    "GetVertexDeclaration": "", "SetFVF": "FVF", "GetFVF": "",
    "CreateVertexShader": "pFunction", "SetVertexShader": "pShader", "GetVertexShader": "",
    "SetStreamSource": "StreamNumber pStreamData OffsetInBytes Stride",
    "GetStreamSource": "StreamNumber", "SetStreamSourceFreq": "StreamNumber Setting",
    "GetStreamSourceFreq": "StreamNumber", "SetIndices": "pIndexData", "GetIndices": "",
    "CreatePixelShader": "pFunction", "SetPixelShader": "pShader", "GetPixelShader": "",
    "DrawRectPatch": "Handle pNumSegs pRectPatchInfo", "DrawTriPatch": "Handle pNumSegs pTriPatchInfo",
    "DeletePatch": "Handle",
    # ppQuery is kept so that CreateQuery(Type, None) is C's "NULL ppQuery tests support"
    "CreateQuery": "Type ppQuery",
    **_CONSTANTS,
}

_RESOURCE = {"GetDevice": "", "SetPrivateData": "refguid pData SizeOfData Flags",
             "GetPrivateData": "refguid", "FreePrivateData": "refguid",
             "SetPriority": "PriorityNew", "GetPriority": "", "PreLoad": "", "GetType": ""}
_BASE_TEXTURE = {**_RESOURCE, "SetLOD": "LODNew", "GetLOD": "", "GetLevelCount": "",
                 "SetAutoGenFilterType": "FilterType", "GetAutoGenFilterType": "",
                 "GenerateMipSubLevels": ""}
_BUFFER = {**_RESOURCE, "Lock": "OffsetToLock SizeToLock Flags", "Unlock": "", "GetDesc": ""}

_INTERFACES = [
    (IDirect3DSurface9, {**_RESOURCE, "GetContainer": "riid", "GetDesc": "",
                         "LockRect": "pRect Flags", "UnlockRect": "", "GetDC": "",
                         "ReleaseDC": "hdc"}),
    (IDirect3DTexture9, {**_BASE_TEXTURE, "GetLevelDesc": "Level", "GetSurfaceLevel": "Level",
                         "LockRect": "Level pRect Flags", "UnlockRect": "Level",
                         "AddDirtyRect": "pDirtyRect"}),
    (IDirect3DCubeTexture9, {**_BASE_TEXTURE, "GetLevelDesc": "Level",
                             "GetCubeMapSurface": "FaceType Level",
                             "LockRect": "FaceType Level pRect Flags",
                             "UnlockRect": "FaceType Level", "AddDirtyRect": "FaceType pDirtyRect"}),
    (IDirect3DVolumeTexture9, {**_BASE_TEXTURE, "GetLevelDesc": "Level", "GetVolumeLevel": "Level",
                               "LockBox": "Level pBox Flags", "UnlockBox": "Level",
                               "AddDirtyBox": "pDirtyBox"}),
    (IDirect3DVolume9, {"GetDevice": "", "SetPrivateData": "refguid pData SizeOfData Flags",
                        "GetPrivateData": "refguid", "FreePrivateData": "refguid",
                        "GetContainer": "riid", "GetDesc": "", "LockBox": "pBox Flags",
                        "UnlockBox": ""}),
    (IDirect3DVertexBuffer9, _BUFFER),
    (IDirect3DIndexBuffer9, _BUFFER),
    (IDirect3DSwapChain9, {"Present": "pSourceRect pDestRect hDestWindowOverride pDirtyRegion "
                                      "dwFlags",
                           "GetFrontBufferData": "pDestSurface", "GetBackBuffer": "iBackBuffer Type",
                           "GetRasterStatus": "", "GetDisplayMode": "", "GetDevice": "",
                           "GetPresentParameters": ""}),
    (IDirect3DStateBlock9, {"GetDevice": "", "Capture": "", "Apply": ""}),
    (IDirect3DVertexDeclaration9, {"GetDevice": "", "GetDeclaration": ""}),
    (IDirect3DVertexShader9, {"GetDevice": "", "GetFunction": ""}),
    (IDirect3DPixelShader9, {"GetDevice": "", "GetFunction": ""}),
    (IDirect3DQuery9, {"GetDevice": "", "GetType": "", "GetDataSize": "",
                       "Issue": "dwIssueFlags", "GetData": "dwSize dwGetDataFlags"}),
]


def _c_methods(cls) -> dict:
    out = {}
    for name in dir(cls):
        value = getattr(cls, name)
        if name[:1].isupper() and callable(value) and not isinstance(value, type):
            params = list(inspect.signature(value).parameters)[1:]
            out[name] = " ".join(params)
    return out


@pytest.mark.parametrize("cls, table", [(IDirect3D9, _DIRECT3D9), (IDirect3DDevice9, _DEVICE)],
                         ids=["IDirect3D9", "IDirect3DDevice9"])
def test_exact_method_sets_and_parameter_names(cls, table):
    assert _c_methods(cls) == {**_IUNKNOWN, **table}


@pytest.mark.parametrize("cls, table", _INTERFACES, ids=[c.__name__ for c, _ in _INTERFACES])
def test_resource_interfaces_have_the_header_methods(cls, table):
    got = _c_methods(cls)
    for name, params in table.items():
        assert got.get(name) == params, name


def test_calls_by_keyword_with_the_c_names(device):
    vb = device.CreateVertexBuffer(Length=48, Usage=0, FVF=D3DFVF_XYZRHW, Pool=D3DPOOL_MANAGED,
                                   pSharedHandle=None)
    ib = device.CreateIndexBuffer(Length=6, Usage=0, Format=D3DFMT_INDEX16, Pool=D3DPOOL_MANAGED)
    tex = device.CreateTexture(Width=4, Height=4, Levels=1, Usage=0, Format=D3DFMT_A8R8G8B8,
                               Pool=D3DPOOL_MANAGED, pSharedHandle=None)
    assert device.SetStreamSource(StreamNumber=0, pStreamData=vb, OffsetInBytes=0, Stride=16) == 0
    assert device.SetIndices(pIndexData=ib) == 0
    assert device.SetFVF(FVF=D3DFVF_XYZRHW) == 0
    assert device.SetTexture(Stage=0, pTexture=tex) == 0
    assert device.SetRenderState(State=D3DRS_LIGHTING, Value=0) == 0
    assert device.SetSamplerState(Sampler=0, Type=D3DSAMP_MAGFILTER, Value=D3DTEXF_LINEAR) == 0
    assert device.SetTextureStageState(Stage=0, Type=D3DTSS_COLOROP, Value=D3DTOP_SELECTARG1) == 0
    assert device.SetViewport(pViewport=D3DVIEWPORT9(0, 0, 64, 48, 0.0, 1.0)) == 0
    assert device.SetTransform(State=D3DTS_VIEW, pMatrix=np.eye(4)) == 0
    assert device.Clear(Count=0, pRects=None, Flags=D3DCLEAR_TARGET, Color=0xFF000000, Z=1.0,
                        Stencil=0) == 0
    with device.scene():
        assert device.DrawIndexedPrimitive(PrimitiveType=D3DPT_TRIANGLELIST, BaseVertexIndex=0,
                                           MinVertexIndex=0, NumVertices=3, startIndex=0,
                                           primCount=0) == 0
        assert device.DrawPrimitive(PrimitiveType=D3DPT_TRIANGLELIST, StartVertex=0,
                                    PrimitiveCount=0) == 0
    got, offset, stride = device.GetStreamSource(StreamNumber=0)
    assert (got, offset, stride) == (vb, 0, 16)
    got.Release()
    assert device.GetRenderState(State=D3DRS_LIGHTING) == 0
    view = vb.Lock(OffsetToLock=0, SizeToLock=0, Flags=0)
    assert view.shape == (48,)
    assert vb.Unlock() == 0
    lr = tex.LockRect(Level=0, pRect=None, Flags=0)
    assert lr.Pitch == 16
    assert tex.UnlockRect(Level=0) == 0
    for obj in (vb, ib, tex):
        obj.Release()
