//! Harmonic energy descent on the sphere (Gu, Wang, Chan, Thompson, Yau, "Genus zero surface
//! conformal mapping and its application to brain surface mapping", IEEE TMI 23(8), 2004).
//!
//! The discrete Dirichlet energy of the map with the cotan weights of the *input* mesh,
//! `E(x) = 1/2 sum_c x_c^T L x_c` (`x_c` the c-th coordinate of all #V images, `L` the cotan
//! Laplacian of the input), is minimized over maps into the unit sphere. Its tangential gradient
//! `(I - x_i x_i^T)(L x)_i` is the tangential Laplacian of Gu et al.; instead of their explicit flow,
//! the descent is L-BFGS preconditioned by `L + diag(a)`, `a` the vertex areas of the starting map
//! on the sphere (the Hessian of E on the sphere is `L - diag(lambda)` with `lambda_i = x_i . (L x)_i`
//! close to twice the vertex's spherical area for a conformal map, so the preconditioned spectrum is
//! bounded away from 0 apart from the Mobius directions, which the centering removes).
//! The minimizers of the continuous energy among degree-one maps are exactly the conformal maps; the
//! discrete energy can always be lowered by collapsing the image toward a point, which the fixed
//! area centroid prevents.

use super::refine::{
    check_refine_input, chordal_areas, minimize_on_spheres, Preconditioner, RefineReport,
    RefineSettings, SphereObjective,
};
use crate::error::ConformalError;
use koebe_linalg::{mul_vec, SparseMatrix};
use koebe_mesh::TriMesh;

/// Refines a map of a closed genus-0 mesh onto the sphere by harmonic energy descent with the cotan
/// weights of the input (module docs), holding the area centroid ([`super::vertex_areas`] weights)
/// where it is (to first order; exactly, by Mobius recentering, when it starts at the origin), and
/// never letting a face flip.
///
/// `mesh`: the input surface; `positions`: #V unit vectors, the starting map (typically
/// [`super::linear_sphere_map`] centered by [`super::center_by_area`]), overwritten with the result.
/// Returns the energies, iterations and whether the relative energy change fell below
/// `settings.relative_tolerance`. One sparse Cholesky factorization of `#V` unknowns, three solves
/// and three sparse products per iteration.
///
/// Fails like [`super::check_sphere_topology`], with [`ConformalError::CountMismatch`] or
/// [`ConformalError::InvalidVertex`] for positions of the wrong count or not of unit length, and with
/// [`ConformalError::Linalg`] if the preconditioner cannot be factored.
pub fn refine_conformal(
    mesh: &TriMesh,
    positions: &mut Vec<[f64; 3]>,
    settings: &RefineSettings,
) -> Result<RefineReport, ConformalError> {
    let weights = check_refine_input(mesh, positions)?;
    let n = mesh.vertex_count();
    let triangles = mesh.triangles();
    let laplacian = koebe_discrete::cotan_laplacian(mesh);
    let areas = chordal_areas(triangles, positions);
    let mut shift = vec![0.0; n];
    for (t, a) in triangles.iter().zip(&areas) {
        for &v in t {
            shift[v as usize] += a / 3.0;
        }
    }
    let preconditioner = Preconditioner::new(
        n,
        triangles,
        &koebe_discrete::face_cotangents(mesh)?,
        &vec![1.0; triangles.len()],
        &shift,
    )?;
    let objective = Dirichlet {
        laplacian,
        preconditioner,
    };
    minimize_on_spheres(&objective, triangles, &weights, positions, settings)
}

/// Cotan Dirichlet energy `1/2 sum_c x_c^T L x_c` of `positions` (#V points) with the cotan
/// Laplacian of `mesh`. Fails with [`ConformalError::CountMismatch`] for a wrong count.
pub fn dirichlet_energy(mesh: &TriMesh, positions: &[[f64; 3]]) -> Result<f64, ConformalError> {
    if positions.len() != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "positions",
            expected: mesh.vertex_count(),
            found: positions.len(),
        });
    }
    let laplacian = koebe_discrete::cotan_laplacian(mesh);
    Ok(energy_gradient(&laplacian, positions, None))
}

struct Dirichlet {
    laplacian: SparseMatrix,
    preconditioner: Preconditioner,
}

fn energy_gradient(
    laplacian: &SparseMatrix,
    x: &[[f64; 3]],
    mut gradient: Option<&mut [[f64; 3]]>,
) -> f64 {
    let mut energy = 0.0;
    for c in 0..3 {
        let column: Vec<f64> = x.iter().map(|p| p[c]).collect();
        let lx = mul_vec(laplacian, &column);
        energy += 0.5 * column.iter().zip(&lx).map(|(a, b)| a * b).sum::<f64>();
        if let Some(g) = gradient.as_deref_mut() {
            for (gi, v) in g.iter_mut().zip(&lx) {
                gi[c] = *v;
            }
        }
    }
    energy
}

impl SphereObjective for Dirichlet {
    fn energy(&self, x: &[[f64; 3]]) -> f64 {
        energy_gradient(&self.laplacian, x, None)
    }
    fn energy_gradient(&self, x: &[[f64; 3]], gradient: &mut [[f64; 3]]) -> f64 {
        energy_gradient(&self.laplacian, x, Some(gradient))
    }
    fn precondition(&self, g: &[[f64; 3]]) -> Vec<[f64; 3]> {
        self.preconditioner.apply(g)
    }
}
