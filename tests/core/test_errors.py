"""pyd3d9.errors: HRESULT values, the per-code subclasses, and how errors print."""

import pickle

import pytest

from pyd3d9 import errors
from pyd3d9.errors import (
    D3DERR_DEVICELOST, D3DERR_INVALIDCALL, D3DERR_NOTAVAILABLE, D3DXERR_INVALIDDATA, E_FAIL,
    D3DError, DeviceLostError, InvalidCallError, NotAvailableError, d3d_error, raise_invalid,
)

# (symbol, value) as d3d9.h / d3dx9.h / winerror.h define them.
HEADER_HRESULTS = [
    ("D3D_OK", 0), ("S_OK", 0), ("S_FALSE", 1), ("D3DOK_NOAUTOGEN", 0x0876086F),
    ("D3DERR_WRONGTEXTUREFORMAT", 0x88760818), ("D3DERR_UNSUPPORTEDCOLOROPERATION", 0x88760819),
    ("D3DERR_UNSUPPORTEDCOLORARG", 0x8876081A), ("D3DERR_UNSUPPORTEDALPHAOPERATION", 0x8876081B),
    ("D3DERR_UNSUPPORTEDALPHAARG", 0x8876081C), ("D3DERR_TOOMANYOPERATIONS", 0x8876081D),
    ("D3DERR_CONFLICTINGTEXTUREFILTER", 0x8876081E), ("D3DERR_UNSUPPORTEDFACTORVALUE", 0x8876081F),
    ("D3DERR_CONFLICTINGRENDERSTATE", 0x88760821), ("D3DERR_UNSUPPORTEDTEXTUREFILTER", 0x88760822),
    ("D3DERR_CONFLICTINGTEXTUREPALETTE", 0x88760826), ("D3DERR_DRIVERINTERNALERROR", 0x88760827),
    ("D3DERR_NOTFOUND", 0x88760866), ("D3DERR_MOREDATA", 0x88760867),
    ("D3DERR_DEVICELOST", 0x88760868), ("D3DERR_DEVICENOTRESET", 0x88760869),
    ("D3DERR_NOTAVAILABLE", 0x8876086A), ("D3DERR_INVALIDDEVICE", 0x8876086B),
    ("D3DERR_INVALIDCALL", 0x8876086C), ("D3DERR_DRIVERINVALIDCALL", 0x8876086D),
    ("D3DERR_OUTOFVIDEOMEMORY", 0x8876017C), ("D3DERR_WASSTILLDRAWING", 0x8876021C),
    ("D3DERR_DEVICEREMOVED", 0x88760870), ("D3DERR_DEVICEHUNG", 0x88760874),
    ("D3DXERR_CANNOTMODIFYINDEXBUFFER", 0x88760B54), ("D3DXERR_INVALIDMESH", 0x88760B55),
    ("D3DXERR_CANNOTATTRSORT", 0x88760B56), ("D3DXERR_SKINNINGNOTSUPPORTED", 0x88760B57),
    ("D3DXERR_TOOMANYINFLUENCES", 0x88760B58), ("D3DXERR_INVALIDDATA", 0x88760B59),
    ("D3DXERR_LOADEDMESHASNODATA", 0x88760B5A), ("D3DXERR_DUPLICATENAMEDFRAGMENT", 0x88760B5B),
    ("D3DXERR_CANNOTREMOVELASTITEM", 0x88760B5C),
    ("E_OUTOFMEMORY", 0x8007000E), ("E_INVALIDARG", 0x80070057), ("E_NOINTERFACE", 0x80004002),
    ("E_NOTIMPL", 0x80004001), ("E_POINTER", 0x80004003), ("E_FAIL", 0x80004005),
]

# (exception class name, the HRESULT it stands for), as pyd3d9.errors exports them.
SUBCLASSES = [
    ("InvalidCallError", "D3DERR_INVALIDCALL"), ("NotAvailableError", "D3DERR_NOTAVAILABLE"),
    ("NotFoundError", "D3DERR_NOTFOUND"), ("DeviceLostError", "D3DERR_DEVICELOST"),
    ("DeviceNotResetError", "D3DERR_DEVICENOTRESET"),
    ("OutOfVideoMemoryError", "D3DERR_OUTOFVIDEOMEMORY"),
    ("WasStillDrawingError", "D3DERR_WASSTILLDRAWING"), ("MoreDataError", "D3DERR_MOREDATA"),
    ("DriverInternalError", "D3DERR_DRIVERINTERNALERROR"), ("OutOfMemoryError", "E_OUTOFMEMORY"),
    ("NoInterfaceError", "E_NOINTERFACE"), ("NotImplementedD3DError", "E_NOTIMPL"),
    ("InvalidArgError", "E_INVALIDARG"), ("FailError", "E_FAIL"), ("PointerError", "E_POINTER"),
    ("WrongTextureFormatError", "D3DERR_WRONGTEXTUREFORMAT"),
    ("UnsupportedAlphaOperationError", "D3DERR_UNSUPPORTEDALPHAOPERATION"),
    ("ConflictingRenderStateError", "D3DERR_CONFLICTINGRENDERSTATE"),
    ("InvalidDataError", "D3DXERR_INVALIDDATA"),
    ("CannotRemoveLastItemError", "D3DXERR_CANNOTREMOVELASTITEM"),
]


@pytest.mark.parametrize("name,value", HEADER_HRESULTS)
def test_hresult_values_match_headers(name, value):
    assert getattr(errors, name) == value


def test_hresult_names_cover_every_code():
    assert errors.HRESULT_NAMES[0x8876086C] == "D3DERR_INVALIDCALL"
    assert errors.HRESULT_NAMES[0] == "D3D_OK"
    for name, value in HEADER_HRESULTS:
        if name != "S_OK":
            assert errors.HRESULT_NAMES[value] == name


@pytest.mark.parametrize("cls_name,code_name", SUBCLASSES)
def test_each_subclass_carries_its_code(cls_name, code_name):
    cls = getattr(errors, cls_name)
    code = getattr(errors, code_name)
    e = cls("why")
    assert isinstance(e, D3DError)
    assert e.hresult == code
    assert type(d3d_error(code, "why")) is cls
    assert str(e) == f"{code_name} (0x{code:08X}): why"


def test_str_names_symbol_hex_and_message():
    e = d3d_error(D3DERR_INVALIDCALL, "SetRenderState: State 300 is not a render state")
    assert str(e) == "D3DERR_INVALIDCALL (0x8876086C): SetRenderState: State 300 is not a render state"
    assert str(NotAvailableError()) == "D3DERR_NOTAVAILABLE (0x8876086A)"


def test_base_constructor_dispatches_to_subclass():
    e = D3DError(D3DERR_DEVICELOST, "lost")
    assert type(e) is DeviceLostError
    assert e.hresult == D3DERR_DEVICELOST and e.message == "lost"
    with pytest.raises(DeviceLostError):
        raise e


def test_signed_hresult_is_normalised_to_unsigned():
    signed = D3DERR_INVALIDCALL - (1 << 32)          # how ctypes/C# would hand it over
    e = d3d_error(signed, "x")
    assert type(e) is InvalidCallError
    assert e.hresult == 0x8876086C


def test_unknown_failure_code_gives_plain_d3derror():
    e = d3d_error(0x80001234, "odd")
    assert type(e) is D3DError
    assert e.hresult == 0x80001234
    assert str(e) == "HRESULT_0x80001234 (0x80001234): odd"


def test_success_code_is_not_an_error():
    with pytest.raises(ValueError):
        d3d_error(errors.S_FALSE, "not a failure")


def test_subclass_refuses_a_foreign_code():
    with pytest.raises(TypeError):
        InvalidCallError(E_FAIL, "mismatch")
    with pytest.raises(TypeError):
        D3DError("message without a code")


def test_raise_invalid():
    with pytest.raises(InvalidCallError) as info:
        raise_invalid("Clear: Flags 0x8 has unknown bits")
    assert info.value.hresult == D3DERR_INVALIDCALL
    assert "Flags 0x8" in str(info.value)


def test_errors_pickle_round_trip():
    e = pickle.loads(pickle.dumps(d3d_error(D3DXERR_INVALIDDATA, "bad .x file")))
    assert type(e).__name__ == "InvalidDataError"
    assert e.hresult == D3DXERR_INVALIDDATA and e.message == "bad .x file"


def test_failed_and_succeeded_macros():
    assert errors.FAILED(D3DERR_NOTAVAILABLE) and not errors.SUCCEEDED(D3DERR_NOTAVAILABLE)
    assert errors.SUCCEEDED(errors.D3DOK_NOAUTOGEN) and errors.SUCCEEDED(errors.S_FALSE)
    assert errors.FAILED(D3DERR_INVALIDCALL - (1 << 32))


def test_error_classes_table_matches_subclasses():
    assert errors.ERROR_CLASSES[D3DERR_INVALIDCALL] is InvalidCallError
    assert all(cls.HRESULT == code for code, cls in errors.ERROR_CLASSES.items())
