//! The explicit models, outside the pressure projection: viscosity (in the
//! explicit part (8)), the collision model (at `r*`) and particle shifting
//! (after the correction), one file each behind [`Explicit`].

use super::*;

mod collision;
mod shifting;
mod viscosity;

pub(super) use viscosity::Viscosity;

/// An explicit model: it changes velocities or positions over a step of
/// `dt` from the particles' state alone. Statically dispatched (each model a
/// plain value, no trait object), so the core stays `no_std` without a
/// heap; the step calls each where the paper's sequence puts it.
pub(super) trait Explicit<const N: usize, const M: usize> {
    /// Applies the model over a step of `dt` (s).
    fn apply(&self, s: &mut Solver<N, M>, dt: f32) -> Result<(), Error>;
}
