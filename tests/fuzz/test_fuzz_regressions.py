"""One regression test per bug the fuzz tests found: each input used to escape as a Python
exception (TypeError, ValueError, OverflowError, MemoryError) and now raises INVALIDCALL
naming the argument, leaving the device working."""

from __future__ import annotations

import numpy as np
import pytest

from fuzz_helpers import DEVTYPES, green_triangle, make_device, pixel, still_works
from pyd3d9 import *  # noqa: F403
from pyd3d9.errors import InvalidCallError

ARRAY = np.array([1, 2])  # has __index__, but raises TypeError from it

# Draws outside BeginScene/EndScene are accepted with a warning (spec §11.5); not the subject here.
pytestmark = pytest.mark.filterwarnings("ignore:.*outside BeginScene")


def _invalid(call, *args, words=()):
    with pytest.raises(InvalidCallError) as e:
        call(*args)
    assert e.value.hresult == D3DERR_INVALIDCALL
    for w in words:
        assert w in str(e.value), f"{w!r} not in {e.value}"


@pytest.fixture(params=DEVTYPES)
def device(request):
    d = make_device(request.param)
    d.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
    yield d
    still_works(d)


def test_array_as_integer_argument(device):
    """check_uint / Format / FVF / vertex elements / present parameters used `__index__()`
    unguarded: TypeError 'only integer scalar arrays can be converted'."""
    _invalid(device.CreateTexture, ARRAY, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED,
             words=("Width",))
    _invalid(device.CreateTexture, 8, 8, 1, 0, ARRAY, D3DPOOL_MANAGED, words=("Format",))
    _invalid(device.CreateOffscreenPlainSurface, 8, 8, ARRAY, D3DPOOL_SCRATCH, words=("Format",))
    _invalid(device.CreateVertexBuffer, 48, 0, ARRAY, D3DPOOL_MANAGED, words=("FVF",))
    _invalid(device.SetFVF, ARRAY, words=("FVF",))
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_MANAGED)
    _invalid(vb.Lock, ARRAY, 0, 0, words=("OffsetToLock",))
    vb.Release()
    _invalid(device.CreateVertexDeclaration,
             [D3DVERTEXELEMENT9(0, ARRAY, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_POSITIONT, 0),
              D3DDECL_END()], words=("element 0", "Offset"))
    _invalid(device.CreateAdditionalSwapChain,
             D3DPRESENT_PARAMETERS(Windowed=True, SwapEffect=D3DSWAPEFFECT_DISCARD,
                                   BackBufferWidth=ARRAY, BackBufferHeight=8),
             words=("BackBufferWidth",))


def test_array_as_enum_argument(device):
    """`x not in (a, b)` / `x != 0` on an array: ValueError 'truth value ... is ambiguous'."""
    query = device.CreateQuery(D3DQUERYTYPE_EVENT)
    _invalid(query.Issue, ARRAY, words=("dwIssueFlags",))
    _invalid(query.GetData, None, ARRAY, words=("dwGetDataFlags",))
    query.Release()
    _invalid(device.GetSwapChain, ARRAY, words=("iSwapChain",))
    _invalid(device.GetBackBuffer, ARRAY, 0, 0, words=("iSwapChain",))
    _invalid(device.GetBackBuffer, 0, 0, ARRAY, words=("Type",))
    _invalid(device.SetGammaRamp, 0, ARRAY, device.GetGammaRamp(0), words=("Flags",))
    _invalid(device.CreateIndexBuffer, 12, 0, ARRAY, D3DPOOL_MANAGED, words=("Format",))
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    _invalid(device.DrawIndexedPrimitiveUP, D3DPT_TRIANGLELIST, 0, 3, 1,
             np.array([0, 1, 2], np.uint16), ARRAY, green_triangle(), 20,
             words=("IndexDataFormat",))


def test_array_as_bool_argument(device):
    """bool(array): ValueError. BOOLs are integers (nonzero = TRUE), as in C."""
    _invalid(device.LightEnable, 0, ARRAY, words=("LightEnable", "Enable", "BOOL"))
    _invalid(device.SetSoftwareVertexProcessing, ARRAY, words=("bSoftware",))
    _invalid(device.ShowCursor, ARRAY, words=("bShow",))
    _invalid(device.SetDialogBoxMode, ARRAY, words=("bEnableDialogs",))
    _invalid(device.CreateRenderTarget, 8, 8, D3DFMT_A8R8G8B8, 0, 0, ARRAY, words=("Lockable",))
    _invalid(device.CreateDepthStencilSurface, 8, 8, D3DFMT_D24S8, 0, 0, ARRAY,
             words=("Discard",))
    assert device.LightEnable(3, 2) == D3D_OK and device.GetLightEnable(3) != 0
    assert device.LightEnable(3, np.bool_(False)) == D3D_OK and device.GetLightEnable(3) == 0
    rt = device.CreateRenderTarget(8, 8, D3DFMT_A8R8G8B8, 0, 0, np.int32(1))
    rt.LockRect(None, 0)  # Lockable = 1 made it lockable
    rt.UnlockRect()
    rt.Release()


def test_object_array_as_vertex_data(device):
    """The UP calls viewed an object array as uint8: TypeError from numpy."""
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    _invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, 1, np.array([object()] * 15), 20,
             words=("pVertexStreamZeroData", "object"))
    _invalid(device.DrawIndexedPrimitiveUP, D3DPT_TRIANGLELIST, 0, 3, 1,
             np.array([0, 1, 2], object), D3DFMT_INDEX16, green_triangle(), 20,
             words=("pIndexData",))


@pytest.mark.parametrize("indices, fmt, shown", [
    ([0, 1, -1], D3DFMT_INDEX16, "pIndexData[2] = -1"),          # was OverflowError
    ([0, 1, 70000], D3DFMT_INDEX16, "pIndexData[2] = 70000"),    # was OverflowError
    ([0, 1, 2**32], D3DFMT_INDEX32, "pIndexData[2] = 4294967296"),
    (["a", 1, 2], D3DFMT_INDEX16, "pIndexData[0] = 'a'"),        # was ValueError
    ([0, None, 2], D3DFMT_INDEX32, "pIndexData[1] = None"),      # was TypeError
    ([0, 1.5, 2], D3DFMT_INDEX16, "pIndexData[1] = 1.5"),        # was silently truncated to 1
])
def test_index_list_entries(device, indices, fmt, shown):
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    _invalid(device.DrawIndexedPrimitiveUP, D3DPT_TRIANGLELIST, 0, 3, 1, indices, fmt,
             green_triangle(), 20, words=(shown,))
    device.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, [0, 1, 2], fmt, green_triangle(), 20)
    assert pixel(device, 1, 1) == (0, 255, 0)


def test_rect_sides_that_are_not_longs(device):
    """SetScissorRect and Clear ran int() on each side: OverflowError for inf, and a float was
    silently truncated. Surface rects and boxes called int() on arrays: TypeError."""
    device.SetScissorRect(RECT(1, 2, 3, 4))
    for bad in (float("inf"), float("nan"), 1.5, 2**31, ARRAY):
        _invalid(device.SetScissorRect, RECT(bad, 0, 8, 8), words=("SetScissorRect", "pRect"))
        assert device.GetScissorRect() == RECT(1, 2, 3, 4)
        _invalid(device.Clear, 1, [D3DRECT(bad, 0, 4, 4)], D3DCLEAR_TARGET, 0, 1.0, 0,
                 words=("pRects[0]",))
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    _invalid(tex.LockRect, 0, RECT(ARRAY, 0, 4, 4), 0, words=("pRect", "non-integer"))
    vol = device.CreateVolumeTexture(4, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    _invalid(vol.LockBox, 0, D3DBOX(0, 0, 2, 2, ARRAY, 2), 0, words=("pBox", "non-integer"))
    tex.Release()
    vol.Release()


@pytest.mark.parametrize("field, value, words", [
    ("BackBufferWidth", 2**32 - 1, ("BackBufferWidth", "MaxTextureWidth")),  # was MemoryError
    ("BackBufferHeight", 100000, ("BackBufferHeight", "MaxTextureHeight")),
    ("BackBufferWidth", -8, ("BackBufferWidth", "32-bit unsigned")),
    ("BackBufferCount", -1, ("BackBufferCount", "32-bit unsigned")),
])
def test_present_parameters_out_of_range(device, field, value, words):
    pp = D3DPRESENT_PARAMETERS(Windowed=True, SwapEffect=D3DSWAPEFFECT_DISCARD,
                               BackBufferWidth=8, BackBufferHeight=8)
    setattr(pp, field, value)
    _invalid(device.CreateAdditionalSwapChain, pp, words=words)


def test_numpy_integer_counts_are_counts(device):
    """check_primitive took only Python ints: a count from numpy arithmetic was refused."""
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    tri = green_triangle()
    device.DrawPrimitiveUP(np.int32(D3DPT_TRIANGLELIST), np.int64(tri.size // 3), tri, 20)
    assert pixel(device, 1, 1) == (0, 255, 0)
    _invalid(device.DrawPrimitiveUP, True, 1, tri, 20, words=("PrimitiveType",))


@pytest.mark.parametrize("devtype", DEVTYPES)
def test_line_removed_by_two_clip_planes(devtype):
    """Valid input that crashed HAL (hal/clip.py, ValueError from reshape(2 * m, -1) with m == 0;
    fixed there by its owner while this suite was written): identity transforms, the far plane
    cuts the line at x = -1/3, which the user plane x >= 0 then removes. Nothing is drawn."""
    d = make_device(devtype)
    d.SetRenderState(D3DRS_LIGHTING, 0)
    d.SetRenderState(D3DRS_CLIPPLANEENABLE, 1)
    d.SetClipPlane(0, [1, 0, 0, 0])
    d.SetFVF(D3DFVF_XYZ)
    d.Clear(0, None, D3DCLEAR_TARGET, 0xFF0000FF, 1.0, 0)
    d.BeginScene()
    d.DrawPrimitiveUP(D3DPT_LINELIST, 1, np.array([[1, 0, 2], [-1, 0, 0.5]], np.float32), 12)
    d.EndScene()
    for y in range(16):
        for x in range(16):
            assert pixel(d, x, y) == (0, 0, 255)
    still_works(d)
