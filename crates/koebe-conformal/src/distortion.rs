//! Distortion measures shared by every map (DESIGN section 5).
//!
//! A map is given as new positions of the mesh's vertices on the same connectivity: planar
//! coordinates ([`planar_distortion`]) or points in space ([`spatial_distortion`], e.g. a sphere map,
//! measured on the chordal triangles of the mapped vertices). Each face carries an affine map from
//! the original triangle to the mapped one; in a local orthonormal frame of each triangle its
//! Jacobian `J = [[a, b], [c, d]]` gives the Wirtinger derivatives
//! `f_z = ((a + d) + i (c - b)) / 2`, `f_zbar = ((a - d) + i (c + b)) / 2`, the singular values
//! `sigma_max = |f_z| + |f_zbar|`, `sigma_min = ||f_z| - |f_zbar||` and the Beltrami coefficient
//! `mu = f_zbar / f_z`. Every measure is computed face by face in parallel and summarized in face
//! order, so the result does not depend on the number of threads.

use crate::bijectivity::{
    planar_certificate, slit_certificate, sphere_certificate, Certificate, SlitLoop,
};
use crate::error::ConformalError;
use koebe_linalg::Complex64;
use koebe_mesh::geometry::{corner_angles_from_lengths, cross, dot, norm, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use serde::Serialize;

/// Area-weighted statistics of one measure over the faces (or corners) of a map.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Mean weighted by the area of the original faces (a corner weighs a third of its face).
    pub mean: f64,
    /// Area-weighted 95th percentile: the smallest value such that faces holding at least 95% of
    /// the original area have a value no larger.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

/// Per-face (and per-corner) values of every measure, #F entries each, for pictures and further
/// statistics.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaceDistortion {
    /// `sigma_max / sigma_min` of the affine map of each face (1 is conformal; infinite for a face
    /// mapped to a segment or a point).
    pub qc_distortion: Vec<f64>,
    /// `|mu| = |f_zbar| / |f_z|` of each face (0 is conformal, above 1 for a flipped face).
    pub beltrami_abs: Vec<f64>,
    /// `log(A'_f / A'_total) - log(A_f / A_total)`: the log of the face's share of the mapped area
    /// over its share of the original area (0 where area is preserved up to a global scale).
    pub log_area_ratio: Vec<f64>,
    /// `|theta'_c - theta_c|` in degrees at the three corners of each face.
    pub angle_error_deg: Vec<[f64; 3]>,
    /// Whether the face is flipped: signed area `<= 0` in the plane, or a mapped normal that points
    /// against the outward direction in space.
    pub flipped: Vec<bool>,
}

impl FaceDistortion {
    /// The plain mean of [`FaceDistortion::angle_error_deg`] over all corners, degrees (every
    /// corner weighs the same, unlike the area-weighted [`DistortionReport::angle_error_deg`]
    /// mean); 0 for a mesh without faces.
    pub fn corner_mean_angle_error_deg(&self) -> f64 {
        let corners = 3 * self.angle_error_deg.len();
        self.angle_error_deg.iter().flatten().sum::<f64>() / corners.max(1) as f64
    }
}

/// Summary of a map's distortion: the figures every map reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DistortionReport {
    /// Number of faces of the mesh.
    pub faces: usize,
    /// Faces of zero area in the original mesh, left out of the summaries (their distortion is
    /// undefined: their per-face values are NaN); they still count as flipped or degenerate by
    /// their image.
    pub zero_area_source_faces: usize,
    /// Number of flipped faces (see [`FaceDistortion::flipped`]).
    pub flipped_faces: usize,
    /// Quasiconformal distortion `sigma_max / sigma_min`.
    pub qc_distortion: Summary,
    /// Modulus of the Beltrami coefficient, `|mu|`.
    pub beltrami_abs: Summary,
    /// Corner angle error in degrees (over corners).
    pub angle_error_deg: Summary,
    /// Absolute log area ratio `|log(A'_f / A'_total) - log(A_f / A_total)|`.
    pub log_area_ratio: Summary,
    /// Number of faces whose image is degenerate (its orientation is not determined in double
    /// precision; see [`Certificate::degenerate_faces`]).
    pub degenerate_faces: usize,
    /// Number of pairs of boundary edges whose images cross, touch or overlap (planar maps).
    pub boundary_intersections: usize,
    /// Number of interior vertices whose image star does not wind once around them (planar maps).
    pub wound_vertices: usize,
    /// Certified bijective onto its image: no flipped or degenerate face and, for a planar map,
    /// every boundary loop's image simple and disjoint from the others and every interior star
    /// winding once; for a map onto a sphere, a closed surface covering the sphere once. `false`
    /// where no certificate applies (a map into space other than onto a sphere, a mesh that is not
    /// an orientable manifold). See [`crate::bijectivity`].
    pub bijective: bool,
}

/// Both the summary and the per-face values of a map's distortion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Distortion {
    /// The summary figures.
    pub report: DistortionReport,
    /// The per-face values.
    pub per_face: FaceDistortion,
}

/// Which way is "out" for a face of a map into space, to tell flipped faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outward {
    /// Away from a center point: the direction from `center` to the centroid of the mapped
    /// triangle. For sphere maps centered at the origin this is the face centroid direction,
    /// `Outward::FromCenter([0.0; 3])`.
    FromCenter([f64; 3]),
    /// The normal of the original face (for maps that stay close to the original surface).
    SourceNormal,
}

/// Distortion of a planar map of `mesh`: `uv` (#V by 2) are the images of the vertices; each
/// triangle is mapped affinely onto the triangle of its image vertices.
///
/// Fails with [`ConformalError::CountMismatch`] if `uv` does not have one entry per vertex, with
/// [`ConformalError::NonFiniteVertex`] naming a vertex with a NaN or infinite coordinate (in the mesh
/// or in `uv`). An original face of zero area has no distortion: it is left out of the summaries
/// and counted in [`DistortionReport::zero_area_source_faces`].
pub fn planar_distortion(mesh: &TriMesh, uv: &[[f64; 2]]) -> Result<Distortion, ConformalError> {
    check_counts(mesh, uv.len())?;
    check_finite(uv.iter().map(|p| p.iter().all(|x| x.is_finite())))?;
    let distortion = measure(mesh, |f| {
        let [i, j, k] = mesh.triangles()[f].map(|v| v as usize);
        let (a, b, c) = (uv[i], uv[j], uv[k]);
        let e1 = [b[0] - a[0], b[1] - a[1]];
        let e2 = [c[0] - a[0], c[1] - a[1]];
        let signed = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
        MappedFace {
            frame: [e1, e2],
            lengths: planar_lengths(a, b, c),
            area: signed.abs(),
            flipped: signed <= 0.0,
        }
    })?;
    Ok(certified(distortion, planar_certificate(mesh, uv)))
}

/// [`planar_distortion`] of a map onto a slit domain, certified by
/// [`crate::bijectivity::slit_certificate`] with the loops `slits` (for example
/// [`crate::slit::CircularSlitMap::slit_loops`]).
pub fn slit_distortion(
    mesh: &TriMesh,
    uv: &[[f64; 2]],
    slits: &[SlitLoop],
) -> Result<Distortion, ConformalError> {
    let distortion = planar_distortion(mesh, uv)?;
    Ok(certified(distortion, slit_certificate(mesh, uv, slits)))
}

/// `distortion` with the certificate's counts and verdict in its report.
fn certified(mut distortion: Distortion, certificate: Certificate) -> Distortion {
    let r = &mut distortion.report;
    r.degenerate_faces = certificate.degenerate_faces;
    r.boundary_intersections = certificate.boundary_intersections;
    r.wound_vertices = certificate.wound_vertices;
    r.bijective = certificate.bijective(r.flipped_faces);
    distortion
}

/// Distortion of a map of `mesh` into space: `mapped` (#V by 3) are the images of the vertices, and
/// each triangle is compared with the chordal (straight) triangle of its image vertices. A face is
/// flipped when the mapped triangle's normal (right-hand rule on the corner order) points against
/// `outward` (non-positive dot product); for a sphere map use `Outward::FromCenter` with the
/// sphere's center. The Beltrami coefficient of a flipped face is measured against the outward
/// orientation, so it has `|mu| > 1`, as in the plane. With `Outward::FromCenter` the report
/// certifies a closed surface mapped onto a sphere around the center (see
/// [`DistortionReport::bijective`]); with `Outward::SourceNormal` it never claims bijectivity.
///
/// Fails like [`planar_distortion`].
pub fn spatial_distortion(
    mesh: &TriMesh,
    mapped: &[[f64; 3]],
    outward: Outward,
) -> Result<Distortion, ConformalError> {
    check_counts(mesh, mapped.len())?;
    check_finite(mapped.iter().map(|p| p.iter().all(|x| x.is_finite())))?;
    let distortion = measure(mesh, |f| {
        let [i, j, k] = mesh.triangles()[f].map(|v| v as usize);
        let (a, b, c) = (mapped[i], mapped[j], mapped[k]);
        let n = cross(sub(b, a), sub(c, a));
        let out = match outward {
            Outward::FromCenter(o) => {
                let centroid = [
                    (a[0] + b[0] + c[0]) / 3.0,
                    (a[1] + b[1] + c[1]) / 3.0,
                    (a[2] + b[2] + c[2]) / 3.0,
                ];
                sub(centroid, o)
            }
            Outward::SourceNormal => {
                let [p, q, r] = mesh.triangle_positions(f);
                cross(sub(q, p), sub(r, p))
            }
        };
        let facing = dot(n, out);
        let flipped = facing <= 0.0;
        // Coordinates of the mapped triangle in an orthonormal frame of its plane whose
        // orientation is the outward one: a flipped face gets a negative determinant.
        let sign = if flipped { -1.0 } else { 1.0 };
        MappedFace {
            frame: in_plane_frame(sub(b, a), sub(c, a), n, sign),
            lengths: [norm(sub(c, b)), norm(sub(a, c)), norm(sub(b, a))],
            area: 0.5 * norm(n),
            flipped,
        }
    })?;
    Ok(match outward {
        Outward::FromCenter(center) => {
            certified(distortion, sphere_certificate(mesh, mapped, center))
        }
        Outward::SourceNormal => distortion,
    })
}

/// The complex Beltrami coefficient `mu = f_zbar / f_z` of the affine map of each face of `mesh`
/// onto its image in the planar map `uv` (#V by 2), #F values (DESIGN section 4, "Quasiconformal
/// maps"; Lui et al., the Linear Beltrami Solver). Its modulus is
/// [`FaceDistortion::beltrami_abs`]; `|mu| > 1` marks a flipped face, and a face mapped to a
/// segment (`f_z = 0`) gets an infinite real value.
///
/// `mu` depends on the frame of the source face (rotating it by `t` multiplies `mu` by
/// `e^{-2 i t}`); it is measured in the face's tangent frame: first axis the x axis projected onto
/// the face's plane (the y axis where the face is nearly normal to x, within 60 degrees), second
/// axis the unit normal (right-hand rule on the corner order) cross the first. For a mesh in the
/// xy plane with counter-clockwise faces this is the plane's own frame, so `mu` is the usual
/// planar Beltrami coefficient of `uv` as a function of `x + i y`.
///
/// Fails like [`planar_distortion`].
pub fn beltrami_coefficients(
    mesh: &TriMesh,
    uv: &[[f64; 2]],
) -> Result<Vec<Complex64>, ConformalError> {
    check_counts(mesh, uv.len())?;
    check_finite(uv.iter().map(|p| p.iter().all(|x| x.is_finite())))?;
    check_finite_positions(mesh)?;
    let mu: Vec<Option<Complex64>> = (0..mesh.face_count())
        .into_par_iter()
        .map(|f| {
            let [i, j, k] = mesh.triangles()[f].map(|v| v as usize);
            let (a, b, c) = (uv[i], uv[j], uv[k]);
            let target = [[b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]];
            let (fz, fzb) = affine_wirtinger(tangent_frame(mesh, f)?, target)?;
            let (fz, fzb) = (Complex64::new(fz[0], fz[1]), Complex64::new(fzb[0], fzb[1]));
            Some(if fz.norm() > 0.0 {
                fzb / fz
            } else {
                Complex64::new(f64::INFINITY, 0.0)
            })
        })
        .collect();
    mu.into_iter()
        .enumerate()
        .map(|(face, m)| m.ok_or(ConformalError::DegenerateFace { face }))
        .collect()
}

/// Edge vectors `x1 - x0`, `x2 - x0` of face `f` in its tangent frame (see
/// [`beltrami_coefficients`]); `None` for a face of zero area.
fn tangent_frame(mesh: &TriMesh, f: usize) -> Option<[[f64; 2]; 2]> {
    let [a, b, c] = mesh.triangle_positions(f);
    let (e1, e2) = (sub(b, a), sub(c, a));
    let n = cross(e1, e2);
    let ln = norm(n);
    if ln == 0.0 || !ln.is_finite() {
        return None;
    }
    let n = [n[0] / ln, n[1] / ln, n[2] / ln];
    // x projected onto the plane has length sqrt(1 - n_x^2) >= 1/2 unless |n_x| > cos 30 degrees.
    let axis = if n[0].abs() <= 0.75f64.sqrt() {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let t = sub(
        axis,
        [
            n[0] * dot(axis, n),
            n[1] * dot(axis, n),
            n[2] * dot(axis, n),
        ],
    );
    let lt = norm(t);
    let t = [t[0] / lt, t[1] / lt, t[2] / lt];
    let u = cross(n, t);
    Some([[dot(e1, t), dot(e1, u)], [dot(e2, t), dot(e2, u)]])
}

/// Area-weighted mean, 95th percentile and maximum of `values` with non-negative `weights`.
///
/// Values are sorted with `f64::total_cmp`, so an infinite value counts as the largest. An empty
/// input or zero total weight gives NaN for the mean and percentile.
pub fn weighted_summary(values: &[f64], weights: &[f64]) -> Summary {
    let total: f64 = weights.iter().sum();
    let mean = values.iter().zip(weights).map(|(v, w)| v * w).sum::<f64>() / total;
    // Pairs sorted in place (ties in any order: they share the value the percentile reads).
    let mut pairs: Vec<(f64, f64)> = values
        .iter()
        .copied()
        .zip(weights.iter().copied())
        .collect();
    pairs.par_sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    let max = pairs.last().map_or(f64::NAN, |p| p.0);
    let mut p95 = f64::NAN;
    let mut acc = 0.0;
    for &(v, w) in &pairs {
        acc += w;
        if acc >= 0.95 * total {
            p95 = v;
            break;
        }
    }
    if p95.is_nan() && total > 0.0 {
        p95 = max;
    }
    Summary { mean, p95, max }
}

/// The Wirtinger derivatives `(f_z, f_zbar)` (as `[re, im]` pairs) of the affine map taking the
/// triangle with edge vectors `source = [p1 - p0, p2 - p0]` onto the one with edge vectors
/// `target = [q1 - q0, q2 - q0]`, both in 2D coordinates. `None` if the source triangle is
/// degenerate.
pub fn affine_wirtinger(
    source: [[f64; 2]; 2],
    target: [[f64; 2]; 2],
) -> Option<([f64; 2], [f64; 2])> {
    let [p1, p2] = source;
    let det = p1[0] * p2[1] - p2[0] * p1[1];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    // J = Q P^{-1}, P = [p1 p2] as columns, Q = [q1 q2].
    let inv = [[p2[1] / det, -p2[0] / det], [-p1[1] / det, p1[0] / det]];
    let [q1, q2] = target;
    let a = q1[0] * inv[0][0] + q2[0] * inv[1][0];
    let b = q1[0] * inv[0][1] + q2[0] * inv[1][1];
    let c = q1[1] * inv[0][0] + q2[1] * inv[1][0];
    let d = q1[1] * inv[0][1] + q2[1] * inv[1][1];
    Some((
        [0.5 * (a + d), 0.5 * (c - b)],
        [0.5 * (a - d), 0.5 * (c + b)],
    ))
}

/// The image of one face: its edge vectors in a 2D frame (oriented, so that a flipped face has a
/// negative determinant), its edge lengths (opposite each corner), its unsigned area and whether
/// it is flipped.
struct MappedFace {
    frame: [[f64; 2]; 2],
    lengths: [f64; 3],
    area: f64,
    flipped: bool,
}

struct FaceValues {
    qc: f64,
    mu: f64,
    angle_error_deg: [f64; 3],
    source_area: f64,
    target_area: f64,
    flipped: bool,
}

fn check_counts(mesh: &TriMesh, found: usize) -> Result<(), ConformalError> {
    if found != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "mapped vertex positions",
            expected: mesh.vertex_count(),
            found,
        });
    }
    Ok(())
}

fn check_finite_positions(mesh: &TriMesh) -> Result<(), ConformalError> {
    check_finite(
        mesh.positions()
            .iter()
            .map(|p| p.iter().all(|x| x.is_finite())),
    )
}

fn check_finite(mut finite: impl Iterator<Item = bool>) -> Result<(), ConformalError> {
    match finite.position(|ok| !ok) {
        Some(vertex) => Err(ConformalError::NonFiniteVertex { vertex }),
        None => Ok(()),
    }
}

fn planar_lengths(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 3] {
    let d = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
    [d(b, c), d(c, a), d(a, b)]
}

/// Edge vectors `e1, e2` in the orthonormal frame `(t, (s n/|n|) x t)` of their plane, `t` along
/// `e1`; `s = -1` reverses the frame's orientation.
fn in_plane_frame(e1: [f64; 3], e2: [f64; 3], n: [f64; 3], s: f64) -> [[f64; 2]; 2] {
    let l1 = norm(e1);
    let ln = norm(n);
    if l1 == 0.0 || ln == 0.0 {
        // A degenerate image: the frame is any, the determinant is zero.
        let t = if l1 > 0.0 { dot(e2, e1) / l1 } else { norm(e2) };
        return [[l1, 0.0], [t, 0.0]];
    }
    let t = [e1[0] / l1, e1[1] / l1, e1[2] / l1];
    let nn = [s * n[0] / ln, s * n[1] / ln, s * n[2] / ln];
    let u = cross(nn, t);
    [[l1, 0.0], [dot(e2, t), dot(e2, u)]]
}

/// Original face `f` in a 2D frame: edge vectors `x1 - x0`, `x2 - x0` with `x1 - x0` along the
/// first axis and positive orientation.
fn source_frame(mesh: &TriMesh, f: usize) -> ([[f64; 2]; 2], [f64; 3], f64) {
    let [a, b, c] = mesh.triangle_positions(f);
    let (e1, e2) = (sub(b, a), sub(c, a));
    let n = cross(e1, e2);
    (
        in_plane_frame(e1, e2, n, 1.0),
        [norm(sub(c, b)), norm(sub(a, c)), norm(e1)],
        0.5 * norm(n),
    )
}

fn measure<F>(mesh: &TriMesh, image: F) -> Result<Distortion, ConformalError>
where
    F: Fn(usize) -> MappedFace + Sync,
{
    check_finite_positions(mesh)?;
    let faces: Vec<FaceValues> = (0..mesh.face_count())
        .into_par_iter()
        .map(|f| {
            let (source, source_lengths, source_area) = source_frame(mesh, f);
            let target = image(f);
            let Some((fz, fzb)) =
                affine_wirtinger(source, target.frame).filter(|_| source_area > 0.0)
            else {
                return FaceValues {
                    qc: f64::NAN,
                    mu: f64::NAN,
                    angle_error_deg: [f64::NAN; 3],
                    source_area: 0.0,
                    target_area: target.area,
                    flipped: target.flipped,
                };
            };
            let (afz, afzb) = (fz[0].hypot(fz[1]), fzb[0].hypot(fzb[1]));
            let smin = (afz - afzb).abs();
            let qc = if smin > 0.0 {
                (afz + afzb) / smin
            } else {
                f64::INFINITY
            };
            let mu = if afz > 0.0 { afzb / afz } else { f64::INFINITY };
            let before = corner_angles_from_lengths(source_lengths);
            let after = corner_angles_from_lengths(target.lengths);
            let angle_error_deg = [0, 1, 2].map(|c| (after[c] - before[c]).abs().to_degrees());
            FaceValues {
                qc,
                mu,
                angle_error_deg,
                source_area,
                target_area: target.area,
                flipped: target.flipped,
            }
        })
        .collect();
    let source_total: f64 = faces.iter().map(|v| v.source_area).sum();
    let target_total: f64 = faces.iter().map(|v| v.target_area).sum();
    let per_face = FaceDistortion {
        qc_distortion: faces.iter().map(|v| v.qc).collect(),
        beltrami_abs: faces.iter().map(|v| v.mu).collect(),
        log_area_ratio: faces
            .iter()
            .map(|v| {
                if v.source_area > 0.0 {
                    (v.target_area / target_total).ln() - (v.source_area / source_total).ln()
                } else {
                    f64::NAN
                }
            })
            .collect(),
        angle_error_deg: faces.iter().map(|v| v.angle_error_deg).collect(),
        flipped: faces.iter().map(|v| v.flipped).collect(),
    };
    // The summaries are over the faces of positive area (the others have no distortion).
    let measured: Vec<usize> = (0..faces.len())
        .filter(|&f| faces[f].source_area > 0.0)
        .collect();
    let pick = |values: &[f64]| -> Vec<f64> { measured.iter().map(|&f| values[f]).collect() };
    let weights: Vec<f64> = measured.iter().map(|&f| faces[f].source_area).collect();
    let corner_weights: Vec<f64> = weights.iter().flat_map(|&w| [w / 3.0; 3]).collect();
    let corner_errors: Vec<f64> = measured
        .iter()
        .flat_map(|&f| per_face.angle_error_deg[f])
        .collect();
    let abs_log: Vec<f64> = pick(&per_face.log_area_ratio)
        .iter()
        .map(|x| x.abs())
        .collect();
    let report = DistortionReport {
        faces: faces.len(),
        zero_area_source_faces: faces.len() - measured.len(),
        flipped_faces: per_face.flipped.iter().filter(|&&x| x).count(),
        qc_distortion: weighted_summary(&pick(&per_face.qc_distortion), &weights),
        beltrami_abs: weighted_summary(&pick(&per_face.beltrami_abs), &weights),
        angle_error_deg: weighted_summary(&corner_errors, &corner_weights),
        log_area_ratio: weighted_summary(&abs_log, &weights),
        // Filled in by the certificate of the kind of map (see `certified`).
        degenerate_faces: 0,
        boundary_intersections: 0,
        wound_vertices: 0,
        bijective: false,
    };
    Ok(Distortion { report, per_face })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wirtinger_of_a_stretch() {
        // u = 2x, v = y: f_z = 3/2, f_zbar = 1/2.
        let s = [[1.0, 0.0], [0.0, 1.0]];
        let t = [[2.0, 0.0], [0.0, 1.0]];
        let (fz, fzb) = affine_wirtinger(s, t).unwrap();
        assert_eq!(fz, [1.5, 0.0]);
        assert_eq!(fzb, [0.5, 0.0]);
        assert!(affine_wirtinger([[1.0, 0.0], [2.0, 0.0]], t).is_none());
    }

    #[test]
    fn complex_beltrami_of_an_affine_map_and_its_modulus() {
        // f = z + a zbar on a planar mesh has mu = a on every face, whatever the face's
        // orientation in the plane; on the same mesh tilted in space (rotated about the x axis,
        // which keeps the tangent frame's first axis) mu is the same, and |mu| agrees with the
        // distortion report.
        let a = Complex64::new(0.3, -0.2);
        let points = [[0.0, 0.0], [1.0, 0.1], [0.4, 1.2], [-0.7, 0.5], [0.2, -0.9]];
        let triangles = vec![[0, 1, 2], [0, 2, 3], [0, 4, 1], [0, 3, 4]];
        let uv: Vec<[f64; 2]> = points
            .iter()
            .map(|p| {
                let z = Complex64::new(p[0], p[1]);
                let w = z + a * z.conj();
                [w.re, w.im]
            })
            .collect();
        let (s, c) = 0.7f64.sin_cos();
        let planar = TriMesh::from_planar(&points, triangles.clone()).unwrap();
        let tilted = TriMesh::new(
            points.iter().map(|p| [p[0], c * p[1], s * p[1]]).collect(),
            triangles,
        )
        .unwrap();
        for mesh in [&planar, &tilted] {
            let mu = beltrami_coefficients(mesh, &uv).unwrap();
            let d = planar_distortion(mesh, &uv).unwrap();
            for (m, abs) in mu.iter().zip(&d.per_face.beltrami_abs) {
                assert!((m - a).norm() < 1e-14, "mu {m} for {a}");
                assert!((m.norm() - abs).abs() < 1e-14);
            }
        }
        assert!(matches!(
            beltrami_coefficients(&planar, &uv[..4]),
            Err(ConformalError::CountMismatch { .. })
        ));
    }

    #[test]
    fn summary_weights_by_area() {
        let s = weighted_summary(&[1.0, 3.0], &[3.0, 1.0]);
        assert_eq!(s.mean, 1.5);
        assert_eq!(s.max, 3.0);
        assert_eq!(s.p95, 3.0);
        let s = weighted_summary(&[1.0, 3.0], &[99.0, 1.0]);
        assert_eq!(s.p95, 1.0);
    }

    #[test]
    fn summary_of_a_shuffled_range_with_ties_and_an_infinite_value() {
        // 0, 1, ..., 999 twice each (ties), in a scrambled order, weight 1, and one infinite
        // value of weight 0: the 95th percentile is 949 (1900 of the 2000 weights are on 0..949).
        let mut values: Vec<f64> = (0..2000).map(|k| ((k * 7919) % 2000 / 2) as f64).collect();
        let mut weights = vec![1.0; 2000];
        values.push(f64::INFINITY);
        weights.push(0.0);
        let s = weighted_summary(&values, &weights);
        assert_eq!(s.p95, 949.0);
        assert_eq!(s.max, f64::INFINITY);
        assert!(s.mean.is_nan()); // 0 times infinity
        values.pop();
        weights.pop();
        assert_eq!(weighted_summary(&values, &weights).mean, 499.5);
    }
}
