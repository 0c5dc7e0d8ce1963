"""The GIL is released during maps, results pickle, and progress reaches the callable."""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pytest

import koebe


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
    assert [s for s, _ in seen] == ["map", "measure", "done"]
    assert stages["measure"] - stages["map"] > 1000, seen
    assert result.uv.shape == (len(V), 2) and np.isfinite(result.uv).all()


def test_maps_run_in_parallel_threads_with_the_same_answer():
    V, F = grid_disk(60)
    reference = koebe.disk_map(V, F).uv
    results = [None] * 4

    def run(k):
        results[k] = koebe.disk_map(V, F).uv

    threads = [threading.Thread(target=run, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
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


def test_results_pickle():
    V, F = grid_disk(20)
    for result in (koebe.disk_map(V, F), koebe.rectangle_map(V, F, corners=[0, 19, 399, 380])):
        back = pickle.loads(pickle.dumps(result))
        assert np.array_equal(back.uv, result.uv)
        assert np.array_equal(back.F, result.F)
        assert back.report == result.report
    measured = pickle.loads(pickle.dumps(koebe.distortion(V, F, V[:, :2])))
    assert measured.report["flipped_faces"] == 0
