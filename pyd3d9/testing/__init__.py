"""The REF-vs-HAL harness, for this project's tests and for users' own.

Render a scene function on one device (`render_on`), on both (`compare_devices`), or assert
they agree and get REF, HAL and heat-map PNGs when they don't (`assert_devices_match`).
`pyd3d9.testing` is also a pytest plugin (entry point ``pytest11: pyd3d9.testing``, or
``pytest_plugins = ["pyd3d9.testing"]``) giving the fixtures `devtype`, `d3d9_device` and
`d3d9_compare` (see `pyd3d9.testing.plugin`). `pyd3d9.testing.vertices` builds vertex data
for scenes from FVF codes.
"""

from .compare import Comparison, assert_devices_match, check_comparison, compare_devices, compare_results
from .harness import (HeadlessDevice, RenderResult, devtype_name, raw_to_rgba8, read_render_target,
                      render_on)
from .vertices import draw_up, fvf_dtype, primitive_count, vertices

__all__ = ["Comparison", "HeadlessDevice", "RenderResult", "assert_devices_match", "check_comparison",
           "compare_devices", "compare_results", "devtype_name", "draw_up", "fvf_dtype", "primitive_count",
           "raw_to_rgba8", "read_render_target", "render_on", "vertices"]

try:  # the fixtures exist only where pytest does (it is a test dependency, not a runtime one)
    import pytest as _pytest  # noqa: F401
except ImportError:  # pragma: no cover - exercised only without pytest installed
    pass
else:
    from .plugin import d3d9_compare, d3d9_device, devtype, pytest_configure  # noqa: F401
