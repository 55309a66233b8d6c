"""Float64 ray casting for the sample tests: camera rays, and tutorial 5's cylinder strip."""

import math

import numpy as np


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def camera_ray(eye, at, fovy, width, height, px, py):
    """The world-space direction through the centre of pixel (px, py) (centres at integer
    coordinates) of a D3DXMatrixLookAtLH / PerspectiveFovLH camera."""
    forward = unit(np.subtract(at, eye))
    right = unit(np.cross((0.0, 1.0, 0.0), forward))
    up = np.cross(forward, right)
    t = math.tan(fovy / 2)
    ndc_x, ndc_y = 2.0 * px / width - 1.0, 1.0 - 2.0 * py / height
    return forward + right * ndc_x * t * width / height + up * ndc_y * t


def cylinder_hit(segments, size, px, py):
    """The nearest point where pixel (px, py)'s ray (tutorial 5's camera: eye (0, 3, -5) at
    the origin, fov π/4, a `size`² target) meets one of the flat strip quads of the unit
    cylinder of `segments` ring vertices (y in [-1, 1]), as (segment i, s across it in
    [0, 1], y), or None; float64."""
    eye = np.array([0.0, 3.0, -5.0])
    ray = camera_ray(eye, (0, 0, 0), math.pi / 4, size, size, px, py)
    n = segments
    best = None
    for i in range(n - 1):
        a0, a1 = 2 * math.pi * i / (n - 1), 2 * math.pi * (i + 1) / (n - 1)
        p0 = np.array([math.sin(a0), 0.0, math.cos(a0)])
        p1 = np.array([math.sin(a1), 0.0, math.cos(a1)])
        edge = p1 - p0
        normal = np.cross(edge, (0.0, 1.0, 0.0))
        denom = ray @ normal
        if abs(denom) < 1e-12:
            continue
        t = ((p0 - eye) @ normal) / denom
        hit = eye + t * ray
        s = ((hit - p0) @ edge) / (edge @ edge)
        if t > 0 and 0 <= s <= 1 and -1 <= hit[1] <= 1 and (best is None or t < best[0]):
            best = (t, i, s, hit[1])
    return None if best is None else best[1:]
