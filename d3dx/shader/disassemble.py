"""D3DXDisassembleShader: a decoded program back to assembly text, in fxc's layout.

The text is what Microsoft's disassembler writes, so that a listing can be compared with
``fxc /Fc`` output line for line and assembled again by :mod:`.assemble` to the same
tokens:

- when the shader has a CTAB, a comment header first: the creator, the parameters (in
  table order, as HLSL declarations), the registers they occupy (bool, int, float, sampler
  registers, each by number) and the default values;
- one instruction per line, indented four spaces and two more inside if / loop / rep
  blocks, ps_1_x co-issued instructions as ``  + ...``; full write masks and identity
  swizzles are not written, a replicated swizzle is one letter, any other four; numbers of
  def print as C's ``%.9g`` with the three-digit exponent of Microsoft's C runtime;
- a last line with the approximate instruction-slot count (with the texture / arithmetic
  split when there are texture slots), counted as fxc counts them
  (:func:`pyd3d9.shader.opcodes.slot_cost` and ``texture_slots``).
"""

from __future__ import annotations

import html
import struct

from pyd3d9.errors import InvalidCallError
from pyd3d9.shader import opcodes as ops
from pyd3d9.shader import registers as regs
from pyd3d9.shader.program import SAMPLER_TYPES, USAGE_NAMES

from ..buffer import ID3DXBuffer
from .constant_table import (D3DXPC_MATRIX_COLUMNS, D3DXPC_MATRIX_ROWS, D3DXPC_STRUCT,
                             D3DXPC_VECTOR, D3DXRS_BOOL, D3DXRS_FLOAT4, parse_ctab)
from .info import _program

__all__ = ["D3DXDisassembleShader", "format_float", "disassemble"]

_SUFFIX = {2: "_bias", 3: "_bias", 4: "_bx2", 5: "_bx2", 7: "_x2", 8: "_x2", 9: "_dz",
           10: "_dw", 11: "_abs", 12: "_abs"}
_NEGATED = (1, 3, 5, 8, 12)
_SHIFT_NAMES = {1: "_x2", 2: "_x4", 3: "_x8", -1: "_d2", -2: "_d4", -3: "_d8"}
_TYPE_NAMES = {0: "void", 1: "bool", 2: "int", 3: "float", 4: "string", 5: "texture",
               6: "texture1D", 7: "texture2D", 8: "texture3D", 9: "textureCUBE", 10: "sampler",
               11: "sampler1D", 12: "sampler2D", 13: "sampler3D", 14: "samplerCUBE"}
_REGSET_PREFIX = {0: "b", 1: "i", 2: "c", 3: "s"}


def format_float(value: float) -> str:
    """C's %.9g as Microsoft's runtime prints it (exponent with at least three digits)."""
    text = f"{value:.9g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{exponent[0]}{int(exponent[1:]):03d}"
    return text


def _swizzle(swizzle) -> str:
    if tuple(swizzle) == (0, 1, 2, 3):
        return ""
    letters = "".join("xyzw"[c] for c in swizzle)
    return "." + (letters[0] if len(set(swizzle)) == 1 else letters)


def _mask(mask: int) -> str:
    return "" if mask == 0xF else "." + "".join("xyzw"[k] for k in range(4) if mask >> k & 1)


def _relative(program, rel) -> str:
    if rel is None:
        return ""
    if rel.type == regs.LOOP:
        return "[aL]"
    return f"[a{rel.index}.{'xyzw'[rel.component]}]"


def _src(program, s) -> str:
    prefix = "-" if s.modifier in _NEGATED else "1-" if s.modifier == 6 else \
        "!" if s.modifier == 13 else ""
    return (prefix + program.register(s.type, s.index) + _relative(program, s.relative)
            + _SUFFIX.get(s.modifier, "") + _swizzle(s.swizzle))


def _dst(program, d) -> str:
    return program.register(d.type, d.index) + _relative(program, d.relative) + _mask(d.mask)


def _modifiers(d) -> str:
    if d is None:
        return ""
    return (_SHIFT_NAMES.get(d.shift, "") + ("_sat" if d.saturate else "")
            + ("_pp" if d.partial_precision else "") + ("_centroid" if d.centroid else ""))


def _instruction(program, ins) -> str:
    code = ins.opcode
    if code == 31:
        d, dcl = ins.dst, ins.dcl
        name = "dcl"
        if d.type == regs.SAMPLER:
            name += "_" + SAMPLER_TYPES.get(dcl.sampler_type, str(dcl.sampler_type))
        elif dcl.usage is not None:
            name += "_" + USAGE_NAMES[dcl.usage] + (str(dcl.usage_index) if dcl.usage_index else "")
        return f"{name}{_modifiers(d)} {_dst(program, d)}"
    if code == 81:
        return f"def {_dst(program, ins.dst)}, " + ", ".join(format_float(v) for v in ins.values)
    if code == 48:
        return f"defi {_dst(program, ins.dst)}, " + ", ".join(str(v) for v in ins.values)
    if code == 47:
        return f"defb {_dst(program, ins.dst)}, {'true' if ins.values[0] else 'false'}"
    operands = ([_dst(program, ins.dst)] if ins.dst is not None else []) + \
        [_src(program, s) for s in ins.srcs]
    text = ins.name + _modifiers(ins.dst)
    if ins.predicate is not None:
        text = f"({_src(program, ins.predicate)}) {text}"
    return text + (" " + ", ".join(operands) if operands else "")


def _type_name(t) -> str:
    base = _TYPE_NAMES.get(t.type, f"type{t.type}")
    if t.cls == D3DXPC_VECTOR:
        return f"{base}{t.columns}"
    if t.cls == D3DXPC_MATRIX_ROWS:
        return f"row_major {base}{t.rows}x{t.columns}"
    if t.cls == D3DXPC_MATRIX_COLUMNS:
        return f"{base}{t.rows}x{t.columns}"
    return base


def _declaration(t, name: str, indent: str) -> list[str]:
    array = f"[{t.elements}]" if t.elements > 1 else ""
    if t.cls != D3DXPC_STRUCT:
        return [f"//{indent}{_type_name(t)} {name}{array};"]
    lines = [f"//{indent}struct", f"//{indent}{{"]
    for member_name, member in t.members:
        lines += _declaration(member, member_name, indent + "    ")
    return lines + ["//", f"//{indent}}} {name}{array};"]


def _header(program) -> list[str]:
    comment = program.comment("CTAB")
    if comment is None:
        return []
    try:
        desc, constants, _flags = parse_ctab(comment.data[4:])
    except ValueError:
        return []     # a broken table: the listing goes without its header
    lines = ["//", f"// Generated by {desc.Creator}", "//"]
    if constants:
        lines += ["// Parameters:", "//"]
        for c in constants:
            block = _declaration(c.type, c.name, "   ")
            if c.type.cls == D3DXPC_STRUCT:
                if lines[-1] != "//   ":
                    lines.append("//   ")
                lines += block + ["//   "]
            else:
                lines += block
        lines += ["//", "//", "// Registers:", "//"]
        ordered = sorted(constants, key=lambda c: (c.regset, c.index))
        width = max([12] + [len(c.name) for c in ordered])
        regs_text = [f"{_REGSET_PREFIX.get(c.regset, '?')}{c.index}" for c in ordered]
        reg_width = max([5] + [len(r) for r in regs_text])
        lines.append(f"//   {'Name':<{width}} {'Reg':<{reg_width}} Size")
        lines.append(f"//   {'-' * width} {'-' * reg_width} ----")
        for c, reg in zip(ordered, regs_text):
            lines.append(f"//   {c.name:<{width}} {reg:<{reg_width}} {c.count:>4}")
        lines.append("//")
        defaults = [c for c in ordered if c.default is not None]
        if defaults:
            lines += ["//", "// Default values:", "//"]
            for c in defaults:
                lines.append(f"//   {c.name}")
                per = 1 if c.regset == D3DXRS_BOOL else 4
                for k in range(c.count):
                    raw = c.default[4 * per * k:4 * per * (k + 1)]
                    if c.regset == D3DXRS_FLOAT4:
                        values = [format_float(v) for v in struct.unpack(f"<{per}f", raw)]
                    else:
                        values = [str(v) for v in struct.unpack(f"<{per}i", raw)]
                    reg = f"{_REGSET_PREFIX[c.regset]}{c.index + k}"
                    lines.append(f"//     {reg:<4} = {{ {', '.join(values)} }};")
                lines.append("//")
    lines.append("")
    return lines


def _slots(program) -> str:
    total = texture = 0
    for ins in program.instructions:
        op = ops.OPCODES[ins.opcode]
        if ins.opcode in (31, 81, 48, 47) or ins.coissue:
            continue
        cost = ops.slot_cost(op, program.kind, program.version, ins.predicate is not None)
        total += cost
        texture += ops.texture_slots(op, program.kind, program.version)
    text = f"// approximately {total} instruction slot{'' if total == 1 else 's'} used"
    if texture:
        text += f" ({texture} texture, {total - texture} arithmetic)"
    return text


def disassemble(program) -> str:
    """The assembly text of a decoded Program (see the module docstring for the layout)."""
    lines = _header(program)
    lines.append("    " + program.profile)
    depth = 0
    for ins in program.instructions:
        code = ins.opcode
        if code in (42, 43, 29, 39):
            depth -= 1
        prefix = "  + " if ins.coissue else "    " + "  " * depth
        lines.append(prefix + _instruction(program, ins))
        if code in (40, 41, 42, 27, 38):
            depth += 1
    lines += ["", _slots(program)]
    return "\n".join(lines) + "\n"


def D3DXDisassembleShader(pShader, EnableColorCode, pComments):
    """Disassemble a shader's token stream into assembly text.

    HRESULT D3DXDisassembleShader(CONST DWORD* pShader, BOOL EnableColorCode,
        LPCSTR pComments, LPD3DXBUFFER* ppDisassembly);

    Python: pShader is the token stream (bytes, an ID3DXBuffer, DWORDs); the out-parameter is
    the return value, an ID3DXBuffer holding the NUL-terminated text. pComments, when not
    None, is written first, one ``// `` line per line. EnableColorCode wraps the text in an
    HTML page (a ``<pre>`` block, the text escaped) instead of coloring each token.
    """
    if pShader is None:
        raise InvalidCallError("D3DXDisassembleShader: pShader is NULL")
    program = _program(pShader, "D3DXDisassembleShader")
    text = disassemble(program)
    if pComments:
        text = "".join(f"// {line}\n" for line in str(pComments).splitlines()) + text
    if EnableColorCode:
        text = f"<html><body><pre>\n{html.escape(text)}</pre></body></html>\n"
    return ID3DXBuffer(text.encode("latin-1") + b"\0")

