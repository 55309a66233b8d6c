"""The D3D9 structures as dataclasses, and the coercions the runtime applies to arguments.

Every structure has the C field names in C order, so a port can write
``D3DVIEWPORT9(0, 0, 64, 64, 0.0, 1.0)`` or ``pp.BackBufferWidth = 640``.  Fields
default to zero (None for handles and pointers), as a ``memset(&s, 0, sizeof s)``
or ``= {}`` would leave them; nested structures default to fresh zero instances.
The classes use ``__slots__`` so that a misspelt field (``pp.BackBufferWidht``)
raises instead of silently creating an attribute the runtime never reads.

Enum-typed fields hold plain ints (``D3DFMT_X8R8G8B8``), as in C.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InvalidCallError

_struct = dataclass(slots=True)


# --- small value types (d3d9types.h, windef.h) --------------------------------

@_struct
class D3DVECTOR:
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0


@_struct
class D3DCOLORVALUE:
    r: float = 0.0
    g: float = 0.0
    b: float = 0.0
    a: float = 0.0


@_struct
class D3DRECT:
    x1: int = 0
    y1: int = 0
    x2: int = 0
    y2: int = 0


@_struct
class RECT:
    left: int = 0
    top: int = 0
    right: int = 0
    bottom: int = 0


@_struct
class POINT:
    x: int = 0
    y: int = 0


@_struct
class PALETTEENTRY:
    """One texture-palette entry (wingdi.h); for D3D9 palettes peFlags is the alpha."""

    peRed: int = 0
    peGreen: int = 0
    peBlue: int = 0
    peFlags: int = 0


@_struct
class D3DBOX:
    Left: int = 0
    Top: int = 0
    Right: int = 0
    Bottom: int = 0
    Front: int = 0
    Back: int = 0


# --- D3DMATRIX ----------------------------------------------------------------

_MATRIX_FIELDS = tuple(f"_{r}{c}" for r in range(1, 5) for c in range(1, 5))


class _MatrixRow:
    """Row ``i`` of a D3DMATRIX, so that ``mat.m[i][j]`` reads and writes the field _ij."""

    __slots__ = ("_matrix", "_row")

    def __init__(self, matrix: "D3DMATRIX", row: int) -> None:
        self._matrix, self._row = matrix, row

    def _name(self, col: int) -> str:
        if not -4 <= col < 4:
            raise IndexError("D3DMATRIX column index out of range")
        return _MATRIX_FIELDS[self._row * 4 + col % 4]

    def __getitem__(self, col: int) -> float:
        return getattr(self._matrix, self._name(col))

    def __setitem__(self, col: int, value: float) -> None:
        setattr(self._matrix, self._name(col), value)

    def __len__(self) -> int:
        return 4

    def __iter__(self):
        return (self[c] for c in range(4))

    def __repr__(self) -> str:
        return repr(list(self))


class _MatrixRows:
    """The ``m[4][4]`` view of a D3DMATRIX (the union member of the C struct)."""

    __slots__ = ("_matrix",)

    def __init__(self, matrix: "D3DMATRIX") -> None:
        self._matrix = matrix

    def __getitem__(self, row: int) -> _MatrixRow:
        if not -4 <= row < 4:
            raise IndexError("D3DMATRIX row index out of range")
        return _MatrixRow(self._matrix, row % 4)

    def __len__(self) -> int:
        return 4

    def __iter__(self):
        return (self[r] for r in range(4))

    def __repr__(self) -> str:
        return repr([list(row) for row in self])


@_struct
class D3DMATRIX:
    """Row-major 4x4 matrix used with row vectors (v' = v·M); translation is in _41.._43.

    ``m`` gives the C union's ``m[4][4]`` view (``mat.m[3][0] is mat._41``);
    ``numpy.asarray(mat)`` gives a float32 (4, 4) copy.
    """
    _11: float = 0.0
    _12: float = 0.0
    _13: float = 0.0
    _14: float = 0.0
    _21: float = 0.0
    _22: float = 0.0
    _23: float = 0.0
    _24: float = 0.0
    _31: float = 0.0
    _32: float = 0.0
    _33: float = 0.0
    _34: float = 0.0
    _41: float = 0.0
    _42: float = 0.0
    _43: float = 0.0
    _44: float = 0.0

    @property
    def m(self) -> _MatrixRows:
        return _MatrixRows(self)

    @m.setter
    def m(self, rows) -> None:
        for name, value in zip(_MATRIX_FIELDS, as_matrix(rows, "m").ravel().tolist()):
            setattr(self, name, value)

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        a = np.array([getattr(self, n) for n in _MATRIX_FIELDS], dtype=np.float32).reshape(4, 4)
        return a if dtype is None else a.astype(dtype)

    @classmethod
    def from_array(cls, a) -> "D3DMATRIX":
        """A D3DMATRIX from anything :func:`as_matrix` accepts."""
        return cls(*as_matrix(a, "a").ravel().tolist())

    @classmethod
    def identity(cls) -> "D3DMATRIX":
        """A new identity matrix (a Python convenience; D3DXMatrixIdentity is the D3DX form)."""
        return cls(_11=1.0, _22=1.0, _33=1.0, _44=1.0)


# --- lighting -------------------------------------------------------------------

@_struct
class D3DMATERIAL9:
    Diffuse: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Ambient: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Specular: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Emissive: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Power: float = 0.0


@_struct
class D3DLIGHT9:
    Type: int = 0
    Diffuse: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Specular: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Ambient: D3DCOLORVALUE = field(default_factory=D3DCOLORVALUE)
    Position: D3DVECTOR = field(default_factory=D3DVECTOR)
    Direction: D3DVECTOR = field(default_factory=D3DVECTOR)
    Range: float = 0.0
    Falloff: float = 0.0
    Attenuation0: float = 0.0
    Attenuation1: float = 0.0
    Attenuation2: float = 0.0
    Theta: float = 0.0
    Phi: float = 0.0


# --- device, presentation, adapters ----------------------------------------------

@_struct
class D3DVIEWPORT9:
    X: int = 0
    Y: int = 0
    Width: int = 0
    Height: int = 0
    MinZ: float = 0.0
    MaxZ: float = 0.0


@_struct
class D3DCLIPSTATUS9:
    ClipUnion: int = 0
    ClipIntersection: int = 0


@_struct
class D3DPRESENT_PARAMETERS:
    BackBufferWidth: int = 0
    BackBufferHeight: int = 0
    BackBufferFormat: int = 0
    BackBufferCount: int = 0
    MultiSampleType: int = 0
    MultiSampleQuality: int = 0
    SwapEffect: int = 0
    hDeviceWindow: Any = None
    Windowed: int = 0
    EnableAutoDepthStencil: int = 0
    AutoDepthStencilFormat: int = 0
    Flags: int = 0
    FullScreen_RefreshRateInHz: int = 0
    PresentationInterval: int = 0


@_struct
class D3DDISPLAYMODE:
    Width: int = 0
    Height: int = 0
    RefreshRate: int = 0
    Format: int = 0


@_struct
class D3DDEVICE_CREATION_PARAMETERS:
    AdapterOrdinal: int = 0
    DeviceType: int = 0
    hFocusWindow: Any = None
    BehaviorFlags: int = 0


@_struct
class D3DRASTER_STATUS:
    InVBlank: int = 0
    ScanLine: int = 0


def _zero_ramp() -> list[int]:
    return [0] * 256


@_struct
class D3DGAMMARAMP:
    """Three 256-entry WORD tables."""
    red: list[int] = field(default_factory=_zero_ramp)
    green: list[int] = field(default_factory=_zero_ramp)
    blue: list[int] = field(default_factory=_zero_ramp)


@_struct
class D3DADAPTER_IDENTIFIER9:
    """Strings are ``str`` (char[512], char[512], char[32] in C); DriverVersion is the 64-bit
    LARGE_INTEGER, with the C low/high DWORD halves as properties."""
    Driver: str = ""
    Description: str = ""
    DeviceName: str = ""
    DriverVersion: int = 0
    VendorId: int = 0
    DeviceId: int = 0
    SubSysId: int = 0
    Revision: int = 0
    DeviceIdentifier: uuid.UUID = uuid.UUID(int=0)
    WHQLLevel: int = 0

    @property
    def DriverVersionLowPart(self) -> int:
        return self.DriverVersion & 0xFFFFFFFF

    @property
    def DriverVersionHighPart(self) -> int:
        return (self.DriverVersion >> 32) & 0xFFFFFFFF


@_struct
class D3DVSHADERCAPS2_0:
    Caps: int = 0
    DynamicFlowControlDepth: int = 0
    NumTemps: int = 0
    StaticFlowControlDepth: int = 0


@_struct
class D3DPSHADERCAPS2_0:
    Caps: int = 0
    DynamicFlowControlDepth: int = 0
    NumTemps: int = 0
    StaticFlowControlDepth: int = 0
    NumInstructionSlots: int = 0


@_struct
class D3DCAPS9:
    """Every field of d3d9caps.h's D3DCAPS9, in header order."""
    DeviceType: int = 0
    AdapterOrdinal: int = 0
    Caps: int = 0
    Caps2: int = 0
    Caps3: int = 0
    PresentationIntervals: int = 0
    CursorCaps: int = 0
    DevCaps: int = 0
    PrimitiveMiscCaps: int = 0
    RasterCaps: int = 0
    ZCmpCaps: int = 0
    SrcBlendCaps: int = 0
    DestBlendCaps: int = 0
    AlphaCmpCaps: int = 0
    ShadeCaps: int = 0
    TextureCaps: int = 0
    TextureFilterCaps: int = 0
    CubeTextureFilterCaps: int = 0
    VolumeTextureFilterCaps: int = 0
    TextureAddressCaps: int = 0
    VolumeTextureAddressCaps: int = 0
    LineCaps: int = 0
    MaxTextureWidth: int = 0
    MaxTextureHeight: int = 0
    MaxVolumeExtent: int = 0
    MaxTextureRepeat: int = 0
    MaxTextureAspectRatio: int = 0
    MaxAnisotropy: int = 0
    MaxVertexW: float = 0.0
    GuardBandLeft: float = 0.0
    GuardBandTop: float = 0.0
    GuardBandRight: float = 0.0
    GuardBandBottom: float = 0.0
    ExtentsAdjust: float = 0.0
    StencilCaps: int = 0
    FVFCaps: int = 0
    TextureOpCaps: int = 0
    MaxTextureBlendStages: int = 0
    MaxSimultaneousTextures: int = 0
    VertexProcessingCaps: int = 0
    MaxActiveLights: int = 0
    MaxUserClipPlanes: int = 0
    MaxVertexBlendMatrices: int = 0
    MaxVertexBlendMatrixIndex: int = 0
    MaxPointSize: float = 0.0
    MaxPrimitiveCount: int = 0
    MaxVertexIndex: int = 0
    MaxStreams: int = 0
    MaxStreamStride: int = 0
    VertexShaderVersion: int = 0
    MaxVertexShaderConst: int = 0
    PixelShaderVersion: int = 0
    PixelShader1xMaxValue: float = 0.0
    DevCaps2: int = 0
    MaxNpatchTessellationLevel: float = 0.0
    Reserved5: int = 0
    MasterAdapterOrdinal: int = 0
    AdapterOrdinalInGroup: int = 0
    NumberOfAdaptersInGroup: int = 0
    DeclTypes: int = 0
    NumSimultaneousRTs: int = 0
    StretchRectFilterCaps: int = 0
    VS20Caps: D3DVSHADERCAPS2_0 = field(default_factory=D3DVSHADERCAPS2_0)
    PS20Caps: D3DPSHADERCAPS2_0 = field(default_factory=D3DPSHADERCAPS2_0)
    VertexTextureFilterCaps: int = 0
    MaxVShaderInstructionsExecuted: int = 0
    MaxPShaderInstructionsExecuted: int = 0
    MaxVertexShader30InstructionSlots: int = 0
    MaxPixelShader30InstructionSlots: int = 0


# --- resources -------------------------------------------------------------------

@_struct
class D3DSURFACE_DESC:
    Format: int = 0
    Type: int = 0
    Usage: int = 0
    Pool: int = 0
    MultiSampleType: int = 0
    MultiSampleQuality: int = 0
    Width: int = 0
    Height: int = 0


@_struct
class D3DVOLUME_DESC:
    Format: int = 0
    Type: int = 0
    Usage: int = 0
    Pool: int = 0
    Width: int = 0
    Height: int = 0
    Depth: int = 0


@_struct
class D3DVERTEXBUFFER_DESC:
    Format: int = 0
    Type: int = 0
    Usage: int = 0
    Pool: int = 0
    Size: int = 0
    FVF: int = 0


@_struct
class D3DINDEXBUFFER_DESC:
    Format: int = 0
    Type: int = 0
    Usage: int = 0
    Pool: int = 0
    Size: int = 0


@_struct
class D3DLOCKED_RECT:
    """pBits is the writable uint8 numpy view the lock hands out (None when not locked)."""
    Pitch: int = 0
    pBits: Any = None


@_struct
class D3DLOCKED_BOX:
    RowPitch: int = 0
    SlicePitch: int = 0
    pBits: Any = None


@_struct
class D3DVERTEXELEMENT9:
    """One vertex-declaration element: WORD Stream, WORD Offset, then four BYTEs."""
    Stream: int = 0
    Offset: int = 0
    Type: int = 0
    Method: int = 0
    Usage: int = 0
    UsageIndex: int = 0


@_struct
class D3DRECTPATCH_INFO:
    StartVertexOffsetWidth: int = 0
    StartVertexOffsetHeight: int = 0
    Width: int = 0
    Height: int = 0
    Stride: int = 0
    Basis: int = 0
    Degree: int = 0


@_struct
class D3DTRIPATCH_INFO:
    StartVertexOffset: int = 0
    NumVertices: int = 0
    Basis: int = 0
    Degree: int = 0


# --- query results ----------------------------------------------------------------

@_struct
class D3DDEVINFO_VCACHE:
    Pattern: int = 0
    OptMethod: int = 0
    CacheSize: int = 0
    MagicNumber: int = 0


@_struct
class D3DDEVINFO_D3DVERTEXSTATS:
    NumRenderedTriangles: int = 0
    NumExtraClippingTriangles: int = 0


@_struct
class D3DRESOURCESTATS:
    bThrashing: int = 0
    ApproxBytesDownloaded: int = 0
    NumEvicts: int = 0
    NumVidCreates: int = 0
    LastPri: int = 0
    NumUsed: int = 0
    NumUsedInVidMem: int = 0
    WorkingSet: int = 0
    WorkingSetBytes: int = 0
    TotalManaged: int = 0
    TotalBytes: int = 0


def _resource_stats() -> list[D3DRESOURCESTATS]:
    return [D3DRESOURCESTATS() for _ in range(8)]     # D3DRTYPECOUNT entries


@_struct
class D3DDEVINFO_RESOURCEMANAGER:
    """stats[D3DRTYPECOUNT], indexed by D3DRESOURCETYPE (entry 0 unused)."""
    stats: list[D3DRESOURCESTATS] = field(default_factory=_resource_stats)


# --- argument coercion ---------------------------------------------------------------

def _type_name(x) -> str:
    return "None" if x is None else type(x).__name__


_FLOAT32 = np.dtype(np.float32)


def as_matrix(x, name: str = "pMatrix") -> np.ndarray:
    """A fresh float32 (4, 4) array from a D3DMATRIX, anything with ``__array__`` (a
    D3DXMATRIX, a numpy array), 16 numbers, or 4 rows of 4.  Raises D3DERR_INVALIDCALL
    naming ``name`` otherwise."""
    if isinstance(x, D3DMATRIX):
        return x.__array__()
    if type(x) is np.ndarray and x.dtype == _FLOAT32 and x.shape == (4, 4):
        return x.copy()              # the common case: a float32 4x4 array, copied as is
    if x is None:
        raise InvalidCallError(f"{name} is NULL; a 4x4 matrix is required")
    try:
        a = np.array(x, dtype=np.float32)
    except (TypeError, ValueError) as exc:
        raise InvalidCallError(f"{name} must be a D3DMATRIX, a 4x4 array or 16 numbers, "
                               f"not {_type_name(x)} ({exc})") from None
    if a.shape == (16,):
        return a.reshape(4, 4)
    if a.shape != (4, 4):
        raise InvalidCallError(f"{name} must be a D3DMATRIX, a 4x4 array or 16 numbers; "
                               f"got shape {a.shape}")
    return a


def _components(x, attrs: tuple[str, ...], name: str, what: str) -> list[float]:
    """The float components of ``x``: from attributes ``attrs``, or a sequence/array of that length."""
    if x is None:
        raise InvalidCallError(f"{name} is NULL; a {what} is required")
    if all(hasattr(x, a) for a in attrs):
        source = [getattr(x, a) for a in attrs]
    else:
        source = x
    try:
        a = np.array(source, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidCallError(f"{name} must be a {what} or {len(attrs)} numbers, "
                               f"not {_type_name(x)} ({exc})") from None
    if a.shape != (len(attrs),):
        raise InvalidCallError(f"{name} must be a {what} or {len(attrs)} numbers; "
                               f"got shape {a.shape}")
    return a.tolist()


def as_index(x) -> int | None:
    """``x`` as a Python int if it is an integer (int, numpy integer, 0-d integer array), else
    None.  bool is not an integer here, and neither is a numpy array of several values: it has
    ``__index__`` but raises TypeError from it, which callers must not let escape."""
    if type(x) is int:               # the common case, checked first
        return x
    if isinstance(x, (bool, np.bool_)) or not hasattr(x, "__index__"):
        return None
    try:
        return x.__index__()
    except TypeError:
        return None


def as_long(x) -> int | None:
    """``x`` as a Python int if it is an integer that fits a C LONG (the type of RECT and
    D3DRECT sides), else None.  Floats are not LONGs: truncating 1.5 or failing on inf deep
    inside a call would hide the caller's mistake."""
    v = as_index(x)
    return v if v is not None and -(1 << 31) <= v < (1 << 31) else None


def as_color_value(x, name: str = "color") -> D3DCOLORVALUE:
    """A fresh D3DCOLORVALUE from one, from anything with r, g, b, a (D3DXCOLOR), or 4 numbers."""
    return D3DCOLORVALUE(*_components(x, ("r", "g", "b", "a"), name, "D3DCOLORVALUE"))


def as_vector(x, name: str = "vector") -> D3DVECTOR:
    """A fresh D3DVECTOR from one, from anything with x, y, z (D3DXVECTOR3), or 3 numbers."""
    return D3DVECTOR(*_components(x, ("x", "y", "z"), name, "D3DVECTOR"))


__all__ = [
    "D3DVECTOR", "D3DCOLORVALUE", "D3DRECT", "RECT", "POINT", "PALETTEENTRY", "D3DBOX", "D3DMATRIX",
    "D3DMATERIAL9", "D3DLIGHT9", "D3DVIEWPORT9", "D3DCLIPSTATUS9", "D3DPRESENT_PARAMETERS",
    "D3DDISPLAYMODE", "D3DDEVICE_CREATION_PARAMETERS", "D3DRASTER_STATUS", "D3DGAMMARAMP",
    "D3DADAPTER_IDENTIFIER9", "D3DVSHADERCAPS2_0", "D3DPSHADERCAPS2_0", "D3DCAPS9",
    "D3DSURFACE_DESC", "D3DVOLUME_DESC", "D3DVERTEXBUFFER_DESC", "D3DINDEXBUFFER_DESC",
    "D3DLOCKED_RECT", "D3DLOCKED_BOX", "D3DVERTEXELEMENT9", "D3DRECTPATCH_INFO",
    "D3DTRIPATCH_INFO", "D3DDEVINFO_VCACHE", "D3DDEVINFO_D3DVERTEXSTATS", "D3DRESOURCESTATS",
    "D3DDEVINFO_RESOURCEMANAGER", "as_matrix", "as_color_value", "as_vector",
]
