//! Procedural textures evaluated at texture coordinates: checkerboards and polar grids.

use crate::raster::floor_i64;
use crate::{Rgb, VizError};

/// The pattern of a [`Texture`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pattern {
    /// Squares aligned with the u and v axes, `squares` of them across the larger side of the bounding
    /// box of the texture coordinates, the first square starting at its lower-left corner. A conformal map
    /// keeps them square.
    Checkerboard {
        /// Squares across the larger side of the uv bounding box (at least 1).
        squares: u32,
    },
    /// Squares of a fixed `side` aligned with the u and v axes, one corner at `origin`, whatever
    /// the range of the texture coordinates: a pattern periodic under translations by multiples of
    /// `2 side`, so that it matches across the copies of a periodic layout (a flat torus in lattice
    /// coordinates with an even number of squares per period).
    AnchoredCheckerboard {
        /// A corner of the squares, in texture coordinates.
        origin: [f64; 2],
        /// Side of the squares (finite, > 0).
        side: f64,
    },
    /// Cells between `rings` circles and `rays` rays around `centre`, coloured alternately. The rings
    /// split evenly the range of distances of the texture coordinates from `centre` (from 0 for a disk,
    /// from the inner radius for an annulus). With `logarithmic` the rings are spaced
    /// evenly in log r with ratio `exp(2 pi / rays)`, so that every cell is a conformal square (the image
    /// of a square under the exponential map); inside the innermost ring one colour fills the disk.
    PolarGrid {
        /// Number of rings (at least 1).
        rings: u32,
        /// Number of rays (at least 1; an even number keeps the alternation consistent around the circle).
        rays: u32,
        /// Centre of the rings, in texture coordinates.
        centre: [f64; 2],
        /// Space the rings evenly in log r instead of r.
        logarithmic: bool,
    },
}

/// A two-colour procedural texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texture {
    /// The pattern.
    pub pattern: Pattern,
    /// Colour of the cells with even parity (the one containing the uv box corner, or the ring nearest
    /// the centre, first ray).
    pub light: Rgb,
    /// Colour of the other cells.
    pub dark: Rgb,
}

impl Default for Texture {
    /// A checkerboard of 16 squares across.
    fn default() -> Self {
        Texture::checkerboard(16)
    }
}

impl Texture {
    const LIGHT: Rgb = Rgb::hex(0xf3efe4);
    const DARK: Rgb = Rgb::hex(0x2f5d8c);

    /// The texture drawing `pattern` in the default light and dark colours.
    pub fn of(pattern: Pattern) -> Self {
        Texture {
            pattern,
            light: Texture::LIGHT,
            dark: Texture::DARK,
        }
    }

    /// A checkerboard with `squares` squares across the uv bounding box.
    pub fn checkerboard(squares: u32) -> Self {
        Texture::of(Pattern::Checkerboard { squares })
    }

    /// A checkerboard of squares of side `side` with a corner at `origin`
    /// ([`Pattern::AnchoredCheckerboard`]).
    pub fn anchored_checkerboard(origin: [f64; 2], side: f64) -> Self {
        Texture::of(Pattern::AnchoredCheckerboard { origin, side })
    }

    /// A polar grid of `rings` evenly spaced rings and `rays` rays around the origin.
    pub fn polar_grid(rings: u32, rays: u32) -> Self {
        Texture::polar(rings, rays, false)
    }

    /// A polar grid of `rings` rings evenly spaced in `log r` and `rays` rays around the origin.
    pub fn log_polar_grid(rings: u32, rays: u32) -> Self {
        Texture::polar(rings, rays, true)
    }

    fn polar(rings: u32, rays: u32, logarithmic: bool) -> Self {
        Texture::of(Pattern::PolarGrid {
            rings,
            rays,
            centre: [0.0, 0.0],
            logarithmic,
        })
    }

    /// Binds the pattern to the texture coordinates it will be evaluated on (their bounding box or radius).
    /// Fails with [`VizError::InvalidOption`] on zero squares, rings or rays.
    pub(crate) fn resolve(&self, uv: &[[f64; 2]]) -> Result<ResolvedTexture, VizError> {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in uv {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if uv.is_empty() {
            lo = [0.0; 2];
            hi = [1.0; 2];
        }
        let kind = match self.pattern {
            Pattern::Checkerboard { squares } => {
                if squares == 0 {
                    return Err(VizError::InvalidOption {
                        name: "texture.squares",
                        reason: "a checkerboard needs at least one square".into(),
                    });
                }
                let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
                let side = if extent > 0.0 {
                    extent / f64::from(squares)
                } else {
                    1.0
                };
                Kind::Checker { origin: lo, side }
            }
            Pattern::AnchoredCheckerboard { origin, side } => {
                if !(side.is_finite()
                    && side > 0.0
                    && origin[0].is_finite()
                    && origin[1].is_finite())
                {
                    return Err(VizError::InvalidOption {
                        name: "texture.side",
                        reason: format!(
                            "an anchored checkerboard needs a finite origin and side > 0, got {origin:?} and {side}"
                        ),
                    });
                }
                Kind::Checker { origin, side }
            }
            Pattern::PolarGrid {
                rings,
                rays,
                centre,
                logarithmic,
            } => {
                if rings == 0 || rays == 0 {
                    return Err(VizError::InvalidOption {
                        name: "texture.rings/rays",
                        reason: format!(
                            "a polar grid needs at least one ring and one ray, got {rings} rings and {rays} rays"
                        ),
                    });
                }
                let (rmin, rmax) = uv
                    .iter()
                    .map(|p| (p[0] - centre[0]).hypot(p[1] - centre[1]))
                    .fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
                        (lo.min(r), hi.max(r))
                    });
                let rmax = if rmax > 0.0 { rmax } else { 1.0 };
                let rmin = if rmin < rmax { rmin } else { 0.0 };
                Kind::Polar {
                    centre,
                    rmin,
                    rmax,
                    rings: f64::from(rings),
                    rays: f64::from(rays),
                    logarithmic,
                }
            }
        };
        Ok(ResolvedTexture {
            kind,
            light: self.light.to_f32(),
            dark: self.dark.to_f32(),
        })
    }
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Checker {
        origin: [f64; 2],
        side: f64,
    },
    Polar {
        centre: [f64; 2],
        rmin: f64,
        rmax: f64,
        rings: f64,
        rays: f64,
        logarithmic: bool,
    },
}

/// A texture bound to a uv range, ready to evaluate per pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ResolvedTexture {
    kind: Kind,
    light: [f32; 3],
    dark: [f32; 3],
}

impl ResolvedTexture {
    /// Colour at texture coordinate `p`.
    pub(crate) fn eval(&self, p: [f64; 2]) -> [f32; 3] {
        let odd = match self.kind {
            Kind::Checker { origin, side } => {
                let i = floor_i64((p[0] - origin[0]) / side);
                let j = floor_i64((p[1] - origin[1]) / side);
                (i + j).rem_euclid(2) == 1
            }
            Kind::Polar {
                centre,
                rmin,
                rmax,
                rings,
                rays,
                logarithmic,
            } => {
                let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
                let r = dx.hypot(dy);
                let theta = dy.atan2(dx).rem_euclid(std::f64::consts::TAU);
                let sector = floor_i64(theta / std::f64::consts::TAU * rays);
                // Ring index counted from the centre: 0 is the innermost.
                let ring = if logarithmic {
                    let step = std::f64::consts::TAU / rays;
                    let k = floor_i64((rmax / r.max(f64::MIN_POSITIVE)).ln() / step);
                    let last = rings as i64 - 1;
                    last - k.min(last)
                } else {
                    floor_i64((r - rmin) / (rmax - rmin) * rings).clamp(0, rings as i64 - 1)
                };
                if logarithmic && ring == 0 {
                    false
                } else {
                    (ring + sector).rem_euclid(2) == 1
                }
            }
        };
        if odd {
            self.dark
        } else {
            self.light
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_parity_on_unit_square() {
        let uv = [[0.0, 0.0], [1.0, 1.0]];
        let t = Texture::checkerboard(4).resolve(&uv).expect("valid");
        let light = Texture::LIGHT.to_f32();
        let dark = Texture::DARK.to_f32();
        assert_eq!(t.eval([0.1, 0.1]), light);
        assert_eq!(t.eval([0.3, 0.1]), dark);
        assert_eq!(t.eval([0.3, 0.3]), light);
        assert_eq!(t.eval([0.9, 0.6]), dark);
    }

    #[test]
    fn logarithmic_rings_have_conformal_ratio() {
        let tex = Texture::log_polar_grid(5, 8);
        let t = tex.resolve(&[[1.0, 0.0]]).expect("valid");
        // Just inside and outside the ring at r = exp(-2 pi / 8), along a ray inside sector 0.
        let r = (-std::f64::consts::TAU / 8.0).exp();
        let ang = 0.2f64;
        let inside = t.eval([(r * 0.99) * ang.cos(), (r * 0.99) * ang.sin()]);
        let outside = t.eval([(r * 1.01) * ang.cos(), (r * 1.01) * ang.sin()]);
        assert_ne!(inside, outside);
    }

    #[test]
    fn anchored_checker_ignores_the_uv_range() {
        let t = Texture::anchored_checkerboard([0.0, 0.0], 0.25)
            .resolve(&[[0.3, 0.3], [0.9, 0.4]])
            .expect("valid");
        let (light, dark) = (Texture::LIGHT.to_f32(), Texture::DARK.to_f32());
        assert_eq!(t.eval([0.1, 0.1]), light);
        assert_eq!(t.eval([0.3, 0.1]), dark);
        // Periodic under translation by 2 sides, and by 1 (4 sides) in either direction.
        assert_eq!(t.eval([0.3 + 0.5, 0.1]), dark);
        assert_eq!(t.eval([0.3 - 1.0, 0.1 + 1.0]), dark);
        assert!(Texture::anchored_checkerboard([0.0, 0.0], 0.0)
            .resolve(&[])
            .is_err());
    }

    #[test]
    fn zero_squares_is_an_error() {
        assert!(Texture::checkerboard(0).resolve(&[[0.0, 0.0]]).is_err());
    }

    #[test]
    fn linear_rings_span_an_annulus() {
        // Texture coordinates in the annulus 0.5 <= r <= 1: two rings split it at r = 0.75.
        let t = Texture::polar_grid(2, 4)
            .resolve(&[[0.5, 0.0], [1.0, 0.0]])
            .expect("valid");
        let at = |r: f64| t.eval([r * 0.3f64.cos(), r * 0.3f64.sin()]);
        assert_eq!(at(0.6), Texture::LIGHT.to_f32());
        assert_eq!(at(0.74), Texture::LIGHT.to_f32());
        assert_eq!(at(0.76), Texture::DARK.to_f32());
        assert_eq!(at(0.95), Texture::DARK.to_f32());
    }
}
