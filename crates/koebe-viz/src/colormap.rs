//! Colours, colormaps and colour scales.

use crate::VizError;

/// An opaque sRGB colour, 8 bits per channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb {
    /// Red, 0..=255.
    pub r: u8,
    /// Green, 0..=255.
    pub g: u8,
    /// Blue, 0..=255.
    pub b: u8,
}

impl Rgb {
    /// The colour with the given channels.
    pub const fn new(r: u8, g: u8, b: u8) -> Self {
        Rgb { r, g, b }
    }

    /// The colour written as a hexadecimal literal `0xRRGGBB`.
    pub const fn hex(rgb: u32) -> Self {
        Rgb::new((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8)
    }

    /// White.
    pub const WHITE: Rgb = Rgb::new(255, 255, 255);
    /// Black.
    pub const BLACK: Rgb = Rgb::new(0, 0, 0);

    /// Channels scaled to `0.0..=1.0`.
    pub(crate) fn to_f32(self) -> [f32; 3] {
        [
            f32::from(self.r) / 255.0,
            f32::from(self.g) / 255.0,
            f32::from(self.b) / 255.0,
        ]
    }

    pub(crate) fn to_skia(self) -> tiny_skia::Color {
        tiny_skia::Color::from_rgba8(self.r, self.g, self.b, 255)
    }
}

/// A colormap: a map from `t` in `[0, 1]` to a colour, piecewise linear between tabulated stops.
///
/// The tables are sampled at evenly spaced stops; `eval(0.0)` and `eval(1.0)` return the first and last
/// stop exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Perceptually uniform dark violet -> blue -> green -> yellow (viridis-like). Good for any
    /// sequential quantity.
    Viridis,
    /// Sequential pale cream -> orange -> dark red. The light end stands for "no distortion": use it with
    /// a range starting at 1 for quasiconformal distortion, so a conformal map looks pale and the
    /// distorted faces stand out. The default.
    #[default]
    Distortion,
    /// Diverging blue -> white -> red, for signed quantities centred on zero (log area ratio, curvature,
    /// sulcal depth).
    Diverging,
    /// Black -> white.
    Gray,
}

const VIRIDIS: [u32; 9] = [
    0x440154, 0x472c7a, 0x3b518b, 0x2c718e, 0x21908d, 0x27ad81, 0x5cc863, 0xaadc32, 0xfde725,
];
const DISTORTION: [u32; 9] = [
    0xfffbe6, 0xffeda0, 0xfed976, 0xfeb24c, 0xfd8d3c, 0xfc4e2a, 0xe31a1c, 0xbd0026, 0x800026,
];
const DIVERGING: [u32; 9] = [
    0x2166ac, 0x4393c3, 0x92c5de, 0xd1e5f0, 0xf7f7f7, 0xfddbc7, 0xf4a582, 0xd6604d, 0xb2182b,
];
const GRAY: [u32; 2] = [0x000000, 0xffffff];

impl Colormap {
    fn table(self) -> &'static [u32] {
        match self {
            Colormap::Viridis => &VIRIDIS,
            Colormap::Distortion => &DISTORTION,
            Colormap::Diverging => &DIVERGING,
            Colormap::Gray => &GRAY,
        }
    }

    /// The colour at `t`, clamped to `[0, 1]`; NaN gives the low end.
    pub fn eval(self, t: f64) -> Rgb {
        let table = self.table();
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let last = table.len() - 1;
        let x = t * last as f64;
        let i = (x.floor() as usize).min(last);
        if i == last {
            return Rgb::hex(table[last]);
        }
        let s = x - i as f64;
        let (a, b) = (Rgb::hex(table[i]), Rgb::hex(table[i + 1]));
        let mix = |p: u8, q: u8| (f64::from(p) + s * (f64::from(q) - f64::from(p))).round() as u8;
        Rgb::new(mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b))
    }
}

/// A colormap over a value range, with the label printed over the colour bar.
///
/// Values below `min` get the low end of the map, values above `max` the high end; NaN values are drawn
/// in [`ColorScale::missing`].
#[derive(Clone, Debug, PartialEq)]
pub struct ColorScale {
    /// The colormap.
    pub colormap: Colormap,
    /// Value drawn at the low end.
    pub min: f64,
    /// Value drawn at the high end.
    pub max: f64,
    /// Title of the colour bar (upper case reads best in the built-in font); empty for none.
    pub label: String,
    /// Colour for NaN values.
    pub missing: Rgb,
}

impl Default for ColorScale {
    /// Quasiconformal distortion from 1 (conformal, pale) to 2 (dark red).
    fn default() -> Self {
        ColorScale {
            colormap: Colormap::Distortion,
            min: 1.0,
            max: 2.0,
            label: "QC DISTORTION".to_string(),
            missing: Rgb::hex(0x9a9a9a),
        }
    }
}

impl ColorScale {
    /// The scale `colormap` over `[min, max]` with a colour bar title.
    pub fn new(colormap: Colormap, min: f64, max: f64, label: &str) -> Self {
        ColorScale {
            colormap,
            min,
            max,
            label: label.to_string(),
            ..ColorScale::default()
        }
    }

    /// The colour of `value`.
    pub fn color(&self, value: f64) -> Rgb {
        if value.is_nan() {
            return self.missing;
        }
        self.colormap
            .eval((value - self.min) / (self.max - self.min))
    }

    /// Fails unless `min < max`, both finite.
    pub(crate) fn validate(&self) -> Result<(), VizError> {
        if self.min.is_finite() && self.max.is_finite() && self.min < self.max {
            Ok(())
        } else {
            Err(VizError::InvalidOption {
                name: "scale",
                reason: format!(
                    "range [{}, {}] must be finite with min < max",
                    self.min, self.max
                ),
            })
        }
    }
}

/// Round tick values covering `[min, max]`: multiples of 1, 2, 2.5 or 5 times a power of ten, about
/// `target` of them (at least two when the range is not empty). Returns the ticks and the number of
/// decimals needed to print them.
pub fn nice_ticks(min: f64, max: f64, target: usize) -> (Vec<f64>, usize) {
    if !(min.is_finite() && max.is_finite()) || max <= min {
        return (Vec::new(), 0);
    }
    let raw = (max - min) / target.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let mut step = power;
    let mut decimals_extra = 0;
    for (m, extra) in [(1.0, 0), (2.0, 0), (2.5, 1), (5.0, 0), (10.0, 0)] {
        step = m * power;
        decimals_extra = extra;
        if step >= raw * 0.999 {
            break;
        }
    }
    let decimals = (-(step.log10().floor()) as i64 + decimals_extra).max(0) as usize;
    let first = (min / step - 1e-9).ceil() as i64;
    let last = (max / step + 1e-9).floor() as i64;
    let ticks = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                v
            }
        })
        .collect();
    (ticks, decimals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_are_table_ends() {
        assert_eq!(Colormap::Viridis.eval(0.0), Rgb::hex(0x440154));
        assert_eq!(Colormap::Viridis.eval(1.0), Rgb::hex(0xfde725));
        assert_eq!(Colormap::Viridis.eval(2.0), Rgb::hex(0xfde725));
        assert_eq!(Colormap::Distortion.eval(-1.0), Rgb::hex(0xfffbe6));
        assert_eq!(Colormap::Diverging.eval(0.5), Rgb::hex(0xf7f7f7));
        assert_eq!(Colormap::Gray.eval(0.5), Rgb::new(128, 128, 128));
    }

    #[test]
    fn ticks_are_round() {
        let close = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
        };
        let (t, d) = nice_ticks(1.0, 2.0, 5);
        assert!(close(&t, &[1.0, 1.2, 1.4, 1.6, 1.8, 2.0]), "{t:?}");
        assert_eq!(d, 1);
        let (t, d) = nice_ticks(-0.5, 0.5, 4);
        assert!(close(&t, &[-0.5, -0.25, 0.0, 0.25, 0.5]), "{t:?}");
        assert_eq!(d, 2);
        let (t, d) = nice_ticks(0.0, 300.0, 5);
        assert!(close(&t, &[0.0, 100.0, 200.0, 300.0]), "{t:?}");
        assert_eq!(d, 0);
    }
}
