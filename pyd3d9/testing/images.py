"""PNG output for the harness: the two pictures and a heat map of where they differ."""

from __future__ import annotations

import os

import numpy as np
from PIL import Image


def save_rgba_png(path: str | os.PathLike, rgba: np.ndarray) -> str:
    """Write an (h, w, 4) uint8 RGBA array as a PNG; return the path written."""
    path = os.fspath(path)
    Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), "RGBA").save(path, format="PNG")
    return path


def heat_map(a: np.ndarray, b: np.ndarray, differs: np.ndarray) -> np.ndarray:
    """An opaque RGBA picture of where `a` and `b` (8-bit RGBA) differ.

    Equal pixels show the first picture's luminance dimmed to a quarter, so the scene stays
    recognisable; differing pixels (`differs`, an (h, w) bool mask, which may include pixels
    whose raw bytes differ below 8-bit resolution) glow from yellow (a difference of 0–1
    steps) to red (the largest difference in the image).
    """
    diff = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=2)
    luminance = (a[..., :3].astype(np.uint16).sum(axis=2) // 12).astype(np.uint8)
    out = np.empty(a.shape[:2] + (4,), dtype=np.uint8)
    out[..., 0] = out[..., 1] = out[..., 2] = luminance
    out[..., 3] = 255
    if differs.any():
        peak = max(int(diff.max()), 1)
        heat = diff[differs].astype(np.float64) / peak
        out[differs, 0] = 255
        out[differs, 1] = np.round(255 * (1.0 - heat)).astype(np.uint8)
        out[differs, 2] = 0
    return out
