//! Random analysis calls: spectra of hostile signals and their band, bin, amplitude and
//! peak queries; rattle metrics, Poincaré grids and response tails with hostile
//! arguments. Each is a finite `Ok` or a typed error.

use crate::tally::{Outcome, hostile, non_finite_in, or_hostile, run};
use geardyn::analysis::RattleMetrics;
use geardyn::signal::{Window, amplitude_spectrum};
use geardyn::{Flank, GearPair, Impact, Response};
use proptest::prelude::*;

#[derive(Debug, Clone)]
pub struct Call {
    signal: Vec<f64>,
    rate: f64,
    window: u8,
    detrend: bool,
    band: [f64; 2],
    peaks: (usize, f64),
    rattle: [f64; 3],
    impacts: Vec<(f64, f64)>,
    poincare: [f64; 3],
    tail: usize,
}

fn call() -> impl Strategy<Value = Call> {
    let sample = prop_oneof![3 => -1.0..1.0f64, 1 => hostile()];
    (
        prop::collection::vec(sample, 0..70),
        or_hostile(1e3),
        0u8..5,
        any::<bool>(),
        [or_hostile(0.0), or_hostile(200.0)],
        (0usize..12, or_hostile(10.0)),
        [or_hostile(0.5), or_hostile(30.0), or_hostile(0.0)],
        prop::collection::vec((or_hostile(0.05), or_hostile(0.1)), 0..4),
        [or_hostile(0.0), or_hostile(1.0 / 30.0), or_hostile(1.0)],
        0usize..200,
    )
        .prop_map(
            |(signal, rate, window, detrend, band, peaks, rattle, impacts, poincare, tail)| Call {
                signal,
                rate,
                window,
                detrend,
                band,
                peaks,
                rattle,
                impacts,
                poincare,
                tail,
            },
        )
}

/// Checks one answer: a finite `Ok`, or an error with its message tallied.
fn check<T: std::fmt::Debug>(
    what: &str,
    r: geardyn::Result<T>,
    messages: &mut Vec<String>,
) -> Option<String> {
    match r {
        Ok(v) => non_finite_in(&v).map(|bad| format!("{what}: Ok({bad})")),
        Err(e) => {
            messages.push(e.to_string());
            None
        }
    }
}

/// A response of 0.1 s at 1 kHz with the case's impacts.
fn response(impacts: &[(f64, f64)]) -> Response {
    let mut r = Response::new(1e3);
    let mut s = GearPair::table1().sample(0.0, &[0.0; 10]);
    for i in 0..=100 {
        s.t = i as f64 * 1e-3;
        r.push(&s);
    }
    for (i, &(t, v)) in impacts.iter().enumerate() {
        let flank = if i % 2 == 0 {
            Flank::Drive
        } else {
            Flank::Coast
        };
        r.push_impact(Impact::new(t, flank, v));
    }
    r
}

fn analyse(c: &Call) -> Outcome {
    let mut messages = Vec::new();
    let mut findings = Vec::new();
    let window = [
        Window::Rectangular,
        Window::Hann,
        Window::Hamming,
        Window::Blackman,
        Window::FlatTop,
    ][c.window as usize];
    let spectrum = amplitude_spectrum(&c.signal, c.rate, window, c.detrend);
    if let Ok(s) = &spectrum {
        let [lo, hi] = c.band;
        findings.extend(check("band_energy", s.band_energy(lo, hi), &mut messages));
        findings.extend(check(
            "band_amplitude",
            s.band_amplitude(lo, hi),
            &mut messages,
        ));
        findings.extend(check("nearest_bin", s.nearest_bin(hi), &mut messages));
        findings.extend(check("amplitude_at", s.amplitude_at(hi), &mut messages));
        findings.extend(check("peaks", s.peaks(c.peaks.0, c.peaks.1), &mut messages));
    }
    findings.extend(check("spectrum", spectrum, &mut messages));
    let r = response(&c.impacts);
    let [m, f, t_from] = c.rattle;
    findings.extend(check(
        "rattle",
        RattleMetrics::new(&r, m, f, t_from),
        &mut messages,
    ));
    let [t0, period, t1] = c.poincare;
    findings.extend(check(
        "poincare_times",
        geardyn::sweep::poincare_times(t0, period, t1).map(|v| v.len()),
        &mut messages,
    ));
    let tail = r.tail(c.tail);
    if tail.len() != 101usize.saturating_sub(c.tail) {
        findings.push(format!("tail({}) has {} samples", c.tail, tail.len()));
    }
    if let Some(f) = findings.into_iter().next() {
        return Outcome::Finding(f);
    }
    match messages.into_iter().max_by_key(|m| m.len()) {
        Some(m) => Outcome::Message(m),
        None => Outcome::Answered,
    }
}

#[test]
fn random_analysis_calls_are_answered() {
    run("analysis", crate::CI_CASES, call(), analyse);
}

#[test]
#[ignore = "the full campaign; see the binary's docs"]
fn random_analysis_calls_are_answered_campaign() {
    run("analysis", crate::campaign_cases(), call(), analyse);
}
