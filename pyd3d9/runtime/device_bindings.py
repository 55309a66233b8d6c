"""Bindings: textures, vertex input (FVF / declaration), streams, indices, shaders and their
constant registers — and the internal references a binding holds.

Binding never changes an object's public reference count (spec §1, §12.16), yet in D3D9 a
bound object stays usable after the application releases it. Each binding therefore takes
an internal reference through `com`'s bind count (`_hold` → `obj._bind()`, `_unhold` →
`obj._unbind()`): an object at public count 0 that is still bound stays alive (its device
reference no longer counts in the device's public count) and is freed when the last binding
goes. The device also keeps `_holds` (id → [object, count]) so that destroying the device
can drop every internal reference it still holds. Texture levels bind their texture (they
share its counts); implicit objects (back buffers, auto depth) are never freed by unbinding.

Depends on (other mixins of IDirect3DDevice9): `_set` (state_routing); `_sampler`
(device_states); `_state` (device_targets); `_caps`, `_holds`, `_fvf_declarations`,
`_software_vp` (device9).
"""

from __future__ import annotations

import numpy as np

from ..caps import HARDWARE_VP_VS_CONSTANTS, SOFTWARE_VP_VS_CONSTANTS
from ..com import ComMeta, IUnknown
from ..constants import D3DCREATE_MIXED_VERTEXPROCESSING, D3DCREATE_SOFTWARE_VERTEXPROCESSING
from ..errors import D3D_OK, InvalidCallError
from .device_states import dword_arg

__all__ = ["DeviceBindingsMixin", "has_interface"]

_INDEXEDDATA = 1 << 30
_INSTANCEDATA = 2 << 30


def has_interface(obj, iface: str) -> bool:
    """True when `obj` is a COM object implementing `iface` (e.g. "IDirect3DBaseTexture9")."""
    return isinstance(obj, IUnknown) and iface in type(obj)._all_interfaces()


def _numbers(where: str, data, count: int, dtype) -> np.ndarray:
    if data is None:
        raise InvalidCallError(f"{where}: pConstantData is NULL")
    try:
        a = np.asarray(data, dtype=dtype).reshape(-1)
    except OverflowError:
        raise InvalidCallError(f"{where}: pConstantData holds a value outside the 32-bit range") from None
    except (TypeError, ValueError):
        try:
            a = np.frombuffer(memoryview(data).cast("B"), dtype=dtype)
        except (TypeError, ValueError):
            raise InvalidCallError(f"{where}: pConstantData must be numbers or a buffer of whole "
                                   f"32-bit values, got {type(data).__name__}") from None
    if a.size < count:
        raise InvalidCallError(f"{where}: pConstantData holds {a.size} values, {count} are needed")
    return a[:count]


class DeviceBindingsMixin(metaclass=ComMeta):
    """Object bindings of IDirect3DDevice9 (see the module docstring)."""

    # -- internal references -------------------------------------------------------------
    def _hold(self, obj) -> None:
        """Take an internal reference on a bound object (None and non-COM values: nothing)."""
        if not isinstance(obj, IUnknown):
            return
        obj._bind()
        entry = self._holds.setdefault(id(obj), [obj, 0])
        entry[1] += 1

    def _unhold(self, obj) -> None:
        """Drop one internal reference taken by `_hold` (this may free the object)."""
        if not isinstance(obj, IUnknown):
            return
        entry = self._holds[id(obj)]
        entry[1] -= 1
        if not entry[1]:
            del self._holds[id(obj)]
        obj._unbind()

    def _release_all_bindings(self) -> None:
        """Drop every internal reference (device destruction): objects only bindings kept
        alive are freed."""
        holds, self._holds = self._holds, {}
        for obj, count in holds.values():
            for _ in range(count):
                obj._unbind()

    def _check_child(self, where: str, name: str, obj, iface: str) -> None:
        if obj is None:
            return
        if not has_interface(obj, iface):
            raise InvalidCallError(f"{where}: {name} must be an {iface}, got {type(obj).__name__}")
        if obj._freed:
            raise InvalidCallError(f"{where}: {name} was released")
        if obj._device is not self:
            raise InvalidCallError(f"{where}: {name} belongs to another device")

    def _rebind(self, old, new) -> None:
        """Move a binding from `old` to `new`, holding the new object before letting go of the
        old one (so rebinding the same object never frees it)."""
        if new is not old:
            self._hold(new)
            self._unhold(old)

    @staticmethod
    def _addref(obj):
        if obj is not None:
            obj.AddRef()
        return obj

    # -- textures -----------------------------------------------------------------------------
    def SetTexture(self, Stage, pTexture):
        """Bind a texture to a sampler.

        HRESULT SetTexture(DWORD Stage, IDirect3DBaseTexture9* pTexture);

        Python: pTexture None (NULL) unbinds. Returns D3D_OK.

        Bind a texture to a sampler (0-15, D3DDMAPSAMPLER 256, vertex samplers 257-260).
        SCRATCH textures are refused; the texture's public count does not change.
        """
        where = "SetTexture"
        sampler = self._sampler(where, Stage)
        self._check_child(where, "pTexture", pTexture, "IDirect3DBaseTexture9")
        if pTexture is not None:
            if pTexture._pool == 3:
                raise InvalidCallError(f"{where}: a D3DPOOL_SCRATCH texture can never be used by "
                                       f"the device")
            if pTexture._pool == 2 and not self._caps.DevCaps & 0x100:
                raise InvalidCallError(f"{where}: D3DPOOL_SYSTEMMEM textures need "
                                       f"D3DDEVCAPS_TEXTURESYSTEMMEMORY")
        self._set("texture", sampler, pTexture)
        return D3D_OK

    def GetTexture(self, Stage):
        """Get the texture bound to a sampler.

        HRESULT GetTexture(DWORD Stage, IDirect3DBaseTexture9** ppTexture);

        Python: the out-parameter ppTexture is the return value (AddRef'd), None when nothing is
        bound.
        """
        sampler = self._sampler("GetTexture", Stage)
        return self._addref(self._state.textures.get(sampler))

    def _w_texture(self, sampler, texture):
        textures = self._state.textures
        self._rebind(textures.get(sampler), texture)
        if texture is None:
            textures.pop(sampler, None)
        else:
            textures[sampler] = texture

    def _r_texture(self, sampler):
        return self._state.textures.get(sampler)

    # -- vertex input --------------------------------------------------------------------------
    def SetFVF(self, FVF):
        """Describe the vertex input with a flexible vertex format code.

        HRESULT SetFVF(DWORD FVF);

        Python: returns D3D_OK.

        Draw with an FVF; the declaration binding is cleared. SetFVF(0) does nothing (Wine).
        """
        from ..fvf import validate_fvf
        fvf = dword_arg("SetFVF", "FVF", FVF)
        if fvf == 0:
            return D3D_OK
        validate_fvf(fvf)
        self._set("vdecl", 0, (None, fvf))
        return D3D_OK

    def GetFVF(self):
        """Get the current flexible vertex format code.

        HRESULT GetFVF(DWORD* pFVF);

        Python: the out-parameter pFVF is the return value.

        The FVF set by SetFVF, or 0 after a declaration was set (spec §4).
        """
        return self._state.fvf

    def SetVertexDeclaration(self, pDecl):
        """Describe the vertex input with a vertex declaration.

        HRESULT SetVertexDeclaration(IDirect3DVertexDeclaration9* pDecl);

        Python: pDecl None (NULL) unbinds. Returns D3D_OK.
        """
        self._check_child("SetVertexDeclaration", "pDecl", pDecl, "IDirect3DVertexDeclaration9")
        self._set("vdecl", 0, (pDecl, 0))
        return D3D_OK

    def GetVertexDeclaration(self):
        """Get the current vertex declaration.

        HRESULT GetVertexDeclaration(IDirect3DVertexDeclaration9** ppDecl);

        Python: the out-parameter ppDecl is the return value (AddRef'd), or None.

        The declaration set by SetVertexDeclaration (AddRef'd), or None. After SetFVF, the
        declaration D3D9 makes for that FVF: one object per FVF code, made on first request
        and kept by the device like a binding (it survives the application's Release and
        Reset, and goes with the device).
        """
        fvf = self._state.fvf
        if self._state.vertex_declaration is None and fvf:
            decl = self._fvf_declarations.get(fvf)
            if decl is None:
                from .vertexdeclaration9 import declaration_object_from_fvf
                decl = declaration_object_from_fvf(self, fvf)
                self._hold(decl)
                self._fvf_declarations[fvf] = decl
                return decl
            return self._addref(decl)
        return self._addref(self._state.vertex_declaration)

    def _w_vdecl(self, _key, value):
        decl, fvf = value
        self._rebind(self._state.vertex_declaration, decl)
        self._state.vertex_declaration = decl
        self._state.fvf = fvf

    def _r_vdecl(self, _key):
        return (self._state.vertex_declaration, self._state.fvf)

    # -- streams ----------------------------------------------------------------------------------
    def _stream_number(self, where: str, StreamNumber) -> int:
        n = dword_arg(where, "StreamNumber", StreamNumber)
        if n >= self._caps.MaxStreams:
            raise InvalidCallError(f"{where}: StreamNumber {n} is not below MaxStreams "
                                   f"({self._caps.MaxStreams})")
        return n

    def SetStreamSource(self, StreamNumber, pStreamData, OffsetInBytes, Stride):
        """Bind a vertex buffer to a stream.

        HRESULT SetStreamSource(UINT StreamNumber, IDirect3DVertexBuffer9* pStreamData,
            UINT OffsetInBytes, UINT Stride);

        Python: pStreamData None (NULL) unbinds the stream. Returns D3D_OK.

        Rules: StreamNumber < MaxStreams, Stride ≤ MaxStreamStride, OffsetInBytes a multiple
        of 4 (D3DDEVCAPS2_STREAMOFFSET; without that cap it must be 0). Unbinding (NULL) keeps
        the previous offset and stride (the ones passed with NULL are checked, then ignored):
        GetStreamSource then reports (None, old offset, old stride), as Windows does (Wine's
        test_set_stream_source).
        """
        where = "SetStreamSource"
        n = self._stream_number(where, StreamNumber)
        self._check_child(where, "pStreamData", pStreamData, "IDirect3DVertexBuffer9")
        offset = dword_arg(where, "OffsetInBytes", OffsetInBytes)
        stride = dword_arg(where, "Stride", Stride)
        if stride > self._caps.MaxStreamStride:
            raise InvalidCallError(f"{where}: Stride {stride} exceeds MaxStreamStride "
                                   f"({self._caps.MaxStreamStride})")
        if offset and not self._caps.DevCaps2 & 1:
            raise InvalidCallError(f"{where}: OffsetInBytes must be 0 without D3DDEVCAPS2_STREAMOFFSET")
        if offset % 4:
            raise InvalidCallError(f"{where}: OffsetInBytes {offset} is not a multiple of 4")
        if pStreamData is None:
            self._set("stream", n, (None, self._state.stream_offsets[n],
                                    self._state.stream_strides[n]))
        else:
            self._set("stream", n, (pStreamData, offset, stride))
        return D3D_OK

    def GetStreamSource(self, StreamNumber):
        """Get the vertex buffer bound to a stream, with its offset and stride.

        HRESULT GetStreamSource(UINT StreamNumber, IDirect3DVertexBuffer9** ppStreamData,
            UINT* pOffsetInBytes, UINT* pStride);

        Python: the three out-parameters are returned as a tuple in C order.

        `(buffer AddRef'd or None, offset, stride)`.
        """
        n = self._stream_number("GetStreamSource", StreamNumber)
        vb, offset, stride = self._r_stream(n)
        return self._addref(vb), offset, stride

    def _w_stream(self, n, value):
        vb, offset, stride = value
        old = self._state.streams[n]
        self._rebind(old[0] if old is not None else None, vb)
        self._state.streams[n] = (vb, offset, stride) if vb is not None else None
        self._state.stream_offsets[n] = offset
        self._state.stream_strides[n] = stride

    def _r_stream(self, n):
        binding = self._state.streams[n]
        if binding is None:
            return None, self._state.stream_offsets[n], self._state.stream_strides[n]
        return binding

    def SetStreamSourceFreq(self, StreamNumber, Setting):
        """Set a stream's frequency divider (geometry instancing).

        HRESULT SetStreamSourceFreq(UINT StreamNumber, UINT Setting);

        Python: returns D3D_OK.

        Instancing rules (spec §4): INDEXEDDATA and INSTANCEDATA exclude each other; stream 0
        cannot be INSTANCEDATA; the count/divisor in the low 30 bits must not be 0.
        """
        where = "SetStreamSourceFreq"
        n = self._stream_number(where, StreamNumber)
        setting = dword_arg(where, "Setting", Setting)
        flags = setting & (_INDEXEDDATA | _INSTANCEDATA)
        if flags == _INDEXEDDATA | _INSTANCEDATA:
            raise InvalidCallError(f"{where}: D3DSTREAMSOURCE_INDEXEDDATA and INSTANCEDATA cannot "
                                   f"both be set")
        if n == 0 and flags == _INSTANCEDATA:
            raise InvalidCallError(f"{where}: stream 0 cannot hold D3DSTREAMSOURCE_INSTANCEDATA")
        if setting & 0x3FFFFFFF == 0:
            raise InvalidCallError(f"{where}: Setting 0x{setting:X} has a zero frequency/count")
        self._set("freq", n, setting)
        return D3D_OK

    def GetStreamSourceFreq(self, StreamNumber):
        """Get a stream's frequency divider.

        HRESULT GetStreamSourceFreq(UINT StreamNumber, UINT* pSetting);

        Python: the out-parameter pSetting is the return value (1 by default).
        """
        return self._state.stream_freq[self._stream_number("GetStreamSourceFreq", StreamNumber)]

    def _w_freq(self, n, setting):
        self._state.stream_freq[n] = setting

    def _r_freq(self, n):
        return self._state.stream_freq[n]

    # -- indices -----------------------------------------------------------------------------------
    def SetIndices(self, pIndexData):
        """Bind the index buffer that DrawIndexedPrimitive reads.

        HRESULT SetIndices(IDirect3DIndexBuffer9* pIndexData);

        Python: pIndexData None (NULL) unbinds. Returns D3D_OK.
        """
        self._check_child("SetIndices", "pIndexData", pIndexData, "IDirect3DIndexBuffer9")
        self._set("indices", 0, pIndexData)
        return D3D_OK

    def GetIndices(self):
        """Get the bound index buffer.

        HRESULT GetIndices(IDirect3DIndexBuffer9** ppIndexData);

        Python: the out-parameter ppIndexData is the return value (AddRef'd), or None.
        """
        return self._addref(self._state.indices)

    def _w_indices(self, _key, ib):
        self._rebind(self._state.indices, ib)
        self._state.indices = ib

    def _r_indices(self, _key):
        return self._state.indices

    # -- shaders -------------------------------------------------------------------------------------
    def SetVertexShader(self, pShader):
        """Bind a vertex shader (None returns to the fixed-function pipeline).

        HRESULT SetVertexShader(IDirect3DVertexShader9* pShader);

        Python: pShader None is NULL. Returns D3D_OK.
        """
        self._check_child("SetVertexShader", "pShader", pShader, "IDirect3DVertexShader9")
        self._set("vs", 0, pShader)
        return D3D_OK

    def GetVertexShader(self):
        """Get the bound vertex shader.

        HRESULT GetVertexShader(IDirect3DVertexShader9** ppShader);

        Python: the out-parameter ppShader is the return value (AddRef'd), or None.
        """
        return self._addref(self._state.vertex_shader)

    def SetPixelShader(self, pShader):
        """Bind a pixel shader (None returns to the fixed-function stages).

        HRESULT SetPixelShader(IDirect3DPixelShader9* pShader);

        Python: pShader None is NULL. Returns D3D_OK.
        """
        self._check_child("SetPixelShader", "pShader", pShader, "IDirect3DPixelShader9")
        self._set("ps", 0, pShader)
        return D3D_OK

    def GetPixelShader(self):
        """Get the bound pixel shader.

        HRESULT GetPixelShader(IDirect3DPixelShader9** ppShader);

        Python: the out-parameter ppShader is the return value (AddRef'd), or None.
        """
        return self._addref(self._state.pixel_shader)

    def _w_vs(self, _key, shader):
        self._rebind(self._state.vertex_shader, shader)
        self._state.vertex_shader = shader

    def _r_vs(self, _key):
        return self._state.vertex_shader

    def _w_ps(self, _key, shader):
        self._rebind(self._state.pixel_shader, shader)
        self._state.pixel_shader = shader

    def _r_ps(self, _key):
        return self._state.pixel_shader

    # -- shader constants --------------------------------------------------------------------------
    def _const_limit(self, kind: str) -> int:
        """Register counts (spec §2): VS float 256 with hardware vertex processing, 8192 on a
        device created with SOFTWARE or MIXED vertex processing (a MIXED device accepts 8192
        in either mode, as Windows does: Wine's test_vertex_shader_constant), PS float 224
        for ps_3_0 devices (32 below), int and bool 16."""
        if kind == "vsf":
            if self._behavior_flags & (D3DCREATE_SOFTWARE_VERTEXPROCESSING
                                       | D3DCREATE_MIXED_VERTEXPROCESSING):
                return SOFTWARE_VP_VS_CONSTANTS
            return HARDWARE_VP_VS_CONSTANTS
        if kind == "psf":
            return 224 if (self._caps.PixelShaderVersion >> 8) & 0xFF >= 3 else 32
        return 16

    def _const_range(self, where: str, kind: str, start, count) -> tuple[int, int]:
        start = dword_arg(where, "StartRegister", start)
        count = dword_arg(where, "Count", count)
        limit = self._const_limit(kind)
        if start + count > limit:
            raise InvalidCallError(f"{where}: registers {start}..{start + count - 1} run past the "
                                   f"last one ({limit - 1})")
        return start, count

    def _set_constants(self, where, kind, start, data, count, width, dtype):
        start, count = self._const_range(where, kind, start, count)
        values = _numbers(where, data, count * width, dtype)
        if kind.endswith("b"):
            values = (values != 0).astype(np.int32)
        for i in range(count):
            row = values[i * width:(i + 1) * width].copy()
            self._set(kind, start + i, row if width > 1 else int(row[0]))
        return D3D_OK

    def _get_constants(self, where, kind, start, count):
        start, count = self._const_range(where, kind, start, count)
        table = self._const_table(kind)
        return table[start:start + count].reshape(-1).tolist()

    def _const_table(self, kind: str) -> np.ndarray:
        s = self._state
        return {"vsf": s.vs_const_f, "vsi": s.vs_const_i, "vsb": s.vs_const_b,
                "psf": s.ps_const_f, "psi": s.ps_const_i, "psb": s.ps_const_b}[kind]

    def SetVertexShaderConstantF(self, StartRegister, pConstantData, Vector4fCount):
        """Set float4 vertex-shader constants c[StartRegister …].

        HRESULT SetVertexShaderConstantF(UINT StartRegister, CONST float* pConstantData,
            UINT Vector4fCount);

        Python: the count is kept; pConstantData is any sequence, numpy array or buffer of at least
        4·Vector4fCount floats (a D3DXMATRIX counts as 16). Returns D3D_OK.
        """
        return self._set_constants("SetVertexShaderConstantF", "vsf", StartRegister, pConstantData,
                                   Vector4fCount, 4, np.float32)

    def GetVertexShaderConstantF(self, StartRegister, Vector4fCount):
        """Get float4 vertex-shader constants.

        HRESULT GetVertexShaderConstantF(UINT StartRegister, float* pConstantData,
            UINT Vector4fCount);

        Python: the out-array pConstantData is dropped; the 4·Vector4fCount floats are returned as
        a list.
        """
        return self._get_constants("GetVertexShaderConstantF", "vsf", StartRegister, Vector4fCount)

    def SetVertexShaderConstantI(self, StartRegister, pConstantData, Vector4iCount):
        """Set int4 vertex-shader constants i[StartRegister …].

        HRESULT SetVertexShaderConstantI(UINT StartRegister, CONST int* pConstantData,
            UINT Vector4iCount);

        Python: the count is kept; pConstantData holds at least 4·Vector4iCount integers. Returns
        D3D_OK.
        """
        return self._set_constants("SetVertexShaderConstantI", "vsi", StartRegister, pConstantData,
                                   Vector4iCount, 4, np.int32)

    def GetVertexShaderConstantI(self, StartRegister, Vector4iCount):
        """Get int4 vertex-shader constants.

        HRESULT GetVertexShaderConstantI(UINT StartRegister, int* pConstantData,
            UINT Vector4iCount);

        Python: the out-array pConstantData is dropped; the 4·Vector4iCount integers are returned
        as a list.
        """
        return self._get_constants("GetVertexShaderConstantI", "vsi", StartRegister, Vector4iCount)

    def SetVertexShaderConstantB(self, StartRegister, pConstantData, BoolCount):
        """Set boolean vertex-shader constants b[StartRegister …].

        HRESULT SetVertexShaderConstantB(UINT StartRegister, CONST BOOL* pConstantData,
            UINT BoolCount);

        Python: the count is kept; pConstantData holds at least BoolCount integers (nonzero is
        TRUE). Returns D3D_OK.
        """
        return self._set_constants("SetVertexShaderConstantB", "vsb", StartRegister, pConstantData,
                                   BoolCount, 1, np.int32)

    def GetVertexShaderConstantB(self, StartRegister, BoolCount):
        """Get boolean vertex-shader constants.

        HRESULT GetVertexShaderConstantB(UINT StartRegister, BOOL* pConstantData, UINT BoolCount);

        Python: the out-array pConstantData is dropped; the BoolCount values are returned as a list
        of 1 and 0.
        """
        return self._get_constants("GetVertexShaderConstantB", "vsb", StartRegister, BoolCount)

    def SetPixelShaderConstantF(self, StartRegister, pConstantData, Vector4fCount):
        """Set float4 pixel-shader constants c[StartRegister …].

        HRESULT SetPixelShaderConstantF(UINT StartRegister, CONST float* pConstantData,
            UINT Vector4fCount);

        Python: the count is kept; pConstantData is any sequence, numpy array or buffer of at least
        4·Vector4fCount floats. Returns D3D_OK.
        """
        return self._set_constants("SetPixelShaderConstantF", "psf", StartRegister, pConstantData,
                                   Vector4fCount, 4, np.float32)

    def GetPixelShaderConstantF(self, StartRegister, Vector4fCount):
        """Get float4 pixel-shader constants.

        HRESULT GetPixelShaderConstantF(UINT StartRegister, float* pConstantData,
            UINT Vector4fCount);

        Python: the out-array pConstantData is dropped; the 4·Vector4fCount floats are returned as
        a list.
        """
        return self._get_constants("GetPixelShaderConstantF", "psf", StartRegister, Vector4fCount)

    def SetPixelShaderConstantI(self, StartRegister, pConstantData, Vector4iCount):
        """Set int4 pixel-shader constants i[StartRegister …].

        HRESULT SetPixelShaderConstantI(UINT StartRegister, CONST int* pConstantData,
            UINT Vector4iCount);

        Python: the count is kept; pConstantData holds at least 4·Vector4iCount integers. Returns
        D3D_OK.
        """
        return self._set_constants("SetPixelShaderConstantI", "psi", StartRegister, pConstantData,
                                   Vector4iCount, 4, np.int32)

    def GetPixelShaderConstantI(self, StartRegister, Vector4iCount):
        """Get int4 pixel-shader constants.

        HRESULT GetPixelShaderConstantI(UINT StartRegister, int* pConstantData,
            UINT Vector4iCount);

        Python: the out-array pConstantData is dropped; the 4·Vector4iCount integers are returned
        as a list.
        """
        return self._get_constants("GetPixelShaderConstantI", "psi", StartRegister, Vector4iCount)

    def SetPixelShaderConstantB(self, StartRegister, pConstantData, BoolCount):
        """Set boolean pixel-shader constants b[StartRegister …].

        HRESULT SetPixelShaderConstantB(UINT StartRegister, CONST BOOL* pConstantData,
            UINT BoolCount);

        Python: the count is kept; pConstantData holds at least BoolCount integers (nonzero is
        TRUE). Returns D3D_OK.
        """
        return self._set_constants("SetPixelShaderConstantB", "psb", StartRegister, pConstantData,
                                   BoolCount, 1, np.int32)

    def GetPixelShaderConstantB(self, StartRegister, BoolCount):
        """Get boolean pixel-shader constants.

        HRESULT GetPixelShaderConstantB(UINT StartRegister, BOOL* pConstantData, UINT BoolCount);

        Python: the out-array pConstantData is dropped; the BoolCount values are returned as a list
        of 1 and 0.
        """
        return self._get_constants("GetPixelShaderConstantB", "psb", StartRegister, BoolCount)

    def _w_const(self, kind, reg, value):
        self._const_table(kind)[reg] = value

    def _r_const(self, kind, reg):
        v = self._const_table(kind)[reg]
        return v.copy() if isinstance(v, np.ndarray) else int(v)
