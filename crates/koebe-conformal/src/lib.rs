//! Conformal maps of triangle meshes for Koebe (layer 2): disk maps (harmonic, Tutte, LSCM, SCP,
//! BFF), normalization of planar maps, and the distortion measures every map reports
//! (DESIGN sections 4 and 5).

pub mod annulus;
pub mod bijectivity;
pub mod circle_domain;
pub mod circle_packing;
pub mod disk;
pub mod distortion;
pub mod error;
pub mod flow;
pub mod fold_repair;
pub mod hyperbolic;
pub mod newton;
pub mod normalize;
pub mod progress;
pub mod quadrilateral;
pub mod seam_repair;
pub mod sides;
pub mod slit;
pub mod sphere;
pub mod topology_check;
pub mod torus;
pub mod transport;

pub use disk::{disk_map, DiskBoundary, DiskMap, DiskMethod, DiskOptions};
pub use distortion::{
    planar_distortion, slit_distortion, spatial_distortion, DistortionReport, Summary,
};
pub use error::ConformalError;
