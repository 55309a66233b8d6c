"""D3DXFilterTexture: each mip level rebuilt from the one above it."""

from __future__ import annotations

from pyd3d9.constants import D3DPOOL_DEFAULT, D3DUSAGE_DYNAMIC, D3DUSAGE_RENDERTARGET
from pyd3d9.errors import InvalidCallError

from .access import check_texture
from .constants import D3DX_DEFAULT, D3DX_FILTER_BOX
from .filters import check_filter, resample
from .levels import faces_of, level_desc, read_level, write_level
from .load import check_palette

__all__ = ["D3DXFilterTexture", "filter_levels"]


def filter_levels(where: str, texture, src_level: int, filter: int) -> None:
    """Build levels src_level+1 … of every face, level i+1 from level i by `filter`."""
    count = texture.GetLevelCount()
    for face in faces_of(texture):
        rgba = None
        for level in range(src_level, count - 1):
            if rgba is None:
                rgba = read_level(where, texture, face, level)
            _fmt, w, h, d = level_desc(texture, level + 1)
            rgba = resample(rgba, (d, h, w), filter)
            write_level(where, texture, face, level + 1, rgba)
            rgba = read_level(where, texture, face, level + 1)


def D3DXFilterTexture(pBaseTexture, pPalette, SrcLevel, Filter):
    """Fill the mip levels below SrcLevel by filtering each level from the one above.

    HRESULT D3DXFilterTexture(LPDIRECT3DBASETEXTURE9 pBaseTexture,
        CONST PALETTEENTRY* pPalette, UINT SrcLevel, DWORD Filter);

    Python: returns D3D_OK; pPalette must be None. SrcLevel D3DX_DEFAULT is 0; Filter
    D3DX_DEFAULT is D3DX_FILTER_BOX. Level i+1 is computed from the stored (rounded) level i,
    as D3DX does. A DEFAULT-pool texture that is neither DYNAMIC nor a render target cannot
    be read through D3D9; D3DX returns D3D_OK for it (Wine's D3DXFilterTexture test on
    Windows) and its levels stay as they are.
    """
    where = "D3DXFilterTexture"
    check_texture(where, "pBaseTexture", pBaseTexture)
    check_palette(where, "pPalette", pPalette)
    if SrcLevel == D3DX_DEFAULT:
        SrcLevel = 0
    count = pBaseTexture.GetLevelCount()
    if not isinstance(SrcLevel, int) or not 0 <= SrcLevel < count:
        raise InvalidCallError(f"{where}: SrcLevel {SrcLevel!r} is not a level of the "
                               f"{count}-level texture")
    filter = check_filter(where, "Filter", Filter, D3DX_FILTER_BOX)
    desc = pBaseTexture.GetLevelDesc(0)
    if (desc.Pool == D3DPOOL_DEFAULT and not desc.Usage & (D3DUSAGE_DYNAMIC
                                                           | D3DUSAGE_RENDERTARGET)):
        return 0
    filter_levels(where, pBaseTexture, SrcLevel, filter)
    return 0
