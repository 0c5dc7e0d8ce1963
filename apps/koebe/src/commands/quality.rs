//! `koebe quality MESH [--compare REF] [--json]`: mesh quality on the surface, and closeness to a
//! reference mesh of the same surface.

use crate::output::load;
use anyhow::Result;
use koebe_remesh::{mesh_quality, MeshQuality};
use serde_json::{json, Value};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Mesh to measure.
    input: PathBuf,
    /// Reference mesh of the same surface: adds the Hausdorff distance, normal deviation and
    /// flipped faces.
    #[arg(long)]
    compare: Option<PathBuf>,
    /// Print the measures as one JSON object instead of lines of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let mesh = load(&args.input)?.mesh;
    let reference = match &args.compare {
        Some(path) => Some(load(path)?.mesh),
        None => None,
    };
    let quality = mesh_quality(&mesh, reference.as_ref())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&quality_json(&quality))?);
    } else {
        print_quality(&quality);
    }
    Ok(())
}

/// The report keys shared by `koebe quality` and `koebe remesh`.
pub fn quality_json(q: &MeshQuality) -> Value {
    json!({
        "vertices": q.vertices,
        "faces": q.faces,
        "min_angle_deg": q.min_angle_deg,
        "share_below_30": q.share_below_30,
        "q_min": q.q_min,
        "q_mean": q.q_mean,
        "valence6_share": q.valence6_share,
        "degenerate_faces": q.degenerate_faces,
        "hausdorff_percent": q.hausdorff_percent,
        "normal_deviation_deg": q.normal_deviation_deg,
        "normal_deviation_max_deg": q.normal_deviation_max_deg,
        "flipped_faces": q.flipped_faces,
        "genus": q.genus,
        "boundary_loops": q.boundary_loops,
    })
}

/// The measures as lines of text.
pub fn print_quality(q: &MeshQuality) {
    println!("{} vertices, {} faces", q.vertices, q.faces);
    println!(
        "min angle {:.2} deg, {:.2}% of faces below 30 deg, {} degenerate",
        q.min_angle_deg,
        100.0 * q.share_below_30,
        q.degenerate_faces
    );
    println!(
        "shape quality Q min {:.3}, mean {:.3}; {:.1}% of interior vertices of valence 6",
        q.q_min,
        q.q_mean,
        100.0 * q.valence6_share
    );
    match q.genus {
        Some(g) => println!("genus {g}, {} boundary loops", q.boundary_loops),
        None => println!(
            "not a connected orientable manifold, {} boundary loops",
            q.boundary_loops
        ),
    }
    if let (Some(h), Some(n), Some(nmax), Some(f)) = (
        q.hausdorff_percent,
        q.normal_deviation_deg,
        q.normal_deviation_max_deg,
        q.flipped_faces,
    ) {
        println!(
            "Hausdorff distance {h:.4}% of the diagonal; normal deviation mean {n:.2} deg, max {nmax:.2} deg; {f} flipped faces"
        );
    }
}
