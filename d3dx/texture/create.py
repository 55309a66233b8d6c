"""D3DXCreate(Cube|Volume)TextureFromFile*: textures made from image files, and
D3DXGetImageInfoFromFile*.

The sizes, levels and format D3DX chooses (D3DX documentation of
D3DXCreateTextureFromFileEx): Width/Height 0 or D3DX_DEFAULT take the file's size rounded up
to a power of two, D3DX_DEFAULT_NONPOW2 the file's size unrounded; MipLevels 0 or
D3DX_DEFAULT give the full chain, D3DX_FROM_FILE the file's count; Format D3DFMT_UNKNOWN,
D3DX_DEFAULT or D3DFMT_FROM_FILE is the file's format.  The request then goes through
:func:`.requirements.texture_requirements` (power-of-two caps, size limits, a supported
format).  Filter D3DX_DEFAULT is TRIANGLE | DITHER, MipFilter D3DX_DEFAULT is BOX.

Level i of the texture comes from level i of the file when the file has it at that size
(a DDS mip chain; D3DX_SKIP_DDS_MIP_LEVELS drops the file's first levels); the levels
below are built from the level above with MipFilter.  A DEFAULT-pool texture that is not
DYNAMIC cannot be locked, so it is built in a SYSTEMMEM twin and copied with UpdateTexture.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import (D3DFMT_UNKNOWN, D3DPOOL_DEFAULT, D3DPOOL_MANAGED, D3DPOOL_SYSTEMMEM,
                              D3DRTYPE_CUBETEXTURE, D3DRTYPE_TEXTURE, D3DRTYPE_VOLUMETEXTURE,
                              D3DUSAGE_DYNAMIC)
from pyd3d9.errors import InvalidDataError
from pyd3d9.formats import unpack_rgba

from .constants import (D3DFMT_FROM_FILE, D3DX_DEFAULT, D3DX_DEFAULT_NONPOW2, D3DX_FILTER_BOX,
                        D3DX_FROM_FILE)
from .dds import KIND_CUBE, KIND_VOLUME
from .files import decode_file, image_info, memory_bytes, read_file_bytes
from .filters import check_filter, resample, skip_mip_levels
from .levels import level_desc, write_level, write_level_raw
from .load import DEFAULT_IMAGE_FILTER, apply_color_key, check_palette, fill_info, load_pixels
from .mipmaps import filter_levels
from .requirements import check_device, next_pow2, texture_requirements

__all__ = ["D3DXGetImageInfoFromFile", "D3DXGetImageInfoFromFileInMemory",
           "D3DXCreateTextureFromFile", "D3DXCreateTextureFromFileEx",
           "D3DXCreateTextureFromFileInMemory", "D3DXCreateTextureFromFileInMemoryEx",
           "D3DXCreateCubeTextureFromFile", "D3DXCreateCubeTextureFromFileEx",
           "D3DXCreateCubeTextureFromFileInMemory", "D3DXCreateCubeTextureFromFileInMemoryEx",
           "D3DXCreateVolumeTextureFromFile", "D3DXCreateVolumeTextureFromFileEx",
           "D3DXCreateVolumeTextureFromFileInMemory",
           "D3DXCreateVolumeTextureFromFileInMemoryEx"]

_DEFAULT_SIZES = (0, D3DX_DEFAULT)


def D3DXGetImageInfoFromFile(pSrcFile):
    """Describe an image file without loading it into a resource.

    HRESULT D3DXGetImageInfoFromFile(LPCTSTR pSrcFile, D3DXIMAGE_INFO* pSrcInfo);

    Python: the out-parameter pSrcInfo is the return value. A missing file or one that is no
    image is D3DXERR_INVALIDDATA.
    """
    where = "D3DXGetImageInfoFromFile"
    image, file_format = decode_file(where, read_file_bytes(where, pSrcFile))
    return image_info(image, file_format)


def D3DXGetImageInfoFromFileInMemory(pSrcData):
    """Describe an image file held in memory.

    HRESULT D3DXGetImageInfoFromFileInMemory(LPCVOID pSrcData, UINT SrcDataSize,
        D3DXIMAGE_INFO* pSrcInfo);

    Python: SrcDataSize is dropped; the out-parameter pSrcInfo is the return value. None or
    empty data is D3DERR_INVALIDCALL, data that is no image D3DXERR_INVALIDDATA.
    """
    where = "D3DXGetImageInfoFromFileInMemory"
    image, file_format = decode_file(where, memory_bytes(where, pSrcData))
    return image_info(image, file_format)


def _file_size(value, file_value: int) -> int:
    if value == D3DX_DEFAULT_NONPOW2 or value == D3DX_FROM_FILE:
        return file_value
    if value in _DEFAULT_SIZES or value is None:
        return next_pow2(file_value)
    return value


def _work_texture(device, rtype, w, h, d, levels, usage, fmt, pool):
    """(texture to return, texture to fill): a SYSTEMMEM twin for unlockable DEFAULT pools."""
    def make(u, p):
        if rtype == D3DRTYPE_TEXTURE:
            return device.CreateTexture(w, h, levels, u, fmt, p, None)
        if rtype == D3DRTYPE_CUBETEXTURE:
            return device.CreateCubeTexture(w, levels, u, fmt, p, None)
        return device.CreateVolumeTexture(w, h, d, levels, u, fmt, p, None)
    final = make(usage, pool)
    if pool != D3DPOOL_DEFAULT or usage & D3DUSAGE_DYNAMIC:
        return final, final
    try:
        return final, make(0, D3DPOOL_SYSTEMMEM)
    except Exception:
        final.Release()
        raise


def _source_bits(image, face: int, level: int, slice_: int = 0) -> np.ndarray:
    bits = image.surfaces[face][level]
    return bits[slice_] if image.kind == KIND_VOLUME else bits


def _fill_level(where, texture, rtype, face, level, image, src_face, src_level, filter, key):
    fmt, w, h, d = level_desc(texture, level)
    lw, lh = max(1, image.width >> src_level), max(1, image.height >> src_level)
    ld = max(1, image.depth >> src_level) if image.kind == KIND_VOLUME else 1
    if rtype != D3DRTYPE_VOLUMETEXTURE:
        surface = (texture.GetCubeMapSurface(face, level) if rtype == D3DRTYPE_CUBETEXTURE
                   else texture.GetSurfaceLevel(level))
        try:
            load_pixels(where, surface, None, image.format,
                        _source_bits(image, src_face, src_level), (lw, lh), None, filter, key)
        finally:
            surface.Release()
        return
    bits = image.surfaces[src_face][src_level]
    if image.kind != KIND_VOLUME:
        bits = bits[None]
    if image.format == fmt and (lw, lh, ld) == (w, h, d) and not key:
        write_level_raw(where, texture, face, level, bits)
        return
    rgba = np.stack([unpack_rgba(image.format, bits[z], lw, lh) for z in range(ld)])
    rgba = apply_color_key(rgba, key)
    write_level(where, texture, face, level, resample(rgba, (d, h, w), filter))


def _create_from_data(where, rtype, device, data, width, height, depth, levels, usage, fmt,
                      pool, filter, mip_filter, color_key, src_info, palette):
    check_device(where, device)
    check_palette(where, "pPalette", palette)
    filter = check_filter(where, "Filter", filter, DEFAULT_IMAGE_FILTER)
    mip_filter = check_filter(where, "MipFilter", mip_filter, D3DX_FILTER_BOX)
    image, file_format = decode_file(where, data)
    info = image_info(image, file_format)
    if rtype == D3DRTYPE_CUBETEXTURE and image.kind != KIND_CUBE:
        raise InvalidDataError(f"{where}: the file holds no cube map")
    skip = min(skip_mip_levels(mip_filter), image.levels - 1)
    if skip:
        image.surfaces = [chain[skip:] for chain in image.surfaces]
        image.width, image.height = max(1, image.width >> skip), max(1, image.height >> skip)
        image.depth = max(1, image.depth >> skip) if image.kind == KIND_VOLUME else 1
        image.levels -= skip
    w = _file_size(width, image.width)
    h = _file_size(height, image.height)
    d = _file_size(depth, image.depth) if rtype == D3DRTYPE_VOLUMETEXTURE else 1
    if levels == D3DX_FROM_FILE:
        levels = image.levels
    if fmt in (D3DFMT_UNKNOWN, D3DX_DEFAULT, D3DFMT_FROM_FILE, None):
        fmt = image.format
    w, h, d, levels, fmt = texture_requirements(where, device, rtype, w, h, d, levels, usage,
                                                fmt, pool)
    final, work = _work_texture(device, rtype, w, h, d, levels, usage, fmt, pool)
    try:
        faces = range(6) if rtype == D3DRTYPE_CUBETEXTURE else range(1)
        count = work.GetLevelCount()
        for face in faces:
            filled = 0
            for level in range(count):
                _fmt, lw, lh, ld = level_desc(work, level)
                file_dims = (max(1, image.width >> level), max(1, image.height >> level))
                if level > 0 and (level >= image.levels or file_dims != (lw, lh)):
                    break
                _fill_level(where, work, rtype, face, level, image, face, level, filter,
                            color_key)
                filled = level + 1
        if filled < count:
            filter_levels(where, work, filled - 1, mip_filter)
        if work is not final:
            device.UpdateTexture(work, final)
    except Exception:
        if work is not final:
            work.Release()
        final.Release()
        raise
    if work is not final:
        work.Release()
    fill_info(where, src_info, info)
    return final


# --- 2D textures ---------------------------------------------------------------

def D3DXCreateTextureFromFileInMemoryEx(pDevice, pSrcData, Width, Height, MipLevels, Usage,
                                        Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo=None,
                                        pPalette=None):
    """Create a texture from an image file in memory, with every D3DX option.

    HRESULT D3DXCreateTextureFromFileInMemoryEx(LPDIRECT3DDEVICE9 pDevice, LPCVOID pSrcData,
        UINT SrcDataSize, UINT Width, UINT Height, UINT MipLevels, DWORD Usage,
        D3DFORMAT Format, D3DPOOL Pool, DWORD Filter, DWORD MipFilter, D3DCOLOR ColorKey,
        D3DXIMAGE_INFO* pSrcInfo, PALETTEENTRY* pPalette, LPDIRECT3DTEXTURE9* ppTexture);

    Python: SrcDataSize is dropped; the out-parameter ppTexture is the return value; pSrcInfo,
    when a D3DXIMAGE_INFO is passed, is filled in place; pPalette must be None. Defaults are
    described in the module docstring. ColorKey (32-bit ARGB, 0 = none) turns matching texels
    into transparent black.
    """
    where = "D3DXCreateTextureFromFileInMemoryEx"
    return _create_from_data(where, D3DRTYPE_TEXTURE, pDevice, memory_bytes(where, pSrcData),
                             Width, Height, 1, MipLevels, Usage, Format, Pool, Filter, MipFilter,
                             ColorKey, pSrcInfo, pPalette)


def D3DXCreateTextureFromFileEx(pDevice, pSrcFile, Width, Height, MipLevels, Usage, Format, Pool,
                                Filter, MipFilter, ColorKey, pSrcInfo=None, pPalette=None):
    """Create a texture from an image file, with every D3DX option.

    HRESULT D3DXCreateTextureFromFileEx(LPDIRECT3DDEVICE9 pDevice, LPCTSTR pSrcFile,
        UINT Width, UINT Height, UINT MipLevels, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool,
        DWORD Filter, DWORD MipFilter, D3DCOLOR ColorKey, D3DXIMAGE_INFO* pSrcInfo,
        PALETTEENTRY* pPalette, LPDIRECT3DTEXTURE9* ppTexture);

    Python: as D3DXCreateTextureFromFileInMemoryEx; a missing file is D3DXERR_INVALIDDATA.
    """
    where = "D3DXCreateTextureFromFileEx"
    return _create_from_data(where, D3DRTYPE_TEXTURE, pDevice, read_file_bytes(where, pSrcFile),
                             Width, Height, 1, MipLevels, Usage, Format, Pool, Filter, MipFilter,
                             ColorKey, pSrcInfo, pPalette)


def D3DXCreateTextureFromFileInMemory(pDevice, pSrcData):
    """Create a MANAGED texture from an image file in memory with D3DX's defaults.

    HRESULT D3DXCreateTextureFromFileInMemory(LPDIRECT3DDEVICE9 pDevice, LPCVOID pSrcData,
        UINT SrcDataSize, LPDIRECT3DTEXTURE9* ppTexture);

    Python: SrcDataSize is dropped; the texture is the return value. Equivalent to the Ex form
    with D3DX_DEFAULT sizes, levels and filters, usage 0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED and
    no colour key.
    """
    where = "D3DXCreateTextureFromFileInMemory"
    return _create_from_data(where, D3DRTYPE_TEXTURE, pDevice, memory_bytes(where, pSrcData),
                             D3DX_DEFAULT, D3DX_DEFAULT, 1, D3DX_DEFAULT, 0, D3DFMT_UNKNOWN,
                             D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0, None, None)


def D3DXCreateTextureFromFile(pDevice, pSrcFile):
    """Create a MANAGED texture from an image file with D3DX's defaults.

    HRESULT D3DXCreateTextureFromFile(LPDIRECT3DDEVICE9 pDevice, LPCTSTR pSrcFile,
        LPDIRECT3DTEXTURE9* ppTexture);

    Python: the texture is the return value (see D3DXCreateTextureFromFileInMemory for the
    defaults). A missing file is D3DXERR_INVALIDDATA.
    """
    where = "D3DXCreateTextureFromFile"
    check_device(where, pDevice)
    return _create_from_data(where, D3DRTYPE_TEXTURE, pDevice, read_file_bytes(where, pSrcFile),
                             D3DX_DEFAULT, D3DX_DEFAULT, 1, D3DX_DEFAULT, 0, D3DFMT_UNKNOWN,
                             D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0, None, None)


# --- cube textures ---------------------------------------------------------------

def D3DXCreateCubeTextureFromFileInMemoryEx(pDevice, pSrcData, Size, MipLevels, Usage, Format,
                                            Pool, Filter, MipFilter, ColorKey, pSrcInfo=None,
                                            pPalette=None):
    """Create a cube texture from a cube-map DDS file in memory.

    HRESULT D3DXCreateCubeTextureFromFileInMemoryEx(LPDIRECT3DDEVICE9 pDevice,
        LPCVOID pSrcData, UINT SrcDataSize, UINT Size, UINT MipLevels, DWORD Usage,
        D3DFORMAT Format, D3DPOOL Pool, DWORD Filter, DWORD MipFilter, D3DCOLOR ColorKey,
        D3DXIMAGE_INFO* pSrcInfo, PALETTEENTRY* pPalette, LPDIRECT3DCUBETEXTURE9* ppCubeTexture);

    Python: SrcDataSize is dropped; the cube texture is the return value; pSrcInfo is filled
    in place when given. A file without six faces is D3DXERR_INVALIDDATA.
    """
    where = "D3DXCreateCubeTextureFromFileInMemoryEx"
    return _create_from_data(where, D3DRTYPE_CUBETEXTURE, pDevice, memory_bytes(where, pSrcData),
                             Size, Size, 1, MipLevels, Usage, Format, Pool, Filter, MipFilter,
                             ColorKey, pSrcInfo, pPalette)


def D3DXCreateCubeTextureFromFileEx(pDevice, pSrcFile, Size, MipLevels, Usage, Format, Pool,
                                    Filter, MipFilter, ColorKey, pSrcInfo=None, pPalette=None):
    """Create a cube texture from a cube-map DDS file.

    HRESULT D3DXCreateCubeTextureFromFileEx(LPDIRECT3DDEVICE9 pDevice, LPCTSTR pSrcFile,
        UINT Size, UINT MipLevels, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool, DWORD Filter,
        DWORD MipFilter, D3DCOLOR ColorKey, D3DXIMAGE_INFO* pSrcInfo, PALETTEENTRY* pPalette,
        LPDIRECT3DCUBETEXTURE9* ppCubeTexture);

    Python: as the InMemory form.
    """
    where = "D3DXCreateCubeTextureFromFileEx"
    return _create_from_data(where, D3DRTYPE_CUBETEXTURE, pDevice,
                             read_file_bytes(where, pSrcFile), Size, Size, 1, MipLevels, Usage,
                             Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo, pPalette)


def D3DXCreateCubeTextureFromFileInMemory(pDevice, pSrcData):
    """Create a MANAGED cube texture from a DDS file in memory with D3DX's defaults.

    HRESULT D3DXCreateCubeTextureFromFileInMemory(LPDIRECT3DDEVICE9 pDevice, LPCVOID pSrcData,
        UINT SrcDataSize, LPDIRECT3DCUBETEXTURE9* ppCubeTexture);

    Python: SrcDataSize is dropped; the cube texture is the return value.
    """
    return D3DXCreateCubeTextureFromFileInMemoryEx(pDevice, pSrcData, D3DX_DEFAULT, D3DX_DEFAULT,
                                                   0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED,
                                                   D3DX_DEFAULT, D3DX_DEFAULT, 0)


def D3DXCreateCubeTextureFromFile(pDevice, pSrcFile):
    """Create a MANAGED cube texture from a DDS file with D3DX's defaults.

    HRESULT D3DXCreateCubeTextureFromFile(LPDIRECT3DDEVICE9 pDevice, LPCTSTR pSrcFile,
        LPDIRECT3DCUBETEXTURE9* ppCubeTexture);

    Python: the cube texture is the return value.
    """
    return D3DXCreateCubeTextureFromFileEx(pDevice, pSrcFile, D3DX_DEFAULT, D3DX_DEFAULT, 0,
                                           D3DFMT_UNKNOWN, D3DPOOL_MANAGED, D3DX_DEFAULT,
                                           D3DX_DEFAULT, 0)


# --- volume textures -------------------------------------------------------------

def D3DXCreateVolumeTextureFromFileInMemoryEx(pDevice, pSrcData, Width, Height, Depth,
                                              MipLevels, Usage, Format, Pool, Filter, MipFilter,
                                              ColorKey, pSrcInfo=None, pPalette=None):
    """Create a volume texture from a file in memory (a volume DDS, or a 2D image as depth 1).

    HRESULT D3DXCreateVolumeTextureFromFileInMemoryEx(LPDIRECT3DDEVICE9 pDevice,
        LPCVOID pSrcData, UINT SrcDataSize, UINT Width, UINT Height, UINT Depth,
        UINT MipLevels, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool, DWORD Filter,
        DWORD MipFilter, D3DCOLOR ColorKey, D3DXIMAGE_INFO* pSrcInfo, PALETTEENTRY* pPalette,
        LPDIRECT3DVOLUMETEXTURE9* ppVolumeTexture);

    Python: SrcDataSize is dropped; the volume texture is the return value; pSrcInfo is
    filled in place when given.
    """
    where = "D3DXCreateVolumeTextureFromFileInMemoryEx"
    return _create_from_data(where, D3DRTYPE_VOLUMETEXTURE, pDevice,
                             memory_bytes(where, pSrcData), Width, Height, Depth, MipLevels,
                             Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo, pPalette)


def D3DXCreateVolumeTextureFromFileEx(pDevice, pSrcFile, Width, Height, Depth, MipLevels, Usage,
                                      Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo=None,
                                      pPalette=None):
    """Create a volume texture from a file.

    HRESULT D3DXCreateVolumeTextureFromFileEx(LPDIRECT3DDEVICE9 pDevice, LPCTSTR pSrcFile,
        UINT Width, UINT Height, UINT Depth, UINT MipLevels, DWORD Usage, D3DFORMAT Format,
        D3DPOOL Pool, DWORD Filter, DWORD MipFilter, D3DCOLOR ColorKey,
        D3DXIMAGE_INFO* pSrcInfo, PALETTEENTRY* pPalette,
        LPDIRECT3DVOLUMETEXTURE9* ppVolumeTexture);

    Python: as the InMemory form.
    """
    where = "D3DXCreateVolumeTextureFromFileEx"
    return _create_from_data(where, D3DRTYPE_VOLUMETEXTURE, pDevice,
                             read_file_bytes(where, pSrcFile), Width, Height, Depth, MipLevels,
                             Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo, pPalette)


def D3DXCreateVolumeTextureFromFileInMemory(pDevice, pSrcData):
    """Create a MANAGED volume texture from a file in memory with D3DX's defaults.

    HRESULT D3DXCreateVolumeTextureFromFileInMemory(LPDIRECT3DDEVICE9 pDevice,
        LPCVOID pSrcData, UINT SrcDataSize, LPDIRECT3DVOLUMETEXTURE9* ppVolumeTexture);

    Python: SrcDataSize is dropped; the volume texture is the return value.
    """
    return D3DXCreateVolumeTextureFromFileInMemoryEx(
        pDevice, pSrcData, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, 0,
        D3DFMT_UNKNOWN, D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0)


def D3DXCreateVolumeTextureFromFile(pDevice, pSrcFile):
    """Create a MANAGED volume texture from a file with D3DX's defaults.

    HRESULT D3DXCreateVolumeTextureFromFile(LPDIRECT3DDEVICE9 pDevice, LPCTSTR pSrcFile,
        LPDIRECT3DVOLUMETEXTURE9* ppVolumeTexture);

    Python: the volume texture is the return value.
    """
    return D3DXCreateVolumeTextureFromFileEx(
        pDevice, pSrcFile, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_DEFAULT, 0,
        D3DFMT_UNKNOWN, D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0)
