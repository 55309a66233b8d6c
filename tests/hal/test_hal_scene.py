"""HAL scenes: a 640×480 smoke, the fast paths against the layered ones, the state cache.

The output merger has shortcuts (prefix-scan depth, write of the last fragment only) that
must equal the strictly layered, in-order result; forcing the layered path with states that
change no pixel (stencil ALWAYS/KEEP, blending ONE/ZERO) must give identical bytes.
"""

import numpy as np
import pytest
from packets_hal import argb, packet, state, surface

from pyd3d9.hal.device import HalDevice
from pyd3d9.hal.keys import make_key


def _scene(w, h, n, seed):
    rng = np.random.default_rng(seed)
    c = rng.uniform(-10, [w + 10, h + 10], (n, 1, 2))
    pts = (c + rng.uniform(-25, 25, (n, 3, 2))).reshape(-1, 2)
    v = np.zeros(len(pts), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("w", "<f4"), ("c", "<u4")])
    v["x"], v["y"] = pts[:, 0], pts[:, 1]
    v["z"] = np.repeat(rng.choice([0.25, 0.5, 0.75], n), 3)      # many exactly equal depths
    v["w"] = rng.uniform(0.5, 2.0, len(pts))
    v["c"] = rng.integers(0, 2 ** 32, len(pts), dtype=np.uint64).astype(np.uint32)
    return v.view(np.uint8).reshape(-1).copy(), 20


def _render(rs, w=64, h=48, n=300, seed=3, fmt=21, options=None):
    rt, ds = surface(fmt, w, h), surface(75, w, h)
    dev = HalDevice(options=options)
    dev.clear([(0, 0, w, h)], 7, argb(255, 10, 20, 30), 1.0, 0, (rt, None, None, None), ds)
    data, stride = _scene(w, h, n, seed)
    count = dev.draw(packet(4, n, state(w, h, rs), rt, ds, data=data, stride=stride))
    return count, rt.bits.copy(), ds.bits.copy()


@pytest.mark.parametrize("zfunc", [2, 4, 5, 7, 8])
@pytest.mark.parametrize("zwrite", [0, 1])
def test_prefix_depth_equals_layered(zfunc, zwrite):
    base = {23: zfunc, 14: zwrite}
    fast = _render(base)
    layered = _render({**base, 52: 1, 56: 8, 55: 1})         # stencil on: forces layers
    assert fast[0] == layered[0] and (fast[1] == layered[1]).all()
    assert (fast[2] == layered[2]).all()


def test_last_fragment_write_equals_layered_blend():
    fast = _render({})
    layered = _render({27: 1, 19: 2, 20: 1})                 # ONE, ZERO: plain replace, layered
    assert fast[0] == layered[0] and (fast[1] == layered[1]).all()


def test_alpha_test_path_equals_plain_when_always_passing():
    assert (_render({15: 1, 25: 8})[1] == _render({})[1]).all()


def test_smoke_640x480_blended_scene():
    w, h = 640, 480
    count, bits, _ = _render({27: 1, 19: 5, 20: 6, 22: 1}, w, h, 3000, seed=11)
    assert count > 100000
    assert len(np.unique(bits.view("<u4"))) > 1000


def test_cache_reuses_pipeline_and_ignores_values():
    dev = HalDevice()
    rt = surface(21, 8, 8)
    verts = [(0, 0, 0.5, 1, 0xFFFFFFFF), (8, 0, 0.5, 1, 0xFFFFFFFF), (0, 8, 0.5, 1, 0xFFFFFFFF)]
    for ref in (1, 2, 3):                                     # ALPHAREF is a value, not code
        dev.draw(packet(4, 1, state(8, 8, {7: 0, 24: ref, 193: ref}), rt, verts=verts))
    assert dev.cache.misses == 1 and dev.cache.hits == 2
    dev.draw(packet(4, 1, state(8, 8, {7: 0, 27: 1}), rt, verts=verts))
    assert dev.cache.misses == 2
    # states a disabled stage would read do not split the key
    a = make_key(packet(4, 1, state(8, 8, {19: 5}), rt, verts=verts), 4)
    b = make_key(packet(4, 1, state(8, 8, {19: 9}), rt, verts=verts), 4)
    assert a == b


@pytest.mark.parametrize("rs", [{}, {27: 1, 19: 5, 20: 6}, {52: 1, 55: 7, 14: 0}, {8: 2}, {8: 1, 154: 3.0}])
def test_batched_merge_equals_one_batch(rs):
    from pyd3d9.hal.options import HalOptions
    whole = _render(rs)
    batched = _render(rs, options=HalOptions(fragment_batch=700))
    assert whole[0] == batched[0] and (whole[1] == batched[1]).all() and (whole[2] == batched[2]).all()


def test_no_write_outside_the_allowed_rect_or_into_pitch_padding():
    from pyd3d9.memory import SurfaceMemory
    w, h = 40, 30
    rt = SurfaceMemory(21, w, h, w * 4 + 12, np.full((h, w * 4 + 12), 0xAB, np.uint8))
    ds = SurfaceMemory(75, w + 8, h + 8, (w + 8) * 4 + 4, np.full((h + 8, (w + 8) * 4 + 4), 0xCD, np.uint8))
    data, stride = _scene(w, h, 200, seed=5)
    s = state(w, h, {27: 1, 19: 2, 20: 2, 52: 1, 55: 7, 174: 1}, scissor=(3, 4, 31, 22),
              viewport=(1, 2, 36, 26, 0.0, 1.0))
    HalDevice().draw(packet(4, 200, s, rt, ds, data=data, stride=stride))
    inside = np.zeros((h, w), bool)
    inside[4:22, 3:31] = True
    px = rt.bits[:, :w * 4].reshape(h, w, 4)
    assert (px[~inside] == 0xAB).all() and (rt.bits[:, w * 4:] == 0xAB).all()
    assert (px[inside] != 0xAB).any()
    dpx = ds.bits[:, :(w + 8) * 4].reshape(h + 8, w + 8, 4)
    dmask = np.zeros((h + 8, w + 8), bool)
    dmask[4:22, 3:31] = True
    assert (dpx[~dmask] == 0xCD).all() and (ds.bits[:, (w + 8) * 4:] == 0xCD).all()
