"""Swap chains, render targets, depth-stencil, scenes, Clear, Present and Reset.

Render-target and depth-stencil bindings are device state that state blocks do not
capture. SetRenderTarget(0, …) resets the viewport and scissor rect to the new target, even
while a state block is recorded (spec §12.19). Clear follows spec §7 and §12.9: rects are
clipped to the viewport, to the scissor rect when SCISSORTESTENABLE is on, and to the
targets being cleared; malformed rects are skipped; COLORWRITEENABLE does not mask it.

Reset (spec §1, §12.16) refuses while any D3DPOOL_DEFAULT resource, extra swap chain, or a
reference to a back buffer / the auto depth-stencil surface is alive; the device is then
NOTRESET until a Reset succeeds.

Owns `_state` (the DeviceState) and its `_draw_cache`, `_pp`, `_swapchains`, `_render_targets`, `_depth_stencil`,
`_auto_depth`, `_in_scene`. Depends on (other mixins of IDirect3DDevice9): `_write`
(state_routing); `_hold`, `_unhold`, `_rebind` (device_bindings); `_end_recording`
(device_stateblocks); `_caps`, `_behavior_flags`, `_devtype`, `_focus_window`, `_d3d9`,
`_children`, `_lost`, `_backend` (device9).
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..caps import SOFTWARE_VP_VS_CONSTANTS
from ..com import ComMeta, ImplicitMixin
from ..constants import (D3DCREATE_MIXED_VERTEXPROCESSING, D3DCREATE_SOFTWARE_VERTEXPROCESSING,
                         D3DUSAGE_DEPTHSTENCIL, D3DUSAGE_RENDERTARGET)
from ..errors import (D3D_OK, DeviceLostError, InvalidCallError, NotFoundError)
from ..formats import float_to_unorm, format_info, linear_to_srgb, unorm_to_float
from ..state import MAX_RENDER_TARGETS, DeviceState, default_render_states
from ..structs import as_index, as_long
from .device_bindings import has_interface
from .present_parameters import adapter_format_for, resolve_present_parameters, write_back
from .device_states import dword_arg
from .draw_cache import DrawCache
from .surface9 import create_implicit_surface
from .swapchain9 import IDirect3DSwapChain9, ImplicitSwapChain

__all__ = ["DeviceTargetsMixin", "clip_clear_rects", "DEVICE_OK", "DEVICE_LOST", "DEVICE_NOTRESET"]

#: `_lost` values: working, lost (cannot be reset yet), waiting for Reset.
DEVICE_OK, DEVICE_LOST, DEVICE_NOTRESET = 0, 1, 2

_CLEAR_FLAGS = 0x1 | 0x2 | 0x4


def _intersect(a, b):
    return (max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3]))


def clip_clear_rects(rects, bounds) -> list:
    """Clear's rect rule (spec §12.9): each (x1, y1, x2, y2) is skipped when malformed
    (x1 > x2 or y1 > y2), else clipped to `bounds`; empty results are dropped."""
    out = []
    for x1, y1, x2, y2 in rects:
        if x1 > x2 or y1 > y2:
            continue
        r = _intersect((x1, y1, x2, y2), bounds)
        if r[0] < r[2] and r[1] < r[3]:
            out.append(r)
    return out


def _rect_sides(where: str, i: int, rect) -> tuple:
    try:
        if hasattr(rect, "x1"):
            sides = (rect.x1, rect.y1, rect.x2, rect.y2)
        else:
            sides = tuple(rect)
        if len(sides) != 4 or any(as_long(v) is None for v in sides):
            raise ValueError
        return tuple(as_long(v) for v in sides)
    except (TypeError, ValueError):
        raise InvalidCallError(f"{where}: pRects[{i}] must be a D3DRECT (x1, y1, x2, y2), "
                               f"got {rect!r}") from None


def srgb_clear_color(color: int) -> int:
    """The D3DCOLOR Clear writes while D3DRS_SRGBWRITEENABLE is set: red, green and blue
    read as UNORM8 (c / 255), encoded with the sRGB formula both devices use for pixel
    writes (`formats.linear_to_srgb`) and written back with the UNORM rule; alpha is
    linear and kept. So a 0x7F grey clears to 0xBB (127/255 → 0.7340 → 187)."""
    channels = np.array([(color >> 16) & 0xFF, (color >> 8) & 0xFF, color & 0xFF], np.uint32)
    r, g, b = (int(v) for v in float_to_unorm(linear_to_srgb(unorm_to_float(channels, 8)), 8))
    return (color & 0xFF000000) | (r << 16) | (g << 8) | b


class DeviceTargetsMixin(metaclass=ComMeta):
    """Targets and presentation of IDirect3DDevice9."""

    # -- creation and reset of the implicit objects ------------------------------------------
    def _init_targets(self, pp) -> None:
        self._pp = pp
        self._adapter_format = adapter_format_for(pp.BackBufferFormat)
        self._swapchains = [ImplicitSwapChain(self, pp)]
        self._auto_depth = None
        if pp.EnableAutoDepthStencil:
            self._auto_depth = create_implicit_surface(self, pp.BackBufferWidth, pp.BackBufferHeight,
                                                       pp.AutoDepthStencilFormat,
                                                       D3DUSAGE_DEPTHSTENCIL)
        self._state = self._new_state()
        self._draw_cache = DrawCache()
        self._render_targets = [self._swapchains[0]._back_buffers[0]] + [None] * (MAX_RENDER_TARGETS - 1)
        self._depth_stencil = self._auto_depth
        self._hold(self._render_targets[0])
        self._hold(self._depth_stencil)
        self._in_scene = False

    def _new_state(self) -> DeviceState:
        """D3D9's defaults (spec §8) for the current back buffer and auto depth-stencil."""
        pp = self._pp
        state = DeviceState(rs=default_render_states(self._caps.MaxPointSize,
                                                     bool(pp.EnableAutoDepthStencil)))
        state.viewport = (0, 0, pp.BackBufferWidth, pp.BackBufferHeight, 0.0, 1.0)
        state.scissor = (0, 0, pp.BackBufferWidth, pp.BackBufferHeight)
        if self._behavior_flags & (D3DCREATE_SOFTWARE_VERTEXPROCESSING
                                   | D3DCREATE_MIXED_VERTEXPROCESSING):
            state.vs_const_f = np.zeros((SOFTWARE_VP_VS_CONSTANTS, 4), np.float32)
        return state

    def _destroy_implicit_objects(self) -> None:
        chain = self._swapchains[0]
        chain._destroy_implicit()
        if self._auto_depth is not None:
            self._auto_depth._destroy_implicit()
            self._auto_depth = None

    def _unbind_everything(self) -> None:
        """Release the bindings of the current state and of the targets (Reset)."""
        s = self._state
        for sampler in list(s.textures):
            self._write("texture", sampler, None)
        for n in range(len(s.streams)):
            if s.streams[n] is not None:
                self._write("stream", n, (None, 0, 0))
        self._write("indices", 0, None)
        self._write("vdecl", 0, (None, 0))
        self._write("vs", 0, None)
        self._write("ps", 0, None)
        for i, rt in enumerate(self._render_targets):
            self._render_targets[i] = None
            self._unhold(rt)
        ds, self._depth_stencil = self._depth_stencil, None
        self._unhold(ds)

    def _swapchain(self, iSwapChain, where: str):
        if as_index(iSwapChain) != 0:
            raise InvalidCallError(f"{where}: iSwapChain {iSwapChain!r} is not a swap chain of the "
                                   f"device (GetNumberOfSwapChains is 1; additional swap chains are "
                                   f"separate objects)")
        return self._swapchains[0]

    # -- swap chains -----------------------------------------------------------------------
    def GetSwapChain(self, iSwapChain):
        """Get one of the device's implicit swap chains.

        HRESULT GetSwapChain(UINT iSwapChain, IDirect3DSwapChain9** pSwapChain);

        Python: the out-parameter pSwapChain is the return value (AddRef'd).
        """
        chain = self._swapchain(iSwapChain, "GetSwapChain")
        chain.AddRef()
        return chain

    def GetNumberOfSwapChains(self):
        """Get the number of implicit swap chains.

        UINT GetNumberOfSwapChains();

        Python: as in C.
        """
        return 1

    def CreateAdditionalSwapChain(self, pPresentationParameters):
        """Create a further swap chain (for another window).

        HRESULT CreateAdditionalSwapChain(D3DPRESENT_PARAMETERS* pPresentationParameters,
            IDirect3DSwapChain9** pSwapChain);

        Python: the out-parameter pSwapChain is the return value (refcount 1).

        A windowed swap chain at refcount 1; the values used are written back.
        """
        where = "CreateAdditionalSwapChain"
        used = resolve_present_parameters(where, pPresentationParameters, self._caps,
                                          self._d3d9._depth_matcher(self._devtype),
                                          self._focus_window)
        if not used.Windowed:
            raise InvalidCallError(f"{where}: additional swap chains must be windowed")
        chain = IDirect3DSwapChain9(self, used)
        write_back(used, pPresentationParameters)
        return chain

    def GetBackBuffer(self, iSwapChain, iBackBuffer, Type):
        """Get a back buffer of an implicit swap chain.

        HRESULT GetBackBuffer(UINT iSwapChain, UINT iBackBuffer, D3DBACKBUFFER_TYPE Type,
            IDirect3DSurface9** ppBackBuffer);

        Python: the out-parameter ppBackBuffer is the return value (AddRef'd).
        """
        return self._swapchain(iSwapChain, "GetBackBuffer").GetBackBuffer(iBackBuffer, Type)

    def GetFrontBufferData(self, iSwapChain, pDestSurface):
        """Copy the front buffer of a swap chain into a SYSTEMMEM A8R8G8B8 surface.

        HRESULT GetFrontBufferData(UINT iSwapChain, IDirect3DSurface9* pDestSurface);

        Python: returns D3D_OK.
        """
        if (has_interface(pDestSurface, "IDirect3DSurface9") and not pDestSurface._freed
                and pDestSurface._device is not self):
            raise InvalidCallError("GetFrontBufferData: pDestSurface belongs to another device")
        return self._swapchain(iSwapChain, "GetFrontBufferData").GetFrontBufferData(pDestSurface)

    def Present(self, pSourceRect, pDestRect, hDestWindowOverride, pDirtyRegion):
        """Present the next back buffer of the implicit swap chain.

        HRESULT Present(CONST RECT* pSourceRect, CONST RECT* pDestRect, HWND hDestWindowOverride,
            CONST RGNDATA* pDirtyRegion);

        Python: the rects and region are None (NULL) or RECTs; hDestWindowOverride is None or a
        pyd3d9.window window. Returns D3D_OK.
        """
        return self._swapchains[0].Present(pSourceRect, pDestRect, hDestWindowOverride,
                                           pDirtyRegion)

    # -- render targets ---------------------------------------------------------------------
    def _rt_index(self, where: str, RenderTargetIndex) -> int:
        index = dword_arg(where, "RenderTargetIndex", RenderTargetIndex)
        if index >= self._caps.NumSimultaneousRTs:
            raise InvalidCallError(f"{where}: RenderTargetIndex {index} is not below "
                                   f"NumSimultaneousRTs ({self._caps.NumSimultaneousRTs})")
        return index

    def _check_surface(self, where: str, name: str, surface, usage: int, usage_name: str) -> None:
        if not has_interface(surface, "IDirect3DSurface9"):
            raise InvalidCallError(f"{where}: {name} must be an IDirect3DSurface9, got "
                                   f"{type(surface).__name__}")
        if surface._freed:
            raise InvalidCallError(f"{where}: {name} was released")
        if surface._device is not self:
            raise InvalidCallError(f"{where}: {name} belongs to another device")
        if not surface._usage & usage:
            raise InvalidCallError(f"{where}: {name} was not created with {usage_name}")

    def SetRenderTarget(self, RenderTargetIndex, pRenderTarget):
        """Bind a render target to slot RenderTargetIndex.

        HRESULT SetRenderTarget(DWORD RenderTargetIndex, IDirect3DSurface9* pRenderTarget);

        Python: pRenderTarget None (NULL) unbinds a slot above 0. Returns D3D_OK.

        Bind a render target (slot 0 cannot be NULL). Slot 0 resets the viewport and the
        scissor rect to the target's size, also while recording a state block (§12.19).
        """
        where = "SetRenderTarget"
        index = self._rt_index(where, RenderTargetIndex)
        if pRenderTarget is None:
            if index == 0:
                raise InvalidCallError(f"{where}: render target 0 cannot be NULL")
        else:
            self._check_surface(where, "pRenderTarget", pRenderTarget, D3DUSAGE_RENDERTARGET,
                                "D3DUSAGE_RENDERTARGET")
        self._flush_draws()
        self._rebind(self._render_targets[index], pRenderTarget)
        self._render_targets[index] = pRenderTarget
        if index == 0:
            m = pRenderTarget.memory
            self._write("viewport", 0, (0, 0, m.width, m.height, 0.0, 1.0))
            self._write("scissor", 0, (0, 0, m.width, m.height))
        return D3D_OK

    def GetRenderTarget(self, RenderTargetIndex):
        """Get the render target bound to a slot.

        HRESULT GetRenderTarget(DWORD RenderTargetIndex, IDirect3DSurface9** ppRenderTarget);

        Python: the out-parameter ppRenderTarget is the return value (AddRef'd); an empty slot
        raises D3DERR_NOTFOUND.
        """
        where = "GetRenderTarget"
        index = self._rt_index(where, RenderTargetIndex)
        surface = self._render_targets[index]
        if surface is None:
            raise NotFoundError(f"{where}: no render target is set at index {index}")
        surface.AddRef()
        return surface

    def SetDepthStencilSurface(self, pNewZStencil):
        """Bind the depth-stencil surface.

        HRESULT SetDepthStencilSurface(IDirect3DSurface9* pNewZStencil);

        Python: pNewZStencil None (NULL) unbinds it. Returns D3D_OK.
        """
        where = "SetDepthStencilSurface"
        if pNewZStencil is not None:
            self._check_surface(where, "pNewZStencil", pNewZStencil, D3DUSAGE_DEPTHSTENCIL,
                                "D3DUSAGE_DEPTHSTENCIL")
        self._flush_draws()
        self._rebind(self._depth_stencil, pNewZStencil)
        self._depth_stencil = pNewZStencil
        return D3D_OK

    def GetDepthStencilSurface(self):
        """Get the bound depth-stencil surface.

        HRESULT GetDepthStencilSurface(IDirect3DSurface9** ppZStencilSurface);

        Python: the out-parameter ppZStencilSurface is the return value (AddRef'd); none bound
        raises D3DERR_NOTFOUND.
        """
        if self._depth_stencil is None:
            raise NotFoundError("GetDepthStencilSurface: no depth-stencil surface is set")
        self._depth_stencil.AddRef()
        return self._depth_stencil

    # -- scenes ---------------------------------------------------------------------------------
    def BeginScene(self):
        """Begin a scene: draws are allowed until EndScene.

        HRESULT BeginScene();

        Python: returns D3D_OK; a nested BeginScene raises InvalidCallError.
        """
        if self._in_scene:
            raise InvalidCallError("BeginScene: already inside a scene (call EndScene first)")
        self._in_scene = True
        return D3D_OK

    def EndScene(self):
        """End the scene begun with BeginScene.

        HRESULT EndScene();

        Python: returns D3D_OK; EndScene without BeginScene raises InvalidCallError.
        """
        if not self._in_scene:
            raise InvalidCallError("EndScene: BeginScene was not called")
        self._flush_draws()
        self._in_scene = False
        return D3D_OK

    @contextlib.contextmanager
    def scene(self):
        """Python convenience: `with device.scene(): ...` brackets the block with BeginScene and
        EndScene (EndScene runs even when the block raises)."""
        self.BeginScene()
        try:
            yield self
        finally:
            self.EndScene()

    # -- Clear ------------------------------------------------------------------------------------
    def Clear(self, Count, pRects, Flags, Color, Z, Stencil):
        """Clear the render target, depth buffer and/or stencil buffer.

        HRESULT Clear(DWORD Count, CONST D3DRECT* pRects, DWORD Flags, D3DCOLOR Color, float Z,
            DWORD Stencil);

        Python: the count is kept; pRects is a sequence of D3DRECT or None; Color is a D3DCOLOR
        DWORD (0xAARRGGBB). Returns D3D_OK.

        Clear the render targets (TARGET 1), depth (ZBUFFER 2) and/or stencil (STENCIL 4).

        Count 0 with pRects None, or Count > 0 with pRects None, clears the whole viewport;
        Count 0 with rects clears nothing (spec §12.9). ZBUFFER or STENCIL without a
        depth-stencil surface, or STENCIL on a format without stencil bits, is INVALIDCALL.
        Z is clamped to [0, 1] (NaN gives 0). While the device is lost the call succeeds and does nothing.
        With D3DRS_SRGBWRITEENABLE the colour is sRGB-encoded as pixel writes are
        (:func:`srgb_clear_color`).
        """
        where = "Clear"
        count = dword_arg(where, "Count", Count)
        flags = dword_arg(where, "Flags", Flags)
        color = dword_arg(where, "Color", Color)
        stencil = dword_arg(where, "Stencil", Stencil)
        try:
            z = float(Z)
        except (TypeError, ValueError):
            raise InvalidCallError(f"{where}: Z must be a number, got {Z!r}") from None
        if flags & ~_CLEAR_FLAGS:
            raise InvalidCallError(f"{where}: Flags 0x{flags:X} has bits that are not D3DCLEAR_ flags")
        ds = self._depth_stencil
        if flags & 0x6 and ds is None:
            raise InvalidCallError(f"{where}: D3DCLEAR_ZBUFFER/STENCIL need a depth-stencil surface")
        if flags & 0x4 and not format_info(ds._format).stencil_bits:
            raise InvalidCallError(f"{where}: D3DCLEAR_STENCIL on {format_info(ds._format).name}, "
                                   f"which has no stencil bits")
        if pRects is not None and count:
            try:
                given = list(pRects)[:count]
            except TypeError:
                raise InvalidCallError(f"{where}: pRects must be a sequence of D3DRECT, got "
                                       f"{type(pRects).__name__}") from None
            rects = [_rect_sides(where, i, r) for i, r in enumerate(given)]
            if len(rects) < count:
                raise InvalidCallError(f"{where}: Count is {count} but pRects holds {len(rects)}")
        elif pRects is not None:
            rects = []
        else:
            rects = None
        if self._lost or flags == 0:
            return D3D_OK
        x, y, w, h = self._state.viewport[:4]
        bounds = (x, y, x + w, y + h)
        if self._state.rs[174]:
            bounds = _intersect(bounds, self._state.scissor)
        targets = [rt for rt in self._render_targets if rt is not None] if flags & 1 else []
        if flags & 0x6:
            targets.append(ds)
        for surface in targets:
            bounds = _intersect(bounds, (0, 0, surface.memory.width, surface.memory.height))
        clipped = clip_clear_rects([bounds] if rects is None else rects, bounds)
        if not clipped:
            return D3D_OK
        rts = tuple(rt.memory if rt is not None else None for rt in self._render_targets)
        z = 0.0 if z != z else min(max(z, 0.0), 1.0)       # NaN clears to 0, as UNORM writes do
        if flags & 1 and self._state.rs[194]:                  # D3DRS_SRGBWRITEENABLE
            color = srgb_clear_color(color)
        self._backend.clear(clipped, flags, color, z, stencil, rts,
                            ds.memory if ds is not None else None)
        for surface in targets:
            surface.memory.touch()
        return D3D_OK

    # -- Reset -------------------------------------------------------------------------------------
    def _reset_blockers(self) -> list:
        """Live DEFAULT-pool resources, extra swap chains and referenced implicit objects.
        Children kept only by a binding (public count 0) are not counted: Reset unbinds and
        so frees them."""
        return [child for child in self._children.values()
                if child._holds_device and (isinstance(child, (ImplicitMixin, IDirect3DSwapChain9))
                                            or getattr(child, "_pool", None) == 0)]

    def Reset(self, pPresentationParameters):
        """Reset a device: new presentation parameters, default state.

        HRESULT Reset(D3DPRESENT_PARAMETERS* pPresentationParameters);

        Python: returns D3D_OK; the values used are written back into pPresentationParameters, as
        in C.

        Rebuild the swap chain and auto depth-stencil, reset all state to the defaults, end
        any state-block recording, write back the values used (spec §1). DEVICELOST while lost;
        INVALIDCALL (and the device stays NOTRESET) for bad parameters or live DEFAULT
        resources / back-buffer references.
        """
        where = "Reset"
        if self._lost == DEVICE_LOST:
            raise DeviceLostError(f"{where}: the device is lost and cannot be reset yet")
        try:
            used = resolve_present_parameters(where, pPresentationParameters, self._caps,
                                              self._d3d9._depth_matcher(self._devtype),
                                              self._focus_window)
        except InvalidCallError:
            self._lost = DEVICE_NOTRESET
            raise
        blockers = self._reset_blockers()
        if blockers:
            self._lost = DEVICE_NOTRESET
            raise InvalidCallError(
                f"{where}: {len(blockers)} D3DPOOL_DEFAULT resource(s) or implicit-surface "
                f"reference(s) are still alive; release them first:\n  "
                + "\n  ".join(b._describe_leak() for b in blockers))
        self._flush_draws()
        self._end_recording()
        self._unbind_everything()
        self._destroy_implicit_objects()
        self._init_targets(used)
        self._lost = DEVICE_OK
        write_back(used, pPresentationParameters)
        return D3D_OK
