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
//!
//! A chart mapped onto the unit disk has its chords split first: an interior edge with both ends
//! on the boundary (the third edge of an ear, a boundary face with two boundary edges) is split at
//! its midpoint ([`koebe_conformal::sides::split_dividing_edges`]). The circle puts all three
//! corners of a face cut off by a chord on the circle, a sliver as thin as the arc between them is
//! short (an arc of `s` radians leaves a height of about `s^2 / 8` under a chord of `s`), so the
//! map squashes it by about `8 / s` in one direction, and output faces laid out in it lift to
//! needles: on the cfwen face (1,180 vertices, ragged boundary) remeshed to 5,000 vertices,
//! angles of 1.2 degrees and 12 faces turned over, next to a spike whose tip the map squashed a
//! million times. Split, each such face has an interior corner to stand on.

use crate::error::RemeshError;
use koebe_conformal::sides::split_dividing_edges_traced;
use koebe_conformal::sphere::{spherical_conformal_map, SphereOptions, SphereRefine};
use koebe_discrete::homology::cut_to_disk;
use koebe_discrete::locate::PointLocation;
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

/// A disk-like piece of the input: its own mesh with the input vertex of each of its first
/// vertices and the input face holding each of its faces. Faces keep their corner order unless
/// the chart's chords were split (module documentation), which adds vertices at edge midpoints.
#[derive(Clone, Debug)]
pub(crate) struct Chart {
    pub mesh: TriMesh,
    /// The input vertex of each chart vertex that copies one (the first `vertex_origin.len()`).
    pub vertex_origin: Vec<u32>,
    /// The chart vertices after those: each the midpoint of two of the copied chart vertices.
    pub midpoints: Vec<[u32; 2]>,
    pub face_origin: Vec<u32>,
    /// Per chart face, the barycentric weights of its corners in its input face; `None` when
    /// every chart face is its input face with the same corners.
    corner_weights: Option<Vec<[[f64; 3]; 3]>>,
}

impl Chart {
    /// A chart whose faces are input faces `face_origin`, corners in order.
    fn new(mesh: TriMesh, vertex_origin: Vec<u32>, face_origin: Vec<u32>) -> Self {
        Self {
            mesh,
            vertex_origin,
            midpoints: Vec::new(),
            face_origin,
            corner_weights: None,
        }
    }

    /// A location in the chart (face of its mesh, barycentric weights) as a location in the input.
    pub fn input_location(&self, l: &PointLocation) -> PointLocation {
        let face = self.face_origin[l.face as usize];
        let Some(weights) = &self.corner_weights else {
            return PointLocation {
                face,
                barycentric: l.barycentric,
            };
        };
        let w = &weights[l.face as usize];
        let barycentric =
            [0, 1, 2].map(|k| (0..3).map(|c| l.barycentric[c] * w[c][k]).sum::<f64>());
        PointLocation { face, barycentric }
    }

    /// Per-vertex values of the input (`values[v]` at input vertex `v`) at every chart vertex,
    /// the mean of its two ends at a midpoint.
    pub fn vertex_values(&self, values: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = self
            .vertex_origin
            .iter()
            .map(|&v| values[v as usize])
            .collect();
        for [a, b] in &self.midpoints {
            out.push(0.5 * (out[*a as usize] + out[*b as usize]));
        }
        out
    }

    /// This chart with its chords split (module documentation).
    ///
    /// Fails with [`RemeshError::Topology`] if a split face does not lie in an input face (it
    /// always does: the split edges are edges of the faces they cut).
    fn with_chords_split(self) -> Result<Self, RemeshError> {
        debug_assert!(self.midpoints.is_empty() && self.corner_weights.is_none());
        let loops = Topology::new(&self.mesh)?.boundary_loops;
        let Some(split) = split_dividing_edges_traced(&self.mesh, &loops)? else {
            return Ok(self);
        };
        let n = self.mesh.vertex_count() as u32;
        let chart_faces = self.mesh.triangles();
        let corner_weights = split
            .mesh
            .triangles()
            .iter()
            .zip(&split.face_origin)
            .map(|(t, &f)| {
                let whole = chart_faces[f as usize];
                let at = |v: u32| whole.iter().position(|&w| w == v);
                let mut weights = [[0.0; 3]; 3];
                for (c, &v) in t.iter().enumerate() {
                    let parts = if v < n {
                        vec![(v, 1.0)]
                    } else {
                        split.ends[(v - n) as usize].map(|e| (e, 0.5)).to_vec()
                    };
                    for (e, w) in parts {
                        let k = at(e).ok_or_else(|| {
                            RemeshError::Topology(format!(
                                "a face of the chart with its chords split does not lie in chart \
                                 face {f}"
                            ))
                        })?;
                        weights[c][k] += w;
                    }
                }
                Ok(weights)
            })
            .collect::<Result<Vec<_>, RemeshError>>()?;
        Ok(Self {
            face_origin: split
                .face_origin
                .iter()
                .map(|&f| self.face_origin[f as usize])
                .collect(),
            mesh: split.mesh,
            vertex_origin: self.vertex_origin,
            midpoints: split.ends,
            corner_weights: Some(corner_weights),
        })
    }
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
        (Some(0), 1) => Ok((vec![whole(mesh).with_chords_split()?], ChartLayout::Disk)),
        (Some(0), 0) => Ok((
            hemispheres(mesh)?
                .into_iter()
                .map(Chart::with_chords_split)
                .collect::<Result<_, _>>()?,
            ChartLayout::Hemispheres,
        )),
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
    Chart::new(
        mesh.clone(),
        (0..mesh.vertex_count() as u32).collect(),
        (0..mesh.face_count() as u32).collect(),
    )
}

fn cut(mesh: &TriMesh) -> Result<Chart, RemeshError> {
    let (cut, _, _) = cut_to_disk(mesh)?;
    if !is_disk(&cut.mesh) {
        return Err(RemeshError::Topology(
            "the surface cut along its cut graph is not a disk".to_string(),
        ));
    }
    Ok(Chart::new(
        cut.mesh,
        cut.original_vertex,
        (0..mesh.face_count() as u32).collect(),
    ))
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
    Ok(Chart::new(
        TriMesh::new(positions, triangles)?,
        vertex_origin,
        faces.iter().map(|&f| f as u32).collect(),
    ))
}
