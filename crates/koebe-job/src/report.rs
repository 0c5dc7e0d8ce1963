//! What the map reports share: the distortion fields.

use koebe_conformal::DistortionReport;
use serde_json::{json, Map, Value};

/// The DESIGN section 5 measures as report fields: `flipped_faces`, and `qc_distortion`,
/// `beltrami_abs`, `angle_error_deg`, `log_area_ratio`, each with `mean`, `p95` and `max`.
pub(crate) fn distortion_fields(d: &DistortionReport) -> Map<String, Value> {
    let mut map = Map::new();
    map.insert("flipped_faces".into(), json!(d.flipped_faces));
    map.insert("qc_distortion".into(), json!(d.qc_distortion));
    map.insert("beltrami_abs".into(), json!(d.beltrami_abs));
    map.insert("angle_error_deg".into(), json!(d.angle_error_deg));
    map.insert("log_area_ratio".into(), json!(d.log_area_ratio));
    map
}

/// A report object: `head` (the map's own fields, in order) followed by the distortion fields.
pub(crate) fn with_distortion(head: Value, d: &DistortionReport) -> Value {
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
