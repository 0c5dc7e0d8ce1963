//! `koebe demo`: the main job on the bundled meshes, with no arguments.
//!
//! Maps every bundled disk with every disk method (and BFF onto a rectangle with four right-angle
//! corners), maps the bundled closed genus-0 surfaces onto the sphere, and writes the maps, pictures
//! and JSON reports under the output folder (default `./koebe-demo/`), with a summary table printed
//! and saved as `summary.md`. The meshes are compiled into the program, so it runs anywhere.

use crate::commands::disk::{map_disk, method_name, Method, Outputs};
use crate::commands::sphere::{map_sphere, refine_name, Center, Refine, SphereOutputs};
use anyhow::{Context, Result};
use koebe_conformal::{DiskBoundary, DistortionReport};
use koebe_mesh::io::{read_mesh_from_bytes, MeshFormat};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Folder for the results (created; earlier demo results in it are replaced).
    #[arg(long, default_value = "koebe-demo")]
    out: PathBuf,
}

macro_rules! bundled {
    ($name:literal, $path:literal, $format:expr) => {
        (
            $name,
            include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/", $path)).as_slice(),
            $format,
        )
    };
}

type Bundled = (&'static str, &'static [u8], MeshFormat);

/// The disks that BFF also maps onto a rectangle with corners at the quarter points of the boundary
/// (a maze or a face with a jagged rim has no good corners there: the map would fold).
const RECTANGLES: &[&str] = &[
    "gc_cat_head",
    "gc_lego",
    "bff_hemisphere",
    "bff_spothead",
    "bff_face",
];

/// The bundled topological disks.
const DISKS: &[Bundled] = &[
    bundled!("gc_cat_head", "meshes/gc_cat_head.obj", MeshFormat::Obj),
    bundled!("gc_lego", "meshes/gc_lego.ply", MeshFormat::Ply),
    bundled!(
        "bff_hemisphere",
        "meshes/bff_hemisphere.obj",
        MeshFormat::Obj
    ),
    bundled!(
        "bff_spothead",
        "meshes/bff_spothead.obj.gz",
        MeshFormat::Obj
    ),
    bundled!("bff_maze", "meshes/bff_maze.obj.gz", MeshFormat::Obj),
    bundled!("cfwen_face", "face/cfwen_face.off", MeshFormat::Off),
    bundled!("bff_face", "face/bff_face.obj.gz", MeshFormat::Obj),
];

/// The bundled closed genus-0 surfaces.
const SPHERES: &[Bundled] = &[
    bundled!(
        "potpourri3d_bunny_small",
        "meshes/potpourri3d_bunny_small.ply",
        MeshFormat::Ply
    ),
    bundled!("c3d_spot", "meshes/c3d_spot.obj.gz", MeshFormat::Obj),
    bundled!(
        "cpsc589_blub",
        "meshes/cpsc589_blub_triangulated.obj.gz",
        MeshFormat::Obj
    ),
];

const METHODS: [Method; 5] = [
    Method::Tutte,
    Method::Harmonic,
    Method::Lscm,
    Method::Scp,
    Method::Bff,
];

struct Row {
    mesh: &'static str,
    map: String,
    vertices: usize,
    faces: usize,
    seconds: f64,
    distortion: DistortionReport,
}

pub fn run(args: &Args) -> Result<()> {
    let disk_dir = args.out.join("disk");
    let sphere_dir = args.out.join("sphere");
    let mut rows = Vec::new();
    for &(name, bytes, format) in DISKS {
        let mesh = decode(name, bytes, format)?;
        for method in METHODS {
            let tag = method_name(method);
            let outcome = map_disk(
                &mesh,
                name,
                method,
                None,
                &disk_outputs(&disk_dir, name, tag),
            )?;
            rows.push(row(
                name,
                tag.to_string(),
                &mesh,
                outcome.seconds,
                outcome.distortion,
            ));
            eprint!(".");
        }
        if !RECTANGLES.contains(&name) {
            continue;
        }
        let corners = rectangle_corners(&mesh)?;
        let tag = "bff-rectangle";
        let outcome = map_disk(
            &mesh,
            name,
            Method::Bff,
            Some(corners),
            &disk_outputs(&disk_dir, name, tag),
        )?;
        rows.push(row(
            name,
            tag.to_string(),
            &mesh,
            outcome.seconds,
            outcome.distortion,
        ));
        eprint!(".");
    }
    for &(name, bytes, format) in SPHERES {
        let mesh = decode(name, bytes, format)?;
        let refine = Refine::Conformal;
        let outputs = SphereOutputs {
            sphere: sphere_dir.join(format!("{name}.surf.gii")),
            png: Some(sphere_dir.join(format!("{name}.png"))),
            report: Some(sphere_dir.join(format!("{name}.json"))),
            overlay_out: None,
        };
        let outcome = map_sphere(
            &mesh,
            name,
            refine,
            Center::Area,
            Vec::new(),
            None,
            &outputs,
        )?;
        let map = format!("sphere-{}", refine_name(refine));
        rows.push(row(name, map, &mesh, outcome.seconds, outcome.distortion));
        eprint!(".");
    }
    eprintln!();
    let table = table(&rows);
    print!("{table}");
    let summary = args.out.join("summary.md");
    std::fs::write(&summary, &table)
        .with_context(|| format!("cannot write {}", summary.display()))?;
    println!(
        "\nmaps, pictures and reports are in {}/ (summary: {})",
        args.out.display(),
        summary.display()
    );
    Ok(())
}

fn decode(name: &str, bytes: &[u8], format: MeshFormat) -> Result<TriMesh> {
    Ok(read_mesh_from_bytes(bytes, format)
        .with_context(|| format!("bundled mesh {name}"))?
        .mesh)
}

fn disk_outputs(dir: &std::path::Path, name: &str, tag: &str) -> Outputs {
    Outputs {
        map: dir.join(format!("{name}.{tag}.obj")),
        png: Some(dir.join(format!("{name}.{tag}.layout.png"))),
        render: Some(dir.join(format!("{name}.{tag}.surface.png"))),
        report: Some(dir.join(format!("{name}.{tag}.json"))),
    }
}

/// Four right-angle corners at the boundary vertices a quarter of the boundary length apart.
fn rectangle_corners(mesh: &TriMesh) -> Result<DiskBoundary> {
    let topology = Topology::new(mesh)?;
    let boundary = topology
        .boundary_loops
        .first()
        .context("a disk mesh has a boundary loop")?;
    let p = mesh.positions();
    let n = boundary.len();
    let mut arc = Vec::with_capacity(n);
    let mut total = 0.0;
    for k in 0..n {
        arc.push(total);
        let (a, b) = (p[boundary[k] as usize], p[boundary[(k + 1) % n] as usize]);
        total += koebe_mesh::geometry::norm(koebe_mesh::geometry::sub(a, b));
    }
    let corners = (0..4)
        .map(|q| {
            let target = total * q as f64 / 4.0;
            let k = arc.partition_point(|&s| s < target).min(n - 1);
            (boundary[k] as usize, FRAC_PI_2)
        })
        .collect();
    Ok(DiskBoundary::Angles(corners))
}

fn row(
    mesh: &'static str,
    map: String,
    m: &TriMesh,
    seconds: f64,
    distortion: DistortionReport,
) -> Row {
    Row {
        mesh,
        map,
        vertices: m.vertex_count(),
        faces: m.face_count(),
        seconds,
        distortion,
    }
}

fn table(rows: &[Row]) -> String {
    let mut out = String::new();
    out.push_str("| mesh | map | vertices | faces | seconds | flipped | QC mean | QC p95 | QC max | angle error mean (deg) | log area ratio mean |\n");
    out.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for r in rows {
        let d = &r.distortion;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:.3} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3} |",
            r.mesh,
            r.map,
            r.vertices,
            r.faces,
            r.seconds,
            d.flipped_faces,
            d.qc_distortion.mean,
            d.qc_distortion.p95,
            d.qc_distortion.max,
            d.angle_error_deg.mean,
            d.log_area_ratio.mean
        );
    }
    out
}
