"""The per-version rules a decoded instruction list must keep, and the registers it uses.

:func:`validate` runs after :mod:`.decode` has split the tokens. It enforces, each rule
reported with the offending token's offset:

- register types and numbers per version (:mod:`.registers`), as source or destination,
  and which registers may be relatively addressed, by a0 or aL;
- modifiers per version: _sat (all ps, vs_3_0), _pp and _centroid (ps_2_0+), the ps_1_x
  result shift, the source modifiers of each version (bias/bx2/comp in ps_1_x, x2/dz/dw in
  ps_1_4, abs in SM3, not on the predicate); a write mask is never empty;
- operand kinds of the special instructions (def/defi/defb write c#/i#/b#, dcl names an
  input, output, sampler or texture register with a usage or texture type, mova writes a0,
  setp writes p0, call/loop/rep/if/callnz/breakp take labels, aL, i#, b#, p0, texld/texldl/
  texldd take a sampler) and the rule that dcl and def come before the code;
- declarations: vertex inputs, ps_2_0+ inputs and samplers, vs_3_0 outputs are declared
  before they are used, each register at most once;
- flow control: if/else/endif, loop/endloop, rep/endrep balanced, break inside a loop,
  loop/rep nesting (1 in vs_2_0, 4 otherwise), subroutines after the main ret, every
  call to an existing label, aL only inside a loop of the main program;
- ps_1_x structure: texture instructions before arithmetic (per phase in ps_1_4), at most
  one phase, co-issue only on arithmetic instructions that follow one;
- instruction slots: vs_1_1 128, vs_2_0/2_x 256, vs_3_0 and ps_2_x/ps_3_0 from the caps,
  ps_1_1-1_3 4 texture + 8 arithmetic, ps_1_4 6 + 8 per phase, ps_2_0 32 + 64.

Not enforced (documented in docs/shader-programs.md): read-port limits (distinct c#/v#
per instruction), the ps_2_0 swizzle and mask restrictions, dependent-read depth, and
the requirement to write oPos / oC0.
"""

from __future__ import annotations

from . import opcodes as ops
from .failure import ShaderError
from .registers import (ADDR, ATTROUT, COLOROUT, CONST, CONSTBOOL, CONSTINT, DEPTHOUT, INPUT,
                        LABEL, LOOP, MISCTYPE, OUTPUT, PREDICATE, RASTOUT, SAMPLER, TEMP,
                        TEXCRDOUT, TEXTURE, Limits, register_file, register_name)

__all__ = ["validate"]

_SETUP = (31, 81, 48, 47)
#: ps_1_x texture instructions that sample the stage of their destination t# / r#.
_SAMPLING_PS1 = (66, 67, 68, 69, 70, 72, 74, 76, 77, 82, 83)


class _Check:
    def __init__(self, kind, version, where, limits):
        self.kind, self.version, self.where = kind, version, where
        self.files = register_file(kind, version, limits)
        self.limits = limits
        self.profile = f"{kind}_{version[0]}_{'x' if version == (2, 1) else version[1]}"

    def fail(self, ins, rule):
        raise ShaderError(self.where, ins.offset, None, f"{ins.name}: {rule}")

    def name(self, type_, index):
        return register_name(self.kind, self.version, type_, index)

    def register(self, ins, type_, index, role):
        f = self.files.get(type_)
        allowed = f is not None and (f.src if role == "source" else f.dst)
        if not allowed:
            self.fail(ins, f"register type {type_} ({self.name(type_, index)}) cannot be a "
                           f"{role} in {self.profile}")
        if index >= f.count:
            self.fail(ins, f"{self.name(type_, index)} is out of range: {self.profile} has "
                           f"{f.count} {self.name(type_, 0).rstrip('0')}# registers")

    def relative(self, ins, type_, rel, role):
        if rel is None:
            return
        f = self.files[type_]
        if not f.relative or (role == "destination" and type_ != OUTPUT):
            self.fail(ins, f"{self.name(type_, 0).rstrip('0')}# cannot be relatively "
                           f"addressed as a {role} in {self.profile}")
        if self.kind == "ps" and rel.type != LOOP:
            self.fail(ins, "pixel shaders index input registers with aL only")
        if self.kind == "vs" and rel.type == LOOP and self.version < (2, 0):
            self.fail(ins, "aL does not exist in vs_1_1")
        if self.kind == "vs" and rel.type == LOOP and type_ != CONST and self.version < (3, 0):
            self.fail(ins, "aL indexes only constants before vs_3_0")


def _src_modifiers(kind, version, type_):
    if kind == "ps" and version < (2, 0):
        allowed = {0, 1, 2, 3, 4, 5, 6}
        if version == (1, 4):
            allowed |= {7, 8, 9, 10}
    else:
        allowed = {0, 1}
        if version >= (3, 0):
            allowed |= {11, 12}
    if type_ == PREDICATE:
        allowed |= {13}
    return allowed


def validate(kind: str, version: tuple[int, int], instructions: list, where: str,
             limits: Limits) -> dict:
    """Check the rules of the module docstring; return the Program's register-use fields."""
    c = _Check(kind, version, where, limits)
    sm2 = version >= (2, 0)
    ps1 = kind == "ps" and not sm2
    declared: dict[tuple[int, int], object] = {}
    float_defs, int_defs, bool_defs = {}, {}, {}
    reads, writes, out_masks = set(), {}, {}
    ps1_inputs, ps1_samplers = set(), set()
    labels, calls = {}, []
    blocks: list = []           # [kind, opening instruction, else seen] of the open blocks
    code_started = main_done = between = False
    needs_dcl = {SAMPLER, INPUT, MISCTYPE} | ({TEXTURE} if kind == "ps" else set())
    phase_seen = False
    tex_slots = arith_slots = total_slots = 0
    previous_arith = False
    max_loops = 1 if (kind, version) == ("vs", (2, 0)) else 4

    for position, ins in enumerate(instructions):
        op = ops.OPCODES[ins.opcode]
        setup = ins.opcode in _SETUP
        if setup:
            if code_started:
                c.fail(ins, "dcl and def instructions must come before the shader's code")
        elif ins.opcode != ops.PHASE:
            code_started = True
        if between and ins.opcode != 30:
            c.fail(ins, "after a ret that ends a function only a label may follow")

        # destination
        d = ins.dst
        if d is not None:
            if d.mask == 0:
                c.fail(ins, "the write mask is empty")
            if d.saturate and kind == "vs" and version < (3, 0):
                c.fail(ins, f"_sat is not available in {c.profile}")
            if (d.partial_precision or d.centroid) and (kind == "vs" or not sm2):
                c.fail(ins, f"_pp and _centroid are not available in {c.profile}")
            if d.shift and not ps1:
                c.fail(ins, f"a result shift (_x2, _d2 ...) is available only in ps_1_x")
            if d.shift not in (0, 1, 2, 3, -1, -2, -3):
                c.fail(ins, f"result shift {d.shift} is not one of x2 x4 x8 d2 d4 d8")
        if ins.opcode == 81:
            _def_target(c, ins, CONST, float_defs)
        elif ins.opcode == 48:
            _def_target(c, ins, CONSTINT, int_defs)
        elif ins.opcode == 47:
            _def_target(c, ins, CONSTBOOL, bool_defs)
        elif ins.opcode == 31:
            _declare(c, ins, declared)
        elif d is not None:
            _destination(c, ins, d, ps1)
            c.relative(ins, d.type, d.relative, "destination")
            if kind == "vs" and version >= (3, 0) and d.type == OUTPUT \
                    and (d.type, d.index) not in declared \
                    and d.relative is None:
                c.fail(ins, f"{c.name(d.type, d.index)} is written but not declared (dcl)")
            writes[(d.type, d.index)] = writes.get((d.type, d.index), 0) | d.mask
            if d.type in (RASTOUT, ATTROUT, TEXCRDOUT, COLOROUT, DEPTHOUT) or (ps1 and d.type == TEMP
                                                                               and d.index == 0):
                out_masks[(d.type, d.index)] = out_masks.get((d.type, d.index), 0) | d.mask
            if ps1 and ins.opcode in _SAMPLING_PS1:
                ps1_samplers.add(d.index)
            if ps1 and d.type == TEXTURE:
                ps1_inputs.add((TEXTURE, d.index))

        # predicate and sources
        if ins.predicate is not None:
            p = ins.predicate
            if p.type != PREDICATE or p.index != 0 or p.modifier not in (0, 13):
                c.fail(ins, "the predicate must be p0 or !p0")
            reads.add((PREDICATE, 0))
        for k, s in enumerate(ins.srcs):
            c.register(ins, s.type, s.index, "source")
            c.relative(ins, s.type, s.relative, "source")
            if s.modifier not in _src_modifiers(kind, version, s.type):
                c.fail(ins, f"source modifier {s.modifier} is not available on "
                            f"{c.name(s.type, s.index)} in {c.profile}")
            if s.modifier in (9, 10) and ins.opcode not in (64, 66):
                c.fail(ins, "_dz and _dw apply only to texld and texcrd sources")
            if s.relative is not None and s.relative.type == LOOP and not main_done \
                    and not any(b[0] == "loop" for b in blocks):
                c.fail(ins, "aL is used outside a loop")
            _special_source(c, ins, k, s)
            if (kind == "vs" or sm2) and s.type in needs_dcl and s.relative is None \
                    and (s.type, s.index) not in declared:
                c.fail(ins, f"{c.name(s.type, s.index)} is read but not declared (dcl)")
            if ps1 and s.type in (INPUT, TEXTURE):
                ps1_inputs.add((s.type, s.index))
            reads.add((s.type, s.index))
        _operand_kinds(c, ins)

        # flow control
        code = ins.opcode
        if code in (40, 41):
            blocks.append(["if", ins, False])
        elif code == 42:
            if not blocks or blocks[-1][0] != "if" or blocks[-1][2]:
                c.fail(ins, "else without an open if")
            blocks[-1][2] = True
        elif code == 43:
            if not blocks or blocks[-1][0] != "if":
                c.fail(ins, "endif without an open if")
            blocks.pop()
        elif code in (27, 38):
            blocks.append(["loop" if code == 27 else "rep", ins, False])
            if sum(b[0] in ("loop", "rep") for b in blocks) > max_loops:
                c.fail(ins, f"loop/rep blocks nest at most {max_loops} deep in {c.profile}")
        elif code in (29, 39):
            want = "loop" if code == 29 else "rep"
            if not blocks or blocks[-1][0] != want:
                c.fail(ins, f"{ins.name} without an open {want}")
            blocks.pop()
        elif code in (44, 45, 96):
            if not any(b[0] in ("loop", "rep") for b in blocks):
                c.fail(ins, "break outside a loop or rep block")
        elif code == 28:
            if blocks:
                c.fail(ins, f"ret inside an open {blocks[-1][0]} block")
            main_done = between = True
        elif code == 30:
            if not between:
                c.fail(ins, "a label must follow a ret (subroutines come after the main code)")
            between = False
            number = ins.srcs[0].index
            if number in labels:
                c.fail(ins, f"label l{number} is defined twice")
            labels[number] = position
        elif code in (25, 26):
            calls.append((ins, ins.srcs[0].index))

        # ps_1_x order and slots
        if ps1:
            if code == ops.PHASE:
                if phase_seen:
                    c.fail(ins, "ps_1_4 has at most one phase instruction")
                phase_seen = True
                tex_slots = arith_slots = 0
                previous_arith = False
                continue
            if op.kind == ops.TEXTURE:
                if arith_slots:
                    c.fail(ins, "texture instructions must come before arithmetic instructions")
                tex_slots += ops.slot_cost(op, kind, version)
                _ps1_slots(c, ins, tex_slots, arith_slots)
                previous_arith = False
            elif op.kind == ops.ARITH:
                if ins.coissue and not previous_arith:
                    c.fail(ins, "a co-issued instruction must follow an arithmetic instruction")
                if ins.coissue and instructions[position - 1].coissue:
                    c.fail(ins, "only two instructions can be co-issued")
                if not ins.coissue:
                    arith_slots += ops.slot_cost(op, kind, version)
                    _ps1_slots(c, ins, tex_slots, arith_slots)
                previous_arith = True
            if ins.coissue and op.kind != ops.ARITH:
                c.fail(ins, "only arithmetic instructions can be co-issued")
        elif not setup:
            cost = ops.slot_cost(op, kind, version, ins.predicate is not None)
            total_slots += cost
            if kind == "ps" and version == (2, 0):
                texture = ops.texture_slots(op, kind, version)
                tex_slots += texture
                arith_slots += cost - texture
            _sm2_slots(c, ins, total_slots, tex_slots, arith_slots)

    if blocks:
        opened = blocks[-1][1]
        c.fail(opened, f"this {blocks[-1][0]} block is never closed")
    for ins, number in calls:
        if number not in labels:
            c.fail(ins, f"label l{number} is not defined")
    if ps1:
        total_slots = sum(ops.slot_cost(ops.OPCODES[i.opcode], kind, version)
                          for i in instructions if i.opcode not in _SETUP and not i.coissue)

    return _usage(c, declared, float_defs, int_defs, bool_defs, reads, writes, out_masks,
                  ps1_inputs, ps1_samplers, labels, total_slots)


def _def_target(c, ins, type_, table):
    d = ins.dst
    if d.type != type_:
        c.fail(ins, f"the destination must be a {c.name(type_, 0).rstrip('0')}# register")
    if d.relative is not None or d.saturate or d.partial_precision or d.centroid or d.shift \
            or d.mask != 0xF:
        c.fail(ins, "the destination of a def takes no mask, modifier or relative address")
    f = c.files.get(type_)
    if f is None:
        c.fail(ins, f"{c.profile} has no {c.name(type_, 0).rstrip('0')}# registers")
    if d.index >= f.count:
        c.fail(ins, f"{c.name(type_, d.index)} is out of range ({f.count} registers)")
    if d.index in table:
        c.fail(ins, f"{c.name(type_, d.index)} is defined twice")
    table[d.index] = ins.values if type_ != CONSTBOOL else ins.values[0]


def _declare(c, ins, declared):
    d, dcl, kind, version = ins.dst, ins.dcl, c.kind, c.version
    if kind == "vs":
        allowed = (INPUT, OUTPUT, SAMPLER) if version >= (3, 0) else (INPUT,)
    elif version >= (3, 0):
        allowed = (INPUT, MISCTYPE, SAMPLER)
    else:
        allowed = (INPUT, TEXTURE, SAMPLER)
    if d.type not in allowed:
        c.fail(ins, f"{c.name(d.type, d.index)} cannot be declared in {c.profile}")
    f = c.files[d.type]
    if d.index >= f.count:
        c.fail(ins, f"{c.name(d.type, d.index)} is out of range: {c.profile} has {f.count}")
    if d.saturate or d.shift or d.relative is not None:
        c.fail(ins, "a declaration takes no _sat, shift or relative address")
    if d.type == SAMPLER:
        if dcl.sampler_type not in (2, 3, 4):
            c.fail(ins, f"sampler texture type {dcl.sampler_type} is not 2d (2), cube (3) "
                        f"or volume (4)")
        if dcl.raw & 0x000F001F:
            c.fail(ins, "a sampler declaration carries no usage")
    else:
        if dcl.raw & 0x78000000:
            c.fail(ins, "only a sampler declaration carries a texture type")
        if dcl.usage is not None and dcl.usage > 13:
            c.fail(ins, f"usage {dcl.usage} is not a D3DDECLUSAGE (0-13)")
        if d.type == MISCTYPE and d.mask != 0xF and d.index == 1:
            c.fail(ins, "vFace is declared without a mask")
        if d.type == MISCTYPE and d.index == 0 and d.mask not in (1, 2, 3):
            c.fail(ins, "vPos is declared with the mask .x, .y or .xy")
    if (d.type, d.index) in declared:
        c.fail(ins, f"{c.name(d.type, d.index)} is declared twice")
    declared[(d.type, d.index)] = ins


def _destination(c, ins, d, ps1):
    code = ins.opcode
    if code == 65:              # texkill names its operand as a destination, but reads it
        if d.type not in (TEMP, TEXTURE, INPUT):
            c.fail(ins, "texkill takes an r#, t# or v# register")
        c.register(ins, d.type, d.index, "destination" if d.type == TEMP else "source")
        return
    if d.type == ADDR and c.kind == "vs":
        if code != (1 if c.version < (2, 0) else 46):
            c.fail(ins, "a0 is written by mov in vs_1_1 and by mova from vs_2_0 on")
        if c.version < (2, 0) and d.mask != 1:
            c.fail(ins, "vs_1_1 has only a0.x")
    elif code == 46:
        c.fail(ins, "mova writes a0")
    if d.type == PREDICATE and code != 94:
        c.fail(ins, "p0 is written only by setp")
    if code == 94 and d.type != PREDICATE:
        c.fail(ins, "setp writes p0")
    if c.kind == "ps" and c.version >= (2, 0) and ops.OPCODES[code].kind == ops.TEXTURE \
            and d.type != TEMP:
        c.fail(ins, "texture instructions write an r# register")
    if ps1 and c.version < (1, 4) and ops.OPCODES[code].kind == ops.TEXTURE and d.type != TEXTURE:
        c.fail(ins, "ps_1_1-ps_1_3 texture instructions write a t# register")
    c.register(ins, d.type, d.index, "destination")


def _special_source(c, ins, k, s):
    code = ins.opcode
    if s.type == LABEL and not (code in (25, 26, 30) and k == 0):
        c.fail(ins, "a label can only be called or defined")
    if s.type == SAMPLER and not (code in (66, 95, 93) and k == 1):
        c.fail(ins, "a sampler is only the second source of texld, texldl and texldd")
    if s.type == LOOP and not (code == 27 and k == 0):
        c.fail(ins, "aL is read only as loop's counter or as a relative address")


def _operand_kinds(c, ins):
    code, s = ins.opcode, ins.srcs
    want = {25: ((LABEL,),), 26: ((LABEL,), (CONSTBOOL, PREDICATE)), 30: ((LABEL,),),
            27: ((LOOP,), (CONSTINT,)), 38: ((CONSTINT,),), 40: ((CONSTBOOL, PREDICATE),),
            96: ((PREDICATE,),)}.get(code)
    if code in (66, 95, 93) and len(s) >= 2:
        want = (None, (SAMPLER,)) + (None,) * (len(s) - 2)
    if want is None:
        return
    for k, types in enumerate(want):
        if types is not None and s[k].type not in types:
            names = " or ".join(c.name(t, 0).rstrip("0") + ("" if t == LOOP else "#")
                                for t in types)
            c.fail(ins, f"operand {k + 1} must be {names}")


def _ps1_slots(c, ins, tex, arith):
    tex_max = 6 if c.version == (1, 4) else 4
    if tex > tex_max or arith > 8:
        c.fail(ins, f"{c.profile} allows {tex_max} texture and 8 arithmetic instruction slots"
                    f"{' per phase' if c.version == (1, 4) else ''}; this makes {tex} and {arith}")


def _sm2_slots(c, ins, total, tex, arith):
    if c.kind == "ps" and c.version == (2, 0):
        if tex > 32 or arith > 64:
            c.fail(ins, f"ps_2_0 allows 32 texture and 64 arithmetic instruction slots; this "
                        f"makes {tex} and {arith}")
        return
    limit = {("vs", (1, 1)): 128, ("vs", (2, 0)): 256, ("vs", (2, 1)): 256,
             ("vs", (3, 0)): c.limits.vs3_slots, ("ps", (2, 1)): c.limits.ps2x_slots,
             ("ps", (3, 0)): c.limits.ps3_slots}[(c.kind, c.version)]
    if total > limit:
        c.fail(ins, f"{c.profile} allows {limit} instruction slots; this makes {total}")


def _usage(c, declared, float_defs, int_defs, bool_defs, reads, writes, out_masks, ps1_inputs,
           ps1_samplers, labels, slots):
    inputs, outputs, samplers = [], [], []
    for (type_, index), ins in sorted(declared.items()):
        entry = (type_, index, ins.dcl.usage, ins.dcl.usage_index, ins.dst.mask)
        if type_ == SAMPLER:
            samplers.append((index, ins.dcl.sampler_type))
        elif type_ == OUTPUT and c.kind == "vs":
            outputs.append(entry)
        else:
            inputs.append(entry)
    if c.kind == "ps" and c.version < (2, 0):
        inputs = [(t, i, None, 0, 0xF) for t, i in sorted(ps1_inputs)]
        samplers = [(i, 0) for i in sorted(ps1_samplers)]
    if not (c.kind == "vs" and c.version >= (3, 0)):
        outputs = [(t, i, None, 0, m) for (t, i), m in sorted(out_masks.items())]
    return dict(inputs=tuple(inputs), outputs=tuple(outputs), samplers=tuple(samplers),
                float_defs=tuple(sorted(float_defs.items())),
                int_defs=tuple(sorted(int_defs.items())),
                bool_defs=tuple(sorted(bool_defs.items())),
                reads=frozenset(reads), writes=frozenset(writes),
                labels=tuple(sorted(labels.items())), slots=slots)
