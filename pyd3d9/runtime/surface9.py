"""IDirect3DSurface9: one 2D image in real memory, and its locking rules.

Three kinds of surface share this class (spec §1, §12.16):

- *standalone* surfaces (CreateRenderTarget, CreateDepthStencilSurface,
  CreateOffscreenPlainSurface): ordinary device children at refcount 1, container = device;
- *implicit* surfaces (back buffers, the auto depth-stencil surface), made by
  :func:`create_implicit_surface`: they live at refcount 0 and lend their count to the
  device (``com.ImplicitMixin``); the device destroys them;
- *levels* of a texture or faces of a cube texture: sub-objects that share their
  container's refcount (``com.SubObjectMixin``); made by the texture modules.

``LockRect`` hands out a ``D3DLOCKED_RECT`` whose ``pBits`` is a numpy ``uint8`` view of the
surface memory (a `pyd3d9.memory.LockedBytes`: assigning bytes or any numpy array of the
region's byte size copies its bytes, like memcpy), shape ``(rows, n)``, row stride ``Pitch``: for a whole-surface lock it is the
full ``(rows, Pitch)`` array; for a sub-rect it is ``bits[top:bottom, left*bpp:]``, so that
``pBits[y, x*bpp]`` is pixel (left+x, top+y) and its rows are ``Pitch - left*bpp`` bytes long
(shorter than Pitch; in C the row would run on into the next one). DXT surfaces lock in block
rows and block columns. A READONLY lock gives a read-only view. numpy cannot revoke a view,
so writing through ``pBits`` after ``UnlockRect`` still reaches the memory; in D3D9 that is
undefined behaviour and here it is not detected. The lock state drives the API rules (a
second lock, an unlock without lock, drawing with a locked resource).

Lockability (spec §3): DEFAULT-pool texture levels only when DYNAMIC; render targets only
when created Lockable (back buffers: D3DPRESENTFLAG_LOCKABLE_BACKBUFFER); depth-stencil
surfaces only in the *_LOCKABLE formats; offscreen plain surfaces and MANAGED / SYSTEMMEM /
SCRATCH resources always.

Python conveniences (not in D3D9): ``save_png(path)`` writes the surface as a PNG (through
:func:`pyd3d9.formats.save_png`), ``to_rgba()`` returns it as float32 RGBA, ``locked(pRect,
Flags)`` is LockRect/UnlockRect as a context manager (textures, volumes and buffers have the
same with their own arguments); GetDC returns a
:class:`SurfaceDC` (a Pillow image and ImageDraw) in place of an HDC.
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..com import ImplicitMixin, IUnknown, SubObjectMixin
from ..constants import (D3DFMT_A1R5G5B5, D3DFMT_A8R8G8B8, D3DFMT_R5G6B5, D3DFMT_R8G8B8,
                         D3DFMT_X1R5G5B5, D3DFMT_X8R8G8B8, D3DLOCK_READONLY, D3DPOOL_DEFAULT,
                         D3DPOOL_MANAGED, D3DPOOL_SCRATCH, D3DRTYPE_SURFACE, D3DUSAGE_DEPTHSTENCIL,
                         D3DUSAGE_RENDERTARGET)
from ..errors import InvalidCallError
from ..formats.descriptors import format_info, surface_shape
from ..formats.image import image_to_rgba, save_png, surface_to_image
from ..formats.pack import pack_rgba, unpack_rgba
from ..memory import SurfaceMemory, locked_bytes
from ..structs import D3DLOCKED_RECT, D3DSURFACE_DESC, as_index
from .device_states import bool_arg
from .resource9 import (IDirect3DResource9, check_extent, check_format_supported, check_lock_flags,
                        check_pool, check_scratch_format, check_uint)

__all__ = ["IDirect3DSurface9", "LevelSurface", "create_implicit_surface", "create_render_target",
           "create_depth_stencil_surface", "create_offscreen_plain_surface",
           "allocate_surface_memory", "rect_arg", "lock_rect_arg", "SurfaceDC"]


def allocate_surface_memory(fmt: int, width: int, height: int) -> SurfaceMemory:
    """Zeroed memory for a `width` × `height` surface of `fmt`, pitch without padding."""
    rows, pitch = surface_shape(fmt, width, height)
    return SurfaceMemory.allocate(fmt, width, height, pitch, rows)


def _side(rect, names):
    for name in names:
        if hasattr(rect, name):
            return getattr(rect, name)
    raise AttributeError(names[0])


def rect_arg(where: str, name: str, rect, width: int, height: int,
             block: tuple[int, int] = (1, 1)) -> tuple[int, int, int, int]:
    """`rect` (RECT, D3DRECT or a 4-sequence; None = the whole surface) as (l, t, r, b).

    D3D9's rule (Wine's tests on Windows): 0 ≤ left ≤ right ≤ width and 0 ≤ top ≤ bottom ≤
    height (empty rects are valid here; LockRect refuses them, see `lock_rect_arg`); for
    block formats (DXT) left/top must be multiples of
    the block size and right/bottom too unless they are the surface edge.
    """
    if rect is None:
        return 0, 0, width, height
    try:
        if hasattr(rect, "left") or hasattr(rect, "x1"):
            sides = (_side(rect, ("left", "x1")), _side(rect, ("top", "y1")),
                     _side(rect, ("right", "x2")), _side(rect, ("bottom", "y2")))
        else:
            sides = tuple(rect)
            if len(sides) != 4:
                raise ValueError
    except (AttributeError, TypeError, ValueError):
        raise InvalidCallError(f"{where}: {name} must be a RECT (left, top, right, bottom) or "
                               f"None, got {rect!r}") from None
    for side in sides:
        if as_index(side) is None:
            raise InvalidCallError(f"{where}: {name} has a non-integer side: {rect!r}")
    left, top, right, bottom = (as_index(s) for s in sides)
    if not (0 <= left <= right <= width and 0 <= top <= bottom <= height):
        raise InvalidCallError(f"{where}: {name} ({left}, {top}, {right}, {bottom}) must satisfy "
                               f"0 ≤ left ≤ right ≤ {width} and 0 ≤ top ≤ bottom ≤ {height}")
    bw, bh = block
    if bw > 1 or bh > 1:
        if (left % bw or top % bh or (right % bw and right != width)
                or (bottom % bh and bottom != height)):
            raise InvalidCallError(f"{where}: {name} ({left}, {top}, {right}, {bottom}) of a "
                                   f"block-compressed surface must be aligned to {bw}×{bh} blocks")
    return left, top, right, bottom


def lock_rect_arg(where: str, rect, width: int, height: int,
                  block: tuple[int, int] = (1, 1)) -> tuple[int, int, int, int]:
    """The `pRect` of a LockRect: the rules of :func:`rect_arg`, and the rect must not be
    empty (right > left, bottom > top). D3D9 refuses a degenerate lock rect with
    INVALIDCALL and leaves the surface unlocked."""
    left, top, right, bottom = rect_arg(where, "pRect", rect, width, height, block)
    if right <= left or bottom <= top:
        raise InvalidCallError(f"{where}: pRect ({left}, {top}, {right}, {bottom}) is empty; a "
                               f"lock rect needs right > left and bottom > top")
    return left, top, right, bottom


class IDirect3DSurface9(IDirect3DResource9):
    """A surface; see the module docstring for its kinds and rules."""

    _interfaces = ("IDirect3DSurface9",)
    _rtype = D3DRTYPE_SURFACE
    _iface = "IDirect3DSurface9"

    #: True only for the levels of 2D textures (spec §12.17).
    _unlock_when_unlocked_ok = False

    def __init__(self, device, memory: SurfaceMemory, pool: int, usage: int, *,
                 lock_refusal: str | None, container=None, multisample: tuple[int, int] = (0, 0),
                 initial_refcount: int = 1):
        super().__init__(device, pool, usage, memory.format, memory.bits.nbytes, initial_refcount)
        self._init_surface(memory, lock_refusal, container if container is not None else device,
                           multisample)

    def _init_surface(self, memory, lock_refusal, container, multisample) -> None:
        """`lock_refusal` is None for a lockable surface, else why LockRect must fail."""
        self.memory = memory
        self._lock_refusal = lock_refusal
        self._container = container
        self._multisample = multisample
        self._dc = None
        self._lock_writes = False

    # -- IDirect3DSurface9 -------------------------------------------------------------
    def GetContainer(self, riid):
        """Get the object that contains the surface.

        HRESULT GetContainer(REFIID riid, void** ppContainer);

        Python: the out-parameter ppContainer is the return value.

        The texture (for a level) or the device / swap chain, AddRef'd; E_NOINTERFACE when the
        container does not implement `riid`.
        """
        return self._container.QueryInterface(riid)

    def GetDesc(self):
        """Describe the surface: format, type, usage, pool, multisampling and size.

        HRESULT GetDesc(D3DSURFACE_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DSURFACE_DESC).
        """
        m = self.memory
        return D3DSURFACE_DESC(Format=self._format, Type=D3DRTYPE_SURFACE, Usage=self._usage,
                               Pool=self._pool, MultiSampleType=self._multisample[0],
                               MultiSampleQuality=self._multisample[1], Width=m.width,
                               Height=m.height)

    def LockRect(self, pRect, Flags):
        """Lock a rectangle of the surface for CPU access.

        HRESULT LockRect(D3DLOCKED_RECT* pLockedRect, CONST RECT* pRect, DWORD Flags);

        Python: the out-parameter pLockedRect is the return value: a D3DLOCKED_RECT whose .Pitch is
        the row pitch in bytes and whose .pBits is a uint8 numpy array of shape (rows, Pitch)
        aliasing the surface memory from the rect's first byte (writable unless D3DLOCK_READONLY).
        pRect None locks the whole surface. Rows are the block rows for DXT formats.
        """
        where = f"{self._iface}.LockRect"
        flags = check_lock_flags(where, Flags, dynamic=self._dynamic, buffer=False)
        self._check_lockable(where)
        if self._locked:
            raise InvalidCallError(f"{where}: the surface is already locked (UnlockRect it first)")
        if self._dc is not None:
            raise InvalidCallError(f"{where}: the surface has a DC out (ReleaseDC it first)")
        m = self.memory
        info = format_info(self._format)
        left, top, right, bottom = lock_rect_arg(where, pRect, m.width, m.height,
                                                 (info.block_width, info.block_height))
        readonly = bool(flags & D3DLOCK_READONLY)
        bits = locked_bytes(m.bits[top // info.block_height:-(-bottom // info.block_height),
                                   (left // info.block_width) * info.block_bytes:], readonly)
        self._locked = True
        self._lock_writes = not readonly
        self._on_lock()
        return D3DLOCKED_RECT(Pitch=m.pitch, pBits=bits)

    def UnlockRect(self):
        """Unlock the surface locked with LockRect.

        HRESULT UnlockRect();

        Python: returns D3D_OK. The pBits array is not revoked (numpy cannot), but writes through
        it after UnlockRect are outside the D3D9 contract.
        """
        if not self._locked:
            if self._unlock_when_unlocked_ok:
                return 0
            raise InvalidCallError(f"{self._iface}.UnlockRect: the surface is not locked")
        self._locked = False
        if self._lock_writes:
            self.memory.touch()        # a writable lock may have changed the bytes
        self._on_unlock()
        return 0

    def GetDC(self):
        """Get a GDI device context for drawing on the surface.

        HRESULT GetDC(HDC* phdc);

        Python: the out-parameter phdc is the return value.

        A Python stand-in for an HDC: a :class:`SurfaceDC` holding a Pillow image of the
        surface and an ImageDraw on it; ReleaseDC writes the image back.

        As in D3D9 only the GDI-compatible formats work (R5G6B5, X1R5G5B5, A1R5G5B5, R8G8B8,
        X8R8G8B8, A8R8G8B8), the surface must not be locked, and it counts as locked until
        ReleaseDC.
        """
        where = f"{self._iface}.GetDC"
        if self._format not in _DC_FORMATS:
            raise InvalidCallError(f"{where}: {format_info(self._format).name} is not a GDI "
                                   f"format (R5G6B5, X1R5G5B5, A1R5G5B5, R8G8B8, X8R8G8B8, A8R8G8B8)")
        if self._locked or self._dc is not None:
            raise InvalidCallError(f"{where}: the surface is locked or already has a DC out")
        m = self.memory
        self._dc = SurfaceDC(surface_to_image(self._format, m.bits, m.width, m.height))
        return self._dc

    def ReleaseDC(self, hdc):
        """Release the device context from GetDC, writing its drawing into the surface.

        HRESULT ReleaseDC(HDC hdc);

        Python: hdc is the object GetDC returned. Returns D3D_OK.
        """
        where = f"{self._iface}.ReleaseDC"
        if self._dc is None or hdc is not self._dc:
            raise InvalidCallError(f"{where}: hdc is not the DC GetDC returned for this surface")
        m = self.memory
        m.bits[:, :m.width * format_info(self._format).bytes_per_pixel] = pack_rgba(
            self._format, image_to_rgba(self._dc.image)).reshape(m.height, -1)
        m.touch()
        self._dc = None
        return 0

    # -- Python conveniences -----------------------------------------------------------
    @contextlib.contextmanager
    def locked(self, pRect=None, Flags=0):
        """``with surface.locked(rect, flags) as lr:`` — LockRect, then UnlockRect on exit."""
        lr = self.LockRect(pRect, Flags)
        try:
            yield lr
        finally:
            self.UnlockRect()

    def save_png(self, path) -> None:
        """Write the surface to a PNG file (what a sampler would read, 8 bits per channel)."""
        m = self.memory
        save_png(path, self._format, m.bits, m.width, m.height)

    def to_rgba(self) -> np.ndarray:
        """The surface as float32 ``(h, w, 4)`` RGBA, as a sampler reads it."""
        m = self.memory
        return unpack_rgba(self._format, m.bits, m.width, m.height)

    # -- rules -----------------------------------------------------------------------------
    def _check_lockable(self, where: str) -> None:
        if self._lock_refusal:
            raise InvalidCallError(f"{where}: {self._lock_refusal}")

    def _on_lock(self) -> None:
        """Hook for containers (textures track which levels are locked)."""

    def _on_unlock(self) -> None:
        """Hook for containers (textures track which levels are locked)."""

    def _leak_detail(self) -> str:
        m = self.memory
        return f"{m.width}x{m.height} {self._format_label()}"


_DC_FORMATS = frozenset((D3DFMT_R5G6B5, D3DFMT_X1R5G5B5, D3DFMT_A1R5G5B5, D3DFMT_R8G8B8,
                         D3DFMT_X8R8G8B8, D3DFMT_A8R8G8B8))


class SurfaceDC:
    """What GetDC returns: `image` (a Pillow image of the surface) and `draw` (an ImageDraw).
    Draw with Pillow, then pass it to ReleaseDC to write the pixels back."""

    def __init__(self, image):
        from PIL import ImageDraw
        self.image = image
        self.draw = ImageDraw.Draw(image)


class _ImplicitSurface(ImplicitMixin, IDirect3DSurface9):
    """A back buffer or auto depth-stencil surface: refcount 0, owned by the device (or by
    its swap chain). A bound back buffer binds its swap chain too, so that releasing an
    additional swap chain whose back buffer is still a render target keeps both alive until
    the binding goes (the device's own swap chain is implicit and unaffected)."""

    def _chain(self):
        """The swap chain owning this back buffer, or None (auto depth-stencil: the device)."""
        c = self._container
        return c if "IDirect3DSwapChain9" in type(c)._all_interfaces() else None

    def _bind(self) -> None:
        super()._bind()
        if self._chain() is not None:
            self._chain()._bind()

    def _unbind(self) -> None:
        chain = self._chain()
        super()._unbind()
        if chain is not None:
            chain._unbind()

    def _release_memory(self) -> None:
        self._free_private()


class LevelSurface(SubObjectMixin, IDirect3DSurface9):
    """A mip level of a texture or a face level of a cube texture (shares its refcount)."""

    def __init__(self, texture, memory: SurfaceMemory, *, lock_refusal: str | None, unlock_ok: bool):
        IUnknown.__init__(self, 0)
        self._device = texture._device
        self._init_resource(texture._pool, texture._usage, memory.format, memory.bits.nbytes)
        self._init_surface(memory, lock_refusal, texture, (0, 0))
        self._unlock_when_unlocked_ok = unlock_ok

    def _on_lock(self) -> None:
        self._container._level_locked(self, True)

    def _on_unlock(self) -> None:
        self._container._level_locked(self, False)

    def _kill(self) -> None:
        """The texture was freed: the level dies with it."""
        self._free_private()
        self._freed = True


#: Why LockRect fails, per kind of surface (spec §3).
NOT_LOCKABLE_RT = ("the render target was not created lockable (CreateRenderTarget Lockable, or "
                   "D3DPRESENTFLAG_LOCKABLE_BACKBUFFER for back buffers)")
NOT_LOCKABLE_DEPTH = "{} is not a lockable depth format (only the *_LOCKABLE ones are)"


def _depth_refusal(fmt: int) -> str | None:
    info = format_info(fmt)
    return None if info.is_lockable_depth else NOT_LOCKABLE_DEPTH.format(info.name)


def create_implicit_surface(device, Width, Height, Format, Usage, *, lockable: bool = False,
                            container=None, MultiSample: int = 0, MultisampleQuality: int = 0):
    """A back buffer (Usage RENDERTARGET) or auto depth-stencil surface (Usage DEPTHSTENCIL),
    DEFAULT pool, at refcount 0 (spec §12.16). `lockable` is D3DPRESENTFLAG_LOCKABLE_BACKBUFFER
    for back buffers; depth surfaces are lockable exactly when their format is. `container` is
    what GetContainer answers (the swap chain; default the device). The caller (the device)
    has validated the present parameters."""
    where = "create_implicit_surface"
    width = check_uint(where, "Width", Width)
    height = check_uint(where, "Height", Height)
    if width == 0 or height == 0:
        raise InvalidCallError(f"{where}: Width and Height must be at least 1, got {width}×{height}")
    info = format_info(Format)
    if Usage & D3DUSAGE_DEPTHSTENCIL:
        refusal = _depth_refusal(info.id)
    else:
        refusal = None if lockable else NOT_LOCKABLE_RT
    ms = _check_multisample(where, MultiSample, MultisampleQuality)
    memory = allocate_surface_memory(info.id, width, height)
    return _ImplicitSurface(device, memory, D3DPOOL_DEFAULT, int(Usage), lock_refusal=refusal,
                            container=container, multisample=ms, initial_refcount=0)


# -- standalone surfaces (IDirect3DDevice9::Create*Surface / CreateRenderTarget) -----------

def _check_multisample(where: str, ms, quality) -> tuple[int, int]:
    """Only D3DMULTISAMPLE_NONE exists on the pyd3d9 devices (CheckDeviceMultiSampleType
    reports no other), and NONE has one quality level, 0."""
    ms = check_uint(where, "MultiSample", ms)
    quality = check_uint(where, "MultisampleQuality", quality)
    if ms != 0:
        raise InvalidCallError(f"{where}: MultiSample {ms} is not supported (only "
                               f"D3DMULTISAMPLE_NONE)")
    if quality != 0:
        raise InvalidCallError(f"{where}: MultisampleQuality {quality} must be below the 1 quality "
                               f"level D3DMULTISAMPLE_NONE has")
    return ms, quality


def _surface_extent(where: str, device, width, height) -> tuple[int, int]:
    caps = device._caps
    return (check_extent(where, "Width", width, caps.MaxTextureWidth),
            check_extent(where, "Height", height, caps.MaxTextureHeight))


def create_render_target(device, Width, Height, Format, MultiSample, MultisampleQuality, Lockable):
    """CreateRenderTarget: a DEFAULT-pool RENDERTARGET surface, lockable only if `Lockable`."""
    where = "IDirect3DDevice9.CreateRenderTarget"
    width, height = _surface_extent(where, device, Width, Height)
    fmt = check_format_supported(where, device, D3DUSAGE_RENDERTARGET, D3DRTYPE_SURFACE, Format)
    ms = _check_multisample(where, MultiSample, MultisampleQuality)
    refusal = None if bool_arg(where, "Lockable", Lockable) else NOT_LOCKABLE_RT
    return IDirect3DSurface9(device, allocate_surface_memory(fmt, width, height), D3DPOOL_DEFAULT,
                             D3DUSAGE_RENDERTARGET, lock_refusal=refusal, multisample=ms)


def create_depth_stencil_surface(device, Width, Height, Format, MultiSample, MultisampleQuality,
                                 Discard):
    """CreateDepthStencilSurface: DEFAULT pool, DEPTHSTENCIL usage; lockable exactly for the
    *_LOCKABLE formats. `Discard` is accepted and recorded (`_discard`): the contents after
    switching depth buffers are undefined anyway, and pyd3d9 keeps them."""
    where = "IDirect3DDevice9.CreateDepthStencilSurface"
    width, height = _surface_extent(where, device, Width, Height)
    fmt = check_format_supported(where, device, D3DUSAGE_DEPTHSTENCIL, D3DRTYPE_SURFACE, Format)
    ms = _check_multisample(where, MultiSample, MultisampleQuality)
    surface = IDirect3DSurface9(device, allocate_surface_memory(fmt, width, height), D3DPOOL_DEFAULT,
                                D3DUSAGE_DEPTHSTENCIL, lock_refusal=_depth_refusal(fmt), multisample=ms)
    surface._discard = bool_arg(where, "Discard", Discard)
    return surface


def create_offscreen_plain_surface(device, Width, Height, Format, Pool):
    """CreateOffscreenPlainSurface: pools DEFAULT, SYSTEMMEM or SCRATCH (MANAGED →
    INVALIDCALL); always lockable. SCRATCH takes any surface format and any size; the other
    pools need a supported format within the caps, and DXT sizes in whole 4×4 blocks."""
    where = "IDirect3DDevice9.CreateOffscreenPlainSurface"
    pool = check_pool(where, Pool)
    if pool == D3DPOOL_MANAGED:
        raise InvalidCallError(f"{where}: offscreen plain surfaces cannot be in D3DPOOL_MANAGED")
    if pool == D3DPOOL_SCRATCH:
        width = check_extent(where, "Width", Width, None)
        height = check_extent(where, "Height", Height, None)
        fmt = check_scratch_format(where, Format)
    else:
        width, height = _surface_extent(where, device, Width, Height)
        fmt = check_format_supported(where, device, 0, D3DRTYPE_SURFACE, Format)
        info = format_info(fmt)
        if width % info.block_width or height % info.block_height:
            raise InvalidCallError(f"{where}: a {info.name} surface must be a whole number of "
                                   f"{info.block_width}×{info.block_height} blocks, got "
                                   f"{width}×{height}")
    return IDirect3DSurface9(device, allocate_surface_memory(fmt, width, height), pool, 0,
                             lock_refusal=None)
