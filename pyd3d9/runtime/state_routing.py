"""The device-state vocabulary as one table, and the routing every Set* goes through.

`STATE_KINDS` maps each state kind ("rs", "xform", "texture", …: the names state blocks
store, see `stateblock9`) to its reader, its writer and the parts of the draw cache a
write makes stale (`draw_cache`). The readers and writers are the `_r_*` / `_w_*` methods of
`device_states` and `device_bindings`; keys are the kind's index (a render-state id, a
(stage, type) pair, a register number, 0 for single states).

Routing: while a state block is being recorded (BeginStateBlock) `_set` puts the value only
into the recording (spec §1, Wine); otherwise `_write` stores it on the device. `_read` is
what state blocks capture with; `_write` is also what Apply, Reset's unbinding and
SetRenderTarget's viewport reset use, so every change of device state passes through it and
marks the draw cache stale.

Depends on (other mixins of IDirect3DDevice9): `_recording` (device_states), `_draw_cache`
(device_targets makes it with the state), the `_r_*` / `_w_*` methods named in the table
(device_states, device_bindings, device_palettes).
"""

from __future__ import annotations

from typing import Callable, NamedTuple

from ..com import ComMeta
from .device_bindings import DeviceBindingsMixin as B
from .device_palettes import DevicePalettesMixin as P
from .device_states import DeviceStatesMixin as S
from ..varyings import TEXCOORD_TSS
from .draw_cache import transform_parts

__all__ = ["StateKind", "STATE_KINDS", "DeviceStateRoutingMixin"]


class StateKind(NamedTuple):
    """How one kind of state is read and written, and what a write makes stale."""

    read: Callable                    # (device, key) -> value
    write: Callable                   # (device, key, value) -> None
    stale: Callable                   # key -> the draw-cache parts a write changes


def _parts(*names: str) -> Callable:
    return lambda _key: names


def _tss_parts(key) -> tuple:
    """A stage state's parts: the varying layout too for the states it reads (COLOROP ends
    the cascade, TEXCOORDINDEX and TEXTURETRANSFORMFLAGS shape the texture coordinates)."""
    if key[1] in TEXCOORD_TSS:
        return ("tss", "features", "layout")
    return ("tss", "features")


def _const(kind: str, part: str) -> StateKind:
    return StateKind(lambda dev, reg: dev._r_const(kind, reg),
                     lambda dev, reg, value: dev._w_const(kind, reg, value), _parts(part))


STATE_KINDS: dict[str, StateKind] = {
    "rs": StateKind(S._r_rs, S._w_rs, _parts("rs", "features", "layout")),
    "tss": StateKind(S._r_tss, S._w_tss, _tss_parts),
    "ss": StateKind(S._r_ss, S._w_ss, _parts("ss")),
    "xform": StateKind(S._r_xform, S._w_xform, transform_parts),
    "viewport": StateKind(S._r_viewport, S._w_viewport, _parts("viewport")),
    "scissor": StateKind(S._r_scissor, S._w_scissor, _parts("scissor")),
    "clip": StateKind(S._r_clip, S._w_clip, _parts("clip_planes")),
    "material": StateKind(S._r_material, S._w_material, _parts("material")),
    "light": StateKind(S._r_light, S._w_light, _parts("lights")),
    "light_enable": StateKind(S._r_light_enable, S._w_light_enable, _parts("lights")),
    "npatch": StateKind(S._r_npatch, S._w_npatch, _parts()),
    "texture": StateKind(B._r_texture, B._w_texture, _parts("textures", "features", "autogen")),
    "vdecl": StateKind(B._r_vdecl, B._w_vdecl, _parts("vertex_input", "features", "layout")),
    "stream": StateKind(B._r_stream, B._w_stream, _parts()),
    "freq": StateKind(B._r_freq, B._w_freq, _parts()),
    "indices": StateKind(B._r_indices, B._w_indices, _parts()),
    "vs": StateKind(B._r_vs, B._w_vs, _parts("vs", "features", "layout")),
    "ps": StateKind(B._r_ps, B._w_ps, _parts("ps", "features", "layout")),
    "vsf": _const("vsf", "vs"), "vsi": _const("vsi", "vs"),
    "vsb": _const("vsb", "vs"), "psf": _const("psf", "ps"),
    "psi": _const("psi", "ps"), "psb": _const("psb", "ps"),
    "palette": StateKind(P._r_palette, P._w_palette, _parts("palette")),
    "current_palette": StateKind(P._r_current_palette, P._w_current_palette, _parts("palette")),
}


class DeviceStateRoutingMixin(metaclass=ComMeta):
    """`_set` / `_write` / `_read` of IDirect3DDevice9 (see the module docstring)."""

    def _set(self, kind: str, key, value) -> None:
        if self._recording is not None:
            self._recording.record(kind, key, value)
        else:
            self._write(kind, key, value)

    def _write(self, kind: str, key, value) -> None:
        entry = STATE_KINDS[kind]
        entry.write(self, key, value)
        self._draw_cache.stale(entry.stale(key))

    def _read(self, kind: str, key):
        return STATE_KINDS[kind].read(self, key)
