"""REF pixel shaders on a 2×2 quad: derivatives, texture instructions, texkill (contract §16)."""

from __future__ import annotations

import pytest

from rs_helpers import quad

#: v0 of the four pixels (qx,qy) (qx+1,qy) (qx,qy+1) (qx+1,qy+1): ddx (1, 3), ddy (4, -2).
V0 = [(0, 0, 0, 1), (1, 3, 0, 1), (4, -2, 0, 1), (5, 1, 0, 1)]


def lanes(values):
    return [{0: v} for v in values]


def pixel(result, lane, reg=(8, 0)):
    return tuple(float(x) for x in result.outputs[lane][reg])


class Recorder:
    """A sample callback that records its calls and returns a colour made from the call."""

    def __init__(self):
        self.calls = []

    def __call__(self, sampler, coord, ddx, ddy, bias, lod):
        self.calls.append((sampler, tuple(float(x) for x in coord),
                           None if ddx is None else tuple(float(x) for x in ddx),
                           None if ddy is None else tuple(float(x) for x in ddy),
                           float(bias), None if lod is None else float(lod)))
        return (coord[0], coord[1], float(sampler), 0.5)


def test_dsx_dsy_are_coarse_quad_differences():
    r = quad("dsx r0, v0\ndsy r1, v0\nmov oC0, r0\nmov oC1, r1", lanes(V0))
    for lane in range(4):
        assert pixel(r, lane) == (1.0, 3.0, 0.0, 0.0)
        assert pixel(r, lane, (8, 1)) == (4.0, -2.0, 0.0, 0.0)


def test_dsx_rounds_the_difference_to_float32():
    r = quad("dsx oC0, v0", lanes([(1.0, 0, 0, 0), (1 + 2.0 ** -23, 0, 0, 0),
                                    (0, 0, 0, 0), (0, 0, 0, 0)]))
    assert pixel(r, 3)[0] == 2.0 ** -23


def test_derivatives_read_inactive_pixels_as_their_registers_stand():
    # Pixel 1 skips the if: its r0 keeps the value before it, which dsx still reads.
    body = ("mov r0, v0\nif_lt v0.x, c0.x\nadd r0, r0, r0\ndsx r1, r0\nmov oC1, r1\nendif\n"
            "mov oC0, r0")
    r = quad(body, lanes(V0), f=[(0.5, 0, 0, 0)])
    assert pixel(r, 0) == (0.0, 0.0, 0.0, 2.0)                # doubled
    assert pixel(r, 1) == (1.0, 3.0, 0.0, 1.0)                # not doubled
    assert pixel(r, 0, (8, 1)) == (1.0, 3.0, 0.0, -1.0)       # (1,3,0,1) - (0,0,0,2)
    assert pixel(r, 1, (8, 1)) == (0.0, 0.0, 0.0, 0.0)        # inactive: not written


def test_texld_passes_quad_derivatives_to_the_sampler():
    rec = Recorder()
    r = quad("texld r0, v0, s3\nmov oC0, r0", lanes(V0), sample=rec, decls="dcl_2d s3\n")
    assert len(rec.calls) == 4
    assert [c[0] for c in rec.calls] == [3] * 4
    assert [c[1] for c in rec.calls] == [tuple(float(x) for x in v) for v in V0]
    assert {c[2:] for c in rec.calls} == {((1.0, 3.0, 0.0, 0.0), (4.0, -2.0, 0.0, 0.0),
                                           0.0, None)}
    assert pixel(r, 2) == (4.0, -2.0, 3.0, 0.5)


def test_texldp_projects_before_the_derivatives():
    rec = Recorder()
    v = [(2, 4, 6, 2), (3, 4, 6, 2), (2, 8, 6, 4), (0, 0, 0, 1)]
    quad("texldp r0, v0, s0\nmov oC0, r0", lanes(v), sample=rec, decls="dcl_2d s0\n")
    assert rec.calls[0][1:4] == ((1.0, 2.0, 3.0, 2.0), (0.5, 0.0, 0.0, 0.0),
                                 (-0.5, 0.0, -1.5, 2.0))


def test_texldb_passes_w_as_bias_and_texldl_w_as_lod():
    rec = Recorder()
    quad("texldb r0, v0, s1\ntexldl r1, v0, s2\nadd oC0, r0, r1", lanes(V0), sample=rec,
         decls="dcl_2d s1\ndcl_2d s2\n")
    assert rec.calls[0] == (1, (0.0, 0.0, 0.0, 1.0), (1.0, 3.0, 0.0, 0.0),
                            (4.0, -2.0, 0.0, 0.0), 1.0, None)
    assert rec.calls[4] == (2, (0.0, 0.0, 0.0, 1.0), None, None, 0.0, 1.0)


def test_texldd_passes_its_own_gradients():
    rec = Recorder()
    quad("texldd r0, v0, s0, v1, v2\nmov oC0, r0",
         [{0: v, 1: (9, 8, 7, 6), 2: (1, 2, 3, 4)} for v in V0], sample=rec,
         decls="dcl_2d s0\n")
    assert {c[2:4] for c in rec.calls} == {((9.0, 8.0, 7.0, 6.0), (1.0, 2.0, 3.0, 4.0))}


def test_vs_3_0_texldl():
    from rs_helpers import o, vs
    rec = Recorder()
    r = vs("dcl_2d s1\ntexldl o1, v0, s1", inputs={0: (0.25, 0.75, 0, 3)}, sample=rec)
    assert rec.calls == [(1, (0.25, 0.75, 0.0, 3.0), None, None, 0.0, 3.0)]
    assert o(r, 1) == (0.25, 0.75, 1.0, 0.5)


def test_texld_on_ps_2_0_texture_coordinates():
    from rs_helpers import program
    from pyd3d9.shader import ShaderConstants
    from pyd3d9.ref.shader_vm import run_quad
    rec = Recorder()
    p = program("ps_2_0\ndcl t1.xy\ndcl_2d s0\ntexld r0, t1, s0\nmov oC0, r0")
    r = run_quad(p, [{(3, 1): v} for v in V0], ShaderConstants(), rec)
    assert rec.calls[3][1:4] == ((5.0, 1.0, 0.0, 1.0), (1.0, 3.0, 0.0, 0.0),
                                 (4.0, -2.0, 0.0, 0.0))
    assert pixel(r, 3) == (5.0, 1.0, 0.0, 0.5)


def test_texkill_flags_pixels_with_a_negative_component():
    r = quad("texkill v0\nmov oC0, v0", lanes([(0, 0, 0, 0), (1, -0.0, 2, 3), (1, 2, 3, -1),
                                               (float("nan"), 0, 0, 0)]))
    assert r.killed == (False, False, True, False)
    assert pixel(r, 2) == (1.0, 2.0, 3.0, -1.0)               # execution goes on


def test_texkill_reads_only_the_masked_components():
    r = quad("mov r0, v0\ntexkill r0.xyz\nmov oC0, r0",
             lanes([(0, 0, 0, -1), (0, -1, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0)]))
    assert r.killed == (False, True, False, False)


def test_predicated_texkill():
    r = quad("setp_gt p0.x, v0.y, c0.x\n(p0.x) texkill v0", lanes([(-1, 1, 0, 0), (-1, 0, 0, 0),
                                                                   (1, 1, 0, 0), (0, 0, 0, 0)]))
    assert r.killed == (True, False, False, False)


def test_ps_3_0_dsx_of_vpos():
    from rs_helpers import program
    from pyd3d9.shader import ShaderConstants
    from pyd3d9.ref.shader_vm import run_quad
    p = program("ps_3_0\ndcl vPos.xy\ndsx r0.xy, vPos\ndsy r1.xy, vPos\nadd oC0.xy, r0, r1\n"
                "mov oC0.zw, c0")
    pos = [(10.5, 20.5, 0, 0), (11.5, 20.5, 0, 0), (10.5, 21.5, 0, 0), (11.5, 21.5, 0, 0)]
    r = run_quad(p, [{(17, 0): v} for v in pos], ShaderConstants(f=[(0, 0, 7, 8)]), None)
    assert pixel(r, 0) == (1.0, 1.0, 7.0, 8.0)


def test_oDepth_and_multiple_colour_outputs():
    r = quad("mov oC0, v0\nmov oC3, -v0\nmov oDepth, v0.y", lanes(V0))
    assert sorted(r.outputs[1]) == [(8, 0), (8, 3), (9, 0)]
    assert pixel(r, 1, (9, 0))[0] == 3.0 and pixel(r, 1, (8, 3)) == (-1.0, -3.0, -0.0, -1.0)


def test_loops_in_a_quad_run_until_every_pixel_has_left():
    body = ("def c0, 1, 0, 0, 0\nmov r0, c1\nrep i0\nadd r0, r0, c0\nbreak_ge r0.x, v0.y\n"
            "endrep\nmov oC0, r0")
    r = quad(body, lanes([(0, 1, 0, 0), (0, 3, 0, 0), (0, 200, 0, 0), (0, -5, 0, 0)]),
             i=[(10, 0, 0, 0)])
    assert [pixel(r, k)[0] for k in range(4)] == [1.0, 3.0, 10.0, 1.0]


def test_missing_sampler_callback_is_a_clear_error():
    from pyd3d9.errors import InvalidCallError
    with pytest.raises(InvalidCallError, match="needs a sampler callback"):
        quad("texld r0, v0, s0\nmov oC0, r0", lanes(V0), decls="dcl_2d s0\n")



def test_break_inside_a_divergent_if_keeps_the_else_pixels_running():
    body = ("def c0, 1, 0, 0, 0\nmov r0, c1\nmov r1, c1\nrep i0\nadd r0, r0, c0\n"
            "if_ge r0.x, v0.y\nbreak\nelse\nadd r1, r1, c0\nendif\nendrep\n"
            "mov oC0, r0\nmov oC1, r1")
    r = quad(body, lanes([(0, 2, 0, 0), (0, 5, 0, 0), (0, 1, 0, 0), (0, 99, 0, 0)]),
             i=[(6, 0, 0, 0)])
    assert [pixel(r, k)[0] for k in range(4)] == [2.0, 5.0, 1.0, 6.0]
    assert [pixel(r, k, (8, 1))[0] for k in range(4)] == [1.0, 4.0, 0.0, 6.0]


def test_texld_applies_the_write_mask_and_a_predicate():
    rec = Recorder()
    r = quad("mov r0, c0\nsetp_gt p0.x, v0.x, c0.x\n(p0.x) texld r0.yw, v0, s0\nmov oC0, r0",
             lanes(V0), sample=rec, decls="dcl_2d s0\n", f=[(0.5, 0.5, 0.5, 0.5)])
    assert pixel(r, 0) == (0.5, 0.5, 0.5, 0.5)                # p0.x FALSE: unchanged
    assert pixel(r, 1) == (0.5, 3.0, 0.5, 0.5)                # y and w of (1, 3, 0, 0.5)


def test_texld_applies_the_sampler_swizzle():
    r = quad("texld r0, v0, s0.wzyx\nmov oC0, r0", lanes(V0), sample=Recorder(),
             decls="dcl_2d s0\n")
    assert pixel(r, 1) == (0.5, 0.0, 3.0, 1.0)                # (1, 3, 0, 0.5) reversed


def test_ps_3_0_reads_inputs_relative_to_al():
    body = ("defi i0, 3, 1, 1, 0\nmov r0, c0\nloop aL, i0\nadd r0, r0, v[aL]\nendloop\n"
            "mov oC0, r0")
    ins = [{0: (9, 9, 9, 9), 1: (1, 2, 3, 4), 2: (10, 20, 30, 40), 3: (k, k, k, k)}
           for k in range(4)]
    r = quad(body, ins)
    assert [pixel(r, k) for k in (0, 3)] == [(11.0, 22.0, 33.0, 44.0),
                                             (14.0, 25.0, 36.0, 47.0)]
