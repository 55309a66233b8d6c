"""D3DXVec2*, D3DXVec3* and D3DXVec4*: the vector functions of d3dx9math.h.

The C out-parameter is the return value (``v = D3DXVec3Normalize(a)``).  Inputs
are rounded to float32 as C would store them; each function computes in float64
and rounds its result once to float32.  Because of that, squares that overflow
or underflow float32 do not spoil a result that is itself representable:
``D3DXVec3Length`` of (1e20, 1e20, 1e20) is 1.7320508e20 and ``D3DXVec3Normalize``
of (1e-20, 0, 0) is (1, 0, 0), where a pure-float32 evaluation gives inf or loses
precision.  Results that do not fit float32 (``D3DXVec3LengthSq`` of a 1e20 vector)
are ±inf, as the FLOAT return type forces.

NULL conventions as in D3DX: a ``None`` input gives ``None`` for vector results
and 0.0 for scalar ones.  ``D3DXVec*Normalize`` of the zero vector is the zero
vector.  ``TransformCoord`` divides by w without a test, so w = 0 yields ±inf/NaN.

The ``*Array`` functions are vectorized: see :func:`d3dx.math._args.array_call`
for the two call shapes (Python: ``(pV, pM, n=None)``; C: ``(OutStride, pV, VStride,
pM, n)`` with byte strides and an optional writable ``pOut=``); their rows agree
exactly with the scalar functions because both run the same kernel.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.errors import InvalidCallError

from ._args import array_call, f32, floats, is_null, matrix, scalar
from .matrix import inverse_or_none
from .types import D3DXVECTOR2, D3DXVECTOR3, D3DXVECTOR4

_TYPES = {2: D3DXVECTOR2, 3: D3DXVECTOR3, 4: D3DXVECTOR4}


def _float(value) -> float:
    return float(f32(value))


# --- kernels on (..., k) float64 arrays --------------------------------------------------
def _length(v):
    return np.sqrt(np.sum(v * v, axis=-1))


def _normalize(v):
    n = _length(v)[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, v / np.where(n > 0, n, 1.0), 0.0)


def _hermite(v1, t1, v2, t2, s):
    s2, s3 = s * s, s * s * s
    return ((2 * s3 - 3 * s2 + 1) * v1 + (s3 - 2 * s2 + s) * t1
            + (-2 * s3 + 3 * s2) * v2 + (s3 - s2) * t2)


def _catmull_rom(v0, v1, v2, v3, s):
    s2, s3 = s * s, s * s * s
    return 0.5 * (2 * v1 + (v2 - v0) * s + (2 * v0 - 5 * v1 + 4 * v2 - v3) * s2
                  + (3 * v1 - v0 - 3 * v2 + v3) * s3)


def _homogeneous(v, w: float):
    """Extend (..., k) vectors to (..., 4) with zeros, then ``w`` in the fourth component."""
    out = np.zeros(v.shape[:-1] + (4,))
    out[..., :v.shape[-1]] = v
    if v.shape[-1] < 4:
        out[..., 3] = w
    return out


def _transform(v, m):
    """(x, y[, z], 1)·M: the full 4-vector result."""
    return _homogeneous(v, 1.0) @ m


def _transform_coord(v, m):
    """(x, y[, z], 1)·M divided by its w; D3DX tests nothing, so w = 0 gives inf/NaN."""
    r = _transform(v, m)
    with np.errstate(divide="ignore", invalid="ignore"):
        return r[..., :v.shape[-1]] / r[..., 3:4]


def _transform_normal(v, m):
    """(x, y[, z], 0)·M: only the upper-left rows of M act."""
    return (_homogeneous(v, 0.0) @ m)[..., :v.shape[-1]]


def _cross4(u, v, w):
    """The 4D cross product: the vector orthogonal to u, v and w (a cofactor expansion)."""
    a = v[..., 0] * w[..., 1] - v[..., 1] * w[..., 0]
    b = v[..., 0] * w[..., 2] - v[..., 2] * w[..., 0]
    c = v[..., 0] * w[..., 3] - v[..., 3] * w[..., 0]
    d = v[..., 1] * w[..., 2] - v[..., 2] * w[..., 1]
    e = v[..., 1] * w[..., 3] - v[..., 3] * w[..., 1]
    f = v[..., 2] * w[..., 3] - v[..., 3] * w[..., 2]
    ux, uy, uz, uw = (u[..., i] for i in range(4))
    return np.stack([uy * f - uz * e + uw * d,
                     -(ux * f) + uz * c - uw * b,
                     ux * e - uy * c + uw * a,
                     -(ux * d) + uy * b - uz * a], axis=-1)


# --- the per-dimension families ---------------------------------------------------------
#: The C parameters after pOut of each family function (d3dx9math.h); V is the vector type.
_FAMILY_PARAMS = {
    "Length": "CONST V *pV", "LengthSq": "CONST V *pV",
    "Dot": "CONST V *pV1, CONST V *pV2",
    "Add": "CONST V *pV1, CONST V *pV2", "Subtract": "CONST V *pV1, CONST V *pV2",
    "Minimize": "CONST V *pV1, CONST V *pV2", "Maximize": "CONST V *pV1, CONST V *pV2",
    "Scale": "CONST V *pV, FLOAT s", "Lerp": "CONST V *pV1, CONST V *pV2, FLOAT s",
    "Normalize": "CONST V *pV",
    "Hermite": "CONST V *pV1, CONST V *pT1, CONST V *pV2, CONST V *pT2, FLOAT s",
    "CatmullRom": "CONST V *pV0, CONST V *pV1, CONST V *pV2, CONST V *pV3, FLOAT s",
    "BaryCentric": "CONST V *pV1, CONST V *pV2, CONST V *pV3, FLOAT f, FLOAT g",
}
_SCALAR_OPS = ("Length", "LengthSq", "Dot")


def _family_prototype(k: int, op: str) -> str:
    """The C prototype of ``D3DXVec{k}{op}`` as d3dx9math.h declares it."""
    vec = f"D3DXVECTOR{k}"
    params = _FAMILY_PARAMS[op].replace("V *", f"{vec} *")
    if op in _SCALAR_OPS:
        return f"FLOAT D3DXVec{k}{op}({params});"
    return f"{vec}* D3DXVec{k}{op}({vec} *pOut, {params});"


def _family_python(vec: str, op: str) -> str:
    """How the Python form of a family function differs from C."""
    if op in _SCALAR_OPS:
        return "Python: returns the float (0.0 for a None input)."
    return f"Python: pOut is dropped; returns a new {vec}, or None when an input is None."


def _family(k: int) -> dict:
    """The functions every dimension has, for ``D3DXVEC{k}``; named ``D3DXVec{k}<Op>``."""
    kind = _TYPES[k]
    vec = kind.__name__

    def v(obj, name):
        return floats(obj, k, name)

    def wrap(values):
        return kind._wrap(values)

    def Length(pV):
        return 0.0 if is_null(pV) else _float(_length(v(pV, "pV")))

    def LengthSq(pV):
        return 0.0 if is_null(pV) else _float(np.sum(v(pV, "pV") ** 2))

    def Dot(pV1, pV2):
        return 0.0 if is_null(pV1, pV2) else _float(np.dot(v(pV1, "pV1"), v(pV2, "pV2")))

    def Add(pV1, pV2):
        return None if is_null(pV1, pV2) else wrap(v(pV1, "pV1") + v(pV2, "pV2"))

    def Subtract(pV1, pV2):
        return None if is_null(pV1, pV2) else wrap(v(pV1, "pV1") - v(pV2, "pV2"))

    def Minimize(pV1, pV2):
        return None if is_null(pV1, pV2) else wrap(np.minimum(v(pV1, "pV1"), v(pV2, "pV2")))

    def Maximize(pV1, pV2):
        return None if is_null(pV1, pV2) else wrap(np.maximum(v(pV1, "pV1"), v(pV2, "pV2")))

    def Scale(pV, s):
        return None if is_null(pV) else wrap(v(pV, "pV") * scalar(s, "s"))

    def Lerp(pV1, pV2, s):
        if is_null(pV1, pV2):
            return None
        a, b = v(pV1, "pV1"), v(pV2, "pV2")
        return wrap(a + scalar(s, "s") * (b - a))

    def Normalize(pV):
        return None if is_null(pV) else wrap(_normalize(v(pV, "pV")))

    def Hermite(pV1, pT1, pV2, pT2, s):
        if is_null(pV1, pT1, pV2, pT2):
            return None
        return wrap(_hermite(v(pV1, "pV1"), v(pT1, "pT1"), v(pV2, "pV2"), v(pT2, "pT2"),
                             scalar(s, "s")))

    def CatmullRom(pV0, pV1, pV2, pV3, s):
        if is_null(pV0, pV1, pV2, pV3):
            return None
        return wrap(_catmull_rom(v(pV0, "pV0"), v(pV1, "pV1"), v(pV2, "pV2"), v(pV3, "pV3"),
                                 scalar(s, "s")))

    def BaryCentric(pV1, pV2, pV3, f, g):
        if is_null(pV1, pV2, pV3):
            return None
        a, b, c = v(pV1, "pV1"), v(pV2, "pV2"), v(pV3, "pV3")
        return wrap(a + scalar(f, "f") * (b - a) + scalar(g, "g") * (c - a))

    docs = {
        Length: "the length |v|; 0.0 for NULL",
        LengthSq: "the squared length v·v; 0.0 for NULL",
        Dot: "the dot product; 0.0 if either is NULL",
        Add: "v1 + v2", Subtract: "v1 - v2",
        Minimize: "the componentwise minimum", Maximize: "the componentwise maximum",
        Scale: "v·s", Lerp: "v1 + s·(v2 - v1)",
        Normalize: "v/|v|, and the zero vector for the zero vector (as D3DX)",
        Hermite: "the Hermite spline through v1 (tangent t1) and v2 (tangent t2) at s",
        CatmullRom: "the Catmull-Rom spline between v1 and v2 at s (v0 and v3 shape it)",
        BaryCentric: "v1 + f·(v2 - v1) + g·(v3 - v1)",
    }
    family = {}
    for func, doc in docs.items():
        op = func.__name__
        func.__name__ = func.__qualname__ = f"D3DXVec{k}{op}"
        func.__doc__ = (f"{func.__name__}: {doc} ({vec}).\n\n"
                        f"{_family_prototype(k, op)}\n\n{_family_python(vec, op)}")
        func.__module__ = __name__
        family[func.__name__] = func
    return family


for _k in (2, 3, 4):
    globals().update(_family(_k))
del _k


# --- dimension-specific functions -------------------------------------------------------
def D3DXVec2CCW(pV1, pV2) -> float:
    """The z of the 3D cross product, x1·y2 - y1·x2: positive when v2 is counter-clockwise.

    FLOAT D3DXVec2CCW(CONST D3DXVECTOR2 *pV1, CONST D3DXVECTOR2 *pV2);

    Python: returns the float (0.0 for a None input).
    """
    if is_null(pV1, pV2):
        return 0.0
    a, b = floats(pV1, 2, "pV1"), floats(pV2, 2, "pV2")
    return _float(a[0] * b[1] - a[1] * b[0])


def D3DXVec3Cross(pV1, pV2):
    """v1 × v2 (left-handed formulas are the same as right-handed ones).

    D3DXVECTOR3* D3DXVec3Cross(D3DXVECTOR3 *pOut, CONST D3DXVECTOR3 *pV1, CONST D3DXVECTOR3 *pV2);

    Python: pOut is dropped; returns a new D3DXVECTOR3, or None when an input is None.
    """
    if is_null(pV1, pV2):
        return None
    return D3DXVECTOR3._wrap(np.cross(floats(pV1, 3, "pV1"), floats(pV2, 3, "pV2")))


def D3DXVec4Cross(pV1, pV2, pV3):
    """The 4D cross product of three vectors (orthogonal to all three).

    D3DXVECTOR4* D3DXVec4Cross(D3DXVECTOR4 *pOut, CONST D3DXVECTOR4 *pV1, CONST D3DXVECTOR4 *pV2,
        CONST D3DXVECTOR4 *pV3);

    Python: pOut is dropped; returns a new D3DXVECTOR4, or None when an input is None.
    """
    if is_null(pV1, pV2, pV3):
        return None
    return D3DXVECTOR4._wrap(_cross4(floats(pV1, 4, "pV1"), floats(pV2, 4, "pV2"),
                                     floats(pV3, 4, "pV3")))


def _transform_pair(k: int, kernel, out_k: int, name: str, doc: str):
    """A scalar transform and its ``*Array`` twin running the same kernel."""
    out_type = _TYPES[out_k]

    def scalar_form(pV, pM):
        if is_null(pV, pM):
            return None
        return out_type._wrap(kernel(floats(pV, k, "pV"), matrix(pM, "pM")))

    def array_form(*args, pOut=None):
        return array_call(f"{name}Array", args, 1, k, out_k,
                          lambda vs, m: kernel(vs, matrix(m, "pM")), pOut=pOut)

    vec, out_vec = f"D3DXVECTOR{k}", f"D3DXVECTOR{out_k}"
    scalar_form.__name__ = scalar_form.__qualname__ = name
    scalar_form.__doc__ = (f"{name}(pV, pM): {doc}.\n\n"
                           f"{out_vec}* {name}({out_vec} *pOut, CONST {vec} *pV, "
                           f"CONST D3DXMATRIX *pM);\n\n"
                           f"Python: pOut is dropped; returns a new {out_vec}, or None when an "
                           f"input is None.")
    array_form.__name__ = array_form.__qualname__ = f"{name}Array"
    array_form.__doc__ = (f"{name}Array: {name} of every vector; returns float32 (n, {out_k}).\n\n"
                          f"{out_vec}* {name}Array({out_vec} *pOut, UINT OutStride, "
                          f"CONST {vec} *pV, UINT VStride, CONST D3DXMATRIX *pM, UINT n);\n\n"
                          f"Python: call as (pV, pM, n=None) on an (n, {k}) array, or with the C "
                          f"list without pOut, (OutStride, pV, VStride, pM, n), and an optional "
                          f"writable pOut=buffer.")
    for f in (scalar_form, array_form):
        f.__module__ = __name__
    return {name: scalar_form, f"{name}Array": array_form}


for _k in (2, 3):
    globals().update(_transform_pair(_k, _transform, 4, f"D3DXVec{_k}Transform",
                                     "(v, 1)·M as a D3DXVECTOR4"))
    globals().update(_transform_pair(_k, _transform_coord, _k, f"D3DXVec{_k}TransformCoord",
                                     "(v, 1)·M divided by its w"))
    globals().update(_transform_pair(_k, _transform_normal, _k, f"D3DXVec{_k}TransformNormal",
                                     "(v, 0)·M: the direction transformed without translation"))
globals().update(_transform_pair(4, lambda v, m: v @ m, 4, "D3DXVec4Transform", "v·M"))
del _k


# --- projection ---------------------------------------------------------------------------
def _viewport(vp):
    """X, Y, Width, Height, MinZ, MaxZ of any D3DVIEWPORT9-like object (None stays None)."""
    if vp is None:
        return None
    try:
        return tuple(float(getattr(vp, f)) for f in ("X", "Y", "Width", "Height", "MinZ", "MaxZ"))
    except (AttributeError, TypeError, ValueError) as exc:
        raise InvalidCallError("pViewport must have X, Y, Width, Height, MinZ and MaxZ "
                               "(a D3DVIEWPORT9)") from exc


def _world_view_proj(pProjection, pView, pWorld):
    """W·V·P, a NULL matrix counting as identity (as later D3DX versions do)."""
    m = np.eye(4)
    for pM, name in ((pWorld, "pWorld"), (pView, "pView"), (pProjection, "pProjection")):
        if pM is not None:
            m = m @ matrix(pM, name)
    return m


def _project(vs, vp, m):
    q = _transform_coord(vs, m)
    if vp is None:
        return q
    x, y, width, height, min_z, max_z = vp
    return np.stack([x + (1.0 + q[..., 0]) * width / 2.0,
                     y + (1.0 - q[..., 1]) * height / 2.0,
                     min_z + q[..., 2] * (max_z - min_z)], axis=-1)


def _unproject(vs, vp, m):
    if vp is not None:
        x, y, width, height, min_z, max_z = vp
        with np.errstate(divide="ignore", invalid="ignore"):
            vs = np.stack([2.0 * (vs[..., 0] - x) / width - 1.0,
                           1.0 - 2.0 * (vs[..., 1] - y) / height,
                           (vs[..., 2] - min_z) / (max_z - min_z)], axis=-1)
    return _transform_coord(vs, m)


def _inverse_or_none(m):
    """The inverse of W·V·P, or None when it is singular (as D3DXMatrixInverse decides)."""
    return inverse_or_none(m)[0]


def D3DXVec3Project(pV, pViewport, pProjection, pView, pWorld):
    """Object space -> screen: TransformCoord by W·V·P, then the viewport mapping.

    D3DXVECTOR3* D3DXVec3Project(D3DXVECTOR3 *pOut, CONST D3DXVECTOR3 *pV,
        CONST D3DVIEWPORT9 *pViewport, CONST D3DXMATRIX *pProjection, CONST D3DXMATRIX *pView,
        CONST D3DXMATRIX *pWorld);

    Python: pOut is dropped; returns a new D3DXVECTOR3, or None when pV is None.

    ``(X + (1 + x)·Width/2, Y + (1 - y)·Height/2, MinZ + z·(MaxZ - MinZ))``.  A NULL
    matrix counts as identity; a NULL viewport returns the projected (clip-divided) point.
    """
    if is_null(pV):
        return None
    m = _world_view_proj(pProjection, pView, pWorld)
    return D3DXVECTOR3._wrap(_project(floats(pV, 3, "pV"), _viewport(pViewport), m))


def D3DXVec3Unproject(pV, pViewport, pProjection, pView, pWorld):
    """Screen -> object space, the exact inverse of D3DXVec3Project.

    D3DXVECTOR3* D3DXVec3Unproject(D3DXVECTOR3 *pOut, CONST D3DXVECTOR3 *pV,
        CONST D3DVIEWPORT9 *pViewport, CONST D3DXMATRIX *pProjection, CONST D3DXMATRIX *pView,
        CONST D3DXMATRIX *pWorld);

    Python: pOut is dropped; returns a new D3DXVECTOR3, or None when pV is None.

    Returns None when W·V·P is singular (no point maps back; D3DX leaves the
    result undefined there).
    """
    if is_null(pV):
        return None
    inv = _inverse_or_none(_world_view_proj(pProjection, pView, pWorld))
    if inv is None:
        return None
    return D3DXVECTOR3._wrap(_unproject(floats(pV, 3, "pV"), _viewport(pViewport), inv))


def D3DXVec3ProjectArray(*args, pOut=None):
    """D3DXVec3Project of every vector; float32 (n, 3).

    D3DXVECTOR3* D3DXVec3ProjectArray(D3DXVECTOR3 *pOut, UINT OutStride, CONST D3DXVECTOR3 *pV,
        UINT VStride, CONST D3DVIEWPORT9 *pViewport, CONST D3DXMATRIX *pProjection,
        CONST D3DXMATRIX *pView, CONST D3DXMATRIX *pWorld, UINT n);

    Python: pOut is dropped from the front of the C list (an optional writable pOut= buffer may be
    passed by keyword).

    Call as ``(pV, pViewport, pProjection, pView, pWorld, n=None)`` or with the C list
    ``(OutStride, pV, VStride, pViewport, pProjection, pView, pWorld, n[, pOut=buffer])``.
    """
    return array_call("D3DXVec3ProjectArray", args, 4, 3, 3,
                      lambda vs, vp, p, v, w: _project(vs, _viewport(vp),
                                                       _world_view_proj(p, v, w)), pOut=pOut)


class _Singular(Exception):
    """Internal signal: the unprojection matrix has no inverse."""


def D3DXVec3UnprojectArray(*args, pOut=None):
    """D3DXVec3Unproject of every vector; float32 (n, 3), or None for a singular W·V·P.

    D3DXVECTOR3* D3DXVec3UnprojectArray(D3DXVECTOR3 *pOut, UINT OutStride, CONST D3DXVECTOR3 *pV,
        UINT VStride, CONST D3DVIEWPORT9 *pViewport, CONST D3DXMATRIX *pProjection,
        CONST D3DXMATRIX *pView, CONST D3DXMATRIX *pWorld, UINT n);

    Python: pOut is dropped from the front of the C list (an optional writable pOut= buffer may be
    passed by keyword).

    Same two call shapes as :func:`D3DXVec3ProjectArray`.
    """
    def compute(vs, vp, p, v, w):
        inv = _inverse_or_none(_world_view_proj(p, v, w))
        if inv is None:
            raise _Singular
        return _unproject(vs, _viewport(vp), inv)

    try:
        return array_call("D3DXVec3UnprojectArray", args, 4, 3, 3, compute, pOut=pOut)
    except _Singular:
        return None


__all__ = sorted(name for name in globals() if name.startswith("D3DXVec"))
