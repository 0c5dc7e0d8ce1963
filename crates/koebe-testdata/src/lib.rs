//! Where tests find meshes.
//!
//! - [`bundled`]: files in the repository's `data/` folder, used by the default test run.
//! - [`extended`]: files in the directory named by the environment variable `KOEBE_DATA`, used by the
//!   extended suite (tests marked `#[ignore = "extended: needs KOEBE_DATA"]`, run with `--ignored`).
//!   A test that needs it fails with a clear message when it is missing; it never passes silently.
//! - Generated surfaces with known answers, as plain arrays (this crate depends on no other Koebe
//!   crate, so every crate's tests can use them): [`icosphere`] (closed, genus 0),
//!   [`torus_of_revolution`] (genus 1, modulus `i r / sqrt(R^2 - r^2)`), [`planar_annulus`]
//!   (two loops, modulus `log(R / r) / 2 pi`), [`unit_square_grid`] (a disk with four corners).

use std::path::PathBuf;

mod ears;
pub use ears::{glue_ear, grid_with_ears, planar_annulus_with_ears};
mod masks;
pub use masks::{lift_onto_dome, mask_with_sliver_strips, MASK_STRIPS};
mod slivers;
pub use slivers::sliver_sphere;

/// The repository's `data/` folder.
pub fn bundled_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// A file in the repository's `data/` folder, e.g. `bundled("meshes/gc_cat_head.obj")`.
///
/// Panics (failing the test) with the path if the file does not exist.
pub fn bundled(relative: &str) -> PathBuf {
    let path = bundled_dir().join(relative);
    assert!(
        path.exists(),
        "bundled test file {} is missing",
        path.display()
    );
    path
}

/// The extended data directory named by `KOEBE_DATA`.
///
/// Panics (failing the test) with an explanation if the variable is unset or not a directory.
pub fn extended_dir() -> PathBuf {
    let dir = std::env::var_os("KOEBE_DATA").unwrap_or_else(|| {
        panic!(
            "this test needs the extended data set: set KOEBE_DATA to its directory \
             (the folder holding INVENTORY.tsv)"
        )
    });
    let given = PathBuf::from(dir);
    // Cargo runs each test in its package's folder; a relative KOEBE_DATA is meant from wherever
    // the user typed it, which for `cargo test` is usually the workspace root.
    let from_root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(&given);
    let dir = if given.is_relative() && !given.is_dir() {
        from_root
    } else {
        given.clone()
    };
    assert!(
        dir.is_dir(),
        "KOEBE_DATA={} is not a directory",
        given.display()
    );
    dir
}

/// A file in the extended data directory, e.g. `extended("face/bff_face.obj")`.
///
/// Panics (failing the test) if `KOEBE_DATA` is unset or the file does not exist.
pub fn extended(relative: &str) -> PathBuf {
    let path = extended_dir().join(relative);
    assert!(
        path.exists(),
        "extended test file {} is missing",
        path.display()
    );
    path
}

/// Every bundled mesh file (recursively under `data/`), sorted, skipping text and license files.
pub fn bundled_meshes() -> Vec<PathBuf> {
    let mut out = Vec::new();
    collect(&bundled_dir(), &mut out);
    out.retain(|p| {
        let name = p.to_string_lossy().to_lowercase();
        !name.contains("licenses") && !name.ends_with(".txt") && !name.ends_with(".md")
    });
    out.sort();
    out
}

fn collect(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                collect(&p, out);
            } else {
                out.push(p);
            }
        }
    }
}

/// The icosahedron subdivided `levels` times, each edge midpoint pushed to the unit sphere as it is
/// made: #V = 10 * 4^levels + 2, faces counter-clockwise seen from outside. Returns (positions, triangles).
pub fn icosphere(levels: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<[f64; 3]> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|&v| unit(v))
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::with_capacity(f.len() * 4);
        let mut midpoint = |a: u32, b: u32, p: &mut Vec<[f64; 3]>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let (x, y) = (p[a as usize], p[b as usize]);
                p.push(unit([x[0] + y[0], x[1] + y[1], x[2] + y[2]]));
                (p.len() - 1) as u32
            })
        };
        for &[a, b, c] in &f {
            let ab = midpoint(a, b, &mut p);
            let bc = midpoint(b, c, &mut p);
            let ca = midpoint(c, a, &mut p);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    (p, f)
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The icosphere of `levels` ([`icosphere`]) stretched to the ellipsoid with semi-axes
/// `semi_axes` along x, y, z: vertex `p` goes to `(a p_x, b p_y, c p_z)`. Returns (positions,
/// triangles), faces counter-clockwise seen from outside for positive semi-axes.
pub fn ellipsoid_icosphere(levels: u32, semi_axes: [f64; 3]) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (p, f) = icosphere(levels);
    let p = p
        .iter()
        .map(|x| std::array::from_fn(|k| semi_axes[k] * x[k]))
        .collect();
    (p, f)
}

/// The icosphere of `levels` ([`icosphere`]) with vertex `p` moved to radius
/// `1 + 0.5 p_x p_y p_z + 0.1 sin(4 p_z) cos(3 p_x)`: a star-shaped sphere with concave parts
/// and no symmetry. Returns (positions, triangles), faces counter-clockwise seen from outside.
pub fn bumpy_icosphere(levels: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (p, f) = icosphere(levels);
    let p = p
        .iter()
        .map(|x| {
            let r = 1.0 + 0.5 * x[0] * x[1] * x[2] + 0.1 * (4.0 * x[2]).sin() * (3.0 * x[0]).cos();
            x.map(|c| r * c)
        })
        .collect();
    (p, f)
}

/// Torus of revolution about the z axis with radii `big > small`: `n` segments around the axis and
/// `m` around the tube. Vertex `(i, j)` (angle `2 pi i / n` around the axis, `2 pi j / m` around
/// the tube) has index `i m + j`; faces counter-clockwise seen from outside. Its conformal modulus is
/// `tau = i small / sqrt(big^2 - small^2)`. Returns (positions, triangles).
pub fn torus_of_revolution(
    n: usize,
    m: usize,
    big: f64,
    small: f64,
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    use std::f64::consts::TAU;
    let mut positions = Vec::with_capacity(n * m);
    for i in 0..n {
        let u = TAU * i as f64 / n as f64;
        for j in 0..m {
            let v = TAU * j as f64 / m as f64;
            let rho = big + small * v.cos();
            positions.push([rho * u.cos(), rho * u.sin(), small * v.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut triangles = Vec::with_capacity(2 * n * m);
    for i in 0..n {
        for j in 0..m {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (positions, triangles)
}

/// Planar annulus between the first and the last of `radii` (increasing): one ring of `n` vertices
/// per radius, ring `k` turned by `k` half segments, so the faces between two rings are alternating
/// triangles. Vertex `i` of ring `k` has index `k n + i`. Its conformal modulus is
/// `log(radii.last / radii.first) / 2 pi`. Returns (points, triangles); the triangles are in the
/// order a planar constructor orients, not necessarily counter-clockwise.
pub fn planar_annulus(n: usize, radii: &[f64]) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    use std::f64::consts::TAU;
    let mut points = Vec::with_capacity(n * radii.len());
    for (k, &r) in radii.iter().enumerate() {
        for i in 0..n {
            let a = TAU * (i as f64 + 0.5 * k as f64) / n as f64;
            points.push([r * a.cos(), r * a.sin()]);
        }
    }
    let id = |k: usize, i: usize| (k * n + i % n) as u32;
    let mut triangles = Vec::with_capacity(2 * n * radii.len().saturating_sub(1));
    for k in 0..radii.len().saturating_sub(1) {
        for i in 0..n {
            triangles.push([id(k, i), id(k, i + 1), id(k + 1, i)]);
            triangles.push([id(k, i + 1), id(k + 1, i + 1), id(k + 1, i)]);
        }
    }
    (points, triangles)
}

/// The regular octahedron inscribed in the unit sphere: vertices `+-e_x, +-e_y` (0 to 3, counter-
/// clockwise around the z axis), then `+e_z` (4) and `-e_z` (5); eight faces, outward. Returns
/// (positions, triangles).
pub fn octahedron() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let positions = vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let mut triangles = Vec::with_capacity(8);
    for k in 0..4u32 {
        triangles.push([k, (k + 1) % 4, 4]);
    }
    for k in 0..4u32 {
        triangles.push([(k + 1) % 4, k, 5]);
    }
    (positions, triangles)
}

/// Deterministic uniform numbers in `[0, 1)` from a seed (xorshift64*, Marsaglia 2003 with
/// Vigna's multiplier): the same sequence on every run and machine.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next number in `[0, 1)` (53 random bits).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `n` numbers in `[-1/2, 1/2)`.
    pub fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next() - 0.5).collect()
    }
}

/// Deterministic uniform numbers in `[0, 1)` from a seed by Marsaglia's plain xorshift64 with
/// shifts 13, 7, 17 (Marsaglia 2003): the generator of [`planar_disk_with_holes`]'s jitter and
/// of the tests written before [`Rng`], whose numbers it keeps.
#[derive(Clone, Debug)]
pub struct XorShift(pub u64);

impl XorShift {
    /// The next number in `[0, 1)` (53 random bits).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// How [`grid_triangles`] cuts each cell of a grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Diagonals {
    /// Every cell along the diagonal from its corner `(i, j)` to `(i + 1, j + 1)`.
    Same,
    /// Cells with `i + j` even along that diagonal, the others along the other one (no
    /// preferred direction).
    Alternating,
}

/// The triangles of a grid of `nx` by `ny` cells whose vertex `(i, j)` (column `i`, row `j`)
/// has index `j (nx + 1) + i`, each cell cut into two counter-clockwise triangles as `diagonals`
/// says (`2 nx ny` triangles, cell by cell, row by row).
pub fn grid_triangles(nx: usize, ny: usize, diagonals: Diagonals) -> Vec<[u32; 3]> {
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut triangles = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if diagonals == Diagonals::Same || (i + j) % 2 == 0 {
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            } else {
                triangles.push([a, b, d]);
                triangles.push([b, c, d]);
            }
        }
    }
    triangles
}

/// Regular grid on `[0, 1]^2` with `n` cells a side, each cell split along alternating diagonals
/// (no preferred direction). Vertex `(i, j)` (column `i`, row `j`) has index `j (n + 1) + i`;
/// faces counter-clockwise. Returns (points, triangles).
pub fn unit_square_grid(n: usize) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let mut points = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            points.push([i as f64 / n as f64, j as f64 / n as f64]);
        }
    }
    (points, grid_triangles(n, n, Diagonals::Alternating))
}

/// The boundary vertices of [`unit_square_grid`]`(n)`, in increasing index order.
pub fn unit_square_grid_boundary(n: usize) -> Vec<u32> {
    let side = n + 1;
    (0..(side * side) as u32)
        .filter(|&v| {
            let (i, j) = (v as usize % side, v as usize / side);
            i == 0 || j == 0 || i == n || j == n
        })
        .collect()
}

/// The surface of the cube `[-1, 1]^3` with `segments` cells along each edge, every cell split into
/// two triangles along alternating diagonals, pushed to the unit sphere by the equal-angle map
/// (cube coordinate `c` becomes `tan(pi c / 4)` before normalization, so the cells are of similar
/// size): #V = 6 segments^2 + 2, #F = 12 segments^2, faces counter-clockwise seen from outside.
/// Fills the vertex counts between icosphere levels (`segments` = 409 gives 1,003,688 vertices).
/// Returns (positions, triangles); `segments = 0` is read as 1.
pub fn cube_sphere(segments: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let m = segments.max(1);
    let mut index = std::collections::HashMap::new();
    let mut positions = Vec::with_capacity(6 * m * m + 2);
    let mut vertex = |lattice: [usize; 3], positions: &mut Vec<[f64; 3]>| -> u32 {
        *index.entry(lattice).or_insert_with(|| {
            let p = lattice
                .map(|c| (std::f64::consts::FRAC_PI_4 * (2.0 * c as f64 / m as f64 - 1.0)).tan());
            positions.push(unit(p));
            (positions.len() - 1) as u32
        })
    };
    // Each side: the fixed axis, its lattice value, and the two in-plane axes (a, b) with a x b
    // pointing outward.
    let sides = [
        (0, m, 1, 2),
        (0, 0, 2, 1),
        (1, m, 2, 0),
        (1, 0, 0, 2),
        (2, m, 0, 1),
        (2, 0, 1, 0),
    ];
    let mut triangles = Vec::with_capacity(12 * m * m);
    for &(axis, value, a, b) in &sides {
        let mut corner = |i: usize, j: usize, positions: &mut Vec<[f64; 3]>| {
            let mut lattice = [0; 3];
            lattice[axis] = value;
            lattice[a] = i;
            lattice[b] = j;
            vertex(lattice, positions)
        };
        for i in 0..m {
            for j in 0..m {
                let p00 = corner(i, j, &mut positions);
                let p10 = corner(i + 1, j, &mut positions);
                let p11 = corner(i + 1, j + 1, &mut positions);
                let p01 = corner(i, j + 1, &mut positions);
                if (i + j) % 2 == 0 {
                    triangles.push([p00, p10, p11]);
                    triangles.push([p00, p11, p01]);
                } else {
                    triangles.push([p00, p10, p01]);
                    triangles.push([p10, p11, p01]);
                }
            }
        }
    }
    (positions, triangles)
}

/// The unit disk with round holes, `holes[j] = (centre, radius)`, triangulated with vertex
/// spacing about `spacing`: every circle sampled uniformly (`ceil(2 pi r / spacing)` points,
/// at least 12, exactly on the circle), a slightly jittered hexagonal lattice inside kept at
/// least `0.7 spacing` away from the circles, and the Delaunay triangulation of all of them (every
/// sampled boundary chord is a Delaunay edge, so the mesh boundary is the inscribed polygons).
/// Vertex order: the outer circle's samples (counter-clockwise from angle 0), then each hole's
/// (counter-clockwise from angle 0), then the interior points. Faces counter-clockwise. The
/// jitter is deterministic, so the same arguments give the same mesh.
///
/// Panics if a hole does not lie inside the disk at distance `2 spacing` from the rim and from
/// the other holes, or `spacing` is not in `(0, 0.5]`.
pub fn planar_disk_with_holes(
    spacing: f64,
    holes: &[([f64; 2], f64)],
) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    use std::f64::consts::TAU;
    let h = spacing;
    assert!(h > 0.0 && h <= 0.5, "spacing {h} outside (0, 0.5]");
    let dist = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    for (j, &(c, r)) in holes.iter().enumerate() {
        assert!(
            r > 0.0 && dist(c, [0.0, 0.0]) + r < 1.0 - 2.0 * h,
            "hole {j} is not inside the disk"
        );
        for (i, &(d, s)) in holes.iter().enumerate().take(j) {
            assert!(
                dist(c, d) > r + s + 2.0 * h,
                "holes {i} and {j} are too close"
            );
        }
    }
    let mut points = Vec::new();
    let mut circles = vec![([0.0, 0.0], 1.0)];
    circles.extend_from_slice(holes);
    for &(c, r) in &circles {
        let n = ((TAU * r / h).ceil() as usize).max(12);
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            points.push([c[0] + r * a.cos(), c[1] + r * a.sin()]);
        }
    }
    let margin = 0.7 * h;
    points.extend(jittered_lattice(h, |p| {
        dist(p, [0.0, 0.0]) < 1.0 - margin && holes.iter().all(|&(c, r)| dist(p, c) > r + margin)
    }));
    let used = points.len();
    // The hole centres keep the triangulation of each cocircular sample set non-degenerate; their
    // triangles lie in the holes and are dropped with them.
    points.extend(holes.iter().map(|&(c, _)| c));
    let triangles: Vec<[u32; 3]> = delaunay(&points)
        .into_iter()
        .filter(|t| {
            let p = [0, 1].map(|k| t.iter().map(|&v| points[v as usize][k]).sum::<f64>() / 3.0);
            dist(p, [0.0, 0.0]) < 1.0 && holes.iter().all(|&(c, r)| dist(p, c) > r)
        })
        .collect();
    points.truncate(used);
    (points, triangles)
}

/// The points of a hexagonal lattice of spacing `h` covering `[-2, 2]^2`, each moved by up to
/// `0.1 h` along each axis (a fixed xorshift sequence), that `keep` accepts, row by row.
fn jittered_lattice(h: f64, keep: impl Fn([f64; 2]) -> bool) -> Vec<[f64; 2]> {
    let row = h * 3f64.sqrt() / 2.0;
    let rows = (2.0 / row).ceil() as i64 + 1;
    let cols = (2.0 / h).ceil() as i64 + 1;
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let mut jitter = move || rng.next() - 0.5;
    let mut points = Vec::new();
    for j in -rows..=rows {
        for i in -cols..=cols {
            let x = i as f64 * h + if j % 2 != 0 { 0.5 * h } else { 0.0 };
            let p = [x + 0.2 * h * jitter(), j as f64 * row + 0.2 * h * jitter()];
            if keep(p) {
                points.push(p);
            }
        }
    }
    points
}

/// Delaunay triangulation of `points` (incremental Bowyer-Watson with a walking point location,
/// points inserted strip by strip); returns counter-clockwise triangles. Meant for the
/// well-spaced point sets of the generators here (no exact predicates).
fn delaunay(points: &[[f64; 2]]) -> Vec<[u32; 3]> {
    const NONE: u32 = u32::MAX;
    let n = points.len();
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-300);
    let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let mut pts = points.to_vec();
    pts.push([mid[0] - 20.0 * size, mid[1] - 20.0 * size]);
    pts.push([mid[0] + 20.0 * size, mid[1] - 20.0 * size]);
    pts.push([mid[0], mid[1] + 20.0 * size]);
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let in_circle = |a: [f64; 2], b: [f64; 2], c: [f64; 2], p: [f64; 2]| {
        let [ax, ay, bx, by, cx, cy] = [
            a[0] - p[0],
            a[1] - p[1],
            b[0] - p[0],
            b[1] - p[1],
            c[0] - p[0],
            c[1] - p[1],
        ];
        (ax * ax + ay * ay) * (bx * cy - cx * by) - (bx * bx + by * by) * (ax * cy - cx * ay)
            + (cx * cx + cy * cy) * (ax * by - bx * ay)
    };
    let mut tri: Vec<[u32; 3]> = vec![[n as u32, n as u32 + 1, n as u32 + 2]];
    // nbr[t][i]: the triangle across the edge opposite corner i.
    let mut nbr: Vec<[u32; 3]> = vec![[NONE; 3]];
    let mut stamp: Vec<usize> = vec![usize::MAX];
    let strip = (size / (n as f64).sqrt().max(1.0)).max(1e-300);
    let mut order: Vec<usize> = (0..n).collect();
    let key = |i: usize| {
        let s = ((points[i][1] - lo[1]) / strip) as i64;
        let x = if s % 2 == 0 {
            points[i][0]
        } else {
            -points[i][0]
        };
        (s, x)
    };
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    let mut last = 0usize;
    let mut cavity = Vec::new();
    let mut rim: Vec<(u32, u32, u32)> = Vec::new();
    for (id, &pi) in order.iter().enumerate() {
        let p = pts[pi];
        // Walk towards p.
        let mut t = last;
        let mut guard = 0usize;
        'walk: loop {
            guard += 1;
            for s in 0..3 {
                let e = (s + guard) % 3;
                let a = pts[tri[t][(e + 1) % 3] as usize];
                let b = pts[tri[t][(e + 2) % 3] as usize];
                if orient(a, b, p) < 0.0 && nbr[t][e] != NONE {
                    t = nbr[t][e] as usize;
                    continue 'walk;
                }
            }
            break;
        }
        // The cavity: triangles whose circumcircle holds p, grown from t.
        cavity.clear();
        cavity.push(t);
        stamp[t] = id;
        let mut k = 0;
        while k < cavity.len() {
            let c = cavity[k];
            k += 1;
            for m in nbr[c] {
                if m == NONE || stamp[m as usize] == id {
                    continue;
                }
                let [a, b, d] = tri[m as usize].map(|v| pts[v as usize]);
                if in_circle(a, b, d, p) > 0.0 {
                    stamp[m as usize] = id;
                    cavity.push(m as usize);
                }
            }
        }
        // Its rim must be seen from p; drop triangles (not t) whose rim edge is not.
        loop {
            rim.clear();
            let mut bad = None;
            for &c in &cavity {
                for e in 0..3 {
                    let m = nbr[c][e];
                    if m != NONE && stamp[m as usize] == id {
                        continue;
                    }
                    let (a, b) = (tri[c][(e + 1) % 3], tri[c][(e + 2) % 3]);
                    if orient(pts[a as usize], pts[b as usize], p) <= 0.0 && c != t {
                        bad = Some(c);
                    }
                    rim.push((a, b, m));
                }
            }
            match bad {
                Some(c) => {
                    stamp[c] = usize::MAX;
                    cavity.retain(|&x| x != c);
                }
                None => break,
            }
        }
        // New triangles [a, b, p], reusing the cavity's slots first.
        let mut ids = Vec::with_capacity(rim.len());
        for r in 0..rim.len() {
            if r < cavity.len() {
                ids.push(cavity[r]);
            } else {
                tri.push([0; 3]);
                nbr.push([NONE; 3]);
                stamp.push(usize::MAX);
                ids.push(tri.len() - 1);
            }
        }
        for (r, &(a, b, m)) in rim.iter().enumerate() {
            let t_new = ids[r];
            tri[t_new] = [a, b, pi as u32];
            stamp[t_new] = usize::MAX;
            let across_bp = rim
                .iter()
                .position(|x| x.0 == b)
                .map_or(NONE, |q| ids[q] as u32);
            let across_pa = rim
                .iter()
                .position(|x| x.1 == a)
                .map_or(NONE, |q| ids[q] as u32);
            nbr[t_new] = [across_bp, across_pa, m];
            if m != NONE {
                let mt = tri[m as usize];
                if let Some(e) = (0..3).find(|&e| mt[e] != a && mt[e] != b) {
                    nbr[m as usize][e] = t_new as u32;
                }
            }
        }
        last = ids[0];
    }
    tri.into_iter()
        .filter(|t| t.iter().all(|&v| (v as usize) < n))
        .collect()
}

/// The double of a surface with boundary: two copies glued along every boundary loop, the second
/// copy with its orientation reversed (its triangles' corners in reverse order), so the result is
/// a closed orientable surface of genus `2 g + b - 1` for an input of genus `g` with `b` boundary
/// loops (for example genus 4 from a genus-2 surface with one hole). A boundary vertex (on a side
/// used by one triangle only) is shared by both copies; the other vertices of the second copy
/// follow the input's, numbered `#V + k` for the `k`-th interior vertex in index order. The second
/// copy keeps the input positions (it is the mirror image folded onto the first, so the doubled
/// mesh has the intrinsic metric of the double but is not embedded). Returns (positions,
/// triangles); with no boundary it returns two disjoint copies. An interior edge joining two
/// boundary vertices would get four triangles: subdivide such an input first
/// ([`midpoint_subdivide`]).
pub fn double_along_boundary(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut sides = std::collections::HashMap::new();
    for t in triangles {
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            *sides.entry((a.min(b), a.max(b))).or_insert(0u32) += 1;
        }
    }
    let mut on_boundary = vec![false; positions.len()];
    for (&(a, b), &count) in &sides {
        if count == 1 {
            on_boundary[a as usize] = true;
            on_boundary[b as usize] = true;
        }
    }
    let mut out = positions.to_vec();
    let mut mirror = vec![0u32; positions.len()];
    for (v, m) in mirror.iter_mut().enumerate() {
        *m = if on_boundary[v] {
            v as u32
        } else {
            out.push(positions[v]);
            (out.len() - 1) as u32
        };
    }
    let mut doubled = triangles.to_vec();
    doubled.extend(triangles.iter().map(|t| {
        [
            mirror[t[0] as usize],
            mirror[t[2] as usize],
            mirror[t[1] as usize],
        ]
    }));
    (out, doubled)
}

/// One step of midpoint subdivision: every triangle `[a, b, c]` becomes
/// `[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]` with a new vertex at the midpoint of each
/// edge (shared by its triangles, appended after the input vertices in order of first use). The
/// surface and its topology are unchanged; #F grows fourfold. Returns (positions, triangles).
pub fn midpoint_subdivide(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut p = positions.to_vec();
    let mut mid = std::collections::HashMap::new();
    let mut midpoint = |a: u32, b: u32, p: &mut Vec<[f64; 3]>| -> u32 {
        *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
            let (x, y) = (p[a as usize], p[b as usize]);
            p.push([
                (x[0] + y[0]) / 2.0,
                (x[1] + y[1]) / 2.0,
                (x[2] + y[2]) / 2.0,
            ]);
            (p.len() - 1) as u32
        })
    };
    let mut out = Vec::with_capacity(4 * triangles.len());
    for &[a, b, c] in triangles {
        let ab = midpoint(a, b, &mut p);
        let bc = midpoint(b, c, &mut p);
        let ca = midpoint(c, a, &mut p);
        out.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    (p, out)
}

/// A zigzag strip of slivers: the grid on `[0, 1]^2` with `n` cells a side, every cell split
/// along the same diagonal, and every odd row of vertices shifted right by `shear` cells (`shear /
/// n`). Each strip of cells between two rows is a shear of the regular one, so every triangle
/// keeps its area `1 / (2 n^2)` while its largest angle tends to `pi` as `shear` grows (about
/// 162 degrees at `shear = 3`): a valid planar mesh of obtuse, nearly degenerate triangles that
/// is far from Delaunay. Vertex `(i, j)` (column `i`, row `j`) has index `j (n + 1) + i`; faces
/// counter-clockwise. Returns (points, triangles).
pub fn sheared_grid(n: usize, shear: f64) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let n = n.max(1);
    let h = 1.0 / n as f64;
    let mut points = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        let shift = if j % 2 == 1 { shear * h } else { 0.0 };
        for i in 0..=n {
            points.push([i as f64 * h + shift, j as f64 * h]);
        }
    }
    (points, grid_triangles(n, n, Diagonals::Same))
}

/// Regular triangular lattice of unit equilateral triangles in the plane z = 0: `ny + 1` rows of
/// `nx + 1` vertices, row `j` at height `j sqrt(3) / 2`, odd rows shifted right by one half.
/// Vertex `(i, j)` has index `j (nx + 1) + i`; `2 nx ny` faces, counter-clockwise seen from +z;
/// every interior vertex has six neighbours (its angle sum is exactly six times `pi / 3`), so
/// equal circles of radius one half centred at the vertices are a tangency packing of it.
/// A topological disk for `nx, ny >= 1`. Returns (positions, triangles).
pub fn triangular_grid(nx: usize, ny: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let h = 0.5 * 3f64.sqrt();
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        let shift = if j % 2 == 1 { 0.5 } else { 0.0 };
        for i in 0..=nx {
            positions.push([i as f64 + shift, j as f64 * h, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut triangles = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            if j % 2 == 0 {
                triangles.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                triangles.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            }
        }
    }
    (positions, triangles)
}
