"""Fixed-function scenes for REF-vs-HAL tests: a bumpy lit mesh, drawn from one packet on
both devices.

`mesh(n)` is an n×n grid of quads (2n² indexed triangles) in front of a perspective camera,
with unnormalised varying normals and varying vertex colours; `draw_both` hands the same
`DrawPacket` state to `RefDevice` and `HalDevice`, each with its own fresh targets, and
returns both targets' pixels.
"""

from __future__ import annotations

import math

import numpy as np
from packets_hal import D3DFMT_A8R8G8B8, D3DFMT_D24S8, packet, state, surface

from pyd3d9.fvf import declaration_from_fvf
from pyd3d9.hal.device import HalDevice
from pyd3d9.ref.device import RefDevice
from pyd3d9.state import LightSnapshot
from pyd3d9.testing import vertices

POINT, SPOT, DIRECTIONAL = 1, 2, 3
SIZE = 24
D3DRS_ZENABLE = 7
#: What every target holds before a draw (each byte 0x5A), so a drawn black pixel counts.
CLEAR = 0x5A5A5A5A


def perspective(zn=1.0, zf=10.0, fov=math.radians(60)) -> np.ndarray:
    """A D3DXMatrixPerspectiveFovLH-style projection (row vectors)."""
    s = 1.0 / math.tan(fov / 2)
    q = zf / (zf - zn)
    return np.array([[s, 0, 0, 0], [0, s, 0, 0], [0, 0, q, 1], [0, 0, -zn * q, 0]], np.float32)


_LIGHT_DEFAULTS = dict(Direction=(0, 0, 1), Range=100.0, Falloff=1.0, Attenuation0=1.0, Theta=0.5, Phi=1.0)


def light(Type=DIRECTIONAL, index=0, **fields) -> LightSnapshot:
    """A light that reaches the mesh: unit attenuation, Range 100, a 0.5/1.0 cone (pass what
    the test sets)."""
    return LightSnapshot.of(index, Type, **{**_LIGHT_DEFAULTS, **fields})


def material(diffuse=(0.8, 0.6, 0.4, 0.7), ambient=(0.3, 0.3, 0.3, 1), specular=(0.9, 0.9, 0.9, 0.5),
             emissive=(0.05, 0.0, 0.1, 0), power=12.0):
    return (tuple(diffuse), tuple(ambient), tuple(specular), tuple(emissive), float(power))


def mesh(n: int = 6):
    """(positions (V, 3), normals (V, 3), diffuse and specular D3DCOLORs (V,), triangle
    indices (2n², 3)) of a bumpy grid spanning about x, y ∈ [−1.2, 1.2] at z ≈ 3."""
    g = np.linspace(-1.2, 1.2, n + 1)
    pos, nrm, dif, spe = [], [], [], []
    for j, y in enumerate(g):
        for i, x in enumerate(g):
            z = 3.0 + 0.4 * math.sin(2 * x) * math.cos(2 * y)
            pos.append((x, y, z))
            nrm.append((0.6 * math.sin(3 * x), 0.5 * math.cos(2 * y), -1.0 - 0.3 * x))
            dif.append(0xFF000000 | (40 * i % 256) << 16 | (200 - 20 * j) % 256 << 8 | (90 + 30 * i) % 256)
            spe.append(((60 + 25 * j) % 256) << 24 | (30 * j % 256) << 16 | (15 * i) << 8 | 0x40)
    tris = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            tris += [(a, a + 1, a + n + 1), (a + 1, a + n + 2, a + n + 1)]
    return np.array(pos), np.array(nrm), dif, spe, np.array(tris)


def draw_both(fvf_or_decl, rows, rs=None, *, indices=None, depth=False, prim=4, count=None,
              dtype=None, **snap):
    """Draw `rows` (FVF rows, or rows of `dtype` with a declaration) on REF and on HAL:
    returns (REF target bytes, HAL target bytes) as uint32 (SIZE, SIZE) arrays, after
    asserting the depth-stencil bytes agree too when `depth`."""
    if isinstance(fvf_or_decl, int):
        data = vertices(fvf_or_decl, rows)
        elements = declaration_from_fvf(fvf_or_decl)
        pretransformed = (fvf_or_decl & 0x400E) == 0x4
    else:
        data = np.array([tuple(r) for r in rows], dtype=dtype)
        elements = fvf_or_decl
        pretransformed = False
    table = {D3DRS_ZENABLE: 1 if depth else 0}
    table.update(rs or {})
    if count is None:
        count = (len(indices) if indices is not None else len(rows)) // 3 if prim == 4 else len(rows)
    out = []
    for device in (RefDevice(), HalDevice()):
        st = state(SIZE, SIZE, table, **snap)
        rt = surface(D3DFMT_A8R8G8B8, SIZE, SIZE)
        rt.bits[:] = 0x5A
        ds = None
        if depth:
            ds = surface(D3DFMT_D24S8, SIZE, SIZE)
            ds.bits[:] = 0xFF
        raw = np.frombuffer(data.tobytes(), np.uint8).copy()
        pk = packet(prim, count, st, rt, ds, data=raw, stride=data.dtype.itemsize,
                    elements=elements, indices=None if indices is None else np.ravel(indices),
                    pretransformed=pretransformed)
        device.draw(pk)
        out.append((rt.bits[:, :SIZE * 4].copy().view("<u4").reshape(SIZE, SIZE),
                    None if ds is None else ds.bits.copy()))
    (ref, ref_ds), (hal, hal_ds) = out
    if depth:
        assert (ref_ds == hal_ds).all(), "depth-stencil bytes differ"
    return ref, hal


def assert_same_and_drawn(ref, hal, min_colours: int = 4):
    """REF == HAL bit for bit, and the picture is not trivial: some pixels drawn (the clear
    value is 0) with at least `min_colours` distinct values."""
    assert (ref != CLEAR).sum() > 0, "nothing was drawn"
    assert len(np.unique(ref)) >= min_colours, f"only {len(np.unique(ref))} colours"
    diff = np.argwhere(ref != hal)
    assert diff.size == 0, (f"{len(diff)} pixels differ, first at (y, x) = {tuple(diff[0])}: "
                            f"REF {ref[tuple(diff[0])]:#010x} HAL {hal[tuple(diff[0])]:#010x}")
