"""d3dx.texture: the texture half of d3dx9tex.h, built on the public pyd3d9 API.

The decisions D3DX leaves open (filters, dithering, file details) are in
docs/d3dx-texture.md.

Files (BMP, JPG, TGA, PNG, PPM through Pillow; DDS with DXT1–5, cube maps, volumes and mip
chains through :mod:`.dds`), D3DXGetImageInfoFromFile*, D3DXLoadSurfaceFrom*,
D3DXCreate(Cube|Volume)Texture[FromFile*], D3DXCheck*TextureRequirements, D3DXFillTexture,
D3DXFilterTexture and D3DXSave(Surface|Texture)ToFile*, with the header's constants and
D3DXIMAGE_INFO.  D3DX reaches resources as a C program does (CreateTexture, LockRect,
GetLevelDesc, UpdateTexture); nothing here touches pyd3d9's runtime or devices.

Conventions (DESIGN §3): C names and parameter order; the trailing out-pointer (ppTexture,
ppDestBuf) is the return value; in-memory file data drops SrcDataSize; optional pSrcInfo
out-pointers stay parameters and a passed D3DXIMAGE_INFO is filled in place; palettes must
be None (palettized formats are not supported).
"""

from . import constants, create, fill, load, mipmaps, requirements, save
from .constants import *  # noqa: F401,F403
from .create import *  # noqa: F401,F403
from .fill import *  # noqa: F401,F403
from .load import (D3DXLoadSurfaceFromFile, D3DXLoadSurfaceFromFileInMemory,  # noqa: F401
                   D3DXLoadSurfaceFromMemory, D3DXLoadSurfaceFromSurface)
from .mipmaps import D3DXFilterTexture  # noqa: F401
from .requirements import (D3DXCheckCubeTextureRequirements,  # noqa: F401
                           D3DXCheckTextureRequirements, D3DXCheckVolumeTextureRequirements,
                           D3DXCreateCubeTexture, D3DXCreateTexture, D3DXCreateVolumeTexture)
from .save import *  # noqa: F401,F403

__all__ = (list(constants.__all__) + list(create.__all__) + list(fill.__all__)
           + ["D3DXLoadSurfaceFromFile", "D3DXLoadSurfaceFromFileInMemory",
              "D3DXLoadSurfaceFromMemory", "D3DXLoadSurfaceFromSurface", "D3DXFilterTexture",
              "D3DXCheckTextureRequirements", "D3DXCheckCubeTextureRequirements",
              "D3DXCheckVolumeTextureRequirements", "D3DXCreateTexture", "D3DXCreateCubeTexture",
              "D3DXCreateVolumeTexture"]
           + list(save.__all__))
