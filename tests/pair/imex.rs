//! The pair's declared linear part and the additive method on the paper case: the split
//! is consistent (`f - L y` does not depend on the bearing states in free flight), the
//! method agrees with a tight DOP853 reference, and it is not held to the bearing damping's
//! stability limit in free flight.

use geardyn::ode::{Control, Method, Observer, OdeSystem, Solver, Step};
use geardyn::{CoulombFriction, GearPair, Simulation};

fn paper_pair() -> GearPair {
    GearPair::builder()
        .friction(CoulombFriction::none())
        .build()
        .unwrap()
}

fn linear_part(pair: &GearPair) -> Vec<f64> {
    let n = pair.dim();
    let mut l = vec![0.0; n * n];
    assert!(pair.linear_part(&mut l));
    l
}

#[test]
fn the_linear_part_is_the_jacobian_of_the_field_in_free_flight() {
    let pair = paper_pair();
    let n = pair.dim();
    let l = linear_part(&pair);
    // Teeth apart (the lag centred in the backlash), the bearings loaded and moving.
    let p = pair.positions();
    let mut y = pair.initial_state();
    y[0] = 0.0;
    y[1] = 1e-6;
    y[p] = 1e-3;
    y[p + 2] = -2e-3;
    assert_eq!(pair.mesh_state(0.0, &y).normal, [0.0, 0.0]);
    let mut f0 = vec![0.0; n];
    pair.rhs(0.0, &y, &mut f0);
    for j in 0..n {
        let mut yj = y.clone();
        let d = 1e-9 * (1.0 + y[j].abs());
        yj[j] += d;
        assert_eq!(pair.mesh_state(0.0, &yj).normal, [0.0, 0.0]);
        let mut fj = vec![0.0; n];
        pair.rhs(0.0, &yj, &mut fj);
        for i in 0..n {
            let fd = (fj[i] - f0[i]) / d;
            let want = l[i * n + j];
            assert!(
                (fd - want).abs() <= 1e-5 * want.abs().max(1.0),
                "df{i}/dy{j}: {fd} vs {want}"
            );
        }
    }
}

fn max_dte_error(a: &geardyn::Response, b: &geardyn::Response) -> f64 {
    a.dte()
        .iter()
        .zip(b.dte())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_additive_method_agrees_with_dop853_on_the_paper_case() {
    let pair = paper_pair();
    let reference = pair
        .simulate(
            &Simulation::new(0.2)
                .method(Method::Dop853)
                .rtol(1e-12)
                .atol(1e-15),
        )
        .unwrap();
    let run = pair
        .simulate(
            &Simulation::new(0.2)
                .method(Method::Ark43)
                .rtol(1e-7)
                .atol(1e-12),
        )
        .unwrap();
    let error = max_dte_error(&run, &reference);
    assert!(error < 1e-10, "DTE error {error:e} m");
    assert_eq!(run.impacts().len(), reference.impacts().len());
    for (a, b) in run.impacts().iter().zip(reference.impacts()) {
        assert_eq!(a.flank, b.flank);
        assert!((a.t - b.t).abs() < 1e-8, "impact at {} vs {}", a.t, b.t);
    }
}

/// The mean step over the steps that start and end with both flanks out of contact.
struct FreeFlight<'a> {
    pair: &'a GearPair,
    sum: f64,
    count: usize,
}

impl Observer for FreeFlight<'_> {
    fn needs_dense(&self, _t_prev: f64, _t: f64) -> bool {
        false
    }
    fn on_step(&mut self, step: &Step<'_>) -> Control {
        let apart = |t, y| self.pair.mesh_state(t, y).normal == [0.0, 0.0];
        if apart(step.t_prev(), step.y_prev()) && apart(step.t(), step.y()) {
            self.sum += step.t() - step.t_prev();
            self.count += 1;
        }
        Control::Continue
    }
}

/// Mean free-flight step and evaluations of `method` on the paper case at `rtol`.
fn free_flight(method: Method, rtol: f64) -> (f64, usize) {
    let pair = paper_pair();
    let mut obs = FreeFlight {
        pair: &pair,
        sum: 0.0,
        count: 0,
    };
    let sol = Solver::new(method)
        .rtol(rtol)
        .atol(1e-12)
        .max_steps(10_000_000)
        .solve(&pair, 0.0, &pair.initial_state(), 0.2, &mut obs)
        .unwrap();
    (obs.sum / obs.count as f64, sol.stats.rhs_evals)
}

#[test]
fn free_flight_steps_are_not_capped_by_the_bearing_damping() {
    // DOPRI5 sits at about 1.8e-5 s (its stability interval over c_b / m_p = 1.9e5 1/s).
    let (explicit, _) = free_flight(Method::Dopri5, 1e-4);
    let (imex, _) = free_flight(Method::Ark43, 1e-4);
    assert!(explicit < 2e-5, "DOPRI5 {explicit:e}");
    assert!(imex > 5.0 * 1.74e-5, "Ark43 {imex:e}");
}
