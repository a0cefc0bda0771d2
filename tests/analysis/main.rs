//! Post-processing: spectra, rattle metrics, sweeps and grids, Poincaré sections, and the
//! inputs they must reject.

mod hostile;
mod inputs;
mod rattle;
mod shard;
mod spectrum;
mod sweep;
mod sweep_pair;
