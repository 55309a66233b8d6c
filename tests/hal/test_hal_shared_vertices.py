"""Indexed draws transform each referenced vertex once (`DEDUPLICATE_INDEXED`) and share
its table row between the primitives naming it: that must change nothing.  Indexed meshes
whose vertices are named many times — some crossing the near and side planes (clipped
polygons append rows after the shared ones), some never named — are drawn with the
sharing forced on and off and compared byte for byte, sample counts included, and once
against REF."""

import math

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.hal.input_assembler import referenced_vertices
from pyd3d9.hal.options import HalOptions
from pyd3d9.testing import render_on, vertices
from pyd3d9.testing.matrices import look_at_lh, perspective_fov_lh

FVF = D3DFVF_XYZ | D3DFVF_DIFFUSE
W, H = 40, 32


def _mesh(seed: int, n: int = 40):
    """`n` vertices around the camera's view (a few behind the near plane and off to the
    sides) and random indices naming most of them about six times."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-1.5, 1.5, (n, 3))
    pos[:4, 2] = -2.9                                     # in front of the near plane at z = −2
    colours = rng.integers(0, 1 << 32, n, dtype=np.uint64)
    verts = vertices(FVF, [(*map(float, p), int(c)) for p, c in zip(pos, colours)])
    indices = rng.integers(2, n - 3, 6 * n).astype(np.uint16)   # 0, 1 and the last 3 unused
    return verts, indices


def _scene(pt: int, shade: int, verts, indices):
    count = {D3DPT_TRIANGLELIST: len(indices) // 3, D3DPT_TRIANGLESTRIP: len(indices) - 2,
             D3DPT_TRIANGLEFAN: len(indices) - 2, D3DPT_LINELIST: len(indices) // 2,
             D3DPT_LINESTRIP: len(indices) - 1, D3DPT_POINTLIST: len(indices)}[pt]

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_SHADEMODE, shade)
        dev.SetRenderState(D3DRS_POINTSIZE, int(np.float32(3.0).view(np.uint32)))
        dev.SetTransform(D3DTS_VIEW, look_at_lh((0.0, 0.0, -3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
        dev.SetTransform(D3DTS_PROJECTION, perspective_fov_lh(math.pi / 3, W / H, 1.0, 5.0))
        dev.SetFVF(FVF)
        dev.DrawIndexedPrimitiveUP(pt, 0, len(verts), count, indices, D3DFMT_INDEX16,
                                   verts, verts.dtype.itemsize)
    return scene


def _render(shared: bool, devtype: int, scene):
    def with_options(dev):
        if devtype == D3DDEVTYPE_HAL:
            dev._backend.options = HalOptions(deduplicate_indexed=shared)
        scene(dev)
    out = render_on(devtype, with_options, W, H, count_samples=True)
    return out.raw.tobytes(), out.samples


@pytest.mark.parametrize("shade", [D3DSHADE_GOURAUD, D3DSHADE_FLAT], ids=["gouraud", "flat"])
@pytest.mark.parametrize("pt", [D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP, D3DPT_TRIANGLEFAN,
                                D3DPT_LINELIST, D3DPT_LINESTRIP, D3DPT_POINTLIST])
def test_sharing_changes_nothing(pt, shade):
    verts, indices = _mesh(pt * 7 + shade)
    scene = _scene(pt, shade, verts, indices)
    on = _render(True, D3DDEVTYPE_HAL, scene)
    off = _render(False, D3DDEVTYPE_HAL, scene)
    assert on[1] > 0
    assert on == off


def test_sharing_matches_ref():
    verts, indices = _mesh(3)
    scene = _scene(D3DPT_TRIANGLELIST, D3DSHADE_GOURAUD, verts, indices)
    hal = _render(True, D3DDEVTYPE_HAL, scene)
    assert hal[1] > 0
    assert hal == _render(True, D3DDEVTYPE_REF, scene)


@pytest.mark.parametrize("local", [np.array([5, 3, 5, 9, 3, 3]), np.array([-4, 2, -4, 0]),
                                   np.array([70000, 3, 3, 70000, 12]), np.array([7])],
                         ids=["dense", "negative", "sparse", "single"])
def test_referenced_vertices(local):
    """Distinct vertex numbers ascending, and each entry's position among them (the dense
    mark table and the sparse sorting fallback alike)."""
    uniq, row = referenced_vertices(local)
    assert uniq.tolist() == sorted(set(local.tolist()))
    assert (uniq[row] == local).all()
