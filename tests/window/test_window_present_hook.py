"""The runtime's use of windows: Present shows the frame on the destination window, a
windowed 0 × 0 back buffer takes the window's client size, and the samples' --window loops.

Display-free: the windows are recording fakes. Present picks the window as D3D9 does —
hDestWindowOverride, else the swap chain's hDeviceWindow, else the device's focus window —
and hands it the front buffer through pyd3d9.window.present_to_window.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9 import (D3D_SDK_VERSION, D3DADAPTER_DEFAULT, D3DCLEAR_TARGET, D3DCOLOR_XRGB,
                    D3DCREATE_SOFTWARE_VERTEXPROCESSING, D3DDEVTYPE_HAL, D3DFMT_X8R8G8B8,
                    D3DPRESENT_PARAMETERS, D3DSWAPEFFECT_DISCARD, Direct3DCreate9)
from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample


class FakeWindow:
    """Records the frames shown on it; `pump` says "open" `frames` times, then "closed"."""

    def __init__(self, frames=0):
        self.frames = []
        self.pumps_left = frames
        self.closed = False
        self.client_size = (8, 6)

    def show_frame(self, rgba):
        self.frames.append(np.array(rgba))

    def pump(self, wait=False):
        if self.pumps_left == 0:
            return False
        self.pumps_left -= 1
        return True

    def close(self):
        self.closed = True


@pytest.fixture
def d3d():
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    yield d3d
    d3d.Release()


def make_device(d3d, focus, device_window=None, size=(8, 6), pp=None):
    pp = pp or present_params(size, device_window)
    return d3d.CreateDevice(D3DADAPTER_DEFAULT, D3DDEVTYPE_HAL, focus, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)


def present_params(size, device_window=None):
    return D3DPRESENT_PARAMETERS(BackBufferWidth=size[0], BackBufferHeight=size[1],
                                 BackBufferFormat=D3DFMT_X8R8G8B8, SwapEffect=D3DSWAPEFFECT_DISCARD,
                                 Windowed=1, hDeviceWindow=device_window)


def present_colour(device, rgb, override=None):
    device.Clear(0, None, D3DCLEAR_TARGET, D3DCOLOR_XRGB(*rgb), 1.0, 0)
    device.Present(None, None, override, None)


def test_present_shows_the_front_buffer_on_the_focus_window(d3d):
    focus = FakeWindow()
    device = make_device(d3d, focus)
    present_colour(device, (10, 20, 30))
    present_colour(device, (200, 100, 0))
    assert [f.shape for f in focus.frames] == [(6, 8, 4), (6, 8, 4)]
    assert (focus.frames[0] == (10, 20, 30, 255)).all()
    assert (focus.frames[1] == (200, 100, 0, 255)).all()
    device.Release()


def test_device_window_wins_over_focus_and_override_over_both(d3d):
    focus, device_window, override = FakeWindow(), FakeWindow(), FakeWindow()
    device = make_device(d3d, focus, device_window)
    present_colour(device, (1, 2, 3))
    present_colour(device, (4, 5, 6), override=override)
    assert focus.frames == []
    assert len(device_window.frames) == 1 and (device_window.frames[0] == (1, 2, 3, 255)).all()
    assert len(override.frames) == 1 and (override.frames[0] == (4, 5, 6, 255)).all()
    device.Release()


def test_headless_present_still_works(d3d):
    device = make_device(d3d, None)
    present_colour(device, (1, 2, 3))
    assert device.Release() == 0


def test_windowed_zero_size_back_buffer_takes_the_client_size(d3d):
    focus, device_window = FakeWindow(), FakeWindow()
    device_window.client_size = (5, 3)
    pp = present_params((0, 0))
    device = make_device(d3d, focus, pp=pp)
    assert (pp.BackBufferWidth, pp.BackBufferHeight) == (8, 6)          # the focus window's
    pp = present_params((0, 4), device_window)
    device.Reset(pp)
    assert (pp.BackBufferWidth, pp.BackBufferHeight) == (5, 4)          # hDeviceWindow's width
    pp = present_params((0, 0))
    chain = device.CreateAdditionalSwapChain(pp)
    assert (pp.BackBufferWidth, pp.BackBufferHeight) == (8, 6)          # the device's focus window
    chain.Release()
    assert device.Release() == 0
    pp = present_params((0, 0))
    make_device(d3d, None, pp=pp).Release()
    assert (pp.BackBufferWidth, pp.BackBufferHeight) == (640, 480)      # headless default


@pytest.mark.parametrize("name, pumps, colour", [("tut01_createdevice", 0, (0, 0, 255)),
                                                ("tut02_vertices", 3, (0, 0, 255)),
                                                ("tut03_matrices", 3, (0, 0, 0))])
def test_sample_window_loop_presents_until_closed(monkeypatch, name, pumps, colour):
    module = load_sample(DEFAULT_SAMPLES / f"{name}.py")
    made = []

    def create_window(title, width, height):
        made.append((title, width, height))
        window = FakeWindow(frames=pumps)
        made.append(window)
        return window

    monkeypatch.setattr(module, "CreateWindow", create_window)
    assert module.main(["--window", "--size", "16x12"]) == []
    title, width, height = made[0]
    window = made[1]
    assert title.startswith("D3D Tutorial " + name[3:5]) and (width, height) == (16, 12)
    # tut01 renders once, then waits; tut02/03 render once per pump that found the window open.
    assert len(window.frames) == max(1, pumps)
    for f in window.frames:
        assert f.shape == (12, 16, 4) and tuple(f[0, 0]) == colour + (255,)
    assert window.closed and module.g_pd3dDevice is None and module.g_pD3D is None
