"""HAL's quad rasterizer against REF's (contract §10): both devices report the same
`QuadRecord`s for the same packet, and a `pixel_stage_override` sees the same rows, with
the same coarse derivatives, on both. The packets are built once and handed to both
backends; REF is the independent scalar transcription of the same contract."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from packets_hal import TL, TL_SPEC, argb, packet, state, surface
from pyd3d9.hal.device import HalDevice
from pyd3d9.ref.device import RefDevice

W = H = 10
coords = st.floats(-3.0, 13.0, allow_nan=False, width=32)
vertex = st.tuples(coords, coords, st.floats(0.0, 1.0, width=32), st.floats(0.25, 4.0, width=32),
                   st.integers(0, 0xFFFFFFFF), st.integers(0, 0xFFFFFFFF))


def _packet(verts, rs=None):
    rows = [(x, y, z, rhw, c, s) for x, y, z, rhw, c, s in verts]
    return packet(4, len(verts) // 3, state(W, H, {7: 0, **(rs or {})}), surface(21, W, H),
                  verts=rows, layout="ffffcc", elements=TL_SPEC)


def _records(backend, pk):
    return [(r.primitive, r.piece, r.qx, r.qy, r.mask, r.values.tobytes())
            for r in backend.quads(pk)]


@settings(max_examples=40, deadline=None)
@given(verts=st.lists(vertex, min_size=3, max_size=12).map(lambda v: v[:len(v) // 3 * 3]),
       flat=st.booleans())
def test_quad_records_match(verts, flat):
    pk = _packet(verts, {9: 1} if flat else None)
    ref, hal = _records(RefDevice(), pk), _records(HalDevice(), pk)
    assert hal == ref


def test_quad_records_are_not_empty():
    """A triangle that covers pixels reports quads on both (the comparison above is not
    between two empty lists)."""
    verts = [(0.5, 0.5, 0.5, 1.0, argb(255, 255, 0, 0), 0), (7.5, 0.5, 0.25, 2.0, argb(255, 0, 255, 0), 0),
             (0.5, 6.5, 1.0, 0.5, argb(255, 0, 0, 255), 0)]
    pk = _packet(verts)
    ref = _records(RefDevice(), pk)
    assert len(ref) > 4 and any(not all(r[4]) for r in ref)      # quads with helper pixels
    assert _records(HalDevice(), pk) == ref


def _seen_by_override(backend, pk):
    rows = []

    def stage(layout, values, ddx, ddy):
        rows.extend(np.concatenate([values, ddx, ddy], axis=1).tolist())
        return [np.tile(np.float32([0.5, 0.25, 1.0, 1.0]), (len(values), 1))]
    backend.pixel_stage_override = stage
    backend.draw(pk)
    return sorted(map(tuple, rows))


def test_override_sees_the_same_rows_and_derivatives():
    verts = [(0.5, 0.5, 0.5, 1.0, argb(255, 255, 0, 0), 0), (8.5, 1.5, 0.25, 2.0, argb(128, 0, 255, 0), 0),
             (1.5, 7.5, 1.0, 0.5, argb(0, 0, 0, 255), 0),
             (9.0, 9.0, 0.5, 1.0, argb(255, 255, 255, 0), 0), (3.0, 9.5, 0.5, 1.0, argb(255, 0, 0, 0), 0),
             (9.5, 2.0, 0.5, 4.0, argb(255, 9, 9, 9), 0)]
    ref = _seen_by_override(RefDevice(), _packet(verts))
    hal = _seen_by_override(HalDevice(), _packet(verts))
    assert len(ref) > 16 and len(ref) % 4 == 0
    assert hal == ref
