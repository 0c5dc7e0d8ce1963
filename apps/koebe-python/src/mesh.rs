//! `koebe.Mesh(V, F)`: a mesh checked and built once, handed to many calls (a sweep of methods or
//! options over one surface, a thread pool mapping one mesh) instead of its arrays, which every
//! call would otherwise check and copy again.

use crate::arrays;
use crate::errors::Failure;
use koebe_mesh::TriMesh;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::ops::Deref;
use std::sync::Arc;

/// The library's mesh of `V`, `F`, shared (never changed) by the calls it is given to; frozen, so
/// threads use it at once without borrowing it from each other.
#[pyclass(module = "koebe._native", name = "Mesh", frozen)]
pub struct Mesh {
    mesh: Arc<TriMesh>,
}

#[pymethods]
impl Mesh {
    /// Checks `V` (`(n, 3)` float64, finite) and `F` (`(m, 3)` int64, indices below `n`) as every
    /// map does, and builds the mesh.
    #[new]
    fn new(v: PyReadonlyArray2<'_, f64>, f: PyReadonlyArray2<'_, i64>) -> PyResult<Self> {
        Ok(Self {
            mesh: Arc::new(arrays::mesh(&v, &f, true)?),
        })
    }

    /// Number of vertices.
    #[getter]
    fn vertex_count(&self) -> usize {
        self.mesh.vertex_count()
    }

    /// Number of triangles.
    #[getter]
    fn face_count(&self) -> usize {
        self.mesh.face_count()
    }
}

/// The mesh argument of a map: a built [`Mesh`] (with no `F`), or the vertex array `V` (with `F`).
#[derive(FromPyObject)]
pub enum MeshArg<'py> {
    /// `koebe.Mesh`'s native half.
    Built(Bound<'py, Mesh>),
    /// `V`, `(n, 3)` float64.
    Vertices(PyReadonlyArray2<'py, f64>),
}

impl MeshArg<'_> {
    /// The number of vertices, for checking vertex indices of options before the mesh is built.
    pub fn vertex_count(&self) -> usize {
        match self {
            Self::Built(m) => m.get().mesh.vertex_count(),
            Self::Vertices(v) => v.shape()[0],
        }
    }

    /// The mesh: the built one shared, or the mesh of `V` and `f` checked and built now.
    pub fn mesh(&self, f: Option<&PyReadonlyArray2<'_, i64>>) -> Result<MeshRef, Failure> {
        self.mesh_of(f, true)
    }

    /// [`MeshArg::mesh`], with the arrays' coordinates required finite or not (`require_finite`:
    /// the maps need them finite; a built [`Mesh`] has been checked so).
    pub fn mesh_of(
        &self,
        f: Option<&PyReadonlyArray2<'_, i64>>,
        require_finite: bool,
    ) -> Result<MeshRef, Failure> {
        match (self, f) {
            (Self::Built(m), None) => Ok(MeshRef::Shared(m.get().mesh.clone())),
            (Self::Built(_), Some(_)) => Err(Failure::bad_input(
                "give a koebe.Mesh alone, or the arrays V and F, not a Mesh and F",
            )),
            (Self::Vertices(v), Some(f)) => Ok(MeshRef::Owned(arrays::mesh(v, f, require_finite)?)),
            (Self::Vertices(_), None) => Err(Failure::bad_input(
                "F is missing: give the arrays V and F, or a koebe.Mesh",
            )),
        }
    }
}

/// A mesh that a call works on: shared with a [`Mesh`], or built for the call.
pub enum MeshRef {
    /// A [`Mesh`]'s.
    Shared(Arc<TriMesh>),
    /// Built from the call's arrays.
    Owned(TriMesh),
}

impl Deref for MeshRef {
    type Target = TriMesh;

    fn deref(&self) -> &TriMesh {
        match self {
            Self::Shared(m) => m,
            Self::Owned(m) => m,
        }
    }
}
