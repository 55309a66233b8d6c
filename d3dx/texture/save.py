"""D3DXSaveSurfaceToFile* and D3DXSaveTextureToFile*: resources written as image files.

DDS keeps everything: the format's own bytes (DXT blocks included), every mip level, the six
faces of a cube map, the slices of a volume.  BMP, JPG, TGA, PNG and PPM hold one image: a
surface (or its pSrcRect), or a texture's top level (+X face of a cube map, first slice of
a volume), converted to 8-bit channels as :mod:`.files` describes.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import D3DRTYPE_CUBETEXTURE, D3DRTYPE_VOLUMETEXTURE
from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import format_info, pack_rgba, unpack_rgba

from d3dx.buffer import ID3DXBuffer

from .access import check_surface, check_texture, read_surface
from .constants import D3DXIFF_DDS
from .dds import KIND_2D, KIND_CUBE, KIND_VOLUME, DdsImage, write_dds
from .files import check_save_format, encode_image, write_file_bytes
from .levels import faces_of, level_desc, read_level_raw
from .load import check_palette, rect_tuple

__all__ = ["D3DXSaveSurfaceToFile", "D3DXSaveSurfaceToFileInMemory", "D3DXSaveTextureToFile",
           "D3DXSaveTextureToFileInMemory"]


def _surface_file(where, file_format, surface, palette, rect) -> bytes:
    file_format = check_save_format(where, file_format)
    check_palette(where, "pSrcPalette", palette)
    desc = check_surface(where, "pSrcSurface", surface)
    fmt = desc.Format
    l, t, r, b = rect_tuple(where, "pSrcRect", rect, desc.Width, desc.Height)
    bits = read_surface(where, surface)
    info = format_info(fmt)
    whole = (l, t, r, b) == (0, 0, desc.Width, desc.Height)
    if file_format == D3DXIFF_DDS and (whole or not info.is_block):
        if not whole:
            bpp = info.bytes_per_pixel
            bits = np.ascontiguousarray(bits[t:b, l * bpp:r * bpp])
        return write_dds(DdsImage(fmt, r - l, b - t, 1, 1, KIND_2D, [[bits]]))
    rgba = unpack_rgba(fmt, bits, desc.Width, desc.Height)[t:b, l:r]
    if file_format == D3DXIFF_DDS:
        return write_dds(DdsImage(fmt, r - l, b - t, 1, 1, KIND_2D, [[pack_rgba(fmt, rgba)]]))
    return encode_image(where, file_format, fmt, rgba)


def _texture_file(where, file_format, texture, palette) -> bytes:
    file_format = check_save_format(where, file_format)
    check_palette(where, "pSrcPalette", palette)
    rtype = check_texture(where, "pSrcTexture", texture)
    fmt, w, h, d = level_desc(texture, 0)
    if file_format != D3DXIFF_DDS:
        bits = read_level_raw(where, texture, 0, 0)
        if rtype == D3DRTYPE_VOLUMETEXTURE:
            bits = bits[0]
        return encode_image(where, file_format, fmt, unpack_rgba(fmt, bits, w, h))
    kind = {D3DRTYPE_CUBETEXTURE: KIND_CUBE, D3DRTYPE_VOLUMETEXTURE: KIND_VOLUME}.get(rtype,
                                                                                       KIND_2D)
    levels = texture.GetLevelCount()
    surfaces = [[read_level_raw(where, texture, face, level) for level in range(levels)]
                for face in faces_of(texture)]
    return write_dds(DdsImage(fmt, w, h, d, levels, kind, surfaces))


def D3DXSaveSurfaceToFile(pDestFile, DestFormat, pSrcSurface, pSrcPalette, pSrcRect):
    """Save a surface (or a rect of it) as an image file.

    HRESULT D3DXSaveSurfaceToFile(LPCTSTR pDestFile, D3DXIMAGE_FILEFORMAT DestFormat,
        LPDIRECT3DSURFACE9 pSrcSurface, CONST PALETTEENTRY* pSrcPalette, CONST RECT* pSrcRect);

    Python: returns D3D_OK; pSrcPalette must be None. The surface must be lockable or a render
    target.
    """
    where = "D3DXSaveSurfaceToFile"
    if pDestFile is None:
        raise InvalidCallError(f"{where}: pDestFile is NULL")
    write_file_bytes(where, pDestFile, _surface_file(where, DestFormat, pSrcSurface,
                                                     pSrcPalette, pSrcRect))
    return 0


def D3DXSaveSurfaceToFileInMemory(DestFormat, pSrcSurface, pSrcPalette, pSrcRect):
    """Save a surface (or a rect of it) as an image file in memory.

    HRESULT D3DXSaveSurfaceToFileInMemory(LPD3DXBUFFER* ppDestBuf,
        D3DXIMAGE_FILEFORMAT DestFormat, LPDIRECT3DSURFACE9 pSrcSurface,
        CONST PALETTEENTRY* pSrcPalette, CONST RECT* pSrcRect);

    Python: the out-parameter ppDestBuf (first in C) is the return value, an ID3DXBuffer.
    """
    where = "D3DXSaveSurfaceToFileInMemory"
    return ID3DXBuffer(_surface_file(where, DestFormat, pSrcSurface, pSrcPalette, pSrcRect))


def D3DXSaveTextureToFile(pDestFile, DestFormat, pSrcTexture, pSrcPalette):
    """Save a texture as an image file (DDS: every level, face and slice).

    HRESULT D3DXSaveTextureToFile(LPCTSTR pDestFile, D3DXIMAGE_FILEFORMAT DestFormat,
        LPDIRECT3DBASETEXTURE9 pSrcTexture, CONST PALETTEENTRY* pSrcPalette);

    Python: returns D3D_OK; pSrcPalette must be None. Other file formats hold the top level.
    """
    where = "D3DXSaveTextureToFile"
    if pDestFile is None:
        raise InvalidCallError(f"{where}: pDestFile is NULL")
    write_file_bytes(where, pDestFile, _texture_file(where, DestFormat, pSrcTexture, pSrcPalette))
    return 0


def D3DXSaveTextureToFileInMemory(DestFormat, pSrcTexture, pSrcPalette):
    """Save a texture as an image file in memory.

    HRESULT D3DXSaveTextureToFileInMemory(LPD3DXBUFFER* ppDestBuf,
        D3DXIMAGE_FILEFORMAT DestFormat, LPDIRECT3DBASETEXTURE9 pSrcTexture,
        CONST PALETTEENTRY* pSrcPalette);

    Python: the out-parameter ppDestBuf (first in C) is the return value, an ID3DXBuffer.
    """
    where = "D3DXSaveTextureToFileInMemory"
    return ID3DXBuffer(_texture_file(where, DestFormat, pSrcTexture, pSrcPalette))
