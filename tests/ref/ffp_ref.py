"""Fixed-function scenes drawn on REF from DrawPackets: lit, fogged and blended vertices.

These tests hand REF the packet the runtime would build (tests/hal/test_hal_ffp_exact.py
runs the same tests on HAL). Vertices are FVF rows
(`pyd3d9.testing.vertices`), their declaration `pyd3d9.fvf.declaration_from_fvf`, so the
FVF's NORMAL, XYZBn and LASTBETA elements are decoded as the runtime would declare them.

Expected values are float64 evaluations of the contract §11 formulas written out in each
test, turned into bytes by `unorm8`; `unorm8` refuses a value within 1e-4 of a rounding
boundary, where float32 and float64 could round apart, so every expected byte is certain.
"""

from __future__ import annotations

import math

import numpy as np
from packets_ref import A8R8G8B8, POINTLIST, f2dw, packet, pixels32, snapshot, surface

from pyd3d9.fvf import declaration_from_fvf
from pyd3d9.ref.device import RefDevice
from pyd3d9.state import LightSnapshot
from pyd3d9.testing import vertices

POINT, SPOT, DIRECTIONAL = 1, 2, 3
A32B32G32R32F = 116
SIZE = 8


_LIGHT_DEFAULTS = dict(Direction=(0, 0, 1))


def light(Type=DIRECTIONAL, index=0, **fields) -> LightSnapshot:
    """An enabled light with D3DLIGHT9's zero defaults (pass what the test sets)."""
    return LightSnapshot.of(index, Type, **{**_LIGHT_DEFAULTS, **fields})


def material(diffuse=(0, 0, 0, 0), ambient=(0, 0, 0, 0), specular=(0, 0, 0, 0),
             emissive=(0, 0, 0, 0), power=0.0):
    """A D3DMATERIAL9 as the snapshot holds it: ((D, A, S, E), Power)."""
    return (tuple(diffuse), tuple(ambient), tuple(specular), tuple(emissive), float(power))


def unorm8(x: float) -> int:
    """Contract §8 `trunc(sat(x)·255 + 0.5)` of an expected float64 value."""
    x = 0.0 if x != x else min(max(x, 0.0), 1.0)
    t = x * 255 + 0.5
    assert x in (0.0, 1.0) or abs(t - round(t)) > 1e-4, f"{x} lies on a rounding boundary"
    return int(t)


def argb(r, g, b, a=1.0) -> int:
    """The D3DCOLOR an A8R8G8B8 target stores for float RGBA (each `unorm8`)."""
    return (unorm8(a) << 24) | (unorm8(r) << 16) | (unorm8(g) << 8) | unorm8(b)


def centre(px: int, py: int) -> tuple:
    """Clip (x, y) (w = 1) of pixel (px, py)'s centre in the SIZE×SIZE viewport."""
    return ((px + 0.5) / (SIZE / 2) - 1.0, 1.0 - (py + 0.5) / (SIZE / 2))


def draw(fvf: int, rows, primitive_type=POINTLIST, count=None, rs=None, fmt=A8R8G8B8, **state):
    """Draw FVF `rows` on a fresh SIZE×SIZE target of `fmt` (cleared to 0) with render
    states `rs` over the defaults (LIGHTING FALSE, POINTSIZE 1), and snapshot keywords
    (lights, material, world, view, projection); returns the target's memory."""
    data = vertices(fvf, rows)
    elements = declaration_from_fvf(fvf)
    table = {154: 1.0}                                   # D3DRS_POINTSIZE
    table.update(rs or {})
    st = snapshot(SIZE, SIZE, table, **state)
    rt = surface(fmt, SIZE, SIZE)
    if count is None:
        count = {1: len(rows), 4: len(rows) // 3, 5: len(rows) - 2}[primitive_type]
    pretransformed = (fvf & 0x400E) == 0x4
    pk = packet(data.tobytes(), elements, data.dtype.itemsize, primitive_type, count, rt, st,
                pretransformed=pretransformed)
    RefDevice().draw(pk)
    return rt


def float_pixels(rt) -> np.ndarray:
    """An A32B32G32R32F target as an (h, w, 4) float32 RGBA array."""
    return rt.bits[:rt.height, :rt.width * 16].copy().view("<f4").reshape(rt.height, rt.width, 4)


def norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


__all__ = ["POINT", "SPOT", "DIRECTIONAL", "A32B32G32R32F", "SIZE", "light", "material",
           "unorm8", "argb", "centre", "draw", "float_pixels", "norm", "pixels32", "f2dw"]
