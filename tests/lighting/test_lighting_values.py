"""Fixed-function lighting of single vertices: values measured on Windows, hand-computed
values, and the float64 D3D9 equations, on REF and HAL.

Windows values: Wine's d3d8/d3d9 `test_specular_lighting` renders a 5×5-vertex grid at
z = 1 with normal (0, 0, −1) and identity matrices, material specular (1, 1, 1, 1), one
light of specular (1, 1, 1, 0); the pixels read back at (160|320|480, 120|240|360) are the
vertices at x, y ∈ {−0.5, 0, 0.5} (y up), so they are vertex colours (the test allows ±1).
"""

import math

import numpy as np
import pytest

from ffp_math_helpers import (DIRECTIONAL, POINT, SPOT, light, light_vertices, lighting_f64,
                              snapshot)

DEVICES = ["ref", "hal"]
Z4 = (0.0, 0.0, 0.0, 0.0)
WHITE_SPEC = (1.0, 1.0, 1.0, 0.0)
RS_SPECULARENABLE, RS_AMBIENT, RS_COLORVERTEX, RS_LOCALVIEWER, RS_NORMALIZE = 29, 139, 141, 142, 143
RS_DIFFUSESRC, RS_SPECSRC, RS_AMBIENTSRC, RS_EMISSIVESRC = 145, 146, 147, 148

WIN_LIGHTS = {
    "directional": light(DIRECTIONAL, Specular=WHITE_SPEC, Direction=(0, 0, 1)),
    "point": light(POINT, Specular=WHITE_SPEC, Range=100, Attenuation2=1),
    "spot": light(SPOT, Specular=WHITE_SPEC, Direction=(0, 0, 1), Range=100, Falloff=1,
                  Attenuation2=1, Theta=math.pi / 12, Phi=math.pi / 3),
    "point_range": light(POINT, Specular=WHITE_SPEC, Range=1.2, Attenuation2=1),
    "point_side": light(POINT, Specular=WHITE_SPEC, Position=(-1.1, 0, 1.1), Range=100,
                        Attenuation2=1),
}
# (light, LOCALVIEWER, Power) -> the grey level at the 3×3 points, rows y = 0.5, 0, −0.5.
WIN_EXPECTED = [
    ("directional", 0, 30.0, [0xff] * 9),
    ("directional", 1, 30.0, [0x3c, 0x71, 0x3c, 0x71, 0xff, 0x71, 0x3c, 0x71, 0x3c]),
    ("point", 0, 30.0, [0x28, 0x5a, 0x28, 0x5a, 0xff, 0x5a, 0x28, 0x5a, 0x28]),
    ("point", 1, 30.0, [0x00, 0x07, 0x00, 0x07, 0xff, 0x07, 0x00, 0x07, 0x00]),
    ("spot", 0, 30.0, [0x00, 0x14, 0x00, 0x14, 0xff, 0x14, 0x00, 0x14, 0x00]),
    ("spot", 1, 30.0, [0x00, 0x02, 0x00, 0x02, 0xff, 0x02, 0x00, 0x02, 0x00]),
    ("point_range", 0, 30.0, [0x00, 0x5a, 0x00, 0x5a, 0xff, 0x5a, 0x00, 0x5a, 0x00]),
    ("point_side", 1, 0.0, [0x00] * 9),
    ("directional", 0, 0.0, [0xff] * 9),
    ("directional", 1, 0.0, [0xff] * 9),
    ("point", 0, 0.0, [0xaa, 0xcc, 0xaa, 0xcc, 0xff, 0xcc, 0xaa, 0xcc, 0xaa]),
    ("point", 1, 0.0, [0xaa, 0xcc, 0xaa, 0xcc, 0xff, 0xcc, 0xaa, 0xcc, 0xaa]),
    ("spot", 0, 0.0, [0x00, 0x2e, 0x00, 0x2e, 0xff, 0x2e, 0x00, 0x2e, 0x00]),
    ("spot", 1, 0.0, [0x00, 0x2e, 0x00, 0x2e, 0xff, 0x2e, 0x00, 0x2e, 0x00]),
    ("point_range", 0, 0.0, [0x00, 0xcc, 0x00, 0xcc, 0xff, 0xcc, 0x00, 0xcc, 0x00]),
]
GRID = [(x, y, 1.0) for y in (0.5, 0.0, -0.5) for x in (-0.5, 0.0, 0.5)]


def unorm8(x):
    return np.floor(np.asarray(x, np.float64) * 255 + 0.5).astype(int)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("name,local,power,grey", WIN_EXPECTED)
def test_specular_matches_windows(device, name, local, power, grey):
    snap = snapshot(rs={RS_SPECULARENABLE: 1, RS_LOCALVIEWER: local}, lights=[WIN_LIGHTS[name]],
                    material=(Z4, Z4, (1, 1, 1, 1), Z4, power))
    diffuse, specular = light_vertices(device, snap, GRID, [(0, 0, -1)] * 9)
    # Exactly the Windows grey levels after packing to 8 bits (the test tolerates ±1; we
    # match exactly), alpha = Cs.a·Ls.a = 0, diffuse black with material alpha 0.
    assert list(unorm8(specular[:, 0])) == grey
    assert np.array_equal(specular[:, 0], specular[:, 1]) and np.array_equal(specular[:, 0], specular[:, 2])
    assert np.all(specular[:, 3] == 0)
    assert np.all(diffuse == 0)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("name,local,power,grey", WIN_EXPECTED)
def test_specular_within_ulps_of_float64(device, name, local, power, grey):
    """The float32 contract result is within 2^-19 (≈ 32 ULPs of 1.0) of the float64 docs
    formula; pow amplifies the float32 rounding of N·H by Power (here 30)."""
    snap = snapshot(rs={RS_SPECULARENABLE: 1, RS_LOCALVIEWER: local}, lights=[WIN_LIGHTS[name]],
                    material=(Z4, Z4, (1, 1, 1, 1), Z4, power))
    _, specular = light_vertices(device, snap, GRID, [(0, 0, -1)] * 9)
    for i, p in enumerate(GRID):
        _, s64 = lighting_f64(snap, p, (0, 0, -1))
        assert np.max(np.abs(specular[i] - s64)) <= 2.0 ** -19


# --- hand-computed single vertices -----------------------------------------------------------

@pytest.mark.parametrize("device", DEVICES)
def test_directional_diffuse_ambient_emissive_exact(device):
    # Material D (0.5, 1, 1, 0.75), A (1, 0.5, 0, 1), E (0.125, 0, 0, 1); global ambient
    # 0x00402000 = (64, 32, 0)/255; light Ld (0.5, 0.25, 1), La (0.25, 0, 0), direction
    # (0, 0, 1) so L = (0, 0, −1) and N = (0, 0, −1): N·L = 1.
    snap = snapshot(rs={RS_AMBIENT: 0x00402000},
                    lights=[light(DIRECTIONAL, Diffuse=(0.5, 0.25, 1, 1), Ambient=(0.25, 0, 0, 0),
                                  Direction=(0, 0, 1))],
                    material=((0.5, 1, 1, 0.75), (1, 0.5, 0, 1), Z4, (0.125, 0, 0, 1), 0.0))
    d, s = light_vertices(device, snap, [(3, -2, 7)], [(0, 0, -1)])
    ga = np.float32(64) / np.float32(255), np.float32(32) / np.float32(255)
    r = (np.float32(1) * (ga[0] + np.float32(0.25)) + np.float32(0.5) * np.float32(0.5)) + np.float32(0.125)
    g = np.float32(0.5) * ga[1] + np.float32(0.25)
    assert d[0].tolist() == [r, g, 1.0, 0.75]
    assert s[0].tolist() == [0.0, 0.0, 0.0, 1.0]       # SPECULARENABLE off, no vertex specular


@pytest.mark.parametrize("device", DEVICES)
def test_point_attenuation_exact(device):
    # Light at the eye, vertex 2 units ahead: d = 2, att = 1/(0.5 + 0.25·2 + 0.5·4) = 1/3.
    snap = snapshot(lights=[light(POINT, Diffuse=(0.75, 0.75, 0.75, 1), Ambient=(0.5, 0, 0, 0),
                                  Range=10, Attenuation0=0.5, Attenuation1=0.25, Attenuation2=0.5)],
                    material=((1, 1, 1, 1), (1, 1, 1, 1), Z4, Z4, 0.0))
    d, _ = light_vertices(device, snap, [(0, 0, 2)], [(0, 0, -1)])
    att = np.float32(1) / np.float32(3)
    assert d[0, 0] == np.float32(0.5) * att + np.float32(0.75) * att
    assert d[0, 1] == np.float32(0.75) * att
    assert abs(float(d[0, 1]) - 0.25) <= 2 ** -25


@pytest.mark.parametrize("device", DEVICES)
def test_point_light_transformed_by_view(device):
    # A view translating by (0, 0, 5): the world light at (0, 0, −5) is the eye.
    view = np.eye(4, dtype=np.float32)
    view[3, 2] = 5
    snap = snapshot(view=view, lights=[light(POINT, Diffuse=(1, 1, 1, 1), Position=(0, 0, -5),
                                             Range=100, Attenuation0=1)],
                    material=((1, 0.5, 0.25, 1), Z4, Z4, Z4, 0.0))
    d, _ = light_vertices(device, snap, [(0, 0, 4)], [(0, 0, -1)])
    assert d[0].tolist() == [1.0, 0.5, 0.25, 1.0]
    d, _ = light_vertices(device, snap, [(0, 0, 4)], [(0, 0, 1)])     # facing away
    assert d[0].tolist() == [0.0, 0.0, 0.0, 1.0]


@pytest.mark.parametrize("device", DEVICES)
def test_directional_direction_transformed_by_view_and_normalised(device):
    # View rotates +x to +z (row vectors): the world direction (−3, 0, 0) becomes (0, 0, −3)
    # in camera space, L = (0, 0, 1); N·L = 1 for N = (0, 0, 1).
    view = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]], np.float32)
    snap = snapshot(view=view, lights=[light(DIRECTIONAL, Diffuse=(0.5, 0.5, 0.5, 1),
                                             Direction=(-3, 0, 0))],
                    material=((1, 1, 1, 1), Z4, Z4, Z4, 0.0))
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, 1)])
    assert d[0].tolist() == [0.5, 0.5, 0.5, 1.0]


@pytest.mark.parametrize("device", DEVICES)
def test_spot_cone_regions(device):
    # Spot at the eye pointing +z, Theta 60° (cos 30° = 0.866), Phi 120° (cos 60° = 0.5),
    # Falloff 2. Vertices straight ahead (rho 1 → 1), at 45° (rho 0.7071 → ((rho − cP)/(cT − cP))²)
    # and at 70° (rho 0.342 → outside: nothing, not even ambient).
    lt = light(SPOT, Diffuse=(1, 1, 1, 1), Ambient=(0.25, 0.25, 0.25, 0), Direction=(0, 0, 1),
               Range=100, Attenuation0=1, Falloff=2, Theta=math.radians(60), Phi=math.radians(120))
    snap = snapshot(lights=[lt], material=(Z4, (1, 1, 1, 1), Z4, Z4, 0.0))
    a70 = math.radians(70)
    pts = [(0, 0, 5), (3, 0, 3), (math.sin(a70), 0, math.cos(a70))]
    d, _ = light_vertices(device, snap, pts, [(0, 0, -1)] * 3, has_normal=False)
    assert d[0, 0] == np.float32(0.25)
    ct, cp = math.cos(math.radians(30)), math.cos(math.radians(60))
    expected = 0.25 * ((math.sqrt(0.5) - cp) / (ct - cp)) ** 2
    assert abs(float(d[1, 0]) - expected) <= 2 ** -20
    assert d[2, 0] == 0.0


@pytest.mark.parametrize("device", DEVICES)
def test_specular_needs_n_dot_l_positive_and_power_zero_gives_one(device):
    # Spec §12.3: Power 0 makes the specular factor exactly 1 wherever N·L > 0 and N·H > 0.
    snap = snapshot(rs={RS_SPECULARENABLE: 1, RS_LOCALVIEWER: 0},
                    lights=[light(DIRECTIONAL, Specular=(0.5, 0.25, 1, 1), Direction=(1, 0, 1))],
                    material=(Z4, Z4, (1, 1, 1, 0.5), Z4, 0.0))
    d, s = light_vertices(device, snap, [(0, 0, 1), (0, 0, 1)], [(-1, 0, -1), (1, 0, 1)],
                          has_normal=True)
    assert s[0].tolist() == [0.5, 0.25, 1.0, 0.5]
    assert s[1].tolist() == [0.0, 0.0, 0.0, 0.0]          # back-facing: N·L < 0


@pytest.mark.parametrize("device", DEVICES)
def test_colour_sources(device):
    # Vertex diffuse (0.5, 0.25, 1, 0.5) and specular (0.25, 1, 0.5, 1); a white light.
    lt = light(DIRECTIONAL, Diffuse=(1, 1, 1, 1), Ambient=(1, 1, 1, 1), Direction=(0, 0, 1))
    mat = ((0.125, 0.125, 0.125, 1), Z4, Z4, (0, 0, 0.0625, 0), 0.0)
    vd, vs = (0.5, 0.25, 1, 0.5), (0.25, 1, 0.5, 1)
    # Default sources: diffuse = COLOR1, ambient = emissive = MATERIAL.
    snap = snapshot(lights=[lt], material=mat)
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], [vd], [vs], True, True, True)
    assert d[0].tolist() == [0.5, 0.25, 1.0, 0.5]
    # Diffuse from COLOR2, emissive from COLOR1.
    snap = snapshot(rs={RS_DIFFUSESRC: 2, RS_EMISSIVESRC: 1}, lights=[lt], material=mat)
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], [vd], [vs], True, True, True)
    assert d[0].tolist() == [0.75, 1.0, 1.0, 1.0]
    # COLOR1 named but the format has no diffuse: the material (spec §12.5).
    snap = snapshot(lights=[lt], material=mat)
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], None, [vs], True, False, True)
    assert d[0].tolist() == [0.125, 0.125, 0.1875, 1.0]
    # COLORVERTEX FALSE: the material whatever the sources say.
    snap = snapshot(rs={RS_COLORVERTEX: 0}, lights=[lt], material=mat)
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], [vd], [vs], True, True, True)
    assert d[0].tolist() == [0.125, 0.125, 0.1875, 1.0]
    # Ambient from COLOR2 (0.25, 1, 0.5) times the light ambient 1, plus diffuse COLOR1.
    snap = snapshot(rs={RS_AMBIENTSRC: 2}, lights=[lt], material=mat)
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], [vd], [vs], True, True, True)
    assert d[0].tolist() == [0.75, 1.0, 1.0, 0.5]
    # A declared colour on an unfed stream arrives as zeros: Cd = 0 (spec §12.5).
    snap = snapshot(lights=[lt], material=mat)
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], [Z4], [vs], True, True, True)
    assert d[0].tolist() == [0.0, 0.0, 0.0625, 0.0]


@pytest.mark.parametrize("device", DEVICES)
def test_specular_material_source_and_disabled_specular_passes_vertex_specular(device):
    lt = light(DIRECTIONAL, Specular=(1, 1, 1, 1), Direction=(0, 0, 1))
    vs = (0.25, 0.5, 0.75, 0.5)
    snap = snapshot(rs={RS_SPECULARENABLE: 1, RS_LOCALVIEWER: 0}, lights=[lt],
                    material=(Z4, Z4, (1, 1, 1, 1), Z4, 10.0))
    _, s = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], None, [vs], True, False, True)
    assert s[0].tolist() == [0.25, 0.5, 0.75, 0.5]        # Cs = COLOR2 (default source) · 1
    snap = snapshot(rs={RS_SPECULARENABLE: 0}, lights=[lt], material=(Z4, Z4, (1, 1, 1, 1), Z4, 10.0))
    _, s = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], None, [vs], True, False, True)
    assert s[0].tolist() == [0.25, 0.5, 0.75, 0.5]        # specular off: the vertex specular


@pytest.mark.parametrize("device", DEVICES)
def test_normalizenormals_and_scaled_normals(device):
    # Spec §12.2: normals are not renormalised unless NORMALIZENORMALS, so a long normal
    # brightens diffuse lighting (N·L is not clamped to 1).
    lt = light(DIRECTIONAL, Diffuse=(0.25, 0.25, 0.25, 1), Direction=(0, 0, 1))
    snap = snapshot(lights=[lt], material=((1, 1, 1, 1), Z4, Z4, Z4, 0.0))
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -2)])
    assert d[0, 0] == 0.5
    snap = snapshot(rs={RS_NORMALIZE: 1}, lights=[lt], material=((1, 1, 1, 1), Z4, Z4, Z4, 0.0))
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -2)])
    assert d[0, 0] == 0.25


@pytest.mark.parametrize("device", DEVICES)
def test_windows_lit_quads_without_normals_and_with_singular_and_nonaffine_world(device):
    """Wine's `lighting_test` (passes on Windows): with the default light enabled (white,
    direction (0, 0, 1)) and a blue vertex diffuse, normal (0, 0, −1): identity world → blue;
    singular world → still blue; a non-affine world whose 4×4 inverse transpose zeroes the
    normal → black; no normal in the format → black."""
    from pyd3d9.hal.lighting import normal_matrix as hal_nm, transform_normals
    from pyd3d9.ref.lighting import normal_matrix as ref_nm, transform_normal
    default = light(DIRECTIONAL, Diffuse=(1, 1, 1, 0), Direction=(0, 0, 1))
    singular = [[1, 0, 1, 0], [0, 1, 0, 0], [1, 0, 1, 0], [0, 0, 0.5, 1]]
    nonaffine = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -1], [10, 10, 10, 0]]
    blue = (0, 0, 1, 1)
    for world, expected in ((np.eye(4), 1.0), (singular, 1.0), (nonaffine, 0.0)):
        snap = snapshot(lights=[default], world=world)
        if device == "ref":
            n = transform_normal((0, 0, -1), ref_nm(snap.world[0], snap.view))
        else:
            n = transform_normals(np.float32([[0, 0, -1]]), hal_nm(snap.world[0], snap.view))[0]
        d, _ = light_vertices(device, snap, [(0, 0, 1)], [n], [blue], None, True, True, False)
        assert d[0].tolist() == [0.0, 0.0, expected, 1.0]
    snap = snapshot(lights=[default])
    d, _ = light_vertices(device, snap, [(0, 0, 1)], None, [blue], None, False, True, False)
    assert d[0].tolist() == [0.0, 0.0, 0.0, 1.0]


@pytest.mark.parametrize("device", DEVICES)
def test_only_the_first_eight_lights_take_part(device):
    # 100 enabled lights of 1/16 each: only MaxActiveLights = 8 of them are summed.
    lights = [light(DIRECTIONAL, Diffuse=(0.0625, 0.0625, 0.0625, 1), Direction=(0, 0, 1), index=i)
              for i in range(100)]
    snap = snapshot(lights=lights, material=((1, 1, 1, 1), Z4, Z4, Z4, 0.0))
    d, _ = light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)])
    assert d[0, 0] == 0.5


def test_normal_matrix_is_inverse_transpose_of_world_view():
    from pyd3d9.hal.lighting import normal_matrix as hal_nm
    from pyd3d9.ref.lighting import normal_matrix as ref_nm
    world = np.diag([2.0, 4.0, 0.5, 1.0]).astype(np.float32)
    view = np.eye(4, dtype=np.float32)
    view[3] = (1, 2, 3, 1)
    expected = np.diag([0.5, 0.25, 2.0]).astype(np.float32)
    assert np.array_equal(np.array(ref_nm(world, view), np.float32), expected)
    assert np.array_equal(hal_nm(world, view), expected)


@pytest.mark.parametrize("device", DEVICES)
def test_declared_colour_without_values_is_a_clear_error(device):
    snap = snapshot(lights=[light(DIRECTIONAL, Diffuse=(1, 1, 1, 1))])
    with pytest.raises(ValueError, match="COLOR0"):
        light_vertices(device, snap, [(0, 0, 1)], [(0, 0, -1)], None, None, True, True, False)
