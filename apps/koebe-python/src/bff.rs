//! `Bff(V, F)`: boundary first flattening that keeps its factorizations, for many flattenings of
//! one mesh (interactive boundary editing, parameter sweeps), as geometry-central's `BFF` class.

use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::maps::planar::disk_boundary;
use crate::maps::{measured, output_to_python, planar_output, timed, MapOutput};
use crate::mesh::{MeshArg, MeshRef};
use crate::progress::Progress;
use koebe_conformal::disk::{BffExtension, BffOptions, SolveInfo};
use koebe_conformal::fold_repair::FoldRepair;
use koebe_conformal::sides::{split_circle_ears, split_polygon_sides};
use koebe_conformal::{DiskBoundary, DiskMap, DiskMethod, DiskOptions};
use koebe_job::options::Method;
use koebe_job::reports::{disk_map_on_sides, measure_disk, ReportHead, SidedDiskMap};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Mutex, PoisonError};

/// One mesh's BFF: the cotan Laplacian, angle defects and the Dirichlet and Neumann
/// factorizations, built once; every `flatten` reuses them.
#[pyclass(module = "koebe._native", name = "Bff")]
pub struct Bff {
    mesh: MeshRef,
    bff: koebe_conformal::disk::Bff,
    /// The boundary sides flattened onto so far, each with whether an edge of the mesh divides
    /// one of them ([`Bff::needs_split`]).
    sides: Mutex<Vec<(Sides, bool)>>,
}

/// The sides of a boundary condition: the unit circle's (the whole loop), or those between a
/// polygon's corners or the vertices given exterior angles (the ones of nonzero angle).
#[derive(PartialEq)]
enum Sides {
    Circle,
    Polygon(Vec<usize>),
    Angles(Vec<usize>),
}

#[pymethods]
impl Bff {
    /// Builds the factorizations of the disk `V`, `F` (or of a built `koebe.Mesh`, with no `F`).
    #[new]
    #[pyo3(signature = (v, f))]
    fn new(py: Python<'_>, v: MeshArg<'_>, f: Option<PyReadonlyArray2<'_, i64>>) -> PyResult<Self> {
        let mesh = v.mesh(f.as_ref())?;
        let bff = py.detach(|| guarded(|| Ok(koebe_conformal::disk::Bff::new(&*mesh)?)))?;
        Ok(Self {
            mesh,
            bff,
            sides: Mutex::new(Vec::new()),
        })
    }

    /// Sparse Cholesky factorizations made so far (1 or 2; they do not grow with `flatten`).
    #[getter]
    fn factorizations(&self) -> usize {
        self.bff.factorizations()
    }

    /// The boundary loop (surface on the left); `scale_factors` follow its order.
    #[getter]
    fn boundary_loop<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let ids: Vec<i64> = self.bff.boundary_loop().iter().map(|&v| v as i64).collect();
        ids.into_pyarray(py)
    }

    /// The mesh's geodesic curvature `pi - angle sum` at each boundary vertex (loop order).
    #[getter]
    fn boundary_curvatures<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.bff.boundary_curvatures().to_vec().into_pyarray(py)
    }

    /// One flattening: `boundary` is `free`, `disk`, `polygon` (`corners`, `points`), `angles`
    /// (`angles`: rows vertex, degrees) or `scale_factors` (`scale_factors`: one `u` per
    /// boundary loop vertex, in loop order).
    #[pyo3(signature = (boundary = "free", corners = None, points = None, angles = None, scale_factors = None, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn flatten<'py>(
        &self,
        py: Python<'py>,
        boundary: &str,
        corners: Option<Vec<i64>>,
        points: Option<PyReadonlyArray2<'py, f64>>,
        angles: Option<PyReadonlyArray2<'py, f64>>,
        scale_factors: Option<PyReadonlyArray1<'py, f64>>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let target = if boundary == "scale_factors" {
            let Some(u) = scale_factors else {
                return Err(Failure::bad_input(
                    "boundary 'scale_factors' needs scale_factors: one value per boundary loop vertex",
                )
                .into());
            };
            let u = arrays::values(&u, "scale_factors")?.to_vec();
            if let Some(k) = u.iter().position(|x| !x.is_finite()) {
                return Err(Failure::bad_input(format!("scale_factors[{k}] is not finite")).into());
            }
            Target::ScaleFactors(u)
        } else {
            let n = self.mesh.vertex_count();
            Target::Boundary(disk_boundary(boundary, corners, points, angles, n)?)
        };
        let progress = Progress::new(progress);
        let output = py.detach(|| progress.run("map", || self.run(&target, &progress)))?;
        output_to_python(py, output)
    }
}

/// What one flattening asks for.
enum Target {
    Boundary(DiskBoundary),
    ScaleFactors(Vec<f64>),
}

impl Bff {
    fn run(&self, target: &Target, progress: &Progress) -> Result<MapOutput, Failure> {
        if let Target::Boundary(boundary) = target {
            if self.needs_split(boundary)? {
                return self.on_split_sides(boundary, progress);
            }
        }
        let boundary_values = |pairs: &[(usize, f64)], role: &'static str| {
            let m = self.bff.boundary_loop();
            let mut out = vec![0.0; m.len()];
            for &(v, x) in pairs {
                let Some(k) = m.iter().position(|&b| b == v) else {
                    return Err(Failure::from(
                        koebe_conformal::ConformalError::InvalidVertex {
                            vertex: v,
                            role,
                            reason: "it is not a boundary vertex".into(),
                        },
                    ));
                };
                out[k] = x;
            }
            Ok(out)
        };
        let ((uv, solve), seconds) = timed(|| {
            let direct = |uv| {
                let info = SolveInfo {
                    factorizations: self.bff.factorizations(),
                    iterations: 0,
                    converged: true,
                    residual: 0.0,
                };
                Ok((uv, info))
            };
            match target {
                Target::ScaleFactors(u) => {
                    direct(self.bff.flatten_from_scale_factors(u, BffExtension::Auto)?)
                }
                Target::Boundary(DiskBoundary::Free) => {
                    let zero = vec![0.0; self.bff.boundary_loop().len()];
                    direct(
                        self.bff
                            .flatten_from_scale_factors(&zero, BffExtension::Auto)?,
                    )
                }
                Target::Boundary(DiskBoundary::Disk) => {
                    Ok(self.bff.flatten_to_disk(&BffOptions::default())?)
                }
                Target::Boundary(DiskBoundary::Polygon { points, corners }) => {
                    direct(self.bff.flatten_to_polygon(points, corners)?)
                }
                Target::Boundary(DiskBoundary::Angles(angles)) => {
                    let kappa = boundary_values(angles, "exterior angle vertex")?;
                    direct(
                        self.bff
                            .flatten_from_curvatures(&kappa, BffExtension::Auto)?,
                    )
                }
            }
        })?;
        progress.report("measure", 0.0)?;
        // The report of `koebe disk --method bff`: a BFF map with its own lengths, no repair.
        let map = DiskMap {
            uv,
            method: DiskMethod::Bff,
            boundary_loop: self.bff.boundary_loop().iter().map(|&v| v as u32).collect(),
            solve,
            mollification: 0.0,
            mollified_faces: 0,
            fold_repair: FoldRepair::default(),
            fallback_from: None,
        };
        // On its own mesh, whose boundary sides have no dividing edge (`split_edges` 0): the
        // command line's report, which counts them for a polygon and for BFF onto the circle.
        let polygon = matches!(
            target,
            Target::Boundary(
                DiskBoundary::Polygon { .. } | DiskBoundary::Angles(_) | DiskBoundary::Disk
            )
        );
        let sided = SidedDiskMap {
            map,
            split: None,
            polygon,
        };
        let head = ReportHead::new(None, &self.mesh, seconds);
        let report = measure_disk(&head, Method::Bff, &sided)?.report;
        let map = sided.map;
        Ok(planar_output(map.uv, None, None, report))
    }

    /// Whether `boundary` has sides that an edge of the mesh divides (an interior edge with both
    /// ends on one side: a polygon's side, or for the unit circle the whole loop), which
    /// `koebe disk` splits before the map ([`koebe_job::reports::disk_map_on_sides`]). Found
    /// once per boundary kind and list of vertices (the corners, or the vertices given angles)
    /// and kept, so that flattenings onto the same sides look at the mesh once.
    fn needs_split(&self, boundary: &DiskBoundary) -> Result<bool, Failure> {
        let key = match boundary {
            DiskBoundary::Free => return Ok(false),
            DiskBoundary::Disk => Sides::Circle,
            DiskBoundary::Polygon { corners, .. } => Sides::Polygon(corners.clone()),
            DiskBoundary::Angles(angles) => Sides::Angles(angles.iter().map(|&(v, _)| v).collect()),
        };
        let seen = |sides: &Mutex<Vec<(Sides, bool)>>| {
            let sides = sides.lock().unwrap_or_else(PoisonError::into_inner);
            sides
                .iter()
                .find(|(k, _)| *k == key)
                .map(|&(_, split)| split)
        };
        if let Some(split) = seen(&self.sides) {
            return Ok(split);
        }
        let split = match boundary {
            DiskBoundary::Disk => split_circle_ears(&self.mesh)?,
            _ => split_polygon_sides(&self.mesh, boundary)?,
        }
        .is_some();
        let mut sides = self.sides.lock().unwrap_or_else(PoisonError::into_inner);
        sides.push((key, split));
        Ok(split)
    }

    /// The flattening onto `boundary` as `koebe disk --method bff` makes it where an edge
    /// divides a side: on the mesh with the dividing edges split, which has factorizations of
    /// its own (the report's `solve.factorizations`; the kept ones are of the input), returned
    /// with the split mesh.
    fn on_split_sides(
        &self,
        boundary: &DiskBoundary,
        progress: &Progress,
    ) -> Result<MapOutput, Failure> {
        let options = DiskOptions::new(DiskMethod::Bff).with_boundary(boundary.clone());
        let (sided, report) = measured(
            &self.mesh,
            progress,
            || Ok(disk_map_on_sides(&self.mesh, &options)?),
            |head, m| measure_disk(head, Method::Bff, m),
        )?;
        Ok(planar_output(sided.map.uv, sided.split, None, report))
    }
}
