"""The output merger's three strategies (unique pixels, layers by pixel rank, layers by
primitive) must give the same bits: the same scenes are drawn with the strategy forced each
way and compared with each other, byte for byte, counts included."""

import numpy as np
import pytest
from packets_hal import argb, packet, state, surface

import pyd3d9.hal.output_merger as om
from pyd3d9.hal.options import HalOptions
from pyd3d9.hal.device import HalDevice

W = H = 20
STATES = {
    "depth-less": {23: 2},
    "depth-notequal": {23: 6},
    "depth-greaterequal-nowrite": {23: 7, 14: 0},
    "stencil-two-sided": {52: 1, 56: 8, 55: 7, 54: 4, 185: 1, 189: 8, 188: 8, 186: 3, 57: 5,
                          23: 4},
    "stencil-equal-masked": {52: 1, 56: 3, 55: 7, 57: 0x22, 58: 0x0F, 59: 0x3F},
    "blend-srcalpha": {7: 0, 27: 1, 19: 5, 20: 6},
    "blend-add-depth": {27: 1, 19: 2, 20: 2, 23: 4},
    "alpha-test": {15: 1, 24: 0x80, 25: 7, 23: 2},
    "wireframe": {8: 2, 23: 4},
    "colour-mask": {168: 0x5, 27: 1, 19: 9, 20: 4, 171: 3},
}


def _scene(seed: int, n: int):
    """`n` overlapping random triangles of mixed winding, depth and colour (alpha too)."""
    rng = np.random.default_rng(seed)
    verts = []
    for _ in range(n):
        cx, cy = rng.uniform(0, W), rng.uniform(0, H)
        z = float(rng.uniform(0.05, 0.95))
        for _ in range(3):
            c = argb(*(int(v) for v in rng.integers(0, 256, 4)))
            verts.append((cx + rng.uniform(-9, 9), cy + rng.uniform(-9, 9),
                          z + float(rng.uniform(-0.04, 0.04)), 1.0, c))
    return verts


def _draw(rs: dict, verts, minimum: int, batch: int = 1 << 17):
    rt, ds = surface(21, W, H), surface(75, W, H)
    dev = HalDevice(options=HalOptions(primitive_layer_min=minimum, fragment_batch=batch))
    dev.clear([(0, 0, W, H)], 7, 0xFF102030, 0.6, 2, (rt, None, None, None), ds)
    counts = [dev.draw(packet(4, len(part) // 3, state(W, H, rs), rt, ds, verts=part))
              for part in (verts[:30], verts[30:])]
    return counts, rt.bits.tobytes(), ds.bits.tobytes()


@pytest.mark.parametrize("name", sorted(STATES))
def test_strategies_agree(name):
    verts = _scene(len(name), 24)
    by_pixel = _draw(STATES[name], verts, 1 << 40)
    by_primitive = _draw(STATES[name], verts, 1)
    assert by_pixel[0][0] > 0
    assert by_primitive == by_pixel


@pytest.mark.parametrize("name", ["depth-less", "depth-notequal", "stencil-two-sided", "blend-srcalpha"])
def test_one_primitive_per_batch_agrees(name):
    """Batches of a single primitive (whose layers and last writers are trivial) merge as
    the pixel-sorted batches of the whole draw do."""
    verts = _scene(len(name), 24)
    by_pixel = _draw(STATES[name], verts, 1 << 40)
    assert _draw(STATES[name], verts, 1, batch=1) == by_pixel


def test_primitive_layers_used_for_big_primitives(monkeypatch):
    """A draw of few big overlapping primitives takes the primitive path, without sorting."""
    seen = []
    real = om.fragment_order
    monkeypatch.setattr(om, "fragment_order", lambda *a: seen.append(real(*a)) or seen[-1])
    big = [(-1.0, -1.0), (900.0, -1.0), (-1.0, 900.0)]
    verts = [(x, y, z, 1.0, 0xFF00FF00) for z in (0.5, 0.4) for x, y in big]
    rt, ds = surface(21, 128, 128), surface(75, 128, 128)
    HalDevice().clear([(0, 0, 128, 128)], 6, 0, 1.0, 0, (rt, None, None, None), ds)
    assert HalDevice().draw(packet(4, 2, state(128, 128, {23: 2}), rt, ds, verts=verts)) == 2 * 128 * 128
    assert seen[-1][1] == om.BY_PRIMITIVE


@pytest.mark.parametrize("rs", [{7: 0}, {7: 0, 29: 1}, {7: 0, 27: 1, 19: 5, 20: 6}, {23: 4},
                                {23: 2, 195: 0.01, 175: 0.5}])
def test_run_shading_agrees_with_gathered_shading(monkeypatch, rs):
    """Colours and depths interpolated run by run (vertex values broadcast) equal the
    gathered ones, the linear fallback for s = 0 or non-finite included (rhw 0, inf, < 0)."""
    from packets_hal import TL_SPEC
    rng = np.random.default_rng(7)
    rhws = [1.0, 0.5, 0.0, float("inf"), -2.0, 3.0]
    verts = [(float(rng.uniform(-4, W + 4)), float(rng.uniform(-4, H + 4)), float(rng.uniform(0, 1)),
              rhws[int(rng.integers(0, len(rhws)))], argb(*(int(v) for v in rng.integers(0, 256, 4))),
              argb(*(int(v) for v in rng.integers(0, 256, 4)))) for _ in range(60)]
    out = []
    for minimum in (1, 1 << 40):
        rt, ds = surface(21, W, H), surface(75, W, H)
        HalDevice().clear([(0, 0, W, H)], 6, 0, 0.7, 0, (rt, None, None, None), ds)
        n = HalDevice(options=HalOptions(run_shading_min=minimum)).draw(packet(4, 20, state(W, H, rs), rt, ds, verts=verts, layout="ffffcc",
                                    elements=TL_SPEC))
        out.append((n, rt.bits.tobytes(), ds.bits.tobytes()))
    assert out[0][0] > 0 and out[0] == out[1]


@pytest.mark.parametrize("fmt", [80, 75, 71, 82, 83])
@pytest.mark.parametrize("rs", [{23: 2}, {23: 4}, {23: 5}, {23: 7}, {23: 2, 14: 0},
                                {23: 4, 195: -0.02, 175: 1.5}, {23: 2, 15: 1, 24: 0x80, 25: 5}])
def test_early_depth_cull_changes_nothing(monkeypatch, fmt, rs):
    """Big overlapping triangles (depth beyond [0, 1], NaN and infinities included) draw the
    same bits and counts with the early depth cull as without it, and it does cull."""
    import pyd3d9.hal.depth as depth
    rng = np.random.default_rng(fmt + len(rs))
    zs = list(rng.uniform(-0.2, 1.2, 30)) + [float("nan"), float("inf"), float("-inf")]
    verts = []
    for _ in range(40):                     # each triangle near one depth, as quads would be
        z = float(zs[int(rng.integers(0, len(zs)))])
        verts += [(float(rng.uniform(-30, 2 * W + 30)), float(rng.uniform(-30, 2 * H + 30)),
                   z + float(rng.uniform(-0.05, 0.05)), 1.0,
                   argb(*(int(v) for v in rng.integers(0, 256, 4)))) for _ in range(3)]
    culled = []
    real = depth.DepthCull.samples

    def recording(self, pix, tri):
        keep = real(self, pix, tri)
        culled.append(int((~keep).sum()))
        return keep
    monkeypatch.setattr(depth.DepthCull, "samples", recording)
    out = []
    for minimum in (0, 1 << 40):
        rt, ds = surface(21, 2 * W, 2 * H), surface(fmt, 2 * W, 2 * H)
        dev = HalDevice(options=HalOptions(early_cull_min_area=minimum, coarse_depth_cull=False))
        dev.clear([(0, 0, 2 * W, 2 * H)], 7, 0, 0.8, 0, (rt, None, None, None), ds)
        counts = [dev.draw(packet(4, 10, state(2 * W, 2 * H, {136: 0, **rs}), rt, ds,  # no z clip
                                  verts=verts[k:k + 30]))
                  for k in range(0, len(verts), 30)]
        out.append((counts, rt.bits.tobytes(), ds.bits.tobytes()))
    assert sum(culled) > 0 and sum(out[0][0]) > 0
    assert out[0] == out[1]


@pytest.mark.parametrize("prim, count, rs", [(4, 3, {}), (4, 3, {8: 2}), (4, 3, {8: 1, 154: 7.0}),
                                             (2, 6, {}), (3, 8, {16: 0}), (1, 12, {154: 9.0})])
def test_touched_rect_changes_nothing(monkeypatch, prim, count, rs):
    """Working arrays cut to the draw's reach give the same bits and counts as the whole
    allowed rect — lines rounding beyond their endpoints' box and big points included."""
    import pyd3d9.hal.pipeline as pipeline
    rng = np.random.default_rng(prim * 10 + count)
    verts = [(float(rng.integers(8, 16)) + 0.7, float(rng.integers(8, 16)) + 0.7,
              float(rng.uniform(0.1, 0.9)), 1.0, argb(*(int(v) for v in rng.integers(0, 256, 4))))
             for _ in range(24)]
    out = []
    for cut in (True, False):
        if not cut:
            monkeypatch.setattr(pipeline, "touched_rect", lambda res, scr, rect, psize: rect)
        rt, ds = surface(21, 2 * W, 2 * H), surface(75, 2 * W, 2 * H)
        dev = HalDevice()
        dev.clear([(0, 0, 2 * W, 2 * H)], 7, 0xFF203040, 0.8, 0, (rt, None, None, None), ds)
        n = dev.draw(packet(prim, count, state(2 * W, 2 * H, {22: 1, **rs}), rt, ds, verts=verts))
        out.append((n, rt.bits.tobytes(), ds.bits.tobytes()))
    assert out[0][0] > 0 and out[0] == out[1]
