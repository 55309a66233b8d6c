"""Name resolution and type checking: the syntax tree in, the typed syntax tree out.

The checker walks the program in source order (HLSL names must be declared before use),
resolves every name to its declaration, gives every expression its type (d3dx.hlsl.types),
makes implicit conversions explicit (`Cast(implicit=True)`), picks overloads of user functions
and intrinsics, and applies fxc's rules and messages (docs/hlsl-compiler.md has the list).

Like fxc it goes on after an error: a statement or declaration that fails is reported and
left out, and checking resumes with the next one, so one run can report several errors.  A
`return` whose value fails is then a `return;` in a function that must return a value, which
fxc reports as X3080 after the first error; the checker does the same.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from . import ast as A
from . import types as T
from .diagnostics import CompileError, Diagnostics
from .intrinsics import signatures
from .parser import is_builtin_type_name

__all__ = ["Checker", "check", "Symbol"]

_NUMERIC_NAME = re.compile(r"(bool|int|uint|half|float|double|dword)([1-4])?(?:x([1-4]))?$")
_SWIZZLE_XYZW = re.compile(r"[xyzw]{1,4}$")
_SWIZZLE_RGBA = re.compile(r"[rgba]{1,4}$")
_MATRIX_M = re.compile(r"(?:_m[0-3][0-3]){1,4}$")
_MATRIX_1 = re.compile(r"(?:_[1-4][1-4]){1,4}$")
_BITWISE = ("&", "|", "^", "<<", ">>")
_COMPARE = ("<", ">", "<=", ">=", "==", "!=")
_TRUNCATION = "implicit truncation of vector type"
#: Errors after which fxc's expression is empty, so that a `return` of it is a `return;`
#: (code -> message start); after other errors fxc keeps an error value and says no more.
_NULL_EXPRESSION = {"X3018": "invalid subscript", "X3082": "int or unsigned",
                    "X3017": "cannot convert from"}
_GLOBAL_CONST = ("global variables are implicitly constant, enable compatibility mode to "
                 "allow modification")


@dataclass
class Symbol:
    """What a name in scope stands for: a variable, a type, or a function's overloads."""

    kind: str                       # 'var', 'type', 'func'
    name: str
    type: T.Type | None = None
    decl: object = None
    scope: str = "local"            # 'global', 'param', 'local'
    const: bool = False
    static: bool = False
    out: bool = False
    value: object = None            # a constant's value, for array sizes
    overloads: list = field(default_factory=list)


def _plural(n: int) -> str:
    return f"{n} parameter" if n == 1 else f"{n} parameters"


class Checker:
    """One check of one program; `profile` ('vs_2_0', ...) and `entry` are optional (an
    effect has neither): with an entry point its signature and call graph are checked too."""

    def __init__(self, diagnostics: Diagnostics, profile: str | None = None,
                 entry: str | None = None, majority: str | None = None) -> None:
        self.diag = diagnostics
        self.profile = profile
        self.entry = entry
        self.scopes: list[dict[str, Symbol]] = [{}]
        self.majority = majority or "column_major"
        self.function: A.FunctionDecl | None = None
        self.function_type: T.Type | None = None
        self.loops = 0
        self.switches = 0
        self.in_switch = False         # the innermost loop-or-switch is a switch
        self.calls: dict[int, set[int]] = {}
        self.functions: dict[int, A.FunctionDecl] = {}
        self.current_key = None          # the function being checked (its call-graph key)
        self.struct_uid = 0

    # ------------------------------------------------------------------ scopes
    def lookup(self, name: str) -> Symbol | None:
        for scope in reversed(self.scopes):
            if name in scope:
                return scope[name]
        return None

    def declare(self, sym: Symbol, loc) -> None:
        scope = self.scopes[-1]
        if sym.name in scope:
            raise self.diag.error("X3003", f"redefinition of '{sym.name}'", loc)
        scope[sym.name] = sym

    def error(self, code, message, loc) -> CompileError:
        return self.diag.error(code, message, loc)

    # ------------------------------------------------------------------ program
    def check(self, program: A.Program) -> A.Program:
        """The typed program; raises CompileError (the first error) when any was found."""
        out = self.declarations(program.decls)
        if self.entry is not None and not self.diag.errors:
            self.check_entry()
        if self.diag.errors:
            raise CompileError(self.diag.errors[0])
        return A.Program(tuple(out))

    @staticmethod
    def survivors(items, check) -> list:
        """`check(item)` (a list) for each item in order; an item whose check raised is
        reported already and left out, and checking goes on with the next."""
        out = []
        for item in items:
            try:
                out.extend(check(item))
            except CompileError:
                continue            # reported when raised; the item is left out
        return out

    def declarations(self, decls) -> list:
        """File-level declarations in order; one that fails is left out."""
        return self.survivors(decls, self.top)

    def top(self, d) -> list:
        if isinstance(d, A.Pragma):
            m = re.match(r"#pragma\s+pack_matrix\s*\(\s*(row_major|column_major)\s*\)", d.text)
            if m:
                self.majority = m.group(1)
            return [d]
        if isinstance(d, A.VarDecl):
            return [self.var_decl(d, "global")]
        if isinstance(d, A.FunctionDecl):
            return [self.function_decl(d)]
        if isinstance(d, A.StructDecl):
            self.struct_type(d)
            return [d]
        if isinstance(d, A.TypedefDecl):
            self.typedef(d)
            return [d]
        if isinstance(d, A.Technique):
            return [self.technique(d)]
        if isinstance(d, A.Buffer):
            return [replace(d, decls=tuple(self.declarations(d.decls)))]
        return [d]

    # ------------------------------------------------------------------ types
    def resolve(self, tref, modifiers=(), dims=()) -> T.Type:
        """The type of a declaration: TypeRef or struct, the modifiers, the array sizes."""
        if isinstance(tref, A.StructDecl):
            t = self.struct_type(tref)
        else:
            t = self.named_type(tref)
        majors = [m for m in modifiers if m in ("row_major", "column_major")]
        if isinstance(tref, A.TypeRef):         # a typedef's own majority counts too
            sym = self.lookup(tref.name)
            if sym is not None and sym.kind == "type" and isinstance(sym.decl, A.TypedefDecl):
                majors = list(dict.fromkeys(majors + [
                    m for m in sym.decl.modifiers if m in ("row_major", "column_major")]))
        if majors and not (isinstance(t, T.NumericType) and t.kind == "matrix"):
            raise self.error("X3077", "non-matrix types cannot be declared 'row_major' or "
                             "'column_major'", tref.loc)
        if len(majors) > 1:
            raise self.error("X3048", "matrix types cannot be both column_major and row_major",
                             tref.loc)
        if isinstance(t, T.NumericType) and t.kind == "matrix":
            t = replace(t, majority=majors[0] if majors else t.majority or self.majority)
        for dim in reversed(dims):
            if dim is None:
                t = T.ArrayType(t, 0)
                continue
            n = self.constant(dim)
            if not isinstance(n, (int, float)):
                raise self.error("X3058", "array dimensions must be literal scalar expressions",
                                 dim.loc)
            n = int(n)
            if not 1 <= n <= 65536:
                raise self.error("X3059", "array dimension must be between 1 and 65536",
                                 dim.loc)
            t = T.ArrayType(t, n)
        return t

    def named_type(self, tref: A.TypeRef) -> T.Type:
        name = tref.name
        if name == "vector":
            if not tref.args:
                return T.vector("float", 4)
            base = self.named_type(tref.args[0])
            n = tref.args[1] if len(tref.args) > 1 else 4
            return T.vector(base.base, n)
        if name == "matrix":
            if not tref.args:
                return T.matrix("float", 4, 4)
            base = self.named_type(tref.args[0])
            r, c = (tref.args[1], tref.args[2]) if len(tref.args) > 2 else (4, 4)
            return T.matrix(base.base, r, c)
        m = _NUMERIC_NAME.match(name)
        if m:
            base = "uint" if m.group(1) == "dword" else m.group(1)
            if m.group(3):
                return T.matrix(base, int(m.group(2)), int(m.group(3)))
            if m.group(2):
                return T.vector(base, int(m.group(2)))
            return T.scalar(base)
        if name == "void":
            return T.VOID
        if name == "string":
            return T.STRING
        if is_builtin_type_name(name):
            return T.ObjectType(name.lower())
        sym = self.lookup(name)
        if sym is None or sym.kind != "type":
            raise self.error("X3000", f"unrecognized identifier '{name}'", tref.loc)
        return sym.type

    def struct_type(self, s: A.StructDecl) -> T.StructType:
        fields, seen = [], set()
        for f in s.fields:
            if f.name in seen:
                raise self.error("X3003", f"redefinition of '{f.name}'", f.loc)
            seen.add(f.name)
            ft = self.resolve(f.type, f.modifiers, f.dims)
            fields.append(T.StructField(f.name, ft, f.semantic, f.modifiers))
        self.struct_uid += 1
        t = T.StructType(s.name, tuple(fields), self.struct_uid)
        if s.name is not None:
            self.declare(Symbol("type", s.name, t, s), s.loc)
        return t

    def typedef(self, d: A.TypedefDecl) -> None:
        t = self.resolve(d.type, d.modifiers, d.dims)
        self.declare(Symbol("type", d.name, t, d), d.loc)

    # ------------------------------------------------------------------ constants
    def constant(self, e):
        """The value of a constant integer/float expression, or None."""
        if isinstance(e, A.Literal) and e.kind != "string":
            return e.value
        if isinstance(e, A.Name):
            sym = self.lookup(e.name)
            return sym.value if sym is not None and sym.kind == "var" else None
        if isinstance(e, A.Unary) and e.op in ("-", "+", "!"):
            v = self.constant(e.operand)
            if v is None:
                return None
            return -v if e.op == "-" else v if e.op == "+" else int(not v)
        if isinstance(e, A.Binary) and e.op in ("+", "-", "*", "/", "%"):
            a, b = self.constant(e.left), self.constant(e.right)
            if a is None or b is None or (e.op in "/%" and b == 0):
                return None
            if e.op == "/":
                return a / b if isinstance(a, float) or isinstance(b, float) else int(a / b)
            if e.op == "%":
                return a - int(a / b) * b
            return a + b if e.op == "+" else a - b if e.op == "-" else a * b
        if isinstance(e, A.Cast) and not e.dims:
            v = self.constant(e.operand)
            if v is None:
                return None
            t = self.named_type(e.target) if isinstance(e.target, A.TypeRef) else e.target
            if isinstance(t, T.NumericType) and t.count == 1:
                return float(v) if t.base in ("half", "float", "double") else int(v)
            return None
        return None

    # ------------------------------------------------------------------ declarations
    def var_decl(self, d: A.VarDecl, scope: str) -> A.VarDecl:
        t = self.resolve(d.type, d.modifiers, d.dims)
        if isinstance(t, T.VoidType):
            raise self.error("X3038", f"'{d.name}': variables cannot be declared 'void'",
                             d.name_loc or d.loc)
        init = d.init
        if isinstance(t, T.ArrayType) and t.length == 0:
            n = self.init_components(init) if isinstance(init, A.InitList) else None
            per = T.components(t.element)
            if n is None or not per or n % per:
                raise self.error("X3017", f"'{d.name}': initializer does not match type",
                                 d.name_loc or d.loc)
            t = T.ArrayType(t.element, n // per)
        const = "const" in d.modifiers
        static = "static" in d.modifiers
        self.storage_rules(d, scope)
        sym = Symbol("var", d.name, t, d, scope, const, static)
        if init is not None and scope == "global" and not static and not self.literal(init):
            self.error("X3011", f"'{d.name}': initial value must be a literal expression",
                       d.name_loc or d.loc)
        if init is not None:
            try:
                init = self.initializer(d, t, init)
            except CompileError:
                # the name stays declared (with its type), as in fxc, so later uses of it
                # raise no second, misleading message
                self.scopes[-1].setdefault(d.name, sym)
                raise
        if const and init is not None:
            sym.value = self.constant(d.init)
        typed = replace(d, init=init, vtype=t)
        sym.decl = typed
        self.declare(sym, d.name_loc or d.loc)
        return typed

    def literal(self, e) -> bool:
        """A uniform's initial value is built from literals only (it goes into the constant
        table); state blocks and compile expressions are the effect's."""
        if isinstance(e, (A.Literal, A.SamplerState, A.Compile, A.StateRef, A.AsmBlock)):
            return True
        if isinstance(e, A.InitList):
            return all(self.literal(i) for i in e.items)
        if isinstance(e, (A.Unary, A.Cast)):
            return self.literal(e.operand)
        if isinstance(e, A.Binary):
            return self.literal(e.left) and self.literal(e.right)
        if isinstance(e, A.Conditional):
            return all(self.literal(x) for x in (e.cond, e.then, e.otherwise))
        if isinstance(e, (A.Construct, A.Call)):
            return all(self.literal(a) for a in e.args)
        if isinstance(e, A.Name):              # static constants count as literals
            sym = self.lookup(e.name)
            return sym is not None and sym.kind == "var" and sym.static and sym.const \
                and sym.value is not None
        return False

    def annotations(self, anns) -> None:
        """Annotation members: each once, with a value made of literals, never static."""
        seen = set()
        for a in anns:
            if "static" in a.modifiers:
                self.error("X3007", f"'{a.name}': annotation members cannot be declared "
                           f"'static'", a.loc)
                self.error("X3012", f"'{a.name}': missing value", a.loc)
                continue
            if a.name in seen:
                self.error("X3003", f"redefinition of '{a.name}'", a.loc)
            seen.add(a.name)
            if a.value is None:
                self.error("X3012", f"'{a.name}': missing value", a.loc)
            elif not self.literal(a.value):
                self.error("X3011", f"'{a.name}': value must be a literal expression", a.loc)

    def storage_rules(self, d: A.VarDecl, scope: str) -> None:
        """Which storage classes a variable may have (fxc's messages); the variable is
        declared all the same, so that its uses raise nothing more."""
        loc = d.name_loc or d.loc
        if d.annotations and scope == "local":
            self.error("X3040", f"'{d.name}': local variables cannot have annotations", loc)
        elif d.annotations:
            self.annotations(d.annotations)
        if scope == "local":
            for m, code in (("uniform", "X3047"), ("extern", "X3006")):
                if m in d.modifiers:
                    self.error(code, f"'{d.name}': local variables cannot be declared '{m}'",
                               loc)
            if "const" in d.modifiers and d.init is None:
                self.error("X3012", f"'{d.name}': missing initial value", loc)
        elif "static" in d.modifiers and ("uniform" in d.modifiers or "extern" in d.modifiers):
            self.error("X3007", f"'{d.name}': uniform global variables cannot be declared "
                       f"'static'", loc)

    def init_components(self, init) -> int | None:
        total = 0
        for item in init.items:
            if isinstance(item, A.InitList):
                n = self.init_components(item)
            else:
                n = T.components(self.expr(item).type)
            if n is None:
                return None
            total += n
        return total

    def initializer(self, d, t, init):
        loc = d.name_loc or d.loc
        if isinstance(init, A.SamplerState):
            return replace(init, states=tuple(self.state(s) for s in init.states))
        if isinstance(init, A.InitList) and init.items and all(
                isinstance(i, A.SamplerState) for i in init.items):
            return replace(init, items=tuple(self.initializer(d, t, i) for i in init.items))
        if isinstance(init, A.InitList):
            items = self.flat_items(init)
            n = sum(T.components(i.type) or 0 for i in items)
            if any(T.components(i.type) is None for i in items) and not (
                    isinstance(t, T.ObjectType) and len(items) == 1):
                raise self.error("X3017", f"'{d.name}': initializer does not match type", loc)
            if n != T.components(t) and not (isinstance(t, T.NumericType) and n == 1):
                raise self.error("X3017", f"'{d.name}': initializer does not match type", loc)
            return replace(init, items=tuple(items), type=t)
        e = self.expr(init)
        return self.coerce(e, t, loc)

    def flat_items(self, init: A.InitList) -> list:
        out = []
        for item in init.items:
            if isinstance(item, A.InitList):
                out.extend(self.flat_items(item))
            else:
                out.append(self.expr(item))
        return out

    def function_decl(self, f: A.FunctionDecl) -> A.FunctionDecl:
        for m in ("uniform", "extern", "shared", "volatile"):
            if m in f.modifiers:
                self.error("X3047", f"'{f.name}': functions cannot be declared '{m}'",
                           f.name_loc or f.loc)
        rtype = self.resolve(f.return_type, f.modifiers)
        params = []
        for p in f.params:
            out = "out" in p.modifiers or "inout" in p.modifiers
            if out and "uniform" in p.modifiers:
                self.error("X3062", f"'{p.name}': (unknown scope entry kind) cannot be "
                           f"declared 'uniform out'", p.loc)
            if "out" in p.modifiers and "in" not in p.modifiers and "const" in p.modifiers:
                self.error("X3046", f"'{p.name}': output parameters cannot be declared "
                           f"'const'", p.loc)
            pt = self.resolve(p.type, p.modifiers, p.dims)
            default = self.coerce(self.expr(p.default), pt, p.loc) if p.default else None
            params.append(replace(p, vtype=pt, default=default))
        sym = self.lookup(f.name)
        if sym is not None and sym.kind != "func":
            raise self.error("X3003", f"redefinition of '{f.name}'", f.name_loc or f.loc)
        if sym is None or sym not in self.scopes[0].values():
            sym = Symbol("func", f.name, scope="global")
            self.scopes[0][f.name] = sym
        proto = replace(f, params=tuple(params), vtype=rtype, body=None)
        same = next((o for o in sym.overloads if [p.vtype for p in o[0].params]
                     == [p.vtype for p in params]), None)
        if same is not None and same[1] and f.body is not None:
            raise self.error("X3003", f"redefinition of '{f.name}'", f.name_loc or f.loc)
        key = same[2] if same is not None else id(f)
        if same is not None:
            sym.overloads.remove(same)
        entry = (proto, f.body is not None, key)
        sym.overloads.append(entry)
        if f.body is None:
            return proto
        self.functions[key] = f
        self.calls.setdefault(key, set())
        saved = (self.function, self.function_type, self.current_key)
        self.function, self.function_type, self.current_key = f, rtype, key
        self.scopes.append({})
        errors_before = len(self.diag.errors)
        try:
            for p in params:
                out = "out" in p.modifiers or "inout" in p.modifiers
                self.declare(Symbol("var", p.name, p.vtype, p, "param", False, False, out),
                             p.loc)
            body = self.block_body(f.body)
        finally:
            self.scopes.pop()
            self.function, self.function_type, self.current_key = saved
        # a body with errors lost statements; only a clean one is checked for its returns
        if not isinstance(rtype, T.VoidType) and len(self.diag.errors) == errors_before \
                and not self.returns(body):
            self.diag.error("X3507", f"'{f.name}': Not all control paths return a value",
                            f.name_loc or f.loc)
        return replace(f, params=tuple(params), vtype=rtype, body=body)

    def returns(self, s) -> bool:
        """True when every path through `s` ends in a return (or discard)."""
        if isinstance(s, (A.Return, A.Discard)):
            return True
        if isinstance(s, A.Block):
            return any(self.returns(x) for x in s.stmts)
        if isinstance(s, A.If):
            return s.otherwise is not None and self.returns(s.then) and \
                self.returns(s.otherwise)
        if isinstance(s, A.DoWhile):
            return self.returns(s.body)
        if isinstance(s, A.Switch):
            return any(c.value is None for c in s.cases) and all(
                any(self.returns(x) for x in c.stmts) for c in s.cases if c.stmts)
        return False

    def technique(self, t: A.Technique) -> A.Technique:
        self.annotations(t.annotations)
        passes = []
        for p in t.passes:
            self.annotations(p.annotations)
            passes.append(replace(p, states=tuple(self.state(s) for s in p.states)))
        return replace(t, passes=tuple(passes))

    def state(self, s: A.StateAssignment) -> A.StateAssignment:
        """A state's value: compile targets and `<name>` references are resolved; plain
        identifiers (LINEAR, Wrap, ...) are the effect's state values, left untyped."""
        v = s.value
        if isinstance(v, A.Compile):
            return replace(s, value=self.expr(v))
        if isinstance(v, (A.AsmBlock, A.InitList)):
            return s
        # state values name the effect's constants (LINEAR, Wrap, <ANISOTROPIC>) as often as
        # variables: a value that does not check is kept as written, without a message
        mark = len(self.diag.items)
        try:
            if isinstance(v, A.StateRef):
                return replace(s, value=replace(v, expr=self.expr(v.expr)))
            return replace(s, value=self.expr(v))
        except CompileError:
            del self.diag.items[mark:]
            return s

    # ------------------------------------------------------------------ entry point
    def check_entry(self) -> None:
        sym = self.scopes[0].get(self.entry)
        defined = [o for o in (sym.overloads if sym and sym.kind == "func" else []) if o[1]]
        if not defined:
            self.diag.error("X3501", f"'{self.entry}': entrypoint not found", None)
            return
        proto, _, key = defined[0]
        f = self.functions[key]
        for p in proto.params:
            if "uniform" in p.modifiers:
                continue
            if p.semantic is None and not self.has_semantics(p.vtype):
                kind = "output" if "out" in p.modifiers else "input"
                self.diag.error("X3502", f"'{self.entry}': {kind} parameter '{p.name}' "
                                f"missing semantics", p.loc)
        if not isinstance(proto.vtype, T.VoidType) and proto.semantic is None and \
                not self.has_semantics(proto.vtype):
            self.diag.error("X3503", f"'{self.entry}': function return value missing "
                            f"semantics", f.name_loc or f.loc)
        self.check_recursion(key)

    def has_semantics(self, t) -> bool:
        if isinstance(t, T.StructType):
            return all(fl.semantic is not None or self.has_semantics(fl.type) for fl in t.fields)
        return False

    def check_recursion(self, root) -> None:
        state: dict = {}

        def visit(k) -> None:
            state[k] = "open"
            for c in sorted(self.calls.get(k, ()), key=lambda c: self.functions[c].loc.line):
                if state.get(c) == "open":
                    f = self.functions[c]
                    where = f" in {self.profile}" if self.profile else ""
                    raise self.error("X3500", f"'{f.name}': recursive functions not allowed"
                                     f"{where}", f.name_loc or f.loc)
                if c not in state:
                    visit(c)
            state[k] = "done"

        try:
            visit(root)
        except CompileError:
            return                  # the recursion was reported when raised

    # ------------------------------------------------------------------ statements
    def block_body(self, b: A.Block) -> A.Block:
        return replace(b, stmts=self.statements(b.stmts))

    def statements(self, stmts) -> tuple:
        return tuple(self.survivors(stmts, lambda s: [self.stmt(s)]))

    def stmt(self, s):
        if isinstance(s, A.Block):
            self.scopes.append({})
            try:
                return self.block_body(s)
            finally:
                self.scopes.pop()
        if isinstance(s, A.DeclStmt):
            out = []
            for d in s.decls:
                if isinstance(d, A.VarDecl):
                    out.append(self.var_decl(d, "local"))
                elif isinstance(d, A.StructDecl):
                    self.struct_type(d)
                    out.append(d)
                elif isinstance(d, A.TypedefDecl):
                    self.typedef(d)
                    out.append(d)
            return replace(s, decls=tuple(out))
        if isinstance(s, A.ExprStmt):
            return replace(s, expr=self.expr(s.expr))
        if isinstance(s, A.EmptyStmt):
            return s
        if isinstance(s, A.If):
            cond = self.condition(s.cond, "if statement")
            then = self.sub(s.then)
            other = self.sub(s.otherwise) if s.otherwise is not None else None
            return replace(s, cond=cond, then=then, otherwise=other)
        if isinstance(s, A.For):
            self.scopes.append({})
            try:
                init = self.stmt(s.init)
                cond = self.condition(s.cond, "for statement") if s.cond is not None else None
                step = self.expr(s.step) if s.step is not None else None
                body = self.loop_body(s.body)
            finally:
                self.scopes.pop()
            return replace(s, init=init, cond=cond, step=step, body=body)
        if isinstance(s, A.While):
            cond = self.condition(s.cond, "while statement")
            return replace(s, cond=cond, body=self.loop_body(s.body))
        if isinstance(s, A.DoWhile):
            body = self.loop_body(s.body)
            return replace(s, body=body, cond=self.condition(s.cond, "do statement"))
        if isinstance(s, A.Switch):
            value = self.expr(s.value)
            if not isinstance(value.type, T.NumericType) or value.type.count != 1:
                raise self.error("X3019", "switch statement conditional expressions must "
                                 "evaluate to a scalar", s.value.loc)
            cases = []
            seen = {}
            for c in s.cases:
                if c.value is None:
                    continue
                k = self.constant(c.value)
                if k is None:
                    raise self.error("X3020", "non-numeric case expression", c.value.loc)
                if k in seen:
                    raise self.error("X3532", f"error, duplicate case {k}", seen[k])
                seen[k] = c.value.loc
            defaults = [c for c in s.cases if c.value is None]
            if len(defaults) > 1:
                raise self.error("X3532", "error, duplicate default", defaults[1].loc)
            for i, c in enumerate(s.cases):
                # a case falls through only when it is empty; the last one must end too
                if (c.stmts or i == len(s.cases) - 1) and not _ends_case(c.stmts):
                    raise self.error("X3533", "non-empty case statements must have break or "
                                     "return", c.loc)
            self.switches += 1
            outer, self.in_switch = self.in_switch, True
            try:
                for c in s.cases:
                    v = self.expr(c.value) if c.value is not None else None
                    self.scopes.append({})
                    try:
                        cases.append(replace(c, value=v, stmts=self.statements(c.stmts)))
                    finally:
                        self.scopes.pop()
            finally:
                self.switches -= 1
                self.in_switch = outer
            return replace(s, value=self.coerce(value, T.INT, s.value.loc), cases=tuple(cases))
        if isinstance(s, A.Break):
            if not self.loops and not self.switches:
                raise self.error("X3518", "break must be inside loop", s.loc)
            return s
        if isinstance(s, A.Continue):
            if not self.loops:
                raise self.error("X3519", "continue must be inside loop", s.loc)
            if self.in_switch:
                raise self.error("X3708", "continue cannot be used in a switch", s.loc)
            return s
        if isinstance(s, A.Discard):
            return s
        if isinstance(s, A.Return):
            return self.return_stmt(s)
        raise self.error("X3000", "syntax error: unexpected statement", s.loc)

    def sub(self, s):
        self.scopes.append({})
        try:
            return self.stmt(s)
        except CompileError:
            return A.EmptyStmt(s.loc)
        finally:
            self.scopes.pop()

    def loop_body(self, s):
        self.loops += 1
        outer, self.in_switch = self.in_switch, False
        try:
            return self.sub(s)
        finally:
            self.loops -= 1
            self.in_switch = outer

    def condition(self, e, what: str):
        c = self.expr(e)
        if not isinstance(c.type, T.NumericType) or c.type.count != 1:
            raise self.error("X3019", f"{what} conditional expressions must evaluate to a "
                             f"scalar", e.loc)
        return c

    def return_stmt(self, s: A.Return):
        rtype = self.function_type
        name = self.function.name if self.function else "?"
        if s.value is None:
            if not isinstance(rtype, T.VoidType):
                raise self.error("X3080", f"'{name}': function must return a value", s.loc)
            return s
        if isinstance(rtype, T.VoidType):
            raise self.error("X3079", f"'{name}': void functions cannot return a value", s.loc)
        try:
            value = self.expr(s.value)
            value = self.coerce(value, rtype, s.loc)
        except CompileError as err:
            d = err.diagnostic
            if d.code in _NULL_EXPRESSION and d.message.startswith(_NULL_EXPRESSION[d.code]) \
                    or d.code == "X3004" and isinstance(s.value, A.Name):
                # an undeclared name is empty only as the whole value (`return b;`, not b + 1)
                self.diag.error("X3080", f"'{name}': function must return a value", s.loc)
            raise
        return replace(s, value=value)

    # ------------------------------------------------------------------ conversions
    def coerce(self, e, dst: T.Type, loc, function: str | None = None):
        """`e` converted implicitly to `dst`: X3206 on truncation, X3017 when impossible."""
        src = e.type
        how = T.implicit_conversion(src, dst)
        if how is None:
            what = "convert" if isinstance(dst, (T.StructType, T.ArrayType)) else \
                "implicitly convert"
            raise self.error("X3017", f"cannot {what} from '{src}' to "
                             f"'{dst.with_const(False)}'", loc)
        if how == "same" and not isinstance(dst, T.NumericType):
            return e
        if how == "same" and e.type.majority == getattr(dst, "majority", None):
            return e
        if how == "truncate":
            prefix = f"'{function}': " if function else ""
            self.diag.warning("X3206", prefix + _TRUNCATION, loc)
        return A.Cast(e.loc, dst.with_const(False), (), e, True, type=dst.with_const(False))

    # ------------------------------------------------------------------ expressions
    def expr(self, e):
        method = getattr(self, "e_" + type(e).__name__)
        return method(e)

    def e_Literal(self, e: A.Literal):
        kind = {"int": T.INT, "uint": T.UINT, "float": T.FLOAT, "half": T.HALF,
                "double": T.DOUBLE, "bool": T.BOOL, "string": T.STRING.with_const()}[e.kind]
        return replace(e, type=kind)

    def e_Name(self, e: A.Name):
        sym = self.lookup(e.name)
        if sym is None:
            raise self.error("X3004", f"undeclared identifier '{e.name}'", e.loc)
        if sym.kind == "type":
            raise self.error("X3000", f"syntax error: unexpected token '{e.name}'", e.loc)
        if sym.kind == "func":
            return replace(e, type=T.FunctionType(e.name))
        t = sym.type.with_const(True) if sym.const else sym.type
        return replace(e, type=t, decl=sym.decl)

    def numeric(self, e, loc):
        if not isinstance(e.type, T.NumericType):
            raise self.error("X3022", "scalar, vector, or matrix expected", loc)
        return e.type

    def e_Unary(self, e: A.Unary):
        v = self.expr(e.operand)
        t = self.numeric(v, e.loc)
        if e.op in ("++", "--"):
            self.lvalue(v, e.loc)
            return replace(e, operand=v, type=t.with_const(False))
        if e.op == "!":
            return replace(e, operand=v, type=t.with_base("bool").with_const())
        if e.op == "~":
            self.bitwise(t, e.loc)
        base = "int" if t.base == "bool" else t.base
        return replace(e, operand=v, type=t.with_base(base).with_const())

    def e_Postfix(self, e: A.Postfix):
        v = self.expr(e.operand)
        t = self.numeric(v, e.loc)
        self.lvalue(v, e.loc)
        return replace(e, operand=v, type=t.with_const())

    def bitwise(self, t: T.NumericType, loc) -> None:
        if t.base not in ("int", "uint"):
            raise self.error("X3082", "int or unsigned int type required", loc)
        raise self.error("X3535", "Bitwise operations not supported on legacy targets.", loc)

    def binary_type(self, op, a: T.NumericType, b: T.NumericType, loc) -> T.NumericType:
        shape = T.elementwise_shape(a, b)
        if shape is None:
            raise self.error("X3020", "type mismatch", loc)
        s, truncated = shape
        if truncated:
            self.diag.warning("X3206", _TRUNCATION, loc)
        if op in _COMPARE or op in ("&&", "||"):
            base = "bool"
        else:
            base = T.BASES[max(T.rank(a.base), T.rank(b.base))]
            if base == "bool":
                base = "int"
        return s.with_base(base).with_const()

    def e_Binary(self, e: A.Binary):
        left, right = self.expr(e.left), self.expr(e.right)
        a, b = self.numeric(left, e.loc), self.numeric(right, e.loc)
        if e.op in _BITWISE:
            self.bitwise(a if a.base not in ("int", "uint") else b, e.loc)
        t = self.binary_type(e.op, a, b, e.loc)
        operand = t.with_base("bool" if e.op in ("&&", "||") else
                              T.BASES[max(T.rank(a.base), T.rank(b.base))])
        left = self.convert_operand(left, operand)
        right = self.convert_operand(right, operand)
        return replace(e, left=left, right=right, type=t)

    def convert_operand(self, e, t: T.NumericType):
        """Operands of an elementwise operation take the result's shape (a scalar is
        broadcast, a longer vector truncated) and the operation's base type."""
        if e.type == t.with_const(False):
            return e
        if e.type.count == 1 and t.count == 1 and e.type.base == t.base:
            return e
        return A.Cast(e.loc, t.with_const(False), (), e, True, type=t.with_const(False))

    def lvalue(self, e, loc) -> None:
        """Refuse writes to what cannot be written (X3025)."""
        if isinstance(e, A.Name):
            sym = self.lookup(e.name)
            if sym.scope == "global" and not sym.static:
                raise self.error("X3025", _GLOBAL_CONST, loc)
            if sym.const:
                raise self.error("X3025", "l-value specifies const object", loc)
            return
        if isinstance(e, A.Member):
            if e.swizzle is not None and len(set(e.swizzle)) != len(e.swizzle):
                raise self.error("X3025", "l-value specifies const object", loc)
            self.lvalue(e.base, loc)
            return
        if isinstance(e, A.Index):
            self.lvalue(e.base, loc)
            return
        if isinstance(e, A.Cast) and e.implicit:
            self.lvalue(e.operand, loc)
            return
        raise self.error("X3025", "l-value specifies const object", loc)

    def e_Assign(self, e: A.Assign):
        target = self.expr(e.target)
        value = self.expr(e.value)
        self.lvalue(target, e.loc)
        if e.op != "=":
            op = e.op[:-1]
            a, b = self.numeric(target, e.loc), self.numeric(value, e.loc)
            if op in _BITWISE:
                self.bitwise(a if a.base not in ("int", "uint") else b, e.loc)
            self.binary_type(op, a, b, e.loc)
        value = self.coerce(value, target.type.with_const(False), e.loc)
        return replace(e, target=target, value=value, type=target.type.with_const(False))

    def e_Conditional(self, e: A.Conditional):
        cond = self.expr(e.cond)
        self.numeric(cond, e.loc)
        a, b = self.expr(e.then), self.expr(e.otherwise)
        if isinstance(a.type, T.NumericType) and isinstance(b.type, T.NumericType):
            ta, tb = a.type, b.type
            shape = T.elementwise_shape(ta, tb)
            if shape is None or ta.kind == tb.kind == "matrix" and not (
                    (ta.rows <= tb.rows and ta.cols <= tb.cols) or
                    (tb.rows <= ta.rows and tb.cols <= ta.cols)):
                raise self.error("X3020", "type mismatch between conditional values", e.loc)
            c, v = cond.type, shape[0]
            same = (c.kind, c.rows, c.cols) == (v.kind, v.rows, v.cols)
            if c.count > 1 and v.count > 1 and not same and not (c.count == v.count and all(
                    x.kind != "matrix" or 1 in (x.rows, x.cols) for x in (c, v))):
                # a per-component choice needs a condition of the value's size (a scalar
                # value is broadcast to the condition's shape)
                raise self.error("X3020", "dimension of conditional does not match value",
                                 e.loc)
            if c.count > 1 and v.count == 1:
                shape = (c.with_base(v.base), shape[1])
            s, truncated = shape
            if truncated:
                self.diag.warning("X3206", _TRUNCATION, e.loc)
            t = s.with_base(T.BASES[max(T.rank(a.type.base), T.rank(b.type.base))])
            a, b = self.convert_operand(a, t), self.convert_operand(b, t)
            return replace(e, cond=cond, then=a, otherwise=b, type=t.with_const())
        if a.type != b.type:
            raise self.error("X3020", "type mismatch between conditional values", e.loc)
        return replace(e, cond=cond, then=a, otherwise=b, type=a.type.with_const())

    def e_Cast(self, e: A.Cast):
        v = self.expr(e.operand)
        if e.implicit:
            return replace(e, operand=v)
        t = self.resolve(e.target, (), e.dims)
        if not T.explicit_conversion(v.type, t):
            raise self.error("X3017", f"cannot convert from '{v.type}' to '{t}'",
                             e.target.loc)
        return replace(e, operand=v, target=t, type=t.with_const())

    def e_Construct(self, e: A.Construct):
        t = self.named_type(e.target)
        args = tuple(self.expr(a) for a in e.args)
        if not isinstance(t, T.NumericType):
            raise self.error("X3037", "constructors only defined for numeric base types",
                             e.loc)
        total = 0
        for a in args:
            n = T.components(a.type) if isinstance(a.type, T.NumericType) else None
            if n is None:
                raise self.error("X3017", f"cannot convert from '{a.type}' to '{t}'", a.loc)
            total += n
        if total != t.count and not (t.count == 1 and len(args) == 1):
            raise self.error("X3014", "incorrect number of arguments to numeric-type "
                             "constructor", e.loc)
        return replace(e, args=args, type=t.with_const())

    def e_Comma(self, e: A.Comma):
        items = tuple(self.expr(x) for x in e.exprs)
        return replace(e, exprs=items, type=items[-1].type)

    def e_InitList(self, e: A.InitList):
        raise self.error("X3000", "syntax error: unexpected token '{'", e.loc)

    def e_Compile(self, e: A.Compile):
        # `compile vs_2_0 f(args)` passes args to f's uniform parameters only; its varying
        # parameters come from the pipeline, so the call is not checked as a call
        sym = self.lookup(e.call.name)
        if sym is not None and sym.kind == "func" and sym.overloads:
            defined = [o for o in sym.overloads if o[1]] or sym.overloads
            call = replace(e.call, function=defined[0][0])
        else:
            call = self.expr(e.call)
        return replace(e, call=call, type=T.ObjectType("vertexshader" if e.profile.startswith(
            "vs") else "pixelshader"))

    def e_StateRef(self, e: A.StateRef):
        v = self.expr(e.expr)
        return replace(e, expr=v, type=v.type)

    def e_AsmBlock(self, e: A.AsmBlock):
        return e

    # ------------------------------------------------------------------ members, indexing
    def e_Member(self, e: A.Member):
        base = self.expr(e.base)
        t = base.type
        def bad():
            return self.error("X3018", f"invalid subscript '{e.name}'", e.loc)

        if isinstance(t, T.StructType):
            f = t.field(e.name)
            if f is None:
                raise bad()
            ft = f.type.with_const(True) if t.const else f.type
            return replace(e, base=base, type=ft)
        if not isinstance(t, T.NumericType):
            raise bad()
        if t.kind == "matrix":
            comps = self.matrix_swizzle(e.name, t)
        else:
            comps = self.vector_swizzle(e.name, t)
        if comps is None:
            raise bad()
        n = len(comps)
        rt = T.scalar(t.base) if n == 1 else T.vector(t.base, n)
        if t.const:
            rt = rt.with_const()
        return replace(e, base=base, type=rt, swizzle=tuple(comps))

    def vector_swizzle(self, name: str, t: T.NumericType):
        for pattern, letters in ((_SWIZZLE_XYZW, "xyzw"), (_SWIZZLE_RGBA, "rgba")):
            if pattern.match(name):
                comps = [letters.index(c) for c in name]
                if max(comps) >= t.cols:
                    return None
                return comps
        return None

    def matrix_swizzle(self, name: str, t: T.NumericType):
        if _MATRIX_M.match(name):
            comps = [(int(name[i + 2]), int(name[i + 3])) for i in range(0, len(name), 4)]
        elif _MATRIX_1.match(name):
            comps = [(int(name[i + 1]) - 1, int(name[i + 2]) - 1)
                     for i in range(0, len(name), 3)]
        else:
            return None
        if any(r >= t.rows or c >= t.cols for r, c in comps):
            return None
        return comps

    def e_Index(self, e: A.Index):
        base = self.expr(e.base)
        index = self.expr(e.index)
        t = base.type
        if isinstance(t, T.ArrayType):
            et, length = t.element, t.length
        elif isinstance(t, T.NumericType) and t.kind == "vector":
            et, length = T.scalar(t.base), t.cols
        elif isinstance(t, T.NumericType) and t.kind == "matrix":
            et, length = T.vector(t.base, t.cols), t.rows
        else:
            raise self.error("X3121", "array, matrix, vector, or indexable object type "
                             "expected in index expression", e.index.loc)
        if not isinstance(index.type, T.NumericType) or index.type.count != 1:
            raise self.error("X3120", "invalid type for index - index must be a scalar, or a "
                             "vector with the correct number of dimensions", e.index.loc)
        k = self.constant(e.index)
        if k is not None and not 0 <= int(k) < length:
            raise self.error("X3504", "array index out of bounds", e.index.loc)
        if t.const:
            et = et.with_const()
        return replace(e, base=base, index=index, type=et)

    # ------------------------------------------------------------------ calls
    def e_Call(self, e: A.Call):
        args = tuple(self.expr(a) for a in e.args)
        sym = self.lookup(e.name)
        if sym is not None and sym.kind == "func" and sym.overloads:
            sigs = signatures(e.name)
            picked = self.pick_user(e, args, sym, fall_back=bool(sigs))
            if picked is not None:
                return picked
        if e.name == "mul" and len(args) == 2:
            return self.mul(e, args)
        if signatures(e.name):
            return self.intrinsic(e, args)
        if sym is not None and sym.kind == "var":
            raise self.error("X3005", f"'{e.name}': identifier represents a variable, not a "
                             f"function", e.loc)
        raise self.error("X3004", f"undeclared identifier '{e.name}'", e.loc)

    _METHODS = {"Sample": 0, "SampleBias": 1, "SampleLevel": 1, "SampleGrad": 2}
    _COORDS = {"texture1d": 1, "texture2d": 2, "texture3d": 3, "texturecube": 3,
               "texture1darray": 2, "texture2darray": 3, "texturecubearray": 4, "texture": 4}

    def e_MethodCall(self, e: A.MethodCall):
        """Texture methods: Sample(s, uv), SampleBias(s, uv, bias), SampleLevel(s, uv, lod),
        SampleGrad(s, uv, ddx, ddy); float4 results, coordinates sized by the texture."""
        base = self.expr(e.base)
        args = tuple(self.expr(a) for a in e.args)
        t = base.type
        if not isinstance(t, T.ObjectType) or not t.is_texture or e.name not in self._METHODS:
            raise self.error("X3018", f"invalid subscript '{e.name}'", e.loc)
        extra = self._METHODS[e.name]
        n = self._COORDS.get(t.kind, 4)
        if len(args) != 2 + extra + (1 if e.name == "SampleGrad" else 0) and \
                len(args) != 3 + extra + (1 if e.name == "SampleGrad" else 0):
            raise self.error("X3013", f"'{e.name}': no matching {len(args)} parameter "
                             f"intrinsic method", e.loc)
        s = args[0]
        if not (isinstance(s.type, T.ObjectType) and s.type.is_sampler):
            raise self.error("X3013", f"'{e.name}': no matching {len(args)} parameter "
                             f"intrinsic method", e.loc)
        coord = T.vector("float", n) if n > 1 else T.FLOAT
        out = [s, self.coerce(args[1], coord, args[1].loc)]
        for a in args[2:]:
            out.append(self.coerce(a, a.type if not isinstance(a.type, T.NumericType)
                                   else a.type.with_base("float").with_const(False), a.loc))
        return replace(e, base=base, args=tuple(out), type=T.vector("float", 4).with_const())

    def cost(self, src: T.Type, dst: T.Type) -> int | None:
        """Ranking of an argument's conversion: 0 exact, +1 for a change of base type, +2 for
        another shape, +4 for a truncation (so int2 -> int beats int2 -> uint, and a
        broadcast beats a truncation)."""
        how = T.implicit_conversion(src, dst)
        if how is None:
            return None
        if how == "same":
            return 0
        if not (isinstance(src, T.NumericType) and isinstance(dst, T.NumericType)):
            return 2
        if src.count == dst.count == 1:      # float, float1, float1x1 rank alike
            return int(src.base != dst.base)
        shape = (src.kind, src.rows, src.cols) != (dst.kind, dst.rows, dst.cols)
        return (4 if how == "truncate" else 2 * shape) + (src.base != dst.base)

    def pick_user(self, e, args, sym, fall_back: bool):
        n = len(args)
        fits = [o for o in sym.overloads
                if sum(1 for p in o[0].params if p.default is None) <= n <= len(o[0].params)]
        if not fits:
            if fall_back:
                return None
            raise self.error("X3013", f"'{e.name}': function does not take {_plural(n)}",
                             e.loc)
        ranked = []
        for o in fits:
            costs = [self.cost(a.type, p.vtype) for a, p in zip(args, o[0].params)]
            if None not in costs:
                ranked.append((costs, o))
        if not ranked:
            if fall_back:
                return None
            if len(fits) == 1:
                for a, p in zip(args, fits[0][0].params):
                    self.coerce(a, p.vtype, a.loc)
            raise self.error("X3013", f"'{e.name}': no matching {n} parameter function",
                             e.loc)
        least = min(sum(r[0]) for r in ranked)
        best = [r for r in ranked if sum(r[0]) == least]
        if len(best) > 1:
            raise self.error("X3067", f"'{e.name}': ambiguous function call", e.loc)
        proto, _, key = best[0][1]
        out_args = []
        for a, p in zip(args, proto.params):
            if "out" in p.modifiers or "inout" in p.modifiers:
                self.lvalue(a, e.loc)
            out_args.append(self.coerce(a, p.vtype.with_const(False), e.loc))
        if self.current_key is not None:
            self.calls.setdefault(self.current_key, set()).add(key)
        return replace(e, args=tuple(out_args), type=proto.vtype.with_const(), function=proto)

    def no_intrinsic(self, e, n: int):
        sigs = signatures(e.name)
        err = self.error("X3013", f"'{e.name}': intrinsic function does not take "
                         f"{_plural(n)}", e.loc)
        self.diag.error("X3013", "Possible intrinsic functions are:", e.loc)
        for s in sigs:
            self.diag.error("X3013", f"    {s.listing()}", e.loc)
        return err

    def intrinsic(self, e, args):
        best = None
        for sig in signatures(e.name):
            if len(sig.params) != len(args):
                continue
            bound = self.bind(sig, args, e.loc)
            if bound is not None and (best is None or bound[0] < best[0]):
                best = bound + (sig,)
        if best is None:
            raise self.no_intrinsic(e, len(args))
        _, params, ret, truncated, sig = best
        if truncated:
            self.diag.warning("X3206", f"'{e.name}': {_TRUNCATION}", e.loc)
        out_args = []
        for a, pt, (_, _, is_out) in zip(args, params, sig.params):
            if is_out:
                self.lvalue(a, e.loc)
                out_args.append(a)
            elif T.implicit_conversion(a.type, pt) == "same" or isinstance(pt, T.ObjectType):
                out_args.append(a)
            else:
                out_args.append(A.Cast(a.loc, pt, (), a, True, type=pt))
        if e.name == "pow" and self.constant(e.args[0]) is not None and \
                self.constant(e.args[0]) < 0:
            self.diag.warning("X3571", "pow(f, e) will not work for negative f, use abs(f) or "
                              "conditionally handle negative values if you expect them", e.loc)
        return replace(e, args=tuple(out_args), type=ret.with_const(), function=e.name)

    def bind(self, sig, args, call_loc):
        """(cost, parameter types, return type, truncated) of `sig` for `args`, or None."""
        templ = [a.type for a, (spec, _, _) in zip(args, sig.params)
                 if spec in ("T", "N", "V", "M")]
        if any(isinstance(a.type, T.NumericType) and a.type.kind == "matrix"
               for a, (spec, _, _) in zip(args, sig.params) if spec == "V"):
            return None                 # a one-row matrix is no vector to these functions
        shape = None
        truncated = False
        for t in templ:
            if not isinstance(t, T.NumericType):
                return None
            if shape is None:
                shape = t
                continue
            r = T.elementwise_shape(shape, t)
            if r is None:
                return None
            new, cut = r
            truncated |= cut
            shape = new.with_base(T.BASES[max(T.rank(shape.base), T.rank(t.base))])
        specs = {s for s, _, _ in sig.params}
        if shape is not None:
            if "V" in specs and shape.kind == "matrix":
                return None
            if "M" in specs and shape.kind == "vector":
                return None
            base = shape.base
            if "N" not in specs or base == "bool" and sig.name not in ("all", "any"):
                if base not in ("half", "float", "double"):
                    base = "float"
            if "V" in specs and shape.kind == "scalar" and sig.name not in ("dot",):
                shape = T.scalar(base)
            shape = shape.with_base(base).with_const(False)

        def fixed(spec):
            if spec in ("T", "N", "V", "M"):
                return shape
            if spec == "S":
                return T.scalar(shape.base)
            if spec == "B":
                return shape.with_base("bool")
            if spec == "I":
                return shape.with_base("int")
            if spec == "MT":
                return shape if shape.kind == "scalar" else \
                    T.matrix(shape.base, shape.cols, shape.rows)
            if spec == "void":
                return T.VOID
            if spec.startswith("sampler"):
                return T.ObjectType(spec.lower())
            return self.named_type(A.TypeRef(None, spec))

        params = [fixed(spec) for spec, _, _ in sig.params]
        cost = 0
        for a, pt, (spec, _, is_out) in zip(args, params, sig.params):
            if isinstance(pt, T.ObjectType):
                at = a.type
                if not (isinstance(at, T.ObjectType) and at.is_sampler and
                        at.kind in (pt.kind, "sampler")):
                    return None
                if isinstance(a, A.Name) and self.lookup(a.name).scope == "local":
                    raise self.error("X3538", "Sampler parameter must come from a literal "
                                     "expression.", call_loc)
                continue
            if is_out:
                if T.implicit_conversion(pt, a.type) is None:
                    return None
                continue
            how = T.implicit_conversion(a.type, pt)
            if how is None or how == "truncate" and pt.kind == "scalar" and spec not in (
                    "T", "N", "V", "M", "S"):
                return None             # a fixed scalar parameter takes no vector
            if how == "truncate":
                truncated = True
            c = self.cost(a.type, pt)
            cost += c
        ret = fixed(sig.ret)
        return cost, params, ret, truncated

    def mul(self, e, args):
        a, b = args
        ta, tb = a.type, b.type
        if not isinstance(ta, T.NumericType) or not isinstance(tb, T.NumericType):
            raise self.no_intrinsic(e, 2)
        base = T.BASES[max(T.rank(ta.base), T.rank(tb.base))]
        if base == "bool":
            base = "int"
        warn = False
        if ta.kind == "scalar":
            rt = tb.with_base(base)
        elif tb.kind == "scalar":
            rt = ta.with_base(base)
        elif ta.kind == "vector" and tb.kind == "vector":
            rt, warn = T.scalar(base), ta.cols != tb.cols
        elif ta.kind == "vector":
            rt, warn = T.vector(base, tb.cols), ta.cols != tb.rows
        elif tb.kind == "vector":
            rt, warn = T.vector(base, ta.rows), ta.cols != tb.cols
        else:
            rt, warn = T.matrix(base, ta.rows, tb.cols), ta.cols != tb.rows
        if warn:
            self.diag.warning("X3206", f"'mul': {_TRUNCATION}", e.loc)
        return replace(e, args=args, type=rt.with_const(), function="mul")


def check(program: A.Program, diagnostics: Diagnostics, profile: str | None = None,
          entry: str | None = None, majority: str | None = None) -> A.Program:
    """The typed program (see Checker); raises CompileError when there were errors.
    `majority` is the default packing of matrices (column_major unless given)."""
    return Checker(diagnostics, profile, entry, majority).check(program)


def _ends_case(stmts) -> bool:
    """Whether a case's statements can leave the switch: a break or return in them, also
    inside an if or a block, but not one of a nested loop or switch (its own break)."""
    for st in stmts:
        if isinstance(st, (A.Break, A.Return)):
            return True
        if isinstance(st, A.Block) and _ends_case(st.stmts):
            return True
        if isinstance(st, A.If) and (_ends_case((st.then,)) or
                                     (st.otherwise is not None and _ends_case((st.otherwise,)))):
            return True
    return False
