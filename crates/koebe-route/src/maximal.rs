//! The maximal circle packing of a triangulated disk in the unit disk, and the
//! Koebe-Andreev-Thurston packing of a triangulated sphere (Koebe 1936, Andreev 1970, Thurston
//! 1985; Stephenson, "Introduction to circle packing", 2005, chapters 6 and 8).
//!
//! The maximal packing is the hyperbolic one whose boundary circles are horocycles: interior
//! curvature 0 by the circle packing flow of `koebe_conformal` in the hyperbolic background
//! (Newton's method on the discrete Ricci energy; Chow and Luo 2003) with every boundary radius
//! held at [`HOROCYCLE_RADIUS`]. A hyperbolic circle of that radius differs from a horocycle
//! only at the order of `exp(-2 R)`, below double precision, in every angle the flow uses:
//! at a corner `v` of a triangle of tangent circles, `sin^2(theta_v / 2) = q(v, u) q(v, w)`
//! with `q(v, u) = sinh r_u / sinh(r_v + r_u)`, which tends to `exp(-r_v)` as `r_u` grows.
//!
//! The circles are laid out in the Poincare disk from the root (the interior vertex farthest in
//! hops from the boundary, at the origin) across the triangles: a vertex is placed from a
//! placed interior neighbour `a` by the disk automorphism that takes `a`'s centre to the
//! origin, where the new circle's hyperbolic centre lies on a ray at distance `r_a + r_v` and
//! its Euclidean circle spans `tanh(r_a / 2)` to `tanh(r_a / 2 + r_v)` along it; the circle is
//! mapped back by the automorphism (a Mobius map takes circles to circles, in closed form). So
//! a horocycle is drawn from quantities of moderate size, never from its own centre, which a
//! near-horocycle has at `1 - |z|` of about `exp(-R)`.
//!
//! A sphere is packed through the disk: one vertex is taken out, the maximal packing of the
//! rest (a disk) makes the unit circle the removed vertex's circle, inverse stereographic
//! projection carries the circles onto the sphere, and a Mobius transformation centres the
//! packing so that the centroid of the circles' centres is the origin (the circles spread over
//! the whole sphere; a symmetric complex gets its symmetric packing).

use crate::error::RouteError;
use koebe_conformal::circle_packing::{
    circle_packing_flow, Background, BoundaryCondition, CirclePackingOptions, CirclePattern,
    Termination,
};
use koebe_mesh::TriMesh;
use serde::Serialize;
use std::collections::VecDeque;

/// The hyperbolic radius of the boundary circles of a maximal packing: a horocycle to double
/// precision (see the module documentation).
pub const HOROCYCLE_RADIUS: f64 = 20.0;

/// A circle packing of a triangulated disk in the unit disk.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiskPacking {
    /// Circle centres, #V.
    pub centers: Vec<[f64; 2]>,
    /// Circle radii, #V.
    pub radii: Vec<f64>,
    /// `max | |c_i - c_j| - (r_i + r_j) | / (r_i + r_j)` over the edges: 0 for an exact packing.
    pub tangency_residual: f64,
    /// `max | 1 - |c_b| - r_b | / r_b` over the boundary circles: 0 when each touches the unit
    /// circle from inside.
    pub boundary_residual: f64,
    /// The flow's final largest curvature error at the interior vertices, radians.
    pub curvature_residual: f64,
    /// Newton steps of the flow.
    pub iterations: usize,
    /// Triangles whose centres turn clockwise (0 for a univalent packing).
    pub flipped_faces: usize,
}

/// A circle packing on the unit sphere: circle `i` is the cap of points within angle
/// `radii[i]` of `centers[i]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpherePacking {
    /// Cap centres (unit vectors), #V.
    pub centers: Vec<[f64; 3]>,
    /// Angular radii, #V.
    pub radii: Vec<f64>,
    /// `max | angle(c_i, c_j) - (r_i + r_j) | / (r_i + r_j)` over the edges.
    pub tangency_residual: f64,
    /// The norm of the centroid of the cap centres after the Mobius normalization.
    pub centroid_norm: f64,
    /// The vertex taken out for the disk packing (its circle is the unit circle's image).
    pub removed_vertex: usize,
    /// Newton steps of the flow.
    pub iterations: usize,
    /// Steps of the Mobius normalization.
    pub centering_steps: usize,
}

/// The maximal packing of the disk triangulated by `triangles` (counter-clockwise, on
/// `vertex_count` vertices, every one used): interior circles with angle sum `2 pi`, boundary
/// circles touching the unit circle from inside, the root at the origin (see the module
/// documentation) and its first neighbour's centre on the positive x axis.
///
/// Fails with [`RouteError::Mesh`] or [`RouteError::Conformal`] for triangles that are not a
/// connected oriented manifold, with [`RouteError::Surface`] if they are not a disk with an
/// interior vertex or the flow does not converge.
pub fn maximal_packing(
    triangles: &[[u32; 3]],
    vertex_count: usize,
) -> Result<DiskPacking, RouteError> {
    let mesh = TriMesh::from_planar(&vec![[0.0; 2]; vertex_count], triangles.to_vec())?;
    let pattern = CirclePattern::tangency(&mesh, Background::Hyperbolic)?;
    let boundary = pattern.boundary_vertices().to_vec();
    if pattern.euler_characteristic() != 1 || !boundary.contains(&true) {
        return Err(RouteError::Surface(format!(
            "a maximal packing needs a disk: {}",
            pattern.topology().describe()
        )));
    }
    let n = vertex_count;
    let u0: Vec<f64> = (0..n)
        .map(|v| {
            let r = if boundary[v] { HOROCYCLE_RADIUS } else { 1.0 };
            (0.5 * r).tanh().ln()
        })
        .collect();
    let options = CirclePackingOptions {
        boundary: BoundaryCondition::FixedRadii,
        tolerance: 1e-13,
        max_iterations: 200,
        ..CirclePackingOptions::default()
    };
    let flow = circle_packing_flow(&pattern, &u0, &options)?;
    let report = &flow.report;
    if !(report.converged
        || report.termination == Termination::Stalled && report.curvature_residual < 1e-10)
    {
        return Err(RouteError::Surface(format!(
            "the maximal packing flow stopped ({:?}) at curvature error {:.3e} after {} steps",
            report.termination, report.curvature_residual, report.iterations
        )));
    }
    // The boundary radii are the fixed ones exactly, not their round trip through u.
    let radii: Vec<f64> = (0..n)
        .map(|v| {
            if boundary[v] {
                HOROCYCLE_RADIUS
            } else {
                flow.radii[v]
            }
        })
        .collect();
    let (centers, euclidean) = poincare_layout(triangles, &radii, &boundary)?;
    let tangency_residual = pattern
        .edge_vertices()
        .iter()
        .map(|&[i, j]| {
            let (i, j) = (i as usize, j as usize);
            let d = (centers[i][0] - centers[j][0]).hypot(centers[i][1] - centers[j][1]);
            (d - euclidean[i] - euclidean[j]).abs() / (euclidean[i] + euclidean[j])
        })
        .fold(0.0, f64::max);
    let boundary_residual = (0..n)
        .filter(|&v| boundary[v])
        .map(|v| (1.0 - centers[v][0].hypot(centers[v][1]) - euclidean[v]).abs() / euclidean[v])
        .fold(0.0, f64::max);
    let flipped_faces = triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| centers[v as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
        })
        .count();
    Ok(DiskPacking {
        centers,
        radii: euclidean,
        tangency_residual,
        boundary_residual,
        curvature_residual: report.curvature_residual,
        iterations: report.iterations,
        flipped_faces,
    })
}

/// A complex number as `[re, im]`.
type C = [f64; 2];

fn mul(a: C, b: C) -> C {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

fn conj(a: C) -> C {
    [a[0], -a[1]]
}

fn add(a: C, b: C) -> C {
    [a[0] + b[0], a[1] + b[1]]
}

fn norm2(a: C) -> f64 {
    a[0] * a[0] + a[1] * a[1]
}

/// The disk automorphism `w -> (w + z) / (1 + conj(z) w)` (taking 0 to `z`), or its inverse
/// `w -> (w - z) / (1 - conj(z) w)` with `-z`, applied to the circle of centre `c` and radius
/// `r`: for `T(w) = (alpha w + beta) / (gamma w + delta)` the image has centre
/// `((alpha c + beta) conj(gamma c + delta) - alpha conj(gamma) r^2) / D` and radius
/// `r |alpha delta - beta gamma| / |D|`, `D = |gamma c + delta|^2 - |gamma|^2 r^2`.
fn move_circle(z: C, c: C, r: f64) -> (C, f64) {
    let gamma = conj(z);
    let gc_d = add(mul(gamma, c), [1.0, 0.0]);
    let d = norm2(gc_d) - norm2(gamma) * r * r;
    let top = add(mul(add(c, z), conj(gc_d)), [-z[0] * r * r, -z[1] * r * r]);
    ([top[0] / d, top[1] / d], r * (1.0 - norm2(z)) / d.abs())
}

/// The point `w` moved by the automorphism taking 0 to `z`.
fn move_point(z: C, w: C) -> C {
    let num = add(w, z);
    let den = add(mul(conj(z), w), [1.0, 0.0]);
    let s = norm2(den);
    let q = mul(num, conj(den));
    [q[0] / s, q[1] / s]
}

/// `sinh r_u / sinh(r_v + r_u)`, without overflow or cancellation.
fn ratio(rv: f64, ru: f64) -> f64 {
    (-rv).exp() * (-2.0 * ru).exp_m1() / (-2.0 * (rv + ru)).exp_m1()
}

/// The angle at `v` of the hyperbolic triangle of tangent circles of radii `rv`, `ru`, `rw`.
fn corner_angle(rv: f64, ru: f64, rw: f64) -> f64 {
    2.0 * (ratio(rv, ru) * ratio(rv, rw)).sqrt().min(1.0).asin()
}

/// The Euclidean circles (centres, radii) in the Poincare disk of the hyperbolic packing with
/// `radii` on `triangles` (see the module documentation); `boundary` marks the vertices never
/// used as pivots.
fn poincare_layout(
    triangles: &[[u32; 3]],
    radii: &[f64],
    boundary: &[bool],
) -> Result<(Vec<C>, Vec<f64>), RouteError> {
    let n = radii.len();
    let mut faces_of: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (f, t) in triangles.iter().enumerate() {
        for c in 0..3 {
            faces_of[t[c] as usize].push(f as u32);
            neighbours[t[c] as usize].push(t[(c + 1) % 3]);
        }
    }
    // The root: the interior vertex farthest in hops from the boundary.
    let mut depth = vec![u32::MAX; n];
    let mut queue: VecDeque<u32> = (0..n as u32).filter(|&v| boundary[v as usize]).collect();
    for &v in &queue {
        depth[v as usize] = 0;
    }
    while let Some(v) = queue.pop_front() {
        for &w in &neighbours[v as usize] {
            if depth[w as usize] == u32::MAX {
                depth[w as usize] = depth[v as usize] + 1;
                queue.push_back(w);
            }
        }
    }
    let root = (0..n)
        .filter(|&v| !boundary[v])
        .max_by_key(|&v| (depth[v], usize::MAX - v))
        .ok_or_else(|| RouteError::Surface("a maximal packing needs an interior vertex".into()))?;
    let mut hyperbolic: Vec<Option<C>> = vec![None; n];
    let mut circles: Vec<Option<(C, f64)>> = vec![None; n];
    hyperbolic[root] = Some([0.0, 0.0]);
    circles[root] = Some(([0.0, 0.0], (0.5 * radii[root]).tanh()));
    let first = neighbours[root].iter().copied().min().unwrap_or(0) as usize;
    place(root, first, 0.0, radii, &mut hyperbolic, &mut circles);
    let mut pending: VecDeque<u32> = faces_of[root].iter().copied().collect();
    pending.extend(faces_of[first].iter().copied());
    // Faces whose new vertex is interior and whose placed ones are both on the boundary, left
    // for the end: by then the vertex is nearly always placed from an interior neighbour.
    let mut deferred: Vec<u32> = Vec::new();
    loop {
        while let Some(f) = pending.pop_front() {
            let t = triangles[f as usize];
            let Some(k) = (0..3).find(|&k| circles[t[k] as usize].is_none()) else {
                continue;
            };
            // [a, u, c] counter-clockwise with c the vertex to place.
            let (a, u, c) = (
                t[(k + 1) % 3] as usize,
                t[(k + 2) % 3] as usize,
                t[k] as usize,
            );
            let (Some(ca), Some(cu)) = (circles[a], circles[u]) else {
                continue;
            };
            if boundary[a] && boundary[u] {
                if boundary[c] {
                    circles[c] = Some(horocycle_beside(ca, cu));
                    pending.extend(faces_of[c].iter().copied());
                } else {
                    deferred.push(f);
                }
                continue;
            }
            // c lies counter-clockwise from u around a, clockwise from a around u.
            let (pivot, other, sign) = if boundary[a] {
                (u, a, -1.0)
            } else {
                (a, u, 1.0)
            };
            place_from(pivot, other, c, sign, radii, &mut hyperbolic, &mut circles);
            pending.extend(faces_of[c].iter().copied());
        }
        let Some(f) = deferred.pop() else {
            break;
        };
        // Only boundary neighbours are placed: the first one's hyperbolic centre, close to the
        // unit circle, is the frame.
        let t = triangles[f as usize];
        if let Some(k) = (0..3).find(|&k| circles[t[k] as usize].is_none()) {
            let (a, u, c) = (
                t[(k + 1) % 3] as usize,
                t[(k + 2) % 3] as usize,
                t[k] as usize,
            );
            place_from(a, u, c, 1.0, radii, &mut hyperbolic, &mut circles);
            pending.extend(faces_of[c].iter().copied());
        }
    }
    let mut centers = Vec::with_capacity(n);
    let mut euclidean = Vec::with_capacity(n);
    for (v, circle) in circles.into_iter().enumerate() {
        let (c, r) = circle.ok_or_else(|| {
            RouteError::Surface(format!("vertex {v} of the packing cannot be laid out"))
        })?;
        centers.push(c);
        euclidean.push(r);
    }
    Ok((centers, euclidean))
}

/// Places `v` from the placed `pivot` and `other`, its neighbours in a triangle: in the frame
/// with `pivot`'s hyperbolic centre at the origin, `v` is `sign` (1: counter-clockwise) the
/// corner angle at `pivot` away from `other`.
fn place_from(
    pivot: usize,
    other: usize,
    v: usize,
    sign: f64,
    radii: &[f64],
    hyperbolic: &mut [Option<C>],
    circles: &mut [Option<(C, f64)>],
) {
    let z = hyperbolic[pivot].unwrap_or([0.0, 0.0]);
    let (oc, or) = circles[other].unwrap_or(([0.0, 0.0], 0.0));
    let (local, _) = move_circle([-z[0], -z[1]], oc, or);
    let theta = corner_angle(radii[pivot], radii[other], radii[v]);
    let phi = local[1].atan2(local[0]) + sign * theta;
    place(pivot, v, phi, radii, hyperbolic, circles);
}

/// Places vertex `v` from the placed `pivot`: in the frame with `pivot`'s hyperbolic centre at
/// the origin, `v`'s centre on the ray at angle `phi`.
fn place(
    pivot: usize,
    v: usize,
    phi: f64,
    radii: &[f64],
    hyperbolic: &mut [Option<C>],
    circles: &mut [Option<(C, f64)>],
) {
    let z = hyperbolic[pivot].unwrap_or([0.0, 0.0]);
    let (ra, rv) = (radii[pivot], radii[v]);
    let (inner, outer) = ((0.5 * ra).tanh(), (0.5 * ra + rv).tanh());
    let dir = [phi.cos(), phi.sin()];
    let mid = 0.5 * (inner + outer);
    let (c, r) = move_circle(z, [mid * dir[0], mid * dir[1]], 0.5 * (outer - inner));
    let t = (0.5 * (ra + rv)).tanh();
    hyperbolic[v] = Some(move_point(z, [t * dir[0], t * dir[1]]));
    circles[v] = Some((c, r));
}

/// The circle inside the unit circle and touching it, tangent to the circles `a` and `u`
/// (both touching the unit circle and each other) on the left of the way from `a` to `u`:
/// of Descartes' two curvatures `k = -1 + k_a + k_u +- 2 sqrt(k_a k_u - k_a - k_u)`, the
/// centre `c` at distances `r_a + r` and `r_u + r` from theirs, the one with `(a, u, c)`
/// counter-clockwise and `|c|` closest to `1 - r`.
fn horocycle_beside(a: (C, f64), u: (C, f64)) -> (C, f64) {
    let (ka, ku) = (1.0 / a.1, 1.0 / u.1);
    let root = (ka * ku - ka - ku).max(0.0).sqrt();
    let mut best: Option<(f64, (C, f64))> = None;
    for k in [-1.0 + ka + ku + 2.0 * root, -1.0 + ka + ku - 2.0 * root] {
        if k.is_nan() || k <= 0.0 {
            continue;
        }
        let r = 1.0 / k;
        let (p, q) = (a.0, u.0);
        let (ra, ru) = (a.1 + r, u.1 + r);
        let d = [q[0] - p[0], q[1] - p[1]];
        let dd = norm2(d).sqrt();
        let along = (ra * ra - ru * ru + dd * dd) / (2.0 * dd);
        let across = (ra * ra - along * along).max(0.0).sqrt();
        let e = [d[0] / dd, d[1] / dd];
        // On the left of a -> u: counter-clockwise.
        let c = [
            p[0] + along * e[0] - across * e[1],
            p[1] + along * e[1] + across * e[0],
        ];
        let miss = (norm2(c).sqrt() - (1.0 - r)).abs();
        if best.is_none_or(|(m, _)| miss < m) {
            best = Some((miss, (c, r)));
        }
    }
    best.map_or(([0.0, 0.0], 0.0), |(_, circle)| circle)
}

/// The Koebe-Andreev-Thurston packing of the sphere triangulated by `triangles`
/// (counter-clockwise seen from outside, on `vertex_count` vertices, every one used), through
/// the maximal packing of the disk left by taking out `removed` (see the module documentation),
/// Mobius-normalized so that the cap centres' centroid is the origin.
///
/// Fails with [`RouteError::Surface`] if the triangles are not a sphere or `removed` is out of
/// range, and as [`maximal_packing`].
pub fn sphere_packing(
    triangles: &[[u32; 3]],
    vertex_count: usize,
    removed: usize,
) -> Result<SpherePacking, RouteError> {
    if removed >= vertex_count {
        return Err(RouteError::NodeOutOfRange {
            node: removed,
            nodes: vertex_count,
        });
    }
    let euler = vertex_count as i64 - 3 * triangles.len() as i64 / 2 + triangles.len() as i64;
    if euler != 2 || triangles.len() % 2 != 0 {
        return Err(RouteError::Surface(format!(
            "a sphere packing needs a triangulated sphere: {vertex_count} vertices and {} triangles have Euler characteristic {euler}",
            triangles.len()
        )));
    }
    let local = |v: u32| if v as usize > removed { v - 1 } else { v };
    let disk: Vec<[u32; 3]> = triangles
        .iter()
        .filter(|t| !t.contains(&(removed as u32)))
        .map(|t| t.map(local))
        .collect();
    let packing = maximal_packing(&disk, vertex_count - 1)?;
    let mut caps: Vec<([f64; 3], f64)> = Vec::with_capacity(vertex_count);
    for v in 0..vertex_count {
        caps.push(if v == removed {
            ([0.0, 0.0, -1.0], std::f64::consts::FRAC_PI_2)
        } else {
            let k = local(v as u32) as usize;
            planar_cap(packing.centers[k], packing.radii[k])
        });
    }
    let centering_steps = center_caps(&mut caps)?;
    let centroid_norm = norm3(centroid(&caps));
    let (centers, radii): (Vec<[f64; 3]>, Vec<f64>) = caps.into_iter().unzip();
    let mut tangency_residual: f64 = 0.0;
    for t in triangles {
        for c in 0..3 {
            let (i, j) = (t[c] as usize, t[(c + 1) % 3] as usize);
            let d = angle_between(centers[i], centers[j]);
            tangency_residual =
                tangency_residual.max((d - radii[i] - radii[j]).abs() / (radii[i] + radii[j]));
        }
    }
    Ok(SpherePacking {
        centers,
        radii,
        tangency_residual,
        centroid_norm,
        removed_vertex: removed,
        iterations: packing.iterations,
        centering_steps,
    })
}

/// Inverse stereographic projection from the south pole, `p -> (2 p, 1 - |p|^2) / (1 + |p|^2)`:
/// the unit disk goes to the northern hemisphere, the origin to the north pole, and a triangle
/// counter-clockwise in the plane is counter-clockwise seen from outside.
fn lift(p: C) -> [f64; 3] {
    let s = norm2(p);
    [
        2.0 * p[0] / (1.0 + s),
        2.0 * p[1] / (1.0 + s),
        (1.0 - s) / (1.0 + s),
    ]
}

/// The cap on the sphere that the planar disk of centre `c` and radius `r` (inside the unit
/// disk) lifts to: the images of the disk's two points on the line through 0 and `c` are the
/// ends of a diameter of the cap's circle.
fn planar_cap(c: C, r: f64) -> ([f64; 3], f64) {
    let d = c[0].hypot(c[1]);
    let dir = if d > 0.0 {
        [c[0] / d, c[1] / d]
    } else {
        [1.0, 0.0]
    };
    let p = lift([(d - r) * dir[0], (d - r) * dir[1]]);
    let q = lift([(d + r) * dir[0], (d + r) * dir[1]]);
    cap_through_diameter(p, q)
}

/// The cap smaller than a hemisphere whose circle has the points `p` and `q` as the ends of a
/// diameter.
fn cap_through_diameter(p: [f64; 3], q: [f64; 3]) -> ([f64; 3], f64) {
    let s = [p[0] + q[0], p[1] + q[1], p[2] + q[2]];
    let m = norm3(s);
    let center = [s[0] / m, s[1] / m, s[2] / m];
    let half = norm3([p[0] - q[0], p[1] - q[1], p[2] - q[2]]);
    (center, half.atan2(m))
}

fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The angle between unit vectors, `2 atan2(|a - b|, |a + b|)`.
fn angle_between(a: [f64; 3], b: [f64; 3]) -> f64 {
    2.0 * norm3([a[0] - b[0], a[1] - b[1], a[2] - b[2]]).atan2(norm3([
        a[0] + b[0],
        a[1] + b[1],
        a[2] + b[2],
    ]))
}

fn centroid(caps: &[([f64; 3], f64)]) -> [f64; 3] {
    let m = caps.len().max(1) as f64;
    caps.iter().fold([0.0; 3], |s, (c, _)| {
        [s[0] + c[0] / m, s[1] + c[1] / m, s[2] + c[2] / m]
    })
}

/// The image of the cap `(center, radius)` under the boost `boost(a, .)`, through the Lorentz
/// model: the cap is the spacelike unit vector `N = (n, cos r) / sin r` of `R^{3,1}` (its circle
/// is the set of points `x` with `<N, (x, 1)> = n . x / sin r - cot r = 0`), and the boost is the
/// Lorentz boost `L` taking the hyperboloid point of `a`, `(u, g) = (2 a, 1 + |a|^2) / (1 - |a|^2)`,
/// to `(0, 1)`: `L (x, s) = (x + (u . x) u / (g + 1) - s u, g s - u . x)`. With `L N = (m, d)`
/// (again of unit norm) the image cap has centre `m / |m|` and radius `atan2(1, d)`, with no
/// cancellation for small caps.
fn boost_cap(a: [f64; 3], (center, radius): ([f64; 3], f64)) -> ([f64; 3], f64) {
    let (sr, cr) = radius.sin_cos();
    let x = center.map(|v| v / sr);
    let s = cr / sr;
    let (m, d) = lorentz_boost(a, x, s);
    let l = norm3(m);
    (m.map(|v| v / l), 1.0f64.atan2(d))
}

/// The Lorentz boost of [`boost_cap`] applied to `(x, s)`.
fn lorentz_boost(a: [f64; 3], x: [f64; 3], s: f64) -> ([f64; 3], f64) {
    let q = 1.0 - dot3(a, a);
    let u = a.map(|v| 2.0 * v / q);
    let g = (2.0 - q) / q;
    let ux = dot3(u, x);
    let k = ux / (g + 1.0) - s;
    (
        [x[0] + k * u[0], x[1] + k * u[1], x[2] + k * u[2]],
        g * s - ux,
    )
}

/// Moves `caps` by boosts until the centroid of their centres is below `1e-12` (Newton's
/// method as `koebe_conformal::sphere::mobius::center_by_area` takes it for points, the
/// centres standing in for the caps); returns the steps. Fails with
/// [`RouteError::Surface`] after 100 steps.
fn center_caps(caps: &mut [([f64; 3], f64)]) -> Result<usize, RouteError> {
    let m = caps.len() as f64;
    for step in 0..100 {
        let g = centroid(caps);
        if norm3(g) < 1e-12 {
            return Ok(step);
        }
        let mut j = [[0.0; 3]; 3];
        for (x, _) in caps.iter() {
            for r in 0..3 {
                j[r][r] += 2.0 / m;
                for s in 0..3 {
                    j[r][s] -= 2.0 / m * x[r] * x[s];
                }
            }
        }
        let mut a = solve3(j, g)
            .ok_or_else(|| RouteError::Surface("the sphere packing cannot be centred".into()))?;
        let len = norm3(a);
        if len > 0.5 {
            a = a.map(|v| v * 0.5 / len);
        }
        for cap in caps.iter_mut() {
            *cap = boost_cap(a, *cap);
        }
    }
    Err(RouteError::Surface(format!(
        "the sphere packing's centring did not converge: centroid norm {:e} after 100 steps",
        norm3(centroid(caps))
    )))
}

/// Solves the 3 by 3 system `j x = b` by Cramer's rule; `None` if `j` is singular.
fn solve3(j: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(j);
    if d.abs() < 1e-300 {
        return None;
    }
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut m = j;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *xc = det(m) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_conformal::sphere::mobius::boost;

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    use std::f64::consts::PI;

    /// A flower: centre 0 joined to a cycle of `petals` vertices.
    fn flower(petals: u32) -> Vec<[u32; 3]> {
        (0..petals)
            .map(|k| [0, 1 + k, 1 + (k + 1) % petals])
            .collect()
    }

    #[test]
    fn a_flower_packs_maximally_with_its_symmetric_radii() {
        // The petals touch the unit circle and their two neighbours: centres at 1 - r on a
        // regular polygon, (1 - r) sin(pi / n) = r; the centre circle has radius 1 - 2 r.
        for petals in [3u32, 5, 6, 12] {
            let p = maximal_packing(&flower(petals), 1 + petals as usize).unwrap();
            let s = (PI / petals as f64).sin();
            let r = s / (1.0 + s);
            for k in 1..=petals as usize {
                assert!((p.radii[k] - r).abs() < 1e-12, "{petals}: {}", p.radii[k]);
            }
            assert!((p.radii[0] - (1.0 - 2.0 * r)).abs() < 1e-12, "{petals}");
            assert!(p.centers[0][0].hypot(p.centers[0][1]) < 1e-12);
            assert!(p.tangency_residual < 1e-12, "{:e}", p.tangency_residual);
            assert!(p.boundary_residual < 1e-12, "{:e}", p.boundary_residual);
            assert_eq!(p.flipped_faces, 0);
        }
    }

    #[test]
    fn a_triangulated_grid_packs_maximally_and_symmetrically() {
        // A 16 x 16 grid of squares cut along one diagonal: symmetric through the
        // anti-diagonal (i, j) -> (m - j, m - i), so the radii are too (the root is on it).
        let m = 16u32;
        let id = |i: u32, j: u32| j * (m + 1) + i;
        let mut triangles = Vec::new();
        for j in 0..m {
            for i in 0..m {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let p = maximal_packing(&triangles, ((m + 1) * (m + 1)) as usize).unwrap();
        assert!(
            p.tangency_residual < 1e-10,
            "{:e} (curvature {:e})",
            p.tangency_residual,
            p.curvature_residual
        );
        assert!(p.boundary_residual < 1e-10, "{:e}", p.boundary_residual);
        assert_eq!(p.flipped_faces, 0);
        for j in 0..=m {
            for i in 0..=m {
                let (a, b) = (
                    p.radii[id(i, j) as usize],
                    p.radii[id(m - j, m - i) as usize],
                );
                assert!((a - b).abs() < 1e-10 * a, "({i}, {j}): {a} {b}");
            }
        }
    }

    /// The outward counter-clockwise faces of a convex polyhedron with vertices `points` whose
    /// edges are the pairs at squared distance `edge`.
    fn faces(points: &[[f64; 3]], edge: f64) -> Vec<[u32; 3]> {
        let adjacent = |a: usize, b: usize| {
            let d: f64 = (0..3).map(|c| (points[a][c] - points[b][c]).powi(2)).sum();
            (d - edge).abs() < 1e-9
        };
        let n = points.len();
        let mut out = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                for c in b + 1..n {
                    if adjacent(a, b) && adjacent(b, c) && adjacent(a, c) {
                        let det = dot3(points[a], cross(points[b], points[c]));
                        out.push(if det > 0.0 {
                            [a as u32, b as u32, c as u32]
                        } else {
                            [a as u32, c as u32, b as u32]
                        });
                    }
                }
            }
        }
        out
    }

    #[test]
    fn the_octahedron_and_the_icosahedron_pack_with_equal_caps() {
        let mut octahedron = Vec::new();
        for c in 0..3 {
            for s in [1.0, -1.0] {
                let mut p = [0.0; 3];
                p[c] = s;
                octahedron.push(p);
            }
        }
        let g = (1.0 + 5f64.sqrt()) / 2.0;
        let mut icosahedron = Vec::new();
        for a in [1.0, -1.0] {
            for b in [g, -g] {
                icosahedron.extend([[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]);
            }
        }
        // Adjacent vertices are 90 degrees apart on the octahedron and atan(2) on the
        // icosahedron, so the caps have half those radii.
        for (points, edge, radius) in [
            (octahedron, 2.0, PI / 4.0),
            (icosahedron, 4.0, 2f64.atan() / 2.0),
        ] {
            let triangles = faces(&points, edge);
            assert_eq!(triangles.len(), 2 * points.len() - 4);
            for removed in [0, 3] {
                let p = sphere_packing(&triangles, points.len(), removed).unwrap();
                assert!(p.tangency_residual < 1e-10, "{:e}", p.tangency_residual);
                assert!(p.centroid_norm < 1e-12);
                for r in &p.radii {
                    assert!((r - radius).abs() < 1e-10, "{r} {radius}");
                }
                for t in &triangles {
                    let [a, b, c] = t.map(|v| p.centers[v as usize]);
                    assert!(dot3(a, cross(b, c)) > 0.0);
                }
            }
        }
    }

    #[test]
    fn a_moved_circle_goes_through_its_moved_points() {
        let z = [0.3, -0.55];
        let (c, r) = ([-0.2, 0.1], 0.35);
        let (mc, mr) = move_circle(z, c, r);
        for k in 0..7 {
            let t = k as f64;
            let w = move_point(z, [c[0] + r * t.cos(), c[1] + r * t.sin()]);
            assert!(((w[0] - mc[0]).hypot(w[1] - mc[1]) - mr).abs() < 1e-14);
        }
    }

    #[test]
    fn the_lorentz_boost_moves_points_as_the_sphere_boost_does() {
        let a = [0.2, -0.35, 0.1];
        for x in [[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [-0.48, 0.6, -0.64]] {
            let (y, s) = lorentz_boost(a, x, 1.0);
            let b = boost(a, x);
            for c in 0..3 {
                assert!((y[c] / s - b[c]).abs() < 1e-14, "{x:?}");
            }
        }
        // A cap's circle goes through the boosted points of its circle.
        let (center, radius) = ([0.0, 0.6, 0.8], 0.3);
        let (moved, r) = boost_cap(a, (center, radius));
        let e1 = [1.0, 0.0, 0.0];
        let e2 = cross(center, e1);
        for k in 0..5 {
            let t = k as f64;
            let p: [f64; 3] = std::array::from_fn(|c| {
                radius.cos() * center[c] + radius.sin() * (t.cos() * e1[c] + t.sin() * e2[c])
            });
            assert!((angle_between(boost(a, p), moved) - r).abs() < 1e-14);
        }
    }

    #[test]
    fn what_is_not_a_disk_or_a_sphere_is_refused() {
        let e = sphere_packing(&flower(5), 6, 0).unwrap_err().to_string();
        assert!(e.contains("Euler characteristic"), "{e}");
        assert!(matches!(
            sphere_packing(&flower(5), 6, 9),
            Err(RouteError::NodeOutOfRange { .. })
        ));
    }
}
