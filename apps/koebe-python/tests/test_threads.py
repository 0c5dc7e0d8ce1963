"""The GIL is released during maps, results pickle, and progress reaches the callable."""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pytest

import koebe
from conftest import bundled, in_threads


def grid_disk(n: int):
    """An n by n grid of the unit square, bent into a bowl (z = x^2 + y^2), 2 (n-1)^2 faces."""
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    V = np.column_stack([x.ravel(), y.ravel(), (x**2 + y**2).ravel()])
    i = np.arange(n - 1)
    a = (i[:, None] * n + i[None, :]).ravel()
    F = np.concatenate([np.column_stack([a, a + 1, a + n + 1]), np.column_stack([a, a + n + 1, a + n])])
    return V, F


def test_a_python_thread_runs_during_a_map():
    V, F = grid_disk(300)  # 178k faces
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    try:
        seen = []

        def progress(stage, fraction):
            seen.append((stage, counter[0]))

        result = koebe.disk_map(V, F, method="bff", boundary="disk", progress=progress)
    finally:
        stop.set()
        worker.join()
    stages = dict(seen)
    # Between the start of the map and the end of its solves, the other thread kept counting.
    names = [s for s, _ in seen]
    assert names[0] == "map" and names[-2:] == ["measure", "done"]
    assert "bff factorization" in names
    assert stages["measure"] - stages["map"] > 1000, seen
    # BFF onto the unit disk splits the square's corner ears first: the result is the split mesh,
    # the input's vertices first.
    assert len(result.V) > len(V) and np.array_equal(result.V[: len(V)], V)
    assert result.uv.shape == (len(result.V), 2) and np.isfinite(result.uv).all()


def test_maps_run_in_parallel_threads_with_the_same_answer():
    V, F = grid_disk(60)
    reference = koebe.disk_map(V, F).uv
    for r in in_threads(lambda: koebe.disk_map(V, F).uv):
        assert np.array_equal(r, reference)


def test_a_progress_callable_that_raises_stops_the_call():
    V, F = grid_disk(20)

    class Stop(Exception):
        pass

    def cancel(stage, fraction):
        if stage == "measure":
            raise Stop(stage)

    with pytest.raises(Stop):
        koebe.disk_map(V, F, progress=cancel)


def stages_of(call):
    """The reports a call makes: (stage, fraction) in order."""
    seen = []
    result = call(lambda stage, fraction: seen.append((stage, fraction)))
    return result, seen


def test_progress_hears_the_library_steps_with_growing_fractions():
    V, F = koebe.read_mesh(bundled("meshes/potpourri3d_bunny_small.ply"))
    result, seen = stages_of(lambda p: koebe.sphere_map(V, F, progress=p))
    names = [s for s, _ in seen]
    assert names[0] == "map" and names[-2:] == ["measure", "done"]
    inside = seen[1:-2]
    # The library's own steps, in order: the linear map, then the refinement's iterations.
    assert [s for s, _ in inside][:2] == ["linear sphere map"] * 2
    refinement = [f for s, f in inside if s == "sphere refinement"]
    assert len(refinement) == result.report["iterations"] + 1 >= 4
    assert refinement == sorted(refinement) and refinement[0] == 0.0 and refinement[-1] > 0.0
    assert all(0.0 <= f <= 1.0 for _, f in seen)
    # A Newton flow reports its convergence: growing to 1 at the tolerance.
    C, G = koebe.read_mesh(bundled("meshes/gc_cat_head.obj"))
    flat, seen = stages_of(lambda p: koebe.flatten(C, G, progress=p))
    newton = [f for s, f in seen if s == "cetm newton"]
    assert len(newton) == flat.report["iterations"] >= 1
    assert newton == sorted(newton) and newton[-1] == 1.0


def test_raising_inside_the_library_cancels_cleanly():
    V, F = koebe.read_mesh(bundled("meshes/potpourri3d_bunny_small.ply"))
    reference = koebe.sphere_map(V, F).points

    class Stop(Exception):
        pass

    calls = []

    def cancel(stage, fraction):
        calls.append(stage)
        if stage == "sphere refinement" and calls.count(stage) == 3:
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        koebe.sphere_map(V, F, progress=cancel)
    # Stopped at the third iteration, not after the map; the next call is whole and the same.
    assert calls[-1] == "sphere refinement" and "measure" not in calls
    assert np.array_equal(koebe.sphere_map(V, F).points, reference)
    # From a thread of the library's pool too, and for a registration's QC iterations.
    def stop_on_iteration(stage, fraction):
        if stage == "iteration":
            raise Stop(stage)

    C, G = koebe.read_mesh(bundled("face/cfwen_face.off"))
    with pytest.raises(Stop, match="iteration"):
        koebe.register(C, G, C, G, {100: 100, 250: 250, 400: 400, 520: 520},
                       progress=stop_on_iteration)


def test_results_pickle():
    V, F = grid_disk(20)
    for result in (koebe.disk_map(V, F), koebe.rectangle_map(V, F, corners=[0, 19, 399, 380])):
        back = pickle.loads(pickle.dumps(result))
        assert np.array_equal(back.uv, result.uv)
        assert np.array_equal(back.F, result.F)
        assert back.report == result.report
    measured = pickle.loads(pickle.dumps(koebe.distortion(V, F, V[:, :2])))
    assert measured.report["flipped_faces"] == 0
