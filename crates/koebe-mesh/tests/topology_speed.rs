//! Build time of connectivity and topology on a million-face grid. Run with
//! `cargo test --release -p koebe-mesh --test topology_speed -- --ignored --nocapture`; the test
//! checks the counts and prints the times (it does not judge them).

#[path = "topology_shapes.rs"]
mod shapes;

use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::validate::validate;
use std::time::Instant;

#[test]
#[ignore = "timing: run in release with --ignored --nocapture"]
fn million_face_grid() {
    let n = 708; // 2 n^2 = 1 002 528 faces
    let mesh = shapes::grid(n);
    // Best wall time of a few runs, and the mean CPU time of the process per run (user + system,
    // all threads), which a busy machine inflates much less than the wall time.
    let best = |f: &mut dyn FnMut()| {
        let runs = 6;
        let cpu0 = cpu_seconds();
        let wall = (0..runs)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e3
            })
            .fold(f64::INFINITY, f64::min);
        let cpu = cpu_seconds()
            .zip(cpu0)
            .map(|(b, a)| (b - a) * 1e3 / runs as f64);
        Timing { wall, cpu }
    };
    let mut he = None;
    let t_he = best(&mut || he = Some(HalfedgeMesh::new(&mesh).unwrap()));
    let mut topo = None;
    let t_topo = best(&mut || topo = Some(Topology::new(&mesh).unwrap()));
    let mut fast = None;
    let t_fast = best(&mut || fast = Some(Topology::from_halfedges(he.as_ref().unwrap())));
    // The reference: reading the same mesh from binary PLY.
    let path =
        std::env::temp_dir().join(format!("koebe-topology-speed-{}.ply", std::process::id()));
    koebe_mesh::io::write_mesh(&path, &mesh, &koebe_mesh::io::WriteOptions::default()).unwrap();
    let mut loaded = None;
    let t_read = best(&mut || loaded = Some(koebe_mesh::io::read_mesh(&path).unwrap()));
    let _ = std::fs::remove_file(&path);
    assert_eq!(loaded.unwrap().mesh, mesh);
    let mut problems = Vec::new();
    let t_val = best(&mut || problems = validate(&mesh, None));
    let (he, topo) = (he.unwrap(), topo.unwrap());
    let (v, f) = ((n + 1) as usize * (n + 1) as usize, 2 * (n * n) as usize);
    let e = v + f - 1;
    assert_eq!((topo.vertices, topo.faces, topo.edges), (v, f, e));
    assert_eq!(he.edge_count(), e);
    assert_eq!(topo.genus, Some(0));
    assert_eq!(topo.boundary_loops[0].len(), 4 * n as usize);
    assert!(problems.is_empty());
    assert!(fast.unwrap() == topo);
    println!(
        "{f} faces, {} threads (wall best of 6 / CPU mean): binary PLY read {t_read}; \
         connectivity {t_he}; topology {t_topo}; topology from the connectivity {t_fast}; \
         validation {t_val}",
        rayon::current_num_threads()
    );
}

struct Timing {
    wall: f64,
    cpu: Option<f64>,
}

impl std::fmt::Display for Timing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.cpu {
            Some(cpu) => write!(f, "{:.1} ms / {:.0} ms", self.wall, cpu),
            None => write!(f, "{:.1} ms", self.wall),
        }
    }
}

/// User plus system CPU time of this process, from `/proc/self/stat` (Linux; `None` elsewhere).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // Fields 14 and 15 of the file (utime, stime) are 11 and 12 after the command name.
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}
