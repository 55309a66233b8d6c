"""Present parameters: the checks CreateDevice and Reset share, and the adapter's modes.

D3D9 validates D3DPRESENT_PARAMETERS the same way in both calls (spec §1) and writes the
values it actually used back into the caller's structure. `resolve_present_parameters`
returns a new, completed structure and never touches the caller's; `write_back` copies it.

A windowed zero width or height is what D3D9 replaces by the window's client size: the size
of a `pyd3d9.window.Window` given as hDeviceWindow (or focus window), and 640 × 480 (each
side on its own) when there is no window, as the client area of the missing window.
"""

from __future__ import annotations

import dataclasses

from ..constants import (D3DFMT_A1R5G5B5, D3DFMT_A2R10G10B10, D3DFMT_A8R8G8B8, D3DFMT_D15S1,
                         D3DFMT_D16, D3DFMT_D16_LOCKABLE, D3DFMT_D24FS8, D3DFMT_D24S8,
                         D3DFMT_D24X4S4, D3DFMT_D24X8, D3DFMT_D32, D3DFMT_D32F_LOCKABLE,
                         D3DFMT_R5G6B5, D3DFMT_UNKNOWN, D3DFMT_X1R5G5B5, D3DFMT_X8R8G8B8,
                         D3DMULTISAMPLE_NONE, D3DSWAPEFFECT_COPY, D3DSWAPEFFECT_DISCARD,
                         D3DSWAPEFFECT_FLIP)
from ..errors import InvalidCallError
from ..structs import D3DDISPLAYMODE, D3DPRESENT_PARAMETERS, as_index
from ..window import client_size_of

#: The desktop the headless adapter pretends to show.
DESKTOP_MODE = (1920, 1080, 60, D3DFMT_X8R8G8B8)
#: Client size of the missing window (see the module docstring).
HEADLESS_CLIENT_SIZE = (640, 480)

_MODE_SIZES = ((640, 480), (800, 600), (1024, 768), (1280, 720), (1280, 1024), (1920, 1080))
#: Adapter (display) formats and the back-buffer formats each accepts (spec §1).
ADAPTER_FORMATS = {
    D3DFMT_X8R8G8B8: (D3DFMT_X8R8G8B8, D3DFMT_A8R8G8B8),
    D3DFMT_X1R5G5B5: (D3DFMT_X1R5G5B5, D3DFMT_A1R5G5B5),
    D3DFMT_R5G6B5: (D3DFMT_R5G6B5,),
    D3DFMT_A2R10G10B10: (D3DFMT_A2R10G10B10,),
}
FULLSCREEN_ONLY_FORMATS = frozenset((D3DFMT_A2R10G10B10,))
DEPTH_FORMATS = frozenset((D3DFMT_D16_LOCKABLE, D3DFMT_D32, D3DFMT_D15S1, D3DFMT_D24S8,
                           D3DFMT_D24X8, D3DFMT_D24X4S4, D3DFMT_D16, D3DFMT_D32F_LOCKABLE,
                           D3DFMT_D24FS8))
_SWAP_EFFECTS = {D3DSWAPEFFECT_DISCARD: "DISCARD", D3DSWAPEFFECT_FLIP: "FLIP",
                 D3DSWAPEFFECT_COPY: "COPY"}
_INTERVALS = (0, 1, 2, 4, 8, 0x80000000)
_KNOWN_PRESENT_FLAGS = 0x1 | 0x2 | 0x4 | 0x10
MAX_BACK_BUFFERS = 3


def adapter_modes(fmt: int) -> list:
    """The display modes of the one adapter for adapter format `fmt` (empty if none)."""
    if fmt not in ADAPTER_FORMATS:
        return []
    return [D3DDISPLAYMODE(Width=w, Height=h, RefreshRate=60, Format=fmt) for w, h in _MODE_SIZES]


def adapter_format_for(backbuffer_format: int) -> int | None:
    """The display format a back-buffer format is shown in (A8R8G8B8 → X8R8G8B8), or None."""
    for adapter, backbuffers in ADAPTER_FORMATS.items():
        if backbuffer_format in backbuffers:
            return adapter
    return None


def _int(where: str, name: str, value) -> int:
    if isinstance(value, bool):
        return int(value)
    index = as_index(value)
    if index is None:
        raise InvalidCallError(f"{where}: pPresentationParameters.{name} must be an integer, "
                               f"got {value!r}")
    return index


def resolve_present_parameters(where: str, pp, caps, depth_match,
                               focus_window=None) -> D3DPRESENT_PARAMETERS:
    """Validate `pp` by D3D9's rules and return the completed parameters actually used.

    `depth_match(adapter_fmt, backbuffer_fmt, depth_fmt) -> bool` is the device type's
    CheckDepthStencilMatch answer. Raises INVALIDCALL naming the field and the rule.
    """
    if pp is None:
        raise InvalidCallError(f"{where}: pPresentationParameters is NULL")
    if not isinstance(pp, D3DPRESENT_PARAMETERS):
        raise InvalidCallError(f"{where}: pPresentationParameters must be a D3DPRESENT_PARAMETERS, "
                               f"got {type(pp).__name__}")
    p = dataclasses.replace(pp)
    for name in ("BackBufferWidth", "BackBufferHeight", "BackBufferFormat", "BackBufferCount",
                 "MultiSampleType", "MultiSampleQuality", "SwapEffect", "Windowed",
                 "EnableAutoDepthStencil", "AutoDepthStencilFormat", "Flags",
                 "FullScreen_RefreshRateInHz", "PresentationInterval"):
        value = _int(where, name, getattr(p, name))
        if name not in ("Windowed", "EnableAutoDepthStencil") and not 0 <= value < 1 << 32:
            raise InvalidCallError(f"{where}: pPresentationParameters.{name} = {value} is not a "
                                   f"32-bit unsigned value")
        setattr(p, name, value)

    if p.SwapEffect not in _SWAP_EFFECTS:
        raise InvalidCallError(f"{where}: SwapEffect {p.SwapEffect} is not D3DSWAPEFFECT_DISCARD (1), "
                               f"FLIP (2) or COPY (3) (OVERLAY and FLIPEX are Direct3D 9Ex only)")
    if p.BackBufferCount > MAX_BACK_BUFFERS:
        raise InvalidCallError(f"{where}: BackBufferCount {p.BackBufferCount} exceeds "
                               f"D3DPRESENT_BACK_BUFFERS_MAX ({MAX_BACK_BUFFERS})")
    if p.BackBufferCount == 0:
        p.BackBufferCount = 1
    if p.SwapEffect == D3DSWAPEFFECT_COPY and p.BackBufferCount > 1:
        raise InvalidCallError(f"{where}: D3DSWAPEFFECT_COPY allows exactly one back buffer, "
                               f"BackBufferCount is {p.BackBufferCount}")
    if p.PresentationInterval not in _INTERVALS:
        raise InvalidCallError(f"{where}: PresentationInterval 0x{p.PresentationInterval:X} is not a "
                               f"D3DPRESENT_INTERVAL_ value")
    if p.PresentationInterval not in (0,) and not p.PresentationInterval & caps.PresentationIntervals:
        raise InvalidCallError(f"{where}: PresentationInterval 0x{p.PresentationInterval:X} is not in "
                               f"the device's PresentationIntervals caps "
                               f"(0x{caps.PresentationIntervals:X})")
    if p.Flags & ~_KNOWN_PRESENT_FLAGS:
        raise InvalidCallError(f"{where}: Flags 0x{p.Flags:X} has bits that are not D3DPRESENTFLAG_ "
                               f"values of Direct3D 9 (LOCKABLE_BACKBUFFER, DISCARD_DEPTHSTENCIL, "
                               f"DEVICECLIP, VIDEO)")
    if p.Windowed:
        p.Windowed = 1
        if p.FullScreen_RefreshRateInHz != 0:
            raise InvalidCallError(f"{where}: a windowed device needs FullScreen_RefreshRateInHz 0, "
                                   f"got {p.FullScreen_RefreshRateInHz}")
        window = p.hDeviceWindow if p.hDeviceWindow is not None else focus_window
        client_width, client_height = client_size_of(window, HEADLESS_CLIENT_SIZE)
        if p.BackBufferWidth == 0:
            p.BackBufferWidth = client_width
        if p.BackBufferHeight == 0:
            p.BackBufferHeight = client_height
        if p.BackBufferFormat == D3DFMT_UNKNOWN:
            p.BackBufferFormat = DESKTOP_MODE[3]
        # A back buffer is a render target: no larger than the device can texture from or
        # render to (the caps' MaxTextureWidth/Height), rather than a MemoryError from numpy.
        if p.BackBufferWidth > caps.MaxTextureWidth or p.BackBufferHeight > caps.MaxTextureHeight:
            raise InvalidCallError(f"{where}: BackBufferWidth x BackBufferHeight "
                                   f"{p.BackBufferWidth}x{p.BackBufferHeight} exceeds the caps' "
                                   f"MaxTextureWidth x MaxTextureHeight "
                                   f"({caps.MaxTextureWidth}x{caps.MaxTextureHeight})")
        adapter_fmt = adapter_format_for(p.BackBufferFormat)
        if adapter_fmt is None or adapter_fmt in FULLSCREEN_ONLY_FORMATS:
            raise InvalidCallError(f"{where}: BackBufferFormat {p.BackBufferFormat} is not a windowed "
                                   f"back-buffer format (A8R8G8B8, X8R8G8B8, A1R5G5B5, X1R5G5B5, "
                                   f"R5G6B5)")
    else:
        if p.BackBufferFormat == D3DFMT_UNKNOWN:
            raise InvalidCallError(f"{where}: a full-screen device needs a BackBufferFormat "
                                   f"(D3DFMT_UNKNOWN is only allowed when windowed)")
        adapter_fmt = adapter_format_for(p.BackBufferFormat)
        if adapter_fmt is None:
            raise InvalidCallError(f"{where}: BackBufferFormat {p.BackBufferFormat} is not a "
                                   f"back-buffer format")
        modes = adapter_modes(adapter_fmt)
        if not any(m.Width == p.BackBufferWidth and m.Height == p.BackBufferHeight
                   and p.FullScreen_RefreshRateInHz in (0, m.RefreshRate) for m in modes):
            raise InvalidCallError(f"{where}: full screen {p.BackBufferWidth}x{p.BackBufferHeight} at "
                                   f"{p.FullScreen_RefreshRateInHz} Hz is not a display mode of the "
                                   f"adapter (see EnumAdapterModes)")
    if p.MultiSampleType != D3DMULTISAMPLE_NONE:
        raise InvalidCallError(f"{where}: MultiSampleType {p.MultiSampleType} is not available "
                               f"(the devices support only D3DMULTISAMPLE_NONE)")
    if p.MultiSampleQuality != 0:
        raise InvalidCallError(f"{where}: MultiSampleQuality {p.MultiSampleQuality} must be below the "
                               f"1 quality level D3DMULTISAMPLE_NONE has")
    if p.EnableAutoDepthStencil:
        p.EnableAutoDepthStencil = 1
        if p.AutoDepthStencilFormat not in DEPTH_FORMATS:
            raise InvalidCallError(f"{where}: AutoDepthStencilFormat {p.AutoDepthStencilFormat} is not "
                                   f"a depth-stencil format")
        if not depth_match(adapter_fmt, p.BackBufferFormat, p.AutoDepthStencilFormat):
            raise InvalidCallError(f"{where}: AutoDepthStencilFormat {p.AutoDepthStencilFormat} does "
                                   f"not match BackBufferFormat {p.BackBufferFormat} "
                                   f"(CheckDepthStencilMatch)")
    return p


def write_back(src: D3DPRESENT_PARAMETERS, dst: D3DPRESENT_PARAMETERS) -> None:
    """Copy the values used into the caller's structure, as D3D9 does."""
    for f in dataclasses.fields(D3DPRESENT_PARAMETERS):
        setattr(dst, f.name, getattr(src, f.name))
