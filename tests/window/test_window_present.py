"""pyd3d9.window without a display: the front-buffer conversion Present hands a window, the
client-size lookup, argument checks, the no-display error, and headless samples not needing
tkinter at all."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from pyd3d9.constants import D3DFMT_A8R8G8B8, D3DFMT_R5G6B5, D3DFMT_X8R8G8B8
from pyd3d9.errors import D3DERR_INVALIDCALL, InvalidCallError
from pyd3d9.memory import SurfaceMemory
from pyd3d9.window import (NO_DISPLAY_MESSAGE, CreateWindow, NoDisplayError, client_size_of,
                           present_to_window)


class FakeWindow:
    """Records every frame shown on it, as a real Window would display it."""

    client_size = (7, 5)

    def __init__(self):
        self.frames = []

    def show_frame(self, rgba):
        self.frames.append(rgba)


def surface(fmt, width, height, pixel_bytes):
    """A SurfaceMemory whose rows are the given per-pixel byte strings, pitch padded by 4."""
    bpp = len(pixel_bytes[0][0])
    pitch = width * bpp + 4
    bits = np.full((height, pitch), 0xEE, dtype=np.uint8)
    for y, row in enumerate(pixel_bytes):
        bits[y, :width * bpp] = np.frombuffer(b"".join(row), dtype=np.uint8)
    return SurfaceMemory(fmt, width, height, pitch, bits)


def test_a8r8g8b8_front_buffer_reaches_the_window_as_rgba():
    # A8R8G8B8 pixels are the bytes B, G, R, A.
    front = surface(D3DFMT_A8R8G8B8, 2, 2, [[b"\x01\x02\x03\x04", b"\xff\x00\x00\x80"],
                                            [b"\x00\xff\x00\xff", b"\x10\x20\x30\x00"]])
    window = FakeWindow()
    assert present_to_window(window, front) is True
    (frame,) = window.frames
    assert frame.dtype == np.uint8 and frame.shape == (2, 2, 4)
    assert frame.tolist() == [[[3, 2, 1, 4], [0, 0, 255, 128]],
                              [[0, 255, 0, 255], [48, 32, 16, 0]]]


def test_x8r8g8b8_shows_opaque_whatever_the_x_byte():
    front = surface(D3DFMT_X8R8G8B8, 2, 1, [[b"\xff\x00\x00\x00", b"\x00\x80\xff\x12"]])
    window = FakeWindow()
    present_to_window(window, front)
    assert window.frames[0].tolist() == [[[0, 0, 255, 255], [255, 128, 0, 255]]]


def test_r5g6b5_is_expanded_by_the_unorm_rule():
    # 0xF800 is pure red (31/31), 0x07E0 pure green, 0x0010 is blue 16/31 -> 132.
    front = surface(D3DFMT_R5G6B5, 3, 1, [[b"\x00\xf8", b"\xe0\x07", b"\x10\x00"]])
    window = FakeWindow()
    present_to_window(window, front)
    assert window.frames[0].tolist() == [[[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 132, 255]]]


@pytest.mark.parametrize("target", [None, object(), 0x1234])
def test_targets_without_show_frame_are_left_alone(target):
    front = surface(D3DFMT_X8R8G8B8, 1, 1, [[b"\x00\x00\x00\x00"]])
    assert present_to_window(target, front) is False


def test_client_size_of_a_window_and_of_a_missing_one():
    assert client_size_of(FakeWindow(), (640, 480)) == (7, 5)
    assert client_size_of(None, (640, 480)) == (640, 480)
    assert client_size_of(0x1234, (640, 480)) == (640, 480)


@pytest.mark.parametrize("width, height", [(0, 10), (10, -1), (2.5, 10), (True, 10), ("300", 300)])
def test_create_window_rejects_bad_sizes_before_touching_the_display(width, height):
    with pytest.raises(InvalidCallError) as info:
        CreateWindow("bad", width, height)
    assert info.value.hresult == D3DERR_INVALIDCALL
    assert "CreateWindow" in str(info.value)


def test_no_display_is_a_clear_runtime_error(monkeypatch):
    tkinter = pytest.importorskip("tkinter")

    def no_display(*args, **kwargs):
        raise tkinter.TclError("no display name and no $DISPLAY environment variable")

    monkeypatch.setattr(tkinter, "Tk", no_display)
    with pytest.raises(NoDisplayError) as info:
        CreateWindow("D3D Tutorial", 300, 300)
    assert isinstance(info.value, RuntimeError)
    assert str(info.value).startswith(NO_DISPLAY_MESSAGE)


@pytest.mark.parametrize("name", ["tut01_createdevice", "tut02_vertices", "tut03_matrices"])
def test_sample_window_without_display_exits_with_the_message(monkeypatch, name):
    tkinter = pytest.importorskip("tkinter")
    from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample

    def no_display(*args, **kwargs):
        raise tkinter.TclError("no display")

    monkeypatch.setattr(tkinter, "Tk", no_display)
    module = load_sample(DEFAULT_SAMPLES / f"{name}.py")
    with pytest.raises(SystemExit) as info:
        module.main(["--window", "--size", "8x8"])
    assert str(info.value) == f"{name[:5]}: {NO_DISPLAY_MESSAGE} (no display)"
    assert module.g_pd3dDevice is None and module.g_pD3D is None


def test_headless_samples_never_import_tkinter(tmp_path):
    script = textwrap.dedent(f"""
        import sys
        from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample
        for name in ("tut01_createdevice", "tut02_vertices", "tut03_matrices"):
            paths = load_sample(DEFAULT_SAMPLES / (name + ".py")).main(
                ["--out", {str(tmp_path)!r}, "--size", "16x16"])
            assert paths, name
        import pyd3d9.window
        print(sorted(m for m in sys.modules if m.split(".")[0] in ("tkinter", "_tkinter")))
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
