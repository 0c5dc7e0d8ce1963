//! Conformal map of a topological quadrilateral (a disk with four marked boundary corners
//! `a, b, c, d` in boundary order) onto a rectangle, and its conformal module (DESIGN section 4).
//!
//! `f` is harmonic with `f = 0` on side `(a, b)`, `f = 1` on side `(c, d)` and the natural
//! (Neumann) condition on the other two sides; its conjugate is, up to the factor `int |grad
//! f|^2`, the harmonic `u` with `u = 0` on side `(d, a)`, `u = 1` on side `(b, c)` and Neumann on
//! the first two (each is one Cholesky of its free block of the cotan Laplacian). In the limit
//! `E(f) E(u) = 1`; the width of the rectangle of height 1 is taken as the geometric mean
//! `W = sqrt(E(f) / E(u))`, and the map is `z = u + i f / W` onto `[0, 1] x [0, 1 / W]`: side
//! `(a, b)` on the real axis from 0 to 1, `c` at `1 + i / W`. The module (height over width) is
//! `1 / W`; for an `A x B` rectangle with side `(a, b)` of length `A` it is `B / A`.

use crate::annulus::dirichlet_harmonic;
use crate::error::ConformalError;
use crate::fold_repair::{repair_folds, FoldRepair};
use crate::sides::split_dividing_edges;
use crate::topology_check::gate;
use koebe_discrete::try_cotan_laplacian;
use koebe_linalg::quadratic_form;
use koebe_mesh::topology::TopologyRequirement;
use koebe_mesh::{AsSurface, TriMesh};

/// A conformal map of a quadrilateral onto a rectangle.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadrilateralMap {
    /// Image of every vertex, in `[0, 1] x [0, module]`: the input's vertices first, in their
    /// order, then the vertices `split` added.
    pub uv: Vec<[f64; 2]>,
    /// The mesh the map is on when the input had dividing edges (interior edges with both ends
    /// on one side): the input with each of them split at its midpoint, the same surface with
    /// one new interior vertex per split, numbered after the input's. `None` when the map is on
    /// the input itself.
    pub split: Option<TriMesh>,
    /// Conformal module: height over width of the rectangle.
    pub module: f64,
    /// The module from the first function alone, `1 / E(f)`.
    pub module_from_first: f64,
    /// The module from the second function alone, `E(u)`; its ratio to `module_from_first`
    /// measures the discretization error (1 in the limit).
    pub module_from_second: f64,
    /// The corners `a, b, c, d`.
    pub corners: [u32; 4],
    /// Where the boundary vertices went: where the harmonic functions put them, or, when that
    /// map could not be made bijective, a fallback.
    pub boundary: SideLayout,
    /// Sparse Cholesky factorizations computed (one per harmonic function).
    pub factorizations: usize,
    /// What the fold repair did: faces the harmonic functions flipped (negative cotan weights
    /// on obtuse meshes) laid out again by convex combinations with the rest held
    /// ([`crate::fold_repair::repair_folds`]); all zero when nothing was flipped.
    pub fold_repair: FoldRepair,
}

/// How the boundary vertices of a [`QuadrilateralMap`] are placed on the rectangle's sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SideLayout {
    /// Where the conformal map's harmonic functions put them.
    Conformal,
    /// The conformal positions, sorted into the boundary's order along each side (negative
    /// cotan weights had put some out of order), then the folds repaired.
    Ordered,
    /// Spaced by their 3D arc length along each side, the interior harmonic with these
    /// boundary values, then the folds repaired (when the conformal boundary is crowded past
    /// what double precision resolves).
    ArcLength,
}

/// Maps the disk `mesh` with boundary corners `corners = [a, b, c, d]` (in the order of the
/// boundary loop, surface on the left) conformally onto a rectangle; see the module docs.
/// Dividing edges (interior edges with both ends on one side) are split first
/// ([`QuadrilateralMap::split`]), and faces the harmonic functions flip are repaired.
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::InvalidVertex`] naming a corner that is not on the boundary, repeats
/// another, or is out of boundary order, with [`ConformalError::Discrete`] for a degenerate face
/// and with [`ConformalError::Linalg`] if a block cannot be factored.
pub fn quadrilateral_map(
    input: &impl AsSurface,
    corners: [u32; 4],
) -> Result<QuadrilateralMap, ConformalError> {
    let surface = gate(
        input,
        &TopologyRequirement::disk(),
        "quadrilateral map",
        "a connected orientable manifold of genus 0 with one boundary loop",
    )?;
    let (mesh, topology) = (surface.mesh(), surface.topology());
    let boundary = &topology.boundary_loops[0];
    let n = boundary.len();
    let mut index = [0usize; 4];
    for (k, &c) in corners.iter().enumerate() {
        let Some(i) = boundary.iter().position(|&v| v == c) else {
            return Err(ConformalError::InvalidVertex {
                vertex: c as usize,
                role: "quadrilateral corner",
                reason: "it is not a boundary vertex".into(),
            });
        };
        index[k] = i;
    }
    // Positions along the loop starting at a must increase strictly.
    let rel: Vec<usize> = index.iter().map(|&i| (i + n - index[0]) % n).collect();
    for k in 1..4 {
        if rel[k] <= rel[k - 1] {
            return Err(ConformalError::InvalidVertex {
                vertex: corners[k] as usize,
                role: "quadrilateral corner",
                reason: "the corners must be distinct and follow the boundary loop's order \
                         (surface on the left)"
                    .into(),
            });
        }
    }
    let side = |from: usize, to: usize| -> Vec<u32> {
        let len = (index[to] + n - index[from]) % n;
        (0..=len).map(|s| boundary[(index[from] + s) % n]).collect()
    };
    let sides: Vec<Vec<u32>> = (0..4).map(|s| side(s, (s + 1) % 4)).collect();
    let split = split_dividing_edges(mesh, &sides)?;
    let mesh = split.as_ref().unwrap_or(mesh);
    let laplacian = try_cotan_laplacian(mesh)?;
    let solve = |zero: &[u32], one: &[u32]| -> Result<(Vec<f64>, f64), ConformalError> {
        let mut fixed = vec![None; mesh.vertex_count()];
        for &v in zero {
            fixed[v as usize] = Some(0.0);
        }
        for &v in one {
            fixed[v as usize] = Some(1.0);
        }
        let x = dirichlet_harmonic(&laplacian, &fixed, "quadrilateral map")?;
        let energy = quadratic_form(&laplacian, &x);
        Ok((x, energy))
    };
    let (f, ef) = solve(&side(0, 1), &side(2, 3))?;
    let (u, eu) = solve(&side(3, 0), &side(1, 2))?;
    let width = (ef / eu).sqrt();
    if !(width.is_finite() && width > 0.0) {
        return Err(ConformalError::InvalidArgument(format!(
            "degenerate quadrilateral: Dirichlet energies {ef:e} and {eu:e}"
        )));
    }
    let mut uv: Vec<[f64; 2]> = u.iter().zip(&f).map(|(&x, &y)| [x, y / width]).collect();
    let mut fold_repair = repair_folds(mesh, &mut uv)?;
    let height = 1.0 / width;
    let mut boundary = SideLayout::Conformal;
    if fold_repair.bad_faces_after > 0 || !sides_monotone(&sides, &uv) {
        // The nearest bijective maps: the conformal boundary put in order along each side, the
        // interior laid out again where it folds; or else the sides by arc length with the
        // interior harmonic, repaired (the repair ends with Tutte's embedding, an embedding
        // inside a convex boundary once no edge divides a side).
        let mut ordered = uv.clone();
        order_sides(&sides, height, &mut ordered);
        let repair = repair_folds(mesh, &mut ordered)?;
        if repair.bad_faces_after == 0 {
            (uv, fold_repair, boundary) = (ordered, repair, SideLayout::Ordered);
        } else {
            let mut fixed = vec![None; mesh.vertex_count()];
            let mut along = uv.clone();
            arc_length_sides(mesh, &sides, height, &mut along);
            for lp in &sides {
                for &v in lp {
                    fixed[v as usize] = Some(along[v as usize]);
                }
            }
            for k in 0..2 {
                let values: Vec<Option<f64>> =
                    fixed.iter().map(|p| p.map(|p: [f64; 2]| p[k])).collect();
                let x = dirichlet_harmonic(&laplacian, &values, "quadrilateral map")?;
                for (p, x) in along.iter_mut().zip(x) {
                    p[k] = x;
                }
            }
            let repair = repair_folds(mesh, &mut along)?;
            if repair.bad_faces_after < fold_repair.bad_faces_after {
                (uv, fold_repair, boundary) = (along, repair, SideLayout::ArcLength);
            }
        }
    }
    Ok(QuadrilateralMap {
        uv,
        split,
        fold_repair,
        boundary,
        module: 1.0 / width,
        module_from_first: 1.0 / ef,
        module_from_second: eu,
        corners,
        factorizations: 2,
    })
}

/// The running coordinate of side `s` (0 bottom, 1 right, 2 top, 3 left) and its range.
fn along(s: usize, p: [f64; 2]) -> f64 {
    if s % 2 == 0 {
        p[0]
    } else {
        p[1]
    }
}

/// Whether every side's vertices run strictly in the side's direction (bottom and right
/// increasing, top and left decreasing).
fn sides_monotone(sides: &[Vec<u32>], uv: &[[f64; 2]]) -> bool {
    sides.iter().enumerate().all(|(s, lp)| {
        lp.windows(2).all(|w| {
            let (a, b) = (along(s, uv[w[0] as usize]), along(s, uv[w[1] as usize]));
            if s < 2 {
                b > a
            } else {
                b < a
            }
        })
    })
}

/// Puts the interior vertices of each side in order: the side's values sorted into the loop's
/// direction, then any tie spread evenly between its neighbours (the corners stay).
fn order_sides(sides: &[Vec<u32>], height: f64, uv: &mut [[f64; 2]]) {
    for (s, lp) in sides.iter().enumerate() {
        let m = lp.len();
        let end = if s % 2 == 0 { 1.0 } else { height };
        let mut values: Vec<f64> = lp[1..m - 1]
            .iter()
            .map(|&v| along(s, uv[v as usize]).clamp(0.0, end))
            .collect();
        values.sort_by(f64::total_cmp);
        if s >= 2 {
            values.reverse();
        }
        let (first, last) = if s < 2 { (0.0, end) } else { (end, 0.0) };
        let mut all = vec![first];
        all.extend(values);
        all.push(last);
        // Spread runs that do not strictly advance.
        let mut i = 1;
        while i < m - 1 {
            let advances = |a: f64, b: f64| if s < 2 { b > a } else { b < a };
            let mut j = i;
            while j < m - 1 && !(advances(all[i - 1], all[j]) && advances(all[j], all[j + 1])) {
                j += 1;
            }
            if j > i {
                let (a, b) = (all[i - 1], all[j.min(m - 1)]);
                let k = j - i + 1;
                for (n, slot) in all[i..j].iter_mut().enumerate() {
                    *slot = a + (b - a) * (n + 1) as f64 / k as f64;
                }
                i = j;
            } else {
                i += 1;
            }
        }
        for (k, &v) in lp.iter().enumerate().skip(1).take(m - 2) {
            if s % 2 == 0 {
                uv[v as usize][0] = all[k];
            } else {
                uv[v as usize][1] = all[k];
            }
        }
    }
}

/// Places the vertices of each side by their 3D arc length along it.
fn arc_length_sides(mesh: &TriMesh, sides: &[Vec<u32>], height: f64, uv: &mut [[f64; 2]]) {
    let corners = [[0.0, 0.0], [1.0, 0.0], [1.0, height], [0.0, height]];
    for (s, lp) in sides.iter().enumerate() {
        let mut arc = vec![0.0];
        for w in lp.windows(2) {
            let d = koebe_mesh::geometry::sub(
                mesh.position(w[1] as usize),
                mesh.position(w[0] as usize),
            );
            arc.push(arc[arc.len() - 1] + koebe_mesh::geometry::norm(d));
        }
        let total = arc[arc.len() - 1].max(f64::MIN_POSITIVE);
        let (a, b) = (corners[s], corners[(s + 1) % 4]);
        for (&v, &t) in lp.iter().zip(&arc) {
            let t = t / total;
            uv[v as usize] = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        }
    }
}

/// Four boundary vertices of the disk `mesh` a quarter of the boundary length apart (each the
/// boundary vertex nearest by arc length to its quarter point, after the previous corner),
/// starting at the first vertex of the boundary loop, in the loop's order: corners for
/// [`quadrilateral_map`] or right angles for BFF.
///
/// Fails with [`ConformalError::Topology`] unless `input` is a disk, and with
/// [`ConformalError::InvalidArgument`] if its boundary has fewer than four vertices or is too
/// coarse for four distinct corners.
pub fn equal_arc_corners(input: &impl AsSurface) -> Result<[u32; 4], ConformalError> {
    let surface = gate(
        input,
        &TopologyRequirement::disk(),
        "four corners at equal arc length",
        "a connected orientable manifold of genus 0 with one boundary loop",
    )?;
    let boundary = &surface.topology().boundary_loops[0];
    let p = surface.mesh().positions();
    let n = boundary.len();
    if n < 4 {
        return Err(ConformalError::InvalidArgument(format!(
            "the boundary loop has {n} vertices; four corners need at least 4"
        )));
    }
    let mut arc = Vec::with_capacity(n);
    let mut total = 0.0;
    for k in 0..n {
        arc.push(total);
        let (a, b) = (p[boundary[k] as usize], p[boundary[(k + 1) % n] as usize]);
        total += koebe_mesh::geometry::norm(koebe_mesh::geometry::sub(a, b));
    }
    let mut index = [0usize; 4];
    for (q, slot) in index.iter_mut().enumerate() {
        let target = total * q as f64 / 4.0;
        // The nearest boundary vertex by arc length.
        let k = arc.partition_point(|&s| s < target).min(n - 1);
        let k = if k > 0 && target - arc[k - 1] < arc[k] - target {
            k - 1
        } else {
            k
        };
        *slot = k;
    }
    for q in 1..4 {
        if index[q] <= index[q - 1] {
            index[q] = index[q - 1] + 1;
        }
    }
    if index[3] >= n {
        return Err(ConformalError::InvalidArgument(
            "the boundary loop is too coarse for four distinct corners".to_string(),
        ));
    }
    Ok(index.map(|k| boundary[k]))
}
