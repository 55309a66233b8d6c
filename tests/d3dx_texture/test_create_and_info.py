"""Texture creation defaults, colour key, FillTexture, image info and bad input."""

import io
import struct

import numpy as np
import pytest
from PIL import Image

from pyd3d9 import *
from d3dx import *
from d3dx.texture.requirements import next_pow2


def _png(w, h, mode="RGBA", colour=(10, 20, 30, 255)):
    out = io.BytesIO()
    Image.new(mode, (w, h), colour[:len(mode)] if mode != "L" else colour[0]).save(out, "PNG")
    return out.getvalue()


def _file(fmt_name, mode="RGB", size=(5, 3)):
    out = io.BytesIO()
    Image.new(mode, size, (1, 2, 3)[:len(mode)] if mode != "L" else 7).save(out, fmt_name)
    return out.getvalue()


@pytest.mark.parametrize("name,mode,iff,fmt", [
    ("PNG", "RGBA", D3DXIFF_PNG, D3DFMT_A8R8G8B8), ("PNG", "RGB", D3DXIFF_PNG, D3DFMT_X8R8G8B8),
    ("PNG", "L", D3DXIFF_PNG, D3DFMT_L8), ("BMP", "RGB", D3DXIFF_BMP, D3DFMT_R8G8B8),
    ("JPEG", "RGB", D3DXIFF_JPG, D3DFMT_X8R8G8B8), ("TGA", "RGBA", D3DXIFF_TGA, D3DFMT_A8R8G8B8),
    ("TGA", "RGB", D3DXIFF_TGA, D3DFMT_R8G8B8),
    ("PPM", "RGB", D3DXIFF_PPM, D3DFMT_R8G8B8)])
def test_image_info_of_each_format(name, mode, iff, fmt):
    info = D3DXGetImageInfoFromFileInMemory(_file(name, mode))
    assert info == D3DXIMAGE_INFO(Width=5, Height=3, Depth=1, MipLevels=1, Format=fmt,
                                  ResourceType=D3DRTYPE_TEXTURE, ImageFileFormat=iff)


def test_image_info_from_file(tmp_path):
    path = tmp_path / "a.bmp"
    path.write_bytes(_file("BMP"))
    info = D3DXGetImageInfoFromFile(str(path))
    assert (info.Width, info.Height, info.ImageFileFormat) == (5, 3, D3DXIFF_BMP)


def test_default_sizes_round_up_to_powers_of_two(dev):
    tex = D3DXCreateTextureFromFileInMemory(dev, _png(5, 3))
    d = tex.GetLevelDesc(0)
    # D3DX_DEFAULT: the file's 5x3 rounded up to 8x4, full chain 8x4, 4x2, 2x1, 1x1
    assert (d.Width, d.Height, tex.GetLevelCount(), d.Pool) == (8, 4, 4, D3DPOOL_MANAGED)
    tex.Release()


def test_nonpow2_keeps_file_size_on_ref_and_hal_caps(dev):
    # REF and HAL report neither D3DPTEXTURECAPS_POW2 nor NONPOW2CONDITIONAL
    assert not dev.GetDeviceCaps().TextureCaps & D3DPTEXTURECAPS_POW2
    tex = D3DXCreateTextureFromFileInMemoryEx(dev, _png(5, 3), D3DX_DEFAULT_NONPOW2,
                                              D3DX_DEFAULT_NONPOW2, 1, 0, D3DFMT_UNKNOWN,
                                              D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0)
    assert (tex.GetLevelDesc(0).Width, tex.GetLevelDesc(0).Height) == (5, 3)
    tex.Release()


class _Pow2Device:
    """A device whose caps require powers of two, forwarding everything else to a real one."""

    def __init__(self, dev, caps):
        self._dev, self._caps = dev, caps

    def GetDeviceCaps(self):
        return self._caps

    def __getattr__(self, name):
        return getattr(self._dev, name)


@pytest.mark.parametrize("extra,levels,expected", [
    (0, 1, (8, 4)), (D3DPTEXTURECAPS_NONPOW2CONDITIONAL, 1, (5, 3)),
    (D3DPTEXTURECAPS_NONPOW2CONDITIONAL, 0, (8, 4))])
def test_pow2_caps_round_nonpow2_requests(dev, extra, levels, expected):
    caps = dev.GetDeviceCaps()
    caps.TextureCaps |= D3DPTEXTURECAPS_POW2 | extra
    w, h, n, fmt = D3DXCheckTextureRequirements(_Pow2Device(dev, caps), 5, 3, levels, 0,
                                                D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert (w, h) == expected and fmt == D3DFMT_A8R8G8B8


def test_check_requirements_defaults(dev):
    assert D3DXCheckTextureRequirements(dev, None, None, None, 0, None, D3DPOOL_MANAGED) == (
        256, 256, 9, D3DFMT_A8R8G8B8)
    assert D3DXCheckTextureRequirements(dev, 6, D3DX_DEFAULT, 0, 0, D3DFMT_DXT1,
                                        D3DPOOL_MANAGED) == (8, 8, 4, D3DFMT_DXT1)
    assert D3DXCheckTextureRequirements(dev, 3, 5, 2, 0, D3DFMT_P8, D3DPOOL_MANAGED)[3] == \
        D3DFMT_P8  # P8 textures are supported (read through the device's palette)
    assert D3DXCheckTextureRequirements(dev, 4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_P8,
                                        D3DPOOL_DEFAULT)[3] == D3DFMT_A8R8G8B8  # no P8 targets
    assert D3DXCheckTextureRequirements(dev, 4, 4, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_P8,
                                        D3DPOOL_MANAGED)[3] == D3DFMT_P8  # D3DOK_NOAUTOGEN: kept
    assert D3DXCheckTextureRequirements(dev, 4, 4, 1, 0, D3DFMT_YUY2, D3DPOOL_MANAGED)[3] == \
        D3DFMT_R8G8B8  # YUY2 textures are unsupported: 8-bit RGB in the fewest bits
    assert D3DXCheckCubeTextureRequirements(dev, 4, 0, 0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED) == (
        4, 3, D3DFMT_A8R8G8B8)
    assert D3DXCheckVolumeTextureRequirements(dev, 4, 2, 8, 0, 0, D3DFMT_L8,
                                              D3DPOOL_MANAGED) == (4, 2, 8, 4, D3DFMT_L8)
    assert [next_pow2(n) for n in (1, 2, 3, 5, 8, 9)] == [1, 2, 4, 8, 8, 16]


# Sizes, levels and formats as Wine's texture tests find them on Windows
@pytest.mark.parametrize("width,height,expected", [
    (None, None, (256, 256)), (D3DX_DEFAULT, None, (256, 256)), (62, None, (62, 62)),
    (D3DX_DEFAULT, 63, (63, 63)), (D3DX_DEFAULT, 0, (1, 1)), (0, 0, (1, 1)), (0, None, (1, 1)),
    (D3DX_DEFAULT_NONPOW2, None, (8192, 8192)), (8191, None, (8191, 8191))])
def test_requirement_sizes(dev, width, height, expected):
    assert dev.GetDeviceCaps().MaxTextureWidth == 8192
    w, h, _n, _f = D3DXCheckTextureRequirements(dev, width, height, None, 0, None,
                                                D3DPOOL_DEFAULT)
    assert (w, h) == expected


@pytest.mark.parametrize("w,h,levels,expected", [(64, 63, 9, 7), (284, 137, 20, 9),
                                                 (63, 63, 9, 6), (None, None, 20, 9),
                                                 (None, None, 0, 9)])
def test_requirement_levels(dev, w, h, levels, expected):
    assert D3DXCheckTextureRequirements(dev, w, h, levels, 0, None, D3DPOOL_DEFAULT)[2] == expected


@pytest.mark.parametrize("levels,expected", [(0, 0), (1, 1), (2, 0), (6, 0)])
def test_requirement_levels_with_autogenmipmap(dev, levels, expected):
    assert D3DXCheckTextureRequirements(dev, None, None, levels, D3DUSAGE_AUTOGENMIPMAP, None,
                                        D3DPOOL_DEFAULT)[2] == expected


@pytest.mark.parametrize("usage", [D3DUSAGE_WRITEONLY, D3DUSAGE_DONOTCLIP, D3DUSAGE_POINTS,
                                   D3DUSAGE_RTPATCHES, D3DUSAGE_NPATCHES])
def test_requirement_buffer_usages_are_invalid(dev, usage):
    for call in (lambda: D3DXCheckTextureRequirements(dev, None, None, None, usage, None,
                                                      D3DPOOL_DEFAULT),
                 lambda: D3DXCheckCubeTextureRequirements(dev, None, None, usage, None,
                                                          D3DPOOL_DEFAULT),
                 lambda: D3DXCheckVolumeTextureRequirements(dev, None, None, None, None, usage,
                                                            None, D3DPOOL_DEFAULT)):
        with pytest.raises(InvalidCallError):
            call()


def test_requirements_need_a_device():
    with pytest.raises(InvalidCallError):
        D3DXCheckTextureRequirements(None, None, None, None, D3DX_DEFAULT, None, D3DPOOL_DEFAULT)


class _NoFormatDevice(_Pow2Device):
    """A device on which CheckDeviceFormat refuses the listed formats (as Windows drivers do)."""

    def __init__(self, dev, refused):
        super().__init__(dev, dev.GetDeviceCaps())
        self._refused = refused

    def GetDirect3D(self):
        real, refused = self._dev.GetDirect3D(), self._refused

        class D3D:
            def CheckDeviceFormat(self, a, t, af, usage, rtype, fmt):
                return D3DERR_NOTAVAILABLE if fmt in refused else real.CheckDeviceFormat(
                    a, t, af, usage, rtype, fmt)

            def Release(self):
                return real.Release()
        return D3D()


@pytest.mark.parametrize("fmt,refused,expected", [
    (D3DFMT_R8G8B8, {D3DFMT_R8G8B8}, D3DFMT_X8R8G8B8),
    (D3DFMT_R3G3B2, {D3DFMT_R3G3B2}, D3DFMT_X4R4G4B4),
    (D3DFMT_R3G3B2, {D3DFMT_R3G3B2, D3DFMT_X4R4G4B4}, D3DFMT_X1R5G5B5),
    (D3DFMT_A8R3G3B2, {D3DFMT_A8R3G3B2}, D3DFMT_A8R8G8B8)])
def test_unsupported_format_becomes_the_windows_choice(dev, fmt, refused, expected):
    for call in (lambda d: D3DXCheckTextureRequirements(d, None, None, None, 0, fmt,
                                                        D3DPOOL_DEFAULT)[3],
                 lambda d: D3DXCheckCubeTextureRequirements(d, None, None, 0, fmt,
                                                            D3DPOOL_DEFAULT)[2]):
        assert call(_NoFormatDevice(dev, refused)) == expected


def test_create_texture_family(dev):
    tex = D3DXCreateTexture(dev, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, 0, 0, D3DPOOL_MANAGED)
    d = tex.GetLevelDesc(0)
    assert (d.Width, d.Height, d.Format, tex.GetLevelCount()) == (256, 256, D3DFMT_A8R8G8B8, 9)
    tex.Release()
    tex = D3DXCreateTexture(dev, 0, 0, 20, 0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED)
    assert (tex.GetLevelDesc(0).Width, tex.GetLevelCount()) == (1, 1)
    tex.Release()
    tex = D3DXCreateTexture(dev, 64, 63, 9, 0, 0, D3DPOOL_DEFAULT)
    assert tex.GetLevelCount() == 7
    with pytest.raises(InvalidCallError):
        D3DXCreateTexture(None, 0, 0, 0, 0, D3DX_DEFAULT, D3DPOOL_DEFAULT)
    cube = D3DXCreateCubeTexture(dev, 8, 1, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED)
    vol = D3DXCreateVolumeTexture(dev, 4, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert cube.GetLevelDesc(0).Width == 8 and vol.GetLevelCount() == 3
    for o in (tex, cube, vol):
        o.Release()


def test_color_key_replaces_matching_texels(dev):
    im = Image.new("RGB", (2, 1), (255, 0, 255))
    im.putpixel((1, 0), (255, 0, 254))
    out = io.BytesIO()
    im.save(out, "PNG")
    tex = D3DXCreateTextureFromFileInMemoryEx(dev, out.getvalue(), 0, 0, 1, 0, D3DFMT_A8R8G8B8,
                                              D3DPOOL_MANAGED, D3DX_FILTER_NONE, D3DX_DEFAULT,
                                              0xFFFF00FF)
    lr = tex.LockRect(0, None, D3DLOCK_READONLY)
    got = lr.pBits[:1, :8].view(np.uint32).tolist()
    tex.UnlockRect(0)
    # the magenta texel is transparent black; its neighbour differs in one bit and stays
    assert got == [[0x00000000, 0xFFFF00FE]]
    tex.Release()


def test_color_key_includes_alpha(dev):
    data = _png(1, 1, "RGBA", (255, 0, 255, 128))
    tex = D3DXCreateTextureFromFileInMemoryEx(dev, data, 1, 1, 1, 0, D3DFMT_A8R8G8B8,
                                              D3DPOOL_MANAGED, D3DX_FILTER_NONE, D3DX_DEFAULT,
                                              0xFFFF00FF)
    lr = tex.LockRect(0, None, D3DLOCK_READONLY)
    assert lr.pBits[0, :4].view(np.uint32)[0] == 0x80FF00FF    # alpha 0x80 does not match
    tex.UnlockRect(0)
    tex.Release()


def test_fill_texture_texel_centres(dev):
    tex = dev.CreateTexture(4, 2, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    calls = []

    def fill(coord, size):
        calls.append((coord.x, coord.y, size.x, size.y))
        return D3DXVECTOR4(coord.x, coord.y, 0.0, 1.0)
    assert D3DXFillTexture(tex, fill) == D3D_OK
    assert calls[:4] == [(0.125, 0.25, 0.25, 0.5), (0.375, 0.25, 0.25, 0.5),
                         (0.625, 0.25, 0.25, 0.5), (0.875, 0.25, 0.25, 0.5)]
    assert calls[8:] == [(0.25, 0.5, 0.5, 1.0), (0.75, 0.5, 0.5, 1.0)]   # level 1 is 2x1
    lr = tex.LockRect(0, None, D3DLOCK_READONLY)
    # texel (1, 1): r = 0.375 -> 0.375*255+0.5 = 96.1 -> 96; g = 0.75 -> 191.75 -> 191
    assert lr.pBits[1, 4:8].tolist() == [0, 191, 96, 255]
    tex.UnlockRect(0)
    tex.Release()


def test_fill_cube_texture_directions(dev):
    cube = dev.CreateCubeTexture(2, 1, 0, D3DFMT_A32B32G32R32F, D3DPOOL_MANAGED, None)
    seen = {}

    def fill(coord, size):
        seen.setdefault("sizes", []).append((size.x, size.y, size.z))
        return D3DXVECTOR4(coord.x, coord.y, coord.z, 1.0)
    D3DXFillCubeTexture(cube, fill)
    # texel (0, 1) of a 2x2 face: u = -0.5, v = +0.5
    expected = {D3DCUBEMAP_FACE_POSITIVE_X: (1, -0.5, 0.5),
                D3DCUBEMAP_FACE_NEGATIVE_X: (-1, -0.5, -0.5),
                D3DCUBEMAP_FACE_POSITIVE_Y: (-0.5, 1, 0.5),
                D3DCUBEMAP_FACE_NEGATIVE_Y: (-0.5, -1, -0.5),
                D3DCUBEMAP_FACE_POSITIVE_Z: (-0.5, -0.5, 1),
                D3DCUBEMAP_FACE_NEGATIVE_Z: (0.5, -0.5, -1)}
    for face, xyz in expected.items():
        lr = cube.LockRect(face, 0, None, D3DLOCK_READONLY)
        assert lr.pBits[1, :16].view(np.float32).tolist() == [*xyz, 1.0]
        cube.UnlockRect(face, 0)
    # texel size: 2/size on the face's two varying axes, 0 on the constant one
    assert seen["sizes"][0] == (0.0, 1.0, 1.0) and seen["sizes"][8] == (1.0, 0.0, 1.0)
    assert seen["sizes"][16] == (1.0, 1.0, 0.0)
    cube.Release()


def test_fill_volume_texture(dev):
    vol = dev.CreateVolumeTexture(2, 2, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    D3DXFillVolumeTexture(vol, lambda c, s: (c.x, c.y, c.z, s.x))
    box = vol.LockBox(0, None, D3DLOCK_READONLY)
    # texel (1, 0, 1): (0.75, 0.25, 0.75, 0.5) -> 191, 64, 191, 128 as bytes B, G, R, A
    assert box.pBits[1, 0, 4:8].tolist() == [191, 64, 191, 128]
    vol.UnlockBox(0)
    vol.Release()


def test_fill_texture_passes_pdata_and_rejects_bad_results(dev):
    tex = dev.CreateTexture(1, 1, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    D3DXFillTexture(tex, lambda c, s, data: (data, 0, 0, 1), 1.0)
    lr = tex.LockRect(0, None, D3DLOCK_READONLY)
    assert lr.pBits[0, :4].tolist() == [0, 0, 255, 255]
    tex.UnlockRect(0)
    with pytest.raises(InvalidCallError):
        D3DXFillTexture(tex, lambda c, s: "red")
    with pytest.raises(InvalidCallError):
        D3DXFillTexture(tex, None)
    tex.Release()


def _dds_header(**over):
    fields = dict(size=124, flags=0x100F, height=2, width=2, pitch=8, depth=0, mips=0,
                  pfsize=32, pfflags=0x41, fourcc=0, bits=32,
                  masks=(0xFF0000, 0xFF00, 0xFF, 0xFF000000), caps=0x1000, caps2=0)
    fields.update(over)
    f = fields
    return (b"DDS " + struct.pack("<7I", f["size"], f["flags"], f["height"], f["width"],
                                  f["pitch"], f["depth"], f["mips"]) + bytes(44)
            + struct.pack("<4I", f["pfsize"], f["pfflags"], f["fourcc"], f["bits"])
            + struct.pack("<4I", *f["masks"]) + struct.pack("<5I", f["caps"], f["caps2"], 0, 0, 0))


@pytest.mark.parametrize("data", [
    b"garbage" * 10,                                  # no image at all
    _dds_header() + bytes(15),                        # one byte short of the 2x2 texels
    b"DDS " + bytes(20),                              # truncated header
    _dds_header(size=100) + bytes(16),                # wrong header size
    _dds_header(width=0) + bytes(16),                 # zero size
    _dds_header(pfflags=0x4, fourcc=0x12345678) + bytes(16),   # unknown FourCC
    _dds_header(masks=(0xF, 0xF0, 0xF00, 0)) + bytes(16),      # no format has those masks
    _dds_header(caps2=0x200 | 0x400) + bytes(16),     # cube map with one face
    _png(2, 2)[:30],                                  # truncated PNG
    b"BM" + bytes(60),                                # BMP magic and nothing valid
])
def test_bad_files_are_invalid_data(dev, data):
    with pytest.raises(InvalidDataError) as err:
        D3DXCreateTextureFromFileInMemory(dev, data)
    assert err.value.hresult == D3DXERR_INVALIDDATA == 0x88760B59
    with pytest.raises(InvalidDataError):
        D3DXGetImageInfoFromFileInMemory(data)


def test_missing_file_and_null_arguments(dev, tmp_path):
    missing = str(tmp_path / "none.png")
    with pytest.raises(InvalidDataError):
        D3DXCreateTextureFromFile(dev, missing)
    with pytest.raises(InvalidDataError):
        D3DXGetImageInfoFromFile(missing)
    for call in (lambda: D3DXCreateTextureFromFile(None, missing),
                 lambda: D3DXCreateTextureFromFileInMemory(dev, None),
                 lambda: D3DXCreateTextureFromFileInMemory(dev, b""),
                 lambda: D3DXGetImageInfoFromFileInMemory(None),
                 lambda: D3DXGetImageInfoFromFile(None),
                 lambda: D3DXSaveTextureToFileInMemory(D3DXIFF_PNG, None, None),
                 lambda: D3DXLoadSurfaceFromFileInMemory(None, None, None, _png(1, 1), None,
                                                         D3DX_DEFAULT, 0)):
        with pytest.raises(InvalidCallError) as err:
            call()
        assert err.value.hresult == D3DERR_INVALIDCALL


def test_cube_from_2d_file_is_invalid_data(dev):
    with pytest.raises(InvalidDataError):
        D3DXCreateCubeTextureFromFileInMemory(dev, _png(4, 4))


def test_save_bad_file_format(dev):
    tex = dev.CreateTexture(1, 1, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for fmt in (D3DXIFF_HDR, 99):
        with pytest.raises(InvalidCallError):
            D3DXSaveTextureToFileInMemory(fmt, tex, None)
    tex.Release()


def test_skip_dds_mip_levels(dev):
    tex = dev.CreateTexture(4, 4, 3, 0, D3DFMT_L8, D3DPOOL_MANAGED, None)
    for level, value in enumerate((10, 20, 30)):
        size = 4 >> level
        lr = tex.LockRect(level, None, 0)
        lr.pBits[:size, :size] = value
        tex.UnlockRect(level)
    buf = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None)
    back = D3DXCreateTextureFromFileInMemoryEx(
        dev, buf, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, 0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED,
        D3DX_DEFAULT, D3DX_SKIP_DDS_MIP_LEVELS(1, D3DX_DEFAULT), 0)
    assert back.GetLevelDesc(0).Width == 2 and back.GetLevelCount() == 2
    lr = back.LockRect(1, None, D3DLOCK_READONLY)
    assert lr.pBits[0, 0] == 30
    back.UnlockRect(1)
    tex.Release()
    back.Release()
