//! Least squares conformal maps (Levy, Petitjean, Ray, Maillot, "Least Squares Conformal Maps for
//! Automatic Texture Atlas Generation", SIGGRAPH 2002), in the formulation of Mullen, Tong, Alliez
//! and Desbrun ("Spectral Conformal Parameterization", SGP 2008, section 3): the conformal energy
//! `E_C(u, v) = E_D(u, v) - A(u, v)`, the Dirichlet energy `E_D = (u^T L u + v^T L v) / 2` (cotan
//! Laplacian `L`) minus the signed image area `A = (1/2) sum over boundary edges i->j of
//! (u_i v_j - u_j v_i)`, minimized with two vertices pinned.
//!
//! `E_C = (1/2) x^T Q x` for `x = (u, v)` stacked as a u-block then a v-block (never interleaved per
//! vertex) and `Q = [[L, -M], [M, L]]`, where `M` is antisymmetric with `M_ij = 1/2` for each
//! boundary edge `i -> j` of the loop (surface on the left). `E_C >= 0`, and it vanishes exactly on
//! the similarities of a planar mesh, so pinning two vertices reproduces a planar mesh up to a
//! similarity and the minimizer is counter-clockwise (a mirrored map pays twice its area).

use super::{check_result, DiskDomain, DiskMap, DiskMethod, SolveInfo};
use crate::error::ConformalError;
use koebe_discrete::cotan_laplacian;
use koebe_linalg::{mul_vec, submatrix, triplets, Cholesky, SparseMatrix, TripletBuilder};
use koebe_mesh::geometry::{norm, sub};
use koebe_mesh::TriMesh;

/// A vertex held at a given image point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pin {
    /// The vertex.
    pub vertex: usize,
    /// Its image, `[u, v]`.
    pub position: [f64; 2],
}

/// The least squares conformal map of a disk-like `mesh` with two pinned vertices.
///
/// `pins`: two distinct vertices and their images; `None` pins the far boundary pair of
/// [`far_boundary_pair`] `a, b` at `(0, 0)` and `(|x_a - x_b|, 0)`, which keeps the mesh's scale.
/// One Cholesky factorization of the free block of `Q` (size `2 (#V - 2)`).
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::InvalidVertex`] for a pin out of range or two pins on one vertex, with
/// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry and
/// with [`ConformalError::Linalg`] if the free block cannot be factored.
pub fn lscm_map(mesh: &TriMesh, pins: Option<[Pin; 2]>) -> Result<DiskMap, ConformalError> {
    let domain = DiskDomain::new(mesh)?;
    let n = mesh.vertex_count();
    let pins = match pins {
        Some(p) => {
            for pin in &p {
                if pin.vertex >= n {
                    return Err(ConformalError::InvalidVertex {
                        vertex: pin.vertex,
                        role: "pinned vertex",
                        reason: format!("the mesh has only {n} vertices"),
                    });
                }
            }
            if p[0].vertex == p[1].vertex {
                return Err(ConformalError::InvalidVertex {
                    vertex: p[0].vertex,
                    role: "pinned vertex",
                    reason: "both pins are on it".into(),
                });
            }
            if p[0].position == p[1].position {
                return Err(ConformalError::InvalidArgument(
                    "the two pins have the same image".into(),
                ));
            }
            p
        }
        None => {
            let [a, b] = far_boundary_pair(mesh, &domain.boundary);
            let d = norm(sub(mesh.position(a), mesh.position(b)));
            [
                Pin {
                    vertex: a,
                    position: [0.0, 0.0],
                },
                Pin {
                    vertex: b,
                    position: [d, 0.0],
                },
            ]
        }
    };
    let q = conformal_energy_matrix(&cotan_laplacian(mesh), &domain.boundary)?;
    let pinned: Vec<usize> = vec![
        pins[0].vertex,
        pins[1].vertex,
        n + pins[0].vertex,
        n + pins[1].vertex,
    ];
    let values = [
        pins[0].position[0],
        pins[1].position[0],
        pins[0].position[1],
        pins[1].position[1],
    ];
    let mut is_pinned = vec![false; 2 * n];
    for &p in &pinned {
        is_pinned[p] = true;
    }
    let free: Vec<usize> = (0..2 * n).filter(|&i| !is_pinned[i]).collect();
    let factor = Cholesky::new(&submatrix(&q, &free, &free))?;
    let rhs: Vec<f64> = mul_vec(&submatrix(&q, &free, &pinned), &values)
        .into_iter()
        .map(|x| -x)
        .collect();
    let x_free = factor.solve(&rhs);
    let mut x = vec![0.0; 2 * n];
    for (&i, &v) in free.iter().zip(&x_free) {
        x[i] = v;
    }
    for (&i, &v) in pinned.iter().zip(&values) {
        x[i] = v;
    }
    let uv: Vec<[f64; 2]> = (0..n).map(|i| [x[i], x[n + i]]).collect();
    check_result(&uv, "lscm")?;
    Ok(DiskMap {
        uv,
        method: DiskMethod::Lscm,
        boundary_loop: domain.boundary_u32(),
        solve: SolveInfo::direct(1),
    })
}

/// The matrix `Q = [[L, -M], [M, L]]` (2#V by 2#V, u-block then v-block) of the conformal energy
/// `E_C = (1/2) x^T Q x` (module documentation), from the #V by #V cotan Laplacian `laplacian`
/// (positive semidefinite convention) and the boundary `loop_vertices` oriented with the surface
/// on the left (edge `k` from `loop_vertices[k]` to `loop_vertices[k + 1]`, cyclically).
///
/// Fails with [`ConformalError::Linalg`] if a loop vertex is outside the Laplacian.
pub fn conformal_energy_matrix(
    laplacian: &SparseMatrix,
    loop_vertices: &[usize],
) -> Result<SparseMatrix, ConformalError> {
    let n = laplacian.nrows();
    let m = loop_vertices.len();
    let mut builder = TripletBuilder::new(2 * n, 2 * n);
    for (i, j, v) in triplets(laplacian) {
        builder.push(i, j, v);
        builder.push(n + i, n + j, v);
    }
    for k in 0..m {
        let (a, b) = (loop_vertices[k], loop_vertices[(k + 1) % m]);
        // -M in the upper right block, M in the lower left, M_ab = 1/2 = -M_ba.
        builder.push(a, n + b, -0.5);
        builder.push(b, n + a, 0.5);
        builder.push(n + a, b, 0.5);
        builder.push(n + b, a, -0.5);
    }
    Ok(builder.build()?)
}

/// Two boundary vertices far apart: the end points of a double sweep (the boundary vertex farthest,
/// in 3D, from the first loop vertex, then the one farthest from it). The pair's distance is at
/// least half the boundary's diameter. `loop_vertices` must be non-empty indices into `mesh`.
pub fn far_boundary_pair(mesh: &TriMesh, loop_vertices: &[usize]) -> [usize; 2] {
    let farthest = |from: usize| {
        let p = mesh.position(from);
        let mut best = (from, -1.0);
        for &v in loop_vertices {
            let d = norm(sub(mesh.position(v), p));
            if d > best.1 {
                best = (v, d);
            }
        }
        best.0
    };
    let a = farthest(loop_vertices[0]);
    let b = farthest(a);
    [a, b]
}
