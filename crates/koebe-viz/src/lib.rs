//! Pictures of meshes and maps for Koebe, drawn with `tiny-skia`.
//!
//! The crate takes plain geometry: vertex positions `[f64; 3]`, planar coordinates `[f64; 2]`, triangles
//! `[u32; 3]` (indices into the vertex slice), and per-face or per-vertex scalars. It knows nothing of the
//! algorithms that produce them. Every picture comes back as a [`Picture`], which can be encoded as PNG
//! ([`Picture::to_png_bytes`]) or written to a file ([`Picture::save_png`]); nothing else here touches the
//! file system.
//!
//! | function | draws |
//! |---|---|
//! | [`render_layout`] | a planar map, faces filled by a solid colour, a scalar heat map or a texture |
//! | [`render_layout_heat_map`] | a planar map coloured per face by a scalar, with a colour bar |
//! | [`render_layout_texture`] | a planar map filled by a checkerboard or polar grid of its own coordinates |
//! | [`render_surface`] | a shaded orthographic view of a surface in space, with any [`Coloring`] |
//! | [`render_sphere`] | a sphere map seen from two opposite sides, side by side |
//! | [`render_circles`] | circles (a circle domain, a packing), optionally over a layout |
//! | [`render_poincare_disk`] | the unit circle and polygons in the Poincare disk, optionally over a layout |
//! | [`render_network_panels`] | networks: nodes, links, obstacles, circles, routes, a per-node heat map, in panels |
//! | [`render_lattice_tiling`] | a periodic layout (a flat torus) and its translates by a lattice, one cell outlined |
//!
//! ```
//! use koebe_viz::{render_layout_texture, LayoutOptions, Texture};
//!
//! // Two triangles making the unit square, drawn with the checkerboard of their own coordinates.
//! let coords = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
//! let triangles = [[0, 1, 2], [0, 2, 3]];
//! let options = LayoutOptions { width: 256, height: 256, ..LayoutOptions::default() };
//! let picture = render_layout_texture(&coords, &triangles, &Texture::checkerboard(4), &options)?;
//! let png = picture.to_png_bytes()?;
//! assert_eq!(&png[1..4], b"PNG");
//! # Ok::<(), koebe_viz::VizError>(())
//! ```
//!
//! Triangles are rasterized per pixel by the crate itself (supersampled, z-buffered in space), so that
//! textures and interpolated scalars are exact at every pixel and adjacent faces leave no seams; strokes
//! and text are drawn with `tiny-skia` on top. All output is deterministic: the same input and options give
//! the same bytes, whatever the number of threads.

#![warn(missing_docs)]

mod colormap;
mod error;
mod font;
mod legend;
mod network;
mod overlay;
mod picture;
mod planar;
mod raster;
mod recipes;
mod surface;
mod texture;
mod tiling;

pub use colormap::{nice_ticks, ColorScale, Colormap, Rgb};
pub use error::VizError;
pub use font::{text_width, TextAnchor};
pub use network::{render_network_panels, NetworkOptions, NetworkPanel, NetworkPath};
pub use overlay::{
    render_circles, render_poincare_disk, Circle, CirclesOptions, Layout, PoincareOptions,
};
pub use picture::{Frame, Picture};
pub use planar::{
    render_layout, render_layout_heat_map, render_layout_texture, Coloring, EdgeStyle,
    LayoutOptions,
};
pub use recipes::{
    conformal_polar_grid, lattice_checkerboard, lattice_coordinates, lattice_texture_coordinates,
    render_poincare_tiling, render_torus_tiling,
};
pub use surface::{render_sphere, render_surface, Lighting, SphereOptions, SurfaceOptions, View};
pub use texture::{Pattern, Texture};
pub use tiling::{render_lattice_tiling, TilingOptions};
