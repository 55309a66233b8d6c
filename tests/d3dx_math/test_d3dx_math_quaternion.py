"""D3DXQuaternion*: Windows' results, agreement with the rotation matrices, D3DX's quirks."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from d3dx.math import *

Q = D3DXQUATERNION(1, 2, 4, 10)
R = D3DXQUATERNION(-3, 4, -5, 7)
T = D3DXQUATERNION(-1111, 111, -11, 1)
U = D3DXQUATERNION(91, -82, 7.3, -6.4)
NUL = D3DXQUATERNION(0, 0, 0, 0)


def close(got, want, rtol=1e-5, atol=1e-5):
    np.testing.assert_allclose(np.asarray(got, dtype=np.float64), want, rtol=rtol, atol=atol)


def hamilton(a, b):
    """The textbook Hamilton product a·b of (x, y, z, w) quaternions, via 2×2 complex matrices."""
    def mat(q):
        x, y, z, w = q
        return np.array([[w + 1j * x, y + 1j * z], [-y + 1j * z, w - 1j * x]])
    p = mat(a) @ mat(b)
    return np.array([p[0, 0].imag, p[0, 1].real, p[0, 1].imag, p[0, 0].real])


# --- values measured on Windows -----------------------------------------------------------
def test_windows_values():
    close(D3DXQuaternionBaryCentric(Q, R, T, 0.3, 0.78),
          (-867.444458, 87.851111, -9.937778, 3.235555))
    close(D3DXQuaternionConjugate(Q), (-1, -2, -4, 10))
    assert D3DXQuaternionDot(Q, R) == 55.0
    close(D3DXQuaternionExp(Q), (-0.216382, -0.432764, -0.8655270, -0.129449))
    close(D3DXQuaternionExp(NUL), (0, 0, 0, 1))
    close(D3DXQuaternionExp(D3DXQUATERNION(0.2, 0.1, 0.3, 0.9)),
          (0.195366, 0.097683, 0.293049, 0.930813))
    close(D3DXQuaternionIdentity(), (0, 0, 0, 1))
    close(D3DXQuaternionInverse(Q), (-1 / 121, -2 / 121, -4 / 121, 10 / 121), rtol=1e-6)
    close(D3DXQuaternionInverse(D3DXQuaternionInverse(Q)), Q, rtol=1e-6)
    assert D3DXQuaternionLength(Q) == 11.0 and D3DXQuaternionLengthSq(Q) == 121.0
    close(D3DXQuaternionLn(Q), (1, 2, 4, 0))
    close(D3DXQuaternionLn(R), (-3, 4, -5, 0))
    close(D3DXQuaternionLn(D3DXQUATERNION(1 / 11, 2 / 11, 4 / 11, 10 / 11)),
          (0.093768, 0.187536, 0.375073, 0))
    # Windows uses sin(acos w), not |xyz|, for a non-unit quaternion (Wine differs here).
    close(D3DXQuaternionLn(D3DXQUATERNION(0.2, 0.1, 0.3, 0.9)), (0.206945, 0.103473, 0.310418, 0))
    close(D3DXQuaternionMultiply(Q, R), (3, 61, -32, 85))
    close(D3DXQuaternionNormalize(Q), (1 / 11, 2 / 11, 4 / 11, 10 / 11), rtol=1e-6)
    close(D3DXQuaternionRotationAxis(D3DXVECTOR3(2, 7, 13), D3DX_PI / 3),
          (0.067116, 0.234905, 0.436251, 0.866025))
    close(D3DXQuaternionRotationAxis(D3DXVECTOR3(0, 0, 0), D3DX_PI / 3), (0, 0, 0, 0.866025))
    close(D3DXQuaternionRotationYawPitchRoll(D3DX_PI / 4, D3DX_PI / 11, D3DX_PI / 3),
          (0.303261, 0.262299, 0.410073, 0.819190))
    close(D3DXQuaternionSlerp(Q, R, 0.3), (-0.2, 2.6, 1.3, 9.1))
    close(D3DXQuaternionSlerp(Q, T, 0.3), (334, -31.9, 6.1, 6.7))
    close(D3DXQuaternionSlerp(D3DXQUATERNION(0.1, 0.2, 0.3, 0.4),
                              D3DXQUATERNION(0.5, 0.6, 0.7, 0.8), 0.3),
          (0.239485, 0.346580, 0.453676, 0.560772))
    close(D3DXQuaternionSquad(Q, R, T, U, 0.3), (-156.296, 30.242, -2.5022, 7.3576))
    axis, angle = D3DXQuaternionToAxisAngle(D3DXQUATERNION(1 / 22, 2 / 22, 4 / 22, 10 / 22))
    close(axis, (1 / 22, 2 / 22, 4 / 22), rtol=1e-6)
    assert angle == pytest.approx(2.197869, abs=1e-6)
    axis, angle = D3DXQuaternionToAxisAngle(NUL)
    close(axis, (0, 0, 0))
    assert angle == pytest.approx(np.pi, abs=1e-6)


ROTATION_MATRIX_CASES = [
    ((10, 20, 30), (2.368682, 0.768221, -0.384111, 3.905125)),     # trace > 0
    ((-10, -60, 40), (1.233905, -0.237290, 5.267827, -0.284747)),  # largest is _33
    ((-10, 60, -80), (0.651031, 6.144103, -0.203447, 0.488273)),   # largest is _22
    ((-10, 10, -0.9), (1.709495, 2.339872, -0.534217, 1.282122)),
    ((-10, 10, 0.0), (1.745743, 2.291288, -0.545545, 1.309307)),   # trace exactly 0
    ((-10, 10, 0.01), (18.408188, 5.970223, -2.985111, 0.502494)),
    ((-10, 10, 0.5), (15.105186, 4.898980, -2.449490, 0.612372)),
    ((-10, 10, 2.0), (10.680980, 3.464102, -1.732051, 0.866025)),
]


@pytest.mark.parametrize("diagonal, want", ROTATION_MATRIX_CASES)
def test_rotation_matrix_branches_windows_values(diagonal, want):
    m = D3DXMATRIX(10, 5, 7, 8, 11, 20, 16, 33, 19, -21, 30, 43, 2, 3, -4, 48)
    m._11, m._22, m._33 = diagonal
    close(D3DXQuaternionRotationMatrix(m), want)


def test_identity_and_null():
    assert D3DXQuaternionIsIdentity(D3DXQUATERNION(0, 0, 0, 1))
    assert not D3DXQuaternionIsIdentity(Q) and not D3DXQuaternionIsIdentity(None)
    assert D3DXQuaternionConjugate(None) is None and D3DXQuaternionDot(None, R) == 0.0
    assert D3DXQuaternionLength(None) == 0.0 and D3DXQuaternionSquadSetup(None, Q, R, T) == \
        (None, None, None)


# --- quirks and edge cases ------------------------------------------------------------
def test_multiply_is_reversed_hamilton_and_matches_matrices():
    close(D3DXQuaternionMultiply(Q, R), hamilton(np.asarray(R), np.asarray(Q)))
    a = D3DXQuaternionRotationYawPitchRoll(0.3, -1.1, 2.0)
    b = D3DXQuaternionRotationAxis(D3DXVECTOR3(1, 2, 3), 0.7)
    close(D3DXMatrixRotationQuaternion(D3DXQuaternionMultiply(a, b)),
          D3DXMatrixMultiply(D3DXMatrixRotationQuaternion(a), D3DXMatrixRotationQuaternion(b)),
          atol=1e-6)
    close(a * b, D3DXQuaternionMultiply(a, b))


def test_slerp_nearly_equal_is_unnormalised_lerp():
    a = D3DXQuaternionRotationAxis(D3DXVECTOR3(0, 1, 0), 0.01)
    b = D3DXQuaternionRotationAxis(D3DXVECTOR3(0, 1, 0), 0.02)     # 1 - dot ≈ 1.25e-5
    A, B = np.asarray(a, np.float64), np.asarray(b, np.float64)
    close(D3DXQuaternionSlerp(a, b, 0.5), 0.5 * A + 0.5 * B, rtol=1e-7, atol=1e-8)
    same = D3DXQuaternionSlerp(a, a, 0.37)
    close(same, A, rtol=1e-7)
    # The shorter arc: -b is the same rotation, and slerp flips it back.
    close(D3DXQuaternionSlerp(a, -b, 0.5), 0.5 * A + 0.5 * B, rtol=1e-7, atol=1e-8)


@settings(max_examples=40, deadline=None)
@given(st.floats(-3, 3, width=32), st.floats(-3, 3, width=32), st.floats(0, 1, width=32))
def test_slerp_follows_the_great_circle(a1, a2, t):
    axis = D3DXVECTOR3(1, -2, 0.5)
    q1, q2 = D3DXQuaternionRotationAxis(axis, a1), D3DXQuaternionRotationAxis(axis, a2)
    got = D3DXQuaternionSlerp(q1, q2, t)
    Q1, Q2 = np.asarray(q1, np.float64), np.asarray(q2, np.float64)
    dot = Q1 @ Q2
    if 1.0 - abs(dot) <= 0.001:     # D3DX's lerp branch, not renormalised
        close(got, (1 - np.float32(t)) * Q1 + np.float32(t) * np.sign(dot) * Q2, atol=1e-6)
        return
    half = (np.float32(a2) - np.float32(a1)) / 2.0
    if np.cos(half) < 0:                                    # slerp takes the shorter way
        half = half - np.pi if half > 0 else half + np.pi
    want = D3DXQuaternionRotationAxis(axis, np.float32(a1) + 2 * np.float64(t) * half)
    close(got, want, atol=2e-5)


def test_ln_exp_round_trip_and_domain():
    q = D3DXQuaternionRotationAxis(D3DXVECTOR3(3, -1, 2), 1.2)
    close(D3DXQuaternionExp(D3DXQuaternionLn(q)), q, atol=1e-6)
    close(D3DXQuaternionLn(D3DXQUATERNION(0.5, 0.5, 0.5, -1.0)), (0.5, 0.5, 0.5, 0))
    close(D3DXQuaternionLn(D3DXQUATERNION(0, 0, 0, 1)), (0, 0, 0, 0))
    axis, angle = D3DXQuaternionToAxisAngle(Q)                  # |w| > 1: acos is undefined
    close(axis, (1, 2, 4))
    assert np.isnan(angle)


def test_inverse_and_normalize_of_zero():
    assert list(D3DXQuaternionNormalize(NUL)) == [0.0] * 4
    assert np.all(np.isnan(np.asarray(D3DXQuaternionInverse(NUL))))


def test_extreme_magnitudes():
    big = D3DXQUATERNION(1e20, 1e20, 1e20, 1e20)
    assert D3DXQuaternionLength(big) == pytest.approx(2e20, rel=1e-7)
    close(D3DXQuaternionNormalize(big), (0.5, 0.5, 0.5, 0.5), rtol=1e-7)
    close(D3DXQuaternionNormalize(D3DXQUATERNION(0, 1e-20, 0, 0)), (0, 1, 0, 0), rtol=1e-7)
    assert D3DXQuaternionLengthSq(big) == np.inf
    close(D3DXQuaternionInverse(D3DXQUATERNION(0, 0, 0, 1e20)), (0, 0, 0, 1e-20), rtol=1e-6)


def test_squad_setup_and_squad():
    axis = D3DXVECTOR3(0, 0, 1)
    keys = [D3DXQuaternionRotationAxis(axis, a) for a in (0.0, 0.5, 1.0, 1.5)]
    a, b, c = D3DXQuaternionSquadSetup(*keys)
    # Evenly spaced keys on one great circle: the tangents vanish, the controls are the keys.
    close(a, keys[1], atol=1e-6)
    close(b, keys[2], atol=1e-6)
    close(c, keys[2], atol=1e-7)
    for t in (0.0, 0.25, 0.5, 1.0):
        close(D3DXQuaternionSquad(keys[1], a, b, c, t), D3DXQuaternionSlerp(keys[1], keys[2], t),
              atol=1e-6)
    # Keys given with the opposite sign are flipped onto the shortest path first.
    a2, b2, c2 = D3DXQuaternionSquadSetup(-keys[0], keys[1], -keys[2], keys[3])
    close(a2, a, atol=1e-6)
    close(b2, b, atol=1e-6)
    close(c2, c, atol=1e-7)
    # Uneven keys: the spline still starts at q1 and ends at c = q2.
    keys = [D3DXQuaternionRotationYawPitchRoll(*ypr)
            for ypr in ((0, 0, 0), (0.4, 0.1, 0.0), (0.2, 0.9, 0.3), (1.0, 1.0, 1.0))]
    a, b, c = D3DXQuaternionSquadSetup(*keys)
    close(D3DXQuaternionSquad(keys[1], a, b, c, 0.0), keys[1], atol=1e-6)
    close(D3DXQuaternionSquad(keys[1], a, b, c, 1.0), c, atol=1e-6)
    close(c, keys[2], atol=1e-7)


def test_barycentric_corners():
    qs = [D3DXQuaternionRotationYawPitchRoll(*ypr) for ypr in ((0.1, 0, 0), (0, 0.5, 0), (0, 0, 1))]
    close(D3DXQuaternionBaryCentric(*qs, 1.0, 0.0), qs[1], atol=1e-6)
    close(D3DXQuaternionBaryCentric(*qs, 0.0, 1.0), qs[2], atol=1e-6)
    with np.errstate(all="ignore"):
        assert np.all(np.isnan(np.asarray(D3DXQuaternionBaryCentric(*qs, 0.0, 0.0))))


@settings(max_examples=40, deadline=None)
@given(st.floats(-3, 3, width=32), st.floats(-1.5, 1.5, width=32), st.floats(-3, 3, width=32))
def test_quaternions_agree_with_matrices(yaw, pitch, roll):
    q = D3DXQuaternionRotationYawPitchRoll(yaw, pitch, roll)
    m = D3DXMatrixRotationYawPitchRoll(yaw, pitch, roll)
    close(D3DXMatrixRotationQuaternion(q), m, atol=2e-6)
    back = D3DXQuaternionRotationMatrix(m)
    sign = 1.0 if np.dot(np.asarray(back), np.asarray(q)) >= 0 else -1.0
    close(np.asarray(back) * sign, q, atol=2e-6)
    axis, angle = D3DXQuaternionToAxisAngle(q)
    # 2·acos(w) is ill-conditioned near w = 1 (float32 w), so tiny angles are skipped.
    if np.linalg.norm(np.asarray(axis)) > 0.05:
        close(D3DXMatrixRotationAxis(axis, angle), m, atol=1e-5)
