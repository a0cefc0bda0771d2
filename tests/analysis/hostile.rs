//! Hostile inputs to the analysis helpers from the random campaigns: each is a finite
//! `Ok` or a typed error naming the parameter.

use geardyn::analysis::RattleMetrics;
use geardyn::signal::{Window, amplitude_spectrum};
use geardyn::{Error, Flank, GearPair, Impact, Response};

/// The name of an [`Error::InvalidParameter`], or a panic with what came instead.
fn name<T: std::fmt::Debug>(result: geardyn::Result<T>) -> &'static str {
    match result {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

/// Defect 7: the power of a 1e200 signal overflows; the band energy is an error, not inf.
#[test]
fn overflowing_band_energy_is_an_error() {
    let s = amplitude_spectrum(&[1e200; 4], 1.0, Window::Rectangular, false);
    match s {
        Ok(s) => assert_eq!(name(s.band_energy(0.0, 0.5)), "signal"),
        Err(e) => assert!(matches!(e, Error::InvalidParameter { name: "signal", .. })),
    }
    // A large but safe signal still works.
    let s = amplitude_spectrum(&[1e100; 4], 1.0, Window::Rectangular, false).unwrap();
    let e = s.band_energy(0.0, 0.5).unwrap();
    assert!(e.is_finite() && e > 0.0, "{e}");
}

/// From the rerun campaign: a band energy above `f64::MAX / 2` is finite, but the band
/// amplitude `sqrt(2 E)` overflowed to `Ok(inf)`.
#[test]
fn the_band_amplitude_of_a_finite_band_energy_is_finite() {
    let s = amplitude_spectrum(
        &[-4.78449414439104e154, -0.175, -0.078, 0.0375],
        1e3,
        Window::Rectangular,
        false,
    )
    .unwrap();
    let e = s.band_energy(0.0, 200.0).unwrap();
    assert!(e > f64::MAX / 2.0 && e.is_finite(), "{e:e}");
    let a = s.band_amplitude(0.0, 200.0).unwrap();
    assert!(
        (a / e.sqrt() - std::f64::consts::SQRT_2).abs() < 1e-12,
        "{a:e}"
    );
}

/// A response of 0.1 s at 1 kHz with one impact per flank.
fn response() -> Response {
    let mut r = Response::new(1e3);
    let mut s = GearPair::table1().sample(0.0, &[0.0; 10]);
    for i in 0..=100 {
        s.t = i as f64 * 1e-3;
        r.push(&s);
    }
    r.push_impact(Impact::new(0.01, Flank::Drive, 0.02));
    r.push_impact(Impact::new(0.05, Flank::Coast, -0.04));
    r
}

/// Defect 7: a subnormal excitation frequency gives `1e-308` cycles: `impacts / cycles`
/// overflows. The frequency is refused.
#[test]
fn rattle_metrics_refuse_frequencies_that_overflow_the_rate() {
    let r = response();
    assert_eq!(
        name(RattleMetrics::new(&r, 2.0, f64::MIN_POSITIVE, 0.0)),
        "excitation_frequency"
    );
    let m = RattleMetrics::new(&r, 2.0, 30.0, 0.0).unwrap();
    assert!(m.impacts_per_cycle.iter().all(|x| x.is_finite()));
}

/// Defect 7: `Response::tail` past the end is empty (the columns always have the same
/// length: a response grows one whole sample at a time).
#[test]
fn tail_past_the_end_is_empty() {
    let r = response();
    assert_eq!(r.tail(1000).len(), 0);
    assert_eq!(r.tail(100).len(), 1);
    assert_eq!(r.tail(100).impacts().len(), 0);
}

/// Defect 6: a Poincaré grid that would not fit the memory budget is refused before it is
/// allocated (3e8 times are 2.4 GB).
#[test]
fn poincare_times_beyond_the_budget_are_refused() {
    assert_eq!(
        name(geardyn::sweep::poincare_times(0.0, 1e-8, 3.0)),
        "period"
    );
    assert_eq!(
        geardyn::sweep::poincare_times(0.0, 1e-3, 1.0)
            .unwrap()
            .len(),
        1001
    );
}
