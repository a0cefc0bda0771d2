//! The builder, the simulation settings and the scenario loader reject bad input with
//! typed errors that name the offending value.

use geardyn::{
    ConstantStiffness, ContactModel, Error, GearGeometry, GearPair, PrescribedMotion,
    RectangularStiffness, Simulation, StiffnessModel,
};

fn rejects<T: std::fmt::Debug>(result: Result<T, Error>, expected: &str) {
    match result {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, expected),
        other => panic!("expected InvalidParameter {{ name: {expected} }}, got {other:?}"),
    }
}

#[test]
fn builder_rejects_each_bad_field() {
    let b = GearPair::builder;
    rejects(b().inertia(0.0, 1.0).build(), "pinion_inertia");
    rejects(b().inertia(1.0, f64::NAN).build(), "gear_inertia");
    rejects(b().masses(-1.0, 1.0).build(), "pinion_mass");
    rejects(b().masses(1.0, f64::INFINITY).build(), "gear_mass");
    rejects(
        b().bearing_stiffness(0.0).build(),
        "bearing_stiffness.pinion_x",
    );
    rejects(
        b().bearing_stiffness_each([1e7, 1e7, 1e7, -1.0]).build(),
        "bearing_stiffness.gear_y",
    );
    rejects(
        b().bearing_damping(-1.0).build(),
        "bearing_damping.pinion_x",
    );
    rejects(
        b().bearing_damping_each([0.0, f64::NAN, 0.0, 0.0]).build(),
        "bearing_damping.gear_x",
    );
    rejects(b().shaft_damping(-0.1).build(), "shaft_damping");
    rejects(b().drag_torque(f64::NAN).build(), "drag_torque");
    let g = GearGeometry::table1();
    rejects(RectangularStiffness::new(&g, 0.0, 6.2e8), "k_double");
    rejects(RectangularStiffness::new(&g, 10.3e8, f64::NAN), "k_single");
    rejects(ConstantStiffness::mean_of(&g, -1.0, 6.2e8), "k_double");
    rejects(ConstantStiffness::new(0.0), "stiffness");
    // A model built for another geometry than the pair's is refused by the builder.
    let other = GearGeometry::new(2e-3, 20, 48, 20f64.to_radians(), 1.0).unwrap();
    rejects(
        b().stiffness(RectangularStiffness::table1())
            .geometry(other.clone())
            .build(),
        "stiffness",
    );
    let own = RectangularStiffness::new(&other, 10.3e8, 6.2e8).unwrap();
    assert!(b().geometry(other).stiffness(own).build().is_ok());
}

/// Finite fields whose derived quantities (reciprocals, products in the equations of
/// motion, the rattle threshold) overflow are rejected, naming the field.
#[test]
fn builder_rejects_fields_whose_derived_values_overflow() {
    let b = GearPair::builder;
    rejects(b().inertia(1e308, 1e308).build(), "pinion_inertia");
    rejects(b().inertia(4.3659e-4, 1e308).build(), "gear_inertia");
    rejects(b().inertia(1e-320, 1.0).build(), "pinion_inertia");
    // The kinetic energy at the prescribed peak speed overflows.
    let fast = PrescribedMotion::new(1e4, 0.0, 30.0, 0.0).unwrap();
    rejects(
        b().inertia(1e301, 1.0).drive(fast).build(),
        "pinion_inertia",
    );
    rejects(b().inertia(1.0, 1e303).drive(fast).build(), "gear_inertia");
    rejects(b().masses(5e-324, 1.0).build(), "pinion_mass");
    rejects(b().masses(0.96, 1e308).build(), "gear_mass");
    rejects(
        b().masses(0.5, 2.88).bearing_stiffness(1e308).build(),
        "bearing_stiffness.pinion_x",
    );
    rejects(
        b().masses(0.5, 2.88)
            .bearing_damping_each([0.0, 0.0, 1e308, 0.0])
            .build(),
        "bearing_damping.pinion_y",
    );
    rejects(b().drag_torque(1e308).build(), "drag_torque");
    rejects(b().drag_torque(-1e308).build(), "drag_torque");
    rejects(b().shaft_damping(1e307).build(), "shaft_damping");
    rejects(
        b().drive(PrescribedMotion::new(1e200, 0.0, 30.0, 0.0).unwrap())
            .build(),
        "mean_speed",
    );
    let g = GearGeometry::table1();
    rejects(
        RectangularStiffness::new(&g, f64::MAX, f64::MAX),
        "k_double",
    );
    rejects(ConstantStiffness::mean_of(&g, 10.3e8, f64::MAX), "k_single");
    rejects(ConstantStiffness::new(1e16), "stiffness");
    // Large but representable loads keep the threshold finite.
    let heavy = b().drag_torque(1e300).build().unwrap();
    assert!(heavy.rattle_threshold().unwrap().is_finite());
}

/// At the extremes the constructors and the builder accept, the mesh force, the energy and
/// the pair's derived masses stay finite.
#[test]
fn the_stiffest_accepted_pair_has_finite_forces() {
    use geardyn::{CoulombFriction, DionContact, SlidingSign};
    for delta in [1.0, 4.0 / 3.0, 20.0] {
        let pair = GearPair::builder()
            .stiffness(RectangularStiffness::new(&GearGeometry::table1(), 1e15, 1e15).unwrap())
            .contact(DionContact::new(20e-6, 1e-6, delta, 1e6).unwrap())
            .friction(CoulombFriction::new(1.0, SlidingSign::Exact).unwrap())
            .build()
            .unwrap();
        let eta = pair.half_backlash();
        for (y, v) in [(3.0 * eta, 10.0), (-3.0 * eta, -10.0), (eta + 0.5e-6, 1.0)] {
            let q = [0.3, 0.0, 0.0, 0.0, y, 0.0];
            let qdot = [100.0, 40.0, 0.0, 0.0, v, 0.0];
            let f = pair.mesh_force(&q, &qdot);
            assert!(
                f.generalized.iter().chain(&f.normal).all(|x| x.is_finite()),
                "{delta}, {y}: {f:?}"
            );
        }
        assert!(pair.effective_mass().is_finite() && pair.effective_mass() > 0.0);
        let y0 = pair.initial_state();
        assert!(pair.energy(0.0, &y0).total().is_finite());
    }
}

#[test]
fn prescribed_motion_rejects_bad_values() {
    for (args, name) in [
        ((f64::NAN, 1.0, 30.0, 0.0), "mean_speed"),
        ((0.0, -1.0, 30.0, 0.0), "accel_amplitude"),
        ((0.0, 1.0, 0.0, 0.0), "excitation_frequency"),
        ((0.0, 1.0, f64::INFINITY, 0.0), "excitation_frequency"),
        ((0.0, 1.0, 30.0, f64::NAN), "initial_angle"),
    ] {
        match PrescribedMotion::new(args.0, args.1, args.2, args.3) {
            Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn simulation_rejects_bad_settings() {
    let pair = GearPair::table1();
    let bad = [
        (Simulation::new(0.0), "t_end"),
        (Simulation::new(f64::NAN), "t_end"),
        (Simulation::new(0.1).t_start(f64::NAN), "t_start"),
        (Simulation::new(0.1).sample_rate(0.0), "sample_rate"),
        (
            Simulation::new(0.1).initial_state(vec![0.0; 3]),
            "initial_state",
        ),
        (
            Simulation::new(0.1).initial_state(vec![f64::NAN; 10]),
            "initial_state",
        ),
    ];
    for (sim, name) in bad {
        match pair.simulate(&sim) {
            Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    // Tolerances outside the pair's meaningful range are the simulation's to reject.
    assert!(matches!(
        pair.simulate(&Simulation::new(0.1).rtol(-1.0)),
        Err(Error::InvalidParameter { name: "rtol", .. })
    ));
    assert!(matches!(
        pair.simulate(&Simulation::new(0.1).max_steps(10)),
        Err(Error::Integration(
            geardyn::IntegrationError::TooManySteps { .. }
        ))
    ));
}

#[cfg(feature = "serde")]
mod scenario {
    use geardyn::{Error, Scenario};

    fn paper_text() -> String {
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/scenarios/paper.toml"
        ))
        .unwrap()
    }

    fn key_of(text: &str) -> String {
        match Scenario::from_toml(text) {
            Err(Error::Scenario { key, .. }) => key,
            other => panic!("expected a scenario error, got {other:?}"),
        }
    }

    #[test]
    fn the_bundled_file_is_the_paper_case() {
        let s = Scenario::from_toml(&paper_text()).unwrap();
        assert_eq!(s, Scenario::paper());
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    }

    #[test]
    fn unknown_and_missing_keys_are_named() {
        let text = paper_text();
        let unknown = text.replace("damping = 67.0", "damping = 67.0\nviscosity = 1.0");
        assert_eq!(key_of(&unknown), "mesh.viscosity");
        let missing = text.replace("k_single = 6.2e8", "");
        assert_eq!(key_of(&missing), "mesh.k_single");
        let no_section = text.replace("[gear_load]", "[gear_loads]");
        assert!(key_of(&no_section).contains("gear_load"));
        let bad_variant = text.replace("\"time_varying\"", "\"wobbly\"");
        assert_eq!(key_of(&bad_variant), "mesh.stiffness_model");
        let wrong_type = text.replace("k_double = 10.3e8", "k_double = \"stiff\"");
        assert_eq!(key_of(&wrong_type), "mesh.k_double");
        let wrong_length = text.replace("teeth = [19, 48]", "teeth = [19]");
        assert_eq!(key_of(&wrong_length), "gears.teeth");
    }

    #[test]
    fn out_of_range_values_are_named() {
        let text = paper_text();
        for (from, to, key) in [
            ("backlash = 40e-6", "backlash = -40e-6", "mesh.backlash"),
            ("smoothing = 1e-6", "smoothing = 1e-3", "mesh.smoothing"),
            ("module = 2e-3", "module = 0.0", "gears.module"),
            ("teeth = [19, 48]", "teeth = [3, 48]", "gears.teeth"),
            ("mass = [0.96, 2.88]", "mass = [0.96, 0.0]", "inertia.mass"),
            (
                "stiffness = 6.56e7",
                "stiffness = [1e7, 1e7, -1.0, 1e7]",
                "bearings.stiffness.pinion_y",
            ),
            ("k_double = 10.3e8", "k_double = 0.0", "mesh.k_double"),
            (
                "excitation_hz = 30.0",
                "excitation_hz = -30.0",
                "drive.excitation_hz",
            ),
            ("rtol = 1e-6", "rtol = 0.0", "run.rtol"),
            ("t_end = 0.2", "t_end = -1.0", "run.t_end"),
            (
                "coefficient = 0.0",
                "coefficient = -0.1",
                "friction.coefficient",
            ),
            (
                "exponent = 1.3333333333333333",
                "exponent = 0.5",
                "mesh.exponent",
            ),
            // (2 eta)^(1 - Delta) overflows.
            (
                "exponent = 1.3333333333333333",
                "exponent = 500.0",
                "mesh.exponent",
            ),
            ("teeth = [19, 48]", "teeth = [19, 20000]", "gears.teeth"),
            (
                "coefficient = 0.0",
                "coefficient = 2.0",
                "friction.coefficient",
            ),
            ("k_double = 10.3e8", "k_double = 1e300", "mesh.k_double"),
            (
                "drag_torque = 0.0",
                "drag_torque = 1e308",
                "gear_load.drag_torque",
            ),
        ] {
            assert!(text.contains(from), "{from}");
            assert_eq!(key_of(&text.replacen(from, to, 1)), key, "{to}");
        }
        let negative_teeth = text.replace("teeth = [19, 48]", "teeth = [-19, 48]");
        assert!(key_of(&negative_teeth).starts_with("gears"));
    }

    /// The error of `text`: its key and its message.
    fn error_of(text: &str) -> (String, String) {
        match Scenario::from_toml(text) {
            Err(e @ Error::Scenario { .. }) => {
                let message = e.to_string();
                let Error::Scenario { key, .. } = e else {
                    unreachable!()
                };
                (key, message)
            }
            other => panic!("expected a scenario error, got {other:?}"),
        }
    }

    #[test]
    fn misplaced_sections_and_bad_syntax_name_the_right_key_and_place() {
        let text = paper_text();
        // A byte-order mark in front changes nothing.
        let bom = format!("\u{feff}{text}");
        assert_eq!(Scenario::from_toml(&bom).unwrap(), Scenario::paper());
        let bom_bad = format!("\u{feff}{}", text.replace("module = 2e-3", "module = 0.0"));
        assert_eq!(key_of(&bom_bad), "gears.module");
        // An array of tables where a table belongs names the section.
        let (key, message) = error_of(&text.replace("[gears]", "[[gears]]"));
        assert_eq!(key, "gears", "{message}");
        // A misspelt section names itself, once.
        let (key, message) = error_of(&text.replace("[drive]", "[drives]"));
        assert_eq!(key, "drives", "{message}");
        // A syntax error keeps its line and column.
        let (key, message) = error_of(&text.replace("k_single = 6.2e8", "k_single = 6.2e8 8"));
        assert_eq!(key, "mesh.k_single");
        let line = text
            .lines()
            .position(|l| l.starts_with("k_single"))
            .unwrap()
            + 1;
        assert!(
            message.contains(&format!("line {line}, column")),
            "{message}"
        );
        // A type error too.
        let (key, message) = error_of(&text.replace("k_double = 10.3e8", "k_double = \"x\""));
        assert_eq!(key, "mesh.k_double");
        assert!(message.contains("line "), "{message}");
    }

    #[test]
    fn error_messages_stay_short_and_print_values_compactly() {
        let text = paper_text();
        let huge = "x".repeat(100_000);
        let long_value = text.replace("\"dopri5\"", &format!("\"{huge}\""));
        let (key, message) = error_of(&long_value);
        assert_eq!(key, "run.integrator");
        assert!(message.len() < 300, "{} bytes: {message}", message.len());
        let long_key = text.replace("damping = 67.0", &format!("damping = 67.0\n{huge} = 1"));
        let (_, message) = error_of(&long_key);
        assert!(message.len() < 300, "{} bytes", message.len());
        let (_, message) = error_of(&text.replace("rtol = 1e-6", "rtol = 1.7976931348623157e308"));
        assert!(message.contains("1.7976931348623157e308"), "{message}");
        assert!(message.len() < 300, "{message}");
    }

    #[test]
    fn a_missing_file_is_an_io_error() {
        assert!(matches!(
            Scenario::from_file("no/such/file.toml"),
            Err(Error::Io { .. })
        ));
    }
}

/// The last output time lands on the end time even when `t_start + k dt` rounds past it.
#[test]
fn the_last_sample_is_at_the_end_time() {
    let pair = GearPair::table1();
    for (t0, t1, rate) in [(0.0, 0.7, 20e3), (0.1, 0.3, 20e3), (0.0, 0.01, 10e3)] {
        let r = pair
            .simulate(&Simulation::new(t1).t_start(t0).sample_rate(rate))
            .unwrap();
        let expected = ((t1 - t0) * rate).round() as usize + 1;
        assert_eq!(r.len(), expected, "{t0}..{t1} at {rate} Hz");
        assert_eq!(*r.t().last().unwrap(), t1);
    }
    assert!(matches!(
        pair.simulate(&Simulation::new(1.0).sample_rate(1e300)),
        Err(Error::InvalidParameter {
            name: "sample_rate",
            ..
        })
    ));
}

/// Custom models are checked against the pair: jumps need the pair's mesh period, and a
/// contact law's boundaries must start at contact onset.
#[test]
fn custom_models_inconsistent_with_the_pair_are_rejected() {
    #[derive(Debug)]
    struct Jumpy;
    impl geardyn::MeshStiffness for Jumpy {
        fn stiffness(&self, _: geardyn::Flank, _: f64) -> f64 {
            1e9
        }
        fn period(&self) -> Option<f64> {
            Some(1.0)
        }
        fn jump_angles(&self, _: geardyn::Flank) -> Vec<f64> {
            vec![0.5]
        }
    }
    rejects(
        GearPair::builder()
            .stiffness(StiffnessModel::custom(Jumpy))
            .build(),
        "stiffness",
    );
    #[derive(Debug)]
    struct Late;
    impl geardyn::ContactLaw for Late {
        fn half_backlash(&self) -> f64 {
            1e-5
        }
        fn force(&self, _: geardyn::Flank, _: f64, _: f64, _: f64) -> f64 {
            0.0
        }
        fn elastic_force(&self, _: geardyn::Flank, _: f64, _: f64) -> f64 {
            0.0
        }
        fn potential(&self, _: geardyn::Flank, _: f64, _: f64) -> f64 {
            0.0
        }
        fn zone_boundaries(&self) -> &[f64] {
            &[1e-6]
        }
    }
    rejects(
        GearPair::builder()
            .contact(ContactModel::custom(Late))
            .build(),
        "contact",
    );
}
