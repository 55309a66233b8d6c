"""The decoder on hand-built token streams: every field, and the exact error for broken ones.

The tokens are written out by hand from the bit layout (shader-bytecode facts §2): an
instruction token is opcode | control << 16 | length << 24 | predicated << 28 |
co-issue << 30; a parameter is 0x80000000 | type bits (28-30, 11-12) | index, with the
write mask (16-19), result modifiers (20-23) and shift (24-27) of a destination or the
swizzle (16-23) and modifier (24-27) of a source.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.shader import (Declaration, DstParam, RelativeAddress, ShaderError, SrcParam,
                           decode_program)

END = 0x0000FFFF

VS30 = [
    0xFFFE0300,
    0x0200001F, 0x80000000, 0x900F0000,            # dcl_position v0
    0x0200001F, 0x80010005, 0x900F0001,            # dcl_texcoord1 v1
    0x0200001F, 0x80000000, 0xE00F0000,            # dcl_position o0
    0x0002FFFE, 0x54584554, 0x00000042,            # a 'TEXT' comment of 2 words
    0x03000001, 0x80130000, 0xA0392003, 0xB0000000,  # mov_sat r0.xy, c3[a0.x].yzwx
    0x0301005E, 0xB0011000, 0x90000000, 0xA0550000,  # setp_gt p0.x, v0.x, c0.y
    0x14000002, 0x80080001, 0xBD001000, 0x9CE40001, 0xA0E40001,  # (!p0.x) add r1.w, -v1_abs, c1
    0x02000001, 0xE00F0000, 0x80E40000,            # mov o0, r0
    END, 0x12345678,                               # words after the end are not the shader's
]


def test_vs_3_0_fields():
    p = decode_program(np.array(VS30, np.uint32))
    assert (p.kind, p.version, p.profile, p.version_token) == ("vs", (3, 0), "vs_3_0", 0xFFFE0300)
    assert len(p.tokens) == 4 * (len(VS30) - 1)
    assert [i.name for i in p.instructions] == ["dcl", "dcl", "dcl", "mov", "setp_gt", "add",
                                                "mov"]
    assert [i.offset for i in p.instructions] == [1, 4, 7, 13, 17, 21, 26]
    dcl = p.instructions[1]
    assert dcl.dcl == Declaration(5, 1, None, 0x80010005)
    assert dcl.dst == DstParam(1, 1, 0xF)
    mov = p.instructions[3]
    assert mov.dst == DstParam(0, 0, 0b0011, saturate=True)
    assert mov.srcs == (SrcParam(2, 3, (1, 2, 3, 0), 0, RelativeAddress(3, 0, 0)),)
    setp = p.instructions[4]
    assert (setp.opcode, setp.control) == (94, 1)
    assert setp.dst == DstParam(19, 0, 0b0001)
    assert setp.srcs == (SrcParam(1, 0, (0, 0, 0, 0)), SrcParam(2, 0, (1, 1, 1, 1)))
    add = p.instructions[5]
    assert add.predicate == SrcParam(19, 0, (0, 0, 0, 0), 13)
    assert add.dst == DstParam(0, 1, 0b1000)
    assert add.srcs == (SrcParam(1, 1, (0, 1, 2, 3), 12), SrcParam(2, 1))
    assert [(c.offset, c.fourcc, c.data) for c in p.comments] == \
        [(10, "TEXT", bytes.fromhex("5445585442000000"))]
    assert p.inputs == ((1, 0, 0, 0, 0xF), (1, 1, 5, 1, 0xF))
    assert p.outputs == ((6, 0, 0, 0, 0xF),)
    assert p.reads == {(2, 3), (1, 0), (2, 0), (19, 0), (1, 1), (2, 1), (0, 0)}
    assert p.writes == {(0, 0), (19, 0), (0, 1), (6, 0)}
    assert p.slots == 1 + 1 + 2 + 1          # a predicated add takes one slot more


PS11 = [
    0xFFFF0101,
    0x00000051, 0xA00F0000, 0x3F800000, 0x3F000000, 0x00000000, 0xBF800000,  # def c0, 1, .5, 0, -1
    0x00000042, 0xB00F0000,                          # tex t0
    0x00000005, 0x810F0000, 0xB0E40000, 0x90E40000,  # mul_x2 r0, t0, v0
    0x40000002, 0x80180000, 0xB6FF0000, 0xA2E40000,  # + add_sat r0.w, 1-t0.w, c0_bias
    0x00000004, 0x8F070001, 0xB1E40000, 0xA0AA0000, 0x80E40000,  # mad_d2 r1.xyz, -t0, c0.z, r0
    END,
]


def test_ps_1_1_fields():
    p = decode_program(PS11)
    assert p.profile == "ps_1_1"
    assert [i.name for i in p.instructions] == ["def", "tex", "mul", "add", "mad"]
    assert p.float_defs == ((0, (1.0, 0.5, 0.0, -1.0)),)
    assert p.instructions[1].dst == DstParam(3, 0, 0xF) and p.instructions[1].srcs == ()
    assert p.instructions[2].dst == DstParam(0, 0, 0xF, shift=1)
    add = p.instructions[3]
    assert add.coissue and add.dst == DstParam(0, 0, 0b1000, saturate=True)
    assert add.srcs == (SrcParam(3, 0, (3, 3, 3, 3), 6), SrcParam(2, 0, (0, 1, 2, 3), 2))
    assert p.instructions[4].dst == DstParam(0, 1, 0b0111, shift=-1)
    assert p.instructions[4].srcs[0] == SrcParam(3, 0, (0, 1, 2, 3), 1)
    assert p.samplers == ((0, 0),)                 # tex t0 samples stage 0; type unknown
    assert p.inputs == ((1, 0, None, 0, 0xF), (3, 0, None, 0, 0xF))
    assert p.outputs == ((0, 0, None, 0, 0xF),)   # r0 is the colour of ps_1_x
    assert p.slots == 1 + 1 + 1                    # the co-issued add takes no slot


def test_defi_defb_sampler_dcl_and_labels_in_vs_3_0():
    tokens = [0xFFFE0300,
              0x05000030, 0xF00F0002, 3, 0xFFFFFFFF, 7, 0,        # defi i2, 3, -1, 7, 0
              0x0200002F, 0xE00F0801, 1,                          # defb b1, true
              0x0200001F, 0x90000000, 0xA00F0803,                 # dcl_2d s3
              0x0200001A, 0xA0E41001, 0xE0E40801,                 # callnz l1, b1
              0x0000001C,                                         # ret
              0x0100001E, 0xA0E41001,                             # label l1
              0x0000001C, END]                                    # ret
    p = decode_program(tokens)
    assert p.int_defs == ((2, (3, -1, 7, 0)),)
    assert p.bool_defs == ((1, True),)
    assert p.samplers == ((3, 2),)
    assert p.instructions[2].dcl == Declaration(None, 0, 2, 0x90000000)
    assert p.labels == ((1, 5),)
    assert p.instructions[3].srcs == (SrcParam(18, 1), SrcParam(14, 1))


def _fails(tokens, offset, rule, kind=None):
    with pytest.raises(ShaderError) as info:
        decode_program(tokens, kind, "test")
    assert isinstance(info.value, InvalidCallError)
    assert (info.value.offset, info.value.rule) == (offset, rule), str(info.value)
    assert info.value.hresult == 0x8876086C
    assert f"token {offset}" in str(info.value)


DCL_V0 = [0x0200001F, 0x80000000, 0x900F0000]


@pytest.mark.parametrize("tokens,offset,rule", [
    ([], 0, "the stream is empty (no version token)"),
    ([0xFFFE0400, END], 0, "not a Direct3D 9 hardware shader version token (vs 1_1, 2_0, 2_x, "
                           "3_0; ps 1_1-1_4, 2_0, 2_x, 3_0)"),
    ([0xFFFE02FF, END], 0, "not a Direct3D 9 hardware shader version token (vs 1_1, 2_0, 2_x, "
                           "3_0; ps 1_1-1_4, 2_0, 2_x, 3_0)"),
    ([0xFFFE0200] + DCL_V0, 4, "the stream has no end token 0x0000FFFF"),
    ([0xFFFE0200, 0x00000063, END], 1, "unknown opcode 99"),
    ([0xFFFE0200, 0x0300005F, 0x800F0000, 0x90E40000, 0xA0E40000, END], 1,
     "texldl is not an instruction of vs_2_0"),
    ([0xFFFE0200] + DCL_V0 + [0x01000001, 0x800F0000, 0x90E40000, END], 4,
     "the length field says 1 tokens, the operands of mov take 2"),
    ([0xFFFE0200] + DCL_V0 + [0x02000001, 0x800F0000, 0x10E40000, END], 6,
     "source parameter token must have bit 31 set"),
    ([0xFFFE0200, 0x0005FFFE, 1, 2], 1, "the comment's 5 payload DWORDs run past the stream's end"),
    ([0xFFFE0200, 0x800F0000, END], 1, "a parameter token (bit 31 set) where an instruction token "
                                       "belongs"),
    ([0xFFFE0200] + DCL_V0 + [0x12000001, 0x800F0000, 0xB0001000, 0x90E40000, END], 4,
     "predication is not available in vs_2_0"),
    ([0xFFFF0200, 0x42000001, 0x800F0000, 0xA0E40000, END], 1,
     "co-issue (bit 30) exists only in ps_1_x"),
    ([0xFFFE0201, 0x02070029, 0xA0E40000, 0xA0E40001, END], 1,
     "comparison 7 is not one of 1-6 (gt eq ge lt ne le)"),
    ([0xFFFF0101, 0x01000001, 0x800F0000, 0xA0E40000, END], 1,
     "an SM1 instruction token has no length field (bits 27-24 must be 0)"),
    ([0xFFFE0200, 0x02000001, 0x808F0000, 0xA0E40000, END], 2, "unknown result modifier bits 0x8"),
    ([0xFFFE0200, 0x02000001, 0x800F0000, 0xAEE40000, END], 3, "unknown source modifier 14"),
    ([0xFFFE0200, 0x02000001, 0x800F0000], 1,
     "the stream ends inside this instruction (expected source parameter)"),
])
def test_broken_streams(tokens, offset, rule):
    _fails(tokens, offset, rule)


@pytest.mark.parametrize("tokens,offset,rule", [
    ([0xFFFE0200, 0x02000001, 0x800F000C, 0xA0E40000, END], 1,
     "mov: r12 is out of range: vs_2_0 has 12 r# registers"),
    ([0xFFFE0300, 0x02000001, 0x800F0020, 0xA0E40000, END], 1,
     "mov: r32 is out of range: vs_3_0 has 32 r# registers"),
    ([0xFFFF0200, 0x02000001, 0x800F0000, 0xA0E40020, END], 1,
     "mov: c32 is out of range: ps_2_0 has 32 c# registers"),
    ([0xFFFE0200] + DCL_V0 + [0x03000001, 0x800F0000, 0x90E42000, 0xB0000000, END], 4,
     "mov: v# cannot be relatively addressed as a source in vs_2_0"),
    ([0xFFFE0200, 0x02000001, 0x800F0000, 0x90E40000, END], 1,
     "mov: v0 is read but not declared (dcl)"),
    ([0xFFFE0200, 0x02000001, 0x801F0000, 0xA0E40000, END], 1,
     "mov: _sat is not available in vs_2_0"),
    ([0xFFFE0200, 0x02000001, 0x80000000, 0xA0E40000, END], 1, "mov: the write mask is empty"),
    ([0xFFFE0200, 0x02000001, 0x900F0000, 0xA0E40000, END], 1,
     "mov: register type 1 (v0) cannot be a destination in vs_2_0"),
    ([0xFFFE0200, 0x02000001, 0xB00F0000, 0xA0E40000, END], 1,
     "mov: a0 is written by mov in vs_1_1 and by mova from vs_2_0 on"),
    ([0xFFFE0101, 0x00000001, 0xB0030000, 0xA0E40000, END], 1, "mov: vs_1_1 has only a0.x"),
    ([0xFFFF0300, 0x0200001F, 0x80000000, 0x900F1000, END], 1,
     "dcl: vPos is declared with the mask .x, .y or .xy"),
    ([0xFFFE0200, 0x0000002A, END], 1, "else: else without an open if"),
    ([0xFFFE0200, 0x01000026, 0xF0E40000, 0x0000002B, END], 3, "endif: endif without an open if"),
    ([0xFFFE0200, 0x01000026, 0xF0E40000, END], 1, "rep: this rep block is never closed"),
    ([0xFFFE0201, 0x0000002C, END], 1, "break: break outside a loop or rep block"),
    ([0xFFFE0200, 0x01000019, 0xA0E41000, 0x0000001C, END], 1, "call: label l0 is not defined"),
    ([0xFFFE0200, 0x0100001E, 0xA0E41000, 0x0000001C, END], 1,
     "label: a label must follow a ret (subroutines come after the main code)"),
    ([0xFFFE0200, 0x0000001C, 0x02000001, 0x800F0000, 0xA0E40000, END], 2,
     "mov: after a ret that ends a function only a label may follow"),
    ([0xFFFE0200, 0x01000026, 0xF0E40000, 0x01000026, 0xF0E40000, 0x00000027, 0x00000027, END], 3,
     "rep: loop/rep blocks nest at most 1 deep in vs_2_0"),
    ([0xFFFE0200, 0x02000001, 0x800F0000, 0xA0E40000] + DCL_V0 + [END], 4,
     "dcl: dcl and def instructions must come before the shader's code"),
    ([0xFFFE0200] + DCL_V0 + DCL_V0 + [END], 4, "dcl: v0 is declared twice"),
    ([0xFFFE0200, 0x05000051, 0xA00F0000, 0, 0, 0, 0, 0x05000051, 0xA00F0000, 0, 0, 0, 0, END], 7,
     "def: c0 is defined twice"),
    ([0xFFFF0200, 0x0200001F, 0xA8000000, 0xA00F0800, END], 1,
     "dcl: sampler texture type 5 is not 2d (2), cube (3) or volume (4)"),
    ([0xFFFF0200, 0x03000042, 0x800F0000, 0xB0E40000, 0xA0E40800, END], 1,
     "texld: t0 is read but not declared (dcl)"),
    ([0xFFFF0200, 0x0200001F, 0x80000000, 0xB00F0000,
      0x03000042, 0x800F0000, 0xB0E40000, 0xA0E40800, END], 4,
     "texld: s0 is read but not declared (dcl)"),
    ([0xFFFF0200, 0x0200001F, 0x80000000, 0xB00F0000,
      0x03000042, 0x800F0000, 0xB0E40000, 0xB0E40000, END], 4, "texld: operand 2 must be s#"),
    ([0xFFFF0101, 0x00000001, 0x800F0000, 0x90E40000, 0x00000042, 0xB00F0000, END], 4,
     "tex: texture instructions must come before arithmetic instructions"),
    ([0xFFFF0101, 0x40000001, 0x800F0000, 0x90E40000, END], 1,
     "mov: a co-issued instruction must follow an arithmetic instruction"),
    ([0xFFFF0104, 0x0000FFFD, 0x0000FFFD, END], 2, "phase: ps_1_4 has at most one phase instruction"),
    ([0xFFFF0101] + [0x00000001, 0x800F0000, 0x90E40000] * 9 + [END], 25,
     "mov: ps_1_1 allows 4 texture and 8 arithmetic instruction slots; this makes 0 and 9"),
    ([0xFFFF0104, 0x00000001, 0x800F0000, 0xB9E40000, END], 1,
     "mov: _dz and _dw apply only to texld and texcrd sources"),
    ([0xFFFF0200, 0x02000001, 0x800F0000, 0xA4E40000, END], 1,
     "mov: source modifier 4 is not available on c0 in ps_2_0"),
    ([0xFFFF0200, 0x02000001, 0x820F0000, 0xA0E40000, END], 1,
     "mov: a result shift (_x2, _d2 ...) is available only in ps_1_x"),
])
def test_rule_violations(tokens, offset, rule):
    _fails(tokens, offset, rule)


def test_kind_must_match_and_limits_come_from_the_caller():
    _fails([0xFFFF0200, END], 0, "a ps version token where a vs shader is expected", kind="vs")
    from pyd3d9.shader import Limits
    ps2x = [0xFFFF0201] + [0x02000001, 0x800F0000, 0xA0E40000] * 3 + [END]
    assert decode_program(ps2x, limits=Limits(ps2x_slots=3)).slots == 3
    with pytest.raises(ShaderError) as info:
        decode_program(ps2x, limits=Limits(ps2x_slots=2))
    assert (info.value.offset, info.value.rule) == \
        (7, "mov: ps_2_x allows 2 instruction slots; this makes 3")
