//! The wetting of a moving body: how far along its own x axis it is wet
//! and how fast that span grows, for the contact step
//! ([`crate::config::TimeStep::contact_courant`]).
//!
//! A plate entering at a small incident angle `alpha` wets from its low end
//! with a contact point that runs at several times the entry speed (linear
//! theory: about `4 U / (3 tan alpha)`, 30 m/s at 2 deg for the paper's
//! 0.786 m/s). The step has to resolve that point while it exists, and only
//! then. The speed is measured, not assumed: the span is the extent, along
//! the body's own x axis, of its particles with a fluid particle within
//! [`WET_RADIUS`] `l0`. It moves in jumps, at times several spacings at
//! once after a pause (the surface lifts onto a few particles together), so
//! its speed is the mean since the first contact: a speed taken from one
//! jump to the next swings four-fold, and the step with it (each cut of
//! `dt` scales the divergence source up, measured: 1232 pressures clamped at
//! one such cut at 2 deg).

/// A body particle is wet when a fluid particle is this close (in `l0`):
/// the spacing plus half of it, so that a particle in contact counts and
/// one across an air gap of a spacing does not.
pub const WET_RADIUS: f32 = 1.5;

/// The wetting state of one body.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Wetting {
    /// Wetted span `(low, high)` along the body's own x axis (m, from its
    /// reference point); `None` while the body is dry.
    pub span: Option<(f32, f32)>,
    /// The span at the first contact.
    pub origin: (f32, f32),
    /// Time of the first contact (s).
    pub since: f32,
    /// Mean speed of the span's faster end since the first contact, at its
    /// last change (m/s); 0 until it has changed once.
    pub speed: f32,
    /// Whether the span has reached both ends of the body: the wetting is
    /// over, and the contact point with it.
    pub full: bool,
}

impl Wetting {
    /// A dry body.
    pub const DRY: Wetting = Wetting {
        span: None,
        origin: (0.0, 0.0),
        since: 0.0,
        speed: 0.0,
        full: false,
    };

    /// Records the span measured at time `t`; `extent` is the body's own
    /// extent along its x axis (m), `l0` the spacing.
    pub fn update(&mut self, span: Option<(f32, f32)>, extent: (f32, f32), t: f32, l0: f32) {
        let Some(new) = span else {
            return;
        };
        match self.span {
            None => {
                self.span = Some(new);
                self.origin = new;
                self.since = t;
            }
            Some(old) if old != new => {
                let o = self.origin;
                let moved = crate::math::maxf((new.0 - o.0).abs(), (new.1 - o.1).abs());
                let elapsed = t - self.since;
                if elapsed > 0.0 {
                    self.speed = moved / elapsed;
                }
                self.span = Some(new);
            }
            Some(_) => {}
        }
        // Half a spacing of slack: the end particles' own positions.
        if new.0 <= extent.0 + 0.5 * l0 && new.1 >= extent.1 - 0.5 * l0 {
            self.full = true;
        }
    }

    /// Whether the body is wet but not yet wetted over its length.
    pub fn wetting(&self) -> bool {
        self.span.is_some() && !self.full
    }

    /// The contact point's speed (m/s): the mean since the first contact,
    /// `None` while it is not known (dry, or no change since the first
    /// contact).
    pub fn speed(&self) -> Option<f32> {
        (self.span.is_some() && self.speed > 0.0).then_some(self.speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_span_growing_one_spacing_every_four_steps_reads_its_speed() {
        let (l0, dt) = (1.0e-3f32, 1.0e-5f32);
        let mut w = Wetting::DRY;
        let extent = (-0.03, 0.03);
        w.update(None, extent, 0.0, l0);
        assert_eq!(w.speed(), None);
        let mut high = 0.03f32;
        let mut t = 0.0f32;
        for step in 1..=40 {
            t = step as f32 * dt;
            if step % 4 == 0 {
                high -= l0;
            }
            w.update(Some((high, 0.03)), extent, t, l0);
        }
        // One spacing per 4 steps: 25 m/s.
        let u = w.speed().unwrap();
        assert!((u - 25.0).abs() < 1.0, "speed {u}");
        assert!(w.wetting());
        // A pause, then three spacings at once: the mean, not 3 l0 / dt.
        w.update(Some((high - 3.0 * l0, 0.03)), extent, t + 12.0 * dt, l0);
        let u = w.speed().unwrap();
        assert!((u - 25.0).abs() < 1.0, "mean speed {u}");
        // The span reaches the far end: wetted.
        w.update(Some((-0.0299, 0.03)), extent, t + dt, l0);
        assert!(w.full && !w.wetting());
    }
}
