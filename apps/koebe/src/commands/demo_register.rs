//! The demo's registration section: the bundled ICT face with its 68 Multi-PIE landmarks
//! registered onto a smooth deformation of itself (jaw opening and a smile; the same vertices,
//! so the identity is the truth), and a synthetic image pair (a pattern and its copy warped by a
//! known smooth diffeomorphism, four landmarks at known places) registered by landmarks and
//! intensity. Each writes its report and picture under `register/` and a row of the section's
//! table (`register/summary.md`).

use crate::commands::demo::Section;
use crate::commands::register::picture::draw as registration_picture;
use crate::commands::register_images::files::write_image;
use crate::commands::register_images::picture::draw as image_picture;
use crate::output::write_json;
use anyhow::{Context, Result};
use koebe_job::{
    register_image_pair, register_meshes, RegisterDomain, RegisterImagesInput,
    RegisterImagesOptions, RegisterInput, RegisterOptions, RegisterPair, Registered,
};
use koebe_mesh::io::{read_mesh_from_bytes, MeshFormat};
use koebe_qc::synthetic::{jaw_opening_and_smile, warped_image_pair};
use koebe_qc::RegistrationPrior;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

const ICT_FACE: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../data/face/face_area_generic_neutral_mesh.obj.gz"
));

const ICT_LANDMARKS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../data/face/landmarks_multipie68.txt"
));

/// Side of the synthetic images, in pixels.
const IMAGE_SIDE: usize = 256;

/// Runs both registrations into `out/register/`; returns the section's table (Markdown), also
/// written as `register/summary.md`.
pub fn run(out: &Path) -> Result<String> {
    let mut section = Section::open(
        out,
        "register",
        "| pair | size | landmarks | folds | mean abs(mu) | landmark error max | error | baseline or before | seconds |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    )?;
    face(&section.dir, &mut section.table)?;
    eprint!(".");
    images(&section.dir, &mut section.table)?;
    eprint!(".");
    section.finish()
}

/// The ICT face onto its jaw opening and smile, through the unit disk with the spline prior.
fn face(dir: &Path, table: &mut String) -> Result<()> {
    let source = read_mesh_from_bytes(ICT_FACE, MeshFormat::Obj)
        .context("bundled ICT face")?
        .mesh;
    let target = jaw_opening_and_smile(&source)?;
    let landmarks: Vec<(u32, u32)> = ICT_LANDMARKS
        .lines()
        .filter_map(|l| {
            let content = l.split('#').next()?.trim();
            let vertex = content.split_whitespace().nth(1)?.parse::<u32>().ok()?;
            Some((vertex, vertex))
        })
        .collect();
    let input = RegisterInput {
        surfaces: RegisterPair::new(&source, &target)
            .named("ict_face", "ict_face (jaw opened, smiling)"),
        landmarks: &landmarks,
        curves: &[],
        features: None,
    };
    let options = RegisterOptions {
        domain: RegisterDomain::Disk,
        prior: RegistrationPrior::Spline,
        identity_truth: true,
    };
    let outcome =
        register_meshes(&input, &options, |_| true).context("cannot register the ICT face")?;
    let r = &outcome.report;
    write_json(&dir.join("ict_face.register.json"), r)?;
    if let Registered::Disk(disk) = &outcome.registered {
        registration_picture(&dir.join("ict_face.register.png"), &input, disk)?;
    }
    let number = |key: &str| r[key].as_f64().unwrap_or(f64::NAN);
    let _ = writeln!(
        table,
        "| ICT face onto its jaw opening and smile (vertex error) | {} faces | {} | {} | {:.4} | {:.2e} | {:.4e} | {:.4e} | {:.3} |",
        source.face_count(),
        landmarks.len(),
        r["folds"],
        number("mu_mean"),
        number("landmark_error_max"),
        number("vertex_error_mean"),
        number("baseline_error_mean"),
        outcome.seconds
    );
    Ok(())
}

/// Concentric ripples around two centres over a soft gradient, in `[0, 1]`, at relative
/// coordinates `(s, t)`.
fn ripples(s: f64, t: f64) -> f64 {
    let ring = |cx: f64, cy: f64| {
        let r = ((s - cx).powi(2) + (t - cy).powi(2)).sqrt();
        (2.0 * PI * 6.0 * r).cos() * (-r * r / 0.08).exp()
    };
    (0.5 + 0.2 * ring(0.35, 0.4) + 0.2 * ring(0.68, 0.62) + 0.1 * (s - t)).clamp(0.0, 1.0)
}

/// A smooth diffeomorphism of the square of side `side` (pixels) keeping its sides on their
/// lines: a swirl about the centre of up to 4% of the side.
fn swirl(p: [f64; 2], side: f64) -> [f64; 2] {
    let (s, t) = (p[0] / side, p[1] / side);
    let bump = (PI * s).sin().powi(2) * (PI * t).sin().powi(2);
    let a = 0.04 * side * bump;
    [
        p[0] - a * (PI * (t - 0.5)).sin(),
        p[1] + a * (PI * (s - 0.5)).sin(),
    ]
}

/// The ripple image against its swirled copy, with four landmarks.
fn images(dir: &Path, table: &mut String) -> Result<()> {
    let side = (IMAGE_SIDE - 1) as f64;
    let (moving, fixed, landmarks) = warped_image_pair(
        IMAGE_SIDE,
        ripples,
        |p| swirl(p, side),
        &[[0.3, 0.3], [0.7, 0.3], [0.7, 0.7], [0.3, 0.7]],
    )?;
    let input = RegisterImagesInput {
        images: RegisterPair::new(&moving, &fixed)
            .named("ripples (synthetic)", "ripples swirled (synthetic)"),
        landmarks: &landmarks,
    };
    let outcome = register_image_pair(&input, &RegisterImagesOptions::default())
        .context("cannot register the synthetic image pair")?;
    let (registration, warped, seconds) = (&outcome.registration, &outcome.warped, outcome.seconds);
    write_image(&dir.join("ripples.moving.png"), &moving, 8)?;
    write_image(&dir.join("ripples.fixed.png"), &fixed, 8)?;
    write_image(&dir.join("ripples.warped.png"), warped, 8)?;
    image_picture(&dir.join("ripples.register-images.png"), &input, &outcome)?;
    let r = &registration.report;
    let mut report = outcome.report.clone();
    report["input"] = "ripples (synthetic)".into();
    write_json(&dir.join("ripples.register-images.json"), &report)?;
    let _ = writeln!(
        table,
        "| ripples onto their swirl (mean intensity error) | {IMAGE_SIDE}x{IMAGE_SIDE} pixels | {} | {} | {:.4} | {:.2e} | {:.4e} | {:.4e} | {seconds:.3} |",
        landmarks.len(),
        r.folds,
        r.mu_mean,
        r.landmark_error_max,
        r.intensity_error_after,
        r.intensity_error_before,
    );
    Ok(())
}
