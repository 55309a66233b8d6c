"""The HAL state key: the part of a draw's state that decides *which code runs*.

Two draws with equal keys run the same specialised pipeline (built once, see `cache.py`);
values that only feed numbers into that code — matrices, viewport, ALPHAREF, STENCILREF and
masks, BLENDFACTOR, depth-bias amounts, point sizes — stay out of the key, so changing them
never rebuilds anything.  States a stage does not use are normalised away (e.g. the blend
factors when ALPHABLENDENABLE is off, the stencil ops when STENCILENABLE is off, the ZFUNC
when there is no depth test), so they cannot split the cache either.
"""

from __future__ import annotations

from typing import NamedTuple

from ..backend import DrawPacket
from ..formats import format_info

# Render-state ids used by the HAL pipeline (spec §8.1).
ZENABLE, FILLMODE, SHADEMODE, ZWRITEENABLE, ALPHATESTENABLE, LASTPIXEL = 7, 8, 9, 14, 15, 16
SRCBLEND, DESTBLEND, CULLMODE, ZFUNC, ALPHAREF, ALPHAFUNC = 19, 20, 22, 23, 24, 25
ALPHABLENDENABLE, SPECULARENABLE = 27, 29
STENCILENABLE, STENCILFAIL, STENCILZFAIL, STENCILPASS, STENCILFUNC = 52, 53, 54, 55, 56
STENCILREF, STENCILMASK, STENCILWRITEMASK = 57, 58, 59
CLIPPING, COLORWRITEENABLE, BLENDOP, SCISSORTESTENABLE = 136, 168, 171, 174
SLOPESCALEDEPTHBIAS, TWOSIDEDSTENCILMODE = 175, 185
CCW_STENCILFAIL, CCW_STENCILZFAIL, CCW_STENCILPASS, CCW_STENCILFUNC = 186, 187, 188, 189
BLENDFACTOR, SRGBWRITEENABLE, DEPTHBIAS = 193, 194, 195
SEPARATEALPHABLENDENABLE, SRCBLENDALPHA, DESTBLENDALPHA, BLENDOPALPHA = 206, 207, 208, 209

POINTS, LINES, TRIANGLES = "points", "lines", "triangles"


class PipelineKey(NamedTuple):
    """Everything that selects code.  None means "this stage is off"."""

    primitive: str            # POINTS, LINES or TRIANGLES (as listed, whatever the fill)
    fill: int                 # 1 point, 2 wireframe, 3 solid (triangles only, else 0)
    cull: int                 # 1 none, 2 cw, 3 ccw (triangles only, else 1)
    flat: bool
    transform: str            # "pretransformed", "clip" or "noclip"
    lastpixel: bool
    specular: bool
    depth_bias: bool
    alpha_func: int | None    # ALPHAFUNC when the alpha test is on
    depth: str | None         # "z" or "w" when a depth test runs
    zfunc: int
    zwrite: bool
    depth_format: int
    stencil: tuple | None     # (func, fail, zfail, pass, ccw tuple or None)
    blend: tuple | None       # (src, dest, op, src_a, dest_a, op_a)
    srgb: bool
    colour_write: int         # COLORWRITEENABLE & 0xF (0: no colour write at all)
    colour_format: int


def _primitive(packet: DrawPacket) -> str:
    """The class of primitive the packet lists (triangles stay triangles whatever the fill
    mode: `fill` tells the rasterizer how to draw them)."""
    if packet.primitive_type == 1:
        return POINTS
    if packet.primitive_type in (2, 3):
        return LINES
    return TRIANGLES


def make_key(packet: DrawPacket) -> PipelineKey:
    """The key of `packet`'s state (see the module docstring for what is left out)."""
    rs = packet.state.rs
    tri = packet.primitive_type >= 4
    fill = int(rs[FILLMODE]) if tri else 0
    if tri and fill not in (1, 2, 3):
        fill = 3
    prim = _primitive(packet)
    ds = packet.depth_stencil
    ds_info = format_info(ds.format) if ds is not None else None
    depth = None
    zenable = int(rs[ZENABLE])
    if ds_info is not None and ds_info.depth_bits and zenable in (1, 2):
        depth = "z" if zenable == 1 else "w"
    stencil = None
    if ds_info is not None and ds_info.stencil_bits and rs[STENCILENABLE]:
        ccw = None
        if rs[TWOSIDEDSTENCILMODE] and tri:
            ccw = (int(rs[CCW_STENCILFUNC]), int(rs[CCW_STENCILFAIL]),
                   int(rs[CCW_STENCILZFAIL]), int(rs[CCW_STENCILPASS]))
        stencil = (int(rs[STENCILFUNC]), int(rs[STENCILFAIL]), int(rs[STENCILZFAIL]),
                   int(rs[STENCILPASS]), ccw)
    blend = None
    if rs[ALPHABLENDENABLE]:
        src, dst, op = int(rs[SRCBLEND]), int(rs[DESTBLEND]), int(rs[BLENDOP])
        if rs[SEPARATEALPHABLENDENABLE]:
            blend = (src, dst, op, int(rs[SRCBLENDALPHA]), int(rs[DESTBLENDALPHA]), int(rs[BLENDOPALPHA]))
        else:
            blend = (src, dst, op, src, dst, op)
    rt = packet.render_targets[0]
    bias = tri and fill != 1 and (packet.state.rsf(DEPTHBIAS) != 0.0
                                  or packet.state.rsf(SLOPESCALEDEPTHBIAS) != 0.0)
    if packet.pretransformed:
        transform = "pretransformed"
    else:
        transform = "clip" if rs[CLIPPING] else "noclip"
    return PipelineKey(
        primitive=prim, fill=fill, cull=int(rs[CULLMODE]) if tri else 1,
        flat=int(rs[SHADEMODE]) == 1, transform=transform,
        lastpixel=bool(rs[LASTPIXEL]), specular=bool(rs[SPECULARENABLE]),
        depth_bias=bool(bias and depth is not None),
        alpha_func=int(rs[ALPHAFUNC]) if rs[ALPHATESTENABLE] else None,
        depth=depth, zfunc=int(rs[ZFUNC]) if depth else 8,
        zwrite=bool(rs[ZWRITEENABLE]) and depth is not None,
        depth_format=ds.format if ds is not None else 0,
        stencil=stencil, blend=blend if rt is not None else None,
        srgb=bool(rs[SRGBWRITEENABLE]) and rt is not None,
        colour_write=(int(rs[COLORWRITEENABLE]) & 0xF) if rt is not None else 0,
        colour_format=rt.format if rt is not None else 0)
