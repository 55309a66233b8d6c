"""Building the immutable StateSnapshot a draw hands to a backend from the DeviceState.

The snapshot holds no COM object (DESIGN §1: a backend knows nothing of COM): textures
become their TextureMemory, lights and the material become plain numbers, the current
texture palette its entries (stored read-only by SetPaletteEntries, so shared). Arrays are
read-only copies, so later Set* calls cannot change a packet already handed over. The
fields come in parts (`SNAPSHOT_BUILDERS`) so that `draw_cache` can rebuild only the parts a
Set* call changed and reuse the others, frozen copies being immutable.

Shaders (docs/pipeline-contract.md §17): `vertex_program` / `pixel_program` are the bound
shader objects' decoded `Program`s (immutable, shared with the shader object), None for the
fixed-function stage. `vs_constants` / `ps_constants` are the Set*ShaderConstantF/I/B
registers as one `ShaderConstants`, built only while the matching program is bound (None
otherwise) and only after a Set* call changed the program or a register (parts "vs" and
"ps"). Trailing all-zero registers are left out: a register beyond the arrays reads 0, so
the value is the same and a draw with few constants set converts few.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..shader.constants import ShaderConstants
from ..state import DEFAULT_PALETTE, DeviceState, LightSnapshot, StateSnapshot

__all__ = ["build_snapshot", "SNAPSHOT_BUILDERS", "frozen_record"]


def frozen_record(cls, values: dict):
    """An instance of the frozen dataclass `cls` holding `values` (every one of its fields),
    made without the generated ``__init__``: that one sets each field through
    ``object.__setattr__`` and costs more than the rest of a small draw's bookkeeping. The
    values are already validated, frozen copies; `cls` must have no ``__post_init__`` and no
    ``__slots__`` (checked once per class)."""
    if cls not in _RECORD_CLASSES:
        if hasattr(cls, "__post_init__") or "__slots__" in cls.__dict__:
            raise TypeError(f"frozen_record: {cls.__name__} needs its __init__")
        _RECORD_CLASSES[cls] = frozenset(f.name for f in dataclasses.fields(cls))
    if values.keys() != _RECORD_CLASSES[cls]:
        raise TypeError(f"frozen_record: {cls.__name__} fields are {sorted(_RECORD_CLASSES[cls])}")
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


_RECORD_CLASSES: dict = {}


def _frozen(a: np.ndarray) -> np.ndarray:
    c = a.copy()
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


def _used(table: np.ndarray) -> np.ndarray:
    """The rows of a register table up to its last nonzero one."""
    rows = table.reshape(len(table), -1)
    nonzero = np.flatnonzero(rows.any(axis=1))
    return table[:nonzero[-1] + 1] if nonzero.size else table[:0]


def _program(prefix: str, shader_field: str, program_field: str):
    """The builder of part "vs" / "ps": the program and, with one bound, its constants."""
    def build(state: DeviceState) -> dict:
        shader = getattr(state, shader_field)
        constants = None
        if shader is not None:
            f, i, b = (_used(getattr(state, f"{prefix}_const_{t}")) for t in "fib")
            constants = ShaderConstants(f=f.tolist(), i=i.tolist(), b=b.tolist())
        return {program_field: None if shader is None else shader.program,
                f"{prefix}_constants": constants}
    return build


#: Snapshot part -> builder of its StateSnapshot fields; `draw_cache` rebuilds a part only
#: after a Set* call touched it.
SNAPSHOT_BUILDERS = {
    "rs": lambda s: {"rs": _frozen(s.rs)},
    "tss": lambda s: {"tss": _frozen(s.tss)},
    "ss": lambda s: {"ss": _frozen(s.ss)},
    "world": lambda s: {"world": _frozen(s.world)},
    "view": lambda s: {"view": _frozen(s.view)},
    "projection": lambda s: {"projection": _frozen(s.projection)},
    "texture_transforms": lambda s: {"texture_transforms": _frozen(s.texture_transforms)},
    "viewport": lambda s: {"viewport": tuple(s.viewport)},
    "scissor": lambda s: {"scissor": tuple(s.scissor)},
    "clip_planes": lambda s: {"clip_planes": _frozen(s.clip_planes)},
    "material": lambda s: {"material": _material(s.material)},
    "lights": lambda s: {"lights": _lights(s)},
    "textures": lambda s: {"textures": {sampler: tex.memory for sampler, tex in s.textures.items()}},
    "vs": _program("vs", "vertex_shader", "vertex_program"),
    "ps": _program("ps", "pixel_shader", "pixel_program"),
    "palette": lambda s: {"palette": s.palettes.get(s.current_palette, DEFAULT_PALETTE)},
}


def build_snapshot(state: DeviceState) -> StateSnapshot:
    """The frozen state of one draw, built whole (see the module docstring; draws use
    `draw_cache.DrawCache.snapshot`, which rebuilds only what changed)."""
    fields: dict = {}
    for build in SNAPSHOT_BUILDERS.values():
        fields.update(build(state))
    return StateSnapshot(**fields)
