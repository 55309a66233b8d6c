"""The draw cache (runtime/draw_cache.py) never hands a backend stale state: after every
kind of Set*, state-block Apply, recording, Reset and SetRenderTarget, the packet of the next
draw carries the state at that draw, and earlier packets keep theirs. Packets are captured
at the backend; expected values are the ones set (or D3D9's defaults, spec §8)."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.structs import (D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVECTOR, D3DVIEWPORT9, RECT)
from device_test_helpers import present_params

FVF_TL = D3DFVF_XYZRHW | D3DFVF_DIFFUSE


class RecordingBackend:
    def __init__(self):
        self.packets = []

    def draw(self, packet, defer=False):
        self.packets.append(packet)
        return 0

    def flush(self):
        """Every draw is recorded when it is made: nothing is deferred."""

    @staticmethod
    def executes_shaders(program):
        """The recorded packets may carry any program."""
        return True

    def clear(self, *args):
        """Clears are not what these tests look at: nothing to record."""


def _matrix(seed: float) -> np.ndarray:
    return (np.arange(16, dtype=np.float32).reshape(4, 4) + np.float32(seed))


@pytest.fixture
def dev(device):
    device._backend_obj = RecordingBackend()
    device.BeginScene()
    data = b"".join(struct.pack("<4fI", float(i), float(i), 0.5, 1.0, 0xFF00FF00) for i in range(4))
    vb = device.CreateVertexBuffer(len(data), 0, FVF_TL, D3DPOOL_MANAGED)
    vb.Lock(0, 0, 0)[:] = data
    vb.Unlock()
    device.SetFVF(FVF_TL)
    device.SetStreamSource(0, vb, 0, 20)
    device.test_vb = vb
    return device


def _vs(dev):
    return dev.CreateVertexShader(np.array([0xFFFE0200, 0xFFFF], np.uint32))


def _ps(dev):
    return dev.CreatePixelShader(np.array([0xFFFF0200, 0xFFFF], np.uint32))


def draw(dev):
    dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)
    return dev._backend.packets[-1].state


# (Set* call, how to read the value back from a snapshot, the value expected)
LIGHT = D3DLIGHT9(Type=D3DLIGHT_POINT, Diffuse=D3DCOLORVALUE(0.5, 0.25, 1.0, 1.0),
                  Position=D3DVECTOR(1.0, 2.0, 3.0), Range=10.0, Attenuation0=1.0)
CHANGES = [
    ("rs", lambda d: d.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW),
     lambda s: int(s.rs[D3DRS_CULLMODE]), D3DCULL_CW),
    ("tss", lambda d: d.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG2),
     lambda s: int(s.tss[0, D3DTSS_COLOROP]), D3DTOP_SELECTARG2),
    ("ss", lambda d: d.SetSamplerState(3, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR),
     lambda s: int(s.ss[3, D3DSAMP_MAGFILTER]), D3DTEXF_LINEAR),
    ("world", lambda d: d.SetTransform(D3DTS_WORLD, _matrix(1)),
     lambda s: s.world[0].tolist(), _matrix(1).tolist()),
    ("world7", lambda d: d.SetTransform(D3DTS_WORLDMATRIX(7), _matrix(7)),
     lambda s: s.world[7].tolist(), _matrix(7).tolist()),
    ("view", lambda d: d.SetTransform(D3DTS_VIEW, _matrix(2)),
     lambda s: s.view.tolist(), _matrix(2).tolist()),
    ("projection", lambda d: d.SetTransform(D3DTS_PROJECTION, _matrix(3)),
     lambda s: s.projection.tolist(), _matrix(3).tolist()),
    ("texture", lambda d: d.SetTransform(D3DTS_TEXTURE2, _matrix(4)),
     lambda s: s.texture_transforms[2].tolist(), _matrix(4).tolist()),
    ("multiply", lambda d: d.MultiplyTransform(D3DTS_WORLD, np.diag([2.0, 3.0, 4.0, 1.0])),
     lambda s: s.world[0].tolist(), np.diag([2.0, 3.0, 4.0, 1.0]).tolist()),
    ("viewport", lambda d: d.SetViewport(D3DVIEWPORT9(2, 3, 20, 10, 0.25, 0.75)),
     lambda s: s.viewport, (2, 3, 20, 10, 0.25, 0.75)),
    ("scissor", lambda d: d.SetScissorRect(RECT(1, 2, 30, 40)),
     lambda s: s.scissor, (1, 2, 30, 40)),
    ("clip", lambda d: d.SetClipPlane(1, [1.0, 0.5, 0.25, -2.0]),
     lambda s: s.clip_planes[1].tolist(), [1.0, 0.5, 0.25, -2.0]),
    ("material", lambda d: d.SetMaterial(D3DMATERIAL9(Diffuse=D3DCOLORVALUE(0.5, 0.5, 0.25, 1.0),
                                                      Power=8.0)),
     lambda s: (s.material[0], s.material[4]), ((0.5, 0.5, 0.25, 1.0), 8.0)),
    ("light", lambda d: (d.SetLight(2, LIGHT), d.LightEnable(2, True)),
     lambda s: [(L.index, L.Type, L.Diffuse, L.Position) for L in s.lights],
     [(2, D3DLIGHT_POINT, (0.5, 0.25, 1.0, 1.0), (1.0, 2.0, 3.0))]),
    ("vs const", lambda d: (d.SetVertexShader(_vs(d)), d.SetVertexShaderConstantF(5, [1.0, 2.0, 3.0, 4.0], 1)),
     lambda s: s.vs_constants and [float(x) for x in s.vs_constants.f[5]], [1.0, 2.0, 3.0, 4.0]),
    ("vs const i", lambda d: (d.SetVertexShader(_vs(d)), d.SetVertexShaderConstantI(1, [1, -2, 3, 4], 1)),
     lambda s: s.vs_constants and list(s.vs_constants.i[1]), [1, -2, 3, 4]),
    ("ps const", lambda d: (d.SetPixelShader(_ps(d)), d.SetPixelShaderConstantF(2, [0.5, 0.0, 0.0, 1.0], 1)),
     lambda s: s.ps_constants and [float(x) for x in s.ps_constants.f[2]], [0.5, 0.0, 0.0, 1.0]),
    ("ps const b", lambda d: (d.SetPixelShader(_ps(d)), d.SetPixelShaderConstantB(3, [1], 1)),
     lambda s: s.ps_constants and s.ps_constants.b[3], True),
    ("vs program", lambda d: d.SetVertexShader(_vs(d)),
     lambda s: s.vertex_program and s.vertex_program.profile, "vs_2_0"),
]


@pytest.mark.parametrize("name, change, read, expected", CHANGES, ids=[c[0] for c in CHANGES])
def test_each_set_reaches_the_next_draw_and_not_the_previous(dev, name, change, read, expected):
    before = draw(dev)
    old = read(before)
    assert old != expected
    assert draw(dev) is before                      # nothing changed: the same frozen snapshot
    change(dev)
    after = draw(dev)
    assert after is not before and read(after) == expected and read(before) == old
    assert draw(dev) is after


def test_a_sequence_of_sets_and_draws(dev):
    states = []
    for n in range(6):
        dev.SetRenderState(D3DRS_TEXTUREFACTOR, 0x01010101 * n)
        if n % 2:
            dev.SetTransform(D3DTS_WORLD, _matrix(n))
        states.append(draw(dev))
    assert [int(s.rs[D3DRS_TEXTUREFACTOR]) for s in states] == [0x01010101 * n for n in range(6)]
    worlds = [s.world[0].tolist() for s in states]
    identity = np.eye(4).tolist()
    assert worlds == [identity, _matrix(1).tolist(), _matrix(1).tolist(), _matrix(3).tolist(),
                      _matrix(3).tolist(), _matrix(5).tolist()]
    assert all(not s.rs.flags.writeable and not s.world.flags.writeable for s in states)


def test_state_block_apply_and_recording(dev):
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)
    block = dev.CreateStateBlock(D3DSBT_ALL)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    assert int(draw(dev).rs[D3DRS_CULLMODE]) == D3DCULL_NONE
    block.Apply()
    assert int(draw(dev).rs[D3DRS_CULLMODE]) == D3DCULL_CW
    dev.BeginStateBlock()
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)     # recorded only
    dev.SetTransform(D3DTS_VIEW, _matrix(9))
    recorded = dev.EndStateBlock()
    snap = draw(dev)
    assert int(snap.rs[D3DRS_CULLMODE]) == D3DCULL_CW and snap.view.tolist() == np.eye(4).tolist()
    recorded.Apply()
    snap = draw(dev)
    assert int(snap.rs[D3DRS_CULLMODE]) == D3DCULL_NONE and snap.view.tolist() == _matrix(9).tolist()
    recorded.Release()
    block.Release()


def test_set_render_target_resets_the_viewport_of_the_next_draw(dev):
    dev.SetViewport(D3DVIEWPORT9(1, 1, 8, 8, 0.0, 1.0))
    assert draw(dev).viewport == (1, 1, 8, 8, 0.0, 1.0)
    rt = dev.CreateRenderTarget(32, 16, D3DFMT_A8R8G8B8, 0, 0, False)
    dev.SetRenderTarget(0, rt)
    snap = draw(dev)
    assert snap.viewport == (0, 0, 32, 16, 0.0, 1.0) and snap.scissor == (0, 0, 32, 16)
    assert dev._backend.packets[-1].render_targets[0] is rt.memory
    bb = dev.GetBackBuffer(0, 0, 0)
    dev.SetRenderTarget(0, bb)
    assert draw(dev).viewport == (0, 0, 64, 48, 0.0, 1.0)
    bb.Release()
    rt.Release()


def test_reset_gives_the_defaults_to_the_next_draw(dev):
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetTransform(D3DTS_WORLD, _matrix(1))
    assert int(draw(dev).rs[D3DRS_CULLMODE]) == D3DCULL_NONE
    dev.EndScene()
    dev.test_vb.Release()
    dev.Reset(present_params())
    data = b"".join(struct.pack("<4fI", 1.0, 1.0, 0.5, 1.0, 0) for _ in range(3))
    dev.BeginScene()
    dev.SetFVF(FVF_TL)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, data, 20)
    snap = dev._backend.packets[-1].state
    assert int(snap.rs[D3DRS_CULLMODE]) == D3DCULL_CCW and snap.world[0].tolist() == np.eye(4).tolist()


def test_vertex_input_layout_and_feature_checks_follow_their_states(dev):
    draw(dev)
    assert dev._backend.packets[-1].fvf == FVF_TL
    width = dev._backend.packets[-1].varyings.width
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_POINT)            # points carry a size varying
    draw(dev)
    assert dev._backend.packets[-1].varyings.width == width + 1
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_SOLID)
    dev.SetFVF(FVF_TL | D3DFVF_TEX1)                              # 28-byte vertices now
    dev.SetStreamSource(0, dev.test_vb, 0, 28)
    dev.DrawPrimitive(D3DPT_POINTLIST, 0, 2)
    p = dev._backend.packets[-1]
    assert p.fvf == FVF_TL | D3DFVF_TEX1 and p.varyings.width == width + 1 + 2
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    dev.SetTexture(0, tex)                                        # stage 0 reads it: drawn
    dev.DrawPrimitive(D3DPT_POINTLIST, 0, 2)
    assert dev._backend.packets[-1].state.textures == {0: tex.memory}
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_DISABLE)
    dev.DrawPrimitive(D3DPT_POINTLIST, 0, 2)
    assert dev._backend.packets[-1].state.tss[0, D3DTSS_COLOROP] == D3DTOP_DISABLE
    dev.SetTexture(0, None)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)                       # lighting is on by default
    dev.SetStreamSource(0, dev.test_vb, 0, 16)
    dev.DrawPrimitive(D3DPT_POINTLIST, 0, 1)
    assert dev._backend.packets[-1].state.rs[D3DRS_LIGHTING] == 1
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.DrawPrimitive(D3DPT_POINTLIST, 0, 1)
    assert dev._backend.packets[-1].state.textures == {} and not dev._backend.packets[-1].pretransformed
    tex.Release()


def test_index_reads_follow_the_buffer_bytes(dev):
    ib = dev.CreateIndexBuffer(12, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    ib.Lock(0, 0, 0)[:] = struct.pack("<6H", 0, 1, 2, 1, 2, 3)
    ib.Unlock()
    dev.SetIndices(ib)
    dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
    first = dev._backend.packets[-1].indices
    assert first.tolist() == [0, 1, 2, 1, 2, 3]
    ib.Lock(0, 0, 0)[:] = struct.pack("<6H", 3, 2, 1, 0, 0, 0)
    ib.Unlock()
    dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
    assert dev._backend.packets[-1].indices.tolist() == [3, 2, 1, 0, 0, 0]
    ib.memory.bits[0:2] = (1, 0)            # even bytes changed behind the lock rules
    dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
    assert dev._backend.packets[-1].indices.tolist() == [1, 2, 1, 0, 0, 0]
    assert first.tolist() == [0, 1, 2, 1, 2, 3] and not first.flags.writeable
    ib.Release()


def test_frozen_record_is_the_dataclass_with_those_fields():
    """Packets and snapshots are made without their dataclass __init__ (runtime/snapshot.py);
    the result must be the same record, and an incomplete field set is refused."""
    from pyd3d9.backend import StreamBinding
    from pyd3d9.runtime.snapshot import frozen_record
    data = np.zeros(4, np.uint8)
    made = frozen_record(StreamBinding, {"data": data, "offset": 4, "stride": 20, "frequency": 1,
                                         "memory": None})
    normal = StreamBinding(data=data, offset=4, stride=20, frequency=1)
    assert type(made) is StreamBinding and vars(made) == vars(normal)
    with pytest.raises(AttributeError):
        made.offset = 0                                   # still frozen
    with pytest.raises(TypeError, match="fields are"):
        frozen_record(StreamBinding, {"data": data, "offset": 4, "stride": 20})
