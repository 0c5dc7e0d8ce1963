//! Sensor-network routing: `route_simulate` (`koebe route simulate`) and `route_embed`
//! (`koebe route embed`), run and reported by koebe-route's own functions as the command runs
//! them, so that the reports are the command's (`Study::report`, `NetworkEmbedding::report`).

use crate::arrays;
use crate::errors::Failure;
use crate::progress::Progress;
use crate::reports::to_python;
use koebe_route::{
    embed_network, simulate, Deployment, EmbedMethod, Field, Graph, Network, RadioModel,
    RouteError, StudyOptions,
};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

impl From<RouteError> for Failure {
    fn from(e: RouteError) -> Self {
        let message = e.to_string();
        match e {
            RouteError::Conformal(inner) => Failure::from(inner).retold(message),
            RouteError::Mesh(inner) => Failure::from(inner).retold(message),
            RouteError::Disconnected { .. } | RouteError::Surface(_) => Failure::Topology(message),
            _ => Failure::BadInput(message),
        }
    }
}

/// The text of the file at `path`, as the command reads it.
fn read_text(path: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| Failure::Other(format!("cannot read {path}: {e}")))
}

/// `koebe route simulate FIELD`: deploys `nodes` nodes in the field of the file `field`
/// (GeoJSON or the text format), or in the polygon `outer` (`(k, 2)`) minus the polygons `holes`,
/// builds the radio graph (`model`: `udg` or `quasi:ALPHA:P`) and its triangulated surface,
/// computes virtual coordinates and routes `pairs` packets by every method. Returns the node
/// `positions`, their `virtual_positions` (NaN off the surface), the surface `V`, `F` with
/// `node_of_vertex`, and the report of `koebe route simulate --report` (`field` is the path as
/// given; a field of polygons has none).
#[pyfunction]
#[pyo3(signature = (field, outer, holes, nodes = 1000, radius = 1.0, model = "udg", deployment = "uniform", seed = 1, pairs = 1000, reflections = 2, progress = None))]
#[allow(clippy::too_many_arguments)]
fn route_simulate<'py>(
    py: Python<'py>,
    field: Option<&str>,
    outer: Option<PyReadonlyArray2<'py, f64>>,
    holes: Vec<PyReadonlyArray2<'py, f64>>,
    nodes: usize,
    radius: f64,
    model: &str,
    deployment: &str,
    seed: u64,
    pairs: usize,
    reflections: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(
            Failure::bad_input(format!("radius must be a positive number, not {radius}")).into(),
        );
    }
    let options = StudyOptions {
        nodes,
        radius,
        model: RadioModel::parse(model).map_err(Failure::from)?,
        deployment: Deployment::parse(deployment).map_err(Failure::from)?,
        seed,
        pairs,
        reflections,
        ..StudyOptions::default()
    };
    let source = match (field, outer) {
        (Some(path), None) if holes.is_empty() => FieldSource::File(path),
        (None, Some(outer)) => FieldSource::Polygons(
            arrays::rows(&outer, "outer")?,
            holes
                .iter()
                .enumerate()
                .map(|(k, h)| arrays::rows(h, &format!("holes[{k}]")))
                .collect::<Result<_, _>>()?,
        ),
        _ => {
            return Err(Failure::bad_input(
                "give the field as a file, or as the polygon outer (with holes), not both",
            )
            .into())
        }
    };
    let progress = Progress::new(progress);
    let (study, report) = py.detach(|| {
        progress.run("route", || {
            let (area, name) = match source {
                FieldSource::File(path) => (Field::parse(&read_text(path)?, path)?, Some(path)),
                FieldSource::Polygons(outer, holes) => (Field::new(outer, holes)?, None),
            };
            let label = name.unwrap_or("the field");
            let study = simulate(&area, &options)
                .map_err(|e| Failure::from(e).with_context(&format!("routing study in {label}")))?;
            let report = serde_json::to_value(study.report(&options, name))
                .map_err(|e| Failure::Other(format!("report: {e}")))?;
            Ok((study, report))
        })
    })?;
    let dict = PyDict::new(py);
    dict.set_item("positions", arrays::to_numpy(py, study.positions))?;
    dict.set_item(
        "virtual_positions",
        arrays::to_numpy(py, study.virtual_positions),
    )?;
    let (v, f) = arrays::mesh_to_numpy(py, &study.surface.mesh);
    dict.set_item("V", v)?;
    dict.set_item("F", f)?;
    dict.set_item(
        "node_of_vertex",
        node_ids(&study.surface.node_of_vertex, py),
    )?;
    dict.set_item("report", to_python(py, &report)?)?;
    Ok(dict)
}

/// `koebe route embed NETWORK.csv`: virtual coordinates of the network of the CSV file
/// `network` (`NAME,X,Y` node records, `A,B` links), or of the nodes at `positions` (`(n, 2)`)
/// joined by `links` (`(m, 2)` node indices) and named `names` (default: their indices): the
/// circle-domain map of its triangulated surface or with `packing` its flat circle packing
/// (holes closed by cone nodes) scaled into the unit disk.
/// Returns the node `names`, per surface vertex its node (`node_of_vertex`), `uv` (and with
/// `packing` the `radii`), the surface `V`, `F`, and the report of `koebe route embed --report`
/// (`input` is the path as given, `None` for arrays).
#[pyfunction]
#[pyo3(signature = (network, positions, links, names, packing = false, progress = None))]
fn route_embed<'py>(
    py: Python<'py>,
    network: Option<&str>,
    positions: Option<PyReadonlyArray2<'py, f64>>,
    links: Option<PyReadonlyArray2<'py, i64>>,
    names: Option<Vec<String>>,
    packing: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let method = if packing {
        EmbedMethod::CirclePacking
    } else {
        EmbedMethod::CircleDomain
    };
    let given = match (network, positions, links) {
        (Some(_), None, None) if names.is_none() => None,
        (None, Some(positions), Some(links)) => Some(network_of(&positions, &links, names)?),
        _ => {
            return Err(Failure::bad_input(
                "give the network as a CSV file, or as positions with links, not both",
            )
            .into())
        }
    };
    let progress = Progress::new(progress);
    let label = network.unwrap_or("the network");
    let (parsed, embedding) = py.detach(|| {
        progress.run("route", || {
            let parsed = match given {
                Some(parsed) => parsed,
                None => Network::parse_csv(&read_text(label)?, label)?,
            };
            let embedding = embed_network(&parsed, label, method)
                .map_err(|e| Failure::from(e).with_context(&format!("network {label}")))?;
            Ok((parsed, embedding))
        })
    })?;
    let mut report = embedding.report(&parsed, label);
    if network.is_none() {
        report["input"] = serde_json::Value::Null;
    }
    let dict = PyDict::new(py);
    dict.set_item("names", parsed.names)?;
    let surface = embedding.surface;
    dict.set_item("node_of_vertex", node_ids(&surface.node_of_vertex, py))?;
    let (v, f) = arrays::mesh_to_numpy(py, &surface.mesh);
    dict.set_item("V", v)?;
    dict.set_item("F", f)?;
    if let Some(p) = embedding.packing {
        dict.set_item("uv", arrays::to_numpy(py, p.centers))?;
        dict.set_item("radii", p.radii.into_pyarray(py))?;
    } else if let Some(c) = embedding.coordinates {
        dict.set_item("uv", arrays::to_numpy(py, c.uv))?;
    }
    dict.set_item("report", to_python(py, &report)?)?;
    Ok(dict)
}

/// Where a routing study's field comes from.
enum FieldSource<'a> {
    /// A GeoJSON or text file.
    File(&'a str),
    /// The outer polygon and the holes.
    Polygons(Vec<[f64; 2]>, Vec<Vec<[f64; 2]>>),
}

/// The network of nodes at `positions` joined by `links`, named `names` (default `0`, `1`, ...),
/// checked as the CSV reader checks a file: finite positions, links between existing nodes, one
/// name per node.
fn network_of(
    positions: &PyReadonlyArray2<'_, f64>,
    links: &PyReadonlyArray2<'_, i64>,
    names: Option<Vec<String>>,
) -> Result<Network, Failure> {
    let positions: Vec<[f64; 2]> = arrays::rows(positions, "positions")?;
    arrays::finite(&positions, "positions")?;
    let n = positions.len();
    let links: Vec<[i64; 2]> = arrays::rows(links, "links")?;
    let edges = links
        .iter()
        .enumerate()
        .map(|(k, &[a, b])| {
            if a < 0 || b < 0 || a as u64 >= n as u64 || b as u64 >= n as u64 {
                return Err(Failure::bad_input(format!(
                    "link {k} joins nodes {a} and {b}, but there are only {n} nodes"
                )));
            }
            Ok([a as u32, b as u32])
        })
        .collect::<Result<Vec<_>, _>>()?;
    let names = match names {
        Some(names) if names.len() != n => {
            return Err(Failure::bad_input(format!(
                "names has {} names, but there are {n} nodes",
                names.len()
            )))
        }
        Some(names) => {
            let mut seen = std::collections::HashSet::new();
            if let Some(twice) = names.iter().find(|name| !seen.insert(name.as_str())) {
                return Err(Failure::bad_input(format!(
                    "names: node '{twice}' is named twice"
                )));
            }
            names
        }
        None => (0..n).map(|i| i.to_string()).collect(),
    };
    Ok(Network {
        names,
        positions: Some(positions),
        graph: Graph::from_edges(n, &edges)?,
    })
}

/// Node ids as an int64 array.
fn node_ids<'py>(ids: &[u32], py: Python<'py>) -> Bound<'py, numpy::PyArray1<i64>> {
    ids.iter()
        .map(|&i| i64::from(i))
        .collect::<Vec<_>>()
        .into_pyarray(py)
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(route_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(route_embed, m)?)?;
    Ok(())
}
