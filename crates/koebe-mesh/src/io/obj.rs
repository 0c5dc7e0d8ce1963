//! Wavefront OBJ: coordinates parsed by `tobj`, connectivity checked line by line.
//!
//! `tobj` renumbers vertices by first use and splits them per object or group, which would lose the
//! file's vertex order. So the coordinates are taken from two objects appended to the buffer handed to
//! `tobj`: one polygon through every position in file order and one through every texture coordinate
//! in file order. Their first-use order is the file order, so `tobj`'s output for them is exactly the
//! file's `v` and `vt` lists. The faces are read here, from the `f` lines, keeping their source line
//! numbers (which `tobj` does not report) for error messages and validation; `tobj` is handed only
//! the coordinate lines, so it does not parse the faces a second time.

use super::{content_lines, fan, parse_f64, push_f64s, ParseError, RawMesh};
use crate::trimesh::TriMesh;
use std::io::Write;

const POSITIONS_OBJECT: &str = "koebe-file-order-positions";
const TEXCOORDS_OBJECT: &str = "koebe-file-order-texcoords";

/// One `f` line: its 1-based line number and its corners (0-based position index, texture index).
struct FaceLine {
    line: u32,
    start: usize,
    len: usize,
}

pub(crate) fn read(content: &[u8]) -> Result<RawMesh, ParseError> {
    let mut scan = scan(content)?;
    // Before tobj, which would report an out-of-range index without saying where.
    for face in &scan.faces {
        let corners = scan
            .corners
            .get(face.start..face.start + face.len)
            .unwrap_or(&[]);
        if let Some(&(v, _)) = corners.iter().find(|&&(v, _)| v >= scan.position_count) {
            return Err(ParseError::line(
                face.line as usize,
                format!(
                    "face refers to vertex {} (1-based), but the file has {} vertices",
                    v.saturating_add(1),
                    scan.position_count
                ),
            ));
        }
    }
    let (positions, texcoords) = coordinates_through_tobj(content, &mut scan)?;
    if positions.len() != scan.position_count {
        return Err(ParseError::file(format!(
            "the file has {} `v` lines but {} positions were parsed",
            scan.position_count,
            positions.len()
        )));
    }

    let mut triangles = Vec::with_capacity(scan.corners.len() / 3);
    let mut face_lines = Vec::with_capacity(scan.corners.len() / 3);
    let mut polygons_triangulated = 0;
    let mut poly: Vec<u32> = Vec::new();
    for face in &scan.faces {
        let corners = scan
            .corners
            .get(face.start..face.start + face.len)
            .unwrap_or(&[]);
        poly.clear();
        poly.extend(corners.iter().map(|&(v, _)| v as u32));
        let added = fan(&poly, &mut triangles);
        face_lines.extend(std::iter::repeat_n(face.line, added));
        if face.len > 3 {
            polygons_triangulated += 1;
        }
    }

    let uv = per_vertex_uv(&scan, &texcoords);
    Ok(RawMesh {
        positions,
        triangles,
        polygons_triangulated,
        source_faces: Some(scan.faces.len()),
        welded_vertices: 0,
        face_lines: Some(face_lines),
        uv,
    })
}

struct Scan {
    position_count: usize,
    texcoord_count: usize,
    faces: Vec<FaceLine>,
    /// Corners of all faces, flattened: (position index, texture index or `usize::MAX`).
    corners: Vec<(usize, usize)>,
    /// The `v`, `vt` and `vn` lines, for `tobj` (faces are read here, so tobj need not).
    coordinate_lines: Vec<u8>,
}

/// Reads the `f` lines (resolving negative, relative indices against the counts so far) and counts
/// the `v` and `vt` lines.
fn scan(content: &[u8]) -> Result<Scan, ParseError> {
    let mut scan = Scan {
        position_count: 0,
        texcoord_count: 0,
        faces: Vec::new(),
        corners: Vec::new(),
        coordinate_lines: Vec::new(),
    };
    for item in content_lines(content) {
        let (line, text) = item?;
        let mut words = text.split_ascii_whitespace();
        let keyword = words.next();
        if matches!(keyword, Some("v" | "vt" | "vn")) {
            scan.coordinate_lines.extend_from_slice(text.as_bytes());
            scan.coordinate_lines.push(b'\n');
        }
        match keyword {
            Some("v") => scan.position_count += 1,
            Some("vt") => scan.texcoord_count += 1,
            Some("f") => {
                let start = scan.corners.len();
                for word in words {
                    let corner = parse_corner(word, &scan, line)?;
                    scan.corners.push(corner);
                }
                let len = scan.corners.len() - start;
                if len < 3 {
                    return Err(ParseError::line(
                        line,
                        format!("a face needs at least 3 corners, this one has {len}"),
                    ));
                }
                let line = u32::try_from(line).map_err(|_| {
                    ParseError::line(line, "too many lines for 32-bit line numbers")
                })?;
                scan.faces.push(FaceLine { line, start, len });
            }
            _ => {}
        }
    }
    Ok(scan)
}

/// Parses one face corner `v`, `v/vt`, `v//vn` or `v/vt/vn` into 0-based (v, vt).
fn parse_corner(word: &str, scan: &Scan, line: usize) -> Result<(usize, usize), ParseError> {
    let mut parts = word.split('/');
    let v_text = parts.next().unwrap_or("");
    let v = resolve_index(v_text, scan.position_count, line, word, "vertex")?;
    let vt = match parts.next() {
        Some(t) if !t.is_empty() => {
            let vt = resolve_index(t, scan.texcoord_count, line, word, "texture coordinate")?;
            if vt >= scan.texcoord_count {
                return Err(ParseError::line(
                    line,
                    format!(
                        "face corner {word:?} refers to texture coordinate {} (1-based), but only {} \
                         `vt` lines come before it",
                        vt + 1,
                        scan.texcoord_count
                    ),
                ));
            }
            vt
        }
        _ => usize::MAX,
    };
    Ok((v, vt))
}

/// Resolves a 1-based OBJ index (negative: relative to the `count` entries read so far) to 0-based.
fn resolve_index(
    text: &str,
    count: usize,
    line: usize,
    word: &str,
    what: &str,
) -> Result<usize, ParseError> {
    let x: i64 = text.parse().map_err(|_| {
        ParseError::line(
            line,
            format!("face corner {word:?}: {text:?} is not a {what} index (an integer)"),
        )
    })?;
    if x > 0 {
        Ok((x - 1) as usize)
    } else if x < 0 && x.unsigned_abs() as usize <= count {
        Ok(count - x.unsigned_abs() as usize)
    } else if x == 0 {
        Err(ParseError::line(
            line,
            format!("face corner {word:?}: {what} index 0 (OBJ indices start at 1)"),
        ))
    } else {
        Err(ParseError::line(
            line,
            format!(
                "face corner {word:?}: relative {what} index {x} reaches before the first of the {count} \
                 read so far"
            ),
        ))
    }
}

/// Positions (#V) and texture coordinates (#VT) in file order, parsed by `tobj`.
#[allow(clippy::type_complexity)]
fn coordinates_through_tobj(
    content: &[u8],
    scan: &mut Scan,
) -> Result<(Vec<[f64; 3]>, Vec<[f64; 2]>), ParseError> {
    let mut buffer = std::mem::take(&mut scan.coordinate_lines);
    buffer.reserve(8 * (scan.position_count + scan.texcoord_count) + 128);
    if scan.position_count > 0 {
        let _ = write!(buffer, "\no {POSITIONS_OBJECT}\nf");
        for i in 1..=scan.position_count {
            let _ = write!(buffer, " {i}");
        }
        if scan.texcoord_count > 0 {
            // Position 1 for every corner, texture coordinates 1..#VT: tobj numbers them by first use.
            let _ = write!(buffer, "\no {TEXCOORDS_OBJECT}\nf");
            for i in 1..=scan.texcoord_count {
                let _ = write!(buffer, " 1/{i}");
            }
        }
        buffer.push(b'\n');
    }
    // The update keeps this compiling when another crate turns on tobj's optional fields.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: false,
        ignore_lines: false,
        ..Default::default()
    };
    let mut reader = std::io::Cursor::new(&buffer[..]);
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| locate_tobj_error(content, e))?;

    let mut positions = Vec::new();
    let mut texcoords = Vec::new();
    for model in models.iter().rev() {
        if model.name == POSITIONS_OBJECT && positions.is_empty() {
            positions = model
                .mesh
                .positions
                .chunks_exact(3)
                .map(|p| [p[0], p[1], p[2]])
                .collect();
        } else if model.name == TEXCOORDS_OBJECT && texcoords.is_empty() {
            texcoords = model
                .mesh
                .texcoords
                .chunks_exact(2)
                .map(|t| [t[0], t[1]])
                .collect();
        }
    }
    if texcoords.len() != scan.texcoord_count {
        return Err(ParseError::file(format!(
            "the file has {} `vt` lines but {} texture coordinates were parsed",
            scan.texcoord_count,
            texcoords.len()
        )));
    }
    Ok((positions, texcoords))
}

/// `tobj` reports no line numbers: find the first line its complaint applies to.
fn locate_tobj_error(content: &[u8], e: tobj::LoadError) -> ParseError {
    let (keyword, count, what) = match e {
        tobj::LoadError::PositionParseError => ("v", 3, "a vertex position (3 numbers)"),
        tobj::LoadError::TexcoordParseError => ("vt", 2, "a texture coordinate (2 numbers)"),
        tobj::LoadError::NormalParseError => ("vn", 3, "a normal (3 numbers)"),
        _ => return ParseError::file(format!("cannot parse: {e}")),
    };
    for item in content_lines(content) {
        let Ok((line, text)) = item else { continue };
        let mut words = text.split_ascii_whitespace();
        if words.next() != Some(keyword) {
            continue;
        }
        let numbers: Vec<&str> = words.collect();
        if numbers.len() < count || numbers.iter().take(count).any(|w| parse_f64(w).is_none()) {
            return ParseError::line(line, format!("expected {what}, found {text:?}"));
        }
    }
    ParseError::file(format!("cannot parse: {e}"))
}

/// Per-vertex texture coordinates, if every vertex has exactly one: either the file lists one `vt`
/// per `v` and every corner uses the same index for both, or each vertex's corners all use `vt` lines
/// with the same value.
fn per_vertex_uv(scan: &Scan, texcoords: &[[f64; 2]]) -> Option<Vec<[f64; 2]>> {
    if texcoords.is_empty() || scan.corners.is_empty() {
        return None;
    }
    if texcoords.len() == scan.position_count && scan.corners.iter().all(|&(v, t)| v == t) {
        return Some(texcoords.to_vec());
    }
    let mut uv: Vec<Option<[f64; 2]>> = vec![None; scan.position_count];
    for &(v, t) in &scan.corners {
        let value = *texcoords.get(t)?;
        let slot = uv.get_mut(v)?;
        match slot {
            None => *slot = Some(value),
            Some(old) if *old == value => {}
            Some(_) => return None,
        }
    }
    uv.into_iter().collect()
}

pub(crate) fn write(mesh: &TriMesh, uv: Option<&[[f64; 2]]>) -> Vec<u8> {
    let mut out = Vec::with_capacity(mesh.vertex_count() * 40 + mesh.face_count() * 24);
    for p in mesh.positions() {
        out.extend_from_slice(b"v ");
        push_f64s(&mut out, p);
        out.push(b'\n');
    }
    if let Some(uv) = uv {
        for t in uv {
            out.extend_from_slice(b"vt ");
            push_f64s(&mut out, t);
            out.push(b'\n');
        }
    }
    for t in mesh.triangles() {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        let _ = if uv.is_some() {
            writeln!(out, "f {a}/{a} {b}/{b} {c}/{c}")
        } else {
            writeln!(out, "f {a} {b} {c}")
        };
    }
    out
}
