"""D3DXGetShaderVersion / Size / FindShaderComment and the semantics queries.

Expected values are read off the corpus listings in tests/shader_data (the dcl lines and
the output registers each program writes, in program order).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from d3dx import (D3DXFindShaderComment, D3DXGetShaderConstantTable, D3DXGetShaderInputSemantics,
                  D3DXGetShaderOutputSemantics, D3DXGetShaderSize, D3DXGetShaderVersion)
from pyd3d9.errors import InvalidCallError

DATA = Path(__file__).resolve().parent.parent / "shader_data"
POSITION, BLENDINDICES, NORMAL, PSIZE, TEXCOORD, COLOR, FOG, DEPTH = 0, 2, 3, 4, 5, 10, 11, 12


def data(name: str) -> bytes:
    return DATA.joinpath(f"{name}.bin").read_bytes()


@pytest.mark.parametrize("name,inputs,outputs", [
    ("vs20_basic", [(POSITION, 0), (NORMAL, 0), (TEXCOORD, 0)],
     [(POSITION, 0), (COLOR, 0), (TEXCOORD, 0)]),
    ("vs20_flow", [(POSITION, 0), (BLENDINDICES, 0)], [(POSITION, 0), (FOG, 0), (COLOR, 1)]),
    ("vs30_flow", [(POSITION, 0), (BLENDINDICES, 0)], [(POSITION, 0), (FOG, 0), (COLOR, 1)]),
    ("ps20_tex", [(TEXCOORD, 0), (TEXCOORD, 1), (COLOR, 0)], [(COLOR, 0)]),
    ("ps20_asm", [(TEXCOORD, 0), (TEXCOORD, 1), (COLOR, 0)], [(COLOR, 0), (DEPTH, 0)]),
    ("ps30_flow", [(TEXCOORD, 0), (TEXCOORD, 3)], [(COLOR, 0)]),
    ("ps11_asm", [(TEXCOORD, 0), (TEXCOORD, 1), (TEXCOORD, 2), (COLOR, 0)], [(COLOR, 0)]),
])
def test_semantics(name, inputs, outputs):
    got_in = D3DXGetShaderInputSemantics(data(name))
    got_out = D3DXGetShaderOutputSemantics(data(name))
    assert [(s.Usage, s.UsageIndex) for s in got_in] == inputs
    assert [(s.Usage, s.UsageIndex) for s in got_out] == outputs


def test_version_size_and_comments():
    raw = data("vs20_basic")
    assert D3DXGetShaderVersion(raw) == 0xFFFE0200
    assert D3DXGetShaderSize(raw) == len(raw) == 508
    assert D3DXGetShaderSize(raw + b"\x01\x02\x03\x04") == 508      # words after the end
    assert D3DXGetShaderVersion(None) == 0 and D3DXGetShaderSize(None) == 0
    ctab = D3DXFindShaderComment(raw, 0x42415443)
    assert ctab == D3DXGetShaderConstantTable(raw).GetBufferPointer()
    assert D3DXFindShaderComment(raw, 0x47554244) is None          # no 'DBUG' block
    with pytest.raises(InvalidCallError):
        D3DXGetShaderInputSemantics(None)
