//! The embedding of a given network in one call, as `koebe route embed` makes it: the
//! network's triangulated surface (from the positions, or without them from the links alone by
//! the landmark complex of [`NetworkSurface::from_connectivity`]), then its virtual coordinates (the circle-domain map of
//! [`crate::embed`]; Sarkar, Yin, Gao, Luo, Gu, IPSN 2009) or a circle packing of it
//! ([`crate::packing`]), with the table of coordinates and the JSON report.

use crate::embed::{virtual_coordinates, VirtualCoordinates, VirtualOptions};
use crate::error::RouteError;
use crate::maximal::SpherePacking;
use crate::network::Network;
use crate::packing::{
    maximal_packing_embedding, packing_embedding, sphere_packing_embedding, PackingEmbedding,
};
use crate::surface::{LandmarkOptions, Landmarks, NetworkSurface, SurfaceOptions};
use std::time::Instant;

/// How [`embed_network`] places the nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EmbedMethod {
    /// Virtual coordinates: the conformal map onto a circle domain.
    CircleDomain,
    /// A flat circle packing of the surface, its boundary turning evenly
    /// ([`packing_embedding`]; connectivity only).
    CirclePacking,
    /// The maximal packing of the surface in the unit disk, each hole closed by a cone
    /// ([`maximal_packing_embedding`]; connectivity only).
    MaximalPacking,
    /// The Koebe-Andreev-Thurston packing on the sphere of the surface with each hole and the
    /// outer boundary closed by a cone ([`sphere_packing_embedding`]; connectivity only).
    SpherePacking,
}

/// A network's embedding and what it took.
#[derive(Clone, Debug)]
pub struct NetworkEmbedding {
    /// The network's triangulated surface.
    pub surface: NetworkSurface,
    /// For a network without positions, the landmarks whose complex is the surface.
    pub landmarks: Option<Landmarks>,
    /// The virtual coordinates (for [`EmbedMethod::CircleDomain`]).
    pub coordinates: Option<VirtualCoordinates>,
    /// The circle packing (for [`EmbedMethod::CirclePacking`] and
    /// [`EmbedMethod::MaximalPacking`]).
    pub packing: Option<PackingEmbedding>,
    /// The packing on the sphere (for [`EmbedMethod::SpherePacking`]), its circles cut to the
    /// surface's vertices.
    pub sphere: Option<SpherePacking>,
    /// Seconds to build the surface.
    pub triangulation_seconds: f64,
    /// Seconds of the map or the packing.
    pub embedding_seconds: f64,
}

/// Embeds `network` (named `label` in the report) by `method`, a network without positions
/// with the default [`LandmarkOptions`]; see [`embed_network_with`].
pub fn embed_network(
    network: &Network,
    label: &str,
    method: EmbedMethod,
) -> Result<NetworkEmbedding, RouteError> {
    embed_network_with(network, label, method, &LandmarkOptions::default())
}

/// Embeds `network` by `method`: with positions its surface is [`NetworkSurface::build`]'s,
/// without them the landmark complex of [`NetworkSurface::from_connectivity`] with `landmarks`
/// (its vertices are the landmarks).
///
/// Fails as [`NetworkSurface::build`] or [`NetworkSurface::from_connectivity`],
/// [`virtual_coordinates`] and [`packing_embedding`]; `label` names the network in the
/// message of a surface that cannot be built.
pub fn embed_network_with(
    network: &Network,
    label: &str,
    method: EmbedMethod,
    landmarks: &LandmarkOptions,
) -> Result<NetworkEmbedding, RouteError> {
    let start = Instant::now();
    let (surface, landmarks) = match &network.positions {
        Some(positions) => (
            NetworkSurface::build(&network.graph, positions, None, &SurfaceOptions::default())?,
            None,
        ),
        None => {
            let (surface, picked) = NetworkSurface::from_connectivity(&network.graph, landmarks)
                .map_err(|e| match e {
                    RouteError::Surface(reason) => RouteError::Surface(format!(
                        "{label} (an edge list without positions, triangulated by landmarks): {reason}"
                    )),
                    other => other,
                })?;
            (surface, Some(picked))
        }
    };
    let triangulation_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let (mut coordinates, mut packing, mut sphere) = (None, None, None);
    match method {
        EmbedMethod::CircleDomain => {
            coordinates = Some(virtual_coordinates(&surface, &VirtualOptions::default())?)
        }
        EmbedMethod::CirclePacking => packing = Some(packing_embedding(&surface)?),
        EmbedMethod::MaximalPacking => packing = Some(maximal_packing_embedding(&surface)?),
        EmbedMethod::SpherePacking => sphere = Some(sphere_packing_embedding(&surface)?),
    }
    Ok(NetworkEmbedding {
        surface,
        landmarks,
        coordinates,
        packing,
        sphere,
        triangulation_seconds,
        embedding_seconds: start.elapsed().as_secs_f64(),
    })
}

impl NetworkEmbedding {
    /// The table `koebe route embed -o` writes: `node,x,y` per surface node (`node,x,y,radius`
    /// for a packing), nodes by their names in `network`, numbers to 17 significant digits.
    pub fn csv(&self, network: &Network) -> String {
        let name = |v: usize| &network.names[self.surface.node_of_vertex[v] as usize];
        let mut text;
        if let Some(p) = &self.sphere {
            text = String::from("node,x,y,z,radius\n");
            for (v, (c, r)) in p.centers.iter().zip(&p.radii).enumerate() {
                text.push_str(&format!(
                    "{},{:.17e},{:.17e},{:.17e},{:.17e}\n",
                    name(v),
                    c[0],
                    c[1],
                    c[2],
                    r
                ));
            }
        } else if let Some(p) = &self.packing {
            text = String::from("node,x,y,radius\n");
            for (v, (c, r)) in p.centers.iter().zip(&p.radii).enumerate() {
                text.push_str(&format!(
                    "{},{:.17e},{:.17e},{:.17e}\n",
                    name(v),
                    c[0],
                    c[1],
                    r
                ));
            }
        } else {
            text = String::from("node,x,y\n");
            for (v, q) in self
                .coordinates
                .iter()
                .flat_map(|c| c.uv.iter())
                .enumerate()
            {
                text.push_str(&format!("{},{:.17e},{:.17e}\n", name(v), q[0], q[1]));
            }
        }
        text
    }

    /// The JSON report `koebe route embed --report` writes, for `network` named `label`.
    pub fn report(&self, network: &Network, label: &str) -> serde_json::Value {
        let mut report = serde_json::json!({
            "input": label,
            "nodes": network.names.len(),
            "edges": network.graph.edge_count(),
            "surface_nodes": self.surface.vertex_count(),
            "holes": self.surface.holes.len(),
        });
        if let (Some(o), Some(l)) = (report.as_object_mut(), &self.landmarks) {
            o.insert(
                "landmarks".into(),
                serde_json::json!({
                    "count": l.nodes.len(),
                    "delaunay_edges": l.delaunay_edges,
                    "witnessed_triangles": l.witnessed_triangles,
                    "grown_triangles": l.grown_triangles,
                    "filled_cycles": self.surface.filled_holes,
                }),
            );
        }
        let fields = if let Some(p) = &self.sphere {
            serde_json::json!({
                "embedding": "sphere_packing",
                "seconds": { "triangulation": self.triangulation_seconds, "packing": self.embedding_seconds },
                "tangency_residual": p.tangency_residual,
                "centroid_norm": p.centroid_norm,
                "cones": self.surface.holes.len() + 1,
                "iterations": p.iterations,
                "centering_steps": p.centering_steps,
            })
        } else if let Some(p) = &self.packing {
            let kind = if p.boundary_residual.is_some() {
                "maximal_packing"
            } else {
                "circle_packing"
            };
            serde_json::json!({
                "embedding": kind,
                "boundary_residual": p.boundary_residual,
                "seconds": { "triangulation": self.triangulation_seconds, "packing": self.embedding_seconds },
                "tangency_residual": p.tangency_residual,
                "curvature_residual": p.curvature_residual,
                "cones": p.cones,
                "flipped_faces": p.flipped_faces,
                "iterations": p.iterations,
            })
        } else if let Some(c) = &self.coordinates {
            serde_json::json!({
                "embedding": "circle_domain",
                "seconds": { "triangulation": self.triangulation_seconds, "flow": self.embedding_seconds },
                "circularity_max": c.max_circularity,
                "hole_circles": c.hole_circles,
                "flipped_faces": c.flipped_faces,
                "reordered_vertices": c.reordered_vertices,
                "map_iterations": c.iterations,
            })
        } else {
            serde_json::json!({})
        };
        if let (Some(o), serde_json::Value::Object(f)) = (report.as_object_mut(), fields) {
            o.extend(f);
        }
        report
    }
}
