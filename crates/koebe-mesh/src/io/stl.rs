//! STL, ASCII (`solid` ... `facet` ... `vertex x y z` ... `endsolid`) and binary (80-byte header,
//! little-endian u32 triangle count, 50 bytes per triangle). STL repeats each corner, so corners at
//! exactly the same position are welded into one vertex, numbered in order of first appearance.

use super::{content_lines, parse_f64, ByteCursor, Location, ParseError, RawMesh, ReadLimits};
use std::collections::HashMap;

pub(crate) fn read(content: &[u8], limits: &ReadLimits) -> Result<RawMesh, ParseError> {
    if content.is_empty() {
        return Err(ParseError::file("the file is empty"));
    }
    let mut corners: Vec<[f64; 3]> = Vec::new();
    let face_lines = if is_binary(content) {
        read_binary(content, &mut corners, limits)?;
        None
    } else {
        Some(read_ascii(content, &mut corners)?)
    };
    let (positions, triangles) = weld(&corners);
    Ok(RawMesh {
        welded_vertices: corners.len() - positions.len(),
        positions,
        triangles,
        polygons_triangulated: 0,
        source_faces: None,
        face_lines,
        uv: None,
    })
}

/// Binary if the size matches the count in the header exactly, or if it does not start with `solid`
/// (some binary writers put `solid` in the 80-byte header, so the size decides first).
fn is_binary(content: &[u8]) -> bool {
    if let Some(count) = content.get(80..84) {
        let n = u32::from_le_bytes([count[0], count[1], count[2], count[3]]) as u64;
        if 84 + 50 * n == content.len() as u64 {
            return true;
        }
    }
    let start = content
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(0);
    !content[start..].starts_with(b"solid")
}

fn read_binary(
    content: &[u8],
    corners: &mut Vec<[f64; 3]>,
    limits: &ReadLimits,
) -> Result<(), ParseError> {
    let mut cur = ByteCursor::new(content, 0);
    cur.take(80, "the STL header")?;
    let count = u32::from_le_bytes(cur.array("the triangle count")?) as usize;
    limits.check_faces(count, Location::Byte(80))?;
    let available = cur.remaining() / 50;
    if count > available {
        return Err(ParseError::byte(
            84,
            format!(
                "the header promises {count} triangles ({} bytes), but only {} bytes follow",
                count as u64 * 50,
                cur.remaining()
            ),
        ));
    }
    corners.reserve(3 * count);
    for _ in 0..count {
        let rec = cur.take(50, "a triangle record")?;
        for k in 0..3 {
            let mut p = [0.0; 3];
            for (c, slot) in p.iter_mut().enumerate() {
                let o = 12 + 12 * k + 4 * c;
                *slot = f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64;
            }
            corners.push(p);
        }
    }
    Ok(())
}

fn read_ascii(content: &[u8], corners: &mut Vec<[f64; 3]>) -> Result<Vec<u32>, ParseError> {
    let mut face_lines = Vec::new();
    let mut in_facet: Option<(usize, usize)> = None; // (line of `facet`, corners so far)
    let mut seen_solid = false;
    for item in content_lines(content) {
        let (line, text) = item?;
        let mut words = text.split_ascii_whitespace();
        match words.next() {
            Some("solid") => seen_solid = true,
            Some("facet") => {
                if in_facet.is_some() {
                    return Err(ParseError::line(
                        line,
                        "`facet` inside a facet: expected `endfacet`",
                    ));
                }
                in_facet = Some((line, 0));
            }
            Some("vertex") => {
                let Some((_, n)) = in_facet.as_mut() else {
                    return Err(ParseError::line(line, "`vertex` outside a facet"));
                };
                if *n == 3 {
                    return Err(ParseError::line(line, "a facet with more than 3 vertices"));
                }
                let mut p = [0.0; 3];
                for (k, slot) in p.iter_mut().enumerate() {
                    let w = words.next().ok_or_else(|| {
                        ParseError::line(line, format!("expected 3 coordinates, found {k}"))
                    })?;
                    *slot = parse_f64(w)
                        .ok_or_else(|| ParseError::line(line, format!("{w:?} is not a number")))?;
                }
                corners.push(p);
                *n += 1;
            }
            Some("endfacet") => {
                let Some((start, n)) = in_facet.take() else {
                    return Err(ParseError::line(line, "`endfacet` without `facet`"));
                };
                if n != 3 {
                    return Err(ParseError::line(
                        line,
                        format!("the facet starting on line {start} has {n} vertices, expected 3"),
                    ));
                }
                face_lines.push(start as u32);
            }
            Some("outer") | Some("endloop") | Some("endsolid") => {}
            Some(other) => {
                return Err(ParseError::line(
                    line,
                    format!(
                    "expected facet, outer loop, vertex, endloop, endfacet or endsolid, found {:?}",
                    other.chars().take(30).collect::<String>()
                ),
                ))
            }
            None => {}
        }
    }
    if let Some((start, _)) = in_facet {
        return Err(ParseError::line(
            start,
            "this facet has no `endfacet`: the file ends",
        ));
    }
    if !seen_solid {
        return Err(ParseError::file(
            "expected `solid` at the start of an ASCII STL file",
        ));
    }
    Ok(face_lines)
}

/// Welds corners with exactly equal coordinates (`-0.0` equals `0.0`; NaN equals nothing), in order
/// of first appearance. Returns the positions and one triangle per three corners.
fn weld(corners: &[[f64; 3]]) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut index: HashMap<[u64; 3], u32> = HashMap::with_capacity(corners.len() / 2);
    let mut positions = Vec::with_capacity(corners.len() / 2);
    let mut ids = Vec::with_capacity(corners.len());
    for p in corners {
        let new_id = positions.len() as u32;
        if p.iter().any(|c| c.is_nan()) {
            positions.push(*p);
            ids.push(new_id);
            continue;
        }
        // Adding 0.0 turns -0.0 into +0.0, so equal values have equal bits.
        let key = [
            (p[0] + 0.0).to_bits(),
            (p[1] + 0.0).to_bits(),
            (p[2] + 0.0).to_bits(),
        ];
        let id = *index.entry(key).or_insert_with(|| {
            positions.push(*p);
            new_id
        });
        ids.push(id);
    }
    let triangles = ids.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
    (positions, triangles)
}
