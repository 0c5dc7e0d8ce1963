//! Beltrami coefficients of piecewise linear maps and the rules they obey (DESIGN section 4,
//! "Quasiconformal maps").
//!
//! A map `f` of a planar triangulation that is affine on each face has constant Wirtinger
//! derivatives per face, `f_z = (f_x - i f_y) / 2` and `f_zbar = (f_x + i f_y) / 2` (computed by
//! [`koebe_conformal::distortion::affine_wirtinger`]), and the Beltrami coefficient
//! `mu = f_zbar / f_z`; `|mu| < 1` on a face exactly when it keeps its orientation. The rules
//! (Ahlfors, Lectures on quasiconformal mappings, chapter I):
//! - composition: `mu_{g o f} = (mu_f + theta mu_g(f)) / (1 + conj(mu_f) theta mu_g(f))` with
//!   `theta = conj(f_z) / f_z` ([`compose_beltrami`]);
//! - inversion: `mu_{f^-1}(f(z)) = -(f_z / conj(f_z)) mu_f(z)` ([`inverse_beltrami`]);
//! - dilatation: `K = (1 + |mu|) / (1 - |mu|)` ([`dilatation`]).
//!
//! For piecewise linear maps on one triangulation (`g` affine on the faces of `f`'s image) the
//! chain rule holds face by face, so the composition rule is exact up to round-off.

use crate::error::QcError;
use koebe_conformal::distortion::affine_wirtinger;
use koebe_linalg::Complex64;
use rayon::prelude::*;

/// The Wirtinger derivatives of a piecewise linear map on one face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wirtinger {
    /// `f_z = (f_x - i f_y) / 2`.
    pub fz: Complex64,
    /// `f_zbar = (f_x + i f_y) / 2`.
    pub fzbar: Complex64,
}

impl Wirtinger {
    /// The Beltrami coefficient `f_zbar / f_z` (infinite real part if `f_z = 0`: the face is
    /// mapped to a segment or a point).
    pub fn mu(&self) -> Complex64 {
        if self.fz.norm() > 0.0 {
            self.fzbar / self.fz
        } else {
            Complex64::new(f64::INFINITY, 0.0)
        }
    }
}

/// The Wirtinger derivatives of the piecewise linear map taking the planar triangulation
/// `source` (#V by 2 points, `triangles` #F by 3, counter-clockwise) to `target` (#V by 2, the
/// images of the vertices), one per face.
///
/// Fails with [`QcError::CountMismatch`] if `target` does not have one point per source point,
/// [`QcError::VertexOutOfRange`] for a triangle naming a missing vertex, and
/// [`QcError::DegenerateFace`] for a source face that is clockwise, of zero area or not finite.
pub fn wirtinger_derivatives(
    source: &[[f64; 2]],
    triangles: &[[u32; 3]],
    target: &[[f64; 2]],
) -> Result<Vec<Wirtinger>, QcError> {
    check_points(source, triangles)?;
    if target.len() != source.len() {
        return Err(QcError::CountMismatch {
            what: "target points",
            expected: source.len(),
            found: target.len(),
        });
    }
    let derivatives: Vec<Option<Wirtinger>> = triangles
        .par_iter()
        .map(|t| {
            let (fz, fzbar) = affine_wirtinger(edges(source, t), edges(target, t))?;
            Some(Wirtinger {
                fz: Complex64::new(fz[0], fz[1]),
                fzbar: Complex64::new(fzbar[0], fzbar[1]),
            })
        })
        .collect();
    derivatives
        .into_iter()
        .enumerate()
        .map(|(face, d)| d.ok_or(QcError::DegenerateFace { face, area: 0.0 }))
        .collect()
}

/// The Beltrami coefficient `mu = f_zbar / f_z` (#F values) of the piecewise linear map taking
/// the planar triangulation `source` to `target` (see [`wirtinger_derivatives`], which also gives
/// its failures). `|mu| > 1` on a face whose image is clockwise (a fold).
///
/// A map between two surfaces is measured through conformal parameterizations of both: with
/// `source` the source's parameterization and `target` the images of the source vertices in the
/// target's parameterization, `mu` is the map's Beltrami coefficient (conformal maps do not
/// change it up to the rotation their derivatives bring). For a surface mesh with its own 3D
/// geometry and a planar map of it, see [`koebe_conformal::distortion::beltrami_coefficients`].
pub fn beltrami_coefficient(
    source: &[[f64; 2]],
    triangles: &[[u32; 3]],
    target: &[[f64; 2]],
) -> Result<Vec<Complex64>, QcError> {
    Ok(wirtinger_derivatives(source, triangles, target)?
        .iter()
        .map(Wirtinger::mu)
        .collect())
}

/// The dilatation `K = (1 + |mu|) / (1 - |mu|)` of a Beltrami coefficient (1 for a conformal
/// face; infinite for `|mu| >= 1`).
pub fn dilatation(mu: Complex64) -> f64 {
    let k = mu.norm();
    if k < 1.0 {
        (1.0 + k) / (1.0 - k)
    } else {
        f64::INFINITY
    }
}

/// The Teichmuller distance `1/2 log((1 + k) / (1 - k)) = 1/2 log K` of a map of constant
/// `|mu| = k` from the identity (infinite for `k >= 1`).
pub fn teichmuller_distance(k: f64) -> f64 {
    if k < 1.0 {
        0.5 * ((1.0 + k) / (1.0 - k)).ln()
    } else {
        f64::INFINITY
    }
}

/// The Beltrami coefficient of `g o f` per face, from `f`'s derivatives `f` (#F) and `g`'s
/// coefficient `mu_g_at_f` (#F) on the image of each face:
/// `(mu_f + theta mu_g) / (1 + conj(mu_f) theta mu_g)`, `theta = conj(f_z) / f_z`.
///
/// Fails with [`QcError::CountMismatch`] if the lengths differ.
pub fn compose_beltrami(
    f: &[Wirtinger],
    mu_g_at_f: &[Complex64],
) -> Result<Vec<Complex64>, QcError> {
    if mu_g_at_f.len() != f.len() {
        return Err(QcError::CountMismatch {
            what: "Beltrami coefficients of the outer map",
            expected: f.len(),
            found: mu_g_at_f.len(),
        });
    }
    Ok(f.par_iter()
        .zip(mu_g_at_f)
        .map(|(d, &mu_g)| {
            let mu_f = d.mu();
            let theta = d.fz.conj() / d.fz;
            (mu_f + theta * mu_g) / (Complex64::new(1.0, 0.0) + mu_f.conj() * theta * mu_g)
        })
        .collect())
}

/// The Beltrami coefficient of `f^-1` on the image of each face of `f`:
/// `-(f_z / conj(f_z)) mu_f`, from `f`'s derivatives (#F).
pub fn inverse_beltrami(f: &[Wirtinger]) -> Vec<Complex64> {
    f.par_iter()
        .map(|d| -(d.fz / d.fz.conj()) * d.mu())
        .collect()
}

/// Checks that every triangle of `triangles` names a point of `points` and is counter-clockwise
/// with positive finite area there.
pub(crate) fn check_points(points: &[[f64; 2]], triangles: &[[u32; 3]]) -> Result<(), QcError> {
    for (face, t) in triangles.iter().enumerate() {
        if let Some(&v) = t.iter().find(|&&v| v as usize >= points.len()) {
            return Err(QcError::VertexOutOfRange {
                face,
                vertex: v as usize,
                vertex_count: points.len(),
            });
        }
        let area = signed_area(points, t);
        if !(area > 0.0 && area.is_finite()) {
            return Err(QcError::DegenerateFace { face, area });
        }
    }
    Ok(())
}

/// Signed area of the triangle `t` of `points` (positive if counter-clockwise).
pub(crate) fn signed_area(points: &[[f64; 2]], t: &[u32; 3]) -> f64 {
    let [e1, e2] = edges(points, t);
    0.5 * (e1[0] * e2[1] - e1[1] * e2[0])
}

/// Edge vectors `p1 - p0`, `p2 - p0` of the triangle `t` of `points`.
pub(crate) fn edges(points: &[[f64; 2]], t: &[u32; 3]) -> [[f64; 2]; 2] {
    let [a, b, c] = t.map(|v| points[v as usize]);
    [[b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]]
}

/// The images of `points` under `f` as a function of `x + i y` (test maps).
#[cfg(test)]
pub(crate) fn apply(points: &[[f64; 2]], f: impl Fn(Complex64) -> Complex64) -> Vec<[f64; 2]> {
    points
        .iter()
        .map(|p| {
            let w = f(Complex64::new(p[0], p[1]));
            [w.re, w.im]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_testdata::unit_square_grid;

    #[test]
    fn affine_map_has_constant_mu() {
        // z + a zbar + b: mu = a exactly, K = (1 + |a|) / (1 - |a|).
        let (points, triangles) = unit_square_grid(6);
        let a = Complex64::new(0.25, 0.4);
        let b = Complex64::new(-1.0, 2.0);
        let target = apply(&points, |z| z + a * z.conj() + b);
        let mu = beltrami_coefficient(&points, &triangles, &target).unwrap();
        for m in &mu {
            assert!((m - a).norm() < 1e-14);
        }
        let k = a.norm();
        assert!((dilatation(mu[0]) - (1.0 + k) / (1.0 - k)).abs() < 1e-12);
        assert_eq!(dilatation(Complex64::new(1.0, 0.0)), f64::INFINITY);
        // A clockwise image has |mu| > 1.
        let mirrored = apply(&points, |z| z.conj());
        let mu = beltrami_coefficient(&points, &triangles, &mirrored).unwrap();
        assert!(mu.iter().all(|m| m.norm() > 1.0));
    }

    #[test]
    fn composition_and_inversion_rules_hold_face_by_face() {
        // f and g nonlinear; g is applied at the vertices of f's image, so g is piecewise
        // linear on the image triangulation and the chain rule is exact per face.
        let (points, triangles) = unit_square_grid(12);
        let f = |z: Complex64| z + 0.2 * z * z.conj() + Complex64::new(0.0, 0.1) * z * z;
        let g = |w: Complex64| w + 0.3 * w.conj() * w.conj() - 0.1 * w * w;
        let image = apply(&points, f);
        let composite = apply(&image, g);
        let df = wirtinger_derivatives(&points, &triangles, &image).unwrap();
        let mu_g = beltrami_coefficient(&image, &triangles, &composite).unwrap();
        let mu_gf = beltrami_coefficient(&points, &triangles, &composite).unwrap();
        let formula = compose_beltrami(&df, &mu_g).unwrap();
        let worst = mu_gf
            .iter()
            .zip(&formula)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "composition rule off by {worst}");
        assert!(mu_gf.iter().any(|m| m.norm() > 0.1));
        // The inverse: the map from the image back to the grid.
        let mu_inv = beltrami_coefficient(&image, &triangles, &points).unwrap();
        let formula = inverse_beltrami(&df);
        for (a, b) in mu_inv.iter().zip(&formula) {
            assert!((a - b).norm() < 1e-12);
        }
        assert!(compose_beltrami(&df, &mu_g[1..]).is_err());
    }

    #[test]
    fn bad_triangulations_are_named() {
        let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(
            beltrami_coefficient(&points, &[[0, 2, 1]], &points).unwrap_err(),
            QcError::DegenerateFace {
                face: 0,
                area: -0.5
            }
        );
        assert!(matches!(
            beltrami_coefficient(&points, &[[0, 1, 3]], &points),
            Err(QcError::VertexOutOfRange { vertex: 3, .. })
        ));
        assert!(matches!(
            beltrami_coefficient(&points, &[[0, 1, 2]], &points[..2]),
            Err(QcError::CountMismatch { .. })
        ));
        assert!((teichmuller_distance(0.5) - 0.5 * 3f64.ln()).abs() < 1e-15);
    }
}
