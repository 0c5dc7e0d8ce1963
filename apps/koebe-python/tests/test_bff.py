"""`Bff` flattens with many boundary conditions on the factorizations it made once."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled, ear_grid, same_report
from test_maps import bitwise


def test_three_boundaries_on_one_factorization():
    V, F = koebe.read_mesh(bundled("face/bff_face.obj.gz"))
    bff = koebe.Bff(V, F)
    made = bff.factorizations
    assert made in (1, 2)
    loop = bff.boundary_loop
    corners = {int(loop[k * len(loop) // 4]): 90.0 for k in range(4)}
    disk = bff.flatten(boundary="disk")
    square = bff.flatten(boundary="angles", angles=corners)
    free = bff.flatten(boundary="free")
    u = 0.3 * np.cos(2 * np.pi * np.arange(len(loop)) / len(loop))
    scaled = bff.flatten(boundary="scale_factors", scale_factors=u)
    # No flattening made a factorization of its own.
    assert bff.factorizations == made
    for result in (disk, square, free, scaled):
        assert result.report["solve"]["factorizations"] == made
        assert result.report["flipped_faces"] == 0
    # The same maps as the one-call function, which builds its own BFF each time.
    assert np.array_equal(disk.uv, koebe.disk_map(V, F, boundary="disk").uv)
    assert np.array_equal(square.uv, koebe.disk_map(V, F, boundary="angles", angles=corners).uv)
    # Their boundaries are what was asked: the unit circle, four straight sides.
    assert np.allclose(np.linalg.norm(disk.uv[loop], axis=1), 1.0, atol=1e-12)
    assert disk.report["solve"]["converged"]
    # Zero scale factors are the free boundary; the free boundary keeps the boundary lengths.
    assert np.array_equal(bff.flatten(boundary="scale_factors", scale_factors=np.zeros(len(loop))).uv, free.uv)
    edges_3d = np.linalg.norm(V[loop] - V[np.roll(loop, -1)], axis=1)
    edges_2d = np.linalg.norm(free.uv[loop] - free.uv[np.roll(loop, -1)], axis=1)
    assert np.abs(edges_2d / edges_3d - 1).max() < 1e-3


def test_bad_scale_factors():
    V, F = koebe.read_mesh(bundled("meshes/gc_cat_head.obj"))
    bff = koebe.Bff(V, F)
    with pytest.raises(koebe.BadInputError, match="expected"):
        bff.flatten(boundary="scale_factors", scale_factors=[0.0, 1.0])
    with pytest.raises(koebe.BadInputError, match="not finite"):
        bff.flatten(boundary="scale_factors", scale_factors=np.full(len(bff.boundary_loop), np.nan))
    with pytest.raises(koebe.BadInputError, match="needs scale_factors"):
        bff.flatten(boundary="scale_factors")


def test_sides_with_dividing_edges_are_split_as_the_cli_splits_them(run_cli, tmp_path):
    """Onto a polygon whose sides hold the grid's corner ears, onto angles with the same corners
    and onto the circle, whose ears need room: the flattening is on the mesh with the dividing
    edges split, the same coordinates to the bit and the same report as `koebe disk --method
    bff`; corners that no edge divides stay on the kept factorizations."""
    V, F = ear_grid(4)
    koebe.write_mesh(tmp_path / "grid.obj", V, F)
    bff = koebe.Bff(V, F)
    made = bff.factorizations
    corners, square = [2, 7, 13, 8], np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    (tmp_path / "polygon.txt").write_text(
        "".join(f"{c} {float(x)!r} {float(y)!r}\n" for c, (x, y) in zip(corners, square)))
    (tmp_path / "angles.txt").write_text("".join(f"{c} 90\n" for c in corners))
    cases = [
        ("polygon:" + str(tmp_path / "polygon.txt"), dict(boundary="polygon", corners=corners, points=square), 2),
        ("angles:" + str(tmp_path / "angles.txt"), dict(boundary="angles", angles={c: 90.0 for c in corners}), 2),
        ("disk", dict(boundary="disk"), 2),
    ]
    for spec, kwargs, splits in cases:
        uv, report = run_cli("disk", tmp_path / "grid.obj", "--method", "bff", "--boundary", spec)
        assert report["split_edges"] == splits, spec
        for _ in range(2):  # the second time from what the first found
            result = bff.flatten(**kwargs)
            bitwise(result.uv, uv)
            same_report(result.report, report)
            assert result.V.shape == (len(V) + splits, 3) and np.array_equal(result.V[: len(V)], V)
            assert len(result.F) == len(F) + 2 * splits
    assert bff.factorizations == made
    # Corners at the grid's own corners: the ears are corners of the polygon, no edge divides a
    # side, and the kept factorizations serve, with the command line's coordinates and report.
    corners = [0, 3, 15, 12]
    (tmp_path / "corners.txt").write_text(
        "".join(f"{c} {float(x)!r} {float(y)!r}\n" for c, (x, y) in zip(corners, square)))
    uv, report = run_cli("disk", tmp_path / "grid.obj", "--method", "bff", "--boundary",
                         "polygon:" + str(tmp_path / "corners.txt"))
    result = bff.flatten(boundary="polygon", corners=corners, points=square)
    assert report["split_edges"] == 0 and np.array_equal(result.V, V)
    bitwise(result.uv, uv)
    same_report(result.report, report)
