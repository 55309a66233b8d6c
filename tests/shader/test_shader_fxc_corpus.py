"""pyd3d9 and d3dx against Microsoft's own tools, on the corpus in tests/shader_data.

Each ``NAME.bin`` there was written by Microsoft's d3dx9_43 / D3DCompiler_43 under Wine
(the fxc-oracle tool): compiled from ``*.hlsl`` (vs_1_1 ... ps_3_0; the ps_1_x compiler is
gone from that DLL, so the ps_1_x samples are assembled from ``NAME.asm``), with
``NAME.txt`` its D3DXDisassembleShader text and ``NAME.constants`` the oracle's listing of
its ID3DXConstantTable. The checks:

- the decoder accepts every program (the compiler emits only valid code);
- D3DXDisassembleShader writes the same text as Microsoft's, header, slot count and all;
- D3DXAssembleShader of that text gives Microsoft's tokens (the CTAB comment aside, which
  the assembler never writes);
- the constant table reads the same descriptions and defaults as Microsoft's.
"""

from __future__ import annotations

import struct
from pathlib import Path

import pytest

from d3dx import (D3DXAssembleShader, D3DXDisassembleShader, D3DXGetShaderConstantTable,
                  D3DXGetShaderVersion)
from pyd3d9.errors import D3DError
from pyd3d9.shader import decode_program

DATA = Path(__file__).resolve().parent.parent / "shader_data"
NAMES = sorted(p.stem for p in DATA.glob("*.bin"))

REGSETS = {0: "BOOL", 1: "INT4", 2: "FLOAT4", 3: "SAMPLER"}
CLASSES = {0: "SCALAR", 1: "VECTOR", 2: "MATRIX_ROWS", 3: "MATRIX_COLUMNS", 4: "OBJECT",
           5: "STRUCT"}
TYPES = {0: "VOID", 1: "BOOL", 2: "INT", 3: "FLOAT", 10: "SAMPLER", 11: "SAMPLER1D",
         12: "SAMPLER2D", 13: "SAMPLER3D", 14: "SAMPLERCUBE"}


def test_the_corpus_covers_every_version():
    profiles = {decode_program(struct.unpack(f"<{len(b) // 4}I", b)).profile
                for b in (DATA.joinpath(f"{n}.bin").read_bytes() for n in NAMES)}
    assert profiles == {"vs_1_1", "vs_2_0", "vs_2_x", "vs_3_0", "ps_1_1", "ps_1_4", "ps_2_0",
                        "ps_2_x", "ps_3_0"}


@pytest.mark.parametrize("name", NAMES)
def test_disassembly_is_microsofts_text(name):
    text = D3DXDisassembleShader(DATA.joinpath(f"{name}.bin").read_bytes(), False, None)
    raw = text.GetBufferPointer()
    assert raw.endswith(b"\0")
    assert raw[:-1].decode() == DATA.joinpath(f"{name}.txt").read_text()


def _without_comments(words: list[int]) -> list[int]:
    out, i = [words[0]], 1
    while i < len(words):
        if words[i] & 0xFFFF == 0xFFFE and not words[i] & 0x80000000:
            i += 1 + (words[i] >> 16 & 0x7FFF)
            continue
        out.append(words[i])
        i += 1
    return out


@pytest.mark.parametrize("name", NAMES)
def test_assembling_the_listing_gives_microsofts_tokens(name):
    code, errors = D3DXAssembleShader(DATA.joinpath(f"{name}.txt").read_text(), None, None, 0)
    raw = DATA.joinpath(f"{name}.bin").read_bytes()
    expected = _without_comments(list(struct.unpack(f"<{len(raw) // 4}I", raw)))
    mine = list(struct.unpack(f"<{code.GetBufferSize() // 4}I", code.GetBufferPointer()))
    assert mine == expected and errors is None


def _listing(table, handle, prefix, defaults, out):
    d = table.GetConstantDesc(handle)[0]
    line = (f"{prefix}{d.Name} regset={REGSETS[d.RegisterSet]} index={d.RegisterIndex} "
            f"count={d.RegisterCount} class={CLASSES[d.Class]} type={TYPES[d.Type]} "
            f"rows={d.Rows} columns={d.Columns} elements={d.Elements}")
    if d.StructMembers:
        line += f" members={d.StructMembers}"
    line += f" bytes={d.Bytes}"
    if d.DefaultValue is not None and defaults:
        per = 1 if d.RegisterSet == 0 else 4
        values = struct.unpack(f"<{d.RegisterCount * per}{'f' if d.RegisterSet == 2 else 'i'}",
                               d.DefaultValue)
        line += " default=" + "".join(("" if j == 0 else "," if j % per else ";")
                                      + (f"{v:.9g}" if d.RegisterSet == 2 else str(v))
                                      for j, v in enumerate(values))
    out.append(line)
    defaults = defaults and d.DefaultValue is not None
    for e in range(max(d.Elements, 1) if d.StructMembers else 0):
        element = table.GetConstantElement(handle, e) if d.Elements > 1 else handle
        name = f"{prefix}{d.Name}[{e}]." if d.Elements > 1 else f"{prefix}{d.Name}."
        for k in range(d.StructMembers):
            _listing(table, table.GetConstant(element, k), name, defaults, out)


@pytest.mark.parametrize("name", NAMES)
def test_constant_table_matches_microsofts(name):
    data = DATA.joinpath(f"{name}.bin").read_bytes()
    version = D3DXGetShaderVersion(data)
    kind = "vs" if version >> 16 == 0xFFFE else "ps"
    out = [f"version {kind}_{version >> 8 & 0xFF}_{version & 0xFF}"]
    try:
        table = D3DXGetShaderConstantTable(data)
    except D3DError as e:
        out.append(f"no constant table (hr=0x{e.hresult:08x})")
    else:
        desc = table.GetDesc()
        out += [f"creator {desc.Creator}", f"constants {desc.Constants}"]
        for k in range(desc.Constants):
            _listing(table, table.GetConstant(None, k), "", True, out)
    assert out == DATA.joinpath(f"{name}.constants").read_text().splitlines()
