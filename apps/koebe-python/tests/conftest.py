"""Shared fixtures: the bundled meshes and the `koebe` command-line program the bindings are
compared with (the Rust call)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import koebe

REPO = Path(__file__).resolve().parents[3]
DATA = REPO / "data"


def in_threads(call, count: int = 4) -> list:
    """`call()` run by `count` threads at once; their results, in thread order."""
    results = [None] * count

    def run(k):
        results[k] = call()

    threads = [threading.Thread(target=run, args=(k,)) for k in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def ear_grid(n: int):
    """The n x n vertex grid of the integer lattice, each cell cut by the diagonal from its lower
    right to its upper left: the corner faces at vertices 0 and n * n - 1 are ears."""
    V = np.array([[i, j, 0.0] for j in range(n) for i in range(n)])
    F = []
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = i + n * j, i + 1 + n * j, i + 1 + n * (j + 1), i + n * (j + 1)
            F += [[a, b, d], [b, c, d]]
    return V, np.array(F)


def bundled(relative: str) -> Path:
    """A mesh of the repository's `data/` folder."""
    path = DATA / relative
    assert path.exists(), f"bundled mesh {path} is missing"
    return path


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `koebe` program: $KOEBE_CLI, else the workspace's debug or release build, else the one
    on PATH. Fails (never skips) when there is none: these tests exist to compare with it."""
    candidates = [os.environ.get("KOEBE_CLI")]
    candidates += [str(REPO / "target" / p / "koebe") for p in ("debug", "release")]
    candidates.append(shutil.which("koebe"))
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return Path(c)
    pytest.fail("no koebe program to compare with: build it (cargo build -p koebe-cli) or set KOEBE_CLI")


@pytest.fixture(scope="session")
def run_cli(cli, tmp_path_factory):
    """Runs `koebe COMMAND MESH ARGS -o out.csv --report out.json` and returns the CSV's (u, v)
    rows (printed with 17 digits after the point: exact) and the report."""

    def run(command: str, mesh: Path, *args: str, output: str = "out.csv"):
        out = tmp_path_factory.mktemp(command)
        result = subprocess.run(
            [str(cli), command, str(mesh), *args, "-o", str(out / output), "--report", str(out / "out.json")],
            capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        report = json.loads((out / "out.json").read_text())
        if output.endswith(".csv"):
            coords = np.loadtxt(out / output, delimiter=",", skiprows=1, ndmin=2)[:, 1:]
        else:
            coords = koebe.read_mesh(out / output)[0]
        return coords, report

    return run


def same_report(python_report: dict, cli_report: dict) -> None:
    """The reports agree in every key and value but the timing and the input's name."""
    a = {k: v for k, v in python_report.items() if k not in ("seconds", "input")}
    b = {k: v for k, v in cli_report.items() if k not in ("seconds", "input")}
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == b[key], key
    assert python_report["input"] is None
    assert isinstance(python_report["seconds"], float)
