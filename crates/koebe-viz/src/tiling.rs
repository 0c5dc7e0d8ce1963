//! A periodic layout (a flat torus' fundamental domain) tiled by its lattice of translations.

use tiny_skia::{Paint, PathBuilder, Stroke, Transform};

use crate::legend::{ink, title_space};
use crate::planar::{bounds_2d, check_mesh, draw_planar_mesh, finish_legends, Layer};
use crate::{Coloring, Frame, LayoutOptions, Picture, Rgb, Texture, VizError};

/// Options of [`render_lattice_tiling`].
#[derive(Clone, Debug, PartialEq)]
pub struct TilingOptions {
    /// Image, background, margin, title and how each copy is drawn.
    pub base: LayoutOptions,
    /// Copies drawn: the translates by `m p1 + n p2` for `|m|, |n| <= range` (default 3; at most
    /// 8), clipped to the view.
    pub range: u32,
    /// How far the colours of the other copies are blended toward the background, in `[0, 1]`
    /// (default 0.6): the central copy stands out.
    pub fade: f64,
    /// Corner of the lattice cell outlined over the central copy, or `None` for no outline
    /// (default `Some([0, 0])`).
    pub cell_corner: Option<[f64; 2]>,
    /// Colour of the cell outline (default dark red).
    pub outline: Rgb,
    /// Width of the cell outline in pixels (default 2.5).
    pub outline_width: f64,
}

impl Default for TilingOptions {
    fn default() -> Self {
        TilingOptions {
            base: LayoutOptions::default(),
            range: 3,
            fade: 0.6,
            cell_corner: Some([0.0, 0.0]),
            outline: Rgb::hex(0xc0392b),
            outline_width: 2.5,
        }
    }
}

/// Draws a planar layout and its translates by the lattice `{m p1 + n p2}` (`periods = [p1, p2]`),
/// each filled by `texture` evaluated at `texture_uv` (the same per-vertex coordinates for every
/// copy, so a texture periodic in them, such as an anchored checkerboard in lattice coordinates,
/// continues across the copies). The central copy keeps the texture's colours, the others are
/// faded by `options.fade`, and the parallelogram `corner + [0, 1] p1 + [0, 1] p2` is outlined.
/// The view is the central copy and the cell with a third of their extent around them on each
/// side (aspect ratio kept); flipped faces of the central copy are highlighted and counted as in
/// [`crate::render_layout`].
///
/// - `coords`: #V planar positions of the layout (a fundamental domain of the lattice).
/// - `triangles`: #F triangles indexing `coords`.
/// - `texture_uv`: #V texture coordinates.
///
/// Fails with [`VizError::NonFinite`] for a period that is not finite, with
/// [`VizError::InvalidOption`] for a `range` above 8 or a `fade` outside `[0, 1]`, and as
/// [`crate::render_layout`] does for the layout and the texture.
pub fn render_lattice_tiling(
    coords: &[[f64; 2]],
    triangles: &[[u32; 3]],
    texture_uv: &[[f64; 2]],
    texture: &Texture,
    periods: [[f64; 2]; 2],
    options: &TilingOptions,
) -> Result<Picture, VizError> {
    for (i, p) in periods.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(VizError::NonFinite {
                what: "lattice period",
                index: i,
            });
        }
    }
    if options.range > 8 {
        return Err(VizError::InvalidOption {
            name: "range",
            reason: format!("at most 8 copies on each side, got {}", options.range),
        });
    }
    if !(0.0..=1.0).contains(&options.fade) {
        return Err(VizError::InvalidOption {
            name: "fade",
            reason: format!("must be in [0, 1], got {}", options.fade),
        });
    }
    check_mesh(coords.len(), triangles)?;
    let base = &options.base;
    let mut pixmap = Picture::blank(base.width, base.height)?;
    pixmap.fill(base.background.to_skia());
    let margin = base.margin as f32;
    let top = margin + title_space(&base.title, base.width, base.height);
    let area = [
        f64::from(margin),
        f64::from(top),
        f64::from(base.width as f32 - margin),
        f64::from(base.height as f32 - margin),
    ];
    let r = i64::from(options.range);
    let shift = |m: i64, n: i64| {
        [
            m as f64 * periods[0][0] + n as f64 * periods[1][0],
            m as f64 * periods[0][1] + n as f64 * periods[1][1],
        ]
    };
    let cell = options.cell_corner.map(|c| {
        [
            c,
            [c[0] + periods[0][0], c[1] + periods[0][1]],
            [
                c[0] + periods[0][0] + periods[1][0],
                c[1] + periods[0][1] + periods[1][1],
            ],
            [c[0] + periods[1][0], c[1] + periods[1][1]],
        ]
    });
    // The view: the central copy and the outlined cell with a border of context around them
    // (a third of their extent on each side); copies reaching outside are clipped.
    let (lo, hi) = bounds_2d(coords.iter().copied().chain(cell.into_iter().flatten()));
    let pad = [(hi[0] - lo[0]) / 3.0, (hi[1] - lo[1]) / 3.0];
    let frame = Frame::fit_planar(
        [lo[0] - pad[0], lo[1] - pad[1]],
        [hi[0] + pad[0], hi[1] + pad[1]],
        area,
    );
    let blend = |c: Rgb| {
        let mix = |a: u8, b: u8| {
            (f64::from(a) + options.fade * (f64::from(b) - f64::from(a))).round() as u8
        };
        Rgb::new(
            mix(c.r, base.background.r),
            mix(c.g, base.background.g),
            mix(c.b, base.background.b),
        )
    };
    let faded = Texture {
        light: blend(texture.light),
        dark: blend(texture.dark),
        ..*texture
    };
    // The other copies as one mesh, drawn at once; they never flag flips (the central copy says
    // it once).
    let copy_options = LayoutOptions {
        highlight_flips: false,
        ..base.clone()
    };
    let (mut moved, mut moved_uv, mut moved_triangles) = (Vec::new(), Vec::new(), Vec::new());
    for m in -r..=r {
        for n in -r..=r {
            if m == 0 && n == 0 {
                continue;
            }
            let s = shift(m, n);
            let offset = moved.len() as u32;
            moved.extend(coords.iter().map(|p| [p[0] + s[0], p[1] + s[1]]));
            moved_uv.extend_from_slice(texture_uv);
            moved_triangles.extend(triangles.iter().map(|t| t.map(|v| v + offset)));
        }
    }
    if !moved_triangles.is_empty() {
        let coloring = Coloring::Texture {
            uv: &moved_uv,
            texture: faded,
        };
        draw_planar_mesh(
            &mut pixmap,
            &frame,
            &Layer {
                coords: &moved,
                triangles: &moved_triangles,
                coloring: &coloring,
            },
            &copy_options,
        )?;
    }
    let coloring = Coloring::Texture {
        uv: texture_uv,
        texture: *texture,
    };
    let flipped = draw_planar_mesh(
        &mut pixmap,
        &frame,
        &Layer {
            coords,
            triangles,
            coloring: &coloring,
        },
        base,
    )?;
    if let Some(cell) = cell {
        let mut pb = PathBuilder::new();
        frame.push_polyline(&mut pb, &cell);
        pb.close();
        if let Some(path) = pb.finish() {
            let mut paint = Paint {
                anti_alias: true,
                ..Paint::default()
            };
            paint.set_color(options.outline.to_skia());
            let stroke = Stroke {
                width: options.outline_width.max(0.0) as f32,
                ..Stroke::default()
            };
            pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
    }
    finish_legends(&mut pixmap, None, flipped, base, top, ink(base.background));
    Ok(Picture::new(pixmap, vec![frame]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square as two triangles, tiled by Z^2: the central square keeps the texture's
    /// colours, the others are faded, and they cover the whole view.
    #[test]
    fn unit_square_tiles_the_plane() {
        let coords = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let triangles = [[0, 1, 2], [0, 2, 3]];
        let texture = Texture::anchored_checkerboard([0.0, 0.0], 0.5);
        let options = TilingOptions {
            base: LayoutOptions {
                width: 300,
                height: 300,
                margin: 0,
                ..LayoutOptions::default()
            },
            cell_corner: None,
            ..TilingOptions::default()
        };
        let picture = render_lattice_tiling(
            &coords,
            &triangles,
            &coords,
            &texture,
            [[1.0, 0.0], [0.0, 1.0]],
            &options,
        )
        .unwrap();
        let rgb = |x: u32, y: u32| {
            let p = picture.pixel(x, y).unwrap();
            [p[0], p[1], p[2]]
        };
        let dark = [texture.dark.r, texture.dark.g, texture.dark.b];
        let light = [texture.light.r, texture.light.g, texture.light.b];
        // The view is [-1/3, 4/3]^2, 180 pixels a unit; pixel rows go down. The upper-left quarter
        // (u < 0.5, v > 0.5) of the central cell is dark; just left of it, at (-0.25, 0.75), the
        // copy shifted by -1 shows its point (0.75, 0.75): light, faded.
        assert_eq!(rgb(105, 105), dark);
        let expected = |c: u8| (f64::from(c) + 0.6 * (255.0 - f64::from(c))).round() as u8;
        assert_eq!(rgb(15, 105), light.map(expected));
        // Every pixel is covered by some copy: none is left white.
        for (x, y) in [(5, 5), (295, 5), (150, 295), (5, 150)] {
            assert_ne!(rgb(x, y), [255, 255, 255], "({x}, {y})");
        }
    }

    #[test]
    fn bad_options_are_named() {
        let coords = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let options = TilingOptions {
            range: 9,
            ..TilingOptions::default()
        };
        let err = render_lattice_tiling(
            &coords,
            &[[0, 1, 2]],
            &coords,
            &Texture::default(),
            [[1.0, 0.0], [0.0, 1.0]],
            &options,
        )
        .unwrap_err();
        assert!(err.to_string().contains("range"), "{err}");
        let err = render_lattice_tiling(
            &coords,
            &[[0, 1, 2]],
            &coords,
            &Texture::default(),
            [[f64::NAN, 0.0], [0.0, 1.0]],
            &TilingOptions::default(),
        )
        .unwrap_err();
        assert!(err.to_string().contains("lattice period 0"), "{err}");
    }
}
