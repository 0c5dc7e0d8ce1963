//! Test meshes generated in code: planar grids and disks, spheres, a torus and a bumpy sheet.
#![allow(dead_code)]

use koebe_mesh::geometry::{cross, sub};
use koebe_testdata::Diagonals;
use std::f64::consts::{PI, TAU};

/// A planar mesh: coordinates and counter-clockwise triangles.
pub struct Planar {
    pub coords: Vec<[f64; 2]>,
    pub triangles: Vec<[u32; 3]>,
}

/// A mesh in space with per-vertex texture coordinates.
pub struct Surface {
    pub positions: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    pub uv: Vec<[f64; 2]>,
}

/// `n` x `n` squares on `[0, 1]^2`, each cut into two counter-clockwise triangles.
pub fn square_grid(n: u32) -> Planar {
    let mut coords = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            coords.push([f64::from(i) / f64::from(n), f64::from(j) / f64::from(n)]);
        }
    }
    let triangles = koebe_testdata::grid_triangles(n as usize, n as usize, Diagonals::Same);
    Planar { coords, triangles }
}

/// The unit disk: a centre vertex and `rings` rings, ring k holding 6k vertices, triangulated between
/// consecutive rings in angular order.
pub fn disk(rings: u32) -> Planar {
    let mut coords = vec![[0.0, 0.0]];
    let mut starts = vec![0u32];
    for k in 1..=rings {
        starts.push(coords.len() as u32);
        let m = 6 * k;
        let r = f64::from(k) / f64::from(rings);
        for i in 0..m {
            let a = TAU * f64::from(i) / f64::from(m);
            coords.push([r * a.cos(), r * a.sin()]);
        }
    }
    let mut triangles = Vec::new();
    for k in 1..=rings {
        let (inner_n, outer_n) = (if k == 1 { 1 } else { 6 * (k - 1) }, 6 * k);
        let (is, os) = (starts[k as usize - 1], starts[k as usize]);
        let (mut i, mut o) = (0u32, 0u32);
        while i < inner_n || o < outer_n {
            let inner = is + i % inner_n;
            let advance_outer = if k == 1 || i >= inner_n {
                true
            } else if o >= outer_n {
                false
            } else {
                // Compare the angles of the next vertices on each ring.
                f64::from(o + 1) / f64::from(outer_n) <= f64::from(i + 1) / f64::from(inner_n)
            };
            if advance_outer {
                triangles.push([os + o % outer_n, os + (o + 1) % outer_n, inner]);
                o += 1;
            } else {
                triangles.push([is + (i + 1) % inner_n, inner, os + o % outer_n]);
                i += 1;
            }
            if k == 1 && o >= outer_n {
                break;
            }
        }
    }
    Planar { coords, triangles }
}

/// The icosahedron subdivided `levels` times, vertices on the unit sphere.
pub fn icosphere(levels: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    koebe_testdata::icosphere(levels)
}

/// A grid over (s, t) in `[0, 1]^2` mapped into space by `f`, with uv = `g(s, t)`; triangles are
/// oriented so that the first face's normal agrees with `outward(first face centroid)`.
fn parametric(
    ns: u32,
    nt: u32,
    f: impl Fn(f64, f64) -> [f64; 3],
    g: impl Fn(f64, f64) -> [f64; 2],
    outward: impl Fn([f64; 3]) -> [f64; 3],
) -> Surface {
    let mut positions = Vec::new();
    let mut uv = Vec::new();
    for j in 0..=nt {
        for i in 0..=ns {
            let (s, t) = (f64::from(i) / f64::from(ns), f64::from(j) / f64::from(nt));
            positions.push(f(s, t));
            uv.push(g(s, t));
        }
    }
    let mut triangles = koebe_testdata::grid_triangles(ns as usize, nt as usize, Diagonals::Same);
    let [a, b, c] = triangles[0].map(|v| positions[v as usize]);
    let n = cross(sub(b, a), sub(c, a));
    let centroid = [
        (a[0] + b[0] + c[0]) / 3.0,
        (a[1] + b[1] + c[1]) / 3.0,
        (a[2] + b[2] + c[2]) / 3.0,
    ];
    let o = outward(centroid);
    if n[0] * o[0] + n[1] * o[1] + n[2] * o[2] < 0.0 {
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    Surface {
        positions,
        triangles,
        uv,
    }
}

/// Torus of revolution about the y axis (radii `big` > `small`) with conformal coordinates:
/// u = big-circle angle, v = integral of small / (big + small cos phi) d phi, so checkerboard squares in
/// (u, v) stay square on the surface.
pub fn torus(n_around: u32, n_tube: u32, big: f64, small: f64) -> Surface {
    let k = ((big - small) / (big + small)).sqrt();
    let c = 2.0 * small / (big * big - small * small).sqrt();
    parametric(
        n_around,
        n_tube,
        |s, t| {
            let (th, ph) = (TAU * s, -PI + TAU * t);
            let w = big + small * ph.cos();
            [w * th.cos(), small * ph.sin(), w * th.sin()]
        },
        |s, t| {
            let ph = -PI + TAU * t;
            let v = c * (k * (ph / 2.0).sin()).atan2((ph / 2.0).cos());
            [TAU * s, v]
        },
        move |p| {
            let r = (p[0] * p[0] + p[2] * p[2]).sqrt();
            [p[0] - big * p[0] / r, p[1], p[2] - big * p[2] / r]
        },
    )
}

/// The band of the unit sphere between latitudes +-`max_lat_deg` (axis y), with Mercator coordinates
/// (longitude, ln tan(pi/4 + lat/2)): conformal, so checkerboard squares stay square.
pub fn mercator_band(n_lon: u32, n_lat: u32, max_lat_deg: f64) -> Surface {
    let m = max_lat_deg.to_radians();
    parametric(
        n_lon,
        n_lat,
        |s, t| {
            let (lon, lat) = (TAU * s, -m + 2.0 * m * t);
            [lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos()]
        },
        |s, t| {
            let lat = -m + 2.0 * m * t;
            [TAU * s, (PI / 4.0 + lat / 2.0).tan().ln()]
        },
        |p| p,
    )
}

/// A bumpy sheet z = h(x, y) over `[-1, 1]^2` with uv = (x, y).
pub fn bumpy(n: u32) -> Surface {
    let h = |x: f64, y: f64| 0.18 * (3.0 * x).sin() * (2.5 * y).cos() + 0.1 * (x * x - y * y);
    parametric(
        n,
        n,
        |s, t| {
            let (x, y) = (2.0 * s - 1.0, 2.0 * t - 1.0);
            [x, y, h(x, y)]
        },
        |s, t| [2.0 * s - 1.0, 2.0 * t - 1.0],
        |_| [0.0, 0.0, 1.0],
    )
}

/// Quasiconformal distortion sigma_max / sigma_min of the affine map taking planar triangle `src` to
/// `dst` (infinite if degenerate).
pub fn qc_distortion(src: [[f64; 2]; 3], dst: [[f64; 2]; 3]) -> f64 {
    let e = |t: [[f64; 2]; 3]| {
        [
            [t[1][0] - t[0][0], t[2][0] - t[0][0]],
            [t[1][1] - t[0][1], t[2][1] - t[0][1]],
        ]
    };
    let (s, d) = (e(src), e(dst));
    let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    let inv = [
        [s[1][1] / det, -s[0][1] / det],
        [-s[1][0] / det, s[0][0] / det],
    ];
    // J = D S^-1
    let j = [
        [
            d[0][0] * inv[0][0] + d[0][1] * inv[1][0],
            d[0][0] * inv[0][1] + d[0][1] * inv[1][1],
        ],
        [
            d[1][0] * inv[0][0] + d[1][1] * inv[1][0],
            d[1][0] * inv[0][1] + d[1][1] * inv[1][1],
        ],
    ];
    // Singular values from f_z and f_zbar: sigma = |f_z| +- |f_zbar|.
    let fz = (0.5 * (j[0][0] + j[1][1]), 0.5 * (j[1][0] - j[0][1]));
    let fzb = (0.5 * (j[0][0] - j[1][1]), 0.5 * (j[1][0] + j[0][1]));
    let (a, b) = (fz.0.hypot(fz.1), fzb.0.hypot(fzb.1));
    if a <= b {
        f64::INFINITY
    } else {
        (a + b) / (a - b)
    }
}

/// The output directory an example names as its first argument, created (the examples'
/// `<output directory>`; `usage` is the message when it is missing).
pub fn output_dir(usage: &str) -> Result<std::path::PathBuf, Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).ok_or(usage)?);
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

/// `surface` coloured by a checkerboard of `squares` squares across its uv coordinates.
pub fn checkerboard(surface: &Surface, squares: u32) -> koebe_viz::Coloring<'_> {
    koebe_viz::Coloring::Texture {
        uv: &surface.uv,
        texture: koebe_viz::Texture::checkerboard(squares),
    }
}
