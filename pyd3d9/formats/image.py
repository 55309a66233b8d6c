"""Surfaces ↔ Pillow images, for PNG output (Present to file, D3DXSaveSurfaceToFile, test
artefacts) and for loading image files into textures.

A surface becomes an 8-bit image of what a sampler would read (:func:`.pack.unpack_rgba`),
quantized by the UNORM rule: values outside [0, 1] (float formats, signed bump formats) are
clamped, not tone-mapped.  Formats with alpha give RGBA images, the others RGB.  Depth formats
show their depth as grey.
"""

from __future__ import annotations

import os

import numpy as np
from PIL import Image

from .descriptors import format_info
from .pack import unpack_rgba
from .unorm import float_to_unorm, unorm_to_float

__all__ = ["surface_to_image", "image_to_rgba", "save_png"]


def surface_to_image(fmt: int, bits, width: int, height: int) -> Image.Image:
    """A Pillow image (RGBA if the format has alpha, else RGB) of the top-left pixels of `bits`."""
    rgba8 = float_to_unorm(unpack_rgba(fmt, bits, width, height), 8).astype(np.uint8)
    if format_info(fmt).has_alpha:
        return Image.fromarray(rgba8, "RGBA")
    return Image.fromarray(np.ascontiguousarray(rgba8[..., :3]), "RGB")


def image_to_rgba(image: Image.Image) -> np.ndarray:
    """float32 ``(h, w, 4)`` RGBA of a Pillow image: 8-bit channels / 255, 16-bit grey / 65535,
    32-bit float grey as is; images without alpha get a = 1."""
    if image.mode in ("I;16", "I;16B", "I;16L", "I"):
        grey = np.asarray(image, dtype=np.float64)
        return _grey(unorm_to_float(np.clip(grey, 0, 65535), 16))
    if image.mode == "F":
        return _grey(np.asarray(image, dtype=np.float32))
    return unorm_to_float(np.asarray(image.convert("RGBA")), 8)


def _grey(values: np.ndarray) -> np.ndarray:
    out = np.ones(values.shape + (4,), dtype=np.float32)
    out[..., :3] = values[..., None]
    return out


def save_png(path: str | os.PathLike, fmt: int, bits, width: int, height: int) -> None:
    """Write the top-left `width` × `height` pixels of `bits` to a PNG file."""
    surface_to_image(fmt, bits, width, height).save(os.fspath(path), format="PNG")
