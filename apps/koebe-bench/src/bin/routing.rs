//! `routing`: the stages of a sensor-network routing study from 1k to 100k nodes.
//!
//! Per size `N`: `N` nodes on a perturbed grid (jitter 0.4) in a square field with a concave
//! lake and a rectangular building, unit-disk links of a range that gives about 20 neighbours;
//! then the network's triangulated surface (Delaunay triangles with three links, made a manifold
//! disk with holes), the virtual coordinates (the circle-domain map), the relay links of the
//! layout's Delaunay edges that are not radio links, and the routing of
//! `--pairs` packets by greedy forwarding on them; separately, the circle packings of the same
//! surface (holes closed by cones): the flat one, the maximal one in the unit disk and the one
//! on the sphere; and the network's links alone (positions withheld) triangulated by landmarks,
//! embedded, and routed between landmarks. Prints one CSV row per size (or JSON with
//! `--json`), best of `--repeat` runs per stage.

use anyhow::Result;
use clap::Parser;
use koebe_route::routing::sample_packets;
use koebe_route::{
    deploy, maximal_packing_embedding, packing_embedding, radio_graph, sphere_packing_embedding,
    virtual_coordinates, Deployment, Field, Graph, GreedyRouter, LandmarkOptions, NetworkSurface,
    RadioModel, StudyOptions, SurfaceLinks, VirtualOptions,
};
use rayon::prelude::*;
use std::time::Instant;

#[derive(Parser)]
#[command(
    about = "Triangulation, virtual coordinates, greedy routing and circle packing of sensor networks"
)]
struct Args {
    /// Network sizes (nodes).
    #[arg(long, value_delimiter = ',', default_values_t = vec![1000usize, 10000, 30000, 100000])]
    sizes: Vec<usize>,
    /// Packets routed per size.
    #[arg(long, default_value_t = 10000)]
    pairs: usize,
    /// Runs per stage (the best is kept).
    #[arg(long, default_value_t = 3)]
    repeat: usize,
    /// Print JSON instead of CSV.
    #[arg(long)]
    json: bool,
}

fn best<T>(repeat: usize, mut f: impl FnMut() -> Result<T>) -> Result<(T, f64)> {
    let mut out = None;
    let mut seconds = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        let value = f()?;
        seconds = seconds.min(t.elapsed().as_secs_f64());
        out = Some(value);
    }
    Ok((out.expect("at least one run"), seconds))
}

fn main() -> Result<()> {
    let args = Args::parse();
    let mut rows = Vec::new();
    if !args.json {
        println!("nodes,links,surface_nodes,triangles,holes,triangulation_s,flow_s,links_s,embed_s,route_s,delivery,packing_s,packing_tangency,maximal_s,maximal_tangency,sphere_s,sphere_tangency,landmarks,landmark_holes,landmark_s,landmark_embed_s,landmark_delivery");
    }
    for &n in &args.sizes {
        // About one node per unit area and a range of 2.5: about 20 neighbours.
        let side = (n as f64 / 1.1 / 0.85).sqrt();
        let field = Field::lake_and_building(side)?;
        let positions = deploy(&field, n, Deployment::PerturbedGrid { jitter: 0.4 }, 1)?;
        let graph = radio_graph(&positions, 2.5, RadioModel::UnitDisk, 1)?;
        let (surface, triangulation) = best(args.repeat, || {
            Ok(NetworkSurface::build(
                &graph,
                &positions,
                Some(&field),
                &StudyOptions::default().surface,
            )?)
        })?;
        let (coords, flow) = best(args.repeat, || {
            Ok(virtual_coordinates(&surface, &VirtualOptions::default())?)
        })?;
        let (links, links_s) = best(args.repeat, || {
            Ok(SurfaceLinks::new(&surface, &graph, &coords.uv))
        })?;
        let (virt, usable) = surface.per_node(&coords.uv);
        let eligible = surface.surface_nodes();
        let packets = sample_packets(&eligible, args.pairs, 7);
        let router = GreedyRouter::with_links(&graph, &virt, Some(&usable), &links);
        let (delivered, route) = best(args.repeat, || {
            Ok(packets
                .par_iter()
                .filter(|&&p| router.route(p).delivered)
                .count())
        })?;
        let (packing, packing_s) = best(args.repeat, || Ok(packing_embedding(&surface)?))?;
        let (maximal, maximal_s) = best(args.repeat, || Ok(maximal_packing_embedding(&surface)?))?;
        let (sphere, sphere_s) = best(args.repeat, || Ok(sphere_packing_embedding(&surface)?))?;
        let delivery = delivered as f64 / packets.len().max(1) as f64;
        let landmark = landmark_row(&graph, args.pairs, args.repeat)?;
        let row = serde_json::json!({
            "nodes": n,
            "links": graph.edge_count(),
            "surface_nodes": surface.vertex_count(),
            "triangles": surface.mesh.face_count(),
            "holes": surface.holes.len(),
            "triangulation_s": triangulation,
            "flow_s": flow,
            "links_s": links_s,
            "relay_links": links.count(),
            "embed_s": triangulation + flow + links_s,
            "route_s": route,
            "packets": packets.len(),
            "delivery": delivery,
            "circularity": coords.max_circularity,
            "packing_s": packing_s,
            "packing_tangency": packing.tangency_residual,
            "maximal_s": maximal_s,
            "maximal_tangency": maximal.tangency_residual,
            "maximal_boundary": maximal.boundary_residual,
            "sphere_s": sphere_s,
            "sphere_tangency": sphere.tangency_residual,
            "landmarks": landmark.landmarks,
            "landmark_holes": landmark.holes,
            "landmark_s": landmark.triangulation_s,
            "landmark_embed_s": landmark.embed_s,
            "landmark_delivery": landmark.delivery,
        });
        if args.json {
            rows.push(row);
        } else {
            println!(
                "{n},{},{},{},{},{triangulation:.4},{flow:.4},{links_s:.4},{:.4},{route:.4},{delivery},{packing_s:.4},{:.2e},{maximal_s:.4},{:.2e},{sphere_s:.4},{:.2e},{},{},{:.4},{:.4},{}",
                graph.edge_count(),
                surface.vertex_count(),
                surface.mesh.face_count(),
                surface.holes.len(),
                triangulation + flow + links_s,
                packing.tangency_residual,
                maximal.tangency_residual,
                sphere.tangency_residual,
                landmark.landmarks,
                landmark.holes,
                landmark.triangulation_s,
                landmark.embed_s,
                landmark.delivery,
            );
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    }
    Ok(())
}

/// The stages of a network given by its links alone.
struct LandmarkRow {
    landmarks: usize,
    holes: usize,
    /// The landmark surface.
    triangulation_s: f64,
    /// The landmark surface, its virtual coordinates and relay links.
    embed_s: f64,
    /// Greedy delivery of `pairs` packets between landmarks.
    delivery: f64,
}

/// Triangulates `graph` by landmarks (its positions withheld), embeds it and routes `pairs`
/// packets between landmarks, best of `repeat` runs per stage.
fn landmark_row(graph: &Graph, pairs: usize, repeat: usize) -> Result<LandmarkRow> {
    let ((surface, landmarks), triangulation_s) = best(repeat, || {
        Ok(NetworkSurface::from_connectivity(
            graph,
            &LandmarkOptions::default(),
        )?)
    })?;
    let ((coords, links), flow_s) = best(repeat, || {
        let coords = virtual_coordinates(&surface, &VirtualOptions::default())?;
        let links = SurfaceLinks::new(&surface, graph, &coords.uv);
        Ok((coords, links))
    })?;
    let (virt, usable) = surface.per_node(&coords.uv);
    let router = GreedyRouter::with_links(graph, &virt, Some(&usable), &links);
    let packets = sample_packets(&surface.surface_nodes(), pairs, 7);
    let delivered = packets
        .par_iter()
        .filter(|&&p| router.route(p).delivered)
        .count();
    Ok(LandmarkRow {
        landmarks: landmarks.nodes.len(),
        holes: surface.holes.len(),
        triangulation_s,
        embed_s: triangulation_s + flow_s,
        delivery: delivered as f64 / packets.len().max(1) as f64,
    })
}
