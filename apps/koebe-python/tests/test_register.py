"""Landmark registration against `koebe register`: the same correspondence to the bit and the same
report, on the bundled face and a smooth deformation of it (the identity is the truth)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import koebe
from conftest import REPO, bundled

LANDMARKS = [100, 250, 400, 520, 640, 760, 880, 1000]  # interior vertices of the face


def deformed(V):
    """The face's lower part pulled down (a jaw opening) and its mouth region pushed back."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    h = hi[1] - lo[1]
    mouth = lo[1] + 0.3 * h
    below = np.clip((mouth + 0.15 * h - V[:, 1]) / (0.4 * h), 0.0, 1.0)
    near = np.exp(-(((V[:, 1] - mouth) / (0.12 * h)) ** 2))
    W = V.copy()
    W[:, 1] += -0.05 * h * below * below * (3.0 - 2.0 * below)
    W[:, 2] -= 0.02 * h * near
    return W


def test_register_matches_the_cli(cli, tmp_path):
    source = bundled("face/cfwen_face.off")
    V, F = koebe.read_mesh(source)
    W = deformed(V)
    koebe.write_mesh(tmp_path / "target.obj", W, F)
    W, G = koebe.read_mesh(tmp_path / "target.obj")  # what the program reads
    (tmp_path / "l.txt").write_text("".join(f"{v}\n" for v in LANDMARKS))
    out = subprocess.run(
        [str(cli), "register", str(source), str(tmp_path / "target.obj"), "--landmarks",
         f"{tmp_path / 'l.txt'}:{tmp_path / 'l.txt'}", "--identity-truth",
         "-o", str(tmp_path / "corr.csv"), "--report", str(tmp_path / "r.json")],
        capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    csv = np.loadtxt(tmp_path / "corr.csv", delimiter=",", skiprows=1, ndmin=2)
    theirs = json.loads((tmp_path / "r.json").read_text())

    seen = []
    reg = koebe.register(V, F, W, G, np.column_stack([LANDMARKS, LANDMARKS]), identity_truth=True,
                         progress=lambda stage, fraction: seen.append(stage))
    assert np.array_equal(reg.faces, csv[:, 1].astype(np.int64))
    assert np.array_equal(reg.barycentric, csv[:, 2:5])
    assert np.array_equal(reg.points, csv[:, 5:8])
    ours = reg.report
    assert ours["source"] is None and ours["target"] is None
    for key in ("source", "target", "seconds"):
        ours.pop(key), theirs.pop(key)
    assert ours == theirs
    assert seen[0] == "map" and seen[-1] == "done" and seen.count("iteration") >= 1
    # The landmarks land on their targets, and the deformation is undone closely.
    assert reg.report["landmark_error_max"] < 1e-9 * np.ptp(W, axis=0).max()
    assert reg.report["homeomorphism"]
    assert reg.mu.dtype == np.complex128 and reg.mu.shape == (len(F),)
    # An overlay of the target comes back onto the source through the correspondence.
    height = W[:, 1]
    back = koebe.resample_overlay(W, G, height, reg)
    assert np.allclose(back, reg.points[:, 1], atol=1e-12 * np.ptp(height))

    # koebe.Mesh objects in place of either pair of arrays, the arguments after them moving up:
    # the same correspondence and report as the command line's.
    source, target = koebe.Mesh(V, F), koebe.Mesh(W, G)
    pairs = np.column_stack([LANDMARKS, LANDMARKS])
    for other in (koebe.register(source, target, pairs, identity_truth=True),
                  koebe.register(source, W, G, landmarks=pairs, identity_truth=True)):
        assert np.array_equal(other.faces, csv[:, 1].astype(np.int64))
        assert np.array_equal(other.barycentric, csv[:, 2:5])
        assert np.array_equal(other.points, csv[:, 5:8])
        assert {k: v for k, v in other.report.items() if k not in ("source", "target", "seconds")} == theirs
    assert np.array_equal(koebe.resample_overlay(target, height, reg), back)
    assert np.array_equal(koebe.resample_overlay(target, overlay=height, registration=reg), back)


def icosphere(level: int):
    """The icosahedron subdivided `level` times, projected onto the unit sphere."""
    t = (1 + 5**0.5) / 2
    V = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t],
         [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    V = [np.array(v, dtype=float) / np.linalg.norm(v) for v in V]
    for _ in range(level):
        middle, faces = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in middle:
                p = V[a] + V[b]
                middle[key] = len(V)
                V.append(p / np.linalg.norm(p))
            return middle[key]

        for a, b, c in F:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            faces += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = faces
    return np.array(V), np.array(F)


def test_sphere_registration_matches_the_cli(cli, tmp_path):
    V, F = icosphere(3)
    koebe.write_mesh(tmp_path / "sphere.obj", V, F)
    koebe.write_mesh(tmp_path / "ellipsoid.obj", V * [1.0, 1.5, 2.5], F)
    V, F = koebe.read_mesh(tmp_path / "sphere.obj")
    W, G = koebe.read_mesh(tmp_path / "ellipsoid.obj")
    points, curve = [0, 1, 2, 5], [20, 21, 22]
    feature = np.sin(3 * V[:, 0]) + np.cos(2 * V[:, 1]) * V[:, 2]
    (tmp_path / "p.txt").write_text("".join(f"{v}\n" for v in points))
    (tmp_path / "c.txt").write_text(" ".join(map(str, curve)) + "\n")
    (tmp_path / "f.txt").write_text("".join(f"{float(x)!r}\n" for x in feature))
    pair = lambda name: f"{tmp_path / name}:{tmp_path / name}"
    out = subprocess.run(
        [str(cli), "register", str(tmp_path / "sphere.obj"), str(tmp_path / "ellipsoid.obj"),
         "--domain", "sphere", "--landmarks", pair("p.txt"), "--curves", pair("c.txt"),
         "--feature", pair("f.txt"), "--identity-truth", "-o", str(tmp_path / "corr.csv"),
         "--report", str(tmp_path / "r.json")],
        capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    csv = np.loadtxt(tmp_path / "corr.csv", delimiter=",", skiprows=1, ndmin=2)
    theirs = json.loads((tmp_path / "r.json").read_text())

    seen = []
    reg = koebe.register(V, F, W, G, np.column_stack([points, points]), domain="sphere",
                         curves=[(curve, curve)], feature=(feature, feature), identity_truth=True,
                         progress=lambda stage, fraction: seen.append(stage))
    assert isinstance(reg, koebe.SphereRegistration)
    assert np.array_equal(reg.faces, csv[:, 1].astype(np.int64))
    assert np.array_equal(reg.barycentric, csv[:, 2:5])
    assert np.array_equal(reg.points, csv[:, 5:8])
    ours = reg.report
    for key in ("source", "target", "seconds"):
        ours.pop(key), theirs.pop(key)
    assert ours == theirs
    assert ours["domain"] == "sphere" and ours["curves"] == 1 and ours["features"] is True
    assert seen[0] == "map" and seen[-1] == "done" and "iteration" in seen
    assert np.allclose(np.linalg.norm(reg.source_sphere, axis=1), 1.0)
    assert reg.sphere_map.shape == (len(V), 3) and reg.mu.shape == (len(F),)
    # Curves and features belong to the sphere; bad curves and features are named.
    with pytest.raises(koebe.BadInputError, match="sphere domain only"):
        koebe.register(V, F, W, G, np.column_stack([points, points]), curves=[(curve, curve)])
    with pytest.raises(koebe.BadInputError, match=r"curves\[0\] target vertex 99999 is out of range"):
        koebe.register(V, F, W, G, domain="sphere", curves=[(curve, [20, 99999])])
    with pytest.raises(koebe.BadInputError, match="at least two vertices"):
        koebe.register(V, F, W, G, domain="sphere", curves=[([20], [20])])
    with pytest.raises(koebe.BadInputError, match="one value per vertex"):
        koebe.register(V, F, W, G, np.column_stack([points, points]), domain="sphere",
                       feature=(feature[:5], feature))
    with pytest.raises(koebe.BadInputError, match="domain"):
        koebe.register(V, F, W, G, np.column_stack([points, points]), domain="torus")


def test_register_refuses_bad_landmarks():
    V, F = koebe.read_mesh(bundled("face/cfwen_face.off"))
    with pytest.raises(koebe.BadInputError, match="landmark"):
        koebe.register(V, F, V, F, [[100, 100], [250, 250]])
    with pytest.raises(koebe.BadInputError, match="out of range"):
        koebe.register(V, F, V, F, {100: 100, 250: 250, 10**7: 400})
    with pytest.raises(koebe.BadInputError, match="prior"):
        koebe.register(V, F, V, F, {100: 100, 250: 250, 400: 400}, prior="best")
    T, G = koebe.read_mesh(bundled("meshes/gc_bob_small.ply"))
    with pytest.raises(koebe.KoebeError):
        koebe.register(T, G, V, F, {0: 100, 1: 250, 2: 400})


def test_register_names_a_missing_surface_or_misplaced_argument():
    V, F = koebe.read_mesh(bundled("face/cfwen_face.off"))
    source = koebe.Mesh(V, F)
    lm = {100: 100, 250: 250, 400: 400}
    with pytest.raises(koebe.BadInputError, match="the target surface is missing"):
        koebe.register(source, landmarks=lm)
    with pytest.raises(koebe.BadInputError, match="the source surface's F is missing"):
        koebe.register(V, source, source, landmarks=lm)
    with pytest.raises(koebe.BadInputError, match="the target surface's F is missing"):
        koebe.register(source, V, landmarks=lm)
    with pytest.raises(koebe.BadInputError, match="arguments move up"):
        koebe.register(source, source, lm, "teichmuller")
    with pytest.raises(koebe.BadInputError, match="arguments move up"):
        koebe.register(source, source, lm, landmarks=lm)
    with pytest.raises(koebe.BadInputError, match="overlay"):
        koebe.resample_overlay(source, V[:, 0])


def test_resample_overlay_takes_any_dtype_and_order():
    V, F = koebe.read_mesh(bundled("face/cfwen_face.off"))
    W = deformed(V)
    reg = koebe.register(V, F, W, F, np.column_stack([LANDMARKS, LANDMARKS]))
    height = W[:, 1].copy()
    reference = koebe.resample_overlay(W, F, height, reg)
    assert reference.dtype == np.float64 and reference.shape == (len(V),)
    # Strided, Fortran-ordered, (n, 1), list, float32 and int32 overlays: converted once.
    wide = np.zeros((len(W), 3))
    wide[:, 1] = height
    assert np.array_equal(koebe.resample_overlay(W, F, wide[:, 1], reg), reference)
    assert np.array_equal(koebe.resample_overlay(W, F, np.asfortranarray(height[:, None]), reg), reference)
    assert np.array_equal(koebe.resample_overlay(W, F, height.tolist(), reg), reference)
    for dtype in (np.float32, np.int32):
        cast = height.astype(dtype)
        assert np.array_equal(koebe.resample_overlay(W, F, cast, reg),
                              koebe.resample_overlay(W, F, cast.astype(np.float64), reg))
    # The registration's arrays in another dtype and order give the same values.
    other = koebe.Registration(**{**reg.__dict__, "faces": reg.faces.astype(np.int32),
                                  "barycentric": np.asfortranarray(reg.barycentric)})
    assert np.array_equal(koebe.resample_overlay(W, F, height, other), reference)
    # Bad overlays are named.
    with pytest.raises(koebe.BadInputError, match=r"overlay must have shape \(k,\)"):
        koebe.resample_overlay(W, F, np.column_stack([height, height]), reg)
    with pytest.raises(koebe.BadInputError, match="real numbers"):
        koebe.resample_overlay(W, F, height.astype(complex), reg)
    with pytest.raises(koebe.KoebeError, match="overlay"):
        koebe.resample_overlay(W, F, height[:10], reg)
    broken = koebe.Registration(**{**reg.__dict__, "faces": reg.faces + len(F)})
    with pytest.raises(koebe.BadInputError, match=r"faces\[0\] is"):
        koebe.resample_overlay(W, F, height, broken)
    short = koebe.Registration(**{**reg.__dict__, "faces": reg.faces[:-1]})
    with pytest.raises(koebe.BadInputError, match="entries but barycentric has"):
        koebe.resample_overlay(W, F, height, short)


def test_the_registration_guide_script_runs_as_written(tmp_path):
    """docs/registration.md's end-to-end script (two fsaverage5 cortices through the sphere with
    landmarks and sulcal depth, two images with landmarks) runs in a fresh interpreter; its own
    assertions check the folds, the exact landmarks and the errors against the known truth."""
    if not os.environ.get("KOEBE_DATA"):
        pytest.skip("needs the extended data set (KOEBE_DATA) with fsaverage5")
    page = (REPO / "docs" / "registration.md").read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", page, flags=re.S | re.M)
    assert len(blocks) == 1, f"{len(blocks)} Python blocks"
    run = subprocess.run([sys.executable, "-c", blocks[0]], cwd=tmp_path, capture_output=True,
                         text=True, timeout=1800)
    assert run.returncode == 0, run.stderr
    assert "folds 0" in run.stdout, run.stdout
    for picture in ("cortex_error.png", "images.png"):
        assert (tmp_path / "koebe-out" / picture).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
