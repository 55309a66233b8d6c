"""The effect states: what a `Name[index] = value;` in a pass or a sampler_state sets.

Every state D3D9 effects define is one :class:`StateInfo`: its class (render state, texture
stage, sampler, transform, light, material, shader, ...), the D3D9 enumerant it sets, the
largest index fxc accepts, and the native type its value is converted to.  The table follows
the order of D3DX's binary fx_2_0 state table (the operation numbers of a compiled effect);
the text names are D3D9's enumerant names without their prefix, matched without regard to
case as fxc does (`ZEnable`, `zenable`).  Sources: the D3D9 "Effect States" reference and
Wine's d3dx9 effect reader (facts only); the index limits and messages were measured with
fxc_oracle (d3dx9_43): `Max index for effect state 'COLOROP' is 7`, `State 'ZENABLE' is not
indexed`.

Value names (`Linear`, `CCW`, `SrcAlpha`, `Red | Green`) are the enumerants of the state's D3D9
enum without their prefix (D3DTEXF_LINEAR -> LINEAR); `True`/`False` are 1/0 everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass

import pyd3d9

__all__ = ["StateInfo", "STATES", "lookup_state", "value_names"]

# state classes (the order of D3DX's enum STATE_CLASS)
LIGHTENABLE, FVF, LIGHT, MATERIAL, NPATCHMODE, PIXELSHADER, RENDERSTATE, SETSAMPLER, \
    SAMPLERSTATE, TEXTURE, TEXTURESTAGE, TRANSFORM, VERTEXSHADER, SHADERCONST = range(14)

# native value types of the states
DWORD, FLOAT, BOOL, COLORVALUE, VECTOR3, MATRIX, TEXTURE_T, SAMPLER_T, VS_T, PS_T, \
    FLOAT4, INT4, BOOLS = ("dword", "float", "bool", "colorvalue", "vector3", "matrix",
                           "texture", "sampler", "vertexshader", "pixelshader", "float4",
                           "int4", "bools")

_UNBOUNDED = 0xFFFFFFFF
_SAMPLERS = 260          # D3DVERTEXTEXTURESAMPLER3: the last sampler a state may name


@dataclass(frozen=True)
class StateInfo:
    """One effect state: `name` as fxc prints it (upper case), the D3D9 enumerant `op`,
    `max_index` (None: not indexed), `vtype` (the native value type) and `enum` (the value
    names' D3D9 prefixes, or ())."""
    operation: int
    name: str
    cls: int
    op: int
    max_index: int | None
    vtype: str
    enum: tuple = ()


_FLOAT_RS = {"FOGSTART", "FOGEND", "FOGDENSITY", "POINTSIZE", "POINTSIZE_MIN", "POINTSIZE_MAX",
             "POINTSCALE_A", "POINTSCALE_B", "POINTSCALE_C", "TWEENFACTOR", "SLOPESCALEDEPTHBIAS",
             "DEPTHBIAS", "MINTESSELLATIONLEVEL", "MAXTESSELLATIONLEVEL", "ADAPTIVETESS_X",
             "ADAPTIVETESS_Y", "ADAPTIVETESS_Z", "ADAPTIVETESS_W"}
_RS_ENUMS = {
    "ZENABLE": ("D3DZB_",), "FILLMODE": ("D3DFILL_",), "SHADEMODE": ("D3DSHADE_",),
    "SRCBLEND": ("D3DBLEND_",), "DESTBLEND": ("D3DBLEND_",), "SRCBLENDALPHA": ("D3DBLEND_",),
    "DESTBLENDALPHA": ("D3DBLEND_",), "CULLMODE": ("D3DCULL_",), "ZFUNC": ("D3DCMP_",),
    "ALPHAFUNC": ("D3DCMP_",), "STENCILFUNC": ("D3DCMP_",), "CCW_STENCILFUNC": ("D3DCMP_",),
    "STENCILFAIL": ("D3DSTENCILOP_",), "STENCILZFAIL": ("D3DSTENCILOP_",),
    "STENCILPASS": ("D3DSTENCILOP_",), "CCW_STENCILFAIL": ("D3DSTENCILOP_",),
    "CCW_STENCILZFAIL": ("D3DSTENCILOP_",), "CCW_STENCILPASS": ("D3DSTENCILOP_",),
    "FOGTABLEMODE": ("D3DFOG_",), "FOGVERTEXMODE": ("D3DFOG_",), "BLENDOP": ("D3DBLENDOP_",),
    "BLENDOPALPHA": ("D3DBLENDOP_",), "DIFFUSEMATERIALSOURCE": ("D3DMCS_",),
    "SPECULARMATERIALSOURCE": ("D3DMCS_",), "AMBIENTMATERIALSOURCE": ("D3DMCS_",),
    "EMISSIVEMATERIALSOURCE": ("D3DMCS_",), "VERTEXBLEND": ("D3DVBF_",),
    "PATCHEDGESTYLE": ("D3DPATCHEDGE_",), "POSITIONDEGREE": ("D3DDEGREE_",),
    "NORMALDEGREE": ("D3DDEGREE_",), "COLORWRITEENABLE": ("D3DCOLORWRITEENABLE_",),
    "COLORWRITEENABLE1": ("D3DCOLORWRITEENABLE_",), "COLORWRITEENABLE2": ("D3DCOLORWRITEENABLE_",),
    "COLORWRITEENABLE3": ("D3DCOLORWRITEENABLE_",),
}
_RENDER_STATES = [
    "ZENABLE", "FILLMODE", "SHADEMODE", "ZWRITEENABLE", "ALPHATESTENABLE", "LASTPIXEL",
    "SRCBLEND", "DESTBLEND", "CULLMODE", "ZFUNC", "ALPHAREF", "ALPHAFUNC", "DITHERENABLE",
    "ALPHABLENDENABLE", "FOGENABLE", "SPECULARENABLE", "FOGCOLOR", "FOGTABLEMODE", "FOGSTART",
    "FOGEND", "FOGDENSITY", "RANGEFOGENABLE", "STENCILENABLE", "STENCILFAIL", "STENCILZFAIL",
    "STENCILPASS", "STENCILFUNC", "STENCILREF", "STENCILMASK", "STENCILWRITEMASK",
    "TEXTUREFACTOR"] + [f"WRAP{i}" for i in range(16)] + [
    "CLIPPING", "LIGHTING", "AMBIENT", "FOGVERTEXMODE", "COLORVERTEX", "LOCALVIEWER",
    "NORMALIZENORMALS", "DIFFUSEMATERIALSOURCE", "SPECULARMATERIALSOURCE",
    "AMBIENTMATERIALSOURCE", "EMISSIVEMATERIALSOURCE", "VERTEXBLEND", "CLIPPLANEENABLE",
    "POINTSIZE", "POINTSIZE_MIN", "POINTSIZE_MAX", "POINTSPRITEENABLE", "POINTSCALEENABLE",
    "POINTSCALE_A", "POINTSCALE_B", "POINTSCALE_C", "MULTISAMPLEANTIALIAS", "MULTISAMPLEMASK",
    "PATCHEDGESTYLE", "DEBUGMONITORTOKEN", "INDEXEDVERTEXBLENDENABLE", "COLORWRITEENABLE",
    "TWEENFACTOR", "BLENDOP", "POSITIONDEGREE", "NORMALDEGREE", "SCISSORTESTENABLE",
    "SLOPESCALEDEPTHBIAS", "ANTIALIASEDLINEENABLE", "MINTESSELLATIONLEVEL",
    "MAXTESSELLATIONLEVEL", "ADAPTIVETESS_X", "ADAPTIVETESS_Y", "ADAPTIVETESS_Z",
    "ADAPTIVETESS_W", "ENABLEADAPTIVETESSELLATION", "TWOSIDEDSTENCILMODE", "CCW_STENCILFAIL",
    "CCW_STENCILZFAIL", "CCW_STENCILPASS", "CCW_STENCILFUNC", "COLORWRITEENABLE1",
    "COLORWRITEENABLE2", "COLORWRITEENABLE3", "BLENDFACTOR", "SRGBWRITEENABLE", "DEPTHBIAS",
    "SEPARATEALPHABLENDENABLE", "SRCBLENDALPHA", "DESTBLENDALPHA", "BLENDOPALPHA"]
_WRAP = ("D3DWRAP_", "D3DWRAPCOORD_")
_TSS = [("COLOROP", DWORD, ("D3DTOP_",)), ("COLORARG0", DWORD, ("D3DTA_",)),
        ("COLORARG1", DWORD, ("D3DTA_",)), ("COLORARG2", DWORD, ("D3DTA_",)),
        ("ALPHAOP", DWORD, ("D3DTOP_",)), ("ALPHAARG0", DWORD, ("D3DTA_",)),
        ("ALPHAARG1", DWORD, ("D3DTA_",)), ("ALPHAARG2", DWORD, ("D3DTA_",)),
        ("RESULTARG", DWORD, ("D3DTA_",)), ("BUMPENVMAT00", FLOAT, ()),
        ("BUMPENVMAT01", FLOAT, ()), ("BUMPENVMAT10", FLOAT, ()), ("BUMPENVMAT11", FLOAT, ()),
        ("TEXCOORDINDEX", DWORD, ("D3DTSS_TCI_",)), ("BUMPENVLSCALE", FLOAT, ()),
        ("BUMPENVLOFFSET", FLOAT, ()), ("TEXTURETRANSFORMFLAGS", DWORD, ("D3DTTFF_",)),
        ("CONSTANT", DWORD, ())]
_SAMP = [("ADDRESSU", DWORD, ("D3DTADDRESS_",)), ("ADDRESSV", DWORD, ("D3DTADDRESS_",)),
         ("ADDRESSW", DWORD, ("D3DTADDRESS_",)), ("BORDERCOLOR", DWORD, ()),
         ("MAGFILTER", DWORD, ("D3DTEXF_",)), ("MINFILTER", DWORD, ("D3DTEXF_",)),
         ("MIPFILTER", DWORD, ("D3DTEXF_",)), ("MIPMAPLODBIAS", FLOAT, ()),
         ("MAXMIPLEVEL", DWORD, ()), ("MAXANISOTROPY", DWORD, ()), ("SRGBTEXTURE", BOOL, ()),
         ("ELEMENTINDEX", DWORD, ()), ("DMAPOFFSET", DWORD, ())]
_LIGHT = [("LIGHTTYPE", "Type", DWORD, ("D3DLIGHT_",)), ("LIGHTDIFFUSE", "Diffuse", COLORVALUE, ()),
          ("LIGHTSPECULAR", "Specular", COLORVALUE, ()), ("LIGHTAMBIENT", "Ambient", COLORVALUE, ()),
          ("LIGHTPOSITION", "Position", VECTOR3, ()), ("LIGHTDIRECTION", "Direction", VECTOR3, ()),
          ("LIGHTRANGE", "Range", FLOAT, ()), ("LIGHTFALLOFF", "Falloff", FLOAT, ()),
          ("LIGHTATTENUATION0", "Attenuation0", FLOAT, ()),
          ("LIGHTATTENUATION1", "Attenuation1", FLOAT, ()),
          ("LIGHTATTENUATION2", "Attenuation2", FLOAT, ()), ("LIGHTTHETA", "Theta", FLOAT, ()),
          ("LIGHTPHI", "Phi", FLOAT, ())]
_MATERIAL = [("MATERIALDIFFUSE", "Diffuse", COLORVALUE), ("MATERIALAMBIENT", "Ambient", COLORVALUE),
             ("MATERIALSPECULAR", "Specular", COLORVALUE),
             ("MATERIALEMISSIVE", "Emissive", COLORVALUE), ("MATERIALPOWER", "Power", FLOAT)]
_BOOL_RS = {"ZWRITEENABLE", "ALPHATESTENABLE", "LASTPIXEL", "DITHERENABLE", "ALPHABLENDENABLE",
            "FOGENABLE", "SPECULARENABLE", "RANGEFOGENABLE", "STENCILENABLE", "CLIPPING",
            "LIGHTING", "COLORVERTEX", "LOCALVIEWER", "NORMALIZENORMALS", "POINTSPRITEENABLE",
            "POINTSCALEENABLE", "MULTISAMPLEANTIALIAS", "INDEXEDVERTEXBLENDENABLE",
            "SCISSORTESTENABLE", "ANTIALIASEDLINEENABLE", "ENABLEADAPTIVETESSELLATION",
            "TWOSIDEDSTENCILMODE", "SRGBWRITEENABLE", "SEPARATEALPHABLENDENABLE"}


def _table() -> list[StateInfo]:
    rows: list[tuple] = []
    for name in _RENDER_STATES:
        vtype = FLOAT if name in _FLOAT_RS else BOOL if name in _BOOL_RS else DWORD
        enum = _WRAP if name.startswith("WRAP") else _RS_ENUMS.get(name, ())
        rows.append((name, RENDERSTATE, getattr(pyd3d9, "D3DRS_" + name), None, vtype, enum))
    for name, vtype, enum in _TSS:
        rows.append((name, TEXTURESTAGE, getattr(pyd3d9, "D3DTSS_" + name), 7, vtype, enum))
    rows.append(("NPATCHMODE", NPATCHMODE, 0, None, FLOAT, ()))
    rows.append(("FVF", FVF, 0, None, DWORD, ()))
    rows += [("PROJECTIONTRANSFORM", TRANSFORM, pyd3d9.D3DTS_PROJECTION, None, MATRIX, ()),
             ("VIEWTRANSFORM", TRANSFORM, pyd3d9.D3DTS_VIEW, None, MATRIX, ()),
             ("WORLDTRANSFORM", TRANSFORM, pyd3d9.D3DTS_WORLDMATRIX(0), 255, MATRIX, ()),
             ("TEXTURETRANSFORM", TRANSFORM, pyd3d9.D3DTS_TEXTURE0, 7, MATRIX, ())]
    for name, field, vtype in _MATERIAL:
        rows.append((name, MATERIAL, field, None, vtype, ()))
    for name, field, vtype, enum in _LIGHT:
        rows.append((name, LIGHT, field, _UNBOUNDED, vtype, enum))
    rows.append(("LIGHTENABLE", LIGHTENABLE, 0, _UNBOUNDED, BOOL, ()))
    rows.append(("VERTEXSHADER", VERTEXSHADER, 0, None, VS_T, ()))
    rows.append(("PIXELSHADER", PIXELSHADER, 0, None, PS_T, ()))
    for stage in ("VERTEX", "PIXEL"):
        rows += [(f"{stage}SHADERCONSTANTF", SHADERCONST, (stage, "F", 1), _UNBOUNDED, FLOAT4, ()),
                 (f"{stage}SHADERCONSTANTB", SHADERCONST, (stage, "B", 1), _UNBOUNDED, BOOLS, ()),
                 (f"{stage}SHADERCONSTANTI", SHADERCONST, (stage, "I", 1), _UNBOUNDED, INT4, ()),
                 (f"{stage}SHADERCONSTANT", SHADERCONST, (stage, "F", 1), _UNBOUNDED, FLOAT4, ())]
        rows += [(f"{stage}SHADERCONSTANT{n}", SHADERCONST, (stage, "F", n), _UNBOUNDED, FLOAT4, ())
                 for n in range(1, 5)]
    rows.append(("TEXTURE", TEXTURE, 0, _SAMPLERS, TEXTURE_T, ()))
    for name, vtype, enum in _SAMP:
        rows.append((name, SAMPLERSTATE, getattr(pyd3d9, "D3DSAMP_" + name), _SAMPLERS, vtype,
                     enum))
    rows.append(("SAMPLER", SETSAMPLER, 0, _SAMPLERS, SAMPLER_T, ()))
    return [StateInfo(i, *row) for i, row in enumerate(rows)]


STATES: list[StateInfo] = _table()
_BY_NAME = {s.name: s for s in STATES}


def lookup_state(name: str) -> StateInfo | None:
    """The state named `name` (any case), or None when effects have no such state."""
    return _BY_NAME.get(name.upper())


def _enum_values(prefixes: tuple) -> dict[str, int]:
    out: dict[str, int] = {}
    for prefix in prefixes:
        for attr in dir(pyd3d9):
            if attr.startswith(prefix) and not attr.endswith("FORCE_DWORD"):
                value = getattr(pyd3d9, attr)
                if isinstance(value, int):
                    out[attr[len(prefix):]] = int(value)
    return out


_VALUE_CACHE: dict[tuple, dict[str, int]] = {}


def value_names(state: StateInfo) -> dict[str, int]:
    """The names a value of `state` may use (upper case) and their numbers; TRUE and FALSE
    always (a state's own enum wins, as D3DZB_TRUE does for ZEnable)."""
    if state.enum not in _VALUE_CACHE:
        names = {"TRUE": 1, "FALSE": 0}
        names.update(_enum_values(state.enum))
        _VALUE_CACHE[state.enum] = names
    return _VALUE_CACHE[state.enum]
