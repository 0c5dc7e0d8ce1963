//! Generated surfaces made like decimated models: slivers beside tiny triangles.

use std::collections::HashMap;

/// A deterministic sequence in [0, 1).
struct Lcg(u64);

impl Lcg {
    /// The next number.
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A bumpy sphere ([`crate::bumpy_icosphere`] of `level`) made like a decimated model: a fraction
/// `flips` of its faces have an edge flipped (long slivers beside short edges) and a fraction
/// `pulls` of its vertices are pulled 90-99% of the way toward a neighbour (tiny triangles),
/// chosen by a deterministic sequence from `seed`. Returns (positions, triangles).
pub fn sliver_sphere(
    level: u32,
    flips: f64,
    pulls: f64,
    seed: u64,
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (mut positions, mut triangles) = crate::bumpy_icosphere(level);
    let mut rng = Lcg(seed);
    let mut left: HashMap<(u32, u32), usize> = HashMap::new();
    for (f, t) in triangles.iter().enumerate() {
        for c in 0..3 {
            left.insert((t[c], t[(c + 1) % 3]), f);
        }
    }
    let mut busy = vec![false; triangles.len()];
    let mut degree = vec![0usize; positions.len()];
    for t in &triangles {
        for &v in t {
            degree[v as usize] += 1;
        }
    }
    for f in 0..triangles.len() {
        let t = triangles[f];
        let (p, q, r) = (t[0], t[1], t[2]);
        if busy[f] || rng.next() >= flips {
            continue;
        }
        let Some(&g) = left.get(&(q, p)) else {
            continue;
        };
        if busy[g] || degree[p as usize] <= 4 || degree[q as usize] <= 4 {
            continue;
        }
        let s = triangles[g]
            .into_iter()
            .find(|&v| v != p && v != q)
            .unwrap();
        if left.contains_key(&(r, s)) || left.contains_key(&(s, r)) {
            continue;
        }
        // Flip edge (p, q) to (r, s).
        triangles[f] = [r, p, s];
        triangles[g] = [s, q, r];
        busy[f] = true;
        busy[g] = true;
        degree[p as usize] -= 1;
        degree[q as usize] -= 1;
        degree[r as usize] += 1;
        degree[s as usize] += 1;
    }
    let mut neighbour = vec![u32::MAX; positions.len()];
    for t in &triangles {
        neighbour[t[0] as usize] = t[1];
    }
    for v in 0..positions.len() {
        if rng.next() < pulls && neighbour[v] != u32::MAX {
            let w = positions[neighbour[v] as usize];
            let s = 0.9 + 0.09 * rng.next();
            let p = positions[v];
            positions[v] = [0, 1, 2].map(|k| p[k] + s * (w[k] - p[k]));
        }
    }
    (positions, triangles)
}
