"""`Bff` flattens with many boundary conditions on the factorizations it made once."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled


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
