//! A small stroke font: digits, upper-case letters and a few signs, drawn as polylines.
//!
//! Glyphs live on a grid 4 units wide and 6 units tall (cap height), baseline at y = 0, y up. Lower-case
//! letters are drawn as upper case; a character without a glyph is drawn as an empty box.

use tiny_skia::{LineCap, LineJoin, Paint, PathBuilder, Pixmap, Stroke, Transform};

use crate::Rgb;

/// Where a string is anchored relative to the point given to the text functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TextAnchor {
    /// The point is the left end of the baseline.
    #[default]
    Left,
    /// The point is the middle of the baseline.
    Centre,
    /// The point is the right end of the baseline.
    Right,
}

type Glyph = &'static [&'static [(f32, f32)]];

/// The closed loop of `0`, `O` and `Q`.
const RING: &[(f32, f32)] = &[
    (0., 1.),
    (0., 5.),
    (1., 6.),
    (3., 6.),
    (4., 5.),
    (4., 1.),
    (3., 0.),
    (1., 0.),
    (0., 1.),
];
/// The stem and upper bowl of `B`, `P` and `R`.
const BOWL: &[(f32, f32)] = &[
    (0., 0.),
    (0., 6.),
    (3., 6.),
    (4., 5.),
    (4., 4.),
    (3., 3.),
    (0., 3.),
];
const ZERO: Glyph = &[RING];
const BOX: Glyph = &[&[(0., 0.), (0., 6.), (4., 6.), (4., 0.), (0., 0.)]];

fn glyph(c: char) -> Glyph {
    match c.to_ascii_uppercase() {
        ' ' => &[],
        '0' | 'O' => ZERO,
        '1' => &[&[(1., 5.), (2., 6.), (2., 0.)], &[(1., 0.), (3., 0.)]],
        '2' => &[&[
            (0., 5.),
            (1., 6.),
            (3., 6.),
            (4., 5.),
            (4., 4.),
            (0., 0.),
            (4., 0.),
        ]],
        '3' => &[
            &[
                (0., 5.),
                (1., 6.),
                (3., 6.),
                (4., 5.),
                (4., 4.),
                (3., 3.),
                (4., 2.),
                (4., 1.),
                (3., 0.),
                (1., 0.),
                (0., 1.),
            ],
            &[(1.5, 3.), (3., 3.)],
        ],
        '4' => &[&[(3., 0.), (3., 6.), (0., 2.), (4., 2.)]],
        '5' => &[&[
            (4., 6.),
            (0., 6.),
            (0., 3.5),
            (3., 3.5),
            (4., 2.5),
            (4., 1.),
            (3., 0.),
            (1., 0.),
            (0., 1.),
        ]],
        '6' => &[&[
            (4., 5.),
            (3., 6.),
            (1., 6.),
            (0., 5.),
            (0., 1.),
            (1., 0.),
            (3., 0.),
            (4., 1.),
            (4., 2.5),
            (3., 3.5),
            (0., 3.5),
        ]],
        '7' => &[&[(0., 6.), (4., 6.), (1.5, 0.)]],
        '8' => &[&[
            (1., 3.),
            (0., 4.),
            (0., 5.),
            (1., 6.),
            (3., 6.),
            (4., 5.),
            (4., 4.),
            (3., 3.),
            (1., 3.),
            (0., 2.),
            (0., 1.),
            (1., 0.),
            (3., 0.),
            (4., 1.),
            (4., 2.),
            (3., 3.),
        ]],
        '9' => &[&[
            (0., 1.),
            (1., 0.),
            (3., 0.),
            (4., 1.),
            (4., 5.),
            (3., 6.),
            (1., 6.),
            (0., 5.),
            (0., 3.5),
            (1., 2.5),
            (4., 2.5),
        ]],
        '.' => &[&[(0.5, 0.), (0.5, 0.01)]],
        ',' => &[&[(1., 0.5), (0., -1.)]],
        ':' => &[&[(0.5, 0.), (0.5, 0.01)], &[(0.5, 4.), (0.5, 4.01)]],
        '-' => &[&[(0.5, 3.), (3.5, 3.)]],
        '+' => &[&[(0., 3.), (4., 3.)], &[(2., 1.), (2., 5.)]],
        '=' => &[&[(0.5, 2.), (3.5, 2.)], &[(0.5, 4.), (3.5, 4.)]],
        '/' => &[&[(0., 0.), (4., 6.)]],
        '^' => &[&[(0.5, 4.), (2., 6.), (3.5, 4.)]],
        '*' => &[
            &[(2., 1.5), (2., 4.5)],
            &[(0.7, 2.2), (3.3, 3.8)],
            &[(0.7, 3.8), (3.3, 2.2)],
        ],
        '_' => &[&[(0., -0.5), (4., -0.5)]],
        '<' => &[&[(4., 5.), (0., 3.), (4., 1.)]],
        '>' => &[&[(0., 5.), (4., 3.), (0., 1.)]],
        '(' => &[&[(2., 7.), (1., 5.5), (1., 0.5), (2., -1.)]],
        ')' => &[&[(0., 7.), (1., 5.5), (1., 0.5), (0., -1.)]],
        '%' => &[
            &[(0., 0.), (4., 6.)],
            &[(0.5, 5.), (0.5, 5.01)],
            &[(3.5, 1.), (3.5, 1.01)],
        ],
        'A' => &[
            &[(0., 0.), (0., 4.), (2., 6.), (4., 4.), (4., 0.)],
            &[(0., 2.5), (4., 2.5)],
        ],
        'B' => &[BOWL, &[(3., 3.), (4., 2.), (4., 1.), (3., 0.), (0., 0.)]],
        'C' => &[&[
            (4., 5.),
            (3., 6.),
            (1., 6.),
            (0., 5.),
            (0., 1.),
            (1., 0.),
            (3., 0.),
            (4., 1.),
        ]],
        'D' => &[&[
            (0., 0.),
            (0., 6.),
            (2., 6.),
            (4., 4.),
            (4., 2.),
            (2., 0.),
            (0., 0.),
        ]],
        'E' => &[
            &[(4., 6.), (0., 6.), (0., 0.), (4., 0.)],
            &[(0., 3.), (3., 3.)],
        ],
        'F' => &[&[(4., 6.), (0., 6.), (0., 0.)], &[(0., 3.), (3., 3.)]],
        'G' => &[&[
            (4., 5.),
            (3., 6.),
            (1., 6.),
            (0., 5.),
            (0., 1.),
            (1., 0.),
            (3., 0.),
            (4., 1.),
            (4., 3.),
            (2., 3.),
        ]],
        'H' => &[
            &[(0., 0.), (0., 6.)],
            &[(4., 0.), (4., 6.)],
            &[(0., 3.), (4., 3.)],
        ],
        'I' => &[
            &[(0.5, 0.), (2.5, 0.)],
            &[(0.5, 6.), (2.5, 6.)],
            &[(1.5, 0.), (1.5, 6.)],
        ],
        'J' => &[
            &[(1., 6.), (4., 6.)],
            &[(3., 6.), (3., 1.), (2., 0.), (1., 0.), (0., 1.)],
        ],
        'K' => &[
            &[(0., 0.), (0., 6.)],
            &[(4., 6.), (0., 2.)],
            &[(1.3, 3.3), (4., 0.)],
        ],
        'L' => &[&[(0., 6.), (0., 0.), (4., 0.)]],
        'M' => &[&[(0., 0.), (0., 6.), (2., 3.), (4., 6.), (4., 0.)]],
        'N' => &[&[(0., 0.), (0., 6.), (4., 0.), (4., 6.)]],
        'P' => &[BOWL],
        'Q' => &[RING, &[(2.5, 1.5), (4., 0.)]],
        'R' => &[BOWL, &[(2., 3.), (4., 0.)]],
        'S' => &[&[
            (4., 5.),
            (3., 6.),
            (1., 6.),
            (0., 5.),
            (0., 4.),
            (1., 3.),
            (3., 3.),
            (4., 2.),
            (4., 1.),
            (3., 0.),
            (1., 0.),
            (0., 1.),
        ]],
        'T' => &[&[(0., 6.), (4., 6.)], &[(2., 6.), (2., 0.)]],
        'U' => &[&[(0., 6.), (0., 1.), (1., 0.), (3., 0.), (4., 1.), (4., 6.)]],
        'V' => &[&[(0., 6.), (2., 0.), (4., 6.)]],
        'W' => &[&[(0., 6.), (1., 0.), (2., 4.), (3., 0.), (4., 6.)]],
        'X' => &[&[(0., 0.), (4., 6.)], &[(0., 6.), (4., 0.)]],
        'Y' => &[&[(0., 6.), (2., 3.), (4., 6.)], &[(2., 3.), (2., 0.)]],
        'Z' => &[&[(0., 6.), (4., 6.), (0., 0.), (4., 0.)]],
        _ => BOX,
    }
}

/// Horizontal advance of one character in grid units: its width plus a gap of 2.
fn advance(c: char) -> f32 {
    if c == ' ' {
        return 4.0;
    }
    let width = glyph(c)
        .iter()
        .flat_map(|line| line.iter())
        .fold(0.0f32, |m, &(x, _)| m.max(x));
    width.max(1.0) + 2.0
}

/// Width in pixels of `text` drawn with cap height `height` pixels (without the trailing gap).
pub fn text_width(text: &str, height: f32) -> f32 {
    let units: f32 = text.chars().map(advance).sum();
    ((units - 2.0).max(0.0)) * height / 6.0
}

/// A run of text to draw: cap height in pixels, colour, anchor and rotation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TextStyle {
    pub height: f32,
    pub color: Rgb,
    pub anchor: TextAnchor,
    /// Rotation in degrees, clockwise on screen (-90 reads bottom to top).
    pub rotate_deg: f32,
}

/// Draws `text` anchored at `(x, y)` on its baseline.
pub(crate) fn draw_text(pixmap: &mut Pixmap, text: &str, x: f32, y: f32, style: TextStyle) {
    let TextStyle {
        height,
        color,
        anchor,
        rotate_deg,
    } = style;
    let unit = height / 6.0;
    let start = match anchor {
        TextAnchor::Left => 0.0,
        TextAnchor::Centre => -0.5 * text_width(text, height),
        TextAnchor::Right => -text_width(text, height),
    };
    let mut pb = PathBuilder::new();
    let mut pen = start;
    for c in text.chars() {
        for line in glyph(c) {
            for (k, &(gx, gy)) in line.iter().enumerate() {
                let (px, py) = (pen + gx * unit, -gy * unit);
                if k == 0 {
                    pb.move_to(px, py);
                } else {
                    pb.line_to(px, py);
                }
            }
        }
        pen += advance(c) * unit;
    }
    let Some(path) = pb.finish() else {
        return;
    };
    let mut paint = Paint::default();
    paint.set_color(color.to_skia());
    paint.anti_alias = true;
    let stroke = Stroke {
        width: (height * 0.13).max(1.0),
        line_cap: LineCap::Round,
        line_join: LineJoin::Round,
        ..Stroke::default()
    };
    let transform = Transform::from_rotate(rotate_deg).post_translate(x, y);
    pixmap.stroke_path(&path, &paint, &stroke, transform, None);
}
