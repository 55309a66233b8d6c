"""Property tests: rect locks address exactly the rect; point stretching by whole factors
repeats pixels; FVF sizes equal the sum of the declaration's element sizes."""

import numpy as np
from hypothesis import given, settings, strategies as st

from pyd3d9.backend import DECLTYPE_SIZE
from pyd3d9.constants import *
from pyd3d9.fvf import declaration_from_fvf, fvf_vertex_size
from pyd3d9.runtime.blit import resample_linear, resample_point
from pyd3d9.runtime.surface9 import create_offscreen_plain_surface

from rr_fake_device import FakeDevice

FORMATS = [D3DFMT_A8R8G8B8, D3DFMT_R8G8B8, D3DFMT_R5G6B5, D3DFMT_L8, D3DFMT_A16B16G16R16F,
           D3DFMT_A32B32G32R32F, D3DFMT_G16R16]


@settings(max_examples=40, deadline=None)
@given(fmt=st.sampled_from(FORMATS), w=st.integers(1, 9), h=st.integers(1, 9), data=st.data())
def test_rect_lock_writes_only_the_rect(fmt, w, h, data):
    dev = FakeDevice()
    s = create_offscreen_plain_surface(dev, w, h, fmt, D3DPOOL_SYSTEMMEM)
    left = data.draw(st.integers(0, w - 1))
    right = data.draw(st.integers(left + 1, w))
    top = data.draw(st.integers(0, h - 1))
    bottom = data.draw(st.integers(top + 1, h))
    bpp = s.memory.pitch // w
    lr = s.LockRect((left, top, right, bottom), 0)
    assert lr.pBits.shape == (bottom - top, s.memory.pitch - left * bpp)
    lr.pBits[:, :(right - left) * bpp] = 0xAB
    s.UnlockRect()
    expected = np.zeros_like(s.memory.bits)
    expected[top:bottom, left * bpp:right * bpp] = 0xAB
    assert (s.memory.bits == expected).all()


@settings(max_examples=30, deadline=None)
@given(w=st.integers(1, 6), h=st.integers(1, 6), fx=st.integers(1, 4), fy=st.integers(1, 4),
       seed=st.integers(0, 2**32 - 1))
def test_point_stretch_by_whole_factors_repeats_pixels(w, h, fx, fy, seed):
    rgba = np.random.default_rng(seed).random((h, w, 4), dtype=np.float32)
    out = resample_point(rgba, w * fx, h * fy)
    assert (out == np.repeat(np.repeat(rgba, fy, axis=0), fx, axis=1)).all()
    assert (resample_linear(rgba, w, h) == rgba).all()      # same size: the texel centres


POSITION_BYTES = {D3DFVF_XYZ: 12, D3DFVF_XYZRHW: 16, D3DFVF_XYZW: 16, D3DFVF_XYZB1: 16,
                  D3DFVF_XYZB4: 28, D3DFVF_XYZB3 | D3DFVF_LASTBETA_D3DCOLOR: 24}
TEXCOORD_BYTES = {0: 8, 1: 12, 2: 16, 3: 4}


@given(st.sampled_from(sorted(POSITION_BYTES)), st.integers(0, 0xF0), st.integers(0, 8),
       st.integers(0, 0xFFFF))
def test_fvf_size_matches_the_header_layout(position, extras, texcount, sizes):
    """The spec §4 layout, summed independently of the declaration builder."""
    fvf = position | (extras & 0xF0) | (texcount << 8) | (sizes << 16)
    expected = (POSITION_BYTES[position] + 12 * bool(fvf & D3DFVF_NORMAL)
                + 4 * bool(fvf & D3DFVF_PSIZE) + 4 * bool(fvf & D3DFVF_DIFFUSE)
                + 4 * bool(fvf & D3DFVF_SPECULAR)
                + sum(TEXCOORD_BYTES[(sizes >> (2 * i)) & 3] for i in range(texcount)))
    assert fvf_vertex_size(fvf) == expected
    elements = declaration_from_fvf(fvf)
    ends = [e.Offset + DECLTYPE_SIZE[e.Type] for e in elements]
    assert [e.Offset for e in elements] == [0] + ends[:-1]      # packed, in order
