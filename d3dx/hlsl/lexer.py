"""HLSL tokens with their source positions.

The lexer turns one file's text into tokens; the preprocessor runs on these tokens and hands
the expanded list to the parser, so every token the parser sees still names the file, line
and column it came from.  Backslash-newline splices are removed first (a token may span
them) while positions stay those of the original text.  Comments count as white space; a
block comment that spans lines does not end a directive line, as in C.

An identifier may hold `::` between its parts or before it (`a::b`, `::a`, `k::1x`): fxc's
preprocessor and compiler read that as one name (`undeclared identifier 'a::b'`).

A token records whether it starts a line (`bol`, for directives) and whether white space came
before it (`space`, for the text D3DXPreprocessShader writes and for function-like macros).
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

from .diagnostics import Diagnostics, SourceLocation

__all__ = ["Token", "tokenize", "int_value", "KEYWORDS", "IDENT", "KEYWORD", "INT", "FLOAT", "STRING",
           "PUNCT", "OTHER", "EOF"]

IDENT, KEYWORD, INT, FLOAT, STRING, PUNCT, OTHER, EOF = (
    "ident", "keyword", "int", "float", "string", "punct", "other", "eof")

#: Reserved words of the SM1-3 language and of effect files (state names are not reserved).
KEYWORDS = frozenset("""
    bool break column_major compile const continue discard do double else extern false float
    for half if in inline inout int matrix out pass pixelshader return row_major sampler
    sampler1D sampler2D sampler3D samplerCUBE sampler_state shared static string struct
    technique texture texture1D texture2D texture3D textureCUBE true typedef uniform uint
    vector vertexshader void volatile while register packoffset switch case default asm
""".split())


@dataclass(frozen=True)
class Token:
    """One token: its kind, its text as written, where it starts."""

    kind: str
    text: str
    loc: SourceLocation
    bol: bool = False
    space: bool = False

    def is_(self, text: str) -> bool:
        """True for the punctuator or keyword `text` (identifiers never match a keyword)."""
        return self.text == text and self.kind in (PUNCT, KEYWORD)

    def __repr__(self) -> str:
        return f"Token({self.kind}, {self.text!r}, {self.loc.line}:{self.loc.column})"


_PUNCTS = sorted("""
    <<= >>= ... ## += -= *= /= %= &= |= ^= <<  >> == != <= >= && || ++ -- -> ::
    + - * / % & | ^ ~ ! = < > ? : ; , . ( ) [ ] { } #
""".split(), key=len, reverse=True)

_TOKEN = re.compile(r"""
    (?P<ws>[ \t\r\f\v]+)
  | (?P<nl>\n)
  | (?P<lc>//[^\n]*)
  | (?P<bc>/\*.*?(?:\*/|\Z))
  | (?P<float>(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?[hHfFlL]?|\d+[eE][+-]?\d+[hHfFlL]?)
  | (?P<int>0[xX][0-9a-fA-F]+[uUlL]*|0[0-7]*[uUlL]*|[1-9]\d*[uUlL]*)
  | (?P<ident>(?:::)?[A-Za-z_]\w*(?:::\w+)*)
  | (?P<string>"(?:[^"\\\n]|\\.)*")
  | (?P<punct>""" + "|".join(re.escape(p) for p in _PUNCTS) + r""")
  | (?P<other>.)
""", re.S | re.X)


def int_value(text: str) -> int:
    """The value of an INT token: hex after `0x`, octal after a leading 0, else decimal.

    An octal literal ends at its first digit that is not octal (`08` is the tokens `0` and
    `8`, `0779` is `077` and `9`), as in fxc, so the token's digits always fit its base."""
    digits = text.rstrip("uUlL")
    if digits[:2] in ("0x", "0X"):
        return int(digits[2:], 16)
    if len(digits) > 1 and digits[0] == "0":
        return int(digits, 8)
    return int(digits)


class _Splices:
    """Maps offsets in the spliced text back to (line, column) of the original text."""

    def __init__(self, text: str) -> None:
        pieces, self.starts, self.shift = [], [0], [0]
        pos = 0
        removed = 0
        for m in re.finditer(r"\\\r?\n", text):
            pieces.append(text[pos:m.start()])
            removed += m.end() - m.start()
            self.starts.append(m.start() - (removed - (m.end() - m.start())))
            self.shift.append(removed)
            pos = m.end()
        pieces.append(text[pos:])
        self.text = "".join(pieces)
        self.original = text
        self.line_starts = [0] + [m.end() for m in re.finditer(r"\n", text)]

    def position(self, offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(self.starts, offset) - 1
        orig = offset + self.shift[i]
        line = bisect.bisect_right(self.line_starts, orig)
        return line, orig - self.line_starts[line - 1] + 1


def tokenize(text: str, file: str = "memory", diagnostics: Diagnostics | None = None,
             first_line: int = 1) -> list[Token]:
    """The tokens of `text` (no EOF token); `first_line` numbers the first line.

    An unterminated block comment is fxc's error X1001, recorded at the end of the file."""
    sp = _Splices(text)
    out: list[Token] = []
    bol, space = True, False
    for m in _TOKEN.finditer(sp.text):
        kind = m.lastgroup
        if kind == "ws" or kind == "lc":
            space = True
            continue
        if kind == "nl":
            bol, space = True, False
            continue
        if kind == "bc":
            if (not m.group().endswith("*/") or len(m.group()) < 4) and diagnostics is not None:
                eof = SourceLocation(file, text.count("\n") + first_line,
                                     len(text) - text.rfind("\n"))
                diagnostics.error("X1001", "comment continues past end of file", eof)
            space = True
            continue
        line, col = sp.position(m.start())
        loc = SourceLocation(file, line + first_line - 1, col)
        word = m.group()
        if kind == "ident" and word in KEYWORDS:
            kind = KEYWORD
        out.append(Token(kind, word, loc, bol, space))
        bol, space = False, False
    return out
