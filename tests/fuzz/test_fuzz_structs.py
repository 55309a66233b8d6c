"""Junk in the fields of the structures the API takes: every field of a D3DVIEWPORT9, RECT,
D3DRECT, D3DBOX, POINT, D3DLIGHT9, D3DMATERIAL9, D3DCLIPSTATUS9, D3DVERTEXELEMENT9 and
D3DPRESENT_PARAMETERS is set, one at a time, to each junk value (and the whole structure is
replaced by one). The call must succeed or raise a D3DError, a failed call must leave the state
it would have set unchanged, and the device must still clear and draw."""

from __future__ import annotations

import dataclasses

import pytest

from fuzz_helpers import DEVTYPES, JUNK, Objects, make_device, outcome, still_works
from pyd3d9 import *  # noqa: F403
from pyd3d9.errors import D3DError

FIELD_JUNK = JUNK + (-2**31, 2**31, 1e30, -1e30, float("-inf"), 10**6)


def _unlock_all(o) -> None:
    for undo in (lambda: o.tex.UnlockRect(0), o.sysmem.UnlockRect, lambda: o.vol.UnlockBox(0)):
        try:
            undo()
        except D3DError:
            pass


def _bytes(surface) -> bytes:
    """The surface's memory, to check that a refused copy or fill wrote nothing."""
    lr = surface.LockRect(None, D3DLOCK_READONLY)
    data = lr.pBits.tobytes()
    surface.UnlockRect()
    return data


#: name -> (device, objects -> (call taking the struct, getter of what it changes or None),
#:          valid struct factory)
CASES = {
    "SetViewport": (lambda d, o: (d.SetViewport, d.GetViewport),
                    lambda: D3DVIEWPORT9(0, 0, 16, 16, 0.0, 1.0)),
    "SetScissorRect": (lambda d, o: (d.SetScissorRect, d.GetScissorRect), lambda: RECT(0, 0, 8, 8)),
    "SetLight": (lambda d, o: (lambda s: d.SetLight(0, s), lambda: d.GetLight(0)),
                 lambda: D3DLIGHT9(Type=D3DLIGHT_SPOT, Range=10.0, Direction=D3DVECTOR(0, 0, 1),
                                   Theta=0.5, Phi=1.0, Falloff=1.0, Attenuation0=1.0)),
    "SetMaterial": (lambda d, o: (d.SetMaterial, d.GetMaterial), D3DMATERIAL9),
    "SetClipStatus": (lambda d, o: (d.SetClipStatus, d.GetClipStatus),
                      lambda: D3DCLIPSTATUS9(0, 0)),
    "Clear.pRects": (lambda d, o: (lambda s: d.Clear(1, [s], D3DCLEAR_TARGET, 0, 1.0, 0), None),
                     lambda: D3DRECT(0, 0, 4, 4)),
    "Texture.LockRect": (lambda d, o: (lambda s: o.tex.LockRect(0, s, 0), None),
                         lambda: RECT(0, 0, 4, 4)),
    "Surface.LockRect": (lambda d, o: (lambda s: o.sysmem.LockRect(s, 0), None),
                         lambda: RECT(0, 0, 4, 4)),
    "VolumeTexture.LockBox": (lambda d, o: (lambda s: o.vol.LockBox(0, s, 0), None),
                              lambda: D3DBOX(0, 0, 2, 2, 0, 2)),
    "ColorFill.pRect": (lambda d, o: (lambda s: d.ColorFill(o.plain, s, 0xFF00FF00),
                                      lambda: _bytes(o.plain)),
                        lambda: RECT(0, 0, 4, 4)),
    "StretchRect.pSourceRect": (lambda d, o: (lambda s: d.StretchRect(o.rt, s, o.rt,
                                                                      RECT(4, 4, 8, 8), 0),
                                            lambda: _bytes(o.rt)),
                                lambda: RECT(0, 0, 4, 4)),
    "StretchRect.pDestRect": (lambda d, o: (lambda s: d.StretchRect(o.rt, RECT(0, 0, 4, 4), o.rt,
                                                                    s, D3DTEXF_LINEAR),
                                          lambda: _bytes(o.rt)),
                              lambda: RECT(4, 4, 8, 8)),
    "UpdateSurface.pSourceRect": (lambda d, o: (lambda s: d.UpdateSurface(o.sysmem, s, o.plain,
                                                                          POINT(1, 1)),
                                                lambda: _bytes(o.plain)),
                                  lambda: RECT(0, 0, 4, 4)),
    "UpdateSurface.pDestPoint": (lambda d, o: (lambda s: d.UpdateSurface(o.sysmem,
                                                                         RECT(0, 0, 4, 4),
                                                                         o.plain, s),
                                               lambda: _bytes(o.plain)),
                                 lambda: POINT(1, 1)),
    "AddDirtyRect": (lambda d, o: (o.tex.AddDirtyRect, None), lambda: RECT(0, 0, 1, 1)),
    "Present.pSourceRect": (lambda d, o: (lambda s: d.Present(s, None, None, None), None),
                            lambda: RECT(0, 0, 8, 8)),
    "Present.pDestRect": (lambda d, o: (lambda s: d.Present(None, s, None, None), None),
                          lambda: RECT(0, 0, 8, 8)),
    "CreateVertexDeclaration": (lambda d, o: (lambda e: d.CreateVertexDeclaration(
                                    [e, D3DDECL_END()]), None),
                                lambda: D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT4, 0,
                                                          D3DDECLUSAGE_POSITIONT, 0)),
    "CreateAdditionalSwapChain": (lambda d, o: (d.CreateAdditionalSwapChain, None),
                                  lambda: D3DPRESENT_PARAMETERS(Windowed=True,
                                                                SwapEffect=D3DSWAPEFFECT_DISCARD,
                                                                BackBufferWidth=8,
                                                                BackBufferHeight=8)),
}


def _release(result) -> None:
    for obj in result if isinstance(result, tuple) else (result,):
        if hasattr(obj, "Release") and hasattr(obj, "AddRef"):
            obj.Release()


@pytest.mark.parametrize("devtype", DEVTYPES)
@pytest.mark.parametrize("name", list(CASES))
def test_every_field_with_junk(devtype, name):
    device = make_device(devtype)
    objects = Objects(device)
    factory, make_valid = CASES[name]
    call, getter = factory(device, objects)
    fields = [f.name for f in dataclasses.fields(make_valid())]
    if getter:
        call(make_valid())  # so that a getter of state has a value to compare with
    candidates = [(f, j) for f in fields for j in FIELD_JUNK] + [(None, j) for j in JUNK]
    for field, junk in candidates:
        if field is None:
            arg = junk
        else:
            arg = make_valid()
            setattr(arg, field, junk)
        before = repr(getter()) if getter else None
        results = []
        if outcome(lambda a: results.append(call(a)), arg) == "error" and getter:
            assert repr(getter()) == before, f"{name}: {field}={junk!r} failed but changed things"
        for r in results:
            _release(r)
        _unlock_all(objects)
    still_works(device)
