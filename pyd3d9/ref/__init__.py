"""`D3DDEVTYPE_REF`: the strict scalar device, one module per pipeline stage (DESIGN.md §1–2).

input_assembler → vertex → clip → raster → pixel → output_merger, driven by `device.RefDevice`.
`shader_vm` interprets vertex and pixel shader programs (contract §16); draws do not use it
yet.
"""

from .device import RefDevice

__all__ = ["RefDevice"]
