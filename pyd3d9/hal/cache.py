"""The pipeline cache: one built `Pipeline` per `PipelineKey`, least recently used first out.

Building a pipeline is cheap in Python, but a scene switches between a handful of state
combinations thousands of times; keeping them means a draw pays only for its key lookup.
The counters let tests and the benchmark see that unchanged state reuses the pipeline.
"""

from __future__ import annotations

from collections import OrderedDict

from .keys import PipelineKey
from .options import HalOptions
from .pipeline import Pipeline


class PipelineCache:
    """At most `capacity` pipelines, keyed by state key, built with `options`."""

    def __init__(self, max_point_size: float, options: HalOptions, capacity: int = 64):
        self.max_point_size = max_point_size
        self.options = options
        self.capacity = capacity
        self._pipelines: OrderedDict = OrderedDict()
        self.hits = 0
        self.misses = 0

    def get(self, key: PipelineKey) -> Pipeline:
        """The pipeline of `key`, built on first use."""
        pipe = self._pipelines.get(key)
        if pipe is not None:
            self.hits += 1
            self._pipelines.move_to_end(key)
            return pipe
        self.misses += 1
        pipe = Pipeline(key, self.max_point_size, self.options)
        self._pipelines[key] = pipe
        if len(self._pipelines) > self.capacity:
            self._pipelines.popitem(last=False)
        return pipe

    def __len__(self) -> int:
        return len(self._pipelines)
