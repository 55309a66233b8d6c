"""CreateVertexShader / CreatePixelShader decode once and keep the program on the shader."""

from __future__ import annotations

import pytest

from d3dx import D3DXAssembleShader
from pyd3d9.errors import InvalidCallError
from pyd3d9.shader import Program


def test_created_shaders_carry_their_program(d3d9_device):
    code, _ = D3DXAssembleShader("vs_3_0\ndcl_position v0\ndcl_position o0\nmov o0, v0\n",
                                 None, None, 0)
    vs = d3d9_device.CreateVertexShader(code.GetBufferPointer() + b"\x11\x22\x33\x44")
    p = vs.program
    assert isinstance(p, Program) and p.profile == "vs_3_0"
    assert [i.name for i in p.instructions] == ["dcl", "dcl", "mov"]
    assert vs.GetFunction() == code.GetBufferPointer() == p.tokens
    with pytest.raises(AttributeError):
        p.slots = 0                              # the program is immutable
    vs.Release()


@pytest.mark.parametrize("create,tokens,text", [
    ("CreateVertexShader", [0xFFFE0200, 0x02000001, 0x800F0000, 0x90E40000, 0x0000FFFF],
     "IDirect3DDevice9.CreateVertexShader: token 1: mov: v0 is read but not declared (dcl)"),
    ("CreatePixelShader", [0xFFFF0200, 0x00000063, 0x0000FFFF],
     "IDirect3DDevice9.CreatePixelShader: token 1 (0x00000063): unknown opcode 99"),
    ("CreatePixelShader", [0xFFFF0200, 0x02000001, 0x800F000C, 0xA0E40000, 0x0000FFFF],
     "IDirect3DDevice9.CreatePixelShader: token 1: mov: r12 is out of range: ps_2_0 has 12 r# "
     "registers"),
])
def test_invalid_bytecode_is_invalidcall_with_offset(d3d9_device, create, tokens, text):
    with pytest.raises(InvalidCallError) as info:
        getattr(d3d9_device, create)(tokens)
    assert info.value.offset == 1 and text in str(info.value)


def test_the_device_caps_set_the_sm2x_limits(d3d9_device):
    temps = d3d9_device.GetDeviceCaps().PS20Caps.NumTemps
    ok = [0xFFFF0201, 0x02000001, 0x800F0000 | (temps - 1), 0xA0E40000, 0x0000FFFF]
    d3d9_device.CreatePixelShader(ok).Release()
    with pytest.raises(InvalidCallError) as info:
        d3d9_device.CreatePixelShader(ok[:2] + [0x800F0000 | temps] + ok[3:])
    assert f"ps_2_x has {temps} r# registers" in str(info.value)
