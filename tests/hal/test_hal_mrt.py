"""Render-target slots (contract §8.6): a pixel stage producing a colour per slot writes
every bound target through the same output merger — each with its own COLORWRITEENABLEn
mask, its own format and blending against its own pixels.  The pixel stage is injected
through `HalDevice.pixel_stage_override`; the fixed-function stage writes target 0 only.
Expected bytes come from `pyd3d9.formats` (pack/unpack) and float32 blend formulas."""

import numpy as np
import pytest

from packets_hal import TL, argb, packet, state, surface
from pyd3d9.constants import (D3DBLEND_INVSRCALPHA, D3DBLEND_SRCALPHA, D3DRS_ALPHABLENDENABLE,
                              D3DRS_COLORWRITEENABLE, D3DRS_COLORWRITEENABLE1,
                              D3DRS_COLORWRITEENABLE2, D3DRS_COLORWRITEENABLE3,
                              D3DRS_DESTBLEND, D3DRS_SRCBLEND)
from pyd3d9.formats import pack_rgba, unpack_rgba
from pyd3d9.hal.device import HalDevice
from test_hal_tlclip import covered

W = H = 12
FORMATS = (21, 23, 113, 116)           # A8R8G8B8, R5G6B5, A16B16G16R16F, A32B32G32R32F
COLOURS = np.array([(1.0, 0.5, 0.25, 0.75), (0.2, 0.4, 0.6, 0.8), (0.125, -0.5, 2.0, 0.5),
                    (0.1, 0.2, 0.3, 0.4)], np.float32)
BACKGROUND = np.array([(0.0, 0.2, 1.0, 0.6), (1.0, 0.0, 0.0, 1.0), (0.5, 0.25, 0.75, 0.25),
                       (0.3, 0.6, 0.9, 0.5)], np.float32)
TRI = [(0.0, 0.0), (10.0, 0.0), (0.0, 9.0)]


def _targets():
    out = []
    for fmt, bg in zip(FORMATS, BACKGROUND):
        mem = surface(fmt, W, H)
        bits = pack_rgba(fmt, np.tile(bg, (H, W, 1)))
        mem.bits[:, :bits.shape[1]] = bits
        out.append(mem)
    return tuple(out)


def _draw(rs, override=None):
    targets = _targets()
    dev = HalDevice()
    dev.pixel_stage_override = override
    verts = [(x, y, 0.5, 1.0, argb(255, 10, 20, 30)) for x, y in TRI]
    n = dev.draw(packet(4, 1, state(W, H, {7: 0, **rs}), targets[0], verts=verts, elements=TL,
                        render_targets=targets))
    return n, targets


def four_colours(layout, values, ddx=None, ddy=None):
    n = values.shape[0]
    return [np.tile(c, (n, 1)) for c in COLOURS]


def _expect(slot, mask, blend=False):
    """The expected target `slot` bytes: covered pixels take the slot colour (blended with
    SRCALPHA / INVSRCALPHA when asked) in the channels `mask` enables."""
    fmt = FORMATS[slot]
    dst = unpack_rgba(fmt, pack_rgba(fmt, BACKGROUND[slot][None, None]), 1, 1)[0, 0].astype(np.float32)
    src = COLOURS[slot]
    new = src * src[3] + dst * (np.float32(1) - src[3]) if blend else src
    out = dst.copy()
    for c, bit in enumerate((1, 2, 4, 8)):
        if mask & bit:
            out[c] = new[c]
    pixel = pack_rgba(fmt, out[None, None].astype(np.float32))
    background = pack_rgba(fmt, BACKGROUND[slot][None, None])
    img = np.tile(background, (H, W))
    bpp = pixel.shape[1]
    for x, y in covered(TRI):
        img[y, x * bpp:(x + 1) * bpp] = pixel[0]
    return img


def _bytes(mem):
    bpp = {21: 4, 23: 2, 113: 8, 116: 16}[mem.format]
    return mem.bits[:, :W * bpp]


def test_four_targets_get_four_colours():
    n, targets = _draw({}, four_colours)
    assert n == len(covered(TRI)) > 20
    for slot in range(4):
        assert np.array_equal(_bytes(targets[slot]), _expect(slot, 0xF)), slot


def test_per_target_write_masks():
    masks = (0x5, 0x3, 0x8, 0x0)
    rs = {D3DRS_COLORWRITEENABLE: masks[0], D3DRS_COLORWRITEENABLE1: masks[1],
          D3DRS_COLORWRITEENABLE2: masks[2], D3DRS_COLORWRITEENABLE3: masks[3]}
    _, targets = _draw(rs, four_colours)
    for slot in range(4):
        assert np.array_equal(_bytes(targets[slot]), _expect(slot, masks[slot])), slot


def test_blending_per_target():
    rs = {D3DRS_ALPHABLENDENABLE: 1, D3DRS_SRCBLEND: D3DBLEND_SRCALPHA,
          D3DRS_DESTBLEND: D3DBLEND_INVSRCALPHA}
    _, targets = _draw(rs, four_colours)
    for slot in range(4):
        assert np.array_equal(_bytes(targets[slot]), _expect(slot, 0xF, blend=True)), slot


def test_slots_without_colour_are_not_written():
    def only_two(layout, values, ddx=None, ddy=None):
        return [None, None, np.tile(COLOURS[2], (values.shape[0], 1)), None]
    _, targets = _draw({}, only_two)
    untouched = _targets()
    for slot in (0, 1, 3):
        assert np.array_equal(targets[slot].bits, untouched[slot].bits)
    assert np.array_equal(_bytes(targets[2]), _expect(2, 0xF))


def test_fixed_function_writes_target_zero_only():
    _, targets = _draw({})
    untouched = _targets()
    for slot in (1, 2, 3):
        assert np.array_equal(targets[slot].bits, untouched[slot].bits)
    img = targets[0].bits.view("<u4").reshape(H, W)
    assert {(x, y) for y in range(H) for x in range(W) if img[y, x] == argb(255, 10, 20, 30)} == covered(TRI)


def test_override_sees_the_varyings_of_each_fragment():
    """Position columns are (pixel x, pixel y, depth, w); colour 0 the vertex colour."""
    seen = []

    def record(layout, values, ddx=None, ddy=None):
        seen.append((layout, values.copy()))
        return four_colours(layout, values)
    _draw({}, record)
    layout, values = seen[0]
    # the triangle runs in 2×2 quads (contract §10): covered pixels and their quad helpers
    quads = {(x & ~1, y & ~1) for x, y in covered(TRI)}
    helpers_too = {(qx + dx, qy + dy) for qx, qy in quads for dx in (0, 1) for dy in (0, 1)}
    assert {(int(x), int(y)) for x, y in values[:, 0:2]} == helpers_too
    # a constant interpolates to itself within the float32 rounding of the weighted sum
    assert np.allclose(values[:, 2], 0.5, rtol=0, atol=2 ** -22)
    assert np.allclose(values[:, 3], 1.0, rtol=0, atol=2 ** -22)
    want = np.array([10, 20, 30, 255], np.float32) / np.float32(255)
    assert np.allclose(values[:, layout.slice("COLOR", 0)], want, rtol=0, atol=2 ** -22)


@pytest.mark.parametrize("slot", [1, 2, 3])
def test_unbound_slots_are_skipped(slot):
    targets = list(_targets())
    targets[slot] = None
    dev = HalDevice()
    dev.pixel_stage_override = four_colours
    verts = [(x, y, 0.5, 1.0, 0xFFFFFFFF) for x, y in TRI]
    dev.draw(packet(4, 1, state(W, H, {7: 0}), targets[0], verts=verts, render_targets=tuple(targets)))
    for s in range(4):
        if s != slot:
            assert np.array_equal(_bytes(targets[s]), _expect(s, 0xF))
