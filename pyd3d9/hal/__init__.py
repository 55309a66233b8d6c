"""`D3DDEVTYPE_HAL`: the fast device, a vectorized numpy pipeline (issue 4).

It draws the same bits as `pyd3d9.ref` by following docs/pipeline-contract.md, but works
on whole draws at once instead of one vertex or pixel at a time:

  input_assembler  every element of every vertex decoded in one pass per element
  vertex           FFP transform (no lighting) into one float32 vertex table
  clip             trivial accept/reject for all primitives, Sutherland–Hodgman for crossers
  raster           viewport + 16.8 snap, setup and culling, coverage as exact integer
                   spans per row (edge functions, top-left rule; int32 for small
                   triangles), early depth rejection, lines and points
  pixel            lazy shading: colours only for fragments that can still show
  output_merger    fragments merged layer by layer (layers by primitive, or by pixel
                   rank after a radix sort), with prefix-scan and last-writer shortcuts
                   where order cannot matter
  target           the draw's rect of colour / depth-stencil memory as working arrays
  keys, cache      the state key that selects code, and the pipelines built per key
  pipeline         the stages composed for one key
  device           `HalDevice`, the `Backend` the runtime calls
"""

from .device import HalDevice

__all__ = ["HalDevice"]
