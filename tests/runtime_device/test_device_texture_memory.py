"""Texture memory as draws see it, on both devices: draws, Clear and Present bump the
generations of what they write; the decoded texels a sampler reads (pyd3d9.texels) follow a
rewrite between draws and are decoded once for a texture that does not change.

The draws here bind the texture to sampler 1 while stage 1 is disabled (its default), so
they pass the runtime's checks whatever the texture stages implement; the packets the
backend receives are captured and read through a TexelCache, as a sampler reads them."""

from __future__ import annotations

import numpy as np
import pytest

import pyd3d9.texels as texels
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.texels import TexelCache
from pyd3d9.testing import draw_up, vertices
from device_test_helpers import capture_packets

F = np.float32
FVF = D3DFVF_XYZRHW | D3DFVF_DIFFUSE


def fill_viewport(device, color: int, w: int = 64, h: int = 48) -> None:
    """Two pretransformed triangles covering a w × h target in one colour."""
    quad = [(0, 0, 0.5, 1, color), (w, 0, 0.5, 1, color), (0, h, 0.5, 1, color),
            (w, 0, 0.5, 1, color), (w, h, 0.5, 1, color), (0, h, 0.5, 1, color)]
    device.SetRenderState(D3DRS_ZENABLE, 0)
    device.SetRenderState(D3DRS_LIGHTING, 0)
    device.BeginScene()
    draw_up(device, D3DPT_TRIANGLELIST, vertices(FVF, quad), FVF)
    device.EndScene()


@pytest.fixture
def decodes(monkeypatch):
    """The calls of texels.decode_levels (each one a full decode of a texture)."""
    calls = []
    real = texels.decode_levels
    monkeypatch.setattr(texels, "decode_levels", lambda *a: calls.append(a) or real(*a))
    return calls


def sampled(cache: TexelCache, packet, sampler: int = 1):
    s = packet.state
    return cache.for_sampler(s.textures[sampler], s.ss[sampler], s.palette)


def test_a_draw_bumps_its_render_targets_and_depth_surface_only(device):
    rt_tex = device.CreateTexture(4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8,
                                  D3DPOOL_DEFAULT, None)
    level = rt_tex.GetSurfaceLevel(0)
    bound = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    back = device.GetBackBuffer(0, 0, 0)
    depth = device.GetDepthStencilSurface()
    device.SetTexture(1, bound)
    device.SetRenderTarget(0, level)
    before = (level.memory.generation, depth.memory.generation, back.memory.generation,
              bound.memory.levels[0][0].generation)
    fill_viewport(device, 0xFF00FF00, 4, 4)
    assert level.memory.bits[0, :4].tolist() == [0, 255, 0, 255]        # it drew
    after = (level.memory.generation, depth.memory.generation, back.memory.generation,
             bound.memory.levels[0][0].generation)
    assert after == (before[0] + 1, before[1] + 1, before[2], before[3])
    for obj in (level, back, depth):
        obj.Release()


def test_clear_and_present_bump_what_they_write(device):
    back = device.GetBackBuffer(0, 0, 0)
    depth = device.GetDepthStencilSurface()
    g_back, g_depth = back.memory.generation, depth.memory.generation
    device.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    assert (back.memory.generation, depth.memory.generation) == (g_back, g_depth + 1)
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF102030, 1.0, 0)
    assert (back.memory.generation, depth.memory.generation) == (g_back + 1, g_depth + 1)
    front = device._swapchains[0].front
    g_front = front.generation
    device.Present(None, None, None, None)
    assert front.generation == g_front + 1
    dst = device.CreateOffscreenPlainSurface(64, 48, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    device.GetFrontBufferData(0, dst)
    assert dst.memory.generation == 1
    assert dst.memory.bits[0, :4].tolist() == [0x30, 0x20, 0x10, 0xFF]
    for obj in (back, depth, dst):
        obj.Release()


def test_a_texture_drawn_into_is_decoded_again_by_the_next_draw(device, decodes):
    tex = device.CreateTexture(4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8,
                               D3DPOOL_DEFAULT, None)
    level = tex.GetSurfaceLevel(0)
    back = device.GetBackBuffer(0, 0, 0)
    packets = capture_packets(device)
    cache = TexelCache()
    seen = []
    for color, rgba in ((0xFFFF0000, [1, 0, 0, 1]), (0xFF0000FF, [0, 0, 1, 1])):
        device.SetTexture(1, None)
        device.SetRenderTarget(0, level)
        fill_viewport(device, color, 4, 4)              # render to the texture
        device.SetRenderTarget(0, back)
        device.SetTexture(1, tex)
        fill_viewport(device, 0xFF808080)               # a draw that has it bound
        image = sampled(cache, packets[-1])
        assert image.faces[0][0][2, 3].tolist() == rgba
        seen.append(image)
    assert seen[0] is not seen[1] and len(decodes) == 2
    level.Release()
    back.Release()


def test_a_static_texture_is_decoded_once_across_many_draws(device, decodes):
    tex = device.CreateTexture(2, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    with tex.locked(0) as lr:
        lr.pBits[0, :4] = [255, 0, 0, 255]              # texel (0, 0): blue
    device.SetTexture(1, tex)
    packets = capture_packets(device)
    cache = TexelCache()
    for _ in range(25):
        fill_viewport(device, 0xFF000000)
    images = {id(sampled(cache, p)) for p in packets}
    assert len(packets) == 25 and len(images) == 1 and len(decodes) == 1
    assert sampled(cache, packets[0]).faces[0][0][0, 0].tolist() == [0, 0, 1, 1]
    tex.LockRect(0, None, D3DLOCK_READONLY)              # reading changes nothing
    tex.UnlockRect(0)
    fill_viewport(device, 0xFF000000)
    assert sampled(cache, packets[-1]) is sampled(cache, packets[0]) and len(decodes) == 1
    with tex.locked(0, (1, 1, 2, 2)) as lr:              # texel (1, 1): green
        lr.pBits[0, :4] = [0, 255, 0, 255]
    fill_viewport(device, 0xFF000000)
    image = sampled(cache, packets[-1])
    assert len(decodes) == 2
    assert image.faces[0][0][1, 1].tolist() == [0, 1, 0, 1]
    assert image.faces[0][0][0, 0].tolist() == [0, 0, 1, 1]


def test_a_draw_rebuilds_the_sublevels_of_a_bound_autogen_texture(device):
    tex = device.CreateTexture(4, 4, 0, D3DUSAGE_AUTOGENMIPMAP | D3DUSAGE_RENDERTARGET,
                               D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT, None)
    level = tex.GetSurfaceLevel(0)
    back = device.GetBackBuffer(0, 0, 0)
    packets = capture_packets(device)
    device.SetRenderTarget(0, level)
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF346798, 1.0, 0)
    fill_viewport(device, 0xFF00FF00, 2, 4)             # left half green, by a draw
    device.SetRenderTarget(0, back)
    device.SetTexture(1, tex)
    hidden = tex._memory.levels[0]
    assert hidden[1].bits.sum() == 0                     # nothing rebuilt yet
    fill_viewport(device, 0xFF000000)
    # rebuilt before the backend read the packet: level 1 = box of level 0
    assert packets[-1].state.textures[1] is tex._memory
    assert hidden[1].bits.reshape(2, 2, 4)[0].tolist() == [[0, 255, 0, 255], [0x98, 0x67, 0x34, 255]]
    # level 2, bytes B, G, R, A: (0 + 0x98)/2, (0xFF + 0x67)/2, (0 + 0x34)/2
    assert hidden[2].bits.reshape(4).tolist() == [0x4C, 0xB3, 0x1A, 255]
    g = [m.generation for m in hidden]
    fill_viewport(device, 0xFF000000)                    # level 0 unchanged: no rebuild
    assert [m.generation for m in hidden] == g
    level.Release()
    back.Release()
