"""The preprocessor's expressions and directives, and D3DXDisassembleShader's options."""

from __future__ import annotations

import pytest

from d3dx import D3DXAssembleShader, D3DXDisassembleShader
from pyd3d9.errors import D3DError


def _register(source: str, defines=None) -> int:
    """The destination register number of the single mov the source assembles to."""
    code, _ = D3DXAssembleShader("ps_2_0\n" + source + "mov r0, r0\n", defines, None, 0)
    raw = code.GetBufferPointer()
    return int.from_bytes(raw[8:12], "little") & 0x7FF


@pytest.mark.parametrize("condition,taken", [
    ("1 + 2 * 3 == 7", True), ("(1 + 2) * 3 == 7", False), ("10 / 3 == 3 && 10 % 3 == 1", True),
    ("-7 / 2 == -3", True), ("1 << 4 == 16", True), ("!defined(NOPE) || 0", True),
    ("defined A && A > 2", True), ("A ? 0 : 1", False), ("~0 == -1", True),
    ("UNDEFINED_NAME", False), ("0x10 == 16", True), ("A >= 3 && A <= 3 && A != 4", True),
])
def test_if_expressions(condition, taken):
    source = f"#define A 3\n#if {condition}\nmov r1, c0\n#else\nmov r2, c0\n#endif\n"
    assert _register(source) == (1 if taken else 2)


def test_elif_chain_undef_and_nesting():
    source = """#define LEVEL 2
#if LEVEL == 1
mov r1, c0
#elif LEVEL == 2
#ifdef LEVEL
#undef LEVEL
#endif
#ifndef LEVEL
mov r5, c0
#endif
#elif LEVEL == 2
mov r3, c0
#else
mov r4, c0
#endif
"""
    assert _register(source) == 5


@pytest.mark.parametrize("source,message", [
    ("#endif\n", "(2,2): error X1510: unexpected #endif\n"),
    ("#if 1\nmov r0, c0\n", "(4,1): error X1504: unexpected end of file in a conditional\n"),
    ("#if 1 +\n#endif\n", "(2,2): error X1507: incomplete #if expression\n"),
    ("#bogus\n", "(2,2): error X1507: unknown preprocessor directive '#bogus'\n"),
])
def test_directive_errors(source, message):
    with pytest.raises(D3DError) as info:
        D3DXAssembleShader("ps_2_0\n" + source, None, None, 0)
    assert info.value.errors.GetBufferPointer()[:-1].decode() == message


def test_disassembly_comments_and_color_code():
    code, _ = D3DXAssembleShader("ps_2_0\nmov oC0, c0\n", None, None, 0)
    plain = "    ps_2_0\n    mov oC0, c0\n\n// approximately 1 instruction slot used\n"
    assert D3DXDisassembleShader(code, False, None).GetBufferPointer() == plain.encode() + b"\0"
    commented = D3DXDisassembleShader(code, False, "first line\nsecond <line>")
    assert commented.GetBufferPointer()[:-1].decode() == \
        "// first line\n// second <line>\n" + plain
    html = D3DXDisassembleShader(code, True, "a < b").GetBufferPointer()[:-1].decode()
    assert html == ("<html><body><pre>\n// a &lt; b\n" + plain + "</pre></body></html>\n")
