//! The pictures the map commands draw, with the same look everywhere.

use anyhow::{Context, Result};
use koebe_mesh::TriMesh;
use koebe_viz::{
    render_circles, render_lattice_tiling, render_layout_heat_map, render_layout_texture,
    render_poincare_disk, render_sphere, render_surface, Circle, CirclesOptions, ColorScale,
    Coloring, Colormap, Layout, LayoutOptions, Pattern, PoincareOptions, Rgb, SphereOptions,
    SurfaceOptions, Texture, TilingOptions,
};
use std::path::Path;

/// The planar layout coloured by per-face quasiconformal distortion, with a colour bar.
pub fn layout_distortion(path: &Path, mesh: &TriMesh, uv: &[[f64; 2]], qc: &[f64]) -> Result<()> {
    let options = LayoutOptions {
        title: "quasiconformal distortion".to_string(),
        ..LayoutOptions::default()
    };
    let picture = render_layout_heat_map(uv, mesh.triangles(), qc, &options)?;
    crate::output::create_parent(path)?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// The surface, shaded, with a checkerboard pulled back through the planar map `uv`.
pub fn surface_checkerboard(path: &Path, mesh: &TriMesh, uv: &[[f64; 2]]) -> Result<()> {
    let (lo, hi) = bounds(uv);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    // Normalize so that the checkerboard has the same number of squares across every map.
    let normalized: Vec<[f64; 2]> = uv
        .iter()
        .map(|p| [(p[0] - lo[0]) / size, (p[1] - lo[1]) / size])
        .collect();
    surface_texture(path, mesh, &normalized, Texture::checkerboard(24))
}

/// The surface, shaded, with `texture` evaluated at the per-vertex coordinates `uv`.
pub fn surface_texture(
    path: &Path,
    mesh: &TriMesh,
    uv: &[[f64; 2]],
    texture: Texture,
) -> Result<()> {
    let coloring = Coloring::Texture { uv, texture };
    let picture = render_surface(
        mesh.positions(),
        mesh.triangles(),
        &coloring,
        &SurfaceOptions::default(),
    )?;
    save(&picture, path)
}

/// A polar grid whose cells are conformal squares (rings evenly spaced in log r, ratio
/// `exp(2 pi / rays)`) filling the annulus `inner_radius <= |z| <= 1`.
pub fn conformal_polar_grid(inner_radius: f64) -> Texture {
    const RAYS: u32 = 32;
    let step = std::f64::consts::TAU / f64::from(RAYS);
    let depth = (1.0 / inner_radius.clamp(f64::MIN_POSITIVE, 1.0)).ln();
    // One ring more than needed, so the partial innermost ring alternates too (ring 0 is solid).
    let rings = ((depth / step).ceil() as u32 + 1).clamp(2, 400);
    Texture {
        pattern: Pattern::PolarGrid {
            rings,
            rays: RAYS,
            centre: [0.0, 0.0],
            logarithmic: true,
        },
        ..Texture::polar_grid(1, RAYS)
    }
}

/// A planar layout filled with `texture` at its own coordinates, with `circles` (centre, radius)
/// and open `curves` (slits) drawn over it: the annulus, circle domain and slit pictures.
pub fn layout_with_circles(
    path: &Path,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    texture: Texture,
    circles: &[([f64; 2], f64)],
    curves: Vec<Vec<[f64; 2]>>,
    title: &str,
) -> Result<()> {
    let circles: Vec<Circle> = circles
        .iter()
        .map(|&(centre, radius)| Circle { centre, radius })
        .collect();
    let options = CirclesOptions {
        stroke: Rgb::hex(0xc0392b),
        stroke_width: 2.5,
        curves,
        ..CirclesOptions::default()
    };
    circles_over_texture(path, triangles, uv, texture, &circles, options, title)
}

/// `circles` drawn with `options` (its title set to `title`) over the layout filled with
/// `texture` at its own coordinates.
fn circles_over_texture(
    path: &Path,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    texture: Texture,
    circles: &[Circle],
    options: CirclesOptions,
    title: &str,
) -> Result<()> {
    let layout = Layout::textured(uv, triangles, texture);
    let options = CirclesOptions {
        base: LayoutOptions {
            title: title.to_string(),
            ..options.base
        },
        ..options
    };
    let picture = render_circles(circles, Some(&layout), &options)?;
    save(&picture, path)
}

/// A planar layout filled with `texture` at its own coordinates.
pub fn layout_texture(
    path: &Path,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    texture: Texture,
    title: &str,
) -> Result<()> {
    let options = LayoutOptions {
        title: title.to_string(),
        ..LayoutOptions::default()
    };
    let picture = render_layout_texture(uv, triangles, &texture, &options)?;
    save(&picture, path)
}

fn bounds(uv: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    uv.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    )
}

/// The sphere from two opposite sides, faces coloured by quasiconformal distortion.
pub fn sphere_faces(path: &Path, mesh: &TriMesh, sphere: &[[f64; 3]], qc: &[f64]) -> Result<()> {
    let picture = render_sphere(
        sphere,
        mesh.triangles(),
        &Coloring::FaceScalar(qc),
        &SphereOptions::default(),
    )?;
    save(&picture, path)
}

/// The sphere from two opposite sides, coloured by a per-vertex overlay over its 2nd..98th
/// percentile range.
pub fn sphere_overlay(
    path: &Path,
    mesh: &TriMesh,
    sphere: &[[f64; 3]],
    values: &[f64],
) -> Result<()> {
    let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        finite
            .get(((finite.len().saturating_sub(1)) as f64 * q) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    let (lo, mut hi) = (pick(0.02), pick(0.98));
    if hi.is_nan() || hi <= lo {
        // A constant overlay: any range around it shows it in one colour.
        hi = lo + 1.0;
    }
    let mut options = SphereOptions::default();
    options.surface.scale = ColorScale::new(Colormap::Diverging, lo, hi, "OVERLAY");
    let picture = render_sphere(
        sphere,
        mesh.triangles(),
        &Coloring::VertexScalar(values),
        &options,
    )?;
    save(&picture, path)
}

fn save(picture: &koebe_viz::Picture, path: &Path) -> Result<()> {
    crate::output::create_parent(path)?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Lattice coordinates `(s, t)` of planar points, `p = corner + s p1 + t p2`.
pub fn lattice_coordinates(
    uv: &[[f64; 2]],
    corner: [f64; 2],
    periods: [[f64; 2]; 2],
) -> Vec<[f64; 2]> {
    let [a, b] = periods;
    let det = a[0] * b[1] - a[1] * b[0];
    uv.iter()
        .map(|p| {
            let d = [p[0] - corner[0], p[1] - corner[1]];
            [
                (d[0] * b[1] - d[1] * b[0]) / det,
                (a[0] * d[1] - a[1] * d[0]) / det,
            ]
        })
        .collect()
}

/// Texture coordinates for a seamless checkerboard on a flat torus: the lattice coordinates of
/// `uv` scaled to 8 cells along the first period and an even number along the second, chosen so
/// that the cells are as close to squares as the lattice allows; use with [`lattice_checkerboard`].
pub fn lattice_texture_coordinates(
    uv: &[[f64; 2]],
    corner: [f64; 2],
    periods: [[f64; 2]; 2],
) -> Vec<[f64; 2]> {
    const FIRST: f64 = 8.0;
    let ratio = periods[1][0].hypot(periods[1][1]) / periods[0][0].hypot(periods[0][1]);
    let second = (2.0 * (0.5 * FIRST * ratio).round()).clamp(2.0, 512.0);
    lattice_coordinates(uv, corner, periods)
        .into_iter()
        .map(|[s, t]| [FIRST * s, second * t])
        .collect()
}

/// The checkerboard of unit squares in the coordinates of [`lattice_texture_coordinates`].
pub fn lattice_checkerboard() -> Texture {
    Texture::anchored_checkerboard([0.0, 0.0], 1.0)
}

/// A flat torus' layout tiled by its deck group (`periods`), the central copy highlighted and the
/// lattice cell at `corner` outlined; filled by the lattice checkerboard.
pub fn torus_tiling(
    path: &Path,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    corner: [f64; 2],
    periods: [[f64; 2]; 2],
    title: &str,
) -> Result<()> {
    let lattice = lattice_texture_coordinates(uv, corner, periods);
    let options = TilingOptions {
        base: LayoutOptions {
            title: title.to_string(),
            ..LayoutOptions::default()
        },
        cell_corner: Some(corner),
        ..TilingOptions::default()
    };
    let picture = render_lattice_tiling(
        uv,
        triangles,
        &lattice,
        &lattice_checkerboard(),
        periods,
        &options,
    )?;
    save(&picture, path)
}

/// Squares across the larger side of a flattening's bounding box in [`cone_layout`].
const CONE_LAYOUT_SQUARES: f64 = 24.0;

/// A flattening (a cut cone layout, a flat disk or torus domain) filled by a checkerboard of its
/// own coordinates, anchored at the origin with 24 squares across the larger side, and every
/// copy of a cone vertex (`cones`, layout positions) marked by a red dot.
pub fn cone_layout(
    path: &Path,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    cones: &[[f64; 2]],
    title: &str,
) -> Result<()> {
    let (lo, hi) = bounds(uv);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let size = if size.is_finite() && size > 0.0 {
        size
    } else {
        1.0
    };
    let texture = Texture::anchored_checkerboard([0.0, 0.0], size / CONE_LAYOUT_SQUARES);
    let circles: Vec<Circle> = cones
        .iter()
        .map(|&centre| Circle {
            centre,
            radius: 0.008 * size,
        })
        .collect();
    let options = CirclesOptions {
        stroke: Rgb::hex(0x7b1010),
        stroke_width: 1.5,
        fill: Some(Rgb::hex(0xe03030)),
        fill_opacity: 1.0,
        ..CirclesOptions::default()
    };
    circles_over_texture(path, triangles, uv, texture, &circles, options, title)
}

/// A layout in the Poincare disk (the fundamental domain of a hyperbolic metric) filled by a
/// checkerboard of its own coordinates, 24 squares across the disk.
pub fn poincare_checkerboard(
    path: &Path,
    triangles: &[[u32; 3]],
    uv: &[[f64; 2]],
    title: &str,
) -> Result<()> {
    let texture = Texture::anchored_checkerboard([0.0, 0.0], 2.0 / CONE_LAYOUT_SQUARES);
    let layout = Layout::textured(uv, triangles, texture);
    let options = PoincareOptions {
        base: LayoutOptions {
            title: title.to_string(),
            ..LayoutOptions::default()
        },
        ..PoincareOptions::default()
    };
    let picture = render_poincare_disk(&[], Some(&layout), &options)?;
    save(&picture, path)
}
