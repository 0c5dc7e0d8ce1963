//! Room for the faces along a straight (or otherwise prescribed) piece of a map's boundary.
//!
//! Many maps send a run of boundary vertices onto one line: the sides of a rectangle or a
//! polygon, the two loops of a tube in the rectangle's logarithmic coordinates, the slits of a
//! parallel slit domain. An interior edge whose two ends lie on one such *side* (a *dividing
//! edge*; the third edge of an ear, a boundary face with two boundary edges, is the common case)
//! is then laid along the line, and the faces it cuts off from the rest have no area left: no
//! convex combination map with that boundary is an embedding (Floater 2003 excludes exactly these
//! edges), and conformal maps degenerate there too. Splitting each dividing edge at its midpoint
//! before the map gives those faces an interior vertex to stand on.

use crate::disk::DiskBoundary;
use crate::error::ConformalError;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::collections::HashMap;

/// No side: the marker in [`Membership`].
const NONE: u32 = u32::MAX;

/// For each vertex, the (at most two) sides it lies on: corners lie on two.
struct Membership(Vec<[u32; 2]>);

impl Membership {
    fn new(vertex_count: usize, sides: &[Vec<u32>]) -> Self {
        let mut of = vec![[NONE; 2]; vertex_count];
        for (s, side) in sides.iter().enumerate() {
            let s = s as u32;
            for &v in side {
                if let Some(slot) = of.get_mut(v as usize) {
                    if slot[0] == NONE {
                        slot[0] = s;
                    } else if slot[0] != s && slot[1] == NONE {
                        slot[1] = s;
                    }
                }
            }
        }
        Self(of)
    }

    /// Whether `p` and `q` lie on a common side.
    fn share(&self, p: u32, q: u32) -> bool {
        let (Some(a), Some(b)) = (self.0.get(p as usize), self.0.get(q as usize)) else {
            return false;
        };
        a.iter().any(|&s| s != NONE && b.contains(&s))
    }
}

/// The runs of the boundary loop `boundary` between consecutive `corners` (boundary vertices in
/// the loop's order), each from one corner to the next, both included: the sides of a polygon
/// whose vertices are the corners. With fewer than two corners the whole loop is one side.
pub fn polygon_sides(boundary: &[u32], corners: &[u32]) -> Vec<Vec<u32>> {
    let at: Vec<usize> = boundary
        .iter()
        .enumerate()
        .filter(|(_, v)| corners.contains(v))
        .map(|(i, _)| i)
        .collect();
    if at.len() < 2 {
        return vec![boundary.to_vec()];
    }
    let n = boundary.len();
    (0..at.len())
        .map(|k| {
            let (from, to) = (at[k], at[(k + 1) % at.len()]);
            let len = (to + n - from) % n;
            (0..=len).map(|s| boundary[(from + s) % n]).collect()
        })
        .collect()
}

/// `mesh` with every dividing edge split at its midpoint: an interior edge whose two ends both
/// lie on one of `sides` (each a list of boundary vertices the map puts on one line or curve; a
/// vertex may lie on two, as a polygon's corners do). Each split replaces the edge's two faces by
/// four around the new vertex, which is interior, so the edges it makes each have an interior
/// end; splits repeat until no dividing edge is left. The surface is the same (the midpoint lies
/// on both faces); the input's vertices keep their ids and the new ones follow, in the order of
/// the splits. `None` when there is no dividing edge.
pub fn split_dividing_edges(
    mesh: &TriMesh,
    sides: &[Vec<u32>],
) -> Result<Option<TriMesh>, ConformalError> {
    Ok(split_dividing_edges_traced(mesh, sides)?.map(|s| s.mesh))
}

/// A mesh with its dividing edges split ([`split_dividing_edges_traced`]), and where each new
/// vertex and face came from.
#[derive(Clone, Debug)]
pub struct EdgeSplits {
    /// The split mesh: the input's vertices, then one per split.
    pub mesh: TriMesh,
    /// Per new vertex (vertex `n + i` for an input of `n` vertices), the two input vertices of the
    /// edge it is the midpoint of.
    pub ends: Vec<[u32; 2]>,
    /// Per face of `mesh`, the input face that holds it.
    pub face_origin: Vec<u32>,
}

/// [`split_dividing_edges`], with the ends of each split edge and the input face of each face.
pub fn split_dividing_edges_traced(
    mesh: &TriMesh,
    sides: &[Vec<u32>],
) -> Result<Option<EdgeSplits>, ConformalError> {
    let on = Membership::new(mesh.vertex_count(), sides);
    let mut positions = mesh.positions().to_vec();
    let mut triangles = mesh.triangles().to_vec();
    let mut face_origin: Vec<u32> = (0..triangles.len() as u32).collect();
    let mut ends = Vec::new();
    loop {
        // The face on the left of each directed edge.
        let mut left: HashMap<(u32, u32), usize> = HashMap::with_capacity(3 * triangles.len());
        for (f, t) in triangles.iter().enumerate() {
            for c in 0..3 {
                left.insert((t[c], t[(c + 1) % 3]), f);
            }
        }
        // At most one split per face in a round, so the faces a split rewrites are its own.
        let mut taken = vec![false; triangles.len()];
        let mut splits = Vec::new();
        for (f, t) in triangles.iter().enumerate() {
            for c in 0..3 {
                let (p, q) = (t[c], t[(c + 1) % 3]);
                if p > q || !on.share(p, q) {
                    continue;
                }
                if let Some(&g) = left.get(&(q, p)) {
                    if !taken[f] && !taken[g] {
                        taken[f] = true;
                        taken[g] = true;
                        splits.push((f, g, p, q));
                    }
                }
            }
        }
        if splits.is_empty() {
            break;
        }
        for (f, g, p, q) in splits {
            let m = positions.len() as u32;
            let (a, b) = (positions[p as usize], positions[q as usize]);
            positions.push([0, 1, 2].map(|k| 0.5 * (a[k] + b[k])));
            ends.push([p, q]);
            // Face f runs p -> q -> r, face g runs q -> p -> s.
            let apex = |t: [u32; 3]| t.into_iter().find(|&v| v != p && v != q).unwrap_or(p);
            let (r, s) = (apex(triangles[f]), apex(triangles[g]));
            triangles[f] = [p, m, r];
            triangles.push([m, q, r]);
            face_origin.push(face_origin[f]);
            triangles[g] = [q, m, s];
            triangles.push([m, p, s]);
            face_origin.push(face_origin[g]);
        }
    }
    if ends.is_empty() {
        return Ok(None);
    }
    Ok(Some(EdgeSplits {
        mesh: TriMesh::new(positions, triangles)?,
        ends,
        face_origin,
    }))
}

/// The disk `mesh` with the dividing edges of the sides of a polygonal `boundary` split
/// ([`split_dividing_edges`]): the sides run between the polygon's corners, or between the
/// vertices with a nonzero exterior angle. A straight side cannot hold the faces such an edge
/// cuts off (an ear's in the common case), so the map would flip or flatten them. `None` when
/// the boundary is not polygonal or no edge divides a side.
pub fn split_polygon_sides(
    mesh: &TriMesh,
    boundary: &DiskBoundary,
) -> Result<Option<TriMesh>, ConformalError> {
    let corners: Vec<u32> = match boundary {
        DiskBoundary::Polygon { corners, .. } => corners.iter().map(|&v| v as u32).collect(),
        DiskBoundary::Angles(angles) => angles
            .iter()
            .filter(|(_, a)| *a != 0.0)
            .map(|&(v, _)| v as u32)
            .collect(),
        DiskBoundary::Free | DiskBoundary::Disk => return Ok(None),
    };
    let topology = Topology::new(mesh)?;
    let Some(lp) = topology.boundary_loops.first() else {
        return Ok(None);
    };
    split_dividing_edges(mesh, &polygon_sides(lp, &corners))
}

/// The disk `mesh` with every interior edge joining two of its boundary vertices split
/// ([`split_dividing_edges`], the whole boundary loop as one side), for a conformal map onto
/// the unit disk: such a map opens the angle at a convex corner of the boundary towards a
/// straight one, and an ear (a face with two boundary edges) at that corner would have to open
/// with it, down to a sliver of its own (the corners of a square grid: qc distortion in the
/// thousands); split, the ear's corner angle is shared by two faces standing on an interior
/// vertex. `None` when no edge joins two boundary vertices through the interior.
pub fn split_circle_ears(mesh: &TriMesh) -> Result<Option<TriMesh>, ConformalError> {
    let topology = Topology::new(mesh)?;
    let Some(lp) = topology.boundary_loops.first() else {
        return Ok(None);
    };
    split_dividing_edges(mesh, std::slice::from_ref(lp))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square cut by its diagonal 0-3 into two counter-clockwise faces (vertices 0, 1,
    /// 2, 3 at (0, 0), (1, 0), (0, 1), (1, 1); boundary loop 0, 1, 3, 2).
    fn square() -> TriMesh {
        let (points, triangles) = koebe_testdata::unit_square_grid(1);
        TriMesh::from_planar(&points, triangles).unwrap()
    }

    #[test]
    fn the_diagonal_on_one_side_is_split_at_its_midpoint() {
        let mesh = square();
        // Corners 0 and 1: the side 1 -> 3 -> 2 -> 0 holds both ends of the diagonal.
        let sides = polygon_sides(&[0, 1, 3, 2], &[0, 1]);
        assert_eq!(sides, vec![vec![0, 1], vec![1, 3, 2, 0]]);
        let split = split_dividing_edges(&mesh, &sides).unwrap().unwrap();
        assert_eq!(split.vertex_count(), 5);
        assert_eq!(split.face_count(), 4);
        assert_eq!(split.positions()[4], [0.5, 0.5, 0.0]);
        let traced = split_dividing_edges_traced(&mesh, &sides).unwrap().unwrap();
        assert_eq!(traced.mesh.triangles(), split.triangles());
        assert_eq!(traced.ends, vec![[0, 3]]);
        // Each input face is cut in two, and the halves keep it as their origin.
        for (t, &f) in split.triangles().iter().zip(&traced.face_origin) {
            let input = mesh.triangles()[f as usize];
            assert!(
                t.iter().filter(|v| input.contains(v)).count() == 2 && t.contains(&4),
                "{t:?} in {input:?}"
            );
        }
        // The input's vertices keep their ids and places.
        assert_eq!(&split.positions()[..4], mesh.positions());
        // Every face keeps its orientation (positive area in the plane z = 0).
        for t in split.triangles() {
            let [a, b, c] = t.map(|v| split.positions()[v as usize]);
            let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            assert!(area > 0.0, "{t:?}");
        }
    }

    #[test]
    fn no_dividing_edge_means_no_split() {
        // Corners 1 and 2: vertex 0 lies on the side 2 -> 0 -> 1 only, vertex 3 on the side
        // 1 -> 3 -> 2 only, so the diagonal divides nothing.
        let sides = polygon_sides(&[0, 1, 3, 2], &[1, 2]);
        assert_eq!(sides, vec![vec![1, 3, 2], vec![2, 0, 1]]);
        assert!(split_dividing_edges(&square(), &sides).unwrap().is_none());
        // Corners 0 and 3: the diagonal joins two corners, which lie on both sides.
        let sides = polygon_sides(&[0, 1, 3, 2], &[0, 3]);
        assert!(split_dividing_edges(&square(), &sides).unwrap().is_some());
    }
}
