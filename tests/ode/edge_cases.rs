//! Edge cases of the ODE layer at the limits of floating point: states and times far from
//! 1, tolerances far below the state's scale, event functions that overflow or are NaN,
//! callbacks that leave a non-finite state, and sample lists that are not sorted.

use geardyn::IntegrationError;
use geardyn::ode::{Event, EventAction, Method, Observer, OdeSystem, Sampler, Solver};

fn adaptive() -> [Method; 3] {
    [Method::Dopri5, Method::Dop853, Method::Ark43]
}

fn all_methods() -> [Method; 4] {
    [
        Method::Dopri5,
        Method::Dop853,
        Method::Rk4 { step: 0.01 },
        Method::Ark43,
    ]
}

/// `y' = 1`.
struct Ramp;
impl OdeSystem for Ramp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], f: &mut [f64]) {
        f[0] = 1.0;
    }
}

/// `y'' = -y`.
struct Oscillator;
impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -y[0];
    }
}

#[test]
fn states_of_any_magnitude_integrate() {
    // DOP853's error norm divides by a combination of its two estimates; for a state of
    // 1e150 with an exact step that combination is subnormal.
    for y0 in [1e-150, 1.0, 1e140, 1e150, 1e200, 1e300] {
        for method in all_methods() {
            let sol = Solver::new(method)
                .solve(&Ramp, 0.0, &[y0], 1.0, &mut ())
                .unwrap_or_else(|e| panic!("{method:?}, y0 = {y0:e}: {e}"));
            let exact = y0 + 1.0;
            assert!(
                (sol.y[0] - exact).abs() <= 1e-12 * exact,
                "{method:?}, y0 = {y0:e}: {} against {exact}",
                sol.y[0]
            );
        }
    }
}

#[test]
fn spans_far_from_zero_integrate() {
    // HINIT's fallback step of 1e-6 is below what t = 1e15 resolves.
    for (t0, span) in [(1e15, 1.0), (1e300, 1e300)] {
        for method in adaptive() {
            let sol = Solver::new(method)
                .solve(&Ramp, t0, &[0.0], t0 + span, &mut ())
                .unwrap_or_else(|e| panic!("{method:?}, t0 = {t0:e}: {e}"));
            let exact = (t0 + span) - t0;
            assert!(
                (sol.y[0] - exact).abs() <= 1e-9 * exact,
                "{method:?}, t0 = {t0:e}: {} against {exact}",
                sol.y[0]
            );
        }
    }
}

#[test]
fn a_tolerance_below_the_states_scale_is_too_small_not_a_non_finite_state() {
    // With rtol = atol = 1e-300 the error norm overflows although every value is finite:
    // the steps are rejected until they are too small, and that is what is reported.
    for method in adaptive() {
        let r = Solver::new(method).rtol(1e-300).atol(1e-300).solve(
            &Oscillator,
            0.0,
            &[1.0, 0.0],
            1.0,
            &mut (),
        );
        // Ark43's error estimate keeps a round-off floor of about eps h^2 |y''|, which
        // 1e-300 cannot meet until the step is so small that the budget runs out first:
        // a budget error, not a non-finite state either.
        let budget =
            method == Method::Ark43 && matches!(r, Err(IntegrationError::TooManySteps { .. }));
        assert!(
            budget || matches!(r, Err(IntegrationError::StepSizeTooSmall { .. })),
            "{method:?}: {r:?}"
        );
    }
}

#[test]
fn an_rk4_step_below_the_resolution_of_t_is_an_error() {
    let r = Solver::new(Method::Rk4 { step: 1e-7 })
        .max_steps(1000)
        .solve(&Ramp, 1e10, &[0.0], 1e10 + 1.0, &mut ());
    match r {
        Err(IntegrationError::StepSizeTooSmall { t, h }) => {
            assert_eq!(t, 1e10);
            assert_eq!(h, 1e-7);
        }
        other => panic!("{other:?}"),
    }
}

/// `y' = 1` with one event function given as a closure of `y`.
struct RampEvent(fn(f64) -> f64);
impl OdeSystem for RampEvent {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], f: &mut [f64]) {
        f[0] = 1.0;
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = (self.0)(y[0]);
    }
}

/// Records the event times; applies `action` (and `poison`s the state if asked).
struct Record {
    times: Vec<f64>,
    action: EventAction,
    poison: bool,
}
impl Record {
    fn new(action: EventAction, poison: bool) -> Self {
        Record {
            times: Vec::new(),
            action,
            poison,
        }
    }
}
impl Observer for Record {
    fn on_event(&mut self, event: &Event, y: &mut [f64]) -> EventAction {
        self.times.push(event.t);
        if self.poison {
            y[0] = f64::NAN;
        }
        self.action
    }
}

#[test]
fn event_functions_that_overflow_count_by_their_sign() {
    // g = (y - 0.5) 1e310 is +-inf on either side of its root at t = 0.5.
    let sys = RampEvent(|y| (y - 0.5) * 1e300 * 1e10);
    for method in all_methods() {
        let mut rec = Record::new(EventAction::Continue, false);
        Solver::new(method)
            .max_step(0.01)
            .solve(&sys, 0.0, &[0.0], 1.0, &mut rec)
            .unwrap();
        assert_eq!(rec.times.len(), 1, "{method:?}");
        assert!(
            (rec.times[0] - 0.5).abs() < 1e-12,
            "{method:?}: {}",
            rec.times[0]
        );
    }
}

#[test]
fn an_event_function_that_is_nan_is_an_error() {
    // NaN inside (0.45, 0.55): the crossing cannot be decided, so it must not be dropped.
    let sys = RampEvent(|y| {
        if 0.45 < y && y < 0.55 {
            f64::NAN
        } else {
            y - 0.5
        }
    });
    for method in all_methods() {
        let r = Solver::new(method).max_step(0.01).solve(
            &sys,
            0.0,
            &[0.0],
            1.0,
            &mut Record::new(EventAction::Continue, false),
        );
        match r {
            Err(IntegrationError::NonFiniteEvent { index, t }) => {
                assert_eq!(index, 0);
                assert!(t > 0.45 && t < 0.56, "{method:?}: t = {t}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
    // NaN at the start.
    let r = Solver::new(Method::Dopri5).solve(&RampEvent(|_| f64::NAN), 0.0, &[0.0], 1.0, &mut ());
    assert!(
        matches!(r, Err(IntegrationError::NonFiniteEvent { index: 0, t }) if t == 0.0),
        "{r:?}"
    );
}

#[test]
fn a_callback_that_stops_on_a_non_finite_state_is_an_error() {
    let sys = RampEvent(|y| y - 0.5);
    for method in all_methods() {
        for action in [EventAction::Stop, EventAction::Continue, EventAction::Reset] {
            let r =
                Solver::new(method).solve(&sys, 0.0, &[0.0], 1.0, &mut Record::new(action, true));
            match r {
                Err(IntegrationError::NonFiniteState { t }) => {
                    assert!((t - 0.5).abs() < 1e-12, "{method:?} {action:?}: t = {t}")
                }
                other => panic!("{method:?} {action:?}: {other:?}"),
            }
        }
    }
}

/// `y' = -y`.
struct Decay;
impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -y[0];
    }
}

#[test]
fn a_sampler_drops_unsorted_and_non_finite_times_and_never_extrapolates() {
    let mut sampler = Sampler::new(vec![-5.0, 0.2, 0.1, f64::NAN, 0.5, 0.5, 0.9, 2.0]);
    for method in adaptive() {
        let mut s = sampler.clone();
        Solver::new(method)
            .rtol(1e-10)
            .atol(1e-12)
            .solve(&Decay, 0.0, &[1.0], 1.0, &mut s)
            .unwrap();
        // -5 is before the start, 0.1 below an earlier entry, NaN not a time, 2 beyond the end.
        assert_eq!(s.times(), &[0.2, 0.5, 0.5, 0.9], "{method:?}");
        for (t, y) in s.times().iter().zip(s.states()) {
            assert!(
                (y[0] - (-t).exp()).abs() < 1e-9,
                "{method:?} at {t}: {}",
                y[0]
            );
        }
    }
    // The same list through the whole span.
    Solver::new(Method::Dopri5)
        .solve(&Decay, 0.0, &[1.0], 3.0, &mut sampler)
        .unwrap();
    assert_eq!(sampler.times(), &[0.2, 0.5, 0.5, 0.9, 2.0]);
}

/// Runs `f` and returns its result with the wall time it took, for a loose upper bound
/// that catches a regression to minutes (not a speed test).
fn timed<R>(f: impl FnOnce() -> R) -> (R, std::time::Duration) {
    let start = std::time::Instant::now();
    let r = f();
    (r, start.elapsed())
}

#[test]
fn a_max_step_below_the_resolution_of_t_is_refused_at_once() {
    // Steps of 2.8e-312 s would need 2.7e306 of them, each below what t resolves long
    // before the end; this used to run for up to a minute before failing.
    for h in [2.8e-312, 1e-320, 1e-19] {
        for method in adaptive() {
            let (r, took) = timed(|| {
                Solver::new(method).max_step(h).max_steps(10_000_000).solve(
                    &Oscillator,
                    0.0,
                    &[1.0, 0.0],
                    7.5e-6,
                    &mut (),
                )
            });
            match r {
                Err(IntegrationError::InvalidSetting { name, value, .. }) => {
                    assert_eq!(name, "max_step");
                    assert_eq!(value.as_f64(), Some(h));
                }
                other => panic!("{method:?}, max_step {h:e}: {other:?}"),
            }
            assert!(took.as_secs_f64() < 1.0, "{method:?}: {took:?}");
        }
    }
    // Far from t = 0 the bound is relative to t: 1e-6 s at t = 1e10 is below 100 ulps.
    let r =
        Solver::new(Method::Dopri5)
            .max_step(1e-6)
            .solve(&Ramp, 1e10, &[0.0], 1e10 + 1.0, &mut ());
    assert!(
        matches!(
            r,
            Err(IntegrationError::InvalidSetting {
                name: "max_step",
                ..
            })
        ),
        "{r:?}"
    );
    // A bound no shorter than the span is no bound, however small the span.
    let t_end = 1e10 + 1e-5;
    let sol = Solver::new(Method::Dopri5)
        .max_step(1e-5)
        .solve(&Ramp, 1e10, &[0.0], t_end, &mut ())
        .unwrap();
    let span = t_end - 1e10;
    assert!((sol.y[0] - span).abs() <= 1e-12 * span, "{}", sol.y[0]);
    // RK4 ignores the bound (its step is fixed).
    assert!(
        Solver::new(Method::Rk4 { step: 0.01 })
            .max_step(1e-320)
            .solve(&Ramp, 0.0, &[0.0], 1.0, &mut ())
            .is_ok()
    );
}

#[test]
fn a_max_step_that_the_step_budget_cannot_cover_fails_before_the_first_step() {
    // 1e-9 s steps over 1 s need 1e9 steps, far beyond the budget of 1e5.
    for method in adaptive() {
        let mut steps = StepCount(0);
        let (r, took) = timed(|| {
            Solver::new(method)
                .max_step(1e-9)
                .solve(&Oscillator, 0.0, &[1.0, 0.0], 1.0, &mut steps)
        });
        match r {
            Err(IntegrationError::TooManySteps { t, max_steps }) => {
                assert_eq!((t, max_steps), (0.0, 100_000), "{method:?}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
        assert_eq!(steps.0, 0, "{method:?}: steps were taken");
        assert!(took.as_secs_f64() < 1.0, "{method:?}: {took:?}");
    }
    // Just within the budget: 1000 steps of 1e-3 s with a budget of 1000 complete.
    let sol = Solver::new(Method::Dopri5)
        .max_step(1e-3)
        .initial_step(1e-3)
        .max_steps(1000)
        .solve(&Ramp, 0.0, &[0.0], 1.0, &mut ())
        .unwrap();
    assert_eq!(sol.stats.steps, 1000);
}

/// Counts the accepted steps.
struct StepCount(usize);
impl Observer for StepCount {
    fn needs_dense(&self, _t_prev: f64, _t: f64) -> bool {
        false
    }
    fn on_step(&mut self, _step: &geardyn::ode::Step<'_>) -> geardyn::ode::Control {
        self.0 += 1;
        geardyn::ode::Control::Continue
    }
}

#[test]
fn a_relative_tolerance_of_one_or_more_is_refused_at_once() {
    for rtol in [1.0, 2.0, 5.9e241] {
        for method in all_methods() {
            let (r, took) = timed(|| {
                Solver::new(method)
                    .rtol(rtol)
                    .solve(&Oscillator, 0.0, &[1.0, 0.0], 10.0, &mut ())
            });
            match r {
                Err(IntegrationError::InvalidSetting { name, value, .. }) => {
                    assert_eq!(name, "rtol");
                    assert_eq!(value.as_f64(), Some(rtol));
                }
                other => panic!("{method:?}, rtol {rtol:e}: {other:?}"),
            }
            assert!(took.as_secs_f64() < 1.0, "{method:?}: {took:?}");
        }
    }
    // Just below 1 is a (very loose) tolerance.
    assert!(
        Solver::new(Method::Dopri5)
            .rtol(0.999)
            .solve(&Oscillator, 0.0, &[1.0, 0.0], 1.0, &mut ())
            .is_ok()
    );
}
