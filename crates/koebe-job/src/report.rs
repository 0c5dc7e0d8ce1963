//! What the map reports share: the distortion fields.

use koebe_conformal::DistortionReport;
use koebe_mesh::TriMesh;
use serde_json::{json, Map, Value};

/// The DESIGN section 5 measures as report fields: `flipped_faces`, and `qc_distortion`,
/// `beltrami_abs`, `angle_error_deg`, `log_area_ratio`, each with `mean`, `p95` and `max`; then the
/// bijectivity certificate (see [`certificate_fields`]).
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
    let mut map = into_map(head);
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

/// What every map report starts with: the mesh mapped, its name and the map's time.
#[derive(Clone, Copy, Debug)]
pub struct ReportHead<'a> {
    /// The mesh file's name (the report's `input`); `None` (`null`) for a mesh that is no file.
    pub input: Option<&'a str>,
    /// The mesh mapped (`vertices`, `faces`).
    pub mesh: &'a TriMesh,
    /// Seconds the map took (`seconds`).
    pub seconds: f64,
}

impl<'a> ReportHead<'a> {
    /// The head of the report of a map of the mesh of `head`.
    pub fn new(input: Option<&'a str>, mesh: &'a TriMesh, seconds: f64) -> Self {
        Self {
            input,
            mesh,
            seconds,
        }
    }

    /// A report object: `{key: name}` (the map or method), `input`, `vertices`, `faces` and
    /// `seconds`, then `fields` (the map's own, a JSON object).
    pub(crate) fn with(&self, key: &str, name: impl Into<String>, fields: Value) -> Value {
        let mut map = Map::new();
        map.insert(key.into(), Value::String(name.into()));
        map.insert("input".into(), json!(self.input));
        map.insert("vertices".into(), json!(self.mesh.vertex_count()));
        map.insert("faces".into(), json!(self.mesh.face_count()));
        map.insert("seconds".into(), json!(self.seconds));
        followed_by(Value::Object(map), into_map(fields))
    }
}

fn into_map(value: Value) -> Map<String, Value> {
    match value {
        Value::Object(m) => m,
        other => {
            let mut m = Map::new();
            m.insert("value".into(), other);
            m
        }
    }
}
