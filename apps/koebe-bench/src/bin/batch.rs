//! `batch`: the runner's overhead and memory. A manifest of `--count` jobs over the bundled meshes
//! (disk maps by every method, sphere, torus and annulus maps; map and report written) is run by
//! the `koebe` program given with `--koebe`, `--jobs 2`:
//!
//! 1. the wall time against the sum of the jobs' own seconds (from its `summary.json`) divided by
//!    2 (the runner's target is within 1.2 times);
//! 2. the peak memory: of the runner process itself (map jobs run inside it), and of the runner
//!    and any child processes together (resident sets sampled every 20 ms), against that of the
//!    largest job (the most vertices) run alone, in a batch of one and as its own `koebe` command.
//!
//! Each job gets one thread (`--threads 1`), so that two jobs fill the two cores and the figure
//! measures the runner, not the maps' own parallelism. Prints one JSON object.
//!
//! Usage: `cargo build --release -p koebe-cli && cargo run --release -p koebe-bench --bin batch --
//! --koebe target/release/koebe`.

use anyhow::{bail, Context, Result};
use clap::Parser;
use koebe_testdata::bundled;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

#[derive(Parser)]
#[command(about = "Times koebe batch against the sum of its jobs' own times")]
struct Args {
    /// The koebe program.
    #[arg(long, default_value = "target/release/koebe")]
    koebe: PathBuf,
    /// Jobs in the manifest.
    #[arg(long, default_value_t = 200)]
    count: usize,
    /// Folder for the manifest and the outputs (default: a fresh one in the temporary folder).
    #[arg(long)]
    dir: Option<PathBuf>,
}

/// (command, bundled mesh, options) of the jobs, taken in turn.
const JOBS: &[(&str, &str, &str)] = &[
    ("disk", "meshes/gc_cat_head.obj", "bff"),
    ("disk", "meshes/gc_lego.ply", "bff"),
    ("disk", "meshes/bff_hemisphere.obj", "bff"),
    ("disk", "meshes/bff_spothead.obj.gz", "bff"),
    ("disk", "meshes/bff_maze.obj.gz", "bff"),
    ("disk", "face/cfwen_face.off", "bff"),
    ("disk", "face/bff_face.obj.gz", "bff"),
    ("disk", "meshes/gc_lego.ply", "lscm"),
    ("disk", "meshes/bff_hemisphere.obj", "scp"),
    ("disk", "meshes/bff_spothead.obj.gz", "tutte"),
    ("disk", "face/cfwen_face.off", "harmonic"),
    ("disk", "face/bff_face.obj.gz", "lscm"),
    ("sphere", "meshes/potpourri3d_bunny_small.ply", ""),
    ("sphere", "meshes/c3d_spot.obj.gz", ""),
    ("torus", "meshes/odedstein_torus.obj", ""),
    ("torus", "meshes/gc_bob_small.ply", ""),
    (
        "annulus",
        "face/head_neck_annulus_generic_neutral_mesh.obj",
        "",
    ),
];

fn main() -> Result<()> {
    let args = Args::parse();
    let koebe = std::fs::canonicalize(&args.koebe)
        .with_context(|| format!("the koebe program {}", args.koebe.display()))?;
    let dir = match &args.dir {
        Some(d) => d.clone(),
        None => std::env::temp_dir().join(format!("koebe-bench-batch-{}", std::process::id())),
    };
    std::fs::create_dir_all(&dir)?;
    let job = |k: usize| {
        let (command, mesh, method) = JOBS[k % JOBS.len()];
        let options = if method.is_empty() {
            json!({})
        } else {
            json!({ "method": method })
        };
        json!({"command": command, "input": bundled(mesh), "options": options,
               "outputs": {"map": format!("{k}/map.obj"), "report": format!("{k}/report.json")}})
    };
    let manifest = dir.join("jobs.jsonl");
    let text: String = (0..args.count).map(|k| job(k).to_string() + "\n").collect();
    std::fs::write(&manifest, text)?;

    let two = run(&koebe, &manifest, &dir.join("two"), 2)?;
    let rows = two.summary["jobs"]
        .as_array()
        .context("summary without jobs")?;
    let job_seconds: f64 = rows.iter().filter_map(|j| j["seconds"].as_f64()).sum();
    let failed = two.summary["failed"].as_u64().unwrap_or(0);
    if failed > 0 {
        bail!("{failed} jobs failed; see {}", dir.display());
    }
    // The largest job: the most vertices among the first round of the manifest.
    let vertices = |k: usize| rows[k]["report"]["vertices"].as_u64().unwrap_or(0);
    let largest = (0..JOBS.len().min(args.count))
        .max_by_key(|&k| vertices(k))
        .unwrap_or(0);
    let single = dir.join("single.jsonl");
    std::fs::write(&single, job(largest).to_string() + "\n")?;
    let alone = run(&koebe, &single, &dir.join("alone"), 1)?;
    // The same job as its own `koebe` command, without the runner.
    let (command, mesh, method) = JOBS[largest % JOBS.len()];
    let own_dir = dir.join("own");
    std::fs::create_dir_all(&own_dir)?;
    let mut own = Command::new(&koebe);
    own.arg(command).arg(bundled(mesh));
    if !method.is_empty() {
        own.args(["--method", method]);
    }
    own.arg("--output")
        .arg(own_dir.join("map.obj"))
        .arg("--report")
        .arg(own_dir.join("report.json"))
        .env("RAYON_NUM_THREADS", "1");
    let (own_seconds, own_peak_mb, _) = measure(own)?;
    let seconds: Vec<f64> = rows.iter().filter_map(|j| j["seconds"].as_f64()).collect();
    let result = json!({
        "jobs": args.count,
        "sum_of_job_seconds": job_seconds,
        "mean_job_seconds": job_seconds / args.count as f64,
        "max_job_seconds": seconds.iter().copied().fold(0.0, f64::max),
        "wall_jobs_2": two.wall,
        "jobs_2_over_half_sum": two.wall / (job_seconds / 2.0),
        "largest_job": {"input": mesh, "command": command, "method": method,
                        "vertices": vertices(largest),
                        "peak_rss_mb_in_a_batch_of_one": alone.runner_peak_mb, "seconds_in_a_batch_of_one": alone.wall,
                        "peak_rss_mb_own_command": own_peak_mb, "seconds_own_command": own_seconds},
        "runner_peak_rss_mb": two.runner_peak_mb,
        "runner_and_jobs_peak_rss_mb": two.tree_peak_mb,
    });
    println!("{}", serde_json::to_string_pretty(&result)?);
    if args.dir.is_none() {
        std::fs::remove_dir_all(&dir)?;
    }
    Ok(())
}

/// What one `koebe batch` run measured.
struct Run {
    wall: f64,
    /// The runner process's own peak resident set (its `VmHWM`).
    runner_peak_mb: f64,
    /// The largest sampled sum of the resident sets of the runner and its child processes.
    tree_peak_mb: f64,
    summary: Value,
}

/// Runs `koebe batch MANIFEST --jobs N --threads 1 --out OUT`; its wall time, peak resident
/// memory and summary.
fn run(koebe: &Path, manifest: &Path, out: &Path, jobs: usize) -> Result<Run> {
    let mut command = Command::new(koebe);
    command
        .arg("batch")
        .arg(manifest)
        .args(["--jobs", &jobs.to_string(), "--threads", "1", "--out"])
        .arg(out);
    let (wall, runner_peak_mb, tree_peak_mb) = measure(command)?;
    let text = std::fs::read_to_string(out.join("summary.json"))?;
    Ok(Run {
        wall,
        runner_peak_mb,
        tree_peak_mb,
        summary: serde_json::from_str(&text)?,
    })
}

/// Runs `command` to its end, sampling every 20 ms; its wall time, its own peak resident set
/// (`VmHWM`) and the largest sampled sum of its and its children's resident sets, in MB. Fails
/// if it does not succeed.
fn measure(mut command: Command) -> Result<(f64, f64, f64)> {
    let start = Instant::now();
    let mut child = command
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()?;
    let pid = child.id();
    let (mut own_kb, mut tree_kb) = (0u64, 0u64);
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        own_kb = own_kb.max(status_field(pid, "VmHWM:").unwrap_or(0));
        let tree: u64 = std::iter::once(pid)
            .chain(children(pid))
            .filter_map(|p| status_field(p, "VmRSS:"))
            .sum();
        tree_kb = tree_kb.max(tree);
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let wall = start.elapsed().as_secs_f64();
    if !status.success() {
        bail!("{command:?} exited with {status}");
    }
    Ok((wall, own_kb as f64 / 1024.0, tree_kb as f64 / 1024.0))
}

/// A `/proc/PID/status` field in KiB (`VmRSS:`, `VmHWM:`), if the process is still there.
fn status_field(pid: u32, field: &str) -> Option<u64> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = text.lines().find(|l| l.starts_with(field))?;
    line[field.len()..]
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()
}

/// The child processes of `pid` (started by any of its threads).
fn children(pid: u32) -> Vec<u32> {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return Vec::new();
    };
    tasks
        .filter_map(|t| std::fs::read_to_string(t.ok()?.path().join("children")).ok())
        .flat_map(|text| {
            text.split_whitespace()
                .filter_map(|p| p.parse().ok())
                .collect::<Vec<u32>>()
        })
        .collect()
}
