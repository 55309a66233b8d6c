"""REF shader arithmetic: each instruction's float32 result against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pyd3d9.ref.shader_ops import source_modifier
from rs_helpers import F, bits, o, quad, vs

INF, NAN = float("inf"), float("nan")


def run1(body, v0=(0, 0, 0, 0), v1=(0, 0, 0, 0), v2=(0, 0, 0, 0), f=()):
    """Run `body` with v0..v2 and return o1 (the shader's result register)."""
    return o(vs(body, inputs={0: v0, 1: v1, 2: v2}, f=f), 1)


def ps1(body, v0=(0, 0, 0, 0), v1=(0, 0, 0, 0), v2=(0, 0, 0, 0)):
    """Run a ps_3_0 `body` on a quad of equal pixels and return pixel 0's oC0."""
    r = quad(body, [{0: v0, 1: v1, 2: v2}] * 4)
    return tuple(float(x) for x in r.outputs[0][(8, 0)])


@pytest.mark.parametrize("op,expected", [
    ("add", (5.0, -1.0, 0.5, 3.0)),
    ("sub", (-3.0, 5.0, -0.5, -1.0)),
    ("mul", (4.0, -6.0, 0.0, 2.0)),
    ("min", (1.0, -3.0, 0.0, 1.0)),
    ("max", (4.0, 2.0, 0.5, 2.0)),
    ("slt", (1.0, 0.0, 1.0, 1.0)),
    ("sge", (0.0, 1.0, 0.0, 0.0)),
])
def test_componentwise_two_source_instructions(op, expected):
    assert run1(f"{op} o1, v0, v1", (1, 2, 0, 1), (4, -3, 0.5, 2)) == expected


def test_mad_rounds_the_product_before_the_add():
    a = 1 + 2.0 ** -12                      # a*a = 1 + 2^-11 + 2^-24: a tie, rounds to even
    r = run1("mad o1, v0, v0, v1", (a, a, 3, 0), (-1, -1, 1, 0))
    assert r == (2.0 ** -11, 2.0 ** -11, 10.0, 0.0)   # fused would give 2^-11 + 2^-24


def test_lrp_is_src0_times_difference_plus_src2():
    assert run1("lrp o1, v0, v1, v2", (0.25, 1, 0, 0.5), (4, 8, 3, 1), (0, 2, 7, 3)) == \
        (1.0, 8.0, 7.0, 2.0)


def test_dot_products_sum_left_to_right_in_float32():
    big = 2.0 ** 24
    # ((2^24 * 1 + 1 * 1) + 1 * 1): each add of 1 to 2^24 rounds back to 2^24.
    assert run1("dp3 o1, v0, v1", (big, 1, 1, 5), (1, 1, 1, 5)) == (big,) * 4
    assert run1("dp4 o1, v0, v1", (1, 2, 3, 4), (5, 6, 7, 8)) == (70.0,) * 4
    assert ps1("dp2add oC0, v0, v1, v2.z", (1, 2, 9, 9), (3, 4, 9, 9), (0, 0, 0.5, 0)) == \
        (11.5,) * 4


@pytest.mark.parametrize("op,x,expected", [
    ("rcp", 0.0, INF), ("rcp", -0.0, INF), ("rcp", 4.0, 0.25), ("rcp", INF, 0.0),
    ("rcp", 3.0, float(F(1) / F(3))),
    ("rsq", 4.0, 0.5), ("rsq", -4.0, 0.5), ("rsq", 0.0, INF), ("rsq", -0.0, INF),
    ("rsq", INF, 0.0), ("rsq", 2.0, float(F(1 / math.sqrt(2.0)))),
    ("exp", 3.0, 8.0), ("exp", -1.0, 0.5), ("exp", -INF, 0.0), ("exp", 200.0, INF),
    ("exp", 0.5, float(F(math.sqrt(2.0)))),
    ("expp", 3.0, 8.0),
    ("log", 8.0, 3.0), ("log", -8.0, 3.0), ("log", 0.0, -INF), ("log", -0.0, -INF),
    ("log", INF, INF), ("log", 10.0, float(F(math.log2(10.0)))),
    ("logp", 0.25, -2.0),
])
def test_scalar_instructions_replicate_their_result(op, x, expected):
    assert run1(f"{op} o1, v0.y", (7, x, 7, 7)) == (expected,) * 4


def test_scalar_instructions_with_nan_give_nan():
    for op in ("rcp", "rsq", "exp", "log"):
        r = run1(f"{op} o1, v0.x", (NAN, 0, 0, 0))
        assert all(math.isnan(x) for x in r), op


@pytest.mark.parametrize("x,y,expected", [
    (0.0, 0.0, 1.0), (2.0, 10.0, 1024.0), (-2.0, 3.0, 8.0), (0.0, -1.0, INF),
    (4.0, 0.5, 2.0), (NAN, 0.0, 1.0), (3.0, 1 / 3, float(F(3.0 ** float(F(1 / 3))))),
])
def test_pow_is_abs_base_to_the_exponent(x, y, expected):
    assert run1("pow o1, v0.x, v1.x", (x, 0, 0, 0), (y, 0, 0, 0)) == (expected,) * 4


def test_min_max_follow_their_comparison_with_nan():
    r = vs("min o1, v0, v1\nmax o2, v0, v1", inputs={0: (NAN, 1, 0.0, -0.0),
                                                     1: (1, NAN, -0.0, 0.0)})
    mn, mx = o(r, 1), o(r, 2)
    assert mn[0] == 1.0 and math.isnan(mn[1])            # a < b ? a : b
    assert mx[0] == 1.0 and math.isnan(mx[1])            # a >= b ? a : b
    assert bits(mn[2:]) == (0x80000000, 0x00000000)      # ties take the second source
    assert bits(mx[2:]) == (0x00000000, 0x80000000)      # ties take the first source


def test_sgn_abs_frc():
    assert run1("sgn o1, v0", (-3, 0, 2, NAN)) == (-1.0, 0.0, 1.0, 0.0)
    assert run1("abs o1, v0", (-3, 0, 2, -INF)) == (3.0, 0.0, 2.0, INF)
    assert run1("frc o1, v0", (1.5, -0.25, -3, 2.75)) == (0.5, 0.75, 0.0, 0.75)


def test_frc_of_a_tiny_negative_rounds_to_one():
    assert run1("frc o1, v0.x", (-2.0 ** -30, 0, 0, 0)) == (1.0,) * 4


def test_cmp_takes_src1_where_src0_is_not_negative():
    r = ps1("cmp oC0, v0, v1, v2", (0.0, -0.0, -1, NAN), (1, 2, 3, 4), (5, 6, 7, 8))
    assert r == (1.0, 2.0, 7.0, 8.0)


def test_crs_nrm():
    assert run1("crs o1.xyz, v0, v1", (1, 0, 0, 9), (0, 1, 0, 9)) == (0.0, 0.0, 1.0, 0.0)
    assert run1("crs o1.xyz, v0, v1", (1, 2, 3, 0), (4, 5, 6, 0)) == (-3.0, 6.0, -3.0, 0.0)
    f = F(1 / math.sqrt(25.0))
    assert run1("nrm o1, v0", (3, 0, 4, 2)) == (float(F(3) * f), 0.0, float(F(4) * f),
                                                  float(F(2) * f))
    zero = run1("nrm o1, v0", (0, 0, 0, 1))
    assert all(math.isnan(x) for x in zero[:3]) and zero[3] == INF


def test_sincos_writes_cos_to_x_and_sin_to_y():
    assert run1("sincos o1.xy, v0.x", (1, 0, 0, 0)) == (float(F(math.cos(1.0))),
                                                          float(F(math.sin(1.0))), 0.0, 0.0)
    assert run1("sincos o1.y, v0.z", (0, 0, -2, 0)) == (0.0, float(F(math.sin(-2.0))), 0.0,
                                                          0.0)


def test_sincos_of_vs_2_0_ignores_its_constant_operands():
    r = vs("def c0, -1.5500992e-006, -2.1701389e-005, 0.0026041667, 0.00026041668\n"
           "def c1, -0.020833334, -0.125, 1, 0.5\nmov r0, v0\n"
           "sincos r1.xy, r0.x, c0, c1\nmov oT0, r1", inputs={0: (0.5, 0, 0, 0)},
           version="vs_2_0")
    assert tuple(float(x) for x in r[(6, 0)]) == (float(F(math.cos(0.5))),
                                                  float(F(math.sin(0.5))), 0.0, 0.0)


def test_matrix_instructions_use_consecutive_registers():
    rows = [(1, 2, 3, 4), (5, 6, 7, 8), (9, 10, 11, 12), (13, 14, 15, 16)]
    v = (1, 0, -1, 2)
    dp = [float(sum(a * b for a, b in zip(v, r))) for r in rows]
    dp3 = [float(sum(a * b for a, b in zip(v[:3], r[:3]))) for r in rows]
    assert run1("m4x4 o1, v0, c2", v, f=[(0,) * 4] * 2 + rows) == tuple(dp)
    assert run1("m4x3 o1.xyz, v0, c2", v, f=[(0,) * 4] * 2 + rows) == tuple(dp[:3]) + (0.0,)
    assert run1("m3x4 o1, v0, c2", v, f=[(0,) * 4] * 2 + rows) == tuple(dp3)
    assert run1("m3x3 o1.xyz, v0, c2", v, f=[(0,) * 4] * 2 + rows) == tuple(dp3[:3]) + (0.0,)
    assert run1("m3x2 o1.xy, v0, c2", v, f=[(0,) * 4] * 2 + rows) == tuple(dp3[:2]) + (0.0,
                                                                                        0.0)


def test_lit():
    assert run1("lit o1, v0", (0.5, 0.25, 9, 2)) == (1.0, 0.5, 0.0625, 1.0)
    assert run1("lit o1, v0", (0.0, 0.25, 9, 2)) == (1.0, 0.0, 0.0, 1.0)
    assert run1("lit o1, v0", (0.5, -0.25, 9, 2)) == (1.0, 0.5, 0.0, 1.0)
    clamped = float(F(np.power(0.5, np.float64(F(127.9961)))))
    assert run1("lit o1, v0", (1, 0.5, 0, 200)) == (1.0, 1.0, clamped, 1.0)
    low = float(F(2.0 ** -float(F(127.9961))))
    assert run1("lit o1, v0", (1, 2, 0, -200)) == (1.0, 1.0, low, 1.0)


def test_dst():
    assert run1("dst o1, v0, v1", (9, 2, 3, 9), (9, 5, 9, 7)) == (1.0, 10.0, 3.0, 7.0)


def test_swizzles_masks_and_negation():
    assert run1("mov o1, -v0.wzyx", (1, 2, 3, 4)) == (-4.0, -3.0, -2.0, -1.0)
    assert run1("mov o1.yw, v0.x", (5, 6, 7, 8)) == (0.0, 5.0, 0.0, 5.0)
    assert run1("mov o1, -v0_abs", (-1, 2, -0.0, -3)) == (-1.0, -2.0, -0.0, -3.0)
    assert run1("mov o1, v0_abs.yxxw", (-1, -2, 3, -3)) == (2.0, 1.0, 1.0, 3.0)


def test_sat_clamps_and_maps_nan_to_zero():
    r = run1("mov_sat o1, v0", (-2, 0.5, 7, NAN))
    assert r == (0.0, 0.5, 1.0, 0.0)
    assert bits(run1("mov_sat o1, v0", (-0.0, 0, 0, 0)))[0] == 0


@pytest.mark.parametrize("modifier,expected", [
    (2, (-0.5, 0.0, 0.5, 1.5)), (3, (0.5, -0.0, -0.5, -1.5)),
    (4, (-1.0, 0.0, 1.0, 3.0)), (5, (1.0, -0.0, -1.0, -3.0)),
    (6, (1.0, 0.5, 0.0, -1.0)), (7, (0.0, 1.0, 2.0, 4.0)), (8, (-0.0, -1.0, -2.0, -4.0)),
    (9, (0.0, 0.5, 1.0, 2.0)), (10, (0.0, 0.25, 1.0, 2.0)),
    (11, (0.0, 0.5, 1.0, 2.0)), (12, (-0.0, -0.5, -1.0, -2.0)),
])
def test_source_modifiers(modifier, expected):
    v = (F(0.0), F(0.5), F(1.0), F(2.0))
    r = tuple(float(x) for x in source_modifier(v, modifier))
    assert bits(r) == bits(expected)
