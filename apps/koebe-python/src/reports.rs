//! Reports: the JSON objects the command line writes with `--report`, built from the library's
//! result types with the same keys, and handed to Python as plain dictionaries.

use koebe_conformal::DistortionReport;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::{json, Map, Value};

/// A report under construction: the map's own fields first, in the command line's order.
pub struct Report(Map<String, Value>);

impl Report {
    /// A report that starts with `key: value` pairs of `head` (a JSON object).
    pub fn new(head: Value) -> Self {
        match head {
            Value::Object(map) => Self(map),
            other => {
                let mut map = Map::new();
                map.insert("value".into(), other);
                Self(map)
            }
        }
    }

    /// Adds (or replaces) one field.
    pub fn set(&mut self, key: &str, value: Value) -> &mut Self {
        self.0.insert(key.to_string(), value);
        self
    }

    /// Removes one field, returning it.
    pub fn take(&mut self, key: &str) -> Option<Value> {
        self.0.remove(key)
    }

    /// Adds the fields every map reports about the mesh: `input` (the caller's label, `null`
    /// for arrays), `vertices`, `faces` and `seconds`.
    pub fn with_mesh(&mut self, vertices: usize, faces: usize, seconds: f64) -> &mut Self {
        self.set("input", Value::Null)
            .set("vertices", json!(vertices))
            .set("faces", json!(faces))
            .set("seconds", json!(seconds))
    }

    /// Adds the DESIGN section 5 measures: `flipped_faces`, the bijectivity certificate
    /// (`bijective`, `degenerate_faces`, `boundary_intersections`, `wound_vertices`), and
    /// `qc_distortion`, `beltrami_abs`, `angle_error_deg`, `log_area_ratio` (each with `mean`,
    /// `p95`, `max`); `beltrami` false leaves `beltrami_abs` out (the sphere report has none).
    pub fn with_distortion(&mut self, d: &DistortionReport, beltrami: bool) -> &mut Self {
        self.set("flipped_faces", json!(d.flipped_faces))
            .set("bijective", json!(d.bijective))
            .set("degenerate_faces", json!(d.degenerate_faces))
            .set("boundary_intersections", json!(d.boundary_intersections))
            .set("wound_vertices", json!(d.wound_vertices))
            .set("qc_distortion", json!(d.qc_distortion));
        if beltrami {
            self.set("beltrami_abs", json!(d.beltrami_abs));
        }
        self.set("angle_error_deg", json!(d.angle_error_deg))
            .set("log_area_ratio", json!(d.log_area_ratio))
    }

    /// The finished report.
    pub fn value(self) -> Value {
        Value::Object(self.0)
    }
}

/// A JSON value as the Python object `json.loads` would give for the same text (non-finite
/// numbers are `null` in both, as serde_json writes them).
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(fields) => {
            let dict = PyDict::new(py);
            for (k, v) in fields {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}
