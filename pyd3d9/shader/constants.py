"""The application's shader constants as one immutable value shared by both devices.

The runtime builds a :class:`ShaderConstants` from the Set*ShaderConstantF/I/B registers
when a draw is snapshotted; REF's interpreter and HAL's translated shaders read it. The
register rules (what reads beyond the arrays give, def/defi/defb overriding) are
docs/pipeline-contract.md §16.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidCallError

__all__ = ["ShaderConstants"]


def _vec(values):
    v = tuple(np.float32(x) for x in values)
    if len(v) != 4:
        raise InvalidCallError(f"shader register values need 4 components, got {len(v)}")
    return v


@dataclass(frozen=True)
class ShaderConstants:
    """The application's constants: ``f`` float 4-vectors, ``i`` int 4-vectors, ``b`` bools.

    Index k of each sequence is register c#k / i#k / b#k; registers beyond a sequence read
    0. A program's def/defi/defb override these for that program. The values are converted
    once, here (float32 / int / bool), so one object can serve every vertex of a draw.
    """
    f: tuple = ()
    i: tuple = ()
    b: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "f", tuple(_vec(v) for v in self.f))
        object.__setattr__(self, "i", tuple(tuple(int(x) for x in v) for v in self.i))
        object.__setattr__(self, "b", tuple(bool(v) for v in self.b))
