//! The Linear Beltrami Solver: the map of a planar triangulation with a prescribed Beltrami
//! coefficient (Lui, Lam, Yau, Gu, "Teichmuller mapping (T-map) and its applications to
//! landmark matching registration", SIAM J. Imaging Sciences 7(1), 2014, section 4; DESIGN
//! section 4).
//!
//! If `f = u + i v` has Beltrami coefficient `mu = rho + i tau`, then `div(A grad u) = 0` and
//! `div(A grad v) = 0` with the symmetric `A = [[a1, a2], [a2, a3]]`,
//! `a1 = ((rho - 1)^2 + tau^2) / (1 - |mu|^2)`, `a2 = -2 tau / (1 - |mu|^2)`,
//! `a3 = ((1 + rho)^2 + tau^2) / (1 - |mu|^2)`; `det A = 1`, so `A` is positive definite for
//! `|mu| < 1`. With `mu` constant per face the weak form is the stiffness matrix
//! `S_ij = sum_f area_f grad phi_i^T A_f grad phi_j` of the hat functions `phi_i`, the same
//! matrix for `u` and `v`; constraints fix values of `u`, of `v` or of both (Dirichlet boundary,
//! landmarks, sides of a rectangle that slide along their lines) and the rest is one
//! [`FixedValueQuadratic`] per distinct set of fixed values. Its pattern is the mesh's vertex
//! adjacency whatever `mu`, so [`BeltramiSolver`] analyses it once and refactors numerically for
//! each new `mu`.
//!
//! A piecewise linear map solves the discrete system for its own per-face `mu` exactly (the
//! discrete curl of a discrete gradient vanishes), which the tests check to round-off.

use crate::beltrami::check_points;
use crate::error::QcError;
use koebe_discrete::assemble_face_blocks;
use koebe_linalg::{Complex64, FixedValueQuadratic, SparseMatrix};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// Values a map must take at some vertices: both coordinates (`fixed`), or only the first
/// (`fixed_u`) or the second (`fixed_v`), the other one being free (natural boundary condition).
/// A vertex may appear in at most one of the three lists, once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapConstraints {
    /// `(vertex, image)`: both coordinates fixed (Dirichlet boundary vertices, landmarks, corners).
    pub fixed: Vec<(u32, [f64; 2])>,
    /// `(vertex, u)`: only the first coordinate fixed (a vertical side of a rectangle).
    pub fixed_u: Vec<(u32, f64)>,
    /// `(vertex, v)`: only the second coordinate fixed (a horizontal side of a rectangle).
    pub fixed_v: Vec<(u32, f64)>,
}

impl MapConstraints {
    /// Every vertex of `vertices` fixed at its image in `images` (same length): a Dirichlet
    /// boundary.
    ///
    /// Fails with [`QcError::CountMismatch`] if the lengths differ.
    pub fn dirichlet(vertices: &[u32], images: &[[f64; 2]]) -> Result<Self, QcError> {
        if vertices.len() != images.len() {
            return Err(QcError::CountMismatch {
                what: "images of the fixed vertices",
                expected: vertices.len(),
                found: images.len(),
            });
        }
        Ok(Self {
            fixed: vertices
                .iter()
                .copied()
                .zip(images.iter().copied())
                .collect(),
            ..Self::default()
        })
    }

    /// The rectangle `[0, width] x [0, height]` as the target of a disk whose boundary loop
    /// (surface on the left) is `boundary`, with `corners` (boundary vertices in loop order) going
    /// to `0`, `width`, `width + i height` and `i height`: corners fixed, the vertices between
    /// them keep the side's line (`v = 0` on the bottom side, `u = width` on the right, `v =
    /// height` on the top, `u = 0` on the left) and slide along it.
    ///
    /// Fails with [`QcError::InvalidConstraint`] naming a corner that is not on the loop, repeats
    /// another or is out of loop order, and with [`QcError::InvalidArgument`] for a size that is
    /// not positive and finite.
    pub fn rectangle(
        boundary: &[u32],
        corners: [u32; 4],
        width: f64,
        height: f64,
    ) -> Result<Self, QcError> {
        if !(width > 0.0 && height > 0.0 && width.is_finite() && height.is_finite()) {
            return Err(QcError::InvalidArgument(format!(
                "rectangle of width {width} and height {height}"
            )));
        }
        let n = boundary.len();
        let mut at = [0usize; 4];
        for (k, &c) in corners.iter().enumerate() {
            at[k] = boundary.iter().position(|&v| v == c).ok_or_else(|| {
                QcError::InvalidConstraint {
                    vertex: c as usize,
                    role: "rectangle corner",
                    reason: "it is not on the boundary loop".into(),
                }
            })?;
        }
        let rel: Vec<usize> = at.iter().map(|&i| (i + n - at[0]) % n).collect();
        for k in 1..4 {
            if rel[k] <= rel[k - 1] {
                return Err(QcError::InvalidConstraint {
                    vertex: corners[k] as usize,
                    role: "rectangle corner",
                    reason: "corners must be distinct and follow the boundary loop (surface on \
                             the left)"
                        .into(),
                });
            }
        }
        let images = [[0.0, 0.0], [width, 0.0], [width, height], [0.0, height]];
        let mut out = Self {
            fixed: corners.iter().copied().zip(images).collect(),
            ..Self::default()
        };
        for side in 0..4 {
            let (start, end) = (at[side], at[(side + 1) % 4]);
            let len = (end + n - start) % n;
            for s in 1..len {
                let v = boundary[(start + s) % n];
                match side {
                    0 => out.fixed_v.push((v, 0.0)),
                    1 => out.fixed_u.push((v, width)),
                    2 => out.fixed_v.push((v, height)),
                    _ => out.fixed_u.push((v, 0.0)),
                }
            }
        }
        Ok(out)
    }

    /// These constraints with landmarks added: each `(vertex, image)` fixed in both coordinates.
    ///
    /// Fails with [`QcError::InvalidConstraint`] for a landmark on a vertex that is already
    /// constrained (a fixed boundary vertex, another landmark).
    pub fn with_landmarks(mut self, landmarks: &[(u32, [f64; 2])]) -> Result<Self, QcError> {
        let mut taken: std::collections::HashSet<u32> = self.fixed.iter().map(|c| c.0).collect();
        taken.extend(self.fixed_u.iter().chain(&self.fixed_v).map(|c| c.0));
        for &(v, p) in landmarks {
            if !taken.insert(v) {
                return Err(QcError::InvalidConstraint {
                    vertex: v as usize,
                    role: "landmark",
                    reason: "the vertex is already constrained (boundary or another landmark)"
                        .into(),
                });
            }
            self.fixed.push((v, p));
        }
        Ok(self)
    }
}

/// The boundary loop (surface on the left) of a planar triangulation that is a topological disk.
///
/// Fails with [`QcError::InvalidArgument`] unless the triangulation has exactly one boundary
/// loop and one component, and as [`TriMesh::from_planar`].
pub fn disk_boundary(points: &[[f64; 2]], triangles: &[[u32; 3]]) -> Result<Vec<u32>, QcError> {
    let mesh = TriMesh::from_planar(points, triangles.to_vec())?;
    let mut topology = Topology::new(&mesh)?;
    if topology.boundary_loops.len() != 1 || topology.components != 1 {
        return Err(QcError::InvalidArgument(format!(
            "a disk (one component, one boundary loop) is needed; this triangulation has {}",
            topology.describe()
        )));
    }
    Ok(topology.boundary_loops.swap_remove(0))
}

/// The Linear Beltrami Solver on one planar triangulation and one set of constraints, keeping
/// the analysis of its matrix across solves (the QC iteration of a Teichmuller map solves
/// hundreds of times with the same pattern).
#[derive(Clone, Debug)]
pub struct BeltramiSolver {
    points: Vec<[f64; 2]>,
    triangles: Vec<[u32; 3]>,
    /// Per face: its area and the gradients of its three hat functions.
    faces: Vec<(f64, [[f64; 2]; 3])>,
    /// `(known vertices, values)` of `u` and, if they differ from `u`'s set, of `v`.
    u_known: (Vec<usize>, Vec<f64>),
    v_known: (Vec<usize>, Vec<f64>),
    /// Whether `u` and `v` have the same known vertices (one factorization, complex solves).
    shared: bool,
    u_problem: Option<FixedValueQuadratic>,
    v_problem: Option<FixedValueQuadratic>,
    solves: usize,
    /// The stiffness matrix of the last solve (its pattern is fixed: the vertex adjacency) and,
    /// per face, where each entry `(t[d], t[c])` of its block sits among the matrix's values
    /// (index `3 c + d`), so each solve scatters the new blocks in place.
    stiffness: SparseMatrix,
    slots: Vec<[usize; 9]>,
}

impl BeltramiSolver {
    /// A solver for maps of the planar triangulation `points` (#V by 2) / `triangles` (#F by 3,
    /// counter-clockwise) under `constraints`. Nothing is factored until the first solve.
    ///
    /// Fails with [`QcError::DegenerateFace`] or [`QcError::VertexOutOfRange`] for a bad
    /// triangulation and with [`QcError::InvalidConstraint`] for a constrained vertex out of
    /// range, listed twice or with a non-finite value.
    pub fn new(
        points: &[[f64; 2]],
        triangles: &[[u32; 3]],
        constraints: &MapConstraints,
    ) -> Result<Self, QcError> {
        check_points(points, triangles)?;
        let n = points.len();
        let mut role = vec![0u8; n];
        let mut mark = |v: u32, bits: u8, finite: bool| -> Result<usize, QcError> {
            let invalid = |reason: &str| QcError::InvalidConstraint {
                vertex: v as usize,
                role: "fixed vertex",
                reason: reason.into(),
            };
            let i = v as usize;
            if i >= n {
                return Err(invalid(&format!("the mesh has {n} vertices")));
            }
            if role[i] != 0 {
                return Err(invalid("it is constrained twice"));
            }
            if !finite {
                return Err(invalid("its prescribed value is not finite"));
            }
            role[i] = bits;
            Ok(i)
        };
        let (mut u_known, mut v_known) = ((Vec::new(), Vec::new()), (Vec::new(), Vec::new()));
        for &(v, p) in &constraints.fixed {
            let i = mark(v, 3, p.iter().all(|x| x.is_finite()))?;
            u_known.0.push(i);
            u_known.1.push(p[0]);
            v_known.0.push(i);
            v_known.1.push(p[1]);
        }
        for &(v, x) in &constraints.fixed_u {
            let i = mark(v, 1, x.is_finite())?;
            u_known.0.push(i);
            u_known.1.push(x);
        }
        for &(v, y) in &constraints.fixed_v {
            let i = mark(v, 2, y.is_finite())?;
            v_known.0.push(i);
            v_known.1.push(y);
        }
        let shared = constraints.fixed_u.is_empty() && constraints.fixed_v.is_empty();
        let faces: Vec<(f64, [[f64; 2]; 3])> = triangles
            .par_iter()
            .map(|t| hat_gradients(points, t))
            .collect();
        let stiffness = assemble_face_blocks(n, triangles, |_| [[1.0; 3]; 3])?;
        let slots = block_slots(&stiffness, triangles);
        Ok(Self {
            points: points.to_vec(),
            triangles: triangles.to_vec(),
            faces,
            u_known,
            v_known,
            shared,
            u_problem: None,
            v_problem: None,
            solves: 0,
            stiffness,
            slots,
        })
    }

    /// The map with Beltrami coefficient `mu` (#F values, `|mu| < 1`) under the constraints: the
    /// image of every vertex, #V by 2. The first call factors; later calls refactor numerically
    /// on the same analysis.
    ///
    /// Fails with [`QcError::CountMismatch`] if `mu` does not have one value per face,
    /// [`QcError::NotBelowOne`] naming a face with `|mu| >= 1` or a non-finite `mu`,
    /// [`QcError::Linalg`] if the constraints leave the system singular (a component without a
    /// fixed value), and [`QcError::NonFiniteSolution`].
    pub fn solve(&mut self, mu: &[Complex64]) -> Result<Vec<[f64; 2]>, QcError> {
        let blocks = self.blocks(mu)?;
        scatter(&blocks, &self.slots, self.stiffness.val_mut());
        let matrix = &self.stiffness;
        let n = self.points.len();
        let zero = vec![0.0; n];
        let uv: Vec<[f64; 2]> = if self.shared {
            let u_problem = refactored(&mut self.u_problem, matrix, &self.u_known.0)?;
            let values: Vec<Complex64> = self
                .u_known
                .1
                .iter()
                .zip(&self.v_known.1)
                .map(|(&x, &y)| Complex64::new(x, y))
                .collect();
            let z = u_problem.solve_complex(&vec![Complex64::new(0.0, 0.0); n], &values)?;
            z.iter().map(|z| [z.re, z.im]).collect()
        } else {
            let u = refactored(&mut self.u_problem, matrix, &self.u_known.0)?
                .solve(&zero, &self.u_known.1)?;
            let v = refactored(&mut self.v_problem, matrix, &self.v_known.0)?
                .solve(&zero, &self.v_known.1)?;
            u.into_iter().zip(v).map(|(x, y)| [x, y]).collect()
        };
        self.solves += 1;
        if let Some(vertex) = uv
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(QcError::NonFiniteSolution { vertex });
        }
        Ok(uv)
    }

    /// The stiffness matrix `sum_f area_f grad phi_i^T A(mu_f) grad phi_j` (#V by #V).
    ///
    /// Fails as [`BeltramiSolver::solve`] for a bad `mu`.
    pub fn matrix(&self, mu: &[Complex64]) -> Result<SparseMatrix, QcError> {
        let mut matrix = self.stiffness.clone();
        scatter(&self.blocks(mu)?, &self.slots, matrix.val_mut());
        Ok(matrix)
    }

    /// The stiffness block of every face for `mu`, after checking `mu`.
    fn blocks(&self, mu: &[Complex64]) -> Result<Vec<[[f64; 3]; 3]>, QcError> {
        if mu.len() != self.triangles.len() {
            return Err(QcError::CountMismatch {
                what: "Beltrami coefficients (one per face)",
                expected: self.triangles.len(),
                found: mu.len(),
            });
        }
        if let Some((face, m)) = mu
            .iter()
            .enumerate()
            .find(|(_, m)| !(m.norm() < 1.0 && m.re.is_finite() && m.im.is_finite()))
        {
            return Err(QcError::NotBelowOne {
                face,
                modulus: m.norm(),
            });
        }
        Ok(self
            .faces
            .par_iter()
            .zip(mu)
            .map(|(&(area, grads), &m)| stiffness_block(area, &grads, m))
            .collect())
    }

    /// Numeric factorizations made so far (one symbolic analysis per distinct set of fixed
    /// values, made by the first solve).
    pub fn factorizations(&self) -> usize {
        self.u_problem.as_ref().map_or(0, |p| p.factorizations())
            + self.v_problem.as_ref().map_or(0, |p| p.factorizations())
    }

    /// Solves made so far.
    pub fn solves(&self) -> usize {
        self.solves
    }

    /// The source points, #V by 2.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The triangles, #F by 3.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Per face of the source: its area.
    pub fn face_areas(&self) -> Vec<f64> {
        self.faces.iter().map(|f| f.0).collect()
    }
}

/// The map of `points` / `triangles` with Beltrami coefficient `mu` under `constraints`, in one
/// call (see [`BeltramiSolver`], which keeps the factorization for repeated solves).
///
/// Fails as [`BeltramiSolver::new`] and [`BeltramiSolver::solve`].
pub fn linear_beltrami_solve(
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
    mu: &[Complex64],
    constraints: &MapConstraints,
) -> Result<Vec<[f64; 2]>, QcError> {
    BeltramiSolver::new(points, triangles, constraints)?.solve(mu)
}

/// The problem in `slot`, built for `matrix` and `known` on first use and refactored after.
fn refactored<'a>(
    slot: &'a mut Option<FixedValueQuadratic>,
    matrix: &SparseMatrix,
    known: &[usize],
) -> Result<&'a FixedValueQuadratic, QcError> {
    match slot {
        Some(problem) => problem.refactor(matrix)?,
        None => *slot = Some(FixedValueQuadratic::new(matrix, known)?),
    }
    slot.as_ref()
        .ok_or_else(|| QcError::InvalidArgument("no factorization".into()))
}

/// The matrix values of the face `blocks` summed into `values` through `slots` (see
/// [`block_slots`]).
fn scatter(blocks: &[[[f64; 3]; 3]], slots: &[[usize; 9]], values: &mut [f64]) {
    values.fill(0.0);
    for (k, slots) in blocks.iter().zip(slots) {
        for c in 0..3 {
            for d in 0..3 {
                values[slots[3 * c + d]] += k[d][c];
            }
        }
    }
}

/// Per triangle, the positions among `matrix`'s values (compressed columns, sorted rows) of the
/// entries `(t[d], t[c])`, at index `3 c + d`.
fn block_slots(matrix: &SparseMatrix, triangles: &[[u32; 3]]) -> Vec<[usize; 9]> {
    let symbolic = matrix.symbolic();
    let (col_ptr, row_idx) = (symbolic.col_ptr(), symbolic.row_idx());
    triangles
        .iter()
        .map(|t| {
            let mut slots = [0; 9];
            for c in 0..3 {
                let column = t[c] as usize;
                let start = col_ptr[column];
                let rows = &row_idx[start..col_ptr[column + 1]];
                for d in 0..3 {
                    // Every corner pair of a face is in the pattern the faces were assembled into.
                    let at = rows.binary_search(&(t[d] as usize)).unwrap_or_default();
                    slots[3 * c + d] = start + at;
                }
            }
            slots
        })
        .collect()
}

/// Area and hat-function gradients of triangle `t`: `grad phi_i = perp(p_{i+2} - p_{i+1}) / (2
/// area)`, `perp(x, y) = (-y, x)`.
fn hat_gradients(points: &[[f64; 2]], t: &[u32; 3]) -> (f64, [[f64; 2]; 3]) {
    let p = t.map(|v| points[v as usize]);
    let area = 0.5
        * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
    let grads = [0, 1, 2].map(|i| {
        let (a, b) = (p[(i + 1) % 3], p[(i + 2) % 3]);
        [-(b[1] - a[1]) / (2.0 * area), (b[0] - a[0]) / (2.0 * area)]
    });
    (area, grads)
}

/// `area grad phi_i^T A(mu) grad phi_j` for the face's three hat functions.
fn stiffness_block(area: f64, grads: &[[f64; 2]; 3], mu: Complex64) -> [[f64; 3]; 3] {
    let (rho, tau) = (mu.re, mu.im);
    let d = 1.0 - mu.norm_sqr();
    let a1 = ((rho - 1.0).powi(2) + tau * tau) / d;
    let a2 = -2.0 * tau / d;
    let a3 = ((rho + 1.0).powi(2) + tau * tau) / d;
    let mut k = [[0.0; 3]; 3];
    for i in 0..3 {
        let ag = [
            a1 * grads[i][0] + a2 * grads[i][1],
            a2 * grads[i][0] + a3 * grads[i][1],
        ];
        for j in 0..3 {
            k[i][j] = area * (ag[0] * grads[j][0] + ag[1] * grads[j][1]);
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beltrami::{apply, beltrami_coefficient};
    use koebe_testdata::unit_square_grid;

    fn dirichlet(
        points: &[[f64; 2]],
        triangles: &[[u32; 3]],
        target: &[[f64; 2]],
    ) -> MapConstraints {
        let boundary = disk_boundary(points, triangles).unwrap();
        let images: Vec<[f64; 2]> = boundary.iter().map(|&v| target[v as usize]).collect();
        MapConstraints::dirichlet(&boundary, &images).unwrap()
    }

    fn max_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(0.0, f64::max)
    }

    #[test]
    fn stiffness_scattered_in_place_matches_a_fresh_assembly() {
        let (points, triangles) = unit_square_grid(6);
        let constraints = dirichlet(&points, &triangles, &points);
        let mut solver = BeltramiSolver::new(&points, &triangles, &constraints).unwrap();
        for round in 0..2 {
            let mu: Vec<Complex64> = (0..triangles.len())
                .map(|f| Complex64::from_polar(0.05 * (f % 7) as f64, (f + round) as f64))
                .collect();
            solver.solve(&mu).unwrap();
            let fresh = assemble_face_blocks(points.len(), &triangles, |f| {
                let (area, grads) = hat_gradients(&points, &triangles[f]);
                stiffness_block(area, &grads, mu[f])
            })
            .unwrap();
            let kept = solver.matrix(&mu).unwrap();
            let dense = |m: &SparseMatrix| m.to_dense();
            let (a, b) = (dense(&fresh), dense(&kept));
            for i in 0..points.len() {
                for j in 0..points.len() {
                    assert!(
                        (a[(i, j)] - b[(i, j)]).abs() < 1e-13,
                        "({i}, {j}) round {round}"
                    );
                }
            }
        }
    }

    #[test]
    fn reproduces_a_map_from_its_own_mu() {
        // A nonlinear quasiconformal map of the square; its per-face mu and boundary values give
        // it back to round-off.
        let (points, triangles) = unit_square_grid(24);
        let target = apply(&points, |z| {
            z + 0.15 * z * z.conj() + Complex64::new(0.1, 0.05) * z.conj() * z.conj()
        });
        let mu = beltrami_coefficient(&points, &triangles, &target).unwrap();
        assert!(mu.iter().any(|m| m.norm() > 0.1) && mu.iter().all(|m| m.norm() < 1.0));
        let constraints = dirichlet(&points, &triangles, &target);
        let mut solver = BeltramiSolver::new(&points, &triangles, &constraints).unwrap();
        let uv = solver.solve(&mu).unwrap();
        assert!(
            max_distance(&uv, &target) < 1e-9,
            "{}",
            max_distance(&uv, &target)
        );
        // Again with a second map: the analysis is reused, the numeric factorization redone.
        let second = apply(&points, |z| z + 0.2 * z.conj() * z);
        let constraints2 = dirichlet(&points, &triangles, &second);
        let mut solver2 = BeltramiSolver::new(&points, &triangles, &constraints2).unwrap();
        let mu2 = beltrami_coefficient(&points, &triangles, &second).unwrap();
        solver2
            .solve(&vec![Complex64::new(0.0, 0.0); mu2.len()])
            .unwrap();
        let uv2 = solver2.solve(&mu2).unwrap();
        assert_eq!(solver2.factorizations(), 2);
        assert!(max_distance(&uv2, &second) < 1e-9);
    }

    #[test]
    fn affine_map_is_recovered_with_corner_landmarks_only_on_a_sliding_rectangle() {
        // z + a zbar with real a maps the unit square onto the rectangle [0, 1 + a] x [0, 1 - a];
        // prescribing mu = a and only the rectangle (sides sliding) recovers it exactly.
        let (points, triangles) = unit_square_grid(10);
        let a = 0.3;
        let boundary = disk_boundary(&points, &triangles).unwrap();
        let corners = [0, 10, 120, 110];
        let constraints = MapConstraints::rectangle(&boundary, corners, 1.0 + a, 1.0 - a).unwrap();
        assert_eq!(constraints.fixed.len(), 4);
        assert_eq!(constraints.fixed_u.len() + constraints.fixed_v.len(), 36);
        let mu = vec![Complex64::new(a, 0.0); triangles.len()];
        let uv = linear_beltrami_solve(&points, &triangles, &mu, &constraints).unwrap();
        let expected = apply(&points, |z| z + a * z.conj());
        assert!(max_distance(&uv, &expected) < 1e-12);
        let measured = beltrami_coefficient(&points, &triangles, &uv).unwrap();
        assert!(measured.iter().all(|m| (m - a).norm() < 1e-12));
    }

    #[test]
    fn bad_constraints_and_mu_are_refused() {
        let (points, triangles) = unit_square_grid(3);
        let boundary = disk_boundary(&points, &triangles).unwrap();
        assert!(matches!(
            MapConstraints::rectangle(&boundary, [0, 12, 3, 15], 1.0, 1.0),
            Err(QcError::InvalidConstraint { vertex: 3, .. })
        ));
        assert!(matches!(
            MapConstraints::rectangle(&boundary, [0, 3, 15, 5], 1.0, 1.0),
            Err(QcError::InvalidConstraint { vertex: 5, .. })
        ));
        let c = MapConstraints::dirichlet(&boundary, &vec![[0.0, 0.0]; boundary.len()]).unwrap();
        assert!(matches!(
            c.clone().with_landmarks(&[(0, [1.0, 1.0])]),
            Err(QcError::InvalidConstraint { vertex: 0, .. })
        ));
        let with_far = MapConstraints {
            fixed: vec![(99, [0.0, 0.0])],
            ..MapConstraints::default()
        };
        assert!(BeltramiSolver::new(&points, &triangles, &with_far).is_err());
        let mut solver = BeltramiSolver::new(&points, &triangles, &c).unwrap();
        let mut mu = vec![Complex64::new(0.0, 0.0); triangles.len()];
        mu[4] = Complex64::new(0.6, 0.8);
        assert!(matches!(
            solver.solve(&mu),
            Err(QcError::NotBelowOne { face: 4, .. })
        ));
        assert!(matches!(
            solver.solve(&mu[1..]),
            Err(QcError::CountMismatch { .. })
        ));
    }
}
