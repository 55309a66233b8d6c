"""Triangles that setup rejects are dropped before a draw is cut into batches
(`CULL_BEFORE_BATCHING`): that must change nothing.  The bench's sphere (a closed culled
mesh) and random indexed meshes under every cull and fill mode, two-sided stencil and
flat shading included, are drawn in many small batches with the early drop forced on and
off, and compared byte for byte, sample counts included."""

import math

import numpy as np
import pytest

import pyd3d9.hal.pipeline as pipeline
from pyd3d9.hal.options import HalOptions
from pyd3d9.bench.scenes import SCENES
from pyd3d9.constants import *
from pyd3d9.testing import HeadlessDevice, render_on, vertices
from pyd3d9.testing.matrices import look_at_lh, perspective_fov_lh

FVF = D3DFVF_XYZ | D3DFVF_DIFFUSE
W, H = 48, 36


class _Options:
    """Draw on HAL with the early drop on or off, in many batches per draw, small draws
    included (`small_draw_triangles` 0)."""

    def __init__(self, early: bool):
        self.options = HalOptions(cull_before_batching=early, fragment_batch=300,
                                  small_draw_triangles=0)

    def __call__(self, device):
        device._backend.options = self.options


def _render_sphere(early: bool, fill: int):
    scene = SCENES["sphere"](W, H)
    with HeadlessDevice(D3DDEVTYPE_HAL, W, H, D3DFMT_A8R8G8B8, D3DFMT_D24S8) as target:
        _Options(early)(target.device)
        prepared = scene.prepare(target.device)
        target.clear(0xFF000000)

        def draw(dev):
            dev.SetRenderState(D3DRS_FILLMODE, fill)
            prepared.draw(dev)
        _, samples = target.draw(draw, count_samples=True)
        raw, _ = target.read()
        prepared.release()
    return raw.tobytes(), samples


@pytest.mark.parametrize("fill", [D3DFILL_SOLID, D3DFILL_WIREFRAME, D3DFILL_POINT],
                         ids=["solid", "wireframe", "point"])
def test_sphere_unchanged(fill):
    on = _render_sphere(True, fill)
    assert on[1] > 0
    assert on == _render_sphere(False, fill)


def _scene(seed: int, cull: int, fill: int, rs: dict):
    rng = np.random.default_rng(seed)
    n = 30
    pos = rng.uniform(-1.5, 1.5, (n, 3))
    pos[:3, 2] = -2.9                                     # in front of the near plane at z = −2
    colours = rng.integers(0, 1 << 32, n, dtype=np.uint64)
    verts = vertices(FVF, [(*map(float, p), int(c)) for p, c in zip(pos, colours)])
    indices = rng.integers(0, n, 3 * 60).astype(np.uint16)
    indices[:6] = [5, 5, 6, 7, 8, 7]                      # degenerate triangles too

    def scene(dev, options=None):
        if options is not None:
            options(dev)
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, cull)
        dev.SetRenderState(D3DRS_FILLMODE, fill)
        for state, value in rs.items():
            dev.SetRenderState(state, value)
        dev.SetTransform(D3DTS_VIEW, look_at_lh((0.0, 0.0, -3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
        dev.SetTransform(D3DTS_PROJECTION, perspective_fov_lh(math.pi / 3, W / H, 1.0, 5.0))
        dev.SetFVF(FVF)
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, n, len(indices) // 3, indices,
                                   D3DFMT_INDEX16, verts, verts.dtype.itemsize)
    return scene


TWO_SIDED = {D3DRS_STENCILENABLE: 1, D3DRS_TWOSIDEDSTENCILMODE: 1,
             D3DRS_STENCILPASS: D3DSTENCILOP_INCR, D3DRS_CCW_STENCILPASS: D3DSTENCILOP_DECR}


@pytest.mark.parametrize("rs", [{}, {D3DRS_SHADEMODE: D3DSHADE_FLAT}, TWO_SIDED],
                         ids=["gouraud", "flat", "two-sided-stencil"])
@pytest.mark.parametrize("fill", [D3DFILL_SOLID, D3DFILL_WIREFRAME, D3DFILL_POINT],
                         ids=["solid", "wireframe", "point"])
@pytest.mark.parametrize("cull", [D3DCULL_NONE, D3DCULL_CW, D3DCULL_CCW], ids=["none", "cw", "ccw"])
def test_mesh_unchanged(cull, fill, rs):
    scene = _scene(cull * 10 + fill, cull, fill, rs)
    out = {}
    for early in (True, False):
        r = render_on(D3DDEVTYPE_HAL, lambda dev: scene(dev, _Options(early)), W, H,
                      count_samples=True)
        out[early] = (r.raw.tobytes(), r.samples)
    assert out[True][1] > 0
    assert out[True] == out[False]


def test_unusable_piece_drops_whole_triangle():
    """Contract §4: one fan piece with a non-finite vertex drops every piece of its
    original triangle; other triangles stay, in order."""
    from pyd3d9.hal.clip import ClipResult
    from pyd3d9.hal.raster import to_screen
    table = np.zeros((7, 13), dtype=np.float32)
    table[:, 0:4] = [[0, 0, 0.5, 1], [1, 0, 0.5, 1], [0, 1, 0.5, 1], [1, 1, 0.5, 1],
                     [0.5, 0.5, 0.5, 1], [0, 0, 0, 0], [0.2, 0.1, 0.5, 1]]   # row 5: w = 0
    prims = np.array([[0, 1, 2], [3, 4, 6], [3, 6, 5], [1, 3, 2]])
    res = ClipResult(table, prims, np.array([0, 1, 1, 2]))
    scr = to_screen(table, (0, 0, 16, 16, 0.0, 1.0), False)
    out = pipeline.drop_unusable_triangles(res, scr)
    assert out.prims.tolist() == [[0, 1, 2], [1, 3, 2]] and out.prim_id.tolist() == [0, 2]
    whole = ClipResult(table, prims[[0, 3]], np.array([0, 2]))
    assert pipeline.drop_unusable_triangles(whole, scr) is whole


def test_clip_all_inside_shortcut():
    """A draw whose vertices are all inside every plane skips the per-primitive tests: its
    result is what the general path gives those triangles when one crossing triangle
    forces it."""
    from pyd3d9.hal.clip import clip, clip_planes
    from packets_hal import state
    rng = np.random.default_rng(5)
    table = np.zeros((12, 13), dtype=np.float32)
    table[:, 0:2] = rng.uniform(-0.9, 0.9, (12, 2))
    table[:, 2], table[:, 3] = 0.5, 1.0
    prims = rng.integers(0, 12, (20, 3))
    planes = clip_planes(state(16, 16), 16, 16)
    fast, _ = clip(table, prims, np.arange(20), planes)
    assert fast.prims is prims and fast.table is table
    crossing = np.concatenate([table, [[5.0, 0, 0.5, 1] + [0] * 9]]).astype(np.float32)
    general, _ = clip(crossing, np.concatenate([prims, [[0, 1, 12]]]), np.arange(21), planes)
    assert (general.prims[:20] == prims).all() and general.prim_id[:20].tolist() == list(range(20))
    assert general.prims.shape[0] > 20
