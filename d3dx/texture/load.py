"""D3DXLoadSurfaceFrom*: copy pixels into a surface with rects, filtering, colour key and
format conversion.

The path for every source: crop the source rect, decode it to float RGBA
(:func:`pyd3d9.formats.unpack_rgba`), replace colour-keyed texels by transparent black,
resample to the destination rect (:mod:`.filters`), and encode into the destination format
(:func:`pyd3d9.formats.pack_rect`, which rounds once by the UNORM rule).  When source and
destination have the same format and size, the rects are whole and there is neither a colour
key nor an sRGB conversion, the bytes are copied unchanged, so that DXT data and formats
without an exact float round trip survive a load untouched.

A destination rect of a DXT surface that does not cover whole blocks is written by decoding
the blocks it touches, replacing the rect's texels and encoding them again.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.errors import FailError, InvalidCallError
from pyd3d9.formats import (float_to_unorm, format_info, is_known_format, pack_rect,
                            surface_shape, unpack_rect, unpack_rgba)
from pyd3d9.formats.descriptors import FormatKind

from .access import check_surface, read_surface, write_surface
from .constants import (D3DX_DEFAULT, D3DX_FILTER_DITHER, D3DX_FILTER_SRGB, D3DX_FILTER_TRIANGLE,
                        D3DXIMAGE_INFO)
from .files import decode_file, image_info, memory_bytes, read_file_bytes
from .filters import check_filter, resample

__all__ = ["D3DXLoadSurfaceFromFile", "D3DXLoadSurfaceFromFileInMemory",
           "D3DXLoadSurfaceFromMemory", "D3DXLoadSurfaceFromSurface", "load_pixels",
           "apply_color_key", "rect_tuple", "fill_info", "check_palette"]

#: The default image filter (D3DX documentation: TRIANGLE | DITHER).
DEFAULT_IMAGE_FILTER = D3DX_FILTER_TRIANGLE | D3DX_FILTER_DITHER


def rect_tuple(where: str, name: str, rect, width: int, height: int, allow_empty: bool = False):
    """`rect` (RECT or 4-sequence; None = whole) as (l, t, r, b) inside width × height.

    Left > right, top > bottom or a rect reaching outside is D3DERR_INVALIDCALL; an empty
    rect (left == right or top == bottom) inside the image is allowed where `allow_empty`
    (D3DXLoadSurface*, as on Windows per Wine's surface tests).
    """
    if rect is None:
        return 0, 0, width, height
    try:
        if hasattr(rect, "left"):
            l, t, r, b = rect.left, rect.top, rect.right, rect.bottom
        else:
            l, t, r, b = rect
        l, t, r, b = (int(v) for v in (l, t, r, b))
    except (TypeError, ValueError):
        raise InvalidCallError(f"{where}: {name} must be a RECT, got {rect!r}") from None
    ok = (0 <= l <= r <= width and 0 <= t <= b <= height) if allow_empty else (
        0 <= l < r <= width and 0 <= t < b <= height)
    if not ok:
        raise InvalidCallError(f"{where}: {name} ({l}, {t}, {r}, {b}) is "
                               f"{'inverted' if allow_empty else 'empty, inverted'} or outside "
                               f"the {width}x{height} image")
    return l, t, r, b


def check_palette(where: str, name: str, palette) -> None:
    """Palettes (P8 / A8P8) are not supported: a palette argument must be NULL."""
    if palette is not None:
        raise InvalidCallError(f"{where}: {name} must be NULL (palettized formats are not "
                               f"supported)")


def fill_info(where: str, target, info: D3DXIMAGE_INFO) -> None:
    """Copy `info` into the caller's D3DXIMAGE_INFO `target` (C's pSrcInfo), if given."""
    if target is None:
        return
    if not isinstance(target, D3DXIMAGE_INFO):
        raise InvalidCallError(f"{where}: pSrcInfo must be a D3DXIMAGE_INFO or None, got "
                               f"{type(target).__name__}")
    for name in D3DXIMAGE_INFO.__slots__:
        setattr(target, name, getattr(info, name))


def _colour_format(where: str, what: str, fmt) -> int:
    if not isinstance(fmt, int) or not is_known_format(fmt):
        raise FailError(f"{where}: {what} {fmt!r} is not a D3DFORMAT D3DX can convert")
    kind = format_info(fmt).kind
    if kind in (FormatKind.DEPTH_STENCIL, FormatKind.INDEX, FormatKind.VERTEXDATA,
                FormatKind.PALETTIZED, FormatKind.VIDEO):
        raise FailError(f"{where}: {what} {format_info(fmt).name} holds no colour D3DX converts")
    return fmt


def apply_color_key(rgba: np.ndarray, color_key: int) -> np.ndarray:
    """Texels whose 8-bit ARGB equals `color_key` (alpha included) become (0, 0, 0, 0)."""
    if not color_key:
        return rgba
    px = float_to_unorm(np.asarray(rgba, np.float32), 8).astype(np.uint32)
    argb = (px[..., 3] << 24) | (px[..., 0] << 16) | (px[..., 1] << 8) | px[..., 2]
    out = np.array(rgba, dtype=np.float64)
    out[argb == (color_key & 0xFFFFFFFF)] = 0.0
    return out


def load_pixels(where: str, surface, dest_rect, src_fmt: int, src_bits: np.ndarray,
                src_size: tuple[int, int], src_rect, filter: int, color_key: int,
                default_filter: bool = False) -> None:
    """Load the `src_rect` pixels of the source memory into `dest_rect` of `surface`.

    An empty rect loads nothing; with the filter given as D3DX_DEFAULT (`default_filter`)
    it is E_FAIL, as on Windows (Wine's D3DXLoadSurfaceFromSurface test).
    """
    desc = surface.GetDesc()
    dst_fmt = _colour_format(where, "the destination format", desc.Format)
    src_fmt = _colour_format(where, "SrcFormat", src_fmt)
    dl, dt, dr, db = rect_tuple(where, "pDestRect", dest_rect, desc.Width, desc.Height, True)
    sl, st, sr, sb = rect_tuple(where, "pSrcRect", src_rect, *src_size, True)
    dw, dh, sw, sh = dr - dl, db - dt, sr - sl, sb - st
    if 0 in (dw, dh, sw, sh):
        if default_filter:
            raise FailError(f"{where}: an empty rect cannot be filtered with D3DX_DEFAULT")
        return
    whole = (sl, st, sr, sb) == (0, 0) + tuple(src_size) and (dl, dt, dr, db) == (
        0, 0, desc.Width, desc.Height)
    if (whole and src_fmt == dst_fmt and (dw, dh) == (sw, sh) and not color_key
            and not filter & D3DX_FILTER_SRGB):
        rows, row_bytes = surface_shape(dst_fmt, dw, dh)

        def copy(bits):
            bits[:rows, :row_bytes] = src_bits[:rows, :row_bytes]
        write_surface(where, surface, (dl, dt, dr, db), copy)
        return
    src_info = format_info(src_fmt)
    if src_info.is_block:
        full = unpack_rgba(src_fmt, src_bits, *src_size)[st:sb, sl:sr]
    else:
        bpp = src_info.bytes_per_pixel
        full = unpack_rgba(src_fmt, src_bits[st:sb, sl * bpp:sr * bpp], sw, sh)
    rgba = apply_color_key(full, color_key)
    out = resample(rgba[None], (1, dh, dw), filter)[0].astype(np.float32)
    dst_info = format_info(dst_fmt)

    def store(bits):
        if dst_info.is_block:
            bw, bh = dst_info.block_width, dst_info.block_height
            x0, y0 = dl // bw * bw, dt // bh * bh
            x1 = min(-(-dr // bw) * bw, desc.Width)
            y1 = min(-(-db // bh) * bh, desc.Height)
            region = unpack_rect(dst_fmt, bits, x0, y0, x1, y1)
            region[dt - y0:db - y0, dl - x0:dr - x0] = out
            pack_rect(dst_fmt, bits, x0, y0, region)
        else:
            pack_rect(dst_fmt, bits, dl, dt, out)
    block_rect = (dl, dt, dr, db)
    if dst_info.is_block:
        bw, bh = dst_info.block_width, dst_info.block_height
        block_rect = (dl // bw * bw, dt // bh * bh, min(-(-dr // bw) * bw, desc.Width),
                      min(-(-db // bh) * bh, desc.Height))
    write_surface(where, surface, block_rect, store)


def _load_image(where, surface, dest_rect, data, src_rect, filter, color_key, src_info):
    check_surface(where, "pDestSurface", surface)
    filter = check_filter(where, "Filter", filter, DEFAULT_IMAGE_FILTER)
    image, file_format = decode_file(where, data)
    info = image_info(image, file_format)
    bits = image.surfaces[0][0]
    if image.kind == "volume":
        bits = bits[0]
    load_pixels(where, surface, dest_rect, image.format, bits, (image.width, image.height),
                src_rect, filter, color_key)
    fill_info(where, src_info, info)
    return 0


def D3DXLoadSurfaceFromFile(pDestSurface, pDestPalette, pDestRect, pSrcFile, pSrcRect, Filter,
                            ColorKey, pSrcInfo=None):
    """Load a surface from an image file (BMP, JPG, TGA, PNG, PPM, DDS).

    HRESULT D3DXLoadSurfaceFromFile(LPDIRECT3DSURFACE9 pDestSurface,
        CONST PALETTEENTRY* pDestPalette, CONST RECT* pDestRect, LPCTSTR pSrcFile,
        CONST RECT* pSrcRect, DWORD Filter, D3DCOLOR ColorKey, D3DXIMAGE_INFO* pSrcInfo);

    Python: returns D3D_OK; pSrcInfo, when a D3DXIMAGE_INFO is passed, is filled in place.
    Palettes must be None. A DDS file gives its top level (first face / slice). A missing or
    unreadable file is D3DXERR_INVALIDDATA.
    """
    where = "D3DXLoadSurfaceFromFile"
    check_palette(where, "pDestPalette", pDestPalette)
    check_surface(where, "pDestSurface", pDestSurface)
    return _load_image(where, pDestSurface, pDestRect, read_file_bytes(where, pSrcFile),
                       pSrcRect, Filter, ColorKey, pSrcInfo)


def D3DXLoadSurfaceFromFileInMemory(pDestSurface, pDestPalette, pDestRect, pSrcData, pSrcRect,
                                    Filter, ColorKey, pSrcInfo=None):
    """Load a surface from an image file held in memory.

    HRESULT D3DXLoadSurfaceFromFileInMemory(LPDIRECT3DSURFACE9 pDestSurface,
        CONST PALETTEENTRY* pDestPalette, CONST RECT* pDestRect, LPCVOID pSrcData,
        UINT SrcDataSize, CONST RECT* pSrcRect, DWORD Filter, D3DCOLOR ColorKey,
        D3DXIMAGE_INFO* pSrcInfo);

    Python: SrcDataSize is dropped (pSrcData is bytes-like or an ID3DXBuffer); returns
    D3D_OK; pSrcInfo is filled in place when given. Empty data is D3DERR_INVALIDCALL, data
    that is no image file D3DXERR_INVALIDDATA.
    """
    where = "D3DXLoadSurfaceFromFileInMemory"
    check_palette(where, "pDestPalette", pDestPalette)
    check_surface(where, "pDestSurface", pDestSurface)
    return _load_image(where, pDestSurface, pDestRect, memory_bytes(where, pSrcData), pSrcRect,
                       Filter, ColorKey, pSrcInfo)


def D3DXLoadSurfaceFromMemory(pDestSurface, pDestPalette, pDestRect, pSrcMemory, SrcFormat,
                              SrcPitch, pSrcPalette, pSrcRect, Filter, ColorKey):
    """Load a surface from pixels in memory.

    HRESULT D3DXLoadSurfaceFromMemory(LPDIRECT3DSURFACE9 pDestSurface,
        CONST PALETTEENTRY* pDestPalette, CONST RECT* pDestRect, LPCVOID pSrcMemory,
        D3DFORMAT SrcFormat, UINT SrcPitch, CONST PALETTEENTRY* pSrcPalette,
        CONST RECT* pSrcRect, DWORD Filter, D3DCOLOR ColorKey);

    Python: pSrcMemory is bytes-like or a numpy array; row y of the image starts at byte
    y · SrcPitch (block rows for DXT; 0 repeats the first row, as Windows accepts) and
    pSrcRect (required, as in D3DX) selects the pixels, counted from the start of the
    memory. Returns D3D_OK. A SrcFormat D3DX cannot convert (D3DFMT_UNKNOWN, depth formats)
    is E_FAIL; empty rects load nothing (E_FAIL with Filter D3DX_DEFAULT).
    """
    where = "D3DXLoadSurfaceFromMemory"
    check_palette(where, "pDestPalette", pDestPalette)
    check_palette(where, "pSrcPalette", pSrcPalette)
    check_surface(where, "pDestSurface", pDestSurface)
    if pSrcMemory is None:
        raise InvalidCallError(f"{where}: pSrcMemory is NULL")
    if pSrcRect is None:
        raise InvalidCallError(f"{where}: pSrcRect is NULL")
    filter = check_filter(where, "Filter", Filter, DEFAULT_IMAGE_FILTER)
    fmt = _colour_format(where, "SrcFormat", SrcFormat)
    try:
        raw = np.frombuffer(memoryview(pSrcMemory).cast("B"), dtype=np.uint8)
    except TypeError:
        raise InvalidCallError(f"{where}: pSrcMemory must be bytes-like") from None
    l, t, r, b = rect_tuple(where, "pSrcRect", pSrcRect, 1 << 30, 1 << 30, True)
    if not isinstance(SrcPitch, int) or isinstance(SrcPitch, bool) or SrcPitch < 0:
        raise InvalidCallError(f"{where}: SrcPitch {SrcPitch!r} is not a UINT")
    if r == l or b == t:
        load_pixels(where, pDestSurface, pDestRect, fmt, raw[None, :0], (r, b), (l, t, r, b),
                    filter, ColorKey, Filter == D3DX_DEFAULT)
        return 0
    rows, row_bytes = surface_shape(fmt, r, b)
    need = (rows - 1) * SrcPitch + row_bytes
    if raw.size < need:
        raise InvalidCallError(f"{where}: pSrcMemory holds {raw.size} bytes; pSrcRect needs "
                               f"{need}")
    bits = np.lib.stride_tricks.as_strided(raw, (rows, row_bytes), (SrcPitch, 1)).copy()
    load_pixels(where, pDestSurface, pDestRect, fmt, bits, (r, b), (l, t, r, b), filter,
                ColorKey, Filter == D3DX_DEFAULT)
    return 0


def D3DXLoadSurfaceFromSurface(pDestSurface, pDestPalette, pDestRect, pSrcSurface, pSrcPalette,
                               pSrcRect, Filter, ColorKey):
    """Load a surface from another surface (any formats D3DX converts, any sizes).

    HRESULT D3DXLoadSurfaceFromSurface(LPDIRECT3DSURFACE9 pDestSurface,
        CONST PALETTEENTRY* pDestPalette, CONST RECT* pDestRect,
        LPDIRECT3DSURFACE9 pSrcSurface, CONST PALETTEENTRY* pSrcPalette, CONST RECT* pSrcRect,
        DWORD Filter, D3DCOLOR ColorKey);

    Python: returns D3D_OK. The source must be lockable or a render target. Empty rects
    load nothing (E_FAIL with Filter D3DX_DEFAULT).
    """
    where = "D3DXLoadSurfaceFromSurface"
    check_palette(where, "pDestPalette", pDestPalette)
    check_palette(where, "pSrcPalette", pSrcPalette)
    check_surface(where, "pDestSurface", pDestSurface)
    src_desc = check_surface(where, "pSrcSurface", pSrcSurface)
    filter = check_filter(where, "Filter", Filter, DEFAULT_IMAGE_FILTER)
    bits = read_surface(where, pSrcSurface)
    load_pixels(where, pDestSurface, pDestRect, src_desc.Format, bits,
                (src_desc.Width, src_desc.Height), pSrcRect, filter, ColorKey,
                Filter == D3DX_DEFAULT)
    return 0
