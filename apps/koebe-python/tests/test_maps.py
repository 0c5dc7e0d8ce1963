"""Every map on the bundled meshes: the same coordinates, to the bit, and the same report as the
`koebe` command line (the Rust call) with the same options."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled, ear_grid, same_report

CAT = "meshes/gc_cat_head.obj"  # disk, 131 vertices
ANNULUS = "face/head_neck_annulus_generic_neutral_mesh.obj"  # two loops
FACE_HOLES = "face/face_area_generic_neutral_mesh.obj.gz"  # four loops
BUNNY = "meshes/potpourri3d_bunny_small.ply"  # closed genus 0
BOB = "meshes/gc_bob_small.ply"  # closed genus 1
EIGHT = "meshes/cfwen_eight.off"  # closed genus 2


def mesh(relative):
    return koebe.read_mesh(bundled(relative))


def bitwise(a, b):
    assert a.shape == b.shape
    assert a.dtype == np.float64
    assert np.array_equal(a, b), f"largest difference {np.abs(a - b).max()}"


@pytest.mark.parametrize("method", ["tutte", "harmonic", "lscm", "scp", "bff"])
def test_disk_methods_match_the_cli(run_cli, method):
    V, F = mesh(CAT)
    result = koebe.disk_map(V, F, method=method)
    uv, report = run_cli("disk", bundled(CAT), "--method", method)
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert result.report["method"] == method


def test_disk_boundaries_match_the_cli(run_cli, tmp_path):
    V, F = mesh(CAT)
    loop = koebe.Bff(V, F).boundary_loop
    corners = loop[[0, len(loop) // 3, 2 * len(loop) // 3]]
    points = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.8]])
    polygon = tmp_path / "polygon.txt"
    polygon.write_text("".join(f"{c} {float(x)!r} {float(y)!r}\n" for c, (x, y) in zip(corners, points)))
    angles = tmp_path / "angles.txt"
    angles.write_text("".join(f"{c} 90\n" for c in loop[:: len(loop) // 4][:4]))
    cases = [
        ("disk", dict(boundary="disk")),
        (f"polygon:{polygon}", dict(boundary="polygon", corners=corners, points=points)),
        (f"angles:{angles}", dict(boundary="angles", angles={int(c): 90.0 for c in loop[:: len(loop) // 4][:4]})),
    ]
    for spec, kwargs in cases:
        uv, report = run_cli("disk", bundled(CAT), "--method", "bff", "--boundary", spec)
        result = koebe.disk_map(V, F, method="bff", **kwargs)
        bitwise(result.uv, uv)
        same_report(result.report, report)
        # The CLI's file form reads the same rows.
        bitwise(koebe.disk_map(V, F, boundary=spec).uv, uv)


def test_sphere_matches_the_cli(run_cli):
    V, F = mesh(BUNNY)
    for refine in ["none", "conformal"]:
        result = koebe.sphere_map(V, F, refine=refine)
        points, report = run_cli("sphere", bundled(BUNNY), "--refine", refine, output="sphere.obj")
        bitwise(result.points, points)
        same_report(result.report, report)
        assert np.allclose(np.linalg.norm(result.points, axis=1), 1.0)


def test_annulus_matches_the_cli(run_cli):
    V, F = mesh(ANNULUS)
    result = koebe.annulus_map(V, F)
    uv, report = run_cli("annulus", bundled(ANNULUS))
    bitwise(result.uv, uv)
    same_report(result.report, report)
    inner = koebe.annulus_map(V, F, outer_loop=1 - 0)
    assert inner.report["modulus"] == pytest.approx(result.report["modulus"], rel=1e-6)


def test_rectangle_matches_the_cli(run_cli):
    V, F = mesh(CAT)
    loop = koebe.Bff(V, F).boundary_loop
    corners = [int(loop[k * len(loop) // 4]) for k in range(4)]
    result = koebe.rectangle_map(V, F, corners=corners)
    uv, report = run_cli("rectangle", bundled(CAT), "--corners", ",".join(map(str, corners)))
    bitwise(result.uv, uv)
    same_report(result.report, report)

    V, F = mesh(ANNULUS)
    tube = koebe.rectangle_map(V, F, tube=True)
    uv, report = run_cli("rectangle", bundled(ANNULUS), "--tube")
    bitwise(tube.uv, uv)
    same_report(tube.report, report)
    assert tube.V.shape[0] == report["output_vertices"] == len(tube.uv)
    assert tube.F.shape[0] == report["output_faces"]


def test_rectangle_with_ears_is_on_the_split_mesh(run_cli, tmp_path):
    """A grid whose corner triangles are ears along a side: the map is on the grid with its two
    dividing edges split, as the command line's, and the split mesh is returned."""
    n = 4
    V, F = ear_grid(n)
    koebe.write_mesh(tmp_path / "grid.obj", V, F)
    # Corners off the grid's corners 0 and 15: the ears there lie along a side.
    result = koebe.rectangle_map(V, F, corners=[2, 7, 13, 8])
    uv, report = run_cli("rectangle", tmp_path / "grid.obj", "--corners", "2,7,13,8")
    assert report["split_edges"] == 2
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert result.V.shape == (n * n + 2, 3) and len(result.uv) == n * n + 2
    assert np.array_equal(result.V[: n * n], V)
    assert result.report["bijective"] and result.report["degenerate_faces"] == 0


def test_automatic_corners_match_the_cli(run_cli):
    V, F = mesh(CAT)
    result = koebe.rectangle_map(V, F, corners="auto")
    uv, report = run_cli("rectangle", bundled(CAT), "--corners", "auto")
    bitwise(result.uv, uv)
    same_report(result.report, report)
    # Four distinct boundary vertices in loop order.
    loop = koebe.Bff(V, F).boundary_loop.tolist()
    at = [(loop.index(c) - loop.index(result.report["corners"][0])) % len(loop)
          for c in result.report["corners"]]
    assert at == sorted(at) and len(set(at)) == 4
    with pytest.raises(koebe.TopologyError, match="one boundary loop"):
        koebe.rectangle_map(*mesh(BUNNY), corners="auto")
    with pytest.raises(koebe.BadInputError, match="not both"):
        koebe.rectangle_map(V, F, corners="auto", tube=True)


def test_circle_domain_and_slits_match_the_cli(run_cli):
    V, F = mesh(FACE_HOLES)
    result = koebe.circle_domain_map(V, F)
    uv, report = run_cli("circle-domain", bundled(FACE_HOLES))
    bitwise(result.uv, uv)
    same_report(result.report, report)
    for kind in ["circular", "parallel"]:
        result = koebe.slit_map(V, F, kind=kind)
        uv, report = run_cli("slit", bundled(FACE_HOLES), "--kind", kind)
        bitwise(result.uv, uv)
        same_report(result.report, report)
    # The parallel map lives on the mesh cut along a seam.
    assert result.V.shape[0] == len(result.uv) > V.shape[0]
    assert np.array_equal(result.V[: len(V)], V)
    assert np.array_equal(result.V, V[result.original_vertex])


def test_torus_matches_the_cli(run_cli):
    V, F = mesh(BOB)
    for domain in ["cut", "parallelogram"]:
        result = koebe.torus_map(V, F, domain=domain)
        uv, report = run_cli("torus", bundled(BOB), "--domain", domain)
        bitwise(result.uv, uv)
        same_report(result.report, report)
        assert result.V.shape[0] == report["output_vertices"]


def test_hyperbolic_matches_the_cli(run_cli):
    V, F = mesh(EIGHT)
    result = koebe.hyperbolic_map(V, F)
    uv, report = run_cli("hyperbolic", bundled(EIGHT))
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert result.report["genus"] == 2
    assert np.all(np.linalg.norm(result.uv, axis=1) < 1.0)


def test_distortion_of_a_map_is_its_report(run_cli):
    V, F = mesh(CAT)
    result = koebe.disk_map(V, F, method="lscm")
    measured = koebe.distortion(V, F, result.uv)
    for key in ["flipped_faces", "qc_distortion", "beltrami_abs", "angle_error_deg", "log_area_ratio"]:
        assert measured.report[key] == result.report[key]
    assert measured.qc_distortion.shape == (len(F),)
    assert measured.angle_error_deg.shape == (len(F), 3)
    assert measured.flipped.sum() == result.report["flipped_faces"]
    # A map that is the identity on a planar mesh is conformal: distortion 1, no angle error.
    planar = np.column_stack([result.uv, np.zeros(len(V))])
    same = koebe.distortion(planar, F, result.uv)
    assert same.report["qc_distortion"]["max"] == pytest.approx(1.0, abs=1e-12)
    assert same.report["angle_error_deg"]["max"] == pytest.approx(0.0, abs=1e-9)
