//! The deployment field: a polygon with polygonal holes (lakes, buildings), read from a simple
//! text format or from GeoJSON, validated with the `geo` crate's polygon rules.
//!
//! Text format (one item a line, `#` starts a comment, blank lines ignored):
//!
//! ```text
//! outer          # the field's boundary follows
//! 0 0
//! 100 0
//! 100 60
//! 0 60
//! hole           # a hole follows (as many as needed)
//! 40 20
//! 60 20
//! 50 40
//! ```
//!
//! Coordinates are two numbers separated by spaces or a comma. A ring need not repeat its first
//! point; its orientation does not matter.

use crate::error::RouteError;
use geo::algorithm::validation::{InvalidPolygon, RingRole};
use geo::{
    Area, BoundingRect, Contains, Coord, Intersects, Line, LineString, Point, Polygon, Validation,
};
use serde_json::Value;

/// A field: the outer boundary and the holes, each a ring of points `[x, y]` (not closed: the
/// last point connects to the first).
#[derive(Clone, Debug)]
pub struct Field {
    outer: Vec<[f64; 2]>,
    holes: Vec<Vec<[f64; 2]>>,
    polygon: Polygon<f64>,
}

impl Field {
    /// The field with boundary `outer` and holes `holes` (rings of `[x, y]`, any orientation,
    /// the first point not repeated at the end). Checked with `geo`'s polygon validation: fails
    /// with [`RouteError::InvalidField`] naming the ring that has fewer than 3 distinct points, a
    /// non-finite coordinate, or crosses itself, a hole not inside the outer boundary, or two
    /// rings that cross.
    pub fn new(outer: Vec<[f64; 2]>, holes: Vec<Vec<[f64; 2]>>) -> Result<Self, RouteError> {
        let ring = |points: &[[f64; 2]]| {
            let mut coords: Vec<Coord<f64>> =
                points.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
            if let Some(&first) = coords.first() {
                coords.push(first);
            }
            LineString::new(coords)
        };
        let polygon = Polygon::new(ring(&outer), holes.iter().map(|h| ring(h)).collect());
        if let Some(problem) = polygon.validation_errors().into_iter().next() {
            return Err(invalid_field(&problem));
        }
        Ok(Self {
            outer,
            holes,
            polygon,
        })
    }

    /// Reads a field from the text format of the module documentation; `source_name` names it
    /// in errors. Fails with [`RouteError::Parse`] naming the line of a malformed coordinate or
    /// a coordinate before any `outer`/`hole` line, and as [`Field::new`].
    pub fn from_text(text: &str, source_name: &str) -> Result<Self, RouteError> {
        let mut outer: Option<Vec<[f64; 2]>> = None;
        let mut holes: Vec<Vec<[f64; 2]>> = Vec::new();
        let mut current: Option<&mut Vec<[f64; 2]>> = None;
        let parse_error = |line: usize, reason: String| RouteError::Parse {
            source_name: source_name.to_string(),
            line,
            reason,
        };
        for (index, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            match line.to_ascii_lowercase().as_str() {
                "outer" | "field" => {
                    if outer.is_some() {
                        return Err(parse_error(
                            index + 1,
                            "a second outer boundary (a field has one)".into(),
                        ));
                    }
                    outer = Some(Vec::new());
                    current = outer.as_mut();
                    continue;
                }
                "hole" => {
                    holes.push(Vec::new());
                    current = holes.last_mut();
                    continue;
                }
                _ => {}
            }
            let point = parse_point(line).map_err(|reason| parse_error(index + 1, reason))?;
            match current.as_deref_mut() {
                Some(ring) => ring.push(point),
                None => {
                    return Err(parse_error(
                        index + 1,
                        "a coordinate before any 'outer' or 'hole' line".into(),
                    ))
                }
            }
        }
        let Some(outer) = outer else {
            return Err(parse_error(0, "no 'outer' boundary".into()));
        };
        Self::new(outer, holes)
    }

    /// Reads a field from GeoJSON: a `Polygon` geometry (first ring the boundary, the others
    /// holes), or a `Feature` or the first polygon feature of a `FeatureCollection`. Fails with
    /// [`RouteError::Parse`] for text that is not such GeoJSON (saying which member is missing
    /// or malformed), and as [`Field::new`].
    pub fn from_geojson(text: &str, source_name: &str) -> Result<Self, RouteError> {
        let parse_error = |reason: String| RouteError::Parse {
            source_name: source_name.to_string(),
            line: 0,
            reason,
        };
        let value: Value = serde_json::from_str(text).map_err(|e| RouteError::Parse {
            source_name: source_name.to_string(),
            line: e.line(),
            reason: format!("not JSON: {e}"),
        })?;
        let polygon = find_polygon(&value).ok_or_else(|| {
            parse_error("no GeoJSON Polygon (a geometry, a Feature or a FeatureCollection)".into())
        })?;
        let rings = polygon
            .get("coordinates")
            .and_then(Value::as_array)
            .ok_or_else(|| parse_error("the Polygon has no 'coordinates' array".into()))?;
        let mut parsed = Vec::with_capacity(rings.len());
        for (r, ring) in rings.iter().enumerate() {
            let points = ring.as_array().ok_or_else(|| {
                parse_error(format!(
                    "ring {r} of the Polygon is not an array of positions"
                ))
            })?;
            let mut out = Vec::with_capacity(points.len());
            for (k, p) in points.iter().enumerate() {
                let xy = p
                    .as_array()
                    .and_then(|a| Some([a.first()?.as_f64()?, a.get(1)?.as_f64()?]));
                out.push(
                    xy.ok_or_else(|| parse_error(format!("ring {r}, position {k} is not [x, y]")))?,
                );
            }
            // GeoJSON rings repeat their first position at the end.
            if out.len() > 1 && out.first() == out.last() {
                out.pop();
            }
            parsed.push(out);
        }
        if parsed.is_empty() {
            return Err(parse_error("the Polygon has no rings".into()));
        }
        let outer = parsed.remove(0);
        Self::new(outer, parsed)
    }

    /// Reads a field from text in either format: GeoJSON when it starts with `{`, else the text
    /// format. Fails as [`Field::from_geojson`] or [`Field::from_text`].
    pub fn parse(text: &str, source_name: &str) -> Result<Self, RouteError> {
        if text.trim_start().starts_with('{') {
            Self::from_geojson(text, source_name)
        } else {
            Self::from_text(text, source_name)
        }
    }

    /// A rectangle `[x0, x1] x [y0, y1]` with the given holes. Fails as [`Field::new`].
    pub fn rectangle(
        min: [f64; 2],
        max: [f64; 2],
        holes: Vec<Vec<[f64; 2]>>,
    ) -> Result<Self, RouteError> {
        Self::new(vec![min, [max[0], min[1]], max, [min[0], max[1]]], holes)
    }

    /// A square `[0, side]^2` with a concave lake that has a sharp spike into the field and a
    /// rectangular building: the field of the routing benchmark and of the demo. Fails as
    /// [`Field::new`] (for a side that is not positive and finite).
    pub fn lake_and_building(side: f64) -> Result<Self, RouteError> {
        let p = |x: f64, y: f64| [x * side, y * side];
        let lake = vec![
            p(0.2, 0.25),
            p(0.45, 0.2),
            p(0.5, 0.45),
            p(0.35, 0.35),
            p(0.25, 0.5),
        ];
        let building = vec![p(0.6, 0.6), p(0.8, 0.6), p(0.8, 0.7), p(0.6, 0.7)];
        Self::rectangle([0.0, 0.0], [side, side], vec![lake, building])
    }

    /// The outer boundary as given.
    pub fn outer(&self) -> &[[f64; 2]] {
        &self.outer
    }

    /// The holes as given.
    pub fn holes(&self) -> &[Vec<[f64; 2]>] {
        &self.holes
    }

    /// Whether `p` lies in the field: inside the outer boundary and outside every hole (points
    /// on a boundary are not inside).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        self.polygon.contains(&Point::new(p[0], p[1]))
    }

    /// Whether the triangle with corners `t` lies in the field: its centroid inside, no side
    /// meeting a boundary ring (the outer one or a hole's), and no ring vertex inside it (a
    /// hole smaller than the triangle). A triangle of nodes that bridges a hole or a bay of the
    /// outer boundary is not in the field.
    pub fn contains_triangle(&self, t: [[f64; 2]; 3]) -> bool {
        let centroid = [
            (t[0][0] + t[1][0] + t[2][0]) / 3.0,
            (t[0][1] + t[1][1] + t[2][1]) / 3.0,
        ];
        if !self.contains(centroid) {
            return false;
        }
        let coord = |p: [f64; 2]| Coord { x: p[0], y: p[1] };
        let (lo, hi) = t.iter().fold(
            ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
            |(lo, hi), p| {
                (
                    [lo[0].min(p[0]), lo[1].min(p[1])],
                    [hi[0].max(p[0]), hi[1].max(p[1])],
                )
            },
        );
        let sides = [0, 1, 2].map(|c| Line::new(coord(t[c]), coord(t[(c + 1) % 3])));
        let triangle = geo::Triangle::new(coord(t[0]), coord(t[1]), coord(t[2]));
        std::iter::once(&self.outer).chain(&self.holes).all(|ring| {
            let m = ring.len();
            (0..m).all(|k| {
                let (a, b) = (ring[k], ring[(k + 1) % m]);
                let apart = a[0].max(b[0]) < lo[0]
                    || a[0].min(b[0]) > hi[0]
                    || a[1].max(b[1]) < lo[1]
                    || a[1].min(b[1]) > hi[1];
                apart
                    || (!sides
                        .iter()
                        .any(|s| s.intersects(&Line::new(coord(a), coord(b))))
                        && !triangle.contains(&Point::new(a[0], a[1])))
            })
        })
    }

    /// The area of the field (outer area less the holes').
    pub fn area(&self) -> f64 {
        self.polygon.unsigned_area()
    }

    /// The bounding box `(min, max)` of the outer boundary.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self.polygon.bounding_rect() {
            Some(r) => ([r.min().x, r.min().y], [r.max().x, r.max().y]),
            None => ([0.0; 2], [0.0; 2]),
        }
    }
}

/// The ring named as in errors: "outer boundary" or "hole K" (1-based).
fn ring_name(role: &RingRole) -> String {
    match role {
        RingRole::Exterior => "outer boundary".to_string(),
        RingRole::Interior(k) => format!("hole {}", k + 1),
    }
}

fn invalid_field(problem: &InvalidPolygon) -> RouteError {
    let (ring, reason) = match problem {
        InvalidPolygon::TooFewPointsInRing(r) => {
            (ring_name(r), "has fewer than 3 distinct points".to_string())
        }
        InvalidPolygon::SelfIntersection(r) => (ring_name(r), "intersects itself".to_string()),
        InvalidPolygon::NonFiniteCoord(r, i) => (
            ring_name(r),
            format!("point {} has a non-finite coordinate", i.0 + 1),
        ),
        InvalidPolygon::InteriorRingNotContainedInExteriorRing(r) => {
            (ring_name(r), "is not inside the outer boundary".to_string())
        }
        InvalidPolygon::IntersectingRingsOnALine(a, b)
        | InvalidPolygon::IntersectingRingsOnAnArea(a, b) => {
            (ring_name(a), format!("crosses {}", ring_name(b)))
        }
    };
    RouteError::InvalidField { ring, reason }
}

/// `x y` or `x,y` as a point; the error says what is wrong.
fn parse_point(line: &str) -> Result<[f64; 2], String> {
    let fields: Vec<&str> = line
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect();
    if fields.len() != 2 {
        return Err(format!(
            "expected two coordinates 'x y', found {} fields in '{line}'",
            fields.len()
        ));
    }
    let mut p = [0.0; 2];
    for (k, f) in fields.iter().enumerate() {
        p[k] = f
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("'{f}' is not a finite number"))?;
    }
    Ok(p)
}

/// The first GeoJSON Polygon object in `value` (itself, a Feature's geometry, or the first
/// polygon feature of a FeatureCollection).
fn find_polygon(value: &Value) -> Option<&Value> {
    match value.get("type")?.as_str()? {
        "Polygon" => Some(value),
        "Feature" => find_polygon(value.get("geometry")?),
        "FeatureCollection" => value
            .get("features")?
            .as_array()?
            .iter()
            .find_map(find_polygon),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIELD: &str =
        "# a field with a lake\nouter\n0 0\n10 0\n10 10\n0 10\nhole\n4 4\n6,4\n5 6\n";

    #[test]
    fn text_field_contains_and_area() {
        let f = Field::from_text(FIELD, "f.txt").unwrap();
        assert_eq!(f.holes().len(), 1);
        assert!((f.area() - (100.0 - 2.0)).abs() < 1e-12);
        assert!(f.contains([1.0, 1.0]));
        assert!(!f.contains([5.0, 5.0]));
        assert!(!f.contains([11.0, 5.0]));
        assert_eq!(f.bounds(), ([0.0, 0.0], [10.0, 10.0]));
    }

    #[test]
    fn geojson_field_matches_text() {
        let json = r#"{"type":"Feature","properties":{},"geometry":{"type":"Polygon",
            "coordinates":[[[0,0],[10,0],[10,10],[0,10],[0,0]],[[4,4],[6,4],[5,6],[4,4]]]}}"#;
        let f = Field::parse(json, "f.geojson").unwrap();
        let g = Field::from_text(FIELD, "f.txt").unwrap();
        assert_eq!(f.outer(), g.outer());
        assert_eq!(f.holes(), g.holes());
    }

    #[test]
    fn bad_fields_are_named() {
        let bowtie = "outer\n0 0\n10 10\n10 0\n0 10\n";
        let e = Field::from_text(bowtie, "bowtie.txt")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("outer boundary") && e.contains("intersects itself"),
            "{e}"
        );
        let outside =
            "outer\n0 0\n10 0\n10 10\n0 10\nhole\n4 4\n6 4\n5 6\nhole\n20 20\n22 20\n21 22\n";
        let e = Field::from_text(outside, "o.txt").unwrap_err().to_string();
        assert!(e.contains("hole 2") && e.contains("not inside"), "{e}");
        let e = Field::from_text("outer\n0 0\n1 x\n", "x.txt")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.txt, line 3") && e.contains("'x'"), "{e}");
        let e = Field::from_text("1 2\n", "y.txt").unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
        let e = Field::parse("{\"type\":\"Point\"}", "p.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no GeoJSON Polygon"), "{e}");
    }
}
