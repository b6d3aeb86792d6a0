//! # mps-core
//!
//! A `no_std`, heap-free implementation of the Moving Particle Semi-implicit
//! (MPS) method of Koshizuka & Oka (1996) as applied by Lee, Park, Jung, Ryu &
//! Kim, *Numerical Simulation for Fluid Impact Loads by Flat Plate with
//! Incident Angles* (J. Soc. Naval Arch. Korea, 2008). Equation numbers in
//! these docs are the paper's.
//!
//! All storage is fixed at compile time by a const-generic capacity: a
//! [`Solver<N, M>`] holds at most `N` particles and `M` pressure-matrix
//! slots (a row of `k` off-diagonal entries takes `k + 2`, see `ppe::Csr`).
//! Every fallible operation returns [`Error`]; the public API never panics
//! on bad input (a seeded test, `core/tests/api_fuzz.rs`, calls it with
//! random and extreme values in debug and release builds). The numerical
//! building blocks (`grid`, `operators`, `ppe`, `coarse`) index the slices
//! the solver gives them without checks; they are crate-private, public
//! only with the `internals` feature (for the core's own tests).
//!
//! ```
//! use mps_core::{Config, Kind, Solver};
//! // A small solver: 256 particles, 256 * 56 matrix slots.
//! let mut s: Box<Solver<256, { 256 * 56 }>> = Box::new(Solver::new());
//! let mut cfg = Config::default();
//! cfg.kernel.l0 = 0.01;
//! cfg.domain = mps_core::Domain { xmin: -0.05, ymin: -0.05, xmax: 0.15, ymax: 0.15 };
//! s.reset(cfg).unwrap();
//! s.add_rect(Kind::Fluid, 0.0, 0.0, 4, 4).unwrap();
//! let report = s.step().unwrap();
//! assert!(report.dt > 0.0);
//! ```
//!
//! Module map (one module per physical concept; `grid`, `operators`, `ppe`
//! and `coarse` behind `internals`):
//! - [`kernel`]: weight function (3), lattice constants `n0` (5) and `lambda` (7);
//! - [`scalar`]: the small numeric trait that lets the kernel and number
//!   density run in fixed point;
//! - `grid`: grid-bucket neighbour search;
//! - `operators`: number density (5), gradient (4), Laplacian (6);
//! - `ppe`: pressure Poisson equation (9) assembly and the Jacobi and
//!   preconditioned-CG solvers;
//! - `coarse`: the two-level (coarse-grid) preconditioner of the PPE;
//! - [`rigid`]: rigid bodies (13)-(18), rectangles and symmetric wedges;
//! - [`gauge`]: pressure gauges on bodies;
//! - [`solver`]: the world object that owns the semi-implicit step (8)-(12);
//! - [`cases`]: builders for the paper's two cases (and the dam break, still
//!   water and the wedge-entry benchmark);
//! - [`energy`]: the energy budget (state energies and work terms);
//! - [`digest`]: a 64-bit state digest for regression tests;
//! - [`config`]: every parameter of a run, in the groups of a case file
//!   (with the `serde` feature, read straight from one).
//!
//! **Where things are.** The step: `Solver::step` (`solver/mod.rs`), a
//! list of the paper's phases, each in its own file of `solver/`. A new
//! parameter: its field, its line in its group's `DEFAULT`, zero placeholder
//! and `check` (which names it by its case-file key, a [`ConfigKey`]), all
//! beside the group in `config/mod.rs` (`config/choices.rs` for collision,
//! shifting and the domain), and its use where the physics is; a case file
//! that leaves it out takes the default. A new case: its builder in [`cases`]; the harness's case files
//! and checks are described in its own crate docs.
//!
//! # Formulation choices (stated plainly)
//!
//! The default scheme (`Config::default()`, every case file) keeps the paper's
//! radii (2.1 / 4.0 `l0`), kernel (3), prediction (8) and rigid bodies
//! (13)-(18), and replaces its pressure step (4), (9), (10), which creates
//! energy at an impact (see `docs/impact-physics.md` for the diagnosis and the
//! ablation):
//!
//! - **Gradient: pairwise-antisymmetric**, `(d/n0) sum (P_i + P_j) r_ij w/r^2`
//!   (`GradientForm::Pairwise`): the pair forces cancel (momentum, angular
//!   momentum), and the gradient is minus the adjoint of the divergence below.
//!   Koshizuka & Oka's stabilised form and the printed (4) are options. The
//!   CMPS form of Khayyer & Gotoh (2008) was measured and not adopted: as
//!   published it gives no gradient for a linear field on a lattice.
//! - **Source: velocity divergence with a relaxed density term**
//!   (`Source::Divergence`, after Tanaka & Masunaga 2010 and Kondo & Koshizuka
//!   2011): the projection makes `<div u^{n+1}> = (n* - n0)/(kappa n0 T)`,
//!   `kappa` the number density's response to a strain on the initial lattice
//!   (1.417 at 2.1 `l0`), `T = 0.01 s` the relaxation time of density errors.
//! - **Operator: blended discrete projection** (`PpeOperator::Projection`):
//!   `(1 - e) D M^-1 D^T + e L`, `D` the divergence, `M` the densities, `L` the
//!   Laplacian (6) at 4.0 `l0`, `e = 0.5`. For `e <= 1/2` a correction can only
//!   remove kinetic energy, for any particle arrangement (proof in
//!   `mps_core::ppe::Projection`); `L` holds the checkerboard modes that `D^T`
//!   does not see (`e = 0` blows up).
//! - **Walls**: every tank layer is a wall particle and a PPE unknown (no
//!   dummies), never a free-surface particle. Free bodies and forced plates
//!   enter the divergence with their own velocity.
//! - **Start lattice**: the case files keep the paper's square lattice, which
//!   rearranges once (still water: 14 % of `sqrt(gh)`); `cases::TriangularPool`
//!   is the stable one (8.1 %, the still-water test; plate: `docs/impact-physics.md`).
//! - **Time step**: (20) with `C = 0.2`, and `C_b = 0.05` on the bodies' own
//!   speed while a body is within the Laplacian radius of the water: the
//!   contact is resolved over ~20 steps per spacing.
//! - **No collision model** and no viscosity are needed (both remain options).
//!   Compressibility `alpha = 4.5e-10 1/Pa` as a rate; negative pressures clamped.
//! - **Loads**: the printed Cp of a plate gauge is the peak reading of a
//!   pressure transducer with a 5 mm face and a 0.1 ms time constant on the
//!   plate's bottom, over `0.5 rho U^2` ([`gauge`]; case-file keys
//!   `sensor_face_m`, `sensor_time_constant_s`); it is compared with the
//!   linear (Wagner-type) theory of the same plate entering the same tank
//!   lower edge first, read through the same face and filter (the harness's
//!   `analysis::wagner_plate`), not with the point peak of a symmetric wedge,
//!   which is microns wide. The raw one-particle peak is printed beside it.
//! - **The paper's formulation as printed** is `Config::printed()` (gradient
//!   (4), source (9) with relaxation 1, no compressibility, Laplacian operator).
//!   At the paper's radii still water blows up (1e9 m/s within 0.1 s): relaxation
//!   1 times `kappa` = 1.417 exceeds the 4/3 that the density-only source
//!   tolerates. `Config::legacy()`, this project's earlier stabilised scheme,
//!   runs but creates energy at impact (Cp 9619 at 0 deg).
//! - **Solver**: f32 CG to a relative residual of 1e-5; the case files use the
//!   two-level preconditioner `pcg_coarse` (diagonal + a Galerkin coarse level
//!   on 2 x 2-cell aggregates, `mps_core::coarse`, its entries summed from
//!   the operator's own: 16.5 iterations a step on the plate instead of
//!   about 130); `Config::default()` keeps the diagonal one,
//!   which also runs matrix-free. Measurements: `docs/performance.md`.
//!   **Energy budget**: `Solver::energy` (f64 sums), written by the harness.
#![no_std]
// Unsafe code is refused everywhere but in `par::pool` (the `parallel`
// feature's persistent worker, std only), where it is allowed and argued.
#![deny(unsafe_code)]
#![warn(missing_docs)]
// `!(a < b)` is used on purpose: it is also true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops are deliberate: they fix the summation order.
#![allow(clippy::needless_range_loop)]

// The `parallel` feature's second thread (see `par`), and the unit tests.
#[cfg(any(test, feature = "parallel"))]
extern crate std;

pub mod capacity;
pub mod cases;
pub mod config;
pub mod contact;
pub mod digest;
pub mod energy;
pub mod error;
pub mod gauge;
pub mod kernel;
pub mod math;
pub mod particles;
pub mod rigid;
pub mod scalar;
pub mod solver;

// The numerical building blocks work on slices the solver sizes itself; a
// check of every length and index on their hot paths would cost, so they
// are crate-private. The `internals` feature makes them public for the
// core's own tests and benchmarks, outside the no-panic promise of the
// public API.
#[cfg(feature = "internals")]
pub mod coarse;
#[cfg(not(feature = "internals"))]
pub(crate) mod coarse;
#[cfg(feature = "internals")]
pub mod grid;
#[cfg(not(feature = "internals"))]
pub(crate) mod grid;
#[cfg(feature = "internals")]
pub mod operators;
#[cfg(not(feature = "internals"))]
pub(crate) mod operators;
#[cfg(feature = "internals")]
pub mod par;
#[cfg(not(feature = "internals"))]
pub(crate) mod par;
#[cfg(feature = "internals")]
pub mod ppe;
#[cfg(not(feature = "internals"))]
pub(crate) mod ppe;

pub use config::{Config, Domain, GradientForm, LinearSolverKind, Source, SurfaceTest};
pub use energy::Energy;
pub use error::{ConfigKey, Error, Field, Param};
pub use particles::Kind;
pub use rigid::{BodySpec, Motion, Shape};
pub use solver::{Phase, Solver, StepReport};

/// Whether this build splits the PPE products over two threads (the
/// `parallel` feature, std only; the same results bit for bit).
pub const PARALLEL: bool = cfg!(feature = "parallel");

pub use capacity::{
    BLOCK_PARTICLES, ENTRIES_PER_PARTICLE, MAX_BODIES, MAX_GAUGES, PLATE_PARTICLES,
};

/// Solver sized for the block drop (3308 particles).
///
/// A matrix capacity `M = 0` selects the matrix-free PPE (see
/// `ppe::MatrixFree`): [`BlockSolverLean`] and [`PlateSolverLean`].
pub type BlockSolver = Solver<BLOCK_PARTICLES, { BLOCK_PARTICLES * ENTRIES_PER_PARTICLE }>;
/// Solver sized for the plate entry (11532 particles).
pub type PlateSolver = Solver<PLATE_PARTICLES, { PLATE_PARTICLES * ENTRIES_PER_PARTICLE }>;
/// Block-drop solver with the matrix-free PPE (smallest RAM).
pub type BlockSolverLean = Solver<BLOCK_PARTICLES, 0>;
/// Plate solver with the matrix-free PPE (smallest RAM).
pub type PlateSolverLean = Solver<PLATE_PARTICLES, 0>;
