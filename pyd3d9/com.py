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

Every public method of a COM class (a name starting with an upper-case letter) is wrapped
so that calling it on a freed object raises `D3DError` instead of working on dead state.
"""

from __future__ import annotations

import functools

from .errors import D3DError, E_NOINTERFACE, InvalidCallError, NoInterfaceError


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


class _ComMeta(type):
    """Wraps the C-named methods of every COM class with the released-object check."""

    def __new__(mcls, name, bases, ns):
        for key, value in list(ns.items()):
            if callable(value) and key[:1].isupper() and not isinstance(value, type):
                ns[key] = _guard(key, value)
        return super().__new__(mcls, name, bases, ns)


class IUnknown(metaclass=_ComMeta):
    """Base of every COM object.

    `_interfaces` lists the interface names (IID strings such as "IID_IDirect3DTexture9" or
    the bare interface name) QueryInterface answers for; subclasses extend it.
    """

    _interfaces: tuple = ("IUnknown",)

    def __init__(self, initial_refcount: int = 1):
        self._refcount = initial_refcount
        self._freed = False

    # -- IUnknown -----------------------------------------------------------------------
    def AddRef(self) -> int:
        self._refcount += 1
        if self._refcount == 1:
            self._on_first_reference()
        return self._refcount

    def Release(self) -> int:
        if self._refcount <= 0:
            raise InvalidCallError(f"{type(self).__name__}.Release: the reference count is already 0")
        self._refcount -= 1
        if self._refcount == 0:
            self._on_last_reference()
        return self._refcount

    def QueryInterface(self, riid):
        """Return this object (AddRef'd) when it implements `riid`, else raise E_NOINTERFACE."""
        name = riid if isinstance(riid, str) else getattr(riid, "__name__", str(riid))
        bare = name[4:] if name.startswith("IID_") else name
        for iface in self._all_interfaces():
            if bare == iface:
                self.AddRef()
                return self
        raise NoInterfaceError(f"{type(self).__name__}.QueryInterface: {name} is not implemented "
                               f"by this object (E_NOINTERFACE)")

    # -- lifetime hooks -----------------------------------------------------------------
    def _on_first_reference(self) -> None:
        """0 → 1: only implicit objects get here (see ImplicitMixin)."""

    def _on_last_reference(self) -> None:
        """1 → 0: free the object."""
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

    Creation AddRefs the device; freeing releases it (spec §1). The device keeps a registry
    of live children so that releasing it with children alive can report each leak.
    """

    def __init__(self, device, initial_refcount: int = 1):
        super().__init__(initial_refcount)
        self._device = device
        if initial_refcount > 0:
            device.AddRef()
        device._register_child(self)

    def _free(self) -> None:
        super()._free()
        device, self._device = self._device, None
        device._unregister_child(self)
        device.Release()

    def _describe_leak(self) -> str:
        """One line for the device's leak report: type, size, count."""
        return f"{type(self).__name__} (refcount {self._refcount})"


class ImplicitMixin:
    """For implicit objects: they live at refcount 0 and lend their count to the device.

    Put it before the concrete base in the class list and construct with
    `initial_refcount=0`. The device frees implicit objects itself (`_destroy_implicit`).
    """

    def _on_first_reference(self) -> None:
        self._device.AddRef()

    def _on_last_reference(self) -> None:
        self._device.Release()

    def _destroy_implicit(self) -> None:
        if not self._freed:
            self._freed = True
            device, self._device = self._device, None
            device._unregister_child(self)
            self._release_memory()

    def _release_memory(self) -> None:
        """Drop the object's memory when its device destroys it."""


class SubObjectMixin:
    """For texture levels and cube faces: the refcount is the container's (spec §1)."""

    _container = None

    def AddRef(self) -> int:
        return self._container.AddRef()

    def Release(self) -> int:
        return self._container.Release()

    @property
    def refcount(self) -> int:
        return self._container.refcount


__all__ = ["IUnknown", "DeviceChild", "ImplicitMixin", "SubObjectMixin", "ReleasedObjectError",
           "D3DError", "E_NOINTERFACE"]
