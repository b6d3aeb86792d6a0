//! The forced entry of a symmetric wedge: [`WedgeCase`], [`build_wedge`].

use super::*;

/// The forced entry of a symmetric 2-D wedge into calm water at constant
/// speed: the benchmark of the similarity solution (Wagner 1932; Dobrovol'skaya
/// 1969; Zhao & Faltinsen 1993), whose pressure on the faces scales with
/// `rho V^2` and whose wetted half-width grows as `V t`.
///
/// The wedge is a [`Shape::Wedge`] body, keel down, its keel apex on the
/// tank's centre line, moving at `(0, -velocity)` (like the plate of
/// [`build_plate`], eqs. (13)-(18) with the motion prescribed).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct WedgeCase {
    /// Numerical and physical parameters (`domain` is set by the builder).
    pub config: Config,
    /// The tank.
    pub tank: Tank,
    /// Fluid columns.
    pub fluid_nx: u32,
    /// Fluid rows.
    pub fluid_ny: u32,
    /// Deadrise angle `beta` between each face and the horizontal
    /// (degrees), in `(0, 90)`.
    pub deadrise_deg: f32,
    /// Particles along each face per layer (the body's `nx`).
    pub face_particles: u16,
    /// Layers across the wall (the body's `ny`).
    pub layers: u16,
    /// Entry speed `V` (m/s), downwards, held constant.
    pub velocity: f32,
    /// Clear gap between the water surface (half a spacing above the top
    /// fluid row) and the keel apex on the wedge's outer surface (m).
    pub gap: f32,
    /// Domain above the wedge's top (m).
    pub headroom: f32,
}

impl WedgeCase {
    /// The particles [`build_wedge`] adds (`2 face_particles layers` for the
    /// body: two faces).
    pub fn need(&self) -> Need {
        let body = 2 * (self.face_particles as u64 * self.layers as u64);
        Need::with_body(&self.tank, (self.fluid_nx, self.fluid_ny), body)
    }

    /// The benchmark's default at `deadrise_deg`: `l0` = 1 mm, no gravity
    /// and no viscosity (the similarity solution has neither), V = 1 m/s, a
    /// 1 mm gap; 240 x 120 fluid in a tank 240 `l0` wide with sides 160 `l0`
    /// high and 4 wall layers; a wedge of 5 layers whose chine is about 50
    /// `l0` from the centre line (`face_particles = round(50 / cos beta)`),
    /// so about 50 `l0` of water on either side stays undisturbed by the
    /// walls at the early times the similarity solution describes. At 30
    /// deg that is 31 652 particles; the total stays under 48 000 (the
    /// harness's largest capacity) up to about 88 deg. A `deadrise_deg`
    /// outside `(0, 90)` gives a case that [`build_wedge`] rejects.
    pub fn standard(deadrise_deg: f32) -> WedgeCase {
        let config = {
            let mut c = super::case_config(0.001, 5.0e-4);
            c.physics.gx = 0.0;
            c.physics.gy = 0.0;
            c.physics.nu = 0.0;
            c
        };
        let cos = crate::math::cosf(deadrise_deg * DEG);
        // Rounded to the nearest (saturating; NaN and negatives give 0).
        let face = 50.0 / cos + 0.5;
        let face_particles = if (1.0..65_536.0).contains(&face) {
            face as u16
        } else {
            0
        };
        WedgeCase {
            config,
            tank: Tank {
                inner_width: 240,
                side_height: 160,
                wall_layers: 4,
                dummy_layers: 0,
            },
            fluid_nx: 240,
            fluid_ny: 120,
            deadrise_deg,
            face_particles,
            layers: 5,
            velocity: 1.0,
            gap: 0.001,
            headroom: 0.01,
        }
    }

    /// The deadrise angle (rad).
    pub fn deadrise(&self) -> f32 {
        self.deadrise_deg * DEG
    }

    /// The keel apex at the start (m): on the tank's centre line, `gap`
    /// above the water surface (each fluid particle stands for an `l0`
    /// cell, so the surface is half a spacing above the top row).
    pub fn keel(&self) -> (f32, f32) {
        let l0 = self.config.kernel.l0;
        let x = (self.tank.inner_width as f32 - 1.0) * 0.5 * l0;
        let top_fluid = (self.fluid_ny as f32 - 1.0) * l0;
        (x, top_fluid + 0.5 * l0 + self.gap)
    }

    /// Half-width of the wedge's outer surface at the chine (m): the outer
    /// corner of the last cell of an outer row, `(nx l0 + l0/2 tan b) cos b
    /// = nx l0 cos b + l0/2 sin b` from the centre line (see [`Shape::Wedge`]).
    pub fn half_width(&self) -> f32 {
        let l0 = self.config.kernel.l0;
        let b = self.deadrise();
        let (sin, cos) = (crate::math::sinf(b), crate::math::cosf(b));
        self.face_particles as f32 * l0 * cos + 0.5 * l0 * sin
    }

    /// Body-local index ranges of the outer surface rows (layer 0, in
    /// contact with the water), right face then left, each from the keel
    /// to the chine: element `i` of one is the mirror image of element `i`
    /// of the other (see [`Shape::Wedge`]). Add the body's first particle
    /// index ([`crate::rigid::Body::start`]) for solver indices.
    pub fn surface_rows(&self) -> (Range<usize>, Range<usize>) {
        let nx = self.face_particles as usize;
        // Saturating: 65535^2 + 65535 still fits a 32-bit usize, but only just.
        let face = nx.saturating_mul(self.layers as usize);
        (0..nx, face..face.saturating_add(nx))
    }

    /// Largest `|x|` of a wedge particle's cell from the centre line (m):
    /// the outermost centres, `(nx - 1/2) l0 cos b` in every layer, plus
    /// half a spacing.
    fn extent(&self) -> f32 {
        let l0 = self.config.kernel.l0;
        let cos = crate::math::cosf(self.deadrise());
        (self.face_particles as f32 - 0.5) * l0 * cos + 0.5 * l0
    }

    /// Height of the highest wedge particle above the keel (m): the last
    /// particle of the innermost layer, `(nx - 1/2) l0 sin b + (ny - 1/2)
    /// l0 / cos b`.
    fn height(&self) -> f32 {
        let l0 = self.config.kernel.l0;
        let b = self.deadrise();
        let (sin, cos) = (crate::math::sinf(b), crate::math::cosf(b));
        (self.face_particles as f32 - 0.5) * l0 * sin + (self.layers as f32 - 0.5) * l0 / cos
    }
}

/// Degrees to radians.
const DEG: f32 = core::f32::consts::PI / 180.0;

/// Builds the wedge entry into `s` (which is reset): the fluid, the tank,
/// then the wedge (see [`WedgeCase`]). No gauges: the outer rows'
/// pressures are read from the particles ([`WedgeCase::surface_rows`]).
pub fn build_wedge<const N: usize, const M: usize>(
    s: &mut Solver<N, M>,
    c: &WedgeCase,
) -> Result<Built, Error> {
    let deadrise_ok = c.deadrise_deg.is_finite() && c.deadrise_deg > 0.0 && c.deadrise_deg < 90.0;
    require(deadrise_ok, Param::Deadrise, "must be in (0, 90) degrees")?;
    require_positive(c.velocity, Param::Velocity)?;
    check_layout(c.gap, c.headroom, c.fluid_nx, &c.tank)?;
    let l0 = c.config.kernel.l0;
    // The tank's inner wall faces are half a spacing inside its innermost
    // wall particles, `inner_width l0 / 2` from the centre line.
    let inside = c.extent() < c.tank.inner_width as f32 * 0.5 * l0;
    require(
        inside,
        Param::WedgeWidth,
        "the wedge is wider than the tank",
    )?;
    let (cx, cy) = c.keel();
    let top = maxf_(c.tank.side_height as f32 * l0, cy + c.height() + l0) + c.headroom;
    square_water(s, &c.config, &c.tank, (c.fluid_nx, c.fluid_ny), top)?;
    let body = s.add_body(BodySpec {
        cx,
        cy,
        nx: c.face_particles,
        ny: c.layers,
        angle: 0.0,
        motion: entry(c.velocity),
        shape: Shape::Wedge {
            deadrise: c.deadrise(),
        },
    })?;
    Ok(Built::of(s, body, 0))
}
