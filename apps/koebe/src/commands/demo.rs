//! `koebe demo`: the main job on the bundled meshes, with no arguments.
//!
//! Maps every bundled disk with every disk method (and BFF onto a rectangle with four right-angle
//! corners), maps the bundled closed genus-0 surfaces onto the sphere, the bundled annulus onto a
//! planar annulus and (cut along its shortest seam) onto a rectangle, a few disks with four corners
//! at equal arc length onto rectangles, the bundled face with eyes and mouth open onto its circle
//! domain (Koebe's iteration) and its circular slit domain, the bundled genus-1 surfaces onto their flat tori and the bundled
//! genus-2 surface onto its fundamental polygon in the Poincare disk; it flattens a bundled disk
//! with cones placed greedily, and runs the curvature flows to a flat torus (Yamabe) and to the
//! hyperbolic metric of the genus-2 surface (circle packing). It
//! writes the maps, pictures and JSON reports under the output folder (default `./koebe-demo/`),
//! with a summary table printed and saved as `summary.md`, and the page of a batch run
//! (`index.html`, with `summary.json` and `summary.csv`). The meshes are compiled into the
//! program, so it runs anywhere.

use crate::commands::annulus::map_annulus;
use crate::commands::circle_domain::map_circle_domain;
use crate::commands::disk::{map_disk, method_name, Method};
use crate::commands::flatten::{flatten_mesh, Cones, FlowOutcome};
use crate::commands::hyperbolic::map_hyperbolic;
use crate::commands::rectangle::{equal_arc_corners, map_rectangle, Shape};
use crate::commands::ricci::{flow_name, ricci_mesh, Flow, Scheme, Target};
use crate::commands::slit::{map_slit, Kind};
use crate::commands::sphere::{map_sphere, refine_name, Center, Refine, SphereOutputs};
use crate::commands::torus::{map_torus, Domain};
use crate::output::MapOutputs;
use anyhow::{Context, Result};
use koebe_conformal::slit::SlitOptions;
use koebe_conformal::{DiskBoundary, DistortionReport};
use koebe_mesh::io::{read_mesh_from_bytes, MeshFormat};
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

/// The bundled topological annuli.
const ANNULI: &[Bundled] = &[bundled!(
    "ict_head_neck",
    "face/head_neck_annulus_generic_neutral_mesh.obj",
    MeshFormat::Obj
)];

/// The bundled genus-0 surfaces with more than two boundary loops (circle domains).
const CIRCLE_DOMAINS: &[Bundled] = &[bundled!(
    "ict_face",
    "face/face_area_generic_neutral_mesh.obj.gz",
    MeshFormat::Obj
)];

/// The disks mapped onto rectangles by the quadrilateral map, corners at equal arc length.
const QUADRILATERALS: &[&str] = &["gc_cat_head", "gc_lego", "bff_hemisphere"];

/// The bundled closed genus-1 surfaces.
const TORI: &[Bundled] = &[
    bundled!(
        "odedstein_torus",
        "meshes/odedstein_torus.obj",
        MeshFormat::Obj
    ),
    bundled!("cfwen_knot", "meshes/cfwen_knot.obj", MeshFormat::Obj),
    bundled!("gc_bob_small", "meshes/gc_bob_small.ply", MeshFormat::Ply),
    bundled!(
        "nvdiffrec_bob",
        "meshes/nvdiffrec_bob_tri.obj.gz",
        MeshFormat::Obj
    ),
];

/// The bundled closed surfaces of genus at least 2.
const HYPERBOLIC: &[Bundled] = &[bundled!(
    "cfwen_eight",
    "meshes/cfwen_eight.off",
    MeshFormat::Off
)];

/// Cone flattenings: a bundled disk with this many cones placed greedily.
const FLATTEN: &[(Bundled, usize)] = &[(
    bundled!(
        "bff_hemisphere",
        "meshes/bff_hemisphere.obj",
        MeshFormat::Obj
    ),
    4,
)];

/// Curvature flows: a bundled mesh, its target, the flow and the circle pattern of a packing.
const RICCI: &[(Bundled, Target, Flow, Scheme)] = &[
    (
        bundled!(
            "odedstein_torus",
            "meshes/odedstein_torus.obj",
            MeshFormat::Obj
        ),
        Target::Flat,
        Flow::Yamabe,
        Scheme::Tangency,
    ),
    (
        bundled!("cfwen_eight", "meshes/cfwen_eight.off", MeshFormat::Off),
        Target::Hyperbolic,
        Flow::Packing,
        Scheme::Inversive,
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
    /// The map's conformal invariant, as text (empty for disk and sphere maps).
    invariant: String,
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
                &map_outputs(&disk_dir, name, tag),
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
        if QUADRILATERALS.contains(&name) {
            let corners = equal_arc_corners(&mesh).with_context(|| format!("corners of {name}"))?;
            let tag = "rectangle";
            let outcome = map_rectangle(
                &mesh,
                name,
                Shape::Quadrilateral(corners),
                &map_outputs(&args.out.join("rectangle"), name, tag),
            )?;
            let mut r = row(name, tag.into(), &mesh, outcome.seconds, outcome.distortion);
            r.invariant = format!("module {:.5}", outcome.module);
            rows.push(r);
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
            &map_outputs(&disk_dir, name, tag),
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
    for &(name, bytes, format) in ANNULI {
        let mesh = decode(name, bytes, format)?;
        let dir = args.out.join("annulus");
        let outputs = MapOutputs {
            map: dir.join(format!("{name}.annulus.obj")),
            png: Some(dir.join(format!("{name}.annulus.layout.png"))),
            render: Some(dir.join(format!("{name}.annulus.surface.png"))),
            report: Some(dir.join(format!("{name}.annulus.json"))),
        };
        let outcome = map_annulus(&mesh, name, None, &outputs)?;
        let mut r = row(
            name,
            "annulus".into(),
            &mesh,
            outcome.seconds,
            outcome.distortion,
        );
        r.invariant = format!("modulus {:.5}", outcome.modulus);
        rows.push(r);
        eprint!(".");
        let tag = "tube-rectangle";
        let outcome = map_rectangle(
            &mesh,
            name,
            Shape::Tube,
            &map_outputs(&args.out.join("rectangle"), name, tag),
        )?;
        let mut r = row(name, tag.into(), &mesh, outcome.seconds, outcome.distortion);
        r.invariant = format!("module {:.5}", outcome.module);
        rows.push(r);
        eprint!(".");
    }
    for &(name, bytes, format) in TORI {
        let mesh = decode(name, bytes, format)?;
        let dir = args.out.join("torus");
        let outputs = MapOutputs {
            map: dir.join(format!("{name}.torus.obj")),
            png: Some(dir.join(format!("{name}.torus.tiling.png"))),
            render: Some(dir.join(format!("{name}.torus.surface.png"))),
            report: Some(dir.join(format!("{name}.torus.json"))),
        };
        let outcome = map_torus(&mesh, name, &outputs, Domain::Parallelogram)?;
        let mut r = row(
            name,
            "torus".into(),
            &mesh,
            outcome.seconds,
            outcome.distortion,
        );
        r.invariant = format!("tau {:.5} + {:.5} i", outcome.tau[0], outcome.tau[1]);
        rows.push(r);
        eprint!(".");
    }
    for &(name, bytes, format) in CIRCLE_DOMAINS {
        let mesh = decode(name, bytes, format)?;
        let dir = args.out.join("circle-domain");
        let outputs = MapOutputs {
            map: dir.join(format!("{name}.circle-domain.obj")),
            png: Some(dir.join(format!("{name}.circle-domain.layout.png"))),
            render: None,
            report: Some(dir.join(format!("{name}.circle-domain.json"))),
        };
        let outcome = map_circle_domain(&mesh, name, None, &outputs)?;
        let mut r = row(
            name,
            "circle-domain".into(),
            &mesh,
            outcome.seconds,
            outcome.distortion,
        );
        r.invariant = format!(
            "{} circles, {} steps, circularity {:.1e}",
            outcome.circles.len(),
            outcome.iterations,
            outcome.max_circularity_error
        );
        rows.push(r);
        eprint!(".");
        let outputs = MapOutputs {
            map: dir.join(format!("{name}.circular-slit.obj")),
            png: Some(dir.join(format!("{name}.circular-slit.layout.png"))),
            render: None,
            report: Some(dir.join(format!("{name}.circular-slit.json"))),
        };
        let outcome = map_slit(
            &mesh,
            name,
            Kind::Circular,
            &SlitOptions::default(),
            &outputs,
        )?;
        let mut r = row(
            name,
            "circular-slit".into(),
            &mesh,
            outcome.seconds,
            outcome.distortion,
        );
        r.invariant = outcome.summary.trim().to_string();
        rows.push(r);
        eprint!(".");
    }
    for &(name, bytes, format) in HYPERBOLIC {
        let mesh = decode(name, bytes, format)?;
        let dir = args.out.join("hyperbolic");
        let outputs = MapOutputs {
            map: dir.join(format!("{name}.hyperbolic.obj")),
            png: Some(dir.join(format!("{name}.hyperbolic.tiling.png"))),
            render: None,
            report: Some(dir.join(format!("{name}.hyperbolic.json"))),
        };
        let outcome = map_hyperbolic(&mesh, name, &outputs)?;
        let mut r = row(
            name,
            "hyperbolic".into(),
            &mesh,
            outcome.seconds,
            outcome.distortion,
        );
        r.invariant = format!(
            "genus {}, area {:.6}",
            outcome.genus, outcome.hyperbolic_area
        );
        rows.push(r);
        eprint!(".");
    }
    for &((name, bytes, format), cones) in FLATTEN {
        let mesh = decode(name, bytes, format)?;
        let tag = format!("flatten-auto-{cones}");
        let outcome = flatten_mesh(
            &mesh,
            name,
            &Cones::Auto(cones),
            false,
            &map_outputs(&args.out.join("flow"), name, &tag),
        )?;
        rows.push(flow_row(name, &mesh, outcome));
        eprint!(".");
    }
    for ((name, bytes, format), target, flow, scheme) in RICCI {
        let (name, flow, scheme) = (*name, *flow, *scheme);
        let mesh = decode(name, bytes, *format)?;
        let tag = format!("ricci-{}-{}", target.name(), flow_name(flow));
        let outcome = ricci_mesh(
            &mesh,
            name,
            target,
            flow,
            scheme,
            &map_outputs(&args.out.join("flow"), name, &tag),
        )?;
        rows.push(flow_row(name, &mesh, outcome));
        eprint!(".");
    }
    eprintln!();
    let table = table(&rows);
    print!("{table}");
    let summary = args.out.join("summary.md");
    std::fs::write(&summary, &table)
        .with_context(|| format!("cannot write {}", summary.display()))?;
    crate::commands::demo_page::write_demo_page(&args.out)?;
    println!(
        "\nmaps, pictures and reports are in {}/ (summary: {}; open {} in a browser)",
        args.out.display(),
        summary.display(),
        args.out.join("index.html").display()
    );
    Ok(())
}

fn decode(name: &str, bytes: &[u8], format: MeshFormat) -> Result<TriMesh> {
    Ok(read_mesh_from_bytes(bytes, format)
        .with_context(|| format!("bundled mesh {name}"))?
        .mesh)
}

/// The map, layout picture, surface picture and report of the map `tag` of mesh `name` in `dir`.
fn map_outputs(dir: &std::path::Path, name: &str, tag: &str) -> MapOutputs {
    MapOutputs {
        map: dir.join(format!("{name}.{tag}.obj")),
        png: Some(dir.join(format!("{name}.{tag}.layout.png"))),
        render: Some(dir.join(format!("{name}.{tag}.surface.png"))),
        report: Some(dir.join(format!("{name}.{tag}.json"))),
    }
}

/// The table row of a curvature flow: its residual, iterations, flips and cones as invariant.
fn flow_row(name: &'static str, mesh: &TriMesh, outcome: FlowOutcome) -> Row {
    let invariant = format!(
        "{} cones, residual {:.1e}, {} iterations, {} flips",
        outcome.cones.len(),
        outcome.curvature_residual,
        outcome.iterations,
        outcome.flips
    );
    let mut r = row(
        name,
        outcome.method,
        mesh,
        outcome.seconds,
        outcome.distortion,
    );
    r.invariant = invariant;
    r
}

/// Four right-angle corners at the boundary vertices a quarter of the boundary length apart.
fn rectangle_corners(mesh: &TriMesh) -> Result<DiskBoundary> {
    let corners = equal_arc_corners(mesh)?;
    Ok(DiskBoundary::Angles(
        corners.iter().map(|&v| (v as usize, FRAC_PI_2)).collect(),
    ))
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
        invariant: String::new(),
    }
}

fn table(rows: &[Row]) -> String {
    let mut out = String::new();
    out.push_str("| mesh | map | vertices | faces | seconds | flipped | QC mean | QC p95 | QC max | angle error mean (deg) | log area ratio mean | invariant |\n");
    out.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for r in rows {
        let d = &r.distortion;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:.3} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3} | {} |",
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
            d.log_area_ratio.mean,
            r.invariant
        );
    }
    out
}
