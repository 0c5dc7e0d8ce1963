"""Vertices no face uses: the maps carry them as the command line's jobs do, with their ids
kept and NaN coordinates, and the report counts them."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled, same_report

CAT = "meshes/gc_cat_head.obj"  # disk
BUNNY = "meshes/potpourri3d_bunny_small.ply"  # closed genus 0
BOB = "meshes/gc_bob_small.ply"  # closed genus 1


def with_unused(relative):
    """The bundled mesh with an unused vertex before its first and after its last."""
    V, F = koebe.read_mesh(bundled(relative))
    W = np.vstack([[[9.0, 9.0, 9.0]], V, [[7.0, 7.0, 7.0]]])
    return V, F, W, F + 1


def test_planar_and_sphere_maps_keep_the_ids_of_unused_vertices(run_cli, tmp_path):
    V, F, W, G = with_unused(CAT)
    plain = koebe.disk_map(V, F, method="lscm")
    with pytest.warns(koebe.KoebeWarning, match="2 vertices are used by no face"):
        carried = koebe.disk_map(W, G, method="lscm")
    assert carried.uv.shape == (len(W), 2)
    assert np.isnan(carried.uv[[0, -1]]).all()
    assert np.array_equal(carried.uv[1:-1], plain.uv)
    assert carried.report["vertices"] == len(W)
    assert carried.report["unreferenced_vertices"] == 2
    koebe.write_mesh(tmp_path / "cat.obj", W, G)
    _, report = run_cli("disk", tmp_path / "cat.obj", "--method", "lscm", output="out.obj")
    same_report(carried.report, report)

    V, F, W, G = with_unused(BUNNY)
    with pytest.warns(koebe.KoebeWarning):
        sphere = koebe.sphere_map(W, G)
    assert np.isnan(sphere.points[[0, -1]]).all()
    assert np.array_equal(sphere.points[1:-1], koebe.sphere_map(V, F).points)


def test_cut_meshes_name_input_vertices(run_cli, tmp_path):
    V, F, W, G = with_unused(BOB)
    plain = koebe.torus_map(V, F)
    with pytest.warns(koebe.KoebeWarning):
        carried = koebe.torus_map(W, G)
    # The cut mesh is the map's own; its copies name the input's vertices.
    assert np.array_equal(carried.uv, plain.uv)
    assert np.array_equal(carried.original_vertex, plain.original_vertex + 1)
    assert np.array_equal(W[carried.original_vertex], carried.V)
    koebe.write_mesh(tmp_path / "bob.obj", W, G)
    _, report = run_cli("torus", tmp_path / "bob.obj", output="out.obj")
    same_report(carried.report, report)
