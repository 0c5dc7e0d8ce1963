//! `koebe-bench`: timings of Koebe's building blocks on generated and real meshes.
//!
//! For each size it generates a wavy grid surface (a disk, so every operator is well posed); with
//! `--meshes` it also reads real disk meshes (and, with `--subdivide`, their midpoint
//! subdivisions). Each mesh is written as binary PLY and OBJ into a temporary directory, and the
//! program reports the median of repeated runs of:
//! binary PLY read, OBJ read, halfedge connectivity plus topology, cotan Laplacian assembly, and one
//! sparse Cholesky factorization (symbolic + numeric) of the Laplacian's interior block. With
//! `--json` it prints the figures as JSON for the side-by-side comparison with other libraries
//! (`apps/koebe-bench/peers.py`).

use anyhow::{Context, Result};
use clap::Parser;
use koebe_conformal::{disk_map, DiskBoundary, DiskMethod, DiskOptions};
use koebe_linalg::{submatrix, Cholesky, SparseMatrix};
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::io::{read_mesh, write_mesh, WriteOptions};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Parser)]
#[command(about = "Benchmarks of Koebe's building blocks on generated meshes")]
struct Args {
    /// Approximate face counts to generate.
    #[arg(long, value_delimiter = ',', default_values_t = vec![10_000usize, 100_000, 1_000_000, 2_000_000])]
    sizes: Vec<usize>,
    /// Repetitions per measurement (the median is reported).
    #[arg(long, default_value_t = 3)]
    repeat: usize,
    /// Directory for the generated files (kept, so peers can read the same files).
    #[arg(long)]
    dir: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also time every disk map (Tutte, harmonic, LSCM, SCP, BFF) on each mesh, in `--repeat`
    /// interleaved rounds with one factorization of the interior Laplacian each (ratios per round).
    #[arg(long)]
    maps: bool,
    /// Instead of the grids, time the sphere maps on subdivided icospheres with a bump, at these
    /// subdivision levels (level 5 has 10k vertices, level 8 has 655k).
    #[arg(long, value_delimiter = ',')]
    sphere_levels: Vec<u32>,
    /// Real meshes (any format the reader knows) to time besides the grids, each written as binary
    /// PLY and OBJ into the benchmark directory so that peers read the same files.
    #[arg(long, value_delimiter = ',')]
    meshes: Vec<PathBuf>,
    /// Midpoint subdivision levels of each `--meshes` mesh also timed (each level has 4 times the
    /// faces: 1,2,3,4 takes a 17k-vertex face scan to about 1.1M vertices).
    #[arg(long, value_delimiter = ',')]
    subdivide: Vec<u32>,
    /// Only the real meshes, no grids.
    #[arg(long)]
    no_grids: bool,
    /// With `--sphere-levels`: the largest vertex count on which the angles refinement is timed.
    #[arg(long, default_value_t = 200_000)]
    angles_up_to: usize,
}

/// One row of measurements, seconds.
struct Row {
    /// The mesh: `grid` or the file stem of a real mesh with its subdivision level.
    name: String,
    faces: usize,
    vertices: usize,
    ply: PathBuf,
    obj: PathBuf,
    read_ply: f64,
    read_obj: f64,
    connectivity: f64,
    laplacian: f64,
    cholesky: f64,
    /// Each disk map's timing (empty unless `--maps`).
    maps: Vec<MapTime>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let dir = match &args.dir {
        Some(d) => d.clone(),
        None => std::env::temp_dir().join("koebe-bench"),
    };
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    if !args.sphere_levels.is_empty() {
        return sphere_table(&args.sphere_levels, args.angles_up_to);
    }
    let mut rows = Vec::new();
    let repeat = args.repeat.max(1);
    if !args.no_grids {
        for &target in &args.sizes {
            let mesh = wavy_grid(target);
            rows.push(measure("grid", &mesh, &dir, repeat, args.maps)?);
            if !args.json {
                eprintln!("measured {} faces", rows.last().map_or(0, |r| r.faces));
            }
        }
    }
    for path in &args.meshes {
        let mesh = read_mesh(path)
            .with_context(|| format!("cannot read {}", path.display()))?
            .mesh;
        let stem = path
            .file_name()
            .and_then(|s| s.to_str())
            .and_then(|s| s.split('.').next())
            .unwrap_or("mesh")
            .to_string();
        let mut levels = vec![0];
        levels.extend(args.subdivide.iter().copied().filter(|&l| l > 0));
        for level in levels {
            let name = if level == 0 {
                stem.clone()
            } else {
                format!("{stem}_sub{level}")
            };
            let mut m = mesh.clone();
            for _ in 0..level {
                m = midpoint_subdivision(&m);
            }
            rows.push(measure(&name, &m, &dir, repeat, args.maps)?);
            if !args.json {
                eprintln!("measured {name}");
            }
        }
    }
    if args.json {
        print_json(&rows);
    } else {
        print_table(&rows);
    }
    Ok(())
}

fn measure(name: &str, mesh: &TriMesh, dir: &Path, repeat: usize, maps: bool) -> Result<Row> {
    let ply = dir.join(format!("{name}_{}.ply", mesh.face_count()));
    let obj = dir.join(format!("{name}_{}.obj", mesh.face_count()));
    write_mesh(&ply, mesh, &WriteOptions::default())?;
    write_mesh(&obj, mesh, &WriteOptions::default())?;

    let read_ply = median_seconds(repeat, || read_mesh(&ply).map(|_| ()))?;
    let read_obj = median_seconds(repeat, || read_mesh(&obj).map(|_| ()))?;
    let connectivity = median_seconds(repeat, || {
        let halfedges = HalfedgeMesh::new(mesh)?;
        let topology = Topology::from_halfedges(&halfedges);
        std::hint::black_box((halfedges.edge_count(), topology.genus));
        Ok::<(), koebe_mesh::MeshError>(())
    })?;
    let laplacian = median_seconds(repeat, || {
        std::hint::black_box(koebe_discrete::cotan_laplacian(mesh));
        Ok::<(), anyhow::Error>(())
    })?;
    let l = koebe_discrete::cotan_laplacian(mesh);
    let topology = Topology::new(mesh)?;
    let boundary = topology.is_boundary_vertex();
    let interior: Vec<usize> = (0..mesh.vertex_count()).filter(|&v| !boundary[v]).collect();
    let block = submatrix(&l, &interior, &interior);
    let cholesky = median_seconds(repeat, || Cholesky::new(&block).map(|_| ()))?;
    let map_times = if maps {
        disk_map_rounds(mesh, &block, &topology, repeat)?
    } else {
        Vec::new()
    };
    Ok(Row {
        name: name.to_string(),
        faces: mesh.face_count(),
        vertices: mesh.vertex_count(),
        ply,
        obj,
        read_ply,
        read_obj,
        connectivity,
        laplacian,
        cholesky,
        maps: map_times,
    })
}

/// One disk map timing: median seconds over the rounds and the median of the per-round ratios.
struct MapTime {
    name: &'static str,
    seconds: f64,
    /// Median over rounds of the map's time divided by the same round's one factorization
    /// (symbolic + numeric) of the interior Laplacian.
    per_factorization: f64,
    /// The same against that factorization plus one solve with it.
    per_factorization_and_solve: f64,
}

/// Times every disk map in `repeat` interleaved rounds: each round factors `block` (the interior
/// cotan Laplacian), solves once with it, then runs every method, so that each ratio compares
/// timings taken moments apart (the machine's load drifts between rounds, not within one).
/// `topology` is the mesh's, whose boundary loop places the rectangle's corners.
fn disk_map_rounds(
    mesh: &TriMesh,
    block: &SparseMatrix,
    topology: &Topology,
    repeat: usize,
) -> Result<Vec<MapTime>> {
    let rhs = vec![1.0; block.nrows()];
    let rectangle = rectangle_corners(topology)?;
    let mut seconds = vec![Vec::new(); DISK_METHODS.len()];
    let mut ratio = vec![Vec::new(); DISK_METHODS.len()];
    let mut ratio_solve = vec![Vec::new(); DISK_METHODS.len()];
    for _ in 0..repeat {
        let start = Instant::now();
        let factor = Cholesky::new(block)?;
        let factorization = start.elapsed().as_secs_f64();
        std::hint::black_box(factor.solve(&rhs));
        let with_solve = start.elapsed().as_secs_f64();
        for (k, (name, method)) in DISK_METHODS.iter().enumerate() {
            let mut options = DiskOptions::new(*method);
            if *name == "bff-rect" {
                options = options.with_boundary(rectangle.clone());
            }
            let start = Instant::now();
            std::hint::black_box(disk_map(mesh, &options)?);
            let t = start.elapsed().as_secs_f64();
            seconds[k].push(t);
            ratio[k].push(t / factorization);
            ratio_solve[k].push(t / with_solve);
        }
    }
    Ok(DISK_METHODS
        .iter()
        .enumerate()
        .map(|(k, (name, _))| MapTime {
            name,
            seconds: median(&mut seconds[k]),
            per_factorization: median(&mut ratio[k]),
            per_factorization_and_solve: median(&mut ratio_solve[k]),
        })
        .collect())
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The disk methods timed with `--maps`, by their command-line names; `bff-rect` is BFF onto a
/// rectangle (exterior angles `pi / 2` at four boundary vertices a quarter of the loop apart), a
/// target that solves a Neumann problem besides the Dirichlet ones.
const DISK_METHODS: [(&str, DiskMethod); 6] = [
    ("tutte", DiskMethod::Tutte),
    ("harmonic", DiskMethod::Harmonic),
    ("lscm", DiskMethod::Lscm),
    ("scp", DiskMethod::Scp),
    ("bff", DiskMethod::Bff),
    ("bff-rect", DiskMethod::Bff),
];

/// Right-angle corners at four boundary vertices a quarter of the (first) boundary loop apart.
fn rectangle_corners(topology: &Topology) -> Result<DiskBoundary> {
    let boundary = topology
        .boundary_loops
        .first()
        .context("the mesh has no boundary")?;
    let m = boundary.len();
    Ok(DiskBoundary::Angles(
        (0..4)
            .map(|k| (boundary[k * m / 4] as usize, std::f64::consts::FRAC_PI_2))
            .collect(),
    ))
}

/// Median wall-clock seconds of `repeat` runs of `f`.
fn median_seconds<E: Into<anyhow::Error>>(
    repeat: usize,
    mut f: impl FnMut() -> Result<(), E>,
) -> Result<f64> {
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        let start = Instant::now();
        f().map_err(Into::into)?;
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// A height-field grid of about `target_faces` triangles over the unit square, z = 0.1 sin(2 pi x) cos(2 pi y),
/// with alternating diagonals.
pub fn wavy_grid(target_faces: usize) -> TriMesh {
    let n = ((target_faces as f64 / 2.0).sqrt().round() as usize).max(2);
    let mut positions = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            let z = 0.1
                * (2.0 * std::f64::consts::PI * x).sin()
                * (2.0 * std::f64::consts::PI * y).cos();
            positions.push([x, y, z]);
        }
    }
    let triangles = koebe_testdata::grid_triangles(n, n, koebe_testdata::Diagonals::Alternating);
    TriMesh::new(positions, triangles).expect("grid indices are in range")
}

/// Midpoint subdivision: every triangle split into four by its edge midpoints (shared between
/// the two faces of an edge), so a disk stays a disk with four times the faces.
pub fn midpoint_subdivision(mesh: &TriMesh) -> TriMesh {
    let mut positions = mesh.positions().to_vec();
    let mut midpoints = std::collections::HashMap::new();
    let mut midpoint = |a: u32, b: u32, positions: &mut Vec<[f64; 3]>| -> u32 {
        *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
            let (p, q) = (positions[a as usize], positions[b as usize]);
            positions.push([
                0.5 * (p[0] + q[0]),
                0.5 * (p[1] + q[1]),
                0.5 * (p[2] + q[2]),
            ]);
            (positions.len() - 1) as u32
        })
    };
    let mut triangles = Vec::with_capacity(4 * mesh.face_count());
    for &[a, b, c] in mesh.triangles() {
        let ab = midpoint(a, b, &mut positions);
        let bc = midpoint(b, c, &mut positions);
        let ca = midpoint(c, a, &mut positions);
        triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    TriMesh::new(positions, triangles).expect("subdivided indices are in range")
}

fn print_table(rows: &[Row]) {
    println!("| mesh | faces | vertices | read binary PLY | read OBJ | connectivity + topology | cotan Laplacian | Cholesky (interior) | connectivity / PLY read | Laplacian / Cholesky |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.2} |",
            r.name,
            r.faces,
            r.vertices,
            ms(r.read_ply),
            ms(r.read_obj),
            ms(r.connectivity),
            ms(r.laplacian),
            ms(r.cholesky),
            r.connectivity / r.read_ply,
            r.laplacian / r.cholesky
        );
    }
    if rows.iter().any(|r| !r.maps.is_empty()) {
        println!();
        println!(
            "| mesh | faces | vertices | Cholesky (interior) | {} |",
            DISK_METHODS.map(|(n, _)| n).join(" | ")
        );
        println!("|---|---:|---:|---:|{}", "---:|".repeat(DISK_METHODS.len()));
        for r in rows {
            // BFF against one factorization plus one solve, the others against one factorization.
            let cells: Vec<String> = r
                .maps
                .iter()
                .map(|m| {
                    if m.name.starts_with("bff") {
                        format!(
                            "{} ({:.2}x f+s)",
                            ms(m.seconds),
                            m.per_factorization_and_solve
                        )
                    } else {
                        format!("{} ({:.2}x)", ms(m.seconds), m.per_factorization)
                    }
                })
                .collect();
            println!(
                "| {} | {} | {} | {} | {} |",
                r.name,
                r.faces,
                r.vertices,
                ms(r.cholesky),
                cells.join(" | ")
            );
        }
    }
}

fn ms(seconds: f64) -> String {
    format!("{:.1} ms", seconds * 1e3)
}

fn print_json(rows: &[Row]) {
    let items: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "name": r.name,
                "faces": r.faces,
                "vertices": r.vertices,
                "ply": r.ply,
                "obj": r.obj,
                "read_ply": r.read_ply,
                "read_obj": r.read_obj,
                "connectivity": r.connectivity,
                "laplacian": r.laplacian,
                "cholesky": r.cholesky,
                "maps": r.maps.iter().map(|m| (m.name.to_string(), m.seconds)).collect::<std::collections::BTreeMap<_, _>>(),
                "map_ratios": r.maps.iter().map(|m| (m.name.to_string(), serde_json::json!({
                    "per_factorization": m.per_factorization,
                    "per_factorization_and_solve": m.per_factorization_and_solve,
                }))).collect::<std::collections::BTreeMap<_, _>>(),
            })
        })
        .collect();
    println!("{}", serde_json::Value::Array(items));
}

/// Times the linear sphere map and both refinements on bumpy icospheres, each also as a ratio to one
/// Cholesky factorization (symbolic + numeric) of the mesh's cotan Laplacian with one vertex removed.
fn sphere_table(levels: &[u32], angles_up_to: usize) -> Result<()> {
    use koebe_conformal::sphere::{spherical_conformal_map, SphereOptions, SphereRefine};
    println!("| vertices | faces | Cholesky | linear | conformal | angles |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for &level in levels {
        let mesh = bumpy_icosphere(level);
        let n = mesh.vertex_count();
        let l = koebe_discrete::cotan_laplacian(&mesh);
        let keep: Vec<usize> = (1..n).collect();
        let block = submatrix(&l, &keep, &keep);
        let cholesky = median_seconds(1, || Cholesky::new(&block).map(|_| ()))?;
        let mut cells = Vec::new();
        for refine in [
            SphereRefine::None,
            SphereRefine::Conformal,
            SphereRefine::Angles,
        ] {
            if refine == SphereRefine::Angles && n > angles_up_to {
                cells.push("-".to_string());
                continue;
            }
            let options = SphereOptions::new().with_refine(refine);
            let start = Instant::now();
            let map = spherical_conformal_map(&mesh, &options)?;
            let t = start.elapsed().as_secs_f64();
            cells.push(format!(
                "{} ({:.1}x, {} it.)",
                ms(t),
                t / cholesky,
                map.iterations
            ));
        }
        println!(
            "| {} | {} | {} | {} |",
            n,
            mesh.face_count(),
            ms(cholesky),
            cells.join(" | ")
        );
    }
    Ok(())
}

/// An icosphere subdivided `level` times, pushed out by a smooth bump r = 1 + 0.5 x y z.
fn bumpy_icosphere(level: u32) -> TriMesh {
    let (mut positions, triangles) = koebe_testdata::icosphere(level);
    for p in &mut positions {
        let bump = 1.0 + 0.5 * p[0] * p[1] * p[2];
        *p = p.map(|c| c * bump);
    }
    TriMesh::new(positions, triangles).expect("icosphere indices are in range")
}
