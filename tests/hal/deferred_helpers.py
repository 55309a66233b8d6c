"""Helpers of the deferred-draw tests: scenes drawn through the public API on REF, on HAL
with coalesced draws and on HAL drawing each call at once, compared byte for byte.

`render(devtype, scene, coalesce)` returns the render target's raw bytes after the scene
(cleared to `CLEAR` first) and the longest run of draws HAL held queued at once (0 on REF);
`assert_coalesced_match(scene, queued)` asserts the three pictures are equal, that the
scene drew something, and that HAL queued `queued` draws at once.
"""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A8R8G8B8, D3DFMT_D24S8, D3DPOOL_MANAGED
from pyd3d9.hal.device import HalDevice
from pyd3d9.hal.options import HalOptions
from pyd3d9.testing import HeadlessDevice
from pyd3d9.testing.vertices import vertices, write_indices, write_vertices

SIZE = 32
CLEAR = 0xFF102030
#: Objects the helpers below created for the scene being rendered (released by `render`).
_CREATED: list = []


class QueueWatch:
    """Records, for a HAL device, the longest queue its backend held (by wrapping `draw`)."""

    def __init__(self, backend):
        self.longest = 0
        real = backend.draw

        def draw(packet, defer=False):
            out = real(packet, defer)
            self.longest = max(self.longest, len(backend._queue.packets))
            return out
        backend.draw = draw


def render(devtype: int, scene, coalesce: bool = True, size: int = SIZE, depth=D3DFMT_D24S8,
           fmt: int = D3DFMT_A8R8G8B8):
    """(raw target bytes, longest queue) of `scene(device)` on a fresh `devtype` device."""
    with HeadlessDevice(devtype, size, size, fmt, depth) as target:
        watch = None
        if devtype == D3DDEVTYPE_HAL:
            backend = target.device._backend
            assert isinstance(backend, HalDevice)
            backend.options = HalOptions(coalesce_draws=coalesce)
            watch = QueueWatch(backend)
        target.clear(CLEAR, 1.0, 0)
        try:
            target.draw(scene)
            raw = target.read_raw()
        finally:
            while _CREATED:
                _CREATED.pop().Release()
    return raw, (watch.longest if watch is not None else 0)


def assert_coalesced_match(scene, queued: int, **kwargs) -> np.ndarray:
    """Assert REF, HAL coalesced and HAL one by one draw the same bytes, that something was
    drawn, and that coalesced HAL held `queued` draws at once (1 by one off); return REF's
    picture as uint32 words."""
    ref, _ = render(D3DDEVTYPE_REF, scene, **kwargs)
    hal, longest = render(D3DDEVTYPE_HAL, scene, True, **kwargs)
    single, longest_single = render(D3DDEVTYPE_HAL, scene, False, **kwargs)
    words = ref.view("<u4")
    assert (words != CLEAR).any(), "the scene drew nothing"
    assert np.array_equal(hal, ref), f"coalesced HAL differs from REF at {np.argwhere(hal != ref)[:4]}"
    assert np.array_equal(single, ref), "HAL drawing one by one differs from REF"
    assert longest == queued, f"HAL queued at most {longest} draws, expected {queued}"
    assert longest_single == 0
    return words


def vertex_buffer(dev, fvf: int, rows):
    """A MANAGED vertex buffer holding `rows` of FVF `fvf` (filled through Lock)."""
    data = vertices(fvf, rows)
    vb = dev.CreateVertexBuffer(data.nbytes, 0, fvf, D3DPOOL_MANAGED)
    _CREATED.append(vb)
    write_vertices(vb, data)
    return vb, data.dtype.itemsize


def raw_buffer(dev, array: np.ndarray):
    """A MANAGED vertex buffer (no FVF) holding the bytes of `array`."""
    vb = dev.CreateVertexBuffer(array.nbytes, 0, 0, D3DPOOL_MANAGED)
    _CREATED.append(vb)
    with vb.locked(0, 0, 0) as view:
        view[:] = array.view(np.uint8).reshape(-1)
    return vb


def declaration(dev, elements):
    """A vertex declaration of `elements` (D3DDECL_END included)."""
    decl = dev.CreateVertexDeclaration(elements)
    _CREATED.append(decl)
    return decl


def index_buffer(dev, indices):
    """A MANAGED 16-bit index buffer holding `indices`."""
    idx = np.asarray(indices, dtype=np.uint16)
    ib = dev.CreateIndexBuffer(idx.nbytes, 0, 101, D3DPOOL_MANAGED)
    _CREATED.append(ib)
    write_indices(ib, idx)
    return ib


def translate(x: float, y: float, z: float, s: float = 1.0, turn: float = 0.0) -> np.ndarray:
    """A world matrix: scale `s`, turn about z by `turn` radians, then move to (x, y, z)."""
    c, n = np.cos(turn), np.sin(turn)
    m = np.array([[c * s, n * s, 0, 0], [-n * s, c * s, 0, 0], [0, 0, s, 0], [x, y, z, 1]])
    return m.astype(np.float32)


def perspective(zn: float = 0.5, zf: float = 4.0) -> np.ndarray:
    """A 90° perspective projection (row vectors, D3DXMatrixPerspectiveFovLH form)."""
    q = zf / (zf - zn)
    return np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, q, 1], [0, 0, -zn * q, 0]], np.float32)
