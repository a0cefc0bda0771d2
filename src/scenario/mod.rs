//! Scenario files: one TOML format shared by users, the examples and the tests
//! (feature `serde`).
//!
//! [`Scenario`] is re-exported at the crate root; the section types live here.

mod keys;
mod parse;
mod sections;
mod teeth;
mod train;

pub use sections::{
    Bearings, Drive, Friction, GearLoad, Gears, Inertia, IntegratorName, LoadSharingName, Mesh,
    PerDirection, Run, StiffnessModelName,
};
pub use teeth::{BlankSection, MaterialSection, ModificationSection, ReliefShapeName};
pub use train::{BodySection, MeshEntry, ShaftSection, TrainScenario};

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
use parse::{schema_error, schema_error_at, syntax_error};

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
/// stiffness_model = "time_varying"  # or "constant" (K_mean of k_double and k_single),
///                                   # "potential_energy" or "iso6336" (from [blank])
/// k_double = 10.3e8             # [N/m]
/// k_single = 6.2e8              # [N/m]
/// damping = 67.0                # [N s/m]
/// backlash = 40e-6              # [m], the full backlash (eta is half of it)
/// smoothing = 1e-6              # [m], eps
/// exponent = 1.3333333333333333 # Delta
/// # transition_fraction = 0.1   # optional, "iso6336" only: ramps of this fraction of the
///                               # mesh cycle in place of the stiffness jumps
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
    /// Gear material, for a stiffness from the teeth (optional; default steel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSection>,
    /// Gear blanks, for a stiffness from the teeth (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blank: Option<BlankSection>,
    /// Tip relief, for the potential-energy stiffness (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modification: Option<ModificationSection>,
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
                transition_fraction: None,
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
            material: None,
            blank: None,
            modification: None,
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

    /// Reads and validates a scenario from any serde deserializer that yields the structure
    /// of the TOML format (sections as maps, arrays as sequences): a `toml::Value`, a JSON
    /// value, or the objects of a scripting language, as the Python package does with a
    /// dict.
    ///
    /// # Examples
    /// ```
    /// use geardyn::Scenario;
    /// let value = toml::Value::try_from(Scenario::paper()).unwrap();
    /// assert_eq!(Scenario::from_deserializer(value)?, Scenario::paper());
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the key that is missing, unknown, of the wrong type or
    /// out of range (as [`Scenario::from_toml`], without a line and column).
    pub fn from_deserializer<'de, D>(deserializer: D) -> Result<Self>
    where
        D: serde::Deserializer<'de>,
        D::Error: std::fmt::Display,
    {
        let scenario: Scenario = serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let path = e.path().to_string();
            // The message's first line: deserializers of values (such as `toml::Value`)
            // append the path, which the error gives as its key anyway.
            let message = e.into_inner().to_string();
            schema_error_at(&path, message.lines().next().unwrap_or(""), "")
        })?;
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
            m.smoothing > 0.0 && m.smoothing.is_finite(),
            m.smoothing,
            "a finite positive smoothing [m]",
        )?;
        // Smoothing and backlash are compared: blame the one further (by ratio) from the
        // paper's value, 1 um and 40 um.
        let off = |v: f64, paper: f64| (v / paper).ln().abs();
        let (key, value) = if off(m.backlash, 40e-6) > off(m.smoothing, 1e-6) {
            ("mesh.backlash", m.backlash)
        } else {
            ("mesh.smoothing", m.smoothing)
        };
        check(key, m.smoothing < m.backlash, value, "smoothing < backlash")?;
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
        if m.transition_fraction.is_some() && m.stiffness_model != StiffnessModelName::Iso6336 {
            return Err(Error::Scenario {
                key: "mesh.transition_fraction".to_string(),
                reason: "ramped transitions need stiffness_model = \"iso6336\"".to_string(),
            });
        }
        let mut excitation = None;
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
            StiffnessModelName::PotentialEnergy | StiffnessModelName::Iso6336 => {
                let (k, te) = teeth::tooth_stiffness(
                    m.stiffness_model == StiffnessModelName::PotentialEnergy,
                    &geometry,
                    self.material.as_ref(),
                    self.blank.as_ref(),
                    self.modification.as_ref(),
                    m.transition_fraction,
                )?;
                excitation = te;
                k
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
        if let Some(te) = excitation {
            builder = builder.transmission_error(te);
        }
        builder = match f.load_sharing {
            LoadSharingName::LinearRamp => builder.load_sharing(LinearRampSharing),
            LoadSharingName::Uniform => builder.load_sharing(UniformSharing),
        };
        builder.build().map_err(in_scenario)
    }

    /// Readable warnings about doubtful but valid values ([`GearPair::warnings`] and
    /// [`Simulation::warnings`], with the parameter renamed to its scenario key), and a
    /// `run.rk4_step` that the chosen integrator ignores.
    ///
    /// # Errors
    /// As [`Scenario::pair`] and [`Scenario::simulation`].
    ///
    /// # Examples
    /// ```
    /// let mut s = geardyn::Scenario::paper();
    /// assert!(s.warnings()?.is_empty());
    /// s.run.rk4_step = Some(1e-6);
    /// assert_eq!(s.warnings()?[0].parameter, "run.rk4_step");
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn warnings(&self) -> Result<Vec<crate::pair::Warning>> {
        let mut out = self.pair()?.warnings();
        out.extend(self.simulation()?.warnings());
        for w in &mut out {
            w.parameter = keys::static_key_of(w.parameter);
        }
        if let (Some(step), false) = (
            self.run.rk4_step,
            self.run.integrator == IntegratorName::Rk4,
        ) {
            out.push(crate::pair::Warning {
                parameter: "run.rk4_step",
                value: step,
                message: "ignored: the integrator is not \"rk4\"".into(),
            });
        }
        Ok(out)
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
