"""DDS files written by D3DXSave*ToFileInMemory, checked against hand-written header bytes."""

import struct

import numpy as np
import pytest

from pyd3d9 import *
from d3dx import *


def header(flags, height, width, pitch, depth, mips, pf, caps, caps2):
    """The 128 bytes a DDS file starts with, written out field by field (DDS programming guide)."""
    return (b"DDS " + struct.pack("<7I", 124, flags, height, width, pitch, depth, mips)
            + bytes(44) + struct.pack("<8I", 32, *pf) + struct.pack("<5I", caps, caps2, 0, 0, 0))


ARGB_PF = (0x41, 0, 32, 0x00FF0000, 0x0000FF00, 0x000000FF, 0xFF000000)


def test_a8r8g8b8_surface_header_and_bytes(dev):
    tex = dev.CreateTexture(3, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    lr = tex.LockRect(0, None, 0)
    lr.pBits[:2, :12] = np.arange(24, dtype=np.uint8).reshape(2, 12)
    tex.UnlockRect(0)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None).GetBufferPointer()
    # CAPS|HEIGHT|WIDTH|PITCH|PIXELFORMAT = 0x100F, pitch 3*4 = 12, caps TEXTURE
    assert data[:128] == header(0x100F, 2, 3, 12, 0, 0, ARGB_PF, 0x1000, 0)
    assert data[128:] == bytes(range(24))
    tex.Release()


@pytest.mark.parametrize("n,block", [(1, 8), (2, 16), (3, 16), (4, 16), (5, 16)])
def test_dxt_mip_chain_header(dev, n, block):
    fmt = struct.unpack("<I", f"DXT{n}".encode())[0]
    tex = dev.CreateTexture(8, 8, 0, 0, fmt, D3DPOOL_MANAGED, None)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None).GetBufferPointer()
    # flags CAPS|HEIGHT|WIDTH|PIXELFORMAT|MIPMAPCOUNT|LINEARSIZE = 0xA1007;
    # linear size = 2x2 blocks; caps TEXTURE|COMPLEX|MIPMAP = 0x401008
    pf = (0x4, struct.unpack("<I", f"DXT{n}".encode())[0], 0, 0, 0, 0, 0)
    assert data[:128] == header(0xA1007, 8, 8, 4 * block, 0, 4, pf, 0x401008, 0)
    assert len(data) == 128 + block * (4 + 1 + 1 + 1)   # 8x8, 4x4, 2x2, 1x1: one block each below
    tex.Release()


def test_cube_header(dev):
    cube = dev.CreateCubeTexture(2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, cube, None).GetBufferPointer()
    # caps TEXTURE|COMPLEX, caps2 CUBEMAP | all six faces = 0xFE00
    assert data[:128] == header(0x100F, 2, 2, 8, 0, 0, ARGB_PF, 0x1008, 0xFE00)
    assert len(data) == 128 + 6 * 16
    cube.Release()


def test_volume_header(dev):
    vol = dev.CreateVolumeTexture(2, 2, 4, 2, 0, D3DFMT_L8, D3DPOOL_MANAGED, None)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, vol, None).GetBufferPointer()
    # flags + MIPMAPCOUNT + DEPTH = 0x82100F; L8: LUMINANCE, 8 bits, R mask 0xFF
    pf = (0x20000, 0, 8, 0xFF, 0, 0, 0)
    assert data[:128] == header(0x82100F, 2, 2, 2, 4, 2, pf, 0x401008, 0x200000)
    assert len(data) == 128 + 2 * 2 * 4 + 1 * 1 * 2
    vol.Release()


def test_r5g6b5_and_float_pixel_formats(dev):
    tex = dev.CreateTexture(1, 1, 1, 0, D3DFMT_R5G6B5, D3DPOOL_MANAGED, None)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None).GetBufferPointer()
    assert data[76:108] == struct.pack("<8I", 32, 0x40, 0, 16, 0xF800, 0x7E0, 0x1F, 0)
    tex.Release()
    tex = dev.CreateTexture(1, 1, 1, 0, D3DFMT_A16B16G16R16F, D3DPOOL_MANAGED, None)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, tex, None).GetBufferPointer()
    assert data[76:108] == struct.pack("<8I", 32, 0x4, 113, 0, 0, 0, 0, 0)
    tex.Release()


def test_image_info_of_cube_and_volume_dds(dev):
    cube = dev.CreateCubeTexture(4, 0, 0, D3DFMT_DXT5, D3DPOOL_MANAGED, None)
    info = D3DXGetImageInfoFromFileInMemory(
        D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, cube, None))
    assert info == D3DXIMAGE_INFO(4, 4, 1, 3, D3DFMT_DXT5, D3DRTYPE_CUBETEXTURE, D3DXIFF_DDS)
    vol = dev.CreateVolumeTexture(8, 4, 2, 2, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED, None)
    info = D3DXGetImageInfoFromFileInMemory(D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, vol, None))
    assert info == D3DXIMAGE_INFO(8, 4, 2, 2, D3DFMT_X8R8G8B8, D3DRTYPE_VOLUMETEXTURE, D3DXIFF_DDS)
    cube.Release()
    vol.Release()


def test_cube_dds_into_a_2d_texture_loads_the_first_face(dev):
    cube = dev.CreateCubeTexture(4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for face in range(6):
        lr = cube.LockRect(face, 0, None, 0)
        lr.pBits[:4, :16] = face + 1
        cube.UnlockRect(face, 0)
    data = D3DXSaveTextureToFileInMemory(D3DXIFF_DDS, cube, None).GetBufferPointer()
    tex = D3DXCreateTextureFromFileInMemory(dev, data)
    assert tex.GetType() == D3DRTYPE_TEXTURE and tex.GetLevelDesc(0).Width == 4
    lr = tex.LockRect(0, None, D3DLOCK_READONLY)
    assert lr.pBits[:4, :16].tobytes() == data[128:128 + 64] == bytes([1]) * 64
    tex.UnlockRect(0)
    tex.Release()
    cube.Release()
