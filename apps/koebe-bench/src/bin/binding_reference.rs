//! The Rust call that the Python package's `koebe.disk_map` makes, timed in Rust: the disk map
//! and its distortion measures, on a mesh read from a file (not timed).
//!
//! Usage: `binding_reference MESH METHOD [REPEAT]`; prints one JSON object with the median
//! seconds of the map (`map`) and of the map with its distortion measures (`map_and_distortion`).
//! `apps/koebe-bench/python_binding.py` runs it beside the Python call on the same file.

use anyhow::{bail, Context, Result};
use koebe_conformal::{disk_map, planar_distortion, DiskMethod, DiskOptions};
use koebe_mesh::io::read_mesh;
use std::time::Instant;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        bail!("usage: binding_reference MESH METHOD [REPEAT]");
    }
    let method = match args[2].as_str() {
        "tutte" => DiskMethod::Tutte,
        "harmonic" => DiskMethod::Harmonic,
        "lscm" => DiskMethod::Lscm,
        "scp" => DiskMethod::Scp,
        "bff" => DiskMethod::Bff,
        other => bail!("unknown method {other}"),
    };
    let repeat: usize = args.get(3).map_or(Ok(1), |r| r.parse()).context("REPEAT")?;
    let mesh = read_mesh(args[1].as_ref())?.mesh;
    let options = DiskOptions::new(method);
    let (mut map, mut both) = (Vec::new(), Vec::new());
    for _ in 0..repeat.max(1) {
        let start = Instant::now();
        let result = disk_map(&mesh, &options)?;
        let mapped = start.elapsed().as_secs_f64();
        std::hint::black_box(planar_distortion(&mesh, &result.uv)?.report);
        both.push(start.elapsed().as_secs_f64());
        map.push(mapped);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "{}",
        serde_json::json!({
            "faces": mesh.face_count(),
            "map": median(&mut map),
            "map_and_distortion": median(&mut both),
        })
    );
    Ok(())
}
