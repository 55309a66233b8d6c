"""`hal.vertex.row_times_matrix` gives contract §2's float32 sums, element (i, c) =
``((v_i0·M0c + v_i1·M1c) + v_i2·M2c) + v_i3·M3c``, bit for bit whether it broadcasts rows (few
rows) or works column by column (many rows), with one matrix or one per row, through NaN,
infinities and signed zeros (NaN compared as NaN against the scalar oracle, whose NaN sign
may differ from vectorized arithmetic's; the two paths are compared byte for byte)."""

import numpy as np
import pytest

from pyd3d9.hal.vertex import _COLUMNS_MIN, row_times_matrix


def _element(v, m, i: int, c: int) -> np.float32:
    """One element, in float32 scalars (the oracle)."""
    f = np.float32
    return ((f(v[i, 0]) * f(m[0, c]) + f(v[i, 1]) * f(m[1, c])) + f(v[i, 2]) * f(m[2, c])) \
        + f(v[i, 3]) * f(m[3, c])


def _rows(n: int, seed: int):
    rng = np.random.default_rng(seed)
    v = (rng.standard_normal((n, 4)) * 1e3).astype(np.float32)
    v[::7, 1] = np.nan
    v[::5, 2] = -0.0
    v[::11, 0] = np.inf
    return v


@pytest.mark.parametrize("per_row", [False, True])
@pytest.mark.parametrize("n", [3, _COLUMNS_MIN - 1, _COLUMNS_MIN, 3 * _COLUMNS_MIN + 5])
def test_row_times_matrix_is_the_float32_sum(n, per_row):
    rng = np.random.default_rng(n)
    v = _rows(n, n + 1)
    if per_row:
        m = rng.standard_normal((n, 4, 4)).astype(np.float32)
        m[::3, 1, 2] = -np.inf
        m[::4, 0, 0] = -0.0
    else:
        m = rng.standard_normal((4, 4)).astype(np.float32)
        m[2, 1] = -0.0
    with np.errstate(all="ignore"):
        got = row_times_matrix(v, m)
        assert got.dtype == np.float32 and got.shape == (n, 4)
        for i in list(range(0, n, max(1, n // 40))) + [n - 1]:
            for c in range(4):
                want = _element(v, m[i] if per_row else m, i, c)
                if np.isnan(want):              # a NaN's sign bit is not part of the sum
                    assert np.isnan(got[i, c]), (i, c)
                else:
                    assert got[i, c].tobytes() == want.tobytes(), (i, c)
        # the column-by-column path and the broadcast path agree on every element
        pieces = [row_times_matrix(v[a:a + 8], m[a:a + 8] if per_row else m) for a in range(0, n, 8)]
        assert got.tobytes() == np.concatenate(pieces).tobytes()
