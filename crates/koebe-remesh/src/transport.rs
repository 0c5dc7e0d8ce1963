//! Adaptive sizing by the curvature-sensitive map (issue item 2; the pipeline of Gu's talk on
//! computational conformal geometry, Su, Zeng, Shi, Wang, Sun, Gu, "Area preserving brain
//! mapping", CVPR 2013).
//!
//! Each chart is mapped onto the unit disk by the optimal transport of the measure
//! `mu = e^{2 lambda} dx dy + c |K| dx dy` (area element plus `c` times the absolute Gaussian
//! curvature measure, both normalized to total 1) to the uniform one
//! ([`koebe_conformal::transport::area_preserving_map`]). Points spread uniformly on that disk,
//! spacing `s`, sample the surface with density proportional to `mu`: a surface patch of area
//! `a_3D` whose image has area `a_T` holds `a_T / s^2` of them (up to the lattice constant), so
//! its edge length is `s sqrt(a_3D / a_T)`. The size factor of a chart vertex is therefore
//! `sqrt((pi / A) a_3D / a_T)` over the faces around it, `A` the chart's area: 1 everywhere at
//! `c = 0`, `sqrt(1 + c)` on flat ground and smaller where the surface bends, and a target
//! length `h` at factor 1 is the spacing `s = h sqrt(pi / A)` on the disk. The vertex density on
//! the surface is then proportional to `1 / A + c |K| / K_tot`, `K_tot` the chart's total
//! absolute curvature.
//!
//! The domain is then triangulated to those lengths in the conformal domain as in uniform mode
//! (refinement with the angle limit, faces split to their target), rather than by pulling a
//! lattice of the transport disk back into it. The transport map is not conformal (on a bump at
//! `c = 1` it stretches the flat ring around it twice as much along the circles as across), so a
//! pulled-back lattice is anisotropic and the angle limit then adds vertices where the map
//! shears. Measured on the bump of the tests (4,000 vertices, `c = 1`, vertex density over the
//! cap `r < 0.2` against the ring `0.6 < r < 0.9`, predicted 11.4): the pulled-back lattice
//! reaches 9.7 at 30 degrees (without the angle limit it met the prediction to 0.1% on the cap
//! `r < 0.15`, with angles down to 9 degrees); the sizing here reaches 11.1 at 30 degrees.

use crate::chart::Chart;
use crate::error::RemeshError;
use koebe_conformal::transport::{area_preserving_map, AreaPreservingOptions};
use koebe_mesh::geometry::face_areas;
use std::f64::consts::PI;

/// The size factor (module documentation) of every vertex of `chart` on its curvature-sensitive
/// map of weight `c`.
///
/// Fails as [`area_preserving_map`] (a chart that is not a disk, degenerate faces).
fn chart_factors(chart: &Chart, c: f64) -> Result<Vec<f64>, RemeshError> {
    let options = AreaPreservingOptions {
        curvature: c,
        ..AreaPreservingOptions::default()
    };
    let map = area_preserving_map(&chart.mesh, &options)?;
    let surface = face_areas(&chart.mesh);
    let total: f64 = surface.iter().sum();
    let n = chart.mesh.vertex_count();
    let (mut a3, mut at) = (vec![0.0; n], vec![0.0; n]);
    for (t, a) in chart.mesh.triangles().iter().zip(&surface) {
        let [p, q, r] = t.map(|v| map.uv[v as usize]);
        let flat = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])).abs();
        for &v in t {
            a3[v as usize] += a;
            at[v as usize] += flat;
        }
    }
    Ok(a3
        .iter()
        .zip(&at)
        .map(|(a, t)| {
            if *t > 0.0 && *a > 0.0 {
                (PI / total * a / t).sqrt()
            } else {
                1.0
            }
        })
        .collect())
}

/// The size factor of every input vertex (of `vertex_count`) by the curvature-sensitive maps of
/// the charts with weight `c`: the mean of its chart copies' factors.
///
/// Fails as [`area_preserving_map`] for a chart.
pub(crate) fn transport_size_factors(
    charts: &[Chart],
    vertex_count: usize,
    c: f64,
) -> Result<Vec<f64>, RemeshError> {
    let (mut sum, mut count) = (vec![0.0; vertex_count], vec![0.0; vertex_count]);
    for chart in charts {
        // The copied vertices come first; the chords' midpoints (after them) are no input
        // vertices.
        for (&v, f) in chart.vertex_origin.iter().zip(chart_factors(chart, c)?) {
            sum[v as usize] += f;
            count[v as usize] += 1.0;
        }
    }
    Ok(sum
        .iter()
        .zip(&count)
        .map(|(s, n)| if *n > 0.0 { s / n } else { 1.0 })
        .collect())
}
