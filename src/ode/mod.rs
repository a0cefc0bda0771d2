//! The ODE layer: a generic [`OdeSystem`] trait and Runge-Kutta integrators with dense
//! output, stop times and event location. Nothing here knows about gears.
//!
//! - [`OdeSystem`]: dimension, in-place right-hand side, optional event functions with a
//!   crossing [`Direction`], optional known discontinuity (stop) times; generic over the
//!   scalar (`num_traits::Float`, `f64` by default).
//! - [`Method`]: classical RK4 at a fixed step, Dormand-Prince 5(4) (`DOPRI5`, MATLAB's
//!   `ode45`) and 8(5,3) (`DOP853`), ports of Hairer's codes. The methods are data (a
//!   tableau each) run by one engine. And Kennedy & Carpenter's additive (IMEX) method
//!   ARK4(3)6L\[2\]SA (`Ark43`), implicit in a constant linear part the system may declare
//!   ([`OdeSystem::linear_part`]) and explicit in the rest.
//! - [`Solver`]: the settings, validated once per solve, and the entry points
//!   ([`solve`](Solver::solve), [`solve_at`](Solver::solve_at)). The loop lands on stop
//!   times, locates events on the dense output (all of them, or those an
//!   [`event_mask`](Solver::event_mask) leaves) and cuts steps there, counts the work in
//!   [`Stats`] and reports to an [`Observer`]; a solve returns a [`Solution`] and why it
//!   ended ([`Termination`]); failures are [`IntegrationError`](crate::IntegrationError)s.
//!
//! One driver runs the loop for every method. Inside it the step-size controller (Hairer's
//! PI control), the event tracking and the stop times are parts of their own, and the
//! method is seen through a small interface (attempt a step, finish an accepted one, build
//! its dense output, estimate a first step), so that another family of one-step methods
//! shares the loop, the dense output, stop times, events, observer and statistics.
//!
//! A solve allocates its buffers once; the step loop allocates nothing and calls the
//! system without dynamic dispatch.
//!
//! # Examples
//!
//! A ball dropped from 1 m, bouncing with restitution 0.8: the event `g = height` falling
//! through zero reverses and damps the velocity.
//!
//! ```
//! use geardyn::ode::{Direction, Event, EventAction, Method, Observer, OdeSystem, Solver};
//!
//! struct Ball {
//!     gravity: f64, // [m/s^2]
//! }
//!
//! impl OdeSystem for Ball {
//!     fn dim(&self) -> usize {
//!         2 // height [m], velocity [m/s]
//!     }
//!     fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
//!         dydt[0] = y[1];
//!         dydt[1] = -self.gravity;
//!     }
//!     fn event_count(&self) -> usize {
//!         1
//!     }
//!     fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
//!         g[0] = y[0];
//!     }
//!     fn event_direction(&self, _index: usize) -> Direction {
//!         Direction::Falling
//!     }
//! }
//!
//! struct Bounce {
//!     restitution: f64,
//!     impacts: Vec<f64>,
//! }
//!
//! impl Observer for Bounce {
//!     fn needs_dense(&self, _t_prev: f64, _t: f64) -> bool {
//!         false
//!     }
//!     fn on_event(&mut self, event: &Event, y: &mut [f64]) -> EventAction {
//!         self.impacts.push(event.t);
//!         y[1] = -self.restitution * y[1];
//!         EventAction::Reset
//!     }
//! }
//!
//! let ball = Ball { gravity: 9.81 };
//! let mut bounce = Bounce { restitution: 0.8, impacts: Vec::new() };
//! let solution = Solver::new(Method::Dopri5)
//!     .rtol(1e-10)
//!     .atol(1e-12)
//!     .solve(&ball, 0.0, &[1.0, 0.0], 2.0, &mut bounce)?;
//!
//! let t1 = (2.0 * 1.0 / 9.81f64).sqrt();
//! assert!((bounce.impacts[0] - t1).abs() < 1e-10);
//! let t2 = t1 + 2.0 * 0.8 * (2.0 * 9.81 * 1.0f64).sqrt() / 9.81;
//! assert!((bounce.impacts[1] - t2).abs() < 1e-10);
//! assert_eq!(solution.stats.events, bounce.impacts.len());
//! # Ok::<(), geardyn::IntegrationError>(())
//! ```
//!
//! # References
//!
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I.
//! Nonstiff Problems*, 2nd ed., Springer 1993 (codes `DOPRI5` and `DOP853`).
//! J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput.
//! Appl. Math. 6 (1980) 19-26. L. F. Shampine, "Some practical Runge-Kutta formulas",
//! Math. Comp. 46 (1986) 135-150 (DOPRI5's dense output). C. A. Kennedy, M. H. Carpenter,
//! "Additive Runge-Kutta schemes for convection-diffusion-reaction equations", Appl. Numer.
//! Math. 44 (2003) 139-181 (ARK4(3)6L\[2\]SA).

mod ark;
mod controller;
mod driver;
mod engine;
mod events;
mod illinois;
mod linear;
mod observer;
mod solution;
mod solver;
mod stepper;
mod stops;
mod system;
mod tableau;

pub use observer::{Control, Event, EventAction, Observer, Sampler, Step};
pub use solution::{Sampled, Solution, Stats, Termination};
pub use solver::{Method, Solver};
pub use system::{Direction, OdeSystem};
