//! `koebe demo`: the main job on the bundled meshes, with no arguments.
//!
//! Maps every bundled disk with every disk method (and BFF onto a rectangle with four right-angle
//! corners), maps the bundled closed genus-0 surfaces onto the sphere, the bundled annulus onto a
//! planar annulus and (cut along its shortest seam) onto a rectangle, a few disks with four corners
//! at equal arc length onto rectangles, the bundled face with eyes and mouth open onto its circle
//! domain (Koebe's iteration) and its circular slit domain, the bundled genus-1 surfaces onto their flat tori and the bundled
//! genus-2 surface onto its fundamental polygon in the Poincare disk; it flattens a bundled disk
//! with cones placed greedily, and runs the curvature flows to a flat torus (Yamabe) and to the
//! hyperbolic metric of the genus-2 surface (circle packing), and remeshes a face scan, a closed
//! genus-0 surface and a torus on their conformal domains (module `demo_remesh`), registers
//! the bundled ICT face onto a deformed copy and a synthetic image pair (module
//! `demo_register`), and routes packets in sensor networks in a field with holes by four
//! methods (module `demo_route`). It
//! writes the maps, pictures and JSON reports under the output folder (default `./koebe-demo/`),
//! with a summary table printed and saved as `summary.md`, and the page of a batch run
//! (`index.html`, with `summary.json` and `summary.csv`). The meshes are compiled into the
//! program, so it runs anywhere.

use crate::output::write_text;
use anyhow::{Context, Result};
use koebe_conformal::DistortionReport;
use koebe_job::options::{self, Flow, Method, Scheme};
use koebe_job::{Job, MapCommand, Outputs, RunContext};
use koebe_mesh::io::{detect_format, read_mesh_from_bytes};
use koebe_mesh::TriMesh;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// Folder for the results (created; earlier demo results in it are replaced).
    #[arg(long, default_value = "koebe-demo")]
    out: PathBuf,
}

/// A mesh compiled into the program: its name in the demo's files and table, its bytes, and the
/// file it was read from, whose name gives its format.
#[derive(Clone, Copy)]
struct Bundled {
    name: &'static str,
    bytes: &'static [u8],
    path: &'static str,
}

/// The [`Bundled`] mesh `name` compiled in from `data/PATH`.
macro_rules! bundled {
    ($name:literal, $path:literal) => {
        Bundled {
            name: $name,
            bytes: include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/", $path)),
            path: $path,
        }
    };
}

impl Bundled {
    /// The mesh, read from its bytes in the format its file name says.
    fn mesh(&self) -> Result<TriMesh> {
        let what = || format!("bundled mesh {}", self.name);
        let format = detect_format(Path::new(self.path)).with_context(what)?;
        Ok(read_mesh_from_bytes(self.bytes, format)
            .with_context(what)?
            .mesh)
    }
}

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
    bundled!("gc_cat_head", "meshes/gc_cat_head.obj"),
    bundled!("gc_lego", "meshes/gc_lego.ply"),
    bundled!("bff_hemisphere", "meshes/bff_hemisphere.obj"),
    bundled!("bff_spothead", "meshes/bff_spothead.obj.gz"),
    bundled!("bff_maze", "meshes/bff_maze.obj.gz"),
    bundled!("cfwen_face", "face/cfwen_face.off"),
    bundled!("bff_face", "face/bff_face.obj.gz"),
];

/// The bundled closed genus-0 surfaces.
const SPHERES: &[Bundled] = &[
    bundled!(
        "potpourri3d_bunny_small",
        "meshes/potpourri3d_bunny_small.ply"
    ),
    bundled!("c3d_spot", "meshes/c3d_spot.obj.gz"),
    bundled!("cpsc589_blub", "meshes/cpsc589_blub_triangulated.obj.gz"),
];

/// The bundled topological annuli.
const ANNULI: &[Bundled] = &[bundled!(
    "ict_head_neck",
    "face/head_neck_annulus_generic_neutral_mesh.obj"
)];

/// The bundled genus-0 surfaces with more than two boundary loops (circle domains).
const CIRCLE_DOMAINS: &[Bundled] = &[bundled!(
    "ict_face",
    "face/face_area_generic_neutral_mesh.obj.gz"
)];

/// The disks mapped onto rectangles by the quadrilateral map, corners at equal arc length.
const QUADRILATERALS: &[&str] = &["gc_cat_head", "gc_lego", "bff_hemisphere"];

/// The bundled closed genus-1 surfaces.
const TORI: &[Bundled] = &[
    bundled!("odedstein_torus", "meshes/odedstein_torus.obj"),
    bundled!("cfwen_knot", "meshes/cfwen_knot.obj"),
    bundled!("gc_bob_small", "meshes/gc_bob_small.ply"),
    bundled!("nvdiffrec_bob", "meshes/nvdiffrec_bob_tri.obj.gz"),
];

/// The bundled closed surfaces of genus at least 2.
const HYPERBOLIC: &[Bundled] = &[bundled!("cfwen_eight", "meshes/cfwen_eight.off")];

/// Cone flattenings: a bundled disk with this many cones placed greedily.
const FLATTEN: &[(Bundled, usize)] =
    &[(bundled!("bff_hemisphere", "meshes/bff_hemisphere.obj"), 4)];

/// Curvature flows: a bundled mesh, its target, the flow and the circle pattern of a packing.
const RICCI: &[(Bundled, &str, Flow, Scheme)] = &[
    (
        bundled!("odedstein_torus", "meshes/odedstein_torus.obj"),
        "flat",
        Flow::Yamabe,
        Scheme::Tangency,
    ),
    (
        bundled!("cfwen_eight", "meshes/cfwen_eight.off"),
        "hyperbolic",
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

/// One line of the summary table.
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

/// Runs the demo's jobs on bundled meshes, keeping one table row per job.
struct Demo {
    out: PathBuf,
    context: RunContext,
    rows: Vec<Row>,
}

impl Demo {
    /// Runs `command` on the bundled `mesh` named `name`, writing `outputs`; the row's map is
    /// `map` (the report's `method` when `None`).
    fn job(
        &mut self,
        name: &'static str,
        mesh: &TriMesh,
        command: MapCommand,
        map: Option<&str>,
        outputs: Outputs,
    ) -> Result<()> {
        let job = Job::new(command, name, outputs);
        let outcome = job.run_with_mesh(mesh, name, &self.context)?;
        for warning in &outcome.warnings {
            eprintln!("koebe: warning: {warning}");
        }
        let distortion = outcome
            .distortion
            .with_context(|| format!("{} of {name} measured no distortion", job.command.name()))?;
        let map = match map {
            Some(map) => map.to_string(),
            None => outcome.report["method"].as_str().unwrap_or("").to_string(),
        };
        self.rows.push(Row {
            mesh: name,
            map,
            vertices: mesh.vertex_count(),
            faces: mesh.face_count(),
            seconds: outcome.report["seconds"].as_f64().unwrap_or(f64::NAN),
            distortion,
            invariant: koebe_job::invariant(&job.command, &outcome.report),
        });
        eprint!(".");
        Ok(())
    }

    /// A folder of the results.
    fn dir(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }
}

pub fn run(args: &Args) -> Result<()> {
    let mut demo = Demo {
        out: args.out.clone(),
        context: RunContext::new(),
        rows: Vec::new(),
    };
    let disk_dir = demo.dir("disk");
    let rectangle_dir = demo.dir("rectangle");
    for bundled in DISKS {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        for method in METHODS {
            let command = MapCommand::Disk(options::Disk {
                method,
                boundary: None,
                curvature: None,
            });
            let outputs = map_outputs(&disk_dir, name, method.name());
            demo.job(name, &mesh, command, Some(method.name()), outputs)?;
        }
        if QUADRILATERALS.contains(&name) {
            let command = MapCommand::Rectangle(options::Rectangle {
                corners: Some("auto".into()),
                tube: false,
            });
            let outputs = map_outputs(&rectangle_dir, name, "rectangle");
            demo.job(name, &mesh, command, Some("rectangle"), outputs)?;
        }
        if RECTANGLES.contains(&name) {
            let command = MapCommand::Disk(options::Disk {
                method: Method::Bff,
                boundary: Some("rectangle".into()),
                curvature: None,
            });
            let outputs = map_outputs(&disk_dir, name, "bff-rectangle");
            demo.job(name, &mesh, command, Some("bff-rectangle"), outputs)?;
        }
    }
    let sphere_dir = demo.dir("sphere");
    for bundled in SPHERES {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let outputs = Outputs {
            map: Some(sphere_dir.join(format!("{name}.surf.gii"))),
            png: Some(sphere_dir.join(format!("{name}.png"))),
            report: Some(sphere_dir.join(format!("{name}.json"))),
            ..Outputs::default()
        };
        let command = MapCommand::Sphere(options::Sphere::default());
        demo.job(name, &mesh, command, None, outputs)?;
    }
    let annulus_dir = demo.dir("annulus");
    for bundled in ANNULI {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let command = MapCommand::Annulus(options::Annulus::default());
        let outputs = map_outputs(&annulus_dir, name, "annulus");
        demo.job(name, &mesh, command, Some("annulus"), outputs)?;
        let command = MapCommand::Rectangle(options::Rectangle {
            corners: None,
            tube: true,
        });
        let outputs = map_outputs(&rectangle_dir, name, "tube-rectangle");
        demo.job(name, &mesh, command, Some("tube-rectangle"), outputs)?;
    }
    let torus_dir = demo.dir("torus");
    for bundled in TORI {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let command = MapCommand::Torus(options::Torus {
            domain: options::TorusDomain::Parallelogram,
        });
        let outputs = Outputs {
            png: Some(torus_dir.join(format!("{name}.torus.tiling.png"))),
            ..map_outputs(&torus_dir, name, "torus")
        };
        demo.job(name, &mesh, command, Some("torus"), outputs)?;
    }
    let domain_dir = demo.dir("circle-domain");
    for bundled in CIRCLE_DOMAINS {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let command = MapCommand::CircleDomain(options::CircleDomain::default());
        let outputs = Outputs {
            render: None,
            ..map_outputs(&domain_dir, name, "circle-domain")
        };
        demo.job(name, &mesh, command, Some("circle-domain"), outputs)?;
        let command = MapCommand::Slit(options::Slit {
            kind: options::SlitKind::Circular,
            outer_loop: None,
            inner_loop: None,
        });
        let outputs = Outputs {
            render: None,
            ..map_outputs(&domain_dir, name, "circular-slit")
        };
        demo.job(name, &mesh, command, Some("circular-slit"), outputs)?;
    }
    let hyperbolic_dir = demo.dir("hyperbolic");
    for bundled in HYPERBOLIC {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let command = MapCommand::Hyperbolic(options::Hyperbolic {});
        let outputs = Outputs {
            png: Some(hyperbolic_dir.join(format!("{name}.hyperbolic.tiling.png"))),
            render: None,
            ..map_outputs(&hyperbolic_dir, name, "hyperbolic")
        };
        demo.job(name, &mesh, command, Some("hyperbolic"), outputs)?;
    }
    let flow_dir = demo.dir("flow");
    for &(bundled, cones) in FLATTEN {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let command = MapCommand::Flatten(options::Flatten {
            cones: format!("auto:{cones}"),
            ..options::Flatten::default()
        });
        let outputs = map_outputs(&flow_dir, name, &format!("flatten-auto-{cones}"));
        demo.job(name, &mesh, command, None, outputs)?;
    }
    for &(bundled, target, flow, scheme) in RICCI {
        let (name, mesh) = (bundled.name, bundled.mesh()?);
        let command = MapCommand::Ricci(options::Ricci {
            target: target.to_string(),
            flow,
            scheme,
        });
        let outputs = map_outputs(&flow_dir, name, &format!("ricci-{target}-{flow}"));
        demo.job(name, &mesh, command, None, outputs)?;
    }
    let remesh_table = crate::commands::demo_remesh::run(&args.out)?;
    let register_table = crate::commands::demo_register::run(&args.out)?;
    let route_table = crate::commands::demo_route::run(&args.out)?;
    eprintln!();
    let table = table(&demo.rows);
    print!("{table}");
    print!("\nremeshing (remesh/summary.md):\n{remesh_table}");
    print!("\nregistration (register/summary.md):\n{register_table}");
    print!("\nsensor-network routing (route/summary.md):\n{route_table}");
    let summary = args.out.join("summary.md");
    write_text(&summary, &table)?;
    crate::commands::demo_page::write_demo_page(&args.out)?;
    println!(
        "\nmaps, pictures and reports are in {}/ (summary: {}; open {} in a browser)",
        args.out.display(),
        summary.display(),
        args.out.join("index.html").display()
    );
    Ok(())
}

/// A section of the demo beside the map table: its folder under the results and its Markdown
/// table, saved as `summary.md` in that folder.
pub struct Section {
    /// The section's folder (created by [`Section::open`]).
    pub dir: PathBuf,
    /// The table so far: its header lines, then a line a row.
    pub table: String,
}

impl Section {
    /// Creates `out/name/` and starts the table with `header` (its column and alignment lines).
    pub fn open(out: &Path, name: &str, header: &str) -> Result<Self> {
        let dir = out.join(name);
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Self {
            dir,
            table: header.to_string(),
        })
    }

    /// Saves the table as `summary.md` in the section's folder and returns it.
    pub fn finish(self) -> Result<String> {
        write_text(&self.dir.join("summary.md"), &self.table)?;
        Ok(self.table)
    }
}

/// The map, layout picture, surface picture and report of the map `tag` of mesh `name` in `dir`.
fn map_outputs(dir: &Path, name: &str, tag: &str) -> Outputs {
    Outputs {
        map: Some(dir.join(format!("{name}.{tag}.obj"))),
        png: Some(dir.join(format!("{name}.{tag}.layout.png"))),
        render: Some(dir.join(format!("{name}.{tag}.surface.png"))),
        report: Some(dir.join(format!("{name}.{tag}.json"))),
        overlay_out: None,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every bundled mesh of the demo reads in the format its file name gives, with the vertex
    /// and face counts of its file.
    #[test]
    fn every_bundled_mesh_reads() {
        let flows = FLATTEN.iter().map(|f| f.0).chain(RICCI.iter().map(|r| r.0));
        let tables = [DISKS, SPHERES, ANNULI, CIRCLE_DOMAINS, TORI, HYPERBOLIC];
        let all: Vec<Bundled> = tables.into_iter().flatten().copied().chain(flows).collect();
        assert_eq!(all.len(), 20);
        for bundled in all {
            let mesh = bundled.mesh().unwrap();
            let path = koebe_testdata::bundled(bundled.path);
            let file = koebe_mesh::io::read_mesh(&path).unwrap().mesh;
            assert_eq!(mesh.vertex_count(), file.vertex_count(), "{}", bundled.name);
            assert_eq!(mesh.triangles(), file.triangles(), "{}", bundled.name);
        }
    }
}
