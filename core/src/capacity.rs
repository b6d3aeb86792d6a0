//! The compiled capacities: bodies and gauges per solver, and the particle
//! and matrix budgets of the paper's cases (the solver's own sizes are its
//! const parameters). Here, not in the crate root, so that the modules
//! that size their arrays by them import from below, not from the front.

/// Largest number of rigid bodies a solver holds.
pub const MAX_BODIES: usize = 4;
/// Largest number of pressure gauges a solver holds.
pub const MAX_GAUGES: usize = 8;

/// Particle capacity of the paper's block-drop case (section 4.1): on the
/// triangular lattice of `cases::BlockCase::paper` 2511 fluid, 100 rigid and
/// 697 wall particles (on the square lattice 2500, 100 and 708).
pub const BLOCK_PARTICLES: usize = 3308;
/// Particle capacity of the paper's plate case (section 4.2): 10000 fluid,
/// 300 plate and 1232 wall/dummy particles.
pub const PLATE_PARTICLES: usize = 11532;
/// Matrix slots per particle budgeted for the paper's cases. At
/// `re = 4.0 l0` a particle in a full lattice has 48 neighbours, and each
/// row takes two more slots for its markers (see `ppe::Csr`); the paper's
/// cases use at most 43 per particle. The projection operator keeps its
/// small-radius coefficients in the slots left over (two per pair and five
/// per row: about 30 per particle, see `ppe::ProjectionParts::fill_cache`),
/// and the coarse pressure level takes a few more, so 96 leaves room for
/// all of them and for compression; with fewer the solve evaluates the
/// coefficients at every product instead (the same operator, a few times
/// the time; the coarse level of `pcg_coarse` is then probed, which rounds
/// differently, so the results move by rounding).
pub const ENTRIES_PER_PARTICLE: usize = 96;
