#!/usr/bin/env python3
"""Image registration beside peers in one run: Koebe's `image_registration` benchmark program (with
and without its four landmarks) and, on the same synthetic pair, scikit-image's TV-L1 and iterative
Lucas-Kanade optical flow and SimpleITK's fast symmetric forces demons.

Usage: python3 image_peers.py PATH/TO/image_registration [SIZE ...]   (default 256 512 1024)
Needs numpy, scikit-image and SimpleITK (pip install numpy scikit-image SimpleITK).

The pair is the benchmark's: the moving image is a smooth pattern on the unit square, the fixed
image the same pattern at a known smooth map of each pixel (pixels moved up to 3% of the side, the
sides kept on their lines). Every method's result is read as a displacement per fixed pixel
(fixed pixel x shows the moving image at x + d(x)), and scored the same way: the mean distance from
the known map (pixels), the mean absolute intensity difference of the warped moving image (bilinear)
from the fixed one, the wall seconds, and their ratio to Koebe's without landmarks (above 1: Koebe
is faster). Prints a Markdown table.
"""
import json
import subprocess
import sys
import time

import numpy as np


def pattern(s, t):
    """The benchmark's pattern at relative coordinates (s, t)."""
    def blob(cx, cy, r):
        return np.exp(-((s - cx) ** 2 + (t - cy) ** 2) / (r * r))
    return (0.4 + 0.2 * np.sin(2 * np.pi * s * 2.6) * np.cos(2 * np.pi * t * 3.3)
            + 0.45 * blob(0.3, 0.4, 0.12) - 0.3 * blob(0.7, 0.6, 0.09) + 0.25 * blob(0.55, 0.2, 0.06))


def known_displacement(n):
    """The benchmark's known map minus the identity, per pixel: (dx, dy), each (n, n)."""
    y, x = np.mgrid[0:n, 0:n].astype(float)
    side = n - 1.0
    s, t = x / side, y / side
    bump = np.sin(np.pi * s) * np.sin(np.pi * t)
    a = 0.03 * side
    return a * bump * (0.5 + 0.5 * np.cos(np.pi * t)), -0.8 * a * bump * np.sin(2 * np.pi * s)


def pair(n):
    side = n - 1.0
    y, x = np.mgrid[0:n, 0:n].astype(float)
    dx, dy = known_displacement(n)
    moving = pattern(x / side, y / side)
    fixed = pattern((x + dx) / side, (y + dy) / side)
    return moving, fixed, dx, dy


def warp(image, dx, dy):
    """image at (x + dx, y + dy) of every pixel, bilinear, clamped to the image."""
    n, m = image.shape
    y, x = np.mgrid[0:n, 0:m].astype(float)
    px = np.clip(x + dx, 0, m - 1)
    py = np.clip(y + dy, 0, n - 1)
    x0 = np.minimum(np.floor(px).astype(int), m - 2)
    y0 = np.minimum(np.floor(py).astype(int), n - 2)
    fx, fy = px - x0, py - y0
    top = image[y0, x0] + fx * (image[y0, x0 + 1] - image[y0, x0])
    bottom = image[y0 + 1, x0] + fx * (image[y0 + 1, x0 + 1] - image[y0 + 1, x0])
    return top + fy * (bottom - top)


def score(moving, fixed, dx, dy, ux, uy):
    field_error = np.hypot(ux - dx, uy - dy).mean()
    intensity = np.abs(warp(moving, ux, uy) - fixed).mean()
    return field_error, intensity


def skimage_tvl1(moving, fixed):
    from skimage.registration import optical_flow_tvl1
    v, u = optical_flow_tvl1(fixed, moving)   # rows, columns: fixed x shows moving at x + (u, v)
    return u, v


def skimage_ilk(moving, fixed):
    from skimage.registration import optical_flow_ilk
    v, u = optical_flow_ilk(fixed, moving, radius=7)
    return u, v


def itk_demons(moving, fixed):
    import SimpleITK as sitk
    f = sitk.GetImageFromArray(fixed.astype(np.float32))
    m = sitk.GetImageFromArray(moving.astype(np.float32))
    demons = sitk.FastSymmetricForcesDemonsRegistrationFilter()
    demons.SetNumberOfIterations(200)
    demons.SetStandardDeviations(2.0)
    # Coarse to fine, as Koebe's, through ITK's own pyramid of the displacement field.
    shrink = [8, 4, 2, 1] if fixed.shape[0] >= 512 else [4, 2, 1]
    field = None
    for level in shrink:
        fs = sitk.Shrink(f, [level, level])
        ms = sitk.Shrink(m, [level, level])
        if field is not None:
            field = sitk.Resample(field, fs, sitk.Transform(), sitk.sitkLinear, 0.0, field.GetPixelID())
            field = demons.Execute(fs, ms, field)
        else:
            field = demons.Execute(fs, ms)
    field = sitk.Resample(field, f, sitk.Transform(), sitk.sitkLinear, 0.0, field.GetPixelID())
    d = sitk.GetArrayFromImage(field)             # (rows, columns, 2): physical (x, y) offsets
    return d[..., 0].astype(float), d[..., 1].astype(float)


def koebe(program, n, landmarks):
    args = [program, "--json", "--sizes", str(n)] + ([] if landmarks else ["--no-landmarks"])
    out = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    program = sys.argv[1]
    sizes = [int(s) for s in sys.argv[2:]] or [256, 512, 1024]
    peers = [("scikit-image TV-L1", skimage_tvl1), ("scikit-image ILK (radius 7)", skimage_ilk),
             ("SimpleITK fast symmetric demons", itk_demons)]
    print("| pixels | method | distance from the known map, px (known displacement) | "
          "intensity error before -> after | folds | wall s | wall s / Koebe's |")
    print("|---|---|---|---|---:|---:|---:|")
    for n in sizes:
        moving, fixed, dx, dy = pair(n)
        known = np.hypot(dx, dy).mean()
        before = np.abs(moving - fixed).mean()
        plain = koebe(program, n, landmarks=False)
        marked = koebe(program, n, landmarks=True)
        # The two programs build one pair: the intensity error before must agree to round-off.
        assert abs(plain["intensity_error_before"] - before) < 1e-9, (plain, before)
        base = plain["seconds"]
        for name, r in [("Koebe, no landmarks", plain), ("Koebe, 4 landmarks", marked)]:
            print(f"| {n}^2 | {name} | {r['displacement_error_mean']:.3f} ({known:.2f}) | "
                  f"{before:.2e} -> {r['intensity_error_after']:.1e} | {r['folds']} | "
                  f"{r['seconds']:.2f} | {r['seconds'] / base:.2f} |")
        for name, method in peers:
            start = time.perf_counter()
            ux, uy = method(moving, fixed)
            seconds = time.perf_counter() - start
            field_error, after = score(moving, fixed, dx, dy, ux, uy)
            folds = int(np.sum(jacobian_determinant(ux, uy) <= 0))
            print(f"| {n}^2 | {name} | {field_error:.3f} ({known:.2f}) | {before:.2e} -> "
                  f"{after:.1e} | {folds} | {seconds:.2f} | {seconds / base:.2f} |")
        sys.stdout.flush()


def jacobian_determinant(ux, uy):
    """det of the map x + u(x) per pixel, by central differences (folds: det <= 0)."""
    uxy, uxx = np.gradient(ux)
    uyy, uyx = np.gradient(uy)
    return (1 + uxx) * (1 + uyy) - uxy * uyx


if __name__ == "__main__":
    main()
