"""samples/effect_phong.py: the course's Lambert + Phong effect on a sphere (REF runs it).

Pixels are checked against the course's formula (5.10) computed here in float64 with the
sphere's analytic normal where the pixel's ray meets it: c = l * (s * max(0, V.R)^n +
m * (max(0, -L.N) + a)) per channel, saturated.  The tessellated sphere's interpolated
normals differ from the analytic ones by up to half a facet (0.13 rad across a segment),
which moves the diffuse term by up to ~0.09: 24 steps of 1/255 bound it where the highlight
(power 24, far more sensitive to the normal) adds less than a step; the brightest pixel must
be within two pixels of the analytic highlight; the background is exact."""

import math

import numpy as np

from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample

SIZE = 24


def expected(sample, px, py):
    eye = np.array(sample.EYE)
    t = math.tan(math.pi / 8)
    ray = np.array([(2.0 * (px + 0.5) / SIZE - 1.0) * t, (1.0 - 2.0 * (py + 0.5) / SIZE) * t, 1.0])
    ray /= np.linalg.norm(ray)
    b = np.dot(ray, eye)
    disc = b * b - (np.dot(eye, eye) - 1.0)
    if disc < 0:
        return None
    n = eye + ray * (-b - math.sqrt(disc))          # the unit sphere: the point is the normal
    L = np.array(sample.LIGHT_DIRECTION) / np.linalg.norm(sample.LIGHT_DIRECTION)
    V = np.array([0.0, 0.0, -1.0])
    R = L - 2 * np.dot(n, L) * n
    diffuse = max(0.0, np.dot(-L, n))
    spec = sample.SPECULAR_LEVEL * max(0.0, np.dot(V, R)) ** sample.SPECULAR_POWER
    light, amb, mat = (np.array(v[:3]) for v in (sample.LIGHT_COLOUR, sample.AMBIENT,
                                                 sample.MATERIAL))
    c = np.clip((amb + diffuse * light) * mat + spec * light, 0, 1)
    return np.floor(c * 255 + 0.5), spec


def test_effect_phong_pixels(tmp_path):
    sample = load_sample(DEFAULT_SAMPLES / "effect_phong.py")
    (path,) = sample.main(["--out", str(tmp_path), "--device", "REF", "--size", f"{SIZE}x{SIZE}"])
    from PIL import Image
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    assert (img[0, 0] == [0, 0, 40]).all() and (img[SIZE - 1, SIZE - 1] == [0, 0, 40]).all()
    checked, best, best_spec = 0, None, -1.0
    for py in range(SIZE):
        for px in range(SIZE):
            if any(expected(sample, x, y) is None for x, y in
                   ((px, py), (px + 1, py), (px - 1, py), (px, py + 1), (px, py - 1))):
                continue                          # off the sphere or on its silhouette
            want, spec = expected(sample, px, py)
            if spec > best_spec:
                best, best_spec = (px, py), spec
            if spec * 255 < 1:
                assert np.abs(img[py, px] - want).max() <= 24, (px, py, img[py, px], want)
                checked += 1
    assert checked > 100
    ys, xs = np.unravel_index(np.argmax(img[:, :, 1]), img.shape[:2])
    assert abs(xs - best[0]) <= 2 and abs(ys - best[1]) <= 2, ((xs, ys), best)
