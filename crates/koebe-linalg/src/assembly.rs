//! Sparse assembly: triplets to compressed sparse columns, duplicates summed in a fixed order.

use crate::{LinalgError, SparseMatrix};
use faer::sparse::SymbolicSparseColMat;
use rayon::prelude::*;

/// Builds a sparse matrix from (row, column, value) triplets; duplicates are summed.
///
/// Duplicates are summed in the order they were pushed, so the same sequence of pushes gives the
/// same bits whatever the number of threads. For assembly from many independent local
/// contributions (one 3 by 3 block per face, say) see [`assemble_par`], which collects them in
/// parallel and then builds once.
#[derive(Clone, Debug)]
pub struct TripletBuilder {
    nrows: usize,
    ncols: usize,
    entries: Vec<(usize, usize, f64)>,
}

impl TripletBuilder {
    /// An empty `nrows x ncols` builder.
    pub fn new(nrows: usize, ncols: usize) -> Self {
        Self {
            nrows,
            ncols,
            entries: Vec::new(),
        }
    }

    /// An empty `nrows x ncols` builder with room for `capacity` triplets.
    pub fn with_capacity(nrows: usize, ncols: usize, capacity: usize) -> Self {
        Self {
            nrows,
            ncols,
            entries: Vec::with_capacity(capacity),
        }
    }

    /// Adds `value` at `(row, col)`. Bounds are checked by [`TripletBuilder::build`].
    pub fn push(&mut self, row: usize, col: usize, value: f64) {
        self.entries.push((row, col, value));
    }

    /// Adds every `(row, col, value)` triplet of `triplets`, in order.
    pub fn extend<T: IntoIterator<Item = (usize, usize, f64)>>(&mut self, triplets: T) {
        self.entries.extend(triplets);
    }

    /// Number of rows of the matrix being built.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// Number of columns of the matrix being built.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Number of triplets pushed so far (duplicates counted separately).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no triplet has been pushed.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The matrix, duplicates summed, row indices sorted within each column.
    ///
    /// Fails with [`LinalgError::OutOfBounds`] naming the first triplet outside the shape.
    pub fn build(self) -> Result<SparseMatrix, LinalgError> {
        compress(self.nrows, self.ncols, &self.entries)
    }
}

/// Assembles an `nrows x ncols` matrix from `count` local contributions of `K` triplets each,
/// computed in parallel by `local(item)` (for example `K = 9` entries of a face's 3 by 3 block).
///
/// Triplets are summed in item order and, within an item, in array order, so the result does not
/// depend on the number of threads. A local entry may carry a zero value; it still enters the
/// sparsity pattern, which keeps the pattern a function of the connectivity alone (useful for
/// [`crate::Cholesky::refactor`]).
///
/// Fails with [`LinalgError::OutOfBounds`] naming the first triplet outside the shape.
pub fn assemble_par<const K: usize, F>(
    nrows: usize,
    ncols: usize,
    count: usize,
    local: F,
) -> Result<SparseMatrix, LinalgError>
where
    F: Fn(usize) -> [(usize, usize, f64); K] + Sync + Send,
{
    let blocks: Vec<[(usize, usize, f64); K]> = (0..count).into_par_iter().map(local).collect();
    compress(nrows, ncols, blocks.as_flattened())
}

/// Assembles an `nrows x ncols` matrix column by column, in parallel: `column(j, buffer)` pushes
/// the `(row, value)` contributions of column `j` into `buffer` (any order, duplicates allowed;
/// the buffer arrives empty). Duplicates are summed in push order, so the result does not depend
/// on the number of threads. Suited to operators whose columns are easy to enumerate, e.g. a
/// vertex's incident faces; cheaper in memory than collecting all triplets first.
///
/// Fails with [`LinalgError::OutOfBounds`] naming the first (lowest column) entry with a row
/// `>= nrows`.
pub fn assemble_columns<F>(
    nrows: usize,
    ncols: usize,
    column: F,
) -> Result<SparseMatrix, LinalgError>
where
    F: Fn(usize, &mut Vec<(usize, f64)>) + Sync + Send,
{
    let chunk = (ncols / (8 * rayon::current_num_threads().max(1))).clamp(256, 16384);
    let chunks = ncols.div_ceil(chunk);
    let parts: Vec<Result<ColumnChunk, LinalgError>> = (0..chunks)
        .into_par_iter()
        .map(|k| {
            let columns = k * chunk..((k + 1) * chunk).min(ncols);
            let mut part = ColumnChunk::with_capacity(columns.len());
            let mut buffer = Vec::new();
            for j in columns {
                buffer.clear();
                column(j, &mut buffer);
                if let Some(&(row, _)) = buffer.iter().find(|e| e.0 >= nrows) {
                    return Err(LinalgError::OutOfBounds {
                        row,
                        col: j,
                        nrows,
                        ncols,
                    });
                }
                let count = merge_sorted_column(&mut buffer);
                part.rows.extend(buffer[..count].iter().map(|e| e.0));
                part.values.extend(buffer[..count].iter().map(|e| e.1));
                part.counts.push(count);
            }
            Ok(part)
        })
        .collect();
    let parts: Vec<ColumnChunk> = parts.into_iter().collect::<Result<_, _>>()?;
    let nnz = parts.iter().map(|p| p.rows.len()).sum();
    let mut col_ptr = Vec::with_capacity(ncols + 1);
    col_ptr.push(0usize);
    let mut row_idx = Vec::with_capacity(nnz);
    let mut values = Vec::with_capacity(nnz);
    for part in parts {
        for c in part.counts {
            let last = col_ptr.last().copied().unwrap_or(0);
            col_ptr.push(last + c);
        }
        row_idx.extend(part.rows);
        values.extend(part.values);
    }
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, row_idx);
    Ok(SparseMatrix::new(symbolic, values))
}

/// Merged columns of one parallel chunk of [`assemble_columns`].
struct ColumnChunk {
    rows: Vec<usize>,
    values: Vec<f64>,
    counts: Vec<usize>,
}

impl ColumnChunk {
    /// Room for `columns` columns of up to 8 entries (a mesh operator's typical column: a vertex
    /// and its neighbours) before any reallocation.
    fn with_capacity(columns: usize) -> Self {
        Self {
            rows: Vec::with_capacity(8 * columns),
            values: Vec::with_capacity(8 * columns),
            counts: Vec::with_capacity(columns),
        }
    }
}

/// Compresses triplets into a CSC matrix with sorted row indices, summing duplicates in the
/// order they appear.
pub(crate) fn compress(
    nrows: usize,
    ncols: usize,
    entries: &[(usize, usize, f64)],
) -> Result<SparseMatrix, LinalgError> {
    if let Some(&(row, col, _)) = entries.iter().find(|e| e.0 >= nrows || e.1 >= ncols) {
        return Err(LinalgError::OutOfBounds {
            row,
            col,
            nrows,
            ncols,
        });
    }
    // Counting sort by column (stable, so the summation order is the push order).
    let mut col_start = vec![0usize; ncols + 1];
    for e in entries {
        col_start[e.1 + 1] += 1;
    }
    for j in 0..ncols {
        col_start[j + 1] += col_start[j];
    }
    let mut next = col_start[..ncols].to_vec();
    let mut scattered = vec![(0usize, 0.0f64); entries.len()];
    for &(r, c, v) in entries {
        scattered[next[c]] = (r, v);
        next[c] += 1;
    }
    drop(next);

    // Sort and merge each column; columns are independent, so blocks of them run in parallel.
    let mut distinct = vec![0usize; ncols];
    let target = (entries.len() / (8 * rayon::current_num_threads().max(1))).max(4096);
    let mut jobs = Vec::new();
    {
        let mut rest_vals: &mut [(usize, f64)] = &mut scattered;
        let mut rest_counts: &mut [usize] = &mut distinct;
        let mut j0 = 0;
        while j0 < ncols {
            let mut j1 = j0 + 1;
            while j1 < ncols && col_start[j1] - col_start[j0] < target {
                j1 += 1;
            }
            let (vals, tail_vals) = rest_vals.split_at_mut(col_start[j1] - col_start[j0]);
            let (counts, tail_counts) = rest_counts.split_at_mut(j1 - j0);
            jobs.push((j0, vals, counts));
            rest_vals = tail_vals;
            rest_counts = tail_counts;
            j0 = j1;
        }
    }
    jobs.into_par_iter().for_each(|(j0, vals, counts)| {
        let base = col_start[j0];
        for (k, count) in counts.iter_mut().enumerate() {
            let j = j0 + k;
            let seg = &mut vals[col_start[j] - base..col_start[j + 1] - base];
            *count = merge_sorted_column(seg);
        }
    });

    let mut col_ptr = Vec::with_capacity(ncols + 1);
    col_ptr.push(0usize);
    let nnz: usize = distinct.iter().sum();
    let mut row_idx = Vec::with_capacity(nnz);
    let mut values = Vec::with_capacity(nnz);
    for j in 0..ncols {
        let seg = &scattered[col_start[j]..col_start[j] + distinct[j]];
        row_idx.extend(seg.iter().map(|e| e.0));
        values.extend(seg.iter().map(|e| e.1));
        col_ptr.push(row_idx.len());
    }
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, row_idx);
    Ok(SparseMatrix::new(symbolic, values))
}

/// Above this many entries a column is merged by sorting, below by [`merge_short_column`].
const SHORT_COLUMN: usize = 32;

/// Sums the `(row, value)` pairs of one column with equal rows into the front of the slice, in
/// increasing row order, each sum taken in the order the pairs appear; returns the number of
/// distinct rows.
fn merge_sorted_column(seg: &mut [(usize, f64)]) -> usize {
    if seg.len() <= SHORT_COLUMN {
        return merge_short_column(seg);
    }
    seg.sort_by_key(|e| e.0);
    let mut w = 0;
    for k in 0..seg.len() {
        if w > 0 && seg[w - 1].0 == seg[k].0 {
            seg[w - 1].1 += seg[k].1;
        } else {
            seg[w] = seg[k];
            w += 1;
        }
    }
    w
}

/// [`merge_sorted_column`] for a short column (a mesh vertex and its neighbours, each met from
/// several faces): each pair is added to the distinct row found so far (a linear search of a
/// handful), then the few distinct rows are sorted by insertion. Same sums, in the same order, as
/// sorting stably and summing runs.
fn merge_short_column(seg: &mut [(usize, f64)]) -> usize {
    let mut w = 0;
    for k in 0..seg.len() {
        let (row, value) = seg[k];
        match seg[..w].iter_mut().find(|e| e.0 == row) {
            Some(e) => e.1 += value,
            None => {
                seg[w] = (row, value);
                w += 1;
            }
        }
    }
    for k in 1..w {
        let mut j = k;
        while j > 0 && seg[j - 1].0 > seg[j].0 {
            seg.swap(j - 1, j);
            j -= 1;
        }
    }
    w
}
