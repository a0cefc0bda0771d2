//! A pair whose mesh stiffness comes from its teeth: it simulates, and it agrees with the
//! same pair given the equivalent stiffness table by hand.

use geardyn::{
    Flank, GearBlank, GearGeometry, GearPair, Material, MeshStiffness, PotentialEnergyStiffness,
    Simulation, StaticTransmissionError, TabulatedStiffness,
};

fn paper_pe() -> PotentialEnergyStiffness {
    let blanks = [
        GearBlank::new(0.020, 0.016).unwrap(),
        GearBlank::new(0.020, 0.040).unwrap(),
    ];
    PotentialEnergyStiffness::new(&GearGeometry::table1(), blanks, [Material::steel(); 2]).unwrap()
}

/// The PE table written out by hand as a dense `TabulatedStiffness` (a near-vertical step
/// where a pair leaves), for the same pair.
fn by_hand(k: &PotentialEnergyStiffness) -> TabulatedStiffness {
    let g = GearGeometry::table1();
    let (tm, dz) = (g.mesh_angle(), g.double_contact_angle());
    let n = 2000;
    let mut angles: Vec<f64> = (0..=n).map(|i| dz * f64::from(i) / f64::from(n)).collect();
    let mut values: Vec<f64> = angles
        .iter()
        .map(|&a| k.stiffness(Flank::Drive, a.min(dz * (1.0 - 1e-12))))
        .collect();
    for i in 0..=n {
        let a = dz + 1e-12 * tm + (tm - dz - 1e-12 * tm) * f64::from(i) / f64::from(n);
        angles.push(a);
        values.push(k.stiffness(Flank::Drive, a.min(tm * (1.0 - 1e-12))));
    }
    TabulatedStiffness::new(&g, angles, values).unwrap()
}

#[test]
fn a_pair_from_its_teeth_simulates_and_matches_its_table_given_by_hand() {
    let k = paper_pe();
    let sim = Simulation::new(0.05).sample_rate(20e3);
    let ours = GearPair::builder()
        .stiffness(k.clone())
        .build()
        .unwrap()
        .simulate(&sim)
        .unwrap();
    let hand = GearPair::builder()
        .stiffness(by_hand(&k))
        .build()
        .unwrap()
        .simulate(&sim)
        .unwrap();
    assert_eq!(ours.len(), hand.len());
    let amplitude = ours.dte().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = ours
        .dte()
        .iter()
        .zip(hand.dte())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(amplitude > 1e-6, "the pair moves: {amplitude}");
    assert!(
        worst < 1e-3 * amplitude,
        "DTE differs by {worst} m of {amplitude} m"
    );
}

#[cfg(feature = "serde")]
#[test]
fn scenario_with_a_stiffness_from_the_teeth() {
    use geardyn::Scenario;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenarios/paper.toml"
    ))
    .unwrap()
    .replace(
        "stiffness_model = \"time_varying\"",
        "stiffness_model = \"potential_energy\"",
    );
    let with_blank = format!(
        "{text}\n[material]\nyoungs_modulus = 206e9\npoisson_ratio = 0.3\ndensity = 7810.0\n\n\
         [blank]\nface_width = [0.020, 0.020]\nbore_diameter = [0.016, 0.040]\n"
    );
    let s = Scenario::from_toml(&with_blank).unwrap();
    let pair = s.pair().unwrap();
    let k = paper_pe();
    for theta in [0.0, 0.1, 0.2, 0.33] {
        let got = pair.stiffness().stiffness(Flank::Coast, theta);
        assert!((got / k.stiffness(Flank::Coast, theta) - 1.0).abs() < 1e-12);
    }
    assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    let iso =
        Scenario::from_toml(&with_blank.replace("\"potential_energy\"", "\"iso6336\"")).unwrap();
    assert!(iso.pair().is_ok());
    // without [blank]: a named error
    match Scenario::from_toml(&text).and_then(|s| s.pair()) {
        Err(geardyn::Error::Scenario { key, .. }) => assert_eq!(key, "blank"),
        other => panic!("expected a scenario error, got {other:?}"),
    }
    // a bad Poisson's ratio is named with its section
    match Scenario::from_toml(&with_blank.replace("poisson_ratio = 0.3", "poisson_ratio = 0.7"))
        .and_then(|s| s.pair())
    {
        Err(geardyn::Error::Scenario { key, .. }) => assert_eq!(key, "material.poisson_ratio"),
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

/// Tip relief lowers the force peaks at mesh entry of a loaded pair: the paper's drive
/// with a 100 N m drag on the gear, PE stiffness linearised at that load, with and without
/// a 5 um linear tip relief over 1 mm on both gears.
#[test]
fn tip_relief_lowers_the_mesh_entry_force() {
    use geardyn::analysis::relieved_mesh;
    use geardyn::{ReliefShape, TipRelief};
    let k = paper_pe();
    let g = GearGeometry::table1();
    let drag = 100.0;
    let pinion_torque = drag * g.pinion_base_radius() / g.gear_base_radius();
    let relief = TipRelief::new(5e-6, 1.0e-3, ReliefShape::Linear).unwrap();
    let sim = Simulation::new(0.15).sample_rate(200e3);
    let peak = |reliefs: [Option<&TipRelief>; 2]| {
        let (stiffness, te) = relieved_mesh(&k, reliefs, pinion_torque, 400).unwrap();
        let r = GearPair::builder()
            .stiffness(stiffness)
            .transmission_error(te)
            .drag_torque(drag)
            .build()
            .unwrap()
            .simulate(&sim)
            .unwrap();
        let from = r.t().iter().position(|&t| t >= 0.05).unwrap();
        r.force_drive()[from..]
            .iter()
            .fold(0.0f64, |m, f| m.max(*f))
    };
    let plain = peak([None, None]);
    let relieved = peak([Some(&relief), Some(&relief)]);
    eprintln!("RELIEF peak drive force: plain {plain:.1} N, relieved {relieved:.1} N");
    assert!(
        relieved < 0.9 * plain,
        "plain {plain} N, relieved {relieved} N"
    );
}

/// Geometry, blanks and material alone: inertias and masses from the blanks, the PE
/// stiffness by default.
#[test]
fn a_pair_from_geometry_blanks_and_material_alone() {
    let g = GearGeometry::table1();
    let blanks = [
        GearBlank::new(0.020, 0.016).unwrap(),
        GearBlank::new(0.020, 0.040).unwrap(),
    ];
    let steel = Material::steel();
    let pair = GearPair::builder()
        .geometry(g.clone())
        .blanks(blanks, [steel; 2])
        .build()
        .unwrap();
    let m = blanks[0].mass(&steel, 2.0 * g.pinion_pitch_radius());
    assert!((pair.masses()[0] / m - 1.0).abs() < 1e-12);
    let k = paper_pe();
    assert!(
        (pair.stiffness().stiffness(Flank::Drive, 0.01) / k.stiffness(Flank::Drive, 0.01) - 1.0)
            .abs()
            < 1e-12
    );
    let r = pair.simulate(&Simulation::new(0.02)).unwrap();
    assert!(r.dte().iter().all(|d| d.is_finite()));
}

#[cfg(feature = "serde")]
#[test]
fn scenario_with_tip_relief() {
    use geardyn::Scenario;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenarios/paper.toml"
    ))
    .unwrap()
    .replace(
        "stiffness_model = \"time_varying\"",
        "stiffness_model = \"potential_energy\"",
    );
    let base =
        format!("{text}\n[blank]\nface_width = [0.020, 0.020]\nbore_diameter = [0.016, 0.040]\n");
    let relieved = format!(
        "{base}\n[modification]\ntip_relief = [5e-6, 5e-6]\nrelief_extent = [1e-3, 1e-3]\n\
         shape = \"linear\"\nnominal_torque = 5.0\n"
    );
    let s = Scenario::from_toml(&relieved).unwrap();
    assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    let pair = s.pair().unwrap();
    let plain = Scenario::from_toml(&base).unwrap().pair().unwrap();
    // light relief softens the mesh entry (phase 0) at the nominal load
    let entry = |p: &GearPair| p.stiffness().stiffness(Flank::Drive, 1e-6);
    assert!(entry(&pair) < entry(&plain));
    match Scenario::from_toml(&relieved.replace(
        "relief_extent = [1e-3, 1e-3]",
        "relief_extent = [1e-3, 0.05]",
    ))
    .and_then(|s| s.pair())
    {
        Err(geardyn::Error::Scenario { key, .. }) => assert_eq!(key, "modification.relief_extent"),
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

/// With a static transmission error set, the contact energy is taken at the gap the
/// contact law sees, `delta_d - e_d`: a pair with a constant `e = 2 um` on both flanks,
/// its drive flank 5 um deep, stores what the same pair without the error stores 3 um deep.
#[test]
fn contact_energy_uses_the_gap_less_the_transmission_error() {
    let g = GearGeometry::table1();
    let e = 2e-6;
    let te =
        StaticTransmissionError::from_table(&g, vec![0.0, g.mesh_angle()], vec![e, e]).unwrap();
    let shifted = GearPair::builder().transmission_error(te).build().unwrap();
    let plain = GearPair::builder().build().unwrap();
    let mut y = plain.initial_state();
    y[0] = -(plain.half_backlash() + 5e-6);
    let mut y_plain = y.clone();
    y_plain[0] += e;
    let (with_te, without) = (shifted.energy(0.0, &y), plain.energy(0.0, &y_plain));
    assert!(with_te.contact[0] > 0.0);
    assert_eq!(with_te.contact[1], 0.0);
    approx::assert_relative_eq!(with_te.contact[0], without.contact[0], max_relative = 1e-12);
    // and not the energy at the raw gap
    assert!(plain.energy(0.0, &y).contact[0] > 2.0 * with_te.contact[0]);
}

/// `transition_fraction` under `"iso6336"` puts ramps of that fraction of the mesh cycle in
/// place of the ISO curve's jumps: the mid level at each jump, halfway up a ramp a quarter
/// width after it, the rectangle's levels between ramps, no stop times; any other model
/// or a ramp wider than a contact zone is an error naming the key.
#[cfg(feature = "serde")]
#[test]
fn scenario_iso_curve_with_ramped_transitions() {
    use geardyn::{Iso6336Stiffness, Material, Scenario};
    let paper = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenarios/paper.toml"
    ))
    .unwrap();
    let with = |model: &str, fraction: &str| {
        paper.replace(
            "stiffness_model = \"time_varying\"",
            &format!("stiffness_model = \"{model}\"\ntransition_fraction = {fraction}"),
        ) + "\n[blank]\nface_width = [0.020, 0.020]\nbore_diameter = [0.016, 0.016]\n"
    };
    let s = Scenario::from_toml(&with("iso6336", "0.1")).unwrap();
    assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    let pair = s.pair().unwrap();
    let g = GearGeometry::table1();
    let blank = GearBlank::new(0.020, 0.016).unwrap();
    let iso = Iso6336Stiffness::new(&g, [blank; 2], [Material::steel(); 2]).unwrap();
    let (kd, ks) = (iso.rectangular().k_double(), iso.rectangular().k_single());
    let (tm, dz) = (g.mesh_angle(), g.double_contact_angle());
    let (w, mid) = (0.1 * tm, 0.5 * (kd + ks));
    let k = pair.stiffness();
    for (theta, expected) in [
        (0.0, mid),
        (dz, mid),
        (dz + w / 4.0, 0.5 * (mid + ks)),
        (0.5 * dz, kd),
        (0.5 * (dz + tm), ks),
    ] {
        let got = k.stiffness(Flank::Drive, theta);
        assert!(
            (got / expected - 1.0).abs() < 1e-12,
            "at {theta} rad: {got} N/m, expected {expected} N/m"
        );
    }
    assert!(k.jump_angles(Flank::Drive).is_empty() && k.jump_angles(Flank::Coast).is_empty());
    let key_of = |text: String| match Scenario::from_toml(&text).and_then(|s| s.pair()) {
        Err(geardyn::Error::Scenario { key, .. }) => key,
        other => panic!("expected a scenario error, got {other:?}"),
    };
    let widest = dz.min(tm - dz) / tm;
    for bad in [
        with("potential_energy", "0.1"),
        with("time_varying", "0.1"),
        with("iso6336", "0.0"),
        with("iso6336", "-0.1"),
        with("iso6336", "nan"),
        with("iso6336", &format!("{}", 1.01 * widest)),
    ] {
        assert_eq!(key_of(bad), "mesh.transition_fraction");
    }
    assert!(Scenario::from_toml(&with("iso6336", &format!("{}", 0.99 * widest))).is_ok());
}
