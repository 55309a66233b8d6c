"""Texture transforms (D3DTS_TEXTUREn with TEXTURETRANSFORMFLAGS, contract §14) on both
devices, read at the pixel on vertex 0 (barycentrics (1, 0, 0), w = 1: the vertex's own
value). The cases after "wine_" are the checks of Wine's `texture_transform_flags_test`
(which passes on Windows), as coordinate values instead of texel colours.
"""

import numpy as np
import pytest

from pyd3d9.constants import (D3DFVF_TEX1, D3DFVF_TEXCOORDSIZE1, D3DFVF_TEXCOORDSIZE3,
                              D3DFVF_TEXCOORDSIZE4, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DTS_TEXTURE0,
                              D3DTS_TEXTURE1, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT1,
                              D3DTTFF_COUNT2, D3DTTFF_COUNT3, D3DTTFF_COUNT4, D3DTTFF_PROJECTED)
from pyd3d9.varyings import TEXCOORD
from tc_helpers import DEVICES, capture

XYZ = [(-0.5, 0.5, 0.5), (1.0, 0.5, 0.5), (-0.5, -1.0, 0.5)]      # vertex 0 → pixel (2, 2)
RHW = [(2.0, 2.0, 0.5, 1.0), (8.0, 2.0, 0.5, 1.0), (2.0, 8.0, 0.5, 1.0)]
#: A matrix whose every entry is distinct, so each output picks out its own sum.
M = np.array([[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12], [13, 14, 15, 16]], np.float64) / 16


def _draw(devtype, fvf, coord, flags, matrix, positions=XYZ, stage_matrix=D3DTS_TEXTURE0):
    def setup(dev):
        dev.SetTransform(stage_matrix, matrix)
        dev.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, flags)
    verts = [p + tuple(coord if i == 0 else (0.0,) * len(coord)) for i, p in enumerate(positions)]
    seen = capture(devtype, fvf, verts, setup)
    assert seen.white(2, 2)
    return seen


def _product(t4, count):
    """The float64 product t·M (each sum exact here), first `count` components."""
    return (np.array(t4) @ M)[:count].astype(np.float32)


FVF_BY_K = {1: D3DFVF_XYZ | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE1(0), 2: D3DFVF_XYZ | D3DFVF_TEX1,
            3: D3DFVF_XYZ | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE3(0),
            4: D3DFVF_XYZ | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE4(0)}
COORD = (0.5, 0.25, 0.75, 2.0)


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("k", [1, 2, 3, 4])
@pytest.mark.parametrize("count", [2, 3, 4])
@pytest.mark.parametrize("projected", [False, True])
def test_count_extends_the_input_and_cuts_the_output(devtype, k, count, projected):
    """A k-float set becomes (t…, 1, 0…) before the matrix; COUNTn keeps n outputs, and
    PROJECTED changes nothing here (the pixel stage divides)."""
    flags = count | (D3DTTFF_PROJECTED if projected else 0)
    seen = _draw(devtype, FVF_BY_K[k], COORD[:k], flags, M)
    t4 = COORD[:k] + ((1.0,) + (0.0,) * (3 - k) if k < 4 else ())
    assert seen.layout.varyings[-1] == (TEXCOORD, 0, count)
    np.testing.assert_array_equal(seen.coord(0, 2, 2), _product(t4, count))


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("flags", [0, D3DTTFF_COUNT1, D3DTTFF_COUNT1 | D3DTTFF_PROJECTED, 5, 255])
def test_other_counts_pass_the_coordinate_through(devtype, flags):
    """DISABLE, COUNT1 (Windows does not transform with it), and counts above 4: the set
    as declared, whatever the matrix."""
    seen = _draw(devtype, FVF_BY_K[3], COORD[:3], flags, np.zeros((4, 4)))
    assert seen.layout.varyings[-1] == (TEXCOORD, 0, 3)
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32(COORD[:3]))


@pytest.mark.parametrize("devtype", DEVICES)
def test_each_stage_uses_its_own_matrix(devtype):
    """Stage 0's coordinate ignores D3DTS_TEXTURE1."""
    seen = _draw(devtype, FVF_BY_K[2], COORD[:2], D3DTTFF_COUNT2, np.zeros((4, 4)),
                 stage_matrix=D3DTS_TEXTURE1)
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32(COORD[:2]))


def _wine_matrix(entries):
    m = np.zeros(16)
    for i, v in entries.items():
        m[i] = v
    return m.reshape(4, 4)


WINE = [
    # zero matrix, COUNT2: (0, 0) (quad 2, black)
    ("wine_zero_count2", FVF_BY_K[2], (1.0, 1.0), D3DTTFF_COUNT2, {}, (0.0, 0.0)),
    # _31 = _42 = 1, COUNT4 on a 2D set: the 3rd input is 1, the 4th 0 (quad 3, green)
    ("wine_pad_count4", FVF_BY_K[2], (0.5, 0.5), D3DTTFF_COUNT4, {8: 1.0, 13: 1.0},
     (1.0, 0.0, 0.0, 0.0)),
    # _32 = 1, COUNT2 on (0.8, 0.2): v = the padded 1 (red)
    ("wine_translation_in_row_3", FVF_BY_K[2], (0.75, 0.25), D3DTTFF_COUNT2, {9: 1.0}, (0.0, 1.0)),
    # the same matrix with COUNT1: the coordinate unchanged (quad 4, 0x0033cc00)
    ("wine_count1_passes", FVF_BY_K[2], (0.75, 0.25), D3DTTFF_COUNT1, {9: 1.0}, (0.75, 0.25)),
    # v and w swapped, COUNT3 then COUNT2 (the w output is cut, not the input)
    ("wine_swap_count2", FVF_BY_K[3], (1.0, 0.5, 0.25), D3DTTFF_COUNT2,
     {0: 1.0, 6: 1.0, 9: 1.0, 15: 1.0}, (1.0, 0.25)),
    # identity, COUNT4 on a 2D set: (u, v, 1, 0) (blue on the volume)
    ("wine_identity_count4", FVF_BY_K[2], (0.0, 0.0), D3DTTFF_COUNT4,
     {0: 1.0, 5: 1.0, 10: 1.0, 15: 1.0}, (0.0, 0.0, 1.0, 0.0)),
    # _42 = 1, COUNT4 on a 3D set: the 4th input is 1 (green)
    ("wine_3d_fourth_is_one", FVF_BY_K[3], (1.0, 1.0, 1.0), D3DTTFF_COUNT4, {13: 1.0},
     (0.0, 1.0, 0.0, 0.0)),
    # a 1D set with mat2 (rotating the inputs): (u, 1, 0, 0) → (1, 0, 0, 1) (red)
    ("wine_1d_padding", FVF_BY_K[1], (1.0,), D3DTTFF_COUNT4, {3: 1.0, 4: 1.0, 9: 1.0, 14: 1.0},
     (1.0, 0.0, 0.0, 1.0)),
]


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("name, fvf, coord, flags, entries, expect", WINE, ids=[w[0] for w in WINE])
def test_wine_texture_transform_cases(devtype, name, fvf, coord, flags, entries, expect):
    seen = _draw(devtype, fvf, coord, flags, _wine_matrix(entries))
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32(expect))


@pytest.mark.parametrize("devtype", DEVICES)
def test_no_texcoords_give_no_varying(devtype):
    """No set at all, identity COUNT4 (Wine: black, so not (1, 0, 0, 0)): the coordinate is
    missing and the pixel stage reads 0."""
    seen = _draw(devtype, D3DFVF_XYZ, (), D3DTTFF_COUNT4, np.eye(4))
    assert not seen.layout.has(TEXCOORD, 0)


@pytest.mark.parametrize("devtype", DEVICES)
def test_pretransformed_vertices_are_not_transformed(devtype):
    """XYZRHW with a zero matrix and COUNT2 keeps the vertex coordinate (Wine's quad 4)."""
    seen = _draw(devtype, D3DFVF_XYZRHW | D3DFVF_TEX1, (0.0, 1.0), D3DTTFF_COUNT2,
                 np.zeros((4, 4)), positions=RHW)
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32([0.0, 1.0]))


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("count, expect", [(3, (0.25, 0.5, 1.0)), (4, (0.25, 0.5, 1.0, 0.0))])
def test_pretransformed_projected_coordinates_hold_the_divisor(devtype, count, expect):
    """XYZRHW under COUNTn | PROJECTED: the untransformed set, extended to n components by
    the (t…, 1, 0…) rule so that the pixel stage's divisor exists."""
    seen = _draw(devtype, D3DFVF_XYZRHW | D3DFVF_TEX1, (0.25, 0.5), count | D3DTTFF_PROJECTED,
                 M, positions=RHW)
    assert seen.layout.varyings[-1] == (TEXCOORD, 0, count)
    np.testing.assert_array_equal(seen.coord(0, 2, 2), np.float32(expect))
