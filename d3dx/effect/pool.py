"""ID3DXEffectPool: `shared` parameters that several effects see as one.

An effect created with a pool looks each of its `shared` parameters up in the pool: a
parameter of the same name, class, type, sizes and members (D3DX's test) already there
gives its store to the new effect (the pool's value wins over the new effect's initializer),
otherwise the parameter's store becomes the pool's entry.  The entry lives while an effect
uses it.  Samplers are never shared, as in D3DX.
"""

from __future__ import annotations

from dataclasses import dataclass

from pyd3d9.com import IUnknown

from .parameters import D3DX_PARAMETER_SHARED, Parameter, Store

__all__ = ["ID3DXEffectPool", "D3DXCreateEffectPool"]


@dataclass(eq=False)
class _Entry:
    template: Parameter
    store: Store
    users: int = 0


class ID3DXEffectPool(IUnknown):
    """A pool of shared effect parameters (D3DXCreateEffectPool)."""

    _interfaces = ("IUnknown", "ID3DXEffectPool")

    def __init__(self) -> None:
        super().__init__()
        self._entries: list[_Entry] = []

    def _share(self, p: Parameter) -> None:
        """Attach the shared top-level parameter `p` to its pool entry (made if new)."""
        if not p.flags & D3DX_PARAMETER_SHARED or p.is_sampler:
            return
        entry = next((e for e in self._entries if e.template.same_layout(p)), None)
        if entry is None:
            entry = _Entry(p, p.store)
            self._entries.append(entry)
        else:
            p.attach(entry.store)
        entry.users += 1

    def _unshare(self, p: Parameter) -> bool:
        """Drop `p`'s use of its entry; True when it was the last user (the caller then
        releases what the store holds)."""
        entry = next((e for e in self._entries if e.store is p.store), None)
        if entry is None:
            return True
        entry.users -= 1
        if entry.users == 0:
            self._entries.remove(entry)
            return True
        return False


def D3DXCreateEffectPool():
    """Create a pool for parameters shared between effects.

    HRESULT D3DXCreateEffectPool(LPD3DXEFFECTPOOL* ppPool);

    Python: the out-parameter ppPool is the return value (refcount 1).
    """
    return ID3DXEffectPool()
