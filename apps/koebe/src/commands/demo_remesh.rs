//! The demo's remeshing section: bundled meshes remeshed on their conformal domains (a face scan,
//! a closed genus-0 surface through two hemispheres of its sphere map, a torus through its cut
//! graph), each written with a picture of input and output side by side (faces coloured by their
//! smallest angle), its quality report and a row of a table of its own (`remesh/summary.md`).

use crate::commands::demo::Section;
use crate::commands::quality::quality_json;
use crate::commands::remesh::side_by_side;
use crate::output::write_json;
use anyhow::{Context, Result};
use koebe_mesh::io::{read_mesh_from_bytes, write_mesh, MeshFormat, WriteOptions};
use koebe_remesh::{mesh_quality, remesh_surface, RemeshOptions, TargetSize};
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// A bundled mesh, its target vertex count and its curvature adaptivity.
type Case = (&'static str, &'static [u8], MeshFormat, usize, f64);

const CASES: &[Case] = &[
    (
        "bff_face",
        include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/face/bff_face.obj.gz"
        )),
        MeshFormat::Obj,
        5000,
        4.0,
    ),
    (
        "c3d_spot",
        include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/meshes/c3d_spot.obj.gz"
        )),
        MeshFormat::Obj,
        3000,
        0.0,
    ),
    (
        "odedstein_torus",
        include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/meshes/odedstein_torus.obj"
        )),
        MeshFormat::Obj,
        2000,
        0.0,
    ),
];

/// Remeshes every case into `out/remesh/`; returns the section's table (Markdown), also written
/// as `remesh/summary.md`.
pub fn run(out: &Path) -> Result<String> {
    let mut section = Section::open(
        out,
        "remesh",
        "| mesh | input vertices | vertices | seconds | min angle (deg) | below 30 deg | Q mean | Hausdorff (% diag) | flipped | genus | boundary loops |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    )?;
    let dir = section.dir.clone();
    for &(name, bytes, format, target, adaptive) in CASES {
        let input = read_mesh_from_bytes(bytes, format)
            .with_context(|| format!("bundled mesh {name}"))?
            .mesh;
        let options = RemeshOptions::new(TargetSize::Vertices(target)).with_adaptive(adaptive);
        let start = Instant::now();
        let remeshed =
            remesh_surface(&input, &options).with_context(|| format!("cannot remesh {name}"))?;
        let seconds = start.elapsed().as_secs_f64();
        let quality = mesh_quality(&remeshed.mesh, Some(&input))?;
        let mesh_path = dir.join(format!("{name}.remesh.obj"));
        write_mesh(&mesh_path, &remeshed.mesh, &WriteOptions::default())
            .with_context(|| format!("cannot write {}", mesh_path.display()))?;
        side_by_side(
            &dir.join(format!("{name}.remesh.png")),
            &input,
            &remeshed.mesh,
        )?;
        let mut report = quality_json(&quality);
        report["seconds"] = json!(seconds);
        report["remesh"] = serde_json::to_value(&remeshed.report)?;
        write_json(&dir.join(format!("{name}.remesh.json")), &report)?;
        let _ = writeln!(
            section.table,
            "| {name} | {} | {} | {seconds:.3} | {:.1} | {:.2}% | {:.3} | {:.3} | {} | {} | {} |",
            input.vertex_count(),
            quality.vertices,
            quality.min_angle_deg,
            100.0 * quality.share_below_30,
            quality.q_mean,
            quality.hausdorff_percent.unwrap_or(f64::NAN),
            quality.flipped_faces.unwrap_or(0),
            quality
                .genus
                .map_or_else(|| "-".to_string(), |g| g.to_string()),
            quality.boundary_loops,
        );
        eprint!(".");
    }
    section.finish()
}
