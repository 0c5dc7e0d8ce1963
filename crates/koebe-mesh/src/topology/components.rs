//! Per-component counts of a mesh: for every connected component of the faces, its referenced
//! vertices, edges, faces, boundary loops, Euler characteristic and genus, so that a mesh of several
//! components has a genus per component (`chi_c = 2 - 2 g_c - b_c`) and in total.

use super::{head, tail, Parts};

/// The topology of one connected component of the faces (see [`super::Topology::component_topology`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ComponentTopology {
    /// Number of vertices that the component's faces use.
    pub vertices: usize,
    /// Number of distinct undirected edges of the component's faces.
    pub edges: usize,
    /// Number of triangles in the component.
    pub faces: usize,
    /// Number of boundary loops of the component (loops of [`super::Topology::boundary_loops`]
    /// whose vertices lie in it).
    pub boundary_loops: usize,
    /// `V_c - E_c + F_c` on the component's own vertices, edges and faces.
    pub euler_characteristic: i64,
    /// Genus `g_c` from `chi_c = 2 - 2 g_c - b_c`, given when the mesh is a manifold and the
    /// component is orientable.
    pub genus: Option<i64>,
}

/// Per-component counts from the face labels.
///
/// - `vertex_count`: #V; `triangles`: #F triangles; `boundary_loops`: the mesh's loops as vertex
///   sequences; `edges`: the mesh's total edge count (used as is when there is one component);
/// - `parts`: the face labels in `0..components`, the labels of the components that cannot be
///   oriented (no genus for them) and whether the mesh is a manifold (then an edge count follows
///   from the faces and boundary sides, `E_c = (3 F_c + B_c) / 2`; otherwise edges are counted as
///   distinct vertex pairs, and no component has a genus).
///
/// Returns one entry per component, in label order.
pub(super) fn component_topology(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    boundary_loops: &[Vec<u32>],
    edges: usize,
    parts: &Parts,
) -> Vec<ComponentTopology> {
    let (components, face_component) = (parts.components, &parts.face_component);
    let (manifold, non_orientable) = (parts.manifold, &parts.non_orientable);
    let mut faces = vec![0usize; components];
    let mut vertex_label = vec![u32::MAX; vertex_count];
    for (t, &c) in triangles.iter().zip(face_component) {
        faces[c as usize] += 1;
        for &v in t {
            vertex_label[v as usize] = c;
        }
    }
    let mut vertices = vec![0usize; components];
    for &c in vertex_label.iter().filter(|&&c| c != u32::MAX) {
        vertices[c as usize] += 1;
    }
    let mut loops = vec![0usize; components];
    let mut boundary_sides = vec![0usize; components];
    for lp in boundary_loops {
        if let Some(&c) = lp.first().and_then(|&v| vertex_label.get(v as usize)) {
            if let Some(n) = loops.get_mut(c as usize) {
                *n += 1;
                boundary_sides[c as usize] += lp.len();
            }
        }
    }
    let edge_counts: Vec<usize> = if components == 1 {
        vec![edges]
    } else if manifold {
        (0..components)
            .map(|c| (3 * faces[c] + boundary_sides[c]) / 2)
            .collect()
    } else {
        distinct_edges_per_component(triangles, face_component, components)
    };
    (0..components)
        .map(|c| {
            let euler_characteristic = vertices[c] as i64 - edge_counts[c] as i64 + faces[c] as i64;
            let orientable = !non_orientable.contains(&(c as u32));
            let twice = 2 - loops[c] as i64 - euler_characteristic;
            let genus =
                (manifold && orientable && twice >= 0 && twice % 2 == 0).then_some(twice / 2);
            ComponentTopology {
                vertices: vertices[c],
                edges: edge_counts[c],
                faces: faces[c],
                boundary_loops: loops[c],
                euler_characteristic,
                genus,
            }
        })
        .collect()
}

/// Distinct unordered vertex pairs of each component's faces (any mesh), by sorting
/// `(component, low, high)` keys.
fn distinct_edges_per_component(
    triangles: &[[u32; 3]],
    face_component: &[u32],
    components: usize,
) -> Vec<usize> {
    let mut keys: Vec<(u32, u32, u32)> = Vec::with_capacity(3 * triangles.len());
    for (f, &c) in face_component.iter().enumerate() {
        for k in 0..3 {
            let h = (3 * f + k) as u32;
            let (a, b) = (tail(triangles, h), head(triangles, h));
            if a != b {
                keys.push((c, a.min(b), a.max(b)));
            }
        }
    }
    keys.sort_unstable();
    keys.dedup();
    let mut counts = vec![0usize; components];
    for (c, _, _) in keys {
        counts[c as usize] += 1;
    }
    counts
}
