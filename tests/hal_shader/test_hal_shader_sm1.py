"""HAL's vs_1_1 and ps_1_x against the exact expectations of REF's SM1 tests.

The case table is REF's own: every test of tests/ref_shader/test_ref_shader_ps1x_arith.py,
test_ref_shader_ps1x_tex.py and test_ref_shader_vs11.py that runs its program through the
`ps1x` / `vs` helpers runs here again, with each of its parameter sets, after those helpers
are replaced by ones that run the program on HAL (`shader_translate.translate`, ps_1_x in
`hal/shader_ps1x.py`). The hand-computed values the REF tests assert are then asserted of
HAL's arrays: one expectation, two implementations.
"""

from __future__ import annotations

import itertools
import os
import sys

import numpy as np
import pytest
from _pytest.mark.structures import ParameterSet

from pyd3d9.hal.shader_ps1x import Ps1xFunction
from pyd3d9.hal.shader_translate import translate
from pyd3d9.ref.shader_vm import QuadResult
from pyd3d9.shader import ShaderConstants

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "ref_shader"))
import rs_helpers  # noqa: E402
import test_ref_shader_ps1x_arith as ref_arith  # noqa: E402
import test_ref_shader_ps1x_tex as ref_tex  # noqa: E402
import test_ref_shader_vs11 as ref_vs11  # noqa: E402

F = np.float32
#: What the REF tests call their programs through, per module: the helper names replaced.
_HELPERS = {ref_arith: ("ps1x",), ref_tex: ("ps1x",), ref_vs11: ("vs",)}
#: Helpers that run REF's interpreter directly: tests calling them are REF-only.
_REF_ONLY = frozenset(("run_ps1x", "run_quad", "run_vertex", "quad", "device_caps",
                       "from_states"))


def array_sampler(sample):
    """HAL's array callback around a REF test's per-pixel sampler, called row by row (the
    rows are the pixels in quad order, as REF calls it per pixel)."""
    if sample is None:
        return None

    def call(stage, coords, ddx, ddy, bias, lod):
        rows = [sample(stage, tuple(coords[k]), None if ddx is None else tuple(ddx[k]),
                       None if ddy is None else tuple(ddy[k]), bias[k], lod)
                for k in range(coords.shape[0])]
        return np.array([[F(x) for x in row] for row in rows], F)
    return call


def hal_ps1x(text, inputs, f=(), stages=(), sample=None):
    """`rs_helpers.ps1x` on HAL: one quad through `Ps1xFunction.run_quads`."""
    lanes = [inputs] * 4 if isinstance(inputs, dict) else list(inputs)
    fn = translate(rs_helpers.program(text))
    assert isinstance(fn, Ps1xFunction)
    keys = sorted({key for lane in lanes for key in lane})
    arrays = {key: np.array([[lane.get(key, (0, 0, 0, 0)) for lane in lanes]], F)
              for key in keys}
    out, killed = fn.run_quads(arrays, ShaderConstants(f=f), 1, array_sampler(sample),
                               stages=stages)
    return QuadResult(tuple({key: tuple(value[0, lane]) for key, value in out.items()}
                            for lane in range(4)),
                      tuple(bool(k) for k in killed[0]))


def hal_vs(body, inputs=None, f=(), i=(), b=(), version="vs_3_0", sample=None):
    """`rs_helpers.vs` on HAL: the same program text, one vertex through `run_vertices`."""
    assert version != "vs_3_0" and sample is None
    text = version + "\n" + "".join(f"dcl_texcoord{k} v{k}\n" for k in range(4)) + body
    fn = translate(rs_helpers.program(text))
    arrays = {(1, k): np.array([v], F) for k, v in (inputs or {}).items()}
    out = fn.run_vertices(arrays, ShaderConstants(f=f, i=i, b=b), 1)
    return {key: tuple(value[0]) for key, value in out.items()}


_REPLACEMENTS = {"ps1x": hal_ps1x, "vs": hal_vs}


def _parameter_sets(fn):
    """(id, kwargs) of every parameter combination of a test's parametrize marks."""
    axes = []
    for mark in getattr(fn, "pytestmark", []):
        if mark.name != "parametrize":
            continue
        names, values = mark.args[0], mark.args[1]
        names = [n.strip() for n in names.split(",")] if isinstance(names, str) else list(names)
        ids = mark.kwargs.get("ids")
        axis = []
        for k, v in enumerate(values):
            if isinstance(v, ParameterSet):
                v = v.values if len(names) > 1 else v.values[0]
            vals = v if len(names) > 1 else (v,)
            label = ids[k] if ids else str(k)
            axis.append((label, dict(zip(names, vals))))
        axes.append(axis)
    for combo in itertools.product(*axes):
        kwargs = {}
        for _label, part in combo:
            kwargs.update(part)
        yield "-".join(label for label, _ in combo), kwargs


def _names_used(module, fn, seen=None):
    """The global names a test reads, through the module's own helper functions too."""
    seen = set() if seen is None else seen
    codes = [fn.__code__]
    while codes:
        code = codes.pop()
        codes.extend(c for c in code.co_consts if hasattr(c, "co_names"))
        for name in code.co_names:
            if name in seen:
                continue
            seen.add(name)
            helper = vars(module).get(name)
            if callable(helper) and getattr(helper, "__module__", None) == module.__name__:
                _names_used(module, helper, seen)
    return seen


def _cases():
    cases = []
    for module, helpers in _HELPERS.items():
        for name, fn in sorted(vars(module).items()):
            if not name.startswith("test_") or not callable(fn):
                continue
            used = _names_used(module, fn)
            if not used & set(helpers) or used & _REF_ONLY:
                continue
            for label, kwargs in _parameter_sets(fn):
                case_id = f"{module.__name__[len('test_ref_shader_'):]}:{name[5:]}"
                cases.append(pytest.param(module, name, helpers, kwargs,
                                          id=case_id + (f"[{label}]" if label else "")))
    return cases


CASES = _cases()


def test_the_case_table_holds_every_sm1_instruction_test():
    """The table is not silently empty: REF's SM1 tests arrive here (by their count)."""
    names = {c.values[1] for c in CASES}
    assert len(CASES) >= 90
    for expected in ("test_texbem_perturbs_its_coordinate_with_its_own_stages_matrix",
                     "test_texm3x3spec_rounds_each_step_in_float32", "test_bem_applies_the_"
                     "bump_matrix_of_the_destination_stage", "test_expp_has_the_vs_1_1_four_"
                     "part_result", "test_mov_to_a0_floors"):
        assert expected in names


@pytest.mark.parametrize("module, name, helpers, kwargs", CASES)
def test_hal_meets_the_ref_sm1_expectation(monkeypatch, module, name, helpers, kwargs):
    for helper in helpers:
        monkeypatch.setattr(module, helper, _REPLACEMENTS[helper])
    getattr(module, name)(**kwargs)
