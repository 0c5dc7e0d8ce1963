//! Shaded orthographic pictures of surfaces in space and of sphere maps.

use rayon::prelude::*;

use crate::font::{draw_text, TextAnchor, TextStyle};
use crate::legend::{draw_flip_note, draw_title, ink, text_height, title_space, ColorBar};
use crate::picture::{cross, dot, normalize};
use crate::planar::{apply_edges, check_mesh, check_supersample, draw_scene, Painter};
use crate::raster::Scene;
use crate::{ColorScale, Coloring, EdgeStyle, Frame, Picture, Rgb, VizError};

/// An orthographic viewing direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Direction from the viewer into the scene (need not be unit length).
    pub direction: [f64; 3],
    /// A vector that should point up in the picture (projected onto the image plane; must not be parallel
    /// to `direction`).
    pub up: [f64; 3],
}

impl Default for View {
    /// Looking down the -z axis with y up (the usual front view of a mesh file).
    fn default() -> Self {
        View::from_angles(0.0, 0.0)
    }
}

impl View {
    /// The view from azimuth and elevation in degrees, with y as the vertical axis: the viewer sits in
    /// the direction `(cos e sin a, sin e, cos e cos a)` from the scene and looks back at it, so `(0, 0)`
    /// looks down -z, azimuth 90 looks down -x, elevation 90 looks straight down -y. The up vector is the
    /// direction of increasing elevation, so the view never degenerates.
    pub fn from_angles(azimuth_deg: f64, elevation_deg: f64) -> Self {
        let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        let eye = [e.cos() * a.sin(), e.sin(), e.cos() * a.cos()];
        View {
            direction: [-eye[0], -eye[1], -eye[2]],
            up: [-e.sin() * a.sin(), e.cos(), -e.sin() * a.cos()],
        }
    }

    /// A view that shows the surface (`positions`, `triangles`) face on rather than edge-on: the
    /// front view ([`View::default`], looking down -z) unless the faces' area projected onto the
    /// xy plane is less than a quarter of their area projected onto the yz or the xz plane (a flat
    /// mesh in the xz plane, a tube along z), then the axis view with the larger projected area:
    /// from the side (looking down -x) or from above (looking down -y). The area projected along
    /// axis `k` is half the sum over faces of `|((b - a) x (c - a))_k|`, every layer counted.
    /// Faces with an index out of range or a non-finite coordinate are ignored; no face gives the
    /// front view.
    pub fn facing(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Self {
        let mut projected = [0.0f64; 3];
        for t in triangles {
            let corner = |k: usize| positions.get(t[k] as usize).copied();
            let (Some(a), Some(b), Some(c)) = (corner(0), corner(1), corner(2)) else {
                continue;
            };
            let n = cross(sub(b, a), sub(c, a));
            if n.iter().all(|x| x.is_finite()) {
                for k in 0..3 {
                    projected[k] += n[k].abs() / 2.0;
                }
            }
        }
        let side = projected[0].max(projected[1]);
        if projected[2] * 4.0 >= side {
            View::default()
        } else if projected[1] > projected[0] {
            View::from_angles(0.0, 90.0)
        } else {
            View::from_angles(90.0, 0.0)
        }
    }

    /// The opposite view: looking along `-direction` with the same up vector.
    pub fn opposite(&self) -> Self {
        View {
            direction: [-self.direction[0], -self.direction[1], -self.direction[2]],
            up: self.up,
        }
    }

    /// Orthonormal `(right, up, forward)`; fails with [`VizError::DegenerateView`].
    fn basis(&self) -> Result<Basis, VizError> {
        let err = || VizError::DegenerateView {
            direction: self.direction,
            up: self.up,
        };
        let forward = normalize(self.direction).ok_or_else(err)?;
        let right = normalize(cross(forward, self.up)).ok_or_else(err)?;
        let up = cross(right, forward);
        Ok((right, up, forward))
    }
}

/// Orthonormal `(right, up, forward)` of a view.
type Basis = ([f64; 3], [f64; 3], [f64; 3]);

/// Lambert shading with a headlight (a light at the viewer), plus a little specular highlight.
///
/// Brightness is `ambient + diffuse * max(0, n . l)`, plus `specular * max(0, n . l)^shininess` in white,
/// with `l` pointing at the viewer. Faces seen from behind (normal pointing away from the viewer, with
/// triangles counter-clockwise seen from outside) are lit with their normal reversed and darkened by
/// `back_face`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Light reaching every pixel (default 0.3).
    pub ambient: f64,
    /// Strength of the headlight (default 0.7).
    pub diffuse: f64,
    /// Strength of the white highlight (default 0.1; 0 for pure Lambert).
    pub specular: f64,
    /// Sharpness of the highlight, an exponent rounded to an integer in 1..=1000 (default 40).
    pub shininess: f64,
    /// Brightness factor of back faces (default 0.5).
    pub back_face: f64,
    /// Interpolate area-weighted vertex normals across faces (default true); else flat faces.
    pub smooth: bool,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            ambient: 0.3,
            diffuse: 0.7,
            specular: 0.1,
            shininess: 40.0,
            back_face: 0.5,
            smooth: true,
        }
    }
}

/// Options of [`render_surface`].
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceOptions {
    /// Image width in pixels (default 1024).
    pub width: u32,
    /// Image height in pixels (default 1024).
    pub height: u32,
    /// Empty border in pixels (default 24).
    pub margin: u32,
    /// Background colour (default white).
    pub background: Rgb,
    /// Samples per pixel along each axis (default 2, 1..=8; width x height x supersample^2 must stay
    /// below 2^27).
    pub supersample: u32,
    /// Viewing direction (default: front, looking down -z).
    pub view: View,
    /// Shading.
    pub lighting: Lighting,
    /// Mesh edges, hidden where the surface hides them, or `None` (the default).
    pub edges: Option<EdgeStyle>,
    /// Colour scale for scalar colourings (default quasiconformal distortion 1..2).
    pub scale: ColorScale,
    /// Draw a colour bar for scalar colourings (default true).
    pub colorbar: bool,
    /// Title drawn at the top, or empty (the default).
    pub title: String,
}

impl Default for SurfaceOptions {
    fn default() -> Self {
        SurfaceOptions {
            width: 1024,
            height: 1024,
            margin: 24,
            background: Rgb::WHITE,
            supersample: 2,
            view: View::default(),
            lighting: Lighting::default(),
            edges: None,
            scale: ColorScale::default(),
            colorbar: true,
            title: String::new(),
        }
    }
}

/// Draws a shaded orthographic picture of a surface in space, faces filled by `coloring` (a solid
/// colour, per-face or per-vertex scalars, or a texture such as a checkerboard pulled back through a
/// map's per-vertex uv), hidden surfaces removed with a z-buffer at every sample.
///
/// - `positions`: #V x 3 vertex positions; the projected bounding box is fitted to the image.
/// - `triangles`: #F x 3, counter-clockwise seen from outside (back faces are drawn darker).
/// - `options.view` chooses the direction; shading is [`Lighting`] with a headlight.
///
/// Fails with [`VizError`] when a triangle indexes a missing vertex, a position is not finite, an array
/// of the colouring has the wrong length, the view is degenerate, or an option is out of range.
pub fn render_surface(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    coloring: &Coloring<'_>,
    options: &SurfaceOptions,
) -> Result<Picture, VizError> {
    check_surface(positions, triangles, options.supersample)?;
    let painter = Painter::new(coloring, positions.len(), triangles.len(), &options.scale)?;
    let mut pixmap = Picture::blank(options.width, options.height)?;
    pixmap.fill(options.background.to_skia());
    let ink = ink(options.background);
    let margin = options.margin as f32;
    let bar = (coloring.is_scalar() && options.colorbar)
        .then(|| ColorBar::new(&options.scale, options.width, options.height));
    let bar_w = bar.as_ref().map_or(0.0, |b| b.width() + margin);
    let top = margin + title_space(&options.title, options.width, options.height);
    let area = [
        f64::from(margin),
        f64::from(top),
        f64::from(options.width as f32 - margin - bar_w),
        f64::from(options.height as f32 - margin),
    ];
    let (right, up, forward) = options.view.basis()?;
    let (lo, hi) = bounds_3d(positions);
    let centre = [
        0.5 * (lo[0] + hi[0]),
        0.5 * (lo[1] + hi[1]),
        0.5 * (lo[2] + hi[2]),
    ];
    let mut frame = Frame {
        origin: centre,
        right,
        up,
        forward,
        scale: 1.0,
        centre_px: [0.5 * (area[0] + area[2]), 0.5 * (area[1] + area[3])],
    };
    // Fit the projected extent, centred.
    let (mut xr, mut yr) = (
        [f64::INFINITY, f64::NEG_INFINITY],
        [f64::INFINITY, f64::NEG_INFINITY],
    );
    for &p in positions {
        let d = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
        let (x, y) = (dot(d, right), dot(d, up));
        xr = [xr[0].min(x), xr[1].max(x)];
        yr = [yr[0].min(y), yr[1].max(y)];
    }
    if positions.is_empty() {
        xr = [0.0, 1.0];
        yr = [0.0, 1.0];
    }
    frame = frame.with_fit(xr[1] - xr[0], yr[1] - yr[0], area);
    frame.centre_px[0] -= frame.scale * 0.5 * (xr[0] + xr[1]);
    frame.centre_px[1] += frame.scale * 0.5 * (yr[0] + yr[1]);

    let shading = Shading::new(positions, triangles, options.lighting);
    draw_view(
        &mut pixmap,
        [0, 0, options.width, options.height],
        &frame,
        &Model {
            positions,
            triangles,
            painter: &painter,
            shading: &shading,
            flipped: None,
        },
        options.supersample,
        options.edges,
    )?;
    if let Some(bar) = &bar {
        bar.draw_at_right(
            &mut pixmap,
            (options.width, options.height),
            margin,
            top,
            ink,
        );
    }
    draw_title(&mut pixmap, &options.title, margin, ink);
    Ok(Picture::new(pixmap, vec![frame]))
}

/// Options of [`render_sphere`].
#[derive(Clone, Debug, PartialEq)]
pub struct SphereOptions {
    /// Image size, background, view (of the left picture; the right one looks the opposite way), lighting,
    /// edges, colour scale, colour bar and title. Default 1600 x 800.
    pub surface: SurfaceOptions,
    /// Fill faces whose normal points into the sphere (normal . centroid <= 0) with `flip_color`
    /// (default true).
    pub highlight_flips: bool,
    /// Colour of flipped faces (default magenta).
    pub flip_color: Rgb,
    /// Draw the outline of the unit sphere around each view and label the views (default true).
    pub outline: bool,
}

impl Default for SphereOptions {
    fn default() -> Self {
        SphereOptions {
            surface: SurfaceOptions {
                width: 1600,
                height: 800,
                ..SurfaceOptions::default()
            },
            highlight_flips: true,
            flip_color: Rgb::hex(0xff00d4),
            outline: true,
        }
    }
}

/// Draws a map onto the unit sphere from two opposite sides, side by side: on the left as seen along
/// `options.surface.view`, on the right from the antipodal direction (so together they show every face),
/// with faces filled by `coloring` (per-face distortion, a per-vertex overlay such as sulcal depth
/// interpolated per pixel, a texture) and a colour bar for scalars.
///
/// - `positions`: #V x 3 points on (or near) the unit sphere centred at the origin; both views share one
///   scale, the larger of 1 and the largest |p|.
/// - `triangles`: #F x 3, counter-clockwise seen from outside. Faces facing inward count as flipped.
///
/// Fails as [`render_surface`] does.
pub fn render_sphere(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    coloring: &Coloring<'_>,
    options: &SphereOptions,
) -> Result<Picture, VizError> {
    let so = &options.surface;
    check_surface(positions, triangles, so.supersample)?;
    let painter = Painter::new(coloring, positions.len(), triangles.len(), &so.scale)?;
    let mut pixmap = Picture::blank(so.width, so.height)?;
    pixmap.fill(so.background.to_skia());
    let ink = ink(so.background);
    let margin = so.margin as f32;
    let text_h = text_height(so.width, so.height);
    let bar = (coloring.is_scalar() && so.colorbar)
        .then(|| ColorBar::new(&so.scale, so.width, so.height));
    let bar_w = bar.as_ref().map_or(0.0, |b| b.width() + margin);
    let top = margin + title_space(&so.title, so.width, so.height);
    let flipped: Vec<bool> = triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            let n = cross(sub(b, a), sub(c, a));
            let centroid = [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]];
            options.highlight_flips && dot(n, centroid) <= 0.0
        })
        .collect();
    let flip_count = flipped.iter().filter(|&&f| f).count();
    let bottom_text = if options.outline || flip_count > 0 {
        text_h * 2.2
    } else {
        0.0
    };
    let radius = positions
        .iter()
        .map(|p| dot(*p, *p).sqrt())
        .fold(1.0f64, f64::max);
    let usable_w = so.width as f32 - 2.0 * margin - bar_w;
    let half_w = (usable_w - margin) * 0.5;
    let view_h = so.height as f32 - top - margin - bottom_text;
    let side = f64::from(half_w.min(view_h).max(1.0));
    let shading = Shading::new(positions, triangles, so.lighting);
    let model = Model {
        positions,
        triangles,
        painter: &painter,
        shading: &shading,
        flipped: Some((&flipped, options.flip_color.to_f32())),
    };
    let mut frames = Vec::with_capacity(2);
    for (k, view) in [so.view, so.view.opposite()].iter().enumerate() {
        let (right, up, forward) = view.basis()?;
        let cx =
            f64::from(margin) + f64::from(half_w + margin) * k as f64 + 0.5 * f64::from(half_w);
        let cy = f64::from(top) + 0.5 * f64::from(view_h);
        let frame = Frame {
            origin: [0.0; 3],
            right,
            up,
            forward,
            scale: 0.5 * side / radius * 0.98,
            centre_px: [cx, cy],
        };
        draw_view(
            &mut pixmap,
            [0, 0, so.width, so.height],
            &frame,
            &model,
            so.supersample,
            so.edges,
        )?;
        if options.outline {
            outline_circle(&mut pixmap, frame.centre_px, frame.scale, ink);
            let label = if k == 0 { "FRONT" } else { "BACK" };
            draw_text(
                &mut pixmap,
                label,
                cx as f32,
                (cy + frame.scale * radius) as f32 + text_h * 1.7,
                TextStyle {
                    height: text_h,
                    color: ink,
                    anchor: TextAnchor::Centre,
                    rotate_deg: 0.0,
                },
            );
        }
        frames.push(frame);
    }
    if let Some(bar) = &bar {
        bar.draw_at_right(&mut pixmap, (so.width, so.height), margin, top, ink);
    }
    if flip_count > 0 {
        draw_flip_note(
            &mut pixmap,
            flip_count,
            options.flip_color,
            margin,
            so.height as f32 - margin,
            text_h,
            ink,
        );
    }
    draw_title(&mut pixmap, &so.title, margin, ink);
    Ok(Picture::new(pixmap, frames))
}

fn outline_circle(pixmap: &mut tiny_skia::Pixmap, centre: [f64; 2], r: f64, ink: Rgb) {
    let Some(path) =
        tiny_skia::PathBuilder::from_circle(centre[0] as f32, centre[1] as f32, r as f32)
    else {
        return;
    };
    let mut paint = tiny_skia::Paint::default();
    let mut c = ink.to_skia();
    c.set_alpha(0.35);
    paint.set_color(c);
    paint.anti_alias = true;
    let stroke = tiny_skia::Stroke {
        width: 1.0,
        ..tiny_skia::Stroke::default()
    };
    pixmap.stroke_path(
        &path,
        &paint,
        &stroke,
        tiny_skia::Transform::identity(),
        None,
    );
}

fn check_surface(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    supersample: u32,
) -> Result<(), VizError> {
    check_supersample(supersample)?;
    check_mesh(positions.len(), triangles)?;
    if let Some(i) = positions
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()))
    {
        return Err(VizError::NonFinite {
            what: "vertex",
            index: i,
        });
    }
    Ok(())
}

fn bounds_3d(positions: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if positions.is_empty() {
        ([0.0; 3], [0.0; 3])
    } else {
        (lo, hi)
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Face normals (unit) and, for smooth shading, area-weighted vertex normals (unit).
struct Shading {
    face_normals: Vec<[f64; 3]>,
    vertex_normals: Vec<[f64; 3]>,
    lighting: Lighting,
}

impl Shading {
    fn new(positions: &[[f64; 3]], triangles: &[[u32; 3]], lighting: Lighting) -> Self {
        let raw: Vec<[f64; 3]> = triangles
            .par_iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| positions[v as usize]);
                cross(sub(b, a), sub(c, a))
            })
            .collect();
        let mut vertex_normals = Vec::new();
        if lighting.smooth {
            // Sequential accumulation: the sums do not depend on the thread count.
            vertex_normals = vec![[0.0; 3]; positions.len()];
            for (t, n) in triangles.iter().zip(&raw) {
                for &v in t {
                    let acc = &mut vertex_normals[v as usize];
                    acc[0] += n[0];
                    acc[1] += n[1];
                    acc[2] += n[2];
                }
            }
            vertex_normals
                .par_iter_mut()
                .for_each(|n| *n = normalize(*n).unwrap_or([0.0; 3]));
        }
        let face_normals = raw
            .into_par_iter()
            .map(|n| normalize(n).unwrap_or([0.0; 3]))
            .collect();
        Shading {
            face_normals,
            vertex_normals,
            lighting,
        }
    }
}

/// Everything `draw_view` needs about the surface.
struct Model<'a> {
    positions: &'a [[f64; 3]],
    triangles: &'a [[u32; 3]],
    painter: &'a Painter<'a>,
    shading: &'a Shading,
    /// Per-face flip flags and the flip colour.
    flipped: Option<(&'a [bool], [f32; 3])>,
}

/// Rasterizes the shaded surface through `frame` into `area` of `pixmap`, with a z-buffer.
fn draw_view(
    pixmap: &mut tiny_skia::Pixmap,
    area: [u32; 4],
    frame: &Frame,
    model: &Model<'_>,
    supersample: u32,
    edges: Option<EdgeStyle>,
) -> Result<(), VizError> {
    let screen: Vec<[f64; 3]> = model
        .positions
        .par_iter()
        .map(|&p| {
            let q = frame.to_pixel(p);
            [q[0], q[1], frame.depth(p)]
        })
        .collect();
    let shading = model.shading;
    let light = shading.lighting;
    let to_viewer = [-frame.forward[0], -frame.forward[1], -frame.forward[2]];
    let triangles = model.triangles;
    let shininess = light.shininess.round().clamp(1.0, 1000.0) as i32;
    draw_scene(
        pixmap,
        area,
        &Scene {
            vertices: &screen,
            triangles,
            depth_test: true,
            visible: None,
        },
        supersample,
        |frag| {
            let t = triangles[frag.face];
            let face_n = shading.face_normals[frag.face];
            let front = dot(face_n, to_viewer) >= 0.0;
            // Flipped faces keep their full brightness, so the flip colour reads on either side.
            let flipped = model.flipped.filter(|(flags, _)| flags[frag.face]);
            let base = match flipped {
                Some((_, color)) => color,
                None => model.painter.color(t, frag),
            };
            let mut n = if light.smooth {
                let b = frag.bary;
                let [p, q, r] = t.map(|v| shading.vertex_normals[v as usize]);
                let m = [
                    b[0] * p[0] + b[1] * q[0] + b[2] * r[0],
                    b[0] * p[1] + b[1] * q[1] + b[2] * r[1],
                    b[0] * p[2] + b[1] * q[2] + b[2] * r[2],
                ];
                normalize(m).unwrap_or(face_n)
            } else {
                face_n
            };
            if !front {
                n = [-n[0], -n[1], -n[2]];
            }
            let ndl = dot(n, to_viewer).max(0.0);
            let mut k = light.ambient + light.diffuse * ndl;
            let mut spec = if light.specular > 0.0 {
                light.specular * ndl.powi(shininess)
            } else {
                0.0
            };
            if !front && flipped.is_none() {
                k *= light.back_face;
                spec *= light.back_face;
            }
            let (k, spec) = (k as f32, spec as f32);
            let mut c = [
                (base[0] * k + spec).min(1.0),
                (base[1] * k + spec).min(1.0),
                (base[2] * k + spec).min(1.0),
            ];
            if let Some(e) = &edges {
                c = apply_edges(c, frag, e, supersample);
            }
            c
        },
    )
}
