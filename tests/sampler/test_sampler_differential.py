"""REF and HAL samplers agree bit for bit on random textures, coordinates, derivatives, states."""

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

from sampler_helpers import both
from pyd3d9.texels import TexelImage

FILTERS = st.sampled_from([0, 1, 2, 3, 6, 7, 99])
STATE = st.fixed_dictionaries({
    1: st.integers(0, 6), 2: st.integers(0, 6), 3: st.integers(0, 6),
    4: st.integers(0, 2 ** 32 - 1), 5: FILTERS, 6: FILTERS, 7: st.integers(0, 3),
    8: st.sampled_from([0.0, 0.3, -0.7, 1.5, -16.0, 16.0, 2.2]).map(
        lambda b: int(np.float32(b).view(np.uint32))),
    9: st.integers(0, 4), 10: st.integers(0, 17), 11: st.integers(0, 1),
})
VALUE = st.one_of(st.floats(-3, 3, width=32), st.sampled_from([0.0, 0.5, 1.0, 1e6, -1e6,
                                                               float("nan"), float("inf")]))
DERIV = st.one_of(st.floats(-2, 2, width=32), st.sampled_from([0.0, 1e-20, 1e20, 0.125]))


def _chain(rng, kind, w, h, d, levels, float_texels):
    out = []
    for _ in range(levels):
        shape = (d, h, w, 4) if kind == "volume" else (h, w, 4)
        if float_texels:
            t = rng.normal(0, 4, shape).astype(np.float32)
        else:
            t = (rng.integers(0, 256, shape) / 255.0).astype(np.float32)
        out.append(t)
        if w == h == d == 1:
            break
        w, h, d = max(1, w // 2), max(1, h // 2), max(1, d // 2)
    return tuple(out)


@st.composite
def cases(draw):
    kind = draw(st.sampled_from(["2d", "2d", "cube", "volume"]))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    rng = np.random.default_rng(seed)
    w = 1 << draw(st.integers(0, 4))
    h = w if kind == "cube" else 1 << draw(st.integers(0, 4))
    d = 1 << draw(st.integers(0, 2)) if kind == "volume" else 1
    levels = draw(st.integers(1, 6))
    float_texels = draw(st.booleans())
    faces = tuple(_chain(rng, kind, w, h, d, levels, float_texels)
                  for _ in range(6 if kind == "cube" else 1))
    image = TexelImage(kind, faces, draw(st.integers(0, 6)))
    ss = [0] * 14
    for k, v in draw(STATE).items():
        ss[k] = v
    dims = 2 if kind == "2d" else 3
    n = draw(st.integers(1, 6))
    coords = [[draw(VALUE) for _ in range(dims)] for _ in range(n)]
    ddx = [[draw(DERIV) for _ in range(dims)] for _ in range(n)]
    ddy = [[draw(DERIV) for _ in range(dims)] for _ in range(n)]
    extra = draw(st.sampled_from(["none", "bias", "lod", "noderiv"]))
    return image, ss, coords, ddx, ddy, extra, draw(st.floats(-20, 20, width=32))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_ref_equals_hal(case):
    image, ss, coords, ddx, ddy, extra, value = case
    if extra == "noderiv":
        out = both(image, ss, coords)
    elif extra == "bias":
        out = both(image, ss, coords, ddx, ddy, bias=value)
    elif extra == "lod":
        out = both(image, ss, coords, lod=value)
    else:
        out = both(image, ss, coords, ddx, ddy)
    texels = np.concatenate([lv.reshape(-1, 4) for face in image.faces for lv in face])
    if np.isfinite(texels).all():
        assert np.isfinite(out).all()          # NaN only ever comes from non-finite texels
