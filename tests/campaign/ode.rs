//! Random ODE problems: linear systems of 1 to 3 equations with hostile coefficients, a
//! forcing and a cubic term, an event on the first component, and hostile settings for
//! every method. A solve is a finite `Ok` within its step budget or a typed error; a
//! single falling crossing of a decay is reported once.

use crate::tally::{Outcome, hostile, non_finite_in, or_hostile, run};
use geardyn::ode::{Direction, Event, EventAction, Method, Observer, OdeSystem, Solver};
use proptest::prelude::*;

/// The step budget of every random solve.
const STEPS: usize = 20_000;

#[derive(Debug, Clone)]
pub struct Problem {
    dim: usize,
    a: [f64; 9],
    forcing: [f64; 2],
    cubic: f64,
    level: f64,
    y0: f64,
    t_end: f64,
    settings: [f64; 3],
    method: u8,
}

impl OdeSystem for Problem {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&self, t: f64, y: &[f64], f: &mut [f64]) {
        for (row, fi) in self.a.chunks(3).zip(f.iter_mut()) {
            *fi = row.iter().zip(y).map(|(a, y)| a * y).sum();
        }
        f[0] += self.forcing[0] * (self.forcing[1] * t).sin() + self.cubic * y[0].powi(3);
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
struct Events(Vec<f64>);

impl Observer for Events {
    fn needs_dense(&self, _t_prev: f64, _t: f64) -> bool {
        false
    }
    fn on_event(&mut self, event: &Event, _y: &mut [f64]) -> EventAction {
        self.0.push(event.t);
        EventAction::Continue
    }
}

fn problem() -> impl Strategy<Value = Problem> {
    let coefficient = prop_oneof![3 => -1e3..1e3f64, 1 => hostile()];
    (
        1usize..4,
        prop::array::uniform9(coefficient),
        [or_hostile(0.0), or_hostile(100.0)],
        or_hostile(0.0),
        (or_hostile(0.5), or_hostile(1.0)),
        or_hostile(1.0),
        [
            or_hostile(1e-6),
            or_hostile(1e-9),
            or_hostile(f64::INFINITY),
        ],
        0u8..4,
    )
        .prop_map(
            |(dim, a, forcing, cubic, (level, y0), t_end, settings, method)| Problem {
                dim,
                a,
                forcing,
                cubic,
                level,
                y0,
                t_end: t_end.clamp(-1.0, 1.0),
                settings,
                method,
            },
        )
}

/// The one falling crossing of `y' = a y` (`a < 0`, no forcing) through `level` in
/// `(0, y0)`, when it lies well inside the span and the tolerance is meaningful.
fn single_crossing(p: &Problem) -> Option<f64> {
    let scalar = p.dim == 1 && p.forcing[0] == 0.0 && p.cubic == 0.0;
    let lambda = -p.a[0];
    let ratio = p.level / p.y0;
    let t = (1.0 / ratio).ln() / lambda;
    let sane = p.settings[0] >= 1e-12 && p.settings[0] <= 1e-3 && p.settings[1] <= 1e-3 * p.level;
    (scalar && lambda > 0.0 && (0.01..0.99).contains(&ratio) && sane && t < 0.9 * p.t_end)
        .then_some(t)
}

fn solve(p: &Problem) -> Outcome {
    let method = match p.method {
        0 => Method::Dopri5,
        1 => Method::Dop853,
        2 => Method::Ark43,
        _ => Method::Rk4 { step: 1e-5 },
    };
    let mut solver = Solver::new(method)
        .rtol(p.settings[0])
        .atol(p.settings[1])
        .max_steps(STEPS);
    if p.settings[2] != f64::INFINITY {
        solver = solver.max_step(p.settings[2]);
    }
    let y0 = vec![p.y0; p.dim];
    let mut seen = Events::default();
    match solver.solve(p, 0.0, &y0, p.t_end, &mut seen) {
        Ok(sol) => {
            if let Some(bad) = non_finite_in(&sol.y) {
                return Outcome::Finding(format!("Ok with y = {bad}"));
            }
            if sol.stats.steps > STEPS {
                return Outcome::Finding(format!("{} steps", sol.stats.steps));
            }
            if single_crossing(p).is_some() && seen.0.len() != 1 {
                return Outcome::Finding(format!("events {:?} for one crossing", seen.0));
            }
            Outcome::Answered
        }
        Err(e) => Outcome::Message(e.to_string()),
    }
}

#[test]
fn random_problems_are_answered() {
    run("ode", crate::CI_CASES, problem(), solve);
}

#[test]
#[ignore = "the full campaign; see the binary's docs"]
fn random_problems_are_answered_campaign() {
    run("ode", crate::campaign_cases(), problem(), solve);
}
