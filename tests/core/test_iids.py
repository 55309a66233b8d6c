"""The IIDs of d3d9.h and QueryInterface / GetContainer by every riid form, on a real device."""

from __future__ import annotations

import uuid

import pytest

import pyd3d9.constants as C
from pyd3d9.com import interface_name
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import D3DError
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from pyd3d9.runtime.texture9 import IDirect3DBaseTexture9
from pyd3d9.structs import D3DPRESENT_PARAMETERS, D3DVERTEXELEMENT9

# The DECLSPEC_UUID strings of d3d9.h, in the header's own spelling (mixed case).
HEADER_UUIDS = {
    "IUnknown": "00000000-0000-0000-C000-000000000046",
    "IDirect3D9": "81BDCBCA-64D4-426d-AE8D-AD0147F4275C",
    "IDirect3DDevice9": "D0223B96-BF7A-43fd-92BD-A43B0D82B9EB",
    "IDirect3DStateBlock9": "B07C4FE5-310D-4ba8-A23C-4F0F206F218B",
    "IDirect3DResource9": "05EEC05D-8F7D-4362-B999-D1BAF357C704",
    "IDirect3DVertexDeclaration9": "DD13C59C-36FA-4098-A8FB-C7ED39DC8546",
    "IDirect3DVertexShader9": "EFC5557E-6265-4613-8A94-43857889EB36",
    "IDirect3DPixelShader9": "6D3BDBDC-5B02-4415-B852-CE5E8BCCB289",
    "IDirect3DBaseTexture9": "580CA87E-1D3C-4d54-991D-B7D3E3C298CE",
    "IDirect3DTexture9": "85C31227-3DE5-4f00-9B3A-F11AC38C18B5",
    "IDirect3DVolumeTexture9": "2518526C-E789-4111-A7B9-47EF328D13E6",
    "IDirect3DCubeTexture9": "FFF32F81-D953-473a-9223-93D652ABA93F",
    "IDirect3DVertexBuffer9": "B64BB1B5-FD70-4df6-BF91-19D0A12455E3",
    "IDirect3DIndexBuffer9": "7C9DD65E-D3F7-4529-ACEE-785830ACDE35",
    "IDirect3DSurface9": "0CFBAF3A-9FF6-429a-99B3-A2796AF8B89B",
    "IDirect3DVolume9": "24F416E6-1F67-4aa7-B88E-D33F6F3128A1",
    "IDirect3DSwapChain9": "794950F2-ADFC-458a-905E-10A10B0B503B",
    "IDirect3DQuery9": "d9771460-a695-4f26-bbd3-27b840b541cc",
    "IDirect3D9Ex": "02177241-69FC-400C-8FF1-93A44DF6861D",
    "IDirect3DDevice9Ex": "B18B10CE-2649-405a-870F-95F777D4313A",
    "IDirect3DSwapChain9Ex": "91886CAF-1C3D-4d2e-A0AB-3E4C7D8D3303",
}


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


def define_guid(l, w1, w2, *b):
    """A GUID from the fields of a DEFINE_GUID line."""
    return uuid.UUID(fields=(l, w1, w2, b[0], b[1], int.from_bytes(bytes(b[2:]), "big")))


# -- the constants ------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(HEADER_UUIDS))
def test_iid_matches_the_header(name):
    iid = getattr(C, "IID_" + name)
    assert type(iid) is uuid.UUID
    assert iid == uuid.UUID(HEADER_UUIDS[name])
    assert C.INTERFACE_NAMES[iid] == name


def test_iids_match_the_define_guid_fields():
    assert IID_IDirect3DDevice9 == define_guid(0xd0223b96, 0xbf7a, 0x43fd, 0x92, 0xbd, 0xa4, 0x3b,
                                               0xd, 0x82, 0xb9, 0xeb)
    assert IID_IDirect3DResource9 == define_guid(0x5eec05d, 0x8f7d, 0x4362, 0xb9, 0x99, 0xd1, 0xba,
                                                 0xf3, 0x57, 0xc7, 0x4)
    assert IID_IDirect3DSurface9 == define_guid(0xcfbaf3a, 0x9ff6, 0x429a, 0x99, 0xb3, 0xa2, 0x79,
                                                0x6a, 0xf8, 0xb8, 0x9b)
    assert IID_IDirect3DSwapChain9 == define_guid(0x794950f2, 0xadfc, 0x458a, 0x90, 0x5e, 0x10, 0xa1,
                                                  0xb, 0xb, 0x50, 0x3b)
    assert IID_IDirect3DSwapChain9Ex == define_guid(0x91886caf, 0x1c3d, 0x4d2e, 0xa0, 0xab, 0x3e, 0x4c,
                                                    0x7d, 0x8d, 0x33, 0x3)
    assert str(IID_IDirect3DDevice9).upper() == "D0223B96-BF7A-43FD-92BD-A43B0D82B9EB"
    # the in-memory GUID layout: Data1..Data3 little-endian, Data4 as written
    assert IID_IDirect3DDevice9.bytes_le == bytes.fromhex("963b22d07abffd4392bda43b0d82b9eb")


def test_the_table_holds_exactly_the_listed_interfaces_and_is_exported():
    assert sorted(C.INTERFACE_NAMES.values()) == sorted(HEADER_UUIDS)
    assert len(set(C.INTERFACE_NAMES)) == len(HEADER_UUIDS)
    namespace = {}
    exec("from pyd3d9.constants import *", namespace)
    for name in HEADER_UUIDS:
        assert namespace["IID_" + name] is getattr(C.iids, "IID_" + name)
    assert namespace["INTERFACE_NAMES"] is C.INTERFACE_NAMES


def test_every_interface_a_class_implements_has_an_iid():
    import importlib
    import pkgutil

    import pyd3d9.runtime as runtime
    from pyd3d9.com import IUnknown
    for info in pkgutil.iter_modules(runtime.__path__):
        importlib.import_module(f"pyd3d9.runtime.{info.name}")
    classes, todo = [], [IUnknown]
    while todo:
        cls = todo.pop()
        if cls.__module__.startswith("pyd3d9."):      # not the fakes other tests define
            classes.append(cls)
        todo.extend(cls.__subclasses__())
    assert len(classes) >= 18
    known = set(C.INTERFACE_NAMES.values())
    for cls in classes:
        assert set(cls._all_interfaces()) <= known, cls.__name__


# -- interface_name ----------------------------------------------------------------------

@pytest.mark.parametrize("riid", [
    IID_IDirect3DTexture9, "{85C31227-3DE5-4f00-9B3A-F11AC38C18B5}",
    "85c31227-3de5-4f00-9b3a-f11ac38c18b5", IID_IDirect3DTexture9.bytes_le,
    bytearray(IID_IDirect3DTexture9.bytes_le), "IID_IDirect3DTexture9", "IDirect3DTexture9",
])
def test_interface_name_forms(riid):
    assert interface_name(riid) == "IDirect3DTexture9"


def test_interface_name_of_a_class_and_of_a_foreign_or_malformed_iid():
    assert interface_name(IDirect3DBaseTexture9) == "IDirect3DBaseTexture9"
    foreign = uuid.UUID("12345678-9abc-def0-1234-56789abcdef0")
    assert interface_name(foreign) == "{12345678-9ABC-DEF0-1234-56789ABCDEF0}"
    assert interface_name(str(foreign)) == "{12345678-9ABC-DEF0-1234-56789ABCDEF0}"
    # unbalanced braces are no GUID: taken as a (unknown) name
    assert interface_name("{85C31227-3DE5-4f00-9B3A-F11AC38C18B5") == "{85C31227-3DE5-4f00-9B3A-F11AC38C18B5"


@pytest.mark.parametrize("riid", [None, 5, 1.0, b"\x00" * 15, [IID_IUnknown]])
def test_interface_name_refuses_what_is_no_iid(riid):
    with pytest.raises(D3DError) as e:
        interface_name(riid, "X.QueryInterface")
    assert e.value.hresult == E_NOINTERFACE
    assert "X.QueryInterface: riid " in str(e.value) and "is not an interface ID" in str(e.value)


# -- QueryInterface / GetContainer on a real device --------------------------------------

@pytest.fixture(params=[D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def env(request):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(BackBufferWidth=8, BackBufferHeight=4, BackBufferFormat=D3DFMT_X8R8G8B8,
                               SwapEffect=D3DSWAPEFFECT_DISCARD, Windowed=1)
    device = d3d.CreateDevice(0, request.param, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    yield d3d, device
    assert device.Release() == 0
    assert d3d.Release() == 0


def forms(iid: uuid.UUID):
    """Every spelling of one IID that QueryInterface takes."""
    name = C.INTERFACE_NAMES[iid]
    return [iid, "{" + str(iid).upper() + "}", str(iid), iid.bytes_le, "IID_" + name, name]


@pytest.mark.parametrize("iid", [IID_IDirect3DTexture9, IID_IDirect3DBaseTexture9,
                                 IID_IDirect3DResource9, IID_IUnknown])
def test_texture_answers_its_interfaces_in_every_form(env, iid):
    _, dev = env
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    for n, riid in enumerate(forms(iid), start=2):
        assert tex.QueryInterface(riid) is tex
        assert tex.refcount == n
    while tex.Release():
        pass


@pytest.mark.parametrize("iid", [IID_IDirect3DSurface9, IID_IDirect3DCubeTexture9,
                                 IID_IDirect3DDevice9, IID_IDirect3DDevice9Ex])
def test_texture_refuses_other_interfaces_in_every_form(env, iid):
    _, dev = env
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    for riid in forms(iid):
        assert hr(tex.QueryInterface, riid) == E_NOINTERFACE
        assert tex.refcount == 1
    assert hr(tex.QueryInterface, uuid.UUID("12345678-9abc-def0-1234-56789abcdef0")) == E_NOINTERFACE
    assert hr(tex.QueryInterface, None) == E_NOINTERFACE
    assert tex.refcount == 1
    assert tex.Release() == 0


def test_every_object_answers_its_own_iid_and_iunknown_only(env):
    d3d, dev = env
    objects = [
        (d3d, IID_IDirect3D9),
        (dev, IID_IDirect3DDevice9),
        (dev.CreateCubeTexture(4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED), IID_IDirect3DCubeTexture9),
        (dev.CreateVolumeTexture(4, 4, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
         IID_IDirect3DVolumeTexture9),
        (dev.CreateVertexBuffer(64, 0, 0, D3DPOOL_MANAGED), IID_IDirect3DVertexBuffer9),
        (dev.CreateIndexBuffer(12, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED), IID_IDirect3DIndexBuffer9),
        (dev.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None),
         IID_IDirect3DSurface9),
        (dev.CreateVertexDeclaration([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0,
                                                        D3DDECLUSAGE_POSITION, 0), D3DDECL_END()]),
         IID_IDirect3DVertexDeclaration9),
        (dev.CreateVertexShader([0xFFFE0300, 0x0000FFFF]), IID_IDirect3DVertexShader9),
        (dev.CreatePixelShader([0xFFFF0200, 0x0000FFFF]), IID_IDirect3DPixelShader9),
        (dev.CreateStateBlock(D3DSBT_ALL), IID_IDirect3DStateBlock9),
        (dev.CreateQuery(D3DQUERYTYPE_EVENT), IID_IDirect3DQuery9),
        (dev.GetSwapChain(0), IID_IDirect3DSwapChain9),
    ]
    resources = {IID_IDirect3DCubeTexture9, IID_IDirect3DVolumeTexture9, IID_IDirect3DVertexBuffer9,
                 IID_IDirect3DIndexBuffer9, IID_IDirect3DSurface9}
    for obj, own in objects:
        count = obj.refcount
        answers = {own, IID_IUnknown} | ({IID_IDirect3DResource9} if own in resources else set())
        if own in (IID_IDirect3DCubeTexture9, IID_IDirect3DVolumeTexture9):
            answers.add(IID_IDirect3DBaseTexture9)
        for iid in C.INTERFACE_NAMES:
            if iid in answers:
                assert obj.QueryInterface(iid) is obj, (own, iid)
                assert obj.Release() == count
            else:
                assert hr(obj.QueryInterface, iid) == E_NOINTERFACE, (own, iid)
            assert obj.refcount == count
    for obj, _ in objects[2:]:
        assert obj.Release() == 0


def test_sub_objects_query_and_get_container_in_every_form(env):
    _, dev = env
    tex = dev.CreateTexture(4, 4, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    level = tex.GetSurfaceLevel(1)
    assert tex.refcount == 2
    assert level.QueryInterface("{0cfbaf3a-9ff6-429a-99b3-a2796af8b89b}") is level
    assert tex.refcount == 3                       # a level's count is its texture's
    for n, riid in enumerate(forms(IID_IDirect3DTexture9) + forms(IID_IDirect3DBaseTexture9), start=4):
        assert level.GetContainer(riid) is tex and tex.refcount == n
    for riid in forms(IID_IDirect3DCubeTexture9) + forms(IID_IDirect3DSwapChain9):
        assert hr(level.GetContainer, riid) == E_NOINTERFACE
    assert tex.refcount == 15
    while tex.Release():
        pass

    cube = dev.CreateCubeTexture(4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    face = cube.GetCubeMapSurface(D3DCUBEMAP_FACE_NEGATIVE_Z, 0)
    assert face.GetContainer("FFF32F81-D953-473a-9223-93D652ABA93F") is cube and cube.refcount == 3
    assert cube.Release() == 2 and cube.Release() == 1 and cube.Release() == 0

    vtex = dev.CreateVolumeTexture(4, 4, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    vol = vtex.GetVolumeLevel(0)
    assert vol.GetContainer(IID_IDirect3DVolumeTexture9) is vtex and vtex.refcount == 3
    assert vol.QueryInterface(IID_IDirect3DVolume9) is vol and vtex.refcount == 4
    assert hr(vol.GetContainer, IID_IDirect3DTexture9) == E_NOINTERFACE and vtex.refcount == 4
    while vtex.Release():
        pass

    chain = dev.GetSwapChain(0)
    bb = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    assert bb.GetContainer(IID_IDirect3DSwapChain9) is chain and chain.refcount == 2
    assert hr(bb.GetContainer, IID_IDirect3DDevice9) == E_NOINTERFACE
    plain = dev.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    before = dev.refcount
    assert plain.GetContainer(IID_IDirect3DDevice9.bytes_le) is dev and dev.refcount == before + 1
    for obj in (dev, plain, bb, chain, chain):
        obj.Release()
