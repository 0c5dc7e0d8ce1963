//! Teichmuller (extremal quasiconformal) maps with landmarks by the QC iteration (Lui, Lam, Yau,
//! Gu, "Teichmuller mapping (T-map) and its applications to landmark matching registration",
//! SIAM J. Imaging Sciences 7(1), 2014, algorithm 1; DESIGN section 4).
//!
//! Start from the Linear Beltrami Solver with `mu = 0` under the constraints (boundary and
//! landmarks) and measure the map's `mu`; then repeat: smooth `mu` (face to vertex to face
//! averaging, area weighted), set `|mu|` to its area-weighted mean keeping `arg mu`, chop it
//! below 1, solve again and measure. A Teichmuller map has `|mu| = k` constant and is the
//! extremal map of its class; the iteration stops when `k` and the spread of `|mu|` settle and
//! no face is folded.
//!
//! An interior landmark is a pole of the Teichmuller map's quadratic differential and `arg mu`
//! turns once around it; around a zero of the differential it turns once the other way.
//! Averaging `mu` over the faces around either cancels it to round-off, and setting the modulus
//! back to `k` then hands those faces an arbitrary argument. The smoothing therefore finds the
//! vertices around which `arg mu` turns, each round, and leaves them out (a face next to one
//! averages its own value with its other corners); see [`Smoother`].

use crate::beltrami::{beltrami_coefficient, signed_area, teichmuller_distance};
use crate::error::QcError;
use crate::lbs::{BeltramiSolver, MapConstraints};
use koebe_linalg::Complex64;
use rayon::prelude::*;
use serde::Serialize;

/// Options of [`teichmuller_map`].
#[derive(Clone, Debug, PartialEq)]
pub struct TeichmullerOptions {
    /// Most QC iterations after the first solve.
    pub max_iterations: usize,
    /// Stop when `k` and the spread (standard deviation) of `|mu|` each change by less than this
    /// in one iteration (and no face is folded): the stopping rule of the QC iteration (Lui et
    /// al. 2014, algorithm 1), on global quantities, since a few faces at the landmarks (poles of
    /// the quadratic differential) keep the largest per-face change of `mu` from settling.
    pub tolerance: f64,
    /// Rounds of face-vertex-face averaging of `mu` per iteration.
    pub smoothing_rounds: usize,
    /// Largest `|mu|` handed to the solver (the chop keeps it below 1).
    pub max_modulus: f64,
    /// Whether each iteration sets `|mu|` to its mean (the Teichmuller map). Without it the
    /// iteration only smooths and chops `mu` and stops at the first map without folds after at
    /// least one round: the Beltrami projection of a starting map onto homeomorphisms.
    pub uniform_modulus: bool,
}

impl Default for TeichmullerOptions {
    fn default() -> Self {
        Self {
            max_iterations: 300,
            tolerance: 1e-5,
            smoothing_rounds: 1,
            max_modulus: 0.999,
            uniform_modulus: true,
        }
    }
}

/// What the QC iteration reports after each iteration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TeichmullerProgress {
    /// Iterations done (0 after the first solve).
    pub iteration: usize,
    /// Largest change of `mu` over the faces in this iteration.
    pub mu_change: f64,
    /// Area-weighted root mean square change of `mu` in this iteration.
    pub mu_change_mean: f64,
    /// Folded faces (signed area `<= 0`) of the current map.
    pub folds: usize,
    /// Area-weighted mean of `|mu|`.
    pub k: f64,
    /// Area-weighted standard deviation of `|mu|`.
    pub mu_std: f64,
}

/// How a Teichmuller map came out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TeichmullerReport {
    /// Area-weighted mean of `|mu|` of the result (for a Teichmuller map, its constant `|mu|`).
    pub k: f64,
    /// `1/2 log((1 + k) / (1 - k))`.
    pub teichmuller_distance: f64,
    /// Area-weighted mean of `|mu|` (equal to `k`).
    pub mu_mean: f64,
    /// Largest `|mu|`.
    pub mu_max: f64,
    /// Area-weighted standard deviation of `|mu|` (0 for an exact Teichmuller map).
    pub mu_std: f64,
    /// QC iterations made.
    pub iterations: usize,
    /// Folded faces after the first solve and after each iteration.
    pub folds_per_iteration: Vec<usize>,
    /// Folded faces of the result.
    pub folds: usize,
    /// Whether the result has no folded face (a piecewise linear homeomorphism onto its image).
    pub homeomorphism: bool,
    /// Whether `k` and the spread of `|mu|` settled (see [`TeichmullerOptions::tolerance`]) with
    /// no fold.
    pub converged: bool,
    /// Largest change of `mu` in the last iteration.
    pub mu_change: f64,
    /// Numeric factorizations (one symbolic analysis per distinct set of fixed values).
    pub factorizations: usize,
}

/// A Teichmuller map: plain data.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TeichmullerMap {
    /// Image of every vertex, #V by 2.
    pub uv: Vec<[f64; 2]>,
    /// Beltrami coefficient of the map per face, #F (as `[re, im]` in JSON).
    #[serde(serialize_with = "serialize_complex")]
    pub mu: Vec<Complex64>,
    /// How it came out.
    pub report: TeichmullerReport,
}

/// The Teichmuller map of the planar triangulation `points` (#V by 2) / `triangles` (#F by 3,
/// counter-clockwise) under `constraints` (boundary values, landmarks, sliding sides); see the
/// module documentation.
///
/// Fails as [`BeltramiSolver::new`] and [`BeltramiSolver::solve`].
pub fn teichmuller_map(
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
    constraints: &MapConstraints,
    options: &TeichmullerOptions,
) -> Result<TeichmullerMap, QcError> {
    let mut solver = BeltramiSolver::new(points, triangles, constraints)?;
    teichmuller_iterate(&mut solver, None, options, |_| true)
}

/// The QC iteration on a prepared solver (its constraints fixed), starting from `initial` (#F
/// Beltrami coefficients; `None` for 0), calling `progress` after every solve; `progress`
/// returning `false` stops the iteration with [`QcError::Cancelled`].
///
/// Fails as [`BeltramiSolver::solve`], and with [`QcError::InvalidArgument`] for options out of
/// range.
pub fn teichmuller_iterate(
    solver: &mut BeltramiSolver,
    initial: Option<&[Complex64]>,
    options: &TeichmullerOptions,
    mut progress: impl FnMut(&TeichmullerProgress) -> bool,
) -> Result<TeichmullerMap, QcError> {
    if !(options.max_modulus > 0.0 && options.max_modulus < 1.0) {
        return Err(QcError::InvalidArgument(format!(
            "max_modulus {} must lie in (0, 1)",
            options.max_modulus
        )));
    }
    let triangles = solver.triangles().to_vec();
    let points = solver.points().to_vec();
    let areas = solver.face_areas();
    let smoother = Smoother::new(points.len(), &triangles, &areas);
    let start = match initial {
        Some(mu) => mu.iter().map(|&m| chop(m, options.max_modulus)).collect(),
        None => vec![Complex64::new(0.0, 0.0); triangles.len()],
    };
    let mut uv = solver.solve(&start)?;
    let mut mu = beltrami_coefficient(&points, &triangles, &uv)?;
    let mut folds = count_folds(&uv, &triangles);
    let mut folds_per_iteration = vec![folds];
    let mut change = f64::INFINITY;
    let mut converged = false;
    let mut iterations = 0;
    let (mut k, mut spread, _) = modulus_statistics(&mu, &areas);
    if !progress(&TeichmullerProgress {
        iteration: 0,
        mu_change: change,
        mu_change_mean: change,
        folds,
        k,
        mu_std: spread,
    }) {
        return Err(QcError::Cancelled { iterations: 0 });
    }
    while iterations < options.max_iterations {
        let mut nu = mu.clone();
        for _ in 0..options.smoothing_rounds {
            nu = smoother.smooth(&nu);
        }
        if options.uniform_modulus {
            let mean = mean_modulus(&nu, &areas).min(options.max_modulus);
            nu.par_iter_mut().for_each(|m| {
                let r = m.norm();
                *m = if r > 0.0 {
                    *m * (mean / r)
                } else {
                    Complex64::new(0.0, 0.0)
                };
            });
        } else {
            nu.par_iter_mut()
                .for_each(|m| *m = chop(*m, options.max_modulus));
        }
        uv = solver.solve(&nu)?;
        let next = beltrami_coefficient_or_folded(&points, &triangles, &uv)?;
        let (max_change, mean_change) = changes(&next, &mu, &areas);
        change = max_change;
        mu = next;
        folds = count_folds(&uv, &triangles);
        folds_per_iteration.push(folds);
        iterations += 1;
        let (next_k, next_spread, _) = modulus_statistics(&mu, &areas);
        let settled = (next_k - k).abs() < options.tolerance
            && (next_spread - spread).abs() < options.tolerance;
        (k, spread) = (next_k, next_spread);
        if !progress(&TeichmullerProgress {
            iteration: iterations,
            mu_change: change,
            mu_change_mean: mean_change,
            folds,
            k,
            mu_std: spread,
        }) {
            return Err(QcError::Cancelled { iterations });
        }
        if folds == 0 && (settled || !options.uniform_modulus) {
            converged = true;
            break;
        }
    }
    let (mean, std, max) = modulus_statistics(&mu, &areas);
    Ok(TeichmullerMap {
        uv,
        report: TeichmullerReport {
            k: mean,
            teichmuller_distance: teichmuller_distance(mean),
            mu_mean: mean,
            mu_max: max,
            mu_std: std,
            iterations,
            folds_per_iteration,
            folds,
            homeomorphism: folds == 0,
            converged,
            mu_change: change,
            factorizations: solver.factorizations(),
        },
        mu,
    })
}

/// `m` scaled down to modulus `max` if it is larger (or not finite: then `max` on the real axis).
pub(crate) fn chop(m: Complex64, max: f64) -> Complex64 {
    let r = m.norm();
    if !r.is_finite() {
        Complex64::new(max, 0.0)
    } else if r > max {
        m * (max / r)
    } else {
        m
    }
}

/// `mu` of the map `uv` of `points`; a face mapped to a segment gets `|mu| = 1` rather than an
/// infinite value, so averaging stays finite.
pub(crate) fn beltrami_coefficient_or_folded(
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
) -> Result<Vec<Complex64>, QcError> {
    let mut mu = beltrami_coefficient(points, triangles, uv)?;
    for m in &mut mu {
        if !(m.re.is_finite() && m.im.is_finite()) {
            *m = Complex64::new(1.0, 0.0);
        }
    }
    Ok(mu)
}

/// The largest and the area-weighted root mean square change from `before` to `after`.
fn changes(after: &[Complex64], before: &[Complex64], areas: &[f64]) -> (f64, f64) {
    let total: f64 = areas.iter().sum();
    let (max, sum) = after
        .par_iter()
        .zip(before)
        .zip(areas)
        .map(|((a, b), w)| {
            let d = (a - b).norm();
            (d, w * d * d)
        })
        .reduce(|| (0.0, 0.0), |p, q| (p.0.max(q.0), p.1 + q.1));
    (max, (sum / total).sqrt())
}

/// Faces of the map `uv` with signed area `<= 0`.
pub fn count_folds(uv: &[[f64; 2]], triangles: &[[u32; 3]]) -> usize {
    triangles
        .par_iter()
        .filter(|t| signed_area(uv, t) <= 0.0)
        .count()
}

/// Area-weighted mean of `|mu|`.
fn mean_modulus(mu: &[Complex64], areas: &[f64]) -> f64 {
    modulus_statistics(mu, areas).0
}

/// What a registration reports first about its map: the folds and the size of the Beltrami
/// coefficient `mu` (area-weighted statistics of `|mu|`, `k` and the Teichmuller distance
/// `1/2 log((1 + k) / (1 - k))` of Lui et al. 2014, section 2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BeltramiMeasures {
    /// Folded faces of the map.
    pub folds: usize,
    /// Whether the map has no fold (a piecewise linear homeomorphism onto its image).
    pub homeomorphism: bool,
    /// Area-weighted mean `|mu|`.
    pub mu_mean: f64,
    /// Largest `|mu|`.
    pub mu_max: f64,
    /// Area-weighted standard deviation of `|mu|`.
    pub mu_std: f64,
    /// `k` of the map: its mean `|mu|` (for a Teichmuller map, its constant `|mu|`).
    pub k: f64,
    /// `1/2 log((1 + k) / (1 - k))`.
    pub teichmuller_distance: f64,
}

impl BeltramiMeasures {
    /// The measures of a map with `folds` folded faces and the Beltrami coefficient `mu` per
    /// face of area `areas` (`k` is the mean `|mu|`).
    pub fn new(folds: usize, mu: &[Complex64], areas: &[f64]) -> Self {
        let (mean, std, max) = modulus_statistics(mu, areas);
        Self {
            folds,
            homeomorphism: folds == 0,
            mu_mean: mean,
            mu_max: max,
            mu_std: std,
            k: mean,
            teichmuller_distance: teichmuller_distance(mean),
        }
    }
}

impl TeichmullerReport {
    /// The Teichmuller map's folds and `|mu|` statistics as a registration reports them.
    pub fn measures(&self) -> BeltramiMeasures {
        BeltramiMeasures {
            folds: self.folds,
            homeomorphism: self.homeomorphism,
            mu_mean: self.mu_mean,
            mu_max: self.mu_max,
            mu_std: self.mu_std,
            k: self.k,
            teichmuller_distance: self.teichmuller_distance,
        }
    }
}

/// Area-weighted mean, standard deviation and the maximum of `|mu|`.
pub fn modulus_statistics(mu: &[Complex64], areas: &[f64]) -> (f64, f64, f64) {
    let total: f64 = areas.iter().sum();
    let mean = mu.iter().zip(areas).map(|(m, a)| m.norm() * a).sum::<f64>() / total;
    let var = mu
        .iter()
        .zip(areas)
        .map(|(m, a)| (m.norm() - mean).powi(2) * a)
        .sum::<f64>()
        / total;
    let max = mu.iter().map(|m| m.norm()).fold(0.0, f64::max);
    (mean, var.sqrt(), max)
}

/// Face-to-vertex-to-face averaging of per-face values: each vertex takes the area-weighted mean
/// of its faces, each face the mean of its three vertices.
///
/// The singularities of `mu` take no part. A Teichmuller map has `mu = k conj(phi) / |phi|` for a
/// holomorphic quadratic differential `phi` (Lui et al. 2014, section 3), so `arg mu` turns once
/// around each simple pole of `phi` (an interior landmark) and once the other way around each
/// simple zero; averaging the faces around such a vertex cancels `mu` to round-off and leaves its
/// argument to chance. Every round therefore measures, at each interior vertex, the index of
/// `mu`: the turning of `arg mu` over the ring of faces, summed from the principal arguments of
/// the ratios of neighbouring faces, in turns. A vertex of nonzero index is singular for that
/// round: a face next to one averages its own value with its other corners, so the face keeps
/// the direction the solver gave it rather than a cancelled one. Poles and zeros are found alike,
/// wherever they have moved; boundary vertices (no closed ring) are never singular.
#[derive(Clone, Debug)]
pub(crate) struct Smoother {
    triangles: Vec<[u32; 3]>,
    areas: Vec<f64>,
    /// Per vertex: the total area of its faces.
    vertex_area: Vec<f64>,
    /// Per interior edge side: `(vertex, face before, face after)` with the two faces of an edge
    /// at `vertex` in counter-clockwise order around it.
    turns: Vec<(u32, u32, u32)>,
    /// Per vertex: whether its ring of faces is closed (an interior vertex).
    interior: Vec<bool>,
}

impl Smoother {
    pub(crate) fn new(vertex_count: usize, triangles: &[[u32; 3]], areas: &[f64]) -> Self {
        let mut vertex_area = vec![0.0; vertex_count];
        let mut left = std::collections::HashMap::with_capacity(3 * triangles.len());
        for (f, (t, &a)) in triangles.iter().zip(areas).enumerate() {
            for k in 0..3 {
                vertex_area[t[k] as usize] += a;
                left.insert((t[k], t[(k + 1) % 3]), f as u32);
            }
        }
        let mut interior = vec![true; vertex_count];
        let mut used = vec![false; vertex_count];
        let mut turns = Vec::with_capacity(2 * left.len());
        for (&(a, b), &f) in &left {
            used[a as usize] = true;
            used[b as usize] = true;
            match left.get(&(b, a)) {
                // Around `a`, the ring passes from the face right of a->b to the one on its left.
                Some(&g) => turns.push((a, g, f)),
                None => {
                    interior[a as usize] = false;
                    interior[b as usize] = false;
                }
            }
        }
        for (i, u) in interior.iter_mut().zip(&used) {
            *i &= *u;
        }
        turns.sort_unstable();
        Self {
            triangles: triangles.to_vec(),
            areas: areas.to_vec(),
            vertex_area,
            turns,
            interior,
        }
    }

    /// Per vertex: whether `values` (#F) turn around it (its index is not zero; see the type's
    /// documentation).
    pub(crate) fn singular(&self, values: &[Complex64]) -> Vec<bool> {
        let mut winding = vec![0.0; self.interior.len()];
        for &(v, before, after) in &self.turns {
            winding[v as usize] += (values[after as usize] * values[before as usize].conj()).arg();
        }
        winding
            .iter()
            .zip(&self.interior)
            .map(|(&w, &inside)| inside && w.abs() > std::f64::consts::PI)
            .collect()
    }

    /// One round of averaging of `values` (#F), the singular vertices of `values` left out.
    pub(crate) fn smooth(&self, values: &[Complex64]) -> Vec<Complex64> {
        let vertex = self.to_vertices(values);
        let singular = self.singular(values);
        self.triangles
            .par_iter()
            .zip(values)
            .map(|(t, &own)| {
                if !t.iter().any(|&v| singular[v as usize]) {
                    return (vertex[t[0] as usize] + vertex[t[1] as usize] + vertex[t[2] as usize])
                        / 3.0;
                }
                let (mut sum, mut count) = (own, 1.0);
                for &v in t {
                    if !singular[v as usize] {
                        sum += vertex[v as usize];
                        count += 1.0;
                    }
                }
                sum / count
            })
            .collect()
    }

    /// Area-weighted mean of the faces around each vertex (#V; 0 for a vertex without faces).
    pub(crate) fn to_vertices(&self, values: &[Complex64]) -> Vec<Complex64> {
        let mut vertex = vec![Complex64::new(0.0, 0.0); self.vertex_area.len()];
        for ((t, &a), &m) in self.triangles.iter().zip(&self.areas).zip(values) {
            for &v in t {
                vertex[v as usize] += m * a;
            }
        }
        for (z, &a) in vertex.iter_mut().zip(&self.vertex_area) {
            if a > 0.0 {
                *z /= a;
            }
        }
        vertex
    }
}

fn serialize_complex<S: serde::Serializer>(mu: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(mu.len()))?;
    for m in mu {
        seq.serialize_element(&[m.re, m.im])?;
    }
    seq.end()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lbs::disk_boundary;
    use koebe_testdata::{planar_disk_with_holes, unit_square_grid};

    #[test]
    fn beltrami_measures_weigh_mu_by_area() {
        // |mu| = 0.2 on a face of area 1 and 0.6 on one of area 3: mean 0.5, variance
        // (0.3^2 * 1 + 0.1^2 * 3) / 4 = 0.03.
        let mu = [Complex64::new(0.0, 0.2), Complex64::new(0.36, -0.48)];
        let m = BeltramiMeasures::new(0, &mu, &[1.0, 3.0]);
        assert!((m.mu_mean - 0.5).abs() < 1e-15 && (m.k - 0.5).abs() < 1e-15);
        assert!((m.mu_std - 0.03f64.sqrt()).abs() < 1e-15);
        assert!((m.mu_max - 0.6).abs() < 1e-15);
        assert!((m.teichmuller_distance - 0.5 * 3f64.ln()).abs() < 1e-15);
        assert!(m.homeomorphism);
        assert!(!BeltramiMeasures::new(2, &mu, &[1.0, 3.0]).homeomorphism);
    }

    /// The unit disk, boundary fixed, three landmarks moved: points, triangles, constraints and
    /// the landmarks.
    #[allow(clippy::type_complexity)]
    fn landmark_problem() -> (
        Vec<[f64; 2]>,
        Vec<[u32; 3]>,
        MapConstraints,
        Vec<(u32, [f64; 2])>,
    ) {
        let (points, triangles) = planar_disk_with_holes(0.06, &[]);
        let boundary = disk_boundary(&points, &triangles).unwrap();
        let images: Vec<[f64; 2]> = boundary.iter().map(|&v| points[v as usize]).collect();
        // Landmarks: vertices near three points, moved by about a tenth of the radius.
        let pick = |p: [f64; 2]| {
            (0..points.len())
                .min_by(|&a, &b| {
                    let d = |v: usize| (points[v][0] - p[0]).hypot(points[v][1] - p[1]);
                    d(a).total_cmp(&d(b))
                })
                .unwrap() as u32
        };
        let landmarks: Vec<(u32, [f64; 2])> = [
            ([0.3, 0.2], [0.1, -0.05]),
            ([-0.4, 0.1], [0.0, 0.1]),
            ([0.0, -0.5], [-0.08, 0.0]),
        ]
        .iter()
        .map(|&(p, d)| {
            let v = pick(p);
            let q = points[v as usize];
            (v, [q[0] + d[0], q[1] + d[1]])
        })
        .collect();
        let constraints = MapConstraints::dirichlet(&boundary, &images)
            .unwrap()
            .with_landmarks(&landmarks)
            .unwrap();
        (points, triangles, constraints, landmarks)
    }

    #[test]
    fn teichmuller_map_of_the_disk_with_landmarks() {
        let (points, triangles, constraints, landmarks) = landmark_problem();
        assert_eq!(count_folds(&points, &triangles), 0);
        let mut calls = 0;
        let mut solver = BeltramiSolver::new(&points, &triangles, &constraints).unwrap();
        let map = teichmuller_iterate(&mut solver, None, &TeichmullerOptions::default(), |_| {
            calls += 1;
            true
        })
        .unwrap();
        let r = &map.report;
        assert!(r.converged, "{r:?}");
        assert_eq!(r.folds, 0);
        assert!(r.homeomorphism);
        assert!(r.mu_std < 0.01, "std of |mu| {}", r.mu_std);
        assert!(r.k > 0.01, "k {}", r.k);
        assert_eq!(calls, r.iterations + 1);
        assert_eq!(r.folds_per_iteration.len(), r.iterations + 1);
        for &(v, p) in &landmarks {
            let q = map.uv[v as usize];
            assert!((q[0] - p[0]).hypot(q[1] - p[1]) < 1e-9);
        }
        // One symbolic analysis; a numeric factorization per solve.
        assert_eq!(r.factorizations, r.iterations + 1);
        assert!((r.teichmuller_distance - 0.5 * ((1.0 + r.k) / (1.0 - r.k)).ln()).abs() < 1e-15);
    }

    #[test]
    fn rectangle_to_rectangle_is_the_affine_stretch() {
        // [0, 1]^2 onto [0, 2] x [0, 1] with corners fixed and sides sliding: the extremal map is
        // the affine stretch, k = (2 - 1) / (2 + 1).
        let (points, triangles) = unit_square_grid(12);
        let boundary = disk_boundary(&points, &triangles).unwrap();
        let constraints =
            MapConstraints::rectangle(&boundary, [0, 12, 168, 156], 2.0, 1.0).unwrap();
        let map = teichmuller_map(
            &points,
            &triangles,
            &constraints,
            &TeichmullerOptions::default(),
        )
        .unwrap();
        assert!(map.report.converged);
        assert!(
            (map.report.k - 1.0 / 3.0).abs() < 1e-9,
            "k {}",
            map.report.k
        );
        assert!(map.report.mu_std < 1e-9);
        assert_eq!(map.report.folds, 0);
    }

    #[test]
    fn poles_and_zeros_of_mu_are_found_and_not_averaged_away() {
        // mu = ((c - z) / |c - z|)^(+-1) turns once around the grid's centre vertex c, either way.
        let n = 10;
        let (points, triangles) = unit_square_grid(n);
        let centre = n / 2 * (n + 1) + n / 2;
        let c = points[centre];
        let areas: Vec<f64> = triangles.iter().map(|t| signed_area(&points, t)).collect();
        let smoother = Smoother::new(points.len(), &triangles, &areas);
        let field = |zero: bool| -> Vec<Complex64> {
            triangles
                .iter()
                .map(|t| {
                    let g = |k: usize| t.iter().map(|&v| points[v as usize][k]).sum::<f64>() / 3.0;
                    let d = Complex64::new(g(0) - c[0], g(1) - c[1]);
                    let d = 0.3 * d / d.norm();
                    if zero {
                        d.conj()
                    } else {
                        d
                    }
                })
                .collect()
        };
        for zero in [false, true] {
            let mu = field(zero);
            let singular = smoother.singular(&mu);
            let found: Vec<usize> = (0..points.len()).filter(|&v| singular[v]).collect();
            assert_eq!(found, vec![centre], "zero {zero}");
            // The faces around the centre keep most of their modulus and their direction.
            let smoothed = smoother.smooth(&mu);
            for (f, t) in triangles.iter().enumerate() {
                if t.contains(&(centre as u32)) {
                    let (a, b) = (smoothed[f], mu[f]);
                    assert!(a.norm() > 0.75 * b.norm(), "face {f}: {a} from {b}");
                    assert!((a * b.conj()).arg().abs() < 0.3, "face {f}: {a} from {b}");
                }
            }
        }
        // A field that does not turn has no singular vertex.
        let flat = vec![Complex64::new(0.1, 0.2); triangles.len()];
        assert!(!smoother.singular(&flat).contains(&true));
    }

    #[test]
    fn cancelling_stops_the_iteration() {
        let (points, triangles, constraints, _) = landmark_problem();
        let mut solver = BeltramiSolver::new(&points, &triangles, &constraints).unwrap();
        let result = teichmuller_iterate(&mut solver, None, &TeichmullerOptions::default(), |p| {
            p.iteration < 2
        });
        assert_eq!(result.unwrap_err(), QcError::Cancelled { iterations: 2 });
    }
}
