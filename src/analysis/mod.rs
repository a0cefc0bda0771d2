//! Analysis of a gear pair's response: rattle metrics and Poincaré sections.
//!
//! These read a [`GearPair`](crate::GearPair)'s output (its impacts, contact states and
//! forces) or run the pair themselves; the generic tools they build on, spectra and
//! sweeps, are in [`signal`](crate::signal) and [`sweep`](crate::sweep). The closed-form
//! rattle threshold is the pair's physics: [`GearPair::rattle_threshold`](crate::GearPair::rattle_threshold).
//!
//! | item | what it does |
//! |---|---|
//! | [`RattleMetrics`], [`RattleAccumulator`], [`impact_mass`] | impacts per flank and per cycle, impact velocities and energies, single-sided sequences, contact-time fractions, rattle index, force RMS; from a stored response or streamed |
//! | [`rattle_metrics`] | a pair's rattle metrics without keeping its samples |
//! | [`loaded_transmission_error`], [`LoadedTe`], [`relieved_mesh`] | quasi-static loaded transmission error over a mesh cycle, with tip relief |
//! | [`poincare_section`], [`poincare_samples`], [`MAX_SECTION_DURATION`] | a gear pair's DTE (or whole sample) once per excitation period after a transient, streamed; the longest run they start |

mod metrics;
mod poincare;
mod static_te;

pub use metrics::{RattleAccumulator, RattleMetrics, impact_mass};
pub use poincare::{MAX_SECTION_DURATION, poincare_samples, poincare_section, rattle_metrics};
pub use static_te::{LoadedTe, loaded_transmission_error, relieved_mesh};
