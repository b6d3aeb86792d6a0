//! The names a case file gives the core's choices (operator, surface test, lattice, solver, gradient, source).

use super::*;

/// PPE operator names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OperatorName {
    /// The Laplacian model (6).
    Laplacian,
    /// The blended discrete projection.
    Projection,
}

/// Free-surface test names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceName {
    /// Eq. (19) alone.
    NumberDensity,
    /// Eq. (19) confirmed by the neighbour-distribution test.
    Distribution,
    /// Eq. (19) confirmed by an empty quarter-plane around the particle.
    Enclosure,
}

/// Start lattice names (`[fluid] lattice` of a block file).
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LatticeName {
    /// `(i l0, j l0)`.
    Square,
    /// The core's `TriangularPool`.
    Triangular,
}

/// PPE linear solver names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SolverName {
    /// Preconditioned conjugate gradients.
    Pcg,
    /// Jacobi iteration.
    Jacobi,
    /// Conjugate gradients with a symmetric Gauss-Seidel preconditioner.
    #[serde(rename = "pcg_sgs")]
    PcgSgs,
    /// Conjugate gradients with the two-level (coarse-grid) preconditioner.
    #[serde(rename = "pcg_coarse")]
    PcgCoarse,
}

/// Gradient form names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum GradientName {
    /// Koshizuka & Oka's stabilised form.
    Stabilised,
    /// Eq. (4) as printed.
    Printed,
    /// The pairwise-antisymmetric form `(P_i + P_j)`.
    Pairwise,
}

/// PPE source names.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SourceName {
    /// Eq. (9) as printed.
    Density,
    /// Tanaka & Masunaga's mixed source.
    Mixed,
    /// Velocity divergence with a calibrated density term.
    Divergence,
}
