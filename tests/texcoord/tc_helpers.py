"""Draw through the runtime on REF or HAL and report what the pixel stage sees.

`capture` runs one DrawPrimitiveUP with a `pixel_stage_override` on the device's backend
that records every row it is given (helper pixels included) and writes opaque white, so
a test can read the texture-coordinate varyings at chosen pixels (contract §14) and check
that the draw reached the render target at all.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import (D3DCULL_NONE, D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A8R8G8B8,
                              D3DPT_TRIANGLELIST, D3DRS_CULLMODE, D3DRS_LIGHTING)
from pyd3d9.testing import HeadlessDevice, draw_up, vertices
from pyd3d9.varyings import TEXCOORD

DEVICES = (D3DDEVTYPE_REF, D3DDEVTYPE_HAL)
F32 = np.float32


class Seen:
    """What one draw's pixel stage saw: its layout, the rows by pixel, the target's RGBA8."""

    def __init__(self, layouts, rows, raw, rgba, all_rows, row_bytes):
        self.layouts = layouts
        self.rows = rows
        self.raw = raw                    # the render target's bytes
        self.rgba = rgba
        self.all_rows = all_rows
        self.row_bytes = row_bytes        # every row's float32 bytes, sorted (NaN-safe)

    @property
    def layout(self):
        assert len(self.layouts) == 1, self.layouts
        return self.layouts[0]

    def coord(self, stage: int, x: int, y: int) -> np.ndarray:
        """The floats of (TEXCOORD, stage) at pixel (x, y)."""
        return self.rows[(x, y)][self.layout.slice(TEXCOORD, stage)]

    def white(self, x: int, y: int) -> bool:
        return bool((self.rgba[y, x] == 255).all())


def white(layout, values):
    """The default colour of `capture`'s pixel stage: opaque white."""
    return np.ones((len(values), 4), dtype=F32)


def capture(devtype: int, fvf: int, verts, setup=None, primitive: int = D3DPT_TRIANGLELIST,
            size: int = 8, fmt: int = D3DFMT_A8R8G8B8, colour=white) -> Seen:
    """Draw `verts` (rows for `pyd3d9.testing.vertices`) with `fvf` after `setup(device)`
    into a `fmt` target; LIGHTING FALSE and CULLMODE NONE first. The pixel stage writes
    `colour(layout, values)`."""
    seen = []

    def stage(layout, values, ddx, ddy):
        seen.append((layout, np.array(values, dtype=F32)))
        return [colour(layout, values)]

    with HeadlessDevice(devtype, size, size, fmt=fmt, depth=None) as hd:
        dev = hd.device
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev._backend.pixel_stage_override = stage
        if setup is not None:
            setup(dev)
        hd.clear(0xFF000000)
        hd.draw(lambda d: draw_up(d, primitive, vertices(fvf, verts), fvf))
        raw, rgba = hd.read()
    layouts = []
    rows = {}
    all_rows = []
    row_bytes = []
    for layout, values in seen:
        if layout not in layouts:
            layouts.append(layout)
        for row in values:
            rows[(int(row[0]), int(row[1]))] = row
            all_rows.append(tuple(row.tolist()))
            row_bytes.append(row.tobytes())
    return Seen(layouts, rows, raw, rgba, sorted(all_rows), sorted(row_bytes))
