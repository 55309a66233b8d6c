"""HAL finds a triangle's quads from the span rasterizer's runs (quads.triangle_quads):
the cases that way of working has to get right, each against REF's pixel-by-pixel quads
(contract §10) and against hand-worked quads — slivers whose two pixel rows fall in
separate runs of one quad row (in either order), triangles far larger than the target,
and huge ones (beyond 2²¹ pixels: exact Python-integer edge values)."""

import numpy as np

from packets_hal import TL_SPEC, argb, packet, state, surface
from pyd3d9.hal.device import HalDevice
from pyd3d9.ref.device import RefDevice

W = H = 10
F, T = False, True


def _packet(xy, count=None):
    colours = [argb(255, 255, 0, 0), argb(128, 0, 255, 0), argb(0, 0, 0, 255)]
    rows = [(x, y, 0.25 + 0.125 * (i % 3), 1.0 + (i % 3), colours[i % 3], 0)
            for i, (x, y) in enumerate(xy)]
    return packet(4, count or len(xy) // 3, state(W, H, {7: 0}), surface(21, W, H), verts=rows,
                  layout="ffffcc", elements=TL_SPEC)


def _records(backend, pk):
    return [(r.primitive, r.qx, r.qy, r.mask, r.values.tobytes()) for r in backend.quads(pk)]


def _both(xy):
    pk = _packet(xy)
    ref = _records(RefDevice(), pk)
    assert _records(HalDevice(), pk) == ref
    return [(p, qx, qy, mask) for p, qx, qy, mask, _v in ref]


def test_sliver_with_two_runs_in_one_quad_row_right_run_on_top():
    # row 0 covers x = 8 only, row 1 covers x = 1 and 2: quad row 0 holds quads 0, 2 (from
    # row 1) and 8 (from row 0), in x order
    assert _both([(0.04, 1.04), (10.52, -0.41), (0.04, 1.38)]) == [
        (0, 0, 0, (F, F, F, T)), (0, 2, 0, (F, F, T, F)), (0, 8, 0, (T, F, F, F))]


def test_sliver_with_two_runs_in_one_quad_row_left_run_on_top():
    # the same sliver mirrored about x = 4.5: row 0 covers x = 1, row 1 covers x = 8 and 7
    assert _both([(8.96, 1.04), (-1.52, -0.41), (8.96, 1.38)]) == [
        (0, 0, 0, (F, T, F, F)), (0, 6, 0, (F, F, F, T)), (0, 8, 0, (F, F, T, F))]


def _full_quads(primitive):
    return [(primitive, qx, qy, (T, T, T, T)) for qy in range(0, H, 2) for qx in range(0, W, 2)]


def test_triangles_far_larger_than_the_target_cover_every_quad():
    big = [(-900.0, -700.0), (1900.0, -650.0), (-800.0, 2100.0)]
    assert _both(big) == _full_quads(0)


def test_huge_triangles_with_python_integer_edges_match_ref():
    huge = [(-4.0e6, -3.5e6), (5.0e6, -3.0e6), (-3.0e6, 6.0e6)]
    small = [(1.0, 1.0), (6.0, 2.0), (2.0, 7.0)]
    assert _both(huge) == _full_quads(0)
    records = _both(huge + small)
    assert records[:25] == _full_quads(0)
    assert len(records) > 25 and {r[0] for r in records[25:]} == {1}


def test_big_triangle_strip_shaded_rows_and_derivatives_match_ref():
    """What the pixel stage sees (values and coarse derivatives of every quad pixel) for
    two triangles that share the target's diagonal and reach past its border."""
    xy = [(-3.5, -2.25), (13.25, -2.5), (-2.75, 12.5), (13.25, -2.5), (12.5, 13.75), (-2.75, 12.5)]

    def seen(backend):
        rows = []

        def stage(layout, values, ddx, ddy):
            rows.extend(np.concatenate([values, ddx, ddy], axis=1).tolist())
            return [np.tile(np.float32([0.5, 0.25, 1.0, 1.0]), (len(values), 1))]
        backend.pixel_stage_override = stage
        backend.draw(_packet(xy))
        return rows
    ref = seen(RefDevice())
    assert len(ref) >= 4 * 25 and any(any(r[len(r) // 3:]) for r in ref)
    assert seen(HalDevice()) == ref
