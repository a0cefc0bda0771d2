//! The additive method `Ark43` on systems that declare a linear part: its order with the
//! split in use, stiff linear problems where the explicit methods need `O(stiffness)` steps
//! and it does not, the order of its dense output and the components where it keeps the
//! cubic, and events, stop times and dense output on a stiff problem.

use geardyn::IntegrationError;
use geardyn::ode::{
    Control, Event, EventAction, Method, Observer, OdeSystem, Sampler, Solver, Step,
};

/// Prothero-Robinson `y' = lambda (y - sin t) + cos t` (exact `sin t + (y0 - 0) e^(lambda t)`),
/// with `lambda y` declared linear, next to `y1' = -y1^2` (exact `1 / (1 + t)`), which is not.
struct ProtheroRobinson {
    lambda: f64,
}

impl ProtheroRobinson {
    fn exact(&self, t: f64, y0: [f64; 2]) -> [f64; 2] {
        [
            t.sin() + y0[0] * (self.lambda * t).exp(),
            y0[1] / (1.0 + y0[1] * t),
        ]
    }
}

impl OdeSystem for ProtheroRobinson {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = self.lambda * (y[0] - t.sin()) + t.cos();
        f[1] = -y[1] * y[1];
    }
    fn linear_part(&self, l: &mut [f64]) -> bool {
        l[0] = self.lambda;
        true
    }
}

/// `y0' = lambda y0 + cos t` (exact `p(t) + (y0 - p(0)) e^(lambda t)` with the particular
/// solution `p = (sin t - lambda cos t) / (lambda^2 + 1)`), `lambda y0` declared linear and
/// the forcing, of order one, not; next to `y1' = -y1^2`.
struct ForcedDecay {
    lambda: f64,
}

impl ForcedDecay {
    fn exact(&self, t: f64, y0: [f64; 2]) -> [f64; 2] {
        let l = self.lambda;
        let p = |t: f64| (t.sin() - l * t.cos()) / (l * l + 1.0);
        [
            p(t) + (y0[0] - p(0.0)) * (l * t).exp(),
            y0[1] / (1.0 + y0[1] * t),
        ]
    }
}

impl OdeSystem for ForcedDecay {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = self.lambda * y[0] + t.cos();
        f[1] = -y[1] * y[1];
    }
    fn linear_part(&self, l: &mut [f64]) -> bool {
        l[0] = self.lambda;
        true
    }
}

/// `x'' = -k x - c x'` with `c^2 >> k`: modes `e^(-k t / c)` (slow) and `e^(-c t)` (fast).
/// The whole field is declared linear.
struct Overdamped {
    k: f64,
    c: f64,
}

impl Overdamped {
    /// The two roots of `s^2 + c s + k = 0`, slow first.
    fn roots(&self) -> (f64, f64) {
        let d = (self.c * self.c - 4.0 * self.k).sqrt();
        // The slow root written without cancellation.
        let fast = -(self.c + d) / 2.0;
        (self.k / fast, fast)
    }

    fn exact(&self, t: f64, x0: f64, v0: f64) -> f64 {
        let (s1, s2) = self.roots();
        // x = a e^(s1 t) + b e^(s2 t), a + b = x0, s1 a + s2 b = v0.
        let b = (v0 - s1 * x0) / (s2 - s1);
        let a = x0 - b;
        a * (s1 * t).exp() + b * (s2 * t).exp()
    }
}

impl OdeSystem for Overdamped {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -self.k * y[0] - self.c * y[1];
    }
    fn linear_part(&self, l: &mut [f64]) -> bool {
        l.copy_from_slice(&[0.0, 1.0, -self.k, -self.c]);
        true
    }
    fn event_count(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0] - 0.5;
    }
}

/// Error at `t = 2` of `Ark43` at the fixed step `2 / n`.
fn fixed_step_error(sys: &ProtheroRobinson, n: usize) -> f64 {
    let (t_end, y0) = (2.0, [1.0, 1.0]);
    let h = t_end / n as f64;
    let sol = Solver::new(Method::Ark43)
        .rtol(0.5)
        .atol(1e6)
        .initial_step(h)
        .max_step(h)
        .solve(sys, 0.0, &y0, t_end, &mut ())
        .unwrap();
    assert_eq!(sol.stats.accepted, n);
    let exact = sys.exact(t_end, y0);
    (0..2)
        .map(|i| (sol.y[i] - exact[i]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_additive_method_is_of_fourth_order_with_the_split_in_use() {
    let sys = ProtheroRobinson { lambda: -3.0 };
    let errors: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| fixed_step_error(&sys, n))
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 3.6 && order < 5.2, "order {order} from {errors:?}");
    }
}

#[test]
fn a_stiff_linear_part_does_not_bound_the_step() {
    // y' = lambda y + cos t: DOPRI5's steps are capped near 3.3 / |lambda|; Ark43's
    // number of steps does not grow with the stiffness.
    let (t_end, y0) = (1.0, [1.0, 1.0]);
    let solve = |method, lambda| {
        let sys = ForcedDecay { lambda };
        let sol = Solver::new(method)
            .rtol(1e-6)
            .atol(1e-9)
            .max_steps(1_000_000)
            .solve(&sys, 0.0, &y0, t_end, &mut ())
            .unwrap();
        let exact = sys.exact(t_end, y0);
        for i in 0..2 {
            assert!(
                (sol.y[i] - exact[i]).abs() < 1e-5 * exact[i].abs().max(1e-4),
                "{method:?}: {:?} vs {exact:?}",
                sol.y
            );
        }
        sol.stats.accepted
    };
    let explicit = solve(Method::Dopri5, -1e5);
    assert!(explicit > 30_000, "{explicit}");
    let (imex5, imex6) = (solve(Method::Ark43, -1e5), solve(Method::Ark43, -1e6));
    assert!(imex5 < 5_000 && imex6 < 5_000, "{imex5}, {imex6}");
    assert!(
        (imex6 as f64) < 1.3 * imex5 as f64,
        "ten times stiffer: {imex5} -> {imex6} steps"
    );

    // The overdamped oscillator: c = 1e5 per second, slow mode 1 per second.
    let osc = Overdamped { k: 1e5, c: 1e5 };
    let solve = |method| {
        Solver::new(method)
            .rtol(1e-7)
            .atol(1e-10)
            .locate_events(false)
            .solve(&osc, 0.0, &[1.0, 0.0], 2.0, &mut ())
            .unwrap()
    };
    let explicit = solve(Method::Dopri5);
    let imex = solve(Method::Ark43);
    assert!(explicit.stats.accepted > 50_000, "{:?}", explicit.stats);
    assert!(imex.stats.accepted < 300, "{:?}", imex.stats);
    assert!((imex.y[0] - osc.exact(2.0, 1.0, 0.0)).abs() < 1e-6);
}

/// Records the events and stops at the first.
#[derive(Default)]
struct First(Vec<Event>);
impl Observer for First {
    fn on_event(&mut self, event: &Event, _y: &mut [f64]) -> EventAction {
        self.0.push(*event);
        EventAction::Stop
    }
}

#[test]
fn events_stop_times_and_samples_work_on_a_stiff_problem() {
    let osc = Overdamped { k: 1e5, c: 1e5 };
    // The slow mode reaches x = 0.5 near t = ln 2; bisect the closed form.
    let (mut lo, mut hi) = (0.1, 2.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if osc.exact(mid, 1.0, 0.0) > 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut first = First::default();
    let sol = Solver::new(Method::Ark43)
        .rtol(1e-8)
        .atol(1e-12)
        .stop_times(vec![0.3, 0.6])
        .solve(&osc, 0.0, &[1.0, 0.0], 2.0, &mut first)
        .unwrap();
    assert_eq!(first.0.len(), 1);
    // The slope there is about -0.5 per second: 1e-7 in t is 5e-8 in x, the solution's
    // global error at this tolerance.
    assert!((first.0[0].t - lo).abs() < 1e-7, "{} vs {lo}", first.0[0].t);
    // Re-integrated to the located time: on the root up to the dense output's error.
    assert!((sol.y[0] - 0.5).abs() < 1e-6, "{}", sol.y[0]);
    assert!(sol.stats.accepted < 400, "{:?}", sol.stats);

    // Samples from the dense output.
    let times: Vec<f64> = (1..=20).map(|i| 0.05 * i as f64).collect();
    let mut sampler = Sampler::new(times.clone());
    Solver::new(Method::Ark43)
        .rtol(1e-8)
        .atol(1e-12)
        .locate_events(false)
        .solve(&osc, 0.0, &[1.0, 0.0], 1.0, &mut sampler)
        .unwrap();
    let (t, y) = sampler.into_parts();
    assert_eq!(t, times);
    for (t, y) in t.iter().zip(&y) {
        assert!((y[0] - osc.exact(*t, 1.0, 0.0)).abs() < 1e-7, "at {t}");
    }
}

/// One step: its start and end states and its dense output at [`FRACTIONS`].
struct Recorded {
    t0: f64,
    y0: Vec<f64>,
    t1: f64,
    y1: Vec<f64>,
    dense: [Vec<f64>; 3],
}

/// Every step of a solve, recorded.
#[derive(Default)]
struct Steps {
    steps: Vec<Recorded>,
    last: Option<(f64, Vec<f64>)>,
}

const FRACTIONS: [f64; 3] = [0.25, 0.5, 0.75];

impl Observer for Steps {
    fn on_step(&mut self, step: &Step<'_>) -> Control {
        let (t0, y0) = self.last.take().expect("the solve's start is recorded");
        let (t1, h) = (step.t(), step.t() - step.t_prev());
        assert_eq!(t0, step.t_prev());
        let dense = FRACTIONS.map(|s| {
            let mut out = vec![0.0; step.y().len()];
            step.dense(t0 + s * h, &mut out);
            out
        });
        self.steps.push(Recorded {
            t0,
            y0,
            t1,
            y1: step.y().to_vec(),
            dense,
        });
        self.last = Some((t1, step.y().to_vec()));
        Control::Continue
    }
}

/// `Ark43` at the fixed step `t_end / n` from `y0`, every step recorded.
fn fixed_steps<S: OdeSystem>(sys: &S, y0: [f64; 2], t_end: f64, n: usize) -> Steps {
    let h = t_end / n as f64;
    let mut steps = Steps {
        last: Some((0.0, y0.to_vec())),
        ..Steps::default()
    };
    let sol = Solver::new(Method::Ark43)
        .rtol(0.5)
        .atol(1e6)
        .initial_step(h)
        .max_step(h)
        .solve(sys, 0.0, &y0, t_end, &mut steps)
        .unwrap();
    assert_eq!(sol.stats.accepted, n);
    steps
}

#[test]
fn the_dense_output_is_of_fourth_order() {
    // Both components non-stiff (h |lambda| < 1): the dense output's local error, against
    // the exact solution through each step's start, falls as h^5 (the cubic Hermite
    // interpolant's as h^4).
    let sys = ProtheroRobinson { lambda: -3.0 };
    let local_error = |n: usize| {
        let mut worst: f64 = 0.0;
        for Recorded {
            t0, y0, t1, dense, ..
        } in &fixed_steps(&sys, [1.0, 1.0], 2.0, n).steps
        {
            for (s, y) in FRACTIONS.iter().zip(dense) {
                let tau = s * (t1 - t0);
                let exact = [
                    (t0 + tau).sin() + (y0[0] - t0.sin()) * (sys.lambda * tau).exp(),
                    y0[1] / (1.0 + y0[1] * tau),
                ];
                for i in 0..2 {
                    worst = worst.max((y[i] - exact[i]).abs());
                }
            }
        }
        worst
    };
    let errors: Vec<f64> = [16, 32, 64].iter().map(|&n| local_error(n)).collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            order > 4.6 && order < 5.6,
            "local order {order}: {errors:?}"
        );
    }
}

/// Per component, the largest departure of the dense output from the cubic Hermite
/// interpolant on each step's ends and their derivatives, relative to the step's scale
/// (the largest of `|y|` and `h |f|` at its ends).
fn departure_from_hermite(sys: &ProtheroRobinson, recorded: &Steps) -> [f64; 2] {
    let mut worst = [0.0f64; 2];
    for Recorded {
        t0,
        y0,
        t1,
        y1,
        dense,
    } in &recorded.steps
    {
        let h = t1 - t0;
        let (mut f0, mut f1) = (vec![0.0; 2], vec![0.0; 2]);
        sys.rhs(*t0, y0, &mut f0);
        sys.rhs(*t1, y1, &mut f1);
        for (s, y) in FRACTIONS.iter().zip(dense) {
            let (h00, h10) = ((1.0 + 2.0 * s) * (1.0 - s).powi(2), s * (1.0 - s).powi(2));
            let (h01, h11) = (s * s * (3.0 - 2.0 * s), s * s * (s - 1.0));
            for i in 0..2 {
                let hermite = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
                let scale = y0[i]
                    .abs()
                    .max(h * f0[i].abs())
                    .max(y1[i].abs())
                    .max(h * f1[i].abs());
                worst[i] = worst[i].max((y[i] - hermite).abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn a_stiff_component_keeps_the_cubic_hermite_interpolant() {
    // Component 0 has L_00 = lambda, component 1 (L_11 = 0) always the quartic. With
    // h |lambda| = 1e4 and 1.5 component 0 keeps the cubic Hermite interpolant; with
    // h |lambda| = 0.8 it has the quartic too.
    for (lambda, n, cubic) in [(-1e5, 10, true), (-15.0, 10, true), (-8.0, 10, false)] {
        let sys = ProtheroRobinson { lambda };
        let worst = departure_from_hermite(&sys, &fixed_steps(&sys, [0.5, 1.0], 1.0, n));
        if cubic {
            assert!(worst[0] <= 1e-13, "lambda = {lambda}: {worst:?}");
        } else {
            assert!(worst[0] > 1e-6, "lambda = {lambda}: {worst:?}");
        }
        assert!(worst[1] > 1e-6, "lambda = {lambda}: {worst:?}");
    }
}

/// `ForcedDecay` counting its evaluations.
struct Counting {
    inner: ForcedDecay,
    calls: std::cell::Cell<usize>,
}
impl OdeSystem for Counting {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], f: &mut [f64]) {
        self.calls.set(self.calls.get() + 1);
        self.inner.rhs(t, y, f);
    }
    fn linear_part(&self, l: &mut [f64]) -> bool {
        self.inner.linear_part(l)
    }
}

#[test]
fn the_dense_outputs_evaluations_are_counted() {
    // One component stiff on the steps, one not: the dense output evaluates f on every
    // step that has a sample; the statistics count every call.
    let sys = Counting {
        inner: ForcedDecay { lambda: -1e4 },
        calls: std::cell::Cell::new(0),
    };
    let times: Vec<f64> = (1..=200).map(|i| 0.01 * i as f64).collect();
    let out = Solver::new(Method::Ark43)
        .rtol(1e-6)
        .atol(1e-9)
        .solve_at(&sys, 0.0, &[1.0, 1.0], &times)
        .unwrap();
    assert_eq!(out.solution.stats.rhs_evals, sys.calls.get());
    let exact = |t: f64| sys.inner.exact(t, [1.0, 1.0]);
    for (t, y) in out.t.iter().zip(&out.y) {
        assert!((y[1] - exact(*t)[1]).abs() < 1e-8, "at {t}");
    }
}

/// `y' = -y`, except that `f` is NaN near `t = 0.79`, where no stage of a unit step from
/// `t = 0` falls but the quartic dense output would evaluate it.
struct HoleInTime;
impl OdeSystem for HoleInTime {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = if (t - 0.7887).abs() < 0.01 {
            f64::NAN
        } else {
            -y[0]
        };
    }
}

#[test]
fn a_non_finite_slope_inside_the_step_leaves_the_cubic() {
    let out = Solver::new(Method::Ark43)
        .rtol(0.5)
        .atol(1e6)
        .initial_step(1.0)
        .max_step(1.0)
        .solve_at(&HoleInTime, 0.0, &[1.0], &[0.5, 1.0])
        .unwrap();
    assert_eq!(out.solution.stats.accepted, 1);
    for (t, y) in out.t.iter().zip(&out.y) {
        assert!((y[0] - (-t).exp()).abs() < 1e-2, "at {t}: {}", y[0]);
    }
}

/// A linear part with a NaN entry.
struct BadLinear;
impl OdeSystem for BadLinear {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = -y[0];
    }
    fn linear_part(&self, l: &mut [f64]) -> bool {
        l[0] = f64::NAN;
        true
    }
}

#[test]
fn a_non_finite_linear_part_is_refused_and_ignored_by_explicit_methods() {
    assert!(matches!(
        Solver::new(Method::Ark43).solve(&BadLinear, 0.0, &[1.0], 1.0, &mut ()),
        Err(IntegrationError::InvalidSetting {
            name: "linear_part",
            ..
        })
    ));
    assert!(
        Solver::new(Method::Dopri5)
            .solve(&BadLinear, 0.0, &[1.0], 1.0, &mut ())
            .is_ok()
    );
}
