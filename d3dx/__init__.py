"""d3dx: the analogue of d3dx9.dll, built on pyd3d9.

`from d3dx import *` gives a tutorial port the D3DX names it uses. `__all__` is built from
the submodules' own lists so that the star import never exports a submodule object (a
submodule named `math` would otherwise shadow the standard library's `math`).
"""

from .math import *  # noqa: F401,F403
from .buffer import *  # noqa: F401,F403
from .texture import *  # noqa: F401,F403
from .shader import *  # noqa: F401,F403
from .effect import *  # noqa: F401,F403
from .hlsl.preprocessor import D3DXPreprocessShader  # noqa: F401
from .hlsl.compile import *  # noqa: F401,F403
from .hlsl import compile as _compile
from . import buffer as _buffer, effect as _effect, math as _math, shader as _shader, \
    texture as _texture

__all__ = list(_math.__all__) + list(_buffer.__all__) + list(_texture.__all__) + list(_shader.__all__) + \
    list(_effect.__all__) + ["D3DXPreprocessShader"] + [
        n for n in _compile.__all__ if n not in ("compile_function", "CompiledShader")]
