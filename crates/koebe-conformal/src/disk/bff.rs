//! Boundary first flattening (Sawhney and Crane, "Boundary First Flattening", ACM TOG 2017).
//!
//! A flat metric `e^{2u} g` conformal to the mesh's metric is determined by its boundary data, and
//! the discrete Cherrier problem links the two kinds of boundary data through the cotan Laplacian
//! `L` (positive semidefinite) with the flat target `K~ = 0` inside:
//!
//! - interior: `L_II u_I = -K_I - L_IB u_B` (integrated Gauss curvature `K` = angle defect);
//! - boundary: `kappa~ = kappa - du/dn`, `du/dn = -(L u)_B` (the Dirichlet-to-Neumann map; `n` is
//!   the inward normal here, as in the paper's formula: `(L u)_B` approximates the outward flux),
//!   with `kappa` the integrated geodesic curvature `pi - angle sum` at boundary vertices. This is
//!   the linearization of the angle sums, `K~ = K + L u`, at every vertex.
//!
//! Summed over all vertices this is Gauss-Bonnet, `sum kappa~ = 2 pi`. Given `u_B`, one interior
//! solve gives `kappa~` ([`Bff::dirichlet_to_neumann`]); given `kappa~`, one Neumann solve of
//! `L u = K~ - K` gives `u_B` ([`Bff::neumann_to_dirichlet`]). The target boundary curve has edge
//! lengths `l~_ij = e^{(u_i + u_j)/2} l_ij` and turns by `kappa~_i` at vertex `i`; it is closed by
//! the smallest change of the lengths in the norm `sum (l*_ij - l~_ij)^2 / l_ij` (the inverse of
//! the boundary mass `diag(l_ij)`, paper section 4.3), a 2 by 2 solve; where that makes a length
//! zero or negative (small scale factors on long edges: the curve would double back), in the norm
//! `sum (l*_ij - l~_ij)^2 / l~_ij` instead. The curve is then extended into the interior
//! ([`BffExtension`]):
//!
//! - `Dirichlet`: both coordinates by the harmonic (cotan) Dirichlet problem: the boundary is
//!   exactly the curve (what the paper's "extend curve" does when the target shape matters);
//! - `HarmonicConjugate`: the real part `a` by the Dirichlet problem and the imaginary part as its
//!   discrete harmonic conjugate `b`, the Neumann problem `L b = h` with
//!   `h_i = (a_prev - a_next)/2` at boundary vertices (previous/next along the loop:
//!   `(L b)_i` is the outward flux of `grad b` through the boundary part of the dual cell of `i`,
//!   and by Cauchy-Riemann `db/dn = -da/ds`) and 0 inside; the boundary then follows the curve
//!   only approximately, and for nonzero scale factors the map is usually closer to conformal.
//!
//! The automatic choice extends the map of minimal area distortion (`u_B = 0`) by the Dirichlet
//! problem, too: on the seven curved disk meshes of the test data (two face scans, camel head,
//! lion, spot head, hemisphere, cat head) its area-weighted mean quasiconformal distortion is at
//! most `6e-5` above the conjugate's and lower on four of them (by `0.012` on the cat head),
//! while the conjugate's Neumann problem costs a second factorization. For other scale factors
//! the conjugate is the closer to conformal on most of them and stays the automatic choice.
//!
//! [`Bff`] keeps its factorizations for every solve of one mesh: the interior block `L_II`
//! (Dirichlet problems) and `L` with one boundary vertex removed (Neumann problems, whose solution
//! is fixed up to a constant by setting that vertex to 0; the right-hand sides sum to zero, so the
//! removed row holds automatically). With a short boundary one factorization serves both: `L`
//! eliminated interior first, in the order one minimum degree ordering of `L` induces, and
//! boundary last, so that its leading block is the factor of `L_II` and its trailing block the
//! factor of the discrete Dirichlet-to-Neumann operator (the Schur complement of `L_II`).

use super::{
    check_result, circle_by_arc_length, extend_harmonically, DiskDomain, DiskMap, DiskMethod,
    InteriorDirichlet, Slot, SolveInfo,
};
use crate::error::ConformalError;
use koebe_linalg::{mul_vec, SparseMatrix};
use koebe_mesh::{AsSurface, Surface};
use std::f64::consts::{PI, TAU};

/// How the boundary curve is extended into the interior (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BffExtension {
    /// The harmonic conjugate for boundary scale factors other than all zero, the Dirichlet
    /// extension for the map of minimal area distortion (all zero), prescribed curvatures,
    /// polygons and the disk (module documentation).
    #[default]
    Auto,
    /// Both coordinates by the Dirichlet problem (boundary exactly on the curve).
    Dirichlet,
    /// Real part by the Dirichlet problem, imaginary part as its harmonic conjugate.
    HarmonicConjugate,
}

/// Options of BFF; `Default`: automatic extension, at most 100 disk iterations, tolerance `1e-11`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BffOptions {
    /// Extension for scale-factor and curvature targets (the disk and polygon targets always use
    /// the Dirichlet extension, so that the boundary lies on the target).
    pub extension: BffExtension,
    /// Iteration limit of the flattening to the disk.
    pub disk_iterations: usize,
    /// The disk iteration stops when the boundary scale factors change by less than this.
    pub disk_tolerance: f64,
}

impl Default for BffOptions {
    fn default() -> Self {
        Self {
            extension: BffExtension::Auto,
            disk_iterations: 100,
            disk_tolerance: 1e-11,
        }
    }
}

/// What the boundary of a BFF map should be.
#[derive(Clone, Debug, PartialEq)]
pub enum BffTarget {
    /// `u = 0` on the boundary: boundary lengths kept, minimal area distortion.
    MinimalAreaDistortion,
    /// Prescribed boundary scale factors `(vertex, u)`; unlisted boundary vertices get `u = 0`.
    ScaleFactors(Vec<(usize, f64)>),
    /// Prescribed exterior angles `(vertex, kappa~)` in radians; unlisted boundary vertices get 0.
    /// They must sum to `2 pi`.
    ExteriorAngles(Vec<(usize, f64)>),
    /// The unit disk (see [`Bff::flatten_to_disk`]).
    Disk,
    /// A polygon with corners at given boundary vertices (see [`Bff::flatten_to_polygon`]).
    Polygon {
        /// Polygon vertices, counter-clockwise.
        points: Vec<[f64; 2]>,
        /// The boundary vertex at each polygon vertex, in boundary loop order.
        corners: Vec<usize>,
    },
}

/// Flattens a disk-like `mesh` by BFF onto `target` (one call: builds a [`Bff`] and runs the one
/// flattening asked for).
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::InvalidVertex`] for a listed vertex that is not a boundary vertex,
/// [`ConformalError::GaussBonnet`] for angles that do not sum to `2 pi`, the polygon errors of
/// [`Bff::flatten_to_polygon`], bad geometry errors and [`ConformalError::Linalg`] if a
/// factorization fails.
pub fn bff_map(
    input: &impl AsSurface,
    target: &BffTarget,
    options: &BffOptions,
) -> Result<DiskMap, ConformalError> {
    // Only the minimal area distortion map with the Dirichlet extension solves no Neumann problem.
    let dirichlet_only = *target == BffTarget::MinimalAreaDistortion
        && options.extension != BffExtension::HarmonicConjugate;
    crate::progress::report("bff factorization", 0.0);
    let bff = if dirichlet_only {
        Bff::with_neumann_on_demand(input)?
    } else {
        Bff::new(input)?
    };
    crate::progress::report("bff factorization", 1.0);
    crate::progress::report("bff flattening", 0.0);
    let mut solve = None;
    let uv = match target {
        BffTarget::MinimalAreaDistortion => bff
            .flatten_from_scale_factors(&vec![0.0; bff.boundary_loop().len()], options.extension)?,
        BffTarget::ScaleFactors(u) => {
            let u = bff.boundary_values(u, "boundary scale factor vertex")?;
            bff.flatten_from_scale_factors(&u, options.extension)?
        }
        BffTarget::ExteriorAngles(k) => {
            let k = bff.boundary_values(k, "exterior angle vertex")?;
            bff.flatten_from_curvatures(&k, options.extension)?
        }
        BffTarget::Disk => {
            let (uv, info) = bff.flatten_to_disk(options)?;
            solve = Some(info);
            uv
        }
        BffTarget::Polygon { points, corners } => bff.flatten_to_polygon(points, corners)?,
    };
    crate::progress::report("bff flattening", 1.0);
    Ok(bff.domain.map(
        uv,
        DiskMethod::Bff,
        solve.unwrap_or_else(|| SolveInfo::direct(bff.factorizations())),
    ))
}

/// Boundary first flattening of one mesh, keeping its factorizations for repeated flattenings
/// (interactive editing of boundary data, iterations). Boundary arrays are indexed by position in
/// [`Bff::boundary_loop`].
pub struct Bff {
    domain: DiskDomain,
    laplacian: SparseMatrix,
    /// Dirichlet and Neumann solves on one factorization.
    dirichlet: InteriorDirichlet,
    interior_curvature: Vec<f64>,
    boundary_curvature: Vec<f64>,
    boundary_lengths: Vec<f64>,
}

impl Bff {
    /// Builds the cotan Laplacian of `mesh`, its angle defects and the factorizations of both
    /// the Dirichlet and the Neumann problems (one shared factorization or two side by side,
    /// module documentation), so that every flattening is ready.
    ///
    /// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
    /// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry
    /// and with [`ConformalError::Linalg`] if a factorization fails.
    pub fn new(input: &impl AsSurface) -> Result<Self, ConformalError> {
        Self::build(&*input.as_surface()?, InteriorDirichlet::with_neumann)
    }

    /// Like [`Bff::new`], but factors only the interior block `L_II` now, and the Neumann matrix
    /// on the first flattening that needs it (a prescribed curvature, the disk, a polygon, or
    /// the harmonic conjugate): the cheaper choice when only the Dirichlet extension of scale
    /// factors will be asked for, such as the map of minimal area distortion. Fails like
    /// [`Bff::new`].
    pub fn with_neumann_on_demand(input: &impl AsSurface) -> Result<Self, ConformalError> {
        Self::build(&*input.as_surface()?, InteriorDirichlet::new)
    }

    fn build(
        surface: &Surface<'_>,
        factor: fn(&SparseMatrix, &DiskDomain) -> Result<InteriorDirichlet, ConformalError>,
    ) -> Result<Self, ConformalError> {
        let mesh = surface.mesh();
        let (domain, laplacian) = DiskDomain::with_laplacian(surface)?;
        let dirichlet = factor(&laplacian, &domain)?;
        let defects = domain.angle_defects(mesh);
        let interior_curvature = domain.interior.iter().map(|&v| defects[v]).collect();
        let boundary_curvature = domain.boundary.iter().map(|&v| defects[v]).collect();
        let boundary_lengths = domain.boundary_edge_lengths(mesh);
        Ok(Self {
            domain,
            laplacian,
            dirichlet,
            interior_curvature,
            boundary_curvature,
            boundary_lengths,
        })
    }

    /// Sparse Cholesky factorizations computed so far: 1 while only `L_II` is factored or one
    /// factorization serves both kinds of problem, 2 with the Neumann matrix factored on its own.
    pub fn factorizations(&self) -> usize {
        self.dirichlet.factorizations()
    }

    /// Whether the Neumann problems (prescribed curvatures, the disk, polygons, the harmonic
    /// conjugate) are factored already.
    pub fn has_neumann_factorization(&self) -> bool {
        self.dirichlet.has_neumann()
    }

    /// The boundary loop (surface on the left); boundary arrays follow its order.
    pub fn boundary_loop(&self) -> &[usize] {
        &self.domain.boundary
    }

    /// The mesh's integrated geodesic curvature `kappa_i = pi - angle sum` at each boundary vertex
    /// (loop order), radians.
    pub fn boundary_curvatures(&self) -> &[f64] {
        &self.boundary_curvature
    }

    /// The Dirichlet-to-Neumann map of the flattening problem: for boundary scale factors `u_b`
    /// (loop order), extends `u` into the interior by `L_II u_I = -K_I - L_IB u_B` and returns the
    /// integrated normal derivative `du/dn = -(L u)_B` at each boundary vertex (loop order,
    /// radians), so that the flattened boundary curvature is `kappa - du/dn`.
    ///
    /// Fails with [`ConformalError::CountMismatch`] if `u_b` is not one value per boundary vertex.
    pub fn dirichlet_to_neumann(&self, u_b: &[f64]) -> Result<Vec<f64>, ConformalError> {
        self.check_boundary_len(u_b.len(), "boundary scale factors")?;
        let minus_k: Vec<f64> = self.interior_curvature.iter().map(|k| -k).collect();
        let u_i = self.dirichlet.solve(u_b, Some(&minus_k));
        let u = self.domain.scatter(&u_i, u_b);
        let lu = mul_vec(&self.laplacian, &u);
        Ok(self.domain.boundary.iter().map(|&v| -lu[v]).collect())
    }

    /// The inverse direction: boundary scale factors `u_B` (loop order) of the flat metric whose
    /// boundary turns by `kappa_target` (loop order, radians, summing to `2 pi`), from the Neumann
    /// problem `L u = K~ - K` (`K~` = 0 inside, `kappa_target` on the boundary). `u` is fixed up to
    /// a constant, chosen so that the length-weighted mean of `u` over the boundary edges is 0.
    ///
    /// Fails with [`ConformalError::CountMismatch`] for a wrong length, with
    /// [`ConformalError::GaussBonnet`] if the sum is not `2 pi` (within `1e-8` per radian of
    /// total absolute curvature, and at least `1e-8`).
    pub fn neumann_to_dirichlet(&self, kappa_target: &[f64]) -> Result<Vec<f64>, ConformalError> {
        self.check_boundary_len(kappa_target.len(), "boundary curvatures")?;
        let sum: f64 = kappa_target.iter().sum();
        let scale: f64 = kappa_target.iter().map(|k| k.abs()).sum::<f64>().max(1.0);
        let satisfied = (sum - TAU).abs() <= 1e-8 * scale; // false for NaN too
        if !satisfied {
            return Err(ConformalError::GaussBonnet { sum });
        }
        let minus_k: Vec<f64> = self.interior_curvature.iter().map(|k| -k).collect();
        let delta: Vec<f64> = kappa_target
            .iter()
            .zip(&self.boundary_curvature)
            .map(|(t, k)| t - k)
            .collect();
        let rhs = self.domain.scatter(&minus_k, &delta);
        let u = self.neumann_solve(&rhs)?;
        let mut u_b: Vec<f64> = self.domain.boundary.iter().map(|&v| u[v]).collect();
        let m = u_b.len();
        let total: f64 = self.boundary_lengths.iter().sum();
        let mean: f64 = (0..m)
            .map(|k| self.boundary_lengths[k] * 0.5 * (u_b[k] + u_b[(k + 1) % m]))
            .sum::<f64>()
            / total;
        for x in &mut u_b {
            *x -= mean;
        }
        Ok(u_b)
    }

    /// Flattening with prescribed boundary scale factors `u_b` (loop order; all zero gives the map
    /// of minimal area distortion): `kappa~ = kappa - du/dn`, the closed curve, then the extension
    /// (`Auto` means the Dirichlet extension when every `u_b` is zero and the harmonic conjugate
    /// otherwise, module documentation). Returns #V by 2 coordinates, counter-clockwise.
    ///
    /// Fails with [`ConformalError::CountMismatch`] for a wrong length and with
    /// [`ConformalError::NonFiniteResult`] if the curve degenerates.
    pub fn flatten_from_scale_factors(
        &self,
        u_b: &[f64],
        extension: BffExtension,
    ) -> Result<Vec<[f64; 2]>, ConformalError> {
        let dudn = self.dirichlet_to_neumann(u_b)?;
        let kappa: Vec<f64> = self
            .boundary_curvature
            .iter()
            .zip(&dudn)
            .map(|(k, d)| k - d)
            .collect();
        let curve = self.boundary_curve(u_b, &kappa);
        let ext = match extension {
            BffExtension::Auto if u_b.iter().all(|&u| u == 0.0) => BffExtension::Dirichlet,
            BffExtension::Auto => BffExtension::HarmonicConjugate,
            e => e,
        };
        self.extend(&curve, ext)
    }

    /// Flattening with prescribed exterior angles `kappa_target` (loop order, radians, summing to
    /// `2 pi`; e.g. `pi / 2` at four vertices and 0 elsewhere gives a rectangle): `u_B` from
    /// [`Bff::neumann_to_dirichlet`], the closed curve, then the extension (`Auto` means
    /// Dirichlet, so the boundary is exactly the polygonal curve).
    ///
    /// Fails like [`Bff::neumann_to_dirichlet`].
    pub fn flatten_from_curvatures(
        &self,
        kappa_target: &[f64],
        extension: BffExtension,
    ) -> Result<Vec<[f64; 2]>, ConformalError> {
        let u_b = self.neumann_to_dirichlet(kappa_target)?;
        let curve = self.boundary_curve(&u_b, kappa_target);
        let ext = match extension {
            BffExtension::Auto => BffExtension::Dirichlet,
            e => e,
        };
        self.extend(&curve, ext)
    }

    /// Flattening onto the unit disk: iterates `u_B -> l~ -> kappa~_i = 2 pi (l~_prev + l~_next)
    /// / (2 sum l~)` (the curvature of a circle through the current boundary lengths) `-> u_B` by
    /// [`Bff::neumann_to_dirichlet`], starting from `u_B = 0`. The disk maps form a family (the
    /// disk automorphisms), along which this iteration does not contract: boundary scale factors
    /// `cos theta`, `sin theta` (the first Fourier modes of the boundary, `theta` the polar angle
    /// of the boundary parameterized by arc length) move the map along it, at first order. Each
    /// iterate has these two modes removed (length-weighted least squares), which picks one member
    /// and makes the iteration contract (by about 1/2 per step). It stops when `u_B` changes by
    /// less than `options.disk_tolerance` or after `options.disk_iterations`; then the boundary is
    /// placed on the unit circle at angles proportional to the arc length of `l~` (first loop
    /// vertex at angle 0) and both coordinates are extended by the Dirichlet problem.
    ///
    /// Returns the coordinates and the iteration's report (residual: the last change of `u_B`).
    pub fn flatten_to_disk(
        &self,
        options: &BffOptions,
    ) -> Result<(Vec<[f64; 2]>, SolveInfo), ConformalError> {
        let m = self.domain.boundary.len();
        let l = &self.boundary_lengths;
        let weights: Vec<f64> = (0..m).map(|k| 0.5 * (l[(k + m - 1) % m] + l[k])).collect();
        let modes: Vec<[f64; 2]> = circle_by_arc_length(l);
        let mut u_b = vec![0.0; m];
        let mut info = SolveInfo {
            factorizations: 0,
            iterations: 0,
            converged: false,
            residual: f64::INFINITY,
        };
        for it in 1..=options.disk_iterations {
            let lt = self.scaled_lengths(&u_b);
            let total: f64 = lt.iter().sum();
            let mut kappa: Vec<f64> = (0..m)
                .map(|k| PI * (lt[(k + m - 1) % m] + lt[k]) / total)
                .collect();
            // Remove the round-off of the sum so Gauss-Bonnet holds to the last bit it can.
            let excess = (kappa.iter().sum::<f64>() - TAU) / m as f64;
            for x in &mut kappa {
                *x -= excess;
            }
            let mut next = self.neumann_to_dirichlet(&kappa)?;
            remove_first_modes(&mut next, &modes, &weights);
            let change = next
                .iter()
                .zip(&u_b)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            u_b = next;
            info.iterations = it;
            info.residual = change;
            if change < options.disk_tolerance {
                info.converged = true;
                break;
            }
        }
        // Counted after the iterations: the first may have factored the Neumann matrix.
        info.factorizations = self.factorizations();
        let circle = circle_by_arc_length(&self.scaled_lengths(&u_b));
        let uv = extend_harmonically(&self.dirichlet, &self.domain, &circle);
        check_result(&uv, "bff")?;
        Ok((uv, info))
    }

    /// Flattening onto a polygon: `points` (counter-clockwise, at least three) are the images of the
    /// boundary vertices `corners` (distinct, in boundary loop order). The exterior angles of the
    /// polygon are prescribed at the corners (0 elsewhere), which gives conformal boundary lengths
    /// `l~` by [`Bff::neumann_to_dirichlet`]; the boundary vertices between two corners are then
    /// placed on the polygon side between them at distances proportional to `l~` (so the boundary
    /// is exactly the polygon, and the map is conformal up to the side-length mismatch of the
    /// polygon), and both coordinates are extended by the Dirichlet problem.
    ///
    /// Fails with [`ConformalError::InvalidArgument`] for fewer than three corners, a count that
    /// differs from `points`, a side of zero length or a polygon whose turning angles do not sum to
    /// `2 pi` (not simple or not counter-clockwise), and with [`ConformalError::InvalidVertex`] for
    /// a corner that is not a boundary vertex, repeated, or out of loop order.
    pub fn flatten_to_polygon(
        &self,
        points: &[[f64; 2]],
        corners: &[usize],
    ) -> Result<Vec<[f64; 2]>, ConformalError> {
        let c = corners.len();
        if c < 3 || c != points.len() {
            return Err(ConformalError::InvalidArgument(format!(
                "a target polygon needs at least 3 corners and one point per corner; got {c} \
                 corners and {} points",
                points.len()
            )));
        }
        let m = self.domain.boundary.len();
        let mut pos = Vec::with_capacity(c);
        for &v in corners {
            match self.domain.slot.get(v) {
                Some(Slot::Boundary(k)) => pos.push(*k),
                _ => {
                    return Err(ConformalError::InvalidVertex {
                        vertex: v,
                        role: "polygon corner",
                        reason: "it is not a boundary vertex".into(),
                    })
                }
            }
        }
        // Cyclic loop order: offsets from the first corner strictly increase.
        for k in 1..c {
            let prev = (pos[k - 1] + m - pos[0]) % m;
            let here = (pos[k] + m - pos[0]) % m;
            if here <= prev {
                return Err(ConformalError::InvalidVertex {
                    vertex: corners[k],
                    role: "polygon corner",
                    reason: "corners must be distinct and follow the boundary loop order".into(),
                });
            }
        }
        let mut kappa = vec![0.0; m];
        for k in 0..c {
            let (a, b, d) = (points[(k + c - 1) % c], points[k], points[(k + 1) % c]);
            let e_in = [b[0] - a[0], b[1] - a[1]];
            let e_out = [d[0] - b[0], d[1] - b[1]];
            if e_in == [0.0, 0.0] || e_out == [0.0, 0.0] {
                return Err(ConformalError::InvalidArgument(format!(
                    "target polygon side at point {k} has zero length"
                )));
            }
            let cross = e_in[0] * e_out[1] - e_in[1] * e_out[0];
            let dot = e_in[0] * e_out[0] + e_in[1] * e_out[1];
            kappa[pos[k]] = cross.atan2(dot);
        }
        let turning: f64 = kappa.iter().sum();
        if (turning - TAU).abs() > 1e-6 {
            return Err(ConformalError::InvalidArgument(format!(
                "the target polygon turns by {turning} rad, not 2 pi: it is not a simple \
                 counter-clockwise polygon"
            )));
        }
        let u_b = self.neumann_to_dirichlet(&kappa)?;
        let lt = self.scaled_lengths(&u_b);
        let mut boundary_uv = vec![[0.0; 2]; m];
        for k in 0..c {
            let (start, end) = (pos[k], pos[(k + 1) % c]);
            let steps = (end + m - start) % m;
            let steps = if steps == 0 { m } else { steps };
            let side: f64 = (0..steps).map(|s| lt[(start + s) % m]).sum();
            let (p, q) = (points[k], points[(k + 1) % c]);
            let mut s = 0.0;
            for j in 0..steps {
                let t = s / side;
                boundary_uv[(start + j) % m] = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                s += lt[(start + j) % m];
            }
        }
        let uv = extend_harmonically(&self.dirichlet, &self.domain, &boundary_uv);
        check_result(&uv, "bff")?;
        Ok(uv)
    }

    /// Per-vertex `(vertex, value)` pairs to a boundary array in loop order (unlisted: 0).
    fn boundary_values(
        &self,
        pairs: &[(usize, f64)],
        role: &'static str,
    ) -> Result<Vec<f64>, ConformalError> {
        let mut out = vec![0.0; self.domain.boundary.len()];
        for &(v, x) in pairs {
            match self.domain.slot.get(v) {
                Some(Slot::Boundary(k)) => out[*k] = x,
                _ => {
                    return Err(ConformalError::InvalidVertex {
                        vertex: v,
                        role,
                        reason: "it is not a boundary vertex".into(),
                    })
                }
            }
        }
        Ok(out)
    }

    fn check_boundary_len(&self, found: usize, what: &'static str) -> Result<(), ConformalError> {
        if found != self.domain.boundary.len() {
            return Err(ConformalError::CountMismatch {
                what,
                expected: self.domain.boundary.len(),
                found,
            });
        }
        Ok(())
    }

    /// `l~_k = e^{(u_k + u_{k+1})/2} l_k` for every boundary edge.
    fn scaled_lengths(&self, u_b: &[f64]) -> Vec<f64> {
        let m = u_b.len();
        (0..m)
            .map(|k| (0.5 * (u_b[k] + u_b[(k + 1) % m])).exp() * self.boundary_lengths[k])
            .collect()
    }

    /// Solves `L u = rhs` (`rhs` summing to zero) with the first boundary loop vertex held at 0
    /// (factoring the Neumann matrix first if it is not yet).
    fn neumann_solve(&self, rhs: &[f64]) -> Result<Vec<f64>, ConformalError> {
        self.dirichlet
            .neumann_solve(&self.laplacian, &self.domain, rhs)
    }

    /// The closed boundary curve with lengths from `u_b` and turning angles `kappa` (loop order):
    /// edge `k` has direction `phi_k = sum_{j=1..k} kappa_j`, and the lengths are closed by the
    /// smallest change in the norm `sum (l* - l~)^2 / l` (Sawhney and Crane 2017).
    /// That change is `l` times a linear function of the direction, so where the scale factor
    /// is small (`l~ << l`) it can make an edge length negative and the curve double back. Then
    /// the norm `sum (l* - l~)^2 / l~` is used instead: its change scales every edge of one
    /// direction alike (`l* = l~ (1 - t . lambda)`), so on a rectangle, whose opposite sides
    /// close with `t . lambda = (A - C) / (A + C)` for side sums `A`, `C`, every length stays
    /// positive.
    fn boundary_curve(&self, u_b: &[f64], kappa: &[f64]) -> Vec<[f64; 2]> {
        let lt = self.scaled_lengths(u_b);
        let mut phi = 0.0;
        let tangents: Vec<[f64; 2]> = (0..u_b.len())
            .map(|k| {
                if k > 0 {
                    phi += kappa[k];
                }
                [phi.cos(), phi.sin()]
            })
            .collect();
        let closed = close_boundary(&lt, &tangents, &self.boundary_lengths);
        let mut p = [0.0; 2];
        let mut curve = Vec::with_capacity(closed.len());
        for (l, t) in closed.iter().zip(&tangents) {
            curve.push(p);
            p = [p[0] + l * t[0], p[1] + l * t[1]];
        }
        curve
    }

    /// Extends the boundary `curve` (loop order) into the interior.
    fn extend(
        &self,
        curve: &[[f64; 2]],
        extension: BffExtension,
    ) -> Result<Vec<[f64; 2]>, ConformalError> {
        let uv = match extension {
            BffExtension::Auto | BffExtension::Dirichlet => {
                extend_harmonically(&self.dirichlet, &self.domain, curve)
            }
            BffExtension::HarmonicConjugate => {
                let m = curve.len();
                let a_b: Vec<f64> = curve.iter().map(|p| p[0]).collect();
                let a_i = self.dirichlet.solve(&a_b, None);
                // (L b)_i is the outward flux of grad b through the boundary part of i's dual
                // cell, and db/dn = -da/ds there: h_i = (a_prev - a_next) / 2.
                let h_b: Vec<f64> = (0..m)
                    .map(|k| 0.5 * (a_b[(k + m - 1) % m] - a_b[(k + 1) % m]))
                    .collect();
                let h = self
                    .domain
                    .scatter(&vec![0.0; self.domain.interior.len()], &h_b);
                let mut b = self.neumann_solve(&h)?;
                // Fix the conjugate's constant by the curve's mean height on the boundary.
                let shift = self
                    .domain
                    .boundary
                    .iter()
                    .zip(curve)
                    .map(|(&v, p)| p[1] - b[v])
                    .sum::<f64>()
                    / m as f64;
                for x in &mut b {
                    *x += shift;
                }
                let a = self.domain.scatter(&a_i, &a_b);
                a.into_iter().zip(b).map(|(x, y)| [x, y]).collect()
            }
        };
        check_result(&uv, "bff")?;
        Ok(uv)
    }
}

/// The boundary lengths `lt` along the unit directions `tangents` closed into a loop
/// ([`close_lengths`]) with the weights `l` (the mesh's lengths) or, when that makes a length
/// zero or negative, with the weights `lt` (see [`Bff::boundary_curve`]).
fn close_boundary(lt: &[f64], tangents: &[[f64; 2]], l: &[f64]) -> Vec<f64> {
    let closed = close_lengths(lt, tangents, l);
    if closed.iter().any(|&x| x <= 0.0) {
        return close_lengths(lt, tangents, lt);
    }
    closed
}

/// The lengths `lt` along the unit directions `tangents` closed into a loop by the smallest
/// change in `sum (l* - lt)^2 / w` (`w` positive weights): with `N = diag(w)` and `T` the 2 by m
/// matrix of the directions, `l* = lt - N T^T lambda`, `(T N T^T) lambda = T lt` (Sawhney and
/// Crane 2017, section 4.3, with `w = l`). Non-finite when the directions span one line only.
fn close_lengths(lt: &[f64], tangents: &[[f64; 2]], w: &[f64]) -> Vec<f64> {
    let lambda = solve_gram(
        tangents
            .iter()
            .zip(lt)
            .zip(w)
            .map(|((&t, &l), &n)| (t, n, 1.0, l)),
    )
    .unwrap_or([f64::NAN; 2]);
    tangents
        .iter()
        .zip(lt)
        .zip(w)
        .map(|((t, &l), &n)| l - n * (t[0] * lambda[0] + t[1] * lambda[1]))
        .collect()
}

/// The solution `x` of the 2 by 2 system `G x = r` with `G = sum_k g_k c_k c_k^T` and
/// `r = sum_k w_k x_k c_k` over the terms `(c_k, g_k, w_k, x_k)`; `None` when `G` is singular.
/// The products are taken in the order `w_k c_k x_k`: the maps built on these solves (the
/// remesher's charts among them) are sensitive to the last bit on some meshes.
fn solve_gram(terms: impl Iterator<Item = ([f64; 2], f64, f64, f64)>) -> Option<[f64; 2]> {
    let mut g = [[0.0; 2]; 2];
    let mut r = [0.0; 2];
    for (c, gk, wk, xk) in terms {
        for a in 0..2 {
            r[a] += wk * c[a] * xk;
            for b in 0..2 {
                g[a][b] += gk * c[a] * c[b];
            }
        }
    }
    let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    Some([
        (g[1][1] * r[0] - g[0][1] * r[1]) / det,
        (g[0][0] * r[1] - g[1][0] * r[0]) / det,
    ])
}

/// Subtracts from `u` its weighted least-squares fit by `alpha cos + beta sin`, `modes[k]` being
/// `[cos theta_k, sin theta_k]`.
fn remove_first_modes(u: &mut [f64], modes: &[[f64; 2]], weights: &[f64]) {
    let terms = u
        .iter()
        .zip(modes)
        .zip(weights)
        .map(|((&x, &c), &w)| (c, w, w, x));
    let Some([alpha, beta]) = solve_gram(terms) else {
        return;
    };
    for (x, c) in u.iter_mut().zip(modes) {
        *x -= alpha * c[0] + beta * c[1];
    }
}

#[cfg(test)]
mod tests {
    use super::{close_boundary, close_lengths};

    /// A rectangle's boundary: two bottom edges (lengths `lt` 2 and 0.1, mesh lengths 1 and 10),
    /// right, top (1, mesh length 1), left; the sides do not match (bottom 2.1, top 1).
    fn rectangle() -> (Vec<f64>, Vec<[f64; 2]>, Vec<f64>) {
        let lt = vec![2.0, 0.1, 1.0, 1.0, 1.0];
        let tangents = vec![[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
        let l = vec![1.0, 10.0, 1.0, 1.0, 1.0];
        (lt, tangents, l)
    }

    #[test]
    fn the_mass_weighted_closure_of_a_small_scale_factor_goes_negative() {
        let (lt, tangents, l) = rectangle();
        // lambda_x = (2.1 - 1) / (11 + 1): the short bottom edge gets 0.1 - 10 lambda_x.
        let closed = close_lengths(&lt, &tangents, &l);
        let expected = 0.1 - 10.0 * 1.1 / 12.0;
        assert!((closed[1] - expected).abs() < 1e-15, "{closed:?}");
        assert!(closed[1] < 0.0);
    }

    #[test]
    fn the_fallback_scales_each_side_of_a_rectangle_by_one_factor() {
        let (lt, tangents, l) = rectangle();
        // Weights lt: lambda_x = (A - C) / (A + C), so the bottom is scaled by 2 C / (A + C)
        // and the top by 2 A / (A + C), both sides becoming 2 A C / (A + C).
        let closed = close_boundary(&lt, &tangents, &l);
        let (a, c) = (2.1, 1.0);
        let expected = [
            2.0 * 2.0 * c / (a + c),
            0.1 * 2.0 * c / (a + c),
            1.0,
            2.0 * a / (a + c),
            1.0,
        ];
        for (x, e) in closed.iter().zip(expected) {
            assert!((x - e).abs() < 1e-14, "{closed:?} against {expected:?}");
        }
    }

    #[test]
    fn a_closure_that_stays_positive_keeps_the_mass_weights() {
        let (mut lt, tangents, l) = rectangle();
        lt[1] = 8.0;
        // lambda_x = (10 - 1) / 12: the short bottom edge gets 8 - 7.5.
        let closed = close_boundary(&lt, &tangents, &l);
        assert_eq!(closed, close_lengths(&lt, &tangents, &l));
        assert!((closed[1] - 0.5).abs() < 1e-14, "{closed:?}");
    }
}
