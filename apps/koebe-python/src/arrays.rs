//! numpy arrays in and out.
//!
//! In: the Python half hands over C-contiguous `float64` vertex arrays and `int64` index arrays
//! (converted once from whatever dtype and order the caller had); this module checks shapes, index
//! ranges and finiteness, naming the row at fault, and copies them into the library's types.
//! Out: the library's `Vec<[f64; K]>` become `(n, K)` arrays without a copy.

use crate::errors::Failure;
use koebe_mesh::TriMesh;
use numpy::ndarray::Array2;
use numpy::prelude::*;
use numpy::{PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

/// The elements of an `(n, K)` C-contiguous array, row after row, or a bad-input failure naming
/// `what` and the shape found.
fn flat<'a, T: numpy::Element, const K: usize>(
    array: &'a PyReadonlyArray2<'_, T>,
    what: &str,
) -> Result<&'a [T], Failure> {
    let shape = array.shape();
    if shape.len() != 2 || shape[1] != K {
        return Err(Failure::bad_input(format!(
            "{what} must have shape (n, {K}); got {shape:?}"
        )));
    }
    array
        .as_slice()
        .map_err(|_| Failure::bad_input(format!("{what} must be C-contiguous")))
}

/// The rows of an `(n, K)` array as `[T; K]`, or a bad-input failure naming `what` and the shape
/// found.
pub fn rows<T: numpy::Element + Copy + Default, const K: usize>(
    array: &PyReadonlyArray2<'_, T>,
    what: &str,
) -> Result<Vec<[T; K]>, Failure> {
    Ok(flat::<T, K>(array, what)?
        .chunks_exact(K)
        .map(|c| {
            let mut row = [T::default(); K];
            row.copy_from_slice(c);
            row
        })
        .collect())
}

/// The values of a 1-D array (the Python half makes it contiguous), or a bad-input failure naming
/// `what`.
pub fn values<'a, T: numpy::Element>(
    array: &'a PyReadonlyArray1<'_, T>,
    what: &str,
) -> Result<&'a [T], Failure> {
    array
        .as_slice()
        .map_err(|_| Failure::bad_input(format!("{what} must be contiguous")))
}

/// Vertex positions `(n, 3)`; with `require_finite`, every coordinate must be finite (the maps
/// need it; `info` and `repair` report such vertices instead).
pub fn vertices(
    v: &PyReadonlyArray2<'_, f64>,
    require_finite: bool,
) -> Result<Vec<[f64; 3]>, Failure> {
    let positions: Vec<[f64; 3]> = rows(v, "V")?;
    if require_finite {
        finite(&positions, "V")?;
    }
    Ok(positions)
}

/// Fails naming the first row of `points` with a NaN or infinite coordinate.
pub fn finite<const K: usize>(points: &[[f64; K]], what: &str) -> Result<(), Failure> {
    match points.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
        Some(vertex) => Err(Failure::bad_input(format!(
            "{what}: {}",
            koebe_conformal::ConformalError::NonFiniteVertex { vertex }
        ))),
        None => Ok(()),
    }
}

/// Triangles `(m, 3)` of 0-based vertex indices below `vertex_count`, checked and narrowed to
/// the library's `u32` in one pass over the caller's array.
pub fn triangles(
    f: &PyReadonlyArray2<'_, i64>,
    vertex_count: usize,
) -> Result<Vec<[u32; 3]>, Failure> {
    let indices = flat::<i64, 3>(f, "F")?;
    let n = vertex_count as u64;
    let mut out = Vec::with_capacity(indices.len() / 3);
    for (face, t) in indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [t[0], t[1], t[2]];
        // A negative index is a huge u64: one comparison per corner finds both faults.
        if (a as u64) >= n || (b as u64) >= n || (c as u64) >= n {
            let v = [a, b, c]
                .into_iter()
                .find(|&v| v < 0 || v as u64 >= n)
                .unwrap_or(a);
            return Err(Failure::bad_input(format!(
                "face {face} refers to vertex {v}, but the mesh has only {vertex_count} vertices"
            )));
        }
        out.push([a as u32, b as u32, c as u32]);
    }
    Ok(out)
}

/// The mesh of `V`, `F` (both checked as above).
pub fn mesh(
    v: &PyReadonlyArray2<'_, f64>,
    f: &PyReadonlyArray2<'_, i64>,
    require_finite: bool,
) -> Result<TriMesh, Failure> {
    let positions = vertices(v, require_finite)?;
    let tris = triangles(f, positions.len())?;
    Ok(TriMesh::new(positions, tris)?)
}

/// An `(n, K)` float64 array owning `rows`' memory.
pub fn to_numpy<'py, const K: usize>(
    py: Python<'py>,
    rows: Vec<[f64; K]>,
) -> Bound<'py, PyArray2<f64>> {
    let n = rows.len();
    let flat = rows.into_flattened();
    Array2::from_shape_vec((n, K), flat)
        .expect("n * K elements make an (n, K) array")
        .into_pyarray(py)
}

/// An `(m, 3)` int64 array of triangles (numpy's default integer type, as trimesh and libigl use).
pub fn triangles_to_numpy<'py>(
    py: Python<'py>,
    triangles: &[[u32; 3]],
) -> Bound<'py, PyArray2<i64>> {
    let flat: Vec<i64> = triangles.iter().flatten().map(|&v| i64::from(v)).collect();
    Array2::from_shape_vec((triangles.len(), 3), flat)
        .expect("3 m elements make an (m, 3) array")
        .into_pyarray(py)
}

/// The mesh as the pair `(V, F)` of numpy arrays.
pub fn mesh_to_numpy<'py>(
    py: Python<'py>,
    mesh: &TriMesh,
) -> (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>) {
    (
        to_numpy(py, mesh.positions().to_vec()),
        triangles_to_numpy(py, mesh.triangles()),
    )
}
