"""Surface ↔ Pillow image and PNG files."""

import numpy as np
from PIL import Image

from pyd3d9.formats import image_to_rgba, pack_rgba, save_png, surface_to_image


def test_surface_to_image_modes_and_pixels():
    rgba = np.float32([[[1, 0.5, 0.25, 0.5], [0, 0, 1, 1]]])
    mem = pack_rgba(21, rgba)
    img = surface_to_image(21, mem, 2, 1)
    assert img.mode == "RGBA" and img.size == (2, 1)
    assert np.asarray(img).reshape(-1, 4).tolist() == [[255, 128, 64, 128], [0, 0, 255, 255]]
    rgb = surface_to_image(22, pack_rgba(22, rgba), 2, 1)
    assert rgb.mode == "RGB" and np.asarray(rgb).reshape(-1, 3).tolist() == [[255, 128, 64], [0, 0, 255]]
    f = surface_to_image(114, pack_rgba(114, np.float32([[[2.0, 0, 0, 0], [-1, 0, 0, 0]]])), 2, 1)
    assert np.asarray(f).reshape(-1, 3).tolist() == [[255, 255, 255], [0, 255, 255]]     # clamped, G=B=1


def test_save_png_round_trip(tmp_path):
    rgba = np.random.default_rng(5).integers(0, 256, (5, 7, 4)).astype(np.float32) / np.float32(255)
    mem = pack_rgba(21, rgba)
    path = tmp_path / "out.png"
    save_png(path, 21, mem, 7, 5)
    with Image.open(path) as img:
        assert img.format == "PNG"
        back = image_to_rgba(img)
    assert np.array_equal(back, rgba)
    assert np.array_equal(pack_rgba(21, back), mem)


def test_image_to_rgba_modes():
    rgb = Image.new("RGB", (2, 1), (255, 0, 51))
    assert image_to_rgba(rgb)[0, 0].tolist() == np.float32([1, 0, 0.2, 1]).tolist()
    grey16 = Image.fromarray(np.uint16([[0, 65535, 32768]]))
    out = image_to_rgba(grey16)
    assert out.shape == (1, 3, 4)
    assert out[0, :, 0].tolist() == np.float32([0, 1, 32768 / 65535]).tolist()
    assert (out[..., 3] == 1).all()
    fimg = Image.fromarray(np.float32([[0.25, 3.0]]), "F")
    assert image_to_rgba(fimg)[0, :, 1].tolist() == [0.25, 3.0]
