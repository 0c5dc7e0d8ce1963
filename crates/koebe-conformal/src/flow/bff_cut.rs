//! The cut and the layout of a linear cone flattening ([`super::bff_cone_flatten`]; Sawhney and
//! Crane, "Boundary First Flattening", ACM TOG 2017, section 5.2): the surface cut open to a
//! disk through its cones, the boundary curve of the cut disk from the conformal factor (edge
//! lengths `e^{(u_i + u_j)/2} l_ij`, exterior angles `kappa + (L u)`), closed with one length per
//! surface edge, the harmonic extension inside, and the seam gap of the result.

use super::FlowError;
use crate::disk::{extend_harmonically, DiskDomain, InteriorDirichlet};
use crate::seam_repair::layout_edges_by_surface_edge;
use koebe_discrete::homology::{cut_along, shortest_seam, CutMesh};
use koebe_linalg::mul_vec;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::{Surface, TriMesh};
use std::collections::HashMap;

/// The surface cut open to a disk through the cones: along the edges flagged in `start` (none,
/// or a cut graph of a torus) and shortest edge paths joining every cone, one at a time, to what
/// is cut already or to `roots` (the boundary of a disk, the first cone of a sphere).
pub(super) fn cut_through(
    mesh: &TriMesh,
    he: &HalfedgeMesh,
    mut cut: Vec<bool>,
    roots: &[u32],
    cones: &[(usize, f64)],
) -> Result<CutMesh, FlowError> {
    let ev = he.edge_vertices();
    let mut tree: Vec<u32> = roots.to_vec();
    for (e, &on) in cut.iter().enumerate() {
        if on {
            tree.extend(ev[e]);
        }
    }
    tree.sort_unstable();
    tree.dedup();
    let mut left: Vec<u32> = cones
        .iter()
        .map(|c| c.0 as u32)
        .filter(|c| tree.binary_search(c).is_err())
        .collect();
    while !left.is_empty() {
        let path = shortest_seam(mesh, he, &tree, &left)?;
        for (e, &on) in path.iter().enumerate() {
            if on {
                cut[e] = true;
                tree.extend(ev[e]);
            }
        }
        tree.sort_unstable();
        tree.dedup();
        left.retain(|c| tree.binary_search(c).is_err());
    }
    Ok(cut_along(mesh, he, &cut)?)
}

/// The layout of the cut disk with the conformal factor `u` (module documentation), and the
/// factorizations it made.
pub(super) fn lay_out_cut(cut: &CutMesh, u: &[f64]) -> Result<(Vec<[f64; 2]>, usize), FlowError> {
    let disk = &cut.mesh;
    let surface = Surface::new(disk)?;
    let (domain, laplacian) = DiskDomain::with_laplacian(&surface).map_err(|e| {
        FlowError::InvalidArgument(format!("the surface cut through the cones: {e}"))
    })?;
    let u_d: Vec<f64> = cut.original_vertex.iter().map(|&v| u[v as usize]).collect();
    let kappa = domain.angle_defects(disk);
    let lu = mul_vec(&laplacian, &u_d);
    let loop_ = &domain.boundary;
    let m = loop_.len();
    let lengths = domain.boundary_edge_lengths(disk);
    let scaled: Vec<f64> = (0..m)
        .map(|k| (0.5 * (u_d[loop_[k]] + u_d[loop_[(k + 1) % m]])).exp() * lengths[k])
        .collect();
    let mut phi = 0.0;
    let tangents: Vec<[f64; 2]> = (0..m)
        .map(|k| {
            if k > 0 {
                let v = loop_[k];
                phi += kappa[v] + lu[v];
            }
            [phi.cos(), phi.sin()]
        })
        .collect();
    // One length per surface edge: the loop edges grouped by their surface edge.
    let mut group_of = HashMap::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for k in 0..m {
        let (a, b) = (
            cut.original_vertex[loop_[k]],
            cut.original_vertex[loop_[(k + 1) % m]],
        );
        let g = *group_of.entry((a.min(b), a.max(b))).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(k);
    }
    // Minimise sum_g (L_g - l~_g)^2 / l_g subject to sum_g T_g L_g = 0, T_g the sum of the
    // tangents of the group's edges: L_g = l~_g - l_g T_g . lambda.
    let mut gram = [[0.0; 2]; 2];
    let mut r = [0.0; 2];
    let group_tangent = |g: &[usize]| {
        g.iter().fold([0.0, 0.0], |s, &k| {
            [s[0] + tangents[k][0], s[1] + tangents[k][1]]
        })
    };
    for g in &groups {
        let t = group_tangent(g);
        let (l, lt) = (lengths[g[0]], scaled[g[0]]);
        for a in 0..2 {
            r[a] += t[a] * lt;
            for b in 0..2 {
                gram[a][b] += l * t[a] * t[b];
            }
        }
    }
    // The Gram matrix is singular where the cut's sides are related by translations alone (a
    // torus without cones: every group's tangents cancel, and the curve closes as it is), so it
    // is inverted on its eigenvalues above round-off of its scale `sum_g l_g |g|` only.
    let scale: f64 = groups.iter().map(|g| lengths[g[0]] * g.len() as f64).sum();
    let lambda = pseudo_solve(gram, r, 1e-12 * scale);
    let mut closed = vec![0.0; m];
    let mut stretch: f64 = 0.0;
    for g in &groups {
        let t = group_tangent(g);
        let l = scaled[g[0]] - lengths[g[0]] * (t[0] * lambda[0] + t[1] * lambda[1]);
        stretch = stretch.max((l / scaled[g[0]] - 1.0).abs());
        for &k in g {
            closed[k] = l;
        }
    }
    // The closure is a small correction of the lengths the conformal factor gives; one that
    // changes a length by half of it or more (or makes it negative) is no correction: the
    // cut's sides are related by motions too close to translations for the turning angles
    // alone to close the curve (a torus whose cones carry little curvature).
    if stretch.is_nan() || stretch >= MAX_CLOSURE_STRETCH {
        return Err(FlowError::InvalidArgument(format!(
            "the linear flattening's boundary does not close by a small change of lengths (one \
             would change by {:.0}%): the cones carry too little curvature for it; CETM \
             (--method cetm) finds the metric",
            100.0 * stretch
        )));
    }
    let mut p = [0.0; 2];
    let curve: Vec<[f64; 2]> = (0..m)
        .map(|k| {
            let here = p;
            p = [
                p[0] + closed[k] * tangents[k][0],
                p[1] + closed[k] * tangents[k][1],
            ];
            here
        })
        .collect();
    let dirichlet = InteriorDirichlet::new(&laplacian, &domain)?;
    let uv = extend_harmonically(&dirichlet, &domain, &curve);
    crate::disk::check_result(&uv, "bff cone flattening")?;
    Ok((uv, dirichlet.factorizations()))
}

/// The largest relative change of a length the closure of the boundary curve may make.
const MAX_CLOSURE_STRETCH: f64 = 0.5;

/// `G^+ r` for the symmetric 2 by 2 `G`: its eigenvalues below `floor` (and their directions)
/// left out.
fn pseudo_solve(g: [[f64; 2]; 2], r: [f64; 2], floor: f64) -> [f64; 2] {
    let (a, b, d) = (g[0][0], g[0][1], g[1][1]);
    let mean = 0.5 * (a + d);
    let radius = (0.5 * (a - d)).hypot(b);
    let mut x = [0.0; 2];
    for lambda in [mean + radius, mean - radius] {
        if !lambda.is_finite() || lambda <= floor {
            continue;
        }
        // An eigenvector of G for lambda (either row of G - lambda I gives one).
        let v = if (a - lambda).abs() + b.abs() >= (d - lambda).abs() + b.abs() {
            [b, lambda - a]
        } else {
            [lambda - d, b]
        };
        let n = v[0].hypot(v[1]);
        let v = if n > 0.0 {
            [v[0] / n, v[1] / n]
        } else if radius == 0.0 && lambda == mean + radius {
            // G = lambda I: every direction; take both axes, once.
            return [r[0] / lambda, r[1] / lambda];
        } else {
            continue;
        };
        let c = (v[0] * r[0] + v[1] * r[1]) / lambda;
        x = [x[0] + c * v[0], x[1] + c * v[1]];
    }
    x
}

/// A rotation (unit complex) with the far ends of the edge pair it came from.
type Motion = ([f64; 2], u32, u32);

/// The seam gap of a cut layout (see [`super::BffConeFlattening::seam_gap`]): for each pair of copies
/// `(c1, c2)` of a cut vertex other than a cone (flagged per surface vertex in `is_cone`), the
/// rigid motions that map a copy of an edge at `c1` onto its
/// twin at `c2` must be one motion; the gap is the largest distance between the image of an edge's
/// far end under another such motion and its twin's far end.
pub fn seam_gap(mesh: &TriMesh, uv: &[[f64; 2]], original_vertex: &[u32], is_cone: &[bool]) -> f64 {
    let twins = layout_edges_by_surface_edge(mesh, original_vertex);
    // Per ordered pair of copies (c1, c2) of one vertex: the motions (rotation, and the edge it
    // came from as (far end at c1, far end at c2)).
    let mut motions: HashMap<(u32, u32), Vec<Motion>> = HashMap::new();
    let z = |a: u32, b: u32| {
        let (p, q) = (uv[a as usize], uv[b as usize]);
        [q[0] - p[0], q[1] - p[1]]
    };
    for list in twins.values() {
        let [(c1, d1), (c2, d2)] = list.as_slice() else {
            continue;
        };
        for (a1, b1, a2, b2) in [(c1, d1, c2, d2), (d1, c1, d2, c2)] {
            // A cone inside a cut path joins two paths whose motions differ by its holonomy.
            if a1 == a2 || is_cone[original_vertex[*a1 as usize] as usize] {
                continue;
            }
            let (e1, e2) = (z(*a1, *b1), z(*a2, *b2));
            let n1 = e1[0].hypot(e1[1]);
            if n1 == 0.0 {
                continue;
            }
            // The rotation taking e1 to e2's direction (unit), kept with both ends.
            let rot = [
                (e2[0] * e1[0] + e2[1] * e1[1]) / (n1 * e2[0].hypot(e2[1])),
                (e2[1] * e1[0] - e2[0] * e1[1]) / (n1 * e2[0].hypot(e2[1])),
            ];
            motions.entry((*a1, *a2)).or_default().push((rot, *b1, *b2));
        }
    }
    let mut gap: f64 = 0.0;
    for (&(a1, a2), list) in &motions {
        for &(rot, _, _) in list {
            for &(_, b1, b2) in list {
                let d = z(a1, b1);
                let image = [
                    uv[a2 as usize][0] + rot[0] * d[0] - rot[1] * d[1],
                    uv[a2 as usize][1] + rot[1] * d[0] + rot[0] * d[1],
                ];
                let q = uv[b2 as usize];
                gap = gap.max((image[0] - q[0]).hypot(image[1] - q[1]));
            }
        }
    }
    gap
}
