//! `koebe remesh MESH (--target-vertices N | --edge-length H) -o OUT`: remeshing on the conformal
//! parameter domain, with the quality of the result on the surface.

use crate::commands::quality::{print_quality, quality_json};
use crate::output::{create_parent, ensure_not_input, load, write_json};
use anyhow::{Context, Result};
use koebe_mesh::io::{write_mesh, WriteOptions};
use koebe_mesh::TriMesh;
use koebe_remesh::{mesh_quality, remesh_surface, BoundaryMode, RemeshOptions, TargetSize};
use koebe_viz::{render_surface, ColorScale, Coloring, Colormap, EdgeStyle, SurfaceOptions};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Input mesh: any connected orientable surface (a disk, a closed surface, several boundary
    /// loops).
    input: PathBuf,
    /// About this many output vertices.
    #[arg(
        long,
        required_unless_present = "edge_length",
        conflicts_with = "edge_length"
    )]
    target_vertices: Option<usize>,
    /// Target edge length on the surface, in the mesh's units.
    #[arg(long)]
    edge_length: Option<f64>,
    /// Curvature adaptivity C >= 0: edge length h / sqrt(1 + C kappa / mean kappa), or with
    /// `--sampling transport` the weight of the curvature measure.
    #[arg(long, default_value_t = 0.0)]
    adaptive: f64,
    /// How --adaptive grades the size: `sizing` splits faces to curvature-graded target lengths;
    /// `transport` samples uniformly on the curvature-sensitive (optimal transport) map of the
    /// measure area + C |Gaussian curvature|, so the vertex density follows that measure.
    #[arg(long, value_enum, default_value_t = Sampling::Sizing)]
    sampling: Sampling,
    /// Smallest angle to reach on the surface, degrees (at most 30).
    #[arg(long, default_value_t = 30.0)]
    min_angle: f64,
    /// Also split faces that stray farther than this percentage of the bounding-box diagonal from
    /// the surface (resolves deep creases the target size would bridge).
    #[arg(long)]
    max_deviation: Option<f64>,
    /// Keep feature lines: input edges whose faces' normals differ by more than this many degrees
    /// stay output edges (sampled at the target length), and boundary corners sharper than it
    /// stay vertices.
    #[arg(long, value_name = "DEG")]
    features: Option<f64>,
    /// Keep every input boundary vertex instead of resampling the boundary at the target length.
    #[arg(long)]
    keep_boundary: bool,
    /// Output mesh (format by extension).
    #[arg(short, long)]
    output: PathBuf,
    /// JSON report of the output's quality and the run.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Picture: input and output side by side, triangles coloured by their smallest angle.
    #[arg(long)]
    png: Option<PathBuf>,
}

/// The values of `--sampling`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Sampling {
    Sizing,
    Transport,
}

pub fn run(args: &Args) -> Result<()> {
    for path in std::iter::once(&args.output)
        .chain(&args.report)
        .chain(&args.png)
    {
        ensure_not_input(path, &[&args.input])?;
    }
    let loaded = load(&args.input)?;
    let size = match (args.target_vertices, args.edge_length) {
        (Some(n), _) => TargetSize::Vertices(n),
        (None, Some(h)) => TargetSize::EdgeLength(h),
        (None, None) => anyhow::bail!("give --target-vertices or --edge-length"),
    };
    let options = RemeshOptions::new(size);
    let options = match args.sampling {
        Sampling::Sizing => options.with_adaptive(args.adaptive),
        Sampling::Transport => options.with_transport_sampling(args.adaptive),
    };
    let mut options = options
        .with_min_angle(args.min_angle)
        .with_boundary(if args.keep_boundary {
            BoundaryMode::Keep
        } else {
            BoundaryMode::Resample
        });
    if let Some(degrees) = args.features {
        options = options.with_features(degrees);
    }
    if let Some(percent) = args.max_deviation {
        options = options.with_max_deviation(percent / 100.0);
    }
    let start = Instant::now();
    let remeshed = remesh_surface(&loaded.mesh, &options)
        .with_context(|| format!("cannot remesh {}", args.input.display()))?;
    let seconds = start.elapsed().as_secs_f64();
    let quality = mesh_quality(&remeshed.mesh, Some(&loaded.mesh))?;
    create_parent(&args.output)?;
    write_mesh(&args.output, &remeshed.mesh, &WriteOptions::default())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    print_quality(&quality);
    println!("remeshed in {seconds:.3} s");
    println!(
        "wrote {} ({} vertices, {} faces)",
        args.output.display(),
        remeshed.mesh.vertex_count(),
        remeshed.mesh.face_count()
    );
    if let Some(path) = &args.report {
        let mut report = quality_json(&quality);
        report["seconds"] = json!(seconds);
        report["remesh"] = serde_json::to_value(&remeshed.report)?;
        write_json(path, &report)?;
    }
    if let Some(path) = &args.png {
        side_by_side(path, &loaded.mesh, &remeshed.mesh)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Input (left) and output (right) in one picture, each face coloured by its smallest angle
/// (0 to 60 degrees), mesh edges drawn.
pub(crate) fn side_by_side(path: &Path, input: &TriMesh, output: &TriMesh) -> Result<()> {
    let lo_hi = |m: &TriMesh| {
        m.positions().iter().fold(
            ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |(lo, hi), p| {
                (
                    [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                    [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
                )
            },
        )
    };
    let (lo, hi) = lo_hi(input);
    let shift = 1.1 * (hi[0] - lo[0]);
    let mut positions = input.positions().to_vec();
    positions.extend(
        output
            .positions()
            .iter()
            .map(|p| [p[0] + shift, p[1], p[2]]),
    );
    let offset = input.vertex_count() as u32;
    let mut triangles = input.triangles().to_vec();
    triangles.extend(output.triangles().iter().map(|t| t.map(|v| v + offset)));
    let min_angles: Vec<f64> = triangles
        .iter()
        .map(|t| {
            let a = koebe_remesh::quality::corner_angles_deg(t.map(|v| positions[v as usize]));
            a[0].min(a[1]).min(a[2])
        })
        .collect();
    let options = SurfaceOptions {
        width: 2048,
        height: 1024,
        edges: Some(EdgeStyle::default()),
        scale: ColorScale {
            colormap: Colormap::Viridis,
            min: 0.0,
            max: 60.0,
            label: "MIN ANGLE (DEG)".to_string(),
            ..ColorScale::default()
        },
        title: "input (left) and remeshed (right)".to_string(),
        ..SurfaceOptions::default()
    };
    let picture = render_surface(
        &positions,
        &triangles,
        &Coloring::FaceScalar(&min_angles),
        &options,
    )?;
    create_parent(path)?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}
