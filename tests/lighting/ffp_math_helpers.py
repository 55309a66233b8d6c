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


def light(Type=DIRECTIONAL, Diffuse=(0, 0, 0, 0), Specular=(0, 0, 0, 0), Ambient=(0, 0, 0, 0),
          Position=(0, 0, 0), Direction=(0, 0, 1), Range=0.0, Falloff=0.0, Attenuation0=0.0,
          Attenuation1=0.0, Attenuation2=0.0, Theta=0.0, Phi=0.0, index=0) -> LightSnapshot:
    """A LightSnapshot with D3DLIGHT9's zero defaults (pass only what the test sets)."""
    return LightSnapshot(index=index, Type=Type, Diffuse=tuple(map(float, Diffuse)),
                         Specular=tuple(map(float, Specular)), Ambient=tuple(map(float, Ambient)),
                         Position=tuple(map(float, Position)),
                         Direction=tuple(map(float, Direction)), Range=float(Range),
                         Falloff=float(Falloff), Attenuation0=float(Attenuation0),
                         Attenuation1=float(Attenuation1), Attenuation2=float(Attenuation2),
                         Theta=float(Theta), Phi=float(Phi))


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
        lights=tuple(lights), textures={}, vertex_shader=None, pixel_shader=None,
        vs_const_f=np.zeros((256, 4), np.float32), vs_const_i=np.zeros((16, 4), np.int32),
        vs_const_b=np.zeros(16, np.int32), ps_const_f=np.zeros((224, 4), np.float32),
        ps_const_i=np.zeros((16, 4), np.int32), ps_const_b=np.zeros(16, np.int32))


def bits(a) -> np.ndarray:
    """float32 values as their uint32 bit patterns, for exact (bitwise) comparison."""
    return np.asarray(a, dtype=np.float32).view(np.uint32)


def ulps(a: float, b: float) -> int:
    """Distance in float32 ULPs between two finite float32 values of the same sign."""
    ia = int(np.float32(a).view(np.int32))
    ib = int(np.float32(b).view(np.int32))
    return abs(ia - ib)
