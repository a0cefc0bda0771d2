//! The ODE layer through its public API: the conformance harness run against every
//! integrator, event location, stop times, Hairer's reference problems and the limits of
//! floating point. Nothing here knows about gears.

mod conformance;
mod edge_cases;
mod events;
mod hostile;
mod imex;
mod reference;
mod stop_times;
mod support;
