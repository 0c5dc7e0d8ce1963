//! Conformal map of a topological annulus onto a planar annulus `{r < |z| < 1}` (Gu and Yau 2003;
//! Zeng, Yin, Zhang, Luo, Gu 2009; DESIGN section 4).
//!
//! 1. `f` harmonic with `f = 0` on the inner loop and `f = 1` on the outer loop (one Cholesky of
//!    the interior block of the cotan Laplacian).
//! 2. The conjugate: the closed 1-form dual to the annulus's homology generator, projected to
//!    its harmonic (co-closed, boundary-tangential) representative `omega` (one Cholesky of the
//!    Laplacian with a pinned vertex), scaled so that `*df = lambda omega`, where pairing with
//!    `df` by the wedge product gives `lambda = int |df|^2 / int df ^ omega`. The period of the
//!    conjugate `g` around the annulus is `P = lambda` (`omega` has period 1).
//! 3. `phi = exp(2 pi (f - 1 + i g) / |P|)`: the outer loop goes to the unit circle, the inner
//!    loop to the circle of radius `r = exp(-2 pi / |P|)`; the conformal modulus is
//!    `(1 / 2 pi) log(1 / r) = 1 / |P|`. `g` is integrated on the annulus cut open to a disk
//!    along the shortest seam joining the loops, but `phi` is single valued (the jump of `g`
//!    across the seam is the period), so the image is given per vertex of the original mesh.
//!
//! A mesh with a zero-area face (two vertices at one point, as scans have) is mapped in its
//! intrinsically mollified metric (Sharp and Crane 2020), in which every cotan weight is finite;
//! [`AnnulusMap::mollification`] says by how much.

use crate::error::ConformalError;
use crate::topology_check::gate;
use koebe_discrete::forms::{
    closed_forms_dual, exterior_derivative, inner_product, integrate_on_cut, wedge_integral,
    HarmonicProjector,
};
use koebe_discrete::homology::{cut_along, homology_basis_of, shortest_seam, CutMesh};
use koebe_discrete::mollify::mollify_if_degenerate;
use koebe_discrete::{try_cotan_laplacian, try_cotan_laplacian_from_lengths};
use koebe_linalg::{FixedValueQuadratic, SparseMatrix};
use koebe_mesh::topology::TopologyRequirement;
use koebe_mesh::AsSurface;
use std::f64::consts::PI;

/// Options of [`annulus_map`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AnnulusOptions {
    /// Which boundary loop (index into `Topology::boundary_loops`) goes to the unit circle;
    /// `None` picks the longer loop (3D length).
    pub outer_loop: Option<usize>,
}

/// A conformal map of an annulus onto `{inner_radius < |z| < 1}`.
#[derive(Clone, Debug, PartialEq)]
pub struct AnnulusMap {
    /// Image of every vertex of the input mesh, #V by 2 (the planar annulus).
    pub uv: Vec<[f64; 2]>,
    /// The mesh cut open along the shortest edge path joining the two loops (a topological
    /// disk).
    pub cut: CutMesh,
    /// Log-polar coordinates per vertex of `cut.mesh`: `log|z|` in `[log r, 0]` and the angle,
    /// continuous across every face (the angle jumps by `2 pi` across the seam). This is the
    /// conformal map of the tube cut open along the seam onto a rectangle of width `log(1 / r)`
    /// and height `2 pi`.
    pub log_polar: Vec<[f64; 2]>,
    /// Radius `r` of the inner circle.
    pub inner_radius: f64,
    /// Conformal modulus `(1 / 2 pi) log(1 / r)`.
    pub modulus: f64,
    /// The loop mapped to the inner circle (vertex sequence, surface on its left).
    pub inner_loop: Vec<u32>,
    /// The loop mapped to the unit circle.
    pub outer_loop: Vec<u32>,
    /// Dirichlet energy `int |grad f|^2` of the harmonic function with values 0 and 1.
    pub dirichlet_energy: f64,
    /// Period `|P|` of the conjugate function around the annulus.
    pub conjugate_period: f64,
    /// Relative residuals (closedness, co-closedness) of the harmonic 1-form, the larger one.
    pub harmonic_residual: f64,
    /// Sparse Cholesky factorizations computed (the Dirichlet block and the pinned Laplacian).
    pub factorizations: usize,
    /// The amount added to every edge length by intrinsic mollification (Sharp and Crane 2020,
    /// see [`koebe_discrete::mollify`]) because the mesh has a zero-area face; 0 when it has none
    /// and the mesh's own lengths were used.
    pub mollification: f64,
    /// Faces whose triangle inequality margin was below the mollification margin (the zero-area
    /// faces and any nearly as thin); 0 without mollification.
    pub mollified_faces: usize,
}

/// Maps the annulus `mesh` (genus 0, two boundary loops) conformally onto a planar annulus; see
/// the module documentation for the steps.
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a connected orientable manifold of
/// genus 0 with two boundary loops, with [`ConformalError::InvalidArgument`] for an
/// `outer_loop` other than 0 or 1, and with [`ConformalError::Linalg`] if a Laplacian block cannot be factored.
pub fn annulus_map(
    input: &impl AsSurface,
    options: &AnnulusOptions,
) -> Result<AnnulusMap, ConformalError> {
    let surface = gate(
        input,
        &TopologyRequirement::annulus(),
        "annulus map",
        "a connected orientable manifold of genus 0 with 2 boundary loops",
    )?;
    let (mesh, topology) = (surface.mesh(), surface.topology());
    let loops = &topology.boundary_loops;
    let outer = match options.outer_loop {
        Some(k) if k < 2 => k,
        Some(k) => {
            return Err(ConformalError::InvalidArgument(format!(
                "outer loop {k} does not exist: an annulus has loops 0 and 1"
            )))
        }
        None => {
            let lengths = topology.boundary_loop_lengths(mesh.positions())?;
            usize::from(lengths[1] > lengths[0])
        }
    };
    let inner = 1 - outer;
    crate::progress::report("annulus map", 0.0);
    // A zero-area face has no cotan weights: the map is then in the mollified metric, as the
    // disk maps are.
    let metric = mollify_if_degenerate(mesh);
    let lengths = metric.as_ref().map(|m| m.lengths.as_slice());
    let laplacian = match lengths {
        Some(l) => try_cotan_laplacian_from_lengths(mesh.vertex_count(), mesh.triangles(), l)?,
        None => try_cotan_laplacian(mesh)?,
    };
    let mut fixed = vec![None; mesh.vertex_count()];
    for &v in &loops[inner] {
        fixed[v as usize] = Some(0.0);
    }
    for &v in &loops[outer] {
        fixed[v as usize] = Some(1.0);
    }
    let f = dirichlet_harmonic(&laplacian, &fixed, "annulus map")?;
    crate::progress::report("annulus map", 0.25);

    let he = surface.halfedges();
    let basis = homology_basis_of(mesh, he)?;
    let closed = closed_forms_dual(he, &basis)?;
    let Some(generator) = closed.first() else {
        return Err(ConformalError::InvalidArgument(
            "the annulus has no homology generator".into(),
        ));
    };
    let projector = HarmonicProjector::with_metric(mesh, he, lengths)?;
    let omega = projector.project(generator)?;
    let df = exterior_derivative(he, &f);
    let energy = inner_product(projector.weights(), &df, &df);
    let pairing = wedge_integral(he, &df, &omega.form);
    let lambda = energy / pairing;
    if !lambda.is_finite() || lambda == 0.0 {
        return Err(ConformalError::InvalidArgument(format!(
            "the conjugate period is degenerate (energy {energy:e}, wedge pairing {pairing:e})"
        )));
    }
    let period = lambda.abs();
    let conjugate: Vec<f64> = omega.form.iter().map(|w| lambda * w).collect();
    crate::progress::report("annulus map", 0.5);

    let cut_edges = shortest_seam(mesh, he, &loops[inner], &loops[outer])?;
    let cut = cut_along(mesh, he, &cut_edges)?;
    let g = integrate_on_cut(&cut, he, &conjugate)?;
    crate::progress::report("annulus map", 0.75);
    let scale = 2.0 * PI / period;
    let log_polar: Vec<[f64; 2]> = cut
        .original_vertex
        .iter()
        .zip(&g)
        .map(|(&v, &gv)| [scale * (f[v as usize] - 1.0), scale * gv])
        .collect();
    let mut uv = vec![[0.0; 2]; mesh.vertex_count()];
    for (&v, &[rho, theta]) in cut.original_vertex.iter().zip(&log_polar) {
        let m = rho.exp();
        uv[v as usize] = [m * theta.cos(), m * theta.sin()];
    }
    if let Some(v) = uv
        .iter()
        .position(|p| !p[0].is_finite() || !p[1].is_finite())
    {
        return Err(ConformalError::NonFiniteResult {
            method: "annulus map",
            vertex: v,
        });
    }
    crate::progress::report("annulus map", 1.0);
    Ok(AnnulusMap {
        uv,
        cut,
        log_polar,
        inner_radius: (-scale).exp(),
        modulus: 1.0 / period,
        inner_loop: loops[inner].clone(),
        outer_loop: loops[outer].clone(),
        dirichlet_energy: energy,
        conjugate_period: period,
        harmonic_residual: omega.closedness_residual.max(omega.coclosedness_residual),
        factorizations: 2,
        mollification: metric.as_ref().map_or(0.0, |m| m.delta),
        mollified_faces: metric.as_ref().map_or(0, |m| m.thin_faces),
    })
}

/// Solves `L x = 0` at the vertices with `fixed[v] == None` (and at least one face), with
/// `x = fixed[v]` elsewhere: the fixed-value quadratic solve of the Dirichlet energy
/// ([`FixedValueQuadratic`], one Cholesky of the free block of `laplacian`, #V by #V).
/// Vertices no face uses get 0. `what` names the map in errors.
pub(crate) fn dirichlet_harmonic(
    laplacian: &SparseMatrix,
    fixed: &[Option<f64>],
    what: &'static str,
) -> Result<Vec<f64>, ConformalError> {
    let n = fixed.len();
    let diag_nonzero: Vec<bool> = {
        let mut d = vec![false; n];
        for (r, c, x) in koebe_linalg::triplets(laplacian) {
            if r == c && x != 0.0 {
                d[r] = true;
            }
        }
        d
    };
    // Vertices without a face are held at 0 with the fixed ones: the rest is the free block.
    let (known, values): (Vec<usize>, Vec<f64>) = (0..n)
        .filter_map(|v| match fixed[v] {
            Some(x) => Some((v, x)),
            None => (!diag_nonzero[v]).then_some((v, 0.0)),
        })
        .unzip();
    let x = if known.len() == n {
        values
    } else {
        FixedValueQuadratic::new(laplacian, &known)?.solve(&vec![0.0; n], &values)?
    };
    if let Some(v) = x.iter().position(|x| !x.is_finite()) {
        return Err(ConformalError::NonFiniteResult {
            method: what,
            vertex: v,
        });
    }
    Ok(x)
}
