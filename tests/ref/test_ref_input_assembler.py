"""REF input assembly: every D3DDECLTYPE, streams, strides, indices, instancing and primitive
order (spec §4; pipeline contract §1)."""

import struct

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, COLOR, D3DCOLOR, FLOAT4, POSITIONT, TL_DECL, TL_STRIDE,
                         TRIANGLELIST, covered, packet, pixels32, snapshot, surface, tl_vertices)
from pyd3d9.backend import StreamBinding, VertexElement
from pyd3d9.ref.device import RefDevice
from pyd3d9.ref.input_assembler import decode_element, primitives

f32 = np.float32


def floats(t):
    return [float(x) for x in t]


@pytest.mark.parametrize("decl_type, raw, expected", [
    (0, struct.pack("<f", 2.5), [2.5, 0, 0, 1]),
    (1, struct.pack("<2f", 1, 2), [1, 2, 0, 1]),
    (2, struct.pack("<3f", 1, 2, 3), [1, 2, 3, 1]),
    (3, struct.pack("<4f", 1, 2, 3, 4), [1, 2, 3, 4]),
    (4, bytes([0x10, 0x20, 0xFF, 0x00]), [1.0, f32(32) / f32(255), f32(16) / f32(255), 0.0]),
    (5, bytes([1, 2, 3, 250]), [1, 2, 3, 250]),
    (6, struct.pack("<2h", -5, 7), [-5, 7, 0, 1]),
    (7, struct.pack("<4h", -5, 7, 32767, -32768), [-5, 7, 32767, -32768]),
    (8, bytes([0, 255, 51, 102]), [0, 1, 0.2, 0.4]),
    (9, struct.pack("<2h", 32767, -32768), [1, f32(-32768) / f32(32767), 0, 1]),
    (10, struct.pack("<4h", 32767, -32767, 0, 16384), [1, -1, 0, f32(16384) / f32(32767)]),
    (11, struct.pack("<2H", 65535, 0), [1, 0, 0, 1]),
    (12, struct.pack("<4H", 65535, 0, 13107, 1), [1, 0, 0.2, f32(1) / f32(65535)]),
    (13, struct.pack("<I", 1023 | 5 << 10 | 512 << 20 | 3 << 30), [1023, 5, 512, 1]),
    (14, struct.pack("<I", 511 | (1024 - 511) << 10 | 512 << 20), [1, -1, f32(-512) / f32(511), 1]),
    (15, np.array([1.5, -2.0], "<f2").tobytes(), [1.5, -2, 0, 1]),
    (16, np.array([0.25, 65504, -0.0, 1], "<f2").tobytes(), [0.25, 65504, 0, 1]),
])
def test_decode_every_decltype(decl_type, raw, expected):
    got = decode_element(decl_type, raw)
    assert all(isinstance(c, np.float32) for c in got)
    assert floats(got) == [float(f32(e)) for e in expected]


def test_decode_keeps_nan_and_inf():
    got = decode_element(3, struct.pack("<4f", float("nan"), float("inf"), -float("inf"), 0))
    assert np.isnan(got[0]) and got[1] == np.inf and got[2] == -np.inf


def test_primitive_orders():
    assert [p for _, p, _ in primitives(5, 3)] == [(0, 1, 2), (2, 1, 3), (2, 3, 4)]
    assert [p for _, p, _ in primitives(6, 2)] == [(0, 1, 2), (0, 2, 3)]
    assert [pv for _, _, pv in primitives(6, 2)] == [1, 2]
    assert [p for _, p, _ in primitives(3, 2)] == [(0, 1), (1, 2)]
    assert [p for _, p, _ in primitives(2, 2)] == [(0, 1), (2, 3)]
    assert [p for _, p, _ in primitives(1, 2)] == [(0,), (1,)]


def draw(pk_kwargs, data, elements, stride, count, size=8):
    rt = surface(A8R8G8B8, size, size)
    state = snapshot(size, size, {22: 1})
    n = RefDevice().draw(packet(data, elements, stride, TRIANGLELIST, count, rt, state, **pk_kwargs))
    return rt, n


def test_two_streams_with_offsets():
    pos = struct.pack("<12f", 0, 0, 0, 1, 4, 0, 0, 1, 0, 4, 0, 1)
    colour = b"\xEE" * 8 + struct.pack("<3I", 0xFF112233, 0xFF112233, 0xFF112233)
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(1, 4, D3DCOLOR, 0, COLOR, 0))
    s1 = StreamBinding(np.frombuffer(colour, np.uint8), 4, 4)     # offset 4, element offset 4
    rt, n = draw(dict(extra_streams={1: s1}), pos, elements, 16, 1)
    assert n == 10 and pixels32(rt)[0, 0] == 0xFF112233


def test_stride_zero_repeats_the_vertex_colour():
    pos = struct.pack("<12f", 0, 0, 0, 1, 4, 0, 0, 1, 0, 4, 0, 1)
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(1, 0, D3DCOLOR, 0, COLOR, 0))
    s1 = StreamBinding(np.frombuffer(struct.pack("<I", 0xFF00AA00), np.uint8), 0, 0)
    rt, _ = draw(dict(extra_streams={1: s1}), pos, elements, 16, 1)
    assert set(pixels32(rt)[pixels32(rt) != 0].tolist()) == {0xFF00AA00}


def test_unbound_stream_reads_zero_and_missing_diffuse_is_white():
    pos = struct.pack("<12f", 0, 0, 0, 1, 4, 0, 0, 1, 0, 4, 0, 1)
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(3, 0, D3DCOLOR, 0, COLOR, 0))
    rt = surface(A8R8G8B8, 8, 8)
    RefDevice().clear([(0, 0, 8, 8)], 1, 0x12345678, 0, 0, (rt,), None)
    n = RefDevice().draw(packet(pos, elements, 16, TRIANGLELIST, 1, rt, snapshot(8, 8, {22: 1})))
    assert n == 10 and pixels32(rt)[0, 0] == 0x00000000 and pixels32(rt)[7, 7] == 0x12345678
    rt, n = draw({}, pos, elements[:1], 16, 1)
    assert n == 10 and pixels32(rt)[0, 0] == 0xFFFFFFFF


def test_out_of_buffer_vertex_reads_zero_bytes():
    # Vertex 3 lies past the end of the buffer: position (0, 0, 0, 0), colour 0.
    data = tl_vertices([(0, 0, 0, 1, 0xFFFFFFFF), (4, 0, 0, 1, 0xFFFFFFFF), (0, 4, 0, 1, 0xFFFFFFFF)])
    rt, n = draw(dict(indices=[0, 1, 2, 0, 1, 3]), data, TL_DECL, TL_STRIDE, 2)
    assert n == 10                        # the second triangle (0,0),(4,0),(0,0) has no area


def test_indexed_draw_with_base_vertex():
    data = tl_vertices([(9, 9, 0, 1, 0)] * 2 + [(0, 0, 0, 1, 0xFF0000FF), (4, 0, 0, 1, 0xFF0000FF),
                                                (0, 4, 0, 1, 0xFF0000FF)])
    rt, n = draw(dict(indices=[2, 0, 1], base_vertex_index=2), data, TL_DECL, TL_STRIDE, 1)
    assert n == 10 and pixels32(rt)[0, 0] == 0xFF0000FF
    rt, n = draw(dict(start_vertex=2), data, TL_DECL, TL_STRIDE, 1)
    assert n == 10


def test_instancing_offsets_each_instance():
    # Geometry: a 2x2 square at the origin; instance stream: per-instance x offset + colour.
    geom = tl_vertices([(0, 0, 0, 1, 0), (2, 0, 0, 1, 0), (2, 2, 0, 1, 0), (0, 2, 0, 1, 0)])
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0),
                VertexElement(1, 0, D3DCOLOR, 0, COLOR, 0))
    inst = struct.pack("<3I", 0xFFFF0000, 0xFF00FF00, 0xFF0000FF)
    s1 = StreamBinding(np.frombuffer(inst, np.uint8), 0, 4, (2 << 30) | 2)     # divisor 2
    rt, n = draw(dict(indices=[0, 1, 2, 0, 2, 3], instance_count=3, stream0_freq=(1 << 30) | 3,
                      extra_streams={1: s1}), geom, elements, 20, 2)
    # The geometry does not move (positions are per vertex); instances 0 and 1 take colour 0,
    # instance 2 takes colour 1, and each instance is drawn: 3 × 4 samples.
    assert n == 12 and pixels32(rt)[0, 0] == 0xFF00FF00
