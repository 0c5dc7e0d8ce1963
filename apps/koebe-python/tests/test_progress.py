"""The `progress=` callable hears the library's own steps of every map of surfaces with several
boundary loops or with handles, and of the two sphere maps a sphere registration starts with; an
exception raised at one of those steps stops the call there."""

from __future__ import annotations

import numpy as np
import pytest

import koebe
from conftest import bundled

ANNULUS = "face/head_neck_annulus_generic_neutral_mesh.obj"
FACE_HOLES = "face/face_area_generic_neutral_mesh.obj.gz"
BOB = "meshes/gc_bob_small.ply"
EIGHT = "meshes/cfwen_eight.off"
BUNNY = "meshes/potpourri3d_bunny_small.ply"

# (map call, the library's stage it reports, its fractions in order).
STEPS = {
    "annulus": (lambda V, F, p: koebe.annulus_map(V, F, progress=p), ANNULUS,
                "annulus map", [0.0, 0.25, 0.5, 0.75, 1.0]),
    "circular slit": (lambda V, F, p: koebe.slit_map(V, F, kind="circular", progress=p), FACE_HOLES,
                      "circular slit map", [0.0, 0.25, 1 / 3, 5 / 12, 0.5, 0.75, 1.0]),
    "parallel slit": (lambda V, F, p: koebe.slit_map(V, F, kind="parallel", progress=p), FACE_HOLES,
                      "parallel slit map", [0.0, 0.25, 1 / 3, 5 / 12, 0.5, 0.75, 1.0]),
    "torus": (lambda V, F, p: koebe.torus_map(V, F, progress=p), BOB,
              "torus map", [0.0, 0.25, 0.5, 0.75, 1.0]),
    "hyperbolic": (lambda V, F, p: koebe.hyperbolic_map(V, F, progress=p), EIGHT,
                   "hyperbolic layout", [0.0, 0.5, 1.0]),
}


class Stop(Exception):
    pass


@pytest.mark.parametrize("name", sorted(STEPS))
def test_the_map_reports_its_steps_and_stops_when_the_callable_raises(name):
    call, relative, stage, fractions = STEPS[name]
    V, F = koebe.read_mesh(bundled(relative))
    seen = []
    result = call(V, F, lambda s, f: seen.append((s, f)))
    names = [s for s, _ in seen]
    assert names[0] == "map" and names[-2:] == ["measure", "done"]
    # The face with four loops has three inner ones: three projections of harmonic forms.
    assert [f for s, f in seen if s == stage] == pytest.approx(fractions, abs=1e-15)
    # The map's steps come before its measures.
    assert max(i for i, s in enumerate(names) if s == stage) < names.index("measure")

    calls = []

    def cancel(s, f):
        calls.append(s)
        if s == stage and f == 0.5:
            raise Stop(name)

    with pytest.raises(Stop, match=name):
        call(V, F, cancel)
    # Stopped half way through the map, and the next call is whole and the same.
    assert calls[-1] == stage and "measure" not in calls
    coordinates = result.uv if result.uv is not None else result.points
    again = call(V, F, None)
    assert np.array_equal(again.uv if again.uv is not None else again.points, coordinates)


def test_a_sphere_registration_reports_both_sphere_maps_and_stops_in_either():
    V, F = koebe.read_mesh(bundled(BUNNY))
    W = V * [1.0, 1.5, 2.5]
    landmarks = np.column_stack([[0, 100, 200, 300]] * 2)
    seen = []
    koebe.register(V, F, W, F, landmarks, domain="sphere",
                   progress=lambda s, f: seen.append((s, f)))
    # The source's and the target's sphere maps run side by side on the library's pool; each
    # reports its linear map (0, then 1) and its refinement, whichever thread runs it.
    linear = [f for s, f in seen if s == "linear sphere map"]
    assert sorted(linear) == [0.0, 0.0, 1.0, 1.0]
    refinement = [f for s, f in seen if s == "sphere refinement"]
    assert refinement.count(0.0) == 2
    names = [s for s, _ in seen]
    assert names.index("iteration") > max(i for i, s in enumerate(names) if s == "sphere refinement")

    # Stopped where the first of the two linear maps ends, then where the second one does (the
    # other map, running on, is waited for and the exception raised after).
    for stop_at in (1, 2):
        calls = []

        def cancel(s, f):
            calls.append((s, f))
            if (s, f) == ("linear sphere map", 1.0) and calls.count((s, f)) == stop_at:
                raise Stop("sphere map")

        with pytest.raises(Stop, match="sphere map"):
            koebe.register(V, F, W, F, landmarks, domain="sphere", progress=cancel)
        assert calls.count(("linear sphere map", 1.0)) >= stop_at
        assert "iteration" not in [s for s, _ in calls]
