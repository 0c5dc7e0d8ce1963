#!/usr/bin/env python3
"""The Python package against the Rust call it makes, and against libigl and potpourri3d, on the
same meshes.

Usage: python3 python_binding.py [BINDING_REFERENCE] [--sizes 10000,100000,1000000] [--rounds 3]
       [--dir bench] [--clock wall|cpu]
BINDING_REFERENCE is the `binding_reference` program of koebe-bench (cargo build --release -p
koebe-bench); without it the Rust call is the same library calls compiled into the package
(`koebe._native._reference_disk_map`: the mesh read from the file, then `disk_map` and
`planar_distortion` timed in Rust), which compares one build and one process. Needs the `koebe`
package (pip install ./apps/koebe-python), libigl, potpourri3d and scipy.

Each round times, moments apart on the same file: the Rust call (`disk_map` and its distortion
measures, timed in Rust, on a mesh read before its clock starts), the Python call
`koebe.disk_map(V, F, method=...)` (the arrays already in memory, as a script has them: the call
checks them and builds the mesh), the Python call on a `koebe.Mesh` built before (as the Rust call
has its mesh), and the peers doing the same job: libigl's `igl.lscm` / `igl.harmonic`, and for the
harmonic map potpourri3d's cotan Laplacian solved by scipy with the same boundary on the circle
(potpourri3d has no parameterization of its own). The three koebe calls run in turn, in the
opposite order every other round, so that a drift of the machine's load falls on each alike. The
binding's overhead is a Python call over the Rust call of the same round, minus one; the table
gives medians over rounds. Prints a Markdown table.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import time

import numpy as np

import koebe


def wavy_grid(target_faces):
    """The height-field grid of koebe-bench (`wavy_grid`, faces in another order): z = 0.1 sin(2 pi x) cos(2 pi y)
    over the unit square, alternating diagonals."""
    n = max(2, round((target_faces / 2) ** 0.5))
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    V = np.column_stack([x.ravel(), y.ravel(), (0.1 * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)).ravel()])
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    a = (j * (n + 1) + i).ravel()
    b, c, d = a + 1, a + n + 2, a + n + 1
    even = ((i + j) % 2 == 0).ravel()
    F = np.concatenate([
        np.where(even[:, None], np.column_stack([a, b, c]), np.column_stack([a, b, d])),
        np.where(even[:, None], np.column_stack([a, c, d]), np.column_stack([b, c, d])),
    ])
    return V, F


CLOCK = time.perf_counter


def seconds(fn):
    start = CLOCK()
    fn()
    return CLOCK() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("reference", nargs="?")
    parser.add_argument("--sizes", default="10000,100000,1000000")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--dir", default="bench")
    parser.add_argument("--clock", choices=["wall", "cpu"], default="wall",
                        help="wall seconds, or the CPU seconds of every thread of the process "
                             "(time.process_time: on a loaded machine, the work of each call "
                             "without the time spent waiting for a core)")
    parser.add_argument("--no-peers", action="store_true",
                        help="time the koebe calls alone (the peers' columns say '-')")
    args = parser.parse_args()
    if args.reference and args.clock == "cpu":
        parser.error("--clock cpu times the Rust call inside the package; BINDING_REFERENCE has its own clock")
    global CLOCK
    CLOCK = time.process_time if args.clock == "cpu" else time.perf_counter
    import igl
    import potpourri3d as pp3d
    import scipy.sparse.linalg

    out = pathlib.Path(args.dir)
    out.mkdir(exist_ok=True)
    print("| faces | method | Rust call | Python call | overhead | Python, Mesh | overhead | libigl | "
          "potpourri3d + scipy |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    for size in [int(s) for s in args.sizes.split(",")]:
        V, F = wavy_grid(size)
        path = out / f"binding_grid_{len(F)}.ply"
        koebe.write_mesh(path, V, F)
        V, F = koebe.read_mesh(path)  # what the Rust program reads, bit for bit
        mesh = koebe.Mesh(V, F)
        b = igl.boundary_loop(F.astype(np.int64))
        pins = np.array([b[0], b[len(b) // 2]])
        pin_uv = np.array([[0.0, 0.0], [1.0, 0.0]])
        circle = igl.map_vertices_to_circle(V, b)
        interior = np.setdiff1d(np.arange(len(V)), b)

        def potpourri_harmonic():
            # The cotan Laplacian's interior block solved against the boundary on the circle.
            L = pp3d.cotan_laplacian(V, F).tocsr()
            rhs = -L[interior][:, b] @ circle
            uv = np.zeros((len(V), 2))
            uv[b] = circle
            uv[interior] = scipy.sparse.linalg.spsolve(L[interior][:, interior].tocsc(), rhs)
            return uv

        # The two harmonic peers solve one problem: their maps agree.
        if not args.no_peers:
            igl_uv = igl.harmonic(V, F, b, circle, 1)
            assert np.abs(potpourri_harmonic() - igl_uv).max() < 1e-6 * np.abs(igl_uv).max()
        peers = {
            "lscm": {"libigl": lambda: igl.lscm(V, F, pins, pin_uv)},
            "harmonic": {"libigl": lambda: igl.harmonic(V, F, b, circle, 1),
                         "potpourri3d": potpourri_harmonic},
        }
        if args.no_peers:
            peers = {}
        for method in ["lscm", "harmonic", "bff"]:
            times = {"rust": [], "python": [], "mesh": []}
            ratio = {"python": [], "mesh": []}
            peer = {name: [] for name in peers.get(method, {})}

            def rust_call():
                if args.reference:
                    run = subprocess.run([args.reference, str(path), method, "1"],
                                         capture_output=True, text=True, check=True)
                    return json.loads(run.stdout)["map_and_distortion"]
                clock = time.process_time if args.clock == "cpu" else None
                return koebe._native._reference_disk_map(str(path), method, clock=clock)

            calls = {
                "rust": rust_call,
                "python": lambda: seconds(lambda: koebe.disk_map(V, F, method=method)),
                "mesh": lambda: seconds(lambda: koebe.disk_map(mesh, method=method)),
            }
            for k in range(args.rounds):
                order = ["rust", "python", "mesh"]
                this_round = {name: calls[name]() for name in (order if k % 2 == 0 else order[::-1])}
                for name, t in this_round.items():
                    times[name].append(t)
                for name in ratio:
                    ratio[name].append(this_round[name] / this_round["rust"] - 1)
                for name, call in peers.get(method, {}).items():
                    peer[name].append(seconds(call))
            med = statistics.median
            cells = [f"{med(peer[n]):.3f} s" if n in peer else "-" for n in ("libigl", "potpourri3d")]
            print(f"| {len(F)} | {method} | {med(times['rust']):.3f} s | {med(times['python']):.3f} s | "
                  f"{100 * med(ratio['python']):+.1f}% | {med(times['mesh']):.3f} s | "
                  f"{100 * med(ratio['mesh']):+.1f}% | {cells[0]} | {cells[1]} |", flush=True)


if __name__ == "__main__":
    main()
