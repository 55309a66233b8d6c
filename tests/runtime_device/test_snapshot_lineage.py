"""`StateSnapshot.lineage` (runtime/draw_cache.py): the snapshots the draw cache builds while
only World matrices change share one lineage and every other field's object; any other Set*
starts a new lineage.  HAL's deferred queue (hal/deferred.py `same_state`) relies on it to
compare such snapshots by one field, and must still compare World where it has to and treat
equal values of two lineages as equal.  Packets are captured at the backend."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.hal.deferred import same_state
from pyd3d9.structs import D3DCOLORVALUE, D3DMATERIAL9, D3DVIEWPORT9

FVF_TL = D3DFVF_XYZRHW | D3DFVF_DIFFUSE


class SnapshotRecorder:
    """A backend that keeps the packets it is given (drawing nothing)."""

    def __init__(self):
        self.packets = []

    def draw(self, packet, defer=False):
        self.packets.append(packet)
        return 0

    def flush(self):
        """Every packet is recorded when it is given: nothing is deferred."""

    def clear(self, *args):
        """Clears are not what these tests look at."""


@pytest.fixture
def dev(device):
    device._backend_obj = SnapshotRecorder()
    device.BeginScene()
    data = b"".join(struct.pack("<4fI", float(i), float(i), 0.5, 1.0, 0xFF00FF00) for i in range(3))
    vb = device.CreateVertexBuffer(len(data), 0, FVF_TL, D3DPOOL_MANAGED)
    vb.Lock(0, 0, 0)[:] = data
    vb.Unlock()
    device.SetFVF(FVF_TL)
    device.SetStreamSource(0, vb, 0, 20)
    device.test_vb = vb
    return device


def _snapshot(dev):
    dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)
    return dev._backend.packets[-1].state


def _scale(s: float) -> np.ndarray:
    return np.diag([s, s, s, 1.0]).astype(np.float32)


def test_world_matrices_share_a_lineage(dev):
    first = _snapshot(dev)
    dev.SetTransform(D3DTS_WORLD, _scale(2.0))
    second = _snapshot(dev)
    dev.SetTransform(D3DTS_WORLDMATRIX(5), _scale(3.0))
    third = _snapshot(dev)
    assert first.lineage is not None
    assert first.lineage is second.lineage is third.lineage
    assert first is not second and second is not third
    assert second.world[0].tolist() == _scale(2.0).tolist()
    assert third.world[5].tolist() == _scale(3.0).tolist()
    assert first.world[0].tolist() == np.eye(4).tolist()        # earlier snapshots keep theirs
    for name, value in vars(first).items():
        if name != "world":
            assert vars(second)[name] is value and vars(third)[name] is value, name


OTHER_CHANGES = [
    ("rs", lambda d: d.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)),
    ("tss", lambda d: d.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG2)),
    ("view", lambda d: d.SetTransform(D3DTS_VIEW, _scale(2.0))),
    ("projection", lambda d: d.SetTransform(D3DTS_PROJECTION, _scale(2.0))),
    ("texture", lambda d: d.SetTransform(D3DTS_TEXTURE1, _scale(2.0))),
    ("viewport", lambda d: d.SetViewport(D3DVIEWPORT9(1, 2, 30, 20, 0.0, 1.0))),
    ("material", lambda d: d.SetMaterial(D3DMATERIAL9(Diffuse=D3DCOLORVALUE(0.5, 0.5, 0.5, 1.0)))),
]


@pytest.mark.parametrize("name, change", OTHER_CHANGES, ids=[c[0] for c in OTHER_CHANGES])
def test_any_other_change_starts_a_new_lineage(dev, name, change):
    before = _snapshot(dev)
    change(dev)
    dev.SetTransform(D3DTS_WORLD, _scale(2.0))        # together with a World change, too
    after = _snapshot(dev)
    assert after.lineage is not None and after.lineage is not before.lineage
    assert not same_state(before, after, True)


def test_one_lineage_still_compares_world_where_it_must_be_equal(dev):
    """Lit or blended draws batch only under equal World matrices: within one lineage a
    different World 0 is a different state, an equal one (set again) the same."""
    first = _snapshot(dev)
    dev.SetTransform(D3DTS_WORLD, _scale(2.0))
    moved = _snapshot(dev)
    dev.SetTransform(D3DTS_WORLD, _scale(2.0))
    again = _snapshot(dev)
    assert first.lineage is moved.lineage is again.lineage
    assert same_state(first, moved, True) and not same_state(first, moved, False)
    assert moved.world is not again.world and same_state(moved, again, False)
    dev.SetTransform(D3DTS_WORLDMATRIX(9), _scale(-0.0))
    ninth = _snapshot(dev)
    assert not same_state(again, ninth, False) and same_state(again, ninth, True)


def test_equal_values_of_two_lineages_are_the_same_state(dev):
    """A render state set again to its value rebuilds that part (a new lineage): the values
    still compare equal, and the lineage field itself is no state."""
    first = _snapshot(dev)
    dev.SetRenderState(D3DRS_CULLMODE, int(first.rs[D3DRS_CULLMODE]))
    same = _snapshot(dev)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE if first.rs[D3DRS_CULLMODE] != D3DCULL_NONE
                       else D3DCULL_CW)
    other = _snapshot(dev)
    assert same.lineage is not first.lineage and same.rs is not first.rs
    assert same_state(first, same, False)
    assert not same_state(first, other, True)
