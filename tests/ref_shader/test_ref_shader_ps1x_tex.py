"""REF's ps_1_x texture instructions: coordinates, dependent reads, kills and depth."""

from __future__ import annotations

import math

import pytest

from pyd3d9.ref.shader_ps1x import StageInputs
from rs_helpers import F, Sampler, ps1x, r0

NAN = float("nan")


def T(k):
    """The input key of texture coordinate set k."""
    return (3, k)


def quad_coords(k, base):
    """Four pixels whose coordinate set k is `base` + (0.125·dx, 0.25·dy, 0, 0)."""
    x, y, z, w = base
    return [{T(k): (x + 0.125 * (i % 2), y + 0.25 * (i // 2), z, w)} for i in range(4)]


def colours(table):
    """A sampler returning table[stage] for listed stages and the coordinate otherwise."""
    return Sampler(lambda stage, c: table.get(stage, c))


def test_tex_samples_its_stage_at_its_coordinate_set_with_quad_differences():
    s = Sampler()
    lanes = quad_coords(1, (0.25, 0.5, 0.75, 1.0))
    result = ps1x("ps_1_1\ntex t1\nmov r0, t1", lanes, sample=s)
    assert [c[0] for c in s.calls] == [1, 1, 1, 1]
    stage, coord, ddx, ddy, bias, lod = s.calls[3]
    assert tuple(map(float, coord)) == (0.375, 0.75, 0.75, 1.0)
    assert tuple(map(float, ddx)) == (0.125, 0.0, 0.0, 0.0)
    assert tuple(map(float, ddy)) == (0.0, 0.25, 0.0, 0.0)
    assert float(bias) == 0.0 and lod is None
    assert r0(result, 3) == (0.375, 0.75, 0.75, 1.0)


@pytest.mark.parametrize("flags,expected", [
    (0x103, (0.5, 0.25, 1.0, 4.0)),         # COUNT3 | PROJECTED: divide by z
    (0x104, (0.25, 0.125, 0.5, 4.0)),       # COUNT4 | PROJECTED: divide by w
    (0x102, (2.0, 1.0, 4.0, 4.0)),          # COUNT2 | PROJECTED: divide by y
    (0x101, (1.0, 0.5, 2.0, 4.0)),          # COUNT1 | PROJECTED: no division
    (0x100, (1.0, 0.5, 2.0, 4.0)),          # DISABLE | PROJECTED: no division
    (0x004, (1.0, 0.5, 2.0, 4.0)),          # COUNT4 alone
])
def test_tex_honours_d3dttff_projected(flags, expected):
    s = Sampler()
    stages = [StageInputs(), StageInputs(texture_transform_flags=flags)]
    r = r0(ps1x("ps_1_3\ntex t1\nmov r0, t1", {T(1): (1, 0.5, 2, 4)}, stages=stages, sample=s))
    assert s.coords(1)[0] == expected
    assert r == tuple(min(x, 8.0) for x in expected)


def test_projection_by_zero_gives_infinities_that_the_register_range_clamps():
    stages = [StageInputs(texture_transform_flags=0x104)]
    s = Sampler()
    r = r0(ps1x("ps_1_1\ntex t0\nmov r0, t0", {T(0): (1, -1, 0, 0)}, stages=stages, sample=s))
    c = s.coords(0)[0]
    assert c[:2] == (math.inf, -math.inf) and math.isnan(c[2])
    assert r == (8.0, -8.0, 0.0, 0.0)


def test_ps_1_4_texld_ignores_the_projected_flag_and_uses_dz_dw():
    stages = [StageInputs(texture_transform_flags=0x104)] * 4
    s = Sampler()
    text = "ps_1_4\ntexld r0, t0\ntexld r1, t1_dz.xyz\ntexld r2, t1_dw.xyw\ntexld r3, t1"
    ps1x(text, {T(0): (1, 0.5, 2, 4), T(1): (1, 0.5, 2, 4)}, stages=stages, sample=s)
    assert s.coords(0)[0] == (1.0, 0.5, 2.0, 4.0)
    assert s.coords(1)[0] == (0.5, 0.25, 2.0, 2.0)             # .xyz reads as .xyzz
    assert s.coords(2)[0] == (0.25, 0.125, 4.0, 4.0)
    assert s.coords(3)[0] == (1.0, 0.5, 2.0, 4.0)           # stage = destination register


def test_texcoord_saturates_uvw_and_sets_w_to_one():
    r = r0(ps1x("ps_1_1\ntexcoord t0\nmov r0, t0", {T(0): (1.5, -0.25, 0.5, 7)}))
    assert r == (1.0, 0.0, 0.5, 1.0)


def test_texcrd_copies_the_coordinate_within_the_register_range():
    r = r0(ps1x("ps_1_4\ntexcrd r0.rgb, t2\n", {T(2): (9, -20, 0.5, 3)}))
    assert r == (8.0, -8.0, 0.5, 0.0)
    r = r0(ps1x("ps_1_4\ntexcrd r0, t2_dz.xyz\n", {T(2): (1, 0, 0, 3)}))
    assert r == (8.0, 0.0, 0.0, 0.0)                          # 1/0 → 8, 0/0 (NaN) → 0


def test_texkill_tests_the_first_three_coordinate_components():
    lanes = [{T(0): (0.1, 0, 0, -1)}, {T(0): (-0.0, 0, 0, 0)}, {T(0): (NAN, 0, 0, 0)},
             {T(0): (0, 0, -0.001, 0)}]
    result = ps1x("ps_1_1\ntexkill t0\nmov r0, v0", lanes)
    assert result.killed == (False, False, False, True)


def test_texkill_reads_the_coordinate_not_the_sampled_register():
    s = colours({0: (-1, -1, -1, -1)})
    result = ps1x("ps_1_1\ntex t0\ntexkill t0\nmov r0, t0", {T(0): (0.5, 0.5, 0.5, 1)},
                  sample=s)
    assert result.killed == (False,) * 4


def test_a_killed_quad_still_runs_to_the_end():
    lanes = [{T(1): (-1, 0, 0, 0), T(0): (0.25 * i, 0, 0, 1)} for i in range(4)]
    result = ps1x("ps_1_1\ntexkill t1\ntex t0\nmov r0, t0", lanes, sample=Sampler())
    assert result.killed == (True,) * 4
    assert [r0(result, i)[0] for i in range(4)] == [0.0, 0.25, 0.5, 0.75]


def test_ps_1_4_texkill_of_a_coordinate_and_of_a_phase_2_register():
    lanes = [{T(0): (0, 0, 0, 0), T(1): (0, 0, 0, 0)}, {T(0): (0, -1, 0, 0), T(1): (0, 0, 0, 0)},
             {T(0): (0, 0, 0, 0), T(1): (0, 0, -1, 0)}, {T(0): (0, 0, 0, -1), T(1): (0, 0, 0, -1)}]
    text = "ps_1_4\ntexcrd r1, t1\nphase\ntexkill t0\ntexkill r1\nmov r0, r1"
    assert ps1x(text, lanes).killed == (False, True, True, False)


BUMP = StageInputs(bump_env_mat=(0.5, 0.25, -1.0, 2.0), bump_env_lscale=0.5,
                   bump_env_loffset=0.25)
FAR = StageInputs(bump_env_mat=(8.0, 8.0, 8.0, 8.0))


def test_texbem_perturbs_its_coordinate_with_its_own_stages_matrix():
    s = colours({0: (0.5, -0.25, 0.75, 1.0)})
    r = r0(ps1x("ps_1_1\ntex t0\ntexbem t1, t0\nmov r0, t1", {T(1): (0.25, 0.5, 0.125, 1)},
                stages=[FAR, BUMP], sample=s))
    # u' = 0.25 + (0.5·0.5 + (−1)·(−0.25)) = 0.75, v' = 0.5 + (0.25·0.5 + 2·(−0.25)) = 0.125
    assert s.coords(1)[0] == (0.75, 0.125, 0.125, 1.0)
    assert r == (0.75, 0.125, 0.125, 1.0)


def test_texbem_divides_a_projected_coordinate_before_perturbing_it():
    s = colours({0: (0.5, -0.25, 0.75, 1.0)})
    stage1 = StageInputs(bump_env_mat=BUMP.bump_env_mat, texture_transform_flags=0x104)
    ps1x("ps_1_1\ntex t0\ntexbem t1, t0\nmov r0, t1", {T(1): (0.5, 1, 0.25, 2)},
         stages=[FAR, stage1], sample=s)
    assert s.coords(1)[0] == (0.75, 0.125, 0.125, 2.0)


def test_texbeml_scales_the_colour_by_the_luminance_term():
    s = colours({0: (0.5, -0.25, 0.75, 1.0), 1: (0.5, 1.0, 0.25, 0.75)})
    r = r0(ps1x("ps_1_1\ntex t0\ntexbeml t1, t0\nmov r0, t1", {T(1): (0.25, 0.5, 0, 1)},
                stages=[FAR, BUMP], sample=s))
    assert s.coords(1)[0] == (0.75, 0.125, 0.0, 1.0)
    # k = 0.75·0.5 + 0.25 = 0.625 scales r, g, b; alpha keeps its texel value
    assert r == (0.3125, 0.625, 0.15625, 0.75)


def test_texbeml_luminance_term_is_not_saturated():
    s = colours({0: (0, 0, 1.0, 1.0), 1: (0.5, 0.25, -0.5, 1.0)})
    stages = [FAR, StageInputs(bump_env_lscale=2.0, bump_env_loffset=1.0)]
    r = r0(ps1x("ps_1_1\ntex t0\ntexbeml t1, t0\nmov r0, t1", {}, stages=stages, sample=s))
    assert r == (1.5, 0.75, -1.5, 1.0)                          # k = 3


def test_texbem_quad_differences_are_those_of_the_perturbed_coordinate():
    s = Sampler(lambda stage, c: (0.5 * c[0], 0, 0, 1) if stage == 0 else c)
    lanes = [{T(0): (0.5 * i, 0, 0, 0), T(1): (0, 0, 0, 1)} for i in range(4)]
    ps1x("ps_1_1\ntex t0\ntexbem t1, t0\nmov r0, t1", lanes, stages=[FAR, BUMP], sample=s)
    call = [c for c in s.calls if c[0] == 1][0]
    # du = 0.25·i, u' = 0.5·du = 0.125·i, v' = 0.25·du = 0.0625·i
    assert tuple(map(float, call[2])) == (0.125, 0.0625, 0.0, 0.0)
    assert tuple(map(float, call[3])) == (0.25, 0.125, 0.0, 0.0)


def test_texreg2_instructions_sample_with_register_components():
    s = colours({0: (0.25, 0.5, 0.75, 1.0)})
    ps1x("ps_1_2\ntex t0\ntexreg2ar t1, t0\ntexreg2gb t2, t0\ntexreg2rgb t3, t0\nmov r0, t1",
         {}, sample=s)
    assert s.coords(1)[0] == (1.0, 0.25, 0.0, 0.0)
    assert s.coords(2)[0] == (0.5, 0.75, 0.0, 0.0)
    assert s.coords(3)[0] == (0.25, 0.5, 0.75, 0.0)


N = (0.5, 0.25, 1.0, 0.0)
ROWS = {T(1): (1, 2, 0.5, 1.0), T(2): (0, 4, -1, 0.0), T(3): (2, 0, 0.25, 1.0)}


def test_texm3x2tex_samples_at_two_dot_products():
    s = colours({0: N})
    r = r0(ps1x("ps_1_1\ntex t0\ntexm3x2pad t1, t0\ntexm3x2tex t2, t0\nmov r0, t2", ROWS,
                sample=s))
    assert s.coords(1) == [] and s.coords(2)[0] == (1.5, 0.0, 0.0, 0.0)
    assert r == (1.5, 0.0, 0.0, 0.0)


def test_texm3x2pad_takes_the_source_modifier():
    s = colours({0: (0.75, 0.625, 1.0, 0.0)})
    ps1x("ps_1_2\ntex t0\ntexm3x2pad t1, t0_bx2\ntexm3x2tex t2, t0_bx2\nmov r0, t2", ROWS,
         sample=s)
    assert s.coords(2)[0] == (1.5, 0.0, 0.0, 0.0)               # _bx2 of it is N


@pytest.mark.parametrize("rows,depth", [
    ({T(1): (0.5, 0, 0, 0), T(2): (2, 0, 0, 0)}, 0.25),
    ({T(1): (0.5, 0, 0, 0), T(2): (0, 0, 0, 0)}, 1.0),          # w = 0
    ({T(1): (3, 0, 0, 0), T(2): (2, 0, 0, 0)}, 1.0),            # z/w = 1.5, saturated
    ({T(1): (-1, 0, 0, 0), T(2): (2, 0, 0, 0)}, 0.0),
])
def test_texm3x2depth_replaces_the_depth(rows, depth):
    s = colours({0: (1, 0, 0, 0)})
    result = ps1x("ps_1_3\ntex t0\ntexm3x2pad t1, t0\ntexm3x2depth t2, t0\nmov r0, t0", rows,
                  sample=s)
    assert tuple(map(float, result.outputs[0][(9, 0)])) == (depth, 0.0, 0.0, 0.0)
    assert s.coords(2) == []


def test_texm3x3tex_and_texm3x3():
    s = colours({0: N})
    r = r0(ps1x("ps_1_1\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3tex t3, t0\n"
                "mov r0, t3", ROWS, sample=s))
    assert s.coords(3)[0] == (1.5, 0.0, 1.25, 0.0) and r == (1.5, 0.0, 1.25, 0.0)
    r = r0(ps1x("ps_1_2\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3 t3, t0\n"
                "mov r0, t3", ROWS, sample=colours({0: N})))
    assert r == (1.5, 0.0, 1.25, 1.0)


IDENTITY = {T(1): (1, 0, 0, 1.0), T(2): (0, 1, 0, 0.0), T(3): (0, 0, 1, 1.0)}
SPEC = "ps_1_1\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\n{}\nmov r0, t3"


def test_texm3x3spec_reflects_the_constant_eye_vector():
    s = colours({0: (0, 0, 2, 0)})
    # N = (0, 0, 2), E = (1, 0, 1): 2·(2/4)·N − E = (−1, 0, 1); c0 = (2, 0, 2) reads (1, 0, 1)
    r = r0(ps1x(SPEC.format("texm3x3spec t3, t0, c0"), IDENTITY, f=[(2, 0, 2, 0)], sample=s))
    assert s.coords(3)[0] == (-1.0, 0.0, 1.0, 0.0) and r == (-1.0, 0.0, 1.0, 0.0)


def test_texm3x3vspec_takes_the_eye_vector_from_the_coordinates_w():
    s = colours({0: (0, 0, 2, 0)})
    ps1x(SPEC.format("texm3x3vspec t3, t0"), IDENTITY, sample=s)
    assert s.coords(3)[0] == (-1.0, 0.0, 1.0, 0.0)


def test_texm3x3spec_rounds_each_step_in_float32():
    s = colours({0: (0.75, 0.5, 0.25, 0)})
    ps1x(SPEC.format("texm3x3spec t3, t0, c0"), IDENTITY, f=[(0.1, 0.2, 0.3, 0)], sample=s)
    n = [F(0.75), F(0.5), F(0.25)]
    e = [F(0.1), F(0.2), F(0.3)]
    ne = (n[0] * e[0] + n[1] * e[1]) + n[2] * e[2]
    nn = (n[0] * n[0] + n[1] * n[1]) + n[2] * n[2]
    f = F(2) * (ne / nn)
    assert s.coords(3)[0] == tuple(float(f * n[k] - e[k]) for k in range(3)) + (0.0,)


def test_texm3x3spec_with_a_zero_normal_samples_nan():
    s = colours({0: (0, 0, 0, 0)})
    r = r0(ps1x(SPEC.format("texm3x3spec t3, t0, c0"), IDENTITY, f=[(1, 0, 1, 0)], sample=s))
    assert all(math.isnan(x) for x in s.coords(3)[0][:3])
    assert r == (0.0, 0.0, 0.0, 0.0)                              # NaN reads 0 in a register


def test_texdp3tex_and_texdp3():
    s = colours({0: N})
    r = r0(ps1x("ps_1_2\ntex t0\ntexdp3tex t1, t0\nmov r0, t1", ROWS, sample=s))
    assert s.coords(1)[0] == (1.5, 0.0, 0.0, 0.0) and r == (1.5, 0.0, 0.0, 0.0)
    r = r0(ps1x("ps_1_2\ntex t0\ntexdp3 t1, t0\nmov r0, t1", ROWS, sample=colours({0: N})))
    assert r == (1.5,) * 4


def test_ps_1_4_dependent_read_samples_at_a_register_with_its_differences():
    s = Sampler()
    lanes = quad_coords(0, (0.25, 0.5, 0, 1))
    text = ("ps_1_4\ndef c0, 0.5, 0.5, 1, 1\ntexcrd r1, t0\nmul r1, r1, c0\nphase\n"
            "texld r2, r1\nmov r0, r2")
    result = ps1x(text, lanes, sample=s)
    stage, coord, ddx, ddy, bias, lod = s.calls[1]
    # r1 = t0 · c0 of pixel 1, its alpha lost at the phase
    assert stage == 2 and tuple(map(float, coord)) == (0.1875, 0.25, 0.0, 0.0)
    assert tuple(map(float, ddx)) == (0.0625, 0.0, 0.0, 0.0)
    assert tuple(map(float, ddy)) == (0.0, 0.125, 0.0, 0.0)
    assert r0(result, 1) == (0.1875, 0.25, 0.0, 0.0)


@pytest.mark.parametrize("r5,depth", [((0.5, 2, 9, 9), 0.25), ((0.5, 0, 9, 9), 1.0),
                                      ((2, 1, 0, 0), 1.0), ((-0.5, 1, 0, 0), 0.0)])
def test_texdepth_divides_r5_red_by_green(r5, depth):
    text = "ps_1_4\ntexcrd r5, t0\nphase\ntexdepth r5\nmov r0, r5"
    result = ps1x(text, {T(0): r5})
    assert tuple(map(float, result.outputs[2][(9, 0)])) == (depth, 0.0, 0.0, 0.0)


def test_ps_1_4_db_and_da_are_the_dz_and_dw_modifiers():
    s = Sampler()
    ps1x("ps_1_4\ntexld r1, t1_db.xyz\ntexld r2, t1_da.xyw", {T(1): (1, 0.5, 2, 4)}, sample=s)
    assert s.coords(1)[0] == (0.5, 0.25, 2.0, 2.0)
    assert s.coords(2)[0] == (0.25, 0.125, 4.0, 4.0)
