"""IDirect3DStateBlock9, and which states each D3DSTATEBLOCKTYPE captures.

A state block is a dict of (kind, key) → value in the vocabulary of
`state_routing.STATE_KINDS` ("rs", "tss", "ss", "xform", "viewport", "scissor", "clip", "material",
"light", "light_enable", "texture", "vdecl", "stream", "freq", "indices", "vs", "ps", the
constant kinds, "npatch"). Capture re-reads exactly those keys from the device; Apply sets
them through the device's normal path (so an Apply during recording is recorded). Objects
in a block (textures, buffers, declarations, shaders) are held internally like bindings.

The sets follow the D3D9 documentation ("Saving Pixel/Vertex State With a StateBlock"):
- vertex state: the vertex render states, D3DSAMP_DMAPOFFSET, D3DTSS_TEXCOORDINDEX and
  TEXTURETRANSFORMFLAGS, lights and their enables, the vertex shader and its constants, the
  stream frequencies, the vertex declaration / FVF, the N-patch mode;
- pixel state: the pixel render states, every texture-stage state, every sampler state but
  DMAPOFFSET, the pixel shader and its constants;
- all: everything above plus textures, streams, indices, viewport, scissor rect,
  transforms, clip planes and material.
The documentation says only FOGSTART/FOGEND/FOGDENSITY, TEXCOORDINDEX and
TEXTURETRANSFORMFLAGS belong to both sets; where its two tables contradict that (LOCALVIEWER
and the four *MATERIALSOURCE states appear in both), they are taken as vertex state only.
NORMALIZENORMALS, listed in neither table, is vertex state (it only affects vertex lighting).
"""

from __future__ import annotations

from ..com import DeviceChild
from ..errors import D3D_OK, InvalidCallError
from ..state import STAGE_COUNT, VALID_RENDER_STATES
from .device_states import TRANSFORM_IDS, VALID_SAMPLER_STATES, VALID_STAGE_STATES

__all__ = ["IDirect3DStateBlock9", "StateRecording", "PIXEL_RENDER_STATES",
           "VERTEX_RENDER_STATES", "state_keys"]

PIXEL_RENDER_STATES = frozenset(
    [7, 29, 8, 9, 14, 15, 16, 19, 20, 23, 24, 25, 26, 36, 37, 38, 27, 195, 52, 53, 54, 55, 56, 57,
     58, 59, 60] + list(range(128, 136)) + list(range(198, 206))
    + [168, 171, 174, 175, 176, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 206, 207, 208, 209])
VERTEX_RENDER_STATES = frozenset(
    [22, 34, 35, 36, 37, 38, 48, 139, 141, 140, 136, 137, 142, 143, 148, 147, 145, 146, 151, 152,
     154, 155, 156, 157, 158, 159, 160, 161, 162, 163, 166, 167, 170, 172, 173, 178, 179, 180,
     181, 182, 183, 184])
_SAMPLERS = list(range(16)) + list(range(256, 261))
_LIGHT_KINDS = ("light", "light_enable")   # None there: the light did not exist
_OBJECT_KINDS = {"texture": lambda v: (v,), "indices": lambda v: (v,), "vs": lambda v: (v,),
                 "ps": lambda v: (v,), "vdecl": lambda v: (v[0],), "stream": lambda v: (v[0],)}


def _objects(kind: str, value):
    extract = _OBJECT_KINDS.get(kind)
    if extract is None or value is None:
        return ()
    return tuple(o for o in extract(value) if o is not None)


def state_keys(device, sbt: int) -> list:
    """The (kind, key) pairs a D3DSBT_ALL (1), PIXELSTATE (2) or VERTEXSTATE (3) block captures."""
    keys = []
    if sbt == 1:
        keys += [("rs", s) for s in sorted(VALID_RENDER_STATES)]
    else:
        chosen = PIXEL_RENDER_STATES if sbt == 2 else VERTEX_RENDER_STATES
        keys += [("rs", s) for s in sorted(chosen & VALID_RENDER_STATES)]
    for stage in range(STAGE_COUNT):
        for t in sorted(VALID_STAGE_STATES):
            if sbt != 3 or t in (11, 24):
                keys.append(("tss", (stage, t)))
    for sampler in _SAMPLERS:
        for t in sorted(VALID_SAMPLER_STATES):
            if sbt == 1 or (sbt == 2) == (t != 13):
                keys.append(("ss", (sampler, t)))
    shader_sets = {1: ("vs", "ps"), 2: ("ps",), 3: ("vs",)}[sbt]
    for prefix in shader_sets:
        keys.append((prefix, 0))
        for kind in (prefix + "f", prefix + "i", prefix + "b"):
            keys += [(kind, r) for r in range(device._const_limit(kind))]
    if sbt in (1, 3):
        for index in sorted(device._state.lights):
            keys += [("light", index), ("light_enable", index)]
        keys += [("freq", n) for n in range(device._caps.MaxStreams)]
        keys += [("vdecl", 0), ("npatch", 0)]
    if sbt == 1:
        keys += [("texture", s) for s in _SAMPLERS]
        keys += [("stream", n) for n in range(device._caps.MaxStreams)]
        keys += [("indices", 0), ("viewport", 0), ("scissor", 0), ("material", 0)]
        keys += [("xform", t) for t in sorted(TRANSFORM_IDS)]
        keys += [("clip", i) for i in range(device._caps.MaxUserClipPlanes)]
    return keys


class StateRecording:
    """The values of a state block (or of a BeginStateBlock recording), holding their objects."""

    def __init__(self, device):
        self._device = device
        self.values: dict = {}

    def record(self, kind: str, key, value) -> None:
        old = self.values.get((kind, key))
        for obj in _objects(kind, value):
            self._device._hold(obj)
        self.values[(kind, key)] = value
        for obj in _objects(kind, old):
            self._device._unhold(obj)

    def recorded(self, kind: str, key):
        """The value recorded for (kind, key), or None."""
        return self.values.get((kind, key))

    def capture(self, keys) -> None:
        for kind, key in keys:
            self.record(kind, key, self._device._read(kind, key))

    def drop(self) -> None:
        """Let go of every object the values hold."""
        values, self.values = self.values, {}
        for (kind, _key), value in values.items():
            for obj in _objects(kind, value):
                self._device._unhold(obj)


class IDirect3DStateBlock9(DeviceChild):
    """A saved set of device states: Capture re-reads them, Apply sets them."""

    _interfaces = ("IDirect3DStateBlock9",)

    def __init__(self, device, recording: StateRecording, sbt: int | None = None):
        super().__init__(device)
        self._recording = recording
        self._sbt = sbt       # D3DSBT_ type of a predefined block, None for a recorded one

    def GetDevice(self):
        """Get the device of the state block.

        HRESULT GetDevice(IDirect3DDevice9** ppDevice);

        Python: the out-parameter ppDevice is the return value (AddRef'd).
        """
        self._device.AddRef()
        return self._device

    def Capture(self):
        """Update the block with the device's current values of its states.

        HRESULT Capture();

        Python: returns D3D_OK.

        Re-read the states this block holds from the device. A recorded block captures only
        what was recorded; an ALL or VERTEXSTATE block also picks up lights created since.
        """
        if self._device._recording is not None:
            raise InvalidCallError("IDirect3DStateBlock9.Capture: not allowed while a state block "
                                   "is being recorded")
        keys = list(self._recording.values)
        if self._sbt is not None:
            keys += [k for k in state_keys(self._device, self._sbt) if k not in self._recording.values]
        self._recording.capture(keys)
        return D3D_OK

    def Apply(self):
        """Set the block's states on the device.

        HRESULT Apply();

        Python: returns D3D_OK.

        Set every state of the block on the device (recorded if a recording is active).
        Lights that did not exist when the block was captured are skipped.
        """
        for (kind, key), value in list(self._recording.values.items()):
            if value is not None or kind not in _LIGHT_KINDS:   # a None binding unbinds
                self._device._set(kind, key, value)
        return D3D_OK

    def _free(self) -> None:
        self._recording.drop()
        super()._free()

    def _describe_leak(self) -> str:
        return f"IDirect3DStateBlock9 ({len(self._recording.values)} states, refcount {self._refcount})"
