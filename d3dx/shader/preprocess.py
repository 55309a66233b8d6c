"""The D3DX preprocessor as the assembler uses it: #define, #include, #if and comments.

:func:`preprocess` turns source text into a list of :class:`Line` (text with macros
expanded and comments removed, plus the file name and 1-based line number it came from),
and collects diagnostics in D3DX's format, ``file(line,col): error X1507: ...``. It keeps
the rules a shader author relies on: object-like and function-like ``#define`` (a
redefinition is warning X1519), ``#undef``, ``#include "f"`` / ``<f>`` through the
caller's ID3DXInclude (``Open(IncludeType, pFileName, pParentData)`` returning the bytes)
or, without one, relative to the including file's folder, ``#if`` / ``#ifdef`` /
``#ifndef`` / ``#elif`` / ``#else`` / ``#endif`` with C integer expressions and
``defined``, ``#error`` and ``#pragma`` (ignored); ``//``, ``;`` (assembly) and ``/* */``
comments.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

__all__ = ["Line", "Diagnostics", "preprocess", "D3DXINC_LOCAL", "D3DXINC_SYSTEM"]

D3DXINC_LOCAL, D3DXINC_SYSTEM = 0, 1
_IDENT = re.compile(r"[A-Za-z_]\w*")
_MAX_DEPTH = 32


@dataclass(frozen=True)
class Line:
    """One logical source line after preprocessing."""
    text: str
    file: str
    number: int


class Diagnostics:
    """Errors and warnings in D3DX's text format, in the order they happened."""

    def __init__(self):
        self.lines: list[str] = []
        self.errors = 0

    def error(self, file: str, line: int, col: int, code: str, text: str) -> None:
        self.errors += 1
        self.lines.append(f"{file}({line},{col}): error{' ' + code if code else ''}: {text}")

    def warning(self, file: str, line: int, col: int, code: str, text: str) -> None:
        self.lines.append(f"{file}({line},{col}): warning {code}: {text}")

    def text(self) -> str:
        return "".join(line + "\n" for line in self.lines)


def _strip_comments(text: str) -> str:
    """Remove /* */ (keeping the newlines), // and ; comments; strings are not special."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append("\n" * text.count("\n", i, end))
            i = end
        elif text.startswith("//", i) or text[i] == ";":
            end = text.find("\n", i)
            i = n if end < 0 else end
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


class _Macro:
    def __init__(self, body: str, params: list[str] | None = None):
        self.body, self.params = body, params


def _expand(text: str, macros: dict, depth: int = 0) -> str:
    """Expand macros in text (a macro is not expanded inside its own expansion)."""
    if depth > _MAX_DEPTH:
        return text
    out, i = [], 0
    while True:
        m = _IDENT.search(text, i)
        if m is None:
            out.append(text[i:])
            return "".join(out)
        out.append(text[i:m.start()])
        name, i = m.group(), m.end()
        macro = macros.get(name)
        if macro is None:
            out.append(name)
            continue
        if macro.params is None:
            out.append(_expand(macro.body, {k: v for k, v in macros.items() if k != name},
                               depth + 1))
            continue
        j = i
        while j < len(text) and text[j] in " \t":
            j += 1
        if j >= len(text) or text[j] != "(":
            out.append(name)
            continue
        args, level, start, j = [], 0, j + 1, j + 1
        while j < len(text):
            ch = text[j]
            if ch == "(":
                level += 1
            elif ch == ")" and level == 0:
                break
            elif ch == ")":
                level -= 1
            elif ch == "," and level == 0:
                args.append(text[start:j].strip())
                start = j + 1
            j += 1
        args.append(text[start:j].strip())
        i = j + 1
        values = dict(zip(macro.params, args))
        body = _IDENT.sub(lambda a: values.get(a.group(), a.group()), macro.body)
        out.append(_expand(body, {k: v for k, v in macros.items() if k != name}, depth + 1))


_EXPR_TOKEN = re.compile(r"\s*(0[xX][0-9a-fA-F]+|\d+|[A-Za-z_]\w*|&&|\|\||==|!=|<=|>=|<<|>>|"
                         r"[-+*/%()!~<>&|^?:])")
_BINARY = [("||",), ("&&",), ("|",), ("^",), ("&",), ("==", "!="), ("<", ">", "<=", ">="),
           ("<<", ">>"), ("+", "-"), ("*", "/", "%")]


def _evaluate(expr: str) -> int:
    """A C preprocessor integer expression (identifiers left after expansion are 0)."""
    tokens, pos = [], 0
    expr = expr.strip()
    while pos < len(expr):
        m = _EXPR_TOKEN.match(expr, pos)
        if m is None:
            raise ValueError(f"invalid character in #if expression: {expr[pos:].strip()!r}")
        tokens.append(m.group(1))
        pos = m.end()
        while pos < len(expr) and expr[pos].isspace():
            pos += 1
    at = [0]

    def peek():
        return tokens[at[0]] if at[0] < len(tokens) else None

    def take():
        at[0] += 1
        return tokens[at[0] - 1]

    def unary():
        t = take() if peek() is not None else None
        if t is None:
            raise ValueError("incomplete #if expression")
        if t == "(":
            v = ternary()
            if take() != ")":
                raise ValueError("missing ')' in #if expression")
            return v
        if t in ("!", "-", "+", "~"):
            v = unary()
            return {"!": int(not v), "-": -v, "+": v, "~": ~v}[t]
        if t[0].isdigit():
            return int(t, 0)
        if _IDENT.fullmatch(t):
            return 0
        raise ValueError(f"unexpected {t!r} in #if expression")

    def binary(level):
        if level == len(_BINARY):
            return unary()
        v = binary(level + 1)
        while peek() in _BINARY[level]:
            op, w = take(), binary(level + 1)
            if op in ("/", "%") and w == 0:
                raise ValueError("division by zero in #if expression")
            v = {"||": lambda: int(bool(v or w)), "&&": lambda: int(bool(v and w)),
                 "|": lambda: v | w, "^": lambda: v ^ w, "&": lambda: v & w,
                 "==": lambda: int(v == w), "!=": lambda: int(v != w), "<": lambda: int(v < w),
                 ">": lambda: int(v > w), "<=": lambda: int(v <= w), ">=": lambda: int(v >= w),
                 "<<": lambda: v << w, ">>": lambda: v >> w, "+": lambda: v + w,
                 "-": lambda: v - w, "*": lambda: v * w, "/": lambda: int(v / w),
                 "%": lambda: v - w * int(v / w)}[op]()
        return v

    def ternary():
        v = binary(0)
        if peek() == "?":
            take()
            a = ternary()
            if take() != ":":
                raise ValueError("missing ':' in #if expression")
            b = ternary()
            return a if v else b
        return v

    value = ternary()
    if peek() is not None:
        raise ValueError(f"unexpected {peek()!r} in #if expression")
    return value


def _defined(expr: str, macros: dict) -> str:
    expr = re.sub(r"\bdefined\s*\(\s*([A-Za-z_]\w*)\s*\)",
                  lambda m: "1" if m.group(1) in macros else "0", expr)
    return re.sub(r"\bdefined\s+([A-Za-z_]\w*)", lambda m: "1" if m.group(1) in macros else "0",
                  expr)


def _open_include(include, name: str, system: bool, parent_dir: str | None):
    """The bytes of an #include, through the ID3DXInclude or the file system; None if absent."""
    if include is not None:
        data = include.Open(D3DXINC_SYSTEM if system else D3DXINC_LOCAL, name, None)
        if data is None:
            return None
        if hasattr(data, "GetBufferPointer"):
            data = data.GetBufferPointer()
        if hasattr(include, "Close"):
            include.Close(data)
        return bytes(data) if not isinstance(data, str) else data.encode("latin-1")
    for folder in ([parent_dir] if parent_dir else []) + [os.getcwd()]:
        path = os.path.join(folder, name)
        if os.path.isfile(path):
            with open(path, "rb") as f:
                return f.read()
    return None


def preprocess(source: str, file: str, defines, include, diag: Diagnostics,
               folder: str | None = None) -> list[Line]:
    """Preprocess `source` (from `file`, for messages); lines with their origins."""
    macros = {}
    for name, value in defines:
        macros[name] = _Macro(value if value is not None else "1")
    out: list[Line] = []
    _run(source, file, folder, macros, include, diag, out, 0)
    return out


def _run(source, file, folder, macros, include, diag, out, depth):
    text = _strip_comments(source.replace("\r\n", "\n").replace("\r", "\n"))
    raw = text.split("\n")
    stack: list[list[bool]] = []        # [this branch active, a branch was taken, parent active]
    number = 0
    while number < len(raw):
        line, first = raw[number], number + 1
        while line.endswith("\\") and number + 1 < len(raw):
            number += 1
            line = line[:-1] + raw[number]
        number += 1
        active = all(s[0] for s in stack)
        stripped = line.strip()
        if stripped.startswith("#"):
            col = line.index("#") + 2
            m = re.match(r"#\s*(\w*)\s*(.*)", stripped)
            word, rest = m.group(1), m.group(2).strip()
            if word in ("ifdef", "ifndef", "if"):
                if not active:
                    stack.append([False, True, False])
                    continue
                if word == "if":
                    value = _cond(rest, macros, diag, file, first, col)
                else:
                    value = (rest.split()[0] in macros if rest else False) == (word == "ifdef")
                stack.append([value, value, True])
            elif word in ("elif", "else"):
                if not stack:
                    diag.error(file, first, col, "X1510", f"unexpected #{word}")
                    continue
                top = stack[-1]
                if top[1] or not top[2]:
                    top[0] = False
                else:
                    value = True if word == "else" else _cond(rest, macros, diag, file, first, col)
                    top[0] = top[1] = bool(value)
            elif word == "endif":
                if not stack:
                    diag.error(file, first, col, "X1510", "unexpected #endif")
                else:
                    stack.pop()
            elif not active:
                continue
            elif word == "define":
                m = re.match(r"([A-Za-z_]\w*)(\(([^)]*)\))?\s*(.*)", rest)
                if m is None:
                    diag.error(file, first, col, "X1507", "#define needs a macro name")
                    continue
                name = m.group(1)
                params = [p.strip() for p in m.group(3).split(",")] if m.group(2) else None
                if params == [""]:
                    params = []
                if name in macros:
                    diag.warning(file, first, len(line.rstrip()) + 1, "X1519",
                                 f"'{name}' : macro redefinition")
                macros[name] = _Macro(m.group(4).strip(), params)
            elif word == "undef":
                macros.pop(rest.split()[0] if rest else "", None)
            elif word == "include":
                m = re.match(r'"([^"]*)"|<([^>]*)>', rest)
                if m is None:
                    diag.error(file, first, col, "X1507", "#include expects \"FILENAME\" or <FILENAME>")
                    continue
                name = m.group(1) if m.group(1) is not None else m.group(2)
                data = None if depth >= _MAX_DEPTH else _open_include(include, name,
                                                                      m.group(2) is not None, folder)
                if data is None:
                    diag.error(file, first, line.index(rest[0]) + 1, "X1507",
                               f"failed to open source file: '{name}'")
                    continue
                sub_folder = os.path.dirname(os.path.join(folder, name)) if folder else None
                _run(data.decode("latin-1"), name, sub_folder, macros, include, diag, out, depth + 1)
            elif word == "error":
                diag.error(file, first, col, "", rest)
            elif word in ("pragma", "line", ""):
                continue
            else:
                diag.error(file, first, col, "X1507", f"unknown preprocessor directive '#{word}'")
            continue
        if active and stripped:
            out.append(Line(_expand(line, macros), file, first))
    if stack:
        diag.error(file, len(raw), 1, "X1504", "unexpected end of file in a conditional")


def _cond(rest, macros, diag, file, line, col) -> bool:
    try:
        return bool(_evaluate(_expand(_defined(rest, macros), macros)))
    except ValueError as e:
        diag.error(file, line, col, "X1507", str(e))
        return False
