//! Validation: finds and names everything a real mesh file can get wrong that [`TriMesh`] itself
//! does not rule out (it already rules out indices out of range).
//!
//! Each kind of problem is listed in full up to [`LISTED_PER_KIND`] instances; beyond that one
//! summary problem gives the remaining count, so a million bad faces give 21 lines, not a million.

use crate::connectivity::NONE;
use crate::error::MeshError;
use crate::geometry::{cross, dot, norm, sub};
use crate::topology::pairing::{pair, Pairing};
use crate::topology::{
    check_face_count, has_repeated_vertex, orient_faces, tail, vertex_fan_counts, EdgeMap,
    Topology, VertexStars, MAX_FACES,
};
use crate::trimesh::TriMesh;
use rayon::prelude::*;

/// How many problems of one kind [`validate`] lists before summarizing the rest.
pub const LISTED_PER_KIND: usize = 20;

/// A face is degenerate when twice its area is at most this fraction of its longest edge squared
/// (`|(b - a) x (c - a)| <= ratio * l_max^2`): zero area, or zero up to round-off (the cross
/// product of two edge vectors carries an error of a few ulps of `l_max^2`).
pub const DEGENERATE_AREA_RATIO: f64 = 1e-14;

/// Kinds of mesh problems.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ProblemKind {
    /// A vertex coordinate is NaN or infinite.
    NonFiniteCoordinate,
    /// A face names the same vertex twice.
    RepeatedVertex,
    /// A face has zero area (exactly or up to round-off, see [`DEGENERATE_AREA_RATIO`]).
    DegenerateFace,
    /// A face has the same vertex set as an earlier face.
    DuplicateFace,
    /// An edge is shared by more than two faces.
    NonManifoldEdge,
    /// The faces around a vertex form more than one fan.
    NonManifoldVertex,
    /// Two faces traverse their shared edge in the same direction.
    InconsistentOrientation,
    /// A connected component cannot be oriented at all (a Mobius strip, a Klein bottle).
    NonOrientable,
    /// A vertex that no face uses.
    UnreferencedVertex,
    /// The mesh has more faces than 32-bit halfedge indices allow, so it was not checked further.
    TooManyFaces,
}

impl ProblemKind {
    /// The snake_case name of the kind, as used in reports ("repeated_vertex", ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::NonFiniteCoordinate => "non_finite_coordinate",
            Self::RepeatedVertex => "repeated_vertex",
            Self::DegenerateFace => "degenerate_face",
            Self::DuplicateFace => "duplicate_face",
            Self::NonManifoldEdge => "non_manifold_edge",
            Self::NonManifoldVertex => "non_manifold_vertex",
            Self::InconsistentOrientation => "inconsistent_orientation",
            Self::NonOrientable => "non_orientable",
            Self::UnreferencedVertex => "unreferenced_vertex",
            Self::TooManyFaces => "too_many_faces",
        }
    }

    /// A plural phrase for summaries ("faces that repeat a vertex").
    fn plural(self) -> &'static str {
        match self {
            Self::NonFiniteCoordinate => "vertices with a non-finite coordinate",
            Self::RepeatedVertex => "faces that repeat a vertex",
            Self::DegenerateFace => "degenerate faces",
            Self::DuplicateFace => "duplicate faces",
            Self::NonManifoldEdge => "non-manifold edges",
            Self::NonManifoldVertex => "non-manifold vertices",
            Self::InconsistentOrientation => "inconsistently oriented edges",
            Self::NonOrientable => "non-orientable components",
            Self::UnreferencedVertex => "unreferenced vertices",
            Self::TooManyFaces => "oversized meshes",
        }
    }
}

impl std::fmt::Display for ProblemKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One problem found by [`validate`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// What kind of problem.
    pub kind: ProblemKind,
    /// A sentence naming the element at fault (and its file line where known), or for a summary
    /// the number of further problems of this kind that are not listed.
    pub message: String,
    /// How many instances this entry stands for: 1, or for a summary the number not listed.
    pub count: usize,
}

/// Finds every problem of `mesh`, listing at most [`LISTED_PER_KIND`] of each kind, in the order
/// of [`ProblemKind`] and, within a kind, of the element index.
///
/// `face_lines` (#F, optional) gives the 1-based line of the source file that defined each face;
/// face messages then say "face 12 (line 40)". An empty result means the mesh is a manifold,
/// consistently oriented, with finite coordinates, no degenerate, repeated or duplicate faces and
/// no unreferenced vertices.
pub fn validate(mesh: &TriMesh, face_lines: Option<&[u32]>) -> Vec<Problem> {
    validate_with_limit(mesh, face_lines, LISTED_PER_KIND)
}

/// [`validate`], listing at most `limit` problems of each kind before the summary.
pub fn validate_with_limit(
    mesh: &TriMesh,
    face_lines: Option<&[u32]>,
    limit: usize,
) -> Vec<Problem> {
    let paired = (mesh.face_count() <= MAX_FACES)
        .then(|| pair(mesh.vertex_count(), mesh.triangles()).ok())
        .flatten();
    findings(mesh, face_lines, limit, paired.as_ref())
}

/// The topology of `mesh` ([`Topology::new`]) and every problem [`validate`] finds, from a single
/// pairing of its sides into twins (calling the two separately pairs them twice).
///
/// Fails only with [`MeshError::TooManyFaces`] beyond [`MAX_FACES`] faces.
pub fn topology_and_problems(
    mesh: &TriMesh,
    face_lines: Option<&[u32]>,
) -> Result<(Topology, Vec<Problem>), MeshError> {
    check_face_count(mesh.face_count())?;
    let paired = pair(mesh.vertex_count(), mesh.triangles()).ok();
    let topology = match &paired {
        Some(p) => Topology::from_pairing(
            mesh.vertex_count(),
            mesh.triangles(),
            &p.twins,
            &p.vertex_halfedges,
            p.components,
        ),
        None => Topology::counted(mesh),
    };
    let problems = findings(mesh, face_lines, LISTED_PER_KIND, paired.as_ref());
    Ok((topology, problems))
}

/// [`validate_with_limit`] given the pairing of the sides of `mesh`, `None` when they cannot be
/// paired (not a manifold, consistently oriented mesh) or there are too many faces.
fn findings(
    mesh: &TriMesh,
    face_lines: Option<&[u32]>,
    limit: usize,
    paired: Option<&Pairing>,
) -> Vec<Problem> {
    let names = FaceNames(face_lines);
    let mut out = Vec::new();
    if mesh.face_count() > MAX_FACES {
        out.push(Problem {
            kind: ProblemKind::TooManyFaces,
            message: format!(
                "the mesh has {} faces, more than the {MAX_FACES} that can be checked",
                mesh.face_count()
            ),
            count: 1,
        });
        return out;
    }
    let positions = mesh.positions();
    let triangles = mesh.triangles();

    let mut list = Listing::new(ProblemKind::NonFiniteCoordinate, limit);
    for (v, p) in positions.iter().enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            list.push(|| format!("vertex {v} has a non-finite coordinate {p:?}"));
        }
    }
    list.finish(&mut out);

    let mut list = Listing::new(ProblemKind::RepeatedVertex, limit);
    for (f, t) in triangles.iter().enumerate() {
        if has_repeated_vertex(t) {
            list.push(|| format!("{} repeats a vertex: {t:?}", names.face(f)));
        }
    }
    list.finish(&mut out);

    let degenerate: Vec<bool> = triangles
        .par_iter()
        .map(|t| !has_repeated_vertex(t) && is_degenerate(mesh, t))
        .collect();
    let mut list = Listing::new(ProblemKind::DegenerateFace, limit);
    for (f, _) in degenerate.iter().enumerate().filter(|(_, &d)| d) {
        list.push(|| {
            let l = longest_edge(&mesh.triangle_positions(f));
            format!(
                "{} is degenerate: zero area (longest edge {l:.3e})",
                names.face(f)
            )
        });
    }
    list.finish(&mut out);

    // A manifold, consistently oriented mesh (the common case) has none of the problems below
    // but duplicate faces and unreferenced vertices, and its twins show those.
    if let Some(p) = paired {
        let mut list = Listing::new(ProblemKind::DuplicateFace, limit);
        for (dup, orig) in twin_duplicates(&p.twins) {
            list.push(|| duplicate_message(&names, triangles, dup, orig));
        }
        list.finish(&mut out);
        let mut list = Listing::new(ProblemKind::UnreferencedVertex, limit);
        for (v, _) in p
            .vertex_halfedges
            .iter()
            .enumerate()
            .filter(|(_, &h)| h == NONE)
        {
            list.push(|| format!("vertex {v} is used by no face"));
        }
        list.finish(&mut out);
        return out;
    }

    let Ok(edge_map) = EdgeMap::new(mesh) else {
        return out; // unreachable: the face count was checked above
    };

    let mut list = Listing::new(ProblemKind::DuplicateFace, limit);
    for (dup, orig) in duplicate_faces(triangles, &edge_map) {
        list.push(|| duplicate_message(&names, triangles, dup, orig));
    }
    list.finish(&mut out);

    let mut list = Listing::new(ProblemKind::NonManifoldEdge, limit);
    for e in 0..edge_map.edge_count() {
        let sides = edge_map.halfedges(e);
        let [a, b] = edge_map.edges()[e];
        if sides.len() > 2 && a != b {
            list.push(|| {
                let shown: Vec<String> = sides
                    .iter()
                    .take(8)
                    .map(|&h| names.face((h / 3) as usize))
                    .collect();
                let more = if sides.len() > 8 { ", ..." } else { "" };
                format!(
                    "edge ({a}, {b}) is shared by {} faces: {}{more}",
                    sides.len(),
                    shown.join(", ")
                )
            });
        }
    }
    list.finish(&mut out);

    let stars = VertexStars::new(mesh.vertex_count(), triangles);
    let fans = vertex_fan_counts(&stars);
    let mut list = Listing::new(ProblemKind::NonManifoldVertex, limit);
    for (v, &n) in fans.iter().enumerate() {
        if n > 1 {
            list.push(|| format!("vertex {v} joins {n} separate fans of faces"));
        }
    }
    list.finish(&mut out);

    let mut list = Listing::new(ProblemKind::InconsistentOrientation, limit);
    for e in 0..edge_map.edge_count() {
        let sides = edge_map.halfedges(e);
        if sides.len() == 2 && tail(triangles, sides[0]) == tail(triangles, sides[1]) {
            let (h, g) = (sides[0], sides[1]);
            if h / 3 == g / 3 {
                continue; // a face that repeats a vertex, reported above
            }
            list.push(|| {
                format!(
                    "{} and {} both traverse edge {} -> {}",
                    names.face((h / 3) as usize),
                    names.face((g / 3) as usize),
                    tail(triangles, h),
                    crate::topology::head(triangles, h)
                )
            });
        }
    }
    list.finish(&mut out);

    let orientation = orient_faces(triangles, &edge_map);
    let mut list = Listing::new(ProblemKind::NonOrientable, limit);
    if !orientation.non_orientable.is_empty() {
        let mut first_face = vec![u32::MAX; orientation.component_count];
        for (f, &c) in orientation.component.iter().enumerate().rev() {
            first_face[c as usize] = f as u32;
        }
        for &c in &orientation.non_orientable {
            list.push(|| {
                format!(
                    "the faces connected to {} cannot be oriented consistently (the surface is one-sided)",
                    names.face(first_face[c as usize] as usize)
                )
            });
        }
    }
    list.finish(&mut out);

    let mut list = Listing::new(ProblemKind::UnreferencedVertex, limit);
    for v in 0..mesh.vertex_count() {
        if stars.of(v).is_empty() {
            list.push(|| format!("vertex {v} is used by no face"));
        }
    }
    list.finish(&mut out);
    out
}

/// Whether triangle `t` of `mesh` is degenerate in the sense of [`DEGENERATE_AREA_RATIO`]. Faces
/// with non-finite corners are not called degenerate (they are reported as such).
pub fn is_degenerate(mesh: &TriMesh, t: &[u32; 3]) -> bool {
    let p = t.map(|v| mesh.positions()[v as usize]);
    if !p.iter().flatten().all(|x| x.is_finite()) {
        return false;
    }
    let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    let l = longest_edge(&p);
    dot(n, n).sqrt() <= DEGENERATE_AREA_RATIO * l * l
}

fn longest_edge(p: &[[f64; 3]; 3]) -> f64 {
    norm(sub(p[1], p[2]))
        .max(norm(sub(p[2], p[0])))
        .max(norm(sub(p[0], p[1])))
}

/// "face 7 duplicates face 3: same vertices [..]".
fn duplicate_message(names: &FaceNames, triangles: &[[u32; 3]], dup: u32, orig: u32) -> String {
    format!(
        "{} duplicates {}: same vertices {:?}",
        names.face(dup as usize),
        names.face(orig as usize),
        triangles[dup as usize]
    )
}

/// The duplicate faces of a manifold, consistently oriented mesh from its twins (`3 #F`), as
/// [`duplicate_faces`] gives them: there two faces on one vertex set face each other across all
/// three of their edges, and no third one can join them.
fn twin_duplicates(twins: &[u32]) -> Vec<(u32, u32)> {
    twins
        .par_chunks(3)
        .enumerate()
        .with_min_len(1 << 12)
        .filter_map(|(f, t)| {
            let g = t[0] / 3;
            (t[0] != NONE
                && t[1] != NONE
                && t[2] != NONE
                && t[1] / 3 == g
                && t[2] / 3 == g
                && (g as usize) < f)
                .then_some((f as u32, g))
        })
        .collect()
}

/// Faces with the same vertex set as a lower-numbered face, as `(duplicate, original)` pairs
/// sorted by duplicate (the original being the lowest face of its set). Faces that repeat a
/// vertex are left out.
pub(crate) fn duplicate_faces(triangles: &[[u32; 3]], edge_map: &EdgeMap) -> Vec<(u32, u32)> {
    let mut pairs = Vec::new();
    let mut group: Vec<(u32, u32)> = Vec::new();
    for e in 0..edge_map.edge_count() {
        let sides = edge_map.halfedges(e);
        if sides.len() < 2 {
            continue;
        }
        let [_, hi] = edge_map.edges()[e];
        // Look at each vertex set once: from its edge between its two smallest vertices.
        group.clear();
        for &h in sides {
            let t = &triangles[(h / 3) as usize];
            let third = t[(h % 3) as usize];
            if third > hi && !has_repeated_vertex(t) {
                group.push((third, h / 3));
            }
        }
        group.sort_unstable();
        for i in 1..group.len() {
            if group[i].0 == group[i - 1].0 {
                let first = group[..i]
                    .iter()
                    .rev()
                    .take_while(|g| g.0 == group[i].0)
                    .last()
                    .map_or(group[i - 1].1, |g| g.1);
                pairs.push((group[i].1, first));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// Names faces with their source line where one is known.
struct FaceNames<'a>(Option<&'a [u32]>);

impl FaceNames<'_> {
    fn face(&self, f: usize) -> String {
        match self.0.and_then(|lines| lines.get(f)) {
            Some(line) => format!("face {f} (line {line})"),
            None => format!("face {f}"),
        }
    }
}

/// The listed problems of one kind, and how many there were.
struct Listing {
    kind: ProblemKind,
    limit: usize,
    listed: Vec<String>,
    total: usize,
}

impl Listing {
    fn new(kind: ProblemKind, limit: usize) -> Self {
        Self {
            kind,
            limit,
            listed: Vec::new(),
            total: 0,
        }
    }

    /// Counts a problem; formats its message only while under the limit.
    fn push(&mut self, message: impl FnOnce() -> String) {
        if self.total < self.limit {
            self.listed.push(message());
        }
        self.total += 1;
    }

    fn finish(self, out: &mut Vec<Problem>) {
        let listed = self.listed.len();
        out.extend(self.listed.into_iter().map(|message| Problem {
            kind: self.kind,
            message,
            count: 1,
        }));
        if self.total > listed {
            let rest = self.total - listed;
            out.push(Problem {
                kind: self.kind,
                message: format!(
                    "... and {rest} more {} ({} in total)",
                    self.kind.plural(),
                    self.total
                ),
                count: rest,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_from_the_twins_match_those_from_the_edges() {
        // Two faces on one vertex set facing each other close a manifold pillow; a third
        // component is a single face.
        let triangles = vec![[0, 1, 2], [3, 4, 5], [0, 2, 1]];
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let mesh = TriMesh::new(positions, triangles).unwrap();
        let p = pair(mesh.vertex_count(), mesh.triangles()).unwrap();
        let edge_map = EdgeMap::new(&mesh).unwrap();
        assert_eq!(twin_duplicates(&p.twins), vec![(2, 0)]);
        assert_eq!(
            twin_duplicates(&p.twins),
            duplicate_faces(mesh.triangles(), &edge_map)
        );
        let problems = validate(&mesh, None);
        assert_eq!(problems.len(), 1);
        assert_eq!(problems[0].kind, ProblemKind::DuplicateFace);
        assert_eq!(
            problems[0].message,
            "face 2 duplicates face 0: same vertices [0, 2, 1]"
        );
    }
}
