"""Fog factors, the fog source a draw uses, and the fog blend, on REF and HAL (spec §5, §7,
§12.6; contract §11.4). Expected values are hand-computed or float64 formulas rounded once."""

import math

import numpy as np
import pytest

from ffp_math_helpers import snapshot

DEVICES = ["ref", "hal"]
RS_FOGENABLE, RS_FOGCOLOR, RS_FOGTABLEMODE, RS_FOGSTART, RS_FOGEND, RS_FOGDENSITY = 28, 34, 35, 36, 37, 38
RS_RANGEFOG, RS_FOGVERTEXMODE = 48, 140
NONE, EXP, EXP2, LINEAR = 0, 1, 2, 3


def fog(device, snap, pretransformed=False):
    if device == "ref":
        from pyd3d9.ref.fog import fog_setup
    else:
        from pyd3d9.hal.fog import fog_setup
    return fog_setup(snap, pretransformed)


def vertex_factors(device, f, eyes, clip_z=None):
    eyes = np.asarray(eyes, np.float32)
    clip_z = np.full(len(eyes), np.nan, np.float32) if clip_z is None else np.asarray(clip_z, np.float32)
    if device == "ref":
        return np.array([f.vertex_factor(e, z) for e, z in zip(eyes, clip_z)], np.float32)
    return f.vertex_factors(eyes, clip_z)


def table_factors(device, f, depths):
    depths = np.asarray(depths, np.float32)
    if device == "ref":
        return np.array([f.table_factor(d) for d in depths], np.float32)
    return f.table_factors(depths)


def apply(device, f, rgba, factors):
    rgba = np.asarray(rgba, np.float32)
    factors = np.asarray(factors, np.float32)
    if device == "ref":
        return np.array([f.apply(c, x) for c, x in zip(rgba, factors)], np.float32)
    return f.apply(rgba, factors)


PERSPECTIVE = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1.0101, 1], [0, 0, -0.10101, 0]], np.float32)
ORTHO = np.array([[0.1, 0, 0, 0], [0, 0.1, 0, 0], [0, 0, 0.01, 0], [0, 0, 0, 1]], np.float32)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("rs,pretransformed,kind", [
    ({}, False, "none"),
    ({RS_FOGENABLE: 0, RS_FOGTABLEMODE: LINEAR}, False, "none"),
    ({RS_FOGENABLE: 1, RS_FOGTABLEMODE: EXP, RS_FOGVERTEXMODE: LINEAR}, False, "table"),
    ({RS_FOGENABLE: 1, RS_FOGTABLEMODE: EXP}, True, "table"),
    ({RS_FOGENABLE: 1, RS_FOGVERTEXMODE: LINEAR}, False, "vertex"),
    ({RS_FOGENABLE: 1, RS_FOGVERTEXMODE: LINEAR}, True, "specular_alpha"),
    ({RS_FOGENABLE: 1}, False, "specular_alpha"),
    ({RS_FOGENABLE: 1}, True, "specular_alpha"),
])
def test_fog_source(device, rs, pretransformed, kind):
    # Spec §12.6: table fog wins; pre-transformed vertices use specular alpha for vertex
    # fog; with both modes NONE the pipeline still fogs by specular alpha.
    assert fog(device, snapshot(rs=rs), pretransformed).kind == kind


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("projection,w_fog", [(None, False), (PERSPECTIVE, True), (ORTHO, False)])
def test_z_or_w_fog_from_the_projection(device, projection, w_fog):
    f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGTABLEMODE: LINEAR}, projection=projection))
    assert f.table_uses_w is w_fog


@pytest.mark.parametrize("device", DEVICES)
def test_linear_fog_values(device):
    f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGTABLEMODE: LINEAR, RS_FOGSTART: 0.25,
                                 RS_FOGEND: 1.25}))
    assert table_factors(device, f, [0.5, 0.25, 1.25, 0.0, 2.0, 0.75]).tolist() == \
        [0.75, 1.0, 0.0, 1.0, 0.0, 0.5]


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("mode", [LINEAR, EXP, EXP2])
def test_fogstart_equal_fogend_fogs_everything(device, mode):
    # Spec §12.6 names this for LINEAR; EXP/EXP2 do not use START/END at all.
    f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGTABLEMODE: mode, RS_FOGSTART: 0.5,
                                 RS_FOGEND: 0.5, RS_FOGDENSITY: 0.0}))
    got = table_factors(device, f, [0.0, 0.5, 3.0])
    assert got.tolist() == ([0.0] * 3 if mode == LINEAR else [1.0] * 3)


@pytest.mark.parametrize("device", DEVICES)
def test_exp_and_exp2_values(device):
    f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGTABLEMODE: EXP, RS_FOGDENSITY: 0.5}))
    assert table_factors(device, f, [2.0, 0.0, 5.0]).tolist() == \
        [np.float32(math.exp(-1.0)), 1.0, np.float32(math.exp(-2.5))]
    f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGTABLEMODE: EXP2, RS_FOGDENSITY: 0.5}))
    assert table_factors(device, f, [2.0, 4.0, 0.0]).tolist() == \
        [np.float32(math.exp(-1.0)), np.float32(math.exp(-4.0)), 1.0]


@pytest.mark.parametrize("device", DEVICES)
def test_vertex_fog_distance_z_range_or_projected_z(device):
    rs = {RS_FOGENABLE: 1, RS_FOGVERTEXMODE: LINEAR, RS_FOGSTART: 0.0, RS_FOGEND: 10.0}
    eyes = [(3, 4, -5), (0, 0, 2.5)]
    f = fog(device, snapshot(rs=rs, projection=PERSPECTIVE))
    assert not f.vertex_uses_clip_z
    assert vertex_factors(device, f, eyes).tolist() == [0.5, 0.75]           # |z|
    for projection in (PERSPECTIVE, ORTHO):                                   # range wins
        f = fog(device, snapshot(rs={**rs, RS_RANGEFOG: 1}, projection=projection))
        expected = np.float32(10.0) - np.sqrt(np.float32(50.0))
        assert vertex_factors(device, f, eyes).tolist() == [expected / np.float32(10), 0.75]
    # Orthographic projection: the projected z (Wine's ortho fog, checked on Windows).
    f = fog(device, snapshot(rs=rs, projection=ORTHO))
    assert f.vertex_uses_clip_z
    assert vertex_factors(device, f, eyes, [2.5, 7.5]).tolist() == [0.75, 0.25]


@pytest.mark.parametrize("device", DEVICES)
def test_fog_blend(device):
    f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGCOLOR: 0x00FF8000}))
    out = apply(device, f, [(1, 0, 0.5, 0.3), (0.2, 0.4, 0.6, 1.0)], [0.25, 1.0])
    g = np.float32(0.75) * (np.float32(128) / np.float32(255))
    assert out[0].tolist() == [1.0, g, 0.125, np.float32(0.3)]
    assert out[1].tolist() == np.float32([0.2, 0.4, 0.6, 1.0]).tolist()   # f = 1: unfogged
    out = apply(device, f, [(0.2, 0.4, 0.6, 0.5)], [0.0])
    assert out[0].tolist() == [1.0, np.float32(128) / np.float32(255), 0.0, 0.5]


@pytest.mark.parametrize("device", DEVICES)
def test_fog_factor_extremes_are_defined(device):
    nan, inf = float("nan"), float("inf")
    for mode in (LINEAR, EXP, EXP2):
        f = fog(device, snapshot(rs={RS_FOGENABLE: 1, RS_FOGTABLEMODE: mode, RS_FOGSTART: 1.0,
                                     RS_FOGEND: 0.0, RS_FOGDENSITY: 1e30}))
        got = table_factors(device, f, [nan, inf, -inf, 0.0, 1e30])
        assert not np.isnan(got).any() and ((got >= 0) & (got <= 1)).all()
