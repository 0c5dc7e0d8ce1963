//! Complex numbers and Mobius transformations of the plane and the unit disk, shared by every map
//! that works in the complex plane (the Koebe iteration, disk normalization, flat-torus moduli,
//! hyperbolic layouts and Fuchsian groups).
//!
//! Complex numbers are [`Complex64`] (`num_complex::Complex<f64>`, faer's `c64`); points of the
//! plane as `[x, y]` convert with [`complex`] and [`point`].
//!
//! - [`disk_automorphism`]: `z -> (z - a) / (1 - conj(a) z)`, the automorphism of the unit disk
//!   that sends `a` to 0 (Ahlfors, *Complex Analysis*, ch. 1 section 3.5).
//! - [`DiskMobius`]: the orientation-preserving isometries of the Poincare disk (curvature -1) as
//!   matrices of SU(1, 1), `[[a, b], [conj b, conj a]]` with `|a|^2 - |b|^2 = 1`, acting by
//!   `z -> (a z + b) / (conj(b) z + conj(a))`; `M` and `-M` act alike (PSU(1, 1); Beardon, *The
//!   Geometry of Discrete Groups*, section 7.1).
//! - [`Mobius`]: a general Mobius transformation `z -> (a z + b) / (c z + d)` of the Riemann
//!   sphere as an SL(2, C) matrix, for motions of flat and hyperbolic layouts alike.

pub use koebe_linalg::Complex64;
use serde::Serialize;
use twofloat::TwoFloat;

/// The complex number `x + i y` of the point `[x, y]`.
pub fn complex(p: [f64; 2]) -> Complex64 {
    Complex64::new(p[0], p[1])
}

/// The point `[re, im]` of the complex number `z`.
pub fn point(z: Complex64) -> [f64; 2] {
    [z.re, z.im]
}

/// The disk automorphism `z -> (z - a) / (1 - conj(a) z)` (`|a| < 1`): sends `a` to 0 and the
/// unit circle onto itself.
pub fn disk_automorphism(a: Complex64, z: Complex64) -> Complex64 {
    (z - a) / (Complex64::ONE - a.conj() * z)
}

/// The inverse of [`disk_automorphism`]: `w -> (w + a) / (1 + conj(a) w)`.
pub fn disk_automorphism_inverse(a: Complex64, w: Complex64) -> Complex64 {
    (w + a) / (Complex64::ONE + a.conj() * w)
}

/// The hyperbolic distance between two points of the Poincare disk (curvature -1):
/// `2 atanh(|z - w| / |1 - conj(w) z|)`.
pub fn poincare_distance(z: Complex64, w: Complex64) -> f64 {
    2.0 * ((z - w).norm() / (Complex64::ONE - w.conj() * z).norm()).atanh()
}

/// A Mobius transformation `z -> (a z + b) / (c z + d)` as the matrix `[[a, b], [c, d]]`,
/// scaled to determinant 1 by [`Mobius::normalized`] (SL(2, C), defined up to sign).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mobius {
    /// The entries `[a, b, c, d]`, row by row.
    pub m: [Complex64; 4],
}

impl Mobius {
    /// The identity.
    pub const IDENTITY: Self = Self {
        m: [
            Complex64::ONE,
            Complex64::ZERO,
            Complex64::ZERO,
            Complex64::ONE,
        ],
    };

    /// The similarity `z -> a z + b`.
    pub fn affine(a: Complex64, b: Complex64) -> Self {
        Self {
            m: [a, b, Complex64::ZERO, Complex64::ONE],
        }
    }

    /// The matrix product `self first` (apply `first`, then `self`).
    pub fn compose(&self, first: &Mobius) -> Mobius {
        let (x, y) = (self.m, first.m);
        Mobius {
            m: [
                x[0] * y[0] + x[1] * y[2],
                x[0] * y[1] + x[1] * y[3],
                x[2] * y[0] + x[3] * y[2],
                x[2] * y[1] + x[3] * y[3],
            ],
        }
    }

    /// The adjugate `[[d, -b], [-c, a]]`: the inverse transformation (the inverse matrix when the
    /// determinant is 1).
    pub fn inverse(&self) -> Mobius {
        let [a, b, c, d] = self.m;
        Mobius { m: [d, -b, -c, a] }
    }

    /// The determinant `a d - b c`.
    pub fn determinant(&self) -> Complex64 {
        let [a, b, c, d] = self.m;
        a * d - b * c
    }

    /// The same transformation scaled to determinant 1 (by the principal square root).
    pub fn normalized(&self) -> Mobius {
        let s = self.determinant().sqrt();
        Mobius {
            m: self.m.map(|z| z / s),
        }
    }

    /// The image of `z` (anywhere but the pole `-d / c`).
    pub fn apply(&self, z: Complex64) -> Complex64 {
        let [a, b, c, d] = self.m;
        (a * z + b) / (c * z + d)
    }
}

impl From<DiskMobius> for Mobius {
    fn from(g: DiskMobius) -> Self {
        let (a, b) = (complex(g.a), complex(g.b));
        Mobius {
            m: [a, b, b.conj(), a.conj()],
        }
    }
}

/// A Mobius isometry of the Poincare disk, the SU(1, 1) matrix `[[a, b], [conj b, conj a]]`
/// with `|a|^2 - |b|^2 = 1` (complex numbers as `[re, im]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DiskMobius {
    /// The diagonal entry `a`.
    pub a: [f64; 2],
    /// The off-diagonal entry `b`.
    pub b: [f64; 2],
}

impl DiskMobius {
    /// The identity.
    pub const IDENTITY: Self = Self {
        a: [1.0, 0.0],
        b: [0.0, 0.0],
    };

    fn from_complex(a: Complex64, b: Complex64) -> Self {
        Self {
            a: point(a),
            b: point(b),
        }
    }

    /// The hyperbolic translation along the diameter through `p` that moves `p` to the origin:
    /// `z -> (z - p) / (1 - conj(p) z)`. Needs `|p| < 1`.
    pub fn to_origin(p: [f64; 2]) -> Self {
        let p = complex(p);
        let s = 1.0 / (1.0 - p.norm_sqr()).sqrt();
        Self::from_complex(Complex64::new(s, 0.0), -p * s)
    }

    /// The rotation `z -> e^{i angle} z` (radians).
    pub fn rotation(angle: f64) -> Self {
        let (s, co) = (angle / 2.0).sin_cos();
        Self::from_complex(Complex64::new(co, s), Complex64::new(0.0, 0.0))
    }

    /// The isometry that moves `p` to the origin and `q` onto the positive real axis
    /// (`p != q`, both in the disk).
    pub fn frame(p: [f64; 2], q: [f64; 2]) -> Self {
        let t = Self::to_origin(p);
        let w = t.apply(q);
        Self::rotation(-w[1].atan2(w[0])).compose(&t)
    }

    /// The isometry that carries the segment `(p1, q1)` onto `(p2, q2)`: `p1` to `p2` and `q1`
    /// onto the geodesic ray from `p2` through `q2` (exactly onto `q2` when the two segments
    /// have the same hyperbolic length).
    pub fn segment_to_segment(p1: [f64; 2], q1: [f64; 2], p2: [f64; 2], q2: [f64; 2]) -> Self {
        Self::frame(p2, q2).inverse().compose(&Self::frame(p1, q1))
    }

    /// The image of `z` (in the disk, or anywhere but the pole `-conj(a) / conj(b)`).
    pub fn apply(&self, z: [f64; 2]) -> [f64; 2] {
        let (a, b, z) = (complex(self.a), complex(self.b), complex(z));
        point((a * z + b) / (b.conj() * z + a.conj()))
    }

    /// The composition `self o first` (apply `first`, then `self`): the matrix product.
    pub fn compose(&self, first: &DiskMobius) -> DiskMobius {
        let (a1, b1, a2, b2) = (
            complex(self.a),
            complex(self.b),
            complex(first.a),
            complex(first.b),
        );
        Self::from_complex(a1 * a2 + b1 * b2.conj(), a1 * b2 + b1 * a2.conj())
    }

    /// The inverse `[[conj a, -b], [-conj b, a]]`.
    pub fn inverse(&self) -> DiskMobius {
        Self::from_complex(complex(self.a).conj(), -complex(self.b))
    }

    /// `|a|^2 - |b|^2`, the determinant (1 in SU(1, 1)).
    pub fn determinant(&self) -> f64 {
        complex(self.a).norm_sqr() - complex(self.b).norm_sqr()
    }

    /// The trace `2 Re a` (real in SU(1, 1)); `|trace| > 2` for a hyperbolic element, whose
    /// translation length is `2 acosh(|trace| / 2)`.
    pub fn trace(&self) -> f64 {
        2.0 * self.a[0]
    }

    /// Translation length `2 acosh(|trace| / 2)` of a hyperbolic element (0 otherwise).
    pub fn translation_length(&self) -> f64 {
        let t = self.trace().abs() / 2.0;
        if t > 1.0 {
            2.0 * t.acosh()
        } else {
            0.0
        }
    }

    /// The matrix `[[a, b], [conj b, conj a]]`, entries `[re, im]`, row by row.
    pub fn matrix(&self) -> [[[f64; 2]; 2]; 2] {
        let (a, b) = (complex(self.a), complex(self.b));
        [[self.a, self.b], [point(b.conj()), point(a.conj())]]
    }

    /// `min(|M - I|, |M + I|)` in the Frobenius norm: the distance to the identity of PSU(1, 1).
    pub fn distance_to_identity(&self) -> f64 {
        let (a, b) = (complex(self.a), complex(self.b));
        let one = Complex64::new(1.0, 0.0);
        let bb = 2.0 * b.norm_sqr();
        let minus = (2.0 * (a - one).norm_sqr() + bb).sqrt();
        let plus = (2.0 * (a + one).norm_sqr() + bb).sqrt();
        minus.min(plus)
    }
}

/// The product `factors[0] o factors[1] o ...` (the first factor applied last, as
/// [`DiskMobius::compose`] chains) evaluated in double-double arithmetic (about 32 significant
/// digits, `twofloat`) and rounded to `f64` once at the end.
///
/// A product of isometries that move the origin far has entries of size `cosh(d / 2)`, and the
/// rounding of each `f64` step is amplified by the partial products around it: a relator of a
/// genus-12 surface group (48 factors with entries near 100) evaluated step by step in `f64`
/// misses `+-I` by 1e-1, although its factors are exact to 1e-15. Evaluated here, the result is
/// the correctly rounded product of the given factors to within a few units in the last place
/// of its entries, so what remains measures the factors, not the evaluation.
pub fn extended_product(factors: impl IntoIterator<Item = DiskMobius>) -> DiskMobius {
    factors
        .into_iter()
        .fold(ExtendedMobius::IDENTITY, |m, g| {
            m.compose(&ExtendedMobius::from(g))
        })
        .round()
}

/// A complex number in double-double arithmetic, `(re, im)`.
type ExtendedComplex = (TwoFloat, TwoFloat);

fn ext_mul(x: ExtendedComplex, y: ExtendedComplex) -> ExtendedComplex {
    (x.0 * y.0 - x.1 * y.1, x.0 * y.1 + x.1 * y.0)
}

fn ext_add(x: ExtendedComplex, y: ExtendedComplex) -> ExtendedComplex {
    (x.0 + y.0, x.1 + y.1)
}

fn ext_conj(x: ExtendedComplex) -> ExtendedComplex {
    (x.0, -x.1)
}

/// A [`DiskMobius`] with double-double entries (about 32 significant digits, `twofloat`): long
/// chains of isometries (the holonomy of a hyperbolic metric along a path of many faces, whose
/// entries grow like `cosh(d / 2)` with the distance `d` travelled) are composed without the
/// rounding of each `f64` step, and rounded to `f64` once with [`ExtendedMobius::round`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtendedMobius {
    a: ExtendedComplex,
    b: ExtendedComplex,
}

impl From<DiskMobius> for ExtendedMobius {
    fn from(g: DiskMobius) -> Self {
        let lift = |z: [f64; 2]| (TwoFloat::from(z[0]), TwoFloat::from(z[1]));
        Self {
            a: lift(g.a),
            b: lift(g.b),
        }
    }
}

impl ExtendedMobius {
    /// The identity.
    pub const IDENTITY: Self = Self {
        a: (TwoFloat::from_f64(1.0), TwoFloat::from_f64(0.0)),
        b: (TwoFloat::from_f64(0.0), TwoFloat::from_f64(0.0)),
    };

    /// The composition `self o first` (apply `first`, then `self`), as
    /// [`DiskMobius::compose`].
    pub fn compose(&self, first: &ExtendedMobius) -> ExtendedMobius {
        // [[a, b], [conj b, conj a]] times [[a2, b2], [conj b2, conj a2]].
        Self {
            a: ext_add(ext_mul(self.a, first.a), ext_mul(self.b, ext_conj(first.b))),
            b: ext_add(ext_mul(self.a, first.b), ext_mul(self.b, ext_conj(first.a))),
        }
    }

    /// The inverse `[[conj a, -b], [-conj b, a]]`.
    pub fn inverse(&self) -> ExtendedMobius {
        Self {
            a: ext_conj(self.a),
            b: (-self.b.0, -self.b.1),
        }
    }

    /// `|a|` rounded to `f64`: `cosh(d / 2)` for an isometry that moves the origin by `d`.
    pub fn size(&self) -> f64 {
        f64::from(self.a.0).hypot(f64::from(self.a.1))
    }

    /// `s M - I` for the sign `s` of `Re a` that makes it small (PSU(1, 1) identifies `M` and
    /// `-M`), as the real and imaginary parts of its entries `(a - 1, b)`, computed before
    /// rounding, so that the offsets of a product near `+-I` keep their own relative precision.
    pub fn offset_from_identity(&self) -> [f64; 4] {
        let s = if f64::from(self.a.0) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        [
            f64::from(self.a.0 * s - 1.0),
            f64::from(self.a.1 * s),
            f64::from(self.b.0 * s),
            f64::from(self.b.1 * s),
        ]
    }

    /// The entries rounded to `f64`.
    pub fn round(&self) -> DiskMobius {
        let round = |x: ExtendedComplex| [f64::from(x.0), f64::from(x.1)];
        DiskMobius {
            a: round(self.a),
            b: round(self.b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `T_1 ... T_n T_n^-1 ... T_1^-1` is the identity; with twelve translations of length 2.9
    /// in slowly turning directions the partial products reach entries above 1e5 and the f64
    /// fold misses the identity by far more than the double-double product does.
    #[test]
    fn extended_product_of_a_far_reaching_word_is_the_identity() {
        let steps: Vec<DiskMobius> = (0..12)
            .map(|k| {
                let t = 0.2 * k as f64;
                DiskMobius::to_origin([0.9 * t.cos(), 0.9 * t.sin()])
            })
            .collect();
        let word: Vec<DiskMobius> = steps
            .iter()
            .copied()
            .chain(steps.iter().rev().map(DiskMobius::inverse))
            .collect();
        let folded = word.iter().fold(DiskMobius::IDENTITY, |m, g| m.compose(g));
        let exact = extended_product(word.iter().copied());
        let peak = steps
            .iter()
            .fold(DiskMobius::IDENTITY, |m, g| m.compose(g))
            .a;
        assert!(peak[0].hypot(peak[1]) > 1e5, "{peak:?}");
        assert!(exact.distance_to_identity() < 1e-13, "{exact:?}");
        assert!(
            folded.distance_to_identity() > 100.0 * exact.distance_to_identity().max(1e-16),
            "{folded:?}"
        );
        // A single factor comes back unchanged.
        assert_eq!(extended_product([steps[3]]), steps[3]);
    }

    #[test]
    fn disk_automorphism_moves_a_to_zero_keeps_the_circle_and_inverts() {
        let a = Complex64::new(0.4, -0.3);
        assert!(disk_automorphism(a, a).norm() < 1e-16);
        for k in 0..12 {
            let z = Complex64::from_polar(1.0, 0.5 * k as f64);
            assert!((disk_automorphism(a, z).norm() - 1.0).abs() < 1e-15);
            let w = Complex64::new(0.1 * k as f64 - 0.5, 0.2);
            let back = disk_automorphism_inverse(a, disk_automorphism(a, w));
            assert!((back - w).norm() < 1e-15);
        }
    }

    #[test]
    fn mobius_matrices_compose_invert_and_agree_with_disk_isometries() {
        let g = DiskMobius::frame([0.2, 0.5], [-0.6, 0.1]);
        let h = DiskMobius::to_origin([-0.3, 0.35]);
        let (mg, mh) = (Mobius::from(g), Mobius::from(h));
        let z = Complex64::new(0.15, -0.45);
        assert!((mg.apply(z) - complex(g.apply(point(z)))).norm() < 1e-15);
        let gh = complex(g.compose(&h).apply(point(z)));
        assert!((mg.compose(&mh).apply(z) - gh).norm() < 1e-14);
        let m = Mobius {
            m: [2.0, 1.0, 0.5, 3.0].map(|x| Complex64::new(x, 0.3 * x)),
        }
        .normalized();
        assert!((m.determinant() - Complex64::ONE).norm() < 1e-15);
        let back = m.inverse().compose(&m);
        for (x, y) in back.m.iter().zip(Mobius::IDENTITY.m) {
            assert!((x - y).norm() < 1e-15);
        }
        assert!((m.inverse().apply(m.apply(z)) - z).norm() < 1e-14);
        let d = super::poincare_distance(z, Complex64::new(0.3, 0.2));
        let (gz, gw) = (mg.apply(z), mg.apply(Complex64::new(0.3, 0.2)));
        assert!((super::poincare_distance(gz, gw) - d).abs() < 1e-13);
    }
    use crate::intrinsic::poincare_distance;

    #[test]
    fn frame_sends_points_to_origin_and_real_axis() {
        let (p, q) = ([0.3, -0.2], [-0.5, 0.4]);
        let f = DiskMobius::frame(p, q);
        let (fp, fq) = (f.apply(p), f.apply(q));
        assert!(fp[0].abs() < 1e-15 && fp[1].abs() < 1e-15);
        assert!(fq[0] > 0.0 && fq[1].abs() < 1e-15);
        assert!((poincare_distance(p, q) - poincare_distance(fp, fq)).abs() < 1e-13);
        assert!((f.determinant() - 1.0).abs() < 1e-14);
        let back = f.inverse().compose(&f);
        assert!(back.distance_to_identity() < 1e-14);
    }
}
