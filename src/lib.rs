//! Koebe: computational conformal geometry of triangle meshes.
//!
//! This facade re-exports the layered crates so that library users need one dependency:
//!
//! | module | crate | what it holds |
//! |---|---|---|
//! | [`mesh`] | `koebe-mesh` | `TriMesh`, readers and writers, validation, connectivity, topology, geometry |
//! | [`linalg`] | `koebe-linalg` | sparse assembly, Cholesky with reusable symbolic factorization, LU, eigenpairs |
//! | [`discrete`] | `koebe-discrete` | cotan Laplacian, mass matrices, gradients |
//! | [`conformal`] | `koebe-conformal` | the conformal maps and the distortion measures |
//! | [`viz`] | `koebe-viz` | pictures of maps |

pub use koebe_conformal as conformal;
pub use koebe_discrete as discrete;
pub use koebe_linalg as linalg;
pub use koebe_mesh as mesh;
pub use koebe_viz as viz;
