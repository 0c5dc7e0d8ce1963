//! The `register-images` job: two grey images of one size put into correspondence by a landmark
//! and intensity quasiconformal map (koebe-qc's [`register_images`]), the moving image warped onto
//! the fixed one, and the report `koebe register-images --report` writes: the registration's own
//! report, as it serializes, followed by the images' names and size, the landmark count and the
//! seconds the registration took.
//!
//! The `koebe` program reads the image and landmark files and writes the warped image and the
//! field; the Python package passes arrays. Both call [`register_image_pair`], so the
//! registration, the warp and the report are made in one place.

use crate::error::JobError;
use crate::register::{with_head, RegisterPair};
use koebe_qc::ImageRegistrationOptions;
use koebe_qc::{register_images, GreyImage, ImageLandmark, ImageRegistration};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::time::Instant;

/// The options of `register-images` a caller may set (long flag names, `-` written `_`); the
/// others take [`ImageRegistrationOptions`]' defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct RegisterImagesOptions {
    /// Mesh cells along the image's longer side at the finest level.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = ImageRegistrationOptions::default().mesh_cells))]
    pub mesh_cells: usize,
    /// Most pyramid levels (the full-size image counts as one).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = ImageRegistrationOptions::default().levels))]
    pub levels: usize,
    /// Most iterations per level.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = ImageRegistrationOptions::default().iterations))]
    pub iterations: usize,
    /// Largest |mu| the map may have (below 1).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = ImageRegistrationOptions::default().max_modulus))]
    pub max_modulus: f64,
}

impl Default for RegisterImagesOptions {
    fn default() -> Self {
        let d = ImageRegistrationOptions::default();
        Self {
            mesh_cells: d.mesh_cells,
            levels: d.levels,
            iterations: d.iterations,
            max_modulus: d.max_modulus,
        }
    }
}

impl RegisterImagesOptions {
    /// The library's options: these four set, the rest at their defaults.
    pub fn registration_options(&self) -> ImageRegistrationOptions {
        ImageRegistrationOptions {
            mesh_cells: self.mesh_cells,
            levels: self.levels,
            iterations: self.iterations,
            max_modulus: self.max_modulus,
            ..ImageRegistrationOptions::default()
        }
    }
}

/// The images and landmarks of one image registration.
#[derive(Clone, Copy, Debug)]
pub struct RegisterImagesInput<'a> {
    /// The image that is warped (`from`) and the image it is warped onto (`onto`, the same
    /// size).
    pub images: RegisterPair<'a, GreyImage>,
    /// Landmark pairs, matched exactly.
    pub landmarks: &'a [ImageLandmark],
}

/// A finished image registration, the warped image and the report.
#[derive(Clone, Debug)]
pub struct RegisterImagesOutcome {
    /// The map on the finest grid.
    pub registration: ImageRegistration,
    /// The moving image warped onto the fixed image's grid.
    pub warped: GreyImage,
    /// The report of `koebe register-images --report`.
    pub report: Value,
    /// Seconds the registration and the warp took (also the report's `seconds`).
    pub seconds: f64,
}

/// Registers `input.moving` onto `input.fixed`, warps the moving image and builds the report.
///
/// Fails with [`JobError::Qc`] as [`register_images`] does: images of different sizes, options
/// out of range, a landmark outside its image or on a point another landmark holds.
pub fn register_image_pair(
    input: &RegisterImagesInput<'_>,
    options: &RegisterImagesOptions,
) -> Result<RegisterImagesOutcome, JobError> {
    let (moving, fixed) = (input.images.from, input.images.onto);
    let start = Instant::now();
    let registration = register_images(
        moving,
        fixed,
        input.landmarks,
        &options.registration_options(),
    )?;
    let warped = registration.warp(moving)?;
    let seconds = start.elapsed().as_secs_f64();
    let head = json!({
        "command": "register-images",
        "moving": input.images.names[0],
        "fixed": input.images.names[1],
        "width": fixed.width(),
        "height": fixed.height(),
        "landmarks": input.landmarks.len(),
        "seconds": seconds,
    });
    Ok(RegisterImagesOutcome {
        report: with_head(serde_json::to_value(&registration.report)?, head),
        registration,
        warped,
        seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth grey pattern on a `size` square and the same pattern moved by a smooth map that
    /// keeps the sides on their lines.
    fn pair(size: usize) -> (GreyImage, GreyImage, impl Fn([f64; 2]) -> [f64; 2]) {
        let n = (size - 1) as f64;
        let pattern = move |x: f64, y: f64| {
            let blob = |cx: f64, cy: f64, r: f64| {
                (-((x - cx * n).powi(2) + (y - cy * n).powi(2)) / (r * r * n * n)).exp()
            };
            (0.3 + 0.5 * blob(0.35, 0.4, 0.15) + 0.3 * blob(0.7, 0.65, 0.1)).clamp(0.0, 1.0)
        };
        let known = move |p: [f64; 2]| {
            let (s, t) = (p[0] / n, p[1] / n);
            let bump = (std::f64::consts::PI * s).sin() * (std::f64::consts::PI * t).sin();
            [p[0] + 0.05 * n * bump, p[1] - 0.03 * n * bump]
        };
        let grid = |f: &dyn Fn(f64, f64) -> f64| {
            let pixels = (0..size * size)
                .map(|k| f((k % size) as f64, (k / size) as f64))
                .collect();
            GreyImage::new(size, size, pixels).unwrap()
        };
        let moving = grid(&pattern);
        let fixed = grid(&|x, y| {
            let q = known([x, y]);
            pattern(q[0], q[1])
        });
        (moving, fixed, known)
    }

    #[test]
    fn report_has_the_registration_fields_and_the_head_and_the_warp_matches() {
        let (moving, fixed, known) = pair(64);
        let landmarks = [ImageLandmark {
            moving: known([22.0, 25.0]),
            fixed: [22.0, 25.0],
        }];
        let input = RegisterImagesInput {
            images: RegisterPair {
                names: [Some("m.png"), None],
                ..RegisterPair::new(&moving, &fixed)
            },
            landmarks: &landmarks,
        };
        let outcome = register_image_pair(&input, &RegisterImagesOptions::default()).unwrap();
        let r = &outcome.report;
        assert_eq!(r["command"], "register-images");
        assert_eq!(r["moving"], "m.png");
        assert!(r["fixed"].is_null());
        assert_eq!(
            (r["width"].as_u64(), r["height"].as_u64()),
            (Some(64), Some(64))
        );
        assert_eq!(r["landmarks"], 1);
        assert_eq!(r["seconds"].as_f64(), Some(outcome.seconds));
        let fields = serde_json::to_value(&outcome.registration.report).unwrap();
        for (key, value) in fields.as_object().unwrap() {
            assert_eq!(&r[key], value, "{key}");
        }
        assert_eq!(r["folds"], 0);
        assert!(r["landmark_error_max"].as_f64().unwrap() < 1e-9);
        let before = r["intensity_error_before"].as_f64().unwrap();
        let after = r["intensity_error_after"].as_f64().unwrap();
        assert!(after < 0.2 * before, "{before} -> {after}");
        // The warped image is the registration's warp of the moving image.
        assert_eq!(outcome.warped, outcome.registration.warp(&moving).unwrap());
        // Images of two sizes are refused by the registration, through the job's error.
        let small = GreyImage::new(8, 8, vec![0.5; 64]).unwrap();
        let err = register_image_pair(
            &RegisterImagesInput {
                images: RegisterPair::new(&small, &fixed),
                ..input
            },
            &RegisterImagesOptions::default(),
        )
        .unwrap_err();
        assert!(err.to_string().contains("one size"), "{err}");
    }

    #[test]
    fn options_read_as_a_job_writes_them_and_refuse_unknown_names() {
        let options: RegisterImagesOptions =
            serde_json::from_value(json!({"mesh_cells": 32, "max_modulus": 0.5})).unwrap();
        assert_eq!(options.mesh_cells, 32);
        assert_eq!(options.levels, ImageRegistrationOptions::default().levels);
        let library = options.registration_options();
        assert_eq!((library.mesh_cells, library.max_modulus), (32, 0.5));
        assert_eq!(library.alpha, ImageRegistrationOptions::default().alpha);
        let err = serde_json::from_value::<RegisterImagesOptions>(json!({"cells": 3})).unwrap_err();
        assert!(err.to_string().contains("cells"), "{err}");
    }
}
