//! The `GearPair` builder.

use super::drive::{PinionDrive, PrescribedMotion};
use super::layout::PairEvent;
use super::model::GearPair;
use crate::contact::{ContactLaw, ContactModel, DionContact};
use crate::error::{Error, Result, Value};
use crate::friction::{CoulombFriction, LinearRampSharing, SharingModel};
use crate::geometry::{Flank, GearBlank, GearGeometry, Material};
use crate::stiffness::{
    MeshStiffness, PotentialEnergyStiffness, RectangularStiffness, StaticTransmissionError,
    StiffnessModel,
};

/// Builder of a [`GearPair`]; start from [`GearPair::builder`].
///
/// Setters are infallible and chainable; [`GearPairBuilder::build`] validates every field
/// and the fields against each other.
#[must_use]
#[derive(Debug, Clone)]
pub struct GearPairBuilder {
    geometry: GearGeometry,
    /// `None`: the rectangular model with Table 1's levels on the builder's geometry.
    stiffness: Option<StiffnessModel>,
    contact: ContactModel,
    friction: CoulombFriction,
    sharing: SharingModel,
    inertia: [f64; 2],
    mass: [f64; 2],
    bearing_stiffness: [f64; 4],
    bearing_damping: [f64; 4],
    shaft_damping: f64,
    drag_torque: f64,
    drive: PinionDrive,
    transmission_error: Option<StaticTransmissionError>,
    blanks: Option<([GearBlank; 2], [Material; 2])>,
}

impl GearPair {
    /// A builder holding the paper's Table 1 parameters and idling excitation.
    ///
    /// Defaults (Chen, Shao & Lim 2012, Table 1 and section 3):
    ///
    /// | setter | default |
    /// |---|---|
    /// | [`geometry`](GearPairBuilder::geometry) | [`GearGeometry::table1`]: m = 2 mm, 19/48 teeth, 20 deg, h_a = 1 |
    /// | [`stiffness`](GearPairBuilder::stiffness) | [`RectangularStiffness`] on the pair's geometry with `K_d = 10.3e8`, `K_s = 6.2e8` N/m |
    /// | [`contact`](GearPairBuilder::contact) | [`DionContact::paper`]: eta = 20 um, eps = 1 um, Delta = 4/3, C_m = 67 N s/m |
    /// | [`friction`](GearPairBuilder::friction) | [`CoulombFriction::paper`]: mu = 0.06, regularized sign |
    /// | [`load_sharing`](GearPairBuilder::load_sharing) | [`LinearRampSharing`] |
    /// | [`inertia`](GearPairBuilder::inertia) | J_p = 4.3659e-4, J_g = 8.3602e-3 kg m^2 |
    /// | [`masses`](GearPairBuilder::masses) | m_p = 0.96, m_g = 2.88 kg |
    /// | [`bearing_stiffness`](GearPairBuilder::bearing_stiffness) | 6.56e7 N/m in all four directions |
    /// | [`bearing_damping`](GearPairBuilder::bearing_damping) | 1.8e5 N s/m in all four directions |
    /// | [`shaft_damping`](GearPairBuilder::shaft_damping) | C_s = 0.025 N m s/rad |
    /// | [`drag_torque`](GearPairBuilder::drag_torque) | T_s = 0 N m |
    /// | [`drive`](GearPairBuilder::drive) | [`PrescribedMotion::paper`]: 1000 rpm, A = 1000 rad/s^2, f_e = 30 Hz |
    /// | [`transmission_error`](GearPairBuilder::transmission_error) | none |
    /// | [`blanks`](GearPairBuilder::blanks) | none (inertias, masses and stiffness as above) |
    ///
    /// # Examples
    /// ```
    /// use geardyn::{ConstantStiffness, CoulombFriction, GearPair, PrescribedMotion};
    /// let pair = GearPair::builder()
    ///     .stiffness(ConstantStiffness::table1()) // K_mean of Table 1
    ///     .friction(CoulombFriction::none())
    ///     .drive(PrescribedMotion::new(0.0, 1000.0, 60.0, 0.0)?)
    ///     .build()?;
    /// assert_eq!(pair.masses(), [0.96, 2.88]);
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn builder() -> GearPairBuilder {
        GearPairBuilder {
            geometry: GearGeometry::table1(),
            stiffness: None,
            contact: DionContact::paper().into(),
            friction: CoulombFriction::paper(),
            sharing: LinearRampSharing.into(),
            inertia: [4.3659e-4, 8.3602e-3],
            mass: [0.96, 2.88],
            bearing_stiffness: [6.56e7; 4],
            bearing_damping: [1.8e5; 4],
            shaft_damping: 0.025,
            drag_torque: 0.0,
            drive: PinionDrive::Prescribed(PrescribedMotion::paper()),
            transmission_error: None,
            blanks: None,
        }
    }
}

/// Error names of the bearing stiffnesses, in the builder's order `[x_p, x_g, y_p, y_g]`.
pub(super) const K_NAMES: [&str; 4] = [
    "bearing_stiffness.pinion_x",
    "bearing_stiffness.gear_x",
    "bearing_stiffness.pinion_y",
    "bearing_stiffness.gear_y",
];

/// Error names of the bearing dampings, in the same order.
pub(super) const C_NAMES: [&str; 4] = [
    "bearing_damping.pinion_x",
    "bearing_damping.gear_x",
    "bearing_damping.pinion_y",
    "bearing_damping.gear_y",
];

impl GearPairBuilder {
    /// The gear geometry.
    pub fn geometry(mut self, geometry: GearGeometry) -> Self {
        self.geometry = geometry;
        self
    }
    /// The mesh stiffness model: any built-in model ([`RectangularStiffness`],
    /// [`ConstantStiffness`](crate::stiffness::ConstantStiffness),
    /// [`TabulatedStiffness`](crate::stiffness::TabulatedStiffness)) or
    /// [`StiffnessModel::custom`] for a user model. A model built for a geometry must be
    /// built for the pair's (see [`build`](GearPairBuilder::build)).
    pub fn stiffness(mut self, model: impl Into<StiffnessModel>) -> Self {
        self.stiffness = Some(model.into());
        self
    }
    /// The contact force law ([`DionContact`], [`LinearBacklash`](crate::contact::LinearBacklash)
    /// or [`ContactModel::custom`]); it also sets the backlash.
    pub fn contact(mut self, law: impl Into<ContactModel>) -> Self {
        self.contact = law.into();
        self
    }
    /// Tooth friction.
    pub fn friction(mut self, friction: CoulombFriction) -> Self {
        self.friction = friction;
        self
    }
    /// Load sharing between the tooth pairs in contact (a built-in model or
    /// [`SharingModel::custom`]).
    pub fn load_sharing(mut self, sharing: impl Into<SharingModel>) -> Self {
        self.sharing = sharing.into();
        self
    }
    /// Moments of inertia of pinion and gear \[kg m^2\].
    pub fn inertia(mut self, pinion: f64, gear: f64) -> Self {
        self.inertia = [pinion, gear];
        self
    }
    /// Masses of pinion and gear \[kg\].
    pub fn masses(mut self, pinion: f64, gear: f64) -> Self {
        self.mass = [pinion, gear];
        self
    }
    /// The same bearing stiffness \[N/m\] in all four lateral directions.
    pub fn bearing_stiffness(mut self, stiffness: f64) -> Self {
        self.bearing_stiffness = [stiffness; 4];
        self
    }
    /// Bearing stiffness \[N/m\] per direction, `[pinion_x, gear_x, pinion_y, gear_y]`.
    pub fn bearing_stiffness_each(mut self, stiffness: [f64; 4]) -> Self {
        self.bearing_stiffness = stiffness;
        self
    }
    /// The same bearing damping \[N s/m\] in all four lateral directions.
    pub fn bearing_damping(mut self, damping: f64) -> Self {
        self.bearing_damping = [damping; 4];
        self
    }
    /// Bearing damping \[N s/m\] per direction, `[pinion_x, gear_x, pinion_y, gear_y]`.
    pub fn bearing_damping_each(mut self, damping: [f64; 4]) -> Self {
        self.bearing_damping = damping;
        self
    }
    /// Damping of the gear-shaft interface `C_s` \[N m s/rad\].
    pub fn shaft_damping(mut self, damping: f64) -> Self {
        self.shaft_damping = damping;
        self
    }
    /// Constant drag torque `T_s` on the gear \[N m\], resisting forward rotation.
    pub fn drag_torque(mut self, torque: f64) -> Self {
        self.drag_torque = torque;
        self
    }
    /// Gear blanks and materials `[pinion, gear]`: at [`build`](Self::build) they replace
    /// the inertias and masses by the blanks' (hollow cylinders out to the pitch circles,
    /// [`GearBlank::mass`], [`GearBlank::polar_inertia`]), and, unless a stiffness model is
    /// set, make the stiffness the [`PotentialEnergyStiffness`] of the pair's geometry.
    pub fn blanks(mut self, blanks: [GearBlank; 2], materials: [Material; 2]) -> Self {
        self.blanks = Some((blanks, materials));
        self
    }
    /// A static transmission-error excitation `e_f` entering each flank's gap (tip
    /// relief, errors; see [`StaticTransmissionError`]). Default: none.
    pub fn transmission_error(mut self, excitation: StaticTransmissionError) -> Self {
        self.transmission_error = Some(excitation);
        self
    }
    /// The pinion drive: a [`PrescribedMotion`] or a [`PinionDrive::torque`].
    pub fn drive(mut self, drive: impl Into<PinionDrive>) -> Self {
        self.drive = drive.into();
        self
    }

    /// Validates the fields and builds the pair.
    ///
    /// Besides each field on its own, `build` checks the quantities the equations of
    /// motion derive from them, so that a pair that builds never produces NaN or infinity
    /// from its parameters alone:
    ///
    /// - the reciprocals `1 / m` and `1 / J` and the torsional terms `R_b^2 / J` are finite,
    ///   normal numbers, so the effective mass and the impact mass `J_g / R_gb^2` are finite
    ///   and positive (`masses(5e-324, 1.0)` or `inertia(1e308, 1e308)` are rejected);
    /// - bearing stiffness and damping per unit mass, `k / m` and `c / m`, are finite;
    /// - the drag torque and the shaft damping per unit gear inertia are finite, and so is
    ///   the drag torque referred to the pinion, `T_s R_gb / R_pb` (the rattle threshold's
    ///   numerator);
    /// - under a [`PrescribedMotion`] with mean speed `Omega`, amplitude `A` and angular
    ///   frequency `w`, at the peak pinion speed `|Omega| + A / w`: the kinetic energy of
    ///   both gears, the pinion torque `J_p A`, the shaft damping torque and the mean load
    ///   `C_s |Omega| + |T_s| R_gb / R_pb` of the rattle threshold are finite
    ///   ([`GearPair::rattle_threshold`] itself reports an error, never an infinite value).
    ///
    /// - the drag torque is non-negative (a negative drag would drive the gear), the full
    ///   backlash is at most the module (else the teeth would not mesh), and a prescribed
    ///   initial pinion angle is at most `2^32` mesh periods (beyond, `f64` resolves the mesh
    ///   period to worse than one part in a million);
    /// - `C_s (peak gear speed) / J_g`, the gear's acceleration from the shaft damping, is
    ///   finite.
    ///
    /// A derived quantity that overflows is blamed on the factor further (by ratio) from its
    /// default, so `masses(1e-305, 2.88)` names `pinion_mass`, not the bearing stiffness.
    ///
    /// # Limits and warnings
    ///
    /// The policy, per parameter in `docs/limits.md`: a value outside any meaning, or one
    /// the arithmetic cannot carry, is an error here (or when a run starts, for what depends
    /// on the run: the step and memory budgets of [`GearPair::simulate`]); a value that
    /// computes but is far from any real gear pair builds, and [`GearPair::warnings`] reads
    /// it out (an inertia far from that of a solid disc of the gear's mass and pitch
    /// diameter, a face width implied by the mass below 1 or above 500 modules, a bearing
    /// stiffness outside 1e4 to 1e12 N/m, a pitch-line speed above 200 m/s, an excitation
    /// outside 0.01 Hz to 100 kHz, `k_single > k_double`, a Dion exponent outside 1 to 3/2).
    ///
    /// The constructors bound the rest: module 1 um to 10 m (see [`GearGeometry::new`]),
    /// mesh stiffness at most `1e15 N/m`, friction coefficient at most
    /// [`CoulombFriction::MAX_COEFFICIENT`], Dion's law constant
    /// `(2 eta)^(1 - Delta)` at most `1e100` (see [`DionContact::new`]), at most 10 000 teeth
    /// (see [`GearGeometry::new`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first invalid field: non-positive or
    /// non-finite inertias, masses or bearing stiffnesses; negative or non-finite damping;
    /// a negative or non-finite drag torque; `half_backlash` above half the module;
    /// `initial_angle` beyond `2^32` mesh periods; a field whose derived quantity above is not finite or not
    /// normal (named `pinion_inertia`, `gear_inertia`, `pinion_mass`, `gear_mass`,
    /// `bearing_stiffness.*`, `bearing_damping.*`, `shaft_damping`, `drag_torque`, or
    /// `drive` when the prescribed speed alone overflows); every error of the stiffness
    /// model's constructor; a stiffness model with jump angles whose period is not the
    /// pair's mesh angle or whose jump angles fall outside one period; a contact law whose
    /// zone boundaries do not start at 0 or are not strictly increasing.
    pub fn build(mut self) -> Result<GearPair> {
        self.apply_blanks()?;
        self.check_fields()?;
        self.check_derived(
            self.geometry.pinion_base_radius(),
            self.geometry.gear_base_radius(),
        )?;
        let geometry = self.geometry;
        let stiffness = match self.stiffness {
            Some(model) => model,
            None => RectangularStiffness::new(&geometry, 10.3e8, 6.2e8)?.into(),
        };
        check_stiffness(&stiffness, &geometry)?;
        let jumps = stop_angles(&stiffness, &self.friction, &geometry);
        check_backlash(self.contact.half_backlash(), &geometry)?;
        let boundaries = checked_boundaries(&self.contact)?;
        let event_map = event_map(boundaries.len(), &jumps, &self.drive);
        let gradient = [
            geometry.gap_gradient(Flank::Drive),
            geometry.gap_gradient(Flank::Coast),
        ];
        let rpb = geometry.pinion_base_radius();
        let rgb = geometry.gear_base_radius();
        let period = geometry.mesh_angle();
        Ok(GearPair {
            geometry,
            gradient,
            period,
            stiffness,
            contact: self.contact,
            has_friction: self.friction.coefficient() > 0.0,
            friction: self.friction,
            sharing: self.sharing,
            inertia: self.inertia,
            mass: self.mass,
            bearing_stiffness: self.bearing_stiffness,
            bearing_damping: self.bearing_damping,
            shaft_damping: self.shaft_damping,
            drag_torque: self.drag_torque,
            drive: self.drive,
            rpb,
            rgb,
            boundaries,
            event_map,
            jumps,
            inv_inertia: [1.0 / self.inertia[0], 1.0 / self.inertia[1]],
            inv_mass: [1.0 / self.mass[0], 1.0 / self.mass[1]],
            inv_rgb: 1.0 / rgb,
            transmission_error: self.transmission_error,
        })
    }

    /// Each inertia, mass, bearing coefficient, shaft damping and drag torque on its own.
    fn check_fields(&self) -> Result<()> {
        let positive = |name: &'static str, v: f64| -> Result<()> {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid(name, v, "must be finite and positive"))
            }
        };
        let non_negative = |name: &'static str, v: f64| -> Result<()> {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(Error::invalid(name, v, "must be finite and non-negative"))
            }
        };
        positive("pinion_inertia", self.inertia[0])?;
        positive("gear_inertia", self.inertia[1])?;
        positive("pinion_mass", self.mass[0])?;
        positive("gear_mass", self.mass[1])?;
        for j in 0..4 {
            positive(K_NAMES[j], self.bearing_stiffness[j])?;
            non_negative(C_NAMES[j], self.bearing_damping[j])?;
        }
        non_negative("shaft_damping", self.shaft_damping)?;
        if !(self.drag_torque >= 0.0 && self.drag_torque.is_finite()) {
            return Err(Error::invalid(
                "drag_torque",
                self.drag_torque,
                "must be finite and non-negative (a negative drag would drive the gear)",
            ));
        }
        Ok(())
    }

    /// Inertias, masses and (unless set) the PE stiffness from the blanks, if given.
    fn apply_blanks(&mut self) -> Result<()> {
        if let Some((blanks, materials)) = self.blanks {
            let d = [
                2.0 * self.geometry.pinion_pitch_radius(),
                2.0 * self.geometry.gear_pitch_radius(),
            ];
            self.inertia = [0, 1].map(|j| blanks[j].polar_inertia(&materials[j], d[j]));
            self.mass = [0, 1].map(|j| blanks[j].mass(&materials[j], d[j]));
            if self.stiffness.is_none() {
                let pe = PotentialEnergyStiffness::new(&self.geometry, blanks, materials)?;
                self.stiffness = Some(pe.into());
            }
        }
        Ok(())
    }

    /// The cross-field checks of the quantities derived from the inertias, masses,
    /// bearings, gear load and prescribed drive (see [`GearPairBuilder::build`]), with the
    /// pair's base radii `rpb`, `rgb` \[m\]. Run after each field was checked on its own.
    fn check_derived(&self, rpb: f64, rgb: f64) -> Result<()> {
        let [jp, jg] = self.inertia;
        let [mp, mg] = self.mass;
        normal("pinion_inertia", jp, 1.0 / jp, "1 / J_p")?;
        normal("gear_inertia", jg, 1.0 / jg, "1 / J_g")?;
        normal("pinion_mass", mp, 1.0 / mp, "1 / m_p")?;
        normal("gear_mass", mg, 1.0 / mg, "1 / m_g")?;
        // Normal terms make the effective mass 1 / (R_pb^2 / J_p + R_gb^2 / J_g) and the
        // impact mass J_g / R_gb^2 finite and positive.
        normal("pinion_inertia", jp, rpb * rpb / jp, "R_pb^2 / J_p")?;
        normal("gear_inertia", jg, rgb * rgb / jg, "R_gb^2 / J_g")?;
        // A ratio that overflows is blamed on whichever factor is further (by ratio) from
        // its default.
        let off = |v: f64, default: f64| (v.abs() / default).ln().abs();
        let mass_names = ["pinion_mass", "gear_mass"];
        let mass_defaults = [0.96, 2.88];
        for j in 0..4 {
            let m = self.mass[j % 2];
            let mass_off = off(m, mass_defaults[j % 2]);
            let (k, c) = (self.bearing_stiffness[j], self.bearing_damping[j]);
            let (kn, kv) = if off(k, 6.56e7) >= mass_off {
                (K_NAMES[j], k)
            } else {
                (mass_names[j % 2], m)
            };
            finite(kn, kv, k / m, "bearing stiffness / mass")?;
            let (cn, cv) = if off(c, 1.8e5) >= mass_off {
                (C_NAMES[j], c)
            } else {
                (mass_names[j % 2], m)
            };
            finite(cn, cv, c / m, "bearing damping / mass")?;
        }
        let (ts, cs) = (self.drag_torque, self.shaft_damping);
        let ratio = rgb / rpb;
        finite("drag_torque", ts, ts / jg, "T_s / J_g")?;
        finite("drag_torque", ts, ts * ratio, "T_s R_gb / R_pb")?;
        finite("shaft_damping", cs, cs / jg, "C_s / J_g")?;
        if let PinionDrive::Prescribed(m) = &self.drive {
            self.check_drive(m, ratio)?;
        }
        Ok(())
    }

    /// The checks of [`check_derived`](Self::check_derived) under a prescribed motion `m`,
    /// with the gear ratio `ratio = R_gb / R_pb`.
    fn check_drive(&self, m: &PrescribedMotion, ratio: f64) -> Result<()> {
        let [jp, jg] = self.inertia;
        let (ts, cs) = (self.drag_torque, self.shaft_damping);
        let w = 2.0 * std::f64::consts::PI * m.excitation_frequency();
        let a = m.accel_amplitude();
        let peak = m.mean_speed().abs() + a / w;
        let peak_gear = peak / ratio;
        if !(peak * peak).is_finite() {
            // Blame the larger part of the peak: the mean speed, or the ripple `A / w`
            // (its amplitude, or a frequency low enough to make it large).
            let (name, value) = if m.mean_speed().abs() >= a / w {
                ("mean_speed", m.mean_speed())
            } else if (a / 1000.0).abs().ln() >= (30.0 / m.excitation_frequency()).ln() {
                ("accel_amplitude", a)
            } else {
                ("excitation_frequency", m.excitation_frequency())
            };
            return Err(Error::invalid(
                name,
                value,
                format!(
                    "the peak pinion speed {} rad/s squared overflows",
                    Value::from(peak)
                ),
            ));
        }
        finite("pinion_inertia", jp, jp * peak * peak, "J_p (peak speed)^2")?;
        finite("pinion_inertia", jp, jp * a, "the pinion torque J_p A")?;
        finite(
            "gear_inertia",
            jg,
            jg * peak_gear * peak_gear,
            "J_g (peak speed)^2",
        )?;
        finite("shaft_damping", cs, cs * peak, "C_s (peak speed)")?;
        // The gear's acceleration from the shaft damping, as the right-hand side
        // computes it.
        let (name, value) = if (cs / 0.025).ln().abs() > (jg / 8.3602e-3).ln().abs() {
            ("shaft_damping", cs)
        } else {
            ("gear_inertia", jg)
        };
        finite(
            name,
            value,
            cs * peak_gear / jg,
            "C_s (peak gear speed) / J_g",
        )?;
        let theta0 = m.initial_angle();
        let limit = crate::pair::budget::ANGLE_PERIODS * self.geometry.mesh_angle();
        if !(theta0.abs() <= limit) {
            return Err(Error::invalid(
                "initial_angle",
                theta0,
                format!("beyond 2^32 mesh periods ({limit:.3e} rad) f64 cannot resolve the mesh"),
            ));
        }
        let load = cs * m.mean_speed().abs() + ts.abs() * ratio;
        finite("drag_torque", ts, load, "C_s |Omega| + |T_s| R_gb / R_pb")?;
        Ok(())
    }
}

/// `Ok` if `derived` (computed from the parameter `name` = `value`) is finite.
fn finite(name: &'static str, value: f64, derived: f64, what: &str) -> Result<()> {
    if derived.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            value,
            format!("{what} = {}: expected a finite value", Value::from(derived)),
        ))
    }
}

/// A stiffness model fits the pair: built for its geometry (if built for one), with the
/// pair's mesh angle as period if it has jump angles, and those in `[0, theta_m)`.
fn check_stiffness(stiffness: &StiffnessModel, geometry: &GearGeometry) -> Result<()> {
    if let Some(built_for) = stiffness.geometry()
        && built_for != geometry
    {
        return Err(Error::invalid(
            "stiffness",
            format!(
                "a model built for {}/{} teeth, module {} m, pressure angle {} rad",
                built_for.pinion_teeth(),
                built_for.gear_teeth(),
                built_for.module(),
                built_for.pressure_angle()
            ),
            "the stiffness model was built for another geometry than the pair's: build \
             it from the geometry passed to `geometry`",
        ));
    }
    let period = geometry.mesh_angle();
    let stiffness_jumps = Flank::BOTH.map(|f| stiffness.jump_angles(f));
    if stiffness_jumps.iter().any(|j| !j.is_empty()) {
        match stiffness.period() {
            Some(p) if (p - period).abs() <= 1e-9 * period => {}
            other => {
                return Err(Error::invalid(
                    "stiffness",
                    other,
                    format!(
                        "a model with jump angles must have the pair's mesh angle \
                         {period} rad as its period"
                    ),
                ));
            }
        }
    }
    if let Some(&bad) = stiffness_jumps
        .iter()
        .flatten()
        .find(|&&a| !(a >= 0.0 && a < period))
    {
        return Err(Error::invalid(
            "stiffness",
            bad,
            format!("jump angles must lie in [0, {period}) rad"),
        ));
    }
    Ok(())
}

/// Each flank's pinion angles where the pair stops in a mesh cycle: the stiffness jumps
/// and the friction's. Friction changes form where a tooth pair enters or leaves the
/// contact path and, with the paper's positional sign, where a pair passes the pitch point:
/// known pinion angles, so the pair stops there too.
fn stop_angles(
    stiffness: &StiffnessModel,
    friction: &CoulombFriction,
    geometry: &GearGeometry,
) -> [Vec<f64>; 2] {
    let period = geometry.mesh_angle();
    Flank::BOTH.map(|f| {
        let mut j = stiffness.jump_angles(f);
        j.extend(friction.jump_angles(geometry, f));
        j.sort_by(f64::total_cmp);
        j.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * period);
        j
    })
}

/// The full backlash `2 eta` is at most the module; otherwise the value further (by ratio)
/// from the paper's (40 um and 2 mm) is blamed.
fn check_backlash(eta: f64, geometry: &GearGeometry) -> Result<()> {
    if 2.0 * eta <= geometry.module() {
        return Ok(());
    }
    let module_off = (geometry.module() / 2e-3).ln().abs() > (eta / 20e-6).ln().abs();
    let (name, value) = if module_off {
        ("module", geometry.module())
    } else {
        ("half_backlash", eta)
    };
    Err(Error::invalid(
        name,
        value,
        format!(
            "the full backlash {} m exceeds the module {} m: the teeth would not mesh",
            Value::from(2.0 * eta),
            Value::from(geometry.module())
        ),
    ))
}

/// The contact law's zone boundaries, checked: from 0, finite, strictly increasing.
fn checked_boundaries(contact: &ContactModel) -> Result<Vec<f64>> {
    let boundaries = contact.zone_boundaries().to_vec();
    let ordered = boundaries.windows(2).all(|w| w[0] < w[1]);
    if boundaries.first() != Some(&0.0) || !ordered || boundaries.iter().any(|b| !b.is_finite()) {
        return Err(Error::invalid(
            "contact",
            boundaries.first().copied(),
            "the contact law's zone boundaries must start at 0 (contact onset), be \
             finite and strictly increasing",
        ));
    }
    Ok(boundaries)
}

/// The pair's events in order: each flank's zone boundaries, then (torque drive) each
/// flank's stop angles.
fn event_map(boundaries: usize, jumps: &[Vec<f64>; 2], drive: &PinionDrive) -> Vec<PairEvent> {
    let mut map = Vec::new();
    for flank in Flank::BOTH {
        map.extend((0..boundaries).map(|boundary| PairEvent::Contact { flank, boundary }));
    }
    if let PinionDrive::Torque(_) = drive {
        for flank in Flank::BOTH {
            map.extend(
                (0..jumps[flank.index()].len()).map(|index| PairEvent::Jump { flank, index }),
            );
        }
    }
    map
}

/// `Ok` if `derived` (computed from the parameter `name` = `value`) is a normal number.
fn normal(name: &'static str, value: f64, derived: f64, what: &str) -> Result<()> {
    if derived.is_normal() {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            value,
            format!(
                "{what} = {}: expected a finite, normal (not subnormal) value",
                Value::from(derived)
            ),
        ))
    }
}
