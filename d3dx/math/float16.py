"""D3DXFLOAT16, the D3DXVECTOR*_16F types and the float32 <-> float16 array conversions.

A D3DXFLOAT16 is its 16-bit pattern (``.value``, a WORD), as in C; conversions
use D3DX's own encoding (see :mod:`d3dx.math._half`: exponent 31 is finite, so
the range reaches 131008 and there is no Inf or NaN).  The _16F vectors hold
their halves in a uint16 array ``_v``: ``np.asarray(v16)`` is the memory layout,
``D3DXVECTOR3(v16)`` converts to float.
"""

from __future__ import annotations

from numbers import Integral

import numpy as np

from pyd3d9.errors import InvalidCallError

from ._args import count, float_array, floats, is_null, is_number
from ._half import float_to_half_bits, half_bits_to_float

__all__ = ["D3DXFLOAT16", "D3DXVECTOR2_16F", "D3DXVECTOR3_16F", "D3DXVECTOR4_16F",
           "D3DXFloat32To16Array", "D3DXFloat16To32Array"]


class D3DXFLOAT16:
    """``D3DXFLOAT16(f)`` converts a float; ``float(h)`` converts back; ``.value`` is the WORD."""

    __slots__ = ("value",)
    __hash__ = None

    def __init__(self, f=0.0) -> None:
        if isinstance(f, D3DXFLOAT16):
            self.value = f.value
        elif is_number(f):
            self.value = int(float_to_half_bits(f))
        else:
            raise InvalidCallError(f"D3DXFLOAT16 takes a number or a D3DXFLOAT16, "
                                   f"got {type(f).__name__}")

    @classmethod
    def from_bits(cls, value: int) -> D3DXFLOAT16:
        """The half whose bit pattern is ``value`` (what a C cast of a WORD gives)."""
        if not isinstance(value, (Integral, np.integer)) or not 0 <= int(value) <= 0xFFFF:
            raise InvalidCallError(f"a D3DXFLOAT16 bit pattern is a WORD, got {value!r}")
        half = cls.__new__(cls)
        half.value = int(value)
        return half

    def __float__(self) -> float:
        return float(half_bits_to_float(self.value))

    def __eq__(self, other):
        # d3dx9math.inl compares the stored WORDs, so +0 and -0 differ.
        return self.value == other.value if isinstance(other, D3DXFLOAT16) else NotImplemented

    def __ne__(self, other):
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    def __repr__(self) -> str:
        return f"D3DXFLOAT16({float(self)!r})"


def _half_field(index: int) -> property:
    def get(self) -> D3DXFLOAT16:
        return D3DXFLOAT16.from_bits(int(self._v[index]))

    def put(self, value) -> None:
        self._v[index] = D3DXFLOAT16(value).value

    return property(get, put, doc=f"D3DXFLOAT16 element {index}")


class _HalfVector:
    """n halves in a uint16 array; construction from floats, halves or a float vector."""

    __slots__ = ("_v",)
    _FIELDS: tuple[str, ...] = ()
    __hash__ = None

    def __init__(self, *args) -> None:
        n = len(self._FIELDS)
        if not args:
            self._v = np.zeros(n, dtype=np.uint16)
        elif len(args) == n and all(isinstance(a, D3DXFLOAT16) or is_number(a) for a in args):
            self._v = np.array([D3DXFLOAT16(a).value for a in args], dtype=np.uint16)
        elif len(args) == 1 and isinstance(args[0], _HalfVector):
            if args[0]._v.size != n:
                raise InvalidCallError(f"{type(self).__name__} needs {n} halves, "
                                       f"got a {type(args[0]).__name__}")
            self._v = args[0]._v.copy()
        elif len(args) == 1:
            self._v = float_to_half_bits(floats(args[0], n, type(self).__name__))
        else:
            raise InvalidCallError(f"{type(self).__name__}() takes no arguments, {n} values, "
                                   f"or one vector; got {len(args)} arguments")

    def __array__(self, dtype=None, copy=None):
        array = self._v.copy() if copy else self._v
        return array if dtype is None else array.astype(dtype, copy=False)

    def __len__(self) -> int:
        return self._v.size

    def __iter__(self):
        return (D3DXFLOAT16.from_bits(int(b)) for b in self._v)

    def __getitem__(self, index: int) -> D3DXFLOAT16:
        return D3DXFLOAT16.from_bits(int(self._v[index]))

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return bool(np.array_equal(self._v, other._v))

    def __ne__(self, other):
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    def __repr__(self) -> str:
        values = ", ".join(str(x) for x in half_bits_to_float(self._v))
        return f"{type(self).__name__}({values})"


def _with_half_fields(cls):
    for index, name in enumerate(cls._FIELDS):
        setattr(cls, name, _half_field(index))
    return cls


@_with_half_fields
class D3DXVECTOR2_16F(_HalfVector):
    """Two D3DXFLOAT16: ``D3DXVECTOR2_16F(x, y)`` or from a D3DXVECTOR2 / float pair."""

    __slots__ = ()
    _FIELDS = ("x", "y")


@_with_half_fields
class D3DXVECTOR3_16F(_HalfVector):
    """Three D3DXFLOAT16: ``D3DXVECTOR3_16F(x, y, z)`` or from a D3DXVECTOR3."""

    __slots__ = ()
    _FIELDS = ("x", "y", "z")


@_with_half_fields
class D3DXVECTOR4_16F(_HalfVector):
    """Four D3DXFLOAT16; also ``D3DXVECTOR4_16F(xyz_16f, w)`` as in C++."""

    __slots__ = ()
    _FIELDS = ("x", "y", "z", "w")

    def __init__(self, *args) -> None:
        if len(args) == 2 and isinstance(args[0], D3DXVECTOR3_16F):
            super().__init__()
            self._v[:3] = args[0]._v
            self._v[3] = D3DXFLOAT16(args[1]).value
            return
        super().__init__(*args)


def _half_bits(pIn) -> np.ndarray:
    """A pointer to D3DXFLOAT16s: uint16 array/bytes of the bit patterns, or D3DXFLOAT16s."""
    if isinstance(pIn, (bytes, bytearray, memoryview)):
        raw = np.frombuffer(pIn, dtype=np.uint8)
        if raw.size % 2:
            raise InvalidCallError(f"pIn holds {raw.size} bytes; D3DXFLOAT16s take 2 each")
        return raw.view("<u2")
    if isinstance(pIn, np.ndarray) and pIn.dtype == np.uint16:
        return pIn.reshape(-1)
    if isinstance(pIn, _HalfVector):
        return pIn._v
    try:
        items = list(pIn)
    except TypeError as exc:
        raise InvalidCallError("pIn must be D3DXFLOAT16 values or their uint16 bit patterns") \
            from exc
    if all(isinstance(h, D3DXFLOAT16) for h in items):
        return np.array([h.value for h in items], dtype=np.uint16)
    bits = np.asarray(items)
    if bits.dtype.kind not in "iu" or bits.size and (bits.min() < 0 or bits.max() > 0xFFFF):
        raise InvalidCallError("pIn must be D3DXFLOAT16 values or uint16 bit patterns")
    return bits.astype(np.uint16).reshape(-1)


def D3DXFloat32To16Array(pIn, n=None) -> np.ndarray | None:
    """``D3DXFloat32To16Array(pOut, pIn, n)`` → the uint16 bit patterns of the first n floats.

    D3DXFLOAT16* D3DXFloat32To16Array(D3DXFLOAT16 *pOut, CONST FLOAT *pIn, UINT n);

    Python: pOut is dropped: returns the uint16 bit patterns (n None = all of pIn).
    """
    if is_null(pIn):
        return None
    values = float_array(pIn, "pIn").reshape(-1)
    return float_to_half_bits(values[:count(n, values.size, "n")])


def D3DXFloat16To32Array(pIn, n=None) -> np.ndarray | None:
    """``D3DXFloat16To32Array(pOut, pIn, n)`` → float32 values of the first n halves.

    FLOAT* D3DXFloat16To32Array(FLOAT *pOut, CONST D3DXFLOAT16 *pIn, UINT n);

    Python: pOut is dropped: returns float32 values (n None = all of pIn); pIn is D3DXFLOAT16s,
    uint16 bit patterns or a buffer.
    """
    if is_null(pIn):
        return None
    bits = _half_bits(pIn)
    return half_bits_to_float(bits[:count(n, bits.size, "n")])
