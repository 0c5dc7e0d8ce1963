//! Mass matrices: lumped (barycentric) and Galerkin on faces, and on boundary loops.

use crate::assembly::assemble_valid_faces;
use crate::error::DiscreteError;
use crate::laplacian::check_triangles;
use koebe_linalg::{diagonal, SparseMatrix, TripletBuilder};
use koebe_mesh::geometry::{area_from_lengths, face_areas, norm, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// How a mass matrix distributes an element's measure over its vertices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MassKind {
    /// Diagonal: each vertex gets an equal share (a third of a face, half of a boundary edge).
    #[default]
    Lumped,
    /// Consistent (Galerkin) mass of piecewise linear hat functions, `M_ij = integral phi_i phi_j`:
    /// for a face, `A/6` diagonal and `A/12` off-diagonal; for an edge, `l/3` and `l/6`.
    Galerkin,
}

/// Lumped (barycentric) vertex areas, #V: each face gives a third of its area to each corner.
/// They sum to the total area. Degenerate faces give 0; unreferenced vertices have mass 0.
pub fn lumped_mass(mesh: &TriMesh) -> Vec<f64> {
    lumped_from_areas(mesh.vertex_count(), mesh.triangles(), &face_areas(mesh))
}

/// [`lumped_mass`] as a #V by #V diagonal matrix.
pub fn lumped_mass_matrix(mesh: &TriMesh) -> SparseMatrix {
    diagonal(&lumped_mass(mesh))
}

/// Lumped vertex areas, #V, from edge lengths alone (`lengths[f][c]` opposite corner `c`), face
/// areas by Kahan's formula ([`koebe_mesh::geometry::area_from_lengths`]).
///
/// Fails with [`DiscreteError::CountMismatch`] if `lengths` is not #F long,
/// [`DiscreteError::VertexOutOfRange`] or [`DiscreteError::NonFiniteFace`] naming the first bad
/// face. Zero-area faces are allowed (they give 0).
pub fn lumped_mass_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
) -> Result<Vec<f64>, DiscreteError> {
    let areas = areas_from_lengths(vertex_count, triangles, lengths)?;
    Ok(lumped_from_areas(vertex_count, triangles, &areas))
}

/// Galerkin (consistent) mass matrix of piecewise linear functions, #V by #V:
/// per face `A/6` on the diagonal and `A/12` off the diagonal, so `1^T M 1` is the total area and
/// `u^T M u` the exact integral of `u^2` for piecewise linear `u`. Same pattern as the cotan
/// Laplacian.
pub fn galerkin_mass(mesh: &TriMesh) -> SparseMatrix {
    galerkin_from_areas(mesh.vertex_count(), mesh.triangles(), &face_areas(mesh))
}

/// [`galerkin_mass`] from edge lengths alone; fails as [`lumped_mass_from_lengths`].
pub fn galerkin_mass_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
) -> Result<SparseMatrix, DiscreteError> {
    let areas = areas_from_lengths(vertex_count, triangles, lengths)?;
    Ok(galerkin_from_areas(vertex_count, triangles, &areas))
}

/// Boundary mass matrix, #V by #V, of the piecewise linear functions restricted to the boundary
/// loops: nonzero only on boundary vertices, `1^T B 1` is the total boundary length. This is the
/// `B` of the spectral conformal parameterization (Mullen et al. 2008, section 4).
///
/// `loops` are closed vertex sequences (the last vertex connects to the first), e.g.
/// `Topology::boundary_loops`; edge lengths are Euclidean distances of the mesh positions.
///
/// Fails with [`DiscreteError::LoopVertexOutOfRange`] naming the loop with a bad vertex index.
pub fn boundary_mass(
    mesh: &TriMesh,
    loops: &[Vec<u32>],
    kind: MassKind,
) -> Result<SparseMatrix, DiscreteError> {
    let n = mesh.vertex_count();
    check_loops(n, loops)?;
    let lengths: Vec<Vec<f64>> = loops
        .iter()
        .map(|lp| {
            (0..lp.len())
                .map(|k| {
                    norm(sub(
                        mesh.position(lp[k] as usize),
                        mesh.position(lp[(k + 1) % lp.len()] as usize),
                    ))
                })
                .collect()
        })
        .collect();
    boundary_mass_from_lengths(n, loops, &lengths, kind)
}

/// [`boundary_mass`] from given boundary edge lengths: `edge_lengths[l][k]` is the length of the
/// edge from `loops[l][k]` to `loops[l][k + 1]` (the last one closes the loop), for an intrinsic
/// metric or a scaled boundary.
///
/// Fails with [`DiscreteError::LoopVertexOutOfRange`], and with [`DiscreteError::CountMismatch`]
/// if the lengths do not match the loops one for one.
pub fn boundary_mass_from_lengths(
    vertex_count: usize,
    loops: &[Vec<u32>],
    edge_lengths: &[Vec<f64>],
    kind: MassKind,
) -> Result<SparseMatrix, DiscreteError> {
    check_loops(vertex_count, loops)?;
    if edge_lengths.len() != loops.len() {
        return Err(DiscreteError::CountMismatch {
            what: "boundary loops of edge lengths",
            expected: loops.len(),
            found: edge_lengths.len(),
        });
    }
    let mut t = TripletBuilder::new(vertex_count, vertex_count);
    for (lp, ls) in loops.iter().zip(edge_lengths) {
        if ls.len() != lp.len() {
            return Err(DiscreteError::CountMismatch {
                what: "boundary edge lengths in a loop",
                expected: lp.len(),
                found: ls.len(),
            });
        }
        for (k, &l) in ls.iter().enumerate() {
            let (a, b) = (lp[k] as usize, lp[(k + 1) % lp.len()] as usize);
            match kind {
                MassKind::Lumped => t.extend([(a, a, 0.5 * l), (b, b, 0.5 * l)]),
                MassKind::Galerkin => t.extend([
                    (a, a, l / 3.0),
                    (b, b, l / 3.0),
                    (a, b, l / 6.0),
                    (b, a, l / 6.0),
                ]),
            }
        }
    }
    Ok(t.build()?)
}

fn check_loops(vertex_count: usize, loops: &[Vec<u32>]) -> Result<(), DiscreteError> {
    for (boundary_loop, lp) in loops.iter().enumerate() {
        if let Some(&v) = lp.iter().find(|&&v| v as usize >= vertex_count) {
            return Err(DiscreteError::LoopVertexOutOfRange {
                boundary_loop,
                vertex: v as usize,
                vertex_count,
            });
        }
    }
    Ok(())
}

fn areas_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
) -> Result<Vec<f64>, DiscreteError> {
    check_triangles(vertex_count, triangles)?;
    if lengths.len() != triangles.len() {
        return Err(DiscreteError::CountMismatch {
            what: "edge-length triples",
            expected: triangles.len(),
            found: lengths.len(),
        });
    }
    if let Some(face) = lengths
        .iter()
        .position(|l| l.iter().any(|x| !x.is_finite() || *x < 0.0))
    {
        return Err(DiscreteError::NonFiniteFace { face });
    }
    Ok(lengths.par_iter().map(|&l| area_from_lengths(l)).collect())
}

fn lumped_from_areas(vertex_count: usize, triangles: &[[u32; 3]], areas: &[f64]) -> Vec<f64> {
    let mut mass = vec![0.0; vertex_count];
    for (t, &a) in triangles.iter().zip(areas) {
        for &v in t {
            mass[v as usize] += a / 3.0;
        }
    }
    mass
}

fn galerkin_from_areas(vertex_count: usize, triangles: &[[u32; 3]], areas: &[f64]) -> SparseMatrix {
    assemble_valid_faces(vertex_count, triangles, |f| {
        let (d, o) = (areas[f] / 6.0, areas[f] / 12.0);
        [[d, o, o], [o, d, o], [o, o, d]]
    })
}
