"""Declare each D3D9 enum once and derive its C-spelled module names.

An enum class such as ``D3DFORMAT`` carries the short member names
(``D3DFORMAT.A8R8G8B8``); :func:`export` writes the C names
(``D3DFMT_A8R8G8B8 = 21``) into a module's namespace so both spellings come
from one table.  The C names are bound to plain ``int`` values, not to enum
members: C code does arithmetic on them (``flags & ~D3DUSAGE_DYNAMIC``), and an
``IntFlag``'s ``~`` only inverts the bits the class knows, which would silently
clear unknown bits.

Members whose C suffix starts with a digit (``D3DVBF_1WEIGHTS``,
``D3DMULTISAMPLE_2_SAMPLES``) cannot be Python identifiers, so the class spells
them with a leading underscore (``D3DVERTEXBLENDFLAGS._1WEIGHTS``); the
underscore is dropped for the C name.
"""

from __future__ import annotations

import enum

#: enum class -> the C prefix of its members, filled by export().
PREFIXES: dict[type[enum.Enum], str] = {}


def c_suffix(member_name: str) -> str:
    """The C spelling of a member name (``_2_SAMPLES`` -> ``2_SAMPLES``)."""
    if member_name[:1] == "_" and member_name[1:2].isdigit():
        return member_name[1:]
    return member_name


def export(namespace: dict, enum_cls: type[enum.Enum], prefix: str) -> list[str]:
    """Bind ``prefix + member`` to the member's int value in ``namespace``.

    Returns the class name and the C names, for the module's ``__all__``.
    A C name bound before to a different value is a table error and raises.
    """
    names = [enum_cls.__name__]
    namespace[enum_cls.__name__] = enum_cls
    for member_name, member in enum_cls.__members__.items():
        c_name = prefix + c_suffix(member_name)
        value = int(member)
        old = namespace.get(c_name)
        if old is not None and old != value:
            raise ValueError(f"{c_name} declared twice: {old:#x} and {value:#x}")
        namespace[c_name] = value
        names.append(c_name)
    PREFIXES[enum_cls] = prefix
    return names


def c_name(enum_cls: type[enum.Enum], value: int) -> str | None:
    """The C name of ``value`` in ``enum_cls`` (``D3DRS_ZENABLE``), or None if undefined.

    Meant for error messages: ``f"{c_name(D3DRENDERSTATETYPE, 7)} ..."``.
    """
    try:
        member = enum_cls(value)
    except ValueError:
        return None
    if member.name is None or "|" in member.name:   # an IntFlag combination has no one name
        return None
    return PREFIXES.get(enum_cls, "") + c_suffix(member.name)
