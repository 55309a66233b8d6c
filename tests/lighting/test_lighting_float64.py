"""Random single vertices: the float32 contract lighting (both devices) stays within 2^-18
(≈ 64 ULPs of 1.0) of an independent float64 transcription of the D3D9 equations, away from
the equations' discontinuities (N·L = 0, N·H = 0, the cone edges), where a rounding can
legitimately switch a term on or off."""

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ffp_math_helpers import DIRECTIONAL, POINT, SPOT, light, light_vertices, lighting_f64, snapshot

c01 = st.floats(0.0, 1.0, width=32)
rgba = st.tuples(c01, c01, c01, c01)
coord = st.floats(-3.0, 3.0, width=32)
vec3 = st.tuples(coord, coord, coord)


@st.composite
def scenes(draw):
    lights = []
    for i in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from([POINT, SPOT, DIRECTIONAL]))
        theta = draw(st.floats(0.1, 2.0))
        lights.append(light(kind, Diffuse=draw(rgba), Specular=draw(rgba), Ambient=draw(rgba),
                            Position=draw(vec3), Direction=draw(vec3), Range=1000.0,
                            Attenuation0=draw(st.floats(0.5, 2.0, width=32)),
                            Attenuation1=draw(st.floats(0.0, 1.0, width=32)),
                            Attenuation2=draw(st.floats(0.0, 1.0, width=32)),
                            Falloff=draw(st.sampled_from([1.0, 2.0])), Theta=theta,
                            Phi=theta + draw(st.floats(0.1, 1.0)), index=i))
    rs = {29: 1, 142: draw(st.integers(0, 1)), 143: 1, 139: draw(st.integers(0, 0xFFFFFF))}
    material = (draw(rgba), draw(rgba), draw(rgba), draw(rgba), draw(st.sampled_from([0.0, 1.0, 2.0, 8.0])))
    return snapshot(rs=rs, lights=lights, material=material), draw(vec3), draw(vec3)


def near_an_edge(snap, V, N) -> bool:
    """True when a float64 decision of the lighting equations is within 1e-3 of its edge."""
    V = np.asarray(V, float)
    n = np.asarray(N, float)
    if np.linalg.norm(n) < 1e-2 or np.linalg.norm(V) < 1e-2:
        return True
    n = n / np.linalg.norm(n)
    for L in snap.lights:
        if L.Type == DIRECTIONAL:
            ld = -np.asarray(L.Direction, float)
            if np.linalg.norm(ld) < 1e-2:
                return True
            ld = ld / np.linalg.norm(ld)
        else:
            D = np.asarray(L.Position, float) - V
            if np.linalg.norm(D) < 1e-2:
                return True
            ld = D / np.linalg.norm(D)
            if L.Type == SPOT:
                dd = np.asarray(L.Direction, float)
                if np.linalg.norm(dd) < 1e-2:
                    return True
                rho = -ld @ (dd / np.linalg.norm(dd))
                if min(abs(rho - math.cos(L.Theta / 2)), abs(rho - math.cos(L.Phi / 2))) < 1e-3:
                    return True
        e = -V / np.linalg.norm(V) if snap.rs[142] else np.array([0.0, 0.0, -1.0])
        h = ld + e
        if abs(n @ ld) < 1e-3 or np.linalg.norm(h) < 1e-2 or abs(n @ (h / np.linalg.norm(h))) < 1e-3:
            return True
    return False


@settings(max_examples=100)
@given(scenes())
def test_contract_lighting_is_close_to_the_float64_equations(scene):
    snap, V, N = scene
    assume(not near_an_edge(snap, V, N))
    d64, s64 = lighting_f64(snap, V, N)
    for device in ("ref", "hal"):
        d, s = light_vertices(device, snap, [V], [N])
        assert np.max(np.abs(d[0] - d64)) <= 2.0 ** -18
        assert np.max(np.abs(s[0] - s64)) <= 2.0 ** -18
