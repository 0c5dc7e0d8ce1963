//! Planar subgraphs of a radio graph with positions: the Delaunay triangulation of the nodes
//! (spade), the Gabriel graph and the relative neighbourhood graph restricted to radio links.
//!
//! Both planarizations are subgraphs of the Delaunay triangulation, hence planar; for a
//! unit-disk graph both are connected when the radio graph is (Bose, Morin, Stojmenovic,
//! Urrutia 2001), which is what face routing needs.

use crate::error::RouteError;
use crate::radio::Graph;
use spade::{DelaunayTriangulation, Point2, Triangulation};
use std::collections::HashMap;

/// Which planar subgraph of the radio graph to route faces on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum Planarization {
    /// Gabriel graph: a link `ab` whose disk with diameter `ab` holds no other node.
    #[default]
    Gabriel,
    /// Relative neighbourhood graph: a link `ab` with no node `w` closer to both `a` and `b`
    /// than they are to each other.
    RelativeNeighborhood,
}

/// Checks that no two nodes share a position; fails with [`RouteError::DuplicatePosition`]
/// naming the first pair.
pub fn check_distinct(positions: &[[f64; 2]]) -> Result<(), RouteError> {
    let mut seen: HashMap<[u64; 2], usize> = HashMap::with_capacity(positions.len());
    for (i, p) in positions.iter().enumerate() {
        // +0.0 and -0.0 are one position.
        let key = [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()];
        if let Some(&first) = seen.get(&key) {
            return Err(RouteError::DuplicatePosition {
                first,
                second: i,
                x: p[0],
                y: p[1],
            });
        }
        seen.insert(key, i);
    }
    Ok(())
}

/// The Delaunay triangulation of `positions` (#N, distinct, finite) as counter-clockwise
/// triangles of node indices (spade's stable bulk load keeps the node order). Fails with
/// [`RouteError::DuplicatePosition`] or [`RouteError::InvalidArgument`] if spade refuses a
/// position.
pub fn delaunay_triangles(positions: &[[f64; 2]]) -> Result<Vec<[u32; 3]>, RouteError> {
    check_distinct(positions)?;
    let points: Vec<Point2<f64>> = positions.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(points)
        .map_err(|e| RouteError::InvalidArgument(format!("Delaunay triangulation: {e:?}")))?;
    Ok(dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .collect())
}

/// The planar subgraph `kind` of `graph` for nodes at `positions` (#N), from the Delaunay
/// triangles `triangles` of the nodes ([`delaunay_triangles`]).
///
/// Gabriel: a Delaunay edge is Gabriel exactly when the corners opposite it in its (one or two)
/// triangles see it under an angle of at most 90 degrees; kept if it is a radio link. Relative
/// neighbourhood: a Gabriel link `ab` is dropped when a radio neighbour `w` of `a` or `b` has
/// `max(|aw|, |bw|) < |ab|` (for a unit-disk graph every node in that lune is a neighbour).
pub fn planar_subgraph(
    graph: &Graph,
    positions: &[[f64; 2]],
    triangles: &[[u32; 3]],
    kind: Planarization,
) -> Graph {
    let n = graph.node_count();
    let mut obtuse: HashMap<[u32; 2], bool> = HashMap::with_capacity(3 * triangles.len());
    for t in triangles {
        for c in 0..3 {
            let (a, b, w) = (t[(c + 1) % 3], t[(c + 2) % 3], t[c]);
            let (pa, pb, pw) = (
                positions[a as usize],
                positions[b as usize],
                positions[w as usize],
            );
            let dot = (pa[0] - pw[0]) * (pb[0] - pw[0]) + (pa[1] - pw[1]) * (pb[1] - pw[1]);
            let key = [a.min(b), a.max(b)];
            *obtuse.entry(key).or_insert(false) |= dot < 0.0;
        }
    }
    let gabriel: Vec<[u32; 2]> = obtuse
        .iter()
        .filter(|&(e, &o)| !o && graph.has_edge(e[0] as usize, e[1] as usize))
        .map(|(e, _)| *e)
        .collect();
    let Ok(gabriel) = Graph::from_edges(n, &gabriel) else {
        return Graph::from_edges(n, &[]).unwrap_or_else(|_| graph.clone());
    };
    match kind {
        Planarization::Gabriel => gabriel,
        Planarization::RelativeNeighborhood => gabriel.filter(|a, b| {
            let d2 = |i: usize, j: usize| {
                let (p, q) = (positions[i], positions[j]);
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
            };
            let ab = d2(a, b);
            !graph
                .neighbors(a)
                .iter()
                .chain(graph.neighbors(b))
                .map(|&w| w as usize)
                .any(|w| w != a && w != b && d2(a, w) < ab && d2(b, w) < ab)
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radio::tests::scattered;
    use crate::radio::{radio_graph, RadioModel};

    #[test]
    fn gabriel_and_rng_match_their_definitions() {
        let p = scattered(300);
        let g = radio_graph(&p, 1.5, RadioModel::UnitDisk, 0).unwrap();
        let t = delaunay_triangles(&p).unwrap();
        let gg = planar_subgraph(&g, &p, &t, Planarization::Gabriel);
        let rng = planar_subgraph(&g, &p, &t, Planarization::RelativeNeighborhood);
        let d2 = |i: usize, j: usize| (p[i][0] - p[j][0]).powi(2) + (p[i][1] - p[j][1]).powi(2);
        for [a, b] in g.edges() {
            let (a, b) = (a as usize, b as usize);
            let mid = [(p[a][0] + p[b][0]) / 2.0, (p[a][1] + p[b][1]) / 2.0];
            let r2 = d2(a, b) / 4.0;
            let in_disk = (0..p.len()).any(|w| {
                w != a && w != b && (p[w][0] - mid[0]).powi(2) + (p[w][1] - mid[1]).powi(2) < r2
            });
            assert_eq!(gg.has_edge(a, b), !in_disk, "Gabriel {a}-{b}");
            let in_lune = (0..p.len())
                .any(|w| w != a && w != b && d2(a, w) < d2(a, b) && d2(b, w) < d2(a, b));
            assert_eq!(rng.has_edge(a, b), !in_lune, "RNG {a}-{b}");
        }
        assert!(gg.require_connected().is_ok() && rng.require_connected().is_ok());
    }

    #[test]
    fn duplicate_positions_are_named() {
        let e = check_distinct(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]).unwrap_err();
        assert!(e.to_string().contains("nodes 0 and 2"), "{e}");
    }
}
