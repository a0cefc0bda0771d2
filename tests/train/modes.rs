//! Linear analysis: a torsional chain of three inertias and two springs against its closed
//! form, and a two-gear train's modes against the pair's.

use approx::assert_relative_eq;
use geardyn::pair::Linearization;
use geardyn::train::{Body, GearTrain, Segment, Shaft, campbell};
use geardyn::{Flank, GearPair, PinionDrive};

use crate::common::train_of;

#[test]
fn three_inertia_chain_matches_the_closed_form() {
    let (j1, j2, j3) = (2e-3, 5e-4, 1e-3);
    let (k1, k2) = (3e3, 8e3);
    let train = GearTrain::builder()
        .body(Body::new("j1", j1))
        .body(Body::new("j2", j2))
        .body(Body::new("j3", j3))
        .shaft(
            Shaft::new("j1")
                .then(
                    Segment::Torsional {
                        stiffness: k1,
                        damping: 0.0,
                    },
                    "j2",
                )
                .then(
                    Segment::Torsional {
                        stiffness: k2,
                        damping: 0.0,
                    },
                    "j3",
                ),
        )
        .drive("j1", PinionDrive::torque(|_| 0.0))
        .build()
        .unwrap();
    let modes = train.modes(&[], false).unwrap();
    // det(K - w^2 M) = -w^2 (a w^4 - b w^2 + c) for the free chain.
    let a = j1 * j2 * j3;
    let b = k1 * j3 * (j1 + j2) + k2 * j1 * (j2 + j3);
    let c = k1 * k2 * (j1 + j2 + j3);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w = [
        ((b - disc) / (2.0 * a)).sqrt(),
        ((b + disc) / (2.0 * a)).sqrt(),
    ];
    let got: Vec<f64> = modes.modes.iter().map(|m| m.angular_frequency).collect();
    assert_eq!(got.len(), 3);
    assert_eq!(got[0], 0.0); // the free chain turns as a whole
    assert_relative_eq!(got[1], w[0], max_relative = 1e-12);
    assert_relative_eq!(got[2], w[1], max_relative = 1e-12);
}

#[test]
fn two_gear_train_modes_are_the_pairs() {
    for pair in [
        GearPair::table1(),
        GearPair::builder()
            .drive(PinionDrive::torque(|_| 1.0))
            .build()
            .unwrap(),
    ] {
        let train = train_of(&pair);
        for flank in Flank::BOTH {
            let at = Linearization::closed(flank).pinion_angle(0.1);
            let p = pair.modes(&at).unwrap();
            let t = train.modes(&[at], false).unwrap();
            assert_eq!(p.len(), t.modes.len());
            for (a, b) in p.modes.iter().zip(&t.modes) {
                assert_relative_eq!(
                    a.frequency,
                    b.frequency,
                    max_relative = 1e-12,
                    epsilon = 1e-9
                );
                match (a.damping_ratio, b.damping_ratio) {
                    (Some(x), Some(y)) => assert_relative_eq!(x, y, max_relative = 1e-9),
                    (x, y) => assert_eq!(x, y),
                }
            }
        }
    }
}

#[test]
fn campbell_crossings_sit_on_the_orders() {
    let pair = GearPair::table1();
    let train = train_of(&pair);
    let modes = train
        .modes(&[Linearization::closed(Flank::Drive)], false)
        .unwrap();
    let speeds: Vec<f64> = (1..=200).map(|i| 20.0 * i as f64).collect();
    let table = campbell(&train, &modes, &speeds, 3).unwrap();
    let per = 19.0 / (2.0 * std::f64::consts::PI);
    assert_relative_eq!(
        table.orders[0][1][9],
        2.0 * per * speeds[9],
        max_relative = 1e-14
    );
    assert!(!table.crossings.is_empty());
    for c in &table.crossings {
        assert_relative_eq!(
            c.order as f64 * per * c.speed,
            c.frequency,
            max_relative = 1e-12
        );
    }
}
