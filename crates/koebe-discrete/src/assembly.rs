//! Assembly of per-face 3 by 3 blocks into #V by #V matrices, column by column in parallel.

use crate::error::DiscreteError;
use crate::laplacian::check_triangles;
use koebe_linalg::{assemble_columns, SparseMatrix};

/// Assembles `sum_f P_f^T K_f P_f`, #V by #V, from one 3 by 3 block per face: `block(f)[a][b]` is
/// added at `(triangles[f][a], triangles[f][b])`. The cotan Laplacian, the Galerkin mass and
/// anisotropic operators such as `div(A grad)` of the Linear Beltrami Solver are all of this form.
///
/// Each column (vertex) is gathered from its incident faces in increasing face order, in parallel
/// over vertices, so the result does not depend on the thread count; `block` is a pure function
/// that may be called up to three times per face. The pattern is the vertex adjacency of the
/// triangles (with the diagonal of every referenced vertex), whatever the values.
///
/// Fails with [`DiscreteError::VertexOutOfRange`] naming the first triangle with an index
/// `>= vertex_count`.
pub fn assemble_face_blocks<F>(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    block: F,
) -> Result<SparseMatrix, DiscreteError>
where
    F: Fn(usize) -> [[f64; 3]; 3] + Sync + Send,
{
    check_triangles(vertex_count, triangles)?;
    Ok(assemble_valid_faces(vertex_count, triangles, block))
}

/// [`assemble_face_blocks`] that skips the faces with an index `>= vertex_count` instead of
/// failing.
pub(crate) fn assemble_valid_faces<F>(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    block: F,
) -> SparseMatrix
where
    F: Fn(usize) -> [[f64; 3]; 3] + Sync + Send,
{
    let (offsets, corners) = corner_incidence(vertex_count, triangles);
    let result = assemble_columns(vertex_count, vertex_count, |v, out| {
        for &corner in &corners[offsets[v]..offsets[v + 1]] {
            let (f, c) = (corner / 3, corner % 3);
            let k = block(f);
            let t = triangles[f];
            for d in 0..3 {
                out.push((t[d] as usize, k[d][c]));
            }
        }
    });
    match result {
        Ok(m) => m,
        Err(e) => unreachable!("faces with out-of-range vertices were skipped: {e}"),
    }
}

/// For every vertex, its corners `3 f + c` in increasing face order (CSR: `offsets` has #V + 1
/// entries). Faces with a vertex index `>= vertex_count` are left out.
fn corner_incidence(vertex_count: usize, triangles: &[[u32; 3]]) -> (Vec<usize>, Vec<usize>) {
    let valid = |t: &[u32; 3]| t.iter().all(|&v| (v as usize) < vertex_count);
    let mut offsets = vec![0usize; vertex_count + 1];
    for t in triangles.iter().filter(|t| valid(t)) {
        for &v in t {
            offsets[v as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        offsets[v + 1] += offsets[v];
    }
    let mut next = offsets[..vertex_count].to_vec();
    let mut corners = vec![0usize; offsets[vertex_count]];
    for (f, t) in triangles.iter().enumerate().filter(|(_, t)| valid(t)) {
        for (c, &v) in t.iter().enumerate() {
            corners[next[v as usize]] = 3 * f + c;
            next[v as usize] += 1;
        }
    }
    (offsets, corners)
}
