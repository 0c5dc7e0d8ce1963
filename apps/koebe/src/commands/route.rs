//! `koebe route simulate FIELD ...`: a sensor-network routing study in a field with holes (greedy
//! on true positions, GPSR, greedy on virtual coordinates, greedy through reflections), and
//! `koebe route embed NETWORK.csv -o COORDS.csv`: virtual coordinates (or a circle packing) of a
//! given network, with positions or as an edge list alone (triangulated by landmarks).

use crate::output::{create_parent, ensure_not_input, read_text, write_json};
use anyhow::{bail, Context, Result};
use koebe_route::{
    embed_network_with, simulate, Deployment, EmbedMethod, Field, LandmarkOptions, Network,
    RadioModel, StudyOptions, SurfaceOptions, STUDY_FILL_CYCLES,
};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: RouteCommand,
}

#[derive(clap::Subcommand)]
enum RouteCommand {
    /// Deploy nodes in a field with holes, build the radio graph and its triangulated surface,
    /// compute virtual coordinates (the circle-domain map) and route the same packets by greedy
    /// on true positions, GPSR, greedy on virtual coordinates and greedy through reflections.
    Simulate(SimulateArgs),
    /// Virtual coordinates of a network given as CSV (`NAME,X,Y` node records and `A,B` links,
    /// or `A,B` links alone): the circle-domain map of its triangulated surface, or with
    /// `--packing` a circle packing. Without positions the surface is the landmark complex of
    /// the links and its nodes are the landmarks.
    Embed(EmbedArgs),
}

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The field: GeoJSON (a Polygon with holes, or a Feature or FeatureCollection holding one)
    /// or the text format (`outer` then `X Y` lines, each `hole` then its `X Y` lines).
    field: PathBuf,
    /// Nodes to deploy.
    #[arg(long, default_value_t = 1000)]
    nodes: usize,
    /// Radio range, in field units.
    #[arg(long, default_value_t = 1.0)]
    radius: f64,
    /// Radio model: `udg` (unit disk) or `quasi:ALPHA:P` (a link up to ALPHA R always, one
    /// between ALPHA R and R with probability P).
    #[arg(long, default_value = "udg")]
    model: String,
    /// Deployment: `uniform` or `grid:JITTER` (a perturbed grid, JITTER in [0, 0.5] of the
    /// spacing).
    #[arg(long, default_value = "uniform")]
    deployment: String,
    /// Seed of the deployment, the quasi-unit-disk links and the packets.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Packets to route (source and target drawn uniformly among the surface's nodes).
    #[arg(long, default_value_t = 1000)]
    pairs: usize,
    /// Reflection levels of the covering space used by `greedy_reflected` (through the hole
    /// circles and the outer circle).
    #[arg(long, default_value_t = 2)]
    reflections: usize,
    /// Keep the coverage gaps (gaps among the nodes, not holes of the field) of more than
    /// `--fill-cycles` nodes as holes of the surface. By default the surface is the Delaunay
    /// triangulation of the nodes in the field, linked or not, and only the field's holes are
    /// holes; greedy crosses the gaps by relay paths.
    #[arg(long)]
    keep_coverage_holes: bool,
    /// With `--keep-coverage-holes`: gaps whose boundary cycle has at most this many nodes are
    /// still filled with the Delaunay triangles inside them. 0 keeps every gap; the field's own
    /// holes are always kept.
    #[arg(long, default_value_t = STUDY_FILL_CYCLES)]
    fill_cycles: usize,
    /// JSON report: `nodes`, `edges`, `holes`, `seconds` per stage, and per method
    /// (`greedy_true`, `gpsr`, `greedy_virtual`, `greedy_reflected`) `delivery_rate`,
    /// `stretch_mean`, `stretch_max`, `load_max`, `load_mean`.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Picture: the field with the network, its holes and sample routes, the virtual
    /// coordinates with the hole circles and the same routes, and the load of greedy on
    /// virtual coordinates without and with reflections as heat maps.
    #[arg(long)]
    png: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct EmbedArgs {
    /// The network: `NAME,X,Y` node records and `A,B` link records (a header line is allowed),
    /// or link records alone.
    network: PathBuf,
    /// Output CSV: `node,x,y` per node on the surface (with `--packing`, `node,x,y,radius`).
    #[arg(short, long)]
    output: PathBuf,
    /// Embed by a circle packing of the network's triangulation instead of the circle-domain
    /// map, connectivity only (the positions are used to triangulate, not to place; each hole
    /// is closed by a cone): `flat` (the default) is the Euclidean packing whose boundary turns
    /// evenly, scaled into the unit disk; `maximal` the maximal packing in the unit disk, the
    /// outer circles touching the unit circle; `sphere` the Koebe-Andreev-Thurston packing on
    /// the sphere (the outer boundary closed by a cone too), Mobius-centred, written as
    /// `node,x,y,z,radius` with angular radii.
    #[arg(long, num_args = 0..=1, default_missing_value = "flat", value_parser = ["flat", "maximal", "sphere"])]
    packing: Option<String>,
    /// For an edge list without positions: the least number of hops between two landmarks
    /// (at least 2). The landmarks are the nodes of the surface; a hole of the network is kept
    /// when more than four landmark cells ring it.
    #[arg(long, default_value_t = LandmarkOptions::default().spacing)]
    landmark_spacing: u32,
    /// JSON report of the embedding.
    #[arg(long)]
    report: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        RouteCommand::Simulate(a) => run_simulate(a),
        RouteCommand::Embed(a) => run_embed(a),
    }
}

fn run_simulate(args: &SimulateArgs) -> Result<()> {
    for out in args.report.iter().chain(args.png.iter()) {
        ensure_not_input(out, &[&args.field])?;
    }
    if !(args.radius.is_finite() && args.radius > 0.0) {
        bail!("--radius must be a positive number, not {}", args.radius);
    }
    let label = args.field.display().to_string();
    let field = Field::parse(&read_text(&args.field)?, &label)?;
    let options = StudyOptions {
        nodes: args.nodes,
        radius: args.radius,
        model: RadioModel::parse(&args.model)?,
        deployment: Deployment::parse(&args.deployment)?,
        seed: args.seed,
        pairs: args.pairs,
        reflections: args.reflections,
        surface: SurfaceOptions {
            fill_cycles_up_to: args.fill_cycles,
            complete_to_field: !args.keep_coverage_holes,
            ..SurfaceOptions::default()
        },
        ..StudyOptions::default()
    };
    let study = simulate(&field, &options).with_context(|| format!("routing study in {label}"))?;
    let name = args
        .field
        .file_name()
        .map_or(label.clone(), |n| n.to_string_lossy().into_owned());
    let report = study.report(&options, Some(&label));
    println!(
        "routing study in {label}: {} nodes, {} links (mean degree {:.1}), {} holes, {} packets",
        report.nodes, report.edges, report.mean_degree, report.holes, report.pairs
    );
    let s = &report.seconds;
    println!(
        "  seconds: deployment {:.3}  radio graph {:.3}  triangulation {:.3}  flow {:.3}  routing {:.3}",
        s.deployment, s.radio_graph, s.triangulation, s.flow, s.routing
    );
    println!(
        "  hole circularity {:.2e}   flipped triangles {}   hole nodes put back in order {}",
        report.circularity_max, report.flipped_faces, report.reordered_vertices
    );
    match &study.ricci {
        Ok(r) => println!(
            "  Ricci flow to round cycles (cross-check): {} rounds, {} steps, curvature error {:.1e}, closing error {:.2e}, hole circularity {:.2e}, greedy delivery {:.1}%",
            r.target_rounds,
            r.iterations,
            r.curvature_residual,
            r.closing_error,
            r.max_circularity,
            100.0 * study.ricci_delivery_rate
        ),
        Err(e) => println!("  Ricci flow (cross-check): {e}"),
    }
    println!("  method            delivery  stretch mean/max   load max/mean");
    for m in &study.methods {
        let st = &m.stats;
        println!(
            "  {:<17} {:>7.1}%  {:>6.3} / {:<7.3}  {:>5} / {:.2}",
            m.name,
            100.0 * st.delivery_rate,
            st.stretch_mean,
            st.stretch_max,
            st.load_max,
            st.load_mean
        );
    }
    if let Some(path) = &args.report {
        write_json(path, &serde_json::to_value(&report)?)?;
        println!("  wrote {}", path.display());
    }
    if let Some(png) = &args.png {
        create_parent(png)?;
        crate::commands::route_pictures::study_picture(png, &field, &study, &name)?;
        println!("  wrote {}", png.display());
    }
    Ok(())
}

fn run_embed(args: &EmbedArgs) -> Result<()> {
    for out in std::iter::once(&args.output).chain(args.report.iter()) {
        ensure_not_input(out, &[&args.network])?;
    }
    let label = args.network.display().to_string();
    let network = Network::parse_csv(&read_text(&args.network)?, &label)?;
    let method = match args.packing.as_deref() {
        None => EmbedMethod::CircleDomain,
        Some("sphere") => EmbedMethod::SpherePacking,
        Some("maximal") => EmbedMethod::MaximalPacking,
        Some(_) => EmbedMethod::CirclePacking,
    };
    let landmarks = LandmarkOptions {
        spacing: args.landmark_spacing,
        ..LandmarkOptions::default()
    };
    let embedding = embed_network_with(&network, &label, method, &landmarks)
        .with_context(|| format!("network {label}"))?;
    if let Some(l) = &embedding.landmarks {
        println!(
            "{label} has no positions: {} landmarks {} hops apart, {} of their {} witnessed triangles grown into its surface",
            l.nodes.len(),
            landmarks.spacing,
            l.grown_triangles,
            l.witnessed_triangles,
        );
    }
    let surface = &embedding.surface;
    let seconds = embedding.triangulation_seconds + embedding.embedding_seconds;
    if let Some(packing) = &embedding.packing {
        let kind = if packing.boundary_residual.is_some() {
            "maximal circle packing"
        } else {
            "circle packing"
        };
        println!(
            "{kind} of {label}: {} of {} nodes on the surface, {} holes filled for the packing, in {seconds:.3} s",
            surface.vertex_count(),
            network.names.len(),
            packing.cones,
        );
        println!(
            "  tangency residual {:.2e}   Newton steps {}",
            packing.tangency_residual, packing.iterations
        );
    }
    if let Some(sphere) = &embedding.sphere {
        println!(
            "circle packing on the sphere of {label}: {} of {} nodes on the surface, {} holes and the outer boundary filled, in {seconds:.3} s",
            surface.vertex_count(),
            network.names.len(),
            surface.holes.len(),
        );
        println!(
            "  tangency residual {:.2e}   centroid of the centres {:.1e}",
            sphere.tangency_residual, sphere.centroid_norm
        );
    }
    if let Some(coords) = &embedding.coordinates {
        println!(
            "virtual coordinates of {label}: {} of {} nodes on the surface, {} holes, in {seconds:.3} s",
            surface.vertex_count(),
            network.names.len(),
            surface.holes.len(),
        );
        println!(
            "  hole circularity {:.2e}   flipped triangles {}",
            coords.max_circularity, coords.flipped_faces
        );
    }
    create_parent(&args.output)?;
    std::fs::write(&args.output, embedding.csv(&network))
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!("  wrote {}", args.output.display());
    if let Some(path) = &args.report {
        write_json(path, &embedding.report(&network, &label))?;
        println!("  wrote {}", path.display());
    }
    Ok(())
}
