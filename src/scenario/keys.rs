//! Where each builder parameter lives in a scenario file, and the errors re-labelled
//! with that key.

use crate::error::{Error, Result, Value};

/// Where each builder or constructor parameter lives in a scenario file.
const KEYS: &[(&str, &str)] = &[
    ("module", "gears.module"),
    ("pinion_teeth", "gears.teeth"),
    ("gear_teeth", "gears.teeth"),
    ("pressure_angle", "gears.pressure_angle_deg"),
    ("addendum_coefficient", "gears.addendum_coefficient"),
    ("contact_ratio", "gears"),
    ("pinion_inertia", "inertia.moment"),
    ("gear_inertia", "inertia.moment"),
    ("pinion_mass", "inertia.mass"),
    ("gear_mass", "inertia.mass"),
    ("k_double", "mesh.k_double"),
    ("k_single", "mesh.k_single"),
    ("damping", "mesh.damping"),
    ("half_backlash", "mesh.backlash"),
    ("smoothing", "mesh.smoothing"),
    ("exponent", "mesh.exponent"),
    ("coefficient", "friction.coefficient"),
    ("velocity", "friction.regularization"),
    ("mean_speed", "drive.mean_speed_rpm"),
    ("accel_amplitude", "drive.accel_amplitude"),
    ("excitation_frequency", "drive.excitation_hz"),
    ("initial_angle", "drive.theta_p0"),
    ("shaft_damping", "gear_load.shaft_damping"),
    ("drag_torque", "gear_load.drag_torque"),
    ("t_end", "run.t_end"),
    ("sample_rate", "run.sample_hz"),
    ("rtol", "run.rtol"),
    ("atol", "run.atol"),
    ("step", "run.rk4_step"),
    ("max_step", "run.rk4_step"),
    // The step budget is not a scenario key: the run's length is what exceeds it.
    ("max_steps", "run.t_end"),
];

/// [`key_of`] for the names of warnings, as a static string (bearing names map to theirs).
pub(super) fn static_key_of(name: &'static str) -> &'static str {
    const BEARINGS: [(&str, &str); 4] = [
        ("bearing_stiffness.pinion_x", "bearings.stiffness.pinion_x"),
        ("bearing_stiffness.gear_x", "bearings.stiffness.gear_x"),
        ("bearing_stiffness.pinion_y", "bearings.stiffness.pinion_y"),
        ("bearing_stiffness.gear_y", "bearings.stiffness.gear_y"),
    ];
    KEYS.iter()
        .chain(BEARINGS.iter())
        .find(|(n, _)| *n == name)
        .map_or(name, |(_, k)| k)
}

pub(super) fn key_of(name: &str) -> String {
    if let Some(rest) = name.strip_prefix("bearing_stiffness") {
        return format!("bearings.stiffness{rest}");
    }
    if let Some(rest) = name.strip_prefix("bearing_damping") {
        return format!("bearings.damping{rest}");
    }
    KEYS.iter()
        .find(|(n, _)| *n == name)
        .map_or_else(|| name.to_string(), |(_, k)| (*k).to_string())
}

/// Re-labels a builder or constructor error with the scenario key it came from.
pub(super) fn in_scenario(e: Error) -> Error {
    match e {
        Error::InvalidParameter {
            name,
            value,
            reason,
        } => Error::Scenario {
            key: key_of(name),
            reason: crate::error::compact_numbers(format!("{name} = {value}: {reason}")),
        },
        Error::InvalidGeometry { reason } => Error::Scenario {
            key: "gears".into(),
            reason: crate::error::compact_numbers(reason),
        },
        other => other,
    }
}

pub(super) fn check(key: &str, ok: bool, value: f64, expected: &str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::Scenario {
            key: key.into(),
            reason: format!("{} is invalid: expected {expected}", Value::from(value)),
        })
    }
}
