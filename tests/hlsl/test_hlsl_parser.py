"""The parser: the shapes of the syntax tree, C's precedence, effect constructs, X3000."""

import pytest

from d3dx.hlsl import ast as A

from hlsl_helpers import messages, syntax


def _expr(text):
    """The expression statement of a one-line function body."""
    prog = syntax("void f() { " + text + "; }")
    return prog.decls[0].body.stmts[0].expr


def _shape(e):
    """A compact, position-free rendering of an expression tree."""
    if isinstance(e, A.Literal):
        return repr(e.value)
    if isinstance(e, A.Name):
        return e.name
    if isinstance(e, A.Binary):
        return f"({_shape(e.left)} {e.op} {_shape(e.right)})"
    if isinstance(e, A.Assign):
        return f"({_shape(e.target)} {e.op} {_shape(e.value)})"
    if isinstance(e, A.Unary):
        return f"({e.op}{_shape(e.operand)})"
    if isinstance(e, A.Postfix):
        return f"({_shape(e.operand)}{e.op})"
    if isinstance(e, A.Conditional):
        return f"({_shape(e.cond)} ? {_shape(e.then)} : {_shape(e.otherwise)})"
    if isinstance(e, A.Cast):
        return f"(({e.target.name}){_shape(e.operand)})"
    if isinstance(e, A.Construct):
        return f"{e.target.name}({', '.join(_shape(a) for a in e.args)})"
    if isinstance(e, A.Call):
        return f"{e.name}({', '.join(_shape(a) for a in e.args)})"
    if isinstance(e, A.Member):
        return f"{_shape(e.base)}.{e.name}"
    if isinstance(e, A.Index):
        return f"{_shape(e.base)}[{_shape(e.index)}]"
    if isinstance(e, A.Comma):
        return "(" + ", ".join(_shape(x) for x in e.exprs) + ")"
    raise AssertionError(type(e))


@pytest.mark.parametrize("text, shape", [
    ("a = b + c * d - e", "(a = ((b + (c * d)) - e))"),
    ("a = b = c", "(a = (b = c))"),
    ("a += b ? c : d ? e : f", "(a += (b ? c : (d ? e : f)))"),
    ("a || b && c | d ^ e & f == g < h << i + j * k",
     "(a || (b && (c | (d ^ (e & (f == (g < (h << (i + (j * k))))))))))"),
    ("a - b - c", "((a - b) - c)"),
    ("-a.x * !b[2]++", "((-a.x) * (!(b[2]++)))"),
    ("(float3)v.xyz + float4(a, 1).w", "(((float3)v.xyz) + float4(a, 1).w)"),
    ("(v) * 2", "(v * 2)"),
    ("m._m00_m11 = mul(v, m)", "(m._m00_m11 = mul(v, m))"),
    ("a = 1, b = 2", "((a = 1), (b = 2))"),
    ("x = 0x10 + 010 + 1.5h + 2u", "(x = (((16 + 8) + 1.5) + 2))"),
])
def test_expression_precedence_and_associativity(text, shape):
    assert _shape(_expr(text)) == shape


def test_literal_kinds_from_suffixes():
    e = _expr("a = 1u + 1.0h + 1.0l + 1.0f + 1 + true")
    kinds = []
    while isinstance(e, (A.Assign, A.Binary)):
        node = e.value if isinstance(e, A.Assign) else e
        if isinstance(node, A.Binary):
            kinds.append(node.right.kind)
            e = node.left
        else:
            e = node
    kinds.append(e.kind)
    assert kinds == ["bool", "int", "float", "double", "half", "uint"]


def test_declarations_types_semantics_registers_annotations():
    prog = syntax(
        "row_major float4x4 wvp : WORLDVIEWPROJECTION < string UIName = \"WVP\"; int n = 2; >;\n"
        "static const float k[2] = {1, 2}, j = 3;\n"
        "sampler2D tex : register(s1);\n"
        "vector<half, 3> hv; matrix<int, 2, 3> im;\n"
        "typedef float3 color3; color3 c;\n")
    wvp, k, j, tex, hv, im, td, c = prog.decls
    assert (wvp.name, wvp.modifiers, wvp.type.name, wvp.semantic) == (
        "wvp", ("row_major",), "float4x4", "WORLDVIEWPROJECTION")
    assert [(a.type.name, a.name, a.value.value) for a in wvp.annotations] == [
        ("string", "UIName", "WVP"), ("int", "n", 2)]
    assert k.modifiers == ("static", "const") and len(k.dims) == 1
    assert [i.value for i in k.init.items] == [1, 2] and j.init.value == 3.0
    assert tex.register == A.Register(tex.register.loc, "s", 1)
    assert hv.type.args[0].name == "half" and hv.type.args[1:] == (3,)
    assert im.type.args[1:] == (2, 3)
    assert isinstance(td, A.TypedefDecl) and c.type.name == "color3"


def test_struct_with_semantics_and_function_with_parameters():
    prog = syntax(
        "struct VS_OUT { float4 pos : POSITION; centroid float2 uv : TEXCOORD0; };\n"
        "VS_OUT main(in float4 p : POSITION, uniform float4x4 m, out float f : TEXCOORD1,"
        " inout float g = 1) { VS_OUT o; o.pos = p; f = 0; return o; }\n")
    s, f = prog.decls
    assert [(x.name, x.type.name, x.semantic, x.modifiers) for x in s.fields] == [
        ("pos", "float4", "POSITION", ()), ("uv", "float2", "TEXCOORD0", ("centroid",))]
    assert [(p.name, p.modifiers, p.semantic) for p in f.params] == [
        ("p", ("in",), "POSITION"), ("m", ("uniform",), None), ("f", ("out",), "TEXCOORD1"),
        ("g", ("inout",), None)]
    assert f.params[3].default.value == 1
    assert [type(x).__name__ for x in f.body.stmts] == ["DeclStmt", "ExprStmt", "ExprStmt",
                                                        "Return"]


def test_every_statement_kind_with_attributes():
    prog = syntax("""
        float4 main(float4 c : COLOR) : COLOR {
            [unroll(4)] for (int i = 0; i < 4; i++) { if (i == 2) continue; else break; }
            [loop] while (c.x > 0) c.x -= 1;
            do { c.y++; } while (c.y < 2);
            [branch] if (c.z) discard;
            [flatten] switch (i) { case 0: c = 1; break; default: c = 2; }
            ;
            float a[2] = { 1, { 2 } };
            return c;
        }""")
    stmts = prog.decls[0].body.stmts
    assert [type(s).__name__ for s in stmts] == [
        "For", "While", "DoWhile", "If", "Switch", "EmptyStmt", "DeclStmt", "Return"]
    assert stmts[0].attributes[0].name == "unroll" and stmts[0].attributes[0].args[0].value == 4
    assert isinstance(stmts[0].body.stmts[0].then, A.Continue)
    assert isinstance(stmts[0].body.stmts[0].otherwise, A.Break)
    assert [a.name for s in stmts[1:5] for a in s.attributes] == ["loop", "branch", "flatten"]
    assert [c.value.value if c.value else None for c in stmts[4].cases] == [0, None]
    assert isinstance(stmts[6].decls[0].init.items[1], A.InitList)


def test_effect_constructs():
    prog = syntax("""
        texture g_tex < string ResourceName = "a.dds"; >;
        sampler s = sampler_state { Texture = <g_tex>; MinFilter = LINEAR; AddressU = Wrap; };
        string name = "x";
        float4 ps() : COLOR { return tex2D(s, 0); }
        technique T0 < int n = 1; > {
            pass P0 { ZEnable = true; LightEnable[0] = false;
                      VertexShader = compile vs_2_0 vsmain(1); PixelShader = compile ps_2_0 ps(); }
            pass { CullMode = None; }
        }""")
    tex, s, name, ps, tech = prog.decls
    assert tex.annotations[0].name == "ResourceName"
    states = s.init.states
    assert [(x.name, type(x.value).__name__) for x in states] == [
        ("Texture", "StateRef"), ("MinFilter", "Name"), ("AddressU", "Name")]
    assert states[0].value.expr.name == "g_tex"
    assert (tech.name, [p.name for p in tech.passes]) == ("T0", ["P0", None])
    p0 = tech.passes[0].states
    assert [(x.name, x.index.value if x.index else None) for x in p0] == [
        ("ZEnable", None), ("LightEnable", 0), ("VertexShader", None), ("PixelShader", None)]
    assert (p0[2].value.profile, p0[2].value.call.name) == ("vs_2_0", "vsmain")


def test_the_tree_is_immutable_and_compares_by_value():
    a, b = syntax("float x = 1 + 2;"), syntax("float x = 1 + 2;")
    assert a == b
    with pytest.raises(Exception):
        a.decls[0].name = "y"


@pytest.mark.parametrize("src, message", [
    ("float4 main() : COLOR { return 1 }", "memory(1,34): error X3000: syntax error: unexpected token '}'"),
    ("float4 main() : COLOR { return (1; }", "memory(1,34): error X3000: syntax error: unexpected token ';'"),
    ("float4 main() : COLOR { return 1;\n", "memory(2,1): error X3000: syntax error: unexpected end of file"),
    ("float4 main() : COLOR { float a = 1 +; return a; }", "memory(1,38): error X3000: syntax error: unexpected token ';'"),
    ("float4 main() : COLOR { return 1.0e; }", "memory(1,35): error X3000: syntax error: unexpected token 'e'"),
    ("float4 main() : COLOR { return 1 @ 2; }", "memory(1,34): error X3000: syntax error: unexpected token '@'"),
    ("float4 main() : COLOR { foo bar; return 1; }", "memory(1,25): error X3000: unrecognized identifier 'foo'"),
    ("float4 f( s_output2 i ) : COLOR { return 1; }", "memory(1,11): error X3000: unrecognized identifier 's_output2'"),
])
def test_syntax_errors_as_fxc_reports_them(src, message):
    assert messages(src)[0] == message
