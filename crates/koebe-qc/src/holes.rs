//! Inner holes of a disk-like surface closed for the disk domain: a face scan with open eyes and
//! mouth is a disk with holes; each hole but the outer boundary is filled by the triangulation of
//! its rim of least total perimeter (dynamic programming over the rim's sub-polygons, as in
//! Barequet and Sharir, "Filling gaps in the boundary of a polyhedron", CAGD 12(2), 1995): a
//! slit-like mouth is zipped shut lip to lip, an eye gets no needle-like fan. A rim too long
//! for the cubic-time search gets a fan around its centroid. The surface's own vertices and
//! faces keep their numbers (the new ones come after them), so landmarks on a rim become
//! interior landmarks.

use crate::error::QcError;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;

/// A surface with its inner holes filled.
#[derive(Clone, Debug, PartialEq)]
pub struct FilledHoles {
    /// The surface with one fan per filled hole, its vertices and faces first.
    pub mesh: TriMesh,
    /// How many holes were filled.
    pub holes: usize,
}

/// Longest rim triangulated by the perimeter search; longer ones get a fan.
const MAX_SEARCHED_RIM: usize = 400;

/// Fills every boundary loop of `mesh` but the longest (in 3D length), see the module
/// documentation; `None` when the mesh has at most one boundary loop.
///
/// Fails with [`QcError::Mesh`] if the mesh's topology cannot be read.
pub fn fill_inner_holes(mesh: &TriMesh) -> Result<Option<FilledHoles>, QcError> {
    let topology = Topology::new(mesh)?;
    let loops = &topology.boundary_loops;
    if loops.len() < 2 {
        return Ok(None);
    }
    let length = |l: &[u32]| -> f64 {
        (0..l.len())
            .map(|i| {
                let (p, q) = (
                    mesh.position(l[i] as usize),
                    mesh.position(l[(i + 1) % l.len()] as usize),
                );
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .sum()
    };
    let outer = (0..loops.len())
        .max_by(|&a, &b| length(&loops[a]).total_cmp(&length(&loops[b])))
        .unwrap_or(0);
    let mut edges = std::collections::HashSet::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edges.insert((a.min(b), a.max(b)));
        }
    }
    let mut positions = mesh.positions().to_vec();
    let mut triangles = mesh.triangles().to_vec();
    for (k, rim) in loops.iter().enumerate() {
        if k == outer {
            continue;
        }
        if rim.len() <= MAX_SEARCHED_RIM {
            if let Some(fill) = least_perimeter_fill(mesh, rim, &edges) {
                triangles.extend(fill);
                continue;
            }
        }
        let n = rim.len() as f64;
        let mut centre = [0.0; 3];
        for &v in rim {
            let p = mesh.position(v as usize);
            for c in 0..3 {
                centre[c] += p[c] / n;
            }
        }
        let c = positions.len() as u32;
        positions.push(centre);
        // The loop runs along its faces' sides (a, b); the fan's face takes the side (b, a).
        for i in 0..rim.len() {
            triangles.push([rim[(i + 1) % rim.len()], rim[i], c]);
        }
    }
    Ok(Some(FilledHoles {
        mesh: TriMesh::new(positions, triangles)?,
        holes: loops.len() - 1,
    }))
}

/// The triangulation of the polygon `rim` (no new vertices) of least total perimeter, each
/// triangle oriented against the rim (so it continues the surface), never using as a diagonal an
/// edge the mesh already has; `None` if every triangulation would.
fn least_perimeter_fill(
    mesh: &TriMesh,
    rim: &[u32],
    edges: &std::collections::HashSet<(u32, u32)>,
) -> Option<Vec<[u32; 3]>> {
    let n = rim.len();
    let length = |i: usize, j: usize| -> f64 {
        let (a, b) = (rim[i], rim[j]);
        if j != i + 1 && !(i == 0 && j == n - 1) && edges.contains(&(a.min(b), a.max(b))) {
            return f64::INFINITY;
        }
        let (p, q) = (mesh.position(a as usize), mesh.position(b as usize));
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    // cost[i][j]: least perimeter of a triangulation of the sub-polygon rim[i..=j]; split[i][j]
    // its apex.
    let mut cost = vec![vec![0.0f64; n]; n];
    let mut split = vec![vec![0usize; n]; n];
    for gap in 2..n {
        for i in 0..n - gap {
            let j = i + gap;
            let base = length(i, j);
            let (best, apex) = (i + 1..j)
                .map(|k| {
                    let c = cost[i][k] + cost[k][j] + base + length(i, k) + length(k, j);
                    (c, k)
                })
                .fold((f64::INFINITY, i + 1), |a, b| if b.0 < a.0 { b } else { a });
            cost[i][j] = best;
            split[i][j] = apex;
        }
    }
    if !cost[0][n - 1].is_finite() {
        return None;
    }
    let mut out = Vec::with_capacity(n - 2);
    let mut stack = vec![(0, n - 1)];
    while let Some((i, j)) = stack.pop() {
        if j < i + 2 {
            continue;
        }
        let k = split[i][j];
        out.push([rim[j], rim[k], rim[i]]);
        stack.push((i, k));
        stack.push((k, j));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_annulus_gets_its_hole_closed() {
        // A 4 by 4 grid of vertices over [0, 3]^2 without its centre cell: an annulus.
        let mut positions = Vec::new();
        for j in 0..4 {
            for i in 0..4 {
                positions.push([i as f64, j as f64, 0.0]);
            }
        }
        let mut triangles = Vec::new();
        for j in 0..3u32 {
            for i in 0..3u32 {
                if (i, j) == (1, 1) {
                    continue;
                }
                let a = j * 4 + i;
                triangles.push([a, a + 1, a + 5]);
                triangles.push([a, a + 5, a + 4]);
            }
        }
        let mesh = TriMesh::new(positions, triangles).unwrap();
        let filled = fill_inner_holes(&mesh).unwrap().unwrap();
        assert_eq!(filled.holes, 1);
        // The square hole's rim of four vertices takes two triangles and no new vertex.
        assert_eq!(filled.mesh.vertex_count(), 16);
        assert_eq!(filled.mesh.face_count(), 16 + 2);
        let topology = Topology::new(&filled.mesh).unwrap();
        assert_eq!(topology.boundary_loops.len(), 1);
        assert_eq!(topology.euler_characteristic, 1);
        assert!(topology.orientable);
        assert!(fill_inner_holes(&filled.mesh).unwrap().is_none());
    }
}
