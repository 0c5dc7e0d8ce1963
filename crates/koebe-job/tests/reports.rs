//! Jobs on bundled meshes give the reports the `koebe` program wrote for the same command line
//! (recorded in `tests/reports/`, written by the command-line program before it ran through
//! jobs): the same keys in every object, the same integers and strings, the same numbers to
//! round-off; and a run writes exactly its outputs, all or none.

use koebe_job::{Job, JobError, RunContext, Stage};
use koebe_testdata::bundled;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// A fresh scratch directory for the test `name`.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("koebe-job-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn recorded(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reports")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// Asserts that `got` has the shape and values of `want` (numbers to a relative `1e-9`), except
/// the wall-clock `seconds` and the `input` label.
fn assert_same_report(got: &Value, want: &Value, at: &str) {
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            let mut gk: Vec<&String> = g.keys().collect();
            let mut wk: Vec<&String> = w.keys().collect();
            gk.sort();
            wk.sort();
            assert_eq!(gk, wk, "keys of {at}");
            for (key, value) in w {
                if key == "seconds" || key == "input" {
                    continue;
                }
                assert_same_report(&g[key], value, &format!("{at}.{key}"));
            }
        }
        (Value::Array(g), Value::Array(w)) => {
            assert_eq!(g.len(), w.len(), "length of {at}");
            for (i, (a, b)) in g.iter().zip(w).enumerate() {
                assert_same_report(a, b, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(g), Value::Number(w)) if w.is_f64() => {
            let (a, b) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-300) || (a - b).abs() < 1e-13,
                "{at}: {a} against {b}"
            );
        }
        _ => assert_eq!(got, want, "{at}"),
    }
}

/// Runs the job `{"command": command, "input": bundled(mesh), "options": options}` writing a map
/// and a report in a scratch directory; checks the report against `recorded` and that exactly
/// the two outputs were written.
fn check(name: &str, command: &str, mesh: &str, options: Value, map_ext: &str) {
    let dir = scratch(name);
    let map = dir.join(format!("{name}.{map_ext}"));
    let report = dir.join(format!("{name}.json"));
    let job: Job = serde_json::from_value(json!({
        "command": command,
        "input": bundled(mesh),
        "options": options,
        "outputs": {"map": map, "report": report, "png": null},
    }))
    .unwrap();
    let outcome = job.run(&RunContext::new()).unwrap();
    assert_eq!(outcome.written, vec![map.clone(), report.clone()]);
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    // (serde_json reads decimals back to within an ulp, not always exactly.)
    assert_same_report(&written, &outcome.report, "the file");
    assert_eq!(
        outcome.report["input"],
        json!(bundled(mesh).display().to_string())
    );
    assert_same_report(&outcome.report, &recorded(&format!("{name}.json")), name);
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut expected = vec![format!("{name}.json"), format!("{name}.{map_ext}")];
    expected.sort();
    assert_eq!(files, expected, "no temporary file is left");
}

#[test]
fn disk_maps_report_as_the_command_line_did() {
    let cat = "meshes/gc_cat_head.obj";
    check(
        "disk_lscm_cat_head",
        "disk",
        cat,
        json!({"method": "lscm"}),
        "obj",
    );
    check("disk_bff_cat_head", "disk", cat, json!({}), "csv");
    check(
        "rectangle_auto_cat_head",
        "rectangle",
        cat,
        json!({"corners": "auto"}),
        "ply",
    );
}

#[test]
fn annulus_torus_and_hyperbolic_maps_report_as_the_command_line_did() {
    check(
        "annulus_head_neck",
        "annulus",
        "face/head_neck_annulus_generic_neutral_mesh.obj",
        json!({}),
        "obj",
    );
    check(
        "torus_parallelogram",
        "torus",
        "meshes/odedstein_torus.obj",
        json!({"domain": "parallelogram"}),
        "obj",
    );
    check(
        "hyperbolic_eight",
        "hyperbolic",
        "meshes/cfwen_eight.off",
        json!({}),
        "obj",
    );
}

#[test]
fn flows_and_the_sphere_report_as_the_command_line_did() {
    check(
        "flatten_auto3_cat_head",
        "flatten",
        "meshes/gc_cat_head.obj",
        // Recorded when disks with cones went through CETM, which `--method cetm` still asks for.
        json!({"cones": "auto:3", "method": "cetm"}),
        "obj",
    );
    check(
        "ricci_flat_torus",
        "ricci",
        "meshes/odedstein_torus.obj",
        json!({"target": "flat"}),
        "obj",
    );
    check(
        "sphere_bunny",
        "sphere",
        "meshes/potpourri3d_bunny_small.ply",
        json!({}),
        "obj",
    );
}

#[test]
fn jobs_serialize_to_the_manifest_format_and_back() {
    let text = r#"{"command": "slit", "input": "in.obj", "options": {"kind": "parallel", "outer_loop": 2},
                   "outputs": {"map": "out/m.obj", "png": "out/m.png", "render": null, "report": "out/m.json"}}"#;
    let job: Job = serde_json::from_str(text).unwrap();
    let koebe_job::MapCommand::Slit(options) = &job.command else {
        panic!("{job:?}");
    };
    assert_eq!(options.kind, koebe_job::options::SlitKind::Parallel);
    assert_eq!((options.outer_loop, options.inner_loop), (Some(2), None));
    assert_eq!(job.outputs.render, None);
    let again: Job = serde_json::from_value(serde_json::to_value(&job).unwrap()).unwrap();
    assert_eq!(again, job);
    let value = serde_json::to_value(&job).unwrap();
    assert_eq!(value["command"], "slit");
    assert_eq!(value["input"], "in.obj");
    assert_eq!(value["outputs"]["map"], "out/m.obj");

    // Omitted options are the command line's defaults.
    let job: Job = serde_json::from_str(r#"{"command": "flatten", "input": "a.obj"}"#).unwrap();
    assert_eq!(
        job.command,
        koebe_job::MapCommand::Flatten(koebe_job::options::Flatten {
            cones: "none".into(),
            quarter_turns: false,
            method: koebe_job::options::FlattenMethod::Auto,
        })
    );
    // A misspelt option, an unknown command, a missing required option, two inputs.
    for bad in [
        r#"{"command": "disk", "input": "a.obj", "options": {"methd": "bff"}}"#,
        r#"{"command": "disc", "input": "a.obj"}"#,
        r#"{"command": "slit", "input": "a.obj"}"#,
        r#"{"command": "disk", "inputs": ["a.obj", "b.obj"]}"#,
        r#"{"command": "disk", "input": "a.obj", "outputs": {"picture": "a.png"}}"#,
    ] {
        let err = serde_json::from_str::<Job>(bad).unwrap_err().to_string();
        assert!(!err.is_empty(), "{bad}");
    }
    let err = serde_json::from_str::<Job>(
        r#"{"command": "disk", "input": "a.obj", "options": {"methd": "bff"}}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("options of disk") && err.contains("methd"),
        "{err}"
    );
}

#[test]
fn cancelled_and_failed_jobs_leave_no_file() {
    let dir = scratch("cancel");
    let job: Job = serde_json::from_value(json!({
        "command": "disk",
        "input": bundled("meshes/gc_cat_head.obj"),
        "outputs": {"map": dir.join("m.obj"), "png": dir.join("m.png"), "report": dir.join("m.json")},
    }))
    .unwrap();
    // Cancelled while writing its second output: the first, already staged, is removed too.
    let context = RunContext::new();
    let flag = context.cancel_flag().clone();
    let writes = Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let counter = writes.clone();
    let context = context.with_progress(Arc::new(move |p: koebe_job::Progress<'_>| {
        if p.stage == Stage::Writing && counter.fetch_add(1, Ordering::SeqCst) == 1 {
            flag.store(true, Ordering::SeqCst);
        }
    }));
    let err = job.run(&context).unwrap_err();
    assert!(matches!(err, JobError::Cancelled), "{err}");
    assert!(writes.load(Ordering::SeqCst) >= 2);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);

    // A job that fails (a torus is no disk) writes nothing either, and says why.
    let torus: Job = serde_json::from_value(json!({
        "command": "disk",
        "input": bundled("meshes/odedstein_torus.obj"),
        "outputs": {"map": dir.join("t.obj")},
    }))
    .unwrap();
    let err = torus.run(&RunContext::new()).unwrap_err();
    assert!(matches!(err, JobError::Context { .. }), "{err:?}");
    let source = std::error::Error::source(&err).expect("the map's own error");
    assert!(source.to_string().contains("genus 0"), "{source}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);

    // An output that names the input is refused before anything runs.
    let input = dir.join("in.obj");
    std::fs::copy(bundled("meshes/gc_cat_head.obj"), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let job: Job = serde_json::from_value(json!({
        "command": "disk", "input": input, "outputs": {"map": input, "report": dir.join("r.json")},
    }))
    .unwrap();
    let err = job.run(&RunContext::new()).unwrap_err();
    assert!(matches!(err, JobError::OverwritesInput { .. }), "{err}");
    assert_eq!(std::fs::read(&input).unwrap(), before);
    assert!(!dir.join("r.json").exists());
}
