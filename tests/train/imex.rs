//! The train's declared linear part and the additive method: the split is consistent (the
//! linear part is the field's Jacobian in the lateral states with the teeth apart), and
//! Ark43 agrees with a tight DOP853 reference on a rattling train.

use geardyn::ode::{Method, OdeSystem};
use geardyn::train::{Body, GearTrain, Mesh, Segment, Shaft};
use geardyn::{PrescribedMotion, Simulation};

/// A driven pinion on bearings, a countershaft on bearings with a second gear, and one
/// idler with drag: two meshes at different centre-line angles, four lateral motions.
fn train() -> GearTrain {
    GearTrain::builder()
        .body(Body::new("input", 1e-4).lateral(0.6, 1.5e8, 250.0))
        .body(Body::new("c0", 2e-3).lateral(1.2, 2e8, 300.0))
        .body(Body::new("c1", 5e-4))
        .body(
            Body::new("idler", 3e-4)
                .drag_torque(0.05)
                .viscous_drag(1e-4),
        )
        .shaft(Shaft::new("c0").then(Segment::Rigid, "c1"))
        .mesh(Mesh::new("input", "c0"))
        .mesh(Mesh::new("c1", "idler").centre_line_angle(1.2))
        .drive("input", PrescribedMotion::paper())
        .build()
        .unwrap()
}

#[test]
fn the_linear_part_is_the_jacobian_in_the_lateral_states() {
    let train = train();
    let (n, p) = (train.dim(), train.positions());
    let mut l = vec![0.0; n * n];
    assert!(train.linear_part(&mut l));
    // Both meshes centred in their backlash, the bearings displaced and moving.
    let mut y = train.initial_state();
    let ne = train.mesh_count();
    for (k, j) in (ne..p).enumerate() {
        y[j] = 1e-7 * (1.0 + k as f64);
        y[p + j] = -1e-3 * (1.0 + k as f64);
    }
    assert!(train.gaps(0.0, &y).iter().flatten().all(|g| g.abs() < 1e-5));
    let mut f0 = vec![0.0; n];
    train.rhs(0.0, &y, &mut f0);
    // Every position's rate is its velocity.
    for i in 0..p {
        assert_eq!(l[i * n + p + i], 1.0);
    }
    let lateral = (ne..p).chain(p + ne..n);
    for j in lateral {
        let mut yj = y.clone();
        let d = 1e-9 * (1.0 + y[j].abs());
        yj[j] += d;
        let mut fj = vec![0.0; n];
        train.rhs(0.0, &yj, &mut fj);
        for i in p..n {
            let fd = (fj[i] - f0[i]) / d;
            let want = l[i * n + j];
            assert!(
                (fd - want).abs() <= 1e-5 * want.abs().max(1.0),
                "df{i}/dy{j}: {fd} vs {want}"
            );
        }
    }
}

#[test]
fn the_additive_method_agrees_with_dop853_on_a_train() {
    let train = train();
    let reference = train
        .simulate(
            &Simulation::new(0.04)
                .method(Method::Dop853)
                .rtol(1e-12)
                .atol(1e-15),
        )
        .unwrap();
    let run = train
        .simulate(
            &Simulation::new(0.04)
                .method(Method::Ark43)
                .rtol(1e-9)
                .atol(1e-12),
        )
        .unwrap();
    for m in 0..train.mesh_count() {
        let (a, b) = (run.mesh(m), reference.mesh(m));
        assert!(!b.impacts().is_empty(), "mesh {m} rattles");
        let error = a
            .dte()
            .iter()
            .zip(b.dte())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let eta = train.mesh_pair(m).half_backlash();
        // Each impact amplifies a difference: 1e-3 of the half backlash after 0.04 s.
        assert!(error < 1e-3 * eta, "mesh {m}: DTE error {error:e} m");
        assert_eq!(a.impacts().len(), b.impacts().len(), "mesh {m}");
        for (x, y) in a.impacts().iter().zip(b.impacts()) {
            assert_eq!(x.flank, y.flank);
            assert!((x.t - y.t).abs() < 1e-6, "impact at {} vs {}", x.t, y.t);
        }
    }
}
