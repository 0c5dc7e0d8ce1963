//! Spectral conformal parameterization (Mullen, Tong, Alliez, Desbrun, "Spectral Conformal
//! Parameterization", SGP 2008, section 4): minimize the conformal energy `E_C = (1/2) x^T Q x`
//! (see [`super::lscm`]) subject to `x^T B x = 1` and `x` orthogonal in `B` to the constant maps,
//! `B` the lumped boundary mass matrix (`B_ii` half the length of the two boundary edges at `i`,
//! repeated for the u- and v-blocks). The minimizer is the smallest nontrivial generalized
//! eigenvector of `Q x = lambda B x`, found by shifted inverse iteration with one Cholesky
//! factorization of `Q - sigma B` (no dense eigensolver), the two constant maps deflated.
//!
//! The eigenvector is scaled so that the image has the surface's total area (the eigenproblem
//! fixes only its boundary norm); its boundary centroid is at the origin.

use super::lscm::conformal_energy_matrix;
use super::{check_result, DiskDomain, DiskMap, DiskMethod, SolveInfo};
use crate::error::ConformalError;
use crate::normalize::signed_area;
use koebe_discrete::{boundary_mass, cotan_laplacian, MassKind};
use koebe_linalg::{smallest_generalized_eigenpairs, triplets, EigenOptions, TripletBuilder};
use koebe_mesh::geometry::face_areas;
use koebe_mesh::TriMesh;

/// Options of [`scp_map`]; `Default`: relative eigen-residual `1e-10`, at most 1000 iterations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScpOptions {
    /// Convergence threshold of the relative residual `|Q x - lambda B x| / (|Q x| + |lambda| |B x|)`.
    pub tolerance: f64,
    /// Iteration limit of the inverse iteration.
    pub max_iterations: usize,
}

impl Default for ScpOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 1000,
        }
    }
}

/// The spectral conformal parameterization of a disk-like `mesh` (free boundary).
///
/// Returns the map and, in [`DiskMap::solve`], the inverse iteration's count, convergence and
/// final relative residual (an unconverged iteration still returns its last iterate).
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry and
/// with [`ConformalError::Linalg`] if the shifted matrix cannot be factored.
pub fn scp_map(mesh: &TriMesh, options: &ScpOptions) -> Result<DiskMap, ConformalError> {
    let domain = DiskDomain::new(mesh)?;
    let n = mesh.vertex_count();
    let q = conformal_energy_matrix(&cotan_laplacian(mesh), &domain.boundary)?;
    let mass = boundary_mass(mesh, &[domain.boundary_u32()], MassKind::Lumped)?;
    // The same boundary mass on the u-block and the v-block.
    let mut builder = TripletBuilder::new(2 * n, 2 * n);
    for (i, j, v) in triplets(&mass) {
        builder.push(i, j, v);
        builder.push(n + i, n + j, v);
    }
    let b = builder.build()?;
    let mut ones_u = vec![0.0; 2 * n];
    let mut ones_v = vec![0.0; 2 * n];
    for i in 0..n {
        ones_u[i] = 1.0;
        ones_v[n + i] = 1.0;
    }
    let eigen_options = EigenOptions {
        count: 1,
        tolerance: options.tolerance,
        max_iterations: options.max_iterations,
        deflation: vec![ones_u, ones_v],
        ..EigenOptions::default()
    };
    let result = smallest_generalized_eigenpairs(&q, &b, &eigen_options)?;
    let x = result.eigenvectors.first().ok_or_else(|| {
        ConformalError::InvalidArgument("the eigensolver returned no eigenvector".into())
    })?;
    let mut uv: Vec<[f64; 2]> = (0..n).map(|i| [x[i], x[n + i]]).collect();
    let area = signed_area(&uv, mesh.triangles());
    let surface: f64 = face_areas(mesh).iter().sum();
    let s = (surface / area.abs()).sqrt();
    for p in &mut uv {
        p[0] *= s;
        p[1] *= s;
    }
    check_result(&uv, "scp")?;
    Ok(DiskMap {
        uv,
        method: DiskMethod::Scp,
        boundary_loop: domain.boundary_u32(),
        solve: SolveInfo {
            factorizations: 1,
            iterations: result.iterations,
            converged: result.converged,
            residual: result.residuals.first().copied().unwrap_or(f64::NAN),
        },
    })
}
