"""The capability profiles of the two devices: what `GetDeviceCaps` reports.

Spec §2 gives the columns and §11.7 the rule: REF is the project's own profile (everything
D3D9 defines, at high limits), HAL a typical SM3 GPU of 2008, and both report only what
works. The runtime validates against these numbers (stream counts, clip planes, MRT slots,
shader versions), so a cap is a promise the runtime keeps.

Choices where the spec's table left room, and why:
- Both devices report D3DDEVCAPS_HWTRANSFORMANDLIGHT, so that the tutorials' usual
  `D3DCREATE_HARDWARE_VERTEXPROCESSING` works on REF too; only HAL reports PUREDEVICE and
  HWRASTERIZATION (REF is a software rasterizer, as d3dref9 is).
- Multisampling: only D3DMULTISAMPLE_NONE exists, so no MULTISAMPLE_TOGGLE raster cap.
- No patches (RTPATCHES/NPATCHES clear, MaxNpatchTessellationLevel 0).
- REF's MaxTextureWidth/Height is 8192 (§11.7 overrides the table's 4096).
- Shader versions are 3.0: shader *objects* and their constants are implemented and
  validated by the runtime; a draw that would execute a shader raises "not implemented
  yet" until the shader issue lands (see `runtime/draw_validation.py`), so nothing renders wrongly.
"""

from __future__ import annotations

from .constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF
from .errors import InvalidCallError

_COMMON = dict(
    AdapterOrdinal=0,
    Caps=0x20000,                    # D3DCAPS_READ_SCANLINE: GetRasterStatus answers
    Caps2=0x60020000,                # FULLSCREENGAMMA | DYNAMICTEXTURES | CANAUTOGENMIPMAP
    Caps3=0x320,                     # ALPHA_FULLSCREEN_FLIP_OR_DISCARD | COPY_TO_VIDMEM | COPY_TO_SYSTEMMEM
    PresentationIntervals=0x80000001,  # IMMEDIATE | ONE
    CursorCaps=0x1,                  # D3DCURSORCAPS_COLOR
    PrimitiveMiscCaps=0x1FCFF2,
    RasterCaps=0x7772191,
    ZCmpCaps=0xFF,
    SrcBlendCaps=0x3FFF,
    DestBlendCaps=0x3FFF,
    AlphaCmpCaps=0xFF,
    ShadeCaps=0x84208,
    TextureCaps=0x1EC05,
    TextureFilterCaps=0x7030700,
    CubeTextureFilterCaps=0x7030700,
    VolumeTextureFilterCaps=0x7030700,
    TextureAddressCaps=0x3F,
    VolumeTextureAddressCaps=0x3F,
    LineCaps=0x1F,
    MaxTextureRepeat=8192,
    MaxAnisotropy=16,
    MaxVertexW=1e10,
    GuardBandLeft=-32768.0,
    GuardBandTop=-32768.0,
    GuardBandRight=32768.0,
    GuardBandBottom=32768.0,
    ExtentsAdjust=0.0,
    StencilCaps=0x1FF,
    TextureOpCaps=0x3FFFFFF,
    MaxTextureBlendStages=8,
    MaxSimultaneousTextures=8,
    VertexProcessingCaps=0x17B,
    MaxActiveLights=8,
    MaxUserClipPlanes=6,
    MaxVertexBlendMatrices=4,
    MaxVertexBlendMatrixIndex=0,
    MaxVertexIndex=0xFFFFFF,
    MaxStreams=16,
    MaxStreamStride=508,
    VertexShaderVersion=0xFFFE0300,
    MaxVertexShaderConst=256,
    PixelShaderVersion=0xFFFF0300,
    DevCaps2=0x51,
    MaxNpatchTessellationLevel=0.0,
    MasterAdapterOrdinal=0,
    AdapterOrdinalInGroup=0,
    NumberOfAdaptersInGroup=1,
    DeclTypes=0x3FF,
    NumSimultaneousRTs=4,
    StretchRectFilterCaps=0x03000300,
    VertexTextureFilterCaps=0x03000300,
    MaxVShaderInstructionsExecuted=65535,
    MaxPShaderInstructionsExecuted=65535,
    MaxVertexShader30InstructionSlots=32768,
    MaxPixelShader30InstructionSlots=32768,
)

_PROFILES = {
    D3DDEVTYPE_REF: dict(
        DevCaps=0x1BFF0,             # 0xBFF0 | HWTRANSFORMANDLIGHT
        MaxTextureWidth=8192,
        MaxTextureHeight=8192,
        MaxVolumeExtent=256,
        MaxTextureAspectRatio=4096,
        FVFCaps=0x100008,            # PSIZE | 8 texture coordinate sets
        MaxPointSize=64.0,
        MaxPrimitiveCount=0xFFFFF,
        PixelShader1xMaxValue=8.0,
    ),
    D3DDEVTYPE_HAL: dict(
        DevCaps=0x19BFF0,            # + PUREDEVICE | HWRASTERIZATION | HWTRANSFORMANDLIGHT
        MaxTextureWidth=8192,
        MaxTextureHeight=8192,
        MaxVolumeExtent=2048,
        MaxTextureAspectRatio=8192,
        FVFCaps=0x8,
        MaxPointSize=256.0,
        MaxPrimitiveCount=0x555555,
        PixelShader1xMaxValue=65504.0,
    ),
}


def device_caps(devtype: int):
    """A fresh D3DCAPS9 for `devtype` (D3DDEVTYPE_REF or D3DDEVTYPE_HAL).

    Each call returns a new structure, so a caller may modify its copy.
    """
    from .structs import D3DCAPS9, D3DPSHADERCAPS2_0, D3DVSHADERCAPS2_0

    if devtype not in _PROFILES:
        raise InvalidCallError(f"device_caps: DeviceType {devtype} has no capability profile "
                               f"(only D3DDEVTYPE_HAL 1 and D3DDEVTYPE_REF 2 exist)")
    fields = dict(_COMMON)
    fields.update(_PROFILES[devtype])
    return D3DCAPS9(
        DeviceType=devtype,
        VS20Caps=D3DVSHADERCAPS2_0(Caps=1, DynamicFlowControlDepth=24, NumTemps=32,
                                   StaticFlowControlDepth=4),
        PS20Caps=D3DPSHADERCAPS2_0(Caps=0x1F, DynamicFlowControlDepth=24, NumTemps=32,
                                   StaticFlowControlDepth=4, NumInstructionSlots=512),
        **fields)


__all__ = ["device_caps"]
