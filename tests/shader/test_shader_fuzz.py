"""Mutated real shaders: decoding and disassembling either work or raise ShaderError.

Bit flips, random words and dropped words in the fxc corpus must never reach a Python
error from inside the decoder, the validator, the CTAB reader or the disassembler.
"""

from __future__ import annotations

import random
import struct
from pathlib import Path

from d3dx import D3DXDisassembleShader
from pyd3d9.shader import ShaderError, decode_program

DATA = Path(__file__).resolve().parent.parent / "shader_data"


def test_mutations_decode_or_raise_shader_error():
    corpus = [list(struct.unpack(f"<{len(b) // 4}I", b))
              for b in (p.read_bytes() for p in sorted(DATA.glob("*.bin")))]
    rng = random.Random(20261219)
    outcomes = {"valid": 0, "refused": 0}
    for _ in range(600):
        words = list(rng.choice(corpus))
        for _ in range(rng.randint(1, 4)):
            k, mode = rng.randrange(len(words)), rng.random()
            if mode < 0.5:
                words[k] ^= 1 << rng.randrange(32)
            elif mode < 0.8:
                words[k] = rng.getrandbits(32)
            elif len(words) > 1:
                del words[k]
        try:
            decode_program(words)
            D3DXDisassembleShader(words, False, None)
            outcomes["valid"] += 1
        except ShaderError as e:
            assert 0 <= e.offset <= len(words) and e.rule
            outcomes["refused"] += 1
    assert outcomes["valid"] > 40 and outcomes["refused"] > 200, outcomes
