//! Conformal maps of closed genus-0 surfaces onto the unit sphere.
//!
//! The pipeline of [`spherical_conformal_map`]:
//!
//! 1. [`linear_sphere_map`]: a linear map in the spirit of Choi, Lam and Lui, "FLASH: Fast landmark
//!    aligned spherical harmonic parameterization for genus-0 closed brain surfaces" (SIAM J.
//!    Imaging Sci. 2015): puncture the most regular triangle, solve a cotan Laplace problem with its
//!    three vertices pinned to an equilateral triangle, lift by inverse stereographic projection, then
//!    repeat the solve in the chart of the opposite pole with a triangle there pinned at the positions
//!    the first solve gave it. Two sparse Cholesky factorizations.
//! 2. An optional refinement ([`SphereRefine`]): harmonic energy descent on the sphere
//!    ([`refine_conformal`]) or, after it, a direct minimization of the corner angle errors of the
//!    chordal triangles ([`refine_angles`]). Both are Riemannian L-BFGS on the product of spheres with a
//!    sparse preconditioner that is factored once, a backtracking line search that rejects every step
//!    that would flip a face, and the area centroid held at the origin.
//! 3. Mobius normalization ([`mobius`]): the Mobius transformation that puts the area-weighted
//!    centroid at the origin (Baden, Crane and Kazhdan, "Mobius registration", SGP 2018), optionally
//!    followed by the Mobius transformation that best fits landmark vertices to target points.
//!
//! Positions are unit vectors; faces are counter-clockwise seen from outside the sphere, like the
//! input. A face is *flipped* when its chordal triangle faces inward, `det[x_i, x_j, x_k] <= 0`
//! (DESIGN section 5).

// `!(x > 0.0)` is meant: a NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod fold_repair;
mod linear;
pub mod mobius;
mod refine;
mod refine_angles;
mod refine_conformal;

pub use fold_repair::{bad_sphere_faces, repair_sphere_folds};
pub use linear::{linear_sphere_map, LinearSphereMap};
pub use mobius::{
    center_by_area, fit_mobius_to_landmarks, CenteringReport, LandmarkFit, SphereMobius,
};
pub use refine::{RefineReport, RefineSettings};
pub use refine_angles::{angle_energy, refine_angles, refine_angles_with, AnglePenalty};
pub use refine_conformal::{dirichlet_energy, refine_conformal};

use crate::error::ConformalError;
use crate::topology_check::{check_geometry, require_topology};
use koebe_mesh::geometry::{cross, dot, face_areas, norm};
use koebe_mesh::topology::TopologyRequirement;
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which refinement follows the linear map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SphereRefine {
    /// The linear map only (two Cholesky factorizations).
    None,
    /// Harmonic energy descent on the sphere with the cotan weights of the input mesh
    /// ([`refine_conformal`]); the default.
    #[default]
    Conformal,
    /// Smoothed absolute corner angle errors of the chordal triangles ([`refine_angles`]),
    /// started from the conformal refinement (the reported iterations are the sum of both).
    Angles,
}

/// How the Mobius freedom of the map is fixed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SphereCenter {
    /// Put the centroid of the input's vertex areas, carried to the sphere, at the origin
    /// ([`center_by_area`]); the default.
    #[default]
    Area,
    /// Leave the map as the linear solve placed it (the refinements still keep whatever centroid
    /// they start from, to first order).
    None,
}

/// A vertex whose image should land at a given point of the sphere.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SphereLandmark {
    /// Index of the vertex in the input mesh.
    pub vertex: u32,
    /// Where it should go: a point of the unit sphere (normalized before use; must be nonzero).
    pub target: [f64; 3],
}

/// Options of [`spherical_conformal_map`]. `Default`: conformal refinement, area centering, no
/// landmarks, the stopping rules of [`RefineSettings::default`] for the conformal refinement and
/// of [`RefineSettings::angles`] for the angle refinement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SphereOptions {
    /// Refinement after the linear map.
    pub refine: SphereRefine,
    /// Normalization of the Mobius freedom.
    pub center: SphereCenter,
    /// Landmark vertices and their targets; with three or more, the Mobius transformation that best
    /// fits them (least squares of chordal distances) is applied last, after centering.
    pub landmarks: Vec<SphereLandmark>,
    /// Stopping rule and line search of the conformal refinement (also the first stage of
    /// [`SphereRefine::Angles`]).
    pub settings: RefineSettings,
    /// Stopping rule and line search of the angle refinement.
    pub angle_settings: RefineSettings,
}

impl Default for SphereOptions {
    fn default() -> Self {
        Self {
            refine: SphereRefine::default(),
            center: SphereCenter::default(),
            landmarks: Vec::new(),
            settings: RefineSettings::default(),
            angle_settings: RefineSettings::angles(),
        }
    }
}

impl SphereOptions {
    /// The default options.
    pub fn new() -> Self {
        Self::default()
    }
    /// Sets the refinement.
    pub fn with_refine(mut self, refine: SphereRefine) -> Self {
        self.refine = refine;
        self
    }
    /// Sets the centering.
    pub fn with_center(mut self, center: SphereCenter) -> Self {
        self.center = center;
        self
    }
    /// Sets the landmarks.
    pub fn with_landmarks(mut self, landmarks: Vec<SphereLandmark>) -> Self {
        self.landmarks = landmarks;
        self
    }
    /// Sets the iteration cap of both refinements.
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.settings.max_iterations = max_iterations;
        self.angle_settings.max_iterations = max_iterations;
        self
    }
    /// Sets the relative energy decrease per step below which both refinements may stop
    /// ([`RefineSettings::relative_tolerance`]).
    pub fn with_relative_tolerance(mut self, tolerance: f64) -> Self {
        self.settings.relative_tolerance = tolerance;
        self.angle_settings.relative_tolerance = tolerance;
        self
    }
}

/// A map of a closed genus-0 mesh onto the unit sphere, as plain data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SphereMap {
    /// Image of every vertex, #V unit vectors, in the vertex order of the input.
    pub positions: Vec<[f64; 3]>,
    /// The refinement that was run.
    pub refine: SphereRefine,
    /// Refinement iterations (accepted L-BFGS steps); 0 without refinement.
    pub iterations: usize,
    /// Whether the refinement met its stopping rule ([`RefineSettings`]) before the iteration cap;
    /// `true` without refinement.
    pub converged: bool,
    /// Refinement objective at the start and at the end (cotan Dirichlet energy for
    /// [`SphereRefine::Conformal`], sum of squared corner angle errors in rad^2 for
    /// [`SphereRefine::Angles`], at the start of its angle stage); both are the Dirichlet energy of
    /// the linear map without refinement.
    pub initial_energy: f64,
    /// See [`SphereMap::initial_energy`].
    pub final_energy: f64,
    /// Faces whose chordal triangle faces inward (`det[x_i, x_j, x_k] <= 0`).
    pub flipped_faces: usize,
    /// Norm of the centroid of the input's vertex areas carried to the sphere.
    pub centroid_norm: f64,
    /// Root mean square chordal distance between landmark images and targets, when landmarks were
    /// given.
    pub landmark_rms: Option<f64>,
    /// The two faces the linear map punctured (first solve, second solve).
    pub punctures: [usize; 2],
    /// What the fold repair did: the faces still inward or degenerate at the end, laid out again
    /// with the rest held ([`repair_sphere_folds`]); all zero when nothing was bad.
    pub fold_repair: crate::fold_repair::FoldRepair,
}

/// Conformal map of a closed genus-0 triangle mesh onto the unit sphere: the linear map
/// ([`linear_sphere_map`]), then area centering ([`center_by_area`]), the refinement chosen in
/// `options` ([`refine_conformal`] or [`refine_angles`], both keep the centroid), and landmark
/// alignment ([`fit_mobius_to_landmarks`]) when landmarks are given; faces still inward or
/// degenerate at the end are repaired ([`repair_sphere_folds`]).
///
/// `mesh`: #V positions, #F counter-clockwise triangles forming one closed, consistently oriented,
/// genus-0 manifold surface with no degenerate faces and every vertex used.
///
/// Fails with [`ConformalError::Topology`] ("sphere map needs a closed genus-0 surface; this mesh has
/// genus 2, 0 loops") for any other topology, with the mesh errors of [`check_sphere_topology`] for
/// non-manifold or inconsistently oriented input, [`ConformalError::NonFiniteVertex`],
/// [`ConformalError::DegenerateFace`], [`ConformalError::InvalidVertex`] for a landmark out of range
/// and [`ConformalError::InvalidArgument`] for fewer than three landmarks or a zero target.
pub fn spherical_conformal_map(
    mesh: &TriMesh,
    options: &SphereOptions,
) -> Result<SphereMap, ConformalError> {
    check_landmarks(mesh, &options.landmarks)?;
    crate::progress::report("linear sphere map", 0.0);
    let linear = linear_sphere_map(mesh)?;
    crate::progress::report("linear sphere map", 1.0);
    let weights = vertex_areas(mesh);
    let mut positions = linear.positions;
    if options.center == SphereCenter::Area {
        center_by_area(&mut positions, &weights)?;
    }
    let report = match options.refine {
        SphereRefine::None => None,
        SphereRefine::Conformal => Some(refine_conformal(mesh, &mut positions, &options.settings)?),
        SphereRefine::Angles => {
            // The angle objective has poor local minima far from conformal; start it from the
            // harmonic map, which is close to its optimum.
            let first = refine_conformal(mesh, &mut positions, &options.settings)?;
            let mut second = refine_angles(mesh, &mut positions, &options.angle_settings)?;
            second.iterations += first.iterations;
            second.flip_rejections += first.flip_rejections;
            second.converged &= first.converged;
            Some(second)
        }
    };
    let landmark_rms = if options.landmarks.is_empty() {
        None
    } else {
        let sources: Vec<[f64; 3]> = options
            .landmarks
            .iter()
            .map(|l| positions[l.vertex as usize])
            .collect();
        let targets: Vec<[f64; 3]> = options.landmarks.iter().map(|l| l.target).collect();
        let fit = fit_mobius_to_landmarks(&sources, &targets)?;
        for x in positions.iter_mut() {
            *x = fit.mobius.apply(*x);
        }
        Some(fit.rms)
    };
    let (iterations, converged, initial_energy, final_energy) = match &report {
        Some(r) => (r.iterations, r.converged, r.initial_energy, r.final_energy),
        None => {
            let e = dirichlet_energy(mesh, &positions)?;
            (0, true, e, e)
        }
    };
    let fold_repair = repair_sphere_folds(mesh, &mut positions)?;
    Ok(SphereMap {
        fold_repair,
        flipped_faces: flipped_faces(mesh.triangles(), &positions),
        centroid_norm: norm(weighted_centroid(&positions, &weights)),
        positions,
        refine: options.refine,
        iterations,
        converged,
        initial_energy,
        final_energy,
        landmark_rms,
        punctures: linear.punctures,
    })
}

/// Checks that `mesh` is what a sphere map needs: finite coordinates, no zero-area face, every vertex
/// used, every edge shared by exactly two consistently oriented faces, one component, Euler
/// characteristic 2.
///
/// Fails with [`ConformalError::NonFiniteVertex`], [`ConformalError::DegenerateFace`] (also for a face
/// that repeats a vertex), [`ConformalError::InvalidVertex`] for an unused vertex,
/// [`ConformalError::Mesh`] with [`koebe_mesh::MeshError::NonManifoldEdge`] or
/// [`koebe_mesh::MeshError::InconsistentOrientation`], and [`ConformalError::Topology`] naming the
/// genus, boundary loop count (and component count when there are several) otherwise.
pub fn check_sphere_topology(mesh: &TriMesh) -> Result<(), ConformalError> {
    check_geometry(mesh)?;
    require_topology(
        mesh,
        &TopologyRequirement::sphere(),
        "sphere map",
        "a closed genus-0 surface",
    )?;
    Ok(())
}

fn check_landmarks(mesh: &TriMesh, landmarks: &[SphereLandmark]) -> Result<(), ConformalError> {
    if landmarks.is_empty() {
        return Ok(());
    }
    if landmarks.len() < 3 {
        return Err(ConformalError::InvalidArgument(format!(
            "landmark alignment needs at least 3 landmarks, {} given",
            landmarks.len()
        )));
    }
    for l in landmarks {
        if l.vertex as usize >= mesh.vertex_count() {
            return Err(ConformalError::InvalidVertex {
                vertex: l.vertex as usize,
                role: "landmark",
                reason: format!("the mesh has {} vertices", mesh.vertex_count()),
            });
        }
        let t = norm(l.target);
        if !(t.is_finite() && t > 0.0) {
            return Err(ConformalError::InvalidVertex {
                vertex: l.vertex as usize,
                role: "landmark",
                reason: "its target is zero or not finite".into(),
            });
        }
    }
    Ok(())
}

/// Barycentric vertex areas of the input mesh (a third of every incident face's area), #V. These
/// are the weights of the area centroid.
pub fn vertex_areas(mesh: &TriMesh) -> Vec<f64> {
    let areas = face_areas(mesh);
    let mut out = vec![0.0; mesh.vertex_count()];
    for (t, a) in mesh.triangles().iter().zip(&areas) {
        for &v in t {
            out[v as usize] += a / 3.0;
        }
    }
    out
}

/// `sum_i w_i x_i / sum_i w_i`; the origin when the weights sum to zero.
pub fn weighted_centroid(positions: &[[f64; 3]], weights: &[f64]) -> [f64; 3] {
    let mut c = [0.0; 3];
    let mut total = 0.0;
    for (x, &w) in positions.iter().zip(weights) {
        for k in 0..3 {
            c[k] += w * x[k];
        }
        total += w;
    }
    if total > 0.0 {
        c.map(|v| v / total)
    } else {
        [0.0; 3]
    }
}

/// Orientation of every chordal triangle against the outward direction, `det[x_i, x_j, x_k]`
/// (six times the signed volume of the tetrahedron with the origin), #F. Positive for a face that
/// faces outward.
pub fn face_orientations(triangles: &[[u32; 3]], positions: &[[f64; 3]]) -> Vec<f64> {
    triangles
        .par_iter()
        .map(|t| orientation(positions, t))
        .collect()
}

/// Number of faces whose chordal triangle faces inward or is degenerate (`det <= 0`).
pub fn flipped_faces(triangles: &[[u32; 3]], positions: &[[f64; 3]]) -> usize {
    face_orientations(triangles, positions)
        .iter()
        .filter(|&&d| !(d > 0.0))
        .count()
}

#[inline]
pub(crate) fn orientation(positions: &[[f64; 3]], t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|v| positions[v as usize]);
    dot(a, cross(b, c))
}

#[inline]
pub(crate) fn normalized(x: [f64; 3]) -> [f64; 3] {
    let n = norm(x);
    x.map(|v| v / n)
}
