//! The gear pair: the physics layers composed into the 6-DOF model of MODEL.md sections
//! 3-7, its simulation and its output.

mod builder;
mod drive;
mod kinds;
mod model;
mod response;
mod simulate;

pub use builder::{GearPairBuilder, StiffnessChoice};
pub use drive::{PinionDrive, PrescribedMotion, TorqueFn};
pub use model::{Coordinates, Energy, GearPair, MeshForce, coord, state};
pub use response::{CSV_HEADER, ContactState, Impact, Response, Sample};
pub use simulate::{MAX_SAMPLES, ResponseObserver, RunSummary, Simulation};
