//! The intensity term of registration: per-vertex features (sulcal depth, curvature, any
//! overlay) of the source matched to those of the target between Beltrami projections (DESIGN
//! section 4, "Registration").
//!
//! Each round is a demons step (Thirion, "Image matching as a diffusion process: an analogy with
//! Maxwell's demons", Medical Image Analysis 2(3), 1998; on the sphere as in Yeo et al.,
//! "Spherical Demons", IEEE TMI 29(3), 2010): every free vertex at `w` with source feature `S`
//! moves by `u = (S - T) grad T / (|grad T|^2 + (S - T)^2 / h^2)`, `T` the target feature at `w`
//! and lengths measured in the domain's metric (so `|u| <= h / 2`). The update is smoothed over
//! the source mesh, its Beltrami coefficient smoothed and chopped below 1, and the Linear Beltrami
//! Solver gives the map again with the landmarks and the boundary exact: a homeomorphism whenever
//! it has no fold. A round is kept only if it lowers the mean squared feature difference without
//! folding; otherwise `h` is halved.
//!
//! Features are standardized on each surface (mean 0, standard deviation 1) before matching, so
//! overlays in different units can be compared.

use crate::beltrami::beltrami_coefficient;
use crate::error::QcError;
use crate::lbs::BeltramiSolver;
use crate::teichmuller::{count_folds, Smoother};
use koebe_discrete::locate::PlanarLocator;
use koebe_linalg::Complex64;
use rayon::prelude::*;
use serde::Serialize;

/// A per-vertex feature of each surface, matched by the intensity term.
#[derive(Clone, Debug, PartialEq)]
pub struct FeaturePair {
    /// One value per source vertex.
    pub source: Vec<f64>,
    /// One value per target vertex.
    pub target: Vec<f64>,
}

/// Options of the intensity term.
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureOptions {
    /// Most demons rounds.
    pub max_rounds: usize,
    /// The first step bound `h`, in multiples of the mean edge length of the source's domain.
    pub step: f64,
    /// Rounds of vertex averaging of each update (the fluid regularization).
    pub update_smoothing: usize,
    /// Rounds of face-vertex-face averaging of `mu` before each projection.
    pub mu_smoothing: usize,
    /// Largest `|mu|` handed to the solver.
    pub max_modulus: f64,
    /// Stop when `h` falls below this fraction of its first value.
    pub min_step_fraction: f64,
}

impl Default for FeatureOptions {
    fn default() -> Self {
        Self {
            max_rounds: 60,
            step: 1.0,
            update_smoothing: 24,
            mu_smoothing: 1,
            max_modulus: 0.99,
            min_step_fraction: 1.0 / 64.0,
        }
    }
}

/// How the intensity term went.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FeatureReport {
    /// Root mean square standardized feature difference over the free vertices before the term.
    pub feature_error_before: f64,
    /// The same after it.
    pub feature_error_after: f64,
    /// Rounds tried.
    pub feature_rounds: usize,
    /// Rounds kept (lowered the difference without a fold).
    pub feature_rounds_kept: usize,
}

/// The target's feature in the chart: its standardized values and their gradients per vertex
/// (area-weighted mean of the face gradients), located through its planar coordinates.
pub(crate) struct FeatureField {
    triangles: Vec<[u32; 3]>,
    locator: PlanarLocator,
    values: Vec<f64>,
    gradients: Vec<[f64; 2]>,
}

impl FeatureField {
    /// The field of `values` on the triangulation `faces` of the planar points `plane` (faces not
    /// listed, such as those around a chart's pole, are left out).
    pub(crate) fn new(
        plane: &[[f64; 2]],
        faces: Vec<[u32; 3]>,
        values: &[f64],
    ) -> Result<Self, QcError> {
        let values = standardize(values);
        let mut gradients = vec![[0.0; 2]; plane.len()];
        let mut weight = vec![0.0; plane.len()];
        for t in &faces {
            let [a, b, c] = t.map(|v| plane[v as usize]);
            let (e1, e2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            let det = e1[0] * e2[1] - e1[1] * e2[0];
            if det.abs() < 1e-300 {
                continue;
            }
            let (d1, d2) = (
                values[t[1] as usize] - values[t[0] as usize],
                values[t[2] as usize] - values[t[0] as usize],
            );
            // Solve [e1; e2] g = [d1; d2].
            let g = [
                (d1 * e2[1] - d2 * e1[1]) / det,
                (e1[0] * d2 - e2[0] * d1) / det,
            ];
            let area = 0.5 * det.abs();
            for &v in t {
                gradients[v as usize][0] += area * g[0];
                gradients[v as usize][1] += area * g[1];
                weight[v as usize] += area;
            }
        }
        for (g, &w) in gradients.iter_mut().zip(&weight) {
            if w > 0.0 {
                *g = [g[0] / w, g[1] / w];
            }
        }
        let locator = PlanarLocator::new(plane, &faces)?;
        Ok(Self {
            triangles: faces,
            locator,
            values,
            gradients,
        })
    }

    /// The value and the gradient at `w` (barycentric interpolation in the nearest face).
    fn sample(&self, w: [f64; 2]) -> (f64, [f64; 2]) {
        let at = self.locator.locate_nearest(w);
        let t = self.triangles[at.face as usize];
        let b = at.barycentric;
        let mut value = 0.0;
        let mut g = [0.0; 2];
        for k in 0..3 {
            let v = t[k] as usize;
            value += b[k] * self.values[v];
            g[0] += b[k] * self.gradients[v][0];
            g[1] += b[k] * self.gradients[v][1];
        }
        (value, g)
    }
}

/// `values` shifted and scaled to mean 0 and standard deviation 1 (a constant overlay to 0).
pub(crate) fn standardize(values: &[f64]) -> Vec<f64> {
    let n = values.len().max(1) as f64;
    let mean = values.iter().sum::<f64>() / n;
    let std = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    let scale = if std > 0.0 { 1.0 / std } else { 0.0 };
    values.iter().map(|x| (x - mean) * scale).collect()
}

/// What [`match_features`] returns: the map, its Beltrami coefficient and the report.
pub(crate) type MatchedFeatures = (Vec<[f64; 2]>, Vec<Complex64>, FeatureReport);

/// The demons rounds on the map `uv` of the solver's triangulation (see the module
/// documentation). `source` holds the standardized source feature per solver vertex, `free`
/// says which vertices may move (not landmarks, not on the boundary), `metric(w)` is the length
/// of a unit plane vector at `w` in the domain (`2 / (1 + |w|^2)` in a stereographic chart).
/// Returns the new map, its `mu` and the report; the map returned has no more folds than `uv`.
pub(crate) fn match_features(
    solver: &mut BeltramiSolver,
    uv: Vec<[f64; 2]>,
    source: &[f64],
    free: &[bool],
    field: &FeatureField,
    metric: impl Fn([f64; 2]) -> f64 + Sync,
    options: &FeatureOptions,
) -> Result<MatchedFeatures, QcError> {
    let points = solver.points().to_vec();
    let triangles = solver.triangles().to_vec();
    let areas = solver.face_areas();
    let smoother = Smoother::new(points.len(), &triangles, &areas);
    let mean_edge = {
        let (sum, count) = triangles.iter().fold((0.0, 0usize), |(s, c), t| {
            let l: f64 = (0..3)
                .map(|k| {
                    let (p, q) = (points[t[k] as usize], points[t[(k + 1) % 3] as usize]);
                    let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
                    (p[0] - q[0]).hypot(p[1] - q[1]) * metric(mid)
                })
                .sum();
            (s + l, c + 3)
        });
        sum / count.max(1) as f64
    };
    let misfit = |uv: &[[f64; 2]]| -> f64 {
        let (sum, count) = uv
            .par_iter()
            .zip(source)
            .zip(free)
            .filter(|(_, f)| **f)
            .map(|((&w, &s), _)| ((s - field.sample(w).0).powi(2), 1usize))
            .reduce(|| (0.0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        (sum / count.max(1) as f64).sqrt()
    };
    let folds_at_start = count_folds(&uv, &triangles);
    let before = misfit(&uv);
    let (mut uv, mut error) = (uv, before);
    let mut mu = beltrami_coefficient(&points, &triangles, &uv)?;
    let first = options.step * mean_edge;
    let mut h = first;
    let (mut rounds, mut kept) = (0, 0);
    while rounds < options.max_rounds && h >= options.min_step_fraction * first {
        rounds += 1;
        let update: Vec<Complex64> = uv
            .par_iter()
            .zip(source)
            .zip(free)
            .map(|((&w, &s), &f)| {
                if !f {
                    return Complex64::new(0.0, 0.0);
                }
                let (t, g) = field.sample(w);
                let lambda = metric(w);
                // The gradient per unit length of the domain, the step in the domain, then back
                // to plane units.
                let gs = [g[0] / lambda, g[1] / lambda];
                let d = s - t;
                let denominator = gs[0] * gs[0] + gs[1] * gs[1] + d * d / (h * h);
                if denominator <= 0.0 {
                    return Complex64::new(0.0, 0.0);
                }
                let k = d / denominator / lambda;
                Complex64::new(k * gs[0], k * gs[1])
            })
            .collect();
        let mut update = update;
        for _ in 0..options.update_smoothing {
            let on_faces: Vec<Complex64> = triangles
                .par_iter()
                .map(|t| {
                    (update[t[0] as usize] + update[t[1] as usize] + update[t[2] as usize]) / 3.0
                })
                .collect();
            update = smoother.to_vertices(&on_faces);
            for (u, &f) in update.iter_mut().zip(free) {
                if !f {
                    *u = Complex64::new(0.0, 0.0);
                }
            }
        }
        let moved: Vec<[f64; 2]> = uv
            .iter()
            .zip(&update)
            .map(|(w, u)| [w[0] + u.re, w[1] + u.im])
            .collect();
        let mut nu = beltrami_coefficient(&points, &triangles, &moved)?;
        for m in &mut nu {
            if !(m.re.is_finite() && m.im.is_finite()) {
                *m = Complex64::new(options.max_modulus, 0.0);
            }
        }
        for _ in 0..options.mu_smoothing {
            nu = smoother.smooth(&nu);
        }
        for m in &mut nu {
            let r = m.norm();
            if r > options.max_modulus {
                *m *= options.max_modulus / r;
            }
        }
        let next = solver.solve(&nu)?;
        let folds = count_folds(&next, &triangles);
        let next_error = misfit(&next);
        if folds <= folds_at_start && next_error < error {
            mu = beltrami_coefficient(&points, &triangles, &next)?;
            (uv, error) = (next, next_error);
            kept += 1;
        } else {
            h *= 0.5;
        }
    }
    Ok((
        uv,
        mu,
        FeatureReport {
            feature_error_before: before,
            feature_error_after: error,
            feature_rounds: rounds,
            feature_rounds_kept: kept,
        },
    ))
}
