//! The builder and the simulation settings on arbitrary numbers (the raw bits of 16
//! `f64`): an error naming a parameter, or a short bounded run whose samples are finite.
#![no_main]

use geardyn::{GearPair, PrescribedMotion, Simulation};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: [u64; 16]| {
    let x = data.map(f64::from_bits);
    let pair = PrescribedMotion::new(x[0], x[1], x[2], x[3]).and_then(|drive| {
        GearPair::builder()
            .inertia(x[4], x[5])
            .masses(x[6], x[7])
            .bearing_stiffness(x[8])
            .bearing_damping(x[9])
            .shaft_damping(x[10])
            .drag_torque(x[11])
            .drive(drive)
            .build()
    });
    let pair = match pair {
        Ok(p) => p,
        Err(e) => {
            assert!(e.to_string().len() < 300, "{e}");
            return;
        }
    };
    let t_end = if x[12].abs() > 1e-3 { 1e-3 } else { x[12] };
    let sim = Simulation::new(t_end)
        .sample_rate(x[13])
        .rtol(x[14])
        .atol(x[15])
        .max_steps(20_000);
    match pair.simulate(&sim) {
        Ok(r) => {
            for s in r.samples() {
                assert_eq!(s.first_non_finite(), None, "t = {}", s.t);
            }
        }
        Err(e) => assert!(e.to_string().len() < 300, "{e}"),
    }
});
