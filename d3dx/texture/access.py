"""Reading and writing resource memory through the public D3D9 API only.

D3DX is a client of d3d9: it sees a surface through GetDesc and LockRect like any program.
A surface that cannot be locked (a DEFAULT-pool texture level that is not DYNAMIC, a render
target created without Lockable) is reached the way D3DX reaches it: written through a
SYSTEMMEM offscreen surface and UpdateSurface, read (render targets only) through
GetRenderTargetData.
"""

from __future__ import annotations

import contextlib

import numpy as np

from pyd3d9.constants import (D3DLOCK_READONLY, D3DPOOL_DEFAULT, D3DPOOL_SYSTEMMEM,
                              D3DUSAGE_RENDERTARGET)
from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import surface_shape
from pyd3d9.structs import POINT, RECT

__all__ = ["check_surface", "check_texture", "surface_bits", "read_surface", "write_surface"]


def check_surface(where: str, name: str, surface):
    """`surface` must be an IDirect3DSurface9 (NULL is D3DERR_INVALIDCALL)."""
    if surface is None:
        raise InvalidCallError(f"{where}: {name} is NULL")
    if not (hasattr(surface, "GetDesc") and hasattr(surface, "LockRect")
            and hasattr(surface, "GetContainer")):
        raise InvalidCallError(f"{where}: {name} must be an IDirect3DSurface9, got "
                               f"{type(surface).__name__}")
    return surface.GetDesc()


def check_texture(where: str, name: str, texture):
    """`texture` must be an IDirect3D(Cube|Volume)Texture9; returns its D3DRESOURCETYPE."""
    if texture is None:
        raise InvalidCallError(f"{where}: {name} is NULL")
    if not (hasattr(texture, "GetLevelCount") and hasattr(texture, "GetType")):
        raise InvalidCallError(f"{where}: {name} must be a texture, got {type(texture).__name__}")
    return texture.GetType()


def _tight(bits: np.ndarray, fmt: int, width: int, height: int) -> np.ndarray:
    rows, row_bytes = surface_shape(fmt, width, height)
    return np.ascontiguousarray(bits[:rows, :row_bytes])


def read_surface(where: str, surface) -> np.ndarray:
    """A copy of the whole surface's memory, uint8 ``(rows, row bytes)`` without padding."""
    desc = surface.GetDesc()
    try:
        locked = surface.LockRect(None, D3DLOCK_READONLY)
    except InvalidCallError:
        locked = None
    if locked is not None:
        try:
            return _tight(locked.pBits, desc.Format, desc.Width, desc.Height)
        finally:
            surface.UnlockRect()
    if not desc.Usage & D3DUSAGE_RENDERTARGET:
        raise InvalidCallError(f"{where}: the surface cannot be read: it is neither lockable "
                               f"(a DEFAULT-pool level without D3DUSAGE_DYNAMIC) nor a render "
                               f"target")
    device = surface.GetDevice()
    try:
        staging = device.CreateOffscreenPlainSurface(desc.Width, desc.Height, desc.Format,
                                                     D3DPOOL_SYSTEMMEM, None)
        try:
            device.GetRenderTargetData(surface, staging)
            return read_surface(where, staging)
        finally:
            staging.Release()
    finally:
        device.Release()


def write_surface(where: str, surface, rect: tuple[int, int, int, int], fill) -> None:
    """Call ``fill(bits)`` on the surface's whole memory (writable ``(rows, pitch)``) so that it
    writes the pixels of `rect` = (left, top, right, bottom); only that rect is kept.

    Lockable surfaces are locked; others are filled in a SYSTEMMEM copy whose rect is then
    copied with UpdateSurface.
    """
    desc = surface.GetDesc()
    try:
        locked = surface.LockRect(None, 0)
    except InvalidCallError:
        locked = None
    if locked is not None:
        try:
            fill(locked.pBits)
        finally:
            surface.UnlockRect()
        return
    if desc.Pool != D3DPOOL_DEFAULT:
        raise InvalidCallError(f"{where}: the destination surface cannot be locked")
    device = surface.GetDevice()
    try:
        staging = device.CreateOffscreenPlainSurface(desc.Width, desc.Height, desc.Format,
                                                     D3DPOOL_SYSTEMMEM, None)
        try:
            write_surface(where, staging, rect, fill)
            left, top, right, bottom = rect
            device.UpdateSurface(staging, RECT(left, top, right, bottom), surface,
                                 POINT(left, top))
        finally:
            staging.Release()
    finally:
        device.Release()


@contextlib.contextmanager
def surface_bits(where: str, surface):
    """Context manager: (desc, tight copy of the memory) — for functions that only read."""
    yield surface.GetDesc(), read_surface(where, surface)
