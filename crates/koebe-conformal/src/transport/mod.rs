//! Semi-discrete optimal transport on the unit disk and the area-preserving (or
//! curvature-sensitive) parameterization it gives (Gu, Luo, Sun, Yau, "Variational principles for
//! Minkowski type problems, discrete optimal transport, and discrete Monge-Ampere equations",
//! Asian J. Math. 2016; the pipeline of Gu's talk on computational conformal geometry).
//!
//! Given sites `p_i` in the unit disk `D` with masses `nu_i` summing to `|D| = pi`, the power
//! diagram with weights `h` cuts `D` into cells `W_i(h) = {x in D : |x - p_i|^2 - h_i <=
//! |x - p_j|^2 - h_j for all j}`. The weights for which every `|W_i(h)| = nu_i` minimize the convex
//! energy (Theorem 1.2 of the paper, up to sign)
//!
//! `E(h) = -int_D min_i (|x - p_i|^2 - h_i) dx - sum_i nu_i h_i`,
//!
//! whose gradient is `dE/dh_i = |W_i(h)| - nu_i` and whose Hessian is the weighted graph
//! Laplacian of the regular triangulation with weights `l_ij / (2 |p_i - p_j|)`, `l_ij` the
//! length of the dual (power) edge inside `D`. [`disk_transport`] runs Newton's method on `E`
//! with one weight held fixed (`E` is invariant under adding a constant to every weight), a damped
//! step halved until every cell is non-empty and the residual or the energy decreases, and stops
//! when `max_i ||W_i| - nu_i| <= tolerance`. The map of the uniform measure on `D` onto the
//! discrete measure sends `W_i` to `p_i`; its discrete inverse moves each site to the centroid of
//! its cell.
//!
//! [`area_preserving_map`] applies this to a disk-topology mesh (see [`area`] for the measure
//! and the choice of sites).
//!
//! The power diagram comes from the regular triangulation, computed exactly in [`regular`] (an
//! incremental flip algorithm on the lifted paraboloid with exact predicates; see there for why
//! not a 3D hull crate).

pub mod area;
mod cells;
mod regular;

pub use area::{
    area_preserving_map, AreaPreservingMap, AreaPreservingOptions, TransportSites,
    DEFAULT_LATTICE_SITES,
};

use crate::error::ConformalError;
use cells::{power_cells, Cell};
use koebe_linalg::{Cholesky, TripletBuilder};
use regular::{regular_triangulation, RegularError};
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// Settings of [`disk_transport`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TransportOptions {
    /// Stop when every cell area is within this of its target (absolute, the disk having area
    /// `pi`).
    pub tolerance: f64,
    /// Largest number of Newton steps.
    pub max_iterations: usize,
}

impl Default for TransportOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 60,
        }
    }
}

/// The result of [`disk_transport`]: the weights of the power diagram and its cells.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiskTransport {
    /// The power weights `h_i` (the first held at 0).
    pub weights: Vec<f64>,
    /// The target areas `nu_i`: the given masses scaled to sum to `pi`.
    pub targets: Vec<f64>,
    /// The cell areas `|W_i(h)|`.
    pub areas: Vec<f64>,
    /// The cell centroids, the value of the transport map at each site.
    pub centroids: Vec<[f64; 2]>,
    /// The energy `E(h)` of the module documentation.
    pub energy: f64,
    /// Newton steps taken.
    pub iterations: usize,
    /// Step halvings of the line search over all steps.
    pub halvings: usize,
    /// `max_i ||W_i| - nu_i|` at the end.
    pub residual: f64,
    /// Whether the residual met the tolerance.
    pub converged: bool,
}

/// The cells of one weight vector with their energy.
struct Evaluation {
    cells: Vec<Cell>,
    energy: f64,
    residual: f64,
    empty: usize,
}

/// Sites within this distance outside the unit circle are accepted (rounding of a map onto the
/// disk).
const OUTSIDE_SLACK: f64 = 1e-9;

/// Checks the sites and masses and returns the targets (masses scaled to sum to `pi`).
fn targets(sites: &[[f64; 2]], masses: &[f64]) -> Result<Vec<f64>, ConformalError> {
    if sites.len() != masses.len() {
        return Err(ConformalError::CountMismatch {
            what: "masses (one per site)",
            expected: sites.len(),
            found: masses.len(),
        });
    }
    if sites.len() < 2 {
        return Err(ConformalError::InvalidArgument(format!(
            "optimal transport needs at least 2 sites, got {}",
            sites.len()
        )));
    }
    for (i, p) in sites.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(ConformalError::NonFiniteVertex { vertex: i });
        }
        if p[0].hypot(p[1]) > 1.0 + OUTSIDE_SLACK {
            return Err(ConformalError::InvalidArgument(format!(
                "site {i} at ({}, {}) is outside the unit disk",
                p[0], p[1]
            )));
        }
    }
    if let Some(i) = masses.iter().position(|m| !(m.is_finite() && *m > 0.0)) {
        return Err(ConformalError::InvalidArgument(format!(
            "the mass of site {i} is {}; every mass must be positive and finite",
            masses[i]
        )));
    }
    let total: f64 = masses.iter().sum();
    Ok(masses.iter().map(|m| PI * m / total).collect())
}

/// The ghost vertices' distance from the origin for weights `h`: far enough that for every point
/// `x` of the disk, every site's power distance (at most `4 - h_i`) is below a ghost's (at least
/// `(R - 1)^2`), so the ghosts' cells miss the disk.
fn ghost_radius(weights: &[f64]) -> f64 {
    let lowest = weights.iter().copied().fold(0.0, f64::min);
    (1.0 + (8.0 - lowest).sqrt()).max(10.0)
}

fn ghosts(radius: f64) -> [[f64; 2]; 3] {
    std::array::from_fn(|k| {
        let a = std::f64::consts::FRAC_PI_2 + k as f64 * TAU / 3.0;
        [radius * a.cos(), radius * a.sin()]
    })
}

fn evaluate(
    sites: &[[f64; 2]],
    targets: &[f64],
    weights: &[f64],
) -> Result<Evaluation, ConformalError> {
    let radius = ghost_radius(weights);
    let rt = regular_triangulation(sites, weights, radius).map_err(|e| match e {
        RegularError::Duplicate { site, other } => ConformalError::InvalidArgument(format!(
            "sites {site} and {other} share the position ({}, {})",
            sites[site][0], sites[site][1]
        )),
        RegularError::NonFinite { site } => ConformalError::NonFiniteVertex { vertex: site },
        RegularError::Walk { site } => ConformalError::InvalidArgument(format!(
            "the regular triangulation could not locate site {site}"
        )),
        RegularError::Inconsistent { site } => ConformalError::InvalidArgument(format!(
            "the regular triangulation became inconsistent while inserting site {site}"
        )),
    })?;
    let cells = power_cells(sites, weights, &ghosts(radius), &rt);
    let mut energy = 0.0;
    let mut residual: f64 = 0.0;
    let mut empty = 0;
    for (i, c) in cells.iter().enumerate() {
        let p = sites[i];
        let power = c.second_moment - 2.0 * (p[0] * c.moment[0] + p[1] * c.moment[1])
            + (p[0] * p[0] + p[1] * p[1] - weights[i]) * c.area;
        energy -= power + targets[i] * weights[i];
        residual = residual.max((c.area - targets[i]).abs());
        if c.area <= 0.0 {
            empty += 1;
        }
    }
    Ok(Evaluation {
        cells,
        energy,
        residual,
        empty,
    })
}

/// The energy `E(h)` and its gradient `|W_i(h)| - nu_i` (module documentation) for sites in the
/// unit disk, masses (scaled to sum to `pi`) and weights `h`.
///
/// Fails with [`ConformalError::InvalidArgument`] for a site outside the disk, two sites at one
/// position, a mass that is not positive, or a weight count that differs from the site count.
pub fn transport_energy(
    sites: &[[f64; 2]],
    masses: &[f64],
    weights: &[f64],
) -> Result<(f64, Vec<f64>), ConformalError> {
    let targets = targets(sites, masses)?;
    if weights.len() != sites.len() {
        return Err(ConformalError::CountMismatch {
            what: "weights (one per site)",
            expected: sites.len(),
            found: weights.len(),
        });
    }
    let ev = evaluate(sites, &targets, weights)?;
    let gradient = ev
        .cells
        .iter()
        .zip(&targets)
        .map(|(c, t)| c.area - t)
        .collect();
    Ok((ev.energy, gradient))
}

/// The Newton direction: solves `H dh = -g` with `dh_0 = 0`, `H` the Hessian of `E`.
fn newton_direction(
    sites: &[[f64; 2]],
    targets: &[f64],
    cells: &[Cell],
) -> Result<Vec<f64>, ConformalError> {
    let n = sites.len();
    let mut builder = TripletBuilder::with_capacity(n - 1, n - 1, 7 * n);
    for (i, c) in cells.iter().enumerate() {
        for &(j, len) in &c.dual {
            let j = j as usize;
            if j <= i {
                continue;
            }
            let d = (sites[i][0] - sites[j][0]).hypot(sites[i][1] - sites[j][1]);
            let w = len / (2.0 * d);
            for (r, s, v) in [(i, i, w), (j, j, w), (i, j, -w), (j, i, -w)] {
                if r > 0 && s > 0 {
                    builder.push(r - 1, s - 1, v);
                }
            }
        }
    }
    let hessian = builder.build()?;
    let factor = Cholesky::new(&hessian)
        .map_err(|source| ConformalError::SingularTransportHessian { source })?;
    let rhs: Vec<f64> = (1..n).map(|i| targets[i] - cells[i].area).collect();
    let mut step = vec![0.0];
    step.extend(factor.solve(&rhs));
    Ok(step)
}

/// The weights whose power diagram cuts the unit disk into cells of areas proportional to
/// `masses` (Gu, Luo, Sun, Yau 2016; Newton's method on the convex energy of the module
/// documentation), with the cells' areas and centroids.
///
/// Fails with [`ConformalError::InvalidArgument`] for a site outside the closed unit disk, two
/// sites at one position, a mass that is not positive and finite, or fewer than two sites, and
/// with [`ConformalError::SingularTransportHessian`] when the cells' adjacency falls apart. A run
/// that does not meet the tolerance within `max_iterations` steps (or whose line search stalls)
/// returns with `converged == false`.
pub fn disk_transport(
    sites: &[[f64; 2]],
    masses: &[f64],
    options: &TransportOptions,
) -> Result<DiskTransport, ConformalError> {
    let targets = targets(sites, masses)?;
    let n = sites.len();
    let mut weights = vec![0.0; n];
    let mut ev = evaluate(sites, &targets, &weights)?;
    if ev.empty > 0 {
        return Err(ConformalError::InvalidArgument(format!(
            "{} sites have an empty Voronoi cell in the disk",
            ev.empty
        )));
    }
    let (mut iterations, mut halvings) = (0, 0);
    while ev.residual > options.tolerance && iterations < options.max_iterations {
        let step = newton_direction(sites, &targets, &ev.cells)?;
        let slope: f64 = step
            .iter()
            .zip(ev.cells.iter().zip(&targets))
            .map(|(s, (c, t))| s * (c.area - t))
            .sum();
        let mut t = 1.0;
        let accepted = loop {
            let trial: Vec<f64> = weights.iter().zip(&step).map(|(h, s)| h + t * s).collect();
            let next = evaluate(sites, &targets, &trial)?;
            let decreases =
                next.residual < ev.residual || next.energy <= ev.energy + 1e-4 * t * slope;
            if next.empty == 0 && decreases {
                weights = trial;
                break Some(next);
            }
            t *= 0.5;
            halvings += 1;
            if t < 1e-10 {
                break None;
            }
        };
        iterations += 1;
        match accepted {
            Some(next) => ev = next,
            None => break,
        }
    }
    let centroids = ev
        .cells
        .iter()
        .map(|c| [c.moment[0] / c.area, c.moment[1] / c.area])
        .collect();
    Ok(DiskTransport {
        areas: ev.cells.iter().map(|c| c.area).collect(),
        centroids,
        energy: ev.energy,
        iterations,
        halvings,
        residual: ev.residual,
        converged: ev.residual <= options.tolerance,
        weights,
        targets,
    })
}
