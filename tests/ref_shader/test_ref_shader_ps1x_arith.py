"""REF's ps_1_x arithmetic: constant and register ranges, shifts, modifiers, cnd, co-issue."""

from __future__ import annotations

import pytest

from pyd3d9.caps import device_caps
from pyd3d9.constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF
from pyd3d9.errors import InvalidCallError
from pyd3d9.ref.shader_ps1x import MAX_VALUE, StageInputs, run_ps1x
from pyd3d9.shader import ShaderConstants
from rs_helpers import F, Sampler, bits, program, ps1x, r0, quad

NAN, INF = float("nan"), float("inf")
V0 = (1, 0)


def run(text, v0=(0, 0, 0, 0), f=(), stages=(), sample=None, lane=0):
    """pixel `lane`'s r0 of `text` with v0 in every pixel."""
    return r0(ps1x(text, {V0: v0}, f=f, stages=stages, sample=sample), lane)


def test_the_register_range_is_the_caps_pixelshader1xmaxvalue():
    for devtype in (D3DDEVTYPE_REF, D3DDEVTYPE_HAL):
        assert device_caps(devtype).PixelShader1xMaxValue == float(MAX_VALUE) == 8.0


@pytest.mark.parametrize("version", ["ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4"])
def test_def_and_application_constants_are_clamped_to_minus_one_one(version):
    text = (f"{version}\ndef c0, -1.5, 1.25, 0.5, -0.25\nadd r0, c0, c1")
    r = run(text, f=[(0, 0, 0, 0), (0.25, -2.0, 0.25, 3.0)])
    assert r == (-0.75, 0.0, 0.75, 0.75)            # (-1, 1, .5, -.25) + (.25, -1, .25, 1)


def test_program_constants_override_the_application_and_nan_constants_read_zero():
    assert run("ps_1_1\ndef c1, 0.5, 0.5, 0.5, 0.5\nmov r0, c1", f=[(0,) * 4, (0.25,) * 4]) == \
        (0.5,) * 4
    assert run("ps_1_1\nmov r0, c0", f=[(NAN, INF, -INF, -0.0)]) == (0.0, 1.0, -1.0, -0.0)
    assert run("ps_1_1\nmov r0, c7") == (0.0,) * 4                  # beyond the array


def test_ps_2_0_constants_are_not_clamped():
    r = quad("mov oC0, c0", [{}] * 4, f=[(2.0, -3.0, 0.5, 9.0)], version="ps_2_0")
    assert tuple(float(x) for x in r.outputs[0][(8, 0)]) == (2.0, -3.0, 0.5, 9.0)


def test_colour_inputs_read_saturated():
    assert run("ps_1_1\nmov r0, v0", (1.5, -0.25, 0.5, NAN)) == (1.0, 0.0, 0.5, 0.0)
    assert run("ps_1_4\nmov r0, v1") == (0.0,) * 4                  # not supplied


@pytest.mark.parametrize("shift,expected", [
    ("_x2", (1.5, -1.0, 0.25, 2.0)), ("_x4", (3.0, -2.0, 0.5, 4.0)),
    ("_x8", (6.0, -4.0, 1.0, 8.0)), ("_d2", (0.375, -0.25, 0.0625, 0.5)),
    ("_d4", (0.1875, -0.125, 0.03125, 0.25)), ("_d8", (0.09375, -0.0625, 0.015625, 0.125)),
])
def test_result_shift_scales_by_a_power_of_two(shift, expected):
    version = "ps_1_4" if shift in ("_x8", "_d8", "_d4") else "ps_1_1"
    text = f"{version}\ndef c0, 0.75, -0.5, 0.125, 1\ndef c1, 1, 1, 1, 1\nmul{shift} r0, c0, c1"
    assert run(text) == expected


def test_shift_comes_before_saturate():
    text = "ps_1_1\ndef c0, 0.75, -0.5, 0.125, 0.3\nmul_x4_sat r0, c0, c0"
    assert run(text) == (1.0, 1.0, float(F(0.0625)), float(F(0.3) * F(0.3) * F(4)))
    assert run("ps_1_4\ndef c0, -0.75, 0.25, 1, 0\nmov_x2_sat r0, c0") == (0.0, 0.5, 1.0, 0.0)


def test_results_are_clamped_to_the_register_range():
    text = ("ps_1_4\ndef c0, 1, -1, 0.5, -0.75\nmul_x8 r1, c0, c0.r\nadd r0, r1, r1")
    assert run(text) == (8.0, -8.0, 8.0, -8.0)                       # 16, -16, 8, -12
    text = "ps_1_1\ndef c0, 1, -1, 0.5, 1\nmul_x4 r1, c0, c0.a\nadd_x4 r0, r1, r1"
    assert run(text) == (8.0, -8.0, 8.0, 8.0)


def test_sampled_values_are_clamped_too_nan_reads_zero():
    s = Sampler(lambda stage, c: (NAN, INF, -INF, 20.0))
    assert run("ps_1_1\ntex t0\nmov r0, t0", sample=s) == (0.0, 8.0, -8.0, 8.0)
    assert run("ps_1_4\ntexld r0, t0", sample=s) == (0.0, 8.0, -8.0, 8.0)


@pytest.mark.parametrize("modifier,expected", [
    ("c0_bias", (-0.5, 0.25, 0.0, -1.5)),
    ("-c0_bias", (0.5, -0.25, -0.0, 1.5)),
    ("c0_bx2", (-1.0, 0.5, 0.0, -3.0)),
    ("-c0_bx2", (1.0, -0.5, -0.0, 3.0)),
    ("1-c0", (1.0, 0.25, 0.5, 2.0)),
    ("-c0", (-0.0, -0.75, -0.5, 1.0)),
])
def test_source_modifiers(modifier, expected):
    r = run(f"ps_1_1\ndef c0, 0, 0.75, 0.5, -1\nmov r0, {modifier}")
    assert bits(r) == bits(expected)


def test_ps_1_4_x2_source_modifier():
    assert run("ps_1_4\ndef c0, 0, 0.75, 0.5, -1\nmov r0, c0_x2") == (0.0, 1.5, 1.0, -2.0)
    assert run("ps_1_4\ndef c0, 0, 0.75, 0.5, -1\nmov r0, -c0_x2") == (-0.0, -1.5, -1.0, 2.0)


def test_arithmetic_instructions():
    consts = "def c0, 0.5, -0.25, 1, 0.125\ndef c1, 0.25, 0.5, -1, 1\ndef c2, 1, 0, 0.5, -0.5\n"
    cases = {
        "add r0, c0, c1": (0.75, 0.25, 0.0, 1.125),
        "sub r0, c0, c1": (0.25, -0.75, 2.0, -0.875),
        "mul r0, c0, c1": (0.125, -0.125, -1.0, 0.125),
        "mad r0, c0, c1, c2": (1.125, -0.125, -0.5, -0.375),
        "lrp r0, c0, c1, c2": (0.625, -0.125, -1.0, -0.3125),
        "dp3 r0, c0, c1": (-1.0,) * 4,
        "mov r0.rg, c0": (0.5, -0.25, 0.0, 0.0),
    }
    for body, expected in cases.items():
        assert run("ps_1_1\n" + consts + body) == expected, body
    assert run("ps_1_2\n" + consts + "dp4 r0, c0, c1") == (-0.875,) * 4
    assert run("ps_1_2\n" + consts + "cmp r0, c1, c0, c2") == (0.5, -0.25, 0.5, 0.125)
    assert run("ps_1_4\ndef c0, -0, 0, -0.5, 0\ndef c1, 1, 1, 1, 1\ndef c2, 0.5, 0.5, 0.5, 0.5\n"
               "cmp r0, c0, c1, c2") == (1.0, 1.0, 0.5, 1.0)


def test_cnd_in_ps_1_1_to_1_3_compares_r0_alpha_for_every_component():
    for alpha, picked in ((0.5, "c2"), (0.50001, "c1"), (1.0, "c1"), (-1.0, "c2")):
        text = (f"ps_1_1\ndef c0, 0, 0, 0, {alpha}\ndef c1, 1, 0.5, 0.25, 0.75\n"
                "def c2, -1, -0.5, -0.25, -0.75\nmov r0, c0\ncnd r0, r0.a, c1, c2")
        expected = (1.0, 0.5, 0.25, 0.75) if picked == "c1" else (-1.0, -0.5, -0.25, -0.75)
        assert run(text) == expected, alpha


def test_cnd_in_ps_1_4_compares_each_component():
    text = ("ps_1_4\ndef c0, 0.5, 0.75, 0, 1\ndef c1, 1, 1, 1, 1\ndef c2, -1, -1, -1, -1\n"
            "cnd r0, c0, c1, c2")
    assert run(text) == (-1.0, 1.0, -1.0, 1.0)
    # a NaN colour input saturates to 0 on the way in, so it takes src2
    assert run("ps_1_4\ndef c1, 1, 1, 1, 1\ndef c2, -1, -1, -1, -1\ncnd r0, v0, c1, c2",
               (NAN, 0.6, 0.5, 1)) == (-1.0, 1.0, -1.0, 1.0)


def test_coissued_cnd_before_ps_1_4_selects_its_first_source():
    text = ("ps_1_1\ndef c0, 0, 0, 0, 0\ndef c1, 1, 0.5, 0.25, 0.75\n"
            "def c2, -1, -0.5, -0.25, -0.75\nmov r0, c0\nmov r0.a, c0\n+cnd r0.rgb, r0.a, c1, c2")
    assert run(text) == (1.0, 0.5, 0.25, 0.0)
    not_coissued = text.replace("+cnd", "cnd")
    assert run(not_coissued) == (-1.0, -0.5, -0.25, 0.0)


def test_a_coissued_pair_reads_its_sources_before_either_writes():
    text = ("ps_1_1\ndef c0, 0.25, 0.5, 0.75, 1\ndef c1, -1, -1, -1, -1\nmov r0, c0\n"
            "mov r0.rgb, c1\n+mov r0.a, r0.b")
    assert run(text) == (-1.0, -1.0, -1.0, 0.75)                     # r0.b before the rgb write
    sequential = text.replace("+mov", "mov")
    assert run(sequential) == (-1.0, -1.0, -1.0, -1.0)


def test_bem_applies_the_bump_matrix_of_the_destination_stage():
    text = ("ps_1_4\ndef c0, 0.5, 0.25, 0, 0\ndef c1, 0.5, -1, 0, 0\nbem r2.rg, c0, c1\n"
            "mov r0, r2")
    stages = [StageInputs(), StageInputs(), StageInputs(bump_env_mat=(2.0, 0.5, 0.25, -1.0))]
    # r = 0.5 + (2·0.5 + 0.25·(−1)) = 1.25, g = 0.25 + (0.5·0.5 + (−1)·(−1)) = 1.5
    assert run(text, stages=stages) == (1.25, 1.5, 0.0, 0.0)
    assert run(text) == (0.5, 0.25, 0.0, 0.0)                         # default matrix 0


def test_phase_loses_the_alpha_of_the_temporary_registers():
    text = ("ps_1_4\ndef c0, 0.25, 0.5, 0.75, 1\nmov r1, c0\nmov r0, c0\nphase\n"
            "mov r0.rgb, r1\n")
    assert run(text) == (0.25, 0.5, 0.75, 0.0)
    assert run(text.replace("phase\n", "")) == (0.25, 0.5, 0.75, 1.0)


def test_r0_is_the_colour_output_of_every_pixel():
    lanes = [{V0: (k / 4, 0, 0, 1)} for k in range(4)]
    result = ps1x("ps_1_1\nmov r0, v0", lanes)
    assert [r0(result, k)[0] for k in range(4)] == [0.0, 0.25, 0.5, 0.75]
    assert all(set(o) == {(8, 0)} for o in result.outputs)
    assert result.killed == (False,) * 4
    assert run("ps_1_1\nmov r1, v0", (1, 1, 1, 1)) == (0.0,) * 4    # r0 unwritten


def test_unwritten_texture_registers_of_ps_1_1_read_zero():
    assert run("ps_1_1\nmov r0, t2") == (0.0,) * 4


def test_refusals():
    with pytest.raises(InvalidCallError, match="4 values"):
        StageInputs(bump_env_mat=(1, 2))
    p = program("ps_1_1\ntex t0\nmov r0, t0")
    with pytest.raises(InvalidCallError, match="StageInputs"):
        run_ps1x(p, [{}] * 4, ShaderConstants(), Sampler(), stages=[(1, 0, 0, 1)])
    with pytest.raises(InvalidCallError, match="needs a sampler callback"):
        run_ps1x(p, [{}] * 4, ShaderConstants(), None)
    with pytest.raises(InvalidCallError, match="not a ps_1_x program"):
        run_ps1x(program("ps_2_0\nmov oC0, c0"), [{}] * 4, ShaderConstants(), None)


def test_stage_inputs_from_the_stored_texture_stage_states():
    import numpy as np

    def dword(x):
        return int(np.array([x], np.float32).view(np.uint32)[0])

    row = [0] * 33
    row[7], row[8], row[9], row[10] = dword(0.5), dword(-0.25), dword(2.0), dword(-1.0)
    row[22], row[23], row[24] = dword(0.75), dword(0.125), 0x103
    st = StageInputs.from_states(row)
    assert tuple(map(float, st.bump_env_mat)) == (0.5, -0.25, 2.0, -1.0)
    assert (float(st.bump_env_lscale), float(st.bump_env_loffset)) == (0.75, 0.125)
    assert st.texture_transform_flags == 0x103
    assert StageInputs.from_states([0] * 33) == StageInputs()
