//! Repair of folds in a planar map: the flipped (or degenerate) faces and a few rings of faces
//! around them are laid out again by a convex combination map (Tutte 1963, Floater 1997) with
//! every other vertex held where the map put it.
//!
//! Each free vertex goes to the average of its neighbours (uniform weights), which is a
//! Dirichlet problem `L_FF x_F = -L_FK x_K` for the free vertices `F` with the rest `K` fixed.
//! Floater's theorem makes the result an embedding when the fixed ring around the region is a
//! convex polygon; it need not be for a small region, so the region grows (1, 2, 4, ... rings)
//! until no face is flipped or degenerate, up to the whole interior, where it is Tutte's
//! embedding with the map's own boundary (an embedding for a convex boundary such as the unit
//! circle). The mesh's boundary vertices never move.
//!
//! Before the rings, each free vertex of a flipped face is moved into the kernel of its star
//! (the points from which every edge of its link is seen counter-clockwise: an intersection of
//! half-planes), when that kernel has interior; its centroid makes every face of the star
//! positive. This local untangling repairs folds next to a non-convex boundary (the tip of a
//! slit, a hole's rim), where a ring region's fixed polygon is not convex and Floater's theorem
//! does not apply. The repair never hands back more bad faces than it was given: if neither step
//! helps, the map with the fewest is kept.

use crate::bijectivity::is_degenerate;
use crate::error::ConformalError;
use koebe_linalg::{Cholesky, TripletBuilder};
use koebe_mesh::geometry::bounding_box;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use serde::{Deserialize, Serialize};

/// How many times the region may grow (rings 1, 2, 4, ..., 2^(MAX_ROUNDS - 1)) before the
/// whole interior is laid out.
const MAX_ROUNDS: usize = 10;

/// What a fold repair did.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct FoldRepair {
    /// Flipped or degenerate faces before the repair.
    pub bad_faces_before: usize,
    /// Flipped or degenerate faces after it (0 when the repair succeeded).
    pub bad_faces_after: usize,
    /// Vertices the repair moved (laid out again at a new position).
    pub moved_vertices: usize,
    /// Their ids, increasing (`moved_vertices` of them).
    pub moved_vertex_ids: Vec<u32>,
    /// Rings of faces around the bad faces in the last region laid out (0: no region was laid
    /// out, because nothing was bad or the kernel step alone repaired it).
    pub rings: usize,
    /// Whether the last region was the whole interior (Tutte's embedding with the map's
    /// boundary).
    pub whole_interior: bool,
}

impl FoldRepair {
    /// This report widened to the moves made before the repair, from the map `before` to the
    /// repaired `uv` of `mesh`: the bad faces counted in `before`, and every vertex where `uv`
    /// differs from it counted as moved.
    pub(crate) fn since(mut self, mesh: &TriMesh, before: &[[f64; 2]], uv: &[[f64; 2]]) -> Self {
        self.bad_faces_before = bad_faces(mesh, before).len();
        self.moved_vertex_ids = (0..uv.len() as u32)
            .filter(|&v| uv[v as usize] != before[v as usize])
            .collect();
        self.moved_vertices = self.moved_vertex_ids.len();
        self
    }
}

/// The number of `triangles` whose image in `uv` has signed area `<= 0`.
pub(crate) fn flipped_count(triangles: &[[u32; 3]], uv: &[[f64; 2]]) -> usize {
    triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
        })
        .count()
}

/// Faces of `uv` that are flipped (signed area `<= 0`) or degenerate (orientation not determined
/// in double precision, as in [`crate::bijectivity::Certificate::degenerate_faces`]).
pub fn bad_faces(mesh: &TriMesh, uv: &[[f64; 2]]) -> Vec<usize> {
    (0..mesh.face_count())
        .filter(|&f| {
            let [a, b, c] = mesh.triangles()[f].map(|v| uv[v as usize]);
            let (e1, e2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            let signed = e1[0] * e2[1] - e1[1] * e2[0];
            signed <= 0.0 || is_degenerate(signed, e1[0].hypot(e1[1]), e2[0].hypot(e2[1]))
        })
        .collect()
}

/// Repairs the folds of the planar map `uv` (#V by 2) of `mesh` in place (module
/// documentation) and says what it did. A map without flipped or degenerate faces is left as it
/// is.
///
/// Fails with [`ConformalError::CountMismatch`] if `uv` does not have one entry per vertex, with
/// the [`koebe_mesh::MeshError`] of a mesh that is not a manifold, and with
/// [`ConformalError::Linalg`] if a region cannot be solved (it touches no fixed vertex: a closed
/// mesh).
pub fn repair_folds(mesh: &TriMesh, uv: &mut [[f64; 2]]) -> Result<FoldRepair, ConformalError> {
    if uv.len() != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "map coordinates",
            expected: mesh.vertex_count(),
            found: uv.len(),
        });
    }
    if bad_faces(mesh, uv).is_empty() {
        return Ok(FoldRepair::default());
    }
    let fixed = Topology::new(mesh)?.is_boundary_vertex();
    repair_with_fixed(mesh, uv, &fixed)
}

/// [`repair_folds`] with the vertices flagged in `fixed` held (the boundary, and for a patch cut
/// from a larger mesh every vertex of a face outside it). Every vertex not fixed must have its
/// whole star in `mesh`; `uv` has one entry per vertex.
pub(crate) fn repair_with_fixed(
    mesh: &TriMesh,
    uv: &mut [[f64; 2]],
    fixed: &[bool],
) -> Result<FoldRepair, ConformalError> {
    if bad_faces(mesh, uv).is_empty() {
        return Ok(FoldRepair::default());
    }
    let n = mesh.vertex_count();
    let mut vertex_faces: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (f, t) in mesh.triangles().iter().enumerate() {
        for &v in t {
            vertex_faces[v as usize].push(f as u32);
        }
    }
    let original = uv.to_vec();
    let seeds = untangle(mesh, &vertex_faces, fixed, uv);
    ring_rounds(
        mesh,
        uv,
        &original,
        seeds,
        "fold repair",
        |seeds, rings| grow_region(mesh, &vertex_faces, fixed, seeds, rings),
        |free, uv| convex_combination(mesh, &vertex_faces, free, uv),
    )
}

/// The rounds of growing regions that the planar repairs share. `uv` is the map after the
/// kernel step, `original` the map before it and `seeds` the faces still bad. The region
/// `region(seeds, rings)` (free flags) is laid out by `lay_out` for rings 1, 2, 4, ...,
/// 2^(MAX_ROUNDS - 1) and last `usize::MAX` (everything that may move), the bad faces of each
/// round joining the seeds, until none is bad; the state with the fewest bad faces (the
/// original first, so the repair never adds any) is kept in `uv` and reported.
pub(crate) fn ring_rounds(
    mesh: &TriMesh,
    uv: &mut [[f64; 2]],
    original: &[[f64; 2]],
    mut seeds: Vec<usize>,
    label: &'static str,
    mut region: impl FnMut(&[usize], usize) -> Vec<bool>,
    mut lay_out: impl FnMut(&[bool], &mut [[f64; 2]]) -> Result<(), ConformalError>,
) -> Result<FoldRepair, ConformalError> {
    let before = bad_faces(mesh, original).len();
    // The state with the fewest bad faces: their count, the map, the rings, whether the whole
    // interior was laid out.
    let mut best = (before, original.to_vec(), 0, false);
    if seeds.len() < best.0 {
        best = (seeds.len(), uv.to_vec(), 0, false);
    }
    for round in 0..=MAX_ROUNDS {
        crate::progress::report(label, round as f64 / (MAX_ROUNDS + 1) as f64);
        if seeds.is_empty() {
            break;
        }
        let rings = if round == MAX_ROUNDS {
            usize::MAX
        } else {
            1 << round
        };
        let free = region(&seeds, rings);
        if free.iter().all(|&f| !f) {
            break;
        }
        lay_out(&free, uv)?;
        let whole = round == MAX_ROUNDS;
        let now = bad_faces(mesh, uv);
        if now.len() < best.0 {
            best = (
                now.len(),
                uv.to_vec(),
                rings.min(1 << (MAX_ROUNDS - 1)),
                whole,
            );
        }
        if now.is_empty() {
            break;
        }
        seeds.extend(now);
        seeds.sort_unstable();
        seeds.dedup();
    }
    uv.copy_from_slice(&best.1);
    let moved_vertex_ids: Vec<u32> = (0..uv.len() as u32)
        .filter(|&v| uv[v as usize] != original[v as usize])
        .collect();
    Ok(FoldRepair {
        bad_faces_before: before,
        bad_faces_after: best.0,
        moved_vertices: moved_vertex_ids.len(),
        moved_vertex_ids,
        rings: best.2,
        whole_interior: best.3,
    })
}

/// Passes of the kernel untangling before the rings.
const UNTANGLE_PASSES: usize = 8;

/// The kernel step of the module documentation, repeated while it helps: every free vertex of a
/// bad face goes to the centroid of its star's kernel (when the kernel has interior). Returns
/// the faces still bad.
fn untangle(
    mesh: &TriMesh,
    vertex_faces: &[Vec<u32>],
    fixed: &[bool],
    uv: &mut [[f64; 2]],
) -> Vec<usize> {
    let tri = mesh.triangles();
    kernel_passes(mesh, uv, |v, uv| {
        let v = v as usize;
        if fixed[v] {
            return false;
        }
        // The link edges a -> b of the faces (v, a, b), counter-clockwise.
        let link: Vec<([f64; 2], [f64; 2])> = vertex_faces[v]
            .iter()
            .map(|&g| {
                let t = tri[g as usize];
                let c = t.iter().position(|&w| w as usize == v).unwrap_or(0);
                (uv[t[(c + 1) % 3] as usize], uv[t[(c + 2) % 3] as usize])
            })
            .collect();
        match kernel_centroid(&link) {
            Some(p) => {
                uv[v] = p;
                true
            }
            None => false,
        }
    })
}

/// The passes of a kernel step that the planar repairs share: `step(vertex, uv)` is offered
/// every vertex of every bad face and says whether it moved it; passes repeat (at most
/// `UNTANGLE_PASSES`) while they lower the count of bad faces. Returns the faces still bad.
pub(crate) fn kernel_passes(
    mesh: &TriMesh,
    uv: &mut [[f64; 2]],
    mut step: impl FnMut(u32, &mut [[f64; 2]]) -> bool,
) -> Vec<usize> {
    let tri = mesh.triangles();
    let mut bad = bad_faces(mesh, uv);
    for _ in 0..UNTANGLE_PASSES {
        let mut changed = false;
        for &f in &bad {
            for v in tri[f] {
                changed |= step(v, uv);
            }
        }
        let now = bad_faces(mesh, uv);
        let done = now.is_empty() || !changed || now.len() >= bad.len();
        bad = now;
        if done {
            break;
        }
    }
    bad
}

/// The centroid of `{p : every (a, b) in link has p strictly left of a -> b}`, or `None` if that
/// convex region has no interior. Clips the bounding box of the link, enlarged, by each
/// half-plane in turn (Sutherland and Hodgman 1974).
pub(crate) fn kernel_centroid(link: &[([f64; 2], [f64; 2])]) -> Option<[f64; 2]> {
    let (lo, hi) = bounding_box(link.iter().flat_map(|(a, b)| [a, b]));
    let pad = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if !(pad.is_finite() && pad > 0.0) {
        return None;
    }
    let (lo, hi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
    let mut poly = vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    for &(a, b) in link {
        let side = |p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        let mut out = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp > 0.0 {
                out.push(p);
            }
            if (sp > 0.0) != (sq > 0.0) && sp != sq {
                let t = sp / (sp - sq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
        poly = out;
        if poly.len() < 3 {
            return None;
        }
    }
    // Centroid of the convex polygon by its triangle fan.
    let (mut area, mut c) = (0.0, [0.0, 0.0]);
    for k in 1..poly.len() - 1 {
        let (p, q, r) = (poly[0], poly[k], poly[k + 1]);
        let a = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
        area += a;
        for i in 0..2 {
            c[i] += a * (p[i] + q[i] + r[i]) / 3.0;
        }
    }
    let scale = pad * pad;
    (area > 1e-24 * scale).then(|| [c[0] / area, c[1] / area])
}

/// The vertices within `rings` rings of faces of the faces `seeds`, except the `fixed` ones.
fn grow_region(
    mesh: &TriMesh,
    vertex_faces: &[Vec<u32>],
    fixed: &[bool],
    seeds: &[usize],
    rings: usize,
) -> Vec<bool> {
    let n = mesh.vertex_count();
    let mut inside = vec![false; n];
    let mut front: Vec<usize> = Vec::new();
    for &f in seeds {
        for v in mesh.triangles()[f] {
            if !inside[v as usize] {
                inside[v as usize] = true;
                front.push(v as usize);
            }
        }
    }
    for _ in 0..rings {
        let mut next = Vec::new();
        for &v in &front {
            for &f in &vertex_faces[v] {
                for w in mesh.triangles()[f as usize] {
                    if !inside[w as usize] {
                        inside[w as usize] = true;
                        next.push(w as usize);
                    }
                }
            }
        }
        if next.is_empty() {
            break;
        }
        front = next;
    }
    (0..n).map(|v| inside[v] && !fixed[v]).collect()
}

/// The `free` vertices in order, and each vertex's place among them (`usize::MAX` for a held
/// one): the unknowns of a repair's linear solve.
pub(crate) fn unknown_slots(free: &[bool]) -> (Vec<usize>, Vec<usize>) {
    let unknowns: Vec<usize> = (0..free.len()).filter(|&v| free[v]).collect();
    let mut slot = vec![usize::MAX; free.len()];
    for (k, &v) in unknowns.iter().enumerate() {
        slot[v] = k;
    }
    (unknowns, slot)
}

/// Lays out the `free` vertices as the average of their neighbours, the others fixed.
fn convex_combination(
    mesh: &TriMesh,
    vertex_faces: &[Vec<u32>],
    free: &[bool],
    uv: &mut [[f64; 2]],
) -> Result<(), ConformalError> {
    let (unknowns, slot) = unknown_slots(free);
    let m = unknowns.len();
    let mut matrix = TripletBuilder::new(m, m);
    let mut rhs = vec![0.0; 2 * m];
    let mut neighbours = Vec::new();
    for (k, &v) in unknowns.iter().enumerate() {
        neighbours.clear();
        for &f in &vertex_faces[v] {
            neighbours.extend(
                mesh.triangles()[f as usize]
                    .iter()
                    .map(|&w| w as usize)
                    .filter(|&w| w != v),
            );
        }
        neighbours.sort_unstable();
        neighbours.dedup();
        matrix.push(k, k, neighbours.len() as f64);
        for &w in &neighbours {
            if free[w] {
                matrix.push(k, slot[w], -1.0);
            } else {
                rhs[k] += uv[w][0];
                rhs[m + k] += uv[w][1];
            }
        }
    }
    let factor = Cholesky::new(&matrix.build()?)?;
    let mut x = rhs;
    factor.solve_in_place(&mut x, 2);
    for (k, &v) in unknowns.iter().enumerate() {
        uv[v] = [x[k], x[m + k]];
    }
    Ok(())
}
