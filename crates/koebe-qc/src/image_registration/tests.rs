use super::*;
use std::f64::consts::PI;

/// A smooth test pattern with structure at several scales.
fn pattern(x: f64, y: f64) -> f64 {
    let blob = |cx: f64, cy: f64, r: f64| (-((x - cx).powi(2) + (y - cy).powi(2)) / (r * r)).exp();
    0.4 + 0.2 * (2.0 * PI * x / 37.0).sin() * (2.0 * PI * y / 29.0).cos()
        + 0.5 * blob(30.0, 40.0, 12.0)
        - 0.3 * blob(70.0, 60.0, 9.0)
        + 0.25 * blob(55.0, 20.0, 6.0)
}

/// A smooth diffeomorphism of the `size` square that keeps each side on its line: up to
/// `amplitude` pixels of displacement.
fn known_map(p: [f64; 2], size: usize, amplitude: f64) -> [f64; 2] {
    let (s, t) = (p[0] / (size - 1) as f64, p[1] / (size - 1) as f64);
    let bump = (PI * s).sin() * (PI * t).sin();
    [
        p[0] + amplitude * bump * (PI * t).cos().mul_add(0.5, 0.5),
        p[1] - amplitude * bump * (2.0 * PI * s).sin() * 0.8,
    ]
}

/// The moving image, the fixed image `moving(known_map(x))` and the map.
fn problem(size: usize, amplitude: f64) -> (GreyImage, GreyImage) {
    let moving = GreyImage::from_fn(size, size, pattern).unwrap();
    let fixed = GreyImage::from_fn(size, size, |x, y| {
        let q = known_map([x, y], size, amplitude);
        pattern(q[0], q[1])
    })
    .unwrap();
    (moving, fixed)
}

/// Mean distance over the pixels between the registration's map and the known map.
fn displacement_error(r: &ImageRegistration, size: usize, amplitude: f64) -> (f64, f64) {
    let field = r.displacement_field();
    let (mut error, mut truth) = (0.0, 0.0);
    for (k, d) in field.iter().enumerate() {
        let p = [(k % size) as f64, (k / size) as f64];
        let q = known_map(p, size, amplitude);
        error += (p[0] + d[0] - q[0]).hypot(p[1] + d[1] - q[1]);
        truth += (q[0] - p[0]).hypot(q[1] - p[1]);
    }
    (error / field.len() as f64, truth / field.len() as f64)
}

#[test]
fn a_known_smooth_warp_is_registered_back() {
    let (size, amplitude) = (96, 8.0);
    let (moving, fixed) = problem(size, amplitude);
    let options = ImageRegistrationOptions::default();
    let r = register_images(&moving, &fixed, &[], &options).unwrap();
    let rep = &r.report;
    let (error, truth) = displacement_error(&r, size, amplitude);
    eprintln!("{rep:?} displacement error {error} of {truth}");
    assert_eq!(rep.folds, 0);
    assert!(rep.mu_max < options.max_modulus + 1e-9);
    assert!(
        truth > 2.0,
        "the known map moves pixels by {truth} on average"
    );
    assert_registered_back(rep, error, truth);
    // The smoothing of the step and of mu resolves what the intensities leave open (a flat
    // region, motion along an edge): within 6% of the known displacement (4.9% with the default
    // smoothing; 9.6% with the former 2 and 1 rounds).
    assert!(
        error < 0.06 * truth,
        "mean displacement error {error} of {truth}"
    );
    assert!(rep.level_sizes.len() >= 2 && rep.level_sizes.last() == Some(&[size, size]));
}

/// The map within a tenth of the known displacement, the intensity error down tenfold.
fn assert_registered_back(rep: &ImageRegistrationReport, error: f64, truth: f64) {
    assert!(
        error < 0.1 * truth,
        "mean displacement error {error} of {truth}"
    );
    assert!(
        rep.intensity_error_after < 0.1 * rep.intensity_error_before,
        "{} -> {}",
        rep.intensity_error_before,
        rep.intensity_error_after
    );
}

/// Four landmarks of the 96-pixel problem (points divided by `scale` for a larger drawing of it)
/// at their images under the known map.
fn four_landmarks(size: usize, amplitude: f64, scale: f64) -> Vec<ImageLandmark> {
    [[20.3, 30.7], [61.25, 44.5], [47.9, 75.1], [75.0, 20.0]]
        .iter()
        .map(|&p| {
            let p = [p[0] / scale, p[1] / scale];
            ImageLandmark {
                fixed: p,
                moving: known_map(p, size, amplitude),
            }
        })
        .collect()
}

/// The registration with default options and its mean distance from the known map (and the
/// known mean displacement).
fn registered(
    moving: &GreyImage,
    fixed: &GreyImage,
    landmarks: &[ImageLandmark],
    size: usize,
    amplitude: f64,
) -> (ImageRegistration, f64, f64) {
    let r = register_images(
        moving,
        fixed,
        landmarks,
        &ImageRegistrationOptions::default(),
    )
    .unwrap();
    let (error, truth) = displacement_error(&r, size, amplitude);
    eprintln!("{:?} displacement error {error} of {truth}", r.report);
    (r, error, truth)
}

#[test]
fn landmarks_are_matched_exactly() {
    let (size, amplitude) = (96, 8.0);
    let (moving, fixed) = problem(size, amplitude);
    let landmarks = four_landmarks(size, amplitude, 1.0);
    let (r, error, truth) = registered(&moving, &fixed, &landmarks, size, amplitude);
    let rep = &r.report;
    assert!(rep.landmark_error_max < 1e-9, "{}", rep.landmark_error_max);
    for l in &landmarks {
        let q = r.map_point(l.fixed);
        assert!((q[0] - l.moving[0]).hypot(q[1] - l.moving[1]) < 1e-9);
    }
    assert_eq!(rep.folds, 0);
    assert!(
        error < 0.1 * truth,
        "mean displacement error {error} of {truth}"
    );
}

#[test]
fn bad_input_is_refused_with_the_landmark_named() {
    let (moving, fixed) = problem(40, 2.0);
    let options = ImageRegistrationOptions::default();
    let outside = [ImageLandmark {
        moving: [10.0, 10.0],
        fixed: [10.0, 41.0],
    }];
    let e = register_images(&moving, &fixed, &outside, &options).unwrap_err();
    assert!(
        e.to_string()
            .contains("landmark 1 of the fixed image: (10, 41) is outside the image ([0, 39]"),
        "{e}"
    );
    let twice = [
        ImageLandmark {
            moving: [10.0, 10.0],
            fixed: [12.0, 12.0],
        },
        ImageLandmark {
            moving: [20.0, 10.0],
            fixed: [12.0, 12.0],
        },
    ];
    let e = register_images(&moving, &fixed, &twice, &options).unwrap_err();
    assert!(
        matches!(
            e,
            QcError::InvalidImageLandmark {
                index: 1,
                image: "fixed",
                ..
            }
        ),
        "{e}"
    );
    let near_border = [ImageLandmark {
        moving: [0.1, 10.0],
        fixed: [0.1, 10.0],
    }];
    let e = register_images(&moving, &fixed, &near_border, &options).unwrap_err();
    assert!(e.to_string().contains("of the border"), "{e}");
    let small = GreyImage::from_fn(30, 40, pattern).unwrap();
    let e = register_images(&small, &fixed, &[], &options).unwrap_err();
    assert!(e.to_string().contains("one size"), "{e}");
}

/// The 96-pixel problem drawn at 1024 by 1024 pixels (the pattern and the warp scaled with the
/// image): coarse to fine over six levels, the finest mesh at its default cap of 256 cells a side
/// (4 pixels a cell). The field must stay within the same tenth of the known displacement as at
/// 96 pixels, with four landmarks exact and no fold.
#[test]
#[ignore = "1024^2 pixels: a few minutes unoptimized; runs with the extended suite"]
fn a_1024_pixel_pair_is_registered_back_on_the_capped_mesh() {
    let size = 1024;
    let scale = 96.0 / size as f64;
    let amplitude = 8.0 / scale;
    let moving = GreyImage::from_fn(size, size, |x, y| pattern(x * scale, y * scale)).unwrap();
    let fixed = GreyImage::from_fn(size, size, |x, y| {
        let q = known_map([x, y], size, amplitude);
        pattern(q[0] * scale, q[1] * scale)
    })
    .unwrap();
    let landmarks = four_landmarks(size, amplitude, scale);
    let (r, error, truth) = registered(&moving, &fixed, &landmarks, size, amplitude);
    let rep = &r.report;
    assert_eq!(rep.mesh_vertices, 257 * 257);
    assert_eq!(rep.folds, 0);
    assert!(rep.landmark_error_max < 1e-9, "{}", rep.landmark_error_max);
    assert_registered_back(rep, error, truth);
}
