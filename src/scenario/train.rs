//! Scenario files for gear trains: `[[body]]`, `[[mesh]]` and `[[shaft]]` arrays, each mesh
//! with the pair's `gears`, `mesh` (here `contact`) and `friction` sections (and, for a
//! stiffness from the teeth, its `material`, `blank` and `modification`).

use serde::{Deserialize, Serialize};

use super::parse::{schema_error, syntax_error};
use super::sections::{Drive, Friction, Gears, Mesh as MeshSection, Run};
use super::teeth::{BlankSection, MaterialSection, ModificationSection};
use super::{Scenario, keys::in_scenario};
use crate::error::{Error, Result};
use crate::pair::{PrescribedMotion, Simulation};
use crate::train::{self, GearTrain, MeshPhase, Segment};

/// One `[[body]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySection {
    /// Name the meshes and shafts refer to.
    pub name: String,
    /// Polar moment of inertia \[kg m^2\].
    pub inertia: f64,
    /// Mass \[kg\]; with it the body is laterally free (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Bearing stiffness `[X, Y]` \[N/m\] (required with `mass`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_stiffness: Option<[f64; 2]>,
    /// Bearing damping `[X, Y]` \[N s/m\] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_damping: Option<[f64; 2]>,
    /// Drag torque \[N m\] (default 0).
    #[serde(default)]
    pub drag_torque: f64,
    /// Viscous drag to ground \[N m s/rad\] (default 0).
    #[serde(default)]
    pub viscous_drag: f64,
}

/// One `[[mesh]]`: its two bodies, orientation, phase and the pair's mesh sections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshEntry {
    /// Name (optional, default `"pinion-gear"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The pinion body.
    pub pinion: String,
    /// The gear body.
    pub gear: String,
    /// Centre-line angle, pinion to gear, in the global frame \[deg\] (default: the
    /// pressure angle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_line_angle_deg: Option<f64>,
    /// Meshing phase at t = 0 \[cycles\] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<f64>,
    /// Compute the phase from this mesh instead (it must share a gear).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase_from: Option<String>,
    /// The pair's `[gears]` section.
    pub gears: Gears,
    /// The pair's `[mesh]` section: stiffness and contact law.
    pub contact: MeshSection,
    /// The pair's `[friction]` section.
    pub friction: Friction,
    /// The pair's `[material]` section, for a stiffness from the teeth (optional; default
    /// steel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSection>,
    /// The pair's `[blank]` section, for a stiffness from the teeth (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blank: Option<BlankSection>,
    /// The pair's `[modification]` section: tip relief for the PE stiffness (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modification: Option<ModificationSection>,
}

/// One `[[shaft]]`: bodies in order and the segments between them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftSection {
    /// The bodies along the shaft.
    pub bodies: Vec<String>,
    /// Torsional stiffness of each segment \[N m/rad\]; `0` marks a rigid segment.
    pub stiffness: Vec<f64>,
    /// Torsional damping of each segment \[N m s/rad\] (default 0 each).
    #[serde(default)]
    pub damping: Vec<f64>,
}

/// A train case: `drive_body`, `[[body]]`, `[[mesh]]`, optional `[[shaft]]`, the pair's
/// `[drive]` (the prescribed motion of `drive_body`) and `[run]`.
///
/// ```toml
/// drive_body = "input"
///
/// [[body]]
/// name = "input"
/// inertia = 4.3659e-4
///
/// [[body]]
/// name = "gear"
/// inertia = 8.3602e-3
/// mass = 2.88
/// bearing_stiffness = [6.56e7, 6.56e7]
/// viscous_drag = 0.025
///
/// [[mesh]]
/// pinion = "input"
/// gear = "gear"
/// centre_line_angle_deg = 20.0
/// [mesh.gears]      # the pair's [gears]
/// [mesh.contact]    # the pair's [mesh]
/// [mesh.friction]   # the pair's [friction]
/// # [mesh.material], [mesh.blank], [mesh.modification]: the pair's, optional, for
/// # stiffness_model = "potential_energy" or "iso6336"
///
/// [drive]           # the pair's [drive]
/// [run]             # the pair's [run]
/// ```
///
/// Single-pair files are [`Scenario`]s and load as before.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainScenario {
    /// The body the prescribed motion drives.
    pub drive_body: String,
    /// The bodies.
    pub body: Vec<BodySection>,
    /// The meshes.
    pub mesh: Vec<MeshEntry>,
    /// The shafts (optional).
    #[serde(default)]
    pub shaft: Vec<ShaftSection>,
    /// The prescribed motion of `drive_body`.
    pub drive: Drive,
    /// Run settings.
    pub run: Run,
}

/// Prefixes a scenario error's key with `prefix`.
fn at(prefix: String) -> impl Fn(Error) -> Error {
    move |e| match e {
        Error::Scenario { key, reason } => Error::Scenario {
            key: format!("{prefix}.{key}"),
            reason,
        },
        other => other,
    }
}

impl TrainScenario {
    /// Parses a train scenario from TOML text and checks that the train builds.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the key at fault (`mesh[1].gears.teeth`, ...), or the
    /// train builder's error.
    pub fn from_toml(text: &str) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let de = toml::Deserializer::parse(text).map_err(|e| syntax_error(text, &e))?;
        let scenario: TrainScenario =
            serde_path_to_error::deserialize(de).map_err(|e| schema_error(text, e))?;
        scenario.train()?;
        Ok(scenario)
    }

    /// The scenario as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serializes")
    }

    /// The train of this scenario.
    ///
    /// # Errors
    /// As [`TrainScenario::from_toml`].
    pub fn train(&self) -> Result<GearTrain> {
        let mut b = GearTrain::builder();
        for body in &self.body {
            let mut x = train::Body::new(body.name.as_str(), body.inertia)
                .drag_torque(body.drag_torque)
                .viscous_drag(body.viscous_drag);
            if let Some(mass) = body.mass {
                let k = body.bearing_stiffness.unwrap_or([f64::NAN; 2]);
                x = x.lateral_each(mass, k, body.bearing_damping.unwrap_or([0.0; 2]));
            }
            b = b.body(x);
        }
        // The pair's sections build the mesh models through the pair's own loader.
        let mut template = Scenario::paper();
        for (i, m) in self.mesh.iter().enumerate() {
            template.gears = m.gears.clone();
            template.mesh = m.contact.clone();
            template.friction = m.friction.clone();
            template.material = m.material.clone();
            template.blank = m.blank.clone();
            template.modification = m.modification.clone();
            let pair = template.pair().map_err(at(format!("mesh[{i}]")))?;
            let mut mesh = train::Mesh::from_pair(m.pinion.as_str(), m.gear.as_str(), &pair);
            if let Some(name) = &m.name {
                mesh = mesh.name_as(name.as_str());
            }
            if let Some(deg) = m.centre_line_angle_deg {
                mesh = mesh.centre_line_angle(deg.to_radians());
            }
            mesh = match (&m.phase_from, m.phase) {
                (Some(other), _) => mesh.phase(MeshPhase::From(other.clone())),
                (None, p) => mesh.phase(MeshPhase::Given(p.unwrap_or(0.0))),
            };
            b = b.mesh(mesh);
        }
        for (i, s) in self.shaft.iter().enumerate() {
            if s.bodies.is_empty() || s.stiffness.len() + 1 != s.bodies.len() {
                return Err(Error::Scenario {
                    key: format!("shaft[{i}].stiffness"),
                    reason: "one stiffness per segment: one fewer than the bodies".into(),
                });
            }
            let mut shaft = train::Shaft::new(s.bodies[0].as_str());
            for (k, next) in s.bodies[1..].iter().enumerate() {
                let stiffness = s.stiffness[k];
                let segment = if stiffness == 0.0 {
                    Segment::Rigid
                } else {
                    Segment::Torsional {
                        stiffness,
                        damping: s.damping.get(k).copied().unwrap_or(0.0),
                    }
                };
                shaft = shaft.then(segment, next.as_str());
            }
            b = b.shaft(shaft);
        }
        let d = &self.drive;
        let motion = PrescribedMotion::new(
            d.mean_speed_rpm * std::f64::consts::PI / 30.0,
            d.accel_amplitude,
            d.excitation_hz,
            d.theta_p0,
        )
        .map_err(in_scenario)?;
        b.drive(self.drive_body.as_str(), motion).build()
    }

    /// The run settings (the pair's `[run]`).
    ///
    /// # Errors
    /// As [`Scenario::simulation`].
    pub fn simulation(&self) -> Result<Simulation> {
        let mut s = Scenario::paper();
        s.run = self.run.clone();
        s.simulation()
    }
}
