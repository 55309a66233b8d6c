"""Token stream -> :class:`~.program.Program`: the walk over the DWORDs and their bit fields.

:func:`decode_program` is the one entry point: it checks the version token, walks the
stream to the end token (comments kept as data, SM1 instructions sized by the opcode
table, SM2+ by their length field, which must agree with the operands), splits every
parameter token into its fields, then hands the instructions to
:func:`.validate.validate` for the per-version rules, and returns the immutable program.

Every failure is a :class:`ShaderError` (a D3DERR_INVALIDCALL ``InvalidCallError``) that
names the DWORD offset of the offending token and the rule it breaks; nothing in a broken
stream gets past this module to fail later inside a device.
"""

from __future__ import annotations

import struct

import numpy as np

from . import opcodes as ops
from .failure import ShaderError
from .program import (Comment, Declaration, DstParam, Instruction, Program, RelativeAddress,
                      SrcParam)
from .registers import ADDR, INPUT, LOOP, OUTPUT, SAMPLER, Limits
from .validate import validate

__all__ = ["decode_program", "version_of"]

_PARAM = 0x80000000


def version_of(token: int) -> tuple[str, tuple[int, int]] | None:
    """('vs' | 'ps', (major, minor)) of a D3D9 hardware version token, else None."""
    kind = {0xFFFE: "vs", 0xFFFF: "ps"}.get(token >> 16)
    version = ((token >> 8) & 0xFF, token & 0xFF)
    if kind is None or version not in ops.VERSIONS[kind]:
        return None
    return kind, version


class _Reader:
    """A cursor over the stream that reports where it ran out."""

    def __init__(self, words: list[int], where: str):
        self.words, self.where, self.pos = words, where, 0

    def fail(self, offset: int, rule: str):
        token = self.words[offset] if 0 <= offset < len(self.words) else None
        raise ShaderError(self.where, offset, token, rule)

    def take(self, start: int, what: str) -> int:
        if self.pos >= len(self.words):
            self.fail(start, f"the stream ends inside this instruction (expected {what})")
        word = self.words[self.pos]
        self.pos += 1
        return word

    def param(self, start: int, what: str) -> tuple[int, int]:
        offset = self.pos
        word = self.take(start, what)
        if not word & _PARAM:
            self.fail(offset, f"{what} token must have bit 31 set")
        return offset, word


def _fourcc(payload: list[int]) -> str:
    if not payload:
        return ""
    raw = struct.pack("<I", payload[0])
    return raw.decode("latin-1") if all(32 <= b < 127 for b in raw) else ""


def _reg(word: int) -> tuple[int, int]:
    return ((word >> 28) & 7) | ((word >> 8) & 0x18), word & 0x7FF


def _relative(r: _Reader, start: int, word: int, sm2: bool, vs11: bool) -> RelativeAddress | None:
    if not word & 0x2000:
        return None
    if vs11:
        return RelativeAddress(ADDR, 0, 0)        # vs_1_1: c[a0.x + n], no address token
    if not sm2:
        r.fail(r.pos - 1, "relative addressing is not available in this version")
    offset, token = r.param(start, "relative address")
    type_, index = _reg(token)
    if type_ not in (ADDR, LOOP) or index != 0:
        r.fail(offset, "a relative address must be a0 or aL")
    return RelativeAddress(type_, index, (token >> 16) & 3)


def _dst(r: _Reader, start: int, sm2: bool, vs11: bool) -> DstParam:
    offset, word = r.param(start, "destination parameter")
    type_, index = _reg(word)
    mods = (word >> 20) & 0xF
    if mods & 8:
        r.fail(offset, f"unknown result modifier bits 0x{mods:X}")
    shift = (word >> 24) & 0xF
    rel = _relative(r, start, word, sm2, vs11)
    return DstParam(type_, index, (word >> 16) & 0xF, bool(mods & 1), bool(mods & 2),
                    bool(mods & 4), shift - 16 if shift >= 8 else shift, rel)


def _src(r: _Reader, start: int, sm2: bool, vs11: bool) -> SrcParam:
    offset, word = r.param(start, "source parameter")
    type_, index = _reg(word)
    modifier = (word >> 24) & 0xF
    if modifier > 13:
        r.fail(offset, f"unknown source modifier {modifier}")
    swizzle = tuple((word >> (16 + 2 * k)) & 3 for k in range(4))
    return SrcParam(type_, index, swizzle, modifier, _relative(r, start, word, sm2, vs11))


def _instruction(r: _Reader, kind: str, version: tuple[int, int]) -> Instruction:
    start = r.pos
    token = r.take(start, "an instruction")
    code = token & 0xFFFF
    op = ops.OPCODES.get(code)
    if op is None:
        r.fail(start, f"unknown opcode {code}")
    profile = f"{kind}_{version[0]}_{'x' if version == (2, 1) else version[1]}"
    if not ops.available(op, kind, version):
        r.fail(start, f"{op.name} is not an instruction of {profile}")
    sm2 = version >= (2, 0)
    vs11 = kind == "vs" and version == (1, 1)
    length = (token >> 24) & 0xF
    control = (token >> 16) & 0xFF
    predicated = bool(token & 0x10000000)
    coissue = bool(token & 0x40000000)
    if token & 0x20000000:
        r.fail(start, "bit 29 of an instruction token is reserved")
    if not sm2 and length:
        r.fail(start, "an SM1 instruction token has no length field (bits 27-24 must be 0)")
    if predicated and version < (2, 1):
        r.fail(start, f"predication is not available in {profile}")
    if coissue and (kind != "ps" or sm2):
        r.fail(start, "co-issue (bit 30) exists only in ps_1_x")
    if code in (41, 45, 94):
        if control not in ops.COMPARISONS:
            r.fail(start, f"comparison {control} is not one of 1-6 (gt eq ge lt ne le)")
    elif code == 66 and sm2:
        if control not in (0, 1, 2):
            r.fail(start, f"texld control {control} is not 0 (texld), 1 (texldp) or 2 (texldb)")
    elif control:
        r.fail(start, f"{op.name} takes no control bits (bits 23-16 are {control})")
    name = ops.opcode_name(op, kind, version, control)
    dst, srcs, predicate, dcl, values = None, [], None, None, None
    if code == 31:
        usage_offset, usage = r.param(start, "dcl usage")
        dst = _dst(r, start, sm2, vs11)
        if usage & 0x07F0FFE0:
            r.fail(usage_offset, "dcl usage token has bits outside usage, index and texture type")
        semantic = dst.type == INPUT and (kind == "vs" or version >= (3, 0)) \
            or (kind, dst.type) == ("vs", OUTPUT) and version >= (3, 0)
        dcl = Declaration(usage & 0x1F if semantic else None, (usage >> 16) & 0xF,
                          (usage >> 27) & 0xF if dst.type == SAMPLER else None, usage)
    elif code in (81, 48, 47):
        dst = _dst(r, start, sm2, vs11)
        count = 1 if code == 47 else 4
        raw = [r.take(start, "constant values") for _ in range(count)]
        if code == 81:
            values = tuple(float(np.uint32(w).view(np.float32)) for w in raw)
        elif code == 48:
            values = tuple(w - (1 << 32) if w & 0x80000000 else w for w in raw)
        else:
            values = (bool(raw[0]),)
    else:
        has_dst, nsrc = ops.operand_count(op, kind, version)
        if has_dst:
            dst = _dst(r, start, sm2, vs11)
        if predicated:
            predicate = _src(r, start, sm2, vs11)
        srcs = [_src(r, start, sm2, vs11) for _ in range(nsrc)]
    if sm2 and r.pos - start - 1 != length:
        r.fail(start, f"the length field says {length} tokens, the operands of {name} take "
                      f"{r.pos - start - 1}")
    return Instruction(start, code, name, dst, tuple(srcs), predicate, control, coissue, dcl,
                       values)


def decode_program(tokens, kind: str | None = None, where: str = "shader",
                   limits: Limits | None = None) -> Program:
    """Decode and validate a token stream; the immutable Program, or ShaderError.

    `tokens` is a sequence of DWORDs (a uint32 array or ints). `kind` ('vs' / 'ps'), when
    given, is the kind the caller expects; `limits` are the caps-dependent register counts
    and slot limits (default: the REF caps). Words after the end token are ignored.
    """
    words = [int(w) for w in tokens]
    if not words:
        raise ShaderError(where, 0, None, "the stream is empty (no version token)")
    found = version_of(words[0])
    if found is None:
        raise ShaderError(where, 0, words[0], "not a Direct3D 9 hardware shader version token "
                                              "(vs 1_1, 2_0, 2_x, 3_0; ps 1_1-1_4, 2_0, 2_x, 3_0)")
    if kind is not None and found[0] != kind:
        raise ShaderError(where, 0, words[0], f"a {found[0]} version token where a {kind} "
                                              f"shader is expected")
    kind, version = found
    r = _Reader(words, where)
    r.pos = 1
    instructions, comments = [], []
    while True:
        if r.pos >= len(words):
            raise ShaderError(where, len(words), None, "the stream has no end token 0x0000FFFF")
        word = words[r.pos]
        if word == 0x0000FFFF:
            end = r.pos + 1
            break
        if word & 0xFFFF == ops.COMMENT and not word & _PARAM:
            size = (word >> 16) & 0x7FFF
            if r.pos + 1 + size > len(words):
                r.fail(r.pos, f"the comment's {size} payload DWORDs run past the stream's end")
            payload = words[r.pos + 1:r.pos + 1 + size]
            comments.append(Comment(r.pos, _fourcc(payload), struct.pack(f"<{size}I", *payload)))
            r.pos += 1 + size
            continue
        if word & _PARAM:
            r.fail(r.pos, "a parameter token (bit 31 set) where an instruction token belongs")
        instructions.append(_instruction(r, kind, version))
    usage = validate(kind, version, instructions, where, limits or Limits())
    return Program(kind=kind, version=version,
                   tokens=struct.pack(f"<{end}I", *words[:end]),
                   instructions=tuple(instructions), comments=tuple(comments), **usage)
