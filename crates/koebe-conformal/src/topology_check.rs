//! The topology check every map starts with, so that all maps word a mismatch the same way.

use crate::error::ConformalError;
use koebe_mesh::geometry::face_areas;
use koebe_mesh::surface::check_requirement;
use koebe_mesh::topology::{Topology, TopologyRequirement};
use koebe_mesh::{AsSurface, Surface, TriMesh};
use std::borrow::Cow;

/// The topology gate of every map: checks that `surface` is a connected, consistently oriented
/// manifold with the genus and boundary loops that `need` asks for and no unreferenced vertex,
/// and returns its topology.
///
/// `map` names the map and `needs` says what it needs, for the message, e.g. `"sphere map"` and
/// `"a closed genus-0 surface"`.
///
/// Fails with [`ConformalError::Topology`] ("sphere map needs a closed genus-0 surface; this mesh
/// has genus 1, 0 boundary loops, 1 component: it is a closed genus-1 surface, try `koebe
/// torus`") for the wrong genus, loops or component count, and with
/// [`ConformalError::InvalidVertex`] naming a vertex no face uses.
pub fn require_surface<'s>(
    surface: &'s Surface<'_>,
    need: &TopologyRequirement,
    map: &'static str,
    needs: &'static str,
) -> Result<&'s Topology, ConformalError> {
    let topology = surface.topology();
    if surface.require(need, map).is_err() {
        return Err(ConformalError::wrong_topology(map, needs, topology));
    }
    if topology.isolated_vertices > 0 {
        let mesh = surface.mesh();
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
            reason: "no face uses it (`koebe repair` removes unreferenced vertices)".into(),
        });
    }
    Ok(topology)
}

/// The topology gate on a map's input: the surface (borrowed when the input is one, paired
/// otherwise), checked by [`require_surface`]. An input that cannot be paired (non-manifold,
/// inconsistently oriented) and also lacks the topology the map needs is refused for its topology
/// ([`ConformalError::Topology`], which names the kind of surface); one that has the right counts
/// but cannot be paired is refused with the [`koebe_mesh::MeshError`] naming the offending element.
pub fn gate<'i>(
    input: &'i impl AsSurface,
    need: &TopologyRequirement,
    map: &'static str,
    needs: &'static str,
) -> Result<Cow<'i, Surface<'i>>, ConformalError> {
    match input.as_surface() {
        Ok(surface) => {
            require_surface(&surface, need, map, needs)?;
            Ok(surface)
        }
        Err(pairing) => {
            let topology = Topology::new(input.mesh())?;
            if check_requirement(&topology, need, map).is_err() {
                return Err(ConformalError::wrong_topology(map, needs, &topology));
            }
            Err(pairing.into())
        }
    }
}

/// [`require_surface`] for a mesh that is not yet a [`Surface`]: pairs it (failing with the
/// [`koebe_mesh::MeshError`] that names the non-manifold edge or vertex, or the pair of
/// inconsistently oriented faces) and checks it.
pub fn require_topology(
    mesh: &TriMesh,
    need: &TopologyRequirement,
    map: &'static str,
    needs: &'static str,
) -> Result<Topology, ConformalError> {
    let surface = Surface::new(mesh)?;
    require_surface(&surface, need, map, needs).cloned()
}

/// What the maps of a planar domain with holes need (circle domain, slit maps).
pub(crate) const PLANAR_DOMAIN: &str =
    "a connected orientable manifold of genus 0 with at least 2 boundary loops";

/// The gate of the maps of a planar domain with holes (circle domain, slit maps): a connected
/// orientable genus-0 surface with at least 2 boundary loops ([`require_topology`]) whose
/// geometry passes [`check_geometry`]. `map` names the map in the message.
pub(crate) fn require_planar_domain(
    mesh: &TriMesh,
    map: &'static str,
) -> Result<Topology, ConformalError> {
    let topology = require_topology(
        mesh,
        &TopologyRequirement::planar_domain(2),
        map,
        PLANAR_DOMAIN,
    )?;
    check_geometry(mesh)?;
    Ok(topology)
}

/// The outer boundary loop of a planar domain: `requested` when it is a loop of `topology`,
/// else the longest loop (the first of equally long ones). Fails with
/// [`ConformalError::InvalidArgument`] for a requested loop the mesh does not have.
pub(crate) fn outer_loop(
    mesh: &TriMesh,
    topology: &Topology,
    requested: Option<usize>,
) -> Result<usize, ConformalError> {
    let n = topology.boundary_loops.len();
    match requested {
        Some(k) if k < n => Ok(k),
        Some(k) => Err(ConformalError::InvalidArgument(format!(
            "outer loop {k} does not exist: the mesh has {n} boundary loops"
        ))),
        None => {
            let lengths = topology.boundary_loop_lengths(mesh.positions())?;
            Ok((0..n).fold(
                0,
                |best, k| if lengths[k] > lengths[best] { k } else { best },
            ))
        }
    }
}

/// Checks that every coordinate is finite; fails with [`ConformalError::NonFiniteVertex`] naming
/// the first vertex with a coordinate that is not.
pub fn check_finite_positions(mesh: &TriMesh) -> Result<(), ConformalError> {
    match mesh
        .positions()
        .iter()
        .position(|p| !p.iter().all(|x| x.is_finite()))
    {
        Some(vertex) => Err(ConformalError::NonFiniteVertex { vertex }),
        None => Ok(()),
    }
}

/// Checks that every coordinate is finite and no face has zero area (cotangent weights need both).
///
/// Fails with [`ConformalError::NonFiniteVertex`] or [`ConformalError::DegenerateFace`] naming the
/// first offender.
pub fn check_geometry(mesh: &TriMesh) -> Result<(), ConformalError> {
    check_finite_positions(mesh)?;
    if let Some(face) = face_areas(mesh)
        .iter()
        .position(|&a| a.is_nan() || a <= 0.0)
    {
        return Err(ConformalError::DegenerateFace { face });
    }
    Ok(())
}
