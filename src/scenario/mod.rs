//! Scenario files: one TOML format shared by users, the examples and the tests
//! (feature `serde`).
//!
//! [`Scenario`] is re-exported at the crate root; the section types live here.

mod keys;
mod parse;
mod sections;

pub use sections::{
    Bearings, Drive, Friction, GearLoad, Gears, Inertia, IntegratorName, LoadSharingName, Mesh,
    PerDirection, Run, StiffnessModelName,
};

use std::f64::consts::PI;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::contact::DionContact;
use crate::error::{Error, Result};
use crate::friction::{CoulombFriction, LinearRampSharing, SlidingSign, UniformSharing};
use crate::geometry::GearGeometry;
use crate::ode::Method;
use crate::pair::{GearPair, PrescribedMotion, Simulation};
use crate::stiffness::{ConstantStiffness, RectangularStiffness, StiffnessModel};
use keys::{check, in_scenario};
use parse::{schema_error, syntax_error};

/// A complete simulation case: the pair, its excitation and the run settings.
///
/// All values are SI. Every section is required unless marked optional; unknown or
/// missing keys and out-of-range values are errors naming the key
/// ([`Error::Scenario`]).
///
/// ```toml
/// [gears]
/// module = 2e-3                 # [m]
/// teeth = [19, 48]              # [pinion, gear]
/// pressure_angle_deg = 20.0
/// addendum_coefficient = 1.0
///
/// [inertia]
/// moment = [4.3659e-4, 8.3602e-3]   # [kg m^2]
/// mass = [0.96, 2.88]               # [kg]
///
/// [bearings]
/// stiffness = 6.56e7            # [N/m], one number or [pinion_x, gear_x, pinion_y, gear_y]
/// damping = 1.8e5               # [N s/m], likewise
///
/// [mesh]
/// stiffness_model = "time_varying"  # or "constant" (K_mean of k_double and k_single)
/// k_double = 10.3e8             # [N/m]
/// k_single = 6.2e8              # [N/m]
/// damping = 67.0                # [N s/m]
/// backlash = 40e-6              # [m], the full backlash (eta is half of it)
/// smoothing = 1e-6              # [m], eps
/// exponent = 1.3333333333333333 # Delta
///
/// [friction]
/// coefficient = 0.0
/// regularization = 1e-3         # [m/s]
/// load_sharing = "linear_ramp"  # or "uniform"
///
/// [drive]
/// mean_speed_rpm = 1000.0
/// accel_amplitude = 1000.0      # [rad/s^2]
/// excitation_hz = 30.0
/// theta_p0 = 0.0                # [rad], optional
///
/// [gear_load]
/// shaft_damping = 0.025         # [N m s/rad]
/// drag_torque = 0.0             # [N m]
///
/// [run]
/// t_end = 0.2                   # [s]
/// sample_hz = 20000.0
/// rtol = 1e-6
/// atol = 1e-12                  # optional
/// integrator = "dopri5"         # or "dop853", "rk4", "ark43"
/// rk4_step = 1e-6               # [s], optional, used by "rk4"
/// ```
///
/// # Examples
/// ```
/// use geardyn::Scenario;
/// let text = Scenario::paper().to_toml();
/// let scenario = Scenario::from_toml(&text)?;
/// let pair = scenario.pair()?;
/// assert_eq!(pair.geometry().gear_teeth(), 48);
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Gear geometry.
    pub gears: Gears,
    /// Inertias and masses.
    pub inertia: Inertia,
    /// Bearing supports.
    pub bearings: Bearings,
    /// Mesh stiffness and contact law.
    pub mesh: Mesh,
    /// Tooth friction.
    pub friction: Friction,
    /// Prescribed pinion motion.
    pub drive: Drive,
    /// Loads on the gear.
    pub gear_load: GearLoad,
    /// Run settings.
    pub run: Run,
}

impl Scenario {
    /// The paper's case: Table 1 parameters, `mu = 0`, 1000 rpm, `A = 1000 rad/s^2`,
    /// `f_e = 30 Hz`, time-varying stiffness, 0.2 s at `rtol = 1e-6`.
    pub fn paper() -> Self {
        Scenario {
            gears: Gears {
                module: 2e-3,
                teeth: [19, 48],
                pressure_angle_deg: 20.0,
                addendum_coefficient: 1.0,
            },
            inertia: Inertia {
                moment: [4.3659e-4, 8.3602e-3],
                mass: [0.96, 2.88],
            },
            bearings: Bearings {
                stiffness: PerDirection::All(6.56e7),
                damping: PerDirection::All(1.8e5),
            },
            mesh: Mesh {
                stiffness_model: StiffnessModelName::TimeVarying,
                k_double: 10.3e8,
                k_single: 6.2e8,
                damping: 67.0,
                backlash: 40e-6,
                smoothing: 1e-6,
                exponent: 4.0 / 3.0,
            },
            friction: Friction {
                coefficient: 0.0,
                regularization: 1e-3,
                load_sharing: LoadSharingName::LinearRamp,
            },
            drive: Drive {
                mean_speed_rpm: 1000.0,
                accel_amplitude: 1000.0,
                excitation_hz: 30.0,
                theta_p0: 0.0,
            },
            gear_load: GearLoad {
                shaft_damping: 0.025,
                drag_torque: 0.0,
            },
            run: Run {
                t_end: 0.2,
                sample_hz: 20e3,
                rtol: 1e-6,
                atol: Some(1e-12),
                integrator: IntegratorName::Dopri5,
                rk4_step: None,
            },
        }
    }

    /// Parses and validates a scenario from TOML text (a leading byte-order mark is
    /// ignored).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the key that is missing, unknown, of the wrong type or
    /// out of range, with the line and column of a syntax or type error.
    pub fn from_toml(text: &str) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let de = toml::Deserializer::parse(text).map_err(|e| syntax_error(text, &e))?;
        let scenario: Scenario =
            serde_path_to_error::deserialize(de).map_err(|e| schema_error(text, e))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Reads, parses and validates a scenario file.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; otherwise as [`Scenario::from_toml`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text)
    }

    /// The scenario as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serializes")
    }

    /// Checks every value and that the pair and run can be built.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the first invalid key.
    pub fn validate(&self) -> Result<()> {
        let m = &self.mesh;
        check(
            "mesh.backlash",
            m.backlash > 0.0 && m.backlash.is_finite(),
            m.backlash,
            "a finite positive full backlash [m]",
        )?;
        check(
            "mesh.smoothing",
            m.smoothing > 0.0 && m.smoothing < m.backlash,
            m.smoothing,
            "0 < smoothing < backlash",
        )?;
        let r = &self.run;
        check(
            "run.rtol",
            r.rtol > 0.0 && r.rtol < 1.0,
            r.rtol,
            "0 < rtol < 1",
        )?;
        if let Some(atol) = r.atol {
            check(
                "run.atol",
                atol > 0.0 && atol.is_finite(),
                atol,
                "a finite positive tolerance",
            )?;
        }
        if let Some(h) = r.rk4_step {
            check(
                "run.rk4_step",
                h > 0.0 && h.is_finite(),
                h,
                "a finite positive step [s]",
            )?;
        }
        check(
            "drive.mean_speed_rpm",
            self.drive.mean_speed_rpm.is_finite(),
            self.drive.mean_speed_rpm,
            "a finite speed",
        )?;
        let pair = self.pair()?;
        self.simulation()?.validate(&pair).map_err(in_scenario)
    }

    /// The gear pair of this scenario.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the key of the first invalid value.
    pub fn pair(&self) -> Result<GearPair> {
        let g = &self.gears;
        let geometry = GearGeometry::new(
            g.module,
            g.teeth[0],
            g.teeth[1],
            g.pressure_angle_deg.to_radians(),
            g.addendum_coefficient,
        )
        .map_err(in_scenario)?;
        let m = &self.mesh;
        let contact = DionContact::new(0.5 * m.backlash, m.smoothing, m.exponent, m.damping)
            .map_err(in_scenario)?;
        let f = &self.friction;
        let friction = CoulombFriction::new(
            f.coefficient,
            SlidingSign::Regularized {
                velocity: f.regularization,
            },
        )
        .map_err(in_scenario)?;
        let d = &self.drive;
        let motion = PrescribedMotion::new(
            d.mean_speed_rpm * PI / 30.0,
            d.accel_amplitude,
            d.excitation_hz,
            d.theta_p0,
        )
        .map_err(in_scenario)?;
        let stiffness: StiffnessModel = match m.stiffness_model {
            StiffnessModelName::TimeVarying => {
                RectangularStiffness::new(&geometry, m.k_double, m.k_single)
                    .map_err(in_scenario)?
                    .into()
            }
            StiffnessModelName::Constant => {
                ConstantStiffness::mean_of(&geometry, m.k_double, m.k_single)
                    .map_err(in_scenario)?
                    .into()
            }
        };
        let mut builder = GearPair::builder()
            .geometry(geometry)
            .stiffness(stiffness)
            .contact(contact)
            .friction(friction)
            .inertia(self.inertia.moment[0], self.inertia.moment[1])
            .masses(self.inertia.mass[0], self.inertia.mass[1])
            .bearing_stiffness_each(self.bearings.stiffness.values())
            .bearing_damping_each(self.bearings.damping.values())
            .shaft_damping(self.gear_load.shaft_damping)
            .drag_torque(self.gear_load.drag_torque)
            .drive(motion);
        builder = match f.load_sharing {
            LoadSharingName::LinearRamp => builder.load_sharing(LinearRampSharing),
            LoadSharingName::Uniform => builder.load_sharing(UniformSharing),
        };
        builder.build().map_err(in_scenario)
    }

    /// The run settings of this scenario (checked by [`Scenario::validate`], which
    /// [`Scenario::from_toml`] runs).
    ///
    /// # Errors
    /// None at present; the `Result` leaves room for settings that need checking here.
    pub fn simulation(&self) -> Result<Simulation> {
        let r = &self.run;
        let method = match r.integrator {
            IntegratorName::Dopri5 => Method::Dopri5,
            IntegratorName::Dop853 => Method::Dop853,
            IntegratorName::Rk4 => Method::Rk4 {
                step: r.rk4_step.unwrap_or(1e-6),
            },
            IntegratorName::Ark43 => Method::Ark43,
        };
        Ok(Simulation::new(r.t_end)
            .sample_rate(r.sample_hz)
            .rtol(r.rtol)
            .atol(r.atol.unwrap_or(1e-12))
            .method(method))
    }
}
