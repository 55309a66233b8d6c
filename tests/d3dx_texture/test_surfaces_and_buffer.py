"""ID3DXBuffer, D3DXLoadSurfaceFromFile with pSrcInfo, render targets read back for saving."""

import io

import numpy as np
import pytest
from PIL import Image

from pyd3d9 import *
from d3dx import *


def test_buffer():
    buf = D3DXCreateBuffer(3)
    assert buf.GetBufferPointer() == b"\0\0\0" and buf.GetBufferSize() == 3
    assert buf.AddRef() == 2 and buf.Release() == 1 and buf.Release() == 0
    with pytest.raises(InvalidCallError):
        buf.Release()
    with pytest.raises(InvalidCallError):
        D3DXCreateBuffer(-1)


def test_load_surface_from_file_fills_info_and_scales(dev, tmp_path):
    path = tmp_path / "two.png"
    im = Image.new("RGBA", (2, 1))
    im.putpixel((0, 0), (255, 0, 0, 255))
    im.putpixel((1, 0), (0, 0, 255, 255))
    im.save(path)
    dst = dev.CreateOffscreenPlainSurface(4, 1, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    info = D3DXIMAGE_INFO()
    assert D3DXLoadSurfaceFromFile(dst, None, None, str(path), None, D3DX_FILTER_POINT, 0,
                                   info) == D3D_OK
    assert info == D3DXIMAGE_INFO(2, 1, 1, 1, D3DFMT_A8R8G8B8, D3DRTYPE_TEXTURE, D3DXIFF_PNG)
    lr = dst.LockRect(None, D3DLOCK_READONLY)
    # POINT doubling; X8R8G8B8 writes its unused byte as 0xFF
    assert lr.pBits[0, :16].view(np.uint32).tolist() == [0xFFFF0000, 0xFFFF0000,
                                                         0xFF0000FF, 0xFF0000FF]
    dst.UnlockRect()
    dst.Release()


def test_save_render_target_reads_back_through_get_render_target_data(dev):
    rt = dev.CreateRenderTarget(2, 2, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, False, None)
    dev.ColorFill(rt, None, 0xFF336699)
    png = D3DXSaveSurfaceToFileInMemory(D3DXIFF_PNG, rt, None, None).GetBufferPointer()
    px = np.asarray(Image.open(io.BytesIO(png)))
    assert px.shape == (2, 2, 4) and (px == [0x33, 0x66, 0x99, 0xFF]).all()
    # and a load into the unlockable render target goes through UpdateSurface
    src = np.full((2, 2), 0xFF102030, dtype=np.uint32)
    D3DXLoadSurfaceFromMemory(rt, None, RECT(1, 0, 2, 1), src.tobytes(), D3DFMT_A8R8G8B8, 8,
                              None, RECT(0, 0, 1, 1), D3DX_FILTER_NONE, 0)
    png = D3DXSaveSurfaceToFileInMemory(D3DXIFF_PNG, rt, None, None).GetBufferPointer()
    px = np.asarray(Image.open(io.BytesIO(png)))
    assert px[0, 1].tolist() == [0x10, 0x20, 0x30, 0xFF] and px[0, 0].tolist() == [
        0x33, 0x66, 0x99, 0xFF]
    rt.Release()


def test_save_surface_to_file(dev, tmp_path):
    surf = dev.CreateOffscreenPlainSurface(1, 1, D3DFMT_L8, D3DPOOL_SYSTEMMEM, None)
    path = str(tmp_path / "s.dds")
    assert D3DXSaveSurfaceToFile(path, D3DXIFF_DDS, surf, None, None) == D3D_OK
    info = D3DXGetImageInfoFromFile(path)
    assert (info.Format, info.ImageFileFormat) == (D3DFMT_L8, D3DXIFF_DDS)
    with pytest.raises(InvalidCallError):
        D3DXSaveSurfaceToFile(None, D3DXIFF_DDS, surf, None, None)
    surf.Release()
