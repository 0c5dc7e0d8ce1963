//! Formulas on one triangle or one pair of triangles given by edge lengths: corner angles in
//! Euclidean, hyperbolic and spherical geometry, the three kinds of edge flip, and the Delaunay
//! tests.
//!
//! Notation of a flip (the diamond of an interior edge `ij`): triangle `(k, i, j)` on one side
//! and `(i, l, j)` on the other, both counter-clockwise; the flip replaces `ij` by `kl`. A
//! [`Diamond`] holds the five lengths `l_ij, l_jk, l_ki, l_il, l_lj`.

use koebe_mesh::geometry::area_from_lengths;
use std::f64::consts::PI;

/// The background geometry of a metric given by edge lengths.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Geometry {
    /// Flat triangles: lengths are Euclidean distances.
    Euclidean,
    /// Triangles of curvature -1: lengths are hyperbolic distances.
    Hyperbolic,
    /// Triangles on the unit sphere: lengths are great-circle distances (radians), each `< pi`.
    Spherical,
}

/// How an edge flip computes the length of the new diagonal `kl` of a diamond.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FlipKind {
    /// The diamond is laid out flat and `l_kl` measured: the flat metric (the cone metric) is
    /// unchanged (Fisher, Springborn, Bobenko, Schroder 2007). Needs a strictly convex diamond.
    Euclidean,
    /// Ptolemy's relation `l_kl = (l_ki l_lj + l_il l_jk) / l_ij`: keeps the discrete conformal
    /// class (Penner coordinates), not the metric, unless the diamond is inscribed in a circle
    /// (Gillespie, Springborn, Crane 2021, section 2.4; Bobenko, Pinkall, Springborn 2015,
    /// section 5). Defined for any positive lengths.
    Ptolemy,
    /// The hyperbolic Ptolemy relation, the same with `sinh(l / 2)` in place of `l`:
    /// `sinh(l_kl/2) = (sinh(l_ki/2) sinh(l_lj/2) + sinh(l_il/2) sinh(l_jk/2)) / sinh(l_ij/2)`
    /// (Bobenko, Pinkall, Springborn 2015, section 6; the relation of four points on a
    /// hyperbolic circle). Keeps the hyperbolic discrete conformal class.
    HyperbolicPtolemy,
}

impl FlipKind {
    /// The geometry whose Delaunay test goes with this flip: Euclidean for [`FlipKind::Euclidean`]
    /// and [`FlipKind::Ptolemy`], hyperbolic for [`FlipKind::HyperbolicPtolemy`].
    pub fn geometry(self) -> Geometry {
        match self {
            FlipKind::Euclidean | FlipKind::Ptolemy => Geometry::Euclidean,
            FlipKind::HyperbolicPtolemy => Geometry::Hyperbolic,
        }
    }
}

/// The five lengths of the diamond of edge `ij` (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diamond {
    /// The diagonal `l_ij` being flipped.
    pub ij: f64,
    /// `l_jk`, in triangle `(k, i, j)`.
    pub jk: f64,
    /// `l_ki`, in triangle `(k, i, j)`.
    pub ki: f64,
    /// `l_il`, in triangle `(i, l, j)`.
    pub il: f64,
    /// `l_lj`, in triangle `(i, l, j)`.
    pub lj: f64,
}

/// Why a triangle has no angles: its lengths break the triangle inequality or are not
/// positive finite numbers (or, on the sphere, its perimeter reaches `2 pi`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidTriangle;

/// Corner angles of a triangle with edge lengths `l` (`l[c]` opposite corner `c`) in the given
/// geometry, `angles[c]` at corner `c`, radians.
///
/// Euclidean: `atan2(4 A, b^2 + c^2 - a^2)` with `A` from Kahan's Heron formula and the
/// numerator paired as `b^2 + (c - a)(c + a)`, accurate for needles (Kahan 2014). Hyperbolic
/// and spherical: the half-angle formulas `tan^2(alpha/2) = sinh(s-b) sinh(s-c) / (sinh s
/// sinh(s-a))` and `tan^2(alpha/2) = sin(s-b) sin(s-c) / (sin s sin(s-a))`, `s` the half
/// perimeter (Ratcliffe, Foundations of Hyperbolic Manifolds, section 3.5). A triangle that just
/// meets the triangle inequality (flat, zero area) has angles `0, 0, pi`.
///
/// Fails with [`InvalidTriangle`] if a length is not positive and finite, the triangle
/// inequality is violated, or a spherical perimeter exceeds `2 pi`.
pub fn corner_angles(l: [f64; 3], geometry: Geometry) -> Result<[f64; 3], InvalidTriangle> {
    if l.iter().any(|x| !x.is_finite() || *x <= 0.0) {
        return Err(InvalidTriangle);
    }
    let [a, b, c] = l;
    // Half perimeter minus each side, computed without forming s (less cancellation).
    let d = [0.5 * (b + c - a), 0.5 * (c + a - b), 0.5 * (a + b - c)];
    if d.iter().any(|x| *x < 0.0) {
        return Err(InvalidTriangle);
    }
    if d.contains(&0.0) {
        // Flat triangle: pi opposite the longest side.
        let longest = (0..3).fold(0, |m, i| if l[i] > l[m] { i } else { m });
        let mut out = [0.0; 3];
        out[longest] = PI;
        return Ok(out);
    }
    let s = 0.5 * (a + b + c);
    match geometry {
        Geometry::Euclidean => {
            let area4 = 4.0 * area_from_lengths(l);
            Ok([
                area4.atan2(cosine_numerator(a, b, c)),
                area4.atan2(cosine_numerator(b, c, a)),
                area4.atan2(cosine_numerator(c, a, b)),
            ])
        }
        Geometry::Hyperbolic => {
            let (sh, shd) = (s.sinh(), d.map(f64::sinh));
            Ok([
                2.0 * (shd[1] * shd[2]).sqrt().atan2((sh * shd[0]).sqrt()),
                2.0 * (shd[2] * shd[0]).sqrt().atan2((sh * shd[1]).sqrt()),
                2.0 * (shd[0] * shd[1]).sqrt().atan2((sh * shd[2]).sqrt()),
            ])
        }
        Geometry::Spherical => {
            if s >= PI {
                return Err(InvalidTriangle);
            }
            let (sn, snd) = (s.sin(), d.map(f64::sin));
            Ok([
                2.0 * (snd[1] * snd[2]).sqrt().atan2((sn * snd[0]).sqrt()),
                2.0 * (snd[2] * snd[0]).sqrt().atan2((sn * snd[1]).sqrt()),
                2.0 * (snd[0] * snd[1]).sqrt().atan2((sn * snd[2]).sqrt()),
            ])
        }
    }
}

/// Euclidean corner angles extended to lengths that violate the triangle inequality, as in
/// Springborn, Schroder and Pinkall 2008 (section 3.2): such a triangle gets angle `pi` opposite
/// its too-long side and `0` at the other corners, which keeps the conformal energy convex and
/// continuously differentiable. Lengths that are not positive and finite give `None`.
pub fn euclidean_angles_extended(l: [f64; 3]) -> Option<[f64; 3]> {
    match corner_angles(l, Geometry::Euclidean) {
        Ok(a) => Some(a),
        Err(_) if l.iter().all(|x| x.is_finite() && *x > 0.0) => {
            let longest = (0..3).fold(0, |m, i| if l[i] > l[m] { i } else { m });
            let mut out = [0.0; 3];
            out[longest] = PI;
            Some(out)
        }
        Err(_) => None,
    }
}

/// `b^2 + c^2 - a^2` with the subtraction done between the two closest lengths first (exact by
/// Sterbenz's lemma when they are within a factor of two).
pub(crate) fn cosine_numerator(a: f64, b: f64, c: f64) -> f64 {
    if (c - a).abs() <= (b - a).abs() {
        b * b + (c - a) * (c + a)
    } else {
        c * c + (b - a) * (b + a)
    }
}

/// Why an edge cannot be flipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlipFailure {
    /// One of the two triangles has no valid angles (needed by [`FlipKind::Euclidean`]).
    InvalidTriangle,
    /// The diamond is not strictly convex at `i` or `j`, so `kl` would leave it.
    NotConvex,
    /// A length is not positive and finite.
    NonFinite,
}

/// Length of the new diagonal `kl` after flipping the diamond `d` (see [`FlipKind`] for the
/// formulas). Euclidean: the diamond is laid out with `i = (0, 0)`, `j = (l_ij, 0)`, `k` above
/// and `l` below the axis (heights `2 A / l_ij` from Kahan's Heron formula), and `|k - l|`
/// returned.
///
/// Fails with [`FlipFailure::NonFinite`] for a non-positive or non-finite length or result,
/// and, for [`FlipKind::Euclidean`], with [`FlipFailure::InvalidTriangle`] or
/// [`FlipFailure::NotConvex`].
pub fn flipped_length(d: Diamond, kind: FlipKind) -> Result<f64, FlipFailure> {
    let all = [d.ij, d.jk, d.ki, d.il, d.lj];
    if all.iter().any(|x| !x.is_finite() || *x <= 0.0) {
        return Err(FlipFailure::NonFinite);
    }
    let out = match kind {
        FlipKind::Ptolemy => (d.ki * d.lj + d.il * d.jk) / d.ij,
        FlipKind::HyperbolicPtolemy => {
            let sh = |x: f64| (0.5 * x).sinh();
            2.0 * ((sh(d.ki) * sh(d.lj) + sh(d.il) * sh(d.jk)) / sh(d.ij)).asinh()
        }
        FlipKind::Euclidean => {
            let e = d.ij;
            corner_angles([d.ij, d.jk, d.ki], Geometry::Euclidean)
                .and(corner_angles([d.ij, d.lj, d.il], Geometry::Euclidean))
                .map_err(|_| FlipFailure::InvalidTriangle)?;
            let xk = (d.ki * d.ki - d.jk * d.jk + e * e) / (2.0 * e);
            let yk = 2.0 * area_from_lengths([d.ij, d.jk, d.ki]) / e;
            let xl = (d.il * d.il - d.lj * d.lj + e * e) / (2.0 * e);
            let yl = -2.0 * area_from_lengths([d.ij, d.lj, d.il]) / e;
            if yk <= 0.0 || yl >= 0.0 {
                return Err(FlipFailure::NotConvex);
            }
            // Where kl crosses the line through i and j: strictly between them.
            let x = xk + (xl - xk) * yk / (yk - yl);
            if !(x > 0.0 && x < e) {
                return Err(FlipFailure::NotConvex);
            }
            (xk - xl).hypot(yk - yl)
        }
    };
    if out.is_finite() && out > 0.0 {
        Ok(out)
    } else {
        Err(FlipFailure::NonFinite)
    }
}

/// How far the edge `ij` of the diamond `d` is from being Delaunay in the given geometry:
/// `<= 0` for a Delaunay edge, `> 0` for one that a Delaunay flip removes, `0` for an
/// inscribed (co-circular) diamond.
///
/// - Euclidean: `-(cos alpha_k + cos alpha_l)` with the cosines from the law of cosines,
///   `cos alpha_k = (l_jk^2 + l_ki^2 - l_ij^2) / (2 l_jk l_ki)`. Since
///   `cos a + cos b = 2 cos((a + b)/2) cos((a - b)/2)`, it is `<= 0` exactly when the opposite
///   angles sum to at most `pi` (cotangent weight `>= 0`); as a rational function of the
///   lengths it is defined even when a triangle breaks the triangle inequality, which is the
///   form the Ptolemy flip algorithm needs (Gillespie, Springborn, Crane 2021, section 3.1).
/// - Hyperbolic: the Euclidean formula on the chord lengths `c = sinh(l / 2)`. Four points of
///   the hyperboloid model lie on one hyperbolic circle exactly when they lie in one spacelike
///   plane of Minkowski space, where `2 sinh(l / 2)` is the chord length and the induced metric
///   is Euclidean; so the chord test vanishes exactly on inscribed diamonds, and its sign is the
///   sign of the angle test of Bobenko, Pinkall and Springborn 2015, section 6,
///   `(alpha_k - beta_k - gamma_k) + (alpha_l - beta_l - gamma_l)` (the angles opposite `ij`
///   minus the other two angles of each triangle), wherever that is defined ([`hyperbolic_angle_defect`]).
///   Like the Euclidean form it is rational in the Penner coordinates `sinh(l / 2)`, defined for
///   triangles that break the triangle inequality, and invariant under the conformal scaling
///   `sinh(l_ij / 2) -> e^{(u_i + u_j)/2} sinh(l_ij / 2)` up to a positive factor; flipping
///   with [`FlipKind::HyperbolicPtolemy`] (Ptolemy on the chords) to a triangulation where it is
///   `<= 0` everywhere is the Ptolemy flip algorithm of Gillespie, Springborn and Crane 2021 on
///   the chords, which terminates and leaves chords satisfying the triangle inequality, hence
///   hyperbolic triangles (`sinh a + sinh b <= sinh(a + b)` for `a, b >= 0`).
/// - Spherical: the hyperbolic angle formula with spherical angles (circumcircles on the sphere
///   decompose into isosceles triangles in the same way).
///
/// Fails with [`InvalidTriangle`] in the spherical case when a triangle has no angles, and in
/// every case for non-positive or non-finite lengths.
pub fn delaunay_defect(d: Diamond, geometry: Geometry) -> Result<f64, InvalidTriangle> {
    let all = [d.ij, d.jk, d.ki, d.il, d.lj];
    if all.iter().any(|x| !x.is_finite() || *x <= 0.0) {
        return Err(InvalidTriangle);
    }
    match geometry {
        Geometry::Euclidean => {
            let ck = cosine_numerator(d.ij, d.jk, d.ki) / (2.0 * d.jk * d.ki);
            let cl = cosine_numerator(d.ij, d.lj, d.il) / (2.0 * d.lj * d.il);
            Ok(-(ck + cl))
        }
        Geometry::Hyperbolic => {
            let c = |x: f64| (0.5 * x).sinh();
            delaunay_defect(
                Diamond {
                    ij: c(d.ij),
                    jk: c(d.jk),
                    ki: c(d.ki),
                    il: c(d.il),
                    lj: c(d.lj),
                },
                Geometry::Euclidean,
            )
        }
        Geometry::Spherical => angle_defect(d, geometry),
    }
}

/// The angle form of the hyperbolic Delaunay test (Bobenko, Pinkall, Springborn 2015, section
/// 6): `(alpha_k - beta_k - gamma_k) + (alpha_l - beta_l - gamma_l)`, the angles opposite `ij`
/// minus the other two angles of each triangle of the diamond `d`; `<= 0` when `ij` is
/// Delaunay, `0` on an inscribed diamond (the isosceles triangles over `ij` from the centre
/// cancel). Same sign as [`delaunay_defect`] with [`Geometry::Hyperbolic`].
///
/// Fails with [`InvalidTriangle`] when a triangle of the diamond breaks the triangle inequality
/// or a length is not positive and finite.
pub fn hyperbolic_angle_defect(d: Diamond) -> Result<f64, InvalidTriangle> {
    angle_defect(d, Geometry::Hyperbolic)
}

fn angle_defect(d: Diamond, geometry: Geometry) -> Result<f64, InvalidTriangle> {
    // Triangle (k, i, j): l[0] = l_ij opposite k.
    let a = corner_angles([d.ij, d.jk, d.ki], geometry)?;
    let b = corner_angles([d.ij, d.lj, d.il], geometry)?;
    Ok((a[0] - a[1] - a[2]) + (b[0] - b[1] - b[2]))
}

/// Area of a triangle with lengths `l` in the given geometry: Kahan's Heron formula for
/// Euclidean triangles, the angle defect `pi - sum` for hyperbolic ones and the excess
/// `sum - pi` for spherical ones. Fails like [`corner_angles`].
pub fn triangle_area(l: [f64; 3], geometry: Geometry) -> Result<f64, InvalidTriangle> {
    let a = corner_angles(l, geometry)?;
    Ok(match geometry {
        Geometry::Euclidean => area_from_lengths(l),
        Geometry::Hyperbolic => (PI - a.iter().sum::<f64>()).max(0.0),
        Geometry::Spherical => (a.iter().sum::<f64>() - PI).max(0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euclidean_right_triangle() {
        let a = corner_angles([5.0, 4.0, 3.0], Geometry::Euclidean).unwrap();
        assert!((a[0] - PI / 2.0).abs() < 1e-15);
        assert!((a[1] - (4.0f64 / 5.0).asin()).abs() < 1e-15);
        assert!(corner_angles([1.0, 1.0, 2.5], Geometry::Euclidean).is_err());
        assert_eq!(
            corner_angles([2.0, 1.0, 1.0], Geometry::Euclidean).unwrap(),
            [PI, 0.0, 0.0]
        );
    }

    #[test]
    fn hyperbolic_law_of_cosines() {
        let l = [1.3, 0.9, 1.7];
        let a = corner_angles(l, Geometry::Hyperbolic).unwrap();
        for c in 0..3 {
            let (x, y, z) = (l[c], l[(c + 1) % 3], l[(c + 2) % 3]);
            let cos = (y.cosh() * z.cosh() - x.cosh()) / (y.sinh() * z.sinh());
            assert!((a[c].cos() - cos).abs() < 1e-14);
        }
        assert!(a.iter().sum::<f64>() < PI);
    }

    #[test]
    fn spherical_octant() {
        let h = PI / 2.0;
        let a = corner_angles([h, h, h], Geometry::Spherical).unwrap();
        for x in a {
            assert!((x - h).abs() < 1e-14);
        }
        assert!((triangle_area([h, h, h], Geometry::Spherical).unwrap() - h).abs() < 1e-14);
    }

    #[test]
    fn flips_of_a_square() {
        let s = 2f64.sqrt();
        let d = Diamond {
            ij: s,
            jk: 1.0,
            ki: 1.0,
            il: 1.0,
            lj: 1.0,
        };
        for kind in [FlipKind::Euclidean, FlipKind::Ptolemy] {
            assert!((flipped_length(d, kind).unwrap() - s).abs() < 1e-15);
        }
        assert!(delaunay_defect(d, Geometry::Euclidean).unwrap().abs() < 1e-15);
    }

    /// The chord form of the hyperbolic Delaunay test has the sign of the angle form on
    /// diamonds of points in the Poincare disk, and is defined when a triangle is not.
    #[test]
    fn hyperbolic_chord_test_has_the_sign_of_the_angle_test() {
        let dist = |z: [f64; 2], w: [f64; 2]| {
            let num = (z[0] - w[0]).hypot(z[1] - w[1]);
            let den_re = 1.0 - (w[0] * z[0] + w[1] * z[1]);
            let den_im = -(w[0] * z[1] - w[1] * z[0]);
            2.0 * (num / den_re.hypot(den_im)).atanh()
        };
        let mut rng = koebe_testdata::XorShift(7);
        let mut rand = move || rng.next();
        let (mut compared, mut both_signs) = (0, [0, 0]);
        for _ in 0..4000 {
            let radius = 0.1 + 0.87 * rand();
            let mut t: Vec<f64> = (0..4).map(|_| 2.0 * PI * rand()).collect();
            t.sort_by(f64::total_cmp);
            let p: Vec<[f64; 2]> = t
                .iter()
                .map(|&a| {
                    let r = radius * rand();
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            let (k, i, l, j) = (p[0], p[1], p[2], p[3]);
            let ccw = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
                (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0
            };
            if !(ccw(k, i, j) && ccw(i, l, j)) {
                continue;
            }
            let d = Diamond {
                ij: dist(i, j),
                jk: dist(j, k),
                ki: dist(k, i),
                il: dist(i, l),
                lj: dist(l, j),
            };
            let chord = delaunay_defect(d, Geometry::Hyperbolic).unwrap();
            let angle = hyperbolic_angle_defect(d).unwrap();
            if angle.abs() > 1e-9 {
                compared += 1;
                assert_eq!(chord > 0.0, angle > 0.0, "{d:?}: {chord} vs {angle}");
                both_signs[usize::from(angle > 0.0)] += 1;
            }
        }
        assert!(compared > 1000 && both_signs[0] > 100 && both_signs[1] > 100);
        // A diamond whose first triangle breaks the triangle inequality: the long diagonal is
        // not Delaunay, and the angle form has no value.
        let d = Diamond {
            ij: 3.0,
            jk: 1.0,
            ki: 1.0,
            il: 2.0,
            lj: 2.0,
        };
        assert!(delaunay_defect(d, Geometry::Hyperbolic).unwrap() > 0.0);
        assert!(hyperbolic_angle_defect(d).is_err());
    }
}
