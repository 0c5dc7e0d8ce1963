//! The triangle mesh that every Koebe algorithm takes: vertex positions and counter-clockwise triangles.

use crate::error::MeshError;

/// A triangle mesh: vertex positions and triangles as vertex index triples.
///
/// Vertex order and indices are exactly those of the file or arrays it was built from: landmark ids,
/// brain vertex correspondences and per-vertex overlays depend on it. Triangles are counter-clockwise
/// seen from outside (DESIGN section 3).
///
/// The only invariant this type enforces is that every triangle refers to an existing vertex; everything
/// else a real scan can get wrong (repeated or degenerate faces, non-manifold edges, NaN coordinates,
/// inconsistent orientation) is reported by [`crate::validate::validate`] and mended, where the user
/// asks, by [`crate::repair`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Builds a mesh from `positions` (#V by 3) and `triangles` (#F by 3 vertex indices).
    ///
    /// Fails with [`MeshError::IndexOutOfRange`] naming the first triangle that refers to a vertex
    /// index `>= positions.len()`, and with [`MeshError::TooManyVertices`] if the vertex count does
    /// not fit the `u32` indices.
    pub fn new(positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        if positions.len() > u32::MAX as usize {
            return Err(MeshError::TooManyVertices {
                count: positions.len(),
            });
        }
        let n = positions.len() as u32;
        if let Some((face, tri)) = triangles
            .iter()
            .enumerate()
            .find(|(_, t)| t.iter().any(|&v| v >= n))
        {
            let vertex = tri.iter().copied().find(|&v| v >= n).unwrap_or(n);
            return Err(MeshError::IndexOutOfRange {
                face,
                vertex: vertex as usize,
                vertex_count: positions.len(),
            });
        }
        Ok(Self {
            positions,
            triangles,
        })
    }

    /// Builds a planar mesh (z = 0) from 2D points; see [`TriMesh::new`] for the failures.
    pub fn from_planar(points: &[[f64; 2]], triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        Self::new(
            points.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            triangles,
        )
    }

    /// Number of vertices, #V.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles, #F.
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }

    /// Vertex positions, #V by 3.
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Triangles, #F by 3 vertex indices, counter-clockwise seen from outside.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Position of vertex `v`, which must be `< vertex_count()`.
    pub fn position(&self, v: usize) -> [f64; 3] {
        self.positions[v]
    }

    /// The three corner positions of triangle `f`, which must be `< face_count()`.
    pub fn triangle_positions(&self, f: usize) -> [[f64; 3]; 3] {
        let [a, b, c] = self.triangles[f];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Replaces the positions, keeping the triangles (for example to put a map's coordinates on the
    /// connectivity of its input). Fails if the count differs from [`TriMesh::vertex_count`].
    pub fn with_positions(&self, positions: Vec<[f64; 3]>) -> Result<Self, MeshError> {
        if positions.len() != self.positions.len() {
            return Err(MeshError::CountMismatch {
                what: "positions",
                expected: self.positions.len(),
                found: positions.len(),
            });
        }
        Ok(Self {
            positions,
            triangles: self.triangles.clone(),
        })
    }

    /// Takes the mesh apart into its positions and triangles.
    pub fn into_parts(self) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        (self.positions, self.triangles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_index_is_named() {
        let err = TriMesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 2], [0, 2, 7]]).unwrap_err();
        assert_eq!(
            err,
            MeshError::IndexOutOfRange {
                face: 1,
                vertex: 7,
                vertex_count: 3
            }
        );
        assert!(err.to_string().contains("face 1"));
    }
}
