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
//! | [`qc`] | `koebe-qc` | Beltrami coefficients, the Linear Beltrami Solver, Teichmuller maps, registration |
//! | [`viz`] | `koebe-viz` | pictures of maps |
//!
//! A disk map of a face scan and how good it is:
//!
//! ```
//! use koebe::conformal::{disk_map, planar_distortion, DiskMethod, DiskOptions};
//! use koebe::mesh::io::read_mesh;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/face/cfwen_face.off");
//! let mesh = read_mesh(path.as_ref())?.mesh;
//! let map = disk_map(&mesh, &DiskOptions::new(DiskMethod::Bff))?;
//! let report = planar_distortion(&mesh, &map.uv)?.report;
//! assert_eq!(report.flipped_faces, 0);
//! assert!(report.qc_distortion.mean < 1.03); // sigma_max / sigma_min, area-weighted
//! # Ok(())
//! # }
//! ```

pub use koebe_conformal as conformal;
pub use koebe_discrete as discrete;
pub use koebe_linalg as linalg;
pub use koebe_mesh as mesh;
pub use koebe_qc as qc;
pub use koebe_viz as viz;
