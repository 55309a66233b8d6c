"""Scenes with exactly known pixels, checked on each device (not only REF == HAL)."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.testing import draw_up, render_on, vertices

RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
BLACK = 0xFF000000


def _tri(dev, rows, pt=D3DPT_TRIANGLELIST):
    draw_up(dev, pt, vertices(RHW_DIFFUSE, rows), RHW_DIFFUSE)


def test_top_left_rule_square(devtype):
    """The square (0,0)-(5,5) as two triangles covers 25 pixels, 15 + 10 (spec §6)."""
    def scene(dev):
        _tri(dev, [(0, 0, 0, 1, 0xFFFF0000), (5, 0, 0, 1, 0xFFFF0000), (5, 5, 0, 1, 0xFFFF0000)])
        _tri(dev, [(0, 5, 0, 1, 0xFF00FF00), (0, 0, 0, 1, 0xFF00FF00), (5, 5, 0, 1, 0xFF00FF00)])
    img = render_on(devtype, scene, width=8, height=8, depth=None)
    red = (img.rgba == [255, 0, 0, 255]).all(axis=2)
    green = (img.rgba == [0, 255, 0, 255]).all(axis=2)
    ys, xs = np.mgrid[0:8, 0:8]
    assert red.sum() == 15 and green.sum() == 10
    assert (red == ((xs < 5) & (ys < 5) & (xs >= ys))).all()
    assert (green == ((xs < 5) & (ys < 5) & (xs < ys))).all()


def test_gouraud_pixel_value(devtype):
    """At pixel (2, 2) of (0,0) red, (8,0) green, (0,8) blue the weights are 1/2, 1/4, 1/4:
    R = 0.5 → 128, G = B = 0.25 → 64 (UNORM rule: ×255, +0.5, truncate)."""
    def scene(dev):
        _tri(dev, [(0, 0, 0, 1, 0xFFFF0000), (8, 0, 0, 1, 0xFF00FF00), (0, 8, 0, 1, 0xFF0000FF)])
    img = render_on(devtype, scene, width=8, height=8, depth=None)
    assert img.pixel(2, 2) == 0xFF804040
    assert img.pixel(0, 0) == 0xFFFF0000


def test_perspective_correct_pixel(devtype):
    """rhw 1 at v0 and 1/3 at v1, v2: at pixel (2, 2) the linear weights (1/2, 1/4, 1/4)
    become (1/2, 1/12, 1/12) / (2/3) = (3/4, 1/8, 1/8): R = 0.75 → 191, G = B = 0.125 → 32."""
    def scene(dev):
        _tri(dev, [(0, 0, 0, 1, 0xFFFF0000), (8, 0, 0, 1 / 3, 0xFF00FF00), (0, 8, 0, 1 / 3, 0xFF0000FF)])
    img = render_on(devtype, scene, width=8, height=8, depth=None)
    assert img.pixel(2, 2) == 0xFFBF2020


def test_clear_colour_bytes(devtype):
    """A8R8G8B8 stores B, G, R, A."""
    img = render_on(devtype, lambda dev: None, width=4, height=2, clear=0x80112233)
    assert img.raw[1, 4:8].tobytes() == bytes([0x33, 0x22, 0x11, 0x80])


def test_flat_shading_first_vertex(devtype):
    def scene(dev):
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        _tri(dev, [(0, 0, 0, 1, 0xFF123456), (8, 0, 0, 1, 0xFFFFFFFF), (0, 8, 0, 1, 0xFF000000)])
    img = render_on(devtype, scene, width=8, height=8, depth=None)
    assert img.pixel(1, 1) == img.pixel(5, 1) == img.pixel(1, 5) == 0xFF123456


@pytest.mark.parametrize("lastpixel,expected", [(0, [1, 2, 3, 4, 5]), (1, [1, 2, 3, 4, 5, 6])])
def test_line_last_pixel(devtype, lastpixel, expected):
    def scene(dev):
        dev.SetRenderState(D3DRS_LASTPIXEL, lastpixel)
        _tri(dev, [(1, 1, 0, 1, 0xFFFFFFFF), (6, 1, 0, 1, 0xFFFFFFFF)], D3DPT_LINELIST)
    img = render_on(devtype, scene, width=8, height=3, depth=None)
    lit = [x for x in range(8) if img.pixel(x, 1) == 0xFFFFFFFF]
    assert lit == expected
    assert all(img.pixel(x, y) == BLACK for x in range(8) for y in (0, 2))


def test_point_size_two_covers_2x2(devtype):
    def scene(dev):
        dev.SetRenderState(D3DRS_POINTSIZE, 2.0)
        _tri(dev, [(4, 4, 0, 1, 0xFFFFFFFF)], D3DPT_POINTLIST)
    img = render_on(devtype, scene, width=8, height=8, depth=None)
    lit = {(x, y) for y in range(8) for x in range(8) if img.pixel(x, y) == 0xFFFFFFFF}
    assert lit == {(3, 3), (4, 3), (3, 4), (4, 4)}


def test_default_cull_drops_counter_clockwise(devtype):
    def scene(dev):
        _tri(dev, [(0, 0, 0, 1, 0xFFFFFFFF), (0, 8, 0, 1, 0xFFFFFFFF), (8, 0, 0, 1, 0xFFFFFFFF)])
    img = render_on(devtype, scene, width=8, height=8, depth=None)
    assert (img.rgba == [0, 0, 0, 255]).all()
