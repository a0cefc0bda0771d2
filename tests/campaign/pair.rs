//! Builder and `Simulation` settings: each parameter keeps its default or takes a hostile
//! value; the run (at most 2 ms, 20 000 steps) must be a finite `Ok` or an error naming a
//! known parameter.

use crate::tally::{Outcome, or_hostile, run};
use geardyn::ode::Method;
use geardyn::{Error, GearPair, IntegrationError, PrescribedMotion, Simulation};
use proptest::prelude::*;

/// The step budget of every random run.
pub const STEPS: usize = 20_000;

/// Parameter names an error may carry.
const NAMES: &[&str] = &[
    "pinion_inertia",
    "gear_inertia",
    "pinion_mass",
    "gear_mass",
    "shaft_damping",
    "drag_torque",
    "mean_speed",
    "accel_amplitude",
    "excitation_frequency",
    "initial_angle",
    "drive",
    "t_end",
    "t_start",
    "sample_rate",
    "rtol",
    "atol",
    "max_step",
    "max_steps",
    "step",
    "module",
    // The mesh damping, when the step estimate blames it.
    "damping",
];

#[derive(Debug, Clone)]
pub struct Case {
    inertia: [f64; 2],
    mass: [f64; 2],
    bearing: [f64; 2],
    load: [f64; 2],
    drive: [f64; 4],
    run: [f64; 4],
    method: u8,
}

fn case() -> impl Strategy<Value = Case> {
    (
        [or_hostile(4.3659e-4), or_hostile(8.3602e-3)],
        [or_hostile(0.96), or_hostile(2.88)],
        [or_hostile(6.56e7), or_hostile(1.8e5)],
        [or_hostile(0.025), or_hostile(0.0)],
        [
            or_hostile(104.7),
            or_hostile(1000.0),
            or_hostile(30.0),
            or_hostile(0.0),
        ],
        [
            or_hostile(2e-3),
            or_hostile(20e3),
            or_hostile(1e-6),
            or_hostile(1e-9),
        ],
        0u8..4,
    )
        .prop_map(|(inertia, mass, bearing, load, drive, run, method)| Case {
            inertia,
            mass,
            bearing,
            load,
            drive,
            run,
            method,
        })
}

/// Checks an error: a known name (or a scenario key), a short message.
pub fn check_error(e: &Error) -> Outcome {
    let message = e.to_string();
    let ok = match e {
        Error::InvalidParameter { name, .. } => {
            NAMES.contains(name)
                || name.starts_with("bearing_stiffness.")
                || name.starts_with("bearing_damping.")
        }
        Error::Scenario { key, .. } => !key.is_empty(),
        // The run's budget, or the scenario's default when `from_toml` checks the run.
        Error::Integration(IntegrationError::TooManySteps { max_steps, .. }) => {
            *max_steps == STEPS || *max_steps == 10_000_000
        }
        Error::Integration(_) | Error::InvalidGeometry { .. } => true,
        _ => false,
    };
    if ok {
        Outcome::Message(message)
    } else {
        Outcome::Finding(format!("unexpected error {e:?}"))
    }
}

/// Runs `pair` under `sim` (with the step budget) and checks the answer.
pub fn check_run(pair: &GearPair, sim: Simulation) -> Outcome {
    match pair.simulate(&sim.max_steps(STEPS)) {
        Ok(r) => {
            if r.stats().steps > STEPS {
                return Outcome::Finding(format!("{} steps", r.stats().steps));
            }
            for s in r.samples() {
                if let Some(c) = s.first_non_finite() {
                    return Outcome::Finding(format!("Ok with {c} non-finite at t = {}", s.t));
                }
            }
            Outcome::Answered
        }
        Err(e) => check_error(&e),
    }
}

fn run_case(c: &Case) -> Outcome {
    let drive = PrescribedMotion::new(c.drive[0], c.drive[1], c.drive[2], c.drive[3]);
    let pair = drive.and_then(|d| {
        GearPair::builder()
            .inertia(c.inertia[0], c.inertia[1])
            .masses(c.mass[0], c.mass[1])
            .bearing_stiffness(c.bearing[0])
            .bearing_damping(c.bearing[1])
            .shaft_damping(c.load[0])
            .drag_torque(c.load[1])
            .drive(d)
            .build()
    });
    let pair = match pair {
        Ok(p) => p,
        Err(e) => return check_error(&e),
    };
    let method = match c.method {
        0 => Method::Dopri5,
        1 => Method::Dop853,
        2 => Method::Ark43,
        _ => Method::Rk4 { step: 1e-6 },
    };
    // A short span: the hostile end time is scaled down so that a valid one stays cheap.
    let t_end = if c.run[0].abs() > 2e-3 {
        c.run[0].signum() * 2e-3
    } else {
        c.run[0]
    };
    let sim = Simulation::new(t_end)
        .sample_rate(c.run[1].min(1e6))
        .rtol(c.run[2])
        .atol(c.run[3])
        .method(method);
    check_run(&pair, sim)
}

#[test]
fn random_settings_are_answered() {
    run("settings", crate::CI_CASES, case(), run_case);
}

#[test]
#[ignore = "the full campaign; see the binary's docs"]
fn random_settings_are_answered_campaign() {
    run("settings", crate::campaign_cases(), case(), run_case);
}
