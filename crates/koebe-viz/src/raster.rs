//! Per-pixel triangle rasterization with a visibility buffer.
//!
//! Pass 1 (visibility): the image is cut into bands of sample rows; each band, in parallel, walks the
//! triangles that touch it in index order and records at each sample the face that covers it (the nearest
//! one with a depth test, else the last one). Pass 2 (shading): each output pixel, in parallel, shades its
//! `s x s` samples with the caller's shader and averages them. Both passes depend only on the input, not
//! on the thread count, so the output is deterministic.

use rayon::prelude::*;
use tiny_skia::{Pixmap, PremultipliedColorU8};

/// Sample rows per band of the visibility pass.
const BAND_ROWS: usize = 16;
const EMPTY: u32 = u32::MAX;

/// What the shader learns about one sample.
pub(crate) struct Fragment {
    /// The face covering the sample.
    pub face: usize,
    /// Barycentric coordinates of the sample centre in the face (vertex order of the triangle).
    pub bary: [f64; 3],
    /// The face's corners in sample coordinates, and the sample spacing in output pixels.
    corners: [[f64; 3]; 3],
    area2: f64,
    pixel_per_sample: f64,
}

impl Fragment {
    /// Distance of the sample centre to the nearest edge of its face, in output pixels.
    pub(crate) fn edge_distance(&self) -> f64 {
        let [a, b, c] = self.corners;
        let len = |p: [f64; 3], q: [f64; 3]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        let lengths = [len(b, c), len(c, a), len(a, b)];
        let mut d = f64::INFINITY;
        for (b, l) in self.bary.iter().zip(lengths) {
            if l > 0.0 {
                // bary_k * 2 * area / |opposite edge| is the height over that edge.
                d = d.min((b * self.area2).abs() / l);
            }
        }
        if d.is_finite() {
            d * self.pixel_per_sample
        } else {
            0.0
        }
    }
}

/// Triangles placed on the sample grid.
pub(crate) struct Scene<'a> {
    /// Per vertex: x (right) and y (down) in output pixels, and depth (smaller is nearer).
    pub vertices: &'a [[f64; 3]],
    /// Triangles, indices already checked against `vertices`.
    pub triangles: &'a [[u32; 3]],
    /// Keep the nearest face at each sample (else the face drawn last wins).
    pub depth_test: bool,
    /// Faces to skip entirely (for example back faces when culling); `None` draws all.
    pub visible: Option<&'a [bool]>,
}

/// Rasterizes `scene` into a `width` x `height` premultiplied image with `supersample`^2 samples per
/// pixel; uncovered samples stay transparent. `shade` returns the sRGB colour (channels in 0..=1) of a
/// sample.
pub(crate) fn rasterize<S>(
    width: u32,
    height: u32,
    supersample: u32,
    scene: &Scene<'_>,
    shade: S,
) -> Option<Pixmap>
where
    S: Fn(&Fragment) -> [f32; 3] + Sync,
{
    let ss = supersample.max(1) as usize;
    let (sw, sh) = (width as usize * ss, height as usize * ss);
    let s = ss as f64;
    let samples: Vec<[f64; 3]> = scene
        .vertices
        .par_iter()
        .map(|v| [v[0] * s, v[1] * s, v[2]])
        .collect();
    let ids = visibility(sw, sh, &samples, scene);

    let mut pixmap = Pixmap::new(width, height)?;
    let inv_samples = 1.0 / (ss * ss) as f32;
    pixmap
        .pixels_mut()
        .par_chunks_mut(width as usize)
        .enumerate()
        .for_each(|(py, row)| {
            for (px, out) in row.iter_mut().enumerate() {
                let mut acc = [0.0f32; 3];
                let mut covered = 0u32;
                for sy in py * ss..(py + 1) * ss {
                    for sx in px * ss..(px + 1) * ss {
                        let id = ids[sy * sw + sx];
                        if id == EMPTY {
                            continue;
                        }
                        let face = id as usize;
                        let frag = fragment(&samples, scene.triangles, face, sx, sy, s);
                        let c = shade(&frag);
                        acc[0] += c[0];
                        acc[1] += c[1];
                        acc[2] += c[2];
                        covered += 1;
                    }
                }
                if covered > 0 {
                    let to8 = |v: f32| (v * inv_samples * 255.0).round().clamp(0.0, 255.0) as u8;
                    let a = (covered as f32 * inv_samples * 255.0).round() as u8;
                    let (r, g, b) = (to8(acc[0]).min(a), to8(acc[1]).min(a), to8(acc[2]).min(a));
                    if let Some(c) = PremultipliedColorU8::from_rgba(r, g, b, a) {
                        *out = c;
                    }
                }
            }
        });
    Some(pixmap)
}

fn corners(samples: &[[f64; 3]], t: [u32; 3]) -> [[f64; 3]; 3] {
    [
        samples[t[0] as usize],
        samples[t[1] as usize],
        samples[t[2] as usize],
    ]
}

/// Edge function of the directed edge a -> b at p: twice the signed area of (a, b, p). Evaluating the
/// same edge from the neighbouring face (b -> a) gives exactly the negated value, so a sample on a shared
/// edge is covered by both faces and never by neither.
#[inline]
fn edge(a: [f64; 3], b: [f64; 3], px: f64, py: f64) -> f64 {
    (a[0] - px) * (b[1] - py) - (a[1] - py) * (b[0] - px)
}

fn fragment(
    samples: &[[f64; 3]],
    triangles: &[[u32; 3]],
    face: usize,
    sx: usize,
    sy: usize,
    s: f64,
) -> Fragment {
    let corners = corners(samples, triangles[face]);
    let [a, b, c] = corners;
    let (px, py) = (sx as f64 + 0.5, sy as f64 + 0.5);
    let w = [edge(b, c, px, py), edge(c, a, px, py), edge(a, b, px, py)];
    let area2 = w[0] + w[1] + w[2];
    let inv = if area2 != 0.0 { 1.0 / area2 } else { 0.0 };
    Fragment {
        face,
        bary: [w[0] * inv, w[1] * inv, w[2] * inv],
        corners,
        area2,
        pixel_per_sample: 1.0 / s,
    }
}

/// Sample rows `[first, last]` whose centres can lie in the triangle, or `None` if it misses the image or
/// is degenerate or not finite.
fn row_range(t: &[[f64; 3]; 3], sh: usize) -> Option<(usize, usize)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in t {
        if !(v[0].is_finite() && v[1].is_finite() && v[2].is_finite()) {
            return None;
        }
        lo = lo.min(v[1]);
        hi = hi.max(v[1]);
    }
    let first = ceil_i64(lo - 0.5).max(0);
    let last = floor_i64(hi - 0.5).min(sh as i64 - 1);
    if first > last {
        return None;
    }
    Some((first as usize, last as usize))
}

/// The face index visible at each sample (`EMPTY` where none).
fn visibility(sw: usize, sh: usize, samples: &[[f64; 3]], scene: &Scene<'_>) -> Vec<u32> {
    let faces = scene.triangles.len();
    let bands = sh.div_ceil(BAND_ROWS).max(1);
    let ranges: Vec<Option<(u32, u32)>> = (0..faces)
        .into_par_iter()
        .map(|f| {
            if scene
                .visible
                .is_some_and(|v| !v.get(f).copied().unwrap_or(true))
            {
                return None;
            }
            let t = corners(samples, scene.triangles[f]);
            let (r0, r1) = row_range(&t, sh)?;
            Some(((r0 / BAND_ROWS) as u32, (r1 / BAND_ROWS) as u32))
        })
        .collect();
    // Counting sort of faces into bands, keeping face order inside each band.
    let mut start = vec![0usize; bands + 1];
    for (b0, b1) in ranges.iter().flatten() {
        for b in *b0..=*b1 {
            start[b as usize + 1] += 1;
        }
    }
    for b in 0..bands {
        start[b + 1] += start[b];
    }
    let mut fill = start.clone();
    let mut binned = vec![0u32; start[bands]];
    for (f, r) in ranges.iter().enumerate() {
        if let Some((b0, b1)) = r {
            for b in *b0..=*b1 {
                binned[fill[b as usize]] = f as u32;
                fill[b as usize] += 1;
            }
        }
    }

    let mut ids = vec![EMPTY; sw * sh];
    ids.par_chunks_mut(sw * BAND_ROWS)
        .enumerate()
        .for_each(|(band, ids)| {
            let y0 = band * BAND_ROWS;
            let rows = ids.len() / sw.max(1);
            let mut depth = vec![f64::INFINITY; if scene.depth_test { ids.len() } else { 0 }];
            for &f in &binned[start[band]..start[band + 1]] {
                draw_face(
                    f,
                    corners(samples, scene.triangles[f as usize]),
                    (y0, y0 + rows),
                    sw,
                    ids,
                    &mut depth,
                    scene.depth_test,
                );
            }
        });
    ids
}

/// Writes face `f` into the band of sample rows `[rows.0, rows.1)`.
fn draw_face(
    f: u32,
    t: [[f64; 3]; 3],
    rows: (usize, usize),
    sw: usize,
    ids: &mut [u32],
    depth: &mut [f64],
    depth_test: bool,
) {
    let [a, b, c] = t;
    let area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if area2 == 0.0 || !area2.is_finite() {
        return;
    }
    let sign = area2.signum();
    let inv = 1.0 / area2;
    let xmin = a[0].min(b[0]).min(c[0]);
    let xmax = a[0].max(b[0]).max(c[0]);
    let c0 = ceil_i64(xmin - 0.5).max(0);
    let c1 = floor_i64(xmax - 0.5).min(sw as i64 - 1);
    if c0 > c1 {
        return;
    }
    let ymin = a[1].min(b[1]).min(c[1]);
    let ymax = a[1].max(b[1]).max(c[1]);
    let r0 = ceil_i64(ymin - 0.5).max(rows.0 as i64);
    let r1 = floor_i64(ymax - 0.5).min(rows.1 as i64 - 1);
    if r0 > r1 {
        return;
    }
    let (r0, r1) = (r0 as usize, r1 as usize);
    let edges = [(b, c), (c, a), (a, b)];
    for y in r0..=r1 {
        let py = y as f64 + 0.5;
        // The span of x where every edge function (times the orientation sign) is >= 0, widened by a
        // sample so that the exact test below decides the ends.
        let (mut lo, mut hi) = (c0 as f64, c1 as f64);
        for (p, q) in edges {
            // e(x) = (p.x - x)(q.y - py) - (p.y - py)(q.x - x) = k x + m, k = (p.y - q.y).
            let k = (p[1] - q[1]) * sign;
            let m = (p[0] * (q[1] - py) - (p[1] - py) * q[0]) * sign;
            if k > 0.0 {
                lo = lo.max(-m / k - 1.5);
            } else if k < 0.0 {
                hi = hi.min(-m / k + 0.5);
            } else if m < 0.0 {
                lo = f64::INFINITY;
            }
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            continue;
        }
        let x0 = floor_i64(lo).max(c0);
        let x1 = ceil_i64(hi).min(c1);
        if x0 > x1 {
            continue;
        }
        let (x0, x1) = (x0 as usize, x1 as usize);
        let row = (y - rows.0) * sw;
        for x in x0..=x1 {
            let px = x as f64 + 0.5;
            let w0 = edge(b, c, px, py) * sign;
            let w1 = edge(c, a, px, py) * sign;
            let w2 = edge(a, b, px, py) * sign;
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let i = row + x;
            if depth_test {
                let z = (w0 * a[2] + w1 * b[2] + w2 * c[2]) * sign * inv;
                if z >= depth[i] {
                    continue;
                }
                depth[i] = z;
            }
            ids[i] = f;
        }
    }
}

/// `floor(x)` as an integer (saturating; NaN gives 0), without a library call on targets lacking a
/// rounding instruction.
#[inline]
pub(crate) fn floor_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) > x {
        i - 1
    } else {
        i
    }
}

/// `ceil(x)` as an integer (saturating; NaN gives 0).
#[inline]
pub(crate) fn ceil_i64(x: f64) -> i64 {
    let i = x as i64;
    if (i as f64) < x {
        i + 1
    } else {
        i
    }
}
