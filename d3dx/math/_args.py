"""Argument coercion shared by every d3dx.math function.

A C function of d3dx9math.h takes pointers; a Python port passes whatever it has
at hand: a D3DX type, a pyd3d9 struct with the C field names, a numpy array or a
plain sequence.  These helpers turn any of them into a float64 array *after*
rounding to float32 (what storing the value in a C ``FLOAT`` would do), so that
the arithmetic is done wide and rounded once at the end.  Bad input raises
``InvalidCallError`` naming the argument, never a numpy traceback.
"""

from __future__ import annotations

from numbers import Integral, Real

import numpy as np

from pyd3d9.errors import InvalidCallError

from ._half import half_bits_to_float

#: C field names by float count, tried in order on objects that are not arrays.
_FIELDS = {
    2: (("x", "y"),),
    3: (("x", "y", "z"),),
    4: (("x", "y", "z", "w"), ("a", "b", "c", "d"), ("r", "g", "b", "a")),
    16: (tuple(f"_{r}{c}" for r in range(1, 5) for c in range(1, 5)),),
}


def f32(values) -> np.ndarray:
    """Round to float32 as a C FLOAT store does; overflow becomes ±inf silently."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        return np.asarray(values, dtype=np.float64).astype(np.float32)


def float_array(values, name: str) -> np.ndarray:
    """:func:`f32` of caller data: strings, objects and ragged sequences are InvalidCallError
    naming ``name`` instead of numpy's ValueError/TypeError."""
    try:
        return f32(values)
    except (TypeError, ValueError) as exc:
        raise InvalidCallError(f"{name} must be numbers (FLOATs), got {type(values).__name__} "
                               f"({exc})") from None


def is_number(value) -> bool:
    """A real number (Python or numpy), not a bool."""
    return isinstance(value, (Real, np.number)) and not isinstance(value, (bool, np.bool_))


def scalar(value, name: str) -> float:
    """A FLOAT parameter: any real number, rounded to float32, returned as a Python float."""
    if is_number(value):
        return float(f32(value))
    raise InvalidCallError(f"{name} must be a number (FLOAT), got {type(value).__name__}")


def floats(obj, n: int, name: str) -> np.ndarray:
    """A pointer to ``n`` floats (a vector, plane, quaternion, colour or matrix) as float64 (n,).

    Accepts the D3DX types (their ``_v``; a _16F vector's halves are decoded), objects
    with the C field names (``x, y, z, w``; ``a, b, c, d``; ``r, g, b, a``; ``_11`` …
    ``_44``), numpy arrays and sequences of exactly ``n`` numbers (4×4 counts as 16).
    NULL (None) raises: functions where D3DX accepts NULL test for it first.
    """
    if obj is None:
        raise InvalidCallError(f"{name} is NULL; {n} floats are required")
    v = getattr(obj, "_v", None)
    if v is not None and v.dtype in (np.float32, np.uint16):     # a D3DX type or a _16F vector
        if v.size != n:
            raise InvalidCallError(f"{name} must hold {n} floats, got a {type(obj).__name__} "
                                   f"of {v.size}")
        values = half_bits_to_float(v) if v.dtype == np.uint16 else v
        return values.reshape(n).astype(np.float64)
    if not isinstance(obj, (np.ndarray, list, tuple)) and not hasattr(obj, "__array__"):
        for names in _FIELDS.get(n, ()):
            if all(hasattr(obj, f) for f in names):
                return f32([getattr(obj, f) for f in names]).astype(np.float64)
    try:
        arr = f32(obj)
    except (TypeError, ValueError) as exc:
        raise InvalidCallError(f"{name} must be {n} numbers, got {type(obj).__name__}") from exc
    if arr.size != n:
        raise InvalidCallError(f"{name} must hold {n} floats, got shape {arr.shape}")
    return arr.reshape(n).astype(np.float64)


def matrix(obj, name: str) -> np.ndarray:
    """A ``D3DXMATRIX*``/``D3DMATRIX*`` as a float64 (4, 4) array."""
    return floats(obj, 16, name).reshape(4, 4)


def rows(obj, k: int, name: str) -> np.ndarray:
    """An array of vectors (N, k) as float64: a numpy array, or a sequence of vectors."""
    if isinstance(obj, np.ndarray) and obj.dtype != object:
        arr = float_array(obj, name)
    else:
        try:
            items = list(obj)
        except TypeError as exc:
            raise InvalidCallError(f"{name} must be an array of {k}-float vectors") from exc
        if not items:
            return np.zeros((0, k))
        if not isinstance(items[0], (Real, np.number)):
            return np.stack([floats(it, k, f"{name}[{i}]") for i, it in enumerate(items)])
        arr = float_array(items, name)
    if arr.ndim == 1 and arr.size % k == 0:
        arr = arr.reshape(-1, k)
    if arr.ndim != 2 or arr.shape[1] != k:
        raise InvalidCallError(f"{name} must have shape (n, {k}), got {arr.shape}")
    return arr.astype(np.float64)


def count(n, available: int, name: str) -> int:
    """The element count ``n`` of an ``*Array`` call: defaults to all, may not exceed them."""
    if n is None:
        return available
    if not isinstance(n, Integral) or isinstance(n, bool) or n < 0:
        raise InvalidCallError(f"{name} must be a non-negative element count, got {n!r}")
    if n > available:
        raise InvalidCallError(f"{name} = {n} but only {available} elements were given")
    return int(n)


def strided(buf, stride: int, n: int, k: int, name: str) -> np.ndarray:
    """Read ``n`` vectors of ``k`` float32 each, ``stride`` bytes apart, from a C-style buffer.

    ``buf`` is anything whose bytes are the float32 layout: a numpy array (any
    numeric dtype is first converted to float32), ``bytes``/``bytearray``/``memoryview``,
    or a sequence of D3DX vectors (packed at their own size).
    """
    _check_stride(stride, k, name)
    if isinstance(buf, (bytes, bytearray, memoryview)):
        raw = np.frombuffer(buf, dtype=np.uint8)
    elif isinstance(buf, np.ndarray) and buf.dtype == np.uint8:
        raw = np.ascontiguousarray(buf).reshape(-1)
    elif isinstance(buf, np.ndarray):
        raw = np.ascontiguousarray(float_array(buf, name)).reshape(-1).view(np.uint8)
    else:
        raw = np.ascontiguousarray(f32(rows(buf, k, name))).reshape(-1).view(np.uint8)
    _check_size(raw.size, stride, n, k, name)
    picked = np.lib.stride_tricks.as_strided(raw, shape=(n, 4 * k), strides=(stride, 1),
                                             writeable=False)
    return np.ascontiguousarray(picked).view("<f4").reshape(n, k).astype(np.float64)


def _check_stride(stride, k: int, name: str) -> None:
    if not isinstance(stride, Integral) or stride < 4 * k or stride % 4:
        raise InvalidCallError(f"{name} stride must be a multiple of 4 bytes and at least "
                               f"{4 * k} (the vector size), got {stride!r}")


def _check_size(size: int, stride: int, n: int, k: int, name: str) -> None:
    need = 0 if n == 0 else (n - 1) * stride + 4 * k
    if size < need:
        raise InvalidCallError(f"{name} holds {size} bytes; {n} vectors at stride {stride} "
                               f"need {need}")


def scatter(out, stride: int, values: np.ndarray, name: str) -> None:
    """Write float32 rows ``values`` (n, k) into the writable buffer ``out`` at ``stride`` bytes."""
    n, k = values.shape
    _check_stride(stride, k, name)
    try:
        raw = np.asarray(memoryview(out).cast("B"))
    except TypeError as exc:
        raise InvalidCallError(f"{name} must be a writable contiguous buffer "
                               f"(numpy array, bytearray)") from exc
    if not raw.flags.writeable:
        raise InvalidCallError(f"{name} must be writable")
    _check_size(raw.size, stride, n, k, name)
    target = np.lib.stride_tricks.as_strided(raw, shape=(n, 4 * k), strides=(stride, 1),
                                             writeable=True)
    target[...] = np.ascontiguousarray(values, dtype="<f4").view(np.uint8).reshape(n, 4 * k)


def array_call(fname: str, args: tuple, n_extra: int, k_in: int, k_out: int, compute,
               pOut=None) -> np.ndarray:
    """Run an ``*Array`` function in either of its two accepted shapes.

    * Python shape ``(pV, *extra, n=None)``: ``pV`` is an (N, k) array or a sequence of
      vectors; the first ``n`` (default all) are transformed.
    * C shape without ``pOut``: ``(OutStride, pV, VStride, *extra, n)``, strides in bytes
      of the float32 layout, so a vertex buffer's bytes can be read in place; with the
      keyword ``pOut`` (a writable buffer) the results are also stored there at OutStride.

    ``compute(vectors (n, k_in) float64, *extra)`` returns (n, k_out); the result is always
    returned as a packed float32 (n, k_out) array.
    """
    if len(args) == 4 + n_extra and isinstance(args[0], Integral) and isinstance(args[2], Integral):
        out_stride, src, in_stride, extra, n = (args[0], args[1], args[2],
                                                args[3:3 + n_extra], args[3 + n_extra])
        if not isinstance(n, Integral) or isinstance(n, bool) or n < 0:
            raise InvalidCallError(f"{fname}: n must be a non-negative count, got {n!r}")
        _check_stride(out_stride, k_out, f"{fname} OutStride")
        vectors = strided(src, in_stride, int(n), k_in, f"{fname} pV")
    elif len(args) in (1 + n_extra, 2 + n_extra):
        if pOut is not None:
            raise InvalidCallError(f"{fname}: pOut needs the C parameter list with OutStride")
        extra = args[1:1 + n_extra]
        vectors = rows(args[0], k_in, f"{fname} pV")
        n = args[1 + n_extra] if len(args) == 2 + n_extra else None
        vectors = vectors[:count(n, len(vectors), f"{fname} n")]
    else:
        raise InvalidCallError(f"{fname} takes (pV, ..., n=None) or the C list (OutStride, pV, "
                               f"VStride, ..., n); got {len(args)} arguments")
    result = f32(compute(vectors, *extra)).reshape(len(vectors), k_out)
    if pOut is not None:
        scatter(pOut, out_stride, result, f"{fname} pOut")
    return result


def is_null(*args) -> bool:
    """True when any pointer argument is NULL (``None``), which D3DX answers with NULL or 0."""
    return any(a is None for a in args)
