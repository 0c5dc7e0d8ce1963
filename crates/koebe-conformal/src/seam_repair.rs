//! Repair of folds in a seamed layout: a surface cut open and laid out in the plane, whose cut's
//! two sides differ by rigid motions (the rotation by the holonomy of the cones a seam encloses,
//! and a translation), as cone flattenings are.
//!
//! The plain repair ([`crate::fold_repair`]) holds the layout's boundary, which here is the cut:
//! a fold whose every vertex lies on the cut cannot be reached. This one moves a surface vertex
//! as one point. Each vertex `v` of the surface has one unknown `x_v`, its position in the chart
//! of one of its copies (the reference copy `r`); every copy `c` sits at
//! `T_c(x_v) = p_c + a_c (x_v - p_r)`, with `p` the layout before the move and `a_c` the unit
//! complex rotation from the reference copy's side of the cut to `c`'s, measured on a pair of
//! copies of one edge of the cut (twin edges). Moving `x_v` moves every copy by the same motion,
//! so the two sides of the cut stay congruent.
//!
//! The two steps of [`crate::fold_repair`] carry over to the surface:
//!
//! - the kernel step puts a vertex of a bad face at the centroid of the kernel of its whole star,
//!   the wedges of every copy brought into the reference chart by `T_c^{-1}`;
//! - the convex combination step minimises `sum w_e |T_c(x_v) - T_d(x_w)|^2` over the layout's
//!   edges `cd` around the bad faces (a connection Laplacian: its minimiser puts each free vertex
//!   at the average of its neighbours seen from its own chart, Tutte's and Floater's convex
//!   combination on the surface rather than on the cut-open disk), with `w_e` one over the
//!   number of layout edges copying the same surface edge, growing the region by 1, 2, 4, ...
//!   rings, up to every vertex not held.
//!
//! Held vertices never move: the ones the caller holds (cones, the surface's own boundary) and
//! cut vertices whose copies no twin edge relates. As in [`crate::fold_repair`], the repair never
//! hands back more bad faces than it was given.

use crate::error::ConformalError;
use crate::fold_repair::{
    bad_faces, kernel_centroid, kernel_passes, ring_rounds, unknown_slots, FoldRepair,
};
use koebe_discrete::homology::copies_of;
use koebe_linalg::{Cholesky, TripletBuilder};
use koebe_mesh::TriMesh;
use std::collections::{HashMap, HashSet};

/// A complex number as `[re, im]`.
type C = [f64; 2];

fn mul(a: C, b: C) -> C {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

fn conj(a: C) -> C {
    [a[0], -a[1]]
}

fn sub(a: C, b: C) -> C {
    [a[0] - b[0], a[1] - b[1]]
}

fn add(a: C, b: C) -> C {
    [a[0] + b[0], a[1] + b[1]]
}

/// The unit complex number `(p / q) / |p / q|`, or `None` if either is zero or not finite.
fn unit_ratio(p: C, q: C) -> Option<C> {
    let r = mul(p, conj(q));
    let n = r[0].hypot(r[1]);
    (n.is_finite() && n > 0.0).then(|| [r[0] / n, r[1] / n])
}

/// The copies of every surface vertex and the rotation of each copy from its vertex's reference
/// copy (module documentation).
struct Seams {
    /// Per layout vertex: the surface vertex it copies.
    original: Vec<usize>,
    /// Per surface vertex: its copies, the reference first.
    copies: Vec<Vec<u32>>,
    /// Per layout vertex: `a_c`.
    rotation: Vec<C>,
    /// Per surface vertex: whether it may move.
    movable: Vec<bool>,
}

impl Seams {
    fn new(
        mesh: &TriMesh,
        uv: &[[f64; 2]],
        original_vertex: &[u32],
        held: &[bool],
    ) -> Result<Self, ConformalError> {
        let n = held.len();
        let copies = copies_of(original_vertex, n).map_err(|(c, v)| {
            ConformalError::InvalidArgument(format!(
                "layout vertex {c} copies vertex {v}, beyond the {n} vertices of the surface"
            ))
        })?;
        let original: Vec<usize> = original_vertex.iter().map(|&v| v as usize).collect();
        // Twin edges: layout edges copying one surface edge, with different copies at both ends
        // (a pair sharing a copy is a face that straddles the cut, not a seam).
        let by_surface_edge = layout_edges_by_surface_edge(mesh, original_vertex);
        // Relations between copies of one vertex: rotation from copy `from` to copy `to`.
        let mut relations: Vec<Vec<(u32, u32, C)>> = vec![Vec::new(); n];
        for list in by_surface_edge.values() {
            let [(c1, d1), (c2, d2)] = list.as_slice() else {
                continue;
            };
            if c1 == c2 || d1 == d2 {
                continue;
            }
            let (z1, z2) = (
                sub(uv[*d1 as usize], uv[*c1 as usize]),
                sub(uv[*d2 as usize], uv[*c2 as usize]),
            );
            let Some(a) = unit_ratio(z2, z1) else {
                continue;
            };
            relations[original[*c1 as usize]].push((*c1, *c2, a));
            relations[original[*d1 as usize]].push((*d1, *d2, a));
        }
        let mut rotation = vec![[f64::NAN; 2]; original.len()];
        let mut movable: Vec<bool> = held.iter().map(|&h| !h).collect();
        for v in 0..n {
            let Some(&r) = copies[v].first() else {
                movable[v] = false;
                continue;
            };
            rotation[r as usize] = [1.0, 0.0];
            // Spread the rotation from the reference copy over the relations.
            let mut changed = true;
            while changed {
                changed = false;
                for &(p, q, a) in &relations[v] {
                    let (kp, kq) = (
                        rotation[p as usize][0].is_nan(),
                        rotation[q as usize][0].is_nan(),
                    );
                    if !kp && kq {
                        rotation[q as usize] = mul(a, rotation[p as usize]);
                        changed = true;
                    } else if kp && !kq {
                        rotation[p as usize] = mul(conj(a), rotation[q as usize]);
                        changed = true;
                    }
                }
            }
            if copies[v].iter().any(|&c| rotation[c as usize][0].is_nan()) {
                movable[v] = false;
            }
        }
        Ok(Self {
            original,
            copies,
            rotation,
            movable,
        })
    }

    /// Moves surface vertex `v` to `x` (in its reference chart): every copy by its motion.
    fn place(&self, uv: &mut [[f64; 2]], v: usize, x: C) {
        let r = self.copies[v][0] as usize;
        let shift = sub(x, uv[r]);
        for &c in &self.copies[v] {
            let c = c as usize;
            uv[c] = add(uv[c], mul(self.rotation[c], shift));
        }
    }

    /// The point `z` of copy `c`'s chart seen from its vertex's reference chart.
    fn to_reference(&self, uv: &[[f64; 2]], c: usize, z: C) -> C {
        let r = self.copies[self.original[c]][0] as usize;
        add(uv[r], mul(conj(self.rotation[c]), sub(z, uv[c])))
    }
}

/// The layout edges of `mesh` grouped by the surface edge they copy (keyed by its ends, the
/// smaller first), each as (copy of the smaller end, copy of the larger), once each.
pub(crate) fn layout_edges_by_surface_edge(
    mesh: &TriMesh,
    original_vertex: &[u32],
) -> HashMap<(u32, u32), Vec<(u32, u32)>> {
    let mut by_surface_edge: HashMap<(u32, u32), Vec<(u32, u32)>> = HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (c, d) = (t[k], t[(k + 1) % 3]);
            let (v, w) = (original_vertex[c as usize], original_vertex[d as usize]);
            let (key, pair) = if v < w {
                ((v, w), (c, d))
            } else {
                ((w, v), (d, c))
            };
            let list = by_surface_edge.entry(key).or_default();
            if !list.contains(&pair) {
                list.push(pair);
            }
        }
    }
    by_surface_edge
}

/// Repairs the folds of the seamed layout `uv` of `mesh` (the surface cut open; layout vertex `c`
/// copies surface vertex `original_vertex[c]`) in place, holding the surface vertices flagged in
/// `held` (one flag per surface vertex) and every copy of a vertex whose copies no twin edge
/// relates (module documentation). Returns what it did; `moved_vertex_ids` are layout vertices.
///
/// Fails with [`ConformalError::CountMismatch`] for a wrong-sized `uv` or `original_vertex`,
/// [`ConformalError::InvalidArgument`] for a copy of a vertex beyond `held`, and
/// [`ConformalError::Linalg`] if a region cannot be solved.
pub fn repair_seamed_folds(
    mesh: &TriMesh,
    uv: &mut [[f64; 2]],
    original_vertex: &[u32],
    held: &[bool],
) -> Result<FoldRepair, ConformalError> {
    for (what, found) in [
        ("map coordinates", uv.len()),
        ("copied vertices", original_vertex.len()),
    ] {
        if found != mesh.vertex_count() {
            return Err(ConformalError::CountMismatch {
                what,
                expected: mesh.vertex_count(),
                found,
            });
        }
    }
    if bad_faces(mesh, uv).is_empty() {
        return Ok(FoldRepair::default());
    }
    let seams = Seams::new(mesh, uv, original_vertex, held)?;
    let n = held.len();
    // Per surface vertex: the layout faces around any of its copies.
    let mut vertex_faces: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (f, t) in mesh.triangles().iter().enumerate() {
        for &c in t {
            vertex_faces[seams.original[c as usize]].push(f as u32);
        }
    }
    let original = uv.to_vec();
    let seeds = untangle(mesh, &seams, &vertex_faces, uv);
    ring_rounds(
        mesh,
        uv,
        &original,
        seeds,
        "seam fold repair",
        |seeds, rings| grow_region(mesh, &seams, &vertex_faces, seeds, rings),
        |free, uv| connection_combination(mesh, &seams, free, uv),
    )
}

/// The kernel step, repeated while it helps; returns the faces still bad.
fn untangle(
    mesh: &TriMesh,
    seams: &Seams,
    vertex_faces: &[Vec<u32>],
    uv: &mut [[f64; 2]],
) -> Vec<usize> {
    let tri = mesh.triangles();
    kernel_passes(mesh, uv, |c, uv| {
        let v = seams.original[c as usize];
        if !seams.movable[v] {
            return false;
        }
        // The link edges of every copy's wedge, in the reference chart.
        let link: Vec<(C, C)> = vertex_faces[v]
            .iter()
            .map(|&g| {
                let t = tri[g as usize];
                let k = (0..3)
                    .find(|&k| seams.original[t[k] as usize] == v)
                    .unwrap_or(0);
                let copy = t[k] as usize;
                let (a, b) = (uv[t[(k + 1) % 3] as usize], uv[t[(k + 2) % 3] as usize]);
                (
                    seams.to_reference(uv, copy, a),
                    seams.to_reference(uv, copy, b),
                )
            })
            .collect();
        match kernel_centroid(&link) {
            Some(p) => {
                seams.place(uv, v, p);
                true
            }
            None => false,
        }
    })
}

/// The movable surface vertices within `rings` rings of faces of the faces `seeds`.
fn grow_region(
    mesh: &TriMesh,
    seams: &Seams,
    vertex_faces: &[Vec<u32>],
    seeds: &[usize],
    rings: usize,
) -> Vec<bool> {
    let n = seams.movable.len();
    let mut inside = vec![false; n];
    let mut front = Vec::new();
    let visit = |t: [u32; 3], inside: &mut Vec<bool>, next: &mut Vec<usize>| {
        for c in t {
            let v = seams.original[c as usize];
            if !inside[v] {
                inside[v] = true;
                next.push(v);
            }
        }
    };
    for &f in seeds {
        visit(mesh.triangles()[f], &mut inside, &mut front);
    }
    for _ in 0..rings {
        let mut next = Vec::new();
        for &v in &front {
            for &f in &vertex_faces[v] {
                visit(mesh.triangles()[f as usize], &mut inside, &mut next);
            }
        }
        if next.is_empty() {
            break;
        }
        front = next;
    }
    (0..n).map(|v| inside[v] && seams.movable[v]).collect()
}

/// Minimises the connection energy of the module documentation over the `free` surface
/// vertices, the others held, and moves them (every copy by its motion).
fn connection_combination(
    mesh: &TriMesh,
    seams: &Seams,
    free: &[bool],
    uv: &mut [[f64; 2]],
) -> Result<(), ConformalError> {
    let (unknowns, slot) = unknown_slots(free);
    // Layout edges once each, weighted by one over the copies of their surface edge.
    let mut edges: HashSet<(u32, u32)> = HashSet::new();
    let mut copies_of: HashMap<(usize, usize), u32> = HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (c, d) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            if edges.insert((c, d)) {
                let (v, w) = (seams.original[c as usize], seams.original[d as usize]);
                *copies_of.entry((v.min(w), v.max(w))).or_default() += 1;
            }
        }
    }
    let m = unknowns.len();
    let mut matrix = TripletBuilder::new(2 * m, 2 * m);
    let mut rhs = vec![0.0; 2 * m];
    // T_c(x) = a_c x + k_c with k_c = p_c - a_c p_r; a held copy is the constant p_c.
    let affine = |c: usize| -> (usize, C, C, C) {
        let v = seams.original[c];
        let r = seams.copies[v][0] as usize;
        let a = seams.rotation[c];
        (v, a, sub(uv[c], mul(a, uv[r])), uv[c])
    };
    // Adds `w` times the rotation block `z` (complex multiplication by z) at block (i, j).
    let block = |matrix: &mut TripletBuilder, i: usize, j: usize, z: C, w: f64| {
        matrix.push(2 * i, 2 * j, w * z[0]);
        matrix.push(2 * i, 2 * j + 1, -w * z[1]);
        matrix.push(2 * i + 1, 2 * j, w * z[1]);
        matrix.push(2 * i + 1, 2 * j + 1, w * z[0]);
    };
    for &(c, d) in &edges {
        let (ends_c, ends_d) = (affine(c as usize), affine(d as usize));
        let (v, w) = (ends_c.0, ends_d.0);
        if v == w || !(free[v] || free[w]) {
            continue;
        }
        let weight = 1.0 / copies_of[&(v.min(w), v.max(w))] as f64;
        // Each free end: sum over its edges of conj(a_c) (T_c(x_v) - T_d(x_w)) = 0.
        for (this, other) in [(ends_c, ends_d), (ends_d, ends_c)] {
            let (v, a, k, _) = this;
            if !free[v] {
                continue;
            }
            let i = slot[v];
            block(&mut matrix, i, i, [1.0, 0.0], weight);
            let (w, b, l, held_at) = other;
            let constant = if free[w] {
                block(&mut matrix, i, slot[w], mul(conj(a), b), -weight);
                sub(k, l)
            } else {
                sub(k, held_at)
            };
            let r = mul(conj(a), constant);
            rhs[2 * i] -= weight * r[0];
            rhs[2 * i + 1] -= weight * r[1];
        }
    }
    let factor = Cholesky::new(&matrix.build()?)?;
    let x = factor.solve(&rhs);
    for (k, &v) in unknowns.iter().enumerate() {
        seams.place(uv, v, [x[2 * k], x[2 * k + 1]]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fold_repair::repair_folds;

    /// The layout mesh, its positions, the surface vertex of each layout vertex, the surface's
    /// boundary flags and the pairs (copy on side A, copy on side B).
    type ConeLayout = (TriMesh, Vec<[f64; 2]>, Vec<u32>, Vec<bool>, Vec<(u32, u32)>);

    /// A flat cone of angle `3 pi / 2` laid out as the square `[-2, 2]^2` without the quadrant
    /// `x > 0, y < 0`: the ray `y = 0, x > 0` (side A) is glued to the ray `x = 0, y < 0` (side B)
    /// by the rotation by `-pi/2` about the apex at the origin. Each unit square is split into four
    /// at its centre, a pattern the rotation keeps.
    fn cone_layout() -> ConeLayout {
        let inside = |i: i32, j: i32| !(i > 0 && j < 0);
        let mut id = HashMap::new();
        let mut uv = Vec::new();
        for j in -2..=2 {
            for i in -2..=2 {
                if inside(i, j) {
                    id.insert((i, j), uv.len() as u32);
                    uv.push([i as f64, j as f64]);
                }
            }
        }
        let mut triangles = Vec::new();
        for j in -2..2 {
            for i in -2..2 {
                if !(inside(i, j) && inside(i + 1, j) && inside(i, j + 1) && inside(i + 1, j + 1))
                    || (i >= 0 && j < 0)
                {
                    continue;
                }
                let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)].map(|k| id[&k]);
                let centre = uv.len() as u32;
                uv.push([i as f64 + 0.5, j as f64 + 0.5]);
                for k in 0..4 {
                    triangles.push([corners[k], corners[(k + 1) % 4], centre]);
                }
            }
        }
        let pairs: Vec<(u32, u32)> = (1..=2).map(|k| (id[&(k, 0)], id[&(0, -k)])).collect();
        let mut original: Vec<u32> = (0..uv.len() as u32).collect();
        for &(a, b) in &pairs {
            original[b as usize] = a;
        }
        let held: Vec<bool> = uv
            .iter()
            .map(|p| p[0].abs() == 2.0 || p[1].abs() == 2.0 || *p == [0.0, 0.0])
            .collect();
        let positions = uv.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let mesh = TriMesh::new(positions, triangles).unwrap();
        (mesh, uv, original, held, pairs)
    }

    /// A vertex on the seam pushed (both copies, by the seam's motion) past its neighbours folds
    /// faces on both sides of the cut. The plain repair, holding the cut, cannot mend them; the
    /// seamed one does and keeps the two sides related by the rotation about the apex.
    #[test]
    fn a_fold_on_the_seam_of_a_cone_is_mended_with_the_seam_kept() {
        let (mesh, mut uv, original, held, pairs) = cone_layout();
        let (a, b) = pairs[0];
        let push = [1.3, 0.2];
        uv[a as usize] = add(uv[a as usize], push);
        // The motion from side A to side B: z -> -i z.
        uv[b as usize] = add(uv[b as usize], mul([0.0, -1.0], push));
        let before = bad_faces(&mesh, &uv).len();
        assert!(before >= 2, "{before}");
        let mut plain = uv.clone();
        let plain_report = repair_folds(&mesh, &mut plain).unwrap();
        assert!(plain_report.bad_faces_after > 0, "{plain_report:?}");
        let folded = uv.clone();
        let report = repair_seamed_folds(&mesh, &mut uv, &original, &held).unwrap();
        assert_eq!(report.bad_faces_before, before);
        assert_eq!(report.bad_faces_after, 0, "{report:?}");
        assert!(bad_faces(&mesh, &uv).is_empty());
        for &(a, b) in &pairs {
            let seen_from_b = mul([0.0, -1.0], uv[a as usize]);
            let gap = sub(seen_from_b, uv[b as usize]);
            assert!(gap[0].hypot(gap[1]) < 1e-12, "{a} {b}: {gap:?}");
        }
        for (c, &v) in original.iter().enumerate() {
            if held[v as usize] {
                assert_eq!(uv[c], folded[c], "held vertex {c} moved");
            }
        }
        assert!(report.moved_vertex_ids.contains(&a) && report.moved_vertex_ids.contains(&b));
    }

    /// The flat grid is its own convex combination on the surface (every star, its wedges on
    /// both sides of the seam brought together, is a regular star): from scrambled positions
    /// (every copy moved by the seam's motion) the connection step over every vertex not held
    /// gives back the grid, across the seam too.
    #[test]
    fn the_connection_step_gives_back_the_flat_cone() {
        let (mesh, grid, original, held, _) = cone_layout();
        let mut uv = grid.clone();
        let seams = Seams::new(&mesh, &uv, &original, &held).unwrap();
        let free = seams.movable.clone();
        assert_eq!(free.iter().filter(|&&f| f).count(), 6 + 12);
        for (v, &f) in free.iter().enumerate() {
            if f {
                let r = seams.copies[v][0] as usize;
                let t = v as f64;
                let x = add(uv[r], [0.3 * t.sin(), 0.4 * t.cos()]);
                seams.place(&mut uv, v, x);
            }
        }
        assert!(uv != grid);
        connection_combination(&mesh, &seams, &free, &mut uv).unwrap();
        for (c, (p, q)) in uv.iter().zip(&grid).enumerate() {
            let d = sub(*p, *q);
            assert!(d[0].hypot(d[1]) < 1e-12, "vertex {c}: {p:?} against {q:?}");
        }
    }

    /// A layout without folds is left alone, and a copy of a vertex beyond the surface is an
    /// error naming it.
    #[test]
    fn a_layout_without_folds_is_left_alone_and_bad_copies_are_refused() {
        let (mesh, mut uv, original, held, _) = cone_layout();
        let before = uv.clone();
        let report = repair_seamed_folds(&mesh, &mut uv, &original, &held).unwrap();
        assert_eq!((report.bad_faces_before, report.moved_vertices), (0, 0));
        assert_eq!(uv, before);
        let mut beyond = original.clone();
        beyond[0] = 99;
        uv[0] = [5.0, 5.0];
        let e = repair_seamed_folds(&mesh, &mut uv, &beyond, &held).unwrap_err();
        assert!(e.to_string().contains("copies vertex 99"), "{e}");
    }
}
