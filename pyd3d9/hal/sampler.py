"""The HAL sampler: all fragments of a draw at once, specialised per sampler state.

:func:`build_sampler` turns a sampler's state row into a ``SamplerKey`` and returns the
function built for that key (cached): a state combination that never needs a LOD
(MIPFILTER NONE with equal, non-anisotropic MAG and MIN filters) skips derivatives, log2 and
level selection, and point sampling with CLAMP on every axis is one clip and one gather.
Everything else runs the general path of contract §12, vectorised with numpy: fragments are
grouped by (cube face, mip level), texel indices are int64, blends float32.

The REF twin (`pyd3d9/ref/sampler.py`) is scalar and independent; both follow contract §12
to the bit.  The exact log2 here is a table of the 256 float32 thresholds
``2^((2k−1)/512)`` rounded up, built once with integer arithmetic, searched per fragment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidCallError

__all__ = ["SamplerKey", "sampler_key", "build_sampler"]

F = np.float32
_WRAP, _MIRROR, _CLAMP, _BORDER, _MIRRORONCE = 1, 2, 3, 4, 5
_POINT, _LINEAR, _ANISO = 1, 2, 3
_MIP_NONE, _MIP_POINT, _MIP_LINEAR = 0, 1, 2
_R_ZERO, _R_INF = -(1 << 30), 1 << 30


@dataclass(frozen=True)
class SamplerKey:
    """Everything about one sampler that shapes the code (contract §12 decodings)."""

    kind: str
    address: tuple
    border: int
    mag: int
    min: int
    mip: int
    bias_bits: int
    max_mip: int
    max_aniso: int


def _filter_kind(v: int) -> int:
    return {2: _LINEAR, 6: _LINEAR, 7: _LINEAR, 3: _ANISO}.get(v, _POINT)


def sampler_key(kind: str, ss) -> SamplerKey:
    """The key of sampler state row `ss` (indexed by D3DSAMP id) for a texture of `kind`."""
    if kind not in ("2d", "cube", "volume"):
        raise InvalidCallError(f"texture kind must be '2d', 'cube' or 'volume', got {kind!r}")
    row = [int(v) & 0xFFFFFFFF for v in ss]
    if len(row) < 12:
        raise InvalidCallError(f"a sampler state row needs D3DSAMP ids 0 … 11, got {len(row)} values")
    addr = tuple(m if 1 <= m <= 5 else _WRAP for m in row[1:4])
    if kind == "cube":
        addr = (_CLAMP, _CLAMP, _CLAMP)
    mip = row[7] if row[7] in (_MIP_POINT, _MIP_LINEAR) else _MIP_NONE
    return SamplerKey(kind, addr, row[4], _filter_kind(row[5]), _filter_kind(row[6]), mip,
                      row[8], row[9], min(max(row[10], 1), 16))


# --- exact log2 in 1/256 steps ----------------------------------------------------------------

def _threshold_table() -> np.ndarray:
    """t_k (k = 1 … 256): the smallest float32 m in [1, 2) with m^512 ≥ 2^(2k−1)."""
    out = []
    for k in range(1, 257):
        # m = M·2^-23; m^512 ≥ 2^(2k−1)  ⇔  M^512 ≥ 2^(2k − 1 + 23·512)
        bound = 1 << (2 * k - 1 + 23 * 512)
        guess = int(2.0 ** ((2 * k - 1) / 512) * (1 << 23))
        lo, hi = max(guess - 4, 1 << 23), min(guess + 4, (1 << 24) - 1)
        while lo < hi:                       # smallest M in [lo, hi] with M^512 ≥ bound
            mid = (lo + hi) // 2
            if mid ** 512 >= bound:
                hi = mid
            else:
                lo = mid + 1
        assert lo ** 512 >= bound > (lo - 1) ** 512
        out.append(lo / float(1 << 23))
    return np.array(out, dtype=np.float32)


_THRESHOLDS = _threshold_table()


def log2_256(rho: np.ndarray) -> np.ndarray:
    """R = floor(256·log2(rho) + 1/2) exactly, int64, for float32 rho (contract §12)."""
    rho = np.asarray(rho, dtype=np.float32)
    finite = np.isfinite(rho) & (rho > 0)
    safe = np.where(finite, rho, F(1))
    mant, exp = np.frexp(safe)
    m = mant * F(2)
    k = np.searchsorted(_THRESHOLDS, m, side="right").astype(np.int64)
    r = 256 * (exp.astype(np.int64) - 1) + k
    r = np.where(rho == 0, _R_ZERO, r)
    r = np.where(np.isposinf(rho), _R_INF, r)
    return np.where(np.isnan(rho), 0, r)


def _round256(x) -> np.ndarray:
    """floor(x·256 + 0.5) after NaN → 0 and clamping to ±2^20 (biases, explicit LOD)."""
    x = np.asarray(x, dtype=np.float32).astype(np.float64)
    x = np.clip(np.where(np.isnan(x), 0.0, x), -2.0 ** 20, 2.0 ** 20)
    return np.floor(x * 256.0 + 0.5).astype(np.int64)


# --- texel coordinates, addressing, blending --------------------------------------------------

def _snap(x: np.ndarray) -> np.ndarray:
    x = np.where(np.isnan(x), F(0), x)
    x = np.clip(x, F(-2.0 ** 40), F(2.0 ** 40))
    return np.floor(x.astype(np.float64) * 256.0 + 0.5).astype(np.int64)


def _address(i: np.ndarray, n: int, mode: int):
    """(index, inside) arrays: the addressed index and False where the border colour applies."""
    pow2 = n & (n - 1) == 0           # int64 two's complement: i & (n − 1) is i mod n
    if mode == _MIRROR:
        k = (i & (2 * n - 1)) if pow2 else np.mod(i, 2 * n)
        return np.where(k < n, k, 2 * n - 1 - k), None
    if mode == _CLAMP:
        return np.clip(i, 0, n - 1), None
    if mode == _MIRRORONCE:
        return np.minimum(np.where(i < 0, -1 - i, i), n - 1), None
    if mode == _BORDER:
        return np.clip(i, 0, n - 1), (i >= 0) & (i < n)
    return ((i & (n - 1)) if pow2 else np.mod(i, n)), None


def _blend(a: np.ndarray, b: np.ndarray, f: np.ndarray) -> np.ndarray:
    f = f[:, None]
    out = np.subtract(b, a)
    out *= f
    out += a
    keep = a == b
    keep |= f == 0
    np.copyto(out, a, where=keep)
    return out


class _Level:
    """One level array with its per-axis sizes (w, h[, d]) and the fetch of addressed texels."""

    def __init__(self, arr: np.ndarray, modes, border: np.ndarray):
        self.arr = arr
        self.sizes = (arr.shape[1], arr.shape[0]) if arr.ndim == 3 else \
            (arr.shape[2], arr.shape[1], arr.shape[0])
        self.modes = modes
        self.border = border
        self.flat = arr.reshape(-1, 4)
        self.strides = (1, self.sizes[0], self.sizes[0] * self.sizes[1])

    def fetch(self, idx):
        """Texels at integer indices (one int64 array per axis), addressed per axis."""
        flat, inside = None, None
        for i, n, m, step in zip(idx, self.sizes, self.modes, self.strides):
            a, ok = _address(i, n, m)
            flat = a if flat is None else flat + a * step
            if ok is not None:
                inside = ok if inside is None else inside & ok
        texels = np.take(self.flat, flat, axis=0)
        if inside is not None:
            texels = np.where(inside[:, None], texels, self.border)
        return texels

    def point(self, c: np.ndarray) -> np.ndarray:
        return self.fetch([_snap(c[:, j] * F(n)) >> 8 for j, n in enumerate(self.sizes)])

    def linear(self, c: np.ndarray) -> np.ndarray:
        xs = [_snap(c[:, j] * F(n) - F(0.5)) for j, n in enumerate(self.sizes)]
        i0 = [x >> 8 for x in xs]
        w = [(x & 255).astype(np.float32) / F(256) for x in xs]

        def plane(dk):
            extra = [] if dk is None else [i0[2] + dk]
            t00 = self.fetch([i0[0], i0[1]] + extra)
            t10 = self.fetch([i0[0] + 1, i0[1]] + extra)
            t01 = self.fetch([i0[0], i0[1] + 1] + extra)
            t11 = self.fetch([i0[0] + 1, i0[1] + 1] + extra)
            return _blend(_blend(t00, t10, w[0]), _blend(t01, t11, w[0]), w[1])

        if len(self.sizes) == 2:
            return plane(None)
        return _blend(plane(0), plane(1), w[2])


# --- cube faces -------------------------------------------------------------------------------

# face -> sc component, sc sign, tc component, tc sign (spec §7); ma is the major axis.
_CUBE_S = np.array([2, 2, 0, 0, 0, 0])
_CUBE_SS = np.array([-1, 1, 1, 1, 1, -1], dtype=np.float32)
_CUBE_T = np.array([1, 1, 2, 2, 1, 1])
_CUBE_TS = np.array([-1, -1, 1, -1, -1, -1], dtype=np.float32)


def cube_faces(r: np.ndarray):
    """(face, axis) per direction row; ties go to X, then Y (spec §11.6)."""
    a = np.abs(r)
    is_x = (a[:, 0] >= a[:, 1]) & (a[:, 0] >= a[:, 2])
    is_y = ~is_x & (a[:, 1] >= a[:, 2])
    axis = np.where(is_x, 0, np.where(is_y, 1, 2))
    major = r[np.arange(len(r)), axis]
    return 2 * axis + (major < 0), axis


def _cube(r, ddx, ddy):
    n = np.arange(len(r))
    face, axis = cube_faces(r)
    m = np.abs(r[n, axis])
    qs = (r[n, _CUBE_S[face]] * _CUBE_SS[face]) / m
    qt = (r[n, _CUBE_T[face]] * _CUBE_TS[face]) / m
    uv = np.stack([(qs + F(1)) * F(0.5), (qt + F(1)) * F(0.5)], axis=1)

    def face_d(d):
        if d is None:
            return None
        sign = np.where(face % 2 == 0, F(1), F(-1))
        dm = d[n, axis] * sign
        du = ((d[n, _CUBE_S[face]] * _CUBE_SS[face] - qs * dm) / m) * F(0.5)
        dv = ((d[n, _CUBE_T[face]] * _CUBE_TS[face] - qt * dm) / m) * F(0.5)
        return np.stack([du, dv], axis=1)

    return face, uv, face_d(ddx), face_d(ddy)


# --- building ----------------------------------------------------------------------------------

_BUILT: dict = {}


def build_sampler(kind: str, ss):
    """The sampling function for a texture of `kind` ("2d", "cube", "volume") and states `ss`.

    Returns ``fn(image, coords, ddx=None, ddy=None, bias=None, lod=None) -> (n, 4) float32``:
    `image` a :class:`pyd3d9.texels.TexelImage` of that kind, `coords` ``(n, 2|3)`` float32,
    `ddx`/`ddy` the same shape (quad derivatives, contract §10) or None, `bias` ``(n,)`` shader
    bias (texldb) or None, `lod` ``(n,)`` explicit LOD (texldl) or None.  Functions are built
    once per :class:`SamplerKey`.
    """
    key = sampler_key(kind, ss)
    fn = _BUILT.get(key)
    if fn is None:
        fn = _build(key)
        _BUILT[key] = fn
    return fn


def _border(key: SamplerKey) -> np.ndarray:
    c = key.border
    return np.array([(c >> 16) & 255, (c >> 8) & 255, c & 255, (c >> 24) & 255],
                    dtype=np.float32) / F(255)


def _base_level(key: SamplerKey, image) -> int:
    last = image.level_count - 1
    if key.mip == _MIP_NONE:
        return min(image.lod, last)
    return min(max(key.max_mip, image.lod), last)


def _build(key: SamplerKey):
    border = _border(key)
    dims = 3 if key.kind == "volume" else 2
    modes = key.address[:dims]
    needs_lod = not (key.mip == _MIP_NONE and key.mag == key.min and key.mag != _ANISO)
    if not needs_lod and key.kind != "cube":
        linear = key.mag == _LINEAR
        if not linear and all(m == _CLAMP for m in modes):
            return _clamped_point_sampler(dims)

        def single_level(image, coords, ddx=None, ddy=None, bias=None, lod=None):
            lv = _Level(image.faces[0][_base_level(key, image)], modes, border)
            c = _as_coords(coords, dims)
            with np.errstate(all="ignore"):
                return lv.linear(c) if linear else lv.point(c)
        return single_level

    def general(image, coords, ddx=None, ddy=None, bias=None, lod=None):
        with np.errstate(all="ignore"):
            return _general(key, border, modes, image, coords, ddx, ddy, bias, lod)
    return general


def _clamped_point_sampler(dims: int):
    def clamped_point(image, coords, ddx=None, ddy=None, bias=None, lod=None):
        arr = image.faces[0][min(image.lod, image.level_count - 1)]
        sizes = (arr.shape[1], arr.shape[0]) if dims == 2 else (arr.shape[2], arr.shape[1],
                                                                  arr.shape[0])
        c = _as_coords(coords, dims)
        with np.errstate(all="ignore"):
            idx = [np.clip(_snap(c[:, j] * F(n)) >> 8, 0, n - 1) for j, n in enumerate(sizes)]
        return arr[tuple(reversed(idx))]
    return clamped_point


def _lengths(d: np.ndarray, sizes) -> np.ndarray:
    acc = None
    for j, n in enumerate(sizes):
        t = d[:, j] * F(n)
        acc = t * t if acc is None else acc + t * t
    return np.sqrt(acc)


def _as_coords(coords, dims: int, what: str = "coords") -> np.ndarray:
    c = np.asarray(coords, dtype=np.float32)
    if c.ndim != 2 or c.shape[1] != dims:
        raise InvalidCallError(f"{what} must be an (n, {dims}) float array for this texture, "
                               f"got shape {c.shape}")
    return c


def _general(key, border, modes, image, coords, ddx, ddy, bias, lod):
    dims = 2 if key.kind == "2d" else 3
    c = _as_coords(coords, dims)
    count = len(c)
    ddx = None if ddx is None else _as_coords(ddx, dims, "ddx")
    ddy = None if ddy is None else _as_coords(ddy, dims, "ddy")
    for what, d in (("ddx", ddx), ("ddy", ddy)):
        if d is not None and len(d) != len(c):
            raise InvalidCallError(f"{what} has {len(d)} rows for {len(c)} coordinates")
    if key.kind == "cube":
        face, c, ddx, ddy = _cube(c, ddx, ddy)
    else:
        face = np.zeros(count, dtype=np.int64)
    last = image.level_count - 1
    b = _base_level(key, image)
    n_taps = np.ones(count, dtype=np.int64)
    major = None
    if lod is not None:
        r = _round256(np.broadcast_to(np.asarray(lod, dtype=np.float32), (count,)))
    elif ddx is None or ddy is None:
        r = np.zeros(count, dtype=np.int64)
    else:
        arr = image.faces[0][b]
        sizes = (arr.shape[1], arr.shape[0]) if arr.ndim == 3 else (arr.shape[2], arr.shape[1],
                                                                      arr.shape[0])
        lx, ly = _lengths(ddx, sizes), _lengths(ddy, sizes)
        bad = np.isnan(lx) | np.isnan(ly)
        hi, lo = np.maximum(lx, ly), np.minimum(lx, ly)
        rho = hi
        if _ANISO in (key.mag, key.min):
            a = key.max_aniso
            ratio = hi / lo
            ceil = np.ceil(np.where(np.isfinite(ratio), ratio, F(1))).astype(np.int64)
            n_taps = np.where((lo == 0) | (ratio >= F(a)), a,
                              np.where(np.isnan(ratio), 1, ceil))
            n_taps = np.where((hi == 0) | bad, 1, n_taps)
            rho = hi / n_taps.astype(np.float32)
        rho = np.where(bad, F(np.nan), rho)
        major = np.where((lx >= ly)[:, None], ddx, ddy)
        r = log2_256(rho)
    L = r + int(_round256(np.float32(np.uint32(key.bias_bits).view(np.float32))))
    if bias is not None:
        L = L + _round256(np.broadcast_to(np.asarray(bias, dtype=np.float32), (count,)))
    filt = np.where(L <= 0, key.mag, key.min)
    aniso = (filt == _ANISO) & (n_taps > 1)
    linear = filt != _POINT

    # Mip levels per fragment (contract §12).
    if key.mip == _MIP_NONE:
        l0, l1, f = np.full(count, b), None, None
    elif key.mip == _MIP_POINT:
        l0, l1, f = b + np.clip((L + 128) >> 8, 0, last - b), None, None
    else:
        lc = np.clip(L, 0, 256 * (last - b))
        l0 = b + (lc >> 8)
        l1 = np.minimum(l0 + 1, last)
        f = (lc & 255).astype(np.float32) / F(256)

    def levels_at(sel, cc, level, lin):
        """Samples of fragments `sel` at coordinates `cc`, each at its (face, level[sel])."""
        out = np.empty((len(sel), 4), dtype=np.float32)
        groups = face[sel] * 64 + level[sel]
        first = groups[0] if len(groups) else 0
        if (groups == first).all():
            order, starts, keys = None, [0, len(sel)], [first]
        else:
            order = np.argsort(groups, kind="stable")
            keys, starts = np.unique(groups[order], return_index=True)
            starts = list(starts) + [len(sel)]
        for j, g in enumerate(keys):
            rows = slice(starts[j], starts[j + 1]) if order is None else order[starts[j]:starts[j + 1]]
            lv = _Level(image.faces[int(g) // 64][int(g) % 64], modes, border)
            cm, lm = cc[rows], lin[rows]
            if lm.all():
                out[rows] = lv.linear(cm)
            elif not lm.any():
                out[rows] = lv.point(cm)
            else:
                part = np.empty((len(cm), 4), dtype=np.float32)
                part[lm] = lv.linear(cm[lm])
                part[~lm] = lv.point(cm[~lm])
                out[rows] = part
        return out

    def filtered(sel, cc, lin):
        s0 = levels_at(sel, cc, l0, lin)
        if f is None:
            return s0
        fs = f[sel]
        need = fs != 0
        if need.any():
            s1 = levels_at(sel[need], cc[need], l1, lin[need])
            s0[need] = _blend(s0[need], s1, fs[need])
        return s0

    everyone = np.arange(count)
    result = filtered(everyone, c, linear)
    if aniso.any():
        sel = everyone[aniso]
        n = n_taps[sel]
        d = major[sel]
        acc = None
        for k in range(int(n.max())):
            on = k < n
            t = (2 * k + 1 - n[on]).astype(np.float32) / (2 * n[on]).astype(np.float32)
            ck = c[sel[on]] + t[:, None] * d[on]
            s = filtered(sel[on], ck, np.ones(len(ck), dtype=bool))
            if acc is None:
                acc = s
            else:
                acc[on] = acc[on] + s
        result[sel] = acc / n.astype(np.float32)[:, None]
    return result
