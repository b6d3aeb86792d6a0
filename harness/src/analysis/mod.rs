//! What is computed from runs: the reference values (Wagner's Cp, the
//! paper's Table 2, Martin & Moyce's front), the plate's Cp, its force
//! impulse in linear potential flow and its mirror symmetry, the trend
//! over angles, the convergence studies, and the sweep's rows.

pub mod converge;
pub mod cp;
pub mod dam_break;
pub mod impulse;
pub mod plate_run;
pub mod reference;
pub mod sweep;
pub mod symmetry;
pub mod trend;
pub mod wagner_plate;
pub mod wedge;
