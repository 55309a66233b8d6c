"""Helpers of the effect tests: create an effect from text, read float32 values exactly."""

import struct

import numpy as np

from d3dx import D3DXCreateEffect


def make(dev, src, pool=None, flags=0):
    """The effect of `src` on `dev` (the creation's warning buffer must be empty)."""
    effect, errors = D3DXCreateEffect(dev, src, None, None, flags, pool)
    assert errors is None
    return effect


def f32(x) -> float:
    """x rounded to float32, as a Python float."""
    return float(np.float32(x))


def bits(f) -> int:
    return struct.unpack("<I", struct.pack("<f", np.float32(f)))[0]


def inv255(k: int) -> float:
    """k * (1.0f / 255.0f) in float arithmetic (D3DX's colour fixup)."""
    return float(np.float32(k) * (np.float32(1.0) / np.float32(255.0)))
