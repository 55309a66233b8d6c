"""Micro-benchmark of HAL's texture sampler alone: M samples/s for four sampler states.

Run as ``python3 -m pyd3d9.bench.sampler_bench [--repeat N] [--no-check]``.

The fragments are those of the benchmark's `trilinear` scene: a 640×480 target covered by a
256×256 RGBA texture with a full mip chain, u = 6·x/640 and v = 4.5·y/480 at pixel centres,
in the pixel stage's quad order (2×2 quads by (qy, qx), the quad's pixels (qx, qy),
(qx+1, qy), (qx, qy+1), (qx+1, qy+1)) with each quad's coarse derivatives (contract §10:
differences of the float32 coordinates at the quad's top-left pixel).  `aniso16` samples a
receding ground plane instead (u = (x − 320)·s/2, v = 16·s with s = 1/(y + 32)): anisotropy
from about 1 at the top row to 16 at the bottom, ANISOTROPIC 16x.

Each case is timed as the best of `--repeat` calls after one warm-up call (which builds the
sampler and the texture's packed layout, both cached), by the wall clock and by this
process's CPU time; unless `--no-check`, a few hundred fragments of each case are also
sampled with REF and compared bit for bit.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ..hal.sampler import build_sampler
from ..ref import sampler as ref_sampler
from ..texels import TexelImage

F = np.float32
WIDTH, HEIGHT = 640, 480
D3DTEXF_POINT, D3DTEXF_LINEAR, D3DTEXF_ANISOTROPIC = 1, 2, 3
D3DTADDRESS_WRAP, D3DTADDRESS_CLAMP = 1, 3


def mip_chain(size: int = 256, seed: int = 7) -> TexelImage:
    """A size×size RGBA texture with a full mip chain, texels k/255 as an 8-bit UNORM format
    decodes them (each level a box filter of the one above, as D3DX would make it)."""
    rng = np.random.default_rng(seed)
    level = rng.integers(0, 256, (size, size, 4)).astype(np.float64)
    levels = []
    while True:
        levels.append((np.round(level) / 255.0).astype(np.float32))
        if level.shape[0] == 1:
            break
        level = level.reshape(level.shape[0] // 2, 2, level.shape[1] // 2, 2, 4).mean(axis=(1, 3))
    return TexelImage("2d", (tuple(levels),), 0)


def quad_order(width: int = WIDTH, height: int = HEIGHT):
    """Pixel (x, y) per row in the pixel stage's quad order."""
    qy, qx = np.mgrid[0:height:2, 0:width:2]
    x = (qx.reshape(-1, 1) + np.array([0, 1, 0, 1])).ravel()
    y = (qy.reshape(-1, 1) + np.array([0, 0, 1, 1])).ravel()
    return x, y


def quad_derivatives(coords: np.ndarray) -> tuple:
    """Coarse (ddx, ddy) of rows in quad order (contract §10), repeated over each quad."""
    q = coords.reshape(-1, 4, coords.shape[1])
    ddx = np.repeat(q[:, 1] - q[:, 0], 4, axis=0)
    ddy = np.repeat(q[:, 2] - q[:, 0], 4, axis=0)
    return ddx, ddy


def trilinear_coords():
    """The `trilinear` scene's texture coordinates and their quad derivatives."""
    x, y = quad_order()
    u = F(6) * (x.astype(F) + F(0.5)) / F(WIDTH)
    v = F(4.5) * (y.astype(F) + F(0.5)) / F(HEIGHT)
    c = np.stack([u, v], axis=1)
    return (c,) + quad_derivatives(c)


def receding_plane_coords():
    """A ground plane seen towards its horizon: anisotropy 1 (top row) to 16 (bottom)."""
    x, y = quad_order()
    s = F(1) / (y.astype(F) + F(32.5))
    u = (x.astype(F) + F(0.5) - F(WIDTH / 2)) * s * F(0.5)
    v = F(16) * s
    c = np.stack([u, v], axis=1)
    return (c,) + quad_derivatives(c)


def states(mag, min_, mip, address, aniso=1) -> list:
    """A sampler state row (indexed by D3DSAMP id)."""
    row = [0] * 14
    row[1] = row[2] = row[3] = address
    row[5], row[6], row[7], row[10] = mag, min_, mip, aniso
    return row


def cases() -> list:
    """(name, sampler states, image, coords, ddx, ddy) of each benchmarked case."""
    image = mip_chain()
    tri = trilinear_coords()
    plane = receding_plane_coords()
    lin, point = D3DTEXF_LINEAR, D3DTEXF_POINT
    return [
        ("point-clamp", states(point, point, 0, D3DTADDRESS_CLAMP), image) + tri,
        ("bilinear", states(lin, lin, 0, D3DTADDRESS_WRAP), image) + tri,
        ("trilinear", states(lin, lin, lin, D3DTADDRESS_WRAP), image) + tri,
        ("aniso16", states(D3DTEXF_ANISOTROPIC, D3DTEXF_ANISOTROPIC, lin, D3DTADDRESS_WRAP, 16),
         image) + plane,
    ]


def time_case(fn, image, coords, ddx, ddy, repeat: int) -> tuple:
    """(wall, CPU) best seconds of `repeat` calls, after one untimed warm-up call.

    The CPU time of this process is given too: on a shared machine the wall clock also
    counts the time other processes held the CPU."""
    fn(image, coords, ddx, ddy)
    wall = cpu = float("inf")
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn(image, coords, ddx, ddy)
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu


def check_case(ss, image, coords, ddx, ddy, count: int = 256) -> None:
    """Assert that HAL equals REF bit for bit on `count` spread-out fragments."""
    rows = np.linspace(0, len(coords) - 1, count).astype(np.int64)
    hal = build_sampler(image.kind, ss)(image, coords, ddx, ddy)[rows]
    ref = np.array([ref_sampler.sample(image, ss, coords[i], ddx[i], ddy[i]) for i in rows],
                   dtype=np.float32)
    if not np.array_equal(hal.view(np.uint32), ref.view(np.uint32)):
        bad = int(np.flatnonzero((hal != ref).any(axis=1))[0])
        raise AssertionError(f"HAL differs from REF at fragment {rows[bad]}: "
                             f"{hal[bad]} != {ref[bad]}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python3 -m pyd3d9.bench.sampler_bench",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="timed calls per case (best)")
    parser.add_argument("--no-check", dest="check", action="store_false",
                        help="skip the REF comparison")
    args = parser.parse_args(argv)
    print(f"{'case':12s} {'samples':>8s} {'wall ms':>9s} {'M/s':>7s} {'CPU ms':>9s} {'M/s CPU':>8s}")
    for name, ss, image, coords, ddx, ddy in cases():
        if args.check:
            check_case(ss, image, coords, ddx, ddy)
        wall, cpu = time_case(build_sampler(image.kind, ss), image, coords, ddx, ddy,
                              args.repeat)
        n = len(coords)
        print(f"{name:12s} {n:8d} {wall * 1e3:9.2f} {n / wall / 1e6:7.2f} {cpu * 1e3:9.2f} "
              f"{n / cpu / 1e6:8.2f}")

if __name__ == "__main__":
    main()
