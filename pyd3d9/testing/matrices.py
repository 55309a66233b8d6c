"""The few D3DX-style matrices scenes need, as float32 (4, 4) numpy arrays.

`pyd3d9` must not import `d3dx` (DESIGN §1: d3dx depends on pyd3d9, never the other way
round), yet the benchmark scenes and the harness's own tests need a camera. These follow the
documented D3DX formulas (row vectors, left-handed); SetTransform accepts the arrays directly.
"""

from __future__ import annotations

import math

import numpy as np


def identity() -> np.ndarray:
    return np.eye(4, dtype=np.float32)


def translation(x: float, y: float, z: float) -> np.ndarray:
    m = identity()
    m[3, :3] = (x, y, z)
    return m


def scaling(x: float, y: float, z: float) -> np.ndarray:
    return np.diag(np.array([x, y, z, 1.0], dtype=np.float32))


def rotation_y(angle: float) -> np.ndarray:
    """D3DXMatrixRotationY: x' = x·cos − z·sin, z' = x·sin + z·cos (left-handed)."""
    c, s = math.cos(angle), math.sin(angle)
    m = identity()
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, -s, s, c
    return m


def look_at_lh(eye, at, up) -> np.ndarray:
    """D3DXMatrixLookAtLH."""
    eye, at, up = (np.asarray(v, dtype=np.float64) for v in (eye, at, up))
    zaxis = (at - eye) / np.linalg.norm(at - eye)
    xaxis = np.cross(up, zaxis)
    xaxis /= np.linalg.norm(xaxis)
    yaxis = np.cross(zaxis, xaxis)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = xaxis, yaxis, zaxis
    m[3, :3] = (-xaxis @ eye, -yaxis @ eye, -zaxis @ eye)
    return m.astype(np.float32)


def perspective_fov_lh(fovy: float, aspect: float, zn: float, zf: float) -> np.ndarray:
    """D3DXMatrixPerspectiveFovLH."""
    y = 1.0 / math.tan(fovy / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = y / aspect, y
    m[2, 2], m[2, 3] = zf / (zf - zn), 1.0
    m[3, 2] = -zn * zf / (zf - zn)
    return m.astype(np.float32)
