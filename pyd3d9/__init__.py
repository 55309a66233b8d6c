"""pyd3d9: Direct3D 9 rebuilt in Python (the analogue of d3d9.dll).

`from pyd3d9 import *` gives a tutorial port everything it names: the constants and
macros of d3d9types.h / d3d9caps.h / d3d9.h, the structures, the HRESULTs and `D3DError`,
and `Direct3DCreate9`.
"""

from .constants import *  # noqa: F401,F403
from .errors import *  # noqa: F401,F403
from .structs import *  # noqa: F401,F403
from .runtime.direct3d9 import Direct3DCreate9, IDirect3D9
from . import constants as _constants, errors as _errors, structs as _structs

__all__ = sorted(set(_constants.__all__) | set(_errors.__all__) | set(_structs.__all__)
                 | {"Direct3DCreate9", "IDirect3D9"})
