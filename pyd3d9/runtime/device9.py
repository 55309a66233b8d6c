"""IDirect3DDevice9: the device object, its lifetime, and the calls that fit nowhere else.

The methods live in mixins named after what they cover, so each file stays readable:
`device_states` (render/stage/sampler states, transforms, viewport, lights, material …),
`device_bindings` (textures, vertex input, streams, indices, shaders and their constants,
and the internal references bindings hold), `device_palettes` (texture palettes),
`device_stateblocks` (state blocks),
`device_targets` (swap chains, render targets, Clear, Present, Reset), `device_create`
(resource creation, copies, queries), `device_draw` (the Draw* calls) and `state_routing`
(the table of state readers and writers every Set* goes through). Each mixin's docstring
names what it uses of the others. This module assembles them and owns the COM lifetime of
the device. The mixins use `com`'s metaclass, so their C-named methods too
refuse to run once the device is released.

COM lifetime (spec §1, §12.16):
- the device starts at refcount 1 and holds a reference to its IDirect3D9;
- every live child adds 1 (DeviceChild), implicit objects add 1 while their public count
  is above 0 (ImplicitMixin);
- an object whose public count reached 0 while it was still bound (SetTexture, …) is kept
  alive by the binding, as in D3D9 (`com`'s bind count, see `device_bindings`); it gives
  its device reference back meanwhile, so it no longer counts in the device's count;
- when the user's last reference to the device goes (the public count equals what the live
  children hold), each leaked child is reported once with `warnings.warn`, as the debug
  runtime prints them; the device is destroyed when its public count reaches 0.
"""

from __future__ import annotations

import warnings

from ..caps import device_caps
from ..com import IUnknown
from ..constants import D3DCREATE_MIXED_VERTEXPROCESSING, D3DCREATE_SOFTWARE_VERTEXPROCESSING
from ..errors import (D3D_OK, D3DERR_DEVICELOST, D3DERR_DEVICENOTRESET, InvalidCallError)
from ..structs import D3DDEVICE_CREATION_PARAMETERS, D3DGAMMARAMP, D3DRASTER_STATUS, as_index
from .device_bindings import DeviceBindingsMixin
from .device_create import DeviceCreateMixin
from .device_draw import DeviceDrawMixin
from .device_palettes import DevicePalettesMixin
from .device_stateblocks import DeviceStateBlocksMixin
from .device_states import DeviceStatesMixin, bool_arg
from .device_targets import DEVICE_LOST, DEVICE_NOTRESET, DEVICE_OK, DeviceTargetsMixin
from .state_routing import DeviceStateRoutingMixin

__all__ = ["IDirect3DDevice9", "D3DLeakWarning", "DEVICE_OK", "DEVICE_LOST", "DEVICE_NOTRESET",
           "TEXTURE_MEMORY_BUDGET"]


class D3DLeakWarning(UserWarning):
    """A device was released while objects it created are alive (the debug runtime's leak
    report). A UserWarning, so that it is shown by default (a ResourceWarning is not)."""


#: What GetAvailableTextureMem starts from (bytes): a 512 MB card of 2008.
TEXTURE_MEMORY_BUDGET = 512 * 1024 * 1024


def _backend_for(devtype: int):
    """The device implementation behind `devtype`, imported on first use so that the runtime
    does not depend on a backend module at import time."""
    if devtype == 2:
        from ..ref.device import RefDevice
        return RefDevice()
    from ..hal.device import HalDevice
    return HalDevice()


class IDirect3DDevice9(DeviceDrawMixin, DeviceCreateMixin, DeviceTargetsMixin,
                       DeviceStateBlocksMixin, DeviceBindingsMixin, DevicePalettesMixin,
                       DeviceStatesMixin, DeviceStateRoutingMixin, IUnknown):
    """A rendering device (created by IDirect3D9.CreateDevice)."""

    _interfaces = ("IDirect3DDevice9",)

    def __init__(self, d3d9, devtype: int, focus_window, behavior_flags: int, pp):
        super().__init__(1)
        d3d9.AddRef()
        self._d3d9 = d3d9
        self._devtype = devtype
        self._caps = device_caps(devtype, behavior_flags)
        self._focus_window = focus_window
        self._behavior_flags = behavior_flags
        self._children: dict = {}          # id -> child, in creation order
        self._holds: dict = {}             # id -> [object, count] (see device_bindings)
        self._fvf_declarations: dict = {}  # FVF -> the declaration GetVertexDeclaration returns
        self._leak_warned = False
        self._lost = DEVICE_OK
        self._backend_obj = None
        self._software_vp = bool(behavior_flags & D3DCREATE_SOFTWARE_VERTEXPROCESSING)
        self._gamma = D3DGAMMARAMP(red=list(range(0, 65536, 257)), green=list(range(0, 65536, 257)),
                                   blue=list(range(0, 65536, 257)))
        self._cursor = {"position": (0, 0), "visible": False, "properties": None}
        self._dialog_box_mode = False
        self._warned_draw_outside_scene = False
        self._active_queries: list = []         # occlusion queries between BEGIN and END
        self._init_misc_state()
        self._init_targets(pp)

    # -- the backend ---------------------------------------------------------------------
    @property
    def _backend(self):
        """RefDevice for D3DDEVTYPE_REF, HalDevice for D3DDEVTYPE_HAL (created on first use)."""
        if self._backend_obj is None:
            self._backend_obj = _backend_for(self._devtype)
        return self._backend_obj

    def _flush_draws(self) -> None:
        """Run the draws the backend deferred (docs/pipeline-contract.md "Deferred draws
        (HAL)"): at the calls that end a scene, change what the draws target, count or time
        them, or rebuild and destroy the device.  Every other observation of their memory
        runs them through the memory itself (`memory.pending_draws`)."""
        if self._backend_obj is not None:
            self._backend_obj.flush()

    # -- child registry (com.DeviceChild calls these) -------------------------------------
    def _register_child(self, obj) -> None:
        self._children[id(obj)] = obj

    def _unregister_child(self, obj) -> None:
        self._children.pop(id(obj), None)

    def _live_children(self) -> list:
        """The children that hold a reference on the device: ordinary children not yet freed
        and still referenced by the application, implicit objects whose public count is
        above 0 (objects kept only by a binding do not count, see `com.DeviceChild`)."""
        return [child for child in self._children.values() if child._holds_device]

    # -- IUnknown --------------------------------------------------------------------------
    def Release(self) -> int:
        """Give up a reference to the device; at 0 it is destroyed.

        ULONG Release();

        Python: returns the new public count. When the user's last reference goes while created
        objects are still alive, each is reported once with a D3DLeakWarning, as the debug runtime
        prints them.
        """
        if self._refcount <= 0:
            raise InvalidCallError("IDirect3DDevice9.Release: the reference count is already 0")
        self._refcount -= 1
        public = self._refcount
        if public == 0:
            self._destroy()
            return 0
        if not self._leak_warned and public == len(self._live_children()):
            self._leak_warned = True
            self._warn_leaks()
        return public

    def _warn_leaks(self) -> None:
        lines = [child._describe_leak() for child in self._live_children()]
        warnings.warn("IDirect3DDevice9 released while %d object(s) it created are still alive "
                      "(the device stays alive until they are released):\n  %s"
                      % (len(lines), "\n  ".join(lines)), D3DLeakWarning, stacklevel=4)

    def _destroy(self) -> None:
        """The public count reached 0: unbind everything, free implicit objects, release the
        IDirect3D9."""
        self._flush_draws()
        self._release_all_bindings()
        self._destroy_implicit_objects()
        self._freed = True
        d3d9, self._d3d9 = self._d3d9, None
        d3d9.Release()

    # -- lost devices ------------------------------------------------------------------------
    def _test_set_lost(self, lost: bool) -> None:
        """Test hook (spec §1): True moves the device to LOST (TestCooperativeLevel →
        DEVICELOST); False then moves it on to NOTRESET (→ DEVICENOTRESET, Reset allowed)."""
        if lost:
            self._lost = DEVICE_LOST
        elif self._lost == DEVICE_LOST:
            self._lost = DEVICE_NOTRESET

    def TestCooperativeLevel(self):
        """Report whether the device is usable, lost, or lost and ready for Reset.

        HRESULT TestCooperativeLevel();

        Python: the HRESULT is returned, never raised: it is a status.

        D3D_OK, D3DERR_DEVICELOST or D3DERR_DEVICENOTRESET, returned (a status, DESIGN §3).
        """
        return {DEVICE_OK: D3D_OK, DEVICE_LOST: D3DERR_DEVICELOST,
                DEVICE_NOTRESET: D3DERR_DEVICENOTRESET}[self._lost]

    # -- misc ---------------------------------------------------------------------------------
    def GetDirect3D(self):
        """Get the IDirect3D9 object that created the device.

        HRESULT GetDirect3D(IDirect3D9** ppD3D9);

        Python: the out-parameter ppD3D9 is the return value (AddRef'd).
        """
        self._d3d9.AddRef()
        return self._d3d9

    def GetDeviceCaps(self):
        """Get the capabilities of the device.

        HRESULT GetDeviceCaps(D3DCAPS9* pCaps);

        Python: the out-parameter pCaps is the return value (a new D3DCAPS9).

        The caps are IDirect3D9.GetDeviceCaps's for the device type, except that a device
        created with D3DCREATE_SOFTWARE_VERTEXPROCESSING reports the software vertex
        pipeline's 8192 float constants (a MIXED device reports the hardware 256, though it
        accepts 8192 in either mode, as Windows does).
        """
        return device_caps(self._devtype, self._behavior_flags)

    def GetCreationParameters(self):
        """Get the parameters the device was created with.

        HRESULT GetCreationParameters(D3DDEVICE_CREATION_PARAMETERS* pParameters);

        Python: the out-parameter pParameters is the return value (a
        D3DDEVICE_CREATION_PARAMETERS).
        """
        return D3DDEVICE_CREATION_PARAMETERS(AdapterOrdinal=0, DeviceType=self._devtype,
                                             hFocusWindow=self._focus_window,
                                             BehaviorFlags=self._behavior_flags)

    def GetAvailableTextureMem(self):
        """Estimate the texture memory still available, in bytes.

        UINT GetAvailableTextureMem();

        Python: as in C.

        A fixed budget minus the bytes of live D3DPOOL_DEFAULT resources, rounded down to a
        whole MB as drivers report it.
        """
        used = sum(getattr(c, "_nbytes", 0) for c in self._children.values()
                   if getattr(c, "_pool", None) == 0)
        free = max(0, TEXTURE_MEMORY_BUDGET - used)
        return free - free % (1024 * 1024)

    def EvictManagedResources(self):
        """Evict all managed resources from video memory.

        HRESULT EvictManagedResources();

        Python: returns D3D_OK.

        All memory is resident; there is nothing to evict.
        """
        return D3D_OK

    def GetDisplayMode(self, iSwapChain):
        """Get the display mode of a swap chain's adapter.

        HRESULT GetDisplayMode(UINT iSwapChain, D3DDISPLAYMODE* pMode);

        Python: the out-parameter pMode is the return value (a D3DDISPLAYMODE).
        """
        return self._swapchain(iSwapChain, "GetDisplayMode").GetDisplayMode()

    def GetRasterStatus(self, iSwapChain):
        """Get the raster (scan line) status of a swap chain.

        HRESULT GetRasterStatus(UINT iSwapChain, D3DRASTER_STATUS* pRasterStatus);

        Python: the out-parameter pRasterStatus is the return value. Headless there is no beam:
        InVBlank is 1 and ScanLine 0.
        """
        self._swapchain(iSwapChain, "GetRasterStatus")
        return D3DRASTER_STATUS(InVBlank=1, ScanLine=0)

    def SetGammaRamp(self, iSwapChain, Flags, pRamp):
        """Set the gamma ramp of a swap chain.

        void SetGammaRamp(UINT iSwapChain, DWORD Flags, CONST D3DGAMMARAMP* pRamp);

        Python: pRamp is a D3DGAMMARAMP (copied); returns None, as the C method returns void. The
        ramp is stored for GetGammaRamp; presented images are not altered.
        """
        self._swapchain(iSwapChain, "SetGammaRamp")
        if as_index(Flags) not in (0, 1):
            raise InvalidCallError(f"SetGammaRamp: Flags {Flags!r} is not D3DSGR_NO_CALIBRATION or "
                                   f"D3DSGR_CALIBRATE")
        if not isinstance(pRamp, D3DGAMMARAMP):
            raise InvalidCallError(f"SetGammaRamp: pRamp must be a D3DGAMMARAMP, got "
                                   f"{type(pRamp).__name__}")
        ramp = D3DGAMMARAMP()
        for channel in ("red", "green", "blue"):
            values = list(getattr(pRamp, channel))
            if len(values) != 256 or any(not isinstance(v, int) or not 0 <= v <= 0xFFFF
                                         for v in values):
                raise InvalidCallError(f"SetGammaRamp: pRamp.{channel} must hold 256 WORDs (0-65535)")
            setattr(ramp, channel, values)
        self._gamma = ramp
        return None

    def GetGammaRamp(self, iSwapChain):
        """Get the gamma ramp of a swap chain.

        void GetGammaRamp(UINT iSwapChain, D3DGAMMARAMP* pRamp);

        Python: the out-parameter pRamp is the return value (a copy).
        """
        self._swapchain(iSwapChain, "GetGammaRamp")
        return D3DGAMMARAMP(red=list(self._gamma.red), green=list(self._gamma.green),
                            blue=list(self._gamma.blue))

    def SetCursorProperties(self, XHotSpot, YHotSpot, pCursorBitmap):
        """Set the hardware cursor's hot spot and bitmap.

        HRESULT SetCursorProperties(UINT XHotSpot, UINT YHotSpot,
            IDirect3DSurface9* pCursorBitmap);

        Python: returns D3D_OK.

        Recorded only (there is no screen). The bitmap must be an A8R8G8B8 surface.
        """
        if pCursorBitmap is None or getattr(pCursorBitmap, "_format", None) != 21:
            raise InvalidCallError("SetCursorProperties: pCursorBitmap must be a D3DFMT_A8R8G8B8 "
                                   "surface")
        if not isinstance(XHotSpot, int) or not isinstance(YHotSpot, int):
            raise InvalidCallError("SetCursorProperties: XHotSpot and YHotSpot must be integers")
        self._cursor["properties"] = (XHotSpot, YHotSpot)
        return D3D_OK

    def SetCursorPosition(self, X, Y, Flags):
        """Move the hardware cursor.

        void SetCursorPosition(int X, int Y, DWORD Flags);

        Python: returns None, as the C method returns void; the position is recorded only (there is
        no screen).
        """
        for name, v in (("X", X), ("Y", Y), ("Flags", Flags)):
            if not isinstance(v, int):
                raise InvalidCallError(f"SetCursorPosition: {name} must be an integer, got {v!r}")
        self._cursor["position"] = (X, Y)
        return None

    def ShowCursor(self, bShow):
        """Show or hide the hardware cursor.

        BOOL ShowCursor(BOOL bShow);

        Python: bShow is any integer or bool; returns 1 or 0.

        Returns the previous visibility, as the C method does.
        """
        previous = self._cursor["visible"]
        self._cursor["visible"] = bool_arg("ShowCursor", "bShow", bShow)
        return 1 if previous else 0

    def SetDialogBoxMode(self, bEnableDialogs):
        """Allow GDI dialog boxes in a full-screen application.

        HRESULT SetDialogBoxMode(BOOL bEnableDialogs);

        Python: returns D3D_OK.
        """
        enable = bool_arg("SetDialogBoxMode", "bEnableDialogs", bEnableDialogs)
        if enable and not (self._pp.Flags & 1):
            raise InvalidCallError("SetDialogBoxMode: dialogs need D3DPRESENTFLAG_LOCKABLE_BACKBUFFER")
        self._dialog_box_mode = enable
        return D3D_OK

    def SetSoftwareVertexProcessing(self, bSoftware):
        """Switch a mixed-mode device between software and hardware vertex processing.

        HRESULT SetSoftwareVertexProcessing(BOOL bSoftware);

        Python: returns D3D_OK.

        Only a D3DCREATE_MIXED_VERTEXPROCESSING device can switch; other devices accept only
        their own mode.
        """
        software = bool_arg("SetSoftwareVertexProcessing", "bSoftware", bSoftware)
        if not self._behavior_flags & D3DCREATE_MIXED_VERTEXPROCESSING and software != self._software_vp:
            raise InvalidCallError("SetSoftwareVertexProcessing: only a device created with "
                                   "D3DCREATE_MIXED_VERTEXPROCESSING can change its vertex "
                                   "processing mode")
        self._software_vp = software
        return D3D_OK

    def GetSoftwareVertexProcessing(self):
        """Tell whether the device processes vertices in software.

        BOOL GetSoftwareVertexProcessing();

        Python: returns 1 or 0.
        """
        return 1 if self._software_vp else 0

    def ValidateDevice(self):
        """Tell whether the device can render the current state in one pass.

        HRESULT ValidateDevice(DWORD* pNumPasses);

        Python: the out-parameter pNumPasses is the return value.

        Always 1: both devices render every state combination they accept in one pass, and
        no texture-stage combination is refused here.
        """
        return 1
