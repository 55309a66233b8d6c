"""Decoded texture levels for the samplers, decoded once per content of the memory.

Both samplers (`pyd3d9/ref/sampler.py`, `pyd3d9/hal/sampler.py`) read texels as float32
RGBA; decoding the surface bytes through :mod:`pyd3d9.formats` for every draw would cost far
more than most draws.  :class:`TexelCache` keeps the decoded levels of each
:class:`~pyd3d9.memory.TextureMemory` and decodes again only when a level changed.

Whether a level changed is its memory `generation` (:mod:`pyd3d9.memory`: every write
through the runtime bumps it, a draw bumps its render targets), so a static texture is
decoded once however many draws read it, and checking costs one tuple comparison per draw.
P8 / A8P8 texels also depend on the palette they are read through: the entry remembers the
palette's bytes too, and another palette replaces the entry (one entry per texture and
SRGBTEXTURE setting, however often a program animates its palette; other formats ignore
the palette).

This is shared *data* preparation (DESIGN §2), like the format tables: the filtering that
reads these arrays is implemented separately by each device.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from .errors import InvalidCallError
from .formats import format_info, srgb_to_linear, unpack_palettized, unpack_rgba
from .formats.descriptors import FormatKind

__all__ = ["TexelImage", "TexelCache", "decode_levels"]

_SRGBTEXTURE = 11      # D3DSAMP_SRGBTEXTURE


@dataclass(frozen=True, eq=False)
class TexelImage:
    """A texture as a sampler reads it.

    `kind` is "2d", "cube" or "volume"; ``faces[f][level]`` is a read-only float32 array
    ``(h, w, 4)`` (volume: ``(d, h, w, 4)``); 2D and volume textures have one face, cube maps
    six (+X, −X, +Y, −Y, +Z, −Z).  `lod` is the texture's SetLOD value.
    """

    kind: str
    faces: tuple
    lod: int = 0

    @property
    def level_count(self) -> int:
        return len(self.faces[0])


def _decode_surface(fmt: int, mem, palette) -> np.ndarray:
    if format_info(fmt).kind is FormatKind.PALETTIZED:
        if palette is None:
            raise InvalidCallError(f"{format_info(fmt).name} texels need the device's palette")
        return unpack_palettized(fmt, mem.bits, mem.width, mem.height, palette)
    return unpack_rgba(fmt, mem.bits, mem.width, mem.height)


def _decode_level(fmt: int, mem, srgb: bool, palette) -> np.ndarray:
    if hasattr(mem, "depth"):      # VolumeMemory: one 2D decode per slice
        rows = mem.bits.shape[1]
        texels = np.stack([_decode_surface(fmt, _Slice(mem.width, mem.height, mem.bits[z, :rows]),
                                           palette) for z in range(mem.depth)])
    else:
        texels = _decode_surface(fmt, mem, palette)
    if srgb:
        texels[..., :3] = srgb_to_linear(texels[..., :3])
    texels.flags.writeable = False
    return texels


@dataclass
class _Slice:
    width: int
    height: int
    bits: np.ndarray


def decode_levels(memory, srgb: bool = False, palette=None) -> TexelImage:
    """Decode every level of every face of a TextureMemory (no caching).

    `srgb` linearises r, g, b per texel (SRGBTEXTURE, contract §12); `palette` is the
    device's current palette for P8 / A8P8 (see :func:`pyd3d9.formats.palette_array`).
    """
    faces = tuple(tuple(_decode_level(memory.format, lv, srgb, palette) for lv in face)
                  for face in memory.levels)
    return TexelImage(memory.kind, faces, int(memory.lod))


def _generations(memory) -> tuple:
    return tuple(lv.generation for face in memory.levels for lv in face)


class TexelCache:
    """Decoded levels per (memory, SRGBTEXTURE), decoded again when a level's generation (or,
    for P8 / A8P8, the palette) changed.

    Entries die with their memory object (weak references), so a released texture does not
    keep its decoded copy alive.
    """

    def __init__(self):
        self._entries: dict = {}

    def get(self, memory, srgb: bool = False, palette=None) -> TexelImage:
        """The TexelImage of `memory` (a TextureMemory) as sampled with these settings."""
        srgb = bool(srgb)
        pal_key = None
        if palette is not None and format_info(memory.format).kind is FormatKind.PALETTIZED:
            pal_key = np.asarray(palette, dtype=np.uint8).tobytes()
        key = (id(memory), srgb)
        stamp = (_generations(memory), pal_key)
        entry = self._entries.get(key)
        if entry is not None:
            ref, built, image = entry
            if ref() is memory and built == stamp:
                if image.lod != memory.lod:
                    image = TexelImage(image.kind, image.faces, int(memory.lod))
                    self._entries[key] = (ref, built, image)
                return image
        image = decode_levels(memory, srgb, palette)
        self._entries[key] = (weakref.ref(memory, lambda _r, k=key: self._entries.pop(k, None)),
                              stamp, image)
        return image

    def for_sampler(self, memory, ss, palette=None) -> TexelImage:
        """The TexelImage a sampler with DWORD row `ss` reads (SRGBTEXTURE = ``ss[11]``);
        `palette` is the draw's current palette (``StateSnapshot.palette``)."""
        return self.get(memory, srgb=int(ss[_SRGBTEXTURE]) != 0, palette=palette)

    def __len__(self) -> int:
        return len(self._entries)
