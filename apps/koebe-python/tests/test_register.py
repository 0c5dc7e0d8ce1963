"""Landmark registration against `koebe register`: the same correspondence to the bit and the same
report, on the bundled face and a smooth deformation of it (the identity is the truth)."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import koebe
from conftest import bundled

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
