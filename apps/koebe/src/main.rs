//! `koebe`: the command-line program of the Koebe conformal geometry toolkit.
//!
//! Exit status: 0 on success (for `info`, whenever the file could be read, even with problems listed),
//! 1 with a one-line error when the job could not be done, 2 for a usage error; `batch` exits
//! with the number of failed jobs.

mod commands;
mod output;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Conformal maps of triangle meshes: uniformization, distortion measures and pictures.
#[derive(Parser)]
#[command(name = "koebe", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Topology, geometry and validation findings of a mesh.
    Info(commands::info::Args),
    /// Convert a mesh between formats (chosen by extension; `.gz` allowed).
    Convert(commands::convert::Args),
    /// Repair a mesh (weld, drop degenerate and duplicate faces, orient, ...) and say what changed.
    Repair(commands::repair::Args),
    /// Conformal map of a topological disk to the plane (Tutte, harmonic, LSCM, SCP, BFF).
    Disk(commands::disk::Args),
    /// Conformal map of a closed genus-0 surface onto the unit sphere.
    Sphere(commands::sphere::Args),
    /// Conformal map of a topological annulus (two boundary loops) onto {r < |z| < 1}.
    Annulus(commands::annulus::Args),
    /// Conformal map of a disk with four corners, or of a tube cut along a seam, onto a rectangle.
    Rectangle(commands::rectangle::Args),
    /// Conformal map of a closed genus-1 surface onto a flat torus C / (Z + tau Z).
    Torus(commands::torus::Args),
    /// Conformal map of a genus-0 surface with several boundary loops onto a circle domain.
    CircleDomain(commands::circle_domain::Args),
    /// Conformal map of a genus-0 surface with several boundary loops onto a circular or
    /// parallel slit domain.
    Slit(commands::slit::Args),
    /// Hyperbolic uniformization of a closed surface of genus at least 2: its fundamental
    /// polygon in the Poincare disk and its Fuchsian group.
    Hyperbolic(commands::hyperbolic::Args),
    /// Flat metric with few cone singularities (linear boundary first flattening, or CETM with
    /// Ptolemy flips), cut through the cones and laid out seamlessly.
    Flatten(commands::flatten::Args),
    /// Curvature flow to a prescribed curvature (flat, sphere, hyperbolic or per-vertex from a
    /// file): discrete Yamabe (CETM) or circle packing Ricci flow.
    Ricci(commands::ricci::Args),
    /// Landmark registration of two surfaces: disk-like ones through the unit disk, closed
    /// genus-0 ones (cortices) through the sphere.
    Register(commands::register::Args),
    /// Landmark and intensity registration of two grey images (PNG or TIFF) by a
    /// quasiconformal map on a triangulated image grid, coarse to fine.
    RegisterImages(commands::register_images::Args),
    /// The Beltrami coefficient of a planar map of a mesh, per face.
    Beltrami(commands::beltrami::Args),
    /// The map of a planar mesh with a prescribed Beltrami coefficient (Linear Beltrami Solver).
    Qc(commands::qc::Args),
    /// Many jobs from one manifest: in parallel, with progress, resume and shards for cluster
    /// job arrays; `plan` makes a manifest from a folder, `merge` joins the shards' summaries.
    Batch(commands::batch::Args),
    /// Sensor-network routing: a study in a field with holes (greedy on true and on virtual
    /// coordinates, GPSR, reflections), or the virtual coordinates of a given network.
    #[command(subcommand_required = true)]
    Route(commands::route::Args),
    /// Remesh a surface on the conformal parameter domains of its charts: well-shaped triangles
    /// of a target size (uniform or graded by curvature), faithful to the surface.
    Remesh(commands::remesh::Args),
    /// Mesh quality on the surface (angles, shape quality, valence, topology), and closeness to a
    /// reference mesh (Hausdorff distance, normal deviation, flipped faces).
    Quality(commands::quality::Args),
    /// The main job on the bundled meshes: every disk method, the sphere, annulus, rectangle,
    /// torus and hyperbolic maps, a cone flattening and curvature flows, with pictures.
    Demo(commands::demo::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info(args) => commands::info::run(&args),
        Command::Convert(args) => commands::convert::run(&args),
        Command::Repair(args) => commands::repair::run(&args),
        Command::Disk(args) => commands::disk::run(&args),
        Command::Sphere(args) => commands::sphere::run(&args),
        Command::Annulus(args) => commands::annulus::run(&args),
        Command::Rectangle(args) => commands::rectangle::run(&args),
        Command::Torus(args) => commands::torus::run(&args),
        Command::CircleDomain(args) => commands::circle_domain::run(&args),
        Command::Slit(args) => commands::slit::run(&args),
        Command::Hyperbolic(args) => commands::hyperbolic::run(&args),
        Command::Flatten(args) => commands::flatten::run(&args),
        Command::Ricci(args) => commands::ricci::run(&args),
        Command::Register(args) => commands::register::run(&args),
        Command::RegisterImages(args) => commands::register_images::run(&args),
        Command::Beltrami(args) => commands::beltrami::run(&args),
        Command::Qc(args) => commands::qc::run(&args),
        Command::Route(args) => commands::route::run(&args),
        Command::Remesh(args) => commands::remesh::run(&args),
        Command::Quality(args) => commands::quality::run(&args),
        Command::Demo(args) => commands::demo::run(&args),
        Command::Batch(args) => commands::batch::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if let Some(failed) = err.downcast_ref::<commands::batch::JobsFailed>() {
                eprintln!("koebe: {failed}");
                return ExitCode::from(failed.exit_status());
            }
            if let Some(stopped) = err.downcast_ref::<commands::batch::Interrupted>() {
                eprintln!("koebe: {stopped}");
                return ExitCode::from(stopped.exit_status());
            }
            eprintln!("koebe: error: {}", one_line(&err));
            ExitCode::from(1)
        }
    }
}

/// An error in one line: the chain of causes joined, outermost first, each said once (an error
/// that shows its source in its own message is not followed by that source again).
pub(crate) fn one_line(err: &anyhow::Error) -> String {
    let mut message = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if message.contains(&text) {
            continue;
        }
        if !message.is_empty() {
            message.push_str(": ");
        }
        message.push_str(&text);
    }
    message
}
