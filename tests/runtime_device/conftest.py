"""Fixtures for the device-side runtime tests: an IDirect3D9 and devices of both types."""

from __future__ import annotations

import pytest

from pyd3d9.constants import (D3D_SDK_VERSION, D3DCREATE_HARDWARE_VERTEXPROCESSING,
                              D3DDEVTYPE_HAL, D3DDEVTYPE_REF)
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from device_test_helpers import present_params

DEVTYPES = [pytest.param(D3DDEVTYPE_REF, id="REF"), pytest.param(D3DDEVTYPE_HAL, id="HAL")]


@pytest.fixture
def d3d():
    return Direct3DCreate9(D3D_SDK_VERSION)


@pytest.fixture(params=DEVTYPES)
def devtype(request):
    return request.param


@pytest.fixture
def make_device(d3d, devtype):
    """make_device(**present_overrides, flags=...) -> a device of the parametrized type."""
    def make(flags=D3DCREATE_HARDWARE_VERTEXPROCESSING, **overrides):
        return d3d.CreateDevice(0, devtype, None, flags, present_params(**overrides))
    return make


@pytest.fixture
def device(make_device):
    return make_device()
