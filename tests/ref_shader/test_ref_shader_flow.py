"""REF shader flow control, predication and relative addressing (contract §16)."""

from __future__ import annotations

import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.shader import ShaderConstants
from pyd3d9.ref.shader_vm import run_quad, run_vertex
from rs_helpers import o, program, vs

C = [(k, 10 * k, 100 * k, -k) for k in range(8)]


def test_relative_constant_reads_and_out_of_range_reads_zero():
    body = "mova a0.x, v0.x\nmov o1, c[a0.x + 2]\nmov o2, c2[a0.x]"
    f = [(0,) * 4] * 2 + [(k, k, k, k) for k in range(2, 256)]
    assert o(vs(body, inputs={0: (3, 0, 0, 0)}, f=f), 1) == (5.0,) * 4
    assert o(vs(body, inputs={0: (253, 0, 0, 0)}, f=f), 1) == (255.0,) * 4
    assert o(vs(body, inputs={0: (254, 0, 0, 0)}, f=f), 1) == (0.0,) * 4   # c256
    assert o(vs(body, inputs={0: (-3, 0, 0, 0)}, f=f), 1) == (0.0,) * 4    # c-1
    assert o(vs(body, inputs={0: (float("nan"), 0, 0, 0)}, f=f), 2) == (0.0,) * 4


@pytest.mark.parametrize("x,index", [(1.5, 2), (2.5, 3), (-1.5, -1), (-0.5, 0), (0.49, 0),
                                     (3.7, 4), (-2.2, -2)])
def test_mova_rounds_half_up(x, index):
    f = [(k, 0, 0, 0) for k in range(16)]
    r = vs("mova a0.y, v0.x\nmov o1, c[a0.y + 8]", inputs={0: (x, 0, 0, 0)}, f=f)
    assert o(r, 1)[0] == 8 + index


def test_if_bool_else_endif():
    body = "if b3\nmov o1, c1\nelse\nmov o1, c2\nendif"
    assert o(vs(body, f=C, b=[0, 0, 0, 1]), 1) == C[1]
    assert o(vs(body, f=C, b=[0, 0, 0, 0]), 1) == C[2]
    assert o(vs(body, f=C), 1) == C[2]                     # b3 not given: FALSE


def test_if_comparison_and_nesting():
    body = ("if_lt v0.x, v0.y\nif_eq v0.z, v0.w\nmov o1, c1\nelse\nmov o1, c2\nendif\n"
            "else\nmov o1, c3\nendif")
    assert o(vs(body, inputs={0: (1, 2, 5, 5)}, f=C), 1) == C[1]
    assert o(vs(body, inputs={0: (1, 2, 5, 6)}, f=C), 1) == C[2]
    assert o(vs(body, inputs={0: (2, 2, 5, 5)}, f=C), 1) == C[3]
    assert o(vs(body, inputs={0: (float("nan"), 2, 5, 5)}, f=C), 1) == C[3]


def test_loop_sets_al_start_and_step():
    body = "mov r0, c0\nloop aL, i0\nadd r0, r0, c[aL]\nendloop\nmov o1, r0"
    assert o(vs(body, f=C, i=[(3, 2, 1, 0)]), 1) == (9.0, 90.0, 900.0, -9.0)     # c2+c3+c4
    assert o(vs(body, f=C, i=[(3, 6, -2, 0)]), 1) == (12.0, 120.0, 1200.0, -12.0)  # c6+c4+c2


def test_loop_counts_are_clamped_to_255_and_zero():
    body = "def c0, 1, 0, 0, 0\nmov r0, c1\nrep i0\nadd r0, r0, c0\nendrep\nmov o1, r0"
    assert o(vs(body, i=[(255, 0, 0, 0)]), 1)[0] == 255.0
    assert o(vs(body, i=[(300, 0, 0, 0)]), 1)[0] == 255.0
    assert o(vs(body, i=[(0, 0, 0, 0)]), 1)[0] == 0.0
    assert o(vs(body, i=[(-5, 0, 0, 0)]), 1)[0] == 0.0


def test_nested_loops_restore_the_outer_al():
    body = ("def c0, 1, 0, 0, 0\nmov r0, c7\nloop aL, i0\nloop aL, i1\nadd r0, r0, c0\n"
            "endloop\nadd r0, r0, c[aL]\nendloop\nmov o1, r0")
    # outer aL = 1, 2; each outer pass adds 4 inner ones and then c[aL].
    r = o(vs(body, f=[(1, 0, 0, 0)] + C[1:7] + [(0, 0, 0, 0)], i=[(2, 1, 1, 0), (4, 5, 1, 0)]), 1)
    assert r == (8.0 + 1 + 2, 10.0 + 20, 100.0 + 200, -3.0)


def test_vs_3_0_relative_inputs_and_outputs_with_al():
    r = vs("defi i0, 3, 1, 1, 0\nloop aL, i0\nmov o[aL], v[aL]\nendloop",
           inputs={1: (1, 1, 1, 1), 2: (2, 2, 2, 2), 3: (3, 3, 3, 3)})
    assert [o(r, k) for k in (1, 2, 3)] == [(1.0,) * 4, (2.0,) * 4, (3.0,) * 4]


def test_relative_output_write_out_of_range_is_dropped():
    r = vs("defi i0, 1, 11, 1, 0\nloop aL, i0\nmov o[aL + 1], v0\nendloop\nmov o1, v0",
           inputs={0: (4, 4, 4, 4)})
    assert sorted(r) == [(6, 1)] and o(r, 1) == (4.0,) * 4           # o12 does not exist


def test_break_breakc_and_break_pred():
    body = ("def c0, 1, 0, 0, 0\nmov r0, c1\nrep i0\nadd r0, r0, c0\nbreak_ge r0.x, v0.x\n"
            "endrep\nmov o1, r0")
    assert o(vs(body, inputs={0: (4, 0, 0, 0)}, i=[(10, 0, 0, 0)]), 1)[0] == 4.0
    assert o(vs(body, inputs={0: (40, 0, 0, 0)}, i=[(10, 0, 0, 0)]), 1)[0] == 10.0
    body = ("def c0, 1, 0, 0, 0\nmov r0, c1\nrep i0\nadd r0, r0, c0\nif_eq r0.x, v0.x\nbreak\n"
            "endif\nendrep\nmov o1, r0")
    assert o(vs(body, inputs={0: (3, 0, 0, 0)}, i=[(10, 0, 0, 0)]), 1)[0] == 3.0
    body = ("def c0, 1, 0, 0, 0\nmov r0, c1\nrep i0\nadd r0, r0, c0\nsetp_ge p0.x, r0.x, v0.x\n"
            "breakp p0.x\nendrep\nmov o1, r0")
    assert o(vs(body, inputs={0: (6, 0, 0, 0)}, i=[(10, 0, 0, 0)]), 1)[0] == 6.0


def test_predicated_instructions_write_per_component():
    r = vs("setp_gt p0, v0, c0\n(p0) mov o1, c1\n(!p0) mov o2, c1\n(p0.y) mov o3, c1",
           inputs={0: (1, 0, 2, -1)}, f=[(0, 0, 0, 0), (5, 6, 7, 8)])
    assert o(r, 1) == (5.0, 0.0, 7.0, 0.0)
    assert o(r, 2) == (0.0, 6.0, 0.0, 8.0)
    assert o(r, 3) == (0.0, 0.0, 0.0, 0.0)                 # p0.y is FALSE everywhere


def test_if_on_the_predicate():
    body = "setp_ne p0.x, v0.x, v0.y\nif !p0.x\nmov o1, c1\nelse\nmov o1, c2\nendif"
    assert o(vs(body, inputs={0: (1, 1, 0, 0)}, f=C), 1) == C[1]
    assert o(vs(body, inputs={0: (1, 2, 0, 0)}, f=C), 1) == C[2]


def test_call_callnz_and_ret():
    body = ("mov r0, c0\ncall l1\ncallnz l2, b0\nmov o1, r0\nret\n"
            "label l1\nadd r0, r0, c1\nret\nlabel l2\nadd r0, r0, c2\ncall l1\nret")
    # c0 + c1 (call l1), then with b0: + c2 + c1 (l2 calls l1).
    assert o(vs(body, f=C, b=[1]), 1) == (4.0, 40.0, 400.0, -4.0)
    assert o(vs(body, f=C, b=[0]), 1) == (1.0, 10.0, 100.0, -1.0)


def test_callnz_on_the_predicate():
    body = ("setp_lt p0.x, v0.x, c0.x\ncallnz l1, p0.x\nmov o1, r0\nret\n"
            "label l1\nmov r0, c1\nret")
    assert o(vs(body, inputs={0: (-1, 0, 0, 0)}, f=C), 1) == C[1]
    assert o(vs(body, inputs={0: (1, 0, 0, 0)}, f=C), 1) == (0.0,) * 4


def test_vs_2_0_fixed_outputs():
    p = program("vs_2_0\ndcl_position v0\nmov oPos, v0\nmov oD0, c0\nmov oT3.xy, v0\n"
                "mov oFog, v0.z\nmov oPts, v0.w")
    r = run_vertex(p, {(1, 0): (1, 2, 3, 4)}, ShaderConstants(f=[(0.5, 0.5, 0.5, 1)]))
    assert sorted(r) == [(4, 0), (4, 1), (4, 2), (5, 0), (6, 3)]
    assert [float(x) for x in r[(4, 0)]] == [1, 2, 3, 4]
    assert [float(x) for x in r[(6, 3)]] == [1, 2, 0, 0]
    assert float(r[(4, 1)][0]) == 3 and float(r[(4, 2)][0]) == 4


def test_refused_programs_and_calls():
    vs2 = program("vs_2_0\nmov oPos, c0")
    with pytest.raises(InvalidCallError, match="not a pixel shader"):
        run_quad(vs2, [{}] * 4, ShaderConstants(), None)
    ps2 = program("ps_2_0\nmov oC0, c0")
    with pytest.raises(InvalidCallError, match="not a vertex shader"):
        run_vertex(ps2, {}, ShaderConstants())
    with pytest.raises(InvalidCallError, match="a quad has 4 pixels"):
        run_quad(ps2, [{}] * 3, ShaderConstants(), None)
    with pytest.raises(InvalidCallError, match="4 components"):
        run_vertex(vs2, {}, ShaderConstants(f=[(1, 2)]))


def test_calls_beyond_the_nesting_limit_are_skipped():
    body = ("def c0, 1, 0, 0, 0\nmov r0, c1\ncall l1\nmov o1, r0\nret\n"
            "label l1\nadd r0, r0, c0\ncall l1\nret")
    assert o(vs(body), 1)[0] == 4.0                        # MAX_CALL_DEPTH nested calls


def test_program_constants_override_the_applications():
    body = ("def c1, 7, 8, 9, 10\ndefi i1, 2, 0, 0, 0\ndefb b1, false\nmov r0, c2\n"
            "rep i1\nadd r0, r0, c1\nendrep\nif b1\nadd r0, r0, c0\nendif\nmov o1, r0")
    r = vs(body, f=[(1, 1, 1, 1), (100, 100, 100, 100), (0.5, 0.5, 0.5, 0.5)],
           i=[(0, 0, 0, 0), (50, 0, 0, 0)], b=[1, 1])
    assert o(r, 1) == (14.5, 16.5, 18.5, 20.5)             # c2 + 2·def c1, b1 FALSE
