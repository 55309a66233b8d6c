"""Fixed-function per-vertex lighting in camera space, one vertex at a time.

The rules are spec §5 "Lighting", §11.1 (non-local viewer), §12.2-12.3 and §12.5; the exact
float32 operation order, and every choice D3D9 leaves open, is pipeline contract §11.1-11.3.
Each arithmetic step below is one `np.float32` scalar operation in the contract's order, so
the result is what the contract computes, bit for bit.

Use, once per draw (the caller only does this when D3DRS_LIGHTING is TRUE and the vertices
are not pre-transformed):

    light = lighting_setup(snapshot, has_normal, has_diffuse, has_specular)
    nm = normal_matrix(snapshot.world[0], snapshot.view)      # or vertex_blend's normals
    for each vertex:
        normal = transform_normal(object_normal, nm)            # camera space, not normalised
        diffuse, specular = light(eye_xyz, normal, vertex_diffuse, vertex_specular)

`light` normalises the normal itself when D3DRS_NORMALIZENORMALS is set, and returns the
saturated diffuse and specular RGBA (4-tuples of np.float32).
"""

from __future__ import annotations

import numpy as np

from ..caps import device_caps
from ..constants import (D3DDEVTYPE_REF, D3DLIGHT_DIRECTIONAL, D3DLIGHT_POINT, D3DLIGHT_SPOT,
                         D3DMCS_COLOR1, D3DMCS_COLOR2, D3DRS_AMBIENT,
                         D3DRS_AMBIENTMATERIALSOURCE, D3DRS_COLORVERTEX,
                         D3DRS_DIFFUSEMATERIALSOURCE, D3DRS_EMISSIVEMATERIALSOURCE,
                         D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS, D3DRS_SPECULARENABLE,
                         D3DRS_SPECULARMATERIALSOURCE)
from ..state import StateSnapshot
from .arith import sat

__all__ = ["MAX_ACTIVE_LIGHTS", "normalize3", "normal_matrix", "transform_normal",
           "LightingSetup", "lighting_setup", "pow_f32"]

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)
# Only the lowest-indexed MaxActiveLights enabled lights take part (spec §5 "Lights").
MAX_ACTIVE_LIGHTS = int(device_caps(D3DDEVTYPE_REF).MaxActiveLights)
# Missing FFP colour inputs (contract §1, spec §11.4).
DEFAULT_SPECULAR = (_ZERO, _ZERO, _ZERO, _ONE)


def pow_f32(x, p):
    """Contract §11.1 `pow`: numpy's float64 power of the float32 inputs, rounded once.

    Called on one-element contiguous float64 arrays, the same ufunc loop HAL runs on its
    columns, so the two devices get the same float64 result and so the same float32.
    """
    with np.errstate(all="ignore"):
        r = np.power(np.array([x], dtype=np.float64), np.array([p], dtype=np.float64))
    return F32(r[0])


def _cos_half(angle) -> np.float32:
    """Contract §11.1: `float32(cos(float64(angle) · 0.5))` with numpy's float64 cosine."""
    return F32(np.cos(np.array([float(F32(angle)) * 0.5], dtype=np.float64))[0])


def normalize3(v) -> tuple:
    """Contract `norm`: `l = sqrt((x·x + y·y) + z·z)`; `(x/l, y/l, z/l)` if l > 0, else 0.

    A zero, NaN or overflowing length gives the zero vector (never NaN from a zero normal).
    """
    x, y, z = v
    with np.errstate(all="ignore"):
        length = np.sqrt((x * x + y * y) + z * z)
        if not length > _ZERO:
            return (_ZERO, _ZERO, _ZERO)
        return (x / length, y / length, z / length)


def _dot3(a, b):
    return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]


def normal_matrix(world, view) -> list:
    """The 3×3 camera-space normal matrix of `world·view` (contract §11.1).

    `WV = World·View` in float64 (each entry summed left to right), `NM = inverse(WV)ᵀ`
    (the 4×4 inverse, as the D3D9 docs say: a non-affine matrix gives other normals than
    inverting its 3×3), upper 3×3, rounded to float32. A singular `WV` (no inverse, or a
    non-finite one) is used unchanged: its upper 3×3 is the normal matrix.
    Returns rows of np.float32: `n_cam[c] = (n0·NM[0][c] + n1·NM[1][c]) + n2·NM[2][c]`.
    """
    w = [[float(F32(world[r][c])) for c in range(4)] for r in range(4)]
    v = [[float(F32(view[r][c])) for c in range(4)] for r in range(4)]
    wv = [[((w[r][0] * v[0][c] + w[r][1] * v[1][c]) + w[r][2] * v[2][c]) + w[r][3] * v[3][c]
           for c in range(4)] for r in range(4)]
    m = np.array(wv, dtype=np.float64)
    try:
        with np.errstate(all="ignore"):
            inv = np.linalg.inv(m)
        ok = bool(np.all(np.isfinite(inv)))
    except np.linalg.LinAlgError:
        ok = False
    if ok:
        # inverse transposed: NM[r][c] = inv[c][r]
        return [[F32(inv[c][r]) for c in range(3)] for r in range(3)]
    return [[F32(wv[r][c]) for c in range(3)] for r in range(3)]


def transform_normal(n, nm) -> tuple:
    """`n_cam[c] = (n0·NM[0][c] + n1·NM[1][c]) + n2·NM[2][c]` (float32, contract §11.1)."""
    n0, n1, n2 = F32(n[0]), F32(n[1]), F32(n[2])
    return tuple((n0 * nm[0][c] + n1 * nm[1][c]) + n2 * nm[2][c] for c in range(3))


def _rgba(c) -> tuple:
    return tuple(F32(x) for x in c)


def _d3dcolor_rgb(value: int) -> tuple:
    """A D3DCOLOR state as float32 (R, G, B): each byte / 255 (contract §11.2)."""
    v = int(value)
    return (F32((v >> 16) & 255) / F32(255), F32((v >> 8) & 255) / F32(255),
            F32(v & 255) / F32(255))


class _CameraLight:
    """One enabled light with its camera-space constants (contract §11.1)."""

    __slots__ = ("type", "diffuse", "specular", "ambient", "position", "direction",
                 "range", "falloff", "att0", "att1", "att2", "cos_theta", "cos_phi")

    def __init__(self, L, view):
        self.type = int(L.Type)
        self.diffuse = _rgba(L.Diffuse)
        self.specular = _rgba(L.Specular)
        self.ambient = _rgba(L.Ambient)
        px, py, pz = (F32(c) for c in L.Position)
        self.position = tuple(((px * view[0][c] + py * view[1][c]) + pz * view[2][c]) + view[3][c]
                              for c in range(3))
        dx, dy, dz = (F32(c) for c in L.Direction)
        dn = normalize3(tuple((dx * view[0][c] + dy * view[1][c]) + dz * view[2][c]
                              for c in range(3)))
        # A directional light stores the direction *to* the light, −norm(d·V).
        self.direction = tuple(-c for c in dn) if self.type == D3DLIGHT_DIRECTIONAL else dn
        self.range = F32(L.Range)
        self.falloff = F32(L.Falloff)
        self.att0, self.att1, self.att2 = F32(L.Attenuation0), F32(L.Attenuation1), F32(L.Attenuation2)
        self.cos_theta = _cos_half(L.Theta)
        self.cos_phi = _cos_half(L.Phi)


class LightingSetup:
    """Per-draw lighting constants; calling it lights one vertex (contract §11.2-11.3).

    `LightingSetup(state, has_normal, has_diffuse, has_specular)`: the `has_*` flags say
    whether the draw's vertex format declares a NORMAL0, a COLOR0 (diffuse) and a COLOR1
    (specular) element. A colour source naming an undeclared colour uses the material
    (spec §12.5); a declared colour on an unfed stream arrives here as the zeros the input
    assembler decoded.
    """

    def __init__(self, state: StateSnapshot, has_normal: bool, has_diffuse: bool,
                 has_specular: bool):
        rs = state.rs
        view = [[F32(state.view[r][c]) for c in range(4)] for r in range(4)]
        with np.errstate(all="ignore"):
            self.lights = [_CameraLight(L, view) for L in state.lights[:MAX_ACTIVE_LIGHTS]
                           if int(L.Type) in (D3DLIGHT_POINT, D3DLIGHT_SPOT, D3DLIGHT_DIRECTIONAL)]
        self.has_normal = bool(has_normal)
        self.has_diffuse = bool(has_diffuse)
        self.has_specular = bool(has_specular)
        self.global_ambient = _d3dcolor_rgb(rs[D3DRS_AMBIENT])
        self.specular_enable = bool(rs[D3DRS_SPECULARENABLE])
        self.local_viewer = bool(rs[D3DRS_LOCALVIEWER])
        self.normalize = bool(rs[D3DRS_NORMALIZENORMALS])
        diffuse, ambient, specular, emissive, power = state.material
        self.material = {"diffuse": _rgba(diffuse), "ambient": _rgba(ambient),
                         "specular": _rgba(specular), "emissive": _rgba(emissive)}
        self.power = F32(power)
        colour_vertex = bool(rs[D3DRS_COLORVERTEX])
        self.sources = {}
        for name, rs_id in (("diffuse", D3DRS_DIFFUSEMATERIALSOURCE),
                            ("ambient", D3DRS_AMBIENTMATERIALSOURCE),
                            ("specular", D3DRS_SPECULARMATERIALSOURCE),
                            ("emissive", D3DRS_EMISSIVEMATERIALSOURCE)):
            src = int(rs[rs_id])
            if colour_vertex and src == D3DMCS_COLOR1 and self.has_diffuse:
                self.sources[name] = "vertex_diffuse"
            elif colour_vertex and src == D3DMCS_COLOR2 and self.has_specular:
                self.sources[name] = "vertex_specular"
            else:
                self.sources[name] = "material"

    def _colour(self, name, vertex_diffuse, vertex_specular):
        src = self.sources[name]
        if src == "vertex_diffuse":
            if vertex_diffuse is None:
                raise ValueError("lighting: the setup was told the format declares COLOR0 "
                                 "(has_diffuse) but the vertex diffuse passed is None")
            return _rgba(vertex_diffuse)
        if src == "vertex_specular":
            if vertex_specular is None:
                raise ValueError("lighting: the setup was told the format declares COLOR1 "
                                 "(has_specular) but the vertex specular passed is None")
            return _rgba(vertex_specular)
        return self.material[name]

    def __call__(self, position, normal, diffuse, specular) -> tuple:
        """Light one vertex: `(eye position (3,), camera-space normal (3,) or None, vertex
        diffuse RGBA or None, vertex specular RGBA or None) -> (diffuse RGBA, specular RGBA)`.

        `normal` is the transformed, not yet normalised camera-space normal (None when the
        format has no normal). The result is saturated (`sat` per component).
        """
        with np.errstate(all="ignore"):
            return self._light(position, normal, diffuse, specular)

    def _light(self, position, normal, vdiffuse, vspecular):
        vx, vy, vz = (F32(c) for c in position)
        if normal is None or not self.has_normal:
            n = (_ZERO, _ZERO, _ZERO)
        else:
            n = tuple(F32(c) for c in normal)
            if self.normalize:
                n = normalize3(n)
        ambient = list(self.global_ambient)
        diffuse = [_ZERO, _ZERO, _ZERO]
        spec = [_ZERO, _ZERO, _ZERO, _ZERO]
        if self.specular_enable:
            eye = normalize3((-vx, -vy, -vz)) if self.local_viewer else (_ZERO, _ZERO, F32(-1.0))
        for lt in self.lights:
            if lt.type == D3DLIGHT_DIRECTIONAL:
                L = lt.direction
                k = _ONE
            else:
                dx = lt.position[0] - vx
                dy = lt.position[1] - vy
                dz = lt.position[2] - vz
                l2 = (dx * dx + dy * dy) + dz * dz
                d = np.sqrt(l2)
                if not d <= lt.range:
                    continue                       # beyond Range: nothing, not even ambient
                den = (lt.att0 + lt.att1 * d) + lt.att2 * l2
                att = _ONE / den if den > _ZERO else _ONE
                L = (dx / d, dy / d, dz / d) if d > _ZERO else (_ZERO, _ZERO, _ZERO)
                if lt.type == D3DLIGHT_SPOT:
                    rho = -_dot3(L, lt.direction)
                    if rho > lt.cos_theta:
                        spot = _ONE
                    elif rho <= lt.cos_phi:
                        continue                   # outside the cone: nothing
                    else:
                        base = (rho - lt.cos_phi) / (lt.cos_theta - lt.cos_phi)
                        spot = base if lt.falloff == _ONE else pow_f32(base, lt.falloff)
                    k = att * spot
                else:
                    k = att
            for c in range(3):
                ambient[c] = ambient[c] + lt.ambient[c] * k
            ndl = _dot3(n, L)
            if not ndl > _ZERO:
                continue
            dk = ndl * k
            for c in range(3):
                diffuse[c] = diffuse[c] + lt.diffuse[c] * dk
            if self.specular_enable:
                h = normalize3((L[0] + eye[0], L[1] + eye[1], L[2] + eye[2]))
                ndh = _dot3(n, h)
                if ndh > _ZERO:
                    sp = _ONE if self.power == _ZERO else pow_f32(ndh, self.power)
                    sk = sp * k
                    for c in range(4):
                        spec[c] = spec[c] + lt.specular[c] * sk
        cd = self._colour("diffuse", vdiffuse, vspecular)
        ca = self._colour("ambient", vdiffuse, vspecular)
        ce = self._colour("emissive", vdiffuse, vspecular)
        out_diffuse = tuple(sat((ca[c] * ambient[c] + cd[c] * diffuse[c]) + ce[c]) for c in range(3))
        out_diffuse = out_diffuse + (sat(cd[3]),)
        if self.specular_enable:
            cs = self._colour("specular", vdiffuse, vspecular)
            out_specular = tuple(sat(cs[c] * spec[c]) for c in range(4))
        elif vspecular is not None and self.has_specular:
            out_specular = tuple(sat(F32(c)) for c in vspecular)
        else:
            out_specular = DEFAULT_SPECULAR
        return out_diffuse, out_specular


def lighting_setup(state: StateSnapshot, has_normal: bool, has_diffuse: bool,
                   has_specular: bool) -> LightingSetup:
    """The per-draw lighting function of `state` (see `LightingSetup` and the module doc)."""
    return LightingSetup(state, has_normal, has_diffuse, has_specular)
