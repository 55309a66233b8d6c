"""The fixed-function texture stages, one quad at a time (pipeline contract §13).

`texture_stages(snapshot, layout)` reads the draw's texture-stage states once and returns a
`TextureStages` (None when stage 0 is disabled: the pixel's colour is then its diffuse).
`TextureStages.quad(values, mask)` runs the cascade for the four pixels of a quad (value
lists in the varying layout, QuadRecord order) and returns the CURRENT register of each
covered pixel, None for a helper pixel. Helper pixels only supply derivatives (contract
§10): their texture coordinates are computed, and a bump stage's texel is read at all four
pixels because it moves the next stage's coordinates, whose derivatives come from the quad.

Every arithmetic step is a float32 scalar operation in the contract's order; the HAL twin
(`pyd3d9/hal/texture_stages.py`) is vectorised and independent.
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DRS_TEXTUREFACTOR, D3DTA_COMPLEMENT, D3DTA_ALPHAREPLICATE,
                         D3DTA_CONSTANT, D3DTA_CURRENT, D3DTA_DIFFUSE, D3DTA_SPECULAR,
                         D3DTA_TEMP, D3DTA_TEXTURE, D3DTA_TFACTOR, D3DTOP_ADD, D3DTOP_ADDSIGNED,
                         D3DTOP_ADDSIGNED2X, D3DTOP_ADDSMOOTH, D3DTOP_BLENDCURRENTALPHA,
                         D3DTOP_BLENDDIFFUSEALPHA, D3DTOP_BLENDFACTORALPHA,
                         D3DTOP_BLENDTEXTUREALPHA, D3DTOP_BLENDTEXTUREALPHAPM,
                         D3DTOP_BUMPENVMAP, D3DTOP_BUMPENVMAPLUMINANCE, D3DTOP_DISABLE,
                         D3DTOP_DOTPRODUCT3, D3DTOP_LERP, D3DTOP_MODULATE, D3DTOP_MODULATE2X,
                         D3DTOP_MODULATE4X, D3DTOP_MODULATEALPHA_ADDCOLOR,
                         D3DTOP_MODULATECOLOR_ADDALPHA, D3DTOP_MODULATEINVALPHA_ADDCOLOR,
                         D3DTOP_MODULATEINVCOLOR_ADDALPHA, D3DTOP_MULTIPLYADD,
                         D3DTOP_PREMODULATE, D3DTOP_SELECTARG1, D3DTOP_SELECTARG2,
                         D3DTOP_SUBTRACT, D3DTSS_ALPHAARG0, D3DTSS_ALPHAARG1, D3DTSS_ALPHAARG2,
                         D3DTSS_ALPHAOP, D3DTSS_BUMPENVLOFFSET, D3DTSS_BUMPENVLSCALE,
                         D3DTSS_BUMPENVMAT00, D3DTSS_BUMPENVMAT01, D3DTSS_BUMPENVMAT10,
                         D3DTSS_BUMPENVMAT11, D3DTSS_COLORARG0, D3DTSS_COLORARG1,
                         D3DTSS_COLORARG2, D3DTSS_COLOROP, D3DTSS_CONSTANT, D3DTSS_RESULTARG,
                         D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_PROJECTED)
from ..texels import TexelCache
from ..varyings import COLOR, TEXCOORD, VaryingLayout
from .arith import sat
from .sampler import read_states, sample

F32 = np.float32
_ZERO, _HALF, _ONE, _TWO, _FOUR = F32(0), F32(0.5), F32(1), F32(2), F32(4)
_STAGES = 8
_BUMP_OPS = (D3DTOP_BUMPENVMAP, D3DTOP_BUMPENVMAPLUMINANCE)
_COLOUR_ONLY = (D3DTOP_MODULATEALPHA_ADDCOLOR, D3DTOP_MODULATECOLOR_ADDALPHA,
                D3DTOP_MODULATEINVALPHA_ADDCOLOR, D3DTOP_MODULATEINVCOLOR_ADDALPHA) + _BUMP_OPS
_LAST_OP = D3DTOP_LERP
_ARG_BITS = 0x3F          # D3DTA source (0xF) and the COMPLEMENT, ALPHAREPLICATE modifiers

#: Decoded texture levels, one cache for every REF draw (entries die with their memory).
TEXELS = TexelCache()


def _float_state(dword) -> F32:
    return np.array([int(dword) & 0xFFFFFFFF], dtype=np.uint32).view(np.float32)[0]


def _d3dcolor(c) -> tuple:
    c = int(c) & 0xFFFFFFFF
    return tuple(F32(v) / F32(255) for v in ((c >> 16) & 255, (c >> 8) & 255, c & 255,
                                             (c >> 24) & 255))


def used_args(op: int) -> tuple:
    """Which of ARG0, ARG1, ARG2 an op reads (contract §13, Wine's is_invalid_op)."""
    if op == D3DTOP_SELECTARG1:
        return (1,)
    if op == D3DTOP_SELECTARG2:
        return (2,)
    if op in (D3DTOP_MULTIPLYADD, D3DTOP_LERP):
        return (0, 1, 2)
    if op in _BUMP_OPS:
        return ()
    return (1, 2)


def reads_texture(op: int, args: tuple) -> bool:
    """Whether the op reads the stage's texel: as an argument it uses, through T.a, or as
    the bump map."""
    if op in (D3DTOP_BLENDTEXTUREALPHA, D3DTOP_BLENDTEXTUREALPHAPM) + _BUMP_OPS:
        return True
    return any(args[i] & 0xF == D3DTA_TEXTURE for i in used_args(op))


class Stage:
    """One running stage's states, with the unbound-texture rule already applied."""

    def __init__(self, s: int, row, memory, ss):
        self.index = s
        self.colour_op = int(row[D3DTSS_COLOROP])
        self.colour_args = tuple(int(row[i]) & _ARG_BITS for i in (
            D3DTSS_COLORARG0, D3DTSS_COLORARG1, D3DTSS_COLORARG2))
        self.alpha_op = int(row[D3DTSS_ALPHAOP])
        self.alpha_args = tuple(int(row[i]) & _ARG_BITS for i in (
            D3DTSS_ALPHAARG0, D3DTSS_ALPHAARG1, D3DTSS_ALPHAARG2))
        if self.alpha_op < D3DTOP_SELECTARG1 or self.alpha_op > _LAST_OP \
                or self.alpha_op in _COLOUR_ONLY:
            self.alpha_op = D3DTOP_DISABLE
        if memory is None:                     # contract §13 "Unbound textures"
            if reads_texture(self.colour_op, self.colour_args):
                self.colour_op, self.colour_args = D3DTOP_SELECTARG1, (0, D3DTA_CURRENT, 0)
            if self.alpha_op != D3DTOP_DISABLE and reads_texture(self.alpha_op, self.alpha_args):
                self.alpha_op, self.alpha_args = D3DTOP_SELECTARG1, (0, D3DTA_CURRENT, 0)
        self.to_temp = int(row[D3DTSS_RESULTARG]) == D3DTA_TEMP
        self.constant = _d3dcolor(row[D3DTSS_CONSTANT])
        self.memory = memory
        self.image = None                      # the decoded texels, when the stage reads them
        self.states = read_states(ss) if memory is not None else None
        flags = int(row[D3DTSS_TEXTURETRANSFORMFLAGS])
        count = flags & 0xFF
        self.divide_by = count - 1 if flags & D3DTTFF_PROJECTED and 2 <= count <= 4 else None
        self.bump = self.colour_op in _BUMP_OPS and memory is not None
        self.luminance = self.bump and self.colour_op == D3DTOP_BUMPENVMAPLUMINANCE
        self.matrix = tuple(_float_state(row[i]) for i in (D3DTSS_BUMPENVMAT00, D3DTSS_BUMPENVMAT01,
                                                           D3DTSS_BUMPENVMAT10, D3DTSS_BUMPENVMAT11))
        self.lscale = _float_state(row[D3DTSS_BUMPENVLSCALE])
        self.loffset = _float_state(row[D3DTSS_BUMPENVLOFFSET])
        self.premodulated = (False, False)     # PREMODULATE colour / alpha op on stage s − 1

    def needs_texel(self) -> bool:
        """Whether the stage reads its texel T (ops, PREMODULATE before it, bump map)."""
        if self.memory is None:
            return False
        return (self.premodulated[0] or self.premodulated[1]
                or reads_texture(self.colour_op, self.colour_args)
                or (self.alpha_op != D3DTOP_DISABLE and reads_texture(self.alpha_op, self.alpha_args)))

    def passes_current(self) -> bool:
        """True for a stage that leaves CURRENT as it is (contract §13: skipped): colour
        SELECTARG1 of plain CURRENT, alpha the same or DISABLE, result CURRENT, no texel."""
        plain = (D3DTOP_SELECTARG1, D3DTA_CURRENT)
        return ((self.colour_op, self.colour_args[1]) == plain and not self.to_temp
                and (self.alpha_op == D3DTOP_DISABLE or (self.alpha_op, self.alpha_args[1]) == plain)
                and not self.needs_texel())


def texture_stages(snapshot, layout: VaryingLayout):
    """The draw's `TextureStages`, or None when no stage changes CURRENT: stage 0's COLOROP
    ends the cascade, or every running stage just selects CURRENT (contract §13)."""
    palette = getattr(snapshot, "palette", None)
    stages = []
    for s in range(_STAGES):
        row = snapshot.tss[s]
        op = int(row[D3DTSS_COLOROP])
        if op <= D3DTOP_DISABLE or op > _LAST_OP:
            break
        stages.append(Stage(s, row, snapshot.textures.get(s), snapshot.ss[s]))
    for before, st in zip(stages, stages[1:]):
        st.premodulated = (before.colour_op == D3DTOP_PREMODULATE,
                           before.alpha_op == D3DTOP_PREMODULATE)
    stages = [st for st in stages if not st.passes_current()]
    if not stages:
        return None
    for st in stages:
        if st.needs_texel():
            st.image = TEXELS.for_sampler(st.memory, snapshot.ss[st.index], palette)
    return TextureStages(stages, layout, _d3dcolor(snapshot.rs[D3DRS_TEXTUREFACTOR]))


class TextureStages:
    """The running stages of one draw (contract §13)."""

    def __init__(self, stages: list, layout: VaryingLayout, tfactor: tuple):
        self.stages = stages
        self.tfactor = tfactor
        self.diffuse = layout.offset(COLOR, 0)
        self.specular = layout.offset(COLOR, 1)
        self.coords = {}
        for st in stages:
            if layout.has(TEXCOORD, st.index):
                sl = layout.slice(TEXCOORD, st.index)
                self.coords[st.index] = (sl.start, sl.stop - sl.start)

    # ---- coordinates -----------------------------------------------------------------

    def _coordinate(self, st: Stage, v, sprite=None) -> list:
        """The stage's coordinate at one pixel: (TEXCOORD, s) with missing components 0,
        divided by component COUNT − 1 under D3DTTFF_PROJECTED; or the pixel's point-sprite
        coordinate `sprite` (u, v), 0 as a third component (contract §6)."""
        dims = 2 if st.image.kind == "2d" else 3
        if sprite is not None:
            return [sprite[0], sprite[1], _ZERO][:dims]
        start, count = self.coords.get(st.index, (0, 0))
        c = [F32(v[start + j]) if j < count else _ZERO for j in range(4)]
        if st.divide_by is not None:
            q = c[st.divide_by]
            return [c[j] / q for j in range(dims)]
        return c[:dims]

    @staticmethod
    def _perturbed(coord: list, bump) -> list:
        """u' = u + (M00·du + M10·dv), v' = v + (M01·du + M11·dv) (contract §13)."""
        (m00, m01, m10, m11), du, dv = bump
        out = list(coord)
        out[0] = coord[0] + (m00 * du + m10 * dv)
        out[1] = coord[1] + (m01 * du + m11 * dv)
        return out

    # ---- the cascade -----------------------------------------------------------------

    def quad(self, values, mask, sprite=None) -> list:
        """CURRENT after the last stage for each covered pixel of the quad (None: helper);
        `sprite`: the quad pixels' point-sprite coordinates, which replace every stage's
        coordinate (contract §6), or None."""
        diffuse = [tuple(F32(v[self.diffuse + c]) for c in range(4)) for v in values]
        specular = [tuple(F32(v[self.specular + c]) for c in range(4)) for v in values]
        current = list(diffuse)
        temp = [(_ZERO,) * 4] * 4
        bump = None      # (stage index, per pixel (matrix, du, dv), per pixel k or None)
        for st in self.stages:
            after_bump = bump is not None and bump[0] == st.index - 1
            texel = [None] * 4
            if st.needs_texel():
                coords = [self._coordinate(st, v, None if sprite is None else sprite[i])
                          for i, v in enumerate(values)]
                if after_bump:
                    coords = [self._perturbed(c, b) for c, b in zip(coords, bump[1])]
                ddx = [b - a for a, b in zip(coords[0], coords[1])]
                ddy = [b - a for a, b in zip(coords[0], coords[2])]
                for i in range(4):
                    if mask[i] or st.bump:
                        t = sample(st.image, st.states, coords[i], ddx, ddy)
                        if after_bump and bump[2] is not None:
                            t = tuple(x * bump[2][i] for x in t)
                        texel[i] = t
            bump = None
            if st.bump:
                k = [sat(t[2] * st.lscale + st.loffset) for t in texel] if st.luminance else None
                bump = (st.index, [(st.matrix, t[0], t[1]) for t in texel], k)
            for i in range(4):
                if not mask[i]:
                    continue
                ctx = (diffuse[i], current[i], texel[i], self.tfactor, specular[i], temp[i],
                       st.constant)
                rgba = _stage_result(st, ctx, st.premodulated)
                if st.to_temp:
                    temp[i] = rgba
                else:
                    current[i] = rgba
        return [current[i] if mask[i] else None for i in range(4)]


# ---- one stage at one pixel -----------------------------------------------------------------

def _source(arg: int, ctx, premodulated: bool) -> tuple:
    """The RGBA an argument names, with COMPLEMENT then ALPHAREPLICATE (contract §13)."""
    diffuse, current, texel, tfactor, specular, temp, constant = ctx
    sel = arg & 0xF
    if sel == D3DTA_DIFFUSE:
        x = diffuse
    elif sel == D3DTA_CURRENT:
        x = current
        if premodulated and texel is not None:
            x = tuple(a * b for a, b in zip(current, texel))
    elif sel == D3DTA_TEXTURE:
        x = texel
    elif sel == D3DTA_TFACTOR:
        x = tfactor
    elif sel == D3DTA_SPECULAR:
        x = specular
    elif sel == D3DTA_TEMP:
        x = temp
    elif sel == D3DTA_CONSTANT:
        x = constant
    else:
        x = (_ZERO,) * 4
    if arg & D3DTA_COMPLEMENT:
        x = tuple(_ONE - c for c in x)
    if arg & D3DTA_ALPHAREPLICATE:
        x = (x[3],) * 4
    return x


def _arguments(op: int, args: tuple, ctx, premodulated: bool) -> list:
    """ARG0, ARG1, ARG2 of an op; the ones it does not read are (0, 0, 0, 0)."""
    used = used_args(op)
    return [_source(arg, ctx, premodulated) if i in used else (_ZERO,) * 4
            for i, arg in enumerate(args)]


def _stage_result(st: Stage, ctx, premod) -> tuple:
    """The stage's sat-ed RGBA result at one pixel."""
    current = ctx[1]
    op = st.colour_op
    a0, a1, a2 = _arguments(op, st.colour_args, ctx, premod[0])
    if op == D3DTOP_DOTPRODUCT3:
        t = [(a1[c] - _HALF) * (a2[c] - _HALF) for c in range(3)]
        d = sat(((t[0] + t[1]) + t[2]) * _FOUR)
        return (d, d, d, d)
    if op in _BUMP_OPS:
        rgb = current[:3]
    else:
        alpha = _blend_alpha(op, ctx)
        rgb = tuple(_op(op, a0[c], a1[c], a2[c], a1[3], alpha) for c in range(3))
    aop = st.alpha_op
    if aop == D3DTOP_DISABLE:
        a = current[3]
    else:
        b0, b1, b2 = (x[3] for x in _arguments(aop, st.alpha_args, ctx, premod[1]))
        if aop == D3DTOP_DOTPRODUCT3:
            a = ((b1 - _HALF) * (b2 - _HALF)) * _FOUR
        else:
            a = _op(aop, b0, b1, b2, b1, _blend_alpha(aop, ctx))
    return (sat(rgb[0]), sat(rgb[1]), sat(rgb[2]), sat(a))


def _blend_alpha(op: int, ctx):
    """α of the BLEND…ALPHA ops: the unmodified source's alpha."""
    diffuse, current, texel, tfactor = ctx[0], ctx[1], ctx[2], ctx[3]
    if op == D3DTOP_BLENDDIFFUSEALPHA:
        return diffuse[3]
    if op in (D3DTOP_BLENDTEXTUREALPHA, D3DTOP_BLENDTEXTUREALPHAPM):
        return texel[3]
    if op == D3DTOP_BLENDFACTORALPHA:
        return tfactor[3]
    if op == D3DTOP_BLENDCURRENTALPHA:
        return current[3]
    return None


def _op(op: int, a0, a1, a2, a1_alpha, alpha):
    """One channel of a D3DTEXTUREOP (contract §13's table, before `sat`)."""
    if op == D3DTOP_SELECTARG1:
        return a1
    if op == D3DTOP_SELECTARG2:
        return a2
    if op == D3DTOP_MODULATE:
        return a1 * a2
    if op == D3DTOP_MODULATE2X:
        return (a1 * a2) * _TWO
    if op == D3DTOP_MODULATE4X:
        return (a1 * a2) * _FOUR
    if op == D3DTOP_ADD:
        return a1 + a2
    if op == D3DTOP_ADDSIGNED:
        return (a1 + a2) - _HALF
    if op == D3DTOP_ADDSIGNED2X:
        return ((a1 + a2) - _HALF) * _TWO
    if op == D3DTOP_SUBTRACT:
        return a1 - a2
    if op == D3DTOP_ADDSMOOTH:
        return a1 + a2 * (_ONE - a1)
    if op in (D3DTOP_BLENDDIFFUSEALPHA, D3DTOP_BLENDTEXTUREALPHA, D3DTOP_BLENDFACTORALPHA,
              D3DTOP_BLENDCURRENTALPHA):
        return a1 * alpha + a2 * (_ONE - alpha)
    if op == D3DTOP_BLENDTEXTUREALPHAPM:
        return a1 + a2 * (_ONE - alpha)
    if op == D3DTOP_PREMODULATE:
        return a1
    if op == D3DTOP_MODULATEALPHA_ADDCOLOR:
        return a1 + a1_alpha * a2
    if op == D3DTOP_MODULATECOLOR_ADDALPHA:
        return a1 * a2 + a1_alpha
    if op == D3DTOP_MODULATEINVALPHA_ADDCOLOR:
        return (_ONE - a1_alpha) * a2 + a1
    if op == D3DTOP_MODULATEINVCOLOR_ADDALPHA:
        return (_ONE - a1) * a2 + a1_alpha
    if op == D3DTOP_MULTIPLYADD:
        return a0 + a1 * a2
    if op == D3DTOP_LERP:
        return a0 * a1 + (_ONE - a0) * a2
    raise AssertionError(f"D3DTOP {op} reached the op table")
