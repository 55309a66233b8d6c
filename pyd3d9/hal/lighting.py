"""Fixed-function per-vertex lighting in camera space, for all vertices of a draw at once.

Rules: spec §5 "Lighting", §11.1, §12.2-12.3, §12.5; the float32 operation order and the
open choices are pipeline contract §11.1-11.3, which this module follows column by column
(numpy float32 arrays, products written out term by term, never ``@``/``np.dot``, whose
summation order is BLAS's).

`lighting_setup(snapshot, has_normal, has_diffuse, has_specular)` decides once per draw
which terms exist — which lights of which type, whether specular is computed, which
colours come from the vertex — and returns a closure that runs only those:

    light = lighting_setup(snapshot, has_normal, has_diffuse, has_specular)
    normals = transform_normals(object_normals, normal_matrix(snapshot.world[0], snapshot.view))
    diffuse, specular = light(eye_xyz, normals, vertex_diffuse, vertex_specular)

Arrays: positions and normals ``(N, 3)`` float32, colours ``(N, 4)`` float32 (None when the
format does not declare them); the results are saturated ``(N, 4)`` float32 arrays.
"""

from __future__ import annotations

import numpy as np

from ..caps import device_caps
from ..constants import (D3DDEVTYPE_HAL, D3DLIGHT_DIRECTIONAL, D3DLIGHT_POINT, D3DLIGHT_SPOT,
                         D3DMCS_COLOR1, D3DMCS_COLOR2, D3DRS_AMBIENT,
                         D3DRS_AMBIENTMATERIALSOURCE, D3DRS_COLORVERTEX,
                         D3DRS_DIFFUSEMATERIALSOURCE, D3DRS_EMISSIVEMATERIALSOURCE,
                         D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS, D3DRS_SPECULARENABLE,
                         D3DRS_SPECULARMATERIALSOURCE)
from ..state import StateSnapshot
from .arith import saturate

__all__ = ["MAX_ACTIVE_LIGHTS", "normalize_rows", "normal_matrix", "transform_normals",
           "lighting_setup", "lighting_key", "pow_f32"]

_F0 = np.float32(0.0)
_F1 = np.float32(1.0)
MAX_ACTIVE_LIGHTS = int(device_caps(D3DDEVTYPE_HAL).MaxActiveLights)


def pow_f32(x: np.ndarray, p) -> np.ndarray:
    """Contract §11.1 `pow`: numpy's float64 power of contiguous float32 inputs, rounded once."""
    base = np.ascontiguousarray(x, dtype=np.float64)
    expo = np.full(base.shape, float(p), dtype=np.float64)
    return np.power(base, expo).astype(np.float32)


def normalize_rows(v: np.ndarray) -> np.ndarray:
    """Contract `norm` per row of ``(N, 3)``: `v / sqrt((x·x + y·y) + z·z)`, 0 where the
    length is not > 0 (zero, NaN, or an overflow to inf gives 0 / inf = 0)."""
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    length = np.sqrt((x * x + y * y) + z * z)
    good = length > _F0
    safe = np.where(good, length, _F1)
    out = np.empty_like(v)
    for c in range(3):
        out[:, c] = np.where(good, v[:, c] / safe, _F0)
    return out


def _norm_cols(x, y, z) -> tuple:
    """Contract `norm` on three float32 columns (or scalars broadcast against them)."""
    length = np.sqrt((x * x + y * y) + z * z)
    good = length > _F0
    safe = np.where(good, length, _F1)
    return tuple(np.where(good, c / safe, _F0) for c in (x, y, z))


def normal_matrix(world, view) -> np.ndarray:
    """The float32 ``(3, 3)`` normal matrix of `world·view` (contract §11.1): the upper 3×3
    of `inverse(W·V)ᵀ` (float64, 4×4 inverse), or of `W·V` itself when that is singular."""
    w = np.asarray(world, dtype=np.float32).astype(np.float64)
    v = np.asarray(view, dtype=np.float32).astype(np.float64)
    wv = np.empty((4, 4), dtype=np.float64)
    for r in range(4):
        for c in range(4):
            wv[r, c] = ((w[r, 0] * v[0, c] + w[r, 1] * v[1, c]) + w[r, 2] * v[2, c]) + w[r, 3] * v[3, c]
    try:
        with np.errstate(all="ignore"):
            inv = np.linalg.inv(wv)
    except np.linalg.LinAlgError:
        inv = None
    if inv is not None and np.all(np.isfinite(inv)):
        return inv.T[:3, :3].astype(np.float32)
    return wv[:3, :3].astype(np.float32)


def transform_normals(n: np.ndarray, nm: np.ndarray) -> np.ndarray:
    """``(N, 3)`` normals times the 3×3 `nm`: `(n0·M0c + n1·M1c) + n2·M2c` per column."""
    n = np.asarray(n, dtype=np.float32)
    nm = np.asarray(nm, dtype=np.float32)
    out = np.empty((n.shape[0], 3), dtype=np.float32)
    for c in range(3):
        out[:, c] = (n[:, 0] * nm[0, c] + n[:, 1] * nm[1, c]) + n[:, 2] * nm[2, c]
    return out


def _vec(c) -> np.ndarray:
    return np.array(c, dtype=np.float32)


def _cos_half(angle: float) -> np.float32:
    return np.float32(np.cos(np.array([float(np.float32(angle)) * 0.5], dtype=np.float64))[0])


def _camera_light(L, view: np.ndarray) -> dict:
    """Camera-space constants of one light (contract §11.1), as float32 scalars/vectors."""
    vw = view
    p = [np.float32(c) for c in L.Position]
    position = _vec([((p[0] * vw[0, c] + p[1] * vw[1, c]) + p[2] * vw[2, c]) + vw[3, c]
                     for c in range(3)])
    d = [np.float32(c) for c in L.Direction]
    dv = _vec([(d[0] * vw[0, c] + d[1] * vw[1, c]) + d[2] * vw[2, c] for c in range(3)])
    dn = normalize_rows(dv.reshape(1, 3))[0]
    kind = int(L.Type)
    return dict(
        type=kind, position=position,
        direction=-dn if kind == D3DLIGHT_DIRECTIONAL else dn,
        diffuse=_vec(L.Diffuse), specular=_vec(L.Specular), ambient=_vec(L.Ambient),
        range=np.float32(L.Range), falloff=np.float32(L.Falloff),
        att=(np.float32(L.Attenuation0), np.float32(L.Attenuation1), np.float32(L.Attenuation2)),
        cos_theta=_cos_half(L.Theta), cos_phi=_cos_half(L.Phi))


def _colour_sources(rs, has_diffuse: bool, has_specular: bool) -> tuple:
    """(diffuse, ambient, specular, emissive) sources: 'd' vertex diffuse, 's' vertex
    specular, 'm' material (spec §12.5, contract §11.2)."""
    out = []
    for rs_id in (D3DRS_DIFFUSEMATERIALSOURCE, D3DRS_AMBIENTMATERIALSOURCE,
                  D3DRS_SPECULARMATERIALSOURCE, D3DRS_EMISSIVEMATERIALSOURCE):
        src = int(rs[rs_id])
        if rs[D3DRS_COLORVERTEX] and src == D3DMCS_COLOR1 and has_diffuse:
            out.append("d")
        elif rs[D3DRS_COLORVERTEX] and src == D3DMCS_COLOR2 and has_specular:
            out.append("s")
        else:
            out.append("m")
    return tuple(out)


def _active_lights(state: StateSnapshot) -> list:
    return [L for L in state.lights[:MAX_ACTIVE_LIGHTS]
            if int(L.Type) in (D3DLIGHT_POINT, D3DLIGHT_SPOT, D3DLIGHT_DIRECTIONAL)]


def lighting_key(state: StateSnapshot, has_normal: bool, has_diffuse: bool,
                 has_specular: bool) -> tuple:
    """The structure the lighting closure is specialised on (for a HAL state-key cache):
    light types in order, normal present, specular on, local viewer, normalisation, colour
    sources. Two draws with the same key run the same code with different constants."""
    rs = state.rs
    return (tuple(int(L.Type) for L in _active_lights(state)), bool(has_normal),
            bool(rs[D3DRS_SPECULARENABLE]), bool(rs[D3DRS_LOCALVIEWER]),
            bool(rs[D3DRS_NORMALIZENORMALS]), _colour_sources(rs, has_diffuse, has_specular),
            bool(has_specular))


def lighting_setup(state: StateSnapshot, has_normal: bool, has_diffuse: bool,
                   has_specular: bool):
    """Build the per-draw lighting closure (see the module docstring and contract §11.3).

    The closure is `light(position (N,3), normal (N,3) or None, diffuse (N,4) or None,
    specular (N,4) or None) -> (diffuse (N,4), specular (N,4))`, all float32.
    """
    rs = state.rs
    view = np.asarray(state.view, dtype=np.float32)
    with np.errstate(all="ignore"):
        lights = [_camera_light(L, view) for L in _active_lights(state)]
    spec_on = bool(rs[D3DRS_SPECULARENABLE])
    local_viewer = bool(rs[D3DRS_LOCALVIEWER])
    normalize = bool(rs[D3DRS_NORMALIZENORMALS])
    has_normal = bool(has_normal)
    has_specular = bool(has_specular)
    v = int(rs[D3DRS_AMBIENT])
    ga = np.array([(v >> 16) & 255, (v >> 8) & 255, v & 255], dtype=np.float32) / np.float32(255)
    mat_d, mat_a, mat_s, mat_e, power = state.material
    material = {"diffuse": _vec(mat_d), "ambient": _vec(mat_a), "specular": _vec(mat_s),
                "emissive": _vec(mat_e)}
    power = np.float32(power)
    src = dict(zip(("diffuse", "ambient", "specular", "emissive"),
                   _colour_sources(rs, has_diffuse, has_specular)))

    def colour(name, vd, vs, n):
        s = src[name]
        if s != "m" and (vd if s == "d" else vs) is None:
            which = "COLOR0 (has_diffuse)" if s == "d" else "COLOR1 (has_specular)"
            raise ValueError(f"lighting: the setup was told the format declares {which} but "
                             f"the vertex colours passed are None")
        if s == "d":
            return np.asarray(vd, dtype=np.float32)
        if s == "s":
            return np.asarray(vs, dtype=np.float32)
        return np.broadcast_to(material[name], (n, 4))

    def light_terms(lt):
        """The per-light step `step(pos, nrm, eye, amb, dif, spe)`, updating the accumulator
        columns in place. Vectors are tuples of contiguous float32 columns; a masked update
        `np.add(a, t, out=a, where=m)` is `a + t` where m holds and `a` elsewhere."""
        kind = lt["type"]
        ambient, diffuse, specular = lt["ambient"], lt["diffuse"], lt["specular"]

        def factor(pos):
            """(mask of vertices the light reaches or None for all, k or None for 1, L)."""
            if kind == D3DLIGHT_DIRECTIONAL:
                return None, None, tuple(lt["direction"])
            lp = lt["position"]
            dx, dy, dz = lp[0] - pos[0], lp[1] - pos[1], lp[2] - pos[2]
            l2 = (dx * dx + dy * dy) + dz * dz
            d = np.sqrt(l2)
            reach = d <= lt["range"]
            a0, a1, a2 = lt["att"]
            den = (a0 + a1 * d) + a2 * l2
            good = den > _F0
            att = np.where(good, _F1 / np.where(good, den, _F1), _F1)
            pos_d = d > _F0
            safe_d = np.where(pos_d, d, _F1)
            L = tuple(np.where(pos_d, c / safe_d, _F0) for c in (dx, dy, dz))
            if kind == D3DLIGHT_SPOT:
                dn = lt["direction"]
                rho = -((L[0] * dn[0] + L[1] * dn[1]) + L[2] * dn[2])
                ct, cp = lt["cos_theta"], lt["cos_phi"]
                inner = rho > ct
                outer = rho <= cp
                base = (rho - cp) / (ct - cp)
                if lt["falloff"] != _F1:
                    # pow only in the penumbra, where it is used; the ufunc is elementwise,
                    # so the values are those of the whole column
                    pen = ~inner & ~outer
                    powered = np.ones_like(base)
                    powered[pen] = pow_f32(base[pen], lt["falloff"])
                    base = powered
                spot = np.where(inner, _F1, base)
                reach &= inner | ~outer
                return reach, att * spot, L
            return reach, att, L

        def step(pos, nrm, eye, amb, dif, spe):
            reach, k, L = factor(pos)
            for c in range(3):
                if reach is None:                    # directional: k = 1, every vertex
                    amb[c] += ambient[c] * _F1
                else:
                    np.add(amb[c], ambient[c] * k, out=amb[c], where=reach)
            if nrm is None:
                return
            ndl = (nrm[0] * L[0] + nrm[1] * L[1]) + nrm[2] * L[2]
            lit = ndl > _F0
            if reach is not None:
                lit &= reach
                dk = ndl * k
            else:
                dk = ndl * _F1
            for c in range(3):
                np.add(dif[c], diffuse[c] * dk, out=dif[c], where=lit)
            if eye is None:
                return
            h = _norm_cols(L[0] + eye[0], L[1] + eye[1], L[2] + eye[2])
            ndh = (nrm[0] * h[0] + nrm[1] * h[1]) + nrm[2] * h[2]
            shine = lit & (ndh > _F0)
            sp = np.ones_like(ndh)
            if power != _F0:
                sp[shine] = pow_f32(ndh[shine], power)
            sk = sp * k if reach is not None else sp * _F1
            for c in range(4):
                np.add(spe[c], specular[c] * sk, out=spe[c], where=shine)

        return step

    steps = [light_terms(lt) for lt in lights]

    def light(position, normal, vdiffuse, vspecular):
        pos_rows = np.asarray(position, dtype=np.float32)
        n = pos_rows.shape[0]
        with np.errstate(all="ignore"):
            pos = tuple(np.ascontiguousarray(pos_rows[:, c]) for c in range(3))
            nrm = None
            if has_normal and normal is not None:
                nr = np.asarray(normal, dtype=np.float32)
                nrm = tuple(np.ascontiguousarray(nr[:, c]) for c in range(3))
                if normalize:
                    nrm = _norm_cols(*nrm)
            eye = None
            if spec_on and nrm is not None:
                if local_viewer:
                    eye = _norm_cols(-pos[0], -pos[1], -pos[2])
                else:
                    eye = (_F0, _F0, np.float32(-1.0))
            amb = [np.full(n, ga[c], dtype=np.float32) for c in range(3)]
            dif = [np.zeros(n, dtype=np.float32) for _ in range(3)]
            spe = [np.zeros(n, dtype=np.float32) for _ in range(4)] if spec_on else None
            for step in steps:
                step(pos, nrm, eye, amb, dif, spe)
            cd = colour("diffuse", vdiffuse, vspecular, n)
            ca = colour("ambient", vdiffuse, vspecular, n)
            ce = colour("emissive", vdiffuse, vspecular, n)
            out_d = np.empty((n, 4), dtype=np.float32)
            for c in range(3):
                out_d[:, c] = (ca[:, c] * amb[c] + cd[:, c] * dif[c]) + ce[:, c]
            out_d[:, 3] = cd[:, 3]
            out_d = saturate(out_d)
            if spec_on:
                cs = colour("specular", vdiffuse, vspecular, n)
                out_s = np.empty((n, 4), dtype=np.float32)
                for c in range(4):
                    out_s[:, c] = cs[:, c] * spe[c]
                out_s = saturate(out_s)
            elif has_specular and vspecular is not None:
                out_s = saturate(np.asarray(vspecular, dtype=np.float32))
            else:
                out_s = np.empty((n, 4), dtype=np.float32)
                out_s[:] = (0.0, 0.0, 0.0, 1.0)
        return out_d, out_s

    return light

