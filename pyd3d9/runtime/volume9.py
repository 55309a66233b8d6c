"""IDirect3DVolume9: one mip level of a volume texture, locked as a box.

``LockBox(pBox, Flags)`` returns ``D3DLOCKED_BOX(RowPitch, SlicePitch, pBits)`` where pBits is a
numpy ``uint8`` view of shape ``(depth, rows, n)``: the whole ``(depth, rows, RowPitch)`` array,
or for a sub-box ``bits[front:back, top:bottom, left*bpp:]`` (rows then shorter than RowPitch,
as for LockRect; DXT volumes lock in 4×4 blocks per slice). SlicePitch = RowPitch · rows.

A volume shares its texture's refcount (spec §1). D3D9's IDirect3DVolume9 has no priority,
PreLoad or GetType; pyd3d9's volume is built on the resource base and answers them anyway
(GetType = D3DRTYPE_VOLUME, priority 0), which no D3D9 program can notice.
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..com import IUnknown, SubObjectMixin
from ..constants import D3DLOCK_READONLY, D3DRTYPE_VOLUME
from ..errors import InvalidCallError
from ..formats.descriptors import format_info, surface_shape
from ..memory import VolumeMemory, locked_bytes
from ..structs import D3DLOCKED_BOX, D3DVOLUME_DESC, as_index
from .resource9 import IDirect3DResource9, check_lock_flags
from .surface9 import rect_arg

__all__ = ["IDirect3DVolume9", "allocate_volume_memory", "box_arg"]


def allocate_volume_memory(fmt: int, width: int, height: int, depth: int) -> VolumeMemory:
    rows, pitch = surface_shape(fmt, width, height)
    return VolumeMemory(fmt, width, height, depth, pitch, rows * pitch,
                        np.zeros((depth, rows, pitch), dtype=np.uint8))


def box_arg(where: str, name: str, box, width: int, height: int, depth: int,
            block: tuple[int, int] = (1, 1)) -> tuple[int, int, int, int, int, int]:
    """`box` (D3DBOX or a 6-sequence Left, Top, Right, Bottom, Front, Back; None = all) as a
    tuple, with the rect rules of :func:`rect_arg` and 0 ≤ Front ≤ Back ≤ depth."""
    if box is None:
        return 0, 0, width, height, 0, depth
    try:
        if hasattr(box, "Left"):
            sides = (box.Left, box.Top, box.Right, box.Bottom, box.Front, box.Back)
        else:
            sides = tuple(box)
            if len(sides) != 6:
                raise ValueError
    except (AttributeError, TypeError, ValueError):
        raise InvalidCallError(f"{where}: {name} must be a D3DBOX (Left, Top, Right, Bottom, Front, "
                               f"Back) or None, got {box!r}") from None
    left, top, right, bottom = rect_arg(where, name, sides[:4], width, height, block)
    front, back = sides[4:]
    for side in (front, back):
        if as_index(side) is None:
            raise InvalidCallError(f"{where}: {name} has a non-integer side: {box!r}")
    front, back = as_index(front), as_index(back)
    if not 0 <= front <= back <= depth:
        raise InvalidCallError(f"{where}: {name} Front {front} / Back {back} must satisfy "
                               f"0 ≤ Front ≤ Back ≤ {depth}")
    return left, top, right, bottom, front, back


class IDirect3DVolume9(SubObjectMixin, IDirect3DResource9):
    _interfaces = ("IDirect3DVolume9",)
    _rtype = D3DRTYPE_VOLUME
    _iface = "IDirect3DVolume9"

    def __init__(self, texture, memory: VolumeMemory, lock_refusal: str | None):
        IUnknown.__init__(self, 0)
        self._device = texture._device
        self._init_resource(texture._pool, texture._usage, memory.format, memory.bits.nbytes)
        self._container = texture
        self.memory = memory
        self._lock_refusal = lock_refusal
        self._lock_writes = False

    def GetContainer(self, riid):
        """Get the volume texture that contains this level.

        HRESULT GetContainer(REFIID riid, void** ppContainer);

        Python: the out-parameter ppContainer is the return value (AddRef'd); E_NOINTERFACE when
        the container does not implement riid.
        """
        return self._container.QueryInterface(riid)

    def GetDesc(self):
        """Describe the volume: format, type, usage, pool and size.

        HRESULT GetDesc(D3DVOLUME_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DVOLUME_DESC).
        """
        m = self.memory
        return D3DVOLUME_DESC(Format=self._format, Type=D3DRTYPE_VOLUME, Usage=self._usage,
                              Pool=self._pool, Width=m.width, Height=m.height, Depth=m.depth)

    def LockBox(self, pBox, Flags):
        """Lock a box of the volume for CPU access.

        HRESULT LockBox(D3DLOCKED_BOX* pLockedVolume, CONST D3DBOX* pBox, DWORD Flags);

        Python: the out-parameter pLockedVolume is the return value: a D3DLOCKED_BOX with
        .RowPitch, .SlicePitch and .pBits, a uint8 numpy array of shape (slices, rows, RowPitch)
        aliasing the memory from the box's first byte. pBox None locks the whole volume.
        """
        where = f"{self._iface}.LockBox"
        flags = check_lock_flags(where, Flags, dynamic=self._dynamic, buffer=False)
        if self._lock_refusal:
            raise InvalidCallError(f"{where}: {self._lock_refusal}")
        if self._locked:
            raise InvalidCallError(f"{where}: the volume is already locked (UnlockBox it first)")
        m = self.memory
        info = format_info(self._format)
        bw, bh = info.block_width, info.block_height
        left, top, right, bottom, front, back = box_arg(where, "pBox", pBox, m.width, m.height,
                                                        m.depth, (bw, bh))
        if right <= left or bottom <= top or back <= front:
            raise InvalidCallError(f"{where}: pBox ({left}, {top}, {right}, {bottom}, {front}, "
                                   f"{back}) is empty; a lock box needs Right > Left, Bottom > Top "
                                   f"and Back > Front")
        readonly = bool(flags & D3DLOCK_READONLY)
        bits = locked_bytes(m.bits[front:back, top // bh:-(-bottom // bh),
                                   (left // bw) * info.block_bytes:], readonly)
        self._locked = True
        self._lock_writes = not readonly
        self._container._level_locked(self, True)
        return D3DLOCKED_BOX(RowPitch=m.row_pitch, SlicePitch=m.slice_pitch, pBits=bits)

    def UnlockBox(self):
        """Unlock the volume locked with LockBox.

        HRESULT UnlockBox();

        Python: returns D3D_OK.
        """
        if not self._locked:
            raise InvalidCallError(f"{self._iface}.UnlockBox: the volume is not locked")
        self._locked = False
        if self._lock_writes:
            self.memory.touch()        # a writable lock may have changed the bytes
        self._container._level_locked(self, False)
        return 0

    @contextlib.contextmanager
    def locked(self, pBox=None, Flags=0):
        """``with volume.locked(box, flags) as lb:`` — LockBox, then UnlockBox on exit."""
        lb = self.LockBox(pBox, Flags)
        try:
            yield lb
        finally:
            self.UnlockBox()

    def _kill(self) -> None:
        self._free_private()
        self._freed = True

    def _leak_detail(self) -> str:
        m = self.memory
        return f"{m.width}x{m.height}x{m.depth} {self._format_label()}"
