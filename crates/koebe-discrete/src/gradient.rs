//! Per-face gradients of piecewise linear functions, the gradient operator and its adjoint.

use crate::error::DiscreteError;
use crate::laplacian::FaceDefect;
use koebe_linalg::{assemble_par, SparseMatrix};
use koebe_mesh::geometry::{cross, dot, face_areas, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// Gradients of the three hat functions of every face, #F by 3 by 3: `basis[f][c]` is the
/// (constant) gradient on face `f` of the hat function of its corner `c`,
/// `N x e_c / |N|^2` with `N = (x_1 - x_0) x (x_2 - x_0)` and `e_c` the edge opposite `c`
/// oriented counter-clockwise (`e_0 = x_2 - x_1`). It lies in the face plane, is perpendicular to
/// `e_c`, points towards corner `c` and has length `1 / height_c`.
///
/// Fails with [`DiscreteError::DegenerateFace`] or [`DiscreteError::NonFiniteFace`] naming the
/// first face with zero area or non-finite positions.
pub fn gradient_basis(mesh: &TriMesh) -> Result<Vec<[[f64; 3]; 3]>, DiscreteError> {
    (0..mesh.face_count())
        .into_par_iter()
        .map(|f| face_gradient_basis(mesh.triangle_positions(f)).map_err(|e| e.at(f)))
        .collect()
}

/// Per-face gradient of the piecewise linear function with vertex values `u` (#V), #F by 3
/// vectors in the units of `u` per unit length.
///
/// Fails with [`DiscreteError::CountMismatch`] if `u` is not #V long, and as [`gradient_basis`].
pub fn face_gradients(mesh: &TriMesh, u: &[f64]) -> Result<Vec<[f64; 3]>, DiscreteError> {
    check_len("vertex values", mesh.vertex_count(), u.len())?;
    let basis = gradient_basis(mesh)?;
    Ok(mesh
        .triangles()
        .par_iter()
        .zip(basis.par_iter())
        .map(|(t, g)| {
            let mut out = [0.0; 3];
            for c in 0..3 {
                let uc = u[t[c] as usize];
                for d in 0..3 {
                    out[d] += uc * g[c][d];
                }
            }
            out
        })
        .collect())
}

/// The gradient as a sparse matrix `G`, 3#F by #V: row `3 f + d` holds the `d`-th coordinate of
/// the gradient on face `f`, so `G u` stacks [`face_gradients`]. With the face areas `A` (each
/// repeated three times) `G^T diag(A) G` is the cotan Laplacian.
///
/// Fails as [`gradient_basis`].
pub fn gradient_operator(mesh: &TriMesh) -> Result<SparseMatrix, DiscreteError> {
    gradient_entries(mesh, false, |_| 1.0)
}

/// Integrated divergence of a per-face vector field `field` (#F by 3), #V:
/// `(div X)_i = -sum_f A_f grad(phi_i)|_f . X_f`, the weak form, so that
/// `divergence(grad u) = -L u` with `L` the (positive semidefinite) cotan Laplacian.
///
/// Fails with [`DiscreteError::CountMismatch`] if `field` is not #F long, and as
/// [`gradient_basis`].
pub fn divergence(mesh: &TriMesh, field: &[[f64; 3]]) -> Result<Vec<f64>, DiscreteError> {
    check_len("face vectors", mesh.face_count(), field.len())?;
    let basis = gradient_basis(mesh)?;
    let areas = face_areas(mesh);
    let mut div = vec![0.0; mesh.vertex_count()];
    for (f, t) in mesh.triangles().iter().enumerate() {
        for c in 0..3 {
            div[t[c] as usize] -= areas[f] * dot(basis[f][c], field[f]);
        }
    }
    Ok(div)
}

/// The integrated divergence as a sparse matrix, #V by 3#F (columns laid out as the rows of
/// [`gradient_operator`]): `-G^T diag(A)`, so `divergence_operator * gradient_operator = -L`.
///
/// Fails as [`gradient_basis`].
pub fn divergence_operator(mesh: &TriMesh) -> Result<SparseMatrix, DiscreteError> {
    let areas = face_areas(mesh);
    gradient_entries(mesh, true, |f| -areas[f])
}

/// The entries `weight(f) grad(phi_c)|_f` of [`gradient_operator`] (3#F by #V), or of its
/// transpose (#V by 3#F) when `transpose` is set.
fn gradient_entries(
    mesh: &TriMesh,
    transpose: bool,
    weight: impl Fn(usize) -> f64 + Sync,
) -> Result<SparseMatrix, DiscreteError> {
    let basis = gradient_basis(mesh)?;
    let triangles = mesh.triangles();
    let (rows, cols) = (3 * mesh.face_count(), mesh.vertex_count());
    let (rows, cols) = if transpose {
        (cols, rows)
    } else {
        (rows, cols)
    };
    Ok(assemble_par(rows, cols, mesh.face_count(), |f| {
        let t = triangles[f];
        let g = basis[f];
        let w = weight(f);
        let mut out = [(0, 0, 0.0); 9];
        for c in 0..3 {
            for d in 0..3 {
                let (row, col) = (3 * f + d, t[c] as usize);
                let value = w * g[c][d];
                out[3 * c + d] = if transpose {
                    (col, row, value)
                } else {
                    (row, col, value)
                };
            }
        }
        out
    })?)
}

/// Corner gradients of one triangle given by its positions.
fn face_gradient_basis(p: [[f64; 3]; 3]) -> Result<[[f64; 3]; 3], FaceDefect> {
    if p.iter().flatten().any(|x| !x.is_finite()) {
        return Err(FaceDefect::NonFinite);
    }
    let normal = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    let nn = dot(normal, normal);
    if nn.is_nan() || nn <= 0.0 {
        return Err(FaceDefect::Degenerate(0.5 * nn.sqrt()));
    }
    let grad = |c: usize| {
        let e = sub(p[(c + 2) % 3], p[(c + 1) % 3]);
        cross(normal, e).map(|x| x / nn)
    };
    Ok([grad(0), grad(1), grad(2)])
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), DiscreteError> {
    if expected != found {
        return Err(DiscreteError::CountMismatch {
            what,
            expected,
            found,
        });
    }
    Ok(())
}
