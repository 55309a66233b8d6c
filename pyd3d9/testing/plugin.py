"""The pytest face of the harness: fixtures that run a test on both devices.

- `devtype`: parametrizes a test over D3DDEVTYPE_REF and D3DDEVTYPE_HAL (ids "REF", "HAL").
- `d3d9_device`: a fresh headless device of that type (64×64 A8R8G8B8 with D24S8 unless the
  test says otherwise with ``@pytest.mark.d3d9_device(width=…, height=…, fmt=…, depth=…)``),
  released after the test; read what it drew with `pyd3d9.testing.read_render_target`.
- `d3d9_compare`: ``d3d9_compare(scene, max_diff=0, max_share=0.0, allow_blank=False,
  **render_kwargs)`` asserts REF and HAL agree and that the scene drew something (see
  `assert_devices_match`), writing failure images under `tmp_path`.
"""

from __future__ import annotations

import pytest

from ..constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF
from .compare import assert_devices_match
from .harness import HeadlessDevice


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "d3d9_device(width=64, height=64, fmt=D3DFMT_A8R8G8B8, depth=D3DFMT_D24S8): "
                   "the target the d3d9_device fixture creates")


@pytest.fixture(params=[D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def devtype(request):
    """The D3DDEVTYPE a test runs on: once REF, once HAL."""
    return request.param


@pytest.fixture
def d3d9_device(request, devtype):
    """A fresh headless IDirect3DDevice9 of type `devtype`, released after the test."""
    marker = request.node.get_closest_marker("d3d9_device")
    target = HeadlessDevice(devtype, **(marker.kwargs if marker else {}))
    try:
        yield target.device
    finally:
        target.release()


@pytest.fixture
def d3d9_compare(tmp_path):
    """A callable asserting that a scene renders the same on REF and HAL."""
    def compare(scene, max_diff: int = 0, max_share: float = 0.0, name: str | None = None,
                allow_blank: bool = False, **render_kwargs):
        return assert_devices_match(scene, max_diff, max_share, out_dir=tmp_path, name=name,
                                    allow_blank=allow_blank, **render_kwargs)
    return compare
