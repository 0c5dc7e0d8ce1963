//! The area-preserving and curvature-sensitive parameterizations of a disk-topology mesh: its
//! conformal map onto the unit disk followed by the optimal transport of the measure
//! `mu = e^{2 lambda} dx dy + c |K| dx dy` to the uniform one (the pipeline of Gu's talk on
//! computational conformal geometry; Su, Zeng, Shi, Wang, Sun, Gu, "Area preserving brain mapping",
//! CVPR 2013).
//!
//! Two choices of the transport's sites ([`TransportSites`]):
//! - the mesh's own vertices, each carrying its share of the measure, each moved to its cell's
//!   centroid: the textbook discrete map.
//! - a hexagonal lattice of the disk (with samples on the circle, which stay there); each other
//!   site carries the measure of its barycentric dual cell, integrated by a quadrature that
//!   interpolates the density from the mesh's vertices, and sits at that measure's mass centre.
//!   The centroid map of the sites, linear on their Delaunay triangles, is then applied to every
//!   mesh vertex.
//!
//! Why the vertices' map folds. The discrete map sends a site to the mass centre of its power
//! cell, which is the image of the mass centre of the measure the site stands for, not of the site
//! itself; the two differ by the site's offset from that mass centre. A mesh vertex of a scan sits
//! off the mass centre of its star by a fraction of its edges, in directions that change from
//! vertex to vertex (the stars are irregular), and faces thinner than that offset flip: on the
//! bundled face (17k vertices) 90 faces, on the camel head subdivided once (45k) 772. A lattice
//! site sampled at its own position has the same fault where the density varies fast across its
//! cell: the conformal map shrinks closed eyes and lips by up to e^10 in area, and the lattice
//! with point-sampled masses folded 34 faces of the bundled face and kept a mean |log area ratio|
//! of 0.139. With the masses integrated and the sites at their mass centres, 2 faces fold there
//! and the mean is 0.080 (what 40,000 point-sampled sites gave, at 17,157 sites); on the small
//! face scan (1,180 vertices) the lattice gives 0.089 against 0.137 for the vertices. So by
//! default every mesh takes the lattice, one solve.
//!
//! What is left: faces that are needles in the conformal map (heights of 1e-5 of the disk against
//! edges of 1e-3, thin on the surface too) and that the map stretches 20 to 40 times still flip
//! where they straddle a lattice edge, since the piecewise-linear map bends there. On the camel
//! head the centred lattice flips 2 such faces that the local untangling cannot mend, and the fold
//! repair (a convex combination map over growing rings) would lay out most of the mesh again; so
//! when the repair needs rings the point-sampled lattice ([`TransportSites::SampledLattice`]) is
//! solved as well and the map whose repair moved fewer vertices is kept (the camel head: 15
//! faces, mended by moving 39 vertices). On the camel head subdivided once (45k vertices) both
//! lattices end in a repair of nearly every vertex.
//!
//! The density of `mu` at a vertex is its area (a third of its faces', in space) over its area in
//! the conformal map, `e^{2 lambda_i}`; the curvature term is `|K_i|` (the angle defect at interior
//! vertices, 0 on the boundary) over the same map area. Both are normalized to total 1 before `c`
//! weighs them, so `c` does not depend on the mesh's scale.

use super::regular::regular_triangulation;
use super::{disk_transport, DiskTransport, TransportOptions};
use crate::disk::{disk_map, DiskBoundary, DiskMethod, DiskOptions};
use crate::error::ConformalError;
use crate::fold_repair::{repair_folds, FoldRepair};
use koebe_discrete::locate::PlanarLocator;
use koebe_mesh::geometry::{corner_angles, face_areas};
use koebe_mesh::TriMesh;
use serde::Serialize;
use std::f64::consts::TAU;

/// Where the transport's point masses sit (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TransportSites {
    /// At the mesh's vertices.
    MeshVertices,
    /// At about this many points of a hexagonal lattice of the disk, moved to the mass centres
    /// of the measure of their cells.
    Lattice(usize),
    /// At about this many points of a hexagonal lattice of the disk, each carrying the density
    /// at its own position times its cell's area.
    SampledLattice(usize),
}

/// Settings of [`area_preserving_map`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AreaPreservingOptions {
    /// The weight `c` of the absolute Gaussian curvature measure against the area measure (both
    /// normalized to total 1); 0 gives the area-preserving map.
    pub curvature: f64,
    /// The sites; `None` takes a centred lattice of as many points as the mesh has vertices,
    /// clamped to [`DEFAULT_LATTICE_SITES`], and the point-sampled one too when the first map's
    /// folds need more than the local repair (module documentation).
    pub sites: Option<TransportSites>,
    /// The transport solve.
    pub transport: TransportOptions,
}

impl Default for AreaPreservingOptions {
    fn default() -> Self {
        Self {
            curvature: 0.0,
            sites: None,
            transport: TransportOptions::default(),
        }
    }
}

/// An area-preserving (or curvature-sensitive) map of a disk-topology mesh onto the unit disk.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AreaPreservingMap {
    /// The image of every vertex, boundary vertices on the unit circle.
    pub uv: Vec<[f64; 2]>,
    /// The conformal map onto the unit disk the transport starts from (BFF).
    #[serde(skip)]
    pub conformal_uv: Vec<[f64; 2]>,
    /// The boundary loop, as in the conformal map.
    #[serde(skip)]
    pub boundary_loop: Vec<u32>,
    /// The sites used.
    pub sites: TransportSites,
    /// The transport solve.
    #[serde(skip)]
    pub transport: DiskTransport,
    /// The repair of any face the map still flips ([`crate::fold_repair`]).
    pub fold_repair: FoldRepair,
}

/// The smallest and largest lattice taken when the sites are not given: on the hemisphere (2,051
/// vertices) 2,051 sites leave a p95 of |log area ratio| of 0.029, 4,000 sites 0.017.
pub const DEFAULT_LATTICE_SITES: (usize, usize) = (4000, 20000);

/// Per vertex: the area density `e^{2 lambda}` and the curvature density `|K|`, both per unit
/// area of the conformal map `uv`, and the vertex's area in that map.
fn vertex_densities(
    mesh: &TriMesh,
    uv: &[[f64; 2]],
    is_boundary: &[bool],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = mesh.vertex_count();
    let areas = face_areas(mesh);
    let angles = corner_angles(mesh);
    let (mut area, mut flat, mut angle_sum) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for ((tri, a), ang) in mesh.triangles().iter().zip(&areas).zip(&angles) {
        let [p, q, r] = tri.map(|v| uv[v as usize]);
        let a2 = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])).abs();
        for c in 0..3 {
            let v = tri[c] as usize;
            area[v] += a / 3.0;
            flat[v] += a2 / 3.0;
            angle_sum[v] += ang[c];
        }
    }
    let density = (0..n).map(|i| area[i] / flat[i]).collect();
    let curvature = (0..n)
        .map(|i| {
            if is_boundary[i] {
                0.0
            } else {
                (TAU - angle_sum[i]).abs() / flat[i]
            }
        })
        .collect();
    (density, curvature, flat)
}

/// Normalizes `area_part` and `curvature_part` to total 1 each and returns
/// `area_part + c curvature_part` (the curvature part dropped when it is all zero).
fn combine(area_part: &[f64], curvature_part: &[f64], c: f64) -> Vec<f64> {
    let ta: f64 = area_part.iter().sum();
    let tk: f64 = curvature_part.iter().sum();
    area_part
        .iter()
        .zip(curvature_part)
        .map(|(a, k)| a / ta + if tk > 0.0 { c * k / tk } else { 0.0 })
        .collect()
}

/// About `count` points of a hexagonal lattice in the unit disk: samples on the circle at the
/// lattice spacing (first), then the lattice points at least 0.6 spacings inside it; and the
/// number of samples on the circle.
fn disk_lattice(count: usize) -> (Vec<[f64; 2]>, usize) {
    let spacing = (TAU / (3f64.sqrt() * count.max(12) as f64)).sqrt();
    let rim = (TAU / spacing).ceil() as usize;
    let mut points: Vec<[f64; 2]> = (0..rim)
        .map(|k| {
            let a = TAU * k as f64 / rim as f64;
            [a.cos(), a.sin()]
        })
        .collect();
    let rows = (1.0 / (spacing * 3f64.sqrt() / 2.0)).ceil() as i64;
    let cols = (1.0 / spacing).ceil() as i64 + 1;
    for j in -rows..=rows {
        let y = j as f64 * spacing * 3f64.sqrt() / 2.0;
        let shift = if j.rem_euclid(2) == 1 { 0.5 } else { 0.0 };
        for i in -cols..=cols {
            let x = (i as f64 + shift) * spacing;
            if x.hypot(y) < 1.0 - 0.6 * spacing {
                points.push([x, y]);
            }
        }
    }
    (points, rim)
}

/// The Delaunay triangles of `points` (the regular triangulation with zero weights, ghosts
/// dropped).
fn delaunay(points: &[[f64; 2]]) -> Result<Vec<[u32; 3]>, ConformalError> {
    let rt = regular_triangulation(points, &vec![0.0; points.len()], 10.0)
        .map_err(|e| ConformalError::InvalidArgument(format!("lattice triangulation: {e:?}")))?;
    let n = points.len() as u32;
    Ok(rt
        .triangles
        .into_iter()
        .filter(|t| t.iter().all(|&v| v < n))
        .collect())
}

/// Sub-triangles per side of each lattice triangle in [`dual_quadrature`].
const QUADRATURE_SPLIT: usize = 3;

/// A quadrature of the barycentric dual cells of a triangulation: each triangle split into
/// `QUADRATURE_SPLIT^2` equal sub-triangles, each sampled at its centroid with its area as the
/// weight, and each sample given to the triangle's corner of largest barycentric weight.
/// Returns the samples, their owners and weights.
fn dual_quadrature(
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
) -> (Vec<[f64; 2]>, Vec<u32>, Vec<f64>) {
    let k = QUADRATURE_SPLIT;
    // Barycentric weights of the sub-triangle centroids: the "upward" ones (i, j), then the
    // "downward" ones.
    let mut bary: Vec<[f64; 3]> = Vec::with_capacity(k * k);
    let kf = k as f64;
    for i in 0..k {
        for j in 0..k - i {
            let (a, b) = ((i as f64 + 1.0 / 3.0) / kf, (j as f64 + 1.0 / 3.0) / kf);
            bary.push([1.0 - a - b, a, b]);
            if i + j + 1 < k {
                let (a, b) = ((i as f64 + 2.0 / 3.0) / kf, (j as f64 + 2.0 / 3.0) / kf);
                bary.push([1.0 - a - b, a, b]);
            }
        }
    }
    let n = triangles.len() * bary.len();
    let (mut samples, mut owner, mut weight) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for t in triangles {
        let [a, b, c] = t.map(|v| points[v as usize]);
        let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs();
        for w in &bary {
            samples.push([
                w[0] * a[0] + w[1] * b[0] + w[2] * c[0],
                w[0] * a[1] + w[1] * b[1] + w[2] * c[1],
            ]);
            let corner = (0..3).fold(0, |best, c| if w[c] > w[best] { c } else { best });
            owner.push(t[corner]);
            weight.push(area / bary.len() as f64);
        }
    }
    (samples, owner, weight)
}

/// The lattice's points as samples of their own barycentric dual cells: each point owns one
/// sample, itself, weighted by a third of the area of its triangles.
fn point_quadrature(
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
) -> (Vec<[f64; 2]>, Vec<u32>, Vec<f64>) {
    let mut cell = vec![0.0; points.len()];
    for t in triangles {
        let [a, b, c] = t.map(|v| points[v as usize]);
        let third = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs() / 6.0;
        for &v in t {
            cell[v as usize] += third;
        }
    }
    (points.to_vec(), (0..points.len() as u32).collect(), cell)
}

/// The first moments of the combined measure of [`combine`]: per site, the moments of its area
/// and curvature parts (`moment[i][part]`) normalized by the parts' totals and weighed by `c`.
fn combine_moments(
    moment: &[[[f64; 2]; 2]],
    area_part: &[f64],
    curvature_part: &[f64],
    c: f64,
) -> Vec<[f64; 2]> {
    let ta: f64 = area_part.iter().sum();
    let tk: f64 = curvature_part.iter().sum();
    moment
        .iter()
        .map(|m| {
            std::array::from_fn(|k| m[0][k] / ta + if tk > 0.0 { c * m[1][k] / tk } else { 0.0 })
        })
        .collect()
}

/// Barycentric weights of `p` in the triangle `t` (not clamped: outside it they extrapolate).
fn barycentric(points: &[[f64; 2]], t: [u32; 3], p: [f64; 2]) -> [f64; 3] {
    let [a, b, c] = t.map(|v| points[v as usize]);
    let det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let wb = ((p[0] - a[0]) * (c[1] - a[1]) - (p[1] - a[1]) * (c[0] - a[0])) / det;
    let wc = ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / det;
    [1.0 - wb - wc, wb, wc]
}

/// Values at `queries` of the piecewise-linear interpolant of `values` (per point of `points`) on
/// `triangles`; a query outside every triangle takes the nearest triangle's affine extension
/// (`extrapolate`) or its value at the nearest point of that triangle.
fn interpolate<const K: usize>(
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
    values: &[[f64; K]],
    queries: &[[f64; 2]],
    extrapolate: bool,
) -> Result<Vec<[f64; K]>, ConformalError> {
    let locator = PlanarLocator::new(points, triangles)?;
    Ok(locator
        .locate_all_nearest(queries)
        .iter()
        .zip(queries)
        .map(|(loc, &q)| {
            let t = triangles[loc.face as usize];
            let w = if extrapolate {
                barycentric(points, t, q)
            } else {
                loc.barycentric
            };
            std::array::from_fn(|k| (0..3).map(|c| w[c] * values[t[c] as usize][k]).sum())
        })
        .collect())
}

/// The area-preserving (`c = 0`) or curvature-sensitive (`c > 0`) parameterization of a
/// disk-topology mesh onto the unit disk: the conformal map onto the disk (BFF), then the
/// semi-discrete optimal transport of `mu` (module documentation) by [`disk_transport`], each site
/// moved to its power cell's centroid (Gu, Luo, Sun, Yau 2016), boundary points pushed radially
/// onto the circle. Faces the result still flips, with rings around them, are laid out again by
/// [`repair_folds`] (recorded in [`AreaPreservingMap::fold_repair`]).
///
/// Fails as [`disk_map`] for a mesh that is not a disk, with [`ConformalError::InvalidArgument`]
/// for a curvature weight that is negative or not finite or a lattice of fewer than 12 points, and
/// as [`disk_transport`].
pub fn area_preserving_map(
    mesh: &TriMesh,
    options: &AreaPreservingOptions,
) -> Result<AreaPreservingMap, ConformalError> {
    if !(options.curvature.is_finite() && options.curvature >= 0.0) {
        return Err(ConformalError::InvalidArgument(format!(
            "the curvature weight must be a non-negative number, got {}",
            options.curvature
        )));
    }
    if let Some(TransportSites::Lattice(count)) = options.sites {
        if count < 12 {
            return Err(ConformalError::InvalidArgument(format!(
                "a transport lattice needs at least 12 points, got {count}"
            )));
        }
    }
    let conformal = disk_map(
        mesh,
        &DiskOptions::new(DiskMethod::Bff).with_boundary(DiskBoundary::Disk),
    )?;
    let radius = conformal
        .uv
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(0.0, f64::max);
    let conformal_uv: Vec<[f64; 2]> = conformal
        .uv
        .iter()
        .map(|p| [p[0] / radius, p[1] / radius])
        .collect();
    let mut is_boundary = vec![false; mesh.vertex_count()];
    for &v in &conformal.boundary_loop {
        is_boundary[v as usize] = true;
    }
    let densities = vertex_densities(mesh, &conformal_uv, &is_boundary);
    let solve = |sites| -> Result<_, ConformalError> {
        let (mut uv, transport) = transport_map(
            mesh,
            &conformal_uv,
            &is_boundary,
            &densities,
            sites,
            options,
        )?;
        let repair = repair_folds(mesh, &mut uv)?;
        Ok((sites, uv, transport, repair))
    };
    let (lo, hi) = DEFAULT_LATTICE_SITES;
    let count = mesh.vertex_count().clamp(lo, hi);
    let mut best = solve(options.sites.unwrap_or(TransportSites::Lattice(count)))?;
    // Needles that the centred lattice's map still flips can defeat the local repair (module
    // documentation); then the point-sampled lattice, whose folds differ, is tried too and the map
    // whose repair moved fewer vertices kept.
    if options.sites.is_none() && best.3.rings > 0 {
        let other = solve(TransportSites::SampledLattice(count))?;
        if other.3.moved_vertices < best.3.moved_vertices {
            best = other;
        }
    }
    let (sites, uv, transport, fold_repair) = best;
    Ok(AreaPreservingMap {
        uv,
        conformal_uv,
        boundary_loop: conformal.boundary_loop,
        sites,
        transport,
        fold_repair,
    })
}

/// The transport map of the mesh's vertices with the given sites (module documentation), before
/// any fold repair.
fn transport_map(
    mesh: &TriMesh,
    conformal_uv: &[[f64; 2]],
    is_boundary: &[bool],
    (density, curvature, flat): &(Vec<f64>, Vec<f64>, Vec<f64>),
    sites: TransportSites,
    options: &AreaPreservingOptions,
) -> Result<(Vec<[f64; 2]>, DiskTransport), ConformalError> {
    let on_circle = |p: [f64; 2]| {
        let r = p[0].hypot(p[1]);
        if r > 0.0 {
            [p[0] / r, p[1] / r]
        } else {
            p
        }
    };
    Ok(match sites {
        TransportSites::MeshVertices => {
            let area: Vec<f64> = density.iter().zip(flat).map(|(d, a)| d * a).collect();
            let curv: Vec<f64> = curvature.iter().zip(flat).map(|(k, a)| k * a).collect();
            let masses = combine(&area, &curv, options.curvature);
            let transport = disk_transport(conformal_uv, &masses, &options.transport)?;
            let uv = transport
                .centroids
                .iter()
                .zip(is_boundary)
                .map(|(&c, &b)| if b { on_circle(c) } else { c })
                .collect();
            (uv, transport)
        }
        TransportSites::Lattice(count) | TransportSites::SampledLattice(count) => {
            let centred = matches!(sites, TransportSites::Lattice(_));
            let (lattice, rim) = disk_lattice(count);
            let triangles = delaunay(&lattice)?;
            let per_vertex: Vec<[f64; 2]> = density
                .iter()
                .zip(curvature)
                .map(|(&d, &k)| [d, k])
                .collect();
            let (samples, owner, weight) = if centred {
                dual_quadrature(&lattice, &triangles)
            } else {
                point_quadrature(&lattice, &triangles)
            };
            let at = interpolate(conformal_uv, mesh.triangles(), &per_vertex, &samples, false)?;
            // Per site and part (area, curvature): mass and first moment.
            let mut mass = vec![[0.0; 2]; lattice.len()];
            let mut moment = vec![[[0.0; 2]; 2]; lattice.len()];
            for ((x, &i), (&w, d)) in samples.iter().zip(&owner).zip(weight.iter().zip(&at)) {
                for part in 0..2 {
                    let m = w * d[part];
                    mass[i as usize][part] += m;
                    moment[i as usize][part][0] += m * x[0];
                    moment[i as usize][part][1] += m * x[1];
                }
            }
            let area: Vec<f64> = mass.iter().map(|m| m[0]).collect();
            let curv: Vec<f64> = mass.iter().map(|m| m[1]).collect();
            let masses = combine(&area, &curv, options.curvature);
            let centres = combine_moments(&moment, &area, &curv, options.curvature);
            // The sites: the circle samples where they are, every other at the mass centre of
            // the measure it carries.
            let sites: Vec<[f64; 2]> = (0..lattice.len())
                .map(|s| {
                    let m = masses[s];
                    if s < rim || m <= 0.0 {
                        lattice[s]
                    } else {
                        [centres[s][0] / m, centres[s][1] / m]
                    }
                })
                .collect();
            let transport = disk_transport(&sites, &masses, &options.transport)?;
            let triangles = delaunay(&sites)?;
            let lattice = sites;
            let image: Vec<[f64; 2]> = (0..lattice.len())
                .map(|s| {
                    let c = transport.centroids[s];
                    if s < rim {
                        on_circle(c)
                    } else {
                        c
                    }
                })
                .collect();
            let uv: Vec<[f64; 2]> = interpolate(&lattice, &triangles, &image, conformal_uv, true)?
                .into_iter()
                .zip(is_boundary)
                .map(|(c, &b)| if b { on_circle(c) } else { c })
                .collect();
            (uv, transport)
        }
    })
}
