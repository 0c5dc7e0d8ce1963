//! The picture of a routing study: the field with the network and sample routes of every
//! method, the virtual coordinates with the hole circles, and the load of greedy forwarding on
//! the virtual coordinates without and with reflections.

use anyhow::{Context, Result};
use koebe_route::{Field, Study, METHODS};
use koebe_viz::{
    render_network_panels, ColorScale, Colormap, NetworkOptions, NetworkPanel, NetworkPath, Rgb,
};
use std::path::Path;

/// Stroke colour of each method's routes, in [`METHODS`] order.
const METHOD_COLORS: [u32; 4] = [0xff7f0e, 0x1f77b4, 0x2ca02c, 0x9467bd];

/// Routes drawn per picture.
const SAMPLE_ROUTES: usize = 4;

/// The packets drawn: first those greedy on true positions fails on, then the others, in
/// packet order.
fn sample_packets(study: &Study) -> Vec<usize> {
    let truth = &study.methods[0].routes;
    let mut order: Vec<usize> = (0..truth.len()).filter(|&k| !truth[k].delivered).collect();
    order.extend((0..truth.len()).filter(|&k| truth[k].delivered));
    order.truncate(SAMPLE_ROUTES);
    order
}

/// Writes the four-panel picture of `study` in `field` to `path`; `label` names the field.
pub fn study_picture(path: &Path, field: &Field, study: &Study, label: &str) -> Result<()> {
    let links = study.graph.edges();
    let samples = sample_packets(study);
    let key: Vec<(String, Rgb)> = METHODS
        .iter()
        .zip(METHOD_COLORS)
        .map(|(m, c)| (m.replace('_', " "), Rgb::hex(c)))
        .collect();
    let routes_in = |positions: &[[f64; 2]], methods: &[usize]| -> Vec<NetworkPath> {
        let mut paths = Vec::new();
        for &m in methods {
            for &k in &samples {
                let route = &study.methods[m].routes[k];
                paths.push(NetworkPath {
                    points: route.path.iter().map(|&v| positions[v as usize]).collect(),
                    color: Rgb::hex(METHOD_COLORS[m]),
                });
            }
        }
        paths
    };
    // In the virtual coordinates the reflected routes are drawn in the copies they pass
    // through: into a hole's circle, out of the outer one.
    let usable: Vec<bool> = study
        .virtual_positions
        .iter()
        .map(|p| p[0].is_finite() && p[1].is_finite())
        .collect();
    let mut virtual_paths = routes_in(&study.virtual_positions, &[2]);
    for &k in &samples {
        let (_, points) = study.covering.route_in_copies(
            &study.graph,
            &study.virtual_positions,
            &usable,
            study.packets[k],
        );
        virtual_paths.push(NetworkPath {
            points,
            color: Rgb::hex(METHOD_COLORS[3]),
        });
    }
    let mut outlines = vec![field.outer().to_vec()];
    outlines.extend(field.holes().iter().cloned());
    let on_surface: Vec<[u32; 2]> = links
        .iter()
        .copied()
        .filter(|l| {
            l.iter().all(|&v| {
                let p = study.virtual_positions[v as usize];
                p[0].is_finite() && p[1].is_finite()
            })
        })
        .collect();
    let mut circles: Vec<([f64; 2], f64)> = study
        .coordinates
        .hole_circles
        .iter()
        .map(|c| (c.center, c.radius))
        .collect();
    circles.push(([0.0, 0.0], 1.0));
    let load = |name: &str| -> Vec<f64> {
        study
            .method(name)
            .map(|m| m.load.iter().map(|&l| l as f64).collect())
            .unwrap_or_default()
    };
    let (plain, reflected) = (load("greedy_virtual"), load("greedy_reflected"));
    let top = plain.iter().chain(&reflected).copied().fold(1.0, f64::max);
    let scale = ColorScale::new(Colormap::Viridis, 0.0, top, "PACKETS THROUGH NODE");
    let max_of = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let panels = vec![
        NetworkPanel {
            title: format!(
                "{label}: {} NODES, {} LINKS",
                study.graph.node_count(),
                links.len()
            ),
            positions: &study.positions,
            links: &links,
            outlines: outlines.clone(),
            circles: Vec::new(),
            paths: routes_in(&study.positions, &[0, 1, 2, 3]),
            node_values: None,
            key: key.clone(),
        },
        NetworkPanel {
            title: format!(
                "VIRTUAL COORDINATES: {} HOLE CIRCLES",
                study.coordinates.hole_circles.len()
            ),
            positions: &study.virtual_positions,
            links: &on_surface,
            outlines: Vec::new(),
            circles,
            paths: virtual_paths,
            node_values: None,
            key: key[2..].to_vec(),
        },
        NetworkPanel {
            title: format!("LOAD, GREEDY VIRTUAL (MAX {})", max_of(&plain)),
            positions: &study.positions,
            links: &[],
            outlines: outlines.clone(),
            circles: Vec::new(),
            paths: Vec::new(),
            node_values: Some((&plain, scale.clone())),
            key: Vec::new(),
        },
        NetworkPanel {
            title: format!("LOAD, GREEDY REFLECTED (MAX {})", max_of(&reflected)),
            positions: &study.positions,
            links: &[],
            outlines,
            circles: Vec::new(),
            paths: Vec::new(),
            node_values: Some((&reflected, scale)),
            key: Vec::new(),
        },
    ];
    let picture = render_network_panels(&panels, &NetworkOptions::default())
        .context("picture of the routing study")?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}
