"""Audit of REF's vertex decoding and instancing against hand-decoded words (spec §4;
pipeline contract §1)."""

import struct

import numpy as np

from packets_ref import (A8R8G8B8, COLOR, FLOAT4, POSITIONT, TRIANGLELIST, packet, pixels32,
                         snapshot, surface)
from pyd3d9.backend import StreamBinding, VertexElement
from pyd3d9.ref.device import RefDevice
from pyd3d9.ref.input_assembler import decode_element

f32 = np.float32
D3DCOLOR, UBYTE4, SHORT2, UBYTE4N, SHORT2N, SHORT4N, USHORT2N = 4, 5, 6, 8, 9, 10, 11
UDEC3, DEC3N, FLOAT16_2, FLOAT16_4 = 13, 14, 15, 16

# One 32-bit word, fields from bit 0: x = 0x1FF (511), y = 0x3FF, z = 0x200, top bits 0b11.
# 0x1FF | 0x3FF << 10 | 0x200 << 20 | 3 << 30 = 0x000001FF + 0x000FFC00 + 0x20000000
# + 0xC0000000 = 0xE00FFDFF.
WORD = 0xE00FFDFF


def bits(t):
    """float32 values as their bit patterns (so that −0 and NaN compare exactly)."""
    return [int(f32(x).view(np.uint32)) for x in t]


def test_udec3_fields():
    # Unsigned: (511, 1023, 512, 1); the top two bits are ignored.
    assert bits(decode_element(UDEC3, struct.pack("<I", WORD))) == bits((511, 1023, 512, 1))


def test_dec3n_fields():
    # Signed 10-bit: 0x1FF = +511 → 511/511 = 1; 0x3FF = −1 → −1/511; 0x200 = −512 →
    # −512/511 (below −1, not clamped); w = 1. Each a float32 division.
    expected = (f32(1.0), f32(-1.0) / f32(511.0), f32(-512.0) / f32(511.0), f32(1.0))
    assert bits(decode_element(DEC3N, struct.pack("<I", WORD))) == bits(expected)
    # −1/511 = −0.0019569471… and −512/511 = −1.0019569…: check the magnitudes by hand too.
    got = decode_element(DEC3N, struct.pack("<I", WORD))
    assert abs(float(got[1]) + 0.0019569471) < 1e-9 and abs(float(got[2]) + 1.0019569471) < 1e-7


def test_d3dcolor_byte_order():
    # Bytes [B, G, R, A] = [0x10, 0x20, 0x30, 0x40] → (R, G, B, A) = (0x30, 0x20, 0x10, 0x40)/255.
    got = decode_element(D3DCOLOR, bytes([0x10, 0x20, 0x30, 0x40]))
    assert bits(got) == bits([f32(v) / f32(255) for v in (0x30, 0x20, 0x10, 0x40)])
    # UBYTE4N has no swizzle: bytes in order.
    got = decode_element(UBYTE4N, bytes([0x10, 0x20, 0x30, 0x40]))
    assert bits(got) == bits([f32(v) / f32(255) for v in (0x10, 0x20, 0x30, 0x40)])
    # UBYTE4 is not normalised.
    assert bits(decode_element(UBYTE4, bytes([0x10, 0x20, 0x30, 0x40]))) == bits((16, 32, 48, 64))


def test_short2n_gives_x_y_0_1():
    # (16384, −32768): 16384/32767 and −32768/32767 (below −1), then z = 0, w = 1.
    got = decode_element(SHORT2N, struct.pack("<2h", 16384, -32768))
    assert bits(got) == bits((f32(16384) / f32(32767), f32(-32768) / f32(32767), 0.0, 1.0))
    # SHORT2 likewise pads (0, 1); USHORT2N too.
    assert bits(decode_element(SHORT2, struct.pack("<2h", -3, 4))) == bits((-3, 4, 0, 1))
    got = decode_element(USHORT2N, struct.pack("<2H", 65535, 13107))
    assert bits(got) == bits((1.0, 0.2, 0.0, 1.0))          # 13107/65535 = 1/5 exactly → 0.2f
    # SHORT4N: all four components, no padding.
    got = decode_element(SHORT4N, struct.pack("<4h", -32767, 0, 32767, 1))
    assert bits(got) == bits((-1.0, 0.0, 1.0, f32(1) / f32(32767)))


def test_float16_halves():
    # 0x3C00 = 1.0, 0xC000 = −2.0, 0x0001 = 2^−24 (smallest subnormal), 0x7C00 = +inf.
    got = decode_element(FLOAT16_4, struct.pack("<4H", 0x3C00, 0xC000, 0x0001, 0x7C00))
    assert bits(got) == bits((1.0, -2.0, 2.0 ** -24, float("inf")))
    # FLOAT16_2 pads (0, 1); 0x3555 = 1 + 341/1024 · 2^−2 = 0.333251953125.
    got = decode_element(FLOAT16_2, struct.pack("<2H", 0x3555, 0x8000))
    assert bits(got) == bits((0.333251953125, -0.0, 0.0, 1.0))


def test_float16_colour_end_to_end():
    # COLOR0 as FLOAT16_4 (1, 0.5, 0.25, 1): bytes R 255, G 0.5·255 + 0.5 = 128,
    # B 0.25·255 + 0.5 = 64.25 → 64, A 255. One clockwise triangle over pixel (0, 0).
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0),
                VertexElement(0, 16, FLOAT16_4, 0, COLOR, 0))
    colour = struct.pack("<4H", 0x3C00, 0x3800, 0x3400, 0x3C00)
    data = b"".join(struct.pack("<4f", x, y, 0.5, 1.0) + colour for x, y in ((0, 0), (4, 0), (0, 4)))
    rt = surface(A8R8G8B8, 4, 4)
    RefDevice().draw(packet(data, elements, 24, TRIANGLELIST, 1, rt, snapshot(4, 4, {7: 0})))
    assert int(pixels32(rt)[0, 0]) == 0xFFFF8040


def test_instance_divisor_selects_instance_over_divisor():
    # Indexed quad drawn 3 times (stream 0 INDEXEDDATA | 3); stream 1 INSTANCEDATA | 2 holds
    # colours c0 = 0xFF100000, c1 = 0xFF200000. Instances 0, 1 read 0 // 2 = 1 // 2 = 0 (c0),
    # instance 2 reads 2 // 2 = 1 (c1). Blending ONE / ONE over black: red =
    # 0x10 + 0x10 + 0x20 = 0x40; alpha saturates at 255. Each instance covers the 2×2 quad.
    geom = b"".join(struct.pack("<4f", x, y, 0.5, 1.0) for x, y in ((0, 0), (2, 0), (2, 2), (0, 2)))
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0),
                VertexElement(1, 0, D3DCOLOR, 0, COLOR, 0))
    inst = np.frombuffer(struct.pack("<2I", 0xFF100000, 0xFF200000), np.uint8)
    rt = surface(A8R8G8B8, 4, 4)
    state = snapshot(4, 4, {7: 0, 27: 1, 19: 2, 20: 2})
    n = RefDevice().draw(packet(geom, elements, 16, TRIANGLELIST, 2, rt, state,
                                indices=[0, 1, 2, 0, 2, 3], instance_count=3,
                                stream0_freq=(1 << 30) | 3,
                                extra_streams={1: StreamBinding(inst, 0, 4, (2 << 30) | 2)}))
    assert n == 12 and int(pixels32(rt)[1, 1]) == 0xFF400000 and int(pixels32(rt)[2, 2]) == 0


def test_instance_stream_offset():
    # Stream 1 offset 4, stride 4: instance element e starts at byte 4 + 4e, so instance 0
    # reads the second colour, 0xFF200000.
    geom = b"".join(struct.pack("<4f", x, y, 0.5, 1.0) for x, y in ((0, 0), (2, 0), (2, 2), (0, 2)))
    elements = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0),
                VertexElement(1, 0, D3DCOLOR, 0, COLOR, 0))
    inst = np.frombuffer(struct.pack("<2I", 0xFF100000, 0xFF200000), np.uint8)
    rt = surface(A8R8G8B8, 4, 4)
    RefDevice().draw(packet(geom, elements, 16, TRIANGLELIST, 2, rt, snapshot(4, 4, {7: 0}),
                            indices=[0, 1, 2, 0, 2, 3], instance_count=1,
                            stream0_freq=(1 << 30) | 1,
                            extra_streams={1: StreamBinding(inst, 4, 4, (2 << 30) | 1)}))
    assert int(pixels32(rt)[0, 0]) == 0xFF200000
