//! Point location in a planar triangulation and barycentric transfer of per-vertex data.
//!
//! Registration composes maps through a canonical domain (a source vertex's image is located in the
//! target's parameterization, and the target surface is interpolated there), remeshing lifts new
//! domain vertices back onto the input surface, and overlays are resampled between meshes: all of
//! them are "find the face of a planar map that holds this point, and its barycentric coordinates"
//! (DESIGN section 4, Registration and Remeshing).
//!
//! [`PlanarLocator`] buckets the faces of a planar triangulation in a uniform grid over their
//! bounding box (about one face per cell), so that one query tests a handful of faces; a cell
//! that a map crowds with many small faces (a conformal map shrinks protrusions and narrow
//! pieces of a surface by orders of magnitude in area) gets a finer grid of its own, recursively,
//! so that a query still tests a handful. Queries are independent, and
//! [`PlanarLocator::locate_all`] runs them in parallel with results that do not depend on the
//! thread count.

use crate::error::DiscreteError;
use rayon::prelude::*;

/// Where a point lies in a planar triangulation: a face and the barycentric weights of that face's
/// three corners, in the order the face lists them (`weights[c]` belongs to `triangles[face][c]`).
/// The weights sum to 1 and are non-negative up to round-off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLocation {
    /// The face holding the point (or, for [`PlanarLocator::locate_nearest`], the face nearest to it).
    pub face: u32,
    /// Barycentric weights of the face's corners, in file order.
    pub barycentric: [f64; 3],
}

/// A uniform-grid index over the faces of a planar triangulation for point location.
///
/// Faces may be oriented either way (a map with folds still answers); faces of zero area are never
/// reported as containing a point, but [`PlanarLocator::locate_nearest`] can return them when they
/// are nearest (with weights of the nearest point on their longest edge).
#[derive(Clone, Debug)]
pub struct PlanarLocator {
    points: Vec<[f64; 2]>,
    triangles: Vec<[u32; 3]>,
    /// The grid over the faces' bounding box.
    grid: FaceGrid,
    /// The finer grids over crowded cells ([`FaceGrid::finer`]).
    finer: Vec<FaceGrid>,
}

/// A uniform grid over a rectangle whose cells list the faces whose bounding boxes overlap them.
#[derive(Clone, Debug)]
struct FaceGrid {
    /// Lower-left corner of the grid.
    origin: [f64; 2],
    /// Cell width and height.
    cell: [f64; 2],
    /// Number of cells along x and y.
    dims: [usize; 2],
    /// Faces of cell `c` are `cell_faces[cell_start[c]..cell_start[c + 1]]`, in increasing order.
    cell_start: Vec<usize>,
    cell_faces: Vec<u32>,
    /// Per cell, the index of the finer grid over it in [`PlanarLocator::finer`], or `u32::MAX`.
    finer: Vec<u32>,
}

/// A cell listing more faces than this gets a finer grid.
const CROWDED_CELL: usize = 24;
/// Most levels of finer grids below the first.
const MAX_FINER_DEPTH: usize = 6;
/// Most cells along each side of a finer grid.
const MAX_FINER_SIDE: usize = 64;
/// A finer grid is kept only when it divides its cell's faces (its fullest cell lists at most
/// half of them) and lists each at most this many times on average (faces much larger than its
/// cells gain nothing from it).
const MAX_FINER_DUPLICATION: usize = 16;
/// The finer grids together list at most this many faces per face of the map.
const FINER_BUDGET: usize = 8;

/// Relative tolerance on barycentric weights under which a point on an edge counts as inside.
const INSIDE_TOLERANCE: f64 = 1e-12;

impl PlanarLocator {
    /// Builds the index over `triangles` (indices into `points`, one 2D position per vertex).
    ///
    /// Vertices that no face uses are allowed (their positions are ignored, and may be NaN).
    ///
    /// # Errors
    /// [`DiscreteError::VertexOutOfRange`] for a face naming a vertex past `points`, and
    /// [`DiscreteError::NonFiniteFace`] for a face with a non-finite corner.
    pub fn new(points: &[[f64; 2]], triangles: &[[u32; 3]]) -> Result<Self, DiscreteError> {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for (face, tri) in triangles.iter().enumerate() {
            for &v in tri {
                let p = points
                    .get(v as usize)
                    .ok_or(DiscreteError::VertexOutOfRange {
                        face,
                        vertex: v as usize,
                        vertex_count: points.len(),
                    })?;
                if !(p[0].is_finite() && p[1].is_finite()) {
                    return Err(DiscreteError::NonFiniteFace { face });
                }
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        if triangles.is_empty() {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let boxes: Vec<[f64; 4]> = triangles
            .par_iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| points[v as usize]);
                [
                    a[0].min(b[0]).min(c[0]),
                    a[1].min(b[1]).min(c[1]),
                    a[0].max(b[0]).max(c[0]),
                    a[1].max(b[1]).max(c[1]),
                ]
            })
            .collect();
        let all: Vec<u32> = (0..triangles.len() as u32).collect();
        let grid = FaceGrid::new(
            lo,
            [hi[0] - lo[0], hi[1] - lo[1]],
            &all,
            &boxes,
            0.0,
            1 << 12,
        );
        let (grid, finer) = grid.refine_crowded(&boxes);
        Ok(Self {
            points: points.to_vec(),
            triangles: triangles.to_vec(),
            grid,
            finer,
        })
    }

    fn corners(&self, f: usize) -> [[f64; 2]; 3] {
        let t = self.triangles[f];
        [
            self.points[t[0] as usize],
            self.points[t[1] as usize],
            self.points[t[2] as usize],
        ]
    }

    fn cell_faces(&self, x: usize, y: usize) -> &[u32] {
        self.grid.faces(y * self.grid.dims[0] + x)
    }

    /// The faces of the finest cell holding `p` (clamped to the grid).
    fn faces_near(&self, p: [f64; 2]) -> &[u32] {
        let mut grid = &self.grid;
        loop {
            let (x, y) = grid.cell_of(p);
            let c = y * grid.dims[0] + x;
            match grid.finer[c] {
                u32::MAX => return grid.faces(c),
                g => grid = &self.finer[g as usize],
            }
        }
    }

    /// The face holding `p` and its barycentric weights, or `None` when no face of positive area
    /// holds it (outside the triangulation, in a hole, or `p` not finite). A point on an edge or a
    /// vertex shared by several faces gets the face of lowest index among them.
    pub fn locate(&self, p: [f64; 2]) -> Option<PointLocation> {
        if !(p[0].is_finite() && p[1].is_finite()) || self.triangles.is_empty() {
            return None;
        }
        let g = &self.grid;
        let inside_grid = (0..2).all(|k| {
            let t = (p[k] - g.origin[k]) / g.cell[k];
            t >= -INSIDE_TOLERANCE && t <= g.dims[k] as f64 * (1.0 + INSIDE_TOLERANCE)
        });
        if !inside_grid {
            return None;
        }
        self.faces_near(p).iter().find_map(|&f| {
            let [a, b, c] = self.corners(f as usize);
            let w = barycentric(p, a, b, c);
            let inside =
                w.iter().all(|&wk| wk >= -INSIDE_TOLERANCE) && w.iter().all(|wk| wk.is_finite());
            inside.then_some(PointLocation {
                face: f,
                barycentric: w,
            })
        })
    }

    /// The face holding `p`, or else the face nearest to `p` with the weights of the nearest point
    /// of that face (all weights in `[0, 1]`). For a non-finite `p` it returns face 0 at its first
    /// corner.
    ///
    /// # Panics
    /// Never on a locator with faces; on an empty triangulation it panics (there is no face to
    /// return), so callers with possibly empty meshes check [`PlanarLocator::face_count`] first.
    pub fn locate_nearest(&self, p: [f64; 2]) -> PointLocation {
        if let Some(found) = self.locate(p) {
            return found;
        }
        assert!(
            !self.triangles.is_empty(),
            "locate_nearest on an empty triangulation"
        );
        if !(p[0].is_finite() && p[1].is_finite()) {
            return PointLocation {
                face: 0,
                barycentric: [1.0, 0.0, 0.0],
            };
        }
        // Search rings of cells around p's (clamped) cell until the ring is farther than the best.
        let (cx, cy) = self.grid.cell_of(p);
        let dims = self.grid.dims;
        let mut best: Option<(f64, PointLocation)> = None;
        // Past this ring every cell of the grid has been visited.
        let max_ring = cx.max(dims[0] - 1 - cx).max(cy).max(dims[1] - 1 - cy);
        for ring in 0..=max_ring {
            if let Some((d, _)) = best {
                if self.ring_distance(p, cx, cy, ring) > d {
                    break;
                }
            }
            for (x, y) in ring_cells(cx, cy, ring, dims) {
                for &f in self.cell_faces(x, y) {
                    let (d, w) = nearest_on_triangle(p, self.corners(f as usize));
                    let better = match best {
                        None => true,
                        Some((bd, bl)) => d < bd || (d == bd && f < bl.face),
                    };
                    if better {
                        best = Some((
                            d,
                            PointLocation {
                                face: f,
                                barycentric: w,
                            },
                        ));
                    }
                }
            }
        }
        best.map(|(_, l)| l).unwrap_or(PointLocation {
            face: 0,
            barycentric: [1.0, 0.0, 0.0],
        })
    }

    /// A lower bound on the distance from `p` to any cell of ring `ring` around `(cx, cy)`.
    fn ring_distance(&self, p: [f64; 2], cx: usize, cy: usize, ring: usize) -> f64 {
        if ring == 0 {
            return 0.0;
        }
        // The ring's inner edge is `ring - 1` full cells away from p's cell on every side; p may
        // lie outside the grid (its cell is clamped), which only makes the true distance larger.
        let inner = (ring - 1) as f64;
        let g = &self.grid;
        let fx = (p[0] - g.origin[0]) / g.cell[0] - cx as f64;
        let fy = (p[1] - g.origin[1]) / g.cell[1] - cy as f64;
        let dx = (inner + fx.clamp(0.0, 1.0)).min(inner + 1.0 - fx.clamp(0.0, 1.0)) * g.cell[0];
        let dy = (inner + fy.clamp(0.0, 1.0)).min(inner + 1.0 - fy.clamp(0.0, 1.0)) * g.cell[1];
        dx.min(dy)
    }

    /// [`PlanarLocator::locate`] for every point, in parallel (results in the order of `points`).
    pub fn locate_all(&self, points: &[[f64; 2]]) -> Vec<Option<PointLocation>> {
        points.par_iter().map(|&p| self.locate(p)).collect()
    }

    /// [`PlanarLocator::locate_nearest`] for every point, in parallel.
    pub fn locate_all_nearest(&self, points: &[[f64; 2]]) -> Vec<PointLocation> {
        points.par_iter().map(|&p| self.locate_nearest(p)).collect()
    }

    /// Number of faces indexed.
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }

    /// The triangles indexed (as given to [`PlanarLocator::new`]).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
}

impl FaceGrid {
    /// The grid over the rectangle at `origin` of size `extent` holding `faces` (whose bounding
    /// boxes, `[x0, y0, x1, y1]` by face, are `boxes`, widened by `pad` on every side), with
    /// about one face per cell and cells as square as the rectangle allows, at most `max_side`
    /// along each side.
    fn new(
        origin: [f64; 2],
        extent: [f64; 2],
        faces: &[u32],
        boxes: &[[f64; 4]],
        pad: f64,
        max_side: usize,
    ) -> Self {
        let extent = [extent[0].max(0.0), extent[1].max(0.0)];
        let target_cells = faces.len().max(1) as f64;
        let aspect = if extent[0] > 0.0 && extent[1] > 0.0 {
            extent[0] / extent[1]
        } else {
            1.0
        };
        let nx = ((target_cells * aspect).sqrt().ceil() as usize).clamp(1, max_side);
        let ny = ((target_cells / aspect).sqrt().ceil() as usize).clamp(1, max_side);
        let mut grid = Self {
            origin,
            cell: [
                positive_or_one(extent[0] / nx as f64),
                positive_or_one(extent[1] / ny as f64),
            ],
            dims: [nx, ny],
            cell_start: Vec::new(),
            cell_faces: Vec::new(),
            finer: vec![u32::MAX; nx * ny],
        };
        grid.bucket(faces, boxes, pad);
        grid
    }

    /// Fills the cell lists: a counting pass, then a placing pass, faces in the order given.
    fn bucket(&mut self, faces: &[u32], boxes: &[[f64; 4]], pad: f64) {
        let cell_count = self.dims[0] * self.dims[1];
        let ranges: Vec<[usize; 4]> = faces
            .iter()
            .map(|&f| {
                let b = boxes[f as usize];
                let (x0, y0) = self.cell_of([b[0] - pad, b[1] - pad]);
                let (x1, y1) = self.cell_of([b[2] + pad, b[3] + pad]);
                [x0, x1, y0, y1]
            })
            .collect();
        let mut counts = vec![0usize; cell_count + 1];
        for r in &ranges {
            for y in r[2]..=r[3] {
                for x in r[0]..=r[1] {
                    counts[y * self.dims[0] + x + 1] += 1;
                }
            }
        }
        for c in 0..cell_count {
            counts[c + 1] += counts[c];
        }
        let mut fill = counts.clone();
        let mut listed = vec![0u32; counts[cell_count]];
        for (&f, r) in faces.iter().zip(&ranges) {
            for y in r[2]..=r[3] {
                for x in r[0]..=r[1] {
                    let c = y * self.dims[0] + x;
                    listed[fill[c]] = f;
                    fill[c] += 1;
                }
            }
        }
        self.cell_start = counts;
        self.cell_faces = listed;
    }

    /// This grid linked to the finer grids under its crowded cells, and those grids, made
    /// recursively (breadth first; the links are indices into the second value). In a finer
    /// grid, the faces' boxes are widened by a millionth of the cell it refines, so that a point
    /// a round-off outside a face's box still finds it.
    fn refine_crowded(mut self, boxes: &[[f64; 4]]) -> (FaceGrid, Vec<FaceGrid>) {
        let mut budget = FINER_BUDGET * boxes.len();
        let mut finer: Vec<(FaceGrid, usize)> = Vec::new();
        for (c, sub) in self.crowded_cells_refined(boxes, &mut budget) {
            self.finer[c] = finer.len() as u32;
            finer.push((sub, 1));
        }
        let mut next = 0;
        while next < finer.len() {
            let depth = finer[next].1;
            if depth < MAX_FINER_DEPTH {
                for (c, sub) in finer[next].0.crowded_cells_refined(boxes, &mut budget) {
                    finer[next].0.finer[c] = finer.len() as u32;
                    finer.push((sub, depth + 1));
                }
            }
            next += 1;
        }
        (self, finer.into_iter().map(|(g, _)| g).collect())
    }

    /// A finer grid over each crowded cell of this grid, with the cell, where it pays
    /// ([`MAX_FINER_DUPLICATION`]) and while the `budget` of listed faces lasts.
    fn crowded_cells_refined(
        &self,
        boxes: &[[f64; 4]],
        budget: &mut usize,
    ) -> Vec<(usize, FaceGrid)> {
        let pad = 1e-6 * self.cell[0].min(self.cell[1]);
        let mut refined = Vec::new();
        for c in 0..self.dims[0] * self.dims[1] {
            let faces = self.faces(c);
            if faces.len() <= CROWDED_CELL {
                continue;
            }
            let (x, y) = (c % self.dims[0], c / self.dims[0]);
            let origin = [
                self.origin[0] + x as f64 * self.cell[0],
                self.origin[1] + y as f64 * self.cell[1],
            ];
            let sub = FaceGrid::new(origin, self.cell, faces, boxes, pad, MAX_FINER_SIDE);
            let fullest = (0..sub.dims[0] * sub.dims[1])
                .map(|k| sub.faces(k).len())
                .max()
                .unwrap_or(0);
            let listed = sub.cell_faces.len();
            if 2 * fullest <= faces.len()
                && listed <= MAX_FINER_DUPLICATION * faces.len()
                && listed <= *budget
            {
                *budget -= listed;
                refined.push((c, sub));
            }
        }
        refined
    }

    /// The cell of a point, clamped to the grid.
    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let clamp = |t: f64, n: usize| -> usize {
            if t.is_nan() || t <= 0.0 {
                0
            } else {
                (t as usize).min(n - 1)
            }
        };
        (
            clamp((p[0] - self.origin[0]) / self.cell[0], self.dims[0]),
            clamp((p[1] - self.origin[1]) / self.cell[1], self.dims[1]),
        )
    }

    /// The faces listed in cell `c`.
    fn faces(&self, c: usize) -> &[u32] {
        &self.cell_faces[self.cell_start[c]..self.cell_start[c + 1]]
    }
}

fn positive_or_one(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        x
    } else {
        1.0
    }
}

/// Cells of the square ring at Chebyshev distance `ring` from `(cx, cy)`, clipped to the grid:
/// its bottom and top rows, then its left and right columns without their end cells.
fn ring_cells(
    cx: usize,
    cy: usize,
    ring: usize,
    dims: [usize; 2],
) -> impl Iterator<Item = (usize, usize)> {
    let r = ring as isize;
    let (cx, cy) = (cx as isize, cy as isize);
    let (nx, ny) = (dims[0] as isize, dims[1] as isize);
    let rows = if r == 0 {
        vec![cy]
    } else {
        vec![cy - r, cy + r]
    };
    let columns = if r == 0 { vec![] } else { vec![cx - r, cx + r] };
    let row_cells = rows
        .into_iter()
        .flat_map(move |y| (cx - r..=cx + r).map(move |x| (x, y)));
    let column_cells = columns
        .into_iter()
        .flat_map(move |x| (cy - r + 1..cy + r).map(move |y| (x, y)));
    row_cells
        .chain(column_cells)
        .filter(move |&(x, y)| x >= 0 && y >= 0 && x < nx && y < ny)
        .map(|(x, y)| (x as usize, y as usize))
}

/// Barycentric coordinates of `p` in the triangle `(a, b, c)`, either orientation: the weights
/// `(w_a, w_b, w_c)` with `p = w_a a + w_b b + w_c c` and `w_a + w_b + w_c = 1`, each the signed
/// area of the sub-triangle opposite its corner over the signed area of the whole. Non-finite for
/// a triangle of zero area.
pub fn barycentric(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 3] {
    let area = cross(sub(b, a), sub(c, a));
    let wa = cross(sub(b, p), sub(c, p)) / area;
    let wb = cross(sub(c, p), sub(a, p)) / area;
    [wa, wb, 1.0 - wa - wb]
}

/// Distance from `p` to the closed triangle `t`, and the barycentric weights of the nearest point.
fn nearest_on_triangle(p: [f64; 2], t: [[f64; 2]; 3]) -> (f64, [f64; 3]) {
    let w = barycentric(p, t[0], t[1], t[2]);
    if w.iter().all(|&x| x.is_finite() && x >= 0.0) {
        return (0.0, w);
    }
    let mut best = (f64::INFINITY, [1.0, 0.0, 0.0]);
    for k in 0..3 {
        let (i, j) = (k, (k + 1) % 3);
        let e = sub(t[j], t[i]);
        let len2 = e[0] * e[0] + e[1] * e[1];
        let s = if len2 > 0.0 {
            (((p[0] - t[i][0]) * e[0] + (p[1] - t[i][1]) * e[1]) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [t[i][0] + s * e[0], t[i][1] + s * e[1]];
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        if d < best.0 {
            let mut weights = [0.0; 3];
            weights[i] = 1.0 - s;
            weights[j] = s;
            best = (d, weights);
        }
    }
    best
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The value at `at` of per-vertex data with `D` components, by barycentric interpolation in the
/// face `at.face` of `triangles` (the triangles the location was found in, or any mesh sharing
/// their connectivity: a surface and its parameterization). Used to lift domain points to 3D
/// (`D = 3`), carry texture coordinates (`D = 2`) and resample overlays.
///
/// # Panics
/// If `at.face` or one of its corners is out of range of `triangles` or `values`; locations from a
/// [`PlanarLocator`] over the same `triangles` always are in range.
pub fn interpolate<const D: usize>(
    triangles: &[[u32; 3]],
    values: &[[f64; D]],
    at: &PointLocation,
) -> [f64; D] {
    let t = triangles[at.face as usize];
    let mut out = [0.0; D];
    for (c, &v) in t.iter().enumerate() {
        let w = at.barycentric[c];
        for (o, x) in out.iter_mut().zip(values[v as usize].iter()) {
            *o += w * x;
        }
    }
    out
}

/// [`interpolate`] for one scalar per vertex (an overlay such as sulcal depth or curvature).
pub fn interpolate_scalar(triangles: &[[u32; 3]], values: &[f64], at: &PointLocation) -> f64 {
    let t = triangles[at.face as usize];
    (0..3)
        .map(|c| at.barycentric[c] * values[t[c] as usize])
        .sum()
}

/// Transfers per-vertex data from a mesh to points: each point is located in the planar map
/// `domain` of the mesh (`domain[v]` the image of vertex `v`, faces `triangles`) and the data is
/// interpolated there; points outside the map take the nearest face's nearest point. The result
/// has one entry per point, in the order of `points`.
///
/// This is the composition step of registration through a canonical domain: `points` are the
/// source vertices' images in the target's domain, `values` the target's 3D positions (or an
/// overlay of the target), and the result the source vertices' images on the target surface.
///
/// # Errors
/// As [`PlanarLocator::new`], and [`DiscreteError::CountMismatch`] when `values` does not have one
/// entry per vertex of `domain`, or the mesh has no face.
pub fn transfer<const D: usize>(
    domain: &[[f64; 2]],
    triangles: &[[u32; 3]],
    values: &[[f64; D]],
    points: &[[f64; 2]],
) -> Result<Vec<[f64; D]>, DiscreteError> {
    if values.len() != domain.len() {
        return Err(DiscreteError::CountMismatch {
            what: "per-vertex values",
            expected: domain.len(),
            found: values.len(),
        });
    }
    if triangles.is_empty() {
        return Err(DiscreteError::CountMismatch {
            what: "faces to locate points in (at least)",
            expected: 1,
            found: 0,
        });
    }
    let locator = PlanarLocator::new(domain, triangles)?;
    Ok(points
        .par_iter()
        .map(|&p| interpolate(triangles, values, &locator.locate_nearest(p)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An `n` by `n` grid of unit squares split along alternating diagonals, on `[0, n]^2`.
    fn grid(n: usize) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        let mut points = Vec::new();
        for y in 0..=n {
            for x in 0..=n {
                points.push([x as f64, y as f64]);
            }
        }
        let tris = koebe_testdata::grid_triangles(n, n, koebe_testdata::Diagonals::Alternating);
        (points, tris)
    }

    #[test]
    fn barycentric_reproduces_the_point_in_both_orientations() {
        let (a, b, c) = ([0.2, -0.1], [2.0, 0.3], [0.7, 1.9]);
        let p = [0.9, 0.6];
        for w in [barycentric(p, a, b, c), {
            let w = barycentric(p, a, c, b);
            [w[0], w[2], w[1]]
        }] {
            let q = [
                w[0] * a[0] + w[1] * b[0] + w[2] * c[0],
                w[0] * a[1] + w[1] * b[1] + w[2] * c[1],
            ];
            assert!((q[0] - p[0]).abs() < 1e-14 && (q[1] - p[1]).abs() < 1e-14);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn every_point_of_a_grid_is_found_in_a_face_holding_it() {
        let (points, tris) = grid(17);
        let locator = PlanarLocator::new(&points, &tris).unwrap();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..2000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = (state % 1_000_000) as f64 / 1_000_000.0 * 17.0;
            let y = ((state >> 20) % 1_000_000) as f64 / 1_000_000.0 * 17.0;
            let found = locator.locate([x, y]).expect("inside the grid");
            let t = tris[found.face as usize];
            let back = interpolate(&tris, &points, &found);
            assert!((back[0] - x).abs() < 1e-12 && (back[1] - y).abs() < 1e-12);
            let w = barycentric(
                [x, y],
                points[t[0] as usize],
                points[t[1] as usize],
                points[t[2] as usize],
            );
            assert_eq!(w, found.barycentric);
            assert!(w.iter().all(|&wk| wk >= -1e-12));
        }
        // Vertices and edge points are found too, in the lowest-index face holding them.
        let on_vertex = locator.locate([3.0, 5.0]).unwrap();
        let holders: Vec<usize> = (0..tris.len())
            .filter(|&f| tris[f].contains(&((5 * 18 + 3) as u32)))
            .collect();
        assert_eq!(on_vertex.face as usize, holders[0]);
    }

    #[test]
    fn a_crowded_map_is_refined_and_answers_as_a_scan_of_every_face() {
        // The grid squeezed toward its corner by x -> x^6 (a conformal factor spanning orders of
        // magnitude, as over a protrusion): most faces crowd into a few cells of the first grid,
        // which get finer grids. Every query finds the lowest-index face holding the point with
        // its weights, as testing every face in order does.
        let (mut points, tris) = grid(40);
        for p in points.iter_mut() {
            *p = [40.0 * (p[0] / 40.0).powi(6), 40.0 * (p[1] / 40.0).powi(6)];
        }
        let locator = PlanarLocator::new(&points, &tris).unwrap();
        assert!(!locator.finer.is_empty());
        let crowded = (0..locator.grid.dims[0] * locator.grid.dims[1])
            .map(|c| locator.grid.faces(c).len())
            .max()
            .unwrap();
        assert!(crowded > 10 * CROWDED_CELL, "{crowded} faces in a cell");
        let mut rng = koebe_testdata::XorShift(0x2545_f491_4f6c_dd1d);
        for k in 0..3000 {
            // Half the points in the crowded corner.
            let scale = if k % 2 == 0 { 40.0 } else { 1e-3 };
            let p = [scale * rng.next(), scale * rng.next()];
            let scan = (0..tris.len()).find_map(|f| {
                let [a, b, c] = tris[f].map(|v| points[v as usize]);
                let w = barycentric(p, a, b, c);
                let inside = w.iter().all(|&x| x.is_finite() && x >= -INSIDE_TOLERANCE);
                inside.then_some(PointLocation {
                    face: f as u32,
                    barycentric: w,
                })
            });
            assert_eq!(locator.locate(p), scan, "point {p:?}");
        }
        // Points on the squeezed vertices themselves.
        for v in [41 * 2 + 3, 41 * 5 + 5, 1] {
            let p = points[v];
            let holder = (0..tris.len()).find(|&f| tris[f].contains(&(v as u32)));
            assert_eq!(locator.locate(p).map(|l| l.face as usize), holder);
        }
    }

    #[test]
    fn points_outside_are_not_located_and_the_nearest_face_is_exact() {
        let (points, tris) = grid(6);
        let locator = PlanarLocator::new(&points, &tris).unwrap();
        assert_eq!(locator.locate([-0.5, 2.0]), None);
        assert_eq!(locator.locate([f64::NAN, 2.0]), None);
        let near = locator.locate_nearest([-0.5, 2.25]);
        let q = interpolate(&tris, &points, &near);
        assert!(
            (q[0] - 0.0).abs() < 1e-15 && (q[1] - 2.25).abs() < 1e-12,
            "{q:?}"
        );
        let corner = locator.locate_nearest([9.0, 10.0]);
        let q = interpolate(&tris, &points, &corner);
        assert!((q[0] - 6.0).abs() < 1e-15 && (q[1] - 6.0).abs() < 1e-15);
        assert!(corner.barycentric.iter().all(|&w| (0.0..=1.0).contains(&w)));
    }

    #[test]
    fn a_hole_is_outside_and_its_nearest_point_is_on_its_rim() {
        let (points, mut tris) = grid(5);
        // Remove the two faces of the square [2, 3]^2.
        let in_hole = |t: &[u32; 3]| {
            t.iter().all(|&v| {
                let p = [v as usize % 6, v as usize / 6];
                (2..=3).contains(&p[0]) && (2..=3).contains(&p[1])
            })
        };
        tris.retain(|t| !in_hole(t));
        let locator = PlanarLocator::new(&points, &tris).unwrap();
        assert_eq!(locator.locate([2.5, 2.4]), None);
        let near = locator.locate_nearest([2.5, 2.1]);
        let q = interpolate(&tris, &points, &near);
        assert!(
            (q[0] - 2.5).abs() < 1e-12 && (q[1] - 2.0).abs() < 1e-12,
            "{q:?}"
        );
    }

    #[test]
    fn transfer_of_a_linear_field_is_exact_and_thread_count_independent() {
        let (points, tris) = grid(12);
        let values: Vec<[f64; 3]> = points
            .iter()
            .map(|p| [2.0 * p[0] - p[1] + 1.0, 0.5 * p[1], p[0] + p[1]])
            .collect();
        let queries: Vec<[f64; 2]> = (0..500)
            .map(|i| [(i as f64 * 0.731) % 12.0, (i as f64 * 0.377) % 12.0])
            .collect();
        let moved = transfer(&points, &tris, &values, &queries).unwrap();
        for (q, v) in queries.iter().zip(&moved) {
            let exact = [2.0 * q[0] - q[1] + 1.0, 0.5 * q[1], q[0] + q[1]];
            for k in 0..3 {
                assert!((v[k] - exact[k]).abs() < 1e-12);
            }
        }
        let single = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| transfer(&points, &tris, &values, &queries).unwrap());
        assert_eq!(single, moved);
        let scalar: Vec<f64> = values.iter().map(|v| v[0]).collect();
        let loc = PlanarLocator::new(&points, &tris)
            .unwrap()
            .locate([3.3, 4.1])
            .unwrap();
        assert!((interpolate_scalar(&tris, &scalar, &loc) - (6.6 - 4.1 + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_named() {
        let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(
            PlanarLocator::new(&points, &[[0, 1, 3]]).unwrap_err(),
            DiscreteError::VertexOutOfRange {
                face: 0,
                vertex: 3,
                vertex_count: 3
            }
        );
        let nan = [[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]];
        assert_eq!(
            PlanarLocator::new(&nan, &[[0, 1, 2]]).unwrap_err(),
            DiscreteError::NonFiniteFace { face: 0 }
        );
        assert!(transfer::<1>(&points, &[[0, 1, 2]], &[[1.0]], &[[0.1, 0.1]]).is_err());
    }
}
