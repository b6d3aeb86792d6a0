//! What the step keeps in the PPE solver's work vectors ([`Work`]) outside
//! the solve, by name: each view lends the same memory (`r`, `d`, `q`)
//! under the names of what it holds at that use.

use super::*;

/// A per-particle vector field: its x components in `r`, its y components
/// in `q` (the velocity's Laplacian, a new velocity, a shift, the pressure
/// gradient or the velocity change it gives, by use).
pub(super) struct VectorField<'a> {
    pub x: &'a mut [f32],
    pub y: &'a mut [f32],
}

/// From the number density to the assembly of the PPE: the free-surface
/// test of each particle (`r`, nonzero on the surface, above 1 enclosed),
/// the divergence of `u*` (`q`) and the particle's density (`d`).
pub(super) struct Sources<'a> {
    pub test: &'a mut [f32],
    pub div_u: &'a mut [f32],
    pub rho: &'a mut [f32],
}

impl<const N: usize> Work<N> {
    /// The vector field in `r` and `q`.
    pub(super) fn field(&mut self) -> VectorField<'_> {
        VectorField {
            x: &mut self.r,
            y: &mut self.q,
        }
    }

    /// The field in `r` and `q` with a per-particle scalar in `d`: a
    /// mark (shifting) or the neighbourhood minimum of the pressure `P^`
    /// (the stabilised gradient).
    pub(super) fn field_and_scalar(&mut self) -> (VectorField<'_>, &mut [f32]) {
        let field = VectorField {
            x: &mut self.r,
            y: &mut self.q,
        };
        (field, &mut self.d)
    }

    /// The surface test, `div u*` and the densities (see [`Sources`]).
    pub(super) fn sources(&mut self) -> Sources<'_> {
        Sources {
            test: &mut self.r,
            div_u: &mut self.q,
            rho: &mut self.d,
        }
    }
}
