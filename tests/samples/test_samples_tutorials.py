"""The tutorial ports on both devices at the tutorials' 300x300: known pixels, and REF == HAL."""

import numpy as np
import pytest
from PIL import Image

from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample

BLUE, BLACK = (0, 0, 255, 255), (0, 0, 0, 255)


def run(name, device, tmp_path, *extra):
    module = load_sample(DEFAULT_SAMPLES / f"{name}.py")
    paths = module.main(["--out", str(tmp_path), "--device", device, *extra])
    return [np.asarray(Image.open(p).convert("RGBA")) for p in paths]


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """Every tutorial on HAL and REF, rendered once for the module."""
    out = {}
    for device in ("HAL", "REF"):
        folder = tmp_path_factory.mktemp(device)
        for name in ("tut01_createdevice", "tut02_vertices", "tut03_matrices"):
            out[name, device] = run(name, device, folder)
    return out


@pytest.mark.parametrize("device", ["HAL", "REF"])
def test_tut01_is_all_blue(rendered, device):
    (image,) = rendered["tut01_createdevice", device]
    assert image.shape == (300, 300, 4)
    assert (image == BLUE).all()


@pytest.mark.parametrize("device", ["HAL", "REF"])
def test_tut02_triangle(rendered, device):
    (image,) = rendered["tut02_vertices", device]
    assert tuple(image[0, 0]) == BLUE and tuple(image[299, 299]) == BLUE
    r, g, b, _ = (int(c) for c in image[55, 150])          # just below the red top vertex
    assert r > 230 and g < 25 and b < 25
    # The bottom edge y = 250 is not a top edge: its row stays blue, the row above is drawn.
    assert tuple(image[250, 150]) == BLUE and tuple(image[249, 150]) != BLUE
    r, g, b, _ = (int(c) for c in image[245, 245])          # near the green vertex (250, 250)
    assert g > 200 and r < 40


@pytest.mark.parametrize("device", ["HAL", "REF"])
def test_tut03_rotating_triangle(rendered, device):
    frames = rendered["tut03_matrices", device]
    assert len(frames) == 4
    for image in frames:
        assert tuple(image[0, 0]) == BLACK
        assert tuple(image[150, 150]) != BLACK                  # the origin projects to the centre
    assert not np.array_equal(frames[0], frames[1])             # it turns


@pytest.mark.parametrize("name", ["tut01_createdevice", "tut02_vertices", "tut03_matrices"])
def test_ref_equals_hal(rendered, name):
    for ref, hal in zip(rendered[name, "REF"], rendered[name, "HAL"]):
        assert np.array_equal(ref, hal)
