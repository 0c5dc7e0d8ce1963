//! Circles (circle domains, packings) and the Poincare disk, drawn as strokes over an optional layout.

use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

use crate::legend::{ink, text_height, title_space, ColorBar};
use crate::planar::{bounds_2d, check_mesh, count_flips, draw_planar_mesh, finish_legends, Layer};
use crate::{Coloring, Frame, LayoutOptions, Picture, Rgb, Texture, VizError};

/// A circle in the plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre.
    pub centre: [f64; 2],
    /// Radius (>= 0).
    pub radius: f64,
}

/// A planar triangulation with its colouring, drawn behind circles or polygons.
#[derive(Clone, Copy, Debug)]
pub struct Layout<'a> {
    /// #V planar vertex positions.
    pub coords: &'a [[f64; 2]],
    /// #F triangles indexing `coords`.
    pub triangles: &'a [[u32; 3]],
    /// How faces are filled (scalar colourings use the options' colour scale).
    pub coloring: Coloring<'a>,
}

impl<'a> Layout<'a> {
    /// A layout filled with `texture` evaluated at its own coordinates.
    pub fn textured(coords: &'a [[f64; 2]], triangles: &'a [[u32; 3]], texture: Texture) -> Self {
        Self {
            coords,
            triangles,
            coloring: Coloring::Texture {
                uv: coords,
                texture,
            },
        }
    }
}

/// Options of [`render_circles`].
#[derive(Clone, Debug, PartialEq)]
pub struct CirclesOptions {
    /// Image, background, margin, title and how a layout behind the circles is drawn.
    pub base: LayoutOptions,
    /// Stroke colour of the circles (default near-black).
    pub stroke: Rgb,
    /// Stroke width in pixels (default 1.5).
    pub stroke_width: f64,
    /// Fill colour of the circles, or `None` (the default).
    pub fill: Option<Rgb>,
    /// Opacity of the fill (default 0.35).
    pub fill_opacity: f64,
    /// Mark each centre with a dot (default false).
    pub mark_centres: bool,
    /// Open polylines stroked like the circles (default none): the slits of a slit domain, which
    /// a filled layout shows only as zero-width cuts.
    pub curves: Vec<Vec<[f64; 2]>>,
}

impl Default for CirclesOptions {
    fn default() -> Self {
        CirclesOptions {
            base: LayoutOptions::default(),
            stroke: Rgb::hex(0x1a1a1a),
            stroke_width: 1.5,
            fill: None,
            fill_opacity: 0.35,
            mark_centres: false,
            curves: Vec::new(),
        }
    }
}

/// Draws circles as strokes (a circle domain's boundary circles, a circle packing), optionally over a
/// layout. The picture fits the bounding box of the circles and of the layout, aspect ratio kept.
///
/// Fails with [`VizError::NonFinite`] naming the circle whose centre or radius is not finite or whose
/// radius is negative, or the curve with a point that is not finite, and as [`crate::render_layout`]
/// does for the layout.
pub fn render_circles(
    circles: &[Circle],
    layout: Option<&Layout<'_>>,
    options: &CirclesOptions,
) -> Result<Picture, VizError> {
    for (i, c) in circles.iter().enumerate() {
        if !(c.centre[0].is_finite() && c.centre[1].is_finite() && c.radius.is_finite())
            || c.radius < 0.0
        {
            return Err(VizError::NonFinite {
                what: "circle (centre and radius finite, radius >= 0)",
                index: i,
            });
        }
    }
    if let Some(i) = options
        .curves
        .iter()
        .position(|c| c.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())))
    {
        return Err(VizError::NonFinite {
            what: "curve point",
            index: i,
        });
    }
    let points = circles
        .iter()
        .flat_map(|c| {
            [
                [c.centre[0] - c.radius, c.centre[1] - c.radius],
                [c.centre[0] + c.radius, c.centre[1] + c.radius],
            ]
        })
        .chain(options.curves.iter().flatten().copied())
        .chain(layout.iter().flat_map(|l| l.coords.iter().copied()));
    let (lo, hi) = bounds_2d(points);
    let mut canvas = Canvas::new(&options.base, layout)?;
    let frame = Frame::fit_planar(lo, hi, canvas.area);
    canvas.draw_layout(&frame, layout, &options.base)?;

    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    let mut pb = PathBuilder::new();
    for c in circles {
        let p = frame.to_pixel_2d(c.centre);
        pb.push_circle(p[0] as f32, p[1] as f32, (c.radius * frame.scale) as f32);
    }
    let fill_path = pb.finish();
    let mut pb = PathBuilder::new();
    for curve in options.curves.iter().filter(|c| c.len() >= 2) {
        frame.push_polyline(&mut pb, curve);
    }
    let curve_path = pb.finish();
    let stroke = Stroke {
        width: options.stroke_width.max(0.0) as f32,
        ..Stroke::default()
    };
    if let Some(path) = fill_path {
        let fill = options
            .fill
            .map(|fill| (fill, options.fill_opacity, FillRule::Winding));
        canvas.fill_and_stroke(&path, &mut paint, fill, (options.stroke, &stroke));
    }
    if let Some(path) = curve_path {
        paint.set_color(options.stroke.to_skia());
        canvas
            .pixmap
            .stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }
    if options.mark_centres {
        let mut pb = PathBuilder::new();
        let r = (options.stroke_width * 1.5).max(1.5) as f32;
        for c in circles {
            let p = frame.to_pixel_2d(c.centre);
            pb.push_circle(p[0] as f32, p[1] as f32, r);
        }
        if let Some(path) = pb.finish() {
            paint.set_color(options.stroke.to_skia());
            canvas.pixmap.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
    }
    Ok(canvas.finish(frame, &options.base))
}

/// Options of [`render_poincare_disk`].
#[derive(Clone, Debug, PartialEq)]
pub struct PoincareOptions {
    /// Image, background, margin, title and how a layout inside the disk is drawn.
    pub base: LayoutOptions,
    /// Fill of the disk under everything else (default a very light grey-blue).
    pub disk_fill: Rgb,
    /// Colour of the unit circle (default near-black).
    pub circle_color: Rgb,
    /// Width of the unit circle in pixels (default 2).
    pub circle_width: f64,
    /// Stroke colour of the polygons (default dark blue).
    pub polygon_stroke: Rgb,
    /// Stroke width of the polygons in pixels (default 1.2).
    pub polygon_width: f64,
    /// Fill colours given to the polygons in turn; empty (the default) for no fill.
    pub polygon_fills: Vec<Rgb>,
    /// Opacity of the polygon fills (default 0.5).
    pub fill_opacity: f64,
}

impl Default for PoincareOptions {
    fn default() -> Self {
        PoincareOptions {
            base: LayoutOptions::default(),
            disk_fill: Rgb::hex(0xf2f5fa),
            circle_color: Rgb::hex(0x1a1a1a),
            circle_width: 2.0,
            polygon_stroke: Rgb::hex(0x1f3f77),
            polygon_width: 1.2,
            polygon_fills: Vec::new(),
            fill_opacity: 0.5,
        }
    }
}

/// Draws the Poincare disk: the unit circle, the given closed polygons (each a list of points in the
/// disk, for example hyperbolic polygons sampled densely along their geodesic sides), optionally over a
/// layout inside the disk. The frame is fixed to the square `[-1, 1]^2`.
///
/// Fails with [`VizError::NonFinite`] naming the polygon with a non-finite point, and as
/// [`crate::render_layout`] does for the layout.
pub fn render_poincare_disk(
    polygons: &[Vec<[f64; 2]>],
    layout: Option<&Layout<'_>>,
    options: &PoincareOptions,
) -> Result<Picture, VizError> {
    for (i, poly) in polygons.iter().enumerate() {
        if poly.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return Err(VizError::NonFinite {
                what: "polygon",
                index: i,
            });
        }
    }
    let mut canvas = Canvas::new(&options.base, layout)?;
    let frame = Frame::fit_planar([-1.0, -1.0], [1.0, 1.0], canvas.area);
    let c = frame.to_pixel_2d([0.0, 0.0]);
    let (cx, cy, r) = (c[0] as f32, c[1] as f32, frame.scale as f32);
    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    if let Some(disk) = PathBuilder::from_circle(cx, cy, r) {
        paint.set_color(options.disk_fill.to_skia());
        canvas.pixmap.fill_path(
            &disk,
            &paint,
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
    canvas.draw_layout(&frame, layout, &options.base)?;
    let stroke = Stroke {
        width: options.polygon_width.max(0.0) as f32,
        ..Stroke::default()
    };
    for (i, poly) in polygons.iter().enumerate() {
        let mut pb = PathBuilder::new();
        frame.push_polyline(&mut pb, poly);
        pb.close();
        let Some(path) = pb.finish() else { continue };
        let fills = &options.polygon_fills;
        let fill = (!fills.is_empty()).then(|| {
            (
                fills[i % fills.len()],
                options.fill_opacity,
                FillRule::EvenOdd,
            )
        });
        canvas.fill_and_stroke(&path, &mut paint, fill, (options.polygon_stroke, &stroke));
    }
    if let Some(circle) = PathBuilder::from_circle(cx, cy, r) {
        paint.set_color(options.circle_color.to_skia());
        let stroke = Stroke {
            width: options.circle_width.max(0.0) as f32,
            ..Stroke::default()
        };
        canvas
            .pixmap
            .stroke_path(&circle, &paint, &stroke, Transform::identity(), None);
    }
    Ok(canvas.finish(frame, &options.base))
}

/// A blank picture with its drawing area, colour bar and flip count, shared by the overlay pictures.
struct Canvas<'a> {
    pixmap: Pixmap,
    area: [f64; 4],
    top: f32,
    bar: Option<ColorBar<'a>>,
    flipped: usize,
}

impl<'a> Canvas<'a> {
    fn new(options: &'a LayoutOptions, layout: Option<&Layout<'_>>) -> Result<Self, VizError> {
        let mut pixmap = Picture::blank(options.width, options.height)?;
        pixmap.fill(options.background.to_skia());
        let margin = options.margin as f32;
        let bar = layout
            .filter(|l| l.coloring.is_scalar() && options.colorbar)
            .map(|_| ColorBar::new(&options.scale, options.width, options.height));
        let bar_w = bar.as_ref().map_or(0.0, |b| b.width() + margin);
        let top = margin + title_space(&options.title, options.width, options.height);
        let mut flips = 0;
        if let Some(l) = layout {
            check_mesh(l.coords.len(), l.triangles)?;
            if options.highlight_flips {
                flips = count_flips(l.coords, l.triangles);
            }
        }
        let note = if flips > 0 {
            text_height(options.width, options.height) * 1.8
        } else {
            0.0
        };
        let area = [
            f64::from(margin),
            f64::from(top),
            f64::from(options.width as f32 - margin - bar_w),
            f64::from(options.height as f32 - margin - note),
        ];
        Ok(Canvas {
            pixmap,
            area,
            top,
            bar,
            flipped: 0,
        })
    }

    /// Fills `path` by `fill` (a colour, its opacity clamped to `[0, 1]`, the rule), when given,
    /// then strokes it with `outline` (a colour and the stroke).
    fn fill_and_stroke(
        &mut self,
        path: &tiny_skia::Path,
        paint: &mut Paint<'_>,
        fill: Option<(Rgb, f64, FillRule)>,
        (outline, stroke): (Rgb, &Stroke),
    ) {
        if let Some((fill, opacity, rule)) = fill {
            let mut color = fill.to_skia();
            color.set_alpha(opacity.clamp(0.0, 1.0) as f32);
            paint.set_color(color);
            self.pixmap
                .fill_path(path, paint, rule, Transform::identity(), None);
        }
        paint.set_color(outline.to_skia());
        self.pixmap
            .stroke_path(path, paint, stroke, Transform::identity(), None);
    }

    fn draw_layout(
        &mut self,
        frame: &Frame,
        layout: Option<&Layout<'_>>,
        options: &LayoutOptions,
    ) -> Result<(), VizError> {
        if let Some(l) = layout {
            self.flipped = draw_planar_mesh(
                &mut self.pixmap,
                frame,
                &Layer {
                    coords: l.coords,
                    triangles: l.triangles,
                    coloring: &l.coloring,
                },
                options,
            )?;
        }
        Ok(())
    }

    fn finish(mut self, frame: Frame, options: &LayoutOptions) -> Picture {
        let ink = ink(options.background);
        finish_legends(
            &mut self.pixmap,
            self.bar.as_ref(),
            self.flipped,
            options,
            self.top,
            ink,
        );
        Picture::new(self.pixmap, vec![frame])
    }
}
