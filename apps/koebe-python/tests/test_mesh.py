"""`koebe.Mesh(V, F)`: built once, given to many calls in place of the arrays, with the answers of
the arrays."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import koebe
from conftest import bundled, in_threads

CAT = "meshes/gc_cat_head.obj"
BUNNY = "meshes/potpourri3d_bunny_small.ply"
BOB = "meshes/gc_bob_small.ply"


def same(a, b):
    """Two map results: the same coordinates to the bit, the same mesh and report (timing aside)."""
    ca = a.uv if a.uv is not None else a.points
    cb = b.uv if b.uv is not None else b.points
    assert np.array_equal(ca, cb)
    assert np.array_equal(a.V, b.V) and np.array_equal(a.F, b.F)
    ra, rb = dict(a.report), dict(b.report)
    ra.pop("seconds"), rb.pop("seconds")
    assert ra == rb


@pytest.mark.parametrize("call", [
    lambda V, F: koebe.disk_map(V, F, method="lscm"),
    lambda V, F: koebe.disk_map(V, F, boundary="disk"),
    lambda V, F: koebe.rectangle_map(V, F, corners="auto"),
    lambda V, F: koebe.flatten(V, F, cones="auto:2"),
])
def test_a_mesh_maps_as_its_arrays(call):
    V, F = koebe.read_mesh(bundled(CAT))
    mesh = koebe.Mesh(V, F)
    same(call(mesh, None), call(V, F))
    # Again on the same mesh: nothing of one call stays in it for the next.
    same(call(mesh, None), call(V, F))


def test_closed_maps_and_measures_of_a_mesh():
    V, F = koebe.read_mesh(bundled(BUNNY))
    bunny = koebe.Mesh(V, F)
    same(koebe.sphere_map(bunny, refine="none"), koebe.sphere_map(V, F, refine="none"))
    C, G = koebe.read_mesh(bundled(BOB))
    same(koebe.torus_map(koebe.Mesh(C, G)), koebe.torus_map(C, G))
    W, H = koebe.read_mesh(bundled(CAT))
    cat = koebe.Mesh(W, H)
    uv = koebe.disk_map(cat).uv
    a, b = koebe.distortion(cat, uv=uv), koebe.distortion(W, H, uv)
    assert a.report == b.report and np.array_equal(a.qc_distortion, b.qc_distortion)
    bff = koebe.Bff(cat)
    assert np.array_equal(bff.flatten("disk").uv, koebe.Bff(W, H).flatten("disk").uv)
    assert bff.factorizations == koebe.Bff(W, H).factorizations


def test_a_mesh_holds_read_only_copies_converted_once():
    V, F = koebe.read_mesh(bundled(CAT))
    given_V = np.asfortranarray(V.astype(np.float32))
    given_F = F.astype(np.int32)
    mesh = koebe.Mesh(given_V, given_F)
    assert mesh.V.dtype == np.float64 and mesh.F.dtype == np.int64
    assert mesh.V.flags.c_contiguous and not mesh.V.flags.writeable and not mesh.F.flags.writeable
    before = koebe.disk_map(mesh).uv
    # The caller's arrays changed afterwards: the mesh, built from them before, is not.
    given_V[:] = 0.0
    given_F[:] = 0
    assert np.array_equal(koebe.disk_map(mesh).uv, before)
    assert np.array_equal(koebe.disk_map(V.astype(np.float32), F).uv, before)
    result = koebe.disk_map(mesh)
    assert result.V is mesh.V and result.F is mesh.F
    back = pickle.loads(pickle.dumps(mesh))
    assert np.array_equal(back.V, mesh.V) and np.array_equal(back.F, mesh.F)
    assert np.array_equal(koebe.disk_map(back).uv, before)
    assert repr(mesh) == f"Mesh({len(V)} vertices, {len(F)} faces)"


def test_a_mesh_is_checked_as_the_maps_check_arrays():
    V, F = koebe.read_mesh(bundled(CAT))
    bad = V.copy()
    bad[7, 1] = np.nan
    with pytest.raises(koebe.BadInputError, match="vertex 7"):
        koebe.Mesh(bad, F)
    with pytest.raises(koebe.BadInputError, match=f"face 3 refers to vertex {len(V)}"):
        broken = F.copy()
        broken[3, 2] = len(V)
        koebe.Mesh(V, broken)
    with pytest.raises(koebe.BadInputError, match="face 0 refers to vertex -1"):
        koebe.Mesh(V, np.vstack([[[-1, 0, 1]], F]))
    mesh = koebe.Mesh(V, F)
    with pytest.raises(koebe.BadInputError, match="not a Mesh and F"):
        koebe.disk_map(mesh, F)
    with pytest.raises(koebe.BadInputError, match="F is missing"):
        koebe.disk_map(V)
    with pytest.raises(koebe.BadInputError, match="uv is missing"):
        koebe.distortion(mesh)
    with pytest.raises(koebe.BadInputError, match="kind is missing"):
        koebe.slit_map(mesh)
    # A disk map of a sphere is refused on a Mesh as on its arrays.
    with pytest.raises(koebe.TopologyError):
        koebe.disk_map(koebe.Mesh(*koebe.read_mesh(bundled(BUNNY))))


def test_threads_share_one_mesh():
    V, F = koebe.read_mesh(bundled(CAT))
    mesh = koebe.Mesh(V, F)
    reference = koebe.disk_map(V, F, method="harmonic").uv
    for r in in_threads(lambda: koebe.disk_map(mesh, method="harmonic").uv):
        assert np.array_equal(r, reference)


def test_info_repair_remesh_and_quality_take_a_mesh():
    V, F = koebe.read_mesh(bundled("meshes/gc_cat_head.obj"))
    mesh = koebe.Mesh(V, F)
    assert koebe.info(mesh) == koebe.info(V, F)
    assert koebe.quality(mesh, reference_V=mesh) == koebe.quality(V, F, V, F)
    built, given = koebe.repair(mesh), koebe.repair(V, F)
    assert np.array_equal(built.V, given.V) and np.array_equal(built.F, given.F)
    assert built.report == given.report
    remeshed = koebe.remesh(mesh, target_vertices=200)
    assert np.array_equal(remeshed.F, koebe.remesh(V, F, target_vertices=200).F)
    with pytest.raises(koebe.BadInputError, match="not a Mesh and F"):
        koebe.info(mesh, F)
    with pytest.raises(koebe.BadInputError, match="F is missing"):
        koebe.quality(V)
