//! Parameter sweeps: cartesian grids of named axes, evenly spaced values, and a runner
//! that maps a closure over the points sequentially or on a local thread pool (feature
//! `rayon`), in point order and reproducibly. Nothing here knows about gears; the closure
//! builds and runs whatever model the point describes.
//!
//! | item | what it does |
//! |---|---|
//! | [`Grid`], [`linspace`], [`logspace`] | cartesian parameter grids and their axes |
//! | [`poincare_times`] | once-per-period sample times for Poincaré sections and bifurcation diagrams |
//! | [`sweep`], [`sweep_grid`], [`Parallelism`] | a closure over a list of points or over every point of a [`Grid`] |
//! | [`Shard`], [`merge_shards`] | one job's share of a sweep in a job array, and the merge of the shards' rows |

mod grid;
mod run;
mod shard;

pub use grid::{Grid, MAX_POINCARE_TIMES, linspace, logspace, poincare_times};
pub use run::{Parallelism, sweep, sweep_grid};
pub use shard::{Shard, merge_shards};
