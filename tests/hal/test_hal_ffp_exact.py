"""HAL draws lit, fogged and blended scenes to the exact pixels of REF's hand-computed tests.

The scenes and their expected pixels are those of tests/ref/test_ref_ffp_{lit,
lit_extremes,fog,blend}.py: each expected value there is a float64 evaluation of a contract
§11 formula written out in the test (never a device's output). Here the same test bodies
run with their drawing helper (`ffp_ref.draw`) handing the packet to `HalDevice` instead of
`RefDevice` (and `pyd3d9.ref.device.RefDevice`, which one test imports in its body), so HAL is held to the same independent values.
"""

from __future__ import annotations

import importlib
import inspect
import itertools
import sys
from pathlib import Path

import pytest

from pyd3d9.hal.device import HalDevice
from pyd3d9.ref import device as ref_device

_REF_TESTS = Path(__file__).resolve().parent.parent / "ref"
if str(_REF_TESTS) not in sys.path:
    sys.path.insert(0, str(_REF_TESTS))

MODULES = ("test_ref_ffp_lit", "test_ref_ffp_lit_extremes", "test_ref_ffp_fog",
           "test_ref_ffp_blend")
#: Tests that do not draw through `ffp_ref.draw` (they draw through the runtime on both
#: devices already, or inspect REF-only objects).
NOT_THROUGH_DRAW = {"test_lit_triangle_through_the_public_api",
                    "test_ffp_layout_carries_fog_when_fogging_per_vertex"}


def _cases():
    """(module, test name, keyword arguments) of every drawing REF test and parameter set."""
    out = []
    for name in MODULES:
        mod = importlib.import_module(name)
        for fname, fn in sorted(vars(mod).items()):
            if not fname.startswith("test_") or not inspect.isfunction(fn) or fname in NOT_THROUGH_DRAW:
                continue
            if "ffp_ref" not in inspect.getsource(mod) or "monkeypatch" in inspect.signature(fn).parameters:
                continue
            grids = []
            for mark in getattr(fn, "pytestmark", []):
                if mark.name != "parametrize":
                    continue
                names = [n.strip() for n in mark.args[0].split(",")] if isinstance(mark.args[0], str) \
                    else list(mark.args[0])
                rows = []
                for value in mark.args[1]:
                    value = value.values if hasattr(value, "values") else value
                    rows.append(dict(zip(names, value if len(names) > 1 else (value,))))
                grids.append(rows)
            for combo in itertools.product(*grids) if grids else [()]:
                kwargs = {}
                for part in combo:
                    kwargs.update(part)
                ident = f"{name[9:]}::{fname}" + (f"[{'-'.join(map(repr, kwargs.values()))}]"[:80]
                                                  if kwargs else "")
                out.append(pytest.param(name, fname, kwargs, id=ident))
    return out


CASES = _cases()


def test_cases_cover_lighting_fog_and_blending():
    names = {c.values[1] for c in CASES}
    assert len(CASES) >= 40
    assert {"test_spot_light_cone_and_falloff", "test_table_fog_z_sees_depth_bias",
            "test_indexed_blend", "test_tweening_position1", "test_specular_alpha_fog"} <= names


@pytest.mark.parametrize("module,name,kwargs", CASES)
def test_hal_draws_refs_expected_pixels(monkeypatch, module, name, kwargs):
    mod = importlib.import_module(module)
    ffp_ref = importlib.import_module("ffp_ref")
    drawn = []

    class Hal(HalDevice):
        def draw(self, packet):
            drawn.append(packet)
            return super().draw(packet)
    monkeypatch.setattr(ffp_ref, "RefDevice", Hal)
    if "RefDevice" in vars(mod):
        monkeypatch.setattr(mod, "RefDevice", Hal)
    monkeypatch.setattr(ref_device, "RefDevice", Hal)     # tests that import it in their body
    getattr(mod, name)(**kwargs)
    assert drawn, f"{name} drew nothing through the device"
