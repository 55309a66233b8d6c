"""Direct3DCreate9 and IDirect3D9: the one headless adapter and its two device types.

Capability probes (`CheckDeviceType`, `CheckDeviceFormat`, `CheckDeviceMultiSampleType`,
`CheckDepthStencilMatch`, `CheckDeviceFormatConversion`) return their HRESULT when the
answer is "no" (DESIGN §3); bad arguments raise INVALIDCALL.

`CheckDeviceMultiSampleType` has an out-parameter (pQualityLevels), so by DESIGN §3 it
returns `(hr, QualityLevels)`: `(D3D_OK, 1)` for D3DMULTISAMPLE_NONE and
`(D3DERR_NOTAVAILABLE, 0)` for every other type (only NONE is supported).
"""

from __future__ import annotations

import uuid

from ..caps import device_caps
from ..com import IUnknown
from ..constants import (D3D_SDK_VERSION, D3D9b_SDK_VERSION, D3DDEVTYPE_HAL, D3DDEVTYPE_NULLREF,
                         D3DDEVTYPE_REF, D3DDEVTYPE_SW, D3DFMT_UNKNOWN, D3DMULTISAMPLE_NONE)
from ..errors import (D3D_OK, D3DERR_NOTAVAILABLE, InvalidCallError, NotAvailableError,
                      NotImplementedD3DError)
from ..structs import D3DADAPTER_IDENTIFIER9, D3DDISPLAYMODE
from .present_parameters import (ADAPTER_FORMATS, DESKTOP_MODE, FULLSCREEN_ONLY_FORMATS,
                             adapter_modes)

__all__ = ["Direct3DCreate9", "IDirect3D9"]

_DEBUG_BIT = 0x80000000
_DEVTYPES = (D3DDEVTYPE_HAL, D3DDEVTYPE_REF)
_VP_FLAGS = 0x20 | 0x40 | 0x80
_KNOWN_CREATE_FLAGS = (0x2 | 0x4 | 0x10 | 0x20 | 0x40 | 0x80 | 0x100 | 0x200 | 0x400 | 0x800
                       | 0x2000 | 0x4000 | 0x8000 | 0x10000000)


def Direct3DCreate9(SDKVersion):
    """Create the IDirect3D9 object, the entry point of Direct3D 9.

    IDirect3D9* Direct3DCreate9(UINT SDKVersion);

    Python: returns the object (refcount 1) or None (NULL) for a wrong SDK version.

    The IDirect3D9 object at refcount 1, or None for a wrong SDK version (spec §1).

    D3D_SDK_VERSION (32) and the D3D9b value 31 are accepted, each optionally with the debug
    bit 0x80000000 that the debug headers OR in.
    """
    if not isinstance(SDKVersion, int) or isinstance(SDKVersion, bool):
        return None
    if (SDKVersion & ~_DEBUG_BIT) not in (D3D_SDK_VERSION, D3D9b_SDK_VERSION):
        return None
    return IDirect3D9(SDKVersion)


def _check_adapter(where: str, Adapter) -> None:
    if not isinstance(Adapter, int) or Adapter != 0:
        raise InvalidCallError(f"{where}: Adapter {Adapter!r} does not exist (GetAdapterCount is 1; "
                               f"use D3DADAPTER_DEFAULT)")


def _check_devtype(where: str, DeviceType) -> None:
    """HAL and REF exist; SW needs RegisterSoftwareDevice (NOTAVAILABLE); others INVALIDCALL."""
    _int_arg(where, "DeviceType", DeviceType)
    if DeviceType in _DEVTYPES:
        return
    if DeviceType in (D3DDEVTYPE_SW, D3DDEVTYPE_NULLREF):
        raise NotAvailableError(f"{where}: DeviceType {DeviceType} is not available (only "
                                f"D3DDEVTYPE_HAL and D3DDEVTYPE_REF are implemented)")
    raise InvalidCallError(f"{where}: DeviceType {DeviceType!r} is not a D3DDEVTYPE")


def _int_arg(where: str, name: str, value) -> int:
    if not isinstance(value, int) or isinstance(value, bool):
        raise InvalidCallError(f"{where}: {name} must be an integer, got {value!r}")
    return value


def _format_support():
    from .. import format_support
    return format_support


class IDirect3D9(IUnknown):
    """The adapter enumerator and device factory."""

    _interfaces = ("IDirect3D9",)

    def __init__(self, sdk_version: int):
        super().__init__(1)
        self._sdk_version = sdk_version

    # -- adapters -----------------------------------------------------------------------
    def RegisterSoftwareDevice(self, pInitializeFunction):
        """Register a pluggable software rasterizer.

        HRESULT RegisterSoftwareDevice(void* pInitializeFunction);

        Python: pInitializeFunction None (NULL) raises InvalidCallError; anything else raises
        E_NOTIMPL.

        No pluggable software rasterizers: NULL is INVALIDCALL, anything else E_NOTIMPL.
        """
        if pInitializeFunction is None:
            raise InvalidCallError("RegisterSoftwareDevice: pInitializeFunction is NULL")
        raise NotImplementedD3DError("RegisterSoftwareDevice: pyd3d9 has no interface for external "
                                     "software rasterizers; use D3DDEVTYPE_REF or D3DDEVTYPE_HAL")

    def GetAdapterCount(self):
        """Get the number of adapters (always 1: the headless software adapter).

        UINT GetAdapterCount();

        Python: as in C.
        """
        return 1

    def GetAdapterIdentifier(self, Adapter, Flags):
        """Describe an adapter: driver, description, vendor and device ids.

        HRESULT GetAdapterIdentifier(UINT Adapter, DWORD Flags,
            D3DADAPTER_IDENTIFIER9* pIdentifier);

        Python: the out-parameter pIdentifier is the return value (a D3DADAPTER_IDENTIFIER9).
        """
        _check_adapter("GetAdapterIdentifier", Adapter)
        _int_arg("GetAdapterIdentifier", "Flags", Flags)
        if Flags not in (0, 0x2, 0x4, 0x6):
            raise InvalidCallError(f"GetAdapterIdentifier: Flags 0x{Flags:X} is not 0, "
                                   f"D3DENUM_WHQL_LEVEL or D3DENUM_NO_DRIVERVERSION")
        return D3DADAPTER_IDENTIFIER9(
            Driver="pyd3d9", Description="pyd3d9 headless software adapter",
            DeviceName="\\\\.\\DISPLAY1", DriverVersion=0 if Flags & 0x4 else (9 << 48),
            VendorId=0, DeviceId=0, SubSysId=0, Revision=0,
            DeviceIdentifier=uuid.UUID("7079d3d9-0000-4000-8000-000000000001"), WHQLLevel=0)

    def GetAdapterModeCount(self, Adapter, Format):
        """Get the number of display modes an adapter offers in a format.

        UINT GetAdapterModeCount(UINT Adapter, D3DFORMAT Format);

        Python: as in C.
        """
        _check_adapter("GetAdapterModeCount", Adapter)
        return len(adapter_modes(_int_arg("GetAdapterModeCount", "Format", Format)))

    def EnumAdapterModes(self, Adapter, Format, Mode):
        """Get display mode number Mode of an adapter in a format.

        HRESULT EnumAdapterModes(UINT Adapter, D3DFORMAT Format, UINT Mode, D3DDISPLAYMODE* pMode);

        Python: the out-parameter pMode is the return value (a D3DDISPLAYMODE).
        """
        _check_adapter("EnumAdapterModes", Adapter)
        modes = adapter_modes(_int_arg("EnumAdapterModes", "Format", Format))
        if not modes:
            raise NotAvailableError(f"EnumAdapterModes: Format {Format} is not a display format")
        if not isinstance(Mode, int) or not 0 <= Mode < len(modes):
            raise InvalidCallError(f"EnumAdapterModes: Mode {Mode!r} is not below "
                                   f"GetAdapterModeCount ({len(modes)})")
        return modes[Mode]

    def GetAdapterDisplayMode(self, Adapter):
        """Get the current display mode of an adapter.

        HRESULT GetAdapterDisplayMode(UINT Adapter, D3DDISPLAYMODE* pMode);

        Python: the out-parameter pMode is the return value (a D3DDISPLAYMODE).
        """
        _check_adapter("GetAdapterDisplayMode", Adapter)
        w, h, rate, fmt = DESKTOP_MODE
        return D3DDISPLAYMODE(Width=w, Height=h, RefreshRate=rate, Format=fmt)

    def GetAdapterMonitor(self, Adapter):
        """Get the monitor of an adapter.

        HMONITOR GetAdapterMonitor(UINT Adapter);

        Python: returns None.

        No monitor handle exists headless: None (NULL).
        """
        _check_adapter("GetAdapterMonitor", Adapter)
        return None

    # -- probes ---------------------------------------------------------------------------
    def CheckDeviceType(self, Adapter, DevType, AdapterFormat, BackBufferFormat, bWindowed):
        """Test whether a device type can run with an adapter and back-buffer format.

        HRESULT CheckDeviceType(UINT Adapter, D3DDEVTYPE DevType, D3DFORMAT AdapterFormat,
            D3DFORMAT BackBufferFormat, BOOL bWindowed);

        Python: the answer is returned, not raised: D3D_OK or D3DERR_NOTAVAILABLE (bad arguments
        still raise InvalidCallError).
        """
        _check_adapter("CheckDeviceType", Adapter)
        _int_arg("CheckDeviceType", "AdapterFormat", AdapterFormat)
        _int_arg("CheckDeviceType", "BackBufferFormat", BackBufferFormat)
        try:
            _check_devtype("CheckDeviceType", DevType)
        except NotAvailableError:
            return D3DERR_NOTAVAILABLE
        if AdapterFormat not in ADAPTER_FORMATS:
            return D3DERR_NOTAVAILABLE
        if bWindowed and AdapterFormat in FULLSCREEN_ONLY_FORMATS:
            return D3DERR_NOTAVAILABLE
        if BackBufferFormat == D3DFMT_UNKNOWN:
            if not bWindowed:
                raise InvalidCallError("CheckDeviceType: BackBufferFormat D3DFMT_UNKNOWN is only "
                                       "allowed when windowed")
            return D3D_OK
        if BackBufferFormat not in ADAPTER_FORMATS[AdapterFormat]:
            return D3DERR_NOTAVAILABLE
        return D3D_OK

    def CheckDeviceFormat(self, Adapter, DeviceType, AdapterFormat, Usage, RType, CheckFormat):
        """Test whether a format can be used as a resource type with a usage.

        HRESULT CheckDeviceFormat(UINT Adapter, D3DDEVTYPE DeviceType, D3DFORMAT AdapterFormat,
            DWORD Usage, D3DRESOURCETYPE RType, D3DFORMAT CheckFormat);

        Python: the answer is returned, not raised: D3D_OK, D3DERR_NOTAVAILABLE, or a success code
        such as D3DOK_NOAUTOGEN (bad arguments still raise InvalidCallError).
        """
        _check_adapter("CheckDeviceFormat", Adapter)
        try:
            _check_devtype("CheckDeviceFormat", DeviceType)
        except NotAvailableError:
            return D3DERR_NOTAVAILABLE
        for name, v in (("AdapterFormat", AdapterFormat), ("Usage", Usage), ("RType", RType),
                        ("CheckFormat", CheckFormat)):
            _int_arg("CheckDeviceFormat", name, v)
        return _format_support().check_device_format(DeviceType, AdapterFormat, Usage, RType,
                                                     CheckFormat)

    def CheckDeviceMultiSampleType(self, Adapter, DeviceType, SurfaceFormat, Windowed,
                                   MultiSampleType):
        """Test whether a multisample type is available for a surface format.

        HRESULT CheckDeviceMultiSampleType(UINT Adapter, D3DDEVTYPE DeviceType,
            D3DFORMAT SurfaceFormat, BOOL Windowed, D3DMULTISAMPLE_TYPE MultiSampleType,
            DWORD* pQualityLevels);

        Python: the out-parameter pQualityLevels is returned with the HRESULT as a tuple (hr,
        QualityLevels); the answer is returned, not raised.

        `(hr, QualityLevels)`: only D3DMULTISAMPLE_NONE exists, with 1 quality level.
        """
        _check_adapter("CheckDeviceMultiSampleType", Adapter)
        try:
            _check_devtype("CheckDeviceMultiSampleType", DeviceType)
        except NotAvailableError:
            return D3DERR_NOTAVAILABLE, 0
        if not isinstance(MultiSampleType, int) or not 0 <= MultiSampleType <= 16:
            raise InvalidCallError(f"CheckDeviceMultiSampleType: MultiSampleType "
                                   f"{MultiSampleType!r} is not a D3DMULTISAMPLE_TYPE (0-16)")
        if MultiSampleType == D3DMULTISAMPLE_NONE:
            return D3D_OK, 1
        return D3DERR_NOTAVAILABLE, 0

    def CheckDepthStencilMatch(self, Adapter, DeviceType, AdapterFormat, RenderTargetFormat,
                               DepthStencilFormat):
        """Test whether a depth-stencil format works with a render-target format.

        HRESULT CheckDepthStencilMatch(UINT Adapter, D3DDEVTYPE DeviceType,
            D3DFORMAT AdapterFormat, D3DFORMAT RenderTargetFormat, D3DFORMAT DepthStencilFormat);

        Python: the answer is returned, not raised: D3D_OK or D3DERR_NOTAVAILABLE.
        """
        _check_adapter("CheckDepthStencilMatch", Adapter)
        try:
            _check_devtype("CheckDepthStencilMatch", DeviceType)
        except NotAvailableError:
            return D3DERR_NOTAVAILABLE
        for name, v in (("AdapterFormat", AdapterFormat), ("RenderTargetFormat", RenderTargetFormat),
                        ("DepthStencilFormat", DepthStencilFormat)):
            _int_arg("CheckDepthStencilMatch", name, v)
        return _format_support().check_depth_stencil_match(DeviceType, AdapterFormat,
                                                           RenderTargetFormat, DepthStencilFormat)

    def CheckDeviceFormatConversion(self, Adapter, DeviceType, SourceFormat, TargetFormat):
        """Test whether StretchRect can convert between two formats.

        HRESULT CheckDeviceFormatConversion(UINT Adapter, D3DDEVTYPE DeviceType,
            D3DFORMAT SourceFormat, D3DFORMAT TargetFormat);

        Python: the answer is returned, not raised: D3D_OK or D3DERR_NOTAVAILABLE.
        """
        _check_adapter("CheckDeviceFormatConversion", Adapter)
        try:
            _check_devtype("CheckDeviceFormatConversion", DeviceType)
        except NotAvailableError:
            return D3DERR_NOTAVAILABLE
        _int_arg("CheckDeviceFormatConversion", "SourceFormat", SourceFormat)
        _int_arg("CheckDeviceFormatConversion", "TargetFormat", TargetFormat)
        return _format_support().check_device_format_conversion(DeviceType, SourceFormat,
                                                                TargetFormat)

    def GetDeviceCaps(self, Adapter, DeviceType):
        """Get the capabilities of a device type (REF and HAL have their own profiles).

        HRESULT GetDeviceCaps(UINT Adapter, D3DDEVTYPE DeviceType, D3DCAPS9* pCaps);

        Python: the out-parameter pCaps is the return value (a new D3DCAPS9).
        """
        _check_adapter("GetDeviceCaps", Adapter)
        _check_devtype("GetDeviceCaps", DeviceType)
        return device_caps(DeviceType)

    # -- devices --------------------------------------------------------------------------
    def CreateDevice(self, Adapter, DeviceType, hFocusWindow, BehaviorFlags,
                     pPresentationParameters):
        """Create a rendering device.

        HRESULT CreateDevice(UINT Adapter, D3DDEVTYPE DeviceType, HWND hFocusWindow,
            DWORD BehaviorFlags, D3DPRESENT_PARAMETERS* pPresentationParameters,
            IDirect3DDevice9** ppReturnedDeviceInterface);

        Python: the out-parameter ppReturnedDeviceInterface is the return value; hFocusWindow is
        None (headless) or a pyd3d9.window window; the values used are written back into
        pPresentationParameters, as in C.

        A new IDirect3DDevice9 (refcount 1, holding a reference to this object).

        Validation as D3D9 (spec §1): one adapter; HAL or REF; exactly one of the
        *_VERTEXPROCESSING flags; PUREDEVICE only with HARDWARE_VERTEXPROCESSING and the
        PUREDEVICE cap; present parameters per `present_parameters`. The values used are written
        back into `pPresentationParameters`. Windows may be None (headless).
        """
        from .device9 import IDirect3DDevice9
        from .present_parameters import resolve_present_parameters, write_back

        where = "CreateDevice"
        _check_adapter(where, Adapter)
        _check_devtype(where, DeviceType)
        flags = check_behavior_flags(where, BehaviorFlags)
        caps = device_caps(DeviceType)
        if flags & 0x40 and not caps.DevCaps & 0x10000:
            raise InvalidCallError(f"{where}: D3DCREATE_HARDWARE_VERTEXPROCESSING needs "
                                   f"D3DDEVCAPS_HWTRANSFORMANDLIGHT")
        if flags & 0x10 and not caps.DevCaps & 0x100000:
            raise InvalidCallError(f"{where}: D3DCREATE_PUREDEVICE is not supported by this device "
                                   f"type (no D3DDEVCAPS_PUREDEVICE)")
        used = resolve_present_parameters(where, pPresentationParameters, caps,
                                          self._depth_matcher(DeviceType), hFocusWindow)
        device = IDirect3DDevice9(self, DeviceType, hFocusWindow, flags, used)
        write_back(used, pPresentationParameters)
        return device

    def _depth_matcher(self, devtype):
        def match(adapter_fmt, backbuffer_fmt, depth_fmt) -> bool:
            return self.CheckDepthStencilMatch(0, devtype, adapter_fmt, backbuffer_fmt,
                                               depth_fmt) == D3D_OK
        return match


def check_behavior_flags(where: str, BehaviorFlags) -> int:
    """CreateDevice's BehaviorFlags rules: known bits, exactly one vertex-processing mode,
    PUREDEVICE only with HARDWARE_VERTEXPROCESSING."""
    if not isinstance(BehaviorFlags, int) or isinstance(BehaviorFlags, bool):
        raise InvalidCallError(f"{where}: BehaviorFlags must be an integer, got {BehaviorFlags!r}")
    flags = BehaviorFlags & 0xFFFFFFFF
    if flags & ~_KNOWN_CREATE_FLAGS:
        raise InvalidCallError(f"{where}: BehaviorFlags 0x{flags:X} has bits that are not "
                               f"D3DCREATE_ flags (0x{flags & ~_KNOWN_CREATE_FLAGS:X})")
    vp = flags & _VP_FLAGS
    if vp not in (0x20, 0x40, 0x80):
        raise InvalidCallError(f"{where}: BehaviorFlags must hold exactly one of "
                               f"D3DCREATE_SOFTWARE_/HARDWARE_/MIXED_VERTEXPROCESSING, got 0x{flags:X}")
    if flags & 0x10 and vp != 0x40:
        raise InvalidCallError(f"{where}: D3DCREATE_PUREDEVICE needs "
                               f"D3DCREATE_HARDWARE_VERTEXPROCESSING")
    return flags
