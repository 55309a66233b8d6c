"""Device state with D3D9's defaults, and the frozen snapshot a draw hands to a backend.

This is shared *data* (DESIGN.md §2): the runtime records state here, both backends read
the snapshot. Nothing in this module draws.

Render, sampler and texture-stage states are stored as DWORDs (uint32), exactly as the
application set them; float states hold their IEEE bit pattern (spec §8, DESIGN §3).
Ids are the header values (spec §8.1–8.3); the numbers are written out here, next to
their C names, because this table *is* the default list of the spec.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

import numpy as np

RENDER_STATE_COUNT = 256
STAGE_COUNT = 8
STAGE_STATE_COUNT = 33
# Sampler slots: 0-15 pixel samplers, then D3DDMAPSAMPLER (256) and the four vertex
# samplers D3DVERTEXTEXTURESAMPLER0-3 (257-260) packed after them.
SAMPLER_SLOTS = 21
SAMPLER_STATE_COUNT = 14
WORLD_MATRIX_COUNT = 256
MAX_CLIP_PLANES = 8
MAX_RENDER_TARGETS = 4
MAX_STREAMS = 16
VS_CONST_F = 256
PS_CONST_F = 224
CONST_I = 16
CONST_B = 16


def _f(x: float) -> int:
    return struct.unpack("<I", struct.pack("<f", x))[0]


def sampler_slot(sampler: int) -> int | None:
    """Map a D3D9 sampler number (0-15, 256-260) to a row of the sampler-state table."""
    if 0 <= sampler < 16:
        return sampler
    if 256 <= sampler <= 260:
        return 16 + sampler - 256
    return None


# Render-state ids that D3D9 defines (spec §8.1); Set on any other id is ignored.
VALID_RENDER_STATES = frozenset(
    [7, 8, 9, 14, 15, 16, 19, 20, 22, 23, 24, 25, 26, 27, 28, 29, 34, 35, 36, 37, 38, 48]
    + list(range(52, 61)) + list(range(128, 137)) + [137, 139, 140, 141, 142, 143]
    + [145, 146, 147, 148, 151, 152, 154, 155, 156, 157, 158, 159, 160, 161, 162, 163, 165]
    + [166, 167, 168, 170, 171, 172, 173, 174, 175, 176, 178, 179, 180, 181, 182, 183, 184]
    + [185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195]
    + list(range(198, 210))
)


def default_render_states(max_point_size: float, auto_depth: bool) -> np.ndarray:
    """The render-state table of a freshly created or reset device (spec §8.1)."""
    rs = np.zeros(RENDER_STATE_COUNT, dtype=np.uint32)
    defaults = {
        7: 1 if auto_depth else 0,  # ZENABLE follows EnableAutoDepthStencil
        8: 3,            # FILLMODE = SOLID
        9: 2,            # SHADEMODE = GOURAUD
        14: 1,           # ZWRITEENABLE
        16: 1,           # LASTPIXEL
        19: 2,           # SRCBLEND = ONE
        20: 1,           # DESTBLEND = ZERO
        22: 3,           # CULLMODE = CCW
        23: 4,           # ZFUNC = LESSEQUAL
        25: 8,           # ALPHAFUNC = ALWAYS
        37: _f(1.0),     # FOGEND
        38: _f(1.0),     # FOGDENSITY
        53: 1, 54: 1, 55: 1,  # STENCILFAIL / ZFAIL / PASS = KEEP
        56: 8,           # STENCILFUNC = ALWAYS
        58: 0xFFFFFFFF,  # STENCILMASK
        59: 0xFFFFFFFF,  # STENCILWRITEMASK
        60: 0xFFFFFFFF,  # TEXTUREFACTOR
        136: 1,          # CLIPPING
        137: 1,          # LIGHTING
        141: 1,          # COLORVERTEX
        142: 1,          # LOCALVIEWER (spec §11.1, §12.2)
        145: 1,          # DIFFUSEMATERIALSOURCE = COLOR1
        146: 2,          # SPECULARMATERIALSOURCE = COLOR2
        154: _f(1.0),    # POINTSIZE (spec §11.3)
        155: _f(1.0),    # POINTSIZE_MIN
        158: _f(1.0),    # POINTSCALE_A
        161: 1,          # MULTISAMPLEANTIALIAS
        162: 0xFFFFFFFF,  # MULTISAMPLEMASK
        166: _f(max_point_size),  # POINTSIZE_MAX = caps.MaxPointSize
        168: 0xF,        # COLORWRITEENABLE
        171: 1,          # BLENDOP = ADD
        172: 3,          # POSITIONDEGREE = CUBIC
        173: 1,          # NORMALDEGREE = LINEAR
        178: _f(1.0),    # MINTESSELLATIONLEVEL
        179: _f(1.0),    # MAXTESSELLATIONLEVEL
        182: _f(1.0),    # ADAPTIVETESS_Z
        186: 1, 187: 1, 188: 1,  # CCW_STENCILFAIL / ZFAIL / PASS = KEEP
        189: 8,          # CCW_STENCILFUNC = ALWAYS
        190: 0xF, 191: 0xF, 192: 0xF,  # COLORWRITEENABLE1-3
        193: 0xFFFFFFFF,  # BLENDFACTOR
        207: 2,          # SRCBLENDALPHA = ONE
        208: 1,          # DESTBLENDALPHA = ZERO
        209: 1,          # BLENDOPALPHA = ADD
    }
    for k, v in defaults.items():
        rs[k] = v
    return rs


def default_stage_states() -> np.ndarray:
    """Texture-stage states, rows = stages 0-7, columns = D3DTSS ids (spec §8.3)."""
    tss = np.zeros((STAGE_COUNT, STAGE_STATE_COUNT), dtype=np.uint32)
    for s in range(STAGE_COUNT):
        tss[s, 1] = 4 if s == 0 else 1   # COLOROP: MODULATE on stage 0, else DISABLE
        tss[s, 2] = 2                    # COLORARG1 = TEXTURE
        tss[s, 3] = 1                    # COLORARG2 = CURRENT
        tss[s, 4] = 2 if s == 0 else 1   # ALPHAOP: SELECTARG1 on stage 0, else DISABLE
        tss[s, 5] = 2                    # ALPHAARG1 = TEXTURE
        tss[s, 6] = 1                    # ALPHAARG2 = CURRENT
        tss[s, 11] = s                   # TEXCOORDINDEX
        tss[s, 26] = 1                   # COLORARG0 = CURRENT
        tss[s, 27] = 1                   # ALPHAARG0 = CURRENT
        tss[s, 28] = 1                   # RESULTARG = CURRENT
    return tss


def default_sampler_states() -> np.ndarray:
    """Sampler states, rows = sampler slots (see `sampler_slot`), columns = D3DSAMP ids."""
    ss = np.zeros((SAMPLER_SLOTS, SAMPLER_STATE_COUNT), dtype=np.uint32)
    ss[:, 1] = ss[:, 2] = ss[:, 3] = 1   # ADDRESSU/V/W = WRAP
    ss[:, 5] = 1                         # MAGFILTER = POINT
    ss[:, 6] = 1                         # MINFILTER = POINT
    ss[:, 10] = 1                        # MAXANISOTROPY
    return ss


def _identity() -> np.ndarray:
    return np.eye(4, dtype=np.float32)


@dataclass(eq=False)
class DeviceState:
    """Everything a state block can capture, with D3D9's defaults.

    Transforms are float32 (4,4) arrays, row-major, row vectors (`v' = v·M`).
    `viewport` is (X, Y, Width, Height, MinZ, MaxZ); `scissor` is (left, top, right, bottom).
    Bindings (`textures`, `streams`, `indices`, shaders, declaration) hold runtime objects;
    the snapshot replaces them with their memory.
    """

    rs: np.ndarray
    tss: np.ndarray = field(default_factory=default_stage_states)
    ss: np.ndarray = field(default_factory=default_sampler_states)
    world: np.ndarray = field(default_factory=lambda: np.tile(_identity(), (WORLD_MATRIX_COUNT, 1, 1)))
    view: np.ndarray = field(default_factory=_identity)
    projection: np.ndarray = field(default_factory=_identity)
    texture_transforms: np.ndarray = field(default_factory=lambda: np.tile(_identity(), (STAGE_COUNT, 1, 1)))
    viewport: tuple = (0, 0, 0, 0, 0.0, 1.0)
    scissor: tuple = (0, 0, 0, 0)
    clip_planes: np.ndarray = field(default_factory=lambda: np.zeros((MAX_CLIP_PLANES, 4), np.float32))
    material: object = None          # D3DMATERIAL9 (zero by default)
    lights: dict = field(default_factory=dict)         # index -> D3DLIGHT9
    light_enable: dict = field(default_factory=dict)   # index -> bool
    textures: dict = field(default_factory=dict)       # sampler number -> texture object
    fvf: int = 0
    vertex_declaration: object = None
    streams: list = field(default_factory=lambda: [None] * MAX_STREAMS)   # (vb, offset, stride) or None
    stream_strides: list = field(default_factory=lambda: [0] * MAX_STREAMS)
    stream_offsets: list = field(default_factory=lambda: [0] * MAX_STREAMS)  # kept when unbound
    stream_freq: list = field(default_factory=lambda: [1] * MAX_STREAMS)
    indices: object = None
    vertex_shader: object = None
    pixel_shader: object = None
    vs_const_f: np.ndarray = field(default_factory=lambda: np.zeros((VS_CONST_F, 4), np.float32))
    vs_const_i: np.ndarray = field(default_factory=lambda: np.zeros((CONST_I, 4), np.int32))
    vs_const_b: np.ndarray = field(default_factory=lambda: np.zeros(CONST_B, np.int32))
    ps_const_f: np.ndarray = field(default_factory=lambda: np.zeros((PS_CONST_F, 4), np.float32))
    ps_const_i: np.ndarray = field(default_factory=lambda: np.zeros((CONST_I, 4), np.int32))
    ps_const_b: np.ndarray = field(default_factory=lambda: np.zeros(CONST_B, np.int32))
    npatch_mode: float = 0.0
    # Texture palettes (not state-block state): number -> read-only (256, 4) uint8 entries
    # (peRed, peGreen, peBlue, peFlags) as SetPaletteEntries gave them; a number never set
    # has D3D9's default entries, all 0xFF (`DEFAULT_PALETTE`).
    palettes: dict = field(default_factory=dict)
    current_palette: int = 0


def _default_palette() -> np.ndarray:
    pal = np.full((256, 4), 0xFF, dtype=np.uint8)
    pal.flags.writeable = False
    return pal


#: The entries of a palette never set: every PALETTEENTRY 0xFFFFFFFF (D3D9 documentation,
#: "Texture Palettes").
DEFAULT_PALETTE = _default_palette()


def _frozen(a: np.ndarray) -> np.ndarray:
    c = a.copy()
    c.flags.writeable = False
    return c


@dataclass(frozen=True, eq=False)
class LightSnapshot:
    """One enabled light as plain numbers (D3DLIGHT9 fields, colours as float RGBA)."""

    index: int
    Type: int
    Diffuse: tuple
    Specular: tuple
    Ambient: tuple
    Position: tuple
    Direction: tuple
    Range: float
    Falloff: float
    Attenuation0: float
    Attenuation1: float
    Attenuation2: float
    Theta: float
    Phi: float

    _VECTORS = ("Diffuse", "Specular", "Ambient", "Position", "Direction")

    @classmethod
    def of(cls, index: int = 0, Type: int = 3, **fields) -> "LightSnapshot":
        """A light from the D3DLIGHT9 fields given by keyword, every other field zero (as a
        zeroed D3DLIGHT9), vectors as float tuples and scalars as floats: the form backend
        tests use to build a draw's lights without a device."""
        values = {name: 0.0 for name in ("Range", "Falloff", "Attenuation0", "Attenuation1",
                                          "Attenuation2", "Theta", "Phi")}
        values.update(Diffuse=(0.0,) * 4, Specular=(0.0,) * 4, Ambient=(0.0,) * 4,
                      Position=(0.0,) * 3, Direction=(0.0,) * 3)
        for name, value in fields.items():
            if name not in values:
                raise TypeError(f"LightSnapshot.of: no D3DLIGHT9 field {name!r}")
            values[name] = tuple(map(float, value)) if name in cls._VECTORS else float(value)
        return cls(index=int(index), Type=int(Type), **values)


@dataclass(frozen=True, eq=False)
class StateSnapshot:
    """The immutable state of one draw, as both backends read it.

    Arrays are read-only copies. `textures` maps sampler number -> TextureMemory;
    `palette` is the current texture palette (SetCurrentTexturePalette) as a read-only
    ``(256, 4)`` uint8 array of PALETTEENTRY rows (r, g, b, flags), what P8 / A8P8 texels
    are read through (`pyd3d9.texels`); None only in snapshots built without a device;
    `lights` lists the enabled lights in index order (all of them: the backend applies
    MaxActiveLights); `material` is ((Diffuse), (Ambient), (Specular), (Emissive), Power)
    with colours as float RGBA tuples. `vertex_program` / `pixel_program` are the bound
    shaders' decoded `pyd3d9.shader.Program`s (None: the fixed-function stage), and
    `vs_constants` / `ps_constants` the application's constant registers as a
    `pyd3d9.shader.ShaderConstants`, present only while the matching program is
    (docs/pipeline-contract.md §17).
    """

    rs: np.ndarray
    tss: np.ndarray
    ss: np.ndarray
    world: np.ndarray
    view: np.ndarray
    projection: np.ndarray
    texture_transforms: np.ndarray
    viewport: tuple
    scissor: tuple
    clip_planes: np.ndarray
    material: tuple
    lights: tuple
    textures: dict
    palette: np.ndarray | None = None
    vertex_program: object = None
    pixel_program: object = None
    vs_constants: object = None
    ps_constants: object = None

    def rsf(self, state: int) -> float:
        """A float render state (its DWORD reinterpreted as IEEE float32)."""
        return float(self.rs[state:state + 1].view(np.float32)[0])

    #: Shared by the snapshots one device's draw cache builds while only World matrices
    #: change (`runtime.draw_cache`): two snapshots with the same `lineage` (not None) hold
    #: the very same objects in every field but `world`, so a backend sees in one
    #: comparison that two draws differ in World alone (`hal.deferred.same_state`).  None
    #: in snapshots built otherwise; never part of the state itself.
    lineage: object = field(default=None, repr=False)
