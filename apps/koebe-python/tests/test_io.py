"""Files, `info` and `repair`, against the command line."""

from __future__ import annotations

import json
import subprocess

import numpy as np

import koebe
from conftest import bundled

FORMATS = ["meshes/gc_cat_head.obj", "meshes/gc_lego.ply", "face/cfwen_face.off", "face/bff_face.obj.gz"]


def test_info_has_the_cli_keys_and_values(cli):
    for relative in FORMATS + ["meshes/cfwen_eight.hole.off", "meshes/gc_bob_small.ply"]:
        V, F = koebe.read_mesh(bundled(relative))
        ours = koebe.info(V, F)
        out = subprocess.run([str(cli), "info", str(bundled(relative)), "--json"], capture_output=True, text=True)
        theirs = json.loads(out.stdout)
        assert ours == theirs, relative


def test_round_trip_through_every_writable_format(tmp_path):
    V, F = koebe.read_mesh(bundled("meshes/gc_cat_head.obj"))
    uv = koebe.disk_map(V, F).uv
    for name in ["m.obj", "m.ply", "m.off", "m.obj.gz"]:
        koebe.write_mesh(tmp_path / name, V, F, uv=uv if name.endswith("obj") else None)
        V2, F2, extra = koebe.read_mesh(tmp_path / name, return_info=True)
        assert np.array_equal(V2, V) and np.array_equal(F2, F), name
    _, _, extra = koebe.read_mesh(tmp_path / "m.obj", return_info=True)
    assert np.array_equal(extra["uv"], uv)
    assert extra["format"] == "obj"


def test_repair_welds_and_maps_indices():
    V, F = koebe.read_mesh(bundled("meshes/gc_cat_head.obj"))
    # Split vertex 0 off its faces into a coincident copy, add an unreferenced vertex.
    V2 = np.vstack([V, V[:1], [[9.0, 9.0, 9.0]]])
    F2 = F.copy()
    F2[F2 == 0] = len(V)
    F2[np.argmax((F == 0).any(axis=1))] = F[np.argmax((F == 0).any(axis=1))]
    repaired = koebe.repair(V2, F2)
    assert repaired.report["welded_vertices"] == 1
    assert repaired.report["removed_unreferenced_vertices"] >= 1
    assert repaired.report["lines"]
    assert repaired.V.shape == V.shape
    assert repaired.vertex_map[len(V)] == repaired.vertex_map[0]
    assert repaired.vertex_map[len(V) + 1] == -1
    assert koebe.info(repaired.V, repaired.F)["boundary_loops"] == 1
    nothing = koebe.repair(V, F)
    assert nothing.report["lines"] == [] and np.array_equal(nothing.F, F)
