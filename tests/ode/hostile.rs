//! Hostile solver settings from the random campaigns: a single crossing is reported once,
//! and settings whose budget cannot be met are refused before the first step.

use geardyn::IntegrationError;
use geardyn::ode::{Direction, Event, EventAction, Method, Observer, OdeSystem, Solver};

/// `y' = -lambda y` with the event `y = level`, falling.
struct Decay {
    lambda: f64,
    level: f64,
}

impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -self.lambda * y[0];
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0] - self.level;
    }
    fn event_direction(&self, _index: usize) -> Direction {
        Direction::Falling
    }
}

#[derive(Default)]
struct Events(Vec<(f64, f64)>);

impl Observer for Events {
    fn needs_dense(&self, _t_prev: f64, _t: f64) -> bool {
        false
    }
    fn on_event(&mut self, event: &Event, y: &mut [f64]) -> EventAction {
        self.0.push((event.t, y[0]));
        EventAction::Continue
    }
}

/// Defect 4: DOP853 reported two events for one crossing, the first where `g > 0`.
#[test]
fn dop853_reports_a_single_crossing_once() {
    let sys = Decay {
        lambda: 8.190186632584437,
        level: 0.058563984576865284,
    };
    let exact = (1.0 / sys.level).ln() / sys.lambda;
    for method in [Method::Dopri5, Method::Dop853] {
        let mut seen = Events::default();
        Solver::new(method)
            .rtol(8.733e-4)
            .atol(8.254e-9)
            .solve(&sys, 0.0, &[1.0], 1.5418, &mut seen)
            .unwrap();
        assert_eq!(seen.0.len(), 1, "{method:?}: {:?}", seen.0);
        let (t, y) = seen.0[0];
        // The tolerance allows a relative error of about 1e-3 in y.
        assert!(
            (t - exact).abs() < 2e-4,
            "{method:?}: t = {t}, exact {exact}"
        );
        assert!(
            (y - sys.level).abs() < 1e-3 * sys.level,
            "{method:?}: y = {y}"
        );
    }
}

/// Defect 5: a step bound far below the span is refused at once, not after 11 s.
#[test]
fn tiny_max_steps_are_refused_before_the_first_step() {
    let sys = Decay {
        lambda: 1.0,
        level: -1.0,
    };
    for h in [1e-320, 2.8e-312, 1e-12] {
        let r = Solver::new(Method::Dopri5)
            .max_step(h)
            .solve(&sys, 0.0, &[1.0], 0.01, &mut ());
        assert!(
            matches!(
                r,
                Err(IntegrationError::InvalidSetting {
                    name: "max_step",
                    ..
                }) | Err(IntegrationError::TooManySteps { t: 0.0, .. })
            ),
            "{h}: {r:?}"
        );
    }
}

/// Defect 5: a subnormal absolute tolerance is refused; `f64::MAX` is a valid (if useless)
/// tolerance at this layer, and the run ends at once with a finite state: the maximum step
/// bounds it (the gear pair, whose state is in metres, refuses `atol > 1`).
#[test]
fn absurd_tolerances_are_answered_at_once() {
    let sys = Decay {
        lambda: 1.0,
        level: -1.0,
    };
    for atol in [5e-324, f64::MIN_POSITIVE / 2.0, 0.0] {
        let r = Solver::new(Method::Dop853)
            .atol(atol)
            .solve(&sys, 0.0, &[1.0], 0.01, &mut ());
        assert!(
            matches!(
                r,
                Err(IntegrationError::InvalidSetting { name: "atol", .. })
            ),
            "{atol}: {r:?}"
        );
    }
    for method in [Method::Dopri5, Method::Dop853] {
        let sol = Solver::new(method)
            .atol(f64::MAX)
            .solve(&sys, 0.0, &[1.0], 0.01, &mut ())
            .unwrap();
        assert!(sol.y[0].is_finite() && sol.stats.steps < 100, "{sol:?}");
    }
    for rtol in [5.9e241, 1.0] {
        let r = Solver::new(Method::Dopri5)
            .rtol(rtol)
            .solve(&sys, 0.0, &[1.0], 0.01, &mut ());
        assert!(
            matches!(
                r,
                Err(IntegrationError::InvalidSetting { name: "rtol", .. })
            ),
            "{rtol}: {r:?}"
        );
    }
}
