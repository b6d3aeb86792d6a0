//! The builder of a [`Csr`]'s rows ([`RowWriter`]): one implementation of
//! `push` and `end_row` for [`Csr::build`]'s runs of slots and for the
//! matrix's own row-by-row building.

use super::*;

/// Where a [`RowWriter`] stands.
#[derive(Clone, Copy)]
pub(super) struct RowState {
    /// The next row to close.
    pub(super) rows: usize,
    /// Slots in use, from the writer's first slot.
    pub(super) used: usize,
    /// Slot of the header of the row being built.
    pub(super) head: usize,
}

impl RowState {
    /// Whether the rows up to `end` are closed and no row is open.
    pub(super) fn closed(&self, end: usize) -> bool {
        self.rows == end && self.used == self.head
    }
}

/// Builds consecutive rows of a [`Csr`] into a run of its slots (see
/// [`Csr::build`]).
pub struct RowWriter<'a> {
    pub(super) at: RowState,
    /// The row of `diag[0]`.
    pub(super) first: usize,
    /// Whether entries are kept (`M > 0`).
    pub(super) stored: bool,
    /// The matrix's slots, for the error.
    pub(super) capacity: usize,
    pub(super) col: &'a mut [u16],
    pub(super) val: &'a mut [f32],
    pub(super) diag: &'a mut [f32],
}

impl<'a> RowWriter<'a> {
    /// A writer of the rows from `at.rows` into these slots and diagonals.
    pub(super) fn part(
        at: RowState,
        col: &'a mut [u16],
        val: &'a mut [f32],
        diag: &'a mut [f32],
        capacity: usize,
    ) -> Self {
        RowWriter {
            first: at.rows,
            at,
            stored: capacity > 0,
            capacity,
            col,
            val,
            diag,
        }
    }

    /// Takes the next slot, or says the capacity is exhausted.
    #[inline(always)]
    fn take(&mut self) -> Result<usize, Error> {
        let free = self.at.used < self.col.len().min(self.val.len());
        fits(free, "matrix entries", self.capacity)?;
        self.at.used += 1;
        Ok(self.at.used - 1)
    }

    /// Reserves the header of the row being built, once.
    #[inline(always)]
    fn open_row(&mut self) -> Result<(), Error> {
        if self.at.used == self.at.head {
            self.take()?;
        }
        Ok(())
    }

    /// Appends an off-diagonal entry `A_ij = -a` to the row being built.
    #[inline(always)]
    pub fn push(&mut self, col: usize, a: f32) -> Result<(), Error> {
        self.open_row()?;
        let k = self.take()?;
        self.col[k] = col as u16;
        self.val[k] = a;
        Ok(())
    }

    /// Closes row `i` (which must be the next row) with diagonal `d` and
    /// unbalanced part `c = A_ii - sum_(unknown j) a_ij`. With `M = 0` only
    /// the diagonal is kept. On an error the row stays open and is not
    /// counted.
    #[inline(always)]
    pub fn end_row(&mut self, i: usize, d: f32, c: f32) -> Result<(), Error> {
        require(
            i == self.at.rows && i - self.first < self.diag.len(),
            Param::Row,
            "rows must be closed in order 0, 1, ... within the capacity",
        )?;
        if self.stored {
            self.open_row()?;
            let head = self.at.head;
            let len = (self.at.used - head - 1) as u16;
            let t = self.take()?;
            self.col[head] = len;
            self.val[head] = c;
            // The trailer's value is not read.
            self.col[t] = len;
            self.at.head = self.at.used;
        }
        self.diag[i - self.first] = d;
        self.at.rows += 1;
        Ok(())
    }
}
