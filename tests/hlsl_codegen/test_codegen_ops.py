"""Each operator and intrinsic, compiled for the four main profiles and run on REF's
interpreter, against float64 formulas on the same inputs."""


import numpy as np
import pytest

from cg_helpers import compile_hlsl, run_ps, run_vs
from pyd3d9.errors import FailError

A = np.array([0.75, -1.5, 2.25, 0.5])
B = np.array([1.25, 0.5, -0.75, 2.0])
C = np.array([0.25, 0.8, 0.1, 0.6])
PROFILES = [("ps", "ps_2_0"), ("ps", "ps_3_0"), ("vs", "vs_2_0"), ("vs", "vs_3_0")]


def _norm(v):
    return v / np.linalg.norm(v)


def _reflect(i, n):
    return i - 2 * np.dot(n, i) * n


# (HLSL float4 expression on uniforms a, b, c; float64 value; tolerance)
CASES = [
    ("a + b", A + B, 1e-7),
    ("a - b", A - B, 1e-7),
    ("a * b", A * B, 1e-7),
    ("a / b", A / B, 1e-6),
    ("-a", -A, 0),
    ("a * 2 + 1", A * 2 + 1, 1e-7),
    ("float4(a.yx, b.wz)", np.array([A[1], A[0], B[3], B[2]]), 0),
    ("a.wzyx * b.xxyy", A[::-1] * B[[0, 0, 1, 1]], 1e-7),
    ("a < b", (A < B).astype(float), 0),
    ("a > b", (A > B).astype(float), 0),
    ("a <= b", (A <= B).astype(float), 0),
    ("a >= c", (A >= C).astype(float), 0),
    ("a == float4(0.75, 1, 2.25, 0)", np.array([1.0, 0, 1, 0]), 0),
    ("a != float4(0.75, 1, 2.25, 0)", np.array([0.0, 1, 0, 1]), 0),
    ("(a > 0) && (b > 0)", ((A > 0) & (B > 0)).astype(float), 0),
    ("(a > 0) || (b > 0)", ((A > 0) | (B > 0)).astype(float), 0),
    ("!(a > 0)", (~(A > 0)).astype(float), 0),
    ("a > 0 ? a : b", np.where(A > 0, A, B), 0),
    ("abs(a)", np.abs(A), 0),
    ("saturate(a)", np.clip(A, 0, 1), 0),
    ("min(a, b)", np.minimum(A, B), 0),
    ("max(a, b)", np.maximum(A, B), 0),
    ("clamp(a, -1, 1)", np.clip(A, -1, 1), 0),
    ("frac(a)", A - np.floor(A), 1e-7),
    ("floor(a)", np.floor(A), 0),
    ("ceil(a)", np.ceil(A), 0),
    ("trunc(a)", np.trunc(A), 0),
    ("round(a + 0.25)", np.floor(A + 0.25 + 0.5), 0),
    ("(float4)(int4)a", np.trunc(A), 0),
    ("sqrt(c)", np.sqrt(C), 1e-6),
    ("rsqrt(c)", 1 / np.sqrt(C), 1e-6),
    ("exp2(a)", np.exp2(A), 1e-6),
    ("exp(a)", np.exp(A), 1e-5),
    ("log2(c)", np.log2(C), 1e-6),
    ("log(c)", np.log(C), 1e-6),
    ("log10(c)", np.log10(C), 1e-6),
    ("pow(c, b)", np.power(C, B), 1e-5),
    ("lerp(a, b, c)", A + C * (B - A), 1e-6),
    ("step(b, a)", (A >= B).astype(float), 0),
    ("smoothstep(0, 2, b)", (lambda t: t * t * (3 - 2 * t))(np.clip(B / 2, 0, 1)), 1e-6),
    ("sign(a)", np.sign(A), 0),
    ("radians(a)", np.radians(A), 1e-6),
    ("degrees(a)", np.degrees(A), 1e-5),
    ("fmod(a, 0.5 + c)", np.fmod(A, 0.5 + C), 1e-6),
    ("sin(a)", np.sin(A), 2e-6),
    ("cos(a)", np.cos(A), 2e-6),
    ("tan(c)", np.tan(C), 1e-5),
    ("atan2(a, b)", np.arctan2(A, B), 2e-5),
    ("atan(a)", np.arctan(A), 2e-5),
    ("dot(a, b)", np.full(4, A @ B), 1e-6),
    ("dot(a.xyz, b.xyz)", np.full(4, A[:3] @ B[:3]), 1e-6),
    ("dot(a.xy, b.xy)", np.full(4, A[:2] @ B[:2]), 1e-6),
    ("length(a.xyz)", np.full(4, np.linalg.norm(A[:3])), 1e-6),
    ("distance(a, b)", np.full(4, np.linalg.norm(A - B)), 1e-6),
    ("float4(normalize(a.xyz), 0)", np.append(_norm(A[:3]), 0), 1e-6),
    ("normalize(a)", _norm(A), 1e-6),
    ("float4(cross(a.xyz, b.xyz), 1)", np.append(np.cross(A[:3], B[:3]), 1), 1e-6),
    ("float4(reflect(a.xyz, normalize(b.xyz)), 0)",
     np.append(_reflect(A[:3], _norm(B[:3])), 0), 1e-6),
    ("any(a > 2) + all(a > -2) * 2 + any(a > 5) * 4", np.full(4, 3.0), 0),
    ("mul(a, float4x4(a, b, c, a))", A @ np.array([A, B, C, A]), 1e-6),
    ("mul(float4x4(a, b, c, a), b)", np.array([A, B, C, A]) @ B, 1e-6),
    ("determinant(float3x3(a.xyz, b.xyz, c.xyz)).xxxx",
     np.full(4, np.linalg.det(np.array([A[:3], B[:3], C[:3]]))), 1e-6),
    ("mul(transpose(float2x2(a.xy, b.xy)), c.xy).xyxy",
     np.tile(np.array([A[:2], B[:2]]).T @ C[:2], 2), 1e-6),
]


def run_body(kind, profile, body):
    """A float4 function body `body` on uniforms a, b, c: as a pixel shader's main, or
    called by a vertex shader that writes it to TEXCOORD0; the float4 it gives."""
    src = f"float4 a, b, c;\nfloat4 f() {{ {body} }}\n"
    uniforms = {"a": A, "b": B, "c": C}
    if kind == "ps":
        return run_ps(src + "float4 main() : COLOR { return f(); }", profile, {},
                      uniforms)["COLOR0"]
    src += ("void main(float4 p : POSITION, out float4 o : POSITION, out float4 t : TEXCOORD0)"
            " { o = p; t = f(); }")
    return run_vs(src, profile, {"POSITION": [0, 0, 0, 1]}, uniforms)["TEXCOORD0"]


@pytest.mark.parametrize("kind,profile", PROFILES)
@pytest.mark.parametrize("expr,want,tol", CASES, ids=[c[0] for c in CASES])
def test_expression(kind, profile, expr, want, tol):
    got = run_body(kind, profile, f"return {expr};")
    np.testing.assert_allclose(got, want, rtol=tol, atol=tol)


FLOW = [
    # loops unroll, branches flatten, break / continue / return / switch
    ("float4 r = 0; for (int i = 0; i < 4; i++) r += a * i; return r;", A * 6),
    ("float4 r = 0; int i = 0; while (i < 3) { r += b; i++; } return r;", B * 3),
    ("float4 r = a; int n = 0; do { r *= 2; n++; } while (n < 3); return r;", A * 8),
    ("float4 r = 0; for (int i = 0; i < 10; i++) { if (i == 3) break; r += 1; } return r;",
     np.full(4, 3.0)),
    ("float4 r = 0; for (int i = 0; i < 5; i++) { if (i == 2) continue; r += i; } return r;",
     np.full(4, 8.0)),
    ("if (a.x > 0) return b; return c;", B),
    ("if (a.y > 0) return b; else return c;", C),
    ("float4 r = c; if (a.x > b.x) r = a; else if (a.y < b.y) r = b; return r;", B),
    ("float4 r = 0; [unroll] for (int i = 0; i < 4; i++) { if (a[i] > 0.6) r[i] = 1; "
     "else r[i] = -1; } return r;", np.array([1.0, -1, 1, -1])),
    ("float4 r = 0; for (int i = 0; i < 4; i++) { if (a[i] < 0) break; r += a[i]; } return r;",
     np.full(4, 0.75)),
    ("float4 r = 0; switch (2) { case 1: r += 1; break; case 2: case 3: r += 3; break; "
     "case 4: r += 4; break; } return r;", np.full(4, 3.0)),
    ("float4 v[3] = { a, b, c }; return v[1] + v[2];", B + C),
    ("float4 v[3] = { a, b, c }; int k = b.y * 4; return v[k];", C),
    ("float4 x = a; x.yw = b.xz; x.x += 1; return x;", np.array([A[0] + 1, B[0], A[2], B[2]])),
]


@pytest.mark.parametrize("kind,profile", PROFILES)
@pytest.mark.parametrize("body,want", FLOW, ids=[f[0][:40] for f in FLOW])
def test_flow(kind, profile, body, want):
    np.testing.assert_allclose(run_body(kind, profile, body), want, rtol=1e-6, atol=1e-6)


FUNCS = """
float4 a, b, c;
struct S { float4 p; float2 q[2]; };
void twice(inout float4 v) { v *= 2; }
void split(float4 v, out float2 lo, out float2 hi) { lo = v.xy; hi = v.zw; }
S make(float4 v) { S s; s.p = v; s.q[0] = v.xy; s.q[1] = v.zw; return s; }
float4 main() : COLOR
{
    float4 v = a;
    twice(v);
    float2 lo, hi;
    split(b, lo, hi);
    S s = make(c);
    return v + float4(lo, hi) + float4(s.q[1], s.q[0]) + s.p;
}
"""


@pytest.mark.parametrize("profile", ["ps_2_0", "ps_3_0"])
def test_inlined_functions_with_out_inout_and_structs(profile):
    got = run_ps(FUNCS, profile, {}, {"a": A, "b": B, "c": C})["COLOR0"]
    np.testing.assert_allclose(got, 2 * A + B + C[[2, 3, 0, 1]] + C, rtol=1e-7)


def test_clip_and_discard_kill_where_negative():
    src = "float4 main(float4 t : TEXCOORD0) : COLOR { clip(t.x); return t; }"
    quad = [{"TEXCOORD0": [x, 0, 0, 0]} for x in (0.5, -0.5, 0.0, -2.0)]
    assert run_ps(src, "ps_2_0", quad_inputs=quad).killed == (False, True, False, True)
    src = "float4 main(float4 t : TEXCOORD0) : COLOR { if (t.y > 1) discard; return t; }"
    quad = [{"TEXCOORD0": [0, y, 0, 0]} for y in (0.5, 1.5, 2.0, 1.0)]
    assert run_ps(src, "ps_3_0", quad_inputs=quad).killed == (False, True, True, False)


def test_ddx_ddy_are_quad_differences():
    src = "float4 main(float2 t : TEXCOORD0) : COLOR { return float4(ddx(t), ddy(t)); }"
    quad = [{"TEXCOORD0": [x * 0.25, y * 0.5]} for y in (0, 1) for x in (0, 1)]
    got = run_ps(src, "ps_3_0", quad_inputs=quad)["COLOR0"]
    assert list(got) == [0.25, 0.0, 0.0, 0.5]


def test_tex2d_samples_at_the_coordinate():
    seen = []

    def sample(stage, coord, ddx, ddy, bias, lod):
        seen.append((stage, tuple(float(v) for v in coord[:2])))
        return (0.5, 0.25, 1.0, 0.75)

    src = ("sampler2D s0; sampler2D s1;\nfloat4 main(float2 t : TEXCOORD0) : COLOR "
           "{ return tex2D(s1, t * 2) * 2; }")
    got = run_ps(src, "ps_2_0", {"TEXCOORD0": [0.125, 0.375]}, sample=sample)["COLOR0"]
    assert list(got) == [1.0, 0.5, 2.0, 1.5]
    assert seen[0] == (0, (0.25, 0.75))     # s1 is the only sampler used: s0 in the CTAB


LOOP_WITH_EXITS = """
float4 main(float tex : TEXCOORD0) : COLOR
{
    int i;
    float x = 0.0;
    [unroll] for (i = 0; i < 10; i++)
    {
        x += i;
        if (tex > 0.5 && i == 5)
            break;
        if (tex > -0.5 && i >= 7)
            continue;
        x -= 1;
    }
    return float4(i, x, 0.0, 0.0);
}
"""


@pytest.mark.parametrize("profile", ["ps_2_0", "ps_3_0"])
@pytest.mark.parametrize("tex", [-0.7, 0.0, 0.7])
def test_unrolled_loop_with_runtime_break_and_continue(profile, tex):
    # by hand: no exit: i = 10, x = 45 - 10 = 35; continue from i = 7: x = 35 + 3 = 38;
    # break at i = 5: x = 0+1+2+3+4+5 - 5 = 10
    want = {-0.7: [10, 35], 0.0: [10, 38], 0.7: [5, 10]}[tex]
    got = run_ps(LOOP_WITH_EXITS, profile, {"TEXCOORD0": [tex, 0, 0, 0]})["COLOR0"]
    assert list(got) == want + [0.0, 0.0]


DYNAMIC = """
float n;
float4 main(float4 t : TEXCOORD0) : COLOR
{
    float4 r = 0;
    float k = 0;
    for (int i = 0; i < n; i++)
    {
        k += 1;
        if (k > 5) break;
        if (t.x < k) continue;
        r += t;
    }
    return float4(r.xy, k, 0);
}
"""


@pytest.mark.parametrize("n,tx", [(0, 1.0), (1, 1.0), (3, 2.5), (9, 1.5), (9, 10.0)])
def test_sm3_loop_with_runtime_count_runs_as_rep(n, tx):
    # by hand: k counts iterations up to min(n, 6); r adds t while t.x >= k (k <= 5)
    k = min(n, 6)
    adds = sum(1 for j in range(1, min(n, 5) + 1) if tx >= j)
    got = run_ps(DYNAMIC, "ps_3_0", {"TEXCOORD0": [tx, 2, 0, 0]}, {"n": n})["COLOR0"]
    assert list(got) == [adds * tx, adds * 2.0, float(k), 0.0]
    program, _, _ = compile_hlsl(DYNAMIC, "ps_3_0")
    names = [i.name for i in program.instructions]
    assert "rep" in names and "endrep" in names


def test_runtime_loop_in_vs_3_0():
    src = ("float n; float4 main(float4 p : POSITION) : POSITION { float4 r = p; "
           "for (int i = 0; i < n; i++) r = r * 2; return r; }")
    got = run_vs(src, "vs_3_0", {"POSITION": [1, 2, 3, 4]}, {"n": 3})["POSITION"]
    assert list(got) == [8.0, 16.0, 24.0, 32.0]


def test_unroll_attribute_keeps_the_loop_static():
    src = ("float n; float4 main(float4 t : TEXCOORD0) : COLOR { float4 r = 0; "
           "[unroll] for (int i = 0; i < n; i++) r += t; return r; }")
    with pytest.raises(FailError) as info:
        compile_hlsl(src, "ps_3_0")
    assert b"error X3511" in info.value.errors.GetBufferPointer()


@pytest.mark.parametrize("profile", ["ps_2_0", "ps_3_0"])
def test_modf_splits_toward_zero(profile):
    src = ("float4 a; float4 main() : COLOR { float4 ip; float4 f = modf(a, ip); "
           "return f * 10 + ip; }")
    got = run_ps(src, profile, {}, {"a": [2.5, -1.25, 0.75, -3]})["COLOR0"]
    assert list(got) == [0.5 * 10 + 2, -0.25 * 10 - 1, 0.75 * 10, -3.0]


def test_switch_on_a_runtime_integer_runs_its_cases():
    src = ("int v;\nfloat4 main() : COLOR\n{\n    float4 c = 1;\n    switch (v)\n    {\n"
           "    case 2: c += 0.5f; break;\n    case 3: default: c += 1; break;\n    }\n"
           "    c.w += 4;\n    return c;\n}\n")
    # case 2 adds 0.5; case 3 is empty and runs default's statements, as any other value
    for v, want in ((2, [1.5, 1.5, 1.5, 5.5]), (3, [2, 2, 2, 6]), (7, [2, 2, 2, 6])):
        got = run_ps(src, "ps_3_0", {}, {"v": [v, 0, 0, 0]})["COLOR0"]
        assert list(got) == want


def test_switch_without_default_goes_on_when_nothing_matches():
    src = ("int v;\nfloat4 main() : COLOR\n{\n    float4 c = 1;\n    switch (v)\n    {\n"
           "    case 0: case 1: c.x += 0.5f; break;\n    }\n    return c;\n}\n")
    for v, want in ((1, [1.5, 1, 1, 1]), (2, [1, 1, 1, 1])):
        got = run_ps(src, "ps_2_0", {}, {"v": [v, 0, 0, 0]})["COLOR0"]
        assert list(got) == want


@pytest.mark.parametrize("body, code", [
    ("case 0: c += 1; case 1: c += 2; break;", "X3533"),      # falls out of a non-empty case
    ("case 0: c += 1; break; case 1:", "X3533"),             # the last case has no end
    ("default: break; case 1: break; default: break;", "X3532"),
])
def test_switch_case_rules(body, code):
    src = "int v;\nfloat4 main() : COLOR\n{\n    float4 c = 1;\n    switch (v) { " + body + " }\n    return c;\n}\n"
    with pytest.raises(FailError) as info:
        compile_hlsl(src, "ps_3_0")
    assert f"error {code}:".encode() in info.value.errors.GetBufferPointer()


def test_continue_in_a_switch_is_refused():
    src = ("int v;\nfloat4 main() : COLOR\n{\n    float4 c = 1;\n    for (int i = 0; i < 2; i++)\n"
           "    {\n        switch (v) { case 0: c += 1; continue; break; default: break; }\n    }\n"
           "    return c;\n}\n")
    with pytest.raises(FailError) as info:
        compile_hlsl(src, "ps_3_0")
    assert b"error X3708: continue cannot be used in a switch" in info.value.errors.GetBufferPointer()


def test_switch_on_a_runtime_float_is_refused():
    src = ("float v;\nfloat4 main() : COLOR\n{\n    float4 c = 1;\n    switch (v)\n    {\n"
           "    case 2: c += 0.1f; break;\n    }\n    return c;\n}\n")
    with pytest.raises(FailError) as info:
        compile_hlsl(src, "ps_3_0")
    assert info.value.errors.GetBufferPointer().rstrip(b"\0") == (
        b"memory(5,13): error X3548: in ps_3_0 a switch on a run-time value needs an integer "
        b"selector\n")


def test_texture_methods_pass_bias_and_level():
    seen = []

    def sample(stage, coord, ddx, ddy, bias, lod):
        seen.append((stage, tuple(float(v) for v in coord), float(bias),
                     None if lod is None else float(lod)))
        return (0.25, 0.5, 0.75, 1.0)

    src = ("sampler s;\nTexture2D t;\nfloat4 main(float2 uv : TEXCOORD0) : COLOR\n"
           "{ return t.Sample(s, uv) + t.SampleBias(s, uv, 1.5) + t.SampleLevel(s, uv, 2); }")
    got = run_ps(src, "ps_3_0", {"TEXCOORD0": [0.25, 0.75]}, sample=sample)["COLOR0"]
    assert list(got) == [0.75, 1.5, 2.25, 3.0]
    assert seen[0][:1] == (0,) and seen[0][1][:2] == (0.25, 0.75)
    assert (seen[4][2], seen[8][3]) == (1.5, 2.0)       # one call per pixel of the quad
