"""Draw through the runtime on REF or HAL and report what the pixel stage sees.

`capture` runs one DrawPrimitiveUP with a `pixel_stage_override` on the device's backend
that records every row it is given (helper pixels included) and writes opaque white, so
a test can read the texture-coordinate varyings at chosen pixels (contract §14) and check
that the draw reached the render target at all.
"""

from __future__ import annotations

import struct

import numpy as np

from pyd3d9.constants import (D3DCULL_NONE, D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DPT_TRIANGLELIST,
                              D3DRS_CULLMODE, D3DRS_LIGHTING)
from pyd3d9.testing import HeadlessDevice, draw_up, vertices
from pyd3d9.varyings import TEXCOORD

DEVICES = (D3DDEVTYPE_REF, D3DDEVTYPE_HAL)
F32 = np.float32


class Seen:
    """What one draw's pixel stage saw: its layout, the rows by pixel, the target's RGBA8."""

    def __init__(self, layouts, rows, rgba, all_rows):
        self.layouts = layouts
        self.rows = rows
        self.rgba = rgba
        self.all_rows = all_rows

    @property
    def layout(self):
        assert len(self.layouts) == 1, self.layouts
        return self.layouts[0]

    def coord(self, stage: int, x: int, y: int) -> np.ndarray:
        """The floats of (TEXCOORD, stage) at pixel (x, y)."""
        return self.rows[(x, y)][self.layout.slice(TEXCOORD, stage)]

    def white(self, x: int, y: int) -> bool:
        return bool((self.rgba[y, x] == 255).all())


def capture(devtype: int, fvf: int, verts, setup=None, primitive: int = D3DPT_TRIANGLELIST,
            size: int = 8, data=None, stride: int | None = None) -> Seen:
    """Draw `verts` (rows for `pyd3d9.testing.vertices`, or raw `data` bytes with `stride`)
    with `fvf` after `setup(device)`; LIGHTING FALSE and CULLMODE NONE first."""
    seen = []

    def stage(layout, values, ddx, ddy):
        seen.append((layout, np.array(values, dtype=F32)))
        return [np.ones((len(values), 4), dtype=F32)]

    with HeadlessDevice(devtype, size, size, depth=None) as hd:
        dev = hd.device
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev._backend.pixel_stage_override = stage
        if setup is not None:
            setup(dev)
        hd.clear(0xFF000000)
        if data is None:
            hd.draw(lambda d: draw_up(d, primitive, vertices(fvf, verts), fvf))
        else:
            def scene(d):
                d.SetFVF(fvf)
                d.DrawPrimitiveUP(primitive, len(data) // stride // 3, data, stride)
            hd.draw(scene)
        _, rgba = hd.read()
    layouts = []
    rows = {}
    all_rows = []
    for layout, values in seen:
        if layout not in layouts:
            layouts.append(layout)
        for row in values:
            rows[(int(row[0]), int(row[1]))] = row
            all_rows.append(tuple(row.tolist()))
    return Seen(layouts, rows, rgba, sorted(all_rows))


def pack(fmt: str, rows) -> bytes:
    """Raw vertex bytes: each row packed with struct format `fmt` (little endian)."""
    return b"".join(struct.pack("<" + fmt, *r) for r in rows)


def matrix(rows) -> np.ndarray:
    """A D3DMATRIX-like float32 (4, 4) from nested rows."""
    return np.array(rows, dtype=F32)


def f32(x) -> F32:
    """A float64 expectation rounded once to float32."""
    return F32(x)
