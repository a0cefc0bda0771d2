//! Bad trains are named errors: a mesh of a gear with itself, a gear on two shafts, a
//! disconnected body, an odd loop of external meshes, a missing drive.

use geardyn::train::{Body, GearTrain, GearTrainBuilder, Mesh, Segment, Shaft};
use geardyn::{Error, PrescribedMotion};

fn three() -> GearTrainBuilder {
    GearTrain::builder()
        .body(Body::new("a", 1e-4))
        .body(Body::new("b", 1e-4))
        .body(Body::new("c", 1e-4))
}

fn rejected(builder: GearTrainBuilder, expected: &str) -> String {
    match builder.build() {
        Err(Error::InvalidParameter { name, reason, .. }) => {
            assert_eq!(name, expected, "{reason}");
            reason
        }
        other => panic!("expected an error naming {expected}, got {other:?}"),
    }
}

#[test]
fn a_gear_cannot_mesh_with_itself() {
    let b = three()
        .mesh(Mesh::new("a", "a"))
        .drive("a", PrescribedMotion::paper());
    assert!(rejected(b, "mesh").contains("itself"));
}

#[test]
fn a_gear_sits_on_one_shaft() {
    let b = three()
        .mesh(Mesh::new("a", "b"))
        .shaft(Shaft::new("b").then(Segment::Rigid, "c"))
        .shaft(Shaft::new("c").then(Segment::Rigid, "a"))
        .drive("a", PrescribedMotion::paper());
    assert!(rejected(b, "shaft.body").contains("two shafts"));
}

#[test]
fn a_disconnected_body_is_named() {
    let b = three()
        .mesh(Mesh::new("a", "b"))
        .drive("a", PrescribedMotion::paper());
    match b.build() {
        Err(Error::InvalidParameter { name, value, .. }) => {
            assert_eq!(name, "body");
            assert_eq!(value.to_string(), "\"c\"");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_odd_loop_contradicts_the_rotation_senses() {
    // Three gears each meshing with the other two: every external mesh reverses the
    // sense, so around the triangle the senses cannot agree.
    let b = three()
        .mesh(Mesh::new("a", "b"))
        .mesh(Mesh::new("b", "c"))
        .mesh(Mesh::new("c", "a"))
        .drive("a", PrescribedMotion::paper());
    assert!(rejected(b, "mesh").contains("contradicting rotation senses"));
}

#[test]
fn a_drive_is_required() {
    let b = three().mesh(Mesh::new("a", "b")).mesh(Mesh::new("b", "c"));
    rejected(b, "drive");
}

#[test]
fn unknown_names_and_bad_values_are_named() {
    let b = three()
        .mesh(Mesh::new("a", "x"))
        .drive("a", PrescribedMotion::paper());
    rejected(b, "mesh.gear");
    let b = three()
        .mesh(Mesh::new("a", "b"))
        .mesh(Mesh::new("b", "c"))
        .drive("z", PrescribedMotion::paper());
    rejected(b, "drive");
    let b = GearTrain::builder()
        .body(Body::new("a", -1.0))
        .body(Body::new("b", 1e-4))
        .mesh(Mesh::new("a", "b"))
        .drive("a", PrescribedMotion::paper());
    rejected(b, "body.inertia");
    let b = three()
        .mesh(Mesh::new("a", "b"))
        .shaft(Shaft::new("b").then(Segment::Rigid, "a"))
        .drive("a", PrescribedMotion::paper());
    assert!(rejected(b, "mesh").contains("turn as one"));
}
