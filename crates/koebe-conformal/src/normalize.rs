//! Normalization of planar maps: the similarity (translation, rotation, uniform scale) or, for maps
//! onto the unit disk, the disk automorphism `z -> e^{i t} (z - a) / (1 - conj(a) z)` that puts a
//! chosen point at the origin and a chosen vertex at a chosen angle.
//!
//! Normalization never mirrors a map: orientation is the map's own business (every method in this
//! crate produces counter-clockwise maps, which [`signed_area`] confirms).

use crate::error::ConformalError;
use koebe_discrete::mobius::{complex, disk_automorphism, point, Complex64};
use serde::Serialize;

/// The point a normalization moves to the origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Anchor {
    /// The image of this vertex.
    Vertex(usize),
    /// The area centroid of the image (for the disk: the automorphism whose image has its area
    /// centroid at the origin, found by iteration).
    AreaCentroid,
}

/// A rotation that puts the image of `vertex` at polar angle `angle` (radians) about the origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Alignment {
    /// The vertex to align.
    pub vertex: usize,
    /// Its polar angle after normalization, radians.
    pub angle: f64,
}

/// The scale a planar similarity normalization gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Scale {
    /// Keep the map's scale.
    Keep,
    /// Scale to total image area 1.
    UnitArea,
    /// Scale so that the farthest vertex from the origin is at distance 1.
    UnitRadius,
}

/// A disk automorphism `z -> e^{i t} (z - a) / (1 - conj(a) z)`, `|a| < 1`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DiskAutomorphism {
    /// The point mapped to the origin, `a`, `|a| < 1`.
    pub a: [f64; 2],
    /// The rotation `t` applied after, radians.
    pub rotation: f64,
}

impl DiskAutomorphism {
    /// The identity map.
    pub const IDENTITY: Self = Self {
        a: [0.0, 0.0],
        rotation: 0.0,
    };

    /// The image of `z`.
    pub fn apply(&self, z: [f64; 2]) -> [f64; 2] {
        let q = disk_automorphism(complex(self.a), complex(z));
        point(Complex64::from_polar(1.0, self.rotation) * q)
    }
}

/// How a disk normalization ended.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DiskNormalization {
    /// Iterations of the centroid iteration (0 for a vertex anchor).
    pub iterations: usize,
    /// Distance of the image's area centroid from the origin after normalization (for a vertex
    /// anchor: the distance of that vertex's image, 0 up to round-off).
    pub residual: f64,
    /// Whether the centroid iteration reached its tolerance.
    pub converged: bool,
}

/// Total signed area of the planar image `uv` (#V by 2) of `triangles` (#F by 3): positive for a
/// counter-clockwise map. Triangle indices must be `< uv.len()`.
pub fn signed_area(uv: &[[f64; 2]], triangles: &[[u32; 3]]) -> f64 {
    triangles.iter().map(|t| triangle_signed_area(uv, t)).sum()
}

/// Area centroid of the planar image `uv` of `triangles` (each face weighted by its signed area).
/// Triangle indices must be `< uv.len()`.
pub fn area_centroid(uv: &[[f64; 2]], triangles: &[[u32; 3]]) -> [f64; 2] {
    let mut c = [0.0; 2];
    let mut total = 0.0;
    for t in triangles {
        let a = triangle_signed_area(uv, t);
        for &v in t {
            let p = uv[v as usize];
            c[0] += a * p[0] / 3.0;
            c[1] += a * p[1] / 3.0;
        }
        total += a;
    }
    [c[0] / total, c[1] / total]
}

/// Normalizes a planar map by a similarity: translates `anchor` to the origin, rotates so that
/// `align` holds (if given) and scales by `scale`. `uv` is #V by 2, `triangles` #F by 3 (used for
/// areas). Orientation is preserved.
///
/// Fails with [`ConformalError::InvalidVertex`] if a vertex index is out of range or the aligned
/// vertex sits on the anchor, and with [`ConformalError::CountMismatch`] if a triangle refers to a
/// vertex beyond `uv`.
pub fn normalize_similarity(
    uv: &[[f64; 2]],
    triangles: &[[u32; 3]],
    anchor: Anchor,
    align: Option<Alignment>,
    scale: Scale,
) -> Result<Vec<[f64; 2]>, ConformalError> {
    check_triangles(uv, triangles)?;
    let center = match anchor {
        Anchor::Vertex(v) => vertex(uv, v, "normalization anchor")?,
        Anchor::AreaCentroid => area_centroid(uv, triangles),
    };
    let mut out: Vec<[f64; 2]> = uv
        .iter()
        .map(|p| [p[0] - center[0], p[1] - center[1]])
        .collect();
    if let Some(al) = align {
        rotate_to(&mut out, al)?;
    }
    let factor = match scale {
        Scale::Keep => 1.0,
        Scale::UnitArea => 1.0 / signed_area(&out, triangles).abs().sqrt(),
        Scale::UnitRadius => 1.0 / out.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max),
    };
    if !factor.is_finite() {
        return Err(ConformalError::InvalidArgument(
            "the map has zero size and cannot be scaled".into(),
        ));
    }
    for p in &mut out {
        p[0] *= factor;
        p[1] *= factor;
    }
    Ok(out)
}

/// Normalizes a map into the closed unit disk by a disk automorphism: `anchor` goes to the origin
/// (for [`Anchor::AreaCentroid`], the automorphism is found by Newton's method on the area
/// centroid `c` of the current image as a function of the parameter `a` of
/// `z -> (z - a) / (1 - conj(a) z)`, its Jacobian by finite differences, composing one
/// automorphism per step until `|c| < tolerance` or `max_iterations`), then a rotation makes `align` hold (if given). `uv` is #V by 2 with
/// `|uv| <= 1`, `triangles` #F by 3.
///
/// Returns the normalized coordinates and how the iteration ended. Fails with
/// [`ConformalError::InvalidVertex`] if the anchor vertex is out of range or not inside the open
/// disk, or the aligned vertex is out of range or at the origin, and with
/// [`ConformalError::InvalidArgument`] if a point lies outside the closed unit disk.
pub fn normalize_disk(
    uv: &[[f64; 2]],
    triangles: &[[u32; 3]],
    anchor: Anchor,
    align: Option<Alignment>,
    tolerance: f64,
    max_iterations: usize,
) -> Result<(Vec<[f64; 2]>, DiskNormalization), ConformalError> {
    check_triangles(uv, triangles)?;
    // Round-off may put boundary points a few ulps outside; anything more is not a disk map.
    if let Some(v) = uv.iter().position(|p| {
        let r = p[0].hypot(p[1]);
        r.is_nan() || r > 1.0 + 1e-9
    }) {
        return Err(ConformalError::InvalidArgument(format!(
            "vertex {v} lies outside the unit disk"
        )));
    }
    let mut out = uv.to_vec();
    let mut info = DiskNormalization {
        iterations: 0,
        residual: 0.0,
        converged: true,
    };
    match anchor {
        Anchor::Vertex(v) => {
            let a = vertex(uv, v, "disk normalization anchor")?;
            if a[0].hypot(a[1]) >= 1.0 {
                return Err(ConformalError::InvalidVertex {
                    vertex: v,
                    role: "disk normalization anchor",
                    reason: "it is not inside the open unit disk".into(),
                });
            }
            apply_all(&mut out, DiskAutomorphism { a, rotation: 0.0 });
            info.residual = out[v][0].hypot(out[v][1]);
        }
        Anchor::AreaCentroid => {
            info.converged = false;
            for it in 0..=max_iterations {
                let c = area_centroid(&out, triangles);
                info.residual = c[0].hypot(c[1]);
                info.iterations = it;
                if info.residual < tolerance {
                    info.converged = true;
                    break;
                }
                if it == max_iterations || info.residual >= 1.0 || info.residual.is_nan() {
                    break;
                }
                let step = centroid_newton_step(&out, triangles, c);
                apply_all(
                    &mut out,
                    DiskAutomorphism {
                        a: step,
                        rotation: 0.0,
                    },
                );
            }
        }
    }
    if let Some(al) = align {
        rotate_to(&mut out, al)?;
    }
    Ok((out, info))
}

/// Newton step for the area-centroid normalization: the `a` of `z -> (z - a) / (1 - conj(a) z)`
/// that moves the centroid `c` of `uv` to the origin to first order, with the 2 by 2 Jacobian of
/// the centroid with respect to `a` by finite differences (falling back to `a = c` where the
/// Jacobian is singular).
fn centroid_newton_step(uv: &[[f64; 2]], triangles: &[[u32; 3]], c: [f64; 2]) -> [f64; 2] {
    let h = 1e-7;
    let mut jac = [[0.0; 2]; 2];
    for (col, a) in [[h, 0.0], [0.0, h]].into_iter().enumerate() {
        let m = DiskAutomorphism { a, rotation: 0.0 };
        let moved: Vec<[f64; 2]> = uv.iter().map(|&z| m.apply(z)).collect();
        let ca = area_centroid(&moved, triangles);
        jac[0][col] = (ca[0] - c[0]) / h;
        jac[1][col] = (ca[1] - c[1]) / h;
    }
    let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
    if det == 0.0 || !det.is_finite() {
        return c;
    }
    // Solve J a = -c.
    let a = [
        -(jac[1][1] * c[0] - jac[0][1] * c[1]) / det,
        -(jac[0][0] * c[1] - jac[1][0] * c[0]) / det,
    ];
    let r = a[0].hypot(a[1]);
    // Stay well inside the disk: a long step is shortened (the iteration then continues).
    if r < 0.5 {
        a
    } else {
        [0.5 * a[0] / r, 0.5 * a[1] / r]
    }
}

fn triangle_signed_area(uv: &[[f64; 2]], t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|v| uv[v as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
}

fn check_triangles(uv: &[[f64; 2]], triangles: &[[u32; 3]]) -> Result<(), ConformalError> {
    match triangles
        .iter()
        .flatten()
        .find(|&&v| v as usize >= uv.len())
    {
        Some(&v) => Err(ConformalError::CountMismatch {
            what: "coordinates (a triangle refers to a vertex beyond them)",
            expected: v as usize + 1,
            found: uv.len(),
        }),
        None => Ok(()),
    }
}

fn vertex(uv: &[[f64; 2]], v: usize, role: &'static str) -> Result<[f64; 2], ConformalError> {
    uv.get(v).copied().ok_or(ConformalError::InvalidVertex {
        vertex: v,
        role,
        reason: format!("the map has only {} vertices", uv.len()),
    })
}

fn rotate_to(uv: &mut [[f64; 2]], al: Alignment) -> Result<(), ConformalError> {
    let p = vertex(uv, al.vertex, "alignment vertex")?;
    if p[0].hypot(p[1]) == 0.0 {
        return Err(ConformalError::InvalidVertex {
            vertex: al.vertex,
            role: "alignment vertex",
            reason: "its image is at the origin, so it has no angle".into(),
        });
    }
    let t = al.angle - p[1].atan2(p[0]);
    let (s, c) = t.sin_cos();
    for q in uv.iter_mut() {
        *q = [c * q[0] - s * q[1], s * q[0] + c * q[1]];
    }
    Ok(())
}

fn apply_all(uv: &mut [[f64; 2]], m: DiskAutomorphism) {
    for p in uv.iter_mut() {
        *p = m.apply(*p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn automorphism_keeps_the_circle_and_moves_a_to_zero() {
        let m = DiskAutomorphism {
            a: [0.3, -0.4],
            rotation: 0.7,
        };
        let z = m.apply([0.3, -0.4]);
        assert!(z[0].hypot(z[1]) < 1e-15);
        for k in 0..16 {
            let t = k as f64;
            let w = m.apply([t.cos(), t.sin()]);
            assert!((w[0].hypot(w[1]) - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn similarity_centers_rotates_and_scales() {
        let uv = [[1.0, 1.0], [3.0, 1.0], [1.0, 3.0]];
        let tri = [[0, 1, 2]];
        let out = normalize_similarity(
            &uv,
            &tri,
            Anchor::Vertex(0),
            Some(Alignment {
                vertex: 1,
                angle: std::f64::consts::FRAC_PI_2,
            }),
            Scale::UnitRadius,
        )
        .unwrap();
        assert!(out[0][0].abs() < 1e-15 && out[0][1].abs() < 1e-15);
        assert!(out[1][0].abs() < 1e-15 && (out[1][1] - 1.0).abs() < 1e-15);
        assert!(signed_area(&out, &tri) > 0.0);
    }
}
