//! Property tests over random trains: a two-gear train is the pair bit for bit for random
//! parameters and states, and a random damped tree train never gains energy.

use geardyn::ode::{Method, OdeSystem, Sampler, Solver};
use geardyn::train::{Body, GearTrain, Mesh, Segment, Shaft};
use geardyn::{
    ConstantStiffness, CoulombFriction, DionContact, GearPair, PinionDrive, PrescribedMotion,
};
use proptest::prelude::*;

use crate::common::train_of;

/// A log-uniform value between `lo` and `hi`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random inertias, masses, bearings, drag, friction, drive and state: the two-gear
    /// train's right-hand side is the pair's to the last bit.
    #[test]
    fn two_gear_train_is_the_pair_for_random_parameters(
        inertia in (log_uniform(1e-5, 1e-2), log_uniform(1e-5, 1e-2)),
        masses in (log_uniform(0.1, 10.0), log_uniform(0.1, 10.0)),
        stiffness in prop::array::uniform4(log_uniform(1e7, 1e9)),
        damping in prop::array::uniform4(log_uniform(1.0, 1e4)),
        drag in (0.0..5.0f64, 0.0..1e-3f64),
        mu in prop::sample::select(vec![0.0, 0.03, 0.06, 0.1]),
        torque_drive in any::<bool>(),
        state in prop::collection::vec(-1.0..1.0f64, 12),
        t in 0.0..0.1f64,
    ) {
        let friction = if mu > 0.0 {
            CoulombFriction::new(mu, CoulombFriction::paper().sliding_sign()).unwrap()
        } else {
            CoulombFriction::none()
        };
        let mut builder = GearPair::builder()
            .inertia(inertia.0, inertia.1)
            .masses(masses.0, masses.1)
            .bearing_stiffness_each(stiffness)
            .bearing_damping_each(damping)
            .drag_torque(drag.0)
            .shaft_damping(drag.1)
            .friction(friction);
        builder = if torque_drive {
            builder.drive(PinionDrive::torque(|t| 5.0 + 2.0 * (300.0 * t).sin()))
        } else {
            builder.drive(PrescribedMotion::new(80.0, 900.0, 35.0, 0.2).unwrap())
        };
        let pair = builder.build().unwrap();
        let train = train_of(&pair);
        let (n, eta) = (pair.positions(), pair.half_backlash());
        // Lags across the whole backlash and beyond it on either flank; small lateral
        // motions; rates of a few mm/s and, under a torque, a pinion at up to 200 rad/s.
        let mut y: Vec<f64> = state.iter().take(2 * n).map(|s| 1e-6 * s).collect();
        y[0] = 1.5 * eta * state[0];
        for v in &mut y[n..] {
            *v *= 1e3;
        }
        if n == 6 {
            y[2 * n - 1] = 200.0 * state[11];
        }
        let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        pair.rhs(t, &y, &mut a);
        train.rhs(t, &y, &mut b);
        prop_assert_eq!(a, b);
    }
}

/// A random damped tree: a free drive meshing with a countershaft that carries one to three
/// further gears (rigid or torsional segments), each meshing with an idler, at random
/// centre-line angles, with random lateral freedom.
fn tree_train(idlers: &[(f64, bool, bool)], lateral: &[bool], damping: f64) -> GearTrain {
    let mesh = |p: &str, g: &str, psi: f64| {
        Mesh::new(p, g)
            .stiffness(ConstantStiffness::new(6e8).unwrap())
            .contact(DionContact::new(20e-6, 1e-6, 4.0 / 3.0, 67.0 * damping).unwrap())
            .friction(CoulombFriction::none())
            .centre_line_angle(psi)
    };
    let body = |name: &str, inertia: f64, free: bool| {
        let b = Body::new(name, inertia).viscous_drag(1e-5 * damping);
        if free {
            b.lateral(0.5, 1.5e8, 40.0 * damping)
        } else {
            b
        }
    };
    let mut builder = GearTrain::builder()
        .body(body("input", 1e-4, lateral[0]))
        .body(body("c0", 2e-3, lateral[1]))
        .mesh(mesh("input", "c0", 0.2));
    let mut shaft = Shaft::new("c0");
    for (i, &(psi, torsional, free)) in idlers.iter().enumerate() {
        let (c, idler) = (format!("c{}", i + 1), format!("i{}", i + 1));
        builder = builder
            .body(body(&c, 4e-4, false))
            .body(body(&idler, 3e-4, free))
            .mesh(mesh(&c, &idler, psi));
        let segment = if torsional {
            Segment::Torsional {
                stiffness: 4e4,
                damping: 0.01 * damping,
            }
        } else {
            Segment::Rigid
        };
        shaft = shaft.then(segment, c);
    }
    builder
        .shaft(shaft)
        .drive("input", PinionDrive::torque(|_| 0.0))
        .build()
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// With mesh, bearing, shaft and viscous damping and no drive torque or constant drag,
    /// a random tree train's energy never rises between samples.
    #[test]
    fn a_damped_random_tree_train_never_gains_energy(
        idlers in prop::collection::vec(
            (-3.1..3.1f64, any::<bool>(), any::<bool>()), 1..=3),
        lateral in prop::array::uniform2(any::<bool>()),
        damping in 0.2..2.0f64,
        rates in prop::collection::vec(-0.03..0.03f64, 8),
    ) {
        let train = tree_train(&idlers, &lateral, damping);
        let n = train.positions();
        let mut y0 = train.initial_state_at_speed(100.0);
        for (i, r) in rates.iter().enumerate().take(n - 1) {
            y0[n + i] = *r;
        }
        let t_end = 0.02;
        let times: Vec<f64> = (0..=200).map(|i| t_end * f64::from(i) / 200.0).collect();
        let solver = Solver::new(Method::Dopri5)
            .rtol(1e-10)
            .atol(1e-15)
            .max_steps(2_000_000);
        let mut sampler = Sampler::new(times.clone());
        solver.solve(&train, 0.0, &y0, t_end, &mut sampler).unwrap();
        let energy: Vec<f64> = times
            .iter()
            .zip(sampler.states())
            .map(|(&t, y)| train.energy(t, y))
            .collect();
        let e0 = energy[0];
        for w in energy.windows(2) {
            prop_assert!(w[1] <= w[0] + 1e-9 * e0, "{} -> {}", w[0], w[1]);
        }
        prop_assert!(energy[200] < e0);
    }
}
