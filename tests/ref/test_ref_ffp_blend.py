"""REF blends vertices between world matrices (contract §11.5, spec §5 "Vertex blending"):
a point lands on the pixel of `Σ w_k·(p·World_k)`, and blended normals light it.

Translations only move x and y, and every expected position is a pixel centre, so the
covered pixel is certain; the lit case has exactly representable factors.
"""

import numpy as np
import pytest
from ffp_ref import DIRECTIONAL, argb, centre, draw, light, material, pixels32

from pyd3d9.constants import (D3DFVF_LASTBETA_D3DCOLOR, D3DFVF_LASTBETA_UBYTE4, D3DFVF_NORMAL,
                              D3DFVF_XYZB1, D3DFVF_XYZB2, D3DRS_INDEXEDVERTEXBLENDENABLE,
                              D3DRS_LIGHTING, D3DRS_VERTEXBLEND, D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS,
                              D3DVBF_DISABLE)

WHITE = 0xFFFFFFFF


def translation(tx, ty):
    m = np.eye(4, dtype=np.float32)
    m[3, 0], m[3, 1] = tx, ty
    return m


def hit(out) -> set:
    ys, xs = np.nonzero(out)
    return {(int(x), int(y)) for x, y in zip(xs, ys)}


def _object_point(target, weights, shifts):
    """The object position whose blend Σ w_k·(p + t_k) is the centre of pixel `target`."""
    cx, cy = centre(*target)
    sx = sum(w * t[0] for w, t in zip(weights, shifts))
    sy = sum(w * t[1] for w, t in zip(weights, shifts))
    return cx - sx, cy - sy


def test_one_weight_blends_two_matrices():
    """XYZB1, VERTEXBLEND 1WEIGHTS: `w0·(p·World0) + (1 − w0)·(p·World1)`; with DISABLE the
    same vertex takes World0 alone."""
    shifts = [(0.25, 0.25), (-0.25, -0.25)]
    w0 = 0.25
    # Blend: p + 0.25·t0 + 0.75·t1 = p − (0.125, 0.125) = (0.375, 0.375), the centre of (5, 2).
    x, y = 0.5, 0.5
    assert _object_point((5, 2), (w0, 1 - w0), shifts) == (x, y)
    worlds = {k: translation(*t) for k, t in enumerate(shifts)}
    rows = [(x, y, 0.5, w0)]
    out = pixels32(draw(D3DFVF_XYZB1, rows, world=worlds, rs={D3DRS_VERTEXBLEND: D3DVBF_1WEIGHTS}))
    assert hit(out) == {(5, 2)}
    assert out[2, 5] == WHITE
    # DISABLE: p·World0 = (0.75, 0.75), screen (7, 1): the point covers pixel (7, 1).
    out = pixels32(draw(D3DFVF_XYZB1, rows, world=worlds, rs={D3DRS_VERTEXBLEND: D3DVBF_DISABLE}))
    assert hit(out) == {(7, 1)}


def test_two_weights_blend_three_matrices():
    """XYZB2, VERTEXBLEND 2WEIGHTS: weights w0, w1 and 1 − (w0 + w1) for World0..2."""
    shifts = [(0.5, 0.0), (0.0, -0.5), (-0.25, 0.25)]
    ws = (0.25, 0.5, 0.25)
    x, y = _object_point((2, 6), ws, shifts)
    worlds = {k: translation(*t) for k, t in enumerate(shifts)}
    out = pixels32(draw(D3DFVF_XYZB2, [(x, y, 0.5, ws[0], ws[1])], world=worlds,
                        rs={D3DRS_VERTEXBLEND: D3DVBF_2WEIGHTS}))
    assert hit(out) == {(2, 6)}


@pytest.mark.parametrize("lastbeta", [D3DFVF_LASTBETA_UBYTE4, D3DFVF_LASTBETA_D3DCOLOR],
                         ids=["ubyte4", "d3dcolor"])
def test_indexed_blend(lastbeta):
    """XYZB2 | LASTBETA_x: one weight and four indices; with INDEXEDVERTEXBLENDENABLE the
    matrices are WORLDMATRIX(index_k). UBYTE4 indices are the bytes in order; D3DCOLOR
    ones are read in R, G, B, A order (contract §11.5)."""
    shifts = {5: (0.25, -0.25), 9: (-0.75, 0.5)}
    w0 = 0.75
    x, y = _object_point((6, 4), (w0, 1 - w0), (shifts[5], shifts[9]))
    worlds = {k: translation(*t) for k, t in shifts.items()}
    if lastbeta == D3DFVF_LASTBETA_UBYTE4:
        packed = 5 | (9 << 8)                  # bytes 5, 9, 0, 0
    else:
        packed = (5 << 16) | (9 << 8)          # R = 5, G = 9
    out = pixels32(draw(D3DFVF_XYZB2 | lastbeta, [(x, y, 0.5, w0, packed)], world=worlds,
                        rs={D3DRS_VERTEXBLEND: D3DVBF_1WEIGHTS,
                            D3DRS_INDEXEDVERTEXBLENDENABLE: 1}))
    assert hit(out) == {(6, 4)}
    # Not indexed: the same vertex blends World0 (identity) and World1 (identity).
    out = pixels32(draw(D3DFVF_XYZB2 | lastbeta, [(x, y, 0.5, w0, packed)], world=worlds,
                        rs={D3DRS_VERTEXBLEND: D3DVBF_1WEIGHTS}))
    sx, sy = (x + 1) * 4, (1 - y) * 4
    assert hit(out) == {(int(sx), int(sy))}


def test_blended_normals_light_the_vertex():
    """Normals blend with each matrix's normal matrix: World1 = scale 2 has NM = 0.5·I, so
    weights 0.5 / 0.5 give `n_cam = 0.75·n` and N·L = 0.75 (contract §11.5, §11.1)."""
    worlds = {0: np.eye(4, dtype=np.float32), 1: np.diag([2.0, 2.0, 2.0, 1.0]).astype(np.float32)}
    cx, cy = centre(1, 6)
    # Position blend: 0.5·p + 0.5·(2p) = 1.5·p.
    rows = [(cx / 1.5, cy / 1.5, 0.5 / 1.5, 0.5, 0.0, 0.0, -1.0)]
    out = pixels32(draw(D3DFVF_XYZB1 | D3DFVF_NORMAL, rows, world=worlds,
                        lights=[light(DIRECTIONAL, Diffuse=(0.6, 0.6, 0.6, 1))],
                        material=material(diffuse=(1, 1, 1, 1)),
                        rs={D3DRS_VERTEXBLEND: D3DVBF_1WEIGHTS, D3DRS_LIGHTING: 1}))
    assert hit(out) == {(1, 6)}
    assert out[6, 1] == argb(0.45, 0.45, 0.45, 1)


def test_tweening_position1():
    """VERTEXBLEND TWEENING: `p·(1 − t) + p1·t` before the world transform (contract §11.5);
    the declaration carries POSITION0 and POSITION1."""
    import struct

    from packets_ref import POINTLIST, packet, snapshot, surface

    from pyd3d9.backend import VertexElement
    from pyd3d9.constants import D3DRS_POINTSIZE, D3DRS_TWEENFACTOR, D3DVBF_TWEENING
    from pyd3d9.ref.device import RefDevice

    decl = (VertexElement(0, 0, 2, 0, 0, 0), VertexElement(0, 12, 2, 0, 0, 1))  # FLOAT3 POSITION0/1
    p0, p1 = centre(1, 1), centre(5, 5)         # t = 0.75: (0.25·p0 + 0.75·p1) = centre(4, 4)
    data = struct.pack("<6f", *p0, 0.5, *p1, 0.5)
    for mode, target in ((D3DVBF_TWEENING, (4, 4)), (D3DVBF_DISABLE, (1, 1))):
        rt = surface(21, 8, 8)
        st = snapshot(8, 8, {D3DRS_VERTEXBLEND: mode, D3DRS_TWEENFACTOR: 0.75,
                             D3DRS_POINTSIZE: 1.0})
        RefDevice().draw(packet(data, decl, 24, POINTLIST, 1, rt, st))
        assert hit(pixels32(rt)) == {target}, mode
