"""Whole process against whole process: `koebe disk MESH --method lscm` against a Python process that
reads the same file with libigl and calls `igl.lscm` (two boundary vertices half a loop apart pinned),
alternating, so that both see the same load. Prints each pair and the ratio of the medians.

    python3 apps/koebe-bench/whole_process.py target/release/koebe MESH.ply [PAIRS]

Needs numpy and libigl in the Python that runs it (the peer process is the same interpreter).
"""

import statistics
import subprocess
import sys
import tempfile
import time

PEER = """
import sys
import numpy as np
import igl
v, f = igl.read_triangle_mesh(sys.argv[1])
b = igl.boundary_loop(f)
pins = np.array([b[0], b[len(b) // 2]])
uv = igl.lscm(v, f, pins, np.array([[0.0, 0.0], [1.0, 0.0]]))
if isinstance(uv, tuple):
    uv = uv[0]
assert uv.shape == (v.shape[0], 2), uv.shape
"""


def timed(command):
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    koebe, mesh = sys.argv[1], sys.argv[2]
    pairs = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    ours, theirs = [], []
    with tempfile.TemporaryDirectory() as scratch:
        out = f"{scratch}/lscm.ply"
        for k in range(pairs):
            ours.append(timed([koebe, "disk", mesh, "--method", "lscm", "-o", out]))
            theirs.append(timed([sys.executable, "-c", PEER, mesh]))
            print(f"pair {k + 1}: koebe {ours[-1]:.2f} s, libigl {theirs[-1]:.2f} s, "
                  f"{theirs[-1] / ours[-1]:.1f}x")
    a, b = statistics.median(ours), statistics.median(theirs)
    print(f"median: koebe {a:.2f} s, libigl {b:.2f} s, libigl / koebe {b / a:.1f}x")


if __name__ == "__main__":
    main()
