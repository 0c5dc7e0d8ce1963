//! The fundamental polygon: a closed surface cut open to a disk, laid out in the Poincare disk
//! triangle by triangle with a hyperbolic metric, and the sides of its boundary.
//!
//! Layout: `koebe_discrete::intrinsic::layout_hyperbolic` develops the metric face by face by
//! Poincare disk isometries across the uncut edges, starting from a chosen centre face (renumbered
//! to be face 0); the result is then moved by the isometry that takes the Euclidean centroid of
//! that face to the origin.
//!
//! Sides: the boundary loop of the cut mesh runs along the cut graph, each cut edge twice. The
//! polygon's corners are the copies of the cut graph's branch vertices (cut degree other than
//! 2), its sides the runs of boundary edges between them; each side is glued to the side that
//! holds the twins of its edges.

use super::mobius::DiskMobius;
use crate::error::ConformalError;
use koebe_discrete::homology::CutMesh;
use koebe_discrete::intrinsic::{layout_hyperbolic, poincare_distance, IntrinsicTriangulation};
use koebe_mesh::connectivity::{Halfedge, HalfedgeMesh};
use std::collections::VecDeque;

/// A cut surface laid out in the Poincare disk.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskLayout {
    /// Position of every vertex of the cut mesh in the Poincare disk, `[re, im]`.
    pub positions: Vec<[f64; 2]>,
    /// The face whose centroid was moved to the origin.
    pub root_face: usize,
    /// Faces whose laid-out corners run clockwise or are collinear (Euclidean orientation of
    /// the three points in the disk, which is the orientation of the hyperbolic triangle).
    pub flipped_faces: usize,
    /// The largest `|d(z_i, z_j) - l_ij|` over the sides of every face: how well the layout
    /// reproduces the metric.
    pub length_error: f64,
}

/// Lays out the cut mesh `cut` of the closed surface with connectivity `he` in the Poincare
/// disk with hyperbolic edge lengths `lengths` (#E of `he`), centred at `root_face` (`None`: the
/// middle of the dual graph); see the module documentation.
///
/// Fails with [`ConformalError::CountMismatch`] if `lengths` is not #E long, with
/// [`ConformalError::InvalidArgument`] for a root face out of range or a face whose lengths are
/// not a hyperbolic triangle, and with [`ConformalError::NonFiniteResult`] if a vertex is not
/// reached or leaves the disk.
pub fn layout_cut_mesh(
    cut: &CutMesh,
    he: &HalfedgeMesh,
    lengths: &[f64],
    root_face: Option<usize>,
) -> Result<DiskLayout, ConformalError> {
    if lengths.len() != he.edge_count() {
        return Err(ConformalError::CountMismatch {
            what: "edge lengths",
            expected: he.edge_count(),
            found: lengths.len(),
        });
    }
    let nf = he.face_count();
    let tri = cut.mesh.triangles();
    let fe = he.face_edges();
    let face_lengths = |f: usize| fe[f].map(|e| lengths[e as usize]);
    let neighbours = |f: usize| {
        (0..3).filter_map(move |k| {
            let h = he.face_halfedge(f, k);
            let g = he.twin(h)?;
            (!cut.is_cut_edge[he.edge(h).index()]).then_some((h, g))
        })
    };
    let root_face = match root_face {
        Some(f) if f < nf => f,
        Some(f) => {
            return Err(ConformalError::InvalidArgument(format!(
                "root face {f} out of range ({nf} faces)"
            )))
        }
        None => middle_face(nf, &neighbours),
    };
    // The development starts at face 0: renumber so that the root face comes first (swap it
    // with face 0). Far from the origin the disk's coordinates lose digits (a point at distance
    // d is 1 - |z| ~ 2 e^{-d} from the circle), so starting in the middle keeps the polygon, and
    // the generators' entries, small: on the genus-4 double of the bundled eight the relation
    // error is 3e-9 from the middle against 4e-8 from face 0.
    let old_face = |f: usize| {
        if f == 0 {
            root_face
        } else if f == root_face {
            0
        } else {
            f
        }
    };
    let triangles: Vec<[u32; 3]> = (0..nf).map(|f| he.triangles()[old_face(f)]).collect();
    let sides: Vec<[f64; 3]> = (0..nf).map(|f| face_lengths(old_face(f))).collect();
    let triangulation =
        IntrinsicTriangulation::from_face_lengths(he.vertex_count(), &triangles, &sides)?;
    let mut is_cut = vec![false; triangulation.edge_count()];
    for f in 0..nf {
        for c in 0..3 {
            let old = he.edge(Halfedge((3 * old_face(f) + c) as u32)).index();
            is_cut[triangulation.edge(3 * f + c)] = cut.is_cut_edge[old];
        }
    }
    let developed = layout_hyperbolic(&triangulation, Some(&is_cut))?;
    let mut positions: Vec<Option<[f64; 2]>> = vec![None; cut.mesh.vertex_count()];
    for (f, corners) in developed.corners.iter().enumerate() {
        let t = tri[old_face(f)];
        for c in 0..3 {
            positions[t[c] as usize].get_or_insert(corners[c]);
        }
    }
    let mut out = Vec::with_capacity(positions.len());
    for (v, p) in positions.iter().enumerate() {
        match p {
            Some(z) if z[0].is_finite() && z[1].is_finite() => out.push(*z),
            _ => {
                return Err(ConformalError::NonFiniteResult {
                    method: "Poincare disk layout",
                    vertex: v,
                })
            }
        }
    }
    let t = tri[root_face];
    let centroid = [0, 1].map(|k| (0..3).map(|c| out[t[c] as usize][k]).sum::<f64>() / 3.0);
    let centre = DiskMobius::to_origin(centroid);
    for z in &mut out {
        *z = centre.apply(*z);
    }
    let outside = |z: &[f64; 2]| {
        let r2 = z[0] * z[0] + z[1] * z[1];
        r2.is_nan() || r2 >= 1.0
    };
    if let Some(v) = out.iter().position(outside) {
        return Err(ConformalError::NonFiniteResult {
            method: "Poincare disk layout (a vertex left the disk)",
            vertex: v,
        });
    }
    let mut flipped_faces = 0;
    let mut length_error: f64 = 0.0;
    for (f, t) in tri.iter().enumerate() {
        let z = t.map(|v| out[v as usize]);
        let area2 =
            (z[1][0] - z[0][0]) * (z[2][1] - z[0][1]) - (z[1][1] - z[0][1]) * (z[2][0] - z[0][0]);
        if area2.is_nan() || area2 <= 0.0 {
            flipped_faces += 1;
        }
        let l = face_lengths(f);
        for c in 0..3 {
            let d = poincare_distance(z[(c + 1) % 3], z[(c + 2) % 3]);
            length_error = length_error.max((d - l[c]).abs());
        }
    }
    Ok(DiskLayout {
        positions: out,
        root_face,
        flipped_faces,
        length_error,
    })
}

/// A face near the middle of the dual graph given by `neighbours`: the middle of the path
/// between the ends of a double breadth-first sweep.
pub(crate) fn middle_face<I>(nf: usize, neighbours: &impl Fn(usize) -> I) -> usize
where
    I: Iterator<Item = (Halfedge, Halfedge)>,
{
    let sweep = |start: usize| {
        let mut parent = vec![usize::MAX; nf];
        parent[start] = start;
        let mut queue = VecDeque::from([start]);
        let mut last = start;
        while let Some(f) = queue.pop_front() {
            last = f;
            for (_, g) in neighbours(f) {
                let f2 = g.face();
                if parent[f2] == usize::MAX {
                    parent[f2] = f;
                    queue.push_back(f2);
                }
            }
        }
        (last, parent)
    };
    if nf == 0 {
        return 0;
    }
    let (a, _) = sweep(0);
    let (b, parent) = sweep(a);
    let mut path = vec![b];
    let mut f = b;
    while f != a && path.len() <= nf {
        f = parent[f];
        path.push(f);
    }
    path[path.len() / 2]
}

/// One side of the fundamental polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonSide {
    /// The halfedges along the side (halfedge `3 f + c` of the cut mesh, which is the same
    /// halfedge of the input mesh), in the order of the counter-clockwise boundary walk.
    pub halfedges: Vec<u32>,
    /// The side it is glued to.
    pub partner: usize,
}

/// The sides of the fundamental polygon bounded by the single boundary loop of the cut mesh
/// `cut` (of the closed surface with connectivity `he`), counter-clockwise, starting at a
/// polygon corner.
///
/// Fails with [`ConformalError::Topology`] if the cut mesh does not have exactly one boundary
/// loop, and with the halfedge errors of `koebe-mesh` if it is not a manifold.
pub fn polygon_sides(cut: &CutMesh, he: &HalfedgeMesh) -> Result<Vec<PolygonSide>, ConformalError> {
    let cut_he = HalfedgeMesh::new(&cut.mesh)?;
    let loops = cut_he.boundary_loops();
    let [boundary] = loops.as_slice() else {
        return Err(ConformalError::internal_topology(
            "fundamental polygon",
            "a surface cut open to a disk with one boundary loop",
            format!("a cut mesh with {} boundary loops", loops.len()),
        ));
    };
    let mut cut_degree = vec![0u32; he.vertex_count()];
    for (e, &[a, b]) in he.edge_vertices().iter().enumerate() {
        if cut.is_cut_edge[e] {
            cut_degree[a as usize] += 1;
            cut_degree[b as usize] += 1;
        }
    }
    let is_corner = |h: Halfedge| cut_degree[he.vertex(h) as usize] != 2;
    let n = boundary.len();
    let start = (0..n).find(|&k| is_corner(boundary[k])).unwrap_or(0);
    let mut sides: Vec<Vec<u32>> = Vec::new();
    for k in 0..n {
        let h = boundary[(start + k) % n];
        if k == 0 || is_corner(h) {
            sides.push(Vec::new());
        }
        if let Some(side) = sides.last_mut() {
            side.push(h.0);
        }
    }
    let mut side_of = vec![usize::MAX; he.halfedge_count()];
    for (s, side) in sides.iter().enumerate() {
        for &h in side {
            side_of[h as usize] = s;
        }
    }
    let mut out = Vec::with_capacity(sides.len());
    for (s, halfedges) in sides.into_iter().enumerate() {
        let partner = halfedges
            .first()
            .and_then(|&h| he.twin(Halfedge(h)))
            .map(|g| side_of[g.index()])
            .filter(|&p| p != usize::MAX);
        let Some(partner) = partner else {
            return Err(ConformalError::internal_topology(
                "fundamental polygon",
                "every boundary side of the cut mesh glued to another",
                format!("side {s} without a partner"),
            ));
        };
        out.push(PolygonSide { halfedges, partner });
    }
    Ok(out)
}
