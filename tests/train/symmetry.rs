//! Two identical idler pairs on one countershaft: with zero relative meshing phase they
//! respond identically; with half a mesh cycle between them their stiffness jumps alternate.

use geardyn::train::{Body, GearTrain, Mesh, MeshPhase, Segment, Shaft, TrainResponse};
use geardyn::{PrescribedMotion, Simulation};

fn countershaft(phase: f64) -> TrainResponse {
    let train = GearTrain::builder()
        .body(Body::new("input", 1e-4))
        .body(Body::new("c0", 2e-3))
        .body(Body::new("c1", 5e-4))
        .body(Body::new("c2", 5e-4))
        .body(Body::new("i1", 3e-4).drag_torque(0.05).viscous_drag(1e-4))
        .body(Body::new("i2", 3e-4).drag_torque(0.05).viscous_drag(1e-4))
        .shaft(
            Shaft::new("c0")
                .then(Segment::Rigid, "c1")
                .then(Segment::Rigid, "c2"),
        )
        .mesh(Mesh::new("input", "c0").phase(MeshPhase::Given(0.0)))
        .mesh(Mesh::new("c1", "i1").centre_line_angle(1.2))
        .mesh(
            Mesh::new("c2", "i2")
                .centre_line_angle(1.2)
                .phase(MeshPhase::Given(phase)),
        )
        .drive("input", PrescribedMotion::paper())
        .build()
        .unwrap();
    train
        .simulate(&Simulation::new(0.08).sample_rate(50e3))
        .unwrap()
}

/// Sample indices at which the drive-flank stiffness rises (a new tooth pair enters).
fn rising(k: &[f64]) -> Vec<usize> {
    (1..k.len()).filter(|&i| k[i] > k[i - 1] + 1e6).collect()
}

#[test]
fn in_phase_idlers_respond_identically() {
    let r = countershaft(0.0);
    let (a, b) = (r.mesh(1), r.mesh(2));
    assert!(!a.impacts().is_empty(), "the idlers rattle");
    assert_eq!(a.dte(), b.dte());
    assert_eq!(a.force_drive(), b.force_drive());
    assert_eq!(a.force_coast(), b.force_coast());
    assert_eq!(a.k_drive(), b.k_drive());
    assert_eq!(a.impacts(), b.impacts());
}

#[test]
fn half_cycle_offset_alternates_the_jumps() {
    let r = countershaft(0.5);
    let (j1, j2) = (rising(r.mesh(1).k_drive()), rising(r.mesh(2).k_drive()));
    assert!(j1.len() >= 8, "{}", j1.len());
    assert!(j2.iter().all(|i| !j1.contains(i)));
    // Between two rising jumps of one idler mesh, exactly one of the other's, about
    // halfway (the countershaft's speed fluctuates by a few per cent over a cycle).
    for w in j1.windows(2) {
        let inside: Vec<usize> = j2
            .iter()
            .copied()
            .filter(|&i| i > w[0] && i < w[1])
            .collect();
        assert_eq!(inside.len(), 1, "{w:?}");
        let frac = (inside[0] - w[0]) as f64 / (w[1] - w[0]) as f64;
        assert!((frac - 0.5).abs() < 0.1, "{frac}");
    }
    // The in-phase case has the same jumps on both meshes.
    let r0 = countershaft(0.0);
    assert_eq!(rising(r0.mesh(1).k_drive()), rising(r0.mesh(2).k_drive()));
}
