//! The maps of closed surfaces of genus at least 1 onto their universal covers: the flat torus and
//! the fundamental polygon in the Poincare disk.

use crate::error::{Context, JobError};
use crate::job::Run;
use crate::measure::{measure_hyperbolic, measure_torus};
use crate::options::{self, TorusDomain};
use crate::pictures;
use crate::report::{with_distortion, ReportHead};
use koebe_conformal::hyperbolic::{
    hyperbolic_uniformization, DiskMobius, HyperbolicMap, HyperbolicOptions,
};
use koebe_conformal::torus::{torus_map, TorusMap};
use koebe_conformal::DistortionReport;
use koebe_mesh::topology::Topology;
use koebe_viz::{
    lattice_checkerboard, lattice_texture_coordinates, render_poincare_tiling, render_torus_tiling,
    Picture,
};
use serde_json::{json, Value};

/// `torus`: the map onto the flat torus `C / (Z + tau Z)`, written on the cut `options.domain`.
pub(crate) fn torus(run: &mut Run<'_>, options: &options::Torus) -> Result<Value, JobError> {
    let label = run.label;
    let (map, head) = run.map("torus map", torus_map)?;
    let periods = map.deck_transformations();
    let (out_vertices, out_faces) = match options.domain {
        TorusDomain::Cut => {
            run.planar_map(&map.cut.mesh, &map.uv)?;
            (map.cut.mesh.vertex_count(), map.cut.mesh.face_count())
        }
        TorusDomain::Parallelogram => {
            let recut = map
                .parallelogram()
                .context(|| format!("re-cutting the torus map of {label}"))?;
            run.planar_map(&recut.mesh, &recut.uv)?;
            (recut.mesh.vertex_count(), recut.mesh.face_count())
        }
    };
    let corner = map.uv.first().copied().unwrap_or([0.0; 2]);
    run.png(|| {
        render_torus_tiling(
            &map.uv,
            map.cut.mesh.triangles(),
            corner,
            periods,
            &format!("flat torus, tau = {:.4} + {:.4} i", map.tau[0], map.tau[1]),
        )
    })?;
    run.render(|| {
        let lattice = lattice_texture_coordinates(&map.uv, corner, periods);
        pictures::surface_texture(&map.cut.mesh, &lattice, lattice_checkerboard())
    })?;
    let measured = measure_torus(&head, &map, options.domain, (out_vertices, out_faces))?;
    Ok(run.measured(measured))
}

/// The report of `koebe torus`: the map `map` of the mesh of `head`, written on `domain` (`output`
/// vertices and faces), with the distortion `d` of the map on the cut mesh.
pub fn torus_report(
    head: &ReportHead<'_>,
    map: &TorusMap,
    domain: TorusDomain,
    output: (usize, usize),
    d: &DistortionReport,
) -> Value {
    with_distortion(
        head.with(
            "map",
            "torus",
            json!({
                "tau": map.tau,
                "tau_unreduced": map.tau_unreduced,
                "cycles": map.cycles,
                "harmonic_residual": map.harmonic_residual,
                "factorizations": map.factorizations,
                "domain": domain.name(),
                "output_vertices": output.0,
                "output_faces": output.1,
            }),
        ),
        d,
    )
}

/// `hyperbolic`: the fundamental polygon in the Poincare disk and its Fuchsian group.
pub(crate) fn hyperbolic(run: &mut Run<'_>) -> Result<Value, JobError> {
    let (map, head) = run.map("hyperbolic uniformization", |mesh| {
        hyperbolic_uniformization(mesh, &HyperbolicOptions::default())
    })?;
    let measured = measure_hyperbolic(&head, &map)?;
    run.planar_map(&map.cut.mesh, &map.positions)?;
    let boundary = if run.outputs.png.is_some() {
        polygon_boundary(&map)?
    } else {
        Vec::new()
    };
    run.png(|| tiling_picture(&map, &boundary))?;
    run.render(|| pictures::surface_checkerboard(&map.cut.mesh, &map.positions))?;
    Ok(run.measured(measured))
}

/// The report of `koebe hyperbolic`: the uniformization `map` of the mesh of `head`, with its
/// Fuchsian group (SU(1,1) matrices of the canonical generators and of the side pairings, their
/// words and relations) and the distortion `d` of the layout on the cut mesh.
pub fn hyperbolic_report(
    head: &ReportHead<'_>,
    map: &HyperbolicMap,
    d: &DistortionReport,
) -> Result<Value, JobError> {
    let Value::Object(mut fields) = head.with("map", "hyperbolic", json!({})) else {
        unreachable!("a report head is an object")
    };
    fields.insert("output_vertices".into(), json!(map.cut.mesh.vertex_count()));
    if let Value::Object(measures) = serde_json::to_value(&map.report)? {
        fields.extend(measures);
    }
    let matrices = |g: &mut dyn Iterator<Item = &DiskMobius>| -> Vec<Value> {
        g.map(|m| json!(m.matrix())).collect()
    };
    // The canonical basis a_1, b_1, ..., a_g, b_g: its relation is the product of commutators.
    fields.insert(
        "generators".into(),
        json!(matrices(&mut map.generators.iter().map(|g| &g.mobius))),
    );
    fields.insert(
        "generator_words".into(),
        serde_json::to_value(map.generators.iter().map(|g| &g.word).collect::<Vec<_>>())?,
    );
    fields.insert("relation".into(), serde_json::to_value(&map.relation)?);
    // The side pairings of the cut edges off the primal tree, which the words are written in.
    fields.insert(
        "side_generators".into(),
        json!(matrices(&mut map.side_generators.iter().map(|g| &g.mobius))),
    );
    fields.insert(
        "side_generator_edges".into(),
        json!(map
            .side_generators
            .iter()
            .map(|g| g.edge)
            .collect::<Vec<_>>()),
    );
    fields.insert(
        "side_relation".into(),
        serde_json::to_value(&map.side_relation)?,
    );
    fields.insert("polygon_sides".into(), json!(map.sides.len()));
    // The layout's own count of flipped faces is kept; the distortion fields follow it.
    let layout_flipped = fields.remove("flipped_faces");
    let mut value = with_distortion(Value::Object(fields), d);
    if let (Value::Object(fields), Some(flipped)) = (&mut value, layout_flipped) {
        fields.insert("layout_flipped_faces".into(), flipped);
    }
    Ok(value)
}

/// The boundary polygon of the fundamental domain in the disk, in the order of its loop.
fn polygon_boundary(map: &HyperbolicMap) -> Result<Vec<[f64; 2]>, JobError> {
    let topology = Topology::new(&map.cut.mesh)?;
    Ok(topology
        .boundary_loops
        .first()
        .map(|l| {
            l.iter()
                .filter_map(|&v| map.positions.get(v as usize).copied())
                .collect()
        })
        .unwrap_or_default())
}

/// The group elements of the tiling picture: the identity and the reduced words of length at
/// most two in the generators and their inverses, without repeats (`M` and `-M` are one).
fn short_words(generators: &[DiskMobius]) -> Vec<DiskMobius> {
    let letters: Vec<(usize, bool, DiskMobius)> = generators
        .iter()
        .enumerate()
        .flat_map(|(i, g)| [(i, false, *g), (i, true, g.inverse())])
        .collect();
    let identity = DiskMobius::rotation(0.0);
    let mut words = vec![identity];
    for &(i, inv, g) in &letters {
        words.push(g);
        for &(j, jinv, h) in &letters {
            if i == j && inv != jinv {
                continue;
            }
            words.push(g.compose(&h));
        }
    }
    let mut distinct: Vec<DiskMobius> = Vec::with_capacity(words.len());
    for w in words {
        if !distinct
            .iter()
            .any(|v| v.inverse().compose(&w).distance_to_identity() < 1e-6)
        {
            distinct.push(w);
        }
    }
    distinct
}

/// The Poincare disk with the fundamental polygon's layout and the outlines of its images under
/// short words in the side pairings (which carry the polygon onto its neighbours across its
/// sides; the canonical generators reach farther tiles).
fn tiling_picture(
    map: &HyperbolicMap,
    boundary: &[[f64; 2]],
) -> Result<Picture, koebe_viz::VizError> {
    let generators: Vec<DiskMobius> = map.side_generators.iter().map(|g| g.mobius).collect();
    let polygons: Vec<Vec<[f64; 2]>> = short_words(&generators)
        .iter()
        .map(|w| boundary.iter().map(|&z| w.apply(z)).collect())
        .collect();
    render_poincare_tiling(
        &polygons,
        &map.positions,
        map.cut.mesh.triangles(),
        &format!("hyperbolic tiling, genus {}", map.report.genus),
    )
}
