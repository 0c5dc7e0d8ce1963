//! The measuring step and report of every map command, from the library's own result: the
//! distortion and the JSON object the `koebe` program writes with `--report`. The jobs measure
//! and report with these functions ([`measure_disk`] and the rest, one per map), and so does any
//! caller that runs a map itself on a mesh in memory (the Python package), so that the two
//! cannot differ. The [`ReportHead`]'s `input` is the report's `input` field: the mesh file's
//! name, or `None` (`null`) for a mesh that is no file.
//!
//! The curvature flows (`flatten`, `ricci`) are computed here as well ([`flatten_surface`],
//! [`ricci_flow`]), since their jobs do more than call one library function: the result, a
//! [`FlowRun`], is measured and reported by [`measure_flow`].

pub use crate::flow::{flatten_surface, Cones, Domain, FlowLayout, FlowRun};
pub use crate::measure::{
    measure_annulus, measure_area_preserving, measure_circle_domain, measure_circular_slit,
    measure_disk, measure_flow, measure_hyperbolic, measure_parallel_slit, measure_quadrilateral,
    measure_sphere, measure_torus, measure_tube, quadrilateral_mesh, Measured,
};
pub use crate::planar::{disk_map_on_sides, tube_rectangle, SidedDiskMap, TubeRectangle};
pub use crate::report::{distortion_fields, ReportHead};
pub use crate::ricci::{ricci_flow, Target};
pub use crate::unused::Expansion;
