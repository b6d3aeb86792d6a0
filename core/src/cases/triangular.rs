//! Still water and its tank on the triangular lattice ([`TriangularPool`]).

use super::*;

/// Still water and its tank on one **triangular** lattice.
///
/// A square start lattice is not a stable arrangement for the pairwise
/// gradient (the pair forces are central and repulsive, so the lattice has
/// no shear stiffness): under gravity it rearranges once, within the first
/// tenths of a second, and the largest speed of still water reaches 14 % of
/// `sqrt(g h)` (docs/impact-physics.md). The triangular lattice is the
/// stable one. Rows are `dy = dx sqrt(3)/2` apart and odd rows are shifted
/// by `dx/2`, with `dx = l0 sqrt(2/sqrt(3))` so that each particle has the
/// area `l0^2` of the square lattice (the same mass per particle; the
/// number density of the interior differs from the square lattice's `n0`
/// by -0.7 % at `re` = 2.1 `l0`). The walls continue the same lattice, so
/// the water meets no lattice mismatch at the walls.
///
/// Row `j` (from 0 at the bottom fluid row) has `columns` particles when `j`
/// is even (`x = i dx`) and `columns - 1` when odd (`x = (i + 1/2) dx`), so
/// the pool is mirror-symmetric about `x = (columns - 1) dx / 2`; the walls
/// take `wall_layers` lattice columns on each side and `wall_layers` rows
/// under the water, up to `side_rows` rows above the bottom fluid row.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TriangularPool {
    /// Fluid particles in an even row.
    pub columns: u32,
    /// Fluid rows.
    pub rows: u32,
    /// Wall layers (lattice columns on each side, rows below).
    pub wall_layers: u32,
    /// Rows of the side walls, counted from the bottom fluid row.
    pub side_rows: u32,
}

impl TriangularPool {
    /// The pool that covers a square-lattice layout of the same extents:
    /// the water's `fluid_nx l0` by `fluid_ny l0` and the walls'
    /// `side_height l0` in lattice columns and rows, rounded (a count that
    /// does not fit a `u32` becomes 0, which the builders reject).
    pub fn covering(l0: f32, fluid_nx: u32, fluid_ny: u32, tank: &Tank) -> TriangularPool {
        let (dx, dy) = TriangularPool::spacing(l0);
        let n = |extent: u32, step: f32| {
            let v = crate::math::roundf(extent as f32 * l0 / step);
            if v.is_finite() && v >= 0.0 && v < u32::MAX as f32 {
                v as u32
            } else {
                0
            }
        };
        TriangularPool {
            columns: n(fluid_nx, dx),
            rows: n(fluid_ny, dy),
            wall_layers: tank.wall_layers,
            side_rows: n(tank.side_height, dy),
        }
    }
    /// The [`Need`] of the pool with `body` particles of bodies.
    pub fn need(&self, body: u64) -> Need {
        let fluid = self.fluid_count() as u64;
        Need {
            fluid,
            tank: (self.particle_count() as u64).saturating_sub(fluid),
            body,
        }
    }
    /// Column and row spacing `(dx, dy)` (m) for the particle spacing `l0`.
    pub fn spacing(l0: f32) -> (f32, f32) {
        let dx = l0 * crate::math::sqrtf(2.0 / crate::math::sqrtf(3.0));
        (dx, dx * crate::math::sqrtf(3.0) * 0.5)
    }
    /// Fluid and wall particles (`usize::MAX` when that overflows): rows
    /// below and beside the water are full (`n_j + 2 l`, `n_j = columns`
    /// or `columns - 1` in odd rows), rows above it have the two walls.
    pub fn particle_count(&self) -> usize {
        let l = self.wall_layers as u64;
        let rows = self.rows.min(self.side_rows) as u64;
        let full = l + rows;
        // Odd rows among j = -l .. rows - 1: their parity is that of j.
        let odd = |a: i64, b: i64| -> u64 {
            let below = |x: i64| x.div_euclid(2);
            (below(b) - below(a)) as u64
        };
        let odd_full = odd(-(l as i64), rows as i64);
        let c = self.columns as u64;
        let n = full
            .checked_mul(c + 2 * l)
            .and_then(|v| v.checked_sub(odd_full))
            .and_then(|v| {
                let above = (self.side_rows as u64).saturating_sub(rows);
                (2 * l).checked_mul(above).and_then(|w| v.checked_add(w))
            });
        n.and_then(|n| usize::try_from(n).ok())
            .unwrap_or(usize::MAX)
    }
    /// Fluid particles (rows alternate `columns` and `columns - 1`).
    pub fn fluid_count(&self) -> usize {
        let (c, r) = (self.columns as u64, self.rows as u64);
        (c * r)
            .checked_sub(r / 2)
            .and_then(|n| usize::try_from(n).ok())
            .unwrap_or(usize::MAX)
    }
    /// Depth of the bottom fluid row under the surface (m): the surface is
    /// half a row above the top row.
    pub fn head(&self, l0: f32) -> f32 {
        (self.rows as f32 - 0.5) * Self::spacing(l0).1
    }
    fn for_each(&self, l0: f32, mut f: impl FnMut(Kind, f32, f32)) {
        let (dx, dy) = Self::spacing(l0);
        let l = self.wall_layers as i64;
        for j in -l..self.side_rows as i64 {
            let odd = j.rem_euclid(2) == 1;
            let n = self.columns as i64 - odd as i64;
            let shift = if odd { 0.5 } else { 0.0 };
            for i in -l..n + l {
                let fluid = j >= 0 && j < self.rows as i64 && i >= 0 && i < n;
                let wall = j < 0 || i < 0 || i >= n;
                let (x, y) = ((i as f32 + shift) * dx, j as f32 * dy);
                if fluid {
                    f(Kind::Fluid, x, y);
                } else if wall {
                    f(Kind::Wall, x, y);
                }
            }
        }
    }
}

/// Adds a [`TriangularPool`]: its fluid, then its walls, row by row from the
/// lowest wall row. Errors: [`Error::CapacityExceeded`] before anything is
/// added, [`Error::InvalidParameter`] for a pool without fluid or walls.
pub fn add_triangular_pool<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    p: &TriangularPool,
) -> Result<(), Error> {
    require(
        p.columns >= 2 && p.rows != 0 && p.wall_layers != 0 && p.side_rows >= p.rows,
        Param::TriangularPool,
        "needs columns >= 2, rows >= 1, wall_layers >= 1 and side_rows >= rows",
    )?;
    room(s, p.particle_count())?;
    let l0 = s.config().kernel.l0;
    let mut result = Ok(());
    for pass in [Kind::Fluid, Kind::Wall] {
        p.for_each(l0, |k, x, y| {
            if k == pass && result.is_ok() {
                result = s.add_particle(k, x, y).map(|_| ());
            }
        });
    }
    result
}
