"""Lowering: the checked tree of one entry point -> a straight list of IR instructions.

Every value is a list of *components* in HLSL's flat order (a matrix row by row, a struct
field by field, an array element by element).  A component is a literal float, or a lane
of a register: ``(base, lane, negated)`` where base is a :class:`~.ir.VReg`, an input
:class:`~.ir.Reg` or a uniform's :class:`~.ir.ConstRef`; samplers are ``(ConstRef(name, 0,
's'), -1, False)``.  Variables map to their components, so

- functions are inlined (no recursion in HLSL), in/out/inout are copies in and out;
- structs and arrays are component lists; constant indices select components;
- operations on literals are folded in float32 (as fxc folds);
- loops are unrolled and branches flattened: each path has an *alive* condition (a 0/1
  component, None for "always"); an assignment on a path keeps the old value where the
  path is not taken (``cmp`` in pixel shaders, ``mad`` in vertex shaders, as fxc selects),
  `return`, `break` and `continue` switch the path off, `discard`/`clip` kill where alive.

Intrinsics expand to the instruction sequences fxc uses (normalize -> nrm or dp/rsq/mul,
lerp -> lrp in pixel shaders and add/mad in vertex shaders, sin/cos -> range reduction and
sincos, tex2D -> texld ...).  The instructions still name virtual registers and unplaced
uniforms and literals: :mod:`.codegen` finishes the job.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import ast as A
from . import types as T
from .diagnostics import CompileError, Diagnostics
from .intrinsic_lowering import lower_intrinsic, lower_method
from .ir import ConstRef, Ins, Lit, Reg, Src, VReg

__all__ = ["Lowered", "lower", "Profile", "profile_info", "UniformUse", "uniform_layout",
           "registers"]

F32 = np.float32
_MAX_UNROLL = 1024


@dataclass(frozen=True)
class Profile:
    """A compile target: `kind` 'vs'/'ps', `version` (2, 0) / (2, 1) for 2_a/2_b / (3, 0)."""
    name: str
    kind: str
    version: tuple

    @property
    def asm_version(self) -> str:
        minor = "x" if self.version == (2, 1) else str(self.version[1])
        return f"{self.kind}_{self.version[0]}_{minor}"


_PROFILES = {"vs_1_1": (1, 1), "vs_2_0": (2, 0), "vs_2_a": (2, 1), "vs_2_sw": (2, 1),
             "vs_3_0": (3, 0), "vs_3_sw": (3, 0), "ps_2_0": (2, 0), "ps_2_a": (2, 1),
             "ps_2_b": (2, 1), "ps_2_sw": (2, 1), "ps_3_0": (3, 0), "ps_3_sw": (3, 0)}


def profile_info(name: str) -> Profile | None:
    """The Profile of a target name (`ps_2_0` ...), None for one this compiler has not."""
    v = _PROFILES.get(name)
    return None if v is None else Profile(name, name[:2], v)


@dataclass
class UniformUse:
    """A uniform the program reads: its declaration's name, type, default value and which
    registers of it are read (code generation keeps the used range only)."""
    name: str
    type: T.Type
    decl: object
    order: int
    used: set = field(default_factory=set)
    sampler: bool = False


@dataclass
class Lowered:
    """The lowered entry point: instructions, the uniforms read, the inputs and outputs."""
    code: list
    uniforms: dict
    inputs: list            # (Reg('in', usage, index), lanes used)
    outputs: list           # (Reg('out', usage, index), n lanes)
    samplers: dict          # uniform name -> texture type ('2d', 'cube', 'volume')
    invalid_inputs: dict    # input Reg -> (message, loc) of a semantic the profile lacks


def _f(x) -> float:
    return float(F32(x))


def _is_lit(c) -> bool:
    return isinstance(c, float)


_FOLD1 = {
    "mov": lambda a: a, "abs": lambda a: abs(a), "frc": lambda a: a - math.floor(a),
    "rcp": lambda a: (math.inf if a == 0 else 1.0 / a),
    "rsq": lambda a: (math.inf if a == 0 else 1.0 / math.sqrt(abs(a))),
    "exp": lambda a: 2.0 ** a if a < 128 else math.inf,
    "log": lambda a: (-math.inf if a == 0 else math.log2(abs(a))),
}
_FOLD2 = {
    "add": lambda a, b: a + b, "mul": lambda a, b: a * b,
    "min": lambda a, b: a if a < b else b, "max": lambda a, b: a if a >= b else b,
    "slt": lambda a, b: 1.0 if a < b else 0.0, "sge": lambda a, b: 1.0 if a >= b else 0.0,
    "pow": lambda a, b: abs(a) ** b if a != 0 or b > 0 else (1.0 if b == 0 else math.inf),
}
_FOLD3 = {
    "mad": lambda a, b, c: a * b + c, "cmp": lambda a, b, c: b if a >= 0 else c,
    "lrp": lambda a, b, c: a * (b - c) + c,
}
#: Instructions whose sources are single components (a replicate swizzle).
SCALAR_OPS = ("rcp", "rsq", "exp", "log", "pow")


class _Path:
    """A loop being unrolled or a switch (`kind`): the paths that left it by break and (a
    loop) by continue, as 0/1 components."""

    def __init__(self, kind: str):
        self.kind = kind
        self.broken = 0.0
        self.continued = 0.0


class _Dynamic(Exception):
    """The loop being unrolled has a run-time condition: lower it as a rep loop."""


def _assigned(node) -> list:
    """Keys of the variables a statement may assign (targets of assignments, ++/--, out
    arguments, declarations are local to it and left out)."""
    keys: list = []

    def root(e):
        while isinstance(e, (A.Member, A.Index)) or (isinstance(e, A.Cast) and e.implicit):
            e = e.base if not isinstance(e, A.Cast) else e.operand
        return id(e.decl) if isinstance(e, A.Name) and e.decl is not None else None

    def visit(x):
        if isinstance(x, A.Assign) or (isinstance(x, (A.Unary, A.Postfix)) and
                                       x.op in ("++", "--")):
            k = root(x.target if isinstance(x, A.Assign) else x.operand)
            if k is not None and k not in keys:
                keys.append(k)
        if isinstance(x, A.Call) and isinstance(x.function, A.FunctionDecl):
            for a, p in zip(x.args, x.function.params):
                if "out" in p.modifiers or "inout" in p.modifiers:
                    k = root(a)
                    if k is not None and k not in keys:
                        keys.append(k)
        if isinstance(x, A.Call) and x.function in ("sincos", "modf", "frexp"):
            for a in x.args[1:]:
                k = root(a)
                if k is not None and k not in keys:
                    keys.append(k)
        if isinstance(x, (tuple, list)):
            for y in x:
                visit(y)
        elif hasattr(x, "__dataclass_fields__"):
            for name in x.__dataclass_fields__:
                if name not in ("type", "decl", "function", "loc", "vtype"):
                    visit(getattr(x, name))

    visit(node)
    return keys


def _path_key(c):
    return ("lit", c) if _is_lit(c) else (id(c[0]), c[1], c[2])


def _same(a, b) -> bool:
    if _is_lit(a) or _is_lit(b):
        return _is_lit(a) and _is_lit(b) and a == b
    return a[0] is b[0] and a[1] == b[1] and a[2] == b[2]


_UNROLL = "unable to unroll loop, loop does not appear to terminate in a timely manner (1024 " \
    "iterations), use the [unroll(n)] attribute to force an exact higher number"


class _Frame:
    """An inlined call: its return value so far."""

    def __init__(self):
        self.ret = None


class Lowerer:
    """One entry point of a checked program, for one profile."""

    def __init__(self, program: A.Program, profile: Profile, diag: Diagnostics,
                 flags: int = 0) -> None:
        self.program = program
        self.profile = profile
        self.ps = profile.kind == "ps"
        self.diag = diag
        self.flags = flags
        self.code: list[Ins] = []
        self.env: dict[int, list] = {}
        self.uniforms: dict[str, UniformUse] = {}
        self.globals: dict[int, A.VarDecl] = {}
        self.statics: set[int] = set()
        self.functions: dict = {}
        self.inputs: dict = {}
        self.samplers: dict[str, str] = {}
        self.alive = 1.0            # the current path's condition (1.0: always)
        self.overlay: dict = {}     # variable -> {component: (path, value on that path)}
        self.parents: dict = {}     # path -> the path it branched from
        self.returns = 0            # return statements lowered so far
        self.signs: dict = {}       # a comparison's 0/1 component -> (t, t < 0 or t >= 0)
        self.seen: dict = {}        # operation and sources -> the VReg that holds it
        self.may_loop = False       # may the loop being unrolled run at run time instead?
        self.stmt_loc = None
        self.loops: list[_Path] = []
        self.frames: list[_Frame] = []
        for d in self._decls(program.decls):
            if isinstance(d, A.VarDecl):
                self.globals[id(d)] = d
            elif isinstance(d, A.FunctionDecl) and d.body is not None:
                self.functions[(d.name, tuple(p.vtype for p in d.params))] = d
        self.order = {id(d): k for k, d in enumerate(
            x for x in self._decls(program.decls) if isinstance(x, A.VarDecl))}

    @staticmethod
    def _decls(decls):
        for d in decls:
            if isinstance(d, A.Buffer):
                yield from Lowerer._decls(d.decls)
            else:
                yield d

    # ------------------------------------------------------------------ messages
    def error(self, code: str, message: str, loc) -> CompileError:
        return self.diag.error(code, message, loc)

    # ------------------------------------------------------------------ emission
    def emit(self, op, srcs, width, sat=False, extra=None) -> list:
        """Emit `op` on source component lists into a new register; its components.  The
        same operation on the same sources is emitted once (values never change)."""
        srcs = [self.src(s, width) for s in srcs]
        return self.once(op, srcs, tuple(range(width)), sat, extra)

    def once(self, op, srcs, mask, sat=False, extra=None) -> list:
        key = (op, tuple((s.base if not isinstance(s.base, VReg) else id(s.base),
                          tuple(s.swizzle[k] for k in mask), s.neg, s.abs) for s in srcs),
               mask, sat, extra)
        d = self.seen.get(key)
        if d is None:
            d = self.seen[key] = VReg()
            self.code.append(Ins(op, d, mask, srcs, sat, extra))
        return [(d, k, False) for k in range(len(mask))]

    def src(self, comps, width) -> Src:
        """A source reading `comps` (broadcast when one) into lanes 0..width-1."""
        if len(comps) == 1:
            comps = comps * width
        comps = list(comps[:width]) + [comps[width - 1]] * (4 - width) if width < 4 else comps
        if all(_is_lit(c) for c in comps):
            return Src(Lit(tuple(comps)))
        firsts = [c for c in comps if not _is_lit(c)]
        base, neg = firsts[0][0], firsts[0][2]
        if all(not _is_lit(c) and c[0] == base and c[2] == neg for c in comps):
            return Src(base, tuple(c[1] for c in comps), neg)
        return self.src(self.gather(comps[:width]), width)

    def gather(self, comps) -> list:
        """Copy mixed components into one new register (one mov per source group)."""
        d = VReg()
        groups: dict = {}
        for k, c in enumerate(comps):
            key = ("lit",) if _is_lit(c) else (c[0], c[2])
            groups.setdefault(key, []).append(k)
        for key, lanes in groups.items():
            if key == ("lit",):
                full = [0.0] * 4
                for k in lanes:
                    full[k] = comps[k]
                src = Src(Lit(tuple(full)))
            else:
                c0 = comps[lanes[0]]
                sw = [c0[1]] * 4
                for k in lanes:
                    sw[k] = comps[k][1]
                src = Src(c0[0], tuple(sw), c0[2])
            self.code.append(Ins("mov", d, tuple(lanes), [src]))
        return [(d, k, False) for k in range(len(comps))]

    def op(self, name, args, width=None, sat=False) -> list:
        """`name` elementwise on component lists (broadcasting single components), folded
        when every component is a literal."""
        if width is None:
            width = max(len(a) for a in args)
        args = [a * width if len(a) == 1 else a[:width] for a in args]
        if width > 4:                   # a matrix: one instruction per four components
            out = []
            for k in range(0, width, 4):
                out.extend(self.op(name, [a[k:k + 4] for a in args], min(4, width - k), sat))
            return out
        if all(_is_lit(c) for a in args for c in a):
            fold = _FOLD1.get(name) or _FOLD2.get(name) or _FOLD3.get(name)
            if fold is not None:
                out = []
                for k in range(width):
                    with np.errstate(all="ignore"):
                        try:
                            v = fold(*[a[k] for a in args])
                        except (OverflowError, ZeroDivisionError, ValueError):
                            v = math.nan
                    if sat:
                        v = min(max(v, 0.0), 1.0)
                    out.append(_f(v))
                return out
        if name in SCALAR_OPS:          # one instruction per component, into one register
            per_lane = [[self.src([a[k]], 1) for a in args] for k in range(width)]
            key = (name, tuple(tuple((s.base if not isinstance(s.base, VReg) else id(s.base),
                                      s.swizzle[0], s.neg) for s in lane) for lane in per_lane),
                   sat)
            d = self.seen.get(key)
            if d is None:
                d = self.seen[key] = VReg()
                for k, srcs in enumerate(per_lane):
                    self.code.append(Ins(name, d, (k,), srcs, sat))
            return [(d, k, False) for k in range(width)]
        if name == "mov" and not sat:
            return list(args[0])
        return self.emit(name, args, width, sat)

    # ------------------------------------------------------------------ arithmetic helpers
    @staticmethod
    def neg(comps) -> list:
        return [(_f(-c) if _is_lit(c) else (c[0], c[1], not c[2])) for c in comps]

    def add(self, a, b):
        if all(c == 0.0 and _is_lit(c) for c in b) and len(b) <= len(a):
            return list(a)
        if all(c == 0.0 and _is_lit(c) for c in a) and len(a) <= len(b):
            return list(b)
        return self.op("add", [a, b])

    def sub(self, a, b):
        return self.add(a, self.neg(b))

    def mul(self, a, b):
        n = max(len(a), len(b))
        strict = self.flags & 0x2000        # D3DXSHADER_IEEE_STRICTNESS keeps x * 0
        if not strict and (all(_is_lit(c) and c == 0.0 for c in a) or
                           all(_is_lit(c) and c == 0.0 for c in b)):
            return [0.0] * n
        if all(_is_lit(c) and c == 1.0 for c in b) and len(b) <= len(a):
            return list(a)
        if all(_is_lit(c) and c == 1.0 for c in a) and len(a) <= len(b):
            return list(b)
        return self.op("mul", [a, b])

    def mad(self, a, b, c):
        return self.op("mad", [a, b, c])

    def rcp(self, a):
        return self.op("rcp", [a])

    def folded_dot(self, a, b):
        """dot(a, b) without an instruction when fxc folds it: all literal, or one side a
        literal vector with at most one non-zero component; else None."""
        if all(_is_lit(c) for c in a + b):
            return [_f(sum(F32(x) * F32(y) for x, y in zip(a, b)))]
        if all(_is_lit(c) for c in a) or all(_is_lit(c) for c in b):
            lits, vals = (a, b) if all(_is_lit(c) for c in a) else (b, a)
            terms = [(v, w) for v, w in zip(vals, lits) if w != 0.0]
            if not terms:
                return [0.0]
            if len(terms) == 1:
                v, w = terms[0]
                return self.neg([v]) if w == -1.0 else self.mul([v], [w])
        return None

    def dot(self, a, b):
        n = min(len(a), len(b))
        a, b = a[:n], b[:n]
        if n == 1:
            return self.mul(a, b)
        folded = self.folded_dot(a, b)
        if folded is not None:
            return folded
        if n == 2 and not self.ps:
            t = self.mul(a, b)
            return self.add([t[0]], [t[1]])
        return self.dots([(a, b)])

    def dots(self, pairs) -> list:
        """One dot product per pair, written into the lanes of one register (fxc's
        `dp4 r1.x ... dp4 r1.w` for a vector-matrix product)."""
        d = None
        out = []
        for k, (a, b) in enumerate(pairs):
            n = min(len(a), len(b))
            a, b = a[:n], b[:n]
            if (n in (3, 4) or (n == 2 and self.ps)) and self.folded_dot(a, b) is None:
                d = d or VReg()
                srcs = [self.src(a, n), self.src(b, n)]
                if n == 2:
                    srcs.append(self.src([0.0], 1))
                self.code.append(Ins({2: "dp2add", 3: "dp3", 4: "dp4"}[n], d, (k,), srcs))
                out.append((d, k, False))
                continue
            out.extend(self.dot(a, b))
        return out

    def select(self, cond, a, b):
        """cond ? a : b for a 0/1 condition (one component or one per lane)."""
        n = max(len(a), len(b), len(cond))
        if all(_is_lit(c) for c in cond):
            if len(cond) == 1:
                return list(a if cond[0] != 0.0 else b) if len(a) == len(b) else \
                    self.bcast(a if cond[0] != 0.0 else b, n)
            return [(x if c != 0.0 else y) for c, x, y in zip(cond, self.bcast(a, n),
                                                              self.bcast(b, n))]
        a, b = self.bcast(a, n), self.bcast(b, n)
        if all(x == y for x, y in zip(a, b)):
            return a
        if self.ps:
            signs = [self.signs.get(_path_key(c)) for c in self.bcast(cond, n)]
            if all(x is not None for x in signs) and len({below for _, below in signs}) == 1:
                # cond is a comparison's `t < 0` or `t >= 0`: one cmp on t selects
                t = [x for x, _ in signs]
                return self.op("cmp", [t, b, a] if signs[0][1] else [t, a, b], n)
            return self.op("cmp", [self.neg(cond), b, a], n)
        return self.mad(cond, self.sub(a, b), b)

    @staticmethod
    def bcast(comps, n):
        return list(comps) * n if len(comps) == 1 else list(comps[:n])

    def logical_or(self, a, b):
        """a or b for disjoint 0/1 conditions."""
        return self.add([a], [b])[0]

    def logical_and(self, a, b):
        return self.mul([a], [b])[0]

    def logical_not(self, a):
        out = self.add([1.0], self.neg([a]))[0]
        sign = None if _is_lit(a) else self.signs.get(_path_key(a))
        if sign is not None and not _is_lit(out):
            self.signs[_path_key(out)] = (sign[0], not sign[1])
        return out

    # comparisons give 0/1 per component
    def compare(self, op, a, b):
        n = max(len(a), len(b))
        a, b = self.bcast(a, n), self.bcast(b, n)
        if op in (">", "<="):
            a, b, op = b, a, {">": "<", "<=": ">="}[op]
        if all(_is_lit(c) for c in a + b):
            f = {"<": lambda x, y: x < y, ">=": lambda x, y: x >= y, "==": lambda x, y: x == y,
                 "!=": lambda x, y: x != y}[op]
            return [1.0 if f(x, y) else 0.0 for x, y in zip(a, b)]
        if not self.ps:
            if op == "<":
                return self.op("slt", [a, b])
            if op == ">=":
                return self.op("sge", [a, b])
            eq = self.mul(self.op("sge", [a, b]), self.op("sge", [b, a]))
            return eq if op == "==" else self.sub([1.0], eq)
        t = self.sub(a, b)
        if op in ("==", "!="):
            t = self.neg(self.mul(t, t))            # -(a-b)^2 >= 0 exactly when a == b
        below = op in ("<", "!=")                   # the result is t < 0 (else t >= 0)
        out = self.op("cmp", [t, [0.0] if below else [1.0], [1.0] if below else [0.0]])
        for c, x in zip(out, t):
            if not _is_lit(c):
                self.signs[_path_key(c)] = (x, below)
        return out

    def to_bool(self, comps, base):
        if base == "bool":
            return comps
        return self.compare("!=", comps, [0.0])

    def floor(self, a):
        return self.sub(a, self.op("frc", [a]))

    def trunc(self, a):
        """Round toward zero as fxc does for a float -> int conversion: floor, plus one
        for a negative value with a fraction."""
        if all(_is_lit(c) for c in a):
            return [_f(math.trunc(c)) if math.isfinite(c) else c for c in a]
        f = self.op("frc", [a])
        fl = self.sub(a, f)
        if self.ps:
            has_fraction = self.op("cmp", [self.neg(f), [0.0], [1.0]])
            adj = self.op("cmp", [a, [0.0], has_fraction])
        else:
            adj = self.mul(self.op("slt", [[0.0], f]), self.op("slt", [a, [0.0]]))
        return self.add(fl, adj)

    def convert(self, comps, src: T.Type, dst: T.Type):
        """Components of a value of type src as type dst (numeric base conversions)."""
        if not isinstance(dst, T.NumericType) or not isinstance(src, T.NumericType):
            return self.convert_aggregate(comps, src, dst)
        if len(comps) == 1 and dst.count > 1:
            comps = comps * dst.count
        elif src.kind == "matrix" and dst.kind == "matrix" and src.count != dst.count:
            comps = [comps[r * src.cols + c] for r in range(dst.rows) for c in range(dst.cols)]
        else:
            comps = comps[:dst.count]
        if dst.base == src.base or dst.base in ("float", "half", "double") or \
                src.base == "bool" or (dst.base in ("int", "uint") and src.base in ("int", "uint")):
            return list(comps)
        if dst.base == "bool":
            return self.to_bool(comps, src.base)
        return self.trunc(comps)

    def convert_aggregate(self, comps, src, dst):
        return self.convert_leaves(comps, _leaf_types(src), _leaf_types(dst))

    def convert_leaves(self, comps, src_leaves, dst_leaves):
        """Components converted one by one from their leaf types to the target's (a single
        source component is broadcast); objects are copied."""
        if len(src_leaves) == 1 and len(dst_leaves) > 1:
            comps, src_leaves = comps * len(dst_leaves), src_leaves * len(dst_leaves)
        out = []
        for c, s, d in zip(comps, src_leaves, dst_leaves):
            if isinstance(s, T.NumericType) and isinstance(d, T.NumericType):
                out.extend(self.convert([c], T.scalar(s.base), T.scalar(d.base)))
            else:
                out.append(c)
        return out

    # ------------------------------------------------------------------ variables
    def uniform_comps(self, d: A.VarDecl, name: str | None = None) -> list:
        name = name or d.name
        use = self.uniforms.get(name)
        t = d.vtype
        if use is None:
            sampler = isinstance(t, T.ObjectType) or (isinstance(t, T.ArrayType) and
                                                     isinstance(_leaf_types(t)[0], T.ObjectType))
            use = self.uniforms[name] = UniformUse(name, t, d, self.order.get(id(d), 0),
                                                   sampler=sampler)
        return uniform_layout(t, name)

    def read_var(self, decl, loc) -> list:
        key = id(decl)
        if key in self.env:
            return self.on_path(key)
        if key in self.globals:
            d = self.globals[key]
            if "static" in d.modifiers:
                comps = self.initial(d)
                self.env[key] = comps
                return comps
            return self.uniform_comps(d)
        raise self.error("X3004", f"undeclared identifier '{getattr(decl, 'name', '?')}'", loc)

    def initial(self, d) -> list:
        """A static or local variable's initial components (zero without an initializer)."""
        n = T.components(d.vtype) or 0
        if d.init is None or isinstance(d.init, A.SamplerState):
            return [0.0] * n
        if isinstance(d.init, A.InitList):
            comps = []
            for item in d.init.items:
                comps.extend(self.expr(item))
            src_leaves = [x for i in d.init.items for x in _leaf_types(i.type)]
            return self.convert_leaves(comps, src_leaves, _leaf_types(d.vtype))
        return list(self.expr(d.init))

    # ------------------------------------------------------------------ l-values
    def target(self, e):
        """(decl key, flat indices) of an assignable expression."""
        if isinstance(e, A.Name):
            key = id(e.decl)
            if key not in self.env:
                self.env[key] = list(self.read_var(e.decl, e.loc))
            return key, list(range(len(self.env[key])))
        if isinstance(e, A.Member):
            key, idx = self.target(e.base)
            return key, [idx[k] for k in self.member_indices(e)]
        if isinstance(e, A.Index):
            key, idx = self.target(e.base)
            k = self.const_index(e)
            n = T.components(e.type)
            return key, idx[k * n:(k + 1) * n]
        if isinstance(e, A.Cast) and e.implicit:
            return self.target(e.operand)
        raise self.error("X3025", "l-value specifies const object", e.loc)

    def member_indices(self, e: A.Member) -> list:
        t = e.base.type
        if isinstance(t, T.StructType):
            off = 0
            for f in t.fields:
                n = T.components(f.type)
                if f.name == e.name:
                    return list(range(off, off + n))
                off += n
        if t.kind == "matrix":
            return [r * t.cols + c for r, c in e.swizzle]
        return list(e.swizzle)

    def const_index(self, e: A.Index) -> int:
        k = self.expr(e.index)
        if not _is_lit(k[0]):
            raise self.error("X3500", "array reference cannot be used as an l-value; not "
                             "natively addressable", e.loc)
        return int(k[0])

    def assign(self, key, idx, comps) -> None:
        """Assign on the current path: elsewhere the variable keeps its value (a select);
        on this path and the paths inside it the new value is also known as is (the
        overlay), so that a loop counter stays a literal after a conditional break."""
        cur = self.env[key]
        overlay = self.overlay.setdefault(key, {})
        always = _is_lit(self.alive) and self.alive == 1.0
        if not always:
            new = list(comps)
            comps = self.select([self.alive], comps, [cur[i] for i in idx])
        for k, (i, c) in enumerate(zip(idx, comps)):
            cur[i] = c
            if always:
                overlay.pop(i, None)
            else:
                overlay[i] = (self.alive, new[k])

    def on_path(self, key) -> list:
        """A variable's components as seen on the current path."""
        comps = self.env[key]
        overlay = self.overlay.get(key)
        if not overlay:
            return comps
        out = list(comps)
        for i, (path, c) in overlay.items():
            if self.inside(self.alive, path):
                out[i] = c
        return out

    def inside(self, q, p) -> bool:
        """Is path q path p or one of the paths its branches made?"""
        while True:
            if _same(q, p):
                return True
            q = self.parents.get(_path_key(q))
            if q is None:
                return False

    def narrow(self, start, c):
        """The path `start and c`, remembered as a branch of start."""
        path = self.logical_and(start, c)
        if not _same(path, start):
            self.parents.setdefault(_path_key(path), start)
        return path

    # ------------------------------------------------------------------ expressions
    def expr(self, e) -> list:
        m = getattr(self, "e_" + type(e).__name__, None)
        if m is None:
            raise self.error("X3000", f"{type(e).__name__} is not a value in "
                             f"{self.profile.name}", e.loc)
        return m(e)

    def e_Literal(self, e):
        if e.kind == "bool":
            return [1.0 if e.value else 0.0]
        return [_f(e.value)]

    def e_Name(self, e):
        return list(self.read_var(e.decl, e.loc))

    def e_Unary(self, e):
        v = self.expr(e.operand)
        t = e.operand.type
        if e.op == "-":
            return self.neg(v)
        if e.op == "+":
            return v
        if e.op == "!":
            return [self.logical_not(c) for c in self.to_bool(v, t.base)]
        if e.op in ("++", "--"):
            nv = self.add(v, [1.0 if e.op == "++" else -1.0])
            key, idx = self.target(e.operand)
            self.assign(key, idx, nv)
            return nv
        raise self.error("X3535", "Bitwise operations not supported on legacy targets", e.loc)

    def e_Postfix(self, e):
        v = self.expr(e.operand)
        nv = self.add(v, [1.0 if e.op == "++" else -1.0])
        key, idx = self.target(e.operand)
        self.assign(key, idx, nv)
        return v

    def binary(self, op, a, b, ta, tb, rt, loc):
        ta_base = ta.base if isinstance(ta, T.NumericType) else "float"
        if op in ("+", "-", "*", "/", "%"):
            n = rt.count
            a = self.bcast(a, n) if len(a) != 1 else a
            b = self.bcast(b, n) if len(b) != 1 else b
            if op == "+":
                r = self.add(a, b)
            elif op == "-":
                r = self.sub(a, b)
            elif op == "*":
                r = self.mul(a, b)
            elif op == "/":
                r = self.mul(a, self.rcp(b))
                if rt.base in ("int", "uint"):
                    r = self.trunc(r)
            else:
                if rt.base in ("int", "uint"):
                    q = self.trunc(self.mul(a, self.rcp(b)))
                    r = self.sub(a, self.mul(q, b))
                else:
                    r = self.fmod(a, b)
            return self.bcast(r, n)
        if op in ("<", ">", "<=", ">=", "==", "!="):
            return self.compare(op, a, b)
        if op in ("&&", "||"):
            a = self.to_bool(a, ta_base)
            b = self.to_bool(b, tb.base)
            n = max(len(a), len(b))
            if op == "&&":
                return self.bcast(self.mul(a, b), n)
            return self.bcast(self.op("max", [a, b]), n)
        raise self.error("X3535", "Bitwise operations not supported on legacy targets", loc)

    def e_Binary(self, e):
        a, b = self.expr(e.left), self.expr(e.right)
        return self.binary(e.op, a, b, e.left.type, e.right.type, e.type, e.loc)

    def e_Assign(self, e):
        v = self.expr(e.value)
        key, idx = self.target(e.target)
        if e.op != "=":
            cur = [self.on_path(key)[i] for i in idx]
            v = self.binary(e.op[:-1], cur, v, e.target.type, e.value.type, e.target.type, e.loc)
            v = self.convert(v, e.target.type.with_base(e.target.type.base) if isinstance(
                e.target.type, T.NumericType) else e.target.type, e.target.type)
        if len(v) == 1 and len(idx) > 1:
            v = v * len(idx)
        self.assign(key, idx, v)
        return [self.env[key][i] for i in idx]

    def e_Conditional(self, e):
        c = self.expr(e.cond)
        c = self.to_bool(c, e.cond.type.base)
        a, b = self.expr(e.then), self.expr(e.otherwise)
        n = T.components(e.type)
        return self.select(c, self.bcast(a, n), self.bcast(b, n))

    def e_Cast(self, e):
        v = self.expr(e.operand)
        return self.convert(v, e.operand.type, e.type)

    def e_Construct(self, e):
        out = []
        for a in e.args:
            v = self.expr(a)
            if isinstance(a.type, T.NumericType):
                v = self.convert(v, a.type, T.NumericType(e.type.base, a.type.kind, a.type.rows,
                                                          a.type.cols))
            out.extend(v)
        return out

    def e_Comma(self, e):
        v = []
        for x in e.exprs:
            v = self.expr(x)
        return v

    def e_Member(self, e):
        base = self.expr(e.base)
        return [base[k] for k in self.member_indices(e)]

    def e_Index(self, e):
        base = self.expr(e.base)
        n = T.components(e.type)
        k = self.expr(e.index)
        if _is_lit(k[0]):
            i = int(k[0])
            return base[i * n:(i + 1) * n]
        return self.dynamic_index(e, base, k, n)

    def dynamic_index(self, e, base, k, n):
        """A run-time index: a selection over every element (fxc does this for small local
        arrays and vectors)."""
        t = e.base.type
        length = t.length if isinstance(t, T.ArrayType) else (t.cols if t.kind == "vector"
                                                               else t.rows)
        out = base[:n]
        for i in range(1, length):
            out = self.select(self.compare("==", k, [float(i)]), base[i * n:(i + 1) * n], out)
        return out

    def e_InitList(self, e):
        out = []
        for x in e.items:
            out.extend(self.expr(x))
        return out

    def e_MethodCall(self, e):
        return lower_method(self, e)

    def e_Call(self, e):
        if isinstance(e.function, A.FunctionDecl):
            return self.call(e)
        return lower_intrinsic(self, e)

    # ------------------------------------------------------------------ calls
    def call(self, e):
        proto = e.function
        f = self.functions.get((proto.name, tuple(p.vtype for p in proto.params)))
        if f is None:
            raise self.error("X3068", f"'{proto.name}': function is declared but not defined",
                             e.loc)
        args = []
        for a, p in zip(e.args, f.params):
            if "out" in p.modifiers and "in" not in p.modifiers:
                args.append([0.0] * (T.components(p.vtype) or 0))
            else:
                args.append(self.expr(a))
        for p in f.params[len(e.args):]:
            args.append(self.expr(p.default))
        value = self.inline(f, args)
        for a, p, v in zip(e.args, f.params, self.last_params):
            if "out" in p.modifiers or "inout" in p.modifiers:
                key, idx = self.target(a)
                self.assign(key, idx, v)
        return value

    def inline(self, f: A.FunctionDecl, args) -> list:
        """Run f's body on argument components; returns the return value, leaves the final
        parameter values in self.last_params."""
        saved = {id(p): self.env.get(id(p)) for p in f.params}
        for p, a in zip(f.params, args):
            self.env[id(p)] = list(a)
            self.overlay.pop(id(p), None)
        frame = _Frame()
        self.frames.append(frame)
        saved_alive, saved_loops = self.alive, self.loops
        self.loops = []
        try:
            self.block(f.body.stmts)
        finally:
            self.frames.pop()
            self.alive, self.loops = saved_alive, saved_loops
        self.last_params = [self.env[id(p)] for p in f.params]
        for k, v in saved.items():
            if v is None:
                self.env.pop(k, None)
            else:
                self.env[k] = v
        n = T.components(f.vtype) if not isinstance(f.vtype, T.VoidType) else 0
        return frame.ret if frame.ret is not None else [0.0] * (n or 0)

    # ------------------------------------------------------------------ statements
    def dead(self) -> bool:
        return _is_lit(self.alive) and self.alive == 0.0

    def block(self, stmts) -> None:
        for s in stmts:
            if self.dead():
                return
            self.stmt(s)

    def stmt(self, s) -> None:
        if not isinstance(s, A.Block):
            self.stmt_loc = s.loc       # where fxc reports what the profile cannot do
        m = getattr(self, "s_" + type(s).__name__, None)
        if m is None:
            raise self.error("X3000", "unsupported statement", s.loc)
        m(s)

    def s_Block(self, s):
        self.block(s.stmts)

    def s_EmptyStmt(self, s):
        """`;` lowers to no instruction."""

    def s_ExprStmt(self, s):
        self.expr(s.expr)

    def s_DeclStmt(self, s):
        for d in s.decls:
            if isinstance(d, A.VarDecl):
                self.env[id(d)] = self.initial(d)
                self.overlay.pop(id(d), None)

    def s_Return(self, s):
        if any(getattr(p, "homes", None) is not None for p in self.loops):
            raise self.error("X3511", "return in a loop that runs at run time is not "
                             "supported", s.loc)
        frame = self.frames[-1]
        if s.value is not None:
            v = self.expr(s.value)
            old = frame.ret if frame.ret is not None else [0.0] * len(v)
            frame.ret = self.select([self.alive], v, old)
        self.alive = 0.0
        self.returns += 1

    def s_Discard(self, s):
        self.kill(self.alive)

    def kill(self, cond) -> None:
        """Kill the pixel where the 0/1 component `cond` is 1."""
        if _is_lit(cond) and cond == 0.0:
            return
        self.texkill(self.neg([cond]) * 4)

    def texkill(self, comps4) -> None:
        reg = self.materialize(comps4, 4)
        self.code.append(Ins("texkill", reg, (0, 1, 2, 3), []))

    def materialize(self, comps, n=None):
        """A register holding the first `n` of `comps` in lanes 0..n-1 (a copy unless they
        already are lanes 0..n-1 of one temp, or of a texture coordinate input)."""
        n = len(comps) if n is None else n
        c0 = comps[0]
        if not _is_lit(c0) and self.whole_register(c0[0]) and all(
                not _is_lit(c) and c[0] == c0[0] and not c[2] and c[1] == k
                for k, c in enumerate(comps[:n])):
            return c0[0]
        d = VReg()
        self.code.append(Ins("mov", d, tuple(range(n)), [self.src(comps[:n], n)]))
        return d

    def whole_register(self, base) -> bool:
        """May `base` be an operand without a swizzle (texld's coordinate, texkill)?"""
        if isinstance(base, VReg):
            return True
        return isinstance(base, Reg) and self.ps and base.file == "in" and (
            base.usage == "TEXCOORD" or self.profile.version >= (3, 0))

    def s_If(self, s):
        c = self.to_bool(self.expr(s.cond), s.cond.type.base)[0]
        start = self.alive
        then_in = self.narrow(start, c)
        else_in = self.narrow(start, self.logical_not(c))
        self.alive = then_in
        if not self.dead():
            self.stmt(s.then)
        then_out = self.alive
        self.alive = else_in
        if s.otherwise is not None and not self.dead():
            self.stmt(s.otherwise)
        else_out = self.alive
        if _same(then_out, then_in) and _same(else_out, else_in):
            self.alive = start
        else:
            self.alive = self.logical_or(then_out, else_out)

    def s_For(self, s):
        if isinstance(s.init, A.DeclStmt):
            self.s_DeclStmt(s.init)
        elif isinstance(s.init, A.ExprStmt):
            self.expr(s.init.expr)
        where = s.init.loc if not isinstance(s.init, A.EmptyStmt) and s.init is not None \
            else s.loc                  # fxc names the loop's first statement
        self.run_loop(s.cond, s.body, s.step, None, where, s)

    def s_While(self, s):
        self.run_loop(s.cond, s.body, None, None, s.loc, s)

    def s_DoWhile(self, s):
        self.run_loop(None, s.body, None, s.cond, s.loc, s)

    def loop_test(self, cond, loc) -> bool:
        c = self.to_bool(self.expr(cond), cond.type.base)[0]
        if not _is_lit(c):
            if self.may_loop:
                raise _Dynamic()
            raise self.error("X3511", _UNROLL, loc)
        return c != 0.0

    def run_loop(self, cond, body, step, do_cond, loc, stmt=None):
        """Unroll a loop: paths that leave by break rejoin after it, continue rejoins the
        next iteration, return keeps a path off.  A loop whose condition is known only at
        run time is unrolled nowhere: in SM3 (without [unroll]) it becomes a `rep` loop
        (:meth:`dynamic_loop`), elsewhere it is X3511."""
        attributes = {a.name for a in getattr(stmt, "attributes", ())}
        saved = self.snapshot()
        outer = self.may_loop
        self.may_loop = self.profile.version >= (3, 0) and "unroll" not in attributes
        try:
            self.unrolled_loop(cond, body, step, do_cond, loc)
        except _Dynamic:
            self.restore(saved)
            self.dynamic_loop(cond, body, step, do_cond, stmt)
        finally:
            self.may_loop = outer

    def unrolled_loop(self, cond, body, step, do_cond, loc):
        path = _Path("loop")
        self.loops.append(path)
        try:
            for n in range(_MAX_UNROLL + 1):
                if n == _MAX_UNROLL:
                    if self.may_loop:
                        raise _Dynamic()
                    raise self.error("X3511", _UNROLL, loc)
                if cond is not None and not self.loop_test(cond, loc):
                    break
                path.continued = 0.0
                start, broken, returns = self.alive, path.broken, self.returns
                self.stmt(body)
                if path.broken is broken and self.returns == returns:
                    self.alive = start      # every path finished the body or continued
                else:
                    self.alive = self.logical_or(self.alive, path.continued)
                if self.dead():
                    break
                if step is not None:
                    self.expr(step)
                if do_cond is not None and not self.loop_test(do_cond, loc):
                    break
        finally:
            self.loops.pop()
        self.alive = self.logical_or(self.alive, path.broken)

    def snapshot(self):
        """What unrolling a loop changes, to start over when it must run dynamically."""
        return (len(self.code), {k: list(v) for k, v in self.env.items()},
                {k: dict(v) for k, v in self.overlay.items()}, dict(self.seen), self.alive,
                self.returns, [f.ret for f in self.frames],
                [(p.broken, p.continued) for p in self.loops], len(self.diag.items))

    def restore(self, saved) -> None:
        n, env, overlay, seen, alive, returns, rets, paths, ndiag = saved
        del self.code[n:]
        self.env, self.overlay, self.seen, self.alive, self.returns = env, overlay, seen, \
            alive, returns
        for f, r in zip(self.frames, rets):
            f.ret = r
        for p, (b, c) in zip(self.loops, paths):
            p.broken, p.continued = b, c
        del self.diag.items[ndiag:]

    def dynamic_loop(self, cond, body, step, do_cond, stmt):
        """A `rep` loop of SM3 (255 iterations at most, the `defi` count): the variables
        the loop assigns live in home registers (copied in before, written back at the end
        of each iteration and before each break); the condition breaks out with break_eq;
        ifs in the body stay flattened and continue is a path switched off until the next
        iteration."""
        start = self.alive
        homes = {}
        for key in _assigned(stmt):
            comps = self.on_path(key) if key in self.env else None
            if comps is None:
                continue
            home = self.make_home(comps)
            self.env[key] = list(home)
            self.overlay.pop(key, None)
            homes[key] = home
        seen = dict(self.seen)
        path = _Path("loop")
        path.homes = homes
        self.loops.append(path)
        self.code.append(Ins("rep", None, (), [], keep=True))
        try:
            if cond is not None:
                self.break_unless(cond)
            self.stmt(body)
            self.alive = start
            if step is not None:
                self.expr(step)
            if do_cond is not None:
                self.break_unless(do_cond)
            self.write_back(homes)
        finally:
            self.loops.pop()
        self.code.append(Ins("endrep", None, (), [], keep=True))
        self.seen = seen
        for key, home in homes.items():
            self.env[key] = list(home)
        self.alive = start

    def make_home(self, comps) -> list:
        """Fresh temps (four lanes each) holding `comps`, written on every iteration."""
        out = []
        for k in range(0, len(comps), 4):
            part = comps[k:k + 4]
            d = VReg()
            self.code.append(Ins("mov", d, tuple(range(len(part))), [self.src(part, len(part))],
                                 keep=True))
            out.extend((d, j, False) for j in range(len(part)))
        return out

    def write_back(self, homes) -> None:
        for key, home in homes.items():
            cur = self.env[key]
            for k in range(0, len(home), 4):
                lanes = [j for j in range(k, min(k + 4, len(home))) if not _same(cur[j], home[j])]
                if not lanes:
                    continue
                d = home[k][0]
                comps = [cur[j] for j in range(k, min(k + 4, len(home)))]
                src = self.src(comps, len(comps))
                self.code.append(Ins("mov", d, tuple(j - k for j in lanes), [src], keep=True))

    def break_unless(self, cond) -> None:
        c = self.logical_and(self.alive, self.to_bool(self.expr(cond), cond.type.base)[0])
        self.code.append(Ins("break", None, (), [self.src([c], 1), self.src([0.0], 1)],
                             extra="eq", keep=True))

    def s_Break(self, s):
        path = self.loops[-1]
        homes = getattr(path, "homes", None)
        if homes is not None:                   # a rep loop: write back, then leave
            self.write_back(homes)
            self.code.append(Ins("break", None, (), [self.src([self.alive], 1),
                                                     self.src([0.0], 1)], extra="ne", keep=True))
        else:
            path.broken = self.logical_or(path.broken, self.alive)
        self.alive = 0.0

    def s_Continue(self, s):
        path = next(p for p in reversed(self.loops) if p.kind == "loop")
        path.continued = self.logical_or(path.continued, self.alive)
        self.alive = 0.0

    def s_Switch(self, s):
        """Cases run in order; a case is entered by its match or by falling through the one
        before; break leaves the switch."""
        v = self.expr(s.value)
        # A run-time selector compiles when it is an integer (D3DCompiler's SM2/3 result,
        # which the vkd3d suite records); a run-time float selector is refused as it is there.
        selector = s.value.operand if isinstance(s.value, A.Cast) and s.value.implicit else s.value
        if not all(_is_lit(c) for c in v) and selector.type.base not in ("int", "uint"):
            raise self.error("X3548", f"in {self.profile.name} a switch on a run-time value "
                             "needs an integer selector", s.value.loc)
        path = _Path("switch")
        self.loops.append(path)
        start = self.alive
        hits = {id(c): self.compare("==", v, self.expr(c.value))[0] for c in s.cases
                if c.value is not None}
        none = 1.0
        for h in hits.values():
            none = self.logical_and(none, self.logical_not(h))
        fall = 0.0
        try:
            for c in s.cases:
                hit = hits.get(id(c), none)
                self.alive = self.logical_or(fall, self.narrow(start, hit))
                self.block(c.stmts)
                fall = self.alive
        finally:
            self.loops.pop()
        self.alive = self.logical_or(fall, path.broken)
        if all(c.value is not None for c in s.cases):   # no default: nothing matched goes on
            self.alive = self.logical_or(self.alive, self.narrow(start, none))

    # ------------------------------------------------------------------ fmod helper
    def fmod(self, a, b):
        q = self.mul(a, self.rcp(b))
        return self.sub(a, self.mul(self.trunc(q), b))


def _leaf_types(t) -> list:
    if isinstance(t, T.ArrayType):
        return _leaf_types(t.element) * t.length
    if isinstance(t, T.StructType):
        return [x for f in t.fields for x in _leaf_types(f.type)]
    if isinstance(t, T.NumericType):
        return [T.scalar(t.base)] * t.count
    return [t]


def registers(t) -> int:
    """Constant registers a uniform of type t takes (fxc's layout)."""
    if isinstance(t, T.ArrayType):
        return registers(t.element) * t.length
    if isinstance(t, T.StructType):
        return sum(registers(f.type) for f in t.fields)
    if isinstance(t, T.NumericType):
        if t.kind == "matrix":
            return t.rows if t.majority == "row_major" else t.cols
        return 1
    return 1


def uniform_layout(t, name, base=0) -> list:
    """The components of uniform `name` of type t at register offset `base`."""
    if isinstance(t, T.ArrayType):
        out, step = [], registers(t.element)
        for k in range(t.length):
            out.extend(uniform_layout(t.element, name, base + k * step))
        return out
    if isinstance(t, T.StructType):
        out = []
        for f in t.fields:
            out.extend(uniform_layout(f.type, name, base))
            base += registers(f.type)
        return out
    if isinstance(t, T.ObjectType):
        return [(ConstRef(name, base, "s"), -1, False)]
    if t.kind == "matrix":
        if t.majority == "row_major":
            return [(ConstRef(name, base + r), c, False) for r in range(t.rows)
                    for c in range(t.cols)]
        return [(ConstRef(name, base + c), r, False) for r in range(t.rows)
                for c in range(t.cols)]
    return [(ConstRef(name, base), k, False) for k in range(t.count)]


_SV = {"sv_target": "COLOR", "sv_position": "POSITION", "sv_depth": "DEPTH"}


def semantic(text: str) -> tuple[str, int]:
    """(usage, index) of a semantic: `TEXCOORD3` -> ('TEXCOORD', 3); SV_ names as their D3D9
    equivalents (SV_Target -> COLOR, SV_Position -> POSITION, SV_Depth -> DEPTH)."""
    s = text.strip()
    k = len(s)
    while k > 0 and s[k - 1].isdigit():
        k -= 1
    usage, index = s[:k].upper(), int(s[k:]) if k < len(s) else 0
    usage = _SV.get(usage.lower(), usage)
    return usage, index


def _io_leaves(t, sem, path=()):
    """(semantic text, type) of each leaf of an entry point's parameter or return type."""
    if isinstance(t, T.StructType):
        out = []
        for f in t.fields:
            out.extend(_io_leaves(f.type, f.semantic or sem, path + (f.name,)))
        return out
    return [(sem, t)]


class _Entry:
    """The entry point's signature as registers."""

    def __init__(self, lw: Lowerer):
        self.lw = lw
        self.inputs: dict = {}
        self.outputs: list = []
        self.invalid: dict = {}         # input Reg -> (message, loc): an error if read

    def input_comps(self, t, sem_text, loc) -> list:
        comps = []
        for sem, leaf in _io_leaves(t, sem_text):
            if sem is None:
                raise self.lw.error("X3502", "input parameter missing semantics", loc)
            usage, index = semantic(sem)
            if isinstance(leaf, T.NumericType) and leaf.kind == "matrix":
                for r in range(leaf.rows):
                    reg = self.input_reg(usage, index + r, leaf.cols, loc, sem)
                    comps.extend((reg, k, False) for k in range(leaf.cols))
                continue
            n = leaf.count if isinstance(leaf, T.NumericType) else 1
            reg = self.input_reg(usage, index, n, loc, sem)
            lanes = range(n)
            if reg.file == "vFace":
                lanes = [0] * n
            comps.extend((reg, k, False) for k in lanes)
        return comps

    def input_reg(self, usage, index, n, loc, written="") -> Reg:
        """The register of an input; `written` is the semantic as the source spells it
        (fxc's messages quote it).  ps_3_0 reads POSITION from vPos, as fxc compiles it."""
        lw = self.lw
        if lw.ps and lw.profile.version >= (3, 0) and usage == "POSITION":
            usage = "VPOS"
        if lw.ps and usage in ("VPOS", "VFACE"):
            if lw.profile.version < (3, 0):
                raise lw.error("X4502", f"invalid input semantic '{usage}': Legal indices are "
                               f"in [0,0]" if index else f"invalid ps_2_0 input semantic "
                               f"'{usage}'", loc)
            reg = Reg("vPos" if usage == "VPOS" else "vFace")
        else:
            reg = Reg("in", usage, index)
            if lw.ps and lw.profile.version < (3, 0) and usage not in ("TEXCOORD", "COLOR"):
                self.invalid[reg] = (f"invalid {lw.profile.name} input semantic "
                                     f"'{written}'", loc)
        self.inputs[reg] = max(self.inputs.get(reg, 0), n)
        return reg

    def output(self, t, sem_text, comps, loc) -> None:
        lw = self.lw
        pos = 0
        for sem, leaf in _io_leaves(t, sem_text):
            n = T.components(leaf) or 0
            part = comps[pos:pos + n]
            pos += n
            if sem is None:
                raise lw.error("X3503", "function return value missing semantics", loc)
            usage, index = semantic(sem)
            if not lw.ps and lw.profile.version < (3, 0) and usage in ("FOG", "PSIZE") and n > 1:
                raise lw.error("X4540", f"{usage} must be a scalar", loc)
            rows = leaf.rows if isinstance(leaf, T.NumericType) and leaf.kind == "matrix" else 1
            cols = n // rows
            for r in range(rows):
                reg = Reg("out", usage, index + r)
                self.check_output(reg, loc)
                self.outputs.append((reg, cols))
                vals = part[r * cols:(r + 1) * cols]
                if lw.ps and usage == "COLOR":
                    vals = vals + [0.0] * (4 - cols)     # oC# is written whole
                width = len(vals)
                lw.code.append(Ins("mov", reg, tuple(range(width)), [lw.src(vals, width)]))

    def check_output(self, reg, loc) -> None:
        lw = self.lw
        usage = reg.usage
        ok = {"vs": ("POSITION", "COLOR", "TEXCOORD", "FOG", "PSIZE", "NORMAL", "BINORMAL",
                     "TANGENT", "BLENDWEIGHT", "BLENDINDICES", "TESSFACTOR", "DEPTH", "SAMPLE",
                     "POSITIONT"),
              "ps": ("COLOR", "DEPTH")}[lw.profile.kind]
        if usage not in ok or (not lw.ps and lw.profile.version < (3, 0) and usage not in (
                "POSITION", "COLOR", "TEXCOORD", "FOG", "PSIZE")):
            raise lw.error("X4502", f"invalid output semantic '{usage}{reg.index}'", loc)


def lower(program: A.Program, entry: str, profile: Profile, diag: Diagnostics,
          flags: int = 0) -> Lowered:
    """Lower entry point `entry` of a checked program for `profile`; raises CompileError
    (recorded in `diag`) when the program cannot be expressed in the profile."""
    lw = Lowerer(program, profile, diag, flags)
    f = next((d for d in Lowerer._decls(program.decls) if isinstance(d, A.FunctionDecl)
              and d.name == entry and d.body is not None), None)
    if f is None:
        diag.error("X3501", f"'{entry}': entrypoint not found", None)
        raise CompileError(diag.errors[-1])
    io = _Entry(lw)
    args = []
    for p in f.params:
        n = T.components(p.vtype) or 0
        if "uniform" in p.modifiers:
            args.append(lw.uniform_comps(p, "$" + p.name))
        elif "out" in p.modifiers and "in" not in p.modifiers:
            args.append([0.0] * n)
        else:
            args.append(io.input_comps(p.vtype, p.semantic, p.loc))
    frame_value = lw.inline(f, args)
    if not isinstance(f.vtype, T.VoidType):
        io.output(f.vtype, f.semantic, frame_value, f.name_loc or f.loc)
    for p, v in zip(f.params, lw.last_params):
        if "out" in p.modifiers or "inout" in p.modifiers:
            io.output(p.vtype, p.semantic, v, p.loc)
    return Lowered(lw.code, lw.uniforms, list(io.inputs.items()), io.outputs, lw.samplers,
                   io.invalid)
