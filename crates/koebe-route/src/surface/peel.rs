//! Boundary triangles that encroach on a boundary side, peeled off.

use std::collections::HashMap;

/// `triangles` (counter-clockwise, node indices at `positions`) without those on the boundary
/// that encroach on a boundary side: the corner opposite a side that no other triangle shares
/// is obtuse, so the corner lies inside the side's diametral circle. Removed repeatedly (each
/// removal makes the triangle's two shorter sides boundary sides), so every boundary side is
/// left a Gabriel edge of the surface. On the convex hull of a uniform deployment a hull edge
/// many nodes long bounds slivers whose far corners, laid out on the arc that the edge becomes
/// on a circle, cross the edge's chord and turn over.
pub(super) fn peel_encroached(triangles: Vec<[u32; 3]>, positions: &[[f64; 2]]) -> Vec<[u32; 3]> {
    let key = |a: u32, b: u32| [a.min(b), a.max(b)];
    let mut faces_of: HashMap<[u32; 2], Vec<usize>> = HashMap::with_capacity(3 * triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for c in 0..3 {
            faces_of
                .entry(key(t[c], t[(c + 1) % 3]))
                .or_default()
                .push(f);
        }
    }
    let encroaching = |t: [u32; 3], faces_of: &HashMap<[u32; 2], Vec<usize>>| {
        (0..3).any(|c| {
            let (a, b, o) = (t[c], t[(c + 1) % 3], t[(c + 2) % 3]);
            let [p, q, r] = [a, b, o].map(|v| positions[v as usize]);
            faces_of[&key(a, b)].len() == 1
                && (p[0] - r[0]) * (q[0] - r[0]) + (p[1] - r[1]) * (q[1] - r[1]) < 0.0
        })
    };
    let mut removed = vec![false; triangles.len()];
    let mut queue: Vec<usize> = (0..triangles.len()).collect();
    while let Some(f) = queue.pop() {
        if removed[f] || !encroaching(triangles[f], &faces_of) {
            continue;
        }
        removed[f] = true;
        let t = triangles[f];
        for c in 0..3 {
            if let Some(faces) = faces_of.get_mut(&key(t[c], t[(c + 1) % 3])) {
                faces.retain(|&g| g != f);
                queue.extend(faces.iter().copied());
            }
        }
    }
    triangles
        .into_iter()
        .zip(removed)
        .filter(|&(_, r)| !r)
        .map(|(t, _)| t)
        .collect()
}
