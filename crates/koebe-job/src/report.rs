//! What the map reports share: the distortion fields.

use koebe_conformal::DistortionReport;
use serde_json::{json, Map, Value};

/// The DESIGN section 5 measures as report fields: `flipped_faces`, and `qc_distortion`,
/// `beltrami_abs`, `angle_error_deg`, `log_area_ratio`, each with `mean`, `p95` and `max`; then the
/// bijectivity certificate (see [`certificate_fields`]).
pub(crate) fn distortion_fields(d: &DistortionReport) -> Map<String, Value> {
    let mut map = Map::new();
    map.insert("flipped_faces".into(), json!(d.flipped_faces));
    map.extend(certificate_fields(d));
    map.insert("qc_distortion".into(), json!(d.qc_distortion));
    map.insert("beltrami_abs".into(), json!(d.beltrami_abs));
    map.insert("angle_error_deg".into(), json!(d.angle_error_deg));
    map.insert("log_area_ratio".into(), json!(d.log_area_ratio));
    map
}

/// A report object: `head` (the map's own fields, in order) followed by the distortion fields.
pub(crate) fn with_distortion(head: Value, d: &DistortionReport) -> Value {
    followed_by(head, distortion_fields(d))
}

/// A report object: `head` (the map's own fields with the distortion's) followed by the
/// bijectivity certificate.
pub(crate) fn with_certificate(head: Value, d: &DistortionReport) -> Value {
    followed_by(head, certificate_fields(d))
}

fn followed_by(head: Value, fields: Map<String, Value>) -> Value {
    let mut map = match head {
        Value::Object(m) => m,
        other => {
            let mut m = Map::new();
            m.insert("value".into(), other);
            m
        }
    };
    map.extend(fields);
    Value::Object(map)
}

/// The bijectivity certificate as report fields: `bijective`, `degenerate_faces`,
/// `boundary_intersections`, `wound_vertices`.
pub(crate) fn certificate_fields(d: &DistortionReport) -> Map<String, Value> {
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
