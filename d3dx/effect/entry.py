"""`compile vs_2_0 f(args)`: the arguments bind to f's `uniform` parameters, in order.

D3DXCompileShader compiles an entry point whose uniform parameters become constants; an
effect's `compile` with arguments fixes them instead.  The effect's source gets a small entry
function appended that takes f's other parameters (with their modifiers and semantics) and
calls f with the arguments (written back as source: literals are folded by the compiler, a
global read becomes a constant of the shader); that entry is what D3DXCompileShader
compiles.
"""

from __future__ import annotations

from ..hlsl import ast as A
from ..hlsl import types as T
from .evaluate import EvalError

__all__ = ["bound_entry"]


def _type_text(t: T.Type, name: str) -> tuple[str, str]:
    """(type, declarator suffix) of a parameter of type `t`: ('float4', '[3]') ..."""
    dims = ""
    while isinstance(t, T.ArrayType):
        dims += f"[{t.length}]"
        t = t.element
    if isinstance(t, T.StructType):
        if not t.tag:
            raise EvalError(f"'{name}': a parameter of an unnamed struct type")
        return t.tag, dims
    return t.name(), dims


def _text(e) -> str:
    """HLSL source for an argument expression (the compiler checks and folds it)."""
    if isinstance(e, A.Literal):
        if e.kind == "string":
            raise EvalError("a compile argument cannot be a string", e.loc)
        return ("true" if e.value else "false") if e.kind == "bool" else repr(e.value)
    if isinstance(e, A.Name):
        return e.name
    if isinstance(e, A.Member):
        return f"{_text(e.base)}.{e.name}"
    if isinstance(e, A.Index):
        return f"{_text(e.base)}[{_text(e.index)}]"
    if isinstance(e, A.Unary):
        return f"({e.op}{_text(e.operand)})"
    if isinstance(e, A.Binary):
        return f"({_text(e.left)} {e.op} {_text(e.right)})"
    if isinstance(e, A.Conditional):
        return f"({_text(e.cond)} ? {_text(e.then)} : {_text(e.otherwise)})"
    if isinstance(e, A.Construct) and not e.target.args:
        return f"{e.target.name}({', '.join(_text(a) for a in e.args)})"
    if isinstance(e, A.Call):
        return f"{e.name}({', '.join(_text(a) for a in e.args)})"
    if isinstance(e, A.Cast) and isinstance(e.target, A.TypeRef) and not e.target.args:
        return f"(({e.target.name}{''.join(f'[{_text(d)}]' for d in e.dims)}){_text(e.operand)})"
    raise EvalError("this compile argument cannot be passed to the function",
                    getattr(e, "loc", None))


def bound_entry(node: A.Compile, index: int) -> tuple[str, str]:
    """(source text to append, entry name) compiling `node`'s function with its arguments
    bound; raises EvalError when they cannot be."""
    proto = node.call.function
    if not isinstance(proto, A.FunctionDecl):
        raise EvalError(f"'{node.call.name}' is not a function", node.loc)
    uniforms = [p for p in proto.params if "uniform" in p.modifiers]
    if len(node.call.args) > len(uniforms):
        raise EvalError(f"'{proto.name}': {len(node.call.args)} arguments for "
                        f"{len(uniforms)} uniform parameters", node.loc)
    bound = {p.name: f"({_type_text(p.vtype, p.name)[0]})({_text(a)})"
             for p, a in zip(uniforms, node.call.args)}
    params, args = [], []
    for p in proto.params:
        if p.name in bound:
            args.append(bound[p.name])
            continue
        tname, dims = _type_text(p.vtype, p.name)
        mods = " ".join(m for m in p.modifiers if m in ("in", "out", "inout", "uniform"))
        semantic = f" : {p.semantic}" if p.semantic else ""
        params.append(f"{mods + ' ' if mods else ''}{tname} {p.name}{dims}{semantic}")
        args.append(p.name)
    name = f"__effect_entry_{index}"
    ret = proto.vtype
    call = f"{proto.name}({', '.join(args)})"
    if isinstance(ret, T.VoidType):
        head, body = "void", f"{call};"
    else:
        head, body = _type_text(ret, proto.name)[0], f"return {call};"
    semantic = f" : {proto.semantic}" if proto.semantic else ""
    text = f"\n{head} {name}({', '.join(params)}){semantic}\n{{\n    {body}\n}}\n"
    return text, name
