//! Cotan and uniform (graph) Laplacians, and the per-face cotangents they are built from.

use crate::assembly::{assemble_face_blocks, assemble_valid_faces};
use crate::error::DiscreteError;
use koebe_linalg::SparseMatrix;
use koebe_mesh::geometry::{area_from_lengths, cross, dot, norm, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// Cotan Laplacian, positive semidefinite convention (DESIGN section 4):
/// `L_ij = -(cot a_ij + cot b_ij) / 2` for an edge ij, `L_ii = -sum_j L_ij`. #V by #V.
///
/// `a_ij`, `b_ij` are the corner angles opposite edge ij in its (one or two) faces (Pinkall and
/// Polthier 1993, equation 5; MacNeal 1949). Assembled per face in parallel with a result that does
/// not depend on the thread count. The sparsity pattern is the vertex adjacency of the triangles
/// plus the diagonal, whatever the geometry.
///
/// Degenerate faces: a face with zero area (or non-finite positions) contributes explicit zeros
/// instead of infinite cotangents, so the matrix stays finite and its pattern unchanged; use
/// [`try_cotan_laplacian`] to have such a face reported as an error instead.
pub fn cotan_laplacian(mesh: &TriMesh) -> SparseMatrix {
    let cotangents: Vec<[f64; 3]> = (0..mesh.face_count())
        .into_par_iter()
        .map(|f| face_cotangents_from_positions(mesh.triangle_positions(f)).unwrap_or([0.0; 3]))
        .collect();
    assemble_unchecked(mesh.vertex_count(), mesh.triangles(), &cotangents)
}

/// [`cotan_laplacian`] that fails with [`DiscreteError::DegenerateFace`] or
/// [`DiscreteError::NonFiniteFace`] naming the first face whose cotangents are not finite.
pub fn try_cotan_laplacian(mesh: &TriMesh) -> Result<SparseMatrix, DiscreteError> {
    let cotangents = face_cotangents(mesh)?;
    Ok(assemble_unchecked(
        mesh.vertex_count(),
        mesh.triangles(),
        &cotangents,
    ))
}

/// Cotan Laplacian from edge lengths alone (intrinsic metric): `lengths[f][c]` is the length of
/// the edge of `triangles[f]` opposite corner `c`.
///
/// Same matrix and conventions as [`cotan_laplacian`]; the cotangent at the corner opposite the
/// edge of length `a` is `(b^2 + c^2 - a^2) / (4 A)` with `A` from Kahan's stable Heron formula
/// ([`koebe_mesh::geometry::area_from_lengths`]) and the numerator evaluated as
/// `b^2 + (c - a)(c + a)` (pairing the lengths closest to each other), accurate for needle-like
/// triangles.
///
/// Bad input is not an error here, it is skipped: a face with zero area, lengths that violate the
/// triangle inequality or are not finite contributes explicit zeros (its pattern stays), a face
/// with a vertex index `>= vertex_count` or without an entry in `lengths` contributes nothing. Use
/// [`try_cotan_laplacian_from_lengths`] to have these reported.
pub fn cotan_laplacian_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
) -> SparseMatrix {
    let faces = triangles.len().min(lengths.len());
    let cotangents: Vec<[f64; 3]> = lengths[..faces]
        .par_iter()
        .map(|&l| face_cotangents_from_lengths(l).unwrap_or([0.0; 3]))
        .collect();
    assemble_unchecked(vertex_count, &triangles[..faces], &cotangents)
}

/// [`cotan_laplacian_from_lengths`] that reports bad input: [`DiscreteError::CountMismatch`] if
/// `lengths` is not #F long, [`DiscreteError::VertexOutOfRange`],
/// [`DiscreteError::NonFiniteFace`] or [`DiscreteError::DegenerateFace`] naming the first bad face.
pub fn try_cotan_laplacian_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
) -> Result<SparseMatrix, DiscreteError> {
    check_triangles(vertex_count, triangles)?;
    let cotangents = face_cotangents_from_lengths_all(lengths, triangles.len())?;
    Ok(assemble_unchecked(vertex_count, triangles, &cotangents))
}

/// Uniform (graph, Tutte) Laplacian: `L_ij = -1` for every edge ij, `L_ii` = number of
/// neighbours of `i`. #V by #V, positive semidefinite; with a convex boundary fixed, the interior
/// solve gives Tutte's embedding, bijective by Floater's theorem (Floater 1997).
pub fn uniform_laplacian(mesh: &TriMesh) -> SparseMatrix {
    match uniform_laplacian_from_triangles(mesh.vertex_count(), mesh.triangles()) {
        Ok(l) => l,
        Err(e) => unreachable!("a TriMesh only refers to its own vertices: {e}"),
    }
}

/// [`uniform_laplacian`] from connectivity alone; fails with [`DiscreteError::VertexOutOfRange`]
/// naming the first triangle with an index `>= vertex_count`.
pub fn uniform_laplacian_from_triangles(
    vertex_count: usize,
    triangles: &[[u32; 3]],
) -> Result<SparseMatrix, DiscreteError> {
    check_triangles(vertex_count, triangles)?;
    // Assemble the adjacency pattern (an edge seen from one or two faces), then set the values.
    let mut l = assemble_face_blocks(vertex_count, triangles, |_| [[1.0; 3]; 3])?;
    let col_ptr = l.symbolic().col_ptr().to_vec();
    let row_idx = l.symbolic().row_idx().to_vec();
    let values = l.val_mut();
    for j in 0..vertex_count {
        let range = col_ptr[j]..col_ptr[j + 1];
        let degree = row_idx[range.clone()].iter().filter(|&&r| r != j).count();
        for p in range {
            values[p] = if row_idx[p] == j { degree as f64 } else { -1.0 };
        }
    }
    Ok(l)
}

/// Cotangents of the three corner angles of every face, #F by 3, `cot[f][c]` at corner `c`, from
/// positions: `cot = (u . v) / |u x v|` with `u`, `v` the edges leaving the corner.
///
/// Fails with [`DiscreteError::DegenerateFace`] or [`DiscreteError::NonFiniteFace`] naming the
/// first face whose cotangents are not finite.
pub fn face_cotangents(mesh: &TriMesh) -> Result<Vec<[f64; 3]>, DiscreteError> {
    (0..mesh.face_count())
        .into_par_iter()
        .map(|f| face_cotangents_from_positions(mesh.triangle_positions(f)).map_err(|e| e.at(f)))
        .collect()
}

/// Corner cotangents of one triangle from its edge lengths (`lengths[c]` opposite corner `c`),
/// `cot[c]` at corner `c`; see [`cotan_laplacian_from_lengths`] for the formula. Fails with
/// [`FaceDefect::NonFinite`] for a NaN, infinite or negative length and with
/// [`FaceDefect::Degenerate`] for zero area (triangle inequality violated or only just met).
pub fn face_cotangents_from_lengths(lengths: [f64; 3]) -> Result<[f64; 3], FaceDefect> {
    if lengths.iter().any(|l| !l.is_finite() || *l < 0.0) {
        return Err(FaceDefect::NonFinite);
    }
    let area = area_from_lengths(lengths);
    if area.is_nan() || area <= 0.0 {
        return Err(FaceDefect::Degenerate(area));
    }
    let inv = 0.25 / area;
    let [l0, l1, l2] = lengths;
    let cot = [
        cosine_numerator(l0, l1, l2) * inv,
        cosine_numerator(l1, l2, l0) * inv,
        cosine_numerator(l2, l0, l1) * inv,
    ];
    if cot.iter().all(|c| c.is_finite()) {
        Ok(cot)
    } else {
        Err(FaceDefect::Degenerate(area))
    }
}

/// `b^2 + c^2 - a^2` (that is `2 b c cos alpha`, alpha opposite `a`) without the cancellation of
/// the naive sum when the angle is near a right angle: the length closer to `a` is subtracted
/// from it first (exactly, by Sterbenz's lemma, when they are within a factor of two), as
/// `b^2 + (c - a)(c + a)` or `c^2 + (b - a)(b + a)`.
fn cosine_numerator(a: f64, b: f64, c: f64) -> f64 {
    if (c - a).abs() <= (b - a).abs() {
        b * b + (c - a) * (c + a)
    } else {
        c * c + (b - a) * (b + a)
    }
}

/// Why one face has no finite cotangents; [`FaceDefect::at`] names the face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaceDefect {
    /// Zero area (the area is carried).
    Degenerate(f64),
    /// Non-finite or negative input.
    NonFinite,
}

impl FaceDefect {
    /// The error for face `face`.
    pub fn at(self, face: usize) -> DiscreteError {
        match self {
            FaceDefect::Degenerate(area) => DiscreteError::DegenerateFace { face, area },
            FaceDefect::NonFinite => DiscreteError::NonFiniteFace { face },
        }
    }
}

/// Corner cotangents of one triangle given by its corner positions.
pub fn face_cotangents_from_positions(p: [[f64; 3]; 3]) -> Result<[f64; 3], FaceDefect> {
    if p.iter().flatten().any(|x| !x.is_finite()) {
        return Err(FaceDefect::NonFinite);
    }
    let twice_area = norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    if twice_area.is_nan() || twice_area <= 0.0 {
        return Err(FaceDefect::Degenerate(0.5 * twice_area));
    }
    let corner = |c: usize| {
        let (a, b, o) = (p[(c + 1) % 3], p[(c + 2) % 3], p[c]);
        dot(sub(a, o), sub(b, o)) / twice_area
    };
    let cot = [corner(0), corner(1), corner(2)];
    if cot.iter().all(|c| c.is_finite()) {
        Ok(cot)
    } else {
        Err(FaceDefect::Degenerate(0.5 * twice_area))
    }
}

/// Cotangents of all faces from lengths, checking the count and naming the first bad face.
pub(crate) fn face_cotangents_from_lengths_all(
    lengths: &[[f64; 3]],
    face_count: usize,
) -> Result<Vec<[f64; 3]>, DiscreteError> {
    if lengths.len() != face_count {
        return Err(DiscreteError::CountMismatch {
            what: "edge-length triples",
            expected: face_count,
            found: lengths.len(),
        });
    }
    lengths
        .par_iter()
        .enumerate()
        .map(|(f, &l)| face_cotangents_from_lengths(l).map_err(|e| e.at(f)))
        .collect()
}

/// Names the first triangle with a vertex index `>= vertex_count`.
pub(crate) fn check_triangles(
    vertex_count: usize,
    triangles: &[[u32; 3]],
) -> Result<(), DiscreteError> {
    match triangles.iter().enumerate().find_map(|(f, t)| {
        t.iter()
            .find(|&&v| v as usize >= vertex_count)
            .map(|&v| (f, v))
    }) {
        Some((face, vertex)) => Err(DiscreteError::VertexOutOfRange {
            face,
            vertex: vertex as usize,
            vertex_count,
        }),
        None => Ok(()),
    }
}

/// Assembles the cotan Laplacian from per-face corner cotangents, skipping faces with an
/// out-of-range vertex.
///
/// Per face, the edge opposite corner `c` gets weight `w_c = cot_c / 2`: off-diagonal entries
/// `-w_c` at both of its ends, and each corner's diagonal gets the weights of its two edges.
fn assemble_unchecked(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    cotangents: &[[f64; 3]],
) -> SparseMatrix {
    assemble_valid_faces(vertex_count, triangles, |f| {
        let w = cotangents[f].map(|c| 0.5 * c);
        let mut k = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                k[a][b] = if a == b {
                    w[(a + 1) % 3] + w[(a + 2) % 3]
                } else {
                    -w[3 - a - b]
                };
            }
        }
        k
    })
}
