"""Render a scene function on one device, headless, and read the picture back.

A *scene* is a plain function `scene(device)` that issues D3D9 calls (state, buffers, Draw*)
on an `IDirect3DDevice9`; it may return a value (an occlusion count, say) that the harness
hands back. The harness owns everything around it, done the way an application would:
`Direct3DCreate9` → `CreateDevice` with a windowless back buffer → `Clear` → `BeginScene` →
scene → `EndScene` → `GetRenderTargetData` into a SYSTEMMEM surface → `LockRect`. Reading
back through the public API (not a backend's memory) keeps the harness honest about what a
user of the device would see.

Render targets whose format a swap chain can hold (spec §1's back-buffer formats) are the
back buffer itself; any other format is a `CreateRenderTarget` surface bound with
`SetRenderTarget(0, …)`, as a user rendering to a float target would do.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ..constants import (D3D_SDK_VERSION, D3DADAPTER_DEFAULT, D3DCLEAR_STENCIL, D3DCLEAR_TARGET,
                         D3DCLEAR_ZBUFFER, D3DCREATE_SOFTWARE_VERTEXPROCESSING, D3DDEVTYPE_HAL,
                         D3DDEVTYPE_REF, D3DFMT_A1R5G5B5, D3DFMT_A8R8G8B8,
                         D3DFMT_D24S8, D3DFMT_R5G6B5, D3DFMT_X1R5G5B5, D3DFMT_X8R8G8B8,
                         D3DGETDATA_FLUSH, D3DISSUE_BEGIN, D3DISSUE_END, D3DLOCK_READONLY,
                         D3DMULTISAMPLE_NONE, D3DPOOL_SYSTEMMEM, D3DPRESENT_INTERVAL_IMMEDIATE,
                         D3DQUERYTYPE_OCCLUSION, D3DSWAPEFFECT_DISCARD)
from ..formats import float_to_unorm, format_info, unpack_rgba
from ..runtime.direct3d9 import Direct3DCreate9
from ..structs import D3DPRESENT_PARAMETERS

Scene = Callable[[Any], Any]

DEVTYPE_NAMES = {D3DDEVTYPE_HAL: "HAL", D3DDEVTYPE_REF: "REF"}

# Formats a windowed swap chain can use as its back buffer (spec §1; A2R10G10B10 is full-screen
# only); every other render-target format is reached through CreateRenderTarget + SetRenderTarget.
_BACK_BUFFER_FORMATS = frozenset([D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8, D3DFMT_R5G6B5,
                                  D3DFMT_X1R5G5B5, D3DFMT_A1R5G5B5])


def devtype_name(devtype: int) -> str:
    """'REF' or 'HAL' (the D3DDEVTYPE number for anything else)."""
    return DEVTYPE_NAMES.get(devtype, str(devtype))


@dataclass(frozen=True)
class RenderResult:
    """What one device drew.

    `raw` is the render target's bytes in its format's layout, shape (height, width·bpp),
    without pitch padding: the ground truth two devices must agree on. `rgba` is the same
    picture as 8-bit RGBA (h, w, 4) uint8, by the UNORM rule from what a sampler would read,
    for looking at and for differences in 1/255 steps. `value` is what the scene returned;
    `samples` the occlusion count of the whole scene when asked for (else None). `before` is
    the raw picture just before the scene ran (after the harness's Clear), or None when it
    was not read; `drew_nothing` compares the two.
    """

    devtype: int
    format: int
    width: int
    height: int
    raw: np.ndarray
    rgba: np.ndarray
    value: Any = None
    samples: int | None = None
    before: np.ndarray | None = None

    @property
    def drew_nothing(self) -> bool:
        """True when the scene left every byte of the target as it was before the scene
        (with a harness Clear: every pixel is still the clear colour). False when unknown."""
        return self.before is not None and np.array_equal(self.raw, self.before)

    def pixel(self, x: int, y: int) -> int:
        """The pixel at (x, y) as a D3DCOLOR 0xAARRGGBB of its 8-bit RGBA value."""
        r, g, b, a = (int(c) for c in self.rgba[y, x])
        return (a << 24) | (r << 16) | (g << 8) | b


def present_parameters(width: int, height: int, fmt: int, depth: int | None) -> D3DPRESENT_PARAMETERS:
    """Windowed, windowless present parameters for a `width` × `height` back buffer."""
    return D3DPRESENT_PARAMETERS(
        BackBufferWidth=width, BackBufferHeight=height, BackBufferFormat=fmt, BackBufferCount=1,
        SwapEffect=D3DSWAPEFFECT_DISCARD, hDeviceWindow=None, Windowed=True,
        EnableAutoDepthStencil=depth is not None, AutoDepthStencilFormat=depth or 0,
        PresentationInterval=D3DPRESENT_INTERVAL_IMMEDIATE)


def read_surface(device, surface, width: int, height: int, fmt: int) -> np.ndarray:
    """The raw bytes (height, width·bpp) of render target `surface`, via GetRenderTargetData."""
    sysmem = device.CreateOffscreenPlainSurface(width, height, fmt, D3DPOOL_SYSTEMMEM, None)
    try:
        device.GetRenderTargetData(surface, sysmem)
        locked = sysmem.LockRect(None, D3DLOCK_READONLY)
        try:
            row_bytes = width * format_info(fmt).bytes_per_pixel
            raw = np.array(locked.pBits[:height, :row_bytes], dtype=np.uint8, copy=True)
        finally:
            sysmem.UnlockRect()
    finally:
        sysmem.Release()
    return raw


def raw_to_rgba8(fmt: int, raw: np.ndarray, width: int, height: int) -> np.ndarray:
    """8-bit RGBA (h, w, 4) of raw render-target bytes (what a sampler reads, UNORM-rounded)."""
    return float_to_unorm(unpack_rgba(fmt, raw, width, height), 8).astype(np.uint8)


def _query_result(query) -> int:
    """The occlusion count of an ended query (GetData returns (S_OK, value) once it is ready)."""
    hr, value = query.GetData(4, D3DGETDATA_FLUSH)
    if hr != 0:
        raise RuntimeError(f"the occlusion query was not ready after EndScene (HRESULT {hr})")
    return int(value)


class HeadlessDevice:
    """A device with a `width` × `height` target of format `fmt`, and no window.

    Holds the IDirect3D9, the device and the render target (and its depth buffer) so that
    several frames can be drawn and read back; `release()` (or the context manager) releases
    them in the order D3D9 wants: children first, then the device, then IDirect3D9.
    """

    def __init__(self, devtype: int, width: int = 64, height: int = 64, fmt: int = D3DFMT_A8R8G8B8,
                 depth: int | None = D3DFMT_D24S8):
        self.devtype, self.width, self.height, self.format, self.depth = devtype, width, height, fmt, depth
        self.d3d = Direct3DCreate9(D3D_SDK_VERSION)
        self.device = None
        self.render_target = None
        try:
            back_format = fmt if fmt in _BACK_BUFFER_FORMATS else D3DFMT_A8R8G8B8
            self.device = self.d3d.CreateDevice(D3DADAPTER_DEFAULT, devtype, None,
                                                D3DCREATE_SOFTWARE_VERTEXPROCESSING,
                                                present_parameters(width, height, back_format, depth))
            if fmt in _BACK_BUFFER_FORMATS:
                self.render_target = self.device.GetRenderTarget(0)
            else:
                self.render_target = self.device.CreateRenderTarget(width, height, fmt, D3DMULTISAMPLE_NONE,
                                                                    0, False, None)
                self.device.SetRenderTarget(0, self.render_target)
        except BaseException:
            self.release()
            raise
        self._has_stencil = depth is not None and format_info(depth).channel("s") is not None

    def clear(self, color: int = 0xFF000000, z: float = 1.0, stencil: int = 0) -> None:
        """Clear the whole target (and depth/stencil, when there is a depth buffer)."""
        flags = D3DCLEAR_TARGET
        if self.depth is not None:
            flags |= D3DCLEAR_ZBUFFER | (D3DCLEAR_STENCIL if self._has_stencil else 0)
        self.device.Clear(0, None, flags, color, z, stencil)

    def draw(self, scene: Scene, count_samples: bool = False) -> tuple[Any, int | None]:
        """Run `scene(device)` between BeginScene and EndScene; return (its value, samples).

        With `count_samples`, an occlusion query brackets the scene and `samples` is its
        count (every sample that passed depth and stencil, spec §8 of the contract).
        """
        query = self.device.CreateQuery(D3DQUERYTYPE_OCCLUSION) if count_samples else None
        try:
            self.device.BeginScene()
            try:
                if query is not None:
                    query.Issue(D3DISSUE_BEGIN)
                value = scene(self.device)
                if query is not None:
                    query.Issue(D3DISSUE_END)
            finally:
                self.device.EndScene()
            samples = None if query is None else _query_result(query)
        finally:
            if query is not None:
                query.Release()
        return value, samples

    def read_raw(self) -> np.ndarray:
        """The raw bytes (height, width·bpp) of the render target as it is now."""
        return read_surface(self.device, self.render_target, self.width, self.height, self.format)

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """(raw bytes, 8-bit RGBA) of the render target as it is now."""
        raw = self.read_raw()
        return raw, raw_to_rgba8(self.format, raw, self.width, self.height)

    def release(self) -> None:
        if self.render_target is not None:
            self.render_target.Release()
            self.render_target = None
        if self.device is not None:
            self.device.Release()
            self.device = None
        if self.d3d is not None:
            self.d3d.Release()
            self.d3d = None

    def __enter__(self) -> "HeadlessDevice":
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def render_on(devtype: int, scene: Scene, width: int = 64, height: int = 64, fmt: int = D3DFMT_A8R8G8B8,
              depth: int | None = D3DFMT_D24S8, clear: int | None = 0xFF000000, clear_z: float = 1.0,
              clear_stencil: int = 0, count_samples: bool = False) -> RenderResult:
    """Render `scene` once on a fresh `devtype` device and return what it drew.

    `clear` is the D3DCOLOR the target (and depth to `clear_z`, stencil to `clear_stencil`)
    is cleared to before the scene, or None to leave the new target as created. The picture
    just before the scene is kept as the result's `before` (see `RenderResult.drew_nothing`).
    """
    with HeadlessDevice(devtype, width, height, fmt, depth) as target:
        if clear is not None:
            target.clear(clear, clear_z, clear_stencil)
        before = target.read_raw()
        value, samples = target.draw(scene, count_samples)
        raw, rgba = target.read()
    return RenderResult(devtype, fmt, width, height, raw, rgba, value, samples, before)


def read_render_target(device, index: int = 0) -> RenderResult:
    """What render target `index` of `device` holds now, as a RenderResult (value None).

    For tests that drive a device themselves (the `d3d9_device` fixture).
    """
    surface = device.GetRenderTarget(index)
    try:
        desc = surface.GetDesc()
        raw = read_surface(device, surface, desc.Width, desc.Height, desc.Format)
    finally:
        surface.Release()
    rgba = raw_to_rgba8(desc.Format, raw, desc.Width, desc.Height)
    devtype = device.GetCreationParameters().DeviceType
    return RenderResult(devtype, desc.Format, desc.Width, desc.Height, raw, rgba)
