//! The topology check every map starts with, so that all maps word a mismatch the same way.

use crate::error::ConformalError;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::geometry::face_areas;
use koebe_mesh::topology::{require, Topology, TopologyRequirement};
use koebe_mesh::TriMesh;

/// Checks that `mesh` is a connected, consistently oriented manifold with the genus and boundary
/// loops that `need` asks for and no unreferenced vertex, and returns its topology.
///
/// `map` names the map and `needs` says what it needs, for the message, e.g. `"sphere map"` and
/// `"a closed genus-0 surface"`.
///
/// Fails with the [`koebe_mesh::MeshError`] that names the non-manifold edge or vertex, or the pair of
/// inconsistently oriented faces; with [`ConformalError::Topology`] ("sphere map needs a closed
/// genus-0 surface; this mesh has genus 1, 0 boundary loops, 1 component") for the wrong genus,
/// loops or component count; and with [`ConformalError::InvalidVertex`] naming a vertex no face uses.
pub fn require_topology(
    mesh: &TriMesh,
    need: &TopologyRequirement,
    map: &'static str,
    needs: &'static str,
) -> Result<Topology, ConformalError> {
    let halfedges = HalfedgeMesh::new(mesh)?;
    let topology = Topology::from_halfedges(&halfedges);
    if require(&topology, need, map).is_err() {
        return Err(ConformalError::Topology {
            map,
            needs,
            found: topology.describe(),
        });
    }
    if topology.isolated_vertices > 0 {
        let mut used = vec![false; mesh.vertex_count()];
        for t in mesh.triangles() {
            for &v in t {
                used[v as usize] = true;
            }
        }
        let vertex = used.iter().position(|&u| !u).unwrap_or(0);
        return Err(ConformalError::InvalidVertex {
            vertex,
            role: "a vertex of the map",
            reason: "no face uses it (remove unreferenced vertices first)".into(),
        });
    }
    Ok(topology)
}

/// Checks that every coordinate is finite and no face has zero area (cotangent weights need both).
///
/// Fails with [`ConformalError::NonFiniteVertex`] or [`ConformalError::DegenerateFace`] naming the
/// first offender.
pub fn check_geometry(mesh: &TriMesh) -> Result<(), ConformalError> {
    if let Some(vertex) = mesh
        .positions()
        .iter()
        .position(|p| !p.iter().all(|x| x.is_finite()))
    {
        return Err(ConformalError::NonFiniteVertex { vertex });
    }
    if let Some(face) = face_areas(mesh)
        .iter()
        .position(|&a| a.is_nan() || a <= 0.0)
    {
        return Err(ConformalError::DegenerateFace { face });
    }
    Ok(())
}
