"""REF output merger: alpha test, depth, stencil, occlusion counts, blending, write mask,
sRGB, render-target formats and Clear (spec §7; pipeline contract §8)."""

from fractions import Fraction

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, D16, D24S8, TL_DECL, TL_STRIDE, TRIANGLELIST, X8R8G8B8,
                         packet, pixels32, snapshot, surface, tl_vertices)
from pyd3d9.ref.device import RefDevice

RS = dict(ZENABLE=7, ZWRITEENABLE=14, ALPHATESTENABLE=15, SRCBLEND=19, DESTBLEND=20, CULLMODE=22,
          ZFUNC=23, ALPHAREF=24, ALPHAFUNC=25, ALPHABLENDENABLE=27, STENCILENABLE=52,
          STENCILFAIL=53, STENCILZFAIL=54, STENCILPASS=55, STENCILFUNC=56, STENCILREF=57,
          STENCILMASK=58, STENCILWRITEMASK=59, COLORWRITEENABLE=168, BLENDOP=171,
          TWOSIDEDSTENCILMODE=185, CCW_STENCILFAIL=186, CCW_STENCILZFAIL=187,
          CCW_STENCILPASS=188, CCW_STENCILFUNC=189, BLENDFACTOR=193, SRGBWRITEENABLE=194,
          SEPARATEALPHABLENDENABLE=206, SRCBLENDALPHA=207, DESTBLENDALPHA=208, BLENDOPALPHA=209)
NEVER, LESS, EQUAL, LESSEQUAL, GREATER, NOTEQUAL, GREATEREQUAL, ALWAYS = range(1, 9)
KEEP, ZERO, REPLACE, INCRSAT, DECRSAT, INVERT, INCR, DECR = range(1, 9)
SIZE = 8
DEV = RefDevice()


def rs(**kw):
    return {RS[k]: v for k, v in kw.items()}


def quad(colour, z=0.5, rhw=1.0, ccw=False):
    """A full-target quad (two clockwise triangles, or counter-clockwise with `ccw`)."""
    a, b, c, d = (0, 0, z, rhw, colour), (SIZE, 0, z, rhw, colour), (SIZE, SIZE, z, rhw, colour), (0, SIZE, z, rhw, colour)
    tris = [a, b, c, a, c, d] if not ccw else [a, c, b, a, d, c]
    return tl_vertices(tris)


def run(data, rt, state, ds=None, count=2):
    return DEV.draw(packet(data, TL_DECL, TL_STRIDE, TRIANGLELIST, count, rt, state, ds=ds))


def full(surf):
    return [(0, 0, surf.width, surf.height)]


def depth16(ds):
    return int(ds.bits[0, :2].view("<u2")[0])


def stencil8(ds, x=0, y=0):
    return int(ds.bits[y, 4 * x])


# ---- depth ---------------------------------------------------------------------------

@pytest.mark.parametrize("func, passing", [
    (NEVER, set()), (LESS, {0.25}), (EQUAL, {0.5}), (LESSEQUAL, {0.25, 0.5}),
    (GREATER, {0.75}), (NOTEQUAL, {0.25, 0.75}), (GREATEREQUAL, {0.5, 0.75}),
    (ALWAYS, {0.25, 0.5, 0.75}),
])
def test_every_zfunc(func, passing):
    for z in (0.25, 0.5, 0.75):
        rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
        DEV.clear(full(ds), 2, 0, 0.5, 0, (rt,), ds)
        n = run(quad(0xFFFFFFFF, z), rt, snapshot(SIZE, SIZE, rs(ZFUNC=func, ZWRITEENABLE=0)), ds)
        assert n == (64 if z in passing else 0)
        assert (pixels32(rt)[3, 3] == 0xFFFFFFFF) == (z in passing)
        assert depth16(ds) == 32768                    # no writes


def test_depth_write_and_quantization():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    run(quad(0xFFFFFFFF, 0.25), rt, snapshot(SIZE, SIZE), ds)
    assert depth16(ds) == 16384                        # trunc(0.25·65535 + 0.5)
    # D24S8: depth in bits 31-8, stencil kept.
    ds24 = surface(D24S8, SIZE, SIZE)
    DEV.clear(full(ds24), 6, 0, 1.0, 0x5A, (rt,), ds24)
    run(quad(0xFFFFFFFF, 0.5), rt, snapshot(SIZE, SIZE), ds24)
    word = int(ds24.bits[0, :4].view("<u4")[0])
    assert word == (0x800000 << 8) | 0x5A


def test_zenable_false_neither_tests_nor_writes():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 0.0, 0, (rt,), ds)
    n = run(quad(0xFFFFFFFF, 0.5), rt, snapshot(SIZE, SIZE, rs(ZENABLE=0)), ds)
    assert n == 64 and depth16(ds) == 0


def test_no_depth_surface_means_no_depth_test():
    rt = surface(A8R8G8B8, SIZE, SIZE)
    assert run(quad(0xFFFFFFFF, 0.5), rt, snapshot(SIZE, SIZE, rs(ZFUNC=NEVER))) == 64


def test_w_buffer_stores_w_over_zfar():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    proj = np.eye(4, dtype=np.float32)
    proj[2, 2], proj[3, 2] = 0.5, 2.0                  # zfar = 2 / (1 - 0.5) = 4
    state = snapshot(SIZE, SIZE, rs(ZENABLE=2), projection=proj)
    run(quad(0xFFFFFFFF, z=0.1, rhw=0.5), rt, state, ds)   # w = 2 → 0.5
    assert depth16(ds) == 32768
    # An identity projection has no finite zfar: zfar = 1, so w = 1/rhw is stored as is.
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    run(quad(0xFFFFFFFF, z=0.9, rhw=4.0), rt, snapshot(SIZE, SIZE, rs(ZENABLE=2)), ds)
    assert depth16(ds) == 16384


# ---- stencil -------------------------------------------------------------------------

@pytest.mark.parametrize("op, start, expected", [
    (KEEP, 5, 5), (ZERO, 5, 0), (REPLACE, 5, 0xA3), (INCRSAT, 5, 6), (INCRSAT, 255, 255),
    (DECRSAT, 5, 4), (DECRSAT, 0, 0), (INVERT, 5, 0xFA), (INCR, 255, 0), (DECR, 0, 255),
])
def test_every_stencil_op(op, start, expected):
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D24S8, SIZE, SIZE)
    DEV.clear(full(ds), 6, 0, 1.0, start, (rt,), ds)
    state = snapshot(SIZE, SIZE, rs(STENCILENABLE=1, STENCILPASS=op, STENCILREF=0x1A3))
    assert run(quad(0xFFFFFFFF), rt, state, ds) == 64
    assert stencil8(ds, 3, 3) == expected


def test_stencil_masks_and_write_mask():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D24S8, SIZE, SIZE)
    DEV.clear(full(ds), 6, 0, 1.0, 0x23, (rt,), ds)
    # (ref & mask) == (s & mask): 0x13 & 0x0F == 0x23 & 0x0F.
    state = snapshot(SIZE, SIZE, rs(STENCILENABLE=1, STENCILFUNC=EQUAL, STENCILREF=0x13,
                                    STENCILMASK=0x0F, STENCILPASS=REPLACE, STENCILWRITEMASK=0xF0))
    assert run(quad(0xFFFFFFFF), rt, state, ds) == 64
    assert stencil8(ds) == 0x13                         # (0x23 & ~0xF0) | (0x13 & 0xF0)
    state = snapshot(SIZE, SIZE, rs(STENCILENABLE=1, STENCILFUNC=EQUAL, STENCILREF=0x14,
                                    STENCILMASK=0x0F, STENCILFAIL=INCR))
    assert run(quad(0xFFFFFFFF), rt, state, ds) == 0
    assert stencil8(ds) == 0x14


def test_stencil_fail_and_zfail_ops_and_discard():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D24S8, SIZE, SIZE)
    DEV.clear(full(ds), 6, 0, 0.5, 7, (rt,), ds)
    base = dict(STENCILENABLE=1, STENCILFAIL=ZERO, STENCILZFAIL=INCR, STENCILPASS=INVERT)
    # Stencil fails: FAIL op, no colour, no depth write.
    n = run(quad(0xFFFFFFFF, 0.25), rt, snapshot(SIZE, SIZE, rs(STENCILFUNC=NEVER, **base)), ds)
    assert n == 0 and stencil8(ds) == 0 and pixels32(rt)[0, 0] == 0
    assert int(ds.bits[0, :4].view("<u4")[0]) >> 8 == 0x800000
    # Depth fails (0.75 > 0.5 with LESSEQUAL): ZFAIL op.
    n = run(quad(0xFFFFFFFF, 0.75), rt, snapshot(SIZE, SIZE, rs(**base)), ds)
    assert n == 0 and stencil8(ds) == 1 and pixels32(rt)[0, 0] == 0
    # Both pass: PASS op, colour and depth written.
    n = run(quad(0xFFFFFFFF, 0.25), rt, snapshot(SIZE, SIZE, rs(**base)), ds)
    assert n == 64 and stencil8(ds) == 0xFE and pixels32(rt)[0, 0] == 0xFFFFFFFF
    assert int(ds.bits[0, :4].view("<u4")[0]) >> 8 == 0x400000


@pytest.mark.parametrize("two_sided, expected_ccw", [(1, 9), (0, 6)])
def test_two_sided_stencil(two_sided, expected_ccw):
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D24S8, SIZE, SIZE)
    DEV.clear(full(ds), 6, 0, 1.0, 5, (rt,), ds)
    state = snapshot(SIZE, SIZE, rs(CULLMODE=1, STENCILENABLE=1, STENCILPASS=INCR,
                                    TWOSIDEDSTENCILMODE=two_sided, CCW_STENCILPASS=REPLACE,
                                    STENCILREF=9))
    run(quad(0xFFFFFFFF, ccw=True), rt, state, ds)
    assert stencil8(ds, 2, 2) == expected_ccw
    run(quad(0xFFFFFFFF), rt, state, ds)               # clockwise: always the normal ops
    assert stencil8(ds, 2, 2) == expected_ccw + 1


def test_small_stencil_formats_wrap_and_saturate():
    rt = surface(A8R8G8B8, SIZE, SIZE)
    d15s1 = surface(73, SIZE, SIZE)
    DEV.clear(full(d15s1), 6, 0, 1.0, 1, (rt,), d15s1)
    run(quad(0xFFFFFFFF), rt, snapshot(SIZE, SIZE, rs(STENCILENABLE=1, STENCILPASS=INCR)), d15s1)
    assert int(d15s1.bits[0, :2].view("<u2")[0]) & 1 == 0           # 1 + 1 wraps to 0
    d24x4s4 = surface(79, SIZE, SIZE)
    DEV.clear(full(d24x4s4), 6, 0, 1.0, 0xFF, (rt,), d24x4s4)
    assert d24x4s4.bits[0, 0] & 0xF == 0xF
    run(quad(0xFFFFFFFF), rt, snapshot(SIZE, SIZE, rs(STENCILENABLE=1, STENCILPASS=INCRSAT)), d24x4s4)
    assert d24x4s4.bits[0, 0] & 0xF == 0xF


def test_occlusion_count_counts_depth_survivors():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    assert run(quad(0xFFFFFFFF, 0.5), rt, snapshot(SIZE, SIZE), ds) == 64
    # The second quad covers 64 pixels, the first triangle of a third only the upper half.
    assert run(quad(0xFFFFFFFF, 0.75), rt, snapshot(SIZE, SIZE), ds) == 0
    assert run(quad(0xFFFFFFFF, 0.25), rt, snapshot(SIZE, SIZE), ds, count=1) == 36


# ---- alpha test ----------------------------------------------------------------------

@pytest.mark.parametrize("func, ref, passes", [
    (EQUAL, 0x80, True), (EQUAL, 0x180, True), (GREATER, 0x80, False), (GREATER, 0x7F, True),
    (LESS, 0x81, True), (NEVER, 0, False), (ALWAYS, 0, True),
])
def test_alpha_test(func, ref, passes):
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    state = snapshot(SIZE, SIZE, rs(ALPHATESTENABLE=1, ALPHAFUNC=func, ALPHAREF=ref))
    n = run(quad(0x80FFFFFF, 0.5), rt, state, ds)
    assert n == (64 if passes else 0)
    assert depth16(ds) == (32768 if passes else 65535)


# ---- blending ------------------------------------------------------------------------

SRC = 0x40FF8020          # A=0x40 R=0xFF G=0x80 B=0x20
DST = 0xC0204080          # A=0xC0 R=0x20 G=0x40 B=0x80
FACTOR = 0x80C04020       # BLENDFACTOR state


def channels(c):
    return [Fraction((c >> s) & 255, 255) for s in (16, 8, 0, 24)]     # r, g, b, a


def exact_factor(f, src, dst, k):
    rs_, gs, bs, as_ = src
    ad = dst[3]
    one = Fraction(1)
    table = {1: [0] * 4, 2: [one] * 4, 3: src, 4: [one - x for x in src], 5: [as_] * 4,
             6: [one - as_] * 4, 7: [ad] * 4, 8: [one - ad] * 4, 9: dst,
             10: [one - x for x in dst], 11: [min(as_, one - ad)] * 3 + [one], 14: k,
             15: [one - x for x in k]}
    return table[f]


def byte(x):
    x = min(max(x, 0), 1)
    return int(x * 255 + Fraction(1, 2))


def blend_pixel(state_rs, src=SRC, dst=DST, fmt=A8R8G8B8):
    rt = surface(fmt, SIZE, SIZE)
    DEV.clear(full(rt), 1, dst, 0, 0, (rt,), None)
    run(quad(src), rt, snapshot(SIZE, SIZE, {RS["ALPHABLENDENABLE"]: 1, RS["BLENDFACTOR"]: FACTOR,
                                             **state_rs}))
    return int(pixels32(rt)[2, 2])


def to_d3dcolor(rgba):
    r, g, b, a = (byte(x) for x in rgba)
    return (a << 24) | (r << 16) | (g << 8) | b


@pytest.mark.parametrize("sf", [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 14, 15])
@pytest.mark.parametrize("df", [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 14, 15])
def test_blend_factors_exact_bytes(sf, df):
    src, dst, k = channels(SRC), channels(DST), channels(FACTOR)
    fs, fd = exact_factor(sf, src, dst, k), exact_factor(df, src, dst, k)
    expected = to_d3dcolor([s * a + d * b for s, a, d, b in zip(src, fs, dst, fd)])
    assert blend_pixel(rs(SRCBLEND=sf, DESTBLEND=df)) == expected


@pytest.mark.parametrize("op", [1, 2, 3, 4, 5])
def test_blend_ops(op):
    src, dst = channels(SRC), channels(DST)
    fs, fd = [src[3]] * 4, [1 - src[3]] * 4             # SRCALPHA, INVSRCALPHA
    res = {1: lambda s, a, d, b: s * a + d * b, 2: lambda s, a, d, b: s * a - d * b,
           3: lambda s, a, d, b: d * b - s * a, 4: lambda s, a, d, b: min(s, d),
           5: lambda s, a, d, b: max(s, d)}[op]
    expected = to_d3dcolor([res(s, a, d, b) for s, a, d, b in zip(src, fs, dst, fd)])
    assert blend_pixel(rs(SRCBLEND=5, DESTBLEND=6, BLENDOP=op)) == expected


def test_bothsrcalpha_overrides_destblend():
    plain = blend_pixel(rs(SRCBLEND=5, DESTBLEND=6))
    assert blend_pixel(rs(SRCBLEND=12, DESTBLEND=2)) == plain
    inverse = blend_pixel(rs(SRCBLEND=6, DESTBLEND=5))
    assert blend_pixel(rs(SRCBLEND=13, DESTBLEND=1)) == inverse
    assert plain != inverse


def test_separate_alpha_blend():
    src, dst = channels(SRC), channels(DST)
    rgb = [s * src[3] + d * (1 - src[3]) for s, d in zip(src[:3], dst[:3])]
    alpha = dst[3] * dst[3] - src[3] * 0                # REVSUBTRACT: dst·DESTALPHA − src·ZERO
    expected = to_d3dcolor(rgb + [alpha])
    got = blend_pixel(rs(SRCBLEND=5, DESTBLEND=6, SEPARATEALPHABLENDENABLE=1, SRCBLENDALPHA=1,
                         DESTBLENDALPHA=7, BLENDOPALPHA=3))
    assert got == expected


def test_destalpha_reads_one_without_alpha_channel():
    # X8R8G8B8: DESTALPHA = 1, so ZERO·src + DESTALPHA·dst = dst, INVDESTALPHA·dst = 0.
    assert blend_pixel(rs(SRCBLEND=1, DESTBLEND=7), fmt=X8R8G8B8) == (DST | 0xFF000000)
    assert blend_pixel(rs(SRCBLEND=1, DESTBLEND=8), fmt=X8R8G8B8) == 0xFF000000


def test_float_target_blends_without_clamping():
    rt = surface(114, SIZE, SIZE)                          # R32F
    DEV.clear(full(rt), 1, 0xFFFFFFFF, 0, 0, (rt,), None)
    run(quad(0xFFFFFFFF), rt, snapshot(SIZE, SIZE, rs(ALPHABLENDENABLE=1, SRCBLEND=2, DESTBLEND=2)))
    assert float(rt.bits[1, 4:8].view("<f4")[0]) == 2.0


def test_colour_write_mask_keeps_other_channels():
    rt = surface(A8R8G8B8, SIZE, SIZE)
    DEV.clear(full(rt), 1, DST, 0, 0, (rt,), None)
    n = run(quad(SRC), rt, snapshot(SIZE, SIZE, rs(COLORWRITEENABLE=0x5)))    # R | B
    assert n == 64
    assert int(pixels32(rt)[0, 0]) == (DST & 0xFF00FF00) | (SRC & 0x00FF00FF)
    run(quad(SRC), rt, snapshot(SIZE, SIZE, rs(COLORWRITEENABLE=0)))
    assert int(pixels32(rt)[0, 0]) == (DST & 0xFF00FF00) | (SRC & 0x00FF00FF)


def test_srgb_write_converts_source_rgb():
    rt = surface(A8R8G8B8, SIZE, SIZE)
    run(quad(0x80800000 | 0x40 << 8), rt, snapshot(SIZE, SIZE, rs(SRGBWRITEENABLE=1)))
    # 128/255 → 1.055·c^(1/2.4) − 0.055 = 0.7372 → 188; 64/255 → 0.5371 → 137; 0 → 0; alpha 0x80.
    assert int(pixels32(rt)[0, 0]) == 0x80BC8900


# ---- render-target formats -----------------------------------------------------------

COLOUR = 0x7FFF4000       # A=127 R=255 G=64 B=0
G = np.float32(64) / np.float32(255)
A = np.float32(127) / np.float32(255)


def half_bytes(*vals):
    return np.array(vals, dtype=np.float32).astype("<f2").tobytes()


def float_bytes(*vals):
    return np.array(vals, dtype="<f4").tobytes()


@pytest.mark.parametrize("fmt, expected", [
    (21, bytes([0x00, 0x40, 0xFF, 0x7F])),                    # A8R8G8B8
    (22, bytes([0x00, 0x40, 0xFF, 0xFF])),                    # X8R8G8B8 (X written as ones)
    (23, (0xFA00).to_bytes(2, "little")),                     # R5G6B5: 31, 16, 0
    (24, (0xFD00).to_bytes(2, "little")),                     # X1R5G5B5: 1, 31, 8, 0
    (25, (0x7D00).to_bytes(2, "little")),                     # A1R5G5B5: 0, 31, 8, 0
    (26, (0x7F40).to_bytes(2, "little")),                     # A4R4G4B4: 7, 15, 4, 0
    (35, (0x7FF40400).to_bytes(4, "little")),                 # A2R10G10B10: 1, 1023, 257, 0
    (36, bytes([0xFF, 0xFF, 0x40, 0x40, 0, 0, 0x7F, 0x7F])),  # A16B16G16R16
    (111, half_bytes(1.0)),                                   # R16F
    (112, half_bytes(1.0, G)),                                # G16R16F
    (113, half_bytes(1.0, G, 0.0, A)),                        # A16B16G16R16F
    (114, float_bytes(1.0)),                                  # R32F
    (115, float_bytes(1.0, G)),                               # G32R32F
    (116, float_bytes(1.0, G, 0.0, A)),                       # A32B32G32R32F
])
def test_render_target_format_bytes(fmt, expected):
    rt = surface(fmt, SIZE, SIZE)
    assert run(quad(COLOUR), rt, snapshot(SIZE, SIZE)) == 64
    bpp = len(expected)
    assert rt.bits[5, 3 * bpp:4 * bpp].tobytes() == expected
    assert rt.bits[0, :bpp].tobytes() == expected


# ---- clear ---------------------------------------------------------------------------

def test_clear_rects_and_fields():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D24S8, SIZE, SIZE)
    DEV.clear([(1, 1, 3, 2), (6, 6, 8, 8)], 1, 0x11223344, 0, 0, (rt, None, None, None), ds)
    p = pixels32(rt)
    assert {(int(x), int(y)) for y, x in zip(*np.nonzero(p))} == {(1, 1), (2, 1), (6, 6), (7, 6), (6, 7), (7, 7)}
    assert p[1, 1] == 0x11223344
    DEV.clear(full(ds), 6, 0, 0.5, 0x1FF, (rt,), ds)
    assert int(ds.bits[0, :4].view("<u4")[0]) == (0x800000 << 8) | 0xFF
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)                   # Z only: stencil kept
    assert int(ds.bits[0, :4].view("<u4")[0]) == (0xFFFFFF << 8) | 0xFF
    DEV.clear(full(ds), 4, 0, 0.0, 3, (rt,), ds)                   # stencil only: depth kept
    assert int(ds.bits[7, 28:32].view("<u4")[0]) == (0xFFFFFF << 8) | 3
    r565 = surface(23, SIZE, SIZE)
    DEV.clear(full(r565), 1, 0xFFFF8000, 0, 0, (r565,), None)
    assert int(r565.bits[0, :2].view("<u2")[0]) == (31 << 11) | (32 << 5)


# ---- depth bias ----------------------------------------------------------------------

def test_depth_bias_constant_and_slope_scaled():
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    run(quad(0xFFFFFFFF, 0.25), rt, snapshot(SIZE, SIZE, {195: 0.25}), ds)      # DEPTHBIAS
    assert depth16(ds) == 32768
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    # z = 0 at x = 0 rising to 0.5 at x = 8: dz/dx = 1/16, so SLOPESCALEDEPTHBIAS 2 adds 1/8.
    tri = tl_vertices([(0, 0, 0.0, 1, 0xFFFFFFFF), (8, 0, 0.5, 1, 0xFFFFFFFF), (0, 8, 0.0, 1, 0xFFFFFFFF)])
    run(tri, rt, snapshot(SIZE, SIZE, {175: 2.0}), ds, count=1)
    assert depth16(ds) == 8192                          # trunc(0.125·65535 + 0.5)


def test_depth_bias_skips_lines_and_points_but_not_wireframe():
    for ptype, fill, expected in ((2, 3, 16384), (1, 3, 16384), (4, 2, 32768)):
        rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(D16, SIZE, SIZE)
        DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
        verts = [(0, 0, 0.25, 1, 0xFFFFFFFF), (6, 0, 0.25, 1, 0xFFFFFFFF), (0, 6, 0.25, 1, 0xFFFFFFFF)]
        state = snapshot(SIZE, SIZE, {195: 0.25, 8: fill, 22: 1})
        DEV.draw(packet(tl_vertices(verts), TL_DECL, TL_STRIDE, ptype, 1, rt, state, ds=ds))
        assert depth16(ds) == expected


# ---- depth formats -------------------------------------------------------------------

@pytest.mark.parametrize("fmt", [70, 71, 73, 75, 77, 79, 80, 82, 83])
def test_depth_codes_match_the_formats_package(fmt):
    """REF's exact integer UNORM quantization and the float paths equal depth_to_uint."""
    from pyd3d9.formats import depth_to_uint
    from pyd3d9.ref.output_merger import _DepthStencil
    ds = _DepthStencil(surface(fmt, 1, 1))
    rng = np.random.default_rng(fmt)
    zs = np.concatenate([rng.random(2000, dtype=np.float32),
                         np.array([0, 1, 0.5, 1e-30, -1, 2, np.nan, np.inf, 1 - 2 ** -24], np.float32)])
    for z in zs:
        assert ds.quantize(np.float32(z)) == int(depth_to_uint(fmt, np.float32(z)))


@pytest.mark.parametrize("fmt, bpp, expected", [
    (71, 4, 0x7FFFFFFF + 1),                       # D32: trunc(0.5·(2^32 − 1) + 0.5)
    (82, 4, 0x3F000000),                           # D32F_LOCKABLE: the float32 0.5
    (83, 4, 0xE00000 << 8),                        # D24FS8: float24 0.5, stencil below
])
def test_depth_write_in_wide_and_float_formats(fmt, bpp, expected):
    rt, ds = surface(A8R8G8B8, SIZE, SIZE), surface(fmt, SIZE, SIZE)
    DEV.clear(full(ds), 2, 0, 1.0, 0, (rt,), ds)
    assert run(quad(0xFFFFFFFF, 0.5), rt, snapshot(SIZE, SIZE), ds) == 64
    assert int.from_bytes(ds.bits[3, 3 * bpp:4 * bpp].tobytes(), "little") == expected
    assert run(quad(0xFFFFFFFF, 0.5), rt, snapshot(SIZE, SIZE, rs(ZFUNC=LESS)), ds) == 0
