//! Landmark and intensity registration of two grey images by quasiconformal maps on a
//! triangulated image grid, coarse to fine (Lam, Lui, "Landmark- and intensity-based
//! registration with large deformations via quasi-conformal maps", SIAM J. Imaging Sciences
//! 7(4), 2014: the QCIR algorithm; DESIGN section 4, "Registration").
//!
//! The map `phi` takes the fixed image's domain `[0, width - 1] x [0, height - 1]` into the
//! moving image's; the warped image is `moving(phi(x))` and should look like `fixed(x)`. At each
//! level of an image pyramid (coarsest first), on a grid mesh whose vertices include the fixed
//! image's landmarks, one iteration is:
//! 1. a demons step (Thirion 1998; Vercauteren et al. 2009, equation 5, the symmetric
//!    gradient): per pixel `u = d g / (|g|^2 + alpha^2 d^2)` with `d = fixed - warped` and `g`
//!    the mean of the fixed and warped gradients, so `|u| <= 1 / (2 alpha)` pixels of the level;
//!    `u` is gathered onto the mesh vertices by the hat functions and smoothed there;
//! 2. the Beltrami coefficient `mu` of `phi + u`, smoothed (face to vertex to face averaging)
//!    and chopped below 1 (the QCIR paper's section 4.2: this keeps the map a diffeomorphism);
//! 3. the Linear Beltrami Solver with that `mu`, the landmarks fixed at their moving-image
//!    points and the image's sides sliding along themselves, gives the next `phi`.
//!
//! A level stops when the mean intensity error stops falling by more than the tolerance (or
//! after its most iterations); the next level's mesh starts from the coarse map interpolated and
//! made to satisfy the constraints by one more solve. The first map is the landmark-only
//! solve with `mu = 0`.

mod grid;
mod image;

pub use image::GreyImage;

use crate::beltrami::signed_area;
use crate::error::QcError;
use crate::lbs::{BeltramiSolver, MapConstraints};
use crate::teichmuller::{
    beltrami_coefficient_or_folded, chop, count_folds, modulus_statistics, Smoother,
};
use grid::{snap_error, ImageGrid};
use koebe_linalg::Complex64;
use rayon::prelude::*;
use serde::Serialize;

/// A landmark pair: a point of the moving image and the point of the fixed image it belongs at
/// (pixels, `(column, row)` with pixel centres at whole numbers).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ImageLandmark {
    /// The point in the moving image.
    pub moving: [f64; 2],
    /// The point in the fixed image.
    pub fixed: [f64; 2],
}

/// Options of [`register_images`].
#[derive(Clone, Debug, PartialEq)]
pub struct ImageRegistrationOptions {
    /// Most pyramid levels (the finest image counts as one).
    pub levels: usize,
    /// The pyramid stops at the first level whose longer side has at most this many pixels.
    pub coarsest_side: usize,
    /// Mesh cells along the longer side at the finest level (at most one a pixel of a level).
    pub mesh_cells: usize,
    /// Most iterations per level.
    pub iterations: usize,
    /// A level stops when an iteration lowers its mean intensity error by less than this
    /// fraction.
    pub tolerance: f64,
    /// The demons `alpha`: a step moves at most `1 / (2 alpha)` pixels of its level.
    pub alpha: f64,
    /// Rounds of neighbour averaging of the demons step on the mesh (its regularization).
    pub step_smoothing: usize,
    /// Rounds of face-vertex-face averaging of `mu` per iteration.
    pub mu_smoothing: usize,
    /// Largest `|mu|` handed to the solver.
    pub max_modulus: f64,
}

impl Default for ImageRegistrationOptions {
    fn default() -> Self {
        Self {
            levels: 6,
            coarsest_side: 48,
            mesh_cells: 256,
            iterations: 60,
            tolerance: 1e-3,
            alpha: 1.0,
            step_smoothing: 6,
            mu_smoothing: 3,
            max_modulus: 0.9,
        }
    }
}

/// How an image registration came out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImageRegistrationReport {
    /// Folded faces of the final map (0: a piecewise linear homeomorphism).
    pub folds: usize,
    /// Area-weighted mean of `|mu|` of the final map.
    pub mu_mean: f64,
    /// Largest `|mu|` of the final map.
    pub mu_max: f64,
    /// Largest and mean distance (pixels of the moving image) from a fixed landmark's image to
    /// its moving landmark; 0 without landmarks.
    pub landmark_error_max: f64,
    /// See `landmark_error_max`.
    pub landmark_error_mean: f64,
    /// Mean absolute difference of the moving and fixed images.
    pub intensity_error_before: f64,
    /// Mean absolute difference of the warped and fixed images.
    pub intensity_error_after: f64,
    /// Iterations made, over all levels.
    pub iterations: usize,
    /// Iterations per level, the coarsest first.
    pub iterations_per_level: Vec<usize>,
    /// Pixels of each level's image (width, height), the coarsest first.
    pub level_sizes: Vec<[usize; 2]>,
    /// Wall seconds spent on each level (mesh, solves and image work), the coarsest first.
    pub level_seconds: Vec<f64>,
    /// Mesh vertices and faces at the finest level.
    pub mesh_vertices: usize,
    /// See `mesh_vertices`.
    pub mesh_faces: usize,
}

/// The result of [`register_images`]: the map on the finest grid and its report.
#[derive(Clone, Debug)]
pub struct ImageRegistration {
    width: usize,
    height: usize,
    grid: ImageGrid,
    map: Vec<[f64; 2]>,
    mu: Vec<Complex64>,
    /// How it came out.
    pub report: ImageRegistrationReport,
}

impl ImageRegistration {
    /// The grid's vertices in the fixed image (pixels), #V by 2.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.grid.points
    }

    /// The grid's triangles, #F by 3.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.grid.triangles
    }

    /// The image of every grid vertex in the moving image, #V by 2.
    pub fn map(&self) -> &[[f64; 2]] {
        &self.map
    }

    /// The Beltrami coefficient of the map per face.
    pub fn mu(&self) -> &[Complex64] {
        &self.mu
    }

    /// The image of a point of the fixed image (clamped to it) in the moving image.
    pub fn map_point(&self, p: [f64; 2]) -> [f64; 2] {
        self.grid.evaluate(&self.map, p)
    }

    /// The displacement field per pixel of the fixed image (row-major): pixel `x` of the warped
    /// image is the moving image at `x + field[x]`.
    pub fn displacement_field(&self) -> Vec<[f64; 2]> {
        let centres = pixel_centres(self.width, self.height);
        let mapped = self.grid.interpolate(&self.map, &centres);
        mapped
            .iter()
            .zip(&centres)
            .map(|(q, p)| [q[0] - p[0], q[1] - p[1]])
            .collect()
    }

    /// `image(phi(x))` at every pixel `x` of the fixed image, by bilinear sampling.
    ///
    /// Fails with [`QcError::InvalidArgument`] unless `image` has the fixed image's size.
    pub fn warp(&self, image: &GreyImage) -> Result<GreyImage, QcError> {
        if (image.width(), image.height()) != (self.width, self.height) {
            return Err(QcError::InvalidArgument(format!(
                "the image to warp has {} by {} pixels, the registration {} by {}",
                image.width(),
                image.height(),
                self.width,
                self.height
            )));
        }
        let centres = pixel_centres(self.width, self.height);
        let pixels = self
            .grid
            .interpolate(&self.map, &centres)
            .par_iter()
            .map(|q| image.sample(q[0], q[1]).0)
            .collect();
        GreyImage::new(self.width, self.height, pixels)
    }

    /// `|mu|` of the face holding each pixel centre of the fixed image (row-major).
    pub fn mu_modulus_per_pixel(&self) -> Vec<f64> {
        pixel_centres(self.width, self.height)
            .par_iter()
            .map(|&p| self.mu[self.grid.locate(p).0].norm())
            .collect()
    }
}

/// Registers `moving` onto `fixed` (same size) with `landmarks` matched exactly; see the module
/// documentation.
///
/// Fails with [`QcError::InvalidArgument`] for images of different sizes or options out of
/// range, with [`QcError::InvalidImageLandmark`] for a landmark outside its image, two landmarks
/// on one fixed point, or a fixed landmark the finest mesh cannot make a vertex (within a cell of
/// the border, or crowded by another), and as [`BeltramiSolver::solve`].
pub fn register_images(
    moving: &GreyImage,
    fixed: &GreyImage,
    landmarks: &[ImageLandmark],
    options: &ImageRegistrationOptions,
) -> Result<ImageRegistration, QcError> {
    let (width, height) = (fixed.width(), fixed.height());
    if (moving.width(), moving.height()) != (width, height) {
        return Err(QcError::InvalidArgument(format!(
            "the moving image has {} by {} pixels and the fixed image {width} by {height}: they \
             must have one size",
            moving.width(),
            moving.height()
        )));
    }
    check_options(options)?;
    check_landmarks(landmarks, width, height)?;
    let moving_levels = image::pyramid(moving, options.levels, options.coarsest_side);
    let fixed_levels = image::pyramid(fixed, moving_levels.len(), options.coarsest_side);
    let fixed_points: Vec<[f64; 2]> = landmarks.iter().map(|l| l.fixed).collect();
    let mut state: Option<(ImageGrid, Vec<[f64; 2]>)> = None;
    let mut iterations_per_level = Vec::new();
    let mut level_sizes = Vec::new();
    let mut level_seconds = Vec::new();
    for level in (0..moving_levels.len()).rev() {
        let clock = std::time::Instant::now();
        let scale = (1usize << level) as f64;
        let (m, f) = (&moving_levels[level], &fixed_levels[level]);
        let cells = options.mesh_cells.min(m.width().max(m.height()) - 1);
        let mut grid = ImageGrid::new(width, height, cells);
        let snapped = grid.snap(&fixed_points);
        let cell_size = (width - 1) as f64 / grid.cells()[0] as f64;
        let mut pins = Vec::new();
        for (s, l) in snapped.iter().zip(landmarks) {
            match s {
                Ok(v) => pins.push((*v, l.moving)),
                Err(e) if level == 0 => return Err(snap_error(e, &fixed_points, cell_size)),
                Err(_) => {}
            }
        }
        let (boundary, corners) = grid.boundary();
        let constraints =
            MapConstraints::rectangle(&boundary, corners, (width - 1) as f64, (height - 1) as f64)?
                .with_landmarks(&pins)?;
        // The rectangle's corners are at the origin of the solver's frame, as the image's are.
        let mut solver = BeltramiSolver::new(&grid.points, &grid.triangles, &constraints)?;
        let start_mu = match &state {
            None => vec![Complex64::new(0.0, 0.0); grid.triangles.len()],
            Some((coarse, map)) => {
                let guess = coarse.interpolate(map, &grid.points);
                beltrami_coefficient_or_folded(&grid.points, &grid.triangles, &guess)?
                    .into_iter()
                    .map(|m| chop(m, options.max_modulus))
                    .collect()
            }
        };
        let mut map = solver.solve(&start_mu)?;
        let level_state = Level {
            grid: &grid,
            moving: m,
            fixed: f,
            scale,
            smoother: Smoother::new(grid.points.len(), &grid.triangles, &solver.face_areas()),
            neighbours: grid.neighbours(),
        };
        let mut error = level_state.intensity_error(&map);
        let mut done = 0;
        while done < options.iterations {
            let step = level_state.demons_step(&map, options);
            let candidate: Vec<[f64; 2]> = map
                .iter()
                .zip(&step)
                .map(|(p, u)| [p[0] + u[0], p[1] + u[1]])
                .collect();
            let mut nu = beltrami_coefficient_or_folded(&grid.points, &grid.triangles, &candidate)?;
            for _ in 0..options.mu_smoothing {
                nu = level_state.smoother.smooth(&nu);
            }
            nu.par_iter_mut()
                .for_each(|m| *m = chop(*m, options.max_modulus));
            let next = solver.solve(&nu)?;
            let next_error = level_state.intensity_error(&next);
            done += 1;
            let folded = count_folds(&next, &grid.triangles) > 0;
            if folded || next_error > error {
                break;
            }
            let gain = (error - next_error) / error.max(f64::MIN_POSITIVE);
            map = next;
            error = next_error;
            if gain < options.tolerance {
                break;
            }
        }
        iterations_per_level.push(done);
        level_sizes.push([m.width(), m.height()]);
        level_seconds.push(clock.elapsed().as_secs_f64());
        state = Some((grid, map));
    }
    let Some((grid, map)) = state else {
        return Err(QcError::InvalidArgument("no pyramid level".into()));
    };
    let levels = Levels {
        iterations: iterations_per_level,
        sizes: level_sizes,
        seconds: level_seconds,
    };
    finish(moving, fixed, landmarks, grid, map, levels)
}

/// The report and result from the finest level's grid and map.
fn finish(
    moving: &GreyImage,
    fixed: &GreyImage,
    landmarks: &[ImageLandmark],
    grid: ImageGrid,
    map: Vec<[f64; 2]>,
    levels: Levels,
) -> Result<ImageRegistration, QcError> {
    let mu = beltrami_coefficient_or_folded(&grid.points, &grid.triangles, &map)?;
    let areas: Vec<f64> = grid
        .triangles
        .iter()
        .map(|t| signed_area(&grid.points, t))
        .collect();
    let (mu_mean, _, mu_max) = modulus_statistics(&mu, &areas);
    let errors: Vec<f64> = landmarks
        .iter()
        .map(|l| {
            let q = grid.evaluate(&map, l.fixed);
            (q[0] - l.moving[0]).hypot(q[1] - l.moving[1])
        })
        .collect();
    let mut result = ImageRegistration {
        width: fixed.width(),
        height: fixed.height(),
        report: ImageRegistrationReport {
            folds: count_folds(&map, &grid.triangles),
            mu_mean,
            mu_max,
            landmark_error_max: errors.iter().copied().fold(0.0, f64::max),
            landmark_error_mean: errors.iter().fold(0.0, |a, e| a + e) / errors.len().max(1) as f64,
            intensity_error_before: moving.mean_abs_difference(fixed),
            intensity_error_after: 0.0,
            iterations: levels.iterations.iter().sum(),
            iterations_per_level: levels.iterations,
            level_sizes: levels.sizes,
            level_seconds: levels.seconds,
            mesh_vertices: grid.points.len(),
            mesh_faces: grid.triangles.len(),
        },
        grid,
        map,
        mu,
    };
    result.report.intensity_error_after = result.warp(moving)?.mean_abs_difference(fixed);
    Ok(result)
}

/// What each level did, the coarsest first.
struct Levels {
    iterations: Vec<usize>,
    sizes: Vec<[usize; 2]>,
    seconds: Vec<f64>,
}

/// One pyramid level: its images, its grid and the smoothing operators.
struct Level<'a> {
    grid: &'a ImageGrid,
    moving: &'a GreyImage,
    fixed: &'a GreyImage,
    /// Finest-image pixels per pixel of this level.
    scale: f64,
    smoother: Smoother,
    neighbours: Vec<Vec<u32>>,
}

impl Level<'_> {
    /// The point of the finest image at the centre of this level's pixel `(i, j)`.
    fn finest(&self, i: usize, j: usize) -> [f64; 2] {
        let offset = 0.5 * (self.scale - 1.0);
        [
            i as f64 * self.scale + offset,
            j as f64 * self.scale + offset,
        ]
    }

    /// A point of the finest image in this level's pixel coordinates.
    fn level_point(&self, p: [f64; 2]) -> [f64; 2] {
        let offset = 0.5 * (self.scale - 1.0);
        [(p[0] - offset) / self.scale, (p[1] - offset) / self.scale]
    }

    /// Per level pixel (row-major): its point in the finest image, clamped to the image.
    fn pixel_points(&self) -> Vec<[f64; 2]> {
        let (w, h) = (self.fixed.width(), self.fixed.height());
        let last = self.grid.points[self.grid.points.len() - 1];
        (0..w * h)
            .map(|k| {
                let p = self.finest(k % w, k / w);
                [p[0].min(last[0]), p[1].min(last[1])]
            })
            .collect()
    }

    /// Mean of `|fixed - moving(map)|` over this level's pixels.
    fn intensity_error(&self, map: &[[f64; 2]]) -> f64 {
        let points = self.pixel_points();
        let total: f64 = points
            .par_iter()
            .zip(self.fixed.pixels())
            .map(|(&p, &f)| {
                let q = self.level_point(self.grid.evaluate(map, p));
                (f - self.moving.sample(q[0], q[1]).0).abs()
            })
            .sum();
        total / points.len() as f64
    }

    /// The demons step per grid vertex (finest-image pixels): the per-pixel force gathered by
    /// the hat functions, then smoothed over the grid's neighbours.
    fn demons_step(&self, map: &[[f64; 2]], options: &ImageRegistrationOptions) -> Vec<[f64; 2]> {
        let points = self.pixel_points();
        let w = self.fixed.width();
        let forces: Vec<(usize, [f64; 3], [f64; 2])> = points
            .par_iter()
            .enumerate()
            .map(|(k, &p)| {
                let (face, b) = self.grid.locate(p);
                let q = self.level_point(self.grid.evaluate(map, p));
                let (warped, gm) = self.moving.sample(q[0], q[1]);
                let (fv, gf) = self.fixed.sample((k % w) as f64, (k / w) as f64);
                let d = fv - warped;
                let g = [0.5 * (gm[0] + gf[0]), 0.5 * (gm[1] + gf[1])];
                let denominator = g[0] * g[0] + g[1] * g[1] + options.alpha.powi(2) * d * d;
                let u = if denominator > 0.0 {
                    [
                        self.scale * d * g[0] / denominator,
                        self.scale * d * g[1] / denominator,
                    ]
                } else {
                    [0.0, 0.0]
                };
                (face, b, u)
            })
            .collect();
        let n = self.grid.points.len();
        let (mut sum, mut weight) = (vec![[0.0; 2]; n], vec![0.0; n]);
        for (face, b, u) in forces {
            for (k, &v) in self.grid.triangles[face].iter().enumerate() {
                let v = v as usize;
                sum[v][0] += b[k] * u[0];
                sum[v][1] += b[k] * u[1];
                weight[v] += b[k];
            }
        }
        let mut step: Vec<[f64; 2]> = sum
            .iter()
            .zip(&weight)
            .map(|(s, &w)| {
                if w > 0.0 {
                    [s[0] / w, s[1] / w]
                } else {
                    [0.0, 0.0]
                }
            })
            .collect();
        for _ in 0..options.step_smoothing {
            step = self
                .neighbours
                .par_iter()
                .enumerate()
                .map(|(v, around)| {
                    let mut s = step[v];
                    for &w in around {
                        s[0] += step[w as usize][0];
                        s[1] += step[w as usize][1];
                    }
                    let count = (around.len() + 1) as f64;
                    [s[0] / count, s[1] / count]
                })
                .collect();
        }
        step
    }
}

/// Pixel centres `(x, y)` of a `width` by `height` image, row-major.
fn pixel_centres(width: usize, height: usize) -> Vec<[f64; 2]> {
    (0..width * height)
        .map(|k| [(k % width) as f64, (k / width) as f64])
        .collect()
}

/// Fails with [`QcError::InvalidArgument`] for options out of range.
fn check_options(o: &ImageRegistrationOptions) -> Result<(), QcError> {
    let bad = |what: String| Err(QcError::InvalidArgument(what));
    if o.levels == 0 {
        return bad("levels must be at least 1".into());
    }
    if o.mesh_cells < 2 {
        return bad(format!("mesh_cells {} must be at least 2", o.mesh_cells));
    }
    if !(o.max_modulus > 0.0 && o.max_modulus < 1.0) {
        return bad(format!("max_modulus {} must lie in (0, 1)", o.max_modulus));
    }
    if !(o.alpha > 0.0 && o.alpha.is_finite()) {
        return bad(format!("alpha {} must be positive", o.alpha));
    }
    if o.tolerance.is_nan() || o.tolerance < 0.0 {
        return bad(format!("tolerance {} must be at least 0", o.tolerance));
    }
    Ok(())
}

/// Fails with [`QcError::InvalidImageLandmark`] for a landmark outside its image or two
/// landmarks on one point of the fixed image.
fn check_landmarks(
    landmarks: &[ImageLandmark],
    width: usize,
    height: usize,
) -> Result<(), QcError> {
    let (xmax, ymax) = ((width - 1) as f64, (height - 1) as f64);
    for (index, l) in landmarks.iter().enumerate() {
        for (p, image) in [(l.moving, "moving"), (l.fixed, "fixed")] {
            if !(p[0] >= 0.0 && p[0] <= xmax && p[1] >= 0.0 && p[1] <= ymax) {
                return Err(QcError::InvalidImageLandmark {
                    index,
                    image,
                    reason: format!(
                        "({}, {}) is outside the image ([0, {xmax}] x [0, {ymax}] pixels)",
                        p[0], p[1]
                    ),
                });
            }
        }
        if let Some(j) = landmarks[..index].iter().position(|o| o.fixed == l.fixed) {
            return Err(QcError::InvalidImageLandmark {
                index,
                image: "fixed",
                reason: format!(
                    "({}, {}) is also landmark {}",
                    l.fixed[0],
                    l.fixed[1],
                    j + 1
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
