"""Assemble / decode / disassemble round trips over random valid instructions (hypothesis).

Each example is a short program of random arithmetic instructions with random registers,
write masks, swizzles and modifiers the version allows. The checks: the decoded fields are
the ones written in the text; disassembling and assembling again gives the same tokens;
the second listing equals the first.
"""

from __future__ import annotations

import struct

from hypothesis import given, settings
from hypothesis import strategies as st

from d3dx import D3DXAssembleShader, D3DXDisassembleShader
from pyd3d9.shader import decode_program

VERSIONS = {"vs_1_1": ("vs", (1, 1)), "vs_2_0": ("vs", (2, 0)), "vs_3_0": ("vs", (3, 0)),
            "ps_2_0": ("ps", (2, 0)), "ps_3_0": ("ps", (3, 0)), "ps_1_4": ("ps", (1, 4))}
ARITH = {"mov": 1, "add": 2, "mul": 2, "mad": 3, "dp3": 2, "dp4": 2}
MASKS = ["x", "y", "z", "w", "xy", "xz", "yw", "xyz", "xzw", "yzw", ""]
LETTERS = "xyzw"


@st.composite
def programs(draw):
    profile = draw(st.sampled_from(sorted(VERSIONS)))
    kind, version = VERSIONS[profile]
    temps = {"vs_1_1": 12, "vs_2_0": 12, "vs_3_0": 32, "ps_2_0": 12, "ps_3_0": 32,
             "ps_1_4": 6}[profile]
    consts = 8 if profile == "ps_1_4" else 32 if kind == "ps" else 256
    lines = [profile]
    if kind == "vs":
        lines.append("dcl_position v0")
    elif version >= (2, 0):
        lines.append("dcl_texcoord v0" if version >= (3, 0) else "dcl v0")
    expected = []
    for _ in range(draw(st.integers(1, 6))):
        name = draw(st.sampled_from(sorted(ARITH)))
        mask = draw(st.sampled_from(MASKS))
        dst_index = draw(st.integers(0, temps - 1))
        sat = draw(st.booleans()) and (kind == "ps" or version >= (3, 0))
        pp = draw(st.booleans()) and kind == "ps" and version >= (2, 0)
        shift = draw(st.sampled_from(["", "_x2", "_d2"])) if kind == "ps" and version < (2, 0) \
            else ""
        sources, fields = [], []
        for _ in range(ARITH[name]):
            reg = draw(st.sampled_from(["r", "c", "v"]))
            index = {"r": draw(st.integers(0, temps - 1)), "c": draw(st.integers(0, consts - 1)),
                     "v": 0}[reg]
            swizzle = tuple(draw(st.lists(st.integers(0, 3), min_size=4, max_size=4)))
            negate = draw(st.booleans())
            text = ("-" if negate else "") + f"{reg}{index}" + "." + \
                "".join(LETTERS[c] for c in swizzle)
            sources.append(text)
            fields.append(({"r": 0, "c": 2, "v": 1}[reg], index, swizzle, 1 if negate else 0))
        mnemonic = name + shift + ("_sat" if sat else "") + ("_pp" if pp else "")
        lines.append(f"{mnemonic} r{dst_index}{'.' + mask if mask else ''}, " + ", ".join(sources))
        bits = sum(1 << LETTERS.index(ch) for ch in mask) if mask else 0xF
        expected.append((name, dst_index, bits, sat, pp, {"": 0, "_x2": 1, "_d2": -1}[shift],
                         fields))
    return "\n".join(lines) + "\n", expected


def _words(buffer) -> list[int]:
    raw = buffer.GetBufferPointer()
    return list(struct.unpack(f"<{len(raw) // 4}I", raw))


@settings(max_examples=60)
@given(programs())
def test_round_trip(example):
    source, expected = example
    code, errors = D3DXAssembleShader(source, None, None, 0)
    assert errors is None
    program = decode_program(_words(code))
    arithmetic = [i for i in program.instructions if i.opcode != 31]
    assert len(arithmetic) == len(expected)
    for ins, (name, dst, mask, sat, pp, shift, fields) in zip(arithmetic, expected):
        assert ins.name == name
        assert (ins.dst.type, ins.dst.index, ins.dst.mask) == (0, dst, mask)
        assert (ins.dst.saturate, ins.dst.partial_precision, ins.dst.shift) == (sat, pp, shift)
        assert [(s.type, s.index, s.swizzle, s.modifier) for s in ins.srcs] == fields
    listing = D3DXDisassembleShader(code, False, None).GetBufferPointer()[:-1].decode()
    again, _ = D3DXAssembleShader(listing, None, None, 0)
    assert _words(again) == _words(code)
    assert D3DXDisassembleShader(again, False, None).GetBufferPointer()[:-1].decode() == listing


COMPARE = ["gt", "eq", "ge", "lt", "ne", "le"]


@st.composite
def sm3_programs(draw):
    """ps_3_0 / vs_3_0 code with samplers, comparisons, predication, loops and aL."""
    kind = draw(st.sampled_from(["vs", "ps"]))
    samplers = 4 if kind == "vs" else 16
    stage = draw(st.integers(0, samplers - 1))
    texture = draw(st.sampled_from(["2d", "cube", "volume"]))
    lines = [f"{kind}_3_0", "defi i0, 3, 0, 1, 0", "dcl_texcoord1 v1",
             f"dcl_{texture} s{stage}"]
    if kind == "vs":
        lines.append("dcl_position o0")
    depth = 0
    for _ in range(draw(st.integers(1, 10))):
        choice = draw(st.integers(0, 6))
        a, b = draw(st.integers(0, 31)), draw(st.integers(0, 31))
        if choice == 0:
            lines.append(f"texldl r{a}, v1, s{stage}")
        elif choice == 1:
            lines.append(f"if_{draw(st.sampled_from(COMPARE))} r{a}.x, c{b}.y")
            depth += 1
        elif choice == 2 and depth:
            lines.append("endif")
            depth -= 1
        elif choice == 3:
            lines.append(f"setp_{draw(st.sampled_from(COMPARE))} p0, r{a}, c{b}")
            lines.append(f"({draw(st.sampled_from(['', '!']))}p0.{draw(st.sampled_from('xyzw'))})"
                         f" mad r{b}, r{a}, c{a}, -r{b}_abs.wzyx")
        elif choice == 4:
            indexed = f"c{b}[aL]" if kind == "vs" else "v1[aL]"   # ps_3_0 indexes v# only
            lines += ["loop aL, i0", f"add r{a}, r{a}, {indexed}", "endloop"]
        elif choice == 5:
            lines.append(f"sincos r{a}.xy, r{b}.w")
        else:
            lines.append(f"nrm_{'pp' if kind == 'ps' else 'sat'} r{a}.xyz, r{b}")
    lines += ["endif"] * depth
    lines.append("mov o0, r0" if kind == "vs" else "mov oC0, r0")
    return "\n".join(lines) + "\n"


@settings(max_examples=40)
@given(sm3_programs())
def test_sm3_round_trip(source):
    code, errors = D3DXAssembleShader(source, None, None, 0)
    assert errors is None
    listing = D3DXDisassembleShader(code, False, None).GetBufferPointer()[:-1].decode()
    again, _ = D3DXAssembleShader(listing, None, None, 0)
    assert _words(again) == _words(code)
    body = [line.strip() for line in listing.splitlines()[1:] if line.strip()
            and not line.startswith("//")]
    assert len(body) == len(source.splitlines()) - 1
