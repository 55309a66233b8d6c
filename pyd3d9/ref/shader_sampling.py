"""The sampler callback REF's shader interpreter calls for texld and friends (contract §17).

`ShaderSampler(snapshot, slots)` binds a program's sampler registers to the draw's textures
once per draw; calling it as `sample(register, coord, ddx, ddy, bias, lod)` (the signature
`shader_vm.run_quad` / `run_vertex` expect) runs contract §12's sampler — the same
`sampler.sample` the texture stages use — on the first 2 components (2D textures) or 3
(cube and volume) of the coordinate and its derivatives. An unbound sampler reads
(0, 0, 0, 1) (spec §12.4).
"""

from __future__ import annotations

import numpy as np

from ..state import StateSnapshot
from .sampler import read_states, sample
from .texture_stages import TEXELS

F32 = np.float32
_UNBOUND = (F32(0), F32(0), F32(0), F32(1))


class ShaderSampler:
    """The textures of a program's sampler registers, decoded once per draw."""

    def __init__(self, state: StateSnapshot, slots: dict):
        """`slots` maps a sampler register k to (D3D sampler number, sampler-state row)."""
        self.units = {}
        for k, (number, slot) in slots.items():
            memory = state.textures.get(number)
            if memory is None:
                continue
            ss = state.ss[slot]
            image = TEXELS.for_sampler(memory, ss, state.palette)
            self.units[k] = (image, read_states(ss), 2 if image.kind == "2d" else 3)

    def __call__(self, register: int, coord, ddx, ddy, bias, lod):
        unit = self.units.get(register)
        if unit is None:
            return _UNBOUND
        image, states, n = unit
        return sample(image, states, tuple(coord[:n]),
                      None if ddx is None else tuple(ddx[:n]),
                      None if ddy is None else tuple(ddy[:n]), bias, lod)
