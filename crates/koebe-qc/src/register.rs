//! Landmark registration of two disk-like surfaces through the unit disk (DESIGN section 4,
//! "Registration"; Lui, Lam, Yau, Gu, SIAM J. Imaging Sciences 7(1), 2014, section 5).
//!
//! 1. Both surfaces are mapped conformally onto the unit disk (boundary first flattening,
//!    [`koebe_conformal::disk_map`]); a surface with inner holes (a face's eyes and mouth) has them
//!    closed first ([`crate::holes`]), the longest boundary loop staying the disk's rim.
//! 2. The target's disk is moved by the disk automorphism `z -> e^{i t} (z - a) / (1 - conj(a) z)`
//!    that best matches its landmarks to the source's (least squares, Levenberg-Marquardt).
//! 3. A Teichmuller map of the source's disk onto itself, boundary fixed, takes every source
//!    landmark exactly onto its target landmark ([`crate::teichmuller`]).
//! 4. Each source vertex's image is located in the target's disk and carried to the target
//!    surface by barycentric interpolation ([`koebe_discrete::locate`]).
//!
//! The baseline is the thin-plate spline through the same landmarks in the same disks
//! ([`crate::tps`]), composed with the target the same way.

use crate::beltrami::beltrami_coefficient;
use crate::error::QcError;
use crate::holes::fill_inner_holes;
use crate::lbs::{BeltramiSolver, MapConstraints};
use crate::teichmuller::{
    count_folds, teichmuller_iterate, BeltramiMeasures, TeichmullerOptions, TeichmullerProgress,
};
use crate::tps::ThinPlateSpline;
use koebe_conformal::normalize::DiskAutomorphism;
use koebe_conformal::{disk_map, DiskBoundary, DiskMethod, DiskOptions};
use koebe_discrete::locate::{interpolate, interpolate_scalar, PlanarLocator, PointLocation};
use koebe_linalg::Complex64;
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use serde::Serialize;

/// What the map between the disks is, beyond taking the landmarks exactly where they belong.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RegistrationPrior {
    /// The thin-plate spline through the landmarks made a homeomorphism of the disk by the
    /// Beltrami machinery: its boundary values projected onto the circle, its Beltrami coefficient
    /// smoothed and chopped below 1, and the map solved again with the landmarks exact (the QC
    /// iteration without the uniform modulus, see
    /// [`TeichmullerOptions::uniform_modulus`]).
    #[default]
    Spline,
    /// The Teichmuller map: boundary kept where the aligned conformal maps put it, `|mu|`
    /// constant (the least largest angle distortion).
    Teichmuller,
}

/// Options of [`register_disk`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RegistrationOptions {
    /// The map between the disks.
    pub prior: RegistrationPrior,
    /// The QC iteration (for [`RegistrationPrior::Spline`], `uniform_modulus` is turned off).
    pub teichmuller: TeichmullerOptions,
    /// Whether vertex `i` of the source is known to correspond to vertex `i` of the target (a
    /// deformed copy of one mesh): then the report measures the vertex errors of the result and
    /// of the baseline against that correspondence.
    pub identity_truth: bool,
}

/// How a registration came out (the figures of `koebe register --report`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RegistrationReport {
    /// The folds and `|mu|` of the map between the disks (`k` that of the Teichmuller map).
    #[serde(flatten)]
    pub measures: BeltramiMeasures,
    /// Largest distance on the target surface between a mapped source landmark and its target
    /// landmark (target units).
    pub landmark_error_max: f64,
    /// Mean of those distances.
    pub landmark_error_mean: f64,
    /// Mean distance between the mapped source vertices and the true ones (only with
    /// [`RegistrationOptions::identity_truth`]).
    pub vertex_error_mean: Option<f64>,
    /// The same for the thin-plate spline baseline.
    pub baseline_error_mean: Option<f64>,
    /// Folded faces of the baseline's map between the disks.
    pub baseline_folds: usize,
    /// QC iterations.
    pub iterations: usize,
    /// Folded faces after each QC iteration.
    pub folds_per_iteration: Vec<usize>,
    /// Whether the QC iteration converged.
    pub converged: bool,
    /// Landmark misfit in the disk after the Mobius alignment (root mean square).
    pub alignment_residual: f64,
    /// Inner holes closed for the disk domain, of the source and of the target
    /// ([`crate::holes::fill_inner_holes`]).
    pub holes_filled: [usize; 2],
}

/// A registration: every source vertex mapped onto the target surface through a canonical
/// domain whose points are `P` (`[f64; 2]` for the unit disk, `[f64; 3]` for the unit sphere),
/// with the report `R` of that domain.
#[derive(Clone, Debug, PartialEq)]
pub struct Registration<P, R> {
    /// Per source vertex: the target face holding its image and the barycentric weights of that
    /// face's corners (in the face's order).
    pub correspondence: Vec<PointLocation>,
    /// Per source vertex: its image on the target surface.
    pub points: Vec<[f64; 3]>,
    /// The source's conformal map onto the domain, #V(source).
    pub source_domain: Vec<P>,
    /// The target's conformal map onto the domain after the Mobius alignment, #V(target).
    pub target_domain: Vec<P>,
    /// The map of the domain onto itself applied to the source: the image of each source vertex
    /// in the target's (aligned) domain.
    pub domain_map: Vec<P>,
    /// Its Beltrami coefficient per source face (in the sphere's chart; 0 in the identity cap).
    pub mu: Vec<Complex64>,
    /// The baseline's images of the source vertices on the target surface.
    pub baseline_points: Vec<[f64; 3]>,
    /// The figures.
    pub report: R,
}

/// A registration through the unit disk ([`register_disk`]).
pub type DiskRegistration = Registration<[f64; 2], RegistrationReport>;

/// Registers the disk-like surface `source` onto `target` with `landmarks` (`(source vertex,
/// target vertex)` pairs, interior vertices), see the module documentation; `progress` is
/// called after each QC iteration and may cancel by returning `false`.
///
/// Fails with [`QcError::InvalidLandmark`] for a landmark out of range, repeated on either side
/// or on the source's boundary, with [`QcError::CountMismatch`] for fewer than three landmarks
/// or (with `identity_truth`) meshes of different vertex counts, with [`QcError::Conformal`] if a
/// surface is not a disk or its disk map folds, and as [`teichmuller_iterate`].
pub fn register_disk(
    source: &TriMesh,
    target: &TriMesh,
    landmarks: &[(u32, u32)],
    options: &RegistrationOptions,
    progress: impl FnMut(&TeichmullerProgress) -> bool,
) -> Result<DiskRegistration, QcError> {
    check_landmarks(source, target, landmarks)?;
    if options.identity_truth && source.vertex_count() != target.vertex_count() {
        return Err(QcError::CountMismatch {
            what: "target vertices (identity correspondence)",
            expected: source.vertex_count(),
            found: target.vertex_count(),
        });
    }
    // Inner holes (eyes, mouth) are closed for the disk; their fans are dropped at the end.
    let (source_filled, target_filled) = (fill_inner_holes(source)?, fill_inner_holes(target)?);
    let holes_filled = [&source_filled, &target_filled].map(|f| f.as_ref().map_or(0, |f| f.holes));
    let source_full = source_filled.as_ref().map_or(source, |f| &f.mesh);
    let target_full = target_filled.as_ref().map_or(target, |f| &f.mesh);
    let disk = DiskOptions::new(DiskMethod::Bff).with_boundary(DiskBoundary::Disk);
    // The caller's progress observer hears both maps, wherever the pool runs them.
    let (source_map, target_map) = koebe_conformal::progress::join(
        || disk_map(source_full, &disk),
        || disk_map(target_full, &disk),
    );
    let (source_map, target_map) = (source_map?, target_map?);
    for (map, mesh, which) in [
        (&source_map, source_full, "source"),
        (&target_map, target_full, "target"),
    ] {
        let folds = count_folds(&map.uv, mesh.triangles());
        if folds > 0 {
            return Err(QcError::InvalidArgument(format!(
                "the {which}'s conformal disk map folds {folds} faces"
            )));
        }
    }
    let from: Vec<[f64; 2]> = landmarks
        .iter()
        .map(|l| target_map.uv[l.1 as usize])
        .collect();
    let to: Vec<[f64; 2]> = landmarks
        .iter()
        .map(|l| source_map.uv[l.0 as usize])
        .collect();
    let (automorphism, alignment_residual) = align_disk_landmarks(&from, &to);
    let target_disk: Vec<[f64; 2]> = target_map
        .uv
        .par_iter()
        .map(|&z| automorphism.apply(z))
        .collect();

    let boundary = &source_map.boundary_loop;
    for (index, l) in landmarks.iter().enumerate() {
        if boundary.contains(&l.0) {
            return Err(QcError::InvalidLandmark {
                index,
                vertex: l.0 as usize,
                mesh: "source",
                reason: "it is on the boundary, which the disk domain keeps fixed".into(),
            });
        }
    }
    let pinned: Vec<(u32, [f64; 2])> = landmarks
        .iter()
        .map(|l| (l.0, target_disk[l.1 as usize]))
        .collect();
    let spline = ThinPlateSpline::new(&to, &pinned.iter().map(|p| p.1).collect::<Vec<_>>())?;
    let baseline_disk = spline.apply_all(&source_map.uv);
    let (images, initial, qc) = match options.prior {
        RegistrationPrior::Teichmuller => {
            let images: Vec<[f64; 2]> = boundary
                .iter()
                .map(|&v| source_map.uv[v as usize])
                .collect();
            (images, None, options.teichmuller.clone())
        }
        RegistrationPrior::Spline => {
            let images: Vec<[f64; 2]> = boundary
                .iter()
                .map(|&v| {
                    let p = baseline_disk[v as usize];
                    let r = p[0].hypot(p[1]);
                    [p[0] / r, p[1] / r]
                })
                .collect();
            let mu = beltrami_coefficient(&source_map.uv, source_full.triangles(), &baseline_disk)?;
            let qc = TeichmullerOptions {
                uniform_modulus: false,
                ..options.teichmuller.clone()
            };
            (images, Some(mu), qc)
        }
    };
    let constraints = MapConstraints::dirichlet(boundary, &images)?.with_landmarks(&pinned)?;
    let mut solver = BeltramiSolver::new(&source_map.uv, source_full.triangles(), &constraints)?;
    let map = teichmuller_iterate(&mut solver, initial.as_deref(), &qc, progress)?;
    let baseline_folds = count_folds(&baseline_disk, source_full.triangles());

    // Only the surfaces' own vertices and faces from here on: a point falling into a filled hole
    // of the target goes to the nearest face of the target's own.
    let n = source.vertex_count();
    let (mut disk_images, mut baseline_disk, mut source_uv) =
        (map.uv, baseline_disk, source_map.uv);
    for v in [&mut disk_images, &mut baseline_disk, &mut source_uv] {
        v.truncate(n);
    }
    let mut target_disk = target_disk;
    target_disk.truncate(target.vertex_count());
    let mut mu = map.mu;
    mu.truncate(source.face_count());

    let locator = PlanarLocator::new(&target_disk, target.triangles())?;
    let lift = |disk_points: &[[f64; 2]]| -> (Vec<PointLocation>, Vec<[f64; 3]>) {
        let at = locator.locate_all_nearest(disk_points);
        let points = at
            .par_iter()
            .map(|loc| interpolate(target.triangles(), target.positions(), loc))
            .collect();
        (at, points)
    };
    let (correspondence, points) = lift(&disk_images);
    let (_, baseline_points) = lift(&baseline_disk);

    let landmark_errors: Vec<f64> = landmarks
        .iter()
        .map(|l| distance(points[l.0 as usize], target.position(l.1 as usize)))
        .collect();
    let truth = |mapped: &[[f64; 3]]| {
        options.identity_truth.then(|| {
            mapped
                .iter()
                .zip(target.positions())
                .map(|(p, q)| distance(*p, *q))
                .sum::<f64>()
                / mapped.len() as f64
        })
    };
    let r = &map.report;
    let report = RegistrationReport {
        measures: r.measures(),
        landmark_error_max: landmark_errors.iter().copied().fold(0.0, f64::max),
        landmark_error_mean: landmark_errors.iter().sum::<f64>() / landmark_errors.len() as f64,
        vertex_error_mean: truth(&points),
        baseline_error_mean: truth(&baseline_points),
        baseline_folds,
        iterations: r.iterations,
        folds_per_iteration: r.folds_per_iteration.clone(),
        converged: r.converged,
        alignment_residual,
        holes_filled,
    };
    Ok(Registration {
        correspondence,
        points,
        source_domain: source_uv,
        target_domain: target_disk,
        domain_map: disk_images,
        mu,
        baseline_points,
        report,
    })
}

/// A per-vertex overlay of the target (#V(target) values) resampled onto the source through the
/// correspondence of a registration (#V(source) values).
pub fn resample_overlay(
    target: &TriMesh,
    overlay: &[f64],
    correspondence: &[PointLocation],
) -> Result<Vec<f64>, QcError> {
    if overlay.len() != target.vertex_count() {
        return Err(QcError::CountMismatch {
            what: "overlay values (one per target vertex)",
            expected: target.vertex_count(),
            found: overlay.len(),
        });
    }
    Ok(correspondence
        .par_iter()
        .map(|at| interpolate_scalar(target.triangles(), overlay, at))
        .collect())
}

/// The disk automorphism `phi` minimizing `sum_i |phi(from_i) - to_i|^2` (Levenberg-Marquardt on
/// `(re a, im a, t)` from the best rotation), and the root mean square misfit after it.
pub fn align_disk_landmarks(from: &[[f64; 2]], to: &[[f64; 2]]) -> (DiskAutomorphism, f64) {
    let misfit = |x: [f64; 3]| -> Vec<f64> {
        let phi = DiskAutomorphism {
            a: [x[0], x[1]],
            rotation: x[2],
        };
        from.iter()
            .zip(to)
            .flat_map(|(&p, q)| {
                let w = phi.apply(p);
                [w[0] - q[0], w[1] - q[1]]
            })
            .collect()
    };
    let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    // The best rotation alone: the argument of sum to_i conj(from_i).
    let rot = from
        .iter()
        .zip(to)
        .fold(Complex64::new(0.0, 0.0), |s, (p, q)| {
            s + Complex64::new(q[0], q[1]) * Complex64::new(p[0], -p[1])
        });
    let mut x = [0.0, 0.0, rot.arg()];
    let mut r = misfit(x);
    let mut c = cost(&r);
    let mut lambda = 1e-3;
    for _ in 0..200 {
        // Jacobian by central differences (three parameters).
        let h = 1e-7;
        let columns: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                let (mut xp, mut xm) = (x, x);
                xp[k] += h;
                xm[k] -= h;
                misfit(xp)
                    .iter()
                    .zip(misfit(xm))
                    .map(|(a, b)| (a - b) / (2.0 * h))
                    .collect()
            })
            .collect();
        let mut jtj = [[0.0; 3]; 3];
        let mut jtr = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                jtj[i][j] = columns[i].iter().zip(&columns[j]).map(|(a, b)| a * b).sum();
            }
            jtr[i] = columns[i].iter().zip(&r).map(|(a, b)| a * b).sum();
        }
        let mut improved = false;
        while lambda < 1e12 {
            let mut m = jtj;
            for (i, row) in m.iter_mut().enumerate() {
                row[i] += lambda * (1.0 + jtj[i][i]);
            }
            let step = solve3(m, jtr);
            let trial = [x[0] - step[0], x[1] - step[1], x[2] - step[2]];
            if trial[0].hypot(trial[1]) < 0.95 {
                let rt = misfit(trial);
                let ct = cost(&rt);
                if ct < c {
                    let done = c - ct < 1e-15 * c.max(1e-300);
                    (x, r, c) = (trial, rt, ct);
                    lambda = (lambda * 0.3).max(1e-12);
                    improved = !done;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let phi = DiskAutomorphism {
        a: [x[0], x[1]],
        rotation: x[2],
    };
    (phi, (c / from.len().max(1) as f64).sqrt())
}

/// Solves the 3 by 3 symmetric positive definite system `m x = b` (Cramer's rule).
fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    [0, 1, 2].map(|k| {
        let mut a = m;
        for i in 0..3 {
            a[i][k] = b[i];
        }
        det(a) / d
    })
}

/// Checks the landmark pairs against both meshes.
fn check_landmarks(
    source: &TriMesh,
    target: &TriMesh,
    landmarks: &[(u32, u32)],
) -> Result<(), QcError> {
    if landmarks.len() < 3 {
        return Err(QcError::CountMismatch {
            what: "landmark pairs (at least)",
            expected: 3,
            found: landmarks.len(),
        });
    }
    for (mesh, name, side) in [(source, "source", 0), (target, "target", 1)] {
        let mut seen = std::collections::HashMap::new();
        for (index, l) in landmarks.iter().enumerate() {
            let v = if side == 0 { l.0 } else { l.1 };
            let invalid = |reason: String| QcError::InvalidLandmark {
                index,
                vertex: v as usize,
                mesh: name,
                reason,
            };
            if v as usize >= mesh.vertex_count() {
                return Err(invalid(format!(
                    "the {name} has {} vertices",
                    mesh.vertex_count()
                )));
            }
            if let Some(first) = seen.insert(v, index) {
                return Err(invalid(format!("landmark {first} is on the same vertex")));
            }
        }
    }
    Ok(())
}

fn distance(p: [f64; 3], q: [f64; 3]) -> f64 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_recovers_a_disk_automorphism() {
        let from = [
            [0.1, 0.2],
            [-0.5, 0.3],
            [0.4, -0.6],
            [0.0, 0.7],
            [-0.3, -0.3],
        ];
        let phi = DiskAutomorphism {
            a: [0.2, -0.1],
            rotation: 0.7,
        };
        let to: Vec<[f64; 2]> = from.iter().map(|&p| phi.apply(p)).collect();
        let (found, residual) = align_disk_landmarks(&from, &to);
        assert!(residual < 1e-9, "residual {residual}");
        assert!((found.a[0] - 0.2).abs() < 1e-7 && (found.a[1] + 0.1).abs() < 1e-7);
    }
}
