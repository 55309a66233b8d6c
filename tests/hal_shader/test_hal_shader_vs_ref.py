"""HAL's translated shaders against REF's interpreter, bit for bit, instruction by instruction
and construct by construct, on inputs full of NaN, infinities, signed zeros and denormals."""

from __future__ import annotations

import numpy as np
import pytest

from hs_helpers import PS_HEAD, VS_HEAD, ArraySampler, diff_quads, diff_vertices, program, \
    values
from pyd3d9.hal.shader_translate import translate
from pyd3d9.shader import ShaderConstants

N, Q = 48, 12


def vs_inputs(seed, count=N):
    rng = np.random.RandomState(seed)
    return {(1, k): values(rng, (count, 4)) for k in range(4)}


def ps_inputs(seed, quads=Q):
    rng = np.random.RandomState(seed)
    return {(1, k): values(rng, (quads, 4, 4)) for k in range(4)}


def constants(seed, ints=None, bools=None):
    rng = np.random.RandomState(seed)
    f = [tuple(values(rng, 4, 0.1)) for _ in range(32)]
    return ShaderConstants(f=f, i=ints or (), b=bools or ())


VS_OPS = [
    "add o1, v0, v1", "sub o1, v0, -v1_abs", "mul o1, v0.yzwx, v1", "mad o1, v0, v1, v2",
    "min o1, v0, v1", "max o1, v0, v1.x", "slt o1, v0, v1", "sge o1, v0, v1",
    "sgn o1, v0", "abs o1, v0", "frc o1, v0", "lrp o1, v0, v1, v2", "dp3 o1, v0, v1",
    "dp4 o1, v0, v1", "rcp o1, v0.x", "rsq o1, v0.y", "exp o1, v0.z", "expp o1, v0.w",
    "log o1, v0.x", "logp o1, v0.y", "pow o1, v0.x, v1.y", "crs o1.xyz, v0, v1",
    "nrm o1, v0", "sincos o1.xy, v0.x", "sincos o1.x, v0.y", "sincos o1.y, v0.z",
    "lit o1, v0", "dst o1, v0, v1", "m4x4 o1, v0, c0", "m4x3 o1.xyz, v0, c4",
    "m3x4 o1, v0, c8", "m3x3 o1.xyz, v0, c1", "m3x2 o1.xy, v0, c2", "mov_sat o1, v0",
    "mul_sat o1, v0, c3", "mov o1.xz, v0\nmov o1.yw, v1.wzyx",
    "mova a0, v0\nmov o1, c[a0.x + 3]\nmov o2, c[a0.y + 1]\nadd o3, c[a0.z], c[a0.w + 30]",
    "mova a0.x, v0.x\nm4x4 o1, v1, c[a0.x + 4]",
]


@pytest.mark.parametrize("body", VS_OPS)
def test_vertex_instruction_matches_ref(body):
    out = diff_vertices(VS_HEAD + body, vs_inputs(hash(body) % 1000), constants(7))
    assert (6, 1) in out


PS_OPS = [
    "cmp oC0, v0, v1, v2", "dp2add oC0, v0, v1, v2.x", "dsx oC0, v0", "dsy oC0, v0.yxwz",
    "mul r0, v0, v1\ndsx r1, r0\ndsy r2, r1\nadd oC0, r1, r2",
    "texld r0, v0, s0\nmov oC0, r0", "texld r0, v0, s3\nmov oC0, r0", "texldp r0, v0, s1\nmov oC0, r0",
    "texldb r0, v0, s2\nmov oC0, r0", "texldl r0, v0, s1\nmov oC0, r0", "texldd r0, v0, s0, v1, v2\nmov oC0, r0",
    "texld r0, v0, s1\nmov oC0, r0.wzyx", "mov oC0, v0\nmov oDepth, v1.x",
    "mov oC0, v0\nmov oC1, v1\nmov oC3, v2", "texkill v0\nmov oC0, v1",
    "mov r0, v0\ntexkill r0.xy\nmov oC0, v1",
    "mov oC0.xyz, v0\nmov oC0.w, vFace",
]
PS_DECLS = "dcl_2d s0\ndcl_2d s1\ndcl_cube s2\ndcl_volume s3\ndcl vFace\n"


@pytest.mark.parametrize("body", PS_OPS)
def test_pixel_instruction_matches_ref(body):
    inputs = ps_inputs(hash(body) % 1000)
    inputs[(17, 1)] = np.where(np.arange(Q * 4).reshape(Q, 4, 1) % 3 == 0, -1.0,
                               1.0).repeat(4, 2).astype(np.float32)
    out, _ = diff_quads(PS_HEAD + PS_DECLS + body, inputs, constants(3))
    assert (8, 0) in out


def test_texld_derivatives_are_the_quad_differences():
    p = program(PS_HEAD + "dcl_2d s0\ntexld r0, v0, s0\nmov oC0, r0")
    coords = np.zeros((1, 4, 4), np.float32)
    coords[0, :, 0] = (1, 3, 2, 9)       # x: ddx = 3 - 1
    coords[0, :, 1] = (1, 1, 6, 9)       # y: ddy = 6 - 1
    sampler = ArraySampler()
    out, _ = translate(p).run_quads({(1, 0): coords}, ShaderConstants(), 1, sampler)
    assert out[(8, 0)][0, :, 0].tolist() == [3.0, 5.0, 4.0, 11.0]      # x + ddx
    assert out[(8, 0)][0, :, 1].tolist() == [-4.0, -4.0, 1.0, 4.0]     # y - ddy
    assert sampler.calls == [(0, 4)]


FLOW = [
    # uniform bool if / else, nesting with a per-lane comparison
    "if b0\nmov r0, v0\nelse\nmov r0, v1\nendif\nmov o1, r0",
    "if_lt v0.x, v1.x\nif_ge v0.y, c0.x\nmov r0, v2\nelse\nmov r0, -v2\nendif\nelse\n"
    "mov r0, v3\nendif\nmov o1, r0",
    "mov r0, c1\nif_ne v0.z, v0.z\nmov r0, c2\nendif\nmov o1, r0",      # NaN test
    # rep and loop with aL, nested loops, loop counts from i#
    "mov r0, c0\nrep i0\nadd r0, r0, v0\nendrep\nmov o1, r0",
    "mov r0, c0\nloop aL, i1\nadd r0, r0, c[aL]\nloop aL, i2\nmad r0, r0, c[aL + 1], v1\n"
    "endloop\nadd r0, r0, c[aL + 2]\nendloop\nmov o1, r0",
    # breaks: unconditional inside a divergent if, break_cmp, breakp
    "mov r0, c0\nrep i0\nadd r0, r0, v0\nif_gt r0.x, v1.x\nbreak\nendif\nmul r0, r0, c1\n"
    "endrep\nmov o1, r0",
    "mov r0, c0\nloop aL, i1\nbreak_ge r0.y, v1.y\nadd r0, r0, c[aL]\nendloop\nmov o1, r0",
    "mov r0, c0\nrep i0\nsetp_lt p0, r0, v1\nbreakp !p0.z\nadd r0, r0, v0_abs\nendrep\n"
    "mov o1, r0",
    "mov r0, c0\nrep i0\nif_lt r0.x, v1.x\nadd r0, r0, c1\nelse\nbreak\nendif\n"
    "add r0.y, r0.y, c2.x\nendrep\nmov o1, r0",
    # predication and setp
    "setp_gt p0, v0, v1\n(p0) mov r0, v2\n(!p0.wzyx) add r0, r0, c1\nmov o1, r0",
    "setp_le p0.xy, v0, c0\nif p0.x\nmov o1, v1\nelse\nmov o1, v2\nendif\nif !p0.y\n"
    "mov o2, v3\nendif",
    # calls: call, callnz on b# and on the predicate, nested calls past the depth limit
    "call l0\nmov o1, r0\nret\nlabel l0\nmov r0, v0\nadd r0, r0, v1\nret",
    "mov r0, c0\ncallnz l1, b1\ncallnz l1, b0\nmov o1, r0\nret\nlabel l1\nadd r0, r0, v0\nret",
    "setp_gt p0, v0, v1\nmov r0, c0\ncallnz l2, p0.x\ncallnz l2, !p0.y\nmov o1, r0\nret\n"
    "label l2\nadd r0, r0, c1\nret",
    "mov r0, c0\ncall l0\nmov o1, r0\nret\nlabel l0\nadd r0, r0, c1\ncall l0\nret",
    "mov r0, c0\nrep i0\ncall l3\nendrep\nmov o1, r0\nret\nlabel l3\nadd r0, r0, v0\n"
    "if_gt r0.x, v1.x\nmul r0, r0, c1\nendif\nret",
    # vs_3_0 relative inputs and outputs by aL and by a0
    "defi i3, 3, 1, 1, 0\nloop aL, i3\nmov o[aL], v[aL]\nendloop",
    "mova a0.x, v0.x\nmov o1, v[a0.x]\nmov o[a0.x], v1",
]


@pytest.mark.parametrize("body", FLOW)
@pytest.mark.parametrize("seed", [1, 2])
def test_flow_matches_ref(body, seed):
    rng = np.random.RandomState(seed)
    ints = [(int(rng.randint(0, 6)), int(rng.randint(-2, 6)), int(rng.randint(-2, 3)), 0)
            for _ in range(4)]
    bools = [bool(rng.randint(2)) for _ in range(4)]
    inputs = vs_inputs(seed)
    if "a0" in body:
        inputs[(1, 0)] = rng.randint(-2, 14, (N, 4)).astype(np.float32)
    out = diff_vertices(VS_HEAD + body, inputs, constants(seed, ints, bools))
    assert out


PS_FLOW = [
    "mov r0, v0\nif_lt v0.x, v1.x\ndsx r1, r0\nelse\ndsy r1, r0\nendif\nmov oC0, r1",
    "mov r0, c0\nrep i0\nadd r0, r0, v0\nbreak_gt r0.x, v1.x\nendrep\ndsx oC0, r0",
    "mov r0, v0\nif_gt v0.y, c0.x\ntexld r0, v1, s0\nendif\nmov oC0, r0",
    "mov r0, c0\nloop aL, i1\nadd r0, r0, v[aL]\nendloop\nmov oC0, r0",
    "setp_lt p0, v0, c0\n(p0) texkill v1\nmov oC0, v2",
    "if_lt v0.x, c0.x\ntexkill v1\nendif\nmov oC0, v2",
    "mov r0, v0\ncallnz l1, p0.x\nmov oC0, r0\nret\nlabel l1\ntexld r0, v1, s0\nret",
]


@pytest.mark.parametrize("body", PS_FLOW)
@pytest.mark.parametrize("seed", [1, 2])
def test_pixel_flow_matches_ref(body, seed):
    rng = np.random.RandomState(seed)
    ints = [(int(rng.randint(0, 5)), int(rng.randint(0, 4)), 1, 0) for _ in range(4)]
    head = PS_HEAD + "dcl_2d s0\n"
    if "p0.x" in body and "setp" not in body:
        body = "setp_gt p0, v0, v3\n" + body
    out, _ = diff_quads(head + body, ps_inputs(seed), constants(seed, ints))
    assert (8, 0) in out


def test_texkill_of_a_whole_quad_and_of_single_pixels():
    p = program(PS_HEAD + "texkill v0\nmov oC0, v1")
    v0 = np.ones((3, 4, 4), np.float32)
    v0[0, :, 2] = -1                       # quad 0: all four pixels
    v0[1, 2, 0] = -0.0                     # -0 does not kill
    v0[1, 3, 3] = np.nan                   # NaN does not kill
    v0[2, 1, 1] = -1e-45                   # a negative denormal kills
    _, killed = diff_quads(p, {(1, 0): v0, (1, 1): np.zeros((3, 4, 4), np.float32)})
    assert killed.tolist() == [[True] * 4, [False] * 4, [False, True, False, False]]


@pytest.mark.parametrize("count,passes", [(255, 255), (256, 255), (1000, 255), (0, 0),
                                          (-3, 0)])
def test_loop_counts_at_the_limits(count, passes):
    body = "def c0, 1, 0, 0, 0\nmov r0, c1\nrep i0\nadd r0, r0, c0\nendrep\nmov o1, r0"
    c = ShaderConstants(f=[(0, 0, 0, 0), (0, 0, 0, 0)], i=[(count, 0, 0, 0)])
    out = diff_vertices(VS_HEAD + body, vs_inputs(0, 4), c)
    assert (out[(6, 1)][:, 0] == passes).all()


def test_relative_addressing_out_of_range_reads_zero_on_both_devices():
    body = "mova a0, v0\nmov o1, c[a0.x + 2]\nmov o2, c[a0.y]\nmov o3, c[a0.z + 255]"
    inputs = vs_inputs(5, 8)
    inputs[(1, 0)] = np.array([[253, -1, 0, 0], [254, 0, 1, 0], [-3, 255, -256, 0],
                               [np.nan, np.inf, -np.inf, 0], [2.5, -0.5, -1.5, 0],
                               [3e9, -3e9, 0.49, 0], [1, 2, 3, 4], [0, 0, 0, 0]], np.float32)
    f = [(k, k, k, k) for k in range(256)]
    out = diff_vertices(VS_HEAD + body, inputs, ShaderConstants(f=f))
    assert out[(6, 1)][:, 0].tolist() == [255, 0, 0, 0, 5, 0, 3, 2]
    assert out[(6, 2)][:, 0].tolist() == [0, 0, 255, 0, 0, 0, 2, 0]


def test_shader_output_subset_skips_dead_code_and_samples():
    p = program(PS_HEAD + "dcl_2d s0\ndcl_2d s1\ntexld r0, v0, s0\ntexld r1, v1, s1\n"
                "mov oC0, r0\nmov oC1, r1")
    sampler = ArraySampler()
    fn = translate(p, outputs=[(8, 0)])
    out, _ = fn.run_quads(ps_inputs(1, 2), ShaderConstants(), 2, sampler)
    assert sorted(out) == [(8, 0)] and sampler.calls == [(0, 8)]
    assert "SAMPLE, 1," not in fn.source


def test_translation_is_cached_by_program_bytes_and_outputs():
    text = VS_HEAD + "mov o1, v0\nmov o2, v1"
    a, b = program(text), program(text)
    assert a is not b and translate(a) is translate(b)
    assert translate(a, [(6, 1)]) is not translate(a)
    assert translate(a, [(6, 1)]).outputs == ((6, 1),)


def test_planar_arrays_give_the_lane_major_results():
    p = program(PS_HEAD + "dcl_2d s0\ntexld r0, v0, s0\nmul r1, r0, v1\ntexkill v2\n"
                "mov oC0, r1\nmov oDepth, r0.y")
    inputs = ps_inputs(4)
    fn = translate(p)
    out, killed = fn.run_quads(inputs, constants(4), Q, ArraySampler())
    planar = {k: np.ascontiguousarray(np.moveaxis(v, -1, 0)) for k, v in inputs.items()}
    out_p, killed_p = fn.run_quads(planar, constants(4), Q, ArraySampler(), planar=True)
    assert (killed == killed_p).all() and killed.any() and not killed.all()
    for key in out:
        assert (np.moveaxis(out_p[key], 0, -1).view(np.uint32) == out[key].view(np.uint32)).all()
    vs = translate(program(VS_HEAD + "mov o1, v0\nrsq o2, v1.x"))
    v = vs_inputs(2)
    lane = vs.run_vertices(v, constants(1), N)
    plane = vs.run_vertices({k: np.ascontiguousarray(a.T) for k, a in v.items()}, constants(1),
                            N, planar=True)
    assert all((plane[k].T.view(np.uint32) == lane[k].view(np.uint32)).all() for k in lane)
