"""The HAL sampler: all fragments of a draw at once, specialised per sampler state.

:func:`build_sampler` turns a sampler's state row into a ``SamplerKey`` and returns the
function built for that key (cached): a state combination that never needs a LOD
(MIPFILTER NONE with equal, non-anisotropic MAG and MIN filters) skips derivatives, log2 and
level selection altogether.  Everything else follows contract §12 vectorised with numpy.
The REF twin (`pyd3d9/ref/sampler.py`) is scalar and independent; both follow contract §12
to the bit.

How it is fast (each step gives the bits contract §12 defines):

- Texels are read from a :class:`~pyd3d9.hal.sampler_layout.PackedTexels`: every level of
  every face in one float32 ``(T, 4)`` array, each level padded per axis for the address
  modes, so that one flat index per tap reads the addressed texel (or the border colour).
- The LOD is computed once per 2×2 quad when the derivatives repeat bit for bit per quad
  (§10 coarse derivatives do, in the pixel stage's quad order; checked, never assumed, or
  handed over per quad by the caller).  Fragments are grouped by their level choice
  (`_by_level`): each group reads one level of one face, whose sizes and strides are
  scalars; a draw whose LOD is uniform is one group.
- Texel coordinates use float32 and integer shifts when every coordinate is in a range
  where that is provably the same as the contract's float64 / int64 formula (see
  :func:`_snap`), the literal formula otherwise (NaN, ±inf, huge coordinates).
- Rows whose mip weight is 0 take level l0 as it is (§12's lerp); the anisotropic filter
  orders each level group by tap count so that tap k is a prefix of its fragments.
- Fragments are processed in chunks of `_CHUNK` rows that keep the intermediate arrays in
  the cache.
- For textures without NaN, ±inf or −0 texels (and border colour) the contract's ``lerp``
  special cases are dropped (see :func:`_lerp_fast`), results need no NaN pass, and
  LINEAR's horizontal pairs read ``a`` and ``b − a`` from the texels and a table of
  differences to the next stored texel (the same float32 subtraction the blend would
  make): on a 2D level padded on both axes a footprint is two such pairs, one stride
  apart, gathered as 16-byte items (`_Sampling._bilinear_pairs`).
"""

from __future__ import annotations

import functools

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidCallError
from .sampler_layout import LINEAR_WEIGHT_ITEMS, LINEAR_WEIGHTS, packed_texels

__all__ = ["SamplerKey", "sampler_key", "build_sampler", "log2_256", "cube_faces"]

F = np.float32
_WRAP, _CLAMP, _BORDER = 1, 3, 4
_POINT, _LINEAR, _ANISO = 1, 2, 3
_MIP_NONE, _MIP_POINT, _MIP_LINEAR = 0, 1, 2
_R_ZERO, _R_INF = -(1 << 30), 1 << 30
#: Fragments per chunk: the working set of one chunk (a few dozen (n,) and (n, 4) arrays)
#: stays in the second-level cache.
_CHUNK = 8192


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


def _bucket_tables(thresholds: np.ndarray, bits: int = 12):
    """Per bucket of the top `bits` of the 23 fraction bits of m: how many thresholds lie
    below the bucket, and the fraction bits of the one threshold inside it (thresholds are
    more than 2^-12 apart, so at most one), or 2^23 (above every fraction) where none is."""
    thresholds = (thresholds.astype(np.float64) * (1 << 23)).astype(np.int64)
    shift = 23 - bits
    starts = np.arange(1 << bits, dtype=np.int64) << shift
    below = np.searchsorted(thresholds & ((1 << 23) - 1), starts, side="left")
    inside = np.full(1 << bits, 1 << 23, dtype=np.int64)
    frac = thresholds & ((1 << 23) - 1)
    assert (np.diff(thresholds) > (1 << shift)).all()
    inside[frac >> shift] = frac
    return below.astype(np.int32), inside.astype(np.int32), shift


_THRESHOLDS = _threshold_table()
_BELOW, _INSIDE, _SHIFT = _bucket_tables(_THRESHOLDS)


def log2_256(rho: np.ndarray) -> np.ndarray:
    """R = floor(256·log2(rho) + 1/2) exactly, int64, for float32 rho (contract §12).

    rho = m·2^e with m in [1, 2): R = 256e + k, k the number of thresholds t_j ≤ m, found in
    the bucket of m's top 12 mantissa bits (one table look-up and one integer comparison)."""
    rho = np.asarray(rho, dtype=np.float32)
    plain = rho.size and F(0) < rho.min() and rho.max() < F(np.inf)   # False with a NaN
    mant, exp = np.frexp(rho if plain else np.where(np.isfinite(rho) & (rho > 0), rho, F(1)))
    frac = (mant * F(1 << 24)).astype(np.int32) - (1 << 23)     # m = 1 + frac·2^-23, exact
    bucket = frac >> _SHIFT
    k = np.take(_BELOW, bucket) + (frac >= np.take(_INSIDE, bucket))
    r = 256 * (exp.astype(np.int64) - 1) + k
    if plain:
        return r
    r = np.where(rho == 0, _R_ZERO, r)
    r = np.where(np.isposinf(rho), _R_INF, r)
    return np.where(np.isnan(rho), 0, r)


def _round256(x) -> np.ndarray:
    """floor(x·256 + 0.5) after NaN → 0 and clamping to ±2^20 (biases, explicit LOD)."""
    x = np.asarray(x, dtype=np.float32).astype(np.float64)
    x = np.clip(np.where(np.isnan(x), 0.0, x), -2.0 ** 20, 2.0 ** 20)
    return np.floor(x * 256.0 + 0.5).astype(np.int64)


# --- texel coordinates ------------------------------------------------------------------------

_FAST_LIMIT = 2.0 ** 29


def in_fast_range(c: np.ndarray, scales) -> bool:
    """Whether every coordinate of `c` is finite and small enough for :func:`_snap`'s
    float32 path at every level (`scales` the float32 256·size of the levels):
    ``|c|·2·256n`` stays within 2^29, far inside the range where float32 holds the
    integers ``floor(2·256·x)`` exactly (2^24 · ulp) and the snapped value is the contract's."""
    if c.size == 0:
        return True
    bound = float(np.abs(c).max())                  # NaN when some coordinate is NaN
    return bound * 2.0 * float(np.max(scales)) <= _FAST_LIMIT


def _snap(t: np.ndarray, scale, linear: bool, in_range: bool | None = None) -> np.ndarray:
    """X = floor(float64(x)·256 + 0.5) of x = t·n (− 0.5 when linear), contract §12, for
    coordinates `t` ``(dims, n)`` and `scale` the float32 256·n (``(dims, 1)`` or per row).

    When every 2·256·x lies within ±2^29 (`in_range`, see :func:`in_fast_range`; None:
    checked here) it is computed in float32 and intp (the index type of a gather):
    z = t·(2·256n) − 256 equals 2·256·(float32(t·n) − 0.5) (scaling by a power of 2
    commutes with float32 rounding; a subnormal t·n only occurs where both give z = −256 or
    |z| < 1 and X = 0), and floor(y + 1/2) = floor(floor(2y + 1) / 2) =
    (floor(z) + 1) >> 1 for z = 2y, with floor(z) exact.  Otherwise the contract's formula
    in int64 (NaN → 0, clamp to ±2^40)."""
    if in_range is None:
        in_range = in_fast_range(t, scale)
    if in_range:
        z = t * (scale + scale)
        if linear:
            z -= F(256)
        np.floor(z, out=z)
        x = z.astype(np.intp)
        x += 1
        x >>= 1
        return x
    x = t * (scale * F(1 / 256))
    if linear:
        x = x - F(0.5)
    x = np.where(np.isnan(x), F(0), x)
    x = np.clip(x, F(-2.0 ** 40), F(2.0 ** 40))
    return np.floor(x.astype(np.float64) * 256.0 + 0.5).astype(np.int64)


# --- blends -----------------------------------------------------------------------------------

def _lerp_exact(a: np.ndarray, b: np.ndarray, f) -> np.ndarray:
    """Contract §12's lerp: a where f == 0 or a == b, else a + f·(b − a) (float32)."""
    out = np.subtract(b, a)
    out *= f
    out += a
    keep = a == b
    keep |= np.asarray(f) == 0
    np.copyto(out, a, where=keep)
    return out


def _lerp_fast(a: np.ndarray, b: np.ndarray, f) -> np.ndarray:
    """a + f·(b − a): contract §12's lerp when no texel is NaN, ±inf or −0.

    Then every a, b (texels, border colours, and blends of those) is finite and not −0, so
    f == 0 gives a + (±0) = a and a == b gives a + f·(+0) = a: the special cases of §12's
    lerp are already what the formula computes."""
    out = np.subtract(b, a)
    out *= f
    out += a
    return out


# --- sampling one level choice ----------------------------------------------------------------

class _Sampling:
    """Fragments' sampling at one level choice: one slot of a :class:`PackedTexels`
    (face·levels + level) for all of them, so sizes, strides and offset are scalars
    (callers group fragments by level: `_by_level`, `_anisotropic`)."""

    def __init__(self, packed, slot: int):
        self.packed = packed
        self.fast = packed.clean
        self.lerp = _lerp_fast if packed.clean else _lerp_exact
        p = packed
        # One level of a clean 2D texture padded on both axes: every bilinear footprint is
        # a pair of stored rows, read by `_bilinear_pairs`.
        self.pairs = p.dims == 2 and all(p.padded) and p.clean
        self.sizes = [int(s) for s in p.sizes[slot]]
        self.strides = [int(s) for s in p.strides[slot]]
        self.offset = int(p.offsets[slot])
        self.scale = p.scales[slot][:, None]

    def _flat(self, parts) -> np.ndarray:
        """Flat rows from stored positions per axis (offset included), as intp."""
        acc = parts[0] + self.offset
        for j in range(1, len(parts)):
            acc += parts[j] * self.strides[j]
        return acc.astype(np.intp, copy=False)

    def point(self, t: np.ndarray, in_range: bool | None = None) -> np.ndarray:
        """Point samples at coordinates `t` ``(dims, n)`` (`in_range`: see :func:`_snap`)."""
        p = self.packed
        i = _snap(t, self.scale, False, in_range) >> 8
        pos = [p.point(j, i[j], self.sizes[j]) for j in range(p.dims)]
        return np.take(p.rows, self._flat(pos), axis=0)

    def linear(self, t: np.ndarray, in_range: bool | None = None) -> np.ndarray:
        """Bilinear (volume: trilinear) samples at coordinates `t` ``(dims, n)``."""
        p = self.packed
        x = _snap(t, self.scale, True, in_range)
        if self.pairs:
            return self._bilinear_pairs(x)
        i0 = x >> 8
        weights = np.take(LINEAR_WEIGHTS, (x & 255).astype(np.intp), axis=0)
        u0, u1 = p.taps(0, i0[0], self.sizes[0])
        # Per corner of the axes after u: (row of stored position 0 along u, row shift).
        # A second tap that is the next stored element along an axis (u1 None) is read
        # through a view of the table shifted by the axis stride.
        bases = [(self.offset, 0)]
        for j in range(1, p.dims):
            first, second = p.taps(j, i0[j], self.sizes[j])
            stride = self.strides[j]
            near = [(b + first * stride, shift) for b, shift in bases]
            if second is None:
                far = [(b, shift + stride) for b, shift in near]
            else:
                second = first + 1 if second is None else second
                far = [(b + second * stride, shift) for b, shift in bases]
            bases = near + far
        lerp, wu = self.lerp, weights[0]
        flats = {}

        def row(base, shift):
            """The horizontal blend of the pair at `base` + u."""
            if id(base) not in flats:
                flats[id(base)] = ((base + u0).astype(np.intp, copy=False),
                                   None if u1 is None else (base + u1).astype(np.intp, copy=False))
            f0, f1 = flats[id(base)]
            a = np.take(p.rows[shift:], f0, axis=0)
            if f1 is None and self.fast:
                # b − a from the table of differences to the next stored texel (the same
                # float32 subtraction the blend would make).
                d = np.take(p.differences()[shift:], f0, axis=0)
                d *= wu
                d += a
                return d
            if f1 is None:
                return lerp(a, np.take(p.rows[shift + 1:], f0, axis=0), wu)
            return lerp(a, np.take(p.rows[shift:], f1, axis=0), wu)

        r = [row(b, shift) for b, shift in bases]
        wv = weights[1]
        if p.dims == 2:
            return lerp(r[0], r[1], wv)
        return lerp(lerp(r[0], r[1], wv), lerp(r[2], r[3], wv), weights[2])

    def _bilinear_pairs(self, x: np.ndarray) -> np.ndarray:
        """Bilinear samples of snapped coordinates `x` ``(2, n)`` (`pairs` sites).

        The footprint's top pair is (a, b − a) at stored row f of the texels and of their
        differences to the next stored texel, the bottom pair the same one stride further
        (padding makes both the addressed texels, contract §12 "Addressing"); texels are
        clean, so §12's lerp is ``a + w·(b − a)`` (see :func:`_lerp_fast`)."""
        p = self.packed
        rows, diffs = p.row_items()
        weights = LINEAR_WEIGHT_ITEMS
        wu = np.take(weights, x[0] & 255).view(F).reshape(-1, 4)
        wv = np.take(weights, x[1] & 255).view(F).reshape(-1, 4)
        x >>= 8
        f = p.taps(1, x[1], self.sizes[1])[0]
        f *= self.strides[1]
        f += p.taps(0, x[0], self.sizes[0])[0]
        f += self.offset
        below = self.strides[1]
        top = np.take(diffs, f).view(F).reshape(-1, 4)
        top *= wu
        top += np.take(rows, f).view(F).reshape(-1, 4)
        out = np.take(diffs[below:], f).view(F).reshape(-1, 4)
        out *= wu
        out += np.take(rows[below:], f).view(F).reshape(-1, 4)
        out -= top
        out *= wv
        out += top
        return out


def _filtered(sites0, sites1, mip_w, c, linear: bool) -> np.ndarray:
    """Samples at level choice `sites0` (blended with `sites1` by weights `mip_w` when
    given: None, a float32 scalar, or (n, 4) rows) of coordinates `c` ``(dims, n)``, in
    chunks of `_CHUNK` fragments."""
    n = c.shape[1]
    out = np.empty((n, 4), dtype=np.float32)
    in_range = in_fast_range(c, sites0.packed.scales)

    def at(sites, t):
        return sites.linear(t, in_range) if linear else sites.point(t, in_range)

    lerp = sites0.lerp
    for start in range(0, n, _CHUNK):
        rows = slice(start, min(start + _CHUNK, n))
        t = c[:, rows]
        s = at(sites0, t)
        if sites1 is not None and not isinstance(mip_w, np.ndarray):
            s = lerp(s, at(sites1, t), mip_w)
        elif sites1 is not None:
            # Rows whose level weight is 0 are s0 (§12's lerp): only the others read l1,
            # unless the texels are clean, where a + 0·(b − a) is a anyway.
            w = mip_w[rows]
            need = np.flatnonzero(w[:, 0])
            if len(need) == len(w) or (sites0.fast and 2 * len(need) > len(w)):
                s = lerp(s, at(sites1, t), w)
            elif len(need):
                s[need] = lerp(s[need], at(sites1, t[:, need]), w[need])
        out[rows] = s
    return out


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

    Returns ``fn(image, coords, ddx=None, ddy=None, bias=None, lod=None, quads=None) ->
    (n, 4) float32``: `image` a :class:`pyd3d9.texels.TexelImage` of that kind, `coords`
    ``(n, 2|3)`` float32, `ddx`/`ddy` the same shape (quad derivatives, contract §10) or None,
    `bias` ``(n,)`` shader bias (texldb) or None, `lod` ``(n,)`` explicit LOD (texldl) or
    None.  Functions are built once per :class:`SamplerKey`.  Rows that come four per 2×2
    quad with equal derivatives (the pixel stage's quad order) get their LOD computed once
    per quad; a caller that has the derivatives per quad passes them as `quads` = (ddx,
    ddy), each ``(n / 4, 2|3)``, instead of `ddx` and `ddy` repeated on the quad's rows.
    """
    key = sampler_key(kind, ss)
    fn = _BUILT.get(key)
    if fn is None:
        fn = _BUILT[key] = _one_nan(_build(key))
    return fn


_QNAN = np.uint32(0x7FC00000).view(np.float32)


def _one_nan(sampler):
    """`sampler` with every NaN of its result made the quiet NaN 0x7FC00000 (contract §12:
    the sign and payload of a NaN are not part of a sample); it keeps `sampler`'s name,
    which says which specialised path it is."""
    @functools.wraps(sampler)
    def fn(image, coords, ddx=None, ddy=None, bias=None, lod=None, quads=None):
        out, clean = sampler(image, coords, ddx, ddy, bias, lod, quads)
        if not clean:                       # clean texels blend to finite results
            nan = np.isnan(out)
            if nan.any():
                out[nan] = _QNAN
        return out
    return fn


def _border(key: SamplerKey):
    c = key.border
    return tuple(np.array([(c >> 16) & 255, (c >> 8) & 255, c & 255, (c >> 24) & 255],
                          dtype=np.float32) / F(255))


def _base_level(key: SamplerKey, image) -> int:
    last = image.level_count - 1
    if key.mip == _MIP_NONE:
        return min(image.lod, last)
    return min(max(key.max_mip, image.lod), last)


def _build(key: SamplerKey):
    dims = 3 if key.kind == "volume" else 2
    modes = key.address[:dims]
    border = _border(key) if _BORDER in modes else None
    needs_lod = not (key.mip == _MIP_NONE and key.mag == key.min and key.mag != _ANISO)
    if not needs_lod and key.kind != "cube":
        linear = key.mag == _LINEAR
        point_clamped = not linear and all(m == _CLAMP for m in modes)

        def single_level(image, coords, ddx=None, ddy=None, bias=None, lod=None, quads=None):
            c = _as_coords(coords, dims)
            packed = packed_texels(image, modes, border)
            sites = _Sampling(packed, _base_level(key, image))
            with np.errstate(all="ignore"):
                return _filtered(sites, None, None, np.ascontiguousarray(c.T), linear), packed.clean
        # Point sampling with CLAMP everywhere: one snap, one clip and one gather per axis.
        single_level.__name__ = "clamped_point" if point_clamped else "single_level"
        return single_level

    def general(image, coords, ddx=None, ddy=None, bias=None, lod=None, quads=None):
        with np.errstate(all="ignore"):
            return _general(key, modes, border, image, coords, ddx, ddy, bias, lod, quads)
    return general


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


def _per_quad(ddx: np.ndarray, ddy: np.ndarray) -> bool:
    """Whether rows come four per quad with bit-equal derivatives (the pixel stage's quad
    order, contract §10); then the LOD is computed once per quad."""
    if len(ddx) < 8 or len(ddx) % 4:
        return False
    for d in (ddx, ddy):
        # One integer per row holding the row's bits (uint64 for 2 components).
        bits = np.ascontiguousarray(d).view(np.uint64 if d.shape[1] == 2 else np.uint32)
        q = bits.reshape(len(d) // 4, -1)
        width = q.shape[1] // 4
        for part in (q[:16], q):                 # a quick look first, then all quads
            first = part[:, :width]
            if not all(np.array_equal(part[:, k * width:(k + 1) * width], first)
                       for k in (1, 2, 3)):
                return False
    return True


def _footprint(key, sizes, ddx, ddy):
    """(R, taps, major) per row of derivatives: R = the rounded log2 of rho, taps the
    anisotropic tap count and major the derivative rows along the major axis (both None
    without an ANISOTROPIC filter), contract §12."""
    lx, ly = _lengths(ddx, sizes), _lengths(ddy, sizes)
    if _ANISO not in (key.mag, key.min):
        return log2_256(np.maximum(lx, ly)), None, None     # NaN when lx or ly is NaN
    bad = np.isnan(lx) | np.isnan(ly)
    hi, lo = np.maximum(lx, ly), np.minimum(lx, ly)
    a = key.max_aniso
    ratio = hi / lo
    ceil = np.ceil(np.where(np.isfinite(ratio), ratio, F(1))).astype(np.int64)
    taps = np.where((lo == 0) | (ratio >= F(a)), a, np.where(np.isnan(ratio), 1, ceil))
    taps = np.where((hi == 0) | bad, 1, taps)
    rho = np.where(bad, F(np.nan), hi / taps.astype(np.float32))
    return log2_256(rho), taps, np.where((lx >= ly)[:, None], ddx, ddy)


def _uniform(a):
    """`a` as a Python int when all its values are equal (or it is a scalar), else `a`."""
    if not isinstance(a, np.ndarray) or a.ndim == 0:
        return int(a)
    if len(a) and a.min() == a.max():
        return int(a[0])
    return a


def _rows(units, per: int):
    """The rows of `units` (quads when per = 4, rows when per = 1), in unit order."""
    if per == 1:
        return units
    return (units[:, None] * per + np.arange(per)).ravel()


def _expand(a, per: int):
    """A per-unit value for each row: ints stay ints."""
    return a if isinstance(a, int) or per == 1 else np.repeat(a, per, axis=0)


def _general(key, modes, border, image, coords, ddx, ddy, bias, lod, quads):
    dims = 2 if key.kind == "2d" else 3
    c = _as_coords(coords, dims)
    count = len(c)
    per_quad = False
    if quads is not None:
        if ddx is not None or ddy is not None:
            raise InvalidCallError("pass the derivatives as ddx and ddy or as quads, not both")
        ddx, ddy = (_as_coords(d, dims, "quads") for d in quads)
        if count % 4 or len(ddx) != count // 4 or len(ddy) != count // 4:
            raise InvalidCallError(f"quads needs {count // 4} rows of derivatives per axis for "
                                   f"{count} coordinates in quads, got {len(ddx)} and {len(ddy)}")
        per_quad = True
        if bias is not None or key.kind == "cube":
            # a per-row bias, or a cube face per row, needs per-row derivatives
            per_quad, ddx, ddy = False, np.repeat(ddx, 4, axis=0), np.repeat(ddy, 4, axis=0)
    ddx = None if ddx is None else _as_coords(ddx, dims, "ddx")
    ddy = None if ddy is None else _as_coords(ddy, dims, "ddy")
    for what, d in (("ddx", ddx), ("ddy", ddy)):
        if d is not None and not per_quad and len(d) != len(c):
            raise InvalidCallError(f"{what} has {len(d)} rows for {len(c)} coordinates")
    if count == 0:
        return np.empty((0, 4), dtype=np.float32), True
    face = 0
    if key.kind == "cube":
        face, c, ddx, ddy = _cube(c, ddx, ddy)
        face = _uniform(face)
    packed = packed_texels(image, modes, border)
    last = image.level_count - 1
    b = _base_level(key, image)
    # The LOD per unit: per quad (per = 4) when the derivatives repeat over quads.
    per, taps, major = 1, 1, None
    if lod is not None:
        L = _round256(np.broadcast_to(np.asarray(lod, dtype=np.float32), (count,)))
    elif ddx is None or ddy is None:
        L = 0
    else:
        if per_quad:
            per = 4
        elif bias is None and _per_quad(ddx, ddy):
            per, ddx, ddy = 4, ddx[0::4], ddy[0::4]
        L, taps, major = _footprint(key, packed.sizes[b], ddx, ddy)
        taps = 1 if taps is None else _uniform(taps)
    L = L + int(_round256(np.float32(np.uint32(key.bias_bits).view(np.float32))))
    if bias is not None:
        L = L + _round256(np.broadcast_to(np.asarray(bias, dtype=np.float32), (count,)))
    L = _uniform(L)
    units = count // per
    filt = np.where(np.asarray(L) <= 0, key.mag, key.min)
    kinds = _uniform(np.where(filt == _POINT, 0,
                              np.where((filt == _ANISO) & (np.asarray(taps) > 1), 2, 1)))
    levels = packed.levels

    def choice(sel):
        """(slot0, slot1 or None, weight) of the mip rule per row of the units `sel` (None:
        all), in that order: slots (face·levels + level) as ints or per-row arrays, the
        weight None, a float32, or per row its 8-bit fraction (`_by_level`)."""
        Ls = L if (isinstance(L, int) or sel is None) else L[sel]
        fs = face if (isinstance(face, int) or sel is None) else face[_rows(sel, per)]

        def slot(level):
            return fs * levels + _expand(_uniform(level), per)

        if key.mip == _MIP_NONE:
            return slot(b), None, None
        if key.mip == _MIP_POINT:
            return slot(b + np.clip((np.asarray(Ls) + 128) >> 8, 0, last - b)), None, None
        lc = np.clip(Ls, 0, 256 * (last - b))
        l0 = b + (lc >> 8)
        frac = _uniform(lc & 255)
        if isinstance(frac, int):
            if frac == 0:
                return slot(l0), None, None
            w = F(frac) / F(256)
        else:
            w = _expand(frac, per).astype(np.intp)
        return slot(l0), slot(np.minimum(l0 + 1, last)), w

    if isinstance(kinds, int):
        groups = [(kinds, None)]
    else:
        groups = [(g, np.flatnonzero(kinds == g)) for g in (0, 1, 2)]
    result = np.empty((count, 4), dtype=np.float32)
    ct = np.ascontiguousarray(c.T)
    for g, sel in groups:
        if sel is not None and len(sel) == 0:
            continue
        if g == 2:
            rows, out = _anisotropic(packed, choice, sel, units, per, ct, taps, major)
        else:
            rows = None if sel is None else _rows(sel, per)
            out = _by_level(packed, *choice(sel), ct if rows is None else ct[:, rows], g == 1)
        if rows is None:
            result = out
        else:
            result[rows] = out
    return result, packed.clean


def _by_level(packed, slot0, slot1, mip_w, c, linear: bool) -> np.ndarray:
    """Samples of coordinates `c` ``(dims, n)`` at slots `slot0` (blended with `slot1` by
    `mip_w`: None, a float32, or per row the 8-bit fraction of the level weight): rows are
    grouped by their slot0 (which decides slot1), so each group samples one level of one
    face with scalar sizes and strides."""
    if isinstance(mip_w, np.ndarray):
        frac = _uniform(mip_w)
        mip_w = frac if isinstance(frac, np.ndarray) else F(frac) / F(256)
    if isinstance(slot0, int):
        if isinstance(mip_w, np.ndarray):
            mip_w = np.take(LINEAR_WEIGHTS, mip_w, axis=0)
        return _filtered(_Sampling(packed, slot0),
                         None if slot1 is None else _Sampling(packed, _uniform(slot1)),
                         mip_w, c, linear)
    n = c.shape[1]
    order = np.argsort(slot0, kind="stable")
    keys = slot0[order]
    cuts = [0] + (np.flatnonzero(keys[1:] != keys[:-1]) + 1).tolist() + [n]
    weights = mip_w[order] if isinstance(mip_w, np.ndarray) else mip_w
    grouped = np.empty((n, 4), dtype=np.float32)
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        rows = order[lo:hi]
        s1 = None if slot1 is None else _Sampling(packed, int(_uniform(slot1)
                                                              if isinstance(slot1, int)
                                                              else slot1[rows[0]]))
        w = weights
        if isinstance(w, np.ndarray):
            frac = _uniform(weights[lo:hi])
            if isinstance(frac, np.ndarray):
                w = np.take(LINEAR_WEIGHTS, frac, axis=0)
            elif frac:                                   # one level weight for the group
                w = F(frac) / F(256)
            else:
                w, s1 = None, None
        grouped[lo:hi] = _filtered(_Sampling(packed, int(keys[lo])), s1, w,
                                   np.ascontiguousarray(c[:, rows]), linear)
    inverse = np.empty(n, dtype=np.intp)
    inverse[order] = np.arange(n)
    return np.take(grouped, inverse, axis=0)


def _anisotropic(packed, choice, sel, units, per, c, taps, major):
    """(rows, samples): the anisotropic filter for the rows of units `sel` (None: all) at
    coordinates `c` ``(dims, rows)``.

    Rows are grouped by their level choice (one level of one face per group, so every tap
    of the group samples with scalar sizes and strides) and, in a group, ordered by tap
    count, most first, so that tap k is taken by a prefix of them; every tap of a group is
    sampled in one pass, and the sum runs in tap order, as contract §12 writes it."""
    sel = np.arange(units) if sel is None else sel
    n_unit = np.full(len(sel), taps) if isinstance(taps, int) else taps[sel]
    rows = _rows(sel, per)
    n = _expand(n_unit, per)
    d = _expand(major[sel], per).T
    cc = c[:, rows]
    slot0, slot1, frac = choice(sel)
    if isinstance(slot0, np.ndarray):
        order = np.argsort(slot0, kind="stable")
        keys = slot0[order]
        cuts = [0] + (np.flatnonzero(keys[1:] != keys[:-1]) + 1).tolist() + [len(order)]
        groups = [order[lo:hi] for lo, hi in zip(cuts[:-1], cuts[1:])]
    else:
        groups = [np.arange(len(rows))]
    out = np.empty((len(rows), 4), dtype=np.float32)
    for idx in groups:
        idx = idx[np.argsort(-n[idx], kind="stable")]
        first = int(idx[0])
        s0 = _Sampling(packed, int(_pick(slot0, first)))
        s1 = None if slot1 is None else _Sampling(packed, int(_pick(slot1, first)))
        w = frac
        if isinstance(frac, np.ndarray):
            g = _uniform(frac[idx])
            if isinstance(g, np.ndarray):
                w = np.take(LINEAR_WEIGHTS, g, axis=0)
            elif g:
                w = F(g) / F(256)
            else:
                w, s1 = None, None
        ng = n[idx]
        nf = ng.astype(np.float32)
        dg, cg = np.ascontiguousarray(d[:, idx]), np.ascontiguousarray(cc[:, idx])
        # tap k of the rows with n > k (a prefix of m_k rows), all taps in one array
        heads = np.searchsorted(-ng, -np.arange(int(ng[0])), side="left").tolist()
        coords = np.empty((dg.shape[0], sum(heads)), dtype=np.float32)
        at = 0
        for k, m in enumerate(heads):
            t = F(2 * k + 1) - nf[:m]
            t /= F(2) * nf[:m]
            ck = coords[:, at:at + m]
            np.multiply(dg[:, :m], t, out=ck)
            ck += cg[:, :m]
            at += m
        if isinstance(w, np.ndarray):
            w = np.concatenate([w[:m] for m in heads])
        s = _filtered(s0, s1, w, coords, True)
        acc = s[:heads[0]]
        at = heads[0]
        for m in heads[1:]:
            acc[:m] += s[at:at + m]
            at += m
        acc /= np.repeat(nf, 4).reshape(-1, 4)
        out[idx] = acc
    return rows, out


def _pick(a, rows):
    """Rows `rows` of a per-row array; scalars as they are."""
    return a[rows] if isinstance(a, np.ndarray) else a
