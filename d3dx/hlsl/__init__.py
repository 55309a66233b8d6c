"""The HLSL compiler's front end: preprocessor -> lexer -> parser -> checker.

Each stage is a module that can be used and tested alone (docs/hlsl-compiler.md):
`preprocessor` (tokens of the lexer, directives carried out), `lexer` (tokens with positions),
`parser` (the syntax tree of `ast`), `checker` (names, `types`, `intrinsics`, fxc's rules).
:func:`front_end` runs them in order on one source text.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import ast
from .checker import check
from .diagnostics import CompileError, Diagnostics, MEMORY
from .limits import deep_recursion
from .parser import parse
from .preprocessor import D3DXPreprocessShader, Preprocessor, _as_text

__all__ = ["D3DXPreprocessShader", "FrontEndResult", "front_end"]


@dataclass(frozen=True)
class FrontEndResult:
    """The typed program (None when a stage failed) and every message of the run."""

    program: ast.Program | None
    diagnostics: Diagnostics

    @property
    def ok(self) -> bool:
        return self.program is not None


def front_end(source, pDefines=None, pInclude=None, entry: str | None = None,
              profile: str | None = None, file: str = MEMORY, majority: str | None = None,
              diagnostics: Diagnostics | None = None) -> FrontEndResult:
    """Preprocess, parse and check `source` (str or bytes).  A stage that records an error
    stops the run there, as fxc does; the messages are in the result's diagnostics.
    `majority` ('row_major' / 'column_major') is the default matrix packing (the
    D3DXSHADER_PACKMATRIX_* flags); `diagnostics` an existing list to add to.  Nesting
    deeper than the stages can follow is fxc's `memory exhausted` (d3dx/hlsl/limits.py)."""
    diag = diagnostics if diagnostics is not None else Diagnostics()
    pp = Preprocessor(diag, pDefines, pInclude)
    try:
        with deep_recursion():
            tokens = pp.run(_as_text(source), file)
            if diag.errors:
                return FrontEndResult(None, diag)
            program = parse(tokens, diag, pp.eof)
            return FrontEndResult(check(program, diag, profile, entry, majority), diag)
    except CompileError:
        return FrontEndResult(None, diag)
    except RecursionError:                  # nesting beyond what the stages can follow
        diag.error(None, "memory exhausted", None)
        return FrontEndResult(None, diag)
