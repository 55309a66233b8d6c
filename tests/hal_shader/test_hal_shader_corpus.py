"""Shaders written by Microsoft's compiler (tests/shader_data) on HAL and REF: same bits."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hs_helpers import diff_quads, diff_vertices, values
from pyd3d9.shader import ShaderConstants, decode_program

DATA = Path(__file__).resolve().parent.parent / "shader_data"
NAMES = sorted(p.stem for p in DATA.glob("*.bin")
               if not p.stem.startswith(("ps1", "vs1")))


def _program(name):
    words = np.frombuffer(DATA.joinpath(f"{name}.bin").read_bytes(), "<u4")
    return decode_program(words, "vs" if name.startswith("vs") else "ps", name)


def test_the_corpus_has_every_sm2_and_sm3_kind():
    versions = {(_program(n).kind, _program(n).version) for n in NAMES}
    assert {("vs", (2, 0)), ("vs", (2, 1)), ("vs", (3, 0)), ("ps", (2, 0)), ("ps", (2, 1)),
            ("ps", (3, 0))} <= versions


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compiled_shader_matches_ref(name, seed):
    p = _program(name)
    rng = np.random.RandomState(seed)
    f = [tuple(values(rng, 4, 0.05 * seed)) for _ in range(64)]
    ints = [(int(rng.randint(0, 5)), int(rng.randint(0, 4)), 1, 0) for _ in range(16)]
    constants = ShaderConstants(f=f, i=ints, b=[bool(rng.randint(2)) for _ in range(16)])
    keys = {(t, i) for t, i, *_ in p.inputs}
    if p.kind == "vs":
        out = diff_vertices(p, {k: values(rng, (16, 4), 0.05 * seed) for k in keys}, constants,
                            16)
    else:
        out, _ = diff_quads(p, {k: values(rng, (6, 4, 4), 0.05 * seed) for k in keys},
                            constants, 6)
    assert out and all(np.isfinite(v).any() for v in out.values())
