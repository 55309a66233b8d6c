"""A state's evaluated value in the form the device call takes (its native type).

Render, texture-stage and sampler states take DWORDs (a float state its IEEE bits); a
float3/float4 value given to a DWORD state is a colour and becomes a D3DCOLOR the way
D3DX's INT fixup builds one (each channel clamped to [0, 1], times 255, truncated; alpha
from .w, 0 for a float3).  Light and material colours are D3DCOLORVALUEs (a scalar is
replicated, missing components are 0), positions and directions D3DVECTORs, transforms
4x4 matrices; shader-constant states take whole registers (a value not filling its last
register is padded with zeros).  Texture, sampler and shader states take objects.
"""

from __future__ import annotations

import math

import numpy as np

from pyd3d9.structs import D3DCOLORVALUE, D3DVECTOR

from . import states as S
from .evaluate import Obj, Value
from .parameters import SAMPLER_TYPES, SHADER_TYPES, TEXTURE_TYPES

__all__ = ["StateValueError", "state_value", "color_dword"]


class StateValueError(Exception):
    """A value the state cannot take (the message is the effect compiler's)."""


def _channel(f: float) -> int:
    """clamp(f) * 255.0f truncated, with C's min/max macros (a NaN ends up as 1.0)."""
    f = 1.0 if math.isnan(f) else min(max(f, 0.0), 1.0)
    return int(np.float32(f) * np.float32(255.0))


def color_dword(comps) -> int:
    """D3DX's float-vector-to-int fixup: (x, y, z[, w]) -> 0xAARRGGBB."""
    r, g, b = (_channel(float(c)) for c in comps[:3])
    a = _channel(float(comps[3])) if len(comps) > 3 else 0
    return (a << 24) | (r << 16) | (g << 8) | b


def _numbers(v, info: S.StateInfo) -> Value:
    if not isinstance(v, Value):
        raise StateValueError("Error in type checking")
    return v


def _dword(v: Value) -> int:
    if len(v.comps) == 1:
        c = v.comps[0]
        if v.base == "float":
            return (int(c) if math.isfinite(c) else 0) & 0xFFFFFFFF
        return int(c) & 0xFFFFFFFF
    if v.kind == "vector" and len(v.comps) in (3, 4):
        return color_dword(v.floats())
    raise StateValueError("Error in type checking")


def _floats(v: Value, n: int) -> list[float]:
    comps = v.floats()
    if len(comps) == 1:
        return comps * n
    if len(comps) < n - 1:
        raise StateValueError("Error in type checking")
    return (comps + [0.0] * n)[:n]


def state_value(info: S.StateInfo, v):
    """`v` (a Value or Obj) as the native value of `info`; raises StateValueError."""
    t = info.vtype
    if t in (S.DWORD, S.BOOL):
        return _dword(_numbers(v, info))
    if t == S.FLOAT:
        v = _numbers(v, info)
        if len(v.comps) != 1:
            raise StateValueError(f"State '{info.name}' must be assigned a scalar")
        return v.floats()[0]
    if t == S.COLORVALUE:
        return D3DCOLORVALUE(*_floats(_numbers(v, info), 4))
    if t == S.VECTOR3:
        return D3DVECTOR(*_floats(_numbers(v, info), 3))
    if t == S.MATRIX:
        v = _numbers(v, info)
        if len(v.comps) != 16:
            raise StateValueError("Error in type checking")
        return np.array(v.floats(), np.float32).reshape(4, 4)
    if t in (S.FLOAT4, S.INT4, S.BOOLS):
        v = _numbers(v, info)
        if t == S.BOOLS:
            return [int(c != 0) for c in v.comps]
        width = 4 * math.ceil(len(v.comps) / 4)
        if t == S.INT4:
            return [int(c) for c in v.as_base("int").comps] + [0] * (width - len(v.comps))
        return v.floats() + [0.0] * (width - len(v.comps))
    if t == S.TEXTURE_T:
        if not isinstance(v, Obj) or v.value is not None and (
                v.param is None or v.param.type not in TEXTURE_TYPES):
            raise StateValueError(f"State '{info.name}' was not assigned a texture type")
        return v.value
    if t == S.SAMPLER_T and not isinstance(v, Obj):
        raise StateValueError(f"State '{info.name}' was not assigned a sampler type")
    if not isinstance(v, Obj):
        raise StateValueError("Error in type checking")
    if t == S.SAMPLER_T:
        if v.param is None or v.param.type not in SAMPLER_TYPES:
            raise StateValueError(f"State '{info.name}' was not assigned a sampler type")
        return v.value
    if v.value is not None and (v.param is None or v.param.type not in SHADER_TYPES):
        raise StateValueError("Error in type checking")
    return v.value
