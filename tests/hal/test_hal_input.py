"""HAL input assembly: every D3DDECLTYPE, streams, offsets, stride 0, indices, instancing."""

import struct

import numpy as np
import pytest
from packets_hal import argb, draw, packet, pixels32, state, surface, vertex_bytes

from pyd3d9.backend import StreamBinding, VertexElement
from pyd3d9.hal.input_assembler import decode_element, primitive_vertices

F32 = np.float32


def dec(t, data: bytes):
    return decode_element(np.frombuffer(data, np.uint8)[None, :], t)[0]


@pytest.mark.parametrize("t, data, expect", [
    (0, struct.pack("<f", 2.5), (2.5, 0, 0, 1)),
    (1, struct.pack("<2f", 1, 2), (1, 2, 0, 1)),
    (2, struct.pack("<3f", 1, 2, 3), (1, 2, 3, 1)),
    (3, struct.pack("<4f", 1, 2, 3, 4), (1, 2, 3, 4)),
    (4, bytes([0, 255, 51, 102]), (F32(51) / F32(255), 1, 0, F32(102) / F32(255))),
    (5, bytes([1, 2, 3, 250]), (1, 2, 3, 250)),
    (6, struct.pack("<2h", -3, 7), (-3, 7, 0, 1)),
    (7, struct.pack("<4h", -3, 7, 9, -1), (-3, 7, 9, -1)),
    (8, bytes([0, 255, 51, 102]), (0, 1, F32(51) / F32(255), F32(102) / F32(255))),
    (9, struct.pack("<2h", -32768, 32767), (F32(-32768) / F32(32767), 1, 0, 1)),
    (10, struct.pack("<4h", 0, 16384, -1, 32767), (0, F32(16384) / F32(32767), F32(-1) / F32(32767), 1)),
    (11, struct.pack("<2H", 65535, 1), (1, F32(1) / F32(65535), 0, 1)),
    (12, struct.pack("<4H", 0, 65535, 32768, 1), (0, 1, F32(32768) / F32(65535), F32(1) / F32(65535))),
    (13, struct.pack("<I", 1 | 2 << 10 | 1023 << 20), (1, 2, 1023, 1)),
    (14, struct.pack("<I", 511 | 512 << 10 | 1023 << 20), (1, F32(-512) / F32(511), F32(-1) / F32(511), 1)),
    (15, np.array([1.5, -2], np.float16).tobytes(), (1.5, -2, 0, 1)),
    (16, np.array([1.5, -2, 0.25, 65504], np.float16).tobytes(), (1.5, -2, 0.25, 65504)),
])
def test_decltypes(t, data, expect):
    assert dec(t, data).tolist() == [float(F32(e)) for e in expect]


def test_primitive_assembly_orders():
    tri, prov = primitive_vertices(5, 3)
    assert tri.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4]] and tri[np.arange(3), prov].tolist() == [0, 1, 2]
    tri, prov = primitive_vertices(6, 2)
    assert tri.tolist() == [[0, 1, 2], [0, 2, 3]] and tri[np.arange(2), prov].tolist() == [1, 2]


def _two_stream_packet(rt, colour_stride, colours, **kw):
    pos, _ = vertex_bytes([(0, 0, 0.5, 1), (8, 0, 0.5, 1), (0, 8, 0.5, 1)], "ffff")
    pos = np.concatenate([np.zeros(8, np.uint8), pos])          # stream offset 8
    col = np.frombuffer(struct.pack(f"<{len(colours)}I", *colours), np.uint8).copy()
    els = (VertexElement(0, 0, 3, 0, 9, 0), VertexElement(1, 0, 4, 0, 10, 0))
    streams = (StreamBinding(pos, 8, 16), StreamBinding(col, 0, colour_stride)) + (None,) * 14
    return packet(4, 1, state(8, 8, {7: 0, 9: 1}), rt, elements=els, streams=streams, **kw)


def test_two_streams_offset_and_stride_zero():
    rt = surface(21, 8, 8)
    draw(_two_stream_packet(rt, 0, [argb(255, 1, 2, 3)]))
    p = pixels32(rt)
    assert p[1, 1] == argb(255, 1, 2, 3) and (p[p != 0] == argb(255, 1, 2, 3)).all()


def test_declared_element_on_unbound_stream_reads_zero():
    pos, stride = vertex_bytes([(0, 0, 0.5, 1), (8, 0, 0.5, 1), (0, 8, 0.5, 1)], "ffff")
    els = (VertexElement(0, 0, 3, 0, 9, 0), VertexElement(1, 0, 4, 0, 10, 0))
    rt = surface(21, 8, 8)
    streams = (StreamBinding(pos, 0, stride),) + (None,) * 15
    draw(packet(4, 1, state(8, 8, {7: 0}), rt, elements=els, streams=streams))
    assert pixels32(rt)[1, 1] == 0 and draw(packet(4, 1, state(8, 8, {7: 0}), rt, elements=els,
                                                   streams=streams)) == 36


def test_missing_diffuse_is_white_and_out_of_buffer_reads_zero():
    pos, stride = vertex_bytes([(0, 0, 0.5, 1), (8, 0, 0.5, 1), (0, 8, 0.5, 1)], "ffff")
    els = (VertexElement(0, 0, 3, 0, 9, 0),)
    rt = surface(21, 8, 8)
    draw(packet(4, 1, state(8, 8, {7: 0}), rt, elements=els, data=pos, stride=stride))
    assert pixels32(rt)[1, 1] == 0xFFFFFFFF
    rt = surface(21, 8, 8)                      # vertex 3..5 lie past the end: all zero → nothing
    assert draw(packet(4, 1, state(8, 8, {7: 0}), rt, elements=els, data=pos, stride=stride,
                       start_vertex=3)) == 0


def test_indexed_with_base_vertex():
    verts = [(99, 99, 0, 1, 0)] * 2 + [(0, 0, 0.5, 1, argb(255, 9, 9, 9)), (8, 0, 0.5, 1, 0xFFFFFFFF),
                                       (0, 8, 0.5, 1, 0xFFFFFFFF)]
    rt = surface(21, 8, 8)
    s = state(8, 8, {7: 0, 9: 1})
    draw(packet(4, 1, s, rt, verts=verts, indices=[0, 1, 2], base_vertex=2))
    assert pixels32(rt)[1, 1] == argb(255, 9, 9, 9)


def test_instancing():
    pos, _ = vertex_bytes([(0, 0, 0.5, 1), (2, 0, 0.5, 1), (0, 2, 0.5, 1)], "ffff")
    off, _ = vertex_bytes([(0, 0, 0, 0, argb(255, 10, 0, 0)), (4, 4, 0, 0, argb(255, 20, 0, 0)),
                           (6, 0, 0, 0, argb(255, 30, 0, 0))], "ffffc")
    els = (VertexElement(0, 0, 3, 0, 9, 0), VertexElement(1, 16, 4, 0, 10, 0))
    streams = (StreamBinding(pos, 0, 16, (1 << 30) | 3), StreamBinding(off, 0, 20, (2 << 30) | 2)) + (None,) * 14
    rt = surface(21, 8, 8)
    n = draw(packet(4, 1, state(8, 8, {7: 0}), rt, elements=els, streams=streams,
                    indices=[0, 1, 2], instance_count=3))
    # three instances of the same triangle at the same place: colour of instance 2 // 2 = 1 wins
    assert n == 9 and pixels32(rt)[0, 0] == argb(255, 20, 0, 0)


def test_transformed_world_view_projection():
    world = np.eye(4, dtype=np.float32)
    world[3, 0] = 0.5                                  # translate x by 0.5 (= 2 pixels of 8)
    verts = [(-1, 1, 0.5, 0xFFFFFFFF), (0, 1, 0.5, 0xFFFFFFFF), (-1, 0, 0.5, 0xFFFFFFFF)]
    from packets_hal import XYZ
    rt = surface(21, 8, 8)
    draw(packet(4, 1, state(8, 8, {7: 0}, world=world), rt, verts=verts, layout="fffc", elements=XYZ))
    p = pixels32(rt) != 0
    assert p[0, 2] and not p[0, 1] and p[0, 5] and not p[0, 6]
