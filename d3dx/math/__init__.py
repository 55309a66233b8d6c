"""d3dx.math: the whole of d3dx9math.h — types, functions, the matrix stack.

``from d3dx.math import *`` gives every name a tutorial uses: the D3DX types
(D3DXVECTOR2/3/4, D3DXMATRIX, D3DXQUATERNION, D3DXPLANE, D3DXCOLOR, D3DXFLOAT16
and the _16F vectors), every D3DXVec*/D3DXMatrix*/D3DXQuaternion*/D3DXPlane*/
D3DXColor*/D3DXSH* function, D3DXFresnelTerm, the float16 array conversions,
D3DXCreateMatrixStack and the header's constants and macros.

Conventions (DESIGN §3): the C out-parameter is the return value, several of them
a tuple in C order (``inv, det = D3DXMatrixInverse(m)``); pointer arguments accept
the D3DX types, pyd3d9 structs with the C field names, numpy arrays and sequences;
NULL is None.  Results are float32, computed in float64 and rounded once.
"""

from . import (color, constants, float16, matrix, matrix_stack, plane, quaternion, sh, types,
               vector)
from .color import *  # noqa: F401,F403
from .constants import *  # noqa: F401,F403
from .float16 import *  # noqa: F401,F403
from .matrix import *  # noqa: F401,F403
from .matrix_stack import *  # noqa: F401,F403
from .plane import *  # noqa: F401,F403
from .quaternion import *  # noqa: F401,F403
from .sh import *  # noqa: F401,F403
from .types import *  # noqa: F401,F403
from .vector import *  # noqa: F401,F403

__all__ = [name for module in (types, float16, constants, vector, matrix, quaternion, plane,
                               color, sh, matrix_stack)
           for name in module.__all__]
