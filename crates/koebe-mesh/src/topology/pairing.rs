//! Twins of a manifold, consistently oriented triangle list, found without sorting or hashing.
//!
//! A counting sort puts the halfedges leaving each vertex side by side (each block of faces counts
//! and places its own, in parallel), then every vertex pairs its leaving sides with the arriving
//! ones of its own faces and checks that its faces form a single fan (in parallel over vertices).
//! The outcome does not depend on the order within a vertex, hence not on the number of threads.

use crate::connectivity::NONE;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};

/// Marks a vertex at fault in the per-vertex pass.
const FAULT: u32 = u32::MAX - 1;

/// Faces per block of the list-building pass below which one block is used.
const MIN_BLOCK_FACES: usize = 1 << 15;

/// Stars with at most this many faces are paired by direct comparison, larger ones by sorting.
const SMALL_STAR: usize = 24;

/// The twins and starting halfedges of a manifold, consistently oriented triangle list.
pub(crate) struct Pairing {
    /// Twin of every halfedge, `3 #F` (`NONE` on the boundary).
    pub twins: Vec<u32>,
    /// Per vertex: its boundary side if it has one, else its lowest leaving halfedge; `NONE` for
    /// an unreferenced vertex.
    pub vertex_halfedges: Vec<u32>,
    /// Space of one `u32` per halfedge that the pairing used and no longer needs (contents
    /// unspecified), to be reused for a per-halfedge result.
    pub spare: Vec<[AtomicU32; 3]>,
}

/// Why [`pair`] gave up: the lowest face with an index out of range, else the lowest face that
/// repeats a vertex, else the lowest vertex where an edge has more than two sides, two sides run
/// the same way, or the faces form several fans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Failure {
    IndexOutOfRange(usize),
    RepeatedVertex(usize),
    Vertex(usize),
}

/// Pairs the sides of `triangles` on `vertex_count` vertices; see [`Failure`] for when it fails.
pub(crate) fn pair(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Pairing, Failure> {
    let faces = triangles.len();
    let blocks = if faces < 2 * MIN_BLOCK_FACES {
        1
    } else {
        rayon::current_num_threads().clamp(1, 8)
    };
    let per = faces.div_ceil(blocks).max(1);
    // Counting sort of the sides by tail, each block of faces counting its own.
    let counted: Vec<(Vec<u32>, Option<Failure>)> = triangles
        .par_chunks(per)
        .enumerate()
        .map(|(b, tris)| {
            let mut counts = vec![0u32; vertex_count];
            let n = vertex_count as u32;
            for (i, t) in tris.iter().enumerate() {
                if t[0] >= n || t[1] >= n || t[2] >= n {
                    return (counts, Some(Failure::IndexOutOfRange(b * per + i)));
                }
                if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                    return (counts, Some(Failure::RepeatedVertex(b * per + i)));
                }
                for &v in t {
                    counts[v as usize] += 1;
                }
            }
            (counts, None)
        })
        .collect();
    // Each block stops at its first problem; only then are all faces looked at again, in order.
    if counted.iter().any(|(_, f)| f.is_some()) {
        let n = vertex_count as u32;
        return Err(
            match triangles.iter().position(|t| t.iter().any(|&v| v >= n)) {
                Some(face) => Failure::IndexOutOfRange(face),
                None => Failure::RepeatedVertex(
                    triangles
                        .iter()
                        .position(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
                        .unwrap_or(0),
                ),
            },
        );
    }
    let mut cursors: Vec<Vec<u32>> = counted.into_iter().map(|(c, _)| c).collect();
    // `start[v]`: first slot of v; block b's first slot for v follows those of earlier blocks.
    let mut start = Vec::with_capacity(vertex_count + 1);
    let mut total = 0u32;
    for v in 0..vertex_count {
        start.push(total);
        for cursor in cursors.iter_mut() {
            let c = cursor[v];
            cursor[v] = total;
            total += c;
        }
    }
    start.push(total);
    let slots: Vec<[AtomicU32; 3]> = (0..faces)
        .into_par_iter()
        .with_min_len(1 << 12)
        .map(|_| [0, 0, 0].map(AtomicU32::new))
        .collect();
    let flat = slots.as_flattened();
    triangles
        .par_chunks(per)
        .zip(cursors.par_iter_mut())
        .enumerate()
        .for_each(|(b, (tris, cursor))| {
            let base = 3 * (b * per) as u32;
            for (i, t) in tris.iter().enumerate() {
                for c in 0..3 {
                    let slot = &mut cursor[t[(c + 1) % 3] as usize];
                    // Every slot is written by exactly one block, before anyone reads it.
                    flat[*slot as usize].store(base + (3 * i + c) as u32, Ordering::Relaxed);
                    *slot += 1;
                }
            }
        });
    drop(cursors);
    let twins: Vec<AtomicU32> = (0..3 * faces)
        .into_par_iter()
        .with_min_len(1 << 14)
        .map(|_| AtomicU32::new(NONE))
        .collect();
    let vertex_halfedges: Vec<u32> = (0..vertex_count)
        .into_par_iter()
        .with_min_len(1 << 12)
        .map_init(Vec::new, |star, v| {
            star.clear();
            let (s, e) = (start[v] as usize, start[v + 1] as usize);
            star.extend(flat[s..e].iter().map(|h| {
                let h = h.load(Ordering::Relaxed);
                let (f, c) = ((h / 3) as usize, (h % 3) as usize);
                let t = triangles[f];
                [t[(c + 2) % 3], t[c], h]
            }));
            pair_star(star, &twins)
        })
        .collect();
    if let Some(v) = vertex_halfedges.iter().position(|&h| h == FAULT) {
        return Err(Failure::Vertex(v));
    }
    // In-place: a sequential map between types of one layout reuses the allocation.
    let twins: Vec<u32> = twins.into_iter().map(AtomicU32::into_inner).collect();
    Ok(Pairing {
        twins,
        vertex_halfedges,
        spare: slots,
    })
}

/// For a vertex with star `star` (`[head, third, h]` per leaving side `h`, in any order): sets
/// the twin of each leaving side `v -> w` to the arriving side `w -> v` of the same star (into
/// `twins`, where the star's own list links were), and returns the vertex's starting halfedge
/// (its boundary side, else its lowest), `NONE` if the star is empty, or `FAULT` if two sides
/// leave towards one vertex or arrive from one, more than one side is left without twin, or the
/// faces form more than one fan.
fn pair_star(star: &mut [[u32; 3]], twins: &[AtomicU32]) -> u32 {
    let k = star.len();
    if k == 0 {
        return NONE;
    }
    if k <= SMALL_STAR {
        return pair_small_star(star, twins);
    }
    if k > SMALL_STAR {
        star.sort_unstable();
        if star.windows(2).any(|p| p[0][0] == p[1][0]) {
            return FAULT;
        }
    } else {
        for i in 1..k {
            if star[..i].iter().any(|e| e[0] == star[i][0]) {
                return FAULT;
            }
        }
    }
    let mut turn = [NONE; SMALL_STAR];
    let mut turn_big = Vec::new();
    let turn: &mut [u32] = if k > SMALL_STAR {
        turn_big.resize(k, NONE);
        &mut turn_big
    } else {
        &mut turn[..k]
    };
    let mut claimed = vec_or_array(k);
    let mut matched = 0;
    for j in 0..k {
        let [_, b, h] = star[j];
        let found = if k > SMALL_STAR {
            star.binary_search_by_key(&b, |e| e[0]).ok()
        } else {
            star.iter().position(|e| e[0] == b)
        };
        if let Some(i) = found {
            if claimed.get(i) {
                return FAULT;
            }
            claimed.set(i);
            let arriving = h - h % 3 + (h % 3 + 2) % 3;
            // Only this vertex writes the twins of its leaving sides.
            twins[star[i][2] as usize].store(arriving, Ordering::Relaxed);
            matched += 1;
            turn[j] = i as u32;
        }
    }
    if k - matched > 1 {
        return FAULT;
    }
    let start = (0..k)
        .find(|&i| !claimed.get(i))
        .unwrap_or_else(|| (0..k).min_by_key(|&i| star[i][2]).unwrap_or(0));
    let mut steps = 1;
    let mut i = start;
    while turn[i] != NONE && turn[i] as usize != start && steps <= k {
        i = turn[i] as usize;
        steps += 1;
    }
    if steps == k {
        star[start][2]
    } else {
        FAULT
    }
}

/// [`pair_star`] for a star of at most [`SMALL_STAR`] faces: the same decisions, made by
/// comparing every pair of sides with few branches (the stars of most vertices are this small).
fn pair_small_star(star: &[[u32; 3]], twins: &[AtomicU32]) -> u32 {
    let k = star.len();
    let mut repeated = false;
    for i in 1..k {
        let w = star[i][0];
        repeated |= star[..i].iter().fold(false, |a, e| a | (e[0] == w));
    }
    if repeated {
        return FAULT;
    }
    // `turn[j]`: the leaving side across the side arriving at v in face j (`k` for none).
    let mut turn = [SMALL_STAR as u8; SMALL_STAR];
    let mut claimed = 0u32;
    let mut twice = false;
    for j in 0..k {
        let b = star[j][1];
        let found = star
            .iter()
            .enumerate()
            .fold(SMALL_STAR, |f, (i, e)| if e[0] == b { i } else { f });
        if found < SMALL_STAR {
            twice |= claimed >> found & 1 == 1;
            claimed |= 1 << found;
            let h = star[j][2];
            let arriving = h - h % 3 + (h % 3 + 2) % 3;
            // Only this vertex writes the twins of its leaving sides.
            twins[star[found][2] as usize].store(arriving, Ordering::Relaxed);
            turn[j] = found as u8;
        }
    }
    let unclaimed = k as u32 - claimed.count_ones();
    if twice || unclaimed > 1 {
        return FAULT;
    }
    let start = if unclaimed == 1 {
        (!claimed).trailing_zeros() as usize
    } else {
        (0..k).min_by_key(|&i| star[i][2]).unwrap_or(0)
    };
    // One fan covers the whole star: the sweep from `start` meets every side before it stops.
    let (mut i, mut steps, mut going) = (start, 1, true);
    for _ in 1..k {
        let t = turn[i] as usize;
        going &= t != SMALL_STAR && t != start;
        if going {
            i = t;
            steps += 1;
        }
    }
    if steps == k {
        star[start][2]
    } else {
        FAULT
    }
}

/// A set of star positions: bits for small stars, a vector for large ones.
enum Claimed {
    Bits(u32),
    Flags(Vec<bool>),
}

fn vec_or_array(k: usize) -> Claimed {
    if k <= 32 {
        Claimed::Bits(0)
    } else {
        Claimed::Flags(vec![false; k])
    }
}

impl Claimed {
    #[inline]
    fn get(&self, i: usize) -> bool {
        match self {
            Self::Bits(b) => b >> i & 1 == 1,
            Self::Flags(f) => f[i],
        }
    }

    #[inline]
    fn set(&mut self, i: usize) {
        match self {
            Self::Bits(b) => *b |= 1 << i,
            Self::Flags(f) => f[i] = true,
        }
    }
}
