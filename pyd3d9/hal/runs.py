"""Spreading per-primitive values over fragments that come in primitive order.

Every rasterizer emits fragments grouped by primitive; a value per primitive (a vertex
depth, a colour) reaches its fragments either by a gather (`v[owner]`), by `np.repeat`
of runs, or broadcast run by run.  Which is fastest depends only on the run lengths.
"""

from __future__ import annotations

import numpy as np

def take_columns(a: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``a[:, index]`` for an integer `index` array: `np.take` along axis 1 in "wrap" mode,
    which for every valid index (−n ≤ i < n) selects what indexing selects, and gathers
    the short rows of a ``(channels, n)`` array several times faster than fancy indexing or
    take's default mode (that one checks each index and buffers the result)."""
    return np.take(a, index, axis=1, mode="wrap")


#: Average run length from which ``np.repeat`` of per-run values beats a gather per element:
#: about 2.5× faster at 16 per run and more beyond, but slower below ~10 (per-run overhead).
REPEAT_RUN_MIN = 12


def owner_runs(owner: np.ndarray, minimum: int):
    """How per-primitive values are best spread over fragments in primitive order, from
    one scan for the runs of equal `owner`: ``("long", [0, …, n])`` (run boundaries) when
    the runs average at least `minimum` fragments — then values are cheaper broadcast run
    by run than gathered fragment by fragment; ``("repeat", first, length)`` (each run's
    owner and length, so ``v[owner]`` equals ``np.repeat(v[first], length)``) when they
    average at least `REPEAT_RUN_MIN`; else None (gather)."""
    n = owner.shape[0]
    if n < REPEAT_RUN_MIN:
        return None
    cuts = np.flatnonzero(owner[1:] != owner[:-1]) + 1
    runs = cuts.size + 1
    if n >= minimum * runs:
        return "long", [0, *cuts.tolist(), n]
    if n >= REPEAT_RUN_MIN * runs:
        bounds = np.concatenate(([0], cuts, [n]))
        return "repeat", owner[bounds[:-1]], np.diff(bounds)
    return None
