//! What the driver reports while it integrates: accepted steps and events.

use super::engine::dense_eval;
use super::system::Direction;
use num_traits::Float;

/// Whether the integration goes on after an observer callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Continue integrating.
    Continue,
    /// Stop: [`Solver::solve`](super::Solver::solve) returns the state at the end of the step.
    Stop,
}

/// What to do after an event callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventAction {
    /// Continue from the event with the state unchanged (if the callback changed the state
    /// anyway, the driver treats it as [`Reset`](EventAction::Reset)).
    Continue,
    /// Stop: the solve returns the state at the event (as left by the callback).
    Stop,
    /// The callback changed the state: restart the method from it at the event time.
    Reset,
}

/// A located event.
///
/// The struct is `#[non_exhaustive]`; [`Event::new`] builds one (to test an observer, say).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Event<T = f64> {
    /// Index of the event function that crossed zero.
    pub index: usize,
    /// Time of the crossing \[s\] (the unit of `t` in the system).
    pub t: T,
    /// Actual direction of the crossing: [`Direction::Rising`] or [`Direction::Falling`].
    pub direction: Direction,
}

impl<T> Event<T> {
    /// The crossing of event function `index` at time `t` \[s\] in `direction`.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::ode::{Direction, Event};
    ///
    /// let event = Event::new(0, 0.5, Direction::Falling);
    /// assert_eq!((event.index, event.t), (0, 0.5));
    /// ```
    pub fn new(index: usize, t: T, direction: Direction) -> Self {
        Event {
            index,
            t,
            direction,
        }
    }
}

/// An accepted step from `t_prev` to `t`, with its dense output.
///
/// No accepted step straddles a stop time or a located event: a step cut by an event ends
/// exactly at the event time.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a, T = f64> {
    pub(crate) t_prev: T,
    pub(crate) t: T,
    pub(crate) h: T,
    pub(crate) y_prev: &'a [T],
    pub(crate) y: &'a [T],
    pub(crate) cont: Option<&'a [T]>,
    pub(crate) n_cont: usize,
}

impl<T: Float> Step<'_, T> {
    /// Start of the step.
    pub fn t_prev(&self) -> T {
        self.t_prev
    }

    /// End of the step.
    pub fn t(&self) -> T {
        self.t
    }

    /// State at [`t_prev`](Step::t_prev).
    pub fn y_prev(&self) -> &[T] {
        self.y_prev
    }

    /// State at [`t`](Step::t).
    pub fn y(&self) -> &[T] {
        self.y
    }

    /// Whether the dense output was built for this step (it is unless
    /// [`Observer::needs_dense`] returned `false`).
    pub fn has_dense(&self) -> bool {
        self.cont.is_some()
    }

    /// Writes the dense-output state at `t` into `out`. The interpolant is valid on
    /// `[t_prev, t]` (outside it extrapolates); at the ends it returns the step's states.
    /// Its order is 3 for RK4 (cubic Hermite), 4 for DOPRI5 and Ark43 (Ark43's stiff
    /// components, `h |L_ii| > 1`, keep the cubic Hermite interpolant) and 7 for DOP853.
    ///
    /// # Panics
    ///
    /// If `out.len()` differs from the dimension, or if the dense output was not built
    /// because [`Observer::needs_dense`] returned `false` for this step.
    pub fn dense(&self, t: T, out: &mut [T]) {
        assert_eq!(
            out.len(),
            self.y.len(),
            "dense output buffer has the wrong length"
        );
        if t == self.t {
            out.copy_from_slice(self.y);
            return;
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.dense_component(i, t);
        }
    }

    /// Component `i` of the dense-output state at `t` (see [`dense`](Step::dense)).
    ///
    /// # Panics
    ///
    /// If `i` is out of range, or if the dense output was not built for this step.
    pub fn dense_component(&self, i: usize, t: T) -> T {
        let cont = self
            .cont
            .expect("dense output not built: Observer::needs_dense returned false");
        if t == self.t {
            return self.y[i];
        }
        dense_eval(cont, self.y.len(), self.n_cont, self.t_prev, self.h, i, t)
    }
}

/// Receives accepted steps and events while [`Solver::solve`](super::Solver::solve) runs.
///
/// All methods have defaults that do nothing; `()` is the observer that watches nothing.
///
/// # Examples
///
/// Count the steps and stop at the first event:
///
/// ```
/// use geardyn::ode::{Control, Event, EventAction, Observer, Step};
///
/// #[derive(Default)]
/// struct Counter {
///     steps: usize,
/// }
///
/// impl Observer for Counter {
///     fn needs_dense(&self, _t_prev: f64, _t: f64) -> bool {
///         false // no interpolation wanted: saves DOP853 three evaluations a step, Ark43 one
///     }
///     fn on_step(&mut self, _step: &Step<'_>) -> Control {
///         self.steps += 1;
///         Control::Continue
///     }
///     fn on_event(&mut self, _event: &Event, _y: &mut [f64]) -> EventAction {
///         EventAction::Stop
///     }
/// }
/// ```
pub trait Observer<T = f64> {
    /// Whether [`on_step`](Observer::on_step) will use the dense output of the step from
    /// `t_prev` to `t`. Default `true`; returning `false` saves DOP853 three right-hand-side
    /// evaluations on that step and Ark43 one (DOPRI5 and RK4 build it at no evaluation
    /// cost).
    fn needs_dense(&self, _t_prev: T, _t: T) -> bool {
        true
    }

    /// Called after every accepted step.
    fn on_step(&mut self, _step: &Step<'_, T>) -> Control {
        Control::Continue
    }

    /// Called at every located event, with the state at the event time, which the callback
    /// may change (then return [`EventAction::Reset`]).
    fn on_event(&mut self, _event: &Event<T>, _y: &mut [T]) -> EventAction {
        EventAction::Continue
    }
}

impl<T> Observer<T> for () {
    fn needs_dense(&self, _t_prev: T, _t: T) -> bool {
        false
    }
}

impl<T, O: Observer<T> + ?Sized> Observer<T> for &mut O {
    fn needs_dense(&self, t_prev: T, t: T) -> bool {
        (**self).needs_dense(t_prev, t)
    }
    fn on_step(&mut self, step: &Step<'_, T>) -> Control {
        (**self).on_step(step)
    }
    fn on_event(&mut self, event: &Event<T>, y: &mut [T]) -> EventAction {
        (**self).on_event(event, y)
    }
}

/// An observer that samples the solution at given times from the dense output.
///
/// # Examples
///
/// ```
/// use geardyn::ode::{Method, OdeSystem, Sampler, Solver};
///
/// struct Decay;
/// impl OdeSystem for Decay {
///     fn dim(&self) -> usize { 1 }
///     fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) { dydt[0] = -y[0]; }
/// }
///
/// let mut sampler = Sampler::new(vec![0.5, 1.0, 1.5]);
/// Solver::new(Method::Dopri5).rtol(1e-10).atol(1e-12)
///     .solve(&Decay, 0.0, &[1.0], 2.0, &mut sampler)?;
/// assert_eq!(sampler.times().len(), 3);
/// assert!((sampler.states()[1][0] - (-1.0f64).exp()).abs() < 1e-9);
/// # Ok::<(), geardyn::IntegrationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler<T = f64> {
    wanted: Vec<T>,
    next: usize,
    t: Vec<T>,
    y: Vec<Vec<T>>,
}

impl<T: Float> Sampler<T> {
    /// Samples at `times`, which should be sorted ascending. Entries that are not finite,
    /// or below an earlier entry, are dropped here; times before the start of the
    /// integration are skipped when it starts (the dense output is never extrapolated).
    pub fn new(mut times: Vec<T>) -> Self {
        let mut last = T::neg_infinity();
        times.retain(|&t| {
            let keep = t.is_finite() && t >= last;
            if keep {
                last = t;
            }
            keep
        });
        let cap = times.len();
        Sampler {
            wanted: times,
            next: 0,
            t: Vec::with_capacity(cap),
            y: Vec::with_capacity(cap),
        }
    }

    /// Times sampled so far.
    pub fn times(&self) -> &[T] {
        &self.t
    }

    /// States at [`times`](Sampler::times).
    pub fn states(&self) -> &[Vec<T>] {
        &self.y
    }

    /// The sampled times and states.
    pub fn into_parts(self) -> (Vec<T>, Vec<Vec<T>>) {
        (self.t, self.y)
    }

    /// Records every pending time `<= t` with the state `y` (used when no step is taken).
    pub(crate) fn fill_until(&mut self, t: T, y: &[T]) {
        while self.next < self.wanted.len() && self.wanted[self.next] <= t {
            self.t.push(self.wanted[self.next]);
            self.y.push(y.to_vec());
            self.next += 1;
        }
    }
}

impl<T: Float> Observer<T> for Sampler<T> {
    fn needs_dense(&self, _t_prev: T, t: T) -> bool {
        self.next < self.wanted.len() && self.wanted[self.next] <= t
    }

    fn on_step(&mut self, step: &Step<'_, T>) -> Control {
        while self.next < self.wanted.len() && self.wanted[self.next] < step.t_prev() {
            self.next += 1;
        }
        while self.next < self.wanted.len() && self.wanted[self.next] <= step.t() {
            let tau = self.wanted[self.next];
            let mut y = vec![T::zero(); step.y().len()];
            step.dense(tau, &mut y);
            self.t.push(tau);
            self.y.push(y);
            self.next += 1;
        }
        Control::Continue
    }
}
