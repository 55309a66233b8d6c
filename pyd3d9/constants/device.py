"""Device creation, presentation, queries, state blocks and Clear (d3d9.h, d3d9types.h)."""

from __future__ import annotations

from enum import IntEnum, IntFlag

from ._export import export

D3D_SDK_VERSION = 32
D3D9b_SDK_VERSION = 31
D3DADAPTER_DEFAULT = 0
D3DPRESENT_RATE_DEFAULT = 0
D3DPRESENT_BACK_BUFFERS_MAX = 3
D3DPRESENT_BACK_BUFFERS_MAX_EX = 30
D3DCURSOR_IMMEDIATE_UPDATE = 1
D3DSPD_IUNKNOWN = 1
# windef.h: tutorials write `pp.Windowed = TRUE`.
TRUE = 1
FALSE = 0


class D3DDEVTYPE(IntEnum):
    HAL = 1
    REF = 2
    SW = 3
    NULLREF = 4


class D3DCREATE(IntFlag):
    """CreateDevice BehaviorFlags; exactly one *_VERTEXPROCESSING flag is required."""
    FPU_PRESERVE = 0x2
    MULTITHREADED = 0x4
    PUREDEVICE = 0x10
    SOFTWARE_VERTEXPROCESSING = 0x20
    HARDWARE_VERTEXPROCESSING = 0x40
    MIXED_VERTEXPROCESSING = 0x80
    DISABLE_DRIVER_MANAGEMENT = 0x100
    ADAPTERGROUP_DEVICE = 0x200
    DISABLE_DRIVER_MANAGEMENT_EX = 0x400
    NOWINDOWCHANGES = 0x800
    DISABLE_PSGP_THREADING = 0x2000
    ENABLE_PRESENTSTATS = 0x4000
    DISABLE_PRINTSCREEN = 0x8000
    SCREENSAVER = 0x10000000


class D3DENUM(IntFlag):
    """GetAdapterIdentifier flags."""
    WHQL_LEVEL = 0x2
    NO_DRIVERVERSION = 0x4


class D3DSWAPEFFECT(IntEnum):
    """OVERLAY and FLIPEX are 9Ex only."""
    DISCARD = 1
    FLIP = 2
    COPY = 3
    OVERLAY = 4
    FLIPEX = 5


class D3DPRESENTFLAG(IntFlag):
    """D3DPRESENT_PARAMETERS.Flags; the bits above VIDEO are 9Ex only."""
    LOCKABLE_BACKBUFFER = 0x1
    DISCARD_DEPTHSTENCIL = 0x2
    DEVICECLIP = 0x4
    VIDEO = 0x10
    NOAUTOROTATE = 0x20
    UNPRUNEDMODE = 0x40
    OVERLAY_LIMITEDRGB = 0x80
    OVERLAY_YCbCr_BT709 = 0x100
    OVERLAY_YCbCr_xvYCC = 0x200
    RESTRICTED_CONTENT = 0x400
    RESTRICT_SHARED_RESOURCE_DRIVER = 0x800


class D3DPRESENT(IntFlag):
    """IDirect3DSwapChain9::Present dwFlags."""
    DONOTWAIT = 0x1
    LINEAR_CONTENT = 0x2
    DONOTFLIP = 0x4
    FLIPRESTART = 0x8
    VIDEO_RESTRICT_TO_MONITOR = 0x10
    UPDATEOVERLAYONLY = 0x20
    HIDEOVERLAY = 0x40
    UPDATECOLORKEY = 0x80
    FORCEIMMEDIATE = 0x100


class D3DBACKBUFFER_TYPE(IntEnum):
    MONO = 0
    LEFT = 1
    RIGHT = 2


class D3DSGR(IntEnum):
    """SetGammaRamp flags."""
    NO_CALIBRATION = 0
    CALIBRATE = 1


class D3DCLEAR(IntFlag):
    TARGET = 0x1
    ZBUFFER = 0x2
    STENCIL = 0x4


class D3DSTATEBLOCKTYPE(IntEnum):
    ALL = 1
    PIXELSTATE = 2
    VERTEXSTATE = 3


class D3DQUERYTYPE(IntEnum):
    """CreateQuery types; MEMORYPRESSURE is 9Ex only."""
    VCACHE = 4
    RESOURCEMANAGER = 5
    VERTEXSTATS = 6
    EVENT = 8
    OCCLUSION = 9
    TIMESTAMP = 10
    TIMESTAMPDISJOINT = 11
    TIMESTAMPFREQ = 12
    PIPELINETIMINGS = 13
    INTERFACETIMINGS = 14
    VERTEXTIMINGS = 15
    PIXELTIMINGS = 16
    BANDWIDTHTIMINGS = 17
    CACHEUTILIZATION = 18
    MEMORYPRESSURE = 19


class D3DISSUE(IntFlag):
    END = 0x1
    BEGIN = 0x2


class D3DGETDATA(IntFlag):
    FLUSH = 0x1


__all__ = [
    "D3D_SDK_VERSION", "D3D9b_SDK_VERSION", "D3DADAPTER_DEFAULT", "D3DPRESENT_RATE_DEFAULT",
    "D3DPRESENT_BACK_BUFFERS_MAX", "D3DPRESENT_BACK_BUFFERS_MAX_EX", "D3DCURSOR_IMMEDIATE_UPDATE",
    "D3DSPD_IUNKNOWN", "TRUE", "FALSE",
]
__all__ += export(globals(), D3DDEVTYPE, "D3DDEVTYPE_")
__all__ += export(globals(), D3DCREATE, "D3DCREATE_")
__all__ += export(globals(), D3DENUM, "D3DENUM_")
__all__ += export(globals(), D3DSWAPEFFECT, "D3DSWAPEFFECT_")
__all__ += export(globals(), D3DPRESENTFLAG, "D3DPRESENTFLAG_")
__all__ += export(globals(), D3DPRESENT, "D3DPRESENT_")
__all__ += export(globals(), D3DBACKBUFFER_TYPE, "D3DBACKBUFFER_TYPE_")
__all__ += export(globals(), D3DSGR, "D3DSGR_")
__all__ += export(globals(), D3DCLEAR, "D3DCLEAR_")
__all__ += export(globals(), D3DSTATEBLOCKTYPE, "D3DSBT_")
__all__ += export(globals(), D3DQUERYTYPE, "D3DQUERYTYPE_")
__all__ += export(globals(), D3DISSUE, "D3DISSUE_")
__all__ += export(globals(), D3DGETDATA, "D3DGETDATA_")
