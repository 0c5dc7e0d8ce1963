//! Discrete conformal equivalence with spherical background geometry: the vertex scale factors
//! that turn a closed genus-0 triangle mesh into a triangulation of the unit sphere by spherical
//! triangles with angle sum `2 pi` at every vertex (discrete uniformization of the sphere).
//!
//! Metric (Bobenko, Pinkall, Springborn 2015, "Discrete conformal maps and ideal hyperbolic
//! polyhedra", Geom. Topol. 19, section 7): the edge lengths `l_ij` of the input are read as
//! chord lengths, and the scaled metric has the great-circle lengths
//! `L~_ij = 2 asin(e^{(u_i + u_j)/2} l_ij / 2)`, i.e. the chords `c~_ij = e^{(u_i + u_j)/2} l_ij`
//! scale like Euclidean lengths. Curvature `K_i = 2 pi - sum of the spherical angles at i`;
//! the target is `K = 0` everywhere, and then the total area (the sum of the spherical
//! excesses) is `4 pi` by Gauss-Bonnet.
//!
//! The spherical energy of BPS is not convex (uniform growth of `u` grows every angle, so its
//! Hessian is a cotan-like Laplacian minus a positive diagonal, with one negative direction and
//! a three-dimensional kernel from the Mobius boosts at a solution). So the solve goes through
//! the Euclidean problem, which is convex (Bobenko, Sechelmann, Springborn 2016, "Discrete
//! conformal maps: boundary value problems, circle domains, Fuchsian and Schottky
//! uniformization", section 6; Springborn 2020, "Ideal hyperbolic polyhedra and discrete
//! uniformization", Discrete Comput. Geom. 64):
//!
//! 1. One vertex `v` is sent to the north pole `N`. Stereographic projection from `N` is an
//!    inversion of space, which scales chords by vertex factors:
//!    `|s(x) - s(y)| = 2 |x - y| / (|x - N| |y - N|)`. So the planar images of the other
//!    vertices have lengths `e^{(w_i + w_j)/2} l_ij`, a Euclidean discrete conformal metric on
//!    the mesh minus the star of `v`, flat inside, and the chords to `N`,
//!    `|x_i - N| = e^{(u_i + u_v)/2} l_iv`, fix the scale factors of the link of `v` to
//!    `w_i = const - 2 log l_iv`. That is CETM with fixed boundary scale factors
//!    ([`super::cetm`], Newton on a convex energy, intrinsic Delaunay Ptolemy flips).
//! 2. The Delaunay condition of an edge to `v` in the limit `u_v -> infinity` is the convexity
//!    of the planar boundary at its other end (the two needle triangles' angles at the far
//!    vertices sum to the interior angle there). A reflex boundary vertex has its edge to `v`
//!    flipped (Ptolemy, which commutes with the scaling, so `u_v` drops out) and becomes an
//!    interior vertex of the disk; the Euclidean problem is solved again from the previous
//!    solution. The link only shrinks, so this ends.
//! 3. The planar layout is lifted by inverse stereographic projection, with the spherical scale
//!    factors in closed form from `w` and `|x_i - N|`, and Mobius-normalized so that the area
//!    centroid of the input lies at the origin ([`crate::sphere::center_by_area`], Baden, Crane,
//!    Kazhdan 2018); the normalization adds the log of its conformal factor to every `u_i`.
//! 4. Spherical Newton polish on the whole closed triangulation, with the angle derivatives of
//!    spherical triangles (spherical law of cosines: `d theta_a / d L_a = sin L_a / (2 Q)`,
//!    `d theta_a / d L_b = -(d theta_a / d L_a) cos theta_c`, `2 Q = sin L_b sin L_c sin
//!    theta_a`) and `d L~_ij / d u_i = tan(L~_ij / 2)`. The Mobius gauge is fixed by pinning the
//!    scale factors of three vertices near three orthogonal directions, which removes the
//!    three-dimensional kernel; the remaining system is indefinite and is solved by sparse LU.
//!    A backtracking line search on the residual norm (the Newton direction descends on it
//!    whatever the signature of the Jacobian) rejects steps that leave the space of spherical
//!    triangles. The Euclidean Delaunay test on the scaled chords is the convexity of the
//!    inscribed polyhedron (Penner's condition on lambda lengths), so Ptolemy flips of the
//!    chords keep the triangulation spherical Delaunay. After the first stages the residual is
//!    at round-off level, and the polish usually takes no step or one.
//!
//! After flips the final metric lives on the flipped triangulation
//! ([`SphericalCetm::triangulation`]): there, and only there, the chords between the output
//! positions are `e^{(u_i + u_j)/2}` times the lengths of that triangulation's conformal class.

use super::cetm::{cetm, CetmOptions, CetmTarget};
use super::FlowError;
use crate::newton::{max_abs, newton, Direction, Factorizations, NewtonProblem, NewtonStop};
use crate::sphere::{center_by_area, check_sphere_topology, flipped_faces, vertex_areas};
use koebe_discrete::assemble_face_blocks;
use koebe_discrete::intrinsic::triangle::corner_angles;
use koebe_discrete::intrinsic::{
    cut_triangulation, layout_spherical, FlipKind, Geometry, IntrinsicTriangulation,
};
use koebe_linalg::{try_submatrix, Lu};
use koebe_mesh::geometry::{norm, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use std::f64::consts::PI;

/// A closed genus-0 mesh mapped onto the unit sphere by a spherical discrete conformal metric,
/// as plain data with how the solve ended.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalCetm {
    /// Image of every input vertex, #V unit vectors, Mobius-normalized so that the centroid of
    /// the input's vertex areas carried to the sphere is at the origin.
    pub positions: Vec<[f64; 3]>,
    /// Scale factor of every vertex, #V: on [`SphericalCetm::triangulation`] the chords are
    /// `|x_i - x_j| = e^{(u_i + u_j)/2} l_ij` with `l_ij` the lengths of its conformal class
    /// (the input's 3D lengths on edges that were never flipped).
    pub u: Vec<f64>,
    /// The final triangulation (intrinsic Delaunay for the spherical metric when flips are on),
    /// carrying the final great-circle lengths (radians) as its edge lengths.
    pub triangulation: IntrinsicTriangulation,
    /// The vertex sent to the north pole by the Euclidean stage (before normalization).
    pub infinity_vertex: usize,
    /// Newton steps of all Euclidean CETM solves.
    pub euclidean_iterations: usize,
    /// Newton steps of the spherical polish.
    pub spherical_iterations: usize,
    /// `euclidean_iterations + spherical_iterations`.
    pub iterations: usize,
    /// Euclidean solves (one, plus one after each round of flips at the north pole).
    pub euclidean_solves: usize,
    /// Whether the spherical curvature residual reached [`CetmOptions::tolerance`].
    pub converged: bool,
    /// `max_i |K_i|`, `K_i = 2 pi - sum of the spherical angles at i`, radians, for `u` on
    /// `triangulation`.
    pub curvature_residual: f64,
    /// The spherical residual before the polish and after every polish step.
    pub residual_history: Vec<f64>,
    /// Total area of the spherical metric (sum of the spherical excesses), `4 pi` at a solution.
    pub area: f64,
    /// Ptolemy flips in total (Euclidean solves, edges at the north pole, spherical polish).
    pub flips: usize,
    /// Of those, flips of edges at the north pole (reflex vertices of the planar boundary).
    pub infinity_flips: usize,
    /// Input faces whose chordal triangle faces inward (`det[x_i, x_j, x_k] <= 0`).
    pub flipped_faces: usize,
    /// Faces of `triangulation` whose chordal triangle faces inward.
    pub flipped_intrinsic_faces: usize,
    /// Norm of the area centroid after normalization.
    pub centroid_norm: f64,
    /// Largest `| |x_i - x_j| - e^{(u_i+u_j)/2} l_ij | / (e^{(u_i+u_j)/2} l_ij)` over the edges
    /// of `triangulation`: how well the positions realize the metric.
    pub chord_error: f64,
    /// Whether `triangulation` is Delaunay for the scaled chords (defect `<= 1e-10` on every
    /// edge), i.e. its chordal triangles bound a convex polyhedron.
    pub delaunay: bool,
}

/// Maps a closed genus-0 triangle mesh to the unit sphere by discrete conformal equivalence in
/// spherical background geometry (module documentation: Euclidean CETM with one vertex at
/// infinity, inverse stereographic projection, Mobius normalization, spherical Newton polish).
///
/// `mesh`: #V positions and #F counter-clockwise triangles forming a closed, connected,
/// consistently oriented genus-0 manifold without degenerate faces. `options`: the stopping
/// rule ([`CetmOptions::tolerance`] on `max |K|`, radians, and
/// [`CetmOptions::max_iterations`] for each Newton solve), the line search, and whether Ptolemy
/// flips are done ([`CetmOptions::flips`]; without them the input triangulation is kept, which
/// can fail on meshes whose planar picture is not a valid triangulation).
///
/// Fails with [`FlowError::Conformal`] for the wrong topology ("sphere map needs a closed
/// genus-0 surface; this mesh has genus 1, 0 boundary loops"), non-finite coordinates or a
/// degenerate face (naming it), or a failed centering; with [`FlowError::Intrinsic`] when a
/// metric along the way is not a triangulation (naming the face) or a flip fails; with
/// [`FlowError::Linalg`] when a Newton system cannot be factored; and with
/// [`FlowError::InvalidArgument`] for bad options. Not reaching the tolerance is not an error:
/// [`SphericalCetm::converged`] says so.
pub fn spherical_cetm(mesh: &TriMesh, options: &CetmOptions) -> Result<SphericalCetm, FlowError> {
    spherical_cetm_with_pole(mesh, options, None)
}

/// [`spherical_cetm`] with the vertex `pole` sent to the north pole by the Euclidean stage
/// (`None`: the vertex whose star has the largest smallest corner angle). The result does not
/// depend on the choice beyond round-off when the spherical Delaunay triangulation is unique
/// (the discrete uniformization is unique up to Mobius transformations, Springborn 2020, and
/// the normalization fixes those up to a rotation); other poles only change how much the flips
/// at the pole have to do.
///
/// Fails like [`spherical_cetm`], and with [`FlowError::InvalidTarget`] if `pole` is not a vertex
/// of `mesh`.
pub fn spherical_cetm_with_pole(
    mesh: &TriMesh,
    options: &CetmOptions,
    pole: Option<usize>,
) -> Result<SphericalCetm, FlowError> {
    if let Some(v) = pole.filter(|&v| v >= mesh.vertex_count()) {
        return Err(FlowError::InvalidTarget {
            vertex: v,
            reason: format!("the mesh has {} vertices", mesh.vertex_count()),
        });
    }
    let valid = options.tolerance > 0.0 && options.armijo > 0.0 && options.armijo < 0.5;
    if !valid {
        return Err(FlowError::InvalidArgument(format!(
            "tolerance {} must be positive and the Armijo constant {} in (0, 1/2)",
            options.tolerance, options.armijo
        )));
    }
    check_sphere_topology(mesh)?;
    let input = IntrinsicTriangulation::from_mesh(mesh)?;
    let infinity = match pole {
        Some(v) => v,
        None => infinity_vertex(&input)?,
    };
    let planar = euclidean_stage(&input, infinity, options)?;
    let weights = vertex_areas(mesh);
    let (mut positions, mut u0) = lift(&planar, infinity);
    let before = positions.clone();
    center_by_area(&mut positions, &weights)?;
    for (ui, s) in u0.iter_mut().zip(mobius_log_factors(&before, &positions)) {
        *ui += s;
    }
    let mut closed = planar.closed;
    let polish = spherical_newton(&mut closed, u0, &positions, options)?;
    let mut u = polish.u;
    if polish.iterations > 0 {
        // The polish moved the metric: lay it out again and normalize again.
        let tri = with_spherical_lengths(&closed, &u)?;
        let layout = layout_spherical(&tri, None)?;
        let cut = cut_triangulation(&tri, &vec![false; tri.edge_count()])?;
        let (laid, _gap) = layout.vertex_positions(&cut)?;
        let before = laid.clone();
        let mut after = laid;
        center_by_area(&mut after, &weights)?;
        let factors = mobius_log_factors(&before, &after);
        for (ui, s) in u.iter_mut().zip(&factors) {
            *ui += s;
        }
        positions = after;
    }
    let state = evaluate(&closed, &u).ok_or_else(|| {
        FlowError::InvalidArgument(
            "the final spherical metric is not a triangulation of the sphere".into(),
        )
    })?;
    let triangulation = with_spherical_lengths(&closed, &u)?;
    let chords = closed.scaled_lengths(&u, Geometry::Euclidean)?;
    let chord_error = (0..closed.edge_count())
        .map(|e| {
            let [a, b] = closed.edge_vertices(e);
            (norm(sub(positions[a], positions[b])) - chords[e]).abs() / chords[e]
        })
        .fold(0.0, f64::max);
    let mut chordal = closed.clone();
    chordal.set_edge_lengths(&chords)?;
    let delaunay = chordal.is_delaunay(Geometry::Euclidean, 1e-10)?;
    let residual = max_abs(&state.curvature);
    let mut residual_history = polish.history;
    residual_history.push(residual);
    Ok(SphericalCetm {
        flipped_faces: flipped_faces(mesh.triangles(), &positions),
        flipped_intrinsic_faces: flipped_faces(closed.triangles(), &positions),
        centroid_norm: norm(crate::sphere::weighted_centroid(&positions, &weights)),
        positions,
        u,
        triangulation,
        infinity_vertex: infinity,
        euclidean_iterations: planar.iterations,
        spherical_iterations: polish.iterations,
        iterations: planar.iterations + polish.iterations,
        euclidean_solves: planar.solves,
        converged: residual < options.tolerance,
        curvature_residual: residual,
        residual_history,
        area: state.area,
        flips: planar.flips + planar.infinity_flips + polish.flips,
        infinity_flips: planar.infinity_flips,
        chord_error,
        delaunay,
    })
}

/// The vertex whose star is the most regular (largest smallest corner angle; the lowest index
/// among equals): its link becomes the boundary of the planar problem.
fn infinity_vertex(tri: &IntrinsicTriangulation) -> Result<usize, FlowError> {
    let angles = tri.corner_angles(Geometry::Euclidean)?;
    let mut smallest = vec![f64::INFINITY; tri.vertex_count()];
    for (t, a) in tri.triangles().iter().zip(&angles) {
        let m = a[0].min(a[1]).min(a[2]);
        for &v in t {
            let v = v as usize;
            smallest[v] = smallest[v].min(m);
        }
    }
    let mut best = 0;
    for (v, &m) in smallest.iter().enumerate() {
        if m > smallest[best] {
            best = v;
        }
    }
    Ok(best)
}

/// The outcome of the Euclidean stage.
struct Planar {
    /// The closed triangulation (conformal-class lengths), flipped as the stage left it.
    closed: IntrinsicTriangulation,
    /// Planar position of every vertex, #V (the infinity vertex's entry unused).
    uv: Vec<[f64; 2]>,
    /// Planar scale factors, #V: `|uv_i - uv_j| = e^{(w_i + w_j)/2} l_ij` (the infinity
    /// vertex's entry unused).
    w: Vec<f64>,
    /// The mean length of the input's edges at the infinity vertex: `w_i = -2 log(l_i / mean)`
    /// on its link.
    mean: f64,
    iterations: usize,
    solves: usize,
    flips: usize,
    infinity_flips: usize,
}

/// Step 1 and 2 of the module documentation.
fn euclidean_stage(
    input: &IntrinsicTriangulation,
    infinity: usize,
    options: &CetmOptions,
) -> Result<Planar, FlowError> {
    let n = input.vertex_count();
    let mut closed = input.clone();
    // Fixed scale factors of the link, relative to the mean length of the edges at infinity.
    let mut w = vec![0.0; n];
    let spokes: Vec<(usize, f64)> = (0..closed.edge_count())
        .filter_map(|e| {
            let [a, b] = closed.edge_vertices(e);
            let l = closed.edge_lengths()[e];
            match (a == infinity, b == infinity) {
                (true, false) => Some((b, l)),
                (false, true) => Some((a, l)),
                _ => None,
            }
        })
        .collect();
    let mean = spokes.iter().map(|s| s.1).sum::<f64>() / spokes.len().max(1) as f64;
    for &(v, l) in &spokes {
        w[v] = -2.0 * (l / mean).ln();
    }
    let (mut iterations, mut solves, mut flips, mut infinity_flips) = (0, 0, 0, 0);
    // Disk vertex index of every vertex but the infinity one.
    let to_disk = |v: usize| if v < infinity { v } else { v - 1 };
    let from_disk = |v: usize| if v < infinity { v } else { v + 1 };
    loop {
        // The disk: every face off the infinity vertex, lengths scaled by the current w.
        let base = closed.face_lengths();
        let mut faces = Vec::new();
        let mut lengths = Vec::new();
        let mut fan = Vec::new();
        for (f, t) in closed.triangles().iter().enumerate() {
            if t.iter().any(|&v| v as usize == infinity) {
                fan.push(f);
                continue;
            }
            let t = t.map(|v| v as usize);
            faces.push(t.map(|v| to_disk(v) as u32));
            lengths.push(std::array::from_fn(|c| {
                base[f][c] * (0.5 * (w[t[(c + 1) % 3]] + w[t[(c + 2) % 3]])).exp()
            }));
        }
        let disk = IntrinsicTriangulation::from_face_lengths(n - 1, &faces, &lengths)?;
        let zero = vec![0.0; n - 1];
        let target = CetmTarget::with_boundary_scale(&disk, &zero, &zero)?;
        let result = cetm(&disk, &target, options)?;
        iterations += result.iterations;
        solves += 1;
        flips += result.flips;
        for (d, du) in result.u.iter().enumerate() {
            w[from_disk(d)] += du;
        }
        // The closed triangulation again: the flipped disk with class lengths, then the fan.
        let disk_tri = &result.triangulation;
        let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(closed.face_count());
        let mut face_lengths: Vec<[f64; 3]> = Vec::with_capacity(closed.face_count());
        for (t, l) in disk_tri.triangles().iter().zip(&result.lengths) {
            let t = t.map(|v| from_disk(v as usize));
            triangles.push(t.map(|v| v as u32));
            face_lengths.push(std::array::from_fn(|c| {
                l[c] / (0.5 * (w[t[(c + 1) % 3]] + w[t[(c + 2) % 3]])).exp()
            }));
        }
        for &f in &fan {
            triangles.push(closed.triangles()[f]);
            face_lengths.push(base[f]);
        }
        closed = IntrinsicTriangulation::from_face_lengths(n, &triangles, &face_lengths)?;
        let sums = disk_tri.vertex_angle_sums(Geometry::Euclidean)?;
        let reflex: Vec<usize> = (0..n - 1)
            .filter(|&d| disk_tri.boundary_vertex_flags()[d] && sums[d] > PI + 1e-10)
            .map(from_disk)
            .collect();
        let mut flipped = 0;
        if options.flips {
            for v in reflex {
                if flip_spoke(&mut closed, v, infinity)? {
                    flipped += 1;
                }
            }
        }
        infinity_flips += flipped;
        if flipped == 0 {
            let layout = result.flat_layout()?;
            let mut uv = vec![[0.0; 2]; n];
            for (c, &v) in layout.cut.original_vertex.iter().enumerate() {
                if let Some(p) = layout.uv.get(c) {
                    uv[from_disk(v as usize)] = *p;
                }
            }
            return Ok(Planar {
                closed,
                uv,
                w,
                mean,
                iterations,
                solves,
                flips,
                infinity_flips,
            });
        }
    }
}

/// Flips the edge between `v` and `infinity` by Ptolemy's relation, when there is exactly one,
/// the pole keeps at least three neighbours, and the flip joins two distinct vertices other
/// than `v`; returns whether it flipped.
fn flip_spoke(
    closed: &mut IntrinsicTriangulation,
    v: usize,
    infinity: usize,
) -> Result<bool, FlowError> {
    let mut degree = 0;
    let mut spokes = Vec::new();
    for e in 0..closed.edge_count() {
        let [a, b] = closed.edge_vertices(e);
        if a == infinity || b == infinity {
            degree += 1;
            if a == v || b == v {
                spokes.push(e);
            }
        }
    }
    let [e] = spokes.as_slice() else {
        return Ok(false);
    };
    if degree <= 3 {
        return Ok(false);
    }
    let (h, Some(g)) = closed.edge_halfedges(*e) else {
        return Ok(false);
    };
    // The vertices opposite the edge in its two faces.
    let opposite = |h: usize| {
        let f = h / 3;
        let t = closed.triangles()[f];
        let (a, b) = (closed.tail(h), closed.head(h));
        t.iter().map(|&x| x as usize).find(|&x| x != a && x != b)
    };
    match (opposite(h), opposite(g)) {
        (Some(k), Some(l)) if k != l && k != v && l != v && k != infinity && l != infinity => {
            closed.flip(*e, FlipKind::Ptolemy)?;
            Ok(true)
        }
        _ => Ok(false),
    }
}

/// Inverse stereographic projection of the planar positions (centered on their mean and scaled
/// by the median distance to it, `q = (uv - c) / r`), with the infinity vertex at the north
/// pole, and the spherical scale factors of the lifted metric (module documentation, step 1):
/// `e^{u_i} = e^{w_i} |x_i - N|^2 / (2 r)` with `|x_i - N|^2 = 4 / (1 + |q_i|^2)` (the
/// scaling by `1 / r` adds `-log r` to every planar scale factor), and `e^{u_N} = 2 r / mean^2`
/// for the pole. Closed forms, so the points crowded near the pole
/// get scale factors as accurate as the others.
fn lift(planar: &Planar, infinity: usize) -> (Vec<[f64; 3]>, Vec<f64>) {
    let uv = &planar.uv;
    let n = uv.len();
    let others = (n - 1).max(1) as f64;
    let mut c = [0.0; 2];
    for (v, p) in uv.iter().enumerate() {
        if v != infinity {
            c[0] += p[0] / others;
            c[1] += p[1] / others;
        }
    }
    let mut radii: Vec<f64> = uv
        .iter()
        .enumerate()
        .filter(|&(v, _)| v != infinity)
        .map(|(_, p)| (p[0] - c[0]).hypot(p[1] - c[1]))
        .collect();
    radii.sort_by(f64::total_cmp);
    let median = radii.get(radii.len() / 2).copied().unwrap_or(1.0);
    let r = if median > 0.0 { median } else { 1.0 };
    let mut u = vec![0.0; n];
    let positions = uv
        .iter()
        .enumerate()
        .map(|(v, p)| {
            if v == infinity {
                u[v] = (2.0 * r / (planar.mean * planar.mean)).ln();
                return [0.0, 0.0, 1.0];
            }
            let (x, y) = ((p[0] - c[0]) / r, (p[1] - c[1]) / r);
            let r2 = x * x + y * y;
            let d = 1.0 + r2;
            u[v] = planar.w[v] + (2.0 / (d * r)).ln();
            // Seen from outside, the plane's orientation at the south pole is that of
            // (x, -y): the mirror keeps the faces counter-clockwise.
            [2.0 * x / d, -2.0 * y / d, (r2 - 1.0) / d]
        })
        .collect();
    (positions, u)
}

/// `log` of the conformal factor of the Mobius transformation taking `before` to `after` (#V
/// unit vectors each) at every vertex, `s_i = (c'_ij c'_ik / c'_jk) / (c_ij c_ik / c_jk)` for
/// any two other vertices `j`, `k` (chords `c` before, `c'` after; `|M x - M y|^2 = s(x) s(y)
/// |x - y|^2`). `j` and `k` are the two of four reference vertices (those of `after` closest to
/// the corners of a regular tetrahedron) farthest from `x_i`, so that no chord is short.
fn mobius_log_factors(before: &[[f64; 3]], after: &[[f64; 3]]) -> Vec<f64> {
    let corners = [
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ];
    let mut references: Vec<usize> = Vec::with_capacity(4);
    for t in corners {
        let mut best: Option<(usize, f64)> = None;
        for (v, x) in after.iter().enumerate() {
            let score = x[0] * t[0] + x[1] * t[1] + x[2] * t[2];
            if !references.contains(&v) && best.is_none_or(|b| score > b.1) {
                best = Some((v, score));
            }
        }
        references.extend(best.map(|b| b.0));
    }
    let chord = |x: &[[f64; 3]], a: usize, b: usize| norm(sub(x[a], x[b]));
    (0..after.len())
        .into_par_iter()
        .map(|i| {
            let mut far: Vec<(usize, f64)> = references
                .iter()
                .filter(|&&r| r != i)
                .map(|&r| (r, chord(after, i, r).min(chord(before, i, r))))
                .collect();
            far.sort_by(|a, b| b.1.total_cmp(&a.1));
            let [(j, _), (k, _), ..] = far.as_slice() else {
                return 0.0;
            };
            let ratio = |x: &[[f64; 3]]| chord(x, i, *j) * chord(x, i, *k) / chord(x, *j, *k);
            (ratio(after) / ratio(before)).ln()
        })
        .collect()
}

/// A copy of `tri` whose lengths are the great-circle lengths `2 asin(c~ / 2)` of the scaled
/// chords `c~ = e^{(u_i + u_j)/2} l` of the metric `u` (the stored lengths are chords here, not
/// great-circle lengths as in [`IntrinsicTriangulation::scaled_length`]).
fn with_spherical_lengths(
    tri: &IntrinsicTriangulation,
    u: &[f64],
) -> Result<IntrinsicTriangulation, FlowError> {
    let lengths: Vec<f64> = tri
        .scaled_lengths(u, Geometry::Euclidean)?
        .iter()
        .map(|c| 2.0 * (0.5 * c).asin())
        .collect();
    let mut out = tri.clone();
    out.set_edge_lengths(&lengths)?;
    Ok(out)
}

/// Curvature and geometry of the spherical metric `u` on a triangulation.
struct SphereState {
    /// `K_i = 2 pi - angle sum`, #V.
    curvature: Vec<f64>,
    /// Great-circle lengths per face, #F by 3.
    lengths: Vec<[f64; 3]>,
    /// Spherical corner angles per face, #F by 3.
    angles: Vec<[f64; 3]>,
    /// Sum of the spherical excesses.
    area: f64,
}

/// The spherical metric of `u` on `tri` (class lengths read as chords); `None` when a scaled
/// chord reaches the diameter 2 or a face is not a spherical triangle.
fn evaluate(tri: &IntrinsicTriangulation, u: &[f64]) -> Option<SphereState> {
    let base = tri.face_lengths();
    let faces: Vec<Option<([f64; 3], [f64; 3])>> = base
        .par_iter()
        .zip(tri.triangles().par_iter())
        .map(|(lb, t)| {
            let us = t.map(|v| u[v as usize]);
            let mut l = [0.0; 3];
            for c in 0..3 {
                let half = 0.5 * lb[c] * (0.5 * (us[(c + 1) % 3] + us[(c + 2) % 3])).exp();
                // NaN must fail too.
                if half.is_nan() || half >= 1.0 {
                    return None;
                }
                l[c] = 2.0 * half.asin();
            }
            let a = corner_angles(l, Geometry::Spherical).ok()?;
            Some((l, a))
        })
        .collect();
    let mut lengths = Vec::with_capacity(faces.len());
    let mut angles = Vec::with_capacity(faces.len());
    let mut area = 0.0;
    for f in faces {
        let (l, a) = f?;
        area += a[0] + a[1] + a[2] - PI;
        lengths.push(l);
        angles.push(a);
    }
    let sums = tri.sum_at_vertices(&angles);
    Some(SphereState {
        curvature: sums.iter().map(|s| 2.0 * PI - s).collect(),
        lengths,
        angles,
        area,
    })
}

/// How the spherical polish ended.
struct Polish {
    u: Vec<f64>,
    iterations: usize,
    flips: usize,
    history: Vec<f64>,
}

/// Step 4 of the module documentation: Newton's method on `K(u) = 0` with three scale factors
/// pinned (the vertices of `positions` closest to the three coordinate axes), flips to
/// Delaunay for the scaled chords before every evaluation when flips are on.
fn spherical_newton(
    tri: &mut IntrinsicTriangulation,
    u0: Vec<f64>,
    positions: &[[f64; 3]],
    options: &CetmOptions,
) -> Result<Polish, FlowError> {
    let n = tri.vertex_count();
    if let Some(v) = u0.iter().position(|x| !x.is_finite()) {
        return Err(FlowError::InvalidTarget {
            vertex: v,
            reason: "the lifted positions give it no finite scale factor".into(),
        });
    }
    let mut pinned: Vec<usize> = Vec::with_capacity(3);
    for axis in 0..3 {
        let mut best: Option<usize> = None;
        for (v, x) in positions.iter().enumerate() {
            if pinned.contains(&v) {
                continue;
            }
            if best.is_none_or(|b| x[axis] > positions[b][axis]) {
                best = Some(v);
            }
        }
        pinned.extend(best);
    }
    let free: Vec<usize> = (0..n).filter(|v| !pinned.contains(v)).collect();
    let mut flips = 0;
    let u = u0;
    if options.flips {
        flips += tri.flip_to_delaunay_conformal(FlipKind::Ptolemy, &u)?;
    }
    let invalid = || {
        FlowError::InvalidArgument(
            "the lifted metric is not a triangulation of the sphere (a chord reaches the diameter \
             or a face is not a spherical triangle)"
                .into(),
        )
    };
    let state = evaluate(tri, &u).ok_or_else(invalid)?;
    let newton_options = options.newton(&free, "spherical newton");
    let mut polish = SphericalNewton {
        tri,
        free: &free,
        flips: options.flips,
        flip_count: 0,
        armijo: options.armijo,
    };
    let run = newton(&mut polish, u, state, &free, &newton_options)?;
    flips += polish.flip_count;
    if run.report.stop == Some(NewtonStop::NoDecrease) && options.flips {
        // Round-off floor, or a step the line search cannot make: stop with what we have, on
        // the triangulation of that point (a rejected trial may have flipped it).
        flips += tri.flip_to_delaunay_conformal(FlipKind::Ptolemy, &run.x)?;
    }
    Ok(Polish {
        u: run.x,
        iterations: run.report.directions(),
        flips,
        history: run.report.residual_history,
    })
}

/// [`spherical_newton`]'s iteration: the non-convex problem `K(u) = 0` solved with LU, the
/// line search on the norm of the free curvatures, flips before every evaluation.
struct SphericalNewton<'a> {
    tri: &'a mut IntrinsicTriangulation,
    free: &'a [usize],
    flips: bool,
    flip_count: usize,
    armijo: f64,
}

impl NewtonProblem for SphericalNewton<'_> {
    type State = SphereState;
    type Error = FlowError;

    fn evaluate(&mut self, u: &[f64]) -> Result<Option<SphereState>, FlowError> {
        if self.flips {
            self.flip_count += self.tri.flip_to_delaunay_conformal(FlipKind::Ptolemy, u)?;
        }
        Ok(evaluate(self.tri, u))
    }

    fn residual(&self, state: &SphereState) -> f64 {
        max_abs(&state.curvature)
    }

    fn direction(
        &mut self,
        _u: &[f64],
        state: &SphereState,
        factorizations: &mut Factorizations,
    ) -> Result<Direction, FlowError> {
        let h = spherical_hessian(self.tri, state)?;
        let hf = try_submatrix(&h, self.free, self.free)?;
        let lu = Lu::new(&hf)?;
        factorizations.symbolic += 1;
        factorizations.numeric += 1;
        let rhs: Vec<f64> = self.free.iter().map(|&v| -state.curvature[v]).collect();
        Ok(Direction {
            step: lu.solve(&rhs),
            slope: 0.0,
        })
    }

    fn sufficient_decrease(
        &self,
        state: &SphereState,
        trial: &SphereState,
        t: f64,
        _: f64,
    ) -> bool {
        let merit = free_norm(&state.curvature, self.free);
        free_norm(&trial.curvature, self.free) <= (1.0 - self.armijo * t) * merit
    }
}

/// `dK/du` of the spherical metric, #V by #V: per face the block `-d theta_c / d u_d` with
/// `d theta_c / d u_d = sum over the sides e at vertex d of (d theta_c / d L_e) tan(L_e / 2)`
/// (module documentation), symmetrized against round-off.
fn spherical_hessian(
    tri: &IntrinsicTriangulation,
    state: &SphereState,
) -> Result<koebe_linalg::SparseMatrix, FlowError> {
    Ok(assemble_face_blocks(
        tri.vertex_count(),
        tri.triangles(),
        |f| {
            let d = spherical_angle_derivatives(state.lengths[f], state.angles[f]);
            std::array::from_fn(|r| std::array::from_fn(|c| -d[r][c]))
        },
    )?)
}

/// `[d][c] = d theta_c / d u_d` for a spherical triangle with great-circle lengths `l` (`l[c]`
/// opposite corner `c`) and angles `angles`, under `sin(L~/2) = e^{(u_i+u_j)/2} sin(L/2)`.
fn spherical_angle_derivatives(l: [f64; 3], angles: [f64; 3]) -> [[f64; 3]; 3] {
    let [a, b, c] = l;
    let d = [(b + c - a) / 2.0, (c + a - b) / 2.0, (a + b - c) / 2.0];
    let q2 = ((a + b + c) / 2.0).sin() * d[0].sin() * d[1].sin() * d[2].sin();
    if q2.is_nan() || q2 <= 0.0 || q2.is_infinite() {
        return [[0.0; 3]; 3];
    }
    let q = q2.sqrt();
    let cos = angles.map(f64::cos);
    let tan_half = l.map(|x| (0.5 * x).tan());
    let mut dl = [[0.0; 3]; 3];
    for cc in 0..3 {
        let own = l[cc].sin() / (2.0 * q);
        for e in 0..3 {
            dl[cc][e] = if e == cc { own } else { -own * cos[3 - cc - e] };
        }
    }
    let raw: [[f64; 3]; 3] = std::array::from_fn(|dv| {
        std::array::from_fn(|cc| {
            (0..3)
                .filter(|&e| e != dv)
                .map(|e| dl[cc][e] * tan_half[e])
                .sum()
        })
    });
    std::array::from_fn(|r| std::array::from_fn(|cc| 0.5 * (raw[r][cc] + raw[cc][r])))
}

fn free_norm(k: &[f64], free: &[usize]) -> f64 {
    free.iter().map(|&v| k[v] * k[v]).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spherical_newton_converges_quadratically_from_a_perturbed_metric() {
        // The icosphere's chords with scale factors far from any solution: Newton on the
        // non-convex spherical problem, three scale factors pinned, indefinite LU solves.
        let (p, t) = koebe_testdata::icosphere(2);
        let mesh = TriMesh::new(p.clone(), t).unwrap();
        let mut tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
        let u0: Vec<f64> = (0..tri.vertex_count())
            .map(|i| 0.1 * (0.7 * i as f64).sin())
            .collect();
        let options = CetmOptions::default().with_tolerance(1e-13);
        let r = spherical_newton(&mut tri, u0, &p, &options).unwrap();
        let h = &r.history;
        eprintln!("spherical Newton residuals: {h:?}");
        assert!(h[0] > 0.05, "start {h:?}");
        assert!(*h.last().unwrap() < 1e-13, "{h:?}");
        assert!(r.iterations <= 8, "{h:?}");
        // Quadratic once close: each residual at most a small multiple of the previous squared.
        for w in h.windows(2).filter(|w| w[0] < 1e-2 && w[0] > 1e-7) {
            assert!(w[1] < 10.0 * w[0] * w[0], "{h:?}");
        }
        let s = evaluate(&tri, &r.u).unwrap();
        assert!((s.area - 4.0 * PI).abs() < 1e-11, "area {}", s.area);
    }

    #[test]
    fn spherical_angle_derivatives_match_finite_differences() {
        // A triangle with chords c and scale factors u: angles as functions of u.
        let chords = [0.5, 0.6, 0.7];
        let angles_at = |u: [f64; 3]| {
            let l: [f64; 3] = std::array::from_fn(|c| {
                let s = (0.5 * (u[(c + 1) % 3] + u[(c + 2) % 3])).exp();
                2.0 * (0.5 * s * chords[c]).asin()
            });
            (l, corner_angles(l, Geometry::Spherical).unwrap())
        };
        let u = [0.1, -0.2, 0.05];
        let (l, a) = angles_at(u);
        let d = spherical_angle_derivatives(l, a);
        let h = 1e-6;
        for dv in 0..3 {
            let (mut up, mut um) = (u, u);
            up[dv] += h;
            um[dv] -= h;
            let (ap, am) = (angles_at(up).1, angles_at(um).1);
            for c in 0..3 {
                let fd = (ap[c] - am[c]) / (2.0 * h);
                assert!(
                    (fd - d[dv][c]).abs() < 1e-8,
                    "d theta_{c} / d u_{dv}: {fd} vs {}",
                    d[dv][c]
                );
            }
        }
        // Uniform growth grows the angle sum (the area): the rows sum to a positive number.
        let total: f64 = d.iter().flatten().sum();
        assert!(total > 0.0);
    }
}
