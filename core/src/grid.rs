//! Grid-bucket neighbour search.
//!
//! Particles are binned into square cells of side `h` by a stable counting
//! sort into fixed arrays, so that the neighbours of a particle within
//! `k h` are in the `(2k + 1)^2` cells around its own (`k` = 1 or 2: the
//! solver takes `h` at least the small radius and at least half the
//! Laplacian radius, so the 2.1 `l0` operators scan 3 x 3 cells and the
//! 4.0 `l0` Laplacian 5 x 5). Cells are visited row by row (bottom-left
//! first) and, inside a cell, particles in index order: the visiting order is
//! fixed, which keeps every sum deterministic. Indices are `u16`, so a grid
//! holds at most 65 535 particles.

use crate::error::{fits, require, Error, Param};

/// Cell index of a particle that is not binned (inactive or out of domain).
pub const NO_CELL: u32 = u16::MAX as u32;

/// Largest particle capacity of a grid (indices are `u16`).
pub const MAX_PARTICLES: usize = u16::MAX as usize;

/// Largest reach, in cells, of a neighbour query.
pub const MAX_REACH: u32 = 2;

/// The neighbour grid for up to `N` particles and `N - 1` cells.
pub struct Grid<const N: usize> {
    xmin: f32,
    ymin: f32,
    xmax: f32,
    ymax: f32,
    h: f32,
    inv_h: f32,
    nx: u32,
    ny: u32,
    ncells: usize,
    binned: u32,
    /// Cell of each particle ([`NO_CELL`] if not binned).
    cell: [u16; N],
    /// Start of each cell's run in `sorted` (cell `c` ends at `start[c + 1]`,
    /// the last at `binned`).
    start: [u16; N],
    /// Particle indices sorted by cell, then by index.
    sorted: [u16; N],
}

impl<const N: usize> Grid<N> {
    /// An unconfigured grid (all zero bits).
    pub const fn new() -> Self {
        Grid {
            xmin: 0.0,
            ymin: 0.0,
            xmax: 0.0,
            ymax: 0.0,
            h: 0.0,
            inv_h: 0.0,
            nx: 0,
            ny: 0,
            ncells: 0,
            binned: 0,
            cell: [0; N],
            start: [0; N],
            sorted: [0; N],
        }
    }

    /// Sets the domain `[xmin, xmax) x [ymin, ymax)` and the cell side `h`.
    pub fn configure(
        &mut self,
        xmin: f32,
        ymin: f32,
        xmax: f32,
        ymax: f32,
        h: f32,
    ) -> Result<(), Error> {
        require(h > 0.0 && h.is_finite(), Param::CellSize, "must be > 0")?;
        let fx = (xmax - xmin) / h;
        let fy = (ymax - ymin) / h;
        // One slot of `start` per cell, and NO_CELL must stay unused.
        let cap = N.saturating_sub(1).min(MAX_PARTICLES - 1);
        fits(fx < cap as f32 && fy < cap as f32, "grid cells", cap)?;
        let nx = (fx as u32).max(1) + if (fx as u32) as f32 == fx { 0 } else { 1 };
        let ny = (fy as u32).max(1) + if (fy as u32) as f32 == fy { 0 } else { 1 };
        let ncells = nx as usize * ny as usize;
        fits(ncells <= cap, "grid cells", cap)?;
        self.xmin = xmin;
        self.ymin = ymin;
        self.xmax = xmax;
        self.ymax = ymax;
        self.h = h;
        self.inv_h = 1.0 / h;
        self.nx = nx;
        self.ny = ny;
        self.ncells = ncells;
        self.binned = 0;
        Ok(())
    }

    /// Cells along x and y.
    pub fn dims(&self) -> (u32, u32) {
        (self.nx, self.ny)
    }

    /// Cell side (m).
    pub fn cell_size(&self) -> f32 {
        self.h
    }

    /// Integer cell coordinates of a point, `None` outside the domain (or NaN).
    #[inline]
    pub fn coords(&self, x: f32, y: f32) -> Option<(u32, u32)> {
        // The negated comparisons also reject NaN.
        if !(x >= self.xmin && x < self.xmax && y >= self.ymin && y < self.ymax) {
            return None;
        }
        let fx = (x - self.xmin) * self.inv_h;
        let fy = (y - self.ymin) * self.inv_h;
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.nx as f32 && fy < self.ny as f32) {
            return None;
        }
        let cx = fx as u32;
        let cy = fy as u32;
        // Guard against rounding at the upper edge.
        if cx >= self.nx || cy >= self.ny {
            return None;
        }
        Some((cx, cy))
    }

    /// Bins particles `0..len` whose `include(i)` is true. Calls `out(i)` for
    /// each included particle outside the domain (it is left unbinned).
    pub fn bin(
        &mut self,
        x: &[f32],
        y: &[f32],
        len: usize,
        include: impl Fn(usize) -> bool,
        mut out: impl FnMut(usize),
    ) {
        // Short slices bin only what they hold (no panic on a bad length).
        let len = len.min(N).min(MAX_PARTICLES).min(x.len()).min(y.len());
        let nc = self.ncells;
        for c in self.start[..nc].iter_mut() {
            *c = 0;
        }
        for i in 0..len {
            let mut c = NO_CELL;
            if include(i) {
                match self.coords(x[i], y[i]) {
                    Some((cx, cy)) => {
                        c = cy * self.nx + cx;
                        self.start[c as usize] += 1;
                    }
                    None => out(i),
                }
            }
            self.cell[i] = c as u16;
        }
        // Inclusive prefix sum: start[c] = end of cell c.
        let mut acc = 0u16;
        for c in self.start[..nc].iter_mut() {
            acc += *c;
            *c = acc;
        }
        self.binned = acc as u32;
        // Fill backwards so that each cell holds ascending indices and
        // start[c] ends as the cell's first slot.
        let mut i = len;
        while i > 0 {
            i -= 1;
            let c = self.cell[i] as u32;
            if c != NO_CELL {
                let s = &mut self.start[c as usize];
                *s -= 1;
                self.sorted[*s as usize] = i as u16;
            }
        }
    }

    /// Cell of particle `i` after the last [`Grid::bin`] ([`NO_CELL`] for
    /// an index past the capacity).
    #[inline(always)]
    pub fn cell_of(&self, i: usize) -> u32 {
        self.cell.get(i).map_or(NO_CELL, |&c| c as u32)
    }

    /// Reach in cells of a query of `radius` (1 or 2; radii above
    /// `MAX_REACH` cells are cut to it, so the solver never asks for them).
    #[inline]
    pub fn reach(&self, radius: f32) -> u32 {
        if radius <= self.h {
            1
        } else {
            MAX_REACH
        }
    }

    /// The runs of `sorted` (as index ranges) holding the particles of the
    /// `(2 reach + 1)^2` cells around `cell`, one run per cell row, in fixed
    /// order. Returns the runs and how many are used.
    #[inline]
    pub fn runs(&self, cell: u32, reach: u32) -> ([(u32, u32); 5], usize) {
        let mut out = [(0u32, 0u32); 5];
        let mut k = 0;
        // Not binned, not a cell of this grid, or the grid not configured.
        if cell == NO_CELL || cell as usize >= self.ncells || self.nx == 0 {
            return (out, 0);
        }
        let reach = reach.clamp(1, MAX_REACH);
        let cx = cell % self.nx;
        let cy = cell / self.nx;
        let y0 = cy.saturating_sub(reach);
        let y1 = (cy + reach).min(self.ny - 1);
        let x0 = cx.saturating_sub(reach);
        let x1 = (cx + reach).min(self.nx - 1);
        for yy in y0..=y1 {
            // Cells of one row are contiguous in `sorted`: one run per row.
            let c0 = (yy * self.nx + x0) as usize;
            let c1 = (yy * self.nx + x1) as usize;
            let s = self.start[c0] as u32;
            let e = if c1 + 1 < self.ncells {
                self.start[c1 + 1] as u32
            } else {
                self.binned
            };
            out[k] = (s, e);
            k += 1;
        }
        (out, k)
    }

    /// Particle index at position `k` of the sorted order (`usize::MAX`
    /// past the capacity: no particle).
    #[inline(always)]
    pub fn sorted(&self, k: u32) -> usize {
        self.sorted
            .get(k as usize)
            .map_or(usize::MAX, |&i| i as usize)
    }

    /// Calls `f(j, dx, dy, r2)` for every binned particle `j != i` with
    /// `r2 = |r_j - r_i|^2 < radius^2`, in the grid's fixed order.
    /// `radius` must not exceed `MAX_REACH` cell sizes.
    #[inline]
    pub fn for_each_neighbour(
        &self,
        x: &[f32],
        y: &[f32],
        i: usize,
        radius: f32,
        mut f: impl FnMut(usize, f32, f32, f32),
    ) {
        let r2max = radius * radius;
        let (runs, nr) = self.runs(self.cell[i] as u32, self.reach(radius));
        let (xi, yi) = (x[i], y[i]);
        for &(s, e) in &runs[..nr] {
            for k in s..e {
                let j = self.sorted[k as usize] as usize;
                if j == i {
                    continue;
                }
                let dx = x[j] - xi;
                let dy = y[j] - yi;
                let r2 = dx * dx + dy * dy;
                if r2 < r2max {
                    f(j, dx, dy, r2);
                }
            }
        }
    }
}

impl<const N: usize> Default for Grid<N> {
    fn default() -> Self {
        Self::new()
    }
}
