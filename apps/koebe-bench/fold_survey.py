"""Fold survey: every map the CLI has, over every mesh below the given folders that it accepts.

Each mesh's topology (`koebe info --json`) picks its maps: a disk takes every disk method and
boundary, the rectangle and the cone flattenings; an annulus the annulus and tube maps and those
of several loops; several loops the circle domain and both slit maps; a closed genus-0 surface the
sphere map (each refinement) and the cone flattenings; a torus the torus map and the cone
flattenings; higher genus the hyperbolic map. Prints one tab-separated row per run: the mesh, the
command, the flipped and degenerate faces of the written map, its bijectivity certificate, the
fold repair's bad faces before and after, and the method the map fell back from (or the error).

    python3 apps/koebe-bench/fold_survey.py --koebe target/release/koebe data "$KOEBE_DATA"
"""

import argparse
import concurrent.futures
import json
import pathlib
import subprocess
import tempfile

MESH_ENDINGS = (".obj", ".off", ".ply", ".stl", ".gii", ".obj.gz", ".off.gz", ".ply.gz", ".gii.gz")

DISK = [
    ["disk", "--method", "tutte"],
    ["disk", "--method", "harmonic"],
    ["disk", "--method", "lscm"],
    ["disk", "--method", "scp"],
    ["disk", "--method", "bff"],
    ["disk", "--method", "bff", "--boundary", "disk"],
    ["disk", "--method", "bff", "--boundary", "rectangle"],
    ["disk", "--method", "area-preserving"],
    ["rectangle", "--corners", "auto"],
]
CONES = [["flatten", "--cones", "auto:8"], ["flatten", "--cones", "auto:8", "--method", "cetm"]]
LOOPS = [["circle-domain"], ["slit", "--kind", "circular"], ["slit", "--kind", "parallel"]]
ANNULUS = [["annulus"], ["rectangle", "--tube"]] + LOOPS
SPHERE = [["sphere", "--refine", r] for r in ("none", "conformal", "angles")] + CONES
TORUS = [["torus"]] + CONES
HIGHER_GENUS = [["hyperbolic"]]


def meshes(folder):
    """The mesh files below `folder`, sorted."""
    return sorted(
        p for p in pathlib.Path(folder).rglob("*") if p.is_file() and p.name.endswith(MESH_ENDINGS)
    )


def maps_for(info):
    """The commands for a mesh with the topology `info` (the JSON of `koebe info`)."""
    loops, genus = info.get("boundary_loops"), info.get("genus")
    if genus is None or info.get("components") != 1:
        return []
    if genus == 0:
        return {0: SPHERE, 1: DISK + CONES, 2: ANNULUS}.get(loops, LOOPS)
    if loops == 0:
        return TORUS if genus == 1 else HIGHER_GENUS
    return []


def run(koebe, mesh, command, folder, index):
    """Runs `command` on `mesh`; returns its report, or None and the last line of its error."""
    out = pathlib.Path(folder) / f"{index}.obj"
    report = pathlib.Path(folder) / f"{index}.json"
    done = subprocess.run(
        [koebe, command[0], str(mesh), *command[1:], "-o", str(out), "--report", str(report)],
        capture_output=True,
        text=True,
    )
    if done.returncode != 0:
        return None, (done.stderr.strip().splitlines() or ["exit status %d" % done.returncode])[-1]
    return json.loads(report.read_text()), None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--koebe", required=True, help="the koebe program")
    parser.add_argument("--jobs", type=int, default=2, help="runs at a time")
    parser.add_argument("folders", nargs="+")
    args = parser.parse_args()
    runs = []
    for folder in args.folders:
        for mesh in meshes(folder):
            shown = subprocess.run(
                [args.koebe, "info", str(mesh), "--json"], capture_output=True, text=True
            )
            try:
                info = json.loads(shown.stdout)
            except json.JSONDecodeError:
                continue  # not a mesh (a per-vertex overlay such as a curvature file)
            runs.extend((mesh, command) for command in maps_for(info))
    with tempfile.TemporaryDirectory() as folder, concurrent.futures.ThreadPoolExecutor(
        args.jobs
    ) as pool:
        results = pool.map(lambda k: run(args.koebe, *runs[k], folder, k), range(len(runs)))
        for (mesh, command), (report, error) in zip(runs, results):
            head = f"{mesh}\t{' '.join(command)}"
            if error is not None:
                print(f"{head}\terror\t{error}", flush=True)
                continue
            repair = report.get("fold_repair") or {}
            print(
                f"{head}\tflipped {report.get('flipped_faces')}\tdegenerate "
                f"{report.get('degenerate_faces')}\tbijective {report.get('bijective')}\trepair "
                f"{repair.get('bad_faces_before')} -> {repair.get('bad_faces_after')}\tfallback "
                f"{report.get('fallback_from')}",
                flush=True,
            )


if __name__ == "__main__":
    main()
