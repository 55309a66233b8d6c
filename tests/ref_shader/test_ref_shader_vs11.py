"""REF runs vs_1_1: mov to a0 floors, expp's four-part form, relative constants, registers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rs_helpers import F, bits, vs

NAN, INF = float("nan"), float("inf")


def run11(body, v0=(0, 0, 0, 0), f=()):
    """Run a vs_1_1 `body` with v0 and return every output as tuples of Python floats."""
    out = vs(body, inputs={0: v0}, f=f, version="vs_1_1")
    return {k: tuple(float(x) for x in v) for k, v in out.items()}


def oD0(body, v0=(0, 0, 0, 0), f=()):
    return run11(body, v0, f)[(5, 0)]


CONSTS = [(k, 10 + k, 0, 0) for k in range(8)]


@pytest.mark.parametrize("x,register", [
    (1.5, 1), (1.999, 1), (2.0, 2), (-0.5, -1), (-1.5, -2), (0.0, 0), (-0.0, 0),
    (3.25, 3), (-2.0, -2),
])
def test_mov_to_a0_floors(x, register):
    # c[a0.x + 3] with c_k = (k, ...): the register read tells a0.x.
    r = oD0("mov a0.x, v0.x\nmov oD0, c[a0.x + 3]", (x, 0, 0, 0), f=CONSTS)
    assert r == (3 + register, 13 + register, 0, 0)


def test_mov_to_a0_reads_its_swizzled_source_and_vs2_mova_still_rounds():
    assert oD0("mov a0.x, v0.y\nmov oD0, c[a0.x]", (0, 2.5, 0, 0), f=CONSTS)[0] == 2.0
    out = vs("mova a0.x, v0.x\nmov oD0, c[a0.x]", inputs={0: (1.5, 0, 0, 0)}, f=CONSTS,
             version="vs_2_0")
    assert float(out[(5, 0)][0]) == 2.0          # vs_2_0's mova: round half up


@pytest.mark.parametrize("x", [NAN, INF, -INF, 3e9, -3e9])
def test_a0_from_nan_inf_or_huge_values_reads_zero(x):
    assert oD0("mov a0.x, v0.x\nmov oD0, c[a0.x + 1]", (x, 0, 0, 0), f=CONSTS) == (0,) * 4


def test_relative_reads_outside_the_constant_file_read_zero():
    f = [(0, 0, 0, 0)] * 255 + [(7, 7, 7, 7)]
    assert oD0("mov a0.x, v0.x\nmov oD0, c[a0.x + 250]", (5, 0, 0, 0), f=f) == (7,) * 4
    assert oD0("mov a0.x, v0.x\nmov oD0, c[a0.x + 250]", (6, 0, 0, 0), f=f) == (0,) * 4
    assert oD0("mov a0.x, v0.x\nmov oD0, c[a0.x + 2]", (-3, 0, 0, 0), f=CONSTS) == (0,) * 4


def test_a0_starts_at_zero():
    assert oD0("mov oD0, c[a0.x + 2]", f=CONSTS) == (2, 12, 0, 0)


@pytest.mark.parametrize("v,expected", [
    (2.5, (4.0, 0.5, float(F(2 ** 2.5)), 1.0)),
    (-1.25, (0.25, 0.75, float(F(2 ** -1.25)), 1.0)),
    (3.0, (8.0, 0.0, 8.0, 1.0)),
    (-0.0, (1.0, 0.0, 1.0, 1.0)),
    (200.0, (INF, 0.0, INF, 1.0)),
])
def test_expp_has_the_vs_1_1_four_part_result(v, expected):
    assert oD0("expp oD0, v0.z", (9, 9, v, 9)) == expected


def test_expp_tiny_negative_fraction_rounds_to_one_and_nan_propagates():
    tiny = -2.0 ** -30                    # floor = -1; tiny - (-1) rounds to 1.0 in float32
    assert oD0("expp oD0, v0.x", (tiny, 0, 0, 0)) == (0.5, 1.0, float(F(2 ** tiny)), 1.0)
    r = oD0("expp oD0, v0.x", (NAN, 0, 0, 0))
    assert [math.isnan(x) for x in r] == [True, True, True, False] and r[3] == 1.0
    r = oD0("expp oD0, v0.x", (-INF, 0, 0, 0))
    assert r[0] == 0.0 and math.isnan(r[1]) and r[2] == 0.0 and r[3] == 1.0


def test_expp_honours_the_write_mask():
    assert oD0("mov oD0, c0\nexpp oD0.yz, v0.x", (1.5, 0, 0, 0), f=[(7, 7, 7, 7)]) == \
        (7.0, 0.5, float(F(2 ** 1.5)), 7.0)


def test_exp_log_logp_replicate_as_in_later_versions():
    assert oD0("exp oD0, v0.x", (0.5, 0, 0, 0)) == (float(F(math.sqrt(2))),) * 4
    assert oD0("log oD0, v0.x", (-8, 0, 0, 0)) == (3.0,) * 4
    assert oD0("logp oD0, v0.w", (0, 0, 0, 10)) == (float(F(math.log2(10))),) * 4
    assert oD0("logp oD0, v0.x", (0, 0, 0, 0)) == (-INF,) * 4


def test_lit_dst_frc_and_matrices():
    assert oD0("lit oD0, v0", (0.5, 0.25, 0, 2)) == (1.0, 0.5, 0.0625, 1.0)
    assert oD0("lit oD0, v0", (-0.5, 0.25, 0, 2)) == (1.0, 0.0, 0.0, 1.0)
    assert oD0("dst oD0, v0, c0", (9, 2, 3, 9), f=[(9, 5, 9, 7)]) == (1.0, 10.0, 3.0, 7.0)
    assert oD0("frc oD0.xy, v0", (2.75, -0.25, 0, 0)) == (0.75, 0.75, 0.0, 0.0)
    assert oD0("frc oD0.xy, v0", (-2.0 ** -30, 1, 0, 0))[:2] == (1.0, 0.0)
    rows = [(1, 2, 3, 4), (0, 1, 0, 0), (0, 0, 2, 0), (1, 1, 1, 1)]
    assert oD0("m4x4 oD0, v0, c0", (1, 1, 1, 1), f=rows) == (10.0, 1.0, 2.0, 4.0)
    assert oD0("m3x2 oD0, v0, c0", (1, 1, 1, 9), f=rows) == (6.0, 1.0, 0.0, 0.0)


def test_arithmetic_shared_with_later_versions():
    assert oD0("mad oD0, v0, c0, c1", (1, 2, 3, 4), f=[(2, 2, 2, 2), (1, -1, 0, 0.5)]) == \
        (3.0, 3.0, 6.0, 8.5)
    assert oD0("sge oD0, v0, c0", (1, 2, NAN, -0.0), f=[(1, 3, 0, 0)]) == (1.0, 0.0, 0.0, 1.0)
    assert oD0("slt oD0, v0, c0", (1, 2, NAN, -1), f=[(1, 3, 0, 0)]) == (0.0, 1.0, 0.0, 1.0)
    assert oD0("rcp oD0, v0.x", (0, 0, 0, 0)) == (INF,) * 4
    assert oD0("rsq oD0, v0.y", (0, 4, 0, 0)) == (0.5,) * 4
    assert oD0("min oD0, v0, c0\n", (1, -2, 3, 0), f=[(0, 0, 5, 0)]) == (0.0, -2.0, 3.0, 0.0)


def test_all_registers_of_the_vs_1_1_files():
    body = ("mov r11, v15\nadd r0, r11, c255\nmov oPos, r0\nmov oD1, v15\nmov oT7, r0\n"
            "mov oFog, v15.x\nmov oPts, v15.y")
    out = vs("dcl_texcoord7 v15\n" + body, inputs={15: (1, 2, 3, 4)},
             f=[(0, 0, 0, 0)] * 255 + [(10, 10, 10, 10)], version="vs_1_1")
    assert bits(out[(4, 0)]) == bits((11, 12, 13, 14))
    assert tuple(float(x) for x in out[(5, 1)]) == (1, 2, 3, 4)
    assert tuple(float(x) for x in out[(6, 7)]) == (11, 12, 13, 14)
    assert float(out[(4, 1)][0]) == 1.0 and float(out[(4, 2)][0]) == 2.0
    assert sorted(out) == [(4, 0), (4, 1), (4, 2), (5, 1), (6, 7)]


def test_outputs_start_at_zero_and_unwritten_components_stay_zero():
    out = vs("mov oD0.xz, v0", inputs={0: (1, 2, 3, 4)}, version="vs_1_1")
    assert tuple(float(x) for x in out[(5, 0)]) == (1.0, 0.0, 3.0, 0.0)
    assert np.float32(out[(5, 0)][1]) == 0
