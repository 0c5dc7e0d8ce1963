//! Linear cone flattening of a closed genus-0 surface by boundary first flattening (Sawhney and
//! Crane, "Boundary First Flattening", ACM TOG 2017, section 5.2 on cones): a few linear solves
//! where [`super::cone_flatten`] runs CETM's Newton iterations once per cone.
//!
//! - The conformal factor solves the linearised curvature equation `L u = K~ - K` (the cotan
//!   Laplacian `L`, positive semidefinite; `K` the angle defects; `K~` the cone curvatures, 0
//!   elsewhere), with `u = 0` at one vertex (the pinned cone `s`): one factorization of `L`
//!   without `s`.
//! - Automatic cones (the greedy placement of Ben-Chen, Gotsman and Bunin 2008, as BFF does it):
//!   with the cones `C` held at `u = 0`, the flattening `L u = -K` off `C` gives each cone the
//!   curvature `K~_c = K_c + (L u)_c`; the next cone goes where `|u|` is largest. Adding a cone
//!   costs one solve with the same factor: `u = u_0 + sum_c alpha_c g_c`, `g_c = L^{-1} e_c`, with
//!   the `alpha` that make `u_c = 0` (a `|C|` by `|C|` system).
//! - The surface is cut along shortest edge paths joining the cones into a tree, which leaves a
//!   disk `D`. On `D` the same `u` gives the boundary data: lengths `e^{(u_i + u_j)/2} l_ij`
//!   and exterior angles `kappa~ = kappa + (L_D u)` (the Dirichlet-to-Neumann map), whose two
//!   values at the two copies of a cut vertex sum to its `K~` (0 off the cones), so the two sides
//!   of every cut path turn alike. The boundary curve is closed by the least change of the
//!   lengths in the norm `sum (l* - l~)^2 / l`, one length per edge of the surface (the two
//!   copies of a cut edge keep one length), so the sides of the cut stay congruent; the interior
//!   is the harmonic extension of the curve.
//! - Faces the layout flips are mended by [`crate::seam_repair`], which keeps the seam.

use super::cones::round_cones;
use super::{ConePlacement, FlowError};
use crate::disk::{extend_harmonically, DiskDomain, InteriorDirichlet, Slot};
use crate::fold_repair::FoldRepair;
use crate::seam_repair::{layout_edges_by_surface_edge, repair_seamed_folds};
use koebe_discrete::cotan_laplacian;
use koebe_discrete::homology::{cut_along, shortest_seam, CutMesh};
use koebe_linalg::mul_vec;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::{Surface, TriMesh};
use std::collections::HashMap;
use std::f64::consts::TAU;

/// A linear cone flattening (module documentation).
#[derive(Clone, Debug)]
pub struct BffConeFlattening {
    /// The cones as `(vertex, curvature K~)`, radians, summing to `4 pi`.
    pub cones: Vec<(usize, f64)>,
    /// The conformal factor per vertex of the surface (`u = 0` at the first cone).
    pub u: Vec<f64>,
    /// `max |K + L u - K~|` over the vertices: the residual of the linear solve.
    pub residual: f64,
    /// The surface cut open along the tree through the cones.
    pub cut: CutMesh,
    /// Position of every vertex of `cut.mesh`.
    pub uv: Vec<[f64; 2]>,
    /// The largest distance, over the pairs of copies of a cut edge, between where the rigid
    /// motion of one pair of copies of the cut's vertices puts another and where it is (0 for
    /// sides related by one motion per cut path).
    pub seam_gap: f64,
    /// What the fold repair did.
    pub fold_repair: FoldRepair,
    /// Sparse Cholesky factorizations (one of the surface without the pinned cone, one of the
    /// cut disk's interior).
    pub factorizations: usize,
}

/// Flattens the closed genus-0 `mesh` with cones `placement` (module documentation); greedy
/// cone curvatures are rounded to multiples of `quantum` when one is given (keeping their sum).
///
/// Fails with [`FlowError::InvalidArgument`] unless `mesh` is a closed genus-0 surface, for
/// fewer than 2 cones, for a cone whose angle would not be positive, or when the cut is not a
/// disk; [`FlowError::InvalidTarget`] for a given cone out of range, repeated or not finite;
/// [`FlowError::GaussBonnet`] for given curvatures that do not sum to `4 pi`; and
/// [`FlowError::Linalg`] if a factorization fails.
pub fn bff_cone_flatten(
    mesh: &TriMesh,
    placement: &ConePlacement,
    quantum: Option<f64>,
) -> Result<BffConeFlattening, FlowError> {
    let topology = Topology::new(mesh)?;
    if !(topology.components == 1
        && topology.manifold
        && topology.orientable
        && topology.boundary_loops.is_empty()
        && topology.genus == Some(0))
    {
        return Err(FlowError::InvalidArgument(format!(
            "linear cone flattening needs a closed genus-0 surface; found {}",
            topology.describe()
        )));
    }
    let n = mesh.vertex_count();
    let laplacian = cotan_laplacian(mesh);
    let defects = koebe_mesh::geometry::angle_defects(mesh, &vec![false; n]);
    let given = match placement {
        ConePlacement::Given(list) => Some(checked_cones(list, n)?),
        ConePlacement::Greedy { count } if *count < 2 => {
            return Err(FlowError::InvalidArgument(format!(
                "a sphere needs at least 2 cones to be cut open; {count} asked"
            )))
        }
        ConePlacement::Greedy { .. } => None,
    };
    // The pinned cone: the first given, or the vertex of largest curvature.
    let pinned = match &given {
        Some(list) => list[0].0,
        None => (0..n)
            .max_by(|&a, &b| defects[a].total_cmp(&defects[b]))
            .unwrap_or(0),
    };
    let solver = Pinned::new(&laplacian, n, pinned)?;
    let (mut cones, mut u) = match (&given, placement) {
        (Some(list), _) => (list.clone(), solver.solve_curvatures(list, &defects)),
        (None, ConePlacement::Greedy { count }) => solver.greedy(*count, &defects, &laplacian),
        (None, ConePlacement::Given(_)) => unreachable!("given cones are checked above"),
    };
    if given.is_none() {
        if let Some(q) = quantum.filter(|&q| q > 0.0) {
            let rounded = round_cones(&cones, q, Some(2));
            if rounded != cones {
                cones = rounded;
                u = solver.solve_curvatures(&cones, &defects);
            }
        }
    }
    if let Some(&(c, k)) = cones.iter().find(|&&(_, k)| k.is_nan() || k >= TAU) {
        return Err(FlowError::InvalidArgument(format!(
            "the cone at vertex {c} would have curvature {k:.4} rad, an angle of {:.4} rad (not positive): place more cones",
            TAU - k
        )));
    }
    let mut target = vec![0.0; n];
    for &(c, k) in &cones {
        target[c] = k;
    }
    let lu = mul_vec(&laplacian, &u);
    let residual = (0..n)
        .map(|v| (defects[v] + lu[v] - target[v]).abs())
        .fold(0.0, f64::max);
    let cut = cut_through(mesh, &cones)?;
    let (mut uv, factor_count) = lay_out_cut(&cut, &u)?;
    let mut held = vec![false; n];
    for &(c, _) in &cones {
        held[c] = true;
    }
    let fold_repair = repair_seamed_folds(&cut.mesh, &mut uv, &cut.original_vertex, &held)?;
    let seam_gap = seam_gap(&cut.mesh, &uv, &cut.original_vertex, &held);
    Ok(BffConeFlattening {
        cones,
        u,
        residual,
        cut,
        uv,
        seam_gap,
        fold_repair,
        factorizations: 1 + factor_count,
    })
}

/// Given cones checked: in range, distinct, finite, summing to `4 pi`; at least 2.
fn checked_cones(list: &[(usize, f64)], n: usize) -> Result<Vec<(usize, f64)>, FlowError> {
    if list.len() < 2 {
        return Err(FlowError::InvalidArgument(format!(
            "a sphere needs at least 2 cones to be cut open; {} given",
            list.len()
        )));
    }
    let mut seen = vec![false; n];
    for &(v, k) in list {
        let reason = if v >= n {
            Some(format!("out of range ({n} vertices)"))
        } else if seen[v] {
            Some("given twice".to_string())
        } else if !k.is_finite() {
            Some(format!("curvature {k} is not finite"))
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(FlowError::InvalidTarget { vertex: v, reason });
        }
        seen[v] = true;
    }
    let sum: f64 = list.iter().map(|c| c.1).sum();
    if (sum - 2.0 * TAU).abs() > 1e-9 * list.len() as f64 {
        return Err(FlowError::GaussBonnet {
            sum,
            expected: 2.0 * TAU,
            euler_characteristic: 2,
        });
    }
    Ok(list.to_vec())
}

/// The Laplacian of the surface without the pinned vertex, factored once.
struct Pinned {
    domain: DiskDomain,
    dirichlet: InteriorDirichlet,
    pinned: usize,
}

impl Pinned {
    fn new(
        laplacian: &koebe_linalg::SparseMatrix,
        n: usize,
        pinned: usize,
    ) -> Result<Self, FlowError> {
        let mut slot = vec![Slot::Interior(0); n];
        let mut interior = Vec::with_capacity(n - 1);
        for (v, s) in slot.iter_mut().enumerate() {
            if v == pinned {
                *s = Slot::Boundary(0);
            } else {
                *s = Slot::Interior(interior.len());
                interior.push(v);
            }
        }
        let domain = DiskDomain {
            boundary: vec![pinned],
            interior,
            slot,
            metric: None,
        };
        let dirichlet = InteriorDirichlet::new(laplacian, &domain)?;
        Ok(Self {
            domain,
            dirichlet,
            pinned,
        })
    }

    /// `L u = f` off the pinned vertex, `u = 0` there.
    fn solve(&self, f: &[f64]) -> Vec<f64> {
        let f_i: Vec<f64> = self.domain.interior.iter().map(|&v| f[v]).collect();
        let u_i = self.dirichlet.solve(&[0.0], Some(&f_i));
        self.domain.scatter(&u_i, &[0.0])
    }

    /// `u` of `L u = K~ - K` with `u = 0` at the pinned vertex.
    fn solve_curvatures(&self, cones: &[(usize, f64)], defects: &[f64]) -> Vec<f64> {
        let mut f: Vec<f64> = defects.iter().map(|k| -k).collect();
        for &(c, k) in cones {
            f[c] += k;
        }
        self.solve(&f)
    }

    /// Greedy cones (module documentation): `count` cones, the pinned one first, and `u`.
    fn greedy(
        &self,
        count: usize,
        defects: &[f64],
        laplacian: &koebe_linalg::SparseMatrix,
    ) -> (Vec<(usize, f64)>, Vec<f64>) {
        let n = defects.len();
        let u0 = self.solve(&defects.iter().map(|k| -k).collect::<Vec<_>>());
        let mut placed: Vec<usize> = Vec::new();
        let mut greens: Vec<Vec<f64>> = Vec::new();
        let mut u = u0.clone();
        let mut is_cone = vec![false; n];
        is_cone[self.pinned] = true;
        while placed.len() + 1 < count {
            let Some(c) = (0..n)
                .filter(|&v| !is_cone[v])
                .max_by(|&a, &b| u[a].abs().total_cmp(&u[b].abs()))
            else {
                break;
            };
            is_cone[c] = true;
            placed.push(c);
            let mut e = vec![0.0; n];
            e[c] = 1.0;
            greens.push(self.solve(&e));
            // alpha with u0_ci + sum_j alpha_j g_j(c_i) = 0 for every placed cone.
            let k = placed.len();
            let g: Vec<Vec<f64>> = (0..k)
                .map(|i| (0..k).map(|j| greens[j][placed[i]]).collect())
                .collect();
            let rhs: Vec<f64> = placed.iter().map(|&c| -u0[c]).collect();
            let alpha = solve_dense(g, rhs);
            u = u0.clone();
            for (a, gj) in alpha.iter().zip(&greens) {
                for (x, y) in u.iter_mut().zip(gj) {
                    *x += a * y;
                }
            }
        }
        let lu = mul_vec(laplacian, &u);
        let cones = std::iter::once(self.pinned)
            .chain(placed)
            .map(|c| (c, defects[c] + lu[c]))
            .collect();
        (cones, u)
    }
}

/// Gaussian elimination with partial pivoting of the small dense system `a x = b`.
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let k = b.len();
    for col in 0..k {
        let p = (col..k)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, p);
        b.swap(col, p);
        for row in col + 1..k {
            let f = a[row][col] / a[col][col];
            let (top, bottom) = a.split_at_mut(row);
            for (x, y) in bottom[0][col..].iter_mut().zip(&top[col][col..]) {
                *x -= f * y;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; k];
    for row in (0..k).rev() {
        let s: f64 = (row + 1..k).map(|j| a[row][j] * x[j]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x
}

/// The surface cut along shortest edge paths joining the cones into a tree (from the first).
fn cut_through(mesh: &TriMesh, cones: &[(usize, f64)]) -> Result<CutMesh, FlowError> {
    let he = HalfedgeMesh::new(mesh)?;
    let ev = he.edge_vertices();
    let mut cut = vec![false; he.edge_count()];
    let mut tree = vec![cones[0].0 as u32];
    let mut left: Vec<u32> = cones[1..].iter().map(|c| c.0 as u32).collect();
    while !left.is_empty() {
        let path = shortest_seam(mesh, &he, &tree, &left)?;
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
    Ok(cut_along(mesh, &he, &cut)?)
}

/// The layout of the cut disk with the conformal factor `u` (module documentation), and the
/// factorizations it made.
fn lay_out_cut(cut: &CutMesh, u: &[f64]) -> Result<(Vec<[f64; 2]>, usize), FlowError> {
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
    let det = gram[0][0] * gram[1][1] - gram[0][1] * gram[1][0];
    let lambda = if det.abs() > 0.0 && det.is_finite() {
        [
            (gram[1][1] * r[0] - gram[0][1] * r[1]) / det,
            (gram[0][0] * r[1] - gram[1][0] * r[0]) / det,
        ]
    } else {
        [0.0, 0.0]
    };
    let mut closed = vec![0.0; m];
    for g in &groups {
        let t = group_tangent(g);
        let l = scaled[g[0]] - lengths[g[0]] * (t[0] * lambda[0] + t[1] * lambda[1]);
        for &k in g {
            closed[k] = l;
        }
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

/// A rotation (unit complex) with the far ends of the edge pair it came from.
type Motion = ([f64; 2], u32, u32);

/// The seam gap of a cut layout (see [`BffConeFlattening::seam_gap`]): for each pair of copies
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fold_repair::bad_faces;

    fn mesh_of((p, t): (Vec<[f64; 3]>, Vec<[u32; 3]>)) -> TriMesh {
        TriMesh::new(p, t).unwrap()
    }

    /// The angle of the layout at every copy of surface vertex `v`, summed.
    fn layout_angle(flat: &BffConeFlattening, v: usize) -> f64 {
        let mut total = 0.0;
        for t in flat.cut.mesh.triangles() {
            for k in 0..3 {
                if flat.cut.original_vertex[t[k] as usize] as usize != v {
                    continue;
                }
                let p = flat.uv[t[k] as usize];
                let (a, b) = (
                    flat.uv[t[(k + 1) % 3] as usize],
                    flat.uv[t[(k + 2) % 3] as usize],
                );
                let (e, f) = ([a[0] - p[0], a[1] - p[1]], [b[0] - p[0], b[1] - p[1]]);
                total += (e[0] * f[1] - e[1] * f[0]).atan2(e[0] * f[0] + e[1] * f[1]);
            }
        }
        total
    }

    /// Six cones of `2 pi / 3` at the extreme vertices of an ellipsoid: the layout has exactly
    /// those cone angles (`2 pi - K~` summed over a cone's copies) and `2 pi` at every other
    /// vertex, no flipped face, and the cut's sides related by one rigid motion per path.
    #[test]
    fn given_cones_on_an_ellipsoid_give_a_seamless_layout_with_their_angles() {
        let mesh = mesh_of(koebe_testdata::ellipsoid_icosphere(3, [1.0, 0.7, 0.5]));
        let extreme: Vec<usize> = (0..3)
            .flat_map(|axis| {
                let key = |v: &usize| mesh.position(*v)[axis];
                let all = 0..mesh.vertex_count();
                let lo = all
                    .clone()
                    .min_by(|a, b| key(a).total_cmp(&key(b)))
                    .unwrap();
                let hi = all.max_by(|a, b| key(a).total_cmp(&key(b))).unwrap();
                [lo, hi]
            })
            .collect();
        let cones: Vec<(usize, f64)> = extreme.iter().map(|&v| (v, 2.0 * TAU / 6.0)).collect();
        let flat = bff_cone_flatten(&mesh, &ConePlacement::Given(cones.clone()), None).unwrap();
        assert_eq!(flat.cones, cones);
        assert!(flat.residual < 1e-10, "{}", flat.residual);
        assert!(flat.seam_gap < 1e-10, "{}", flat.seam_gap);
        assert!(bad_faces(&flat.cut.mesh, &flat.uv).is_empty());
        assert_eq!(flat.fold_repair.bad_faces_before, 0);
        for v in 0..mesh.vertex_count() {
            let want = cones
                .iter()
                .find(|c| c.0 == v)
                .map_or(TAU, |&(_, k)| TAU - k);
            let got = layout_angle(&flat, v);
            assert!(
                (got - want).abs() < 1e-9,
                "vertex {v}: angle {got}, {want} wanted"
            );
        }
    }

    /// Greedy cones on spheres made like decimated models: the curvatures sum to `4 pi`, the
    /// layout flips no face and stays seamless.
    #[test]
    fn greedy_cones_on_sliver_spheres_flip_no_face() {
        for seed in [1, 2, 3] {
            let mesh = mesh_of(koebe_testdata::sliver_sphere(3, 0.3, 0.2, seed));
            let flat = bff_cone_flatten(&mesh, &ConePlacement::Greedy { count: 8 }, None).unwrap();
            assert_eq!(flat.cones.len(), 8);
            let total: f64 = flat.cones.iter().map(|c| c.1).sum();
            assert!((total - 2.0 * TAU).abs() < 1e-9, "seed {seed}: {total}");
            assert!(flat.residual < 1e-10, "seed {seed}: {}", flat.residual);
            assert!(flat.seam_gap < 1e-10, "seed {seed}: {}", flat.seam_gap);
            assert!(
                bad_faces(&flat.cut.mesh, &flat.uv).is_empty(),
                "seed {seed}"
            );
            assert_eq!(flat.fold_repair.bad_faces_after, 0);
            assert_eq!(flat.factorizations, 2);
        }
    }

    /// Quarter-turn rounding keeps the sum and puts every cone on a multiple of `pi / 2`.
    #[test]
    fn rounded_greedy_cones_are_quarter_turns() {
        let mesh = mesh_of(koebe_testdata::bumpy_icosphere(3));
        let q = TAU / 4.0;
        let flat = bff_cone_flatten(&mesh, &ConePlacement::Greedy { count: 8 }, Some(q)).unwrap();
        let total: f64 = flat.cones.iter().map(|c| c.1).sum();
        assert!((total - 2.0 * TAU).abs() < 1e-9, "{total}");
        for &(c, k) in &flat.cones {
            assert!(((k / q) - (k / q).round()).abs() < 1e-12, "cone {c}: {k}");
        }
        assert!(flat.residual < 1e-10 && flat.seam_gap < 1e-10);
    }

    /// A disk, cones that miss Gauss-Bonnet and a repeated cone are refused by name.
    #[test]
    fn bad_surfaces_and_cones_are_refused() {
        let (p, t) = koebe_testdata::unit_square_grid(4);
        let disk = TriMesh::new(p.iter().map(|q| [q[0], q[1], 0.0]).collect(), t).unwrap();
        let e = bff_cone_flatten(&disk, &ConePlacement::Greedy { count: 4 }, None).unwrap_err();
        assert!(e.to_string().contains("closed genus-0"), "{e}");
        let sphere = mesh_of(koebe_testdata::icosphere(2));
        let short = ConePlacement::Given(vec![(0, 1.0), (5, 1.0)]);
        let e = bff_cone_flatten(&sphere, &short, None).unwrap_err();
        assert!(matches!(e, FlowError::GaussBonnet { .. }), "{e}");
        let twice = ConePlacement::Given(vec![(3, TAU), (3, TAU)]);
        let e = bff_cone_flatten(&sphere, &twice, None).unwrap_err();
        assert!(e.to_string().contains("vertex 3: given twice"), "{e}");
    }
}
