"""The coarse early depth cull (whole row pieces rejected against `target.CoarseDepth`)
must change nothing: the same depth-complex scenes are drawn with it forced on and off (and
with no early cull at all), compared byte for byte, counts included, and the bound it
keeps across a draw must equal a fresh one wherever it is read."""

import numpy as np
import pytest
from packets_hal import argb, packet, state, surface

import pyd3d9.hal.depth as depth
from pyd3d9.hal.depth import COARSE_CHUNK, CoarseDepth
from pyd3d9.hal.device import HalDevice
from pyd3d9.hal.options import HalOptions

W, H = 75, 41               # not a multiple of COARSE_CHUNK: the last piece is partial


def _quads(seed: int, n: int, zs=None):
    """`n` big overlapping quads (two triangles each) near one depth each."""
    rng = np.random.default_rng(seed)
    verts = []
    for _ in range(n):
        x0, y0 = rng.uniform(-10, W * 0.5), rng.uniform(-10, H * 0.5)
        x1, y1 = x0 + rng.uniform(W * 0.3, W), y0 + rng.uniform(H * 0.3, H)
        z = float(rng.uniform(-0.1, 1.1) if zs is None else zs[int(rng.integers(0, len(zs)))])
        corners = [(x0, y0), (x1, y0), (x0, y1), (x0, y1), (x1, y0), (x1, y1)]
        cols = [argb(255, *(int(v) for v in rng.integers(0, 256, 3))) for _ in range(4)]
        for (x, y), c in zip(corners, [cols[0], cols[1], cols[2], cols[2], cols[1], cols[3]]):
            verts.append((x, y, z + float(rng.uniform(-0.03, 0.03)), 1.0, c))
    return verts


def _render(mode: str, rs: dict, verts, fmt: int, viewport=None, scissor=None):
    rt, ds = surface(21, W, H), surface(fmt, W, H)
    dev = HalDevice(options=HalOptions(coarse_depth_cull=mode == "coarse",
                                       early_cull_min_area=1 << 40 if mode == "none" else 0,
                                       fragment_batch=1500))       # many batches per draw
    dev.clear([(0, 0, W, H)], 7, 0xFF102030, 0.9, 0, (rt, None, None, None), ds)
    # CLIPPING FALSE: the pretransformed depths beyond [0, 1] reach the depth test
    snap = state(W, H, {136: 0, **rs}, viewport=viewport, scissor=scissor)
    counts = [dev.draw(packet(4, 12, snap, rt, ds, verts=verts[k:k + 36]))
              for k in range(0, len(verts), 36)]
    return counts, rt.bits.tobytes(), ds.bits.tobytes()


@pytest.mark.parametrize("fmt", [80, 75, 71, 82])
@pytest.mark.parametrize("rs", [{23: 2}, {23: 4}, {23: 5, 14: 1}, {23: 7}, {23: 2, 14: 0},
                                {23: 4, 195: -0.02, 175: 1.5}, {23: 2, 15: 1, 24: 0x80, 25: 5},
                                {23: 4, 174: 1}])
def test_coarse_cull_changes_nothing(monkeypatch, fmt, rs):
    """On, off and no early cull give the same bits and counts, and the coarse test does
    reject pieces (depth beyond [0, 1], NaN and infinities included; GREATER scenes start
    from a cleared 0.9, so their later quads pass)."""
    rejected = []
    real = depth.DepthCull.pieces

    def recording(self, row, piece, tri):
        keep = real(self, row, piece, tri)
        rejected.append(int((~keep).sum()))
        return keep
    monkeypatch.setattr(depth.DepthCull, "pieces", recording)
    verts = _quads(fmt + len(rs), 24, list(np.linspace(-0.2, 1.2, 15)) +
                   [float("nan"), float("inf"), float("-inf")])
    scissor = (7, 3, W - 5, H - 2) if 174 in rs else None
    viewport = (3, 2, W - 3, H - 2, 0.0, 1.0) if 174 in rs else None
    out = {mode: _render(mode, rs, verts, fmt, viewport, scissor)
           for mode in ("coarse", "fine", "none")}
    assert sum(rejected) > 0 and sum(out["coarse"][0]) > 0
    assert out["coarse"] == out["fine"] == out["none"]


@pytest.mark.parametrize("largest", [True, False])
def test_coarse_bound_follows_writes(largest):
    """After writes through `write_depth`, the bound read is the max (min) of each piece."""
    from pyd3d9.hal.depth import DepthStencilTarget
    w, h = 2 * COARSE_CHUNK + 5, 9
    ds = DepthStencilTarget(surface(75, w + 3, h + 2), (3, 2, w + 3, h + 2))
    rng = np.random.default_rng(int(largest))
    ds.write_depth(np.arange(w * h), rng.integers(0, 1 << 24, w * h).astype(np.uint32))
    coarse = ds.coarse_depth(largest)
    for _ in range(4):
        pix = np.unique(rng.integers(0, w * h, 40))
        ds.write_depth(pix, rng.integers(0, 1 << 24, pix.size).astype(np.uint32))
        rows = ds.depth.reshape(h, w)
        reduce = np.max if largest else np.min
        want = np.stack([reduce(rows[:, c:c + COARSE_CHUNK], axis=1)
                         for c in range(0, w, COARSE_CHUNK)], axis=1)
        assert np.array_equal(coarse.current(), want)
    assert isinstance(coarse, CoarseDepth) and ds.coarse_depth(largest) is coarse
