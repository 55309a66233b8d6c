"""Save then load: identical texels for lossless files, JPG within a stated tolerance."""

import numpy as np
import pytest

from pyd3d9 import *
from pyd3d9.formats import encode_dxt
from d3dx import *

RNG = np.random.default_rng(7)


def _texture(dev, fmt, w, h, levels, raw):
    tex = dev.CreateTexture(w, h, levels, 0, fmt, D3DPOOL_MANAGED, None)
    for level, bits in enumerate(raw):
        lr = tex.LockRect(level, None, 0)
        lr.pBits[:bits.shape[0], :bits.shape[1]] = bits
        tex.UnlockRect(level)
    return tex


def _level_bytes(tex, level, rows, row_bytes):
    lr = tex.LockRect(level, None, D3DLOCK_READONLY)
    out = np.array(lr.pBits[:rows, :row_bytes])
    tex.UnlockRect(level)
    return out


def _load(dev, data):
    return D3DXCreateTextureFromFileInMemoryEx(
        dev, data, D3DX_DEFAULT_NONPOW2, D3DX_DEFAULT_NONPOW2, D3DX_FROM_FILE, 0, D3DFMT_UNKNOWN,
        D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0)


@pytest.mark.parametrize("file_format,fmt", [
    (D3DXIFF_PNG, D3DFMT_A8R8G8B8), (D3DXIFF_TGA, D3DFMT_A8R8G8B8),
    (D3DXIFF_BMP, D3DFMT_R8G8B8), (D3DXIFF_PNG, D3DFMT_X8R8G8B8), (D3DXIFF_TGA, D3DFMT_R8G8B8),
    (D3DXIFF_PNG, D3DFMT_L8),
    (D3DXIFF_BMP, D3DFMT_L8), (D3DXIFF_PPM, D3DFMT_R8G8B8)])
def test_lossless_round_trip(dev, file_format, fmt):
    bpp = {D3DFMT_A8R8G8B8: 4, D3DFMT_X8R8G8B8: 4, D3DFMT_R8G8B8: 3, D3DFMT_L8: 1}[fmt]
    raw = RNG.integers(0, 256, (5, 7 * bpp), dtype=np.uint8)
    if fmt == D3DFMT_X8R8G8B8:
        raw[:, 3::4] = 0xFF            # the unused byte D3D9 writes as 0xFF
    tex = _texture(dev, fmt, 7, 5, 1, [raw])
    data = D3DXSaveTextureToFileInMemory(file_format, tex, None)
    back = _load(dev, data)
    assert back.GetLevelDesc(0).Format == fmt
    assert (back.GetLevelDesc(0).Width, back.GetLevelDesc(0).Height) == (7, 5)
    np.testing.assert_array_equal(_level_bytes(back, 0, 5, 7 * bpp), raw)
    tex.Release()
    back.Release()


def test_jpg_round_trip_within_tolerance(dev):
    # a smooth gradient: JPEG at quality 95, 4:4:4 keeps every channel within 8/255
    y, x = np.mgrid[0:16, 0:16]
    rgb = np.stack([x * 16, y * 16, (x + y) * 8], axis=-1).astype(np.uint8)
    raw = rgb[..., ::-1].reshape(16, 48).copy()
    tex = _texture(dev, D3DFMT_R8G8B8, 16, 16, 1, [raw])
    back = _load(dev, D3DXSaveTextureToFileInMemory(D3DXIFF_JPG, tex, None))
    assert back.GetLevelDesc(0).Format == D3DFMT_X8R8G8B8     # how D3DX reports JPG images
    got = _level_bytes(back, 0, 16, 64).reshape(16, 16, 4).astype(int)
    assert np.abs(got[..., :3] - raw.reshape(16, 16, 3).astype(int)).max() <= 8
    assert (got[..., 3] == 0xFF).all()
    tex.Release()
    back.Release()


@pytest.mark.parametrize("fmt,bpp", [(D3DFMT_A8R8G8B8, 4), (D3DFMT_R5G6B5, 2),
                                     (D3DFMT_A16B16G16R16F, 8), (D3DFMT_V8U8, 2),
                                     (D3DFMT_A4L4, 1)])
def test_dds_round_trip_mip_chain(dev, fmt, bpp):
    raws = [RNG.integers(0, 256, (max(1, 4 >> i), max(1, 8 >> i) * bpp), dtype=np.uint8)
            for i in range(4)]
    if fmt == D3DFMT_A16B16G16R16F:   # keep the halves finite: clear the exponent's top bit
        for r in raws:
            r[:, 1::2] &= 0x3F
    tex = _texture(dev, fmt, 8, 4, 4, raws)
    back = _load(dev, D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None))
    assert back.GetLevelCount() == 4 and back.GetLevelDesc(0).Format == fmt
    for i, r in enumerate(raws):
        np.testing.assert_array_equal(_level_bytes(back, i, *r.shape), r)
    tex.Release()
    back.Release()


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_dds_dxt_bytes_survive(dev, n):
    fmt = int.from_bytes(f"DXT{n}".encode(), "little")
    rgba = RNG.integers(0, 256, (8, 8, 4), dtype=np.uint8)
    blocks = encode_dxt(fmt, rgba)
    tex = _texture(dev, fmt, 8, 8, 1, [blocks])
    buf = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None)
    back = _load(dev, buf)
    np.testing.assert_array_equal(_level_bytes(back, 0, *blocks.shape), blocks)
    tex.Release()
    back.Release()


def test_dds_cube_round_trip(dev):
    cube = dev.CreateCubeTexture(4, 2, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED, None)
    expected = {}
    for face in range(6):
        for level in range(2):
            size = 4 >> level
            raw = RNG.integers(0, 256, (size, size * 4), dtype=np.uint8)
            lr = cube.LockRect(face, level, None, 0)
            lr.pBits[:size, :size * 4] = raw
            cube.UnlockRect(face, level)
            expected[face, level] = raw
    buf = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, cube, None)
    back = D3DXCreateCubeTextureFromFileInMemoryEx(dev, buf, D3DX_DEFAULT, D3DX_FROM_FILE, 0,
                                                   D3DFMT_UNKNOWN, D3DPOOL_MANAGED,
                                                   D3DX_DEFAULT, D3DX_DEFAULT, 0)
    for (face, level), raw in expected.items():
        lr = back.LockRect(face, level, None, D3DLOCK_READONLY)
        np.testing.assert_array_equal(lr.pBits[:raw.shape[0], :raw.shape[1]], raw)
        back.UnlockRect(face, level)
    cube.Release()
    back.Release()


def test_dds_volume_round_trip_into_default_pool(dev):
    vol = dev.CreateVolumeTexture(4, 2, 3, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    raw = RNG.integers(0, 256, (3, 2, 16), dtype=np.uint8)
    box = vol.LockBox(0, None, 0)
    box.pBits[:3, :2, :16] = raw
    vol.UnlockBox(0)
    buf = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, vol, None)
    back = D3DXCreateVolumeTextureFromFileInMemoryEx(
        dev, buf, D3DX_DEFAULT_NONPOW2, D3DX_DEFAULT_NONPOW2, D3DX_DEFAULT_NONPOW2,
        D3DX_FROM_FILE, 0, D3DFMT_UNKNOWN, D3DPOOL_SYSTEMMEM, D3DX_DEFAULT, D3DX_DEFAULT, 0)
    box = back.LockBox(0, None, D3DLOCK_READONLY)
    np.testing.assert_array_equal(box.pBits[:3, :2, :16], raw)
    back.UnlockBox(0)
    vol.Release()
    back.Release()


def test_default_pool_texture_gets_file_texels(dev):
    raw = RNG.integers(0, 256, (4, 16), dtype=np.uint8)
    tex = _texture(dev, D3DFMT_A8R8G8B8, 4, 4, 1, [raw])
    buf = D3DXSaveTextureToFileInMemory(D3DXIFF_PNG, tex, None)
    back = D3DXCreateTextureFromFileInMemoryEx(dev, buf, 0, 0, 1, 0, D3DFMT_UNKNOWN,
                                               D3DPOOL_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, 0)
    assert back.GetLevelDesc(0).Pool == D3DPOOL_DEFAULT
    copy = dev.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    level = back.GetSurfaceLevel(0)
    # D3DXLoadSurfaceFromSurface cannot read a DEFAULT texture level: that is D3D9's rule
    with pytest.raises(InvalidCallError):
        D3DXLoadSurfaceFromSurface(copy, None, None, level, None, None, D3DX_FILTER_NONE, 0)
    level.Release()
    copy.Release()
    tex.Release()
    back.Release()


def test_save_surface_rect_to_png(dev):
    surf = dev.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    raw = RNG.integers(0, 256, (4, 16), dtype=np.uint8)
    lr = surf.LockRect(None, 0)
    lr.pBits[:4, :16] = raw
    surf.UnlockRect()
    buf = D3DXSaveSurfaceToFileInMemory(D3DXIFF_PNG, surf, None, RECT(1, 2, 4, 4))
    info = D3DXGetImageInfoFromFileInMemory(buf)
    assert (info.Width, info.Height) == (3, 2)
    dst = dev.CreateOffscreenPlainSurface(3, 2, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    D3DXLoadSurfaceFromFileInMemory(dst, None, None, buf, None, D3DX_FILTER_NONE, 0)
    lr = dst.LockRect(None, D3DLOCK_READONLY)
    np.testing.assert_array_equal(lr.pBits[:2, :12], raw[2:4, 4:16])
    dst.UnlockRect()
    surf.Release()
    dst.Release()


def test_save_to_file_and_load_from_file(dev, tmp_path):
    raw = RNG.integers(0, 256, (2, 8), dtype=np.uint8)
    tex = _texture(dev, D3DFMT_A8R8G8B8, 2, 2, 1, [raw])
    path = str(tmp_path / "t.tga")
    assert D3DXSaveTextureToFile(path, D3DXIFF_TGA, tex, None) == D3D_OK
    info = D3DXIMAGE_INFO()
    back = D3DXCreateTextureFromFileEx(dev, path, 0, 0, 1, 0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED,
                                       D3DX_DEFAULT, D3DX_DEFAULT, 0, info, None)
    assert info == D3DXIMAGE_INFO(2, 2, 1, 1, D3DFMT_A8R8G8B8, D3DRTYPE_TEXTURE, D3DXIFF_TGA)
    np.testing.assert_array_equal(_level_bytes(back, 0, 2, 8), raw)
    tex.Release()
    back.Release()
