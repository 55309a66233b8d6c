"""Set*/Get* on effect parameters: which calls fit which parameters and D3DX's conversions.

Expected values are computed by hand from D3DX's rules (Wine's d3dx9 effect tests encode
them): BOOL is DWORD != 0, float to INT truncates, the INT fixup packs a float3/float4 as
0xAARRGGBB with clamp(c) * 255.0f truncated, and unpacks with k * (1.0f / 255.0f).
"""

import struct

import numpy as np
import pytest

from d3dx import D3DXMATRIX, D3DXVECTOR4
from pyd3d9 import D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, InvalidCallError
from pyd3d9.errors import E_FAIL, D3DError

from fx_helpers import bits, f32, inv255, make

SRC = r"""
float f = 1.5;
int i = 3;
bool b = true;
float2 v2 = {1, 2};
float3 v3 = {0.1, 0.2, 0.3};
float4 v4 = {1, 0.5, 0.25, 0};
int4 iv = {1, 2, 3, 4};
bool4 bv = {true, false, true, false};
float3x2 m32 = {1, 2, 3, 4, 5, 6};
float4x4 m44;
int2x2 im;
float arr[3] = {1, 2, 3};
float3 varr[2];
float4x4 marr[2];
float3x1 col3;
string s = "hello";
texture t;
sampler sm;
struct S { float a; int2 b; } st = {1.5, 2, 3};
"""


@pytest.fixture
def fx(dev):
    effect = make(dev, SRC)
    yield effect
    effect.Release()


def test_initial_values_are_the_initializers(fx):
    assert fx.GetFloat("f") == 1.5
    assert fx.GetInt("i") == 3
    assert fx.GetBool("b") == 1
    assert fx.GetFloatArray("v3", 3) == [f32(0.1), f32(0.2), f32(0.3)]
    assert fx.GetIntArray("iv", 4) == [1, 2, 3, 4]
    assert fx.GetBoolArray("bv", 4) == [1, 0, 1, 0]
    assert fx.GetFloatArray("m32", 6) == [1, 2, 3, 4, 5, 6]       # row after row
    assert fx.GetFloatArray("arr", 3) == [1, 2, 3]
    assert fx.GetFloat("st.a") == 1.5 and fx.GetIntArray("st.b", 2) == [2, 3]
    assert fx.GetString("s") == "hello"
    assert fx.GetFloatArray("m44", 16) == [0.0] * 16


def test_scalar_conversions(fx):
    fx.SetFloat("i", 2.7)
    assert fx.GetInt("i") == 2                       # truncation
    fx.SetFloat("i", -2.7)
    assert fx.GetInt("i") == -2
    assert fx.GetFloat("i") == -2.0
    fx.SetInt("f", 7)
    assert fx.GetFloat("f") == 7.0
    fx.SetBool("f", True)
    assert fx.GetFloat("f") == 1.0
    fx.SetFloat("b", 0.25)
    assert fx.GetBool("b") == 1
    fx.SetFloat("f", -0.0)                           # DWORD 0x80000000 is not 0: TRUE
    assert fx.GetBool("f") == 1
    fx.SetFloat("f", 0.0)
    assert fx.GetBool("f") == 0
    fx.SetBool("b", 5)                               # BOOL into BOOL: copied bit for bit
    assert fx.GetBool("b") == 5
    fx.SetBool("i", 5)                               # BOOL into INT: 1
    assert fx.GetInt("i") == 1
    fx.SetFloat("f", 0.1)
    assert fx.GetFloat("f") == f32(0.1)


def test_single_value_calls_refuse_other_shapes(fx):
    for call, args in (("SetFloat", (1.0,)), ("SetBool", (1,)), ("GetFloat", ()),
                       ("GetBool", ())):
        for name in ("v4", "arr", "m44", "st", "t", "nothing"):
            with pytest.raises(InvalidCallError):
                getattr(fx, call)(name, *args)
    with pytest.raises(InvalidCallError):
        fx.SetInt("v2", 1)                           # a float2 is not packed as a colour
    with pytest.raises(InvalidCallError):
        fx.GetInt("arr")


def test_int_fixup_of_float_vectors(fx):
    fx.SetInt("v4", 0x80FF7F00 - (1 << 32))
    assert fx.GetFloatArray("v4", 4) == [1.0, inv255(0x7F), 0.0, inv255(0x80)]
    fx.SetInt("v3", 0x00204060)
    assert fx.GetFloatArray("v3", 3) == [inv255(0x20), inv255(0x40), inv255(0x60)]
    fx.SetInt("col3", 0x00FF0000)                    # a 3-row column matrix takes it too
    assert fx.GetFloatArray("col3", 3) == [1.0, 0.0, 0.0]
    fx.SetFloatArray("v4", [1.0, 0.5, 0.25, 2.0], 4)
    # r = 1*255, g = trunc(0.5*255) = 127, b = trunc(0.25*255) = 63, a = clamp(2) = 255
    assert fx.GetInt("v4") == 0xFFFF7F3F - (1 << 32)
    fx.SetFloatArray("v3", [-1.0, float("nan"), 0.999], 3)
    assert fx.GetInt("v3") == (0 << 16) | (255 << 8) | 254          # NaN ends as 1.0


def test_vector_fixup_of_a_single_int(fx):
    fx.SetVector("i", D3DXVECTOR4(1.0, 0.5, 0.0, 0.25))
    assert fx.GetInt("i") == (63 << 24) | (255 << 16) | (127 << 8)
    assert list(fx.GetVector("i")) == [1.0, inv255(127), 0.0, inv255(63)]


def test_vectors(fx):
    fx.SetVector("v2", D3DXVECTOR4(5, 6, 7, 8))
    assert list(fx.GetVector("v2")) == [5.0, 6.0, 0.0, 0.0]
    fx.SetVector("f", [9, 1, 1, 1])
    assert fx.GetFloat("f") == 9.0
    fx.SetVector("bv", [0.5, 0.0, -0.0, 2.0])
    assert fx.GetBoolArray("bv", 4) == [1, 0, 1, 1]
    fx.SetVector("iv", [1.9, -1.9, 3.0, 0.0])
    assert fx.GetIntArray("iv", 4) == [1, -1, 3, 0]
    assert list(fx.GetVector("iv")) == [1.0, -1.0, 3.0, 0.0]
    for bad in ("m44", "varr", "st", "t"):
        with pytest.raises(InvalidCallError):
            fx.SetVector(bad, [0, 0, 0, 0])
        with pytest.raises(InvalidCallError):
            fx.GetVector(bad)


def test_vector_arrays(fx):
    fx.SetVectorArray("varr", [D3DXVECTOR4(1, 2, 3, 4), D3DXVECTOR4(5, 6, 7, 8)], 2)
    assert fx.GetFloatArray("varr", 6) == [1, 2, 3, 5, 6, 7]
    assert [list(v) for v in fx.GetVectorArray("varr", 2)] == [[1, 2, 3, 0], [5, 6, 7, 0]]
    assert fx.GetVectorArray("varr", 0) == []
    with pytest.raises(InvalidCallError):
        fx.SetVectorArray("varr", [[0] * 4] * 3, 3)       # more than its elements
    with pytest.raises(InvalidCallError):
        fx.SetVectorArray("arr", [[0] * 4], 1)            # an array of scalars
    with pytest.raises(InvalidCallError):
        fx.SetVectorArray("v4", [[0] * 4], 1)             # not an array


def test_number_arrays_write_memory_order(fx):
    fx.SetFloatArray("m44", list(range(1, 6)), 5)
    assert fx.GetFloatArray("m44", 16) == [1, 2, 3, 4, 5] + [0.0] * 11
    fx.SetIntArray("bv", [3, 0, -1, 0], 4)                # INT into BOOL: 1/0
    assert fx.GetBoolArray("bv", 4) == [1, 0, 1, 0]
    fx.SetBoolArray("iv", [5, 0, 1, 0], 4)                # BOOLs are written as INTs, uncropped
    assert fx.GetIntArray("iv", 4) == [5, 0, 1, 0]
    fx.SetFloatArray("arr", [7, 8, 9, 10, 11], 5)         # min(Count, size)
    assert fx.GetFloatArray("arr", 99) == [7, 8, 9]
    with pytest.raises(InvalidCallError):
        fx.SetFloatArray("st", [1, 2, 3], 3)
    with pytest.raises(InvalidCallError):
        fx.GetFloatArray("t", 1)


def test_matrices(fx):
    m = D3DXMATRIX(*range(1, 17))
    fx.SetMatrix("m32", m)
    assert fx.GetFloatArray("m32", 6) == [1, 2, 5, 6, 9, 10]
    got = fx.GetMatrix("m32")
    assert [got(r, c) for r in range(4) for c in range(4)] == \
        [1, 2, 0, 0, 5, 6, 0, 0, 9, 10, 0, 0, 0, 0, 0, 0]
    fx.SetMatrixTranspose("m32", m)
    assert fx.GetFloatArray("m32", 6) == [1, 5, 2, 6, 3, 7]
    t = fx.GetMatrixTranspose("m32")
    assert [t(r, c) for r in range(4) for c in range(4)] == \
        [1, 2, 3, 0, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    v = fx.GetMatrixTranspose("v4")                      # a vector reads as a row, untransposed
    assert [v(0, c) for c in range(4)] == [1.0, 0.5, 0.25, 0.0]
    fx.SetMatrix("im", D3DXMATRIX(1.9, -2.5, 0, 0, 3.2, 4.99, 0, 0, *[0] * 8))
    assert fx.GetIntArray("im", 4) == [1, -2, 3, 4]
    with pytest.raises(InvalidCallError):
        fx.SetMatrix("v4", m)
    with pytest.raises(InvalidCallError):
        fx.GetMatrix("marr")                              # an array needs the Array forms


def test_matrix_arrays(fx):
    a = D3DXMATRIX(*range(16))
    b = D3DXMATRIX(*range(100, 116))
    fx.SetMatrixArray("marr", [a, b], 2)
    assert [list(np.asarray(x).reshape(-1)) for x in fx.GetMatrixArray("marr", 2)] == \
        [list(range(16)), list(range(100, 116))]
    fx.SetMatrixTransposePointerArray("marr", [b], 1)
    first = fx.GetMatrixPointerArray("marr", 1)[0]
    assert list(np.asarray(first).reshape(-1)) == list(np.asarray(b).T.reshape(-1))
    back = fx.GetMatrixTransposeArray("marr", 1)[0]
    assert list(np.asarray(back).reshape(-1)) == list(range(100, 116))
    assert fx.GetMatrixArray("marr", 0) == []
    with pytest.raises(InvalidCallError):
        fx.SetMatrixArray("marr", [a, b, a], 3)


def test_raw_values(fx):
    raw = struct.pack("<4f", 1, 2, 3, 4)
    fx.SetValue("v4", raw, 16)
    assert fx.GetValue("v4", 16) == raw
    fx.SetValue("iv", struct.pack("<4i", -1, 0, 7, 8), 16)
    assert fx.GetIntArray("iv", 4) == [-1, 0, 7, 8]
    with pytest.raises(InvalidCallError):
        fx.SetValue("v4", raw[:8], 8)                     # Bytes below the parameter's size
    with pytest.raises(InvalidCallError):
        fx.GetValue("v4", 12)
    with pytest.raises(D3DError) as err:
        fx.SetValue("sm", raw, 16)
    assert err.value.hresult == E_FAIL
    fx.SetRawValue("m44", struct.pack("<2f", 5, 6), 8, 8)
    assert fx.GetFloatArray("m44", 4) == [0, 0, 5, 6]
    fx.SetValue("st", struct.pack("<f2i", 2.5, 4, 5), 12)
    assert fx.GetFloat("st.a") == 2.5 and fx.GetIntArray("st.b", 2) == [4, 5]
    assert fx.GetValue("st", 12) == struct.pack("<f2i", 2.5, 4, 5)


def test_strings_and_textures_hold_references(dev, fx):
    fx.SetString("s", "world")
    assert fx.GetString("s") == "world"
    with pytest.raises(InvalidCallError):
        fx.SetString("f", "x")
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    fx.SetTexture("t", tex)
    assert tex.AddRef() == 3 and tex.Release() == 2      # the effect holds one
    got = fx.GetTexture("t")
    assert got is tex and tex.Release() == 2              # GetTexture AddRef'd it
    fx.SetTexture("t", None)
    assert tex.Release() == 0
    with pytest.raises(InvalidCallError):
        fx.SetTexture("f", None)


def test_released_effect_lets_its_texture_go(dev):
    effect = make(dev, "texture t;")
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    effect.SetTexture("t", tex)
    assert effect.Release() == 0
    assert tex.Release() == 0


def test_int_setters_mark_only_changes(fx):
    store = fx.GetParameterByName(None, "i").store
    before = store.version
    fx.SetInt("i", 3)                                     # same value: not a change
    assert store.version == before
    fx.SetInt("i", 4)
    assert store.version > before
    assert bits(fx.GetFloat("f")) == bits(1.5)
