//! The demo's routing section: sensor networks of 2000 nodes in a square field with a spiked
//! lake and a building (unit-disk and quasi-unit-disk links), each routed by greedy forwarding
//! on the true positions, GPSR, greedy on the virtual coordinates of the circle-domain map and
//! greedy through reflections in the hole circles (Sarkar, Yin, Gao, Luo, Gu, IPSN 2009;
//! Sarkar, Zeng, Gao, Gu, IPSN 2010), each written with its four-panel picture, its report and
//! the rows of a table of its own (`route/summary.md`).

use crate::commands::demo::Section;
use crate::commands::route_pictures::study_picture;
use crate::output::write_json;
use anyhow::{Context, Result};
use koebe_route::{simulate, Deployment, Field, RadioModel, StudyOptions};
use std::fmt::Write as _;
use std::path::Path;

/// The networks: file tag and radio model.
const NETWORKS: &[(&str, &str)] = &[("udg", "udg"), ("quasi", "quasi:0.8:0.5")];

/// Nodes per network.
const NODES: usize = 2000;

/// Runs every study into `out/route/`; returns the section's table (Markdown), also written as
/// `route/summary.md`.
pub fn run(out: &Path) -> Result<String> {
    let mut section = Section::open(
        out,
        "route",
        "| network | links | holes | method | delivered | stretch mean | stretch max | load max | load mean |\n\
         |---|---:|---:|---|---:|---:|---:|---:|---:|\n",
    )?;
    let dir = section.dir.clone();
    // About one node per unit area: a radio range of 2.5 gives about 20 links per node.
    let side = (NODES as f64 / 1.1 / 0.85).sqrt();
    let field = Field::lake_and_building(side)?;
    for &(tag, model) in NETWORKS {
        let options = StudyOptions {
            nodes: NODES,
            radius: 2.5,
            model: RadioModel::parse(model)?,
            deployment: Deployment::PerturbedGrid { jitter: 0.4 },
            seed: 1,
            pairs: 2000,
            ..StudyOptions::default()
        };
        let study = simulate(&field, &options).with_context(|| format!("routing study {model}"))?;
        let report = study.report(&options, Some("lake_and_building"));
        let stem = format!("lake_and_building.{tag}");
        write_json(
            &dir.join(format!("{stem}.json")),
            &serde_json::to_value(&report)?,
        )?;
        study_picture(
            &dir.join(format!("{stem}.png")),
            &field,
            &study,
            &format!("lake and building, {model}"),
        )?;
        for m in &study.methods {
            let s = &m.stats;
            let _ = writeln!(
                section.table,
                "| {model} | {} | {} | {} | {:.1}% | {:.3} | {:.3} | {} | {:.2} |",
                report.edges,
                report.holes,
                m.name,
                100.0 * s.delivery_rate,
                s.stretch_mean,
                s.stretch_max,
                s.load_max,
                s.load_mean,
            );
        }
        eprint!(".");
    }
    section.finish()
}
