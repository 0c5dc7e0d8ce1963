//! The picture type and the world-to-pixel frames of its views.

use std::path::Path;

use tiny_skia::{PathBuilder, Pixmap};

use crate::VizError;

/// Largest side of a picture, in pixels.
pub(crate) const MAX_SIDE: u32 = 16384;

/// A finished picture: an RGBA image plus the frames that map world coordinates to its pixels.
#[derive(Clone, Debug)]
pub struct Picture {
    pixmap: Pixmap,
    frames: Vec<Frame>,
}

impl Picture {
    pub(crate) fn new(pixmap: Pixmap, frames: Vec<Frame>) -> Self {
        Picture { pixmap, frames }
    }

    /// A blank picture of `width` x `height` pixels; fails with [`VizError::ImageSize`] if a side is 0
    /// or larger than 16384.
    pub(crate) fn blank(width: u32, height: u32) -> Result<Pixmap, VizError> {
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
            return Err(VizError::ImageSize {
                width,
                height,
                max: MAX_SIDE,
            });
        }
        Pixmap::new(width, height).ok_or(VizError::ImageSize {
            width,
            height,
            max: MAX_SIDE,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.pixmap.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.pixmap.height()
    }

    /// The colour `[r, g, b, a]` of pixel `(x, y)` (x to the right, y down), or `None` outside the image.
    /// Pictures are opaque, so `a` is 255 and the channels are plain sRGB.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        let c = self.pixmap.pixel(x, y)?.demultiply();
        Some([c.red(), c.green(), c.blue(), c.alpha()])
    }

    /// The frames of the views drawn in this picture: one for a planar or surface picture, two (front,
    /// back) for a sphere picture. Use them to place your own marks on the picture.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The underlying `tiny-skia` pixmap, to draw more on it.
    pub fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }

    /// Mutable access to the underlying pixmap.
    pub fn pixmap_mut(&mut self) -> &mut Pixmap {
        &mut self.pixmap
    }

    /// The picture encoded as PNG.
    ///
    /// Fails with [`VizError::Png`] if the encoder fails.
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, VizError> {
        self.pixmap
            .encode_png()
            .map_err(|e| VizError::Png(e.to_string()))
    }

    /// Writes the picture as a PNG file at `path`.
    ///
    /// Fails with [`VizError::Png`] if encoding fails and [`VizError::Io`] if the file cannot be written.
    pub fn save_png<P: AsRef<Path>>(&self, path: P) -> Result<(), VizError> {
        let bytes = self.to_png_bytes()?;
        std::fs::write(path.as_ref(), bytes).map_err(|source| VizError::Io {
            path: path.as_ref().display().to_string(),
            source,
        })
    }
}

/// An orthographic frame: world point `p` goes to pixel
/// `centre_px + scale * ((p - origin) . right, -(p - origin) . up)` (x to the right, y down), and its depth
/// is `(p - origin) . forward` (larger is farther from the viewer).
///
/// For planar pictures `right = (1, 0, 0)`, `up = (0, 1, 0)` and planar points are `(x, y, 0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// World point drawn at `centre_px`.
    pub origin: [f64; 3],
    /// Unit vector drawn pointing right.
    pub right: [f64; 3],
    /// Unit vector drawn pointing up.
    pub up: [f64; 3],
    /// Unit viewing direction (away from the viewer), `right x up` reversed: `up x right`.
    pub forward: [f64; 3],
    /// Pixels per world unit.
    pub scale: f64,
    /// Pixel position of `origin`.
    pub centre_px: [f64; 2],
}

impl Frame {
    /// The planar frame that fits the box `[min, max]` into the pixel rectangle `area` = `[x0, y0, x1,
    /// y1]`, keeping the aspect ratio and centring the box. A box of zero extent gets scale 1.
    pub(crate) fn fit_planar(min: [f64; 2], max: [f64; 2], area: [f64; 4]) -> Frame {
        let frame = Frame {
            origin: [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), 0.0],
            right: [1.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            forward: [0.0, 0.0, -1.0],
            scale: 1.0,
            centre_px: [0.5 * (area[0] + area[2]), 0.5 * (area[1] + area[3])],
        };
        frame.with_fit(max[0] - min[0], max[1] - min[1], area)
    }

    /// This frame with the scale that fits an extent `w` x `h` (world units, measured along `right` and
    /// `up`) into `area`.
    pub(crate) fn with_fit(mut self, w: f64, h: f64, area: [f64; 4]) -> Frame {
        let (aw, ah) = ((area[2] - area[0]).max(1.0), (area[3] - area[1]).max(1.0));
        let sx = if w > 0.0 { aw / w } else { f64::INFINITY };
        let sy = if h > 0.0 { ah / h } else { f64::INFINITY };
        let s = sx.min(sy);
        self.scale = if s.is_finite() && s > 0.0 { s } else { 1.0 };
        self
    }

    /// Pixel position of the world point `p`.
    pub fn to_pixel(&self, p: [f64; 3]) -> [f64; 2] {
        let d = [
            p[0] - self.origin[0],
            p[1] - self.origin[1],
            p[2] - self.origin[2],
        ];
        [
            self.centre_px[0] + self.scale * dot(d, self.right),
            self.centre_px[1] - self.scale * dot(d, self.up),
        ]
    }

    /// Pixel position of the planar point `p` (taken as `(p[0], p[1], 0)`).
    pub fn to_pixel_2d(&self, p: [f64; 2]) -> [f64; 2] {
        self.to_pixel([p[0], p[1], 0.0])
    }

    /// Appends the planar polyline `points` to `pb` in pixels, as a new open subpath (close it
    /// with [`PathBuilder::close`] for a polygon).
    pub(crate) fn push_polyline(&self, pb: &mut PathBuilder, points: &[[f64; 2]]) {
        for (k, &p) in points.iter().enumerate() {
            let q = self.to_pixel_2d(p);
            if k == 0 {
                pb.move_to(q[0] as f32, q[1] as f32);
            } else {
                pb.line_to(q[0] as f32, q[1] as f32);
            }
        }
    }

    /// Depth of `p` along the viewing direction, in world units from `origin`.
    pub fn depth(&self, p: [f64; 3]) -> f64 {
        dot(
            [
                p[0] - self.origin[0],
                p[1] - self.origin[1],
                p[2] - self.origin[2],
            ],
            self.forward,
        )
    }
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn normalize(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(a, a).sqrt();
    if n > 0.0 && n.is_finite() {
        Some([a[0] / n, a[1] / n, a[2] / n])
    } else {
        None
    }
}
