//! The one-sided plate on deep water (the half-space solution): its pressure, the jet-root inner solution and the transducer's low-pass reading of it.

use super::*;

/// The closed-form one-sided Wagner solution on a half-space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfSpace {
    /// Water density (kg/m^3).
    pub rho: f64,
    /// Entry speed `U` (m/s).
    pub u: f64,
    /// `tan(alpha)` of the incident angle.
    pub tan_alpha: f64,
}

/// `x(zeta) - b` of the jet-root inner solution, in units of `delta / pi`.
pub(crate) fn inner_offset(zeta: f64) -> f64 {
    let e = 1.0 + zeta;
    -2.0 * ((1.0 - zeta) / e).ln() - 4.0 / e - 4.0 / (e * e)
}

/// The hodograph variable `zeta` of the jet-root inner solution at
/// `(x - b) pi / delta = s` (its pressure is `rho bdot^2 (1 - zeta^2) / 2`;
/// the same solution for the plate and the wedge): `inner_offset` is
/// increasing from `-inf` to `+inf` on (-1, 1), so bisection to the last bit.
pub fn inner_zeta(s: f64) -> f64 {
    let (mut lo, mut hi) = (-1.0f64, 1.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if inner_offset(mid) < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl HalfSpace {
    /// The contact speed `bdot = 4 U / (3 tan alpha)` (m/s).
    pub fn contact_speed(&self) -> f64 {
        4.0 * self.u / (3.0 * self.tan_alpha)
    }

    /// The jet-root thickness `delta = pi U^2 b / (16 bdot^2)` at wetted
    /// length `b` (m).
    pub fn jet_thickness(&self, b: f64) -> f64 {
        let bd = self.contact_speed();
        PI * self.u * self.u * b / (16.0 * bd * bd)
    }

    /// The outer pressure at `x` (m from the lower edge) when the wetted
    /// length is `b` (Pa): `(rho U bdot / 2) sqrt(x / (b - x))` on the wetted
    /// part, zero elsewhere.
    pub fn outer(&self, x: f64, b: f64) -> f64 {
        if x <= 0.0 || x >= b {
            return 0.0;
        }
        0.5 * self.rho * self.u * self.contact_speed() * (x / (b - x)).sqrt()
    }

    /// `outer - common` on the wetted part (Pa): bounded, zero at `x = b`.
    fn outer_minus_common(&self, x: f64, b: f64) -> f64 {
        if x < 0.0 || x >= b {
            return 0.0;
        }
        -0.5 * self.rho * self.u * self.contact_speed() * (b - x).sqrt() / (x.sqrt() + b.sqrt())
    }

    /// The inner (jet-root) pressure at `x` for wetted length `b` (Pa).
    pub fn inner(&self, x: f64, b: f64) -> f64 {
        let d = self.jet_thickness(b);
        let z = inner_zeta((x - b) * PI / d);
        let bd = self.contact_speed();
        0.5 * self.rho * bd * bd * (1.0 - z * z)
    }

    /// The composite pressure `inner + outer - common` at `x` (Pa).
    pub fn composite(&self, x: f64, b: f64) -> f64 {
        if x < 0.0 || b <= 0.0 {
            return 0.0;
        }
        self.inner(x, b) + self.outer_minus_common(x, b)
    }

    /// `int_x1^x2 outer dx` over the wetted part (N/m), in closed form:
    /// `int_0^x sqrt(s/(b - s)) ds = b (asin sqrt(x/b) - sqrt(x (b - x))/b)`.
    pub fn outer_integral(&self, x1: f64, x2: f64, b: f64) -> f64 {
        let f = |x: f64| {
            let x = x.clamp(0.0, b);
            b * (x / b).sqrt().asin() - (x * (b - x)).sqrt()
        };
        0.5 * self.rho * self.u * self.contact_speed() * (f(x2) - f(x1))
    }

    /// `int_x1^x2 composite dx` (N/m), in closed form: the inner part from
    /// `int (1 - zeta^2) x'(zeta) dzeta = -(16 delta/pi)/(1 + zeta)`, the
    /// common part `-(rho U bdot/2) sqrt(b) 2 sqrt(b - x)`.
    pub fn composite_integral(&self, x1: f64, x2: f64, b: f64) -> f64 {
        if b <= 0.0 {
            return 0.0;
        }
        let (x1, x2) = (x1.max(0.0), x2.max(0.0));
        if x2 <= x1 {
            return 0.0;
        }
        let bd = self.contact_speed();
        let d = self.jet_thickness(b);
        let z1 = inner_zeta((x1 - b) * PI / d);
        let z2 = inner_zeta((x2 - b) * PI / d);
        let inner =
            0.5 * self.rho * bd * bd * (16.0 * d / PI) * (1.0 / (1.0 + z1) - 1.0 / (1.0 + z2));
        let c = |x: f64| -(b - x.min(b)).sqrt();
        let common = 0.5 * self.rho * self.u * bd * b.sqrt() * 2.0 * (c(x2) - c(x1));
        inner + self.outer_integral(x1, x2, b) - common
    }

    /// The face average of the composite pressure over `[x1, x2]` (Pa).
    pub fn face_average(&self, x1: f64, x2: f64, b: f64) -> f64 {
        self.composite_integral(x1, x2, b) / (x2 - x1)
    }
}

/// A first-order low-pass of time constant `tau` (s), discretised exactly
/// for a step `dt` as the solver's gauge does (`mps_core::gauge::low_pass`):
/// `y += (1 - exp(-dt/tau)) (x - y)`, `tau = 0` passing the input through.
/// The same formula in f64 on purpose: this filters the analytic reference,
/// which should not carry the solver's f32 rounding; a run's readings are
/// refiltered by the core's function itself (`PlateRun::cp_with_tau`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass {
    /// Time constant (s).
    pub tau: f64,
    /// Output now.
    pub y: f64,
    /// Largest output so far.
    pub max: f64,
    /// Time of `max` (s).
    pub t_max: f64,
}

impl LowPass {
    /// At rest.
    pub fn new(tau: f64) -> LowPass {
        LowPass {
            tau,
            y: 0.0,
            max: 0.0,
            t_max: 0.0,
        }
    }
    /// Feeds `x` held over a step `dt` that ends at `t`.
    pub fn feed(&mut self, x: f64, dt: f64, t: f64) {
        let a = if self.tau > 0.0 {
            1.0 - (-dt / self.tau).exp()
        } else {
            1.0
        };
        self.y += a * (x - self.y);
        if self.y > self.max {
            self.max = self.y;
            self.t_max = t;
        }
    }
}

/// The transducer reading of the half-space composite at the face
/// `[x1, x2]` (m from the lower edge): the face average filtered by
/// [`LowPass`] with time constant `tau`, sampled at `steps` equal steps from
/// the contact to full wetting of `length` and as long again after it.
/// Returns the largest reading (Pa) and its time from the contact (s).
pub fn half_space_reading(
    h: &HalfSpace,
    x1: f64,
    x2: f64,
    length: f64,
    tau: f64,
    steps: usize,
) -> (f64, f64) {
    let t_full = length / h.contact_speed();
    let dt = t_full / steps.max(1) as f64;
    let mut f = LowPass::new(tau);
    for k in 0..2 * steps.max(1) {
        let t = (k as f64 + 0.5) * dt;
        let b = (h.contact_speed() * t).min(length);
        let p = if t < t_full {
            h.face_average(x1, x2, b)
        } else {
            0.0
        };
        f.feed(p, dt, (k + 1) as f64 * dt);
    }
    (f.max, f.t_max)
}
