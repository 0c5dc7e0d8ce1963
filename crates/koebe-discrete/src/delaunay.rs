//! Constrained Delaunay triangulation of planar polygons with holes, and Delaunay refinement
//! (Ruppert 1995; Chew 1993; Shewchuk 2002) on `spade`.
//!
//! The input is a set of closed constraint loops (an outer polygon and its holes, or several
//! polygons) and optional loose points. The output is plain data: points, counter-clockwise
//! triangles and, for each output vertex, the input vertex it is (`None` for the Steiner points
//! that refinement adds).
//!
//! With [`RefinementOptions::exclude_outer_faces`] (the default), a face is kept when it lies
//! inside an odd number of loops (the even-odd rule): the inside of an outer polygon minus its
//! holes. Without it, the whole convex hull is triangulated.
//!
//! Refinement inserts circumcenters of faces whose smallest angle is below the angle limit or
//! whose area is above the area bound, and splits constraint edges that such a point would
//! encroach (their pieces stay constraints, so the outline is unchanged). It provably ends for
//! angle limits up to about 20.7 degrees; spade's default of 30 degrees ends in practice, and
//! above that it may not (the vertex cap then stops it and
//! [`DelaunayTriangulation::refinement_complete`] is `false`). A small input angle between two
//! constraint edges cannot be improved.
//!
//! Two shapes of API, as elsewhere: [`constrained_delaunay`] for one call, and
//! [`ConstrainedDelaunay`], which keeps the triangulation so that points can be inserted and the
//! refinement run again (spatially varying sizes: split the faces larger than their local target,
//! refine, repeat).

use spade::handles::{FixedFaceHandle, FixedVertexHandle, InnerTag};
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, InsertionError, Point2, RefinementParameters,
    Triangulation,
};
use std::collections::VecDeque;
use thiserror::Error;

/// What is wrong with the input of a constrained Delaunay triangulation. Vertices are numbered as
/// in [`ConstrainedDelaunay::new`]: the loops' vertices in order, then the loose points.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DelaunayError {
    /// A coordinate is NaN, infinite, or outside the range spade accepts (about `1e-100` to
    /// `1e100` in absolute value, or zero).
    #[error("vertex {vertex} has a coordinate that cannot be triangulated ({reason})")]
    BadCoordinate {
        /// The input vertex.
        vertex: usize,
        /// Spade's reason (NaN, too large, too small).
        reason: String,
    },
    /// Two input vertices sit at the same position.
    #[error("vertices {first} and {second} coincide")]
    DuplicatePoint {
        /// The earlier input vertex.
        first: usize,
        /// The later one.
        second: usize,
    },
    /// A constraint loop has fewer than three vertices.
    #[error("constraint loop {constraint_loop} has {vertices} vertices; a loop needs at least 3")]
    ShortLoop {
        /// The loop.
        constraint_loop: usize,
        /// Its vertex count.
        vertices: usize,
    },
    /// An edge of a loop crosses an edge of the same or an earlier loop, or passes through
    /// another input vertex.
    #[error("edge {edge} of constraint loop {constraint_loop} (from vertex {from} to vertex {to}) crosses another constraint edge or passes through a vertex")]
    SelfIntersectingLoop {
        /// The loop.
        constraint_loop: usize,
        /// The edge's position in the loop (from its vertex `edge` to `edge + 1`).
        edge: usize,
        /// Input vertex the edge starts at.
        from: usize,
        /// Input vertex the edge ends at.
        to: usize,
    },
    /// An interior constraint edge names a vertex that is not an input vertex, or crosses another
    /// constraint edge or passes through a vertex.
    #[error("interior constraint edge from vertex {from} to vertex {to} names a missing vertex, crosses another constraint edge or passes through a vertex")]
    BadConstraintEdge {
        /// Input vertex the edge starts at.
        from: usize,
        /// Input vertex the edge ends at.
        to: usize,
    },
    /// A point inserted into an existing triangulation lies outside its convex hull or on an
    /// existing vertex.
    #[error("point ({x}, {y}) cannot be inserted: {reason}")]
    BadInsertion {
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// Why.
        reason: &'static str,
    },
    /// Spade stopped inside an insertion or a refinement on an internal failure (it lost a
    /// point it was locating, which near-degenerate constraint geometry can cause). The
    /// triangulation is no longer usable.
    #[error("Delaunay triangulation failed inside spade ({reason}); the domain's constraint edges are nearly degenerate")]
    Internal {
        /// Spade's own message.
        reason: String,
    },
}

/// Options of Delaunay refinement, after spade's `RefinementParameters`; `Default` gives a 30
/// degree angle limit, no area bounds, a cap of ten times the input vertex count on added
/// vertices, constraint edges that may be split, and outer faces (outside the loops, inside
/// holes) excluded.
#[derive(Clone, Debug, PartialEq)]
pub struct RefinementOptions {
    /// Smallest angle to reach, in degrees; 0 refines for area only.
    pub angle_limit_deg: f64,
    /// Faces of larger area are split regardless of their angles (squared input units).
    pub max_area: Option<f64>,
    /// Faces of smaller area are not split for their angles (spade may still split them to keep
    /// the triangulation Delaunay).
    pub min_area: Option<f64>,
    /// Most vertices refinement may add; `None` allows ten times the vertices present.
    pub max_added_vertices: Option<usize>,
    /// Never split constraint edges (the loops keep exactly their input vertices; faces along
    /// long constraint edges may then stay below the angle limit).
    pub keep_constraint_edges: bool,
    /// Leave the faces outside the loops and inside holes unrefined and out of the result.
    pub exclude_outer_faces: bool,
}

impl Default for RefinementOptions {
    fn default() -> Self {
        Self {
            angle_limit_deg: 30.0,
            max_area: None,
            min_area: None,
            max_added_vertices: None,
            keep_constraint_edges: false,
            exclude_outer_faces: true,
        }
    }
}

impl RefinementOptions {
    /// The defaults (see the type's documentation).
    pub fn new() -> Self {
        Self::default()
    }

    /// These options with the smallest angle to reach, in degrees.
    pub fn with_angle_limit(mut self, degrees: f64) -> Self {
        self.angle_limit_deg = degrees;
        self
    }

    /// These options with an upper bound on face areas.
    pub fn with_max_area(mut self, area: f64) -> Self {
        self.max_area = Some(area);
        self
    }

    /// These options with the area below which faces are not split for their angles.
    pub fn with_min_area(mut self, area: f64) -> Self {
        self.min_area = Some(area);
        self
    }

    /// These options with a cap on the vertices refinement may add.
    pub fn with_max_added_vertices(mut self, count: usize) -> Self {
        self.max_added_vertices = Some(count);
        self
    }

    /// These options with constraint edges kept whole (`true`) or splittable (`false`).
    pub fn keep_constraint_edges(mut self, keep: bool) -> Self {
        self.keep_constraint_edges = keep;
        self
    }

    /// These options with outer faces excluded (`true`) or the whole convex hull kept.
    pub fn exclude_outer_faces(mut self, exclude: bool) -> Self {
        self.exclude_outer_faces = exclude;
        self
    }

    fn parameters(&self) -> RefinementParameters<f64> {
        let mut p = RefinementParameters::<f64>::new()
            .with_angle_limit(AngleLimit::from_deg(self.angle_limit_deg.max(0.0)))
            .exclude_outer_faces(self.exclude_outer_faces);
        if let Some(a) = self.max_area {
            p = p.with_max_allowed_area(a);
        }
        if let Some(a) = self.min_area {
            p = p.with_min_required_area(a);
        }
        if let Some(n) = self.max_added_vertices {
            p = p.with_max_additional_vertices(n);
        }
        if self.keep_constraint_edges {
            p = p.keep_constraint_edges();
        }
        p
    }
}

/// A planar triangulation: plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct DelaunayTriangulation {
    /// Vertex positions, #V by 2: the input vertices used by a face (in input order), then the
    /// Steiner points.
    pub points: Vec<[f64; 2]>,
    /// Triangles, counter-clockwise, #F by 3.
    pub triangles: Vec<[u32; 3]>,
    /// For each vertex, the input vertex it is, or `None` for a Steiner point.
    pub source: Vec<Option<u32>>,
    /// Whether the last refinement finished (`false` when it ran out of vertices; `true` when no
    /// refinement was asked for).
    pub refinement_complete: bool,
}

/// Triangulates the region bounded by `loops` (each a closed polygon, vertices in order, either
/// orientation; the region is where the even-odd rule puts it unless
/// `refinement.exclude_outer_faces` is false) with the loose `points` inserted, and refines it
/// with `refinement` (`None`: the constrained Delaunay triangulation alone, of the region).
///
/// Fails with a [`DelaunayError`] naming the loop, edge or vertices at fault.
pub fn constrained_delaunay(
    loops: &[Vec<[f64; 2]>],
    points: &[[f64; 2]],
    refinement: Option<&RefinementOptions>,
) -> Result<DelaunayTriangulation, DelaunayError> {
    let mut cdt = ConstrainedDelaunay::new(loops, points)?;
    match refinement {
        Some(options) => {
            cdt.refine(options)?;
            Ok(cdt.triangulation(options.exclude_outer_faces))
        }
        None => Ok(cdt.triangulation(true)),
    }
}

/// A constrained Delaunay triangulation kept for repeated insertion and refinement.
pub struct ConstrainedDelaunay {
    cdt: ConstrainedDelaunayTriangulation<Point2<f64>>,
    /// Input vertex of each spade vertex (spade numbers vertices in insertion order).
    source: Vec<Option<u32>>,
    refinement_complete: bool,
    /// The loops, for the even-odd rule once interior constraint edges exist.
    loops: Vec<Vec<[f64; 2]>>,
    /// Whether constraint edges that bound nothing were added.
    interior_constraints: bool,
}

impl ConstrainedDelaunay {
    /// The constrained Delaunay triangulation of the loops' edges and the loose points. Input
    /// vertices are numbered loop by loop, then the points.
    ///
    /// Fails with [`DelaunayError::ShortLoop`], [`DelaunayError::BadCoordinate`],
    /// [`DelaunayError::DuplicatePoint`] or [`DelaunayError::SelfIntersectingLoop`].
    pub fn new(loops: &[Vec<[f64; 2]>], points: &[[f64; 2]]) -> Result<Self, DelaunayError> {
        for (l, lp) in loops.iter().enumerate() {
            if lp.len() < 3 {
                return Err(DelaunayError::ShortLoop {
                    constraint_loop: l,
                    vertices: lp.len(),
                });
            }
        }
        let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
        let mut source: Vec<Option<u32>> = Vec::new();
        let mut handles = Vec::new();
        let all = loops.iter().flatten().chain(points.iter());
        for (i, p) in all.enumerate() {
            let before = cdt.num_vertices();
            let h =
                cdt.insert(Point2::new(p[0], p[1]))
                    .map_err(|e| DelaunayError::BadCoordinate {
                        vertex: i,
                        reason: insertion_reason(e).to_string(),
                    })?;
            if cdt.num_vertices() == before {
                let first = source[h.index()].map_or(0, |s| s as usize);
                return Err(DelaunayError::DuplicatePoint { first, second: i });
            }
            source.push(Some(i as u32));
            handles.push(h);
        }
        let mut start = 0;
        for (l, lp) in loops.iter().enumerate() {
            let m = lp.len();
            for k in 0..m {
                let (from, to) = (start + k, start + (k + 1) % m);
                let (a, b) = (handles[from], handles[to]);
                let crossing = DelaunayError::SelfIntersectingLoop {
                    constraint_loop: l,
                    edge: k,
                    from,
                    to,
                };
                if cdt.exists_constraint(a, b) || !cdt.can_add_constraint(a, b) {
                    return Err(crossing);
                }
                cdt.add_constraint(a, b);
                if !cdt.exists_constraint(a, b) {
                    return Err(crossing);
                }
            }
            start += m;
        }
        Ok(Self {
            cdt,
            source,
            refinement_complete: true,
            loops: loops.to_vec(),
            interior_constraints: false,
        })
    }

    /// Adds a constraint edge between input vertices `a` and `b` (numbered as in
    /// [`ConstrainedDelaunay::new`]) that the triangulation keeps like a loop edge but that bounds
    /// nothing: the faces on its two sides are inside or outside together (feature lines, cracks
    /// that stay closed). With interior constraints, the even-odd rule is decided by point in
    /// polygon tests of face centroids against the loops rather than by parity across edges.
    ///
    /// Fails with [`DelaunayError::BadConstraintEdge`] when `a` or `b` is not an input vertex, or
    /// the edge crosses a constraint edge or passes through a vertex.
    pub fn add_interior_constraint(&mut self, a: usize, b: usize) -> Result<(), DelaunayError> {
        let bad = DelaunayError::BadConstraintEdge { from: a, to: b };
        let inputs = self.source.iter().filter(|s| s.is_some()).count();
        if a >= inputs || b >= inputs || a == b {
            return Err(bad);
        }
        // Input vertices are spade's first vertices, in input order.
        let (ha, hb) = (
            FixedVertexHandle::from_index(a),
            FixedVertexHandle::from_index(b),
        );
        if self.cdt.exists_constraint(ha, hb) {
            return Ok(());
        }
        if !self.cdt.can_add_constraint(ha, hb) {
            return Err(bad);
        }
        self.cdt.add_constraint(ha, hb);
        if !self.cdt.exists_constraint(ha, hb) {
            return Err(bad);
        }
        self.interior_constraints = true;
        Ok(())
    }

    /// Number of vertices, input and Steiner.
    pub fn vertex_count(&self) -> usize {
        self.cdt.num_vertices()
    }

    /// Inserts a Steiner point inside the convex hull of the triangulation (constraint edges it
    /// falls on are split, staying constraints).
    ///
    /// Fails with [`DelaunayError::BadInsertion`] for a point outside the hull, on an existing
    /// vertex, or not finite.
    pub fn insert(&mut self, p: [f64; 2]) -> Result<(), DelaunayError> {
        let bad = |reason| DelaunayError::BadInsertion {
            x: p[0],
            y: p[1],
            reason,
        };
        let point = Point2::new(p[0], p[1]);
        match self.cdt.locate(point) {
            spade::PositionInTriangulation::OnVertex(_) => {
                return Err(bad("it coincides with a vertex"))
            }
            spade::PositionInTriangulation::OutsideOfConvexHull(_)
            | spade::PositionInTriangulation::NoTriangulation => {
                return Err(bad("it lies outside the triangulation"))
            }
            _ => {}
        }
        let cdt = &mut self.cdt;
        guarded(|| cdt.insert(point))?.map_err(|e| bad(insertion_reason(e)))?;
        Ok(())
    }

    /// Runs Delaunay refinement with `options`; returns whether it finished (see the module
    /// documentation).
    ///
    /// Fails with [`DelaunayError::Internal`] if spade fails inside the refinement.
    pub fn refine(&mut self, options: &RefinementOptions) -> Result<bool, DelaunayError> {
        let cdt = &mut self.cdt;
        let result = guarded(|| cdt.refine(options.parameters()))?;
        self.refinement_complete = result.refinement_complete;
        Ok(result.refinement_complete)
    }

    /// The current triangulation as plain data: all finite faces, or with `exclude_outer_faces`
    /// those inside an odd number of loops.
    pub fn triangulation(&self, exclude_outer_faces: bool) -> DelaunayTriangulation {
        let inside = if exclude_outer_faces {
            Some(self.inner_face_flags())
        } else {
            None
        };
        let mut faces = Vec::with_capacity(self.cdt.num_inner_faces());
        for f in self.cdt.inner_faces() {
            if inside.as_ref().is_some_and(|k| !k[f.fix().index()]) {
                continue;
            }
            let [a, b, c] = f.vertices().map(|v| v.fix().index());
            let [pa, pb, pc] = f.positions();
            let area2 = (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
            faces.push(if area2 < 0.0 { [a, c, b] } else { [a, b, c] });
        }
        // Input vertices first in input order, then Steiner points in spade's order.
        let n = self.cdt.num_vertices();
        let mut used = vec![false; n];
        for &v in faces.iter().flatten() {
            used[v] = true;
        }
        let mut order: Vec<usize> = (0..n).filter(|&v| used[v]).collect();
        order.sort_by_key(|&v| match self.source.get(v).copied().flatten() {
            Some(s) => (0, s as usize),
            None => (1, v),
        });
        let mut index = vec![u32::MAX; n];
        for (k, &v) in order.iter().enumerate() {
            index[v] = k as u32;
        }
        let points = order
            .iter()
            .map(|&v| {
                let p = self.cdt.vertex(FixedVertexHandle::from_index(v)).position();
                [p.x, p.y]
            })
            .collect();
        let source = order
            .iter()
            .map(|&v| self.source.get(v).copied().flatten())
            .collect();
        let triangles = faces.iter().map(|t| t.map(|v| index[v])).collect();
        DelaunayTriangulation {
            points,
            triangles,
            source,
            refinement_complete: self.refinement_complete,
        }
    }

    /// For each inner face (by spade index), whether it lies inside an odd number of loops: a
    /// breadth-first search from the hull, flipping parity across constraint edges.
    fn inner_face_flags(&self) -> Vec<bool> {
        if self.interior_constraints {
            return self.inner_face_flags_by_loops();
        }
        let n = self.cdt.num_all_faces();
        let mut parity: Vec<Option<bool>> = vec![None; n];
        let mut queue: VecDeque<FixedFaceHandle<InnerTag>> = VecDeque::new();
        for e in self.cdt.convex_hull() {
            let odd = e.as_undirected().is_constraint_edge();
            for side in [e, e.rev()] {
                if let Some(f) = side.face().as_inner() {
                    if parity[f.fix().index()].is_none() {
                        parity[f.fix().index()] = Some(odd);
                        queue.push_back(f.fix());
                    }
                }
            }
        }
        while let Some(f) = queue.pop_front() {
            let odd = parity[f.index()].unwrap_or(false);
            for e in self.cdt.face(f).adjacent_edges() {
                if let Some(g) = e.rev().face().as_inner() {
                    if parity[g.fix().index()].is_none() {
                        let cross = e.as_undirected().is_constraint_edge();
                        parity[g.fix().index()] = Some(odd ^ cross);
                        queue.push_back(g.fix());
                    }
                }
            }
        }
        parity.into_iter().map(|p| p.unwrap_or(false)).collect()
    }

    /// The even-odd rule by crossing counts: a face is inside when a ray from its centroid
    /// crosses an odd number of loop edges.
    fn inner_face_flags_by_loops(&self) -> Vec<bool> {
        let mut inside = vec![false; self.cdt.num_all_faces()];
        for f in self.cdt.inner_faces() {
            let [a, b, c] = f.positions();
            let (x, y) = ((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
            let mut odd = false;
            for lp in &self.loops {
                for k in 0..lp.len() {
                    let (p, q) = (lp[k], lp[(k + 1) % lp.len()]);
                    if (p[1] > y) != (q[1] > y)
                        && x < p[0] + (y - p[1]) / (q[1] - p[1]) * (q[0] - p[0])
                    {
                        odd = !odd;
                    }
                }
            }
            inside[f.fix().index()] = odd;
        }
        inside
    }
}

/// Runs a spade operation, turning a panic inside it (spade panics on an internal failure to
/// locate a point) into [`DelaunayError::Internal`] with spade's message. The panic is caught
/// without its message reaching standard error: the caller gets the error instead (see
/// [`quietly`]).
fn guarded<T>(operation: impl FnOnce() -> T) -> Result<T, DelaunayError> {
    quietly(operation).map_err(|payload| {
        let reason = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown failure".to_string());
        DelaunayError::Internal { reason }
    })
}

thread_local! {
    /// Whether this thread is inside [`quietly`].
    static CATCHING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `catch_unwind` whose caught panic prints nothing. The panic hook is process-wide, so the
/// first call wraps the hook in place (the default one, or whatever the program set) in one that
/// stays silent for a panic on a thread inside this function and passes every other panic on.
fn quietly<T>(operation: impl FnOnce() -> T) -> std::thread::Result<T> {
    static WRAP_HOOK: std::sync::Once = std::sync::Once::new();
    WRAP_HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CATCHING.with(|c| c.get()) {
                previous(info);
            }
        }));
    });
    let outer = CATCHING.with(|c| c.replace(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(operation));
    CATCHING.with(|c| c.set(outer));
    result
}

fn insertion_reason(e: InsertionError) -> &'static str {
    match e {
        InsertionError::NAN => "not a number",
        InsertionError::TooLarge => "too large",
        InsertionError::TooSmall => "too small (nonzero but below 1e-100 in magnitude)",
    }
}

#[cfg(test)]
#[path = "delaunay_tests.rs"]
mod tests;
