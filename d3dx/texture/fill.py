"""D3DXFill(Cube|Volume)Texture: every texel of every level from a callback.

D3DX calls the callback once per texel with the texel's centre in texture coordinates,
((x + ½) / width, (y + ½) / height), and the size of one texel, (1 / width, 1 / height),
and stores the returned D3DXVECTOR4 as (r, g, b, a) = (x, y, z, w) in the texture's format
(rounded by the UNORM rule).  Cube maps get the direction of the texel centre on the cube
[-1, 1]³: with u = 2(x + ½)/size − 1 and v = 2(y + ½)/size − 1 the faces +X, −X, +Y,
−Y, +Z, −Z are (1, −v, −u), (−1, −v, u), (u, 1, v), (u, −1, −v), (u, −v, 1), (−u, −v, −1), and
the texel size is 2/size along the two axes that vary on the face and 0 along the third
(Wine's D3DXFillCubeTexture test on Windows).
"""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import D3DRTYPE_CUBETEXTURE, D3DRTYPE_TEXTURE, D3DRTYPE_VOLUMETEXTURE
from pyd3d9.errors import InvalidCallError

from d3dx.math import D3DXVECTOR2, D3DXVECTOR3

from .access import check_texture
from .levels import level_desc, write_level

__all__ = ["D3DXFillTexture", "D3DXFillCubeTexture", "D3DXFillVolumeTexture"]


def _components(where: str, value) -> tuple[float, float, float, float]:
    try:
        if hasattr(value, "w"):
            return float(value.x), float(value.y), float(value.z), float(value.w)
        x, y, z, w = value
        return float(x), float(y), float(z), float(w)
    except (TypeError, ValueError, AttributeError):
        raise InvalidCallError(f"{where}: the callback must return a D3DXVECTOR4 (or 4 floats), "
                               f"got {value!r}") from None


def _call(function, data, *args):
    return function(*args) if data is None else function(*args, data)


def D3DXFillTexture(pTexture, pFunction, pData=None):
    """Fill every level of a 2D texture from a per-texel callback.

    HRESULT D3DXFillTexture(LPDIRECT3DTEXTURE9 pTexture, LPD3DXFILL2D pFunction,
        LPVOID pData);
    typedef VOID (WINAPI *LPD3DXFILL2D)(D3DXVECTOR4* pOut, CONST D3DXVECTOR2* pTexCoord,
        CONST D3DXVECTOR2* pTexelSize, LPVOID pData);

    Python: the callback is ``pFunction(texcoord, texel_size) -> D3DXVECTOR4`` (pOut is its
    return value; it is called with a third argument pData only when pData is not None).
    Returns D3D_OK. The texture's levels must be lockable (or DEFAULT-pool 2D levels, which are
    written through UpdateSurface).
    """
    where = "D3DXFillTexture"
    if check_texture(where, "pTexture", pTexture) != D3DRTYPE_TEXTURE:
        raise InvalidCallError(f"{where}: pTexture must be an IDirect3DTexture9")
    if not callable(pFunction):
        raise InvalidCallError(f"{where}: pFunction is NULL or not callable")
    for level in range(pTexture.GetLevelCount()):
        _fmt, w, h, _d = level_desc(pTexture, level)
        size = D3DXVECTOR2(1.0 / w, 1.0 / h)
        out = np.zeros((1, h, w, 4), dtype=np.float32)
        for y in range(h):
            for x in range(w):
                coord = D3DXVECTOR2((x + 0.5) / w, (y + 0.5) / h)
                out[0, y, x] = _components(where, _call(pFunction, pData, coord, size))
        write_level(where, pTexture, 0, level, out)
    return 0


def _cube_direction(face: int, u: float, v: float) -> tuple[float, float, float]:
    return ((1.0, -v, -u), (-1.0, -v, u), (u, 1.0, v), (u, -1.0, -v), (u, -v, 1.0),
            (-u, -v, -1.0))[face]


_CUBE_AXIS = (0, 0, 1, 1, 2, 2)      # the axis that is constant on each face


def D3DXFillCubeTexture(pCubeTexture, pFunction, pData=None):
    """Fill every level of every face of a cube texture from a per-texel callback.

    HRESULT D3DXFillCubeTexture(LPDIRECT3DCUBETEXTURE9 pCubeTexture, LPD3DXFILL3D pFunction,
        LPVOID pData);

    Python: ``pFunction(texcoord, texel_size) -> D3DXVECTOR4`` with D3DXVECTOR3 arguments: the
    direction of the texel centre and the texel size (module docstring); pData is passed
    only when not None. Returns D3D_OK.
    """
    where = "D3DXFillCubeTexture"
    if check_texture(where, "pCubeTexture", pCubeTexture) != D3DRTYPE_CUBETEXTURE:
        raise InvalidCallError(f"{where}: pCubeTexture must be an IDirect3DCubeTexture9")
    if not callable(pFunction):
        raise InvalidCallError(f"{where}: pFunction is NULL or not callable")
    for level in range(pCubeTexture.GetLevelCount()):
        _fmt, size, _h, _d = level_desc(pCubeTexture, level)
        for face in range(6):
            step = [2.0 / size] * 3
            step[_CUBE_AXIS[face]] = 0.0
            texel = D3DXVECTOR3(*step)
            out = np.zeros((1, size, size, 4), dtype=np.float32)
            for y in range(size):
                for x in range(size):
                    u, v = 2.0 * (x + 0.5) / size - 1.0, 2.0 * (y + 0.5) / size - 1.0
                    coord = D3DXVECTOR3(*_cube_direction(face, u, v))
                    out[0, y, x] = _components(where, _call(pFunction, pData, coord, texel))
            write_level(where, pCubeTexture, face, level, out)
    return 0


def D3DXFillVolumeTexture(pVolumeTexture, pFunction, pData=None):
    """Fill every level of a volume texture from a per-texel callback.

    HRESULT D3DXFillVolumeTexture(LPDIRECT3DVOLUMETEXTURE9 pVolumeTexture,
        LPD3DXFILL3D pFunction, LPVOID pData);
    typedef VOID (WINAPI *LPD3DXFILL3D)(D3DXVECTOR4* pOut, CONST D3DXVECTOR3* pTexCoord,
        CONST D3DXVECTOR3* pTexelSize, LPVOID pData);

    Python: ``pFunction(texcoord, texel_size) -> D3DXVECTOR4`` with D3DXVECTOR3 arguments
    (texel centres), pData passed only when not None. Returns D3D_OK.
    """
    where = "D3DXFillVolumeTexture"
    if check_texture(where, "pVolumeTexture", pVolumeTexture) != D3DRTYPE_VOLUMETEXTURE:
        raise InvalidCallError(f"{where}: pVolumeTexture must be an IDirect3DVolumeTexture9")
    if not callable(pFunction):
        raise InvalidCallError(f"{where}: pFunction is NULL or not callable")
    for level in range(pVolumeTexture.GetLevelCount()):
        _fmt, w, h, d = level_desc(pVolumeTexture, level)
        size = D3DXVECTOR3(1.0 / w, 1.0 / h, 1.0 / d)
        out = np.zeros((d, h, w, 4), dtype=np.float32)
        for z in range(d):
            for y in range(h):
                for x in range(w):
                    coord = D3DXVECTOR3((x + 0.5) / w, (y + 0.5) / h, (z + 0.5) / d)
                    out[z, y, x] = _components(where, _call(pFunction, pData, coord, size))
        write_level(where, pVolumeTexture, 0, level, out)
    return 0
