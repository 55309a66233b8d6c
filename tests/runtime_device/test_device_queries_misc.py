"""Queries (creation, Issue rules, GetData semantics) and the small device calls."""

from __future__ import annotations

import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError, NotAvailableError
from pyd3d9.structs import D3DGAMMARAMP


def test_create_query_support_test(device):
    for qtype in (8, 9, 10, 11, 12):
        assert device.CreateQuery(qtype, None) == D3D_OK
    for qtype in (4, 5, 6, 13, 18, 19):
        assert device.CreateQuery(qtype, None) == D3DERR_NOTAVAILABLE
        with pytest.raises(NotAvailableError):
            device.CreateQuery(qtype)
    assert device.refcount == 1


@pytest.mark.parametrize("qtype,size,initial", [
    (D3DQUERYTYPE_EVENT, 4, 1), (D3DQUERYTYPE_OCCLUSION, 4, 0), (D3DQUERYTYPE_TIMESTAMP, 8, 0),
    (D3DQUERYTYPE_TIMESTAMPDISJOINT, 4, 0), (D3DQUERYTYPE_TIMESTAMPFREQ, 8, 1_000_000_000)])
def test_query_basics(device, qtype, size, initial):
    q = device.CreateQuery(qtype)
    assert (q.GetType(), q.GetDataSize()) == (qtype, size)
    assert q.GetData(size, 0) == (S_OK, initial)
    assert q.GetData(0, D3DGETDATA_FLUSH) == (S_OK, None)
    with pytest.raises(InvalidCallError):
        q.GetData(size - 1, 0)
    with pytest.raises(InvalidCallError):
        q.Issue(3)
    assert q.GetDevice() is device and device.refcount == 3
    device.Release()
    q.Release()


def test_issue_rules(device):
    event = device.CreateQuery(D3DQUERYTYPE_EVENT)
    with pytest.raises(InvalidCallError):
        event.Issue(D3DISSUE_BEGIN)
    assert event.Issue(D3DISSUE_END) == D3D_OK
    assert event.GetData() == (S_OK, 1)
    occ = device.CreateQuery(D3DQUERYTYPE_OCCLUSION)
    assert occ.Issue(D3DISSUE_END) == D3D_OK
    assert occ.GetData() == (S_OK, 0)
    occ.Issue(D3DISSUE_BEGIN)
    assert occ.GetData() == (S_FALSE, None)
    occ.Issue(D3DISSUE_BEGIN)
    occ.Issue(D3DISSUE_END)
    assert occ.GetData() == (S_OK, 0)
    ts = device.CreateQuery(D3DQUERYTYPE_TIMESTAMP)
    ts.Issue(D3DISSUE_END)
    first = ts.GetData()[1]
    ts.Issue(D3DISSUE_END)
    assert ts.GetData()[1] >= first > 0
    for q in (event, occ, ts):
        q.Release()


def test_misc_calls(device, devtype):
    mb = 1024 * 1024
    assert device.GetAvailableTextureMem() == 511 * mb       # 512 MB minus the 24 KB frame buffers
    rt = device.CreateRenderTarget(512, 512, D3DFMT_A8R8G8B8, 0, 0, False)   # 1 MB
    assert device.GetAvailableTextureMem() == 510 * mb
    small = device.CreateTexture(4, 4, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    assert device.GetAvailableTextureMem() == 510 * mb
    managed = device.CreateTexture(1024, 1024, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert device.GetAvailableTextureMem() == 510 * mb
    for obj in (rt, small, managed):
        obj.Release()
    assert device.EvictManagedResources() == D3D_OK
    caps = device.GetDeviceCaps()
    assert caps.DeviceType == devtype
    mode = device.GetDisplayMode(0)
    assert (mode.Width, mode.Height, mode.Format) == (1920, 1080, D3DFMT_X8R8G8B8)
    rs = device.GetRasterStatus(0)
    assert (rs.InVBlank, rs.ScanLine) == (1, 0)
    ramp = device.GetGammaRamp(0)
    assert ramp.red[0] == 0 and ramp.red[255] == 65535 and ramp.blue[128] == 128 * 257
    new = D3DGAMMARAMP(red=[0] * 256, green=list(range(256)), blue=[65535] * 256)
    device.SetGammaRamp(0, D3DSGR_NO_CALIBRATION, new)
    assert device.GetGammaRamp(0).green[10] == 10
    with pytest.raises(InvalidCallError):
        device.SetGammaRamp(0, 0, D3DGAMMARAMP(red=[70000] * 256))
    assert device.ShowCursor(True) == 0 and device.ShowCursor(False) == 1
    assert device.ValidateDevice() == 1
    assert device.SetDialogBoxMode(True) == D3D_OK        # lockable back buffer
    assert device.TestCooperativeLevel() == D3D_OK
    with pytest.raises(InvalidCallError):
        device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, pSharedHandle=1)
    assert device.SetPaletteEntries(0, [(0, 0, 0, 0xFF)] * 256) == D3D_OK


def test_copies_delegate(device):
    rt = device.CreateRenderTarget(8, 8, D3DFMT_A8R8G8B8, 0, 0, False)
    sysmem = device.CreateOffscreenPlainSurface(8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert device.ColorFill(rt, None, 0xFF102030) == D3D_OK
    assert device.GetRenderTargetData(rt, sysmem) == D3D_OK
    lr = sysmem.LockRect(None, D3DLOCK_READONLY)
    assert bytes(lr.pBits[0, :4]) == bytes([0x30, 0x20, 0x10, 0xFF])
    sysmem.UnlockRect()
    bb = device.GetBackBuffer(0, 0, 0)
    assert device.StretchRect(rt, None, bb, None, D3DTEXF_POINT) == D3D_OK
    with pytest.raises(InvalidCallError):
        device.StretchRect(rt, None, bb, None, D3DTEXF_ANISOTROPIC)
    for obj in (bb, sysmem, rt):
        obj.Release()


def test_creation_methods_delegate(device):
    objs = [device.CreateCubeTexture(8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
            device.CreateVolumeTexture(4, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
            device.CreateDepthStencilSurface(8, 8, D3DFMT_D24S8, 0, 0, False),
            device.CreateIndexBuffer(16, 0, D3DFMT_INDEX32, D3DPOOL_SYSTEMMEM)]
    assert device.refcount == 5 and [o.refcount for o in objs] == [1, 1, 1, 1]
    assert [o.GetType() for o in objs] == [D3DRTYPE_CUBETEXTURE, D3DRTYPE_VOLUMETEXTURE,
                                           D3DRTYPE_SURFACE, D3DRTYPE_INDEXBUFFER]
    for name, args in (("CreateCubeTexture", (8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)),
                       ("CreateVertexBuffer", (16, 0, 0, D3DPOOL_MANAGED)),
                       ("CreateRenderTarget", (8, 8, D3DFMT_A8R8G8B8, 0, 0, False))):
        with pytest.raises(InvalidCallError):
            getattr(device, name)(*args, object())
    for o in objs:
        o.Release()
    assert device.refcount == 1


def test_update_calls_delegate(device):
    src = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dst = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    lr = src.LockRect(0, None, 0)
    lr.pBits[...] = 0x7F
    src.UnlockRect(0)
    assert device.UpdateTexture(src, dst) == D3D_OK
    assert (dst.memory.levels[0][0].bits == 0x7F).all()
    s_level, d_level = src.GetSurfaceLevel(0), dst.GetSurfaceLevel(0)
    lr = src.LockRect(0, None, 0)
    lr.pBits[...] = 0x10
    src.UnlockRect(0)
    assert device.UpdateSurface(s_level, None, d_level, None) == D3D_OK
    assert (dst.memory.levels[0][0].bits == 0x10).all()
    for o in (s_level, d_level, src, dst):
        o.Release()
