"""REF's render-target slots (pipeline contract §7–§8): a pixel stage giving four colours
(through `RefDevice.pixel_stage_override`) writes four targets of different formats through
one output merger, each with its own write mask and blended against its own stored pixel.
Expected bytes are hand-computed in the comments (UNORM: trunc(x·(2ⁿ−1) + 0.5))."""

import dataclasses
import struct

import numpy as np

from packets_ref import (A8R8G8B8, TL_DECL, TL_STRIDE, TRIANGLELIST, X8R8G8B8, packet, snapshot,
                         surface, tl_vertices)
from pyd3d9.constants import (D3DBLEND_INVSRCALPHA, D3DBLEND_SRCALPHA, D3DCMP_GREATER,
                              D3DFMT_A16B16G16R16F, D3DFMT_R5G6B5, D3DRS_ALPHABLENDENABLE,
                              D3DRS_ALPHAFUNC, D3DRS_ALPHAREF, D3DRS_ALPHATESTENABLE,
                              D3DRS_COLORWRITEENABLE, D3DRS_COLORWRITEENABLE1,
                              D3DRS_COLORWRITEENABLE2, D3DRS_COLORWRITEENABLE3, D3DRS_DESTBLEND,
                              D3DRS_SRCBLEND)
from pyd3d9.ref.device import RefDevice

FORMATS = (A8R8G8B8, X8R8G8B8, D3DFMT_A16B16G16R16F, D3DFMT_R5G6B5)
BPP = (4, 4, 8, 2)
# A triangle over the whole 4×4 target, white diffuse.
COVER = tl_vertices([(-1, -1, 0.5, 1, 0xFFFFFFFF), (9, -1, 0.5, 1, 0xFFFFFFFF), (-1, 9, 0.5, 1, 0xFFFFFFFF)])


def targets(fill):
    """Four 4×4 targets, every pixel's bytes set to `fill[i]`."""
    out = []
    for fmt, bpp, raw in zip(FORMATS, BPP, fill):
        rt = surface(fmt, 4, 4)
        rt.bits[:4, :4 * bpp] = np.frombuffer(bytes(raw) * 4, np.uint8)
        out.append(rt)
    return out


def draw(rts, colours, rs=None):
    """Draw COVER with a pixel stage giving colour i (RGBA) to slot i (None: no colour)."""
    def stage(layout, values, ddx, ddy):
        return [None if c is None else np.tile(np.float32(c), (len(values), 1)) for c in colours]

    pk = packet(COVER, TL_DECL, TL_STRIDE, TRIANGLELIST, 1, rts[0], snapshot(4, 4, rs))
    pk = dataclasses.replace(pk, render_targets=tuple(rts))
    dev = RefDevice()
    dev.pixel_stage_override = stage
    return dev.draw(pk)


def pixel_bytes(rt, bpp, x=2, y=1):
    return list(rt.bits[y, x * bpp:(x + 1) * bpp])


def every_pixel(rt, bpp):
    return {bytes(rt.bits[y, x * bpp:(x + 1) * bpp]) for y in range(4) for x in range(4)}


def half(h):
    return list(struct.pack("<H", h))


COLOURS = [(1.0, 0.5, 0.25, 0.75), (0.2, 0.4, 0.6, 0.0), (1.5, -2.0, 0.25, 1.0), (1.0, 0.5, 0.0, 0.3)]


def test_four_targets_four_formats():
    rts = targets([b"\0" * 4, b"\0" * 4, b"\0" * 8, b"\0" * 2])
    assert draw(rts, COLOURS) == 16
    # A8R8G8B8 (1, .5, .25, .75): B 64 (63.75+.5), G 128 (127.5+.5), R 255, A 191 (191.25+.5).
    assert every_pixel(rts[0], 4) == {bytes([64, 128, 255, 191])}
    # X8R8G8B8 (.2, .4, .6): B 153, G 102, R 51, X written as ones.
    assert every_pixel(rts[1], 4) == {bytes([153, 102, 51, 255])}
    # A16B16G16R16F: R 1.5 = 0x3E00, G −2 = 0xC000, B .25 = 0x3400, A 1 = 0x3C00 (no clamp).
    assert every_pixel(rts[2], 8) == {bytes(half(0x3E00) + half(0xC000) + half(0x3400) + half(0x3C00))}
    # R5G6B5 (1, .5, 0): R 31, G trunc(31.5 + .5) = 32, B 0 → 0xFC00.
    assert every_pixel(rts[3], 2) == {bytes(half(0xFC00))}


def test_per_target_write_masks():
    rts = targets([b"\x44\x33\x22\x11", b"\x44\x33\x22\x11", bytes(range(1, 9)), b"\0\0"])
    draw(rts, COLOURS, {D3DRS_COLORWRITEENABLE: 0xF, D3DRS_COLORWRITEENABLE1: 0x1,
                        D3DRS_COLORWRITEENABLE2: 0x0, D3DRS_COLORWRITEENABLE3: 0x6})
    assert pixel_bytes(rts[0], 4) == [64, 128, 255, 191]
    # RT1 red only: R 51 = 0x33 replaces 0x22, G and B keep 0x33 0x44, X becomes 0xFF.
    assert pixel_bytes(rts[1], 4) == [0x44, 0x33, 0x33, 0xFF]
    # RT2 mask 0: untouched.
    assert every_pixel(rts[2], 8) == {bytes(range(1, 9))}
    # RT3 green and blue: R keeps 0, G 32, B 0 → 0x0400.
    assert pixel_bytes(rts[3], 2) == half(0x0400)


def test_blending_per_target_against_its_own_pixel():
    # SRCALPHA / INVSRCALPHA with each slot's own alpha 0.5: result = (src + dst) / 2.
    rts = targets([b"\0\0\0\xff", b"\xff\xff\xff\x00", half(0x3C00) * 4, b"\0\0"])
    rs = {D3DRS_ALPHABLENDENABLE: 1, D3DRS_SRCBLEND: D3DBLEND_SRCALPHA, D3DRS_DESTBLEND: D3DBLEND_INVSRCALPHA}
    draw(rts, [(1.0, 0.5, 0.0, 0.5), (0.0, 0.0, 0.0, 0.5), (0.5, 0.0, 2.0, 0.5), (1.0, 1.0, 1.0, 0.5)], rs)
    # RT0 dst (0, 0, 0, 1): R .5 → 128, G .25 → 64, B 0, A .25 + .5 = .75 → 191.
    assert pixel_bytes(rts[0], 4) == [0, 64, 128, 191]
    # RT1 dst white (no alpha channel: Ad = 1): .5 → 128 on r, g, b.
    assert pixel_bytes(rts[1], 4) == [128, 128, 128, 255]
    # RT2 dst (1, 1, 1, 1): R .75 = 0x3A00, G .5 = 0x3800, B 1.5 = 0x3E00, A .75.
    assert pixel_bytes(rts[2], 8) == half(0x3A00) + half(0x3800) + half(0x3E00) + half(0x3A00)
    # RT3 dst black: .5 → R5 16, G6 32, B5 16 → 0x8410.
    assert pixel_bytes(rts[3], 2) == half(0x8410)


def test_a_slot_without_colour_is_not_written():
    rts = targets([b"\0" * 4, b"\x01\x02\x03\x04", b"\0" * 8, b"\0" * 2])
    draw(rts, [COLOURS[0], None, COLOURS[2]])
    assert pixel_bytes(rts[0], 4) == [64, 128, 255, 191]
    assert every_pixel(rts[1], 4) == {b"\x01\x02\x03\x04"}
    assert every_pixel(rts[3], 2) == {b"\0\0"}
    assert pixel_bytes(rts[2], 8) == half(0x3E00) + half(0xC000) + half(0x3400) + half(0x3C00)


def test_alpha_test_on_colour_0_discards_every_target():
    # Colour 0 alpha .75 → 191 and colour 1 alpha 0: ALPHAREF 0xC0 GREATER fails on 191
    # although other slots have alpha 1; nothing is written or counted.
    rts = targets([b"\0" * 4, b"\0" * 4, b"\0" * 8, b"\0" * 2])
    rs = {D3DRS_ALPHATESTENABLE: 1, D3DRS_ALPHAFUNC: D3DCMP_GREATER, D3DRS_ALPHAREF: 0xC0}
    assert draw(rts, COLOURS, rs) == 0
    assert all(not rt.bits.any() for rt in rts)
    rs[D3DRS_ALPHAREF] = 0xBE                        # 191 > 190: passes, all four written
    assert draw(rts, COLOURS, rs) == 16
    assert pixel_bytes(rts[3], 2) == half(0xFC00)


def test_fixed_function_writes_render_target_0_only():
    rts = targets([b"\0" * 4, b"\x01\x02\x03\x04", b"\x05" * 8, b"\x06\x07"])
    pk = dataclasses.replace(packet(COVER, TL_DECL, TL_STRIDE, TRIANGLELIST, 1, rts[0], snapshot(4, 4)),
                             render_targets=tuple(rts))
    assert RefDevice().draw(pk) == 16
    assert every_pixel(rts[0], 4) == {b"\xff\xff\xff\xff"}
    assert every_pixel(rts[1], 4) == {b"\x01\x02\x03\x04"}
    assert every_pixel(rts[2], 8) == {b"\x05" * 8}
    assert every_pixel(rts[3], 2) == {b"\x06\x07"}
