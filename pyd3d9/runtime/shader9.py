"""IDirect3DVertexShader9 / IDirect3DPixelShader9: decoded, validated programs (spec §2).

CreateVertexShader / CreatePixelShader take the function as ``bytes``-like data, an
ID3DXBuffer-like object (``GetBufferPointer()`` returning bytes), a numpy integer array or a
sequence of DWORDs. The runtime checks that the data is a whole number of 32-bit tokens,
that the version token is of the right kind and no higher than the caps'
VertexShaderVersion / PixelShaderVersion, and then decodes and validates the stream once
through :func:`pyd3d9.shader.decode_program` with the device's caps limits (register
counts, instruction slots): every rule of the version, INVALIDCALL with the offending
token's offset otherwise. Words after the end token are not part of the function.

The shader object keeps the immutable :class:`~pyd3d9.shader.Program` as ``program`` (what
a state snapshot hands to a device), with ``tokens`` (np.uint32, version to end token) and
``version`` ((major, minor)). GetFunction returns those tokens as bytes. How a draw links
the bound programs and which device runs them: docs/pipeline-contract.md §17
(`draw_validation`).
"""

from __future__ import annotations

import numpy as np

from ..com import DeviceChild
from ..errors import InvalidCallError
from ..shader import Limits, Program, decode_program

__all__ = ["IDirect3DVertexShader9", "IDirect3DPixelShader9", "create_vertex_shader",
           "create_pixel_shader", "shader_tokens"]

_VS_VERSIONS = {(1, 1), (2, 0), (2, 1), (3, 0)}
_PS_VERSIONS = {(1, 1), (1, 2), (1, 3), (1, 4), (2, 0), (2, 1), (3, 0)}


def shader_tokens(where: str, pFunction) -> np.ndarray:
    """pFunction as a uint32 array of little-endian tokens."""
    if pFunction is None:
        raise InvalidCallError(f"{where}: pFunction is NULL")
    data = pFunction
    if hasattr(data, "GetBufferPointer"):
        data = data.GetBufferPointer()
    if isinstance(data, np.ndarray) and data.dtype.kind in "iu" and data.dtype.itemsize == 4:
        return data.astype("<u4").reshape(-1)
    try:
        raw = memoryview(data).cast("B")
    except TypeError:
        try:
            words = [int(w) for w in data]
        except (TypeError, ValueError):
            raise InvalidCallError(f"{where}: pFunction must be bytes, an ID3DXBuffer, a uint32 "
                                   f"array or a sequence of DWORDs, got {type(data).__name__}") from None
        if any(not 0 <= w <= 0xFFFFFFFF for w in words):
            raise InvalidCallError(f"{where}: pFunction has a token outside 0..0xFFFFFFFF")
        return np.array(words, dtype=np.uint32)
    if len(raw) % 4:
        raise InvalidCallError(f"{where}: pFunction is {len(raw)} bytes, not a whole number of "
                               f"32-bit tokens")
    return np.frombuffer(bytes(raw), dtype="<u4").astype(np.uint32)


class _Shader(DeviceChild):
    _kind = ""

    def __init__(self, device, program: Program):
        super().__init__(device)
        self.program = program
        self.tokens = np.frombuffer(program.tokens, dtype="<u4").astype(np.uint32)
        self.tokens.flags.writeable = False
        self.version = program.version

    def GetDevice(self):
        """Get the device of the shader.

        HRESULT GetDevice(IDirect3DDevice9** ppDevice);

        Python: the out-parameter ppDevice is the return value (AddRef'd).
        """
        self._device.AddRef()
        return self._device

    def GetFunction(self):
        """Get the shader's bytecode.

        HRESULT GetFunction(void* pData, UINT* pSizeOfData);

        Python: pData and pSizeOfData are replaced by the return value: the bytes (len() is the C
        size).

        The shader's tokens as bytes (version token to end token).
        """
        return self.tokens.astype("<u4").tobytes()

    def _describe_leak(self) -> str:
        return (f"{type(self).__name__} {self.program.profile} {len(self.tokens)} tokens "
                f"(refcount {self._refcount})")


class IDirect3DVertexShader9(_Shader):
    _interfaces = ("IDirect3DVertexShader9",)
    _kind = "vs"


class IDirect3DPixelShader9(_Shader):
    _interfaces = ("IDirect3DPixelShader9",)
    _kind = "ps"


def _create(device, pFunction, cls, where: str, type_word: int, known, caps_version: int):
    tokens = shader_tokens(where, pFunction)
    if len(tokens) == 0:
        raise InvalidCallError(f"{where}: pFunction is empty (no version token)")
    version = int(tokens[0])
    if version >> 16 != type_word:
        kind = {0xFFFE: "a vertex", 0xFFFF: "a pixel"}.get(version >> 16, "no")
        raise InvalidCallError(f"{where}: version token 0x{version:08X} is {kind} shader version; "
                               f"expected 0x{type_word:04X}xxxx")
    major, minor = (version >> 8) & 0xFF, version & 0xFF
    if (major, minor) not in known:
        raise InvalidCallError(f"{where}: {cls._kind}_{major}_{minor} is not a Direct3D 9 hardware "
                               f"shader version ({', '.join(f'{a}.{b}' for a, b in sorted(known))})")
    cap = ((caps_version >> 8) & 0xFF, caps_version & 0xFF)
    if (major, minor) > cap:
        raise InvalidCallError(f"{where}: {cls._kind}_{major}_{minor} is above the device's "
                               f"{cls._kind} {cap[0]}.{cap[1]} (caps)")
    caps = device._caps
    limits = Limits(vs_consts=caps.MaxVertexShaderConst, vs2x_temps=caps.VS20Caps.NumTemps,
                    ps2x_temps=caps.PS20Caps.NumTemps,
                    ps2x_slots=caps.PS20Caps.NumInstructionSlots,
                    vs3_slots=caps.MaxVertexShader30InstructionSlots,
                    ps3_slots=caps.MaxPixelShader30InstructionSlots)
    return cls(device, decode_program(tokens, cls._kind, where, limits))


def create_vertex_shader(device, pFunction):
    """IDirect3DDevice9::CreateVertexShader."""
    return _create(device, pFunction, IDirect3DVertexShader9, "IDirect3DDevice9.CreateVertexShader",
                   0xFFFE, _VS_VERSIONS, device._caps.VertexShaderVersion)


def create_pixel_shader(device, pFunction):
    """IDirect3DDevice9::CreatePixelShader."""
    return _create(device, pFunction, IDirect3DPixelShader9, "IDirect3DDevice9.CreatePixelShader",
                   0xFFFF, _PS_VERSIONS, device._caps.PixelShaderVersion)
