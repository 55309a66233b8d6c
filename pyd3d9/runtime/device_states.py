"""Device state calls: render, texture-stage and sampler states, transforms, viewport,
scissor rect, clip planes, lights, material, clip status and N-patch mode.

Every Set* validates its arguments, then goes through `_set(kind, key, value)`
(`state_routing`): while a state block is being recorded (BeginStateBlock) the value goes
only into the block, never to the device (spec §1, Wine); otherwise the kind's writer here
(`_w_rs`, `_w_xform`, …) stores it in `self._state`. Get* always reads the device. The
readers and writers are listed in `state_routing.STATE_KINDS`, the vocabulary of
`stateblock9`.

DWORD states (DESIGN §3): an int is stored as its 32-bit pattern (negative ints wrap, as a C
cast to DWORD does); a Python float is accepted for the float states and stored as its
IEEE bits (F2DW); every state, BOOL states included, reads back exactly the DWORD that was
set (D3D9 stores them verbatim; only their use interprets them, a BOOL as "nonzero"). Unknown render-state and stage/sampler-state ids are ignored and read back as 0
(spec §8.1). A stage number ≥ 8 or a sampler outside 0-15 / 256-260 is INVALIDCALL (the
message names the valid range), as are transform ids that D3DTRANSFORMSTATETYPE lacks.

A D3DCREATE_PUREDEVICE device refuses GetRenderState, GetTextureStageState, GetSamplerState
and Set/GetClipStatus (INVALIDCALL), as the D3D9 documentation says; the other Get* calls
still answer (the documentation is silent on them).

Owns `_recording` and `_clip_status`. Depends on (other mixins of IDirect3DDevice9): `_set`
(state_routing); `_state` (device_targets); `_caps`, `_behavior_flags` (device9).
"""

from __future__ import annotations

import math

import numpy as np

from ..com import ComMeta
from ..constants import F2DW
from ..errors import D3D_OK, InvalidCallError
from ..state import STAGE_COUNT, VALID_RENDER_STATES, sampler_slot
from ..structs import (D3DCLIPSTATUS9, D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DMATRIX,
                       D3DVECTOR, D3DVIEWPORT9, as_color_value, as_index, as_long, as_matrix,
                       as_vector)

__all__ = ["DeviceStatesMixin", "FLOAT_RENDER_STATES", "dword_arg",
           "bool_arg", "TRANSFORM_IDS", "CONST_KINDS"]

FLOAT_RENDER_STATES = frozenset((36, 37, 38, 154, 155, 158, 159, 160, 166, 170, 175, 178, 179,
                                 180, 181, 182, 183, 195))
FLOAT_STAGE_STATES = frozenset((7, 8, 9, 10, 22, 23))
VALID_STAGE_STATES = frozenset((1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 22, 23, 24, 26, 27, 28, 32))
FLOAT_SAMPLER_STATES = frozenset((8,))
VALID_SAMPLER_STATES = frozenset(range(1, 14))
#: D3DTRANSFORMSTATETYPE ids: VIEW, PROJECTION, TEXTURE0-7, WORLDMATRIX(0-255).
TRANSFORM_IDS = frozenset([2, 3] + list(range(16, 24)) + list(range(256, 512)))

#: State-block kinds of the shader constant registers (vs/ps × float/int/bool).
CONST_KINDS = frozenset(("vsf", "vsi", "vsb", "psf", "psi", "psb"))
_LIGHT_TYPES = {1: "D3DLIGHT_POINT", 2: "D3DLIGHT_SPOT", 3: "D3DLIGHT_DIRECTIONAL"}
_MAX_RANGE = math.sqrt(3.4028234663852886e38)


def dword_arg(where: str, name: str, value) -> int:
    """An integer argument as a DWORD (bool → 0/1, negative ints wrap as a C cast does)."""
    if type(value) is int and 0 <= value <= 0xFFFFFFFF:       # the common case, checked first
        return value
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (int, np.integer)):
        v = int(value)
        if not -(1 << 31) <= v < (1 << 32):
            raise InvalidCallError(f"{where}: {name} = {v} does not fit in a DWORD")
        return v & 0xFFFFFFFF
    raise InvalidCallError(f"{where}: {name} must be an integer (a DWORD), got {value!r}")


def bool_arg(where: str, name: str, value) -> bool:
    """A BOOL argument: any integer (nonzero is TRUE, as C's BOOL is an int) or None (FALSE).
    Anything else is INVALIDCALL, so that an array never reaches Python's ambiguous truth test."""
    if value is None:
        return False
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    index = as_index(value)
    if index is None:
        raise InvalidCallError(f"{where}: {name} must be a BOOL (an integer), got {value!r}")
    return index != 0


def _state_value(where: str, value, is_float: bool) -> int:
    """The DWORD a state stores: exactly the value given (BOOL states too: TRUE is any
    nonzero DWORD, and SetRenderState(D3DRS_ZWRITEENABLE, 100) reads back 100, as in D3D9);
    only the pipeline stage that uses a state interprets it."""
    if isinstance(value, (float, np.floating)):
        if not is_float:
            raise InvalidCallError(f"{where}: Value {value!r} is a float but this state is a DWORD "
                                   f"(only float states accept Python floats)")
        return F2DW(float(value))
    return dword_arg(where, "Value", value)


def _float(where: str, name: str, value) -> float:
    try:
        return float(np.float32(value))
    except (TypeError, ValueError):
        raise InvalidCallError(f"{where}: {name} must be a number, got {value!r}") from None


_LIGHT_FLOATS = ("Range", "Falloff", "Attenuation0", "Attenuation1", "Attenuation2", "Theta", "Phi")


def _copy_light(light: D3DLIGHT9, where: str = "SetLight") -> D3DLIGHT9:
    """A private copy with every field coerced (colours, vectors, float32 scalars)."""
    scalars = {name: _float(where, f"pLight.{name}", getattr(light, name)) for name in _LIGHT_FLOATS}
    return D3DLIGHT9(Type=dword_arg(where, "pLight.Type", light.Type),
                     Diffuse=as_color_value(light.Diffuse, f"{where}: pLight.Diffuse"),
                     Specular=as_color_value(light.Specular, f"{where}: pLight.Specular"),
                     Ambient=as_color_value(light.Ambient, f"{where}: pLight.Ambient"),
                     Position=as_vector(light.Position, f"{where}: pLight.Position"),
                     Direction=as_vector(light.Direction, f"{where}: pLight.Direction"), **scalars)


def _copy_material(m: D3DMATERIAL9, where: str = "SetMaterial") -> D3DMATERIAL9:
    return D3DMATERIAL9(Diffuse=as_color_value(m.Diffuse, f"{where}: pMaterial.Diffuse"),
                        Ambient=as_color_value(m.Ambient, f"{where}: pMaterial.Ambient"),
                        Specular=as_color_value(m.Specular, f"{where}: pMaterial.Specular"),
                        Emissive=as_color_value(m.Emissive, f"{where}: pMaterial.Emissive"),
                        Power=_float(where, "pMaterial.Power", m.Power))


def default_light() -> D3DLIGHT9:
    """What LightEnable creates for an index never set (spec §5)."""
    return D3DLIGHT9(Type=3, Diffuse=D3DCOLORVALUE(1.0, 1.0, 1.0, 0.0),
                     Direction=D3DVECTOR(0.0, 0.0, 1.0))


class DeviceStatesMixin(metaclass=ComMeta):
    """Fixed-function state of IDirect3DDevice9 (see the module docstring)."""

    def _init_misc_state(self) -> None:
        self._clip_status = D3DCLIPSTATUS9()
        self._recording = None

    def _not_pure(self, where: str) -> None:
        """A D3DCREATE_PUREDEVICE device does not return state-block state through
        GetRenderState / GetTextureStageState / GetSamplerState, nor support Set/GetClipStatus
        (D3D9 documentation: "Pure Devices", and those methods' remarks)."""
        if self._behavior_flags & 0x10:
            raise InvalidCallError(f"{where}: not available on a device created with "
                                   f"D3DCREATE_PUREDEVICE (a pure device returns no state)")

    # -- render states ---------------------------------------------------------------------
    def SetRenderState(self, State, Value):
        """Set a render state.

        HRESULT SetRenderState(D3DRENDERSTATETYPE State, DWORD Value);

        Python: Value is a DWORD; for a float state a Python float is also accepted and stored as
        its IEEE bits (F2DW). Returns D3D_OK.
        """
        state = dword_arg("SetRenderState", "State", State)
        if state not in VALID_RENDER_STATES:
            return D3D_OK
        value = _state_value(f"SetRenderState({state})", Value, state in FLOAT_RENDER_STATES)
        self._set("rs", state, value)
        return D3D_OK

    def GetRenderState(self, State):
        """Get a render state.

        HRESULT GetRenderState(D3DRENDERSTATETYPE State, DWORD* pValue);

        Python: the out-parameter pValue is the return value: the DWORD as set (a float state's
        IEEE bits, use DW2F; a BOOL state 1 or 0).
        """
        self._not_pure("GetRenderState")
        state = dword_arg("GetRenderState", "State", State)
        if state not in VALID_RENDER_STATES:
            return 0
        return int(self._state.rs[state])

    def _w_rs(self, state, value):
        self._state.rs[state] = value

    def _r_rs(self, state):
        return int(self._state.rs[state])

    # -- texture stage states ------------------------------------------------------------------
    def _stage(self, where: str, Stage) -> int:
        stage = dword_arg(where, "Stage", Stage)
        if stage >= STAGE_COUNT:
            raise InvalidCallError(f"{where}: Stage {stage} is not a texture stage (0-{STAGE_COUNT - 1}; "
                                   f"MaxTextureBlendStages is {self._caps.MaxTextureBlendStages})")
        return stage

    def SetTextureStageState(self, Stage, Type, Value):
        """Set a fixed-function texture-stage state.

        HRESULT SetTextureStageState(DWORD Stage, D3DTEXTURESTAGESTATETYPE Type, DWORD Value);

        Python: Value is a DWORD; float states also accept a Python float (stored as F2DW). Returns
        D3D_OK.
        """
        where = "SetTextureStageState"
        stage = self._stage(where, Stage)
        tss = dword_arg(where, "Type", Type)
        if tss not in VALID_STAGE_STATES:
            return D3D_OK
        value = _state_value(f"{where}({stage}, {tss})", Value, tss in FLOAT_STAGE_STATES)
        self._set("tss", (stage, tss), value)
        return D3D_OK

    def GetTextureStageState(self, Stage, Type):
        """Get a texture-stage state.

        HRESULT GetTextureStageState(DWORD Stage, D3DTEXTURESTAGESTATETYPE Type, DWORD* pValue);

        Python: the out-parameter pValue is the return value (the DWORD as set).
        """
        self._not_pure("GetTextureStageState")
        stage = self._stage("GetTextureStageState", Stage)
        tss = dword_arg("GetTextureStageState", "Type", Type)
        if tss not in VALID_STAGE_STATES:
            return 0
        return int(self._state.tss[stage, tss])

    def _w_tss(self, key, value):
        self._state.tss[key] = value

    def _r_tss(self, key):
        return int(self._state.tss[key])

    # -- sampler states ----------------------------------------------------------------------
    def _sampler(self, where: str, Sampler) -> int:
        sampler = dword_arg(where, "Sampler", Sampler)
        if sampler_slot(sampler) is None:
            raise InvalidCallError(f"{where}: Sampler {sampler} is not a sampler (0-15, "
                                   f"D3DDMAPSAMPLER 256, D3DVERTEXTEXTURESAMPLER0-3 257-260)")
        return sampler

    def SetSamplerState(self, Sampler, Type, Value):
        """Set a sampler state.

        HRESULT SetSamplerState(DWORD Sampler, D3DSAMPLERSTATETYPE Type, DWORD Value);

        Python: Value is a DWORD; D3DSAMP_MIPMAPLODBIAS also accepts a Python float (stored as
        F2DW). Returns D3D_OK.
        """
        where = "SetSamplerState"
        sampler = self._sampler(where, Sampler)
        ss = dword_arg(where, "Type", Type)
        if ss not in VALID_SAMPLER_STATES:
            return D3D_OK
        value = _state_value(f"{where}({sampler}, {ss})", Value, ss in FLOAT_SAMPLER_STATES)
        self._set("ss", (sampler, ss), value)
        return D3D_OK

    def GetSamplerState(self, Sampler, Type):
        """Get a sampler state.

        HRESULT GetSamplerState(DWORD Sampler, D3DSAMPLERSTATETYPE Type, DWORD* pValue);

        Python: the out-parameter pValue is the return value (the DWORD as set).
        """
        self._not_pure("GetSamplerState")
        sampler = self._sampler("GetSamplerState", Sampler)
        ss = dword_arg("GetSamplerState", "Type", Type)
        if ss not in VALID_SAMPLER_STATES:
            return 0
        return int(self._state.ss[sampler_slot(sampler), ss])

    def _w_ss(self, key, value):
        self._state.ss[sampler_slot(key[0]), key[1]] = value

    def _r_ss(self, key):
        return int(self._state.ss[sampler_slot(key[0]), key[1]])

    # -- transforms ----------------------------------------------------------------------------
    def _transform_id(self, where: str, State) -> int:
        state = State if type(State) is int else dword_arg(where, "State", State)
        if state not in TRANSFORM_IDS:
            raise InvalidCallError(f"{where}: State {state} is not a D3DTRANSFORMSTATETYPE (VIEW 2, "
                                   f"PROJECTION 3, TEXTURE0-7 16-23, WORLDMATRIX(0-255) 256-511)")
        return state

    def SetTransform(self, State, pMatrix):
        """Set a world, view, projection or texture matrix.

        HRESULT SetTransform(D3DTRANSFORMSTATETYPE State, CONST D3DMATRIX* pMatrix);

        Python: pMatrix is a D3DMATRIX, a D3DXMATRIX, a (4, 4) array or 16 numbers (copied, as
        float32). Returns D3D_OK.
        """
        state = self._transform_id("SetTransform", State)
        self._set("xform", state, as_matrix(pMatrix, "SetTransform: pMatrix"))
        return D3D_OK

    def GetTransform(self, State):
        """Get a transform matrix.

        HRESULT GetTransform(D3DTRANSFORMSTATETYPE State, D3DMATRIX* pMatrix);

        Python: the out-parameter pMatrix is the return value (a new D3DMATRIX).
        """
        state = self._transform_id("GetTransform", State)
        return D3DMATRIX.from_array(self._r_xform(state))

    def MultiplyTransform(self, State, pMatrix):
        """Multiply a transform by a matrix: state = state · pMatrix.

        HRESULT MultiplyTransform(D3DTRANSFORMSTATETYPE State, CONST D3DMATRIX* pMatrix);

        Python: pMatrix takes the forms SetTransform takes. Returns D3D_OK.

        state = state · pMatrix (spec §1), on the device's transform. It is never recorded:
        during BeginStateBlock/EndStateBlock it still changes the device at once and the
        block does not hold it (Windows and Wine, test_multiply_transform).
        """
        state = self._transform_id("MultiplyTransform", State)
        m = as_matrix(pMatrix, "MultiplyTransform: pMatrix")
        current = self._r_xform(state)
        product = (current.astype(np.float64) @ m.astype(np.float64)).astype(np.float32)
        self._write("xform", state, product)
        return D3D_OK

    def _w_xform(self, state, m):
        s = self._state
        if state == 2:
            s.view = m.copy()
        elif state == 3:
            s.projection = m.copy()
        elif state < 256:
            s.texture_transforms[state - 16] = m
        else:
            s.world[state - 256] = m

    def _r_xform(self, state):
        s = self._state
        if state == 2:
            return s.view.copy()
        if state == 3:
            return s.projection.copy()
        if state < 256:
            return s.texture_transforms[state - 16].copy()
        return s.world[state - 256].copy()

    # -- viewport and scissor ------------------------------------------------------------------
    def SetViewport(self, pViewport):
        """Set the viewport: the target rectangle and depth range of the draws.

        HRESULT SetViewport(CONST D3DVIEWPORT9* pViewport);

        Python: pViewport is a D3DVIEWPORT9 (copied). Returns D3D_OK.

        Rules of spec §12.8: a viewport larger than the target or offset past it is accepted
        (drawing is clipped to the target); MinZ and MaxZ must lie in [0, 1] (MaxZ > 1 →
        INVALIDCALL); MaxZ ≤ MinZ is accepted and behaves as MinZ + 0.001 when drawing.
        """
        where = "SetViewport"
        if not isinstance(pViewport, D3DVIEWPORT9):
            raise InvalidCallError(f"{where}: pViewport must be a D3DVIEWPORT9, got "
                                   f"{type(pViewport).__name__}")
        sides = []
        for n in ("X", "Y", "Width", "Height"):
            v = getattr(pViewport, n)
            if isinstance(v, (int, np.integer)) and v < 0:
                raise InvalidCallError(f"{where}: pViewport.{n} = {int(v)} is negative (a DWORD)")
            sides.append(dword_arg(where, f"pViewport.{n}", v))
        x, y, w, h = sides
        min_z = _float(where, "pViewport.MinZ", pViewport.MinZ)
        max_z = _float(where, "pViewport.MaxZ", pViewport.MaxZ)
        if not 0.0 <= min_z <= 1.0:
            raise InvalidCallError(f"{where}: pViewport.MinZ = {min_z} is outside [0, 1]")
        if not 0.0 <= max_z <= 1.0:
            raise InvalidCallError(f"{where}: pViewport.MaxZ = {max_z} is outside [0, 1]")
        self._set("viewport", 0, (x, y, w, h, min_z, max_z))
        return D3D_OK

    def GetViewport(self):
        """Get the viewport.

        HRESULT GetViewport(D3DVIEWPORT9* pViewport);

        Python: the out-parameter pViewport is the return value (a new D3DVIEWPORT9).
        """
        return D3DVIEWPORT9(*self._state.viewport)

    def _w_viewport(self, _key, value):
        self._state.viewport = tuple(value)

    def _r_viewport(self, _key):
        return self._state.viewport

    def SetScissorRect(self, pRect):
        """Set the scissor rectangle (used while D3DRS_SCISSORTESTENABLE is TRUE).

        HRESULT SetScissorRect(CONST RECT* pRect);

        Python: pRect is a RECT (copied). Returns D3D_OK.
        """
        where = "SetScissorRect"
        if pRect is None:
            raise InvalidCallError(f"{where}: pRect is NULL")
        try:
            rect = tuple(as_long(getattr(pRect, n)) for n in ("left", "top", "right", "bottom"))
        except AttributeError:
            raise InvalidCallError(f"{where}: pRect must be a RECT, got {pRect!r}") from None
        if None in rect:
            raise InvalidCallError(f"{where}: pRect's sides must be LONG integers, got {pRect!r}")
        self._set("scissor", 0, rect)
        return D3D_OK

    def GetScissorRect(self):
        """Get the scissor rectangle.

        HRESULT GetScissorRect(RECT* pRect);

        Python: the out-parameter pRect is the return value (a new RECT).
        """
        from ..structs import RECT
        return RECT(*self._state.scissor)

    def _w_scissor(self, _key, value):
        self._state.scissor = tuple(value)

    def _r_scissor(self, _key):
        return self._state.scissor

    # -- clip planes -----------------------------------------------------------------------------
    def _clip_index(self, where: str, Index) -> int:
        index = dword_arg(where, "Index", Index)
        if index >= self._caps.MaxUserClipPlanes:
            raise InvalidCallError(f"{where}: Index {index} is not below MaxUserClipPlanes "
                                   f"({self._caps.MaxUserClipPlanes})")
        return index

    def SetClipPlane(self, Index, pPlane):
        """Set user clip plane Index (enabled by D3DRS_CLIPPLANEENABLE).

        HRESULT SetClipPlane(DWORD Index, CONST float* pPlane);

        Python: pPlane is 4 numbers (a, b, c, d) or anything with a, b, c, d (a D3DXPLANE). Without
        a vertex shader the plane is in world space (see docs/pipeline-contract.md §3). Returns
        D3D_OK.
        """
        where = "SetClipPlane"
        index = self._clip_index(where, Index)
        if pPlane is None:
            raise InvalidCallError(f"{where}: pPlane is NULL")
        if all(hasattr(pPlane, n) for n in "abcd"):
            values = [pPlane.a, pPlane.b, pPlane.c, pPlane.d]
        else:
            values = pPlane
        try:
            plane = np.array(values, dtype=np.float32).reshape(-1)
        except (TypeError, ValueError):
            raise InvalidCallError(f"{where}: pPlane must be 4 floats (A, B, C, D)") from None
        if plane.shape != (4,):
            raise InvalidCallError(f"{where}: pPlane must be 4 floats (A, B, C, D), got {plane.size}")
        self._set("clip", index, plane)
        return D3D_OK

    def GetClipPlane(self, Index):
        """Get user clip plane Index.

        HRESULT GetClipPlane(DWORD Index, float* pPlane);

        Python: the out-array pPlane is the return value: a list of 4 floats.
        """
        index = self._clip_index("GetClipPlane", Index)
        return [float(v) for v in self._state.clip_planes[index]]

    def _w_clip(self, index, plane):
        self._state.clip_planes[index] = plane

    def _r_clip(self, index):
        return self._state.clip_planes[index].copy()

    # -- material ---------------------------------------------------------------------------------
    def SetMaterial(self, pMaterial):
        """Set the fixed-function material.

        HRESULT SetMaterial(CONST D3DMATERIAL9* pMaterial);

        Python: pMaterial is a D3DMATERIAL9 (copied). Returns D3D_OK.
        """
        if not isinstance(pMaterial, D3DMATERIAL9):
            raise InvalidCallError(f"SetMaterial: pMaterial must be a D3DMATERIAL9, got "
                                   f"{type(pMaterial).__name__}")
        self._set("material", 0, _copy_material(pMaterial))
        return D3D_OK

    def GetMaterial(self):
        """Get the fixed-function material.

        HRESULT GetMaterial(D3DMATERIAL9* pMaterial);

        Python: the out-parameter pMaterial is the return value (a copy).
        """
        m = self._state.material
        return _copy_material(m) if m is not None else D3DMATERIAL9()

    def _w_material(self, _key, value):
        self._state.material = _copy_material(value)

    def _r_material(self, _key):
        m = self._state.material
        return _copy_material(m) if m is not None else D3DMATERIAL9()

    # -- lights --------------------------------------------------------------------------------------
    def SetLight(self, Index, pLight):
        """Set the properties of light Index.

        HRESULT SetLight(DWORD Index, CONST D3DLIGHT9* pLight);

        Python: pLight is a D3DLIGHT9 (copied). Returns D3D_OK.

        Validation (spec §5): Type POINT/SPOT/DIRECTIONAL; point and spot lights need
        0 ≤ Range ≤ sqrt(FLT_MAX); spot lights need 0 ≤ Theta ≤ Phi ≤ π. The index space grows
        as needed.
        """
        where = "SetLight"
        index = dword_arg(where, "Index", Index)
        if not isinstance(pLight, D3DLIGHT9):
            raise InvalidCallError(f"{where}: pLight must be a D3DLIGHT9, got {type(pLight).__name__}")
        light = _copy_light(pLight)
        if light.Type not in _LIGHT_TYPES:
            raise InvalidCallError(f"{where}: pLight.Type {light.Type} is not D3DLIGHT_POINT (1), "
                                   f"SPOT (2) or DIRECTIONAL (3)")
        if light.Type != 3 and not 0.0 <= light.Range <= _MAX_RANGE:
            raise InvalidCallError(f"{where}: pLight.Range {light.Range} must lie in "
                                   f"[0, sqrt(FLT_MAX)] for a {_LIGHT_TYPES[light.Type]}")
        if light.Type == 2 and not 0.0 <= light.Theta <= light.Phi <= math.pi:
            raise InvalidCallError(f"{where}: a spot light needs 0 ≤ Theta ≤ Phi ≤ π, got Theta "
                                   f"{light.Theta}, Phi {light.Phi}")
        self._set("light", index, light)
        return D3D_OK

    def GetLight(self, Index):
        """Get the properties of light Index.

        HRESULT GetLight(DWORD Index, D3DLIGHT9* pLight);

        Python: the out-parameter pLight is the return value (a copy); INVALIDCALL for a light
        never set.
        """
        index = dword_arg("GetLight", "Index", Index)
        if index not in self._state.lights:
            raise InvalidCallError(f"GetLight: light {index} was never set")
        return _copy_light(self._state.lights[index])

    def LightEnable(self, Index, Enable):
        """Turn light Index on or off.

        HRESULT LightEnable(DWORD Index, BOOL Enable);

        Python: Enable is any integer or bool (nonzero is TRUE). Returns D3D_OK.

        Enabling an index never set creates the default light first (spec §5).
        """
        index = dword_arg("LightEnable", "Index", Index)
        self._set("light_enable", index, bool_arg("LightEnable", "Enable", Enable))
        return D3D_OK

    def GetLightEnable(self, Index):
        """Tell whether light Index is on.

        HRESULT GetLightEnable(DWORD Index, BOOL* pEnable);

        Python: the out-parameter pEnable is the return value.

        128 for enabled (as Windows returns), 0 for disabled; INVALIDCALL for an unset light.
        """
        index = dword_arg("GetLightEnable", "Index", Index)
        if index not in self._state.lights:
            raise InvalidCallError(f"GetLightEnable: light {index} was never set")
        return 128 if self._state.light_enable.get(index, False) else 0

    def _w_light(self, index, light):
        self._state.lights[index] = _copy_light(light)
        self._state.light_enable.setdefault(index, False)

    def _r_light(self, index):
        light = self._state.lights.get(index)
        return _copy_light(light) if light is not None else None

    def _w_light_enable(self, index, enable):
        if index not in self._state.lights:
            self._state.lights[index] = default_light()
        self._state.light_enable[index] = bool(enable)

    def _r_light_enable(self, index):
        if index not in self._state.lights:
            return None
        return self._state.light_enable.get(index, False)

    # -- clip status, N-patches --------------------------------------------------------------------
    def SetClipStatus(self, pClipStatus):
        """Set the clip status.

        HRESULT SetClipStatus(CONST D3DCLIPSTATUS9* pClipStatus);

        Python: pClipStatus is a D3DCLIPSTATUS9 (copied). Returns D3D_OK.
        """
        self._not_pure("SetClipStatus")
        if not isinstance(pClipStatus, D3DCLIPSTATUS9):
            raise InvalidCallError("SetClipStatus: pClipStatus must be a D3DCLIPSTATUS9")
        self._clip_status = D3DCLIPSTATUS9(ClipUnion=dword_arg("SetClipStatus", "ClipUnion",
                                                                pClipStatus.ClipUnion),
                                           ClipIntersection=dword_arg("SetClipStatus",
                                                                      "ClipIntersection",
                                                                      pClipStatus.ClipIntersection))
        return D3D_OK

    def GetClipStatus(self):
        """Get the clip status.

        HRESULT GetClipStatus(D3DCLIPSTATUS9* pClipStatus);

        Python: the out-parameter pClipStatus is the return value (a copy).
        """
        self._not_pure("GetClipStatus")
        return D3DCLIPSTATUS9(self._clip_status.ClipUnion, self._clip_status.ClipIntersection)

    def SetNPatchMode(self, nSegments):
        """Set the number of N-patch segments (0 turns N-patches off).

        HRESULT SetNPatchMode(float nSegments);

        Python: returns D3D_OK.
        """
        segments = _float("SetNPatchMode", "nSegments", nSegments)
        if segments < 0.0:
            raise InvalidCallError(f"SetNPatchMode: nSegments {segments} is negative")
        self._set("npatch", 0, segments)
        return D3D_OK

    def GetNPatchMode(self):
        """Get the number of N-patch segments.

        float GetNPatchMode();

        Python: as in C (a float).
        """
        return self._state.npatch_mode

    def _w_npatch(self, _key, value):
        self._state.npatch_mode = float(value)

    def _r_npatch(self, _key):
        return self._state.npatch_mode
