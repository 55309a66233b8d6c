"""The capability profiles of the two devices: what `GetDeviceCaps` reports.

Spec §2 gives the values (its REF/HAL table) and the binding rule: every cap that changes
what a legal scene draws or which calls succeed is the same on both devices, so that any
scene one device accepts the other accepts and draws identically. Only the caps that
describe the device type differ, and they are listed in `DEVICE_TYPE_CAPS` (the REF-vs-HAL
caps test allows exactly those differences). The runtime validates against these numbers
(stream counts, clip planes, MRT slots, primitive counts, shader versions), and REF reads
MaxPointSize from here, so a cap is a promise both devices keep.

Choices where the table left room, and why:
- REF reports D3DDEVCAPS_HWTRANSFORMANDLIGHT (DevCaps 0x1BFF0, the table's 0xBFF0 plus that
  bit): CreateDevice refuses D3DCREATE_HARDWARE_VERTEXPROCESSING without it, and a program
  written for HAL with hardware vertex processing must run unchanged on REF. Only HAL
  reports PUREDEVICE and HWRASTERIZATION (REF is a software rasterizer, as d3dref9 is).
- Multisampling: only D3DMULTISAMPLE_NONE exists, so no MULTISAMPLE_TOGGLE raster cap.
- No patches (RTPATCHES/NPATCHES clear, MaxNpatchTessellationLevel 0).
- MaxUserClipPlanes is 8 on both: the top of the table's HAL range 6-8, as SM3 GPUs report
  it (spec §11.7: HAL a typical SM3 GPU, REF the highest limits; the caps must agree).
  D3DCLIPSTATUS9 has bits for planes 0-5 only, so planes 6 and 7 clip but leave no status.
- Shader versions are 3.0: shader *objects* and their constants are implemented and
  validated by the runtime; a draw that would execute a shader raises NotImplementedD3DError
  (see `runtime/draw_validation.py`), so nothing renders wrongly.
- Vertex shader float constants: 256 with hardware vertex processing, 8192 with software
  vertex processing. A device created with D3DCREATE_SOFTWARE_VERTEXPROCESSING reports
  8192 in its own GetDeviceCaps; IDirect3D9.GetDeviceCaps and a MIXED device report 256,
  yet a MIXED device accepts 8192 in either mode (Windows, per Wine's
  test_vertex_shader_constant).
"""

from __future__ import annotations

from .constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF
from .errors import InvalidCallError

#: Vertex shader float constant registers with hardware / software vertex processing (spec §2).
HARDWARE_VP_VS_CONSTANTS = 256
SOFTWARE_VP_VS_CONSTANTS = 8192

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
    MaxUserClipPlanes=8,
    MaxVertexBlendMatrices=4,
    MaxVertexBlendMatrixIndex=255,
    MaxPointSize=256.0,
    MaxPrimitiveCount=0x555555,
    MaxVertexIndex=0xFFFFFF,
    MaxStreams=16,
    MaxStreamStride=508,
    VertexShaderVersion=0xFFFE0300,
    MaxVertexShaderConst=HARDWARE_VP_VS_CONSTANTS,
    PixelShaderVersion=0xFFFF0300,
    PixelShader1xMaxValue=8.0,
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
    MaxTextureWidth=8192,
    MaxTextureHeight=8192,
    MaxVolumeExtent=2048,
    MaxTextureAspectRatio=8192,
    FVFCaps=0x100008,                # PSIZE | 8 texture coordinate sets
)

#: D3DDEVCAPS_HWTRANSFORMANDLIGHT, HWRASTERIZATION and PUREDEVICE: the DevCaps bits that
#: describe the device type.
DEVICE_TYPE_DEVCAPS_BITS = 0x10000 | 0x80000 | 0x100000

#: The D3DCAPS9 fields that may differ between REF and HAL (the device type itself, and the
#: DevCaps bits of DEVICE_TYPE_DEVCAPS_BITS); every other field is equal on both.
DEVICE_TYPE_CAPS = ("DeviceType", "DevCaps")

_PROFILES = {
    D3DDEVTYPE_REF: dict(
        DevCaps=0x1BFF0,             # 0xBFF0 | HWTRANSFORMANDLIGHT
    ),
    D3DDEVTYPE_HAL: dict(
        DevCaps=0x19BFF0,            # 0xBFF0 | HWTRANSFORMANDLIGHT | HWRASTERIZATION | PUREDEVICE
    ),
}

_D3DCREATE_SOFTWARE_VERTEXPROCESSING = 0x20


def device_caps(devtype: int, behavior_flags: int = 0):
    """A fresh D3DCAPS9 for `devtype` (D3DDEVTYPE_REF or D3DDEVTYPE_HAL); `behavior_flags`
    are a device's CreateDevice flags (with D3DCREATE_SOFTWARE_VERTEXPROCESSING the
    software vertex pipeline's constant count is reported), 0 for IDirect3D9.GetDeviceCaps.

    Each call returns a new structure, so a caller may modify its copy.
    """
    from .structs import D3DCAPS9, D3DPSHADERCAPS2_0, D3DVSHADERCAPS2_0

    if devtype not in _PROFILES:
        raise InvalidCallError(f"device_caps: DeviceType {devtype} has no capability profile "
                               f"(only D3DDEVTYPE_HAL 1 and D3DDEVTYPE_REF 2 exist)")
    fields = dict(_COMMON)
    fields.update(_PROFILES[devtype])
    if behavior_flags & _D3DCREATE_SOFTWARE_VERTEXPROCESSING:
        fields["MaxVertexShaderConst"] = SOFTWARE_VP_VS_CONSTANTS
    return D3DCAPS9(
        DeviceType=devtype,
        VS20Caps=D3DVSHADERCAPS2_0(Caps=1, DynamicFlowControlDepth=24, NumTemps=32,
                                   StaticFlowControlDepth=4),
        PS20Caps=D3DPSHADERCAPS2_0(Caps=0x1F, DynamicFlowControlDepth=24, NumTemps=32,
                                   StaticFlowControlDepth=4, NumInstructionSlots=512),
        **fields)


__all__ = ["device_caps", "DEVICE_TYPE_CAPS", "DEVICE_TYPE_DEVCAPS_BITS",
           "HARDWARE_VP_VS_CONSTANTS", "SOFTWARE_VP_VS_CONSTANTS"]
