//! A train of two gears and one mesh with the pair's parameters is the pair: same state,
//! same right-hand side, same response to 1e-12 relative (`docs/theory.md` section 11).

use geardyn::analysis::RattleMetrics;
use geardyn::ode::OdeSystem;
use geardyn::pair::COLUMN_NAMES;
use geardyn::{GearPair, PinionDrive, Response, Simulation};

use crate::common::train_of;

/// A column accessor of a response.
type Column = fn(&Response) -> &[f64];

/// Largest difference of every column, relative to the column's largest magnitude.
fn assert_same(pair: &Response, train: &Response) {
    assert_eq!(pair.len(), train.len());
    let cols: [(&str, Column); 12] = [
        ("dte", Response::dte),
        ("dte_rate", Response::dte_rate),
        ("gap_coast", Response::gap_coast),
        ("theta_g", Response::theta_g),
        ("omega_g", Response::omega_g),
        ("x_g", Response::x_g),
        ("y_p", Response::y_p),
        ("force_drive", Response::force_drive),
        ("force_coast", Response::force_coast),
        ("k_coast", Response::k_coast),
        ("drive_torque", Response::drive_torque),
        ("alpha_g", Response::alpha_g),
    ];
    for (name, col) in cols {
        assert!(COLUMN_NAMES.contains(&name));
        let (a, b) = (col(pair), col(train));
        let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
        let worst = a
            .iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst <= 1e-12 * scale, "{name}: {worst:e} of {scale:e}");
    }
    assert_eq!(pair.contact(), train.contact());
    assert_eq!(pair.impacts().len(), train.impacts().len());
    for (p, t) in pair.impacts().iter().zip(train.impacts()) {
        assert_eq!(p.flank, t.flank);
        assert!((p.t - t.t).abs() <= 1e-12 * p.t.abs().max(1e-3));
    }
}

#[test]
fn paper_case_is_the_pair() {
    let pair = GearPair::table1();
    let train = train_of(&pair);
    assert_eq!(train.dim(), pair.dim());
    // The right-hand side at an arbitrary state, bit for bit.
    let y: Vec<f64> = (0..pair.dim())
        .map(|i| 1e-6 * (1.0 + i as f64).sin())
        .collect();
    let (mut a, mut b) = (vec![0.0; pair.dim()], vec![0.0; pair.dim()]);
    pair.rhs(0.0123, &y, &mut a);
    train.rhs(0.0123, &y, &mut b);
    assert_eq!(a, b);
    let sim = Simulation::new(0.06);
    let (rp, rt) = (pair.simulate(&sim).unwrap(), train.simulate(&sim).unwrap());
    assert!(
        rp.impacts().len() > 4,
        "the paper case rattles: {}",
        rp.impacts().len()
    );
    assert_same(&rp, rt.mesh(0));
    assert_eq!(rp.stats(), rt.stats());
    // The pair's rattle metrics work on the train's mesh and agree.
    let mp = RattleMetrics::of_pair(&rp, &pair, 0.02).unwrap();
    let mt = RattleMetrics::new(rt.mesh(0), train.mesh_impact_mass(0), 30.0, 0.02).unwrap();
    assert_eq!(mp.impacts, mt.impacts);
    assert_eq!(mp.sequences, mt.sequences);
    assert!((mp.rattle_index - mt.rattle_index).abs() <= 1e-12 * mp.rattle_index);
    assert!((mp.impact_energy[0] - mt.impact_energy[0]).abs() <= 1e-12 * mp.impact_energy[0]);
}

#[test]
fn torque_driven_pair_is_the_pair() {
    let pair = GearPair::builder()
        .drive(PinionDrive::torque(|t| {
            2.0 + 30.0 * (2.0 * std::f64::consts::PI * 40.0 * t).sin()
        }))
        .drag_torque(2.0 * 45.105 / 17.854)
        .shaft_damping(1e-4)
        .build()
        .unwrap();
    let train = train_of(&pair);
    assert_eq!(train.dim(), pair.dim());
    let mut y0 = pair.initial_state();
    y0[5 + 6] = 50.0; // pinion at 50 rad/s
    let sim = Simulation::new(0.05).initial_state(y0);
    let (rp, rt) = (pair.simulate(&sim).unwrap(), train.simulate(&sim).unwrap());
    assert!(!rp.impacts().is_empty());
    assert_same(&rp, rt.mesh(0));
    let omega_p = rt.body(0).omega.clone();
    assert_eq!(omega_p, rp.omega_p());
}

/// The right-hand side bit for bit with both flanks' states exercised: the drive flank
/// engaged, then the coast flank, with and without friction, under prescribed motion and
/// under a torque.
#[test]
fn engaged_right_hand_side_is_the_pairs_bit_for_bit() {
    use geardyn::CoulombFriction;
    for friction in [CoulombFriction::none(), CoulombFriction::paper()] {
        let prescribed = GearPair::builder().friction(friction).build().unwrap();
        let torque = GearPair::builder()
            .friction(friction)
            .drive(PinionDrive::torque(|t| 3.0 + (40.0 * t).sin()))
            .drag_torque(1.5)
            .build()
            .unwrap();
        for pair in [prescribed, torque] {
            let train = train_of(&pair);
            let (n, eta) = (pair.positions(), pair.half_backlash());
            for (z, t) in [(-(eta + 2e-6), 0.0123), (eta + 3e-6, 0.0371)] {
                let mut y: Vec<f64> = (0..2 * n).map(|i| 1e-7 * (1.0 + i as f64).cos()).collect();
                y[0] = z;
                y[n] = -1e-3;
                if n == 6 {
                    y[2 * n - 1] = 90.0;
                }
                let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
                pair.rhs(t, &y, &mut a);
                train.rhs(t, &y, &mut b);
                assert!(a[n] != 0.0, "the mesh is loaded");
                assert_eq!(a, b, "z = {z:e}");
            }
        }
    }
}
