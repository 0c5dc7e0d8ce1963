//! Linear cone flattening of a disk, a closed genus-0 surface or a torus by boundary first
//! flattening (Sawhney and Crane, "Boundary First Flattening", ACM TOG 2017, section 5.2 on
//! cones): a few linear solves where [`super::cone_flatten`] runs CETM's Newton iterations once
//! per cone.
//!
//! - The conformal factor solves the linearised curvature equation `L u = K~ - K` (the cotan
//!   Laplacian `L`, positive semidefinite; `K` the angle defects; `K~` the cone curvatures, 0
//!   elsewhere) off a set of held vertices where `u = 0`: the boundary of a disk (its boundary
//!   lengths kept, the map of least area distortion, BFF section 4.2), one pinned cone `s` of a
//!   closed surface. One factorization of `L` without the held vertices.
//! - Automatic cones (the greedy placement of Ben-Chen, Gotsman and Bunin 2008, as BFF does it):
//!   with the cones `C` held at `u = 0` too, the flattening `L u = -K` off the held vertices
//!   gives each cone the curvature `K~_c = K_c + (L u)_c`; the next cone goes where `|u|` is
//!   largest. Adding a cone costs one solve with the same factor: `u = u_0 + sum_c alpha_c g_c`,
//!   `g_c = L^{-1} e_c`, with the `alpha` that make `u_c = 0` (a `|C|` by `|C|` system). On a
//!   closed surface the cone curvatures sum to `2 pi chi` (Gauss-Bonnet: `4 pi` on a sphere, 0 on
//!   a torus); on a disk the boundary takes up the rest of `2 pi`.
//! - The surface is cut open to a disk `D` through the cones ([`bff_cut::cut_through`]): a
//!   sphere along shortest edge paths joining the cones into a tree, a disk along shortest paths
//!   from its boundary to every cone, a torus along the tree-cotree cut graph of a homology basis
//!   (Eppstein 2003) and shortest paths from it to the cones. On `D` the same `u` gives the
//!   boundary data: lengths `e^{(u_i + u_j)/2} l_ij` and exterior angles `kappa~ = kappa + (L_D u)`
//!   (the Dirichlet-to-Neumann map), whose values at the copies of a cut vertex sum to its `K~`
//!   (0 off the cones), so the sides of every cut path turn alike. The boundary curve is closed
//!   by the least change of the lengths in the norm `sum (l* - l~)^2 / l`, one length per edge of
//!   the surface (the copies of a cut edge keep one length), so the sides of the cut stay
//!   congruent; the interior is the harmonic extension of the curve. The layout's angle at a
//!   cone, summed over its copies, is exactly `2 pi - K~`, and `2 pi` at every other interior
//!   vertex; across the cut the sides differ by rigid motions (the rotations of the cones'
//!   holonomy, and on a torus the holonomy of its two loops).
//! - Faces the layout flips are mended by [`crate::seam_repair`], which keeps the seam.

use super::bff_cut::{cut_through, lay_out_cut, seam_gap};
use super::cones::round_cones;
use super::{ConePlacement, FlowError};
use crate::disk::{DiskDomain, InteriorDirichlet, Slot};
use crate::fold_repair::FoldRepair;
use crate::seam_repair::repair_seamed_folds;
use koebe_discrete::cotan_laplacian;
use koebe_discrete::homology::{cut_graph, homology_basis_of, CutMesh};
use koebe_linalg::mul_vec;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::f64::consts::TAU;

/// The surfaces a linear cone flattening handles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConeSurface {
    /// A topological disk: `u = 0` on its boundary.
    Disk,
    /// A closed genus-0 surface: cones summing to `4 pi`, at least 2.
    Sphere,
    /// A closed genus-1 surface: cones summing to 0.
    Torus,
}

impl ConeSurface {
    /// The kind of `topology`, or `None` for any other surface.
    pub fn of(topology: &Topology) -> Option<Self> {
        if topology.components != 1 || !topology.manifold || !topology.orientable {
            return None;
        }
        match (topology.genus, topology.boundary_loops.len()) {
            (Some(0), 1) => Some(Self::Disk),
            (Some(0), 0) => Some(Self::Sphere),
            (Some(1), 0) => Some(Self::Torus),
            _ => None,
        }
    }

    /// The fewest cones the surface can be cut open through (a sphere needs two).
    fn fewest_cones(self) -> usize {
        match self {
            Self::Disk => 0,
            Self::Sphere => 2,
            Self::Torus => 1,
        }
    }

    /// The Euler characteristic of a closed surface (the cone curvatures sum to `2 pi` times it).
    fn closed_euler_characteristic(self) -> Option<i64> {
        match self {
            Self::Disk => None,
            Self::Sphere => Some(2),
            Self::Torus => Some(0),
        }
    }
}

/// A linear cone flattening (module documentation).
#[derive(Clone, Debug)]
pub struct BffConeFlattening {
    /// What kind of surface was flattened.
    pub surface: ConeSurface,
    /// The cones as `(vertex, curvature K~)`, radians (summing to `2 pi chi` on a closed
    /// surface).
    pub cones: Vec<(usize, f64)>,
    /// The conformal factor per vertex of the surface (`u = 0` at the first cone of a closed
    /// surface, on the boundary of a disk).
    pub u: Vec<f64>,
    /// `max |K + L u - K~|` over the interior vertices: the residual of the linear solve.
    pub residual: f64,
    /// The surface cut open to a disk through the cones.
    pub cut: CutMesh,
    /// Position of every vertex of `cut.mesh`.
    pub uv: Vec<[f64; 2]>,
    /// The largest distance, over the pairs of copies of a cut edge, between where the rigid
    /// motion of one pair of copies of the cut's vertices puts another and where it is (0 for
    /// sides related by one motion per cut path), measured on `uv` after the fold repair.
    pub seam_gap: f64,
    /// What the fold repair did.
    pub fold_repair: FoldRepair,
    /// Sparse Cholesky factorizations (one of the surface without its held vertices, one of the
    /// cut disk's interior).
    pub factorizations: usize,
}

/// Flattens the disk, closed genus-0 surface or torus `mesh` with cones `placement` (module
/// documentation); greedy cone curvatures are rounded to multiples of `quantum` when one is
/// given (keeping their sum). A disk may be given no cone (the map of least area distortion);
/// a torus given one cone of curvature 0 is its flat torus.
///
/// Fails with [`FlowError::InvalidArgument`] for any other surface, for fewer cones than the
/// surface needs (2 on a sphere, 1 on a torus), for a cone whose angle would not be positive, or
/// when the cut is not a disk; [`FlowError::InvalidTarget`] for a given cone out of range,
/// repeated, on the boundary or not finite; [`FlowError::GaussBonnet`] for given curvatures of a
/// closed surface that do not sum to `2 pi chi`; and [`FlowError::Linalg`] if a factorization
/// fails.
pub fn bff_cone_flatten(
    mesh: &TriMesh,
    placement: &ConePlacement,
    quantum: Option<f64>,
) -> Result<BffConeFlattening, FlowError> {
    let topology = Topology::new(mesh)?;
    let Some(surface) = ConeSurface::of(&topology) else {
        return Err(FlowError::InvalidArgument(format!(
            "linear cone flattening needs a disk, a closed genus-0 surface or a torus; found {}",
            topology.describe()
        )));
    };
    let n = mesh.vertex_count();
    let on_boundary = topology.is_boundary_vertex();
    let laplacian = cotan_laplacian(mesh);
    let defects = koebe_mesh::geometry::angle_defects(mesh, &on_boundary);
    let given = match placement {
        ConePlacement::Given(list) => Some(checked_cones(list, surface, &on_boundary)?),
        ConePlacement::Greedy { count } if *count < surface.fewest_cones().max(1) => {
            return Err(FlowError::InvalidArgument(format!(
                "{} needs at least {} cones to be cut open; {count} asked",
                surface_name(surface),
                surface.fewest_cones().max(1)
            )))
        }
        ConePlacement::Greedy { .. } => None,
    };
    // Held at u = 0: the boundary of a disk; on a closed surface the first given cone, or the
    // vertex of largest curvature.
    let held: Vec<usize> = match (surface, &given) {
        (ConeSurface::Disk, _) => (0..n).filter(|&v| on_boundary[v]).collect(),
        (_, Some(list)) => vec![list[0].0],
        (_, None) => vec![(0..n)
            .max_by(|&a, &b| defects[a].total_cmp(&defects[b]))
            .unwrap_or(0)],
    };
    let solver = Held::new(&laplacian, n, &held)?;
    let closed = surface != ConeSurface::Disk;
    let (mut cones, mut u) = match (&given, placement) {
        (Some(list), _) => (list.clone(), solver.solve_curvatures(list, &defects)),
        (None, ConePlacement::Greedy { count }) => {
            solver.greedy(*count, closed, &defects, &laplacian)
        }
        (None, ConePlacement::Given(_)) => unreachable!("given cones are checked above"),
    };
    if given.is_none() {
        if let Some(q) = quantum.filter(|&q| q > 0.0) {
            let rounded = round_cones(&cones, q, surface.closed_euler_characteristic());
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
    let mut is_cone = vec![false; n];
    for &(c, k) in &cones {
        target[c] = k;
        is_cone[c] = true;
    }
    let lu = mul_vec(&laplacian, &u);
    let residual = (0..n)
        .filter(|&v| !on_boundary[v])
        .map(|v| (defects[v] + lu[v] - target[v]).abs())
        .fold(0.0, f64::max);
    let he = HalfedgeMesh::new(mesh)?;
    let (start, roots): (Vec<bool>, Vec<u32>) = match surface {
        ConeSurface::Disk => (
            vec![false; he.edge_count()],
            held.iter().map(|&v| v as u32).collect(),
        ),
        ConeSurface::Sphere => (vec![false; he.edge_count()], vec![cones[0].0 as u32]),
        ConeSurface::Torus => (cut_graph(&he, &homology_basis_of(mesh, &he)?)?, Vec::new()),
    };
    let cut = cut_through(mesh, &he, start, &roots, &cones)?;
    let (mut uv, factor_count) = lay_out_cut(&cut, &u)?;
    // The repair holds the cones and the surface's own boundary.
    let fixed: Vec<bool> = (0..n).map(|v| is_cone[v] || on_boundary[v]).collect();
    let fold_repair = repair_seamed_folds(&cut.mesh, &mut uv, &cut.original_vertex, &fixed)?;
    let seam_gap = seam_gap(&cut.mesh, &uv, &cut.original_vertex, &is_cone);
    Ok(BffConeFlattening {
        surface,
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

fn surface_name(surface: ConeSurface) -> &'static str {
    match surface {
        ConeSurface::Disk => "a disk",
        ConeSurface::Sphere => "a sphere",
        ConeSurface::Torus => "a torus",
    }
}

/// Given cones checked: in range, distinct, finite, off the boundary, as many as the surface
/// needs, and on a closed surface summing to `2 pi chi`.
fn checked_cones(
    list: &[(usize, f64)],
    surface: ConeSurface,
    on_boundary: &[bool],
) -> Result<Vec<(usize, f64)>, FlowError> {
    let n = on_boundary.len();
    if list.len() < surface.fewest_cones() {
        return Err(FlowError::InvalidArgument(format!(
            "{} needs at least {} cones to be cut open; {} given",
            surface_name(surface),
            surface.fewest_cones(),
            list.len()
        )));
    }
    let mut seen = vec![false; n];
    for &(v, k) in list {
        let reason = if v >= n {
            Some(format!("out of range ({n} vertices)"))
        } else if seen[v] {
            Some("given twice".to_string())
        } else if on_boundary[v] {
            Some("on the boundary (cones are interior vertices)".to_string())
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
    if let Some(chi) = surface.closed_euler_characteristic() {
        let sum: f64 = list.iter().map(|c| c.1).sum();
        let expected = TAU * chi as f64;
        if (sum - expected).abs() > 1e-9 * list.len() as f64 {
            return Err(FlowError::GaussBonnet {
                sum,
                expected,
                euler_characteristic: chi,
            });
        }
    }
    Ok(list.to_vec())
}

/// The Laplacian of the surface without its held vertices (`u = 0` there), factored once.
struct Held {
    domain: DiskDomain,
    dirichlet: InteriorDirichlet,
}

impl Held {
    fn new(
        laplacian: &koebe_linalg::SparseMatrix,
        n: usize,
        held: &[usize],
    ) -> Result<Self, FlowError> {
        let mut slot = vec![Slot::Interior(0); n];
        for (k, &v) in held.iter().enumerate() {
            slot[v] = Slot::Boundary(k);
        }
        let mut interior = Vec::with_capacity(n - held.len());
        for (v, s) in slot.iter_mut().enumerate() {
            if let Slot::Interior(_) = s {
                *s = Slot::Interior(interior.len());
                interior.push(v);
            }
        }
        let domain = DiskDomain {
            boundary: held.to_vec(),
            interior,
            slot,
            metric: None,
        };
        let dirichlet = InteriorDirichlet::new(laplacian, &domain)?;
        Ok(Self { domain, dirichlet })
    }

    /// `L u = f` off the held vertices, `u = 0` there.
    fn solve(&self, f: &[f64]) -> Vec<f64> {
        let f_i: Vec<f64> = self.domain.interior.iter().map(|&v| f[v]).collect();
        let zero = vec![0.0; self.domain.boundary.len()];
        let u_i = self.dirichlet.solve(&zero, Some(&f_i));
        self.domain.scatter(&u_i, &zero)
    }

    /// `u` of `L u = K~ - K` with `u = 0` at the held vertices.
    fn solve_curvatures(&self, cones: &[(usize, f64)], defects: &[f64]) -> Vec<f64> {
        let mut f: Vec<f64> = defects.iter().map(|k| -k).collect();
        for &(c, k) in cones {
            f[c] += k;
        }
        self.solve(&f)
    }

    /// Greedy cones (module documentation): `count` cones and `u`; on a `closed` surface the
    /// held vertex is the first cone.
    fn greedy(
        &self,
        count: usize,
        closed: bool,
        defects: &[f64],
        laplacian: &koebe_linalg::SparseMatrix,
    ) -> (Vec<(usize, f64)>, Vec<f64>) {
        let n = defects.len();
        let u0 = self.solve(&defects.iter().map(|k| -k).collect::<Vec<_>>());
        let mut placed: Vec<usize> = Vec::new();
        let mut greens: Vec<Vec<f64>> = Vec::new();
        let mut u = u0.clone();
        let mut is_held = vec![false; n];
        for &v in &self.domain.boundary {
            is_held[v] = true;
        }
        let first: Vec<usize> = if closed {
            self.domain.boundary.clone()
        } else {
            Vec::new()
        };
        while first.len() + placed.len() < count {
            let Some(c) = (0..n)
                .filter(|&v| !is_held[v])
                .max_by(|&a, &b| u[a].abs().total_cmp(&u[b].abs()))
            else {
                break;
            };
            is_held[c] = true;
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
        let cones = first
            .into_iter()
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
