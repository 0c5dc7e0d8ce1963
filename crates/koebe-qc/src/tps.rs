//! The thin-plate spline through landmarks in the plane (Bookstein, "Principal warps: thin-plate
//! splines and the decomposition of deformations", IEEE PAMI 11(6), 1989): the baseline every
//! registration is compared with. It interpolates the landmarks exactly and minimizes the
//! bending energy, but nothing keeps it from folding.
//!
//! `s(x) = c + B x + sum_i w_i U(|x - x_i|)`, `U(r) = r^2 log r`, with `sum_i w_i = 0` and
//! `sum_i w_i x_i^T = 0`: per coordinate, the `(n + 3) x (n + 3)` system
//! `[[K, P], [P^T, 0]] [w; c, B] = [y; 0]` with `K_ij = U(|x_i - x_j|)`, `P = [1 x_i]`. Its size is
//! the number of landmarks, not of the mesh; both coordinates are one complex solve.

use crate::error::QcError;
use koebe_linalg::{Complex64, Lu, TripletBuilder};
use rayon::prelude::*;

/// A planar thin-plate spline interpolating landmarks.
#[derive(Clone, Debug, PartialEq)]
pub struct ThinPlateSpline {
    centers: Vec<[f64; 2]>,
    /// Kernel weights per center (both coordinates as one complex number).
    weights: Vec<Complex64>,
    /// Affine part: constant, and the coefficients of x and of y.
    affine: [Complex64; 3],
}

impl ThinPlateSpline {
    /// The spline with `s(from[i]) = to[i]`. At least three landmarks, not all on one line.
    ///
    /// Fails with [`QcError::CountMismatch`] if the lengths differ or fewer than three are given,
    /// and with [`QcError::Linalg`] if the landmarks are collinear or repeated (singular system).
    pub fn new(from: &[[f64; 2]], to: &[[f64; 2]]) -> Result<Self, QcError> {
        if from.len() != to.len() {
            return Err(QcError::CountMismatch {
                what: "landmark images",
                expected: from.len(),
                found: to.len(),
            });
        }
        let n = from.len();
        if n < 3 {
            return Err(QcError::CountMismatch {
                what: "landmarks for a thin-plate spline (at least)",
                expected: 3,
                found: n,
            });
        }
        let mut t = TripletBuilder::with_capacity(n + 3, n + 3, n * n + 6 * n);
        for (i, &p) in from.iter().enumerate() {
            for (j, &q) in from.iter().enumerate() {
                if i != j {
                    t.push(i, j, kernel(p, q));
                }
            }
            for (k, v) in [1.0, p[0], p[1]].into_iter().enumerate() {
                t.push(i, n + k, v);
                t.push(n + k, i, v);
            }
        }
        let lu = Lu::new(&t.build()?)?;
        let mut rhs: Vec<Complex64> = to.iter().map(|q| Complex64::new(q[0], q[1])).collect();
        rhs.extend([Complex64::new(0.0, 0.0); 3]);
        let x = lu.solve_complex(&rhs);
        if x.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(QcError::Linalg(koebe_linalg::LinalgError::Singular));
        }
        Ok(Self {
            centers: from.to_vec(),
            weights: x[..n].to_vec(),
            affine: [x[n], x[n + 1], x[n + 2]],
        })
    }

    /// The spline's value at `p`.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let mut s = self.affine[0] + self.affine[1] * p[0] + self.affine[2] * p[1];
        for (c, w) in self.centers.iter().zip(&self.weights) {
            s += w * kernel(p, *c);
        }
        [s.re, s.im]
    }

    /// The spline's values at `points`, in parallel.
    pub fn apply_all(&self, points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        points.par_iter().map(|&p| self.apply(p)).collect()
    }
}

/// `U(|p - q|) = r^2 log r` (0 at `r = 0`).
fn kernel(p: [f64; 2], q: [f64; 2]) -> f64 {
    let r2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
    if r2 > 0.0 {
        0.5 * r2 * r2.ln()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_reproduces_affine_maps() {
        let from = [[0.0, 0.0], [1.0, 0.2], [0.3, 0.9], [-0.5, 0.4], [0.1, -0.7]];
        let affine = |p: [f64; 2]| [1.0 + 2.0 * p[0] - 0.5 * p[1], -1.0 + 0.3 * p[0] + p[1]];
        let to: Vec<[f64; 2]> = from.iter().map(|&p| affine(p)).collect();
        let s = ThinPlateSpline::new(&from, &to).unwrap();
        // An affine map has zero bending energy: the spline is that map everywhere.
        for p in [[0.4, 0.4], [-2.0, 3.0]] {
            let (a, b) = (s.apply(p), affine(p));
            assert!((a[0] - b[0]).abs() < 1e-10 && (a[1] - b[1]).abs() < 1e-10);
        }
        let mut bent = to.clone();
        bent[2] = [0.0, 0.0];
        let s = ThinPlateSpline::new(&from, &bent).unwrap();
        for (p, q) in from.iter().zip(&bent) {
            let a = s.apply(*p);
            assert!((a[0] - q[0]).abs() < 1e-12 && (a[1] - q[1]).abs() < 1e-12);
        }
        assert!(ThinPlateSpline::new(&from[..2], &to[..2]).is_err());
        assert!(ThinPlateSpline::new(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], &to[..3]).is_err());
    }
}
