//! Discrete operators on triangle meshes for Koebe (layer 1).
//!
//! API skeleton: signatures are fixed, bodies are being filled in.

use koebe_linalg::SparseMatrix;
use koebe_mesh::TriMesh;

/// Cotan Laplacian, positive semidefinite convention (DESIGN section 4):
/// `L_ij = -(cot a_ij + cot b_ij) / 2` for an edge ij, `L_ii = -sum_j L_ij`. #V by #V.
pub fn cotan_laplacian(mesh: &TriMesh) -> SparseMatrix {
    let _ = mesh;
    todo!()
}

/// Cotan Laplacian from edge lengths alone (intrinsic metric): `lengths[f][c]` is the length of
/// the edge of `triangles[f]` opposite corner `c`.
pub fn cotan_laplacian_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
) -> SparseMatrix {
    let _ = (vertex_count, triangles, lengths);
    todo!()
}
