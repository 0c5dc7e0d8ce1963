#!/usr/bin/env python3
"""The Python package against the Rust call it makes, and against libigl, on the same meshes.

Usage: python3 python_binding.py BINDING_REFERENCE [--sizes 10000,100000,1000000] [--rounds 3]
       [--dir bench]
BINDING_REFERENCE is the `binding_reference` program of koebe-bench (cargo build --release -p
koebe-bench). Needs the `koebe` package (pip install ./apps/koebe-python) and libigl.

Each round times, moments apart on the same file: the Rust call (`disk_map` and its distortion
measures, timed inside the program), the Python call `koebe.disk_map(V, F, method=...)` (the arrays
already in memory, as a script has them), and libigl's `igl.lscm` / `igl.harmonic` doing the same
job. The binding's overhead is the Python call over the Rust call, minus one, per round; the
table gives medians over rounds. Prints a Markdown table.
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


def seconds(fn):
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("reference")
    parser.add_argument("--sizes", default="10000,100000,1000000")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--dir", default="bench")
    args = parser.parse_args()
    import igl

    out = pathlib.Path(args.dir)
    out.mkdir(exist_ok=True)
    print("| faces | method | Rust call | Python call | overhead | libigl | libigl / Python |")
    print("|---:|---|---:|---:|---:|---:|---:|")
    for size in [int(s) for s in args.sizes.split(",")]:
        V, F = wavy_grid(size)
        path = out / f"binding_grid_{len(F)}.ply"
        koebe.write_mesh(path, V, F)
        V, F = koebe.read_mesh(path)  # what the Rust program reads, bit for bit
        b = igl.boundary_loop(F.astype(np.int64))
        pins = np.array([b[0], b[len(b) // 2]])
        pin_uv = np.array([[0.0, 0.0], [1.0, 0.0]])
        circle = igl.map_vertices_to_circle(V, b)
        peers = {
            "lscm": lambda: igl.lscm(V, F, pins, pin_uv),
            "harmonic": lambda: igl.harmonic(V, F, b, circle, 1),
        }
        for method in ["lscm", "harmonic", "bff"]:
            rust, python, peer, ratio = [], [], [], []
            for _ in range(args.rounds):
                run = subprocess.run([args.reference, str(path), method, "1"], capture_output=True, text=True, check=True)
                r = json.loads(run.stdout)["map_and_distortion"]
                p = seconds(lambda: koebe.disk_map(V, F, method=method))
                rust.append(r)
                python.append(p)
                ratio.append(p / r - 1)
                if method in peers:
                    peer.append(seconds(peers[method]))
            med = statistics.median
            peer_cells = (f"{med(peer):.3f} s | {med(peer) / med(python):.2f}" if peer else "- | -")
            print(f"| {len(F)} | {method} | {med(rust):.3f} s | {med(python):.3f} s | "
                  f"{100 * med(ratio):+.1f}% | {peer_cells} |", flush=True)


if __name__ == "__main__":
    main()
