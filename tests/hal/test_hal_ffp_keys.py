"""HAL's vertex and pixel sub-keys for lighting, blending and fog (hal/keys.py): a draw
without light, blend or fog selects none of that code, constants never split the key, and
one device switching between structures draws each as REF does."""

from __future__ import annotations

import numpy as np
from ffp_scenes import (CLEAR, DIRECTIONAL, POINT, SIZE, SPOT, light, material, mesh,
                        perspective)
from packets_hal import D3DFMT_A8R8G8B8, packet, state, surface

from pyd3d9.constants import (D3DFOG_LINEAR, D3DFVF_DIFFUSE, D3DFVF_NORMAL, D3DFVF_XYZ,
                              D3DRS_FOGENABLE, D3DRS_FOGEND, D3DRS_FOGSTART,
                              D3DRS_FOGTABLEMODE, D3DRS_FOGVERTEXMODE, D3DRS_LIGHTING,
                              D3DRS_VERTEXBLEND, D3DVBF_2WEIGHTS)
from pyd3d9.fvf import declaration_from_fvf
from pyd3d9.hal.device import HalDevice
from pyd3d9.hal.keys import make_key
from pyd3d9.ref.device import RefDevice
from pyd3d9.testing import vertices

POS, NRM, DIF, _SPE, TRIS = mesh(3)
FVF_N = D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_DIFFUSE
FVF = D3DFVF_XYZ | D3DFVF_DIFFUSE
ORTHO = np.diag([0.7, 0.7, 0.25, 1]).astype(np.float32)


def _packet(fvf, rs=None, **snap):
    rows = [(*p, *n, d) for p, n, d in zip(POS, NRM, DIF)] if fvf & D3DFVF_NORMAL \
        else [(*p, d) for p, d in zip(POS, DIF)]
    data = vertices(fvf, rows)
    rt = surface(D3DFMT_A8R8G8B8, SIZE, SIZE)
    rt.bits[:] = 0x5A
    snap.setdefault("proj", perspective())
    return packet(4, len(TRIS), state(SIZE, SIZE, {7: 0, **(rs or {})}, **snap), rt,
                  data=np.frombuffer(data.tobytes(), np.uint8).copy(), stride=data.dtype.itemsize,
                  elements=declaration_from_fvf(fvf), indices=np.ravel(TRIS))


def test_unlit_unfogged_draw_selects_no_ffp_code():
    key = make_key(_packet(FVF), 1)
    assert key.ffp_vertex == (None, None, None) and key.fog is None


def test_sub_keys_follow_structure_not_constants():
    a = make_key(_packet(FVF_N, {D3DRS_LIGHTING: 1}, lights=[light(POINT, Diffuse=(1, 0, 0, 1))],
                         material=material()), 1)
    b = make_key(_packet(FVF_N, {D3DRS_LIGHTING: 1},
                         lights=[light(POINT, Diffuse=(0, 1, 0, 1), Position=(1, 2, 3))],
                         material=material(power=3.0)), 1)
    c = make_key(_packet(FVF_N, {D3DRS_LIGHTING: 1}, lights=[light(SPOT)]), 1)
    assert a.ffp_vertex[0] is not None and a == b and a.vertex_key() != c.vertex_key()
    fog = {D3DRS_FOGENABLE: 1, D3DRS_FOGSTART: 2.5, D3DRS_FOGEND: 3.5}
    assert make_key(_packet(FVF, {**fog, D3DRS_FOGVERTEXMODE: D3DFOG_LINEAR}), 1).ffp_vertex \
        == (None, "vertex", None)
    assert make_key(_packet(FVF, {**fog, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR}), 1).fog == "table_w"
    assert make_key(_packet(FVF, {**fog, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR}, proj=ORTHO),
                    1).fog == "table_z"
    assert make_key(_packet(FVF, {D3DRS_VERTEXBLEND: D3DVBF_2WEIGHTS}), 1).ffp_vertex[2] == (2, False, False)


def test_one_device_switching_structures_draws_as_ref():
    """The same render states with another light type, projection (table fog w → z) or
    declaration (normals or not): HAL's key memo must not reuse the previous structure."""
    fog = {D3DRS_FOGENABLE: 1, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR, D3DRS_FOGSTART: 0.2,
           D3DRS_FOGEND: 4.0}
    lit = {D3DRS_LIGHTING: 1}
    draws = [
        (FVF_N, lit, dict(lights=[light(DIRECTIONAL, Diffuse=(1, 1, 1, 1))], material=material())),
        (FVF_N, lit, dict(lights=[light(POINT, Diffuse=(1, 1, 1, 1), Position=(0, 0, 1))],
                          material=material())),
        (FVF, lit, dict(lights=[light(POINT, Diffuse=(1, 1, 1, 1))], material=material())),
        (FVF, fog, {}),
        (FVF, fog, dict(proj=ORTHO)),
    ]
    hal = HalDevice()
    for fvf, rs, snap in draws:
        ref_pk, hal_pk = _packet(fvf, rs, **snap), _packet(fvf, rs, **snap)
        RefDevice().draw(ref_pk)
        hal.draw(hal_pk)
        ref_px, hal_px = ref_pk.render_targets[0].bits, hal_pk.render_targets[0].bits
        assert (ref_px.view("<u4") != CLEAR).any()
        assert (ref_px == hal_px).all(), (fvf, rs)
