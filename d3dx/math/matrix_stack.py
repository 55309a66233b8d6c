"""ID3DXMatrixStack and D3DXCreateMatrixStack.

A stack of world matrices for walking a scene hierarchy.  As in D3DX the stack
starts with one identity matrix; ``Pop`` on that last entry succeeds and changes
nothing.  The plain methods multiply on the right (``top = top·M``: the new
transform happens after the current one, about the world origin); the ``*Local``
methods multiply on the left (``top = M·top``: about the object's local origin).

It is a COM object (pyd3d9.com.IUnknown): ``AddRef``/``Release`` return the new
count, and methods called after the final ``Release`` raise.  ``GetTop`` returns a
copy of the top matrix (C returns a pointer into the stack).
"""

from __future__ import annotations

from numbers import Integral

import numpy as np

from pyd3d9.com import IUnknown
from pyd3d9.errors import D3D_OK, InvalidCallError

from ._args import floats, matrix, scalar
from .matrix import rotation_axis, yaw_pitch_roll
from .types import D3DXMATRIX

__all__ = ["ID3DXMatrixStack", "LPD3DXMATRIXSTACK", "D3DXCreateMatrixStack"]


class ID3DXMatrixStack(IUnknown):
    """The matrix stack; create it with :func:`D3DXCreateMatrixStack`."""

    _interfaces = ("ID3DXMatrixStack",)

    def __init__(self) -> None:
        super().__init__()
        self._stack = [np.eye(4, dtype=np.float32)]

    def _top(self) -> np.ndarray:
        return self._stack[-1].astype(np.float64)

    def _set(self, m: np.ndarray) -> int:
        with np.errstate(over="ignore"):
            self._stack[-1] = m.astype(np.float32)
        return D3D_OK

    @staticmethod
    def _need(value, name: str):
        if value is None:
            raise InvalidCallError(f"{name} is NULL")
        return value

    def Push(self) -> int:
        """Duplicate the top matrix.

        HRESULT Push();

        Python: returns D3D_OK.
        """
        self._stack.append(self._stack[-1].copy())
        return D3D_OK

    def Pop(self) -> int:
        """Drop the top matrix; the last one stays (and D3D_OK is returned).

        HRESULT Pop();

        Python: returns D3D_OK.
        """
        if len(self._stack) > 1:
            self._stack.pop()
        return D3D_OK

    def LoadIdentity(self) -> int:
        """Replace the top matrix with the identity.

        HRESULT LoadIdentity();

        Python: returns D3D_OK.
        """
        return self._set(np.eye(4))

    def LoadMatrix(self, pM) -> int:
        """Replace the top matrix with pM.

        HRESULT LoadMatrix(CONST D3DXMATRIX *pM);

        Python: returns D3D_OK.
        """
        return self._set(matrix(self._need(pM, "pM"), "pM"))

    def MultMatrix(self, pM) -> int:
        """top = top·M.

        HRESULT MultMatrix(CONST D3DXMATRIX *pM);

        Python: returns D3D_OK.
        """
        return self._set(self._top() @ matrix(self._need(pM, "pM"), "pM"))

    def MultMatrixLocal(self, pM) -> int:
        """top = M·top.

        HRESULT MultMatrixLocal(CONST D3DXMATRIX *pM);

        Python: returns D3D_OK.
        """
        return self._set(matrix(self._need(pM, "pM"), "pM") @ self._top())

    def _axis(self, pV, Angle) -> np.ndarray:
        return rotation_axis(floats(self._need(pV, "pV"), 3, "pV"), scalar(Angle, "Angle"))

    def RotateAxis(self, pV, Angle) -> int:
        """top = top·RotationAxis(pV, Angle).

        HRESULT RotateAxis(CONST D3DXVECTOR3 *pV, FLOAT Angle);

        Python: returns D3D_OK.
        """
        return self._set(self._top() @ self._axis(pV, Angle))

    def RotateAxisLocal(self, pV, Angle) -> int:
        """top = RotationAxis(pV, Angle)·top.

        HRESULT RotateAxisLocal(CONST D3DXVECTOR3 *pV, FLOAT Angle);

        Python: returns D3D_OK.
        """
        return self._set(self._axis(pV, Angle) @ self._top())

    @staticmethod
    def _ypr(Yaw, Pitch, Roll) -> np.ndarray:
        return yaw_pitch_roll(scalar(Yaw, "Yaw"), scalar(Pitch, "Pitch"), scalar(Roll, "Roll"))

    def RotateYawPitchRoll(self, Yaw, Pitch, Roll) -> int:
        """top = top·RotationYawPitchRoll(Yaw, Pitch, Roll).

        HRESULT RotateYawPitchRoll(FLOAT Yaw, FLOAT Pitch, FLOAT Roll);

        Python: returns D3D_OK.
        """
        return self._set(self._top() @ self._ypr(Yaw, Pitch, Roll))

    def RotateYawPitchRollLocal(self, Yaw, Pitch, Roll) -> int:
        """top = RotationYawPitchRoll(Yaw, Pitch, Roll)·top.

        HRESULT RotateYawPitchRollLocal(FLOAT Yaw, FLOAT Pitch, FLOAT Roll);

        Python: returns D3D_OK.
        """
        return self._set(self._ypr(Yaw, Pitch, Roll) @ self._top())

    @staticmethod
    def _scale(x, y, z) -> np.ndarray:
        return np.diag([scalar(x, "x"), scalar(y, "y"), scalar(z, "z"), 1.0])

    def Scale(self, x, y, z) -> int:
        """top = top·Scaling(x, y, z).

        HRESULT Scale(FLOAT x, FLOAT y, FLOAT z);

        Python: returns D3D_OK.
        """
        return self._set(self._top() @ self._scale(x, y, z))

    def ScaleLocal(self, x, y, z) -> int:
        """top = Scaling(x, y, z)·top.

        HRESULT ScaleLocal(FLOAT x, FLOAT y, FLOAT z);

        Python: returns D3D_OK.
        """
        return self._set(self._scale(x, y, z) @ self._top())

    @staticmethod
    def _translate(x, y, z) -> np.ndarray:
        m = np.eye(4)
        m[3, :3] = (scalar(x, "x"), scalar(y, "y"), scalar(z, "z"))
        return m

    def Translate(self, x, y, z) -> int:
        """top = top·Translation(x, y, z).

        HRESULT Translate(FLOAT x, FLOAT y, FLOAT z);

        Python: returns D3D_OK.
        """
        return self._set(self._top() @ self._translate(x, y, z))

    def TranslateLocal(self, x, y, z) -> int:
        """top = Translation(x, y, z)·top.

        HRESULT TranslateLocal(FLOAT x, FLOAT y, FLOAT z);

        Python: returns D3D_OK.
        """
        return self._set(self._translate(x, y, z) @ self._top())

    def GetTop(self) -> D3DXMATRIX:
        """A copy of the top matrix.

        D3DXMATRIX* GetTop();

        Python: returns a copy of the top matrix (a D3DXMATRIX), not a pointer into the stack.
        """
        return D3DXMATRIX._wrap(self._stack[-1].copy())

    def _free(self) -> None:
        self._stack = []


#: The SDK's pointer typedef, for ports that name the type.
LPD3DXMATRIXSTACK = ID3DXMatrixStack


def D3DXCreateMatrixStack(Flags=0) -> ID3DXMatrixStack:
    """``D3DXCreateMatrixStack(Flags, ppStack)`` → the new stack (refcount 1).

    HRESULT D3DXCreateMatrixStack(DWORD Flags, LPD3DXMATRIXSTACK *ppStack);

    Python: the out-parameter ppStack is the return value (refcount 1).

    Flags is unused by D3DX (pass 0); it must still be a DWORD.
    """
    if not isinstance(Flags, Integral) or not 0 <= Flags <= 0xFFFFFFFF:
        raise InvalidCallError(f"Flags must be a DWORD (use 0), got {Flags!r}")
    return ID3DXMatrixStack()
