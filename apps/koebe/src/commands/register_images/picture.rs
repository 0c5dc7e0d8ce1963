//! The picture of an image registration: the moving, fixed and warped images side by side, then
//! |mu| of the map on the fixed image with the moving image's grid pulled back over it (lines
//! every 16 pixels of the moving image); landmarks marked in red (moving points on the moving
//! image, fixed points on the others).

use anyhow::{Context, Result};
use image::{Rgb, RgbImage};
use koebe_job::{RegisterImagesInput, RegisterImagesOutcome};
use koebe_viz::Colormap;
use std::path::Path;

/// Longer side of each panel, in pixels.
const PANEL: usize = 384;

/// Gap between panels, in pixels.
const GAP: usize = 8;

/// Pixels of the moving image between the lines of the pulled-back grid.
const GRID: f64 = 16.0;

/// Writes the four panels of the registration `outcome` of `input` as one PNG.
pub fn draw(
    path: &Path,
    input: &RegisterImagesInput<'_>,
    outcome: &RegisterImagesOutcome,
) -> Result<()> {
    let (moving, fixed) = (input.images.from, input.images.onto);
    let (warped, registration) = (&outcome.warped, &outcome.registration);
    let (w, h) = (fixed.width(), fixed.height());
    let zoom = PANEL as f64 / w.max(h) as f64;
    let (pw, ph) = (
        ((w as f64 * zoom).round() as usize).max(1),
        ((h as f64 * zoom).round() as usize).max(1),
    );
    let mut canvas =
        RgbImage::from_pixel((4 * pw + 3 * GAP) as u32, ph as u32, Rgb([255, 255, 255]));
    // The point of the fixed (and moving) image under the centre of panel pixel (i, j).
    let source = |i: usize, j: usize| {
        [
            ((i as f64 + 0.5) / zoom - 0.5).clamp(0.0, (w - 1) as f64),
            ((j as f64 + 0.5) / zoom - 0.5).clamp(0.0, (h - 1) as f64),
        ]
    };
    let grey = |v: f64| {
        let g = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        Rgb([g, g, g])
    };
    let modulus = registration.mu_modulus_per_pixel();
    let top = modulus.iter().copied().fold(0.0, f64::max).max(1e-3);
    for j in 0..ph {
        for i in 0..pw {
            let p = source(i, j);
            for (panel, image) in [moving, fixed, warped].into_iter().enumerate() {
                let x = panel * (pw + GAP) + i;
                canvas.put_pixel(x as u32, j as u32, grey(image.sample(p[0], p[1]).0));
            }
            let pixel = (p[1].round() as usize) * w + p[0].round() as usize;
            let c = Colormap::Viridis.eval(modulus[pixel] / top);
            let q = registration.map_point(p);
            // A line where the pulled-back moving-image coordinate crosses a multiple of GRID.
            let step = 1.0 / zoom;
            let crosses =
                |t: f64| ((t + 0.5 * step) / GRID).floor() != ((t - 0.5 * step) / GRID).floor();
            let colour = if crosses(q[0]) || crosses(q[1]) {
                Rgb([255, 255, 255])
            } else {
                Rgb([c.r, c.g, c.b])
            };
            canvas.put_pixel((3 * (pw + GAP) + i) as u32, j as u32, colour);
        }
    }
    for l in input.landmarks {
        let (m, f) = (l.moving, l.fixed);
        for (panel, p) in [(0, m), (1, f), (2, f), (3, f)] {
            mark(
                &mut canvas,
                panel * (pw + GAP),
                [p[0] * zoom, p[1] * zoom],
                pw,
                ph,
            );
        }
    }
    canvas
        .save(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// A small red cross at `p` (panel pixels) in the panel starting at column `left`.
fn mark(canvas: &mut RgbImage, left: usize, p: [f64; 2], pw: usize, ph: usize) {
    let (cx, cy) = (p[0].round() as i64, p[1].round() as i64);
    for d in -4i64..=4 {
        for (x, y) in [(cx + d, cy), (cx, cy + d)] {
            if x >= 0 && y >= 0 && (x as usize) < pw && (y as usize) < ph {
                canvas.put_pixel((left + x as usize) as u32, y as u32, Rgb([230, 30, 30]));
            }
        }
    }
}
