//! The involute spur gear pair.

use super::flank::{ContactPairs, ContactZone, Flank};
use crate::error::{Error, Result, Value};
use crate::numerics::cycle_phase_inv;
use std::f64::consts::PI;

/// Geometry of a standard involute spur gear pair (no profile shift, standard centre
/// distance), with everything the dynamic model derives from it.
///
/// All lengths \[m\], angles \[rad\]. Build it with [`GearGeometry::new`] (validated) or take the
/// paper's gears with [`GearGeometry::table1`].
///
/// # Examples
///
/// ```
/// use geardyn::GearGeometry;
///
/// let g = GearGeometry::table1();
/// assert!((g.contact_ratio() - 1.645626).abs() < 1e-6);
/// assert!((g.base_pitch() - 5.904263e-3).abs() < 1e-9);
/// ```
///
/// # References
///
/// Chen, Shao & Lim (2012), eq. 1 (`theta_0`), eqs. 5-7 (coast phase `phi_c`), eq. 16
/// (contact ratio in the mean stiffness).
#[derive(Debug, Clone, PartialEq)]
pub struct GearGeometry {
    module: f64,
    pinion_teeth: u32,
    gear_teeth: u32,
    pressure_angle: f64,
    addendum_coefficient: f64,
    pinion_pitch_radius: f64,
    gear_pitch_radius: f64,
    pinion_base_radius: f64,
    gear_base_radius: f64,
    pinion_tip_radius: f64,
    gear_tip_radius: f64,
    base_pitch: f64,
    line_of_action_length: f64,
    start_of_contact: f64,
    end_of_contact: f64,
    contact_ratio: f64,
    pitch_point: f64,
    mesh_angle: f64,
    /// `1 / theta_m`, for the phase reduction on the hot path.
    inv_mesh_angle: f64,
    double_contact_angle: f64,
    theta_0: f64,
    coast_phase: f64,
    sin_2a: f64,
    cos_2a: f64,
}

/// Smallest number of teeth accepted on either gear.
const MIN_TEETH: u32 = 5;

/// Largest number of teeth accepted on either gear (10 000, as the messages say). The mesh angle `2 pi / z_p` is the
/// period of the stiffness and of the stop times an integrator must honour: with more
/// teeth a simulation of milliseconds needs millions of stops (and the largest gears built
/// have a few thousand teeth).
const MAX_TEETH: u32 = 10_000;
/// Smallest and largest module accepted \[m\]: 1 um to 10 m, beyond any gear made.
const MODULE_RANGE: (f64, f64) = (1e-6, 10.0);

impl GearGeometry {
    /// Builds the geometry from module `m` \[m\], the teeth of pinion `z_p` and gear `z_g`, the
    /// pressure angle `alpha` \[rad\] and the addendum coefficient `h_a` (1 for standard teeth).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] when `module` or `addendum_coefficient` is not positive
    /// and finite, `module` is outside 1 um to 10 m (beyond any gear made), either gear has fewer than 5 or more than 10 000 teeth (the mesh angle
    /// `2 pi / z_p` sets the integrator's stop times, see [`GearGeometry::mesh_angle`]), or
    /// `pressure_angle` is not in
    /// `(0, 45)` degrees; [`Error::InvalidGeometry`] when a tip circle does not reach the
    /// line of action between the tangency points (`s_a <= 0` or `s_d >= L_T`, i.e.
    /// interference) or the contact ratio is not in `(1, 2)`.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::GearGeometry;
    ///
    /// let g = GearGeometry::new(3e-3, 20, 40, 20f64.to_radians(), 1.0)?;
    /// assert!((g.pinion_pitch_radius() - 0.030).abs() < 1e-15);
    /// assert!(GearGeometry::new(3e-3, 4, 40, 20f64.to_radians(), 1.0).is_err());
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn new(
        module: f64,
        pinion_teeth: u32,
        gear_teeth: u32,
        pressure_angle: f64,
        addendum_coefficient: f64,
    ) -> Result<Self> {
        check_parameters(
            module,
            pinion_teeth,
            gear_teeth,
            pressure_angle,
            addendum_coefficient,
        )?;
        let (zp, zg) = (f64::from(pinion_teeth), f64::from(gear_teeth));
        let (sin_a, cos_a) = pressure_angle.sin_cos();
        let rpp = module * zp / 2.0;
        let rgp = module * zg / 2.0;
        let rpb = rpp * cos_a;
        let rgb = rgp * cos_a;
        let rpa = rpp + addendum_coefficient * module;
        let rga = rgp + addendum_coefficient * module;
        let base_pitch = PI * module * cos_a;
        let lt = (rpp + rgp) * sin_a;
        let sa = lt - (rga * rga - rgb * rgb).sqrt();
        let sd = (rpa * rpa - rpb * rpb).sqrt();
        let sigma = (sd - sa) / base_pitch;
        check_contact_path([rpa, rga], [sa, sd], lt, base_pitch, sigma)?;
        let mesh_angle = 2.0 * PI / zp;
        let theta_0 = sa / rpb;
        let (sin_2a, cos_2a) = (2.0 * pressure_angle).sin_cos();
        Ok(GearGeometry {
            module,
            pinion_teeth,
            gear_teeth,
            pressure_angle,
            addendum_coefficient,
            pinion_pitch_radius: rpp,
            gear_pitch_radius: rgp,
            pinion_base_radius: rpb,
            gear_base_radius: rgb,
            pinion_tip_radius: rpa,
            gear_tip_radius: rga,
            base_pitch,
            line_of_action_length: lt,
            start_of_contact: sa,
            end_of_contact: sd,
            contact_ratio: sigma,
            pitch_point: rpp * sin_a,
            mesh_angle,
            inv_mesh_angle: 1.0 / mesh_angle,
            double_contact_angle: (sigma - 1.0) * mesh_angle,
            theta_0,
            coast_phase: PI / zp + 2.0 * pressure_angle.tan() - 2.0 * theta_0,
            sin_2a,
            cos_2a,
        })
    }

    /// The gears of the paper's Table 1: module 2 mm, 19 and 48 teeth, pressure angle 20
    /// degrees, standard addendum (`h_a = 1`); contact ratio 1.645626.
    ///
    /// # Examples
    ///
    /// ```
    /// let g = geardyn::GearGeometry::table1();
    /// assert_eq!((g.pinion_teeth(), g.gear_teeth()), (19, 48));
    /// ```
    ///
    /// # References
    ///
    /// Chen, Shao & Lim (2012), Table 1.
    pub fn table1() -> Self {
        GearGeometry::new(2e-3, 19, 48, 20f64.to_radians(), 1.0)
            .expect("the Table 1 geometry is valid")
    }

    /// Module `m` \[m\].
    pub fn module(&self) -> f64 {
        self.module
    }

    /// Number of pinion teeth `z_p`.
    pub fn pinion_teeth(&self) -> u32 {
        self.pinion_teeth
    }

    /// Number of gear teeth `z_g`.
    pub fn gear_teeth(&self) -> u32 {
        self.gear_teeth
    }

    /// Pressure angle `alpha` \[rad\].
    pub fn pressure_angle(&self) -> f64 {
        self.pressure_angle
    }

    /// Addendum coefficient `h_a` [-].
    pub fn addendum_coefficient(&self) -> f64 {
        self.addendum_coefficient
    }

    /// Pinion pitch radius `R_pp = m z_p / 2` \[m\].
    pub fn pinion_pitch_radius(&self) -> f64 {
        self.pinion_pitch_radius
    }

    /// Gear pitch radius `R_gp = m z_g / 2` \[m\].
    pub fn gear_pitch_radius(&self) -> f64 {
        self.gear_pitch_radius
    }

    /// Pinion base radius `R_pb = R_pp cos(alpha)` \[m\].
    pub fn pinion_base_radius(&self) -> f64 {
        self.pinion_base_radius
    }

    /// Gear base radius `R_gb = R_gp cos(alpha)` \[m\].
    pub fn gear_base_radius(&self) -> f64 {
        self.gear_base_radius
    }

    /// Pinion tip (addendum) radius `R_pa = R_pp + h_a m` \[m\].
    pub fn pinion_tip_radius(&self) -> f64 {
        self.pinion_tip_radius
    }

    /// Gear tip (addendum) radius `R_ga = R_gp + h_a m` \[m\].
    pub fn gear_tip_radius(&self) -> f64 {
        self.gear_tip_radius
    }

    /// Base pitch `lambda = pi m cos(alpha) = 2 pi R_pb / z_p` \[m\]: the spacing of
    /// successive tooth pairs along the line of action.
    pub fn base_pitch(&self) -> f64 {
        self.base_pitch
    }

    /// Length `L_T = (R_pp + R_gp) sin(alpha)` of the line of action between the tangency
    /// points T1 (pinion) and T2 (gear) \[m\].
    pub fn line_of_action_length(&self) -> f64 {
        self.line_of_action_length
    }

    /// Start of contact a, measured from T1: `s_a = L_T - sqrt(R_ga^2 - R_gb^2)` \[m\].
    pub fn start_of_contact(&self) -> f64 {
        self.start_of_contact
    }

    /// End of contact d, measured from T1: `s_d = sqrt(R_pa^2 - R_pb^2)` \[m\].
    pub fn end_of_contact(&self) -> f64 {
        self.end_of_contact
    }

    /// Transverse contact ratio `sigma = (s_d - s_a) / lambda`, in `(1, 2)`.
    pub fn contact_ratio(&self) -> f64 {
        self.contact_ratio
    }

    /// Pitch point P, measured from T1: `s_P = R_pp sin(alpha)` \[m\]. The sliding velocity
    /// changes sign there under rigid rotation.
    pub fn pitch_point(&self) -> f64 {
        self.pitch_point
    }

    /// Distance of the pitch point from the start of contact, `L_ap = s_P - s_a` \[m\].
    pub fn pitch_point_from_start(&self) -> f64 {
        self.pitch_point - self.start_of_contact
    }

    /// Mesh angle `theta_m = 2 pi / z_p` \[rad\]: one tooth pitch of the pinion, the period of
    /// the mesh cycle.
    pub fn mesh_angle(&self) -> f64 {
        self.mesh_angle
    }

    /// Length `(sigma - 1) theta_m` of the double-tooth zone at the start of each mesh cycle
    /// [rad of phase angle].
    pub fn double_contact_angle(&self) -> f64 {
        self.double_contact_angle
    }

    /// Pinion rotation `theta_0 = s_a / R_pb` \[rad\] between a tooth entering the line of
    /// action and its engagement at point a.
    ///
    /// # References
    ///
    /// Chen, Shao & Lim (2012), eq. 1.
    pub fn theta_0(&self) -> f64 {
        self.theta_0
    }

    /// Coast-side phase angle `phi_c = pi / z_p + 2 tan(alpha) - 2 theta_0` \[rad\]: the coast
    /// flank's phase angle is `theta_c = phi_c - theta_p`.
    ///
    /// # References
    ///
    /// Chen, Shao & Lim (2012), eqs. 5-7.
    pub fn coast_phase(&self) -> f64 {
        self.coast_phase
    }

    /// The flank's own phase angle for a pinion angle `theta_p` \[rad\]: `theta_d = theta_p`
    /// on the drive flank, `theta_c = phi_c - theta_p` on the coast flank. At phase angle 0
    /// (mod `theta_m`) a new tooth pair enters that flank's contact at its point a.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{Flank, GearGeometry};
    ///
    /// let g = GearGeometry::table1();
    /// assert!((g.flank_angle(Flank::Drive, 0.1) - 0.1).abs() < 1e-15);
    /// assert!((g.flank_angle(Flank::Coast, 0.1) - (g.coast_phase() - 0.1)).abs() < 1e-15);
    /// ```
    ///
    /// # References
    ///
    /// Chen, Shao & Lim (2012), eqs. 3c and 7c.
    #[inline]
    pub fn flank_angle(&self, flank: Flank, pinion_angle: f64) -> f64 {
        match flank {
            Flank::Drive => pinion_angle,
            Flank::Coast => self.coast_phase - pinion_angle,
        }
    }

    /// The contact zone at a flank phase angle \[rad\]: double while
    /// `theta_f mod theta_m < (sigma - 1) theta_m`, single otherwise.
    #[inline]
    pub fn contact_zone(&self, flank_angle: f64) -> ContactZone {
        if cycle_phase_inv(flank_angle, self.mesh_angle, self.inv_mesh_angle)
            < self.double_contact_angle
        {
            ContactZone::Double
        } else {
            ContactZone::Single
        }
    }

    /// The tooth pairs in contact on a flank at its phase angle `theta_f` \[rad\] (see
    /// [`GearGeometry::flank_angle`]): with `d_new = (theta_f mod theta_m) R_pb`, pairs sit at
    /// `s_k = s_a + d_new + k lambda`, two of them in the double zone (`d_new < (sigma - 1)
    /// lambda`), one in the single zone. Allocation-free.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{ContactZone, GearGeometry};
    ///
    /// let g = GearGeometry::table1();
    /// let theta = 0.9 * g.mesh_angle(); // late in the cycle: single-tooth contact
    /// let pairs = g.contact_pairs(theta);
    /// assert_eq!(pairs.zone(), ContactZone::Single);
    /// assert!(pairs.positions()[0] < g.end_of_contact());
    /// ```
    #[inline]
    pub fn contact_pairs(&self, flank_angle: f64) -> ContactPairs {
        let r = cycle_phase_inv(flank_angle, self.mesh_angle, self.inv_mesh_angle);
        let d_new = r * self.pinion_base_radius;
        let newest = self.start_of_contact + d_new;
        let older = (r < self.double_contact_angle).then_some(newest + self.base_pitch);
        ContactPairs::new(newest, older, d_new)
    }

    /// The flank's gap gradient `G_f`, so that the flank's gap is `delta_f = G_f . q` \[m\]
    /// with `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]`:
    ///
    /// - drive: `[R_pb, -R_gb, 0, 0, 1, -1]` (the dynamic transmission error, paper eq. 13);
    /// - coast: `[R_pb, -R_gb, -sin 2a, sin 2a, cos 2a, -cos 2a]` (the mirror line of action).
    ///
    /// Angular entries are in [m/rad], lateral ones dimensionless.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{Flank, GearGeometry};
    ///
    /// let g = GearGeometry::table1();
    /// let gd = g.gap_gradient(Flank::Drive);
    /// assert!((gd[4] - 1.0).abs() < 1e-15 && (gd[5] + 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn gap_gradient(&self, flank: Flank) -> [f64; 6] {
        let (rpb, rgb) = (self.pinion_base_radius, self.gear_base_radius);
        match flank {
            Flank::Drive => [rpb, -rgb, 0.0, 0.0, 1.0, -1.0],
            Flank::Coast => [
                rpb,
                -rgb,
                -self.sin_2a,
                self.sin_2a,
                self.cos_2a,
                -self.cos_2a,
            ],
        }
    }

    /// The flank's sliding-velocity row `J_f(s)` at a contact position `s` \[m\] from the
    /// pinion's tangency point: the sliding velocity of the pinion surface relative to the
    /// gear surface along the flank's tangent is `v = J_f(s) . qdot` [m/s]:
    ///
    /// - drive: `[-s, L_T - s, 1, -1, 0, 0]`;
    /// - coast: `[s, -(L_T - s), cos 2a, -cos 2a, sin 2a, -sin 2a]`.
    ///
    /// Under rigid forward rotation `v` vanishes at the pitch point.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{Flank, GearGeometry};
    ///
    /// let g = GearGeometry::table1();
    /// let j = g.slip_jacobian(Flank::Drive, g.pitch_point());
    /// let rigid = 1.0 * j[0] + g.pinion_base_radius() / g.gear_base_radius() * j[1];
    /// assert!(rigid.abs() < 1e-15);
    /// ```
    ///
    /// # References
    ///
    /// He, Gunda & Singh (2008) friction moment arms `s` and `L_T - s`; Chen, Shao & Lim
    /// (2012), eq. 18 (see `docs/theory.md`, section 5).
    #[inline]
    pub fn slip_jacobian(&self, flank: Flank, s: f64) -> [f64; 6] {
        let lt = self.line_of_action_length;
        match flank {
            Flank::Drive => [-s, lt - s, 1.0, -1.0, 0.0, 0.0],
            Flank::Coast => [
                s,
                -(lt - s),
                self.cos_2a,
                -self.cos_2a,
                self.sin_2a,
                -self.sin_2a,
            ],
        }
    }

    /// The velocity `qdot` of rigid forward rotation at unit pinion speed:
    /// `[1, R_pb / R_gb, 0, 0, 0, 0]` [rad/s, m/s].
    pub fn rigid_rotation(&self) -> [f64; 6] {
        [
            1.0,
            self.pinion_base_radius / self.gear_base_radius,
            0.0,
            0.0,
            0.0,
            0.0,
        ]
    }
}

/// The constructor's parameters each on its own (see [`GearGeometry::new`]).
fn check_parameters(
    module: f64,
    pinion_teeth: u32,
    gear_teeth: u32,
    pressure_angle: f64,
    addendum_coefficient: f64,
) -> Result<()> {
    if !(module > 0.0 && module.is_finite()) {
        return Err(Error::invalid(
            "module",
            module,
            "expected a positive, finite module [m]",
        ));
    }
    if !(MODULE_RANGE.0..=MODULE_RANGE.1).contains(&module) {
        return Err(Error::invalid(
            "module",
            module,
            format!(
                "expected {:e} to {} m: beyond any gear (watch gears have 0.05 mm)",
                MODULE_RANGE.0, MODULE_RANGE.1
            ),
        ));
    }
    check_teeth("pinion_teeth", pinion_teeth)?;
    check_teeth("gear_teeth", gear_teeth)?;
    check_tooth_form(pressure_angle, addendum_coefficient)
}

/// A tooth count `teeth` of parameter `name` in 5 to 10 000.
pub(crate) fn check_teeth(name: &'static str, teeth: u32) -> Result<()> {
    if (MIN_TEETH..=MAX_TEETH).contains(&teeth) {
        return Ok(());
    }
    Err(Error::invalid(
        name,
        f64::from(teeth),
        "expected 5 to 10 000 teeth",
    ))
}

/// A pressure angle in (0, 45) degrees \[rad\] and a positive, finite addendum
/// coefficient.
pub(crate) fn check_tooth_form(pressure_angle: f64, addendum_coefficient: f64) -> Result<()> {
    if !(pressure_angle > 0.0 && pressure_angle < PI / 4.0) {
        return Err(Error::invalid(
            "pressure_angle",
            pressure_angle,
            "expected an angle in (0, 45) degrees, given in radians",
        ));
    }
    if !(addendum_coefficient > 0.0 && addendum_coefficient.is_finite()) {
        return Err(Error::invalid(
            "addendum_coefficient",
            addendum_coefficient,
            "expected a positive, finite addendum coefficient",
        ));
    }
    Ok(())
}

/// The path of contact of tip radii `[r_pa, r_ga]` \[m\]: it starts (`s_a`) and ends (`s_d`)
/// inside the line of action of length `lt` \[m\], and its contact ratio `sigma` over the
/// base pitch \[m\] is in `(1, 2)`.
fn check_contact_path(
    [rpa, rga]: [f64; 2],
    [sa, sd]: [f64; 2],
    lt: f64,
    base_pitch: f64,
    sigma: f64,
) -> Result<()> {
    if !(sa > 0.0) {
        return Err(Error::InvalidGeometry {
            reason: format!(
                "the gear tip circle (radius {} m) reaches past the pinion's tangency \
                 point: start of contact s_a = {} m, expected > 0 (interference)",
                Value::from(rga),
                Value::from(sa)
            ),
        });
    }
    if !(sd < lt) {
        return Err(Error::InvalidGeometry {
            reason: format!(
                "the pinion tip circle (radius {} m) reaches past the gear's tangency \
                 point: end of contact s_d = {} m, expected < L_T = {} m (interference)",
                Value::from(rpa),
                Value::from(sd),
                Value::from(lt)
            ),
        });
    }
    if !(sigma > 1.0 && sigma < 2.0) {
        return Err(Error::InvalidGeometry {
            reason: format!(
                "contact ratio {} (from s_a = {} m to s_d = {} m over a base pitch \
                 of {} m): expected a value in (1, 2)",
                Value::from(sigma),
                Value::from(sa),
                Value::from(sd),
                Value::from(base_pitch)
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_preset_is_valid_and_has_contact_ratio() {
        let g = GearGeometry::table1();
        assert!((g.contact_ratio() - 1.645626).abs() < 1e-6);
        assert!(g.start_of_contact() > 0.0);
        assert!(g.end_of_contact() < g.line_of_action_length());
    }

    #[test]
    fn base_pitch_is_mesh_angle_times_base_radius() {
        let g = GearGeometry::table1();
        let lhs = g.mesh_angle() * g.pinion_base_radius();
        assert!((lhs - g.base_pitch()).abs() < 1e-15);
    }

    #[test]
    fn zone_of_contact_pairs_agrees_with_contact_zone() {
        let g = GearGeometry::table1();
        for i in -200..200 {
            let theta = f64::from(i) * 0.0123;
            assert_eq!(g.contact_pairs(theta).zone(), g.contact_zone(theta));
        }
    }
}
