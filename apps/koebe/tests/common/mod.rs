//! Helpers shared by the end-to-end tests of the `koebe` program.
// Each test binary compiles this module and uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn koebe(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_koebe"))
        .args(args)
        .output()
        .expect("the koebe binary runs")
}

pub fn succeed(args: &[&str]) -> String {
    let out = koebe(args);
    assert!(
        out.status.success(),
        "koebe {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs `args` expecting exit 1 with a one-line error; returns it.
pub fn fail(args: &[&str]) -> String {
    let out = koebe(args);
    assert_eq!(out.status.code(), Some(1), "koebe {args:?}");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    err
}

/// Runs `args` expecting exit 1 with a one-line error that names every one of `needles`;
/// returns the error.
pub fn fail_with(args: &[&str], needles: &[&str]) -> String {
    let err = fail(args);
    for needle in needles {
        assert!(
            err.contains(needle),
            "koebe {args:?}: no '{needle}' in {err}"
        );
    }
    err
}

/// `path` as a command-line argument (the tests' paths are UTF-8).
pub fn path_str(path: &Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}

/// Asserts that `report` holds a value other than `null` under each of `keys`.
pub fn assert_keys(report: &serde_json::Value, keys: &[&str]) {
    for key in keys {
        assert!(!report[key].is_null(), "report lacks {key}: {report}");
    }
}

/// Asserts that each of `keys` of `report` is a distortion summary: numbers under `mean`, `p95`
/// and `max`.
pub fn assert_summaries(report: &serde_json::Value, keys: &[&str]) {
    for key in keys {
        for s in ["mean", "p95", "max"] {
            assert!(
                report[key][s].is_number(),
                "report lacks {key}.{s}: {report}"
            );
        }
    }
}

pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// What one map command wrote for [`run_map`]: the map, its picture (written only when asked for)
/// and the parsed report.
pub struct MapRun {
    pub out: PathBuf,
    pub png: PathBuf,
    pub report: serde_json::Value,
}

/// Runs `koebe ARGS -o DIR/STEM.map.obj [--png DIR/STEM.png] --report DIR/STEM.json`, fails the
/// test unless it succeeds, and reads the report.
pub fn run_map(dir: &Path, stem: &str, args: &[&str], png: bool) -> MapRun {
    run_map_to(dir, stem, "map.obj", args, png)
}

/// [`run_map`] with the map written to `DIR/STEM.EXTENSION`.
pub fn run_map_to(dir: &Path, stem: &str, extension: &str, args: &[&str], png: bool) -> MapRun {
    let out = dir.join(format!("{stem}.{extension}"));
    let picture = dir.join(format!("{stem}.png"));
    let report = dir.join(format!("{stem}.json"));
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["-o", out.to_str().unwrap()]);
    if png {
        all.extend(["--png", picture.to_str().unwrap()]);
    }
    all.extend(["--report", report.to_str().unwrap()]);
    succeed(&all);
    MapRun {
        out,
        png: picture,
        report: read_json(&report),
    }
}

/// The numbers of the lines of an OBJ file that start with `tag` (`v`, `vt`), `N` to a line.
pub fn obj_rows<const N: usize>(path: &Path, tag: &str) -> Vec<[f64; N]> {
    let prefix = format!("{tag} ");
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix(&prefix))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            std::array::from_fn(|k| v[k])
        })
        .collect()
}

/// The `vt` lines of an OBJ file.
pub fn texture_coordinates(path: &Path) -> Vec<[f64; 2]> {
    obj_rows(path, "vt")
}

/// Writes a 3D mesh as OBJ to `dir/name` ([`write_obj`]) and returns the path.
pub fn obj_file(dir: &Path, name: &str, positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> PathBuf {
    let path = dir.join(name);
    write_obj(&path, positions, triangles);
    path
}

/// Writes a 3D mesh as OBJ (positions to the digits that read back to the same `f64`).
pub fn write_obj(path: &Path, positions: &[[f64; 3]], triangles: &[[u32; 3]]) {
    let mut text = String::new();
    for p in positions {
        text.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    for t in triangles {
        text.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
    }
    std::fs::write(path, text).unwrap();
}

/// Writes a planar mesh as OBJ (z = 0), each triangle counter-clockwise.
pub fn write_planar_obj(path: &Path, points: &[[f64; 2]], triangles: &[[u32; 3]]) {
    let mut text = String::new();
    for p in points {
        text.push_str(&format!("v {} {} 0\n", p[0], p[1]));
    }
    for t in triangles {
        let [a, b, c] = t.map(|v| points[v as usize]);
        let ccw = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0;
        let (i, j) = if ccw { (t[1], t[2]) } else { (t[2], t[1]) };
        text.push_str(&format!("f {} {} {}\n", t[0] + 1, i + 1, j + 1));
    }
    std::fs::write(path, text).unwrap();
}

/// A fresh scratch directory for the test `name` of this test binary, inside the build's own
/// scratch space (`target/tmp`), so test runs leave nothing in the system's temporary folder and
/// the files of a failed test stay there to be looked at.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{}-{name}", env!("CARGO_CRATE_NAME")));
    // Files of an earlier run must not pass for this run's output.
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
