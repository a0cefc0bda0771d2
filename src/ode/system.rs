//! The system trait: what a user supplies.

use num_traits::Float;

/// Direction of a zero crossing of an event function `g`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    /// Either way (only as a filter in [`OdeSystem::event_direction`]).
    Either,
}

impl Direction {
    /// Whether a crossing in direction `actual` passes this filter.
    pub fn accepts(self, actual: Direction) -> bool {
        matches!(
            (self, actual),
            (Direction::Either, _)
                | (Direction::Rising, Direction::Rising)
                | (Direction::Falling, Direction::Falling)
        )
    }
}

/// A system of first-order ordinary differential equations `y' = f(t, y)`, with optional
/// event functions and known discontinuity times.
///
/// Only [`dim`](OdeSystem::dim) and [`rhs`](OdeSystem::rhs) are required. The methods are
/// called from the integrator's inner loop: they must not allocate and cannot fail (write
/// NaN to signal a state where `f` is undefined; the solver reports
/// [`NonFiniteState`](crate::IntegrationError::NonFiniteState); an event function that
/// is NaN is reported as [`NonFiniteEvent`](crate::IntegrationError::NonFiniteEvent)).
///
/// # Examples
///
/// Exponential decay `y' = -y / tau`:
///
/// ```
/// use geardyn::ode::OdeSystem;
///
/// struct Decay {
///     tau: f64, // time constant [s]
/// }
///
/// impl OdeSystem for Decay {
///     fn dim(&self) -> usize {
///         1
///     }
///     fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
///         dydt[0] = -y[0] / self.tau;
///     }
/// }
/// # let d = Decay { tau: 2.0 };
/// # let mut out = [0.0];
/// # d.rhs(0.0, &[1.0], &mut out);
/// # assert_eq!(out[0], -0.5);
/// ```
pub trait OdeSystem<T: Float = f64> {
    /// Number of state components.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt` (both of length [`dim`](OdeSystem::dim)).
    fn rhs(&self, t: T, y: &[T], dydt: &mut [T]);

    /// Number of event functions; `0` (no events) by default.
    fn event_count(&self) -> usize {
        0
    }

    /// Writes the event functions `g_i(t, y)` into `g[0..event_count()]`. An event fires
    /// where a `g_i` crosses zero in its [`event_direction`](OdeSystem::event_direction).
    /// Infinite values count by their sign; NaN is an error
    /// ([`NonFiniteEvent`](crate::IntegrationError::NonFiniteEvent)).
    fn events(&self, _t: T, _y: &[T], _g: &mut [T]) {}

    /// Crossing direction that fires event `index`; [`Direction::Either`] by default.
    fn event_direction(&self, _index: usize) -> Direction {
        Direction::Either
    }

    /// Appends the known discontinuity times of `f` in `(t0, t_end)` to `out`, in any order
    /// (the driver sorts, drops those outside the open span and removes duplicates). The
    /// integrator lands on each exactly and restarts there, never stepping across.
    ///
    /// `limit` is the solver's step budget: every stop time takes a step of its own, so
    /// once `out` holds `limit` times the solve fails with
    /// [`TooManySteps`](crate::IntegrationError::TooManySteps) before its first step, and a
    /// system with very many switches may stop appending there instead of computing them
    /// all.
    fn stop_times(&self, _t0: T, _t_end: T, _limit: usize, _out: &mut Vec<T>) {}

    /// Declares a linear part with constant coefficients, `f(t, y) = L y + N(t, y)`: writes
    /// `L` row by row into `l` (`dim() * dim()` values, all zero on entry; `l[i * dim() + j]`
    /// is `df_i / dy_j`) and returns `true`. By default there is none (`false`).
    ///
    /// [`rhs`](OdeSystem::rhs) still returns the whole `f`; the non-linear rest is taken as
    /// `N = f - L y`, so any `L` gives a consistent split, and a good one holds the stiff
    /// linear terms (stiff springs and dampers), whose step limit it lifts. Only the
    /// additive method [`Method::Ark43`](super::Method::Ark43) uses it (implicitly, through
    /// a factorisation of `I - h gamma L`); the explicit methods ignore it. Called once per
    /// solve; a non-finite entry is refused with
    /// [`InvalidSetting`](crate::IntegrationError::InvalidSetting) naming `linear_part`.
    ///
    /// # Examples
    ///
    /// A stiff damped oscillator `x'' = -k x - c x'`, wholly linear:
    ///
    /// ```
    /// use geardyn::ode::{Method, OdeSystem, Solver};
    ///
    /// struct Damped {
    ///     k: f64, // stiffness per mass [1/s^2]
    ///     c: f64, // damping per mass [1/s]
    /// }
    ///
    /// impl OdeSystem for Damped {
    ///     fn dim(&self) -> usize {
    ///         2
    ///     }
    ///     fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
    ///         dydt[0] = y[1];
    ///         dydt[1] = -self.k * y[0] - self.c * y[1];
    ///     }
    ///     fn linear_part(&self, l: &mut [f64]) -> bool {
    ///         l.copy_from_slice(&[0.0, 1.0, -self.k, -self.c]);
    ///         true
    ///     }
    /// }
    ///
    /// let stiff = Damped { k: 1.0, c: 1e6 };
    /// let solution = Solver::new(Method::Ark43).solve(&stiff, 0.0, &[1.0, 0.0], 1.0, &mut ())?;
    /// // Slow mode exp(-k t / c): the explicit methods would need about 10^6 steps.
    /// assert!(solution.stats.steps < 200);
    /// assert!((solution.y[0] - (-1e-6f64).exp()).abs() < 1e-5);
    /// # Ok::<(), geardyn::IntegrationError>(())
    /// ```
    fn linear_part(&self, _l: &mut [T]) -> bool {
        false
    }
}

impl<T: Float, S: OdeSystem<T> + ?Sized> OdeSystem<T> for &S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, t: T, y: &[T], dydt: &mut [T]) {
        (**self).rhs(t, y, dydt)
    }
    fn event_count(&self) -> usize {
        (**self).event_count()
    }
    fn events(&self, t: T, y: &[T], g: &mut [T]) {
        (**self).events(t, y, g)
    }
    fn event_direction(&self, index: usize) -> Direction {
        (**self).event_direction(index)
    }
    fn stop_times(&self, t0: T, t_end: T, limit: usize, out: &mut Vec<T>) {
        (**self).stop_times(t0, t_end, limit, out)
    }
    fn linear_part(&self, l: &mut [T]) -> bool {
        (**self).linear_part(l)
    }
}
