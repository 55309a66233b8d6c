"""HAL output merger: depth, stencil, alpha test, blending, masks, formats, order, counts."""

import numpy as np
import pytest
from packets_hal import argb, draw, packet, pixels32, state, surface

from pyd3d9.formats import read_depth_stencil
from pyd3d9.hal.device import HalDevice

W = H = 8
FULL = [(-1, -1), (9, -1), (-1, 9), (9, -1), (9, 9), (-1, 9)]


def quad(colour, z=0.5):
    return [(x, y, z, 1.0, colour) for x, y in FULL]


def clear(rt=None, ds=None, colour=0, z=1.0, stencil=0):
    HalDevice().clear([(0, 0, W, H)], (1 if rt else 0) | (6 if ds else 0), colour, z, stencil,
                      (rt, None, None, None), ds)


def depth_codes(ds):
    return read_depth_stencil(ds.format, ds.bits, ds.width, ds.height)


@pytest.mark.parametrize("func, passes", [(1, False), (2, True), (3, False), (4, True),
                                          (5, False), (6, True), (7, False), (8, True)])
def test_zfunc_against_cleared_depth(func, passes):
    rt, ds = surface(21, W, H), surface(80, W, H)
    clear(rt, ds, z=0.75)
    n = draw(packet(4, 2, state(W, H, {23: func}), rt, ds, verts=quad(0xFFFFFFFF, 0.25)))
    assert n == (64 if passes else 0)
    assert (pixels32(rt) == (0xFFFFFFFF if passes else 0)).all()
    d, _ = depth_codes(ds)
    assert (d == (16384 if passes else 49151)).all()       # trunc(0.25·65535 + .5), trunc(.75·65535 + .5)


@pytest.mark.parametrize("func, winner", [(4, "second"), (2, "first"), (7, "second"), (5, "first"),
                                          (8, "second"), (3, "second"), (6, "first")])
def test_equal_depth_overlap_resolves_in_primitive_order(func, winner):
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds, z=0.5)
    verts = quad(argb(255, 255, 0, 0), 0.5) + quad(argb(255, 0, 255, 0), 0.5)
    draw(packet(4, 4, state(W, H, {23: func}), rt, ds, verts=verts))
    expect = argb(255, 0, 255, 0) if winner == "second" else argb(255, 255, 0, 0)
    if func == 2 or func == 5 or func == 6:        # nothing passes against an equal stored 0.5
        expect = 0
    assert (pixels32(rt) == expect).all()


def test_nearer_later_and_farther_later():
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds)
    verts = quad(argb(255, 255, 0, 0), 0.3) + quad(argb(255, 0, 255, 0), 0.6) + quad(argb(255, 0, 0, 255), 0.1)
    n = draw(packet(4, 6, state(W, H), rt, ds, verts=verts))
    assert (pixels32(rt) == argb(255, 0, 0, 255)).all()
    assert n == 128                                    # red and blue pass, green fails


def test_notequal_with_writes_is_sequential():
    rt, ds = surface(21, W, H), surface(80, W, H)
    clear(rt, ds, z=0.5)
    verts = quad(argb(255, 255, 0, 0), 0.25) + quad(argb(255, 0, 255, 0), 0.25) + quad(argb(255, 0, 0, 255), 0.5)
    n = draw(packet(4, 6, state(W, H, {23: 6}), rt, ds, verts=verts))
    assert n == 128 and (pixels32(rt) == argb(255, 0, 0, 255)).all()


def test_zwrite_off_keeps_depth():
    rt, ds = surface(21, W, H), surface(80, W, H)
    clear(rt, ds, z=1.0)
    draw(packet(4, 2, state(W, H, {14: 0}), rt, ds, verts=quad(0xFFFFFFFF, 0.25)))
    assert (depth_codes(ds)[0] == 65535).all() and (pixels32(rt) == 0xFFFFFFFF).all()


@pytest.mark.parametrize("fmt, code", [(80, 16384), (70, 16384), (75, 0x400000), (77, 0x400000),
                                       (71, 0x40000000), (82, 0x3E800000), (73, 8192), (79, 0x400000),
                                       (83, 0xD00000)])
def test_depth_formats_store_codes(fmt, code):
    rt, ds = surface(21, W, H), surface(fmt, W, H)
    clear(rt, ds, z=1.0)
    draw(packet(4, 2, state(W, H), rt, ds, verts=quad(0xFFFFFFFF, 0.25)))
    assert (depth_codes(ds)[0] == code).all()


def test_w_buffer():
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds, z=1.0)
    # rhw 0.5 → w = 2; projection identity → _43/(1-_33) = 0/0 → zfar = 1 → sat(2) = 1: fails LESSEQUAL? equal passes
    verts = [(x, y, 0.1, 0.5, 0xFFFFFFFF) for x, y in FULL]
    proj = np.eye(4, dtype=np.float32)
    proj[2, 2], proj[3, 2] = 0.5, 2.0                   # zfar = 2 / 0.5 = 4 → w/zfar = 0.5
    n = draw(packet(4, 2, state(W, H, {7: 2}, proj=proj), rt, ds, verts=verts))
    assert n == 64 and (depth_codes(ds)[0] == 0x800000).all()


def test_depth_bias():
    rt, ds = surface(21, W, H), surface(80, W, H)
    clear(rt, ds, z=1.0)
    draw(packet(4, 2, state(W, H, {195: 0.25}), rt, ds, verts=quad(0xFFFFFFFF, 0.25)))
    assert (depth_codes(ds)[0] == 32768).all()


def _stencil_run(rs, initial, twosided_ccw=False):
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds, z=0.5, stencil=initial)
    verts = quad(0xFFFFFFFF, 0.25)
    if twosided_ccw:
        verts = [verts[i] for i in (0, 2, 1, 3, 5, 4)]
    n = draw(packet(4, 2, state(W, H, {52: 1, **rs}), rt, ds, verts=verts))
    return n, int(depth_codes(ds)[1][3, 3]), int(pixels32(rt)[3, 3])


@pytest.mark.parametrize("op, initial, result", [(1, 7, 7), (2, 7, 0), (3, 7, 0x5A), (4, 255, 255),
                                                 (4, 7, 8), (5, 0, 0), (5, 7, 6), (6, 0x0F, 0xF0),
                                                 (7, 255, 0), (8, 0, 255)])
def test_stencil_pass_ops(op, initial, result):
    n, s, _ = _stencil_run({55: op, 57: 0x15A}, initial)
    assert n == 64 and s == result


def test_stencil_fail_and_zfail_ops_and_masks():
    n, s, c = _stencil_run({56: 3, 57: 2, 53: 7}, 1)          # EQUAL 2 vs 1 fails → INCR
    assert (n, s, c) == (0, 2, 0)
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds, z=0.1, stencil=1)
    draw(packet(4, 2, state(W, H, {52: 1, 54: 3, 57: 0xF3, 59: 0x0F}), rt, ds, verts=quad(1, 0.25)))
    assert depth_codes(ds)[1][0, 0] == 0x03                 # ZFAIL → REPLACE through the write mask
    n, s, c = _stencil_run({56: 3, 57: 0x12, 58: 0x0F, 55: 2}, 0x32)   # masked compare passes
    assert (n, s) == (64, 0)


def test_stencil_layers_count_up():
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds, z=1.0, stencil=0)
    verts = quad(0xFFFFFFFF, 0.5) * 3
    n = draw(packet(4, 6, state(W, H, {52: 1, 55: 7, 14: 0}), rt, ds, verts=verts))
    assert n == 192 and (depth_codes(ds)[1] == 3).all()


def test_two_sided_stencil():
    rs = {55: 7, 185: 1, 188: 8, 22: 1}
    assert _stencil_run(rs, 5)[1] == 6
    assert _stencil_run(rs, 5, twosided_ccw=True)[1] == 4


@pytest.mark.parametrize("func, ref, passes", [(5, 127, True), (5, 128, False), (7, 128, True),
                                               (3, 128, True), (2, 128, False)])
def test_alpha_test(func, ref, passes):
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds)
    n = draw(packet(4, 2, state(W, H, {15: 1, 25: func, 24: ref | 0x100}), rt, ds,
                    verts=quad(argb(128, 255, 255, 255), 0.25)))
    assert n == (64 if passes else 0)
    assert depth_codes(ds)[0][0, 0] == (0x400000 if passes else 0xFFFFFF)


def _blend(rs, dst, src, fmt=21):
    rt = surface(fmt, W, H)
    clear(rt, colour=dst)
    draw(packet(4, 2, state(W, H, {7: 0, 27: 1, **rs}), rt, verts=quad(src)))
    return rt


def _b(x):
    return int(np.floor(np.float64(np.float32(x)) * 255 + 0.5))


SRC, DST = argb(0x40, 0x80, 0x20, 0xFF), argb(0xC0, 0x10, 0xF0, 0x00)


@pytest.mark.parametrize("sb, db, op, expect", [
    (2, 2, 1, argb(255, 0x90, 255, 255)),                       # ONE + ONE, clamped
    (5, 6, 1, None),                                             # SRCALPHA / INVSRCALPHA
    (2, 2, 2, argb(0, 0x70, 0, 255)),                           # SUBTRACT
    (2, 2, 3, argb(0x80, 0, 0xD0, 0)),                          # REVSUBTRACT
    (1, 1, 4, argb(0x40, 0x10, 0x20, 0)),                       # MIN ignores factors
    (1, 1, 5, argb(0xC0, 0x80, 0xF0, 0xFF)),                    # MAX
    (9, 1, 1, None),                                             # DESTCOLOR
    (12, 1, 1, None),                                            # BOTHSRCALPHA overrides DESTBLEND
    (11, 7, 1, None),                                            # SRCALPHASAT, DESTALPHA
])
def test_blend_factors(sb, db, op, expect):
    rt = _blend({19: sb, 20: db, 171: op}, DST, SRC)
    got = pixels32(rt)[0, 0]
    f32 = np.float32
    s = [f32(c) / f32(255) for c in (0x80, 0x20, 0xFF, 0x40)]
    d = [f32(c) / f32(255) for c in (0x10, 0xF0, 0x00, 0xC0)]
    if expect is None:
        if sb == 5:
            out = [s[i] * s[3] + d[i] * (f32(1) - s[3]) for i in range(4)]
        elif sb == 9:
            out = [s[i] * d[i] for i in range(4)]
        elif sb == 12:
            out = [s[i] * s[3] + d[i] * (f32(1) - s[3]) for i in range(4)]
        else:
            f = min(s[3], f32(1) - d[3])
            out = [s[i] * (f if i < 3 else f32(1)) + d[i] * d[3] for i in range(4)]
        expect = argb(*(min(255, _b(x)) for x in (out[3], out[0], out[1], out[2])))
    assert got == expect


def test_blend_factor_state_and_separate_alpha():
    rt = _blend({19: 14, 20: 15, 193: argb(0, 0xFF, 0, 0x80), 206: 1, 207: 2, 208: 2}, DST, SRC)
    f32 = np.float32
    bf_b = f32(0x80) / f32(255)
    s_b, d_b = f32(0xFF) / f32(255), f32(0) / f32(255)
    b = _b(s_b * bf_b + d_b * (f32(1) - bf_b))
    assert pixels32(rt)[0, 0] == argb(255, 0x80, 0xF0, b)       # r: 1·s + 0·d, g: d, a: s+d clamps


def test_blend_on_x8r8g8b8_reads_dest_alpha_one():
    rt = _blend({19: 1, 20: 7}, argb(0, 0x40, 0x40, 0x40), SRC, fmt=22)
    assert pixels32(rt)[0, 0] == argb(0xFF, 0x40, 0x40, 0x40)


def test_blend_layers_accumulate_with_stored_precision():
    rt = surface(23, W, H)                                     # R5G6B5
    clear(rt, colour=0)
    c = argb(255, 20, 20, 20)
    draw(packet(4, 6, state(W, H, {7: 0, 27: 1, 19: 2, 20: 2}), rt, verts=quad(c) * 3))
    px = int(rt.bits[0, 0]) | int(rt.bits[0, 1]) << 8
    # each layer blends against the stored 5-bit red: 0 → 2 → 4 → 6 (float sums would give 7)
    r = 0
    for _ in range(3):
        r = int(np.floor(np.float64(np.float32(np.float32(r) / np.float32(31)) + np.float32(20) / np.float32(255)) * 31 + 0.5))
    assert r == 6 and px >> 11 == r


def test_colour_write_mask():
    rt = surface(21, W, H)
    clear(rt, colour=argb(0x11, 0x22, 0x33, 0x44))
    draw(packet(4, 2, state(W, H, {7: 0, 168: 0x5}), rt, verts=quad(0xFFFFFFFF)))
    assert pixels32(rt)[0, 0] == argb(0x11, 0xFF, 0x33, 0xFF)
    rt2 = surface(21, W, H)
    assert draw(packet(4, 2, state(W, H, {7: 0, 168: 0}), rt2, verts=quad(0xFFFFFFFF))) == 64
    assert not pixels32(rt2).any()


def test_srgb_write():
    rt = surface(21, W, H)
    draw(packet(4, 2, state(W, H, {7: 0, 194: 1}), rt, verts=quad(argb(255, 128, 1, 0))))
    from pyd3d9.formats import linear_to_srgb
    exp = linear_to_srgb(np.array([128 / 255, 1 / 255], np.float32).astype(np.float32))
    r, g = (int(np.floor(np.float64(x) * 255 + 0.5)) for x in exp)
    assert pixels32(rt)[0, 0] == argb(255, r, g, 0)


@pytest.mark.parametrize("fmt, expect", [
    (21, "0080ffff"), (22, "0080ffff"), (23, "00fc"), (24, "00fe"), (25, "00fe"), (26, "80ff"),
    (35, "0008f8ff"), (36, "ffff80800000ffff"), (111, "003c"), (112, "003c0438"),
    (113, "003c04380000003c"), (114, "0000803f"), (115, "0000803f8180003f"),
    (116, "0000803f8180003f000000000000803f")])
def test_render_target_format_bytes(fmt, expect):
    rt = surface(fmt, 4, 4)
    draw(packet(4, 2, state(4, 4, {7: 0}), rt, verts=quad(argb(255, 255, 128, 0))))
    bpp = len(expect) // 2
    assert rt.bits[1, bpp:2 * bpp].tobytes().hex() == expect


def test_clear_formats_and_partial_rect():
    rt, ds = surface(23, W, H), surface(75, W, H)
    HalDevice().clear([(2, 2, 4, 3)], 7, argb(0, 255, 0, 0), 0.5, 0x1FF, (rt, None, None, None), ds)
    assert rt.bits[2, 4:8].tobytes() == bytes([0, 0xF8, 0, 0xF8])
    assert rt.bits[1].sum() == 0 and rt.bits[3].sum() == 0
    d, s = depth_codes(ds)
    assert d[2, 2] == 0x800000 and s[2, 3] == 0xFF and s[2, 4] == 0 and d[3, 2] == 0


def test_occlusion_count_of_hidden_draw():
    rt, ds = surface(21, W, H), surface(75, W, H)
    clear(rt, ds, z=0.2)
    assert draw(packet(4, 2, state(W, H), rt, ds, verts=quad(1, 0.5))) == 0
    assert draw(packet(4, 2, state(W, H), rt, ds, verts=quad(1, 0.1))) == 64


@pytest.mark.parametrize("fmt, op, initial, result", [(73, 4, 1, 1), (73, 7, 1, 0), (73, 6, 0, 1),
                                                      (79, 7, 15, 0), (79, 8, 0, 15), (79, 3, 0, 0xA)])
def test_stencil_in_narrow_formats(fmt, op, initial, result):
    rt, ds = surface(21, W, H), surface(fmt, W, H)
    clear(rt, ds, z=0.5, stencil=initial)
    n = draw(packet(4, 2, state(W, H, {52: 1, 55: op, 57: 0x1A}), rt, ds, verts=quad(1, 0.25)))
    assert n == 64 and (depth_codes(ds)[1] == result).all()


@pytest.mark.parametrize("z, code", [(0.3, None), (0.5 + 2.0 ** -24, (1 << 31) + 255)])
def test_d32_quantizes_exactly(z, code):
    """D32 codes are ``floor(z·(2³² − 1) + 0.5)`` in exact arithmetic; for z = 0.5 + 2⁻²⁴
    float64 rounds ``2³¹ + 256 − 2⁻²⁴`` up to the next integer and would be one too high."""
    from fractions import Fraction
    rt, ds = surface(21, W, H), surface(71, W, H)
    clear(rt, ds, z=1.0)
    z = np.float32(z)
    draw(packet(4, 2, state(W, H), rt, ds, verts=quad(1, float(z))))
    exact = int(Fraction(float(z)) * 4294967295 + Fraction(1, 2))
    assert depth_codes(ds)[0][0, 0] == exact
    if code is not None:
        assert exact == code


def _factor_oracle(kind, s, d, bf, dest_side):
    """spec §7 factors, one channel list at a time, in float32 scalars."""
    one = np.float32(1)
    As, Ad = s[3], d[3]
    table = {1: [np.float32(0)] * 4, 2: [one] * 4, 3: s, 4: [one - c for c in s], 5: [As] * 4,
             6: [one - As] * 4, 7: [Ad] * 4, 8: [one - Ad] * 4, 9: d, 10: [one - c for c in d],
             11: [min(As, one - Ad)] * 3 + [one], 14: bf, 15: [one - c for c in bf]}
    if kind == 12:
        return [one - As] * 4 if dest_side else [As] * 4
    if kind == 13:
        return [As] * 4 if dest_side else [one - As] * 4
    return table[kind]


@pytest.mark.parametrize("sb", range(1, 16))
@pytest.mark.parametrize("db", [1, 2, 3, 4, 7, 8, 9, 10, 11])
def test_every_blend_factor_pair(sb, db):
    bfc = argb(0x33, 0x66, 0x99, 0xCC)
    rt = _blend({19: sb, 20: db, 193: bfc}, DST, SRC)
    f32 = np.float32
    s = [f32(c) / f32(255) for c in (0x80, 0x20, 0xFF, 0x40)]
    d = [f32(c) / f32(255) for c in (0x10, 0xF0, 0x00, 0xC0)]
    bf = [f32(c) / f32(255) for c in (0x66, 0x99, 0xCC, 0x33)]
    fs = _factor_oracle(sb, s, d, bf, False)
    fd = _factor_oracle(db, s, d, bf, True)
    if sb == 12:
        fd = [f32(1) - s[3]] * 4
    if sb == 13:
        fd = [s[3]] * 4
    out = [s[i] * fs[i] + d[i] * fd[i] for i in range(4)]
    q = [min(255, max(0, _b(x))) for x in out]
    assert pixels32(rt)[0, 0] == argb(q[3], q[0], q[1], q[2])


def test_unorm_fast_equals_formats_rule():
    """The float64 UNORM shortcut (colour packing, depth up to 24 bits) equals the formats
    package's exact rule for every width, NaN, signed zero, infinities and ties included."""
    from pyd3d9.formats import float_to_unorm
    from pyd3d9.hal.target import float_to_unorm_fast
    rng = np.random.default_rng(11)
    x = np.concatenate([rng.random(20000).astype(np.float32),
                        rng.integers(0, 2 ** 32, 20000, dtype=np.uint64).astype(np.uint32).view(np.float32),
                        np.array([np.nan, -0.0, 0.0, 1.0, -1.0, np.inf, -np.inf, 2.0, 0.5,
                                  0.5 + 2.0 ** -24, 1 / 510, 3 / 510], dtype=np.float32)])
    for bits in range(1, 25):
        assert (float_to_unorm_fast(x, bits) == float_to_unorm(x, bits)).all(), bits


@pytest.mark.parametrize("src, dest, sep", [(0, 0, {}), (99, 2, {}), (1, 0, {}),
                                            (5, 6, {206: 1, 207: 0, 208: 77})])
def test_unknown_blend_factors_act_as_defaults(src, dest, sep):
    """A SRCBLEND / DESTBLEND (or alpha counterpart) that is no D3DBLEND value blends as the
    state's default: ONE for the source, ZERO for the destination factor."""
    def run(s, d, extra):
        rt = surface(21, W, H)
        clear(rt, colour=argb(0x40, 0x10, 0x80, 0xF0))
        draw(packet(4, 2, state(W, H, {7: 0, 27: 1, 19: s, 20: d, **extra}), rt,
                    verts=quad(argb(0x80, 0xFF, 0x40, 0x20))))
        return pixels32(rt)
    known = {k: (v if 1 <= v <= 15 else (2 if k == 207 else 1)) for k, v in sep.items()}
    want = run(src if 1 <= src <= 15 else 2, dest if 1 <= dest <= 15 else 1, known)
    assert (run(src, dest, sep) == want).all() and want[4, 4] != argb(0x40, 0x10, 0x80, 0xF0)
