"""The course's Appendix C Lambert + Phong shaders (corrected listing), compiled and run on
REF's interpreter, against the course's formulas (5.6)-(5.10) in float64."""

import numpy as np
import pytest

from cg_helpers import compile_hlsl, run_ps, run_vs

PHONG = """
float4x4 world, iview, mvp;
float4 ldir;
float4 lcolor, acolor;
float slevel, spower;
float4 color;
struct s_input  { float4 pos : POSITION; float3 nor : NORMAL; };
struct s_output { float4 pos : POSITION; float3 nor : TEXCOORD0; float3 eye : TEXCOORD1; };
s_output vs_simple( s_input i )
{
    s_output o;
    o.pos = mul( i.pos, mvp );
    o.nor = mul( i.nor, (float3x3)world );
    o.eye = mul( float3(0, 0, -1), (float3x3)iview );
    return o;
}
float lambert_law( float3 L, float3 N ) { return max( 0, dot( -L, N ) ); }
float phong_law( float3 L, float3 N, float3 V )
{
    float3 R = reflect( L, N );
    return slevel * pow( max( 0, dot( V, R ) ), spower );
}
float4 ps_phong( s_output i ) : COLOR
{
    float3 N = normalize( i.nor );
    float3 V = normalize( i.eye );
    float3 L = normalize( ldir.xyz );
    float3 ambient  = acolor.rgb;
    float3 diffuse  = lambert_law( L, N ) * lcolor.rgb;
    float3 specular = phong_law( L, N, V ) * lcolor.rgb;
    return float4( (ambient + diffuse) * color + specular, 1 );
}
"""

RNG = np.random.default_rng(12)
MVP = RNG.uniform(-1, 1, (4, 4))
WORLD = RNG.uniform(-1, 1, (4, 4))
IVIEW = RNG.uniform(-1, 1, (4, 4))


@pytest.mark.parametrize("profile", ["vs_2_0", "vs_2_a", "vs_3_0"])
def test_vs_simple_transforms_as_the_course_says(profile):
    pos, nor = np.array([0.3, -0.7, 1.5, 1.0]), np.array([0.2, 0.9, -0.4])
    out = run_vs(PHONG, profile, {"POSITION": pos, "NORMAL": nor},
                 {"mvp": MVP, "world": WORLD, "iview": IVIEW}, entry="vs_simple")
    np.testing.assert_allclose(out["POSITION"], pos @ MVP, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(out["TEXCOORD0"][:3], nor @ WORLD[:3, :3], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(out["TEXCOORD1"][:3], np.array([0, 0, -1.0]) @ IVIEW[:3, :3],
                               rtol=1e-6, atol=1e-6)


def _phong64(nor, eye, ldir, lcolor, acolor, color, slevel, spower):
    n = nor / np.linalg.norm(nor)
    v = eye / np.linalg.norm(eye)
    l = ldir / np.linalg.norm(ldir)
    fd = max(0.0, np.dot(-l, n))                       # (5.6), L the light's travel direction
    r = l - 2 * np.dot(n, l) * n                       # reflect(L, N)
    fs = slevel * max(0.0, np.dot(v, r)) ** spower     # (5.8)
    rgb = (acolor + fd * lcolor) * color + fs * lcolor  # (5.10) with p_a = acolor
    return np.append(rgb, 1.0)


@pytest.mark.parametrize("profile", ["ps_2_0", "ps_2_a", "ps_2_b", "ps_3_0"])
@pytest.mark.parametrize("case", range(4))
def test_ps_phong_gives_the_course_formula(profile, case):
    rng = np.random.default_rng(case)
    nor, eye = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
    ldir = -nor + rng.uniform(-0.3, 0.3, 3)            # light mostly facing the surface
    lcolor, acolor, color = rng.uniform(0, 1, 3), rng.uniform(0, 0.3, 3), rng.uniform(0, 1, 3)
    slevel, spower = 0.8, 7.0
    out = run_ps(PHONG, profile, {"TEXCOORD0": nor, "TEXCOORD1": eye},
                 {"ldir": np.append(ldir, 0), "lcolor": np.append(lcolor, 1),
                  "acolor": np.append(acolor, 1), "color": np.append(color, 1),
                  "slevel": slevel, "spower": spower}, entry="ps_phong")
    want = _phong64(nor, eye, ldir, lcolor, acolor, color, slevel, spower)
    np.testing.assert_allclose(out["COLOR0"], want, rtol=2e-5, atol=2e-6)


def test_lambert_is_zero_facing_away_and_ambient_remains():
    out = run_ps(PHONG, "ps_2_0", {"TEXCOORD0": [0, 0, 1], "TEXCOORD1": [0, 0, 1]},
                 {"ldir": [0, 0, 1, 0], "lcolor": [1, 1, 1, 1], "acolor": [0.25, 0.5, 0.125, 1],
                  "color": [1, 1, 1, 1], "slevel": 0.0, "spower": 1.0}, entry="ps_phong")
    assert list(out["COLOR0"]) == [0.25, 0.5, 0.125, 1.0]


def test_registers_of_the_course_shaders_are_fxcs():
    # measured with fxc 9.29.952.3111: vs_simple mvp c0 (4), world c4 (3), iview c7 (3);
    # ps_phong ldir c0, lcolor c1, acolor c2, slevel c3, spower c4, color c5 (1 each)
    _, vs, _ = compile_hlsl(PHONG, "vs_2_0", "vs_simple")
    assert {n: (c.index, c.count) for n, c in vs.items()} == {
        "mvp": (0, 4), "world": (4, 3), "iview": (7, 3)}
    program, ps, _ = compile_hlsl(PHONG, "ps_2_0", "ps_phong")
    assert {n: (c.index, c.count) for n, c in ps.items()} == {
        "ldir": (0, 1), "lcolor": (1, 1), "acolor": (2, 1), "slevel": (3, 1), "spower": (4, 1),
        "color": (5, 1)}
    program, _, _ = compile_hlsl(PHONG, "vs_2_0", "vs_simple")
    assert program.slots == 10          # fxc: "approximately 10 instruction slots used"
