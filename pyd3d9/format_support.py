"""Which formats work for which use: the truthful answers behind CheckDeviceFormat & co.

Both devices (REF and HAL) read and write surfaces through :mod:`pyd3d9.formats`, so they
support the same formats; the answers depend on the resource type and usage only.

- **Render targets**: the colour formats a render-target write can produce exactly (UNORM
  RGB(A) formats of 16 bits and more, the 10:10:10:2 and 16-bit-per-channel formats, and the
  float formats). R8G8B8, R3G3B2, A8R3G3B2, A8 and the luminance, bump, DXT, palettized and
  YUV formats are not render targets.
- **Depth-stencil**: the D3D9 depth formats (not the 9Ex D32_LOCKABLE / S8_LOCKABLE), as
  surfaces only (no depth textures).
- **Textures** (2D, cube, volume): every format :mod:`pyd3d9.formats` can unpack — UNORM
  colour, luminance, signed bump, float and DXT1–5 — and the palettized P8 / A8P8, which the
  samplers read through the device's current texture palette (SetCurrentTexturePalette).
  YUV formats have no colour, so they are not texture formats.
- **Offscreen plain surfaces** (RTYPE_SURFACE, usage 0): the texture formats but the
  palettized ones (a surface has no palette to be read through).
- **AUTOGENMIPMAP** (2D and cube textures): D3D_OK for every texture format the runtime can
  write back (`autogen_supported`: it regenerates the sub-levels itself through
  unpack/pack), D3DOK_NOAUTOGEN for the palettized ones (no colour can be packed into a
  palette index; such a texture gets one level); volume textures cannot autogen
  (NOTAVAILABLE).
- Query bits: SRGBREAD for the 8-bit-per-channel RGB formats and DXT1–5; FILTER and
  WRAPANDMIP for every texture format (the software samplers filter anything they can read);
  SRGBWRITE for A8R8G8B8 / X8R8G8B8 render targets; POSTPIXELSHADER_BLENDING for every
  render-target format; VERTEXTEXTURE for R32F and A32B32G32R32F (2D and cube textures);
  LEGACYBUMPMAP for the bump formats with u and v.
- DMAP (displacement maps) is not supported: there is no tessellator.

Bad arguments (an unknown device type, resource type or usage bit) raise INVALIDCALL; an
unsupported combination returns D3DERR_NOTAVAILABLE, as DESIGN.md §3 says probes do.
"""

from __future__ import annotations

from .constants import (D3DFMT_A1R5G5B5, D3DFMT_A2B10G10R10, D3DFMT_A2R10G10B10, D3DFMT_A2W10V10U10,
                        D3DFMT_A4R4G4B4, D3DFMT_A8B8G8R8, D3DFMT_A8R8G8B8, D3DFMT_A16B16G16R16,
                        D3DFMT_A16B16G16R16F, D3DFMT_A32B32G32R32F, D3DFMT_D15S1, D3DFMT_D16,
                        D3DFMT_D16_LOCKABLE, D3DFMT_D24FS8, D3DFMT_D24S8, D3DFMT_D24X4S4,
                        D3DFMT_D24X8, D3DFMT_D32, D3DFMT_D32F_LOCKABLE, D3DFMT_DXT1, D3DFMT_DXT2,
                        D3DFMT_DXT3, D3DFMT_DXT4, D3DFMT_DXT5, D3DFMT_G16R16, D3DFMT_G16R16F,
                        D3DFMT_G32R32F, D3DFMT_INDEX16, D3DFMT_INDEX32, D3DFMT_L6V5U5,
                        D3DFMT_Q8W8V8U8, D3DFMT_R5G6B5, D3DFMT_R8G8B8, D3DFMT_R16F, D3DFMT_R32F,
                        D3DFMT_V8U8, D3DFMT_V16U16, D3DFMT_VERTEXDATA, D3DFMT_X1R5G5B5,
                        D3DFMT_X4R4G4B4, D3DFMT_X8B8G8R8, D3DFMT_X8L8V8U8, D3DFMT_X8R8G8B8,
                        D3DRTYPE_CUBETEXTURE, D3DRTYPE_INDEXBUFFER, D3DRTYPE_SURFACE,
                        D3DRTYPE_TEXTURE, D3DRTYPE_VERTEXBUFFER, D3DRTYPE_VOLUME,
                        D3DRTYPE_VOLUMETEXTURE, D3DUSAGE_AUTOGENMIPMAP, D3DUSAGE_DEPTHSTENCIL,
                        D3DUSAGE_DMAP, D3DUSAGE_DONOTCLIP, D3DUSAGE_DYNAMIC, D3DUSAGE_NPATCHES,
                        D3DUSAGE_POINTS, D3DUSAGE_QUERY_FILTER, D3DUSAGE_QUERY_LEGACYBUMPMAP,
                        D3DUSAGE_QUERY_POSTPIXELSHADER_BLENDING, D3DUSAGE_QUERY_SRGBREAD,
                        D3DUSAGE_QUERY_SRGBWRITE, D3DUSAGE_QUERY_VERTEXTEXTURE,
                        D3DUSAGE_QUERY_WRAPANDMIP, D3DUSAGE_RENDERTARGET, D3DUSAGE_RTPATCHES,
                        D3DUSAGE_SOFTWAREPROCESSING, D3DUSAGE_WRITEONLY)
from .errors import D3D_OK, D3DERR_NOTAVAILABLE, D3DOK_NOAUTOGEN, InvalidCallError
from .formats.descriptors import FormatKind, format_info, is_known_format

__all__ = ["check_device_format", "check_depth_stencil_match", "check_device_format_conversion",
           "is_backbuffer_format", "is_adapter_format", "backbuffer_matches_adapter",
           "RENDER_TARGET_FORMATS", "DEPTH_STENCIL_FORMATS",
           "is_texture_format", "is_render_target_format", "is_depth_stencil_format",
           "autogen_supported"]

ADAPTER_FORMATS = frozenset((D3DFMT_X8R8G8B8, D3DFMT_X1R5G5B5, D3DFMT_R5G6B5, D3DFMT_A2R10G10B10))

#: adapter format -> the back-buffer formats that go with it (spec §1).
_BACKBUFFERS_FOR_ADAPTER = {
    D3DFMT_X8R8G8B8: (D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8),
    D3DFMT_X1R5G5B5: (D3DFMT_A1R5G5B5, D3DFMT_X1R5G5B5),
    D3DFMT_R5G6B5: (D3DFMT_R5G6B5,),
    D3DFMT_A2R10G10B10: (D3DFMT_A2R10G10B10,),
}
BACKBUFFER_FORMATS = frozenset(f for fs in _BACKBUFFERS_FOR_ADAPTER.values() for f in fs)

RENDER_TARGET_FORMATS = frozenset((
    D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8, D3DFMT_R5G6B5, D3DFMT_X1R5G5B5, D3DFMT_A1R5G5B5,
    D3DFMT_A4R4G4B4, D3DFMT_X4R4G4B4, D3DFMT_A2B10G10R10, D3DFMT_A2R10G10B10, D3DFMT_A8B8G8R8,
    D3DFMT_X8B8G8R8, D3DFMT_G16R16, D3DFMT_A16B16G16R16, D3DFMT_R16F, D3DFMT_G16R16F,
    D3DFMT_A16B16G16R16F, D3DFMT_R32F, D3DFMT_G32R32F, D3DFMT_A32B32G32R32F,
))

DEPTH_STENCIL_FORMATS = frozenset((
    D3DFMT_D16_LOCKABLE, D3DFMT_D32, D3DFMT_D15S1, D3DFMT_D24S8, D3DFMT_D24X8, D3DFMT_D24X4S4,
    D3DFMT_D16, D3DFMT_D32F_LOCKABLE, D3DFMT_D24FS8,
))

_TEXTURE_KINDS = (FormatKind.UNORM, FormatKind.LUMINANCE, FormatKind.SIGNED, FormatKind.FLOAT,
                  FormatKind.COMPRESSED)

_SRGB_READ_FORMATS = frozenset((D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8, D3DFMT_A8B8G8R8, D3DFMT_X8B8G8R8,
                                D3DFMT_R8G8B8, D3DFMT_DXT1, D3DFMT_DXT2, D3DFMT_DXT3, D3DFMT_DXT4,
                                D3DFMT_DXT5))
_SRGB_WRITE_FORMATS = frozenset((D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8))
_VERTEX_TEXTURE_FORMATS = frozenset((D3DFMT_R32F, D3DFMT_A32B32G32R32F))
_LEGACY_BUMP_FORMATS = frozenset((D3DFMT_V8U8, D3DFMT_L6V5U5, D3DFMT_X8L8V8U8, D3DFMT_Q8W8V8U8,
                                  D3DFMT_V16U16, D3DFMT_A2W10V10U10))

_TEXTURE_RTYPES = (D3DRTYPE_TEXTURE, D3DRTYPE_CUBETEXTURE, D3DRTYPE_VOLUMETEXTURE)
_RTYPES = (D3DRTYPE_SURFACE, D3DRTYPE_VOLUME, D3DRTYPE_TEXTURE, D3DRTYPE_VOLUMETEXTURE,
           D3DRTYPE_CUBETEXTURE, D3DRTYPE_VERTEXBUFFER, D3DRTYPE_INDEXBUFFER)

_RESOURCE_USAGES = (D3DUSAGE_RENDERTARGET | D3DUSAGE_DEPTHSTENCIL | D3DUSAGE_WRITEONLY
                    | D3DUSAGE_SOFTWAREPROCESSING | D3DUSAGE_DONOTCLIP | D3DUSAGE_POINTS
                    | D3DUSAGE_RTPATCHES | D3DUSAGE_NPATCHES | D3DUSAGE_DYNAMIC
                    | D3DUSAGE_AUTOGENMIPMAP | D3DUSAGE_DMAP)
_QUERY_USAGES = (D3DUSAGE_QUERY_LEGACYBUMPMAP | D3DUSAGE_QUERY_SRGBREAD | D3DUSAGE_QUERY_FILTER
                 | D3DUSAGE_QUERY_SRGBWRITE | D3DUSAGE_QUERY_POSTPIXELSHADER_BLENDING
                 | D3DUSAGE_QUERY_VERTEXTEXTURE | D3DUSAGE_QUERY_WRAPANDMIP)


def _known(fmt) -> bool:
    return isinstance(fmt, int) and not isinstance(fmt, bool) and is_known_format(fmt)


def is_texture_format(fmt) -> bool:
    """True for the formats a texture (2D, cube, volume) or offscreen plain surface may have."""
    return _known(fmt) and format_info(fmt).kind in _TEXTURE_KINDS


def _palettized(fmt) -> bool:
    return _known(fmt) and format_info(fmt).kind is FormatKind.PALETTIZED


def autogen_supported(fmt) -> bool:
    """True when the runtime can generate the sub-levels of an AUTOGENMIPMAP texture of `fmt`
    (every texture format whose texels can be packed back: all but the palettized ones)."""
    return not _palettized(fmt)


def is_render_target_format(fmt) -> bool:
    return fmt in RENDER_TARGET_FORMATS


def is_depth_stencil_format(fmt) -> bool:
    return fmt in DEPTH_STENCIL_FORMATS


def is_adapter_format(fmt) -> bool:
    """X8R8G8B8, X1R5G5B5, R5G6B5 and A2R10G10B10 (the last one full screen only), spec §1."""
    return fmt in ADAPTER_FORMATS


def is_backbuffer_format(fmt) -> bool:
    """A8R8G8B8, X8R8G8B8, A1R5G5B5, X1R5G5B5, R5G6B5, A2R10G10B10 (spec §1)."""
    return fmt in BACKBUFFER_FORMATS


def backbuffer_matches_adapter(adapter_format, backbuffer_format) -> bool:
    """True when `backbuffer_format` may be used with display mode `adapter_format` (spec §1)."""
    return backbuffer_format in _BACKBUFFERS_FOR_ADAPTER.get(adapter_format, ())


def _check_devtype(where: str, devtype) -> bool:
    """True for HAL / REF / NULLREF; False for SW (no software device is ever registered)."""
    if devtype not in (1, 2, 3, 4):
        raise InvalidCallError(f"{where}: DeviceType {devtype!r} is not a D3DDEVTYPE "
                               f"(HAL 1, REF 2, SW 3, NULLREF 4)")
    return devtype != 3


def _usage_ok(usage: int, rtype: int, fmt: int) -> bool:
    """Every resource and query usage bit in `usage` is supported (AUTOGENMIPMAP apart)."""
    texture = rtype in _TEXTURE_RTYPES
    colour = is_texture_format(fmt) or (texture and _palettized(fmt))
    checks = (
        (D3DUSAGE_RENDERTARGET, fmt in RENDER_TARGET_FORMATS
         and rtype in (D3DRTYPE_SURFACE, D3DRTYPE_TEXTURE, D3DRTYPE_CUBETEXTURE)),
        (D3DUSAGE_DEPTHSTENCIL, fmt in DEPTH_STENCIL_FORMATS and rtype == D3DRTYPE_SURFACE),
        (D3DUSAGE_DYNAMIC, texture or rtype in (D3DRTYPE_VERTEXBUFFER, D3DRTYPE_INDEXBUFFER)),
        (D3DUSAGE_DMAP, False),
        (D3DUSAGE_QUERY_SRGBREAD, fmt in _SRGB_READ_FORMATS),
        (D3DUSAGE_QUERY_FILTER, colour),
        (D3DUSAGE_QUERY_WRAPANDMIP, colour and texture),
        (D3DUSAGE_QUERY_SRGBWRITE, fmt in _SRGB_WRITE_FORMATS),
        (D3DUSAGE_QUERY_POSTPIXELSHADER_BLENDING, fmt in RENDER_TARGET_FORMATS),
        (D3DUSAGE_QUERY_VERTEXTEXTURE, fmt in _VERTEX_TEXTURE_FORMATS
         and rtype in (D3DRTYPE_TEXTURE, D3DRTYPE_CUBETEXTURE)),
        (D3DUSAGE_QUERY_LEGACYBUMPMAP, fmt in _LEGACY_BUMP_FORMATS),
    )
    return all(supported for bit, supported in checks if usage & bit)


def _format_ok(rtype: int, fmt: int, usage: int) -> bool:
    """The format exists for this resource type at all (whatever the usage)."""
    if rtype == D3DRTYPE_VERTEXBUFFER:
        return fmt == D3DFMT_VERTEXDATA
    if rtype == D3DRTYPE_INDEXBUFFER:
        return fmt in (D3DFMT_INDEX16, D3DFMT_INDEX32)
    if rtype == D3DRTYPE_SURFACE and usage & D3DUSAGE_DEPTHSTENCIL:
        return fmt in DEPTH_STENCIL_FORMATS
    return is_texture_format(fmt) or (rtype in _TEXTURE_RTYPES and _palettized(fmt))


def check_device_format(devtype, AdapterFormat, Usage, RType, CheckFormat) -> int:
    """IDirect3D9::CheckDeviceFormat: D3D_OK, D3DERR_NOTAVAILABLE, or D3DOK_NOAUTOGEN (success,
    but no autogenerated mipmaps: AUTOGENMIPMAP with a format `autogen_supported` refuses).
    """
    where = "CheckDeviceFormat"
    available = _check_devtype(where, devtype)
    if RType not in _RTYPES:
        raise InvalidCallError(f"{where}: RType {RType!r} is not a D3DRESOURCETYPE (1-7)")
    if isinstance(Usage, bool) or not isinstance(Usage, int) or Usage < 0:
        raise InvalidCallError(f"{where}: Usage must be a D3DUSAGE bit mask, got {Usage!r}")
    unknown = Usage & ~(_RESOURCE_USAGES | _QUERY_USAGES)
    if unknown:
        raise InvalidCallError(f"{where}: Usage has bits that are no D3DUSAGE flags (0x{unknown:X})")
    if not available or not is_adapter_format(AdapterFormat):
        return D3DERR_NOTAVAILABLE
    if not _known(CheckFormat) or not _format_ok(RType, CheckFormat, Usage):
        return D3DERR_NOTAVAILABLE
    if not _usage_ok(Usage, RType, CheckFormat):
        return D3DERR_NOTAVAILABLE
    if Usage & D3DUSAGE_AUTOGENMIPMAP:
        if RType not in (D3DRTYPE_TEXTURE, D3DRTYPE_CUBETEXTURE):
            return D3DERR_NOTAVAILABLE
        if not autogen_supported(CheckFormat):
            return D3DOK_NOAUTOGEN
    return D3D_OK


def check_depth_stencil_match(devtype, AdapterFormat, RenderTargetFormat, DepthStencilFormat) -> int:
    """D3D_OK when the depth format works with the render-target format (any D3D9 depth format
    with any render-target format: the devices have no bit-depth coupling)."""
    where = "CheckDepthStencilMatch"
    if not _check_devtype(where, devtype) or not is_adapter_format(AdapterFormat):
        return D3DERR_NOTAVAILABLE
    if RenderTargetFormat in RENDER_TARGET_FORMATS and DepthStencilFormat in DEPTH_STENCIL_FORMATS:
        return D3D_OK
    return D3DERR_NOTAVAILABLE


def stretch_conversion_supported(src_fmt, dst_fmt) -> bool:
    """StretchRect can convert `src_fmt` to `dst_fmt`: a copy within one format, or from any
    texture (colour) format to a render-target format."""
    if src_fmt == dst_fmt:
        return _known(src_fmt)
    return dst_fmt in RENDER_TARGET_FORMATS and is_texture_format(src_fmt)


def check_device_format_conversion(devtype, SourceFormat, TargetFormat) -> int:
    """D3D_OK when StretchRect converts SourceFormat to TargetFormat (see
    :func:`stretch_conversion_supported`); the target must be a render-target format."""
    where = "CheckDeviceFormatConversion"
    if not _check_devtype(where, devtype):
        return D3DERR_NOTAVAILABLE
    if TargetFormat in RENDER_TARGET_FORMATS and stretch_conversion_supported(SourceFormat, TargetFormat):
        return D3D_OK
    return D3DERR_NOTAVAILABLE
