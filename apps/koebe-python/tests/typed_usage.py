"""A script using the package as a user would, for `mypy --strict` (`.ci/python`): the stubs must
give every call a type, and the types must be the ones the calls return. Not a pytest module; it
runs too (`python typed_usage.py MESH`)."""

from __future__ import annotations

import sys
from typing import Any, Dict, List, Tuple

import numpy as np
import numpy.typing as npt

import koebe


def summary(path: str) -> Dict[str, Any]:
    V, F = koebe.read_mesh(path)
    V2, F2, details = koebe.read_mesh(path, return_info=True)
    assert details["format"] and len(V2) == len(V) and len(F2) == len(F)
    facts: Dict[str, Any] = koebe.info(V, F)
    seen: List[Tuple[str, float]] = []

    def progress(stage: str, fraction: float) -> None:
        seen.append((stage, fraction))

    disk: koebe.MapResult = koebe.disk_map(V, F, method="lscm", progress=progress)
    uv: npt.NDArray[np.float64] | None = disk.uv
    assert uv is not None
    rectangle = koebe.rectangle_map(V, F, corners="auto")
    measured: koebe.Distortion = koebe.distortion(V, F, uv)
    bff = koebe.Bff(V, F)
    mesh = koebe.Mesh(V, F)
    built_V: npt.NDArray[np.float64] = mesh.V
    assert len(built_V) == len(V)
    again: koebe.MapResult = koebe.disk_map(mesh, method="lscm")
    assert koebe.distortion(mesh, uv=again.uv).report == measured.report
    assert koebe.Bff(mesh).factorizations == bff.factorizations
    loop: npt.NDArray[np.int64] = bff.boundary_loop
    circle = bff.flatten(boundary="disk")
    inside = np.setdiff1d(np.arange(len(V)), loop)[::7][:3]
    reg: koebe.Registration = koebe.register(V, F, V, F, {int(v): int(v) for v in inside})
    back: npt.NDArray[np.float64] = koebe.resample_overlay(V, F, V[:, 0], reg)
    on_meshes: koebe.Registration = koebe.register(mesh, mesh, {int(v): int(v) for v in inside})
    assert np.array_equal(koebe.resample_overlay(mesh, V[:, 0], on_meshes), back)
    finer: koebe.RemeshResult = koebe.remesh(mesh, target_vertices=200, sampling="transport")
    try:
        koebe.sphere_map(V, F)
    except koebe.TopologyError as err:
        facts["sphere"] = str(err)
    except koebe.KoebeError:
        raise
    facts.update(
        lscm_flipped=disk.report["flipped_faces"],
        module=rectangle.report["module"],
        qc=measured.report["qc_distortion"],
        factorizations=bff.factorizations,
        circle=circle.report["method"],
        resampled=float(back.mean()),
        remeshed=len(finer.V),
        stages=len(seen),
    )
    return facts


def routing(positions: npt.NDArray[np.float64], links: List[Tuple[int, int]]) -> koebe.RouteEmbedding:
    """The array forms of the routing functions."""
    square = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    study: koebe.RouteStudy = koebe.route_simulate(square, nodes=300, holes=[square * 0.2 + 4.0])
    assert study.report["nodes"] == 300
    return koebe.route_embed(positions, links=links, names=[f"n{k}" for k in range(len(positions))])


def sphere(V: npt.ArrayLike, F: npt.ArrayLike) -> koebe.SphereRegistration:
    """The sphere overload of `register` returns a `SphereRegistration`."""
    return koebe.register(V, F, V, F, [[0, 0], [1, 1], [2, 2]], domain="sphere",
                          curves=[([3, 4], [3, 4])], feature=(np.zeros(5), np.zeros(5)))


if __name__ == "__main__":
    print(summary(sys.argv[1]))
