//! Runs far beyond what the step budget allows fail at once with `TooManySteps`, however
//! many stiffness jumps their span holds, and motions at the limits of floating point do
//! not hang the stop-time search.

use geardyn::{Error, GearPair, IntegrationError, PrescribedMotion, Simulation};

fn pair(motion: PrescribedMotion) -> GearPair {
    GearPair::builder().drive(motion).build().unwrap()
}

/// A run whose span holds more stiffness jumps than `max_steps` cannot be done (each jump
/// is a step of its own); it fails before its first step.
fn expect_too_many_steps_at_start(result: Result<geardyn::Response, Error>, budget: usize) {
    match result {
        Err(Error::Integration(IntegrationError::TooManySteps { t, max_steps })) => {
            assert_eq!(max_steps, budget);
            assert_eq!(t, 0.0);
        }
        other => panic!(
            "expected TooManySteps at t = 0, got {:?}",
            other.map(|_| ())
        ),
    }
}

#[test]
fn a_span_with_more_jumps_than_the_step_budget_fails_at_once() {
    // 1e6 s at 1000 rpm: about 1e9 stiffness jumps.
    expect_too_many_steps_at_start(
        GearPair::table1().simulate(&Simulation::new(1e6).sample_rate(1e-3).max_steps(10)),
        10,
    );
    // A mean speed of 1e11 rad/s over one second.
    expect_too_many_steps_at_start(
        pair(PrescribedMotion::new(1e11, 0.0, 30.0, 0.0).unwrap())
            .simulate(&Simulation::new(1.0).max_steps(1000)),
        1000,
    );
    // An oscillation of amplitude 1e12 rad/s^2 about a crawl: 5e9 rad/s at its peak.
    expect_too_many_steps_at_start(
        pair(PrescribedMotion::new(1.0, 1e12, 30.0, 0.0).unwrap())
            .simulate(&Simulation::new(1.0).max_steps(1000)),
        1000,
    );
}

#[test]
fn drives_whose_energy_overflows_do_not_build() {
    // Faster still, the pair's kinetic energy is not a number: the builder says so.
    // The error names the larger part of the peak speed: the mean, or the ripple.
    for (motion, expected) in [
        (
            PrescribedMotion::new(1e300, 0.0, 30.0, 0.0).unwrap(),
            "mean_speed",
        ),
        (
            PrescribedMotion::new(1.0, 1e308, 30.0, 0.0).unwrap(),
            "accel_amplitude",
        ),
    ] {
        match GearPair::builder().drive(motion).build() {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, expected),
            other => panic!("{:?}", other.map(|_| ())),
        }
    }
}

#[test]
fn the_stop_time_search_ends_far_from_t_zero() {
    // At t = 1e16 the excitation cycle (1/30 s) is below the resolution of t (2 s); the
    // search for the pinion's turning points used to count cycles with `k += 1.0`, which
    // stops changing there.
    let r = pair(PrescribedMotion::new(0.0, 1000.0, 30.0, 0.0).unwrap())
        .simulate(&Simulation::new(1e16 + 2.0).t_start(1e16).max_steps(100));
    // (The bearings' damping rate alone needs more steps than the budget: refused at once.)
    assert!(
        matches!(
            r,
            Err(Error::Integration(_) | Error::InvalidParameter { .. })
        ),
        "{:?}",
        r.map(|_| ())
    );
}

#[test]
fn an_excitation_too_slow_for_its_amplitude_is_rejected() {
    match PrescribedMotion::new(1.0, 1.0, 1e-300, 0.0) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "excitation_frequency"),
        other => panic!("{other:?}"),
    }
}
