//! `koebe register --domain sphere`: landmark point and curve registration of two closed genus-0
//! surfaces (cortices) through the unit sphere.

use super::{
    pair_landmarks, read_landmarks, read_values, split_pair, write_correspondence, write_text,
    Args, Prior,
};
use crate::output::{ensure_not_input, load, write_json};
use anyhow::{anyhow, bail, Context, Result};
use koebe_qc::{
    register_sphere, resample_overlay, CurvePair, RegistrationPrior, SphereRegistrationOptions,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn run(args: &Args) -> Result<()> {
    if args.png.is_some() {
        bail!("--png draws the disk domain's pictures; leave it out with --domain sphere");
    }
    if args.landmarks.is_none() && args.curves.is_none() {
        bail!("--domain sphere needs --landmarks or --curves (or both)");
    }
    let landmark_files = args
        .landmarks
        .as_deref()
        .map(|l| split_pair(l, "--landmarks"))
        .transpose()?;
    let curve_files = args
        .curves
        .as_deref()
        .map(|c| split_pair(c, "--curves"))
        .transpose()?;
    let resample = args
        .resample
        .as_deref()
        .map(|r| split_pair(r, "--resample"))
        .transpose()?;
    let mut inputs: Vec<&Path> = vec![&args.source, &args.target];
    for (a, b) in landmark_files.iter().chain(curve_files.iter()) {
        inputs.extend([a.as_path(), b.as_path()]);
    }
    inputs.extend(resample.as_ref().map(|r| r.0.as_path()));
    for out in [&args.output]
        .into_iter()
        .chain(args.report.iter())
        .chain(resample.as_ref().map(|r| &r.1))
    {
        ensure_not_input(out, &inputs)?;
    }
    let source = load(&args.source)?.mesh;
    let target = load(&args.target)?.mesh;
    let points: Vec<(u32, u32)> = match &landmark_files {
        Some((s, t)) => {
            let from = read_landmarks(s, source.vertex_count())?;
            let to = read_landmarks(t, target.vertex_count())?;
            pair_landmarks((s, &from), (t, &to))?
                .iter()
                .map(|(a, b)| (a.vertex, b.vertex))
                .collect()
        }
        None => Vec::new(),
    };
    let curves: Vec<CurvePair> = match &curve_files {
        Some((s, t)) => {
            let from = read_curves(s, source.vertex_count())?;
            let to = read_curves(t, target.vertex_count())?;
            if from.len() != to.len() {
                bail!(
                    "{} lists {} curves but {} lists {}: the sets must have the same size",
                    s.display(),
                    from.len(),
                    t.display(),
                    to.len()
                );
            }
            from.into_iter()
                .zip(to)
                .map(|(source, target)| CurvePair { source, target })
                .collect()
        }
        None => Vec::new(),
    };
    let overlay = resample
        .as_ref()
        .map(|(overlay, _)| read_values(overlay))
        .transpose()?;
    let options = SphereRegistrationOptions {
        prior: match args.prior {
            Prior::Spline => RegistrationPrior::Spline,
            Prior::Teichmuller => RegistrationPrior::Teichmuller,
        },
        identity_truth: args.identity_truth,
        ..SphereRegistrationOptions::default()
    };
    let start = Instant::now();
    let reg = register_sphere(&source, &target, &points, &curves, &options, |_| true)
        .with_context(|| {
            format!(
                "cannot register {} onto {}",
                args.source.display(),
                args.target.display()
            )
        })?;
    let seconds = start.elapsed().as_secs_f64();
    write_correspondence(&args.output, &source, &reg.correspondence, &reg.points)?;
    if let (Some((overlay_path, out)), Some(values)) = (&resample, &overlay) {
        let on_source = resample_overlay(&target, values, &reg.correspondence)
            .with_context(|| format!("cannot resample {}", overlay_path.display()))?;
        let text: String = on_source.iter().map(|x| format!("{x:.17e}\n")).collect();
        write_text(out, &text)?;
    }
    let r = &reg.report;
    if let Some(path) = &args.report {
        let mut report = serde_json::to_value(r)?;
        let extra = serde_json::json!({
            "command": "register",
            "source": args.source.display().to_string(),
            "target": args.target.display().to_string(),
            "domain": "sphere",
            "prior": options.prior,
            "landmarks": points.len(),
            "curves": curves.len(),
            "seconds": seconds,
        });
        if let (Some(map), Some(more)) = (report.as_object_mut(), extra.as_object()) {
            map.extend(more.clone());
        }
        write_json(path, &report)?;
    }
    println!(
        "registered {} ({} vertices) onto {} ({} vertices) through the sphere with {} landmarks \
         and {} curves in {seconds:.3} s",
        args.source.display(),
        source.vertex_count(),
        args.target.display(),
        target.vertex_count(),
        points.len(),
        curves.len()
    );
    println!(
        "  folds {}, k {:.4}, |mu| max {:.4}, landmark error max {:.3e}",
        r.folds, r.k, r.mu_max, r.landmark_error_max
    );
    if let (Some(e), Some(b)) = (r.sphere_error_mean_degrees, r.baseline_sphere_error_degrees) {
        println!("  mean error on the sphere {e:.3} degrees (thin-plate spline baseline {b:.3})");
    }
    println!("  wrote {}", args.output.display());
    Ok(())
}

/// Landmark curves: one polyline of at least two vertex ids per line (`#` comments), each id
/// below `vertex_count`; errors name the file and line.
fn read_curves(path: &PathBuf, vertex_count: usize) -> Result<Vec<Vec<u32>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut curves = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let at = format!("{}:{}", path.display(), k + 1);
        let curve: Vec<u32> = content
            .split_whitespace()
            .map(|f| {
                let id: u64 = f
                    .parse()
                    .map_err(|_| anyhow!("{at}: {f:?} is not a vertex id"))?;
                if id >= vertex_count as u64 {
                    bail!(
                        "{at}: vertex {id} is out of range (the mesh has {vertex_count} vertices)"
                    );
                }
                Ok(id as u32)
            })
            .collect::<Result<_>>()?;
        if curve.len() < 2 {
            bail!("{at}: a curve needs at least two vertices");
        }
        curves.push(curve);
    }
    if curves.is_empty() {
        bail!("{} lists no curve", path.display());
    }
    Ok(curves)
}
