//! Still water in a tank: [`HydrostaticCase`], [`build_hydrostatic`].

use super::*;

/// Still water in a tank: the canonical MPS check, runnable from the harness.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HydrostaticCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// Water columns (and tank inner width) in `l0`.
    pub width: u32,
    /// Water rows.
    pub depth: u32,
    /// Wall layers.
    pub wall_layers: u32,
    /// Dummy layers.
    pub dummy_layers: u32,
}

impl HydrostaticCase {
    /// The particles [`build_hydrostatic`] adds.
    pub fn need(&self) -> Need {
        Need::of(&self.tank(), (self.width, self.depth), (0, 0))
    }

    /// 20 x 20 water at `l0` = 1 cm with the default scheme at the paper's
    /// radii, no viscosity, in a tank of 3 wall layers.
    pub fn standard() -> HydrostaticCase {
        HydrostaticCase {
            config: super::case_config(0.01, 1.0e-3),
            width: 20,
            depth: 20,
            wall_layers: 3,
            dummy_layers: 0,
        }
    }

    /// Pressure head of a fluid row `j` (m). Each particle stands for an
    /// `l0 x l0` cell, so the water of `depth` rows is `depth l0` deep and
    /// its surface is half a spacing above the top row: the head at row `j`
    /// is `(depth - 1/2 - j) l0`. (The top row, held at `P = 0` by the
    /// Dirichlet condition, puts the discrete surface between `depth - 1`
    /// and `depth`; the difference is first order in `l0`.)
    pub fn head(&self, j: u32) -> f32 {
        (self.depth as f32 - 0.5 - j as f32) * self.config.kernel.l0
    }

    /// The tank: as wide as the water, side walls 1.5 times its depth.
    pub fn tank(&self) -> Tank {
        Tank {
            inner_width: self.width,
            side_height: self.depth.saturating_add(self.depth / 2),
            wall_layers: self.wall_layers,
            dummy_layers: self.dummy_layers,
        }
    }
}

/// Builds the still-water tank into `s` (which is reset).
pub fn build_hydrostatic<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &HydrostaticCase,
) -> Result<Counts, Error> {
    let sized = c.width != 0 && c.depth != 0;
    require(sized, Param::Width, "width and depth must be >= 1")?;
    let l0 = c.config.kernel.l0;
    let tank = c.tank();
    let top = (tank.side_height as f32 + 4.0) * l0;
    square_water(s, &c.config, &tank, (c.width, c.depth), top)?;
    Ok(Counts::of(s))
}
