#!/usr/bin/env python3
"""Remeshing against its peers on one input, in one run.

    python3 apps/koebe-bench/remesh_peers.py KOEBE INPUT TARGET_VERTICES OUT_DIR [KOEBE_OPTION ...]

Runs `koebe remesh INPUT --target-vertices N` (with any further options given, such as
`--max-deviation 0.15`), pymeshlab's isotropic explicit remeshing, gpytoolbox's `remesh_botsch`
and, when its Python bindings are installed (`pip install cgal`), CGAL's isotropic remeshing, the
peers at the edge length that N vertices give on the input's area (equilateral faces, about 2N of
them: h = sqrt(2 A / (sqrt(3) N))). Times each (wall clock, the remeshing call alone for the
peers; for Koebe the whole `koebe remesh` process including reading, writing and its own
measures, and in a second row the remeshing alone as its report gives it), writes each result and
measures all of them with the same code, `koebe quality OUT --compare INPUT --json`. Prints a
Markdown table.

Needs numpy, gpytoolbox and pymeshlab (`pip install numpy gpytoolbox pymeshlab`); CGAL is
optional.
"""

import json
import math
import subprocess
import sys
import time
from pathlib import Path

import gpytoolbox
import numpy as np
import pymeshlab


def area(v, f):
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()


def write_obj(path, v, f):
    with open(path, "w") as out:
        for p in v:
            out.write(f"v {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        for t in f:
            out.write(f"f {t[0] + 1} {t[1] + 1} {t[2] + 1}\n")


def quality(koebe, mesh, reference):
    text = subprocess.run(
        [koebe, "quality", str(mesh), "--compare", str(reference), "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(text)


def main():
    koebe, source, target, out_dir = sys.argv[1], Path(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
    koebe_options = sys.argv[5:]
    out_dir.mkdir(parents=True, exist_ok=True)
    reader = pymeshlab.MeshSet()
    reader.load_new_mesh(str(source))
    v, f = reader.current_mesh().vertex_matrix(), reader.current_mesh().face_matrix()
    v = np.asarray(v, dtype=np.float64)
    f = np.asarray(f, dtype=np.int32)
    h = math.sqrt(2.0 * area(v, f) / (math.sqrt(3.0) * target))
    rows = []

    out = out_dir / "koebe.obj"
    report = out_dir / "koebe.json"
    start = time.perf_counter()
    subprocess.run(
        [koebe, "remesh", str(source), "--target-vertices", str(target), "-o", str(out), "--report", str(report)]
        + koebe_options,
        check=True,
        capture_output=True,
    )
    name = " ".join(["koebe remesh"] + koebe_options)
    rows.append((f"{name} (whole process)", time.perf_counter() - start, out))
    rows.append((f"{name} (remeshing alone)", json.loads(report.read_text())["seconds"], out))

    start = time.perf_counter()
    gv, gf = gpytoolbox.remesh_botsch(v, f, i=10, h=h, project=True)
    seconds = time.perf_counter() - start
    out = out_dir / "botsch.obj"
    write_obj(out, gv, gf)
    rows.append(("gpytoolbox remesh_botsch (10 iterations)", seconds, out))

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(v, f))
    start = time.perf_counter()
    ms.meshing_isotropic_explicit_remeshing(iterations=10, targetlen=pymeshlab.PureValue(h))
    seconds = time.perf_counter() - start
    m = ms.current_mesh()
    out = out_dir / "pymeshlab.obj"
    write_obj(out, m.vertex_matrix(), m.face_matrix())
    rows.append(("pymeshlab isotropic explicit (10 iterations)", seconds, out))

    try:
        from CGAL import CGAL_Polygon_mesh_processing
        from CGAL.CGAL_Polyhedron_3 import Polyhedron_3
    except ImportError:
        Polyhedron_3 = None
    if Polyhedron_3 is not None:
        off = out_dir / "input.off"
        with open(off, "w") as handle:
            handle.write(f"OFF\n{len(v)} {len(f)} 0\n")
            for p in v:
                handle.write(f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
            for t in f:
                handle.write(f"3 {t[0]} {t[1]} {t[2]}\n")
        polyhedron = Polyhedron_3(str(off))
        start = time.perf_counter()
        CGAL_Polygon_mesh_processing.isotropic_remeshing(list(polyhedron.facets()), h, polyhedron, 10)
        seconds = time.perf_counter() - start
        out = out_dir / "cgal.off"
        polyhedron.write_to_file(str(out))
        rows.append(("CGAL isotropic_remeshing (10 iterations)", seconds, out))

    print(f"input {source.name}: {len(v)} vertices, {len(f)} faces; target {target} vertices, h = {h:.6g}")
    print()
    print("| method | seconds | vertices | min angle | below 30 deg | Q mean | valence 6 | Hausdorff (% diag) | normal dev. (deg) | flipped |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, seconds, path in rows:
        q = quality(koebe, path, source)
        print(
            f"| {name} | {seconds:.2f} | {q['vertices']} | {q['min_angle_deg']:.1f} | "
            f"{100 * q['share_below_30']:.2f}% | {q['q_mean']:.3f} | {100 * q['valence6_share']:.1f}% | "
            f"{q['hausdorff_percent']:.3f} | {q['normal_deviation_deg']:.2f} | {q['flipped_faces']} |"
        )


if __name__ == "__main__":
    main()
