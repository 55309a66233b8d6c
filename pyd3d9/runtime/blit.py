"""The device's copy operations on surfaces: validation (D3D9's rules) and the copy itself.

All of them work on the COM surfaces/textures the device received and raise INVALIDCALL,
naming the rule, before touching any memory; a locked source or destination is always
INVALIDCALL (D3D9: "neither surface can be locked").

UpdateSurface(src, pSourceRect, dst, pDestPoint)
    SYSTEMMEM → DEFAULT, same format, neither a depth-stencil surface; the source rect (None =
    all) placed at the destination point (None = (0, 0)) must fit; for DXT the rect and point
    are 4-aligned. A byte copy.
UpdateTexture(src, dst)
    SYSTEMMEM texture → DEFAULT texture of the same type and format. The destination's top
    level must have the size of some source level k, and the source must have at least as
    many levels from k on as the destination has; those levels are copied byte for byte
    (an AUTOGENMIPMAP destination gets level 0 and regenerates the rest).
GetRenderTargetData(rt, dst)
    a render target (surface, back buffer or RT texture level) → a
    SYSTEMMEM surface of the same size and format; a byte copy.
GetFrontBufferData (:func:`copy_front_buffer`)
    the front buffer → a SYSTEMMEM A8R8G8B8 surface of the front buffer's size, converted
    through float RGBA (an X8R8G8B8 front buffer gives alpha 0xFF).
StretchRect(src, pSourceRect, dst, pDestRect, Filter)
    both in DEFAULT; Filter NONE, POINT or LINEAR. Valid cases (D3D9 without 9Ex): into a
    render target (surface or RT texture level) from an offscreen plain surface, a render
    target or a texture level (the caps have CAN_STRETCHRECT_FROM_TEXTURES), converting
    formats where CheckDeviceFormatConversion says so; into an offscreen plain surface only
    from an offscreen plain surface of the same format without stretching; depth-stencil to
    depth-stencil only whole surfaces of the same size and format, Filter NONE, outside a
    scene. The same surface as source and destination needs non-overlapping rects.
    Same format and same rect size: a byte copy (bit exact for every format). Otherwise the
    source rect is read as float32 RGBA (:func:`pyd3d9.formats.unpack_rgba`), resampled, and
    written with the UNORM rule (:func:`pyd3d9.formats.pack_rgba`):
      * NONE / POINT: destination pixel x of a rect w_d wide reads source pixel
        ``floor((2x + 1)·w_s / (2·w_d))`` (exact integers; the nearest texel centre);
      * LINEAR: ``u = float32((2x + 1)·w_s − w_d) / float32(2·w_d)`` (the texel-centre
        coordinate), ``x0 = floor(u)``, ``t = u − x0`` (float32), both neighbours clamped to
        the source rect, value ``a·(1 − t) + b·t`` in float32; rows are filtered first
        (along x), then columns (along y).
ColorFill(surface, pRect, color)
    a DEFAULT-pool render target or offscreen plain surface (no texture levels without
    RENDERTARGET, no depth-stencil); the D3DCOLOR converted to the format as Clear does
    (:func:`pyd3d9.formats.pack_d3dcolor_fill`), the rect (None = all) filled. Formats
    without a colour packing (DXT, YUV, palettized, bump) are INVALIDCALL.
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT, D3DPOOL_SYSTEMMEM, D3DTEXF_LINEAR,
                         D3DTEXF_NONE, D3DTEXF_POINT, D3DUSAGE_AUTOGENMIPMAP, D3DUSAGE_DEPTHSTENCIL,
                         D3DUSAGE_RENDERTARGET)
from ..errors import InvalidCallError
from ..format_support import stretch_conversion_supported
from ..formats.color import pack_d3dcolor_fill
from ..formats.descriptors import format_info, format_name
from ..formats.pack import pack_rgba, unpack_rgba
from ..memory import SurfaceMemory
from .resource9 import POOL_NAMES, check_uint
from .surface9 import IDirect3DSurface9, LevelSurface, rect_arg
from .texture9 import IDirect3DBaseTexture9

__all__ = ["update_surface", "update_texture", "get_render_target_data", "copy_front_buffer",
           "stretch_rect", "color_fill", "copy_surface_memory", "resample_point", "resample_linear"]


# -- helpers -----------------------------------------------------------------------------------

def _surface(where: str, name: str, obj) -> IDirect3DSurface9:
    if not isinstance(obj, IDirect3DSurface9):
        raise InvalidCallError(f"{where}: {name} must be an IDirect3DSurface9, got "
                               f"{type(obj).__name__ if obj is not None else 'NULL'}")
    if obj._freed:
        raise InvalidCallError(f"{where}: {name} was released")
    return obj


def _not_locked(where: str, name: str, obj) -> None:
    if obj._locked or getattr(obj, "_dc", None) is not None:
        raise InvalidCallError(f"{where}: {name} is locked (or has a DC out)")


def _pool(where: str, name: str, obj, pool: int) -> None:
    if obj._pool != pool:
        raise InvalidCallError(f"{where}: {name} must be in {POOL_NAMES[pool]}, it is in "
                               f"{POOL_NAMES.get(obj._pool, obj._pool)}")


def _block(fmt: int) -> tuple[int, int]:
    info = format_info(fmt)
    return info.block_width, info.block_height


def _point_arg(where: str, point) -> tuple[int, int]:
    if point is None:
        return 0, 0
    try:
        x, y = (point.x, point.y) if hasattr(point, "x") else tuple(point)
    except (TypeError, ValueError):
        raise InvalidCallError(f"{where}: pDestPoint must be a POINT (x, y) or None, got {point!r}") from None
    return check_uint(where, "pDestPoint.x", x), check_uint(where, "pDestPoint.y", y)


def _byte_region(mem: SurfaceMemory, left: int, top: int, right: int, bottom: int) -> np.ndarray:
    """The bytes of pixels [left, right) × [top, bottom) (whole blocks for DXT)."""
    info = format_info(mem.format)
    bw, bh, bb = info.block_width, info.block_height, info.block_bytes
    return mem.bits[top // bh:-(-bottom // bh), (left // bw) * bb:-(-right // bw) * bb]


def copy_surface_memory(src_mem: SurfaceMemory, dst_mem: SurfaceMemory) -> None:
    """Copy every byte of `src_mem` into `dst_mem` (same format and size; for Present)."""
    if (src_mem.format, src_mem.width, src_mem.height) != (dst_mem.format, dst_mem.width, dst_mem.height):
        raise InvalidCallError(f"copy_surface_memory: {src_mem.width}x{src_mem.height} "
                               f"{format_name(src_mem.format)} cannot be copied to "
                               f"{dst_mem.width}x{dst_mem.height} {format_name(dst_mem.format)}")
    dst_mem.bits[...] = src_mem.bits
    dst_mem.touch()


# -- UpdateSurface / UpdateTexture ------------------------------------------------------------

def update_surface(src, pSourceRect, dst, pDestPoint):
    where = "IDirect3DDevice9.UpdateSurface"
    src = _surface(where, "pSourceSurface", src)
    dst = _surface(where, "pDestinationSurface", dst)
    _pool(where, "pSourceSurface", src, D3DPOOL_SYSTEMMEM)
    _pool(where, "pDestinationSurface", dst, D3DPOOL_DEFAULT)
    for name, s in (("pSourceSurface", src), ("pDestinationSurface", dst)):
        _not_locked(where, name, s)
        if s._usage & D3DUSAGE_DEPTHSTENCIL:
            raise InvalidCallError(f"{where}: {name} is a depth-stencil surface (UpdateSurface "
                                   f"copies colour surfaces only)")
    if src._format != dst._format:
        raise InvalidCallError(f"{where}: the formats differ ({format_name(src._format)} → "
                               f"{format_name(dst._format)})")
    block = _block(src._format)
    sm, dm = src.memory, dst.memory
    left, top, right, bottom = rect_arg(where, "pSourceRect", pSourceRect, sm.width, sm.height, block)
    x, y = _point_arg(where, pDestPoint)
    w, h = right - left, bottom - top
    if x + w > dm.width or y + h > dm.height:
        raise InvalidCallError(f"{where}: the {w}×{h} source rect at pDestPoint ({x}, {y}) does not "
                               f"fit the {dm.width}×{dm.height} destination")
    if x % block[0] or y % block[1] or (w % block[0] and x + w != dm.width) \
            or (h % block[1] and y + h != dm.height):
        raise InvalidCallError(f"{where}: pDestPoint ({x}, {y}) of a block-compressed surface must "
                               f"be aligned to {block[0]}×{block[1]} blocks")
    if w and h:
        _byte_region(dm, x, y, x + w, y + h)[...] = _byte_region(sm, left, top, right, bottom)
        dm.touch()
    return 0


def update_texture(src, dst):
    where = "IDirect3DDevice9.UpdateTexture"
    for name, t in (("pSourceTexture", src), ("pDestinationTexture", dst)):
        if not isinstance(t, IDirect3DBaseTexture9):
            raise InvalidCallError(f"{where}: {name} must be a texture, got "
                                   f"{type(t).__name__ if t is not None else 'NULL'}")
        if t._freed:
            raise InvalidCallError(f"{where}: {name} was released")
        _not_locked(where, name, t)
    _pool(where, "pSourceTexture", src, D3DPOOL_SYSTEMMEM)
    _pool(where, "pDestinationTexture", dst, D3DPOOL_DEFAULT)
    if type(src) is not type(dst):
        raise InvalidCallError(f"{where}: the texture types differ ({src._iface} → {dst._iface})")
    if src._format != dst._format:
        raise InvalidCallError(f"{where}: the formats differ ({format_name(src._format)} → "
                               f"{format_name(dst._format)})")
    src_chain = src._memory.levels
    dst_chain = dst._memory.levels
    size = lambda m: (m.width, m.height, getattr(m, "depth", 1))   # noqa: E731
    src_sizes = [size(m) for m in src_chain[0][:src._reported_levels]]
    first = size(dst_chain[0][0])
    if first not in src_sizes:
        raise InvalidCallError(f"{where}: no source level has the destination's top-level size "
                               f"{'×'.join(map(str, first))}")
    k = src_sizes.index(first)
    count = 1 if dst._usage & D3DUSAGE_AUTOGENMIPMAP else dst._reported_levels
    if len(src_sizes) - k < count:
        raise InvalidCallError(f"{where}: the source has {len(src_sizes) - k} levels from size "
                               f"{'×'.join(map(str, first))} on, the destination needs {count}")
    for src_face, dst_face in zip(src_chain, dst_chain):
        for i in range(count):
            dst_face[i].bits[...] = src_face[k + i].bits
            dst_face[i].touch()
    return 0


# -- GetRenderTargetData / GetFrontBufferData -------------------------------------------------

def get_render_target_data(rt, dst):
    where = "IDirect3DDevice9.GetRenderTargetData"
    rt = _surface(where, "pRenderTarget", rt)
    dst = _surface(where, "pDestSurface", dst)
    if not rt._usage & D3DUSAGE_RENDERTARGET or rt._pool != D3DPOOL_DEFAULT:
        raise InvalidCallError(f"{where}: pRenderTarget must be a render target (D3DUSAGE_RENDERTARGET, "
                               f"D3DPOOL_DEFAULT)")
    _pool(where, "pDestSurface", dst, D3DPOOL_SYSTEMMEM)
    _not_locked(where, "pRenderTarget", rt)
    _not_locked(where, "pDestSurface", dst)
    sm, dm = rt.memory, dst.memory
    if (sm.width, sm.height, sm.format) != (dm.width, dm.height, dm.format):
        raise InvalidCallError(f"{where}: pDestSurface ({dm.width}×{dm.height} {format_name(dm.format)}) "
                               f"must match the render target ({sm.width}×{sm.height} "
                               f"{format_name(sm.format)})")
    dm.bits[...] = sm.bits
    dm.touch()
    return 0


def copy_front_buffer(front_mem: SurfaceMemory, dst):
    """GetFrontBufferData's copy: `front_mem` (the last presented image) into `dst`, a SYSTEMMEM
    A8R8G8B8 surface of the same size."""
    where = "IDirect3DDevice9.GetFrontBufferData"
    dst = _surface(where, "pDestSurface", dst)
    _pool(where, "pDestSurface", dst, D3DPOOL_SYSTEMMEM)
    _not_locked(where, "pDestSurface", dst)
    dm = dst.memory
    if dm.format != D3DFMT_A8R8G8B8:
        raise InvalidCallError(f"{where}: pDestSurface must be D3DFMT_A8R8G8B8, it is "
                               f"{format_name(dm.format)}")
    if (dm.width, dm.height) != (front_mem.width, front_mem.height):
        raise InvalidCallError(f"{where}: pDestSurface is {dm.width}×{dm.height}, the front buffer "
                               f"{front_mem.width}×{front_mem.height}")
    if front_mem.format == D3DFMT_A8R8G8B8:
        dm.bits[...] = front_mem.bits
    else:
        rgba = unpack_rgba(front_mem.format, front_mem.bits, front_mem.width, front_mem.height)
        dm.bits[...] = pack_rgba(D3DFMT_A8R8G8B8, rgba)
    dm.touch()
    return 0


# -- StretchRect --------------------------------------------------------------------------

def resample_point(rgba: np.ndarray, width: int, height: int) -> np.ndarray:
    """Point-sample float RGBA ``(h_s, w_s, 4)`` to ``(height, width, 4)`` (module docstring)."""
    hs, ws = rgba.shape[:2]
    xs = ((2 * np.arange(width, dtype=np.int64) + 1) * ws) // (2 * width)
    ys = ((2 * np.arange(height, dtype=np.int64) + 1) * hs) // (2 * height)
    return rgba[ys][:, xs]


def _linear_taps(n_dst: int, n_src: int):
    u = (((2 * np.arange(n_dst, dtype=np.int64) + 1) * n_src - n_dst).astype(np.float32)
         / np.float32(2 * n_dst))
    i0 = np.floor(u)
    t = (u - i0).astype(np.float32)
    i0 = i0.astype(np.int64)
    return np.clip(i0, 0, n_src - 1), np.clip(i0 + 1, 0, n_src - 1), t


def resample_linear(rgba: np.ndarray, width: int, height: int) -> np.ndarray:
    """Bilinear float32 resampling of ``(h_s, w_s, 4)`` to ``(height, width, 4)`` (module
    docstring: texel-centre coordinates, clamped neighbours, x then y)."""
    hs, ws = rgba.shape[:2]
    rgba = rgba.astype(np.float32)
    one = np.float32(1)
    x0, x1, tx = _linear_taps(width, ws)
    tx = tx[None, :, None]
    rows = rgba[:, x0] * (one - tx) + rgba[:, x1] * tx
    y0, y1, ty = _linear_taps(height, hs)
    ty = ty[:, None, None]
    return (rows[y0] * (one - ty) + rows[y1] * ty).astype(np.float32)


def _is_offscreen_plain(s: IDirect3DSurface9) -> bool:
    return not isinstance(s, LevelSurface) and not s._usage & (D3DUSAGE_RENDERTARGET | D3DUSAGE_DEPTHSTENCIL)


def _overlap(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def stretch_rect(src, pSourceRect, dst, pDestRect, Filter, *, in_scene: bool = False,
                 can_stretch_from_textures: bool = True):
    """IDirect3DDevice9::StretchRect (see the module docstring). `in_scene` is whether the
    device is between BeginScene and EndScene (depth-stencil copies are refused there);
    `can_stretch_from_textures` is the caps' D3DDEVCAPS2_CAN_STRETCHRECT_FROM_TEXTURES."""
    where = "IDirect3DDevice9.StretchRect"
    src = _surface(where, "pSourceSurface", src)
    dst = _surface(where, "pDestSurface", dst)
    filt = check_uint(where, "Filter", Filter)
    if filt not in (D3DTEXF_NONE, D3DTEXF_POINT, D3DTEXF_LINEAR):
        raise InvalidCallError(f"{where}: Filter {filt} must be D3DTEXF_NONE, POINT or LINEAR")
    _pool(where, "pSourceSurface", src, D3DPOOL_DEFAULT)
    _pool(where, "pDestSurface", dst, D3DPOOL_DEFAULT)
    _not_locked(where, "pSourceSurface", src)
    _not_locked(where, "pDestSurface", dst)
    sm, dm = src.memory, dst.memory
    if src._usage & D3DUSAGE_DEPTHSTENCIL or dst._usage & D3DUSAGE_DEPTHSTENCIL:
        _check_depth_stretch(where, src, pSourceRect, dst, pDestRect, filt, in_scene)
        dm.bits[...] = sm.bits
        dm.touch()
        return 0
    sr = rect_arg(where, "pSourceRect", pSourceRect, sm.width, sm.height)
    dr = rect_arg(where, "pDestRect", pDestRect, dm.width, dm.height)
    sw, sh, dw, dh = sr[2] - sr[0], sr[3] - sr[1], dr[2] - dr[0], dr[3] - dr[1]
    if not (sw and sh and dw and dh):
        raise InvalidCallError(f"{where}: empty rects cannot be stretched (source {sw}×{sh}, "
                               f"destination {dw}×{dh})")
    if src is dst and _overlap(sr, dr):
        raise InvalidCallError(f"{where}: the source and destination rects of one surface overlap")
    same_size = (sw, sh) == (dw, dh)
    if dst._usage & D3DUSAGE_RENDERTARGET:
        if isinstance(src, LevelSurface) and not src._usage & D3DUSAGE_RENDERTARGET \
                and not can_stretch_from_textures:
            raise InvalidCallError(f"{where}: the device cannot StretchRect from textures "
                                   f"(D3DDEVCAPS2_CAN_STRETCHRECT_FROM_TEXTURES)")
        if not stretch_conversion_supported(src._format, dst._format):
            raise InvalidCallError(f"{where}: {format_name(src._format)} cannot be converted to "
                                   f"{format_name(dst._format)} (CheckDeviceFormatConversion)")
    elif _is_offscreen_plain(dst):
        if not _is_offscreen_plain(src) or src._format != dst._format or not same_size:
            raise InvalidCallError(f"{where}: into an offscreen plain surface only from an offscreen "
                                   f"plain surface of the same format, without stretching")
    else:
        raise InvalidCallError(f"{where}: pDestSurface must be a render target or an offscreen "
                               f"plain surface (a texture level needs D3DUSAGE_RENDERTARGET)")
    if src._format == dst._format and same_size:
        block = _block(src._format)
        rect_arg(where, "pSourceRect", sr, sm.width, sm.height, block)
        rect_arg(where, "pDestRect", dr, dm.width, dm.height, block)
        _byte_region(dm, *dr)[...] = _byte_region(sm, *sr)
        dm.touch()
        return 0
    rgba = _read_rect(sm, *sr)
    if not same_size:
        rgba = resample_linear(rgba, dw, dh) if filt == D3DTEXF_LINEAR else resample_point(rgba, dw, dh)
    info = format_info(dst._format)
    dm.bits[dr[1]:dr[3], dr[0] * info.bytes_per_pixel:dr[2] * info.bytes_per_pixel] = \
        pack_rgba(dst._format, rgba)
    dm.touch()
    return 0


def _read_rect(mem: SurfaceMemory, left: int, top: int, right: int, bottom: int) -> np.ndarray:
    """Float RGBA of pixels [left, right) × [top, bottom); a DXT source is decoded in whole
    blocks and then cut to the rect, so any rect works."""
    bw, bh = _block(mem.format)
    x0, y0 = left - left % bw, top - top % bh
    x1, y1 = min(-(-right // bw) * bw, mem.width), min(-(-bottom // bh) * bh, mem.height)
    rgba = unpack_rgba(mem.format, _byte_region(mem, x0, y0, x1, y1), x1 - x0, y1 - y0)
    return rgba[top - y0:bottom - y0, left - x0:right - x0]


def _check_depth_stretch(where, src, pSourceRect, dst, pDestRect, filt, in_scene) -> None:
    if not (src._usage & D3DUSAGE_DEPTHSTENCIL and dst._usage & D3DUSAGE_DEPTHSTENCIL):
        raise InvalidCallError(f"{where}: depth-stencil surfaces can only be copied to depth-stencil "
                               f"surfaces")
    if pSourceRect is not None or pDestRect is not None:
        raise InvalidCallError(f"{where}: depth-stencil copies take whole surfaces (rects must be NULL)")
    sm, dm = src.memory, dst.memory
    if (sm.width, sm.height, sm.format) != (dm.width, dm.height, dm.format):
        raise InvalidCallError(f"{where}: depth-stencil copies need the same size and format")
    if filt != D3DTEXF_NONE:
        raise InvalidCallError(f"{where}: depth-stencil copies need Filter D3DTEXF_NONE")
    if in_scene:
        raise InvalidCallError(f"{where}: depth-stencil copies are not allowed inside "
                               f"BeginScene/EndScene")
    if src is dst:
        raise InvalidCallError(f"{where}: the source and destination are the same surface")


# -- ColorFill ----------------------------------------------------------------------------

def color_fill(surface, pRect, color):
    where = "IDirect3DDevice9.ColorFill"
    s = _surface(where, "pSurface", surface)
    _pool(where, "pSurface", s, D3DPOOL_DEFAULT)
    if s._usage & D3DUSAGE_DEPTHSTENCIL:
        raise InvalidCallError(f"{where}: pSurface is a depth-stencil surface (use Clear)")
    if isinstance(s, LevelSurface) and not s._usage & D3DUSAGE_RENDERTARGET:
        raise InvalidCallError(f"{where}: a texture level can only be filled when the texture is a "
                               f"render target")
    _not_locked(where, "pSurface", s)
    color = check_uint(where, "color", color)
    m = s.memory
    left, top, right, bottom = rect_arg(where, "pRect", pRect, m.width, m.height, _block(m.format))
    try:
        pixel = np.frombuffer(pack_d3dcolor_fill(m.format, color), dtype=np.uint8)
    except InvalidCallError:
        raise InvalidCallError(f"{where}: {format_name(m.format)} surfaces cannot be filled with a "
                               f"colour (only colour, luminance and float formats can)") from None
    bpp = pixel.size
    if right > left and bottom > top:
        m.bits[top:bottom, left * bpp:right * bpp] = np.tile(pixel, right - left)
        m.touch()
    return 0
