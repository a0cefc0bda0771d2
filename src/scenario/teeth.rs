//! The optional `[material]` and `[blank]` sections, for the stiffness models computed
//! from the teeth (`stiffness_model = "potential_energy"` or `"iso6336"`).

use serde::{Deserialize, Serialize};

use super::keys::in_scenario;
use crate::error::{Error, Result};
use crate::geometry::{GearBlank, GearGeometry, Material};
use crate::stiffness::{Iso6336Stiffness, PotentialEnergyStiffness, StiffnessModel};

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

fn key(e: Error, section: &str) -> Error {
    match in_scenario(e) {
        Error::Scenario { key, reason } if !key.contains('.') => Error::Scenario {
            key: format!("{section}.{key}"),
            reason,
        },
        other => other,
    }
}

/// The stiffness model computed from the teeth: PE when `potential_energy`, else ISO.
pub(super) fn tooth_stiffness(
    potential_energy: bool,
    geometry: &GearGeometry,
    material: Option<&MaterialSection>,
    blank: Option<&BlankSection>,
) -> Result<StiffnessModel> {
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
    let model: StiffnessModel = if potential_energy {
        PotentialEnergyStiffness::new(geometry, blanks, [material; 2])
            .map_err(|e| key(e, "blank"))?
            .into()
    } else {
        Iso6336Stiffness::new(geometry, blanks, [material; 2])
            .map_err(|e| key(e, "blank"))?
            .into()
    };
    Ok(model)
}
