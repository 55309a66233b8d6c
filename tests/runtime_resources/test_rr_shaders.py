"""Shader objects: token-stream validation and GetFunction."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError
from pyd3d9.runtime.shader9 import create_pixel_shader, create_vertex_shader

VS_1_1 = [0xFFFE0101, 0x0000001F, 0x80000000, 0x900F0000,
          0x00000009, 0xC0010000, 0x90E40000, 0xA0E40000, 0x0000FFFF]
PS_1_1_DEF = [0xFFFF0101, 0x00000051, 0xA00F0000, 0x0000FFFF, 0x3F800000, 0, 0x3F800000,
              0x00000001, 0x800F0000, 0xA0E40000, 0x0000FFFF]
PS_3_0 = [0xFFFF0300, 0x0000FFFE | (2 << 16), 0x0000FFFF, 0x42415443,       # comment holding END
          0x02000001, 0x800F0800, 0xA0E40000, 0x0000FFFF]


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


class Buffer:
    def __init__(self, data):
        self.data = data

    def GetBufferPointer(self):
        return self.data


@pytest.mark.parametrize("make", [
    lambda t: t, lambda t: np.array(t, np.uint32), lambda t: np.array(t, "<u4").tobytes(),
    lambda t: Buffer(np.array(t, "<u4").tobytes()), lambda t: bytearray(np.array(t, "<u4").tobytes())])
def test_accepted_inputs(dev, make):
    vs = create_vertex_shader(dev, make(VS_1_1))
    assert vs.version == (1, 1)
    assert vs.GetFunction() == np.array(VS_1_1, "<u4").tobytes()
    assert vs.tokens.dtype == np.uint32 and vs.tokens.tolist() == VS_1_1


def test_end_token_search_skips_def_constants_and_comments(dev):
    ps = create_pixel_shader(dev, PS_1_1_DEF + [0x12345678])
    assert ps.tokens.tolist() == PS_1_1_DEF                # words after END are dropped
    ps3 = create_pixel_shader(dev, PS_3_0)
    assert ps3.version == (3, 0) and len(ps3.tokens) == 8
    assert ps3.GetDevice() is dev


@pytest.mark.parametrize("create,tokens", [
    (create_vertex_shader, [0xFFFF0200, 0x0000FFFF]),          # a pixel version for a VS
    (create_pixel_shader, [0xFFFE0200, 0x0000FFFF]),
    (create_vertex_shader, [0xFFFE0100, 0x0000FFFF]),          # vs_1_0 is not D3D9
    (create_vertex_shader, [0xFFFE0102, 0x0000FFFF]),
    (create_pixel_shader, [0xFFFF0105, 0x0000FFFF]),
    (create_vertex_shader, [0xFFFE03FF, 0x0000FFFF]),          # vs_3_sw
    (create_vertex_shader, [0xFFFE0400, 0x0000FFFF]),
    (create_vertex_shader, VS_1_1[:-1]),                       # no END
    (create_pixel_shader, PS_3_0[:3]),                         # END only inside a comment
    (create_vertex_shader, []),
    (create_vertex_shader, b"\x01\x01\xfe\xff\xff"),           # not whole tokens
    (create_vertex_shader, None),
    (create_vertex_shader, "vs_1_1"),
])
def test_rejected_streams(dev, create, tokens):
    assert hr(create, dev, tokens) == D3DERR_INVALIDCALL
    assert dev.refcount == 1


def test_version_limited_by_caps(dev):
    dev._caps.PixelShaderVersion = 0xFFFF0200
    create_pixel_shader(dev, [0xFFFF0200, 0x0000FFFF])
    assert hr(create_pixel_shader, dev, [0xFFFF0201, 0x0000FFFF]) == D3DERR_INVALIDCALL
    dev._caps.VertexShaderVersion = 0xFFFE0101
    assert hr(create_vertex_shader, dev, [0xFFFE0200, 0x0000FFFF]) == D3DERR_INVALIDCALL


def test_leak_description(dev):
    vs = create_vertex_shader(dev, [0xFFFE0201, 0x0000FFFF])
    assert vs._describe_leak() == "IDirect3DVertexShader9 vs_2_x 2 tokens (refcount 1)"
