//! The rectangular time-varying, asymmetric mesh stiffness.

use super::{MeshStiffness, check_stiffness, mean_stiffness};
use crate::error::{Error, Result};
use crate::geometry::{ContactZone, Flank, GearGeometry};
use crate::numerics::cycle_phase;

/// Rectangular time-varying mesh stiffness: `K_d` while two tooth pairs share the flank's
/// load, `K_s` while one does. With `r = theta_f mod theta_m` (the flank's phase angle within
/// the mesh cycle), `K = K_d` for `r < (sigma - 1) theta_m`, else `K_s`.
///
/// Each flank reads it at its own phase angle (drive `theta_p`, coast `phi_c - theta_p`), so
/// the two flanks jump at different pinion angles: the paper's asymmetric stiffness.
///
/// # Examples
///
/// ```
/// use geardyn::{Flank, MeshStiffness, RectangularStiffness};
///
/// let k = RectangularStiffness::table1();
/// assert!((k.stiffness(Flank::Drive, 0.0) - 10.3e8).abs() < 1e-3); // a new pair enters
/// let late = 0.9 * k.period().unwrap();
/// assert!((k.stiffness(Flank::Drive, late) - 6.2e8).abs() < 1e-3);
/// ```
///
/// # References
///
/// Chen, Shao & Lim (2012), section 2.1, eqs. 3c and 7c, Figure 3.
#[derive(Debug, Clone, PartialEq)]
pub struct RectangularStiffness {
    geometry: GearGeometry,
    k_double: f64,
    k_single: f64,
}

impl RectangularStiffness {
    /// The rectangular stiffness of `geometry` with `k_double` [N/m] in the double-tooth zone
    /// and `k_single` [N/m] in the single-tooth zone.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if either stiffness is not positive and finite, or exceeds
    /// `1e15 N/m` (real meshes are below `1e11 N/m`; stiffer ones overflow the contact force
    /// or cannot be integrated);
    /// [`Error::InvalidGeometry`] if the contact ratio is not in `(1, 2)` (the model needs a
    /// double and a single zone in every cycle).
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{GearGeometry, RectangularStiffness};
    ///
    /// let k = RectangularStiffness::new(&GearGeometry::table1(), 10.3e8, 6.2e8)?;
    /// assert!((k.mean() / 8.847068e8 - 1.0).abs() < 1e-6);
    /// assert!(RectangularStiffness::new(&GearGeometry::table1(), 0.0, 6.2e8).is_err());
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn new(geometry: &GearGeometry, k_double: f64, k_single: f64) -> Result<Self> {
        let k_double = check_stiffness("k_double", k_double)?;
        let k_single = check_stiffness("k_single", k_single)?;
        let sigma = geometry.contact_ratio();
        if !(sigma > 1.0 && sigma < 2.0) {
            return Err(Error::InvalidGeometry {
                reason: format!(
                    "contact ratio {sigma}: the rectangular stiffness needs a value in (1, 2)"
                ),
            });
        }
        Ok(RectangularStiffness {
            geometry: geometry.clone(),
            k_double,
            k_single,
        })
    }

    /// The paper's stiffness: Table 1 gears, `K_d = 10.3e8 N/m`, `K_s = 6.2e8 N/m`.
    ///
    /// # Examples
    ///
    /// ```
    /// let k = geardyn::RectangularStiffness::table1();
    /// assert!((k.k_double() - 10.3e8).abs() < 1e-3);
    /// ```
    ///
    /// # References
    ///
    /// Chen, Shao & Lim (2012), Table 1.
    pub fn table1() -> Self {
        RectangularStiffness {
            geometry: GearGeometry::table1(),
            k_double: 10.3e8,
            k_single: 6.2e8,
        }
    }

    /// Double-tooth stiffness `K_d` [N/m].
    pub fn k_double(&self) -> f64 {
        self.k_double
    }

    /// Single-tooth stiffness `K_s` [N/m].
    pub fn k_single(&self) -> f64 {
        self.k_single
    }

    /// The mean over a mesh cycle, `K_mean = K_d (sigma - 1) + K_s (2 - sigma)` [N/m]
    /// (paper eq. 16).
    pub fn mean(&self) -> f64 {
        mean_stiffness(self.geometry.contact_ratio(), self.k_double, self.k_single)
    }

    /// The geometry the stiffness was built for.
    pub fn geometry(&self) -> &GearGeometry {
        &self.geometry
    }
}

impl MeshStiffness for RectangularStiffness {
    #[inline]
    fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64 {
        let theta = self.geometry.flank_angle(flank, pinion_angle);
        match self.geometry.contact_zone(theta) {
            ContactZone::Double => self.k_double,
            ContactZone::Single => self.k_single,
        }
    }

    fn period(&self) -> Option<f64> {
        Some(self.geometry.mesh_angle())
    }

    /// Drive: `0` and `(sigma - 1) theta_m`; coast: `phi_c` and `phi_c - (sigma - 1)
    /// theta_m`, reduced into `[0, theta_m)`; ascending.
    fn jump_angles(&self, flank: Flank) -> Vec<f64> {
        zone_jump_angles(&self.geometry, flank)
    }

    fn geometry(&self) -> Option<&GearGeometry> {
        Some(&self.geometry)
    }
}

/// The pinion angles in `[0, theta_m)` where a flank's number of tooth pairs in contact
/// changes, ascending: drive `0` and `(sigma - 1) theta_m`; coast `phi_c` and
/// `phi_c - (sigma - 1) theta_m` (`docs/theory.md` section 2). Shared by every model whose
/// stiffness jumps where a tooth pair enters or leaves.
pub(crate) fn zone_jump_angles(geometry: &GearGeometry, flank: Flank) -> Vec<f64> {
    let tm = geometry.mesh_angle();
    let dz = geometry.double_contact_angle();
    let mut angles = match flank {
        Flank::Drive => vec![0.0, dz],
        Flank::Coast => {
            let pc = geometry.coast_phase();
            vec![cycle_phase(pc, tm), cycle_phase(pc - dz, tm)]
        }
    };
    angles.sort_by(f64::total_cmp);
    angles
}
