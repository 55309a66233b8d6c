"""Resource memory as the devices see it: bytes in the format's real layout.

The runtime's COM objects (surfaces, textures, buffers) own one of these each and hand
them to a backend inside a draw packet. A backend never sees a COM object, so it cannot
change a reference count or a lock by accident; it sees only memory, format and size.

`SurfaceMemory.bits` is a numpy ``uint8`` array of shape ``(rows, pitch)``: for ordinary
formats one row per scanline, for DXT formats one row per 4-pixel block row. This is the
same memory `LockRect` hands to the user, so what a device writes is what the user reads.

Generations
-----------
`SurfaceMemory` and `VolumeMemory` carry a `generation` number that every write through the
runtime bumps (`touch`): an Unlock after a lock without D3DLOCK_READONLY, ReleaseDC, the
copies and fills (UpdateSurface, UpdateTexture, StretchRect, ColorFill, GetRenderTargetData,
GetFrontBufferData, Present), Clear, GenerateMipSubLevels, and every draw for its bound
render targets and depth-stencil surface. Whoever keeps something derived from the bytes
(the decoded texels of `pyd3d9.texels`, a texture's generated sub-levels) keeps the
generation it was derived from and derives again when it differs. Bytes written past these
paths (through a lock's view after Unlock, or into ``bits`` directly) are not seen.

Deferred draws
--------------
Every access to `bits` (and to a texture's `lod`) goes through one accessor (`_watched`):
when a backend has deferred draws that read or write a memory object, it sets the object's
`pending_draws` to a callable that runs them, and the first access to `bits` (read or
write, by anyone) runs them first.  So nothing can observe a render target before the draws queued into it, nor
change a buffer under a draw that has not read it yet (docs/pipeline-contract.md
"Deferred draws (HAL)").

User memory and numpy arrays
----------------------------
D3D9 reads raw memory; a Python caller hands it bytes or numpy arrays. Raw bytes are always
accepted (`bytes`, `bytearray`, `memoryview`, `uint8` arrays). A numpy array whose element
type says something else must say what the call reads, else the call is INVALIDCALL naming
the mismatch, so that a mistake gives an error instead of a wrong picture:

- vertex data for a stream of stride S (`vertex_data_bytes`): a structured array must have
  `itemsize == S`; an array of 2- or 4-byte numbers (float32, float16, int32, uint32, int16,
  uint16) must have rows of S bytes (last axis `shape[-1] * itemsize == S`), or be 1-D with a
  size in bytes that is a multiple of S; float64, int64, bool, complex and object arrays are
  refused (numpy's defaults are 8-byte types, which no D3DDECLTYPE is);
- index data (`index_data_bytes`): uint16 or int16 for D3DFMT_INDEX16, uint32 or int32 for
  D3DFMT_INDEX32 (numpy's default int64 would be read as garbage indices);
- a `Lock` view (`LockedBytes`) copies like `memcpy`: `view[...] = value` with bytes, a
  bytearray, a memoryview or any numpy array of the same size in bytes (structured arrays
  included) copies the value's bytes; a different size is INVALIDCALL naming both sizes.
  An integer (0-255) or a list of byte values still fills or sets bytes as numpy does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidCallError


def _watched_field(name: str) -> property:
    """A property for dataclass field `name` that first runs the draws deferred on the
    object (`pending_draws`, see the module docstring); the value lives in ``_<name>``."""
    slot = "_" + name

    def get(self):
        pending = self.pending_draws
        if pending is not None:
            pending()
        return getattr(self, slot)

    def put(self, value):
        pending = self.pending_draws
        if pending is not None:
            pending()
        setattr(self, slot, value)

    return property(get, put, doc=f"The memory's {name} (runs deferred draws first).")


def _watched(*names: str):
    """Route the dataclass fields `names` through `_watched_field`.  A backend that defers
    draws sets `pending_draws` and must set it back to None before it touches the fields
    itself."""
    def decorate(cls):
        cls.pending_draws = None
        for name in names:
            setattr(cls, name, _watched_field(name))
        return cls
    return decorate


@_watched("bits")
@dataclass(eq=False)
class SurfaceMemory:
    """One 2D image in format `format` (a D3DFORMAT integer)."""

    format: int
    width: int
    height: int
    pitch: int
    bits: np.ndarray  # uint8, shape (rows, pitch)
    generation: int = 0

    def touch(self) -> None:
        """Record a write of the bytes (module docstring: Generations)."""
        self.generation += 1

    @classmethod
    def allocate(cls, fmt: int, width: int, height: int, pitch: int, rows: int) -> "SurfaceMemory":
        """Zero-filled memory (D3D9 leaves new memory undefined; zero is the kind choice)."""
        return cls(fmt, width, height, pitch, np.zeros((rows, pitch), dtype=np.uint8))


@_watched("lod")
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


@_watched("bits")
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
    generation: int = 0

    def touch(self) -> None:
        """Record a write of the bytes (module docstring: Generations)."""
        self.generation += 1


@_watched("bits")
@dataclass(eq=False)
class BufferMemory:
    """A vertex or index buffer: `bits` is a 1-D uint8 array of `size` bytes."""

    size: int
    bits: np.ndarray
    _read_only: np.ndarray | None = field(default=None, repr=False)

    def read_only(self) -> np.ndarray:
        """A read-only view of `bits` (made once: what a draw hands to a backend)."""
        view = self._read_only
        if view is None:
            view = self._read_only = self.bits.view()
            view.flags.writeable = False
        return view


# -- user memory --------------------------------------------------------------------------

_BUFFER_TYPES = (bytes, bytearray, memoryview)
#: Element types a vertex stream may be given as numbers (the D3DDECLTYPE component sizes).
_VERTEX_NUMBER_TYPES = frozenset(np.dtype(t) for t in ("<f4", "<f2", "<i4", "<u4", "<i2", "<u2"))
_INDEX_TYPES = {101: (frozenset((np.dtype("<u2"), np.dtype("<i2"))), "uint16 or int16"),
                102: (frozenset((np.dtype("<u4"), np.dtype("<i4"))), "uint32 or int32")}


def _array_bytes(a: np.ndarray) -> np.ndarray:
    """The bytes of array `a` in C order, as a 1-D uint8 array (a view when `a` is contiguous)."""
    return np.ascontiguousarray(a).reshape(-1).view(np.uint8)


def user_bytes(where: str, name: str, data) -> np.ndarray:
    """`data` (bytes, bytearray, memoryview or a numpy array without Python objects) as a 1-D
    uint8 array of its bytes, without checking what the bytes stand for."""
    if data is None:
        raise InvalidCallError(f"{where}: {name} is NULL")
    if isinstance(data, np.ndarray):
        if data.dtype.hasobject:
            raise InvalidCallError(f"{where}: {name} is a numpy array of Python objects "
                                   f"({data.dtype}); it has no bytes to copy")
        return _array_bytes(data)
    try:
        return np.frombuffer(memoryview(data).cast("B"), dtype=np.uint8)
    except (TypeError, ValueError):
        raise InvalidCallError(f"{where}: {name} must be a buffer (bytes, bytearray, memoryview, "
                               f"numpy array), got {type(data).__name__}") from None


def vertex_data_bytes(where: str, name: str, data, stride: int) -> np.ndarray:
    """Vertex data for a stream of `stride` bytes as a 1-D uint8 array (module docstring:
    the element type of a numpy array must fit the stride)."""
    if isinstance(data, np.ndarray) and data.dtype != np.uint8:
        dt = data.dtype
        if dt.names is not None:
            if dt.itemsize != stride:
                raise InvalidCallError(f"{where}: {name} is a structured array of {dt.itemsize}-byte "
                                       f"vertices, but the stride is {stride} bytes")
        elif dt in _VERTEX_NUMBER_TYPES:
            if data.ndim >= 2:
                row = data.shape[-1] * dt.itemsize
                if row != stride:
                    raise InvalidCallError(f"{where}: {name} is a {dt} array with rows of {row} bytes "
                                           f"({data.shape[-1]} × {dt.itemsize}), but the stride is "
                                           f"{stride} bytes")
            elif stride and data.nbytes % stride:
                raise InvalidCallError(f"{where}: {name} is a 1-D {dt} array of {data.nbytes} bytes, "
                                       f"not a whole number of {stride}-byte vertices")
        else:
            raise InvalidCallError(f"{where}: {name} is a {dt} array; vertex data must be raw bytes "
                                   f"(uint8), a structured array of the vertex layout, or 2- or "
                                   f"4-byte numbers such as float32 (float64 and int64 are not "
                                   f"vertex types: convert with .astype(np.float32))")
    return user_bytes(where, name, data)


def index_data_bytes(where: str, name: str, data, fmt: int) -> np.ndarray:
    """Index data in D3DFMT_INDEX16 (101) or INDEX32 (102) as a 1-D uint8 array: a numpy
    array other than uint8 must have the index format's element type."""
    if isinstance(data, np.ndarray) and data.dtype != np.uint8:
        allowed, names = _INDEX_TYPES[fmt]
        if data.dtype not in allowed:
            label = "D3DFMT_INDEX16" if fmt == 101 else "D3DFMT_INDEX32"
            raise InvalidCallError(f"{where}: {name} is a {data.dtype} array, but {label} indices are "
                                   f"{names} (convert with .astype(np.{names.split()[0]}))")
    return user_bytes(where, name, data)


def _broadcasts(shape: tuple, target: tuple) -> bool:
    """Whether numpy can broadcast an array of `shape` onto `target` (bytes as numpy writes
    them, not a memcpy)."""
    try:
        np.broadcast_shapes(shape, target)
    except ValueError:
        return False
    return True


class LockedBytes(np.ndarray):
    """The uint8 view a `Lock` / `LockRect` / `LockBox` hands out: ordinary numpy for reading,
    `memcpy` for writing.

    ``view[key] = value`` copies the *bytes* of `value` when it is bytes, a bytearray, a
    memoryview or a numpy array (any element type, structured arrays included) whose size
    in bytes equals the selected region's; the bytes fill the region in C order (row by row
    for a 2-D rect). A uint8 array that numpy can broadcast to the region is assigned as
    numpy would; an integer or a list of byte values too. A size mismatch is INVALIDCALL.
    Views of other element types made from it (``view.view(np.float32)``) behave as plain
    numpy arrays.

    A buffer's lock knows what its bytes hold, so it also refuses a numpy array whose
    element type says something else, as the Draw*UP calls do (`content`): an index
    buffer's view takes only its format's index type (uint16/int16 for INDEX16,
    uint32/int32 for INDEX32), a vertex buffer's view only vertex element types (float32,
    float16, 2- and 4-byte integers, structured arrays): numpy's default float64 and int64
    would otherwise be copied as garbage vertices and indices without a word. Raw bytes
    (uint8, bytes, bytearray, memoryview) are always memcpy'd.
    """

    #: None (any bytes), "vertex" or a D3DFMT_INDEX16/INDEX32 code; kept by slices.
    content = None

    def __array_finalize__(self, obj):
        self.content = getattr(obj, "content", None)

    def __setitem__(self, key, value):
        if self.dtype != np.uint8 or not isinstance(value, (np.ndarray, np.generic) + _BUFFER_TYPES):
            if self.dtype == np.uint8 and isinstance(value, (list, tuple)):
                try:
                    return np.ndarray.__setitem__(self, key, value)
                except (ValueError, TypeError) as e:
                    raise InvalidCallError(f"memcpy into locked memory: a list is written as byte "
                                           f"values, one per byte of the region ({e}); give a numpy "
                                           f"array of the element type instead (e.g. "
                                           f"np.array(values, np.uint16))") from None
            return np.ndarray.__setitem__(self, key, value)
        if isinstance(value, np.ndarray) and value.dtype != np.uint8 and self.content is not None:
            where = "memcpy into a locked buffer"
            if self.content == "vertex":
                dt = value.dtype
                if dt.names is None and dt not in _VERTEX_NUMBER_TYPES:
                    raise InvalidCallError(f"{where}: the value is a {dt} array; vertex data is raw "
                                           f"bytes (uint8), a structured array of the vertex layout, "
                                           f"or 2- or 4-byte numbers such as float32 (float64 and "
                                           f"int64 are not vertex types: convert with "
                                           f".astype(np.float32))")
            else:
                index_data_bytes(where, "the value", value, self.content)
        if isinstance(value, np.ndarray) and value.dtype == np.uint8 \
                and _broadcasts(value.shape, np.shape(np.ndarray.__getitem__(self, key))):
            return np.ndarray.__setitem__(self, key, value)
        raw = user_bytes("LockedBytes", "the value", value) if not isinstance(value, np.generic) \
            else _array_bytes(np.asarray(value))
        target = np.ndarray.__getitem__(self, key)
        size = int(np.size(target))
        if raw.size != size:
            raise InvalidCallError(f"memcpy into locked memory: the value holds {raw.size} bytes, "
                                   f"the locked region {size} (shape {np.shape(target)})")
        np.ndarray.__setitem__(self, key, raw.reshape(np.shape(target)))

    def __array_wrap__(self, obj, context=None, return_scalar=False):
        # Results of numpy operations are plain arrays, not locked memory.
        result = np.asarray(obj)
        if return_scalar and result.ndim == 0:
            return result[()]
        return result


def locked_bytes(bits: np.ndarray, readonly: bool, content=None) -> LockedBytes:
    """`bits` (a uint8 view of resource memory) as the view a lock returns; with `readonly`
    it cannot be written (D3DLOCK_READONLY). `content` is what the bytes hold, for the
    element-type check of `LockedBytes` ("vertex", an index format code, or None)."""
    view = bits.view(LockedBytes)
    view.content = content
    if readonly:
        view.flags.writeable = False
    return view
