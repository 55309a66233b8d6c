"""Everything that can observe or change the memory of deferred HAL draws runs them first
(contract "Deferred draws (HAL)"): each test queues two draws, makes one observation, and
compares what it saw with REF and with the hand-computed picture — a red 16×16 quad, then a
green quad over the left half (x < 8) — and checks on HAL that the draws were still queued
before the observation and no longer after it."""

import io

import numpy as np
import pytest
from PIL import Image
from packets_hal import TL as TL_ELEMENTS
from packets_hal import packet, pixels32, state, surface

from d3dx import D3DXIFF_BMP, D3DXSaveSurfaceToFileInMemory
from pyd3d9 import Direct3DCreate9
from pyd3d9.constants import (D3D_SDK_VERSION, D3DCREATE_SOFTWARE_VERTEXPROCESSING, D3DCLEAR_TARGET,
                              D3DCLEAR_ZBUFFER, D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A8R8G8B8,
                              D3DFMT_D16_LOCKABLE, D3DFMT_D24S8, D3DFVF_DIFFUSE, D3DFVF_XYZRHW,
                              D3DISSUE_BEGIN, D3DISSUE_END, D3DLOCK_READONLY, D3DMULTISAMPLE_NONE,
                              D3DPOOL_MANAGED, D3DPOOL_SYSTEMMEM, D3DPT_TRIANGLELIST,
                              D3DQUERYTYPE_EVENT, D3DQUERYTYPE_OCCLUSION, D3DTEXF_NONE)
from pyd3d9.constants import (D3DTA_DIFFUSE, D3DTOP_SELECTARG1, D3DTSS_ALPHAARG1, D3DTSS_ALPHAOP,
                              D3DTSS_COLORARG1, D3DTSS_COLOROP)
from pyd3d9.errors import InvalidCallError
from pyd3d9.hal.device import HalDevice
from pyd3d9.memory import TextureMemory
from pyd3d9.structs import POINT, RECT, D3DRECT
from pyd3d9.testing import HeadlessDevice, vertices
from pyd3d9.testing.harness import present_parameters

N = 16
RED, GREEN, CLEAR = 0xFFFF0000, 0xFF00FF00, 0xFF203040
TL = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
DEVICES = pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])


def quad(x1, y1, x2, y2, colour, z=0.5):
    """Two pretransformed triangles covering [x1, x2) × [y1, y2)."""
    c = [(x1, y1), (x2, y1), (x2, y2), (x1, y2)]
    return vertices(TL, [(x, y, z, 1.0, colour) for x, y in (c[0], c[1], c[2], c[0], c[2], c[3])])


def expected(rect=None, colour=None) -> np.ndarray:
    """The two draws' picture (left half green, right half red), with `rect` in `colour`."""
    img = np.full((N, N), RED, np.uint32)
    img[:, :N // 2] = GREEN
    if rect is not None:
        x1, y1, x2, y2 = rect
        img[y1:y2, x1:x2] = colour
    return img


def queued(dev) -> int:
    backend = dev._backend
    return len(backend._queue.packets) if isinstance(backend, HalDevice) else 0


def draw_two(dev, z=(0.5, 0.5)):
    """The red quad and the green half; on HAL they must both still be queued."""
    dev.SetFVF(TL)
    for v in (quad(0, 0, N, N, RED, z[0]), quad(0, 0, N // 2, N, GREEN, z[1])):
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, v, v.dtype.itemsize)
    if dev._devtype == D3DDEVTYPE_HAL:
        assert queued(dev) == 2


def words(locked, width=N) -> np.ndarray:
    return np.array(locked.pBits[:, :width * 4]).view("<u4").reshape(-1, width).copy()


def lock_words(surf) -> np.ndarray:
    r = surf.LockRect(None, D3DLOCK_READONLY)
    try:
        return words(r)
    finally:
        surf.UnlockRect()


class Scene:
    """A device with a lockable render target `rt` (set as target 0), cleared."""

    def __init__(self, devtype, depth=D3DFMT_D24S8):
        self.target = HeadlessDevice(devtype, N, N, D3DFMT_A8R8G8B8, depth)
        self.dev = self.target.device
        self.rt = self.dev.CreateRenderTarget(N, N, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, True)
        self.dev.SetRenderTarget(0, self.rt)
        self.target.clear(CLEAR)
        self.dev.BeginScene()
        self.created = [self.rt]

    def make(self, obj):
        self.created.append(obj)
        return obj

    def sysmem(self):
        return self.make(self.dev.CreateOffscreenPlainSurface(N, N, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM))

    def close(self):
        if self.dev._in_scene:
            self.dev.EndScene()
        for obj in reversed(self.created):
            obj.Release()
        self.target.release()


def run(devtype, observe, **kwargs):
    """Queue the two draws, then `observe(scene)`; assert on HAL that it ran the queue."""
    s = Scene(devtype, **kwargs)
    try:
        draw_two(s.dev)
        out = observe(s)
        assert queued(s.dev) == 0
        return out
    finally:
        s.close()


def both(observe, **kwargs):
    ref = run(D3DDEVTYPE_REF, observe, **kwargs)
    hal = run(D3DDEVTYPE_HAL, observe, **kwargs)
    return ref, hal


def test_lockrect_of_the_render_target():
    ref, hal = both(lambda s: lock_words(s.rt))
    assert np.array_equal(ref, expected()) and np.array_equal(hal, expected())


def test_get_render_target_data():
    def observe(s):
        dst = s.sysmem()
        s.dev.GetRenderTargetData(s.rt, dst)
        return lock_words(dst)
    ref, hal = both(observe)
    assert np.array_equal(ref, expected()) and np.array_equal(hal, expected())


def test_stretch_rect_out_of_the_render_target():
    def observe(s):
        dst = s.make(s.dev.CreateRenderTarget(N, N, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, True))
        s.dev.StretchRect(s.rt, None, dst, None, D3DTEXF_NONE)
        return lock_words(dst)
    ref, hal = both(observe)
    assert np.array_equal(ref, expected()) and np.array_equal(hal, expected())


def _after(s, change):
    """Run `change(s)` (which must run the queue), then end the scene and read the target."""
    change(s)
    assert queued(s.dev) == 0
    s.dev.EndScene()
    return lock_words(s.rt)


def test_update_surface_into_the_render_target_lands_over_the_draws():
    def observe(s):
        src = s.sysmem()
        r = src.LockRect(None, 0)
        r.pBits[:, :N * 4] = np.full((N, N), 0xFF0000FF, np.uint32).view(np.uint8)
        src.UnlockRect()
        return _after(s, lambda s: s.dev.UpdateSurface(src, RECT(0, 0, 4, 4), s.rt, POINT(6, 2)))
    ref, hal = both(observe)
    want = expected((6, 2, 10, 6), 0xFF0000FF)
    assert np.array_equal(ref, want) and np.array_equal(hal, want)


def test_color_fill_lands_over_the_draws():
    ref, hal = both(lambda s: _after(s, lambda s: s.dev.ColorFill(s.rt, RECT(4, 4, 12, 12), 0xFFFFFF00)))
    want = expected((4, 4, 12, 12), 0xFFFFFF00)
    assert np.array_equal(ref, want) and np.array_equal(hal, want)


def test_clear_lands_over_the_draws():
    def change(s):
        s.dev.Clear(1, [D3DRECT(2, 3, 9, 7)], D3DCLEAR_TARGET, 0xFF00FFFF, 1.0, 0)
    ref, hal = both(lambda s: _after(s, change))
    want = expected((2, 3, 9, 7), 0xFF00FFFF)
    assert np.array_equal(ref, want) and np.array_equal(hal, want)


def test_present_then_front_buffer_data():
    def observe(s):
        back = s.dev.GetBackBuffer(0, 0, 0)
        s.dev.SetRenderTarget(0, back)          # runs the queue (drawn into `rt`)
        assert queued(s.dev) == 0
        back.Release()
        draw_two(s.dev)
        s.dev.EndScene()
        s.dev.Present(None, None, None, None)
        dst = s.sysmem()
        s.dev.GetFrontBufferData(0, dst)
        return lock_words(dst), lock_words(s.rt)
    (ref_front, ref_rt), (hal_front, hal_rt) = both(observe)
    for img in (ref_front, ref_rt, hal_front, hal_rt):
        assert np.array_equal(img, expected())


def test_d3dx_saving_the_render_target():
    def observe(s):
        return D3DXSaveSurfaceToFileInMemory(D3DXIFF_BMP, s.rt, None, None).GetBufferPointer()
    ref, hal = both(observe)
    assert ref == hal
    rgb = np.asarray(Image.open(io.BytesIO(ref)).convert("RGB"))
    want = expected()
    assert np.array_equal(rgb[..., 0], (want >> 16) & 0xFF) and np.array_equal(rgb[..., 1], (want >> 8) & 0xFF)


def test_depth_stencil_lock_sees_the_draws():
    """A lockable D16 depth buffer: the red quad at z 0.6, the green half at z 0.2
    (65535·0.6 = 39321, 65535·0.2 = 13107)."""
    def observe(s):
        ds = s.dev.GetDepthStencilSurface()
        s.make(ds)
        r = ds.LockRect(None, D3DLOCK_READONLY)
        try:
            return np.array(r.pBits[:, :N * 2]).view("<u2").copy()
        finally:
            ds.UnlockRect()

    def run_z(devtype):
        s = Scene(devtype, depth=D3DFMT_D16_LOCKABLE)
        try:
            draw_two(s.dev, z=(0.6, 0.2))
            out = observe(s)
            assert queued(s.dev) == 0
            return out
        finally:
            s.close()
    ref, hal = run_z(D3DDEVTYPE_REF), run_z(D3DDEVTYPE_HAL)
    want = np.full((N, N), 39321, np.uint16)
    want[:, :N // 2] = 13107
    assert np.array_equal(ref, want) and np.array_equal(hal, want)


def test_locking_a_vertex_buffer_after_the_draw_does_not_change_it():
    """The queued draw reads the buffer as it was at the call: the Lock runs it first."""
    def observe(s):
        vb = s.make(s.dev.CreateVertexBuffer(6 * 20, 0, TL, D3DPOOL_MANAGED))
        with vb.locked(0, 0, 0) as view:
            view[:] = quad(8, 0, N, N, 0xFF0000FF)
        s.dev.SetStreamSource(0, vb, 0, 20)
        s.dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 2)
        if s.dev._devtype == D3DDEVTYPE_HAL:
            assert queued(s.dev) == 3
        with vb.locked(0, 0, 0) as view:       # runs the queue before handing out the bytes
            assert queued(s.dev) == 0
            view[:] = quad(8, 0, N, N, 0xFFFFFFFF)
        s.dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)     # the new data: one white triangle
        s.dev.EndScene()
        return lock_words(s.rt)
    ref, hal = both(observe)
    want = expected((8, 0, N, N), 0xFF0000FF)
    for y in range(N):                          # the white triangle (8,0)-(16,0)-(16,16):
        for x in range(8, N):                   # centres above the edge y = 2(x - 8)
            if y + 0.5 < 2 * (x + 0.5 - 8):
                want[y, x] = 0xFFFFFFFF
    assert np.array_equal(ref, want) and np.array_equal(hal, want)


def test_occlusion_queries_count_the_draws_between_begin_and_end():
    """Draws queued before Issue(BEGIN) are not counted; draws inside the query run at once
    (a red full quad: 256 samples; then the green half on top: 128)."""
    def observe(s):
        q = s.make(s.dev.CreateQuery(D3DQUERYTYPE_OCCLUSION))
        q.Issue(D3DISSUE_BEGIN)
        assert queued(s.dev) == 0
        draw = quad(0, 0, N, N, RED)
        s.dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, draw, draw.dtype.itemsize)
        assert queued(s.dev) == 0
        half = quad(0, 0, N // 2, N, GREEN)
        s.dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, half, half.dtype.itemsize)
        q.Issue(D3DISSUE_END)
        return q.GetData()[1]
    ref, hal = both(observe)
    assert ref == hal == N * N + N * N // 2


def test_event_query_issue_runs_the_queue():
    def observe(s):
        q = s.make(s.dev.CreateQuery(D3DQUERYTYPE_EVENT))
        q.Issue(D3DISSUE_END)
        assert queued(s.dev) == 0
        return q.GetData()
    ref, hal = both(observe)
    assert ref == hal == (0, 1)


def test_render_target_and_depth_changes_run_the_queue():
    def observe(s):
        other = s.make(s.dev.CreateRenderTarget(N, N, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, True))
        s.dev.SetRenderTarget(0, other)
        assert queued(s.dev) == 0
        s.dev.Clear(0, None, D3DCLEAR_TARGET, CLEAR, 1.0, 0)
        draw_two(s.dev)
        s.dev.SetDepthStencilSurface(None)
        assert queued(s.dev) == 0
        s.dev.EndScene()
        return lock_words(s.rt), lock_words(other)
    (ref_a, ref_b), (hal_a, hal_b) = both(observe)
    for img in (ref_a, ref_b, hal_a, hal_b):
        assert np.array_equal(img, expected())


def test_end_scene_reset_and_release_run_the_queue():
    s = Scene(D3DDEVTYPE_HAL)
    backend = s.dev._backend
    try:
        draw_two(s.dev)
        s.dev.EndScene()
        assert queued(s.dev) == 0
        assert np.array_equal(lock_words(s.rt), expected())
        s.dev.BeginScene()
        draw_two(s.dev)
    finally:
        s.close()                               # EndScene, releases, then the device
    assert not backend._queue.packets


@pytest.mark.parametrize("end", ["Reset", "Release"])
def test_reset_and_device_release_run_the_queue(end):
    """Draws queued into the back buffer when the device is reset or its last reference goes."""
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    dev = d3d.CreateDevice(0, D3DDEVTYPE_HAL, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING,
                           present_parameters(N, N, D3DFMT_A8R8G8B8, D3DFMT_D24S8))
    backend = dev._backend
    back = dev._render_targets[0].memory
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
    dev.BeginScene()
    draw_two(dev)
    assert back.pending_draws is not None
    if end == "Reset":
        dev.Reset(present_parameters(N, N, D3DFMT_A8R8G8B8, D3DFMT_D24S8))
        dev.Release()
    else:
        assert dev.Release() == 0
    d3d.Release()
    assert not backend._queue.packets and back.pending_draws is None
    img = back._bits[:, :N * 4].copy().view("<u4")
    assert np.array_equal(img, expected())


def test_validation_stays_at_the_call_while_draws_are_queued():
    """A bad draw raises at its call; the queued draws are untouched and still drawn."""
    def observe(s):
        v = quad(0, 0, 4, 4, RED)
        with pytest.raises(InvalidCallError):
            s.dev.DrawPrimitiveUP(99, 2, v, v.dtype.itemsize)
        return lock_words(s.rt)
    ref, hal = both(observe)
    assert np.array_equal(ref, expected()) and np.array_equal(hal, expected())


# -- the backend's own hooks ------------------------------------------------------------

def _hal_with_one_queued():
    dev = HalDevice()
    rt = surface(D3DFMT_A8R8G8B8, 8, 8)
    snap = state(8, 8, {7: 0})
    pk = packet(D3DPT_TRIANGLELIST, 1, snap, rt, verts=[(0.0, 0.0, 0.5, 1.0, RED), (8.0, 0.0, 0.5, 1.0, RED),
                                                         (0.0, 8.0, 0.5, 1.0, RED)])
    assert dev.draw(pk, defer=True) == 0 and len(dev._queue.packets) == 1
    return dev, rt, pk


def _drawn(rt) -> bool:
    raw = rt._bits.copy()                         # the bytes without running the queue
    return bool((raw.view("<u4")[0, :7] == RED).all())


@pytest.mark.parametrize("hook", ["override", "quads", "options", "flush", "clear", "bits"])
def test_hal_hooks_run_the_queue(hook):
    dev, rt, pk = _hal_with_one_queued()
    assert not _drawn(rt)
    if hook == "override":
        dev.pixel_stage_override = None
    elif hook == "quads":
        dev.quads(pk)
    elif hook == "options":
        dev.options = dev.options
    elif hook == "flush":
        dev.flush()
    elif hook == "clear":
        dev.clear([(7, 7, 8, 8)], D3DCLEAR_TARGET, 0, 1.0, 0, (rt, None, None, None), None)
    else:
        assert pixels32(rt)[0, 0] == RED        # reading the memory runs the queue
    assert not dev._queue.packets and _drawn(rt) and rt.pending_draws is None


def diffuse_only(snap):
    """`snap` with stage 0 drawing the diffuse colour (SELECTARG1 of DIFFUSE, colour and
    alpha), so a bound texture is held by the draw but does not colour it."""
    tss = snap.tss.copy()
    tss[0, [D3DTSS_COLOROP, D3DTSS_COLORARG1, D3DTSS_ALPHAOP, D3DTSS_ALPHAARG1]] = \
        (D3DTOP_SELECTARG1, D3DTA_DIFFUSE, D3DTOP_SELECTARG1, D3DTA_DIFFUSE)
    tss.flags.writeable = False
    object.__setattr__(snap, "tss", tss)
    return snap


def test_setting_a_texture_lod_runs_the_queue():
    """A texture a queued draw holds is watched: SetLOD's write of `lod` runs the queue."""
    dev = HalDevice()
    rt = surface(D3DFMT_A8R8G8B8, 8, 8)
    tex = TextureMemory("2d", D3DFMT_A8R8G8B8, [[surface(D3DFMT_A8R8G8B8, 4, 4)]])
    snap = diffuse_only(state(8, 8, {7: 0}))
    object.__setattr__(snap, "textures", {0: tex})
    pk = packet(D3DPT_TRIANGLELIST, 1, snap, rt, verts=[(0.0, 0.0, 0.5, 1.0, RED), (8.0, 0.0, 0.5, 1.0, RED),
                                                         (0.0, 8.0, 0.5, 1.0, RED)])
    dev.draw(pk, defer=True)
    assert tex.pending_draws is not None and tex.levels[0][0].pending_draws is not None
    tex.lod = 0
    assert not dev._queue.packets and _drawn(rt)


def test_a_draw_sampling_its_own_target_is_not_deferred():
    dev = HalDevice()
    rt = surface(D3DFMT_A8R8G8B8, 8, 8)
    snap = diffuse_only(state(8, 8, {7: 0}))
    object.__setattr__(snap, "textures", {0: TextureMemory("2d", D3DFMT_A8R8G8B8, [[rt]])})
    pk = packet(D3DPT_TRIANGLELIST, 1, snap, rt, verts=[(0.0, 0.0, 0.5, 1.0, RED), (8.0, 0.0, 0.5, 1.0, RED),
                                                         (0.0, 8.0, 0.5, 1.0, RED)], elements=TL_ELEMENTS)
    assert dev.draw(pk, defer=True) > 0
    assert not dev._queue.packets and _drawn(rt)
