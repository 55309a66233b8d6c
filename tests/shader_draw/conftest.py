"""Every shader-draw scene runs on both devices: a test that does not choose its device
(no `devtype` argument) is parametrized over REF and HAL through `sd_helpers.render`'s
default device."""

import pytest

import sd_helpers
from pyd3d9.constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF


@pytest.fixture(autouse=True)
def scene_device(request):
    """The device `sd_helpers.render` draws on when a test does not name one."""
    device = getattr(request, "param", D3DDEVTYPE_REF)
    before, sd_helpers.DEFAULT_DEVICE = sd_helpers.DEFAULT_DEVICE, device
    yield device
    sd_helpers.DEFAULT_DEVICE = before


def pytest_generate_tests(metafunc):
    if "devtype" not in metafunc.fixturenames:
        metafunc.parametrize("scene_device", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL],
                             ids=["REF", "HAL"], indirect=True)
