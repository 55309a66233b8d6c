"""REF's scalar lighting, fog and vertex blending equal HAL's vectorised ones bit for bit on
random lights, materials, states, normals, positions and matrices (contract §11)."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ffp_math_helpers import bits, light, light_vertices, snapshot

Z4 = (0.0, 0.0, 0.0, 0.0)

finite = st.floats(-4.0, 4.0, width=32)
unit = st.floats(-0.5, 1.5, width=32)
positive = st.floats(0.0, 4.0, width=32)
vec3 = st.tuples(finite, finite, finite)
rgba = st.tuples(unit, unit, unit, unit)

lights_st = st.builds(
    light, Type=st.sampled_from([1, 2, 3]), Diffuse=rgba, Specular=rgba, Ambient=rgba,
    Position=vec3, Direction=vec3, Range=st.floats(0.0, 20.0, width=32),
    Falloff=st.sampled_from([0.0, 0.5, 1.0, 2.0, 7.5]), Attenuation0=positive,
    Attenuation1=positive, Attenuation2=positive,
    Theta=st.floats(0.0, 3.1415927410125732, width=32), Phi=st.floats(0.0, 3.1415927410125732, width=32))

matrix = st.lists(st.floats(-3.0, 3.0, width=32), min_size=16, max_size=16).map(
    lambda v: np.array(v, np.float32).reshape(4, 4))


@st.composite
def lit_scenes(draw):
    lights = draw(st.lists(lights_st, min_size=0, max_size=10))
    lights = [light(**{**{f: getattr(L, f) for f in L.__dataclass_fields__}, "index": i})
              for i, L in enumerate(lights)]
    rs = {29: draw(st.integers(0, 1)), 139: draw(st.integers(0, 0xFFFFFFFF)),
          141: draw(st.integers(0, 1)), 142: draw(st.integers(0, 1)), 143: draw(st.integers(0, 1)),
          145: draw(st.integers(0, 3)), 146: draw(st.integers(0, 3)), 147: draw(st.integers(0, 3)),
          148: draw(st.integers(0, 3))}
    material = (draw(rgba), draw(rgba), draw(rgba), draw(rgba),
                draw(st.sampled_from([0.0, 1.0, 4.0, 30.0, 100.5])))
    view = draw(st.one_of(st.just(np.eye(4, dtype=np.float32)), matrix))
    n = draw(st.integers(1, 6))
    pos = np.array(draw(st.lists(vec3, min_size=n, max_size=n)), np.float32)
    nrm = np.array(draw(st.lists(vec3, min_size=n, max_size=n)), np.float32)
    dif = np.array(draw(st.lists(rgba, min_size=n, max_size=n)), np.float32)
    spe = np.array(draw(st.lists(rgba, min_size=n, max_size=n)), np.float32)
    flags = draw(st.tuples(st.booleans(), st.booleans(), st.booleans()))
    return snapshot(rs=rs, lights=lights, material=material, view=view), pos, nrm, dif, spe, flags


@settings(max_examples=100, suppress_health_check=[HealthCheck.too_slow])
@given(lit_scenes())
def test_lighting_ref_equals_hal(scene):
    snap, pos, nrm, dif, spe, (has_n, has_d, has_s) = scene
    args = (snap, pos, nrm if has_n else None, dif if has_d else None, spe if has_s else None,
            has_n, has_d, has_s)
    rd, rs_ = light_vertices("ref", *args)
    hd, hs = light_vertices("hal", *args)
    assert np.array_equal(bits(rd), bits(hd))
    assert np.array_equal(bits(rs_), bits(hs))
    assert not np.isnan(rd).any() and not np.isnan(rs_).any()


@settings(max_examples=80)
@given(st.integers(0, 3), st.integers(0, 3), st.floats(-2, 3, width=32), st.floats(-2, 3, width=32),
       st.floats(0, 2, width=32), st.booleans(), st.booleans(),
       st.lists(st.tuples(finite, finite, finite), min_size=1, max_size=8),
       st.lists(st.tuples(unit, unit, unit, unit), min_size=1, max_size=8),
       st.floats(-0.5, 1.5, width=32), st.booleans())
def test_fog_ref_equals_hal(vmode, tmode, start, end, density, range_fog, pretransformed,
                            eyes, colours, f_extra, perspective):
    from pyd3d9.hal.fog import fog_setup as hal_fog
    from pyd3d9.ref.fog import fog_setup as ref_fog
    projection = np.eye(4, dtype=np.float32)
    if perspective:
        projection[2, 3], projection[3, 3] = 1, 0
    snap = snapshot(rs={28: 1, 140: vmode, 35: tmode, 36: float(start), 37: float(end),
                        38: float(density), 48: int(range_fog), 34: 0x00336699},
                    projection=projection)
    r, h = ref_fog(snap, pretransformed), hal_fog(snap, pretransformed)
    assert r.kind == h.kind and r.table_uses_w == h.table_uses_w
    eye = np.array(eyes, np.float32)
    clip_z = eye[:, 2] * np.float32(0.5) + np.float32(0.25)
    rv = np.array([r.vertex_factor(e, z) for e, z in zip(eye, clip_z)], np.float32)
    assert np.array_equal(bits(rv), bits(h.vertex_factors(eye, clip_z)))
    depth = np.abs(eye[:, 2])
    rt = np.array([r.table_factor(d) for d in depth], np.float32)
    assert np.array_equal(bits(rt), bits(h.table_factors(depth)))
    cols = np.array(colours, np.float32)
    fs = np.resize(np.append(rv, np.float32(f_extra)), cols.shape[0]).astype(np.float32)
    fs = np.clip(fs, 0, 1)
    ra = np.array([r.apply(c, f) for c, f in zip(cols, fs)], np.float32)
    assert np.array_equal(bits(ra), bits(h.apply(cols, fs)))


@settings(max_examples=100, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from([0, 1, 2, 3, 255, 256]), st.booleans(), st.floats(-1, 2, width=32),
       st.lists(matrix, min_size=4, max_size=4), matrix, st.integers(1, 6), st.data())
def test_vertex_blend_ref_equals_hal(mode, indexed, tween, worlds, view, n, data):
    from pyd3d9.hal.vertex_blend import blend_indices as hal_idx, vertex_blend_setup as hal_vb
    from pyd3d9.ref.vertex_blend import blend_indices as ref_idx, vertex_blend_setup as ref_vb
    palette = {0: worlds[0], 1: worlds[1], 2: worlds[2], 3: worlds[3], 7: worlds[1] * 2,
               200: worlds[2] + worlds[3]}
    snap = snapshot(rs={151: mode, 167: int(indexed), 170: float(tween)}, world=palette, view=view)
    pos = np.array(data.draw(st.lists(vec3, min_size=n, max_size=n)), np.float32)
    nrm = np.array(data.draw(st.lists(vec3, min_size=n, max_size=n)), np.float32)
    pos1 = np.array(data.draw(st.lists(vec3, min_size=n, max_size=n)), np.float32)
    nrm1 = np.array(data.draw(st.lists(vec3, min_size=n, max_size=n)), np.float32)
    w = np.array(data.draw(st.lists(st.tuples(unit, unit, unit, unit), min_size=n, max_size=n)),
                 np.float32)
    raw = np.array(data.draw(st.lists(st.tuples(*[st.sampled_from([0, 1, 2, 3, 7, 200])] * 4),
                                      min_size=n, max_size=n)), np.float32)
    as_colour = data.draw(st.booleans())
    values = raw / np.float32(255) if as_colour else raw
    hi = hal_idx(values, as_colour)
    ri = np.array([ref_idx(v, as_colour) for v in values])
    assert np.array_equal(hi, ri) and np.array_equal(hi, raw.astype(int))
    r, h = ref_vb(snap), hal_vb(snap)
    he, hn = h(pos, nrm, w, hi, pos1, nrm1)
    for i in range(n):
        re_, rn = r(pos[i], nrm[i], w[i], ri[i], pos1[i], nrm1[i])
        assert np.array_equal(bits(np.array(re_, np.float32)), bits(he[i]))
        assert np.array_equal(bits(np.array(rn, np.float32)), bits(hn[i]))


wild = st.floats(width=32, allow_nan=True, allow_infinity=True)
wild3 = st.tuples(wild, wild, wild)
wild_lights = st.builds(
    light, Type=st.sampled_from([1, 2, 3]), Diffuse=st.tuples(wild, wild, wild, wild),
    Specular=st.tuples(wild, wild, wild, wild), Ambient=st.tuples(wild, wild, wild, wild),
    Position=wild3, Direction=wild3, Range=wild, Falloff=wild, Attenuation0=wild,
    Attenuation1=wild, Attenuation2=wild, Theta=wild, Phi=wild)


@settings(max_examples=80, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(wild_lights, max_size=4), st.lists(wild3, min_size=1, max_size=4),
       st.lists(wild3, min_size=1, max_size=4), st.tuples(wild, wild, wild, wild), wild,
       st.integers(0, 1), st.integers(0, 1))
def test_lighting_ref_equals_hal_on_non_finite_and_huge_inputs(lights, pos, nrm, colour, power,
                                                               local, normalize):
    n = min(len(pos), len(nrm))
    snap = snapshot(rs={29: 1, 142: local, 143: normalize}, lights=lights,
                    material=(colour, colour, colour, colour, power))
    args = (snap, np.array(pos[:n], np.float32), np.array(nrm[:n], np.float32),
            np.tile(np.float32(colour), (n, 1)), np.tile(np.float32(colour), (n, 1)),
            True, True, True)
    rd, rs_ = light_vertices("ref", *args)
    hd, hs = light_vertices("hal", *args)
    assert np.array_equal(bits(rd), bits(hd)) and np.array_equal(bits(rs_), bits(hs))
    assert not np.isnan(rd).any() and not np.isnan(rs_).any()


def test_composed_vertex_path_ref_equals_hal():
    """The intended wiring, blend → camera position → lighting → vertex fog, on a random
    mesh: REF one vertex at a time equals HAL's columns bit for bit."""
    from pyd3d9.hal import fog as hfog, lighting as hlit, vertex_blend as hvb
    from pyd3d9.ref import fog as rfog, lighting as rlit, vertex_blend as rvb
    rng = np.random.default_rng(11)
    n = 40
    worlds = {0: np.diag([1.5, 1.0, 0.5, 1.0]).astype(np.float32),
              1: rng.uniform(-1, 1, (4, 4)).astype(np.float32)}
    worlds[1][:, 3] = (0, 0, 0, 1)
    view = np.eye(4, dtype=np.float32)
    view[3, 2] = 6
    proj = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1.01, 1], [0, 0, -0.1, 0]], np.float32)
    lights = [light(1, Diffuse=(1, 0.5, 0.25, 1), Specular=(1, 1, 1, 1), Ambient=(0.1, 0.1, 0.1, 0),
                    Position=(1, 2, -3), Range=50, Attenuation0=0.5, Attenuation1=0.1, index=0),
              light(2, Diffuse=(0.25, 0.5, 1, 1), Specular=(0.5, 0.5, 0.5, 1), Position=(0, 0, -8),
                    Direction=(0, 0, 1), Range=50, Attenuation0=1, Falloff=2, Theta=0.4,
                    Phi=0.9, index=3)]
    snap = snapshot(rs={151: 1, 29: 1, 143: 1, 28: 1, 140: 3, 36: 2.0, 37: 9.0},
                    lights=lights, material=((1, 1, 1, 1), (1, 1, 1, 1), (1, 1, 1, 1), Z4, 12.0),
                    world=worlds, view=view, projection=proj)
    pos = rng.uniform(-2, 2, (n, 3)).astype(np.float32)
    nrm = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
    w = rng.uniform(0, 1, (n, 1)).astype(np.float32)
    dif = rng.uniform(0, 1, (n, 4)).astype(np.float32)

    hb = hvb.vertex_blend_setup(snap)
    eye, en = hb(pos, nrm, w)
    v = hvb.camera_position(eye)
    clip_z = (((eye[:, 0] * proj[0, 2] + eye[:, 1] * proj[1, 2]) + eye[:, 2] * proj[2, 2])
              + eye[:, 3] * proj[3, 2])
    hd, hs = hlit.lighting_setup(snap, True, True, False)(v, en, dif, None)
    hf = hfog.fog_setup(snap, False).vertex_factors(v, clip_z)

    rb = rvb.vertex_blend_setup(snap)
    rl = rlit.lighting_setup(snap, True, True, False)
    rf = rfog.fog_setup(snap, False)
    for i in range(n):
        e, en_i = rb(pos[i], nrm[i], w[i])
        vi = rvb.camera_position(e)
        cz = ((e[0] * proj[0, 2] + e[1] * proj[1, 2]) + e[2] * proj[2, 2]) + e[3] * proj[3, 2]
        d, s = rl(vi, en_i, dif[i], None)
        assert bits(np.array(d, np.float32)).tolist() == bits(hd[i]).tolist()
        assert bits(np.array(s, np.float32)).tolist() == bits(hs[i]).tolist()
        assert bits(rf.vertex_factor(vi, cz)).tolist() == bits(hf[i]).tolist()
    assert 0 < hd[:, 0].max() and 0 < hs[:, 0].max()     # the scene is actually lit
