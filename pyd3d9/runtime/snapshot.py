"""Building the immutable StateSnapshot a draw hands to a backend from the DeviceState.

The snapshot holds no COM object (DESIGN §1: a backend knows nothing of COM): textures
become their TextureMemory, lights and the material become plain numbers. Arrays are
read-only copies, so later Set* calls cannot change a packet already handed over.

Shaders: drawing with a shader is refused until the shader issue lands (`draw_validation.py`), so the
snapshot's `vertex_shader` / `pixel_shader` are always None for now; they will hold the
decoded programs.
"""

from __future__ import annotations

import numpy as np

from ..state import DeviceState, LightSnapshot, StateSnapshot

__all__ = ["build_snapshot"]


def _frozen(a: np.ndarray) -> np.ndarray:
    c = np.array(a, copy=True)
    c.flags.writeable = False
    return c


def _rgba(c) -> tuple:
    return (float(c.r), float(c.g), float(c.b), float(c.a))


def _xyz(v) -> tuple:
    return (float(v.x), float(v.y), float(v.z))


def _material(m) -> tuple:
    if m is None:
        zero = (0.0, 0.0, 0.0, 0.0)
        return (zero, zero, zero, zero, 0.0)
    return (_rgba(m.Diffuse), _rgba(m.Ambient), _rgba(m.Specular), _rgba(m.Emissive), float(m.Power))


def _lights(state: DeviceState) -> tuple:
    out = []
    for index in sorted(state.lights):
        if not state.light_enable.get(index, False):
            continue
        L = state.lights[index]
        out.append(LightSnapshot(
            index=index, Type=int(L.Type), Diffuse=_rgba(L.Diffuse), Specular=_rgba(L.Specular),
            Ambient=_rgba(L.Ambient), Position=_xyz(L.Position), Direction=_xyz(L.Direction),
            Range=float(L.Range), Falloff=float(L.Falloff), Attenuation0=float(L.Attenuation0),
            Attenuation1=float(L.Attenuation1), Attenuation2=float(L.Attenuation2),
            Theta=float(L.Theta), Phi=float(L.Phi)))
    return tuple(out)


def build_snapshot(state: DeviceState) -> StateSnapshot:
    """The frozen state of one draw (see the module docstring)."""
    return StateSnapshot(
        rs=_frozen(state.rs), tss=_frozen(state.tss), ss=_frozen(state.ss),
        world=_frozen(state.world), view=_frozen(state.view), projection=_frozen(state.projection),
        texture_transforms=_frozen(state.texture_transforms),
        viewport=tuple(state.viewport), scissor=tuple(state.scissor),
        clip_planes=_frozen(state.clip_planes), material=_material(state.material),
        lights=_lights(state),
        textures={sampler: tex.memory for sampler, tex in state.textures.items()},
        vertex_shader=None, pixel_shader=None,
        vs_const_f=_frozen(state.vs_const_f), vs_const_i=_frozen(state.vs_const_i),
        vs_const_b=_frozen(state.vs_const_b), ps_const_f=_frozen(state.ps_const_f),
        ps_const_i=_frozen(state.ps_const_i), ps_const_b=_frozen(state.ps_const_b))
