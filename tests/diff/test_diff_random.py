"""REF == HAL, exactly, on hypothesis-generated triangle soups: random positions (many
off-screen, some behind the camera), depths, colours and states.

Hypothesis draws the soup's size, spread, depth range, seed and render states; numpy turns
the seed into the vertices, so every example is a real soup (hypothesis alone tends to
shrink towards empty pictures).
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyd3d9.constants import *
from pyd3d9.testing import assert_devices_match, draw_up, fvf_dtype
from pyd3d9.testing.matrices import perspective_fov_lh

XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE
RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE

soups = st.fixed_dictionaries({
    "seed": st.integers(0, 2 ** 32 - 1),
    "triangles": st.integers(4, 40),
    "spread": st.sampled_from([0.5, 1.0, 2.0, 8.0]),      # > 1 puts vertices off-screen
    "z": st.sampled_from([(0.0, 1.0), (-0.5, 1.5), (0.4, 0.6)]),
    "cull": st.sampled_from([D3DCULL_NONE, D3DCULL_CW, D3DCULL_CCW]),
    "zfunc": st.sampled_from([1, 2, 3, 4, 5, 6, 7, 8, 4, 4, 8]),   # LESSEQUAL, ALWAYS more often
    "clear_z": st.sampled_from([1.0, 0.5, 0.0]),
    "blend": st.booleans(),
    "fill": st.sampled_from([D3DFILL_SOLID, D3DFILL_SOLID, D3DFILL_WIREFRAME, D3DFILL_POINT]),
    "shade": st.sampled_from([D3DSHADE_FLAT, D3DSHADE_GOURAUD]),
    "perspective": st.booleans(),
    "size": st.sampled_from([16, 24, 32]),
})
SETTINGS = settings(max_examples=30, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


def _states(dev, soup):
    dev.SetRenderState(D3DRS_CULLMODE, soup["cull"])
    dev.SetRenderState(D3DRS_ZFUNC, soup["zfunc"])
    dev.SetRenderState(D3DRS_FILLMODE, soup["fill"])
    dev.SetRenderState(D3DRS_SHADEMODE, soup["shade"])
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, int(soup["blend"]))
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPHA)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_INVSRCALPHA)


# Whether each soup drew anything. A soup may rightly draw nothing (ZFUNC NEVER, or LESS
# against a depth buffer cleared to 0, every triangle culled), so one example may be blank;
# `test_soups_mostly_draw_something` (last in this file) checks the generator as a whole.
DREW = []


def _colours(rng, n):
    return rng.integers(0, 2 ** 32, n, dtype=np.uint64).astype(np.uint32)


@SETTINGS
@given(soup=soups)
def test_random_transformed_soup(soup, tmp_path):
    rng = np.random.default_rng(soup["seed"])
    n = 3 * soup["triangles"]
    verts = np.zeros(n, fvf_dtype(XYZ_DIFFUSE))
    verts["position"][:, :2] = rng.uniform(-soup["spread"], soup["spread"], (n, 2))
    verts["position"][:, 2] = rng.uniform(*soup["z"], n)
    verts["diffuse"] = _colours(rng, n)
    if soup["perspective"]:       # view space in front of (and partly behind) a camera
        verts["position"][:, 2] = verts["position"][:, 2] * 3.0 - 0.5
        proj = perspective_fov_lh(1.2, 1.0, 0.5, 5.0)
    else:
        proj = np.eye(4, dtype=np.float32)

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetTransform(D3DTS_PROJECTION, proj)
        _states(dev, soup)
        draw_up(dev, D3DPT_TRIANGLELIST, verts, XYZ_DIFFUSE)
    cmp = assert_devices_match(scene, out_dir=tmp_path, name="soup", width=soup["size"], height=soup["size"],
                               clear_z=soup["clear_z"], count_samples=True, allow_blank=True)
    DREW.append(not cmp.blank)


def _pretransformed_soup(soup, z_range):
    rng = np.random.default_rng(soup["seed"])
    n, size = 3 * soup["triangles"], soup["size"] // 2 + 8
    verts = np.zeros(n, fvf_dtype(RHW_DIFFUSE))
    centre, half = size / 2, size / 2 * soup["spread"]
    verts["position"][:, :2] = rng.uniform(centre - half, centre + half, (n, 2))
    verts["position"][:, 2] = rng.uniform(*z_range, n)
    verts["position"][:, 3] = rng.uniform(0.125, 4.0, n)
    verts["diffuse"] = _colours(rng, n)
    return verts, size


@SETTINGS
@given(soup=soups)
def test_random_pretransformed_soup(soup, tmp_path):
    """CLIPPING FALSE when z leaves [0, 1]: the depth saturates (contract §3); the z-clipped
    case is test_random_pretransformed_soup_z_clipped."""
    verts, size = _pretransformed_soup(soup, soup["z"])
    clipping = int(0.0 <= soup["z"][0] and soup["z"][1] <= 1.0)

    def scene(dev):
        _states(dev, soup)
        dev.SetRenderState(D3DRS_CLIPPING, clipping)
        draw_up(dev, D3DPT_TRIANGLELIST, verts, RHW_DIFFUSE)
    cmp = assert_devices_match(scene, out_dir=tmp_path, name="screen-soup", width=size, height=size,
                               clear_z=soup["clear_z"], count_samples=True, allow_blank=True)
    DREW.append(not cmp.blank)


@SETTINGS
@given(soup=soups)
def test_random_pretransformed_soup_z_clipped(soup, tmp_path):
    """Pretransformed soups with z in [-1, 2] and CLIPPING TRUE: z-clipped on both devices
    (contract §3, "Pretransformed vertices")."""
    verts, size = _pretransformed_soup(soup, (-1.0, 2.0))

    def scene(dev):
        _states(dev, soup)
        draw_up(dev, D3DPT_TRIANGLELIST, verts, RHW_DIFFUSE)
    cmp = assert_devices_match(scene, out_dir=tmp_path, name="screen-soup-z-clipped", width=size, height=size,
                               clear_z=soup["clear_z"], count_samples=True, allow_blank=True)
    DREW.append(not cmp.blank)


def test_soups_mostly_draw_something():
    """Of the soups drawn above (when both soup tests ran in this session), at least a quarter
    drew something: a generator drifting towards empty pictures would make them prove nothing.
    (Measured: 41–45 % draw; a quarter leaves room for random runs, not for a broken generator.)"""
    if len(DREW) < 20:
        pytest.skip(f"only {len(DREW)} soups ran in this session")
    assert sum(DREW) >= len(DREW) / 4, f"{sum(DREW)} of {len(DREW)} soups drew something"
