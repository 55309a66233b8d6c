"""Rotation kernels shared by the matrix and quaternion functions (float64 numpy).

Both directions follow d3dx9math's conventions (spec §9): row vectors, so a
rotation matrix's rows are the images of the axes, and quaternions are
(x, y, z, w).  Neither direction normalises its input (spec §12 item 20):
a non-unit quaternion gives a scaled, non-orthogonal matrix, and a non-rotation
matrix gives whatever the trace formulas make of it — exactly what D3DX returns.
"""

from __future__ import annotations

import numpy as np


def matrix_from_quaternion(q: np.ndarray) -> np.ndarray:
    """D3DXMatrixRotationQuaternion: the 4×4 matrix of (x, y, z, w), not normalised."""
    x, y, z, w = q
    m = np.eye(4)
    m[0, :3] = (1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w))
    m[1, :3] = (2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w))
    m[2, :3] = (2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y))
    return m


def quaternion_from_matrix(m: np.ndarray) -> np.ndarray:
    """D3DXQuaternionRotationMatrix from the upper 3×3 of ``m``.

    With trace _11 + _22 + _33 > 0, w = sqrt(trace + 1)/2 and x, y, z come from the
    antisymmetric part; otherwise the branch of the largest diagonal element is taken
    (ties go to the earlier axis), which keeps the square root away from zero.
    """
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        return np.array([(m[1, 2] - m[2, 1]) / s, (m[2, 0] - m[0, 2]) / s,
                         (m[0, 1] - m[1, 0]) / s, s / 4.0])
    i = 0
    if m[1, 1] > m[0, 0]:
        i = 1
    if m[2, 2] > m[i, i]:
        i = 2
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
    q = np.empty(4)
    q[i] = s / 4.0
    q[j] = (m[i, j] + m[j, i]) / s
    q[k] = (m[i, k] + m[k, i]) / s
    q[3] = (m[j, k] - m[k, j]) / s
    return q


def quaternion_yaw_pitch_roll(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """D3DXQuaternionRotationYawPitchRoll, from half-angle sines and cosines."""
    sy, cy = np.sin(yaw / 2), np.cos(yaw / 2)
    sp, cp = np.sin(pitch / 2), np.cos(pitch / 2)
    sr, cr = np.sin(roll / 2), np.cos(roll / 2)
    return np.array([sy * cp * sr + cy * sp * cr,
                     sy * cp * cr - cy * sp * sr,
                     cy * cp * sr - sy * sp * cr,
                     cy * cp * cr + sy * sp * sr])


def quaternion_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """D3DXQuaternionRotationAxis: (sin(a/2)·normalize(axis), cos(a/2)); a zero axis stays zero."""
    n = np.linalg.norm(axis)
    unit = axis / n if n > 0 else np.zeros(3)
    return np.append(np.sin(angle / 2) * unit, np.cos(angle / 2))
