//! One conformance harness run against every integrator: order of convergence, dense
//! output, failures reported as errors (never a hang or a panic), and `Send + Sync`.

use crate::support::{ClosedForm, Oscillator, all_methods};
use approx::assert_abs_diff_eq;
use geardyn::IntegrationError;
use geardyn::ode::{
    Control, Direction, Event, EventAction, Method, Observer, OdeSystem, Sampled, Sampler,
    Solution, Solver, Stats, Step, Termination,
};

/// Accepted spread of the measured order around the nominal one.
const ORDER_BELOW: f64 = 0.4;
const ORDER_ABOVE: f64 = 1.2;
/// Dense output vs the exact solution, relative to the tolerance asked for.
const DENSE_TOL_FACTOR: f64 = 100.0;

/// Error at `t = 2` of `method` run at the fixed step `2 / n` on [`ClosedForm`].
///
/// The adaptive methods are driven at fixed steps to measure the order of the
/// propagated solution itself: initial and maximum step both `h` and tolerances so
/// loose that no step is rejected, so every step has length `h` and the controller can
/// only ask for more (which the maximum step caps).
fn fixed_step_error(method: Method, n: usize) -> f64 {
    let t_end = 2.0;
    let h = t_end / n as f64;
    let method = match method {
        Method::Rk4 { .. } => Method::Rk4 { step: h },
        m => m,
    };
    let sol = Solver::new(method)
        .rtol(0.5)
        .atol(1e6)
        .initial_step(h)
        .max_step(h)
        .solve(&ClosedForm, 0.0, &[1.0, 1.0], t_end, &mut ())
        .unwrap();
    assert_eq!(sol.stats.accepted, n, "{method:?} did not take fixed steps");
    assert_eq!(sol.stats.rejected, 0);
    let exact = ClosedForm::exact(t_end);
    sol.y
        .iter()
        .zip(exact)
        .map(|(y, e)| (y - e).abs())
        .fold(0.0, f64::max)
}

#[test]
fn order_of_convergence() {
    // (method, nominal order, step counts: errors stay well above round-off)
    let cases = [
        (Method::Rk4 { step: 0.0 }, 4.0, [8, 16, 32]),
        (Method::Dopri5, 5.0, [32, 64, 128]),
        (Method::Dop853, 8.0, [4, 8, 16]),
        (Method::Ark43, 4.0, [16, 32, 64]),
    ];
    for (method, p, ns) in cases {
        let errors: Vec<f64> = ns.iter().map(|&n| fixed_step_error(method, n)).collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                order > p - ORDER_BELOW && order < p + ORDER_ABOVE,
                "{method:?}: measured order {order} from errors {errors:?}"
            );
        }
    }
}

/// Records every step's dense output at a few interior points and at its ends.
struct DenseProbe {
    oscillator: Oscillator,
    worst_error: f64,
    worst_joint_jump: f64,
    last_end: Option<(f64, Vec<f64>)>,
    steps: usize,
}

impl Observer for DenseProbe {
    fn on_step(&mut self, step: &Step<'_>) -> Control {
        let mut y = [0.0; 2];
        let (a, b) = (step.t_prev(), step.t());
        for k in 0..=8 {
            let t = a + (b - a) * k as f64 / 8.0;
            step.dense(t, &mut y);
            let exact = self.oscillator.exact(t);
            for i in 0..2 {
                self.worst_error = self.worst_error.max((y[i] - exact[i]).abs());
                assert_abs_diff_eq!(step.dense_component(i, t), y[i], epsilon = 1e-15);
            }
        }
        // Continuity at the joint with the previous step.
        step.dense(a, &mut y);
        if let Some((t_end, y_end)) = &self.last_end {
            assert_eq!(*t_end, a);
            for i in 0..2 {
                self.worst_joint_jump = self.worst_joint_jump.max((y[i] - y_end[i]).abs());
            }
        }
        // The interpolant reaches the step's end state.
        let near_end = b - (b - a) * 1e-9;
        step.dense(near_end, &mut y);
        for (yi, end) in y.iter().zip(step.y()) {
            assert_abs_diff_eq!(*yi, *end, epsilon = 1e-6);
        }
        self.last_end = Some((b, step.y().to_vec()));
        self.steps += 1;
        Control::Continue
    }
}

#[test]
fn dense_output_is_continuous_and_accurate() {
    for method in all_methods() {
        let tol = 1e-9;
        let oscillator = Oscillator { omega: 2.0 };
        let mut probe = DenseProbe {
            oscillator: Oscillator { omega: 2.0 },
            worst_error: 0.0,
            worst_joint_jump: 0.0,
            last_end: None,
            steps: 0,
        };
        let method = match method {
            Method::Rk4 { .. } => Method::Rk4 { step: 1e-3 },
            m => m,
        };
        let sol = Solver::new(method)
            .rtol(tol)
            .atol(tol)
            .solve(&oscillator, 0.0, &[1.0, 0.0], 5.0, &mut probe)
            .unwrap();
        assert_eq!(probe.steps, sol.stats.accepted);
        assert!(
            probe.worst_joint_jump < 1e-14,
            "{method:?}: {}",
            probe.worst_joint_jump
        );
        // RK4's cubic Hermite output at h = 1e-3 is accurate to ~h^4.
        let bound = match method {
            Method::Rk4 { .. } => 1e-9,
            _ => DENSE_TOL_FACTOR * tol,
        };
        assert!(
            probe.worst_error < bound,
            "{method:?}: {}",
            probe.worst_error
        );
    }
}

#[test]
fn solve_at_samples_the_dense_output() {
    let oscillator = Oscillator { omega: 1.0 };
    let times: Vec<f64> = (0..=50).map(|i| 0.2 * i as f64).collect();
    for method in all_methods() {
        let out: Sampled = Solver::new(method)
            .rtol(1e-10)
            .atol(1e-10)
            .solve_at(&oscillator, 0.0, &[1.0, 0.0], &times)
            .unwrap();
        assert_eq!(out.t, times);
        for (t, y) in out.t.iter().zip(&out.y) {
            let e = oscillator.exact(*t);
            assert_abs_diff_eq!(y[0], e[0], epsilon = 1e-7);
            assert_abs_diff_eq!(y[1], e[1], epsilon = 1e-7);
        }
        assert_eq!(out.solution.termination, Termination::Completed);
    }
}

#[test]
fn per_component_tolerances_are_honoured() {
    let oscillator = Oscillator { omega: 1.0 };
    let loose = Solver::new(Method::Dopri5)
        .rtol(1e-6)
        .atol_per_component(vec![1e-6, 1e-6])
        .solve(&oscillator, 0.0, &[1.0, 0.0], 10.0, &mut ())
        .unwrap();
    let tight = Solver::new(Method::Dopri5)
        .rtol(1e-6)
        .atol_per_component(vec![1e-6, 1e-12])
        .solve(&oscillator, 0.0, &[1.0, 0.0], 10.0, &mut ())
        .unwrap();
    assert!(tight.stats.accepted > loose.stats.accepted);
}

fn expect_invalid(result: Result<Solution, IntegrationError>, setting: &str) {
    match result {
        Err(IntegrationError::InvalidSetting { name, .. }) => assert_eq!(name, setting),
        other => panic!("expected InvalidSetting({setting}), got {other:?}"),
    }
}

#[test]
fn bad_settings_are_errors() {
    let osc = Oscillator { omega: 1.0 };
    let y0 = [1.0, 0.0];
    for method in all_methods() {
        let s = Solver::new(method);
        let run = |s: Solver, t_end: f64| s.solve(&osc, 0.0, &y0, t_end, &mut ());
        expect_invalid(run(s.clone().rtol(0.0), 1.0), "rtol");
        expect_invalid(run(s.clone().rtol(-1e-6), 1.0), "rtol");
        expect_invalid(run(s.clone().rtol(f64::NAN), 1.0), "rtol");
        expect_invalid(run(s.clone().rtol(f64::INFINITY), 1.0), "rtol");
        expect_invalid(run(s.clone().atol(0.0), 1.0), "atol");
        expect_invalid(run(s.clone().atol(f64::NAN), 1.0), "atol");
        expect_invalid(
            run(s.clone().atol_per_component(vec![1e-6]), 1.0),
            "atol_per_component",
        );
        expect_invalid(
            run(s.clone().atol_per_component(vec![1e-6, -1.0]), 1.0),
            "atol_per_component",
        );
        expect_invalid(run(s.clone().initial_step(0.0), 1.0), "initial_step");
        expect_invalid(run(s.clone().initial_step(f64::NAN), 1.0), "initial_step");
        expect_invalid(run(s.clone().max_step(0.0), 1.0), "max_step");
        expect_invalid(run(s.clone().max_step(f64::NAN), 1.0), "max_step");
        expect_invalid(run(s.clone().max_steps(0), 1.0), "max_steps");
        expect_invalid(
            run(s.clone().stop_times(vec![0.5, f64::NAN]), 1.0),
            "stop_times",
        );
        expect_invalid(run(s.clone(), f64::NAN), "t_end");
        expect_invalid(run(s.clone(), f64::INFINITY), "t_end");
        expect_invalid(run(s.clone(), -1.0), "t_end");
        expect_invalid(s.solve(&osc, f64::NAN, &y0, 1.0, &mut ()), "t0");
        expect_invalid(s.solve(&osc, 0.0, &[1.0], 1.0, &mut ()), "y0");
        expect_invalid(s.solve(&osc, 0.0, &[1.0, f64::NAN], 1.0, &mut ()), "y0");
        assert!(matches!(
            s.solve_at(&osc, 0.0, &y0, &[]),
            Err(IntegrationError::InvalidSetting { name: "times", .. })
        ));
        assert!(matches!(
            s.solve_at(&osc, 0.0, &y0, &[0.5, 0.2]),
            Err(IntegrationError::InvalidSetting { name: "times", .. })
        ));
        // An empty span is not an error: the initial state comes back.
        let sol = s.solve(&osc, 1.0, &y0, 1.0, &mut ()).unwrap();
        assert_eq!(sol.y, y0.to_vec());
    }
    for step in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        expect_invalid(
            Solver::new(Method::Rk4 { step }).solve(&osc, 0.0, &y0, 1.0, &mut ()),
            "step",
        );
    }
}

/// A system without states.
struct Empty;
impl OdeSystem for Empty {
    fn dim(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, _y: &[f64], _f: &mut [f64]) {}
}

#[test]
fn a_system_without_states_is_an_invalid_setting() {
    // The error norm averages over the components; with none the adaptive methods would
    // see 0 / 0 and report a non-finite state at t0, which is not what went wrong.
    for method in all_methods() {
        let s = Solver::new(method);
        expect_invalid(s.solve(&Empty, 0.0, &[], 1.0, &mut ()), "dim");
        assert!(matches!(
            s.solve_at(&Empty, 0.0, &[], &[0.5, 1.0]),
            Err(IntegrationError::InvalidSetting { name: "dim", .. })
        ));
    }
}

/// `y' = y^2` from `y(0) = 1` is infinite at `t = 1`.
struct BlowUp;
impl OdeSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[0] * y[0];
    }
}

/// `y' = -1 / sqrt(y)` reaches `y = 0` at a finite time; beyond it `f` is NaN.
struct LeavesDomain;
impl OdeSystem for LeavesDomain {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -1.0 / y[0].sqrt();
    }
}

/// `y' = 0` before `t = 1.5`, `1` after.
struct Jump;
impl OdeSystem for Jump {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _y: &[f64], f: &mut [f64]) {
        f[0] = if t < 1.5 { 0.0 } else { 1.0 };
    }
}

#[test]
fn failures_are_errors_never_hangs() {
    for method in all_methods() {
        let s = Solver::new(method).rtol(1e-8).atol(1e-8);
        // An adaptive method shrinks its steps at the singularity until they vanish; a
        // fixed-step one overflows just past it.
        match s.solve(&BlowUp, 0.0, &[1.0], 2.0, &mut ()) {
            Err(IntegrationError::NonFiniteState { t })
            | Err(IntegrationError::StepSizeTooSmall { t, .. }) => {
                assert!(t <= 1.01 && t > 0.9, "{method:?}: t = {t}")
            }
            other => panic!("{method:?}: {other:?}"),
        }
        match s.solve(&LeavesDomain, 0.0, &[1.0], 2.0, &mut ()) {
            Err(IntegrationError::NonFiniteState { t }) => {
                // y = (1 - 1.5 t)^(2/3) reaches zero at t = 2/3.
                assert!((t - 2.0 / 3.0).abs() < 1e-2, "{method:?}: t = {t}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
        match s.clone().max_steps(10).solve(
            &Oscillator { omega: 1.0 },
            0.0,
            &[1.0, 0.0],
            1e3,
            &mut (),
        ) {
            Err(IntegrationError::TooManySteps { max_steps, t }) => {
                assert_eq!(max_steps, 10);
                assert!(t > 0.0 && t < 1e3);
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
    // RK4's fixed steps overflow on the blow-up: the state becomes infinite.
    assert!(matches!(
        Solver::new(Method::Rk4 { step: 0.01 }).solve(&BlowUp, 0.0, &[1.0], 2.0, &mut ()),
        Err(IntegrationError::NonFiniteState { .. })
    ));
    // A tolerance that cannot be met: the step across the unannounced jump of `f` at
    // t = 1.5 has an error estimate proportional to h / 1e-30.
    for method in [Method::Dopri5, Method::Dop853, Method::Ark43] {
        let r = Solver::new(method)
            .rtol(1e-30)
            .atol(1e-30)
            .solve(&Jump, 0.0, &[0.0], 2.0, &mut ());
        match r {
            Err(IntegrationError::StepSizeTooSmall { t, h }) => {
                assert_abs_diff_eq!(t, 1.5, epsilon = 1e-9);
                assert!(h < 1e-14);
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
}

/// The observer stops the solve after three steps.
struct StopAfter(usize);
impl Observer for StopAfter {
    fn on_step(&mut self, _step: &Step<'_>) -> Control {
        self.0 -= 1;
        if self.0 == 0 {
            Control::Stop
        } else {
            Control::Continue
        }
    }
}

#[test]
fn observer_can_stop() {
    for method in all_methods() {
        let sol = Solver::new(method)
            .solve(
                &Oscillator { omega: 1.0 },
                0.0,
                &[1.0, 0.0],
                10.0,
                &mut StopAfter(3),
            )
            .unwrap();
        assert_eq!(sol.termination, Termination::Observer);
        assert_eq!(sol.stats.accepted, 3);
        assert!(sol.t < 10.0);
    }
}

#[test]
fn public_types_are_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Method>();
    check::<Solver>();
    check::<Solver<f32>>();
    check::<Solution>();
    check::<Sampled>();
    check::<Sampler>();
    check::<Stats>();
    check::<Termination>();
    check::<Direction>();
    check::<Event>();
    check::<EventAction>();
    check::<Control>();
    check::<Step<'static, f64>>();
    check::<IntegrationError>();
}

/// The layer is generic over the scalar: the same code runs in `f32`.
struct DecayF32;
impl OdeSystem<f32> for DecayF32 {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f32, y: &[f32], f: &mut [f32]) {
        f[0] = -y[0];
    }
    fn linear_part(&self, l: &mut [f32]) -> bool {
        l[0] = -1.0;
        true
    }
}

#[test]
fn runs_in_f32() {
    for method in [
        Method::Rk4 { step: 0.01f32 },
        Method::Dopri5,
        Method::Dop853,
        Method::Ark43,
    ] {
        let sol = Solver::new(method)
            .rtol(1e-5)
            .atol(1e-6)
            .solve(&DecayF32, 0.0, &[1.0], 1.0, &mut ())
            .unwrap();
        assert!((sol.y[0] - (-1.0f32).exp()).abs() < 1e-4);
        // The dense output in f32 (Ark43's quartic with the linear part above).
        let times = [0.1f32, 0.25, 0.5, 0.75];
        let out = Solver::new(method)
            .rtol(1e-5)
            .atol(1e-6)
            .solve_at(&DecayF32, 0.0, &[1.0], &times)
            .unwrap();
        for (t, y) in out.t.iter().zip(&out.y) {
            assert!(
                (y[0] - (-t).exp()).abs() < 1e-4,
                "{method:?} at {t}: {}",
                y[0]
            );
        }
    }
}
