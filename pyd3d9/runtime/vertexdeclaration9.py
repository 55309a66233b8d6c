"""IDirect3DVertexDeclaration9 and CreateVertexDeclaration's validation (spec §4).

The element list must end with ``D3DDECL_END()`` ({0xFF, 0, UNUSED, 0, 0, 0}); elements are
``D3DVERTEXELEMENT9`` objects or 6-tuples (Stream, Offset, Type, Method, Usage, UsageIndex).
Each element is checked, INVALIDCALL naming the element and the rule otherwise:

- at most MAXD3DDECLLENGTH (64) elements before the END;
- Stream < 16 (and below the caps' MaxStreams), Offset a multiple of 4 (and below 0x10000);
- Type ≤ UNUSED (17) and, for the types the caps gate, present in the caps' DeclTypes;
- Method ≤ LOOKUPPRESAMPLED (6); Usage ≤ SAMPLE (13); UsageIndex ≤ 15;
- Type UNUSED only with Method UV or LOOKUPPRESAMPLED;
- every (Usage, UsageIndex) pair once.

D3D9 does not require the elements to be sorted by stream or offset, nor checks that they
do not overlap (aliasing one value as two inputs is legal), so neither does pyd3d9. A list
of just the END element is a valid, empty declaration.
"""

from __future__ import annotations

from ..backend import VertexElement
from ..com import DeviceChild
from ..errors import InvalidCallError
from ..fvf import declaration_from_fvf
from ..structs import D3DVERTEXELEMENT9, as_index

__all__ = ["IDirect3DVertexDeclaration9", "create_vertex_declaration", "validate_elements",
           "declaration_object_from_fvf"]

_MAX_ELEMENTS = 64
_UNUSED = 17
_METHOD_UV, _METHOD_LOOKUPPRESAMPLED = 4, 6
_POSITIONT = 9
#: D3DDECLTYPE -> the D3DDTCAPS bit a device must report for it.
_DECLTYPE_CAPS = {5: 0x1, 8: 0x2, 9: 0x4, 10: 0x8, 11: 0x10, 12: 0x20, 13: 0x40, 14: 0x80,
                  15: 0x100, 16: 0x200}
_FIELDS = ("Stream", "Offset", "Type", "Method", "Usage", "UsageIndex")


def _as_tuple(where: str, i: int, element) -> tuple[int, ...]:
    try:
        if hasattr(element, "Stream"):
            values = tuple(getattr(element, f) for f in _FIELDS)
        else:
            values = tuple(element)
            if len(values) != 6:
                raise ValueError
    except (AttributeError, TypeError, ValueError):
        raise InvalidCallError(f"{where}: element {i} must be a D3DVERTEXELEMENT9 or a 6-tuple "
                               f"(Stream, Offset, Type, Method, Usage, UsageIndex), got "
                               f"{element!r}") from None
    for name, v in zip(_FIELDS, values):
        index = as_index(v)
        if index is None or index < 0:
            raise InvalidCallError(f"{where}: element {i} {name} must be a non-negative integer, "
                                   f"got {v!r}")
    return tuple(as_index(v) for v in values)


def _is_end(values: tuple[int, ...]) -> bool:
    return values[0] == 0xFF and values[2] == _UNUSED


def validate_elements(where: str, pVertexElements, *, max_streams: int = 16,
                      decl_types: int = 0x3FF) -> tuple[VertexElement, ...]:
    """The validated elements, END excluded (see the module docstring for the rules)."""
    if pVertexElements is None:
        raise InvalidCallError(f"{where}: pVertexElements is NULL")
    try:
        items = list(pVertexElements)
    except TypeError:
        raise InvalidCallError(f"{where}: pVertexElements must be a list of D3DVERTEXELEMENT9 "
                               f"ending with D3DDECL_END()") from None
    elements: list[VertexElement] = []
    seen: dict[tuple[int, int], int] = {}
    for i, item in enumerate(items):
        values = _as_tuple(where, i, item)
        if _is_end(values):
            if i != len(items) - 1:
                raise InvalidCallError(f"{where}: element {i} is D3DDECL_END() but "
                                       f"{len(items) - 1 - i} elements follow it")
            return tuple(elements)
        if i >= _MAX_ELEMENTS:
            raise InvalidCallError(f"{where}: more than {_MAX_ELEMENTS} elements (MAXD3DDECLLENGTH)")
        stream, offset, decltype, method, usage, index = values
        if stream >= min(16, max_streams):
            raise InvalidCallError(f"{where}: element {i} Stream {stream} must be below "
                                   f"{min(16, max_streams)} (only D3DDECL_END uses 0xFF)")
        if offset % 4 or offset > 0xFFFF:
            raise InvalidCallError(f"{where}: element {i} Offset {offset} must be a multiple of 4 "
                                   f"(and fit a WORD)")
        if decltype > _UNUSED:
            raise InvalidCallError(f"{where}: element {i} Type {decltype} is not a D3DDECLTYPE (0-17)")
        if decltype in _DECLTYPE_CAPS and not decl_types & _DECLTYPE_CAPS[decltype]:
            raise InvalidCallError(f"{where}: element {i} Type {decltype} is not supported by the "
                                   f"device (caps DeclTypes)")
        if method > _METHOD_LOOKUPPRESAMPLED:
            raise InvalidCallError(f"{where}: element {i} Method {method} is not a D3DDECLMETHOD (0-6)")
        if usage > 13:
            raise InvalidCallError(f"{where}: element {i} Usage {usage} is not a D3DDECLUSAGE (0-13)")
        if index > 15:
            raise InvalidCallError(f"{where}: element {i} UsageIndex {index} is above 15")
        if decltype == _UNUSED and method not in (_METHOD_UV, _METHOD_LOOKUPPRESAMPLED):
            raise InvalidCallError(f"{where}: element {i} has Type UNUSED, which needs Method UV or "
                                   f"LOOKUPPRESAMPLED")
        if (usage, index) in seen:
            raise InvalidCallError(f"{where}: element {i} repeats Usage {usage} index {index} of "
                                   f"element {seen[(usage, index)]}")
        seen[(usage, index)] = i
        elements.append(VertexElement(*values))
    raise InvalidCallError(f"{where}: the element list does not end with D3DDECL_END()")


class IDirect3DVertexDeclaration9(DeviceChild):
    """A validated declaration: `elements` (END excluded), `has_positiont`, `fvf_source`."""

    _interfaces = ("IDirect3DVertexDeclaration9",)

    def __init__(self, device, elements: tuple[VertexElement, ...], fvf_source: int = 0):
        super().__init__(device)
        self.elements = elements
        self.has_positiont = any(e.Usage == _POSITIONT for e in elements)
        self.fvf_source = fvf_source

    def GetDevice(self):
        """Get the device of the declaration.

        HRESULT GetDevice(IDirect3DDevice9** ppDevice);

        Python: the out-parameter ppDevice is the return value (AddRef'd).
        """
        self._device.AddRef()
        return self._device

    def GetDeclaration(self):
        """Get the elements of the declaration.

        HRESULT GetDeclaration(D3DVERTEXELEMENT9* pElement, UINT* pNumElements);

        Python: both out-parameters are replaced by the return value: the list of elements (its
        length is the C element count).

        A fresh list of D3DVERTEXELEMENT9, D3DDECL_END() included.
        """
        out = [D3DVERTEXELEMENT9(*e) for e in self.elements]
        out.append(D3DVERTEXELEMENT9(0xFF, 0, _UNUSED, 0, 0, 0))
        return out

    def _describe_leak(self) -> str:
        return (f"IDirect3DVertexDeclaration9 {len(self.elements)} elements "
                f"(refcount {self._refcount})")


def create_vertex_declaration(device, pVertexElements):
    """IDirect3DDevice9::CreateVertexDeclaration."""
    caps = device._caps
    elements = validate_elements("IDirect3DDevice9.CreateVertexDeclaration", pVertexElements,
                                 max_streams=caps.MaxStreams or 16, decl_types=caps.DeclTypes)
    return IDirect3DVertexDeclaration9(device, elements)


def declaration_object_from_fvf(device, fvf):
    """The declaration D3D9 makes for SetFVF (what GetVertexDeclaration then returns);
    `fvf_source` records the code."""
    elements = declaration_from_fvf(fvf)
    return IDirect3DVertexDeclaration9(device, elements, int(fvf))
