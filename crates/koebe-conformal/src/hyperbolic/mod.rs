//! Hyperbolic uniformization of closed surfaces of genus g >= 2 (DESIGN section 4): the
//! hyperbolic metric of curvature -1 in the discrete conformal class of the mesh, its
//! fundamental polygon in the Poincare disk and the Fuchsian group that glues it.
//!
//! 1. [`yamabe`]: initial hyperbolic lengths `2 asinh(s l / 2)` from the Euclidean lengths `l`
//!    (discretely conformally equivalent to the Euclidean metric for any `s`, see
//!    [`yamabe::hyperbolic_lengths_from_euclidean`]; `s` makes the initial area roughly
//!    `4 pi (g - 1)`), then Newton's method for the conformal factors `u` with
//!    `sinh(l~/2) = e^{(u_i+u_j)/2} sinh(l/2)` and zero curvature at every vertex (Bobenko,
//!    Pinkall, Springborn 2015, section 6; Gu, Luo, Sun, Wu 2018).
//!    The flow keeps the triangulation Delaunay in the hyperbolic sense by hyperbolic Ptolemy
//!    flips (BPS section 6; [`HyperbolicOptions::flips`]); the final metric lives on the
//!    flipped triangulation, which is what is cut and laid out.
//! 2. [`polygon`]: the surface cut open to a disk along a tree-cotree cut graph chosen in the
//!    final metric for a compact polygon (greedy shortest dual loops from a central root face,
//!    after Erickson and Whittlesey 2005; `koebe_discrete::homology::{cut_graph, cut_along}`),
//!    and laid out in the Poincare disk face by face from that root face.
//! 3. The side pairings as SU(1, 1) matrices from the holonomy of the metric along dual paths
//!    (`holonomy`: frames of the faces composed in double-double arithmetic, not fitted to
//!    laid-out points near the rim), the generators moved the least onto their relation and
//!    rounded onto it; [`fuchsian`]: the `2 g` side generators
//!    (pairings of the cut edges off the primal tree) and their relation (the walk around the
//!    primal tree); then the relation brought to the canonical form
//!    `a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1` by the cut-and-paste normal form of surface
//!    words ([`fuchsian::canonical_basis`]), which gives the `2 g` generators of a canonical
//!    basis as words in the side generators.

mod cut;
pub mod fuchsian;
mod holonomy;
pub mod mobius;
pub mod polygon;
pub mod yamabe;

pub use fuchsian::{
    canonical_basis, commutator_product, is_product_of_commutators, CanonicalGenerator,
    FuchsianGenerator, Letter,
};
pub use mobius::DiskMobius;
pub use polygon::{layout_cut_mesh, polygon_sides, DiskLayout, PolygonSide};
pub use yamabe::{
    hyperbolic_angles, hyperbolic_lengths_from_euclidean, hyperbolic_triangle_area,
    HyperbolicYamabe, YamabeOptions, YamabeSolution,
};

use crate::error::ConformalError;
use crate::topology_check::check_geometry;
use fuchsian::canonical_word;
use koebe_discrete::homology::{edge_lengths, CutMesh};
use koebe_discrete::intrinsic::IntrinsicTriangulation;
use koebe_discrete::mobius::ExtendedMobius;
use koebe_mesh::connectivity::Halfedge;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::geometry::face_areas;
use koebe_mesh::topology::{require, Topology, TopologyRequirement};
use koebe_mesh::TriMesh;
use serde::Serialize;
use std::f64::consts::PI;

/// Options of [`hyperbolic_uniformization`].
#[derive(Clone, Debug, PartialEq)]
pub struct HyperbolicOptions {
    /// Newton stops when the largest vertex curvature `|K_i|` (radians) is below this; default
    /// `1e-10`.
    pub tolerance: f64,
    /// The largest number of Newton iterations; default 100.
    pub max_iterations: usize,
    /// The factor `s` of the initial hyperbolic lengths `2 asinh(s l / 2)`; `None` (default)
    /// picks `s = sqrt(4 pi (g - 1) / A)`, `A` the Euclidean area, so that the initial metric
    /// has about the target area. The result does not depend on it (only `u` shifts by
    /// `-log s`).
    pub length_scale: Option<f64>,
    /// Keep the triangulation Delaunay in the hyperbolic sense by hyperbolic Ptolemy flips at
    /// every evaluation of the flow ([`yamabe`] module documentation); default `true`. Without
    /// flips the input triangulation is kept, and the flow may end with triangles that break
    /// the triangle inequality ([`HyperbolicReport::degenerate_faces`]).
    pub flips: bool,
}

impl Default for HyperbolicOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 100,
            length_scale: None,
            flips: true,
        }
    }
}

impl HyperbolicOptions {
    /// The options with the curvature tolerance `tolerance`.
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The options with hyperbolic Delaunay flips on or off.
    pub fn with_flips(mut self, flips: bool) -> Self {
        self.flips = flips;
        self
    }

    /// The options with the initial length factor `scale`.
    pub fn with_length_scale(mut self, scale: f64) -> Self {
        self.length_scale = Some(scale);
        self
    }
}

/// The measures of a hyperbolic uniformization (DESIGN section 5).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HyperbolicReport {
    /// Genus `g` of the surface.
    pub genus: usize,
    /// Total hyperbolic area, the sum over faces of `pi` minus the angle sum.
    pub hyperbolic_area: f64,
    /// `|area - 4 pi (g - 1)| / (4 pi (g - 1))` (Gauss-Bonnet).
    pub area_gap: f64,
    /// `max_i |K_i|` of the final metric, radians.
    pub curvature_residual: f64,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
    /// Newton iterations.
    pub iterations: usize,
    /// Numeric Cholesky factorizations of the Hessian (one symbolic factorization shared).
    pub factorizations: usize,
    /// Hyperbolic Ptolemy flips of the triangulation during the flow (line-search trials
    /// included; 0 when the input is Delaunay throughout, or with flips off).
    pub flips: usize,
    /// Faces of the final metric that break or just meet the triangle inequality (0 for a
    /// valid hyperbolic metric; positive only without flips).
    pub degenerate_faces: usize,
    /// Whether the final triangulation is Delaunay for the final metric.
    pub delaunay: bool,
    /// The factor `s` of the initial lengths `2 asinh(s l / 2)`.
    pub length_scale: f64,
    /// Distance from the identity of the product of commutators
    /// `[A_1, B_1] ... [A_g, B_g]` (`[A, B] = A B A^-1 B^-1`) of the canonical generators
    /// [`HyperbolicMap::generators`]: `min(|M - I|_F, |M + I|_F)`, the Frobenius norm of the
    /// SU(1, 1) matrix, up to sign ([`DiskMobius::distance_to_identity`]).
    pub relation_error: f64,
    /// The same distance for the product of the side generators along
    /// [`HyperbolicMap::side_relation`] (the relation of the polygon with the primal tree
    /// contracted, before the normal form).
    pub side_relation_error: f64,
    /// [`HyperbolicReport::side_relation_error`] of the side pairings as the holonomy of the
    /// metric gives them, before they are moved onto the relation: what the vertex curvatures
    /// left by Newton (near 1e-15 each) amount to, carried around the polygon.
    pub holonomy_relation_error: f64,
    /// The largest relative change `|X|` (Frobenius norm, `G -> G (I + X)`) of a generator when
    /// the holonomy's side generators, then the canonical generators, are moved the least onto
    /// their relation (Gauss-Newton, minimum-norm).
    pub group_correction: f64,
    /// The largest distance to `+-I` of the product of the side pairings around a vertex of the
    /// cut graph (Poincare's vertex cycles of the uncontracted polygon).
    pub vertex_cycle_error: f64,
    /// The largest Euclidean distance in the disk between the image under a side's pairing of a
    /// cut vertex copy on the partner side and its twin on this side, over all sides.
    pub isometry_error: f64,
    /// The largest `|d(z_i, z_j) - l_ij|` over the laid-out faces' sides.
    pub layout_length_error: f64,
    /// Faces of the layout with clockwise or degenerate orientation.
    pub flipped_faces: usize,
    /// Whether [`HyperbolicMap::relation`] is a product of `g` commutators
    /// ([`is_product_of_commutators`]; true by construction of the normal form).
    pub canonical_relation: bool,
    /// `|trace| > 2` for a hyperbolic element; the smallest `|trace|` over the canonical
    /// generators.
    pub min_abs_trace: f64,
    /// The largest `| |a|^2 - |b|^2 - 1 |` over the canonical generators.
    pub determinant_error: f64,
}

/// A closed surface of genus `g >= 2` uniformized: its hyperbolic metric, its fundamental
/// polygon in the Poincare disk and the Fuchsian group.
#[derive(Clone, Debug, PartialEq)]
pub struct HyperbolicMap {
    /// The surface cut open to a disk along its tree-cotree cut graph.
    pub cut: CutMesh,
    /// Position of every vertex of `cut.mesh` in the Poincare disk, `[re, im]`: the fundamental
    /// polygon, triangulated by hyperbolic triangles (geodesic sides).
    pub positions: Vec<[f64; 2]>,
    /// Conformal factor per vertex of the input, #V: `sinh(l~/2) = e^{(u_i+u_j)/2} sinh(l/2)`.
    pub u: Vec<f64>,
    /// Initial hyperbolic lengths per edge (numbering of `HalfedgeMesh::new(mesh)`), #E.
    pub initial_lengths: Vec<f64>,
    /// Final hyperbolic lengths per edge of `triangulation`, #E (the same edge indices as
    /// `initial_lengths`; a flipped edge joins other vertices).
    pub lengths: Vec<f64>,
    /// The triangulation that carries the final metric: the input's, flipped to hyperbolic
    /// Delaunay when flips are on. Its faces, on the input's vertices, are the faces of `cut`.
    pub triangulation: IntrinsicTriangulation,
    /// The `2 g` generators of a canonical basis of the Fuchsian group, in the order
    /// `a_1, b_1, ..., a_g, b_g`, each with its word in `side_generators`: the word's product
    /// (in double-double), moved onto the canonical relation by at most
    /// [`HyperbolicReport::group_correction`] and rounded onto it (`holonomy` module).
    pub generators: Vec<CanonicalGenerator>,
    /// The canonical relation `a1 b1 a1^-1 b1^-1 ... ag bg ag^-1 bg^-1` in `generators`: the
    /// product in this order is `+-I`.
    pub relation: Vec<Letter>,
    /// The `2 g` side generators: the pairings of the cut edges off the primal tree, from the
    /// holonomy of the metric, moved onto [`HyperbolicMap::side_relation`] by at most
    /// [`HyperbolicReport::group_correction`] and rounded onto it.
    pub side_generators: Vec<FuchsianGenerator>,
    /// The relation of the side generators (the walk around the primal tree): their product in
    /// this order is `+-I`.
    pub side_relation: Vec<Letter>,
    /// The boundary word of the polygon with the primal tree contracted (a `4 g`-gon): its
    /// sides, counter-clockwise, as the side generator whose edge they run along (inverse for
    /// the second halfedge of the edge).
    pub boundary_word: Vec<Letter>,
    /// The sides of the fundamental polygon (cut graph paths between branch vertices),
    /// counter-clockwise.
    pub sides: Vec<PolygonSide>,
    /// Per side, the isometry that carries its partner side onto it.
    pub side_pairings: Vec<DiskMobius>,
    /// Newton residual `max |K|` after each iteration, the initial one first.
    pub residual_history: Vec<f64>,
    /// The measures.
    pub report: HyperbolicReport,
}

/// Uniformizes the closed surface `mesh` of genus `g >= 2` by the hyperbolic metric of
/// curvature -1 discretely conformally equivalent to it (Bobenko, Pinkall, Springborn 2015,
/// eq. 6.1 and Theorem 6.3 for the variational principle), and lays out its fundamental polygon
/// in the Poincare disk with the Fuchsian generators; see the module documentation.
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a connected orientable closed
/// manifold of genus at least 2; with [`ConformalError::NonFiniteVertex`] or
/// [`ConformalError::DegenerateFace`] naming the first bad vertex or face; with
/// [`ConformalError::Linalg`] if a Hessian cannot be factored; with
/// [`ConformalError::InvalidArgument`] if the flipped Delaunay triangulation is not a simplicial
/// surface (two edges between the same vertices, or a face with a repeated vertex, which flips
/// can create and the cut does not handle yet) or the canonical basis cannot be formed; with
/// [`ConformalError::NonFiniteResult`] if the layout leaves the disk.
pub fn hyperbolic_uniformization(
    mesh: &TriMesh,
    options: &HyperbolicOptions,
) -> Result<HyperbolicMap, ConformalError> {
    const MAP: &str = "hyperbolic uniformization";
    const NEEDS: &str = "a connected orientable closed manifold of genus at least 2";
    let topology = Topology::new(mesh)?;
    let closed = TopologyRequirement {
        genus: None,
        min_boundary_loops: 0,
        max_boundary_loops: Some(0),
    };
    let genus = match topology.genus {
        Some(g) if g >= 2 && require(&topology, &closed, MAP).is_ok() => g as usize,
        _ => return Err(ConformalError::wrong_topology(MAP, NEEDS, &topology)),
    };
    if topology.isolated_vertices > 0 {
        return Err(ConformalError::wrong_topology(
            MAP,
            "every vertex used by a face",
            &topology,
        ));
    }
    check_geometry(mesh)?;
    let he = HalfedgeMesh::new(mesh)?;
    let target_area = 4.0 * PI * (genus as f64 - 1.0);
    let scale = match options.length_scale {
        Some(s) if s > 0.0 && s.is_finite() => s,
        Some(s) => {
            return Err(ConformalError::InvalidArgument(format!(
                "length scale {s} must be positive and finite"
            )))
        }
        None => (target_area / face_areas(mesh).iter().sum::<f64>()).sqrt(),
    };
    let initial_lengths = hyperbolic_lengths_from_euclidean(&edge_lengths(mesh, &he), scale);
    let problem = HyperbolicYamabe::new(&he, initial_lengths)?;
    let solution = problem.solve(
        &vec![0.0; mesh.vertex_count()],
        &YamabeOptions {
            tolerance: options.tolerance,
            max_iterations: options.max_iterations,
            flips: options.flips,
        },
    )?;
    // The final metric lives on the (flipped) intrinsic triangulation: its faces, on the
    // input's vertices, are the mesh that is cut and laid out.
    let triangulation = &solution.triangulation;
    let flipped = TriMesh::new(
        mesh.positions().to_vec(),
        triangulation.triangles().to_vec(),
    )?;
    let fhe = HalfedgeMesh::new(&flipped).map_err(|e| {
        ConformalError::InvalidArgument(format!(
            "the Delaunay triangulation of the hyperbolic metric is not a simplicial surface \
             (two faces share two edges or a face repeats a vertex), which the cut does not \
             handle: {e}"
        ))
    })?;
    // Halfedge 3 f + c is the side opposite corner c of face f in both numberings.
    let lengths: Vec<f64> = fhe
        .edge_halfedge_array()
        .iter()
        .map(|&[h, _]| triangulation.halfedge_length(h as usize))
        .collect();
    let hyperbolic_area = solution.area;
    crate::progress::report("hyperbolic layout", 0.0);
    let cut::GreedyCut {
        cut,
        roles,
        root_face,
    } = cut::greedy_cut(&flipped, &fhe, &lengths)?;
    let layout = layout_cut_mesh(&cut, &fhe, &lengths, Some(root_face))?;
    crate::progress::report("hyperbolic layout", 0.5);
    let z = &layout.positions;
    let sides = polygon_sides(&cut, &fhe)?;
    let extended_pairings =
        holonomy::side_pairings(&cut, &fhe, &lengths, z, layout.root_face, &sides)?;
    let side_pairings: Vec<DiskMobius> = extended_pairings.iter().map(|g| g.round()).collect();
    let pairings = fuchsian::halfedge_pairings(fhe.halfedge_count(), &sides, &side_pairings);
    let extended = fuchsian::halfedge_pairings(fhe.halfedge_count(), &sides, &extended_pairings);
    let mut side_generators = fuchsian::generators(&cut, &fhe, &roles, &pairings);
    if side_generators.len() != 2 * genus {
        return Err(ConformalError::InvalidArgument(format!(
            "the cut graph has {} edges off the primal tree; genus {genus} needs {}",
            side_generators.len(),
            2 * genus
        )));
    }
    let (side_relation, _) = fuchsian::tree_relation(&fhe, &roles, &side_generators)?;
    // The holonomy's generators, unrounded, moved onto their relation, then rounded.
    let eh = fhe.edge_halfedge_array();
    let mut side_extended: Vec<ExtendedMobius> = side_generators
        .iter()
        .map(|g| extended[eh[g.edge as usize][0] as usize].unwrap_or(g.mobius.into()))
        .collect();
    let holonomy_product = fuchsian::extended_word_product(&side_relation, &side_extended).round();
    let side_correction = holonomy::project_onto_relation(&side_relation, &mut side_extended);
    let side_matrices = holonomy::round_onto_relation(&side_relation, &side_extended);
    for (g, m) in side_generators.iter_mut().zip(&side_matrices) {
        g.mobius = *m;
    }
    let side_product = fuchsian::word_product(&side_relation, &side_matrices);
    let vertex_cycle_error = fuchsian::vertex_cycle_error(&cut, &fhe, &pairings);
    let boundary_word = fuchsian::boundary_word(
        &fhe,
        &side_generators,
        sides.iter().flat_map(|s| s.halfedges.iter().copied()),
    );
    let mut canonical = fuchsian::extended_canonical_basis(&side_relation, &side_extended)?;
    let relation = canonical_word(genus);
    // The canonical generators' words in the (projected, unrounded) side generators, moved
    // onto the canonical relation, then rounded onto it.
    let mut canonical_extended: Vec<ExtendedMobius> = canonical
        .iter()
        .map(|g| fuchsian::extended_word_product(&g.word, &side_extended))
        .collect();
    let canonical_correction = holonomy::project_onto_relation(&relation, &mut canonical_extended);
    let rounded = holonomy::round_onto_relation(&relation, &canonical_extended);
    for (g, m) in canonical.iter_mut().zip(rounded) {
        g.mobius = m;
    }
    let product = commutator_product(&canonical.iter().map(|g| g.mobius).collect::<Vec<_>>());
    let he = fhe;
    let tri = cut.mesh.triangles();
    let ends = |h: Halfedge| {
        let t = tri[h.face()];
        (
            z[t[(h.corner() + 1) % 3] as usize],
            z[t[(h.corner() + 2) % 3] as usize],
        )
    };
    // Every vertex copy on the partner side goes onto its twin here.
    let mut isometry_error: f64 = 0.0;
    for (side, s) in sides.iter().zip(&side_pairings) {
        for &h in &side.halfedges {
            let Some(g) = he.twin(Halfedge(h)) else {
                continue;
            };
            let (p, q) = ends(Halfedge(h));
            let (q2, p2) = ends(g);
            for (from, to) in [(p2, p), (q2, q)] {
                let w = s.apply(from);
                isometry_error = isometry_error.max((w[0] - to[0]).hypot(w[1] - to[1]));
            }
        }
    }
    let generators = canonical;
    let min_abs_trace = generators
        .iter()
        .map(|g| g.mobius.trace().abs())
        .fold(f64::INFINITY, f64::min);
    let determinant_error = generators
        .iter()
        .map(|g| (g.mobius.determinant() - 1.0).abs())
        .fold(0.0, f64::max);
    let report = HyperbolicReport {
        genus,
        hyperbolic_area,
        area_gap: (hyperbolic_area - target_area).abs() / target_area,
        curvature_residual: solution.residual,
        converged: solution.converged,
        iterations: solution.iterations,
        factorizations: solution.factorizations,
        flips: solution.flips,
        degenerate_faces: solution.degenerate_faces,
        delaunay: solution.delaunay,
        length_scale: scale,
        relation_error: product.distance_to_identity(),
        side_relation_error: side_product.distance_to_identity(),
        holonomy_relation_error: holonomy_product.distance_to_identity(),
        group_correction: side_correction.max(canonical_correction),
        vertex_cycle_error,
        isometry_error,
        layout_length_error: layout.length_error,
        flipped_faces: layout.flipped_faces,
        canonical_relation: is_product_of_commutators(&relation),
        min_abs_trace,
        determinant_error,
    };
    crate::progress::report("hyperbolic layout", 1.0);
    Ok(HyperbolicMap {
        cut,
        positions: layout.positions,
        u: solution.u,
        initial_lengths: problem.initial_lengths().to_vec(),
        lengths: solution.lengths,
        triangulation: solution.triangulation,
        generators,
        relation,
        side_generators,
        side_relation,
        boundary_word,
        sides,
        side_pairings,
        residual_history: solution.history,
        report,
    })
}
