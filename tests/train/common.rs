//! Shared set-ups of the train tests.

use geardyn::GearPair;
use geardyn::train::{Body, GearTrain, Mesh};

/// The two-gear, one-mesh train with every parameter of `pair`.
pub fn train_of(pair: &GearPair) -> GearTrain {
    let [jp, jg] = pair.inertia();
    let [mp, mg] = pair.masses();
    let k = pair.bearing_stiffness(); // [pinion_x, gear_x, pinion_y, gear_y]
    let c = pair.bearing_damping();
    GearTrain::builder()
        .body(Body::new("pinion", jp).lateral_each(mp, [k[0], k[2]], [c[0], c[2]]))
        .body(
            Body::new("gear", jg)
                .lateral_each(mg, [k[1], k[3]], [c[1], c[3]])
                .drag_torque(pair.drag_torque())
                .viscous_drag(pair.shaft_damping()),
        )
        .mesh(Mesh::from_pair("pinion", "gear", pair))
        .drive("pinion", pair.drive().clone())
        .build()
        .expect("the pair's parameters make a valid train")
}
