//! Errors of the conformal maps, naming the element at fault.

use koebe_discrete::delaunay::DelaunayError;
use koebe_discrete::forms::FormError;
use koebe_discrete::intrinsic::IntrinsicError;
use koebe_discrete::DiscreteError;
use koebe_linalg::LinalgError;
use koebe_mesh::topology::Topology;
use koebe_mesh::{MeshError, SurfaceKind};
use thiserror::Error;

/// What went wrong in a map or a measure.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ConformalError {
    /// The mesh does not have the topology the map needs, e.g. "disk map needs a connected
    /// orientable manifold of genus 0 with one boundary loop; this mesh has genus 1, 2 boundary
    /// loops, 1 component: it is a genus-1 surface with 2 boundary loops, which no map of Koebe
    /// takes as it is"; the kind of surface, when known, names the command that fits it.
    #[error("{map} needs {needs}; this mesh has {found}{}", hint(kind))]
    Topology {
        /// The map that was asked for ("disk map").
        map: &'static str,
        /// What it needs ("a connected orientable manifold of genus 0 with one boundary loop").
        needs: &'static str,
        /// What the mesh has, as [`koebe_mesh::topology::Topology::describe`] says it.
        found: String,
        /// What kind of surface the input is (`None` for a structure built inside a map, such as
        /// a cut mesh).
        kind: Option<SurfaceKind>,
    },
    /// A vertex coordinate that is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFiniteVertex {
        /// Index of the vertex.
        vertex: usize,
    },
    /// A triangle of zero area (its cotangent weights are undefined); the message names the
    /// command that repairs such a mesh.
    #[error(
        "face {face} has zero area (`koebe repair` welds coincident vertices and drops zero-area faces)"
    )]
    DegenerateFace {
        /// Index of the face.
        face: usize,
    },
    /// An array whose length does not fit the mesh.
    #[error("expected {expected} {what}, found {found}")]
    CountMismatch {
        /// What the array holds.
        what: &'static str,
        /// The length the mesh requires.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A vertex index that is out of range or does not satisfy what the argument needs.
    #[error("vertex {vertex} cannot be used as {role}: {reason}")]
    InvalidVertex {
        /// Index of the vertex.
        vertex: usize,
        /// What the vertex was given for ("pinned vertex", "polygon corner").
        role: &'static str,
        /// Why it cannot be used.
        reason: String,
    },
    /// An argument that is not valid for the map, with the reason.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// The planar image of a boundary loop (a hole of a circle domain) cannot be filled with
    /// triangles: a nearly closed hole can fold in the layout that closes it.
    #[error("the planar image of boundary loop {hole} cannot be filled: {problem}")]
    UnfillableHole {
        /// The boundary loop.
        hole: usize,
        /// What is wrong with its image.
        problem: FillProblem,
    },
    /// The Hessian of the optimal transport energy (Gu, Luo, Sun, Yau 2016) cannot be factored:
    /// the cells of the power diagram are not connected through shared edges.
    #[error("the transport Hessian is singular ({source}): the power diagram's adjacency is not connected")]
    SingularTransportHessian {
        /// The factorization's failure.
        source: LinalgError,
    },
    /// Prescribed boundary curvatures that violate Gauss-Bonnet for a disk.
    #[error(
        "prescribed boundary curvatures sum to {sum} rad; a flat disk needs 2 pi (6.283185307179586)"
    )]
    GaussBonnet {
        /// The sum of the prescribed exterior angles, radians.
        sum: f64,
    },
    /// Target curvatures that no metric in the background geometry can have, by Gauss-Bonnet:
    /// a closed Euclidean surface (or one whose every vertex has a target) needs
    /// `sum K = 2 pi chi`, a hyperbolic one `sum K > 2 pi chi` (the excess is its area).
    #[error("target curvatures sum to {total} rad; {background} needs {relation} {expected} (2 pi chi, Gauss-Bonnet)")]
    GaussBonnetTarget {
        /// The sum of the target curvatures, radians.
        total: f64,
        /// `2 pi chi`, radians.
        expected: f64,
        /// The background geometry ("a Euclidean metric", "a hyperbolic metric").
        background: &'static str,
        /// How the sum must compare with `expected` ("exactly", "more than").
        relation: &'static str,
    },
    /// A solve produced a non-finite value at a vertex.
    #[error("{method}: the solve produced a non-finite coordinate at vertex {vertex}")]
    NonFiniteResult {
        /// The map that was computed.
        method: &'static str,
        /// The first vertex with a NaN or infinite coordinate.
        vertex: usize,
    },
    /// A failure of the harmonic 1-form machinery of `koebe-discrete` other than a mesh,
    /// operator, linear algebra or count failure (which keep their own variants): a singular
    /// wedge-product system, a non-finite form value.
    #[error("harmonic forms: {0}")]
    Form(FormError),
    /// An intrinsic triangulation failure (a flip, a layout, an invalid triangle).
    #[error("intrinsic triangulation: {0}")]
    Intrinsic(#[from] IntrinsicError),
    /// A linear algebra failure (factorization of a matrix that is not positive definite, ...).
    #[error("linear algebra: {0}")]
    Linalg(#[from] LinalgError),
    /// An operator failure reported by `koebe-discrete` (other than a zero-area face, which
    /// converts to [`ConformalError::DegenerateFace`] and its advice).
    #[error("operator: {0}")]
    Discrete(DiscreteError),
    /// A mesh failure reported by `koebe-mesh`.
    #[error("mesh: {0}")]
    Mesh(#[from] MeshError),
}

impl From<DiscreteError> for ConformalError {
    /// A zero-area face as [`ConformalError::DegenerateFace`] (whose message names the command
    /// that repairs the mesh), anything else as [`ConformalError::Discrete`].
    fn from(e: DiscreteError) -> Self {
        match e {
            DiscreteError::DegenerateFace { face, .. } => Self::DegenerateFace { face },
            other => Self::Discrete(other),
        }
    }
}

impl From<FormError> for ConformalError {
    /// The mesh, operator, linear algebra and count failures of the forms as this enum's own
    /// variants (matchable as from any other map), the others as [`ConformalError::Form`].
    fn from(e: FormError) -> Self {
        match e {
            FormError::Mesh(m) => Self::Mesh(m),
            FormError::Discrete(d) => Self::from(d),
            FormError::Linalg(l) => Self::Linalg(l),
            FormError::CountMismatch {
                what,
                expected,
                found,
            } => Self::CountMismatch {
                what,
                expected,
                found,
            },
            other => Self::Form(other),
        }
    }
}

/// Why the planar image of a hole cannot be filled ([`ConformalError::UnfillableHole`]).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FillProblem {
    /// The loop does not run clockwise (the surface would lie inside the hole), or has fewer
    /// than three vertices.
    #[error("it does not run clockwise around a hole")]
    NotClockwise,
    /// The constrained Delaunay triangulation of the loop failed.
    #[error("{}", triangulation_problem(.0))]
    Triangulation(DelaunayError),
    /// A vertex of the loop is missing from the triangulation.
    #[error("a vertex of it is not on the fill")]
    LostVertex,
    /// A triangle of the fill has no positive area.
    #[error("a fill triangle is degenerate")]
    DegenerateTriangle,
}

/// The triangulation's failure in the words of a hole's loop.
fn triangulation_problem(e: &DelaunayError) -> String {
    match e {
        DelaunayError::DuplicatePoint { .. } => "two of its vertices coincide".to_string(),
        DelaunayError::SelfIntersectingLoop { .. } => "it intersects itself".to_string(),
        other => other.to_string(),
    }
}

/// ": it is a closed genus-0 surface, try `koebe sphere`" for a known kind, nothing otherwise.
fn hint(kind: &Option<SurfaceKind>) -> String {
    kind.map(|k| format!(": {}", k.hint())).unwrap_or_default()
}

impl ConformalError {
    /// The topology gate's failure for the input surface of the map named `map`, which needs
    /// `needs` and got a surface with `topology`: the message says what it has, what kind of
    /// surface that is and which command fits it.
    pub fn wrong_topology(map: &'static str, needs: &'static str, topology: &Topology) -> Self {
        Self::Topology {
            map,
            needs,
            found: topology.describe(),
            kind: Some(SurfaceKind::of(topology)),
        }
    }

    /// A structure built inside a map (a cut mesh, a packing pattern) without the topology the
    /// next step needs; `found` says what it has.
    pub fn internal_topology(map: &'static str, needs: &'static str, found: String) -> Self {
        Self::Topology {
            map,
            needs,
            found,
            kind: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_discrete::intrinsic::IntrinsicTriangulation;

    #[test]
    fn form_and_intrinsic_failures_keep_their_type() {
        let singular = FormError::SingularWedge {
            count: 2,
            pivot: 0.0,
        };
        let e = ConformalError::from(singular.clone());
        assert_eq!(e, ConformalError::Form(singular));
        assert!(e.to_string().starts_with("harmonic forms: "), "{e}");
        // The failures the other maps report through their own variants keep them.
        let count = FormError::CountMismatch {
            what: "edge values",
            expected: 3,
            found: 2,
        };
        assert!(matches!(
            ConformalError::from(count),
            ConformalError::CountMismatch { expected: 3, .. }
        ));
        let bad = IntrinsicTriangulation::from_face_lengths(3, &[[0, 1, 2]], &[[-1.0, 1.0, 1.0]])
            .unwrap_err();
        let e: ConformalError = bad.clone().into();
        assert_eq!(e, ConformalError::Intrinsic(bad));
    }

    #[test]
    fn a_zero_area_face_from_an_operator_names_the_repair() {
        let zero = DiscreteError::DegenerateFace { face: 7, area: 0.0 };
        let e = ConformalError::from(zero.clone());
        assert_eq!(e, ConformalError::DegenerateFace { face: 7 });
        assert!(e.to_string().contains("`koebe repair`"), "{e}");
        // Through the forms too.
        let e = ConformalError::from(FormError::Discrete(zero));
        assert_eq!(e, ConformalError::DegenerateFace { face: 7 });
    }
}
