//! Train scenario files: `[[body]]`, `[[mesh]]`, `[[shaft]]` with the pair's sections.

use geardyn::ode::OdeSystem;
use geardyn::scenario::TrainScenario;
use geardyn::{Error, Scenario};

use crate::common::train_of;

const TWO_STAGE: &str = include_str!("../../examples/scenarios/two_stage.toml");

#[test]
fn two_stage_file_builds_runs_and_round_trips() {
    let s = TrainScenario::from_toml(TWO_STAGE).unwrap();
    let train = s.train().unwrap();
    assert_eq!(train.mesh_names(), ["stage1", "stage2"]);
    assert_eq!(train.positions(), 3 + 2); // two meshes, one twist; one lateral body
    let r = train
        .simulate(&s.simulation().unwrap().t_end(0.01))
        .unwrap();
    assert!(r.mesh(1).force_drive().last().unwrap() > &0.0);
    assert_eq!(TrainScenario::from_toml(&s.to_toml()).unwrap(), s);
    // The single-pair format is unchanged and still loads.
    assert!(Scenario::from_toml(&Scenario::paper().to_toml()).is_ok());
}

#[test]
fn a_one_mesh_train_file_is_the_pair_file() {
    let pair = Scenario::paper().pair().unwrap();
    let text = TWO_STAGE.replace("name = \"stage1\"", "name = \"only\"");
    let mut s = TrainScenario::from_toml(&text).unwrap();
    let paper = Scenario::paper();
    s.mesh.truncate(1);
    s.shaft.clear();
    s.body.truncate(2);
    s.body[0].inertia = 4.3659e-4;
    s.body[0].mass = Some(0.96);
    s.body[0].bearing_stiffness = Some([6.56e7; 2]);
    s.body[0].bearing_damping = Some([1.8e5; 2]);
    s.body[1].inertia = 8.3602e-3;
    s.body[1].mass = Some(2.88);
    s.body[1].bearing_stiffness = Some([6.56e7; 2]);
    s.body[1].bearing_damping = Some([1.8e5; 2]);
    s.body[1].viscous_drag = 0.025;
    s.body[1].drag_torque = 0.0;
    s.mesh[0].gear = "wheel1".into();
    s.mesh[0].centre_line_angle_deg = None;
    s.mesh[0].gears = paper.gears.clone();
    s.mesh[0].contact = paper.mesh.clone();
    s.mesh[0].friction = paper.friction.clone();
    s.drive = paper.drive.clone();
    let train = s.train().unwrap();
    let reference = train_of(&pair);
    let y: Vec<f64> = (0..pair.dim())
        .map(|i| 1e-6 * (2.0 + i as f64).cos())
        .collect();
    let (mut a, mut b, mut c) = (vec![0.0; y.len()], vec![0.0; y.len()], vec![0.0; y.len()]);
    pair.rhs(0.01, &y, &mut a);
    train.rhs(0.01, &y, &mut b);
    reference.rhs(0.01, &y, &mut c);
    assert_eq!(a, b);
    assert_eq!(b, c);
}

#[test]
fn bad_train_files_name_the_key() {
    let bad = TWO_STAGE.replacen("teeth = [23, 61]", "teeth = [23, 0]", 1);
    match TrainScenario::from_toml(&bad) {
        Err(Error::Scenario { key, .. }) => assert!(key.starts_with("mesh[1].gears"), "{key}"),
        other => panic!("{other:?}"),
    }
    let bad = TWO_STAGE.replacen("stiffness = [2e4]", "stiffness = [2e4, 1.0]", 1);
    assert!(
        matches!(TrainScenario::from_toml(&bad), Err(Error::Scenario { key, .. }) if key == "shaft[0].stiffness")
    );
}

/// A train mesh takes the pair's `[material]`, `[blank]` and `[modification]` sections: the
/// second stage of the two-stage file with the PE stiffness of its 23/61 teeth, the first
/// stage left rectangular; without a blank, the error names the mesh's `blank`.
#[test]
fn a_train_mesh_takes_its_stiffness_from_its_teeth() {
    use geardyn::{Flank, GearBlank, GearGeometry, Material, MeshStiffness};
    use geardyn::{PotentialEnergyStiffness, RectangularStiffness};
    let second = TWO_STAGE
        .rfind("stiffness_model = \"time_varying\"")
        .unwrap();
    let mut text = TWO_STAGE.to_string();
    text.replace_range(
        second..second + "stiffness_model = \"time_varying\"".len(),
        "stiffness_model = \"potential_energy\"",
    );
    let without_blank = text.clone();
    let text = text.replace(
        "\n[drive]\n",
        "[mesh.blank]\nface_width = [0.025, 0.025]\nbore_diameter = [0.020, 0.050]\n\n[drive]\n",
    );
    let s = TrainScenario::from_toml(&text).unwrap();
    assert_eq!(TrainScenario::from_toml(&s.to_toml()).unwrap(), s);
    let train = s.train().unwrap();
    let g2 = GearGeometry::new(3e-3, 23, 61, 20f64.to_radians(), 1.0).unwrap();
    let blanks = [
        GearBlank::new(0.025, 0.020).unwrap(),
        GearBlank::new(0.025, 0.050).unwrap(),
    ];
    let pe = PotentialEnergyStiffness::new(&g2, blanks, [Material::steel(); 2]).unwrap();
    let rect = RectangularStiffness::new(&GearGeometry::table1(), 10.3e8, 6.2e8).unwrap();
    for theta in [0.0, 0.05, 0.1, 0.2] {
        for flank in Flank::BOTH {
            let got = train.mesh_pair(1).stiffness().stiffness(flank, theta);
            assert!((got / pe.stiffness(flank, theta) - 1.0).abs() < 1e-12);
            let first = train.mesh_pair(0).stiffness().stiffness(flank, theta);
            assert_eq!(first, rect.stiffness(flank, theta));
        }
    }
    let r = train
        .simulate(&s.simulation().unwrap().t_end(0.01))
        .unwrap();
    assert!(r.mesh(1).force_drive().last().unwrap() > &0.0);
    match TrainScenario::from_toml(&without_blank).and_then(|s| s.train()) {
        Err(Error::Scenario { key, .. }) => assert_eq!(key, "mesh[1].blank"),
        other => panic!("expected a scenario error, got {other:?}"),
    }
}
