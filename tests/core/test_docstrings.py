"""Every public D3D9/D3DX method and function says what it is in C and how Python differs.

The walk covers `pyd3d9.__all__`, `d3dx.__all__` and every COM class of the runtime (each
subclass of IUnknown, so the implicit surfaces and swap chains too), with all the public
methods a user can call on them, inherited ones included. A method or function passes when its
docstring starts with a summary line and holds a C prototype with its own name, as the SDK
headers declare it (``HRESULT SetRenderState(D3DRENDERSTATETYPE State, DWORD Value);``,
``#define D3DCOLOR_ARGB(a,r,g,b) ...`` for a macro). Pure Python conveniences, which have no
C form, are listed in PYTHON_ONLY and need a docstring only.
"""

from __future__ import annotations

import enum
import importlib
import inspect
import pkgutil
import re

import pytest

import d3dx
import pyd3d9
import pyd3d9.runtime
from pyd3d9.com import IUnknown

#: Public names with no C counterpart (Python conveniences); each still needs a docstring.
PYTHON_ONLY = frozenset({
    # context managers and image helpers on COM objects
    "locked", "scene", "save_png", "to_rgba",
    # argument coercion and error helpers exported with the structs and HRESULTs
    "as_color_value", "as_matrix", "as_vector", "d3d_error", "hresult_name", "raise_invalid",
    # alternative constructors and conversions of the structure types
    "D3DMATRIX.from_array", "D3DMATRIX.identity", "D3DXCOLOR.to_d3dcolor",
    "D3DXFLOAT16.from_bits", "copy",
})


def c_prototype(name: str) -> re.Pattern:
    """A C declaration of `name`: ``RET [*] name(...);`` or ``#define name(...)``."""
    n = re.escape(name)
    return re.compile(rf"^\s*(?:#define\s+{n}\(|(?:CONST\s+)?[A-Za-z_]\w*(?:\s*\*+\s*|\s+){n}"
                      rf"\s*\([^()]*\)\s*;)", re.M)


def _ours(obj) -> bool:
    return getattr(obj, "__module__", "").split(".")[0] in ("pyd3d9", "d3dx")


def _com_classes() -> set:
    for info in pkgutil.iter_modules(pyd3d9.runtime.__path__):
        importlib.import_module(f"pyd3d9.runtime.{info.name}")
    found, todo = set(), [IUnknown]
    while todo:
        cls = todo.pop()
        if cls not in found:
            found.add(cls)
            todo.extend(cls.__subclasses__())
    return found


def _public_classes() -> set:
    classes = _com_classes()
    for module in (pyd3d9, d3dx):
        for name in module.__all__:
            obj = getattr(module, name)
            if (inspect.isclass(obj) and _ours(obj)
                    and not issubclass(obj, (enum.Enum, BaseException, int))):
                classes.add(obj)
    return classes


def _public_callables():
    """(label, name, callable) for every public function and method."""
    seen = set()
    for module in (pyd3d9, d3dx):
        for name in module.__all__:
            obj = getattr(module, name)
            if callable(obj) and not inspect.isclass(obj) and _ours(obj):
                seen.add(name)
                yield name, name, obj
    for cls in sorted(_public_classes(), key=lambda c: c.__qualname__):
        for name in dir(cls):
            if name.startswith("_"):
                continue
            attr = inspect.getattr_static(cls, name)
            if isinstance(attr, (staticmethod, classmethod)):
                attr = attr.__func__
            if not inspect.isfunction(attr) or not _ours(attr):
                continue
            public = cls.__name__.lstrip("_")
            yield f"{public}.{name}", name, getattr(cls, name)


CALLABLES = sorted(_public_callables(), key=lambda item: item[0])


def test_the_walk_reaches_every_interface():
    names = {label.split(".")[0] for label, _, _ in CALLABLES}
    for iface in ("IUnknown", "IDirect3D9", "IDirect3DDevice9", "IDirect3DSwapChain9",
                  "IDirect3DResource9", "IDirect3DSurface9", "IDirect3DBaseTexture9",
                  "IDirect3DTexture9", "IDirect3DCubeTexture9", "IDirect3DVolumeTexture9",
                  "IDirect3DVolume9", "IDirect3DVertexBuffer9", "IDirect3DIndexBuffer9",
                  "IDirect3DVertexDeclaration9", "IDirect3DVertexShader9",
                  "IDirect3DPixelShader9", "IDirect3DStateBlock9", "IDirect3DQuery9",
                  "ID3DXMatrixStack", "Direct3DCreate9", "D3DXMatrixLookAtLH", "D3DCOLOR_ARGB"):
        assert iface in names, f"the docstring walk does not reach {iface}"
    assert len(CALLABLES) > 500


@pytest.mark.parametrize("label,name,func", CALLABLES, ids=[c[0] for c in CALLABLES])
def test_public_callable_is_documented(label, name, func):
    doc = inspect.getdoc(func)
    assert doc, f"{label} has no docstring"
    summary = doc.splitlines()[0].strip()
    assert summary and not c_prototype(name).match(summary), \
        f"{label}: the docstring must start with a one-line summary"
    if name in PYTHON_ONLY or label in PYTHON_ONLY:
        return
    assert c_prototype(name).search(doc), (
        f"{label}: the docstring lacks the C prototype of {name} (e.g. "
        f"'HRESULT {name}(...);'), followed by how the Python form differs")


def test_python_only_list_names_existing_conveniences():
    labels = {label for label, _, _ in CALLABLES} | {name for _, name, _ in CALLABLES}
    assert PYTHON_ONLY <= labels, f"stale entries: {sorted(PYTHON_ONLY - labels)}"


def test_c_prototype_pattern():
    pattern = c_prototype("SetRenderState")
    assert pattern.search("x\n\nHRESULT SetRenderState(D3DRENDERSTATETYPE State, DWORD Value);\n")
    assert pattern.search("D3DXVECTOR3* SetRenderState(D3DXVECTOR3 *pOut,\n    FLOAT s);")
    assert not pattern.search("SetRenderState(State, Value) sets a state.")
    assert not pattern.search("HRESULT GetRenderState(D3DRENDERSTATETYPE State, DWORD* pValue);")
    assert c_prototype("D3DXToRadian").search("#define D3DXToRadian(degree) ((degree) * 2)")


def test_buffer_lock_says_what_it_returns():
    from pyd3d9.runtime.buffer9 import IDirect3DIndexBuffer9, IDirect3DVertexBuffer9
    for cls in (IDirect3DVertexBuffer9, IDirect3DIndexBuffer9):
        doc = inspect.getdoc(cls.Lock)
        assert "HRESULT Lock(UINT OffsetToLock, UINT SizeToLock, void** ppbData, DWORD Flags);" in doc
        for words in ("uint8", "numpy view", "memcpy", "view[:] = data"):
            assert words in doc, f"{cls.__name__}.Lock does not mention {words!r}"
