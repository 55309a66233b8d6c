"""HRESULT codes and the exceptions that carry them.

D3D9 reports failure through HRESULTs; pyd3d9 raises them as :class:`D3DError`
so a ported tutorial's ``if (FAILED(hr))`` becomes ``except D3DError``.  Each
failing code has its own subclass so callers can catch exactly one condition
(``except DeviceLostError``) while ``.hresult`` still holds the unsigned 32-bit
value that compares equal to the C constant.

The numeric codes live here rather than in :mod:`pyd3d9.constants` so that this
module depends on nothing; ``constants`` re-exports them.
"""

from __future__ import annotations

from typing import NoReturn

_FACD3D = 0x876


def _d3d_failure(code: int) -> int:
    """MAKE_D3DHRESULT: severity 1, facility 0x876 (d3d9.h)."""
    return 0x80000000 | (_FACD3D << 16) | code


def _d3d_status(code: int) -> int:
    """MAKE_D3DSTATUS: severity 0, facility 0x876 (d3d9.h)."""
    return (_FACD3D << 16) | code


# --- success codes -----------------------------------------------------------
S_OK = 0
D3D_OK = 0
S_FALSE = 1
D3DOK_NOAUTOGEN = _d3d_status(2159)                      # 0x0876086F
S_NOT_RESIDENT = _d3d_status(2165)                       # 9Ex residency reports
S_RESIDENT_IN_SHARED_MEMORY = _d3d_status(2166)
S_PRESENT_MODE_CHANGED = _d3d_status(2167)
S_PRESENT_OCCLUDED = _d3d_status(2168)

# --- texture-stage / ValidateDevice failures ---------------------------------
D3DERR_WRONGTEXTUREFORMAT = _d3d_failure(2072)           # 0x88760818
D3DERR_UNSUPPORTEDCOLOROPERATION = _d3d_failure(2073)
D3DERR_UNSUPPORTEDCOLORARG = _d3d_failure(2074)
D3DERR_UNSUPPORTEDALPHAOPERATION = _d3d_failure(2075)
D3DERR_UNSUPPORTEDALPHAARG = _d3d_failure(2076)
D3DERR_TOOMANYOPERATIONS = _d3d_failure(2077)
D3DERR_CONFLICTINGTEXTUREFILTER = _d3d_failure(2078)
D3DERR_UNSUPPORTEDFACTORVALUE = _d3d_failure(2079)
D3DERR_CONFLICTINGRENDERSTATE = _d3d_failure(2081)
D3DERR_UNSUPPORTEDTEXTUREFILTER = _d3d_failure(2082)
D3DERR_CONFLICTINGTEXTUREPALETTE = _d3d_failure(2086)
D3DERR_DRIVERINTERNALERROR = _d3d_failure(2087)          # 0x88760827

# --- general D3D failures ----------------------------------------------------
D3DERR_NOTFOUND = _d3d_failure(2150)                     # 0x88760866
D3DERR_MOREDATA = _d3d_failure(2151)
D3DERR_DEVICELOST = _d3d_failure(2152)
D3DERR_DEVICENOTRESET = _d3d_failure(2153)
D3DERR_NOTAVAILABLE = _d3d_failure(2154)
D3DERR_OUTOFVIDEOMEMORY = _d3d_failure(380)              # 0x8876017C
D3DERR_INVALIDDEVICE = _d3d_failure(2155)
D3DERR_INVALIDCALL = _d3d_failure(2156)                  # 0x8876086C
D3DERR_DRIVERINVALIDCALL = _d3d_failure(2157)
D3DERR_WASSTILLDRAWING = _d3d_failure(540)               # 0x8876021C

# --- Direct3D 9Ex failures (named so that codes from 9Ex code read well) -----
D3DERR_DEVICEREMOVED = _d3d_failure(2160)                # 0x88760870
D3DERR_DEVICEHUNG = _d3d_failure(2164)                   # 0x88760874
D3DERR_UNSUPPORTEDOVERLAY = _d3d_failure(2171)
D3DERR_UNSUPPORTEDOVERLAYFORMAT = _d3d_failure(2172)
D3DERR_CANNOTPROTECTCONTENT = _d3d_failure(2173)
D3DERR_UNSUPPORTEDCRYPTO = _d3d_failure(2174)
D3DERR_PRESENT_STATISTICS_DISJOINT = _d3d_failure(2180)

# --- D3DX failures (d3dx9.h: enum _D3DXERR starts at MAKE_DDHRESULT(2900)) ----
D3DXERR_CANNOTMODIFYINDEXBUFFER = _d3d_failure(2900)     # 0x88760B54
D3DXERR_INVALIDMESH = _d3d_failure(2901)
D3DXERR_CANNOTATTRSORT = _d3d_failure(2902)
D3DXERR_SKINNINGNOTSUPPORTED = _d3d_failure(2903)
D3DXERR_TOOMANYINFLUENCES = _d3d_failure(2904)
D3DXERR_INVALIDDATA = _d3d_failure(2905)                 # 0x88760B59
D3DXERR_LOADEDMESHASNODATA = _d3d_failure(2906)
D3DXERR_DUPLICATENAMEDFRAGMENT = _d3d_failure(2907)
D3DXERR_CANNOTREMOVELASTITEM = _d3d_failure(2908)        # 0x88760B5C

# --- generic COM failures (winerror.h) ---------------------------------------
E_NOTIMPL = 0x80004001
E_NOINTERFACE = 0x80004002
E_POINTER = 0x80004003
E_ABORT = 0x80004004
E_FAIL = 0x80004005
E_UNEXPECTED = 0x8000FFFF
E_ACCESSDENIED = 0x80070005
E_HANDLE = 0x80070006
E_OUTOFMEMORY = 0x8007000E
E_INVALIDARG = 0x80070057

_HRESULT_SYMBOLS = [
    "D3D_OK", "S_FALSE", "D3DOK_NOAUTOGEN", "S_NOT_RESIDENT", "S_RESIDENT_IN_SHARED_MEMORY",
    "S_PRESENT_MODE_CHANGED", "S_PRESENT_OCCLUDED",
    "D3DERR_WRONGTEXTUREFORMAT", "D3DERR_UNSUPPORTEDCOLOROPERATION", "D3DERR_UNSUPPORTEDCOLORARG",
    "D3DERR_UNSUPPORTEDALPHAOPERATION", "D3DERR_UNSUPPORTEDALPHAARG", "D3DERR_TOOMANYOPERATIONS",
    "D3DERR_CONFLICTINGTEXTUREFILTER", "D3DERR_UNSUPPORTEDFACTORVALUE",
    "D3DERR_CONFLICTINGRENDERSTATE", "D3DERR_UNSUPPORTEDTEXTUREFILTER",
    "D3DERR_CONFLICTINGTEXTUREPALETTE", "D3DERR_DRIVERINTERNALERROR",
    "D3DERR_NOTFOUND", "D3DERR_MOREDATA", "D3DERR_DEVICELOST", "D3DERR_DEVICENOTRESET",
    "D3DERR_NOTAVAILABLE", "D3DERR_OUTOFVIDEOMEMORY", "D3DERR_INVALIDDEVICE", "D3DERR_INVALIDCALL",
    "D3DERR_DRIVERINVALIDCALL", "D3DERR_WASSTILLDRAWING",
    "D3DERR_DEVICEREMOVED", "D3DERR_DEVICEHUNG", "D3DERR_UNSUPPORTEDOVERLAY",
    "D3DERR_UNSUPPORTEDOVERLAYFORMAT", "D3DERR_CANNOTPROTECTCONTENT", "D3DERR_UNSUPPORTEDCRYPTO",
    "D3DERR_PRESENT_STATISTICS_DISJOINT",
    "D3DXERR_CANNOTMODIFYINDEXBUFFER", "D3DXERR_INVALIDMESH", "D3DXERR_CANNOTATTRSORT",
    "D3DXERR_SKINNINGNOTSUPPORTED", "D3DXERR_TOOMANYINFLUENCES", "D3DXERR_INVALIDDATA",
    "D3DXERR_LOADEDMESHASNODATA", "D3DXERR_DUPLICATENAMEDFRAGMENT", "D3DXERR_CANNOTREMOVELASTITEM",
    "E_NOTIMPL", "E_NOINTERFACE", "E_POINTER", "E_ABORT", "E_FAIL", "E_UNEXPECTED",
    "E_ACCESSDENIED", "E_HANDLE", "E_OUTOFMEMORY", "E_INVALIDARG",
]

#: Code -> C symbol.  0 is named D3D_OK (S_OK is the same number).
HRESULT_NAMES: dict[int, str] = {globals()[_n]: _n for _n in _HRESULT_SYMBOLS}


def FAILED(hr: int) -> bool:
    """The C macro: the severity bit of the (unsigned or signed) HRESULT is set.

    #define FAILED(hr) (((HRESULT)(hr)) < 0)

    Python: a function returning a bool.
    """
    return bool((hr & 0xFFFFFFFF) & 0x80000000)


def SUCCEEDED(hr: int) -> bool:
    """The C macro: the severity bit is clear (S_FALSE and D3DOK_NOAUTOGEN succeed).

    #define SUCCEEDED(hr) (((HRESULT)(hr)) >= 0)

    Python: a function returning a bool.
    """
    return not FAILED(hr)


def hresult_name(hr: int) -> str:
    """The C symbol of ``hr``, or ``HRESULT_0x........`` for codes D3D9 does not define."""
    hr &= 0xFFFFFFFF
    return HRESULT_NAMES.get(hr, f"HRESULT_0x{hr:08X}")


class D3DError(Exception):
    """A failing HRESULT.

    ``D3DError(hresult, message)`` returns an instance of the subclass registered
    for that code (so ``D3DError(D3DERR_INVALIDCALL, "...")`` is caught by
    ``except InvalidCallError``); a subclass can be raised with just a message.
    ``.hresult`` is always the unsigned 32-bit code.
    """

    #: The code a subclass stands for; None on the base class.
    HRESULT: int | None = None

    def __new__(cls, *args, **kwargs):
        if cls is D3DError and args and _is_code(args[0]):
            cls = _BY_HRESULT.get(args[0] & 0xFFFFFFFF, D3DError)
        return super().__new__(cls)

    def __init__(self, *args) -> None:
        if args and _is_code(args[0]):
            hresult, rest = args[0] & 0xFFFFFFFF, args[1:]
            if self.HRESULT is not None and hresult != self.HRESULT:
                raise TypeError(f"{type(self).__name__} carries {hresult_name(self.HRESULT)}, "
                                f"not {hresult_name(hresult)}")
        elif self.HRESULT is not None:
            hresult, rest = self.HRESULT, args
        else:
            raise TypeError("D3DError needs an HRESULT: D3DError(hresult, message)")
        if len(rest) > 1:
            raise TypeError(f"{type(self).__name__} takes an HRESULT and one message")
        message = str(rest[0]) if rest else ""
        super().__init__(hresult, message)
        self.hresult: int = hresult
        self.message: str = message

    @property
    def name(self) -> str:
        """The C symbol of :attr:`hresult`."""
        return hresult_name(self.hresult)

    def __str__(self) -> str:
        head = f"{self.name} (0x{self.hresult:08X})"
        return f"{head}: {self.message}" if self.message else head


def _is_code(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


_BY_HRESULT: dict[int, type[D3DError]] = {}


def _subclass(name: str, hresult: int, doc: str) -> type[D3DError]:
    cls = type(name, (D3DError,), {"HRESULT": hresult, "__doc__": doc, "__module__": __name__})
    _BY_HRESULT[hresult] = cls
    return cls


InvalidCallError = _subclass("InvalidCallError", D3DERR_INVALIDCALL,
                             "D3DERR_INVALIDCALL: a bad argument or a call in the wrong state.")
NotAvailableError = _subclass("NotAvailableError", D3DERR_NOTAVAILABLE,
                              "D3DERR_NOTAVAILABLE: the device does not support the request.")
NotFoundError = _subclass("NotFoundError", D3DERR_NOTFOUND,
                          "D3DERR_NOTFOUND: the requested item (e.g. a render target) is not set.")
MoreDataError = _subclass("MoreDataError", D3DERR_MOREDATA,
                          "D3DERR_MOREDATA: the output buffer is too small.")
DeviceLostError = _subclass("DeviceLostError", D3DERR_DEVICELOST,
                            "D3DERR_DEVICELOST: the device is lost and cannot be reset yet.")
DeviceNotResetError = _subclass("DeviceNotResetError", D3DERR_DEVICENOTRESET,
                                "D3DERR_DEVICENOTRESET: the device is lost and waits for Reset.")
OutOfVideoMemoryError = _subclass("OutOfVideoMemoryError", D3DERR_OUTOFVIDEOMEMORY,
                                  "D3DERR_OUTOFVIDEOMEMORY: no display memory left.")
WasStillDrawingError = _subclass("WasStillDrawingError", D3DERR_WASSTILLDRAWING,
                                 "D3DERR_WASSTILLDRAWING: a DONOTWAIT lock found the resource busy.")
InvalidDeviceError = _subclass("InvalidDeviceError", D3DERR_INVALIDDEVICE,
                               "D3DERR_INVALIDDEVICE: the requested device type is not valid.")
DriverInvalidCallError = _subclass("DriverInvalidCallError", D3DERR_DRIVERINVALIDCALL,
                                   "D3DERR_DRIVERINVALIDCALL: not used by the runtime; kept for symmetry.")
DeviceRemovedError = _subclass("DeviceRemovedError", D3DERR_DEVICEREMOVED,
                               "D3DERR_DEVICEREMOVED (9Ex): the adapter went away.")
DeviceHungError = _subclass("DeviceHungError", D3DERR_DEVICEHUNG,
                            "D3DERR_DEVICEHUNG (9Ex): the device stopped responding.")

WrongTextureFormatError = _subclass("WrongTextureFormatError", D3DERR_WRONGTEXTUREFORMAT,
                                    "D3DERR_WRONGTEXTUREFORMAT (ValidateDevice).")
UnsupportedColorOperationError = _subclass("UnsupportedColorOperationError",
                                           D3DERR_UNSUPPORTEDCOLOROPERATION,
                                           "D3DERR_UNSUPPORTEDCOLOROPERATION (ValidateDevice).")
UnsupportedColorArgError = _subclass("UnsupportedColorArgError", D3DERR_UNSUPPORTEDCOLORARG,
                                     "D3DERR_UNSUPPORTEDCOLORARG (ValidateDevice).")
UnsupportedAlphaOperationError = _subclass("UnsupportedAlphaOperationError",
                                           D3DERR_UNSUPPORTEDALPHAOPERATION,
                                           "D3DERR_UNSUPPORTEDALPHAOPERATION (ValidateDevice).")
UnsupportedAlphaArgError = _subclass("UnsupportedAlphaArgError", D3DERR_UNSUPPORTEDALPHAARG,
                                     "D3DERR_UNSUPPORTEDALPHAARG (ValidateDevice).")
TooManyOperationsError = _subclass("TooManyOperationsError", D3DERR_TOOMANYOPERATIONS,
                                   "D3DERR_TOOMANYOPERATIONS (ValidateDevice).")
ConflictingTextureFilterError = _subclass("ConflictingTextureFilterError",
                                          D3DERR_CONFLICTINGTEXTUREFILTER,
                                          "D3DERR_CONFLICTINGTEXTUREFILTER (ValidateDevice).")
UnsupportedFactorValueError = _subclass("UnsupportedFactorValueError", D3DERR_UNSUPPORTEDFACTORVALUE,
                                        "D3DERR_UNSUPPORTEDFACTORVALUE (ValidateDevice).")
ConflictingRenderStateError = _subclass("ConflictingRenderStateError", D3DERR_CONFLICTINGRENDERSTATE,
                                        "D3DERR_CONFLICTINGRENDERSTATE (ValidateDevice).")
UnsupportedTextureFilterError = _subclass("UnsupportedTextureFilterError",
                                          D3DERR_UNSUPPORTEDTEXTUREFILTER,
                                          "D3DERR_UNSUPPORTEDTEXTUREFILTER (ValidateDevice).")
ConflictingTexturePaletteError = _subclass("ConflictingTexturePaletteError",
                                           D3DERR_CONFLICTINGTEXTUREPALETTE,
                                           "D3DERR_CONFLICTINGTEXTUREPALETTE (ValidateDevice).")
DriverInternalError = _subclass("DriverInternalError", D3DERR_DRIVERINTERNALERROR,
                                "D3DERR_DRIVERINTERNALERROR: an internal failure of the device.")

CannotModifyIndexBufferError = _subclass("CannotModifyIndexBufferError",
                                         D3DXERR_CANNOTMODIFYINDEXBUFFER,
                                         "D3DXERR_CANNOTMODIFYINDEXBUFFER.")
InvalidMeshError = _subclass("InvalidMeshError", D3DXERR_INVALIDMESH, "D3DXERR_INVALIDMESH.")
CannotAttrSortError = _subclass("CannotAttrSortError", D3DXERR_CANNOTATTRSORT,
                                "D3DXERR_CANNOTATTRSORT.")
SkinningNotSupportedError = _subclass("SkinningNotSupportedError", D3DXERR_SKINNINGNOTSUPPORTED,
                                      "D3DXERR_SKINNINGNOTSUPPORTED.")
TooManyInfluencesError = _subclass("TooManyInfluencesError", D3DXERR_TOOMANYINFLUENCES,
                                   "D3DXERR_TOOMANYINFLUENCES.")
InvalidDataError = _subclass("InvalidDataError", D3DXERR_INVALIDDATA,
                             "D3DXERR_INVALIDDATA: malformed file or source data.")
LoadedMeshHasNoDataError = _subclass("LoadedMeshHasNoDataError", D3DXERR_LOADEDMESHASNODATA,
                                     "D3DXERR_LOADEDMESHASNODATA.")
DuplicateNamedFragmentError = _subclass("DuplicateNamedFragmentError", D3DXERR_DUPLICATENAMEDFRAGMENT,
                                        "D3DXERR_DUPLICATENAMEDFRAGMENT.")
CannotRemoveLastItemError = _subclass("CannotRemoveLastItemError", D3DXERR_CANNOTREMOVELASTITEM,
                                      "D3DXERR_CANNOTREMOVELASTITEM.")

OutOfMemoryError = _subclass("OutOfMemoryError", E_OUTOFMEMORY, "E_OUTOFMEMORY.")
NoInterfaceError = _subclass("NoInterfaceError", E_NOINTERFACE,
                             "E_NOINTERFACE: QueryInterface for an interface the object lacks.")
NotImplementedD3DError = _subclass("NotImplementedD3DError", E_NOTIMPL, "E_NOTIMPL.")
InvalidArgError = _subclass("InvalidArgError", E_INVALIDARG, "E_INVALIDARG.")
FailError = _subclass("FailError", E_FAIL, "E_FAIL: unspecified failure.")
PointerError = _subclass("PointerError", E_POINTER, "E_POINTER: a required pointer was NULL.")
UnexpectedError = _subclass("UnexpectedError", E_UNEXPECTED, "E_UNEXPECTED.")
AbortError = _subclass("AbortError", E_ABORT, "E_ABORT.")
AccessDeniedError = _subclass("AccessDeniedError", E_ACCESSDENIED, "E_ACCESSDENIED.")
HandleError = _subclass("HandleError", E_HANDLE, "E_HANDLE.")


def d3d_error(hresult: int, message: str = "") -> D3DError:
    """The exception for a failing ``hresult``: its registered subclass, else a plain D3DError."""
    if not FAILED(hresult):
        raise ValueError(f"{hresult_name(hresult)} is a success code, not an error")
    return D3DError(hresult, message)


def raise_invalid(message: str) -> NoReturn:
    """Shortcut for the runtime's most common failure: raise D3DERR_INVALIDCALL."""
    raise InvalidCallError(message)


ERROR_CLASSES: dict[int, type[D3DError]] = dict(_BY_HRESULT)

__all__ = (
    list(_HRESULT_SYMBOLS) + ["S_OK", "HRESULT_NAMES", "ERROR_CLASSES", "FAILED", "SUCCEEDED",
                              "hresult_name", "D3DError", "d3d_error", "raise_invalid"]
    + [cls.__name__ for cls in _BY_HRESULT.values()]
)
