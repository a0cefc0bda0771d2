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
