"""Remeshing and mesh quality: the same meshes and reports as `koebe remesh` and `koebe quality
--json`."""

from __future__ import annotations

import json
import pickle
import subprocess

import numpy as np
import pytest

import koebe
from conftest import bundled
from test_maps import CAT, bitwise, mesh

def without(report: dict, *keys: str) -> dict:
    return {k: v for k, v in report.items() if k not in keys}


def test_remesh_and_quality_match_the_cli(cli, tmp_path):
    V, F = mesh(CAT)
    result = koebe.remesh(V, F, target_vertices=800)
    out, report = tmp_path / "cat.ply", tmp_path / "cat.json"
    subprocess.run([str(cli), "remesh", str(bundled(CAT)), "--target-vertices", "800", "-o", str(out),
                    "--report", str(report)], check=True, capture_output=True)
    cli_report = json.loads(report.read_text())
    assert without(result.report, "seconds") == without(cli_report, "seconds")
    V2, F2 = koebe.read_mesh(out)
    bitwise(result.V, V2)
    assert np.array_equal(result.F, F2)
    assert abs(len(result.V) / 800 - 1) <= 0.05
    assert result.report["flipped_faces"] == 0
    # Each new vertex sits in an input face at its barycentric weights.
    located = (result.barycentric[:, :, None] * V[F[result.faces]]).sum(axis=1)
    assert np.abs(located - result.V).max() < 1e-2 * np.ptp(V, axis=0).max()

    measured = koebe.quality(result.V, result.F, V, F)
    text = subprocess.run([str(cli), "quality", str(out), "--compare", str(bundled(CAT)), "--json"],
                          check=True, capture_output=True, text=True).stdout
    assert measured == json.loads(text)
    assert koebe.quality(V, F)["hausdorff_percent"] is None
    assert pickle.loads(pickle.dumps(result)).report == result.report


@pytest.mark.parametrize("options", [
    dict(adaptive=1.0, sampling="transport"),
    dict(adaptive=0.0, sampling="transport"),
    dict(adaptive=1.0, features=30.0),
])
def test_remesh_options_match_the_cli(cli, tmp_path, options):
    """``sampling`` and ``features``, the command line's ``--sampling`` and ``--features``: the
    same mesh to the bit and the same report."""
    V, F = mesh(CAT)
    result = koebe.remesh(V, F, target_vertices=600, **options)
    flags = [f"--{key.replace('_', '-')}={value}" for key, value in options.items()]
    out, report = tmp_path / "cat.ply", tmp_path / "cat.json"
    subprocess.run([str(cli), "remesh", str(bundled(CAT)), "--target-vertices", "600", *flags,
                    "-o", str(out), "--report", str(report)], check=True, capture_output=True)
    cli_report = json.loads(report.read_text())
    assert without(result.report, "seconds") == without(cli_report, "seconds")
    V2, F2 = koebe.read_mesh(out)
    bitwise(result.V, V2)
    assert np.array_equal(result.F, F2)
    assert result.report["remesh"]["sampling"] == options.get("sampling", "sizing")
    # Input edges sharper than the threshold stay output edges only when features is given.
    assert (result.report["remesh"]["feature_edges"] > 0) == ("features" in options)


def test_remesh_errors_name_the_problem():
    V, F = mesh(CAT)
    with pytest.raises(koebe.BadInputError, match="edge length"):
        koebe.remesh(V, F, edge_length=-1.0)
    with pytest.raises(koebe.BadInputError, match="minimum angle"):
        koebe.remesh(V, F, target_vertices=500, min_angle=40)
    with pytest.raises(koebe.BadInputError, match="target_vertices or edge_length"):
        koebe.remesh(V, F)
    with pytest.raises(koebe.BadInputError, match="unknown sampling 'optimal': expected one of sizing, transport"):
        koebe.remesh(V, F, target_vertices=500, sampling="optimal")
