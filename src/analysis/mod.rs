//! Post-processing of simulated responses: spectra, rattle metrics, the closed-form rattle
//! threshold, parameter sweeps.
//!
//! The rattle metrics and the Poincaré sections read a [`GearPair`](crate::GearPair)'s
//! output; the other functions take plain sample slices, parameters and closures, so they
//! serve any simulation.
//!
//! | item | what it does |
//! |---|---|
//! | [`Spectrum`], [`SpectrumAnalyzer`], [`Window`] | one-sided amplitude spectrum of a uniformly sampled real signal, band amplitudes and energies, peaks |
//! | [`RattleMetrics`], [`RattleAccumulator`], [`impact_mass`] | impacts per flank and per cycle, impact velocities and energies, single-sided sequences, contact-time fractions, rattle index, force RMS; from a stored response or streamed |
//! | [`rattle_threshold`] | the excitation amplitude above which the drive flank unloads (rattle onset) |
//! | [`sweep`], [`Parallelism`] | run a closure over a list of parameter points, sequentially or on a local thread pool |
//! | [`Grid`], [`linspace`], [`logspace`] | cartesian parameter grids |
//! | [`poincare_times`] | once-per-period sample times for Poincaré sections and bifurcation diagrams |
//! | [`poincare_section`], [`poincare_samples`], [`MAX_SECTION_DURATION`] | a gear pair's DTE (or whole sample) once per excitation period after a transient, streamed; the longest run they start |
//! | [`rattle_metrics`], [`sweep_grid`] | a pair's rattle metrics without keeping its samples; a closure over every point of a [`Grid`] |
//!
//! # Examples
//!
//! The spectrum of a sine of amplitude 0.5 at 50 Hz on top of an offset of 2, sampled at
//! 1 kHz for one second (so 50 Hz falls on a bin):
//!
//! ```
//! use geardyn::analysis::{SpectrumAnalyzer, Window};
//!
//! # fn main() -> geardyn::Result<()> {
//! let fs = 1000.0;
//! let signal: Vec<f64> = (0..1000)
//!     .map(|n| 2.0 + 0.5 * (2.0 * std::f64::consts::PI * 50.0 * n as f64 / fs).sin())
//!     .collect();
//! let spectrum = SpectrumAnalyzer::new()
//!     .window(Window::Hann)
//!     .detrend(true)
//!     .analyze(&signal, fs)?;
//! assert!((spectrum.amplitude_at(50.0)? - 0.5).abs() < 1e-9);
//! let peak = spectrum.peaks(1, 0.0)?[0];
//! assert!((peak.frequency - 50.0).abs() < 1e-6);
//! # Ok(())
//! # }
//! ```

mod grid;
mod metrics;
mod pair_sweep;
mod rattle;
mod spectrum;
mod sweep;
mod window;

pub use grid::{Grid, linspace, logspace, poincare_times};
pub use metrics::{RattleAccumulator, RattleMetrics, impact_mass};
pub use pair_sweep::{
    MAX_SECTION_DURATION, poincare_samples, poincare_section, rattle_metrics, sweep_grid,
};
pub use rattle::rattle_threshold;
pub use spectrum::{Peak, Spectrum, SpectrumAnalyzer, amplitude_spectrum};
pub use sweep::{Parallelism, sweep};
pub use window::Window;
