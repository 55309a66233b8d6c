"""The minimal fake device of the resource tests (see conftest.py), in a module of its own
so that tests import it by a name no other test folder uses."""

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
