"""D3DXAssembleShader: exact DWORDs for a sample of every version, diagnostics, preprocessing.

The expected tokens are derived by hand from the bit layout (see test_shader_decode's
docstring); comments beside them say which field is which.
"""

from __future__ import annotations

import struct

import pytest

from d3dx import D3DXAssembleShader, D3DXAssembleShaderFromFile, D3DXMACRO
from d3dx.shader import D3DXSHADER_SKIPVALIDATION
from pyd3d9.errors import D3DError, D3DXERR_INVALIDDATA

END = 0x0000FFFF


def words(code) -> list[int]:
    raw = code.GetBufferPointer()
    return list(struct.unpack(f"<{len(raw) // 4}I", raw))


SAMPLES = {
    "vs_1_1": ("""vs_1_1
dcl_position v0
dcl_normal v1
def c10, 1, 0, 0.5, -2
mov oPos, c[a0.x + 4]
dp3 oD0.xyz, v1, -c10.z
mov a0.x, v1.y
expp oT0.xy, v0.w
""", [0xFFFE0101,
      0x0000001F, 0x80000000, 0x900F0000,          # SM1: no length field
      0x0000001F, 0x80000003, 0x900F0001,          # usage 3 = NORMAL
      0x00000051, 0xA00F000A, 0x3F800000, 0x00000000, 0x3F000000, 0xC0000000,
      0x00000001, 0xC00F0000, 0xA0E42004,          # oPos (type 4); c4 relative, no a0 token
      0x00000008, 0xD0070000, 0x90E40001, 0xA1AA000A,  # oD0.xyz; -c10.zzzz
      0x00000001, 0xB0010000, 0x90550001,          # a0.x (type 3 in a VS); v1.yyyy
      0x0000004E, 0xE0030000, 0x90FF0000,          # expp; oT0.xy (type 6)
      END]),
    "vs_2_0": ("""vs_2_0
defi i0, 4, 0, 1, 0
dcl_position v0
loop aL, i0
add r0, r0, c[aL + 2]
endloop
if b3
sincos r1.xy, v0.x, c0, c1
endif
mova a0.yz, v0
call l2
mov oPos, r0
ret
label l2
ret
""", [0xFFFE0200,
      0x05000030, 0xF00F0000, 4, 0, 1, 0,
      0x0200001F, 0x80000000, 0x900F0000,
      0x0200001B, 0xF0E40800, 0xF0E40000,          # aL is type 15 (bits 28-30 = 7, 11-12 = 1)
      0x04000002, 0x800F0000, 0x80E40000, 0xA0E42002, 0xF0E40800,  # aL address token
      0x0000001D,
      0x01000028, 0xE0E40803,                      # b3: type 14
      0x04000025, 0x80030001, 0x90000000, 0xA0E40000, 0xA0E40001,  # SM2 sincos: 3 sources
      0x0000002B,
      0x0200002E, 0xB0060000, 0x90E40000,
      0x01000019, 0xA0E41002,                      # l2: type 18
      0x02000001, 0xC00F0000, 0x80E40000,
      0x0000001C, 0x0100001E, 0xA0E41002, 0x0000001C,
      END]),
    "vs_2_x": ("""vs_2_x
dcl_position v0
rep i2
break_le v0.x, c3.y
endrep
setp_ge p0.xy, v0, c1
(!p0.y) add r0, v0, c1
mov oPos, r0
""", [0xFFFE0201,
      0x0200001F, 0x80000000, 0x900F0000,
      0x01000026, 0xF0E40002,
      0x0206002D, 0x90000000, 0xA0550003,          # breakc, comparison 6 = le
      0x00000027,
      0x0303005E, 0xB0031000, 0x90E40000, 0xA0E40001,  # setp ge (3); p0 is type 19
      0x14000002, 0x800F0000, 0xBD551000, 0x90E40000, 0xA0E40001,  # predicate after dst
      0x02000001, 0xC00F0000, 0x80E40000,
      END]),
    "vs_3_0": ("""vs_3_0
dcl_texcoord3 v2
dcl_fog o5.x
dcl_psize o6
mova a0.x, v2.x
mov o[a0.x + 5].x, v2.y
mov o6, c[a0.x].w
""", [0xFFFE0300,
      0x0200001F, 0x80030005, 0x900F0002,          # usage 5 index 3
      0x0200001F, 0x8000000B, 0xE0010005,          # usage 11 = FOG
      0x0200001F, 0x80000004, 0xE00F0006,          # usage 4 = PSIZE
      0x0200002E, 0xB0010000, 0x90000002,
      0x03000001, 0xE0012005, 0xB0000000, 0x90550002,  # relative o5 with a0.x
      0x03000001, 0xE00F0006, 0xA0FF2000, 0xB0000000,
      END]),
    "ps_1_3": ("""ps_1_3
tex t0
texm3x2depth t1, t0_bx2
texreg2rgb t2, t0
cmp_sat r0, t0, v0, c7
dp4 r1, t2, r0
""", [0xFFFF0103,
      0x00000042, 0xB00F0000,
      0x00000054, 0xB00F0001, 0xB4E40000,          # bx2 = modifier 4
      0x00000052, 0xB00F0002, 0xB0E40000,
      0x00000058, 0x801F0000, 0xB0E40000, 0x90E40000, 0xA0E40007,
      0x00000009, 0x800F0001, 0xB0E40002, 0x80E40000,
      END]),
    "ps_1_4": ("""ps_1_4
def c0, 0.5, 0.5, 0.5, 0.5
texld r0, t0
texcrd r1.xyz, t1_dz
phase
texld r2, r1_dz
add_x4_sat r0.rgb, r0_bx2, -c0
+mov r0.a, 1-r2.b
""", [0xFFFF0104,
      0x00000051, 0xA00F0000, 0x3F000000, 0x3F000000, 0x3F000000, 0x3F000000,
      0x00000042, 0x800F0000, 0xB0E40000,          # ps_1_4 texld: one source
      0x00000040, 0x80070001, 0xB9E40001,          # texcrd is opcode 64; _dz = 9
      0x0000FFFD,
      0x00000042, 0x800F0002, 0x89E40001,
      0x00000002, 0x82170000, 0x84E40000, 0xA1E40000,  # shift x4 (2), sat, mask rgb
      0x40000001, 0x80080000, 0x86AA0002,          # co-issue bit 30; 1-r2.bbbb
      END]),
    "ps_2_0": ("""ps_2_0
dcl_centroid t0.xy
dcl v1.xyz
dcl_volume s2
texldb_pp r0, t0, s2
cmp r1, -r0, c0, c1
dp2add r1.x, v1, c2, r0.w
mov oC1, r1
texkill t0
""", [0xFFFF0200,
      0x0200001F, 0x80000000, 0xB0430000,          # centroid = result modifier 4
      0x0200001F, 0x80000000, 0x90070001,
      0x0200001F, 0xA0000000, 0xA00F0802,          # volume = 4 << 27; s2 is type 10
      0x03020042, 0x802F0000, 0xB0E40000, 0xA0E40802,  # texldb: control 2; _pp = 2
      0x04000058, 0x800F0001, 0x81E40000, 0xA0E40000, 0xA0E40001,
      0x0400005A, 0x80010001, 0x90E40001, 0xA0E40002, 0x80FF0000,
      0x02000001, 0x800F0801, 0x80E40001,          # oC1 is type 8
      0x01000041, 0xB00F0000,                      # texkill: a destination token
      END]),
    "ps_2_x": ("""ps_2_x
dcl t0
defi i0, 2, 0, 0, 0
rep i0
dsy r0, t0
break_gt r0.x, c0.x
endrep
mov oC0, r0
""", None),
    "ps_3_0": ("""ps_3_0
defb b0, false
dcl_texcoord2 v3.xy
dcl vFace
dcl_2d s0
if_ne vFace, c0.x
texldl r0, v3, s0
else
dsx r0, v3_abs
endif
loop aL, i1
add r1, r1, v0[aL]
breakp !p0.x
endloop
setp_lt p0, r0, r1
(p0.y) mov oC0, r1
mov oDepth, r0.z
""", [0xFFFF0300,
      0x0200002F, 0xE00F0800, 0,
      0x0200001F, 0x80020005, 0x90030003,
      0x0200001F, 0x80000000, 0x900F1001,          # vFace: type 17, index 1
      0x0200001F, 0x90000000, 0xA00F0800,
      0x02050029, 0x90E41001, 0xA0000000,          # ifc ne (5)
      0x0300005F, 0x800F0000, 0x90E40003, 0xA0E40800,
      0x0000002A,
      0x0200005B, 0x800F0000, 0x9BE40003,          # _abs = 11
      0x0000002B,
      0x0200001B, 0xF0E40800, 0xF0E40001,
      0x04000002, 0x800F0001, 0x80E40001, 0x90E42000, 0xF0E40800,
      0x01000060, 0xBD001000,                      # !p0.x: not = 13
      0x0000001D,
      0x0304005E, 0xB00F1000, 0x80E40000, 0x80E40001,
      0x13000001, 0x800F0800, 0xB0551000, 0x80E40001,
      0x02000001, 0x900F0800, 0x80AA0000,          # oDepth: type 9
      END]),
}
SAMPLES["ps_2_x"] = (SAMPLES["ps_2_x"][0], [
    0xFFFF0201,
    0x0200001F, 0x80000000, 0xB00F0000,
    0x05000030, 0xF00F0000, 2, 0, 0, 0,
    0x01000026, 0xF0E40000,
    0x0200005C, 0x800F0000, 0xB0E40000,            # dsy = 92
    0x0201002D, 0x80000000, 0xA0000000,            # break_gt: breakc with control 1
    0x00000027,
    0x02000001, 0x800F0800, 0x80E40000,
    END])


@pytest.mark.parametrize("profile", sorted(SAMPLES))
def test_exact_tokens(profile):
    source, expected = SAMPLES[profile]
    code, errors = D3DXAssembleShader(source, None, None, 0)
    assert errors is None
    assert [hex(w) for w in words(code)] == [hex(w) for w in expected]


def _error(source, flags=0):
    with pytest.raises(D3DError) as info:
        D3DXAssembleShader(source, None, None, flags)
    assert info.value.hresult == D3DXERR_INVALIDDATA
    text = info.value.errors.GetBufferPointer()
    assert text.endswith(b"\0")
    assert text[:-1].decode() in info.value.message
    return text[:-1].decode()


@pytest.mark.parametrize("source,message", [
    ("ps_2_0\nfoo r0, r1\n", "(2,1): error X2000: syntax error : unexpected token 'foo'\n"),
    ("ps_2_0\nmov r0.xq, r1\n", "(2,8): error X2003: invalid mask 'xq'\n"),
    ("ps_2_0\nmov r0, r1.xyzwx\n", "(2,12): error X2004: invalid swizzle 'xyzwx'\n"),
    ("ps_2_0\nmov r0, q1\n", "(2,9): error X2005: invalid register 'q1'\n"),
    ("mov r0, r1\n", "(1,1): error X2001: shader version expected\n"),
    ("ps_9_0\nmov r0, r1\n", "(1,1): error X2001: shader version expected\n"),
    ("ps_2_0\nmov_foo r0, r1\n", "(2,1): error X2024: invalid instruction modifiers 'mov_foo'\n"),
    ("ps_1_1\nmad_sat_d2 r0, t0, v0, c0\n",
     "(2,1): error X2024: invalid instruction modifiers 'mad_sat_d2'\n"),
    ("ps_2_0\n#error boom\n", "(2,2): error: boom\n"),
    ('ps_2_0\n#include "nope.h"\n', "(2,10): error X1507: failed to open source file: 'nope.h'\n"),
    ("ps_2_0\nmov r0, r1, r2\n", "(2,11): error X2000: syntax error : mov takes 2 operands, found 3\n"),
    ("vs_2_0\ntexldl r0, v0, s0\n", "(2,1): error X5000: 'texldl' is not an instruction of vs_2_0\n"),
    ("vs_2_0\n\n  mov r0, v0\n", "(3,1): error X5000: mov: v0 is read but not declared (dcl)\n"),
    ("ps_2_0\nmov r0, r1\nfoo\nmov r0, q9\n",
     "(3,1): error X2000: syntax error : unexpected token 'foo'\n"
     "(4,9): error X2005: invalid register 'q9'\n"),
])
def test_diagnostics(source, message):
    assert _error(source) == message


def test_skipvalidation_keeps_what_the_validator_refuses():
    source = "vs_2_0\nmov r0, v0\n"
    _error(source)
    code, errors = D3DXAssembleShader(source, None, None, D3DXSHADER_SKIPVALIDATION)
    assert words(code) == [0xFFFE0200, 0x02000001, 0x800F0000, 0x90E40000, END] and errors is None


def test_defines_ifdef_and_warnings():
    source = """ps_2_0
#define SRC c0
#ifdef TWICE
#define SRC c1
#endif
#if defined(TWICE) && LEVEL >= 2
mov r0, SRC
#elif LEVEL == 1
mov r1, SRC
#else
mov r2, SRC
#endif
mov oC0, r0 // a comment ; and more
"""
    code, errors = D3DXAssembleShader(source, [D3DXMACRO("TWICE"), D3DXMACRO("LEVEL", "2"),
                                               None, D3DXMACRO("IGNORED", "1")], None, 0)
    assert words(code)[1:4] == [0x02000001, 0x800F0000, 0xA0E40001]
    assert errors.GetBufferPointer() == b"(4,15): warning X1519: 'SRC' : macro redefinition\n\0"
    code, errors = D3DXAssembleShader(source, {"LEVEL": "1"}, None, 0)
    assert words(code)[1:4] == [0x02000001, 0x800F0001, 0xA0E40000] and errors is None
    code, _ = D3DXAssembleShader(source, [("LEVEL", "0")], None, 0)
    assert words(code)[1:4] == [0x02000001, 0x800F0002, 0xA0E40000]


def test_function_macros_and_include_interface():
    class Include:
        def __init__(self):
            self.opened = []

        def Open(self, IncludeType, pFileName, pParentData):
            self.opened.append((IncludeType, pFileName))
            return {"lib.inc": b"#define MADD(d, a, b, c) mad d, a, b, c\n"}.get(pFileName)

        def Close(self, pData):
            """Nothing to free: Open returned bytes Python owns."""

    inc = Include()
    code, _ = D3DXAssembleShader(b'vs_2_0\n#include <lib.inc>\ndcl_position v0\n'
                                 b'MADD(oPos, v0, c0, c1)\n', None, inc, 0)
    assert words(code)[4:] == [0x04000004, 0xC00F0000, 0x90E40000, 0xA0E40000, 0xA0E40001, END]
    assert inc.opened == [(1, "lib.inc")]


def test_from_file_names_the_file_and_includes_beside_it(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "body.inc").write_text("mov oC0, c2\nbogus\n")
    main = tmp_path / "sub" / "main.asm"
    main.write_text('ps_2_0\n#include "body.inc"\n')
    with pytest.raises(D3DError) as info:
        D3DXAssembleShaderFromFile(str(main), None, None, 0)
    assert info.value.errors.GetBufferPointer() == \
        b"body.inc(2,1): error X2000: syntax error : unexpected token 'bogus'\n\0"
    (tmp_path / "sub" / "body.inc").write_text("mov oC0, c2\n")
    code, errors = D3DXAssembleShaderFromFile(main, None, None, 0)
    assert words(code) == [0xFFFF0200, 0x02000001, 0x800F0800, 0xA0E40002, END]
    bad = tmp_path / "bad.asm"
    bad.write_text("ps_2_0\nmov r0, q1\n")
    with pytest.raises(D3DError) as info:
        D3DXAssembleShaderFromFile(bad, None, None, 0)
    assert info.value.errors.GetBufferPointer() == \
        f"{bad}(2,9): error X2005: invalid register 'q1'\n\0".encode()
    with pytest.raises(D3DError) as info:
        D3DXAssembleShaderFromFile(tmp_path / "missing.asm", None, None, 0)
    assert info.value.hresult == D3DXERR_INVALIDDATA and info.value.errors is None


def test_null_source_and_constant_brackets():
    with pytest.raises(D3DError) as info:
        D3DXAssembleShader(None, None, None, 0)
    assert info.value.hresult == D3DXERR_INVALIDDATA and info.value.errors is None
    code, _ = D3DXAssembleShader("vs.1.1\ndcl_position v0\nmov DEF2, c[DEF1]\n",
                                 [D3DXMACRO("DEF1", "10 + 15"), D3DXMACRO("DEF2", "r0")], None, 0)
    assert words(code)[4:] == [0x00000001, 0x800F0000, 0xA0E40019, END]
