//! The boundary cycles of a set of counter-clockwise triangles and the chords of its holes,
//! found on the nodes before the surface is assembled into a mesh, so that the mesh is built
//! once.

/// The directed sides of counter-clockwise triangles (node indices), grouped by their tail.
pub(super) struct Sides {
    /// Entries of node `a` are `start[a]..start[a + 1]`.
    start: Vec<u32>,
    /// Per entry, the side's head.
    head: Vec<u32>,
    /// Per entry, the triangle the side belongs to.
    face: Vec<u32>,
}

impl Sides {
    /// Indexes the sides of `triangles` (nodes below `n`) by a counting sort on their tails.
    pub(super) fn new(n: usize, triangles: &[[u32; 3]]) -> Self {
        let mut start = vec![0u32; n + 1];
        for t in triangles {
            for &v in t {
                start[v as usize + 1] += 1;
            }
        }
        for k in 0..n {
            start[k + 1] += start[k];
        }
        let mut cursor = start.clone();
        let mut head = vec![0u32; 3 * triangles.len()];
        let mut face = vec![0u32; 3 * triangles.len()];
        for (f, t) in triangles.iter().enumerate() {
            for c in 0..3 {
                let slot = &mut cursor[t[c] as usize];
                head[*slot as usize] = t[(c + 1) % 3];
                face[*slot as usize] = f as u32;
                *slot += 1;
            }
        }
        Self { start, head, face }
    }

    fn entries(&self, a: u32) -> std::ops::Range<usize> {
        self.start[a as usize] as usize..self.start[a as usize + 1] as usize
    }

    /// The triangle with the directed side from `a` to `b`.
    pub(super) fn face(&self, a: u32, b: u32) -> Option<u32> {
        self.entries(a)
            .find(|&k| self.head[k] == b)
            .map(|k| self.face[k])
    }

    /// Whether the side from `a` to `b` is a boundary side: it is a side of a triangle and no
    /// triangle has the side from `b` to `a`.
    fn is_boundary(&self, a: u32, b: u32) -> bool {
        self.face(b, a).is_none()
    }

    /// The head of the first boundary side leaving `a`.
    fn boundary_from(&self, a: u32) -> Option<u32> {
        self.entries(a)
            .map(|k| self.head[k])
            .find(|&b| self.is_boundary(a, b))
    }
}

/// The boundary cycles of `triangles` (node indices, counter-clockwise; every node on at most
/// one boundary side leaving it, as after the repair of pinched fans), the surface on their
/// left, in the order and rotation `koebe_mesh::topology::Topology::boundary_loops` gives the
/// mesh whose vertices are the nodes numbered by first appearance in `triangles`: each cycle
/// starts at the tail of its least side (by the sorted pair of those vertex numbers), and the
/// cycles are sorted by that side.
pub(super) fn boundary_cycles(n: usize, triangles: &[[u32; 3]], sides: &Sides) -> Vec<Vec<u32>> {
    let mut number = vec![u32::MAX; n];
    let mut next = 0u32;
    for t in triangles {
        for &v in t {
            if number[v as usize] == u32::MAX {
                number[v as usize] = next;
                next += 1;
            }
        }
    }
    let mut seen = vec![false; n];
    let mut keyed: Vec<([u32; 2], Vec<u32>)> = Vec::new();
    for t in triangles {
        for c in 0..3 {
            let (first, second) = (t[c], t[(c + 1) % 3]);
            if seen[first as usize] || !sides.is_boundary(first, second) {
                continue;
            }
            let mut cycle = Vec::new();
            let mut key = [u32::MAX; 2];
            let mut at = 0;
            let (mut a, mut b) = (first, second);
            while !seen[a as usize] {
                seen[a as usize] = true;
                let (na, nb) = (number[a as usize], number[b as usize]);
                let k = [na.min(nb), na.max(nb)];
                if k < key {
                    key = k;
                    at = cycle.len();
                }
                cycle.push(a);
                match sides.boundary_from(b) {
                    Some(c) => (a, b) = (b, c),
                    None => break,
                }
            }
            cycle.rotate_left(at);
            keyed.push((key, cycle));
        }
    }
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, c)| c).collect()
}

/// The index in `cycles` of the outer cycle: the one of largest signed area at `positions`
/// (the last of equals).
pub(super) fn outer_cycle(cycles: &[Vec<u32>], positions: &[[f64; 2]]) -> usize {
    let area = |cycle: &[u32]| {
        let mut a = 0.0;
        for k in 0..cycle.len() {
            let p = positions[cycle[k] as usize];
            let q = positions[cycle[(k + 1) % cycle.len()] as usize];
            a += p[0] * q[1] - p[1] * q[0];
        }
        0.5 * a
    };
    (0..cycles.len())
        .max_by(|&a, &b| area(&cycles[a]).total_cmp(&area(&cycles[b])))
        .unwrap_or(0)
}

/// The triangles (indices into `triangles`, ascending) cut off by chords of the holes: a side
/// shared by two triangles between two nodes of one hole's cycle that is not a side of the
/// cycle. In a circle domain both ends lie on the hole's circle, so the chord runs inside the
/// hole's disk and the triangles between it and the cycle fold over (an ear of the hole, a node
/// with a single triangle, is the usual case). Per chord, the side whose triangles reach no
/// side of the `outer` cycle: the chord joins two points of one boundary of a planar surface,
/// so it cuts the surface in two. Both sides are searched in turn, one triangle at a time, so
/// that the work is about twice the size of the side cut off.
pub(super) fn hole_chord_regions(
    triangles: &[[u32; 3]],
    sides: &Sides,
    holes: &[Vec<u32>],
    outer: &[u32],
    n: usize,
) -> Vec<usize> {
    const NONE: u32 = u32::MAX;
    const OUTER: u32 = u32::MAX - 1;
    let mut cycle_of = vec![NONE; n];
    for (h, cycle) in holes.iter().enumerate() {
        for &v in cycle {
            cycle_of[v as usize] = h as u32;
        }
    }
    for &v in outer {
        cycle_of[v as usize] = OUTER;
    }
    let mut dropped = vec![false; triangles.len()];
    // Per triangle, the chord whose search last reached it (`usize::MAX`: none yet).
    let mut mark = vec![(usize::MAX, 0u8); triangles.len()];
    let mut chord = 0usize;
    for t in triangles {
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            let h = cycle_of[a as usize];
            // Each side once, from its smaller end; a side of a cycle has one triangle.
            if a > b || h == NONE || h == OUTER || cycle_of[b as usize] != h {
                continue;
            }
            let (Some(f), Some(g)) = (sides.face(a, b), sides.face(b, a)) else {
                continue;
            };
            chord += 1;
            let mut search = [Search::new(f, chord, 0), Search::new(g, chord, 1)];
            for s in &search {
                mark[s.found[0] as usize] = (chord, s.tag);
            }
            let region = loop {
                let mut done = None;
                for s in search.iter_mut() {
                    if !s.reaches_outer && s.step(triangles, sides, [a, b], &cycle_of, &mut mark) {
                        done = Some(s.tag);
                        break;
                    }
                }
                match done {
                    Some(tag) => break Some(tag as usize),
                    None if search.iter().all(|s| s.reaches_outer) => break None,
                    None => {}
                }
            };
            if let Some(side) = region {
                for &f in &search[side].found {
                    dropped[f as usize] = true;
                }
            }
        }
    }
    (0..triangles.len()).filter(|&f| dropped[f]).collect()
}

/// The search of one side of a chord: the triangles reached from a seed without crossing the
/// chord.
struct Search {
    found: Vec<u32>,
    next: usize,
    chord: usize,
    tag: u8,
    reaches_outer: bool,
}

impl Search {
    fn new(seed: u32, chord: usize, tag: u8) -> Self {
        Self {
            found: vec![seed],
            next: 0,
            chord,
            tag,
            reaches_outer: false,
        }
    }

    /// Visits one more triangle; true when the side is complete without reaching the outer
    /// cycle (`reaches_outer` is set when a side of the outer cycle is met).
    fn step(
        &mut self,
        triangles: &[[u32; 3]],
        sides: &Sides,
        chord: [u32; 2],
        cycle_of: &[u32],
        mark: &mut [(usize, u8)],
    ) -> bool {
        let Some(&f) = self.found.get(self.next) else {
            return true;
        };
        self.next += 1;
        let t = triangles[f as usize];
        for c in 0..3 {
            let (u, w) = (t[c], t[(c + 1) % 3]);
            if [u.min(w), u.max(w)] == chord {
                continue;
            }
            match sides.face(w, u) {
                Some(g) => {
                    if mark[g as usize] != (self.chord, self.tag) {
                        mark[g as usize] = (self.chord, self.tag);
                        self.found.push(g);
                    }
                }
                None => {
                    let outer = u32::MAX - 1;
                    if cycle_of[u as usize] == outer && cycle_of[w as usize] == outer {
                        self.reaches_outer = true;
                        return false;
                    }
                }
            }
        }
        self.next == self.found.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_mesh::topology::Topology;
    use koebe_mesh::TriMesh;

    /// The counter-clockwise triangles of the unit squares of a 6 by 6 grid of nodes (node
    /// `6 j + i` at `(i, j)`) but the squares in `removed` (by their lower left corner), in a
    /// shuffled order, so that nodes are first seen out of order.
    fn grid_without(removed: &[(u32, u32)]) -> (Vec<[u32; 3]>, Vec<[f64; 2]>) {
        let id = |i: u32, j: u32| 6 * j + i;
        let mut triangles = Vec::new();
        for j in 0..5 {
            for i in 0..5 {
                if !removed.contains(&(i, j)) {
                    triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                    triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                }
            }
        }
        triangles.reverse();
        triangles.swap(1, 7);
        let positions = (0..36).map(|v| [(v % 6) as f64, (v / 6) as f64]).collect();
        (triangles, positions)
    }

    #[test]
    fn the_cycles_are_the_mesh_topologys_boundary_loops() {
        // Two holes of one square each and a notch of three squares in the outer boundary.
        let (triangles, positions) = grid_without(&[(1, 1), (3, 1), (2, 4), (3, 4), (3, 3)]);
        let sides = Sides::new(36, &triangles);
        let cycles = boundary_cycles(36, &triangles, &sides);
        // The mesh numbered by first appearance, as the surface numbers it.
        let mut number = [u32::MAX; 36];
        let mut nodes = Vec::new();
        for t in &triangles {
            for &v in t {
                if number[v as usize] == u32::MAX {
                    number[v as usize] = nodes.len() as u32;
                    nodes.push(v);
                }
            }
        }
        let local: Vec<[u32; 3]> = triangles
            .iter()
            .map(|t| t.map(|v| number[v as usize]))
            .collect();
        let points: Vec<[f64; 2]> = nodes.iter().map(|&v| positions[v as usize]).collect();
        let mesh = TriMesh::from_planar(&points, local).unwrap();
        let loops: Vec<Vec<u32>> = Topology::new(&mesh)
            .unwrap()
            .boundary_loops
            .into_iter()
            .map(|l| l.into_iter().map(|v| nodes[v as usize]).collect())
            .collect();
        assert_eq!(cycles, loops);
        assert_eq!(cycles.len(), 3);
        let outer = outer_cycle(&cycles, &positions);
        // 20 sides around the grid, 4 more around the notch.
        assert_eq!(cycles[outer].len(), 24);
        assert!((0..3).all(|k| k == outer || cycles[k].len() == 4));
    }

    #[test]
    fn a_chord_of_a_hole_cuts_off_the_peninsula_inside_it() {
        // A U-shaped hole (squares (1, 1), (2, 1), (3, 1), (1, 2), (3, 2)) around the square
        // (2, 2): the side from (2, 3) to (3, 3) joins two nodes of the hole's cycle across
        // the surface (and so does the square's diagonal), and the square hangs into the
        // hole from it.
        let removed = [(1, 1), (2, 1), (3, 1), (1, 2), (3, 2)];
        let (triangles, positions) = grid_without(&removed);
        let sides = Sides::new(36, &triangles);
        let cycles = boundary_cycles(36, &triangles, &sides);
        let outer = outer_cycle(&cycles, &positions);
        let holes: Vec<Vec<u32>> = (0..cycles.len())
            .filter(|&k| k != outer)
            .map(|k| cycles[k].clone())
            .collect();
        assert_eq!(holes.len(), 1);
        let cut = hole_chord_regions(&triangles, &sides, &holes, &cycles[outer], 36);
        let mut corners: Vec<[u32; 3]> = cut
            .iter()
            .map(|&f| {
                let mut t = triangles[f];
                t.sort_unstable();
                t
            })
            .collect();
        corners.sort_unstable();
        assert_eq!(corners, vec![[14, 15, 21], [14, 20, 21]]);
        // Without the peninsula the hole has no chord.
        let kept: Vec<[u32; 3]> = (0..triangles.len())
            .filter(|f| !cut.contains(f))
            .map(|f| triangles[f])
            .collect();
        let sides = Sides::new(36, &kept);
        let cycles = boundary_cycles(36, &kept, &sides);
        let outer = outer_cycle(&cycles, &positions);
        assert_eq!(cycles.len(), 2);
        assert!(hole_chord_regions(
            &kept,
            &sides,
            &[cycles[1 - outer].clone()],
            &cycles[outer],
            36
        )
        .is_empty());
    }
}
