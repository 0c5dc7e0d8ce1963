//! Laplacian assembly time against one sparse Cholesky factorization, and faer's orderings.
//!
//! Run with `cargo run --release -p koebe-discrete --example laplacian_speed [-- CELLS]`: a jittered
//! grid of `2 CELLS^2` faces (default 708 cells, about one million faces), the cotan Laplacian
//! from positions and from lengths, then the interior (Dirichlet) block factored with AMD, with
//! a coordinate nested-dissection ordering and (with a second argument `all`, slow: about ten
//! times the fill) the identity ordering.

#[path = "../tests/common/mod.rs"]
mod common;

use koebe_discrete::{cotan_laplacian, cotan_laplacian_from_lengths};
use koebe_linalg::{submatrix, Cholesky, CholeskyOrdering, SparseMatrix, SymbolicCholesky};
use koebe_mesh::geometry::face_edge_lengths;
use std::time::Instant;

fn main() {
    let cells: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(708);
    let (mesh, boundary) = common::jittered_grid(cells, 0.3, 1);
    println!(
        "mesh: {} vertices, {} faces; rayon threads {}",
        mesh.vertex_count(),
        mesh.face_count(),
        rayon::current_num_threads()
    );

    let l = best_of(3, || cotan_laplacian(&mesh)).1;
    let (t_pos, _) = best_of(3, || cotan_laplacian(&mesh));
    let (t_len_only, _) = {
        let lengths = face_edge_lengths(&mesh);
        best_of(3, || {
            cotan_laplacian_from_lengths(mesh.vertex_count(), mesh.triangles(), &lengths)
        })
    };
    let (t_len, _) = best_of(3, || {
        let lengths = face_edge_lengths(&mesh);
        cotan_laplacian_from_lengths(mesh.vertex_count(), mesh.triangles(), &lengths)
    });
    println!(
        "cotan_laplacian (positions): {:.3} s, nnz {}",
        t_pos,
        l.val().len()
    );
    println!(
        "cotan_laplacian_from_lengths: {:.3} s (+ lengths: {:.3} s)",
        t_len_only, t_len
    );

    let mut on_boundary = vec![false; mesh.vertex_count()];
    boundary
        .iter()
        .for_each(|&v| on_boundary[v as usize] = true);
    let interior: Vec<usize> = (0..mesh.vertex_count())
        .filter(|&v| !on_boundary[v])
        .collect();
    let (t_sub, a) = best_of(1, || submatrix(&l, &interior, &interior));
    println!(
        "interior block: {} x {}, {:.3} s to extract",
        a.nrows(),
        a.ncols(),
        t_sub
    );
    let points: Vec<[f64; 2]> = interior
        .iter()
        .map(|&v| [mesh.position(v)[0], mesh.position(v)[1]])
        .collect();

    let t0 = Instant::now();
    let nd = nested_dissection(&a, &points);
    let t_nd = t0.elapsed().as_secs_f64();
    let rhs: Vec<f64> = (0..a.nrows()).map(|i| (i as f64 * 0.37).sin()).collect();
    for (name, ordering, extra) in [
        ("AMD", CholeskyOrdering::Amd, 0.0),
        (
            "nested dissection (coordinates)",
            CholeskyOrdering::Custom(nd),
            t_nd,
        ),
        ("identity", CholeskyOrdering::Identity, 0.0),
    ] {
        let t0 = Instant::now();
        let symbolic = SymbolicCholesky::with_ordering(&a, &ordering).unwrap();
        let t_sym = t0.elapsed().as_secs_f64();
        let (t_num, chol) = best_of(2, || Cholesky::with_symbolic(&symbolic, &a).unwrap());
        let mut refactored = chol.clone();
        let t0 = Instant::now();
        refactored.refactor(&a).unwrap();
        let t_ref = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let x = chol.solve(&rhs);
        let t_solve = t0.elapsed().as_secs_f64();
        let residual = residual(&a, &x, &rhs);
        println!(
            "{name:>32}: ordering {extra:.3} s, symbolic {t_sym:.3} s, numeric {t_num:.3} s, refactor {t_ref:.3} s, \
             solve {t_solve:.3} s; factor nnz {}, supernodal {}, residual {residual:.1e}; \
             assembly / (symbolic + numeric) = {:.3}",
            symbolic.factor_len(),
            symbolic.is_supernodal(),
            t_pos / (t_sym + t_num + extra)
        );
    }
}

/// Best wall time of `runs` calls, and the last result.
fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        let r = f();
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best, out.expect("at least one run"))
}

fn residual(a: &SparseMatrix, x: &[f64], b: &[f64]) -> f64 {
    let ax = koebe_linalg::mul_vec(a, x);
    let r: f64 = ax
        .iter()
        .zip(b)
        .map(|(p, q)| (p - q).powi(2))
        .sum::<f64>()
        .sqrt();
    r / b.iter().map(|q| q * q).sum::<f64>().sqrt()
}

/// Nested dissection by coordinate bisection: split at the median of the wider axis, take as
/// separator the vertices of the lower half with a neighbour in the upper half, order both halves
/// recursively and the separator last.
fn nested_dissection(a: &SparseMatrix, points: &[[f64; 2]]) -> Vec<usize> {
    let n = a.nrows();
    let mut order = Vec::with_capacity(n);
    let mut side = vec![0u8; n]; // scratch: 1 = lower half, 2 = upper half of the current split
    let mut stack: Vec<(Vec<usize>, bool)> = vec![((0..n).collect(), false)];
    // Iterative post-order: a popped (set, true) is emitted; (set, false) is split.
    let mut emitted: Vec<Vec<usize>> = Vec::new();
    while let Some((set, leaf)) = stack.pop() {
        if leaf || set.len() <= 64 {
            emitted.push(set);
            continue;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &v in &set {
            for d in 0..2 {
                lo[d] = lo[d].min(points[v][d]);
                hi[d] = hi[d].max(points[v][d]);
            }
        }
        let axis = if hi[0] - lo[0] >= hi[1] - lo[1] { 0 } else { 1 };
        let mut sorted = set;
        let mid = sorted.len() / 2;
        sorted.select_nth_unstable_by(mid, |&p, &q| points[p][axis].total_cmp(&points[q][axis]));
        let (lower, upper) = sorted.split_at(mid);
        lower.iter().for_each(|&v| side[v] = 1);
        upper.iter().for_each(|&v| side[v] = 2);
        let mut left = Vec::with_capacity(lower.len());
        let mut separator = Vec::new();
        for &v in lower {
            let range = a.symbolic().col_range(v);
            if a.symbolic().row_idx()[range].iter().any(|&r| side[r] == 2) {
                separator.push(v);
            } else {
                left.push(v);
            }
        }
        let right = upper.to_vec();
        sorted.iter().for_each(|&v| side[v] = 0);
        // Pushed in reverse: left is processed first, then right, then the separator.
        stack.push((separator, true));
        stack.push((right, false));
        stack.push((left, false));
    }
    for set in emitted {
        order.extend(set);
    }
    order
}
