//! Integrator benchmarks: the Arenstorf orbit at rtol = atol = 1e-10 (DOPRI5, DOP853) and
//! a 4-state linear oscillator, against `ode_solvers`' Dopri5/Dop853 on the same problems.
//! Evaluation counts are printed once, outside the timed part.
//!
//! Run: `cargo bench --bench integrators`

use criterion::{Criterion, criterion_group, criterion_main};
use geardyn::ode::{Method, OdeSystem, Solver};
use ode_solvers::{SVector, System};
use std::cell::Cell;
use std::hint::black_box;
use std::time::Duration;

const MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)] // the digits as Hairer publishes them
const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
const PERIOD: f64 = 17.0652165601579625588917206249;
const TOL: f64 = 1e-10;

#[inline]
fn arenstorf(y: &[f64], f: &mut [f64]) {
    let amu = 1.0 - MU;
    let r1 = (y[0] + MU) * (y[0] + MU) + y[1] * y[1];
    let r1 = r1 * r1.sqrt();
    let r2 = (y[0] - amu) * (y[0] - amu) + y[1] * y[1];
    let r2 = r2 * r2.sqrt();
    f[0] = y[2];
    f[1] = y[3];
    f[2] = y[0] + 2.0 * y[3] - amu * (y[0] + MU) / r1 - MU * (y[0] - amu) / r2;
    f[3] = y[1] - 2.0 * y[2] - amu * y[1] / r1 - MU * y[1] / r2;
}

/// Two coupled undamped oscillators (4 states), `x1'' = -2 x1 + x2`, `x2'' = x1 - 2 x2`.
#[inline]
fn linear(y: &[f64], f: &mut [f64]) {
    f[0] = y[2];
    f[1] = y[3];
    f[2] = -2.0 * y[0] + y[1];
    f[3] = y[0] - 2.0 * y[1];
}
const LIN_Y0: [f64; 4] = [1.0, 0.0, 0.0, 0.5];
const LIN_T: f64 = 50.0;

struct Ours {
    f: fn(&[f64], &mut [f64]),
}
impl OdeSystem for Ours {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        (self.f)(y, dydt)
    }
}

type V4 = SVector<f64, 4>;
/// The problem for `ode_solvers`; counts its evaluations only when `evals` is given, so
/// that the timed runs do exactly the work of `Ours`.
struct Theirs {
    f: fn(&[f64], &mut [f64]),
    evals: Option<Cell<usize>>,
}
impl System<f64, V4> for Theirs {
    fn system(&self, _t: f64, y: &V4, dy: &mut V4) {
        if let Some(evals) = &self.evals {
            evals.set(evals.get() + 1);
        }
        (self.f)(y.as_slice(), dy.as_mut_slice())
    }
}

fn ours(method: Method, f: fn(&[f64], &mut [f64]), y0: &[f64], t_end: f64) -> (Vec<f64>, usize) {
    let sol = Solver::new(method)
        .rtol(TOL)
        .atol(TOL)
        .solve(&Ours { f }, 0.0, y0, t_end, &mut ())
        .unwrap();
    (sol.y, sol.stats.rhs_evals)
}

/// `ode_solvers` with sparse output (no dense output requested), its default controller
/// constants spelled out (the same as Hairer's); returns the final state.
fn theirs(dop853: bool, sys: &Theirs, y0: &[f64], t_end: f64) -> V4 {
    let y0 = V4::from_row_slice(y0);
    let out = ode_solvers::dop_shared::OutputType::Sparse;
    if dop853 {
        let mut s = ode_solvers::Dop853::from_param(
            sys, 0.0, t_end, t_end, y0, TOL, TOL, 0.9, 0.0, 0.333, 6.0, t_end, 0.0, 100_000, 1000,
            out,
        );
        s.integrate().unwrap();
        *s.y_out().last().unwrap()
    } else {
        let mut s = ode_solvers::Dopri5::from_param(
            sys, 0.0, t_end, t_end, y0, TOL, TOL, 0.9, 0.04, 0.2, 10.0, t_end, 0.0, 100_000, 1000,
            out,
        );
        s.integrate().unwrap();
        *s.y_out().last().unwrap()
    }
}

fn bench(c: &mut Criterion) {
    type Case = (&'static str, fn(&[f64], &mut [f64]), [f64; 4], f64);
    let cases: [Case; 2] = [
        ("arenstorf", arenstorf, Y0, PERIOD),
        ("linear4", linear, LIN_Y0, LIN_T),
    ];
    for (name, f, y0, t_end) in cases {
        // Work, printed once outside the timed part.
        for (label, method) in [
            ("geardyn Dopri5", Method::Dopri5),
            ("geardyn Dop853", Method::Dop853),
        ] {
            let (y, evals) = ours(method, f, &y0, t_end);
            println!("{name}: {label}: {evals} rhs evaluations, y(T) = {y:?}");
        }
        for (label, dop853) in [("ode_solvers Dopri5", false), ("ode_solvers Dop853", true)] {
            let sys = Theirs {
                f,
                evals: Some(Cell::new(0)),
            };
            let y = theirs(dop853, &sys, &y0, t_end);
            println!(
                "{name}: {label}: {} rhs evaluations (counted in the system), y(T) = {:?}",
                sys.evals.as_ref().map_or(0, Cell::get),
                y.as_slice()
            );
        }

        let mut group = c.benchmark_group(name);
        group
            .sample_size(20)
            .measurement_time(Duration::from_secs(2))
            .warm_up_time(Duration::from_millis(500));
        let sys = Theirs { f, evals: None };
        group.bench_function("geardyn Dopri5", |b| {
            b.iter(|| ours(Method::Dopri5, f, black_box(&y0), t_end))
        });
        group.bench_function("ode_solvers Dopri5", |b| {
            b.iter(|| theirs(false, &sys, black_box(&y0), t_end))
        });
        group.bench_function("geardyn Dop853", |b| {
            b.iter(|| ours(Method::Dop853, f, black_box(&y0), t_end))
        });
        group.bench_function("ode_solvers Dop853", |b| {
            b.iter(|| theirs(true, &sys, black_box(&y0), t_end))
        });
        group.finish();
    }
}

impl System<f64, V4> for &Theirs {
    fn system(&self, t: f64, y: &V4, dy: &mut V4) {
        (**self).system(t, y, dy)
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
