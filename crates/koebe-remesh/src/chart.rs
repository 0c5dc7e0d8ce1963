//! Charts: pieces of the input surface that are topological disks, each remeshed on its own
//! conformal domain and welded to the others along the seams (module `seams`).
//!
//! - A disk (genus 0, one boundary loop) is its own chart.
//! - A closed genus-0 surface is cut into two disks along a level set of its conformal map onto
//!   the sphere (Gu, Wang, Chan, Thompson, Yau 2004): the faces on either side of the plane through
//!   the area-weighted median of one coordinate of the sphere map. The seam is one loop of input
//!   edges with no corners, near a great circle of the sphere, where the conformal factor of
//!   each half's disk map varies slowly.
//! - Any other orientable surface (higher genus, several boundary loops) is cut to one disk along
//!   its cut graph (tree-cotree, Erickson and Whittlesey 2005), whose copies on the two sides of
//!   each cut edge are sampled alike. Its domain is the flattening of least area distortion
//!   (boundary lengths kept) rather than the unit disk: the circle would have to open each corner
//!   of the cut graph to a straight angle, so that the conformal factor there would blow up.

use crate::error::RemeshError;
use koebe_conformal::sphere::{spherical_conformal_map, SphereOptions, SphereRefine};
use koebe_discrete::homology::cut_to_disk;
use koebe_mesh::geometry::face_areas;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use serde::Serialize;
use std::collections::HashMap;

/// How the surface was cut into charts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChartLayout {
    /// The surface is a disk: one chart.
    Disk,
    /// A closed genus-0 surface cut into two disks along a level set of its sphere map.
    Hemispheres,
    /// Cut to one disk along its cut graph.
    CutGraph,
}

/// A disk-like piece of the input: its own mesh with the input vertex and face of each of its
/// vertices and faces (faces keep their corner order).
#[derive(Clone, Debug)]
pub(crate) struct Chart {
    pub mesh: TriMesh,
    pub vertex_origin: Vec<u32>,
    pub face_origin: Vec<u32>,
}

/// Splits `mesh` into disk charts (see the module documentation).
///
/// Fails with [`RemeshError::Topology`] for a mesh that is not one connected, consistently
/// oriented manifold, or a closed genus-0 surface whose sphere map gives no split into two disks.
pub(crate) fn charts(mesh: &TriMesh) -> Result<(Vec<Chart>, ChartLayout), RemeshError> {
    let topology = Topology::new(mesh)?;
    if !topology.manifold || !topology.consistently_oriented || topology.components != 1 {
        return Err(RemeshError::Topology(format!(
            "remeshing needs one connected, consistently oriented manifold surface; this mesh is {}",
            topology.describe()
        )));
    }
    match (topology.genus, topology.boundary_loop_count()) {
        (Some(0), 1) => Ok((vec![whole(mesh)], ChartLayout::Disk)),
        (Some(0), 0) => Ok((hemispheres(mesh)?, ChartLayout::Hemispheres)),
        (Some(_), _) => Ok((vec![cut(mesh)?], ChartLayout::CutGraph)),
        (None, _) => Err(RemeshError::Topology(format!(
            "remeshing needs an orientable surface; this mesh is {}",
            topology.describe()
        ))),
    }
}

/// Whether `mesh` is one disk: connected manifold, genus 0, one boundary loop.
pub(crate) fn is_disk(mesh: &TriMesh) -> bool {
    Topology::new(mesh).is_ok_and(|t| {
        t.manifold && t.components == 1 && t.genus == Some(0) && t.boundary_loop_count() == 1
    })
}

fn whole(mesh: &TriMesh) -> Chart {
    Chart {
        mesh: mesh.clone(),
        vertex_origin: (0..mesh.vertex_count() as u32).collect(),
        face_origin: (0..mesh.face_count() as u32).collect(),
    }
}

fn cut(mesh: &TriMesh) -> Result<Chart, RemeshError> {
    let (cut, _, _) = cut_to_disk(mesh)?;
    if !is_disk(&cut.mesh) {
        return Err(RemeshError::Topology(
            "the surface cut along its cut graph is not a disk".to_string(),
        ));
    }
    Ok(Chart {
        mesh: cut.mesh,
        vertex_origin: cut.original_vertex,
        face_origin: (0..mesh.face_count() as u32).collect(),
    })
}

/// Quantiles of the area-weighted face coordinate tried as split planes, in order.
const SPLIT_QUANTILES: [f64; 5] = [0.5, 0.45, 0.55, 0.4, 0.6];

fn hemispheres(mesh: &TriMesh) -> Result<Vec<Chart>, RemeshError> {
    let options = SphereOptions {
        refine: SphereRefine::None,
        ..SphereOptions::default()
    };
    let sphere = spherical_conformal_map(mesh, &options)?;
    let areas = face_areas(mesh);
    let neighbours = face_neighbours(mesh);
    for axis in [2, 0, 1] {
        let coordinate: Vec<f64> = mesh
            .triangles()
            .iter()
            .map(|t| {
                t.iter()
                    .map(|&v| sphere.positions[v as usize][axis])
                    .sum::<f64>()
                    / 3.0
            })
            .collect();
        let mut order: Vec<usize> = (0..coordinate.len()).collect();
        order.sort_by(|&a, &b| coordinate[a].total_cmp(&coordinate[b]));
        let total: f64 = areas.iter().sum();
        for q in SPLIT_QUANTILES {
            let mut below = vec![false; coordinate.len()];
            let mut acc = 0.0;
            for &f in &order {
                if acc >= q * total {
                    break;
                }
                below[f] = true;
                acc += areas[f];
            }
            smooth_labels(&mut below, &neighbours);
            let parts: Vec<Vec<usize>> = [true, false]
                .iter()
                .map(|&side| (0..below.len()).filter(|&f| below[f] == side).collect())
                .collect();
            if parts.iter().any(|p| p.is_empty()) {
                continue;
            }
            let charts = parts
                .iter()
                .map(|p| submesh(mesh, p))
                .collect::<Result<Vec<Chart>, RemeshError>>()?;
            if charts.iter().all(|c| is_disk(&c.mesh)) {
                return Ok(charts);
            }
        }
    }
    Err(RemeshError::Topology(
        "no level set of the sphere map splits this closed surface into two disks".to_string(),
    ))
}

/// The faces across each edge of each face (`None` on a boundary), #F by 3.
fn face_neighbours(mesh: &TriMesh) -> Vec<[Option<u32>; 3]> {
    let mut side: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * mesh.face_count());
    for (f, t) in mesh.triangles().iter().enumerate() {
        for c in 0..3 {
            side.insert((t[c], t[(c + 1) % 3]), f as u32);
        }
    }
    mesh.triangles()
        .iter()
        .map(|t| [0, 1, 2].map(|c| side.get(&(t[(c + 1) % 3], t[c])).copied()))
        .collect()
}

/// A few passes of majority voting over the face neighbours, so that single faces cut off by a
/// level set that meanders along an edge join their neighbours.
fn smooth_labels(label: &mut [bool], neighbours: &[[Option<u32>; 3]]) {
    for _ in 0..3 {
        let mut changed = false;
        for f in 0..label.len() {
            let other = neighbours[f]
                .iter()
                .flatten()
                .filter(|&&g| label[g as usize] != label[f])
                .count();
            if other >= 2 {
                label[f] = !label[f];
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

/// The faces `faces` of `mesh` as a mesh of their own.
fn submesh(mesh: &TriMesh, faces: &[usize]) -> Result<Chart, RemeshError> {
    let mut local = vec![u32::MAX; mesh.vertex_count()];
    let mut vertex_origin = Vec::new();
    let mut triangles = Vec::with_capacity(faces.len());
    for &f in faces {
        let t = mesh.triangles()[f].map(|v| {
            if local[v as usize] == u32::MAX {
                local[v as usize] = vertex_origin.len() as u32;
                vertex_origin.push(v);
            }
            local[v as usize]
        });
        triangles.push(t);
    }
    let positions = vertex_origin
        .iter()
        .map(|&v| mesh.position(v as usize))
        .collect();
    Ok(Chart {
        mesh: TriMesh::new(positions, triangles)?,
        vertex_origin,
        face_origin: faces.iter().map(|&f| f as u32).collect(),
    })
}
