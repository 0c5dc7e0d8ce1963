//! Angle-based refinement: the spherical counterpart of angle-based flattening (Sheffer and de
//! Sturler 2001), done directly on vertex positions.
//!
//! Minimizes `E(x) = sum over corners penalty(theta_c(x) - theta_c^0)`, `theta_c(x)` the corner angle
//! of the chordal triangle of the mapped vertices and `theta_c^0` the angle of the input triangle,
//! over maps into the unit sphere; the penalty is the square or a smoothed absolute value
//! ([`AnglePenalty`]). With `u = x_j - x_i`, `v = x_k - x_i` and `n` the unit normal of
//! `u x v`, the corner angle at `i` has gradient `-(n x u)/|u|^2` in `x_j`, `(n x v)/|v|^2` in `x_k`
//! and minus their sum in `x_i`; the chain rule multiplies them by the penalty's slope. The objective is blind to flips (a flipped chordal triangle has the
//! same unsigned angles as its mirror image), which is why the line search of the shared L-BFGS
//! rejects them. The preconditioner is the cotan stiffness with the input angles and face weights
//! `2 / A_f` (`A_f` the area of the face on the starting map): the objective is scale free, so its
//! Hessian grows like one over the face area, and only its anti-conformal part is stiff, which a
//! Dirichlet form captures up to a bounded factor away from the Mobius directions.

use super::refine::{
    check_refine_input, chordal_areas, minimize_on_spheres, Preconditioner, RefineReport,
    RefineSettings, SphereObjective,
};
use crate::error::ConformalError;
use koebe_mesh::geometry::{corner_angles, cross, dot, norm, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// The per-corner penalty of the angle refinement, a function of the error `r = theta - theta^0`
/// (radians).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum AnglePenalty {
    /// `r^2`: least squares.
    Squared,
    /// `sqrt(r^2 + epsilon^2) - epsilon`: a smoothed absolute value, so the sum approximates the
    /// total (and the mean) absolute angle error, the figure maps are compared by; `epsilon` in
    /// radians.
    SmoothAbsolute {
        /// Smoothing radius, radians.
        epsilon: f64,
    },
}

impl AnglePenalty {
    /// The penalty and its derivative at `r`.
    fn value_slope(self, r: f64) -> (f64, f64) {
        match self {
            AnglePenalty::Squared => (r * r, 2.0 * r),
            AnglePenalty::SmoothAbsolute { epsilon } => {
                let h = (r * r + epsilon * epsilon).sqrt();
                (h - epsilon, r / h)
            }
        }
    }
}

/// Smoothing radius of [`refine_angles`]: 0.05 degrees.
const SMOOTH_ABSOLUTE_EPSILON: f64 = 0.05 * std::f64::consts::PI / 180.0;

/// Refines a map of a closed genus-0 mesh onto the sphere by minimizing the smoothed absolute corner
/// angle errors of its chordal triangles ([`refine_angles_with`] with
/// [`AnglePenalty::SmoothAbsolute`], `epsilon` = 0.05 degrees), so the sum that is minimized is close
/// to the mean angle error that maps are compared by. On the fsaverage5 pial surface, least squares
/// ([`AnglePenalty::Squared`]) converges to a corner mean of 2.02 degrees, the smoothed absolute
/// value reaches 1.84 from the same start. The report's energies are sums of squared errors (rad^2)
/// at the start and at the end, for comparison with least squares.
///
/// Fails like [`refine_angles_with`].
pub fn refine_angles(
    mesh: &TriMesh,
    positions: &mut Vec<[f64; 3]>,
    settings: &RefineSettings,
) -> Result<RefineReport, ConformalError> {
    let initial = angle_energy(mesh, positions)?;
    let mut report = refine_angles_with(
        mesh,
        positions,
        settings,
        AnglePenalty::SmoothAbsolute {
            epsilon: SMOOTH_ABSOLUTE_EPSILON,
        },
    )?;
    report.initial_energy = initial;
    report.final_energy = angle_energy(mesh, positions)?;
    Ok(report)
}

/// Refines a map of a closed genus-0 mesh onto the sphere by minimizing `sum over corners
/// penalty(theta_c - theta_c^0)` for the chordal triangles against the input triangles (module docs), holding the area
/// centroid ([`super::vertex_areas`] weights) where it is (exactly, by Mobius recentering, when it
/// starts at the origin) and never letting a face flip.
///
/// `mesh`: the input surface; `positions`: #V unit vectors, the starting map (typically the linear
/// map, centered), overwritten with the result. One sparse Cholesky factorization of `#V` unknowns
/// for the preconditioner; per iteration one pass over the faces (in parallel) and three solves.
///
/// Fails like [`super::refine_conformal`].
pub fn refine_angles_with(
    mesh: &TriMesh,
    positions: &mut Vec<[f64; 3]>,
    settings: &RefineSettings,
    penalty: AnglePenalty,
) -> Result<RefineReport, ConformalError> {
    let weights = check_refine_input(mesh, positions)?;
    let n = mesh.vertex_count();
    let triangles = mesh.triangles();
    let target = corner_angles(mesh);
    let areas = chordal_areas(triangles, positions);
    let mean_area = areas.iter().sum::<f64>() / areas.len().max(1) as f64;
    // Faces that are (nearly) degenerate on the start would get unbounded weights; floor them.
    let face_weights: Vec<f64> = areas
        .iter()
        .map(|&a| 2.0 / a.max(1e-6 * mean_area))
        .collect();
    let mut shift = vec![0.0; n];
    for (t, w) in triangles.iter().zip(&face_weights) {
        for &v in t {
            shift[v as usize] += 0.5 * w * mean_area / 3.0;
        }
    }
    let cotangents = koebe_discrete::face_cotangents(mesh)?;
    let preconditioner = Preconditioner::new(n, triangles, &cotangents, &face_weights, &shift)?;
    let objective = AngleObjective {
        triangles,
        target,
        preconditioner,
        penalty,
    };
    minimize_on_spheres(&objective, triangles, &weights, positions, settings)
}

/// The angle objective `sum over corners (theta_c - theta_c^0)^2` (rad^2) of `positions` (#V points)
/// against the corner angles of `mesh`. Fails with [`ConformalError::CountMismatch`] for a wrong
/// count.
pub fn angle_energy(mesh: &TriMesh, positions: &[[f64; 3]]) -> Result<f64, ConformalError> {
    if positions.len() != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "positions",
            expected: mesh.vertex_count(),
            found: positions.len(),
        });
    }
    let target = corner_angles(mesh);
    let per_face = face_terms(
        mesh.triangles(),
        &target,
        positions,
        AnglePenalty::Squared,
        false,
    );
    Ok(per_face.iter().map(|(e, _)| e).sum())
}

struct AngleObjective<'a> {
    triangles: &'a [[u32; 3]],
    target: Vec<[f64; 3]>,
    preconditioner: Preconditioner,
    penalty: AnglePenalty,
}

/// Per face: the objective and (when asked) its gradient in the three corner positions.
fn face_terms(
    triangles: &[[u32; 3]],
    target: &[[f64; 3]],
    x: &[[f64; 3]],
    penalty: AnglePenalty,
    with_gradient: bool,
) -> Vec<(f64, [[f64; 3]; 3])> {
    triangles
        .par_iter()
        .zip(target.par_iter())
        .map(|(t, a0)| {
            let p = t.map(|v| x[v as usize]);
            let mut energy = 0.0;
            let mut grad = [[0.0; 3]; 3];
            for c in 0..3 {
                let (j, k) = ((c + 1) % 3, (c + 2) % 3);
                let u = sub(p[j], p[c]);
                let v = sub(p[k], p[c]);
                let w = cross(u, v);
                let s = norm(w);
                let theta = s.atan2(dot(u, v));
                let (value, slope) = penalty.value_slope(theta - a0[c]);
                energy += value;
                if with_gradient && s > 0.0 {
                    let nrm = w.map(|q| q / s);
                    let (uu, vv) = (dot(u, u), dot(v, v));
                    let gu = cross(nrm, u);
                    let gv = cross(nrm, v);
                    for d in 0..3 {
                        let dj = -gu[d] / uu;
                        let dk = gv[d] / vv;
                        grad[j][d] += slope * dj;
                        grad[k][d] += slope * dk;
                        grad[c][d] -= slope * (dj + dk);
                    }
                }
            }
            (energy, grad)
        })
        .collect()
}

impl SphereObjective for AngleObjective<'_> {
    fn energy(&self, x: &[[f64; 3]]) -> f64 {
        face_terms(self.triangles, &self.target, x, self.penalty, false)
            .iter()
            .map(|(e, _)| e)
            .sum()
    }
    fn energy_gradient(&self, x: &[[f64; 3]], gradient: &mut [[f64; 3]]) -> f64 {
        gradient.iter_mut().for_each(|g| *g = [0.0; 3]);
        let mut energy = 0.0;
        for (t, (e, g)) in self.triangles.iter().zip(face_terms(
            self.triangles,
            &self.target,
            x,
            self.penalty,
            true,
        )) {
            energy += e;
            for c in 0..3 {
                let gi = &mut gradient[t[c] as usize];
                for d in 0..3 {
                    gi[d] += g[c][d];
                }
            }
        }
        energy
    }
    fn precondition(&self, g: &[[f64; 3]]) -> Vec<[f64; 3]> {
        self.preconditioner.apply(g)
    }
}
