//! The countershaft transmission of the `transmission_rattle` example (and of the train
//! benchmark): an input constant-mesh pair loaded by the countershaft's drag, and three
//! unselected speed pairs whose loose gears idle on the main shaft with their own backlash
//! and drag.
//!
//! Include it with `#[path = "support/transmission.rs"] mod transmission;`.
#![allow(dead_code)]

use std::f64::consts::PI;

use geardyn::train::{Body, GearTrain, Mesh, MeshPhase, Segment, Shaft};
use geardyn::{GearGeometry, PrescribedMotion};

/// Idle speed of the engine [rpm] and the firing frequency of a four-cylinder engine at
/// that speed (two firings per revolution) [Hz].
pub const IDLE_RPM: f64 = 800.0;
pub const FIRING_HZ: f64 = 2.0 * IDLE_RPM / 60.0;

/// The idling gears: name, countershaft teeth, loose-gear teeth, loose-gear inertia
/// [kg m^2], drag torque [N m], viscous drag [N m s/rad].
pub const IDLERS: [(&str, u32, u32, f64, f64, f64); 3] = [
    ("1st", 15, 39, 1.6e-3, 0.030, 1.5e-5),
    ("2nd", 22, 34, 9.0e-4, 0.020, 1.0e-5),
    ("3rd", 28, 29, 5.0e-4, 0.012, 0.5e-5),
];

/// The transmission idling with an engine-speed fluctuation of amplitude `amplitude`
/// [rad/s^2] at the firing frequency.
pub fn transmission(amplitude: f64) -> geardyn::Result<GearTrain> {
    let module = 2.5e-3;
    let alpha = 20f64.to_radians();
    let geometry = |zp, zg| GearGeometry::new(module, zp, zg, alpha, 1.0);
    let mut builder = GearTrain::builder()
        .body(Body::new("input", 4e-3).lateral(1.5, 2e8, 300.0))
        .body(
            Body::new("counter", 2.5e-3)
                .lateral(2.0, 2e8, 300.0)
                .drag_torque(0.6)
                .viscous_drag(4e-4),
        )
        .mesh(
            Mesh::new("input", "counter")
                .name_as("constant")
                .geometry(geometry(21, 37)?)
                .centre_line_angle(-0.5 * PI),
        );
    let mut shaft = Shaft::new("counter");
    for (i, &(name, zc, zl, inertia, drag, viscous)) in IDLERS.iter().enumerate() {
        let pinion = format!("cs-{name}");
        let loose = format!("loose-{name}");
        builder = builder
            .body(Body::new(pinion.as_str(), 2e-4))
            .body(
                Body::new(loose.as_str(), inertia)
                    .drag_torque(drag)
                    .viscous_drag(viscous),
            )
            .mesh(
                Mesh::new(pinion.as_str(), loose.as_str())
                    .name_as(name)
                    .geometry(geometry(zc, zl)?)
                    .centre_line_angle(0.5 * PI)
                    .phase(MeshPhase::Given(0.37 * i as f64)),
            );
        shaft = shaft.then(Segment::Rigid, pinion);
    }
    let drive = PrescribedMotion::new(IDLE_RPM * PI / 30.0, amplitude, FIRING_HZ, 0.0)?;
    builder.shaft(shaft).drive("input", drive).build()
}
