"""IDirect3DVolumeTexture9: a mip chain of volumes (3D textures).

Creation follows CreateTexture's rules (see :mod:`.texture9`) with the volume caps: the
device needs D3DPTEXTURECAPS_VOLUMEMAP, each extent is at most MaxVolumeExtent, power-of-two
extents when the caps have VOLUMEMAP_POW2, mip levels need MIPVOLUMEMAP. Volume textures
cannot be render targets, depth-stencil or AUTOGENMIPMAP (INVALIDCALL). Level n is
max(1, w>>n) × max(1, h>>n) × max(1, d>>n); a full chain has 1 + floor(log2(max extent))
levels.
"""

from __future__ import annotations

import contextlib

from ..constants import (D3DPOOL_SCRATCH, D3DPTEXTURECAPS_MIPVOLUMEMAP, D3DPTEXTURECAPS_VOLUMEMAP,
                         D3DPTEXTURECAPS_VOLUMEMAP_POW2, D3DRTYPE_VOLUMETEXTURE, D3DUSAGE_DYNAMIC,
                         D3DUSAGE_SOFTWAREPROCESSING)
from ..errors import InvalidCallError
from ..formats.descriptors import mip_dimension
from .resource9 import check_extent, check_pool, check_usage
from .texture9 import (IDirect3DBaseTexture9, check_pool_usage, check_pow2, check_texture_format,
                       resolve_levels)
from .volume9 import IDirect3DVolume9, allocate_volume_memory, box_arg

__all__ = ["IDirect3DVolumeTexture9", "create_volume_texture"]


class IDirect3DVolumeTexture9(IDirect3DBaseTexture9):
    _interfaces = ("IDirect3DVolumeTexture9",)
    _rtype = D3DRTYPE_VOLUMETEXTURE
    _iface = "IDirect3DVolumeTexture9"

    def __init__(self, device, width, height, depth, levels, usage, fmt, pool):
        chain = [allocate_volume_memory(fmt, mip_dimension(width, i), mip_dimension(height, i),
                                        mip_dimension(depth, i)) for i in range(levels)]
        super().__init__(device, pool, usage, fmt, "volume", [chain], levels)
        refusal = self._level_lock_refusal()
        self._levels = [[IDirect3DVolume9(self, m, refusal) for m in chain]]

    def GetLevelDesc(self, Level):
        """Describe one mipmap level.

        HRESULT GetLevelDesc(UINT Level, D3DVOLUME_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DVOLUME_DESC).
        """
        return self._level(f"{self._iface}.GetLevelDesc", 0, Level).GetDesc()

    def GetVolumeLevel(self, Level):
        """Get the volume of one mipmap level.

        HRESULT GetVolumeLevel(UINT Level, IDirect3DVolume9** ppVolumeLevel);

        Python: the out-parameter ppVolumeLevel is the return value (AddRef'd; it shares the
        texture's reference count).
        """
        level = self._level(f"{self._iface}.GetVolumeLevel", 0, Level)
        self.AddRef()
        return level

    def LockBox(self, Level, pBox, Flags):
        """Lock a box of one mipmap level for CPU access.

        HRESULT LockBox(UINT Level, D3DLOCKED_BOX* pLockedVolume, CONST D3DBOX* pBox, DWORD Flags);

        Python: the out-parameter pLockedVolume is the return value: a D3DLOCKED_BOX with
        .RowPitch, .SlicePitch and .pBits, a uint8 numpy array of shape (slices, rows, RowPitch)
        aliasing the level's memory from the box's first byte. pBox None locks the whole level.
        """
        return self._level(f"{self._iface}.LockBox", 0, Level).LockBox(pBox, Flags)

    def UnlockBox(self, Level):
        """Unlock a mipmap level locked with LockBox.

        HRESULT UnlockBox(UINT Level);

        Python: returns D3D_OK.
        """
        return self._level(f"{self._iface}.UnlockBox", 0, Level).UnlockBox()

    @contextlib.contextmanager
    def locked(self, Level=0, pBox=None, Flags=0):
        """``with vol.locked(level, box, flags) as lb:`` — LockBox, then UnlockBox on exit."""
        lb = self.LockBox(Level, pBox, Flags)
        try:
            yield lb
        finally:
            self.UnlockBox(Level)

    def AddDirtyBox(self, pDirtyBox):
        """Mark a box of the top level as changed, for UpdateTexture.

        HRESULT AddDirtyBox(CONST D3DBOX* pDirtyBox);

        Python: pDirtyBox None marks the whole texture. Returns D3D_OK.
        """
        top = self._memory.levels[0][0]
        box_arg(f"{self._iface}.AddDirtyBox", "pDirtyBox", pDirtyBox, top.width, top.height,
                top.depth)
        return 0

    def _leak_detail(self) -> str:
        top = self._memory.levels[0][0]
        n = self._reported_levels
        return (f"{top.width}x{top.height}x{top.depth} {self._format_label()} "
                f"{n} level{'s' * (n != 1)}")


def create_volume_texture(device, Width, Height, Depth, Levels, Usage, Format, Pool):
    """IDirect3DDevice9::CreateVolumeTexture."""
    where = "IDirect3DDevice9.CreateVolumeTexture"
    pool = check_pool(where, Pool)
    usage = check_usage(where, Usage, D3DUSAGE_DYNAMIC | D3DUSAGE_SOFTWAREPROCESSING,
                        "DYNAMIC, SOFTWAREPROCESSING (volumes cannot be render targets, depth-stencil "
                        "or AUTOGENMIPMAP)")
    check_pool_usage(where, pool, usage)
    caps = device._caps
    scratch = pool == D3DPOOL_SCRATCH
    if not scratch and not caps.TextureCaps & D3DPTEXTURECAPS_VOLUMEMAP:
        raise InvalidCallError(f"{where}: the device has no volume textures "
                               f"(D3DPTEXTURECAPS_VOLUMEMAP)")
    limit = None if scratch else caps.MaxVolumeExtent
    width = check_extent(where, "Width", Width, limit)
    height = check_extent(where, "Height", Height, limit)
    depth = check_extent(where, "Depth", Depth, limit)
    fmt = check_texture_format(where, device, pool, usage, D3DRTYPE_VOLUMETEXTURE, Format)
    levels, _ = resolve_levels(where, Levels, usage, width, height, depth,
                               mip_cap=scratch or bool(caps.TextureCaps & D3DPTEXTURECAPS_MIPVOLUMEMAP))
    if not scratch:
        pow2 = bool(caps.TextureCaps & D3DPTEXTURECAPS_VOLUMEMAP_POW2)
        check_pow2(where, (width, height, depth), levels, pow2, False)
    return IDirect3DVolumeTexture9(device, width, height, depth, levels, usage, fmt, pool)
