"""The fixed-function pixel stage (spec §7 steps 2–3; pipeline contract §7).

This issue has no texturing: the stage colour is the interpolated diffuse, and
SPECULARENABLE adds the interpolated specular, `rgb = sat(rgb + specular.rgb)` with alpha
from the diffuse. Texture stages (spec §7 "Texture stages 0–7") and fog come later here.
"""

from __future__ import annotations

from .vertex import sat


class PixelStage:
    """`shade(attrs) -> (r, g, b, a)` for one fragment's interpolated attributes."""

    def __init__(self, specular_enable: bool):
        self.specular_enable = specular_enable

    def shade(self, attrs) -> tuple:
        r, g, b, a = attrs[0], attrs[1], attrs[2], attrs[3]
        if self.specular_enable:
            r = sat(r + attrs[4])
            g = sat(g + attrs[5])
            b = sat(b + attrs[6])
        return r, g, b, a
