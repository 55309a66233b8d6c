"""The benchmark's named scenes (DESIGN §5), built in code with fixed seeds.

Each scene is built once for a target size (pure numpy: the geometry does not depend on the
device) and then *prepared* on each device: vertex and index buffers created and filled
through `Lock`, as an application would, so that the timed part of a frame is only Clear,
BeginScene, the state and draw calls, and EndScene.

- `sphere`: a 20 000-triangle Gouraud sphere (100 slices × 101 stacks, indexed, 16-bit),
  transformed by world/view/projection, back faces culled, depth-tested; its colours are
  lighting baked into the vertices (the devices have no fixed-function lighting).
- `soup100k`: 100 000 small pre-transformed triangles (about 3 px across at 640×480,
  scaled with the target) at random places, depths and colours, depth-tested, no culling.
- `blend8`: eight full-screen quads, each alpha-blended (SRCALPHA, INVSRCALPHA) over the
  last, with per-corner colours and alphas: 8 shaded layers per pixel.
- `depth50`: 50 opaque quads covering 60–100 % of each side, at random depths, drawn in
  random order with ZFUNC LESS: a depth-complex scene where most fragments are hidden.
- `draws2k`: 2000 `DrawIndexedPrimitive` calls of one 12-triangle cube (vertex + index
  buffer, XYZ|DIFFUSE, LIGHTING FALSE), each after its own `SetTransform(D3DTS_WORLD, …)`:
  the cost of a draw call itself (validation, state snapshot, stage setup), which is what
  tutorials and meshes made of many small draws pay. HAL queues the 2000 draws and runs
  them as one pass at EndScene (contract "Deferred draws (HAL)").
- `lit3`: `sphere`'s 20 000 triangles with XYZ|NORMAL vertices lit by the fixed-function
  pipeline (contract §11): a directional, a point and a spot light, specular on (Power 24),
  and linear vertex fog: the cost of per-vertex lighting and fog.
- `trilinear`: one full-screen pre-transformed quad textured with a 256×256 A8R8G8B8 picture
  and its full mip chain, MIN/MAG/MIPFILTER LINEAR, WRAP, uv 0..6 × 0..4.5 across the target:
  about 2.4 texels per pixel on each axis, so every pixel blends two levels (8 texels).
- `aniso16`: the same texture on a floor receding from the camera (XYZ|TEX1 through
  world/view/projection), MINFILTER ANISOTROPIC with MAXANISOTROPY 16, MAG and MIP LINEAR: the
  cost of anisotropic filtering where the footprint is long and thin.
- `phong_ps`: a quad filling the target, drawn by a vs_2_0 (world·view·projection in c0-c3,
  the normal and the vector to the eye passed on in t0, t1) and a ps_2_0 per-pixel Phong
  (Blinn half-vector; normal, view and half vectors renormalised per pixel, ambient +
  diffuse·N·L + specular·pow(N·H, 32), one directional light), both in assembly: the cost of
  a pixel shader on every pixel. Its corner normals lean outwards, so the highlight and the
  shading vary over the target.

`draws` is how many Draw* calls a frame makes, so that the table can give the time per draw;
`lit_vertices` is how many vertices a frame lights (0 when LIGHTING is off), for the
vertices-lit-per-second figure.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..constants import (D3DBLEND_INVSRCALPHA, D3DBLEND_SRCALPHA, D3DCMP_LESS, D3DCULL_CCW,
                         D3DCULL_NONE, D3DFMT_INDEX16, D3DFOG_LINEAR, D3DFOG_NONE, D3DFVF_DIFFUSE,
                         D3DFVF_NORMAL, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DLIGHT_DIRECTIONAL,
                         D3DLIGHT_POINT, D3DLIGHT_SPOT, D3DPOOL_MANAGED, D3DPT_TRIANGLELIST,
                         D3DRS_ALPHABLENDENABLE, D3DRS_AMBIENT, D3DRS_CULLMODE, D3DRS_DESTBLEND,
                         D3DRS_FOGCOLOR, D3DRS_FOGENABLE, D3DRS_FOGEND, D3DRS_FOGSTART,
                         D3DRS_FOGTABLEMODE, D3DRS_FOGVERTEXMODE, D3DRS_LIGHTING,
                         D3DRS_SPECULARENABLE, D3DRS_SRCBLEND, D3DRS_ZENABLE, D3DRS_ZFUNC,
                         D3DTS_PROJECTION, D3DTS_VIEW, D3DTS_WORLD, D3DUSAGE_WRITEONLY,
                         D3DZB_FALSE, D3DZB_TRUE, D3DFMT_A8R8G8B8, D3DFVF_TEX1, D3DPT_TRIANGLESTRIP,
                         D3DSAMP_ADDRESSU, D3DSAMP_ADDRESSV, D3DSAMP_MAGFILTER, D3DSAMP_MAXANISOTROPY,
                         D3DSAMP_MINFILTER, D3DSAMP_MIPFILTER, D3DTA_TEXTURE, D3DTADDRESS_WRAP,
                         D3DTEXF_ANISOTROPIC, D3DTEXF_LINEAR, D3DTOP_SELECTARG1, D3DTSS_ALPHAARG1,
                         D3DTSS_ALPHAOP, D3DTSS_COLORARG1, D3DTSS_COLOROP)
from ..structs import D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVECTOR
from ..testing.matrices import identity, look_at_lh, perspective_fov_lh
from ..testing.vertices import fvf_dtype, write_indices, write_vertices

XYZRHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE
XYZ_NORMAL = D3DFVF_XYZ | D3DFVF_NORMAL
XYZRHW_TEX1 = D3DFVF_XYZRHW | D3DFVF_TEX1
XYZ_TEX1 = D3DFVF_XYZ | D3DFVF_TEX1


@dataclass
class Prepared:
    """A scene made ready on one device: `draw(device)` renders a frame's content."""

    draw: Callable
    resources: list = field(default_factory=list)

    def release(self) -> None:
        for resource in self.resources:
            resource.Release()
        self.resources.clear()


def _d3dcolor(rgba: np.ndarray) -> np.ndarray:
    """uint32 0xAARRGGBB of float RGBA rows in [0, 1]."""
    c = np.clip(np.round(np.asarray(rgba, dtype=np.float64) * 255.0), 0, 255).astype(np.uint32)
    return (c[:, 3] << 24) | (c[:, 0] << 16) | (c[:, 1] << 8) | c[:, 2]


def _vertex_buffer(device, verts: np.ndarray, fvf: int):
    vb = device.CreateVertexBuffer(verts.nbytes, D3DUSAGE_WRITEONLY, fvf, D3DPOOL_MANAGED, None)
    write_vertices(vb, verts)
    return vb


def _index_buffer(device, indices: np.ndarray):
    data = np.ascontiguousarray(indices, dtype=np.uint16)
    ib = device.CreateIndexBuffer(data.nbytes, D3DUSAGE_WRITEONLY, D3DFMT_INDEX16, D3DPOOL_MANAGED, None)
    write_indices(ib, data)
    return ib


def _screen_vertices(xy: np.ndarray, z: np.ndarray, colours: np.ndarray) -> np.ndarray:
    verts = np.zeros(len(xy), dtype=fvf_dtype(XYZRHW_DIFFUSE))
    verts["position"][:, :2] = xy
    verts["position"][:, 2] = z
    verts["position"][:, 3] = 1.0
    verts["diffuse"] = colours
    return verts


class BenchScene(ABC):
    """A named scene for a `width` × `height` target; `triangles` is what a frame submits."""

    name = ""
    description = ""
    triangles = 0
    draws = 1
    lit_vertices = 0

    def __init__(self, width: int, height: int):
        self.width, self.height = width, height

    @abstractmethod
    def prepare(self, device) -> Prepared:
        """Create and fill this scene's buffers on `device`."""


class Sphere(BenchScene):
    name = "sphere"
    description = "20k-triangle Gouraud sphere, indexed, culled, depth-tested"
    slices, stacks = 100, 101

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        slices, stacks = self.slices, self.stacks
        theta = np.pi * np.arange(1, stacks) / stacks            # the rings between the poles
        phi = 2 * np.pi * np.arange(slices) / slices
        st, ct = np.sin(theta)[:, None], np.cos(theta)[:, None]
        ring = np.stack([st * np.cos(phi), np.broadcast_to(ct, (stacks - 1, slices)),
                         st * np.sin(phi)], axis=-1).reshape(-1, 3)
        normals = np.concatenate([[[0.0, 1.0, 0.0]], ring, [[0.0, -1.0, 0.0]]])
        top, bottom = 0, len(normals) - 1

        def at(r, s):
            return 1 + r * slices + (s % slices)

        tris = []
        for s in range(slices):
            tris.append((top, at(0, s), at(0, s + 1)))
            tris.append((bottom, at(stacks - 2, s + 1), at(stacks - 2, s)))
            for r in range(stacks - 2):
                tris.append((at(r, s), at(r + 1, s), at(r + 1, s + 1)))
                tris.append((at(r, s), at(r + 1, s + 1), at(r, s + 1)))
        tris = np.array(tris, dtype=np.int64)
        # Clockwise seen from outside is a front face under the default CULL_CCW: orient
        # every triangle so that (b − a) × (c − a) points outwards.
        a, b, c = (normals[tris[:, i]] for i in range(3))
        inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), a + b + c) < 0
        tris[inward, 1], tris[inward, 2] = tris[inward, 2].copy(), tris[inward, 1].copy()
        self.indices = tris.reshape(-1)
        self.triangles = len(tris)

        light = np.array([-1.0, 1.0, -1.0]) / math.sqrt(3.0)
        shade = 0.15 + 0.85 * np.clip(normals @ light, 0.0, None)
        base = np.stack([0.55 + 0.45 * normals[:, 0], 0.55 + 0.45 * normals[:, 1],
                         0.55 - 0.45 * normals[:, 2], np.ones(len(normals))], axis=-1)
        base[:, :3] *= shade[:, None]
        self.vertices = np.zeros(len(normals), dtype=fvf_dtype(XYZ_DIFFUSE))
        self.vertices["position"] = normals
        self.vertices["diffuse"] = _d3dcolor(base)
        self.view = look_at_lh((0.0, 0.0, -3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
        self.projection = perspective_fov_lh(math.pi / 4, width / height, 1.0, 10.0)

    def prepare(self, device) -> Prepared:
        vb = _vertex_buffer(device, self.vertices, XYZ_DIFFUSE)
        ib = _index_buffer(device, self.indices)
        nverts, ntris = len(self.vertices), self.triangles

        def draw(dev):
            dev.SetRenderState(D3DRS_LIGHTING, 0)
            dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_CCW)
            dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
            dev.SetTransform(D3DTS_WORLD, identity())
            dev.SetTransform(D3DTS_VIEW, self.view)
            dev.SetTransform(D3DTS_PROJECTION, self.projection)
            dev.SetFVF(XYZ_DIFFUSE)
            dev.SetStreamSource(0, vb, 0, self.vertices.dtype.itemsize)
            dev.SetIndices(ib)
            dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, nverts, 0, ntris)
        return Prepared(draw, [vb, ib])


class _ScreenScene(BenchScene):
    """A scene of pre-transformed XYZRHW|DIFFUSE triangles drawn as one triangle list."""

    @abstractmethod
    def _states(self, dev) -> None:
        """Set the render states the scene draws with."""

    def prepare(self, device) -> Prepared:
        vb = _vertex_buffer(device, self.vertices, XYZRHW_DIFFUSE)
        stride, ntris = self.vertices.dtype.itemsize, self.triangles

        def draw(dev):
            self._states(dev)
            dev.SetFVF(XYZRHW_DIFFUSE)
            dev.SetStreamSource(0, vb, 0, stride)
            dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, ntris)
        return Prepared(draw, [vb])


def _quads(x0, y0, x1, y1, z, corner_colours) -> np.ndarray:
    """Two triangles per rectangle (clockwise), as XYZRHW|DIFFUSE vertices; corner colours
    are (n, 4) uint32 D3DCOLORs for the corners (x0,y0), (x1,y0), (x0,y1), (x1,y1)."""
    corners = np.stack([np.stack([x0, y0], -1), np.stack([x1, y0], -1),
                        np.stack([x0, y1], -1), np.stack([x1, y1], -1)], axis=1)   # (n, 4, 2)
    order = np.array([0, 1, 2, 2, 1, 3])
    xy = corners[:, order].reshape(-1, 2)
    colours = corner_colours[:, order].reshape(-1)
    return _screen_vertices(xy, np.repeat(z, 6), colours)


class Soup100k(_ScreenScene):
    name = "soup100k"
    description = "100k small random pre-transformed triangles, depth-tested, no culling"
    triangles = 100_000
    seed = 20261213

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        rng = np.random.default_rng(self.seed)
        n = self.triangles
        half = 3.0 * width / 640.0
        centres = rng.uniform((0.0, 0.0), (width, height), size=(n, 1, 2))
        xy = (centres + rng.uniform(-half, half, size=(n, 3, 2))).reshape(-1, 2)
        z = np.repeat(rng.uniform(0.0, 1.0, size=n), 3)
        colours = _d3dcolor(np.concatenate([rng.uniform(0.0, 1.0, size=(3 * n, 3)),
                                            np.ones((3 * n, 1))], axis=1))
        self.vertices = _screen_vertices(xy, z, colours)

    def _states(self, dev) -> None:
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)


class Blend8(_ScreenScene):
    name = "blend8"
    description = "full-screen quad, 8 alpha-blended layers"
    layers = 8
    triangles = 2 * layers

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        k = np.arange(self.layers, dtype=np.float64)
        corner = np.arange(4, dtype=np.float64)
        rgba = np.stack([0.5 + 0.5 * np.cos(k[:, None] * 0.9 + corner * 1.7),
                         0.5 + 0.5 * np.sin(k[:, None] * 1.3 + corner * 0.8),
                         0.5 + 0.5 * np.cos(k[:, None] * 0.4 - corner * 2.1),
                         0.25 + 0.05 * k[:, None] + 0.05 * corner], axis=-1)
        colours = _d3dcolor(rgba.reshape(-1, 4)).reshape(self.layers, 4)
        full = np.full(self.layers, -0.5)
        self.vertices = _quads(full, full, np.full(self.layers, width - 0.5),
                               np.full(self.layers, height - 0.5), np.full(self.layers, 0.5), colours)

    def _states(self, dev) -> None:
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
        dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
        dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPHA)
        dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_INVSRCALPHA)


class Depth50(_ScreenScene):
    name = "depth50"
    description = "50 overlapping opaque quads at random depths, ZFUNC LESS"
    quads = 50
    triangles = 2 * quads
    seed = 50

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        rng = np.random.default_rng(self.seed)
        n = self.quads
        w = rng.uniform(0.6, 1.0, n) * width
        h = rng.uniform(0.6, 1.0, n) * height
        x0 = rng.uniform(0.0, 1.0, n) * (width - w) - 0.5
        y0 = rng.uniform(0.0, 1.0, n) * (height - h) - 0.5
        rgba = np.concatenate([rng.uniform(0.1, 1.0, (n * 4, 3)), np.ones((n * 4, 1))], axis=1)
        self.vertices = _quads(x0, y0, x0 + w, y0 + h, rng.uniform(0.05, 0.95, n),
                               _d3dcolor(rgba).reshape(n, 4))

    def _states(self, dev) -> None:
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)


class Draws2k(BenchScene):
    name = "draws2k"
    description = "2000 DrawIndexedPrimitive calls of a 12-triangle cube, one world matrix each"
    draws = 2000
    triangles = 12 * draws
    columns, rows = 50, 40
    seed = 2000

    #: The cube's corners (x, y, z in {-1, 1}) and its faces as clockwise (front) triangles
    #: seen from outside, two per face.
    corners = np.array([[x, y, z] for z in (-1.0, 1.0) for y in (-1.0, 1.0) for x in (-1.0, 1.0)])
    faces = ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5))

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        tris = []
        for a, b, c, d in self.faces:
            for tri in ((a, b, c), (a, c, d)):
                p, q, r = (self.corners[i] for i in tri)
                # orient each triangle clockwise from outside (a front face under CULL_CCW)
                if np.dot(np.cross(q - p, r - p), p + q + r) < 0:
                    tri = (tri[0], tri[2], tri[1])
                tris.append(tri)
        self.indices = np.array(tris, dtype=np.int64).reshape(-1)
        rgba = np.concatenate([0.25 + 0.375 * (self.corners + 1.0), np.ones((8, 1))], axis=1)
        self.vertices = np.zeros(8, dtype=fvf_dtype(XYZ_DIFFUSE))
        self.vertices["position"] = self.corners
        self.vertices["diffuse"] = _d3dcolor(rgba)
        # A 50 × 40 grid of small cubes filling the view, each turned its own way.
        rng = np.random.default_rng(self.seed)
        aspect = width / height
        self.worlds = []
        for n in range(self.draws):
            col, row = n % self.columns, n // self.columns
            x = (2.0 * (col + 0.5) / self.columns - 1.0) * aspect * 0.82
            y = (1.0 - 2.0 * (row + 0.5) / self.rows) * 0.82
            a, b = rng.uniform(0.0, 2.0 * math.pi, 2)
            ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
            rot_y = np.array([[ca, 0, -sa], [0, 1, 0], [sa, 0, ca]])
            rot_x = np.array([[1, 0, 0], [0, cb, sb], [0, -sb, cb]])
            m = np.eye(4)
            m[:3, :3] = 0.012 * (rot_y @ rot_x)
            m[3, :3] = (x, y, 1.0)
            self.worlds.append(m.astype(np.float32))
        self.view = identity()
        self.projection = perspective_fov_lh(math.pi / 2, aspect, 0.5, 2.0)

    def prepare(self, device) -> Prepared:
        vb = _vertex_buffer(device, self.vertices, XYZ_DIFFUSE)
        ib = _index_buffer(device, self.indices)
        stride, worlds = self.vertices.dtype.itemsize, self.worlds

        def draw(dev):
            dev.SetRenderState(D3DRS_LIGHTING, 0)
            dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_CCW)
            dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
            dev.SetTransform(D3DTS_VIEW, self.view)
            dev.SetTransform(D3DTS_PROJECTION, self.projection)
            dev.SetFVF(XYZ_DIFFUSE)
            dev.SetStreamSource(0, vb, 0, stride)
            dev.SetIndices(ib)
            for world in worlds:
                dev.SetTransform(D3DTS_WORLD, world)
                dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 8, 0, 12)
        return Prepared(draw, [vb, ib])


def _colour(r: float, g: float, b: float, a: float = 1.0) -> D3DCOLORVALUE:
    return D3DCOLORVALUE(r, g, b, a)


class Lit3(Sphere):
    name = "lit3"
    description = "20k-triangle sphere, FFP-lit: directional + point + spot, specular, linear vertex fog"

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        positions = self.vertices["position"]
        self.vertices = np.zeros(len(positions), dtype=fvf_dtype(XYZ_NORMAL))
        self.vertices["position"] = positions
        self.vertices["normal"] = positions                      # a unit sphere's normals
        self.lit_vertices = len(positions)
        self.material = D3DMATERIAL9(Diffuse=_colour(0.8, 0.75, 0.7), Ambient=_colour(0.8, 0.75, 0.7),
                                     Specular=_colour(1.0, 1.0, 1.0), Emissive=_colour(0.02, 0.02, 0.05),
                                     Power=24.0)
        self.lights = [
            D3DLIGHT9(Type=D3DLIGHT_DIRECTIONAL, Diffuse=_colour(0.6, 0.6, 0.55),
                      Specular=_colour(0.5, 0.5, 0.5), Direction=D3DVECTOR(0.6, -0.5, 1.0)),
            D3DLIGHT9(Type=D3DLIGHT_POINT, Diffuse=_colour(0.9, 0.4, 0.2), Specular=_colour(0.8, 0.4, 0.2),
                      Ambient=_colour(0.05, 0.02, 0.0), Position=D3DVECTOR(-1.6, -0.4, -1.4),
                      Range=5.0, Attenuation0=0.2, Attenuation2=0.4),
            D3DLIGHT9(Type=D3DLIGHT_SPOT, Diffuse=_colour(0.3, 0.6, 1.0), Specular=_colour(0.3, 0.6, 1.0),
                      Position=D3DVECTOR(1.0, 2.0, -2.5), Direction=D3DVECTOR(-0.35, -0.75, 1.0),
                      Range=10.0, Attenuation0=1.0, Theta=0.35, Phi=0.7, Falloff=2.0),
        ]

    def prepare(self, device) -> Prepared:
        vb = _vertex_buffer(device, self.vertices, XYZ_NORMAL)
        ib = _index_buffer(device, self.indices)
        nverts, ntris = len(self.vertices), self.triangles

        def draw(dev):
            dev.SetRenderState(D3DRS_LIGHTING, 1)
            dev.SetRenderState(D3DRS_SPECULARENABLE, 1)
            dev.SetRenderState(D3DRS_AMBIENT, 0xFF181818)
            dev.SetRenderState(D3DRS_FOGENABLE, 1)
            dev.SetRenderState(D3DRS_FOGCOLOR, 0xFF203040)
            dev.SetRenderState(D3DRS_FOGTABLEMODE, D3DFOG_NONE)
            dev.SetRenderState(D3DRS_FOGVERTEXMODE, D3DFOG_LINEAR)
            dev.SetRenderState(D3DRS_FOGSTART, 2.2)          # eye z: the sphere spans 2 to 4
            dev.SetRenderState(D3DRS_FOGEND, 3.6)
            dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_CCW)
            dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
            dev.SetMaterial(self.material)
            for index, light in enumerate(self.lights):
                dev.SetLight(index, light)
                dev.LightEnable(index, 1)
            dev.SetTransform(D3DTS_WORLD, identity())
            dev.SetTransform(D3DTS_VIEW, self.view)
            dev.SetTransform(D3DTS_PROJECTION, self.projection)
            dev.SetFVF(XYZ_NORMAL)
            dev.SetStreamSource(0, vb, 0, self.vertices.dtype.itemsize)
            dev.SetIndices(ib)
            dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, nverts, 0, ntris)
        return Prepared(draw, [vb, ib])


def _mip_pictures(size: int, seed: int) -> list:
    """A seeded (size, size, 4) B, G, R, A picture — soft colour blobs under a fine grid —
    and its box-filtered chain down to 1×1 (each level the rounded mean of 2×2 of the one
    above), level 0 first."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:size, 0:size] / size
    rgb = np.zeros((size, size, 3))
    for _ in range(12):
        cx, cy, r = rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0.05, 0.25)
        d2 = np.minimum(abs(x - cx), 1 - abs(x - cx)) ** 2 + np.minimum(abs(y - cy), 1 - abs(y - cy)) ** 2
        rgb += rng.uniform(0.2, 1.0, 3) * np.exp(-d2 / (r * r))[..., None]
    rgb = np.clip(rgb, 0, 1)
    grid = (np.arange(size) % 16 < 1)
    rgb[grid[:, None] | grid[None, :]] *= 0.3
    level = np.round(np.concatenate([rgb[..., ::-1], np.ones((size, size, 1))], axis=-1) * 255).astype(np.uint8)
    levels = [level]
    while level.shape[0] > 1:
        quads = level.astype(np.uint32).reshape(level.shape[0] // 2, 2, level.shape[1] // 2, 2, 4)
        level = ((quads.sum(axis=(1, 3)) + 2) // 4).astype(np.uint8)
        levels.append(level)
    return levels


def _mip_texture(device, levels: list):
    """A MANAGED A8R8G8B8 texture holding `levels`, filled through LockRect as an
    application would."""
    size = levels[0].shape[0]
    texture = device.CreateTexture(size, size, len(levels), 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for n, picture in enumerate(levels):
        locked = texture.LockRect(n, None, 0)
        h, w, _ = picture.shape
        locked.pBits[:h, :4 * w] = picture.reshape(h, 4 * w)
        texture.UnlockRect(n)
    return texture


def _texture_states(dev, minfilter: int, anisotropy: int = 1) -> None:
    """Stage 0 shows the texture (colour and alpha); sampler 0 filters with `minfilter`,
    MAGFILTER and MIPFILTER LINEAR, WRAP on both axes."""
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
    dev.SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE)
    dev.SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1)
    dev.SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TEXTURE)
    dev.SetSamplerState(0, D3DSAMP_MINFILTER, minfilter)
    dev.SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR)
    dev.SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_LINEAR)
    dev.SetSamplerState(0, D3DSAMP_MAXANISOTROPY, anisotropy)
    dev.SetSamplerState(0, D3DSAMP_ADDRESSU, D3DTADDRESS_WRAP)
    dev.SetSamplerState(0, D3DSAMP_ADDRESSV, D3DTADDRESS_WRAP)


class Trilinear(BenchScene):
    name = "trilinear"
    description = "full-screen quad, 256x256 RGBA mip-mapped texture, trilinear, WRAP, uv 0..6 x 0..4.5"
    triangles = 2
    size, seed, repeats = 256, 256, (6.0, 4.5)

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        self.levels = _mip_pictures(self.size, self.seed)
        # Pixel centres are at integer coordinates: the quad's edges at -0.5 and W - 0.5.
        ru, rv = self.repeats
        corners = [(-0.5, -0.5, 0.0, 0.0), (width - 0.5, -0.5, ru, 0.0),
                   (-0.5, height - 0.5, 0.0, rv), (width - 0.5, height - 0.5, ru, rv)]
        self.vertices = np.zeros(4, dtype=fvf_dtype(XYZRHW_TEX1))
        for n, (x, y, u, v) in enumerate(corners):
            self.vertices[n] = ((x, y, 0.5, 1.0), (u, v))

    def prepare(self, device) -> Prepared:
        texture = _mip_texture(device, self.levels)
        vb = _vertex_buffer(device, self.vertices, XYZRHW_TEX1)

        def draw(dev):
            _texture_states(dev, D3DTEXF_LINEAR)
            dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
            dev.SetTexture(0, texture)
            dev.SetFVF(XYZRHW_TEX1)
            dev.SetStreamSource(0, vb, 0, self.vertices.dtype.itemsize)
            dev.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)
            dev.SetTexture(0, None)
        return Prepared(draw, [vb, texture])


class Aniso16(Trilinear):
    name = "aniso16"
    description = "receding textured floor, ANISOTROPIC 16x min filter, LINEAR mag and mip"
    floor_x, floor_z, tile = (-30.0, 30.0), (0.3, 120.0), 2.0

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        (x0, x1), (z0, z1) = self.floor_x, self.floor_z
        self.vertices = np.zeros(4, dtype=fvf_dtype(XYZ_TEX1))
        for n, (x, z) in enumerate([(x0, z0), (x0, z1), (x1, z0), (x1, z1)]):
            self.vertices[n] = ((x, -1.0, z), (x / self.tile, z / self.tile))
        self.view = look_at_lh((0.0, 0.0, 0.0), (0.0, -0.35, 1.0), (0.0, 1.0, 0.0))
        self.projection = perspective_fov_lh(math.pi / 3, width / height, 0.1, 200.0)

    def prepare(self, device) -> Prepared:
        texture = _mip_texture(device, self.levels)
        vb = _vertex_buffer(device, self.vertices, XYZ_TEX1)

        def draw(dev):
            _texture_states(dev, D3DTEXF_ANISOTROPIC, 16)
            dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
            dev.SetTransform(D3DTS_WORLD, identity())
            dev.SetTransform(D3DTS_VIEW, self.view)
            dev.SetTransform(D3DTS_PROJECTION, self.projection)
            dev.SetTexture(0, texture)
            dev.SetFVF(XYZ_TEX1)
            dev.SetStreamSource(0, vb, 0, self.vertices.dtype.itemsize)
            dev.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)
            dev.SetTexture(0, None)
        return Prepared(draw, [vb, texture])


# The phong_ps programs as D3DXAssembleShader turns PHONG_VS / PHONG_PS into tokens (pyd3d9
# does not import d3dx; tests/testing/test_bench_smoke.py assembles the sources and checks
# these words against them).
PHONG_VS = """
vs_2_0
dcl_position v0
dcl_normal v1
m4x4 oPos, v0, c0           // c0-c3: transposed world*view*projection
mov oT0.xyz, v1             // the normal (world = identity)
sub oT1.xyz, c4, v0         // the vector to the eye (c4: the eye position)
"""

PHONG_PS = """
ps_2_0
def c5, 0, 0, 0, 0
dcl t0.xyz
dcl t1.xyz
nrm r0.xyz, t0              // N
nrm r1.xyz, t1              // V
add r2.xyz, r1, c0
nrm r3.xyz, r2              // H = normalize(L + V); c0: the direction to the light
dp3 r4.x, r0, c0
max r4.x, r4.x, c5.x        // N.L, clamped at 0
dp3 r4.y, r0, r3
max r4.y, r4.y, c5.x        // N.H, clamped at 0
pow r4.z, r4.y, c2.w        // the highlight: (N.H)^power, c2.w the power
mad r5, c1, r4.x, c3        // ambient (c3) + diffuse colour (c1) * N.L
mad r5, c2, r4.z, r5        // + specular colour (c2) * highlight
mov r5.w, c1.w
mov oC0, r5
"""


PHONG_VS_TOKENS = (
    0xFFFE0200, 0x0200001F, 0x80000000, 0x900F0000, 0x0200001F, 0x80000003,
    0x900F0001, 0x03000014, 0xC00F0000, 0x90E40000, 0xA0E40000, 0x02000001,
    0xE0070000, 0x90E40001, 0x03000003, 0xE0070001, 0xA0E40004, 0x90E40000,
    0x0000FFFF,
)

PHONG_PS_TOKENS = (
    0xFFFF0200, 0x05000051, 0xA00F0005, 0x00000000, 0x00000000, 0x00000000,
    0x00000000, 0x0200001F, 0x80000000, 0xB0070000, 0x0200001F, 0x80000000,
    0xB0070001, 0x02000024, 0x80070000, 0xB0E40000, 0x02000024, 0x80070001,
    0xB0E40001, 0x03000002, 0x80070002, 0x80E40001, 0xA0E40000, 0x02000024,
    0x80070003, 0x80E40002, 0x03000008, 0x80010004, 0x80E40000, 0xA0E40000,
    0x0300000B, 0x80010004, 0x80000004, 0xA0000005, 0x03000008, 0x80020004,
    0x80E40000, 0x80E40003, 0x0300000B, 0x80020004, 0x80550004, 0xA0000005,
    0x03000020, 0x80040004, 0x80550004, 0xA0FF0002, 0x04000004, 0x800F0005,
    0xA0E40001, 0x80000004, 0xA0E40003, 0x04000004, 0x800F0005, 0xA0E40002,
    0x80AA0004, 0x80E40005, 0x02000001, 0x80080005, 0xA0FF0001, 0x02000001,
    0x800F0800, 0x80E40005, 0x0000FFFF,
)

class PhongPs(BenchScene):
    name = "phong_ps"
    description = "target-filling quad, vs_2_0 + ps_2_0 per-pixel Blinn-Phong (asm), one light"
    triangles = 2
    eye = (0.0, 0.0, -3.0)
    light = (-0.4, 0.5, -0.77)          # towards the light, normalised in __init__
    diffuse, specular, ambient, power = (0.8, 0.45, 0.2, 1.0), (1.0, 1.0, 0.9, 0.0), \
        (0.08, 0.06, 0.12, 0.0), 32.0

    def __init__(self, width: int, height: int):
        super().__init__(width, height)
        aspect = width / height
        half = (1.25 * aspect, 1.25)        # beyond the target's edges at z = 0
        self.vertices = np.zeros(4, dtype=fvf_dtype(XYZ_NORMAL))
        for n, (sx, sy) in enumerate([(-1, 1), (1, 1), (-1, -1), (1, -1)]):
            normal = np.array([0.6 * sx, 0.6 * sy, -1.0])
            self.vertices[n] = ((sx * half[0], sy * half[1], 0.0), normal / np.linalg.norm(normal))
        view = look_at_lh(self.eye, (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
        projection = perspective_fov_lh(math.pi / 4, aspect, 0.5, 10.0)
        self.wvp_t = np.ascontiguousarray((view.astype(np.float64) @ projection).T, np.float32)
        light = np.array(self.light)
        self.light_dir = tuple(float(c) for c in light / np.linalg.norm(light)) + (0.0,)

    def prepare(self, device) -> Prepared:
        vb = _vertex_buffer(device, self.vertices, XYZ_NORMAL)
        vs = device.CreateVertexShader(np.array(PHONG_VS_TOKENS, "<u4").tobytes())
        ps = device.CreatePixelShader(np.array(PHONG_PS_TOKENS, "<u4").tobytes())
        specular = self.specular[:3] + (self.power,)

        def draw(dev):
            dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
            dev.SetVertexShader(vs)
            dev.SetPixelShader(ps)
            dev.SetVertexShaderConstantF(0, self.wvp_t.ravel(), 4)
            dev.SetVertexShaderConstantF(4, list(self.eye) + [1.0], 1)
            dev.SetPixelShaderConstantF(0, [self.light_dir, self.diffuse, specular, self.ambient], 4)
            dev.SetFVF(XYZ_NORMAL)
            dev.SetStreamSource(0, vb, 0, self.vertices.dtype.itemsize)
            try:
                dev.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)
            finally:
                dev.SetVertexShader(None)
                dev.SetPixelShader(None)
        return Prepared(draw, [vb, vs, ps])


SCENES = {cls.name: cls for cls in (Sphere, Soup100k, Blend8, Depth50, Draws2k, Lit3, Trilinear,
                                    Aniso16, PhongPs)}
