"""The curvature flows, `flatten` and `ricci_flow`: the same layout, to the bit, and the same
report as `koebe flatten` and `koebe ricci` with the same options."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled, same_report
from test_maps import BUNNY, CAT, EIGHT, bitwise, mesh

HEMISPHERE = "meshes/bff_hemisphere.obj"  # disk


def test_flatten_matches_the_cli(run_cli, tmp_path):
    V, F = mesh(HEMISPHERE)
    result = koebe.flatten(V, F, cones="auto:4")
    uv, report = run_cli("flatten", bundled(HEMISPHERE), "--cones", "auto:4")
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert result.report["method"] == "bff-cones-auto"
    assert len(result.report["cones"]) == 4
    # The layout is on the input cut through the cones.
    assert result.V.shape[0] == len(result.uv) == report["output_vertices"]
    assert np.array_equal(result.V, V[result.original_vertex])

    # The same cones given directly, and in the CLI's file: the same flattening.
    cones = {c["vertex"]: c["curvature"] for c in result.report["cones"]}
    path = tmp_path / "cones.txt"
    path.write_text("".join(f"{v} {k!r}\n" for v, k in cones.items()))
    uv, report = run_cli("flatten", bundled(HEMISPHERE), "--cones", str(path))
    for given in (cones, path, str(path), np.array(list(cones.items()))):
        again = koebe.flatten(V, F, cones=given)
        bitwise(again.uv, uv)
        same_report(again.report, report)

    # No cones: the disk flattened with its boundary free.
    V, F = mesh(CAT)
    plain = koebe.flatten(V, F)
    uv, report = run_cli("flatten", bundled(CAT))
    bitwise(plain.uv, uv)
    same_report(plain.report, report)
    assert plain.report["cone_placement"] == "none"


@pytest.mark.parametrize("flow", ["yamabe", "packing"])
def test_ricci_flat_matches_the_cli(run_cli, flow):
    V, F = mesh(CAT)
    result = koebe.ricci_flow(V, F, target="flat", flow=flow)
    uv, report = run_cli("ricci", bundled(CAT), "--target", "flat", "--flow", flow)
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert result.report["flow"] == flow
    assert result.report["curvature_residual"] < 1e-10


def test_ricci_sphere_and_hyperbolic_match_the_cli(run_cli):
    V, F = mesh(BUNNY)
    result = koebe.ricci_flow(V, F, target="sphere")
    points, report = run_cli("ricci", bundled(BUNNY), "--target", "sphere", output="sphere.obj")
    bitwise(result.points, points)
    same_report(result.report, report)
    assert result.uv is None
    assert np.allclose(np.linalg.norm(result.points, axis=1), 1.0)

    V, F = mesh(EIGHT)
    result = koebe.ricci_flow(V, F, target="hyperbolic")
    uv, report = run_cli("ricci", bundled(EIGHT), "--target", "hyperbolic")
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert np.all(np.linalg.norm(result.uv, axis=1) < 1.0)


def test_ricci_curvatures_as_an_array_are_the_cli_file(run_cli, tmp_path):
    V, F = mesh(CAT)
    # Flat inside, the boundary turning evenly: Gauss-Bonnet's 2 pi spread over the loop.
    loop = koebe.Bff(V, F).boundary_loop
    k = np.zeros(len(V))
    k[loop] = 2 * np.pi / len(loop)
    path = tmp_path / "k.txt"
    path.write_text("".join(f"{float(x)!r}\n" for x in k))
    uv, report = run_cli("ricci", bundled(CAT), "--target", str(path))
    result = koebe.ricci_flow(V, F, target=k)
    bitwise(result.uv, uv)
    same_report(result.report, report)
    assert result.report["target"] == "file"


def test_flow_errors_name_the_problem():
    V, F = mesh(EIGHT)
    with pytest.raises(koebe.TopologyError, match="genus 2"):
        koebe.flatten(V, F)
    with pytest.raises(koebe.TopologyError, match="--target flat needs"):
        koebe.ricci_flow(V, F, target="flat")
    V, F = mesh(BUNNY)
    with pytest.raises(koebe.BadInputError, match="cones are needed"):
        koebe.flatten(V, F)
    with pytest.raises(koebe.BadInputError, match="auto:N with N >= 1"):
        koebe.flatten(V, F, cones="auto:0")
    with pytest.raises(koebe.BadInputError, match="out of range"):
        koebe.flatten(V, F, cones={len(V) + 5: 0.5})
    with pytest.raises(koebe.BadInputError, match="curvatures has 3 values"):
        koebe.ricci_flow(V, F, target=[0.0, 0.0, 0.0])
    with pytest.raises(koebe.BadInputError, match="unknown flow"):
        koebe.ricci_flow(V, F, target="sphere", flow="heat")
    with pytest.raises(koebe.BadInputError, match="Euclidean and hyperbolic backgrounds"):
        koebe.ricci_flow(V, F, target="sphere", flow="packing")
