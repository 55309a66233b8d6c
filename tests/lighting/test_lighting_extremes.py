"""Lighting at the extremes (DESIGN §4, contract §11.3): each case has a defined result, the
same on REF and HAL, and no NaN reaches the output colours."""

import math

import numpy as np
import pytest

from ffp_math_helpers import DIRECTIONAL, POINT, SPOT, bits, light, light_vertices, snapshot

DEVICES = ["ref", "hal"]
Z4 = (0.0, 0.0, 0.0, 0.0)
ONE4 = (1.0, 1.0, 1.0, 1.0)
FLT_MAX = float(np.finfo(np.float32).max)
WHITE_MAT = (ONE4, ONE4, ONE4, Z4, 0.0)


def both(snap, *args, **kw):
    """Run on both devices, check they agree bitwise and carry no NaN, return REF's."""
    r = light_vertices("ref", snap, *args, **kw)
    h = light_vertices("hal", snap, *args, **kw)
    for a, b in zip(r, h):
        assert np.array_equal(bits(a), bits(b))
        assert not np.isnan(a).any()
    return r


def test_zero_length_normal_with_normalizenormals_is_zero_not_nan():
    snap = snapshot(rs={143: 1, 29: 1}, lights=[light(DIRECTIONAL, Diffuse=ONE4, Specular=ONE4,
                                                     Ambient=(0.25, 0.25, 0.25, 0))],
                    material=WHITE_MAT)
    d, s = both(snap, [(0, 0, 1)], [(0, 0, 0)])
    assert d[0].tolist() == [0.25, 0.25, 0.25, 1.0]       # ambient only
    assert s[0].tolist() == [0.0, 0.0, 0.0, 0.0]


def test_point_light_exactly_at_the_vertex():
    # d = 0: L is the zero vector (no diffuse, no specular); attenuation 1/A0.
    snap = snapshot(rs={29: 1}, lights=[light(POINT, Diffuse=ONE4, Specular=ONE4,
                                              Ambient=(0.5, 0.5, 0.5, 0), Position=(1, 2, 3),
                                              Range=1, Attenuation0=2)],
                    material=WHITE_MAT)
    d, s = both(snap, [(1, 2, 3)], [(0, 0, -1)])
    assert d[0].tolist() == [0.25, 0.25, 0.25, 1.0]
    assert s[0].tolist() == [0.0, 0.0, 0.0, 0.0]


@pytest.mark.parametrize("position", [(0, 0, 2), (1, 2, 3)])
def test_all_attenuation_coefficients_zero_means_attenuation_one(position):
    # Contract §11.3: a denominator that is not > 0 gives attenuation 1 (no 1/0).
    snap = snapshot(lights=[light(POINT, Diffuse=(0.5, 0.5, 0.5, 1), Ambient=(0.25, 0, 0, 0),
                                  Position=(1, 2, 3), Range=100)],
                    material=WHITE_MAT)
    d, _ = both(snap, [position], [(0, 0, -1)])
    if position == (1, 2, 3):
        assert d[0].tolist() == [0.25, 0.0, 0.0, 1.0]
    else:                                   # L = norm((1, 2, 1)), N·L = −1/√6 < 0: ambient
        assert d[0].tolist() == [0.25, 0.0, 0.0, 1.0]
    d, _ = both(snap, [(1, 2, 4)], [(0, 0, -1)])          # N·L = 1 at distance 1
    assert d[0].tolist() == [0.75, 0.5, 0.5, 1.0]


def test_range_zero_and_flt_max():
    lt0 = light(POINT, Diffuse=ONE4, Ambient=(0.25, 0, 0, 0), Range=0.0, Attenuation0=1)
    snap = snapshot(lights=[lt0], material=WHITE_MAT)
    d, _ = both(snap, [(0, 0, 0), (0, 0, 1e-3), (0, 0, 1e-30)], [(0, 0, -1)] * 3)
    assert d[0].tolist() == [0.25, 0.0, 0.0, 1.0]          # d = 0 ≤ Range 0: reached
    assert d[1].tolist() == [0.0, 0.0, 0.0, 1.0]           # beyond: nothing at all
    assert d[2].tolist() == [0.25, 0.0, 0.0, 1.0]          # (1e-30)² underflows: d = 0
    ltm = light(POINT, Diffuse=ONE4, Range=FLT_MAX, Attenuation0=1)
    d, _ = both(snapshot(lights=[ltm], material=WHITE_MAT), [(0, 0, 1e18), (0, 0, 1e30)],
                [(0, 0, -1)] * 2)
    assert d[0].tolist() == [1.0, 1.0, 1.0, 1.0]
    assert d[1].tolist() == [0.0, 0.0, 0.0, 1.0]           # d² overflows to inf > FLT_MAX


def test_spot_theta_equal_phi_is_a_hard_edge():
    a = math.radians(40)
    lt = light(SPOT, Diffuse=ONE4, Direction=(0, 0, 1), Range=100, Attenuation0=1, Falloff=1,
               Theta=a, Phi=a)
    snap = snapshot(lights=[lt], material=WHITE_MAT)
    pts = [(0, 0, 1), (math.sin(math.radians(19)), 0, math.cos(math.radians(19))),
           (math.sin(math.radians(21)), 0, math.cos(math.radians(21)))]
    d, _ = both(snap, pts, [(0, 0, -1)] * 3, has_normal=True)
    assert d[:, 3].tolist() == [1.0, 1.0, 1.0]
    assert d[0, 0] == 1.0
    assert 0.9 < d[1, 0] <= 1.0                       # inside: spot 1, N·L = cos 19°
    assert d[2, 0] == 0.0                             # outside: nothing


def test_spot_phi_pi_and_zero_falloff():
    # Phi = π: cP = cos(π/2) rounds to −4.37e-8, so any vertex in front (rho > cP) is lit;
    # Falloff 0 makes the penumbra factor pow(x, 0) = 1.
    lt = light(SPOT, Ambient=ONE4, Direction=(0, 0, 1), Range=100, Attenuation0=1, Falloff=0,
               Theta=0.0, Phi=math.pi)
    snap = snapshot(lights=[lt], material=WHITE_MAT)
    d, _ = both(snap, [(1, 0, 0.001), (1, 0, 0), (0, 0, -1)], None, has_normal=False)
    assert d[0, 0] == 1.0
    assert d[1, 0] == 1.0                             # rho = 0 > cP
    assert d[2, 0] == 0.0                             # straight behind: rho = −1


@pytest.mark.parametrize("power,expected", [(0.0, 1.0), (1e6, 1.0)])
def test_power_zero_and_huge_at_the_highlight(power, expected):
    snap = snapshot(rs={29: 1, 142: 0}, lights=[light(DIRECTIONAL, Specular=ONE4)],
                    material=(Z4, Z4, ONE4, Z4, power))
    _, s = both(snap, [(0, 0, 1)], [(0, 0, -1)])          # N·H = 1 exactly
    assert s[0].tolist() == [expected] * 4


def test_power_huge_off_the_highlight_underflows_to_zero():
    snap = snapshot(rs={29: 1, 142: 0}, lights=[light(DIRECTIONAL, Specular=ONE4)],
                    material=(Z4, Z4, ONE4, Z4, 1e6))
    _, s = both(snap, [(0, 0, 1)], [(0, 0.1, -0.99)])     # N·H = 0.99
    assert s[0].tolist() == [0.0] * 4


def test_negative_light_colours_subtract_and_saturate():
    lights = [light(DIRECTIONAL, Diffuse=(1, 1, 1, 1), index=0),
              light(DIRECTIONAL, Diffuse=(-0.25, -2, 0, 0), index=1)]
    snap = snapshot(lights=lights, material=WHITE_MAT)
    d, _ = both(snap, [(0, 0, 1)], [(0, 0, -1)])
    assert d[0].tolist() == [0.75, 0.0, 1.0, 1.0]


def test_hundred_enabled_lights_use_the_first_eight():
    lights = [light(POINT if i % 3 == 0 else SPOT if i % 3 == 1 else DIRECTIONAL,
                    Diffuse=(0.125, 0.125, 0.125, 1), Direction=(0, 0, 1), Range=100,
                    Attenuation0=1, Theta=3.0, Phi=3.1, Falloff=1, index=i) for i in range(100)]
    snap = snapshot(lights=lights, material=WHITE_MAT)
    d, _ = both(snap, [(0, 0, 1)], [(0, 0, -1)])
    assert d[0, 0] == 1.0                          # 8 × 0.125 along N·L = 1
    d8, _ = both(snapshot(lights=lights[:8], material=WHITE_MAT), [(0, 0, 1)], [(0, 0, -1)])
    assert np.array_equal(d, d8)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_inputs_give_defined_colours(bad):
    lights = [light(POINT, Diffuse=ONE4, Specular=ONE4, Ambient=(0.25, 0, 0, 0), Range=100,
                    Attenuation0=1, index=0),
              light(SPOT, Diffuse=ONE4, Specular=ONE4, Direction=(0, 0, 1), Range=FLT_MAX,
                    Attenuation2=1, Theta=0.5, Phi=1.0, Falloff=3, index=1),
              light(DIRECTIONAL, Diffuse=ONE4, Specular=ONE4, Direction=(bad, 0, 1), index=2)]
    snap = snapshot(rs={29: 1, 143: 1}, lights=lights, material=(ONE4, ONE4, ONE4, Z4, 7.0))
    pts = [(bad, 0, 1), (0, bad, 1), (0, 0, 1), (0, 0, 0)]
    nrm = [(0, 0, -1), (bad, 0, -1), (0, 0, bad), (0, 0, 0)]
    d, s = both(snap, pts, nrm, [(bad, 0.5, 1, 1)] * 4, [(0, bad, 1, 1)] * 4, True, True, True)
    assert ((d >= 0) & (d <= 1)).all() and ((s >= 0) & (s <= 1)).all()


def test_light_beyond_range_contributes_no_ambient():
    snap = snapshot(lights=[light(POINT, Ambient=ONE4, Range=1, Attenuation0=1)],
                    material=WHITE_MAT)
    d, _ = both(snap, [(0, 0, 1), (0, 0, 1.0001)], None, has_normal=False)
    assert d[0, 0] == 1.0 and d[1, 0] == 0.0
