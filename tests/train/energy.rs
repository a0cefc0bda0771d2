//! Energy: an undamped, frictionless train (a free drive, a countershaft with a torsional
//! segment, two idlers, laterally free bodies on meshes at four orientations) conserves its
//! energy through dozens of impacts on several meshes; with damping it never gains any.

use geardyn::ode::{Method, Sampler, Solver};
use geardyn::train::{Body, GearTrain, Mesh, Segment, Shaft};
use geardyn::{ConstantStiffness, CoulombFriction, DionContact, PinionDrive, Simulation};

fn train(damping: f64) -> GearTrain {
    let mesh = |p: &str, g: &str, psi: f64| {
        Mesh::new(p, g)
            .stiffness(ConstantStiffness::new(8.8e8).unwrap())
            .contact(DionContact::new(20e-6, 1e-6, 4.0 / 3.0, 67.0 * damping).unwrap())
            .friction(CoulombFriction::none())
            .centre_line_angle(psi)
    };
    let c = 50.0 * damping;
    GearTrain::builder()
        .body(Body::new("input", 1e-4).lateral(0.5, 1e8, c))
        .body(Body::new("c0", 2e-3).lateral(1.0, 2e8, c))
        .body(Body::new("c1", 5e-4))
        .body(Body::new("c2", 4e-4).lateral(0.4, 1.5e8, c))
        .body(Body::new("i1", 3e-4).lateral(0.3, 1e8, c))
        .body(Body::new("i2", 2e-4))
        .shaft(Shaft::new("c0").then(Segment::Rigid, "c1").then(
            Segment::Torsional {
                stiffness: 5e4,
                damping: 0.01 * damping,
            },
            "c2",
        ))
        .mesh(mesh("input", "c0", 0.3))
        .mesh(mesh("c1", "i1", 1.0))
        .mesh(mesh("c2", "i2", -2.0))
        .drive("input", PinionDrive::torque(|_| 0.0))
        .build()
        .unwrap()
}

fn initial(train: &GearTrain) -> Vec<f64> {
    let mut y0 = train.initial_state_at_speed(100.0);
    let n = train.positions();
    // Relative speeds of the three meshes and the twist: the idlers fly across the backlash.
    y0[n] = 0.01;
    y0[n + 1] = 0.03;
    y0[n + 2] = -0.025;
    y0[n + 3] = 0.5;
    y0
}

/// The energies at `times` and the impacts of each mesh.
fn run(train: &GearTrain, t_end: f64) -> (Vec<f64>, Vec<usize>) {
    let y0 = initial(train);
    let times: Vec<f64> = (0..=500).map(|i| t_end * i as f64 / 500.0).collect();
    let solver = Solver::new(Method::Dopri5)
        .rtol(1e-10)
        .atol(1e-15)
        .max_steps(5_000_000);
    let mut sampler = Sampler::new(times.clone());
    solver.solve(train, 0.0, &y0, t_end, &mut sampler).unwrap();
    let energy = times
        .iter()
        .zip(sampler.states())
        .map(|(&t, y)| train.energy(t, y))
        .collect();
    let sim = Simulation::new(t_end).solver(solver).initial_state(y0);
    let r = train.simulate(&sim).unwrap();
    (
        energy,
        r.meshes().iter().map(|m| m.impacts().len()).collect(),
    )
}

#[test]
fn undamped_train_conserves_energy_through_impacts() {
    let t = train(0.0);
    let (e, impacts) = run(&t, 0.05);
    assert!(impacts.iter().sum::<usize>() >= 20, "{impacts:?}");
    assert!(
        impacts.iter().filter(|&&n| n >= 5).count() >= 2,
        "{impacts:?}"
    );
    let worst = e.iter().fold(0.0_f64, |m, x| m.max((x - e[0]).abs()));
    assert!(worst <= 1e-7 * e[0], "drift {worst:e} of {:e}", e[0]);
}

#[test]
fn damped_train_never_gains_energy() {
    let t = train(1.0);
    let (e, impacts) = run(&t, 0.05);
    assert!(impacts.iter().sum::<usize>() >= 5, "{impacts:?}");
    for w in e.windows(2) {
        assert!(w[1] <= w[0] + 1e-9 * e[0], "{} -> {}", w[0], w[1]);
    }
    assert!(e[e.len() - 1] < 0.999 * e[0]);
}
