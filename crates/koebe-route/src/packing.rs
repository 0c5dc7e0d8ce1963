//! Connectivity-only embedding: a circle packing of the network's triangulated surface, one
//! circle per node, neighbours tangent (Koebe-Andreev-Thurston; Stephenson, "Introduction to
//! circle packing", 2005), computed by the circle packing Ricci flow of `koebe_conformal`
//! (Newton's method on the discrete Ricci energy; Chow and Luo 2003).
//!
//! The packing is Euclidean with flat interior (every interior node's angle sum `2 pi`) and a
//! boundary that turns evenly: each outer boundary node has geodesic curvature `2 pi / n_b`, so
//! the outer boundary circles run along a convex curve close to a circle. Each hole is first
//! closed by a cone node joined to its cycle (a disk is what a planar packing needs), and the
//! cones are left out of the result. The positions of the nodes are not used: the embedding
//! depends on the links only. The same surface's maximal packing in the unit disk and its
//! packing on the sphere ([`crate::maximal`]) are [`maximal_packing_embedding`] and
//! [`sphere_packing_embedding`].

use crate::error::RouteError;
use crate::maximal::{maximal_packing, sphere_packing, SpherePacking};
use crate::surface::NetworkSurface;
use koebe_conformal::circle_packing::{
    circle_packing_flow, Background, CirclePackingOptions, CirclePattern,
};
use koebe_mesh::TriMesh;
use serde::Serialize;

/// A circle packing embedding of a network's surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PackingEmbedding {
    /// Circle centre of every surface vertex (`NetworkSurface` vertex order), scaled so that the
    /// packing fits in the unit disk: the outer boundary circles' centroid at the origin and the
    /// farthest circle touching the unit circle.
    pub centers: Vec<[f64; 2]>,
    /// Circle radius of every surface vertex, in the same scale.
    pub radii: Vec<f64>,
    /// `max | |c_i - c_j| - (r_i + r_j) | / (r_i + r_j)` over the links of the packed
    /// triangulation (cones included): 0 for an exact packing.
    pub tangency_residual: f64,
    /// The flow's final largest curvature error, radians.
    pub curvature_residual: f64,
    /// Newton steps of the flow.
    pub iterations: usize,
    /// Cone nodes added to close the holes.
    pub cones: usize,
    /// Triangles with signed area `<= 0` in the layout (0 for a valid packing).
    pub flipped_faces: usize,
    /// For the maximal packing, `max | 1 - |c_b| - r_b | / r_b` over the outer boundary
    /// circles (0 when each touches the unit circle from inside); `None` for the flat packing.
    pub boundary_residual: Option<f64>,
}

/// The circle packing embedding of `surface` (see the module documentation).
///
/// Fails with [`RouteError::Conformal`] if the flow fails and with [`RouteError::Surface`] if it
/// does not converge to a packing that can be laid out.
pub fn packing_embedding(surface: &NetworkSurface) -> Result<PackingEmbedding, RouteError> {
    let mut points = surface.positions();
    let n = points.len();
    let mut triangles = surface.mesh.triangles().to_vec();
    close_by_cones(&mut points, &mut triangles, &surface.holes);
    let mut packing = circle_packing(&points, triangles)?;
    packing.centers.truncate(n);
    packing.radii.truncate(n);
    packing.cones = surface.holes.len();
    Ok(packing)
}

/// The surface's triangles with its holes closed by cones, and the number of vertices.
fn coned(surface: &NetworkSurface) -> (Vec<[u32; 3]>, usize) {
    let mut points = vec![[0.0; 2]; surface.vertex_count()];
    let mut triangles = surface.mesh.triangles().to_vec();
    close_by_cones(&mut points, &mut triangles, &surface.holes);
    (triangles, points.len())
}

/// The maximal packing ([`maximal_packing`]) of `surface` with each hole closed by a cone
/// ([`close_by_cones`]), cut to the surface's vertices: the outer boundary circles touch the
/// unit circle from inside. Fails as [`maximal_packing`].
pub fn maximal_packing_embedding(surface: &NetworkSurface) -> Result<PackingEmbedding, RouteError> {
    let (triangles, count) = coned(surface);
    let p = maximal_packing(&triangles, count)?;
    let n = surface.vertex_count();
    Ok(PackingEmbedding {
        centers: p.centers[..n].to_vec(),
        radii: p.radii[..n].to_vec(),
        tangency_residual: p.tangency_residual,
        curvature_residual: p.curvature_residual,
        iterations: p.iterations,
        cones: surface.holes.len(),
        flipped_faces: p.flipped_faces,
        boundary_residual: Some(p.boundary_residual),
    })
}

/// The Koebe-Andreev-Thurston packing ([`sphere_packing`]) of `surface` with each hole and its
/// outer boundary closed by a cone, the outer boundary's cone taken out for the disk packing,
/// cut to the surface's vertices. Fails as [`sphere_packing`].
pub fn sphere_packing_embedding(surface: &NetworkSurface) -> Result<SpherePacking, RouteError> {
    let (mut triangles, count) = coned(surface);
    let mut points = vec![[0.0; 2]; count];
    close_by_cones(
        &mut points,
        &mut triangles,
        std::slice::from_ref(&surface.outer),
    );
    let mut p = sphere_packing(&triangles, count + 1, count)?;
    let n = surface.vertex_count();
    p.centers.truncate(n);
    p.radii.truncate(n);
    Ok(p)
}

/// Closes every hole of the triangulated disk with holes `triangles` on `points` by a cone: a
/// new vertex at the centroid of the hole's cycle (appended to `points`, in the order of
/// `holes`) joined to every side of it. `holes` are the holes' cycles with the surface on their
/// left (clockwise in a counter-clockwise triangulation), as [`NetworkSurface::holes`].
pub(crate) fn close_by_cones(
    points: &mut Vec<[f64; 2]>,
    triangles: &mut Vec<[u32; 3]>,
    holes: &[Vec<u32>],
) {
    for hole in holes {
        let cone = points.len() as u32;
        let m = hole.len() as f64;
        let centroid = hole.iter().fold([0.0; 2], |s, &v| {
            [
                s[0] + points[v as usize][0] / m,
                s[1] + points[v as usize][1] / m,
            ]
        });
        points.push(centroid);
        // Along a hole cycle the surface lies on the left, so the cone's faces run the other way.
        for k in 0..hole.len() {
            triangles.push([hole[(k + 1) % hole.len()], hole[k], cone]);
        }
    }
}

/// The circle packing of the disk triangulated by `triangles` on the vertices of `points` (the
/// points only seed the mesh; the result depends on the connectivity alone), normalized as
/// [`PackingEmbedding`] says.
///
/// Fails with [`RouteError::Mesh`] if the triangles are not a manifold, with
/// [`RouteError::Conformal`] if the flow fails and with [`RouteError::Surface`] if it does not
/// converge or the surface is not a disk.
pub fn circle_packing(
    points: &[[f64; 2]],
    triangles: Vec<[u32; 3]>,
) -> Result<PackingEmbedding, RouteError> {
    let mesh = TriMesh::from_planar(points, triangles)?;
    let pattern = CirclePattern::tangency(&mesh, Background::Euclidean)?;
    let n = pattern.vertex_count();
    let flow = circle_packing_flow(&pattern, &vec![0.0; n], &CirclePackingOptions::default())?;
    if !flow.report.converged {
        return Err(RouteError::Surface(format!(
            "the circle packing flow stopped ({:?}) at curvature error {:.3e} after {} steps",
            flow.report.termination, flow.report.curvature_residual, flow.report.iterations
        )));
    }
    let layout = flow.layout.ok_or_else(|| {
        RouteError::Surface(
            "the circle packing cannot be laid out: the surface is not a disk".into(),
        )
    })?;
    let boundary: Vec<usize> = (0..n).filter(|&v| pattern.boundary_vertices()[v]).collect();
    let b = boundary.len().max(1) as f64;
    let c = boundary.iter().fold([0.0; 2], |s, &v| {
        [
            s[0] + layout.centers[v][0] / b,
            s[1] + layout.centers[v][1] / b,
        ]
    });
    let reach = (0..n)
        .map(|v| (layout.centers[v][0] - c[0]).hypot(layout.centers[v][1] - c[1]) + layout.radii[v])
        .fold(0.0, f64::max);
    let s = if reach > 0.0 { 1.0 / reach } else { 1.0 };
    let centers: Vec<[f64; 2]> = layout
        .centers
        .iter()
        .map(|p| [(p[0] - c[0]) * s, (p[1] - c[1]) * s])
        .collect();
    let radii: Vec<f64> = layout.radii.iter().map(|r| r * s).collect();
    let tangency_residual = pattern
        .edge_vertices()
        .iter()
        .map(|&[i, j]| {
            let (i, j) = (i as usize, j as usize);
            let d = (centers[i][0] - centers[j][0]).hypot(centers[i][1] - centers[j][1]);
            (d - radii[i] - radii[j]).abs() / (radii[i] + radii[j])
        })
        .fold(0.0, f64::max);
    Ok(PackingEmbedding {
        centers,
        radii,
        tangency_residual,
        curvature_residual: flow.report.curvature_residual,
        iterations: flow.report.iterations,
        cones: 0,
        flipped_faces: layout.flipped_faces,
        boundary_residual: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A flower: a centre joined to a cycle of `petals` nodes.
    fn flower(petals: usize) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        let mut points = vec![[0.0, 0.0]];
        let mut triangles = Vec::new();
        for k in 0..petals {
            let t = 2.0 * PI * k as f64 / petals as f64;
            points.push([t.cos(), t.sin()]);
            triangles.push([0, 1 + k as u32, 1 + ((k + 1) % petals) as u32]);
        }
        (points, triangles)
    }

    #[test]
    fn flowers_have_their_symmetric_solution() {
        // With the boundary turning evenly the petals are equal by symmetry, and the centre's
        // angle 2 pi / n per triangle gives r_petal / (r_centre + r_petal) = sin(pi / n).
        for petals in [3, 5, 6, 9] {
            let (points, triangles) = flower(petals);
            let p = circle_packing(&points, triangles).unwrap();
            assert!(
                p.tangency_residual < 1e-10,
                "{petals}: {:e}",
                p.tangency_residual
            );
            let r = p.radii[1];
            for k in 2..=petals {
                assert!((p.radii[k] - r).abs() < 1e-10 * r, "{petals}");
            }
            let ratio = r / (p.radii[0] + r);
            assert!(
                (ratio - (PI / petals as f64).sin()).abs() < 1e-10,
                "{petals}: {ratio}"
            );
            // The centre circle sits at the origin and the petals touch the unit circle.
            assert!(p.centers[0][0].hypot(p.centers[0][1]) < 1e-10);
            let reach = p.centers[1][0].hypot(p.centers[1][1]) + r;
            assert!((reach - 1.0).abs() < 1e-10);
        }
        // Seven equal circles for the hexagonal flower.
        let (points, triangles) = flower(6);
        let p = circle_packing(&points, triangles).unwrap();
        assert!((p.radii[0] - p.radii[1]).abs() < 1e-10);
    }

    #[test]
    fn a_triangulated_grid_packs_tangent_to_round_off() {
        // An 12 x 12 grid of squares, each cut along a diagonal.
        let m = 12usize;
        let mut points = Vec::new();
        for j in 0..=m {
            for i in 0..=m {
                points.push([i as f64, j as f64]);
            }
        }
        let id = |i: usize, j: usize| (j * (m + 1) + i) as u32;
        let mut triangles = Vec::new();
        for j in 0..m {
            for i in 0..m {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let p = circle_packing(&points, triangles).unwrap();
        assert!(p.tangency_residual < 1e-10, "{:e}", p.tangency_residual);
        assert_eq!(p.flipped_faces, 0);
        // The grid's symmetry through its anti-diagonal (i, j) -> (m - j, m - i) maps the
        // triangulation to itself, so the radii are symmetric.
        for j in 0..=m {
            for i in 0..=m {
                let (a, b) = (
                    p.radii[id(i, j) as usize],
                    p.radii[id(m - j, m - i) as usize],
                );
                assert!((a - b).abs() < 1e-9 * a, "({i}, {j})");
            }
        }
    }
}
