//! When a map cannot be held in double precision: the refusal that says so, with the range
//! measured.

use crate::error::JobError;
use koebe_conformal::distortion::Distortion;

/// The conformal factor range (largest over smallest scale of a face) past which a map's faces
/// are finer than double precision resolves beside the map's extent: `2^52`, one unit in the
/// last place of a coordinate of the size of the image.
const RESOLVED_RANGE: f64 = 4.503_599_627_370_496e15;

/// The refusal of a map (`what`, of `label`) that is not bijective because double precision
/// cannot hold it: its per-face scales (the square root of each face's image area over its
/// area, both as shares of the totals) span more than [`RESOLVED_RANGE`] over the faces it
/// resolves, and some faces are flipped or of zero area. Names the maps that do hold such a
/// mesh (`advice`). `None` when the map is bijective or its scales are within range (its folds
/// are then the map's own, and it is returned as it is).
pub(crate) fn beyond_double_precision(
    what: &str,
    label: &str,
    distortion: &Distortion,
    advice: &str,
) -> Option<JobError> {
    let d = &distortion.report;
    if d.bijective {
        return None;
    }
    let (lo, hi) = distortion
        .per_face
        .log_area_ratio
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    // Lengths scale as the square root of areas.
    let range = (0.5 * (hi - lo)).exp();
    // A NaN range (no finite face) is no evidence either.
    if range.is_nan() || range <= RESOLVED_RANGE {
        return None;
    }
    let bad = d.flipped_faces + d.degenerate_faces;
    Some(JobError::NotConverged(format!(
        "the {what} of {label} cannot be held in double precision: its scale spans {:.0} orders \
         of magnitude over the faces it resolves (conformal factors from {:.1e} to {:.1e} of \
         the mean), past the 15.7 that double precision holds beside the map's extent, and {bad} \
         of its {} faces are flipped or of zero area ({} flipped, {} degenerate); {advice}",
        range.log10(),
        (0.5 * lo).exp(),
        (0.5 * hi).exp(),
        d.faces,
        d.flipped_faces,
        d.degenerate_faces,
    )))
}
