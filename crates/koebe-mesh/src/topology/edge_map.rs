//! Undirected edges and vertex stars of an arbitrary triangle list, built by counting sort.
//!
//! Halfedge convention shared by the whole crate: halfedge `h = 3 f + c` is the side of face `f`
//! *opposite* corner `c`, running from corner `c + 1` to corner `c + 2` (mod 3). So halfedge `h`
//! has the length `lengths[f][c]` of [`crate::geometry::face_edge_lengths`], and `3 f + (c + 1) % 3`
//! is the next halfedge of the same face.
//!
//! Nothing here assumes a manifold: an edge may have any number of incident faces, faces may repeat
//! vertices, and vertices may be unreferenced.

use crate::error::MeshError;
use crate::trimesh::TriMesh;
use rayon::prelude::*;

/// The largest face count whose halfedge indices `3 f + c` fit a `u32` (with `u32::MAX` kept free
/// as the "none" sentinel).
pub const MAX_FACES: usize = (u32::MAX / 3) as usize;

/// Fails with [`MeshError::TooManyFaces`] when `face_count > MAX_FACES`.
pub(crate) fn check_face_count(face_count: usize) -> Result<(), MeshError> {
    if face_count > MAX_FACES {
        Err(MeshError::TooManyFaces {
            count: face_count,
            max: MAX_FACES,
        })
    } else {
        Ok(())
    }
}

/// Tail (source vertex) of halfedge `h`.
#[inline]
pub(crate) fn tail(triangles: &[[u32; 3]], h: u32) -> u32 {
    let (f, c) = ((h / 3) as usize, (h % 3) as usize);
    triangles[f][(c + 1) % 3]
}

/// Head (target vertex) of halfedge `h`.
#[inline]
pub(crate) fn head(triangles: &[[u32; 3]], h: u32) -> u32 {
    let (f, c) = ((h / 3) as usize, (h % 3) as usize);
    triangles[f][(c + 2) % 3]
}

/// Whether a triangle names some vertex twice.
#[inline]
pub(crate) fn has_repeated_vertex(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[2] == t[0]
}

/// Every undirected edge of a triangle list once, with the halfedges on it.
///
/// Edges are the distinct unordered vertex pairs `{t[c+1], t[c+2]}` over all faces and corners,
/// stored as `[lo, hi]` with `lo <= hi` and sorted lexicographically (a face that repeats a vertex
/// contributes a loop edge `[v, v]`). Works on any mesh; the cost is two counting-sort passes over
/// the `3 #F` halfedges plus short per-vertex sorts, with no hashing.
#[derive(Clone, Debug, Default)]
pub struct EdgeMap {
    edges: Vec<[u32; 2]>,
    incidence_start: Vec<u32>,
    incidences: Vec<u32>,
    face_edges: Vec<[u32; 3]>,
}

impl EdgeMap {
    /// Builds the edge map of `mesh`. Fails only with [`MeshError::TooManyFaces`].
    pub fn new(mesh: &TriMesh) -> Result<Self, MeshError> {
        Self::from_triangles(mesh.vertex_count(), mesh.triangles())
    }

    /// Builds the edge map of `triangles` (#F by 3, every index `< vertex_count`).
    ///
    /// Fails with [`MeshError::TooManyFaces`] beyond [`MAX_FACES`] faces and with
    /// [`MeshError::IndexOutOfRange`] naming the first face with an index `>= vertex_count`.
    pub fn from_triangles(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Self, MeshError> {
        check_face_count(triangles.len())?;
        check_indices(vertex_count, triangles)?;
        // Bucket the halfedges by their smaller endpoint; key = (larger endpoint, halfedge).
        let mut start = vec![0u32; vertex_count + 1];
        for t in triangles {
            for c in 0..3 {
                let lo = t[(c + 1) % 3].min(t[(c + 2) % 3]);
                start[lo as usize + 1] += 1;
            }
        }
        prefix_sum(&mut start);
        let mut keys = vec![0u64; 3 * triangles.len()];
        let mut cursor = start.clone();
        for (f, t) in triangles.iter().enumerate() {
            for c in 0..3 {
                let (a, b) = (t[(c + 1) % 3], t[(c + 2) % 3]);
                let (lo, hi) = (a.min(b), a.max(b));
                let slot = &mut cursor[lo as usize];
                keys[*slot as usize] = (u64::from(hi) << 32) | (3 * f + c) as u64;
                *slot += 1;
            }
        }
        // Sort each bucket and count its distinct partners, in parallel over vertex ranges.
        let pieces = split_buckets(&mut keys, &start);
        let counts: Vec<Vec<u32>> = pieces
            .into_par_iter()
            .map(|(v0, v1, slice)| {
                let base = start[v0] as usize;
                (v0..v1)
                    .map(|v| {
                        let bucket =
                            &mut slice[start[v] as usize - base..start[v + 1] as usize - base];
                        bucket.sort_unstable();
                        distinct_partners(bucket)
                    })
                    .collect()
            })
            .collect();
        let mut edge_start = Vec::with_capacity(vertex_count + 1);
        edge_start.push(0u32);
        let mut total = 0u32;
        for c in counts.iter().flatten() {
            total += c;
            edge_start.push(total);
        }
        // Emit edges and incidence offsets per vertex (keys are now in (lo, hi, h) order).
        let per_vertex: Vec<(Vec<[u32; 2]>, Vec<u32>)> = (0..vertex_count)
            .into_par_iter()
            .with_min_len(1024)
            .fold(
                || (Vec::new(), Vec::new()),
                |(mut edges, mut offsets), v| {
                    let (s, e) = (start[v] as usize, start[v + 1] as usize);
                    let bucket = &keys[s..e];
                    for (i, k) in bucket.iter().enumerate() {
                        let hi = (k >> 32) as u32;
                        if i == 0 || (bucket[i - 1] >> 32) as u32 != hi {
                            edges.push([v as u32, hi]);
                            offsets.push((s + i) as u32);
                        }
                    }
                    (edges, offsets)
                },
            )
            .collect();
        let mut edges = Vec::with_capacity(total as usize);
        let mut incidence_start = Vec::with_capacity(total as usize + 1);
        for (e, o) in per_vertex {
            edges.extend(e);
            incidence_start.extend(o);
        }
        incidence_start.push(keys.len() as u32);
        let incidences: Vec<u32> = keys.par_iter().map(|&k| k as u32).collect();
        let face_edges = triangles
            .par_iter()
            .map(|t| {
                let mut fe = [0u32; 3];
                for (c, slot) in fe.iter_mut().enumerate() {
                    let (a, b) = (t[(c + 1) % 3], t[(c + 2) % 3]);
                    let (lo, hi) = (a.min(b) as usize, a.max(b));
                    let (e0, e1) = (edge_start[lo] as usize, edge_start[lo + 1] as usize);
                    let offset = edges[e0..e1].iter().position(|e| e[1] == hi).unwrap_or(0);
                    *slot = (e0 + offset) as u32;
                }
                fe
            })
            .collect();
        Ok(Self {
            edges,
            incidence_start,
            incidences,
            face_edges,
        })
    }

    /// Number of distinct undirected edges, #E.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Endpoints `[lo, hi]` (`lo <= hi`) of every edge, #E by 2, in lexicographic order.
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }

    /// The halfedges `3 f + c` lying on edge `e` (`e < edge_count()`), ascending.
    pub fn halfedges(&self, e: usize) -> &[u32] {
        let (s, t) = (
            self.incidence_start[e] as usize,
            self.incidence_start[e + 1] as usize,
        );
        &self.incidences[s..t]
    }

    /// Number of face sides on edge `e`: 1 on a boundary, 2 inside a manifold, more where the
    /// edge is non-manifold (a face that repeats a vertex may count twice).
    pub fn face_count_of(&self, e: usize) -> usize {
        (self.incidence_start[e + 1] - self.incidence_start[e]) as usize
    }

    /// Per face, the edge opposite each corner, #F by 3 (`face_edges[f][c]` is the edge of
    /// halfedge `3 f + c`).
    pub fn face_edges(&self) -> &[[u32; 3]] {
        &self.face_edges
    }
}

/// Fails with [`MeshError::IndexOutOfRange`] naming the first face with an index `>= vertex_count`.
pub(crate) fn check_indices(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    match triangles
        .iter()
        .enumerate()
        .find(|(_, t)| t.iter().any(|&v| v as usize >= vertex_count))
    {
        Some((face, t)) => Err(MeshError::IndexOutOfRange {
            face,
            vertex: t
                .iter()
                .map(|&v| v as usize)
                .find(|&v| v >= vertex_count)
                .unwrap_or(vertex_count),
            vertex_count,
        }),
        None => Ok(()),
    }
}

/// The halfedges leaving each vertex, as compressed rows: `out[start[v]..start[v + 1]]` holds
/// `[head, third, h]` for every halfedge `h` with tail `v` (`third` is the face's remaining
/// vertex, the tail of the side `prev(h)` that arrives at `v`), in ascending `h`. So the star of
/// a vertex alone tells all its sides: leaving ones `v -> head` and arriving ones `third -> v`.
#[derive(Clone, Debug, Default)]
pub(crate) struct VertexStars {
    pub start: Vec<u32>,
    pub out: Vec<[u32; 3]>,
}

impl VertexStars {
    /// Counting sort of the halfedges by tail. `triangles` must be index-checked.
    ///
    /// In parallel over vertex ranges: every task scans all faces and keeps the corners of its own
    /// vertices, so each vertex's list is in ascending `h` whatever the number of threads.
    pub fn new(vertex_count: usize, triangles: &[[u32; 3]]) -> Self {
        let tasks = rayon::current_num_threads().clamp(1, 64);
        let chunk = vertex_count.div_ceil(tasks).max(1 << 12);
        let mut start = vec![0u32; vertex_count + 1];
        start[1..]
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(i, counts)| {
                let lo = (i * chunk) as u32;
                let len = counts.len() as u32;
                for t in triangles {
                    for &v in t {
                        let k = v.wrapping_sub(lo);
                        if k < len {
                            counts[k as usize] += 1;
                        }
                    }
                }
            });
        prefix_sum(&mut start);
        let mut out = vec![[0u32; 3]; 3 * triangles.len()];
        // Split `out` at the vertex-range boundaries.
        let mut pieces = Vec::new();
        let mut rest: &mut [[u32; 3]] = &mut out;
        let mut lo = 0;
        while lo < vertex_count {
            let hi = (lo + chunk).min(vertex_count);
            let len = (start[hi] - start[lo]) as usize;
            let (piece, tail) = std::mem::take(&mut rest).split_at_mut(len);
            pieces.push((lo, hi, piece));
            rest = tail;
            lo = hi;
        }
        pieces.into_par_iter().for_each(|(lo, hi, piece)| {
            let base = start[lo];
            let mut cursor: Vec<u32> = start[lo..hi].iter().map(|&s| s - base).collect();
            let (lo32, len) = (lo as u32, (hi - lo) as u32);
            for (f, t) in triangles.iter().enumerate() {
                for c in 0..3 {
                    let k = t[(c + 1) % 3].wrapping_sub(lo32);
                    if k < len {
                        let slot = &mut cursor[k as usize];
                        piece[*slot as usize] = [t[(c + 2) % 3], t[c], (3 * f + c) as u32];
                        *slot += 1;
                    }
                }
            }
        });
        Self { start, out }
    }

    /// `[head, third, h]` of the halfedges leaving `v`.
    #[inline]
    pub fn of(&self, v: usize) -> &[[u32; 3]] {
        &self.out[self.start[v] as usize..self.start[v + 1] as usize]
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.start.len() - 1
    }
}

/// Number of fans of faces around every vertex: the connected components of its link, where two
/// faces at `v` are joined when they share an edge through `v`. 0 for an unreferenced vertex,
/// 1 for a manifold vertex. Faces that repeat a vertex are left out (they are reported on their own).
pub(crate) fn vertex_fan_counts(stars: &VertexStars) -> Vec<u32> {
    (0..stars.vertex_count())
        .into_par_iter()
        .with_min_len(256)
        .map_init(
            || (Vec::<u32>::new(), Vec::<u32>::new()),
            |(nodes, parent), v| super::scan::fan_count(v as u32, stars.of(v), nodes, parent),
        )
        .collect()
}

/// Root of `x` in a union-find forest, with path halving.
pub(crate) fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[parent[x as usize] as usize];
        parent[x as usize] = p;
        x = p;
    }
    x
}

/// Joins the trees of `a` and `b` in a union-find forest under the lower of their roots (so every
/// root is the lowest element of its tree).
pub(crate) fn join(parent: &mut [u32], a: u32, b: u32) {
    let (a, b) = (find(parent, a), find(parent, b));
    if a != b {
        parent[a.max(b) as usize] = a.min(b);
    }
}

/// Turns per-slot counts `a[1..]` (with `a[0] = 0`) into offsets in place.
pub(crate) fn prefix_sum(a: &mut [u32]) {
    for i in 1..a.len() {
        a[i] += a[i - 1];
    }
}

/// Number of distinct high halves in a sorted bucket of keys.
fn distinct_partners(bucket: &[u64]) -> u32 {
    let mut n = 0;
    for (i, k) in bucket.iter().enumerate() {
        if i == 0 || (bucket[i - 1] >> 32) != (k >> 32) {
            n += 1;
        }
    }
    n
}

/// Splits `data` (bucketed by `start`, #V + 1 offsets) into contiguous runs of whole buckets of
/// roughly equal size, for parallel work: `(first vertex, end vertex, slice)`.
fn split_buckets<'a, T>(data: &'a mut [T], start: &[u32]) -> Vec<(usize, usize, &'a mut [T])> {
    let vertex_count = start.len() - 1;
    let pieces = (rayon::current_num_threads() * 8).max(1);
    let target = (data.len() / pieces).max(4096);
    let mut out = Vec::new();
    let mut rest = data;
    let mut v0 = 0;
    while v0 < vertex_count {
        let s0 = start[v0] as usize;
        let wanted = (s0 + target).min(start[vertex_count] as usize);
        // First vertex boundary at or beyond `wanted`.
        let v1 = match start[v0 + 1..].binary_search(&(wanted as u32)) {
            Ok(i) => v0 + 1 + i,
            Err(i) => (v0 + 1 + i).min(vertex_count),
        }
        .max(v0 + 1);
        let len = start[v1] as usize - s0;
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
        out.push((v0, v1, head));
        rest = tail;
        v0 = v1;
    }
    out
}
