"""Random whole-pipeline scenes for the REF-vs-HAL differential tests
(test_diff_random_states.py): hypothesis draws the *shape* of a scene (primitive types, draw
paths, vertex layout, render-target and depth formats, every fixed-function state the two
devices implement), and a numpy seed drawn with it fills in the vertex data, so that each
example is a real picture rather than one shrunk towards emptiness.

`scene_params()` is the strategy; `build(params)` turns one example into
(scene function, render_on keyword arguments). Both devices get the same function, so
everything random is decided before either device runs.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from pyd3d9.constants import *
from pyd3d9.structs import D3DVIEWPORT9, D3DVERTEXELEMENT9, RECT
from pyd3d9.testing import fvf_dtype
from pyd3d9.testing.matrices import perspective_fov_lh

RT_FORMATS = [D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8, D3DFMT_R5G6B5, D3DFMT_X1R5G5B5, D3DFMT_A1R5G5B5,
              D3DFMT_A4R4G4B4, D3DFMT_A2R10G10B10, D3DFMT_A16B16G16R16, D3DFMT_R16F, D3DFMT_G16R16F,
              D3DFMT_A16B16G16R16F, D3DFMT_R32F, D3DFMT_G32R32F, D3DFMT_A32B32G32R32F]
DEPTH_FORMATS = [None, D3DFMT_D16, D3DFMT_D24S8, D3DFMT_D24X8, D3DFMT_D24FS8, D3DFMT_D32,
                 D3DFMT_D32F_LOCKABLE, D3DFMT_D15S1, D3DFMT_D24X4S4]
PRIMITIVES = [D3DPT_POINTLIST, D3DPT_LINELIST, D3DPT_LINESTRIP, D3DPT_TRIANGLELIST,
              D3DPT_TRIANGLESTRIP, D3DPT_TRIANGLEFAN]
DRAW_PATHS = ["up", "indexed_up", "vb", "indexed_vb"]
LAYOUTS = ["fvf", "fvf_psize", "fvf_specular", "decl_float4"]

# Enum states, now and then with a value outside the enum (contract §9: CMPFUNC acts as ALWAYS,
# a stencil op as KEEP, a blend op as ADD, a blend factor as its state's default).
CMP = st.sampled_from([*range(1, 9)] * 3 + [0, 9])
STENCIL_OP = st.sampled_from([*range(1, 9)] * 3 + [0, 9])
BLEND = st.sampled_from([*range(1, 16)] * 2 + [0, 16, 18])
BLEND_OP = st.sampled_from([*range(1, 6)] * 4 + [0, 6])
BYTE = st.integers(0, 255)
# Small depth biases (as D3D applications use them), zero often so the no-bias path runs too.
BIAS = st.sampled_from([0.0, 0.0, 1e-6, -1e-6, 1e-4, -2e-3, 0.01, -0.05])
SLOPE = st.sampled_from([0.0, 0.0, 0.5, -0.5, 1.0, -2.0, 0.01])


def _rs(**kwargs):
    return st.fixed_dictionaries(kwargs)


depth_states = _rs(
    zenable=st.sampled_from([D3DZB_FALSE, D3DZB_TRUE, D3DZB_TRUE, D3DZB_USEW]),
    zfunc=st.sampled_from([1, 2, 3, 4, 5, 6, 7, 8, 4, 4, 8, 2]),
    zwrite=st.booleans(), bias=BIAS, slope=SLOPE)

stencil_states = _rs(
    enable=st.sampled_from([False, False, True]), func=CMP, ref=st.integers(0, 0x1FF), mask=BYTE, write_mask=BYTE,
    fail=STENCIL_OP, zfail=STENCIL_OP, pass_=STENCIL_OP, two_sided=st.booleans(),
    ccw_func=CMP, ccw_fail=STENCIL_OP, ccw_zfail=STENCIL_OP, ccw_pass=STENCIL_OP)

output_states = _rs(
    alpha_test=st.sampled_from([False, False, True]), alpha_func=CMP, alpha_ref=st.integers(0, 0x1FF),
    blend=st.booleans(), src=BLEND, dest=BLEND, op=BLEND_OP,
    blend_factor=st.integers(0, 2 ** 32 - 1),
    separate=st.booleans(), src_alpha=BLEND, dest_alpha=BLEND, op_alpha=BLEND_OP,
    write_mask=st.sampled_from([0xF, 0xF, 0xF, 0xF, 0x0, 0x1, 0x2, 0x4, 0x8, 0x7, 0x9, 0x6, 0xE]),
    srgb=st.booleans(),
    scissor=st.one_of(st.none(), st.none(), st.tuples(st.integers(-4, 20), st.integers(-4, 20),
                                           st.integers(0, 40), st.integers(0, 40))))

raster_states = _rs(
    cull=st.sampled_from([D3DCULL_NONE, D3DCULL_CW, D3DCULL_CCW]),
    fill=st.sampled_from([D3DFILL_SOLID, D3DFILL_SOLID, D3DFILL_WIREFRAME, D3DFILL_POINT]),
    shade=st.sampled_from([D3DSHADE_FLAT, D3DSHADE_GOURAUD]),
    last_pixel=st.booleans(), specular_enable=st.booleans(),
    point_size=st.sampled_from([0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.75, 8.0]),
    point_min=st.sampled_from([0.0, 0.0, 1.0, 2.5]),
    point_max=st.sampled_from([64.0, 64.0, 1.0, 3.0, 6.5, 16.0]),
    point_scale=st.booleans(),
    point_abc=st.tuples(*[st.sampled_from([0.0, 0.0, 0.25, 1.0, 2.0])] * 3))

transform_params = _rs(
    perspective=st.booleans(),
    fov=st.sampled_from([0.6, 1.0, 1.5, 2.5]),
    near=st.sampled_from([1e-3, 0.01, 0.1, 0.5, 1.0]),
    far_ratio=st.sampled_from([2.0, 10.0, 1e3, 1e6]),
    world_seed=st.integers(0, 2 ** 32 - 1),
    clipping=st.sampled_from([True, True, True, False]),
    clip_planes=st.one_of(st.just(0), st.integers(1, 63)),
    viewport=st.one_of(st.none(), st.none(), st.tuples(
        st.integers(0, 12), st.integers(0, 12), st.integers(1, 40), st.integers(1, 40),
        st.sampled_from([0.0, 0.0, 0.25, 0.5, 1.0]), st.sampled_from([1.0, 1.0, 0.75, 0.5, 0.0, 0.2]))))


def draw_params(primitives):
    """One draw call: its primitive type, draw path (UP, indexed UP, vertex buffer, indexed
    vertex buffer) and its offsets, and optional state changes before it."""
    return st.fixed_dictionaries({
        "primitive": primitives,
        "path": st.sampled_from(DRAW_PATHS),
        "index32": st.booleans(),
        "base_vertex": st.integers(0, 7),
        "start_index": st.integers(0, 5),
        "start_vertex": st.integers(0, 5),
        "count": st.integers(1, 14),
        "zfunc": st.one_of(st.none(), CMP),           # a state change before this draw
        "blend_src": st.one_of(st.none(), BLEND),
        "reuse": st.booleans(),           # redraw the previous draw's positions (coplanar)
    })


def scene_params(primitives=st.sampled_from(PRIMITIVES), transformed=st.booleans(),
                 layouts=st.sampled_from(LAYOUTS), rt_formats=st.sampled_from(RT_FORMATS),
                 depth_formats=st.sampled_from(DEPTH_FORMATS)):
    """The strategy: a dict describing one scene; arguments narrow one aspect of it."""
    return st.fixed_dictionaries({
        "seed": st.integers(0, 2 ** 32 - 1),
        "size": st.tuples(st.sampled_from([16, 20, 24, 32]), st.sampled_from([16, 23, 32])),
        "rt": rt_formats, "depth": depth_formats,
        "clear": st.integers(0, 2 ** 32 - 1), "clear_z": st.sampled_from([1.0, 0.5, 0.0, 0.75]),
        "clear_stencil": BYTE,
        # a depth surface smaller than the target (shrunk by these many pixels), bound in the scene
        "small_depth": st.one_of(st.none(), st.none(), st.none(), st.tuples(st.integers(1, 9), st.integers(1, 9))),
        "transformed": transformed, "layout": layouts,
        "spread": st.sampled_from([0.6, 1.0, 1.6, 4.0, 3000.0]),       # 3000: past the guard band
        "nan_colours": st.booleans(),
        # pretransformed positions on a grid (ties of the top-left, line and point rules,
        # zero-area triangles), and a few extreme values (huge, inf, NaN, rhw <= 0)
        "grid": st.sampled_from([None, None, 1.0, 0.5, 0.25]),
        "extreme": st.sampled_from([False, False, False, True]),
        "draws": st.lists(draw_params(primitives), min_size=1, max_size=3),
        "depth_states": depth_states, "stencil": stencil_states, "output": output_states,
        "raster": raster_states, "transform": transform_params,
    })


# -- building the scene --------------------------------------------------------------------------

def _layout(params):
    """(fvf or None, declaration elements or None, numpy dtype) of the vertices."""
    position = D3DFVF_XYZ if params["transformed"] else D3DFVF_XYZRHW
    layout = params["layout"]
    if layout == "decl_float4":
        npos = 3 if params["transformed"] else 4
        usage = D3DDECLUSAGE_POSITION if params["transformed"] else D3DDECLUSAGE_POSITIONT
        dtype = np.dtype([("position", "<f4", (npos,)), ("psize", "<f4"), ("diffuse", "<f4", (4,))])
        elements = [(0, 0, D3DDECLTYPE_FLOAT3 if npos == 3 else D3DDECLTYPE_FLOAT4, 0, usage, 0),
                    (0, 4 * npos, D3DDECLTYPE_FLOAT1, 0, D3DDECLUSAGE_PSIZE, 0),
                    (0, 4 * npos + 4, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_COLOR, 0)]
        return None, elements, dtype
    fvf = position | D3DFVF_DIFFUSE
    if layout == "fvf_psize":
        fvf |= D3DFVF_PSIZE
    if layout == "fvf_specular":
        fvf |= D3DFVF_SPECULAR
    return fvf, None, fvf_dtype(fvf)


def _random_rotation(rng):
    q = rng.normal(size=4)
    a, b, c, d = q / np.linalg.norm(q)
    return np.array([[a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
                     [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
                     [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d]])


def _affine(rng):
    m = np.eye(4)
    m[:3, :3] = _random_rotation(rng) * rng.uniform(0.5, 2.0)
    m[3, :3] = rng.uniform(-3, 3, 3)
    return m


def transforms(params):
    """(world, view, projection) float32, and view_space_to_object float64 for placing vertices."""
    t = params["transform"]
    rng = np.random.default_rng(t["world_seed"])
    world, view = _affine(rng), _affine(rng)
    if t["perspective"]:
        w, h = params["size"]
        proj = perspective_fov_lh(t["fov"], w / h, t["near"], t["near"] * t["far_ratio"]).astype(np.float64)
    else:
        proj = np.eye(4)
        # _33 = 0 makes View·Proj singular, which turns the user clip planes off (contract §3)
        proj[2, 2], proj[3, 2] = rng.choice([1.0, 0.5, 0.0]), rng.choice([0.0, 0.25])
    world32, view32, proj32 = (m.astype(np.float32) for m in (world, view, proj))
    to_object = np.linalg.inv(world32.astype(np.float64) @ view32.astype(np.float64))
    return world32, view32, proj32, to_object


def _vertex_count(primitive, count):
    per, extra = {1: (1, 0), 2: (2, 0), 3: (1, 1), 4: (3, 0), 5: (1, 2), 6: (1, 2)}[primitive]
    return count * per + extra


def _fill_vertices(params, rng, n, dtype, to_object):
    verts = np.zeros(n, dtype)
    w, h = params["size"]
    spread = params["spread"]
    if params["transformed"]:
        t = params["transform"]
        if t["perspective"]:
            near, far = t["near"], t["near"] * t["far_ratio"]
            # view-space depths from just behind the camera to past the far plane, most in between
            log_range = math.log(near * 0.5), math.log(min(far, 50.0) * 1.2)
            z = np.where(rng.random(n) < 0.85, np.exp(rng.uniform(*log_range, n)), rng.uniform(-1.0, near, n))
            # spread 1 fills the frustum's cross-section at each depth
            half = math.tan(t["fov"] / 2) * np.array([w / h, 1.0])
            xy = rng.uniform(-spread, spread, (n, 2)) * half * np.maximum(np.abs(z), near)[:, None]
        else:
            z = rng.uniform(-0.3, 1.3, n)
            xy = rng.uniform(-spread, spread, (n, 2))
        view_pos = np.c_[xy, z, np.ones(n)]
        verts["position"] = (view_pos @ to_object)[:, :3]
    else:
        centre = np.array([w, h]) / 2
        verts["position"][:, :2] = centre + rng.uniform(-1, 1, (n, 2)) * centre * spread
        # depths beyond [0, 1]: z-clipped with CLIPPING TRUE, saturated with FALSE (contract §3)
        verts["position"][:, 2] = rng.uniform(-0.2, 1.2, n)
        verts["position"][:, 3] = rng.uniform(0.125, 4.0, n)
        if params["grid"] is not None:
            g = params["grid"]
            verts["position"][:, :2] = np.round(verts["position"][:, :2] / g) * g
            verts["position"][:, 2] = np.round(verts["position"][:, 2] * 8) / 8
    if params["extreme"]:
        odd = rng.random((n, 4 if not params["transformed"] else 3)) < 0.06
        wild = rng.choice(np.array([1e7, -3e7, 1e30, np.inf, -np.inf, np.nan, 0.0, -0.5], np.float32), odd.shape)
        verts["position"][odd] = wild[odd]
    if "psize" in dtype.names:
        # over the maximum (clamped), negative and NaN (contract §9: a NaN size draws nothing)
        verts["psize"] = rng.choice([0.0, 0.5, 1.0, 2.0, 3.5, 6.0, 8.0, 100.0, -1.0, np.nan], n)
    if params["layout"] == "decl_float4":
        colours = rng.uniform(-0.5, 1.5, (n, 4)).astype(np.float32)
        if params["nan_colours"]:
            colours[rng.random((n, 4)) < 0.08] = np.nan
        verts["diffuse"] = colours
    else:
        verts["diffuse"] = rng.integers(0, 2 ** 32, n, dtype=np.uint64).astype(np.uint32)
        if "specular" in dtype.names:
            verts["specular"] = rng.integers(0, 2 ** 32, n, dtype=np.uint64).astype(np.uint32)
    return verts


def _clip_planes(params, rng, view):
    """Six world-space planes through random points of the scene, with random normals."""
    t = params["transform"]
    planes = []
    to_world = np.linalg.inv(view.astype(np.float64))
    for _ in range(6):
        z = rng.uniform(t["near"], t["near"] * 8) if t["perspective"] else rng.uniform(0, 1)
        point = np.array([*rng.uniform(-0.5, 0.5, 2) * (z if t["perspective"] else 1), z, 1.0]) @ to_world
        normal = rng.normal(size=3)
        planes.append(np.array([*normal, -float(normal @ point[:3])], np.float32))
    return planes


def _set_states(dev, params):
    ds, sn, out, ra = params["depth_states"], params["stencil"], params["output"], params["raster"]
    rs = dev.SetRenderState
    rs(D3DRS_LIGHTING, 0)
    rs(D3DRS_ZENABLE, ds["zenable"])
    rs(D3DRS_ZFUNC, ds["zfunc"])
    rs(D3DRS_ZWRITEENABLE, int(ds["zwrite"]))
    rs(D3DRS_DEPTHBIAS, ds["bias"])
    rs(D3DRS_SLOPESCALEDEPTHBIAS, ds["slope"])
    rs(D3DRS_STENCILENABLE, int(sn["enable"]))
    rs(D3DRS_STENCILFUNC, sn["func"])
    rs(D3DRS_STENCILREF, sn["ref"])
    rs(D3DRS_STENCILMASK, sn["mask"])
    rs(D3DRS_STENCILWRITEMASK, sn["write_mask"])
    rs(D3DRS_STENCILFAIL, sn["fail"])
    rs(D3DRS_STENCILZFAIL, sn["zfail"])
    rs(D3DRS_STENCILPASS, sn["pass_"])
    rs(D3DRS_TWOSIDEDSTENCILMODE, int(sn["two_sided"]))
    rs(D3DRS_CCW_STENCILFUNC, sn["ccw_func"])
    rs(D3DRS_CCW_STENCILFAIL, sn["ccw_fail"])
    rs(D3DRS_CCW_STENCILZFAIL, sn["ccw_zfail"])
    rs(D3DRS_CCW_STENCILPASS, sn["ccw_pass"])
    rs(D3DRS_ALPHATESTENABLE, int(out["alpha_test"]))
    rs(D3DRS_ALPHAFUNC, out["alpha_func"])
    rs(D3DRS_ALPHAREF, out["alpha_ref"])
    rs(D3DRS_ALPHABLENDENABLE, int(out["blend"]))
    rs(D3DRS_SRCBLEND, out["src"])
    rs(D3DRS_DESTBLEND, out["dest"])
    rs(D3DRS_BLENDOP, out["op"])
    rs(D3DRS_BLENDFACTOR, out["blend_factor"])
    rs(D3DRS_SEPARATEALPHABLENDENABLE, int(out["separate"]))
    rs(D3DRS_SRCBLENDALPHA, out["src_alpha"])
    rs(D3DRS_DESTBLENDALPHA, out["dest_alpha"])
    rs(D3DRS_BLENDOPALPHA, out["op_alpha"])
    rs(D3DRS_COLORWRITEENABLE, out["write_mask"])
    rs(D3DRS_SRGBWRITEENABLE, int(out["srgb"]))
    if out["scissor"] is not None:
        left, top, w, h = out["scissor"]
        rs(D3DRS_SCISSORTESTENABLE, 1)
        dev.SetScissorRect(RECT(left, top, left + w, top + h))
    rs(D3DRS_CULLMODE, ra["cull"])
    rs(D3DRS_FILLMODE, ra["fill"])
    rs(D3DRS_SHADEMODE, ra["shade"])
    rs(D3DRS_LASTPIXEL, int(ra["last_pixel"]))
    rs(D3DRS_SPECULARENABLE, int(ra["specular_enable"]))
    rs(D3DRS_POINTSIZE_MAX, ra["point_max"])
    # MIN > MAX is an empty clamp interval the contract leaves open (pinned separately as
    # test_found_point_size_min_above_max); the soups keep MIN ≤ MAX to look past it.
    rs(D3DRS_POINTSIZE_MIN, min(ra["point_min"], ra["point_max"]))
    rs(D3DRS_POINTSIZE, ra["point_size"])
    rs(D3DRS_POINTSCALEENABLE, int(ra["point_scale"]))
    for state, value in zip((D3DRS_POINTSCALE_A, D3DRS_POINTSCALE_B, D3DRS_POINTSCALE_C), ra["point_abc"]):
        rs(state, value)
    t = params["transform"]
    rs(D3DRS_CLIPPING, int(t["clipping"]))
    if t["viewport"] is not None:
        x, y, w, h, min_z, max_z = t["viewport"]
        dev.SetViewport(D3DVIEWPORT9(x, y, w, h, min_z, max_z))


def _vb(dev, data):
    vb = dev.CreateVertexBuffer(max(data.nbytes, 1), 0, 0, D3DPOOL_MANAGED, None)
    vb.Lock(0, 0, 0)[:data.nbytes] = data.view(np.uint8).reshape(-1)
    vb.Unlock()
    return vb


def _ib(dev, data):
    ib = dev.CreateIndexBuffer(data.nbytes, 0, D3DFMT_INDEX32 if data.dtype == np.uint32 else D3DFMT_INDEX16,
                               D3DPOOL_MANAGED, None)
    ib.Lock(0, 0, 0)[:] = data.view(np.uint8)
    ib.Unlock()
    return ib


def _plan_draws(params, rng, dtype, to_object):
    """Per draw: (draw dict, vertex array as laid out for its path, index array or None)."""
    plans, previous = [], None
    for d in params["draws"]:
        n = _vertex_count(d["primitive"], d["count"])
        verts = _fill_vertices(params, rng, n, dtype, to_object)
        if d["reuse"] and previous is not None:
            k = min(len(previous), n)
            verts["position"][:k] = previous["position"][:k]
        previous = verts.copy()
        path, indices = d["path"], None
        if path in ("indexed_up", "indexed_vb"):
            # the n vertices are shuffled into a pool (with unused ones), indices pick them back
            pool_size = n + 3
            order = rng.permutation(pool_size)[:n]
            pool = _fill_vertices(params, rng, pool_size, dtype, to_object)
            pool[order] = verts
            if path == "indexed_vb":     # BaseVertexIndex shifts the pool up in the buffer
                pool = np.concatenate([np.zeros(d["base_vertex"], dtype), pool])
            idx = order.astype(np.uint32 if d["index32"] else np.uint16)
            start = d["start_index"] if path == "indexed_vb" else 0
            indices = np.concatenate([rng.integers(0, pool_size, start).astype(idx.dtype), idx])
            verts = pool
        elif path == "vb":
            verts = np.concatenate([_fill_vertices(params, rng, d["start_vertex"], dtype, to_object), verts])
        plans.append((d, verts, indices))
    return plans


def _with_small_depth(dev, params, draw):
    """Run `draw` with a cleared depth surface smaller than the target bound instead of the
    automatic one (contract §5: the covered rect includes the depth surface's when the depth
    or stencil test is on)."""
    w, h = params["size"]
    dw, dh = params["small_depth"]
    fmt = params["depth"]
    surface = dev.CreateDepthStencilSurface(w - dw, h - dh, fmt, D3DMULTISAMPLE_NONE, 0, False, None)
    original = dev.GetDepthStencilSurface()
    try:
        dev.SetDepthStencilSurface(surface)
        stencil = fmt in (D3DFMT_D24S8, D3DFMT_D24FS8, D3DFMT_D15S1, D3DFMT_D24X4S4)
        dev.Clear(0, None, D3DCLEAR_ZBUFFER | (D3DCLEAR_STENCIL if stencil else 0), 0,
                  params["clear_z"], params["clear_stencil"])
        draw(dev)
    finally:
        dev.SetDepthStencilSurface(original)
        original.Release()
        surface.Release()


def build(params):
    """(scene, render_on kwargs) of one example of `scene_params()`."""
    rng = np.random.default_rng(params["seed"])
    fvf, elements, dtype = _layout(params)
    world, view, proj, to_object = transforms(params)
    plans = _plan_draws(params, rng, dtype, to_object)
    planes = _clip_planes(params, rng, view)
    mask = params["transform"]["clip_planes"]

    def scene(dev):
        if params["small_depth"] is not None and params["depth"] is not None:
            return _with_small_depth(dev, params, draw)
        return draw(dev)

    def draw(dev):
        _set_states(dev, params)
        if params["transformed"]:
            dev.SetTransform(D3DTS_WORLD, world)
            dev.SetTransform(D3DTS_VIEW, view)
            dev.SetTransform(D3DTS_PROJECTION, proj)
        for i, plane in enumerate(planes):
            dev.SetClipPlane(i, plane)
        dev.SetRenderState(D3DRS_CLIPPLANEENABLE, mask)
        decl = None
        if elements is not None:
            decl = dev.CreateVertexDeclaration([D3DVERTEXELEMENT9(*e) for e in elements]
                                               + [D3DVERTEXELEMENT9(0xFF, 0, D3DDECLTYPE_UNUSED, 0, 0, 0)])
            dev.SetVertexDeclaration(decl)
        else:
            dev.SetFVF(fvf)
        stride = dtype.itemsize
        for d, verts, indices in plans:
            if d["zfunc"] is not None:
                dev.SetRenderState(D3DRS_ZFUNC, d["zfunc"])
            if d["blend_src"] is not None:
                dev.SetRenderState(D3DRS_SRCBLEND, d["blend_src"])
            pt, count = d["primitive"], d["count"]
            if d["path"] == "up":
                dev.DrawPrimitiveUP(pt, count, verts, stride)
            elif d["path"] == "indexed_up":
                dev.DrawIndexedPrimitiveUP(pt, 0, len(verts), count, indices,
                                           D3DFMT_INDEX32 if indices.dtype == np.uint32 else D3DFMT_INDEX16,
                                           verts, stride)
            elif d["path"] == "vb":
                vb = _vb(dev, verts)
                try:
                    dev.SetStreamSource(0, vb, 0, stride)
                    dev.DrawPrimitive(pt, d["start_vertex"], count)
                finally:
                    dev.SetStreamSource(0, None, 0, 0)
                    vb.Release()
            else:
                vb, ib = _vb(dev, verts), _ib(dev, indices)
                try:
                    dev.SetStreamSource(0, vb, 0, stride)
                    dev.SetIndices(ib)
                    used = indices[d["start_index"]:]
                    lo, hi = int(used.min()), int(used.max())
                    dev.DrawIndexedPrimitive(pt, d["base_vertex"], lo, hi - lo + 1, d["start_index"], count)
                finally:
                    dev.SetIndices(None)
                    dev.SetStreamSource(0, None, 0, 0)
                    vb.Release()
                    ib.Release()
        if decl is not None:
            dev.SetVertexDeclaration(None)
            decl.Release()

    w, h = params["size"]
    kwargs = dict(width=w, height=h, fmt=params["rt"], depth=params["depth"], clear=params["clear"],
                  clear_z=params["clear_z"], clear_stencil=params["clear_stencil"],
                  count_samples=True)
    return scene, kwargs
