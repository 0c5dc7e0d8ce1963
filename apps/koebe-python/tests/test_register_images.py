"""Image registration against `koebe register-images`: a grey pattern and its copy moved by a known
smooth map, registered back from numpy arrays, with the warped image, the displacement field and
the report of the program on the same images."""

from __future__ import annotations

import json
import struct
import subprocess
import zlib

import numpy as np
import pytest

import koebe

SIZE = 64


def pattern(x, y):
    """Smooth blobs and a wave, in [0, 1]."""
    def blob(cx, cy, r):
        return np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (r * r))
    return np.clip(0.4 + 0.15 * np.sin(2 * np.pi * x / 29.0) * np.cos(2 * np.pi * y / 23.0)
                   + 0.45 * blob(20.0, 26.0, 9.0) - 0.3 * blob(45.0, 40.0, 7.0), 0.0, 1.0)


def known_map(x, y):
    """The map from the fixed image into the moving image (sides kept on their lines)."""
    s, t = x / (SIZE - 1), y / (SIZE - 1)
    bump = np.sin(np.pi * s) * np.sin(np.pi * t)
    return x + 5.0 * bump, y - 3.0 * bump * np.sin(2 * np.pi * s)


def images():
    """The moving and fixed images as uint16 arrays (the fixed is the moving pattern moved)."""
    y, x = np.mgrid[0:SIZE, 0:SIZE].astype(np.float64)
    moving = np.round(pattern(x, y) * 65535).astype(np.uint16)
    fixed = np.round(pattern(*known_map(x, y)) * 65535).astype(np.uint16)
    return moving, fixed


def write_png16(path, image):
    """A 16-bit grey PNG of a uint16 array (big-endian rows, filter byte 0)."""
    h, w = image.shape
    raw = b"".join(b"\0" + image[r].astype(">u2").tobytes() for r in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0))
                     + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


LANDMARKS_FIXED = np.array([[20.0, 26.0], [45.0, 40.0]])


def landmarks():
    return np.column_stack(known_map(LANDMARKS_FIXED[:, 0], LANDMARKS_FIXED[:, 1])), LANDMARKS_FIXED


def test_register_images_matches_the_cli_and_recovers_the_known_map(cli, tmp_path):
    moving, fixed = images()
    moving_points, fixed_points = landmarks()
    # As the program reads a 16-bit file: single-precision values, exact in float64.
    def read(image):
        return image.astype(np.float32) / np.float32(65535)
    result = koebe.register_images(read(moving), read(fixed), landmarks=(moving_points, fixed_points))
    assert isinstance(result, koebe.ImageRegistration)
    assert result.warped.shape == (SIZE, SIZE) and result.field.shape == (SIZE, SIZE, 2)
    assert result.mu_modulus.shape == (SIZE, SIZE)
    assert len(result.mu) == len(result.triangles) and len(result.map) == len(result.points)
    r = result.report
    assert r["folds"] == 0 and r["landmarks"] == 2
    assert r["moving"] is None and r["fixed"] is None
    assert r["landmark_error_max"] < 1e-9
    assert r["intensity_error_after"] < 0.2 * r["intensity_error_before"]
    # The field is the map: moved pixel centres land near the known map's images.
    y, x = np.mgrid[0:SIZE, 0:SIZE].astype(np.float64)
    qx, qy = known_map(x, y)
    error = np.hypot(x + result.field[:, :, 0] - qx, y + result.field[:, :, 1] - qy).mean()
    truth = np.hypot(qx - x, qy - y).mean()
    assert error < 0.25 * truth, (error, truth)
    # The same images and landmarks through the program give the same report and warp.
    write_png16(tmp_path / "m.png", moving)
    write_png16(tmp_path / "f.png", fixed)
    np.savetxt(tmp_path / "m.txt", moving_points, fmt="%.17g")
    np.savetxt(tmp_path / "f.txt", fixed_points, fmt="%.17g")
    out = subprocess.run(
        [str(cli), "register-images", str(tmp_path / "m.png"), str(tmp_path / "f.png"),
         "--landmarks", f"{tmp_path / 'm.txt'}:{tmp_path / 'f.txt'}", "-o", str(tmp_path / "w.png"),
         "--field", str(tmp_path / "field.csv"), "--report", str(tmp_path / "r.json")],
        capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    program = json.loads((tmp_path / "r.json").read_text())
    assert set(program) == set(r)
    assert program["command"] == r["command"] == "register-images"
    for key in set(r) - {"command", "seconds", "level_seconds", "moving", "fixed"}:
        np.testing.assert_allclose(np.asarray(program[key]), np.asarray(r[key]), rtol=1e-9,
                                   atol=1e-15, err_msg=key)
    # The CSV has ten significant digits.
    rows = np.loadtxt(tmp_path / "field.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(rows[:, 2:].reshape(SIZE, SIZE, 2), result.field, rtol=1e-9,
                               atol=1e-9)


def test_image_input_conversions_and_refusals():
    moving, fixed = images()
    as_float = koebe.register_images(moving / 65535.0, fixed / 65535.0, iterations=2, levels=1)
    as_int = koebe.register_images(moving, fixed, iterations=2, levels=1)
    np.testing.assert_array_equal(as_float.warped, as_int.warped)
    rgb = np.repeat((fixed / 65535.0)[:, :, None], 3, axis=2)
    as_rgb = koebe.register_images(moving, rgb, iterations=2, levels=1)
    np.testing.assert_allclose(as_rgb.warped, as_int.warped, atol=1e-9)
    with pytest.raises(koebe.BadInputError, match="one size"):
        koebe.register_images(moving, fixed[:32])
    with pytest.raises(koebe.BadInputError, match="same size"):
        koebe.register_images(moving, fixed, landmarks=(np.zeros((2, 2)) + 10, np.zeros((1, 2)) + 10))
    with pytest.raises(koebe.BadInputError, match=r"shape \(k, 2\)"):
        koebe.register_images(moving, fixed, landmarks=(np.zeros((2, 3)), np.zeros((2, 3))))
    with pytest.raises(koebe.BadInputError, match="landmark"):
        koebe.register_images(moving, fixed, landmarks=([[100.0, 5.0]], [[10.0, 10.0]]))
    bad = fixed / 65535.0
    bad[3, 4] = np.nan
    with pytest.raises(koebe.BadInputError, match=r"pixel \(4, 3\)"):
        koebe.register_images(moving, bad)
    with pytest.raises(koebe.BadInputError, match="height, width"):
        koebe.register_images(moving.ravel(), fixed)
