//! `GearPair`: the composed 6-DOF model and its right-hand side.

use std::fmt;

use nalgebra::{Matrix6, Vector6};

use super::drive::PinionDrive;
use super::layout::{Coordinates, Energy, MeshForce, PairEvent};
use crate::contact::{ContactLaw, ContactModel};
use crate::friction::{CoulombFriction, FlankLoad, SharingModel};
use crate::geometry::{Flank, GearGeometry};
use crate::ode::OdeSystem;
use crate::stiffness::{MeshStiffness, StaticTransmissionError, StiffnessModel};

/// A lateral-torsional spur gear pair with backlash (6 degrees of freedom).
///
/// Build one with [`GearPair::builder`] (every default is listed there) or take the paper's
/// parameters with [`GearPair::table1`]. The pair implements [`OdeSystem`]: its state is
/// integrated in the relative coordinate `z = R_gb theta_g - R_pb theta_p` (the gear's lag
/// behind the rigid kinematic position, \[m\]), never the absolute gear angle, so that the
/// relative tolerance does not swallow the micrometre backlash at high speed.
///
/// # State layout
///
/// With prescribed pinion motion the state has 10 components,
/// `[z, x_p, x_g, y_p, y_g, zdot, xdot_p, xdot_g, ydot_p, ydot_g]`; with an applied
/// pinion torque it has 12, `[z, x_p, x_g, y_p, y_g, theta_p, zdot, ..., thetadot_p]`.
/// [`GearPair::coordinates`] turns a state into absolute coordinates and
/// [`GearPair::state_from`] does the reverse.
///
/// # Events and stop times
///
/// For each flank and each penetration at which the contact law changes form
/// ([`ContactLaw::zone_boundaries`]) the pair reports an event function
/// `penetration - boundary`, so the integrator can stop where contact begins and ends.
/// With prescribed pinion motion the stiffness jumps happen at known times, reported by
/// [`OdeSystem::stop_times`]; with an applied torque they are reported as events
/// `sin(pi (theta_p - jump) / theta_m)`.
///
/// # References
/// Chen, Shao & Lim (2012), eqs. 13-17; `docs/theory.md` sections 3-7.
#[derive(Clone)]
pub struct GearPair {
    pub(crate) geometry: GearGeometry,
    pub(crate) stiffness: StiffnessModel,
    pub(crate) contact: ContactModel,
    pub(crate) friction: CoulombFriction,
    pub(crate) sharing: SharingModel,
    pub(crate) inertia: [f64; 2],
    pub(crate) mass: [f64; 2],
    pub(crate) bearing_stiffness: [f64; 4],
    pub(crate) bearing_damping: [f64; 4],
    pub(crate) shaft_damping: f64,
    pub(crate) drag_torque: f64,
    pub(crate) drive: PinionDrive,
    // Derived once at build time.
    pub(crate) rpb: f64,
    pub(crate) rgb: f64,
    pub(crate) gradient: [[f64; 6]; 2],
    pub(crate) boundaries: Vec<f64>,
    /// What each event function marks, in the order of [`OdeSystem::events`].
    pub(crate) event_map: Vec<PairEvent>,
    /// Pinion angles in `[0, period)` at which each flank's force law jumps: the stiffness
    /// model's jumps, and with friction the entry and exit of tooth pairs.
    pub(crate) jumps: [Vec<f64>; 2],
    /// The mesh angle `theta_m` \[rad\], the period of `jumps`.
    pub(crate) period: f64,
    /// `[1 / J_p, 1 / J_g]`, `[1 / m_p, 1 / m_g]` and `1 / R_gb`: multiplications instead
    /// of divisions on the hot path.
    pub(crate) inv_inertia: [f64; 2],
    pub(crate) inv_mass: [f64; 2],
    pub(crate) inv_rgb: f64,
    pub(crate) has_friction: bool,
    /// The static transmission-error excitation, if any (`docs/theory.md` section 10.5).
    pub(crate) transmission_error: Option<StaticTransmissionError>,
}

impl fmt::Debug for GearPair {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GearPair")
            .field("geometry", &self.geometry)
            .field("stiffness", &self.stiffness)
            .field("contact", &self.contact)
            .field("friction", &self.friction)
            .field("load_sharing", &self.sharing)
            .field("inertia", &self.inertia)
            .field("mass", &self.mass)
            .field("bearing_stiffness", &self.bearing_stiffness)
            .field("bearing_damping", &self.bearing_damping)
            .field("shaft_damping", &self.shaft_damping)
            .field("drag_torque", &self.drag_torque)
            .field("drive", &self.drive)
            .finish()
    }
}

impl GearPair {
    /// The paper's pair (Table 1) under the paper's idling excitation; the same as
    /// `GearPair::builder().build()`.
    ///
    /// # Examples
    /// ```
    /// let pair = geardyn::GearPair::table1();
    /// assert_eq!(pair.geometry().pinion_teeth(), 19);
    /// ```
    pub fn table1() -> Self {
        Self::builder()
            .build()
            .expect("the Table 1 preset is valid")
    }

    /// The gear geometry.
    pub fn geometry(&self) -> &GearGeometry {
        &self.geometry
    }
    /// The mesh stiffness model.
    pub fn stiffness(&self) -> &StiffnessModel {
        &self.stiffness
    }
    /// The contact force law.
    pub fn contact(&self) -> &ContactModel {
        &self.contact
    }
    /// The tooth friction.
    pub fn friction(&self) -> &CoulombFriction {
        &self.friction
    }
    /// The load sharing between tooth pairs.
    pub fn load_sharing(&self) -> &SharingModel {
        &self.sharing
    }
    /// Moments of inertia `[J_p, J_g]` \[kg m^2\].
    pub fn inertia(&self) -> [f64; 2] {
        self.inertia
    }
    /// Masses `[m_p, m_g]` \[kg\].
    pub fn masses(&self) -> [f64; 2] {
        self.mass
    }
    /// Bearing stiffnesses `[pinion_x, gear_x, pinion_y, gear_y]` \[N/m\].
    pub fn bearing_stiffness(&self) -> [f64; 4] {
        self.bearing_stiffness
    }
    /// Bearing damping `[pinion_x, gear_x, pinion_y, gear_y]` \[N s/m\].
    pub fn bearing_damping(&self) -> [f64; 4] {
        self.bearing_damping
    }
    /// Damping of the gear-shaft interface `C_s` \[N m s/rad\].
    pub fn shaft_damping(&self) -> f64 {
        self.shaft_damping
    }
    /// Constant drag torque on the gear `T_s` \[N m\].
    pub fn drag_torque(&self) -> f64 {
        self.drag_torque
    }
    /// The pinion drive.
    pub fn drive(&self) -> &PinionDrive {
        &self.drive
    }
    /// Half the backlash `eta` \[m\] (from the contact law).
    pub fn half_backlash(&self) -> f64 {
        self.contact.half_backlash()
    }

    /// The mass matrix `M = diag(J_p, J_g, m_p, m_g, m_p, m_g)` on
    /// `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]` [kg m^2, kg m^2, kg, kg, kg, kg]
    /// (`docs/theory.md` section 6). [`GearPair::linearize`] adds the matching stiffness and
    /// damping matrices.
    ///
    /// # Examples
    /// ```
    /// let pair = geardyn::GearPair::table1();
    /// let m = pair.mass_matrix();
    /// assert_eq!(m[(1, 1)], pair.inertia()[1]);
    /// assert_eq!(m[(4, 4)], pair.masses()[0]);
    /// assert_eq!(m[(0, 1)], 0.0);
    /// ```
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        Matrix6::from_diagonal(&Vector6::from(self.mass_diagonal()))
    }

    /// The diagonal of [`GearPair::mass_matrix`].
    pub(crate) fn mass_diagonal(&self) -> [f64; 6] {
        let [jp, jg] = self.inertia;
        let [mp, mg] = self.mass;
        [jp, jg, mp, mg, mp, mg]
    }

    /// Effective mass along the drive line of action of the torsional mode,
    /// `1 / (R_pb^2 / J_p + R_gb^2 / J_g)` \[kg\].
    pub fn effective_mass(&self) -> f64 {
        1.0 / (self.rpb * self.rpb / self.inertia[0] + self.rgb * self.rgb / self.inertia[1])
    }

    /// The pinion excitation amplitude `A_crit` \[rad/s^2\] above which the drive flank
    /// unloads and the gear starts to rattle, in closed form (see
    /// [`analysis::rattle_threshold`](crate::pair::rattle_threshold)) for this pair's
    /// gear inertia, shaft damping, drag torque, tooth ratio and prescribed mean speed and
    /// excitation frequency.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if the pinion is
    /// torque-driven (the threshold assumes prescribed motion) or if the mean speed or drag
    /// torque is negative.
    ///
    /// # Examples
    /// ```
    /// let a_crit = geardyn::GearPair::table1().rattle_threshold()?;
    /// assert!((a_crit - 313.1).abs() < 0.1); // the paper's A = 1000 rad/s^2 rattles
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn rattle_threshold(&self) -> crate::error::Result<f64> {
        match &self.drive {
            PinionDrive::Prescribed(m) => crate::pair::rattle_threshold(
                self.inertia[1],
                self.shaft_damping,
                self.drag_torque,
                self.rgb / self.rpb,
                m.mean_speed(),
                m.excitation_frequency(),
            ),
            PinionDrive::Torque(_) => Err(crate::error::Error::invalid(
                "drive",
                "torque",
                "the rattle threshold needs a prescribed pinion motion",
            )),
        }
    }

    /// Number of position components in the state: 5 with prescribed pinion motion, 6 with
    /// an applied torque. The rates follow the positions (see [`state`](super::state)).
    ///
    /// # Examples
    /// ```
    /// use geardyn::GearPair;
    /// use geardyn::pair::state;
    /// let pair = GearPair::table1();
    /// let mut y0 = pair.initial_state();
    /// y0[state::Z + pair.positions()] = -0.01; // the gear starts 10 mm/s behind
    /// assert_eq!(y0.len(), 2 * pair.positions());
    /// ```
    #[inline]
    pub fn positions(&self) -> usize {
        match self.drive {
            PinionDrive::Prescribed(_) => 5,
            PinionDrive::Torque(_) => 6,
        }
    }

    /// Pinion angle and speed at `(t, y)`.
    #[inline]
    pub(crate) fn pinion(&self, t: f64, y: &[f64]) -> (f64, f64) {
        match &self.drive {
            PinionDrive::Prescribed(m) => {
                let (angle, speed, _) = m.kinematics(t);
                (angle, speed)
            }
            PinionDrive::Torque(_) => (y[5], y[11]),
        }
    }

    /// Both flanks' gaps and gap rates from the state, using the relative coordinate.
    #[inline]
    pub(crate) fn gaps_from_state(&self, y: &[f64]) -> ([f64; 2], [f64; 2]) {
        let n = self.positions();
        let mut gap = [0.0; 2];
        let mut rate = [0.0; 2];
        for (f, g) in self.gradient.iter().enumerate() {
            // R_pb theta_p - R_gb theta_g = -z; the lateral part from the gradient.
            let mut d = -y[0];
            let mut r = -y[n];
            for j in 0..4 {
                d += g[2 + j] * y[1 + j];
                r += g[2 + j] * y[n + 1 + j];
            }
            gap[f] = d;
            rate[f] = r;
        }
        (gap, rate)
    }

    /// Contact and friction of both flanks added into `force`; returns the normal forces
    /// and, if `want_stiffness`, every flank's stiffness (else only engaged flanks').
    #[inline(never)]
    pub(crate) fn mesh_into(
        &self,
        theta_p: f64,
        gap: [f64; 2],
        rate: [f64; 2],
        qdot: &[f64; 6],
        want_stiffness: bool,
        force: &mut [f64; 6],
    ) -> ([f64; 2], [f64; 2]) {
        let (gap, rate) = match &self.transmission_error {
            None => (gap, rate),
            Some(te) => te.adjust(theta_p, qdot[0], gap, rate),
        };
        let mut normal = [0.0; 2];
        let mut k = [0.0; 2];
        for (f, &flank) in Flank::BOTH.iter().enumerate() {
            let engaged = self.contact.in_contact(flank, gap[f]);
            if !engaged && !want_stiffness {
                continue;
            }
            k[f] = self.stiffness.stiffness(flank, theta_p);
            if !engaged {
                continue;
            }
            let n = self.contact.force(flank, gap[f], rate[f], k[f]);
            normal[f] = n;
            let g = &self.gradient[f];
            for j in 0..6 {
                force[j] -= n * g[j];
            }
            if self.has_friction && n != 0.0 {
                self.add_friction(flank, theta_p, n, qdot, force);
            }
        }
        (normal, k)
    }

    /// Tooth friction of one flank added into `force`. Kept out of line so that the
    /// frictionless right-hand side does not carry its set-up.
    #[inline(never)]
    fn add_friction(
        &self,
        flank: Flank,
        theta_p: f64,
        n: f64,
        qdot: &[f64; 6],
        force: &mut [f64; 6],
    ) {
        let load = FlankLoad {
            flank,
            angle: self.geometry.flank_angle(flank, theta_p),
            normal_force: n,
        };
        self.friction
            .add_generalized_force(&self.geometry, &self.sharing, load, qdot, force);
    }

    /// Contact and friction forces of the mesh at absolute coordinates `q`, `qdot`.
    ///
    /// This is the piece a downstream drivetrain model embeds: it depends only on the
    /// pair's geometry, stiffness, contact law and friction, not on bearings, drag or the
    /// pinion drive. The pinion angle `q[0]` sets the stiffness phase.
    ///
    /// # Examples
    /// ```
    /// let pair = geardyn::GearPair::table1();
    /// let eta = pair.half_backlash();
    /// // Drive flank pressed by 2 eta along the line of action.
    /// let q = [0.0, 0.0, 0.0, 0.0, 3.0 * eta, 0.0];
    /// let f = pair.mesh_force(&q, &[0.0; 6]);
    /// assert!(f.normal[0] > 0.0 && f.normal[1] == 0.0);
    /// assert!(f.generalized[geardyn::pair::coord::Y_P] < 0.0); // the pinion is pushed back
    /// ```
    pub fn mesh_force(&self, q: &[f64; 6], qdot: &[f64; 6]) -> MeshForce {
        let mut gap = [0.0; 2];
        let mut rate = [0.0; 2];
        for f in 0..2 {
            let g = &self.gradient[f];
            gap[f] = (0..6).map(|j| g[j] * q[j]).sum();
            rate[f] = (0..6).map(|j| g[j] * qdot[j]).sum();
        }
        let mut generalized = [0.0; 6];
        let (normal, stiffness) = self.mesh_into(q[0], gap, rate, qdot, true, &mut generalized);
        MeshForce {
            normal,
            stiffness,
            generalized,
        }
    }

    /// Contact and friction forces of the mesh from the flank gaps `[delta_d, delta_c]` \[m\]
    /// and their rates \[m/s\] computed by the caller, with the pinion angle \[rad\] for the
    /// stiffness phase and the absolute velocities `qdot` for friction.
    ///
    /// Use this from a model that integrates its own relative coordinates: the gaps are
    /// micrometres, and computing them as `R_pb theta_p - R_gb theta_g` from absolute
    /// angles at speed loses them to cancellation.
    pub fn mesh_force_from_gaps(
        &self,
        pinion_angle: f64,
        gaps: [f64; 2],
        gap_rates: [f64; 2],
        qdot: &[f64; 6],
    ) -> MeshForce {
        let mut generalized = [0.0; 6];
        let (normal, stiffness) =
            self.mesh_into(pinion_angle, gaps, gap_rates, qdot, true, &mut generalized);
        MeshForce {
            normal,
            stiffness,
            generalized,
        }
    }

    /// Every generalized force on `q` at time `t` [N m, N m, N, N, N, N]: mesh contact and
    /// friction, bearings, the gear's shaft damping and drag torque, and the pinion torque
    /// when the pinion is torque-driven (with prescribed motion the pinion torque is
    /// whatever the motion needs, see [`GearPair::drive_torque`], and is not included).
    pub fn generalized_force(&self, t: f64, c: &Coordinates) -> [f64; 6] {
        let mut force = self.mesh_force(&c.q, &c.qdot).generalized;
        self.add_supports(c.q[2..6].try_into().unwrap(), &c.qdot, &mut force);
        if let PinionDrive::Torque(tp) = &self.drive {
            force[0] += tp(t);
        }
        force
    }

    #[inline]
    pub(crate) fn add_supports(&self, lateral: &[f64; 4], qdot: &[f64; 6], force: &mut [f64; 6]) {
        for j in 0..4 {
            force[2 + j] -=
                self.bearing_stiffness[j] * lateral[j] + self.bearing_damping[j] * qdot[2 + j];
        }
        force[1] -= self.drag_torque + self.shaft_damping * qdot[1];
    }

    /// Absolute coordinates and velocities for the state `y` at time `t`.
    ///
    /// # Panics
    /// If `y.len()` is not [`OdeSystem::dim`].
    pub fn coordinates(&self, t: f64, y: &[f64]) -> Coordinates {
        assert_eq!(y.len(), self.dim(), "state length");
        let n = self.positions();
        let (theta_p, omega_p) = self.pinion(t, y);
        let theta_g = (y[0] + self.rpb * theta_p) / self.rgb;
        let omega_g = (y[n] + self.rpb * omega_p) / self.rgb;
        Coordinates {
            q: [theta_p, theta_g, y[1], y[2], y[3], y[4]],
            qdot: [omega_p, omega_g, y[n + 1], y[n + 2], y[n + 3], y[n + 4]],
        }
    }

    /// The state for absolute coordinates `c` (the pinion's part is ignored under
    /// prescribed motion, where it follows from `t`).
    pub fn state_from(&self, c: &Coordinates) -> Vec<f64> {
        let n = self.positions();
        let mut y = vec![0.0; 2 * n];
        y[0] = self.rgb * c.q[1] - self.rpb * c.q[0];
        y[n] = self.rgb * c.qdot[1] - self.rpb * c.qdot[0];
        y[1..5].copy_from_slice(&c.q[2..6]);
        y[n + 1..n + 5].copy_from_slice(&c.qdot[2..6]);
        if n == 6 {
            y[5] = c.q[0];
            y[11] = c.qdot[0];
        }
        y
    }

    /// The default initial state: the gear centred in the backlash (`delta_d = 0`),
    /// turning at the rigid kinematic speed, lateral motion at rest; that is `z = 0` and
    /// `zdot = 0` with everything else zero. A torque-driven pinion starts at angle 0 and
    /// speed 0.
    pub fn initial_state(&self) -> Vec<f64> {
        vec![0.0; self.dim()]
    }

    /// The signed gaps `[delta_d, delta_c]` \[m\] of the state; `delta_d` is the DTE.
    ///
    /// # Panics
    /// If `y` is shorter than the state ([`OdeSystem::dim`]).
    pub fn gaps(&self, y: &[f64]) -> [f64; 2] {
        self.gaps_from_state(y).0
    }

    /// The gap rates `[ddelta_d/dt, ddelta_c/dt]` \[m/s\] of the state.
    ///
    /// # Panics
    /// If `y` is shorter than the state ([`OdeSystem::dim`]).
    pub fn gap_rates(&self, y: &[f64]) -> [f64; 2] {
        self.gaps_from_state(y).1
    }

    /// The mesh forces (normal forces, stiffnesses, generalized force) of the state.
    ///
    /// # Panics
    /// If `y` is shorter than the state ([`OdeSystem::dim`]).
    pub fn mesh_state(&self, t: f64, y: &[f64]) -> MeshForce {
        let c = self.coordinates(t, y);
        let (gap, rate) = self.gaps_from_state(y);
        let mut generalized = [0.0; 6];
        let (normal, stiffness) =
            self.mesh_into(c.q[0], gap, rate, &c.qdot, true, &mut generalized);
        MeshForce {
            normal,
            stiffness,
            generalized,
        }
    }

    /// The torque on the pinion \[N m\]: under prescribed motion the torque needed to drive
    /// it, `J_p thetaddot_p - Q_thetap` (mesh contact and friction); under an applied torque
    /// the applied `T_p(t)`.
    ///
    /// # Panics
    /// If `y` is shorter than the state ([`OdeSystem::dim`]).
    pub fn drive_torque(&self, t: f64, y: &[f64]) -> f64 {
        match &self.drive {
            PinionDrive::Prescribed(m) => {
                let mesh = self.mesh_state(t, y);
                self.inertia[0] * m.acceleration(t) - mesh.generalized[0]
            }
            PinionDrive::Torque(tp) => tp(t),
        }
    }

    /// The mechanical energy of the state: kinetic, bearings and each flank's contact
    /// potential (at the flank's current stiffness, and at the gap the contact law sees:
    /// less the static transmission error when one is set, `delta_f - s_f e_f`).
    ///
    /// # Panics
    /// If `y` is shorter than the state ([`OdeSystem::dim`]).
    pub fn energy(&self, t: f64, y: &[f64]) -> Energy {
        let c = self.coordinates(t, y);
        let m = self.mass_diagonal();
        let kinetic = 0.5 * (0..6).map(|j| m[j] * c.qdot[j] * c.qdot[j]).sum::<f64>();
        let bearings = 0.5
            * (0..4)
                .map(|j| self.bearing_stiffness[j] * c.q[2 + j] * c.q[2 + j])
                .sum::<f64>();
        let mut gap = self.gaps(y);
        if let Some(te) = &self.transmission_error {
            gap = te.adjust(c.q[0], c.qdot[0], gap, [0.0; 2]).0;
        }
        let mut contact = [0.0; 2];
        for (f, &flank) in Flank::BOTH.iter().enumerate() {
            let k = self.stiffness.stiffness(flank, c.q[0]);
            contact[f] = self.contact.potential(flank, gap[f], k);
        }
        Energy {
            kinetic,
            bearings,
            contact,
        }
    }

    /// What each of the pair's event functions marks, in the order the solver sees them
    /// ([`OdeSystem::events`]): for each flank, one [`PairEvent::Contact`] per zone boundary
    /// of the contact law; then, with a torque-driven pinion, one [`PairEvent::Jump`] per
    /// jump angle of each flank.
    ///
    /// # Examples
    /// ```
    /// use geardyn::GearPair;
    /// use geardyn::ode::OdeSystem;
    /// use geardyn::pair::PairEvent;
    ///
    /// let pair = GearPair::table1(); // Dion's law: onset and end of the smoothing zone
    /// assert_eq!(pair.event_map().len(), pair.event_count());
    /// let onsets = pair.event_map().iter().filter_map(|e| e.onset()).count();
    /// assert_eq!(onsets, 2); // one per flank
    /// assert!(pair.event_map().iter().all(|e| e.is_contact()));
    /// ```
    pub fn event_map(&self) -> &[PairEvent] {
        &self.event_map
    }

    /// The contact-zone boundaries (penetrations \[m\]) the pair reports as events.
    pub fn event_boundaries(&self) -> &[f64] {
        &self.boundaries
    }
}
