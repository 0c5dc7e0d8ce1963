//! Conformal map of a planar multiply connected domain (genus 0, `n >= 2` boundary loops) onto a
//! circle domain, the unit disk minus `n - 1` disjoint round disks, by Koebe's iteration (Zeng,
//! Yin, Zhang, Luo, Gu 2009, "Generalized Koebe's method for conformal mapping multiply connected
//! domains"; linear convergence: Gu and Luo 2009; DESIGN section 4).
//!
//! 1. First layout: every hole but the first inner loop (or, when some hole of that layout
//!    cannot be filled, as a nearly slit-like loop can fold, the next one) is closed by a fan in 3D, and the
//!    resulting annulus is mapped onto `{r < |z| < 1}` ([`crate::annulus::annulus_map`]). The
//!    outer loop is now the unit circle, the open hole a concentric circle, both put back in
//!    cycle order ([`order_on_circle`]) as after every step.
//! 2. Fills: each hole's planar image is triangulated once (constrained Delaunay, refined to a
//!    25 degree angle bound with `spade`, boundary edges kept); from then on the layout is the
//!    input mesh plus these fills, with fixed connectivity.
//! 3. Koebe step for hole `k` (cyclically over the holes): the fills of the other holes stay, the
//!    fill of hole `k` is removed, so the layout is an annulus `A_k` between the outer loop and
//!    hole `k`. A disk automorphism `T(z) = (z - a) / (1 - conj(a) z)` puts the least-squares
//!    circle of hole `k` around 0 (concentric, `a` from the symmetric-point equation; if that
//!    point is not inside the hole, the fill vertex deepest inside it). Then `A_k` is mapped onto
//!    a round annulus, and the fill of hole `k` is re-placed harmonically (its first cotan
//!    weights) inside its new circle.
//!    - First cycle, afresh: `F` harmonic with `F = 0` on the outer loop and 1 on the hole
//!      (Dirichlet block), flux `P` through the hole, and `Psi = arg T(z) + psi` harmonic with the
//!      natural boundary condition (the whole annulus's Laplacian, one vertex pinned), `psi`
//!      single valued: `L psi = -L arg T(z)` with angle differences along the edges. The map is
//!      `exp(-2 pi F / P + i Psi)`: `Psi` is the conjugate of `-2 pi F / P`, with period `2 pi`.
//!      This discards the interior values of the first layout, whose fans are coarse, and until a
//!      hole has been open once its fill carries them along its boundary.
//!    - Later steps, as corrections: `phi = T(z) exp(h)` with `h = delta + i g` holomorphic on
//!      `A_k`: `delta` harmonic with `delta = -log|T(z)|` on the outer loop and
//!      `delta = c - log|T(z)|` on hole `k`, the constant `c` chosen so that `delta` has no flux
//!      through the hole (then `h` is single valued and `phi` winds once around the hole as
//!      `T(z)` does); `g` its conjugate, whose boundary values are the running integral of the
//!      outward flux of `delta` along each loop (Cauchy-Riemann: `dg/ds = d delta/dn`), extended
//!      harmonically with the relative constant that gives `g` no flux either (same Dirichlet
//!      block). In the continuum this is exactly the Koebe step; as a correction its
//!      discretization error is proportional to the correction, which falls geometrically, so
//!      the iteration reaches boundaries that are round to rounding error.
//!
//!    After a step the outer loop is exactly the unit circle and hole `k` exactly a circle
//!    centred at 0; a vertex of either that the step put past its neighbour is spread again
//!    in cycle order ([`order_on_circle`]) before the fill of hole `k` is re-placed.
//! 4. Normalization: a disk automorphism makes the chosen hole concentric, and a rotation puts the
//!    centre of the next hole (in boundary-loop order, cyclically) on the positive real axis
//!    (with a single hole: the first vertex of the outer loop on the positive real axis).
//!
//! The input's conformal structure is its 3D cotan Laplacian (fixed), the fills' that of their
//! current planar positions. Each open hole keeps the symbolic Cholesky factorization of its
//! Dirichlet block (the sparsity pattern of "hole `k` open" is the same in every cycle); a step
//! refactors it numerically and solves three right-hand sides (a fresh step also refactors the
//! pinned Laplacian of the annulus once).

mod fill;
pub(crate) mod geometry;
mod order;

pub use geometry::Circle;
pub use order::order_on_circle;

use crate::annulus::{annulus_map, AnnulusOptions};
use crate::error::ConformalError;
use crate::fold_repair::{flipped_count, repair_folds, FoldRepair};
use crate::topology_check::{outer_loop, require_planar_domain};
use fill::{unsigned_cotangents, Fill};
use geometry::{
    circle_deviation, circularity_error, complex, concentric_point, disk_automorphism, fit_circle,
    inside_polygon, point, Complex,
};
use koebe_discrete::try_cotan_laplacian;
use koebe_linalg::{Cholesky, SparseMatrix, TripletBuilder};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use std::f64::consts::PI;

const NONE: u32 = u32::MAX;

/// Options of [`circle_domain_map`].
#[derive(Clone, Debug, PartialEq)]
pub struct CircleDomainOptions {
    /// Stop when the circularity error (see [`CircleDomainMap::circularity_error_per_step`])
    /// falls below this; default `1e-9`.
    pub tolerance: f64,
    /// Largest number of annulus steps (the first layout included); default 200.
    pub max_iterations: usize,
    /// Which boundary loop (index into `Topology::boundary_loops`) goes to the unit circle;
    /// `None` (default) picks the longest loop (3D length).
    pub outer_loop: Option<usize>,
    /// The hole (index into `Topology::boundary_loops`, not the outer loop) that the final
    /// normalization makes concentric (centre 0); the rotation then puts the centre of the next
    /// hole in boundary-loop order (cyclically) on the positive real axis. With the outer loop on
    /// the unit circle this fixes the disk automorphism, so the circle domain is canonical.
    /// `None` (default) picks the first inner loop.
    pub normalized_hole: Option<usize>,
}

impl Default for CircleDomainOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 200,
            outer_loop: None,
            normalized_hole: None,
        }
    }
}

/// A conformal map onto a circle domain and how the Koebe iteration ended.
#[derive(Clone, Debug, PartialEq)]
pub struct CircleDomainMap {
    /// Image of every vertex of the input mesh, #V by 2, in the input's vertex order.
    pub uv: Vec<[f64; 2]>,
    /// The boundary circles, least-squares fits of the images of the loops: the outer loop
    /// first (the unit circle), then the holes in boundary-loop order (`Topology::boundary_loops`
    /// with the outer loop left out).
    pub circles: Vec<Circle>,
    /// For each entry of `circles`, the index of its loop in `Topology::boundary_loops`.
    pub circle_loops: Vec<usize>,
    /// Annulus steps taken, the first layout included.
    pub iterations: usize,
    /// Whether the circularity error fell below the tolerance.
    pub converged: bool,
    /// After each step, the largest over the holes of `max_i | |p_i - c| - r | / r`, the relative
    /// deviation of the hole's boundary vertices `p_i` from their least-squares circle `(c, r)`.
    pub circularity_error_per_step: Vec<f64>,
    /// The same measure on the final map, over all loops.
    pub max_circularity_error: f64,
    /// Numeric sparse Cholesky factorizations computed (each symbolic one comes with one).
    pub numeric_factorizations: usize,
    /// Symbolic sparse Cholesky factorizations computed: two for the first layout, and per hole
    /// three: its fill's re-placement, its Dirichlet block and (first cycle) its pinned annulus
    /// Laplacian; the same however many steps are taken.
    pub symbolic_factorizations: usize,
    /// Vertices added inside the holes by the fills.
    pub fill_vertices: usize,
    /// Faces of the input whose image has signed area `<= 0`.
    pub flipped_faces: usize,
    /// What the fold repair did: flipped faces of the Koebe iteration's last layout laid out
    /// again by convex combinations with the rest held
    /// ([`crate::fold_repair::repair_folds`]); all zero when nothing was flipped.
    pub fold_repair: FoldRepair,
    /// Boundary vertices that steps had put past a neighbour on their circle and that were
    /// spread again in cycle order ([`order_on_circle`]), summed over the steps.
    pub reordered_vertices: usize,
}

/// Maps `mesh` (a connected orientable manifold of genus 0 with at least two boundary loops)
/// conformally onto a circle domain by Koebe's iteration; see the module documentation for the
/// steps and the normalization. With two loops this is the annulus map, normalized.
///
/// Fails with [`ConformalError::Topology`] for another topology, with
/// [`ConformalError::InvalidArgument`] for an `outer_loop` or `normalized_hole` that does not
/// exist (or names the outer loop) or a non-positive tolerance, with
/// [`ConformalError::UnfillableHole`] for a hole whose planar image cannot be filled (it folded
/// over, whichever hole is kept open first), with [`ConformalError::NonFiniteVertex`] /
/// [`ConformalError::DegenerateFace`] naming a bad vertex or face, and with
/// [`ConformalError::Linalg`] if a Laplacian block cannot be factored (a fill folded over
/// during the iteration).
pub fn circle_domain_map(
    mesh: &TriMesh,
    options: &CircleDomainOptions,
) -> Result<CircleDomainMap, ConformalError> {
    let topology = require_planar_domain(mesh, "circle domain map")?;
    if options.tolerance.is_nan() || options.tolerance <= 0.0 {
        return Err(ConformalError::InvalidArgument(format!(
            "the tolerance must be positive, not {}",
            options.tolerance
        )));
    }
    let loops = &topology.boundary_loops;
    let n = loops.len();
    let outer = outer_loop(mesh, &topology, options.outer_loop)?;
    let holes: Vec<usize> = (0..n).filter(|&k| k != outer).collect();
    let normalized = match options.normalized_hole {
        None => 0,
        Some(k) => holes.iter().position(|&h| h == k).ok_or_else(|| {
            ConformalError::InvalidArgument(format!(
                "normalized hole {k} is not an inner loop (the mesh has {n} boundary loops, \
                 the outer one is {outer})"
            ))
        })?,
    };
    // The first layout keeps one hole open; a hole that is nearly a slit (a closed eye) can
    // fold in the layouts that close it by a fan, so each hole is tried as the open one until
    // every hole's image can be filled.
    let mut koebe = KoebeIteration::new(mesh, &topology, outer, &holes, 0);
    for open in 1..holes.len() {
        let unfillable = matches!(
            koebe,
            Err(ConformalError::InvalidArgument(_) | ConformalError::UnfillableHole { .. })
        );
        if !unfillable {
            break;
        }
        if let Ok(other) = KoebeIteration::new(mesh, &topology, outer, &holes, open) {
            koebe = Ok(other);
        }
    }
    let mut koebe = koebe?;
    let mut errors = vec![koebe.circularity()];
    let mut step = 1;
    while step < options.max_iterations
        && (errors[errors.len() - 1] >= options.tolerance
            || (holes.len() > 1 && step <= holes.len()))
    {
        // The first cycle recomputes the map (the fans of the first layout are coarse, and a
        // fill is only as good as the map it was laid out from until its hole has been open
        // once); the later steps correct it.
        let fresh = step <= holes.len();
        koebe.step((step - 1) % holes.len(), fresh)?;
        errors.push(koebe.circularity());
        crate::progress::report(
            "koebe iteration",
            crate::progress::convergence(errors[0], errors[errors.len() - 1], options.tolerance),
        );
        step += 1;
    }
    let converged = errors[errors.len() - 1] < options.tolerance;
    koebe.normalize(normalized)?;

    let nv = mesh.vertex_count();
    let z = &koebe.z[..nv];
    let mut circles = Vec::with_capacity(n);
    let mut circle_loops = Vec::with_capacity(n);
    let mut worst = 0.0f64;
    for &l in std::iter::once(&outer).chain(&holes) {
        let points: Vec<Complex> = loops[l].iter().map(|&v| z[v as usize]).collect();
        let Some(circle) = fit_circle(&points) else {
            return Err(ConformalError::InvalidArgument(format!(
                "the image of boundary loop {l} is degenerate"
            )));
        };
        worst = worst.max(circle_deviation(&points, &circle));
        circles.push(circle);
        circle_loops.push(l);
    }
    let mut uv: Vec<[f64; 2]> = z.iter().map(|&p| point(p)).collect();
    let fold_repair = repair_folds(mesh, &mut uv)?;
    let flipped_faces = flipped_count(mesh.triangles(), &uv);
    Ok(CircleDomainMap {
        uv,
        fold_repair,
        circles,
        circle_loops,
        iterations: errors.len(),
        converged,
        circularity_error_per_step: errors,
        max_circularity_error: worst,
        numeric_factorizations: koebe.numeric,
        symbolic_factorizations: koebe.symbolic,
        fill_vertices: koebe.z.len() - nv,
        flipped_faces,
        reordered_vertices: koebe.reordered,
    })
}

/// The state of the Koebe iteration: positions of the layout (input vertices, then the fills'
/// interior vertices), the fills, and one Dirichlet configuration per open hole.
struct KoebeIteration {
    /// Cotan Laplacian of the input mesh (3D), #V by #V.
    laplacian: SparseMatrix,
    /// Current planar positions of the layout.
    z: Vec<Complex>,
    outer_loop: Vec<u32>,
    hole_loops: Vec<Vec<u32>>,
    /// Input (3D) edge lengths along the outer loop and along each hole, edge `i` from vertex
    /// `i` to `i + 1`.
    outer_lengths: Vec<f64>,
    hole_lengths: Vec<Vec<f64>>,
    /// Boundary vertices put back in cycle order, over all steps.
    reordered: usize,
    fills: Vec<Fill>,
    configs: Vec<Option<Configuration>>,
    /// Per hole, the pinned whole-annulus configuration of the first cycle's fresh steps.
    neumann: Vec<Option<Configuration>>,
    numeric: usize,
    symbolic: usize,
}

/// "Hole `k` open": the Dirichlet block of the layout's Laplacian without the fill of hole `k`,
/// with the outer loop and hole `k` fixed, and its factorization.
struct Configuration {
    /// Per layout vertex, its unknown's index, or `NONE` on the two fixed loops and in the fill
    /// of hole `k`.
    slot: Vec<u32>,
    /// The layout vertex of each unknown.
    free: Vec<u32>,
    matrix: SparseMatrix,
    /// Values of `matrix` from the input's faces (the fills' entries are added per step).
    base: Vec<f64>,
    /// Per triangle of an active fill: its corners and the value index of each of the 9 entries
    /// `(corner r, corner s)` at `3 r + s`.
    fill_entries: Vec<([u32; 3], [usize; 9])>,
    cholesky: Option<Cholesky>,
}

impl KoebeIteration {
    /// First layout (the annulus map with every hole but `holes[open]` closed by a 3D fan) and
    /// the planar fills.
    fn new(
        mesh: &TriMesh,
        topology: &Topology,
        outer: usize,
        holes: &[usize],
        open: usize,
    ) -> Result<Self, ConformalError> {
        let loops = &topology.boundary_loops;
        let nv = mesh.vertex_count();
        let mut positions = mesh.positions().to_vec();
        let mut triangles = mesh.triangles().to_vec();
        for (_, &h) in holes.iter().enumerate().filter(|&(k, _)| k != open) {
            let lp = &loops[h];
            let mut apex = [0.0; 3];
            for &v in lp {
                let p = mesh.position(v as usize);
                for k in 0..3 {
                    apex[k] += p[k] / lp.len() as f64;
                }
            }
            let a = positions.len() as u32;
            positions.push(apex);
            for i in 0..lp.len() {
                triangles.push([a, lp[(i + 1) % lp.len()], lp[i]]);
            }
        }
        let filled = TriMesh::new(positions, triangles)?;
        let filled_topology = Topology::new(&filled)?;
        let outer_index = filled_topology
            .boundary_loops
            .iter()
            .position(|lp| lp.contains(&loops[outer][0]))
            .ok_or_else(|| {
                ConformalError::InvalidArgument("closing the holes lost the outer loop".into())
            })?;
        let first = annulus_map(
            &filled,
            &AnnulusOptions {
                outer_loop: Some(outer_index),
            },
        )?;
        let mut z: Vec<Complex> = first.uv[..nv].iter().map(|&p| complex(p)).collect();
        // Orientation preserving: the input's faces counter-clockwise in the plane.
        let area: f64 = mesh
            .triangles()
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| z[v as usize]);
                (b.re - a.re) * (c.im - a.im) - (b.im - a.im) * (c.re - a.re)
            })
            .sum();
        if area < 0.0 {
            for p in &mut z {
                *p = p.conj();
            }
        }
        let hole_loops: Vec<Vec<u32>> = holes.iter().map(|&h| loops[h].clone()).collect();
        let lengths = |lp: &[u32]| -> Vec<f64> {
            (0..lp.len())
                .map(|i| {
                    let (p, q) = (
                        mesh.position(lp[i] as usize),
                        mesh.position(lp[(i + 1) % lp.len()] as usize),
                    );
                    let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
                    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
                })
                .collect()
        };
        let outer_lengths = lengths(&loops[outer]);
        let hole_lengths: Vec<Vec<f64>> = hole_loops.iter().map(|lp| lengths(lp)).collect();
        // The annulus map's two circles put back in cycle order before the fills are laid out
        // in its image, as after every step.
        let reordered = order_loop(&mut z, &loops[outer], &outer_lengths)
            + order_loop(&mut z, &hole_loops[0], &hole_lengths[0]);
        let mut fills = Vec::new();
        if holes.len() > 1 {
            for (k, lp) in hole_loops.iter().enumerate() {
                let (fill, interior) = Fill::new(&z, lp, z.len(), holes[k])?;
                z.extend(interior);
                fills.push(fill);
            }
            check_layout(mesh, &fills, z.len())?;
        }
        let fill_factorizations: usize = fills.iter().map(Fill::factorizations).sum();
        Ok(Self {
            laplacian: try_cotan_laplacian(mesh)?,
            z,
            outer_lengths,
            hole_lengths,
            reordered,
            outer_loop: loops[outer].clone(),
            hole_loops,
            configs: (0..holes.len()).map(|_| None).collect(),
            neumann: (0..holes.len()).map(|_| None).collect(),
            fills,
            numeric: first.factorizations + fill_factorizations,
            symbolic: first.factorizations + fill_factorizations,
        })
    }

    /// The largest relative deviation of a hole from its least-squares circle.
    fn circularity(&self) -> f64 {
        self.hole_loops
            .iter()
            .map(|lp| {
                let points: Vec<Complex> = lp.iter().map(|&v| self.z[v as usize]).collect();
                circularity_error(&points)
            })
            .fold(0.0f64, f64::max)
    }

    /// One Koebe step with hole `k` (index into the holes) open; see the module documentation.
    /// A `fresh` step recomputes the annulus map of the layout from scratch (the harmonic
    /// measure and its conjugate), discarding the interior values of the current map; the others
    /// correct the current map by `exp(delta + i g)`.
    fn step(&mut self, k: usize, fresh: bool) -> Result<(), ConformalError> {
        let a = self.centring_point(k);
        self.z
            .par_iter_mut()
            .for_each(|p| *p = disk_automorphism(a, *p));
        if self.configs[k].is_none() {
            self.configs[k] = Some(self.configuration(k, false)?);
        }
        if fresh && self.neumann[k].is_none() {
            self.neumann[k] = Some(self.configuration(k, true)?);
        }
        let Some(config) = self.configs[k].as_mut() else {
            return Ok(());
        };
        self.symbolic += usize::from(config.refactor(&self.z)?);
        self.numeric += 1;
        let neumann = if fresh {
            self.neumann[k].as_mut()
        } else {
            None
        };
        if let Some(nc) = neumann {
            self.symbolic += usize::from(nc.refactor(&self.z)?);
            self.numeric += 1;
        }
        let z = &self.z;
        let Some(cholesky) = config.cholesky.as_ref() else {
            return Ok(());
        };
        let laplacian = &self.laplacian;
        let outer = &self.outer_loop;
        let inner = &self.hole_loops[k];
        let fixed: Vec<u32> = outer.iter().chain(inner).copied().collect();
        let slot = &config.slot;

        // F: the harmonic measure of hole k (0 on the outer loop, 1 on the hole); with
        // delta_a = -log|z| on both loops in the same solve for a correction step.
        let mut data_f = vec![0.0; z.len()];
        for &v in inner {
            data_f[v as usize] = 1.0;
        }
        let mut data_delta = vec![0.0; z.len()];
        let mut rhs = vec![dirichlet_rhs(laplacian, slot, &fixed, &data_f)];
        if !fresh {
            for &v in &fixed {
                data_delta[v as usize] = -z[v as usize].norm().ln();
            }
            rhs.push(dirichlet_rhs(laplacian, slot, &fixed, &data_delta));
        }
        let sol = cholesky.solve_many(&rhs);
        let f = with_solution(slot, data_f, &sol[0]);
        let flux_f = flux(laplacian, inner, &f);
        if !flux_f.is_finite() || flux_f == 0.0 {
            return Err(ConformalError::InvalidArgument(format!(
                "the harmonic measure of hole {k} has no flux"
            )));
        }
        let update: Vec<Complex> = if let Some(nc) = self.neumann[k].as_ref().filter(|_| fresh) {
            // phi = exp(-s F + i Psi), s = 2 pi / P: Psi = arg z + psi harmonic with the natural
            // (Neumann) condition, psi single valued: L psi = -L arg z (angle differences along
            // the edges), the Laplacian of the whole annulus with one vertex pinned.
            let angle = |i: usize, j: usize| (z[j] / z[i]).arg();
            let size = nc.free.len();
            let mut rhs = vec![0.0; size];
            for (col, &vj) in nc.free.iter().enumerate() {
                let range = nc.matrix.symbolic().col_range(col);
                let rows = &nc.matrix.symbolic().row_idx()[range.clone()];
                for (&row, &l) in rows.iter().zip(&nc.matrix.val()[range]) {
                    if row != col {
                        rhs[row] -= l * angle(nc.free[row] as usize, vj as usize);
                    }
                }
            }
            let pinned = outer[0] as usize;
            for (i, l) in column(laplacian, pinned) {
                if let Some(&s) = nc.slot.get(i).filter(|&&s| s != NONE) {
                    rhs[s as usize] -= l * angle(i, pinned);
                }
            }
            let Some(nchol) = nc.cholesky.as_ref() else {
                return Ok(());
            };
            let sol = nchol.solve_many(&[rhs]);
            let psi = with_solution(&nc.slot, vec![0.0; z.len()], &sol[0]);
            let s = 2.0 * PI / flux_f;
            (0..z.len())
                .map(|v| Complex::new(-s * f[v] - z[v].norm().ln(), psi[v]).exp())
                .collect()
        } else {
            let mut delta = with_solution(slot, data_delta, &sol[1]);
            let c = -flux(laplacian, inner, &delta) / flux_f;
            for (d, fv) in delta.iter_mut().zip(&f) {
                *d += c * fv;
            }
            // Conjugate: dg/ds = d delta/dn along each loop, extended harmonically.
            let mut data_g = vec![0.0; z.len()];
            for lp in [outer, inner] {
                conjugate_along_loop(laplacian, z, lp, &delta, &mut data_g);
            }
            let sol = cholesky.solve_many(&[dirichlet_rhs(laplacian, slot, &fixed, &data_g)]);
            let mut g = with_solution(slot, data_g, &sol[0]);
            let cg = -flux(laplacian, inner, &g) / flux_f;
            for (gv, fv) in g.iter_mut().zip(&f) {
                *gv += cg * fv;
            }
            delta
                .iter()
                .zip(&g)
                .map(|(&d, &gv)| Complex::new(d, gv).exp())
                .collect()
        };
        let fixed_flags = {
            let mut flags = vec![false; z.len()];
            for &v in &fixed {
                flags[v as usize] = true;
            }
            flags
        };
        let nv = laplacian.nrows();
        self.z.par_iter_mut().enumerate().for_each(|(v, p)| {
            if v < nv || slot[v] != NONE || fixed_flags[v] {
                *p *= update[v];
            }
        });
        if let Some(v) = self.z.iter().position(|p| !p.is_finite()) {
            return Err(ConformalError::NonFiniteResult {
                method: "circle domain map",
                vertex: v,
            });
        }
        self.order_loops(k);
        if let Some(fill) = self.fills.get(k) {
            fill.replace(&mut self.z);
        }
        Ok(())
    }

    /// After the step for hole `k`: the outer loop (the unit circle) and hole `k` (a circle
    /// centred at 0) put back in cycle order on their circles ([`order_on_circle`]). A loop
    /// that does not wind once is left as it is (the fill and the circularity report it).
    fn order_loops(&mut self, k: usize) {
        self.reordered += order_loop(&mut self.z, &self.outer_loop, &self.outer_lengths)
            + order_loop(&mut self.z, &self.hole_loops[k], &self.hole_lengths[k]);
    }

    /// The point the step for hole `k` moves to 0: the symmetric point of the hole's
    /// least-squares circle, if it lies inside the hole; else the fill vertex farthest from the
    /// hole's boundary.
    fn centring_point(&self, k: usize) -> Complex {
        let polygon: Vec<Complex> = self.hole_loops[k]
            .iter()
            .map(|&v| self.z[v as usize])
            .collect();
        if let Some(a) = fit_circle(&polygon).and_then(|c| concentric_point(&c)) {
            if inside_polygon(&polygon, a) {
                return a;
            }
        }
        let centroid = polygon
            .iter()
            .fold(Complex::ZERO, |s, &p| s + p)
            .scale(1.0 / polygon.len() as f64);
        let Some(fill) = self.fills.get(k) else {
            return centroid;
        };
        let depth = |p: Complex| {
            polygon
                .iter()
                .map(|&q| (p - q).norm())
                .fold(f64::INFINITY, f64::min)
        };
        (fill.first..fill.first + fill.interior)
            .map(|v| self.z[v])
            .max_by(|&p, &q| depth(p).total_cmp(&depth(q)))
            .unwrap_or(centroid)
    }

    /// Builds configuration `k`: the unknowns, the pattern of the Dirichlet block (`neumann`:
    /// of the whole annulus's Laplacian with the outer loop's first vertex pinned) and the value
    /// positions of the active fills' entries.
    fn configuration(&self, k: usize, neumann: bool) -> Result<Configuration, ConformalError> {
        let total = self.z.len();
        let nv = self.laplacian.nrows();
        let mut slot = vec![0u32; total];
        if neumann {
            if let Some(&v) = self.outer_loop.first() {
                slot[v as usize] = NONE;
            }
        } else {
            for &v in self.outer_loop.iter().chain(&self.hole_loops[k]) {
                slot[v as usize] = NONE;
            }
        }
        if let Some(fill) = self.fills.get(k) {
            for s in &mut slot[fill.first..fill.first + fill.interior] {
                *s = NONE;
            }
        }
        let mut count = 0u32;
        for s in &mut slot {
            if *s != NONE {
                *s = count;
                count += 1;
            }
        }
        let size = count as usize;
        let active: Vec<&Fill> = self
            .fills
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != k)
            .map(|(_, f)| f)
            .collect();
        let fill_faces: usize = active.iter().map(|f| f.triangles.len()).sum();
        let mut builder =
            TripletBuilder::with_capacity(size, size, self.laplacian.val().len() + 9 * fill_faces);
        for j in 0..nv {
            if slot[j] == NONE {
                continue;
            }
            for (i, x) in column(&self.laplacian, j) {
                if slot[i] != NONE {
                    builder.push(slot[i] as usize, slot[j] as usize, x);
                }
            }
        }
        for f in &active {
            for t in &f.triangles {
                for r in 0..3 {
                    for s in 0..3 {
                        builder.push(
                            slot[t[r] as usize] as usize,
                            slot[t[s] as usize] as usize,
                            0.0,
                        );
                    }
                }
            }
        }
        let matrix = builder.build()?;
        let base = matrix.val().to_vec();
        let mut fill_entries = Vec::with_capacity(fill_faces);
        for f in &active {
            for t in &f.triangles {
                let mut slots = [0usize; 9];
                for r in 0..3 {
                    for s in 0..3 {
                        let (row, col) =
                            (slot[t[r] as usize] as usize, slot[t[s] as usize] as usize);
                        let range = matrix.symbolic().col_range(col);
                        let rows = &matrix.symbolic().row_idx()[range.clone()];
                        let Ok(p) = rows.binary_search(&row) else {
                            return Err(ConformalError::InvalidArgument(
                                "a fill entry is missing from the Laplacian pattern".into(),
                            ));
                        };
                        slots[3 * r + s] = range.start + p;
                    }
                }
                fill_entries.push((*t, slots));
            }
        }
        let mut free = vec![0u32; size];
        for (v, &s) in slot.iter().enumerate() {
            if s != NONE {
                free[s as usize] = v as u32;
            }
        }
        Ok(Configuration {
            slot,
            free,
            matrix,
            base,
            fill_entries,
            cholesky: None,
        })
    }

    /// Final normalization: hole `h` concentric, the next hole's centre on the positive real
    /// axis (one hole: the outer loop's first vertex there).
    fn normalize(&mut self, h: usize) -> Result<(), ConformalError> {
        let fit = |z: &[Complex], lp: &[u32]| {
            let points: Vec<Complex> = lp.iter().map(|&v| z[v as usize]).collect();
            fit_circle(&points)
        };
        let a = fit(&self.z, &self.hole_loops[h])
            .and_then(|c| concentric_point(&c))
            .ok_or_else(|| {
                ConformalError::InvalidArgument(
                    "the normalized hole's image is not a circle inside the unit disk".into(),
                )
            })?;
        self.z
            .par_iter_mut()
            .for_each(|p| *p = disk_automorphism(a, *p));
        let reference = if self.hole_loops.len() > 1 {
            let next = (h + 1) % self.hole_loops.len();
            fit(&self.z, &self.hole_loops[next]).map(|c| complex(c.center))
        } else {
            self.outer_loop.first().map(|&v| self.z[v as usize])
        };
        if let Some(r) = reference.filter(|r| r.norm() > 0.0) {
            let rotation = r.conj().scale(1.0 / r.norm());
            self.z.par_iter_mut().for_each(|p| *p *= rotation);
        }
        Ok(())
    }
}

impl Configuration {
    /// Writes the fills' current planar cotan weights into the matrix and refactors it
    /// numerically (the first time symbolically too, then returns `true`). A fill triangle
    /// that a step has turned over (a hole's boundary bent inward under a triangle with three
    /// boundary corners) adds the Dirichlet energy of its unoriented shape, so the block stays
    /// positive definite; its hole's fill is re-placed when the hole is next open.
    fn refactor(&mut self, z: &[Complex]) -> Result<bool, ConformalError> {
        let mut values = self.base.clone();
        let contributions: Vec<[f64; 9]> = self
            .fill_entries
            .par_iter()
            .map(|(t, _)| {
                let cot = unsigned_cotangents(t.map(|v| z[v as usize]));
                let mut local = [0.0; 9];
                for (c, &cot_c) in cot.iter().enumerate() {
                    let (i, j) = ((c + 1) % 3, (c + 2) % 3);
                    let w = 0.5 * cot_c;
                    local[3 * i + i] += w;
                    local[3 * j + j] += w;
                    local[3 * i + j] -= w;
                    local[3 * j + i] -= w;
                }
                local
            })
            .collect();
        for ((_, slots), local) in self.fill_entries.iter().zip(&contributions) {
            for (s, x) in slots.iter().zip(local) {
                values[*s] += x;
            }
        }
        self.matrix.val_mut().copy_from_slice(&values);
        match self.cholesky.as_mut() {
            Some(c) => {
                c.refactor(&self.matrix)?;
                Ok(false)
            }
            None => {
                self.cholesky = Some(Cholesky::new(&self.matrix)?);
                Ok(true)
            }
        }
    }
}

/// Puts the vertices of the loop `lp` (at `z`, on a circle about 0) back in cycle order on the
/// circle about 0 of their mean radius ([`order_on_circle`], spread by the input's edge
/// `lengths`) and returns how many it moved; a loop that does not wind once is left as it is
/// (the fill and the circularity report it).
fn order_loop(z: &mut [Complex], lp: &[u32], lengths: &[f64]) -> usize {
    let mut points: Vec<[f64; 2]> = lp.iter().map(|&v| point(z[v as usize])).collect();
    let radius = points.iter().map(|p| p[0].hypot(p[1])).sum::<f64>() / points.len() as f64;
    let circle = Circle {
        center: [0.0, 0.0],
        radius,
    };
    match order_on_circle(&mut points, lengths, &circle) {
        Some(moved) if moved > 0 => {
            for (&v, &p) in lp.iter().zip(&points) {
                z[v as usize] = complex(p);
            }
            moved
        }
        _ => 0,
    }
}

/// Checks that the input mesh with its fills is a topological disk (the fills close the holes
/// exactly).
fn check_layout(mesh: &TriMesh, fills: &[Fill], total: usize) -> Result<(), ConformalError> {
    let mut triangles = mesh.triangles().to_vec();
    for f in fills {
        triangles.extend_from_slice(&f.triangles);
    }
    let positions = vec![[0.0; 3]; total];
    let layout = TriMesh::new(positions, triangles)?;
    let topology = Topology::new(&layout)?;
    if topology.boundary_loops.len() != 1 || topology.genus != Some(0) || !topology.manifold {
        return Err(ConformalError::InvalidArgument(format!(
            "the hole fills do not close the holes: the filled layout has {}",
            topology.describe()
        )));
    }
    Ok(())
}

/// The stored entries `(row, value)` of column `j`.
fn column(a: &SparseMatrix, j: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
    let range = a.symbolic().col_range(j);
    a.symbolic().row_idx()[range.clone()]
        .iter()
        .copied()
        .zip(a.val()[range].iter().copied())
}

/// Right-hand side `-L_{free, fixed} x_fixed` of a Dirichlet problem with values `data` on the
/// `fixed` vertices (all of the input mesh; their neighbours too).
fn dirichlet_rhs(laplacian: &SparseMatrix, slot: &[u32], fixed: &[u32], data: &[f64]) -> Vec<f64> {
    let size = slot.iter().filter(|&&s| s != NONE).count();
    let mut rhs = vec![0.0; size];
    for &b in fixed {
        let x = data[b as usize];
        if x == 0.0 {
            continue;
        }
        for (i, l) in column(laplacian, b as usize) {
            if let Some(&s) = slot.get(i).filter(|&&s| s != NONE) {
                rhs[s as usize] -= l * x;
            }
        }
    }
    rhs
}

/// `data` with the unknowns replaced by `solution`.
fn with_solution(slot: &[u32], mut data: Vec<f64>, solution: &[f64]) -> Vec<f64> {
    for (x, &s) in data.iter_mut().zip(slot) {
        if s != NONE {
            *x = solution[s as usize];
        }
    }
    data
}

/// Outward flux `sum_b (L x)_b` of `x` through the loop `lp` (rows of the input's Laplacian).
fn flux(laplacian: &SparseMatrix, lp: &[u32], x: &[f64]) -> f64 {
    lp.iter()
        .map(|&b| {
            column(laplacian, b as usize)
                .map(|(i, l)| l * x[i])
                .sum::<f64>()
        })
        .sum()
}

/// Boundary values of the conjugate of `delta` along the loop `lp` (surface on the left): the
/// running sum of the outward fluxes `(L delta)_b`, each vertex's flux split between its two
/// boundary edges in proportion to their (planar) lengths; 0 at the loop's first vertex.
fn conjugate_along_loop(
    laplacian: &SparseMatrix,
    z: &[Complex],
    lp: &[u32],
    delta: &[f64],
    out: &mut [f64],
) {
    let m = lp.len();
    let q: Vec<f64> = lp
        .iter()
        .map(|&b| {
            column(laplacian, b as usize)
                .map(|(i, l)| l * delta[i])
                .sum::<f64>()
        })
        .collect();
    let len: Vec<f64> = (0..m)
        .map(|i| (z[lp[(i + 1) % m] as usize] - z[lp[i] as usize]).norm())
        .collect();
    let mut g = 0.0;
    for i in 0..m {
        out[lp[i] as usize] = g;
        let next = (i + 1) % m;
        let prev = (i + m - 1) % m;
        let after = (next + 1) % m;
        let share = |l: f64, total: f64| if total > 0.0 { l / total } else { 0.5 };
        g +=
            q[i] * share(len[i], len[prev] + len[i]) + q[next] * share(len[i], len[i] + len[after]);
    }
}
