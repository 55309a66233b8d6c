"""The alpha test on a floating-point render target compares the unclamped float alpha with
ALPHAREF / 255 (contract §8.1, pyd3d9/alpha_test.py); on an 8-bit target alpha saturates first."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DCMP_EQUAL, D3DCMP_GREATER, D3DCMP_NOTEQUAL, D3DDEVTYPE_HAL,
                              D3DDEVTYPE_REF, D3DFMT_A32B32G32R32F, D3DFMT_A8R8G8B8,
                              D3DRS_ALPHAFUNC, D3DRS_ALPHAREF, D3DRS_ALPHATESTENABLE)
from sd_helpers import clip_quad, draw_strip, render, shaders

DEVICES = pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
XYZ_DIFFUSE = 0x42          # D3DFVF_XYZ | D3DFVF_DIFFUSE
VS = "vs_2_0\ndcl_position v0\nmov oPos, v0\n"


def _drawn(devtype, fmt, alpha, func, ref) -> np.ndarray:
    """Per pixel of an 8×8 target cleared to black: did the green quad of `alpha` pass?"""
    ps = f"ps_2_0\ndef c0, 0, 1, 0, {alpha}\nmov oC0, c0\n"

    def scene(dev, keep):
        shaders(dev, keep, VS, ps)
        dev.SetRenderState(D3DRS_ALPHATESTENABLE, 1)
        dev.SetRenderState(D3DRS_ALPHAFUNC, func)
        dev.SetRenderState(D3DRS_ALPHAREF, ref)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    words = render(scene, devtype, fmt=fmt)[0]
    if fmt == D3DFMT_A32B32G32R32F:
        green = words.view(np.float32).reshape(8, 8, 4)[:, :, 1]
        return green == np.float32(1.0)
    return (words & 0xFF00) == 0xFF00


@DEVICES
@pytest.mark.parametrize("alpha, func, ref, passes", [
    (1.5, D3DCMP_EQUAL, 255, False),       # 1.5 ≠ 1.0: unclamped
    (1.5, D3DCMP_NOTEQUAL, 255, True),
    (1.5, D3DCMP_GREATER, 255, True),
    (1.0, D3DCMP_EQUAL, 255, True),
    (0.5, D3DCMP_EQUAL, 128, False),       # 0.5 < 128/255: no 8-bit rounding on a float target
    (-0.5, D3DCMP_GREATER, 0, False),      # negative alpha stays negative
])
def test_float_target_compares_float_alpha(devtype, alpha, func, ref, passes):
    drawn = _drawn(devtype, D3DFMT_A32B32G32R32F, alpha, func, ref)
    assert drawn.all() if passes else not drawn.any()


@DEVICES
@pytest.mark.parametrize("alpha, func, ref", [
    (1.5, D3DCMP_EQUAL, 255),              # saturates to 1.0, unorm8 255
    (0.5, D3DCMP_EQUAL, 128),              # trunc(0.5·255 + 0.5) = 128
])
def test_8_bit_target_compares_unorm8_alpha(devtype, alpha, func, ref):
    assert _drawn(devtype, D3DFMT_A8R8G8B8, alpha, func, ref).all()
