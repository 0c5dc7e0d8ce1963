"""Bad arrays and options: a KoebeError (the right subclass, a message naming what is wrong) or a
correct answer, never a crash."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled


@pytest.fixture(scope="module")
def cat():
    return koebe.read_mesh(bundled("meshes/gc_cat_head.obj"))


def test_exception_hierarchy():
    assert issubclass(koebe.KoebeError, ValueError)
    assert issubclass(koebe.BadInputError, koebe.KoebeError)
    assert issubclass(koebe.TopologyError, koebe.KoebeError)
    assert not issubclass(koebe.TopologyError, koebe.BadInputError)


@pytest.mark.parametrize(
    "V_of, F_of, message",
    [
        (lambda V: V[:, :1], lambda F: F, "V must have shape"),
        (lambda V: V.ravel(), lambda F: F, "V must have shape"),
        (lambda V: V, lambda F: F[:, :2], "F must have shape"),
        (lambda V: V, lambda F: F.ravel(), "F must have shape"),
        (lambda V: V, lambda F: np.where(F == F.max(), len(F) * 10, F), "refers to vertex"),
        (lambda V: V, lambda F: np.where(F == 0, -1, F), "refers to vertex -1"),
        (lambda V: V, lambda F: F + 0.5, "integer vertex indices"),
        (lambda V: V.astype(complex), lambda F: F, "real numbers"),
        (lambda V: np.array([["a", "b", "c"]] * len(V)), lambda F: F, "real numbers"),
        (lambda V: V, lambda F: F.astype(np.uint64) + np.uint64(2**63), "too large"),
    ],
)
def test_bad_arrays_are_bad_input(cat, V_of, F_of, message):
    V, F = cat
    for call in (koebe.disk_map, koebe.info):
        with pytest.raises(koebe.BadInputError, match=message):
            call(V_of(V), F_of(F))


def test_out_of_range_names_the_face(cat):
    V, F = cat
    F = F.copy()
    F[7, 1] = 10_000
    with pytest.raises(koebe.BadInputError, match=r"^face 7 refers to vertex 10000, but the mesh has only 131 vertices$"):
        koebe.disk_map(V, F)


def test_nan_names_the_vertex(cat):
    V, F = cat
    V = V.copy()
    V[5, 2] = np.nan
    with pytest.raises(koebe.BadInputError, match="vertex 5 has a non-finite coordinate"):
        koebe.disk_map(V, F)
    V[5, 2] = np.inf
    with pytest.raises(koebe.BadInputError, match="vertex 5"):
        koebe.Bff(V, F)
    # info reports the mesh as it is.
    assert koebe.info(V, F)["vertices"] == len(V)


def test_empty_meshes_fail_cleanly(cat):
    V, F = cat
    empty_F = np.zeros((0, 3), dtype=np.int64)
    for call in (koebe.disk_map, koebe.sphere_map, koebe.torus_map, koebe.hyperbolic_map, koebe.annulus_map):
        with pytest.raises(koebe.KoebeError):
            call(V, empty_F)
        with pytest.raises(koebe.KoebeError):
            call(np.zeros((0, 3)), empty_F)
    assert koebe.info(np.zeros((0, 3)), empty_F)["faces"] == 0


def test_other_dtypes_and_orders_give_the_same_map(cat):
    V, F = cat
    reference = koebe.disk_map(V, F).uv
    assert np.array_equal(koebe.disk_map(np.asfortranarray(V), np.asfortranarray(F)).uv, reference)
    assert np.array_equal(koebe.disk_map(V.copy()[:, [2, 1, 0]][:, ::-1], F[:, ::-1][:, ::-1]).uv, reference)
    for dtype in (np.int32, np.uint32, np.int16, np.float64):
        assert np.array_equal(koebe.disk_map(V, F.astype(dtype)).uv, reference)
    assert np.array_equal(koebe.disk_map(V.tolist(), F.tolist()).uv, reference)
    # float32 vertices: converted once, the map of the rounded positions.
    V32 = V.astype(np.float32)
    assert np.array_equal(koebe.disk_map(V32, F).uv, koebe.disk_map(V32.astype(np.float64), F).uv)
    # A strided view.
    wide = np.zeros((len(V), 6))
    wide[:, ::2] = V
    assert np.array_equal(koebe.disk_map(wide[:, ::2], F).uv, reference)


def test_wrong_topology_is_a_topology_error(cat):
    V, F = cat
    with pytest.raises(koebe.TopologyError, match="needs"):
        koebe.sphere_map(V, F)
    with pytest.raises(koebe.TopologyError, match="genus"):
        koebe.torus_map(V, F)
    T, G = koebe.read_mesh(bundled("meshes/gc_bob_small.ply"))
    with pytest.raises(koebe.TopologyError, match=r"^disk map needs .*; this mesh has genus 1"):
        koebe.disk_map(T, G)
    with pytest.raises(koebe.TopologyError):
        koebe.Bff(T, G)


def test_bad_options_are_bad_input(cat):
    V, F = cat
    with pytest.raises(koebe.BadInputError, match="unknown method 'conformal'"):
        koebe.disk_map(V, F, method="conformal")
    with pytest.raises(koebe.BadInputError, match="does not support"):
        koebe.disk_map(V, F, method="lscm", boundary="disk")
    with pytest.raises(koebe.BadInputError, match="unknown boundary"):
        koebe.disk_map(V, F, boundary="square")
    loop = koebe.Bff(V, F).boundary_loop.tolist()
    with pytest.raises(koebe.BadInputError, match="sum to"):
        koebe.disk_map(V, F, boundary="angles", angles={loop[0]: 90.0})
    interior = sorted(set(range(len(V))) - set(loop))[0]
    with pytest.raises(koebe.BadInputError, match=f"vertex {interior} cannot be used"):
        koebe.disk_map(V, F, boundary="angles", angles={interior: 360.0})
    with pytest.raises(koebe.BadInputError, match="four vertex indices"):
        koebe.rectangle_map(V, F, corners=[0, 1, 2])
    with pytest.raises(koebe.BadInputError, match="kind"):
        koebe.slit_map(V, F, kind="diagonal")
    with pytest.raises(koebe.BadInputError, match="refine"):
        koebe.sphere_map(V, F, refine="best")
    with pytest.raises(koebe.BadInputError, match="weld_tolerance"):
        koebe.repair(V, F, weld_tolerance=float("nan"))


def test_zero_area_faces_are_mollified(cat):
    # Face 3 collapsed to a point: the disk map mollifies the edge lengths (Sharp and Crane 2020)
    # instead of refusing the mesh, and says so in its report; the map stays bijective.
    V, F = cat
    flat = V.copy()
    flat[F[3]] = flat[F[3][0]]
    result = koebe.disk_map(flat, F)
    assert np.isfinite(result.uv).all()
    report = result.report
    assert report["zero_area_faces"] >= 1
    assert report["mollified_faces"] >= report["zero_area_faces"]
    assert 0.0 < report["mollification"] < 1e-3
    assert report["bijective"] and report["flipped_faces"] == 0


@pytest.mark.parametrize("V", [np.full((3, 3), 0.5), [[0.0, 0, 0], [1, 1, 0], [2, 2, 0]]],
                         ids=["point", "line"])
def test_a_disk_without_area_is_refused(V):
    # Three corners at one point leave mollification no margin; three on a line leave the mesh no
    # area of its own to measure a map's distortion against. Every disk method refuses both, as
    # the command line does, instead of a non-finite coordinate or a NaN distortion.
    F = [[0, 1, 2]]
    message = "face 0 has zero area"
    for method in ["tutte", "harmonic", "lscm", "scp", "bff"]:
        with pytest.raises(koebe.BadInputError, match=message):
            koebe.disk_map(V, F, method=method)
    with pytest.raises(koebe.BadInputError, match=message):
        koebe.disk_map(V, F, boundary="disk")
    with pytest.raises(koebe.BadInputError, match=message):
        koebe.Bff(V, F)


def test_missing_and_bad_files():
    with pytest.raises(koebe.KoebeError, match="no_such_mesh.obj"):
        koebe.read_mesh("no_such_mesh.obj")
    with pytest.raises(koebe.BadInputError, match="format"):
        koebe.read_mesh(bundled("README.md"))
