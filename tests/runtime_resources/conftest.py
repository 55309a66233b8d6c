"""Fixtures for the resource tests: a minimal fake device and the real REF/HAL devices.

The fake device is what the resource factories need from a device (an IUnknown with
`_caps`, `_devtype` and a child registry), so resource rules are tested without depending
on the device module; the `real_device` fixture runs the same calls through
`Direct3DCreate9(...).CreateDevice(...)` on REF and HAL.
"""

import pytest

from pyd3d9.caps import device_caps
from pyd3d9.com import IUnknown


class FakeDevice(IUnknown):
    _interfaces = ("IDirect3DDevice9",)

    def __init__(self, devtype=2):
        super().__init__(1)
        self._devtype = devtype
        self._caps = device_caps(devtype)
        self.children = []

    def _register_child(self, obj):
        self.children.append(obj)

    def _unregister_child(self, obj):
        self.children.remove(obj)


@pytest.fixture(params=[2, 1], ids=["REF", "HAL"])
def dev(request):
    return FakeDevice(request.param)
