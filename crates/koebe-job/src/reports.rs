//! The report of every map command, built from the library's own result: the JSON object the
//! `koebe` program writes with `--report`. The jobs build their reports with these functions, and
//! so does any caller that runs a map itself on a mesh in memory (the Python package), so that
//! the two cannot differ. `input` is the report's `input` field: the mesh file's name, or `None`
//! (`null`) for a mesh that is no file.
//!
//! The curvature flows (`flatten`, `ricci`) are computed here as well ([`flatten_surface`],
//! [`ricci_flow`]), since their jobs do more than call one library function: the result, a
//! [`FlowRun`], is measured by [`flow_distortion`] and reported by [`flow_report`].

pub use crate::closed::{hyperbolic_report, torus_report};
pub use crate::flow::{
    flatten_surface, flow_distortion, flow_report, Cones, Domain, FlowLayout, FlowRun,
};
pub use crate::planar::{
    annulus_report, circle_domain_report, circular_slit_report, disk_report, parallel_slit_report,
    quadrilateral_report, tube_rectangle, tube_report, TubeRectangle,
};
pub use crate::report::{distortion_fields, ReportHead};
pub use crate::ricci::{ricci_flow, Target};
pub use crate::sphere::sphere_report;
