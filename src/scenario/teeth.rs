//! The optional `[material]` and `[blank]` sections, for the stiffness models computed
//! from the teeth (`stiffness_model = "potential_energy"` or `"iso6336"`).

use serde::{Deserialize, Serialize};

use super::keys::in_scenario;
use crate::analysis::relieved_mesh;
use crate::error::{Error, Result, Value};
use crate::geometry::{GearBlank, GearGeometry, Material};
use crate::stiffness::widest_transition;
use crate::stiffness::{
    Iso6336Stiffness, PotentialEnergyStiffness, ReliefShape, StaticTransmissionError,
    StiffnessModel, TabulatedStiffness, TipRelief,
};

/// `[material]`: one material for both gears (default: steel, 206 GPa, 0.3, 7810 kg/m^3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    /// Young's modulus \[Pa\].
    pub youngs_modulus: f64,
    /// Poisson's ratio [-].
    pub poisson_ratio: f64,
    /// Density \[kg/m^3\].
    pub density: f64,
}

fn default_clearance() -> f64 {
    0.25
}

/// `[blank]`: per gear `[pinion, gear]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlankSection {
    /// Face widths \[m\].
    pub face_width: [f64; 2],
    /// Bore diameters \[m\].
    pub bore_diameter: [f64; 2],
    /// Tip clearance coefficients `c` (default 0.25).
    #[serde(default = "default_clearance")]
    pub tip_clearance_coefficient: f64,
    /// Profile shift coefficients `x` (default 0; the PE model takes only 0).
    #[serde(default)]
    pub profile_shift: [f64; 2],
}

/// Relief shape of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReliefShapeName {
    /// Straight relief.
    Linear,
    /// Parabolic relief.
    Parabolic,
}

/// `[modification]`: tip relief of each gear `[pinion, gear]`, for the PE model; the
/// relieved mesh is linearised at `nominal_torque` (`analysis::relieved_mesh`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModificationSection {
    /// Tip relief amounts `C_a` \[m\].
    pub tip_relief: [f64; 2],
    /// Relief extents along the line of action from the tip \[m\].
    pub relief_extent: [f64; 2],
    /// Relief shape.
    pub shape: ReliefShapeName,
    /// Pinion torque at which the relieved mesh is linearised \[N m\].
    pub nominal_torque: f64,
}

/// Points per mesh cycle of a relieved mesh's tables.
const RELIEF_POINTS: usize = 400;

fn key(e: Error, section: &str) -> Error {
    match in_scenario(e) {
        Error::Scenario { key, reason } if !key.contains('.') => Error::Scenario {
            key: format!("{section}.{key}"),
            reason,
        },
        other => other,
    }
}

/// The stiffness model computed from the teeth: PE when `potential_energy`, else ISO, with
/// ramps of `transition` mesh cycles in place of its jumps if given.
pub(super) fn tooth_stiffness(
    potential_energy: bool,
    geometry: &GearGeometry,
    material: Option<&MaterialSection>,
    blank: Option<&BlankSection>,
    modification: Option<&ModificationSection>,
    transition: Option<f64>,
) -> Result<(StiffnessModel, Option<StaticTransmissionError>)> {
    let material = match material {
        Some(m) => Material::new(m.youngs_modulus, m.poisson_ratio, m.density)
            .map_err(|e| key(e, "material"))?,
        None => Material::steel(),
    };
    let Some(b) = blank else {
        return Err(Error::Scenario {
            key: "blank".to_string(),
            reason: "a [blank] section (face_width, bore_diameter) is needed for a stiffness \
                     computed from the teeth"
                .to_string(),
        });
    };
    let one = |j: usize| -> Result<GearBlank> {
        GearBlank::new(b.face_width[j], b.bore_diameter[j])?
            .with_tip_clearance(b.tip_clearance_coefficient)?
            .with_profile_shift(b.profile_shift[j])
    };
    let blanks = [
        one(0).map_err(|e| key(e, "blank"))?,
        one(1).map_err(|e| key(e, "blank"))?,
    ];
    if !potential_energy {
        if modification.is_some() {
            return Err(Error::Scenario {
                key: "modification".to_string(),
                reason: "tip relief needs stiffness_model = \"potential_energy\"".to_string(),
            });
        }
        let iso =
            Iso6336Stiffness::new(geometry, blanks, [material; 2]).map_err(|e| key(e, "blank"))?;
        return match transition {
            None => Ok((iso.into(), None)),
            Some(fraction) => Ok((trapezoid(&iso, geometry, fraction)?.into(), None)),
        };
    }
    let pe = PotentialEnergyStiffness::new(geometry, blanks, [material; 2])
        .map_err(|e| key(e, "blank"))?;
    let Some(m) = modification else {
        return Ok((pe.into(), None));
    };
    let shape = match m.shape {
        ReliefShapeName::Linear => ReliefShape::Linear,
        ReliefShapeName::Parabolic => ReliefShape::Parabolic,
    };
    let relief = |j: usize| TipRelief::new(m.tip_relief[j], m.relief_extent[j], shape);
    let reliefs = [
        relief(0).map_err(|e| key(e, "modification"))?,
        relief(1).map_err(|e| key(e, "modification"))?,
    ];
    let (k, te) = relieved_mesh(
        &pe,
        [Some(&reliefs[0]), Some(&reliefs[1])],
        m.nominal_torque,
        RELIEF_POINTS,
    )
    .map_err(|e| key(e, "modification"))?;
    Ok((k.into(), Some(te)))
}

/// The ISO curve `iso` with ramps `fraction` of the mesh cycle wide in place of its jumps.
fn trapezoid(
    iso: &Iso6336Stiffness,
    geometry: &GearGeometry,
    fraction: f64,
) -> Result<TabulatedStiffness> {
    let tm = geometry.mesh_angle();
    let widest = widest_transition(geometry) / tm;
    if !(fraction > 0.0 && fraction < widest) {
        return Err(Error::Scenario {
            key: "mesh.transition_fraction".to_string(),
            reason: format!(
                "expected a fraction of the mesh cycle in (0, {widest:.4}), so that a ramp fits \
                 inside each contact zone, got {}",
                Value::from(fraction)
            ),
        });
    }
    iso.trapezoidal(fraction * tm).map_err(|e| Error::Scenario {
        key: "mesh.transition_fraction".to_string(),
        reason: e.to_string(),
    })
}
