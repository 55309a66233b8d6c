"""ID3DXEffect (with ID3DXBaseEffect): parameters, techniques, passes, and drawing with them.

The effect works on the device only through its public API (Set* calls, state blocks,
CreateVertexShader/CreatePixelShader), or through an ID3DXEffectStateManager when one is
set.  A D3DXHANDLE is either a handle object this effect returned (a parameter,
annotation, technique, pass, function or parameter block) or a name string, as D3DX takes
both: a parameter's full name (`"light.color"`, `"lights[2]"`) where a parameter is
expected, a technique's name where a technique is.

Begin saves what the technique's passes will change, unless D3DXFX_DONOTSAVESTATE: as
D3DX does, it records every state of every pass into a state block once (BeginStateBlock,
the states, EndStateBlock), captures the current values into it at each Begin and applies
it at End.  D3DXFX_DONOTSAVESHADERSTATE leaves the shaders and shader constants out of
that block, D3DXFX_DONOTSAVESAMPLERSTATE the sampler states (and the textures set through
samplers).  The recording goes to the device even when a state manager is set.

Lifetime: the effect holds a reference to its device, its pool and state manager, every
texture set into a parameter, the shaders it created and its saved state blocks; the last
Release gives them back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pyd3d9.com import IUnknown
from pyd3d9.errors import D3D_OK, D3DError, FailError, InvalidCallError

from d3dx.math import D3DXMATRIX, D3DXVECTOR4

from ..shader.constant_table import (D3DXGetShaderConstantTable, D3DXPC_OBJECT, D3DXPT_BOOL,
                                     D3DXPT_FLOAT, D3DXPT_INT, D3DXPT_STRING)
from . import access as X
from . import states as S
from .apply import PassApplier
from .build import EffectModel, PassModel, ShaderCode, TechniqueModel
from .parameters import (D3DX_PARAMETER_SHARED, SHADER_TYPES, TEXTURE_TYPES,
                         D3DXPT_PIXELSHADER, D3DXPT_VERTEXSHADER, Parameter)

__all__ = ["ID3DXEffect", "D3DXEFFECT_DESC", "D3DXTECHNIQUE_DESC", "D3DXPASS_DESC",
           "D3DXFUNCTION_DESC", "D3DXFX_DONOTSAVESTATE", "D3DXFX_DONOTSAVESHADERSTATE",
           "D3DXFX_DONOTSAVESAMPLERSTATE", "D3DXFX_NOT_CLONEABLE", "D3DXFX_LARGEADDRESSAWARE"]

D3DXFX_DONOTSAVESTATE = 1 << 0
D3DXFX_DONOTSAVESHADERSTATE = 1 << 1
D3DXFX_DONOTSAVESAMPLERSTATE = 1 << 2
D3DXFX_NOT_CLONEABLE = 1 << 11
D3DXFX_LARGEADDRESSAWARE = 1 << 17
_BEGIN_FLAGS = D3DXFX_DONOTSAVESTATE | D3DXFX_DONOTSAVESHADERSTATE | D3DXFX_DONOTSAVESAMPLERSTATE


@dataclass
class D3DXEFFECT_DESC:
    """What GetDesc tells of an effect."""
    Creator: str | None = None
    Parameters: int = 0
    Techniques: int = 0
    Functions: int = 0


@dataclass
class D3DXTECHNIQUE_DESC:
    Name: str | None = None
    Passes: int = 0
    Annotations: int = 0


@dataclass
class D3DXPASS_DESC:
    """A pass: its name, annotation count and the token streams of its shaders (or None)."""
    Name: str | None = None
    Annotations: int = 0
    pVertexShaderFunction: bytes | None = None
    pPixelShaderFunction: bytes | None = None


@dataclass
class D3DXFUNCTION_DESC:
    Name: str | None = None
    Annotations: int = 0


class _Function:
    """A function of the effect as a handle (GetFunction)."""

    def __init__(self, decl) -> None:
        self.name = decl.name


class _ParameterBlock:
    """The Set* calls recorded between BeginParameterBlock and EndParameterBlock."""

    def __init__(self) -> None:
        self.writes: list[tuple[Parameter, list]] = []


def _nth(items: list, index: int):
    """items[index], or None (D3DX's NULL) out of range."""
    return items[index] if 0 <= index < len(items) else None


def _named(items: list, name):
    """The first item called `name`, or None."""
    return next((x for x in items if x.name == name), None)


def _shader_skip(info: S.StateInfo) -> bool:
    return info.cls in (S.VERTEXSHADER, S.PIXELSHADER, S.SHADERCONST)


def _sampler_skip(info: S.StateInfo) -> bool:
    return info.cls in (S.SAMPLERSTATE, S.SETSAMPLER)


class ID3DXEffect(IUnknown):
    """An effect (D3DXCreateEffect): ID3DXBaseEffect's parameters plus drawing with passes."""

    _interfaces = ("IUnknown", "ID3DXBaseEffect", "ID3DXEffect")

    def __init__(self, device, model: EffectModel, pool, flags: int, rebuild) -> None:
        super().__init__()
        self._device = device
        self._pool = pool
        self._flags = flags
        self._rebuild = rebuild            # () -> a fresh EffectModel of the same source
        self._manager = None
        self._params: list[Parameter] = model.parameters
        self._techniques: list[TechniqueModel] = model.techniques
        self._functions = [_Function(f) for f in model.functions]
        self._handles: set[int] = set()
        self._blocks: list[_ParameterBlock] = []
        self._recording: _ParameterBlock | None = None
        self._saved: dict[tuple[int, int], object] = {}
        self._technique = self._techniques[0] if self._techniques else None
        self._active_pass: PassModel | None = None
        self._started = False
        self._begin_flags = 0
        self._shaders: list = []
        device.AddRef()
        if pool is not None:
            pool.AddRef()
        try:
            self._create_shaders(model)
        except BaseException:
            self._free()
            raise
        for p in self._params:
            if pool is not None:
                pool._share(p)
            self._register(p)
        for t in self._techniques:
            self._handles.add(id(t))
            for a in t.annotations:
                self._register(a)
            for ps in t.passes:
                self._handles.add(id(ps))
                for a in ps.annotations:
                    self._register(a)
        self._by_name = {p.name: p for p in self._params}
        self._applier = PassApplier(self._by_name, self._shader_inputs(model))

    def _shader_inputs(self, model: EffectModel) -> dict:
        """For each created shader with a constant table: the table and its constants paired
        with the effect's parameters of the same names."""
        inputs = {}
        for code in model.shaders:
            try:
                table = D3DXGetShaderConstantTable(code.code)
            except D3DError:
                continue                   # assembled code has no constant table
            pairs = []
            for k in range(table.GetDesc().Constants):
                constant = table.GetConstant(None, k)
                p = self._by_name.get(constant.name)
                if p is not None:
                    pairs.append((constant, p))
            inputs[id(code.created)] = (table, pairs)
        return inputs

    def _register(self, p: Parameter) -> None:
        self._handles.add(id(p))
        for m in p.members:
            self._register(m)
        for a in p.annotations:
            self._register(a)

    def _create_shaders(self, model: EffectModel) -> None:
        for code in model.shaders:
            create = self._device.CreateVertexShader if code.kind == "vs" else \
                self._device.CreatePixelShader
            code.created = create(code.code)
            self._shaders.append(code.created)
        for p in model.parameters:
            for leaf in p.leaves():
                if leaf.type in SHADER_TYPES:
                    slot = leaf.words()[0]
                    leaf.write(0, slot.created if isinstance(slot, ShaderCode) else slot)

    # ================================================================ lifetime
    def _free(self) -> None:
        for block in self._saved.values():
            block.Release()
        self._saved.clear()
        for block in list(self._blocks):
            self._drop_block(block)
        for p in self._params:
            last = self._pool._unshare(p) if (self._pool is not None and
                                             p.flags & D3DX_PARAMETER_SHARED) else True
            if last:
                for leaf in p.leaves():
                    obj = leaf.words()[0] if leaf.cls == D3DXPC_OBJECT else None
                    if obj is not None and leaf.type in TEXTURE_TYPES:
                        obj.Release()
                        leaf.write(0, None)
        for shader in self._shaders:
            shader.Release()
        self._shaders = []
        if self._manager is not None and hasattr(self._manager, "Release"):
            self._manager.Release()
        self._manager = None
        if self._pool is not None:
            self._pool.Release()
        self._device.Release()

    def _drop_block(self, block: _ParameterBlock) -> None:
        for p, writes in block.writes:
            for _, v in writes:
                if p.type in TEXTURE_TYPES and v is not None:
                    v.Release()
        self._blocks.remove(block)

    # ================================================================ handles
    def _param(self, h) -> Parameter | None:
        if isinstance(h, Parameter):
            return h if id(h) in self._handles else None
        if isinstance(h, str):
            return self._lookup(self._params, h)
        return None

    def _lookup(self, params: list[Parameter], name: str) -> Parameter | None:
        if not name:
            return None
        cut = min([i for i in (name.find("."), name.find("[")) if i >= 0], default=len(name))
        head, rest = name[:cut], name[cut:]
        p = next((q for q in params if q.name == head), None)
        while p is not None and rest:
            if rest.startswith("."):
                if p.elements or not p.members:
                    return None
                return self._lookup(p.members, rest[1:])
            end = rest.find("]")
            if end < 0 or not rest[1:end].isdigit():
                return None
            k = int(rest[1:end])
            if not p.elements or k >= p.elements:
                return None
            p, rest = p.members[k], rest[end + 1:]
        return p

    def _technique_of(self, h) -> TechniqueModel | None:
        if isinstance(h, TechniqueModel):
            return h if id(h) in self._handles else None
        if isinstance(h, str):
            return next((t for t in self._techniques if t.name == h), None)
        return None

    def _pass_of(self, h) -> PassModel | None:
        if isinstance(h, PassModel) and id(h) in self._handles:
            return h
        return None

    def _commit(self, p: Parameter, writes: list) -> None:
        """Write (slot, value) pairs into p, or record them into the open parameter block."""
        if self._recording is not None:
            for _, v in writes:
                if p.type in TEXTURE_TYPES and v is not None:
                    v.AddRef()
            self._recording.writes.append((p, writes))
            return
        for i, v in writes:
            if p.cls == D3DXPC_OBJECT and p.type in TEXTURE_TYPES:
                old = p.words()[i]
                if v is old:
                    continue
                if v is not None:
                    v.AddRef()
                if old is not None:
                    old.Release()
            p.write(i, v)
        p.changed()

    # ================================================================ ID3DXBaseEffect: descriptions
    def GetDesc(self):
        """Describe the effect.

        HRESULT GetDesc(D3DXEFFECT_DESC* pDesc);

        Python: returns the D3DXEFFECT_DESC (Creator is None for an effect compiled from
        text).
        """
        return D3DXEFFECT_DESC(None, len(self._params), len(self._techniques),
                               len(self._functions))

    def GetParameterDesc(self, hParameter):
        """Describe a parameter or annotation.

        HRESULT GetParameterDesc(D3DXHANDLE hParameter, D3DXPARAMETER_DESC* pDesc);

        Python: returns the D3DXPARAMETER_DESC; Bytes counts 4 for each object (a 32-bit
        pointer's size).
        """
        p = self._param(hParameter)
        if p is None:
            raise InvalidCallError(f"ID3DXEffect.GetParameterDesc: {hParameter!r} is not a "
                                   f"parameter of this effect")
        return p.desc()

    def GetTechniqueDesc(self, hTechnique):
        """Describe a technique.

        HRESULT GetTechniqueDesc(D3DXHANDLE hTechnique, D3DXTECHNIQUE_DESC* pDesc);

        Python: returns the D3DXTECHNIQUE_DESC.
        """
        t = self._technique_of(hTechnique)
        if t is None:
            raise InvalidCallError(f"ID3DXEffect.GetTechniqueDesc: {hTechnique!r} is not a "
                                   f"technique of this effect")
        return D3DXTECHNIQUE_DESC(t.name, len(t.passes), len(t.annotations))

    def GetPassDesc(self, hPass):
        """Describe a pass, with the token streams of its shaders.

        HRESULT GetPassDesc(D3DXHANDLE hPass, D3DXPASS_DESC* pDesc);

        Python: returns the D3DXPASS_DESC; the shader functions are bytes (None where the
        pass sets no shader or sets NULL).
        """
        ps = self._pass_of(hPass)
        if ps is None:
            raise InvalidCallError(f"ID3DXEffect.GetPassDesc: {hPass!r} is not a pass of this "
                                   f"effect")
        desc = D3DXPASS_DESC(ps.name, len(ps.annotations))
        for state in ps.states:
            if state.info.cls in (S.VERTEXSHADER, S.PIXELSHADER):
                shader = self._applier.value(state)
                code = shader.GetFunction() if shader is not None else None
                if state.info.cls == S.VERTEXSHADER:
                    desc.pVertexShaderFunction = code
                else:
                    desc.pPixelShaderFunction = code
        return desc

    def GetFunctionDesc(self, hFunction):
        """Describe a function of the effect.

        HRESULT GetFunctionDesc(D3DXHANDLE hFunction, D3DXFUNCTION_DESC* pDesc);

        Python: returns the D3DXFUNCTION_DESC.
        """
        f = hFunction if hFunction in self._functions else next(
            (g for g in self._functions if g.name == hFunction), None)
        if f is None:
            raise InvalidCallError(f"ID3DXEffect.GetFunctionDesc: {hFunction!r} is not a "
                                   f"function of this effect")
        return D3DXFUNCTION_DESC(f.name, 0)

    # ================================================================ handles out
    def GetParameter(self, hParameter, Index):
        """The Index-th top-level parameter (hParameter NULL) or struct member.

        D3DXHANDLE GetParameter(D3DXHANDLE hParameter, UINT Index);

        Python: a handle object, or None where D3DX returns NULL.
        """
        if hParameter is None:
            return self._params[Index] if 0 <= Index < len(self._params) else None
        p = self._param(hParameter)
        if p is None or p.elements or not 0 <= Index < len(p.members):
            return None
        return p.members[Index]

    def GetParameterByName(self, hParameter, pName):
        """A parameter by name: "name", "s.member", "a[2]", "a[2].member".

        D3DXHANDLE GetParameterByName(D3DXHANDLE hParameter, LPCSTR pName);

        Python: the name is looked up among the top-level parameters (hParameter NULL) or
        the members of hParameter; None where D3DX returns NULL.
        """
        if pName is None:
            return self._param(hParameter)
        if hParameter is None:
            return self._lookup(self._params, pName)
        p = self._param(hParameter)
        return None if p is None or p.elements else self._lookup(p.members, pName)

    def GetParameterBySemantic(self, hParameter, pSemantic):
        """A parameter by its semantic (compared without regard to case).

        D3DXHANDLE GetParameterBySemantic(D3DXHANDLE hParameter, LPCSTR pSemantic);

        Python: None where D3DX returns NULL.
        """
        if pSemantic is None:
            return None
        if hParameter is None:
            pool = self._params
        else:
            p = self._param(hParameter)
            if p is None or p.elements:
                return None
            pool = p.members
        return next((q for q in pool if q.semantic is not None and
                     q.semantic.upper() == pSemantic.upper()), None)

    def GetParameterElement(self, hParameter, ElementIndex):
        """An element of an array parameter.

        D3DXHANDLE GetParameterElement(D3DXHANDLE hParameter, UINT ElementIndex);

        Python: None where D3DX returns NULL (not an array, index out of range).
        """
        p = self._param(hParameter)
        if p is None or not p.elements or not 0 <= ElementIndex < p.elements:
            return None
        return p.members[ElementIndex]

    def GetTechnique(self, Index):
        """The Index-th technique.

        D3DXHANDLE GetTechnique(UINT Index);

        Python: None where D3DX returns NULL.
        """
        return _nth(self._techniques, Index)

    def GetTechniqueByName(self, pName):
        """A technique by name.

        D3DXHANDLE GetTechniqueByName(LPCSTR pName);

        Python: None where D3DX returns NULL.
        """
        return _named(self._techniques, pName)

    def GetPass(self, hTechnique, Index):
        """The Index-th pass of a technique.

        D3DXHANDLE GetPass(D3DXHANDLE hTechnique, UINT Index);

        Python: None where D3DX returns NULL.
        """
        t = self._technique_of(hTechnique)
        return _nth(t.passes, Index) if t is not None else None

    def GetPassByName(self, hTechnique, pName):
        """A pass of a technique by name.

        D3DXHANDLE GetPassByName(D3DXHANDLE hTechnique, LPCSTR pName);

        Python: None where D3DX returns NULL.
        """
        t = self._technique_of(hTechnique)
        return _named(t.passes, pName) if t is not None else None

    def GetFunction(self, Index):
        """The Index-th function of the effect.

        D3DXHANDLE GetFunction(UINT Index);

        Python: None where D3DX returns NULL.
        """
        return _nth(self._functions, Index)

    def GetFunctionByName(self, pName):
        """A function of the effect by name.

        D3DXHANDLE GetFunctionByName(LPCSTR pName);

        Python: None where D3DX returns NULL.
        """
        return _named(self._functions, pName)

    def _annotations_of(self, hObject) -> list | None:
        t = self._technique_of(hObject) if not isinstance(hObject, Parameter) else None
        if t is not None:
            return t.annotations
        ps = self._pass_of(hObject)
        if ps is not None:
            return ps.annotations
        p = self._param(hObject)
        if p is not None:
            return p.annotations
        return None

    def GetAnnotation(self, hObject, Index):
        """The Index-th annotation of a parameter, technique or pass.

        D3DXHANDLE GetAnnotation(D3DXHANDLE hObject, UINT Index);

        Python: None where D3DX returns NULL.
        """
        anns = self._annotations_of(hObject)
        return _nth(anns, Index) if anns is not None else None

    def GetAnnotationByName(self, hObject, pName):
        """An annotation of a parameter, technique or pass by name.

        D3DXHANDLE GetAnnotationByName(D3DXHANDLE hObject, LPCSTR pName);

        Python: None where D3DX returns NULL.
        """
        anns = self._annotations_of(hObject)
        return None if anns is None or pName is None else self._lookup(anns, pName)

    # ================================================================ values
    def SetValue(self, hParameter, pData, Bytes):
        """Set a parameter from raw data.

        HRESULT SetValue(D3DXHANDLE hParameter, LPCVOID pData, UINT Bytes);

        Python: pData is bytes-like for numbers (the parameter's DWORDs, little-endian) or
        the object(s) for a texture/string parameter; a sampler fails with E_FAIL.
        """
        p = self._param(hParameter)
        self._commit(p, X.set_value(p, pData, Bytes))
        return D3D_OK

    def GetValue(self, hParameter, Bytes):
        """Read a parameter's raw data.

        HRESULT GetValue(D3DXHANDLE hParameter, LPVOID pData, UINT Bytes);

        Python: returns the bytes (numbers) or the object(s), a texture AddRef'd as D3DX
        does; Bytes must cover the parameter.
        """
        return X.get_value(self._param(hParameter), Bytes)

    def SetRawValue(self, hParameter, pData, ByteOffset, Bytes):
        """Write raw bytes into a numeric parameter from ByteOffset.

        HRESULT SetRawValue(D3DXHANDLE hParameter, LPCVOID pData, UINT ByteOffset,
            UINT Bytes);

        Python: pData is bytes-like; the range must lie inside the parameter.
        """
        p = self._param(hParameter)
        raw = bytes(memoryview(pData).cast("B"))[:Bytes]
        if p is None or p.cls == D3DXPC_OBJECT or ByteOffset % 4 or len(raw) % 4 or \
                ByteOffset + len(raw) > p.bytes:
            raise InvalidCallError("ID3DXEffect.SetRawValue: the range is not inside a numeric "
                                   "parameter")
        words = np.frombuffer(raw, "<u4")
        self._commit(p, [(ByteOffset // 4 + i, int(w)) for i, w in enumerate(words)])
        return D3D_OK

    def SetBool(self, hParameter, b):
        """Set a one-component parameter from a BOOL.

        HRESULT SetBool(D3DXHANDLE hParameter, BOOL b);

        Python: b is a bool or int (written bit for bit into a BOOL parameter).
        """
        p = self._param(hParameter)
        self._commit(p, X.set_number(p, X.word_of(b, D3DXPT_INT), D3DXPT_BOOL, "SetBool"))
        return D3D_OK

    def GetBool(self, hParameter):
        """A one-component parameter as a BOOL.

        HRESULT GetBool(D3DXHANDLE hParameter, BOOL* pb);

        Python: returns 1 or 0.
        """
        return X.get_number(self._param(hParameter), D3DXPT_BOOL, "GetBool")

    def SetBoolArray(self, hParameter, pb, Count):
        """Set up to Count values from BOOLs.

        HRESULT SetBoolArray(D3DXHANDLE hParameter, CONST BOOL* pb, UINT Count);

        Python: pb is a sequence of bools/ints.
        """
        p = self._param(hParameter)
        words = [X.word_of(v, D3DXPT_INT) for v in list(pb)[:Count]]
        self._commit(p, X.set_numbers(p, words, D3DXPT_INT, "SetBoolArray"))
        return D3D_OK

    def GetBoolArray(self, hParameter, Count):
        """Read up to Count values as BOOLs.

        HRESULT GetBoolArray(D3DXHANDLE hParameter, BOOL* pB, UINT Count);

        Python: returns a list of min(Count, size) values 1/0.
        """
        return X.get_numbers(self._param(hParameter), Count, D3DXPT_BOOL, "GetBoolArray")

    def SetInt(self, hParameter, n):
        """Set a one-component parameter (or a float3/float4 as a colour) from an INT.

        HRESULT SetInt(D3DXHANDLE hParameter, INT n);

        Python: n is an int.
        """
        p = self._param(hParameter)
        writes = X.set_number(p, X.word_of(n, D3DXPT_INT), D3DXPT_INT, "SetInt")
        if len(writes) != 1 or writes[0][1] != p.words()[0] or self._recording is not None:
            self._commit(p, writes)
        return D3D_OK

    def GetInt(self, hParameter):
        """A one-component parameter (or a float3/float4 colour) as an INT.

        HRESULT GetInt(D3DXHANDLE hParameter, INT* pn);

        Python: returns the int.
        """
        return X.get_number(self._param(hParameter), D3DXPT_INT, "GetInt")

    def SetIntArray(self, hParameter, pn, Count):
        """Set up to Count values from INTs.

        HRESULT SetIntArray(D3DXHANDLE hParameter, CONST INT* pn, UINT Count);

        Python: pn is a sequence of ints.
        """
        p = self._param(hParameter)
        words = [X.word_of(v, D3DXPT_INT) for v in list(pn)[:Count]]
        self._commit(p, X.set_numbers(p, words, D3DXPT_INT, "SetIntArray"))
        return D3D_OK

    def GetIntArray(self, hParameter, Count):
        """Read up to Count values as INTs.

        HRESULT GetIntArray(D3DXHANDLE hParameter, INT* pn, UINT Count);

        Python: returns a list of min(Count, size) ints.
        """
        return X.get_numbers(self._param(hParameter), Count, D3DXPT_INT, "GetIntArray")

    def SetFloat(self, hParameter, f):
        """Set a one-component parameter from a FLOAT.

        HRESULT SetFloat(D3DXHANDLE hParameter, FLOAT f);

        Python: f is rounded to float32.
        """
        p = self._param(hParameter)
        writes = X.set_number(p, X.word_of(f, D3DXPT_FLOAT), D3DXPT_FLOAT, "SetFloat")
        if writes[0][1] != p.words()[0] or self._recording is not None:
            self._commit(p, writes)
        return D3D_OK

    def GetFloat(self, hParameter):
        """A one-component parameter as a FLOAT.

        HRESULT GetFloat(D3DXHANDLE hParameter, FLOAT* pf);

        Python: returns the float.
        """
        return X.get_number(self._param(hParameter), D3DXPT_FLOAT, "GetFloat")

    def SetFloatArray(self, hParameter, pf, Count):
        """Set up to Count values from FLOATs.

        HRESULT SetFloatArray(D3DXHANDLE hParameter, CONST FLOAT* pf, UINT Count);

        Python: pf is a sequence or array of numbers.
        """
        p = self._param(hParameter)
        words = [X.float_word(v) for v in np.asarray(pf, np.float32).reshape(-1)[:Count]]
        self._commit(p, X.set_numbers(p, words, D3DXPT_FLOAT, "SetFloatArray"))
        return D3D_OK

    def GetFloatArray(self, hParameter, Count):
        """Read up to Count values as FLOATs.

        HRESULT GetFloatArray(D3DXHANDLE hParameter, FLOAT* pf, UINT Count);

        Python: returns a list of min(Count, size) floats.
        """
        return X.get_numbers(self._param(hParameter), Count, D3DXPT_FLOAT, "GetFloatArray")

    def SetVector(self, hParameter, pVector):
        """Set a scalar or vector parameter from a D3DXVECTOR4.

        HRESULT SetVector(D3DXHANDLE hParameter, CONST D3DXVECTOR4* pVector);

        Python: pVector is a D3DXVECTOR4 or 4 numbers.
        """
        p = self._param(hParameter)
        self._commit(p, X.set_vector(p, pVector, "SetVector"))
        return D3D_OK

    def GetVector(self, hParameter):
        """A scalar or vector parameter as a D3DXVECTOR4.

        HRESULT GetVector(D3DXHANDLE hParameter, D3DXVECTOR4* pVector);

        Python: returns the D3DXVECTOR4 (components the parameter lacks are 0).
        """
        return D3DXVECTOR4(X.get_vector(self._param(hParameter), "GetVector"))

    def SetVectorArray(self, hParameter, pVector, Count):
        """Set the first Count elements of a vector array.

        HRESULT SetVectorArray(D3DXHANDLE hParameter, CONST D3DXVECTOR4* pVector,
            UINT Count);

        Python: pVector is a sequence of D3DXVECTOR4 (or 4·Count numbers).
        """
        p = self._param(hParameter)
        self._commit(p, X.set_vectors(p, pVector, Count, "SetVectorArray"))
        return D3D_OK

    def GetVectorArray(self, hParameter, Count):
        """The first Count elements of a vector array.

        HRESULT GetVectorArray(D3DXHANDLE hParameter, D3DXVECTOR4* pVector, UINT Count);

        Python: returns a list of D3DXVECTOR4.
        """
        return [D3DXVECTOR4(v) for v in X.get_vectors(self._param(hParameter), Count,
                                                      "GetVectorArray")]

    def _set_matrix(self, h, m, count, array, transpose, where):
        p = self._param(h)
        self._commit(p, X.set_matrices(p, X.as_matrices(m, count, where), array, transpose,
                                       where))
        return D3D_OK

    def _get_matrix(self, h, count, array, transpose, where):
        ms = [D3DXMATRIX(m) for m in X.get_matrices(self._param(h), count, array, transpose,
                                                    where)]
        return ms if array else ms[0]

    def SetMatrix(self, hParameter, pMatrix):
        """Set a matrix parameter (its rows × columns from the top-left of the matrix).

        HRESULT SetMatrix(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix);

        Python: pMatrix is a D3DXMATRIX, D3DMATRIX or 4x4/16 numbers.
        """
        return self._set_matrix(hParameter, pMatrix, 1, False, False, "SetMatrix")

    def GetMatrix(self, hParameter):
        """A matrix parameter as a D3DXMATRIX (zero outside its rows × columns).

        HRESULT GetMatrix(D3DXHANDLE hParameter, D3DXMATRIX* pMatrix);

        Python: returns the D3DXMATRIX.
        """
        return self._get_matrix(hParameter, 1, False, False, "GetMatrix")

    def SetMatrixArray(self, hParameter, pMatrix, Count):
        """Set the first Count elements of a matrix array.

        HRESULT SetMatrixArray(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix, UINT Count);

        Python: pMatrix is a sequence of matrices (or 16·Count numbers).
        """
        return self._set_matrix(hParameter, pMatrix, Count, True, False, "SetMatrixArray")

    def GetMatrixArray(self, hParameter, Count):
        """The first Count elements of a matrix array.

        HRESULT GetMatrixArray(D3DXHANDLE hParameter, D3DXMATRIX* pMatrix, UINT Count);

        Python: returns a list of D3DXMATRIX.
        """
        return self._get_matrix(hParameter, Count, True, False, "GetMatrixArray")

    def SetMatrixPointerArray(self, hParameter, ppMatrix, Count):
        """Set the first Count elements of a matrix array from pointers.

        HRESULT SetMatrixPointerArray(D3DXHANDLE hParameter, CONST D3DXMATRIX** ppMatrix,
            UINT Count);

        Python: ppMatrix is a sequence of matrices.
        """
        return self._set_matrix(hParameter, list(ppMatrix), Count, True, False,
                                "SetMatrixPointerArray")

    def GetMatrixPointerArray(self, hParameter, Count):
        """The first Count elements of a matrix array.

        HRESULT GetMatrixPointerArray(D3DXHANDLE hParameter, D3DXMATRIX** ppMatrix,
            UINT Count);

        Python: returns a list of D3DXMATRIX.
        """
        return self._get_matrix(hParameter, Count, True, False, "GetMatrixPointerArray")

    def SetMatrixTranspose(self, hParameter, pMatrix):
        """Set a matrix parameter from the transpose of a matrix.

        HRESULT SetMatrixTranspose(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix);

        Python: as SetMatrix.
        """
        return self._set_matrix(hParameter, pMatrix, 1, False, True, "SetMatrixTranspose")

    def GetMatrixTranspose(self, hParameter):
        """A matrix parameter transposed (a scalar or vector parameter is read as a row).

        HRESULT GetMatrixTranspose(D3DXHANDLE hParameter, D3DXMATRIX* pMatrix);

        Python: returns the D3DXMATRIX.
        """
        return self._get_matrix(hParameter, 1, False, True, "GetMatrixTranspose")

    def SetMatrixTransposeArray(self, hParameter, pMatrix, Count):
        """Set the first Count elements of a matrix array from transposes.

        HRESULT SetMatrixTransposeArray(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix,
            UINT Count);

        Python: as SetMatrixArray.
        """
        return self._set_matrix(hParameter, pMatrix, Count, True, True,
                                "SetMatrixTransposeArray")

    def GetMatrixTransposeArray(self, hParameter, Count):
        """The first Count elements of a matrix array, transposed.

        HRESULT GetMatrixTransposeArray(D3DXHANDLE hParameter, D3DXMATRIX* pMatrix,
            UINT Count);

        Python: returns a list of D3DXMATRIX.
        """
        return self._get_matrix(hParameter, Count, True, True, "GetMatrixTransposeArray")

    def SetMatrixTransposePointerArray(self, hParameter, ppMatrix, Count):
        """Set the first Count elements of a matrix array from transposes, by pointer.

        HRESULT SetMatrixTransposePointerArray(D3DXHANDLE hParameter,
            CONST D3DXMATRIX** ppMatrix, UINT Count);

        Python: ppMatrix is a sequence of matrices.
        """
        return self._set_matrix(hParameter, list(ppMatrix), Count, True, True,
                                "SetMatrixTransposePointerArray")

    def GetMatrixTransposePointerArray(self, hParameter, Count):
        """The first Count elements of a matrix array, transposed.

        HRESULT GetMatrixTransposePointerArray(D3DXHANDLE hParameter,
            D3DXMATRIX** ppMatrix, UINT Count);

        Python: returns a list of D3DXMATRIX.
        """
        return self._get_matrix(hParameter, Count, True, True, "GetMatrixTransposePointerArray")

    def SetString(self, hParameter, pString):
        """Set a string parameter.

        HRESULT SetString(D3DXHANDLE hParameter, LPCSTR pString);

        Python: pString is a str.
        """
        p = self._param(hParameter)
        X.check_string(p, "SetString")
        if not isinstance(pString, str):
            raise InvalidCallError("ID3DXEffect.SetString: pString must be a str")
        self._commit(p, [(0, pString)])
        return D3D_OK

    def GetString(self, hParameter):
        """A string parameter's value.

        HRESULT GetString(D3DXHANDLE hParameter, LPCSTR* ppString);

        Python: returns the str (None for a string never set).
        """
        p = self._param(hParameter)
        X.check_string(p, "GetString")
        return p.words()[0]

    def SetTexture(self, hParameter, pTexture):
        """Set a texture parameter (the effect holds a reference to the texture).

        HRESULT SetTexture(D3DXHANDLE hParameter, LPDIRECT3DBASETEXTURE9 pTexture);

        Python: pTexture is a texture or None.
        """
        p = self._param(hParameter)
        X.check_texture(p, "SetTexture")
        self._commit(p, [(0, pTexture)])
        return D3D_OK

    def GetTexture(self, hParameter):
        """A texture parameter's texture.

        HRESULT GetTexture(D3DXHANDLE hParameter, LPDIRECT3DBASETEXTURE9* ppTexture);

        Python: returns the texture AddRef'd (None when unset).
        """
        p = self._param(hParameter)
        X.check_texture(p, "GetTexture")
        tex = p.words()[0]
        if tex is not None:
            tex.AddRef()
        return tex

    def _shader_param(self, hParameter, ptype: int, where: str):
        p = self._param(hParameter)
        if p is None or p.type != ptype or p.elements:
            raise InvalidCallError(f"ID3DXEffect.{where}: {hParameter!r} is not a shader "
                                   f"parameter of that kind")
        shader = p.words()[0]
        if shader is not None:
            shader.AddRef()
        return shader

    def GetVertexShader(self, hParameter):
        """A vertexshader parameter's shader.

        HRESULT GetVertexShader(D3DXHANDLE hParameter, LPDIRECT3DVERTEXSHADER9* ppVShader);

        Python: returns the shader AddRef'd, or None.
        """
        return self._shader_param(hParameter, D3DXPT_VERTEXSHADER, "GetVertexShader")

    def GetPixelShader(self, hParameter):
        """A pixelshader parameter's shader.

        HRESULT GetPixelShader(D3DXHANDLE hParameter, LPDIRECT3DPIXELSHADER9* ppPShader);

        Python: returns the shader AddRef'd, or None.
        """
        return self._shader_param(hParameter, D3DXPT_PIXELSHADER, "GetPixelShader")

    # ================================================================ ID3DXEffect
    def GetPool(self):
        """The pool the effect shares parameters through.

        HRESULT GetPool(LPD3DXEFFECTPOOL* ppPool);

        Python: returns the pool AddRef'd, or None.
        """
        if self._pool is not None:
            self._pool.AddRef()
        return self._pool

    def GetDevice(self):
        """The device the effect was created on.

        HRESULT GetDevice(LPDIRECT3DDEVICE9* ppDevice);

        Python: returns the device AddRef'd.
        """
        self._device.AddRef()
        return self._device

    def SetTechnique(self, hTechnique):
        """Make a technique the current one.

        HRESULT SetTechnique(D3DXHANDLE hTechnique);

        Python: hTechnique is a technique handle or name.
        """
        t = self._technique_of(hTechnique)
        if t is None:
            raise InvalidCallError(f"ID3DXEffect.SetTechnique: {hTechnique!r} is not a "
                                   f"technique of this effect")
        self._technique = t
        return D3D_OK

    def GetCurrentTechnique(self):
        """The current technique.

        D3DXHANDLE GetCurrentTechnique();

        Python: the technique handle (None in an effect without techniques).
        """
        return self._technique

    def ValidateTechnique(self, hTechnique):
        """Check that a technique can be drawn on this device.

        HRESULT ValidateTechnique(D3DXHANDLE hTechnique);

        Python: returns D3D_OK; an invalid handle raises D3DERR_INVALIDCALL.
        """
        if self._technique_of(hTechnique) is None:
            raise InvalidCallError(f"ID3DXEffect.ValidateTechnique: {hTechnique!r} is not a "
                                   f"technique of this effect")
        return D3D_OK

    def FindNextValidTechnique(self, hTechnique):
        """The first valid technique after hTechnique (from the start when NULL).

        HRESULT FindNextValidTechnique(D3DXHANDLE hTechnique, D3DXHANDLE* pTechnique);

        Python: returns the technique handle, or None when no valid one follows.
        """
        if hTechnique is None:
            start = 0
        else:
            t = self._technique_of(hTechnique)
            if t is None:
                raise InvalidCallError(f"ID3DXEffect.FindNextValidTechnique: {hTechnique!r} "
                                       f"is not a technique of this effect")
            start = self._techniques.index(t) + 1
        return self._techniques[start] if start < len(self._techniques) else None

    def IsParameterUsed(self, hParameter, hTechnique):
        """Whether a technique's passes read a parameter (in a state, a sampler or a shader).

        BOOL IsParameterUsed(D3DXHANDLE hParameter, D3DXHANDLE hTechnique);

        Python: returns True or False.
        """
        p = self._param(hParameter)
        t = self._technique_of(hTechnique)
        if p is None or t is None:
            return False
        top = p.top

        def reads(states) -> bool:
            for s in states:
                if top in s.reads:
                    return True
                if s.info.cls in (S.VERTEXSHADER, S.PIXELSHADER):
                    shader = self._applier.value(s)
                    table_pairs = self._applier.inputs.get(id(shader), (None, []))[1]
                    if any(q is top for _, q in table_pairs):
                        return True
                if s.info.cls == S.SETSAMPLER:
                    try:
                        inner = self._applier.value(s)
                    except Exception:      # noqa: BLE001 - an unreadable sampler reads nothing
                        continue
                    if reads(inner or []):
                        return True
            return False
        return any(reads(ps.states) for ps in t.passes)

    # -- drawing ---------------------------------------------------------------------
    def _target(self):
        return self._manager if self._manager is not None else self._device

    def Begin(self, Flags):
        """Start drawing with the current technique.

        HRESULT Begin(UINT* pPasses, DWORD Flags);

        Python: returns the number of passes (pPasses); Flags are D3DXFX_DONOTSAVESTATE,
        D3DXFX_DONOTSAVESHADERSTATE and D3DXFX_DONOTSAVESAMPLERSTATE.
        """
        t = self._technique
        if t is None:
            raise InvalidCallError("ID3DXEffect.Begin: the effect has no technique")
        if Flags & ~_BEGIN_FLAGS:
            raise InvalidCallError(f"ID3DXEffect.Begin: unknown flags 0x{Flags & ~_BEGIN_FLAGS:x}")
        if not Flags & D3DXFX_DONOTSAVESTATE:
            key = (id(t), Flags & (D3DXFX_DONOTSAVESHADERSTATE | D3DXFX_DONOTSAVESAMPLERSTATE))
            if key not in self._saved:
                self._saved[key] = self._record(t, Flags)
            self._saved[key].Capture()
        self._started = True
        self._begin_flags = Flags
        return len(t.passes)

    def _record(self, t: TechniqueModel, flags: int):
        """A state block holding every state the technique's passes set."""
        def skip(info):
            return (flags & D3DXFX_DONOTSAVESHADERSTATE and _shader_skip(info)) or \
                (flags & D3DXFX_DONOTSAVESAMPLERSTATE and _sampler_skip(info))
        self._device.BeginStateBlock()
        try:
            for ps in t.passes:
                try:
                    self._applier.apply_pass(self._device, ps, True, skip)
                except D3DError:
                    pass                   # a state that fails to apply has nothing to save
        finally:
            block = self._device.EndStateBlock()
        return block

    def BeginPass(self, Pass):
        """Apply the states of pass number Pass of the current technique.

        HRESULT BeginPass(UINT Pass);

        Python: returns D3D_OK; the first failing state's error is raised after every state
        was applied.
        """
        t = self._technique
        if not self._started or t is None or self._active_pass is not None or \
                not 0 <= Pass < len(t.passes):
            raise InvalidCallError(f"ID3DXEffect.BeginPass: pass {Pass} cannot begin (Begin "
                                   f"first, one pass at a time, 0 <= Pass < passes)")
        self._active_pass = t.passes[Pass]
        self._applier.apply_pass(self._target(), self._active_pass, True)
        return D3D_OK

    def CommitChanges(self):
        """Apply the states whose parameters changed since the pass was applied.

        HRESULT CommitChanges();

        Python: returns D3D_OK (also without an active pass, as D3DX does).
        """
        if self._active_pass is not None:
            self._applier.apply_pass(self._target(), self._active_pass, False)
        return D3D_OK

    def EndPass(self):
        """End the active pass.

        HRESULT EndPass();

        Python: returns D3D_OK; without an active pass raises E_FAIL.
        """
        if self._active_pass is None:
            raise FailError("ID3DXEffect.EndPass: no pass is active")
        self._active_pass = None
        return D3D_OK

    def End(self):
        """Finish drawing with the technique; restore the states Begin saved.

        HRESULT End();

        Python: returns D3D_OK.
        """
        if not self._started:
            return D3D_OK
        self._started = False
        self._active_pass = None
        flags = self._begin_flags
        if not flags & D3DXFX_DONOTSAVESTATE:
            key = (id(self._technique),
                   flags & (D3DXFX_DONOTSAVESHADERSTATE | D3DXFX_DONOTSAVESAMPLERSTATE))
            self._saved[key].Apply()
        return D3D_OK

    # -- state manager, device loss ---------------------------------------------------
    def SetStateManager(self, pManager):
        """Send state changes to an ID3DXEffectStateManager instead of the device.

        HRESULT SetStateManager(LPD3DXEFFECTSTATEMANAGER pManager);

        Python: pManager is an object with the manager's methods (see
        ID3DXEffectStateManager), or None; the effect holds a reference when it has AddRef.
        """
        if pManager is not None and hasattr(pManager, "AddRef"):
            pManager.AddRef()
        if self._manager is not None and hasattr(self._manager, "Release"):
            self._manager.Release()
        self._manager = pManager
        return D3D_OK

    def GetStateManager(self):
        """The state manager set with SetStateManager.

        HRESULT GetStateManager(LPD3DXEFFECTSTATEMANAGER* ppManager);

        Python: returns it (AddRef'd when it has AddRef), or None.
        """
        if self._manager is not None and hasattr(self._manager, "AddRef"):
            self._manager.AddRef()
        return self._manager

    def OnLostDevice(self):
        """Release what the effect holds in D3DPOOL_DEFAULT before a Reset.

        HRESULT OnLostDevice();

        Python: returns D3D_OK (an effect holds no D3DPOOL_DEFAULT resources of its own).
        """
        return D3D_OK

    def OnResetDevice(self):
        """Re-create what OnLostDevice released.

        HRESULT OnResetDevice();

        Python: returns D3D_OK.
        """
        return D3D_OK

    # -- parameter blocks -------------------------------------------------------------
    def BeginParameterBlock(self):
        """Start recording Set* calls into a parameter block.

        HRESULT BeginParameterBlock();

        Python: returns D3D_OK; a block already being recorded is D3DERR_INVALIDCALL.
        """
        if self._recording is not None:
            raise InvalidCallError("ID3DXEffect.BeginParameterBlock: a parameter block is "
                                   "already being recorded")
        self._recording = _ParameterBlock()
        return D3D_OK

    def EndParameterBlock(self):
        """Stop recording; the block's handle.

        D3DXHANDLE EndParameterBlock();

        Python: returns the block handle, or None when no block was being recorded.
        """
        block, self._recording = self._recording, None
        if block is not None:
            self._blocks.append(block)
        return block

    def ApplyParameterBlock(self, hParameterBlock):
        """Carry out the Set* calls of a parameter block.

        HRESULT ApplyParameterBlock(D3DXHANDLE hParameterBlock);

        Python: returns D3D_OK.
        """
        if hParameterBlock not in self._blocks:
            raise InvalidCallError(f"ID3DXEffect.ApplyParameterBlock: {hParameterBlock!r} is "
                                   f"not a parameter block of this effect")
        for p, writes in hParameterBlock.writes:
            self._commit(p, writes)
        return D3D_OK

    def DeleteParameterBlock(self, hParameterBlock):
        """Delete a parameter block.

        HRESULT DeleteParameterBlock(D3DXHANDLE hParameterBlock);

        Python: returns D3D_OK.
        """
        if hParameterBlock not in self._blocks:
            raise InvalidCallError(f"ID3DXEffect.DeleteParameterBlock: {hParameterBlock!r} is "
                                   f"not a parameter block of this effect")
        self._drop_block(hParameterBlock)
        return D3D_OK

    # -- cloning ----------------------------------------------------------------------
    def CloneEffect(self, pDevice):
        """A copy of the effect on a device, with the current parameter values.

        HRESULT CloneEffect(LPDIRECT3DDEVICE9 pDevice, LPD3DXEFFECT* ppEffect);

        Python: returns the new effect; an effect created with D3DXFX_NOT_CLONEABLE, or a
        NULL pDevice, raises D3DERR_INVALIDCALL.
        """
        if pDevice is None or self._flags & D3DXFX_NOT_CLONEABLE:
            raise InvalidCallError("ID3DXEffect.CloneEffect: the effect is not cloneable "
                                   "(D3DXFX_NOT_CLONEABLE) or pDevice is NULL")
        model = self._rebuild()
        for mine, theirs in zip(self._params, model.parameters):
            for a, b in zip(mine.leaves(), theirs.leaves()):
                if a.cls == D3DXPC_OBJECT and a.type not in TEXTURE_TYPES + (D3DXPT_STRING,):
                    continue
                for i, v in enumerate(a.words()):
                    if a.type in TEXTURE_TYPES and v is not None:
                        v.AddRef()
                    b.write(i, v)
        clone = ID3DXEffect(pDevice, model, self._pool, self._flags, self._rebuild)
        if self._technique is not None:
            clone._technique = clone._techniques[self._techniques.index(self._technique)]
        return clone



