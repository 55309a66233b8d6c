"""The checker: types, conversions, overloads, intrinsics and fxc's diagnostics."""

import pytest

from d3dx.hlsl import ast as A
from d3dx.hlsl import types as T
from d3dx.hlsl.intrinsics import INTRINSICS

from hlsl_fxc_cases import CASES, EFFECT_CASES
from hlsl_helpers import messages, typed


@pytest.mark.parametrize("src, profile, expected", CASES,
                         ids=[f"case{i}" for i in range(len(CASES))])
def test_messages_match_fxc(src, profile, expected):
    assert messages(src, "main", profile) == expected


@pytest.mark.parametrize("src, expected", EFFECT_CASES,
                         ids=[f"effect{i}" for i in range(len(EFFECT_CASES))])
def test_effect_messages_match_fxc(src, expected):
    assert messages(src, None, None) == expected


def _typed_expr(body, decls=""):
    """The typed expression statement `<body>;` in a function with parameters of many types."""
    prog = typed(decls + "void f(float4 v, float3 n, float4x4 m, int i, half h, bool b)"
                 " { " + body + "; }")
    return prog.decls[-1].body.stmts[0].expr


@pytest.mark.parametrize("body, type_name", [
    ("v * 2", "const float4"),
    ("v.xy + n.z", "const float2"),
    ("i + i", "const int"),
    ("i * 2.0", "const float"),
    ("h + h", "const half"),
    ("h + 1.0", "const float"),
    ("b + b", "const int"),
    ("v < 1", "const bool4"),
    ("b && i", "const bool"),
    ("mul(v, m)", "const float4"),
    ("mul(m, v)", "const float4"),
    ("mul(m, m)", "const float4x4"),
    ("mul(v, v)", "const float"),
    ("mul(2, m)", "const float4x4"),
    ("dot(n, n)", "const float"),
    ("cross(n, n)", "const float3"),
    ("normalize(v)", "const float4"),
    ("length(n)", "const float"),
    ("abs(i)", "const int"),
    ("sqrt(i)", "const float"),
    ("saturate(h)", "const half"),
    ("lerp(v, n.x, 0.5)", "const float4"),
    ("max(v, 0)", "const float4"),
    ("clamp(i, 0, 3)", "const int"),
    ("sign(v)", "const int4"),
    ("isnan(n)", "const bool3"),
    ("any(v)", "const bool"),
    ("transpose((float2x3)m)", "const float3x2"),
    ("determinant(m)", "const float"),
    ("lit(1, 2, 3)", "const float4"),
    ("D3DCOLORtoUBYTE4(v)", "const int4"),
    ("m[1]", "float4"),
    ("m._m01_m11", "float2"),
    ("m._11", "float"),
    ("v.wzyx", "float4"),
    ("v.r", "float"),
    ("(float3x3)m", "const float3x3"),
    ("float4(n, 1)", "const float4"),
    ("b ? v : n.x", "const float4"),
    ("v > 0 ? 1 : 0", "const int4"),
    ("tex2D(s, v.xy)", "const float4"),
    ("tex2Dlod(s, v)", "const float4"),
    ("texCUBE(c, n)", "const float4"),
    ("tex3Dgrad(t3, n, n, n)", "const float4"),
])
def test_expression_types(body, type_name):
    decls = "sampler2D s; samplerCUBE c; sampler3D t3;\n"
    assert str(_typed_expr(body, decls).type) == type_name


def test_implicit_conversions_become_casts():
    prog = typed("float4 f(float3 n, int i) { float2 t = n; float k = i; return k; }")
    t, k = (s.decls[0] for s in prog.decls[0].body.stmts[:2])
    assert isinstance(t.init, A.Cast) and t.init.implicit and str(t.init.type) == "float2"
    assert isinstance(k.init, A.Cast) and str(k.init.operand.type) == "int"
    ret = prog.decls[0].body.stmts[2].value
    assert ret.implicit and str(ret.type) == "float4" and ret.operand.name == "k"


def test_names_resolve_to_their_declarations():
    prog = typed("float4 g; float4 f(float4 p) { float4 q = p + g; return q; }")
    q = prog.decls[1].body.stmts[0].decls[0]
    left, right = q.init.left, q.init.right
    assert isinstance(left.decl, A.Param) and left.decl.name == "p"
    assert isinstance(right.decl, A.VarDecl) and right.decl.name == "g"
    assert prog.decls[1].body.stmts[1].value.decl is q


def test_overloads_pick_the_closest_and_calls_name_the_function():
    prog = typed("float f(int a) { return 1; } float f(uint a) { return 2; }\n"
                 "float f(float3 a, float3 b) { return 3; } float f(float a, float b) { return 4; }\n"
                 "float4 main(float x : TEXCOORD0) : COLOR {\n"
                 "  half3 y = 1; return float4(f(int2(1, 1)), f(2u), f(x, y), f(x, x)); }",
                 entry="main", profile="ps_2_0")
    calls = prog.decls[-1].body.stmts[1].value.args
    assert [[str(p.vtype) for p in c.function.params] for c in calls] == [
        ["int"], ["uint"], ["float3", "float3"], ["float", "float"]]


def test_pack_matrix_pragma_and_modifiers_set_the_majority():
    prog = typed("float4x4 a;\n#pragma pack_matrix(row_major)\nfloat4x4 b; column_major float4x4 c;")
    assert [d.vtype.majority for d in prog.decls if isinstance(d, A.VarDecl)] == [
        "column_major", "row_major", "column_major"]


def test_arrays_structs_and_sizes_from_constants():
    prog = typed("static const int N = 2 * 3;\nstruct S { float3 a; float b; };\n"
                 "float x[N]; S s[2]; float y[] = {1, 2, 3};")
    x, s, y = [d for d in prog.decls if isinstance(d, A.VarDecl)][1:]
    assert (str(x.vtype), str(s.vtype), str(y.vtype)) == ("float[6]", "struct S[2]", "float[3]")
    assert T.components(s.vtype) == 8


def test_every_sm3_intrinsic_is_in_the_table():
    names = """abs acos all any asin atan atan2 ceil clamp clip cos cosh cross D3DCOLORtoUBYTE4
        ddx ddy degrees determinant distance dot dst exp exp2 faceforward floor fmod frac frexp
        fwidth isfinite isinf isnan ldexp length lerp lit log log10 log2 max min modf mul noise
        normalize pow radians reflect refract round rsqrt saturate sign sin sincos sinh
        smoothstep sqrt step tan tanh transpose trunc tex1D tex1Dbias tex1Dgrad tex1Dlod
        tex1Dproj tex2D tex2Dbias tex2Dgrad tex2Dlod tex2Dproj tex3D tex3Dbias tex3Dgrad tex3Dlod
        tex3Dproj texCUBE texCUBEbias texCUBEgrad texCUBElod texCUBEproj""".split()
    assert set(names) <= set(INTRINSICS)


def test_out_parameters_of_intrinsics_need_lvalues():
    assert messages("float4 main() : COLOR { float c; sincos(1, 2, c); return c; }")[0] == \
        "memory(1,34): error X3025: l-value specifies const object"


def test_recursion_through_two_functions_is_refused():
    src = ("float g(float a);\nfloat f(float a) { return g(a); }\n"
           "float g(float a) { return f(a); }\nfloat4 main() : COLOR { return f(1); }")
    assert messages(src, "main", "vs_3_0") == [
        "memory(2,7): error X3500: 'f': recursive functions not allowed in vs_3_0"]


def test_entry_point_not_found():
    assert messages("float4 f() : COLOR { return 0; }", "nomain") == [
        "error X3501: 'nomain': entrypoint not found"]


def test_effects_check_without_an_entry_point():
    prog = typed("texture t; sampler s = sampler_state { Texture = <t>; MinFilter = LINEAR; };\n"
                 "float4 ps() : COLOR { return tex2D(s, 0); }\n"
                 "technique T { pass P { ZEnable = true; PixelShader = compile ps_2_0 ps(); } }")
    tech = prog.decls[-1]
    ps_state = tech.passes[0].states[1].value
    assert str(ps_state.type) == "pixelshader" and ps_state.call.function.name == "ps"
