"""Shared pieces of the fuzz tests: small devices of both types, the junk values every argument
is tried with, and the check that a device still clears and draws correctly after bad input.

The rule under test (DESIGN §3): a bad argument raises a D3DError subclass, never a Python
exception from deep inside; after it the device keeps working."""

from __future__ import annotations

import signal
import warnings
from contextlib import contextmanager

import numpy as np
import pytest

from pyd3d9 import *  # noqa: F403
from pyd3d9.errors import D3DError

SIZE = 16

#: Every test runs on both devices.
DEVTYPES = [pytest.param(D3DDEVTYPE_REF, id="REF"), pytest.param(D3DDEVTYPE_HAL, id="HAL")]


class Objects:
    """The resources the table's calls need, created on one device."""

    def __init__(self, d):
        self.vb = d.CreateVertexBuffer(3 * 20, 0, D3DFVF_XYZRHW | D3DFVF_DIFFUSE, D3DPOOL_MANAGED)
        self.ib = d.CreateIndexBuffer(12, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
        self.tex = d.CreateTexture(8, 8, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
        self.vol = d.CreateVolumeTexture(4, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
        self.cube = d.CreateCubeTexture(4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
        self.rt = d.CreateRenderTarget(8, 8, D3DFMT_A8R8G8B8, 0, 0, True)
        self.sysmem = d.CreateOffscreenPlainSurface(8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
        self.plain = d.CreateOffscreenPlainSurface(8, 8, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
        self.query = d.CreateQuery(D3DQUERYTYPE_EVENT)
        self.systex = d.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
        self.deftex = d.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
        for surface in (self.rt, self.sysmem):  # a pattern, so that a stray copy shows
            lr = surface.LockRect(None, 0)
            pattern = np.arange(lr.pBits.size, dtype=np.uint32) % 251
            lr.pBits[:] = pattern.astype(np.uint8).reshape(lr.pBits.shape)
            surface.UnlockRect()
        d.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)  # so that the draws in the table are valid
        d.SetStreamSource(0, self.vb, 0, 20)
        d.SetIndices(self.ib)


#: Values a caller might pass by mistake for any argument: wrong types, out-of-range integers,
#: non-finite floats, numpy scalars and arrays, wrong-length sequences.
JUNK = (None, "x", b"abc", 1.5, -1, 2**32, 2**40, -2**40, 2**64, float("nan"), float("inf"),
        np.float32(1.0), np.int64(3), np.uint32(0xFFFFFFFF), np.bool_(True), True, [], [1, 2, 3],
        (1,) * 17, np.array([1, 2]), np.zeros((2, 2)), object())


def make_device(devtype, size: int = SIZE):
    """A windowed device with a lockable back buffer and a D24S8 auto depth buffer."""
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(Windowed=True, SwapEffect=D3DSWAPEFFECT_DISCARD,
                               BackBufferWidth=size, BackBufferHeight=size,
                               BackBufferFormat=D3DFMT_X8R8G8B8, EnableAutoDepthStencil=True,
                               AutoDepthStencilFormat=D3DFMT_D24S8,
                               Flags=D3DPRESENTFLAG_LOCKABLE_BACKBUFFER)
    return d3d.CreateDevice(D3DADAPTER_DEFAULT, devtype, None,
                            D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)


class _Hang(Exception):
    pass


def _alarm(*_):
    raise _Hang("the call did not return within the time limit")


@contextmanager
def time_limit(seconds: int):
    """A call that hangs fails the test instead of stalling the suite (SIGALRM, main thread)."""
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def outcome(call, *args):
    """Run `call(*args)`: "ok" on success, "error" on a D3DError; any other exception escapes
    (and fails the test) with the call in its message."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            with time_limit(20):
                call(*args)
        except D3DError as e:
            assert e.message, f"{call.__name__}{args!r:.200}: D3DError without a message"
            return "error"
        except Exception as e:  # noqa: BLE001 - the point of the test
            raise AssertionError(f"{getattr(call, '__name__', call)}{args!r:.200} let "
                                 f"{type(e).__name__}: {e} escape") from e
    return "ok"


def pixel(device, x: int, y: int) -> tuple[int, int, int]:
    """(R, G, B) of the back buffer at (x, y)."""
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    try:
        lr = bb.LockRect(None, D3DLOCK_READONLY)
        b, g, r = (int(c) for c in lr.pBits[y, 4 * x:4 * x + 3])
        bb.UnlockRect()
    finally:
        bb.Release()
    return r, g, b


def still_works(device) -> None:
    """After whatever happened, put the device back in a known state and check that Clear and a
    pre-transformed diffuse triangle produce the exact pixels they must."""
    while True:  # a fuzzed call may have left a scene or a state-block recording open
        try:
            device.EndScene()
        except D3DError:
            break
    try:
        device.EndStateBlock().Release()
    except D3DError:
        pass
    device.SetRenderTarget(0, _back_buffer(device))
    device.SetViewport(D3DVIEWPORT9(0, 0, SIZE, SIZE, 0.0, 1.0))
    for state, value in ((D3DRS_ZENABLE, 0), (D3DRS_CULLMODE, D3DCULL_NONE), (D3DRS_LIGHTING, 0),
                         (D3DRS_ALPHABLENDENABLE, 0), (D3DRS_ALPHATESTENABLE, 0),
                         (D3DRS_STENCILENABLE, 0), (D3DRS_SCISSORTESTENABLE, 0),
                         (D3DRS_FOGENABLE, 0), (D3DRS_FILLMODE, D3DFILL_SOLID),
                         (D3DRS_COLORWRITEENABLE, 0xF), (D3DRS_CLIPPLANEENABLE, 0),
                         (D3DRS_SHADEMODE, D3DSHADE_GOURAUD), (D3DRS_SPECULARENABLE, 0),
                         (D3DRS_SRGBWRITEENABLE, 0), (D3DRS_DITHERENABLE, 0),
                         (D3DRS_MULTISAMPLEANTIALIAS, 0), (D3DRS_TEXTUREFACTOR, 0xFFFFFFFF)):
        device.SetRenderState(state, value)
    device.SetTexture(0, None)
    device.SetVertexShader(None)
    device.SetPixelShader(None)
    device.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
    device.SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE)
    device.SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1)
    device.SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE)
    device.SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_DISABLE)
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    assert device.Clear(0, None, D3DCLEAR_TARGET, 0xFF0000FF, 1.0, 0) == D3D_OK
    assert pixel(device, SIZE - 1, SIZE - 1) == (0, 0, 255)
    device.BeginScene()
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, green_triangle(), 20)
    device.EndScene()
    assert pixel(device, 1, 1) == (0, 255, 0)          # inside the triangle
    assert pixel(device, SIZE - 1, SIZE - 1) == (0, 0, 255)  # outside it: the clear colour


def _back_buffer(device):
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    bb.Release()  # SetRenderTarget does not AddRef; the device keeps the implicit surface
    return bb


def green_triangle() -> np.ndarray:
    """XYZRHW|DIFFUSE vertices of the upper-left half of the target, opaque green."""
    v = np.zeros(3, dtype=[("pos", "<f4", 4), ("color", "<u4")])
    v["pos"] = [(0, 0, 0.5, 1), (SIZE, 0, 0.5, 1), (0, SIZE, 0.5, 1)]
    v["color"] = 0xFF00FF00
    return v
