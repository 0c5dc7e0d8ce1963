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
use crate::topology_check::gate;
use koebe_discrete::try_cotan_laplacian;
use koebe_linalg::quadratic_form;
use koebe_mesh::topology::TopologyRequirement;
use koebe_mesh::AsSurface;

/// A conformal map of a quadrilateral onto a rectangle.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadrilateralMap {
    /// Image of every vertex, #V by 2, in `[0, 1] x [0, module]`.
    pub uv: Vec<[f64; 2]>,
    /// Conformal module: height over width of the rectangle.
    pub module: f64,
    /// The module from the first function alone, `1 / E(f)`.
    pub module_from_first: f64,
    /// The module from the second function alone, `E(u)`; its ratio to `module_from_first`
    /// measures the discretization error (1 in the limit).
    pub module_from_second: f64,
    /// The corners `a, b, c, d`.
    pub corners: [u32; 4],
    /// Sparse Cholesky factorizations computed (one per harmonic function).
    pub factorizations: usize,
    /// What the fold repair did: faces the harmonic functions flipped (negative cotan weights
    /// on obtuse meshes) laid out again by convex combinations with the rest held
    /// ([`crate::fold_repair::repair_folds`]); all zero when nothing was flipped.
    pub fold_repair: FoldRepair,
}

/// Maps the disk `mesh` with boundary corners `corners = [a, b, c, d]` (in the order of the
/// boundary loop, surface on the left) conformally onto a rectangle; see the module docs.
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
    let fold_repair = repair_folds(mesh, &mut uv)?;
    Ok(QuadrilateralMap {
        uv,
        fold_repair,
        module: 1.0 / width,
        module_from_first: 1.0 / ef,
        module_from_second: eu,
        corners,
        factorizations: 2,
    })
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
