"""Exact single samples against hand-computed texel blends (contract §12), on REF and HAL."""

import numpy as np
import pytest

from sampler_helpers import F, both, image2d, red, states
from pyd3d9.texels import TexelImage

POINT, LINEAR, ANISO = 1, 2, 3
WRAP, MIRROR, CLAMP, BORDER, MIRRORONCE = 1, 2, 3, 4, 5

CODED = red(np.arange(16).reshape(4, 4) / 16.0)      # texel (x, y) holds (x + 4y)/16


def test_point_picks_floor_of_u_times_n():
    img = image2d(CODED)
    coords = [((x + 0.5) / 4, (y + 0.5) / 4) for y in range(4) for x in range(4)]
    out = both(img, states(), coords)
    assert out[:, 0].tolist() == [i / 16 for i in range(16)]
    assert out[:, 3].tolist() == [1.0] * 16


def test_point_snaps_to_eight_fractional_bits():
    img = image2d(CODED)
    # u·4 = 0.999 snaps to 256/256 = 1: texel 1; u·4 = 0.998 snaps to 255.5 → 256 (half up);
    # u·4 = 0.9979 → 255.96 → 255 … : floor(x·256 + 0.5) >> 8.
    u = [F(0.999) / F(4), F(0.998046875) / F(4), F(0.996) / F(4)]
    out = both(img, states(), [(x, 0.1) for x in u])
    assert out[:, 0].tolist() == [1 / 16, 1 / 16, 0.0]


def test_bilinear_half_way_is_the_nested_lerp():
    img = image2d(red([[0.0, 1.0], [0.5, 0.25]]))
    out = both(img, states(MAGFILTER=LINEAR, MINFILTER=LINEAR), [(0.5, 0.5)])
    # x = y = 0.5: lerp(lerp(0, 1, .5), lerp(.5, .25, .5), .5) = lerp(.5, .375, .5) = .4375
    assert out[0].tolist() == [0.4375, 0.0, 0.0, 1.0]


def test_bilinear_weight_is_snapped_to_1_256():
    img = image2d(red([[0.0, 1.0], [0.0, 1.0]]))
    ss = states(MAGFILTER=LINEAR, MINFILTER=LINEAR, ADDRESSU=CLAMP, ADDRESSV=CLAMP)
    # u·2 − 0.5 = 0.3 → floor(76.8 + 0.5) = 77 → weight 77/256; 0.0019 → 0 (texel 0 exactly)
    us = [(F(0.8) / F(2)), (F(0.5019) / F(2))]
    xs = [F(u) * F(2) - F(0.5) for u in us]
    assert [np.floor(float(x) * 256 + 0.5) for x in xs] == [77.0, 0.0]
    out = both(img, ss, [(u, 0.25) for u in us])
    assert out[:, 0].tolist() == [77 / 256, 0.0]


def test_lerp_of_equal_texels_is_exact():
    c = F(0.1)
    img = image2d(red([[c, c], [c, c]]))
    out = both(img, states(MAGFILTER=LINEAR), [(0.3, 0.7), (0.9, 0.1)])
    assert out[:, 0].tolist() == [float(c)] * 2


# Addressing on N = 4 for texel indices −6 … 9 (spec §7), written out by hand.
INDICES = list(range(-6, 10))
EXPECTED = {
    WRAP:       [2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1],
    MIRROR:     [2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1],
    CLAMP:      [0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3],
    MIRRORONCE: [3, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3],
}


@pytest.mark.parametrize("mode", [WRAP, MIRROR, CLAMP, MIRRORONCE])
@pytest.mark.parametrize("axis", [0, 1])
def test_address_modes_per_axis(mode, axis):
    img = image2d(CODED)
    other = BORDER                               # the other axis stays inside: its mode is unused
    kw = {"ADDRESSU": mode, "ADDRESSV": other} if axis == 0 else {"ADDRESSU": other, "ADDRESSV": mode}
    coords = [((i + 0.5) / 4, 0.375) if axis == 0 else (0.375, (i + 0.5) / 4) for i in INDICES]
    out = both(img, states(**kw), coords)
    scale = 1 if axis == 0 else 4
    fixed = 4 if axis == 0 else 1                 # texel 1 on the other axis
    assert (out[:, 0] * 16).tolist() == [e * scale + fixed for e in EXPECTED[mode]]


def test_border_colour_outside_only():
    img = image2d(CODED)
    ss = states(ADDRESSU=BORDER, ADDRESSV=WRAP, BORDERCOLOR=0x80FF4000)
    out = both(img, ss, [(-0.1, 0.1), (1.0, 0.1), (0.9, 0.1), (0.1, 5.1)])
    border = [1.0, float(F(64) / F(255)), 0.0, float(F(128) / F(255))]
    assert out[0].tolist() == border and out[1].tolist() == border
    assert out[2].tolist() == [3 / 16, 0, 0, 1] and out[3].tolist() == [0, 0, 0, 1]


def test_bilinear_blends_the_border_colour_in():
    img = image2d(red([[1.0, 1.0], [1.0, 1.0]]))
    ss = states(ADDRESSU=BORDER, ADDRESSV=CLAMP, BORDERCOLOR=0x00000000, MAGFILTER=LINEAR)
    # u = 0: x = −0.5 → X = −128 → i0 = −1 (border, r 0), i1 = 0 (r 1), weight 1/2.
    out = both(img, ss, [(0.0, 0.5)])
    assert out[0].tolist() == [0.5, 0.0, 0.0, 0.5]


def test_volume_point_and_trilinear():
    vol = np.zeros((2, 2, 2, 4), dtype=np.float32)
    for z in range(2):
        for y in range(2):
            for x in range(2):
                vol[z, y, x] = (x + 2 * y + 4 * z) / 8, 0, 0, 1
    img = TexelImage("volume", ((vol,),), 0)
    pts = both(img, states(), [((x + 0.5) / 2, (y + 0.5) / 2, (z + 0.5) / 2)
                               for z in range(2) for y in range(2) for x in range(2)])
    assert (pts[:, 0] * 8).tolist() == list(range(8))
    lin = both(img, states(MAGFILTER=LINEAR), [(0.5, 0.5, 0.5), (0.5, 0.5, 0.75)])
    # centre: mean of 0 … 7 / 8 = 3.5/8; w·2 − 0.5 = 1 → the z = 1 plane's centre: (4+5+6+7)/4/8
    assert lin[:, 0].tolist() == [3.5 / 8, 5.5 / 8]


def test_volume_address_w_axis():
    vol = np.zeros((4, 1, 1, 4), dtype=np.float32)
    vol[:, 0, 0, 0] = [0.0, 0.25, 0.5, 0.75]
    img = TexelImage("volume", ((vol,),), 0)
    ws = [(i + 0.5) / 4 for i in INDICES]
    for mode, exp in EXPECTED.items():
        out = both(img, states(ADDRESSW=mode), [(0.5, 0.5, w) for w in ws])
        assert (out[:, 0] * 4).tolist() == exp


def test_anisotropic_four_taps_along_the_major_axis():
    row = np.array([[0, 0, 0.25, 0.5, 1, 0.75, 0, 0]], dtype=np.float32)
    img = image2d(red(row))
    ss = states(MAGFILTER=ANISO, MINFILTER=ANISO, MAXANISOTROPY=16, ADDRESSV=CLAMP)
    # lx = 0.5·8 = 4, ly = 1·1 = 1: n = 4, rho = 1 → L = 0; taps u + t·0.5, t = ±1/8, ±3/8,
    # at x = 2, 3, 4, 5 exactly: (0.25 + 0.5 + 1 + 0.75)/4.
    out = both(img, ss, [(0.5, 0.5)], ddx=(0.5, 0.0), ddy=(0.0, 1.0))
    assert out[0].tolist() == [0.625, 0.0, 0.0, 1.0]


def test_anisotropic_tap_count_is_ceil_of_ratio_capped_by_maxanisotropy():
    row = np.array([[0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 1]], dtype=np.float32) ** 2
    img = image2d(red(row))
    u = F(0.53)
    d = F(0.3125)                     # lx = 2.5, ly = 1 → ratio 2.5 → n = 3
    for cap, n in ((16, 3), (2, 2), (1, 1)):
        ss = states(MAGFILTER=ANISO, MINFILTER=ANISO, MAXANISOTROPY=cap, ADDRESSU=CLAMP)
        out = both(img, ss, [(u, 0.5)], ddx=(d, 0.0), ddy=(0.0, 1.0))
        acc = None
        for k in range(n):
            t = F(2 * k + 1 - n) / F(2 * n)
            x = (u + t * d) * F(8) - F(0.5)
            X = int(np.floor(float(x) * 256 + 0.5))
            i0, f = X >> 8, F(X & 255) / F(256)
            a, b = F(row[0, min(max(i0, 0), 7)]), F(row[0, min(max(i0 + 1, 0), 7)])
            s = a if (f == 0 or a == b) else a + f * (b - a)
            acc = s if acc is None else acc + s
        assert out[0, 0] == acc / F(n), (cap, n)


def test_isotropic_footprint_makes_anisotropic_linear():
    img = image2d(red([[0.0, 1.0], [0.5, 0.25]]))
    aniso = both(img, states(MAGFILTER=ANISO, MINFILTER=ANISO, MAXANISOTROPY=8), [(0.5, 0.5)],
                 ddx=(0.5, 0), ddy=(0, 0.5))
    assert aniso[0].tolist() == [0.4375, 0.0, 0.0, 1.0]
