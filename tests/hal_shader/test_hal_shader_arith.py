"""HAL's translated instructions against hand-computed values and float64 formulas (§16)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hs_helpers import PS_HEAD, F, bits, hal_o, hal_vs, program
from pyd3d9.hal.shader_translate import translate
from pyd3d9.shader import ShaderConstants

NAN, INF = float("nan"), float("inf")


def one(body, v0=(0, 0, 0, 0), v1=(0, 0, 0, 0), v2=(0, 0, 0, 0), **kw):
    """o1 of a vs_3_0 body on one vertex."""
    return hal_o(hal_vs(body, inputs={0: v0, 1: v1, 2: v2}, **kw))


def same(a, b):
    return list(bits(np.array(a, F))) == list(bits(np.array(b, F)))


def test_add_mul_mad_round_each_step_in_float32():
    # 16777216 + 1 is not representable: a fused or float64 mad would give 16777217.
    assert one("mad o1, v0, v1, v2", (4096, 1, 3, 0.1), (4096, 1, 3, 0.2), (1, 0, 0, 0.3)) == \
        (16777216.0, 1.0, 9.0, float(F(F(F(0.1) * F(0.2)) + F(0.3))))
    assert one("sub o1, v0, v1", (1, 2, 3, 4), (0.5, 0.5, 0.5, 0.5)) == (0.5, 1.5, 2.5, 3.5)


def test_dot_products_sum_left_to_right():
    big = 1e8
    # ((1e8·1 + 1·1) + (−1e8)·1) = 0 in float32 (1e8 + 1 rounds to 1e8), 1 in exact arithmetic.
    assert one("dp3 o1, v0, v1", (big, 1, -big, 5), (1, 1, 1, 1))[0] == 0.0
    assert one("dp4 o1, v0, v1", (1, 2, 3, 4), (5, 6, 7, 8)) == (70.0,) * 4


def one_ps(body, *inputs):
    """oC0 of a ps_3_0 body on one quad whose four pixels have the same inputs v0, v1 ..."""
    p = program(PS_HEAD + body)
    ins = {(1, k): np.full((1, 4, 4), v, F) for k, v in enumerate(inputs)}
    out, killed = translate(p).run_quads(ins, ShaderConstants(), 1)
    assert not killed.any() and (bits(out[(8, 0)]) == bits(out[(8, 0)][0, 0])).all()
    return tuple(float(x) for x in out[(8, 0)][0, 0])


def test_dp2add():
    assert one_ps("dp2add oC0, v0, v1, v2.x", (1, 2, 9, 9), (3, 4, 9, 9), (0.5, 7, 7, 7)) == \
        (11.5,) * 4


@pytest.mark.parametrize("x,expected", [(4.0, 0.25), (0.0, INF), (-0.0, INF), (INF, 0.0),
                                        (-2.0, -0.5), (3.0, float(F(1) / F(3)))])
def test_rcp(x, expected):
    assert same(one("rcp o1, v0.x", (x, 0, 0, 0)), (expected,) * 4)


@pytest.mark.parametrize("x", [4.0, -4.0, 2.0, 1e-40, 3e38, 0.0, -0.0, INF, NAN])
def test_rsq_is_float64_rounded_once(x):
    a = abs(float(F(x)))
    expected = INF if a == 0 else float(F(1.0 / math.sqrt(a))) if a != INF and a == a else \
        (0.0 if a == INF else NAN)
    assert same(one("rsq o1, v0.x", (x, 0, 0, 0)), (expected,) * 4)


@pytest.mark.parametrize("x", [3.0, -1.0, 0.3, 128.5, -150.0, NAN])
def test_exp_and_expp_are_exp2_in_float64(x):
    expected = float(F(2.0 ** x)) if x == x and x < 128 else (INF if x == x else NAN)
    r = one("exp o1.x, v0.x\nexpp o1.y, v0.x", (x, 0, 0, 0))
    assert same(r[:2], (expected, expected))


@pytest.mark.parametrize("x,expected", [(8.0, 3.0), (-8.0, 3.0), (0.0, -INF), (-0.0, -INF),
                                        (10.0, float(F(math.log2(10.0)))), (INF, INF)])
def test_log_of_the_absolute_value(x, expected):
    assert same(one("log o1.x, v0.x\nlogp o1.y, v0.x", (x, 0, 0, 0))[:2], (expected,) * 2)


@pytest.mark.parametrize("a,b,expected", [(-2.0, 3.0, 8.0), (NAN, 0.0, 1.0), (0.0, -1.0, INF),
                                          (2.0, 0.5, float(F(math.sqrt(2.0)))),
                                          (-0.0, 2.0, 0.0)])
def test_pow_of_the_absolute_value(a, b, expected):
    assert same(one("pow o1, v0.x, v1.x", (a, 0, 0, 0), (b, 0, 0, 0)), (expected,) * 4)


def test_min_max_nan_and_signed_zero_rules():
    r = one("min o1, v0, v1", (NAN, 1, -0.0, 0.0), (2, NAN, 0.0, -0.0))
    assert same(r, (2.0, NAN, 0.0, -0.0))          # a < b ? a : b: ties and NaN take b
    r = one("max o1, v0, v1", (NAN, 1, -0.0, 0.0), (2, NAN, 0.0, -0.0))
    assert same(r, (2.0, NAN, -0.0, 0.0))          # a >= b ? a : b: ties take a


def test_slt_sge_sgn_abs():
    assert one("slt o1, v0, v1", (1, 2, NAN, -0.0), (2, 1, 0, 0.0)) == (1.0, 0.0, 0.0, 0.0)
    assert one("sge o1, v0, v1", (1, 2, NAN, -0.0), (2, 1, 0, 0.0)) == (0.0, 1.0, 0.0, 1.0)
    assert same(one("sgn o1, v0", (-3, 0.0, NAN, 1e-45)), (-1.0, 0.0, 0.0, 1.0))
    assert same(one("sgn o1, -v0", (0.0, 0.0, 0.0, 0.0)), (0.0,) * 4)
    assert same(one("abs o1, v0", (-3, -0.0, -INF, 2)), (3.0, 0.0, INF, 2.0))


def test_frc_of_a_tiny_negative_is_one():
    assert one("frc o1, v0", (-1e-9, 2.75, -2.25, 5.0)) == (1.0, 0.75, 0.75, 0.0)


def test_cmp_zero_signs_and_nan():
    r = one_ps("cmp oC0, v0, v1, v2", (-0.0, 0.0, NAN, -1), (1, 1, 1, 1), (2, 2, 2, 2))
    assert r == (1.0, 1.0, 2.0, 2.0)


def test_lrp_formula():
    s, a, b = F(0.3), F(7.0), F(2.0)
    assert one("lrp o1, v0, v1, v2", (0.3,) * 4, (7,) * 4, (2,) * 4)[0] == \
        float(F(s * F(a - b)) + b)


def test_saturate_nan_to_zero_and_negative_zero_to_positive():
    assert same(one("mov_sat o1, v0", (NAN, -0.0, 2.0, 0.25)), (0.0, 0.0, 1.0, 0.25))


@pytest.mark.parametrize("x", [0.5, -3.0, 100.0, 1e10, NAN])
def test_sincos_is_float64_cos_and_sin(x):
    r = one("sincos o1.xy, v0.x", (x, 0, 0, 0))
    assert same(r[:2], (float(F(math.cos(x))) if x == x else NAN,
                        float(F(math.sin(x))) if x == x else NAN))


def test_crs_and_nrm():
    assert one("crs o1.xyz, v0, v1", (1, 0, 0, 0), (0, 1, 0, 0))[:3] == (0.0, 0.0, 1.0)
    r = one("nrm o1, v0", (3, 4, 0, 2))
    f = F(1.0 / math.sqrt(25.0))
    assert r == (float(F(3) * f), float(F(4) * f), 0.0, float(F(2) * f))
    assert all(x != x for x in one("nrm o1.xyz, v0", (0, 0, 0, 1))[:3])


@pytest.mark.parametrize("src,expected", [
    ((0.5, 0.25, 0, 2), (1.0, 0.5, float(F(0.25 ** 2)), 1.0)),
    ((-0.5, 0.25, 0, 2), (1.0, 0.0, 0.0, 1.0)),
    ((0.5, -0.25, 0, 2), (1.0, 0.5, 0.0, 1.0)),
    ((0.5, 0.5, 0, 200), (1.0, 0.5, float(F(0.5 ** float(F(127.9961)))), 1.0)),
])
def test_lit(src, expected):
    assert one("lit o1, v0", src) == expected


def test_dst():
    assert one("dst o1, v0, v1", (9, 2, 3, 9), (9, 5, 9, 7)) == (1.0, 10.0, 3.0, 7.0)


def test_matrix_forms_read_consecutive_registers():
    f = [(1, 2, 3, 4), (5, 6, 7, 8), (9, 10, 11, 12), (13, 14, 15, 16)]
    assert one("m4x4 o1, v0, c0", (1, 1, 1, 1), f=f) == (10.0, 26.0, 42.0, 58.0)
    assert one("m3x3 o1.xyz, v0, c0", (1, 1, 1, 1), f=f)[:3] == (6.0, 18.0, 30.0)
    assert one("m3x2 o1.xy, v0, c1", (1, 0, 1, 1), f=f)[:2] == (12.0, 20.0)
    assert one("m4x3 o1.xyz, v0, c0", (0, 0, 0, 1), f=f)[:3] == (4.0, 8.0, 12.0)
    assert one("m3x4 o1, v0, c0", (1, 0, 0, 9), f=f) == (1.0, 5.0, 9.0, 13.0)


def test_source_modifiers_and_swizzles():
    assert one("add o1, -v0.wzyx, v1_abs", (1, 2, 3, 4), (-1, -1, 1, -1)) == (-3.0, -2.0, -1.0,
                                                                              0.0)
    assert one("mov o1, -v0_abs", (1, -2, 0, 4)) == (-1.0, -2.0, -0.0, -4.0)


def test_write_mask_keeps_other_components():
    assert one("mov o1, v0\nmov o1.yw, v1", (1, 2, 3, 4), (5, 6, 7, 8)) == (1.0, 6.0, 3.0, 8.0)


def test_def_overrides_the_application_constant():
    assert one("def c3, 1, 2, 3, 4\nmov o1, c3", f=[(9, 9, 9, 9)] * 8) == (1.0, 2.0, 3.0, 4.0)
    assert one("mov o1, c200") == (0.0,) * 4            # beyond the application's array
