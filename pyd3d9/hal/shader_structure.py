"""A shader program's control flow as a tree: the shape HAL's translator generates code from.

The bytecode is flat (``if`` ... ``else`` ... ``endif``, ``loop`` ... ``endloop``, labels
after the main ``ret``); the translator wants nested blocks it can turn into nested Python
statements, and the subroutine bodies it inlines at each call (call depth is then known
when the code is generated, so the §16 nesting limit of 4 open calls is applied there).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InvalidCallError
from ..shader.opcodes import OPCODES
from ..shader.program import Instruction, Program

__all__ = ["Op", "If", "Loop", "Call", "Break", "Structure", "structure", "base_name"]

_SETUP = frozenset(("nop", "dcl", "def", "defi", "defb"))
_ENDS = frozenset(("else", "endif", "endloop", "endrep", "ret", "label"))


def base_name(ins: Instruction) -> str:
    """The opcode's name independent of version flavour (``ifc`` for if_lt, ``texld``...)."""
    return OPCODES[ins.opcode].name


@dataclass(frozen=True)
class Op:
    """A computing instruction (arithmetic, texture, texkill, mova, setp) at index `pc`."""
    pc: int
    ins: Instruction


@dataclass(frozen=True)
class If:
    """if / if_cmp with its then block and its else block (None without else)."""
    pc: int
    ins: Instruction
    then: tuple
    other: tuple | None


@dataclass(frozen=True)
class Loop:
    """loop aL, i# or rep i# and its body."""
    pc: int
    ins: Instruction
    body: tuple


@dataclass(frozen=True)
class Call:
    """call l# / callnz l#, b# / callnz l#, (!)p0.c."""
    pc: int
    ins: Instruction


@dataclass(frozen=True)
class Break:
    """break / break_cmp / breakp."""
    pc: int
    ins: Instruction


@dataclass(frozen=True)
class Structure:
    """The main code's tree and each subroutine's tree by label number."""
    main: tuple
    subroutines: dict


def structure(program: Program) -> Structure:
    """Parse a validated program's flow into nested blocks."""
    instructions = program.instructions
    main, end = _block(program, 0)
    if end < len(instructions) and base_name(instructions[end]) not in ("ret", "label"):
        raise InvalidCallError(f"{program.profile}: unbalanced "
                               f"{instructions[end].name} at instruction {end}")
    subs = {}
    for label, pc in program.labels:
        body, stop = _block(program, pc + 1)
        if stop < len(instructions) and base_name(instructions[stop]) not in ("ret", "label"):
            raise InvalidCallError(f"{program.profile}: unbalanced "
                                   f"{instructions[stop].name} in subroutine l{label}")
        subs[label] = body
    return Structure(main, subs)


def _block(program: Program, pc: int):
    """Nodes from `pc` up to the next else/endif/endloop/endrep/ret/label (its index)."""
    instructions = program.instructions
    nodes = []
    while pc < len(instructions):
        ins = instructions[pc]
        name = base_name(ins)
        if name in _ENDS:
            return tuple(nodes), pc
        if name in ("if", "ifc"):
            then, stop = _block(program, pc + 1)
            other = None
            if _name_at(program, stop) == "else":
                other, stop = _block(program, stop + 1)
            _expect(program, stop, ("endif",), ins)
            nodes.append(If(pc, ins, then, other))
            pc = stop + 1
        elif name in ("loop", "rep"):
            body, stop = _block(program, pc + 1)
            _expect(program, stop, ("endloop", "endrep"), ins)
            nodes.append(Loop(pc, ins, body))
            pc = stop + 1
        elif name in ("call", "callnz"):
            nodes.append(Call(pc, ins))
            pc += 1
        elif name in ("break", "breakc", "breakp"):
            nodes.append(Break(pc, ins))
            pc += 1
        else:
            if name not in _SETUP:
                nodes.append(Op(pc, ins))
            pc += 1
    return tuple(nodes), pc


def _name_at(program: Program, pc: int):
    return base_name(program.instructions[pc]) if pc < len(program.instructions) else None


def _expect(program: Program, pc: int, names, opener: Instruction):
    found = _name_at(program, pc)
    if found not in names:
        what = "the end of the program" if found is None else program.instructions[pc].name
        raise InvalidCallError(f"{program.profile}: {opener.name} is closed by {what}; HAL "
                               "translates ret only at the end of the main code or of a "
                               "subroutine")
