//! The maps of surfaces with boundary into the plane: disk, rectangle, annulus, circle domain and
//! slit domains, one module each.

mod annulus;
mod area_preserving;
mod circle_domain;
mod disk;
mod rectangle;
mod slit;

pub(crate) use annulus::annulus;
pub use annulus::annulus_report;
pub use area_preserving::area_preserving_report;
pub(crate) use circle_domain::circle_domain;
pub use circle_domain::circle_domain_report;
pub(crate) use disk::disk;
pub use disk::{disk_map_on_sides, disk_report, SidedDiskMap};
pub(crate) use rectangle::rectangle;
pub use rectangle::{quadrilateral_report, tube_rectangle, tube_report, TubeRectangle};
pub(crate) use slit::slit;
pub use slit::{circular_slit_report, parallel_slit_report};

/// What maps a mesh that a map with prescribed straight sides cannot hold.
const ADVICE: &str =
    "maps whose boundary follows the mesh's hold it: try `koebe disk --method bff` \
                      (free boundary) or `koebe disk --method tutte` (onto the disk)";
