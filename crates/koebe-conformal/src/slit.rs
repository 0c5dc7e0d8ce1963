//! Circular and parallel slit maps of a planar multiply connected domain (genus 0, `n >= 2`
//! boundary loops `gamma_0, ..., gamma_{n-1}`), from one holomorphic 1-form (Zeng, Yin, Zhang,
//! Luo, Gu 2009, section 4; Gu and Yau 2003 for the discrete forms; DESIGN section 4).
//!
//! The harmonic measures `f_k` (harmonic, `f_k = 1` on loop `k`, 0 on the other loops; one
//! Cholesky of the interior block of the cotan Laplacian, one solve each) have conjugate periods
//! `P_jk = int_{gamma_j} *df_k`, which are their fluxes through the loops: `P_jk = sum_{b in
//! gamma_j} (L f_k)_b = f_j^T L f_k` (symmetric). With `gamma_0` the outer loop and `gamma_1` the
//! chosen inner loop, `u = sum_{k >= 1} a_k f_k` with `sum_k P_jk a_k = -2 pi` for `j = 1` and 0
//! for the other inner loops (an `(n - 1) x (n - 1)` system): `u = 0` on `gamma_0`, constant on
//! every loop, and its conjugate has period `2 pi` along `gamma_0`, `-2 pi` along `gamma_1` and 0
//! along the others (each loop run with the surface on its left). The conjugate 1-form `*du` is
//! the combination `sum_j c_j omega_j` of the harmonic 1-forms dual to the homology generators
//! (harmonic projection, one more Cholesky) that pairs with every `df_m` by the wedge product as
//! `du` does by the inner product: `int df_m ^ *du = <df_m, du>`. By Stokes' theorem its discrete
//! periods are exactly the fluxes, so `exp` of its integral is single valued.
//!
//! - [`circular_slit_map`]: `z = exp(u + i g)`, `g` the integral of `*du` on the mesh cut to a
//!   disk: `gamma_0` goes to the unit circle, `gamma_1` to the circle of radius `r = exp(a_1)`,
//!   every other loop `gamma_j` to an arc of the circle `|z| = exp(a_j)` (a slit, traversed back
//!   and forth).
//! - [`parallel_slit_map`]: `w = u + i g` itself (the logarithm of the circular slit map) on the
//!   mesh cut along the shortest seam from `gamma_1` to `gamma_0`: a rectangle
//!   `[log r, 0] x [g_0, g_0 + 2 pi]` (width `log(1 / r)`, height `2 pi`; the seam's two sides are
//!   its bottom and top, glued by `w -> w + 2 pi i`), `gamma_0` its right side, `gamma_1` its left
//!   side, and every other loop a vertical slit `Re w = a_j` (parallel to the sides).

use crate::bijectivity::SlitLoop;
use crate::error::ConformalError;
use crate::fold_repair::{flipped_count as flipped, repair_folds, FoldRepair};
use crate::sides::split_dividing_edges;
use crate::topology_check::{outer_loop, require_planar_domain, require_topology, PLANAR_DOMAIN};
use koebe_discrete::forms::{
    exterior_derivative, halfedge_value, harmonic_forms_dual, inner_product, integrate_on_cut,
    wedge_integral, HarmonicProjector,
};
use koebe_discrete::homology::{cut_along, cut_graph, homology_basis_of, shortest_seam, CutMesh};
use koebe_discrete::try_cotan_laplacian;
use koebe_linalg::{mul_vec, submatrix, Cholesky};
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::{Topology, TopologyRequirement};
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

/// Options of [`circular_slit_map`] and [`parallel_slit_map`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SlitOptions {
    /// The loop `gamma_0` (index into `Topology::boundary_loops`) that goes to the unit circle
    /// (right side of the rectangle); `None` picks the longest loop (3D length).
    pub outer_loop: Option<usize>,
    /// The loop `gamma_1` that goes to the inner circle (left side of the rectangle); `None`
    /// picks the first loop other than the outer one.
    pub inner_loop: Option<usize>,
}

/// The image of a loop other than `gamma_0`, `gamma_1` under [`circular_slit_map`]: an arc of a
/// circle centred at 0.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CircularSlit {
    /// Index of the loop in `Topology::boundary_loops`.
    pub boundary_loop: usize,
    /// Radius of the arc's circle.
    pub radius: f64,
    /// Smallest angle along the arc (radians, the angle followed continuously along the loop
    /// from its first vertex, whose angle is in `(-pi, pi]`).
    pub angle_start: f64,
    /// Largest angle along the arc; `angle_end - angle_start` is its angular extent.
    pub angle_end: f64,
}

/// A circular slit map.
#[derive(Clone, Debug, PartialEq)]
pub struct CircularSlitMap {
    /// Image of every vertex, #V by 2, in the unit disk; the first vertex of `gamma_0` at `z = 1`.
    pub uv: Vec<[f64; 2]>,
    /// Index of `gamma_0` (the unit circle) in `Topology::boundary_loops`.
    pub outer_loop: usize,
    /// Index of `gamma_1` (the inner circle).
    pub inner_loop: usize,
    /// Radius `r = exp(a_1)` of the inner circle.
    pub inner_radius: f64,
    /// The slits, one per other loop, in boundary-loop order.
    pub slits: Vec<CircularSlit>,
    /// Per boundary loop (`Topology::boundary_loops` order), the period of the conjugate `g`
    /// along it with the surface on the left: `2 pi` on `gamma_0`, `-2 pi` on `gamma_1`, 0 else.
    pub conjugate_periods: Vec<f64>,
    /// Per boundary loop, the constant value of `u = log|z|` on it.
    pub loop_values: Vec<f64>,
    /// Largest closedness / co-closedness residual of the harmonic 1-forms.
    pub harmonic_residual: f64,
    /// Faces whose image has signed area `<= 0` (after the fold repair).
    pub flipped_faces: usize,
    /// Sparse Cholesky factorizations computed (the Dirichlet block and the pinned Laplacian).
    pub factorizations: usize,
    /// What the fold repair did: a slit tip in only two faces moved back along its slit (two
    /// triangles cannot fill the `2 pi` a tip turns by), then faces the harmonic functions
    /// flipped (negative cotan weights on obtuse meshes) laid out again by convex combinations
    /// with the rest held ([`crate::fold_repair::repair_folds`]); the moved vertices count both.
    /// All zero when nothing was flipped.
    pub fold_repair: FoldRepair,
}

/// The image of a loop other than `gamma_0`, `gamma_1` under [`parallel_slit_map`]: a vertical
/// segment.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ParallelSlit {
    /// Index of the loop in `Topology::boundary_loops`.
    pub boundary_loop: usize,
    /// Its abscissa `Re w = a_j`, in `(log r, 0)`.
    pub abscissa: f64,
    /// Lowest `Im w` along it.
    pub bottom: f64,
    /// Highest `Im w` along it.
    pub top: f64,
}

/// A parallel slit map: the logarithm of the circular slit map on the mesh cut along a seam.
#[derive(Clone, Debug, PartialEq)]
pub struct ParallelSlitMap {
    /// The mesh cut along the shortest edge path from `gamma_1` to `gamma_0`: the input cut, or
    /// the input with its dividing edges split ([`ParallelSlitMap::split`]) cut, so
    /// `cut.original_vertex` may name the split's new vertices (numbered after the input's).
    pub cut: CutMesh,
    /// The input with every interior edge that joins two vertices of one boundary loop split at
    /// its midpoint ([`crate::sides::split_dividing_edges`]), when it has such edges: every loop
    /// goes onto a straight line, which would flatten the faces such an edge cuts off. `None`
    /// when the map is on the input itself.
    pub split: Option<TriMesh>,
    /// `w = u + i g` per vertex of `cut.mesh`, in `[-width, 0] x [0, height]` (up to the
    /// discretization of the seam), `g = 0` at the first vertex of `gamma_0`.
    pub uv: Vec<[f64; 2]>,
    /// Index of `gamma_0` (the right side `Re w = 0`).
    pub outer_loop: usize,
    /// Index of `gamma_1` (the left side `Re w = -width`).
    pub inner_loop: usize,
    /// Width `log(1 / r)` of the rectangle.
    pub width: f64,
    /// Height of the rectangle: the conjugate period along `gamma_0`, `2 pi`.
    pub height: f64,
    /// The vertical slits, one per other loop, in boundary-loop order.
    pub slits: Vec<ParallelSlit>,
    /// Per boundary loop, the conjugate period along it (as in [`CircularSlitMap`]).
    pub conjugate_periods: Vec<f64>,
    /// Largest closedness / co-closedness residual of the harmonic 1-forms.
    pub harmonic_residual: f64,
    /// Faces of the cut mesh whose image has signed area `<= 0` (after the fold repair).
    pub flipped_faces: usize,
    /// Sparse Cholesky factorizations computed.
    pub factorizations: usize,
    /// What the fold repair did: a slit tip in only two faces moved back along its slit (two
    /// triangles cannot fill the `2 pi` a tip turns by), then faces the harmonic functions
    /// flipped (negative cotan weights on obtuse meshes) laid out again by convex combinations
    /// with the rest held ([`crate::fold_repair::repair_folds`]); the moved vertices count both.
    /// All zero when nothing was flipped.
    pub fold_repair: FoldRepair,
}

/// Relative distance from its slit within which a loop counts as that slit in `slit_loops`.
const ON_SLIT: f64 = 1e-9;

/// The boundary loops of `mesh` (mapped by `uv`) that lie on one of the slits, each with its
/// coordinate along the slit: `on(slit, point)` is the point's coordinate along the slit if the
/// point lies on it.
fn loops_on_slits<S>(
    mesh: &TriMesh,
    uv: &[[f64; 2]],
    slits: &[S],
    on: impl Fn(&S, [f64; 2]) -> Option<f64>,
) -> Result<Vec<SlitLoop>, ConformalError> {
    let topology = Topology::new(mesh)?;
    Ok(topology
        .boundary_loops
        .into_iter()
        .filter_map(|vertices| {
            slits.iter().find_map(|s| {
                let parameter: Option<Vec<f64>> =
                    vertices.iter().map(|&v| on(s, uv[v as usize])).collect();
                parameter.map(|parameter| SlitLoop {
                    vertices: vertices.clone(),
                    parameter,
                })
            })
        })
        .collect())
}

impl CircularSlitMap {
    /// The loops of `mesh` (the mesh this map is of) whose images lie on the slit arcs, with the
    /// angle along each (measured from the arc's middle): the slits for
    /// [`crate::slit_distortion`].
    pub fn slit_loops(&self, mesh: &TriMesh) -> Result<Vec<SlitLoop>, ConformalError> {
        loops_on_slits(mesh, &self.uv, &self.slits, |s, p| {
            let middle = 0.5 * (s.angle_start + s.angle_end);
            let (sin, cos) = middle.sin_cos();
            // The angle from the middle, in (-pi, pi].
            let angle = (cos * p[1] - sin * p[0]).atan2(cos * p[0] + sin * p[1]);
            ((p[0].hypot(p[1]) - s.radius).abs() <= ON_SLIT * s.radius).then_some(angle)
        })
    }
}

impl ParallelSlitMap {
    /// The loops of the cut mesh whose images lie on the vertical slits, with the ordinate
    /// along each: the slits for [`crate::slit_distortion`].
    pub fn slit_loops(&self) -> Result<Vec<SlitLoop>, ConformalError> {
        let tolerance = ON_SLIT * self.width.max(1.0);
        loops_on_slits(&self.cut.mesh, &self.uv, &self.slits, |s, p| {
            ((p[0] - s.abscissa).abs() <= tolerance).then_some(p[1])
        })
    }
}

/// Maps `mesh` (genus 0, at least two boundary loops) onto the unit disk minus a concentric disk
/// and concentric circular slits; see the module documentation.
///
/// Fails with [`ConformalError::Topology`] for another topology, with
/// [`ConformalError::InvalidArgument`] for loop choices that do not exist or coincide, with
/// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry, and
/// with [`ConformalError::Linalg`] if a Laplacian block cannot be factored.
pub fn circular_slit_map(
    mesh: &TriMesh,
    options: &SlitOptions,
) -> Result<CircularSlitMap, ConformalError> {
    const MAP: &str = "circular slit map";
    let form = SlitForm::new(mesh, options, MAP)?;
    let cut = cut_along(mesh, &form.he, &cut_graph(&form.he, &form.basis)?)?;
    let g = integrate_on_cut(&cut, &form.he, &form.conjugate)?;
    crate::progress::report(MAP, 0.75);
    let nv = mesh.vertex_count();
    let loops = &form.topology.boundary_loops;
    let g0 = g[loops[form.outer][0] as usize];
    let uv: Vec<[f64; 2]> = (0..nv)
        .map(|v| {
            let m = form.u[v].exp();
            let t = g[v] - g0;
            [m * t.cos(), m * t.sin()]
        })
        .collect();
    if let Some(v) = uv
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(ConformalError::NonFiniteResult {
            method: "circular slit map",
            vertex: v,
        });
    }
    let slits = |uv: &[[f64; 2]]| -> Vec<CircularSlit> {
        form.slit_loops()
            .map(|l| {
                let mut theta = 0.0;
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                let lp = &loops[l];
                for (i, &v) in lp.iter().enumerate() {
                    let p = uv[v as usize];
                    let angle = p[1].atan2(p[0]);
                    if i == 0 {
                        theta = angle;
                    } else {
                        let q = uv[lp[i - 1] as usize];
                        let step = angle - q[1].atan2(q[0]);
                        theta += step - 2.0 * PI * (step / (2.0 * PI)).round();
                    }
                    lo = lo.min(theta);
                    hi = hi.max(theta);
                }
                CircularSlit {
                    boundary_loop: l,
                    radius: form.loop_values[l].exp(),
                    angle_start: lo,
                    angle_end: hi,
                }
            })
            .collect()
    };
    let mut map = CircularSlitMap {
        slits: slits(&uv),
        uv,
        fold_repair: FoldRepair::default(),
        outer_loop: form.outer,
        inner_loop: form.inner,
        inner_radius: form.loop_values[form.inner].exp(),
        conjugate_periods: form.periods.clone(),
        loop_values: form.loop_values.clone(),
        harmonic_residual: form.residual,
        flipped_faces: 0,
        factorizations: 2,
    };
    let before = map.uv.clone();
    // On the arc through a tip: the point of the arc halfway between its neighbours.
    let tips = open_two_face_tips(mesh, &map.slit_loops(mesh)?, &mut map.uv, |t, a, b| {
        let c = [a[0] + b[0], a[1] + b[1]];
        let scale = t[0].hypot(t[1]) / c[0].hypot(c[1]);
        [c[0] * scale, c[1] * scale]
    });
    if !tips.is_empty() {
        map.slits = slits(&map.uv);
    }
    map.fold_repair = repair_folds(mesh, &mut map.uv)?.since(mesh, &before, &map.uv);
    map.flipped_faces = flipped(mesh.triangles(), &map.uv);
    crate::progress::report(MAP, 1.0);
    Ok(map)
}

/// Maps `mesh` (genus 0, at least two boundary loops), cut along the shortest seam from
/// `gamma_1` to `gamma_0`, onto the rectangle `[log r, 0] x [0, 2 pi]` minus vertical slits; see
/// the module documentation (it is the logarithm of [`circular_slit_map`]).
///
/// Fails like [`circular_slit_map`].
pub fn parallel_slit_map(
    mesh: &TriMesh,
    options: &SlitOptions,
) -> Result<ParallelSlitMap, ConformalError> {
    const MAP: &str = "parallel slit map";
    // Every loop goes onto a straight line (the sides and the slits): an edge joining two
    // vertices of one loop would flatten the faces it cuts off.
    let topology = require_topology(
        mesh,
        &TopologyRequirement::planar_domain(2),
        MAP,
        PLANAR_DOMAIN,
    )?;
    let split = split_dividing_edges(mesh, &topology.boundary_loops)?;
    let mesh = split.as_ref().unwrap_or(mesh);
    let form = SlitForm::new(mesh, options, MAP)?;
    let loops = &form.topology.boundary_loops;
    let seam = shortest_seam(mesh, &form.he, &loops[form.inner], &loops[form.outer])?;
    let cut = cut_along(mesh, &form.he, &seam)?;
    let g = integrate_on_cut(&cut, &form.he, &form.conjugate)?;
    crate::progress::report(MAP, 0.75);
    let g0 = g[loops[form.outer][0] as usize];
    let uv: Vec<[f64; 2]> = cut
        .original_vertex
        .iter()
        .zip(&g)
        .map(|(&v, &gv)| [form.u[v as usize], gv - g0])
        .collect();
    if let Some(v) = uv
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(ConformalError::NonFiniteResult {
            method: "parallel slit map",
            vertex: v,
        });
    }
    let slits = |uv: &[[f64; 2]]| -> Vec<ParallelSlit> {
        form.slit_loops()
            .map(|l| {
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for &v in &loops[l] {
                    lo = lo.min(uv[v as usize][1]);
                    hi = hi.max(uv[v as usize][1]);
                }
                ParallelSlit {
                    boundary_loop: l,
                    abscissa: form.loop_values[l],
                    bottom: lo,
                    top: hi,
                }
            })
            .collect()
    };
    let mut map = ParallelSlitMap {
        slits: slits(&uv),
        uv,
        fold_repair: FoldRepair::default(),
        outer_loop: form.outer,
        inner_loop: form.inner,
        width: -form.loop_values[form.inner],
        height: form.periods[form.outer],
        conjugate_periods: form.periods.clone(),
        harmonic_residual: form.residual,
        flipped_faces: 0,
        factorizations: 2,
        cut,
        split,
    };
    let before = map.uv.clone();
    let tips = open_two_face_tips(&map.cut.mesh, &map.slit_loops()?, &mut map.uv, |t, a, b| {
        [t[0], 0.5 * (a[1] + b[1])]
    });
    if !tips.is_empty() {
        map.slits = slits(&map.uv);
    }
    map.fold_repair =
        repair_folds(&map.cut.mesh, &mut map.uv)?.since(&map.cut.mesh, &before, &map.uv);
    map.flipped_faces = flipped(map.cut.mesh.triangles(), &map.uv);
    crate::progress::report(MAP, 1.0);
    Ok(map)
}

/// Moves each slit tip that lies in two faces only back along its slit, to the middle of its two
/// neighbours on the loop, so that the neighbour further out becomes the tip: the loop turns by
/// `2 pi` at a tip, which two triangles' angles (each below `pi`) cannot fill, so one of the two
/// faces would fold whatever the repair did inside. `loops` are the slits' loops of `mesh` with
/// the parameter of each vertex along its slit, `halfway(t, a, b)` the point of the slit through
/// `t` halfway between `a` and `b` on it. Returns the vertices moved, increasing.
fn open_two_face_tips(
    mesh: &TriMesh,
    loops: &[SlitLoop],
    uv: &mut [[f64; 2]],
    halfway: impl Fn([f64; 2], [f64; 2], [f64; 2]) -> [f64; 2],
) -> Vec<u32> {
    let mut faces = vec![0usize; uv.len()];
    for t in mesh.triangles() {
        for &v in t {
            faces[v as usize] += 1;
        }
    }
    let mut moved = Vec::new();
    for lp in loops {
        let m = lp.vertices.len();
        let mut s = lp.parameter.clone();
        // A tip moved back can leave its neighbour, of two faces too, as the new tip.
        for _ in 0..m {
            let mut changed = false;
            for i in 0..m {
                let (a, b) = (s[(i + m - 1) % m], s[(i + 1) % m]);
                let v = lp.vertices[i];
                let tip = (s[i] > a && s[i] > b) || (s[i] < a && s[i] < b);
                if faces[v as usize] == 2 && tip && a != b {
                    s[i] = 0.5 * (a + b);
                    let (p, q) = (lp.vertices[(i + m - 1) % m], lp.vertices[(i + 1) % m]);
                    uv[v as usize] = halfway(uv[v as usize], uv[p as usize], uv[q as usize]);
                    moved.push(v);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
    moved.sort_unstable();
    moved.dedup();
    moved
}

/// The holomorphic 1-form `du + i *du` shared by both slit maps.
struct SlitForm {
    topology: Topology,
    he: HalfedgeMesh,
    basis: koebe_discrete::homology::HomologyBasis,
    outer: usize,
    inner: usize,
    /// `u` per vertex.
    u: Vec<f64>,
    /// `u` on each boundary loop.
    loop_values: Vec<f64>,
    /// `*du` per edge.
    conjugate: Vec<f64>,
    /// Conjugate period along each loop.
    periods: Vec<f64>,
    residual: f64,
}

impl SlitForm {
    fn new(
        mesh: &TriMesh,
        options: &SlitOptions,
        map: &'static str,
    ) -> Result<Self, ConformalError> {
        let topology = require_planar_domain(mesh, map)?;
        let n = topology.boundary_loops.len();
        let outer = outer_loop(mesh, &topology, options.outer_loop)?;
        let inner = match options.inner_loop {
            Some(k) if k < n && k != outer => k,
            Some(k) => {
                return Err(ConformalError::InvalidArgument(format!(
                    "inner loop {k} must be a boundary loop other than the outer loop {outer} \
                     (the mesh has {n} loops)"
                )))
            }
            None => usize::from(outer == 0),
        };
        let loops = &topology.boundary_loops;
        let others: Vec<usize> = (0..n).filter(|&k| k != outer).collect();

        // Harmonic measures of the inner loops: one factorization, n - 1 solves.
        crate::progress::report(map, 0.0);
        let laplacian = try_cotan_laplacian(mesh)?;
        let nv = mesh.vertex_count();
        let mut on_loop = vec![usize::MAX; nv];
        for (l, lp) in loops.iter().enumerate() {
            for &v in lp {
                on_loop[v as usize] = l;
            }
        }
        let free: Vec<usize> = (0..nv).filter(|&v| on_loop[v] == usize::MAX).collect();
        let measures: Vec<Vec<f64>> = {
            let data: Vec<Vec<f64>> = others
                .iter()
                .map(|&k| {
                    (0..nv)
                        .map(|v| if on_loop[v] == k { 1.0 } else { 0.0 })
                        .collect()
                })
                .collect();
            if free.is_empty() {
                data
            } else {
                let cholesky = Cholesky::new(&submatrix(&laplacian, &free, &free))?;
                let rhs: Vec<Vec<f64>> = data
                    .iter()
                    .map(|d| {
                        let ld = mul_vec(&laplacian, d);
                        free.iter().map(|&v| -ld[v]).collect()
                    })
                    .collect();
                let sol = cholesky.solve_many(&rhs);
                data.into_iter()
                    .zip(sol)
                    .map(|(mut d, s)| {
                        for (&v, x) in free.iter().zip(s) {
                            d[v] = x;
                        }
                        d
                    })
                    .collect()
            }
        };
        crate::progress::report(map, 0.25);
        // Fluxes P_jk = sum over loop j of (L f_k).
        let residuals: Vec<Vec<f64>> = measures.iter().map(|f| mul_vec(&laplacian, f)).collect();
        let flux = |j: usize, k: usize| -> f64 {
            loops[others[j]]
                .iter()
                .map(|&v| residuals[k][v as usize])
                .sum()
        };
        let m = others.len();
        let p: Vec<Vec<f64>> = (0..m)
            .map(|j| (0..m).map(|k| flux(j, k)).collect())
            .collect();
        let target: Vec<f64> = others
            .iter()
            .map(|&l| if l == inner { -2.0 * PI } else { 0.0 })
            .collect();
        let a = solve_small(p, target).ok_or_else(|| {
            ConformalError::InvalidArgument(
                "the period matrix of the harmonic measures is singular".into(),
            )
        })?;
        let mut u = vec![0.0; nv];
        for (ak, f) in a.iter().zip(&measures) {
            for (x, fv) in u.iter_mut().zip(f) {
                *x += ak * fv;
            }
        }
        let mut loop_values = vec![0.0; n];
        for (ak, &l) in a.iter().zip(&others) {
            loop_values[l] = *ak;
        }

        // The conjugate: sum_j c_j omega_j with int df_m ^ *du = <df_m, du>.
        let he = HalfedgeMesh::new(mesh)?;
        let basis = homology_basis_of(mesh, &he)?;
        let projector = HarmonicProjector::new(mesh, &he)?;
        // One projection (a solve of the factored Laplacian) per generator.
        let (omegas, residual) = harmonic_forms_dual(&he, &basis, &projector, |k, count| {
            crate::progress::report(map, 0.25 + 0.25 * k as f64 / count as f64)
        })?;
        if omegas.len() != m {
            return Err(ConformalError::InvalidArgument(format!(
                "expected {m} homology generators, found {}",
                omegas.len()
            )));
        }
        let du = exterior_derivative(&he, &u);
        let dfs: Vec<Vec<f64>> = measures
            .iter()
            .map(|f| exterior_derivative(&he, f))
            .collect();
        let wedge: Vec<Vec<f64>> = dfs
            .iter()
            .map(|df| omegas.iter().map(|w| wedge_integral(&he, df, w)).collect())
            .collect();
        let pairing: Vec<f64> = dfs
            .iter()
            .map(|df| inner_product(projector.weights(), df, &du))
            .collect();
        let c = solve_small(wedge, pairing).ok_or_else(|| {
            ConformalError::InvalidArgument(
                "the wedge pairing of the harmonic forms is singular".into(),
            )
        })?;
        let mut conjugate = vec![0.0; he.edge_count()];
        for (cj, w) in c.iter().zip(&omegas) {
            for (x, wv) in conjugate.iter_mut().zip(w) {
                *x += cj * wv;
            }
        }
        // Periods along the loops (halfedge loops run with the surface on their left).
        let mut periods = vec![0.0; n];
        for hl in he.boundary_loops() {
            let Some(&h0) = hl.first() else { continue };
            let l = on_loop[he.vertex(h0) as usize];
            if let Some(p) = periods.get_mut(l) {
                *p = hl.iter().map(|&h| halfedge_value(&he, &conjugate, h)).sum();
            }
        }
        Ok(Self {
            topology,
            he,
            basis,
            outer,
            inner,
            u,
            loop_values,
            conjugate,
            periods,
            residual,
        })
    }

    /// The loops other than `gamma_0` and `gamma_1`, in boundary-loop order.
    fn slit_loops(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.topology.boundary_loops.len()).filter(|&l| l != self.outer && l != self.inner)
    }
}

/// Faces whose image under `uv` has signed area `<= 0`.
/// Gaussian elimination with partial pivoting for a small dense system; `None` if singular.
fn solve_small(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for col in 0..n {
        let piv = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[piv][col].is_nan() || a[piv][col].abs() <= 1e-13 * scale {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            let pivot_row = a[col].clone();
            for (x, p) in a[r].iter_mut().zip(&pivot_row).skip(col) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
