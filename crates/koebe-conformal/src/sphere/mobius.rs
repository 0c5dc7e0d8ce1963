//! Mobius transformations of the unit sphere: area centering and landmark alignment.
//!
//! Two parametrizations:
//! - the hyperbolic boost `phi_a(x) = (1 - |a|^2)(x - a) / |x - a|^2 - a`, `|a| < 1`, which moves the
//!   point `a` of the Poincare ball to the origin and acts on the sphere as the Mobius
//!   transformation fixing the two points `+-a/|a|` (Baden, Crane, Kazhdan, "Mobius Registration",
//!   Computer Graphics Forum 37(5), 2018, section 4);
//! - a fractional linear map `zeta -> (a zeta + b) / (c zeta + d)` of the chart
//!   `zeta = (x - i y) / (1 - z)`, kept in homogeneous coordinates `(u : v)` so that no point of the
//!   sphere, the pole included, is special ([`SphereMobius`]).

// Fixed-size dense kernels read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use super::weighted_centroid;
use crate::error::ConformalError;
use koebe_linalg::Complex64;
use koebe_mesh::geometry::{dot, norm, sub};
use serde::{Deserialize, Serialize};

/// Centroid norm at which [`center_by_area`] stops (well below the 1e-9 it promises).
const CENTER_TOLERANCE: f64 = 1e-13;
/// Largest boost parameter of one Newton step (the boost is defined for `|a| < 1`).
const MAX_BOOST: f64 = 0.5;

/// How [`center_by_area`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CenteringReport {
    /// Newton steps taken.
    pub iterations: usize,
    /// Norm of the weighted centroid before.
    pub initial_norm: f64,
    /// Norm of the weighted centroid after.
    pub final_norm: f64,
}

/// Applies to `positions` (#V unit vectors, changed in place) the Mobius transformation of the sphere
/// that puts the weighted centroid `sum_i w_i x_i / sum_i w_i` at the origin (Baden, Crane, Kazhdan
/// 2018). `weights`: #V nonnegative weights, typically [`super::vertex_areas`] of the input mesh, so
/// the area of the surface is balanced on the sphere.
///
/// Damped Newton over the boost parameter `a`: near `a = 0`, `phi_a(x) = x - 2 (I - x x^T) a + O(a^2)`,
/// so the step is `a = (2 sum_i w_i (I - x_i x_i^T))^{-1} c` with `c` the current centroid, clipped to
/// `|a| <= 0.5`, and the boosts are applied one after the other. Converges quadratically; stops when
/// `|c| < 1e-13` (the result is then within 1e-9 of the origin by a wide margin).
///
/// Fails with [`ConformalError::CountMismatch`] if the lengths differ, with
/// [`ConformalError::InvalidArgument`] for negative or non-finite weights, weights that sum to zero,
/// points not on the unit sphere, or when the weights sit on a single point or a pair of antipodal
/// points (no centering Mobius transformation exists), and when 100 steps do not reach the tolerance.
pub fn center_by_area(
    positions: &mut [[f64; 3]],
    weights: &[f64],
) -> Result<CenteringReport, ConformalError> {
    if positions.len() != weights.len() {
        return Err(ConformalError::CountMismatch {
            what: "centering weights",
            expected: positions.len(),
            found: weights.len(),
        });
    }
    if let Some(v) = weights.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
        return Err(ConformalError::InvalidArgument(format!(
            "centering weight of vertex {v} is negative or not finite"
        )));
    }
    let total: f64 = weights.iter().sum();
    if !(total > 0.0) {
        return Err(ConformalError::InvalidArgument(
            "centering weights sum to zero".into(),
        ));
    }
    if let Some(v) = positions
        .iter()
        .position(|x| !((norm(*x) - 1.0).abs() < 1e-6))
    {
        return Err(ConformalError::InvalidArgument(format!(
            "vertex {v} is not on the unit sphere"
        )));
    }
    let initial_norm = norm(weighted_centroid(positions, weights));
    let mut c = weighted_centroid(positions, weights);
    let mut iterations = 0;
    while norm(c) >= CENTER_TOLERANCE {
        if iterations == 100 {
            return Err(ConformalError::InvalidArgument(format!(
                "area centering did not converge: centroid norm {:e} after 100 steps",
                norm(c)
            )));
        }
        // J = 2 sum_i w_i (I - x_i x_i^T) / total.
        let mut j = [[0.0; 3]; 3];
        for (x, &w) in positions.iter().zip(weights) {
            let w = 2.0 * w / total;
            for r in 0..3 {
                j[r][r] += w;
                for s in 0..3 {
                    j[r][s] -= w * x[r] * x[s];
                }
            }
        }
        let mut a = solve3(j, c).ok_or_else(|| {
            ConformalError::InvalidArgument(
                "area centering: the weights sit on one point or two antipodal points".into(),
            )
        })?;
        let len = norm(a);
        if len > MAX_BOOST {
            a = a.map(|v| v * MAX_BOOST / len);
        }
        for x in positions.iter_mut() {
            *x = boost(a, *x);
        }
        c = weighted_centroid(positions, weights);
        iterations += 1;
    }
    Ok(CenteringReport {
        iterations,
        initial_norm,
        final_norm: norm(c),
    })
}

/// The boost `phi_a(x) = (1 - |a|^2)(x - a) / |x - a|^2 - a` for `|a| < 1` and a unit vector `x`;
/// renormalized against round-off.
pub fn boost(a: [f64; 3], x: [f64; 3]) -> [f64; 3] {
    let d = sub(x, a);
    let s = (1.0 - dot(a, a)) / dot(d, d);
    let y = [s * d[0] - a[0], s * d[1] - a[1], s * d[2] - a[2]];
    super::normalized(y)
}

/// Solves the 3 x 3 system `m x = b` by Cramer's rule; `None` when `m` is (numerically) singular.
pub(crate) fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(d.abs() > 1e-14 * scale * scale * scale) {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = m;
        for r in 0..3 {
            mk[r][k] = b[r];
        }
        *xk = det(&mk) / d;
    }
    Some(x)
}

/// A Mobius transformation of the unit sphere, `zeta -> (a zeta + b) / (c zeta + d)` in the chart
/// `zeta = (x - i y) / (1 - z)` (orientation preserving; `ad - bc != 0`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SphereMobius {
    /// Coefficients `[a, b, c, d]` as `[re, im]` pairs.
    pub coefficients: [[f64; 2]; 4],
}

impl SphereMobius {
    /// The identity.
    pub fn identity() -> Self {
        Self::from_complex([
            Complex64::new(1.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(1.0, 0.0),
        ])
    }

    /// From complex coefficients `[a, b, c, d]`.
    pub fn from_complex(m: [Complex64; 4]) -> Self {
        Self {
            coefficients: m.map(|z| [z.re, z.im]),
        }
    }

    /// The complex coefficients `[a, b, c, d]`.
    pub fn complex(&self) -> [Complex64; 4] {
        self.coefficients.map(|[re, im]| Complex64::new(re, im))
    }

    /// `ad - bc`; the map is invertible when it is nonzero.
    pub fn determinant(&self) -> Complex64 {
        let [a, b, c, d] = self.complex();
        a * d - b * c
    }

    /// Image of the unit vector `x`.
    pub fn apply(&self, x: [f64; 3]) -> [f64; 3] {
        let [a, b, c, d] = self.complex();
        let (u, v) = chart(x);
        point(a * u + b * v, c * u + d * v)
    }

    /// `self` after `first`: `x -> self(first(x))`.
    pub fn compose(&self, first: &SphereMobius) -> SphereMobius {
        let [a, b, c, d] = self.complex();
        let [e, f, g, h] = first.complex();
        SphereMobius::from_complex([a * e + b * g, a * f + b * h, c * e + d * g, c * f + d * h])
    }
}

/// Homogeneous chart coordinates `(u : v)` of a unit vector, `zeta = u / v = (x - i y) / (1 - z)`,
/// scaled to `|u|^2 + |v|^2 = 1`. Uses `(1 + z : x + i y)` on the upper half, where `1 - z` is small.
fn chart(x: [f64; 3]) -> (Complex64, Complex64) {
    let (u, v) = if x[2] <= 0.0 {
        (Complex64::new(x[0], -x[1]), Complex64::new(1.0 - x[2], 0.0))
    } else {
        (Complex64::new(1.0 + x[2], 0.0), Complex64::new(x[0], x[1]))
    };
    let s = (u.norm_sqr() + v.norm_sqr()).sqrt();
    (u / s, v / s)
}

/// The unit vector with homogeneous chart coordinates `(u : v)`, not both zero:
/// `(2 Re(u conj v), -2 Im(u conj v), |u|^2 - |v|^2) / (|u|^2 + |v|^2)`.
fn point(u: Complex64, v: Complex64) -> [f64; 3] {
    let p = u * v.conj();
    let s = u.norm_sqr() + v.norm_sqr();
    [
        2.0 * p.re / s,
        -2.0 * p.im / s,
        (u.norm_sqr() - v.norm_sqr()) / s,
    ]
}

/// The Mobius transformation fitted by [`fit_mobius_to_landmarks`] and how well it fits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LandmarkFit {
    /// The fitted transformation.
    pub mobius: SphereMobius,
    /// Root mean square chordal distance `|M(s_k) - t_k|` over the landmarks.
    pub rms: f64,
    /// Levenberg-Marquardt steps taken after the linear fit.
    pub iterations: usize,
}

/// The Mobius transformation `M` of the sphere that best maps `sources[k]` onto `targets[k]` in the
/// least squares sense, `min sum_k |M(s_k) - t_k|^2` (chordal distances) over the 6-real-dimensional
/// Mobius group.
///
/// Linear start: in homogeneous chart coordinates, `M(s) = t` reads `(a u + b v) q - (c u + d v) p = 0`
/// for `s = (u : v)`, `t = (p : q)`; the unit vector `(a, b, c, d)` in `C^4` minimizing the sum of
/// squares of these residuals is the smallest eigenvector of a 4 x 4 Hermitian matrix (Jacobi
/// rotations on its 8 x 8 real form). Exact when the data are. Then Levenberg-Marquardt on the
/// chordal residuals over the 8 real coefficients (the complex scale is a 2-dimensional null
/// direction that the damping keeps still; the coefficients are renormalized after each step).
///
/// `sources`, `targets`: K >= 3 points each (normalized before use). Three points determine `M`
/// exactly; more are fitted. Fails with [`ConformalError::CountMismatch`] if the lengths differ,
/// [`ConformalError::InvalidArgument`] for fewer than 3 pairs, a zero or non-finite point, or when
/// the linear fit is degenerate (`ad - bc = 0`, e.g. repeated source points).
pub fn fit_mobius_to_landmarks(
    sources: &[[f64; 3]],
    targets: &[[f64; 3]],
) -> Result<LandmarkFit, ConformalError> {
    if sources.len() != targets.len() {
        return Err(ConformalError::CountMismatch {
            what: "landmark targets",
            expected: sources.len(),
            found: targets.len(),
        });
    }
    if sources.len() < 3 {
        return Err(ConformalError::InvalidArgument(format!(
            "landmark alignment needs at least 3 landmarks, {} given",
            sources.len()
        )));
    }
    let unit = |x: &[f64; 3], k: usize| {
        let n = norm(*x);
        if n.is_finite() && n > 0.0 {
            Ok(x.map(|c| c / n))
        } else {
            Err(ConformalError::InvalidArgument(format!(
                "landmark {k}: zero or non-finite point"
            )))
        }
    };
    let s: Vec<[f64; 3]> = sources
        .iter()
        .enumerate()
        .map(|(k, x)| unit(x, k))
        .collect::<Result<_, _>>()?;
    let t: Vec<[f64; 3]> = targets
        .iter()
        .enumerate()
        .map(|(k, x)| unit(x, k))
        .collect::<Result<_, _>>()?;

    // Linear fit: rows (u q, v q, -u p, -v p) . (a, b, c, d) = 0, as an 8 x 8 real normal matrix.
    let mut normal = [[0.0; 8]; 8];
    for (x, y) in s.iter().zip(&t) {
        let (u, v) = chart(*x);
        let (p, q) = chart(*y);
        let row = [u * q, v * q, -u * p, -v * p];
        // Real and imaginary parts of row . m with m = m_re + i m_im as an 8-vector.
        let re: [f64; 8] = [
            row[0].re, row[1].re, row[2].re, row[3].re, -row[0].im, -row[1].im, -row[2].im,
            -row[3].im,
        ];
        let im: [f64; 8] = [
            row[0].im, row[1].im, row[2].im, row[3].im, row[0].re, row[1].re, row[2].re, row[3].re,
        ];
        for r in 0..8 {
            for c in 0..8 {
                normal[r][c] += re[r] * re[c] + im[r] * im[c];
            }
        }
    }
    let m = smallest_eigenvector(normal);
    let mut coefficients = [0usize, 1, 2, 3].map(|k| Complex64::new(m[k], m[k + 4]));
    let det = coefficients[0] * coefficients[3] - coefficients[1] * coefficients[2];
    if !(det.norm() > 1e-12) {
        return Err(ConformalError::InvalidArgument(
            "landmark alignment: the landmarks do not determine a Mobius transformation".into(),
        ));
    }

    // Levenberg-Marquardt on the chordal residuals.
    let residuals = |m: &[Complex64; 4]| -> Vec<f64> {
        let mobius = SphereMobius::from_complex(*m);
        s.iter()
            .zip(&t)
            .flat_map(|(x, y)| {
                let z = mobius.apply(*x);
                [z[0] - y[0], z[1] - y[1], z[2] - y[2]]
            })
            .collect()
    };
    let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    let mut r = residuals(&coefficients);
    let mut f = cost(&r);
    let mut damping = 1e-3;
    let mut iterations = 0;
    for _ in 0..100 {
        if f < 1e-28 {
            break;
        }
        let params = flatten(&coefficients);
        let h = 1e-7;
        let mut jac = vec![[0.0; 8]; r.len()];
        for p in 0..8 {
            let mut plus = params;
            plus[p] += h;
            let mut minus = params;
            minus[p] -= h;
            let rp = residuals(&unflatten(&plus));
            let rm = residuals(&unflatten(&minus));
            for (row, (a, b)) in jac.iter_mut().zip(rp.iter().zip(&rm)) {
                row[p] = (a - b) / (2.0 * h);
            }
        }
        let mut jtj = [[0.0; 8]; 8];
        let mut jtr = [0.0; 8];
        for (row, res) in jac.iter().zip(&r) {
            for a in 0..8 {
                jtr[a] += row[a] * res;
                for b in 0..8 {
                    jtj[a][b] += row[a] * row[b];
                }
            }
        }
        let mut improved = false;
        for _ in 0..20 {
            let mut system = jtj;
            for (a, row) in system.iter_mut().enumerate() {
                row[a] += damping * (jtj[a][a] + 1e-12);
            }
            let Some(step) = solve8(system, jtr.map(|v| -v)) else {
                damping *= 10.0;
                continue;
            };
            let mut trial = params;
            for a in 0..8 {
                trial[a] += step[a];
            }
            let scale = trial.iter().map(|v| v * v).sum::<f64>().sqrt();
            let trial = unflatten(&trial.map(|v| v / scale));
            let rt = residuals(&trial);
            let ft = cost(&rt);
            if ft < f {
                coefficients = trial;
                r = rt;
                let relative = (f - ft) / f;
                f = ft;
                damping = (damping * 0.3).max(1e-12);
                improved = relative > 1e-14;
                break;
            }
            damping *= 10.0;
        }
        iterations += 1;
        if !improved {
            break;
        }
    }
    Ok(LandmarkFit {
        mobius: SphereMobius::from_complex(coefficients),
        rms: (f / s.len() as f64).sqrt(),
        iterations,
    })
}

fn flatten(m: &[Complex64; 4]) -> [f64; 8] {
    [
        m[0].re, m[1].re, m[2].re, m[3].re, m[0].im, m[1].im, m[2].im, m[3].im,
    ]
}

fn unflatten(p: &[f64; 8]) -> [Complex64; 4] {
    [0usize, 1, 2, 3].map(|k| Complex64::new(p[k], p[k + 4]))
}

/// Unit eigenvector of the smallest eigenvalue of a symmetric 8 x 8 matrix (cyclic Jacobi).
fn smallest_eigenvector(mut a: [[f64; 8]; 8]) -> [f64; 8] {
    let mut v = [[0.0; 8]; 8];
    for (k, row) in v.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..8)
            .flat_map(|p| (0..8).filter(move |&q| q != p).map(move |q| (p, q)))
            .map(|(p, q)| a[p][q] * a[p][q])
            .sum();
        let diag: f64 = (0..8).map(|p| a[p][p] * a[p][p]).sum();
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for p in 0..8 {
            for q in p + 1..8 {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..8 {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..8 {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let mut best = 0;
    for k in 1..8 {
        if a[k][k] < a[best][best] {
            best = k;
        }
    }
    let mut out = [0.0; 8];
    for (k, o) in out.iter_mut().enumerate() {
        *o = v[k][best];
    }
    out
}

/// Solves a symmetric positive definite 8 x 8 system by Cholesky; `None` if it is not.
fn solve8(a: [[f64; 8]; 8], b: [f64; 8]) -> Option<[f64; 8]> {
    let mut l = [[0.0; 8]; 8];
    for i in 0..8 {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if !(s > 0.0) {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut y = [0.0; 8];
    for i in 0..8 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; 8];
    for i in (0..8).rev() {
        let mut s = y[i];
        for k in i + 1..8 {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chart_round_trip_everywhere() {
        for x in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.6, 0.0, 0.8],
            [0.0, -0.6, -0.8],
        ] {
            let (u, v) = chart(x);
            let y = point(u, v);
            for k in 0..3 {
                assert!((x[k] - y[k]).abs() < 1e-15, "{x:?} -> {y:?}");
            }
            assert_eq!(SphereMobius::identity().apply(x), y);
        }
    }

    #[test]
    fn boost_moves_a_to_the_centre_direction() {
        // phi_a fixes +-a/|a| and preserves the sphere.
        let a = [0.0, 0.3, 0.4];
        let e = normalized_local(a);
        let y = boost(a, e);
        for k in 0..3 {
            assert!((y[k] - e[k]).abs() < 1e-14);
        }
        let y = boost(a, [1.0, 0.0, 0.0]);
        assert!((norm(y) - 1.0).abs() < 1e-15);
    }

    fn normalized_local(a: [f64; 3]) -> [f64; 3] {
        let n = norm(a);
        a.map(|v| v / n)
    }
}
