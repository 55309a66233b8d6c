"""Vertex blending, indexed blending and tweening on REF and HAL (contract §11.5), against
hand-computed positions and normals and against the unblended transform of contract §2."""

import numpy as np
import pytest

from ffp_math_helpers import bits, snapshot

DEVICES = ["ref", "hal"]
RS_VERTEXBLEND, RS_INDEXED, RS_TWEENFACTOR = 151, 167, 170


def translate(x, y, z):
    m = np.eye(4, dtype=np.float32)
    m[3, :3] = (x, y, z)
    return m


def scale(x, y, z):
    return np.diag([x, y, z, 1]).astype(np.float32)


def blend(device, snap, positions, normals=None, weights=None, indices=None, positions1=None,
          normals1=None):
    """(eye (N, 4), normals (N, 3) or None) on `device`."""
    positions = np.asarray(positions, np.float32)
    n = positions.shape[0]

    def rows(a, dtype=np.float32):
        return None if a is None else np.asarray(a, dtype)

    normals, weights, positions1, normals1 = (rows(a) for a in (normals, weights, positions1, normals1))
    indices = rows(indices, np.int64)
    if device == "ref":
        from pyd3d9.ref.vertex_blend import vertex_blend_setup
        f = vertex_blend_setup(snap)
        out = [f(positions[i], None if normals is None else normals[i],
                 None if weights is None else weights[i], None if indices is None else indices[i],
                 None if positions1 is None else positions1[i],
                 None if normals1 is None else normals1[i]) for i in range(n)]
        eye = np.array([o[0] for o in out], np.float32)
        nrm = None if normals is None else np.array([o[1] for o in out], np.float32)
        return eye, nrm
    from pyd3d9.hal.vertex_blend import vertex_blend_setup
    return vertex_blend_setup(snap)(positions, normals, weights, indices, positions1, normals1)


@pytest.mark.parametrize("device", DEVICES)
def test_one_weight_blends_two_matrices(device):
    snap = snapshot(rs={RS_VERTEXBLEND: 1}, world={0: translate(8, 0, 0), 1: translate(0, 8, 0)})
    eye, _ = blend(device, snap, [(1, 2, 3)], weights=[(0.25, 0.9, 0.9, 0.9)])
    # 0.25·(9, 2, 3) + 0.75·(1, 10, 3): the second weight is 1 − 0.25, the others unused.
    assert eye[0].tolist() == [3.0, 8.0, 3.0, 1.0]


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("count", [2, 3])
def test_last_weight_is_one_minus_the_sum(device, count):
    worlds = {0: translate(4, 0, 0), 1: translate(0, 4, 0), 2: translate(0, 0, 4), 3: translate(-4, -4, -4)}
    snap = snapshot(rs={RS_VERTEXBLEND: count}, world=worlds)
    w = (0.25, 0.5, 0.125, 0.0)
    eye, _ = blend(device, snap, [(0, 0, 0)], weights=[w])
    ws = list(w[:count]) + [1 - sum(w[:count])]
    expected = sum(wk * worlds[k][3, :3].astype(np.float64) for k, wk in enumerate(ws))
    assert eye[0, :3].tolist() == expected.tolist()
    assert eye[0, 3] == 1.0


@pytest.mark.parametrize("device", DEVICES)
def test_blended_normals_use_each_matrix_normal_matrix(device):
    # World 0 scales x by 2 (its normal matrix halves x), world 1 scales y by 4; weight 0.5.
    snap = snapshot(rs={RS_VERTEXBLEND: 1}, world={0: scale(2, 1, 1), 1: scale(1, 4, 1)})
    _, nrm = blend(device, snap, [(0, 0, 0)], normals=[(1, 1, 1)], weights=[(0.5, 0, 0, 0)])
    assert nrm[0].tolist() == [0.5 * 0.5 + 0.5 * 1, 0.5 * 1 + 0.5 * 0.25, 1.0]


@pytest.mark.parametrize("device", DEVICES)
def test_indexed_blending_with_ubyte4_and_d3dcolor_indices(device):
    if device == "ref":
        from pyd3d9.ref.vertex_blend import blend_indices
        idx_c = blend_indices(np.float32([2, 9, 0, 200]) / np.float32(255), True)
        idx_u = blend_indices(np.float32([9, 2, 7, 0]), False)
    else:
        from pyd3d9.hal.vertex_blend import blend_indices
        idx_c = tuple(blend_indices(np.float32([[2, 9, 0, 200]]) / np.float32(255), True)[0])
        idx_u = tuple(blend_indices(np.float32([[9, 2, 7, 0]]), False)[0])
    assert idx_c == (2, 9, 0, 200) and idx_u == (9, 2, 7, 0)
    snap = snapshot(rs={RS_VERTEXBLEND: 1, RS_INDEXED: 1},
                    world={0: translate(100, 0, 0), 2: translate(0, 8, 0), 9: translate(8, 0, 0)})
    eye, _ = blend(device, snap, [(0, 0, 0)], weights=[(0.25, 0, 0, 0)], indices=[idx_u])
    assert eye[0].tolist() == [2.0, 6.0, 0.0, 1.0]       # 0.25·WORLD(9) + 0.75·WORLD(2)


@pytest.mark.parametrize("device", DEVICES)
def test_zero_weights_indexed_uses_the_first_index(device):
    snap = snapshot(rs={RS_VERTEXBLEND: 256, RS_INDEXED: 1}, world={0: translate(1, 0, 0),
                                                                   5: translate(0, 0, 7)})
    eye, _ = blend(device, snap, [(1, 1, 1)], indices=[(5, 0, 0, 0)])
    assert eye[0].tolist() == [1.0, 1.0, 8.0, 1.0]
    snap = snapshot(rs={RS_VERTEXBLEND: 256}, world={0: translate(1, 0, 0), 5: translate(0, 0, 7)})
    eye, _ = blend(device, snap, [(1, 1, 1)], indices=[(5, 0, 0, 0)])
    assert eye[0].tolist() == [2.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize("device", DEVICES)
def test_tweening(device):
    snap = snapshot(rs={RS_VERTEXBLEND: 255, RS_TWEENFACTOR: 0.25}, world=translate(0, 0, 1))
    eye, nrm = blend(device, snap, [(0, 0, 0)], normals=[(1, 0, 0)], positions1=[(4, 8, -4)],
                     normals1=[(0, 1, 0)])
    assert eye[0].tolist() == [1.0, 2.0, 0.0, 1.0]
    assert nrm[0].tolist() == [0.75, 0.25, 0.0]


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("mode", [0, 256, 255])
def test_single_matrix_equals_the_unblended_transform(device, mode):
    # Contract §11.5: one matrix of weight 1 is exactly ((p·World)·View) of contract §2.
    def row_times_matrix(p, m):     # contract §2, written out here
        return tuple(((p[0] * m[0][c] + p[1] * m[1][c]) + p[2] * m[2][c]) + p[3] * m[3][c]
                     for c in range(4))

    def _as_rows(m):
        return [[np.float32(m[r][c]) for c in range(4)] for r in range(4)]
    rng = np.random.default_rng(5)
    world = rng.uniform(-3, 3, (4, 4)).astype(np.float32)
    view = rng.uniform(-3, 3, (4, 4)).astype(np.float32)
    snap = snapshot(rs={RS_VERTEXBLEND: mode, RS_TWEENFACTOR: 0.0}, world=world, view=view)
    pos = rng.uniform(-5, 5, (5, 3)).astype(np.float32)
    eye, _ = blend(device, snap, pos, positions1=pos)
    for i, p in enumerate(pos):
        ref = row_times_matrix(row_times_matrix((p[0], p[1], p[2], np.float32(1)), _as_rows(world)),
                               _as_rows(view))
        assert np.array_equal(bits(eye[i]), bits(np.array(ref, np.float32)))


@pytest.mark.parametrize("device", DEVICES)
def test_camera_position_divides_by_w(device):
    eye = np.float32([[2, 4, 6, 2], [1, 2, 3, 1], [1, 0, 0, 0]])
    if device == "ref":
        from pyd3d9.ref.vertex_blend import camera_position
        got = np.array([camera_position(e) for e in eye], np.float32)
    else:
        from pyd3d9.hal.vertex_blend import camera_position
        got = camera_position(eye)
    assert got[:2].tolist() == [[1, 2, 3], [1, 2, 3]]
    assert got[2, 0] == np.inf and np.isnan(got[2, 1])
