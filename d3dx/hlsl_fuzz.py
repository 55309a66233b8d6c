"""Robustness fuzzing of the shader front ends: the HLSL preprocessor, lexer, parser and
checker (`D3DXPreprocessShader`, `d3dx.hlsl.front_end`) and the shader assembler
(`D3DXAssembleShader`).

    python3 -m d3dx.hlsl_fuzz [--inputs N] [--seed S] [--timeout 2] [--workers 2]

Like the benchmarks of `pyd3d9.bench` this is measured and printed, not run by the test suite
(tests/hlsl/test_hlsl_fuzz.py keeps a small hypothesis check in CI). Every input is made
from (seed, index) alone, so any input can be made again (`--show INDEX`) and the workers
get only index ranges. The inputs come from five generators:

- ``soup``: random sequences of HLSL tokens, directives at line starts;
- ``grammar``: random programs of a small HLSL grammar (structs, globals, functions,
  statements, expressions, macros), well-formed in syntax, often wrong in types;
- ``mutate``: one to four byte, token or line mutations (insert, delete, swap, duplicate,
  truncate) of a real shader: the HLSL blocks of vkd3d's conformance files, the course
  listings, the shaders of tests/shader_data and the fxc cases of tests/hlsl;
- ``asm``: the same mutations of shader assembly (tests/shader_data/*.asm and the
  disassembly of tests/shader_data/*.bin), fed to D3DXAssembleShader;
- ``stress``: deep nesting and long chains (parentheses, unary operators, blocks, `if`
  chains, macro chains, long expressions, many declarations).

The contract under test: a D3D9-style call either succeeds or raises a `D3DError` that
carries its diagnostic (`HLSLError.errors`, the assembler's `errors`), and `front_end`
returns a result whose failure names at least one error. Anything else is a finding:
``crash`` (any other exception), ``silent`` (a failure without a message), ``hang`` (no
answer within --timeout seconds of CPU time: the worker interrupts itself with SIGPROF, and a
worker that cannot be interrupted is killed).  Times per input are CPU times of the worker,
so that a loaded machine does not make hangs; inputs/s is wall time. Each distinct finding (its kind, exception and innermost d3dx/pyd3d9
frame) is printed with its count and a reproducer shrunk by delta debugging.

Workers are forked processes (default 2, the machine has 2 cores); includes are served from
memory so that no input reads a file.
"""

from __future__ import annotations

import argparse
import ast as pyast
import json
import multiprocessing
import os
import random
import re
import signal
import statistics
import sys
import time
import traceback
from multiprocessing.connection import wait
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHADER_DATA = ROOT / "tests" / "shader_data"
FXC_CASES = ROOT / "tests" / "hlsl" / "hlsl_fxc_cases.py"
VKD3D_TESTS = Path("/work/shared/conformance/vkd3d/tests")
COURSE_LISTINGS = Path("/work/shared/course-listings.md")

GENERATORS = (("soup", 20), ("grammar", 25), ("mutate", 35), ("asm", 15), ("stress", 5))
PROFILES = ("ps_2_0", "vs_2_0", "ps_3_0", "vs_3_0", "ps_2_a", "ps_2_b", "vs_2_a", "vs_1_1",
            "ps_1_1", "ps_1_4", None)


# =========================================================================== the corpus

def vkd3d_blocks(folder: Path) -> list[str]:
    """The HLSL text of every shader, effect and preproc block of the .shader_test files
    (vkd3d's format: `[section]` lines start blocks, `%` lines are comments)."""
    out = []
    for path in sorted(folder.glob("*.shader_test")):
        block, keep = [], False
        for line in path.read_text(encoding="latin-1").splitlines(keepends=True):
            if line.startswith("["):
                if keep and block:
                    out.append("".join(block))
                name = line.strip("[]\r\n ").lower()
                keep = (name.startswith(("vertex shader", "pixel shader", "shader", "effect",
                                         "preproc", "compute shader", "geometry shader",
                                         "hull shader", "domain shader"))
                        and "hex" not in name)
                block = []
            elif keep and not line.startswith("%"):
                block.append(line)
        if keep and block:
            out.append("".join(block))
    return out


def course_listings(path: Path) -> list[str]:
    """The ```hlsl fenced listings of the course text."""
    text = path.read_text(encoding="utf-8", errors="replace")
    return [m.group(1) for m in re.finditer(r"```hlsl\n(.*?)```", text, re.S)]


def fxc_case_sources(path: Path) -> list[str]:
    """The sources of tests/hlsl/hlsl_fxc_cases.py (read as data, not imported)."""
    tree = pyast.parse(path.read_text())
    for node in tree.body:
        if isinstance(node, pyast.Assign) and getattr(node.targets[0], "id", "") == "CASES":
            return [case[0] for case in pyast.literal_eval(node.value)]
    return []


def asm_sources() -> list[str]:
    """Shader assembly: the .asm files and the disassembly of the .bin files."""
    from d3dx import D3DXDisassembleShader
    out = [p.read_text(encoding="latin-1") for p in sorted(SHADER_DATA.glob("*.asm"))]
    for p in sorted(SHADER_DATA.glob("*.bin")):
        try:
            buf = D3DXDisassembleShader(p.read_bytes(), False, None)
        except Exception:                       # noqa: BLE001 - a corpus file, not an input
            continue
        text = bytes(buf.GetBufferPointer()) if hasattr(buf, "GetBufferPointer") else buf
        out.append(text.rstrip(b"\0").decode("latin-1") if isinstance(text, bytes) else str(text))
    return out


class Corpus:
    """The real shaders the mutators start from."""

    def __init__(self, vkd3d: Path | None, listings: Path | None) -> None:
        self.hlsl: list[str] = []
        self.sources: dict[str, int] = {}
        parts = []
        if vkd3d is not None and vkd3d.is_dir():
            parts.append(("vkd3d", vkd3d_blocks(vkd3d)))
        if listings is not None and listings.is_file():
            parts.append(("course", course_listings(listings)))
        parts.append(("shader_data", [p.read_text(encoding="latin-1")
                                      for p in sorted(SHADER_DATA.glob("*.hlsl"))]))
        if FXC_CASES.is_file():
            parts.append(("fxc_cases", fxc_case_sources(FXC_CASES)))
        for name, texts in parts:
            self.sources[name] = len(texts)
            self.hlsl.extend(texts)
        self.asm = asm_sources()
        self.sources["asm"] = len(self.asm)


# =========================================================================== generators

_TYPES = ("float", "float2", "float3", "float4", "half", "half4", "int", "int2", "int4",
          "uint", "bool", "bool2", "float2x2", "float3x3", "float4x4", "float4x3", "float1x4",
          "double", "min16float", "vector", "matrix", "vector<float, 3>", "matrix<float, 2, 3>")
_OBJECTS = ("sampler", "sampler2D", "sampler3D", "samplerCUBE", "sampler1D", "texture",
            "Texture2D", "SamplerState", "string")
_INTRINSICS = ("abs", "all", "any", "clamp", "cos", "cross", "ddx", "degrees", "determinant",
               "distance", "dot", "exp", "exp2", "floor", "frac", "fmod", "isnan", "length",
               "lerp", "lit", "log", "max", "min", "mul", "normalize", "pow", "reflect",
               "refract", "round", "rsqrt", "saturate", "sign", "sin", "sincos", "smoothstep",
               "sqrt", "step", "tex2D", "tex2Dlod", "tex2Dproj", "texCUBE", "tex3D", "tex1D",
               "transpose", "clip", "asfloat", "noise", "D3DCOLORtoUBYTE4", "modf", "ldexp")
_SEMANTICS = ("COLOR", "COLOR0", "COLOR1", "POSITION", "POSITION0", "TEXCOORD0", "TEXCOORD7",
              "TEXCOORD", "NORMAL", "VPOS", "VFACE", "DEPTH", "SV_Target", "SV_Position",
              "PSIZE", "FOG", "BLENDWEIGHT", "TANGENT")
_NAMES = ("a", "b", "c", "x", "y", "i", "s", "t", "v", "main", "f", "g", "S", "T", "tex",
          "samp", "pos", "col", "In", "Out", "m", "n", "k")
_PUNCTS = ("+", "-", "*", "/", "%", "=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=",
           "|=", "^=", "==", "!=", "<", ">", "<=", ">=", "&&", "||", "!", "~", "&", "|",
           "^", "<<", ">>", "++", "--", "?", ":", ";", ",", ".", "(", ")", "[", "]", "{",
           "}", "#", "##", "...", "->", "::", "@", "$", "`", "\\", "'")
_LITERALS = ("0", "1", "2", "3", "-1", "1.0", "0.5", ".5", "1.", "1e3", "1.5e-3", "2.0f",
             "1.0h", "7u", "0x10", "0xffffffff", "0777", "08", "4294967296",
             "99999999999999999999999", "1e39", "1e-50", "1.#INF", "true", "false",
             '"text"', '""', '"unterminated', "'c'", "1L", "0x", "1e", "1.e+")
_KEYWORDS = ("if", "else", "for", "while", "do", "return", "break", "continue", "discard",
             "switch", "case", "default", "struct", "typedef", "static", "const", "uniform",
             "extern", "in", "out", "inout", "row_major", "column_major", "register",
             "packoffset", "sampler_state", "technique", "pass", "compile", "asm", "inline",
             "shared", "volatile", "precise", "void", "true", "false", "[unroll]", "[loop]",
             "[branch]", "[flatten]", "[unroll(4)]", "register(c0)", "register(s1)", "cbuffer",
             "tbuffer", "namespace", "interface", "class")
_DIRECTIVES = ("#define", "#define F(x)", "#define F(x, y) x ## y", "#define S(x) #x",
               "#undef", "#if", "#ifdef", "#ifndef", "#elif", "#else", "#endif",
               "#include", '#include "inc.h"', "#include <inc.h>", '#include "self.h"',
               '#include "missing.h"', "#line", "#line 10", '#line 5 "other.hlsl"',
               "#pragma", "#pragma pack_matrix(row_major)", "#pragma warning(disable: 3206)",
               "#pragma once", "#pragma unknown", "#error", "#error message", "#", "#if 0",
               "#if 1", "#if defined(A) && B > 2", "#if 1 / 0", "#if 1 <<", "# define A 1",
               "#define A", "#define A A", "#define B A B", "#foo", "defined")
_TEXT_BITS = ("\n", "\n", "\n", " ", "\t", "\\\n", "/*", "*/", "//", "/* c */", "\r\n",
              "\x00", "\x7f", "\xff", "\xe9")
ASM_VOCABULARY = ("ps_1_1", "ps_1_4", "ps_2_0", "ps_2_x", "ps_3_0", "vs_1_1", "vs_2_0", "vs_3_0",
              "mov", "add", "mad", "mul", "dp3", "dp4", "rcp", "rsq", "texld", "texldp",
              "texkill", "tex", "texcoord", "phase", "cmp", "cnd", "lrp", "nrm", "pow", "exp",
              "log", "sincos", "if", "else", "endif", "loop", "endloop", "rep", "endrep",
              "break", "break_ne", "call", "callnz", "label", "ret", "setp_gt", "dcl",
              "dcl_2d", "dcl_cube", "dcl_volume", "dcl_texcoord0", "dcl_position", "dcl_color",
              "def", "defi", "defb", "r0", "r1", "r31", "c0", "c255", "c256", "v0", "v10",
              "t0", "t8", "s0", "s16", "oC0", "oC4", "oDepth", "oPos", "oT0", "oD0", "o0",
              "i0", "b0", "p0", "aL", "a0", "a0.x", "vFace", "vPos", ".x", ".xyzw", ".wzyx",
              ".rgba", ".q", "_sat", "_pp", "_centroid", "_x2", "_d8", "_bx2", "_dz", "-",
              "+", "1-", "abs", "!", ",", ",", "[", "]", "(", ")", "0", "1", "-1", "0.5",
              "1e40", "255", "0x3f800000", "true", "false", "//", ";", "/*", "*/", "\n", "\n",
              "\n", "#define", "#if", "#endif", "#include", "#line", "#error")


def token_soup(rng: random.Random) -> str:
    pools = (_TYPES, _OBJECTS, _INTRINSICS, _SEMANTICS, _NAMES, _PUNCTS, _PUNCTS, _LITERALS,
             _KEYWORDS, _TEXT_BITS)
    out = []
    for _ in range(rng.randint(1, rng.choice((8, 40, 200)))):
        if (not out or out[-1].endswith("\n")) and rng.random() < 0.15:
            out.append(rng.choice(_DIRECTIVES))
        else:
            out.append(rng.choice(rng.choice(pools)))
        out.append(rng.choice((" ", " ", " ", "", "\n")))
    return "".join(out)


class _Grammar:
    """Random programs of a small HLSL grammar; `depth` bounds expression nesting."""

    def __init__(self, rng: random.Random) -> None:
        self.rng = rng
        self.structs: list[str] = []
        self.vars = list(_NAMES[:6])

    def type_(self) -> str:
        r = self.rng
        if self.structs and r.random() < 0.15:
            return r.choice(self.structs)
        return r.choice(_TYPES if r.random() < 0.9 else _OBJECTS)

    def expr(self, depth: int = 0) -> str:
        r = self.rng
        if depth > 4 or r.random() < 0.3:
            return r.choice(self.vars) if r.random() < 0.6 else r.choice(_LITERALS[:24])
        k = r.randrange(10)
        e = lambda: self.expr(depth + 1)            # noqa: E731
        if k == 0:
            return f"{e()} {r.choice(('+', '-', '*', '/', '%', '<', '==', '&&', '||', '&', '|', '^', '<<', '>='))} {e()}"
        if k == 1:
            return f"{r.choice(('-', '!', '~', '+', '++', '--'))}{e()}"
        if k == 2:
            args = ", ".join(e() for _ in range(r.randint(0, 4)))
            return f"{r.choice(_INTRINSICS)}({args})"
        if k == 3:
            args = ", ".join(e() for _ in range(r.randint(1, 4)))
            return f"{r.choice(_TYPES[:18])}({args})"
        if k == 4:
            return f"({e()}).{r.choice(('x', 'xy', 'xyz', 'rgba', 'w', 'xx', 'zyx', '_m00', '_11_22', 'q', 'member'))}"
        if k == 5:
            return f"{e()}[{e()}]"
        if k == 6:
            return f"{e()} ? {e()} : {e()}"
        if k == 7:
            return f"({self.type_()}){e()}"
        if k == 8:
            return f"{r.choice(self.vars)} {r.choice(('=', '+=', '*=', '-=', '/=', '%='))} {e()}"
        return f"({e()}, {e()})" if r.random() < 0.3 else f"{r.choice(self.vars)}{r.choice(('++', '--'))}"

    def stmt(self, depth: int = 0) -> str:
        r = self.rng
        k = r.randrange(12) if depth < 3 else r.randrange(4)
        if k == 0:
            name = r.choice(_NAMES)
            self.vars.append(name)
            init = f" = {self.expr()}" if r.random() < 0.7 else ""
            arr = f"[{r.randint(0, 4)}]" if r.random() < 0.1 else ""
            return f"{r.choice(('', '', 'const ', 'static ', 'uniform '))}{self.type_()} {name}{arr}{init};"
        if k in (1, 2):
            return f"{self.expr()};"
        if k == 3:
            return f"return {self.expr()};" if r.random() < 0.8 else "return;"
        if k == 4:
            tail = f" else {self.stmt(depth + 1)}" if r.random() < 0.4 else ""
            return f"{r.choice(('', '[branch] ', '[flatten] '))}if ({self.expr()}) {self.stmt(depth + 1)}{tail}"
        if k == 5:
            return (f"{r.choice(('', '[unroll] ', '[loop] ', '[unroll(2)] '))}for (int i = 0; "
                    f"i < {r.randint(0, 5)}; i++) {self.stmt(depth + 1)}")
        if k == 6:
            return f"while ({self.expr()}) {self.stmt(depth + 1)}"
        if k == 7:
            return f"do {self.stmt(depth + 1)} while ({self.expr()});"
        if k == 8:
            return "{ " + " ".join(self.stmt(depth + 1) for _ in range(r.randint(0, 4))) + " }"
        if k == 9:
            cases = " ".join(f"case {r.randint(0, 3)}: {self.stmt(depth + 1)} break;"
                             for _ in range(r.randint(0, 3)))
            return f"switch ({self.expr()}) {{ {cases} default: break; }}"
        if k == 10:
            return r.choice(("discard;", "break;", "continue;", ";", "clip(-1);"))
        return f"{self.type_()} {r.choice(_NAMES)} = {{ {self.expr()}, {self.expr()} }};"

    def function(self) -> str:
        r = self.rng
        params = []
        for _ in range(r.randint(0, 3)):
            name = r.choice(_NAMES)
            self.vars.append(name)
            sem = f" : {r.choice(_SEMANTICS)}" if r.random() < 0.5 else ""
            params.append(f"{r.choice(('', 'in ', 'out ', 'inout ', 'uniform '))}{self.type_()} {name}{sem}")
        body = " ".join(self.stmt() for _ in range(r.randint(0, 6)))
        name = "main" if r.random() < 0.6 else r.choice(_NAMES)
        sem = f" : {r.choice(_SEMANTICS)}" if r.random() < 0.7 else ""
        return f"{self.type_() if r.random() < 0.9 else 'void'} {name}({', '.join(params)}){sem}\n{{\n{body}\n}}\n"

    def top(self) -> str:
        r = self.rng
        k = r.randrange(6)
        if k == 0:
            name = r.choice(("S", "T", "VS_OUT", "Light"))
            members = " ".join(f"{self.type_()} {r.choice(_NAMES)}"
                               f"{' : ' + r.choice(_SEMANTICS) if r.random() < 0.4 else ''};"
                               for _ in range(r.randint(0, 4)))
            self.structs.append(name)
            return f"struct {name} {{ {members} }};\n"
        if k == 1:
            name = r.choice(_NAMES)
            self.vars.append(name)
            reg = f" : register({r.choice('csbit')}{r.randint(0, 300)})" if r.random() < 0.3 else ""
            init = f" = {self.expr()}" if r.random() < 0.3 else ""
            return f"{r.choice(('', 'uniform ', 'static ', 'const ', 'extern ', 'row_major '))}{self.type_()} {name}{reg}{init};\n"
        if k == 2:
            return f"{r.choice(_DIRECTIVES[:4])} {r.choice(_NAMES)} {self.expr()}\n"
        if k == 3:
            return f"#if {r.randint(0, 1)}\n{self.function()}#else\n{self.top()}#endif\n"
        if k == 4:
            return f"typedef {self.type_()} {r.choice(('T', 'U', 'real'))};\n"
        return self.function()

    def program(self) -> str:
        return "".join(self.top() for _ in range(self.rng.randint(1, 6)))


def grammar_program(rng: random.Random) -> str:
    return _Grammar(rng).program()


def stress(rng: random.Random) -> str:
    """Deep nesting and long repetition.  Nesting goes past fxc's limits (PARSER_STACK);
    lengths stay where a front end that takes time linear in its input needs well under a
    second, so that an input over --timeout is work that grows faster than the input."""
    n = rng.choice((50, 200, 500, 1000))
    k = rng.randrange(9)
    head, tail = "float4 main() : COLOR {\n", "\n}\n"
    if k == 0:
        return f"{head}return {'(' * n}1{')' * n};{tail}"
    if k == 1:
        return f"{head}return {rng.choice(('-', '!', '~', '+')) * n}1;{tail}"
    if k == 2:
        return f"{head}{'{' * n}return 1;{'}' * n}{tail}"
    if k == 3:
        return f"{head}float a = 0;\n{'if (a) ' * n}a = 1;\nreturn a;{tail}"
    if k == 4:
        depth = min(n.bit_length(), 10)                    # 2**depth terms
        defs = "".join(f"#define M{i} M{i + 1} + M{i + 1}\n" for i in range(depth))
        return f"{defs}#define M{depth} 1\n{head}return M0;{tail}"
    if k == 5:
        return f"{head}float a = 1;\nreturn {' + '.join(['a'] * n)};{tail}"
    if k == 6:
        return head + "".join(f"float v{i} = {i};\n" for i in range(n)) + "return v0;" + tail
    if k == 7:
        return f"{'#if 1' + chr(10)}" * min(n, 500) + f"{head}return 1;{tail}" + "#endif\n" * min(n, 500)
    return f"{head}float a = 1;\nreturn {'a = ' * n}1;{tail}"


_PIECES = re.compile(r"\s+|\w+|[^\w\s]")


def mutate(text: str, rng: random.Random, vocabulary) -> str:
    """One to four random mutations of `text`: bytes, tokens or lines."""
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(12)
        n = len(text)
        if op == 0 and n:                                   # delete a byte range
            i = rng.randrange(n)
            text = text[:i] + text[i + rng.choice((1, 1, 2, 5, 20)):]
        elif op == 1:                                       # insert a byte
            i = rng.randint(0, n)
            c = chr(rng.randrange(256)) if rng.random() < 0.5 else rng.choice(
                "{}()[];,.#\"'\\/*\n<>=+-:?!&|^~%@$0123456789xe")
            text = text[:i] + c + text[i:]
        elif op == 2 and n:                                 # flip a byte
            i = rng.randrange(n)
            text = text[:i] + chr(ord(text[i]) ^ (1 << rng.randrange(7))) + text[i + 1:]
        elif op == 3 and n:                                 # duplicate a range
            i = rng.randrange(n)
            j = min(n, i + rng.randint(1, 80))
            text = text[:j] + text[i:j] + text[j:]
        elif op == 4 and n:                                 # truncate
            text = text[:rng.randrange(n)]
        elif op in (5, 6, 7, 8, 9):                         # token operations
            pieces = _PIECES.findall(text)
            if not pieces:
                pieces = [""]
            i = rng.randrange(len(pieces))
            if op == 5:
                del pieces[i]
            elif op == 6:
                pieces.insert(i, rng.choice(vocabulary) + rng.choice((" ", "", "\n")))
            elif op == 7:
                j = rng.randrange(len(pieces))
                pieces[i], pieces[j] = pieces[j], pieces[i]
            elif op == 8:
                pieces.insert(i, pieces[rng.randrange(len(pieces))])
            else:
                pieces.insert(i, rng.choice(pieces))
                del pieces[rng.randrange(len(pieces))]
            text = "".join(pieces)
        else:                                               # line operations
            lines = text.split("\n")
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            if op == 10:
                lines.insert(i, lines[j])
            elif len(lines) > 1:
                lines[i], lines[j] = lines[j], lines[i]
                if rng.random() < 0.5:
                    del lines[i]
            text = "\n".join(lines)
    return text


HLSL_VOCABULARY = (_TYPES + _OBJECTS + _INTRINSICS + _SEMANTICS + _NAMES + _PUNCTS
                    + _LITERALS + _KEYWORDS + _DIRECTIVES + _TEXT_BITS)


def make_input(seed: int, index: int, corpus: Corpus) -> tuple[str, str]:
    """(generator, text) of input `index`: the same for the same seed and corpus."""
    rng = random.Random(f"hlsl-fuzz/{seed}/{index}")
    names = [g for g, _ in GENERATORS]
    gen = rng.choices(names, weights=[w for _, w in GENERATORS])[0]
    if gen == "soup":
        return gen, token_soup(rng)
    if gen == "grammar":
        text = grammar_program(rng)
        return gen, mutate(text, rng, HLSL_VOCABULARY) if rng.random() < 0.2 else text
    if gen == "asm":
        return gen, mutate(rng.choice(corpus.asm), rng, ASM_VOCABULARY)
    if gen == "stress":
        return gen, stress(rng)
    return gen, mutate(rng.choice(corpus.hlsl), rng, HLSL_VOCABULARY)


# =========================================================================== one input

class _Timeout(BaseException):
    """Raised by SIGPROF in the middle of an input (a BaseException: `except Exception`
    in the code under test must not swallow it)."""


class MemoryInclude:
    """ID3DXInclude over a few files held in memory: a header, a self-including one, none
    other (so `#include` in an input never reads the disk)."""

    FILES = {"inc.h": b"#define INC 1\nfloat4 inc_colour;\n", "self.h": b'#include "self.h"\n'}

    def Open(self, IncludeType, pFileName, pParentData):
        """HRESULT Open(D3DXINCLUDE_TYPE IncludeType, LPCSTR pFileName, LPCVOID pParentData,
        LPCVOID* ppData, UINT* pBytes); Python: the file's bytes, None when absent."""
        return self.FILES.get(pFileName)

    def Close(self, pData):
        """HRESULT Close(LPCVOID pData); Python: nothing to release, returns 0."""
        return 0


def _where(exc: BaseException) -> str:
    """Where a finding happened, for its signature: the innermost project frame, except for
    recursion and hangs, whose innermost frame is wherever the limit struck."""
    if isinstance(exc, (RecursionError, _Timeout)):
        return "?"
    return _frame_of(exc)


def _frame_of(exc: BaseException) -> str:
    """The innermost frame of the traceback inside this project (file:line function)."""
    where = "?"
    for fs in traceback.extract_tb(exc.__traceback__):
        path = fs.filename.replace(os.sep, "/")
        if "/d3dx/" in path or ("/pyd3d9/" in path and "/bench/" not in path):
            tail = path.split("/d3dx/")[-1] if "/d3dx/" in path else path.split("/pyd3d9/")[-1]
            where = f"{'d3dx' if '/d3dx/' in path else 'pyd3d9'}/{tail}:{fs.lineno} {fs.name}"
    return where


def run_input(gen: str, text: str, index: int) -> tuple[str, str | None]:
    """(outcome, finding signature or None); outcome 'accepted' or 'refused' when the
    contract held, else the finding's kind."""
    from pyd3d9.errors import D3DError
    from d3dx import D3DXAssembleShader, D3DXPreprocessShader
    from d3dx.hlsl import front_end
    from d3dx.hlsl.diagnostics import HLSLError
    rng = random.Random(index)
    data = text.encode("latin-1", "replace") if rng.random() < 0.2 else text
    include = MemoryInclude()
    defines = [("A", "1"), ("B", "3")] if rng.random() < 0.3 else None
    stage = "D3DXAssembleShader" if gen == "asm" else "D3DXPreprocessShader"
    try:
        if gen == "asm":
            try:
                D3DXAssembleShader(data, defines, include, rng.choice((0, 0, 2)))
                return "accepted", None
            except D3DError as e:
                if not getattr(e, "errors", None):
                    return "silent", f"silent {stage}: {type(e).__name__} without errors"
                return "refused", None
        refused = False
        try:
            D3DXPreprocessShader(data, defines, include)
        except HLSLError as e:
            if not e.errors:
                return "silent", f"silent {stage}: HLSLError without errors"
            refused = True
        stage = "front_end"
        result = front_end(data, defines, include, "main", rng.choice(PROFILES))
        if not result.ok and not result.diagnostics.errors:
            return "silent", "silent front_end: failed without an error message"
        return ("accepted" if result.ok and not refused else "refused"), None
    except _Timeout as e:
        return "hang", f"hang {stage}"
    except D3DError as e:
        return "silent", f"silent {stage}: {type(e).__name__} at {_where(e)}: {str(e)[:80]}"
    except Exception as e:                                    # noqa: BLE001 - the finding
        return "crash", f"crash {stage}: {type(e).__name__} at {_where(e)}"


def _alarm(signum, frame):
    raise _Timeout()


def timed_run(gen: str, text: str, index: int, timeout: float):
    """run_input under a timer of `timeout` seconds of CPU time: (outcome, signature, CPU
    seconds).  CPU time, not wall time: on a loaded machine a worker waits for a core."""
    signal.setitimer(signal.ITIMER_PROF, timeout)
    t0 = time.process_time()
    try:
        outcome, sig = run_input(gen, text, index)
    except _Timeout:                              # the alarm rang between two statements
        outcome, sig = "hang", "hang outside the front end"
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
    return outcome, sig, time.process_time() - t0


# =========================================================================== the pool

def _worker(conn, slot, status, seed, corpus, timeout):
    signal.signal(signal.SIGPROF, _alarm)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 1000))
    while True:
        job = conn.recv()
        if job is None:
            return
        start, end = job
        times, counts, findings = [], {}, []
        for index in range(start, end):
            status[2 * slot] = index
            status[2 * slot + 1] = time.monotonic()
            gen, text = make_input(seed, index, corpus)
            outcome, sig, dt = timed_run(gen, text, index, timeout)
            status[2 * slot + 1] = 0.0
            times.append(dt)
            counts[(gen, outcome)] = counts.get((gen, outcome), 0) + 1
            if sig is not None:
                findings.append((index, gen, sig, len(text)))
        conn.send((start, end, times, counts, findings))


class _Slot:
    def __init__(self, ctx, k, status, seed, corpus, timeout):
        self.parent, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker, args=(child, k, status, seed, corpus, timeout),
                                daemon=True)
        self.proc.start()
        child.close()
        self.job = None


def campaign(args, corpus: Corpus):
    """Run inputs [0, args.inputs) on args.workers processes; returns the statistics."""
    ctx = multiprocessing.get_context("fork")
    status = ctx.Array("d", 2 * args.workers, lock=False)
    pending = [(s, min(s + args.chunk, args.inputs)) for s in range(0, args.inputs, args.chunk)]
    slots = [_Slot(ctx, k, status, args.seed, corpus, args.timeout) for k in range(args.workers)]
    times, counts, findings = [], {}, []
    hard_limit = args.timeout * 10 + 30          # wall time: the machine may be loaded
    t0 = last_print = time.monotonic()
    done = 0
    while pending or any(s.job for s in slots):
        for s in slots:
            if s.job is None and pending:
                s.job = pending.pop(0)
                s.parent.send(s.job)
        ready = wait([s.parent for s in slots if s.job], timeout=0.5)
        for s in slots:
            if s.parent in ready:
                try:
                    start, end, t, c, f = s.parent.recv()
                except EOFError:
                    continue
                times.extend(t)
                for key, n in c.items():
                    counts[key] = counts.get(key, 0) + n
                findings.extend(f)
                done += end - start
                s.job = None
        for k, s in enumerate(slots):           # a worker stuck past the alarm: kill it
            began = status[2 * k + 1]
            dead = not s.proc.is_alive()
            if s.job and (dead or (began and time.monotonic() - began > hard_limit)):
                index = int(status[2 * k])
                s.proc.kill()
                s.proc.join()
                gen, text = make_input(args.seed, index, corpus)
                kind = "crash" if dead else "hang"
                findings.append((index, gen, f"{kind}: the worker {'died' if dead else 'could not be interrupted'}", len(text)))
                counts[(gen, kind)] = counts.get((gen, kind), 0) + 1
                times.append(time.monotonic() - began if began else 0.0)
                done += index + 1 - s.job[0]
                if index + 1 < s.job[1]:
                    pending.insert(0, (index + 1, s.job[1]))
                status[2 * k + 1] = 0.0
                slots[k] = _Slot(ctx, k, status, args.seed, corpus, args.timeout)
        now = time.monotonic()
        if now - last_print > 15:
            last_print = now
            print(f"  {done}/{args.inputs} inputs, {done / (now - t0):.0f}/s, "
                  f"{len(findings)} findings", flush=True)
    for s in slots:
        s.parent.send(None)
        s.proc.join(timeout=5)
    return time.monotonic() - t0, times, counts, findings


# =========================================================================== shrinking

def _signature(gen: str, text: str, index: int, timeout: float) -> str | None:
    return timed_run(gen, text, index, timeout)[1]


def shrink(gen: str, text: str, index: int, sig: str, timeout: float, budget: float) -> str:
    """Delta debugging: drop chunks of lines, then of characters, while the same finding
    stays; stops after `budget` seconds."""
    deadline = time.monotonic() + budget

    def keeps(candidate: str) -> bool:
        return time.monotonic() < deadline and _signature(gen, candidate, index, timeout) == sig

    for split in (lambda s: s.splitlines(keepends=True), list):
        parts = split(text)
        size = max(1, len(parts) // 2)
        while size >= 1 and time.monotonic() < deadline:
            i, changed = 0, False
            while i < len(parts):
                candidate = parts[:i] + parts[i + size:]
                if candidate and keeps("".join(candidate)):
                    parts, changed = candidate, True
                else:
                    i += size
            if not changed:
                size //= 2
        text = "".join(parts)
    return text


def _shrink_child(conn, gen, text, index, sig, timeout, budget):
    signal.signal(signal.SIGPROF, _alarm)
    conn.send(shrink(gen, text, index, sig, timeout, budget))


def shrink_isolated(gen, text, index, sig, timeout, budget) -> str:
    """shrink() in a child process (a finding may kill or hang the interpreter)."""
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe()
    p = ctx.Process(target=_shrink_child, args=(child, gen, text, index, sig, timeout, budget))
    p.start()
    got = text
    if parent.poll(budget + timeout * 3 + 5):
        try:
            got = parent.recv()
        except EOFError:            # the child died before answering: keep the input as it is
            got = text
    p.kill()
    p.join()
    return got


# =========================================================================== report

def report(args, corpus, elapsed, times, counts, findings) -> dict:
    n = len(times)
    print(f"\ninputs: {n} in {elapsed:.1f} s ({n / elapsed:.1f} inputs/s, {args.workers} "
          f"workers, seed {args.seed}); corpus: "
          + ", ".join(f"{k} {v}" for k, v in corpus.sources.items()))
    per_gen = {}
    for (gen, outcome), k in sorted(counts.items()):
        per_gen.setdefault(gen, {})[outcome] = k
    for gen, c in per_gen.items():
        print(f"  {gen:8s} {sum(c.values()):7d}: " + ", ".join(f"{o} {k}" for o, k in sorted(c.items())))
    ordered = sorted(times)
    worst = max(range(n), key=times.__getitem__) if n else None
    summary = {"inputs": n, "seconds": round(elapsed, 1), "inputs_per_s": round(n / elapsed, 1),
               "median_ms": round(statistics.median(ordered) * 1e3, 2) if n else None,
               "p99_ms": round(ordered[int(n * 0.99)] * 1e3, 1) if n else None,
               "worst_ms": round(ordered[-1] * 1e3, 1) if n else None,
               "crashes": sum(k for (g, o), k in counts.items() if o == "crash"),
               "silent": sum(k for (g, o), k in counts.items() if o == "silent"),
               "hangs": sum(k for (g, o), k in counts.items() if o == "hang"),
               "per_generator": per_gen}
    if n:
        print(f"time per input: median {summary['median_ms']} ms, p99 {summary['p99_ms']} ms, "
              f"worst {summary['worst_ms']} ms")
    print(f"findings: {summary['crashes']} crashes, {summary['silent']} silent failures, "
          f"{summary['hangs']} hangs")
    groups: dict[str, list] = {}
    for f in findings:
        groups.setdefault(f[2], []).append(f)
    summary["findings"] = []
    for sig, items in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        index, gen, _, _ = min(items, key=lambda f: f[3])
        _, text = make_input(args.seed, index, corpus)
        small = text if args.no_shrink or sig.endswith("could not be interrupted") \
            or sig.endswith("died") else shrink_isolated(gen, text, index, sig, args.timeout,
                                                         args.shrink_budget)
        shown = repr(small) if len(small) <= 600 else f"{small[:300]!r} ... {small[-200:]!r}"
        print(f"\n[{len(items)}x] {sig}\n  input {index} ({gen}); reproducer ({len(small)} chars):"
              f"\n  {shown}")
        summary["findings"].append({"signature": sig, "count": len(items), "index": index,
                                    "generator": gen, "reproducer": small})
    return summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m d3dx.hlsl_fuzz",
                                 description="Fuzz the HLSL front end and the shader assembler.")
    ap.add_argument("--inputs", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=2.0, help="seconds per input (a hang)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=250, help="inputs a worker takes at a time")
    ap.add_argument("--vkd3d", type=Path, default=VKD3D_TESTS)
    ap.add_argument("--listings", type=Path, default=COURSE_LISTINGS)
    ap.add_argument("--shrink-budget", type=float, default=30.0, help="seconds per finding")
    ap.add_argument("--no-shrink", action="store_true")
    ap.add_argument("--json", type=Path, help="write the figures and findings here")
    ap.add_argument("--show", type=int, metavar="INDEX", help="print one input and its outcome")
    args = ap.parse_args(argv)
    corpus = Corpus(args.vkd3d, args.listings)
    if args.show is not None:
        signal.signal(signal.SIGPROF, _alarm)
        gen, text = make_input(args.seed, args.show, corpus)
        outcome, sig, dt = timed_run(gen, text, args.show, args.timeout)
        print(f"input {args.show} ({gen}, {len(text)} chars): {outcome} in {dt * 1e3:.1f} ms"
              f"{'; ' + sig if sig else ''}\n{text}")
        return 0
    elapsed, times, counts, findings = campaign(args, corpus)
    summary = report(args, corpus, elapsed, times, counts, findings)
    if args.json:
        args.json.write_text(json.dumps(summary, indent=1))
    return 1 if summary["findings"] else 0


if __name__ == "__main__":
    sys.exit(main())
