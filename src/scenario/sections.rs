//! The sections of a scenario file, one type each.

use serde::{Deserialize, Serialize};

/// `[gears]`: standard involute spur geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gears {
    /// Module \[m\].
    pub module: f64,
    /// Teeth `[pinion, gear]`.
    pub teeth: [u32; 2],
    /// Pressure angle \[deg\].
    pub pressure_angle_deg: f64,
    /// Addendum coefficient.
    pub addendum_coefficient: f64,
}

/// `[inertia]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// Moments of inertia `[pinion, gear]` \[kg m^2\].
    pub moment: [f64; 2],
    /// Masses `[pinion, gear]` \[kg\].
    pub mass: [f64; 2],
}

/// One value for all four lateral bearing directions, or one per direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerDirection {
    /// The same value in all four directions.
    All(f64),
    /// `[pinion_x, gear_x, pinion_y, gear_y]`.
    Each([f64; 4]),
}

impl PerDirection {
    /// The four values `[pinion_x, gear_x, pinion_y, gear_y]`.
    pub fn values(self) -> [f64; 4] {
        match self {
            PerDirection::All(v) => [v; 4],
            PerDirection::Each(v) => v,
        }
    }
}

/// `[bearings]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bearings {
    /// Stiffness \[N/m\].
    pub stiffness: PerDirection,
    /// Damping \[N s/m\].
    pub damping: PerDirection,
}

/// The mesh stiffness model of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StiffnessModelName {
    /// Rectangular, time-varying and asymmetric.
    TimeVarying,
    /// The time-invariant `K_mean`.
    Constant,
    /// Potential-energy stiffness from the teeth (needs `[blank]`; `k_double`, `k_single`
    /// are not used).
    PotentialEnergy,
    /// ISO 6336-1 method B stiffness from the teeth (needs `[blank]`).
    Iso6336,
}

/// `[mesh]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// Stiffness model.
    pub stiffness_model: StiffnessModelName,
    /// Double-tooth stiffness \[N/m\].
    pub k_double: f64,
    /// Single-tooth stiffness \[N/m\].
    pub k_single: f64,
    /// Mesh damping `C_m` \[N s/m\].
    pub damping: f64,
    /// Full backlash \[m\] (`eta` is half of it).
    pub backlash: f64,
    /// Smoothing zone `eps` \[m\].
    pub smoothing: f64,
    /// Contact exponent `Delta`.
    pub exponent: f64,
    /// Width of the linear ramps that replace the jumps of the `"iso6336"` curve, as a
    /// fraction of the mesh cycle (optional; absent: the rectangular curve with jumps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transition_fraction: Option<f64>,
}

/// Load sharing of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadSharingName {
    /// [`LinearRampSharing`](crate::friction::LinearRampSharing).
    LinearRamp,
    /// [`UniformSharing`](crate::friction::UniformSharing).
    Uniform,
}

/// `[friction]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// Coulomb coefficient `mu`.
    pub coefficient: f64,
    /// Regularization velocity of the sliding sign \[m/s\].
    pub regularization: f64,
    /// Load sharing.
    pub load_sharing: LoadSharingName,
}

/// `[drive]`: prescribed pinion motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    /// Mean pinion speed \[rpm\].
    pub mean_speed_rpm: f64,
    /// Acceleration amplitude `A` \[rad/s^2\].
    pub accel_amplitude: f64,
    /// Excitation frequency `f_e` \[Hz\].
    pub excitation_hz: f64,
    /// Pinion angle at `t = 0` \[rad\] (optional, 0).
    #[serde(default)]
    pub theta_p0: f64,
}

/// `[gear_load]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearLoad {
    /// Gear-shaft damping `C_s` \[N m s/rad\].
    pub shaft_damping: f64,
    /// Constant drag torque `T_s` \[N m\].
    pub drag_torque: f64,
}

/// Integrator of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorName {
    /// Dormand-Prince 5(4).
    Dopri5,
    /// DOP853.
    Dop853,
    /// Classical RK4 at a fixed step (`run.rk4_step`).
    Rk4,
    /// The additive (IMEX) ARK4(3)6L\[2\]SA, implicit in the pair's linear part.
    Ark43,
}

/// `[run]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// End time \[s\].
    pub t_end: f64,
    /// Output sample rate \[Hz\].
    pub sample_hz: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (optional, 1e-12).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Integrator.
    pub integrator: IntegratorName,
    /// Fixed step of `rk4` \[s\] (optional, 1e-6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rk4_step: Option<f64>,
}
