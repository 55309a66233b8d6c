"""D3DXCheck(Cube|Volume)TextureRequirements and D3DXCreate(Cube|Volume)Texture.

What D3DX does with the sizes, level count and format before it calls CreateTexture:

* Sizes (Wine's texture tests, run on Windows): None (C's NULL pointer) is unspecified;
  D3DX_DEFAULT takes the other size when that one is given, else 256 (a volume's depth 1);
  0 is 1; any other value, D3DX_DEFAULT_NONPOW2 included, is a size and is clamped.
* Sizes become powers of two when the caps have D3DPTEXTURECAPS_POW2 (CUBEMAP_POW2,
  VOLUMEMAP_POW2) — except, for 2D textures, when NONPOW2CONDITIONAL is also set and the
  texture has one level; square with SQUAREONLY; at most MaxTextureWidth/Height
  (MaxVolumeExtent); DXT sizes are multiples of the 4×4 block.
* Levels 0 or D3DX_DEFAULT: the full chain; otherwise at most the full chain; 1 without
  D3DPTEXTURECAPS_MIPMAP (MIPCUBEMAP, MIPVOLUMEMAP).  With D3DUSAGE_AUTOGENMIPMAP the count
  is 1 when 1 was asked for and 0 (the runtime's automatic chain) otherwise.
* Usage with WRITEONLY, DONOTCLIP, POINTS, RTPATCHES or NPATCHES (buffer usages) is
  D3DERR_INVALIDCALL.
* Format D3DFMT_UNKNOWN or D3DX_DEFAULT is D3DFMT_A8R8G8B8.  A format the device does not
  support (CheckDeviceFormat) is replaced by the supported format that keeps every channel
  with at least as many bits, preferring one that adds no alpha channel, then the fewest
  bits per pixel, then the fewest added bits (DXT counts as R5G6B5 with its alpha,
  palettized formats as 8-bit RGBA palette entries, YUV as 8-bit RGB): R8G8B8 becomes
  X8R8G8B8 and R3G3B2 X4R4G4B4, as on Windows; failing that A8R8G8B8 (with alpha) or
  X8R8G8B8.
"""

from __future__ import annotations

from pyd3d9.constants import (D3DFMT_A8R8G8B8, D3DFMT_UNKNOWN, D3DFMT_X8R8G8B8,
                              D3DPTEXTURECAPS_CUBEMAP_POW2, D3DPTEXTURECAPS_MIPCUBEMAP,
                              D3DPTEXTURECAPS_MIPMAP, D3DPTEXTURECAPS_MIPVOLUMEMAP,
                              D3DPTEXTURECAPS_NONPOW2CONDITIONAL, D3DPTEXTURECAPS_POW2,
                              D3DPTEXTURECAPS_SQUAREONLY, D3DPTEXTURECAPS_VOLUMEMAP_POW2,
                              D3DRTYPE_CUBETEXTURE, D3DRTYPE_TEXTURE, D3DRTYPE_VOLUMETEXTURE,
                              D3DUSAGE_AUTOGENMIPMAP)
from pyd3d9.errors import SUCCEEDED, InvalidCallError
from pyd3d9.formats import format_info, full_mip_count, is_known_format, known_formats
from pyd3d9.formats.descriptors import FormatKind

from .constants import D3DX_DEFAULT

__all__ = ["D3DXCheckTextureRequirements", "D3DXCheckCubeTextureRequirements",
           "D3DXCheckVolumeTextureRequirements", "D3DXCreateTexture", "D3DXCreateCubeTexture",
           "D3DXCreateVolumeTexture", "texture_requirements", "next_pow2", "check_device"]

_COLOUR_KINDS = (FormatKind.UNORM, FormatKind.LUMINANCE, FormatKind.SIGNED, FormatKind.FLOAT,
                 FormatKind.COMPRESSED)


def check_device(where: str, device):
    """`device` must be an IDirect3DDevice9 (NULL is D3DERR_INVALIDCALL)."""
    if device is None:
        raise InvalidCallError(f"{where}: pDevice is NULL")
    if not hasattr(device, "CreateTexture") or not hasattr(device, "GetDeviceCaps"):
        raise InvalidCallError(f"{where}: pDevice must be an IDirect3DDevice9, got "
                               f"{type(device).__name__}")
    return device


def next_pow2(n: int) -> int:
    """The smallest power of two ≥ n (n ≥ 1)."""
    return 1 << (n - 1).bit_length()


def _format_supported(device, usage: int, rtype: int, fmt: int) -> bool:
    d3d = device.GetDirect3D()
    try:
        params = device.GetCreationParameters()
        adapter_fmt = device.GetDisplayMode(0).Format
        return SUCCEEDED(d3d.CheckDeviceFormat(params.AdapterOrdinal, params.DeviceType,
                                               adapter_fmt, usage, rtype, fmt))   # NOAUTOGEN too
    finally:
        d3d.Release()


def _bits(info, names) -> int:
    return sum(c.bits for c in info.channels if c.name in names)


def _closest_format(device, usage: int, rtype: int, fmt: int) -> int:
    info = format_info(fmt)
    wanted = {n: _bits(info, n) for n in ("r", "g", "b", "a", "l", "u", "v", "w", "q")}
    if info.is_compressed:
        wanted = {"r": 5, "g": 6, "b": 5, "a": 8 if fmt != 0x31545844 else 1}
    elif info.kind is FormatKind.PALETTIZED:       # PALETTEENTRY: 8-bit red, green, blue, flags
        wanted = {"r": 8, "g": 8, "b": 8, "a": 8}
    elif info.kind is FormatKind.VIDEO:            # YUV with 8 bits per sample
        wanted = {"r": 8, "g": 8, "b": 8}
    best = None
    for cand in known_formats():
        ci = format_info(cand)
        if ci.kind not in _COLOUR_KINDS or ci.is_compressed or cand == fmt:
            continue
        have = {n: _bits(ci, n) for n in wanted}
        if info.kind is FormatKind.LUMINANCE:
            have["l"] = max(have["l"], min(_bits(ci, "r"), _bits(ci, "g"), _bits(ci, "b")))
        if any(have[n] < b for n, b in wanted.items()):
            continue
        if not _format_supported(device, usage, rtype, cand):
            continue
        adds_alpha = _bits(ci, "a") > 0 and wanted.get("a", 0) == 0
        extra = sum(have[n] - b for n, b in wanted.items() if b)
        key = (adds_alpha, ci.bits_per_pixel, extra, cand)
        if best is None or key < best[0]:
            best = (key, cand)
    if best is not None:
        return best[1]
    return D3DFMT_A8R8G8B8 if info.has_alpha else D3DFMT_X8R8G8B8


def _size(value, name, where):
    """None stays unspecified, D3DX_DEFAULT is "default", 0 is 1, others are sizes."""
    if value is None or value == D3DX_DEFAULT:
        return value
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise InvalidCallError(f"{where}: {name} {value!r} is not a UINT")
    return max(value, 1)


_BAD_USAGE = 0x8 | 0x20 | 0x40 | 0x80 | 0x100   # WRITEONLY DONOTCLIP POINTS RTPATCHES NPATCHES


def texture_requirements(where, device, rtype, width, height, depth, levels, usage, fmt, pool):
    """The (width, height, depth, levels, format) D3DX creates for the request (module doc)."""
    check_device(where, device)
    caps = device.GetDeviceCaps()
    w, h = _size(width, "Width", where), _size(height, "Height", where)
    d = _size(depth, "Depth", where)
    given = [v for v in (w, h) if v not in (None, D3DX_DEFAULT)]
    w = w if w not in (None, D3DX_DEFAULT) else (given[0] if given else 256)
    h = h if h not in (None, D3DX_DEFAULT) else (given[0] if given else 256)
    d = 1 if d in (None, D3DX_DEFAULT) else d
    if not isinstance(usage, int) or usage < 0:
        raise InvalidCallError(f"{where}: Usage {usage!r} is not a DWORD")
    if usage & _BAD_USAGE:
        raise InvalidCallError(f"{where}: Usage 0x{usage:X} has buffer-only bits (WRITEONLY, "
                               f"DONOTCLIP, POINTS, RTPATCHES, NPATCHES)")
    if fmt in (None, D3DFMT_UNKNOWN, D3DX_DEFAULT):
        fmt = D3DFMT_A8R8G8B8
    if not isinstance(fmt, int) or not is_known_format(fmt):
        raise InvalidCallError(f"{where}: Format {fmt!r} is not a D3DFORMAT")
    if format_info(fmt).kind not in _COLOUR_KINDS + (FormatKind.PALETTIZED, FormatKind.VIDEO,
                                                      FormatKind.DEPTH_STENCIL):
        raise InvalidCallError(f"{where}: {format_info(fmt).name} is not a texture format")
    if not _format_supported(device, usage, rtype, fmt):
        fmt = _closest_format(device, usage, rtype, fmt)
    tcaps = caps.TextureCaps
    if levels in (None, D3DX_DEFAULT):
        levels = 0
    if not isinstance(levels, int) or levels < 0:
        raise InvalidCallError(f"{where}: MipLevels {levels!r} is not a UINT")
    if rtype == D3DRTYPE_TEXTURE:
        pow2 = bool(tcaps & D3DPTEXTURECAPS_POW2) and not (
            tcaps & D3DPTEXTURECAPS_NONPOW2CONDITIONAL and levels == 1)
        mip_cap = D3DPTEXTURECAPS_MIPMAP
        max_w, max_h, max_d = caps.MaxTextureWidth, caps.MaxTextureHeight, 1
    elif rtype == D3DRTYPE_CUBETEXTURE:
        pow2 = bool(tcaps & D3DPTEXTURECAPS_CUBEMAP_POW2)
        mip_cap = D3DPTEXTURECAPS_MIPCUBEMAP
        max_w = max_h = min(caps.MaxTextureWidth, caps.MaxTextureHeight)
        max_d = 1
    else:
        pow2 = bool(tcaps & D3DPTEXTURECAPS_VOLUMEMAP_POW2)
        mip_cap = D3DPTEXTURECAPS_MIPVOLUMEMAP
        max_w = max_h = max_d = caps.MaxVolumeExtent
    if pow2:
        w, h, d = next_pow2(w), next_pow2(h), next_pow2(d)
    if rtype == D3DRTYPE_TEXTURE and tcaps & D3DPTEXTURECAPS_SQUAREONLY:
        w = h = max(w, h)
    w, h, d = min(w, max_w), min(h, max_h), min(d, max_d)
    info = format_info(fmt)
    if info.is_block:
        bw, bh = info.block_width, info.block_height
        w, h = -(-w // bw) * bw, -(-h // bh) * bh
    full = full_mip_count(w, h, d)
    levels = full if levels == 0 else min(levels, full)
    if not tcaps & mip_cap:
        levels = 1
    if usage & D3DUSAGE_AUTOGENMIPMAP:
        levels = 1 if levels == 1 else 0
    return w, h, d, levels, fmt


def D3DXCheckTextureRequirements(pDevice, pWidth, pHeight, pNumMipLevels, Usage, pFormat, Pool):
    """The size, level count and format D3DX would create for a 2D texture request.

    HRESULT D3DXCheckTextureRequirements(LPDIRECT3DDEVICE9 pDevice, UINT* pWidth,
        UINT* pHeight, UINT* pNumMipLevels, DWORD Usage, D3DFORMAT* pFormat, D3DPOOL Pool);

    Python: the in/out pointers are values in (None where C passes NULL, meaning
    D3DX_DEFAULT) and come back as the tuple (Width, Height, NumMipLevels, Format).
    """
    w, h, _d, levels, fmt = texture_requirements(
        "D3DXCheckTextureRequirements", pDevice, D3DRTYPE_TEXTURE, pWidth, pHeight, 1,
        pNumMipLevels, Usage, pFormat, Pool)
    return w, h, levels, fmt


def D3DXCheckCubeTextureRequirements(pDevice, pSize, pNumMipLevels, Usage, pFormat, Pool):
    """The edge length, level count and format D3DX would create for a cube texture.

    HRESULT D3DXCheckCubeTextureRequirements(LPDIRECT3DDEVICE9 pDevice, UINT* pSize,
        UINT* pNumMipLevels, DWORD Usage, D3DFORMAT* pFormat, D3DPOOL Pool);

    Python: returns the tuple (Size, NumMipLevels, Format).
    """
    w, _h, _d, levels, fmt = texture_requirements(
        "D3DXCheckCubeTextureRequirements", pDevice, D3DRTYPE_CUBETEXTURE, pSize, pSize, 1,
        pNumMipLevels, Usage, pFormat, Pool)
    return w, levels, fmt


def D3DXCheckVolumeTextureRequirements(pDevice, pWidth, pHeight, pDepth, pNumMipLevels, Usage,
                                       pFormat, Pool):
    """The size, level count and format D3DX would create for a volume texture.

    HRESULT D3DXCheckVolumeTextureRequirements(LPDIRECT3DDEVICE9 pDevice, UINT* pWidth,
        UINT* pHeight, UINT* pDepth, UINT* pNumMipLevels, DWORD Usage, D3DFORMAT* pFormat,
        D3DPOOL Pool);

    Python: returns the tuple (Width, Height, Depth, NumMipLevels, Format).
    """
    return texture_requirements("D3DXCheckVolumeTextureRequirements", pDevice,
                                D3DRTYPE_VOLUMETEXTURE, pWidth, pHeight, pDepth, pNumMipLevels,
                                Usage, pFormat, Pool)


def D3DXCreateTexture(pDevice, Width, Height, MipLevels, Usage, Format, Pool):
    """Create a texture after adjusting the request as D3DXCheckTextureRequirements does.

    HRESULT D3DXCreateTexture(LPDIRECT3DDEVICE9 pDevice, UINT Width, UINT Height,
        UINT MipLevels, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool,
        LPDIRECT3DTEXTURE9* ppTexture);

    Python: the out-parameter ppTexture is the return value.
    """
    w, h, levels, fmt = D3DXCheckTextureRequirements(pDevice, Width, Height, MipLevels, Usage,
                                                     Format, Pool)
    return pDevice.CreateTexture(w, h, levels, Usage, fmt, Pool, None)


def D3DXCreateCubeTexture(pDevice, Size, MipLevels, Usage, Format, Pool):
    """Create a cube texture after D3DXCheckCubeTextureRequirements' adjustments.

    HRESULT D3DXCreateCubeTexture(LPDIRECT3DDEVICE9 pDevice, UINT Size, UINT MipLevels,
        DWORD Usage, D3DFORMAT Format, D3DPOOL Pool, LPDIRECT3DCUBETEXTURE9* ppCubeTexture);

    Python: the out-parameter ppCubeTexture is the return value.
    """
    size, levels, fmt = D3DXCheckCubeTextureRequirements(pDevice, Size, MipLevels, Usage,
                                                         Format, Pool)
    return pDevice.CreateCubeTexture(size, levels, Usage, fmt, Pool, None)


def D3DXCreateVolumeTexture(pDevice, Width, Height, Depth, MipLevels, Usage, Format, Pool):
    """Create a volume texture after D3DXCheckVolumeTextureRequirements' adjustments.

    HRESULT D3DXCreateVolumeTexture(LPDIRECT3DDEVICE9 pDevice, UINT Width, UINT Height,
        UINT Depth, UINT MipLevels, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool,
        LPDIRECT3DVOLUMETEXTURE9* ppVolumeTexture);

    Python: the out-parameter ppVolumeTexture is the return value.
    """
    w, h, d, levels, fmt = D3DXCheckVolumeTextureRequirements(pDevice, Width, Height, Depth,
                                                              MipLevels, Usage, Format, Pool)
    return pDevice.CreateVolumeTexture(w, h, d, levels, Usage, fmt, Pool, None)
