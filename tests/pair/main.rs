//! The composed gear pair: physics (energy, symmetry, static limits), the paper's findings,
//! accuracy against a tight reference, and the inputs the builder, the simulation settings
//! and the scenario loader must reject.

mod accuracy;
mod bad_input;
mod from_teeth;
mod hostile;
mod imex;
mod inputs;
mod limits;
mod modes;
#[cfg(feature = "csv")]
mod output;
mod paper_findings;
mod physics;
