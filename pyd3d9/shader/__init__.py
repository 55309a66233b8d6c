"""Shader bytecode as data: the decoder, the validator and the decoded program.

``CreateVertexShader`` / ``CreatePixelShader`` hand the token stream to
:func:`decode_program`, which walks it once (:mod:`.decode`), checks the per-version rules
(:mod:`.validate`, with the instruction table of :mod:`.opcodes` and the register files of
:mod:`.registers`) and returns an immutable :class:`~.program.Program`. The devices read
that program (REF interprets it one invocation at a time; HAL translates it to numpy), and
d3dx's assembler, disassembler and D3DXGetShader* helpers read and write the same records.
Broken bytecode raises :class:`ShaderError`, a D3DERR_INVALIDCALL that names the token
offset and the rule. The program layout is described in docs/shader-programs.md.
"""

from .constants import ShaderConstants
from .decode import decode_program, version_of
from .failure import ShaderError
from .program import (Comment, Declaration, DstParam, Instruction, Program, RelativeAddress,
                      SrcParam)
from .registers import Limits

__all__ = ["decode_program", "version_of", "ShaderError", "Program", "Instruction",
           "DstParam", "SrcParam", "RelativeAddress", "Declaration", "Comment", "Limits", "ShaderConstants"]
