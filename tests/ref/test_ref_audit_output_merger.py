"""Audit of REF's output merger against hand-computed values (spec §7, §12.9–§12.11;
pipeline contract §8). Expected bytes are worked out in the comments.

Fragments come from one FLAT-shaded pretransformed point of size 1 at a pixel centre (one
fragment, colour exactly the vertex's D3DCOLOR / 255, depth exactly the vertex z).
"""

import struct

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, POINTLIST, TL_DECL, TL_STRIDE, TRIANGLELIST, X8R8G8B8,
                         packet, pixels32, snapshot, surface, tl_vertices)
from pyd3d9.constants import D3DRS_CLIPPING
from pyd3d9.formats import float_to_half_bits
from pyd3d9.ref.device import RefDevice

RS = dict(ZENABLE=7, ZWRITEENABLE=14, ALPHATESTENABLE=15, SRCBLEND=19, DESTBLEND=20,
          CULLMODE=22, ZFUNC=23, ALPHAREF=24, ALPHAFUNC=25, ALPHABLENDENABLE=27,
          STENCILENABLE=52, STENCILFAIL=53, STENCILZFAIL=54, STENCILPASS=55, STENCILFUNC=56,
          STENCILREF=57, STENCILMASK=58, STENCILWRITEMASK=59, COLORWRITEENABLE=168, BLENDOP=171,
          TWOSIDEDSTENCILMODE=185, CCW_STENCILFAIL=186, CCW_STENCILZFAIL=187,
          CCW_STENCILPASS=188, CCW_STENCILFUNC=189, BLENDFACTOR=193, SRGBWRITEENABLE=194,
          SEPARATEALPHABLENDENABLE=206, SRCBLENDALPHA=207, DESTBLENDALPHA=208, BLENDOPALPHA=209)
NEVER, LESS, EQUAL, LESSEQUAL, GREATER, NOTEQUAL, GREATEREQUAL, ALWAYS = range(1, 9)
KEEP, ZERO, REPLACE, INCRSAT, DECRSAT, INVERT, INCR, DECR = range(1, 9)
(B_ZERO, B_ONE, B_SRCCOLOR, B_INVSRCCOLOR, B_SRCALPHA, B_INVSRCALPHA, B_DESTALPHA, B_INVDESTALPHA,
 B_DESTCOLOR, B_INVDESTCOLOR, B_SRCALPHASAT, B_BOTHSRCALPHA, B_BOTHINVSRCALPHA, B_BLENDFACTOR,
 B_INVBLENDFACTOR) = range(1, 16)
OP_ADD, OP_SUBTRACT, OP_REVSUBTRACT, OP_MIN, OP_MAX = range(1, 6)
D16, D15S1, D24S8, D24X4S4, D32, D32F_LOCKABLE, D24FS8 = 80, 73, 75, 79, 71, 82, 83
R5G6B5, A1R5G5B5, A4R4G4B4, A2R10G10B10, A16B16G16R16F, R32F = 23, 25, 26, 35, 113, 114
DEV = RefDevice()

# Source colour A=0x80 (128), R=0xFF (255), G=0x66 (102), B=0x33 (51);
# stored colour A=0xC0 (192), R=0x20 (32), G=0x40 (64), B=0x80 (128).
SRC = 0x80FF6633
DST = 0xC0204080


def rs(**kw):
    return {RS[k]: v for k, v in kw.items()}


def point(rt, colour=SRC, z=0.5, ds=None, states=None, x=1, y=1, count=1):
    """One size-1 point per count at pixel (x, y) (pretransformed): h = 128, the single
    pixel px·256 ∈ [xf − 128, xf + 128)."""
    state = snapshot(rt.width, rt.height, {RS["ZENABLE"]: 0, 9: 1, **(states or {})})
    data = tl_vertices([(x, y, z, 1.0, colour)] * count)
    return DEV.draw(packet(data, TL_DECL, TL_STRIDE, POINTLIST, count, rt, state, ds=ds))


def argb_target(value=DST, fmt=A8R8G8B8):
    rt = surface(fmt, 4, 4)
    rt.bits[:4, :16] = np.frombuffer(struct.pack("<I", value) * 16, np.uint8).reshape(4, 16)
    return rt


def blended(src_blend, dst_blend, op=OP_ADD, fmt=A8R8G8B8, extra=None):
    rt = argb_target(fmt=fmt)
    point(rt, states={**rs(ALPHABLENDENABLE=1, SRCBLEND=src_blend, DESTBLEND=dst_blend,
                           BLENDOP=op), **(extra or {})})
    return int(pixels32(rt)[1, 1])


# ---- blend factors and ops (spec §7 "Blending") -----------------------------------------

@pytest.mark.parametrize("sf, df, expected", [
    # out = s·Fs + d·Fd per channel, ×255 + 0.5, truncated (A, R, G, B order in the word).
    # SRCALPHA / INVSRCALPHA, As = 128/255:
    #   A (128·128 + 192·127)/255 = 159.87 → 160;  R 128 + 32·127/255 = 143.94 → 144;
    #   G (102·128 + 64·127)/255 = 83.07 → 83;     B (51·128 + 128·127)/255 = 89.35 → 89.
    (B_SRCALPHA, B_INVSRCALPHA, 0xA0905359),
    # DESTCOLOR / ZERO: s·d. A 128·192/255 = 96.38 → 96; R 32; G 102·64/255 = 25.6 → 26;
    #   B 51·128/255 = 25.6 → 26.
    (B_DESTCOLOR, B_ZERO, 0x60201A1A),
    # INVDESTCOLOR / ONE: s·(1 − d) + d. A 128·63/255 + 192 = 223.62 → 224;
    #   R 255·223/255 + 32 = 255; G 102·191/255 + 64 = 140.4 → 140; B 51·127/255 + 128 = 153.4 → 153.
    (B_INVDESTCOLOR, B_ONE, 0xE0FF8C99),
    # SRCALPHASAT / ONE: f = min(128, 255 − 192)/255 = 63/255 for rgb, 1 for alpha.
    #   A 128 + 192 → 255 (clamped); R 63 + 32 = 95; G 102·63/255 + 64 = 89.2 → 89;
    #   B 51·63/255 + 128 = 140.6 → 141.
    (B_SRCALPHASAT, B_ONE, 0xFF5F598D),
    # DESTALPHA / INVDESTALPHA, Ad = 192/255:
    #   A (128·192 + 192·63)/255 = 143.81 → 144; R 192 + 32·63/255 = 199.9 → 200;
    #   G (102·192 + 64·63)/255 = 92.61 → 93; B (51·192 + 128·63)/255 = 70.02 → 70.
    (B_DESTALPHA, B_INVDESTALPHA, 0x90C85D46),
    # INVSRCCOLOR / SRCCOLOR: s·(1 − s) + d·s.
    #   A (128·127 + 192·128)/255 = 160.13 → 160; R 0 + 32 = 32;
    #   G (102·153 + 64·102)/255 = 86.8 → 87; B (51·204 + 128·51)/255 = 66.4 → 66.
    (B_INVSRCCOLOR, B_SRCCOLOR, 0xA0205742),
    # BOTHINVSRCALPHA as the source factor: Fs = 1 − As, Fd = As (DESTBLEND ignored).
    #   A 160 (as above); R 127 + 32·128/255 = 143.06 → 143;
    #   G (102·127 + 64·128)/255 = 82.93 → 83; B (51·127 + 128·128)/255 = 89.65 → 90.
    (B_BOTHINVSRCALPHA, B_ZERO, 0xA08F535A),
    # BOTHSRCALPHA: Fs = As, Fd = 1 − As: the SRCALPHA / INVSRCALPHA result.
    (B_BOTHSRCALPHA, B_ONE, 0xA0905359),
    # BOTHSRCALPHA as a destination factor means SRCALPHA there (contract §9):
    #   ONE / BOTHSRCALPHA: A 128 + 192·128/255 = 224.38 → 224; R 255 + … → 255;
    #   G 102 + 64·128/255 = 134.13 → 134; B 51 + 128·128/255 = 115.25 → 115.
    (B_ONE, B_BOTHSRCALPHA, 0xE0FF8673),
])
def test_blend_factor_bytes(sf, df, expected):
    assert blended(sf, df) == expected


def test_blendfactor_state():
    # BLENDFACTOR 0x40804020: a 64, r 128, g 64, b 32 (/255).
    # BLENDFACTOR / ZERO: A 128·64/255 = 32.13 → 32; R 255·128/255 = 128;
    #   G 102·64/255 = 25.6 → 26; B 51·32/255 = 6.4 → 6.
    extra = rs(BLENDFACTOR=0x40804020)
    assert blended(B_BLENDFACTOR, B_ZERO, extra=extra) == 0x20801A06
    # INVBLENDFACTOR / ZERO: A 128·191/255 = 95.87 → 96; R 127; G 102·191/255 = 76.4 → 76;
    #   B 51·223/255 = 44.6 → 45.
    assert blended(B_INVBLENDFACTOR, B_ZERO, extra=extra) == 0x607F4C2D


@pytest.mark.parametrize("op, expected", [
    # ONE / ONE: SUBTRACT s − d: A 128 − 192 < 0 → 0; R 223; G 38; B 51 − 128 → 0.
    (OP_SUBTRACT, 0x00DF2600),
    # REVSUBTRACT d − s: A 64; R 0; G 0; B 77.
    (OP_REVSUBTRACT, 0x4000004D),
    # MIN / MAX per channel, factors ignored (DESTBLEND ZERO would otherwise zero d).
    (OP_MIN, 0x80204033),
    (OP_MAX, 0xC0FF6680),
])
def test_blend_ops(op, expected):
    df = B_ONE if op in (OP_SUBTRACT, OP_REVSUBTRACT) else B_ZERO
    assert blended(B_ONE, df, op=op) == expected


def test_separate_alpha_blend():
    # Colour ONE / ZERO (rgb = source), alpha ZERO / ONE (a = stored 0xC0).
    extra = rs(SEPARATEALPHABLENDENABLE=1, SRCBLENDALPHA=B_ZERO, DESTBLENDALPHA=B_ONE)
    assert blended(B_ONE, B_ZERO, extra=extra) == 0xC0FF6633
    # Alpha ONE / ONE with REVSUBTRACT: 192 − 128 = 64; colour keeps ADD.
    extra = rs(SEPARATEALPHABLENDENABLE=1, SRCBLENDALPHA=B_ONE, DESTBLENDALPHA=B_ONE,
               BLENDOPALPHA=OP_REVSUBTRACT)
    assert blended(B_ONE, B_ZERO, extra=extra) == 0x40FF6633
    # Without SEPARATEALPHABLENDENABLE the alpha states are ignored: ONE / ZERO → 0x80.
    extra = rs(SRCBLENDALPHA=B_ZERO, DESTBLENDALPHA=B_ONE)
    assert blended(B_ONE, B_ZERO, extra=extra) == SRC


def test_destalpha_on_a_target_without_alpha_reads_one():
    # X8R8G8B8 holding 0x..204080: Ad = 1 (spec §12.11). DESTALPHA / ZERO keeps the source
    # rgb (255, 102, 51); INVDESTALPHA / ONE adds 0: rgb stays the stored (32, 64, 128).
    # The X byte is written as 0xFF.
    assert blended(B_DESTALPHA, B_ZERO, fmt=X8R8G8B8) == 0xFFFF6633
    assert blended(B_INVDESTALPHA, B_ONE, fmt=X8R8G8B8) == 0xFF204080


def test_srgb_write_before_blend():
    # Source rgb (255, 102, 51)/255 → sRGB: 1 → 1.055 − 0.055 = 1 → 255;
    # 0.4 → 1.055·0.4^(1/2.4) − 0.055 = 1.055·0.68262 − 0.055 = 0.66517 → 170.12 → 170;
    # 0.2 → 1.055·0.2^(1/2.4) − 0.055 = 1.055·0.51164 − 0.055 = 0.48478 → 124.12 → 124.
    # Then ONE / ONE with the stored (32, 64, 128) as stored: R 255, G 234, B 252;
    # alpha is not converted: 128 + 192 → 255.
    assert blended(B_ONE, B_ONE, extra=rs(SRGBWRITEENABLE=1)) == 0xFFFFEAFC


# ---- alpha test (spec §7, §12.10) ----------------------------------------------------------

def test_alpharef_is_masked_to_8_bits():
    # ALPHAREF 0x180 is used as 0x80; source alpha 128 == 0x80 passes EQUAL.
    rt = argb_target(0)
    assert point(rt, states=rs(ALPHATESTENABLE=1, ALPHAFUNC=EQUAL, ALPHAREF=0x180)) == 1
    assert int(pixels32(rt)[1, 1]) == SRC
    # GREATER than 0x80 fails (128 > 128 is false): no write, not counted.
    rt = argb_target(0)
    assert point(rt, states=rs(ALPHATESTENABLE=1, ALPHAFUNC=GREATER, ALPHAREF=0x80)) == 0
    assert int(pixels32(rt)[1, 1]) == 0


# ---- stencil at every bit depth (spec §7 "Stencil ops") ---------------------------------

def stencil_word(fmt, stencil, depth_code=0):
    """The stored word of the formats' layouts: D15S1 D in bits 15..1, S bit 0; D24X4S4
    D in 31..8, S in 3..0; D24S8 D in 31..8, S in 7..0."""
    if fmt == D15S1:
        return (depth_code << 1) | stencil
    return (depth_code << 8) | stencil


def run_stencil(fmt, start, op, ref=0, wm=0xFFFFFFFF, func=ALWAYS, mask=0xFFFFFFFF, fail_op=None):
    ds = surface(fmt, 4, 4)
    bpp = 2 if fmt == D15S1 else 4
    word = stencil_word(fmt, start)
    ds.bits[1, bpp:2 * bpp] = np.frombuffer(word.to_bytes(bpp, "little"), np.uint8)
    rt = argb_target(0)
    point(rt, ds=ds, states=rs(STENCILENABLE=1, STENCILFUNC=func, STENCILPASS=op,
                               STENCILFAIL=op if fail_op is None else fail_op, STENCILREF=ref, STENCILWRITEMASK=wm,
                               STENCILMASK=mask))
    word = int.from_bytes(ds.bits[1, bpp:2 * bpp].tobytes(), "little")
    return word & (1 if fmt == D15S1 else 0xF if fmt == D24X4S4 else 0xFF)


@pytest.mark.parametrize("fmt, op, start, expected", [
    # D15S1: 1 stencil bit, max 1.
    (D15S1, INCR, 1, 0), (D15S1, INCRSAT, 1, 1), (D15S1, DECR, 0, 1), (D15S1, DECRSAT, 0, 0),
    (D15S1, INVERT, 1, 0), (D15S1, INCR, 0, 1),
    # D24X4S4: 4 bits, max 15.
    (D24X4S4, INCR, 15, 0), (D24X4S4, INCRSAT, 15, 15), (D24X4S4, DECR, 0, 15),
    (D24X4S4, DECRSAT, 0, 0), (D24X4S4, INVERT, 5, 10), (D24X4S4, INCR, 7, 8),
    # D24S8: 8 bits, max 255.
    (D24S8, INCR, 255, 0), (D24S8, INCRSAT, 255, 255), (D24S8, DECR, 0, 255),
    (D24S8, DECRSAT, 0, 0), (D24S8, INVERT, 0x5A, 0xA5), (D24S8, DECR, 0x80, 0x7F),
    (D24S8, ZERO, 0x77, 0), (D24S8, KEEP, 0x77, 0x77),
])
def test_stencil_ops_at_each_bit_depth(fmt, op, start, expected):
    assert run_stencil(fmt, start, op) == expected


def test_stencil_replace_and_write_mask():
    # REPLACE with ref 0x1AB: ref & 0xFF = 0xAB. D24S8 start 0x0F, write mask 0xF0:
    # (0x0F & ~0xF0) | (0xAB & 0xF0) = 0x0F | 0xA0 = 0xAF.
    assert run_stencil(D24S8, 0x0F, REPLACE, ref=0x1AB, wm=0xF0) == 0xAF
    # D24X4S4: REPLACE 0xAB keeps the low 4 bits: 0xB.
    assert run_stencil(D24X4S4, 0, REPLACE, ref=0xAB) == 0xB
    # INCR at D24S8 with write mask 0x01: 0x3 + 1 = 0x4; (0x3 & ~1) | (0x4 & 1) = 0x2.
    assert run_stencil(D24S8, 0x3, INCR, wm=0x01) == 0x2


def test_stencil_compare_uses_masked_ref_and_value():
    # EQUAL with mask 0x0F: ref 0x35 & 0x0F = 5, stored 0xF5 & 0x0F = 5 → pass → INCR 0xF6.
    assert run_stencil(D24S8, 0xF5, INCR, ref=0x35, func=EQUAL, mask=0x0F) == 0xF6
    # Mask 0xFF: 0x35 ≠ 0xF5 → fail → STENCILFAIL (DECR here): 0xF4.
    assert run_stencil(D24S8, 0xF5, INCR, ref=0x35, func=EQUAL, mask=0xFF, fail_op=DECR) == 0xF4
    # LESS is "incoming ref op stored": 0x10 < 0x20 passes → STENCILPASS ZERO;
    # 0x10 < 0x08 fails → STENCILFAIL KEEP.
    assert run_stencil(D24S8, 0x20, ZERO, ref=0x10, func=LESS, fail_op=KEEP) == 0
    assert run_stencil(D24S8, 0x08, ZERO, ref=0x10, func=LESS, fail_op=KEEP) == 0x08


def test_stencil_fail_zfail_pass_select_their_op_and_discard():
    # D24S8 holding depth code 0x800000 (0.5) and stencil 10. Fragment z = 0.75:
    # D24 code 0.75·16777215 + 0.5 = 12582911.75 → 12582911, LESS fails against 0x800000.
    def go(func, z):
        ds = surface(D24S8, 4, 4)
        ds.bits[1, 4:8] = np.frombuffer(((0x800000 << 8) | 10).to_bytes(4, "little"), np.uint8)
        rt = argb_target(0)
        n = point(rt, z=z, ds=ds, states=rs(ZENABLE=1, ZFUNC=LESS, STENCILENABLE=1,
                                           STENCILFUNC=func, STENCILFAIL=INCR,
                                           STENCILZFAIL=DECR, STENCILPASS=ZERO))
        word = int.from_bytes(ds.bits[1, 4:8].tobytes(), "little")
        return n, word & 0xFF, word >> 8, int(pixels32(rt)[1, 1])
    # Stencil NEVER: STENCILFAIL → 11, depth untouched, discarded.
    assert go(NEVER, 0.25) == (0, 11, 0x800000, 0)
    # Stencil ALWAYS, depth fails (0.75): STENCILZFAIL → 9, discarded.
    assert go(ALWAYS, 0.75) == (0, 9, 0x800000, 0)
    # Both pass (z 0.25 → 0.25·16777215 + 0.5 = 4194304.25 → 0x400000): ZERO, depth written.
    assert go(ALWAYS, 0.25) == (1, 0, 0x400000, SRC)


def test_two_sided_stencil_uses_ccw_states_for_ccw_triangles():
    # Counter-clockwise triangle (0,0), (0,4), (4,4) covering pixel (0,1) [px < py, py < 4].
    # TWOSIDEDSTENCILMODE: CCW_STENCILPASS REPLACE with ref 7; clockwise ops would INCR.
    def go(two_sided):
        ds = surface(D24S8, 4, 4)
        rt = argb_target(0)
        state = snapshot(4, 4, {RS["ZENABLE"]: 0, RS["CULLMODE"]: 1, **rs(
            STENCILENABLE=1, STENCILPASS=INCR, CCW_STENCILPASS=REPLACE, STENCILREF=7,
            TWOSIDEDSTENCILMODE=two_sided)})
        data = tl_vertices([(0, 0, 0.5, 1.0, SRC), (0, 4, 0.5, 1.0, SRC), (4, 4, 0.5, 1.0, SRC)])
        DEV.draw(packet(data, TL_DECL, TL_STRIDE, TRIANGLELIST, 1, rt, state, ds=ds))
        return int(ds.bits[1, 0])
    assert go(1) == 7 and go(0) == 1


# ---- depth quantization (contract §8.2) -------------------------------------------------

@pytest.mark.parametrize("fmt, bpp, z, expected", [
    # z = 0.25: D16 0.25·65535 + 0.5 = 16384.25 → 16384 = 0x4000.
    (D16, 2, 0.25, 0x4000),
    # D15S1: 0.25·32767 + 0.5 = 8192.25 → 8192, in bits 15..1: 0x4000.
    (D15S1, 2, 0.25, 0x4000),
    # D24S8: 0.25·16777215 + 0.5 = 4194304.25 → 0x400000, in bits 31..8.
    (D24S8, 4, 0.25, 0x40000000),
    # D32: 0.25·4294967295 + 0.5 = 1073741824.25 → 0x40000000.
    (D32, 4, 0.25, 0x40000000),
    # D32F_LOCKABLE: the float32 bits of 0.25.
    (D32F_LOCKABLE, 4, 0.25, 0x3E800000),
    # D24FS8: 0.25 = 2^−2 → exponent −2 + 15 = 13, mantissa 0 → code 0xD00000, bits 31..8.
    (D24FS8, 4, 0.25, 0xD0000000),
    # D16 at z = 0.1: 0.1f = 0.100000001490116; ·65535 = 6553.5000977 + 0.5 → 6554.
    (D16, 2, 0.1, 6554),
    # z above 1 and below 0 are saturated: 1 → 0xFFFF, 0 → 0.
    (D16, 2, 1.5, 0xFFFF), (D16, 2, -0.5, 0),
])
def test_depth_codes(fmt, bpp, z, expected):
    ds = surface(fmt, 4, 4)
    ds.bits[...] = 0xFF if fmt != D32F_LOCKABLE else 0     # start far (or 0.0 for D32F)
    rt = argb_target(0)
    point(rt, z=z, ds=ds, states={**rs(ZENABLE=1, ZFUNC=ALWAYS), D3DRS_CLIPPING: 0})
    stencil_bits = {D15S1: 0x1, D24S8: 0xFF, D24FS8: 0xFF}.get(fmt, 0)
    assert int.from_bytes(ds.bits[1, bpp:2 * bpp].tobytes(), "little") & ~stencil_bits == expected


def test_viewport_maxz_not_above_minz_behaves_as_minz_plus_0_001():
    # Viewport MinZ = MaxZ = 0.5 → MaxZ = 0.5 + 0.001f. Clip z 0.5 (identity), w 1:
    # zs = 0.5·0.001000000047 + 0.5 = 0.5005000 → D16 0.5005·65535 = 32800.27 + 0.5 → 32800.
    # (Without the quirk zs = 0.5 → 32767.5 + 0.5 → 32768.)
    from packets_ref import XYZ_DECL, XYZ_STRIDE, xyz_vertices
    ds = surface(D16, 4, 4)
    rt = argb_target(0)
    state = snapshot(4, 4, rs(ZENABLE=1, ZFUNC=ALWAYS), viewport=(0, 0, 4, 4, 0.5, 0.5))
    # Clip (x, y) = (−0.5, 0.5) → screen (1, 1).
    data = xyz_vertices([(-0.5, 0.5, 0.5, SRC)])
    DEV.draw(packet(data, XYZ_DECL, XYZ_STRIDE, POINTLIST, 1, rt, state, ds=ds))
    assert int(ds.bits[1, 2:4].view("<u2")[0]) == 32800


def test_w_buffer_uses_w_over_zfar():
    # Projection zn = 1, zf = 3: _33 = 1.5, _43 = −1.5, _34 = 1. zfar = −1.5/(1 − 1.5) = 3.
    # View z 1.2 → clip (.., .., 1.2·1.5 − 1.5 = 0.3, 1.2); w / zfar = 0.4 →
    # D16 0.4·65535 + 0.5 = 26214.5 (± float32 noise) → 26214. With ZENABLE TRUE instead:
    # z/w = 0.25 → 16384.
    from packets_ref import XYZ_DECL, XYZ_STRIDE, xyz_vertices
    proj = np.eye(4, dtype=np.float32)
    proj[2, 2], proj[3, 2], proj[2, 3], proj[3, 3] = 1.5, -1.5, 1.0, 0.0
    data = xyz_vertices([(0.0, 0.0, 1.2, SRC)])

    def go(zenable):
        ds = surface(D16, 4, 4)
        rt = argb_target(0)
        state = snapshot(4, 4, rs(ZENABLE=zenable, ZFUNC=ALWAYS), projection=proj)
        DEV.draw(packet(data, XYZ_DECL, XYZ_STRIDE, POINTLIST, 1, rt, state, ds=ds))
        return int(ds.bits[2, 4:6].view("<u2")[0])       # screen (2, 2)
    assert go(2) == 26214 and go(1) == 16384


# ---- colour write mask on packed formats (contract §8.6) --------------------------------

@pytest.mark.parametrize("fmt, stored, colour, mask, expected", [
    # R5G6B5 white (0xFFFF), draw black with R|B: G (bits 10..5) kept → 0x07E0.
    (R5G6B5, 0xFFFF, 0xFF000000, 0x5, 0x07E0),
    # A4R4G4B4 0x1234, draw white with G|A: A = F, R kept 2, G = F, B kept 4 → 0xF2F4.
    (A4R4G4B4, 0x1234, 0xFFFFFFFF, 0xA, 0xF2F4),
    # A1R5G5B5 0x0000, draw white with A only → bit 15: 0x8000.
    (A1R5G5B5, 0x0000, 0xFFFFFFFF, 0x8, 0x8000),
    # A1R5G5B5 0x7FFF, draw black (alpha 0) with R|G|B → rgb 0, A kept 0 → 0x0000.
    (A1R5G5B5, 0x7FFF, 0x00000000, 0x7, 0x0000),
    # A2R10G10B10 0, draw white with R only: bits 29..20 → 0x3FF00000.
    (A2R10G10B10, 0, 0xFFFFFFFF, 0x1, 0x3FF00000),
    # A8R8G8B8 0x11223344, draw 0xFFFFFFFF with B|A: 0xFF22 33FF.
    (A8R8G8B8, 0x11223344, 0xFFFFFFFF, 0xC, 0xFF2233FF),
])
def test_colour_write_enable_keeps_disabled_channel_bits(fmt, stored, colour, mask, expected):
    bpp = 2 if fmt in (R5G6B5, A1R5G5B5, A4R4G4B4) else 4
    rt = surface(fmt, 4, 4)
    rt.bits[1, bpp:2 * bpp] = np.frombuffer(stored.to_bytes(bpp, "little"), np.uint8)
    point(rt, colour=colour, states=rs(COLORWRITEENABLE=mask))
    assert int.from_bytes(rt.bits[1, bpp:2 * bpp].tobytes(), "little") == expected


def test_float16_target_blend_is_not_clamped_and_mask_keeps_halves():
    # A16B16G16R16F stored (r, g, b, a) = (−3, 0.5, 1000, 2); ONE / ONE with source
    # (1, 0, 0, 128/255): r = −2 → half 0xC000; g 0.5 → 0x3800; b 1000 → 0x63D0;
    # a = 2.50196 → (2.50196/2 − 1)·1024 = 256.98 → 257: 0x4000 + 257 = 0x4101.
    rt = surface(A16B16G16R16F, 4, 4)
    halves = [int(float_to_half_bits(np.float32(v))) for v in (-3.0, 0.5, 1000.0, 2.0)]
    assert halves == [0xC200, 0x3800, 0x63D0, 0x4000]
    rt.bits[1, 8:16] = np.frombuffer(struct.pack("<4H", *halves), np.uint8)
    point(rt, colour=0x80FF0000, states=rs(ALPHABLENDENABLE=1, SRCBLEND=B_ONE, DESTBLEND=B_ONE))
    assert struct.unpack("<4H", rt.bits[1, 8:16].tobytes()) == (0xC000, 0x3800, 0x63D0, 0x4101)
    # Write mask G only, colour white, no blend: g = 1.0 (0x3C00), the rest kept bit for bit.
    point(rt, colour=0xFFFFFFFF, states=rs(COLORWRITEENABLE=0x2))
    assert struct.unpack("<4H", rt.bits[1, 8:16].tobytes()) == (0xC000, 0x3C00, 0x63D0, 0x4101)


def test_r32f_target_holds_values_above_one():
    # R32F 2.5, ONE / ONE with red 1.0 → 3.5 (0x40600000).
    rt = surface(R32F, 4, 4)
    rt.bits[1, 4:8] = np.frombuffer(struct.pack("<f", 2.5), np.uint8)
    point(rt, colour=0xFFFF0000, states=rs(ALPHABLENDENABLE=1, SRCBLEND=B_ONE, DESTBLEND=B_ONE))
    assert struct.unpack("<I", rt.bits[1, 4:8].tobytes())[0] == 0x40600000


# ---- occlusion count (contract §8.4) ------------------------------------------------------

def test_occlusion_count_counts_depth_and_stencil_survivors_only():
    ds = surface(D24S8, 4, 4)
    ds.bits[...] = 0xFF                                   # depth 1.0 everywhere, stencil 0xFF
    rt = argb_target(0)
    st = rs(ZENABLE=1, ZFUNC=LESS)
    # Three points at z 0.5 on one pixel: the first passes (0.5 < 1), the next two fail
    # LESS against 0.5: count 1.
    assert point(rt, z=0.5, ds=ds, states=st, count=3) == 1
    # COLORWRITEENABLE 0 still counts (z 0.25 < 0.5): 1.
    assert point(rt, z=0.25, ds=ds, states={**st, **rs(COLORWRITEENABLE=0)}) == 1
    # Alpha-test rejects are not counted (alpha 0x80 with ALPHAREF 0x81 GREATEREQUAL).
    assert point(rt, z=0.0, ds=ds, states={**st, **rs(ALPHATESTENABLE=1, ALPHAFUNC=GREATEREQUAL,
                                                      ALPHAREF=0x81)}) == 0


# ---- Clear (spec §7 "Clear", §12.9) -------------------------------------------------------

def test_clear_depth_stencil_fields_in_small_formats():
    # D15S1, z 0.5, stencil 0x1FF: depth 0.5·32767 + 0.5 = 16384 → bits 15..1 = 0x8000;
    # stencil keeps its 1 bit: 0x8001.
    ds = surface(D15S1, 4, 4)
    DEV.clear([(0, 0, 4, 4)], 6, 0, 0.5, 0x1FF, (None,), ds)
    assert int(ds.bits[3, 6:8].view("<u2")[0]) == 0x8001
    # D24X4S4, z 1.0, stencil 0x1FF: depth 0xFFFFFF in bits 31..8, stencil 0xF in bits 3..0,
    # the X bits 7..4 are not touched (0 here): 0xFFFFFF0F.
    ds = surface(D24X4S4, 4, 4)
    DEV.clear([(0, 0, 4, 4)], 6, 0, 1.0, 0x1FF, (None,), ds)
    assert int(ds.bits[0, 0:4].view("<u4")[0]) == 0xFFFFFF0F
    # Stencil only (flag 4) with 0x5: depth kept, stencil 5: 0xFFFFFF05.
    DEV.clear([(0, 0, 4, 4)], 4, 0, 0.0, 0x5, (None,), ds)
    assert int(ds.bits[0, 0:4].view("<u4")[0]) == 0xFFFFFF05


def test_clear_ignores_colour_write_enable_and_fills_each_target():
    # Clear is not masked (spec §12.9) and every bound target gets the colour in its format:
    # A8R8G8B8 0x80FF6633 stays 0x80FF6633; R5G6B5 takes R 255 → 31, G 0x66 = 102 →
    # 102/255·63 + 0.5 = 25.7 → 25, B 0x33 = 51 → 51/255·31 + 0.5 = 6.7 → 6:
    # (31 << 11) | (25 << 5) | 6 = 0xFB26.
    a, b = surface(A8R8G8B8, 4, 4), surface(R5G6B5, 4, 4)
    DEV.clear([(1, 1, 3, 3)], 1, SRC, 0.0, 0, (a, b, None, None), None)
    assert int(pixels32(a)[1, 1]) == SRC and int(pixels32(a)[0, 0]) == 0
    assert int(b.bits[2, 4:6].view("<u2")[0]) == 0xFB26 and int(b.bits[3, 6:8].view("<u2")[0]) == 0


def test_saturated_negative_zero_colour_stores_positive_zero():
    # A FLOAT4 COLOR0 of (−0, 0.5, 0, 1) is saturated to (+0, …) by the vertex stage (REF's
    # sat maps −0 to +0, like pyd3d9.formats.saturate): an R32F target stores 0x00000000,
    # not 0x80000000.
    from pyd3d9.backend import VertexElement
    elements = (VertexElement(0, 0, 3, 0, 9, 0), VertexElement(0, 16, 3, 0, 10, 0))
    data = struct.pack("<8f", 1.0, 1.0, 0.5, 1.0, -0.0, 0.5, 0.0, 1.0)
    rt = surface(R32F, 4, 4)
    rt.bits[1, 4:8] = 0xAA
    DEV.draw(packet(data, elements, 32, POINTLIST, 1, rt, snapshot(4, 4, {RS["ZENABLE"]: 0})))
    assert rt.bits[1, 4:8].tobytes() == bytes(4)
