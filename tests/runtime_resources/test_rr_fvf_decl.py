"""FVF codes and vertex declarations."""

import pytest

from pyd3d9.backend import VertexElement as E
from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError
from pyd3d9.fvf import declaration_from_fvf, fvf_vertex_size, validate_fvf
from pyd3d9.runtime.vertexdeclaration9 import create_vertex_declaration, declaration_object_from_fvf
from pyd3d9.structs import D3DVERTEXELEMENT9


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


FVF_TABLE = [
    (D3DFVF_XYZ, 12, [E(0, 0, 2, 0, 0, 0)]),
    (D3DFVF_XYZRHW | D3DFVF_DIFFUSE, 20, [E(0, 0, 3, 0, 9, 0), E(0, 16, 4, 0, 10, 0)]),
    (D3DFVF_XYZW, 16, [E(0, 0, 3, 0, 0, 0)]),
    (D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_TEX1, 32,
     [E(0, 0, 2, 0, 0, 0), E(0, 12, 2, 0, 3, 0), E(0, 24, 1, 0, 5, 0)]),
    (D3DFVF_XYZB2 | D3DFVF_NORMAL, 32,
     [E(0, 0, 2, 0, 0, 0), E(0, 12, 1, 0, 1, 0), E(0, 20, 2, 0, 3, 0)]),
    (D3DFVF_XYZB3 | D3DFVF_LASTBETA_UBYTE4, 24,
     [E(0, 0, 2, 0, 0, 0), E(0, 12, 1, 0, 1, 0), E(0, 20, 5, 0, 2, 0)]),
    (D3DFVF_XYZB1 | D3DFVF_LASTBETA_D3DCOLOR, 16, [E(0, 0, 2, 0, 0, 0), E(0, 12, 4, 0, 2, 0)]),
    (D3DFVF_XYZB5 | D3DFVF_LASTBETA_UBYTE4, 32,
     [E(0, 0, 2, 0, 0, 0), E(0, 12, 3, 0, 1, 0), E(0, 28, 5, 0, 2, 0)]),
    (D3DFVF_XYZ | D3DFVF_PSIZE | D3DFVF_DIFFUSE | D3DFVF_SPECULAR, 24,
     [E(0, 0, 2, 0, 0, 0), E(0, 12, 0, 0, 4, 0), E(0, 16, 4, 0, 10, 0), E(0, 20, 4, 0, 10, 1)]),
    (D3DFVF_XYZ | D3DFVF_TEX3 | D3DFVF_TEXCOORDSIZE1(0) | D3DFVF_TEXCOORDSIZE4(1)
     | D3DFVF_TEXCOORDSIZE3(2), 12 + 4 + 16 + 12,
     [E(0, 0, 2, 0, 0, 0), E(0, 12, 0, 0, 5, 0), E(0, 16, 3, 0, 5, 1), E(0, 32, 2, 0, 5, 2)]),
    (D3DFVF_DIFFUSE, 4, [E(0, 0, 4, 0, 10, 0)]),
    (D3DFVF_XYZ | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE3(5), 20, [E(0, 0, 2, 0, 0, 0), E(0, 12, 1, 0, 5, 0)]),
]


@pytest.mark.parametrize("fvf,size,elements", FVF_TABLE)
def test_fvf_tables(fvf, size, elements):
    assert fvf_vertex_size(fvf) == size
    assert list(declaration_from_fvf(fvf)) == elements


@pytest.mark.parametrize("fvf", [0x1, 0x2000, 0x4004, 0x4006, D3DFVF_XYZ | 0x900,
                                 D3DFVF_XYZ | D3DFVF_LASTBETA_UBYTE4,
                                 D3DFVF_XYZB2 | D3DFVF_LASTBETA_UBYTE4 | D3DFVF_LASTBETA_D3DCOLOR,
                                 D3DFVF_XYZB5, -1, 1 << 32, 2.0])
def test_bad_fvf(fvf):
    assert hr(validate_fvf, fvf) == D3DERR_INVALIDCALL


def END():
    return D3DVERTEXELEMENT9(0xFF, 0, D3DDECLTYPE_UNUSED, 0, 0, 0)


def test_create_and_get_declaration(dev):
    els = [D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0),
           (1, 4, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 0),
           D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT16_2, 0, D3DDECLUSAGE_TEXCOORD, 3),
           D3DDECL_END()]
    decl = create_vertex_declaration(dev, els)
    assert decl.elements == (E(0, 0, 2, 0, 0, 0), E(1, 4, 4, 0, 10, 0), E(0, 12, 15, 0, 5, 3))
    assert decl.has_positiont is False and decl.fvf_source == 0
    got = decl.GetDeclaration()
    assert got == [D3DVERTEXELEMENT9(0, 0, 2, 0, 0, 0), D3DVERTEXELEMENT9(1, 4, 4, 0, 10, 0),
                   D3DVERTEXELEMENT9(0, 12, 15, 0, 5, 3), END()]
    got.pop()
    assert len(decl.GetDeclaration()) == 4              # a fresh list each time
    assert decl.GetDevice() is dev and dev.refcount == 3
    assert create_vertex_declaration(dev, [END()]).elements == ()
    t = create_vertex_declaration(dev, [(0, 0, 3, 0, D3DDECLUSAGE_POSITIONT, 0), END()])
    assert t.has_positiont is True
    assert decl._describe_leak() == "IDirect3DVertexDeclaration9 3 elements (refcount 1)"


def test_declaration_from_fvf_object(dev):
    d = declaration_object_from_fvf(dev, D3DFVF_XYZRHW | D3DFVF_TEX1)
    assert d.fvf_source == D3DFVF_XYZRHW | D3DFVF_TEX1 and d.has_positiont
    assert d.elements == (E(0, 0, 3, 0, 9, 0), E(0, 16, 1, 0, 5, 0))


P = (0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0)


@pytest.mark.parametrize("els", [
    [P],                                                         # no END
    [P, END(), P],                                               # END not last
    [(16, 0, 2, 0, 0, 0), END()],                                # stream
    [(0, 2, 2, 0, 0, 0), END()],                                 # offset
    [(0, 0, 18, 0, 0, 0), END()],                                # type
    [(0, 0, 2, 7, 0, 0), END()],                                 # method
    [(0, 0, 2, 0, 14, 0), END()],                                # usage
    [(0, 0, 2, 0, 5, 16), END()],                                # usage index
    [(0, 0, D3DDECLTYPE_UNUSED, 0, 5, 0), END()],                # UNUSED needs UV/LOOKUPPRESAMPLED
    [P, (0, 12, 2, 0, D3DDECLUSAGE_POSITION, 0), END()],         # repeated (usage, index)
    [(0, 4 * i, 0, 0, 5, i % 16) if i < 16 else (0, 4 * i, 0, 0, 6 + i // 16, i % 16)
     for i in range(65)] + [END()],                              # 65 elements
    [(0, 0, 2, 0), END()],                                       # not 6 fields
    [(0, -4, 2, 0, 0, 0), END()],
    None,
])
def test_bad_declarations(dev, els):
    assert hr(create_vertex_declaration, dev, els) == D3DERR_INVALIDCALL
    assert dev.refcount == 1


def test_declaration_rules_that_pass(dev):
    # unsorted offsets, overlapping elements and UNUSED with method UV are all accepted
    els = [(0, 12, 2, 0, 3, 0), (0, 0, 2, 0, 0, 0), (0, 0, 0, 0, 5, 0),
           (0, 0, D3DDECLTYPE_UNUSED, D3DDECLMETHOD_UV, D3DDECLUSAGE_TEXCOORD, 1), END()]
    assert len(create_vertex_declaration(dev, els).elements) == 4
    assert len(create_vertex_declaration(
        dev, [(i // 4, 4 * (i % 4), 0, 0, 5 + i // 16, i % 16) for i in range(64)] + [END()]).elements) == 64


def test_decltype_caps_gate(dev):
    dev._caps.DeclTypes = 0
    assert hr(create_vertex_declaration, dev, [(0, 0, D3DDECLTYPE_UBYTE4, 0, 2, 0), END()]) \
        == D3DERR_INVALIDCALL
    create_vertex_declaration(dev, [(0, 0, D3DDECLTYPE_SHORT2, 0, 5, 0), END()])
