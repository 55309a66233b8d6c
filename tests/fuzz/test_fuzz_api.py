"""Table-driven fuzzing of the public API: every argument of the common methods, one at a
time, replaced by each value of JUNK. Each call must succeed or raise a D3DError; afterwards
the device must still clear and draw exactly (fuzz_helpers.still_works)."""

from __future__ import annotations

import numpy as np
import pytest

from fuzz_helpers import DEVTYPES, JUNK, Objects, make_device, outcome, still_works
from pyd3d9 import *  # noqa: F403
from pyd3d9.errors import D3DError

#: name -> (device, objects -> callable; valid arguments, or device, objects -> them).
#: Arguments are replaced one at a time.
TABLE = {
    "SetRenderState": (lambda d, o: d.SetRenderState, (D3DRS_ZENABLE, 1)),
    "SetRenderState_float": (lambda d, o: d.SetRenderState, (D3DRS_POINTSIZE, 2.0)),
    "SetTransform": (lambda d, o: d.SetTransform, (D3DTS_WORLD, np.eye(4))),
    "MultiplyTransform": (lambda d, o: d.MultiplyTransform, (D3DTS_VIEW, np.eye(4))),
    "SetViewport": (lambda d, o: d.SetViewport, (D3DVIEWPORT9(0, 0, 16, 16, 0.0, 1.0),)),
    "SetScissorRect": (lambda d, o: d.SetScissorRect, (RECT(0, 0, 8, 8),)),
    "Clear": (lambda d, o: d.Clear, (1, [D3DRECT(0, 0, 4, 4)], D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER,
                                      0xFF00FF00, 1.0, 0)),
    "CreateTexture": (lambda d, o: d.CreateTexture, (8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED,
                                                     None)),
    "CreateVolumeTexture": (lambda d, o: d.CreateVolumeTexture,
                            (4, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)),
    "CreateCubeTexture": (lambda d, o: d.CreateCubeTexture,
                          (4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)),
    "CreateVertexBuffer": (lambda d, o: d.CreateVertexBuffer, (48, 0, D3DFVF_XYZ, D3DPOOL_MANAGED,
                                                               None)),
    "CreateIndexBuffer": (lambda d, o: d.CreateIndexBuffer, (12, 0, D3DFMT_INDEX16,
                                                             D3DPOOL_MANAGED, None)),
    "CreateRenderTarget": (lambda d, o: d.CreateRenderTarget, (8, 8, D3DFMT_A8R8G8B8, 0, 0, True,
                                                               None)),
    "CreateDepthStencilSurface": (lambda d, o: d.CreateDepthStencilSurface,
                                  (8, 8, D3DFMT_D24S8, 0, 0, True, None)),
    "CreateOffscreenPlainSurface": (lambda d, o: d.CreateOffscreenPlainSurface,
                                    (8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)),
    "VertexBuffer.Lock": (lambda d, o: o.vb.Lock, (0, 0, 0)),
    "IndexBuffer.Lock": (lambda d, o: o.ib.Lock, (2, 4, D3DLOCK_READONLY)),
    "Texture.LockRect": (lambda d, o: o.tex.LockRect, (1, RECT(0, 0, 2, 2), 0)),
    "CubeTexture.LockRect": (lambda d, o: o.cube.LockRect, (0, 0, RECT(0, 0, 4, 4), 0)),
    "Surface.LockRect": (lambda d, o: o.sysmem.LockRect, (RECT(0, 0, 4, 4), 0)),
    "VolumeTexture.LockBox": (lambda d, o: o.vol.LockBox, (0, D3DBOX(0, 0, 2, 2, 0, 2), 0)),
    "SetStreamSource": (lambda d, o: d.SetStreamSource, lambda d, o: (0, o.vb, 0, 20)),
    "SetStreamSourceFreq": (lambda d, o: d.SetStreamSourceFreq, (0, 1)),
    "SetFVF": (lambda d, o: d.SetFVF, (D3DFVF_XYZRHW,)),
    "CreateVertexDeclaration": (lambda d, o: d.CreateVertexDeclaration,
                                ([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT4, 0,
                                                    D3DDECLUSAGE_POSITIONT, 0), D3DDECL_END()],)),
    "SetIndices": (lambda d, o: d.SetIndices, lambda d, o: (o.ib,)),
    "SetTexture": (lambda d, o: d.SetTexture, lambda d, o: (0, o.tex)),
    "SetSamplerState": (lambda d, o: d.SetSamplerState, (0, D3DSAMP_MINFILTER, D3DTEXF_POINT)),
    "SetTextureStageState": (lambda d, o: d.SetTextureStageState, (0, D3DTSS_COLOROP,
                                                                   D3DTOP_SELECTARG1)),
    "SetLight": (lambda d, o: d.SetLight, (0, D3DLIGHT9(Type=D3DLIGHT_POINT, Range=10.0))),
    "LightEnable": (lambda d, o: d.LightEnable, (0, True)),
    "SetMaterial": (lambda d, o: d.SetMaterial, (D3DMATERIAL9(),)),
    "SetClipPlane": (lambda d, o: d.SetClipPlane, (0, [0.0, 0.0, 1.0, 0.0])),
    "StretchRect": (lambda d, o: d.StretchRect,
                    lambda d, o: (o.rt, RECT(0, 0, 4, 4), o.rt, RECT(4, 4, 8, 8), D3DTEXF_NONE)),
    "ColorFill": (lambda d, o: d.ColorFill, lambda d, o: (o.plain, RECT(0, 0, 4, 4), 0xFF00FF00)),
    "UpdateSurface": (lambda d, o: d.UpdateSurface,
                      lambda d, o: (o.sysmem, RECT(0, 0, 4, 4), o.plain, POINT(1, 1))),
    "UpdateTexture": (lambda d, o: d.UpdateTexture, lambda d, o: (o.systex, o.deftex)),
    "GetRenderTargetData": (lambda d, o: d.GetRenderTargetData, lambda d, o: (o.rt, o.sysmem)),
    "CreateVertexShader": (lambda d, o: d.CreateVertexShader,
                           (b"\x01\x01\xfe\xff\xff\xff\x00\x00",)),
    "CreatePixelShader": (lambda d, o: d.CreatePixelShader, (b"\x01\x01\xff\xff\xff\xff\x00\x00",)),
    "SetVertexShaderConstantF": (lambda d, o: d.SetVertexShaderConstantF, (0, [0.0] * 4, 1)),
    "SetPixelShaderConstantI": (lambda d, o: d.SetPixelShaderConstantI, (0, [0] * 4, 1)),
    "SetVertexShaderConstantB": (lambda d, o: d.SetVertexShaderConstantB, (0, [1], 1)),
    "GetVertexShaderConstantF": (lambda d, o: d.GetVertexShaderConstantF, (0, 1)),
    "Present": (lambda d, o: d.Present, (None, None, None, None)),
    "CreateQuery": (lambda d, o: d.CreateQuery, (D3DQUERYTYPE_EVENT,)),
    "Query.Issue": (lambda d, o: o.query.Issue, (D3DISSUE_END,)),
    "Query.GetData": (lambda d, o: o.query.GetData, (None, D3DGETDATA_FLUSH)),
    "GetBackBuffer": (lambda d, o: d.GetBackBuffer, (0, 0, D3DBACKBUFFER_TYPE_MONO)),
    "GetRenderTarget": (lambda d, o: d.GetRenderTarget, (0,)),
    "Texture.GetSurfaceLevel": (lambda d, o: o.tex.GetSurfaceLevel, (0,)),
    "Texture.SetLOD": (lambda d, o: o.tex.SetLOD, (1,)),
    "Texture.AddDirtyRect": (lambda d, o: o.tex.AddDirtyRect, (RECT(0, 0, 1, 1),)),
    "CubeTexture.GetCubeMapSurface": (lambda d, o: o.cube.GetCubeMapSurface, (0, 0)),
    "CreateStateBlock": (lambda d, o: d.CreateStateBlock, (D3DSBT_ALL,)),
    "SetNPatchMode": (lambda d, o: d.SetNPatchMode, (0.0,)),
    "SetClipStatus": (lambda d, o: d.SetClipStatus, (D3DCLIPSTATUS9(0, 0),)),
    "SetGammaRamp": (lambda d, o: d.SetGammaRamp, lambda d, o: (0, 0, d.GetGammaRamp(0))),
    "SetSoftwareVertexProcessing": (lambda d, o: d.SetSoftwareVertexProcessing, (True,)),
    "DrawPrimitive": (lambda d, o: d.DrawPrimitive, (D3DPT_TRIANGLELIST, 0, 1)),
    "DrawIndexedPrimitive": (lambda d, o: d.DrawIndexedPrimitive,
                             (D3DPT_TRIANGLELIST, 0, 0, 3, 0, 1)),
    "DrawPrimitiveUP": (lambda d, o: d.DrawPrimitiveUP,
                        (D3DPT_TRIANGLELIST, 1, np.zeros((3, 5), np.float32), 20)),
    "DrawIndexedPrimitiveUP": (lambda d, o: d.DrawIndexedPrimitiveUP,
                               (D3DPT_TRIANGLELIST, 0, 3, 1, np.array([0, 1, 2], np.uint16),
                                D3DFMT_INDEX16, np.zeros((3, 5), np.float32), 20)),
    "Reset": (lambda d, o: d.Reset, (D3DPRESENT_PARAMETERS(Windowed=True,
                                                           SwapEffect=D3DSWAPEFFECT_DISCARD,
                                                           BackBufferWidth=16,
                                                           BackBufferHeight=16),)),
}


def _release(result) -> None:
    """Drop what a successful Create*/Get* returned, so that leaks do not pile up."""
    for obj in result if isinstance(result, tuple) else (result,):
        if hasattr(obj, "Release") and hasattr(obj, "AddRef"):
            obj.Release()


@pytest.mark.parametrize("devtype", DEVTYPES)
@pytest.mark.parametrize("name", [n for n in TABLE if n != "Reset"])
def test_every_argument_with_junk(devtype, name):
    device = make_device(devtype)
    objects = Objects(device)
    factory, valid = TABLE[name]
    call = factory(device, objects)
    if callable(valid):
        valid = valid(device, objects)
    for i in range(len(valid)):
        for junk in JUNK:
            args = list(valid)
            args[i] = junk
            results = []
            outcome(lambda *a: results.append(call(*a)), *args)
            for r in results:
                _release(r)
            for lockable in (objects.vb, objects.ib, objects.sysmem):
                while True:  # undo a lock a junk value happened to make valid
                    try:
                        lockable.Unlock() if hasattr(lockable, "Unlock") else lockable.UnlockRect()
                    except D3DError:
                        break
    still_works(device)


@pytest.mark.parametrize("devtype", DEVTYPES)
def test_reset_with_junk(devtype):
    """Reset is fed junk with no DEFAULT-pool resource alive, so each call really validates pp."""
    device = make_device(devtype)
    for junk in JUNK:
        outcome(device.Reset, junk)
        if device.TestCooperativeLevel() != D3D_OK:
            device.Reset(D3DPRESENT_PARAMETERS(Windowed=True, SwapEffect=D3DSWAPEFFECT_DISCARD,
                                               BackBufferWidth=16, BackBufferHeight=16,
                                               BackBufferFormat=D3DFMT_X8R8G8B8,
                                               EnableAutoDepthStencil=True,
                                               AutoDepthStencilFormat=D3DFMT_D24S8,
                                               Flags=D3DPRESENTFLAG_LOCKABLE_BACKBUFFER))
    still_works(device)
