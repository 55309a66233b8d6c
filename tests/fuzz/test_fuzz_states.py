"""Every render state, sampler state and texture-stage state id with junk values, followed by
draws that use them, on both devices.

A Set* either succeeds or raises a D3DError and then leaves the state as it was; a draw
under any accepted value either draws or raises a D3DError (E_NOTIMPL for features the devices
do not implement); afterwards the device still clears and draws exactly."""

from __future__ import annotations

import numpy as np
import pytest

from fuzz_helpers import DEVTYPES, JUNK, make_device, outcome, still_works
from pyd3d9 import *  # noqa: F403
from pyd3d9.constants import D3DRENDERSTATETYPE, D3DSAMPLERSTATETYPE, D3DTEXTURESTAGESTATETYPE

#: DWORDs that are valid as DWORDs but rarely as values: all ones, the sign bit, NaN, -inf
#: and +inf as float bits, a large count, 0.
DWORD_JUNK = (0xFFFFFFFF, 0x80000000, 0x7FC00000, 0xFF800000, 0x7F800000, 100, 0)
SET_JUNK = DWORD_JUNK + JUNK + (float("-inf"), -1e30)

_PRE = np.zeros(3, dtype=[("pos", "<f4", 4), ("tex", "<f4", 2)])
_PRE["pos"] = [(0, 0, 0.5, 1), (16, 0, 0.5, 1), (0, 16, 0.5, 1)]
_PRE["tex"] = [(0, 0), (1, 0), (0, 1)]
_XYZ = np.zeros(3, dtype=[("pos", "<f4", 3), ("tex", "<f4", 2)])
_XYZ["pos"] = [(-1, -1, 0.5), (1, -1, 0.5), (-1, 1, 0.5)]


def _draws(d):
    d.BeginScene()
    try:
        for fvf, data, ptype, count in ((D3DFVF_XYZRHW | D3DFVF_TEX1, _PRE, D3DPT_TRIANGLELIST, 1),
                                        (D3DFVF_XYZ | D3DFVF_TEX1, _XYZ, D3DPT_TRIANGLEFAN, 1),
                                        (D3DFVF_XYZ | D3DFVF_TEX1, _XYZ, D3DPT_LINESTRIP, 2)):
            d.SetFVF(fvf)
            outcome(d.DrawPrimitiveUP, ptype, count, data, data.itemsize)
    finally:
        d.EndScene()


def _fuzz_states(d, ids, get, set_):
    for sid in ids:
        default = get(sid)
        drawn = set()  # accepted junk often coerces to the same DWORD: draw each DWORD once
        for value in SET_JUNK:
            if outcome(set_, sid, value) == "error":
                assert get(sid) == default, f"state {sid!r}: a failed Set changed it"
                continue
            if get(sid) not in drawn:
                drawn.add(get(sid))
                _draws(d)
            set_(sid, default)


@pytest.mark.parametrize("devtype", DEVTYPES)
def test_render_states(devtype):
    d = make_device(devtype)
    d.SetRenderState(D3DRS_LIGHTING, 0)
    _fuzz_states(d, list(D3DRENDERSTATETYPE), d.GetRenderState, d.SetRenderState)
    still_works(d)


@pytest.mark.parametrize("devtype", DEVTYPES)
def test_sampler_and_texture_stage_states(devtype):
    d = make_device(devtype)
    d.SetRenderState(D3DRS_LIGHTING, 0)
    _fuzz_states(d, list(D3DSAMPLERSTATETYPE), lambda s: d.GetSamplerState(0, s),
                 lambda s, v: d.SetSamplerState(0, s, v))
    _fuzz_states(d, list(D3DTEXTURESTAGESTATETYPE), lambda s: d.GetTextureStageState(0, s),
                 lambda s, v: d.SetTextureStageState(0, s, v))
    still_works(d)


@pytest.mark.parametrize("devtype", DEVTYPES)
@pytest.mark.parametrize("what", ["Stage", "Sampler", "Type", "State"])
def test_state_ids_and_indices_with_junk(devtype, what):
    """Junk in the id/index arguments themselves, including one past the last valid one."""
    d = make_device(devtype)
    for junk in JUNK + (8, 16, 20, 256, D3DVERTEXTEXTURESAMPLER0 + 4, D3DDMAPSAMPLER + 1):
        if what == "Stage":
            outcome(d.SetTextureStageState, junk, D3DTSS_COLOROP, D3DTOP_MODULATE)
            outcome(d.SetTexture, junk, None)
        elif what == "Sampler":
            outcome(d.SetSamplerState, junk, D3DSAMP_MINFILTER, D3DTEXF_POINT)
        elif what == "Type":
            outcome(d.SetSamplerState, 0, junk, 1)
            outcome(d.SetTextureStageState, 0, junk, 1)
        else:
            outcome(d.SetRenderState, junk, 1)
            outcome(d.GetRenderState, junk)
            outcome(d.SetTransform, junk, np.eye(4))
            outcome(d.GetTransform, junk)
    still_works(d)
