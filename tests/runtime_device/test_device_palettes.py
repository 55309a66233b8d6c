"""Texture palettes (SetPaletteEntries & co., D3D9 SDK "Texture Palettes", Wine's
test_set_palette) and the palette a draw's snapshot carries, through which P8 / A8P8
textures are read (on both devices)."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import D3D_OK, D3DERR_INVALIDCALL, D3DError
from pyd3d9.structs import PALETTEENTRY
from pyd3d9.testing import draw_up, vertices
from pyd3d9.texels import TexelCache
from device_test_helpers import capture_packets, present_params

F = np.float32


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


def ramp_palette(alpha=lambda i: 0xFF) -> list:
    return [PALETTEENTRY(i, 255 - i, i ^ 0x5A, alpha(i)) for i in range(256)]


def rows(entries) -> list:
    return [(e.peRed, e.peGreen, e.peBlue, e.peFlags) for e in entries]


def test_defaults(device):
    assert device.GetCurrentTexturePalette() == 0
    for n in (0, 7, 0xFFFF):
        assert rows(device.GetPaletteEntries(n)) == [(255, 255, 255, 255)] * 256


def test_round_trip_in_every_python_form(device):
    pal = ramp_palette()
    assert device.SetPaletteEntries(0, pal) == D3D_OK
    assert rows(device.GetPaletteEntries(0)) == rows(pal)
    table = np.array(rows(pal), np.uint8)[::-1]
    assert device.SetPaletteEntries(1, table) == D3D_OK
    assert rows(device.GetPaletteEntries(1)) == [tuple(map(int, r)) for r in table]
    assert device.SetPaletteEntries(0xFFFF, bytes(table.copy())) == D3D_OK
    assert rows(device.GetPaletteEntries(0xFFFF)) == rows(device.GetPaletteEntries(1))
    assert rows(device.GetPaletteEntries(0)) == rows(pal)        # palettes are independent
    assert device.SetCurrentTexturePalette(1) == D3D_OK and device.GetCurrentTexturePalette() == 1
    assert device.SetCurrentTexturePalette(0) == D3D_OK and device.GetCurrentTexturePalette() == 0
    assert rows(device.GetPaletteEntries(1)) == [tuple(map(int, r)) for r in table]


def test_bad_arguments(device):
    good = ramp_palette()
    for call, args in ((device.SetPaletteEntries, (0x10000, good)),
                       (device.GetPaletteEntries, (0x10000,)),
                       (device.SetCurrentTexturePalette, (0x10000,)),
                       (device.SetPaletteEntries, (0, None)),
                       (device.SetPaletteEntries, (0, good[:255])),
                       (device.SetPaletteEntries, (0, [(0, 0, 0, 256)] * 256)),
                       (device.SetPaletteEntries, (0, [(0, 0, 0)] * 256)),
                       (device.SetPaletteEntries, (0, bytes(1023))),
                       (device.SetPaletteEntries, (0, np.zeros((256, 4), np.float32))),
                       (device.SetPaletteEntries, (0, "palette"))):
        assert hr(call, *args) == D3DERR_INVALIDCALL
    assert device.GetCurrentTexturePalette() == 0
    assert rows(device.GetPaletteEntries(0)) == [(255, 255, 255, 255)] * 256


def test_alpha_needs_alphapalette(device):
    assert not device.GetDeviceCaps().TextureCaps & D3DPTEXTURECAPS_ALPHAPALETTE
    base = ramp_palette()
    device.SetPaletteEntries(0, base)
    translucent = ramp_palette(alpha=lambda i: 0xFF if i != 200 else 0x80)
    assert hr(device.SetPaletteEntries, 0, translucent) == D3DERR_INVALIDCALL
    assert rows(device.GetPaletteEntries(0)) == rows(base)      # unchanged
    device._caps.TextureCaps |= D3DPTEXTURECAPS_ALPHAPALETTE
    assert device.SetPaletteEntries(0, translucent) == D3D_OK
    assert device.GetPaletteEntries(0)[200].peFlags == 0x80


def test_not_state_block_state_and_reset_to_defaults(device):
    device.SetPaletteEntries(3, ramp_palette())
    block = device.CreateStateBlock(D3DSBT_ALL)
    device.BeginStateBlock()
    device.SetCurrentTexturePalette(3)                 # not recorded: the device changes
    recorded = device.EndStateBlock()
    assert device.GetCurrentTexturePalette() == 3
    device.SetCurrentTexturePalette(0)
    recorded.Apply()
    block.Apply()
    assert device.GetCurrentTexturePalette() == 0
    block.Release()
    recorded.Release()
    device.SetCurrentTexturePalette(3)
    device.Reset(present_params())
    assert device.GetCurrentTexturePalette() == 0
    assert rows(device.GetPaletteEntries(3)) == [(255, 255, 255, 255)] * 256


def _draw(device, packets):
    """One triangle over the back buffer (textures bound to samplers 1 and 2 sit behind the
    disabled stage 1); returns the snapshot its packet carried."""
    fvf = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
    tri = vertices(fvf, [(0, 0, 0.5, 1, 0xFFFFFFFF), (64, 0, 0.5, 1, 0xFFFFFFFF),
                         (0, 48, 0.5, 1, 0xFFFFFFFF)])
    count = len(packets)
    device.BeginScene()
    draw_up(device, D3DPT_TRIANGLELIST, tri, fvf)
    device.EndScene()
    assert len(packets) == count + 1
    return packets[-1].state


def test_the_snapshot_carries_the_current_palette(device):
    packets = capture_packets(device)
    s0 = _draw(device, packets)
    assert s0.palette.shape == (256, 4) and s0.palette.dtype == np.uint8
    assert not s0.palette.flags.writeable and (s0.palette == 0xFF).all()
    pal = ramp_palette()
    device.SetPaletteEntries(2, pal)                   # not the current one
    assert (_draw(device, packets).palette == 0xFF).all()
    device.SetCurrentTexturePalette(2)
    s2 = _draw(device, packets)
    assert s2.palette.tolist() == [list(r) for r in rows(pal)]
    assert _draw(device, packets) is s2                # nothing changed: the snapshot is reused
    device.SetPaletteEntries(2, ramp_palette()[::-1])
    s3 = _draw(device, packets)
    assert s3.palette[0].tolist() == [255, 0, 255 ^ 0x5A, 255]
    assert s2.palette[0].tolist() == [0, 255, 0x5A, 255]        # an older packet keeps its own


def test_p8_and_a8p8_textures_read_through_the_current_palette(device):
    pal = [PALETTEENTRY(0, 0, 0, 0xFF)] * 256
    pal[1] = PALETTEENTRY(0x11, 0x22, 0x33, 0xFF)
    pal[200] = PALETTEENTRY(0xAA, 0xBB, 0xCC, 0xFF)
    device.SetPaletteEntries(5, pal)
    device.SetCurrentTexturePalette(5)
    p8 = device.CreateTexture(2, 1, 1, 0, D3DFMT_P8, D3DPOOL_MANAGED, None)
    with p8.locked(0) as lr:
        lr.pBits[0, :2] = [1, 200]
    a8p8 = device.CreateTexture(1, 1, 1, 0, D3DFMT_A8P8, D3DPOOL_MANAGED, None)
    with a8p8.locked(0) as lr:
        lr.pBits[0, :2] = [200, 0x40]                 # index 200, alpha 0x40
    device.SetTexture(1, p8)
    device.SetTexture(2, a8p8)
    packets = capture_packets(device)
    state = _draw(device, packets)
    cache = TexelCache()
    p8_texels = cache.for_sampler(state.textures[1], state.ss[1], state.palette).faces[0][0]
    a8p8_texels = cache.for_sampler(state.textures[2], state.ss[2], state.palette).faces[0][0]
    unorm = lambda *b: [float(F(v / 255)) for v in b]    # noqa: E731
    assert p8_texels.tolist() == [[unorm(0x11, 0x22, 0x33, 0xFF), unorm(0xAA, 0xBB, 0xCC, 0xFF)]]
    assert a8p8_texels.tolist() == [[unorm(0xAA, 0xBB, 0xCC, 0x40)]]
    pal[200] = PALETTEENTRY(1, 2, 3, 0xFF)
    device.SetPaletteEntries(5, pal)                  # a new palette: the texels read anew
    state = _draw(device, packets)
    p8_texels = cache.for_sampler(state.textures[1], state.ss[1], state.palette).faces[0][0]
    assert p8_texels[0, 1].tolist() == unorm(1, 2, 3, 0xFF)


def test_palettized_formats_through_idirect3d9(d3d, devtype):
    from pyd3d9.errors import D3DERR_NOTAVAILABLE, D3DOK_NOAUTOGEN
    check = lambda usage, rtype, fmt: d3d.CheckDeviceFormat(   # noqa: E731
        0, devtype, D3DFMT_X8R8G8B8, usage, rtype, fmt)
    assert check(0, D3DRTYPE_TEXTURE, D3DFMT_P8) == D3D_OK
    assert check(0, D3DRTYPE_VOLUMETEXTURE, D3DFMT_A8P8) == D3D_OK
    assert check(0, D3DRTYPE_SURFACE, D3DFMT_P8) == D3DERR_NOTAVAILABLE
    assert check(D3DUSAGE_AUTOGENMIPMAP, D3DRTYPE_TEXTURE, D3DFMT_P8) == D3DOK_NOAUTOGEN
    assert check(D3DUSAGE_AUTOGENMIPMAP, D3DRTYPE_TEXTURE, D3DFMT_A8R8G8B8) == D3D_OK
