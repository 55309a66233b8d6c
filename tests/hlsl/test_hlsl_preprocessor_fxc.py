"""Preprocessor rules of vkd3d's preproc-macro.shader_test blocks, checked against fxc.

Each expected text is what Microsoft's D3DXPreprocessShader (d3dx9_43) printed for the
source, its `#line` lines and blank lines left out.
"""

from __future__ import annotations

import pytest

from d3dx import D3DXPreprocessShader
from d3dx.hlsl import front_end


def preprocess(src):
    text, errors = D3DXPreprocessShader(src)
    lines = [ln for ln in bytes(text.GetBufferPointer()).rstrip(b"\0").decode().split("\n")
             if ln.strip() and not ln.startswith("#line")]
    return lines, bytes(errors.GetBufferPointer()).rstrip(b"\0").decode() if errors else ""


@pytest.mark.parametrize("src, text", [
    ("#define Key1::Key2 pass\nKey1::Key2\n", "pass "),
    ("#define ::Key pass\n::Key\n", "pass "),
    ("#define Key1::Key2(x) pass\nKey1::Key2(fail)\n", "pass "),
    ("#define Key1:pass value\nKey1:pass\n", ": pass value : pass "),
    ("#define Key1::::pass value\nKey1::::pass\n", ":: ::pass value :: ::pass "),
    ("#define fail:: pass\nfail\n", ":: pass "),
    ("#define pass bar\n#define key::bar fail\nkey::pass\n", "key::pass "),
    ("#define fail::1KEY pass\nfail::1KEY\n", "pass "),
    ("#define fail(key1::key2) key1::key2\nfail(pass)\n", "pass "),
    ("#define key1:: key2 pass\nkey1\n", ":: key2 pass "),
    ("x = a::b c :: d e::f::g h:: ::i;\n", "x = a::b c :: d e::f::g h :: ::i ; "),
    ("#define F(x) [x]\nF(a::b) F(::c) F(d::)\n", "[ a::b ] [ ::c ] [ d :: ] "),
])
def test_double_colons_join_names(src, text):
    assert preprocess(src) == ([text], "")


def test_a_directive_named_with_colons_is_unknown():
    assert preprocess("#define::pass value\n::pass\n") == (
        ["::pass "], "memory(1,2): error X1504: invalid preprocessor command 'define::pass'\n")


@pytest.mark.parametrize("src, text", [
    ("#define KEY(a, b) b\nKEY([,,fail,,fail,,],[,,pass,,pass,,])\n", "[ , , pass , , pass , , ] "),
    ("#define KEY(a, b) b\nKEY({,,fail,,fail,,},{,,pass,,pass,,})\n", "{ , , pass , , pass , , } "),
    ("#define KEY(a, b) b\nKEY((,,fail,,fail,,),(,,pass,,pass,,))\n", "( , , pass , , pass , , ) "),
])
def test_brackets_and_braces_group_macro_arguments(src, text):
    assert preprocess(src) == ([text], "")


def test_pasting_happens_after_arguments_are_replaced():
    assert preprocess("#define KEY(a) a\nKEY(pa ## ss)\n") == (["pass "], "")
    assert preprocess("#define KEY2(x) x ## ss\n#define KEY(a) KEY2(a)\nKEY(pa)\n") == (["pass "], "")


def test_an_object_like_macro_does_not_paste():
    assert preprocess("#define KEY fa ## il\nKEY pass\n") == (["fa ## il pass "], "")


def test_a_duplicate_parameter_is_x1511_and_the_first_binds():
    assert preprocess("#define KEY(a,a) a\nKEY(pass,fail)\n") == (
        ["pass "], "memory(1,15): error X1511: duplicate macro parameter 'a'\n")


@pytest.mark.parametrize("src", [
    "#define KEY(a) a\nKEY(fail\n#define fail pass\n)\n",
    "#define KEY(a) a\nKEY(pass\n#ifdef OBJ\nfail\n#endif\n#define OBJ\n)\n",
    "#define FUNC1(a) a ## ss\n#define FUNC2(a, b) a < b\n\nFUNC1(\n#if FUNC2(3, 2)\nfail\n"
    "#elif FUNC2(2, 3)\npa\n#else\nfail\n#endif\n)\n",
])
def test_directives_inside_macro_arguments_are_carried_out(src):
    lines, errors = preprocess(src)
    assert (" ".join(lines).split(), errors) == (["pass"], "")


def test_a_name_with_colons_is_one_identifier_to_the_compiler():
    result = front_end("float4 main() : COLOR { float a = 1; return a::b; }\n", entry="main",
                       profile="ps_2_0")
    assert [str(d) for d in result.diagnostics.items] == [
        "memory(1,45): error X3004: undeclared identifier 'a::b'",
        "memory(1,38): error X3080: 'main': function must return a value"]
