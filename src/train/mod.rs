//! Gear trains: several external spur meshes on shared shafts (`docs/theory.md` section 11).
//!
//! A [`GearTrain`] is built from named [`Body`]s (gears and plain inertias, optionally
//! laterally free on bearings of their own), [`Mesh`]es between two bodies (each with all
//! of a [`GearPair`](crate::GearPair)'s mesh models, its centre-line orientation and its
//! [`MeshPhase`]), [`Shaft`]s joining bodies rigidly or through a torsional
//! [`Segment`], and one drive. It implements [`OdeSystem`](crate::ode::OdeSystem) with the
//! pair's relative coordinates, simulates with the pair's
//! [`Simulation`](crate::Simulation), and returns a [`TrainResponse`] with a pair
//! [`Response`](crate::Response) per mesh, so the pair's analyses apply to any mesh. Its
//! linearisation gives assembled matrices, modes and a Campbell table ([`TrainModes`],
//! [`campbell`]).
//!
//! This layer sits above the pair: it uses the pair's mesh code and the pair knows
//! nothing of it.

mod builder;
mod graph;
mod model;
mod modes;
mod phase;
mod rhs;
mod simulate;
mod spec;
mod system;

pub use builder::GearTrainBuilder;
pub use model::{GearTrain, TrainEvent};
pub use modes::{
    CampbellCrossing, CampbellTable, LinearizedTrain, TrainMode, TrainModes, campbell,
};
pub use phase::{MeshOnGear, relative_phase};
pub use simulate::{BodyColumns, TrainResponse};
pub use spec::{Body, Mesh, MeshPhase, Segment, Shaft};
