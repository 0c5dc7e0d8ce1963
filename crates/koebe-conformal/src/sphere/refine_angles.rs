//! Angle-based refinement: the spherical counterpart of angle-based flattening (Sheffer and de
//! Sturler 2001), done directly on vertex positions.
//!
//! Minimizes `E(x) = sum over corners (theta_c(x) - theta_c^0)^2`, `theta_c(x)` the corner angle of
//! the chordal triangle of the mapped vertices and `theta_c^0` the angle of the input triangle, over
//! maps into the unit sphere. With `u = x_j - x_i`, `v = x_k - x_i` and `n` the unit normal of
//! `u x v`, the corner angle at `i` has gradient `-(n x u)/|u|^2` in `x_j`, `(n x v)/|v|^2` in `x_k`
//! and minus their sum in `x_i`. The objective is blind to flips (a flipped chordal triangle has the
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

/// Refines a map of a closed genus-0 mesh onto the sphere by minimizing the squared corner angle
/// errors of its chordal triangles against the input triangles (module docs), holding the area
/// centroid ([`super::vertex_areas`] weights) where it is (exactly, by Mobius recentering, when it
/// starts at the origin) and never letting a face flip.
///
/// `mesh`: the input surface; `positions`: #V unit vectors, the starting map (typically the linear
/// map, centered), overwritten with the result. One sparse Cholesky factorization of `#V` unknowns
/// for the preconditioner; per iteration one pass over the faces (in parallel) and three solves.
///
/// Fails like [`super::refine_conformal`].
pub fn refine_angles(
    mesh: &TriMesh,
    positions: &mut Vec<[f64; 3]>,
    settings: &RefineSettings,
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
    let per_face = face_terms(mesh.triangles(), &target, positions, false);
    Ok(per_face.iter().map(|(e, _)| e).sum())
}

struct AngleObjective<'a> {
    triangles: &'a [[u32; 3]],
    target: Vec<[f64; 3]>,
    preconditioner: Preconditioner,
}

/// Per face: the objective and (when asked) its gradient in the three corner positions.
fn face_terms(
    triangles: &[[u32; 3]],
    target: &[[f64; 3]],
    x: &[[f64; 3]],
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
                let r = theta - a0[c];
                energy += r * r;
                if with_gradient && s > 0.0 {
                    let nrm = w.map(|q| q / s);
                    let (uu, vv) = (dot(u, u), dot(v, v));
                    let gu = cross(nrm, u);
                    let gv = cross(nrm, v);
                    for d in 0..3 {
                        let dj = -gu[d] / uu;
                        let dk = gv[d] / vv;
                        grad[j][d] += 2.0 * r * dj;
                        grad[k][d] += 2.0 * r * dk;
                        grad[c][d] -= 2.0 * r * (dj + dk);
                    }
                }
            }
            (energy, grad)
        })
        .collect()
}

impl SphereObjective for AngleObjective<'_> {
    fn energy(&self, x: &[[f64; 3]]) -> f64 {
        face_terms(self.triangles, &self.target, x, false)
            .iter()
            .map(|(e, _)| e)
            .sum()
    }
    fn energy_gradient(&self, x: &[[f64; 3]], gradient: &mut [[f64; 3]]) -> f64 {
        gradient.iter_mut().for_each(|g| *g = [0.0; 3]);
        let mut energy = 0.0;
        for (t, (e, g)) in
            self.triangles
                .iter()
                .zip(face_terms(self.triangles, &self.target, x, true))
        {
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
