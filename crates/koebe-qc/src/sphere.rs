//! Landmark registration of two closed genus-0 surfaces (cortices) through the unit sphere (DESIGN
//! section 4, "Registration"; the sphere handled in one stereographic chart as in Choi, Lam, Lui,
//! "FLASH: fast landmark aligned spherical harmonic parameterization for genus-0 closed brain
//! surfaces", SIAM J. Imaging Sciences 8(1), 2015).
//!
//! 1. Both surfaces are mapped conformally onto the sphere
//!    ([`koebe_conformal::sphere::spherical_conformal_map`]).
//! 2. Landmark curves (polylines of vertices) are matched by arc length: the source curve's
//!    vertex at fraction `s` of its length goes to the point at fraction `s` of the target curve.
//!    Together with the landmark points they fix the Mobius transformation of the target's sphere
//!    that best matches the source's ([`fit_mobius_to_landmarks`]).
//! 3. The sphere is turned so that the point farthest from every landmark is the north pole; a cap
//!    around it keeps the identity, and the rest, projected stereographically onto the plane, is
//!    mapped with the landmarks exact and the cap's rim fixed: the thin-plate spline through the
//!    landmarks made a homeomorphism by the Beltrami machinery, or the Teichmuller map
//!    ([`crate::teichmuller`]).
//! 4. Each image is located on the target's sphere (two stereographic charts, barycentric weights
//!    of the chordal triangle along the ray from the centre) and carried to the target surface.
//!
//! The baseline is the thin-plate spline through the same landmarks in the same chart.

use crate::beltrami::beltrami_coefficient;
use crate::error::QcError;
use crate::features::{
    match_features, standardize, FeatureField, FeatureOptions, FeaturePair, FeatureReport,
};
use crate::lbs::{BeltramiSolver, MapConstraints};
use crate::register::{Registration, RegistrationPrior};
use crate::spherical::{angle, distance, inverse_stereo, stereo, unit, Rotation, SphereLocator};
use crate::teichmuller::{
    count_folds, teichmuller_iterate, BeltramiMeasures, TeichmullerOptions, TeichmullerProgress,
};
use crate::tps::ThinPlateSpline;
use koebe_conformal::sphere::{fit_mobius_to_landmarks, spherical_conformal_map, SphereOptions};
use koebe_discrete::locate::PointLocation;
use koebe_linalg::Complex64;
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use serde::Serialize;

/// A landmark curve: a polyline of source vertices matched, by arc length, to a polyline of
/// target vertices (first to first, last to last).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CurvePair {
    /// Vertices of the source's polyline, consecutive ones joined.
    pub source: Vec<u32>,
    /// Vertices of the target's polyline.
    pub target: Vec<u32>,
}

/// Options of [`register_sphere`].
#[derive(Clone, Debug, PartialEq)]
pub struct SphereRegistrationOptions {
    /// The map in the chart (see [`RegistrationPrior`]).
    pub prior: RegistrationPrior,
    /// The QC iteration (for [`RegistrationPrior::Spline`], `uniform_modulus` is turned off).
    pub teichmuller: TeichmullerOptions,
    /// Largest angular radius in degrees of the cap around the pole that keeps the identity
    /// (shrunk to half the pole's distance from the nearest landmark).
    pub cap_degrees: f64,
    /// The intensity term (with [`register_sphere_with_features`]).
    pub features: FeatureOptions,
    /// Whether vertex `i` of the source is known to correspond to vertex `i` of the target: then
    /// the report measures vertex errors against that correspondence.
    pub identity_truth: bool,
}

impl Default for SphereRegistrationOptions {
    fn default() -> Self {
        Self {
            prior: RegistrationPrior::Spline,
            teichmuller: TeichmullerOptions::default(),
            cap_degrees: 30.0,
            features: FeatureOptions::default(),
            identity_truth: false,
        }
    }
}

/// How a sphere registration came out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SphereRegistrationReport {
    /// The folds and `|mu|` of the map in the chart (the cap keeps the identity and has no fold).
    #[serde(flatten)]
    pub measures: BeltramiMeasures,
    /// Constrained source vertices (landmark points and curve vertices).
    pub constrained: usize,
    /// Largest distance on the target surface between a constrained vertex's image and where it
    /// belongs (target units).
    pub landmark_error_max: f64,
    /// Mean of those distances.
    pub landmark_error_mean: f64,
    /// Mean distance on the target surface between the mapped source vertices and the true ones
    /// (only with [`SphereRegistrationOptions::identity_truth`]).
    pub vertex_error_mean: Option<f64>,
    /// Mean angle in degrees on the target's sphere between the mapped source vertices and the
    /// true ones (with `identity_truth`).
    pub sphere_error_mean_degrees: Option<f64>,
    /// The same for the landmark-aligned conformal maps alone (with `identity_truth`).
    pub conformal_error_mean_degrees: Option<f64>,
    /// Mean distance on the target surface for the thin-plate spline baseline (with
    /// `identity_truth`).
    pub baseline_error_mean: Option<f64>,
    /// Mean angle on the sphere for the baseline (with `identity_truth`).
    pub baseline_sphere_error_degrees: Option<f64>,
    /// Folded faces of the baseline in the chart.
    pub baseline_folds: usize,
    /// QC iterations.
    pub iterations: usize,
    /// Whether the QC iteration converged.
    pub converged: bool,
    /// Root mean square chordal misfit of the landmarks after the Mobius alignment.
    pub alignment_rms: f64,
    /// Angular radius of the identity cap in degrees.
    pub cap_degrees: f64,
    /// How the intensity term went (with features).
    #[serde(flatten)]
    pub features: Option<FeatureReport>,
}

/// A registration through the unit sphere ([`register_sphere`]): the domain maps are the
/// conformal sphere maps, `mu` is taken in the stereographic chart (0 in the identity cap).
pub type SphereRegistration = Registration<[f64; 3], SphereRegistrationReport>;

/// Registers the closed genus-0 surface `source` onto `target` with landmark `points` (`(source
/// vertex, target vertex)`) and landmark `curves`, see the module documentation; `progress` is
/// called after each QC iteration and may cancel by returning `false`.
///
/// Fails with [`QcError::InvalidLandmark`] for a vertex out of range or constrained twice, with
/// [`QcError::CountMismatch`] for fewer than three constraints or (with `identity_truth`) meshes of
/// different vertex counts, with [`QcError::Conformal`] if a surface is not a sphere, with
/// [`QcError::InvalidArgument`] if the chart cannot be cut (no cap without landmarks), and as
/// [`teichmuller_iterate`].
pub fn register_sphere(
    source: &TriMesh,
    target: &TriMesh,
    points: &[(u32, u32)],
    curves: &[CurvePair],
    options: &SphereRegistrationOptions,
    progress: impl FnMut(&TeichmullerProgress) -> bool,
) -> Result<SphereRegistration, QcError> {
    register_sphere_with_features(source, target, points, curves, None, options, progress)
}

/// [`register_sphere`] with an intensity term: after the QC iteration, the per-vertex
/// `features` of the source are matched to the target's by demons rounds projected back onto
/// homeomorphisms with the landmarks exact ([`crate::features`]).
///
/// Fails as [`register_sphere`], and with [`QcError::CountMismatch`] for a feature without one
/// value per vertex.
pub fn register_sphere_with_features(
    source: &TriMesh,
    target: &TriMesh,
    points: &[(u32, u32)],
    curves: &[CurvePair],
    features: Option<&FeaturePair>,
    options: &SphereRegistrationOptions,
    progress: impl FnMut(&TeichmullerProgress) -> bool,
) -> Result<SphereRegistration, QcError> {
    if let Some(f) = features {
        for (values, mesh, what) in [
            (&f.source, source, "source feature values (one per vertex)"),
            (&f.target, target, "target feature values (one per vertex)"),
        ] {
            if values.len() != mesh.vertex_count() {
                return Err(QcError::CountMismatch {
                    what,
                    expected: mesh.vertex_count(),
                    found: values.len(),
                });
            }
        }
    }
    if options.identity_truth && source.vertex_count() != target.vertex_count() {
        return Err(QcError::CountMismatch {
            what: "target vertices (identity correspondence)",
            expected: source.vertex_count(),
            found: target.vertex_count(),
        });
    }
    let sphere = SphereOptions::default();
    // The caller's progress observer hears both maps, wherever the pool runs them.
    let (s, t) = koebe_conformal::progress::join(
        || spherical_conformal_map(source, &sphere),
        || spherical_conformal_map(target, &sphere),
    );
    let (source_sphere, target_raw) = (s?.positions, t?.positions);

    // Constraints: each source vertex and the point of the target's sphere (before the
    // alignment) it must reach.
    let pinned_raw = constraints(source, target, &target_raw, points, curves)?;
    let from: Vec<[f64; 3]> = pinned_raw.iter().map(target_raw_point).collect();
    let to: Vec<[f64; 3]> = pinned_raw
        .iter()
        .map(|c| source_sphere[c.vertex as usize])
        .collect();
    let fit = fit_mobius_to_landmarks(&from, &to)?;
    let target_sphere: Vec<[f64; 3]> = target_raw
        .par_iter()
        .map(|&x| fit.mobius.apply(x))
        .collect();
    let pinned: Vec<(u32, [f64; 3])> = pinned_raw
        .iter()
        .zip(&from)
        .map(|(c, &x)| (c.vertex, unit(fit.mobius.apply(x))))
        .collect();

    // The chart: the north pole farthest from the landmarks, a cap around it left alone.
    let pole = farthest_point(&source_sphere, &pinned);
    let nearest = pinned
        .iter()
        .map(|p| angle(pole, p.1))
        .fold(f64::INFINITY, f64::min);
    let cap = options.cap_degrees.to_radians().min(0.5 * nearest);
    let turn = Rotation::to_north(pole);
    let s_turned: Vec<[f64; 3]> = source_sphere.par_iter().map(|&x| turn.apply(x)).collect();
    let chart = Chart::cut(source, &s_turned, cap)?;
    let plane: Vec<[f64; 2]> = chart
        .vertices
        .iter()
        .map(|&v| stereo(s_turned[v as usize]))
        .collect();
    let rim_images: Vec<[f64; 2]> = chart.rim.iter().map(|&l| plane[l as usize]).collect();
    let local_pins: Vec<(u32, [f64; 2])> = pinned
        .iter()
        .map(|&(v, x)| Ok((chart.local(v)?, stereo(turn.apply(x)))))
        .collect::<Result<_, QcError>>()?;

    // The baseline: the thin-plate spline through the landmarks and (a sample of) the rim.
    let step = (chart.rim.len() / 200).max(1);
    let (mut centers, mut images): (Vec<[f64; 2]>, Vec<[f64; 2]>) = local_pins
        .iter()
        .map(|&(l, z)| (plane[l as usize], z))
        .unzip();
    for &l in chart.rim.iter().step_by(step) {
        centers.push(plane[l as usize]);
        images.push(plane[l as usize]);
    }
    let spline = ThinPlateSpline::new(&centers, &images)?;
    let baseline_plane = spline.apply_all(&plane);
    let baseline_folds = count_folds(&baseline_plane, &chart.triangles);
    let (initial, qc) = match options.prior {
        RegistrationPrior::Teichmuller => (None, options.teichmuller.clone()),
        RegistrationPrior::Spline => (
            Some(beltrami_coefficient(
                &plane,
                &chart.triangles,
                &baseline_plane,
            )?),
            TeichmullerOptions {
                uniform_modulus: false,
                ..options.teichmuller.clone()
            },
        ),
    };
    let constraints =
        MapConstraints::dirichlet(&chart.rim, &rim_images)?.with_landmarks(&local_pins)?;
    let mut solver = BeltramiSolver::new(&plane, &chart.triangles, &constraints)?;
    let map = teichmuller_iterate(&mut solver, initial.as_deref(), &qc, progress)?;
    let (chart_map, chart_mu, feature_report) = match features {
        None => (map.uv, map.mu, None),
        Some(f) => {
            // The target's feature in the same chart, without the faces around its pole.
            let turned: Vec<[f64; 3]> = target_sphere.par_iter().map(|&x| turn.apply(x)).collect();
            let limit = (0.5 * cap).cos();
            let faces: Vec<[u32; 3]> = target
                .triangles()
                .iter()
                .filter(|t| t.iter().all(|&v| turned[v as usize][2] < limit))
                .copied()
                .collect();
            let target_plane: Vec<[f64; 2]> = turned.iter().map(|&x| stereo(x)).collect();
            let field = FeatureField::new(&target_plane, faces, &f.target)?;
            let standard = standardize(&f.source);
            let on_chart: Vec<f64> = chart
                .vertices
                .iter()
                .map(|&v| standard[v as usize])
                .collect();
            let mut free = vec![true; chart.vertices.len()];
            for &l in chart.rim.iter().chain(local_pins.iter().map(|(l, _)| l)) {
                free[l as usize] = false;
            }
            let metric = |w: [f64; 2]| 2.0 / (1.0 + w[0] * w[0] + w[1] * w[1]);
            let (uv, mu, report) = match_features(
                &mut solver,
                map.uv,
                &on_chart,
                &free,
                &field,
                metric,
                &options.features,
            )?;
            (uv, mu, Some(report))
        }
    };
    let folds = count_folds(&chart_map, &chart.triangles);
    let measures = BeltramiMeasures::new(folds, &chart_mu, &solver.face_areas());

    // Back onto the sphere: the cap keeps the identity.
    let back = |chart_map: &[[f64; 2]]| -> Vec<[f64; 3]> {
        let mut out = source_sphere.clone();
        for (l, &v) in chart.vertices.iter().enumerate() {
            out[v as usize] = turn.invert(inverse_stereo(chart_map[l]));
        }
        out
    };
    let sphere_map = back(&chart_map);
    let baseline_sphere = back(&baseline_plane);
    let locator = SphereLocator::new(&target_sphere, target.triangles(), &turn)?;
    let correspondence = locator.locate_all(&sphere_map);
    let lift = |at: &[PointLocation]| -> Vec<[f64; 3]> {
        at.par_iter()
            .map(|loc| {
                koebe_discrete::locate::interpolate(target.triangles(), target.positions(), loc)
            })
            .collect()
    };
    let mapped = lift(&correspondence);
    let baseline_points = lift(&locator.locate_all(&baseline_sphere));
    let landmark_points =
        lift(&locator.locate_all(&pinned.iter().map(|p| p.1).collect::<Vec<_>>()));
    let landmark_errors: Vec<f64> = pinned
        .iter()
        .zip(&landmark_points)
        .map(|(p, q)| distance(mapped[p.0 as usize], *q))
        .collect();

    let mean = |x: Vec<f64>| x.iter().sum::<f64>() / x.len().max(1) as f64;
    let truth = |f: &dyn Fn(usize) -> f64| {
        options
            .identity_truth
            .then(|| mean((0..source.vertex_count()).map(f).collect()))
    };
    let degrees = |m: &[[f64; 3]]| truth(&|i| angle(m[i], target_sphere[i]).to_degrees());
    let mut mu = vec![Complex64::new(0.0, 0.0); source.face_count()];
    for (k, &f) in chart.faces.iter().enumerate() {
        mu[f as usize] = chart_mu[k];
    }
    let r = &map.report;
    let report = SphereRegistrationReport {
        measures,
        constrained: pinned.len(),
        landmark_error_max: landmark_errors.iter().copied().fold(0.0, f64::max),
        landmark_error_mean: mean(landmark_errors),
        vertex_error_mean: truth(&|i| distance(mapped[i], target.position(i))),
        sphere_error_mean_degrees: degrees(&sphere_map),
        conformal_error_mean_degrees: degrees(&source_sphere),
        baseline_error_mean: truth(&|i| distance(baseline_points[i], target.position(i))),
        baseline_sphere_error_degrees: degrees(&baseline_sphere),
        baseline_folds,
        iterations: r.iterations,
        converged: r.converged,
        alignment_rms: fit.rms,
        cap_degrees: cap.to_degrees(),
        features: feature_report,
    };
    Ok(Registration {
        correspondence,
        points: mapped,
        source_domain: source_sphere,
        target_domain: target_sphere,
        domain_map: sphere_map,
        mu,
        baseline_points,
        report,
    })
}

/// One constrained source vertex and where it goes on the target's sphere (before alignment):
/// the point `(1 - t) a + t b` of the target sphere's chord from vertex `a` to vertex `b`.
#[derive(Clone, Copy, Debug)]
struct Pin {
    vertex: u32,
    chord: ([f64; 3], [f64; 3], f64),
}

fn target_raw_point(p: &Pin) -> [f64; 3] {
    let (a, b, t) = p.chord;
    unit([0, 1, 2].map(|k| (1.0 - t) * a[k] + t * b[k]))
}

/// The landmark points and the curve vertices matched by arc length (measured on each surface),
/// each source vertex at most once.
fn constraints(
    source: &TriMesh,
    target: &TriMesh,
    target_sphere: &[[f64; 3]],
    points: &[(u32, u32)],
    curves: &[CurvePair],
) -> Result<Vec<Pin>, QcError> {
    let mut pins: Vec<Pin> = Vec::new();
    let mut seen = std::collections::HashMap::new();
    let mut add = |index: usize, vertex: u32, chord| {
        if let Some(first) = seen.insert(vertex, index) {
            return Err(QcError::InvalidLandmark {
                index,
                vertex: vertex as usize,
                mesh: "source",
                reason: format!("constraint {first} is on the same vertex"),
            });
        }
        pins.push(Pin { vertex, chord });
        Ok(())
    };
    let check = |index: usize, v: u32, mesh: &TriMesh, name: &'static str| {
        if (v as usize) < mesh.vertex_count() {
            Ok(v as usize)
        } else {
            Err(QcError::InvalidLandmark {
                index,
                vertex: v as usize,
                mesh: name,
                reason: format!("the {name} has {} vertices", mesh.vertex_count()),
            })
        }
    };
    let mut index = 0;
    for &(s, t) in points {
        check(index, s, source, "source")?;
        let t = check(index, t, target, "target")?;
        add(index, s, (target_sphere[t], target_sphere[t], 0.0))?;
        index += 1;
    }
    for curve in curves {
        for (&v, mesh, name) in curve
            .source
            .iter()
            .map(|v| (v, source, "source"))
            .chain(curve.target.iter().map(|v| (v, target, "target")))
        {
            check(index, v, mesh, name)?;
        }
        if curve.source.len() < 2 || curve.target.len() < 2 {
            return Err(QcError::InvalidArgument(format!(
                "landmark curve {index} needs at least two vertices on each surface"
            )));
        }
        let s_len = arc_lengths(source, &curve.source);
        let t_len = arc_lengths(target, &curve.target);
        let (s_total, t_total) = (s_len[s_len.len() - 1], t_len[t_len.len() - 1]);
        for (j, &v) in curve.source.iter().enumerate() {
            let at = s_len[j] / s_total * t_total;
            let seg = t_len
                .partition_point(|&x| x <= at)
                .clamp(1, t_len.len() - 1);
            let span = t_len[seg] - t_len[seg - 1];
            let t = if span > 0.0 {
                ((at - t_len[seg - 1]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (a, b) = (curve.target[seg - 1] as usize, curve.target[seg] as usize);
            add(index, v, (target_sphere[a], target_sphere[b], t))?;
            index += 1;
        }
    }
    if pins.len() < 3 {
        return Err(QcError::CountMismatch {
            what: "landmark constraints (at least)",
            expected: 3,
            found: pins.len(),
        });
    }
    Ok(pins)
}

/// Cumulative 3D arc length along a polyline of vertices.
fn arc_lengths(mesh: &TriMesh, polyline: &[u32]) -> Vec<f64> {
    let mut out = vec![0.0];
    for w in polyline.windows(2) {
        let d = distance(mesh.position(w[0] as usize), mesh.position(w[1] as usize));
        out.push(out[out.len() - 1] + d);
    }
    out
}

/// The sphere point (among the vertices, sampled) farthest in angle from every pinned point.
fn farthest_point(sphere: &[[f64; 3]], pinned: &[(u32, [f64; 3])]) -> [f64; 3] {
    let step = (sphere.len() / 20_000).max(1);
    sphere
        .par_iter()
        .step_by(step)
        .map(|&x| {
            let near = pinned
                .iter()
                .map(|p| angle(x, p.1))
                .fold(f64::INFINITY, f64::min);
            (near, x)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map_or([0.0, 0.0, 1.0], |(_, x)| x)
}

/// The part of the source outside the cap, renumbered: a topological disk in the chart.
struct Chart {
    /// Source vertex of each chart vertex.
    vertices: Vec<u32>,
    /// Chart vertex of each source vertex (`u32::MAX` inside the cap).
    index: Vec<u32>,
    /// Source face of each chart face.
    faces: Vec<u32>,
    /// Chart faces in chart vertices.
    triangles: Vec<[u32; 3]>,
    /// The chart's boundary vertices (chart numbering).
    rim: Vec<u32>,
}

impl Chart {
    /// Drops the faces whose three corners are within `cap` radians of the north pole of `turned`.
    fn cut(mesh: &TriMesh, turned: &[[f64; 3]], cap: f64) -> Result<Self, QcError> {
        let inside = |v: u32| turned[v as usize][2] > cap.cos();
        let faces: Vec<u32> = (0..mesh.face_count() as u32)
            .filter(|&f| !mesh.triangles()[f as usize].iter().all(|&v| inside(v)))
            .collect();
        if faces.len() == mesh.face_count() {
            return Err(QcError::InvalidArgument(format!(
                "no face lies within {:.2} degrees of the chart's pole; the landmarks leave no room for the cap",
                cap.to_degrees()
            )));
        }
        let mut index = vec![u32::MAX; mesh.vertex_count()];
        let mut vertices = Vec::new();
        let triangles: Vec<[u32; 3]> = faces
            .iter()
            .map(|&f| {
                mesh.triangles()[f as usize].map(|v| {
                    if index[v as usize] == u32::MAX {
                        index[v as usize] = vertices.len() as u32;
                        vertices.push(v);
                    }
                    index[v as usize]
                })
            })
            .collect();
        let plane: Vec<[f64; 2]> = vertices
            .iter()
            .map(|&v| stereo(turned[v as usize]))
            .collect();
        let rim = crate::lbs::disk_boundary(&plane, &triangles).map_err(|err| {
            QcError::InvalidArgument(format!(
                "the sphere minus a cap of {:.2} degrees is not a disk: {err}",
                cap.to_degrees()
            ))
        })?;
        Ok(Chart {
            vertices,
            index,
            faces,
            triangles,
            rim,
        })
    }

    /// The chart vertex of source vertex `v`; a landmark inside the cap cannot be.
    fn local(&self, v: u32) -> Result<u32, QcError> {
        match self.index[v as usize] {
            u32::MAX => Err(QcError::InvalidArgument(format!(
                "vertex {v} fell inside the identity cap"
            ))),
            l => Ok(l),
        }
    }
}
