//! Riemannian L-BFGS on the product of unit spheres, shared by both refinements.
//!
//! One step: the Euclidean gradient is projected to the tangent planes, `g_i = (I - x_i x_i^T) grad_i`;
//! the two-loop recursion (Nocedal and Wright, "Numerical Optimization", algorithm 7.4) turns it into
//! a direction, with the tangent-projected inverse of a sparse SPD preconditioner (factored once per
//! refinement) as the initial inverse Hessian. The direction loses its infinitesimal boost part,
//! `d_i -> d_i - (I - x_i x_i^T) a` with `a` chosen so that `sum_i w_i d_i = 0`, so the area centroid
//! stays put to first order; the retraction is `x_i -> (x_i + t d_i) / |x_i + t d_i|`. The backtracking
//! line search halves `t` until (1) no face that faced outward faces inward or degenerates (the
//! objectives cannot see a flip: angles of a flipped chordal triangle are as good as any) and (2) the
//! Armijo condition holds. When the start was centered, every accepted step is followed by the exact
//! Mobius recentering of [`super::center_by_area`] (second order small). Memory pairs are kept as
//! ambient vectors and the result is projected, the usual cheap vector transport.

use super::mobius::{center_by_area, solve3};
use super::{normalized, orientation, weighted_centroid};
use crate::error::ConformalError;
use koebe_mesh::geometry::{dot, norm};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Stopping rule and line search of the sphere refinements. `Default`: 500 iterations, relative
/// energy change 1e-9, memory 8, 40 halvings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineSettings {
    /// Iteration cap (accepted steps).
    pub max_iterations: usize,
    /// Stop when an accepted step changes the energy by less than this fraction of it.
    pub relative_tolerance: f64,
    /// Number of L-BFGS correction pairs kept.
    pub memory: usize,
    /// Step halvings before the line search gives up (the refinement then stops, not converged
    /// unless the energy had stopped changing).
    pub max_halvings: usize,
}

impl Default for RefineSettings {
    fn default() -> Self {
        Self {
            max_iterations: 500,
            relative_tolerance: 1e-9,
            memory: 8,
            max_halvings: 40,
        }
    }
}

/// How a refinement ended.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineReport {
    /// Accepted steps.
    pub iterations: usize,
    /// Whether the relative energy change fell below the tolerance before the iteration cap.
    pub converged: bool,
    /// Objective at the start.
    pub initial_energy: f64,
    /// Objective at the end.
    pub final_energy: f64,
    /// Trial steps the line search rejected because a face would have flipped.
    pub flip_rejections: usize,
    /// Faces facing inward at the end (never more than at the start).
    pub flipped_faces: usize,
}

/// An objective on `#V` points of the sphere.
pub(crate) trait SphereObjective: Sync {
    /// The objective at `x`.
    fn energy(&self, x: &[[f64; 3]]) -> f64;
    /// The objective and its Euclidean gradient (written into `gradient`, #V) at `x`.
    fn energy_gradient(&self, x: &[[f64; 3]], gradient: &mut [[f64; 3]]) -> f64;
    /// Applies the inverse of the preconditioner to `g` (#V ambient vectors).
    fn precondition(&self, g: &[[f64; 3]]) -> Vec<[f64; 3]>;
}

/// An L-BFGS correction pair `(s, y, 1 / s.y)`.
type CurvaturePair = (Vec<[f64; 3]>, Vec<[f64; 3]>, f64);

/// Minimizes `objective` over `x` (#V unit vectors, changed in place) holding the `weights` centroid.
pub(crate) fn minimize_on_spheres(
    objective: &dyn SphereObjective,
    triangles: &[[u32; 3]],
    weights: &[f64],
    x: &mut Vec<[f64; 3]>,
    settings: &RefineSettings,
) -> Result<RefineReport, ConformalError> {
    let n = x.len();
    let recenter = norm(weighted_centroid(x, weights)) < 1e-9;
    let total_weight: f64 = weights.iter().sum();
    let mut gradient = vec![[0.0; 3]; n];
    let mut energy = objective.energy_gradient(x, &mut gradient);
    project_tangent(x, &mut gradient);
    let initial_energy = energy;
    let mut pairs: VecDeque<CurvaturePair> = VecDeque::new();
    let mut iterations = 0;
    let mut converged = false;
    let mut flip_rejections = 0;
    let mut trial = vec![[0.0; 3]; n];
    let mut new_gradient = vec![[0.0; 3]; n];
    while iterations < settings.max_iterations {
        if !energy.is_finite() {
            return Err(ConformalError::InvalidArgument(
                "sphere refinement: the objective is not finite".into(),
            ));
        }
        let mut direction = two_loop(objective, x, &gradient, &pairs);
        remove_boost(x, weights, total_weight, &mut direction);
        let mut slope = dot_all(&gradient, &direction);
        if !(slope < 0.0) {
            // Not a descent direction: forget the curvature pairs and use the preconditioned gradient.
            pairs.clear();
            direction = two_loop(objective, x, &gradient, &pairs);
            remove_boost(x, weights, total_weight, &mut direction);
            slope = dot_all(&gradient, &direction);
            if !(slope < 0.0) {
                converged = true;
                break;
            }
        }
        // Cap the first trial so that no point moves farther than 0.5 (chordally, about 30 degrees).
        let longest = direction
            .iter()
            .map(|d| dot(*d, *d).sqrt())
            .fold(0.0, f64::max);
        let mut t = if longest > 0.5 { 0.5 / longest } else { 1.0 };
        let mut accepted = None;
        for _ in 0..settings.max_halvings {
            retract(x, &direction, t, &mut trial);
            if creates_flip(triangles, x, &trial) {
                flip_rejections += 1;
                t *= 0.5;
                continue;
            }
            let e = objective.energy(&trial);
            if e <= energy + 1e-4 * t * slope {
                accepted = Some(e);
                break;
            }
            t *= 0.5;
        }
        if accepted.is_none() {
            // No admissible step along the quasi-Newton direction: retry once along the
            // preconditioned gradient, then stop (not converged: the line search stalled).
            if pairs.is_empty() {
                break;
            }
            pairs.clear();
            continue;
        }
        if recenter {
            let before = trial.clone();
            center_by_area(&mut trial, weights)?;
            if creates_flip(triangles, x, &trial) {
                trial = before;
            }
        }
        let new_energy = objective.energy_gradient(&trial, &mut new_gradient);
        project_tangent(&trial, &mut new_gradient);
        let s: Vec<[f64; 3]> = trial
            .iter()
            .zip(x.iter())
            .map(|(a, b)| sub3(*a, *b))
            .collect();
        let y: Vec<[f64; 3]> = new_gradient
            .iter()
            .zip(&gradient)
            .map(|(a, b)| sub3(*a, *b))
            .collect();
        let sy = dot_all(&s, &y);
        if sy > 1e-12 * dot_all(&s, &s).sqrt() * dot_all(&y, &y).sqrt() && sy > 0.0 {
            if pairs.len() == settings.memory.max(1) {
                pairs.pop_front();
            }
            pairs.push_back((s, y, 1.0 / sy));
        }
        let change = (energy - new_energy).abs() / energy.abs().max(f64::MIN_POSITIVE);
        std::mem::swap(x, &mut trial);
        std::mem::swap(&mut gradient, &mut new_gradient);
        energy = new_energy;
        iterations += 1;
        if change < settings.relative_tolerance {
            converged = true;
            break;
        }
    }
    let flipped_faces = triangles
        .par_iter()
        .filter(|t| !(orientation(x, t) > 0.0))
        .count();
    Ok(RefineReport {
        iterations,
        converged,
        initial_energy,
        final_energy: energy,
        flip_rejections,
        flipped_faces,
    })
}

/// L-BFGS two-loop recursion: `-H g` with the preconditioner, scaled by the newest pair, as `H_0`.
fn two_loop(
    objective: &dyn SphereObjective,
    x: &[[f64; 3]],
    gradient: &[[f64; 3]],
    pairs: &VecDeque<CurvaturePair>,
) -> Vec<[f64; 3]> {
    let mut q = gradient.to_vec();
    let mut alphas = Vec::with_capacity(pairs.len());
    for (s, y, rho) in pairs.iter().rev() {
        let alpha = rho * dot_all(s, &q);
        axpy(-alpha, y, &mut q);
        alphas.push(alpha);
    }
    project_tangent(x, &mut q);
    let mut r = objective.precondition(&q);
    project_tangent(x, &mut r);
    if let Some((s, y, _)) = pairs.back() {
        let mut hy = objective.precondition(y);
        project_tangent(x, &mut hy);
        let yhy = dot_all(y, &hy);
        if yhy > 0.0 {
            let gamma = dot_all(s, y) / yhy;
            r.iter_mut().for_each(|v| *v = v.map(|c| c * gamma));
        }
    }
    for ((s, y, rho), alpha) in pairs.iter().zip(alphas.iter().rev()) {
        let beta = rho * dot_all(y, &r);
        axpy(alpha - beta, s, &mut r);
    }
    project_tangent(x, &mut r);
    r.iter_mut().for_each(|v| *v = v.map(|c| -c));
    r
}

/// Removes from `d` the infinitesimal boost `(I - x_i x_i^T) a` that makes `sum_i w_i d_i = 0`.
fn remove_boost(x: &[[f64; 3]], weights: &[f64], total: f64, d: &mut [[f64; 3]]) {
    let mut m = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for ((xi, di), &w) in x.iter().zip(d.iter()).zip(weights) {
        let w = w / total;
        for r in 0..3 {
            b[r] += w * di[r];
            m[r][r] += w;
            for c in 0..3 {
                m[r][c] -= w * xi[r] * xi[c];
            }
        }
    }
    if let Some(a) = solve3(m, b) {
        for (xi, di) in x.iter().zip(d.iter_mut()) {
            let xa = dot(*xi, a);
            for r in 0..3 {
                di[r] -= a[r] - xa * xi[r];
            }
        }
    }
}

fn retract(x: &[[f64; 3]], d: &[[f64; 3]], t: f64, out: &mut [[f64; 3]]) {
    out.par_iter_mut()
        .zip(x.par_iter().zip(d.par_iter()))
        .for_each(|(o, (xi, di))| {
            *o = normalized([xi[0] + t * di[0], xi[1] + t * di[1], xi[2] + t * di[2]]);
        });
}

/// Whether some face that faces outward at `before` faces inward or degenerates at `after`.
fn creates_flip(triangles: &[[u32; 3]], before: &[[f64; 3]], after: &[[f64; 3]]) -> bool {
    triangles
        .par_iter()
        .any(|t| orientation(before, t) > 0.0 && !(orientation(after, t) > 0.0))
}

pub(crate) fn project_tangent(x: &[[f64; 3]], v: &mut [[f64; 3]]) {
    v.par_iter_mut().zip(x.par_iter()).for_each(|(vi, xi)| {
        let a = dot(*vi, *xi);
        for k in 0..3 {
            vi[k] -= a * xi[k];
        }
    });
}

/// `sum_i a_i . b_i`, summed in order (deterministic).
fn dot_all(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter().zip(b).map(|(u, v)| dot(*u, *v)).sum()
}

fn axpy(alpha: f64, x: &[[f64; 3]], y: &mut [[f64; 3]]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        for k in 0..3 {
            yi[k] += alpha * xi[k];
        }
    }
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The sparse SPD preconditioner `H = sum_f w_f K_f + diag(shift)` of both refinements, factored
/// once: `K_f` is the cotan stiffness matrix of face `f` with the corner cotangents of the input
/// mesh (`(K_f)_ij = -cot(theta_k) / 2` for the edge ij opposite corner k), `w_f > 0` a per-face weight.
/// With `w = 1` this is the cotan Laplacian plus a diagonal; with `w_f = 1 / area_f` it matches the
/// scale-free angle objective on faces of very different sizes.
pub(crate) struct Preconditioner {
    factor: koebe_linalg::Cholesky,
}

impl Preconditioner {
    pub(crate) fn new(
        vertex_count: usize,
        triangles: &[[u32; 3]],
        cotangents: &[[f64; 3]],
        face_weights: &[f64],
        shift: &[f64],
    ) -> Result<Self, ConformalError> {
        let mut builder = koebe_linalg::TripletBuilder::new(vertex_count, vertex_count);
        for ((t, cot), &w) in triangles.iter().zip(cotangents).zip(face_weights) {
            for c in 0..3 {
                let (i, j) = (t[(c + 1) % 3] as usize, t[(c + 2) % 3] as usize);
                let value = 0.5 * w * cot[c];
                builder.push(i, j, -value);
                builder.push(j, i, -value);
                builder.push(i, i, value);
                builder.push(j, j, value);
            }
        }
        for (v, &s) in shift.iter().enumerate() {
            builder.push(v, v, s);
        }
        let matrix = builder.build()?;
        Ok(Self {
            factor: koebe_linalg::Cholesky::new(&matrix)?,
        })
    }

    /// `H^{-1} g`, coordinate by coordinate.
    pub(crate) fn apply(&self, g: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let columns: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                self.factor
                    .solve(&g.iter().map(|v| v[k]).collect::<Vec<_>>())
            })
            .collect();
        (0..g.len())
            .map(|i| [columns[0][i], columns[1][i], columns[2][i]])
            .collect()
    }
}

/// Checks what both refinements need of their input and returns the vertex area weights.
pub(crate) fn check_refine_input(
    mesh: &koebe_mesh::TriMesh,
    positions: &[[f64; 3]],
) -> Result<Vec<f64>, ConformalError> {
    super::check_sphere_topology(mesh)?;
    if positions.len() != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "sphere positions",
            expected: mesh.vertex_count(),
            found: positions.len(),
        });
    }
    if let Some(v) = positions
        .iter()
        .position(|p| !((norm(*p) - 1.0).abs() < 1e-6))
    {
        return Err(ConformalError::InvalidVertex {
            vertex: v,
            role: "sphere position",
            reason: "not a unit vector".into(),
        });
    }
    Ok(super::vertex_areas(mesh))
}

/// Area of every chordal triangle, #F.
pub(crate) fn chordal_areas(triangles: &[[u32; 3]], x: &[[f64; 3]]) -> Vec<f64> {
    triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| x[v as usize]);
            0.5 * norm(koebe_mesh::geometry::cross(sub3(b, a), sub3(c, a)))
        })
        .collect()
}
