//! Conformal equivalence of triangle meshes (CETM, discrete Yamabe flow) by Newton's method on
//! its convex energy, with intrinsic Delaunay Ptolemy flips.
//!
//! Metric: `l~_ij = e^{(u_i + u_j)/2} l_ij`, `lambda~_ij = 2 log l~_ij` (Springborn, Schroder,
//! Pinkall 2008, equation 1; Luo 2004). Energy, over the faces `t = ijk` of the current
//! triangulation with angles `alpha` of the scaled metric (SSP 2008, equation 9, written for
//! a gradient without the factor 1/2):
//!
//! `E(u) = sum_i Theta_i u_i + sum_t [ sum_m (alpha_m lambda~_m + 2 L(alpha_m)) - pi (u_i + u_j
//! + u_k) ] - pi sum_e lambda_e`,
//!
//! `L` Milnor's Lobachevsky function, `Theta_i` the target angle sum (`2 pi - K~_i` inside,
//! `pi - kappa~_i` on the boundary), `lambda_e = 2 log l_e` the unscaled lengths of the current
//! triangulation. Since `dF/dlambda_m = alpha_m / 2` for `F = sum (alpha lambda/2 + L(alpha))`
//! (the sine law makes the Lobachevsky terms cancel the angle variations), `dE/du_i = Theta_i -
//! sum of the angles at i`; its Hessian is the cotan Laplacian of the scaled metric,
//! `d^2E/du_i du_j = -(cot a_ij + cot b_ij) / 2` (DESIGN section 4's `L`; SSP 2008, equation 11).
//! The last term makes `E` the same on every Delaunay triangulation of the scaled metric: on an
//! inscribed diamond the two triangulations' face sums differ by `pi (lambda~_ij - lambda~_kl)`
//! minus the change of `pi sum u` over the faces, which is `pi (lambda_ij - lambda_kl)`, and the
//! Ptolemy flip changes `-pi sum_e lambda_e` by exactly the opposite. So `E` is one convex
//! function of `u` on the whole space, continuously differentiable across flips (Gillespie,
//! Springborn, Crane 2021, theorem 3.4 and section 4), and Newton's method with a line search on
//! `E` converges from any start.
//!
//! After every trial step the triangulation is flipped to intrinsic Delaunay for the scaled
//! metric with Ptolemy flips acting on the unscaled lengths (which commute with the scaling),
//! so the final metric lives on the flipped triangulation. Without flips
//! ([`CetmOptions::flips`] false), a triangle that breaks the triangle inequality gets the angles
//! `(pi, 0, 0)` (SSP 2008, section 3.2): the energy stays convex, but the result is then not a
//! valid metric on the fixed triangulation.

use super::lobachevsky::lobachevsky;
use super::FlowError;
use crate::circle_packing::angle_sums::{angle_defects, close_triangle};
use crate::newton::energy_state;
use crate::newton::{newton, EnergyNewton, EnergyProblem, NewtonOptions, NewtonStop};
use koebe_discrete::cotan_laplacian_from_lengths;
use koebe_discrete::intrinsic::triangle::euclidean_angles_extended;
use koebe_discrete::intrinsic::{
    cut_triangulation, layout_flat, CutTriangulation, FlipKind, Geometry, IntrinsicTriangulation,
    SeamMotion,
};
use koebe_linalg::{try_submatrix, SparseMatrix};
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use std::f64::consts::PI;

/// What is prescribed at one vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VertexTarget {
    /// The target curvature: Gaussian curvature `K~ = 2 pi - angle sum` at an interior vertex,
    /// geodesic curvature `kappa~ = pi - angle sum` at a boundary vertex (radians).
    Curvature(f64),
    /// A fixed scale factor `u` (log of the length scaling); the curvature there is whatever
    /// results.
    ScaleFactor(f64),
}

/// Per-vertex targets of a CETM flow (#V).
#[derive(Clone, Debug, PartialEq)]
pub struct CetmTarget {
    /// One target per vertex.
    pub vertices: Vec<VertexTarget>,
}

impl CetmTarget {
    /// Prescribed curvature at every vertex (`k[i]`: Gaussian curvature inside, geodesic
    /// curvature on the boundary). Needs Gauss-Bonnet: `sum k = 2 pi chi`.
    pub fn curvatures(k: &[f64]) -> Self {
        Self {
            vertices: k.iter().map(|&k| VertexTarget::Curvature(k)).collect(),
        }
    }

    /// Flat inside (`K~ = 0`) with the scale factors of the boundary vertices fixed to
    /// `boundary_u[i]` (#V; entries at interior vertices are ignored). `boundary_u = 0` is the
    /// flattening with minimal area distortion (Springborn, Schroder, Pinkall 2008, section 5;
    /// Sawhney and Crane 2017). Fails with [`FlowError::CountMismatch`].
    pub fn flat_with_boundary_scale(
        tri: &IntrinsicTriangulation,
        boundary_u: &[f64],
    ) -> Result<Self, FlowError> {
        let zero = vec![0.0; tri.vertex_count()];
        Self::with_boundary_scale(tri, &zero, boundary_u)
    }

    /// Interior curvature `interior_k[i]` at interior vertices and fixed scale factors
    /// `boundary_u[i]` at boundary vertices (both #V, the other entries ignored). Fails with
    /// [`FlowError::CountMismatch`].
    pub fn with_boundary_scale(
        tri: &IntrinsicTriangulation,
        interior_k: &[f64],
        boundary_u: &[f64],
    ) -> Result<Self, FlowError> {
        let n = tri.vertex_count();
        for (what, a) in [
            ("interior curvatures", interior_k),
            ("boundary scale factors", boundary_u),
        ] {
            if a.len() != n {
                return Err(FlowError::CountMismatch {
                    what,
                    expected: n,
                    found: a.len(),
                });
            }
        }
        let b = tri.boundary_vertex_flags();
        Ok(Self {
            vertices: (0..n)
                .map(|i| {
                    if b[i] {
                        VertexTarget::ScaleFactor(boundary_u[i])
                    } else {
                        VertexTarget::Curvature(interior_k[i])
                    }
                })
                .collect(),
        })
    }

    /// Flat inside with prescribed boundary geodesic curvature `boundary_k[i]` at boundary
    /// vertices (#V, interior entries ignored); Gauss-Bonnet needs `sum = 2 pi chi` (2 pi for a
    /// disk). Fails with [`FlowError::CountMismatch`].
    pub fn flat_with_boundary_curvature(
        tri: &IntrinsicTriangulation,
        boundary_k: &[f64],
    ) -> Result<Self, FlowError> {
        let n = tri.vertex_count();
        if boundary_k.len() != n {
            return Err(FlowError::CountMismatch {
                what: "boundary curvatures",
                expected: n,
                found: boundary_k.len(),
            });
        }
        let b = tri.boundary_vertex_flags();
        Ok(Self::curvatures(
            &(0..n)
                .map(|i| if b[i] { boundary_k[i] } else { 0.0 })
                .collect::<Vec<_>>(),
        ))
    }

    /// Flat everywhere (`K~ = 0` at every vertex): the flat metric of a closed torus, one scale
    /// factor pinned.
    pub fn flat_closed(tri: &IntrinsicTriangulation) -> Self {
        Self::curvatures(&vec![0.0; tri.vertex_count()])
    }
}

/// Options of [`cetm`]. Defaults in brackets.
#[derive(Clone, Debug, PartialEq)]
pub struct CetmOptions {
    /// Stop when `max |K - K~|` over the vertices with a curvature target is below this
    /// [1e-10].
    pub tolerance: f64,
    /// Newton iterations at most [100].
    pub max_iterations: usize,
    /// Flip to intrinsic Delaunay with Ptolemy flips after every step [true].
    pub flips: bool,
    /// Armijo constant of the backtracking line search [1e-4].
    pub armijo: f64,
    /// Halvings of the step at most [60].
    pub max_backtracks: usize,
}

impl Default for CetmOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 100,
            flips: true,
            armijo: 1e-4,
            max_backtracks: 60,
        }
    }
}

impl CetmOptions {
    /// The driver's options for these, on the unknowns `free` (no iteration without one),
    /// reporting progress as `stage`.
    pub(crate) fn newton(&self, free: &[usize], stage: &'static str) -> NewtonOptions {
        let max_iterations = if free.is_empty() {
            0
        } else {
            self.max_iterations
        };
        NewtonOptions::new(self.tolerance, max_iterations, self.max_backtracks).reporting(stage)
    }

    /// These options with flips on or off.
    pub fn with_flips(mut self, flips: bool) -> Self {
        self.flips = flips;
        self
    }

    /// These options with another tolerance.
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
}

/// The result of a CETM flow: plain data, with how it ended.
#[derive(Clone, Debug, PartialEq)]
pub struct CetmResult {
    /// Scale factor of every vertex, #V (`l~ = e^{(u_i + u_j)/2} l` on the flipped
    /// triangulation).
    pub u: Vec<f64>,
    /// The final triangulation (flipped to intrinsic Delaunay when flips are on) carrying the
    /// final metric `l~` as its lengths.
    pub triangulation: IntrinsicTriangulation,
    /// The final lengths per face of `triangulation`, #F by 3 (`[f][c]` opposite corner `c`).
    pub lengths: Vec<[f64; 3]>,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
    /// Newton steps taken.
    pub iterations: usize,
    /// Ptolemy flips done in total (every line-search trial included).
    pub flips: usize,
    /// `max |K - K~|` over the vertices with a curvature target, radians (against the target as
    /// given, before the Gauss-Bonnet defect of at most 1e-9 is spread).
    pub curvature_residual: f64,
    /// The energy at the start and after every step.
    pub energy_history: Vec<f64>,
    /// The residual at the start and after every step.
    pub residual_history: Vec<f64>,
    /// Symbolic Cholesky factorizations (one per change of the Hessian's pattern).
    pub symbolic_factorizations: usize,
    /// Numeric Cholesky factorizations (one per Newton step).
    pub numeric_factorizations: usize,
    /// Faces of the final metric that break or just meet the triangle inequality (0 with
    /// flips; without flips a positive count means the flow left the space of valid metrics).
    pub degenerate_faces: usize,
    /// Smallest corner angle of the final metric, radians (0 for a degenerate face).
    pub min_angle: f64,
    /// Whether the final triangulation is intrinsic Delaunay (defect `<= 1e-10` on every
    /// interior edge).
    pub delaunay: bool,
}

/// CETM on the lengths of `tri`: finds `u` such that the metric `e^{(u_i+u_j)/2} l_ij` (on a
/// Delaunay retriangulation when flips are on) has the target curvatures; see the module
/// documentation for the energy and Newton's method.
///
/// Fails with [`FlowError::CountMismatch`] if the target is not #V long,
/// [`FlowError::InvalidTarget`] for a non-finite target, [`FlowError::GaussBonnet`] when no scale
/// factor is fixed and the curvatures do not sum to `2 pi chi` within `1e-9`,
/// [`FlowError::LineSearch`] if no step decreases the energy, [`FlowError::Linalg`] if the
/// Hessian cannot be factored and [`FlowError::Intrinsic`] for a failed flip. A run that stops
/// at [`CetmOptions::max_iterations`] is not an error: [`CetmResult::converged`] says so.
pub fn cetm(
    tri: &IntrinsicTriangulation,
    target: &CetmTarget,
    options: &CetmOptions,
) -> Result<CetmResult, FlowError> {
    let valid = options.tolerance > 0.0 && options.armijo > 0.0 && options.armijo < 0.5;
    if !valid {
        return Err(FlowError::InvalidArgument(format!(
            "tolerance {} must be positive and the Armijo constant {} in (0, 1/2)",
            options.tolerance, options.armijo
        )));
    }
    let mut problem = CetmProblem::new(tri, target, options.flips)?;
    let free = problem.free.clone();
    let u = problem.initial_u();
    let ev = problem.evaluate(&u)?;
    let newton_options = options.newton(&free, "cetm newton");
    let mut flow = EnergyNewton::new(&mut problem, &free, options.armijo);
    let run = newton(&mut flow, u, ev, &free, &newton_options)?;
    let (u, ev, report) = (run.x, run.state, run.report);
    if report.stop == Some(NewtonStop::NoDecrease) {
        return Err(FlowError::LineSearch {
            iteration: report.iterations,
            residual: problem.residual(&ev),
        });
    }
    let iterations = report.iterations;
    let (energy_history, residual_history) = (report.energy_history, report.residual_history);
    let (symbolic, numeric) = (
        report.factorizations.symbolic,
        report.factorizations.numeric,
    );
    let residual = problem.residual(&ev);
    let mut triangulation = problem.tri.clone();
    let scaled = triangulation.scaled_lengths(&u, Geometry::Euclidean)?;
    triangulation.set_edge_lengths(&scaled)?;
    let min_angle = ev
        .angles
        .iter()
        .flatten()
        .fold(f64::INFINITY, |m, &a| m.min(a));
    let delaunay = triangulation
        .is_delaunay(Geometry::Euclidean, 1e-10)
        .unwrap_or(false);
    Ok(CetmResult {
        u,
        lengths: triangulation.face_lengths(),
        triangulation,
        converged: residual < options.tolerance,
        iterations,
        flips: problem.flips,
        curvature_residual: residual,
        energy_history,
        residual_history,
        symbolic_factorizations: symbolic,
        numeric_factorizations: numeric,
        degenerate_faces: ev.degenerate_faces,
        min_angle,
        delaunay,
    })
}

/// [`cetm`] on the 3D edge lengths of `mesh`. Fails like [`cetm`] and with
/// [`FlowError::Intrinsic`] if `mesh` is not a consistently oriented manifold.
pub fn cetm_mesh(
    mesh: &TriMesh,
    target: &CetmTarget,
    options: &CetmOptions,
) -> Result<CetmResult, FlowError> {
    let tri = IntrinsicTriangulation::from_mesh(mesh)?;
    cetm(&tri, target, options)
}

/// [`cetm`]'s Newton iteration ([`EnergyNewton`]): the Hessian on the free scale factors.
impl EnergyProblem for CetmProblem {
    type State = Evaluation;
    type Error = FlowError;

    fn evaluate(&mut self, u: &[f64]) -> Result<Evaluation, FlowError> {
        CetmProblem::evaluate(self, u)
    }

    fn residual(&self, ev: &Evaluation) -> f64 {
        CetmProblem::residual(self, ev)
    }

    fn free_hessian(&self, ev: &Evaluation) -> Result<SparseMatrix, FlowError> {
        Ok(try_submatrix(
            &self.hessian_of(ev)?,
            &self.free,
            &self.free,
        )?)
    }
}

energy_state!(Evaluation);

/// The CETM energy, its gradient and Hessian on a triangulation that is flipped along (the
/// building block of [`cetm`], public for checks and for callers with their own iteration).
#[derive(Clone, Debug)]
pub struct CetmProblem {
    tri: IntrinsicTriangulation,
    /// Target angle sum per vertex (0 where the scale factor is fixed).
    theta: Vec<f64>,
    /// The target angle sums as given (before spreading the Gauss-Bonnet defect).
    theta_given: Vec<f64>,
    has_curvature: Vec<bool>,
    fixed_u: Vec<Option<f64>>,
    free: Vec<usize>,
    flip: bool,
    flips: usize,
}

/// Per face: scaled lengths, angles, energy term, its magnitude, degenerate.
type FaceTerms = ([f64; 3], [f64; 3], f64, f64, bool);

/// The energy and gradient at one `u`, with what the Hessian needs.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// `E(u)`.
    pub energy: f64,
    /// `dE/du = Theta - angle sums`, #V (0 at fixed vertices).
    pub gradient: Vec<f64>,
    /// Corner angles of the scaled metric, #F by 3 (the largest of each face set to `pi`
    /// minus the other two).
    pub angles: Vec<[f64; 3]>,
    /// Scaled lengths per face, #F by 3.
    pub face_lengths: Vec<[f64; 3]>,
    /// Faces of the scaled metric that break or meet the triangle inequality.
    pub degenerate_faces: usize,
    /// A bound on the round-off of `energy`.
    pub roundoff: f64,
}

impl CetmProblem {
    /// Sets up the flow on a copy of `tri`. Pins vertex 0 (`u = 0`) when no scale factor is
    /// fixed, after checking Gauss-Bonnet and spreading its defect (at most `1e-9`) evenly over
    /// the vertices. Fails like [`cetm`].
    pub fn new(
        tri: &IntrinsicTriangulation,
        target: &CetmTarget,
        flip: bool,
    ) -> Result<Self, FlowError> {
        let n = tri.vertex_count();
        if target.vertices.len() != n {
            return Err(FlowError::CountMismatch {
                what: "vertex targets",
                expected: n,
                found: target.vertices.len(),
            });
        }
        let boundary = tri.boundary_vertex_flags();
        let mut theta = vec![0.0; n];
        let mut has_curvature = vec![false; n];
        let mut fixed_u = vec![None; n];
        let mut k_sum = 0.0;
        for (v, t) in target.vertices.iter().enumerate() {
            match *t {
                VertexTarget::Curvature(k) => {
                    if !k.is_finite() {
                        return Err(FlowError::InvalidTarget {
                            vertex: v,
                            reason: format!("curvature {k} is not finite"),
                        });
                    }
                    theta[v] = if boundary[v] { PI - k } else { 2.0 * PI - k };
                    has_curvature[v] = true;
                    k_sum += k;
                }
                VertexTarget::ScaleFactor(s) => {
                    if !s.is_finite() {
                        return Err(FlowError::InvalidTarget {
                            vertex: v,
                            reason: format!("scale factor {s} is not finite"),
                        });
                    }
                    fixed_u[v] = Some(s);
                }
            }
        }
        let theta_given = theta.clone();
        if fixed_u.iter().all(Option::is_none) && n > 0 {
            let chi = tri.euler_characteristic();
            let expected = 2.0 * PI * chi as f64;
            let defect = k_sum - expected;
            if defect.abs() > 1e-9 {
                return Err(FlowError::GaussBonnet {
                    sum: k_sum,
                    expected,
                    euler_characteristic: chi,
                });
            }
            // K~ -= defect / n, i.e. Theta += defect / n.
            for t in theta.iter_mut() {
                *t += defect / n as f64;
            }
            fixed_u[0] = Some(0.0);
        }
        let free = (0..n).filter(|&v| fixed_u[v].is_none()).collect();
        Ok(Self {
            tri: tri.clone(),
            theta,
            theta_given,
            has_curvature,
            fixed_u,
            free,
            flip,
            flips: 0,
        })
    }

    /// The starting point: the fixed scale factors, 0 elsewhere.
    pub fn initial_u(&self) -> Vec<f64> {
        self.fixed_u.iter().map(|x| x.unwrap_or(0.0)).collect()
    }

    /// The vertices whose scale factor is free, in increasing order.
    pub fn free_vertices(&self) -> &[usize] {
        &self.free
    }

    /// The current triangulation (unscaled lengths; flipped by the evaluations so far).
    pub fn triangulation(&self) -> &IntrinsicTriangulation {
        &self.tri
    }

    /// Ptolemy flips done by the evaluations so far.
    pub fn flips(&self) -> usize {
        self.flips
    }

    /// Energy and gradient at `u` (#V): flips to Delaunay for the scaled metric first (when
    /// flips are on), then sums the module documentation's energy face by face (in parallel,
    /// summed in face order). Fails with [`FlowError::CountMismatch`] or a flip failure.
    pub fn evaluate(&mut self, u: &[f64]) -> Result<Evaluation, FlowError> {
        let n = self.tri.vertex_count();
        if u.len() != n {
            return Err(FlowError::CountMismatch {
                what: "scale factors",
                expected: n,
                found: u.len(),
            });
        }
        if self.flip {
            self.flips += self.tri.flip_to_delaunay_conformal(FlipKind::Ptolemy, u)?;
        }
        let tri = &self.tri;
        let base = tri.face_lengths();
        let faces: Vec<FaceTerms> = base
            .par_iter()
            .zip(tri.triangles().par_iter())
            .map(|(lb, t)| {
                let us = t.map(|v| u[v as usize]);
                let ls =
                    [0, 1, 2].map(|c| lb[c] * (0.5 * (us[(c + 1) % 3] + us[(c + 2) % 3])).exp());
                let (angles, degenerate) = match euclidean_angles_extended(ls) {
                    Some(a) => (a, a.iter().any(|&x| x == 0.0 || x == PI)),
                    None => ([f64::NAN; 3], true),
                };
                let mut term = -PI * (us[0] + us[1] + us[2]);
                let mut size = term.abs();
                for c in 0..3 {
                    let x = angles[c] * 2.0 * ls[c].ln() + 2.0 * lobachevsky(angles[c]);
                    term += x;
                    size += x.abs();
                }
                (ls, angles, term, size, degenerate)
            })
            .collect();
        let mut energy = 0.0;
        let mut size = 0.0;
        for f in &faces {
            energy += f.2;
            size += f.3;
        }
        for e in 0..tri.edge_count() {
            let x = PI * 2.0 * tri.edge_lengths()[e].ln();
            energy -= x;
            size += x.abs();
        }
        for ((uv, theta), fixed) in u.iter().zip(&self.theta).zip(&self.fixed_u) {
            if fixed.is_none() {
                energy += theta * uv;
                size += (theta * uv).abs();
            }
        }
        // Angles closed to a sum of pi per face and summed with compensation, so that the
        // round-off of the other vertices does not pile up at a pinned one.
        let angles: Vec<[f64; 3]> = faces
            .iter()
            .map(|f| if f.4 { f.1 } else { close_triangle(f.1) })
            .collect();
        let defects = angle_defects(&self.theta, tri.triangles(), &angles);
        let gradient = (0..n)
            .map(|v| {
                if self.fixed_u[v].is_none() {
                    defects[v]
                } else {
                    0.0
                }
            })
            .collect();
        let fcount = faces.len() as f64;
        Ok(Evaluation {
            energy,
            gradient,
            degenerate_faces: faces.iter().filter(|f| f.4).count(),
            face_lengths: faces.iter().map(|f| f.0).collect(),
            angles,
            roundoff: 8.0 * f64::EPSILON * size * (1.0 + fcount.sqrt()),
        })
    }

    /// The Hessian of the energy at the point of `ev` (which must be the latest evaluation):
    /// the cotan Laplacian of the scaled metric on the current triangulation, #V by #V, with
    /// explicit zeros for degenerate faces.
    pub fn hessian_of(&self, ev: &Evaluation) -> Result<SparseMatrix, FlowError> {
        if ev.face_lengths.len() != self.tri.face_count() {
            return Err(FlowError::CountMismatch {
                what: "face length triples of the evaluation",
                expected: self.tri.face_count(),
                found: ev.face_lengths.len(),
            });
        }
        Ok(cotan_laplacian_from_lengths(
            self.tri.vertex_count(),
            self.tri.triangles(),
            &ev.face_lengths,
        ))
    }

    /// `max |Theta_given - angle sum|` over the vertices with a curvature target.
    pub fn residual(&self, ev: &Evaluation) -> f64 {
        let defects = angle_defects(&self.theta_given, self.tri.triangles(), &ev.angles);
        (0..self.theta.len())
            .filter(|&v| self.has_curvature[v])
            .map(|v| defects[v].abs())
            .fold(0.0, f64::max)
    }
}

/// A flat layout of a CETM result: the flipped triangulation cut to a disk, positions of its
/// vertices, and the seams' motions.
#[derive(Clone, Debug, PartialEq)]
pub struct FlatLayout {
    /// The cut triangulation (no cut for a disk; for a closed surface, every edge the layout
    /// did not cross).
    pub cut: CutTriangulation,
    /// Position of every vertex of `cut`, #V(cut) by 2.
    pub uv: Vec<[f64; 2]>,
    /// Largest distance between two corners of one cut vertex (round-off for a flat metric).
    pub seam_gap: f64,
    /// Motions across the seams of the layout (translations for a flat torus).
    pub seams: Vec<SeamMotion>,
    /// For a flat torus: the conformal modulus `tau` (reduced to `|Re tau| <= 1/2`,
    /// `|tau| >= 1`, `Im tau > 0`) from the two periods of the layout; `None` otherwise.
    pub tau: Option<[f64; 2]>,
}

impl CetmResult {
    /// Lays the final metric out in the plane (see `koebe_discrete::intrinsic::layout`). A disk
    /// is laid out uncut (one position per vertex); a closed surface, or a surface with boundary
    /// that is not a disk (a disk with holes), is cut along the interior edges that a spanning
    /// tree of the faces avoiding a spanning tree of the vertices does not cross (a tree-cotree
    /// decomposition; Eppstein 2003), which leaves a disk; for a torus `tau` is the ratio of the
    /// translations across the two remaining edges, reduced by `SL(2, Z)`.
    ///
    /// Fails with [`FlowError::Intrinsic`] if a face of the metric is not a triangle.
    pub fn flat_layout(&self) -> Result<FlatLayout, FlowError> {
        let tri = &self.triangulation;
        let ne = tri.edge_count();
        let closed = !tri.has_boundary();
        // Everything but a disk is cut: a disk with holes as much as a closed surface.
        let needs_cut = closed || tri.euler_characteristic() != 1;
        let tree = if needs_cut {
            vertex_spanning_tree(tri)
        } else {
            vec![false; ne]
        };
        let layout = layout_flat(tri, Some(&tree))?;
        let seams = layout.seam_motions(tri);
        let cut_flags: Vec<bool> = if needs_cut {
            (0..ne)
                .map(|e| !layout.tree_edge[e] && !tri.is_boundary_edge(e))
                .collect()
        } else {
            vec![false; ne]
        };
        let cut = cut_triangulation(tri, &cut_flags)?;
        let (uv, seam_gap) = layout.vertex_positions(&cut)?;
        let tau = if closed && tri.euler_characteristic() == 0 {
            let periods: Vec<[f64; 2]> = seams
                .iter()
                .filter(|m| !tree[m.edge])
                .map(|m| koebe_discrete::mobius::point(m.motion.m[1]))
                .collect();
            match periods.as_slice() {
                [a, b] => reduce_tau(*a, *b),
                _ => None,
            }
        } else {
            None
        };
        Ok(FlatLayout {
            cut,
            uv,
            seam_gap,
            seams,
            tau,
        })
    }
}

/// Per vertex of `tri`, its neighbours along edges as `(neighbour, edge)`; loops left out.
pub(crate) fn edge_adjacency(tri: &IntrinsicTriangulation) -> Vec<Vec<(usize, usize)>> {
    let mut adjacency: Vec<Vec<(usize, usize)>> = vec![Vec::new(); tri.vertex_count()];
    for e in 0..tri.edge_count() {
        let [a, b] = tri.edge_vertices(e);
        if a != b {
            adjacency[a].push((b, e));
            adjacency[b].push((a, e));
        }
    }
    adjacency
}

/// A breadth-first spanning tree of the vertices over the edges of `tri`, as flags per edge.
pub(crate) fn vertex_spanning_tree(tri: &IntrinsicTriangulation) -> Vec<bool> {
    let (nv, ne) = (tri.vertex_count(), tri.edge_count());
    let adjacency = edge_adjacency(tri);
    let mut seen = vec![false; nv];
    let mut tree = vec![false; ne];
    for root in 0..nv {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut queue = std::collections::VecDeque::from([root]);
        while let Some(v) = queue.pop_front() {
            for &(w, e) in &adjacency[v] {
                if !seen[w] {
                    seen[w] = true;
                    tree[e] = true;
                    queue.push_back(w);
                }
            }
        }
    }
    tree
}

/// `tau = b / a` for lattice periods `a`, `b`, with `Im tau > 0`, reduced by `SL(2, Z)` to the
/// standard fundamental region. `None` for parallel periods.
pub(crate) fn reduce_tau(a: [f64; 2], b: [f64; 2]) -> Option<[f64; 2]> {
    let div = |x: [f64; 2], y: [f64; 2]| {
        let d = y[0] * y[0] + y[1] * y[1];
        [
            (x[0] * y[0] + x[1] * y[1]) / d,
            (x[1] * y[0] - x[0] * y[1]) / d,
        ]
    };
    let mut tau = div(b, a);
    if !(tau[1].is_finite() && tau[1].abs() > 1e-12) {
        return None;
    }
    if tau[1] < 0.0 {
        tau = [-tau[0], -tau[1]];
    }
    for _ in 0..200 {
        tau[0] -= tau[0].round();
        let r2 = tau[0] * tau[0] + tau[1] * tau[1];
        if r2 < 1.0 - 1e-12 {
            tau = [-tau[0] / r2, tau[1] / r2];
        } else {
            break;
        }
    }
    Some(tau)
}
