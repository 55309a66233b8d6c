"""The texturing samples (tut05_textures, mipmapping) on both devices: REF == HAL, and pixels
equal to what D3D9's rules give, computed here in float64 by casting each pixel's ray into the
scene: the texel a point-sampled pixel reads, modulated by the interpolated vertex colour, and
the mip level the derivatives of a 2×2 quad select (pipeline contract §10, §12)."""

import math

import numpy as np
import pytest
from PIL import Image

from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample
from cylinder_rays import camera_ray, cylinder_hit

TUT05_SIZE = 96            # not the texture's 128: camera-projected texel edges fall between pixels


# --- tut05_textures -----------------------------------------------------------------------------

def render_tut05(module, device, folder, tci):
    from pyd3d9 import D3DDEVTYPE_HAL, D3DDEVTYPE_REF
    module.g_UseTCI = tci
    devtype = D3DDEVTYPE_HAL if device == "HAL" else D3DDEVTYPE_REF
    assert module.InitD3D(None, devtype, TUT05_SIZE, TUT05_SIZE) == 0
    try:
        assert module.InitGeometry(module.write_texture_file(str(folder))) == 0
        module.Render(0)                   # timeGetTime() 0: the world matrix is the identity
        path = module.save_front_buffer(module.g_pd3dDevice, str(folder / f"{device}{tci}.png"),
                                        TUT05_SIZE, TUT05_SIZE)
    finally:
        module.Cleanup()
    return np.asarray(Image.open(path).convert("RGBA"))


@pytest.fixture(scope="module")
def tut05(tmp_path_factory):
    module = load_sample(DEFAULT_SAMPLES / "tut05_textures.py")
    folder = tmp_path_factory.mktemp("tut05")
    return module, {(device, tci): render_tut05(module, device, folder, tci)
                    for device in ("HAL", "REF") for tci in (False, True)}


def expected_tut05(module, px, py, tci):
    """The colour of pixel (px, py) by D3D9's rules, or None where a texel boundary or the
    cylinder's outline is too near for one texel to be certain: the point-sampled texel at
    (tu, tv) (TCI: the camera-projected (px / W, py / H)) times the interpolated diffuse."""
    hit = cylinder_hit(module.SEGMENTS, TUT05_SIZE, px, py)
    if hit is None:
        return None
    i, s, y = hit
    if tci:
        u, v = px / TUT05_SIZE, py / TUT05_SIZE
    else:
        u, v = (i + s) / (module.SEGMENTS - 1), (1.0 - y) / 2.0
    size = module.TEXTURE_SIZE
    fu, fv = (u * size) % 1.0, (v * size) % 1.0
    if not (0.1 < fu < 0.9 and 0.1 < fv < 0.9) or not 0.02 < s < 0.98:
        return None
    texel = module.banana_picture()[int(v * size) % size, int(u * size) % size] / 255.0
    top = (module.TOP_COLOR & 0xFF) / 255.0
    diffuse = 1.0 + (top - 1.0) * (y + 1.0) / 2.0
    return texel * diffuse * 255.0


@pytest.mark.parametrize("tci", [False, True])
def test_tut05_ref_equals_hal(tut05, tci):
    _, images = tut05
    ref, hal = images[("REF", tci)], images[("HAL", tci)]
    assert ref.shape == (TUT05_SIZE, TUT05_SIZE, 4)
    assert np.array_equal(ref, hal)
    assert tuple(hal[0, 0]) == (0, 0, 255, 255)                  # the blue clear colour around it
    assert np.count_nonzero(np.any(hal[..., :3] != (0, 0, 255), axis=-1)) > TUT05_SIZE ** 2 // 8


@pytest.mark.parametrize("device", ["HAL", "REF"])
@pytest.mark.parametrize("tci", [False, True])
def test_tut05_pixels_are_modulated_texels(tut05, device, tci):
    module, images = tut05
    image = images[(device, tci)]
    checked = 0
    for py in range(4, TUT05_SIZE - 4, 3):
        for px in range(4, TUT05_SIZE - 4, 3):
            expected = expected_tut05(module, px, py, tci)
            if expected is None:
                continue
            got = image[py, px, :3].astype(np.float64)
            assert np.all(np.abs(got - expected) <= 1.0), (px, py, got, expected)
            checked += 1
    assert checked > 60


def test_tut05_writes_its_texture_and_frames(tmp_path):
    module = load_sample(DEFAULT_SAMPLES / "tut05_textures.py")
    paths = module.main(["--out", str(tmp_path), "--size", "48x48", "--frames", "2"])
    assert len(paths) == 2
    frames = [np.asarray(Image.open(p)) for p in paths]
    assert not np.array_equal(frames[0], frames[1])
    written = np.asarray(Image.open(tmp_path / module.TEXTURE_FILE).convert("RGB"))
    assert np.array_equal(written, module.banana_picture())


# --- mipmapping ---------------------------------------------------------------------------------

PANEL_W, PANEL_H = 96, 64


@pytest.fixture(scope="module")
def mip(tmp_path_factory):
    module = load_sample(DEFAULT_SAMPLES / "mipmapping.py")
    images, reports = {}, {}
    for device in ("HAL", "REF"):
        folder = tmp_path_factory.mktemp("mip" + device)
        path, = module.main(["--out", str(folder), "--device", device, "--size", f"{PANEL_W}x{PANEL_H}"])
        images[device] = np.asarray(Image.open(path).convert("RGB"))
    return module, images


def floor_uv(module, px, py):
    """(u, v) of the floor at panel pixel (px, py), float64, or None above the horizon."""
    ray = camera_ray((0.0, 0.0, 0.0), module.LOOK_AT, module.FOV, PANEL_W, PANEL_H, px, py)
    if ray[1] >= 0:
        return None
    hit = ray * (module.FLOOR_Y / ray[1])
    return np.array([hit[0], hit[2]]) / module.TILE


def expected_level(module, px, py):
    """The level MIPFILTER POINT selects at (px, py) from the coarse derivatives of its quad
    (contract §10, §12): rho = the longer of the two texel-space derivative vectors, level =
    log2(rho) rounded to nearest, clamped to the chain; None near a rounding boundary."""
    qx, qy = px & ~1, py & ~1
    base, right, below = (floor_uv(module, x, y) for x, y in ((qx, qy), (qx + 1, qy), (qx, qy + 1)))
    if base is None or right is None or below is None:
        return None
    size = module.TEXTURE_SIZE
    rho = max(np.linalg.norm((right - base) * size), np.linalg.norm((below - base) * size))
    lod = math.log2(rho)
    if abs(lod - math.floor(lod) - 0.5) < 0.03:
        return None
    return min(max(round(lod), 0), int(math.log2(size)))


def test_mipmapping_ref_equals_hal_and_captions(mip):
    module, images = mip
    assert np.array_equal(images["REF"], images["HAL"])
    panels = images["HAL"][:2 * PANEL_H]
    assert images["HAL"].shape[0] > 2 * PANEL_H                   # the caption strip below
    for column in range(4):                                       # every panel shows floor and sky
        panel = panels[:PANEL_H, column * PANEL_W:(column + 1) * PANEL_W]
        assert len(np.unique(panel.reshape(-1, 3), axis=0)) > 4


@pytest.mark.parametrize("device", ["HAL", "REF"])
def test_mipmapping_levels_follow_the_derivatives(mip, device):
    module, images = mip
    levels = images[device][PANEL_H:2 * PANEL_H, :PANEL_W]      # bottom row, point panel
    checked, seen = 0, set()
    for py in range(PANEL_H // 2, PANEL_H):
        for px in range(0, PANEL_W, 7):
            level = expected_level(module, px, py)
            if level is None:
                continue
            assert tuple(int(c) for c in levels[py, px]) == module.LEVEL_COLOURS[level], (px, py, level)
            checked += 1
            seen.add(level)
    assert checked > 50 and len(seen) >= 3


def test_mipmapping_prints_the_chain_memory(mip, capsys, tmp_path):
    module, _ = mip
    module.main(["--out", str(tmp_path), "--size", "64x48"])
    out = capsys.readouterr().out
    total = sum((256 >> n) ** 2 * 4 for n in range(9))
    assert f"mip chain: 9 levels, {total} bytes = {total / 262144:.4f} x the base level's 262144 bytes" in out
    assert total / 262144 == pytest.approx(4 / 3, abs=1e-4)
