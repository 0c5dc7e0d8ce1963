//! Sensor-network routing for Koebe (layer 3; DESIGN section 4, "Routing"): deployments in a
//! field with holes, unit-disk and quasi-unit-disk radio graphs, the network's triangulated
//! surface, virtual coordinates by Ricci flow to a circle domain (Sarkar, Yin, Gao, Luo, Gu,
//! "Greedy routing with guaranteed delivery using Ricci flows", IPSN 2009), greedy and face
//! routing, load, and reflections through the hole circles (Sarkar, Zeng, Gao, Gu, "Covering
//! space for in-network sensor data storage", IPSN 2010).
//!
//! | module | does |
//! |---|---|
//! | [`field`] | the field polygon with holes (text format, GeoJSON), validated with `geo` |
//! | [`deploy`] | uniform and perturbed-grid deployments, seeded |
//! | [`radio`] | unit-disk and quasi-unit-disk graphs on a cell grid; the [`Graph`] type |
//! | [`network`] | networks read from CSV (positions and links, or links alone) |
//! | [`network_embedding`] | a given network embedded in one call (`koebe route embed`) |
//! | [`planar`] | Delaunay triangulation of the nodes, Gabriel and relative neighbourhood graphs |
//! | [`surface`] | the network's triangulated surface: a manifold disk with holes, its cycles; from links alone, the landmark complex |
//! | [`links`] | the surface's edges that are not radio links, carried by relay paths |
//! | [`embed`] | virtual coordinates: the conformal map onto a circle domain |
//! | [`packing`] | connectivity-only embedding: a circle packing of the network's surface |
//! | [`maximal`] | the maximal packing in the unit disk and the Koebe-Andreev-Thurston packing on the sphere |
//! | [`routing`] | greedy and GPSR routing, shortest paths, stretch and load |
//! | [`ricci`] | virtual coordinates by Ricci flow (the paper's targets, or round cycles: a circle domain), the cross-check of the circle-domain map |
//! | [`reflect`] | greedy routing in the covering space of reflections through the hole circles |
//! | [`simulate`] | a whole study in one call: deployment to per-method statistics |

pub mod deploy;
pub mod embed;
pub mod error;
pub mod field;
pub mod links;
pub mod maximal;
pub mod network;
pub mod network_embedding;
pub mod packing;
pub mod planar;
pub mod radio;
pub mod reflect;
pub mod ricci;
pub mod routing;
pub mod simulate;
pub mod surface;

pub use deploy::{deploy, Deployment};
pub use embed::{virtual_coordinates, Circle, VirtualCoordinates, VirtualOptions};
pub use error::RouteError;
pub use field::Field;
pub use links::SurfaceLinks;
pub use maximal::{maximal_packing, sphere_packing, DiskPacking, SpherePacking};
pub use network::Network;
pub use network_embedding::{embed_network, embed_network_with, EmbedMethod, NetworkEmbedding};
pub use packing::{
    circle_packing, maximal_packing_embedding, packing_embedding, sphere_packing_embedding,
    PackingEmbedding,
};
pub use planar::{planar_subgraph, Planarization};
pub use radio::{radio_graph, Graph, RadioModel};
pub use reflect::Covering;
pub use ricci::{ricci_coordinates, ricci_coordinates_with, RicciCoordinates, RicciTargets};
pub use routing::{gpsr_route, greedy_route, GreedyRouter, Packet, PlanarRouter, Route};
pub use simulate::{
    simulate, study_network, Study, StudyOptions, StudyReport, METHODS, STUDY_FILL_CYCLES,
};
pub use surface::{LandmarkOptions, Landmarks, NetworkSurface, SurfaceOptions};
