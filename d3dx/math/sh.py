"""Spherical-harmonic helpers of d3dx9math.h: EvalDirection, Add, Scale, Dot, RotateZ.

Coefficients of order n are the n² real SH values of bands l = 0 … n-1, indexed
l² + l + m (m = -l … l).  D3DX's basis is the orthonormal real basis with the
Condon-Shortley phase, so odd m carry a minus sign (Y₁₋₁ = -0.4886·y, Y₁₀ =
0.4886·z, Y₁₁ = -0.4886·x).  D3DX evaluates the Cartesian polynomials with 1 in
place of x² + y² + z², so a direction that is not unit length gives the values
Windows gives (checked against its table for (1, 2, 3)) rather than those of the
normalised direction.

The coefficient arrays are numpy float32 (the C out-parameter is the return
value); inputs are anything array-like holding at least the needed floats.
D3DX only evaluates orders D3DXSH_MINORDER (2) … D3DXSH_MAXORDER (6):
``D3DXSHEvalDirection`` leaves its output untouched for other orders, so here the
fresh result stays zero; ``D3DXSHRotateZ`` treats orders below 2 as 2 and above 6
as 6, returning that many coefficients.  Add, Scale and Dot work for any order;
Dot always includes coefficient 0 (order 0 and 1 both give a[0]·b[0]).
"""

from __future__ import annotations

from math import factorial, pi, sqrt
from numbers import Integral

import numpy as np
from numpy.polynomial import Legendre, Polynomial

from pyd3d9.errors import InvalidCallError

from ._args import f32, float_array, floats, is_null, scalar

__all__ = ["D3DXSH_MINORDER", "D3DXSH_MAXORDER", "D3DXSHEvalDirection", "D3DXSHAdd",
           "D3DXSHScale", "D3DXSHDot", "D3DXSHRotateZ"]

D3DXSH_MINORDER = 2
D3DXSH_MAXORDER = 6

_COUNT = D3DXSH_MAXORDER * D3DXSH_MAXORDER
_L = np.array([l for l in range(D3DXSH_MAXORDER) for _ in range(2 * l + 1)])
_M = np.array([m for l in range(D3DXSH_MAXORDER) for m in range(-l, l + 1)])


def _basis_tables():
    """Per coefficient: the scale (normalisation and phase) and the power-series
    coefficients in z of d^|m| P_l / dz^|m|; the azimuthal part is (x + iy)^|m|."""
    scale = np.empty(_COUNT)
    z_poly = np.zeros((_COUNT, D3DXSH_MAXORDER))
    for i, (l, m) in enumerate(zip(_L, _M)):
        am = abs(int(m))
        k = sqrt((2 * l + 1) / (4 * pi) * factorial(l - am) / factorial(l + am))
        scale[i] = k if m == 0 else (-1) ** am * sqrt(2.0) * k
        coef = Legendre.basis(int(l)).deriv(am).convert(kind=Polynomial).coef
        z_poly[i, :coef.size] = coef
    return scale, z_poly


_SCALE, _Z_POLY = _basis_tables()


def _order(Order, name: str = "Order") -> int:
    if not isinstance(Order, Integral) or isinstance(Order, bool) or Order < 0:
        raise InvalidCallError(f"{name} must be a non-negative integer, got {Order!r}")
    if Order > 0xFFFF:  # Order² coefficients must be a UINT count, as the C array's length is
        raise InvalidCallError(f"{name} = {Order}: Order² coefficients do not fit in a UINT count "
                               f"(D3DX evaluates orders {D3DXSH_MINORDER}…{D3DXSH_MAXORDER})")
    return int(Order)


def _coefficients(obj, n: int, name: str) -> np.ndarray:
    """The first n floats of an SH coefficient array."""
    values = float_array(obj, name).reshape(-1)
    if values.size < n:
        raise InvalidCallError(f"{name} holds {values.size} floats; the order needs {n}")
    return values[:n].astype(np.float64)


def D3DXSHEvalDirection(Order, pDir) -> np.ndarray | None:
    """The Order² SH basis values in direction pDir (float32); zeros for orders outside 2…6.

    FLOAT* D3DXSHEvalDirection(FLOAT *pOut, UINT Order, CONST D3DXVECTOR3 *pDir);

    Python: pOut is dropped; the result is returned as a float32 numpy array, or None when an input
    is None (D3DX returns NULL).
    """
    n = _order(Order) ** 2
    if is_null(pDir):
        return None
    out = np.zeros(n, dtype=np.float32)
    if not D3DXSH_MINORDER <= Order <= D3DXSH_MAXORDER:
        return out
    x, y, z = floats(pDir, 3, "pDir")
    azimuth = (x + 1j * y) ** np.abs(_M[:n])
    around = np.where(_M[:n] > 0, azimuth.real, np.where(_M[:n] < 0, azimuth.imag, 1.0))
    along = _Z_POLY[:n] @ z ** np.arange(D3DXSH_MAXORDER)
    out[:] = f32(_SCALE[:n] * along * around)
    return out


def D3DXSHAdd(Order, pA, pB) -> np.ndarray | None:
    """a + b for the first Order² coefficients.

    FLOAT* D3DXSHAdd(FLOAT *pOut, UINT Order, CONST FLOAT *pA, CONST FLOAT *pB);

    Python: pOut is dropped; the result is returned as a float32 numpy array, or None when an input
    is None (D3DX returns NULL).
    """
    n = _order(Order) ** 2
    if is_null(pA, pB):
        return None
    return f32(_coefficients(pA, n, "pA") + _coefficients(pB, n, "pB"))


def D3DXSHScale(Order, pIn, Scale) -> np.ndarray | None:
    """pIn·Scale for the first Order² coefficients.

    FLOAT* D3DXSHScale(FLOAT *pOut, UINT Order, CONST FLOAT *pIn, CONST FLOAT Scale);

    Python: pOut is dropped; the result is returned as a float32 numpy array, or None when an input
    is None (D3DX returns NULL).
    """
    n = _order(Order) ** 2
    if is_null(pIn):
        return None
    return f32(_coefficients(pIn, n, "pIn") * scalar(Scale, "Scale"))


def D3DXSHDot(Order, pA, pB) -> float:
    """Σ a[i]·b[i] over max(Order², 1) coefficients (D3DX always includes the first).

    FLOAT D3DXSHDot(UINT Order, CONST FLOAT *pA, CONST FLOAT *pB);

    Python: returns the float; pA and pB are sequences or arrays of at least Order² floats.
    """
    n = max(_order(Order) ** 2, 1)
    if is_null(pA, pB):
        return 0.0
    return float(f32(_coefficients(pA, n, "pA") @ _coefficients(pB, n, "pB")))


def D3DXSHRotateZ(Order, Angle, pIn) -> np.ndarray | None:
    """Rotate SH coefficients by Angle about z: each (m, -m) pair turns by m·Angle.

    FLOAT* D3DXSHRotateZ(FLOAT *pOut, UINT Order, FLOAT Angle, CONST FLOAT *pIn);

    Python: pOut is dropped; the result is returned as a float32 numpy array, or None when an input
    is None (D3DX returns NULL).

    out[-m] = cos(mA)·in[-m] + sin(mA)·in[m], out[m] = cos(mA)·in[m] - sin(mA)·in[-m];
    the m = 0 (zonal) coefficients are unchanged.  Order is clamped to 2…6 as in D3DX.
    """
    order = min(max(_order(Order), D3DXSH_MINORDER), D3DXSH_MAXORDER)
    n = order * order
    if is_null(pIn):
        return None
    src = _coefficients(pIn, n, "pIn")
    angle = scalar(Angle, "Angle")
    mirror = _L[:n] * _L[:n] + _L[:n] - _M[:n]          # index of the (l, -m) partner
    m = np.abs(_M[:n])
    c, s = np.cos(m * angle), np.sin(m * angle)
    sign = np.sign(_M[:n])                              # -1 for -m, +1 for +m, 0 zonal
    return f32(c * src - sign * s * src[mirror])
