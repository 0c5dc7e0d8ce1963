//! Conformal map of a closed genus-1 surface onto a flat torus `C / (Z + tau Z)` (Gu and Yau
//! 2003; DESIGN section 4).
//!
//! 1. Tree-cotree homology basis `(a, b)` and the closed 1-forms dual to it.
//! 2. Their harmonic projections `omega_1, omega_2` (one Cholesky of the pinned cotan Laplacian,
//!    two solves) and the conjugate `*omega_1` from the 2 x 2 wedge-product system.
//! 3. The holomorphic form `phi = omega_1 + i *omega_1`, divided by its period along the first
//!    cycle; `tau` is then its period along the second, oriented so that `Im tau > 0`.
//! 4. `tau` reduced by SL(2, Z) to the standard fundamental region `|Re tau| <= 1/2`,
//!    `|tau| >= 1`, changing the cycles (and renormalizing the form) along with it.
//! 5. The map: the normalized form integrated over the torus cut open to a disk. Its image is a
//!    fundamental domain of the lattice `Z + tau Z`; the two sides of every cut edge differ by a
//!    deck transformation `z -> z + m + n tau`.

use crate::annulus::from_form_error;
use crate::error::ConformalError;
use koebe_discrete::forms::integrate_on_cut;
use koebe_discrete::forms::{holomorphic_basis, HarmonicProjector};
use koebe_discrete::homology::{cut_along, cut_graph, homology_basis_of, CutMesh, EdgeLoop};
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::{require, Topology, TopologyRequirement};
use koebe_mesh::TriMesh;

/// A conformal map of a genus-1 surface onto a flat torus.
#[derive(Clone, Debug, PartialEq)]
pub struct TorusMap {
    /// The surface cut open to a topological disk along its cut graph.
    pub cut: CutMesh,
    /// Image of every vertex of `cut.mesh`, #V(cut) by 2: a fundamental domain of the lattice.
    pub uv: Vec<[f64; 2]>,
    /// The conformal modulus `tau` (real, imaginary), reduced to the standard fundamental
    /// region: `|Re tau| <= 1/2`, `|tau| >= 1`, `Im tau > 0`.
    pub tau: [f64; 2],
    /// `tau` before the SL(2, Z) reduction: the period along the second tree-cotree generator
    /// over the period along the first (second generator reversed if needed for `Im > 0`).
    pub tau_unreduced: [f64; 2],
    /// The two cycles of the reduced basis as integer combinations of the tree-cotree
    /// generators: cycle `k` is `cycles[k][0] * generators[0] + cycles[k][1] * generators[1]`;
    /// the normalized form has period 1 along cycle 0 and `tau` along cycle 1.
    pub cycles: [[i64; 2]; 2],
    /// The tree-cotree homology generators.
    pub generators: Vec<EdgeLoop>,
    /// The largest relative closedness / co-closedness residual of the harmonic forms.
    pub harmonic_residual: f64,
    /// Sparse Cholesky factorizations computed (one).
    pub factorizations: usize,
}

impl TorusMap {
    /// The generators of the deck group as translations: `z -> z + 1` and `z -> z + tau`.
    pub fn deck_transformations(&self) -> [[f64; 2]; 2] {
        [[1.0, 0.0], self.tau]
    }
}

/// Maps the closed genus-1 `mesh` conformally onto a flat torus; see the module documentation.
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a connected orientable closed
/// manifold of genus 1, with [`ConformalError::Discrete`] naming a degenerate face, with
/// [`ConformalError::Linalg`] if the Laplacian cannot be factored, and with
/// [`ConformalError::InvalidArgument`] if the periods are degenerate (`Im tau = 0`).
pub fn torus_map(mesh: &TriMesh) -> Result<TorusMap, ConformalError> {
    let topology = Topology::new(mesh)?;
    if require(&topology, &TopologyRequirement::torus(), "torus map").is_err() {
        return Err(ConformalError::Topology {
            map: "torus map",
            needs: "a connected orientable closed manifold of genus 1",
            found: topology.describe(),
        });
    }
    let he = HalfedgeMesh::new(mesh)?;
    let basis = homology_basis_of(mesh, &he)?;
    let projector = HarmonicProjector::new(mesh, &he).map_err(from_form_error)?;
    let holo = holomorphic_basis(&he, &basis, &projector).map_err(from_form_error)?;
    let (re, im) = match (holo.real.first(), holo.imaginary.first()) {
        (Some(r), Some(i)) if basis.generators.len() == 2 => (r, i),
        _ => {
            return Err(ConformalError::InvalidArgument(format!(
                "a torus needs 2 homology generators, found {}",
                basis.generators.len()
            )))
        }
    };
    let period = |k: usize| -> [f64; 2] {
        let lp = &basis.generators[k];
        [
            lp.integrate(re).unwrap_or(f64::NAN),
            lp.integrate(im).unwrap_or(f64::NAN),
        ]
    };
    let mut alpha = period(0);
    let mut beta = period(1);
    let mut cycles = [[1i64, 0], [0, 1]];
    let mut tau = cdiv(beta, alpha);
    if !(tau[1].is_finite() && tau[1].abs() > 1e-12 * (1.0 + tau[0].abs())) {
        return Err(ConformalError::InvalidArgument(format!(
            "degenerate periods of the holomorphic form: {alpha:?} and {beta:?}"
        )));
    }
    if tau[1] < 0.0 {
        beta = [-beta[0], -beta[1]];
        cycles[1] = [0, -1];
        tau = cdiv(beta, alpha);
    }
    let tau_unreduced = tau;
    // SL(2, Z): translate into |Re tau| <= 1/2, invert through the unit circle, repeat.
    for _ in 0..200 {
        let n = tau[0].round();
        if n != 0.0 {
            beta = [beta[0] - n * alpha[0], beta[1] - n * alpha[1]];
            let ni = n as i64;
            cycles[1] = [
                cycles[1][0] - ni * cycles[0][0],
                cycles[1][1] - ni * cycles[0][1],
            ];
            tau = cdiv(beta, alpha);
        }
        if tau[0] * tau[0] + tau[1] * tau[1] < 1.0 - 1e-12 {
            // (a, b) -> (b, -a): tau -> -1 / tau.
            let old_alpha = alpha;
            alpha = beta;
            beta = [-old_alpha[0], -old_alpha[1]];
            cycles = [cycles[1], [-cycles[0][0], -cycles[0][1]]];
            tau = cdiv(beta, alpha);
        } else {
            break;
        }
    }
    // The normalized form phi / alpha, edge by edge.
    let (nre, nim): (Vec<f64>, Vec<f64>) = re
        .iter()
        .zip(im)
        .map(|(&x, &y)| {
            let z = cdiv([x, y], alpha);
            (z[0], z[1])
        })
        .unzip();
    let cut_edges = cut_graph(&he, &basis)?;
    let cut = cut_along(mesh, &he, &cut_edges)?;
    let u = integrate_on_cut(&cut, &he, &nre).map_err(from_form_error)?;
    let v = integrate_on_cut(&cut, &he, &nim).map_err(from_form_error)?;
    let uv: Vec<[f64; 2]> = u.into_iter().zip(v).map(|(a, b)| [a, b]).collect();
    if let Some(k) = uv
        .iter()
        .position(|p| !p[0].is_finite() || !p[1].is_finite())
    {
        return Err(ConformalError::NonFiniteResult {
            method: "torus map",
            vertex: k,
        });
    }
    Ok(TorusMap {
        cut,
        uv,
        tau,
        tau_unreduced,
        cycles,
        generators: basis.generators,
        harmonic_residual: holo.residual,
        factorizations: 1,
    })
}

/// `a / b` for complex numbers as `[re, im]`.
fn cdiv(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = b[0] * b[0] + b[1] * b[1];
    [
        (a[0] * b[0] + a[1] * b[1]) / d,
        (a[1] * b[0] - a[0] * b[1]) / d,
    ]
}
