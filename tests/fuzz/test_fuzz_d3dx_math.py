"""Every public d3dx.math function, each argument replaced by each junk value in turn, starting
from arguments it accepts: the call returns or raises a D3DError, never a numpy traceback."""

from __future__ import annotations

import inspect
import itertools

import numpy as np
import pytest

import d3dx.math as dm
from d3dx.math import *  # noqa: F403
from fuzz_helpers import JUNK, outcome
from pyd3d9.errors import InvalidCallError

SAMPLES = [D3DXVECTOR3(1, 2, 3), D3DXMATRIX(*range(16)), D3DXQUATERNION(0, 0, 0, 1),
           D3DXVECTOR2(1, 2), D3DXVECTOR4(1, 2, 3, 4), D3DXPLANE(0, 1, 0, 0),
           D3DXCOLOR(1, 0, 0, 1), 0.5, 2, None]
FUNCTIONS = sorted(n for n in dir(dm)
                   if n.startswith("D3DX") and inspect.isfunction(getattr(dm, n)))
MATH_JUNK = JUNK + (-0.0, 1e308, float("-inf"))


def _required(f) -> int:
    return len([p for p in inspect.signature(f).parameters.values()
                if p.default is inspect.Parameter.empty and p.kind == p.POSITIONAL_OR_KEYWORD])


def _accepted_args(f, n):
    """The first combination of SAMPLES that `f` accepts (the junk replaces one at a time)."""
    for args in itertools.islice(itertools.product(SAMPLES, repeat=n), 400):
        try:
            f(*args)
            return args
        except Exception:  # noqa: BLE001 - looking for a valid call only
            continue
    return (SAMPLES[0],) * n


@pytest.mark.parametrize("name", FUNCTIONS)
def test_function_with_junk(name):
    f = getattr(dm, name)
    n = _required(f)
    base = _accepted_args(f, n)
    for i in range(n):
        for junk in MATH_JUNK:
            args = list(base)
            args[i] = junk
            outcome(f, *args)


@pytest.mark.parametrize("call, words", [
    (lambda: D3DXToRadian("x"), ("degree",)),                      # was ValueError
    (lambda: D3DXToDegree([]), ("radian",)),                       # was TypeError
    (lambda: D3DXFloat32To16Array("x"), ("pIn",)),                 # was ValueError
    (lambda: D3DXFloat32To16Array([object()]), ("pIn",)),          # was TypeError
    (lambda: D3DXFloat16To32Array(b"abc"), ("pIn", "3 bytes")),    # was ValueError
    (lambda: D3DXSHEvalDirection(2**32, D3DXVECTOR3(0, 0, 1)), ("Order", "UINT")),  # ValueError
    (lambda: D3DXSHAdd(2, ["a"] * 4, [0.0] * 4), ("pA",)),
])
def test_d3dx_math_regressions(call, words):
    with pytest.raises(InvalidCallError) as e:
        call()
    for w in words:
        assert w in str(e.value)


def test_d3dx_math_fixes_keep_valid_calls():
    assert D3DXToRadian(np.float32(180)) == D3DXToRadian(180)
    assert D3DXFloat16To32Array(b"\x00\x3c").tolist() == [1.0]
    assert D3DXFloat32To16Array([1.0, -2.0]).tolist() == [0x3C00, 0xC000]
    assert D3DXSHEvalDirection(7, D3DXVECTOR3(0, 0, 1)).tolist() == [0.0] * 49
