"""D3DFORMAT data shared by the runtime and both devices: layouts, pack/unpack, depth, DXT.

Surfaces hold real memory: a ``uint8`` array ``(rows, pitch)`` in the format's byte layout
(spec §3; an A8R8G8B8 pixel is the bytes B, G, R, A; DXT rows are 4-pixel block rows).  This
package is the one place that knows those layouts.  Formats are plain D3DFORMAT integers.

Descriptors (:mod:`.descriptors`)
    ``format_info(fmt) -> FormatInfo`` (INVALIDCALL if unknown), ``pitch_for``,
    ``surface_rows``, ``surface_shape``, ``surface_nbytes``, ``mip_level_size``,
    ``full_mip_count``.
Colour (:mod:`.pack`, :mod:`.color`)
    ``unpack_rgba(fmt, bits, w, h)`` → float32 ``(h, w, 4)``, the sampled value;
    ``pack_rgba(fmt, rgba)`` → new uint8 memory; ``unpack_rect`` / ``pack_rect`` for pixel
    rects of a whole surface.  Memory arguments may be slices ``bits[y0:y1, x0*bpp:x1*bpp]``:
    the functions read or write their top-left pixels.  ``d3dcolor_to_rgba``,
    ``color_to_d3dcolor``, ``pack_d3dcolor_fill`` (one pixel of a Clear / ColorFill colour).
Numbers (:mod:`.unorm`, :mod:`.half`, :mod:`.srgb`)
    ``float_to_unorm`` is the binding write rule (NaN → 0, clamp, × (2ⁿ − 1), + 0.5,
    truncate), exact on float32 inputs; float16 bit patterns; sRGB ↔ linear.
Depth (:mod:`.depth`)
    ``depth_to_uint(fmt, z)`` quantizes z to the stored code (compare codes, not floats);
    ``uint_to_depth``; ``read_depth_stencil`` / ``write_depth_stencil`` with a pixel mask and
    the stencil write mask.
Palettes (:mod:`.palette`)
    ``unpack_palettized(fmt, bits, w, h, palette)`` for P8 / A8P8 through 256 PALETTEENTRYs.
DXT (:mod:`.dxt`) and images (:mod:`.image`)
    ``decode_dxt`` / ``encode_dxt``; ``surface_to_image``, ``image_to_rgba``, ``save_png``.
"""

from .color import color_to_d3dcolor, d3dcolor_to_rgba, pack_d3dcolor_fill
from .depth import (depth_to_uint, float24_to_float, float_to_float24, read_depth_stencil,
                    uint_to_depth, write_depth_stencil)
from .descriptors import (Channel, FormatInfo, FormatKind, format_info, format_name,
                          full_mip_count, is_known_format, known_formats, make_fourcc,
                          mip_dimension, mip_level_size, pitch_for, surface_nbytes, surface_rows,
                          surface_shape)
from .dxt import DXT_FORMATS, decode_dxt, encode_dxt
from .half import float_to_half_bits, half_bits_to_float
from .image import image_to_rgba, save_png, surface_to_image
from .pack import LUMA_WEIGHTS, pack_rect, pack_rgba, unpack_rect, unpack_rgba
from .palette import palette_array, unpack_palettized
from .srgb import linear_to_srgb, srgb_to_linear
from .unorm import float_to_snorm, float_to_unorm, saturate, snorm_to_float, unorm_to_float

__all__ = [
    "Channel", "FormatInfo", "FormatKind", "format_info", "format_name", "full_mip_count",
    "is_known_format", "known_formats", "make_fourcc", "mip_dimension", "mip_level_size",
    "pitch_for", "surface_nbytes", "surface_rows", "surface_shape",
    "unpack_rgba", "pack_rgba", "unpack_rect", "pack_rect", "LUMA_WEIGHTS",
    "d3dcolor_to_rgba", "color_to_d3dcolor", "pack_d3dcolor_fill",
    "float_to_unorm", "unorm_to_float", "float_to_snorm", "snorm_to_float", "saturate",
    "float_to_half_bits", "half_bits_to_float", "srgb_to_linear", "linear_to_srgb",
    "depth_to_uint", "uint_to_depth", "float_to_float24", "float24_to_float",
    "read_depth_stencil", "write_depth_stencil",
    "DXT_FORMATS", "decode_dxt", "encode_dxt",
    "surface_to_image", "image_to_rgba", "save_png",
    "unpack_palettized", "palette_array",
]
