//! What the map commands share: the distortion fields of their reports and of their printout.

use koebe_conformal::DistortionReport;
use serde_json::{json, Map, Value};

/// The DESIGN section 5 measures as report fields: `flipped_faces`, and `qc_distortion`,
/// `beltrami_abs`, `angle_error_deg`, `log_area_ratio`, each with `mean`, `p95` and `max`; then the
/// bijectivity certificate: `bijective` and the counts behind it.
pub fn distortion_fields(d: &DistortionReport) -> Map<String, Value> {
    let mut map = Map::new();
    map.insert("flipped_faces".into(), json!(d.flipped_faces));
    map.extend(certificate_fields(d));
    map.insert("qc_distortion".into(), json!(d.qc_distortion));
    map.insert("beltrami_abs".into(), json!(d.beltrami_abs));
    map.insert("angle_error_deg".into(), json!(d.angle_error_deg));
    map.insert("log_area_ratio".into(), json!(d.log_area_ratio));
    map
}

/// The bijectivity certificate as report fields: `bijective`, `degenerate_faces`,
/// `boundary_intersections`, `wound_vertices`.
pub fn certificate_fields(d: &DistortionReport) -> Map<String, Value> {
    let mut map = Map::new();
    map.insert("bijective".into(), json!(d.bijective));
    map.insert("degenerate_faces".into(), json!(d.degenerate_faces));
    map.insert(
        "boundary_intersections".into(),
        json!(d.boundary_intersections),
    );
    map.insert("wound_vertices".into(), json!(d.wound_vertices));
    map
}

/// A report object: `head` (the map's own fields, in order) followed by the distortion fields.
pub fn report(head: Value, d: &DistortionReport) -> Value {
    let mut map = match head {
        Value::Object(m) => m,
        other => {
            let mut m = Map::new();
            m.insert("value".into(), other);
            m
        }
    };
    map.extend(distortion_fields(d));
    Value::Object(map)
}

/// Prints the two distortion lines every map command ends with.
pub fn print_distortion(d: &DistortionReport) {
    println!(
        "  flipped faces {}   quasiconformal distortion mean {:.4} p95 {:.4} max {:.4}",
        d.flipped_faces, d.qc_distortion.mean, d.qc_distortion.p95, d.qc_distortion.max
    );
    println!(
        "  angle error (deg) mean {:.4} max {:.3}   log area ratio mean {:.4} max {:.3}",
        d.angle_error_deg.mean, d.angle_error_deg.max, d.log_area_ratio.mean, d.log_area_ratio.max
    );
    print_certificate(d);
}

/// Prints whether the map is certified bijective, and what stands against it if not.
pub fn print_certificate(d: &DistortionReport) {
    if d.bijective {
        println!("  bijective: yes");
    } else {
        println!(
            "  bijective: no ({} flipped, {} degenerate faces, {} boundary intersections, {} wound vertices)",
            d.flipped_faces, d.degenerate_faces, d.boundary_intersections, d.wound_vertices
        );
    }
}
