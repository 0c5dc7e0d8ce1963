//! The few lines a person reads after a job: what was mapped, in how long, the map's conformal
//! invariant and its distortion, all taken from the report (so a job run from a manifest, the
//! command line and the demo say the same thing).

use crate::{JobOutcome, MapCommand};
use serde_json::Value;
use std::f64::consts::PI;

/// The report's number at `key` (NaN when missing or null).
fn num(report: &Value, key: &str) -> f64 {
    report[key].as_f64().unwrap_or(f64::NAN)
}

/// The report's count at `key` (0 when missing).
fn count(report: &Value, key: &str) -> u64 {
    report[key].as_u64().unwrap_or(0)
}

/// The length of the report's array at `key` (0 when missing).
fn len(report: &Value, key: &str) -> usize {
    report[key].as_array().map_or(0, Vec::len)
}

/// `[mean, p95, max]` of the distortion measure `key` (`qc_distortion`, `angle_error_deg`,
/// `log_area_ratio`): as measured, else as reported.
fn measure(outcome: &JobOutcome, key: &str) -> [f64; 3] {
    if let Some(d) = &outcome.distortion {
        let s = match key {
            "qc_distortion" => d.qc_distortion,
            "angle_error_deg" => d.angle_error_deg,
            _ => d.log_area_ratio,
        };
        return [s.mean, s.p95, s.max];
    }
    ["mean", "p95", "max"].map(|which| outcome.report[key][which].as_f64().unwrap_or(f64::NAN))
}

/// The count of flipped faces: as measured, else as reported.
fn flipped(outcome: &JobOutcome) -> u64 {
    outcome.distortion.as_ref().map_or_else(
        || count(&outcome.report, "flipped_faces"),
        |d| d.flipped_faces as u64,
    )
}

/// The first line: `{what} of {input} ({V} vertices, {F} faces) in {seconds} s`.
fn headline(what: &str, report: &Value) -> String {
    format!(
        "{what} of {} ({} vertices, {} faces) in {:.3} s",
        report["input"].as_str().unwrap_or("the mesh"),
        count(report, "vertices"),
        count(report, "faces"),
        num(report, "seconds")
    )
}

/// The distortion lines of a planar map: the measures, then the bijectivity certificate.
fn distortion_lines(outcome: &JobOutcome) -> [String; 3] {
    let [qc_mean, qc_p95, qc_max] = measure(outcome, "qc_distortion");
    let [angle_mean, _, angle_max] = measure(outcome, "angle_error_deg");
    let [area_mean, _, area_max] = measure(outcome, "log_area_ratio");
    [
        format!(
            "  flipped faces {}   quasiconformal distortion mean {qc_mean:.4} p95 {qc_p95:.4} max {qc_max:.4}",
            flipped(outcome)
        ),
        format!(
            "  angle error (deg) mean {angle_mean:.4} max {angle_max:.3}   log area ratio mean {area_mean:.4} max {area_max:.3}"
        ),
        certificate_line(outcome),
    ]
}

/// Whether the map is certified bijective, and what stands against it if not.
fn certificate_line(outcome: &JobOutcome) -> String {
    let report = &outcome.report;
    let (bijective, degenerate, crossings, wound) = match &outcome.distortion {
        Some(d) => (
            d.bijective,
            d.degenerate_faces as u64,
            d.boundary_intersections as u64,
            d.wound_vertices as u64,
        ),
        None => (
            report["bijective"] == true,
            count(report, "degenerate_faces"),
            count(report, "boundary_intersections"),
            count(report, "wound_vertices"),
        ),
    };
    if bijective {
        "  bijective: yes".to_string()
    } else {
        format!(
            "  bijective: no ({} flipped, {degenerate} degenerate faces, {crossings} boundary intersections, {wound} wound vertices)",
            flipped(outcome)
        )
    }
}

/// The map's conformal invariant in one short phrase, as the demo table shows it (empty for
/// disk and sphere maps, which have none).
pub fn invariant(command: &MapCommand, report: &Value) -> String {
    match command {
        MapCommand::Rectangle(_) => format!("module {:.5}", num(report, "module")),
        MapCommand::Annulus(_) => format!("modulus {:.5}", num(report, "modulus")),
        MapCommand::Torus(_) => format!(
            "tau {:.5} + {:.5} i",
            report["tau"][0].as_f64().unwrap_or(f64::NAN),
            report["tau"][1].as_f64().unwrap_or(f64::NAN)
        ),
        MapCommand::CircleDomain(_) => format!(
            "{} circles, {} steps, circularity {:.1e}",
            len(report, "circles"),
            count(report, "iterations"),
            num(report, "max_circularity_error")
        ),
        MapCommand::Slit(_) => slit_line(report).trim().to_string(),
        MapCommand::Hyperbolic(_) => format!(
            "genus {}, area {:.6}",
            count(report, "genus"),
            num(report, "hyperbolic_area")
        ),
        MapCommand::Flatten(_) | MapCommand::Ricci(_) => format!(
            "{} cones, residual {:.1e}, {} iterations, {} flips",
            len(report, "cones"),
            num(report, "curvature_residual"),
            count(report, "iterations"),
            count(report, "flips")
        ),
        MapCommand::Disk(_) | MapCommand::Sphere(_) => String::new(),
    }
}

/// The slit domain in one line: the inner radius and the slits, or the rectangle and the slits.
fn slit_line(report: &Value) -> String {
    if report["map"] == "parallel_slit" {
        format!(
            "  rectangle {:.6} x {:.6}   {} vertical slits",
            num(report, "width"),
            num(report, "height"),
            len(report, "slits")
        )
    } else {
        format!(
            "  inner radius {:.6e}   {} circular slits",
            num(report, "inner_radius"),
            len(report, "slits")
        )
    }
}

/// The lines the `koebe` program prints after the job `command` ended with `outcome` (the files
/// written are not among them).
pub fn summary(command: &MapCommand, outcome: &JobOutcome) -> Vec<String> {
    let report = &outcome.report;
    let mut lines = Vec::new();
    match command {
        MapCommand::Disk(o) => lines.push(headline(&format!("{} map", o.method), report)),
        MapCommand::Sphere(o) => {
            let [angle_mean, angle_p95, angle_max] = measure(outcome, "angle_error_deg");
            let [qc_mean, _, qc_max] = measure(outcome, "qc_distortion");
            lines.push(format!(
                "{}, {} iterations",
                headline(&format!("sphere map ({})", o.refine), report),
                count(report, "iterations")
            ));
            lines.push(format!(
                "  flipped faces {}   angle error (deg) mean {angle_mean:.4} p95 {angle_p95:.4} max {angle_max:.3}",
                flipped(outcome)
            ));
            lines.push(format!(
                "  quasiconformal distortion mean {qc_mean:.4} max {qc_max:.3}   centroid norm {:.2e}",
                num(report, "centroid_norm")
            ));
            lines.push(certificate_line(outcome));
            return lines;
        }
        MapCommand::Annulus(_) => {
            lines.push(headline("annulus map", report));
            lines.push(format!(
                "  conformal modulus {:.6}   inner radius {:.6e}",
                num(report, "modulus"),
                num(report, "inner_radius")
            ));
        }
        MapCommand::Rectangle(o) => {
            let shape = if o.tube {
                "tube cut along its shortest seam"
            } else {
                "quadrilateral"
            };
            lines.push(headline(&format!("rectangle map ({shape})"), report));
            lines.push(format!(
                "  conformal module (height / width) {:.6}",
                num(report, "module")
            ));
        }
        MapCommand::CircleDomain(_) => {
            lines.push(headline("circle domain map", report));
            lines.push(format!(
                "  {} circles after {} steps   max circularity error {:.3e}",
                len(report, "circles"),
                count(report, "iterations"),
                num(report, "max_circularity_error")
            ));
            let circles = report["circles"].as_array().cloned().unwrap_or_default();
            for (k, c) in circles.iter().enumerate().skip(1) {
                lines.push(format!(
                    "  hole {k}: centre ({:.6}, {:.6}) radius {:.6}",
                    c["center"][0].as_f64().unwrap_or(f64::NAN),
                    c["center"][1].as_f64().unwrap_or(f64::NAN),
                    c["radius"].as_f64().unwrap_or(f64::NAN)
                ));
            }
        }
        MapCommand::Slit(o) => {
            lines.push(headline(&format!("{} slit map", o.kind), report));
            lines.push(slit_line(report));
        }
        MapCommand::Torus(_) => {
            let tau = [
                report["tau"][0].as_f64().unwrap_or(f64::NAN),
                report["tau"][1].as_f64().unwrap_or(f64::NAN),
            ];
            lines.push(headline("torus map", report));
            lines.push(format!(
                "  modulus tau = {:.6} {} {:.6} i",
                tau[0],
                if tau[1] < 0.0 { '-' } else { '+' },
                tau[1].abs()
            ));
        }
        MapCommand::Hyperbolic(_) => {
            let genus = count(report, "genus");
            lines.push(headline("hyperbolic uniformization", report));
            lines.push(format!(
                "  genus {genus}   hyperbolic area {:.9} (4 pi (g - 1) = {:.9})   relation error {:.3e}   {} Newton iterations",
                num(report, "hyperbolic_area"),
                4.0 * PI * (genus as f64 - 1.0),
                num(report, "relation_error"),
                count(report, "iterations")
            ));
        }
        MapCommand::Flatten(_) | MapCommand::Ricci(_) => {
            lines.push(headline(
                report["method"].as_str().unwrap_or("curvature flow"),
                report,
            ));
            lines.push(format!(
                "  {} Newton iterations   curvature residual {:.3e}   {} Ptolemy flips   {} cones",
                count(report, "iterations"),
                num(report, "curvature_residual"),
                count(report, "flips"),
                len(report, "cones")
            ));
            lines.extend(distortion_lines(outcome));
            let without = &report["log_area_ratio_without_cones"];
            if without.is_object() {
                lines.push(format!(
                    "  log area ratio without cones mean {:.4} max {:.3}",
                    without["mean"].as_f64().unwrap_or(f64::NAN),
                    without["max"].as_f64().unwrap_or(f64::NAN)
                ));
            }
            return lines;
        }
    }
    lines.extend(distortion_lines(outcome));
    lines
}
