//! # geardyn — non-linear spur gear-pair dynamics
//!
//! `geardyn` models a lateral-torsional spur gear pair with backlash: gear rattle under
//! idling, tooth impacts on the drive and the coast flank, and a time-varying, asymmetric
//! mesh stiffness whose drive and coast contacts are phase-shifted. It implements the
//! six-degree-of-freedom model of Chen, Shao & Lim (2012) — Dion's smoothed contact
//! force law, Coulomb tooth friction with load sharing, a fluctuating pinion speed — and
//! the numerical machinery to integrate it accurately: Runge-Kutta integrators with dense
//! output, stop times at the stiffness jumps and located contact events.
//!
//! ## Layers
//!
//! | module | what it holds |
//! |---|---|
//! | geometry | involute spur geometry: radii, contact ratio, `theta_0`, coast phase, contact path |
//! | stiffness | [`MeshStiffness`]: constant `K_mean`, rectangular time-varying, tabulated curves |
//! | contact | [`ContactLaw`]: Dion's smoothed backlash law, the piecewise-linear law |
//! | friction | Coulomb friction and [`LoadSharing`] between the tooth pairs in contact |
//! | [`ode`] | a generic [`ode::OdeSystem`] trait and integrators, free of gear code |
//!
//! ## Conventions
//!
//! SI units throughout (m, kg, s, N, rad); angles are radians unless a name ends in `_deg`.
//! The drive flank closes when the dynamic transmission error exceeds half the backlash,
//! the coast flank when it falls below minus half the backlash. See `docs/theory.md`.
#![warn(missing_docs)]
// The house idiom `!(x > 0.0)` rejects NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod error;
pub use error::{Error, IntegrationError, Result};

mod geometry;
pub use geometry::*;

mod stiffness;
pub use stiffness::*;

mod contact;
pub use contact::*;

mod friction;
pub use friction::*;

pub mod analysis;
pub mod ode;

mod pair;
pub use pair::*;

#[cfg(feature = "serde")]
pub mod scenario;
#[cfg(feature = "serde")]
pub use scenario::Scenario;
