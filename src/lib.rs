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
//! ## Quick start
//!
//! ```
//! use geardyn::{Flank, GearPair, Simulation};
//!
//! // Table 1 of the paper, idling at 1000 rpm with A = 1000 rad/s^2 at 30 Hz.
//! let pair = GearPair::table1();
//! let response = pair.simulate(&Simulation::new(0.05))?;
//! let eta = pair.half_backlash();
//! assert!(response.dte().iter().any(|&d| d > eta)); // drive-flank contact
//! assert!(response.dte().iter().any(|&d| d < -eta)); // coast-flank contact
//! assert!(response.impacts_on(Flank::Coast).count() > 0);
//! # Ok::<(), geardyn::Error>(())
//! ```
//!
//! ## Layers
//!
//! | layer | what it holds |
//! |---|---|
//! | geometry | [`GearGeometry`], [`Flank`]: radii, contact ratio, `theta_0`, coast phase, contact path, gap gradients, slip Jacobians |
//! | stiffness | [`MeshStiffness`]: [`ConstantStiffness`] (`K_mean`), [`RectangularStiffness`] (time-varying, asymmetric), [`TabulatedStiffness`] |
//! | contact | [`ContactLaw`]: [`DionContact`], [`LinearBacklash`] |
//! | friction | [`CoulombFriction`] and [`LoadSharing`]: [`UniformSharing`], [`LinearRampSharing`], [`TabulatedSharing`] |
//! | [`ode`] | a generic [`ode::OdeSystem`] trait and integrators (RK4, Dormand-Prince 5(4), DOP853), free of gear code |
//! | [`pair`] | [`GearPair`] and its builder, [`PrescribedMotion`], [`Simulation`], [`Response`], the closed-form rattle threshold |
//! | [`train`] | [`GearTrain`]: several meshes on shared shafts, built from the pair's mesh models; its response per mesh and its modes |
//! | [`signal`], [`sweep`] | spectra and windows; parameter grids and sweeps (generic, free of gear code) |
//! | [`analysis`] | a pair's rattle metrics and Poincaré sections |
//! | `scenario` | `Scenario`: the TOML case format (feature `serde`) |
//!
//! A downstream drivetrain model can use the pair's pieces without our integrators:
//! [`GearPair::mesh_force`], [`GearPair::generalized_force`], [`GearPair::mass_matrix`],
//! [`GearPair::energy`].
//!
//! ## Features
//!
//! - `serde`: the `Scenario` TOML format (adds `serde` and `toml`);
//! - `rayon`: parallel sweeps with [`sweep::Parallelism::Threads`].
//!
//! ## Conventions
//!
//! SI units throughout (m, kg, s, N, rad); angles are radians unless a name ends in `_deg`.
//! `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]` ([`pair::coord`]); `y` runs along the drive line of
//! action from the pinion to the gear, `theta_g` is positive in the driven sense. The drive
//! flank closes when the dynamic transmission error `delta_d = R_pb theta_p - R_gb theta_g +
//! y_p - y_g` exceeds half the backlash, the coast flank when its own gap falls below minus
//! half the backlash. Normal forces are signed: positive on the drive flank, negative on the
//! coast flank. See `docs/theory.md`.
#![warn(missing_docs)]
// The house idiom `!(x > 0.0)` rejects NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

// Layers, bottom up: error and numerics; geometry; stiffness, contact, friction; ode (no
// gear code); pair; signal and sweep (no gear code); analysis; scenario. A module imports
// only from the layers below it, by module path.
#[macro_use]
mod macros;
mod error;
mod numerics;

mod contact;
mod friction;
mod geometry;
mod stiffness;

pub mod ode;
pub mod pair;
pub mod train;

pub mod signal;
pub mod sweep;

pub mod analysis;

#[cfg(feature = "serde")]
pub mod scenario;

pub use contact::{ContactLaw, ContactModel, DionContact, LinearBacklash, Tension};
pub use error::{Error, IntegrationError, Result, Value};
pub use friction::{
    CoulombFriction, FlankLoad, LinearRampSharing, LoadSharing, SharingModel, SlidingSign,
    TabulatedSharing, UniformSharing,
};
pub use geometry::{ContactPairs, ContactZone, Flank, GearBlank, GearGeometry, Material};
/// The linear-algebra crate of the matrices in the API ([`GearPair::mass_matrix`],
/// [`pair::LinearizedPair`], [`pair::Mode::shape`]), re-exported so that its version always
/// matches.
pub use nalgebra;
pub use pair::{
    ContactState, Coordinates, Energy, GearPair, GearPairBuilder, Impact, MeshForce, PinionDrive,
    PrescribedMotion, Response, ResponseObserver, RunSummary, Sample, Simulation, TorqueFn,
    Warning,
};
#[cfg(feature = "serde")]
pub use scenario::Scenario;
pub use stiffness::{
    BODY_FIT_ANGLE, BODY_FIT_RATIO, DEFAULT_ZONE_POINTS, ISO_Q_COEFFICIENTS, ISO_STEEL_MODULUS,
    Iso6336Stiffness, MAX_ZONE_POINTS, PairCompliance, PotentialEnergyStiffness, ReliefShape,
    StaticTransmissionError, TipRelief, ToothCompliance, ToothProfile, hertzian_stiffness, q_prime,
};
pub use stiffness::{
    ConstantStiffness, MeshStiffness, RectangularStiffness, StiffnessModel, TabulatedStiffness,
};
pub use train::{GearTrain, GearTrainBuilder, TrainResponse};

/// The README's code, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
