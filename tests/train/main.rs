//! Gear trains: the reduction to the pair, energy, symmetry of identical idlers, meshing
//! phase, open meshes, bad input, and the linear analysis.

mod bad_input;
mod coast_down;
mod common;
mod energy;
mod imex;
mod modes;
mod phase;
mod random;
mod reduction;
#[cfg(feature = "serde")]
mod scenario;
mod symmetry;
