"""Routing against `koebe route simulate` and `koebe route embed`: the same report (timings aside)
and the same coordinates, to the bit, on a field with a concave lake and a grid network with a
hole."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import koebe

LAKE = "outer\n0 0\n24 0\n24 16\n0 16\nhole\n7 4\n17 4\n17 6\n10 6\n10 10\n17 10\n17 12\n7 12\n"


def without_seconds(report):
    """The report without its timings (the study's stages and each method's)."""
    out = {k: v for k, v in report.items() if k != "seconds"}
    if "methods" in out:
        out["methods"] = {m: {k: v for k, v in r.items() if k != "seconds"}
                          for m, r in out["methods"].items()}
    return out


def test_route_simulate_matches_the_cli(cli, tmp_path):
    field = tmp_path / "lake.txt"
    field.write_text(LAKE)
    args = ["--nodes", "900", "--deployment", "grid:0.4", "--seed", "3", "--pairs", "150"]
    out = subprocess.run([str(cli), "route", "simulate", str(field), *args, "--report",
                          str(tmp_path / "r.json")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    theirs = json.loads((tmp_path / "r.json").read_text())
    study = koebe.route_simulate(str(field), nodes=900, deployment="grid:0.4", seed=3, pairs=150)
    assert without_seconds(study.report) == without_seconds(theirs)
    assert study.report["field"] == str(field)
    assert set(study.report["seconds"]) == set(theirs["seconds"])
    assert study.positions.shape == (900, 2)
    on = study.node_of_vertex
    assert np.isfinite(study.virtual_positions[on]).all()
    assert len(study.V) == study.report["surface_nodes"] and len(study.F) == study.report["surface_triangles"]
    assert set(study.report["methods"]) == {"greedy_true", "gpsr", "greedy_virtual", "greedy_reflected"}


def grid_network(path):
    """Nodes on a 15 x 11 grid less a 5 x 3 block (a hole), linked to neighbours within 1.5."""
    nodes = [(f"s{i}_{j}", i, j) for j in range(11) for i in range(15)
             if not (5 <= i <= 9 and 4 <= j <= 6)]
    lines = ["id,x,y"] + [f"{n},{x},{y}" for n, x, y in nodes]
    for a in range(len(nodes)):
        for b in range(a + 1, len(nodes)):
            if np.hypot(nodes[a][1] - nodes[b][1], nodes[a][2] - nodes[b][2]) <= 1.5:
                lines.append(f"{nodes[a][0]},{nodes[b][0]}")
    path.write_text("\n".join(lines) + "\n")
    return [n for n, _, _ in nodes]


@pytest.mark.parametrize("packing", [False, True])
def test_route_embed_matches_the_cli(cli, tmp_path, packing):
    network = tmp_path / "grid.csv"
    names = grid_network(network)
    flags = ["--packing"] if packing else []
    out = subprocess.run([str(cli), "route", "embed", str(network), "-o", str(tmp_path / "c.csv"),
                          "--report", str(tmp_path / "r.json"), *flags], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    theirs = json.loads((tmp_path / "r.json").read_text())
    rows = [line.split(",") for line in (tmp_path / "c.csv").read_text().splitlines()[1:]]
    emb = koebe.route_embed(network, packing=packing)
    assert without_seconds(emb.report) == without_seconds(theirs)
    assert emb.names == names
    assert [emb.names[n] for n in emb.node_of_vertex] == [r[0] for r in rows]
    coords = np.array([[float(x) for x in r[1:]] for r in rows])
    assert np.array_equal(emb.uv, coords[:, :2])
    if packing:
        assert np.array_equal(emb.radii, coords[:, 2])
    else:
        assert emb.radii is None


def test_route_refuses_bad_inputs_by_name(tmp_path):
    with pytest.raises(koebe.KoebeError, match="no_such_field.txt"):
        koebe.route_simulate(tmp_path / "no_such_field.txt")
    field = tmp_path / "lake.txt"
    field.write_text(LAKE)
    with pytest.raises(koebe.BadInputError, match="deployment 'hex'"):
        koebe.route_simulate(field, deployment="hex")
    with pytest.raises(koebe.BadInputError, match="radius must be a positive number"):
        koebe.route_simulate(field, radius=-1.0)
    bad = tmp_path / "bad.txt"
    bad.write_text("outer\n0 0\n1 x\n")
    with pytest.raises(koebe.BadInputError, match="line 3"):
        koebe.route_simulate(bad)
    edges = tmp_path / "edges.csv"
    edges.write_text("a,x,y\n1,0,0\n2,1,0\n3,0,1\n1,2\n2,4\n")
    with pytest.raises(koebe.BadInputError, match="node '4'"):
        koebe.route_embed(edges)


def test_arrays_give_the_study_and_embedding_of_the_same_files(tmp_path):
    field = tmp_path / "lake.txt"
    field.write_text(LAKE)
    outer = [[0, 0], [24, 0], [24, 16], [0, 16]]
    lake = np.array([[7, 4], [17, 4], [17, 6], [10, 6], [10, 10], [17, 10], [17, 12], [7, 12]],
                    dtype=np.int32)
    options = dict(nodes=900, deployment="grid:0.4", seed=3, pairs=60)
    from_file = koebe.route_simulate(field, **options)
    from_arrays = koebe.route_simulate(np.asfortranarray(outer, dtype=np.float64), holes=[lake],
                                       **options)
    assert "field" not in from_arrays.report
    assert from_file.report.pop("field") == str(field)
    assert without_seconds(from_arrays.report) == without_seconds(from_file.report)
    for name in ("positions", "virtual_positions", "V", "F", "node_of_vertex"):
        assert np.array_equal(getattr(from_arrays, name), getattr(from_file, name), equal_nan=True)

    network = tmp_path / "grid.csv"
    names = grid_network(network)
    rows = [line.split(",") for line in network.read_text().splitlines()[1:]]
    index = {n: k for k, n in enumerate(names)}
    positions = np.array([[float(r[1]), float(r[2])] for r in rows if len(r) == 3])
    links = np.array([[index[r[0]], index[r[1]]] for r in rows if len(r) == 2], dtype=np.uint16)
    for packing in (False, True):
        theirs = koebe.route_embed(network, packing=packing)
        ours = koebe.route_embed(positions, packing=packing, links=links, names=names)
        assert ours.report["input"] is None
        theirs.report["input"] = None
        assert without_seconds(ours.report) == without_seconds(theirs.report)
        assert ours.names == names
        assert np.array_equal(ours.node_of_vertex, theirs.node_of_vertex)
        assert np.array_equal(ours.uv, theirs.uv)
    unnamed = koebe.route_embed(positions, links=links.tolist())
    assert unnamed.names == [str(k) for k in range(len(positions))]
    assert np.array_equal(unnamed.uv, koebe.route_embed(network).uv)


def test_bad_routing_arrays_are_named(tmp_path):
    square = [[0, 0], [10, 0], [10, 10], [0, 10]]
    with pytest.raises(koebe.BadInputError, match="hole"):
        koebe.route_simulate(square, holes=[[[5, 5], [15, 5], [15, 6]]], nodes=50)
    with pytest.raises(koebe.BadInputError, match=r"field must have shape \(k, 2\)"):
        koebe.route_simulate(np.zeros((4, 3)), nodes=50)
    field = tmp_path / "lake.txt"
    field.write_text(LAKE)
    with pytest.raises(koebe.BadInputError, match="holes go with a polygon"):
        koebe.route_simulate(field, holes=[square])
    positions = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(koebe.BadInputError, match="link 1 joins nodes 2 and 3, but there are only 3"):
        koebe.route_embed(positions, links=[[0, 1], [2, 3]])
    with pytest.raises(koebe.BadInputError, match="link 0 joins nodes -1 and 1"):
        koebe.route_embed(positions, links=[[-1, 1]])
    with pytest.raises(koebe.BadInputError, match="names has 2 names, but there are 3 nodes"):
        koebe.route_embed(positions, links=[[0, 1]], names=["a", "b"])
    with pytest.raises(koebe.BadInputError, match="node 'a' is named twice"):
        koebe.route_embed(positions, links=[[0, 1]], names=["a", "b", "a"])
    with pytest.raises(koebe.BadInputError, match="positions: .*vertex 1"):
        koebe.route_embed([[0.0, 0.0], [np.nan, 0.0], [0.0, 1.0]], links=[[0, 1]])
    with pytest.raises(koebe.BadInputError, match="links is missing"):
        koebe.route_embed(positions)
