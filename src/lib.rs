//! Koebe: computational conformal geometry of triangle meshes.
//!
//! This facade re-exports the layered crates so that library users need one dependency:
//!
//! | module | crate | what it holds |
//! |---|---|---|
//! | [`mesh`] | `koebe-mesh` | `TriMesh`, the `Surface` every map takes, readers and writers, validation, connectivity, topology, geometry |
//! | [`linalg`] | `koebe-linalg` | sparse assembly, Cholesky with reusable symbolic factorization, LU, eigenpairs |
//! | [`discrete`] | `koebe-discrete` | cotan Laplacian, mass matrices, gradients, homology, intrinsic triangulations, point location and transfer |
//! | [`conformal`] | `koebe-conformal` | the conformal maps and the distortion measures |
//! | [`qc`] | `koebe-qc` | Beltrami coefficients, the Linear Beltrami Solver, Teichmuller maps, registration |
//! | [`viz`] | `koebe-viz` | pictures of maps |
//!
//! A registration-style script: two face scans mapped onto the unit disk, a per-vertex value of
//! one carried to the other through the maps (point location and barycentric transfer), and the
//! distortion of both maps:
//!
//! ```
//! use koebe::conformal::{disk_map, planar_distortion, DiskMethod, DiskOptions};
//! use koebe::discrete::locate::transfer;
//! use koebe::mesh::io::read_mesh;
//! use koebe::mesh::Surface;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let data = concat!(env!("CARGO_MANIFEST_DIR"), "/data/face");
//! let source = read_mesh(format!("{data}/cfwen_face.off").as_ref())?.mesh;
//! let target = read_mesh(format!("{data}/bff_face.obj.gz").as_ref())?.mesh;
//! // Each mesh is paired and checked once; the gate says what it is if it is not a disk.
//! let (source, target) = (Surface::new(&source)?, Surface::new(&target)?);
//! // Tutte's map puts each boundary on the unit circle by arc length: one shared domain.
//! let options = DiskOptions::new(DiskMethod::Tutte);
//! let (source_map, target_map) = (disk_map(&source, &options)?, disk_map(&target, &options)?);
//! // The target's height above its own base, read at every source vertex's image in the disk.
//! let height: Vec<[f64; 1]> = target.mesh().positions().iter().map(|p| [p[2]]).collect();
//! let carried = transfer(&target_map.uv, target.mesh().triangles(), &height, &source_map.uv)?;
//! assert_eq!(carried.len(), source.mesh().vertex_count());
//! let (lo, hi) = height.iter().fold((f64::MAX, f64::MIN), |(a, b), h| (a.min(h[0]), b.max(h[0])));
//! assert!(carried.iter().all(|h| h[0] >= lo && h[0] <= hi)); // barycentric: within the range
//! for (surface, map) in [(&source, &source_map), (&target, &target_map)] {
//!     let report = planar_distortion(surface.mesh(), &map.uv)?.report;
//!     assert_eq!(report.flipped_faces, 0); // Tutte's map is bijective (Floater)
//!     println!("mean quasiconformal distortion {:.4}", report.qc_distortion.mean);
//! }
//! # Ok(())
//! # }
//! ```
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
pub use koebe_route as route;
pub use koebe_viz as viz;
