//! FreeSurfer binary files, all big-endian.
//!
//! Triangle surface (`lh.pial`, `rh.white`, ...): magic `0xFFFFFE` (3 bytes), two text lines
//! (creator and date), int32 #V and #F, #V x 3 float32 coordinates, #F x 3 int32 vertex indices;
//! anything after (volume geometry tags) is ignored. "New" curv overlay (`lh.sulc`, `lh.curv`, ...):
//! magic `0xFFFFFF`, int32 #V, #F and values per vertex (1), then #V float32 values.

use super::{ByteCursor, Location, ParseError, RawMesh, ReadLimits};

pub(crate) const SURFACE_MAGIC: [u8; 3] = [0xff, 0xff, 0xfe];
pub(crate) const CURV_MAGIC: [u8; 3] = [0xff, 0xff, 0xff];

pub(crate) fn read_surface(content: &[u8], limits: &ReadLimits) -> Result<RawMesh, ParseError> {
    if content.is_empty() {
        return Err(ParseError::file("the file is empty"));
    }
    let mut cur = ByteCursor::new(content, 0);
    let magic: [u8; 3] = cur.array("the magic number")?;
    if magic != SURFACE_MAGIC {
        return Err(ParseError::byte(
            0,
            format!(
                "expected the triangle-surface magic number ff ff fe, found {:02x} {:02x} {:02x}",
                magic[0], magic[1], magic[2]
            ),
        ));
    }
    // Two text lines, each ending with '\n'.
    for k in 0..2 {
        let rest = content.get(cur.pos()..).unwrap_or(&[]);
        let nl = rest.iter().position(|&b| b == b'\n').ok_or_else(|| {
            ParseError::byte(
                cur.pos(),
                format!(
                    "expected text line {} of the header ending in a newline",
                    k + 1
                ),
            )
        })?;
        cur.take(nl + 1, "a header line")?;
    }
    let counts_at = cur.pos();
    let nv = cur.i32_be("the vertex count")?;
    let nf = cur.i32_be("the face count")?;
    if nv < 0 || nf < 0 {
        return Err(ParseError::byte(
            counts_at,
            format!("negative counts: {nv} vertices, {nf} faces"),
        ));
    }
    let (nv, nf) = (nv as usize, nf as usize);
    limits.check_vertices(nv, Location::Byte(counts_at))?;
    limits.check_faces(nf, Location::Byte(counts_at))?;
    let needed = (nv as u64) * 12 + (nf as u64) * 12;
    if needed > cur.remaining() as u64 {
        return Err(ParseError::byte(
            counts_at,
            format!(
                "the header promises {nv} vertices and {nf} faces ({needed} bytes), but only {} bytes follow",
                cur.remaining()
            ),
        ));
    }
    let mut positions = Vec::with_capacity(nv);
    for _ in 0..nv {
        let x = cur.f32_be("a coordinate")? as f64;
        let y = cur.f32_be("a coordinate")? as f64;
        let z = cur.f32_be("a coordinate")? as f64;
        positions.push([x, y, z]);
    }
    let mut triangles = Vec::with_capacity(nf);
    for f in 0..nf {
        let at = cur.pos();
        let mut t = [0u32; 3];
        for slot in &mut t {
            let v = cur.i32_be("a vertex index")?;
            if v < 0 || v as usize >= nv {
                return Err(ParseError::byte(
                    at,
                    format!("face {f} refers to vertex {v}, but the file has {nv} vertices"),
                ));
            }
            *slot = v as u32;
        }
        triangles.push(t);
    }
    Ok(RawMesh {
        positions,
        triangles,
        ..Default::default()
    })
}

pub(crate) fn read_curv(content: &[u8], limits: &ReadLimits) -> Result<Vec<f64>, ParseError> {
    if content.is_empty() {
        return Err(ParseError::file("the file is empty"));
    }
    let mut cur = ByteCursor::new(content, 0);
    let magic: [u8; 3] = cur.array("the magic number")?;
    if magic != CURV_MAGIC {
        return Err(ParseError::byte(
            0,
            "expected the curv magic number ff ff ff",
        ));
    }
    let nv = cur.i32_be("the vertex count")?;
    limits.check_vertices(nv.max(0) as usize, Location::Byte(3))?;
    let _nf = cur.i32_be("the face count")?;
    let per_vertex_at = cur.pos();
    let per_vertex = cur.i32_be("the values per vertex")?;
    if per_vertex != 1 {
        return Err(ParseError::byte(
            per_vertex_at,
            format!("expected 1 value per vertex, found {per_vertex}"),
        ));
    }
    if nv < 0 || (nv as u64) * 4 > cur.remaining() as u64 {
        return Err(ParseError::byte(
            3,
            format!(
                "the header promises {nv} values, but only {} bytes follow",
                cur.remaining()
            ),
        ));
    }
    (0..nv)
        .map(|_| cur.f32_be("a value").map(|v| v as f64))
        .collect()
}

/// Encodes a triangle surface (float32 coordinates, int32 indices), for tests and tools.
pub(crate) fn write_surface(mesh: &crate::trimesh::TriMesh) -> Vec<u8> {
    let mut out = Vec::with_capacity(32 + 12 * (mesh.vertex_count() + mesh.face_count()));
    out.extend_from_slice(&SURFACE_MAGIC);
    out.extend_from_slice(b"created by koebe\n\n");
    out.extend_from_slice(&(mesh.vertex_count() as i32).to_be_bytes());
    out.extend_from_slice(&(mesh.face_count() as i32).to_be_bytes());
    for p in mesh.positions() {
        for c in p {
            out.extend_from_slice(&(*c as f32).to_be_bytes());
        }
    }
    for t in mesh.triangles() {
        for v in t {
            out.extend_from_slice(&(*v as i32).to_be_bytes());
        }
    }
    out
}

/// Encodes a "new" curv overlay (float32 values).
pub(crate) fn write_curv(values: &[f64], face_count: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(15 + 4 * values.len());
    out.extend_from_slice(&CURV_MAGIC);
    out.extend_from_slice(&(values.len() as i32).to_be_bytes());
    out.extend_from_slice(&(face_count as i32).to_be_bytes());
    out.extend_from_slice(&1i32.to_be_bytes());
    for v in values {
        out.extend_from_slice(&(*v as f32).to_be_bytes());
    }
    out
}
