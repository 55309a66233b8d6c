"""The layered output merger against a one-fragment-at-a-time oracle on random fragments.

Random fragments with many equal depths and repeated pixels go through
`OutputMerger.run` and through a plain loop in primitive order that applies contract §8
per fragment; depth codes, stencil, colour bytes and the occlusion count must agree.
"""

import numpy as np
import pytest
from packets_hal import surface

from pyd3d9.hal.keys import PipelineKey
from pyd3d9.hal.output_merger import MergeValues, OutputMerger, alpha_byte, compare, stencil_op
from pyd3d9.hal.pipeline import FragmentArrays
from pyd3d9.hal.depth import DepthStencilTarget
from pyd3d9.hal.target import ColourTarget
from pyd3d9.state import default_render_states
from pyd3d9.varyings import ffp_layout

W, H = 6, 5


def _key(**kw):
    base = dict(primitive="triangles", fill=3, cull=1, flat=False, transform="pretransformed",
                lastpixel=True, specular=False, depth_bias=False, alpha_func=None, depth="z",
                zfunc=4, zwrite=True, depth_format=75, stencil=None, blend=None, srgb=False,
                colour_slots=((0, 21, kw.pop("colour_write", 0xF)),),
                layout=ffp_layout((), 4, default_render_states(256.0, True)), derivatives=False,
                pixel_stage=None)
    base.update(kw)
    return PipelineKey(**base)


def _fragments(rng, n):
    pix = rng.integers(0, W * H, n)
    seq = np.arange(n) // 3                 # three fragments per primitive, on distinct pixels
    _, first = np.unique(np.stack([seq, pix], 1), axis=0, return_index=True)
    keep = np.sort(first)
    pix, seq = pix[keep], seq[keep]
    zq = rng.choice(np.array([0x200000, 0x400000, 0x800000, 0xC00000], np.uint32), pix.size)
    ccw = rng.random(pix.size) < 0.5
    rgba = rng.choice(np.array([0.0, 0.25, 0.5, 1.0, 0.2], np.float32), (pix.size, 4))
    return pix.astype(np.int64), seq.astype(np.int64), zq, ccw, rgba


def _targets(rng):
    rt, ds = surface(21, W, H), surface(75, W, H)
    rt.bits[:] = rng.integers(0, 256, rt.bits.shape, dtype=np.uint8)
    d = rng.choice(np.array([0x400000, 0xFFFFFF], np.uint32), (H, W))
    s = rng.integers(0, 4, (H, W)).astype(np.uint32)
    ds.bits[:] = ((d << 8) | s).astype("<u4").view(np.uint8).reshape(H, W * 4)
    return rt, ds


def _oracle(key, pix, seq, zq, ccw, rgba, rt, ds, values):
    col = ColourTarget(rt, (0, 0, W, H))
    dst = DepthStencilTarget(ds, (0, 0, W, H))
    om = OutputMerger(key)
    count = 0
    for f in np.argsort(seq, kind="stable"):
        p = pix[f]
        if key.alpha_func is not None and not compare(key.alpha_func, int(alpha_byte(rgba[f:f + 1, 3])[0]),
                                                      values.alpha_ref):
            continue
        dpass = compare(key.zfunc, int(zq[f]), int(dst.depth[p])) if key.depth else True
        if key.stencil is not None:
            ops = key.stencil[4] if (key.stencil[4] is not None and ccw[f]) else key.stencil[:4]
            s = int(dst.stencil[p])
            spass = compare(ops[0], values.stencil_ref & values.stencil_mask, s & values.stencil_mask)
            op = ops[1] if not spass else (ops[2] if not dpass else ops[3])
            new = int(stencil_op(op, np.array([s]), values.stencil_ref, 8)[0])
            wm = values.stencil_write_mask
            dst.stencil[p] = (s & ~wm) | (new & wm)
            if not spass:
                continue
        if not dpass:
            continue
        if key.zwrite:
            dst.depth[p] = zq[f]
        count += 1
        src = rgba[f:f + 1]
        out = src if om.blender is None else om.blender(src, col.unpack(col.words[[p]]), values.blend_factor)
        col.store(np.array([p]), col.pack(out), col.write_mask_words(key.colour_slots[0][2]))
    return count, col.words.copy(), dst.depth.copy(), dst.stencil.copy()


CASES = [
    dict(),
    dict(zfunc=2),
    dict(zfunc=6),
    dict(zfunc=7, zwrite=False),
    dict(blend=(5, 6, 1, 5, 6, 1)),
    dict(blend=(2, 2, 1, 2, 2, 1), zfunc=8),
    dict(stencil=(8, 1, 1, 7, None)),
    dict(stencil=(3, 4, 5, 7, (6, 8, 3, 6)), blend=(9, 2, 2, 2, 1, 1)),
    dict(alpha_func=5, blend=(2, 4, 1, 2, 4, 1), colour_write=0x6),
    dict(depth=None, zwrite=False, blend=(5, 2, 3, 5, 2, 3)),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_layered_merge_equals_sequential_oracle(case):
    rng = np.random.default_rng(case)
    key = _key(**CASES[case])
    values = MergeValues(alpha_ref=60, stencil_ref=2, stencil_mask=0xFF, stencil_write_mask=0xFF,
                         blend_factor=np.array([0.2, 0.4, 0.6, 0.8], np.float32))
    pix, seq, zq, ccw, rgba = _fragments(rng, 150)
    rt, ds = _targets(rng)
    rt2, ds2 = surface(21, W, H), surface(75, W, H)
    rt2.bits[:], ds2.bits[:] = rt.bits, ds.bits
    expect = _oracle(key, pix, seq, zq, ccw, rgba, rt2, ds2, values)
    col = ColourTarget(rt, (0, 0, W, H))
    dst = DepthStencilTarget(ds, (0, 0, W, H)) if (key.depth or key.stencil) else None
    frags = FragmentArrays(pix, seq, zq if key.depth else None, ccw)
    n = OutputMerger(key).run(frags, lambda sel: [rgba[sel]], [(0, col, key.colour_slots[0][2])], dst, values)
    assert n == expect[0]
    assert (col.words == expect[1]).all()
    if dst is not None:
        assert (dst.depth == expect[2]).all() and (dst.stencil == expect[3]).all()
