"""REF lighting at the edges of its inputs: defined colours and no NaN in a float frame
(contract §11.1-11.3: zero normals, a light on the vertex, all-zero attenuation, Range 0 and
FLT_MAX, Theta == Phi, Phi = π, Power 0 and 1e6, negative light colours).

Each case draws one lit point into an A32B32G32R32F target (which stores NaN as it is) and
checks the pixel against a hand value; the factors are chosen to be exact in float32.
"""

import math

import numpy as np
import pytest
from ffp_ref import A32B32G32R32F, DIRECTIONAL, POINT, SPOT, centre, draw, float_pixels, light, material

from pyd3d9.constants import (D3DFVF_NORMAL, D3DFVF_XYZ, D3DRS_LIGHTING, D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS,
                              D3DRS_SPECULARENABLE)

FLT_MAX = float(np.finfo(np.float32).max)
PX, PY = 3, 3
V = (*centre(PX, PY), 0.5)                    # the vertex, camera space (identity matrices)
FACING = (0.0, 0.0, -1.0)
WHITE = material(diffuse=(1, 1, 1, 1), ambient=(1, 1, 1, 1), specular=(1, 1, 1, 1))


def in_front(dz=-2.0):
    return (V[0], V[1], V[2] + dz)


def lit_pixel(lights, normal=FACING, rs=None, mat=WHITE):
    """The float RGBA of the lit point; asserts the whole frame is NaN-free."""
    table = {D3DRS_LIGHTING: 1}
    table.update(rs or {})
    rt = draw(D3DFVF_XYZ | D3DFVF_NORMAL, [(*V, *normal)], rs=table, fmt=A32B32G32R32F,
              lights=lights, material=mat)
    frame = float_pixels(rt)
    assert not np.isnan(frame).any()
    assert np.count_nonzero(frame.any(axis=2)) == 1
    return tuple(float(c) for c in frame[PY, PX])


def grey(v, a=1.0):
    return (v, v, v, a)


@pytest.mark.parametrize("normalize", [0, 1])
def test_zero_length_normal(normalize):
    """A zero normal gives N·L = 0: ambient only, never NaN, also under NORMALIZENORMALS."""
    lights = [light(DIRECTIONAL, Diffuse=(0.5, 0.5, 0.5, 1), Ambient=(0.25, 0.25, 0.25, 1))]
    assert lit_pixel(lights, (0.0, 0.0, 0.0), {D3DRS_NORMALIZENORMALS: normalize}) == grey(0.25)


def test_point_light_at_the_vertex():
    """d = 0: L = (0, 0, 0), so no diffuse; attenuation 1/A0 and the ambient remain."""
    lights = [light(POINT, Diffuse=(0.5, 0.5, 0.5, 1), Ambient=(0.25, 0.25, 0.25, 1),
                    Position=V, Range=10, Attenuation0=1)]
    assert lit_pixel(lights) == grey(0.25)


def test_attenuation_all_zero_is_one():
    """(A0 + A1·d) + A2·d² = 0: att = 1 (the defined choice of contract §11.3)."""
    lights = [light(POINT, Diffuse=(0.5, 0.5, 0.5, 1), Ambient=(0.25, 0.25, 0.25, 1),
                    Position=in_front(), Range=10)]
    assert lit_pixel(lights) == grey(0.75)


@pytest.mark.parametrize("case", ["zero_away", "zero_on_vertex", "flt_max"])
def test_range_extremes(case):
    """Range 0 lights only a vertex exactly at the light (d ≤ Range); FLT_MAX lights all."""
    position = V if case == "zero_on_vertex" else in_front()
    rng = FLT_MAX if case == "flt_max" else 0.0
    lights = [light(POINT, Diffuse=(0.5, 0.5, 0.5, 1), Ambient=(0.25, 0.25, 0.25, 1),
                    Position=position, Range=rng, Attenuation0=1)]
    expected = {"zero_away": grey(0.0), "zero_on_vertex": grey(0.25), "flt_max": grey(0.75)}
    assert lit_pixel(lights) == expected[case]


@pytest.mark.parametrize("off_axis, lit", [(0.0, True), (0.05, True), (0.3, False)])
def test_theta_equal_phi_is_a_hard_edge(off_axis, lit):
    """Theta == Phi = 0.4: inside the cone the spot factor is 1, outside 0, no division."""
    position = (V[0] - off_axis, V[1], V[2] - 1.0)
    lights = [light(SPOT, Ambient=(0.5, 0.5, 0.5, 1), Position=position, Direction=(0, 0, 1),
                    Range=10, Attenuation0=1, Theta=0.4, Phi=0.4, Falloff=1)]
    # The angle off the axis: atan(off_axis / 1) against Theta/2 = 0.2.
    assert (math.atan(off_axis) < 0.2) == lit
    assert lit_pixel(lights) == (grey(0.5) if lit else grey(0.0))


@pytest.mark.parametrize("angle, lit", [(math.radians(80), True), (math.radians(100), False)])
def test_phi_pi(angle, lit):
    """Phi = π: cP = cos(π/2) ≈ 6e-17, so every direction in front of the light's plane is
    inside the outer cone; with Theta 0 and Falloff 1 the spot factor is `(rho − cP)/(1 − cP)`."""
    position = (V[0] - math.sin(angle), V[1], V[2] - math.cos(angle))
    lights = [light(SPOT, Ambient=(0.5, 0.5, 0.5, 1), Position=position, Direction=(0, 0, 1),
                    Range=10, Attenuation0=1, Theta=0.0, Phi=math.pi, Falloff=1)]
    r, g, b, a = lit_pixel(lights)
    assert (r, g, b) == (g, g, g) and a == 1.0
    if lit:
        assert abs(r - 0.5 * math.cos(angle)) < 1e-6
    else:
        assert r == 0.0


@pytest.mark.parametrize("power, normal, expected", [
    (0.0, (0.6, 0.0, -0.8), 0.5),             # pow(x, 0) = 1
    (1e6, (0.6, 0.0, -0.8), 0.0),             # 0.8^1e6 underflows to 0
    (1e6, FACING, 0.5),                       # 1^1e6 = 1
])
def test_specular_power_extremes(power, normal, expected):
    """Power 0 gives full specular wherever N·H > 0; Power 1e6 a needle at N·H = 1
    (non-local viewer, so H = norm(L + (0, 0, −1)) is exactly (0, 0, −1))."""
    lights = [light(DIRECTIONAL, Specular=(0.5, 0.5, 0.5, 1))]
    mat = material(diffuse=(0, 0, 0, 1), specular=(1, 1, 1, 1), power=power)
    assert lit_pixel(lights, normal, {D3DRS_SPECULARENABLE: 1, D3DRS_LOCALVIEWER: 0}, mat) == grey(expected)


@pytest.mark.parametrize("colours, expected", [
    ([(-1, -1, -1)], 0.0),                    # saturated to 0, not negative
    ([(-1, -1, -1), (1.5, 1.5, 1.5)], 0.5),   # summed before saturation
])
def test_negative_light_colours(colours, expected):
    """Negative light colours subtract (D3D9 allows them); the sum is saturated at the end."""
    lights = [light(DIRECTIONAL, Diffuse=(*c, 1), Ambient=(-0.5, -0.5, -0.5, 1), index=i)
              for i, c in enumerate(colours)]
    mat = material(diffuse=(1, 1, 1, 1))      # material ambient 0: the negative ambient adds 0
    assert lit_pixel(lights, mat=mat) == grey(expected)
