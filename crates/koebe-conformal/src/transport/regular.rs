//! The regular (weighted Delaunay) triangulation of weighted points in the plane, the dual of
//! their power diagram (Aurenhammer 1987).
//!
//! A weighted point `(p, h)` lifts to `(p, |p|^2 - h)` on the paraboloid; the regular triangulation
//! is the projection of the lower convex hull of the lifted points, and a point whose lift lies on
//! or above that hull is *hidden* (its power cell is empty). `spade` triangulates only unweighted
//! points, and the 3D hull crates at hand (quickhull in `parry3d-f64`) are not exact on the
//! coplanar lifts that cocircular points give, so the hull is built here by incremental insertion
//! with flips (Edelsbrunner and Shah, "Incremental topological flipping works for regular
//! triangulations", Algorithmica 1996): insert, split the containing triangle, then restore local
//! regularity with 2-2 flips and 3-1 flips (the latter hide a vertex). Both predicates, the
//! orientation in the plane and the lifted orientation in space, are Shewchuk's exact adaptive
//! predicates from the `robust` crate, so the result is the exact regular triangulation of the
//! (rounded) lifted points.
//!
//! Three far vertices enclose everything (a ghost triangle); they carry weight 0 and the caller
//! places them far enough that their power cells miss the region of interest.

use robust::{orient2d, orient3d, Coord, Coord3D};

const NONE: u32 = u32::MAX;

/// Why a regular triangulation could not be built.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum RegularError {
    /// Two sites share a position.
    Duplicate { site: usize, other: usize },
    /// A coordinate or weight is not finite.
    NonFinite { site: usize },
    /// The walk to a site did not end (a broken triangulation; never seen, but not a hang).
    Walk { site: usize },
    /// The triangulation's links disagreed with its triangles while `site` was inserted (a
    /// broken invariant; never seen, but an error rather than a panic).
    Inconsistent { site: usize },
}

/// Steps after which a point location walk gives up.
const WALK_LIMIT: usize = 10_000_000;

/// A regular triangulation: triangles over the sites and the three ghost vertices (indices
/// `n, n + 1, n + 2`), counter-clockwise, and which sites are hidden.
pub(crate) struct RegularTriangulation {
    /// Live triangles, counter-clockwise.
    pub triangles: Vec<[u32; 3]>,
    /// `hidden[i]`: site `i` is not a vertex (its power cell is empty).
    pub hidden: Vec<bool>,
}

struct Builder {
    xy: Vec<[f64; 2]>,
    lift: Vec<f64>,
    tri: Vec<[u32; 3]>,
    /// `nbr[t][k]`: the triangle across the edge opposite corner `k`.
    nbr: Vec<[u32; 3]>,
    alive: Vec<bool>,
    free: Vec<u32>,
    hidden: Vec<bool>,
    /// State of the walk's random choices.
    rng: u64,
    /// A live triangle near the last insertion, where the next walk starts.
    last: u32,
    /// The site being inserted, named by [`RegularError::Inconsistent`].
    inserting: u32,
}

impl Builder {
    fn o2(&self, a: u32, b: u32, c: u32) -> f64 {
        let p = |v: u32| Coord {
            x: self.xy[v as usize][0],
            y: self.xy[v as usize][1],
        };
        orient2d(p(a), p(b), p(c))
    }

    /// Positive when the lift of `d` lies below the lifted plane through `a, b, c` (counter-clockwise).
    fn below(&self, a: u32, b: u32, c: u32, d: u32) -> bool {
        let p = |v: u32| Coord3D {
            x: self.xy[v as usize][0],
            y: self.xy[v as usize][1],
            z: self.lift[v as usize],
        };
        orient3d(p(a), p(b), p(c), p(d)) > 0.0
    }

    fn new_tri(&mut self, v: [u32; 3], n: [u32; 3]) -> u32 {
        if let Some(t) = self.free.pop() {
            self.tri[t as usize] = v;
            self.nbr[t as usize] = n;
            self.alive[t as usize] = true;
            t
        } else {
            self.tri.push(v);
            self.nbr.push(n);
            self.alive.push(true);
            (self.tri.len() - 1) as u32
        }
    }

    fn kill(&mut self, t: u32) {
        self.alive[t as usize] = false;
        self.free.push(t);
    }

    /// In triangle `t` (if any), the neighbor pointer that was `old` becomes `new`.
    fn relink(&mut self, t: u32, old: u32, new: u32) {
        if t == NONE {
            return;
        }
        for k in 0..3 {
            if self.nbr[t as usize][k] == old {
                self.nbr[t as usize][k] = new;
                return;
            }
        }
    }

    /// The triangle across the edge of `t` opposite its vertex `v`.
    fn across(&self, t: u32, v: u32) -> Result<u32, RegularError> {
        let k = self.corner(t, v)?;
        Ok(self.nbr[t as usize][k])
    }

    /// The corner of `t` at vertex `v`; an error when `v` is not a vertex of `t`.
    fn corner(&self, t: u32, v: u32) -> Result<usize, RegularError> {
        self.tri[t as usize]
            .iter()
            .position(|&w| w == v)
            .ok_or(self.broken())
    }

    fn broken(&self) -> RegularError {
        RegularError::Inconsistent {
            site: self.inserting as usize,
        }
    }

    fn next_random(&mut self) -> u64 {
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        self.rng
    }

    /// Walks to the triangle containing vertex `q` (a randomized visibility walk, which terminates
    /// in any triangulation with probability one). Returns the triangle and the corner whose
    /// opposite edge holds `q`, if `q` lies on an edge.
    fn locate(&mut self, q: u32) -> Result<(u32, Option<usize>), RegularError> {
        let mut t = self.last;
        let mut steps = 0usize;
        'walk: loop {
            steps += 1;
            if steps > WALK_LIMIT {
                return Err(RegularError::Walk { site: q as usize });
            }
            let start = (self.next_random() % 3) as usize;
            let mut on_edge = None;
            for s in 0..3 {
                let k = (start + s) % 3;
                let [a, b] = [
                    self.tri[t as usize][(k + 1) % 3],
                    self.tri[t as usize][(k + 2) % 3],
                ];
                let o = self.o2(a, b, q);
                if o < 0.0 {
                    t = self.nbr[t as usize][k];
                    continue 'walk;
                }
                if o == 0.0 {
                    on_edge = Some(k);
                }
            }
            return Ok((t, on_edge));
        }
    }

    fn insert(&mut self, q: u32) -> Result<(), RegularError> {
        self.inserting = q;
        let (t, on_edge) = self.locate(q)?;
        let [a, b, c] = self.tri[t as usize];
        for v in [a, b, c] {
            if self.xy[v as usize] == self.xy[q as usize] {
                return Err(RegularError::Duplicate {
                    site: q as usize,
                    other: v as usize,
                });
            }
        }
        let mut stack = Vec::new();
        match on_edge {
            None => {
                if !self.below(a, b, c, q) {
                    self.hidden[q as usize] = true;
                    return Ok(());
                }
                let [na, nb, nc] = self.nbr[t as usize];
                // Slot t is kept for the first new triangle (reusing freed slots while outer
                // triangles still point at them would confuse the relinking).
                let t0 = t;
                self.tri[t0 as usize] = [q, b, c];
                let t1 = self.new_tri([q, c, a], [nb, NONE, NONE]);
                let t2 = self.new_tri([q, a, b], [nc, NONE, NONE]);
                self.nbr[t0 as usize] = [na, t1, t2];
                self.nbr[t1 as usize][1] = t2;
                self.nbr[t1 as usize][2] = t0;
                self.nbr[t2 as usize][1] = t0;
                self.nbr[t2 as usize][2] = t1;
                self.relink(nb, t, t1);
                self.relink(nc, t, t2);
                stack.extend([t0, t1, t2]);
            }
            Some(k) => {
                // q on the edge (u, w) opposite corner k of t = (x, u, w); s = (w, u, y) across it.
                let x = self.tri[t as usize][k];
                let u = self.tri[t as usize][(k + 1) % 3];
                let w = self.tri[t as usize][(k + 2) % 3];
                let s = self.nbr[t as usize][k];
                let y = self.tri[s as usize][(self.corner(s, u)? + 1) % 3];
                // Hidden when the lift of q is not below the lifted edge: it is below the plane of
                // t exactly when it is below the segment's lift, which either triangle decides.
                if !self.below(x, u, w, q) {
                    self.hidden[q as usize] = true;
                    return Ok(());
                }
                let t_xu = self.across(t, w)?;
                let t_wx = self.across(t, u)?;
                let s_uy = self.across(s, w)?;
                let s_yw = self.across(s, u)?;
                // Slots t and s are kept for the first two new triangles (see above).
                let (a0, a1) = (t, s);
                self.tri[a0 as usize] = [q, x, u];
                self.tri[a1 as usize] = [q, u, y];
                self.nbr[a0 as usize][0] = t_xu;
                self.nbr[a1 as usize][0] = s_uy;
                let a2 = self.new_tri([q, y, w], [s_yw, NONE, NONE]);
                let a3 = self.new_tri([q, w, x], [t_wx, NONE, NONE]);
                let ring = [a0, a1, a2, a3];
                for i in 0..4 {
                    let tri = ring[i] as usize;
                    // Corner 1's opposite edge is (tri[2], q): the next triangle; corner 2's is
                    // (q, tri[1]): the previous one.
                    self.nbr[tri][1] = ring[(i + 1) % 4];
                    self.nbr[tri][2] = ring[(i + 3) % 4];
                }
                self.relink(t_wx, t, a3);
                self.relink(s_yw, s, a2);
                stack.extend(ring);
            }
        }
        self.restore(q, stack)
    }

    /// Flips until every edge of the star of `q` is locally regular.
    fn restore(&mut self, q: u32, mut stack: Vec<u32>) -> Result<(), RegularError> {
        while let Some(t) = stack.pop() {
            if !self.alive[t as usize] {
                continue;
            }
            self.last = t;
            let kq = self.corner(t, q)?;
            let a = self.tri[t as usize][(kq + 1) % 3];
            let b = self.tri[t as usize][(kq + 2) % 3];
            let u = self.nbr[t as usize][kq];
            if u == NONE {
                continue;
            }
            let d = self.tri[u as usize][(self.corner(u, a)? + 1) % 3];
            if !self.below(q, a, b, d) {
                continue;
            }
            let convex_a = self.o2(q, a, d) > 0.0;
            let convex_b = self.o2(q, d, b) > 0.0;
            if convex_a && convex_b {
                let t_qa = self.across(t, b)?;
                let t_bq = self.across(t, a)?;
                let u_ad = self.across(u, b)?;
                let u_db = self.across(u, a)?;
                self.tri[t as usize] = [q, a, d];
                self.tri[u as usize] = [q, d, b];
                self.nbr[t as usize] = [u_ad, u, t_qa];
                self.nbr[u as usize] = [u_db, t_bq, t];
                self.relink(u_ad, u, t);
                self.relink(t_bq, t, u);
                stack.extend([t, u]);
            } else if !convex_a && self.o2(q, a, d) < 0.0 {
                // Reflex at a: a of degree 3 (triangles qab, bad, adq) is hidden by a 3-1 flip.
                let w = self.across(t, b)?;
                if w != NONE && self.tri[w as usize].contains(&d) {
                    self.hide(a, [t, u, w], [q, d, b])?;
                    stack.push(t);
                }
            } else if !convex_b && self.o2(q, d, b) < 0.0 {
                let w = self.across(t, a)?;
                if w != NONE && self.tri[w as usize].contains(&d) {
                    self.hide(b, [t, u, w], [q, a, d])?;
                    stack.push(t);
                }
            }
        }
        Ok(())
    }

    /// A 3-1 flip: the three triangles `star` around vertex `v` (of degree 3) become the
    /// counter-clockwise triangle `outer` of its three neighbours, in the slot of `star[0]`; `v`
    /// becomes hidden.
    fn hide(&mut self, v: u32, star: [u32; 3], outer: [u32; 3]) -> Result<(), RegularError> {
        let mut links = [(NONE, NONE); 3];
        for (k, link) in links.iter_mut().enumerate() {
            let edge = [outer[(k + 1) % 3], outer[(k + 2) % 3]];
            let old = star
                .into_iter()
                .find(|&s| edge.iter().all(|e| self.tri[s as usize].contains(e)))
                .ok_or(self.broken())?;
            *link = (self.across(old, v)?, old);
        }
        let t = star[0];
        self.tri[t as usize] = outer;
        self.nbr[t as usize] = links.map(|(n, _)| n);
        for (n, old) in links {
            self.relink(n, old, t);
        }
        self.kill(star[1]);
        self.kill(star[2]);
        self.hidden[v as usize] = true;
        Ok(())
    }
}

/// The regular triangulation of the sites `xy` with weights `weight` (power distance
/// `|x - p|^2 - weight`), inside a ghost triangle of circumradius `ghost_radius` around the
/// origin.
pub(crate) fn regular_triangulation(
    xy: &[[f64; 2]],
    weight: &[f64],
    ghost_radius: f64,
) -> Result<RegularTriangulation, RegularError> {
    let n = xy.len();
    for i in 0..n {
        if !(xy[i][0].is_finite() && xy[i][1].is_finite() && weight[i].is_finite()) {
            return Err(RegularError::NonFinite { site: i });
        }
    }
    let mut pts = xy.to_vec();
    let mut lift: Vec<f64> = (0..n)
        .map(|i| xy[i][0] * xy[i][0] + xy[i][1] * xy[i][1] - weight[i])
        .collect();
    for k in 0..3 {
        let angle = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::TAU / 3.0;
        let g = [ghost_radius * angle.cos(), ghost_radius * angle.sin()];
        pts.push(g);
        lift.push(g[0] * g[0] + g[1] * g[1]);
    }
    let g = n as u32;
    let mut b = Builder {
        xy: pts,
        lift,
        tri: vec![[g, g + 1, g + 2]],
        nbr: vec![[NONE; 3]],
        alive: vec![true],
        free: Vec::new(),
        hidden: vec![false; n + 3],
        rng: 0x9e37_79b9_7f4a_7c15,
        last: 0,
        inserting: 0,
    };
    for &q in &insertion_order(xy) {
        b.insert(q)?;
    }
    let triangles = b
        .tri
        .iter()
        .zip(&b.alive)
        .filter(|(_, &alive)| alive)
        .map(|(t, _)| *t)
        .collect();
    b.hidden.truncate(n);
    Ok(RegularTriangulation {
        triangles,
        hidden: b.hidden,
    })
}

/// The sites sorted along a Z-order (Morton) curve of a 1024 by 1024 grid over their bounding
/// box, so that each walk starts next to its target.
fn insertion_order(xy: &[[f64; 2]]) -> Vec<u32> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in xy {
        for c in 0..2 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let spread = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    let cell = |v: f64, c: usize| (((v - lo[c]) / spread) * 1023.0).round() as u32;
    let morton = |p: &[f64; 2]| {
        let (x, y) = (cell(p[0], 0), cell(p[1], 1));
        let mut code = 0u64;
        for bit in 0..10 {
            code |= (((x >> bit) & 1) as u64) << (2 * bit);
            code |= (((y >> bit) & 1) as u64) << (2 * bit + 1);
        }
        code
    };
    let mut keyed: Vec<(u64, u32)> = xy
        .iter()
        .enumerate()
        .map(|(i, p)| (morton(p), i as u32))
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether every edge between two live triangles is locally regular and no visible site is
    /// below any triangle's lifted plane (checked by brute force).
    fn check_regular(xy: &[[f64; 2]], w: &[f64], rt: &RegularTriangulation) {
        let lift = |i: usize| xy[i][0] * xy[i][0] + xy[i][1] * xy[i][1] - w[i];
        for t in &rt.triangles {
            if t.iter().any(|&v| v as usize >= xy.len()) {
                continue;
            }
            let c = |v: u32| Coord3D {
                x: xy[v as usize][0],
                y: xy[v as usize][1],
                z: lift(v as usize),
            };
            assert!(
                orient2d(
                    Coord {
                        x: c(t[0]).x,
                        y: c(t[0]).y
                    },
                    Coord {
                        x: c(t[1]).x,
                        y: c(t[1]).y
                    },
                    Coord {
                        x: c(t[2]).x,
                        y: c(t[2]).y
                    }
                ) > 0.0
            );
            for (d, q) in xy.iter().enumerate() {
                let p = Coord3D {
                    x: q[0],
                    y: q[1],
                    z: lift(d),
                };
                assert!(
                    orient3d(c(t[0]), c(t[1]), c(t[2]), p) <= 0.0,
                    "site {d} below the lift of triangle {t:?}"
                );
            }
        }
    }

    fn scattered(n: usize, seed: u64) -> Vec<[f64; 2]> {
        let mut s = seed;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| [2.0 * next() - 1.0, 2.0 * next() - 1.0])
            .collect()
    }

    /// Unweighted sites: none hidden, `n + 3` vertices with a hull of 3 ghosts, so
    /// `2 (n + 3) - 5` triangles, and the triangulation regular (Delaunay).
    fn check_unweighted_delaunay(xy: &[[f64; 2]]) {
        let w = vec![0.0; xy.len()];
        let rt = regular_triangulation(xy, &w, 100.0).unwrap();
        assert!(rt.hidden.iter().all(|h| !h));
        assert_eq!(rt.triangles.len(), 2 * (xy.len() + 3) - 5);
        check_regular(xy, &w, &rt);
    }

    #[test]
    fn unweighted_points_give_the_delaunay_triangulation_with_euler_count() {
        let xy = scattered(300, 7);
        check_unweighted_delaunay(&xy);
    }

    #[test]
    fn weighted_points_hide_the_dominated_ones_and_stay_regular() {
        let xy = scattered(400, 11);
        let w: Vec<f64> = scattered(400, 5).iter().map(|p| 0.05 * p[0]).collect();
        let rt = regular_triangulation(&xy, &w, 100.0).unwrap();
        check_regular(&xy, &w, &rt);
        let visible = rt.hidden.iter().filter(|h| !**h).count();
        assert!(visible < xy.len(), "some site should be hidden");
        assert_eq!(rt.triangles.len(), 2 * (visible + 3) - 5);
        // A hidden site is above the lower hull: never below a triangle (checked above) and
        // every visible site is a vertex.
        let mut used = vec![false; xy.len() + 3];
        for t in &rt.triangles {
            for &v in t {
                used[v as usize] = true;
            }
        }
        for (i, hidden) in rt.hidden.iter().enumerate() {
            assert_eq!(used[i], !hidden, "site {i}");
        }
    }

    #[test]
    fn cocircular_grid_points_are_triangulated() {
        let mut xy = Vec::new();
        for i in 0..12 {
            for j in 0..12 {
                xy.push([i as f64 / 11.0, j as f64 / 11.0]);
            }
        }
        check_unweighted_delaunay(&xy);
    }

    #[test]
    fn a_heavy_site_hides_its_neighbour() {
        let xy = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.3, 0.3]];
        let w = [1.0, 1.0, 1.0, 0.0];
        let rt = regular_triangulation(&xy, &w, 100.0).unwrap();
        assert_eq!(rt.hidden, vec![false, false, false, true]);
    }

    #[test]
    fn duplicate_sites_are_refused() {
        let xy = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]];
        let err = regular_triangulation(&xy, &[0.0; 3], 100.0).err().unwrap();
        assert!(matches!(err, RegularError::Duplicate { .. }));
    }

    #[test]
    fn broken_links_are_an_error_naming_the_site() {
        // A triangle whose neighbour pointer leads to a triangle without the shared edge: the
        // restoring flips must report it rather than panic.
        let mut b = Builder {
            xy: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [5.0, 5.0]],
            lift: vec![0.0, 1.0, 1.0, -10.0, 50.0],
            tri: vec![[0, 1, 2], [4, 3, 2]],
            nbr: vec![[1, NONE, NONE], [NONE, NONE, NONE]],
            alive: vec![true, true],
            free: Vec::new(),
            hidden: vec![false; 5],
            rng: 1,
            last: 0,
            inserting: 3,
        };
        assert_eq!(
            b.restore(0, vec![0]),
            Err(RegularError::Inconsistent { site: 3 })
        );
        assert_eq!(b.corner(1, 0), Err(RegularError::Inconsistent { site: 3 }));
        assert_eq!(b.corner(1, 2), Ok(2));
    }
}
