"""Which (TEXCOORD, s) varyings a draw carries and what they hold (contract §14, §2.1):
the stages of the cascade only, the set TEXCOORDINDEX names, none for a missing set; and
the runtime rebuilds the layout when a stage state that shapes it changes."""

import numpy as np
import pytest

from pyd3d9.constants import (D3DFVF_TEX2, D3DFVF_TEX3, D3DFVF_TEXCOORDSIZE1, D3DFVF_TEXCOORDSIZE3,
                              D3DFVF_XYZRHW, D3DTOP_DISABLE, D3DTOP_MODULATE, D3DTSS_COLOROP,
                              D3DTSS_TEXCOORDINDEX, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT4,
                              D3DPT_TRIANGLELIST)
from pyd3d9.state import default_render_states, default_stage_states
from pyd3d9.testing import HeadlessDevice, draw_up, vertices
from pyd3d9.varyings import TEXCOORD, cascade_length, ffp_layout, texcoord_plan
from pyd3d9.fvf import declaration_from_fvf
from tc_helpers import DEVICES, capture

#: Three sets: set 0 (1 float), set 1 (2 floats), set 2 (3 floats).
FVF = D3DFVF_XYZRHW | D3DFVF_TEX3 | D3DFVF_TEXCOORDSIZE1(0) | D3DFVF_TEXCOORDSIZE3(2)
SETS = ((0.25,), (0.5, 0.75), (1.0, 1.25, 1.5))
VERTS = [(2.0, 2.0, 0.5, 1.0) + sum(SETS, ()), (8.0, 2.0, 0.5, 1.0) + (0.0,) * 6,
         (2.0, 8.0, 0.5, 1.0) + (0.0,) * 6]


def _stages(*pairs):
    """setup: stage s enabled (MODULATE) with TEXCOORDINDEX tci for each (s, tci)."""
    def setup(dev):
        for s, tci in pairs:
            dev.SetTextureStageState(s, D3DTSS_COLOROP, D3DTOP_MODULATE)
            dev.SetTextureStageState(s, D3DTSS_TEXCOORDINDEX, tci)
    return setup


def _texcoords(layout):
    return [(v.index, v.components) for v in layout if v.semantic == TEXCOORD]


@pytest.mark.parametrize("devtype", DEVICES)
def test_default_states_give_stage_0_its_set_0(devtype):
    """Default stages: the cascade is stage 0 alone, which reads set 0 as declared."""
    seen = capture(devtype, FVF, VERTS)
    assert _texcoords(seen.layout) == [(0, 1)]
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32(SETS[0]))
    assert seen.white(2, 2)


@pytest.mark.parametrize("devtype", DEVICES)
def test_texcoordindex_remaps_sets_to_stages(devtype):
    """Stage 0 reads set 2, stage 1 set 0, stage 2 set 2 again, stage 3 set 1."""
    seen = capture(devtype, FVF, VERTS, _stages((0, 2), (1, 0), (2, 2), (3, 1)))
    assert _texcoords(seen.layout) == [(0, 3), (1, 1), (2, 3), (3, 2)]
    for stage, index in ((0, 2), (1, 0), (2, 2), (3, 1)):
        np.testing.assert_array_equal(seen.coord(stage, 2, 2), np.float32(SETS[index]))
    assert seen.white(2, 2)


@pytest.mark.parametrize("devtype", DEVICES)
def test_missing_sets_and_stages_past_the_cascade_get_nothing(devtype):
    """Stage 0 names set 5 (not declared) and stage 1 set 9 (no such set): no varying. Stage
    2 reads set 1; stage 3 is DISABLE, so stage 4 (enabled, set 2) is past the cascade end."""
    def setup(dev):
        _stages((0, 5), (1, 9), (2, 1), (4, 2))(dev)
        dev.SetTextureStageState(3, D3DTSS_COLOROP, D3DTOP_DISABLE)
    seen = capture(devtype, FVF, VERTS, setup)
    assert _texcoords(seen.layout) == [(2, 2)]
    np.testing.assert_array_equal(seen.coord(2, 2, 2), np.float32(SETS[1]))


@pytest.mark.parametrize("devtype", DEVICES)
def test_an_unknown_colorop_ends_the_cascade(devtype):
    def setup(dev):
        _stages((1, 1))(dev)
        dev.SetTextureStageState(1, D3DTSS_COLOROP, 27)
    assert _texcoords(capture(devtype, FVF, VERTS, setup).layout) == [(0, 1)]


@pytest.mark.parametrize("devtype", DEVICES)
def test_layout_follows_stage_state_changes_between_draws(devtype):
    """Draws with the same FVF: SetTextureStageState of COLOROP, TEXCOORDINDEX and
    TEXTURETRANSFORMFLAGS each reshape the next draw's varyings (the runtime's cached
    layout is rebuilt)."""
    seen = []

    def stage(layout, values, ddx, ddy):
        seen.append(layout)
        return [np.ones((len(values), 4), np.float32)]

    steps = [(None, [(0, 1)]),
             ((1, D3DTSS_COLOROP, D3DTOP_MODULATE), [(0, 1), (1, 2)]),
             ((1, D3DTSS_TEXCOORDINDEX, 2), [(0, 1), (1, 3)]),
             ((0, D3DTSS_TEXCOORDINDEX, 7), [(1, 3)]),
             ((0, D3DTSS_TEXCOORDINDEX, 0), [(0, 1), (1, 3)]),
             ((1, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT4), [(0, 1), (1, 3)]),
             ((1, D3DTSS_COLOROP, D3DTOP_DISABLE), [(0, 1)])]
    with HeadlessDevice(devtype, 8, 8, depth=None) as hd:
        dev = hd.device
        dev._backend.pixel_stage_override = stage
        verts = vertices(FVF, VERTS)
        for change, expect in steps:
            if change is not None:
                dev.SetTextureStageState(*change)
            seen.clear()
            hd.draw(lambda d: draw_up(d, D3DPT_TRIANGLELIST, verts, FVF))
            assert seen and all(_texcoords(layout) == expect for layout in seen), change


def test_pretransformed_count_does_not_transform_the_layout():
    """COUNT4 on an XYZRHW draw keeps the set's own count (no transform applies), as the
    step above shows on the devices; a transformed draw gets COUNT components."""
    tss = default_stage_states()
    tss[0, D3DTSS_TEXTURETRANSFORMFLAGS] = D3DTTFF_COUNT4
    rs = default_render_states(64.0, True)
    rhw = declaration_from_fvf(FVF)
    xyz = declaration_from_fvf(0x2 | D3DFVF_TEX2)
    assert _texcoords(ffp_layout(rhw, D3DPT_TRIANGLELIST, rs, tss)) == [(0, 1)]
    assert _texcoords(ffp_layout(xyz, D3DPT_TRIANGLELIST, rs, tss)) == [(0, 4)]


def test_cascade_length():
    tss = default_stage_states()
    assert cascade_length(tss) == 1
    tss[:, D3DTSS_COLOROP] = D3DTOP_MODULATE
    assert cascade_length(tss) == 8
    tss[5, D3DTSS_COLOROP] = 0
    assert cascade_length(tss) == 5
    tss[0, D3DTSS_COLOROP] = D3DTOP_DISABLE
    assert cascade_length(tss) == 0
    assert texcoord_plan(declaration_from_fvf(FVF), default_render_states(64.0, True), tss) == ()
