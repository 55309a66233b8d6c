"""The varying layout: what a draw carries from the vertex stage to the pixel stage.

This is shared *data* (DESIGN.md §2), built once per draw by the runtime and handed to a
backend in the `DrawPacket`. Clipping, interpolation and the pixel stage of both devices
read it instead of fixed attribute positions, so a new varying (a texcoord set, a fog
factor, a shader output) is added here, in one place, and every stage carries it.

A layout is an ordered tuple of `Varying(semantic, index, components)`. The position is
always first (`POSITION`, 0, 4: clip-space x, y, z, w, or screen x, y, z, rhw for
pretransformed vertices). Every varying has a fixed `offset` into one flat float32 vector
per vertex (`width` floats in all), so a backend may store a vertex as a list (REF) or a
draw's vertices as one `(N, width)` table (HAL) and interpolate whole rows.

Interpolation (pipeline contract §5): every varying except the position is interpolated
perspective-correct; a `flat_shaded` varying (the colours, `COLOR` semantic) takes the
provoking vertex's value instead when `D3DRS_SHADEMODE` is `D3DSHADE_FLAT`, as D3D9 applies
SHADEMODE to colours only.
"""

from __future__ import annotations

from typing import NamedTuple

from .constants import (D3DDECLTYPE_FLOAT1, D3DDECLTYPE_FLOAT2, D3DDECLTYPE_FLOAT3,
                        D3DDECLUSAGE_TEXCOORD, D3DFOG_NONE, D3DPT_POINTLIST, D3DFILL_POINT,
                        D3DRS_FILLMODE, D3DRS_FOGENABLE, D3DRS_FOGTABLEMODE)

__all__ = ["POSITION", "COLOR", "TEXCOORD", "FOG", "PSIZE", "Varying", "VaryingLayout",
           "ffp_layout"]

POSITION = "POSITION"
COLOR = "COLOR"
TEXCOORD = "TEXCOORD"
FOG = "FOG"
PSIZE = "PSIZE"

# Floats a declaration type yields for a texture coordinate (spec §4: FLOAT1..3 give 1..3,
# everything else is read as 4 components).
_DECL_COMPONENTS = {D3DDECLTYPE_FLOAT1: 1, D3DDECLTYPE_FLOAT2: 2, D3DDECLTYPE_FLOAT3: 3}


class Varying(NamedTuple):
    """One varying: its semantic (`COLOR`, `TEXCOORD`, …), semantic index, float count."""

    semantic: str
    index: int
    components: int

    @property
    def flat_shaded(self) -> bool:
        """True when `D3DSHADE_FLAT` replaces this varying by the provoking vertex's value."""
        return self.semantic == COLOR


class VaryingLayout:
    """An ordered, immutable tuple of varyings with their offsets in the per-vertex vector.

    Equal layouts compare and hash equal, so a backend may key its built stages on one.
    """

    __slots__ = ("varyings", "offsets", "width", "_by_name", "_hash")

    def __init__(self, varyings):
        varyings = tuple(Varying(*v) for v in varyings)
        if not varyings or varyings[0] != Varying(POSITION, 0, 4):
            raise ValueError("a varying layout starts with (POSITION, 0, 4)")
        offsets, at = [], 0
        for v in varyings:
            offsets.append(at)
            at += v.components
        self.varyings = varyings
        self.offsets = tuple(offsets)
        self.width = at
        self._by_name = {(v.semantic, v.index): i for i, v in enumerate(varyings)}
        if len(self._by_name) != len(varyings):
            raise ValueError(f"a varying appears twice in {varyings}")
        self._hash = hash(varyings)

    def __eq__(self, other):
        return isinstance(other, VaryingLayout) and self.varyings == other.varyings

    def __hash__(self):
        return self._hash

    def __iter__(self):
        return iter(self.varyings)

    def __len__(self):
        return len(self.varyings)

    def __repr__(self):
        return f"VaryingLayout({list(self.varyings)})"

    def has(self, semantic: str, index: int = 0) -> bool:
        """True when the layout carries (semantic, index)."""
        return (semantic, index) in self._by_name

    def offset(self, semantic: str, index: int = 0) -> int:
        """The first float of (semantic, index) in the per-vertex vector (KeyError if absent)."""
        return self.offsets[self._by_name[(semantic, index)]]

    def slice(self, semantic: str, index: int = 0) -> slice:
        """The floats of (semantic, index) in the per-vertex vector, as a slice."""
        i = self._by_name[(semantic, index)]
        return slice(self.offsets[i], self.offsets[i] + self.varyings[i].components)

    def flat_columns(self) -> tuple:
        """The per-vertex float indices that `D3DSHADE_FLAT` takes from the provoking vertex."""
        return tuple(c for v, o in zip(self.varyings, self.offsets) if v.flat_shaded
                     for c in range(o, o + v.components))


_layout_cache: dict = {}


def ffp_layout(elements, primitive_type: int, rs) -> VaryingLayout:
    """The layout of a fixed-function vertex stage for a draw.

    Position, diffuse (`COLOR` 0) and specular (`COLOR` 1, both 4 floats, present whether or
    not the declaration has them: missing colours take contract §1's defaults), then the
    per-vertex fog factor (`FOG`, 1 float) when the draw fogs per vertex (FOGENABLE with
    FOGTABLEMODE NONE: vertex fog, or specular-alpha fog, contract §11.4; table fog is
    computed per pixel and needs no varying), then the point size (`PSIZE`, 1 float) when the draw rasterizes points (a point list, or
    `D3DFILL_POINT`), then each declared `TEXCOORD` set in index order with the float count
    its declaration type yields. `elements` are the declaration's `VertexElement`s, `rs` the
    render-state table. Layouts are interned: equal inputs give the same object.
    """
    points = primitive_type == D3DPT_POINTLIST or int(rs[D3DRS_FILLMODE]) == D3DFILL_POINT
    sets: dict = {}
    for e in elements:
        if e.Usage == D3DDECLUSAGE_TEXCOORD:
            sets[e.UsageIndex] = max(sets.get(e.UsageIndex, 0), _DECL_COMPONENTS.get(e.Type, 4))
    texcoords = tuple(sorted(sets.items()))
    fog = bool(rs[D3DRS_FOGENABLE]) and int(rs[D3DRS_FOGTABLEMODE]) == D3DFOG_NONE
    key = (points, fog, texcoords)
    layout = _layout_cache.get(key)
    if layout is None:
        varyings = [(POSITION, 0, 4), (COLOR, 0, 4), (COLOR, 1, 4)]
        if fog:
            varyings.append((FOG, 0, 1))
        if points:
            varyings.append((PSIZE, 0, 1))
        varyings += [(TEXCOORD, index, components) for index, components in texcoords]
        layout = _layout_cache[key] = VaryingLayout(varyings)
    return layout
