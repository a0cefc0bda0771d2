//! Open meshes: with a backlash so large that no mesh closes and a constant drive speed,
//! the idlers coast down under their drag exactly as `J omegadot = -T - c omega` says,
//! `omega(t) = (omega_0 + T / c) exp(-c t / J) - T / c`.

use approx::assert_relative_eq;
use geardyn::train::{Body, GearTrain, Mesh};
use geardyn::{DionContact, PrescribedMotion, Simulation};

#[test]
fn idlers_coast_down_as_the_closed_form_says() {
    let omega_in = 100.0;
    // The widest backlash the builder accepts: just under the 2 mm module.
    let half_backlash = 0.9e-3;
    let wide = DionContact::new(half_backlash, 1e-6, 4.0 / 3.0, 67.0).unwrap();
    let idlers = [(2.3e-3, 0.01, 2e-4), (1.5e-3, 0.02, 5e-5)]; // J, T, c
    let train = GearTrain::builder()
        .body(Body::new("in", 1e-4))
        .body(
            Body::new("i1", idlers[0].0)
                .drag_torque(idlers[0].1)
                .viscous_drag(idlers[0].2),
        )
        .body(
            Body::new("i2", idlers[1].0)
                .drag_torque(idlers[1].1)
                .viscous_drag(idlers[1].2),
        )
        .mesh(Mesh::new("in", "i1").contact(wide.clone()))
        .mesh(Mesh::new("in", "i2").contact(wide).centre_line_angle(2.0))
        .drive(
            "in",
            PrescribedMotion::new(omega_in, 0.0, 10.0, 0.0).unwrap(),
        )
        .build()
        .unwrap();
    let r = train
        .simulate(&Simulation::new(0.04).rtol(1e-10).sample_rate(1e3))
        .unwrap();
    let ratio = 19.0 / 48.0;
    for (m, &(j, torque, c)) in idlers.iter().enumerate() {
        let mesh = r.mesh(m);
        assert!(mesh.impacts().is_empty() && mesh.force_drive().iter().all(|&f| f == 0.0));
        let w0 = ratio * omega_in;
        for (i, &t) in r.t().iter().enumerate() {
            let decay = (-c * t / j).exp();
            let omega = (w0 + torque / c) * decay - torque / c;
            let theta = (w0 + torque / c) * j / c * (1.0 - decay) - torque / c * t;
            assert_relative_eq!(r.body(m + 1).omega[i], omega, max_relative = 1e-9);
            assert_relative_eq!(
                r.body(m + 1).theta[i],
                theta,
                max_relative = 1e-9,
                epsilon = 1e-12
            );
        }
        // The gap opened but stayed inside the wide backlash.
        let last = *mesh.dte().last().unwrap();
        assert!(last > 1e-4 && last < half_backlash, "{last}");
    }
}
