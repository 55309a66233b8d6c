"""REF == HAL, exactly: primitive types, indexed draws, UP draws, streams, declarations, FVFs,
instancing."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.structs import D3DVERTEXELEMENT9
from pyd3d9.testing import draw_up, fvf_dtype, vertices

SIZE = dict(width=32, height=32)
RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE


def _rainbow(n):
    """n distinct opaque colours."""
    return [0xFF000000 | ((37 * i + 200) % 256) << 16 | ((91 * i + 30) % 256) << 8 | (53 * i + 120) % 256
            for i in range(n)]


def _screen_points(n, seed):
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-2.0, 34.0, size=(n, 2))
    z = rng.uniform(0.0, 1.0, size=n)
    return [(x, y, zz, 1.0, c) for (x, y), zz, c in zip(xy, z, _rainbow(n))]


def _no_cull(dev):
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)


@pytest.mark.parametrize("pt,n", [(D3DPT_POINTLIST, 12), (D3DPT_LINELIST, 12), (D3DPT_LINESTRIP, 9),
                                  (D3DPT_TRIANGLELIST, 12), (D3DPT_TRIANGLESTRIP, 9),
                                  (D3DPT_TRIANGLEFAN, 9)],
                         ids=["pointlist", "linelist", "linestrip", "trianglelist", "trianglestrip",
                              "trianglefan"])
def test_primitive_types(d3d9_compare, pt, n):
    verts = vertices(RHW_DIFFUSE, _screen_points(n, seed=pt))

    def scene(dev):
        _no_cull(dev)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
        draw_up(dev, pt, verts, RHW_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def _vb(dev, verts, fvf=0):
    vb = dev.CreateVertexBuffer(verts.nbytes, 0, fvf, D3DPOOL_MANAGED, None)
    vb.Lock(0, 0, 0)[:] = verts.view(np.uint8).reshape(-1)
    vb.Unlock()
    return vb


def _ib(dev, indices, fmt):
    data = np.asarray(indices, dtype=np.uint16 if fmt == D3DFMT_INDEX16 else np.uint32)
    ib = dev.CreateIndexBuffer(data.nbytes, 0, fmt, D3DPOOL_MANAGED, None)
    ib.Lock(0, 0, 0)[:] = data.view(np.uint8)
    ib.Unlock()
    return ib


# A 4x4 grid of screen vertices; indexed draws pick triangles out of it.
GRID = vertices(RHW_DIFFUSE, [(2 + 9.5 * (i % 4), 1.5 + 9.7 * (i // 4), 0.1 * (i % 7), 1.0, c)
                              for i, c in enumerate(_rainbow(16))])
GRID_TRIS = [0, 1, 4, 1, 5, 4, 2, 7, 6, 5, 10, 9, 10, 11, 15, 8, 13, 12, 6, 11, 10, 3, 7, 2]


@pytest.mark.parametrize("fmt", [D3DFMT_INDEX16, D3DFMT_INDEX32], ids=["index16", "index32"])
@pytest.mark.parametrize("base,start", [(0, 0), (0, 6), (3, 0), (-5, 3)],
                         ids=["plain", "startindex6", "base3", "base-5"])
def test_indexed(d3d9_compare, fmt, base, start):
    # The vertex buffer is padded so that every BaseVertexIndex + index lands in GRID.
    pad = 5
    padded = np.concatenate([np.zeros(pad, GRID.dtype), GRID, np.zeros(pad, GRID.dtype)])
    indices = [i + pad - base for i in GRID_TRIS]

    def scene(dev):
        _no_cull(dev)
        vb, ib = _vb(dev, padded, RHW_DIFFUSE), _ib(dev, indices, fmt)
        dev.SetFVF(RHW_DIFFUSE)
        dev.SetStreamSource(0, vb, 0, GRID.dtype.itemsize)
        dev.SetIndices(ib)
        lo, hi = min(indices[start:]), max(indices[start:])
        dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, base, lo, hi - lo + 1, start,
                                 (len(indices) - start) // 3)
        dev.SetIndices(None)
        dev.SetStreamSource(0, None, 0, 0)
        vb.Release()
        ib.Release()
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("pt", [D3DPT_LINESTRIP, D3DPT_TRIANGLESTRIP, D3DPT_POINTLIST],
                         ids=["linestrip", "trianglestrip", "pointlist"])
def test_indexed_other_types(d3d9_compare, pt):
    indices = [0, 5, 1, 6, 2, 7, 3, 11, 15, 14]

    def scene(dev):
        _no_cull(dev)
        vb, ib = _vb(dev, GRID, RHW_DIFFUSE), _ib(dev, indices, D3DFMT_INDEX16)
        dev.SetFVF(RHW_DIFFUSE)
        dev.SetStreamSource(0, vb, 0, GRID.dtype.itemsize)
        dev.SetIndices(ib)
        count = {D3DPT_LINESTRIP: 9, D3DPT_TRIANGLESTRIP: 8, D3DPT_POINTLIST: 10}[pt]
        dev.DrawIndexedPrimitive(pt, 0, 0, 16, 0, count)
        dev.SetIndices(None)
        dev.SetStreamSource(0, None, 0, 0)
        vb.Release()
        ib.Release()
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("fmt", [D3DFMT_INDEX16, D3DFMT_INDEX32], ids=["index16", "index32"])
def test_indexed_up(d3d9_compare, fmt):
    indices = np.asarray(GRID_TRIS, dtype=np.uint16 if fmt == D3DFMT_INDEX16 else np.uint32)

    def scene(dev):
        _no_cull(dev)
        dev.SetFVF(RHW_DIFFUSE)
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 16, len(indices) // 3, indices, fmt,
                                   GRID, GRID.dtype.itemsize)
    d3d9_compare(scene, **SIZE)


def test_draw_primitive_start_vertex(d3d9_compare):
    def scene(dev):
        _no_cull(dev)
        vb = _vb(dev, GRID, RHW_DIFFUSE)
        dev.SetFVF(RHW_DIFFUSE)
        dev.SetStreamSource(0, vb, 0, GRID.dtype.itemsize)
        dev.DrawPrimitive(D3DPT_TRIANGLESTRIP, 3, 6)
        dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 9, 3)
        dev.SetStreamSource(0, None, 0, 0)
        vb.Release()
    d3d9_compare(scene, **SIZE)


def _decl(dev, elements):
    return dev.CreateVertexDeclaration([D3DVERTEXELEMENT9(*e) for e in elements]
                                       + [D3DVERTEXELEMENT9(0xFF, 0, D3DDECLTYPE_UNUSED, 0, 0, 0)])


def test_multiple_streams(d3d9_compare):
    """Positions in stream 0 (stride 16 with padding), colours in stream 1 at an offset,
    specular in stream 2 with stride 8."""
    pos = np.zeros((6, 4), np.float32)
    pos[:, :2] = [(1, 1), (30, 4), (6, 29), (31, 31), (3, 20), (25, 8)]
    pos[:, 2] = np.linspace(0.1, 0.9, 6)
    colours = np.array([0] * 3 + _rainbow(6), np.uint32)      # offset of 12 bytes
    spec = np.zeros((6, 2), np.uint32)
    spec[:, 0] = [0xFF404040, 0xFF000080, 0xFF008000, 0xFF800000, 0xFF101010, 0xFF7F7F7F]

    def scene(dev):
        _no_cull(dev)
        dev.SetRenderState(D3DRS_SPECULARENABLE, 1)
        decl = _decl(dev, [(0, 0, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_POSITIONT, 0),
                           (1, 0, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 0),
                           (2, 0, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 1)])
        vbs = [_vb(dev, a) for a in (pos, colours, spec)]
        dev.SetVertexDeclaration(decl)
        dev.SetStreamSource(0, vbs[0], 0, 16)
        dev.SetStreamSource(1, vbs[1], 12, 4)
        dev.SetStreamSource(2, vbs[2], 0, 8)
        dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 2)
        for i in range(3):
            dev.SetStreamSource(i, None, 0, 0)
        dev.SetVertexDeclaration(None)
        for vb in vbs:
            vb.Release()
        decl.Release()
    d3d9_compare(scene, **SIZE)


def _half(values):
    return np.asarray(values, np.float16).view(np.uint16)


# Colour element encodings (raw little-endian bytes per vertex, three vertices) -> exercised as
# COLOR0 of pre-transformed triangles: every D3DDECLTYPE except the position-only UNUSED.
_COLOUR_TYPES = {
    "FLOAT1": (D3DDECLTYPE_FLOAT1, np.array([[0.25], [1.5], [-0.5]], np.float32)),
    "FLOAT2": (D3DDECLTYPE_FLOAT2, np.array([[0.25, 0.75], [1.0, 0.0], [0.5, 0.1]], np.float32)),
    "FLOAT3": (D3DDECLTYPE_FLOAT3, np.array([[0.2, 0.4, 0.6], [0.9, 0.1, 0.3], [0.0, 1.0, 0.5]], np.float32)),
    "FLOAT4": (D3DDECLTYPE_FLOAT4, np.array([[0.2, 0.4, 0.6, 1], [0.9, 0.1, 0.3, 0.5], [0, 1, 0.5, 0.2]], np.float32)),
    "D3DCOLOR": (D3DDECLTYPE_D3DCOLOR, np.array([0xFF102030, 0x80F0E0D0, 0x40FF00FF], np.uint32)),
    "UBYTE4": (D3DDECLTYPE_UBYTE4, np.array([[0, 1, 2, 1], [1, 0, 1, 0], [3, 1, 0, 1]], np.uint8)),
    "UBYTE4N": (D3DDECLTYPE_UBYTE4N, np.array([[10, 128, 255, 255], [200, 50, 0, 90], [1, 2, 3, 4]], np.uint8)),
    "SHORT2": (D3DDECLTYPE_SHORT2, np.array([[0, 1], [1, 0], [-1, 1]], np.int16)),
    "SHORT4": (D3DDECLTYPE_SHORT4, np.array([[0, 1, 0, 1], [1, 0, 1, 1], [-3, 1, 1, 0]], np.int16)),
    "SHORT2N": (D3DDECLTYPE_SHORT2N, np.array([[16000, 32767], [-32768, 8000], [100, -5]], np.int16)),
    "SHORT4N": (D3DDECLTYPE_SHORT4N, np.array([[16000, 32767, 3000, 32767], [-32768, 8000, 20000, 1],
                                               [100, -5, 32767, 16384]], np.int16)),
    "USHORT2N": (D3DDECLTYPE_USHORT2N, np.array([[0, 65535], [32768, 1000], [65000, 30000]], np.uint16)),
    "USHORT4N": (D3DDECLTYPE_USHORT4N, np.array([[0, 65535, 1, 65535], [32768, 1000, 50000, 40000],
                                                 [65000, 30000, 20000, 10000]], np.uint16)),
    "UDEC3": (D3DDECLTYPE_UDEC3, np.array([0 | 1 << 10 | 1 << 20, 1 | 0 << 10 | 1023 << 20,
                                           1023 | 1 << 10 | 0 << 20], np.uint32)),
    "DEC3N": (D3DDECLTYPE_DEC3N, np.array([100 | 300 << 10 | 511 << 20, 511 | 0x200 << 10 | 50 << 20,
                                           0x3FF | 256 << 10 | 400 << 20], np.uint32)),
    "FLOAT16_2": (D3DDECLTYPE_FLOAT16_2, _half([[0.3, 0.7], [1.0, 0.05], [0.6, 0.6]]).reshape(3, 2)),
    "FLOAT16_4": (D3DDECLTYPE_FLOAT16_4, _half([[0.3, 0.7, 0.2, 1], [1.0, 0.05, 0.9, 0.5],
                                                [0.6, 0.6, 0.1, 0.25]]).reshape(3, 4)),
}


@pytest.mark.parametrize("name", list(_COLOUR_TYPES))
def test_decl_colour_type(d3d9_compare, name):
    decltype, data = _COLOUR_TYPES[name]
    raw = np.ascontiguousarray(data).view(np.uint8).reshape(3, -1)
    pos = np.array([[2, 1, 0.5, 1], [30, 12, 0.5, 1], [8, 30, 0.5, 1]], np.float32).view(np.uint8)
    verts = np.concatenate([pos, raw], axis=1)

    def scene(dev):
        _no_cull(dev)
        decl = _decl(dev, [(0, 0, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_POSITIONT, 0),
                           (0, 16, decltype, 0, D3DDECLUSAGE_COLOR, 0)])
        dev.SetVertexDeclaration(decl)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, verts, verts.shape[1])
        dev.SetVertexDeclaration(None)
        decl.Release()
    d3d9_compare(scene, **SIZE)


# Position encodings for transformed vertices (identity matrices after a world scale).
_POSITION_TYPES = {
    "FLOAT2": (D3DDECLTYPE_FLOAT2, np.array([[-0.9, -0.8], [0.95, 0.1], [-0.2, 0.9]], np.float32), 1.0),
    "FLOAT3": (D3DDECLTYPE_FLOAT3, np.array([[-0.9, -0.8, 0.3], [0.95, 0.1, 0.6], [-0.2, 0.9, 0.1]], np.float32), 1.0),
    "FLOAT4": (D3DDECLTYPE_FLOAT4, np.array([[-0.9, -0.8, 0.3, 7], [0.95, 0.1, 0.6, 0], [-0.2, 0.9, 0.1, -2]],
                                            np.float32), 1.0),
    "SHORT2": (D3DDECLTYPE_SHORT2, np.array([[-90, -80], [95, 10], [-20, 90]], np.int16), 0.01),
    "SHORT4": (D3DDECLTYPE_SHORT4, np.array([[-90, -80, 30, 1], [95, 10, 60, 1], [-20, 90, 10, 1]], np.int16), 0.01),
    "SHORT4N": (D3DDECLTYPE_SHORT4N, np.array([[-30000, -26000, 9000, 32767], [31000, 3000, 20000, 32767],
                                               [-6000, 29000, 3000, 32767]], np.int16), 1.0),
    "UBYTE4": (D3DDECLTYPE_UBYTE4, np.array([[5, 10, 30, 1], [190, 100, 60, 1], [80, 195, 10, 1]], np.uint8), 0.01),
    "DEC3N": (D3DDECLTYPE_DEC3N, np.array([(0x400 - 460) | (0x400 - 410) << 10 | 150 << 20,
                                           480 | 50 << 10 | 300 << 20,
                                           (0x400 - 100) | 460 << 10 | 50 << 20], np.uint32), 1.0),
    "FLOAT16_4": (D3DDECLTYPE_FLOAT16_4, _half([[-0.9, -0.8, 0.3, 1], [0.95, 0.1, 0.6, 1],
                                                [-0.2, 0.9, 0.1, 1]]).reshape(3, 4), 1.0),
}


@pytest.mark.parametrize("name", list(_POSITION_TYPES))
def test_decl_position_type(d3d9_compare, name):
    decltype, data, scale = _POSITION_TYPES[name]
    raw = np.ascontiguousarray(data).view(np.uint8).reshape(3, -1)
    colours = np.array(_rainbow(3), np.uint32).view(np.uint8).reshape(3, 4)
    verts = np.ascontiguousarray(np.concatenate([raw, colours], axis=1))
    offset = raw.shape[1]
    world = np.diag([scale, scale, scale, 1.0]).astype(np.float32)
    if name == "UBYTE4":
        world[3, :2] = -1.0

    def scene(dev):
        _no_cull(dev)
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetTransform(D3DTS_WORLD, world)
        decl = _decl(dev, [(0, 0, decltype, 0, D3DDECLUSAGE_POSITION, 0),
                           (0, offset, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 0)])
        dev.SetVertexDeclaration(decl)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, verts, verts.shape[1])
        dev.SetVertexDeclaration(None)
        decl.Release()
    d3d9_compare(scene, **SIZE)


def _fvf_rows(fvf, n, seed):
    """n vertices of FVF `fvf` with transformed positions in view of identity matrices."""
    rng = np.random.default_rng(seed)
    dtype = fvf_dtype(fvf)
    out = np.zeros(n, dtype)
    for name in dtype.names:
        field = out[name]
        if name == "position":
            field[...] = rng.uniform(-1.1, 1.1, field.shape)
            if fvf & D3DFVF_POSITION_MASK == D3DFVF_XYZRHW:
                field[:, :2] = rng.uniform(-1, 33, (n, 2))
                field[:, 3] = rng.uniform(0.5, 2.0, n)
            field[:, 2] = rng.uniform(0.0, 1.0, n)
        elif name in ("diffuse", "specular"):
            field[...] = rng.integers(0, 2 ** 32, n, dtype=np.uint64).astype(np.uint32)
        elif name == "psize":
            field[...] = rng.uniform(1.0, 5.0, n)
        else:
            field[...] = rng.uniform(-1, 1, field.shape)
    return out


@pytest.mark.parametrize("fvf", [
    D3DFVF_XYZ, D3DFVF_XYZ | D3DFVF_DIFFUSE | D3DFVF_SPECULAR, D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_DIFFUSE,
    D3DFVF_XYZW | D3DFVF_DIFFUSE, D3DFVF_XYZB2 | D3DFVF_DIFFUSE, D3DFVF_XYZB4 | D3DFVF_LASTBETA_UBYTE4 | D3DFVF_DIFFUSE,
    D3DFVF_XYZ | D3DFVF_DIFFUSE | D3DFVF_TEX2 | D3DFVF_TEXCOORDSIZE3(1),
    D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR | D3DFVF_TEX1,
], ids=lambda fvf: f"fvf{fvf:05X}")
def test_fvf_codes(d3d9_compare, fvf):
    verts = _fvf_rows(fvf, 9, seed=fvf)

    def scene(dev):
        _no_cull(dev)
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_SPECULARENABLE, 1)
        draw_up(dev, D3DPT_TRIANGLELIST, verts, fvf)
    d3d9_compare(scene, **SIZE)


def test_fvf_point_size(d3d9_compare):
    fvf = D3DFVF_XYZRHW | D3DFVF_PSIZE | D3DFVF_DIFFUSE
    verts = _fvf_rows(fvf, 10, seed=7)

    def scene(dev):
        draw_up(dev, D3DPT_POINTLIST, verts, fvf)
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("divisor", [1, 2])
def test_instancing(d3d9_compare, divisor):
    """Stream 0: one triangle (INDEXEDDATA | 4 instances); stream 1: per-instance colours
    (INSTANCEDATA | divisor), added up by blending so that every instance shows."""
    geometry = np.array([[3, 2, 0.5, 1], [29, 9, 0.5, 1], [10, 30, 0.5, 1]], np.float32)
    colours = np.array([0xFF300000, 0xFF003000, 0xFF000030, 0xFF202020], np.uint32)

    def scene(dev):
        _no_cull(dev)
        dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
        dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE)
        dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE)
        decl = _decl(dev, [(0, 0, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_POSITIONT, 0),
                           (1, 0, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 0)])
        vb0, vb1 = _vb(dev, geometry), _vb(dev, colours)
        ib = _ib(dev, [0, 1, 2], D3DFMT_INDEX16)
        dev.SetVertexDeclaration(decl)
        dev.SetStreamSource(0, vb0, 0, 16)
        dev.SetStreamSource(1, vb1, 0, 4)
        dev.SetStreamSourceFreq(0, D3DSTREAMSOURCE_INDEXEDDATA | 4)
        dev.SetStreamSourceFreq(1, D3DSTREAMSOURCE_INSTANCEDATA | divisor)
        dev.SetIndices(ib)
        dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 3, 0, 1)
        dev.SetStreamSourceFreq(0, 1)
        dev.SetStreamSourceFreq(1, 1)
        dev.SetIndices(None)
        dev.SetStreamSource(0, None, 0, 0)
        dev.SetStreamSource(1, None, 0, 0)
        dev.SetVertexDeclaration(None)
        for obj in (vb0, vb1, ib, decl):
            obj.Release()
    cmp = d3d9_compare(scene, **SIZE)
    # Four instances of 0x30-ish colours add up: the interior pixel is the sum.
    expected = {1: 0xFF505050, 2: 0xFF606000}[divisor]
    assert cmp.ref.pixel(12, 12) == expected
