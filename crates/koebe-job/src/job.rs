//! The job value, its serialized form and its run.

use crate::error::{Context, JobError};
use crate::measure::Measured;
use crate::options;
use crate::output::{ensure_not_input, Outputs, Staging};
use crate::report::ReportHead;
use crate::unused::Expansion;
use crate::{JobOutcome, RunContext, Stage};
use koebe_conformal::DistortionReport;
use koebe_mesh::io::read_mesh_with_limits;
use koebe_mesh::TriMesh;
use koebe_viz::{Picture, Texture, VizError};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The map commands a job can run, by their command-line names.
pub const COMMANDS: &[&str] = &[
    "disk",
    "sphere",
    "annulus",
    "rectangle",
    "circle-domain",
    "slit",
    "torus",
    "hyperbolic",
    "flatten",
    "ricci",
];

/// A map command with its options.
#[derive(Clone, Debug, PartialEq)]
pub enum MapCommand {
    /// `disk`.
    Disk(options::Disk),
    /// `sphere`.
    Sphere(options::Sphere),
    /// `annulus`.
    Annulus(options::Annulus),
    /// `rectangle`.
    Rectangle(options::Rectangle),
    /// `circle-domain`.
    CircleDomain(options::CircleDomain),
    /// `slit`.
    Slit(options::Slit),
    /// `torus`.
    Torus(options::Torus),
    /// `hyperbolic`.
    Hyperbolic(options::Hyperbolic),
    /// `flatten`.
    Flatten(options::Flatten),
    /// `ricci`.
    Ricci(options::Ricci),
}

impl MapCommand {
    /// The command's name on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Disk(_) => "disk",
            Self::Sphere(_) => "sphere",
            Self::Annulus(_) => "annulus",
            Self::Rectangle(_) => "rectangle",
            Self::CircleDomain(_) => "circle-domain",
            Self::Slit(_) => "slit",
            Self::Torus(_) => "torus",
            Self::Hyperbolic(_) => "hyperbolic",
            Self::Flatten(_) => "flatten",
            Self::Ricci(_) => "ricci",
        }
    }

    /// The command `name` with `options` (long flag names, `-` written `_`; omitted options take
    /// the command line's defaults).
    pub fn from_options(name: &str, options: Map<String, Value>) -> Result<Self, JobError> {
        fn parse<T: serde::de::DeserializeOwned>(
            command: &'static str,
            options: Map<String, Value>,
        ) -> Result<T, JobError> {
            serde_json::from_value(Value::Object(options))
                .map_err(|source| JobError::Options { command, source })
        }
        Ok(match name {
            "disk" => Self::Disk(parse("disk", options)?),
            "sphere" => Self::Sphere(parse("sphere", options)?),
            "annulus" => Self::Annulus(parse("annulus", options)?),
            "rectangle" => Self::Rectangle(parse("rectangle", options)?),
            "circle-domain" => Self::CircleDomain(parse("circle-domain", options)?),
            "slit" => Self::Slit(parse("slit", options)?),
            "torus" => Self::Torus(parse("torus", options)?),
            "hyperbolic" => Self::Hyperbolic(parse("hyperbolic", options)?),
            "flatten" => Self::Flatten(parse("flatten", options)?),
            "ricci" => Self::Ricci(parse("ricci", options)?),
            other => return Err(JobError::UnknownCommand(other.to_string())),
        })
    }

    /// The options as a JSON object (every option, defaults included).
    pub fn options(&self) -> Map<String, Value> {
        let value = match self {
            Self::Disk(o) => serde_json::to_value(o),
            Self::Sphere(o) => serde_json::to_value(o),
            Self::Annulus(o) => serde_json::to_value(o),
            Self::Rectangle(o) => serde_json::to_value(o),
            Self::CircleDomain(o) => serde_json::to_value(o),
            Self::Slit(o) => serde_json::to_value(o),
            Self::Torus(o) => serde_json::to_value(o),
            Self::Hyperbolic(o) => serde_json::to_value(o),
            Self::Flatten(o) => serde_json::to_value(o),
            Self::Ricci(o) => serde_json::to_value(o),
        };
        match value {
            Ok(Value::Object(map)) => map,
            // Option structs hold only strings, numbers, booleans and paths.
            _ => Map::new(),
        }
    }

    /// The data files the options name (landmarks, overlays, cone, curvature and boundary files):
    /// inputs that no output may overwrite.
    pub fn data_files(&self) -> Vec<PathBuf> {
        match self {
            Self::Disk(o) => o
                .boundary
                .as_deref()
                .and_then(|b| b.split_once(':'))
                .map(|(_, file)| PathBuf::from(file))
                .into_iter()
                .collect(),
            Self::Sphere(o) => o.landmarks.iter().chain(&o.overlay).cloned().collect(),
            Self::Flatten(o) if o.cones != "none" && !o.cones.starts_with("auto:") => {
                vec![PathBuf::from(&o.cones)]
            }
            Self::Ricci(o) if !["flat", "sphere", "hyperbolic"].contains(&o.target.as_str()) => {
                vec![PathBuf::from(&o.target)]
            }
            _ => Vec::new(),
        }
    }
}

/// One job: a map command with its options, its input mesh and its outputs. Serialized as
/// `{"command": ..., "input": ..., "options": {...}, "outputs": {...}}` (see the crate docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawJob", into = "RawJob")]
pub struct Job {
    /// The command and its options.
    pub command: MapCommand,
    /// The input mesh (map commands take one).
    pub input: PathBuf,
    /// Where the results go.
    pub outputs: Outputs,
}

/// The serialized shape of a [`Job`].
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJob {
    command: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    input: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    inputs: Vec<PathBuf>,
    #[serde(default)]
    options: Map<String, Value>,
    #[serde(default)]
    outputs: Outputs,
}

impl TryFrom<RawJob> for Job {
    type Error = JobError;

    fn try_from(raw: RawJob) -> Result<Self, JobError> {
        let command = MapCommand::from_options(&raw.command, raw.options)?;
        let mut inputs: Vec<PathBuf> = raw.input.into_iter().chain(raw.inputs).collect();
        if inputs.len() != 1 {
            return Err(JobError::InputCount {
                command: command.name(),
                expected: 1,
                found: inputs.len(),
            });
        }
        Ok(Self {
            command,
            input: inputs.remove(0),
            outputs: raw.outputs,
        })
    }
}

impl From<Job> for RawJob {
    fn from(job: Job) -> Self {
        Self {
            command: job.command.name().to_string(),
            options: job.command.options(),
            input: Some(job.input),
            inputs: Vec::new(),
            outputs: job.outputs,
        }
    }
}

/// The state of one run shared by the maps: the mesh, its name, the outputs asked for, the files
/// staged so far and the warnings.
pub(crate) struct Run<'a> {
    pub mesh: &'a TriMesh,
    pub label: &'a str,
    pub outputs: &'a Outputs,
    pub files: Staging<'a>,
    pub warnings: Vec<String>,
    /// The map's distortion, once measured.
    pub distortion: Option<DistortionReport>,
    context: &'a RunContext,
}

impl<'a> Run<'a> {
    /// Computes the map of the run's mesh: `map` in the mapping stage, timed, a failure named
    /// "`what` of LABEL"; then enters the measuring stage. Returns the map and the head of its
    /// report (the mesh's name, the mesh, the map's seconds).
    pub fn map<T, E: Into<JobError>>(
        &self,
        what: &str,
        map: impl FnOnce(&'a TriMesh) -> Result<T, E>,
    ) -> Result<(T, ReportHead<'a>), JobError> {
        let (mesh, label) = (self.mesh, self.label);
        self.stage(Stage::Mapping)?;
        let start = Instant::now();
        let mapped = map(mesh).context(|| format!("{what} of {label}"))?;
        let head = ReportHead::new(Some(label), mesh, start.elapsed().as_secs_f64());
        self.stage(Stage::Measuring)?;
        Ok((mapped, head))
    }

    /// Reports a stage of the map (and stops if cancelled).
    pub fn stage(&self, stage: Stage) -> Result<(), JobError> {
        self.context.checkpoint(stage, self.label)
    }

    /// Draws and stages the `--png` picture, if asked for.
    pub fn png(
        &mut self,
        draw: impl FnOnce() -> Result<Picture, VizError>,
    ) -> Result<(), JobError> {
        self.picture(self.outputs.png.as_deref(), draw)
    }

    /// Draws and stages the `--render` picture, if asked for.
    pub fn render(
        &mut self,
        draw: impl FnOnce() -> Result<Picture, VizError>,
    ) -> Result<(), JobError> {
        self.picture(self.outputs.render.as_deref(), draw)
    }

    fn picture(
        &mut self,
        target: Option<&Path>,
        draw: impl FnOnce() -> Result<Picture, VizError>,
    ) -> Result<(), JobError> {
        if let Some(path) = target {
            self.stage(Stage::Measuring)?;
            let picture = draw()?;
            self.files.picture(path, &picture)?;
        }
        Ok(())
    }

    /// Keeps the distortion of `measured` as the run's and returns its report.
    pub fn measured(&mut self, measured: Measured) -> Value {
        self.distortion = Some(measured.distortion.report);
        measured.report
    }

    /// Finishes a planar map whose pictures show `texture` at its coordinates: stages the map
    /// `uv` of `mesh`, the `--png` picture `png` draws and the `--render` picture of the surface
    /// with `texture` at `uv`, and returns the report of `measured`.
    pub fn textured_planar(
        &mut self,
        mesh: &TriMesh,
        uv: &[[f64; 2]],
        texture: Texture,
        png: impl FnOnce() -> Result<Picture, VizError>,
        measured: Measured,
    ) -> Result<Value, JobError> {
        self.planar_map(mesh, uv)?;
        self.png(png)?;
        self.render(|| crate::pictures::surface_texture(mesh, uv, texture))?;
        Ok(self.measured(measured))
    }

    /// Stages the planar map `uv` of `mesh` as the `map` output, if asked for.
    pub fn planar_map(&mut self, mesh: &TriMesh, uv: &[[f64; 2]]) -> Result<(), JobError> {
        if let Some(path) = self.outputs.map.as_deref() {
            self.files.planar_map(path, mesh, uv)?;
        }
        Ok(())
    }
}

impl Job {
    /// A job running `command` on `input`, writing `outputs`.
    pub fn new(command: MapCommand, input: impl Into<PathBuf>, outputs: Outputs) -> Self {
        Self {
            command,
            input: input.into(),
            outputs,
        }
    }

    /// Every file the job reads: the mesh, then the data files its options name.
    pub fn input_files(&self) -> Vec<PathBuf> {
        std::iter::once(self.input.clone())
            .chain(self.command.data_files())
            .collect()
    }

    /// Does the job: refuses outputs that name an input, reads the mesh (within the context's
    /// read limits), then
    /// [`Job::run_with_mesh`] with the input path as its name.
    pub fn run(&self, context: &RunContext) -> Result<JobOutcome, JobError> {
        let inputs = self.input_files();
        let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        ensure_not_input(self.outputs.paths().map(PathBuf::as_path), &inputs)?;
        context.checkpoint(Stage::Reading, &self.input.display().to_string())?;
        let loaded =
            read_mesh_with_limits(&self.input, context.read_limits()).map_err(|source| {
                JobError::ReadMesh {
                    path: self.input.clone(),
                    source,
                }
            })?;
        let label = self.input.display().to_string();
        self.run_with_mesh(&loaded.mesh, &label, context)
    }

    /// Does the job on a mesh already in memory (the job's `input` is not read), naming it
    /// `label` in errors and the report: maps, measures, draws and writes. On success every output
    /// is in place; on failure or cancellation none is written (nothing half-written is left).
    ///
    /// Vertices no face uses are left out of the map and come back, with their ids, in every
    /// per-vertex output (without coordinates; see the `unused` module) and in the report's
    /// `vertices`, beside `unreferenced_vertices`.
    pub fn run_with_mesh(
        &self,
        mesh: &TriMesh,
        label: &str,
        context: &RunContext,
    ) -> Result<JobOutcome, JobError> {
        let Some((compact, expansion)) = Expansion::of(mesh) else {
            return self.run_on(mesh, label, context, None);
        };
        self.run_on(&compact, label, context, Some(expansion))
    }

    /// [`Job::run_with_mesh`] on a mesh every vertex of which a face uses, its per-vertex
    /// outputs renumbered by `expansion` when given.
    fn run_on(
        &self,
        mesh: &TriMesh,
        label: &str,
        context: &RunContext,
        expansion: Option<Expansion>,
    ) -> Result<JobOutcome, JobError> {
        let mut files = Staging::new(context);
        files.expansion = expansion;
        let mut run = Run {
            mesh,
            label,
            outputs: &self.outputs,
            files,
            warnings: Vec::new(),
            distortion: None,
            context,
        };
        if self.outputs.overlay_out.is_some() && !matches!(self.command, MapCommand::Sphere(_)) {
            return Err(JobError::UnsupportedOutput {
                command: self.command.name(),
                output: "overlay_out",
                reason: "per-vertex distortion overlays are written by sphere maps",
            });
        }
        let report = match &self.command {
            MapCommand::Disk(o) => crate::planar::disk(&mut run, o)?,
            MapCommand::Sphere(o) => crate::sphere::sphere(&mut run, o)?,
            MapCommand::Annulus(o) => crate::planar::annulus(&mut run, o)?,
            MapCommand::Rectangle(o) => crate::planar::rectangle(&mut run, o)?,
            MapCommand::CircleDomain(o) => crate::planar::circle_domain(&mut run, o)?,
            MapCommand::Slit(o) => crate::planar::slit(&mut run, o)?,
            MapCommand::Torus(o) => crate::closed::torus(&mut run, o)?,
            MapCommand::Hyperbolic(_) => crate::closed::hyperbolic(&mut run)?,
            MapCommand::Flatten(o) => crate::flow::flatten(&mut run, o)?,
            MapCommand::Ricci(o) => crate::ricci::ricci(&mut run, o)?,
        };
        let mut report = report;
        if let Some(e) = &run.files.expansion {
            let warning = e.annotate(&mut report);
            run.warnings.push(warning);
        }
        if let Some(path) = &self.outputs.report {
            run.files.json(path, &report)?;
        }
        let written = run.files.commit()?;
        Ok(JobOutcome {
            report,
            written,
            warnings: run.warnings,
            distortion: run.distortion,
        })
    }
}
