//! Colour bars, notes and titles drawn next to the pictures.

use tiny_skia::{Paint, PathBuilder, Pixmap, PremultipliedColorU8, Rect, Stroke, Transform};

use crate::colormap::nice_ticks;
use crate::font::{draw_text, text_width, TextAnchor, TextStyle};
use crate::{ColorScale, Rgb};

/// Cap height of legend text for a picture of the given size.
pub(crate) fn text_height(width: u32, height: u32) -> f32 {
    (width.min(height) as f32 * 0.021).clamp(9.0, 40.0)
}

/// Black or white, whichever reads on `background`.
pub(crate) fn ink(background: Rgb) -> Rgb {
    let l = 0.2126 * f32::from(background.r)
        + 0.7152 * f32::from(background.g)
        + 0.0722 * f32::from(background.b);
    if l > 140.0 {
        Rgb::hex(0x1a1a1a)
    } else {
        Rgb::hex(0xf0f0f0)
    }
}

/// A vertical colour bar: rotated title, the gradient with a frame, ticks and tick labels.
pub(crate) struct ColorBar<'a> {
    scale: &'a ColorScale,
    text_h: f32,
    bar_w: f32,
    gap: f32,
    tick_len: f32,
    ticks: Vec<(f64, String)>,
    label_w: f32,
}

impl<'a> ColorBar<'a> {
    /// Measures the colour bar for `scale` on a picture of `width` x `height` pixels.
    pub(crate) fn new(scale: &'a ColorScale, width: u32, height: u32) -> Self {
        let text_h = text_height(width, height);
        let (values, decimals) = nice_ticks(scale.min, scale.max, 5);
        let ticks: Vec<(f64, String)> = values
            .into_iter()
            .map(|v| (v, format!("{v:.decimals$}")))
            .collect();
        let label_w = ticks
            .iter()
            .map(|(_, s)| text_width(s, text_h))
            .fold(0.0, f32::max);
        ColorBar {
            scale,
            text_h,
            bar_w: (text_h * 1.3).round(),
            gap: (text_h * 0.6).round(),
            tick_len: (text_h * 0.35).round(),
            ticks,
            label_w,
        }
    }

    fn title_w(&self) -> f32 {
        if self.scale.label.is_empty() {
            0.0
        } else {
            self.text_h + self.gap
        }
    }

    /// Width of the whole colour bar column in pixels.
    pub(crate) fn width(&self) -> f32 {
        self.title_w() + self.bar_w + self.tick_len + self.gap * 0.5 + self.label_w
    }

    /// Draws the colour bar at the right edge of a `width` by `height` picture, inside `margin`,
    /// its gradient over the middle 70% of the rows between `top` and the bottom margin.
    pub(crate) fn draw_at_right(
        &self,
        pixmap: &mut Pixmap,
        (width, height): (u32, u32),
        margin: f32,
        top: f32,
        ink: Rgb,
    ) {
        let span = height as f32 - top - margin;
        let x0 = width as f32 - margin - self.width();
        self.draw(pixmap, x0, top + 0.15 * span, top + 0.85 * span, ink);
    }

    /// Draws the colour bar in the column starting at `x0`, the gradient spanning rows `y0..y1`.
    pub(crate) fn draw(&self, pixmap: &mut Pixmap, x0: f32, y0: f32, y1: f32, ink: Rgb) {
        let bx = (x0 + self.title_w()).round();
        let (top, bottom) = (y0.round().max(0.0), y1.round().min(pixmap.height() as f32));
        if bottom - top < 2.0 {
            return;
        }
        let (top, bottom) = (top as u32, bottom as u32);
        let rows = bottom - top;
        let (xa, xb) = (
            bx.max(0.0) as u32,
            ((bx + self.bar_w).max(0.0) as u32).min(pixmap.width()),
        );
        let pw = pixmap.width() as usize;
        let pixels = pixmap.pixels_mut();
        for y in top..bottom {
            // Top row is exactly the high end of the map, bottom row exactly the low end.
            let t = f64::from(bottom - 1 - y) / f64::from(rows - 1);
            let c = self.scale.colormap.eval(t);
            for x in xa..xb {
                if let (Some(p), Some(c)) = (
                    pixels.get_mut(y as usize * pw + x as usize),
                    PremultipliedColorU8::from_rgba(c.r, c.g, c.b, 255),
                ) {
                    *p = c;
                }
            }
        }
        let mut paint = Paint::default();
        paint.set_color(ink.to_skia());
        paint.anti_alias = true;
        let frame = Rect::from_xywh(
            xa as f32 - 0.5,
            top as f32 - 0.5,
            xb.saturating_sub(xa) as f32 + 1.0,
            rows as f32 + 1.0,
        );
        let stroke = Stroke {
            width: 1.0,
            ..Stroke::default()
        };
        if let Some(rect) = frame {
            let path = PathBuilder::from_rect(rect);
            pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
        let style = TextStyle {
            height: self.text_h,
            color: ink,
            anchor: TextAnchor::Left,
            rotate_deg: 0.0,
        };
        let span = self.scale.max - self.scale.min;
        let mut ticks = PathBuilder::new();
        let xr = xb as f32 + 0.5;
        for (v, label) in &self.ticks {
            let t = ((v - self.scale.min) / span) as f32;
            let y = (bottom - 1) as f32 - t * (rows - 1) as f32 + 0.5;
            ticks.move_to(xr, y);
            ticks.line_to(xr + self.tick_len, y);
            draw_text(
                pixmap,
                label,
                xr + self.tick_len + self.gap * 0.5,
                y + 0.5 * self.text_h,
                style,
            );
        }
        if let Some(path) = ticks.finish() {
            pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
        if !self.scale.label.is_empty() {
            draw_text(
                pixmap,
                &self.scale.label,
                x0 + self.text_h,
                0.5 * (top as f32 + bottom as f32),
                TextStyle {
                    anchor: TextAnchor::Centre,
                    rotate_deg: -90.0,
                    ..style
                },
            );
        }
    }
}

/// Draws a swatch of `color` and "FLIPPED FACES: n" with its lower-left corner at `(x, y)`.
pub(crate) fn draw_flip_note(
    pixmap: &mut Pixmap,
    count: usize,
    color: Rgb,
    x: f32,
    y: f32,
    text_h: f32,
    ink: Rgb,
) {
    let mut paint = Paint::default();
    paint.set_color(color.to_skia());
    if let Some(rect) = Rect::from_xywh(x, y - text_h, text_h, text_h) {
        pixmap.fill_rect(rect, &paint, Transform::identity(), None);
    }
    let noun = if count == 1 { "FACE" } else { "FACES" };
    draw_text(
        pixmap,
        &format!("FLIPPED {noun}: {count}"),
        x + text_h * 1.6,
        y,
        TextStyle {
            height: text_h,
            color: ink,
            anchor: TextAnchor::Left,
            rotate_deg: 0.0,
        },
    );
}

/// Draws a title centred at the top of the picture; returns the height it takes.
pub(crate) fn draw_title(pixmap: &mut Pixmap, title: &str, margin: f32, ink: Rgb) -> f32 {
    if title.is_empty() {
        return 0.0;
    }
    let h = text_height(pixmap.width(), pixmap.height()) * 1.3;
    draw_text(
        pixmap,
        title,
        0.5 * pixmap.width() as f32,
        margin + h,
        TextStyle {
            height: h,
            color: ink,
            anchor: TextAnchor::Centre,
            rotate_deg: 0.0,
        },
    );
    h * 2.0
}

/// Space a title of `title` takes at the top, without drawing it.
pub(crate) fn title_space(title: &str, width: u32, height: u32) -> f32 {
    if title.is_empty() {
        0.0
    } else {
        text_height(width, height) * 2.6
    }
}
