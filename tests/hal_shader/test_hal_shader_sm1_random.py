"""ps_1_x and vs_1_1 on HAL and REF with random inputs, special values and stage states:
the same bits (contract §16.1). The fxc-assembled corpus programs (tests/shader_data ps1*,
vs1*) and one program per texture-address instruction family."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hs_helpers import ArraySampler, assert_same, bits, diff_vertices, program, ref_sample, values
from pyd3d9.hal.shader_translate import translate
from pyd3d9.ref.shader_vm import run_quad
from pyd3d9.shader import ShaderConstants, decode_program
from pyd3d9.shader.ps1x import StageInputs

F = np.float32
DATA = Path(__file__).resolve().parent.parent / "shader_data"
QUADS = 6

PROGRAMS = {
    "tex-projected-texcoord": "ps_1_3\ntex t0\ntexcoord t1\ntex t2\nmad r0, t0, t1, t2\n",
    "texbem-texbeml": "ps_1_1\ntex t0\ntexbem t1, t0\ntexbeml t2, t0_bx2\nadd r0, t1, t2\n",
    "texreg2": "ps_1_2\ntex t0\ntexreg2ar t1, t0\ntexreg2gb t2, t0\ntexreg2rgb t3, t0\n"
               "mad r0, t1, t2, t3\n",
    "texm3x3spec": "ps_1_1\ndef c4, 0.25, -0.5, 1, 0\ntex t0\ntexm3x3pad t1, t0\n"
                   "texm3x3pad t2, t0\ntexm3x3spec t3, t0, c4\nmov r0, t3\n",
    "texm3x3vspec": "ps_1_1\ntex t0\ntexm3x3pad t1, t0_bx2\ntexm3x3pad t2, t0_bx2\n"
                    "texm3x3vspec t3, t0_bx2\nmov r0, t3\n",
    "texm3x3-texdp3": "ps_1_3\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3 t3, t0\n"
                      "mul r0, t3, t0\n",
    "texdp3tex": "ps_1_2\ntex t0\ntexdp3tex t1, t0\ntexdp3 t2, t0\nsub_x2 r0, t1, t2\n",
    "texkill-texm3x2depth": "ps_1_3\ntexkill t0\ntex t1\ntexm3x2pad t2, t1\n"
                            "texm3x2depth t3, t1\nmov r0, t1\n",
    "ps14-phase-texkill-cnd": "ps_1_4\ndef c4, 0.5, 0.25, 0.75, 0.6\ntexld r0, t0\n"
                              "texcrd r1.rgb, t1\nbem r3.rg, r1, r0\nphase\ntexld r3, r3\n"
                              "texld r4, r1_dz.xyz\ntexkill r0\ncnd r0, r4, r3, c4\n"
                              "mul_x4 r0.rgb, r0, v0\n+mov_d2 r0.a, r3_bias\n",
}
CORPUS = sorted(p.stem for p in DATA.glob("ps1*.bin"))


def _corpus(name):
    words = np.frombuffer(DATA.joinpath(f"{name}.bin").read_bytes(), "<u4")
    return decode_program(words, "vs" if name.startswith("vs") else "ps", name)


def _stages(rng):
    return tuple(StageInputs(tuple(float(x) for x in values(rng, 4, 0.1)),
                             float(values(rng, 1, 0.1)[0]), float(values(rng, 1, 0.1)[0]),
                             int(rng.choice([0, 0x103, 0x104, 0x102])))
                 for _ in range(8))


def diff_ps1x(p, inputs, constants, stages):
    """REF's run_quad per quad and HAL's `run_quads` on the same stages: the same bits."""
    hal, killed = translate(p).run_quads(inputs, constants, QUADS, ArraySampler(),
                                         stages=stages)
    runs = [run_quad(p, [{k: tuple(v[q, px]) for k, v in inputs.items()} for px in range(4)],
                     constants, ref_sample, stages) for q in range(QUADS)]
    keys = sorted({k for r in runs for lane in r.outputs for k in lane})
    ref = {k: np.array([[lane[k] for lane in r.outputs] for r in runs], F) for k in keys}
    assert_same(ref, hal)
    assert (killed == np.array([r.killed for r in runs])).all()
    return hal, killed


@pytest.mark.parametrize("name", sorted(PROGRAMS) + CORPUS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ps_1_x_matches_ref(name, seed):
    p = program(PROGRAMS[name]) if name in PROGRAMS else _corpus(name)
    rng = np.random.RandomState(seed)
    specials = 0.1 * seed
    inputs = {(t, k): values(rng, (QUADS, 4, 4), specials) * F(0.25)
              for t in (1, 3) for k in range(4)}
    constants = ShaderConstants(f=[tuple(values(rng, 4, specials)) for _ in range(8)])
    hal, _killed = diff_ps1x(p, inputs, constants, _stages(rng))
    assert bits(hal[(8, 0)]).any()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vs_1_1_matches_ref(seed):
    rng = np.random.RandomState(seed)
    p = _corpus("vs11_basic")
    keys = {(t, i) for t, i, *_ in p.inputs}
    f = [tuple(values(rng, 4, 0.05 * seed)) for _ in range(96)]
    out = diff_vertices(p, {k: values(rng, (16, 4), 0.05 * seed) for k in keys},
                        ShaderConstants(f=f), 16)
    assert out and any(bits(v).any() for v in out.values())


@pytest.mark.parametrize("seed", [0, 1])
def test_vs_1_1_address_and_expp_match_ref(seed):
    rng = np.random.RandomState(seed)
    text = ("vs_1_1\ndcl_position v0\ndcl_texcoord v1\nmov a0.x, v1.x\nexpp r0, v0.y\n"
            "mov oPos, c[a0.x + 4]\nadd oT0, r0, v0\nexpp oT1.xz, v1.w\nmov oD0, c[a0.x]\n")
    inputs = {(1, 0): values(rng, (32, 4), 0.2), (1, 1): values(rng, (32, 4), 0.2)}
    f = [tuple(values(rng, 4, 0.1)) for _ in range(16)]
    out = diff_vertices(text, inputs, ShaderConstants(f=f), 32)
    assert bits(out[(6, 1)]).any()
