//! Planar helpers of the Koebe iteration: least-squares circles and the automorphisms of the unit
//! disk that make a circle concentric (complex numbers and the automorphism itself are the shared
//! `koebe_discrete::mobius`).

pub(crate) use koebe_discrete::mobius::{complex, disk_automorphism, point, Complex64 as Complex};

/// A circle in the plane: centre and radius.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Circle {
    /// Centre `[x, y]`.
    pub center: [f64; 2],
    /// Radius, > 0.
    pub radius: f64,
}

/// The least-squares circle of `points`: the algebraic (Kasa) fit, which is exact for points on a
/// circle, refined by a few Gauss-Newton steps on the geometric residuals `|p - c| - r`. Returns
/// `None` for fewer than three points or collinear points.
pub(crate) fn fit_circle(points: &[Complex]) -> Option<Circle> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let mean = points
        .iter()
        .fold(Complex::ZERO, |s, &p| s + p)
        .scale(1.0 / n);
    let scale = points
        .iter()
        .map(|&p| (p - mean).norm())
        .fold(0.0f64, f64::max);
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    // Kasa: minimize sum (x^2 + y^2 + D x + E y + F)^2 in centred, scaled coordinates.
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for &p in points {
        let q = (p - mean).scale(1.0 / scale);
        let row = [q.re, q.im, 1.0];
        let rhs = -(q.re * q.re + q.im * q.im);
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += row[i] * row[j];
            }
            b[i] += row[i] * rhs;
        }
    }
    let [d, e, f] = solve3(a, b)?;
    let mut c = Complex::new(-d / 2.0, -e / 2.0);
    let r2 = c.re * c.re + c.im * c.im - f;
    if r2.is_nan() || r2 <= 0.0 {
        return None;
    }
    let mut r = r2.sqrt();
    let unit: Vec<Complex> = points
        .iter()
        .map(|&p| (p - mean).scale(1.0 / scale))
        .collect();
    for _ in 0..4 {
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for &q in &unit {
            let v = q - c;
            let l = v.norm();
            if l == 0.0 {
                continue;
            }
            // residual l - r, gradient (-(v / l), -1).
            let row = [-v.re / l, -v.im / l, -1.0];
            let res = l - r;
            for i in 0..3 {
                for j in 0..3 {
                    a[i][j] += row[i] * row[j];
                }
                b[i] -= row[i] * res;
            }
        }
        let Some([dx, dy, dr]) = solve3(a, b) else {
            break;
        };
        c += Complex::new(dx, dy);
        r += dr;
    }
    let center = mean + c.scale(scale);
    let radius = r * scale;
    (radius > 0.0 && center.is_finite()).then_some(Circle {
        center: point(center),
        radius,
    })
}

/// `max_i | |p_i - c| - r | / r`: how far `points` are from lying on `circle`, relative.
pub(crate) fn circle_deviation(points: &[Complex], circle: &Circle) -> f64 {
    let c = complex(circle.center);
    points
        .iter()
        .map(|&p| ((p - c).norm() - circle.radius).abs() / circle.radius)
        .fold(0.0f64, f64::max)
}

/// The relative deviation of `points` from their least-squares circle (infinite when no circle
/// fits).
pub(crate) fn circularity_error(points: &[Complex]) -> f64 {
    fit_circle(points).map_or(f64::INFINITY, |c| circle_deviation(points, &c))
}

/// The point `a` of the unit disk whose automorphism [`disk_automorphism`] maps `circle` (inside
/// the disk) onto a circle centred at 0: `a` and `1 / conj(a)` are symmetric with respect to both
/// the unit circle and `circle`, which for `a = t c / |c|` gives
/// `|c| t^2 - (1 + |c|^2 - r^2) t + |c| = 0`, the root in `[0, 1)`. `None` if the circle does not
/// lie inside the unit disk.
pub(crate) fn concentric_point(circle: &Circle) -> Option<Complex> {
    let c = complex(circle.center);
    let d = c.norm();
    let r = circle.radius;
    if (d + r).is_nan() || d + r >= 1.0 {
        return None;
    }
    if d < 1e-300 {
        return Some(Complex::ZERO);
    }
    let s = 1.0 + d * d - r * r;
    let disc = s * s - 4.0 * d * d;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let t = 2.0 * d / (s + disc.sqrt());
    Some(c.scale(t / d))
}

/// Whether `p` lies inside the closed polygon `polygon` (non-zero winding number).
pub(crate) fn inside_polygon(polygon: &[Complex], p: Complex) -> bool {
    let mut winding = 0i64;
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        let cross = (b.re - a.re) * (p.im - a.im) - (b.im - a.im) * (p.re - a.re);
        if a.im <= p.im {
            if b.im > p.im && cross > 0.0 {
                winding += 1;
            }
        } else if b.im <= p.im && cross < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// Twice the signed area of the polygon (positive when counter-clockwise).
pub(crate) fn signed_area2(polygon: &[Complex]) -> f64 {
    (0..polygon.len())
        .map(|i| {
            let a = polygon[i];
            let b = polygon[(i + 1) % polygon.len()];
            a.re * b.im - a.im * b.re
        })
        .sum()
}

/// Solves a 3 by 3 system by Gaussian elimination with partial pivoting; `None` if singular.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for col in 0..3 {
        let piv = (col..3).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[piv][col].is_nan() || a[piv][col].abs() <= 1e-14 * scale {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..3 {
            let f = a[r][col] / a[col][col];
            let pivot = a[col];
            for (x, p) in a[r].iter_mut().zip(pivot).skip(col) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_fit_is_exact_on_a_circle() {
        let c = Complex::new(0.3, -0.2);
        let pts: Vec<Complex> = (0..17)
            .map(|k| c + Complex::new(0.0, 0.4 * k as f64).exp().scale(0.15))
            .collect();
        let fit = fit_circle(&pts).unwrap();
        assert!((fit.center[0] - 0.3).abs() < 1e-14 && (fit.center[1] + 0.2).abs() < 1e-14);
        assert!((fit.radius - 0.15).abs() < 1e-14);
        assert!(circle_deviation(&pts, &fit) < 1e-13);
    }

    #[test]
    fn concentric_point_makes_the_circle_concentric() {
        let circle = Circle {
            center: [0.35, 0.2],
            radius: 0.25,
        };
        let a = concentric_point(&circle).unwrap();
        let c = complex(circle.center);
        let image: Vec<Complex> = (0..40)
            .map(|k| {
                let z = c + Complex::new(0.0, 0.157 * k as f64)
                    .exp()
                    .scale(circle.radius);
                disk_automorphism(a, z)
            })
            .collect();
        let fit = fit_circle(&image).unwrap();
        assert!(complex(fit.center).norm() < 1e-13, "{fit:?}");
        assert!(circle_deviation(&image, &fit) < 1e-13);
        assert!(inside_polygon(
            &(0..40)
                .map(|k| c + Complex::new(0.0, 0.157 * k as f64)
                    .exp()
                    .scale(circle.radius))
                .collect::<Vec<_>>(),
            a
        ));
    }
}
