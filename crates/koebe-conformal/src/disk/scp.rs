//! Spectral conformal parameterization (Mullen, Tong, Alliez, Desbrun, "Spectral Conformal
//! Parameterization", SGP 2008, section 4): minimize the conformal energy `E_C = (1/2) x^T Q x`
//! (see [`super::lscm`]) subject to `x^T B x = 1` and `x` orthogonal in `B` to the constant maps,
//! `B` the lumped boundary mass matrix (`B_ii` half the length of the two boundary edges at `i`,
//! repeated for the u- and v-blocks). The minimizer is the smallest nontrivial generalized
//! eigenvector of `Q x = lambda B x`, found by shifted inverse iteration with one Cholesky
//! factorization of `Q - sigma B` (no dense eigensolver), the two constant maps deflated.
//!
//! The iteration runs on the complex form (see [`super::lscm`]): `H z = lambda B z` with the
//! Hermitian `H = L + i M` and `B` the `#V x #V` boundary mass, whose eigenvalues are those of the
//! real pencil without their doubling (`x` and its rotation by 90 degrees, `i z`, are one complex
//! eigenvector). One complex Cholesky factorization of `H - sigma B` (`sigma` just below zero),
//! then block inverse iteration with two vectors and a 2 by 2
//! Rayleigh-Ritz step, the constant map `z = 1` deflated in the `B` inner product. The block starts
//! from the projection of the surface onto the plane normal to its vector area and from the square
//! of that projection, which are close to the wanted eigenvector and the next one for a surface
//! that is not far from flat.
//!
//! The eigenvector is scaled so that the image has the surface's total area (the eigenproblem
//! fixes only its boundary norm); its boundary centroid is at the origin, and its rotation is
//! fixed by making the image of the vertex farthest from that centroid real and positive.

use super::lscm::boundary_area_matrix;
use super::{check_result, DiskDomain, DiskMap, DiskMethod, SolveInfo};
use crate::error::ConformalError;
use crate::normalize::signed_area;
use koebe_discrete::{boundary_mass, MassKind};
use koebe_linalg::{
    add_scaled, complex_from_parts, complex_mul_vec, diagonal_of, Complex64, ComplexSparseMatrix,
    HermitianCholesky,
};
use koebe_mesh::geometry::{cross, dot, face_areas, sub};
use koebe_mesh::{AsSurface, TriMesh};

/// Options of [`scp_map`]; `Default`: relative eigen-residual `1e-10`, at most 1000 iterations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScpOptions {
    /// Convergence threshold of the normwise backward error
    /// `|H z - lambda B z| / ((|H|_1 + |lambda| |B|_1) |z|)`.
    pub tolerance: f64,
    /// Iteration limit of the inverse iteration.
    pub max_iterations: usize,
}

impl Default for ScpOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 1000,
        }
    }
}

/// The spectral conformal parameterization of a disk-like `mesh` (free boundary).
///
/// Returns the map and, in [`DiskMap::solve`], the inverse iteration's count, convergence and
/// final backward error (an unconverged iteration still returns its last iterate).
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry and
/// with [`ConformalError::Linalg`] if the shifted matrix cannot be factored.
pub fn scp_map(input: &impl AsSurface, options: &ScpOptions) -> Result<DiskMap, ConformalError> {
    let surface = input.as_surface()?;
    let mesh = surface.mesh();
    let (domain, laplacian) = DiskDomain::with_laplacian(&surface)?;
    let n = mesh.vertex_count();
    let area = boundary_area_matrix(n, &domain.boundary)?;
    let mass = boundary_mass(mesh, &[domain.boundary_u32()], MassKind::Lumped)?;
    let b = diagonal_of(&mass);
    let h = complex_from_parts(&laplacian, &area)?;
    // Just below the spectrum (which starts at 0, the constant map), so H - sigma B is definite.
    let max_h = diagonal_of(&laplacian)
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let max_b = b.iter().fold(0.0f64, |m, v| m.max(*v));
    let shift = -1e-8 * if max_h > 0.0 { max_h / max_b } else { 1.0 };
    let shifted = complex_from_parts(&add_scaled(&laplacian, -shift, &mass)?, &area)?;
    let factor = HermitianCholesky::new(&shifted)?;
    let start = planar_projection(mesh);
    let pencil = Pencil { h: &h, b: &b };
    let outcome = pencil.smallest_nontrivial(&factor, &start, options);

    let mut z = outcome.vector;
    // Rotation: the vertex farthest from the (B-weighted) boundary centroid, which deflation put
    // at the origin, goes to the positive real axis.
    let far = (0..n)
        .max_by(|&p, &q| z[p].norm_sqr().total_cmp(&z[q].norm_sqr()))
        .unwrap_or(0);
    let phase = z.get(far).map_or(Complex64::new(1.0, 0.0), |w| {
        let r = w.norm();
        if r > 0.0 {
            w.conj() / r
        } else {
            Complex64::new(1.0, 0.0)
        }
    });
    for w in &mut z {
        *w *= phase;
    }
    let mut uv: Vec<[f64; 2]> = z.iter().map(|w| [w.re, w.im]).collect();
    let image_area = signed_area(&uv, mesh.triangles());
    let surface: f64 = face_areas(mesh).iter().sum();
    let s = (surface / image_area.abs()).sqrt();
    for p in &mut uv {
        p[0] *= s;
        p[1] *= s;
    }
    check_result(&uv, "scp")?;
    Ok(domain.map(
        uv,
        DiskMethod::Scp,
        SolveInfo {
            factorizations: 1,
            iterations: outcome.iterations,
            converged: outcome.converged,
            residual: outcome.residual,
        },
    ))
}

/// The projection of the mesh onto the plane through its centroid normal to its vector area
/// (`(1/2) sum over faces of (x_j - x_i) x (x_k - x_i)`), as `x + i y` counter-clockwise seen from
/// that normal; the coordinate plane `z = 0` if the vector area vanishes.
fn planar_projection(mesh: &TriMesh) -> Vec<Complex64> {
    let p = mesh.positions();
    let mut normal = [0.0; 3];
    for t in mesh.triangles() {
        let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
        let f = cross(sub(b, a), sub(c, a));
        for d in 0..3 {
            normal[d] += 0.5 * f[d];
        }
    }
    let len = dot(normal, normal).sqrt();
    let normal = if len > 0.0 && len.is_finite() {
        normal.map(|x| x / len)
    } else {
        [0.0, 0.0, 1.0]
    };
    // e1: the coordinate axis least aligned with the normal, made orthogonal to it.
    let axis = (0..3)
        .min_by(|&i, &j| normal[i].abs().total_cmp(&normal[j].abs()))
        .unwrap_or(0);
    let mut e1 = [0.0; 3];
    e1[axis] = 1.0;
    let c = dot(e1, normal);
    let e1 = [
        e1[0] - c * normal[0],
        e1[1] - c * normal[1],
        e1[2] - c * normal[2],
    ];
    let l1 = dot(e1, e1).sqrt();
    let e1 = e1.map(|x| x / l1);
    let e2 = cross(normal, e1);
    let count = p.len().max(1) as f64;
    let mut centroid = [0.0; 3];
    for q in p {
        for d in 0..3 {
            centroid[d] += q[d] / count;
        }
    }
    p.iter()
        .map(|q| {
            let r = sub(*q, centroid);
            Complex64::new(dot(r, e1), dot(r, e2))
        })
        .collect()
}

/// The pencil `(H, B)`, `B` diagonal (`b`).
struct Pencil<'a> {
    h: &'a ComplexSparseMatrix,
    b: &'a [f64],
}

/// How the inverse iteration ended.
struct Eigenvector {
    vector: Vec<Complex64>,
    iterations: usize,
    converged: bool,
    residual: f64,
}

impl Pencil<'_> {
    /// The eigenvector of the smallest eigenvalue of `H z = lambda B z` above the constant map's
    /// 0, by inverse iteration with a block of two vectors, `start` and its square (centered).
    fn smallest_nontrivial(
        &self,
        factor: &HermitianCholesky,
        start: &[Complex64],
        options: &ScpOptions,
    ) -> Eigenvector {
        let n = start.len();
        let norm_h = complex_one_norm(self.h);
        let norm_b = self.b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut block = vec![start.to_vec(), start.iter().map(|z| z * z).collect()];
        self.orthonormalize(&mut block);
        let mut result = Eigenvector {
            vector: block[0].clone(),
            iterations: 0,
            converged: false,
            residual: f64::INFINITY,
        };
        while result.iterations < options.max_iterations {
            result.iterations += 1;
            // W = (H - sigma B)^{-1} B Y, both columns in one solve.
            let mut w: Vec<Complex64> = block
                .iter()
                .flat_map(|y| y.iter().zip(self.b).map(|(z, b)| z * b))
                .collect();
            factor.solve_in_place(&mut w, 2);
            let mut next: Vec<Vec<Complex64>> = w.chunks(n.max(1)).map(<[_]>::to_vec).collect();
            next.resize(2, vec![Complex64::new(0.0, 0.0); n]);
            self.orthonormalize(&mut next);
            // Rayleigh-Ritz on span(W), B-orthonormal: the 2 by 2 Hermitian W^H H W.
            let hw: Vec<Vec<Complex64>> = next.iter().map(|v| complex_mul_vec(self.h, v)).collect();
            let g00 = inner(&next[0], &hw[0]).re;
            let g11 = inner(&next[1], &hw[1]).re;
            let g01 = 0.5 * (inner(&next[0], &hw[1]) + inner(&hw[0], &next[1]));
            let (theta, c) = smallest_eigen_2x2(g00, g11, g01);
            let combine = |v: &[Vec<Complex64>], c: [Complex64; 2]| -> Vec<Complex64> {
                v[0].iter()
                    .zip(&v[1])
                    .map(|(a, b)| a * c[0] + b * c[1])
                    .collect()
            };
            let x = combine(&next, c);
            let hx = combine(&hw, c);
            // The other Ritz vector, orthogonal to x in the 2 by 2 basis.
            let other = combine(&next, [-c[1].conj(), c[0].conj()]);
            let r: f64 = hx
                .iter()
                .zip(&x)
                .zip(self.b)
                .map(|((p, q), b)| (p - q * (theta * b)).norm_sqr())
                .sum::<f64>()
                .sqrt();
            let xnorm = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            let scale = (norm_h + theta.abs() * norm_b) * xnorm;
            result.residual = if scale > 0.0 { r / scale } else { r };
            result.vector = x.clone();
            block = vec![x, other];
            if result.residual <= options.tolerance {
                result.converged = true;
                break;
            }
        }
        result
    }

    /// Removes the constant map from each column (in the `B` inner product) and
    /// `B`-orthonormalizes the block by two passes of Gram-Schmidt; a column that collapses is
    /// replaced by a fixed pseudo-random vector.
    fn orthonormalize(&self, block: &mut [Vec<Complex64>]) {
        let total_b: f64 = self.b.iter().sum();
        for j in 0..block.len() {
            for attempt in 0..3 {
                let before = self.b_norm(&block[j]);
                for _ in 0..2 {
                    let mean: Complex64 = block[j]
                        .iter()
                        .zip(self.b)
                        .map(|(z, b)| z * b)
                        .sum::<Complex64>()
                        / total_b;
                    block[j].iter_mut().for_each(|z| *z -= mean);
                    for i in 0..j {
                        let (done, rest) = block.split_at_mut(j);
                        let c = self.b_inner(&done[i], &rest[0]);
                        for (z, u) in rest[0].iter_mut().zip(&done[i]) {
                            *z -= c * u;
                        }
                    }
                }
                let norm = self.b_norm(&block[j]);
                if norm > 1e-12 * before && norm > 0.0 && norm.is_finite() {
                    block[j].iter_mut().for_each(|z| *z /= norm);
                    break;
                }
                if attempt < 2 {
                    let mut state =
                        0x9e37_79b9_7f4a_7c15u64.wrapping_mul(attempt as u64 + 1 + j as u64);
                    for z in block[j].iter_mut() {
                        state ^= state << 13;
                        state ^= state >> 7;
                        state ^= state << 17;
                        let a = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                        *z = Complex64::new(a, 0.5 - a * a);
                    }
                }
            }
        }
    }

    /// `x^H B y`.
    fn b_inner(&self, x: &[Complex64], y: &[Complex64]) -> Complex64 {
        x.iter()
            .zip(y)
            .zip(self.b)
            .map(|((p, q), b)| p.conj() * q * b)
            .sum()
    }

    fn b_norm(&self, x: &[Complex64]) -> f64 {
        self.b_inner(x, x).re.max(0.0).sqrt()
    }
}

/// `x^H y`.
fn inner(x: &[Complex64], y: &[Complex64]) -> Complex64 {
    x.iter().zip(y).map(|(p, q)| p.conj() * q).sum()
}

/// The smallest eigenvalue of the Hermitian `[[a, c], [conj c, d]]` and a unit eigenvector.
fn smallest_eigen_2x2(a: f64, d: f64, c: Complex64) -> (f64, [Complex64; 2]) {
    let mean = 0.5 * (a + d);
    let radius = (0.25 * (a - d) * (a - d) + c.norm_sqr()).sqrt();
    let lambda = mean - radius;
    // (a - lambda) v0 + c v1 = 0 and conj(c) v0 + (d - lambda) v1 = 0: take the larger of the
    // two null vectors they give.
    let first = [c, Complex64::new(lambda - a, 0.0)];
    let second = [Complex64::new(lambda - d, 0.0), c.conj()];
    let len = |v: &[Complex64; 2]| (v[0].norm_sqr() + v[1].norm_sqr()).sqrt();
    let v = if len(&first) >= len(&second) {
        first
    } else {
        second
    };
    let l = len(&v);
    if l > 0.0 && l.is_finite() {
        (lambda, [v[0] / l, v[1] / l])
    } else if a <= d {
        (lambda, [Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0)])
    } else {
        (lambda, [Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0)])
    }
}

/// Largest column sum of moduli, `|H|_1`.
fn complex_one_norm(h: &ComplexSparseMatrix) -> f64 {
    (0..h.ncols())
        .map(|j| {
            let range = h.symbolic().col_range(j);
            h.val()[range].iter().map(|z| z.norm()).sum::<f64>()
        })
        .fold(0.0, f64::max)
}
