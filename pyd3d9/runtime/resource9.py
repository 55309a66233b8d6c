"""IDirect3DResource9: what every surface, volume, texture and buffer has in common.

A resource is a device child (it holds a reference to its device, spec §1) with a pool, a
usage, a format and some bytes. This module also holds the argument checks the resource
modules share (integers, lock flags, pools, usages, sizes, formats), so every resource
rejects bad input with the same wording.

Private data follows D3D9: the store is per object (a texture and its levels each have
their own), keyed by GUID; with ``D3DSPD_IUNKNOWN`` the data is an IUnknown that the
resource AddRefs while it holds it and Releases when the entry is replaced, freed or the
resource dies. GUIDs may be given as ``uuid.UUID``, a GUID string (any case, braces
optional), 16 bytes, or any other hashable value naming the entry.
"""

from __future__ import annotations

import uuid
import warnings

from ..com import DeviceChild, IUnknown
from ..constants import (D3DLOCK_DISCARD, D3DLOCK_DONOTWAIT, D3DLOCK_NO_DIRTY_UPDATE,
                         D3DLOCK_NOOVERWRITE, D3DLOCK_NOSYSLOCK, D3DLOCK_READONLY, D3DPOOL_MANAGED,
                         D3DSPD_IUNKNOWN, D3DUSAGE_DYNAMIC)
from ..errors import D3D_OK, D3DOK_NOAUTOGEN, InvalidCallError, NotFoundError
from ..formats.descriptors import FormatKind, format_info, format_name
from ..structs import as_index

__all__ = ["IDirect3DResource9", "check_uint", "check_lock_flags", "check_pool", "check_usage",
           "check_extent", "check_format_supported", "check_scratch_format", "adapter_format",
           "POOL_NAMES"]

POOL_NAMES = {0: "D3DPOOL_DEFAULT", 1: "D3DPOOL_MANAGED", 2: "D3DPOOL_SYSTEMMEM", 3: "D3DPOOL_SCRATCH"}

#: Lock flags D3D9 defines; anything else in Flags is rejected.
_KNOWN_LOCK_FLAGS = (D3DLOCK_READONLY | D3DLOCK_NOSYSLOCK | D3DLOCK_NOOVERWRITE | D3DLOCK_DISCARD
                     | D3DLOCK_DONOTWAIT | D3DLOCK_NO_DIRTY_UPDATE)


def check_uint(where: str, name: str, value, *, bits: int = 32) -> int:
    """`value` as a Python int in [0, 2**bits); INVALIDCALL naming `name` otherwise."""
    index = as_index(value)
    if index is None:
        raise InvalidCallError(f"{where}: {name} must be an unsigned integer, got {value!r}")
    value = index
    if not 0 <= value < (1 << bits):
        raise InvalidCallError(f"{where}: {name} = {value} is outside the {bits}-bit unsigned range")
    return value


def check_lock_flags(where: str, flags, *, dynamic: bool, buffer: bool) -> int:
    """Validate the Flags of a Lock/LockRect/LockBox call and return them as an int.

    - unknown bits, and READONLY together with DISCARD, are INVALIDCALL;
    - NOOVERWRITE is for vertex and index buffers only (INVALIDCALL on surfaces, textures
      and volumes);
    - DISCARD on a resource created without D3DUSAGE_DYNAMIC is ignored with a warning: the
      retail runtime ignores it and the debug runtime only prints a complaint, and tutorials
      do lock static resources with DISCARD, so refusing the lock would break them.
    """
    flags = check_uint(where, "Flags", flags)
    if flags & ~_KNOWN_LOCK_FLAGS:
        raise InvalidCallError(f"{where}: Flags 0x{flags:X} has bits that are not D3DLOCK_ flags "
                               f"(0x{flags & ~_KNOWN_LOCK_FLAGS:X})")
    if flags & D3DLOCK_NOOVERWRITE and not buffer:
        raise InvalidCallError(f"{where}: D3DLOCK_NOOVERWRITE is only valid for vertex and index "
                               f"buffers")
    if flags & D3DLOCK_READONLY and flags & D3DLOCK_DISCARD:
        raise InvalidCallError(f"{where}: D3DLOCK_READONLY and D3DLOCK_DISCARD contradict each other")
    if flags & D3DLOCK_DISCARD and not dynamic:
        warnings.warn(f"{where}: D3DLOCK_DISCARD is only meaningful for D3DUSAGE_DYNAMIC "
                      f"resources; ignored (as the retail D3D9 runtime does)", stacklevel=4)
    return flags


def _guid_key(refguid):
    """A hashable key for a GUID argument; equal GUIDs spelled differently give the same key."""
    if refguid is None:
        raise InvalidCallError("refguid is NULL; private data needs a GUID")
    if isinstance(refguid, uuid.UUID):
        return refguid
    if isinstance(refguid, str):
        try:
            return uuid.UUID(refguid.strip("{}"))
        except ValueError:
            return refguid
    if isinstance(refguid, (bytes, bytearray)) and len(refguid) == 16:
        return uuid.UUID(bytes_le=bytes(refguid))
    try:
        hash(refguid)
    except TypeError:
        raise InvalidCallError(f"refguid {refguid!r} is not a GUID (it is not hashable)") from None
    return refguid


class IDirect3DResource9(DeviceChild):
    """Base of surfaces, volumes, textures and buffers.

    Attributes the device and backends read: `_pool`, `_usage`, `_format`, `_nbytes`,
    `_locked`. Subclasses set `_rtype` (D3DRESOURCETYPE) and `_iface` (the interface name
    used in messages and leak reports).
    """

    _interfaces = ("IDirect3DResource9",)
    _rtype = 0
    _iface = "IDirect3DResource9"

    def __init__(self, device, pool: int, usage: int, fmt: int, nbytes: int,
                 initial_refcount: int = 1):
        super().__init__(device, initial_refcount)
        self._init_resource(pool, usage, fmt, nbytes)

    def _init_resource(self, pool: int, usage: int, fmt: int, nbytes: int) -> None:
        """The resource fields; also used by sub-objects, which are no device children."""
        self._pool = pool
        self._usage = usage
        self._format = fmt
        self._nbytes = nbytes
        self._locked = False
        self._private: dict = {}
        self._priority = 0

    # -- IDirect3DResource9 ------------------------------------------------------------
    def GetDevice(self):
        """Get the device that created this resource.

        HRESULT GetDevice(IDirect3DDevice9** ppDevice);

        Python: the out-parameter ppDevice is the return value (AddRef'd).

        The creating device, AddRef'd (spec §1).
        """
        self._device.AddRef()
        return self._device

    def SetPrivateData(self, refguid, pData, SizeOfData, Flags):
        """Attach application data to the resource under a GUID.

        HRESULT SetPrivateData(REFGUID refguid, CONST void* pData, DWORD SizeOfData, DWORD Flags);

        Python: pData is bytes-like (the first SizeOfData bytes are copied) or, with
        D3DSPD_IUNKNOWN, a COM object, which is AddRef'd and released when the data is freed.
        Returns D3D_OK.
        """
        where = f"{self._iface}.SetPrivateData"
        key = _guid_key(refguid)
        size = check_uint(where, "SizeOfData", SizeOfData)
        flags = check_uint(where, "Flags", Flags)
        if flags & ~D3DSPD_IUNKNOWN:
            raise InvalidCallError(f"{where}: Flags 0x{flags:X} is not 0 or D3DSPD_IUNKNOWN")
        if flags & D3DSPD_IUNKNOWN:
            if not isinstance(pData, IUnknown):
                raise InvalidCallError(f"{where}: with D3DSPD_IUNKNOWN, pData must be a COM object "
                                       f"(IUnknown), got {type(pData).__name__}")
            if size not in (4, 8):
                raise InvalidCallError(f"{where}: with D3DSPD_IUNKNOWN, SizeOfData must be the size "
                                       f"of an interface pointer (4 or 8), got {size}")
            pData.AddRef()
            value = pData
        else:
            if pData is None:
                if size:
                    raise InvalidCallError(f"{where}: pData is NULL but SizeOfData is {size}")
                value = b""
            else:
                try:
                    data = memoryview(pData).cast("B")
                except TypeError:
                    raise InvalidCallError(f"{where}: pData must be bytes-like, got "
                                           f"{type(pData).__name__}") from None
                if len(data) < size:
                    raise InvalidCallError(f"{where}: SizeOfData is {size} but pData holds only "
                                           f"{len(data)} bytes")
                value = bytes(data[:size])
        self._drop_private(key)
        self._private[key] = value
        return 0

    def GetPrivateData(self, refguid):
        """Read back data attached with SetPrivateData.

        HRESULT GetPrivateData(REFGUID refguid, void* pData, DWORD* pSizeOfData);

        Python: pData and pSizeOfData are dropped; the data is the return value (bytes, or the
        stored COM object AddRef'd).

        The stored bytes, or the stored IUnknown AddRef'd; NOTFOUND if there is none.
        """
        key = _guid_key(refguid)
        if key not in self._private:
            raise NotFoundError(f"{self._iface}.GetPrivateData: no private data for {refguid!r}")
        value = self._private[key]
        if isinstance(value, IUnknown):
            value.AddRef()
        return value

    def FreePrivateData(self, refguid):
        """Drop the data attached under a GUID.

        HRESULT FreePrivateData(REFGUID refguid);

        Python: returns D3D_OK; an unknown GUID raises D3DERR_NOTFOUND.
        """
        key = _guid_key(refguid)
        if key not in self._private:
            raise NotFoundError(f"{self._iface}.FreePrivateData: no private data for {refguid!r}")
        self._drop_private(key)
        return 0

    def SetPriority(self, PriorityNew):
        """Set the resource's eviction priority.

        DWORD SetPriority(DWORD PriorityNew);

        Python: as in C.

        Returns the previous priority. Only MANAGED resources keep one (others return 0).
        """
        new = check_uint(f"{self._iface}.SetPriority", "PriorityNew", PriorityNew)
        if self._pool != D3DPOOL_MANAGED:
            return 0
        old, self._priority = self._priority, new
        return old

    def GetPriority(self):
        """Get the resource's eviction priority.

        DWORD GetPriority();

        Python: as in C (0 for resources outside D3DPOOL_MANAGED).
        """
        return self._priority if self._pool == D3DPOOL_MANAGED else 0

    def PreLoad(self):
        """Ask for a managed resource to be made resident.

        void PreLoad();

        Python: returns None, as the C method returns void.

        Nothing to do: all memory is always resident.
        """
        return None

    def GetType(self):
        """Get the resource type.

        D3DRESOURCETYPE GetType();

        Python: as in C (a D3DRTYPE_* integer).
        """
        return self._rtype

    # -- lifetime ------------------------------------------------------------------------
    def _drop_private(self, key) -> None:
        value = self._private.pop(key, None)
        if isinstance(value, IUnknown):
            value.Release()

    def _free_private(self) -> None:
        for key in list(self._private):
            self._drop_private(key)

    def _free(self) -> None:
        self._free_private()
        super()._free()

    # -- helpers -------------------------------------------------------------------------
    @property
    def _dynamic(self) -> bool:
        return bool(self._usage & D3DUSAGE_DYNAMIC)

    def _format_label(self) -> str:
        return format_name(self._format).removeprefix("D3DFMT_")

    def _describe_leak(self) -> str:
        return f"{self._iface} {self._leak_detail()} (refcount {self._refcount})"

    def _leak_detail(self) -> str:
        return f"{self._nbytes} bytes"


# -- creation checks shared by the factory functions ---------------------------------------

_POOLS = (0, 1, 2, 3)


def check_pool(where: str, pool) -> int:
    pool = check_uint(where, "Pool", pool)
    if pool not in _POOLS:
        raise InvalidCallError(f"{where}: Pool {pool} is not a D3DPOOL (DEFAULT 0, MANAGED 1, "
                               f"SYSTEMMEM 2, SCRATCH 3)")
    return pool


def check_usage(where: str, usage, allowed: int, allowed_names: str) -> int:
    usage = check_uint(where, "Usage", usage)
    if usage & ~allowed:
        raise InvalidCallError(f"{where}: Usage 0x{usage:X} has bits this resource cannot take "
                               f"(0x{usage & ~allowed:X}); allowed: {allowed_names}")
    return usage


def check_extent(where: str, name: str, value, limit: int | None) -> int:
    """A width/height/depth/edge: at least 1 and at most `limit` (None: no device limit)."""
    value = check_uint(where, name, value)
    if value == 0:
        raise InvalidCallError(f"{where}: {name} must be at least 1")
    if limit is not None and value > limit:
        raise InvalidCallError(f"{where}: {name} = {value} exceeds the device limit {limit}")
    return value


def adapter_format(device) -> int:
    """The display format CheckDeviceFormat is asked with: the device's adapter format when it
    records one (`_adapter_format`), else the desktop format X8R8G8B8 (spec §1)."""
    return getattr(device, "_adapter_format", 22)


def check_format_supported(where: str, device, usage: int, rtype: int, fmt) -> int:
    """INVALIDCALL unless CheckDeviceFormat says yes for this usage, resource type and format
    (what the D3D9 runtime does on Create*; D3DOK_NOAUTOGEN is a yes, and the texture then
    gets one level). Returns the format as an int."""
    from ..format_support import check_device_format
    index = as_index(fmt)
    if index is None:
        raise InvalidCallError(f"{where}: Format must be a D3DFORMAT, got {fmt!r}")
    fmt = index
    hr = check_device_format(device._devtype, adapter_format(device), usage, rtype, fmt)
    if hr not in (D3D_OK, D3DOK_NOAUTOGEN):
        raise InvalidCallError(f"{where}: {format_name(fmt)} is not supported for usage 0x{usage:X} "
                               f"on this resource type (CheckDeviceFormat says D3DERR_NOTAVAILABLE)")
    return fmt


def check_scratch_format(where: str, fmt) -> int:
    """SCRATCH resources take any format with a memory layout (spec §3)."""
    index = as_index(fmt)
    if index is None:
        raise InvalidCallError(f"{where}: Format must be a D3DFORMAT, got {fmt!r}")
    info = format_info(index)
    if info.block_bytes == 0 or info.kind in (FormatKind.INDEX, FormatKind.VERTEXDATA):
        raise InvalidCallError(f"{where}: {info.name} is not a surface format")
    return info.id

