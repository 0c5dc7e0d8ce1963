//! The area-preserving and curvature-sensitive parameterizations of a disk-topology mesh: its
//! conformal map onto the unit disk followed by the optimal transport of the measure
//! `mu = e^{2 lambda} dx dy + c |K| dx dy` to the uniform one (the pipeline of Gu's talk on
//! computational conformal geometry; Su, Zeng, Shi, Wang, Sun, Gu, "Area preserving brain mapping",
//! CVPR 2013).
//!
//! Two choices of the transport's sites ([`TransportSites`]):
//! - the mesh's own vertices, each carrying its share of the measure, each moved to its cell's
//!   centroid: the textbook discrete map. On a scan, whose connectivity disagrees with the power
//!   diagram's, neighbouring centroids can swap order: on the bundled face (17k vertices) 90
//!   faces flip.
//! - a hexagonal lattice of the disk (with samples on the circle), each site carrying the measure
//!   of its Delaunay dual area with the density interpolated from the mesh's vertices; the
//!   centroid map of the lattice, linear on its Delaunay triangles, is then applied to every mesh
//!   vertex. The lattice is well shaped and the density smooth, so the map is an embedding there,
//!   and the mesh's vertices follow it: on the bundled face 34 faces fold (repaired locally), the
//!   mean of |log area ratio| being 0.13 against 0.75 for the conformal map. Where the conformal
//!   factor spans many orders of magnitude over few vertices (the small face scan, conformal
//!   log area ratios up to 27) the lattice is too coarse there and the vertices do better.
//!
//! By default a mesh of at most [`VERTEX_SITES_MAX`] vertices tries its vertices first and the
//! lattice only when their map folds; a larger mesh goes to the lattice at once, with one
//! transport solve. Measured: on every scan above a few thousand vertices the vertices' map folds
//! (the bundled face, 17k vertices: 90 faces, against 34 on the lattice; the camel head
//! subdivided once, 45k: 772 against 12), and their solve is the slower one (on the bundled face
//! 6.2 s against 3.5 s, dev build), so trying them first only doubles the time.
//!
//! The density of `mu` at a vertex is its area (a third of its faces', in space) over its area in
//! the conformal map, `e^{2 lambda_i}`; the curvature term is `|K_i|` (the angle defect at interior
//! vertices, 0 on the boundary) over the same map area. Both are normalized to total 1 before `c`
//! weighs them, so `c` does not depend on the mesh's scale.

use super::regular::regular_triangulation;
use super::{disk_transport, DiskTransport, TransportOptions};
use crate::disk::{disk_map, DiskBoundary, DiskMethod, DiskOptions};
use crate::error::ConformalError;
use crate::fold_repair::{bad_faces, repair_folds, FoldRepair};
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
    /// At about this many points of a hexagonal lattice of the disk.
    Lattice(usize),
}

/// Settings of [`area_preserving_map`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AreaPreservingOptions {
    /// The weight `c` of the absolute Gaussian curvature measure against the area measure (both
    /// normalized to total 1); 0 gives the area-preserving map.
    pub curvature: f64,
    /// The sites; `None`, for a mesh of at most [`VERTEX_SITES_MAX`] vertices, takes the mesh's
    /// vertices when their centroid map flips no face, and otherwise whichever of them and a
    /// lattice of as many points as the mesh has vertices (clamped to `[1000, 20000]`) flips
    /// fewer; for a larger mesh, that lattice (module documentation).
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
    /// Transport problems solved: 2 when the mesh's vertices were tried and their map folded.
    #[serde(skip)]
    pub solves: usize,
}

/// Meshes of more vertices than this go straight to the lattice when the sites are not given
/// (module documentation).
pub const VERTEX_SITES_MAX: usize = 5000;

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
    let solve = |sites| {
        transport_map(
            mesh,
            &conformal_uv,
            &is_boundary,
            &densities,
            sites,
            options,
        )
    };
    let lattice = TransportSites::Lattice(mesh.vertex_count().clamp(1000, 20000));
    let chosen = match options.sites {
        Some(sites) => Some(sites),
        None if mesh.vertex_count() > VERTEX_SITES_MAX => Some(lattice),
        None => None,
    };
    let mut solves = 1;
    let (sites, mut uv, transport) = match chosen {
        Some(sites) => {
            let (uv, transport) = solve(sites)?;
            (sites, uv, transport)
        }
        None => {
            let (uv, transport) = solve(TransportSites::MeshVertices)?;
            let folded = bad_faces(mesh, &uv).len();
            match folded {
                0 => (TransportSites::MeshVertices, uv, transport),
                _ => {
                    solves = 2;
                    let (uv2, transport2) = solve(lattice)?;
                    if bad_faces(mesh, &uv2).len() < folded {
                        (lattice, uv2, transport2)
                    } else {
                        (TransportSites::MeshVertices, uv, transport)
                    }
                }
            }
        }
    };
    let fold_repair = repair_folds(mesh, &mut uv)?;
    Ok(AreaPreservingMap {
        uv,
        conformal_uv,
        boundary_loop: conformal.boundary_loop,
        sites,
        transport,
        fold_repair,
        solves,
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
        TransportSites::Lattice(count) => {
            let (lattice, rim) = disk_lattice(count);
            let triangles = delaunay(&lattice)?;
            let mut cell = vec![0.0; lattice.len()];
            for t in &triangles {
                let [a, b, c] = t.map(|v| lattice[v as usize]);
                let third =
                    ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs() / 6.0;
                for &v in t {
                    cell[v as usize] += third;
                }
            }
            let per_vertex: Vec<[f64; 2]> = density
                .iter()
                .zip(curvature)
                .map(|(&d, &k)| [d, k])
                .collect();
            let at_sites =
                interpolate(conformal_uv, mesh.triangles(), &per_vertex, &lattice, false)?;
            let area: Vec<f64> = at_sites.iter().zip(&cell).map(|(d, a)| d[0] * a).collect();
            let curv: Vec<f64> = at_sites.iter().zip(&cell).map(|(d, a)| d[1] * a).collect();
            let masses = combine(&area, &curv, options.curvature);
            let transport = disk_transport(&lattice, &masses, &options.transport)?;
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
            let uv = interpolate(&lattice, &triangles, &image, conformal_uv, true)?
                .into_iter()
                .zip(is_boundary)
                .map(|(c, &b)| if b { on_circle(c) } else { c })
                .collect();
            (uv, transport)
        }
    })
}
