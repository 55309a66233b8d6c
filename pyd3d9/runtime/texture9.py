"""IDirect3DBaseTexture9, IDirect3DTexture9 and IDirect3DCubeTexture9, with their mip chains.

A texture owns one :class:`~pyd3d9.memory.SurfaceMemory` per level (per face and level for a
cube map) in `memory` (a :class:`~pyd3d9.memory.TextureMemory` the samplers read), and one
level surface object per level, made once and handed out by GetSurfaceLevel /
GetCubeMapSurface (AddRef'd: the texture's count goes up, the device's does not, spec §1).

Creation rules (spec §3, D3D9 docs): Levels 0 means the full chain (1 + floor(log2(max
dimension))), more than that is INVALIDCALL; a size of 0 or above the caps' MaxTextureWidth /
MaxTextureHeight is INVALIDCALL, and so is a non-power-of-two size when the caps have
D3DPTEXTURECAPS_POW2 (with NONPOW2CONDITIONAL only a one-level texture may be non-power-of-
two); the format must pass CheckDeviceFormat for the usage. MANAGED textures cannot be
RENDERTARGET, DEPTHSTENCIL or DYNAMIC; SYSTEMMEM and SCRATCH ones cannot be render targets or
depth-stencil; SCRATCH takes any format and size.

AUTOGENMIPMAP: Levels must be 0 or 1 and GetLevelCount reports 1; the sub-levels exist in
`memory` (the samplers can mip-map) but not through the API. They are rebuilt from level 0
(`downsample`, the formula in docs/pipeline-contract.md §12.1) when level 0
changed since the last build (its memory generation, `pyd3d9.memory`) or the filter type
changed: by GenerateMipSubLevels at once, else by the next draw with the texture bound
(`_refresh_sublevels`, called by the runtime's draw path) or the next read of `memory`. So
drawing into level 0 or locking it needs no extra call. A format whose CheckDeviceFormat
answer for AUTOGENMIPMAP is D3DOK_NOAUTOGEN (the palettized ones) gets level 0 only.
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..constants import (D3DPOOL_DEFAULT, D3DPOOL_MANAGED, D3DPOOL_SCRATCH,
                         D3DPTEXTURECAPS_CUBEMAP, D3DPTEXTURECAPS_CUBEMAP_POW2,
                         D3DPTEXTURECAPS_MIPCUBEMAP, D3DPTEXTURECAPS_MIPMAP,
                         D3DPTEXTURECAPS_NONPOW2CONDITIONAL, D3DPTEXTURECAPS_POW2,
                         D3DRTYPE_CUBETEXTURE, D3DRTYPE_TEXTURE,
                         D3DTEXF_ANISOTROPIC, D3DTEXF_GAUSSIANQUAD, D3DTEXF_LINEAR, D3DTEXF_NONE,
                         D3DTEXF_POINT,
                         D3DTEXF_PYRAMIDALQUAD, D3DUSAGE_AUTOGENMIPMAP, D3DUSAGE_DEPTHSTENCIL,
                         D3DUSAGE_DMAP, D3DUSAGE_DYNAMIC, D3DUSAGE_RENDERTARGET,
                         D3DUSAGE_SOFTWAREPROCESSING)
from ..errors import InvalidCallError
from ..format_support import autogen_supported
from ..formats.descriptors import full_mip_count, mip_dimension
from ..formats.pack import pack_rgba, unpack_rgba
from ..memory import TextureMemory
from .resource9 import (IDirect3DResource9, check_extent, check_format_supported, check_pool,
                        check_scratch_format, check_uint, check_usage)
from .surface9 import LevelSurface, allocate_surface_memory, rect_arg

__all__ = ["IDirect3DBaseTexture9", "IDirect3DTexture9", "IDirect3DCubeTexture9",
           "create_texture", "create_cube_texture", "TEXTURE_USAGES", "resolve_levels",
           "check_pool_usage", "check_texture_format", "check_pow2", "downsample"]

#: Usage bits a texture may be created with.
TEXTURE_USAGES = (D3DUSAGE_RENDERTARGET | D3DUSAGE_DEPTHSTENCIL | D3DUSAGE_DYNAMIC
                  | D3DUSAGE_AUTOGENMIPMAP | D3DUSAGE_DMAP | D3DUSAGE_SOFTWAREPROCESSING)
_TEXTURE_USAGE_NAMES = "RENDERTARGET, DEPTHSTENCIL, DYNAMIC, AUTOGENMIPMAP, DMAP, SOFTWAREPROCESSING"

_AUTOGEN_FILTERS = (D3DTEXF_POINT, D3DTEXF_LINEAR, D3DTEXF_ANISOTROPIC, D3DTEXF_PYRAMIDALQUAD,
                    D3DTEXF_GAUSSIANQUAD)

_NOT_LOCKABLE_DEFAULT = "a level of a D3DPOOL_DEFAULT texture can only be locked when it is DYNAMIC"


def check_pool_usage(where: str, pool: int, usage: int) -> None:
    """The pool/usage combinations D3D9 refuses (spec §3)."""
    if usage & D3DUSAGE_RENDERTARGET and usage & D3DUSAGE_DEPTHSTENCIL:
        raise InvalidCallError(f"{where}: Usage cannot be both RENDERTARGET and DEPTHSTENCIL")
    if pool == D3DPOOL_MANAGED and usage & (D3DUSAGE_RENDERTARGET | D3DUSAGE_DEPTHSTENCIL | D3DUSAGE_DYNAMIC):
        raise InvalidCallError(f"{where}: D3DPOOL_MANAGED resources cannot be RENDERTARGET, "
                               f"DEPTHSTENCIL or DYNAMIC")
    if pool != D3DPOOL_DEFAULT and usage & (D3DUSAGE_RENDERTARGET | D3DUSAGE_DEPTHSTENCIL):
        raise InvalidCallError(f"{where}: render targets and depth-stencil textures must be in "
                               f"D3DPOOL_DEFAULT")
    if pool != D3DPOOL_DEFAULT and pool != D3DPOOL_MANAGED and usage & D3DUSAGE_AUTOGENMIPMAP:
        raise InvalidCallError(f"{where}: D3DUSAGE_AUTOGENMIPMAP needs D3DPOOL_DEFAULT or MANAGED")


def _is_pow2(n: int) -> bool:
    return n & (n - 1) == 0


def resolve_levels(where: str, levels, usage: int, *sizes: int, mip_cap: bool,
                   fmt: int | None = None) -> tuple[int, int]:
    """(levels allocated, levels reported by GetLevelCount) for a Levels argument; `fmt` is
    the format of an AUTOGENMIPMAP texture (one that cannot autogen gets one level)."""
    levels = check_uint(where, "Levels", levels)
    full = full_mip_count(*sizes)
    if usage & D3DUSAGE_AUTOGENMIPMAP:
        if levels not in (0, 1):
            raise InvalidCallError(f"{where}: with D3DUSAGE_AUTOGENMIPMAP, Levels must be 0 or 1, "
                                   f"got {levels}")
        return (full if fmt is None or autogen_supported(fmt) else 1), 1
    if levels == 0:
        levels = full if mip_cap else 1
    if levels > full:
        raise InvalidCallError(f"{where}: Levels = {levels} is more than the {full} levels a "
                               f"{'×'.join(map(str, sizes))} chain has")
    if levels > 1 and not mip_cap:
        raise InvalidCallError(f"{where}: the device cannot mip-map this resource type (caps)")
    return levels, levels


def check_pow2(where: str, sizes: tuple[int, ...], levels: int, pow2: bool, conditional: bool) -> None:
    if not pow2 or all(_is_pow2(s) for s in sizes):
        return
    if conditional and levels == 1:
        return
    raise InvalidCallError(f"{where}: the device needs power-of-two sizes"
                           f"{' for mip-mapped textures' if conditional else ''}, got "
                           f"{'×'.join(map(str, sizes))}")


def check_texture_format(where: str, device, pool: int, usage: int, rtype: int, fmt) -> int:
    if pool == D3DPOOL_SCRATCH:   # any format
        return check_scratch_format(where, fmt)
    return check_format_supported(where, device, usage, rtype, fmt)


def downsample(rgba: np.ndarray, width: int, height: int, point: bool) -> np.ndarray:
    """The next mip level of float32 RGBA `rgba`, `width` × `height`: a 2×2 box in float32,
    columns first (``(a + b)·0.5`` of texels 2x and 2x + 1) then rows the same way; an axis of
    size 1 is kept; POINT keeps the top-left texel of each 2×2 block instead."""
    h, w = rgba.shape[:2]
    if point:
        return rgba[:2 * height:2 if h > 1 else 1, :2 * width:2 if w > 1 else 1][:height, :width]
    half = np.float32(0.5)
    if w > 1:
        rgba = (rgba[:, 0:2 * width:2] + rgba[:, 1:2 * width:2]) * half
    if h > 1:
        rgba = (rgba[0:2 * height:2] + rgba[1:2 * height:2]) * half
    return rgba


class IDirect3DBaseTexture9(IDirect3DResource9):
    """LOD, level count, autogen filter and mip generation, shared by all texture types."""

    _interfaces = ("IDirect3DBaseTexture9",)
    _iface = "IDirect3DBaseTexture9"

    def __init__(self, device, pool: int, usage: int, fmt: int, kind: str, faces: list,
                 reported_levels: int):
        """`faces[f][l]` is the SurfaceMemory (or VolumeMemory) of face f, level l."""
        nbytes = sum(m.bits.nbytes for face in faces for m in face)
        super().__init__(device, pool, usage, fmt, nbytes)
        self._memory = TextureMemory(kind, fmt, faces)
        self._reported_levels = reported_levels
        self._lod = 0
        # D3D9 starts AUTOGENMIPMAP textures at LINEAR and the others at NONE.
        self._autogen_filter = D3DTEXF_LINEAR if usage & D3DUSAGE_AUTOGENMIPMAP else D3DTEXF_NONE
        self._lock_count = 0
        self._autogen = bool(usage & D3DUSAGE_AUTOGENMIPMAP) and len(faces[0]) > 1
        # The level-0 generations the sub-levels were built from (new memory is all zero,
        # and so are the box averages of zero).
        self._built_from = self._top_generations()
        self._levels: list = []     # level objects, [face][level], set by subclasses

    @property
    def memory(self) -> TextureMemory:
        """What the samplers read; autogen sub-levels are brought up to date first."""
        self._refresh_sublevels()
        return self._memory

    def _refresh_sublevels(self) -> None:
        """Rebuild the hidden sub-levels of an AUTOGENMIPMAP texture if level 0 or the filter
        type changed since they were built (what a draw that binds the texture does first)."""
        if self._autogen and self._built_from != self._top_generations():
            self._generate_sublevels()

    # -- IDirect3DBaseTexture9 -----------------------------------------------------------
    def SetLOD(self, LODNew):
        """Set the most detailed level a managed texture uses.

        DWORD SetLOD(DWORD LODNew);

        Python: as in C.

        Returns the previous LOD. Only MANAGED textures honour it (others return 0); the
        value is clamped to the last level.
        """
        lod = check_uint(f"{self._iface}.SetLOD", "LODNew", LODNew)
        if self._pool != D3DPOOL_MANAGED:
            return 0
        old = self._lod
        self._lod = min(lod, self._reported_levels - 1)
        self._memory.lod = self._lod
        return old

    def GetLOD(self):
        """Get the most detailed level a managed texture uses.

        DWORD GetLOD();

        Python: as in C.
        """
        return self._lod

    def GetLevelCount(self):
        """Get the number of mipmap levels.

        DWORD GetLevelCount();

        Python: as in C (1 for an AUTOGENMIPMAP texture, whose sub-levels are hidden).
        """
        return self._reported_levels

    def SetAutoGenFilterType(self, FilterType):
        """Set the filter that generates the sub-levels of an AUTOGENMIPMAP texture.

        HRESULT SetAutoGenFilterType(D3DTEXTUREFILTERTYPE FilterType);

        Python: returns D3D_OK.

        Any mip-generation filter but NONE; stored for every texture, used by autogen ones.
        """
        where = f"{self._iface}.SetAutoGenFilterType"
        filt = check_uint(where, "FilterType", FilterType)
        if filt not in _AUTOGEN_FILTERS:
            raise InvalidCallError(f"{where}: FilterType {filt} is not a mip-generation filter "
                                   f"(POINT, LINEAR, ANISOTROPIC, PYRAMIDALQUAD, GAUSSIANQUAD)")
        if filt != self._autogen_filter:
            self._autogen_filter = filt
            self._built_from = None      # "dirties" the sub-levels: the next use rebuilds them
        return 0

    def GetAutoGenFilterType(self):
        """Get the mip-generation filter.

        D3DTEXTUREFILTERTYPE GetAutoGenFilterType();

        Python: as in C.
        """
        return self._autogen_filter

    def GenerateMipSubLevels(self):
        """Generate the sub-levels of an AUTOGENMIPMAP texture now.

        void GenerateMipSubLevels();

        Python: returns None, as the C method returns void.

        Rebuild the hidden sub-levels of an AUTOGENMIPMAP texture (nothing otherwise).
        """
        if self._autogen:
            self._generate_sublevels()
        return None

    # -- internals -----------------------------------------------------------------------
    def _top_generations(self) -> tuple:
        return tuple(face[0].generation for face in self._memory.levels)

    def _generate_sublevels(self) -> None:
        """Each sub-level from the level above it as stored: unpacked to float32 RGBA,
        `downsample`d, packed with the format's rule (UNORM rounding, DXT encoding)."""
        fmt = self._format
        point = self._autogen_filter == D3DTEXF_POINT
        for face in self._memory.levels:
            for above, mem in zip(face, face[1:]):
                rgba = unpack_rgba(fmt, above.bits, above.width, above.height)
                mem.bits[...] = pack_rgba(fmt, downsample(rgba, mem.width, mem.height, point))
                mem.touch()
        self._built_from = self._top_generations()

    def _level_locked(self, level, locked: bool) -> None:
        self._lock_count += 1 if locked else -1
        self._locked = self._lock_count > 0

    def _level(self, where: str, face: int, level) -> LevelSurface:
        level = check_uint(where, "Level", level)
        if level >= self._reported_levels:
            raise InvalidCallError(f"{where}: Level {level} does not exist (the texture has "
                                   f"{self._reported_levels})")
        return self._levels[face][level]

    def _level_lock_refusal(self) -> str | None:
        if self._pool == D3DPOOL_DEFAULT and not self._usage & D3DUSAGE_DYNAMIC:
            return _NOT_LOCKABLE_DEFAULT
        return None

    def _free(self) -> None:
        for face in self._levels:
            for level in face:
                level._kill()
        super()._free()

    def _leak_detail(self) -> str:
        top = self._memory.levels[0][0]
        n = self._reported_levels
        return f"{top.width}x{top.height} {self._format_label()} {n} level{'s' * (n != 1)}"


def _make_faces(fmt: int, width: int, height: int, levels: int, nfaces: int) -> list:
    return [[allocate_surface_memory(fmt, mip_dimension(width, i), mip_dimension(height, i))
             for i in range(levels)] for _ in range(nfaces)]


class IDirect3DTexture9(IDirect3DBaseTexture9):
    _interfaces = ("IDirect3DTexture9",)
    _rtype = D3DRTYPE_TEXTURE
    _iface = "IDirect3DTexture9"

    def __init__(self, device, width, height, levels, reported, usage, fmt, pool):
        super().__init__(device, pool, usage, fmt, "2d", _make_faces(fmt, width, height, levels, 1),
                         reported)
        refusal = self._level_lock_refusal()
        self._levels = [[LevelSurface(self, m, lock_refusal=refusal, unlock_ok=True)
                         for m in self._memory.levels[0][:reported]]]

    def GetLevelDesc(self, Level):
        """Describe one mipmap level.

        HRESULT GetLevelDesc(UINT Level, D3DSURFACE_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DSURFACE_DESC).
        """
        return self._level(f"{self._iface}.GetLevelDesc", 0, Level).GetDesc()

    def GetSurfaceLevel(self, Level):
        """Get the surface of one mipmap level.

        HRESULT GetSurfaceLevel(UINT Level, IDirect3DSurface9** ppSurfaceLevel);

        Python: the out-parameter ppSurfaceLevel is the return value (AddRef'd; the level shares
        the texture's reference count).
        """
        level = self._level(f"{self._iface}.GetSurfaceLevel", 0, Level)
        self.AddRef()
        return level

    def LockRect(self, Level, pRect, Flags):
        """Lock a rectangle of one mipmap level for CPU access.

        HRESULT LockRect(UINT Level, D3DLOCKED_RECT* pLockedRect, CONST RECT* pRect, DWORD Flags);

        Python: the out-parameter pLockedRect is the return value: a D3DLOCKED_RECT whose .Pitch is
        the row pitch in bytes and whose .pBits is a uint8 numpy array of shape (rows, Pitch)
        aliasing the level's memory from the rect's first byte (writable unless D3DLOCK_READONLY).
        pRect None locks the whole level.
        """
        return self._level(f"{self._iface}.LockRect", 0, Level).LockRect(pRect, Flags)

    def UnlockRect(self, Level):
        """Unlock a mipmap level locked with LockRect.

        HRESULT UnlockRect(UINT Level);

        Python: returns D3D_OK.
        """
        return self._level(f"{self._iface}.UnlockRect", 0, Level).UnlockRect()

    @contextlib.contextmanager
    def locked(self, Level=0, pRect=None, Flags=0):
        """``with tex.locked(level, rect, flags) as lr:`` — LockRect, then UnlockRect on exit."""
        lr = self.LockRect(Level, pRect, Flags)
        try:
            yield lr
        finally:
            self.UnlockRect(Level)

    def AddDirtyRect(self, pDirtyRect):
        """Mark a rectangle of the top level as changed, for UpdateTexture.

        HRESULT AddDirtyRect(CONST RECT* pDirtyRect);

        Python: pDirtyRect None marks the whole texture. Returns D3D_OK.

        Dirty regions only matter to UpdateTexture, which copies whole levels: validated, kept.
        """
        top = self._memory.levels[0][0]
        rect_arg(f"{self._iface}.AddDirtyRect", "pDirtyRect", pDirtyRect, top.width, top.height)
        return 0


class IDirect3DCubeTexture9(IDirect3DBaseTexture9):
    _interfaces = ("IDirect3DCubeTexture9",)
    _rtype = D3DRTYPE_CUBETEXTURE
    _iface = "IDirect3DCubeTexture9"

    def __init__(self, device, edge, levels, reported, usage, fmt, pool):
        super().__init__(device, pool, usage, fmt, "cube", _make_faces(fmt, edge, edge, levels, 6),
                         reported)
        refusal = self._level_lock_refusal()
        # spec §12.17: UnlockRect of an unlocked surface is OK only for 2D texture levels.
        self._levels = [[LevelSurface(self, m, lock_refusal=refusal, unlock_ok=False)
                         for m in face[:reported]] for face in self._memory.levels]

    def _face(self, where: str, face) -> int:
        face = check_uint(where, "FaceType", face)
        if face > 5:
            raise InvalidCallError(f"{where}: FaceType {face} is not a D3DCUBEMAP_FACES value (0-5)")
        return face

    def GetLevelDesc(self, Level):
        """Describe one mipmap level (the same for every face).

        HRESULT GetLevelDesc(UINT Level, D3DSURFACE_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DSURFACE_DESC).
        """
        return self._level(f"{self._iface}.GetLevelDesc", 0, Level).GetDesc()

    def GetCubeMapSurface(self, FaceType, Level):
        """Get the surface of one face at one mipmap level.

        HRESULT GetCubeMapSurface(D3DCUBEMAP_FACES FaceType, UINT Level,
            IDirect3DSurface9** ppCubeMapSurface);

        Python: the out-parameter ppCubeMapSurface is the return value (AddRef'd; it shares the
        texture's reference count).
        """
        where = f"{self._iface}.GetCubeMapSurface"
        level = self._level(where, self._face(where, FaceType), Level)
        self.AddRef()
        return level

    def LockRect(self, FaceType, Level, pRect, Flags):
        """Lock a rectangle of one face at one mipmap level.

        HRESULT LockRect(D3DCUBEMAP_FACES FaceType, UINT Level, D3DLOCKED_RECT* pLockedRect,
            CONST RECT* pRect, DWORD Flags);

        Python: the out-parameter pLockedRect is the return value: a D3DLOCKED_RECT whose .Pitch is
        the row pitch in bytes and whose .pBits is a uint8 numpy array of shape (rows, Pitch)
        aliasing the face's memory from the rect's first byte (writable unless D3DLOCK_READONLY).
        pRect None locks the whole face level.
        """
        where = f"{self._iface}.LockRect"
        return self._level(where, self._face(where, FaceType), Level).LockRect(pRect, Flags)

    def UnlockRect(self, FaceType, Level):
        """Unlock a face level locked with LockRect.

        HRESULT UnlockRect(D3DCUBEMAP_FACES FaceType, UINT Level);

        Python: returns D3D_OK.
        """
        where = f"{self._iface}.UnlockRect"
        return self._level(where, self._face(where, FaceType), Level).UnlockRect()

    @contextlib.contextmanager
    def locked(self, FaceType, Level=0, pRect=None, Flags=0):
        """``with cube.locked(face, level, rect, flags) as lr:`` — LockRect, then UnlockRect."""
        lr = self.LockRect(FaceType, Level, pRect, Flags)
        try:
            yield lr
        finally:
            self.UnlockRect(FaceType, Level)

    def AddDirtyRect(self, FaceType, pDirtyRect):
        """Mark a rectangle of one face as changed, for UpdateTexture.

        HRESULT AddDirtyRect(D3DCUBEMAP_FACES FaceType, CONST RECT* pDirtyRect);

        Python: pDirtyRect None marks the whole face. Returns D3D_OK.
        """
        where = f"{self._iface}.AddDirtyRect"
        self._face(where, FaceType)
        top = self._memory.levels[0][0]
        rect_arg(where, "pDirtyRect", pDirtyRect, top.width, top.height)
        return 0


def create_texture(device, Width, Height, Levels, Usage, Format, Pool):
    """IDirect3DDevice9::CreateTexture (see the module docstring for the rules)."""
    where = "IDirect3DDevice9.CreateTexture"
    pool = check_pool(where, Pool)
    usage = check_usage(where, Usage, TEXTURE_USAGES, _TEXTURE_USAGE_NAMES)
    check_pool_usage(where, pool, usage)
    caps = device._caps
    scratch = pool == D3DPOOL_SCRATCH
    width = check_extent(where, "Width", Width, None if scratch else caps.MaxTextureWidth)
    height = check_extent(where, "Height", Height, None if scratch else caps.MaxTextureHeight)
    fmt = check_texture_format(where, device, pool, usage, D3DRTYPE_TEXTURE, Format)
    levels, reported = resolve_levels(where, Levels, usage, width, height, fmt=fmt,
                                      mip_cap=scratch or bool(caps.TextureCaps & D3DPTEXTURECAPS_MIPMAP))
    if not scratch:
        check_pow2(where, (width, height), levels, bool(caps.TextureCaps & D3DPTEXTURECAPS_POW2),
                   bool(caps.TextureCaps & D3DPTEXTURECAPS_NONPOW2CONDITIONAL))
    return IDirect3DTexture9(device, width, height, levels, reported, usage, fmt, pool)


def create_cube_texture(device, EdgeLength, Levels, Usage, Format, Pool):
    """IDirect3DDevice9::CreateCubeTexture: needs D3DPTEXTURECAPS_CUBEMAP; power-of-two edges
    when the caps have CUBEMAP_POW2; mip levels need MIPCUBEMAP."""
    where = "IDirect3DDevice9.CreateCubeTexture"
    pool = check_pool(where, Pool)
    usage = check_usage(where, Usage, TEXTURE_USAGES, _TEXTURE_USAGE_NAMES)
    check_pool_usage(where, pool, usage)
    caps = device._caps
    scratch = pool == D3DPOOL_SCRATCH
    if not scratch and not caps.TextureCaps & D3DPTEXTURECAPS_CUBEMAP:
        raise InvalidCallError(f"{where}: the device has no cube maps (D3DPTEXTURECAPS_CUBEMAP)")
    edge = check_extent(where, "EdgeLength", EdgeLength, None if scratch else caps.MaxTextureWidth)
    fmt = check_texture_format(where, device, pool, usage, D3DRTYPE_CUBETEXTURE, Format)
    levels, reported = resolve_levels(where, Levels, usage, edge, edge, fmt=fmt,
                                      mip_cap=scratch or bool(caps.TextureCaps & D3DPTEXTURECAPS_MIPCUBEMAP))
    if not scratch:
        check_pow2(where, (edge,), levels, bool(caps.TextureCaps & D3DPTEXTURECAPS_CUBEMAP_POW2), False)
    return IDirect3DCubeTexture9(device, edge, levels, reported, usage, fmt, pool)
