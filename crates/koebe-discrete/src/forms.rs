//! Discrete 1-forms on the edges of a triangle mesh: closed forms dual to a homology basis,
//! their harmonic projection, the conjugate (Hodge star) of harmonic forms, holomorphic bases, and
//! integration over a surface cut open to a disk (Gu and Yau 2003, "Global conformal surface
//! parameterization", sections 3-4; DESIGN section 4).
//!
//! A 1-form is one value per edge (#E, the [`HalfedgeMesh`] numbering), the integral along the
//! edge in its orientation (from the tail to the head of its first halfedge); along a halfedge
//! the value is signed by [`crate::homology::is_forward`]. Closed means the three signed values
//! of every face sum to zero (`d omega = 0`); co-closed means `delta omega = d^T W omega = 0` at
//! every vertex, `W` the cotan weights `w_e = (cot a_e + cot b_e) / 2` (the discrete Hodge star
//! on edges). On each face a closed form is the differential of a linear function, so the wedge
//! product of two closed forms integrates exactly over a face `[a, b, c]` (counter-clockwise):
//! `int_f omega ^ eta = (omega_ca eta_ab - omega_ab eta_ca) / 2`.

use crate::homology::{is_forward, CutMesh, HomologyBasis};
use crate::{try_cotan_laplacian, DiscreteError};
use koebe_linalg::{submatrix, Cholesky, LinalgError};
use koebe_mesh::connectivity::{Halfedge, HalfedgeMesh, NONE};
use koebe_mesh::{MeshError, TriMesh};
use std::collections::VecDeque;
use thiserror::Error;

/// What went wrong while building or using 1-forms.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FormError {
    /// The mesh connectivity or topology is not usable (non-manifold, disconnected, ...).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A face whose cotangent weights are undefined.
    #[error(transparent)]
    Discrete(#[from] DiscreteError),
    /// The Laplacian could not be factored.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// An array whose length does not fit the mesh.
    #[error("expected {expected} {what}, found {found}")]
    CountMismatch {
        /// What the array holds.
        what: &'static str,
        /// The length the mesh requires.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// The wedge-product system of the conjugate forms is singular (the forms are not
    /// independent, or the mesh is degenerate).
    #[error("the wedge-product matrix of {count} harmonic forms is singular (pivot {pivot:e})")]
    SingularWedge {
        /// Number of forms.
        count: usize,
        /// The smallest pivot met.
        pivot: f64,
    },
    /// A value that came out NaN or infinite.
    #[error("{what}: non-finite value at {element} {index}")]
    NonFinite {
        /// What was computed.
        what: &'static str,
        /// "vertex", "edge".
        element: &'static str,
        /// Index of the element.
        index: usize,
    },
}

/// The value of the 1-form `form` (#E) along halfedge `h` (0 for an edge beyond the end of a
/// short `form`).
pub fn halfedge_value(he: &HalfedgeMesh, form: &[f64], h: Halfedge) -> f64 {
    let x = form.get(he.edge(h).index()).copied().unwrap_or(0.0);
    if is_forward(he, h) {
        x
    } else {
        -x
    }
}

/// Cotan weight of every edge, #E: `w_e = (cot a_e + cot b_e) / 2` with `a_e, b_e` the angles
/// opposite `e` (one term on a boundary edge). Fails with [`DiscreteError::DegenerateFace`] or
/// [`DiscreteError::NonFiniteFace`] naming the face at fault.
pub fn edge_cotan_weights(mesh: &TriMesh, he: &HalfedgeMesh) -> Result<Vec<f64>, FormError> {
    Ok(edge_weights_of(he, &crate::face_cotangents(mesh)?))
}

/// The edge cotan weights (as [`edge_cotan_weights`]) from per-face corner cotangents.
fn edge_weights_of(he: &HalfedgeMesh, cot: &[[f64; 3]]) -> Vec<f64> {
    let mut w = vec![0.0; he.edge_count()];
    for (f, c) in cot.iter().enumerate() {
        for (k, &ck) in c.iter().enumerate() {
            w[he.edge(he.face_halfedge(f, k)).index()] += 0.5 * ck;
        }
    }
    w
}

/// The exterior derivative `d f` (#E) of vertex values `f` (#V): `f[head] - f[tail]` per edge
/// (a vertex beyond the end of a short `f` reads as 0).
pub fn exterior_derivative(he: &HalfedgeMesh, f: &[f64]) -> Vec<f64> {
    let at = |v: u32| f.get(v as usize).copied().unwrap_or(0.0);
    he.edge_halfedge_array()
        .iter()
        .map(|&[h, _]| {
            let h = Halfedge(h);
            at(he.head(h)) - at(he.vertex(h))
        })
        .collect()
}

/// The codifferential `d^T W omega` (#V) of `form` under edge weights `weights` (both #E):
/// the discrete divergence of the form, zero at every vertex for a co-closed form. Edges beyond
/// the end of a short `weights` or `form` are skipped.
pub fn codifferential(he: &HalfedgeMesh, weights: &[f64], form: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; he.vertex_count()];
    for ((&[h, _], w), x) in he.edge_halfedge_array().iter().zip(weights).zip(form) {
        let h = Halfedge(h);
        let y = w * x;
        out[he.head(h) as usize] += y;
        out[he.vertex(h) as usize] -= y;
    }
    out
}

/// Closed 1-forms dual to the generators of a tree-cotree `basis`: form `i` is 1 on generator
/// edge `i`, 0 on the other generator edges and on the primal tree, and its values on the cotree
/// edges are fixed face by face, from the leaves of the dual tree to its root, so that it is
/// closed. So the integral of form `i` along generator loop `j` is exactly `delta_ij` (Gu and
/// Yau 2003, section 3.2). Returns one form (#E) per generator.
///
/// Fails with [`FormError::CountMismatch`] if `basis` was built for another mesh.
pub fn closed_forms_dual(
    he: &HalfedgeMesh,
    basis: &HomologyBasis,
) -> Result<Vec<Vec<f64>>, FormError> {
    if basis.edge_role.len() != he.edge_count() {
        return Err(FormError::CountMismatch {
            what: "edge roles of the homology basis",
            expected: he.edge_count(),
            found: basis.edge_role.len(),
        });
    }
    if basis.face_parent_edge.len() != he.face_count() {
        return Err(FormError::CountMismatch {
            what: "dual tree parents",
            expected: he.face_count(),
            found: basis.face_parent_edge.len(),
        });
    }
    let mut forms = Vec::with_capacity(basis.generator_edges.len());
    for &g in &basis.generator_edges {
        let mut form = vec![0.0; he.edge_count()];
        form[g as usize] = 1.0;
        for &f in basis.dual_order.iter().rev() {
            let f = f as usize;
            let p = basis.face_parent_edge[f];
            if p == NONE {
                continue;
            }
            let mut rest = 0.0;
            let mut parent_sign = 0.0;
            for c in 0..3 {
                let h = he.face_halfedge(f, c);
                if he.edge(h).0 == p {
                    parent_sign = if is_forward(he, h) { 1.0 } else { -1.0 };
                } else {
                    rest += halfedge_value(he, &form, h);
                }
            }
            form[p as usize] = -rest * parent_sign;
        }
        forms.push(form);
    }
    Ok(forms)
}

/// A harmonic 1-form and how well it satisfies its equations.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicForm {
    /// The form, #E.
    pub form: Vec<f64>,
    /// `max_f |d omega|_f / max_e |omega_e|`: relative failure to be closed.
    pub closedness_residual: f64,
    /// `max_v |d^T W omega|_v / max_e |w_e omega_e|`: relative failure to be co-closed.
    pub coclosedness_residual: f64,
}

/// Harmonic projection of closed 1-forms: `omega_h = omega + d f` with `d^T W (omega + d f) = 0`,
/// i.e. `L f = -d^T W omega` for the cotan Laplacian `L = d^T W d` (Gu and Yau 2003, section
/// 3.3). On a surface with boundary this is the natural (Neumann) condition, so `omega_h` is
/// tangential to the boundary. The Laplacian is factored once, with one vertex pinned, and every
/// projection reuses it.
#[derive(Clone, Debug)]
pub struct HarmonicProjector {
    he: HalfedgeMesh,
    weights: Vec<f64>,
    /// Position of each vertex in the reduced system, `NONE` for the pinned vertex and vertices
    /// no face uses.
    slot: Vec<u32>,
    free: Vec<usize>,
    cholesky: Cholesky,
}

impl HarmonicProjector {
    /// Factors the cotan Laplacian of `mesh` (connectivity `he`) with the first vertex of face 0
    /// pinned.
    ///
    /// Fails with [`DiscreteError::DegenerateFace`] naming a zero-area face, with
    /// [`FormError::Linalg`] if the reduced Laplacian is not positive definite (a disconnected
    /// mesh), and with [`MeshError::Topology`] for a mesh with no face.
    pub fn new(mesh: &TriMesh, he: &HalfedgeMesh) -> Result<Self, FormError> {
        Self::with_metric(mesh, he, None)
    }

    /// [`HarmonicProjector::new`] in the metric `lengths` (per face, the length of the edge
    /// opposite each corner, as [`crate::mollify::Mollified::lengths`]) when given, else in the
    /// mesh's own. Fails as `new`, and with [`DiscreteError::CountMismatch`] for lengths that
    /// are not #F long.
    pub fn with_metric(
        mesh: &TriMesh,
        he: &HalfedgeMesh,
        lengths: Option<&[[f64; 3]]>,
    ) -> Result<Self, FormError> {
        if he.face_count() == 0 {
            return Err(
                MeshError::Topology("harmonic projection needs at least one face".into()).into(),
            );
        }
        let (weights, laplacian) = match lengths {
            None => (edge_cotan_weights(mesh, he)?, try_cotan_laplacian(mesh)?),
            Some(lengths) => {
                let cot =
                    crate::laplacian::face_cotangents_from_lengths_all(lengths, mesh.face_count())?;
                let laplacian = crate::try_cotan_laplacian_from_lengths(
                    mesh.vertex_count(),
                    mesh.triangles(),
                    lengths,
                )?;
                (edge_weights_of(he, &cot), laplacian)
            }
        };
        let pinned = he.triangles()[0][0] as usize;
        let mut slot = vec![NONE; he.vertex_count()];
        let mut free = Vec::with_capacity(he.vertex_count());
        for (v, s) in slot.iter_mut().enumerate() {
            if v != pinned && he.vertex_halfedge(v).is_some() {
                *s = free.len() as u32;
                free.push(v);
            }
        }
        let reduced = submatrix(&laplacian, &free, &free);
        let cholesky = Cholesky::new(&reduced)?;
        Ok(Self {
            he: he.clone(),
            weights,
            slot,
            free,
            cholesky,
        })
    }

    /// The cotan weights of the edges, #E.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The harmonic representative `omega + d f` of the cohomology class of `form` (#E).
    ///
    /// Fails with [`FormError::CountMismatch`] for a form of the wrong length and with
    /// [`FormError::NonFinite`] if the solve produced a NaN.
    pub fn project(&self, form: &[f64]) -> Result<HarmonicForm, FormError> {
        let he = &self.he;
        if form.len() != he.edge_count() {
            return Err(FormError::CountMismatch {
                what: "edge values of the 1-form",
                expected: he.edge_count(),
                found: form.len(),
            });
        }
        let div = codifferential(he, &self.weights, form);
        let rhs: Vec<f64> = self.free.iter().map(|&v| -div[v]).collect();
        let x = self.cholesky.solve(&rhs);
        let mut f = vec![0.0; he.vertex_count()];
        for (v, &s) in self.slot.iter().enumerate() {
            if s != NONE {
                f[v] = x[s as usize];
            }
        }
        if let Some(v) = f.iter().position(|x| !x.is_finite()) {
            return Err(FormError::NonFinite {
                what: "harmonic projection",
                element: "vertex",
                index: v,
            });
        }
        let df = exterior_derivative(he, &f);
        let out: Vec<f64> = form.iter().zip(&df).map(|(a, b)| a + b).collect();
        Ok(HarmonicForm {
            closedness_residual: closedness_residual(he, &out),
            coclosedness_residual: coclosedness_residual(he, &self.weights, &out),
            form: out,
        })
    }
}

/// `max_f |sum of the signed values on f| / max_e |form_e|` (0 for a closed form).
pub fn closedness_residual(he: &HalfedgeMesh, form: &[f64]) -> f64 {
    let scale = form.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = (0..he.face_count())
        .map(|f| {
            (0..3)
                .map(|c| halfedge_value(he, form, he.face_halfedge(f, c)))
                .sum::<f64>()
                .abs()
        })
        .fold(0.0f64, f64::max);
    if scale > 0.0 {
        worst / scale
    } else {
        worst
    }
}

/// `max_v |d^T W form|_v / max_e |w_e form_e|` (0 for a co-closed form).
pub fn coclosedness_residual(he: &HalfedgeMesh, weights: &[f64], form: &[f64]) -> f64 {
    let scale = form
        .iter()
        .zip(weights)
        .fold(0.0f64, |m, (x, w)| m.max((x * w).abs()));
    let worst = codifferential(he, weights, form)
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    if scale > 0.0 {
        worst / scale
    } else {
        worst
    }
}

/// `int_M a ^ b` for closed forms `a`, `b` (#E each; missing entries read as 0), summed face by
/// face with the exact per-face formula of the module documentation.
pub fn wedge_integral(he: &HalfedgeMesh, a: &[f64], b: &[f64]) -> f64 {
    (0..he.face_count())
        .map(|f| {
            // Halfedge 3f+2 runs from corner 0 to 1 ("ab"), 3f+1 from corner 2 to 0 ("ca").
            let ab = he.face_halfedge(f, 2);
            let ca = he.face_halfedge(f, 1);
            0.5 * (halfedge_value(he, a, ca) * halfedge_value(he, b, ab)
                - halfedge_value(he, a, ab) * halfedge_value(he, b, ca))
        })
        .sum()
}

/// The `L^2` inner product `int_M <a, b> dA = sum_e w_e a_e b_e` of closed forms (exact for the
/// piecewise-linear differentials they are on each face).
pub fn inner_product(weights: &[f64], a: &[f64], b: &[f64]) -> f64 {
    weights
        .iter()
        .zip(a.iter().zip(b))
        .map(|(w, (x, y))| w * x * y)
        .sum()
}

/// Coefficients `lambda` with `*omega_i = sum_j lambda[i][j] omega_j` for harmonic forms
/// `forms` spanning the harmonic space (`2 g` forms on a closed genus-`g` surface): pairing with
/// `omega_k` by the wedge product gives `<omega_k, omega_i> = sum_j lambda[i][j]
/// int omega_k ^ omega_j` (Gu and Yau 2003, section 3.4), a `k x k` system solved by Gaussian
/// elimination (its size is the number of forms, not the mesh size). The star is the rotation by
/// +90 degrees in the surface's orientation, so `omega + i *omega` is holomorphic.
///
/// Fails with [`FormError::SingularWedge`] if the wedge matrix is singular.
pub fn conjugate_coefficients(
    he: &HalfedgeMesh,
    weights: &[f64],
    forms: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, FormError> {
    let k = forms.len();
    let wedge: Vec<Vec<f64>> = forms
        .iter()
        .map(|a| forms.iter().map(|b| wedge_integral(he, a, b)).collect())
        .collect();
    let gram: Vec<Vec<f64>> = forms
        .iter()
        .map(|a| forms.iter().map(|b| inner_product(weights, a, b)).collect())
        .collect();
    let mut lambda = Vec::with_capacity(k);
    for i in 0..k {
        let rhs: Vec<f64> = gram.iter().map(|row| row[i]).collect();
        lambda.push(solve_dense(&wedge, &rhs)?);
    }
    Ok(lambda)
}

/// Gaussian elimination with partial pivoting for a small dense system.
fn solve_dense(a: &[Vec<f64>], b: &[f64]) -> Result<Vec<f64>, FormError> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(row, &r)| {
            let mut row = row.clone();
            row.push(r);
            row
        })
        .collect();
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |s, x| s.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))
            .unwrap_or(col);
        if m[piv][col].abs() <= 1e-12 * scale {
            return Err(FormError::SingularWedge {
                count: n,
                pivot: m[piv][col].abs(),
            });
        }
        m.swap(col, piv);
        for r in col + 1..n {
            let factor = m[r][col] / m[col][col];
            let pivot_row = m[col].clone();
            for (x, p) in m[r].iter_mut().zip(&pivot_row).skip(col) {
                *x -= factor * p;
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|c| m[r][c] * x[c]).sum();
        x[r] = (m[r][n] - s) / m[r][r];
    }
    Ok(x)
}

/// The harmonic 1-forms dual to the generators of `basis`: the closed forms of
/// [`closed_forms_dual`] projected by `projector` (one solve of its factored Laplacian per form),
/// with the largest closedness and co-closedness residual of the projections. `each(k, count)` is
/// called after the `k`-th of `count` projections (progress reports).
///
/// Fails like [`closed_forms_dual`] and [`HarmonicProjector::project`].
pub fn harmonic_forms_dual(
    he: &HalfedgeMesh,
    basis: &HomologyBasis,
    projector: &HarmonicProjector,
    mut each: impl FnMut(usize, usize),
) -> Result<(Vec<Vec<f64>>, f64), FormError> {
    let closed = closed_forms_dual(he, basis)?;
    let mut forms = Vec::with_capacity(closed.len());
    let mut residual = 0.0f64;
    for w in &closed {
        let h = projector.project(w)?;
        residual = residual
            .max(h.closedness_residual)
            .max(h.coclosedness_residual);
        forms.push(h.form);
        each(forms.len(), closed.len());
    }
    Ok((forms, residual))
}

/// A basis of holomorphic 1-forms `omega_i + i *omega_i` of a closed surface.
#[derive(Clone, Debug, PartialEq)]
pub struct HolomorphicBasis {
    /// Real parts: the harmonic forms dual to the homology generators, each #E.
    pub real: Vec<Vec<f64>>,
    /// Imaginary parts: the conjugates `*omega_i = sum_j star[i][j] omega_j`, each #E.
    pub imaginary: Vec<Vec<f64>>,
    /// The conjugation coefficients of [`conjugate_coefficients`].
    pub star: Vec<Vec<f64>>,
    /// Largest closedness and co-closedness residuals of the harmonic forms.
    pub residual: f64,
}

/// Holomorphic basis of a closed surface from its homology `basis`: closed forms dual to the
/// generators ([`closed_forms_dual`]), their harmonic projections (one factorization of the
/// Laplacian in `projector`, one solve per form), and their conjugates
/// ([`conjugate_coefficients`]).
///
/// Fails like those functions.
pub fn holomorphic_basis(
    he: &HalfedgeMesh,
    basis: &HomologyBasis,
    projector: &HarmonicProjector,
) -> Result<HolomorphicBasis, FormError> {
    let (real, residual) = harmonic_forms_dual(he, basis, projector, |_, _| {})?;
    let star = conjugate_coefficients(he, projector.weights(), &real)?;
    let imaginary = star
        .iter()
        .map(|row| {
            (0..he.edge_count())
                .map(|e| row.iter().zip(&real).map(|(c, w)| c * w[e]).sum())
                .collect()
        })
        .collect();
    Ok(HolomorphicBasis {
        real,
        imaginary,
        star,
        residual,
    })
}

/// Integrates the closed 1-form `form` (#E of the original mesh, connectivity `he`) over the
/// cut mesh `cut` (a topological disk): the value at each cut-mesh vertex is the integral from
/// the first vertex of face 0 (value 0) along a breadth-first spanning tree of the faces that
/// crosses only uncut edges. For a closed form on a disk the result does not depend on the tree.
/// Returns one value per vertex of `cut.mesh` (0 at vertices no face uses).
///
/// Fails with [`FormError::CountMismatch`] if `form` or `cut` do not fit `he`.
pub fn integrate_on_cut(
    cut: &CutMesh,
    he: &HalfedgeMesh,
    form: &[f64],
) -> Result<Vec<f64>, FormError> {
    if form.len() != he.edge_count() {
        return Err(FormError::CountMismatch {
            what: "edge values of the 1-form",
            expected: he.edge_count(),
            found: form.len(),
        });
    }
    if cut.mesh.face_count() != he.face_count() || cut.is_cut_edge.len() != he.edge_count() {
        return Err(FormError::CountMismatch {
            what: "faces of the cut mesh",
            expected: he.face_count(),
            found: cut.mesh.face_count(),
        });
    }
    let tris = cut.mesh.triangles();
    let mut value = vec![f64::NAN; cut.mesh.vertex_count()];
    let mut seen = vec![false; he.face_count()];
    let mut queue = VecDeque::new();
    if !tris.is_empty() {
        value[tris[0][0] as usize] = 0.0;
        seen[0] = true;
        queue.push_back(0usize);
    }
    while let Some(f) = queue.pop_front() {
        let t = tris[f];
        // Start from an assigned corner and go around the face: corner k to k + 1 runs along
        // the halfedge opposite corner k + 2.
        let start = (0..3)
            .find(|&k| !value[t[k] as usize].is_nan())
            .unwrap_or(0);
        for s in 0..2 {
            let k = (start + s) % 3;
            let next = (k + 1) % 3;
            if value[t[next] as usize].is_nan() {
                let h = he.face_halfedge(f, (k + 2) % 3);
                value[t[next] as usize] = value[t[k] as usize] + halfedge_value(he, form, h);
            }
        }
        for c in 0..3 {
            let h = he.face_halfedge(f, c);
            if let Some(g) = he.twin(h) {
                if !cut.is_cut_edge[he.edge(h).index()] && !seen[g.face()] {
                    seen[g.face()] = true;
                    queue.push_back(g.face());
                }
            }
        }
    }
    for x in value.iter_mut() {
        if x.is_nan() {
            *x = 0.0;
        }
    }
    Ok(value)
}
