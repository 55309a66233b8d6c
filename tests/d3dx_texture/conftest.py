"""Fixtures for the d3dx texture tests: a small REF or HAL device per test."""

import pytest

from pyd3d9.testing.harness import HeadlessDevice


@pytest.fixture(params=[2, 1], ids=["REF", "HAL"])
def dev(request):
    target = HeadlessDevice(request.param, 16, 16)
    try:
        yield target.device
    finally:
        target.release()
