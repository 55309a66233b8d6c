"""A real pyd3d9.window.Window: frames on screen, scaling, resizing, closing.

Every test needs a display; without one (CI, SSH) they skip cleanly. Under Xvfb
(``xvfb-run python -m pytest tests/window``) they all run.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.window import CreateWindow


def _display_available() -> bool:
    try:
        import tkinter
        root = tkinter.Tk()
    except Exception:       # ImportError, or TclError: no display
        return False
    root.destroy()
    return True


pytestmark = pytest.mark.skipif(not _display_available(), reason="no display for tkinter")

RED, GREEN, BLUE, WHITE = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)
SIZE = (120, 80)    # large enough for any window manager's minimum size


@pytest.fixture
def window():
    w = CreateWindow("pyd3d9 test", *SIZE)
    yield w
    w.close()


def frame(rgb):
    """A uint8 RGBA frame from (h, w, 3) RGB; alpha 0, which a window must not show."""
    rgb = np.asarray(rgb, dtype=np.uint8)
    return np.concatenate([rgb, np.zeros(rgb.shape[:2] + (1,), np.uint8)], axis=2)


def pattern(width, height):
    """(h, w, 3) RGB in which neighbouring pixels differ."""
    y, x = np.mgrid[0:height, 0:width]
    return np.stack([(x * 37 + y * 11) % 256, (x * 5) % 256, (y * 7) % 256], axis=2).astype(np.uint8)


QUAD = np.array([[RED, GREEN, BLUE], [WHITE, BLUE, RED]], dtype=np.uint8)   # 3 x 2


def shown(window):
    """(h, w, 3) RGB of the Tk image in the client area."""
    photo, tk = str(window._photo), window._root.tk
    return np.array([[tk.call(photo, "get", x, y) for x in range(window._photo.width())]
                     for y in range(window._photo.height())], dtype=np.uint8)


def settle(window, size):
    """Pump until the client area has `size` (a resize takes a few events)."""
    for _ in range(100):
        window.pump()
        if window.client_size == size:
            return
    pytest.fail(f"client area stayed {window.client_size}, expected {size}")


def test_client_size_is_the_size_asked_for(window):
    settle(window, SIZE)
    assert window.pump() is True


def test_same_size_frame_is_shown_pixel_for_pixel(window):
    window.show_frame(frame(pattern(*SIZE)))
    window.pump()
    np.testing.assert_array_equal(shown(window), pattern(*SIZE))


def test_smaller_frame_is_scaled_nearest_to_the_client_area(window):
    window.show_frame(frame(QUAD))                          # 3 x 2 into 120 x 80: 40 x 40 blocks
    window.pump()
    np.testing.assert_array_equal(shown(window), QUAD.repeat(40, axis=0).repeat(40, axis=1))


def test_resizing_rescales_the_last_frame(window):
    window.show_frame(frame(QUAD))
    window._root.geometry("150x100")
    settle(window, (150, 100))
    np.testing.assert_array_equal(shown(window), QUAD.repeat(50, axis=0).repeat(50, axis=1))


@pytest.mark.parametrize("bad", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.float32),
                                 np.zeros((0, 4, 4), np.uint8), np.zeros((4, 4), np.uint8)])
def test_show_frame_rejects_what_is_not_uint8_rgba(window, bad):
    with pytest.raises(InvalidCallError) as info:
        window.show_frame(bad)
    assert "show_frame: rgba" in str(info.value)


def test_the_close_button_ends_the_message_loop(window):
    close_command = window._root.protocol("WM_DELETE_WINDOW")
    window._root.tk.call(close_command)         # what the title bar's close button runs
    assert window.closed is True
    assert window.pump() is False
    assert window.pump(wait=True) is False
    window.show_frame(frame(QUAD))              # a Present after the close is harmless
    window.close()                              # and closing twice too


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 screen capture")
def test_the_frame_is_on_the_x_screen(window):
    grab = pytest.importorskip("PIL.ImageGrab")
    window.show_frame(frame(pattern(*SIZE)))
    window.pump()
    canvas = window._canvas
    x, y = canvas.winfo_rootx(), canvas.winfo_rooty()
    try:
        screen = grab.grab(bbox=(x, y, x + SIZE[0], y + SIZE[1]), xdisplay=None)
    except OSError as exc:
        pytest.skip(f"no X screen capture: {exc}")
    np.testing.assert_array_equal(np.asarray(screen.convert("RGB")), pattern(*SIZE))
