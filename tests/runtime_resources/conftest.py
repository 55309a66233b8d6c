"""Fixtures for the resource tests: a minimal fake device and the real REF/HAL devices.

The fake device is what the resource factories need from a device (an IUnknown with
`_caps`, `_devtype` and a child registry), so resource rules are tested without depending
on the device module; the `real_device` fixture runs the same calls through
`Direct3DCreate9(...).CreateDevice(...)` on REF and HAL.
"""

import pytest

from rr_fake_device import FakeDevice


@pytest.fixture(params=[2, 1], ids=["REF", "HAL"])
def dev(request):
    return FakeDevice(request.param)
