"""`HalOptions` on the device, and the key looked up once per state."""

import dataclasses

import numpy as np

import pyd3d9.hal.device as device_module
from packets_hal import packet, state, surface
from pyd3d9.hal.device import HalDevice
from pyd3d9.hal.options import HalOptions

VERTS = [(0.0, 0.0, 0.5, 1.0, 0xFFFFFFFF), (8.0, 0.0, 0.5, 1.0, 0xFFFFFFFF),
         (0.0, 8.0, 0.5, 1.0, 0xFFFFFFFF)]


def test_defaults_and_documented_fields():
    opts = HalOptions()
    assert not opts.always_quads and opts.cull_before_batching and opts.deduplicate_indexed
    source = open(device_module.__file__.replace("device.py", "options.py")).read()
    for f in dataclasses.fields(HalOptions):          # each field says what it trades
        head = source.split(f"    {f.name}:")[0].rstrip().split("\n")[-1]
        assert head.strip().startswith("#:"), f.name


def test_assigning_options_rebuilds_pipelines():
    dev = HalDevice()
    rt = surface(21, 8, 8)
    snap = state(8, 8, {7: 0})
    dev.draw(packet(4, 1, snap, rt, verts=VERTS))
    assert dev.cache.misses == 1
    dev.options = HalOptions(fragment_batch=1)
    assert len(dev.cache) == 0
    dev.draw(packet(4, 1, snap, rt, verts=VERTS))
    assert dev.cache.misses == 1 and dev.cache.options.fragment_batch == 1


def test_key_made_once_per_state(monkeypatch):
    calls = []
    real = device_module.make_key
    monkeypatch.setattr(device_module, "make_key", lambda *a, **k: calls.append(1) or real(*a, **k))
    dev = HalDevice()
    rt = surface(21, 8, 8)
    snap = state(8, 8, {7: 0})
    for _ in range(3):                                   # the same snapshot object
        dev.draw(packet(4, 1, snap, rt, verts=VERTS))
    for _ in range(2):                                   # equal states in new snapshots
        dev.draw(packet(4, 1, state(8, 8, {7: 0}), rt, verts=VERTS))
    assert len(calls) == 1
    dev.draw(packet(4, 1, state(8, 8, {7: 0, 27: 1}), rt, verts=VERTS))
    assert len(calls) == 2
    img = rt.bits.view("<u4")
    assert (img[0, 0:7] == 0xFFFFFFFF).all()
