//! Bounded random inputs over the builder, the simulation settings and the scenario
//! schema: each parameter keeps its default or takes a hostile value (log-uniform over the
//! whole `f64` range, either sign, or a special value). Every case is answered: an `Ok`
//! holds only finite values, an error names a known parameter in under 300 characters, no
//! case panics, and each run stays within a step budget fixed in advance.
//!
//! A few hundred cases run in the normal suite; `cargo test --release --test pair --
//! --ignored random_inputs` runs many more.

#[cfg(feature = "serde")]
use geardyn::Scenario;
use geardyn::ode::Method;
use geardyn::{Error, GearPair, IntegrationError, PrescribedMotion, Simulation};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// The step budget of every random run.
const STEPS: usize = 20_000;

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
];

/// A hostile number: log-uniform magnitude over the `f64` range with either sign, or a
/// special value.
fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (-1074.0..1024.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let x = 2f64.powf(e);
            if neg { -x } else { x }
        }),
        1 => prop::sample::select(vec![
            0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN,
            f64::MIN_POSITIVE, 5e-324, f64::EPSILON, 1.0, -1.0,
        ]),
    ]
}

/// The default `value` most of the time, a hostile value otherwise.
fn or_hostile(value: f64) -> impl Strategy<Value = f64> {
    prop_oneof![3 => Just(value), 1 => hostile()]
}

#[derive(Debug, Clone)]
struct Case {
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
        0u8..3,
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
fn check_error(e: &Error) -> Result<(), TestCaseError> {
    let message = e.to_string();
    prop_assert!(message.len() < 300, "{} bytes: {message}", message.len());
    match e {
        Error::InvalidParameter { name, .. } => {
            let known = NAMES.contains(name)
                || name.starts_with("bearing_stiffness.")
                || name.starts_with("bearing_damping.");
            prop_assert!(known, "unknown name in {message}");
        }
        Error::Scenario { key, .. } => prop_assert!(key.contains('.') || !key.is_empty()),
        Error::Integration(IntegrationError::TooManySteps { max_steps, .. }) => {
            // The run's budget, or the scenario's default when `from_toml` checks the run.
            prop_assert!(*max_steps == STEPS || *max_steps == 10_000_000, "{message}");
        }
        Error::Integration(_) | Error::InvalidGeometry { .. } => {}
        other => prop_assert!(false, "unexpected error {other:?}"),
    }
    Ok(())
}

/// Runs `pair` under `sim` (with the step budget) and checks the answer.
fn check_run(pair: &GearPair, sim: Simulation) -> Result<(), TestCaseError> {
    match pair.simulate(&sim.max_steps(STEPS)) {
        Ok(r) => {
            prop_assert!(r.stats().steps <= STEPS);
            for s in r.samples() {
                prop_assert_eq!(s.first_non_finite(), None, "at t = {}", s.t);
            }
            Ok(())
        }
        Err(e) => check_error(&e),
    }
}

fn run_case(c: &Case) -> Result<(), TestCaseError> {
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

/// The bundled paper scenario.
#[cfg(feature = "serde")]
const PAPER: &str = include_str!("../../examples/scenarios/paper.toml");

/// The numeric values of the paper scenario, by line, to replace one at a time.
#[cfg(feature = "serde")]
fn numeric_lines() -> Vec<usize> {
    PAPER
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            let v = l
                .split('=')
                .nth(1)
                .map(|v| v.split('#').next().unwrap().trim());
            v.is_some_and(|v| v.parse::<f64>().is_ok())
        })
        .map(|(i, _)| i)
        .collect()
}

#[cfg(feature = "serde")]
fn run_scenario(line: usize, value: f64) -> Result<(), TestCaseError> {
    let text: Vec<String> = PAPER
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == line {
                let key = l.split('=').next().unwrap();
                // TOML spells the specials `nan`, `inf` and `-inf`.
                let v = if value.is_nan() {
                    "nan".to_string()
                } else if value.is_infinite() {
                    if value > 0.0 {
                        "inf".into()
                    } else {
                        "-inf".into()
                    }
                } else {
                    format!("{value:e}")
                };
                format!("{key}= {v}")
            } else {
                l.to_string()
            }
        })
        .collect();
    let scenario = Scenario::from_toml(&text.join("\n"));
    let built = scenario.and_then(|s| Ok((s.pair()?, s.simulation()?)));
    match built {
        Ok((pair, sim)) => {
            let t_end = sim.get_t_end().min(2e-3);
            check_run(&pair, sim.t_end(t_end))
        }
        Err(e) => check_error(&e),
    }
}

fn campaign(cases: u32) {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config.clone());
    runner.run(&case(), |c| run_case(&c)).unwrap();
    #[cfg(feature = "serde")]
    {
        let lines = numeric_lines();
        assert!(lines.len() > 20, "{}", lines.len());
        let mut runner = TestRunner::new(config);
        runner
            .run(&(prop::sample::select(lines), hostile()), |(l, v)| {
                run_scenario(l, v)
            })
            .unwrap();
    }
}

#[test]
fn random_inputs_are_answered() {
    campaign(500);
}

#[test]
#[ignore = "a longer campaign: cargo test --release --test pair -- --ignored random_inputs"]
fn random_inputs_are_answered_many() {
    campaign(20_000);
}
