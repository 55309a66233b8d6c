"""Vertex data for scenes, built from FVF codes as numpy structured arrays.

A scene writes `vertices(D3DFVF_XYZRHW | D3DFVF_DIFFUSE, [(x, y, z, rhw, colour), …])` and
gets an array whose bytes are the FVF's real layout (spec §4: position, blend weights,
normal, point size, diffuse, specular, texture-coordinate sets), ready for `Lock`-and-copy
or for `DrawPrimitiveUP`. Field names: `position` (3 or 4 floats), `beta` (blend weights),
`indices` (the last beta as a DWORD with LASTBETA_UBYTE4/D3DCOLOR), `normal`, `psize`,
`diffuse`, `specular`, `tex0` … `tex7`.

`write_vertices` and `write_indices` fill a buffer through Lock/Unlock; they apply the
runtime's rules for numpy element types (`pyd3d9.memory`): a float64 or int64 array is an
error there, not a buffer of garbage.
"""

from __future__ import annotations

import numpy as np

from ..memory import index_data_bytes, vertex_data_bytes

from ..constants import (D3DFVF_DIFFUSE, D3DFVF_LASTBETA_D3DCOLOR, D3DFVF_LASTBETA_UBYTE4, D3DFVF_NORMAL,
                         D3DFVF_POSITION_MASK, D3DFVF_PSIZE, D3DFVF_SPECULAR, D3DFVF_TEXCOUNT_MASK,
                         D3DFVF_TEXCOUNT_SHIFT, D3DFVF_XYZ, D3DFVF_XYZB1, D3DFVF_XYZB2, D3DFVF_XYZB3,
                         D3DFVF_XYZB4, D3DFVF_XYZB5, D3DFVF_XYZRHW, D3DFVF_XYZW)

_BETAS = {D3DFVF_XYZB1: 1, D3DFVF_XYZB2: 2, D3DFVF_XYZB3: 3, D3DFVF_XYZB4: 4, D3DFVF_XYZB5: 5}
# D3DFVF_TEXCOORDSIZEn's 2-bit code -> float count (code 0 is the default of 2 floats).
_TEXCOORD_FLOATS = {0: 2, 1: 3, 2: 4, 3: 1}
# Primitive type -> (vertices per primitive, extra vertices), the inverse of vertex_count.
_PER_PRIMITIVE = {1: (1, 0), 2: (2, 0), 3: (1, 1), 4: (3, 0), 5: (1, 2), 6: (1, 2)}


def _field(name: str, count: int, kind: str = "<f4"):
    return (name, kind) if count == 1 else (name, kind, (count,))


def fvf_dtype(fvf: int) -> np.dtype:
    """The packed numpy dtype of one vertex of FVF code `fvf` (itemsize = the FVF stride)."""
    position = fvf & D3DFVF_POSITION_MASK
    fields = []
    if position in (D3DFVF_XYZRHW, D3DFVF_XYZW):
        fields.append(_field("position", 4))
    elif position == D3DFVF_XYZ or position in _BETAS:
        fields.append(_field("position", 3))
        betas = _BETAS.get(position, 0)
        last_is_index = bool(fvf & (D3DFVF_LASTBETA_UBYTE4 | D3DFVF_LASTBETA_D3DCOLOR))
        if betas - last_is_index:
            fields.append(_field("beta", betas - last_is_index))
        if betas and last_is_index:
            fields.append(("indices", "<u4"))
    elif position:
        raise ValueError(f"fvf_dtype: unknown position type 0x{position:X} in FVF 0x{fvf:X}")
    if fvf & D3DFVF_NORMAL:
        fields.append(_field("normal", 3))
    if fvf & D3DFVF_PSIZE:
        fields.append(("psize", "<f4"))
    if fvf & D3DFVF_DIFFUSE:
        fields.append(("diffuse", "<u4"))
    if fvf & D3DFVF_SPECULAR:
        fields.append(("specular", "<u4"))
    for i in range((fvf & D3DFVF_TEXCOUNT_MASK) >> D3DFVF_TEXCOUNT_SHIFT):
        fields.append(_field(f"tex{i}", _TEXCOORD_FLOATS[(fvf >> (16 + 2 * i)) & 3]))
    return np.dtype(fields)


def vertices(fvf_or_dtype, rows) -> np.ndarray:
    """A structured array of vertices from flat rows of numbers in field order.

    `rows` is a sequence of sequences, e.g. ``(x, y, z, rhw, diffuse)`` for XYZRHW|DIFFUSE.
    Float fields are converted to float32; DWORD fields (colours) must be ints.
    """
    dtype = fvf_or_dtype if isinstance(fvf_or_dtype, np.dtype) else fvf_dtype(fvf_or_dtype)
    sizes = [int(np.prod(dtype[name].shape)) if dtype[name].shape else 1 for name in dtype.names]
    out = np.zeros(len(rows), dtype=dtype)
    for i, row in enumerate(rows):
        row = tuple(row)
        if len(row) != sum(sizes):
            raise ValueError(f"vertices: row {i} has {len(row)} numbers, the layout "
                             f"{dtype.names} needs {sum(sizes)}")
        at = 0
        for name, size in zip(dtype.names, sizes):
            out[i][name] = row[at] if size == 1 else row[at:at + size]
            at += size
    return out


def primitive_count(primitive_type: int, vertex_count: int) -> int:
    """How many primitives of `primitive_type` `vertex_count` vertices make (0 if too few)."""
    per, extra = _PER_PRIMITIVE[primitive_type]
    return max(vertex_count - extra, 0) // per


def draw_up(device, primitive_type: int, verts: np.ndarray, fvf: int | None = None,
            count: int | None = None):
    """`SetFVF(fvf)` (when given) and `DrawPrimitiveUP` of the structured array `verts`.

    `count` defaults to every primitive the vertices make.
    """
    if fvf is not None:
        device.SetFVF(fvf)
    if count is None:
        count = primitive_count(primitive_type, len(verts))
    return device.DrawPrimitiveUP(primitive_type, count, verts, verts.dtype.itemsize)


def write_vertices(vb, verts, stride: int | None = None, offset: int = 0) -> int:
    """Copy the vertices `verts` into vertex buffer `vb` from byte `offset` (Lock, copy,
    Unlock); returns the number of bytes written. `stride` defaults to a structured array's
    itemsize; a numpy array must fit it (`pyd3d9.memory.vertex_data_bytes`)."""
    if stride is None:
        if not isinstance(verts, np.ndarray) or verts.dtype.names is None:
            raise ValueError("write_vertices: give the stride unless verts is a structured array")
        stride = verts.dtype.itemsize
    data = vertex_data_bytes("write_vertices", "verts", verts, stride)
    if data.size == 0:
        return 0
    with vb.locked(offset, data.size, 0) as view:
        view[:] = data
    return int(data.size)


def write_indices(ib, indices, offset: int = 0) -> int:
    """Copy `indices` into index buffer `ib` from byte `offset`; returns the bytes written.
    A list of ints is converted to the buffer's format; a numpy array must already be of it
    (uint16/int16 for D3DFMT_INDEX16, 32-bit for INDEX32: `pyd3d9.memory.index_data_bytes`)."""
    fmt = ib.GetDesc().Format
    if isinstance(indices, (list, tuple)):
        indices = np.array(indices, "<u2" if fmt == 101 else "<u4")
    data = index_data_bytes("write_indices", "indices", indices, fmt)
    if data.size == 0:
        return 0
    with ib.locked(offset, data.size, 0) as view:
        view[:] = data
    return int(data.size)
