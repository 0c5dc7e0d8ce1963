//! Twins of a manifold, consistently oriented triangle list, found without sorting or hashing.
//!
//! A counting sort by tail vertex puts every vertex's leaving sides side by side: the faces are
//! split into a few contiguous blocks, one task each, and every task counts its block's sides per
//! vertex (one scan of its faces), then, after a parallel prefix sum over vertices and blocks,
//! places them in one shared buffer (a second scan of its faces). Then the vertices are split into
//! ranges, one task each, and every vertex's leaving sides are paired with the arriving ones of its
//! own faces, and its faces checked to form a single fan. Each vertex's leaving sides come in
//! ascending order and every decision depends on one vertex's faces only, so the outcome does not
//! depend on the number of threads.
//!
//! The same pass counts the connected components: once every vertex is known to be one fan, two
//! faces that share a vertex are joined through that fan, so the components of the faces (joined
//! across edges) are those of the vertex graph (isolated vertices left out). Each range joins its
//! vertices along every edge `v -> w` it sees with `w < v`, and along its boundary sides whatever
//! the order, in its own union-find forest; the edges that leave the range are joined afterwards.

use super::join;
use crate::connectivity::NONE;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};

/// Below this many faces a single task does all the work.
const MIN_PARALLEL_FACES: usize = 1 << 15;

/// At most this many tasks (each keeps a count per vertex).
const MAX_TASKS: usize = 8;

/// The twins and starting halfedges of a manifold, consistently oriented triangle list.
pub(crate) struct Pairing {
    /// Twin of every halfedge, `3 #F` (`NONE` on the boundary).
    pub twins: Vec<u32>,
    /// Per vertex: its boundary side if it has one, else its lowest leaving halfedge; `NONE` for
    /// an unreferenced vertex.
    pub vertex_halfedges: Vec<u32>,
    /// Number of halfedges without twin (one per boundary vertex).
    pub boundary_halfedges: usize,
    /// Number of connected components of the faces.
    pub components: usize,
    /// Space of #F by 3 `u32` that the pairing used and no longer needs (contents unspecified),
    /// to be reused for a per-face result.
    pub spare: Vec<[u32; 3]>,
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

/// What one task found for its range of vertices.
struct Found {
    /// Lowest vertex of the range where the pairing failed.
    fault: Option<usize>,
    boundary_halfedges: usize,
    /// Edges `[v, w]` from a vertex of the range to one outside it, still to be joined.
    crossing: Vec<[u32; 2]>,
}

/// Pairs the sides of `triangles` on `vertex_count` vertices; see [`Failure`] for when it fails.
pub(crate) fn pair(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Pairing, Failure> {
    let faces = triangles.len();
    if vertex_count == 0 {
        return match faces {
            0 => Ok(Pairing {
                twins: Vec::new(),
                vertex_halfedges: Vec::new(),
                boundary_halfedges: 0,
                components: 0,
                spare: Vec::new(),
            }),
            _ => Err(Failure::IndexOutOfRange(0)),
        };
    }
    let tasks = if faces < MIN_PARALLEL_FACES {
        1
    } else {
        rayon::current_num_threads().clamp(1, MAX_TASKS)
    };
    let face_chunk = faces.div_ceil(tasks).max(1);
    let vertex_chunk = vertex_count.div_ceil(tasks);
    // Every block of faces counts the sides it has leaving each vertex.
    let counted: Vec<(Vec<u32>, bool)> = triangles
        .par_chunks(face_chunk)
        .map(|block| count_leaving(vertex_count, block))
        .collect();
    if counted.iter().any(|&(_, bad)| bad) {
        return Err(first_bad_face(vertex_count, triangles));
    }
    let mut cursors: Vec<Vec<u32>> = counted.into_iter().map(|(c, _)| c).collect();
    let ends = block_offsets(vertex_count, &mut cursors, vertex_chunk);
    // Block `b` writes the sides leaving `v` after those of the blocks before it, so every
    // vertex's leaving sides come out in ascending order.
    let slots: Vec<[AtomicU32; 3]> = (0..faces)
        .into_par_iter()
        .with_min_len(1 << 14)
        .map(|_| Default::default())
        .collect();
    triangles
        .par_chunks(face_chunk)
        .zip(cursors.par_iter_mut())
        .enumerate()
        .for_each(|(b, (block, cursor))| {
            place(block, (b * face_chunk) as u32, cursor, slots.as_flattened())
        });
    drop(cursors);
    let twins: Vec<AtomicU32> = (0..3 * faces)
        .into_par_iter()
        .with_min_len(1 << 14)
        .map(|_| AtomicU32::new(NONE))
        .collect();
    let mut vertex_halfedges = vec![NONE; vertex_count];
    let mut parent = vec![0u32; vertex_count];
    let mut found: Vec<Found> = vertex_halfedges
        .par_chunks_mut(vertex_chunk)
        .zip(parent.par_chunks_mut(vertex_chunk))
        .enumerate()
        .map(|(r, (starts, parent))| {
            let lo = r * vertex_chunk;
            pair_stars(
                triangles,
                slots.as_flattened(),
                &ends,
                lo,
                starts,
                &twins,
                parent,
            )
        })
        .collect();
    if let Some(v) = found.iter().find_map(|f| f.fault) {
        return Err(Failure::Vertex(v));
    }
    let components = count_components(&mut parent, &vertex_halfedges, &mut found);
    // In-place: sequential maps between types of one layout reuse the allocations.
    let twins: Vec<u32> = twins.into_iter().map(AtomicU32::into_inner).collect();
    let spare: Vec<[u32; 3]> = slots
        .into_iter()
        .map(|s| s.map(AtomicU32::into_inner))
        .collect();
    Ok(Pairing {
        twins,
        vertex_halfedges,
        boundary_halfedges: found.iter().map(|f| f.boundary_halfedges).sum(),
        components,
        spare,
    })
}

/// Joins the edges that cross between vertex ranges (`found[r].crossing`) in the forests the
/// ranges left in `parent`, and counts the roots among the vertices with a face.
fn count_components(parent: &mut [u32], vertex_halfedges: &[u32], found: &mut [Found]) -> usize {
    for [v, w] in found
        .iter_mut()
        .flat_map(|f| std::mem::take(&mut f.crossing))
    {
        join(parent, v, w);
    }
    parent
        .par_iter()
        .zip(vertex_halfedges)
        .with_min_len(1 << 14)
        .enumerate()
        .filter(|&(v, (&p, &h))| p as usize == v && h != NONE)
        .count()
}

/// Per vertex, the number of sides of `block` leaving it, and whether a face of `block` has an
/// index out of range or repeats a vertex.
fn count_leaving(vertex_count: usize, block: &[[u32; 3]]) -> (Vec<u32>, bool) {
    let n = vertex_count as u32;
    let mut counts = vec![0u32; vertex_count];
    let mut bad = false;
    for t in block {
        bad |= (t[0] >= n) | (t[1] >= n) | (t[2] >= n);
        bad |= (t[0] == t[1]) | (t[1] == t[2]) | (t[2] == t[0]);
        if !bad {
            for &v in t {
                counts[v as usize] += 1;
            }
        }
    }
    (counts, bad)
}

/// Turns the per-block counts `cursors[b][v]` into the slot where block `b` puts its first side
/// leaving `v`: the sides leaving lower vertices come first, then those of lower blocks. Returns,
/// per vertex, the slot after its last leaving side. Vertex ranges of `chunk` run in parallel.
fn block_offsets(vertex_count: usize, cursors: &mut [Vec<u32>], chunk: usize) -> Vec<u32> {
    let ranges = vertex_count.div_ceil(chunk);
    let mut by_range: Vec<Vec<&mut [u32]>> = (0..ranges).map(|_| Vec::new()).collect();
    for c in cursors.iter_mut() {
        for (r, piece) in c.chunks_mut(chunk).enumerate() {
            by_range[r].push(piece);
        }
    }
    let totals: Vec<u32> = by_range
        .par_iter()
        .map(|pieces| pieces.iter().map(|p| p.iter().sum::<u32>()).sum())
        .collect();
    let mut base = 0u32;
    let bases: Vec<u32> = totals
        .iter()
        .map(|&t| {
            base += t;
            base - t
        })
        .collect();
    let mut ends = vec![0u32; vertex_count];
    ends.par_chunks_mut(chunk)
        .zip(by_range.par_iter_mut())
        .zip(bases)
        .for_each(|((ends, pieces), mut slot)| {
            for (i, end) in ends.iter_mut().enumerate() {
                for piece in pieces.iter_mut() {
                    let here = piece[i];
                    piece[i] = slot;
                    slot += here;
                }
                *end = slot;
            }
        });
    ends
}

/// The failure for a face list with a bad face: the lowest face with an index out of range, else
/// the lowest face that repeats a vertex.
fn first_bad_face(vertex_count: usize, triangles: &[[u32; 3]]) -> Failure {
    let n = vertex_count as u32;
    match triangles.iter().position(|t| t.iter().any(|&v| v >= n)) {
        Some(face) => Failure::IndexOutOfRange(face),
        None => Failure::RepeatedVertex(
            triangles
                .iter()
                .position(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
                .unwrap_or(0),
        ),
    }
}

/// Counting sort of the halfedges of `block` (faces `first_face..`) by their tail into `slots`:
/// `cursor[v]` is where the block's next side leaving `v` goes, and is advanced past it.
fn place(block: &[[u32; 3]], first_face: u32, cursor: &mut [u32], slots: &[AtomicU32]) {
    for (f, t) in block.iter().enumerate() {
        let h = 3 * (first_face + f as u32);
        // Corner i is the tail of the side opposite corner i + 2.
        for (i, c) in [(0, 2), (1, 0), (2, 1)] {
            let slot = &mut cursor[t[i] as usize];
            // Slots are disjoint between blocks: relaxed stores are plain stores.
            slots[*slot as usize].store(h + c, Ordering::Relaxed);
            *slot += 1;
        }
    }
}

/// Pairs the stars of the vertices `lo..lo + starts.len()`, whose leaving sides sit in
/// `slots[ends[v - 1]..ends[v]]`, sets each one's starting halfedge in `starts`, and joins the
/// vertices along its edges (module documentation) in the union-find forest `parent` of the range
/// (one entry per vertex, left holding vertex indices).
fn pair_stars(
    triangles: &[[u32; 3]],
    slots: &[AtomicU32],
    ends: &[u32],
    lo: usize,
    starts: &mut [u32],
    twins: &[AtomicU32],
    parent: &mut [u32],
) -> Found {
    // The forest holds positions in the range while the range is paired.
    for (i, p) in parent.iter_mut().enumerate() {
        *p = i as u32;
    }
    let local = |w: u32| (w as usize).wrapping_sub(lo);
    let mut stamps = Stamps::new(ends.len());
    let mut star = Vec::new();
    let mut found = Found {
        fault: None,
        boundary_halfedges: 0,
        crossing: Vec::new(),
    };
    let mut begin = if lo == 0 { 0 } else { ends[lo - 1] };
    for (i, start) in starts.iter_mut().enumerate() {
        let end = ends[lo + i];
        star.clear();
        star.extend(slots[begin as usize..end as usize].iter().map(|h| {
            let h = h.load(Ordering::Relaxed);
            let t = triangles[(h / 3) as usize];
            let c = (h % 3) as usize;
            [t[(c + 2) % 3], t[c], h]
        }));
        let v = (lo + i) as u32;
        let boundary_head = match pair_star(&star, begin, &mut stamps, twins) {
            Star::Fault => {
                found.fault = Some(lo + i);
                break;
            }
            Star::Empty => None,
            Star::Interior(h) => {
                *start = h;
                None
            }
            Star::Boundary(h) => {
                *start = h;
                found.boundary_halfedges += 1;
                star.iter().find(|e| e[2] == h).map(|e| e[0])
            }
        };
        // An interior edge is joined from its higher end, a boundary edge from its tail.
        let heads = star.iter().map(|e| e[0]).filter(|&w| w < v);
        for w in heads.chain(boundary_head.filter(|&w| w > v)) {
            if local(w) < parent.len() {
                join(parent, i as u32, local(w) as u32);
            } else {
                found.crossing.push([v, w]);
            }
        }
        begin = end;
    }
    for p in parent.iter_mut() {
        *p += lo as u32;
    }
    found
}

/// The outcome for one vertex star.
enum Star {
    /// No face uses the vertex.
    Empty,
    /// One closed fan; its lowest leaving halfedge.
    Interior(u32),
    /// One open fan; the boundary side leaving the vertex.
    Boundary(u32),
    /// Two sides leave towards one vertex or arrive from one, more than one side is left without
    /// twin, or the faces form more than one fan.
    Fault,
}

/// Per-task scratch for [`pair_star`].
struct Stamps {
    /// `slot + 1` of the leaving side that last had this vertex as its head (0 for none); slots
    /// are unique over all stars, so a stamp from another star never reads as one of this star.
    head_at: Vec<u32>,
    /// Per position in the star: `claimed_by` in [`pair_star`] (reused from star to star, so
    /// that each star initialises only its own entries).
    claimed_by: Vec<u32>,
}

impl Stamps {
    fn new(vertex_count: usize) -> Self {
        Self {
            head_at: vec![0; vertex_count],
            claimed_by: Vec::new(),
        }
    }
}

/// For a vertex whose leaving sides `h` (ascending) are `star` (`[head, third, h]` each) and sit
/// in slots `first..first + star.len()`: sets the twin of each leaving side `v -> w` to the
/// arriving side `w -> v` of the same star (only this vertex writes the twins of its leaving
/// sides), and says whether the faces form one fan and where it starts.
fn pair_star(star: &[[u32; 3]], first: u32, stamps: &mut Stamps, twins: &[AtomicU32]) -> Star {
    let k = star.len();
    if k == 0 {
        return Star::Empty;
    }
    let mine = |stamp: u32| stamp.wrapping_sub(first + 1) < k as u32;
    for (i, e) in star.iter().enumerate() {
        let stamp = &mut stamps.head_at[e[0] as usize];
        if mine(*stamp) {
            return Star::Fault; // two sides leave towards one vertex
        }
        *stamp = first + i as u32 + 1;
    }
    // `claimed_by[i]`: the face whose arriving side is the twin of the side leaving in face i.
    stamps.claimed_by.clear();
    stamps.claimed_by.resize(k, NONE);
    let claimed_by = &mut stamps.claimed_by;
    let mut unmatched = NONE;
    for (j, e) in star.iter().enumerate() {
        let stamp = stamps.head_at[e[1] as usize];
        if !mine(stamp) {
            if unmatched != NONE {
                return Star::Fault; // two sides without twin
            }
            unmatched = j as u32;
            continue;
        }
        let i = (stamp - first - 1) as usize;
        if claimed_by[i] != NONE {
            return Star::Fault; // two sides arrive from one vertex
        }
        claimed_by[i] = j as u32;
        let h = e[2];
        twins[star[i][2] as usize].store(h - h % 3 + (h % 3 + 2) % 3, Ordering::Relaxed);
    }
    // One fan covers the whole star: going back from the face whose arriving side has no twin
    // (or from face 0 when every side has one) meets every face before it stops.
    let origin = if unmatched == NONE { 0 } else { unmatched };
    let (mut i, mut steps) = (origin as usize, 1);
    loop {
        let j = claimed_by[i];
        if j == NONE || j == origin || steps > k {
            break;
        }
        i = j as usize;
        steps += 1;
    }
    match (steps == k, unmatched == NONE) {
        (false, _) => Star::Fault,
        (true, true) => Star::Interior(star[0][2]),
        // The sweep ended at the side leaving into the boundary.
        (true, false) => Star::Boundary(star[i][2]),
    }
}
