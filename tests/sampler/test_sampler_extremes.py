"""Extreme inputs have the results contract §12 defines, with no NaN leaking, on both devices."""

import numpy as np
import pytest

from sampler_helpers import F, both, image2d, red, states

WRAP, MIRROR, CLAMP, BORDER, MIRRORONCE = 1, 2, 3, 4, 5
ALL_FILTERS = [dict(MAGFILTER=m, MINFILTER=n, MIPFILTER=p)
               for m in (1, 2, 3) for n in (1, 2, 3) for p in (0, 1, 2)]
CODED = red(np.arange(16).reshape(4, 4) / 16.0)


def chain():
    return image2d(*[red(np.full((8 >> k, 8 >> k), k / 8.0)) for k in range(4)])


@pytest.mark.parametrize("u, mode, texel", [
    # u·4 = 4000001.25 (exact in float32) → index 4000001; −4000001.25 → −4000002.
    (1000000.3125, WRAP, 1), (1000000.3125, MIRROR, 1),
    (-1000000.3125, WRAP, 2), (-1000000.3125, MIRROR, 1),
    (1000000.3125, CLAMP, 3), (-1000000.3125, MIRRORONCE, 3),
])
def test_huge_coordinates_wrap_and_mirror_exactly(u, mode, texel):
    out = both(image2d(CODED), states(ADDRESSU=mode), [(u, 0.1)])
    assert out[0, 0] == F(texel / 16)


def test_huge_coordinates_bilinear():
    # u·4 − 0.5 = 3999999.75 → i0 = 3999999 ≡ 3, i1 ≡ 0 (WRAP), weight 3/4.
    out = both(image2d(CODED), states(MAGFILTER=2, ADDRESSV=CLAMP), [(1000000.0625, 0.0)])
    a, b = F(3 / 16), F(0)
    assert out[0, 0] == a + F(0.75) * (b - a)


@pytest.mark.parametrize("mode, expect", [(WRAP, 0), (MIRROR, 0), (CLAMP, 3), (MIRRORONCE, 3)])
def test_infinite_coordinates_clamp_to_2_pow_40_texels(mode, expect):
    # +inf → x = 2^40 → index 2^40 ≡ 0 mod 4 and mod 8; −inf → −2^40 (WRAP 0, MIRROR 0 … 3)
    out = both(image2d(CODED), states(ADDRESSU=mode), [(np.inf, 0.1)])
    assert out[0, 0] == F(expect / 16)


def test_infinite_coordinate_under_border_reads_the_border():
    out = both(image2d(CODED), states(ADDRESSU=BORDER, BORDERCOLOR=0xFF00FF00),
               [(np.inf, 0.1), (-np.inf, 0.1)])
    assert out.tolist() == [[0.0, 1.0, 0.0, 1.0]] * 2


@pytest.mark.parametrize("filters", ALL_FILTERS)
def test_nan_coordinates_read_texel_zero(filters):
    ss = states(ADDRESSU=BORDER, ADDRESSV=BORDER, BORDERCOLOR=0xFFFFFFFF, **filters)
    out = both(image2d(CODED), ss, [(np.nan, np.nan)], ddx=(0.1, 0), ddy=(0, 0.1))
    assert out[0].tolist() == [0.0, 0.0, 0.0, 1.0]


@pytest.mark.parametrize("filters", ALL_FILTERS)
@pytest.mark.parametrize("d", [0.0, np.inf, -np.inf, np.nan, 1e-30, 1e30])
def test_extreme_derivatives_give_finite_texels(filters, d):
    out = both(chain(), states(MAXANISOTROPY=16, **filters), [(0.3, 0.7)] * 2,
               ddx=[(d, 0), (d, d)], ddy=[(0, d), (0, 0)])
    assert np.isfinite(out).all()
    assert set(out[:, 0].tolist()) <= {k / 8 for k in range(4)} | set(
        float(F(a / 8) + F(f / 256) * (F(b / 8) - F(a / 8)))
        for a in range(3) for b in (a + 1,) for f in range(256))


@pytest.mark.parametrize("d, level", [(0.0, 0), (np.inf, 3), (np.nan, 0), (1e-30, 0), (1e30, 3)])
def test_extreme_derivatives_pick_the_defined_level(d, level):
    out = both(chain(), states(MIPFILTER=1), [(0.3, 0.7)], ddx=(d, 0), ddy=(0, 0))
    assert out[0, 0] == F(level / 8)


@pytest.mark.parametrize("bias, rho, level", [(16.0, 0.0, 0), (16.0, 1.0, 3), (-16.0, 8.0, 0),
                                              (-16.0, np.inf, 3), (1e30, 1.0, 3),
                                              (float("nan"), 2.0, 1)])
def test_lod_bias_extremes(bias, rho, level):
    out = both(chain(), states(MIPFILTER=2, MIPMAPLODBIAS=bias), [(0.3, 0.7)],
               ddx=(rho / 8, 0), ddy=(0, 0))
    assert out[0, 0] == F(level / 8)


def test_one_by_one_texture_every_mode_and_filter():
    img = image2d(red([[0.75]]))
    for mode in (WRAP, MIRROR, CLAMP, MIRRORONCE):
        for f in ALL_FILTERS:
            out = both(img, states(ADDRESSU=mode, ADDRESSV=mode, **f),
                       [(-7.3, 0.2), (0.5, 0.5), (123.9, -55.5)], ddx=(3.0, 0), ddy=(0, 0.1))
            assert out[:, 0].tolist() == [0.75] * 3


def test_4096_wide_texture_keeps_eight_fractional_bits():
    row = (np.arange(4096) % 256 / 255.0).astype(np.float32)
    img = image2d(red(np.stack([row, row])))
    ss = states(MAGFILTER=2, MINFILTER=2, ADDRESSU=CLAMP, ADDRESSV=CLAMP)
    u = [F(2048.5) / F(4096), F(2048.75) / F(4096), F(4095.5) / F(4096), F(0.5) / F(4096)]
    out = both(img, ss, [(x, 0.5) for x in u])
    t = lambda i: F(row[i])
    assert out[:, 0].tolist() == [t(2048), t(2048) + F(0.25) * (t(2049) - t(2048)), t(4095), t(0)]
    pts = both(img, states(ADDRESSU=CLAMP), [(F(4095.99) / F(4096), 0.5), (F(1) / F(8192), 0.5)])
    assert pts[:, 0].tolist() == [t(4095), t(0)]


def test_float_texels_with_infinity_follow_ieee_in_the_blend():
    img = image2d(red([[np.inf, np.inf], [np.inf, 1.0]]))
    out = both(img, states(MAGFILTER=2), [(0.5, 0.5), (0.25, 0.25)])
    # equal texels blend to themselves (inf); inf next to 1 gives inf − inf = NaN.
    assert np.isnan(out[0, 0]) and out[1, 0] == np.inf
