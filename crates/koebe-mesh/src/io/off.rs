//! Object File Format: `OFF` header (also `COFF`, `NOFF`, `STOFF`, ...), counts `#V #F #E`, one
//! vertex a line (extra columns such as colors ignored), one face a line `n i_1 ... i_n` (extra
//! columns ignored), `#` comments. Polygons are fan-triangulated.

use super::{
    capped_capacity, content_lines, fan, parse_f64, push_f64s, Location, ParseError, RawMesh,
    ReadLimits,
};
use crate::trimesh::TriMesh;
use std::io::Write;

pub(crate) fn read(content: &[u8], limits: &ReadLimits) -> Result<RawMesh, ParseError> {
    let mut lines = content_lines(content);
    let (header_line, header) = lines
        .next()
        .transpose()?
        .ok_or_else(|| ParseError::file("the file is empty: expected an OFF header"))?;
    let mut words = header.split_ascii_whitespace();
    let magic = words.next().unwrap_or("");
    if !magic.ends_with("OFF") || !magic.bytes().all(|b| b.is_ascii_uppercase()) {
        return Err(ParseError::line(
            header_line,
            format!("expected the header `OFF`, found {magic:?}"),
        ));
    }
    // The counts may follow the keyword on the same line.
    let mut count_words: Vec<&str> = words.collect();
    let mut counts_line = header_line;
    if count_words.is_empty() {
        let (line, text) = lines
            .next()
            .transpose()?
            .ok_or_else(|| ParseError::line(header_line, "expected the counts `#V #F #E`"))?;
        counts_line = line;
        count_words = text.split_ascii_whitespace().collect();
    }
    if count_words.len() < 2 {
        return Err(ParseError::line(
            counts_line,
            "expected the counts `#V #F #E` (at least #V and #F)",
        ));
    }
    let parse_count = |w: &str, what: &str| {
        w.parse::<usize>().map_err(|_| {
            ParseError::line(
                counts_line,
                format!("expected the {what} count (a non-negative integer), found {w:?}"),
            )
        })
    };
    let vertex_count = parse_count(count_words[0], "vertex")?;
    let face_count = parse_count(count_words[1], "face")?;
    limits.check_vertices(vertex_count, Location::Line(counts_line))?;
    limits.check_faces(face_count, Location::Line(counts_line))?;

    // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line at least 8.
    let mut positions = Vec::with_capacity(capped_capacity(vertex_count, 6, content.len()));
    for i in 0..vertex_count {
        let (line, text) = lines.next().transpose()?.ok_or_else(|| {
            ParseError::file(format!(
                "the header promises {vertex_count} vertices, but the file ends after {i}"
            ))
        })?;
        let mut p = [0.0; 3];
        let mut words = text.split_ascii_whitespace();
        for (k, slot) in p.iter_mut().enumerate() {
            let w = words.next().ok_or_else(|| {
                ParseError::line(
                    line,
                    format!("vertex {i}: expected 3 coordinates, found {k}"),
                )
            })?;
            *slot = parse_f64(w).ok_or_else(|| {
                ParseError::line(line, format!("vertex {i}: {w:?} is not a number"))
            })?;
        }
        positions.push(p);
    }

    let mut triangles = Vec::with_capacity(capped_capacity(face_count, 8, content.len()));
    let mut face_lines = Vec::with_capacity(triangles.capacity());
    let mut polygons_triangulated = 0;
    let mut poly: Vec<u32> = Vec::new();
    for i in 0..face_count {
        let (line, text) = lines.next().transpose()?.ok_or_else(|| {
            ParseError::file(format!(
                "the header promises {face_count} faces, but the file ends after {i}"
            ))
        })?;
        let mut words = text.split_ascii_whitespace();
        let n_text = words.next().unwrap_or("");
        let n: usize = n_text.parse().map_err(|_| {
            ParseError::line(
                line,
                format!("face {i}: expected the corner count, found {n_text:?}"),
            )
        })?;
        if n < 3 {
            return Err(ParseError::line(
                line,
                format!("face {i}: a face needs at least 3 corners, this one has {n}"),
            ));
        }
        poly.clear();
        for k in 0..n {
            let w = words.next().ok_or_else(|| {
                ParseError::line(
                    line,
                    format!("face {i}: expected {n} vertex indices, found {k}"),
                )
            })?;
            let v: u32 = w.parse().map_err(|_| {
                ParseError::line(line, format!("face {i}: {w:?} is not a vertex index"))
            })?;
            if v as usize >= vertex_count {
                return Err(ParseError::line(
                    line,
                    format!(
                        "face {i} refers to vertex {v}, but the file has {vertex_count} vertices"
                    ),
                ));
            }
            poly.push(v);
        }
        let added = fan(&poly, &mut triangles);
        face_lines.extend(std::iter::repeat_n(line as u32, added));
        if n > 3 {
            polygons_triangulated += 1;
        }
    }
    Ok(RawMesh {
        positions,
        triangles,
        polygons_triangulated,
        source_faces: Some(face_count),
        welded_vertices: 0,
        face_lines: Some(face_lines),
        uv: None,
    })
}

pub(crate) fn write(mesh: &TriMesh) -> Vec<u8> {
    let mut out = Vec::with_capacity(mesh.vertex_count() * 40 + mesh.face_count() * 24);
    let _ = writeln!(out, "OFF\n{} {} 0", mesh.vertex_count(), mesh.face_count());
    for p in mesh.positions() {
        push_f64s(&mut out, p);
        out.push(b'\n');
    }
    for t in mesh.triangles() {
        let _ = writeln!(out, "3 {} {} {}", t[0], t[1], t[2]);
    }
    out
}
