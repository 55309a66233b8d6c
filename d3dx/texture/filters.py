"""D3DX image filters: the weights of NONE, POINT, LINEAR, TRIANGLE and BOX, and resampling.

Every filter is separable, so resampling an image of n texels to m along an axis is a matrix
product with an m × n weight matrix (:func:`axis_weights`); a 2D or 3D resample applies one
matrix per axis, in float64, and the caller rounds once when it packs the result.  With
s = n / m source texels per destination texel and destination texel i centred at source
position c = (i + ½)·s:

* NONE: no scaling; texel i copies source texel i, and texels beyond the source are
  transparent black (the D3DX documentation's words).
* POINT: source texel ⌊c⌋.
* LINEAR: the two source texels around c − ½, weights by distance (bilinear).
* TRIANGLE: a tent of radius r = max(s, 1) centred at c; source texel j weighs
  1 − |j + ½ − c| / r, weights normalised to sum 1.
* BOX: each source texel weighs the length of its overlap with [i·s, (i+1)·s), over s; for
  a halving, the mean of each 2 × 2 (2 × 2 × 2) block.

Taps that fall outside the image wrap around, as D3DX's filters do unless
D3DX_FILTER_MIRROR_U/V/W asks for mirroring on that axis (texel −1 is texel 0, n is n − 1).
D3DX_FILTER_DITHER and DITHER_DIFFUSION are accepted and do not change the result: the
filtered value is rounded to the nearest representable value, which is what dithering
averages to (a documented choice, so results are reproducible; docs/d3dx-texture.md).
SRGB_IN decodes the source from sRGB before filtering and SRGB_OUT encodes the result.
"""

from __future__ import annotations

import math

import numpy as np

from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import linear_to_srgb, srgb_to_linear

from .constants import (D3DX_DEFAULT, D3DX_FILTER_BOX, D3DX_FILTER_DITHER,
                        D3DX_FILTER_DITHER_DIFFUSION, D3DX_FILTER_LINEAR, D3DX_FILTER_MIRROR,
                        D3DX_FILTER_MIRROR_U, D3DX_FILTER_MIRROR_V, D3DX_FILTER_MIRROR_W,
                        D3DX_FILTER_NONE, D3DX_FILTER_POINT, D3DX_FILTER_SRGB,
                        D3DX_FILTER_SRGB_IN, D3DX_FILTER_SRGB_OUT, D3DX_FILTER_TRIANGLE,
                        D3DX_SKIP_DDS_MIP_LEVELS_MASK, D3DX_SKIP_DDS_MIP_LEVELS_SHIFT)

__all__ = ["check_filter", "axis_weights", "resample", "skip_mip_levels"]

_FLAG_BITS = (D3DX_FILTER_MIRROR | D3DX_FILTER_DITHER | D3DX_FILTER_DITHER_DIFFUSION
              | D3DX_FILTER_SRGB
              | (D3DX_SKIP_DDS_MIP_LEVELS_MASK << D3DX_SKIP_DDS_MIP_LEVELS_SHIFT))
_KINDS = (D3DX_FILTER_NONE, D3DX_FILTER_POINT, D3DX_FILTER_LINEAR, D3DX_FILTER_TRIANGLE,
          D3DX_FILTER_BOX)


def check_filter(where: str, name: str, value, default: int) -> int:
    """`value` as a valid filter DWORD (D3DX_DEFAULT → `default`); else D3DERR_INVALIDCALL."""
    if not isinstance(value, int) or isinstance(value, bool):
        raise InvalidCallError(f"{where}: {name} must be a D3DX_FILTER DWORD, got {value!r}")
    if value == D3DX_DEFAULT:
        return default
    if (value & 0xFFFF) not in _KINDS or value & ~(_FLAG_BITS | 0xFFFF):
        raise InvalidCallError(f"{where}: {name} 0x{value:08X} is not a D3DX_FILTER value "
                               f"(NONE, POINT, LINEAR, TRIANGLE or BOX, with MIRROR/DITHER/SRGB "
                               f"flags)")
    return value


def skip_mip_levels(value: int) -> int:
    """The D3DX_SKIP_DDS_MIP_LEVELS count packed into a MipFilter."""
    return (value >> D3DX_SKIP_DDS_MIP_LEVELS_SHIFT) & D3DX_SKIP_DDS_MIP_LEVELS_MASK


def _address(j: int, n: int, mirror: bool) -> int:
    if mirror:
        period = 2 * n
        j %= period
        return j if j < n else period - 1 - j
    return j % n


def axis_weights(kind: int, n: int, m: int, mirror: bool) -> np.ndarray:
    """The m × n float64 weight matrix of filter `kind` from n source texels to m."""
    w = np.zeros((m, n), dtype=np.float64)
    s = n / m
    for i in range(m):
        c = (i + 0.5) * s
        if kind == D3DX_FILTER_NONE:
            if i < n:
                w[i, i] = 1.0
        elif kind == D3DX_FILTER_POINT:
            w[i, min(int(math.floor(c)), n - 1)] = 1.0
        elif kind == D3DX_FILTER_LINEAR:
            p = c - 0.5
            j0 = math.floor(p)
            f = p - j0
            w[i, _address(j0, n, mirror)] += 1.0 - f
            w[i, _address(j0 + 1, n, mirror)] += f
        elif kind == D3DX_FILTER_TRIANGLE:
            r = max(s, 1.0)
            row = {}
            for j in range(math.floor(c - r - 0.5), math.ceil(c + r + 0.5) + 1):
                weight = 1.0 - abs(j + 0.5 - c) / r
                if weight > 0.0:
                    k = _address(j, n, mirror)
                    row[k] = row.get(k, 0.0) + weight
            total = sum(row.values())
            for k, weight in row.items():
                w[i, k] = weight / total
        elif kind == D3DX_FILTER_BOX:
            lo, hi = i * s, (i + 1) * s
            for j in range(math.floor(lo), min(math.ceil(hi), n)):
                w[i, j] = (min(hi, j + 1) - max(lo, j)) / s
        else:
            raise InvalidCallError(f"filter kind {kind} is not a D3DX_FILTER value")
    return w


def resample(rgba: np.ndarray, size: tuple[int, int, int], filter: int) -> np.ndarray:
    """Float RGBA ``(d, h, w, 4)`` resampled to ``size`` = (d', h', w') by `filter` (float64)."""
    src = np.asarray(rgba, dtype=np.float64)
    if filter & D3DX_FILTER_SRGB_IN:
        src = np.concatenate([srgb_to_linear(src[..., :3]).astype(np.float64), src[..., 3:]],
                             axis=-1)
    kind = filter & 0xFFFF
    d, h, w = size
    if (d, h, w) != src.shape[:3] or kind == D3DX_FILTER_NONE:
        wx = axis_weights(kind, src.shape[2], w, bool(filter & D3DX_FILTER_MIRROR_U))
        wy = axis_weights(kind, src.shape[1], h, bool(filter & D3DX_FILTER_MIRROR_V))
        wz = axis_weights(kind, src.shape[0], d, bool(filter & D3DX_FILTER_MIRROR_W))
        src = np.einsum("zk,yj,xi,kjic->zyxc", wz, wy, wx, src, optimize=True)
    if filter & D3DX_FILTER_SRGB_OUT:
        src = np.concatenate([linear_to_srgb(np.clip(src[..., :3], 0.0, 1.0)).astype(np.float64),
                              src[..., 3:]], axis=-1)
    return src
