"""IDirect3DSwapChain9: back buffers and a front buffer in memory.

`Present` moves the image into the swap chain's front buffer (plain memory in the
back-buffer format), which `GetFrontBufferData` reads back and the sample gallery saves as
PNG. Headless is the default; when the destination window is a `pyd3d9.window.Window`
(anything with `show_frame`), the presented frame is also shown in it. With several back buffers (FLIP, or DISCARD) the contents rotate:
front ← back 0, back i ← back i+1, last back ← old front. COPY (one back buffer) and DISCARD
with one buffer copy back 0 to the front and keep it.

The device's own swap chain is implicit (refcount 0, lends its count to the device, spec
§12.16); CreateAdditionalSwapChain makes ordinary ones at refcount 1. Back buffers are
implicit surfaces of their swap chain (their container); an additional swap chain destroys
its back buffers when it is freed.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..com import DeviceChild, ImplicitMixin
from ..constants import D3DSWAPEFFECT_COPY, D3DUSAGE_RENDERTARGET
from ..errors import D3D_OK, DeviceLostError, InvalidCallError, NotImplementedD3DError
from ..structs import D3DDISPLAYMODE, D3DRASTER_STATUS, as_index
from ..window import present_to_window
from .present_parameters import DESKTOP_MODE
from .surface9 import allocate_surface_memory, create_implicit_surface, rect_arg

__all__ = ["IDirect3DSwapChain9", "ImplicitSwapChain", "create_additional_swap_chain"]


class IDirect3DSwapChain9(DeviceChild):
    """A set of back buffers presented into a front buffer (see the module docstring)."""

    _interfaces = ("IDirect3DSwapChain9",)

    def __init__(self, device, pp, initial_refcount: int = 1):
        super().__init__(device, initial_refcount)
        self._pp = dataclasses.replace(pp)
        w, h, fmt = pp.BackBufferWidth, pp.BackBufferHeight, pp.BackBufferFormat
        self._back_buffers = [
            create_implicit_surface(device, w, h, fmt, D3DUSAGE_RENDERTARGET,
                                    lockable=bool(pp.Flags & 1), container=self)
            for _ in range(pp.BackBufferCount)]
        self.front = allocate_surface_memory(fmt, w, h)
        self.present_count = 0

    # -- IDirect3DSwapChain9 ------------------------------------------------------------
    def Present(self, pSourceRect, pDestRect, hDestWindowOverride, pDirtyRegion, dwFlags=0):
        """Present the next back buffer.

        HRESULT Present(CONST RECT* pSourceRect, CONST RECT* pDestRect, HWND hDestWindowOverride,
            CONST RGNDATA* pDirtyRegion, DWORD dwFlags);

        Python: dwFlags defaults to 0. Returns D3D_OK.

        Show the next back buffer: DEVICELOST while the device is lost; source and
        destination rects only with D3DSWAPEFFECT_COPY.
        """
        where = "Present"
        if self._device._lost:
            raise DeviceLostError(f"{where}: the device is lost (see TestCooperativeLevel)")
        if (pSourceRect is not None or pDestRect is not None) and self._pp.SwapEffect != D3DSWAPEFFECT_COPY:
            raise InvalidCallError(f"{where}: pSourceRect and pDestRect must be NULL unless the swap "
                                   f"effect is D3DSWAPEFFECT_COPY")
        bbs = [b.memory for b in self._back_buffers]
        if pSourceRect is not None or pDestRect is not None:
            self._present_rects(where, bbs[0], pSourceRect, pDestRect)
        elif len(bbs) == 1:
            np.copyto(self.front.bits, bbs[0].bits)
        else:
            old_front = self.front.bits.copy()
            np.copyto(self.front.bits, bbs[0].bits)
            for i in range(len(bbs) - 1):
                np.copyto(bbs[i].bits, bbs[i + 1].bits)
            np.copyto(bbs[-1].bits, old_front)
            for bb in bbs:
                bb.touch()
        self.front.touch()
        self.present_count += 1
        present_to_window(self._destination_window(hDestWindowOverride), self.front)
        return D3D_OK

    def _destination_window(self, hDestWindowOverride):
        """The window a Present shows on, in D3D9's order: the override, else the swap
        chain's hDeviceWindow, else the device's focus window (None when headless)."""
        for window in (hDestWindowOverride, self._pp.hDeviceWindow, self._device._focus_window):
            if window is not None:
                return window
        return None

    def _present_rects(self, where, bb, pSourceRect, pDestRect) -> None:
        from ..formats import format_info
        l, t, r, b = rect_arg(where, "pSourceRect", pSourceRect, bb.width, bb.height)
        if pDestRect is None:
            dl, dt = l, t
            dr, db = r, b
        else:
            dl, dt, dr, db = rect_arg(where, "pDestRect", pDestRect, self.front.width,
                                      self.front.height)
        if (dr - dl, db - dt) != (r - l, b - t):
            raise NotImplementedD3DError(f"{where}: not implemented yet: a stretching Present "
                                         f"(source {r - l}×{b - t}, destination {dr - dl}×{db - dt})")
        bpp = format_info(bb.format).bytes_per_pixel
        self.front.bits[dt:db, dl * bpp:dr * bpp] = bb.bits[t:b, l * bpp:r * bpp]

    def GetFrontBufferData(self, pDestSurface):
        """Copy the front buffer into a SYSTEMMEM A8R8G8B8 surface.

        HRESULT GetFrontBufferData(IDirect3DSurface9* pDestSurface);

        Python: returns D3D_OK.

        Copy the last presented image into a SYSTEMMEM A8R8G8B8 surface of the swap chain's
        size (headless: the front buffer has the back buffers' size, not the desktop's).
        """
        from .blit import copy_front_buffer
        return copy_front_buffer(self.front, pDestSurface)

    def GetBackBuffer(self, iBackBuffer, Type):
        """Get a back buffer of the swap chain.

        HRESULT GetBackBuffer(UINT iBackBuffer, D3DBACKBUFFER_TYPE Type,
            IDirect3DSurface9** ppBackBuffer);

        Python: the out-parameter ppBackBuffer is the return value.

        Back buffer `iBackBuffer`, AddRef'd (an implicit surface: 0 → 1 adds 1 to the device).
        """
        if as_index(Type) != 0:
            raise InvalidCallError(f"GetBackBuffer: Type {Type!r} must be D3DBACKBUFFER_TYPE_MONO "
                                   f"(stereo is not supported)")
        if not isinstance(iBackBuffer, int) or not 0 <= iBackBuffer < len(self._back_buffers):
            raise InvalidCallError(f"GetBackBuffer: iBackBuffer {iBackBuffer!r} is not below "
                                   f"BackBufferCount ({len(self._back_buffers)})")
        surface = self._back_buffers[iBackBuffer]
        surface.AddRef()
        return surface

    def GetRasterStatus(self):
        """Get the raster (scan line) status.

        HRESULT GetRasterStatus(D3DRASTER_STATUS* pRasterStatus);

        Python: the out-parameter pRasterStatus is the return value (headless: InVBlank 1, ScanLine
        0).
        """
        return D3DRASTER_STATUS(InVBlank=1, ScanLine=0)

    def GetDisplayMode(self):
        """Get the display mode of the swap chain's adapter.

        HRESULT GetDisplayMode(D3DDISPLAYMODE* pMode);

        Python: the out-parameter pMode is the return value (a D3DDISPLAYMODE).
        """
        w, h, rate, fmt = DESKTOP_MODE
        if not self._pp.Windowed:
            w, h = self._pp.BackBufferWidth, self._pp.BackBufferHeight
            rate = self._pp.FullScreen_RefreshRateInHz or rate
        return D3DDISPLAYMODE(Width=w, Height=h, RefreshRate=rate, Format=fmt)

    def GetDevice(self):
        """Get the device of the swap chain.

        HRESULT GetDevice(IDirect3DDevice9** ppDevice);

        Python: the out-parameter ppDevice is the return value (AddRef'd).
        """
        self._device.AddRef()
        return self._device

    def GetPresentParameters(self):
        """Get the presentation parameters of the swap chain.

        HRESULT GetPresentParameters(D3DPRESENT_PARAMETERS* pPresentationParameters);

        Python: the out-parameter pPresentationParameters is the return value (a copy).
        """
        return dataclasses.replace(self._pp)

    # -- lifetime ----------------------------------------------------------------------------
    def _destroy_back_buffers(self) -> None:
        """Back buffers the application still references outlive the chain (com.ImplicitMixin)."""
        for surface in self._back_buffers:
            surface._orphan()

    def _free(self) -> None:
        self._destroy_back_buffers()
        super()._free()

    def _describe_leak(self) -> str:
        p = self._pp
        return (f"IDirect3DSwapChain9 {p.BackBufferWidth}x{p.BackBufferHeight} × "
                f"{p.BackBufferCount} (refcount {self._refcount})")


class ImplicitSwapChain(ImplicitMixin, IDirect3DSwapChain9):
    """The device's swap chain 0: refcount 0, destroyed by the device (Reset, release)."""

    def __init__(self, device, pp):
        super().__init__(device, pp, initial_refcount=0)

    def _release_memory(self) -> None:
        self._destroy_back_buffers()


def create_additional_swap_chain(device, pp):
    """A new swap chain at refcount 1 (windowed only, spec §1)."""
    return IDirect3DSwapChain9(device, pp)
