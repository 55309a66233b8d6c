"""`D3DDEVTYPE_REF`: the strict scalar device, one module per pipeline stage (DESIGN.md §1–2).

input_assembler → vertex → clip → raster → pixel → output_merger, driven by `device.RefDevice`.
"""

from .device import RefDevice

__all__ = ["RefDevice"]
