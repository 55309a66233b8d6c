"""Every D3D9 enum, flag, limit and macro, under its C name and as an IntEnum/IntFlag class.

``D3DFORMAT.A8R8G8B8 == D3DFMT_A8R8G8B8 == 21``.  The C names are plain ints
(see :mod:`._export` for why); the classes give names back to numbers
(``D3DRENDERSTATETYPE(7).name``, or :func:`c_name` for the C spelling).

Submodules group the tables by what they describe; HRESULTs are defined in
:mod:`pyd3d9.errors` and re-exported here.
"""

from __future__ import annotations

from .. import errors as _errors
from . import caps as _caps
from . import device as _device
from . import iids as _iids
from . import macros as _macros
from . import resources as _resources
from . import states as _states
from . import vertex as _vertex
from ._export import c_name
from .caps import *          # noqa: F401,F403
from .device import *        # noqa: F401,F403
from .iids import *          # noqa: F401,F403
from .macros import *        # noqa: F401,F403
from .resources import *     # noqa: F401,F403
from .states import *        # noqa: F401,F403
from .vertex import *        # noqa: F401,F403

_HRESULT_EXPORTS = [name for name in _errors._HRESULT_SYMBOLS] + ["S_OK", "FAILED", "SUCCEEDED"]
globals().update({name: getattr(_errors, name) for name in _HRESULT_EXPORTS})


def _collect() -> list[str]:
    """__all__ of the submodules, refusing a name that two tables define differently."""
    names: dict[str, object] = {}
    for module in (_resources, _states, _vertex, _caps, _device, _macros, _iids, _errors):
        exported = module.__all__ if module is not _errors else _HRESULT_EXPORTS
        for name in exported:
            value = getattr(module, name)
            if name in names and names[name] is not value and names[name] != value:
                raise ValueError(f"pyd3d9.constants: {name} defined twice")
            names[name] = value
    return list(names)


__all__ = _collect()
