"""Snapshots and light records for the fixed-function math tests (lighting, fog, blending).

The tests call the stage functions directly with a `StateSnapshot` built here from the
device defaults, so each test states only the render states, lights and matrices it is about.
"""

from __future__ import annotations

import struct

import numpy as np

from pyd3d9.state import (LightSnapshot, StateSnapshot, default_render_states,
                          default_sampler_states, default_stage_states)

POINT, SPOT, DIRECTIONAL = 1, 2, 3


def f2dw(x: float) -> int:
    """A float render-state value as its DWORD bits."""
    return struct.unpack("<I", struct.pack("<f", x))[0]


_LIGHT_DEFAULTS = dict(Direction=(0, 0, 1))


def light(Type=DIRECTIONAL, index=0, **fields) -> LightSnapshot:
    """A LightSnapshot with D3DLIGHT9's zero defaults (pass only what the test sets)."""
    return LightSnapshot.of(index, Type, **{**_LIGHT_DEFAULTS, **fields})


def snapshot(rs: dict | None = None, lights=(), material=None, view=None, world=None,
             projection=None) -> StateSnapshot:
    """A StateSnapshot with the D3D9 defaults, `rs` overrides (float values become DWORDs),
    `lights` (enabled, in index order), `material` ((D, A, S, E), Power) and matrices.
    `world` may be one (4, 4) matrix (WORLDMATRIX(0)) or a dict index -> matrix."""
    table = default_render_states(256.0, False)
    for k, v in (rs or {}).items():
        table[k] = f2dw(v) if isinstance(v, float) else int(v) & 0xFFFFFFFF
    worlds = np.tile(np.eye(4, dtype=np.float32), (256, 1, 1))
    if isinstance(world, dict):
        for i, m in world.items():
            worlds[i] = np.asarray(m, dtype=np.float32)
    elif world is not None:
        worlds[0] = np.asarray(world, dtype=np.float32)
    zero = (0.0, 0.0, 0.0, 0.0)
    if material is None:
        material = (zero, zero, zero, zero, 0.0)
    eye = np.eye(4, dtype=np.float32)
    return StateSnapshot(
        rs=table, tss=default_stage_states(), ss=default_sampler_states(), world=worlds,
        view=np.asarray(view if view is not None else eye, dtype=np.float32),
        projection=np.asarray(projection if projection is not None else eye, dtype=np.float32),
        texture_transforms=np.tile(eye, (8, 1, 1)), viewport=(0, 0, 64, 64, 0.0, 1.0),
        scissor=(0, 0, 64, 64), clip_planes=np.zeros((6, 4), np.float32),
        material=tuple(tuple(map(float, c)) for c in material[:4]) + (float(material[4]),),
        lights=tuple(lights), textures={})


def bits(a) -> np.ndarray:
    """float32 values as their uint32 bit patterns, for exact (bitwise) comparison."""
    return np.asarray(a, dtype=np.float32).view(np.uint32)


def ulps(a: float, b: float) -> int:
    """Distance in float32 ULPs between two finite float32 values of the same sign."""
    ia = int(np.float32(a).view(np.int32))
    ib = int(np.float32(b).view(np.int32))
    return abs(ia - ib)


# --- device adapters: the same call shape on REF (one vertex at a time) and HAL (columns) ---

def light_vertices(device: str, snap, positions, normals=None, diffuse=None, specular=None,
                   has_normal=True, has_diffuse=False, has_specular=False):
    """Light rows of vertices on `device` ("ref" or "hal"): (diffuse (N,4), specular (N,4))."""
    positions = np.asarray(positions, dtype=np.float32).reshape(-1, 3)
    n = positions.shape[0]
    nrm = None if normals is None else np.asarray(normals, dtype=np.float32).reshape(n, 3)
    dif = None if diffuse is None else np.asarray(diffuse, dtype=np.float32).reshape(n, 4)
    spe = None if specular is None else np.asarray(specular, dtype=np.float32).reshape(n, 4)
    if device == "ref":
        from pyd3d9.ref.lighting import lighting_setup
        f = lighting_setup(snap, has_normal, has_diffuse, has_specular)
        rows = [f(positions[i], None if nrm is None else nrm[i], None if dif is None else dif[i],
                  None if spe is None else spe[i]) for i in range(n)]
        return (np.array([r[0] for r in rows], dtype=np.float32).reshape(n, 4),
                np.array([r[1] for r in rows], dtype=np.float32).reshape(n, 4))
    from pyd3d9.hal.lighting import lighting_setup
    return lighting_setup(snap, has_normal, has_diffuse, has_specular)(positions, nrm, dif, spe)


# --- an independent float64 transcription of the D3D9 lighting equations (the docs' form) ---

def lighting_f64(snap, V, N, vd=None, vs=None, has_diffuse=False, has_specular=False):
    """D3D9 "Mathematics of Lighting" in float64, written from the docs (spec §5), for one
    vertex: returns (diffuse rgba, specular rgba), saturated, as float64."""
    import math
    rs = snap.rs
    V = np.asarray(V, float)
    N = np.asarray(N, float)
    if rs[143]:
        ln = np.linalg.norm(N)
        N = N / ln if ln > 0 else np.zeros(3)
    view = np.asarray(snap.view, float)
    md, ma, ms, me = (np.asarray(c, float) for c in snap.material[:4])
    power = snap.material[4]

    def src(state, mat):
        s = int(rs[state])
        if rs[141] and s == 1 and has_diffuse:
            return np.asarray(vd, float)
        if rs[141] and s == 2 and has_specular:
            return np.asarray(vs, float)
        return mat
    Cd, Ca, Cs, Ce = src(145, md), src(147, ma), src(146, ms), src(148, me)
    g = int(rs[139])
    amb = np.array([(g >> 16) & 255, (g >> 8) & 255, g & 255], float) / 255
    dif = np.zeros(3)
    spe = np.zeros(4)
    for L in snap.lights[:8]:
        if L.Type == DIRECTIONAL:
            d = np.asarray(L.Direction, float) @ view[:3, :3]
            ldir = -d / np.linalg.norm(d)
            k = 1.0
        else:
            lp = np.append(np.asarray(L.Position, float), 1.0) @ view
            D = lp[:3] - V
            dist = np.linalg.norm(D)
            if dist > L.Range:
                continue
            den = L.Attenuation0 + L.Attenuation1 * dist + L.Attenuation2 * dist * dist
            k = 1.0 / den if den > 0 else 1.0
            ldir = D / dist if dist > 0 else np.zeros(3)
            if L.Type == SPOT:
                d = np.asarray(L.Direction, float) @ view[:3, :3]
                rho = float(-ldir @ (d / np.linalg.norm(d)))
                ct, cp = math.cos(L.Theta / 2), math.cos(L.Phi / 2)
                if rho > ct:
                    spot = 1.0
                elif rho <= cp:
                    continue
                else:
                    spot = ((rho - cp) / (ct - cp)) ** L.Falloff
                k *= spot
        amb = amb + np.asarray(L.Ambient[:3], float) * k
        ndl = float(N @ ldir)
        if ndl <= 0:
            continue
        dif = dif + np.asarray(L.Diffuse[:3], float) * ndl * k
        if rs[29]:
            E = -V / np.linalg.norm(V) if rs[142] else np.array([0.0, 0.0, -1.0])
            H = ldir + E
            H = H / np.linalg.norm(H) if np.linalg.norm(H) > 0 else H
            ndh = float(N @ H)
            if ndh > 0:
                spe = spe + np.asarray(L.Specular, float) * (ndh ** power if power != 0 else 1.0) * k
    out_d = np.clip(np.append(Ce[:3] + Ca[:3] * amb + Cd[:3] * dif, Cd[3]), 0, 1)
    if rs[29]:
        out_s = np.clip(Cs * spe, 0, 1)
    elif has_specular:
        out_s = np.clip(np.asarray(vs, float), 0, 1)
    else:
        out_s = np.array([0, 0, 0, 1.0])
    return out_d, out_s
