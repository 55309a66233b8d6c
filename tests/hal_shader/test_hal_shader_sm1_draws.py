"""vs_1_1 and ps_1_1 … ps_1_4 in draws: REF and HAL agree bit for bit (contract §16.1, §17).

The scenes of test_hal_shader_draws.py: three overlapping random triangles, mip-mapped
textures on stages 0-3 (trilinear), a vs_1_1 program feeding colours and four texture
coordinate sets, and ps_1_x programs over the texture-address instructions (tex,
texbem/texbeml with the stages' bump states, texreg2*, texm3x2*/texm3x3* including the
reflections, texkill, texm3x2depth / texdepth with the depth test and an occlusion count)
and the combiners (cnd, co-issue, phase, bem, modifiers, shifts). Each scene must draw
something on REF, and the pictures and the sample counts must be equal.
"""

from __future__ import annotations

import pytest

from pyd3d9.constants import (D3DTSS_BUMPENVLOFFSET, D3DTSS_BUMPENVLSCALE, D3DTSS_BUMPENVMAT00,
                              D3DTSS_BUMPENVMAT01, D3DTSS_BUMPENVMAT10, D3DTSS_BUMPENVMAT11,
                              D3DTSS_TEXTURETRANSFORMFLAGS)
from pyd3d9.testing import assert_devices_match
from test_hal_shader_draws import H, W, _float_state, _triangles, scene
#: Constants of both programs (ps_1_x reads them clamped to [−1, 1]).
CONSTANTS = ((0.5, 0, 0, 0), (1, 0.5, 0.25, 1), (2, 3, 1, 1), (0.1, -0.2, 0, 0),
             (3.7, 0, 0, 0), (0.25, -0.5, 0.75, 0.5), (-0.75, 0.5, 0.25, -0.25),
             (0.3, 0.6, -0.4, 0.9))

#: vs_1_1: perspective w from z, four coordinate sets with w components, a0 by mov
#: (floored: c4.x = 3.7 gives a0.x = 3, so c[a0.x + 2] is c5), expp's four parts.
VS11 = """vs_1_1
dcl_position v0
dcl_color v1
dcl_texcoord v2
mul r0.xy, v0, v0.z
mov r0.zw, v0.z
mul r0.z, r0.z, c0.x
mov oPos, r0
mov oD0, v1
expp r1, v0.z
mul oD1, r1, c5
mov oT0, v2
mad oT1, v2.yxyx, c2, c3
mov a0.x, c4.x
add oT2, v2.xyxy, c[a0.x + 2]
mad oT3, v2.xyyx, c1, c6
mov oT2.w, v0.z
mov oT3.w, c7.y
"""

PS = {
    "ps_1_1-tex-cnd-coissue": """ps_1_1
def c4, 0.5, 0.25, 0.75, 0.6
tex t0
tex t1
mul r0, t0, v0
lrp r1, c4, t1, r0
mad_x2 r1, r1, v1, c1
mul r0.rgb, t0_bx2, v1
+add r0.a, t1, -c3
cnd r0, r0.a, r1, t0
""",
    "ps_1_1-texbem-texbeml": """ps_1_1
tex t0
texbem t1, t0
texbeml t2, t0_bx2
mul r0, t1, t2
add_d2 r0, r0, v0
""",
    "ps_1_2-texreg2": """ps_1_2
tex t0
texreg2ar t1, t0
texreg2gb t2, t0
texreg2rgb t3, t0
mul r0, t1, t2
mad r0, t3, v0, r0
""",
    "ps_1_1-texm3x3vspec": """ps_1_1
tex t0
texm3x3pad t1, t0_bx2
texm3x3pad t2, t0_bx2
texm3x3vspec t3, t0_bx2
mul r0, t3, v0
""",
    "ps_1_1-texm3x3spec": """ps_1_1
def c4, 0.25, 0.5, 1, 0
tex t0
texm3x3pad t1, t0
texm3x3pad t2, t0
texm3x3spec t3, t0, c4
mov r0, t3
""",
    "ps_1_2-texm3x2tex": """ps_1_2
tex t0
texm3x2pad t1, t0_bx2
texm3x2tex t2, t0_bx2
mov r0, t2
""",
    "ps_1_2-texm3x3tex": """ps_1_2
tex t0
texm3x3pad t1, t0
texm3x3pad t2, t0
texm3x3tex t3, t0
mul r0, t3, v0
""",
    "ps_1_2-texdp3tex-texdp3": """ps_1_2
tex t0
texdp3tex t1, t0
texdp3 t2, t0
mad r0, t1, t2, v0
""",
    "ps_1_3-texm3x3": """ps_1_3
tex t0
texm3x3pad t1, t0
texm3x3pad t2, t0
texm3x3 t3, t0
mul r0, t3, t0
""",
    "ps_1_3-texkill-texm3x2depth": """ps_1_3
tex t0
texkill t1
texm3x2pad t2, t0
texm3x2depth t3, t0
mov r0, t0
""",
    "ps_1_4-phase-bem-texdepth-texkill": """ps_1_4
def c4, 0.5, 0.25, 0.75, 0.6
texld r0, t0
texcrd r1.rgb, t1
texld r2, t2_dz.xyz
bem r3.rg, r1, r0
phase
texld r3, r3
texld r4, r1
texkill r2
texcrd r5.rgb, t3
texdepth r5
cnd r0, r4, r3, c4
mul_x2 r0.rgb, r0, v0
+mov r0.a, r2_bias
""",
}


#: Bump-environment states of stages 1-3 (texbem / texbeml / bem read their own stage's).
STAGE_STATES = {
    1: {D3DTSS_BUMPENVMAT00: 0.25, D3DTSS_BUMPENVMAT01: -0.125, D3DTSS_BUMPENVMAT10: 0.5,
        D3DTSS_BUMPENVMAT11: 0.375},
    2: {D3DTSS_BUMPENVMAT00: -0.5, D3DTSS_BUMPENVMAT01: 0.25, D3DTSS_BUMPENVMAT10: 0.125,
        D3DTSS_BUMPENVMAT11: 0.75, D3DTSS_BUMPENVLSCALE: 1.5, D3DTSS_BUMPENVLOFFSET: -0.25},
    3: {D3DTSS_BUMPENVMAT00: 0.75, D3DTSS_BUMPENVMAT11: -0.5},
}


def sm1_scene(ps, vs=VS11, seed=0, projected=False):
    """`test_hal_shader_draws.scene` with the programs, 4 textures, the stage states and
    (with `projected`) D3DTTFF_PROJECTED | COUNT4 on stage 1."""
    def setup(dev):
        for s, states in STAGE_STATES.items():
            for state, value in states.items():
                dev.SetTextureStageState(s, state, _float_state(value))
        if projected:
            dev.SetTextureStageState(1, D3DTSS_TEXTURETRANSFORMFLAGS, 0x104)
    return scene(vs=vs, ps=ps, verts=_triangles(3, seed), setup=setup, textures=4,
                 f=CONSTANTS)


@pytest.mark.parametrize("name", sorted(PS))
def test_ref_and_hal_draw_ps_1_x_alike(name):
    cmp = assert_devices_match(sm1_scene(PS[name]), width=W, height=H, count_samples=True,
                               name=name)
    assert cmp.ref.samples > 0


def test_projected_tex_of_ps_1_1_alike():
    """D3DTTFF_PROJECTED | COUNT4 on stage 1 divides t1 by its w (oT1.w from the VS)."""
    ps = "ps_1_1\ntex t0\ntex t1\nadd r0, t0, t1\n"
    plain = assert_devices_match(sm1_scene(ps), width=W, height=H, name="plain")
    projected = assert_devices_match(sm1_scene(ps, projected=True), width=W, height=H,
                                     name="projected")
    assert (plain.ref.raw != projected.ref.raw).any()


def test_texkill_and_depth_replacement_change_what_is_drawn():
    """The kill and depth programs are not no-ops: without texkill / texm3x2depth the same
    scene gives another picture or another sample count on REF."""
    name = "ps_1_3-texkill-texm3x2depth"
    full = assert_devices_match(sm1_scene(PS[name]), width=W, height=H, count_samples=True)
    bare = assert_devices_match(sm1_scene("ps_1_3\ntex t0\nmov r0, t0\n"), width=W, height=H,
                                count_samples=True)
    assert full.ref.samples != bare.ref.samples
    assert (full.ref.raw != bare.ref.raw).any()


@pytest.mark.parametrize("seed", [1, 2])
def test_vs_1_1_with_the_fixed_function_pixel_stage_alike(seed):
    """vs_1_1 feeding the fixed-function texture stages (stage s reads oT[TEXCOORDINDEX])."""
    assert_devices_match(scene(vs=VS11, verts=_triangles(3, seed), f=CONSTANTS), width=W,
                         height=H, count_samples=True)
