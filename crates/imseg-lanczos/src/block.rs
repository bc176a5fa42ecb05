//! A small column-major dense block of vectors (`n_rows` by `n_cols`), the dense currency of the
//! public API: start blocks, eigenvector blocks and right-hand sides.

use crate::EigenError;
use faer::{MatMut, MatRef};

/// A dense `n_rows` by `n_cols` matrix of `f64` stored column by column.
///
/// Column `j` occupies `data[j * n_rows .. (j + 1) * n_rows]`, so a column is a contiguous slice
/// (one vector of length `n_rows`, e.g. one eigenvector over all #V vertices).
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    n_rows: usize,
    n_cols: usize,
    data: Vec<f64>,
}

impl Block {
    /// An `n_rows` by `n_cols` block of zeros.
    pub fn zeros(n_rows: usize, n_cols: usize) -> Block {
        Block {
            n_rows,
            n_cols,
            data: vec![0.0; n_rows * n_cols],
        }
    }

    /// Wraps column-major `data` of length `n_rows * n_cols`.
    ///
    /// Returns [`EigenError::DimensionMismatch`] when the length does not match.
    pub fn from_col_major(
        n_rows: usize,
        n_cols: usize,
        data: Vec<f64>,
    ) -> Result<Block, EigenError> {
        if data.len() != n_rows * n_cols {
            return Err(EigenError::DimensionMismatch {
                what: "block data length (n_rows * n_cols)",
                expected: n_rows * n_cols,
                found: data.len(),
            });
        }
        Ok(Block {
            n_rows,
            n_cols,
            data,
        })
    }

    /// Builds a block from columns of equal length `n_rows`.
    ///
    /// Returns [`EigenError::DimensionMismatch`] naming the first column of a different length.
    pub fn from_columns(n_rows: usize, columns: &[Vec<f64>]) -> Result<Block, EigenError> {
        let mut data = Vec::with_capacity(n_rows * columns.len());
        for c in columns {
            if c.len() != n_rows {
                return Err(EigenError::DimensionMismatch {
                    what: "column length",
                    expected: n_rows,
                    found: c.len(),
                });
            }
            data.extend_from_slice(c);
        }
        Ok(Block {
            n_rows,
            n_cols: columns.len(),
            data,
        })
    }

    /// Number of rows (the vector length, e.g. #V).
    pub fn n_rows(&self) -> usize {
        self.n_rows
    }

    /// Number of columns (the number of vectors).
    pub fn n_cols(&self) -> usize {
        self.n_cols
    }

    /// Column `j` as a slice of length `n_rows`. Panics if `j >= n_cols` (a caller bug).
    pub fn col(&self, j: usize) -> &[f64] {
        assert!(
            j < self.n_cols,
            "column {j} out of range for a block with {} columns",
            self.n_cols
        );
        &self.data[j * self.n_rows..(j + 1) * self.n_rows]
    }

    /// Column `j` as a mutable slice. Panics if `j >= n_cols` (a caller bug).
    pub fn col_mut(&mut self, j: usize) -> &mut [f64] {
        assert!(
            j < self.n_cols,
            "column {j} out of range for a block with {} columns",
            self.n_cols
        );
        &mut self.data[j * self.n_rows..(j + 1) * self.n_rows]
    }

    /// Entry `(i, j)`. Panics when out of range (a caller bug).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        assert!(
            i < self.n_rows,
            "row {i} out of range for a block with {} rows",
            self.n_rows
        );
        self.col(j)[i]
    }

    /// All entries, column-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// All entries, column-major, mutable.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// Consumes the block and returns its column-major data.
    pub fn into_vec(self) -> Vec<f64> {
        self.data
    }

    /// A copy of columns `start .. start + count`. Panics when out of range (a caller bug).
    pub fn columns(&self, start: usize, count: usize) -> Block {
        assert!(
            start + count <= self.n_cols,
            "columns {start}..{} out of range",
            start + count
        );
        Block {
            n_rows: self.n_rows,
            n_cols: count,
            data: self.data[start * self.n_rows..(start + count) * self.n_rows].to_vec(),
        }
    }

    /// Keeps the first `count` columns, in place (they are the prefix of the column-major data,
    /// so nothing is copied). Panics when `count > n_cols` (a caller bug).
    pub fn truncate_cols(&mut self, count: usize) {
        assert!(
            count <= self.n_cols,
            "cannot keep {count} of {} columns",
            self.n_cols
        );
        self.data.truncate(count * self.n_rows);
        self.n_cols = count;
    }

    pub(crate) fn mat(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.data, self.n_rows, self.n_cols)
    }

    pub(crate) fn mat_mut(&mut self) -> MatMut<'_, f64> {
        MatMut::from_column_major_slice_mut(&mut self.data, self.n_rows, self.n_cols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_major_layout() {
        let b = Block::from_col_major(2, 3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        assert_eq!(b.col(1), &[3.0, 4.0]);
        assert_eq!(b.get(1, 2), 6.0);
        assert_eq!(b.columns(1, 2).as_slice(), &[3.0, 4.0, 5.0, 6.0]);
        assert!(Block::from_col_major(2, 2, vec![0.0; 3]).is_err());
        let m = b.mat();
        assert_eq!(m[(0, 2)], 5.0);
    }

    #[test]
    fn truncate_cols_keeps_the_leading_columns() {
        let mut b = Block::from_col_major(2, 3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        b.truncate_cols(2);
        assert_eq!((b.n_rows(), b.n_cols()), (2, 2));
        assert_eq!(b.as_slice(), &[1.0, 2.0, 3.0, 4.0]);
        b.truncate_cols(0);
        assert_eq!(b.as_slice(), &[] as &[f64]);
    }
}
