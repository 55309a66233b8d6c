"""Format descriptors: ids, names, layouts, pitch and mip tables (spec §3)."""

import dataclasses

import pytest

from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError, InvalidCallError
from pyd3d9.formats import (FormatKind, format_info, format_name, full_mip_count,
                            is_known_format, known_formats, make_fourcc, mip_level_size,
                            pitch_for, surface_nbytes, surface_rows, surface_shape)

DXT1, DXT3, DXT5 = make_fourcc("DXT1"), make_fourcc("DXT3"), make_fourcc("DXT5")
YUY2 = make_fourcc("YUY2")


def test_fourcc_values():
    assert [make_fourcc(f"DXT{n}") for n in range(1, 6)] == [
        0x31545844, 0x32545844, 0x33545844, 0x34545844, 0x35545844]
    assert make_fourcc("UYVY") == 0x59565955 and YUY2 == 0x32595559


@pytest.mark.parametrize("fid,name,bpp", [
    (20, "D3DFMT_R8G8B8", 24), (21, "D3DFMT_A8R8G8B8", 32), (23, "D3DFMT_R5G6B5", 16),
    (27, "D3DFMT_R3G3B2", 8), (36, "D3DFMT_A16B16G16R16", 64), (50, "D3DFMT_L8", 8),
    (61, "D3DFMT_L6V5U5", 16), (75, "D3DFMT_D24S8", 32), (83, "D3DFMT_D24FS8", 32),
    (101, "D3DFMT_INDEX16", 16), (102, "D3DFMT_INDEX32", 32), (110, "D3DFMT_Q16W16V16U16", 64),
    (113, "D3DFMT_A16B16G16R16F", 64), (116, "D3DFMT_A32B32G32R32F", 128),
    (117, "D3DFMT_CxV8U8", 16), (0x31545844, "D3DFMT_DXT1", 4), (0x35545844, "D3DFMT_DXT5", 8),
])
def test_names_and_sizes(fid, name, bpp):
    info = format_info(fid)
    assert (info.id, info.name, info.bits_per_pixel) == (fid, name, bpp)
    assert format_name(fid) == name


def test_every_spec_format_is_known():
    spec_ids = [20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 40, 41, 50, 51,
                52, 60, 61, 62, 63, 64, 67, 70, 71, 73, 75, 77, 79, 80, 81, 82, 83, 100, 101, 102,
                110, 111, 112, 113, 114, 115, 116, 117]
    spec_ids += [make_fourcc(f"DXT{n}") for n in range(1, 6)]
    assert all(is_known_format(f) for f in spec_ids)
    assert set(spec_ids) <= set(known_formats())
    assert not is_known_format(0) and not is_known_format("A8R8G8B8")


@pytest.mark.parametrize("bad", [0, 1, 19, 999, -5, None, "21"])
def test_unknown_format_is_invalidcall(bad):
    with pytest.raises(InvalidCallError) as exc:
        format_info(bad)
    assert isinstance(exc.value, D3DError) and exc.value.hresult == D3DERR_INVALIDCALL


def test_channel_layout_a8r8g8b8_and_r5g6b5():
    a8 = format_info(21)
    assert [(c.name, c.shift, c.bits) for c in a8.channels] == [
        ("a", 24, 8), ("r", 16, 8), ("g", 8, 8), ("b", 0, 8)]
    r5 = format_info(23)
    assert [(c.name, c.shift, c.bits) for c in r5.channels] == [("r", 11, 5), ("g", 5, 6), ("b", 0, 5)]
    assert format_info(31).channel("r").shift == 0          # A2B10G10R10: R lowest
    assert format_info(35).channel("r").shift == 20
    assert format_info(51).channel("a").shift == 8          # A8L8: A is the high byte


def test_kinds_and_flags():
    assert format_info(21).has_alpha and not format_info(22).has_alpha
    assert format_info(28).swizzle == (0.0, 0.0, 0.0, "a")
    assert format_info(50).kind is FormatKind.LUMINANCE
    assert format_info(60).kind is FormatKind.SIGNED
    assert format_info(41).kind is FormatKind.PALETTIZED
    assert format_info(101).kind is FormatKind.INDEX
    assert format_info(100).kind is FormatKind.VERTEXDATA
    assert format_info(DXT1).kind is FormatKind.COMPRESSED and format_info(DXT1).has_alpha
    for f, d, s in ((70, 16, 0), (71, 32, 0), (73, 15, 1), (75, 24, 8), (77, 24, 0),
                    (79, 24, 4), (80, 16, 0), (82, 32, 0), (83, 24, 8)):
        info = format_info(f)
        assert info.kind is FormatKind.DEPTH_STENCIL
        assert (info.depth_bits, info.stencil_bits) == (d, s)
    lockable = {f for f in known_formats() if format_info(f).is_lockable_depth}
    assert {70, 82} <= lockable and not lockable & {71, 73, 75, 77, 79, 80, 83}
    assert format_info(82).is_float and format_info(83).is_float and format_info(111).is_float
    assert not format_info(21).is_float and not format_info(75).is_float


def test_descriptor_is_immutable():
    with pytest.raises(dataclasses.FrozenInstanceError):
        format_info(21).has_alpha = False


@pytest.mark.parametrize("fmt,width,pitch", [
    (21, 7, 28), (20, 7, 21), (23, 3, 6), (28, 5, 5), (36, 2, 16), (116, 3, 48),
    (DXT1, 1, 8), (DXT1, 4, 8), (DXT1, 5, 16), (DXT3, 1, 16), (DXT5, 9, 48),
    (YUY2, 3, 8), (YUY2, 4, 8), (101, 10, 20),
])
def test_pitch(fmt, width, pitch):
    assert pitch_for(fmt, width) == pitch


def test_rows_shape_and_nbytes():
    assert surface_rows(21, 5) == 5 and surface_rows(DXT1, 5) == 2 and surface_rows(DXT1, 1) == 1
    assert surface_shape(DXT5, 8, 8) == (2, 32)
    assert surface_nbytes(DXT5, 8, 8) == 64
    assert surface_nbytes(21, 640, 480) == 640 * 480 * 4
    assert surface_nbytes(DXT1, 1, 1) == 8


@pytest.mark.parametrize("call", [lambda: pitch_for(100, 4), lambda: pitch_for(21, 0),
                                  lambda: surface_rows(21, -1), lambda: pitch_for(21, 2.0),
                                  lambda: mip_level_size(4, 4, -1), lambda: full_mip_count(0, 4)])
def test_bad_sizes_are_invalidcall(call):
    with pytest.raises(InvalidCallError):
        call()


def test_mip_tables():
    assert mip_level_size(256, 64, 0) == (256, 64)
    assert mip_level_size(256, 64, 3) == (32, 8)
    assert mip_level_size(256, 64, 7) == (2, 1)
    assert mip_level_size(256, 64, 12) == (1, 1)
    assert mip_level_size(5, 3, 1) == (2, 1)
    assert full_mip_count(256, 256) == 9
    assert full_mip_count(1, 1) == 1
    assert full_mip_count(640, 480) == 10
    assert full_mip_count(5, 3) == 3
    assert full_mip_count(4, 4, 16) == 5
    assert full_mip_count(8192, 1) == 14
