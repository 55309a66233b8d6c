"""The D3DX value types with their C field names and C++ operators.

Each type is a small object over a float32 numpy array ``_v`` (shape (n,), or
(4, 4) for the matrix), so ``np.asarray(v)`` is the C memory layout and any
D3DX function, or pyd3d9 call taking a ``D3DVECTOR``/``D3DMATRIX``/``D3DCOLORVALUE``,
reads the fields by name.  The operators follow d3dx9math.inl: elementwise
arithmetic is float32 (one rounding per operation, as in C; overflow gives inf
silently), division by a scalar multiplies by the float32 reciprocal, matrix and
quaternion products are computed in float64 and rounded once per element, ``==``
compares exactly, and ``*=``/``+=`` modify the object in place.  The objects are
mutable and therefore unhashable.  Constructors also take the C field names as
keywords (``D3DXVECTOR3(y=1)``).
"""

from __future__ import annotations

import functools
from numbers import Integral

import numpy as np

from pyd3d9.errors import InvalidCallError

from ._args import f32, floats, is_number

__all__ = ["D3DXVECTOR2", "D3DXVECTOR3", "D3DXVECTOR4", "D3DXQUATERNION", "D3DXPLANE",
           "D3DXCOLOR", "D3DXMATRIX", "D3DXMATRIXA16"]


def _quiet(method):
    """Run a float32 operator as C does: overflow to inf, 0/0 to NaN, no warnings."""
    @functools.wraps(method)
    def operator(*args):
        with np.errstate(all="ignore"):
            return method(*args)
    return operator


def _field(index: int) -> property:
    def get(self) -> float:
        return float(self._v.reshape(-1)[index])

    def put(self, value) -> None:
        with np.errstate(over="ignore"):
            self._v.reshape(-1)[index] = value

    return property(get, put, doc=f"float32 element {index}")


class _FloatStruct:
    """A fixed-size run of float32: construction, numpy and sequence protocols, ``==``."""

    __slots__ = ("_v",)
    _FIELDS: tuple[str, ...] = ()
    _SHAPE: tuple[int, ...] = ()
    __hash__ = None  # mutable, like the C struct

    def __init__(self, *args, **fields) -> None:
        size = int(np.prod(self._SHAPE))
        if fields:
            if args or not set(fields) <= set(self._FIELDS):
                raise InvalidCallError(f"{type(self).__name__} takes either positional values or "
                                       f"the field names {', '.join(self._FIELDS)} as keywords")
            args = tuple(fields.get(name, 0.0) for name in self._FIELDS)
        if not args:
            values = np.zeros(size)
        elif len(args) == size and all(is_number(a) for a in args):
            values = args
        elif len(args) == 1:
            values = floats(args[0], size, type(self).__name__)
        else:
            raise InvalidCallError(f"{type(self).__name__}() takes no arguments, {size} numbers, "
                                   f"or one value to convert; got {len(args)} arguments")
        self._v = f32(values).reshape(self._SHAPE)

    @classmethod
    def _wrap(cls, values):
        """An instance holding ``values`` rounded to float32, without argument parsing."""
        obj = cls.__new__(cls)
        obj._v = f32(values).reshape(cls._SHAPE)
        return obj

    def copy(self):
        """A new value of the same type with the same components (C copies structs by
        assignment; in Python ``b = a`` only names the same object)."""
        return type(self)._wrap(self._v.copy())

    # numpy and sequence protocols: a D3DX value is usable as a float array.
    def __array__(self, dtype=None, copy=None):
        array = self._v.copy() if copy else self._v
        return array if dtype is None else array.astype(dtype, copy=False)

    def __len__(self) -> int:
        return self._v.size

    def __iter__(self):
        return iter(self._v.reshape(-1).tolist())

    def __getitem__(self, index):
        item = self._v.reshape(-1)[index]
        return float(item) if np.ndim(item) == 0 else item.copy()

    def __setitem__(self, index, value) -> None:
        with np.errstate(over="ignore"):
            self._v.reshape(-1)[index] = value

    def __eq__(self, other):
        if not isinstance(other, _FloatStruct) or other._v.size != self._v.size:
            return NotImplemented
        return bool(np.all(self._v.reshape(-1) == other._v.reshape(-1)))

    def __ne__(self, other):
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(str(x) for x in self._v.reshape(-1))})"

    # C++ arithmetic, float32 throughout.
    def _same(self, other) -> bool:
        return type(other) is type(self)

    def _apply(self, values):
        return type(self)._wrap(values)

    def _inplace(self, values):
        self._v[...] = values
        return self

    @staticmethod
    def _recip(s) -> np.float32:
        return np.float32(1.0) / np.float32(s)

    def __pos__(self):
        return self.copy()

    @_quiet
    def __neg__(self):
        return self._apply(-self._v)

    @_quiet
    def __add__(self, other):
        return self._apply(self._v + other._v) if self._same(other) else NotImplemented

    @_quiet
    def __sub__(self, other):
        return self._apply(self._v - other._v) if self._same(other) else NotImplemented

    @_quiet
    def __mul__(self, s):
        return self._apply(self._v * np.float32(s)) if is_number(s) else NotImplemented

    def __rmul__(self, s):
        return self.__mul__(s)

    @_quiet
    def __truediv__(self, s):
        return self._apply(self._v * self._recip(s)) if is_number(s) else NotImplemented

    @_quiet
    def __iadd__(self, other):
        return self._inplace(self._v + other._v) if self._same(other) else NotImplemented

    @_quiet
    def __isub__(self, other):
        return self._inplace(self._v - other._v) if self._same(other) else NotImplemented

    @_quiet
    def __imul__(self, s):
        return self._inplace(self._v * np.float32(s)) if is_number(s) else NotImplemented

    @_quiet
    def __itruediv__(self, s):
        return self._inplace(self._v * self._recip(s)) if is_number(s) else NotImplemented


def _with_fields(cls):
    """Give ``cls`` a property per C field name, in memory order."""
    for index, name in enumerate(cls._FIELDS):
        setattr(cls, name, _field(index))
    return cls


@_with_fields
class D3DXVECTOR2(_FloatStruct):
    """``D3DXVECTOR2(x, y)``; also from a sequence, a D3DX value or a D3DXVECTOR2_16F."""

    __slots__ = ()
    _FIELDS = ("x", "y")
    _SHAPE = (2,)


@_with_fields
class D3DXVECTOR3(_FloatStruct):
    """``D3DXVECTOR3(x, y, z)``; also from a ``D3DVECTOR``-like, a sequence or a _16F vector."""

    __slots__ = ()
    _FIELDS = ("x", "y", "z")
    _SHAPE = (3,)


@_with_fields
class D3DXVECTOR4(_FloatStruct):
    """``D3DXVECTOR4(x, y, z, w)`` or ``D3DXVECTOR4(xyz, w)`` as in C++."""

    __slots__ = ()
    _FIELDS = ("x", "y", "z", "w")
    _SHAPE = (4,)

    def __init__(self, *args, **fields) -> None:
        if len(args) == 2 and is_number(args[1]) and not is_number(args[0]):
            args = (*floats(args[0], 3, "D3DXVECTOR4 xyz"), args[1])
        super().__init__(*args, **fields)


def qmul(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """D3DXQuaternionMultiply on (..., 4) float64 arrays: the Hamilton product q2·q1."""
    x1, y1, z1, w1 = np.moveaxis(q1, -1, 0)
    x2, y2, z2, w2 = np.moveaxis(q2, -1, 0)
    return np.stack([w2 * x1 + x2 * w1 + y2 * z1 - z2 * y1,
                     w2 * y1 - x2 * z1 + y2 * w1 + z2 * x1,
                     w2 * z1 + x2 * y1 - y2 * x1 + z2 * w1,
                     w2 * w1 - x2 * x1 - y2 * y1 - z2 * z1], axis=-1)


@_with_fields
class D3DXQUATERNION(_FloatStruct):
    """``D3DXQUATERNION(x, y, z, w)``; ``q1 * q2`` is ``D3DXQuaternionMultiply(q1, q2)``."""

    __slots__ = ()
    _FIELDS = ("x", "y", "z", "w")
    _SHAPE = (4,)

    def __mul__(self, other):
        if self._same(other):
            return self._apply(qmul(self._v.astype(np.float64), other._v.astype(np.float64)))
        return super().__mul__(other)

    def __imul__(self, other):
        if self._same(other):
            return self._inplace(qmul(self._v.astype(np.float64), other._v.astype(np.float64)))
        return super().__imul__(other)


@_with_fields
class D3DXPLANE(_FloatStruct):
    """``D3DXPLANE(a, b, c, d)``: the plane a·x + b·y + c·z + d = 0."""

    __slots__ = ()
    _FIELDS = ("a", "b", "c", "d")
    _SHAPE = (4,)

    # d3dx9math.h gives planes scaling, negation and comparison but no plane + plane.
    def __add__(self, other):
        return NotImplemented

    __sub__ = __iadd__ = __isub__ = __add__


def _to_d3dcolor(rgba: np.ndarray) -> int:
    """Clamp each channel to [0, 1], then (DWORD)(x·255 + 0.5) in float32; NaN counts as 0."""
    channel = np.nan_to_num(rgba.astype(np.float32), nan=0.0)
    channel = np.clip(channel, np.float32(0.0), np.float32(1.0))
    byte = (channel * np.float32(255.0) + np.float32(0.5)).astype(np.uint32)
    r, g, b, a = (int(c) for c in byte)
    return (a << 24) | (r << 16) | (g << 8) | b


@_with_fields
class D3DXCOLOR(_FloatStruct):
    """``D3DXCOLOR(r, g, b, a)``, ``D3DXCOLOR(0xAARRGGBB)`` or from a ``D3DCOLORVALUE``-like.

    ``int(color)`` (and ``color.to_d3dcolor()``) is the C++ ``operator DWORD``.
    """

    __slots__ = ()
    _FIELDS = ("r", "g", "b", "a")
    _SHAPE = (4,)

    def __init__(self, *args, **fields) -> None:
        if len(args) == 1 and isinstance(args[0], (Integral, np.integer)) \
                and not isinstance(args[0], bool):
            dword = int(args[0])
            if not 0 <= dword <= 0xFFFFFFFF:
                raise InvalidCallError(f"D3DXCOLOR: a D3DCOLOR is a 32-bit DWORD, got {dword:#x}")
            self._v = (np.array([(dword >> s) & 0xFF for s in (16, 8, 0, 24)], np.float32)
                       * np.float32(1.0 / 255.0))
            return
        super().__init__(*args, **fields)

    def to_d3dcolor(self) -> int:
        """The D3DCOLOR DWORD 0xAARRGGBB."""
        return _to_d3dcolor(self._v)

    __int__ = __index__ = to_d3dcolor


@_with_fields
class D3DXMATRIX(_FloatStruct):
    """``D3DXMATRIX()`` (zero), 16 floats, a 4×4/16 array-like or any ``D3DMATRIX``-like.

    ``_11`` … ``_44`` and ``m[r][c]`` (a live (4, 4) float32 view) read and write the
    elements; ``m(r, c)`` is the C++ ``operator()``.  ``A * B`` and ``A @ B`` are
    ``D3DXMatrixMultiply(A, B)``; ``A * s`` scales; ``+``/``-`` are elementwise.
    Iteration and indexing see the 16 floats in memory order, as ``(FLOAT*)m`` does.
    """

    __slots__ = ()
    _FIELDS = tuple(f"_{r}{c}" for r in range(1, 5) for c in range(1, 5))
    _SHAPE = (4, 4)

    @property
    def m(self) -> np.ndarray:
        return self._v

    def __call__(self, row: int, col: int) -> float:
        return float(self._v[row, col])

    def __repr__(self) -> str:
        body = ",\n           ".join(", ".join(str(x) for x in row) for row in self._v)
        return f"D3DXMATRIX({body})"

    def _product(self, other) -> np.ndarray:
        return self._v.astype(np.float64) @ other._v.astype(np.float64)

    def __mul__(self, other):
        return self._apply(self._product(other)) if self._same(other) else super().__mul__(other)

    def __imul__(self, other):
        if self._same(other):
            return self._inplace(self._product(other))
        return super().__imul__(other)

    def __matmul__(self, other):
        return self._apply(self._product(other)) if self._same(other) else NotImplemented

    def __imatmul__(self, other):
        return self._inplace(self._product(other)) if self._same(other) else NotImplemented


#: The SDK's 16-byte-aligned matrix; alignment means nothing here, so it is the same type.
D3DXMATRIXA16 = D3DXMATRIX
