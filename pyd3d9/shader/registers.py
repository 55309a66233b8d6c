"""Register files of each shader version: types, asm names, counts and what may use them.

Register types are the D3DSPR_* numbers of d3d9types.h. Two numbers mean different
registers in vertex and pixel shaders (3 is a0 in a VS and t# in a PS; 6 is oT# before
vs_3_0 and o# in it), so every name lookup takes the shader kind and version.

:func:`register_file` gives, for one version, each register type's count and whether it
can be a source, a destination, or relatively addressed; the numbers come from the
Microsoft asm reference's *Registers - <version>* pages. Counts that a device's caps decide
(temporaries of vs_2_x / ps_2_x, vs constant floats) come from a :class:`Limits`, whose
defaults are the REF device's caps.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TEMP", "INPUT", "CONST", "ADDR", "TEXTURE", "RASTOUT", "ATTROUT", "TEXCRDOUT",
           "OUTPUT", "CONSTINT", "COLOROUT", "DEPTHOUT", "SAMPLER", "CONSTBOOL", "LOOP",
           "MISCTYPE", "LABEL", "PREDICATE", "RegisterFile", "Limits", "register_file",
           "register_name", "RASTOUT_NAMES", "MISC_NAMES"]

TEMP, INPUT, CONST, ADDR, RASTOUT, ATTROUT, TEXCRDOUT = 0, 1, 2, 3, 4, 5, 6
TEXTURE, OUTPUT = 3, 6
CONSTINT, COLOROUT, DEPTHOUT, SAMPLER = 7, 8, 9, 10
CONSTBOOL, LOOP, MISCTYPE, LABEL, PREDICATE = 14, 15, 17, 18, 19

RASTOUT_NAMES = ("oPos", "oFog", "oPts")
MISC_NAMES = ("vPos", "vFace")


@dataclass(frozen=True)
class Limits:
    """The caps-dependent register counts and slot limits (defaults: the REF caps)."""
    vs_consts: int = 256
    vs2x_temps: int = 32
    ps2x_temps: int = 32
    ps2x_slots: int = 512
    vs3_slots: int = 32768
    ps3_slots: int = 32768


@dataclass(frozen=True)
class RegisterFile:
    """One register type in one version: how many, and who may read, write, index it."""
    type: int
    count: int
    src: bool
    dst: bool
    relative: bool = False


def _files(kind: str, version: tuple[int, int], limits: Limits) -> list[RegisterFile]:
    R = RegisterFile
    if kind == "vs":
        temps = {(1, 1): 12, (2, 0): 12, (2, 1): limits.vs2x_temps, (3, 0): 32}[version]
        files = [R(TEMP, temps, True, True), R(INPUT, 16, True, False, version >= (3, 0)),
                 R(CONST, limits.vs_consts, True, False, True), R(ADDR, 1, False, True)]
        if version < (3, 0):
            files += [R(RASTOUT, 3, False, True), R(ATTROUT, 2, False, True),
                      R(TEXCRDOUT, 8, False, True)]
        else:
            files += [R(OUTPUT, 12, False, True, True), R(SAMPLER, 4, True, False)]
        if version >= (2, 0):
            files += [R(CONSTINT, 16, True, False), R(CONSTBOOL, 16, True, False),
                      R(LOOP, 1, True, False), R(LABEL, 2048 if version >= (3, 0) else 16,
                                                    True, False)]
        if version >= (2, 1):
            files.append(R(PREDICATE, 1, True, True))
        return files
    if version < (2, 0):
        ps14 = version == (1, 4)
        return [R(TEMP, 6 if ps14 else 2, True, True), R(INPUT, 2, True, False),
                R(CONST, 8, True, False), R(TEXTURE, 6 if ps14 else 4, True, not ps14)]
    files = [R(TEMP, {(2, 0): 12, (2, 1): limits.ps2x_temps, (3, 0): 32}[version], True, True),
             R(CONST, 224 if version >= (3, 0) else 32, True, False),
             R(SAMPLER, 16, True, False), R(COLOROUT, 4, False, True),
             R(DEPTHOUT, 1, False, True)]
    if version < (3, 0):
        files += [R(INPUT, 2, True, False), R(TEXTURE, 8, True, False)]
    else:
        files += [R(INPUT, 10, True, False, True), R(MISCTYPE, 2, True, False),
                  R(LOOP, 1, True, False)]
    if version >= (2, 1):
        files += [R(CONSTINT, 16, True, False), R(CONSTBOOL, 16, True, False),
                  R(PREDICATE, 1, True, True), R(LABEL, 2048 if version >= (3, 0) else 16,
                                                     True, False)]
    return files


def register_file(kind: str, version: tuple[int, int],
                  limits: Limits | None = None) -> dict[int, RegisterFile]:
    """Register type -> RegisterFile for the shader kind and version."""
    return {f.type: f for f in _files(kind, version, limits or Limits())}


def register_name(kind: str, version: tuple[int, int], type_: int, index: int) -> str:
    """The asm spelling of a register (r0, c12, oPos, oT3, o3, vFace, aL, p0 ...)."""
    vs = kind == "vs"
    if type_ == RASTOUT and vs:
        return RASTOUT_NAMES[index] if index < 3 else f"oRast{index}"
    if type_ == MISCTYPE:
        return MISC_NAMES[index] if index < 2 else f"vMisc{index}"
    if type_ == LOOP:
        return "aL"
    if type_ == DEPTHOUT:
        return "oDepth"
    if type_ == ADDR:
        return f"a{index}" if vs else f"t{index}"
    if type_ == TEXCRDOUT:
        return f"o{index}" if vs and version >= (3, 0) else f"oT{index}"
    prefix = {TEMP: "r", INPUT: "v", CONST: "c", ATTROUT: "oD", CONSTINT: "i", COLOROUT: "oC",
              SAMPLER: "s", CONSTBOOL: "b", LABEL: "l", PREDICATE: "p", 11: "c", 12: "c",
              13: "c", 16: "h"}.get(type_)
    if prefix is None:
        return f"?{type_}:{index}"
    if type_ in (11, 12, 13):
        index += 2048 * (type_ - 10)
    return f"{prefix}{index}"
