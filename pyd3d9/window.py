"""A tiny HWND stand-in, so that a sample can be watched instead of written to a PNG.

pyd3d9 presents headlessly: `Present` fills the swap chain's front buffer and nothing more.
A `Window` is what a ported tutorial passes where C passes an `HWND` (`hFocusWindow`,
`D3DPRESENT_PARAMETERS.hDeviceWindow`, `hDestWindowOverride`); when the runtime presents to
an object with a `show_frame` method it hands it the picture through
:func:`present_to_window`, and the tutorial's PeekMessage / WM_QUIT loop becomes
``while window.pump(): Render()``.

It is built on tkinter and Pillow's ImageTk, imported only when a window is made, so headless
use never needs tkinter or a display. Decisions where Win32 is no guide:

- The size given to `CreateWindow` is the *client* area (Win32's includes the frame), so a
  sample's back buffer and its window have the same pixels.
- A frame whose size differs from the client area is scaled to it with nearest-neighbour
  sampling, so that enlarged test targets still show their exact pixels; the last frame is
  scaled again when the user resizes the window, as the desktop does with the last Present.
- Alpha is not shown: a windowed desktop displays the RGB of the presented image.
- Without a display, `CreateWindow` raises :class:`NoDisplayError`, a `RuntimeError` (not a
  `D3DError`: no D3D9 call failed, the machine simply cannot show a window).
"""

from __future__ import annotations

import time

import numpy as np

from .errors import InvalidCallError

__all__ = ["Window", "CreateWindow", "NoDisplayError", "present_to_window", "client_size_of"]

NO_DISPLAY_MESSAGE = "no display: run headless (omit --window) or set DISPLAY"

#: How long `pump(wait=True)` sleeps between looks at an empty event queue (seconds).
_WAIT_POLL = 0.01


class NoDisplayError(RuntimeError):
    """There is no display to open a window on (tkinter missing or `tkinter.Tk()` failed)."""


class Window:
    """A top-level window whose client area shows the frames presented to it."""

    def __init__(self, title: str, width: int, height: int):
        for name, value in (("width", width), ("height", height)):
            if isinstance(value, bool) or not hasattr(value, "__index__") or value.__index__() < 1:
                raise InvalidCallError(f"CreateWindow: {name} must be a positive integer, got {value!r}")
        try:
            import _tkinter
            import tkinter
            from PIL import ImageTk
        except ImportError as exc:
            raise NoDisplayError(f"{NO_DISPLAY_MESSAGE} ({exc})") from None
        try:
            root = tkinter.Tk()
        except tkinter.TclError as exc:
            raise NoDisplayError(f"{NO_DISPLAY_MESSAGE} ({exc})") from None
        self._tk_error = tkinter.TclError
        self._dont_wait = _tkinter.DONT_WAIT
        self._photo_class = ImageTk.PhotoImage
        self._root = root
        self._closed = False
        self._client_size = (int(width), int(height))
        self._frame = None      # the last presented frame, a Pillow RGB image
        self._photo = None      # the Tk image on screen (Tk needs the reference kept)
        root.title(str(title))
        root.protocol("WM_DELETE_WINDOW", self.close)
        self._canvas = tkinter.Canvas(root, width=self._client_size[0], height=self._client_size[1],
                                      highlightthickness=0, borderwidth=0, background="black")
        self._canvas.pack(fill=tkinter.BOTH, expand=True)
        self._item = self._canvas.create_image(0, 0, anchor=tkinter.NW)
        self._canvas.bind("<Configure>", self._on_configure)
        root.update()

    # -- what the runtime and the samples use ----------------------------------------------
    @property
    def client_size(self) -> tuple[int, int]:
        """(width, height) of the client area: what a windowed 0 × 0 back buffer becomes."""
        return self._client_size

    @property
    def closed(self) -> bool:
        """True once the window was closed (by the user or by `close`)."""
        return self._closed

    def show_frame(self, rgba) -> None:
        """Display a uint8 (h, w, 4) RGBA frame in the client area (scaled if sizes differ)."""
        frame = np.asarray(rgba)
        if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] != 4 or 0 in frame.shape:
            raise InvalidCallError(f"show_frame: rgba must be a uint8 (height, width, 4) array, got "
                                   f"{frame.dtype} of shape {frame.shape}")
        if self._closed:
            return
        from PIL import Image
        self._frame = Image.fromarray(np.ascontiguousarray(frame[..., :3]), "RGB")
        self._draw()

    def pump(self, wait: bool = False) -> bool:
        """Process the pending window events; False once the window has been closed.

        `wait=True` is GetMessage rather than PeekMessage: it returns only after at least
        one event (or the close), for samples that draw once and then just stay on screen.
        """
        while not self._closed:
            handled = False
            try:
                while not self._closed and self._root.tk.dooneevent(self._dont_wait):
                    handled = True
            except self._tk_error:      # the window was destroyed behind our back
                self._closed = True
            if handled or not wait:
                break
            time.sleep(_WAIT_POLL)
        return not self._closed

    def close(self) -> None:
        """Destroy the window (also what the title bar's close button does); idempotent."""
        if self._closed:
            return
        self._closed = True
        self._photo = None
        try:
            self._root.destroy()
        except self._tk_error:
            pass

    def __repr__(self) -> str:
        state = "closed" if self._closed else "%dx%d" % self._client_size
        return f"<pyd3d9.window.Window {state}>"

    # -- drawing -----------------------------------------------------------------------------
    def _draw(self) -> None:
        from PIL import Image
        image = self._frame
        if image.size != self._client_size:
            image = image.resize(self._client_size, Image.Resampling.NEAREST)
        if self._photo is not None and self._photo.width() == image.width \
                and self._photo.height() == image.height:
            self._photo.paste(image)
        else:
            self._photo = self._photo_class(image, master=self._root)
            self._canvas.itemconfigure(self._item, image=self._photo)
        self._root.update_idletasks()

    def _on_configure(self, event) -> None:
        size = (max(1, event.width), max(1, event.height))
        if size != self._client_size:
            self._client_size = size
            if self._frame is not None:
                self._draw()


def CreateWindow(lpWindowName: str, nWidth: int, nHeight: int) -> Window:
    """A shown window with an `nWidth` × `nHeight` client area, titled `lpWindowName`.

    The one-call shape of the tutorials' RegisterClassEx / CreateWindow / ShowWindow /
    UpdateWindow. Raises NoDisplayError when no display is available.
    """
    return Window(lpWindowName, nWidth, nHeight)


def client_size_of(hwnd, default: tuple[int, int]) -> tuple[int, int]:
    """The client size of `hwnd` if it is a window that knows it, else `default` (headless)."""
    size = getattr(hwnd, "client_size", None)
    return tuple(size) if size is not None else default


def present_to_window(window, front) -> bool:
    """Show the presented front buffer `front` (a SurfaceMemory) on `window`.

    The runtime's Present calls this with its destination window; objects without a
    `show_frame` method (None, a plain handle) are left alone. Returns whether a frame was
    shown. The frame is what a sampler would read, quantized to 8 bits (formats without
    alpha give alpha 255), exactly as the PNG output sees it.
    """
    show = getattr(window, "show_frame", None)
    if show is None:
        return False
    from .formats import float_to_unorm, unpack_rgba
    rgba = unpack_rgba(front.format, front.bits, front.width, front.height)
    show(float_to_unorm(rgba, 8).astype(np.uint8))
    return True
