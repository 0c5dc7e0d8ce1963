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
//!
//! The same energy in complex form, `z = u + i v`: `E_C = (1/2) z^H H z` with the Hermitian
//! `H = L + i M` (`Q` is `H` acting on real and imaginary parts). [`lscm_map`] factors the free
//! block of `H` (`#V - 2` unknowns, the fill of `L`) by a complex Cholesky factorization, which is
//! several times cheaper than the real `2 (#V - 2)` form: a fill-reducing ordering of `Q` does not
//! see that its two blocks share one pattern (on a 5k-vertex grid its factor holds 4.3 times the
//! values of `H`'s). [`lscm_map_with`] can still solve the real form; both give the same map up
//! to round-off.

use super::{check_result, DiskDomain, DiskMap, DiskMethod, SolveInfo};
use crate::error::ConformalError;
use koebe_linalg::{
    complex_from_parts, mul_vec, mul_vec_complex, submatrix, triplets, Cholesky, Complex64,
    HermitianCholesky, SparseMatrix, TripletBuilder,
};
use koebe_mesh::geometry::{norm, sub};
use koebe_mesh::{AsSurface, TriMesh};

/// Which linear system [`lscm_map_with`] factors; both give the same map up to round-off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LscmSystem {
    /// The `#V - 2` complex Hermitian system `H_FF z_F = -H_FP z_P` (module documentation), the
    /// default: its factor has the fill of the cotan Laplacian.
    #[default]
    Complex,
    /// The `2 (#V - 2)` real system of `Q` (u-block then v-block).
    Real,
}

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
/// One complex Cholesky factorization of the free block of `H` (size `#V - 2`); see
/// [`lscm_map_with`] for the real form.
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::InvalidVertex`] for a pin out of range or two pins on one vertex, with
/// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry and
/// with [`ConformalError::Linalg`] if the free block cannot be factored.
pub fn lscm_map(input: &impl AsSurface, pins: Option<[Pin; 2]>) -> Result<DiskMap, ConformalError> {
    lscm_map_with(input, pins, LscmSystem::Complex)
}

/// [`lscm_map`] solving the given `system`: the complex `#V - 2` form or the real `2 (#V - 2)`
/// form of the same minimization. Fails like [`lscm_map`].
pub fn lscm_map_with(
    input: &impl AsSurface,
    pins: Option<[Pin; 2]>,
    system: LscmSystem,
) -> Result<DiskMap, ConformalError> {
    let surface = input.as_surface()?;
    let mesh = surface.mesh();
    let (domain, laplacian) = DiskDomain::with_laplacian(&surface)?;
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
    let uv = match system {
        LscmSystem::Complex => solve_complex_form(&laplacian, &domain.boundary, &pins)?,
        LscmSystem::Real => solve_real_form(&laplacian, &domain.boundary, &pins)?,
    };
    check_result(&uv, "lscm")?;
    Ok(domain.map(uv, DiskMethod::Lscm, SolveInfo::direct(1)))
}

/// The LSCM minimizer from the complex form: `H_FF z_F = -H_FP z_P`, `H = L + i M`.
fn solve_complex_form(
    laplacian: &SparseMatrix,
    loop_vertices: &[usize],
    pins: &[Pin; 2],
) -> Result<Vec<[f64; 2]>, ConformalError> {
    let n = laplacian.nrows();
    let area = boundary_area_matrix(n, loop_vertices)?;
    let pinned = [pins[0].vertex, pins[1].vertex];
    let free: Vec<usize> = (0..n).filter(|i| !pinned.contains(i)).collect();
    let h_free = complex_from_parts(
        &submatrix(laplacian, &free, &free),
        &submatrix(&area, &free, &free),
    )?;
    let factor = HermitianCholesky::new(&h_free)?;
    let z_pinned: Vec<Complex64> = pins
        .iter()
        .map(|p| Complex64::new(p.position[0], p.position[1]))
        .collect();
    let re = mul_vec_complex(&submatrix(laplacian, &free, &pinned), &z_pinned);
    let im = mul_vec_complex(&submatrix(&area, &free, &pinned), &z_pinned);
    // -(L_FP + i M_FP) z_P
    let rhs: Vec<Complex64> = re
        .iter()
        .zip(&im)
        .map(|(a, b)| Complex64::new(b.im - a.re, -a.im - b.re))
        .collect();
    let z_free = factor.solve(&rhs);
    let mut uv = vec![[0.0; 2]; n];
    for (&i, z) in free.iter().zip(&z_free) {
        uv[i] = [z.re, z.im];
    }
    for p in pins {
        uv[p.vertex] = p.position;
    }
    Ok(uv)
}

/// The LSCM minimizer from the real form: `Q_FF x_F = -Q_FP x_P`.
fn solve_real_form(
    laplacian: &SparseMatrix,
    loop_vertices: &[usize],
    pins: &[Pin; 2],
) -> Result<Vec<[f64; 2]>, ConformalError> {
    let n = laplacian.nrows();
    let q = conformal_energy_matrix(laplacian, loop_vertices)?;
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
    Ok((0..n).map(|i| [x[i], x[n + i]]).collect())
}

/// The antisymmetric `#V x #V` matrix `M` of the signed image area, `A = u^T M v`: `M_ij = 1/2`
/// and `M_ji = -1/2` for each boundary edge `i -> j` of `loop_vertices` (surface on the left).
///
/// Fails with [`ConformalError::Linalg`] if a loop vertex is not below `n`.
pub fn boundary_area_matrix(
    n: usize,
    loop_vertices: &[usize],
) -> Result<SparseMatrix, ConformalError> {
    let m = loop_vertices.len();
    let mut builder = TripletBuilder::with_capacity(n, n, 2 * m);
    for k in 0..m {
        let (a, b) = (loop_vertices[k], loop_vertices[(k + 1) % m]);
        builder.push(a, b, 0.5);
        builder.push(b, a, -0.5);
    }
    Ok(builder.build()?)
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
