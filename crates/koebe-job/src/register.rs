//! The `register` job: two surfaces put into correspondence through a canonical domain (the unit
//! disk or the unit sphere, koebe-qc's [`register_disk`] and [`register_sphere_with_features`]),
//! and the report
//! `koebe register --report` writes: the job's head fields (command, inputs, domain, prior,
//! constraint and mesh counts) followed by the registration's own report, as it serializes, and
//! the seconds the registration took.
//!
//! The `koebe` program reads the meshes and the landmark files and writes the correspondence; the
//! Python package passes arrays. Both call [`register_meshes`], so the registration and its
//! report are made in one place.

use crate::error::JobError;
use koebe_discrete::locate::PointLocation;
use koebe_mesh::TriMesh;
use koebe_qc::{
    register_disk, register_sphere_with_features, CurvePair, DiskRegistration, FeaturePair,
    RegistrationOptions, RegistrationPrior, SphereRegistration, SphereRegistrationOptions,
    TeichmullerProgress,
};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::time::Instant;

/// The canonical domain both surfaces are mapped onto.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum RegisterDomain {
    /// The unit disk (both surfaces topological disks, inner holes allowed).
    #[default]
    Disk,
    /// The unit sphere (both surfaces closed, genus 0: cortices).
    Sphere,
}

/// Two things of one kind, the first registered onto the second, with the names the report
/// gives them: the source and target surfaces of `register`, the moving and fixed images of
/// `register-images`.
#[derive(Debug)]
pub struct RegisterPair<'a, T> {
    /// The one mapped (the source surface, the moving image).
    pub from: &'a T,
    /// The one it is mapped onto (the target surface, the fixed image).
    pub onto: &'a T,
    /// Their names in the report, `from`'s first (`null` when `None`).
    pub names: [Option<&'a str>; 2],
}

// By hand: a pair of references is `Copy` whatever `T` is (a derive would ask `T: Copy`).
impl<T> Clone for RegisterPair<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for RegisterPair<'_, T> {}

impl<'a, T> RegisterPair<'a, T> {
    /// `from` registered onto `onto`, both unnamed.
    pub fn new(from: &'a T, onto: &'a T) -> Self {
        Self {
            from,
            onto,
            names: [None, None],
        }
    }

    /// The same pair named `from` and `onto` in the report.
    pub fn named(self, from: &'a str, onto: &'a str) -> Self {
        Self {
            names: [Some(from), Some(onto)],
            ..self
        }
    }
}

/// A report object: the fields of a registration's own report `fields` (a JSON object) with the
/// job's `head` fields added (command, names, counts, seconds).
pub(crate) fn with_head(mut fields: Value, head: Value) -> Value {
    if let (Some(fields), Value::Object(head)) = (fields.as_object_mut(), head) {
        fields.extend(head);
    }
    fields
}

/// The surfaces and the constraints of one registration.
#[derive(Clone, Copy, Debug)]
pub struct RegisterInput<'a> {
    /// The surface mapped and the surface it is mapped onto.
    pub surfaces: RegisterPair<'a, TriMesh>,
    /// Landmark points, `(source vertex, target vertex)`.
    pub landmarks: &'a [(u32, u32)],
    /// Landmark curves (sphere domain only).
    pub curves: &'a [CurvePair],
    /// Per-vertex features matched by the intensity term (sphere domain only).
    pub features: Option<&'a FeaturePair>,
}

/// How to register.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RegisterOptions {
    /// The canonical domain.
    pub domain: RegisterDomain,
    /// The map between the domains.
    pub prior: RegistrationPrior,
    /// Vertex `i` of the source is vertex `i` of the target: the report measures vertex errors.
    pub identity_truth: bool,
}

/// A registration through either domain (one [`koebe_qc::Registration`] type, its domain points two or
/// three coordinates).
#[derive(Clone, Debug, PartialEq)]
pub enum Registered {
    /// Through the unit disk.
    Disk(DiskRegistration),
    /// Through the unit sphere.
    Sphere(SphereRegistration),
}

impl Registered {
    /// Per source vertex: the target face holding its image and the barycentric weights.
    pub fn correspondence(&self) -> &[PointLocation] {
        match self {
            Self::Disk(r) => &r.correspondence,
            Self::Sphere(r) => &r.correspondence,
        }
    }

    /// Per source vertex: its image on the target surface.
    pub fn points(&self) -> &[[f64; 3]] {
        match self {
            Self::Disk(r) => &r.points,
            Self::Sphere(r) => &r.points,
        }
    }
}

/// A finished registration and its report.
#[derive(Clone, Debug, PartialEq)]
pub struct RegisterOutcome {
    /// The registration.
    pub registered: Registered,
    /// The report of `koebe register --report`.
    pub report: Value,
    /// Seconds the registration took (also the report's `seconds`).
    pub seconds: f64,
}

/// Registers `input.source` onto `input.target` through `options.domain` and builds the report;
/// `progress` is called after each QC iteration and may cancel by returning `false`.
///
/// Fails with [`JobError::InvalidOption`] for curves or features on the disk domain, and with
/// [`JobError::Qc`] as [`register_disk`] or [`register_sphere_with_features`].
pub fn register_meshes(
    input: &RegisterInput<'_>,
    options: &RegisterOptions,
    progress: impl FnMut(&TeichmullerProgress) -> bool,
) -> Result<RegisterOutcome, JobError> {
    let (source, target) = (input.surfaces.from, input.surfaces.onto);
    let start = Instant::now();
    let (registered, report) = match options.domain {
        RegisterDomain::Disk => {
            if !input.curves.is_empty() {
                return Err(JobError::InvalidOption {
                    option: "curves",
                    reason: "landmark curves are taken with the sphere domain only".into(),
                });
            }
            if input.features.is_some() {
                return Err(JobError::InvalidOption {
                    option: "feature",
                    reason: "features are matched with the sphere domain only".into(),
                });
            }
            let qc = RegistrationOptions {
                prior: options.prior,
                identity_truth: options.identity_truth,
                ..RegistrationOptions::default()
            };
            let reg = register_disk(source, target, input.landmarks, &qc, progress)?;
            let report = serde_json::to_value(&reg.report)?;
            (Registered::Disk(reg), report)
        }
        RegisterDomain::Sphere => {
            let qc = SphereRegistrationOptions {
                prior: options.prior,
                identity_truth: options.identity_truth,
                ..SphereRegistrationOptions::default()
            };
            let reg = register_sphere_with_features(
                source,
                target,
                input.landmarks,
                input.curves,
                input.features,
                &qc,
                progress,
            )?;
            let report = serde_json::to_value(&reg.report)?;
            (Registered::Sphere(reg), report)
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    let head = json!({
        "command": "register",
        "source": input.surfaces.names[0],
        "target": input.surfaces.names[1],
        "domain": options.domain,
        "prior": options.prior,
        "landmarks": input.landmarks.len(),
        "curves": input.curves.len(),
        "features": input.features.is_some(),
        "source_vertices": source.vertex_count(),
        "source_faces": source.face_count(),
        "target_vertices": target.vertex_count(),
        "target_faces": target.face_count(),
        "seconds": seconds,
    });
    Ok(RegisterOutcome {
        registered,
        report: with_head(report, head),
        seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_report_has_the_head_and_every_registration_field() {
        let (uv, triangles) = koebe_testdata::unit_square_grid(14);
        let positions: Vec<[f64; 3]> = uv.iter().map(|p| [p[0] - 0.5, p[1] - 0.5, 0.0]).collect();
        let source = TriMesh::new(positions.clone(), triangles.clone()).unwrap();
        let moved: Vec<[f64; 3]> = positions
            .iter()
            .map(|p| [p[0] + 0.05 * p[1] * p[1], p[1], 0.1 * p[0] * p[1]])
            .collect();
        let target = TriMesh::new(moved, triangles).unwrap();
        let interior: Vec<u32> = source
            .positions()
            .iter()
            .enumerate()
            .filter(|(_, p)| p[0].hypot(p[1]) < 0.3)
            .map(|(i, _)| i as u32)
            .step_by(7)
            .take(4)
            .collect();
        let landmarks: Vec<(u32, u32)> = interior.iter().map(|&v| (v, v)).collect();
        let input = RegisterInput {
            surfaces: RegisterPair {
                names: [Some("a.obj"), None],
                ..RegisterPair::new(&source, &target)
            },
            landmarks: &landmarks,
            curves: &[],
            features: None,
        };
        let options = RegisterOptions {
            identity_truth: true,
            ..RegisterOptions::default()
        };
        let outcome = register_meshes(&input, &options, |_| true).unwrap();
        let r = &outcome.report;
        assert_eq!(r["command"], "register");
        assert_eq!(r["source"], "a.obj");
        assert!(r["target"].is_null());
        assert_eq!(r["domain"], "disk");
        assert_eq!(r["prior"], "spline");
        assert_eq!(r["landmarks"], 4);
        assert_eq!(r["source_faces"], source.face_count());
        let Registered::Disk(reg) = &outcome.registered else {
            panic!("a disk registration")
        };
        let fields = serde_json::to_value(&reg.report).unwrap();
        for (key, value) in fields.as_object().unwrap() {
            assert_eq!(&r[key], value, "{key}");
        }
        assert_eq!(r["folds"], 0);
        assert!(r["landmark_error_max"].as_f64().unwrap() < 1e-9);
        // Curves are the sphere's.
        let curves = [CurvePair {
            source: vec![0, 1],
            target: vec![0, 1],
        }];
        let err = register_meshes(
            &RegisterInput {
                curves: &curves,
                ..input
            },
            &options,
            |_| true,
        )
        .unwrap_err();
        assert!(err.to_string().contains("curves"), "{err}");
    }
}
