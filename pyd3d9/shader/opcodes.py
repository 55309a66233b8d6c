"""The D3D9 shader instruction set as a table: opcode numbers, operands, versions, slots.

One row per D3DSIO_* opcode (d3d9types.h numbers). Each row says

- which shader versions have the instruction (``vs`` / ``ps``: the lowest and highest
  version, or None when the kind never has it), from the per-version instruction lists of
  the Microsoft asm reference;
- the operands: whether there is a destination and how many sources. Where a version
  changes the count (sincos and sgn lose their scratch registers in SM3, texld/texcoord
  take more sources from ps_1_4 and ps_2_0 on), :func:`operand_count` answers per version;
- its class (arithmetic, texture, flow, setup), which the slot counts and ps_1_x ordering
  rules use, and its instruction-slot cost in the SM2+ lists.

SM1 streams carry no instruction length, so the decoder needs the operand counts here to
walk them; SM2+ streams carry a length that must agree with these counts.

The names are the asm mnemonics of the version: opcode 64 is ``texcoord`` up to ps_1_3
and ``texcrd`` in ps_1_4; opcode 66 is ``tex`` up to ps_1_3 and ``texld`` after.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Opcode", "OPCODES", "BY_NAME", "VERSIONS", "opcode_name", "operand_count",
           "available", "slot_cost", "texture_slots", "COMPARISONS", "COMMENT", "END", "PHASE"]

COMMENT = 0xFFFE
END = 0xFFFF
PHASE = 0xFFFD

#: The Direct3D 9 hardware shader versions, as (major, minor); 2_x is minor 1.
VERSIONS = {"vs": ((1, 1), (2, 0), (2, 1), (3, 0)),
            "ps": ((1, 1), (1, 2), (1, 3), (1, 4), (2, 0), (2, 1), (3, 0))}

#: Comparison control values of ifc / breakc / setp (bits 23-16 of the instruction token).
COMPARISONS = {1: "gt", 2: "eq", 3: "ge", 4: "lt", 5: "ne", 6: "le"}

ARITH, TEXTURE, FLOW, SETUP = "arithmetic", "texture", "flow", "setup"
_ALL = ((1, 1), (3, 0))
_SM2 = ((2, 0), (3, 0))
_SM2X = ((2, 1), (3, 0))
_SM3 = ((3, 0), (3, 0))
_PS1 = ((1, 1), (1, 3))


@dataclass(frozen=True)
class Opcode:
    """One instruction of the table (see the module docstring for the fields' meaning)."""
    code: int
    name: str
    dst: bool
    srcs: int
    kind: str
    vs: tuple | None
    ps: tuple | None
    slots: int = 1


def _op(code, name, dst, srcs, kind, vs, ps, slots=1):
    return Opcode(code, name, dst, srcs, kind, vs, ps, slots)


_TABLE = [
    _op(0, "nop", False, 0, ARITH, _ALL, _ALL, 0),
    _op(1, "mov", True, 1, ARITH, _ALL, _ALL),
    _op(2, "add", True, 2, ARITH, _ALL, _ALL),
    _op(3, "sub", True, 2, ARITH, _ALL, _ALL),
    _op(4, "mad", True, 3, ARITH, _ALL, _ALL),
    _op(5, "mul", True, 2, ARITH, _ALL, _ALL),
    _op(6, "rcp", True, 1, ARITH, _ALL, _SM2),
    _op(7, "rsq", True, 1, ARITH, _ALL, _SM2),
    _op(8, "dp3", True, 2, ARITH, _ALL, _ALL),
    _op(9, "dp4", True, 2, ARITH, _ALL, ((1, 2), (3, 0))),
    _op(10, "min", True, 2, ARITH, _ALL, _SM2),
    _op(11, "max", True, 2, ARITH, _ALL, _SM2),
    _op(12, "slt", True, 2, ARITH, _ALL, None),
    _op(13, "sge", True, 2, ARITH, _ALL, None),
    _op(14, "exp", True, 1, ARITH, _ALL, _SM2),
    _op(15, "log", True, 1, ARITH, _ALL, _SM2),
    _op(16, "lit", True, 1, ARITH, _ALL, None, 3),
    _op(17, "dst", True, 2, ARITH, _ALL, None),
    _op(18, "lrp", True, 3, ARITH, _SM2, _ALL, 2),
    _op(19, "frc", True, 1, ARITH, _ALL, _SM2),
    _op(20, "m4x4", True, 2, ARITH, _ALL, _SM2, 4),
    _op(21, "m4x3", True, 2, ARITH, _ALL, _SM2, 3),
    _op(22, "m3x4", True, 2, ARITH, _ALL, _SM2, 4),
    _op(23, "m3x3", True, 2, ARITH, _ALL, _SM2, 3),
    _op(24, "m3x2", True, 2, ARITH, _ALL, _SM2, 2),
    _op(25, "call", False, 1, FLOW, _SM2, _SM2X, 2),
    _op(26, "callnz", False, 2, FLOW, _SM2, _SM2X, 3),
    _op(27, "loop", False, 2, FLOW, _SM2, _SM3, 3),
    _op(28, "ret", False, 0, FLOW, _SM2, _SM2X),
    _op(29, "endloop", False, 0, FLOW, _SM2, _SM3, 2),
    _op(30, "label", False, 1, FLOW, _SM2, _SM2X, 0),
    _op(31, "dcl", True, 0, SETUP, _ALL, _SM2, 0),
    _op(32, "pow", True, 2, ARITH, _SM2, _SM2, 3),
    _op(33, "crs", True, 2, ARITH, _SM2, _SM2, 2),
    _op(34, "sgn", True, 3, ARITH, _SM2, None, 3),
    _op(35, "abs", True, 1, ARITH, _SM2, _SM2),
    _op(36, "nrm", True, 1, ARITH, _SM2, _SM2, 3),
    _op(37, "sincos", True, 3, ARITH, _SM2, _SM2, 8),
    _op(38, "rep", False, 1, FLOW, _SM2, _SM2X, 3),
    _op(39, "endrep", False, 0, FLOW, _SM2, _SM2X, 2),
    _op(40, "if", False, 1, FLOW, _SM2, _SM2X, 3),
    _op(41, "ifc", False, 2, FLOW, _SM2X, _SM2X, 3),
    _op(42, "else", False, 0, FLOW, _SM2, _SM2X),
    _op(43, "endif", False, 0, FLOW, _SM2, _SM2X),
    _op(44, "break", False, 0, FLOW, _SM2X, _SM2X),
    _op(45, "breakc", False, 2, FLOW, _SM2X, _SM2X, 3),
    _op(46, "mova", True, 1, ARITH, _SM2, None),
    _op(47, "defb", True, 0, SETUP, _SM2, _SM2X, 0),
    _op(48, "defi", True, 0, SETUP, _SM2, _SM2X, 0),
    _op(64, "texcoord", True, 0, TEXTURE, None, ((1, 1), (1, 4))),
    _op(65, "texkill", True, 0, TEXTURE, None, _ALL),
    _op(66, "texld", True, 2, TEXTURE, None, _ALL),
    _op(67, "texbem", True, 1, TEXTURE, None, _PS1),
    _op(68, "texbeml", True, 1, TEXTURE, None, _PS1),
    _op(69, "texreg2ar", True, 1, TEXTURE, None, _PS1),
    _op(70, "texreg2gb", True, 1, TEXTURE, None, _PS1),
    _op(71, "texm3x2pad", True, 1, TEXTURE, None, _PS1),
    _op(72, "texm3x2tex", True, 1, TEXTURE, None, _PS1),
    _op(73, "texm3x3pad", True, 1, TEXTURE, None, _PS1),
    _op(74, "texm3x3tex", True, 1, TEXTURE, None, _PS1),
    _op(76, "texm3x3spec", True, 2, TEXTURE, None, _PS1),
    _op(77, "texm3x3vspec", True, 1, TEXTURE, None, _PS1),
    _op(78, "expp", True, 1, ARITH, _ALL, None),
    _op(79, "logp", True, 1, ARITH, _ALL, None),
    _op(80, "cnd", True, 3, ARITH, None, ((1, 1), (1, 4))),
    _op(81, "def", True, 0, SETUP, _ALL, _ALL, 0),
    _op(82, "texreg2rgb", True, 1, TEXTURE, None, ((1, 2), (1, 3))),
    _op(83, "texdp3tex", True, 1, TEXTURE, None, ((1, 2), (1, 3))),
    _op(84, "texm3x2depth", True, 1, TEXTURE, None, ((1, 3), (1, 3))),
    _op(85, "texdp3", True, 1, TEXTURE, None, ((1, 2), (1, 3))),
    _op(86, "texm3x3", True, 1, TEXTURE, None, ((1, 2), (1, 3))),
    _op(87, "texdepth", True, 0, TEXTURE, None, ((1, 4), (1, 4))),
    _op(88, "cmp", True, 3, ARITH, None, ((1, 2), (3, 0))),
    _op(89, "bem", True, 2, ARITH, None, ((1, 4), (1, 4))),
    _op(90, "dp2add", True, 3, ARITH, None, _SM2, 2),
    _op(91, "dsx", True, 1, ARITH, None, _SM2X, 2),
    _op(92, "dsy", True, 1, ARITH, None, _SM2X, 2),
    _op(93, "texldd", True, 4, TEXTURE, None, _SM2X, 3),
    _op(94, "setp", True, 2, FLOW, _SM2X, _SM2X),
    _op(95, "texldl", True, 2, TEXTURE, _SM3, _SM3, 2),
    _op(96, "breakp", False, 1, FLOW, _SM2X, _SM2X, 3),
    _op(PHASE, "phase", False, 0, SETUP, None, ((1, 4), (1, 4)), 0),
]

#: D3DSIO code -> Opcode.
OPCODES: dict[int, Opcode] = {op.code: op for op in _TABLE}
#: Mnemonic -> Opcode (the version-specific spellings are added by opcode_name's callers).
BY_NAME: dict[str, Opcode] = {op.name: op for op in _TABLE}


def available(op: Opcode, kind: str, version: tuple[int, int]) -> bool:
    """True when `kind` ('vs' or 'ps') at `version` has the instruction."""
    span = op.vs if kind == "vs" else op.ps
    return span is not None and span[0] <= version <= span[1]


def opcode_name(op: Opcode, kind: str, version: tuple[int, int], control: int = 0) -> str:
    """The mnemonic in this version (texcoord/texcrd, tex/texld, texldp/texldb, ifc_gt...)."""
    if kind == "ps" and version < (1, 4):
        if op.code == 66:
            return "tex"
    if kind == "ps" and version == (1, 4) and op.code == 64:
        return "texcrd"
    if op.code == 66 and version >= (2, 0):
        return {0: "texld", 1: "texldp", 2: "texldb"}.get(control, "texld")
    if op.code in (41, 45, 94):
        return f"{ {41: 'if', 45: 'break', 94: 'setp'}[op.code]}_{COMPARISONS.get(control, '?')}"
    return op.name


def operand_count(op: Opcode, kind: str, version: tuple[int, int]) -> tuple[bool, int]:
    """(has destination, number of sources) for this version.

    sincos and sgn take two scratch registers before SM3; texcoord (texcrd) and texld take
    their texture-coordinate register as a source in ps_1_4, texld its sampler too from
    ps_2_0 on; tex and texcoord of ps_1_1-1_3 name only the destination t#.
    """
    if op.code in (37, 34) and version >= (3, 0):
        return True, 1
    if op.code == 64:
        return True, 1 if version == (1, 4) else 0
    if op.code == 66:
        return True, 0 if version < (1, 4) else 1 if version == (1, 4) else 2
    return op.dst, op.srcs


def slot_cost(op: Opcode, kind: str, version: tuple[int, int], predicated: bool = False) -> int:
    """Instruction slots the instruction uses, from the per-version instruction lists.

    A predicated instruction takes one slot more (as fxc counts it).
    vs_1_1 expands exp and log into 10 slots and frc into 3, while lit is 1 slot there;
    sincos in SM3 is 8 like SM2. Where the lists and fxc's listing disagree, the numbers
    are fxc's: nop counts 0, bem 1, texkill 1.
    """
    if predicated:
        return 1 + slot_cost(op, kind, version)
    if kind == "vs" and version == (1, 1):
        return {14: 10, 15: 10, 19: 3, 16: 1}.get(op.code, op.slots)
    if kind == "ps" and version < (2, 0):
        if op.code in (88, 9) and version < (1, 4):
            return 2
        if op.code == 68:
            return 2
        return op.slots
    return op.slots


def texture_slots(op: Opcode, kind: str, version: tuple[int, int]) -> int:
    """How many of the instruction's slots are texture slots (the rest are arithmetic).

    As fxc's listing counts them: the sampling and texture-coordinate instructions are all
    texture slots, except texldd (1 texture + 2 arithmetic); texkill and texdepth are
    arithmetic.
    """
    if op.kind != TEXTURE or op.code in (65, 87):
        return 0
    return 1 if op.code == 93 else slot_cost(op, kind, version)
