//! End-to-end tests of `koebe register-images`: a grey pattern warped by a known smooth
//! diffeomorphism registered back (16-bit PNG against an RGB TIFF of equal channels), with and
//! without landmarks, the displacement field as CSV and as a two-channel float TIFF, and the
//! errors for bad input naming the file and line.

mod common;

use common::{fail, read_json, scratch, succeed};
use image::{ImageBuffer, Luma, Rgb};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const SIZE: usize = 96;
const AMPLITUDE: f64 = 8.0;

/// A smooth pattern with structure at several scales, in `[0, 1]`.
fn pattern(x: f64, y: f64) -> f64 {
    let blob = |cx: f64, cy: f64, r: f64| (-((x - cx).powi(2) + (y - cy).powi(2)) / (r * r)).exp();
    (0.4 + 0.2 * (2.0 * PI * x / 37.0).sin() * (2.0 * PI * y / 29.0).cos()
        + 0.45 * blob(30.0, 40.0, 12.0)
        - 0.3 * blob(70.0, 60.0, 9.0)
        + 0.25 * blob(55.0, 20.0, 6.0))
    .clamp(0.0, 1.0)
}

/// The known map from the fixed image into the moving image: sides kept on their lines.
fn known_map(p: [f64; 2]) -> [f64; 2] {
    let (s, t) = (p[0] / (SIZE - 1) as f64, p[1] / (SIZE - 1) as f64);
    let bump = (PI * s).sin() * (PI * t).sin();
    [
        p[0] + AMPLITUDE * bump * (0.5 + 0.5 * (PI * t).cos()),
        p[1] - 0.8 * AMPLITUDE * bump * (2.0 * PI * s).sin(),
    ]
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The moving image as a 16-bit grey PNG and the fixed one, `moving(known_map(x))`, as an
/// RGB 16-bit TIFF with equal channels.
fn images(dir: &Path) -> (PathBuf, PathBuf) {
    let quantize = |v: f64| (v * 65535.0).round() as u16;
    let moving = ImageBuffer::from_fn(SIZE as u32, SIZE as u32, |x, y| {
        Luma([quantize(pattern(x as f64, y as f64))])
    });
    let fixed = ImageBuffer::from_fn(SIZE as u32, SIZE as u32, |x, y| {
        let q = known_map([x as f64, y as f64]);
        let v = quantize(pattern(q[0], q[1]));
        Rgb([v, v, v])
    });
    let (m, f) = (dir.join("moving.png"), dir.join("fixed.tif"));
    moving.save(&m).unwrap();
    fixed.save(&f).unwrap();
    (m, f)
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

/// Mean distance between the field's map and the known map, and the known map's mean
/// displacement, from the CSV field.
fn field_errors(csv: &Path) -> (f64, f64, Vec<[f32; 2]>) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,dx,dy"));
    let (mut error, mut truth, mut values) = (0.0, 0.0, Vec::new());
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        let q = known_map([v[0], v[1]]);
        error += (v[0] + v[2] - q[0]).hypot(v[1] + v[3] - q[1]);
        truth += (q[0] - v[0]).hypot(q[1] - v[1]);
        values.push([v[2] as f32, v[3] as f32]);
    }
    let n = values.len() as f64;
    assert_eq!(values.len(), SIZE * SIZE);
    (error / n, truth / n, values)
}

#[test]
fn a_known_warp_is_registered_back_with_landmarks_exact() {
    let dir = scratch("known");
    let (m, f) = images(&dir);
    let fixed_points = [[20.3, 30.7], [61.25, 44.5], [47.9, 75.1], [75.0, 20.0]];
    let moving_text: String = fixed_points
        .iter()
        .map(|&p| {
            let q = known_map(p);
            format!("{:.17e} {:.17e}\n", q[0], q[1])
        })
        .collect();
    let fixed_text: String = fixed_points
        .iter()
        .map(|p| format!("{} {}\n", p[0], p[1]))
        .collect();
    let lm = write(&dir.join("moving.txt"), &format!("# x y\n{moving_text}"));
    let lf = write(&dir.join("fixed.txt"), &fixed_text);
    let (warped, csv, tif, report, png) = (
        dir.join("warped.png"),
        dir.join("field.csv"),
        dir.join("field.tif"),
        dir.join("report.json"),
        dir.join("picture.png"),
    );
    let pair = format!("{}:{}", s(&lm), s(&lf));
    let base = [
        "register-images",
        s(&m),
        s(&f),
        "--landmarks",
        &pair,
        "-o",
        s(&warped),
        "--field",
    ];
    let with =
        |more: &[&str]| -> Vec<String> { base.iter().chain(more).map(|a| a.to_string()).collect() };
    let args = with(&[s(&csv), "--report", s(&report), "--png", s(&png)]);
    let out = succeed(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.contains("folds 0"), "{out}");
    let r = read_json(&report);
    assert_eq!(r["folds"], 0);
    assert_eq!(r["landmarks"], 4);
    assert!(r["landmark_error_max"].as_f64().unwrap() < 1e-9, "{r}");
    let (before, after) = (
        r["intensity_error_before"].as_f64().unwrap(),
        r["intensity_error_after"].as_f64().unwrap(),
    );
    assert!(after < 0.1 * before, "{before} -> {after}");
    assert!(r["mu_max"].as_f64().unwrap() < 0.9 + 1e-9);
    let (error, truth, values) = field_errors(&csv);
    assert!(
        truth > 2.0 && error < 0.1 * truth,
        "displacement error {error} of {truth}"
    );
    // The warped image keeps the moving image's 16 bits; the picture has four panels.
    let w = image::open(&warped).unwrap();
    assert!(matches!(w, image::DynamicImage::ImageLuma16(_)));
    let p = image::open(&png).unwrap();
    assert!(p.width() > 3 * p.height());
    // Written again as TIFF, the field is the CSV's, in two float channels.
    let args = with(&[s(&tif)]);
    succeed(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let mut decoder = tiff::decoder::Decoder::new(std::fs::File::open(&tif).unwrap()).unwrap();
    assert_eq!(decoder.dimensions().unwrap(), (SIZE as u32, SIZE as u32));
    let tiff::decoder::DecodingResult::F32(data) = decoder.read_image().unwrap() else {
        panic!("the field TIFF is not 32-bit float");
    };
    assert_eq!(data.len(), 2 * SIZE * SIZE);
    for (k, v) in values.iter().enumerate() {
        assert!((data[2 * k] - v[0]).abs() < 1e-5 && (data[2 * k + 1] - v[1]).abs() < 1e-5);
    }
}

#[test]
fn intensity_alone_registers_the_known_warp() {
    let dir = scratch("intensity");
    let (m, f) = images(&dir);
    let (warped, csv, report) = (
        dir.join("warped.tif"),
        dir.join("field.csv"),
        dir.join("report.json"),
    );
    succeed(&[
        "register-images",
        s(&m),
        s(&f),
        "-o",
        s(&warped),
        "--field",
        s(&csv),
        "--report",
        s(&report),
    ]);
    let r = read_json(&report);
    assert_eq!(r["folds"], 0);
    assert_eq!(r["landmarks"], 0);
    let (error, truth, _) = field_errors(&csv);
    assert!(error < 0.1 * truth, "displacement error {error} of {truth}");
    assert!(image::open(&warped).is_ok());
}

#[test]
fn bad_input_is_refused_naming_the_file_and_line() {
    let dir = scratch("bad");
    let (m, f) = images(&dir);
    let out = dir.join("w.png");
    let missing = dir.join("missing.png");
    let e = fail(&["register-images", s(&missing), s(&f), "-o", s(&out)]);
    assert!(e.contains("missing.png"), "{e}");
    let good = write(&dir.join("good.txt"), "20 30\n40 50\n");
    // The error for the landmark files `good.txt` and `name` holding `text`.
    let refused = |name: &str, text: &str| {
        let other = write(&dir.join(name), text);
        let pair = format!("{}:{}", s(&good), s(&other));
        let images = ["register-images", s(&m), s(&f)];
        fail(&[&images[..], &["--landmarks", &pair, "-o", s(&out)]].concat())
    };
    let e = refused("outside.txt", "20 30\n# a comment\n40 96.5\n");
    assert!(
        e.contains("outside.txt:3") && e.contains("outside the image"),
        "{e}"
    );
    let e = refused("three.txt", "20 30\n40 50\n60 70\n");
    assert!(
        e.contains("good.txt lists 2") && e.contains("three.txt lists 3"),
        "{e}"
    );
    let e = refused("garbled.txt", "20 30\n40 fifty\n");
    assert!(e.contains("garbled.txt:2"), "{e}");
    // A fixed landmark on the border cannot be made a mesh vertex: named by file and line.
    let e = refused("border.txt", "20 30\n0.2 50\n");
    assert!(e.contains("border.txt:2") && e.contains("border"), "{e}");
    let e = refused("twice.txt", "20 30\n20 30\n");
    assert!(e.contains("twice.txt:2") && e.contains("line 1"), "{e}");
    let small = dir.join("small.png");
    ImageBuffer::from_pixel(40, 30, Luma([100u8]))
        .save(&small)
        .unwrap();
    let e = fail(&["register-images", s(&small), s(&f), "-o", s(&out)]);
    assert!(e.contains("small.png has 40 by 30 pixels"), "{e}");
    let e = fail(&["register-images", s(&m), s(&f), "-o", s(&dir.join("w.jpg"))]);
    assert!(e.contains("w.jpg"), "{e}");
}

#[test]
fn a_batch_entry_runs_the_registration_of_the_command_line() {
    let dir = scratch("batch");
    let (m, f) = images(&dir);
    let fixed = "30 40\n60 55\n";
    let moving: String = [[30.0, 40.0], [60.0, 55.0]]
        .iter()
        .map(|&p| {
            let q = known_map(p);
            format!("{:.17e} {:.17e}\n", q[0], q[1])
        })
        .collect();
    let pair = format!(
        "{}:{}",
        s(&write(&dir.join("m.txt"), &moving)),
        s(&write(&dir.join("f.txt"), fixed))
    );
    let entry = serde_json::json!({
        "command": "register-images",
        "inputs": [m, f],
        "options": {"landmarks": pair, "mesh_cells": 48},
        "outputs": {"map": "warped.png", "field": "field.csv", "report": "report.json"},
    });
    let manifest = write(&dir.join("jobs.jsonl"), &format!("{entry}\n"));
    let out = dir.join("out");
    succeed(&["batch", s(&manifest), "--out", s(&out)]);
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["ok"], 1, "{summary}");
    let batch = read_json(&out.join("report.json"));
    assert_eq!(summary["jobs"][0]["report"], batch);
    // The same registration on the command line gives the same report and field.
    let (report, csv) = (dir.join("report.json"), dir.join("field.csv"));
    succeed(&[
        "register-images",
        s(&m),
        s(&f),
        "--landmarks",
        &pair,
        "--mesh-cells",
        "48",
        "-o",
        s(&dir.join("warped.png")),
        "--field",
        s(&csv),
        "--report",
        s(&report),
    ]);
    let direct = read_json(&report);
    let timeless = |mut r: serde_json::Value| {
        let fields = r.as_object_mut().unwrap();
        fields.remove("seconds");
        fields.remove("level_seconds");
        r
    };
    assert_eq!(timeless(batch.clone()), timeless(direct));
    assert_eq!(batch["folds"], 0);
    assert_eq!(batch["landmarks"], 2);
    assert_eq!(
        std::fs::read_to_string(out.join("field.csv")).unwrap(),
        std::fs::read_to_string(&csv).unwrap()
    );
}
