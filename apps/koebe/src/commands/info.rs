//! `koebe info MESH [--json]`: topology, geometry and every validation finding.

use crate::output::load;
use anyhow::Result;
use koebe_mesh::validate::topology_and_problems;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Mesh file (OBJ, OFF, PLY, STL, GIfTI, FreeSurfer; `.gz` allowed).
    mesh: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let loaded = load(&args.mesh)?;
    let mesh = &loaded.mesh;
    // One pairing of the sides serves both the topology and the validation.
    let (topology, problems) = topology_and_problems(mesh, loaded.face_lines.as_deref())?;
    // Counts are of the file's faces: fan triangulation of polygons adds one triangle and one
    // interior diagonal per extra corner, which cancel in the Euler characteristic.
    let added_triangles = topology.faces.saturating_sub(loaded.source_faces);
    let faces = loaded.source_faces;
    let edges = topology.edges.saturating_sub(added_triangles);
    let loop_lengths = topology
        .boundary_loop_lengths(mesh.positions())
        .unwrap_or_default();
    if args.json {
        let mut value = json!({
            "vertices": topology.vertices,
            "faces": faces,
            "edges": edges,
            "boundary_loops": topology.boundary_loop_count(),
            "components": topology.components,
            "euler_characteristic": topology.euler_characteristic,
            "genus": topology.total_genus,
            "orientable": topology.orientable,
            "manifold": topology.manifold,
            "problems": problems
                .iter()
                .map(|p| json!({"kind": p.kind.as_str(), "message": p.message}))
                .collect::<Vec<_>>(),
        });
        // Several components: each one's own counts beside the sums above.
        if topology.components > 1 {
            value["component_topology"] = topology
                .component_topology
                .iter()
                .map(|c| {
                    json!({
                        "vertices": c.vertices,
                        "faces": c.faces,
                        "boundary_loops": c.boundary_loops,
                        "euler_characteristic": c.euler_characteristic,
                        "genus": c.genus,
                    })
                })
                .collect();
        }
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!("{}", args.mesh.display());
    println!("  vertices             {}", topology.vertices);
    println!("  faces                {faces}");
    if loaded.polygons_triangulated > 0 {
        println!(
            "                       ({} polygons fan-triangulated: {} triangles)",
            loaded.polygons_triangulated, topology.faces
        );
    }
    if loaded.welded_vertices > 0 {
        println!(
            "                       ({} coincident vertices welded on reading)",
            loaded.welded_vertices
        );
    }
    println!("  edges                {edges}");
    println!("  boundary loops       {}", topology.boundary_loop_count());
    for (i, (lp, len)) in topology
        .boundary_loops
        .iter()
        .zip(loop_lengths.iter())
        .enumerate()
    {
        println!("    loop {i}: {} vertices, length {len:.6}", lp.len());
    }
    println!("  components           {}", topology.components);
    println!("  Euler characteristic {}", topology.euler_characteristic);
    match topology.total_genus {
        Some(g) if topology.components > 1 => {
            println!("  genus                {g} (sum over the components)")
        }
        Some(g) => println!("  genus                {g}"),
        None => println!("  genus                undefined (needs an orientable manifold)"),
    }
    if topology.components > 1 {
        for (i, c) in topology.component_topology.iter().enumerate() {
            let genus = c.genus.map_or("undefined".to_string(), |g| g.to_string());
            println!(
                "    component {i}: {} faces, {} boundary loops, Euler characteristic {}, genus {genus}",
                c.faces, c.boundary_loops, c.euler_characteristic
            );
        }
    }
    println!("  orientable           {}", yes_no(topology.orientable));
    println!("  manifold             {}", yes_no(topology.manifold));
    if problems.is_empty() {
        println!("  problems             none");
    } else {
        println!("  problems             {}", problems.len());
        for p in &problems {
            println!("    [{}] {}", p.kind.as_str(), p.message);
        }
    }
    Ok(())
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}
