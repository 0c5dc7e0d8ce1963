//! The Rust call the binding makes, timed in Rust, for the binding's benchmark
//! (`apps/koebe-bench/python_binding.py`): the same library calls as `koebe_bench`'s
//! `binding_reference` program, in the same build as the package, so that the two times compare
//! one profile and one process.

use crate::errors::{guarded, Failure};
use crate::maps::choice;
use crate::maps::planar::{disk_method, DISK_METHODS};
use koebe_conformal::{disk_map, planar_distortion, DiskOptions};
use koebe_mesh::io::read_mesh;
use pyo3::prelude::*;
use std::time::Instant;

/// Reads the mesh at `path` (not timed), then `repeat` times maps it by `method` and measures
/// the map's distortion, as a Rust program would; returns the median seconds of one map with
/// its measures. The seconds are the wall clock's, or with `clock` (a Python callable such as
/// `time.process_time`, called with the GIL taken just before and after each map) that clock's,
/// so that the Rust call and the Python call are timed by one clock.
#[pyfunction]
#[pyo3(signature = (path, method, repeat = 1, clock = None))]
fn reference_disk_map(
    py: Python<'_>,
    path: &str,
    method: &str,
    repeat: usize,
    clock: Option<Py<PyAny>>,
) -> PyResult<f64> {
    let method = disk_method(choice("method", method, DISK_METHODS)?);
    // The caller's clock, read with the GIL taken (0 without one: the wall clock is used).
    let read_clock = || -> Result<f64, Failure> {
        match &clock {
            None => Ok(0.0),
            Some(c) => Ok(Python::attach(|py| c.call0(py)?.extract::<f64>(py))?),
        }
    };
    let seconds = py.detach(|| {
        guarded(|| {
            let mesh = read_mesh(path.as_ref())?.mesh;
            let options = DiskOptions::new(method);
            let mut seconds = Vec::new();
            for _ in 0..repeat.max(1) {
                let (wall, start) = (Instant::now(), read_clock()?);
                let map = disk_map(&mesh, &options)?;
                std::hint::black_box(planar_distortion(&mesh, &map.uv)?.report);
                seconds.push(match &clock {
                    None => wall.elapsed().as_secs_f64(),
                    Some(_) => read_clock()? - start,
                });
            }
            seconds.sort_by(f64::total_cmp);
            Ok::<_, Failure>(seconds[seconds.len() / 2])
        })
    })?;
    Ok(seconds)
}

/// Adds the benchmark's function as `_reference_disk_map` (not part of the public API, nor of
/// the module's `__all__`).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.setattr(
        "_reference_disk_map",
        wrap_pyfunction!(reference_disk_map, m)?,
    )
}
