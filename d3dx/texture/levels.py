"""Texture levels as float RGBA, through the public API: reading, writing, mip generation.

A level is addressed by (face, level): face is a D3DCUBEMAP_FACES value for cube textures
and 0 otherwise.  Pixels travel as float64 RGBA ``(depth, height, width, 4)`` (depth 1 for
surfaces), decoded and encoded by :mod:`pyd3d9.formats`.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import D3DLOCK_READONLY, D3DRTYPE_CUBETEXTURE, D3DRTYPE_VOLUMETEXTURE
from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import pack_rgba, surface_shape, unpack_rgba

from .access import read_surface, write_surface

__all__ = ["faces_of", "level_desc", "read_level", "write_level", "read_level_raw",
           "write_level_raw"]


def faces_of(texture) -> range:
    """The face indices of `texture`: six for a cube map, one otherwise."""
    return range(6) if texture.GetType() == D3DRTYPE_CUBETEXTURE else range(1)


def level_desc(texture, level: int) -> tuple[int, int, int, int]:
    """(format, width, height, depth) of a level."""
    desc = texture.GetLevelDesc(level)
    depth = getattr(desc, "Depth", 1) if texture.GetType() == D3DRTYPE_VOLUMETEXTURE else 1
    return desc.Format, desc.Width, desc.Height, depth


def _surface(texture, face: int, level: int):
    if texture.GetType() == D3DRTYPE_CUBETEXTURE:
        return texture.GetCubeMapSurface(face, level)
    return texture.GetSurfaceLevel(level)


def read_level_raw(where: str, texture, face: int, level: int) -> np.ndarray:
    """A tight copy of a level's memory: (rows, row bytes), or (depth, rows, row bytes)."""
    if texture.GetType() == D3DRTYPE_VOLUMETEXTURE:
        fmt, w, h, d = level_desc(texture, level)
        rows, row_bytes = surface_shape(fmt, w, h)
        try:
            box = texture.LockBox(level, None, D3DLOCK_READONLY)
        except InvalidCallError as exc:
            raise InvalidCallError(f"{where}: the volume texture cannot be locked ({exc.message})"
                                   ) from None
        try:
            return np.ascontiguousarray(box.pBits[:d, :rows, :row_bytes])
        finally:
            texture.UnlockBox(level)
    surface = _surface(texture, face, level)
    try:
        return read_surface(where, surface)
    finally:
        surface.Release()


def write_level_raw(where: str, texture, face: int, level: int, bits: np.ndarray) -> None:
    """Replace a whole level's memory by `bits` (the layout of :func:`read_level_raw`)."""
    fmt, w, h, d = level_desc(texture, level)
    rows, row_bytes = surface_shape(fmt, w, h)
    if texture.GetType() == D3DRTYPE_VOLUMETEXTURE:
        try:
            box = texture.LockBox(level, None, 0)
        except InvalidCallError as exc:
            raise InvalidCallError(f"{where}: the volume texture cannot be locked ({exc.message})"
                                   ) from None
        try:
            box.pBits[:d, :rows, :row_bytes] = bits.reshape(d, rows, row_bytes)
        finally:
            texture.UnlockBox(level)
        return
    surface = _surface(texture, face, level)
    try:
        def copy(target):
            target[:rows, :row_bytes] = bits.reshape(rows, row_bytes)
        write_surface(where, surface, (0, 0, w, h), copy)
    finally:
        surface.Release()


def read_level(where: str, texture, face: int, level: int) -> np.ndarray:
    """A level's texels as float64 RGBA (depth, height, width, 4)."""
    fmt, w, h, d = level_desc(texture, level)
    raw = read_level_raw(where, texture, face, level)
    if raw.ndim == 2:
        raw = raw[None]
    return np.stack([unpack_rgba(fmt, raw[z], w, h) for z in range(d)]).astype(np.float64)


def write_level(where: str, texture, face: int, level: int, rgba: np.ndarray) -> None:
    """Encode float RGBA (depth, height, width, 4) into a whole level."""
    fmt, w, h, d = level_desc(texture, level)
    rgba = np.asarray(rgba, dtype=np.float32)
    packed = np.stack([pack_rgba(fmt, rgba[z]) for z in range(d)])
    write_level_raw(where, texture, face, level, packed if d > 1 or
                    texture.GetType() == D3DRTYPE_VOLUMETEXTURE else packed[0])
