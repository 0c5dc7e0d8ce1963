//! Pictures of planar layouts: heat maps, checkerboards and polar grids of a map's coordinates.

use tiny_skia::{Pixmap, PixmapPaint, Transform};

use crate::legend::{draw_flip_note, draw_title, ink, text_height, title_space, ColorBar};
use crate::raster::{rasterize, Fragment, Scene};
use crate::texture::ResolvedTexture;
use crate::{ColorScale, Frame, Picture, Rgb, Texture, VizError};

/// How the faces of a mesh are filled.
#[derive(Clone, Copy, Debug)]
pub enum Coloring<'a> {
    /// One colour for every face.
    Solid(Rgb),
    /// One scalar per face (length = number of triangles), mapped through the options' [`ColorScale`].
    FaceScalar(&'a [f64]),
    /// One scalar per vertex (length = number of vertices), interpolated linearly across each face at
    /// every pixel and then mapped through the options' [`ColorScale`].
    VertexScalar(&'a [f64]),
    /// A procedural texture evaluated at texture coordinates interpolated across each face at every
    /// pixel. `uv` has one entry per vertex; pass a layout's own coordinates to draw its own grid.
    Texture {
        /// Texture coordinates, one per vertex.
        uv: &'a [[f64; 2]],
        /// The texture.
        texture: Texture,
    },
}

impl Coloring<'_> {
    /// Whether this colouring is read through a colour scale (so a colour bar explains it).
    pub(crate) fn is_scalar(&self) -> bool {
        matches!(self, Coloring::FaceScalar(_) | Coloring::VertexScalar(_))
    }
}

/// Thin lines along the mesh edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeStyle {
    /// Line colour.
    pub color: Rgb,
    /// Line width in pixels.
    pub width: f64,
    /// Opacity in `[0, 1]`.
    pub opacity: f64,
}

impl Default for EdgeStyle {
    /// Dark grey, 0.7 px, 55 % opaque.
    fn default() -> Self {
        EdgeStyle {
            color: Rgb::hex(0x202020),
            width: 0.7,
            opacity: 0.55,
        }
    }
}

/// Options of the planar layout pictures ([`render_layout`], [`render_layout_heat_map`],
/// [`render_layout_texture`]), also used for layouts drawn behind circles and Poincare disk pictures.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutOptions {
    /// Image width in pixels (default 1024).
    pub width: u32,
    /// Image height in pixels (default 1024).
    pub height: u32,
    /// Empty border around the drawing, in pixels (default 24).
    pub margin: u32,
    /// Background colour (default white).
    pub background: Rgb,
    /// Samples per pixel along each axis for anti-aliasing (default 3, 1..=8; width x height x
    /// supersample^2 must stay below 2^27).
    pub supersample: u32,
    /// Mesh edges drawn over the faces, or `None` (the default).
    pub edges: Option<EdgeStyle>,
    /// Fill faces with negative or zero signed area in `flip_color` (default true).
    pub highlight_flips: bool,
    /// Colour of flipped faces (default magenta).
    pub flip_color: Rgb,
    /// Colour scale for scalar colourings (default quasiconformal distortion 1..2).
    pub scale: ColorScale,
    /// Draw a colour bar for scalar colourings (default true).
    pub colorbar: bool,
    /// Title drawn at the top, or empty (the default).
    pub title: String,
}

impl Default for LayoutOptions {
    fn default() -> Self {
        LayoutOptions {
            width: 1024,
            height: 1024,
            margin: 24,
            background: Rgb::WHITE,
            supersample: 3,
            edges: None,
            highlight_flips: true,
            flip_color: Rgb::hex(0xff00d4),
            scale: ColorScale::default(),
            colorbar: true,
            title: String::new(),
        }
    }
}

/// Draws a planar triangulation (a map into the plane) with faces filled by `coloring`.
///
/// - `coords`: #V planar positions; the picture fits their bounding box into the image (minus margin,
///   title and colour bar), aspect ratio kept, y pointing up.
/// - `triangles`: #F triangles indexing `coords`; later triangles are drawn over earlier ones.
/// - faces whose signed area is <= 0 (flipped, with counter-clockwise as the orientation) are filled with
///   `options.flip_color` when `options.highlight_flips`, and a note at the lower left counts them.
/// - scalar colourings are mapped through `options.scale` and explained by a colour bar on the right.
///
/// Fails with [`VizError`] when a triangle indexes a missing vertex, a coordinate is not finite, an
/// array has the wrong length, or an option is out of range.
pub fn render_layout(
    coords: &[[f64; 2]],
    triangles: &[[u32; 3]],
    coloring: &Coloring<'_>,
    options: &LayoutOptions,
) -> Result<Picture, VizError> {
    let mut pixmap = Picture::blank(options.width, options.height)?;
    pixmap.fill(options.background.to_skia());
    let ink = ink(options.background);
    let margin = options.margin as f32;
    let bar = (coloring.is_scalar() && options.colorbar)
        .then(|| ColorBar::new(&options.scale, options.width, options.height));
    let bar_w = bar.as_ref().map_or(0.0, |b| b.width() + margin);
    let top = margin + title_space(&options.title, options.width, options.height);
    check_mesh(coords.len(), triangles)?;
    let note = if options.highlight_flips && count_flips(coords, triangles) > 0 {
        text_height(options.width, options.height) * 1.8
    } else {
        0.0
    };
    let bottom = options.height as f32 - margin - note;
    let area = [
        f64::from(margin),
        f64::from(top),
        f64::from(options.width as f32 - margin - bar_w),
        f64::from(bottom),
    ];
    let (lo, hi) = bounds_2d(coords.iter().copied());
    let frame = Frame::fit_planar(lo, hi, area);
    let flipped = draw_planar_mesh(
        &mut pixmap,
        &frame,
        &Layer {
            coords,
            triangles,
            coloring,
        },
        options,
    )?;
    finish_legends(&mut pixmap, bar.as_ref(), flipped, options, top, ink);
    Ok(Picture::new(pixmap, vec![frame]))
}

/// Draws a planar map coloured per face by `face_values` (for example quasiconformal distortion) through
/// `options.scale`, with a colour bar. Shorthand for [`render_layout`] with [`Coloring::FaceScalar`].
///
/// `coords` is #V x 2, `triangles` #F x 3, `face_values` #F. Fails as [`render_layout`] does.
pub fn render_layout_heat_map(
    coords: &[[f64; 2]],
    triangles: &[[u32; 3]],
    face_values: &[f64],
    options: &LayoutOptions,
) -> Result<Picture, VizError> {
    render_layout(
        coords,
        triangles,
        &Coloring::FaceScalar(face_values),
        options,
    )
}

/// Draws a planar map with every face filled by `texture` (a checkerboard or polar grid) evaluated at
/// the map's own coordinates, interpolated per pixel. Shorthand for [`render_layout`] with
/// [`Coloring::Texture`] and `uv = coords`.
///
/// `coords` is #V x 2, `triangles` #F x 3. Fails as [`render_layout`] does.
pub fn render_layout_texture(
    coords: &[[f64; 2]],
    triangles: &[[u32; 3]],
    texture: &Texture,
    options: &LayoutOptions,
) -> Result<Picture, VizError> {
    render_layout(
        coords,
        triangles,
        &Coloring::Texture {
            uv: coords,
            texture: *texture,
        },
        options,
    )
}

/// A planar mesh with its colouring.
pub(crate) struct Layer<'a, 'b> {
    pub coords: &'a [[f64; 2]],
    pub triangles: &'a [[u32; 3]],
    pub coloring: &'b Coloring<'a>,
}

/// Draws the colour bar (right, vertically centred in the drawing area), the flip note (lower left) and
/// the title.
pub(crate) fn finish_legends(
    pixmap: &mut Pixmap,
    bar: Option<&ColorBar<'_>>,
    flipped: usize,
    options: &LayoutOptions,
    top: f32,
    ink: Rgb,
) {
    let margin = options.margin as f32;
    let h = options.height as f32;
    if let Some(bar) = bar {
        bar.draw_at_right(pixmap, (options.width, options.height), margin, top, ink);
    }
    if flipped > 0 && options.highlight_flips {
        let text_h = text_height(options.width, options.height);
        draw_flip_note(
            pixmap,
            flipped,
            options.flip_color,
            margin,
            h - margin,
            text_h,
            ink,
        );
    }
    draw_title(pixmap, &options.title, margin, ink);
}

/// Rasterizes a planar mesh into `pixmap` through `frame`; returns the number of flipped faces.
pub(crate) fn draw_planar_mesh(
    pixmap: &mut Pixmap,
    frame: &Frame,
    layer: &Layer<'_, '_>,
    options: &LayoutOptions,
) -> Result<usize, VizError> {
    let (coords, triangles) = (layer.coords, layer.triangles);
    check_supersample(options.supersample)?;
    check_mesh(coords.len(), triangles)?;
    for (i, p) in coords.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(VizError::NonFinite {
                what: "layout vertex",
                index: i,
            });
        }
    }
    let painter = Painter::new(
        layer.coloring,
        coords.len(),
        triangles.len(),
        &options.scale,
    )?;
    let flipped: Vec<bool> = triangles.iter().map(|&t| is_flipped(coords, t)).collect();
    let screen: Vec<[f64; 3]> = coords
        .iter()
        .map(|&p| {
            let q = frame.to_pixel_2d(p);
            [q[0], q[1], 0.0]
        })
        .collect();
    let flip = options.flip_color.to_f32();
    let highlight = options.highlight_flips;
    let edges = options.edges;
    let ss = options.supersample;
    draw_scene(
        pixmap,
        [0, 0, pixmap.width(), pixmap.height()],
        &Scene {
            vertices: &screen,
            triangles,
            depth_test: false,
            visible: None,
        },
        ss,
        |frag| {
            let mut c = if highlight && flipped[frag.face] {
                flip
            } else {
                painter.color(triangles[frag.face], frag)
            };
            if let Some(e) = &edges {
                c = apply_edges(c, frag, e, ss);
            }
            c
        },
    )?;
    Ok(flipped.iter().filter(|&&f| f).count())
}

/// Whether triangle `t` (indices checked) has signed area <= 0 in `coords`.
fn is_flipped(coords: &[[f64; 2]], t: [u32; 3]) -> bool {
    let [a, b, c] = t.map(|v| coords[v as usize]);
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
}

/// Number of flipped triangles (indices checked).
pub(crate) fn count_flips(coords: &[[f64; 2]], triangles: &[[u32; 3]]) -> usize {
    triangles.iter().filter(|&&t| is_flipped(coords, t)).count()
}

/// Rasterizes `scene` (vertex pixel coordinates in the whole image) into the sub-rectangle `area` =
/// `[x, y, w, h]` of `pixmap`, compositing over what is there.
pub(crate) fn draw_scene<S>(
    pixmap: &mut Pixmap,
    area: [u32; 4],
    scene: &Scene<'_>,
    supersample: u32,
    shade: S,
) -> Result<(), VizError>
where
    S: Fn(&Fragment) -> [f32; 3] + Sync,
{
    let [x, y, w, h] = area;
    if w == 0 || h == 0 {
        return Ok(());
    }
    // The visibility buffer holds one face index per sample; keep it within a few hundred megabytes.
    const MAX_SAMPLES: u64 = 1 << 27;
    let samples = u64::from(w) * u64::from(h) * u64::from(supersample) * u64::from(supersample);
    if samples > MAX_SAMPLES {
        return Err(VizError::InvalidOption {
            name: "supersample",
            reason: format!(
                "{w} x {h} pixels at {supersample} x {supersample} samples each is {samples} samples, \
                 more than {MAX_SAMPLES}; lower the supersampling or the image size"
            ),
        });
    }
    let shifted: Vec<[f64; 3]> = scene
        .vertices
        .iter()
        .map(|v| [v[0] - f64::from(x), v[1] - f64::from(y), v[2]])
        .collect();
    let local = Scene {
        vertices: &shifted,
        ..*scene
    };
    let layer = rasterize(w, h, supersample, &local, shade).ok_or(VizError::ImageSize {
        width: w,
        height: h,
        max: crate::picture::MAX_SIDE,
    })?;
    pixmap.draw_pixmap(
        x as i32,
        y as i32,
        layer.as_ref(),
        &PixmapPaint::default(),
        Transform::identity(),
        None,
    );
    Ok(())
}

/// Blends the edge colour over `c` near the face's edges (coverage measured at the sample).
pub(crate) fn apply_edges(c: [f32; 3], frag: &Fragment, e: &EdgeStyle, ss: u32) -> [f32; 3] {
    let d = frag.edge_distance();
    // Each face draws half the line; the neighbour draws the other half.
    let half = 0.5 * e.width;
    let coverage = ((half - d) * f64::from(ss) + 0.5).clamp(0.0, 1.0) * e.opacity.clamp(0.0, 1.0);
    let a = coverage as f32;
    let ec = e.color.to_f32();
    [
        c[0] + a * (ec[0] - c[0]),
        c[1] + a * (ec[1] - c[1]),
        c[2] + a * (ec[2] - c[2]),
    ]
}

/// Fails unless every triangle indexes one of `vertex_count` vertices.
pub(crate) fn check_mesh(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), VizError> {
    for (face, t) in triangles.iter().enumerate() {
        for &vertex in t {
            if vertex as usize >= vertex_count {
                return Err(VizError::VertexIndex {
                    face,
                    vertex,
                    vertex_count,
                });
            }
        }
    }
    Ok(())
}

pub(crate) fn check_supersample(supersample: u32) -> Result<(), VizError> {
    if (1..=8).contains(&supersample) {
        Ok(())
    } else {
        Err(VizError::InvalidOption {
            name: "supersample",
            reason: format!("must be 1..=8, got {supersample}"),
        })
    }
}

/// Bounding box of points, `[0,0]..[1,1]` when there are none.
pub(crate) fn bounds_2d(points: impl Iterator<Item = [f64; 2]>) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            if p[k].is_finite() {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    if lo[0] > hi[0] || lo[1] > hi[1] {
        ([0.0; 2], [1.0; 2])
    } else {
        (lo, hi)
    }
}

/// The unshaded colour of each sample, from a [`Coloring`] checked against the mesh.
pub(crate) enum Painter<'a> {
    Solid([f32; 3]),
    Face(Vec<[f32; 3]>),
    Vertex(&'a [f64], &'a ColorScale),
    Texture(&'a [[f64; 2]], ResolvedTexture),
}

impl<'a> Painter<'a> {
    /// Checks the colouring's arrays against `vertex_count` and `face_count` and prepares it.
    pub(crate) fn new(
        coloring: &Coloring<'a>,
        vertex_count: usize,
        face_count: usize,
        scale: &'a ColorScale,
    ) -> Result<Self, VizError> {
        let check = |what, expected, got| {
            if expected == got {
                Ok(())
            } else {
                Err(VizError::Length {
                    what,
                    expected,
                    got,
                })
            }
        };
        Ok(match *coloring {
            Coloring::Solid(c) => Painter::Solid(c.to_f32()),
            Coloring::FaceScalar(values) => {
                check("per-face scalar", face_count, values.len())?;
                scale.validate()?;
                Painter::Face(values.iter().map(|&v| scale.color(v).to_f32()).collect())
            }
            Coloring::VertexScalar(values) => {
                check("per-vertex scalar", vertex_count, values.len())?;
                scale.validate()?;
                Painter::Vertex(values, scale)
            }
            Coloring::Texture { uv, texture } => {
                check("texture coordinates", vertex_count, uv.len())?;
                if let Some(i) = uv
                    .iter()
                    .position(|p| !(p[0].is_finite() && p[1].is_finite()))
                {
                    return Err(VizError::NonFinite {
                        what: "texture coordinate",
                        index: i,
                    });
                }
                Painter::Texture(uv, texture.resolve(uv)?)
            }
        })
    }

    /// Colour of the sample `frag` of triangle `t`.
    pub(crate) fn color(&self, t: [u32; 3], frag: &Fragment) -> [f32; 3] {
        let b = frag.bary;
        match self {
            Painter::Solid(c) => *c,
            Painter::Face(colors) => colors[frag.face],
            Painter::Vertex(values, scale) => {
                let v = b[0] * values[t[0] as usize]
                    + b[1] * values[t[1] as usize]
                    + b[2] * values[t[2] as usize];
                scale.color(v).to_f32()
            }
            Painter::Texture(uv, tex) => {
                let [p, q, r] = t.map(|v| uv[v as usize]);
                tex.eval([
                    b[0] * p[0] + b[1] * q[0] + b[2] * r[0],
                    b[0] * p[1] + b[1] * q[1] + b[2] * r[1],
                ])
            }
        }
    }
}
