"""`D3DDEVTYPE_HAL`: the fast device, a vectorized numpy pipeline.

It draws the same bits as `pyd3d9.ref` by following docs/pipeline-contract.md, but works
on whole draws at once instead of one vertex or pixel at a time.  A draw's state selects a
`PipelineKey` (keys); the pipeline cache (cache) holds one `Pipeline` (pipeline) per key,
whose stages are built once from their sub-keys:

  input_assembler  every element of every vertex decoded in one pass per element
  vertex           FFP transform (no lighting) into one float32 (N, layout.width) table
                   laid out by the draw's `VaryingLayout` (pyd3d9.varyings)
  clip             trivial accept/reject for all primitives, Sutherland–Hodgman for
                   crossers; pretransformed z clipping
  raster           viewport + 16.8 snap, setup and culling, coverage as exact integer
                   spans per row (edge functions, top-left rule), lines and points
  quads            2×2 quads with helper pixels and coarse derivatives (contract §10)
  depth            depth-stencil working arrays, fragment depths, early depth cull
  pixel            lazy shading: varyings by (semantic, index), colour per target slot
  output_merger    fragments merged layer by layer (layers by primitive, or by pixel
                   rank after a radix sort), with prefix-scan and last-writer shortcuts
                   where order cannot matter; every bound target written the same way
  target           the draw's rect of colour memory as working words
  runs             spreading per-primitive values over fragments
  options          `HalOptions`: the speed knobs (all exact)
  device           `HalDevice`, the `Backend` the runtime calls
"""

from .device import HalDevice
from .options import HalOptions

__all__ = ["HalDevice", "HalOptions"]
