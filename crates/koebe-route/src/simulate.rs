//! A routing study in one call: deploy nodes in a field (or take a given network), build the radio
//! graph, its planar subgraph and its triangulated surface, compute virtual coordinates (and,
//! as a cross-check, the paper's Ricci-flow layout), and route the same sampled packets by
//! every method, with the seconds of each stage.

use crate::deploy::{deploy, Deployment};
use crate::embed::{virtual_coordinates, Circle, VirtualCoordinates, VirtualOptions};
use crate::error::RouteError;
use crate::field::Field;
use crate::links::SurfaceLinks;
use crate::planar::{delaunay_triangles, planar_subgraph, Planarization};
use crate::radio::{radio_graph, Graph, RadioModel};
use crate::reflect::Covering;
use crate::ricci::{ricci_coordinates, RicciCoordinates};
use crate::routing::{
    gpsr_route, method_stats, sample_packets, shortest_hops, GreedyRouter, MethodStats, Packet,
    PlanarRouter, Route,
};
use crate::surface::{NetworkSurface, SurfaceOptions};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Coverage holes a study fills by default ([`SurfaceOptions::fill_cycles_up_to`]): those of
/// up to 30 nodes. In a deployment the field's own holes are kept whatever their size, and
/// the gaps that random placement leaves are artifacts; kept as holes they give the surface
/// corridors one triangle wide, on which the Koebe iteration of sparse networks (about 7
/// links per node, or quasi-unit-disk links) did not converge. A network given without a
/// field keeps [`SurfaceOptions::default`]'s 12, its larger gaps being its holes.
pub const STUDY_FILL_CYCLES: usize = 30;

/// Options of [`simulate`] and [`study_network`]. Defaults in brackets.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyOptions {
    /// Nodes to deploy [1000].
    pub nodes: usize,
    /// Radio range, in field units [1].
    pub radius: f64,
    /// Radio model [unit disk].
    pub model: RadioModel,
    /// Deployment [uniform].
    pub deployment: Deployment,
    /// Seed of the deployment, the quasi-unit-disk links and the packets [1].
    pub seed: u64,
    /// Packets to route, between distinct surface nodes drawn uniformly [1000].
    pub pairs: usize,
    /// Reflection levels of the covering space for `greedy_reflected` [2]: with one level, the
    /// copy through a hole is bounded by the image of the outer circle, which does not
    /// continue, and routes in it crowd along the field's outer edge.
    pub reflections: usize,
    /// Planar subgraph for GPSR [Gabriel].
    pub planarization: Planarization,
    /// Surface construction [coverage holes of up to [`STUDY_FILL_CYCLES`] nodes filled].
    pub surface: SurfaceOptions,
    /// Virtual coordinates.
    pub embedding: VirtualOptions,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            nodes: 1000,
            radius: 1.0,
            model: RadioModel::UnitDisk,
            deployment: Deployment::Uniform,
            seed: 1,
            pairs: 1000,
            reflections: 2,
            planarization: Planarization::Gabriel,
            surface: SurfaceOptions {
                fill_cycles_up_to: STUDY_FILL_CYCLES,
                complete_to_field: true,
                ..SurfaceOptions::default()
            },
            embedding: VirtualOptions::default(),
        }
    }
}

/// The names of the routing methods, in report order.
pub const METHODS: [&str; 4] = ["greedy_true", "gpsr", "greedy_virtual", "greedy_reflected"];

/// One method's routes, statistics and per-node load.
#[derive(Clone, Debug)]
pub struct MethodResult {
    /// One of [`METHODS`].
    pub name: &'static str,
    /// The walk of every packet.
    pub routes: Vec<Route>,
    /// Delivery, stretch, load.
    pub stats: MethodStats,
    /// Packets through each node, #N.
    pub load: Vec<u64>,
    /// Seconds to route all packets.
    pub seconds: f64,
}

/// Seconds of each stage.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct StageSeconds {
    /// Placing the nodes (0 for a given network).
    pub deployment: f64,
    /// The radio graph (0 for a given network).
    pub radio_graph: f64,
    /// Delaunay triangulation, planar subgraph and the surface.
    pub triangulation: f64,
    /// The conformal map onto the circle domain: the virtual coordinates.
    pub flow: f64,
    /// The Ricci flow towards round cycles and its layout, the cross-check ([`crate::ricci`]).
    pub ricci_flow: f64,
    /// Breadth-first shortest paths of the packets.
    pub shortest_paths: f64,
    /// Routing of all packets by all methods.
    pub routing: f64,
}

/// Everything a study made.
#[derive(Clone, Debug)]
pub struct Study {
    /// Node positions, #N.
    pub positions: Vec<[f64; 2]>,
    /// The radio graph.
    pub graph: Graph,
    /// Its planar subgraph.
    pub planar: Graph,
    /// The triangulated surface.
    pub surface: NetworkSurface,
    /// Its virtual coordinates.
    pub coordinates: VirtualCoordinates,
    /// The Ricci-flow layout of the surface, or why it failed.
    pub ricci: Result<RicciCoordinates, RouteError>,
    /// Fraction of the packets greedy forwarding delivers on the Ricci-flow layout.
    pub ricci_delivery_rate: f64,
    /// Virtual position of every node, #N (NaN off the surface).
    pub virtual_positions: Vec<[f64; 2]>,
    /// The edges of the virtual layout's Delaunay triangulation that are not radio links, with
    /// their relay paths ([`SurfaceLinks`]), candidates of greedy on the virtual coordinates.
    pub links: SurfaceLinks,
    /// The covering space of `greedy_reflected` (its copies drawn with
    /// [`Covering::route_in_copies`]).
    pub covering: Covering,
    /// The packets routed.
    pub packets: Vec<Packet>,
    /// Breadth-first hop count of each packet.
    pub shortest: Vec<u32>,
    /// One result per method, in [`METHODS`] order.
    pub methods: Vec<MethodResult>,
    /// Seconds per stage.
    pub seconds: StageSeconds,
}

/// Deploys `options.nodes` nodes in `field` and runs [`study_network`] on their radio graph.
/// Fails as [`deploy`], [`radio_graph`] and [`study_network`].
pub fn simulate(field: &Field, options: &StudyOptions) -> Result<Study, RouteError> {
    let t = Instant::now();
    let positions = deploy(field, options.nodes, options.deployment, options.seed)?;
    let deployment = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let graph = radio_graph(&positions, options.radius, options.model, options.seed)?;
    let radio = t.elapsed().as_secs_f64();
    let mut study = study_network(positions, graph, Some(field), options)?;
    study.seconds.deployment = deployment;
    study.seconds.radio_graph = radio;
    Ok(study)
}

/// The study of a given network: nodes at `positions` (#N) linked by `graph`, in `field` if
/// given. Packets are drawn among the surface's nodes (nodes off the surface have no virtual
/// coordinates and are used by the true-coordinate methods only as relays).
///
/// Fails as [`NetworkSurface::build`] and [`virtual_coordinates`].
pub fn study_network(
    positions: Vec<[f64; 2]>,
    graph: Graph,
    field: Option<&Field>,
    options: &StudyOptions,
) -> Result<Study, RouteError> {
    let mut seconds = StageSeconds::default();
    let t = Instant::now();
    let surface = NetworkSurface::build(&graph, &positions, field, &options.surface)?;
    let triangles = delaunay_triangles(&positions)?;
    let planar = planar_subgraph(&graph, &positions, &triangles, options.planarization);
    seconds.triangulation = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let coordinates = virtual_coordinates(&surface, &options.embedding)?;
    seconds.flow = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let ricci = ricci_coordinates(&surface);
    seconds.ricci_flow = t.elapsed().as_secs_f64();
    let n = graph.node_count();
    let (virtual_positions, usable) = surface.per_node(&coordinates.uv);
    // The reflecting circles: the holes' and, last, the outer one (the unit circle).
    let mut hole_of = vec![u16::MAX; n];
    for (h, cycle) in surface.holes.iter().chain([&surface.outer]).enumerate() {
        for &v in cycle {
            hole_of[surface.node_of_vertex[v as usize] as usize] = h as u16;
        }
    }
    let mut circles = coordinates.hole_circles.clone();
    circles.push(Circle {
        center: [0.0, 0.0],
        radius: 1.0,
    });
    let eligible = surface.surface_nodes();
    let packets = sample_packets(&eligible, options.pairs, options.seed ^ 0x5eed);

    let t = Instant::now();
    let shortest = shortest_hops(&graph, &packets);
    seconds.shortest_paths = t.elapsed().as_secs_f64();

    let router = PlanarRouter::new(&planar, &positions);
    let greedy_true = GreedyRouter::new(&graph, &positions, None);
    let links = SurfaceLinks::new(&surface, &graph, &coordinates.uv);
    let greedy_virtual =
        GreedyRouter::with_links(&graph, &virtual_positions, Some(&usable), &links);
    let covering = Covering::new(circles, hole_of, options.reflections).with_links(links.clone());
    let t = Instant::now();
    let mut methods = Vec::with_capacity(METHODS.len());
    for name in METHODS {
        let start = Instant::now();
        let routes: Vec<Route> = packets
            .par_iter()
            .map(|&p| match name {
                "greedy_true" => greedy_true.route(p),
                "gpsr" => gpsr_route(&graph, &router, &positions, p),
                "greedy_virtual" => greedy_virtual.route(p),
                _ => covering.route(&graph, &virtual_positions, &usable, p),
            })
            .collect();
        let seconds = start.elapsed().as_secs_f64();
        let (stats, load) = method_stats(&routes, &shortest, &positions, n);
        methods.push(MethodResult {
            name,
            routes,
            stats,
            load,
            seconds,
        });
    }
    seconds.routing = t.elapsed().as_secs_f64();
    let ricci_delivery_rate = ricci.as_ref().map_or(0.0, |r| {
        let (points, usable) = surface.per_node(&r.uv);
        let own = SurfaceLinks::new(&surface, &graph, &r.uv);
        let router = GreedyRouter::with_links(&graph, &points, Some(&usable), &own);
        let delivered = packets
            .par_iter()
            .filter(|&&p| router.route(p).delivered)
            .count();
        delivered as f64 / packets.len().max(1) as f64
    });
    Ok(Study {
        positions,
        graph,
        planar,
        surface,
        coordinates,
        ricci,
        ricci_delivery_rate,
        virtual_positions,
        links,
        covering,
        packets,
        shortest,
        methods,
        seconds,
    })
}

/// The JSON report of a study (`koebe route simulate --report`).
#[derive(Clone, Debug, Serialize)]
pub struct StudyReport {
    /// The field's name (its file), when the study was run in one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// The radio model ([`RadioModel::name`]).
    pub model: String,
    /// The seed of the deployment, the links and the packets.
    pub seed: u64,
    /// The radio range.
    pub radius: f64,
    /// Nodes of the network.
    pub nodes: usize,
    /// Radio links.
    pub edges: usize,
    /// Holes of the network's surface (field holes and coverage holes).
    pub holes: usize,
    /// Nodes on the surface (the others have no virtual coordinates).
    pub surface_nodes: usize,
    /// Triangles of the surface.
    pub surface_triangles: usize,
    /// Mean number of neighbours.
    pub mean_degree: f64,
    /// Links of the planar subgraph.
    pub planar_edges: usize,
    /// Packets routed by each method.
    pub pairs: usize,
    /// Reflection levels and copies of the covering space.
    pub reflections: usize,
    /// Seconds per stage.
    pub seconds: StageSeconds,
    /// The largest relative deviation of a hole's vertices from its circle.
    pub circularity_max: f64,
    /// The hole circles in virtual coordinates.
    pub hole_circles: Vec<crate::embed::Circle>,
    /// Annulus steps of Koebe's iteration.
    pub map_iterations: usize,
    /// Triangles flipped in the virtual layout.
    pub flipped_faces: usize,
    /// Hole vertices put back in cycle order on their circle
    /// ([`VirtualCoordinates::reordered_vertices`]).
    pub reordered_vertices: usize,
    /// Coverage holes filled as cycles ([`NetworkSurface::filled_holes`]): 0 on the surface
    /// completed to the field (the study's default), whose gaps are triangulated over from the
    /// start and counted in `fill_triangles`.
    pub filled_holes: usize,
    /// Triangles of the surface with a side that is not a radio link
    /// ([`NetworkSurface::fill_triangles`]): on the surface completed to the field, the
    /// triangles over and beside the coverage gaps; with `--keep-coverage-holes`, those of
    /// the filled holes.
    pub fill_triangles: usize,
    /// Edges of the virtual layout's Delaunay triangulation that are not radio links, crossed
    /// by relay paths ([`SurfaceLinks`]).
    pub relay_links: usize,
    /// The cross-check by Ricci flow towards round cycles ([`crate::ricci`]): `converged`,
    /// `curvature_residual`, `iterations` (Newton steps of all rounds), `target_rounds`,
    /// `circle_gap`, `closing_error`, `circularity_max`, `flipped_faces` and the
    /// `delivery_rate` of greedy forwarding on its layout; or the `error`.
    pub ricci_flow: serde_json::Value,
    /// Per method (`greedy_true`, `gpsr`, `greedy_virtual`, `greedy_reflected`).
    pub methods: serde_json::Map<String, serde_json::Value>,
}

impl Study {
    /// The report of this study run with `options`, in the field named `field` if any: what
    /// `koebe route simulate --report` writes.
    pub fn report(&self, options: &StudyOptions, field: Option<&str>) -> StudyReport {
        let mut methods = serde_json::Map::new();
        for m in &self.methods {
            let mut v = serde_json::to_value(&m.stats).unwrap_or_default();
            if let Some(o) = v.as_object_mut() {
                o.insert("seconds".into(), m.seconds.into());
            }
            methods.insert(m.name.to_string(), v);
        }
        StudyReport {
            field: field.map(str::to_string),
            model: options.model.name(),
            seed: options.seed,
            radius: options.radius,
            nodes: self.graph.node_count(),
            edges: self.graph.edge_count(),
            holes: self.surface.holes.len(),
            surface_nodes: self.surface.vertex_count(),
            surface_triangles: self.surface.mesh.face_count(),
            mean_degree: self.graph.mean_degree(),
            planar_edges: self.planar.edge_count(),
            pairs: self.packets.len(),
            reflections: options.reflections,
            seconds: self.seconds.clone(),
            circularity_max: self.coordinates.max_circularity,
            hole_circles: self.coordinates.hole_circles.clone(),
            map_iterations: self.coordinates.iterations,
            flipped_faces: self.coordinates.flipped_faces,
            reordered_vertices: self.coordinates.reordered_vertices,
            filled_holes: self.surface.filled_holes,
            fill_triangles: self.surface.fill_triangles,
            relay_links: self.links.count(),
            ricci_flow: match &self.ricci {
                Ok(r) => serde_json::json!({
                    "converged": r.converged,
                    "curvature_residual": r.curvature_residual,
                    "iterations": r.iterations,
                    "target_rounds": r.target_rounds,
                    "circle_gap": r.circle_gap,
                    "closing_error": r.closing_error,
                    "circularity_max": r.max_circularity,
                    "flipped_faces": r.flipped_faces,
                    "delivery_rate": self.ricci_delivery_rate,
                }),
                Err(e) => serde_json::json!({ "error": e.to_string() }),
            },
            methods,
        }
    }

    /// The result of method `name`, if it is one of [`METHODS`].
    pub fn method(&self, name: &str) -> Option<&MethodResult> {
        self.methods.iter().find(|m| m.name == name)
    }
}
