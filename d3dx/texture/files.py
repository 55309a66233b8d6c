"""Image files in and out: which format a file is, its D3DXIMAGE_INFO, its pixels.

Every file is read into a :class:`~d3dx.texture.dds.DdsImage` (raw surfaces in a D3DFORMAT),
so the loaders have one kind of source.  DDS files are read by :mod:`.dds`; BMP, JPG, TGA,
PNG and PPM by Pillow, whose pixels become the D3DFORMAT D3DX reports for such files:

=================  ====================  ========================================
Pillow mode        D3DFORMAT             memory
=================  ====================  ========================================
RGB in PNG, JPG    D3DFMT_X8R8G8B8       bytes B, G, R, 0xFF
RGB (BMP, TGA…)    D3DFMT_R8G8B8         bytes B, G, R
RGBA, P with alpha D3DFMT_A8R8G8B8       bytes B, G, R, A
L, 1               D3DFMT_L8             one byte
LA                 D3DFMT_A8L8           bytes L, A
I;16               D3DFMT_L16            little-endian 16 bits
=================  ====================  ========================================

(D3DX reports 24-bit PNG and JPG images as X8R8G8B8 and 24-bit BMP and TGA images as
R8G8B8, as Wine's d3dx9 does after the Windows behaviour.)

Writing goes the other way: a surface's texels (float RGBA, :func:`encode_image`) become a
Pillow image in mode L for luminance formats without alpha, RGBA for formats with alpha
(PNG and TGA keep it; BMP and JPG hold RGB only, so alpha is dropped there), RGB otherwise.
"""

from __future__ import annotations

import io
import os

import numpy as np
from PIL import Image, UnidentifiedImageError

from pyd3d9.constants import (D3DFMT_A8L8, D3DFMT_A8R8G8B8, D3DFMT_L16, D3DFMT_L8,
                              D3DFMT_R8G8B8, D3DFMT_X8R8G8B8, D3DRTYPE_CUBETEXTURE, D3DRTYPE_TEXTURE,
                              D3DRTYPE_VOLUMETEXTURE)
from pyd3d9.errors import InvalidCallError, InvalidDataError
from pyd3d9.formats import float_to_unorm, format_info
from pyd3d9.formats.descriptors import FormatKind

from .constants import (D3DXIFF_BMP, D3DXIFF_DDS, D3DXIFF_JPG, D3DXIFF_PNG, D3DXIFF_PPM,
                        D3DXIFF_TGA, D3DXIMAGE_FILEFORMAT, D3DXIMAGE_INFO)
from .dds import DDS_MAGIC, KIND_2D, KIND_CUBE, KIND_VOLUME, DdsImage, parse_dds, write_dds

__all__ = ["read_file_bytes", "memory_bytes", "decode_file", "image_info", "encode_image",
           "write_file_bytes", "PILLOW_FORMATS"]

#: Pillow's format name -> D3DXIMAGE_FILEFORMAT
PILLOW_FORMATS = {"BMP": D3DXIFF_BMP, "JPEG": D3DXIFF_JPG, "TGA": D3DXIFF_TGA,
                  "PNG": D3DXIFF_PNG, "PPM": D3DXIFF_PPM}
_SAVE_NAMES = {D3DXIFF_BMP: "BMP", D3DXIFF_JPG: "JPEG", D3DXIFF_TGA: "TGA", D3DXIFF_PNG: "PNG",
               D3DXIFF_PPM: "PPM"}
_RESOURCE_TYPES = {KIND_2D: D3DRTYPE_TEXTURE, KIND_CUBE: D3DRTYPE_CUBETEXTURE,
                   KIND_VOLUME: D3DRTYPE_VOLUMETEXTURE}

#: JPEG quality used when saving (Pillow's scale, 1-95), with full-resolution chroma (4:4:4).
JPEG_QUALITY = 95


def read_file_bytes(where: str, path) -> bytes:
    """The bytes of the file `path`; a missing or unreadable file is D3DXERR_INVALIDDATA.

    D3DX reports a file it cannot open as D3DXERR_INVALIDDATA, not as a Windows error
    (Wine's texture tests on Windows); a None path is D3DERR_INVALIDCALL.
    """
    if path is None:
        raise InvalidCallError(f"{where}: pSrcFile is NULL")
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise InvalidCallError(f"{where}: pSrcFile must be a file name, got {type(path).__name__}")
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as exc:
        raise InvalidDataError(f"{where}: cannot read {os.fsdecode(path)!r}: "
                               f"{exc.strerror or exc}") from None


def memory_bytes(where: str, data, name: str = "pSrcData") -> bytes:
    """In-memory file data (bytes-like, numpy uint8, ID3DXBuffer) as bytes; NULL or empty
    is D3DERR_INVALIDCALL, as in D3DX."""
    if data is None:
        raise InvalidCallError(f"{where}: {name} is NULL")
    if hasattr(data, "GetBufferPointer"):
        data = data.GetBufferPointer()
    try:
        raw = bytes(memoryview(data).cast("B"))
    except TypeError:
        raise InvalidCallError(f"{where}: {name} must be bytes-like, got "
                               f"{type(data).__name__}") from None
    if not raw:
        raise InvalidCallError(f"{where}: {name} is empty (SrcDataSize 0)")
    return raw


def _pillow_pixels(image: Image.Image) -> tuple[int, np.ndarray]:
    """(D3DFORMAT, memory) of a Pillow image in the layouts of the module table."""
    mode = image.mode
    if mode == "P":
        mode = "RGBA" if "transparency" in image.info else "RGB"
    elif mode == "1":
        mode = "L"
    elif mode == "PA":
        mode = "RGBA"
    if mode == "I;16":
        px = np.asarray(image, dtype="<u2")
        return D3DFMT_L16, px.view(np.uint8).reshape(px.shape[0], -1).copy()
    if mode not in ("RGB", "RGBA", "L", "LA"):
        mode = "RGBA" if "A" in image.mode else "RGB"
    px = np.asarray(image.convert(mode), dtype=np.uint8)
    h, w = px.shape[:2]
    if mode == "L":
        return D3DFMT_L8, px.reshape(h, w).copy()
    if mode == "LA":
        return D3DFMT_A8L8, px.reshape(h, w * 2).copy()
    if mode == "RGB":
        return D3DFMT_R8G8B8, px[..., ::-1].reshape(h, w * 3).copy()
    return D3DFMT_A8R8G8B8, px[..., [2, 1, 0, 3]].reshape(h, w * 4).copy()


def decode_file(where: str, data: bytes) -> tuple[DdsImage, int]:
    """(contents, D3DXIMAGE_FILEFORMAT) of file bytes; D3DXERR_INVALIDDATA when unreadable."""
    if data[:4] == DDS_MAGIC:
        return parse_dds(data), D3DXIFF_DDS
    try:
        with Image.open(io.BytesIO(data)) as im:
            file_format = PILLOW_FORMATS.get(im.format)
            if file_format is None:
                raise InvalidDataError(f"{where}: {im.format} files are not an image file format "
                                       f"D3DX reads")
            im.load()
            fmt, bits = _pillow_pixels(im)
            w, h = im.size
            if fmt == D3DFMT_R8G8B8 and file_format in (D3DXIFF_PNG, D3DXIFF_JPG):
                bgr = bits.reshape(h, w, 3)
                bits = np.concatenate([bgr, np.full((h, w, 1), 0xFF, np.uint8)],
                                      axis=2).reshape(h, w * 4)
                fmt = D3DFMT_X8R8G8B8
    except InvalidDataError:
        raise
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError, EOFError) as exc:
        raise InvalidDataError(f"{where}: the data is not a BMP, JPG, TGA, PNG, PPM or DDS "
                               f"file ({exc})") from None
    if w == 0 or h == 0:
        raise InvalidDataError(f"{where}: the image has zero size {w}x{h}")
    return DdsImage(fmt, w, h, 1, 1, KIND_2D, [[bits]]), file_format


def image_info(image: DdsImage, file_format: int) -> D3DXIMAGE_INFO:
    """The D3DXIMAGE_INFO D3DX reports for a decoded file."""
    return D3DXIMAGE_INFO(Width=image.width, Height=image.height, Depth=image.depth,
                          MipLevels=image.levels, Format=image.format,
                          ResourceType=_RESOURCE_TYPES[image.kind],
                          ImageFileFormat=D3DXIMAGE_FILEFORMAT(file_format))


def _check_file_format(where: str, file_format) -> int:
    try:
        value = D3DXIMAGE_FILEFORMAT(file_format)
    except (ValueError, TypeError):
        raise InvalidCallError(f"{where}: DestFormat {file_format!r} is not a "
                               f"D3DXIMAGE_FILEFORMAT") from None
    if value != D3DXIFF_DDS and value not in _SAVE_NAMES:
        raise InvalidCallError(f"{where}: saving {value.name} files is not supported "
                               f"(BMP, JPG, TGA, PNG, PPM and DDS are)")
    return value


def encode_image(where: str, file_format, fmt: int, rgba: np.ndarray) -> bytes:
    """A BMP/JPG/TGA/PNG/PPM file of the float RGBA texels `rgba` read from format `fmt`."""
    file_format = _check_file_format(where, file_format)
    if file_format == D3DXIFF_DDS:
        raise InvalidCallError(f"{where}: DDS files are written from surfaces, not texels")
    info = format_info(fmt)
    px = float_to_unorm(np.asarray(rgba, np.float32), 8).astype(np.uint8)
    keeps_alpha = file_format in (D3DXIFF_PNG, D3DXIFF_TGA)
    if info.kind is FormatKind.LUMINANCE and not info.has_alpha:
        image = Image.fromarray(np.ascontiguousarray(px[..., 0]), "L")
    elif info.has_alpha and keeps_alpha:
        image = Image.fromarray(np.ascontiguousarray(px), "RGBA")
    else:
        image = Image.fromarray(np.ascontiguousarray(px[..., :3]), "RGB")
    out = io.BytesIO()
    options = ({"quality": JPEG_QUALITY, "subsampling": 0} if file_format == D3DXIFF_JPG
               else {})
    image.save(out, _SAVE_NAMES[file_format], **options)
    return out.getvalue()


def write_file_bytes(where: str, path, data: bytes) -> None:
    """Write `data` to `path`; a file that cannot be written is D3DERR_INVALIDCALL."""
    if path is None:
        raise InvalidCallError(f"{where}: pDestFile is NULL")
    try:
        with open(path, "wb") as f:
            f.write(data)
    except (OSError, TypeError) as exc:
        raise InvalidCallError(f"{where}: cannot write {path!r}: {exc}") from None


def check_save_format(where: str, file_format) -> int:
    """DestFormat as a D3DXIMAGE_FILEFORMAT D3DX can write, else D3DERR_INVALIDCALL."""
    return _check_file_format(where, file_format)


def dds_bytes(image: DdsImage) -> bytes:
    """A DDS file of `image` (see :func:`.dds.write_dds`)."""
    return write_dds(image)
