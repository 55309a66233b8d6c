"""What a draw reuses from the draws before it, and how Set* calls make it stale.

A tutorial or a mesh makes many small draws between few state changes; rebuilding the
whole frozen state, the vertex input and the feature checks for each one would cost more
than drawing. The device keeps one `DrawCache` per DeviceState (device_targets makes a new
one with the state on creation and Reset). Every change of device state goes through
`state_routing._write`, which calls `stale` with the parts the write touches
(`state_routing.STATE_KINDS`); a part is rebuilt at the next draw that needs it:

- snapshot parts (`SNAPSHOT_PARTS`, one per group of StateSnapshot fields): the frozen
  copies; the StateSnapshot object itself is reused while no snapshot part changed, which
  is exact because a snapshot is immutable; the snapshots built while only the "world"
  part changes share one `StateSnapshot.lineage` (a backend batching draws that differ in
  World alone then compares one field, hal/deferred.py);
- "vertex_input": the declaration's elements and the per-stream extents (SetFVF /
  SetVertexDeclaration);
- "features": the not-implemented-feature check (shaders) passed for this state (made
  stale by more Set* calls than it reads: render states, stage states, textures, shaders,
  the declaration);
- "layout": the varying layouts per primitive kind (render states such as FILLMODE and
  FOGENABLE, the declaration, and the stage states COLOROP, TEXCOORDINDEX and
  TEXTURETRANSFORMFLAGS that shape the texture coordinates, contract §14);
- "autogen": the bound AUTOGENMIPMAP textures, whose sub-levels a draw brings up to date
  (SetTexture);
- "targets": the memories of the bound render targets and depth-stencil surface, kept
  while the same surface objects are bound (checked by identity at every draw: a surface's
  memory is fixed when it is created).

Stream bindings (`bindings`): the StreamBinding record of each stream, reused by the next
draw while the stream's binding tuple (a new one at every SetStreamSource), frequency and
memory view are the same objects, and a draw whose records are those of the draw before
gets the same tuple (`streams`); the draw's checks run against them all the same.

Index reads are cached by content: an index range is re-read only when its bytes differ from
the cached read (a cheap bytes comparison), so writes through any view stay visible.
"""

from __future__ import annotations

from ..state import StateSnapshot
from .snapshot import SNAPSHOT_BUILDERS, frozen_record

__all__ = ["DrawCache", "SNAPSHOT_PARTS", "transform_parts"]

SNAPSHOT_PARTS = frozenset(SNAPSHOT_BUILDERS)
_INDEX_CACHE_SIZE = 64


def transform_parts(key: int) -> tuple:
    """The snapshot part a SetTransform(key) changes."""
    if key == 2:
        return ("view",)
    if key == 3:
        return ("projection",)
    if key < 256:
        return ("texture_transforms",)
    return ("world",)


class DrawCache:
    """The cached parts of one device state (see the module docstring)."""

    def __init__(self):
        self.parts: dict = {}          # part name -> cached value (snapshot parts: True)
        self._fields: dict = {}        # StateSnapshot field name -> frozen value
        self._snapshot: StateSnapshot | None = None
        self._rebuild: list = list(SNAPSHOT_BUILDERS)   # snapshot parts the next one rebuilds
        self._indices: dict = {}       # (id(memory), fmt, start, count) -> (bytes, idx, lo, hi)
        self.bindings: dict = {}       # stream number -> (binding, freq, data, StreamBinding)
        self.streams: tuple = ()       # the StreamBinding tuple of the last draw

    def stale(self, names) -> None:
        parts = self.parts
        for name in names:
            if parts.pop(name, None) is not None and name in SNAPSHOT_PARTS:
                self._snapshot = None
                self._rebuild.append(name)

    def snapshot(self, state) -> StateSnapshot:
        """The frozen state of a draw now: the previous snapshot when nothing in it changed,
        else a new one sharing the unchanged frozen parts (only the stale parts are built)."""
        snap = self._snapshot
        if snap is None:
            parts, fields = self.parts, self._fields
            world_only = "lineage" in fields
            for name in self._rebuild:
                if name not in parts:
                    fields.update(SNAPSHOT_BUILDERS[name](state))
                    parts[name] = True
                    world_only = world_only and name == "world"
            if not world_only:              # another part is new: a new lineage begins
                fields["lineage"] = object()
            self._rebuild = []
            snap = self._snapshot = frozen_record(StateSnapshot, fields)
        return snap

    def indices(self, memory, fmt: int, start: int, count: int, read):
        """(idx, lo, hi) of `count` indices from element `start` of `memory`: from the cache
        when those bytes are unchanged, else `read(raw)` of the bytes (and cached)."""
        width = 2 if fmt == 101 else 4
        raw = memory.bits[start * width:(start + count) * width]
        key = (id(memory), fmt, start, count)
        hit = self._indices.get(key)
        data = raw.tobytes()
        if hit is not None and hit[0] == data:
            return hit[1]
        result = read(raw)
        if len(self._indices) >= _INDEX_CACHE_SIZE:
            self._indices.clear()
        self._indices[key] = (data, result)
        return result
