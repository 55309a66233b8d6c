"""D3DTSS_TCI generation modes (contract §14) on both devices: the (TEXCOORD, 0) varying at
the pixel on vertex 0 (barycentrics (1, 0, 0), w = 1, so the value is the vertex's own)
against the float64 formulas of the contract, rounded once to float32.

World = a scale by 2 and a translation, View a translation, Projection the exact inverse of
World·View, so vertex 0 lands on pixel (2, 2) while its camera-space position is not its
model position and its normal matrix is 0.5·I. The inputs are chosen so that each float32
step is exact or a single rounding, where the float64 formula rounded once is the answer.
"""

import numpy as np
import pytest

from pyd3d9.constants import (D3DFVF_NORMAL, D3DFVF_TEX1, D3DFVF_XYZ, D3DFVF_XYZRHW,
                              D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS, D3DTS_PROJECTION,
                              D3DTS_VIEW, D3DTS_WORLD, D3DTSS_TCI_CAMERASPACENORMAL,
                              D3DTSS_TCI_CAMERASPACEPOSITION,
                              D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, D3DTSS_TCI_SPHEREMAP,
                              D3DTSS_TEXCOORDINDEX)
from pyd3d9.varyings import TEXCOORD
from tc_helpers import DEVICES, capture

VIEW = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1]], np.float64)
FVF = D3DFVF_XYZ | D3DFVF_NORMAL
P0 = (-0.5, 0.5, 0.5)
#: World translations: "front" puts vertex 0 at V = (-0.5, 0.5, 2.5); "side" at V = (-2, 0, 0),
#: where E = norm(-V) = (1, 0, 0) is exact, so every float32 step of the reflection is too.
TRANSLATION = {"front": (0.5, -0.5, 1.0), "side": (-1.0, -1.0, -1.5)}


def _world_view(where):
    world = np.diag([2.0, 2.0, 2.0, 1.0])
    world[3, :3] = TRANSLATION[where]
    return world, world @ VIEW


def _verts(n0):
    """Vertex 0 at pixel (2, 2) with normal n0; the other two keep every mode finite (a
    reflection of exactly (0, 0, 1) has no sphere-map coordinate, and 0·NaN is NaN)."""
    return [P0 + n0, (1.0, 0.5, 0.5, 0.0, 0.0, -1.0), (-0.5, -1.0, 0.5, 0.0, 0.5, -1.0)]


def _setup(tci, where="front", local_viewer=True, normalize=False):
    world, wv = _world_view(where)

    def setup(dev):
        dev.SetTransform(D3DTS_WORLD, world)
        dev.SetTransform(D3DTS_VIEW, VIEW)
        dev.SetTransform(D3DTS_PROJECTION, np.linalg.inv(wv))   # exact: dyadic entries
        dev.SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, tci)
        dev.SetRenderState(D3DRS_LOCALVIEWER, int(local_viewer))
        dev.SetRenderState(D3DRS_NORMALIZENORMALS, int(normalize))
    return setup


def _camera(where, n0, normalize):
    wv = _world_view(where)[1]
    v = np.array(P0 + (1.0,)) @ wv
    n = np.array(n0) @ np.linalg.inv(wv).T[:3, :3]
    if normalize:
        n = n / np.sqrt(n @ n)
    return v[:3] / v[3], n


def _reflection(v, n, local_viewer):
    e = -v / np.sqrt(v @ v) if local_viewer else np.array([0.0, 0.0, -1.0])
    return 2 * (n @ e) * n - e


def _expected(tci, where, n0, local_viewer, normalize):
    v, n = _camera(where, n0, normalize)
    if tci == D3DTSS_TCI_CAMERASPACEPOSITION:
        return v
    if tci == D3DTSS_TCI_CAMERASPACENORMAL:
        return n
    r = _reflection(v, n, local_viewer)
    if tci == D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR:
        return r
    m = 2 * np.sqrt(r[0] ** 2 + r[1] ** 2 + (r[2] - 1) ** 2)
    return np.array([r[0] / m + 0.5, r[1] / m + 0.5])


#: (mode, world, vertex 0's normal, LOCALVIEWER, NORMALIZENORMALS); the normal matrix is
#: 0.5·I, so N = n/2 (normalised: (0.375, 0, -0.5) has length 0.625, one rounding each).
CASES = [(D3DTSS_TCI_CAMERASPACEPOSITION, "front", (0.5, 0.25, -1.0), True, False),
         (D3DTSS_TCI_CAMERASPACENORMAL, "front", (0.5, 0.25, -1.0), True, False),
         (D3DTSS_TCI_CAMERASPACENORMAL, "front", (0.75, 0.0, -1.0), True, True),
         (D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, "front", (0.5, 0.25, -1.0), False, False),
         (D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, "side", (0.5, 0.25, -1.0), True, False),
         (D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, "side", (-3.0, 0.0, 0.0), True, True),
         (D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, "side", (-3.0, 0.0, 0.0), True, False),
         (D3DTSS_TCI_SPHEREMAP, "front", (0.0, 0.0, -2.0), False, False),
         (D3DTSS_TCI_SPHEREMAP, "side", (-1.0, 0.0, -2.0), True, False),
         (D3DTSS_TCI_SPHEREMAP, "side", (2.0, 0.0, 1.0), True, False)]


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("tci, where, n0, local_viewer, normalize", CASES)
def test_generated_coordinate_at_vertex(devtype, tci, where, n0, local_viewer, normalize):
    seen = capture(devtype, FVF, _verts(n0), _setup(tci, where, local_viewer, normalize))
    expect = _expected(tci, where, n0, local_viewer, normalize).astype(np.float32)
    assert seen.layout.varyings[-1] == (TEXCOORD, 0, expect.shape[0])
    np.testing.assert_array_equal(seen.coord(0, 2, 2), expect)
    assert seen.white(2, 2)


def test_the_cases_are_not_trivial():
    """V and N differ from the model values; the viewer and the normalisation change the
    reflection; the sphere map leaves its centre (u = 0 and 1 besides 0.5)."""
    v, n = _camera("front", (0.5, 0.25, -1.0), False)
    assert not np.allclose(v, P0) and not np.allclose(n, (0.5, 0.25, -1.0))
    assert not np.allclose(_reflection(v, n, True), _reflection(v, n, False))
    assert not np.allclose(_expected(D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, "side", (-3.0, 0, 0), True, True),
                           _expected(D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, "side", (-3.0, 0, 0), True, False))
    assert [_expected(D3DTSS_TCI_SPHEREMAP, *c[1:])[0] for c in CASES[-3:]] == [0.5, 0.0, 1.0]


@pytest.mark.parametrize("devtype", DEVICES)
def test_generation_ignores_the_set_index_bits(devtype):
    """TCI POSITION | 1 still generates the position (the low bits pick the WRAP state)."""
    seen = capture(devtype, FVF, _verts((0.0, 0.0, -1.0)), _setup(D3DTSS_TCI_CAMERASPACEPOSITION | 1))
    np.testing.assert_array_equal(seen.coord(0, 2, 2),
                                  _camera("front", (0, 0, -1), False)[0].astype(np.float32))


@pytest.mark.parametrize("devtype", DEVICES)
def test_normal_modes_without_a_normal_use_zero(devtype):
    """No NORMAL0 in the format: N = (0, 0, 0), so the reflection vector is −E."""
    verts = [v[:3] for v in _verts((0.0, 0.0, -1.0))]
    seen = capture(devtype, D3DFVF_XYZ, verts, _setup(D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR,
                                                      local_viewer=False))
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32([0, 0, 1]))
    seen = capture(devtype, D3DFVF_XYZ, verts, _setup(D3DTSS_TCI_CAMERASPACENORMAL))
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32([0, 0, 0]))


@pytest.mark.parametrize("devtype", DEVICES)
def test_pretransformed_vertices_generate_nothing(devtype):
    """XYZRHW vertices have no camera space: a generating stage gets no varying (the pixel
    stage reads 0), while the set-reading stage 1 keeps its set."""
    def setup(dev):
        dev.SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, D3DTSS_TCI_CAMERASPACEPOSITION)
        dev.SetTextureStageState(1, 1, 4)                       # stage 1 COLOROP MODULATE
        dev.SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 0)
    verts = [(2, 2, 0.5, 1, 0.25, 0.5), (8, 2, 0.5, 1, 0, 0), (2, 8, 0.5, 1, 0, 0)]
    seen = capture(devtype, D3DFVF_XYZRHW | D3DFVF_TEX1, verts, setup)
    assert not seen.layout.has(TEXCOORD, 0)
    np.testing.assert_array_equal(seen.coord(1, 2, 2), np.float32([0.25, 0.5]))
    assert seen.white(2, 2)
