//! The potential-energy (PE) mesh stiffness, computed once from the teeth into a periodic
//! table per mesh cycle.

use super::rectangular::zone_jump_angles;
use super::tooth::{ToothProfile, hertzian_stiffness};
use super::{MeshStiffness, stiffness_problem};
use crate::error::{Error, Result};
use crate::geometry::{Flank, GearBlank, GearGeometry, Material};
use crate::numerics::cycle_phase_inv;

/// Default number of table points in each contact zone of the mesh cycle.
pub const DEFAULT_ZONE_POINTS: usize = 65;

/// One mesh cycle sampled uniformly in each zone: the double-tooth zone `[0, dz]` and the
/// single-tooth zone `[dz, theta_m]`, so that the jump where a pair leaves is exact.
#[derive(Debug, Clone, PartialEq)]
struct ZonedTable {
    period: f64,
    inv_period: f64,
    split: f64,
    double: Vec<f64>,
    single: Vec<f64>,
    inv_h_double: f64,
    inv_h_single: f64,
}

impl ZonedTable {
    fn new(period: f64, split: f64, n: usize, mut f: impl FnMut(f64, bool) -> f64) -> Self {
        let hd = split / (n - 1) as f64;
        let hs = (period - split) / (n - 1) as f64;
        let double = (0..n).map(|i| f(i as f64 * hd, true)).collect();
        let single = (0..n).map(|i| f(split + i as f64 * hs, false)).collect();
        ZonedTable {
            period,
            inv_period: 1.0 / period,
            split,
            double,
            single,
            inv_h_double: 1.0 / hd,
            inv_h_single: 1.0 / hs,
        }
    }

    #[inline]
    fn eval(&self, angle: f64) -> f64 {
        let r = cycle_phase_inv(angle, self.period, self.inv_period);
        let (values, t) = if r < self.split {
            (&self.double, r * self.inv_h_double)
        } else {
            (&self.single, (r - self.split) * self.inv_h_single)
        };
        let i = (t as usize).min(values.len() - 2);
        let f = t - i as f64;
        values[i] + (values[i + 1] - values[i]) * f
    }
}

/// Potential-energy mesh stiffness of a spur pair, from its teeth: each tooth pair is the
/// two teeth's bending, shear, axial and fillet-foundation compliances
/// ([`ToothProfile::compliance`]) in series with the Hertzian contact, and the mesh is
/// the sum over the pairs in contact at each roll angle.
///
/// The single-pair curve is a function of the contact position `s` on the line of action
/// (pinion pressure angle `atan(s / R_pb)`, gear pressure angle `atan((L_T - s) / R_gb)`).
/// Both flanks come from the same curve: a flank at its own phase angle `theta_f` (see
/// [`GearGeometry::flank_angle`]) has pairs at `s_a + (theta_f mod theta_m) R_pb + k
/// lambda` (as [`GearGeometry::contact_pairs`]), so the coast flank is the drive curve
/// placed by the coast phase `phi_c`. The mesh curve is computed once, at
/// construction, into a table uniform in each contact zone (`points` per zone), read by
/// linear interpolation on the hot path; it jumps where a pair enters (phase 0) and
/// leaves (phase `(sigma - 1) theta_m`), and [`MeshStiffness::jump_angles`] says where.
///
/// # Examples
///
/// ```
/// use geardyn::{Flank, GearBlank, GearGeometry, Material, MeshStiffness, PotentialEnergyStiffness};
///
/// let g = GearGeometry::table1();
/// let blank = GearBlank::new(0.0254, 0.020)?;
/// let k = PotentialEnergyStiffness::new(&g, [blank; 2], [Material::steel(); 2])?;
/// let double = k.stiffness(Flank::Drive, 0.1 * g.mesh_angle());
/// let single = k.stiffness(Flank::Drive, 0.8 * g.mesh_angle());
/// assert!(double > 1.4 * single);
/// # Ok::<(), geardyn::Error>(())
/// ```
///
/// # References
///
/// Yang & Lin (1987), Tian (2004), Chen & Shao (2011), Ma et al. (2014), Sainsot, Velex &
/// Duverger (2004); `docs/theory.md`, section 10.
#[derive(Debug, Clone, PartialEq)]
pub struct PotentialEnergyStiffness {
    geometry: GearGeometry,
    /// The teeth `[pinion, gear]`, boxed: only construction and the exact evaluations
    /// read them, and they would make the stiffness model enum large.
    teeth: Box<[ToothProfile; 2]>,
    hertz: f64,
    table: ZonedTable,
}

impl PotentialEnergyStiffness {
    /// The PE stiffness of `geometry` with the blanks and materials `[pinion, gear]`, with
    /// [`DEFAULT_ZONE_POINTS`] table points per contact zone.
    ///
    /// # Errors
    ///
    /// Every error of [`ToothProfile::new`] for either gear (bore reaching the root circle,
    /// cutter tip radius too large, profile shift, undercut);
    /// [`Error::InvalidGeometry`] if the involute of a tooth does not reach down to where
    /// the mate's tip contacts it (contact on the fillet).
    pub fn new(
        geometry: &GearGeometry,
        blanks: [GearBlank; 2],
        materials: [Material; 2],
    ) -> Result<Self> {
        Self::with_points(geometry, blanks, materials, DEFAULT_ZONE_POINTS)
    }

    /// As [`PotentialEnergyStiffness::new`] with `points` table points per contact zone
    /// (at least 2). The linear interpolation error falls as `points^-2`; 65 points keep
    /// it below `2e-5` relative for the paper's gears (tested), 17 below `3e-4`.
    ///
    /// # Errors
    ///
    /// As [`PotentialEnergyStiffness::new`]; [`Error::InvalidParameter`] named `points`
    /// when fewer than 2.
    pub fn with_points(
        geometry: &GearGeometry,
        blanks: [GearBlank; 2],
        materials: [Material; 2],
        points: usize,
    ) -> Result<Self> {
        if points < 2 {
            return Err(Error::invalid(
                "points",
                points as f64,
                "expected at least 2 table points per contact zone",
            ));
        }
        let (m, a, ha) = (
            geometry.module(),
            geometry.pressure_angle(),
            geometry.addendum_coefficient(),
        );
        let pinion =
            ToothProfile::new(m, geometry.pinion_teeth(), a, ha, &blanks[0], &materials[0])?;
        let gear = ToothProfile::new(m, geometry.gear_teeth(), a, ha, &blanks[1], &materials[1])?;
        let (sa, sd, lt) = (
            geometry.start_of_contact(),
            geometry.end_of_contact(),
            geometry.line_of_action_length(),
        );
        let pinion_lowest = (sa / geometry.pinion_base_radius()).atan();
        let gear_lowest = ((lt - sd) / geometry.gear_base_radius()).atan();
        for (name, lowest, tooth) in [
            ("pinion", pinion_lowest, &pinion),
            ("gear", gear_lowest, &gear),
        ] {
            if lowest < tooth.start_pressure_angle() {
                return Err(Error::InvalidGeometry {
                    reason: format!(
                        "the {name}'s involute starts at pressure angle {} rad, above the \
                         lowest contact point ({lowest} rad): the mate's tip would touch the \
                         fillet",
                        tooth.start_pressure_angle()
                    ),
                });
            }
        }
        let width = blanks[0].face_width().min(blanks[1].face_width());
        let hertz = hertzian_stiffness(width, &materials[0], &materials[1]);
        let mut model = PotentialEnergyStiffness {
            geometry: geometry.clone(),
            teeth: Box::new([pinion, gear]),
            hertz,
            table: ZonedTable::new(1.0, 0.5, 2, |_, _| 0.0),
        };
        let (rpb, lambda) = (geometry.pinion_base_radius(), geometry.base_pitch());
        let table = ZonedTable::new(
            geometry.mesh_angle(),
            geometry.double_contact_angle(),
            points,
            |r, double| {
                let s = sa + r * rpb;
                let older = if double {
                    model.single_pair(s + lambda)
                } else {
                    0.0
                };
                model.single_pair(s) + older
            },
        );
        if let Some(&bad) = table
            .double
            .iter()
            .chain(&table.single)
            .find(|&&v| stiffness_problem(v).is_some())
        {
            return Err(Error::invalid(
                "stiffness",
                bad,
                "the computed mesh stiffness is not a positive, finite value below 1e15 N/m",
            ));
        }
        model.table = table;
        Ok(model)
    }

    /// Stiffness [N/m] of one tooth pair in contact at `s` \[m\] from the pinion's
    /// tangency point T1, computed from the integrals (not the table).
    pub fn single_pair(&self, s: f64) -> f64 {
        let g = &self.geometry;
        let ap = (s / g.pinion_base_radius()).atan();
        let ag = ((g.line_of_action_length() - s) / g.gear_base_radius()).atan();
        1.0 / (1.0 / self.hertz
            + self.teeth[0].compliance(ap).total()
            + self.teeth[1].compliance(ag).total())
    }

    /// The mesh stiffness [N/m] at a flank phase angle `theta_f` \[rad\], summed from
    /// [`PotentialEnergyStiffness::single_pair`] over the pairs in contact (not the table).
    pub fn mesh_exact(&self, flank_angle: f64) -> f64 {
        let pairs = self.geometry.contact_pairs(flank_angle);
        pairs.positions().iter().map(|&s| self.single_pair(s)).sum()
    }

    /// The pinion's tooth.
    pub fn pinion_tooth(&self) -> &ToothProfile {
        &self.teeth[0]
    }

    /// The gear's tooth.
    pub fn gear_tooth(&self) -> &ToothProfile {
        &self.teeth[1]
    }

    /// The Hertzian contact stiffness `k_h` [N/m] of one pair.
    pub fn hertzian(&self) -> f64 {
        self.hertz
    }

    /// Number of table points per contact zone.
    pub fn points(&self) -> usize {
        self.table.double.len()
    }

    /// Means of the tabulated curve over the double- and the single-tooth zone and over
    /// the whole cycle [N/m] (trapezoidal rule on the table).
    pub fn means(&self) -> (f64, f64, f64) {
        let avg = |v: &[f64]| {
            let n = v.len() - 1;
            (v[1..n].iter().sum::<f64>() + 0.5 * (v[0] + v[n])) / n as f64
        };
        let (d, s) = (avg(&self.table.double), avg(&self.table.single));
        let sigma = self.geometry.contact_ratio();
        (d, s, d * (sigma - 1.0) + s * (2.0 - sigma))
    }
}

impl MeshStiffness for PotentialEnergyStiffness {
    #[inline]
    fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64 {
        self.table
            .eval(self.geometry.flank_angle(flank, pinion_angle))
    }

    fn period(&self) -> Option<f64> {
        Some(self.geometry.mesh_angle())
    }

    /// As the rectangular model: drive `0` and `(sigma - 1) theta_m`; coast `phi_c` and
    /// `phi_c - (sigma - 1) theta_m`, reduced into `[0, theta_m)`; ascending.
    fn jump_angles(&self, flank: Flank) -> Vec<f64> {
        zone_jump_angles(&self.geometry, flank)
    }

    fn geometry(&self) -> Option<&GearGeometry> {
        Some(&self.geometry)
    }
}
