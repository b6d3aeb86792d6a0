//! The dam break: [`DamBreakCase`], [`build_dam_break`].

use super::*;

/// The dam break of Koshizuka & Oka (1996) / Martin & Moyce (1952): a water
/// column of width `a` and height `2a` (n^2 = 2) against the left wall of a
/// tank `4a` long, released at t = 0. The surge front `z(t)` along the floor
/// is compared as `Z = z/a` against `T = t sqrt(2g/a)`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DamBreakCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// Column width in `l0` (`a = width l0`); the height is twice it.
    pub width: u32,
    /// Tank length in column widths (4 in Koshizuka & Oka).
    pub tank_widths: u32,
    /// Wall layers.
    pub wall_layers: u32,
    /// Dummy layers.
    pub dummy_layers: u32,
}

impl DamBreakCase {
    /// The particles [`build_dam_break`] adds (a `width` x `2 width` column).
    pub fn need(&self) -> Need {
        Need::of(&self.tank(), self.column(), (0, 0))
    }

    /// The water column in particles: `width` columns, `2 width` rows.
    pub fn column(&self) -> (u32, u32) {
        (self.width, self.width.saturating_mul(2))
    }

    /// `a` = 0.1 m at `l0` = 5 mm (20 x 40 particles), tank 0.4 m long.
    pub fn standard() -> DamBreakCase {
        DamBreakCase {
            config: super::case_config(0.005, 1.0e-3),
            width: 20,
            tank_widths: 4,
            wall_layers: 3,
            dummy_layers: 0,
        }
    }

    /// Column width `a` (m).
    pub fn a(&self) -> f32 {
        self.width as f32 * self.config.kernel.l0
    }

    /// The tank: `tank_widths` columns long, side walls 2.5 `a` high (the
    /// column's 2 `a` and headroom for the run-up).
    pub fn tank(&self) -> Tank {
        Tank {
            inner_width: self.width.saturating_mul(self.tank_widths),
            side_height: self.width.saturating_mul(2).saturating_add(self.width / 2),
            wall_layers: self.wall_layers,
            dummy_layers: self.dummy_layers,
        }
    }
}

/// Builds the dam break into `s` (which is reset).
pub fn build_dam_break<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &DamBreakCase,
) -> Result<Counts, Error> {
    require(c.width != 0, Param::Width, "must be >= 1")?;
    require(c.tank_widths >= 2, Param::TankWidths, "must be >= 2")?;
    let l0 = c.config.kernel.l0;
    let tank = c.tank();
    let top = (tank.side_height as f32 + c.width as f32) * l0;
    square_water(s, &c.config, &tank, c.column(), top)?;
    Ok(Counts::of(s))
}
