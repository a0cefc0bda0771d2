//! Hostile inputs found by random and coverage-guided campaigns: each is answered at once,
//! by a finite `Ok` or by a typed error naming the parameter, never by a NaN in an `Ok`, a
//! panic, a long run before the error or an allocation beyond the memory budget.

#[cfg(feature = "serde")]
use geardyn::Scenario;
use geardyn::ode::Method;
use geardyn::{
    Error, GearGeometry, GearPair, IntegrationError, PinionDrive, PrescribedMotion, Response,
    Sample, Simulation, TabulatedStiffness,
};

/// The bundled paper scenario.
#[cfg(feature = "serde")]
const PAPER: &str = include_str!("../../examples/scenarios/paper.toml");

/// The first non-finite column of a sample, if any.
fn non_finite(s: &Sample) -> Option<&'static str> {
    s.first_non_finite()
}

/// Asserts that every sample of `r` is finite.
fn assert_finite(r: &Response) {
    for (i, s) in r.samples().enumerate() {
        assert_eq!(non_finite(&s), None, "sample {i} at t = {}", s.t);
    }
}

/// The parameter an error names (the setting, for integration settings).
fn name_of(e: &Error) -> String {
    match e {
        Error::InvalidParameter { name, .. } => (*name).to_string(),
        Error::Scenario { key, .. } => key.clone(),
        Error::Integration(IntegrationError::InvalidSetting { name, .. }) => (*name).to_string(),
        other => panic!("expected an error naming a parameter, got {other:?}"),
    }
}

/// Asserts that `result` is an error naming `expected`, with a short message.
fn assert_names<T: std::fmt::Debug>(result: geardyn::Result<T>, expected: &str) {
    match result {
        Ok(v) => panic!("expected an error naming `{expected}`, got Ok({v:?})"),
        Err(e) => {
            assert_eq!(name_of(&e), expected, "{e}");
            assert!(e.to_string().len() < 300, "{e}");
        }
    }
}

/// Asserts the step budget's error at the start of the run.
fn assert_too_many_steps_at_start<T: std::fmt::Debug>(result: geardyn::Result<T>) {
    assert!(
        matches!(
            result,
            Err(Error::Integration(IntegrationError::TooManySteps {
                t: 0.0,
                ..
            }))
        ),
        "{result:?}"
    );
}

/// Defect 1: a huge initial pinion angle cannot resolve the mesh period (the stiffness
/// table is read at `theta mod period`, which is noise at 1e308 rad).
#[test]
fn a_huge_initial_angle_is_refused() {
    let g = GearGeometry::table1();
    let tm = g.mesh_angle();
    let table = TabulatedStiffness::new(&g, vec![0.0, tm], vec![9e8, 9e8]).unwrap();
    let drive = PrescribedMotion::new(104.7, 1000.0, 30.0, 1e308).unwrap();
    let pair = GearPair::builder().stiffness(table).drive(drive).build();
    assert_names(pair, "initial_angle");
}

/// The 34/130-tooth, torque-driven pair of the campaigns.
fn torque_pair() -> GearPair {
    let g = GearGeometry::new(
        2.2637868368671006e-3,
        34,
        130,
        0.4263878449253122,
        1.2427593056442199,
    )
    .unwrap();
    GearPair::builder()
        .geometry(g)
        .masses(0.7988, 3.1104)
        .bearing_damping(1.6126e5)
        .drag_torque(0.5456)
        .drive(PinionDrive::torque(|t| 1.2436 * (218.0 * t).sin()))
        .build()
        .unwrap()
}

/// Defect 1: an absolute tolerance of 1e300 lets the state run away between samples; the
/// sampled force or acceleration that is not finite ends the run with an error (or the
/// tolerance is refused), never an `Ok` holding inf.
#[test]
fn a_huge_atol_never_returns_non_finite_samples() {
    let sim = Simulation::new(4.682e-3).atol(1e300).contact_events(false);
    assert_names(torque_pair().simulate(&sim), "atol");
    // A relative tolerance of 1 or more is no tolerance.
    let sim = Simulation::new(4.682e-3).rtol(5.9e241);
    assert_names(torque_pair().simulate(&sim), "rtol");
}

/// Defect 2: `2 pi f_e` overflows for `f_e` above about 2.9e307.
#[test]
fn an_overflowing_excitation_frequency_is_refused() {
    assert_names(
        PrescribedMotion::new(0.0, 0.0, f64::MAX, 0.0),
        "excitation_frequency",
    );
}

/// Defect 2: the scenario key `excitation_hz = 1.7976931348623157e308` is refused.
#[cfg(feature = "serde")]
#[test]
fn an_overflowing_excitation_frequency_is_refused_in_a_scenario() {
    let text = PAPER.replace(
        "excitation_hz = 30.0",
        "excitation_hz = 1.7976931348623157e308",
    );
    assert!(text.contains("1.7976931348623157e308"));
    let e = Scenario::from_toml(&text)
        .and_then(|s| s.pair())
        .unwrap_err();
    assert_eq!(name_of(&e), "drive.excitation_hz", "{e}");
}

/// Defect 2: `C_s thetadot_g / J_g` overflows although each factor passes on its own.
#[test]
fn a_tiny_gear_inertia_under_a_fast_drive_is_refused() {
    let pair = GearPair::builder()
        .inertia(4.3659e-4, f64::MIN_POSITIVE)
        .drive(PrescribedMotion::new(2000.0, 1000.0, 30.0, 0.0).unwrap())
        .build();
    assert_names(pair, "gear_inertia");
}

/// Defect 3: an excitation frequency of 1e-52 Hz gives a pinion speed ripple `A / w` of
/// 1.5e54 rad/s: far more stop times than the step budget, refused before any is computed
/// (it tripped a debug assertion, and ran 5.4 s in release before `TooManySteps`).
#[test]
fn a_ripple_beyond_the_step_budget_is_refused_up_front() {
    let drive = PrescribedMotion::new(
        675.7112478989712,
        1022.3445630090431,
        1.1029499353089656e-52,
        2.4441809321475834,
    );
    let result = drive
        .and_then(|d| GearPair::builder().drive(d).build())
        .and_then(|p| p.simulate(&Simulation::new(9.67e-3)));
    assert!(result.is_err(), "{result:?}");
}

/// From the rerun campaign: an excitation frequency of 1.2e38 Hz with a ripple that
/// reverses the pinion (`A / w` above the mean speed) has 2.4e35 excitation cycles in 2 ms.
/// The stop times were searched one cycle at a time (the run never ended); now more cycles
/// than steps are refused before the first, under every method.
#[test]
fn more_excitation_cycles_than_steps_are_refused() {
    let drive = PrescribedMotion::new(
        3.298445478919771e-141,
        1000.0,
        1.1797479402737512e38,
        2.220446049250313e-16,
    )
    .unwrap();
    let pair = GearPair::builder().drive(drive).build().unwrap();
    for method in [Method::Dopri5, Method::Dop853, Method::Rk4 { step: 1e-6 }] {
        let sim = Simulation::new(2e-3).method(method).max_steps(20_000);
        assert_names(pair.simulate(&sim), "excitation_frequency");
    }
    // 10 kHz over 2 ms is 20 cycles: a valid fast ripple still runs.
    let drive = PrescribedMotion::new(0.0, 1e3, 1e4, 0.0).unwrap();
    let pair = GearPair::builder().drive(drive).build().unwrap();
    assert_finite(&pair.simulate(&Simulation::new(2e-3)).unwrap());
}

/// Defect 5: settings whose step budget cannot be met are refused before the first step.
#[test]
fn budgets_that_cannot_be_met_are_refused_up_front() {
    let pair = GearPair::table1();
    let sim = Simulation::new(7.5e-6)
        .max_step(2.8e-312)
        .method(Method::Dop853);
    assert_names(pair.simulate(&sim), "max_step");
    // An absolute tolerance of f64::MAX is no tolerance.
    assert_names(pair.simulate(&Simulation::new(0.01).atol(f64::MAX)), "atol");
    assert_names(
        torque_pair().simulate(&Simulation::new(0.01).atol(f64::MAX)),
        "atol",
    );
    // 1e20 rad/s passes 3e18 mesh periods in 0.01 s: 1e7 stop times that cannot fit.
    let fast = GearPair::builder()
        .drive(PrescribedMotion::new(1e20, 1000.0, 30.0, 0.0).unwrap())
        .build()
        .unwrap();
    assert_too_many_steps_at_start(fast.simulate(&Simulation::new(0.01)));
    // 1e10 rpm likewise.
    let rpm = GearPair::builder()
        .drive(PrescribedMotion::new(1e10 * std::f64::consts::PI / 30.0, 0.0, 30.0, 0.0).unwrap())
        .build()
        .unwrap();
    assert_too_many_steps_at_start(rpm.simulate(&Simulation::new(0.01)));
}

/// A mesh damping of 2e264 N s/m decays the relative motion at about 3.5e264 1/s: the
/// up-front step estimate counts it and refuses the run at once, naming the damping.
#[test]
fn a_huge_mesh_damping_is_refused_up_front() {
    let law = geardyn::DionContact::new(20e-6, 1e-6, 4.0 / 3.0, 2e264).unwrap();
    let pair = GearPair::builder().contact(law).build().unwrap();
    assert_names(pair.simulate(&Simulation::new(0.01)), "damping");
    // Under an applied torque too.
    let law = geardyn::DionContact::new(20e-6, 1e-6, 4.0 / 3.0, 2e12).unwrap();
    let pair = GearPair::builder()
        .contact(law)
        .drive(PinionDrive::torque(|_| 1.0))
        .build()
        .unwrap();
    assert_names(
        pair.simulate(&Simulation::new(0.01).max_steps(1000)),
        "damping",
    );
    // The paper's damping is far from the bearings' rate: the paper's run is unchanged.
    assert!(GearPair::table1().simulate(&Simulation::new(1e-3)).is_ok());
}

/// `k_single > k_double` and a Dion exponent outside 1 to 3/2 build and run, with a
/// warning naming the parameter.
#[test]
fn doubtful_mesh_parameters_are_warned_about() {
    let g = GearGeometry::table1();
    let swapped = geardyn::RectangularStiffness::new(&g, 6.2e8, 10.3e8).unwrap();
    let pair = GearPair::builder().stiffness(swapped).build().unwrap();
    let w = pair.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].parameter, "k_single");
    assert!(w[0].to_string().contains("stiffer than two"), "{}", w[0]);
    for (exponent, warned) in [(1.0, false), (1.5, false), (2.0, true), (10.0, true)] {
        let law = geardyn::DionContact::new(20e-6, 1e-6, exponent, 67.0).unwrap();
        let pair = GearPair::builder().contact(law).build().unwrap();
        let w = pair.warnings();
        assert_eq!(
            w.iter().any(|w| w.parameter == "exponent"),
            warned,
            "{exponent}: {w:?}"
        );
    }
    assert!(GearPair::table1().warnings().is_empty());
}

/// Defect 5: the parameters of the campaigns that ran 3-7 s each before failing.
#[test]
fn absurd_parameters_fail_at_once() {
    // f_e = 2.2e-16 Hz: A / w = 7e17 rad/s of speed ripple.
    let slow = PrescribedMotion::new(104.7, 1000.0, 2.2e-16, 0.0)
        .and_then(|d| GearPair::builder().drive(d).build())
        .and_then(|p| p.simulate(&Simulation::new(0.01)));
    assert!(slow.is_err(), "{slow:?}");
    // A module of 1e15 m.
    assert_names(GearGeometry::new(1e15, 19, 48, 0.349, 1.0), "module");
    // C_s = 5.8e82 N m s/rad builds (every derived quantity is finite) but would need
    // 1e82 explicit steps: refused before the first.
    let run =
        |b: geardyn::GearPairBuilder| b.build().and_then(|p| p.simulate(&Simulation::new(0.01)));
    assert_names(
        run(GearPair::builder().shaft_damping(5.8e82)),
        "shaft_damping",
    );
    // J_g = f64::MIN_POSITIVE likewise.
    assert_names(
        run(GearPair::builder().inertia(4.3659e-4, f64::MIN_POSITIVE)),
        "gear_inertia",
    );
    // Tiny masses are the masses' fault.
    assert_names(run(GearPair::builder().masses(1e-300, 2.88)), "pinion_mass");
    // A backlash above the module: the teeth would not mesh.
    let wide = geardyn::DionContact::new(5e-3, 1e-6, 4.0 / 3.0, 67.0).unwrap();
    assert_names(GearPair::builder().contact(wide).build(), "half_backlash");
    // A negative drag drives the gear.
    assert_names(
        GearPair::builder().drag_torque(-1e147).build(),
        "drag_torque",
    );
    assert_names(GearPair::builder().drag_torque(-1.0).build(), "drag_torque");
}
/// Defect 6: a response that would not fit the memory budget is refused before it is
/// allocated (1e9 samples of 21 columns are 168 GB); a `Simulation` option raises it.
#[test]
fn responses_beyond_the_memory_budget_are_refused() {
    let pair = GearPair::table1();
    assert_names(
        pair.simulate(&Simulation::new(0.01).sample_rate(1e9)),
        "sample_rate",
    );
    assert_names(
        pair.simulate(&Simulation::new(0.01).sample_rate(1e11)),
        "sample_rate",
    );
    // The budget is known in advance.
    let per_sample = Simulation::bytes_per_sample();
    assert!(per_sample >= 8 * 20, "{per_sample}");
    let sim = Simulation::new(0.01).sample_rate(1e9);
    assert!(sim.response_bytes() > Simulation::DEFAULT_MEMORY_BUDGET as f64);
    // Streaming keeps nothing: the budget does not apply to `simulate_with`, only the
    // sample count limit does.
    let r = pair
        .simulate(
            &Simulation::new(1e-3)
                .sample_rate(1e7)
                .memory_budget(1 << 20),
        )
        .unwrap_err();
    assert_eq!(name_of(&r), "sample_rate");
}

/// Defect 8: errors name the key the user wrote and the value in a short form.
#[cfg(feature = "serde")]
#[test]
fn scenario_errors_name_the_right_key() {
    let paper = PAPER;
    let load = |from: &str, to: &str| {
        assert!(paper.contains(from), "{from}");
        Scenario::from_toml(&paper.replacen(from, to, 1)).and_then(|s| {
            s.pair()?;
            let _ = s.simulation()?;
            Ok(s)
        })
    };
    // Tiny masses are the masses' fault, not the bearings'.
    assert_names(
        load("mass = [0.96, 2.88]", "mass = [1e-300, 2.88]"),
        "inertia.mass",
    );
    // A backlash below the smoothing is the backlash's fault.
    assert_names(load("backlash = 40e-6", "backlash = 1e-7"), "mesh.backlash");
    // A huge t_end is the end time's fault.
    assert_names(load("t_end = 0.2", "t_end = 1e300"), "run.t_end");
    // From the rerun campaign: a huge ripple amplitude was blamed on `drive` with the
    // mean speed as its value; a huge backlash on the contact exponent.
    assert_names(
        load("accel_amplitude = 1000.0", "accel_amplitude = 9.679e269"),
        "drive.accel_amplitude",
    );
    assert_names(
        load("mean_speed_rpm = 1000.0", "mean_speed_rpm = 1e160"),
        "drive.mean_speed_rpm",
    );
    assert_names(
        load("backlash = 40e-6", "backlash = 1.7976931348623157e308"),
        "mesh.backlash",
    );
    assert_names(
        load("exponent = 1.3333333333333333", "exponent = 400"),
        "mesh.exponent",
    );
    // A huge shaft damping was blamed on the gear inertia, a tiny module on the backlash
    // (which exceeds it), and a long run on the bearing damping (the fastest rate).
    assert_names(
        load("shaft_damping = 0.025", "shaft_damping = 1.5276e305"),
        "gear_load.shaft_damping",
    );
    assert_names(load("module = 2e-3", "module = 3.43e-6"), "gears.module");
    assert_names(load("t_end = 0.2", "t_end = 1957.5"), "run.t_end");
    // A line with an empty key names its section (or the top level), never `` ``.
    let e = Scenario::from_toml(&format!("= 1\n{paper}")).unwrap_err();
    assert_eq!(name_of(&e), "(top level)", "{e}");
    let e = Scenario::from_toml(&paper.replacen("[run]", "[run]\n= 1", 1)).unwrap_err();
    assert_eq!(name_of(&e), "run", "{e}");
    let e = load("t_end = 0.2", "t_end = 1e308").unwrap_err();
    assert!(
        e.to_string().len() < 300 && !e.to_string().contains("00000000"),
        "{e}"
    );
    // A renamed section and an array of tables.
    let e = Scenario::from_toml(&paper.replacen("[drive]", "[drives]", 1)).unwrap_err();
    assert!(e.to_string().len() < 300, "{e}");
    assert_ne!(name_of(&e), "drives.drives", "{e}");
    let e = Scenario::from_toml(&paper.replacen("[gears]", "[[gears]]", 1)).unwrap_err();
    assert_ne!(name_of(&e), "(top level)", "{e}");
    // A parse error keeps its line and column.
    let e = Scenario::from_toml(&paper.replacen("t_end = 0.2", "t_end = = 0.2", 1)).unwrap_err();
    assert!(e.to_string().contains("line"), "{e}");
    // From the coverage-guided loader fuzzing: a key of hundreds of short dotted parts on
    // a line with a syntax error came back whole (each part was cut, not the key).
    let dotted = format!("{}x = = 1", " .i".repeat(150));
    let e =
        Scenario::from_toml(&paper.replacen("[run]", &format!("[run]\n{dotted}"), 1)).unwrap_err();
    assert!(
        e.to_string().len() < 300,
        "{} bytes: {e}",
        e.to_string().len()
    );
    // A long string value is cut.
    let long = format!("integrator = \"{}\"", "x".repeat(100_000));
    let e = Scenario::from_toml(&paper.replacen("integrator = \"dopri5\"", &long, 1)).unwrap_err();
    assert!(e.to_string().len() < 300, "{} bytes", e.to_string().len());
}

/// Finite inputs at the edge of the limits give finite responses.
#[test]
fn edge_inputs_give_finite_responses() {
    let r = GearPair::table1().simulate(&Simulation::new(2e-3)).unwrap();
    assert_finite(&r);
}

/// A user stiffness that is NaN on the coast flank: the right-hand side never reads it
/// while the coast flank is open, but the recorded `k_coast` column would hold NaN. The
/// run ends with an error naming the column and the time.
#[test]
fn a_non_finite_sampled_output_ends_the_run() {
    use geardyn::{Flank, MeshStiffness, StiffnessModel};
    #[derive(Debug)]
    struct NanCoast;
    impl MeshStiffness for NanCoast {
        fn stiffness(&self, flank: Flank, _pinion_angle: f64) -> f64 {
            match flank {
                Flank::Drive => 8e8,
                Flank::Coast => f64::NAN,
            }
        }
    }
    let pair = GearPair::builder()
        .stiffness(StiffnessModel::custom(NanCoast))
        .build()
        .unwrap();
    match pair.simulate(&Simulation::new(1e-3)) {
        Err(Error::Integration(IntegrationError::NonFiniteOutput { column, t })) => {
            assert_eq!((column, t), ("k_coast", 0.0));
        }
        other => panic!("{:?}", other.map(|r| r.len())),
    }
    // Mid-run: NaN once the pinion has turned 0.05 rad (after about 0.5 ms).
    #[derive(Debug)]
    struct LateNan;
    impl MeshStiffness for LateNan {
        fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64 {
            match flank {
                Flank::Coast if pinion_angle > 0.05 => f64::NAN,
                _ => 8e8,
            }
        }
    }
    let late = GearPair::builder()
        .stiffness(StiffnessModel::custom(LateNan))
        .build()
        .unwrap();
    match late.simulate(&Simulation::new(2e-3)) {
        Err(Error::Integration(IntegrationError::NonFiniteOutput { column, t })) => {
            assert_eq!(column, "k_coast");
            assert!(t > 1e-4 && t < 1e-3, "{t}");
        }
        other => panic!("{:?}", other.map(|r| r.len())),
    }
    // Streaming stops the same way, before the sample reaches the observer.
    let mut seen = 0usize;
    let r = pair.simulate_with(&Simulation::new(1e-3), &mut |_: &Sample| seen += 1);
    assert!(r.is_err());
    assert_eq!(seen, 0);
}
