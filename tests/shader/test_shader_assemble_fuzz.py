"""Assembler inputs the fuzz runner (python3 -m d3dx.hlsl_fuzz) found.

Expected behaviour measured with Microsoft's assembler (d3dx9_43 D3DXAssembleShader): a line
holding only the co-issue `+` or a predicate continues on the next line.
"""

from __future__ import annotations

import pytest

from d3dx import D3DXAssembleShader, D3DXDisassembleShader
from pyd3d9.errors import InvalidDataError


@pytest.mark.parametrize("src, where", [
    ("ps_1_1\n+\n", "(3,1)"),          # an IndexError before
    ("ps_1_1\n+", "(2,2)"),
    ("ps_2_x\n(p0)\n", "(3,1)"),
])
def test_a_prefix_at_the_end_is_unexpected_end_of_file(src, where):
    with pytest.raises(InvalidDataError) as e:
        D3DXAssembleShader(src, None, None, 0)
    assert bytes(e.value.errors.GetBufferPointer()).rstrip(b"\0").decode() == \
        f"{where}: error X2000: syntax error : unexpected end of file\n"


def disassembly(src):
    code, _ = D3DXAssembleShader(src, None, None, 0)
    text = D3DXDisassembleShader(bytes(code.GetBufferPointer()), False, None)
    return [ln for ln in bytes(text.GetBufferPointer()).rstrip(b"\0").decode().splitlines()
            if ln.startswith("  ")]


def test_a_coissue_plus_on_its_own_line_joins_the_next_instruction():
    assert disassembly("ps_1_1\nmov r0, v0\n+\nmov r1.a, v1\n") == [
        "    ps_1_1", "    mov r0, v0", "  + mov r1.w, v1"]


def test_a_predicate_on_its_own_line_joins_the_next_instruction():
    assert disassembly("ps_2_x\ndef c0, 1, 1, 1, 1\nsetp_gt p0, c0, c0\n(p0)\nmov r0, c0\n"
                       "mov oC0, r0\n") == [
        "    ps_2_x", "    def c0, 1, 1, 1, 1", "    setp_gt p0, c0, c0", "    (p0) mov r0, c0",
        "    mov oC0, r0"]
