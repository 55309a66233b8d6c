"""DXT1–5 decoding of hand-built blocks, and the encoder (spec §3)."""

import numpy as np
import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import (decode_dxt, encode_dxt, make_fourcc, pack_rect, pack_rgba,
                            unpack_rect, unpack_rgba)

DXT1, DXT2, DXT3, DXT4, DXT5 = (make_fourcc(f"DXT{n}") for n in range(1, 6))
RED, BLUE = 0xF800, 0x001F


def colour_block(c0, c1, indices):
    word = sum(int(ix) << (2 * i) for i, ix in enumerate(indices))
    return list(c0.to_bytes(2, "little") + c1.to_bytes(2, "little") + word.to_bytes(4, "little"))


def decode_block(fmt, block):
    return decode_dxt(fmt, np.array([block], dtype=np.uint8), 4, 4).reshape(16, 4).tolist()


def test_dxt1_four_colour_mode():
    got = decode_block(DXT1, colour_block(RED, BLUE, [i % 4 for i in range(16)]))
    palette = [[255, 0, 0, 255], [0, 0, 255, 255], [170, 0, 85, 255], [85, 0, 170, 255]]
    assert got == [palette[i % 4] for i in range(16)]


def test_dxt1_three_colour_mode_with_transparent_black():
    got = decode_block(DXT1, colour_block(BLUE, RED, [i % 4 for i in range(16)]))
    palette = [[0, 0, 255, 255], [255, 0, 0, 255], [128, 0, 128, 255], [0, 0, 0, 0]]
    assert got == [palette[i % 4] for i in range(16)]
    # equal endpoints are 3-colour mode too
    assert decode_block(DXT1, colour_block(RED, RED, [3] * 16)) == [[0, 0, 0, 0]] * 16


def test_dxt1_endpoint_expansion_and_texel_order():
    # g6 = 63 → 255, g6 = 32 → 130 (bit replication); thirds round to nearest
    indices = [0] * 16
    indices[1], indices[4], indices[15] = 2, 3, 1      # texel 1 = (x1, y0), 4 = (x0, y1)
    img = decode_dxt(DXT1, np.array([colour_block(0x07E0, 0x0400, indices)], np.uint8), 4, 4)
    assert img[0, 0].tolist() == [0, 255, 0, 255]
    assert img[0, 1].tolist() == [0, 213, 0, 255]      # (2·255 + 130 + 1) // 3
    assert img[1, 0].tolist() == [0, 172, 0, 255]      # (255 + 2·130 + 1) // 3
    assert img[3, 3].tolist() == [0, 130, 0, 255]
    r5 = decode_block(DXT1, colour_block(0x8410, 0x0000, [0] * 16))[0]
    assert r5 == [132, 130, 132, 255]                  # r5 = 16 → 132


def test_dxt3_alpha_and_forced_four_colour_mode():
    alpha = [15 - i for i in range(16)]
    alpha_bytes = list(sum(a << (4 * i) for i, a in enumerate(alpha)).to_bytes(8, "little"))
    block = alpha_bytes + colour_block(BLUE, RED, [3] * 16)
    for fmt in (DXT2, DXT3):
        got = decode_block(fmt, block)
        assert [p[3] for p in got] == [a * 17 for a in alpha]
        assert all(p[:3] == [170, 0, 85] for p in got)  # c0 ≤ c1 still interpolates


def alpha_block(a0, a1, indices):
    word = sum(int(ix) << (3 * i) for i, ix in enumerate(indices))
    return [a0, a1] + list(word.to_bytes(6, "little"))


def test_dxt5_eight_and_six_alpha_modes():
    colour = colour_block(RED, 0, [0] * 16)
    got = decode_block(DXT5, alpha_block(255, 0, [i % 8 for i in range(16)]) + colour)
    eight = [255, 0, 219, 182, 146, 109, 73, 36]
    assert [p[3] for p in got] == [eight[i % 8] for i in range(16)]
    got = decode_block(DXT4, alpha_block(0, 255, [i % 8 for i in range(16)]) + colour)
    six = [0, 255, 51, 102, 153, 204, 0, 255]
    assert [p[3] for p in got] == [six[i % 8] for i in range(16)]
    assert all(p[:3] == [255, 0, 0] for p in got)
    got = decode_block(DXT5, alpha_block(200, 100, [2, 7]) + colour)
    assert [p[3] for p in got[:2]] == [(6 * 200 + 100 + 3) // 7, (200 + 6 * 100 + 3) // 7]


def test_decode_crops_and_multiple_blocks():
    blocks = np.array([colour_block(RED, BLUE, [0] * 16) + colour_block(RED, BLUE, [1] * 16)], np.uint8)
    img = decode_dxt(DXT1, blocks, 6, 3)
    assert img.shape == (3, 6, 4)
    assert img[:, :4].reshape(-1, 4).tolist() == [[255, 0, 0, 255]] * 12
    assert img[:, 4:].reshape(-1, 4).tolist() == [[0, 0, 255, 255]] * 6


def two_colour_image(h, w, alpha=255):
    img = np.zeros((h, w, 4), dtype=np.uint8)
    img[..., 0] = 255
    img[..., 3] = alpha
    img[::2, 1::3, :3] = [0, 0, 255]
    return img


@pytest.mark.parametrize("fmt", [DXT1, DXT2, DXT3, DXT4, DXT5])
def test_encoder_is_exact_for_two_565_colours(fmt):
    img = two_colour_image(6, 5)
    blocks = encode_dxt(fmt, img)
    assert blocks.shape == (2, 2 * (8 if fmt == DXT1 else 16))
    assert np.array_equal(decode_dxt(fmt, blocks, 5, 6), img)


def test_encoder_uniform_block_and_dxt1_transparency():
    flat = np.broadcast_to(np.uint8([132, 130, 132, 255]), (4, 4, 4))
    assert np.array_equal(decode_dxt(DXT1, encode_dxt(DXT1, flat), 4, 4), flat)
    img = two_colour_image(4, 4)
    img[0, :, 3] = 0
    img[1, 0, 3] = 127
    out = decode_dxt(DXT1, encode_dxt(DXT1, img), 4, 4)
    transparent = img[..., 3] < 128
    assert (out[transparent] == 0).all()
    assert np.array_equal(out[~transparent], img[~transparent])
    clear = np.zeros((4, 4, 4), np.uint8)
    assert (decode_dxt(DXT1, encode_dxt(DXT1, clear), 4, 4) == 0).all()


def test_encoder_alpha():
    img = two_colour_image(4, 8)
    img[..., 3] = (np.arange(32).reshape(4, 8) % 16) * 17
    assert np.array_equal(decode_dxt(DXT3, encode_dxt(DXT3, img), 8, 4), img)
    levels = np.uint8([255, 0, 219, 182, 146, 109, 73, 36])
    y, x = np.mgrid[0:4, 0:8]
    img[..., 3] = levels[(4 * y + x % 4) % 8]          # every block holds all 8 levels
    assert np.array_equal(decode_dxt(DXT5, encode_dxt(DXT5, img), 8, 4), img)
    img[..., 3] = 77
    assert np.array_equal(decode_dxt(DXT5, encode_dxt(DXT5, img), 8, 4), img)


def test_dxt_through_pack_and_unpack():
    img = two_colour_image(8, 8)
    mem = pack_rgba(DXT5, img.astype(np.float32) / np.float32(255))
    assert mem.shape == (2, 32)
    assert np.array_equal(unpack_rgba(DXT5, mem, 8, 8) * np.float32(255), img.astype(np.float32))
    surface = np.zeros((2, 32), np.uint8)
    pack_rect(DXT5, surface, 4, 4, np.ones((4, 4, 4), np.float32))
    assert (surface[0] == 0).all() and (surface[1, :16] == 0).all()
    assert (unpack_rect(DXT5, surface, 4, 4, 8, 8) == 1).all()
    with pytest.raises(InvalidCallError):
        pack_rect(DXT1, surface, 2, 0, np.ones((4, 4, 4), np.float32))
    with pytest.raises(InvalidCallError):
        decode_dxt(DXT1, np.zeros((1, 8), np.uint8), 8, 4)
    with pytest.raises(InvalidCallError):
        encode_dxt(21, img)


@pytest.mark.parametrize("fmt,size", [(DXT1, 1), (DXT1, 2), (DXT5, 1), (DXT3, 2)])
def test_small_mip_levels_use_one_block(fmt, size):
    img = np.broadcast_to(np.uint8([255, 0, 0, 255]), (size, size, 4))
    blocks = encode_dxt(fmt, img)
    assert blocks.shape == (1, 8 if fmt == DXT1 else 16)
    assert np.array_equal(decode_dxt(fmt, blocks, size, size), img)
