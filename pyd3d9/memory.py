"""Resource memory as the devices see it: bytes in the format's real layout.

The runtime's COM objects (surfaces, textures, buffers) own one of these each and hand
them to a backend inside a draw packet. A backend never sees a COM object, so it cannot
change a reference count or a lock by accident; it sees only memory, format and size.

`SurfaceMemory.bits` is a numpy ``uint8`` array of shape ``(rows, pitch)``: for ordinary
formats one row per scanline, for DXT formats one row per 4-pixel block row. This is the
same array `LockRect` hands to the user, so what a device writes is what the user reads.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(eq=False)
class SurfaceMemory:
    """One 2D image in format `format` (a D3DFORMAT integer)."""

    format: int
    width: int
    height: int
    pitch: int
    bits: np.ndarray  # uint8, shape (rows, pitch)

    @classmethod
    def allocate(cls, fmt: int, width: int, height: int, pitch: int, rows: int) -> "SurfaceMemory":
        """Zero-filled memory (D3D9 leaves new memory undefined; zero is the kind choice)."""
        return cls(fmt, width, height, pitch, np.zeros((rows, pitch), dtype=np.uint8))


@dataclass(eq=False)
class TextureMemory:
    """A mip chain as the samplers see it.

    `levels[face][level]` is a SurfaceMemory; 2D textures have one face, cube maps six
    (+X, -X, +Y, -Y, +Z, -Z), volume textures one face whose levels are `VolumeMemory`.
    `lod` is the value of IDirect3DBaseTexture9::SetLOD (the most detailed level used).
    """

    kind: str  # "2d", "cube" or "volume"
    format: int
    levels: list = field(default_factory=list)
    lod: int = 0


@dataclass(eq=False)
class VolumeMemory:
    """One 3D image: `bits` is uint8 of shape (depth, rows, row_pitch)."""

    format: int
    width: int
    height: int
    depth: int
    row_pitch: int
    slice_pitch: int
    bits: np.ndarray


@dataclass(eq=False)
class BufferMemory:
    """A vertex or index buffer: `bits` is a 1-D uint8 array of `size` bytes."""

    size: int
    bits: np.ndarray
