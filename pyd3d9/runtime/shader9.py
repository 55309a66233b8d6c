"""IDirect3DVertexShader9 / IDirect3DPixelShader9: validated token streams (spec §2, bytecode §2).

CreateVertexShader / CreatePixelShader take the function as ``bytes``-like data, an
ID3DXBuffer-like object (``GetBufferPointer()`` returning bytes), a numpy integer array or a
sequence of DWORDs. The runtime checks, INVALIDCALL otherwise:

- the data is a whole number of 32-bit tokens;
- the version token has the right type (0xFFFE.... vertex, 0xFFFF.... pixel) and names a
  D3D9 hardware version — vs 1.1, 2.0, 2.x (minor 1), 3.0; ps 1.1–1.4, 2.0, 2.x, 3.0 (the
  software versions vs_2_sw / vs_3_sw / ps_*_sw, minor 0xFF, are not accepted) — no higher
  than the caps' VertexShaderVersion / PixelShaderVersion;
- an end token 0x0000FFFF follows. The stream is walked as D3D9 does to find it: comment
  blocks (0xFFFE with a length in bits 30–16) are skipped whole, SM2+ instructions by their
  length field (bits 27–24), and in SM1 the four raw constants of ``def``; any other SM1
  word has bit 31 set (parameters) or is an instruction token, so the first 0x0000FFFF
  instruction is the end. Words after the end token are not part of the function.

GetFunction returns the bytes up to and including the end token. The devices do not execute
shaders (a draw with a shader set is refused, see `draw_validation.check_features`); `tokens` (np.uint32)
and `version` ((major, minor)) are the validated program a decoder reads.
"""

from __future__ import annotations

import numpy as np

from ..com import DeviceChild
from ..errors import InvalidCallError

__all__ = ["IDirect3DVertexShader9", "IDirect3DPixelShader9", "create_vertex_shader",
           "create_pixel_shader", "shader_tokens"]

_END = 0x0000FFFF
_COMMENT = 0xFFFE
_DEF = 0x51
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


def _function_length(where: str, tokens: np.ndarray, major: int) -> int:
    """Number of tokens up to and including the end token."""
    i, n = 1, len(tokens)
    while i < n:
        token = int(tokens[i])
        opcode = token & 0xFFFF
        if token == _END:
            return i + 1
        if opcode == _COMMENT and not token & 0x80000000:
            i += 1 + ((token >> 16) & 0x7FFF)
        elif token & 0x80000000:
            i += 1                       # a parameter token (SM1 streams have no lengths)
        elif major >= 2:
            i += 1 + ((token >> 24) & 0xF)
        elif opcode == _DEF:
            i += 6                       # def: destination + four raw floats
        else:
            i += 1
    raise InvalidCallError(f"{where}: the token stream has no end token 0x0000FFFF")


class _Shader(DeviceChild):
    _kind = ""

    def __init__(self, device, tokens: np.ndarray, version: tuple[int, int]):
        super().__init__(device)
        self.tokens = tokens
        self.tokens.flags.writeable = False
        self.version = version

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
        major, minor = self.version
        return (f"{type(self).__name__} {self._kind}_{major}_{'x' if minor == 1 and major == 2 else minor} "
                f"{len(self.tokens)} tokens (refcount {self._refcount})")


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
    length = _function_length(where, tokens, major)
    return cls(device, np.array(tokens[:length], dtype=np.uint32), (major, minor))


def create_vertex_shader(device, pFunction):
    """IDirect3DDevice9::CreateVertexShader."""
    return _create(device, pFunction, IDirect3DVertexShader9, "IDirect3DDevice9.CreateVertexShader",
                   0xFFFE, _VS_VERSIONS, device._caps.VertexShaderVersion)


def create_pixel_shader(device, pFunction):
    """IDirect3DDevice9::CreatePixelShader."""
    return _create(device, pFunction, IDirect3DPixelShader9, "IDirect3DDevice9.CreatePixelShader",
                   0xFFFF, _PS_VERSIONS, device._caps.PixelShaderVersion)
