//! Ready-made pictures of the uniformization domains: the polar grid of conformal squares of an
//! annulus, the lattice checkerboard and tiling of a flat torus, and the tiling of the Poincare
//! disk by a fundamental polygon and its images.

use crate::{
    render_lattice_tiling, render_poincare_disk, Coloring, Layout, LayoutOptions, Picture,
    PoincareOptions, Rgb, Texture, TilingOptions, VizError,
};

/// A polar grid whose cells are conformal squares (rings evenly spaced in `log r`, ratio
/// `exp(2 pi / rays)` with 32 rays) filling the annulus `inner_radius <= |z| <= 1`: the image of
/// a square grid under `exp`, so a conformal map shows it as squares on the surface.
pub fn conformal_polar_grid(inner_radius: f64) -> Texture {
    const RAYS: u32 = 32;
    let step = std::f64::consts::TAU / f64::from(RAYS);
    let depth = (1.0 / inner_radius.clamp(f64::MIN_POSITIVE, 1.0)).ln();
    // One ring more than needed, so the partial innermost ring alternates too (ring 0 is solid).
    let rings = ((depth / step).ceil() as u32 + 1).clamp(2, 400);
    Texture::log_polar_grid(rings, RAYS)
}

/// Lattice coordinates `(s, t)` of planar points `uv`, `p = corner + s p1 + t p2` for the
/// `periods` `[p1, p2]` (linearly independent).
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

/// A flat torus' layout (`uv`, `triangles`) tiled by its deck group (`periods`), the central copy
/// highlighted and the lattice cell at `corner` outlined, filled by the lattice checkerboard.
pub fn render_torus_tiling(
    uv: &[[f64; 2]],
    triangles: &[[u32; 3]],
    corner: [f64; 2],
    periods: [[f64; 2]; 2],
    title: &str,
) -> Result<Picture, VizError> {
    let lattice = lattice_texture_coordinates(uv, corner, periods);
    let options = TilingOptions {
        base: LayoutOptions {
            title: title.to_string(),
            ..LayoutOptions::default()
        },
        cell_corner: Some(corner),
        ..TilingOptions::default()
    };
    render_lattice_tiling(
        uv,
        triangles,
        &lattice,
        &lattice_checkerboard(),
        periods,
        &options,
    )
}

/// The Poincare disk with a fundamental polygon's layout (`coords`, `triangles`; faces in one
/// colour) and the outlines of the `polygons` (its images under elements of the group, each a
/// closed polyline in the disk), lightly filled in turn with four colours.
pub fn render_poincare_tiling(
    polygons: &[Vec<[f64; 2]>],
    coords: &[[f64; 2]],
    triangles: &[[u32; 3]],
    title: &str,
) -> Result<Picture, VizError> {
    let layout = Layout {
        coords,
        triangles,
        coloring: Coloring::Solid(Rgb::hex(0xe8c170)),
    };
    let options = PoincareOptions {
        base: LayoutOptions {
            title: title.to_string(),
            ..LayoutOptions::default()
        },
        polygon_fills: vec![
            Rgb::hex(0xa6cee3),
            Rgb::hex(0xb2df8a),
            Rgb::hex(0xfdbf6f),
            Rgb::hex(0xcab2d6),
        ],
        fill_opacity: 0.35,
        polygon_width: 0.8,
        ..PoincareOptions::default()
    };
    render_poincare_disk(polygons, Some(&layout), &options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Pattern;

    #[test]
    fn lattice_coordinates_invert_the_lattice() {
        let periods = [[1.0, 0.0], [0.3, 1.7]];
        let corner = [0.5, -0.25];
        let (s, t) = (0.4, -1.3);
        let p = [
            corner[0] + s * periods[0][0] + t * periods[1][0],
            corner[1] + s * periods[0][1] + t * periods[1][1],
        ];
        let st = lattice_coordinates(&[p], corner, periods)[0];
        assert!(
            (st[0] - s).abs() < 1e-14 && (st[1] - t).abs() < 1e-14,
            "{st:?}"
        );
    }

    #[test]
    fn polar_grid_rings_cover_the_annulus_in_conformal_squares() {
        // log(1 / r) = 31.5 steps of 2 pi / 32: 32 rings reach r, and one more.
        let r = (-31.5 * std::f64::consts::TAU / 32.0).exp();
        let Pattern::PolarGrid { rings, rays, .. } = conformal_polar_grid(r).pattern else {
            panic!("not a polar grid");
        };
        assert_eq!((rings, rays), (33, 32));
    }
}
