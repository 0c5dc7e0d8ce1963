//! Where tests find meshes.
//!
//! - [`bundled`]: files in the repository's `data/` folder, used by the default test run.
//! - [`extended`]: files in the directory named by the environment variable `KOEBE_DATA`, used by the
//!   extended suite (tests marked `#[ignore = "extended: needs KOEBE_DATA"]`, run with `--ignored`).
//!   A test that needs it fails with a clear message when it is missing; it never passes silently.

use std::path::PathBuf;

/// The repository's `data/` folder.
pub fn bundled_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// A file in the repository's `data/` folder, e.g. `bundled("meshes/gc_cat_head.obj")`.
///
/// Panics (failing the test) with the path if the file does not exist.
pub fn bundled(relative: &str) -> PathBuf {
    let path = bundled_dir().join(relative);
    assert!(
        path.exists(),
        "bundled test file {} is missing",
        path.display()
    );
    path
}

/// The extended data directory named by `KOEBE_DATA`.
///
/// Panics (failing the test) with an explanation if the variable is unset or not a directory.
pub fn extended_dir() -> PathBuf {
    let dir = std::env::var_os("KOEBE_DATA").unwrap_or_else(|| {
        panic!(
            "this test needs the extended data set: set KOEBE_DATA to its directory \
             (the folder holding INVENTORY.tsv)"
        )
    });
    let given = PathBuf::from(dir);
    // Cargo runs each test in its package's folder; a relative KOEBE_DATA is meant from wherever
    // the user typed it, which for `cargo test` is usually the workspace root.
    let from_root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(&given);
    let dir = if given.is_relative() && !given.is_dir() {
        from_root
    } else {
        given.clone()
    };
    assert!(
        dir.is_dir(),
        "KOEBE_DATA={} is not a directory",
        given.display()
    );
    dir
}

/// A file in the extended data directory, e.g. `extended("face/bff_face.obj")`.
///
/// Panics (failing the test) if `KOEBE_DATA` is unset or the file does not exist.
pub fn extended(relative: &str) -> PathBuf {
    let path = extended_dir().join(relative);
    assert!(
        path.exists(),
        "extended test file {} is missing",
        path.display()
    );
    path
}

/// Every bundled mesh file (recursively under `data/`), sorted, skipping text and license files.
pub fn bundled_meshes() -> Vec<PathBuf> {
    let mut out = Vec::new();
    collect(&bundled_dir(), &mut out);
    out.retain(|p| {
        let name = p.to_string_lossy().to_lowercase();
        !name.contains("licenses") && !name.ends_with(".txt") && !name.ends_with(".md")
    });
    out.sort();
    out
}

fn collect(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                collect(&p, out);
            } else {
                out.push(p);
            }
        }
    }
}
