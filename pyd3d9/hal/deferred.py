"""Deferred, coalesced draws: the queue of `HalDevice` (docs/pipeline-contract.md
"Deferred draws (HAL)", which states the rules this module applies).

A small draw costs HAL hundreds of small numpy calls whatever its size, so consecutive
compatible draws are queued and run as one pass of the same pipeline: their vertices
stacked (each vertex with its own draw's World matrix), their primitives in draw order.  The
pass is exactly the draws one after the other, because every stage after the vertex stage
already handles primitives in order within one draw, and the vertex stage is a function of
the vertex and the state, which the queued draws share except for World 0.

Compatible (`DrawQueue.accepts`): the same `PipelineKey`, the same render targets,
depth-stencil surface, declaration and varying layout, and equal snapshots apart from the
`world` matrices — those only where World 0 reaches the vertex table through the position
transform alone (`world_may_differ`).  Vertex and index data may differ between queued
draws (each draw is assembled from its own streams and indices; a draw with the same input
as the one before it shares its assembly).

The queue watches every memory object its draws read or write (`memory.pending_draws`): the
first access to their bytes by anyone runs the queue first.  The device runs it too before
any draw it cannot queue, before a clear, and at `HalDevice.flush`.
"""

from __future__ import annotations

from itertools import compress
from operator import is_not

import numpy as np

from ..backend import DrawPacket
from ..constants import D3DTSS_TEXCOORDINDEX
from .input_assembler import Assembled, assemble
from .keys import PRETRANSFORMED, TLCLIP, PipelineKey, primitive_class

#: TEXCOORDINDEX bits that generate texture coordinates from eye-space vectors (D3DTSS_TCI_*).
_TCI_GENERATION = 0xFFFF0000


def world_may_differ(packet: DrawPacket, key: PipelineKey) -> bool:
    """Whether draws of this state may differ in World 0 and still share one pass: World 0
    must reach the vertex table only through ``p·World·View`` (`vertex.process_vertices`
    takes it per vertex).  Lighting and vertex blending also transform normals or blend
    several matrices, and generated texture coordinates use eye-space normals, so there the
    world matrices must be equal.  Pretransformed vertices never read World."""
    if key.transform in (PRETRANSFORMED, TLCLIP):
        return False
    light, _fog, blend = key.ffp_vertex
    if light is not None or blend is not None:
        return False
    return not (packet.state.tss[:, D3DTSS_TEXCOORDINDEX] & _TCI_GENERATION).any()


def _same_value(a, b) -> bool:
    """Bit-for-bit equality of two frozen snapshot values (−0.0 and 0.0 differ, NaNs with
    equal bits are equal): arrays by their bytes, other values by their repr."""
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape \
            and a.tobytes() == b.tobytes()
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(a[k] is b[k] for k in a)
    return type(a) is type(b) and repr(a) == repr(b)


def same_state(a, b, world_differs: bool) -> bool:
    """Whether snapshots `a` and `b` hold the same state, apart from `world` when
    `world_differs`.  Snapshots of one `lineage` differ at most in `world` (the draw cache
    promises it); otherwise the runtime still shares unchanged frozen parts between
    snapshots, so almost every field compares by identity.  `lineage` itself is no state."""
    if a is b:
        return True
    if a.lineage is not None and a.lineage is b.lineage:
        return world_differs or _same_value(a.world, b.world)
    mine, other = a.__dict__, b.__dict__
    if list(mine) == list(other):        # fields in the same order: find the differing ones in C
        differing = list(compress(mine, map(is_not, mine.values(), other.values())))
    else:
        differing = [name for name, value in mine.items() if value is not other[name]]
    for name in differing:
        if not ((world_differs and name == "world") or name == "lineage") \
                and not _same_value(mine[name], other[name]):
            return False
    return True


def _targets_sampled(packet: DrawPacket) -> bool:
    """Whether a texture level the draw samples is one of its own render targets or its
    depth-stencil surface (drawn one by one, such feedback would see the earlier draws)."""
    targets = {id(m) for m in packet.render_targets if m is not None}
    if packet.depth_stencil is not None:
        targets.add(id(packet.depth_stencil))
    return any(id(level) in targets for tex in packet.state.textures.values()
               for face in tex.levels for level in face)


class DrawQueue:
    """The queued packets of one pipeline key, and the memory they watch."""

    def __init__(self, hook):
        #: What `pending_draws` of watched memory is set to: the device's flush.
        self.hook = hook
        self.packets: list = []
        self.key: PipelineKey | None = None
        self.world_differs = False
        self._watched: list = []
        #: World 0 of each queued packet while `world_differs` (rows 0 … len(packets) − 1 of
        #: a buffer that doubles when full): copied at `add`, one row write per draw, so a
        #: pass does not gather it from a snapshot per draw.
        self._worlds = np.empty((0, 4, 4), dtype=np.float32)

    def start(self, packet: DrawPacket, key: PipelineKey) -> bool:
        """Queue `packet` as the first of a pass, if it may be deferred at all: not with a
        pixel-stage override (a test hook that may watch each draw), and not when it samples
        its own targets."""
        if key.pixel_stage is not None or packet.primitive_count <= 0 or _targets_sampled(packet):
            return False
        self.key = key
        self.world_differs = world_may_differ(packet, key)
        for mem in packet.render_targets:
            if mem is not None:
                self._watch(mem)
        if packet.depth_stencil is not None:
            self._watch(packet.depth_stencil)
        for tex in packet.state.textures.values():
            self._watch(tex)
            for face in tex.levels:
                for level in face:
                    self._watch(level)
        self.add(packet)
        return True

    def accepts(self, packet: DrawPacket) -> bool:
        """Whether `packet` can join the queued pass (see the module docstring).  Everything
        `keys.make_key` reads is compared — the state apart from World (never a key input),
        the primitive class, targets and their formats, declaration, layout — so an accepted
        packet has the queue's key without computing it."""
        first = self.packets[0]
        return (packet.primitive_count > 0
                and packet.depth_stencil is first.depth_stencil
                and packet.render_targets == first.render_targets
                and (packet.elements is first.elements or packet.elements == first.elements)
                and (packet.varyings is first.varyings or packet.varyings == first.varyings)
                and primitive_class(packet.primitive_type) == self.key.primitive
                and packet.pretransformed == first.pretransformed
                and same_state(first.state, packet.state, self.world_differs))

    def add(self, packet: DrawPacket) -> None:
        """Queue `packet` (accepted) and watch the vertex buffers it reads (already watched
        when it reads the streams of the packet queued before it)."""
        packets = self.packets
        if self.world_differs:
            n = len(packets)
            if n == self._worlds.shape[0]:
                grown = np.empty((max(64, 2 * n), 4, 4), dtype=np.float32)
                grown[:n] = self._worlds[:n]
                self._worlds = grown
            self._worlds[n] = packet.state.world[0]
        if packets and packet.streams is packets[-1].streams:
            packets.append(packet)
            return
        packets.append(packet)
        hook = self.hook
        for stream in packet.streams:
            if stream is not None:
                mem = stream.memory
                if mem is not None and mem.pending_draws is not hook:
                    self._watch(mem)

    def _watch(self, mem) -> None:
        pending = mem.pending_draws
        if pending is self.hook:
            return
        if pending is not None:           # another device's queue uses it: run that first
            pending()
        mem.pending_draws = self.hook
        self._watched.append(mem)

    def take(self) -> tuple:
        """(key, packets, worlds) of the queue — `worlds` the ``(len(packets), 4, 4)`` World 0
        of the packets when they may differ in it, else None — which is left empty and
        watching nothing (so that running the packets may touch the memory freely)."""
        for mem in self._watched:
            if mem.pending_draws is self.hook:
                mem.pending_draws = None
        worlds = self._worlds[:len(self.packets)].copy() if self.world_differs else None
        out = (self.key, self.packets, worlds)
        self._watched = []
        self.packets = []
        self.key = None
        return out


def _same_input(p: DrawPacket, q: DrawPacket, streams: tuple) -> bool:
    """Whether `assemble` makes the same vertices and primitives of packets `p` and `q` of
    one declaration, which reads the `streams` numbered."""
    if not (p.indices is q.indices and p.primitive_type == q.primitive_type
            and p.primitive_count == q.primitive_count and p.start_vertex == q.start_vertex
            and p.base_vertex_index == q.base_vertex_index
            and p.instance_count == q.instance_count):
        return False
    if p.streams is q.streams:
        return True
    for n in streams:
        a, b = p.streams[n], q.streams[n]
        if a is not b and (a is None or b is None or a.data is not b.data or a.offset != b.offset
                           or a.stride != b.stride or a.frequency != b.frequency):
            return False
    return True


def _tiled(first: Assembled, d: int) -> Assembled:
    """`_combine` of `d` times the same input."""
    if d == 1:
        return first
    v, npr = first.n_vertices, first.prims.shape[0]
    vbase = np.arange(d, dtype=np.int64) * v
    return Assembled({k: np.tile(a, (d, 1)) for k, a in first.attrs.items()},
                     (first.prims[None] + vbase[:, None, None]).reshape(-1, first.prims.shape[1]),
                     (first.provoking[None] + vbase[:, None]).reshape(-1),
                     (first.prim_id[None] + (np.arange(d, dtype=np.int64) * npr)[:, None]).reshape(-1),
                     d * v, first.unit_range)


def _combine(pieces: list) -> Assembled:
    """One `Assembled` of the pieces in order: attributes stacked, primitive rows and
    numbers offset by the vertices and primitives before them."""
    first = pieces[0]
    if all(a is first for a in pieces):          # one input drawn again and again: tile it
        return _tiled(first, len(pieces))
    nv = np.array([a.n_vertices for a in pieces], dtype=np.int64)
    npr = np.array([a.prims.shape[0] for a in pieces], dtype=np.int64)
    vbase = np.repeat(np.cumsum(nv) - nv, npr)
    pbase = np.repeat(np.cumsum(npr) - npr, npr)
    attrs = {k: np.concatenate([a.attrs[k] for a in pieces]) for k in first.attrs}
    return Assembled(attrs, np.concatenate([a.prims for a in pieces]) + vbase[:, None],
                     np.concatenate([a.provoking for a in pieces]) + vbase,
                     np.concatenate([a.prim_id for a in pieces]) + pbase,
                     int(nv.sum()), first.unit_range)


def passes(packets: list, deduplicate: bool, worlds: np.ndarray | None):
    """The queued packets as passes ``(first packet, (Assembled, world))`` for
    `Pipeline.draw`: consecutive packets whose attributes have the same names and ranges
    (a stream bound in one and not in another changes them) share a pass.  `worlds` is
    World 0 per packet (`DrawQueue.take`) or None; `world` is then the ``(n, 4, 4)`` World 0
    of every stacked vertex of the pass, else None."""
    streams = tuple(sorted({e.Stream for e in packets[0].elements}))
    pieces = []
    prev = asm = None
    for p in packets:
        if prev is None or not _same_input(p, prev, streams):
            asm = assemble(p, deduplicate)
        pieces.append(asm)
        prev = p
    if asm is pieces[0]:                 # one input drawn again and again: one pass
        world = None if worlds is None else np.repeat(worlds, asm.n_vertices, axis=0)
        yield packets[0], (_tiled(asm, len(pieces)), world)
        return
    start = 0
    while start < len(packets):
        shape = (tuple(pieces[start].attrs), pieces[start].unit_range)
        end = start + 1
        while end < len(packets) and (pieces[end] is pieces[end - 1] or
                                      (tuple(pieces[end].attrs), pieces[end].unit_range) == shape):
            end += 1
        run = pieces[start:end]
        world = None
        if worlds is not None:
            world = np.repeat(worlds[start:end], [a.n_vertices for a in run], axis=0)
        yield packets[start], (_combine(run), world)
        start = end
