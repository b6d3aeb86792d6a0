//! The free drop of a rigid block (section 4.1): [`BlockCase`], [`build_block`].

use super::*;

/// The start lattice of a case's water and tank.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Packing {
    /// Particles at `(i l0, j l0)`. Under gravity this start rearranges once
    /// (see [`TriangularPool`]): the block drop then gains about 2 J/m
    /// of energy before the block touches the water.
    Square,
    /// The [`TriangularPool`] lattice, which is stable at rest. Sizes given
    /// in `l0` are turned into columns and rows of the same extent
    /// (rounded).
    Triangular,
}

impl Packing {
    /// The pool of this packing for a layout of `fluid` (`l0` columns and
    /// rows) in `tank` (`None` for the square lattice), see
    /// [`TriangularPool::covering`].
    pub fn pool(self, l0: f32, fluid: (u32, u32), tank: &Tank) -> Option<TriangularPool> {
        match self {
            Packing::Square => None,
            Packing::Triangular => Some(TriangularPool::covering(l0, fluid.0, fluid.1, tank)),
        }
    }
}

/// The free drop of a rigid block (section 4.1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BlockCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// The tank.
    pub tank: Tank,
    /// Fluid columns.
    pub fluid_nx: u32,
    /// Fluid rows.
    pub fluid_ny: u32,
    /// Block particles along x.
    pub block_nx: u16,
    /// Block particles along y.
    pub block_ny: u16,
    /// Block density (kg/m^3).
    pub density: f32,
    /// Clear gap between the water surface and the block's bottom (m): the
    /// block's lowest row is at `top fluid row + l0 + gap`.
    pub gap: f32,
    /// Domain above the top of the tank walls (m); particles thrown higher
    /// leave the computation.
    pub headroom: f32,
    /// Start lattice of the water and the tank.
    pub packing: Packing,
}

impl BlockCase {
    /// The block's own parameter, before the layout's: its density.
    fn check(&self) -> Result<(), Error> {
        require_positive(self.density, Param::Density)
    }

    /// The block, `gap` above the water, and its top (m).
    fn body(&self, w: &Water) -> (BodySpec, f32) {
        let l0 = self.config.kernel.l0;
        let hb = self.half_size().1;
        let cy = w.top_fluid + l0 + self.gap + hb;
        let size = (self.block_nx, self.block_ny);
        let free = Motion::Free {
            density: self.density,
        };
        (
            BodySpec::rectangle(w.centre(), cy, size, 0.0, free),
            cy + hb,
        )
    }

    /// Gauge 0 at the block's bottom centre.
    fn gauges(&self) -> Gauges {
        Gauges::Point(0.0, -self.half_size().1)
    }

    /// The still-water level (m): half a row above the top fluid row.
    pub fn still_water(&self) -> f32 {
        match self.pool() {
            None => (self.fluid_ny as f32 - 0.5) * self.config.kernel.l0,
            Some(p) => p.head(self.config.kernel.l0),
        }
    }

    /// The height of the tank's innermost floor layer (m).
    pub fn floor(&self) -> f32 {
        match self.pool() {
            None => -self.config.kernel.l0,
            Some(_) => -TriangularPool::spacing(self.config.kernel.l0).1,
        }
    }

    /// The paper's layout (see the module docs) on the triangular lattice,
    /// `l0` = 1 cm, a 10 cm gap.
    pub fn paper(density: f32) -> BlockCase {
        let config = super::case_config(0.01, 1.0e-3);
        BlockCase {
            config,
            tank: Tank {
                inner_width: 50,
                // 90 rows of the triangular lattice: 3308 particles in all.
                side_height: 84,
                wall_layers: 3,
                dummy_layers: 0,
            },
            fluid_nx: 50,
            fluid_ny: 50,
            block_nx: 10,
            block_ny: 10,
            density,
            gap: 0.10,
            headroom: 0.20,
            packing: Packing::Triangular,
        }
    }
}

water_and_body!(
    BlockCase(block_nx, block_ny),
    /// Builds the block drop into `s` (which is reset). The block's bottom-centre
    /// gauge is gauge 0.
    fn build_block,
    /// The paper's layout on the square lattice, side walls 90 `l0` high:
    /// 2500 fluid + 708 wall + 100 rigid = 3308 particles.
    fn paper_square(density: f32), side walls 90
);
