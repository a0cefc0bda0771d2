//! Numerical kernels shared by the physics layers, with no physics in them: periodic
//! reduction and tables over one period, and the fast elementary functions of the
//! right-hand side's hot path. Crate-internal; the layers above import from here.

mod eigen;
pub(crate) mod fastmath;
mod periodic;
mod quadrature;

pub(crate) use eigen::{EIGEN_ITERATIONS, diagonal_mass_modes};
pub(crate) use periodic::{PeriodicTable, cycle_phase, cycle_phase_inv};
pub(crate) use quadrature::Quadrature;
