//! `koebe disk MESH --method ... -o OUT`: conformal map of a topological disk to the plane.

use crate::commands::pictures;
use crate::output::{ensure_not_input, load, write_json, write_planar_map, MapOutputs};
use anyhow::{bail, Context, Result};
use koebe_conformal::{
    disk_map, planar_distortion, DiskBoundary, DiskMethod, DiskOptions, DistortionReport,
};
use koebe_mesh::TriMesh;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Harmonic map with uniform weights, boundary on the unit circle (Tutte; bijective).
    Tutte,
    /// Harmonic map with cotan weights, boundary on the unit circle.
    Harmonic,
    /// Least squares conformal map with two pinned boundary vertices.
    Lscm,
    /// Spectral conformal parameterization (free boundary).
    Scp,
    /// Boundary first flattening (free boundary, disk, polygon or prescribed angles).
    Bff,
}

impl From<Method> for DiskMethod {
    fn from(m: Method) -> Self {
        match m {
            Method::Tutte => DiskMethod::Tutte,
            Method::Harmonic => DiskMethod::Harmonic,
            Method::Lscm => DiskMethod::Lscm,
            Method::Scp => DiskMethod::Scp,
            Method::Bff => DiskMethod::Bff,
        }
    }
}

#[derive(clap::Args)]
pub struct Args {
    /// A mesh that is a topological disk (genus 0, one boundary loop).
    mesh: PathBuf,
    /// The method.
    #[arg(long, value_enum, default_value = "bff")]
    method: Method,
    /// The boundary: `free`, `disk`, `polygon:FILE` (lines `vertex x y`: the boundary vertex mapped to
    /// each polygon corner, counter-clockwise) or `angles:FILE` (lines `vertex degrees`: exterior
    /// angles at boundary vertices, summing to 360). Default: the method's own (disk for tutte and
    /// harmonic, free otherwise).
    #[arg(long)]
    boundary: Option<String>,
    /// Output: OBJ (the surface with one `vt` per vertex), PLY (with `u`, `v`) or CSV (`vertex,u,v`).
    #[arg(short, long)]
    output: PathBuf,
    /// Picture of the planar layout coloured by quasiconformal distortion.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Shaded picture of the surface with a checkerboard pulled back through the map.
    #[arg(long)]
    render: Option<PathBuf>,
    /// JSON report of the map and its distortion.
    #[arg(long)]
    report: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let outputs = MapOutputs {
        map: args.output.clone(),
        png: args.png.clone(),
        render: args.render.clone(),
        report: args.report.clone(),
    };
    for out in outputs.paths() {
        ensure_not_input(out, &[&args.mesh])?;
    }
    let loaded = load(&args.mesh)?;
    let boundary = args.boundary.as_deref().map(parse_boundary).transpose()?;
    let label = args.mesh.display().to_string();
    let outcome = map_disk(&loaded.mesh, &label, args.method, boundary, &outputs)?;
    let d = &outcome.distortion;
    println!(
        "{} map of {} ({} vertices, {} faces) in {:.3} s",
        method_name(args.method),
        label,
        loaded.mesh.vertex_count(),
        loaded.mesh.face_count(),
        outcome.seconds
    );
    println!(
        "  flipped faces {}   quasiconformal distortion mean {:.4} p95 {:.4} max {:.4}",
        d.flipped_faces, d.qc_distortion.mean, d.qc_distortion.p95, d.qc_distortion.max
    );
    println!(
        "  angle error (deg) mean {:.4} max {:.3}   log area ratio mean {:.4} max {:.3}",
        d.angle_error_deg.mean, d.angle_error_deg.max, d.log_area_ratio.mean, d.log_area_ratio.max
    );
    crate::commands::maps::print_certificate(d);
    for out in outputs.paths() {
        println!("  wrote {}", out.display());
    }
    Ok(())
}

/// What a map run measured.
pub struct Outcome {
    /// Wall-clock seconds of the map (not of the measures, pictures or writing).
    pub seconds: f64,
    /// The distortion summary.
    pub distortion: DistortionReport,
}

/// Maps `mesh` with `method`, measures it and writes everything `outputs` asks for; `label` names the
/// mesh in errors and the report.
pub fn map_disk(
    mesh: &TriMesh,
    label: &str,
    method: Method,
    boundary: Option<DiskBoundary>,
    outputs: &MapOutputs,
) -> Result<Outcome> {
    let mut options = DiskOptions::new(method.into());
    if let Some(boundary) = boundary {
        options = options.with_boundary(boundary);
    }
    let start = Instant::now();
    let map = disk_map(mesh, &options)
        .with_context(|| format!("{} map of {label}", method_name(method)))?;
    let seconds = start.elapsed().as_secs_f64();
    let distortion = planar_distortion(mesh, &map.uv)?;
    write_planar_map(&outputs.map, mesh, &map.uv)?;
    if let Some(png) = &outputs.png {
        pictures::layout_distortion(png, mesh, &map.uv, &distortion.per_face.qc_distortion)?;
    }
    if let Some(render) = &outputs.render {
        pictures::surface_checkerboard(render, mesh, &map.uv)?;
    }
    let d = distortion.report;
    if let Some(report) = &outputs.report {
        let mut value = json!({
            "method": method_name(method),
            "input": label,
            "vertices": mesh.vertex_count(),
            "faces": mesh.face_count(),
            "seconds": seconds,
            "flipped_faces": d.flipped_faces,
            "qc_distortion": d.qc_distortion,
            "beltrami_abs": d.beltrami_abs,
            "angle_error_deg": d.angle_error_deg,
            "log_area_ratio": d.log_area_ratio,
            "solve": map.solve,
        });
        if let Some(fields) = value.as_object_mut() {
            fields.extend(crate::commands::maps::certificate_fields(&d));
        }
        write_json(report, &value)?;
    }
    Ok(Outcome {
        seconds,
        distortion: d,
    })
}

/// The method's name as on the command line.
pub fn method_name(m: Method) -> &'static str {
    match m {
        Method::Tutte => "tutte",
        Method::Harmonic => "harmonic",
        Method::Lscm => "lscm",
        Method::Scp => "scp",
        Method::Bff => "bff",
    }
}

/// Parses `free`, `disk`, `polygon:FILE` or `angles:FILE`.
fn parse_boundary(spec: &str) -> Result<DiskBoundary> {
    match spec.split_once(':') {
        None if spec == "free" => Ok(DiskBoundary::Free),
        None if spec == "disk" => Ok(DiskBoundary::Disk),
        Some(("polygon", file)) => {
            let rows = read_rows(Path::new(file), 3)?;
            let corners = rows.iter().map(|r| r[0] as usize).collect();
            let points = rows.iter().map(|r| [r[1], r[2]]).collect();
            Ok(DiskBoundary::Polygon { points, corners })
        }
        Some(("angles", file)) => {
            let rows = read_rows(Path::new(file), 2)?;
            Ok(DiskBoundary::Angles(
                rows.iter()
                    .map(|r| (r[0] as usize, r[1].to_radians()))
                    .collect(),
            ))
        }
        _ => bail!("unknown boundary '{spec}': expected free, disk, polygon:FILE or angles:FILE"),
    }
}

/// Reads whitespace-separated rows of `columns` numbers (first column a vertex index), skipping blank
/// lines and `#` comments; errors name the file and line.
fn read_rows(path: &Path, columns: usize) -> Result<Vec<Vec<f64>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let values: Vec<&str> = line.split_whitespace().collect();
        if values.len() != columns {
            bail!(
                "{}:{}: expected {columns} numbers, found {}",
                path.display(),
                n + 1,
                values.len()
            );
        }
        let mut row = Vec::with_capacity(columns);
        for (k, v) in values.iter().enumerate() {
            let x: f64 = v
                .parse()
                .with_context(|| format!("{}:{}: '{v}' is not a number", path.display(), n + 1))?;
            if k == 0 && (x < 0.0 || x.fract() != 0.0) {
                bail!("{}:{}: '{v}' is not a vertex index", path.display(), n + 1);
            }
            row.push(x);
        }
        rows.push(row);
    }
    Ok(rows)
}
