//! Conformal and harmonic maps of a topological disk (genus 0, one boundary loop) into the plane
//! (DESIGN section 4, "Disk").
//!
//! | method | boundary | what it computes |
//! |---|---|---|
//! | [`DiskMethod::Tutte`] | [`DiskBoundary::Disk`] (only) | uniform-weight harmonic map, boundary on the unit circle by arc length; bijective (Floater) |
//! | [`DiskMethod::Harmonic`] | [`DiskBoundary::Disk`] (only) | cotan-weight harmonic map, boundary on the unit circle by arc length |
//! | [`DiskMethod::Lscm`] | [`DiskBoundary::Free`] (only) | least squares conformal map with two pinned vertices |
//! | [`DiskMethod::Scp`] | [`DiskBoundary::Free`] (only) | spectral conformal parameterization |
//! | [`DiskMethod::Bff`] | all four | boundary first flattening: free (minimal area distortion), disk, polygon, prescribed exterior angles |
//!
//! A boundary that does not fit the method is refused with [`ConformalError::InvalidArgument`]
//! (a prescribed boundary shape cannot be honored by LSCM or SCP, and Tutte/harmonic maps need a
//! fixed convex boundary). Every method returns a counter-clockwise map (positive total signed
//! area) as a [`DiskMap`].

pub mod bff;
mod domain;
pub mod harmonic;
pub mod lscm;
pub mod scp;

pub use bff::{bff_map, Bff, BffExtension, BffOptions, BffTarget};
pub use harmonic::{harmonic_disk_map, harmonic_map, tutte_map, HarmonicWeights};
pub use lscm::{far_boundary_pair, lscm_map, lscm_map_with, LscmSystem, Pin};
pub use scp::{scp_map, ScpOptions};

pub(crate) use domain::{DiskDomain, Slot};

use crate::error::ConformalError;
use crate::fold_repair::{repair_folds, FoldRepair};
use koebe_linalg::{
    minimum_degree_ordering, mul_vec, mul_vec_complex, submatrix, Cholesky, CholeskyOrdering,
    Complex64, SparseMatrix,
};
use koebe_mesh::{AsSurface, Surface};
use serde::Serialize;
use std::sync::OnceLock;

/// The disk map methods, as named on the command line (`koebe disk --method ...`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DiskMethod {
    /// Harmonic map with uniform (graph Laplacian) weights, boundary on the unit circle.
    Tutte,
    /// Harmonic map with cotan weights, boundary on the unit circle.
    Harmonic,
    /// Least squares conformal map (Levy et al. 2002) with two pinned vertices.
    Lscm,
    /// Spectral conformal parameterization (Mullen et al. 2008).
    Scp,
    /// Boundary first flattening (Sawhney and Crane 2017).
    Bff,
}

impl DiskMethod {
    /// Every method, in the order of the enum.
    pub const ALL: [DiskMethod; 5] = [
        DiskMethod::Tutte,
        DiskMethod::Harmonic,
        DiskMethod::Lscm,
        DiskMethod::Scp,
        DiskMethod::Bff,
    ];
}

/// What the boundary of a disk map should be (see the module table for which methods accept
/// which).
#[derive(Clone, Debug, PartialEq)]
pub enum DiskBoundary {
    /// The method chooses the boundary (LSCM, SCP; BFF with zero boundary scale factors, the map
    /// of minimal area distortion).
    Free,
    /// The unit circle.
    Disk,
    /// A closed counter-clockwise polygon, `points[k]` being the image of boundary vertex
    /// `corners[k]`; corners must be distinct boundary vertices listed in the order of the
    /// boundary loop (surface on the left), at least three.
    Polygon {
        /// Polygon vertices, counter-clockwise.
        points: Vec<[f64; 2]>,
        /// The boundary vertex mapped to each polygon vertex.
        corners: Vec<usize>,
    },
    /// Prescribed exterior (turning) angles in radians at boundary vertices, `(vertex, angle)`;
    /// unlisted boundary vertices get 0 (a straight boundary there). The angles must sum to `2 pi`
    /// (four `pi / 2` corners give a rectangle).
    Angles(Vec<(usize, f64)>),
}

/// Options of [`disk_map`]; `Default` is BFF with a free boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskOptions {
    /// The method.
    pub method: DiskMethod,
    /// The boundary; `None` takes the method's natural one (disk for Tutte and harmonic, free
    /// otherwise).
    pub boundary: Option<DiskBoundary>,
    /// LSCM only: the two pinned vertices and their images; `None` pins the (approximately)
    /// farthest pair of boundary vertices, see [`far_boundary_pair`].
    pub pins: Option<[Pin; 2]>,
    /// SCP only: eigensolver settings.
    pub scp: ScpOptions,
    /// BFF only: extension and iteration settings.
    pub bff: BffOptions,
    /// Lay out again the faces the method flips (and rings around them) by a convex combination
    /// map with the rest fixed ([`crate::fold_repair`]); default true.
    pub repair_folds: bool,
}

impl Default for DiskOptions {
    fn default() -> Self {
        Self {
            method: DiskMethod::Bff,
            boundary: None,
            pins: None,
            scp: ScpOptions::default(),
            bff: BffOptions::default(),
            repair_folds: true,
        }
    }
}

impl DiskOptions {
    /// Default options for `method`.
    pub fn new(method: DiskMethod) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }

    /// These options with the given boundary.
    pub fn with_boundary(mut self, boundary: DiskBoundary) -> Self {
        self.boundary = Some(boundary);
        self
    }

    /// These options with fold repair on or off.
    pub fn with_fold_repair(mut self, repair: bool) -> Self {
        self.repair_folds = repair;
        self
    }
}

/// How the solves of a map went.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolveInfo {
    /// Sparse Cholesky factorizations computed (each reused for all solves that need it).
    pub factorizations: usize,
    /// Iterations of the iterative part (inverse iteration for SCP, curvature iteration for BFF
    /// to the disk); 0 for direct methods.
    pub iterations: usize,
    /// Whether the iterative part met its tolerance (true for direct methods).
    pub converged: bool,
    /// Final residual of the iterative part (relative eigen-residual for SCP, largest change of
    /// the boundary scale factors for BFF to the disk); 0 for direct methods.
    pub residual: f64,
}

impl SolveInfo {
    pub(crate) fn direct(factorizations: usize) -> Self {
        Self {
            factorizations,
            iterations: 0,
            converged: true,
            residual: 0.0,
        }
    }
}

/// A planar map of a disk-like mesh: plain data.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiskMap {
    /// Image of every vertex, #V by 2, counter-clockwise.
    pub uv: Vec<[f64; 2]>,
    /// The method that made it.
    pub method: DiskMethod,
    /// The boundary loop as vertex indices, oriented with the surface on its left.
    pub boundary_loop: Vec<u32>,
    /// How the solves went.
    pub solve: SolveInfo,
    /// The amount added to every edge length by intrinsic mollification (Sharp and Crane 2020,
    /// see [`koebe_discrete::mollify`]) because the mesh has zero-area faces; 0 when it has none
    /// and the mesh's own lengths were used.
    pub mollification: f64,
    /// Faces whose triangle inequality margin was below the mollification margin (the zero-area
    /// faces and any nearly as thin); 0 without mollification.
    pub mollified_faces: usize,
    /// What the fold repair did ([`DiskOptions::repair_folds`]; all zero when the method flipped
    /// no face or the repair was off).
    pub fold_repair: FoldRepair,
    /// The method asked for, when its map onto the unit disk kept folds after the repair (its
    /// boundary is not a simple curve in double precision, as for conformal factors spanning
    /// many orders of magnitude) and this map is the nearest bijective one instead: the
    /// harmonic map with the boundary on the circle by arc length, or Tutte's embedding if that
    /// folds too (see [`DiskMap::method`]). `None` when the map is the asked method's.
    pub fallback_from: Option<DiskMethod>,
}

/// Computes the disk map that `options` asks for (see the module table for the method/boundary
/// combinations).
///
/// Fails with [`ConformalError::Topology`] unless the mesh is a connected orientable manifold of
/// genus 0 with one boundary loop, with [`ConformalError::NonFiniteVertex`] or
/// [`ConformalError::DegenerateFace`] naming a bad vertex or face, with
/// [`ConformalError::InvalidArgument`] for a boundary the method does not support, and with the
/// method's own errors. Faces the method flips are repaired when
/// [`DiskOptions::repair_folds`] is set (the default), see [`DiskMap::fold_repair`].
pub fn disk_map(input: &impl AsSurface, options: &DiskOptions) -> Result<DiskMap, ConformalError> {
    let surface = input.as_surface()?;
    crate::progress::report("disk map", 0.0);
    let mut map = method_map(surface.as_ref(), options)?;
    crate::progress::report("disk map", 1.0);
    if !options.repair_folds {
        return Ok(map);
    }
    map.fold_repair = repair_folds(surface.mesh(), &mut map.uv)?;
    let onto_disk = matches!(options.boundary, Some(DiskBoundary::Disk))
        || matches!(options.method, DiskMethod::Tutte | DiskMethod::Harmonic);
    if map.fold_repair.bad_faces_after == 0 || !onto_disk {
        return Ok(map);
    }
    // The nearest bijective maps onto the disk: the boundary on the circle by arc length (a
    // convex polygon) and the interior harmonic, repaired, or else Tutte's embedding.
    for method in [DiskMethod::Harmonic, DiskMethod::Tutte] {
        if method == options.method {
            continue;
        }
        let mut other = harmonic_disk_map(
            surface.as_ref(),
            if method == DiskMethod::Tutte {
                HarmonicWeights::Uniform
            } else {
                HarmonicWeights::Cotan
            },
        )?;
        other.fold_repair = repair_folds(surface.mesh(), &mut other.uv)?;
        if other.fold_repair.bad_faces_after == 0 {
            other.fallback_from = Some(options.method);
            return Ok(other);
        }
    }
    Ok(map)
}

/// The map of `options.method`, without fold repair.
fn method_map(surface: &Surface<'_>, options: &DiskOptions) -> Result<DiskMap, ConformalError> {
    let boundary = options.boundary.clone().unwrap_or(match options.method {
        DiskMethod::Tutte | DiskMethod::Harmonic => DiskBoundary::Disk,
        _ => DiskBoundary::Free,
    });
    let unsupported = |what: &str| {
        Err(ConformalError::InvalidArgument(format!(
            "{:?} does not support a {what} boundary",
            options.method
        )))
    };
    match (options.method, boundary) {
        (DiskMethod::Tutte, DiskBoundary::Disk) => tutte_map(surface),
        (DiskMethod::Harmonic, DiskBoundary::Disk) => harmonic_map(surface),
        (DiskMethod::Lscm, DiskBoundary::Free) => lscm_map(surface, options.pins),
        (DiskMethod::Scp, DiskBoundary::Free) => scp_map(surface, &options.scp),
        (DiskMethod::Bff, b) => {
            let target = match b {
                DiskBoundary::Free => BffTarget::MinimalAreaDistortion,
                DiskBoundary::Disk => BffTarget::Disk,
                DiskBoundary::Polygon { points, corners } => BffTarget::Polygon { points, corners },
                DiskBoundary::Angles(a) => BffTarget::ExteriorAngles(a),
            };
            bff_map(surface, &target, &options.bff)
        }
        (_, DiskBoundary::Free) => unsupported("free"),
        (_, DiskBoundary::Disk) => unsupported("disk"),
        (_, DiskBoundary::Polygon { .. }) => unsupported("polygon"),
        (_, DiskBoundary::Angles(_)) => unsupported("prescribed-angle"),
    }
}

/// The Dirichlet problem on the interior of a disk: `L_II x_I = f_I - L_IB g_B` for boundary
/// values `g_B`, with one Cholesky factorization kept for every solve.
///
/// It also solves the Neumann problem `L u = f` with one boundary vertex held at 0
/// ([`InteriorDirichlet::neumann_solve`]), from the factorization of `L` without that vertex
/// ([`NeumannFactor`]): built up front by [`InteriorDirichlet::with_neumann`], otherwise on the
/// first Neumann solve. When the boundary is short (see [`InteriorDirichlet::with_neumann`]) the
/// Neumann factorization eliminates the interior first and the boundary last, and its leading
/// block is the factor of `L_II` (Dirichlet solves, [`Cholesky::solve_leading_in_place`]): both
/// kinds of problem then share one symbolic and one numeric factorization.
pub(crate) struct InteriorDirichlet {
    factor: DirichletFactor,
    interior_boundary: SparseMatrix,
    /// The Neumann factorization when it is not the shared one.
    neumann: OnceLock<NeumannFactor>,
}

enum DirichletFactor {
    /// No interior vertex.
    Empty,
    /// The factor of `L_II` (unknowns in interior order).
    Interior(Cholesky),
    /// The leading block of `neumann`, which eliminates the interior vertices first.
    Shared {
        neumann: NeumannFactor,
        /// Per interior vertex (interior order): its unknown in `neumann`.
        interior_unknown: Vec<usize>,
    },
}

/// The Cholesky factorization of the Laplacian `L` without one boundary vertex, `pinned` (the
/// first of the boundary loop): the Neumann problems `L u = f` (`f` summing to zero), whose
/// solution is fixed up to a constant by `u_pinned = 0`; the removed row then holds by itself.
pub(crate) struct NeumannFactor {
    factor: Cholesky,
    /// Per vertex: its unknown in `factor` (`usize::MAX` for `pinned`).
    unknown: Vec<usize>,
    pinned: usize,
}

impl NeumannFactor {
    /// Factors `L` without the first boundary loop vertex, eliminating the other vertices in the
    /// order `vertex_order` (`None`: the matrix's own minimum degree order).
    fn new(
        laplacian: &SparseMatrix,
        domain: &DiskDomain,
        vertex_order: Option<Vec<usize>>,
    ) -> Result<Self, ConformalError> {
        let n = laplacian.nrows();
        let pinned = domain.boundary[0];
        let kept: Vec<usize> = (0..n).filter(|&v| v != pinned).collect();
        let mut unknown = vec![usize::MAX; n];
        for (k, &v) in kept.iter().enumerate() {
            unknown[v] = k;
        }
        let ordering = match vertex_order {
            Some(order) => CholeskyOrdering::Custom(order.iter().map(|&v| unknown[v]).collect()),
            None => CholeskyOrdering::Amd,
        };
        let factor = Cholesky::with_ordering(&submatrix(laplacian, &kept, &kept), &ordering)?;
        Ok(Self {
            factor,
            unknown,
            pinned,
        })
    }

    /// Solves `L u = rhs` (`rhs` per vertex, summing to zero) with `u_pinned = 0`.
    fn solve(&self, rhs: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.factor.dim()];
        for (v, &u) in self.unknown.iter().enumerate() {
            if v != self.pinned {
                x[u] = rhs[v];
            }
        }
        self.factor.solve_in_place(&mut x, 1);
        self.unknown
            .iter()
            .enumerate()
            .map(|(v, &u)| if v == self.pinned { 0.0 } else { x[u] })
            .collect()
    }
}

impl InteriorDirichlet {
    /// Factors the interior block of the symmetric positive semidefinite Laplacian `laplacian`.
    pub fn new(laplacian: &SparseMatrix, domain: &DiskDomain) -> Result<Self, ConformalError> {
        let ii = &domain.interior;
        let factor = if ii.is_empty() {
            DirichletFactor::Empty
        } else {
            DirichletFactor::Interior(Cholesky::with_ordering(
                &submatrix(laplacian, ii, ii),
                &CholeskyOrdering::Amd,
            )?)
        };
        Ok(Self {
            factor,
            interior_boundary: submatrix(laplacian, ii, &domain.boundary),
            neumann: OnceLock::new(),
        })
    }

    /// Dirichlet and Neumann problems, both factored up front (type documentation). With a short
    /// boundary (`m` vertices, `m^2 <= 4 #V`: the factor's boundary block, the dense discrete
    /// Dirichlet-to-Neumann operator, and the boundary rows filled by the interior are then a
    /// fraction of the interior's fill) the Neumann factorization eliminates the interior first,
    /// in the order one minimum degree analysis of all of `L` induces on it (no more fill than
    /// `L` itself has in it), then the boundary in loop order, and serves both kinds of problem.
    /// With a long boundary (a square grid has `m^2 = 16 #V`, where that factor holds as much as
    /// two factors of `L_II`) `L_II` and `L` are factored on their own, each in its own minimum
    /// degree order, side by side: two independent factorizations on two threads take about the
    /// time of one, which the parallel supernodal factorization of one matrix does not halve.
    pub fn with_neumann(
        laplacian: &SparseMatrix,
        domain: &DiskDomain,
    ) -> Result<Self, ConformalError> {
        let (n, m) = (laplacian.nrows(), domain.boundary.len());
        if m * m > 4 * n {
            let (dirichlet, neumann) = rayon::join(
                || Self::new(laplacian, domain),
                || NeumannFactor::new(laplacian, domain, None),
            );
            let dirichlet = dirichlet?;
            // A fresh cell: setting it cannot fail.
            let _ = dirichlet.neumann.set(neumann?);
            return Ok(dirichlet);
        }
        let amd = minimum_degree_ordering(laplacian)?;
        let interior_first = amd
            .iter()
            .filter(|&&v| matches!(domain.slot.get(v), Some(Slot::Interior(_))))
            .chain(&domain.boundary[1..])
            .copied()
            .collect();
        let neumann = NeumannFactor::new(laplacian, domain, Some(interior_first))?;
        let interior_unknown = domain
            .interior
            .iter()
            .map(|&v| neumann.unknown[v])
            .collect();
        Ok(Self {
            factor: DirichletFactor::Shared {
                neumann,
                interior_unknown,
            },
            interior_boundary: submatrix(laplacian, &domain.interior, &domain.boundary),
            neumann: OnceLock::new(),
        })
    }

    /// Sparse Cholesky factorizations held: 0 without interior vertices, 2 when the Neumann
    /// problem has its own factorization besides that of `L_II`, else 1.
    pub fn factorizations(&self) -> usize {
        let own = usize::from(!matches!(self.factor, DirichletFactor::Empty));
        own + usize::from(self.neumann.get().is_some())
    }

    /// Whether the Neumann problem is factored (by [`InteriorDirichlet::with_neumann`] or an
    /// earlier Neumann solve).
    pub fn has_neumann(&self) -> bool {
        self.neumann_factor().is_some()
    }

    fn neumann_factor(&self) -> Option<&NeumannFactor> {
        match &self.factor {
            DirichletFactor::Shared { neumann, .. } => Some(neumann),
            _ => self.neumann.get(),
        }
    }

    /// Interior values of the solution with boundary values `g` (in boundary loop order) and
    /// interior source `f` (in interior order; `None` for zero).
    pub fn solve(&self, g: &[f64], f: Option<&[f64]>) -> Vec<f64> {
        let mut rhs = mul_vec(&self.interior_boundary, g);
        for (k, r) in rhs.iter_mut().enumerate() {
            *r = f.map_or(0.0, |f| f[k]) - *r;
        }
        self.solve_interior(rhs, 1)
    }

    /// Interior values of the harmonic extension of complex boundary values `g` (both coordinates
    /// of a planar boundary at once).
    pub fn solve_complex(&self, g: &[Complex64]) -> Vec<Complex64> {
        let rhs = mul_vec_complex(&self.interior_boundary, g);
        let stacked: Vec<f64> = rhs
            .iter()
            .map(|z| -z.re)
            .chain(rhs.iter().map(|z| -z.im))
            .collect();
        let x = self.solve_interior(stacked, 2);
        let m = rhs.len();
        (0..m).map(|k| Complex64::new(x[k], x[m + k])).collect()
    }

    /// `L_II^{-1}` applied to `ncols` interior columns stored one after the other in `rhs`.
    fn solve_interior(&self, mut rhs: Vec<f64>, ncols: usize) -> Vec<f64> {
        match &self.factor {
            DirichletFactor::Empty => Vec::new(),
            DirichletFactor::Interior(c) => {
                c.solve_in_place(&mut rhs, ncols);
                rhs
            }
            DirichletFactor::Shared {
                neumann,
                interior_unknown,
            } => {
                let factor = &neumann.factor;
                let (m, dim) = (interior_unknown.len(), factor.dim());
                let mut x = vec![0.0; dim * ncols];
                for c in 0..ncols {
                    for (k, &u) in interior_unknown.iter().enumerate() {
                        x[c * dim + u] = rhs[c * m + k];
                    }
                }
                factor.solve_leading_in_place(&mut x, ncols, m);
                for c in 0..ncols {
                    for (k, &u) in interior_unknown.iter().enumerate() {
                        rhs[c * m + k] = x[c * dim + u];
                    }
                }
                rhs
            }
        }
    }

    /// Solves the Neumann problem `L u = rhs` (`rhs` per vertex, summing to zero) with the first
    /// boundary loop vertex held at 0, factoring `laplacian` without that vertex on the first
    /// call unless it is factored already (`laplacian` and `domain` must be the ones this was
    /// built from). Fails with [`ConformalError::Linalg`] if that factorization fails.
    pub fn neumann_solve(
        &self,
        laplacian: &SparseMatrix,
        domain: &DiskDomain,
        rhs: &[f64],
    ) -> Result<Vec<f64>, ConformalError> {
        let factor = match self.neumann_factor() {
            Some(f) => f,
            None => {
                let f = NeumannFactor::new(laplacian, domain, None)?;
                self.neumann.get_or_init(move || f)
            }
        };
        Ok(factor.solve(rhs))
    }
}

/// Harmonic extension of the boundary positions `boundary_uv` (loop order) into the interior.
pub(crate) fn extend_harmonically(
    dirichlet: &InteriorDirichlet,
    domain: &DiskDomain,
    boundary_uv: &[[f64; 2]],
) -> Vec<[f64; 2]> {
    let g: Vec<Complex64> = boundary_uv
        .iter()
        .map(|p| Complex64::new(p[0], p[1]))
        .collect();
    let inner: Vec<[f64; 2]> = dirichlet
        .solve_complex(&g)
        .into_iter()
        .map(|z| [z.re, z.im])
        .collect();
    domain.scatter(&inner, boundary_uv)
}

/// Points on the unit circle at polar angles proportional to the cumulative `lengths`
/// (`lengths[k]` between point `k` and `k + 1`), starting at angle 0, counter-clockwise.
pub(crate) fn circle_by_arc_length(lengths: &[f64]) -> Vec<[f64; 2]> {
    let total: f64 = lengths.iter().sum();
    let mut s = 0.0;
    lengths
        .iter()
        .map(|l| {
            let t = std::f64::consts::TAU * s / total;
            s += l;
            [t.cos(), t.sin()]
        })
        .collect()
}

/// Fails with [`ConformalError::NonFiniteResult`] naming the first vertex with a non-finite
/// image.
pub(crate) fn check_result(uv: &[[f64; 2]], method: &'static str) -> Result<(), ConformalError> {
    match uv
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        Some(vertex) => Err(ConformalError::NonFiniteResult { method, vertex }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_discrete::cotan_laplacian;
    use koebe_linalg::mul_vec;
    use koebe_mesh::TriMesh;

    /// A unit square grid (`m^2 = 16 #V` roughly: the boundary is long) lifted onto a bump.
    fn long_boundary() -> TriMesh {
        let (points, triangles) = koebe_testdata::unit_square_grid(24);
        let positions = points
            .iter()
            .map(|p| [p[0], p[1], 0.2 * (3.0 * p[0]).sin() * (2.0 * p[1]).cos()])
            .collect();
        TriMesh::new(positions, triangles).unwrap()
    }

    /// An icosphere without vertex 0 and its faces: a disk with a boundary of 5 vertices.
    fn short_boundary() -> TriMesh {
        let (positions, triangles) = koebe_testdata::icosphere(3);
        let triangles = triangles
            .into_iter()
            .filter(|t| !t.contains(&0))
            .map(|t| t.map(|v| v - 1))
            .collect();
        TriMesh::new(positions[1..].to_vec(), triangles).unwrap()
    }

    #[test]
    fn both_factorizations_solve_the_dirichlet_and_neumann_problems() {
        for (mesh, shared) in [(long_boundary(), false), (short_boundary(), true)] {
            let domain = DiskDomain::new(&Surface::new(&mesh).unwrap()).unwrap();
            let l = cotan_laplacian(&mesh);
            let solver = InteriorDirichlet::with_neumann(&l, &domain).unwrap();
            assert!(solver.has_neumann());
            assert_eq!(
                matches!(solver.factor, DirichletFactor::Shared { .. }),
                shared,
                "{} boundary vertices",
                domain.boundary.len()
            );
            // Dirichlet: against the interior block factored on its own.
            let g: Vec<f64> = (0..domain.boundary.len())
                .map(|k| (0.3 * k as f64).sin())
                .collect();
            let f: Vec<f64> = (0..domain.interior.len())
                .map(|k| (k % 7) as f64 - 3.0)
                .collect();
            let want = InteriorDirichlet::new(&l, &domain)
                .unwrap()
                .solve(&g, Some(&f));
            let got = solver.solve(&g, Some(&f));
            let scale = want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for (a, b) in got.iter().zip(&want) {
                assert!((a - b).abs() <= 1e-11 * scale, "{a} against {b}");
            }
            // Neumann: the residual of L u = rhs at every vertex, with the pinned vertex at 0.
            let n = mesh.vertex_count();
            let mut rhs: Vec<f64> = (0..n).map(|v| ((v * 37) % 11) as f64 - 5.0).collect();
            let mean = rhs.iter().sum::<f64>() / n as f64;
            rhs.iter_mut().for_each(|r| *r -= mean);
            // The same from a solver that factors the Neumann matrix on its first solve.
            let deferred = InteriorDirichlet::new(&l, &domain).unwrap();
            assert!(!deferred.has_neumann());
            assert_eq!(deferred.factorizations(), 1);
            for (solver, factorizations) in [(&solver, 2 - usize::from(shared)), (&deferred, 2)] {
                let u = solver.neumann_solve(&l, &domain, &rhs).unwrap();
                assert_eq!(u[domain.boundary[0]], 0.0);
                let residual = mul_vec(&l, &u)
                    .iter()
                    .zip(&rhs)
                    .fold(0.0f64, |a, (x, r)| a.max((x - r).abs()));
                assert!(residual < 1e-9, "Neumann residual {residual}");
                assert_eq!(solver.factorizations(), factorizations);
            }
        }
    }

    #[test]
    fn bff_factors_the_neumann_matrix_only_when_a_flattening_needs_it() {
        for (mesh, shared) in [(long_boundary(), false), (short_boundary(), true)] {
            let full = Bff::new(&mesh).unwrap();
            let deferred = Bff::with_neumann_on_demand(&mesh).unwrap();
            assert!(full.has_neumann_factorization());
            assert_eq!(full.factorizations(), 2 - usize::from(shared));
            assert!(!deferred.has_neumann_factorization());
            assert_eq!(deferred.factorizations(), 1);
            let close = |a: &[[f64; 2]], b: &[[f64; 2]]| {
                let scale = b
                    .iter()
                    .fold(0.0f64, |s, p| s.max(p[0].abs()).max(p[1].abs()));
                a.iter()
                    .zip(b)
                    .all(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) <= 1e-10 * scale)
            };
            // The map of minimal area distortion: the Dirichlet extension, no Neumann solve.
            let zero = vec![0.0; full.boundary_loop().len()];
            let free = deferred
                .flatten_from_scale_factors(&zero, BffExtension::Auto)
                .unwrap();
            let want = full
                .flatten_from_scale_factors(&zero, BffExtension::Dirichlet)
                .unwrap();
            assert!(close(&free, &want));
            assert!(!deferred.has_neumann_factorization());
            let map = bff_map(
                &mesh,
                &BffTarget::MinimalAreaDistortion,
                &BffOptions::default(),
            )
            .unwrap();
            assert_eq!(map.solve.factorizations, 1);
            assert!(close(&map.uv, &want));
            // Other scale factors take the conjugate, which factors the Neumann matrix.
            let m = zero.len();
            let u: Vec<f64> = (0..m)
                .map(|k| 0.2 * (std::f64::consts::TAU * k as f64 / m as f64).cos())
                .collect();
            let conjugate = deferred
                .flatten_from_scale_factors(&u, BffExtension::Auto)
                .unwrap();
            assert!(deferred.has_neumann_factorization());
            assert_eq!(deferred.factorizations(), 2);
            let want = full
                .flatten_from_scale_factors(&u, BffExtension::HarmonicConjugate)
                .unwrap();
            assert!(close(&conjugate, &want));
            assert!(!close(
                &conjugate,
                &full
                    .flatten_from_scale_factors(&u, BffExtension::Dirichlet)
                    .unwrap()
            ));
        }
    }
}
