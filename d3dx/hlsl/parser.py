"""Recursive-descent parser: preprocessed tokens to the syntax tree of :mod:`d3dx.hlsl.ast`.

HLSL, like C, needs to know which identifiers name types (`(S)x` is a cast, `(s)` a
parenthesised name; `S a;` a declaration).  The parser keeps a scoped table of type names: the
built-in ones, structs and typedefs.  An identifier that is neither a type nor followed by
something an expression allows, where a declaration must start (`s_output2 i`), is fxc's
`X3000: unrecognized identifier`.  Names of variables and functions are not resolved here;
that is the checker's job.

Like fxc, the parser stops at the first syntax error (`X3000: syntax error: unexpected token
'}'`, or `unexpected end of file` at the end).  Expression precedence and associativity are
C's; assignment and `?:` group to the right.

fxc's parser is an LR parser with a stack of 200 entries that cannot grow: nesting deeper than
that (about 190 parentheses, 97 blocks, 48 nested `if`s) fails with `memory exhausted` at the
token that overflowed it.  `Parser.depth` counts the entries fxc's stack would hold (see
`Parser.push`, d3dx/hlsl/limits.py and docs/hlsl-compiler.md "Limits"), which also bounds
the recursion of this parser and of the stages after it.
"""

from __future__ import annotations

import re

from . import ast as A
from .diagnostics import Diagnostics, SourceLocation
from .lexer import EOF, FLOAT, IDENT, INT, KEYWORD, PUNCT, STRING, Token, int_value
from .limits import PARSER_STACK
from .preprocessor import PRAGMA

__all__ = ["Parser", "parse", "BUILTIN_TYPE_NAMES", "is_builtin_type_name"]

_NUMERIC = ("bool", "int", "uint", "half", "float", "double", "dword")
#: Object type names; fxc accepts them in any letter case (`Texture`, `sampler2D`, `SAMPLER`).
_OBJECT_TYPES = frozenset(("sampler", "sampler1d", "sampler2d", "sampler3d", "samplercube",
                           "texture", "texture1d", "texture2d", "texture3d", "texturecube",
                           "pixelshader", "vertexshader",
                           # the Direct3D 10 names fxc also parses for SM1-3 targets
                           "samplerstate", "samplercomparisonstate", "texture1darray",
                           "texture2darray", "texture2dms", "texture2dmsarray",
                           "texturecubearray", "depthstencilstate", "blendstate",
                           "rasterizerstate", "geometryshader", "computeshader",
                           "hullshader", "domainshader"))
BUILTIN_TYPE_NAMES = frozenset(
    [s for s in _NUMERIC]
    + [f"{s}{n}" for s in _NUMERIC for n in range(1, 5)]
    + [f"{s}{r}x{c}" for s in _NUMERIC for r in range(1, 5) for c in range(1, 5)]
    + ["vector", "matrix", "string", "void"])

_STORAGE = frozenset(("uniform", "extern", "static", "const", "row_major", "column_major",
                      "shared", "volatile", "in", "out", "inout", "inline", "precise",
                      "nointerpolation", "linear", "centroid", "noperspective", "sample",
                      "groupshared", "snorm", "unorm"))
_PARAMETER_ONLY = frozenset(("in", "out", "inout"))
_VARIABLE_ONLY = frozenset(("static", "extern"))
_ASSIGN_OPS = ("=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^=")
_BINARY_LEVELS = [("||",), ("&&",), ("|",), ("^",), ("&",), ("==", "!="),
                  ("<", ">", "<=", ">="), ("<<", ">>"), ("+", "-"), ("*", "/", "%")]
_REGISTER = re.compile(r"([A-Za-z]+)(\d*)$")


def is_builtin_type_name(text: str) -> bool:
    """True for `float4`, `half3x3`, `vector`, `sampler2D`, `Texture`, ..."""
    return text in BUILTIN_TYPE_NAMES or text.lower() in _OBJECT_TYPES


class Parser:
    """One parse of one token list."""

    def __init__(self, tokens: list[Token], diagnostics: Diagnostics,
                 eof: SourceLocation) -> None:
        self.toks = tokens
        self.i = 0
        self.diag = diagnostics
        self.eof = Token(EOF, "", eof)
        self.types: list[set[str]] = [set()]
        self.expr_stop_gt = 0          # >0 inside `<...>` where `>` closes, not compares
        self.state_values = 0          # >0 in a state value, where `Texture` is a value name
        self.depth = 1                 # fxc's parser stack: its start state

    # ------------------------------------------------------------------ token helpers
    def peek(self, k: int = 0) -> Token:
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else self.eof

    def next(self) -> Token:
        t = self.peek()
        self.i += 1
        return t

    def at(self, text: str, k: int = 0) -> bool:
        return self.peek(k).is_(text)

    def accept(self, text: str) -> Token | None:
        if self.at(text):
            return self.next()
        return None

    def expect(self, text: str) -> Token:
        if self.at(text):
            return self.next()
        raise self.unexpected()

    def unexpected(self, t: Token | None = None):
        t = t or self.peek()
        if t.kind == EOF:
            return self.diag.error("X3000", "syntax error: unexpected end of file", t.loc)
        if t is self.peek() and t.kind == IDENT and not self.is_type(t) \
                and self.peek(1).kind == IDENT:
            return self.diag.error("X3000", f"unrecognized identifier '{t.text}'", t.loc)
        if t.kind == INT:
            what = "integer constant"
        elif t.kind == FLOAT:
            what = "float constant"
        elif t.kind == STRING:
            what = "string constant"
        else:
            what = f"token '{t.text}'"
        return self.diag.error("X3000", f"syntax error: unexpected {what}", t.loc)

    def push(self, n: int) -> None:
        """Account for `n` more entries on fxc's parser stack while a construct is open (the
        caller gives them back with `pop`); a full stack is fxc's `memory exhausted`, reported
        at the next token.  The counts per construct were measured against fxc: `(` 1, prefix
        operator 1, binary or assignment operator 2, `{` 1 and 1 (2 after the first statement)
        per statement in it, `return` 1, `if`/`while` 4, a function body 3."""
        self.depth += n
        if self.depth >= PARSER_STACK:
            raise self.diag.error(None, "memory exhausted", self.peek().loc)

    def pop(self, n: int) -> None:
        self.depth -= n

    def ident(self) -> Token:
        t = self.peek()
        if t.kind == IDENT:
            return self.next()
        raise self.unexpected()

    def is_type(self, t: Token) -> bool:
        if t.kind not in (IDENT, KEYWORD):
            return False
        if is_builtin_type_name(t.text) or t.text in ("struct",):
            return True
        return any(t.text in s for s in self.types)

    # ------------------------------------------------------------------ program
    def program(self) -> A.Program:
        decls = []
        while self.peek().kind != EOF:
            t = self.peek()
            if t.kind == PRAGMA:
                self.next()
                decls.append(A.Pragma(t.loc, t.text))
            elif self.accept(";"):
                continue
            elif t.is_("technique"):
                decls.append(self.technique())
            elif self.starts_buffer(0):
                decls.append(self.buffer())
            elif t.kind == IDENT and t.text == "single" and not self.is_type(t) \
                    and self.starts_buffer(1):
                self.next()                 # fx_5_0's buffer modifier, unless a type's name
                decls.append(self.buffer())
            else:
                decls.extend(self.declaration(top=True))
        return A.Program(tuple(decls))

    def starts_buffer(self, k: int) -> bool:
        """True when `cbuffer name {`, `cbuffer name :` or `cbuffer name <` starts at token k."""
        t = self.peek(k)
        return t.kind == IDENT and t.text in ("cbuffer", "tbuffer") and \
            self.peek(k + 1).kind == IDENT and any(self.at(c, k + 2) for c in "{:<")

    def buffer(self) -> A.Buffer:
        """`cbuffer name : register(b0) <annotations> { declarations }`: its variables are
        globals (annotations are read and dropped)."""
        t = self.next()
        name = self.next().text
        reg = None
        while self.accept(":"):
            reg = self.register()
        if self.at("<"):
            self.annotations()
        self.expect("{")
        decls = []
        while not self.accept("}"):
            if self.peek().kind == EOF:
                raise self.unexpected()
            decls.extend(self.declaration(top=False))
        self.accept(";")
        return A.Buffer(t.loc, t.text, name, reg, tuple(decls))

    def technique(self) -> A.Technique:
        t = self.next()
        name = self.next().text if self.peek().kind == IDENT else None
        annotations = self.annotations()
        self.expect("{")
        passes = []
        while not self.accept("}"):
            p = self.peek()
            if not p.is_("pass"):
                raise self.unexpected()
            self.next()
            pname = self.next().text if self.peek().kind == IDENT else None
            pann = self.annotations()
            passes.append(A.Pass(p.loc, pname, pann, self.state_block()))
        return A.Technique(t.loc, name, annotations, tuple(passes))

    def state_block(self) -> tuple:
        self.expect("{")
        states = []
        while not self.accept("}"):
            t = self.peek()
            if t.kind not in (IDENT, KEYWORD):
                raise self.unexpected()
            self.next()
            index = None
            if self.at("("):                 # SetBlendState(a, b, c);
                states.append(A.StateAssignment(t.loc, t.text, None,
                                                A.Call(t.loc, t.text, self.arguments())))
                self.expect(";")
                continue
            if self.accept("["):
                index = self.expression()
                self.expect("]")
            self.expect("=")
            states.append(A.StateAssignment(t.loc, t.text, index, self.state_value()))
            self.expect(";")
        return tuple(states)

    def state_blocks(self):
        """`{ states }` after a declarator, or `{ {states}, {states} }` for an array."""
        t = self.peek()
        if self.at("{", 1):
            self.next()
            blocks = []
            while not self.accept("}"):
                b = self.peek()
                blocks.append(A.SamplerState(b.loc, self.state_block()))
                if not self.accept(","):
                    self.expect("}")
                    break
            return A.InitList(t.loc, tuple(blocks))
        return A.SamplerState(t.loc, self.state_block())

    def state_value(self):
        t = self.peek()
        if t.is_("compile"):
            self.next()
            profile = self.next()
            if profile.kind not in (IDENT, KEYWORD):
                raise self.unexpected(profile)
            name = self.ident()
            call = A.Call(name.loc, name.text, self.arguments())
            return A.Compile(t.loc, profile.text, call)
        if t.is_("asm"):
            # the text keeps the tokens on their lines and columns, counted from the `asm`
            # keyword's line, so that the assembler's messages map back onto the file
            self.next()
            self.expect("{")
            parts, depth, line, col = [], 1, t.loc.line, 1
            while True:
                a = self.next()
                if a.kind == EOF:
                    raise self.unexpected(a)
                if a.is_("{"):
                    depth += 1
                elif a.is_("}"):
                    depth -= 1
                    if depth == 0:
                        break
                if a.loc.line != line or a.loc.column < col:
                    parts.append("\n" * max(1, a.loc.line - line))
                    line, col = a.loc.line, 1
                parts.append(" " * max(a.loc.column - col, 1 if a.space and parts else 0))
                parts.append(a.text)
                col = max(a.loc.column, col) + len(a.text)
            return A.AsmBlock(t.loc, "".join(parts))
        if t.is_("<"):
            self.next()
            self.expr_stop_gt += 1
            e = self.unary()
            self.expr_stop_gt -= 1
            self.expect(">")
            return A.StateRef(t.loc, e)
        if t.is_("{"):
            return self.init_list()
        self.state_values += 1
        try:
            return self.assignment()
        finally:
            self.state_values -= 1

    # ------------------------------------------------------------------ declarations
    def modifiers(self, param: bool = False) -> tuple[str, ...]:
        """Storage and type modifiers; the ones that are not reserved words (`precise`,
        `linear`, ...) count only when a type or another modifier follows them.  fxc's grammar
        has `in`/`out`/`inout` for parameters only and `static`/`extern` for variables only
        (a syntax error elsewhere); a repeated modifier is X3048."""
        mods = []
        while True:
            t = self.peek()
            if t.text not in _STORAGE or t.kind not in (KEYWORD, IDENT):
                return tuple(mods)
            if t.kind == IDENT and not (self.is_type(self.peek(1))
                                        or self.peek(1).text in _STORAGE):
                return tuple(mods)
            if t.text in (_VARIABLE_ONLY if param else _PARAMETER_ONLY):
                raise self.unexpected(t)
            if t.text in mods:
                raise self.diag.error("X3048", "duplicate usages specified", t.loc)
            mods.append(self.next().text)

    def attributes(self) -> tuple:
        attrs = []
        while self.at("["):
            t = self.next()
            name = self.peek()
            if name.kind not in (IDENT, KEYWORD):
                raise self.unexpected()
            self.next()
            args = ()
            if self.at("("):
                args = self.arguments()
            self.expect("]")
            attrs.append(A.Attribute(t.loc, name.text, args))
        return tuple(attrs)

    def type_ref(self):
        """A type as written; `struct {...}` definitions return the StructDecl."""
        t = self.peek()
        if t.is_("struct"):
            return self.struct()
        if not self.is_type(t):
            if t.kind == IDENT:
                raise self.diag.error("X3000", f"unrecognized identifier '{t.text}'", t.loc)
            raise self.unexpected()
        self.next()
        if t.text in ("vector", "matrix") and self.at("<"):
            self.push(2)
            self.next()
            self.expr_stop_gt += 1
            elem = self.type_ref()
            sizes = []
            while self.accept(","):
                n = self.next()
                if n.kind != INT:
                    raise self.unexpected(n)
                sizes.append(int_value(n.text))
            self.expr_stop_gt -= 1
            self.expect(">")
            self.pop(2)
            return A.TypeRef(t.loc, t.text, (elem, *sizes))
        return A.TypeRef(t.loc, t.text)

    def struct(self):
        t = self.expect("struct")
        name = None
        if self.peek().kind == IDENT:
            name = self.next().text
            self.types[-1].add(name)
            if not self.at("{"):
                return A.TypeRef(t.loc, name)
        self.push(2)
        self.expect("{")
        fields = []
        while not self.accept("}"):
            mods = self.modifiers()
            ftype = self.type_ref()
            while True:
                n = self.ident()
                dims = self.dims()
                sem = None
                if self.accept(":"):
                    sem = self.ident_like().text
                fields.append(A.Field(n.loc, n.text, mods, ftype, dims, sem))
                if not self.accept(","):
                    break
            self.expect(";")
        self.pop(2)
        return A.StructDecl(t.loc, name, tuple(fields))

    def ident_like(self) -> Token:
        t = self.peek()
        if t.kind in (IDENT, KEYWORD):
            return self.next()
        raise self.unexpected()

    def dims(self) -> tuple:
        dims = []
        while self.accept("["):
            if self.accept("]"):
                dims.append(None)
                continue
            dims.append(self.expression())
            self.expect("]")
        return tuple(dims)

    def declaration(self, top: bool) -> list:
        """A declaration at file or statement level: variables, a function (top only), a
        struct, a typedef.  Returns the declarations it made."""
        start = self.peek()
        attrs = self.attributes() if top else ()
        if self.accept("typedef"):
            mods = self.modifiers()
            ttype = self.type_ref()
            out = []
            while True:
                n = self.ident()
                out.append(A.TypedefDecl(start.loc, n.text, mods, ttype, self.dims()))
                self.types[-1].add(n.text)
                if not self.accept(","):
                    break
            self.expect(";")
            return out
        mods = self.modifiers()
        t = self.peek()
        if t.kind == IDENT and not self.is_type(t):
            err = self.diag.error("X3000", f"unrecognized identifier '{t.text}'", t.loc)
            n = self.peek(1)
            if len(self.types) > 1 and n.kind == IDENT:
                # in a function body fxc names the declared name as well
                raise self.diag.error("X3000", f"unrecognized identifier '{n.text}'", n.loc)
            raise err
        vtype = self.type_ref()
        mods += self.modifiers()
        if isinstance(vtype, A.StructDecl) and self.accept(";"):
            return [vtype]
        out = [vtype] if isinstance(vtype, A.StructDecl) else []
        if isinstance(vtype, A.StructDecl):
            vtype = A.TypeRef(vtype.loc, vtype.name) if vtype.name else vtype
        first = True
        while True:
            n = self.peek()
            if n.kind == IDENT and n.text in ("cbuffer", "tbuffer"):    # reserved in fxc
                raise self.diag.error("X3000", f"syntax error: unexpected token '{n.text}'",
                                      n.loc)
            if n.kind != IDENT:
                raise self.unexpected()
            self.next()
            if top and first and self.at("("):
                return out + [self.function(start, attrs, mods, vtype, n)]
            first = False
            dims = self.dims()
            sem, reg, ann = self.semantics()
            init = None
            if self.accept("="):
                if self.at("sampler_state"):
                    s = self.next()
                    init = A.SamplerState(s.loc, self.state_block())
                elif self.at("{"):
                    init = self.init_list()
                else:
                    self.push(3)
                    init = self.assignment()
                    self.pop(3)
            elif self.at("{"):
                init = self.state_blocks()
            out.append(A.VarDecl(start.loc, n.text, mods, vtype, dims, sem, reg, ann, init,
                                 n.loc))
            if not self.accept(","):
                break
        self.expect(";")
        return out

    def semantics(self):
        sem = reg = None
        ann = ()
        while self.accept(":"):
            t = self.peek()
            if t.is_("register"):
                reg = self.register()
            elif t.is_("packoffset"):
                self.next()
                self.expect("(")
                while not self.accept(")"):
                    if self.next().kind == EOF:
                        raise self.unexpected(self.eof)
            else:
                sem = self.ident_like().text
        if self.at("<"):
            ann = self.annotations()
        return sem, reg, ann

    def register(self) -> A.Register:
        self.expect("register")
        self.expect("(")
        parts = [self.ident_like()]
        while self.accept(","):
            parts.append(self.ident_like())
        self.expect(")")
        profile = parts[0].text if len(parts) > 1 else None
        m = _REGISTER.match(parts[-1].text)
        if m is None:
            raise self.unexpected(parts[-1])
        return A.Register(parts[-1].loc, m.group(1).lower(),
                          int(m.group(2)) if m.group(2) else None, profile)

    def annotations(self) -> tuple:
        if not self.at("<"):
            return ()
        self.next()
        out = []
        self.expr_stop_gt += 1
        while not self.accept(">"):
            if self.at("struct"):                  # no type declarations in annotations
                raise self.unexpected(self.peek(1))
            for d in self.declaration(top=False):
                if isinstance(d, A.VarDecl):
                    out.append(A.Annotation(d.name_loc, d.type, d.name, d.init, d.modifiers,
                                            d.dims))
        self.expr_stop_gt -= 1
        return tuple(out)

    def function(self, start, attrs, mods, rtype, name) -> A.FunctionDecl:
        self.expect("(")
        params = []
        if self.at("void") and self.at(")", 1):
            self.next()
        while not self.accept(")"):
            if params:
                self.expect(",")
            pmods = self.modifiers(param=True)
            ptype = self.type_ref()
            pmods += self.modifiers(param=True)
            n = self.ident()
            dims = self.dims()
            sem = None
            while self.accept(":"):
                if self.at("register"):
                    self.register()
                else:
                    sem = self.ident_like().text
            default = self.assignment() if self.accept("=") else None
            params.append(A.Param(n.loc, n.text, pmods, ptype, dims, sem, default))
        sem = None
        if self.accept(":"):
            sem = self.ident_like().text
        if self.accept(";"):
            body = None
        else:
            self.push(3)
            body = self.block()
            self.pop(3)
        return A.FunctionDecl(start.loc, name.text, mods, rtype, tuple(params), sem, body,
                              attrs, name.loc)

    def init_list(self) -> A.InitList:
        self.push(1)
        t = self.expect("{")
        items = []
        while not self.accept("}"):
            cost = 2 if items else 0
            self.push(cost)
            items.append(self.init_list() if self.at("{") else self.assignment())
            self.pop(cost)
            if not self.accept(","):
                self.expect("}")
                break
        self.pop(1)
        return A.InitList(t.loc, tuple(items))

    # ------------------------------------------------------------------ statements
    def block(self) -> A.Block:
        self.push(1)
        t = self.expect("{")
        self.types.append(set())
        stmts = []
        while not self.accept("}"):
            if self.peek().kind == EOF:
                raise self.unexpected()
            cost = 2 if stmts else 1
            self.push(cost)
            s = self.statement()
            self.pop(cost)
            if s is not None:
                stmts.append(s)
        self.types.pop()
        self.pop(1)
        return A.Block(t.loc, tuple(stmts))

    def starts_declaration(self) -> bool:
        t = self.peek()
        if t.kind == PRAGMA:
            return False
        if t.is_("struct") or t.is_("typedef"):
            return True
        if t.text in _STORAGE and (t.kind == KEYWORD or self.is_type(self.peek(1))):
            return True
        if self.is_type(t):
            nxt = self.peek(1)
            return not (nxt.is_("(") or nxt.is_(".") or nxt.is_("["))
        if t.kind == IDENT and self.peek(1).kind == IDENT:
            return True                 # an unknown type name: reported as unrecognized
        return False

    def statement(self):
        t = self.peek()
        if t.kind == PRAGMA:
            self.next()
            return None
        attrs = self.attributes() if t.is_("[") else ()
        t = self.peek()
        if t.is_("{"):
            return self.block()
        if t.is_(";"):
            self.next()
            return A.EmptyStmt(t.loc)
        if t.is_("if"):
            self.push(4)
            self.next()
            self.expect("(")
            cond = self.expression()
            self.expect(")")
            then = self.sub_statement()
            other = self.sub_statement() if self.accept("else") else None
            self.pop(4)
            return A.If(t.loc, cond, then, other, attrs)
        if t.is_("for"):
            self.push(4)
            self.next()
            self.expect("(")
            self.types.append(set())
            if self.accept(";"):
                init = A.EmptyStmt(t.loc)
            elif self.starts_declaration():
                init = A.DeclStmt(self.peek().loc, tuple(self.declaration(top=False)))
            else:
                e = self.peek()
                init = A.ExprStmt(e.loc, self.expression())
                self.expect(";")
            cond = None if self.at(";") else self.expression()
            self.expect(";")
            step = None if self.at(")") else self.expression()
            self.expect(")")
            body = self.sub_statement()
            self.types.pop()
            self.pop(4)
            return A.For(t.loc, init, cond, step, body, attrs)
        if t.is_("while"):
            self.push(4)
            self.next()
            self.expect("(")
            cond = self.expression()
            self.expect(")")
            body = self.sub_statement()
            self.pop(4)
            return A.While(t.loc, cond, body, attrs)
        if t.is_("do"):
            self.push(4)
            self.next()
            body = self.sub_statement()
            self.expect("while")
            self.expect("(")
            cond = self.expression()
            self.expect(")")
            self.expect(";")
            self.pop(4)
            return A.DoWhile(t.loc, body, cond, attrs)
        if t.is_("switch"):
            return self.switch(attrs)
        if t.is_("break") or t.is_("continue") or t.is_("discard"):
            self.next()
            self.expect(";")
            return {"break": A.Break, "continue": A.Continue, "discard": A.Discard}[t.text](t.loc)
        if t.is_("return"):
            self.next()
            self.push(1)
            value = None if self.at(";") else self.expression()
            self.pop(1)
            self.expect(";")
            return A.Return(t.loc, value)
        if self.starts_declaration():
            return A.DeclStmt(t.loc, tuple(self.declaration(top=False)))
        e = self.expression()
        self.expect(";")
        return A.ExprStmt(t.loc, e)

    def sub_statement(self):
        """The body of if/for/while/do: a statement (an empty one where a pragma stood)."""
        t = self.peek()
        s = self.statement()
        return s if s is not None else A.EmptyStmt(t.loc)

    def switch(self, attrs) -> A.Switch:
        self.push(4)
        t = self.next()
        self.expect("(")
        value = self.expression()
        self.expect(")")
        self.expect("{")
        cases = []
        while not self.accept("}"):
            c = self.peek()
            if self.accept("case"):
                v = self.conditional()
            elif self.accept("default"):
                v = None
            else:
                raise self.unexpected()
            self.expect(":")
            stmts = []
            while not (self.at("case") or self.at("default") or self.at("}")):
                if self.peek().kind == EOF:
                    raise self.unexpected()
                s = self.statement()
                if s is not None:
                    stmts.append(s)
            cases.append(A.Case(c.loc, v, tuple(stmts)))
        self.pop(4)
        return A.Switch(t.loc, value, tuple(cases), attrs)

    # ------------------------------------------------------------------ expressions
    def expression(self):
        first = self.assignment()
        if not self.at(","):
            return first
        items = [first]
        loc = self.peek().loc
        while self.accept(","):
            items.append(self.assignment())
        return A.Comma(loc, tuple(items))

    def assignment(self):
        left = self.conditional()
        t = self.peek()
        if t.kind == PUNCT and t.text in _ASSIGN_OPS:
            self.push(2)
            self.next()
            right = self.assignment()
            self.pop(2)
            return A.Assign(t.loc, t.text, left, right)
        return left

    def conditional(self):
        cond = self.binary(0)
        t = self.peek()
        if t.is_("?"):
            self.push(2)
            self.next()
            then = self.assignment()
            self.expect(":")
            self.push(2)
            other = self.assignment()
            self.pop(4)
            return A.Conditional(cond.loc, cond, then, other)
        return cond

    def binary(self, level: int):
        if level == len(_BINARY_LEVELS):
            return self.unary()
        left = self.binary(level + 1)
        ops = _BINARY_LEVELS[level]
        while True:
            t = self.peek()
            if t.kind != PUNCT or t.text not in ops:
                return left
            if self.expr_stop_gt and t.text == ">":
                return left
            self.push(2)
            self.next()
            left = A.Binary(t.loc, t.text, left, self.binary(level + 1))
            self.pop(2)

    def unary(self):
        t = self.peek()
        if t.kind == PUNCT and t.text in ("-", "+", "!", "~", "++", "--"):
            self.push(1)
            self.next()
            operand = self.unary()
            self.pop(1)
            return A.Unary(t.loc, t.text, operand)
        if t.is_("(") and self.is_cast():
            self.push(3)
            self.next()
            target = self.type_ref()
            dims = self.dims()
            self.expect(")")
            operand = self.unary()
            self.pop(3)
            return A.Cast(t.loc, target, dims, operand)
        return self.postfix(self.primary())

    def is_cast(self) -> bool:
        t = self.peek(1)
        if t.is_("struct"):                 # `(struct S)x`
            return self.peek(2).kind == IDENT and self.is_type(self.peek(2)) and self.at(")", 3)
        if not self.is_type(t) and not t.is_("const"):
            return False
        k = 2
        if t.text in ("vector", "matrix") and self.peek(2).is_("<"):
            while not self.peek(k).is_(">"):
                if self.peek(k).kind == EOF:
                    return False
                k += 1
            k += 1
        while self.peek(k).is_("["):
            while not self.peek(k).is_("]"):
                if self.peek(k).kind == EOF:
                    return False
                k += 1
            k += 1
        return self.peek(k).is_(")")

    def postfix(self, e):
        while True:
            t = self.peek()
            if t.is_("."):
                self.next()
                n = self.ident_like()
                if self.at("("):
                    e = A.MethodCall(n.loc, e, n.text, self.arguments())
                else:
                    e = A.Member(n.loc, e, n.text)
            elif t.is_("["):
                self.push(2)
                self.next()
                idx = self.expression()
                self.expect("]")
                self.pop(2)
                e = A.Index(t.loc, e, idx)
            elif t.is_("++") or t.is_("--"):
                self.next()
                e = A.Postfix(t.loc, t.text, e)
            else:
                return e

    def arguments(self) -> tuple:
        self.push(2)
        self.expect("(")
        args = []
        while not self.accept(")"):
            if args:
                self.expect(",")
            cost = 2 if args else 0
            self.push(cost)
            args.append(self.assignment())
            self.pop(cost)
        self.pop(2)
        return tuple(args)

    def primary(self):
        t = self.peek()
        if t.kind == INT:
            self.next()
            suffix = t.text[len(t.text.rstrip("uUlL")):]
            kind = "uint" if "u" in suffix.lower() else "int"
            return A.Literal(t.loc, kind, int_value(t.text))
        if t.kind == FLOAT:
            self.next()
            suffix = t.text[-1].lower()
            kind = {"h": "half", "f": "float", "l": "double"}.get(suffix, "float")
            digits = t.text[:-1] if suffix in "hfl" else t.text
            return A.Literal(t.loc, kind, float(digits))
        if t.kind == STRING:
            self.next()
            text = t.text[1:-1]
            while self.peek().kind == STRING:
                text += self.next().text[1:-1]
            return A.Literal(t.loc, "string", text)
        if t.is_("true") or t.is_("false"):
            self.next()
            return A.Literal(t.loc, "bool", t.text == "true")
        if t.is_("("):
            self.push(1)
            self.next()
            self.expr_stop_gt, saved = 0, self.expr_stop_gt
            e = self.expression()
            self.expr_stop_gt = saved
            self.expect(")")
            self.pop(1)
            return e
        if t.is_("compile"):
            return self.state_value()
        if self.is_type(t) and not t.is_("struct"):
            target = self.type_ref()
            if not self.at("(") and self.state_values and t.text.lower() == "texture":
                return A.Name(t.loc, t.text)      # the value name of ColorArg1 = Texture;
            if not self.at("("):
                raise self.unexpected()
            return A.Construct(t.loc, target, self.arguments())
        if t.kind == IDENT:
            self.next()
            if self.at("("):
                return A.Call(t.loc, t.text, self.arguments())
            return A.Name(t.loc, t.text)
        raise self.unexpected()


def parse(tokens: list[Token], diagnostics: Diagnostics, eof: SourceLocation) -> A.Program:
    """The syntax tree of preprocessed `tokens`; `eof` is where `unexpected end of file` is
    reported.  Raises CompileError (recorded in `diagnostics`) at the first syntax error."""
    return Parser(tokens, diagnostics, eof).program()
