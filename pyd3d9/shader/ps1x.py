"""What ps_1_x programs read besides their registers: the texture-stage states of the draw
and the register ranges (contract §16.1). Data both devices' ps_1_x implementations take."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import (D3DTSS_BUMPENVLOFFSET, D3DTSS_BUMPENVLSCALE, D3DTSS_BUMPENVMAT00,
                         D3DTSS_BUMPENVMAT01, D3DTSS_BUMPENVMAT10, D3DTSS_BUMPENVMAT11,
                         D3DTSS_TEXTURETRANSFORMFLAGS)
from ..errors import InvalidCallError

__all__ = ["StageInputs", "stage_inputs", "MAX_VALUE", "CONSTANT_RANGE"]

F = np.float32
#: caps.PixelShader1xMaxValue of both devices: r# and t# hold [−8, 8].
MAX_VALUE = F(8.0)
#: c# registers of ps_1_x hold [−1, 1] (spec §12.13), def constants included.
CONSTANT_RANGE = F(1.0)


@dataclass(frozen=True)
class StageInputs:
    """The states of one texture stage that ps_1_x instructions read (defaults: D3D's).

    ``bump_env_mat`` is (D3DTSS_BUMPENVMAT00, 01, 10, 11) as floats, ``bump_env_lscale`` /
    ``bump_env_loffset`` D3DTSS_BUMPENVLSCALE / BUMPENVLOFFSET, ``texture_transform_flags``
    D3DTSS_TEXTURETRANSFORMFLAGS (its D3DTTFF_PROJECTED bit and COUNT matter here).
    """
    bump_env_mat: tuple = (0.0, 0.0, 0.0, 0.0)
    bump_env_lscale: float = 0.0
    bump_env_loffset: float = 0.0
    texture_transform_flags: int = 0

    def __post_init__(self):
        if len(self.bump_env_mat) != 4:
            raise InvalidCallError("StageInputs.bump_env_mat holds BUMPENVMAT00, 01, 10, 11: "
                                   f"4 values, got {len(self.bump_env_mat)}")
        object.__setattr__(self, "bump_env_mat", tuple(F(x) for x in self.bump_env_mat))
        object.__setattr__(self, "bump_env_lscale", F(self.bump_env_lscale))
        object.__setattr__(self, "bump_env_loffset", F(self.bump_env_loffset))
        object.__setattr__(self, "texture_transform_flags", int(self.texture_transform_flags))

    @classmethod
    def from_states(cls, row) -> "StageInputs":
        """From one stage's texture-stage states as stored (``row[D3DTSS_x]`` the DWORD that
        SetTextureStageState was given; the float states are their IEEE bit patterns)."""
        def real(state):
            return np.array([int(row[state]) & 0xFFFFFFFF], np.uint32).view(np.float32)[0]
        return cls(tuple(real(k) for k in (D3DTSS_BUMPENVMAT00, D3DTSS_BUMPENVMAT01,
                                           D3DTSS_BUMPENVMAT10, D3DTSS_BUMPENVMAT11)),
                   real(D3DTSS_BUMPENVLSCALE), real(D3DTSS_BUMPENVLOFFSET),
                   int(row[D3DTSS_TEXTURETRANSFORMFLAGS]))


def stage_inputs(tss) -> tuple:
    """The `StageInputs` of every texture stage of a draw (`tss`: the snapshot's stored
    texture-stage states, one row per stage), as a ps_1_x draw hands them to the program."""
    return tuple(StageInputs.from_states(row) for row in tss)
