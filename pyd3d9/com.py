"""IUnknown: reference counts, QueryInterface, and what a released object does.

COM lifetime in pyd3d9 is explicit, as in C: `AddRef`/`Release` return the new count and
`Release` to zero frees the object (its memory is dropped, its device reference released).
Python's garbage collector never decides anything here.

Three kinds of objects, following spec §1 and §12.16:
- ordinary objects start at refcount 1;
- *implicit* objects (swap chain, back buffers, auto depth-stencil) start at 0 and "lend"
  their count to the device: going 0 → 1 AddRefs the device, 1 → 0 releases it again, and
  reaching 0 does not free them (the device owns them);
- *sub-objects* (texture levels, cube faces, volume levels) share their container's count:
  AddRef/Release forward to the container.

Besides the public count, every object has an internal *bind count* (`_bind`/`_unbind`):
the references the runtime itself holds while the object is bound (SetTexture,
SetStreamSource, a state block's values …). Binding never changes the public count
(spec §1, §12.16), yet in D3D9 a bound object stays usable after the application released
it. So an object is freed only when both counts are 0. A device child whose public count
reaches 0 while it is still bound gives its device reference back at that moment (in D3D9
the device reference goes with the last public one) and takes it again if it is AddRef'd
from 0 (e.g. returned by GetTexture).

Every public method of a COM class (a name starting with an upper-case letter) is wrapped
so that calling it on a freed object raises `D3DError` instead of working on dead state.
`ComMeta` is that wrapping; mixins that contribute C-named methods to a COM class (the
device's `device_*` modules) use it as their metaclass so their methods are guarded too.
"""

from __future__ import annotations

import functools
import re
import uuid

from .constants.iids import INTERFACE_NAMES
from .errors import D3DError, E_NOINTERFACE, InvalidCallError, NoInterfaceError


_HEX = "[0-9A-Fa-f]"
_GUID_TEXT = re.compile(rf"(\{{)?{_HEX}{{8}}-{_HEX}{{4}}-{_HEX}{{4}}-{_HEX}{{4}}-{_HEX}{{12}}(?(1)\}})")


def interface_name(riid, where: str = "riid") -> str:
    """The interface name ("IDirect3DTexture9") that a `riid` argument asks for.

    Code ported from C passes the header's IIDs, Python code likes names, so all of these are
    accepted: a ``uuid.UUID`` (the ``IID_*`` constants of :mod:`pyd3d9.constants`), a GUID
    string "{85C31227-3DE5-4f00-9B3A-F11AC38C18B5}" (any case, braces optional), 16 bytes
    in GUID memory layout (as the private-data calls take GUIDs), the C constant's name
    "IID_IDirect3DTexture9", the bare interface name, or a pyd3d9 COM class.

    A well-formed IID that d3d9.h does not define gives its "{...}" text: no object
    implements it, so QueryInterface answers E_NOINTERFACE, as D3D9 does for a foreign IID.
    Anything else cannot name an interface and raises E_NOINTERFACE itself.
    """
    if isinstance(riid, str):
        if _GUID_TEXT.fullmatch(riid):
            riid = uuid.UUID(riid)
        else:
            return riid[4:] if riid.startswith("IID_") else riid
    elif isinstance(riid, (bytes, bytearray)) and len(riid) == 16:
        riid = uuid.UUID(bytes_le=bytes(riid))
    elif isinstance(riid, type):
        return riid.__name__
    if isinstance(riid, uuid.UUID):
        return INTERFACE_NAMES.get(riid, "{" + str(riid).upper() + "}")
    raise NoInterfaceError(f"{where}: riid {riid!r} is not an interface ID (expected a uuid.UUID, "
                           f"a GUID string, 16 GUID bytes or an interface name)")


class ReleasedObjectError(InvalidCallError):
    """A method was called on a COM object whose reference count reached zero."""


def _guard(name, fn):
    @functools.wraps(fn)
    def method(self, *args, **kwargs):
        if self._freed:
            raise ReleasedObjectError(
                f"{type(self).__name__}.{name}: the object was released (its reference count "
                f"reached 0); calling it is undefined in D3D9 and refused here")
        return fn(self, *args, **kwargs)
    return method


class ComMeta(type):
    """Wraps the C-named methods of every COM class with the released-object check.

    IUnknown uses it; a mixin whose methods end up on a COM class must use it too
    (`class DeviceStatesMixin(metaclass=ComMeta)`), since the wrapping happens when each
    class body is created."""

    def __new__(mcls, name, bases, ns):
        for key, value in list(ns.items()):
            if callable(value) and key[:1].isupper() and not isinstance(value, type):
                ns[key] = _guard(key, value)
        return super().__new__(mcls, name, bases, ns)


class IUnknown(metaclass=ComMeta):
    """Base of every COM object.

    `_interfaces` lists the bare interface names ("IDirect3DTexture9") QueryInterface answers
    for; subclasses extend it. `interface_name` turns every accepted riid form into one.
    """

    _interfaces: tuple = ("IUnknown",)

    def __init__(self, initial_refcount: int = 1):
        self._refcount = initial_refcount
        self._bind_count = 0
        self._freed = False

    # -- IUnknown -----------------------------------------------------------------------
    def AddRef(self) -> int:
        """Add a reference to the object.

        ULONG AddRef();

        Python: returns the new reference count, as in C.
        """
        self._refcount += 1
        if self._refcount == 1:
            self._on_first_reference()
        return self._refcount

    def Release(self) -> int:
        """Give up a reference; the object is freed when the count reaches 0.

        ULONG Release();

        Python: returns the new reference count, as in C. Releasing an object whose count is
        already 0 raises InvalidCallError (C would touch freed memory).
        """
        if self._refcount <= 0:
            raise InvalidCallError(f"{type(self).__name__}.Release: the reference count is already 0")
        self._refcount -= 1
        if self._refcount == 0:
            self._on_last_reference()
        return self._refcount

    def QueryInterface(self, riid):
        """Get another interface of this object.

        HRESULT QueryInterface(REFIID riid, void** ppvObj);

        Python: riid is an IID constant or the interface's name; the out-parameter ppvObj is the
        return value (this object, AddRef'd). An interface the object lacks raises E_NOINTERFACE.

        Return this object (AddRef'd) when it implements `riid` (any form `interface_name`
        takes), else raise E_NOINTERFACE.
        """
        where = f"{type(self).__name__}.QueryInterface"
        name = interface_name(riid, where)
        if name in self._all_interfaces():
            self.AddRef()
            return self
        raise NoInterfaceError(f"{where}: {name} is not implemented by this object (E_NOINTERFACE)")

    # -- internal references (bindings) ---------------------------------------------------
    def _bind(self) -> None:
        """Take an internal reference: the object stays alive while it is bound, whatever its
        public count. The public `refcount` does not change."""
        self._bind_count += 1

    def _unbind(self) -> None:
        """Drop an internal reference; the object is freed when this was the last one and its
        public count is 0."""
        if self._bind_count <= 0:
            raise InvalidCallError(f"{type(self).__name__}: internal reference released while "
                                   f"not bound (a runtime bug)")
        self._bind_count -= 1
        if self._bind_count == 0 and self._refcount == 0:
            self._on_unbound()

    # -- lifetime hooks -----------------------------------------------------------------
    def _on_first_reference(self) -> None:
        """Public count 0 → 1: implicit objects and bound objects released earlier get here."""

    def _on_last_reference(self) -> None:
        """Public count 1 → 0: free the object unless it is still bound."""
        if self._bind_count == 0:
            self._free_object()

    def _on_unbound(self) -> None:
        """Bind count → 0 while the public count is 0: free the object."""
        self._free_object()

    def _free_object(self) -> None:
        if not self._freed:
            self._freed = True
            self._free()

    def _free(self) -> None:
        """Drop resources and references. Subclasses extend it."""

    @classmethod
    def _all_interfaces(cls):
        seen = []
        for klass in cls.__mro__:
            for iface in klass.__dict__.get("_interfaces", ()):
                if iface not in seen:
                    seen.append(iface)
        return seen

    @property
    def refcount(self) -> int:
        """The current public reference count (a Python convenience for tests and tools)."""
        return self._refcount


class DeviceChild(IUnknown):
    """An object created by a device: it holds a reference to the device while alive.

    Creation AddRefs the device; freeing releases it (spec §1). While the public count is 0
    (an implicit object, or a bound object the application released) the child holds no
    device reference (`_holds_device` False). The device keeps a registry of live children so
    that releasing it with children alive can report each leak.
    """

    def __init__(self, device, initial_refcount: int = 1):
        super().__init__(initial_refcount)
        self._device = device
        self._holds_device = initial_refcount > 0
        if self._holds_device:
            device.AddRef()
        device._register_child(self)

    def _on_first_reference(self) -> None:
        if not self._holds_device:
            self._holds_device = True
            self._device.AddRef()

    def _on_last_reference(self) -> None:
        if self._bind_count:
            self._drop_device_reference()
        else:
            super()._on_last_reference()

    def _drop_device_reference(self) -> None:
        """Give the device reference back (it may destroy the device, which unbinds and so
        frees this object: the flag is cleared first so that nothing is released twice)."""
        if self._holds_device:
            self._holds_device = False
            self._device.Release()

    def _free(self) -> None:
        super()._free()
        device, self._device = self._device, None
        device._unregister_child(self)
        if self._holds_device:
            self._holds_device = False
            device.Release()

    def _describe_leak(self) -> str:
        """One line for the device's leak report: type, size, count."""
        return f"{type(self).__name__} (refcount {self._refcount})"


class ImplicitMixin(metaclass=ComMeta):
    """For implicit objects: they live at refcount 0 and lend their count to the device.

    Put it before the concrete base (a DeviceChild) in the class list and construct with
    `initial_refcount=0`. Going 0 → 1 AddRefs the device (DeviceChild), 1 → 0 releases it;
    neither Release nor unbinding frees them: their owner does, with `_orphan()` (the device
    for its own objects, an additional swap chain for its back buffers). An object still
    referenced (public or bind count above 0) when its owner goes lives on until both counts
    are 0, as the back buffer of a released swap chain does in D3D9.

    A Release at count 0 (one Release too many) returns 0 and changes nothing, as D3D9 does
    for its implicit surfaces and swap chains: the count stays 0, the device is not released
    again and the object is not destroyed; the next Get* returns it at 1 again.
    """

    _orphaned = False

    def Release(self) -> int:
        """Give up a reference to an implicit object (swap chain, back buffer, auto depth).

        ULONG Release();

        Python: returns the new reference count. At count 0 it returns 0 and changes nothing,
        as D3D9 does for implicit objects: the object is not destroyed and the device is not
        released again.
        """
        if self._refcount == 0:
            return 0
        return super().Release()

    def _on_last_reference(self) -> None:
        self._drop_device_reference()
        if self._orphaned and self._bind_count == 0:
            self._destroy_implicit()

    def _on_unbound(self) -> None:
        if self._orphaned:
            self._destroy_implicit()

    def _orphan(self) -> None:
        """The owner is going: destroy the object now if nothing references it, else when
        the last reference goes."""
        if self._refcount == 0 and self._bind_count == 0:
            self._destroy_implicit()
        else:
            self._orphaned = True

    def _destroy_implicit(self) -> None:
        if not self._freed:
            self._freed = True
            device, self._device = self._device, None
            device._unregister_child(self)
            self._release_memory()

    def _release_memory(self) -> None:
        """Drop the object's memory when it is destroyed."""


class SubObjectMixin:
    """For texture levels and cube faces: the refcount, public and internal, is the
    container's (spec §1): binding a level keeps its texture alive."""

    _container = None

    def AddRef(self) -> int:
        """Add a reference; a level or face shares its container's count.

        ULONG AddRef();

        Python: returns the container's new reference count, as D3D9 does for sub-objects.
        """
        return self._container.AddRef()

    def Release(self) -> int:
        """Give up a reference; a level or face releases its container.

        ULONG Release();

        Python: returns the container's new reference count.
        """
        return self._container.Release()

    def _bind(self) -> None:
        self._container._bind()

    def _unbind(self) -> None:
        self._container._unbind()

    @property
    def refcount(self) -> int:
        return self._container.refcount


__all__ = ["ComMeta", "IUnknown", "interface_name", "DeviceChild", "ImplicitMixin", "SubObjectMixin",
           "ReleasedObjectError", "D3DError", "E_NOINTERFACE"]
