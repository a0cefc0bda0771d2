//! The gear pair: the physics layers composed into the 6-DOF model of `docs/theory.md`
//! sections 3-7, its simulation and its output.
//!
//! The main types are re-exported at the crate root ([`GearPair`], [`Simulation`],
//! [`Response`], ...); this module also holds the index constants of the coordinates
//! ([`coord`]) and of the integrated state ([`state`]), the output's CSV layout and the
//! closed-form rattle threshold.

mod budget;
mod builder;
mod drive;
mod layout;
mod model;
mod modes;
mod npy;
mod poles;
mod response;
mod simulate;
mod system;
mod threshold;
mod warnings;

pub use builder::GearPairBuilder;
pub use drive::{PinionDrive, PrescribedMotion, TorqueFn};
pub use layout::{Coordinates, Energy, MeshForce, PairEvent, coord, state};
pub use model::GearPair;
pub use modes::{Linearization, LinearizedPair, Mode, Modes};
pub use response::{COLUMN_NAMES, CSV_HEADER, ContactState, Impact, Response, Sample};
pub use simulate::{MAX_SAMPLES, ResponseObserver, RunSummary, Simulation};
pub use threshold::rattle_threshold;
pub use warnings::Warning;
