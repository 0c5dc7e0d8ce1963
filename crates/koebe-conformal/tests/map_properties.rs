//! Property tests of the maps on random valid meshes: jittered Delaunay disks and annuli with
//! random spacing, their vertices moved at random in the plane and lifted off it, with slivers
//! (a vertex moved next to, or exactly onto, an edge of its star) and zero-area faces; and
//! spheres with random radial noise and slivers. Every map must give an answer whose every
//! coordinate is finite, or an error with a message: never a panic, never a NaN.
//!
//! Seeded and deterministic: a failure names the seed, the mesh and the map, and reproduces.

use koebe_conformal::annulus::{annulus_map, AnnulusOptions};
use koebe_conformal::sphere::{spherical_conformal_map, SphereOptions};
use koebe_conformal::{disk_map, ConformalError, DiskBoundary, DiskMethod, DiskOptions};
use koebe_linalg::SplitMix;
use koebe_mesh::TriMesh;

/// A seeded generator, uniform in `[0, 1)`.
struct Random(SplitMix);

impl Random {
    fn new(seed: u64) -> Self {
        Self(SplitMix(seed))
    }

    fn next(&mut self) -> f64 {
        self.0.next_f64()
    }

    fn below(&mut self, n: usize) -> usize {
        ((self.next() * n as f64) as usize).min(n - 1)
    }
}

/// Which vertices lie on a boundary edge of `t`.
fn boundary_vertices(n: usize, t: &[[u32; 3]]) -> Vec<bool> {
    let mut count = std::collections::HashMap::new();
    for f in t {
        for c in 0..3 {
            let (a, b) = (f[c].min(f[(c + 1) % 3]), f[c].max(f[(c + 1) % 3]));
            *count.entry((a, b)).or_insert(0) += 1;
        }
    }
    let mut out = vec![false; n];
    for ((a, b), k) in count {
        if k == 1 {
            out[a as usize] = true;
            out[b as usize] = true;
        }
    }
    out
}

/// Moves `slivers` random interior vertices of `p` next to (`gap` of the edge length; `0` onto)
/// the midpoint of the opposite edge of one of their faces.
fn add_slivers(
    p: &mut [[f64; 3]],
    t: &[[u32; 3]],
    fixed: &[bool],
    slivers: usize,
    gap: f64,
    rng: &mut Random,
) {
    for _ in 0..slivers {
        let f = t[rng.below(t.len())];
        let c = rng.below(3);
        let v = f[c] as usize;
        if fixed[v] {
            continue;
        }
        let (a, b) = (p[f[(c + 1) % 3] as usize], p[f[(c + 2) % 3] as usize]);
        let mid = [0, 1, 2].map(|k| 0.5 * (a[k] + b[k]));
        let toward = [0, 1, 2].map(|k| p[v][k] - mid[k]);
        p[v] = [0, 1, 2].map(|k| mid[k] + gap * toward[k]);
    }
}

/// A random disk (`hole: None`) or annulus: a jittered Delaunay triangulation with spacing in
/// `[0.09, 0.2]`, interior vertices moved by up to 0.3 of the spacing in the plane, lifted by a
/// random bump, and a few slivers (every third mesh with exactly zero-area faces).
fn random_planar(seed: u64, hole: bool) -> TriMesh {
    let mut rng = Random::new(seed);
    let h = 0.09 + 0.11 * rng.next();
    let holes = if hole {
        let r = 0.15 + 0.2 * rng.next();
        let off = (0.75 - r - 2.0 * h).max(0.0) * rng.next();
        vec![([off, 0.0], r)]
    } else {
        Vec::new()
    };
    let (p2, t) = koebe_testdata::planar_disk_with_holes(h, &holes);
    let fixed = boundary_vertices(p2.len(), &t);
    let (bx, by, bz) = (rng.next() - 0.5, rng.next() - 0.5, 2.0 * rng.next());
    let mut p: Vec<[f64; 3]> = p2
        .iter()
        .zip(&fixed)
        .map(|(q, &on_boundary)| {
            let (dx, dy) = if on_boundary {
                (0.0, 0.0)
            } else {
                (0.3 * h * (rng.next() - 0.5), 0.3 * h * (rng.next() - 0.5))
            };
            let (x, y) = (q[0] + dx, q[1] + dy);
            let z = bz * (-4.0 * ((x - bx).powi(2) + (y - by).powi(2))).exp();
            [x, y, z]
        })
        .collect();
    let gap = if seed % 3 == 0 { 0.0 } else { 1e-6 };
    add_slivers(&mut p, &t, &fixed, 1 + rng.below(4), gap, &mut rng);
    TriMesh::new(p, t).unwrap()
}

/// A random sphere: an icosphere with radial noise of up to 20%, and slivers.
fn random_sphere(seed: u64) -> TriMesh {
    let mut rng = Random::new(seed);
    let (p, t) = koebe_testdata::icosphere(2 + (seed % 2) as u32);
    let mut p: Vec<[f64; 3]> = p
        .iter()
        .map(|q| {
            let s = 1.0 + 0.2 * (rng.next() - 0.5);
            q.map(|x| s * x)
        })
        .collect();
    let fixed = vec![false; p.len()];
    add_slivers(&mut p, &t, &fixed, 1 + rng.below(4), 1e-5, &mut rng);
    TriMesh::new(p, t).unwrap()
}

/// Every coordinate finite, or an error that says something.
fn check<const D: usize>(what: &str, result: Result<Vec<[f64; D]>, ConformalError>) -> bool {
    match result {
        Ok(points) => {
            if let Some(v) = points.iter().position(|q| q.iter().any(|x| !x.is_finite())) {
                panic!("{what}: vertex {v} is mapped to {:?}", points[v]);
            }
            true
        }
        Err(e) => {
            eprintln!("{what}: {e}");
            assert!(!e.to_string().trim().is_empty(), "{what}: an empty error");
            false
        }
    }
}

#[test]
fn disk_maps_of_random_disks_with_slivers_answer_or_refuse_without_nan() {
    let methods = [
        DiskMethod::Tutte,
        DiskMethod::Harmonic,
        DiskMethod::Lscm,
        DiskMethod::Scp,
        DiskMethod::Bff,
    ];
    let mut answered = 0;
    let mut runs = 0;
    for seed in 0..9u64 {
        let mesh = random_planar(seed, false);
        for method in methods {
            let mut options = vec![DiskOptions::new(method)];
            if matches!(method, DiskMethod::Bff) {
                options.push(DiskOptions::new(method).with_boundary(DiskBoundary::Disk));
            }
            for o in options {
                let what = format!("seed {seed}, {method:?}, boundary {:?}", o.boundary);
                runs += 1;
                if check(&what, disk_map(&mesh, &o).map(|m| m.uv)) {
                    answered += 1;
                }
            }
        }
    }
    // Zero-area faces are mollified and slivers mapped: every run here has an answer.
    assert_eq!(answered, runs, "{answered} of {runs} runs answered");
}

/// How many of the meshes `make(seed)` for `seeds` the map `map` answers (checking each run).
fn answered<const D: usize>(
    name: &str,
    seeds: std::ops::Range<u64>,
    make: impl Fn(u64) -> TriMesh,
    map: impl Fn(&TriMesh) -> Result<Vec<[f64; D]>, ConformalError>,
) -> usize {
    seeds
        .filter(|&seed| check(&format!("seed {seed}, {name}"), map(&make(seed))))
        .count()
}

#[test]
fn annulus_maps_of_random_annuli_with_slivers_answer_or_refuse_without_nan() {
    let n = answered(
        "annulus",
        100..106,
        |seed| random_planar(seed, true),
        |mesh| annulus_map(mesh, &AnnulusOptions::default()).map(|m| m.uv),
    );
    assert!(n > 0, "no random annulus was mapped");
}

#[test]
fn sphere_maps_of_noisy_spheres_with_slivers_answer_or_refuse_without_nan() {
    let n = answered("sphere", 200..206, random_sphere, |mesh| {
        spherical_conformal_map(mesh, &SphereOptions::default()).map(|m| m.positions)
    });
    assert!(n > 0, "no random sphere was mapped");
}
