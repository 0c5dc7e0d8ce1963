//! Planar fills of the holes of a circle domain: a constrained Delaunay triangulation of the
//! hole's planar image, refined to an angle bound with `koebe_discrete::delaunay` (the hole's
//! boundary edges kept), and the harmonic re-placement of its interior vertices when the
//! boundary moves.

use super::geometry::{signed_area2, Complex};
use crate::error::{ConformalError, FillProblem};
use koebe_discrete::delaunay::{constrained_delaunay, RefinementOptions};
use koebe_linalg::{Cholesky, TripletBuilder};

/// The triangulation that fills one hole.
#[derive(Clone, Debug)]
pub(crate) struct Fill {
    /// Index (in the layout's vertex numbering) of the first interior vertex of the fill; the
    /// interior vertices are `first..first + interior`.
    pub first: usize,
    /// Number of interior vertices.
    pub interior: usize,
    /// The fill's triangles in the layout numbering, counter-clockwise in the plane.
    pub triangles: Vec<[u32; 3]>,
    /// The cotan Laplacian of the fill as first laid out: its interior block, factored, and the
    /// coupling `L_ib` of interior vertex `i` (local) to boundary vertex `b` (layout index).
    replacement: Option<(Cholesky, Coupling)>,
}

/// Entries `(interior i, boundary vertex b, L_ib)` of a fill's Laplacian.
type Coupling = Vec<(usize, usize, f64)>;

impl Fill {
    /// Triangulates the hole bounded by `boundary` whose vertices sit at `z[boundary[i]]` (a
    /// simple polygon, clockwise: the surface lies on the left of the loop), adding interior
    /// vertices numbered from `first`. Returns the fill and the positions of its interior
    /// vertices. `hole` names the loop in errors.
    pub fn new(
        z: &[Complex],
        boundary: &[u32],
        first: usize,
        hole: usize,
    ) -> Result<(Self, Vec<Complex>), ConformalError> {
        let m = boundary.len();
        let folded = |problem| ConformalError::UnfillableHole { hole, problem };
        let polygon: Vec<Complex> = boundary.iter().map(|&v| z[v as usize]).collect();
        if m < 3 || signed_area2(&polygon) >= 0.0 {
            return Err(folded(FillProblem::NotClockwise));
        }
        let loop_points: Vec<[f64; 2]> = polygon.iter().map(|p| [p.re, p.im]).collect();
        let refinement = RefinementOptions::new()
            .with_angle_limit(25.0)
            .keep_constraint_edges(true)
            .exclude_outer_faces(true)
            .with_max_added_vertices(20 * m + 1000);
        let fill = constrained_delaunay(&[loop_points], &[], Some(&refinement))
            .map_err(|e| folded(FillProblem::Triangulation(e)))?;
        // The loop's vertices come first, in loop order, then the Steiner points.
        if fill.source.len() < m || (0..m).any(|i| fill.source[i] != Some(i as u32)) {
            return Err(folded(FillProblem::LostVertex));
        }
        let points: Vec<Complex> = fill
            .points
            .iter()
            .map(|p| Complex::new(p[0], p[1]))
            .collect();
        let to_layout = |l: usize| -> u32 {
            if l < m {
                boundary[l]
            } else {
                (first + l - m) as u32
            }
        };
        let mut local_triangles = Vec::with_capacity(fill.triangles.len());
        for t in &fill.triangles {
            let t = t.map(|v| v as usize);
            let [a, b, c] = t.map(|l| points[l]);
            let area = (b.re - a.re) * (c.im - a.im) - (b.im - a.im) * (c.re - a.re);
            if area <= 0.0 {
                return Err(folded(FillProblem::DegenerateTriangle));
            }
            local_triangles.push(t);
        }
        let triangles = local_triangles.iter().map(|t| t.map(to_layout)).collect();
        let interior = points.len() - m;
        let replacement = if interior > 0 {
            let mut builder = TripletBuilder::new(interior, interior);
            let mut coupling = Vec::new();
            for t in &local_triangles {
                let cot = cotangents(t.map(|l| points[l]));
                for c in 0..3 {
                    let (i, j) = (t[(c + 1) % 3], t[(c + 2) % 3]);
                    let w = 0.5 * cot[c];
                    for (p, q) in [(i, j), (j, i)] {
                        if p >= m {
                            builder.push(p - m, p - m, w);
                            if q >= m {
                                builder.push(p - m, q - m, -w);
                            } else {
                                coupling.push((p - m, boundary[q] as usize, -w));
                            }
                        }
                    }
                }
            }
            let matrix = builder.build()?;
            Some((Cholesky::new(&matrix)?, coupling))
        } else {
            None
        };
        let fill = Self {
            first,
            interior,
            triangles,
            replacement,
        };
        Ok((fill, points[m..].to_vec()))
    }

    /// Sparse factorizations the fill computed (symbolic and numeric, once).
    pub fn factorizations(&self) -> usize {
        usize::from(self.replacement.is_some())
    }

    /// Moves the interior vertices to the harmonic extension (cotan weights of the fill as first
    /// laid out, all positive in its Delaunay interior) of the current boundary positions; for a
    /// convex boundary (a circle) the fill is embedded (Floater 2003).
    pub fn replace(&self, z: &mut [Complex]) {
        let Some((cholesky, coupling)) = &self.replacement else {
            return;
        };
        let mut re = vec![0.0; self.interior];
        let mut im = vec![0.0; self.interior];
        for &(i, b, l) in coupling {
            re[i] -= l * z[b].re;
            im[i] -= l * z[b].im;
        }
        let sol = cholesky.solve_many(&[re, im]);
        for k in 0..self.interior {
            z[self.first + k] = Complex::new(sol[0][k], sol[1][k]);
        }
    }
}

/// The cotangents of the corner angles of the planar triangle `[a, b, c]` (counter-clockwise).
pub(crate) fn cotangents(p: [Complex; 3]) -> [f64; 3] {
    let mut cot = [0.0; 3];
    for (c, out) in cot.iter_mut().enumerate() {
        let o = p[c];
        let u = p[(c + 1) % 3] - o;
        let v = p[(c + 2) % 3] - o;
        *out = (u.re * v.re + u.im * v.im) / (u.re * v.im - u.im * v.re);
    }
    cot
}

/// The cotangents of the corner angles of the planar triangle `[a, b, c]` as an unoriented
/// triangle (in `(0, pi)` whichever way it turns): the weights of its Dirichlet energy, a
/// positive semidefinite form even for a triangle that has turned over.
pub(crate) fn unsigned_cotangents(p: [Complex; 3]) -> [f64; 3] {
    let [a, b, c] = p;
    if signed_area2(&[a, b, c]) < 0.0 {
        let [x, y, z] = cotangents([a, c, b]);
        [x, z, y]
    } else {
        cotangents(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop the fill refuses says which loop and why, as a matchable error; a clockwise square
    /// is filled.
    #[test]
    fn unfillable_loops_are_named_with_the_problem() {
        let square =
            [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)].map(|(x, y)| Complex::new(x, y));
        let loop_ids = [0, 1, 2, 3];
        let (fill, interior) = Fill::new(&square, &loop_ids, 4, 2).unwrap();
        assert!(!fill.triangles.is_empty() && interior.len() == fill.interior);
        let counter_clockwise = [square[0], square[3], square[2], square[1]];
        let err = Fill::new(&counter_clockwise, &loop_ids, 4, 2).unwrap_err();
        assert_eq!(
            err,
            ConformalError::UnfillableHole {
                hole: 2,
                problem: FillProblem::NotClockwise
            }
        );
        assert_eq!(
            err.to_string(),
            "the planar image of boundary loop 2 cannot be filled: it does not run clockwise around a hole"
        );
        // A bow tie: clockwise by its signed area, but it crosses itself.
        let bow = [(1.0, 3.0), (2.0, 0.0), (0.0, 2.0), (0.0, 0.0)].map(|(x, y)| Complex::new(x, y));
        match Fill::new(&bow, &loop_ids, 4, 5) {
            Err(ConformalError::UnfillableHole {
                hole: 5,
                problem: FillProblem::Triangulation(_),
            }) => {}
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_turned_over_triangle_has_the_cotangents_of_its_shape() {
        // A right isosceles triangle: cotangents 0 at the right angle, 1 at the others.
        let ccw = [
            Complex::new(0.0, 0.0),
            Complex::new(1.0, 0.0),
            Complex::new(0.0, 1.0),
        ];
        let cw = [ccw[0], ccw[2], ccw[1]];
        let expected = [0.0, 1.0, 1.0];
        for (got, want) in unsigned_cotangents(ccw).iter().zip(expected) {
            assert!((got - want).abs() < 1e-15, "{got} {want}");
        }
        for (got, want) in unsigned_cotangents(cw).iter().zip(expected) {
            assert!((got - want).abs() < 1e-15, "{got} {want}");
        }
        // The signed cotangents of the turned-over triangle are negative.
        assert!(cotangents(cw)[1] < 0.0);
    }
}
