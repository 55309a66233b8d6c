"""HAL builds one sampling function per sampler key, with fast paths that equal REF."""

import numpy as np
import pytest

from sampler_helpers import both, image2d, states
from pyd3d9.hal.sampler import build_sampler, sampler_key
from pyd3d9.texels import TexelImage


def test_one_function_per_key():
    a = build_sampler("2d", states(MAGFILTER=2, MINFILTER=2))
    assert build_sampler("2d", np.array(states(MAGFILTER=2, MINFILTER=2), np.uint32)) is a
    assert build_sampler("2d", states(MAGFILTER=2, MINFILTER=2, MIPFILTER=2)) is not a
    assert build_sampler("volume", states(MAGFILTER=2, MINFILTER=2)) is not a


def test_keys_decode_unknown_values_and_ignore_cube_address_states():
    k = sampler_key("2d", states(ADDRESSU=9, MAGFILTER=7, MINFILTER=0, MIPFILTER=5,
                                 MAXANISOTROPY=40))
    assert (k.address[0], k.mag, k.min, k.mip, k.max_aniso) == (1, 2, 1, 0, 16)
    assert sampler_key("cube", states(ADDRESSU=4)) == sampler_key("cube", states(ADDRESSU=2))


@pytest.mark.parametrize("ss, path", [
    (states(ADDRESSU=3, ADDRESSV=3), "clamped_point"),
    (states(), "single_level"),
    (states(MAGFILTER=2, MINFILTER=2), "single_level"),
    (states(MAGFILTER=2, MINFILTER=1), "general"),
    (states(MIPFILTER=1), "general"),
    (states(MAGFILTER=3, MINFILTER=3), "general"),
])
def test_paths_without_lod_skip_it_and_agree_with_ref(ss, path):
    assert build_sampler("2d", ss).__name__ == path
    rng = np.random.default_rng(11)
    levels = [rng.random((8 >> k, 4 >> min(k, 2), 4), dtype=np.float32) for k in range(4)]
    img = image2d(*levels, lod=1)
    coords = rng.uniform(-2, 3, (64, 2)).astype(np.float32)
    coords[:4] = [[np.nan, 0.5], [np.inf, -np.inf], [1e6, -1e6], [0.0, 1.0]]
    d = rng.uniform(0, 0.5, (64, 2)).astype(np.float32)
    both(img, ss, coords, d, d[::-1])
    both(img, ss, coords)


def test_cube_and_volume_always_agree_without_derivatives():
    rng = np.random.default_rng(12)
    cube = TexelImage("cube", tuple((rng.random((4, 4, 4), dtype=np.float32),)
                                    for _ in range(6)), 0)
    vol = TexelImage("volume", ((rng.random((2, 4, 8, 4), dtype=np.float32),),), 0)
    r = rng.normal(0, 1, (32, 3)).astype(np.float32)
    for ss in (states(), states(MAGFILTER=2), states(ADDRESSW=4, BORDERCOLOR=0x12345678,
                                                     MAGFILTER=2)):
        both(cube, ss, r)
        both(vol, ss, r)


def test_bad_arguments_are_invalid_calls():
    from pyd3d9.errors import InvalidCallError
    from pyd3d9.ref.sampler import sample
    img = image2d(np.zeros((2, 2, 4), np.float32))
    with pytest.raises(InvalidCallError, match="kind"):
        build_sampler("3d", states())
    with pytest.raises(InvalidCallError, match="state row"):
        build_sampler("2d", [0, 1, 1])
    for ss in (states(), states(ADDRESSU=3, ADDRESSV=3), states(MIPFILTER=1)):
        with pytest.raises(InvalidCallError, match=r"\(n, 2\)"):
            build_sampler("2d", ss)(img, np.zeros((4, 3), np.float32))
    with pytest.raises(InvalidCallError, match="ddx"):
        build_sampler("2d", states(MIPFILTER=1))(img, np.zeros((4, 2)), np.zeros(4), np.zeros((4, 2)))
    with pytest.raises(InvalidCallError, match="coord needs 2"):
        sample(img, states(), (0.5, 0.5, 0.5))
