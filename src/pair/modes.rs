//! Linearised modes of the pair: the mass, stiffness and damping matrices about a contact
//! state, and the natural frequencies, damping ratios and mode shapes they give
//! (`docs/theory.md` section 9).

use std::f64::consts::PI;

use nalgebra::{Matrix6, Vector6};

use super::model::GearPair;
use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::geometry::Flank;
use crate::numerics::diagonal_mass_modes;
use crate::pair::{ContactState, PinionDrive, coord};
use crate::stiffness::{MeshStiffness, stiffness_problem};

pub(super) use crate::numerics::EIGEN_ITERATIONS;

/// Where the flanks' mesh stiffness `K` comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum MeshStiffnessSource {
    /// The pair's stiffness model at this pinion angle \[rad\].
    PinionAngle(f64),
    /// This value on both flanks \[N/m\].
    Value(f64),
}

/// The state about which [`GearPair::linearize`] and [`GearPair::modes`] linearise the pair:
/// which flanks are closed, at which penetration and mesh stiffness, and which coordinates
/// are constrained.
///
/// Setters are infallible and chainable; the values are checked when the pair is linearised.
/// Defaults:
///
/// | setter | default |
/// |---|---|
/// | contact state ([`Linearization::new`]) | — (required) |
/// | [`penetration`](Linearization::penetration) of each closed flank | `2 eta`, where the law's `K` is its secant stiffness |
/// | mesh stiffness `K` | the pair's stiffness model at [`pinion_angle`](Linearization::pinion_angle) 0, each flank at its own phase; or [`mesh_stiffness`](Linearization::mesh_stiffness) on both flanks |
/// | [`pinion_fixed`](Linearization::pinion_fixed) | the drive's choice: fixed under a [`PrescribedMotion`](crate::PrescribedMotion), free under a torque |
/// | [`rigid_bearings`](Linearization::rigid_bearings) | `false`: the four lateral coordinates are free |
///
/// # Examples
/// ```
/// use geardyn::{ContactState, Flank, GearPair};
/// use geardyn::pair::Linearization;
///
/// let pair = GearPair::table1();
/// let k_mean = 8.847068e8;
/// let modes = pair.modes(&Linearization::closed(Flank::Drive).mesh_stiffness(k_mean))?;
/// assert_eq!(modes.len(), 5); // the prescribed pinion's rotation is constrained
/// let open = pair.modes(&Linearization::new(ContactState::Free))?;
/// assert_eq!(open.modes[0].angular_frequency, 0.0); // the gear turns freely in the backlash
/// # Ok::<(), geardyn::Error>(())
/// ```
#[must_use]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization {
    contact: ContactState,
    penetration: Option<f64>,
    stiffness: MeshStiffnessSource,
    pinion_fixed: Option<bool>,
    rigid_bearings: bool,
}

impl Linearization {
    /// Linearisation about `contact`: [`ContactState::Free`] (both flanks open),
    /// [`ContactState::Drive`], [`ContactState::Coast`] or [`ContactState::Both`] (both
    /// flanks closed at the same penetration); every other setting at its default.
    pub fn new(contact: ContactState) -> Self {
        Linearization {
            contact,
            penetration: None,
            stiffness: MeshStiffnessSource::PinionAngle(0.0),
            pinion_fixed: None,
            rigid_bearings: false,
        }
    }

    /// Both flanks open: the gear inside the backlash.
    pub fn open() -> Self {
        Self::new(ContactState::Free)
    }

    /// Only `flank` closed.
    pub fn closed(flank: Flank) -> Self {
        Self::new(match flank {
            Flank::Drive => ContactState::Drive,
            Flank::Coast => ContactState::Coast,
        })
    }

    /// The penetration `u` \[m\] of each closed flank, at zero gap rate (default `2 eta`).
    pub fn penetration(mut self, penetration: f64) -> Self {
        self.penetration = Some(penetration);
        self
    }

    /// Take each flank's mesh stiffness from the pair's stiffness model at this pinion angle
    /// \[rad\] (default 0); replaces an earlier [`Linearization::mesh_stiffness`].
    pub fn pinion_angle(mut self, angle: f64) -> Self {
        self.stiffness = MeshStiffnessSource::PinionAngle(angle);
        self
    }

    /// Use this mesh stiffness `K` \[N/m\] on both flanks instead of the pair's model (for
    /// example `K_mean`); replaces an earlier [`Linearization::pinion_angle`].
    pub fn mesh_stiffness(mut self, stiffness: f64) -> Self {
        self.stiffness = MeshStiffnessSource::Value(stiffness);
        self
    }

    /// Constrain the pinion's rotation (`true`, 5 or 1 free coordinates) or leave it free
    /// (`false`). Default: constrained under a prescribed motion, free under a torque drive.
    pub fn pinion_fixed(mut self, fixed: bool) -> Self {
        self.pinion_fixed = Some(fixed);
        self
    }

    /// Remove the four lateral coordinates (infinitely stiff bearings), leaving the two
    /// rotations (or the gear's alone). Default `false`.
    pub fn rigid_bearings(mut self, rigid: bool) -> Self {
        self.rigid_bearings = rigid;
        self
    }

    /// The contact state.
    pub fn contact_state(&self) -> ContactState {
        self.contact
    }
}

/// The pair linearised about a contact state: `M q'' + C q' + K q = 0` on the perturbation
/// of `q = [theta_p, theta_g, x_p, x_g, y_p, y_g]`, with the coordinates that stay free.
///
/// Made by [`GearPair::linearize`]; the matrices are the full 6 x 6 ones (constraints only
/// select the free coordinates, [`LinearizedPair::free_coordinates`]). See
/// `docs/theory.md` section 9.
///
/// # Examples
/// ```
/// use geardyn::{Flank, GearPair};
/// use geardyn::pair::Linearization;
///
/// let pair = GearPair::table1();
/// let lin = pair.linearize(&Linearization::closed(Flank::Drive).mesh_stiffness(8.8e8))?;
/// let (rpb, kt) = (pair.geometry().pinion_base_radius(), lin.tangent_stiffness(Flank::Drive));
/// assert!((lin.stiffness()[(0, 0)] - kt * rpb * rpb).abs() < 1e-9 * kt * rpb * rpb);
/// assert_eq!(lin.free_coordinates(), &[1, 2, 3, 4, 5]);
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LinearizedPair {
    contact: ContactState,
    penetration: f64,
    pub(super) mass: Matrix6<f64>,
    pub(super) stiffness: Matrix6<f64>,
    pub(super) damping: Matrix6<f64>,
    pub(super) free: Vec<usize>,
    mesh_stiffness: [f64; 2],
    tangent_stiffness: [f64; 2],
    tangent_damping: [f64; 2],
}

/// One mode of a [`LinearizedPair`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Mode {
    /// Natural frequency `f = omega / (2 pi)` \[Hz\]; 0 for a rigid-body mode.
    pub frequency: f64,
    /// Undamped angular frequency `omega` \[rad/s\], from `K phi = omega^2 M phi`.
    pub angular_frequency: f64,
    /// Modal damping ratio `zeta = phi^T C phi / (2 omega)` [-]; `None` for a rigid-body
    /// mode (`omega = 0`). It may exceed 1: Table 1's bearing dampers make the bearing modes
    /// heavily overdamped.
    pub damping_ratio: Option<f64>,
    /// Modal damping `phi^T C phi = 2 zeta omega` \[1/s\]; for a rigid-body mode the rate at
    /// which its velocity decays.
    pub modal_damping: f64,
    /// Mode shape `phi` on `q` [rad, rad, m, m, m, m], mass-normalised (`phi^T M phi = 1`),
    /// 0 on constrained coordinates, signed so that its mass-weighted component
    /// `sqrt(M_jj) phi_j` of largest magnitude is positive.
    pub shape: Vector6<f64>,
}

/// The modes of a [`LinearizedPair`], sorted by frequency (rigid-body modes first).
///
/// # Examples
/// ```
/// use geardyn::{Flank, GearPair};
/// use geardyn::pair::Linearization;
///
/// let modes = GearPair::table1().modes(&Linearization::closed(Flank::Coast))?;
/// for mode in &modes.modes {
///     println!("{:8.1} Hz  zeta = {:?}", mode.frequency, mode.damping_ratio);
/// }
/// assert!(modes.frequencies().windows(2).all(|w| w[0] <= w[1]));
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Modes {
    /// The modes, by increasing frequency; as many as free coordinates.
    pub modes: Vec<Mode>,
    /// Indices into `q` of the free coordinates (see [`coord`]), ascending.
    pub free_coordinates: Vec<usize>,
}

impl Modes {
    /// Number of modes (free coordinates).
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// Whether there are no modes (never, for a pair: the gear's rotation is always free).
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }

    /// The natural frequencies \[Hz\], ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency).collect()
    }

    /// The modes in order of frequency.
    pub fn iter(&self) -> std::slice::Iter<'_, Mode> {
        self.modes.iter()
    }
}

impl<'a> IntoIterator for &'a Modes {
    type Item = &'a Mode;
    type IntoIter = std::slice::Iter<'a, Mode>;
    fn into_iter(self) -> Self::IntoIter {
        self.modes.iter()
    }
}

impl LinearizedPair {
    /// The contact state linearised about.
    pub fn contact_state(&self) -> ContactState {
        self.contact
    }
    /// The penetration `u` of each closed flank \[m\].
    pub fn penetration(&self) -> f64 {
        self.penetration
    }
    /// The mass matrix `M` (the same as [`GearPair::mass_matrix`]).
    pub fn mass(&self) -> &Matrix6<f64> {
        &self.mass
    }
    /// The stiffness matrix `K`: the four bearing springs on the lateral diagonal and
    /// `k_t G_f^T G_f` for each closed flank [N m/rad, N/rad, N/m].
    pub fn stiffness(&self) -> &Matrix6<f64> {
        &self.stiffness
    }
    /// The damping matrix `C`: the bearing dampers, the shaft damping `C_s` on `theta_g` and
    /// `c_t G_f^T G_f` for each closed flank [N m s/rad, N s/rad, N s/m].
    pub fn damping(&self) -> &Matrix6<f64> {
        &self.damping
    }
    /// Indices into `q` of the free coordinates ([`coord`]), ascending.
    pub fn free_coordinates(&self) -> &[usize] {
        &self.free
    }
    /// The mesh stiffness `K` of `flank` \[N/m\], closed or not.
    pub fn mesh_stiffness(&self, flank: Flank) -> f64 {
        self.mesh_stiffness[flank.index()]
    }
    /// The tangent contact stiffness `k_t = dN_f / d delta_f` of `flank` \[N/m\]
    /// ([`ContactLaw::tangent_stiffness`]); 0 for an open flank.
    pub fn tangent_stiffness(&self, flank: Flank) -> f64 {
        self.tangent_stiffness[flank.index()]
    }
    /// The tangent contact damping `c_t` of `flank` \[N s/m\]
    /// ([`ContactLaw::tangent_damping`]); 0 for an open flank.
    pub fn tangent_damping(&self, flank: Flank) -> f64 {
        self.tangent_damping[flank.index()]
    }

    /// Natural frequencies, damping ratios and mass-normalised mode shapes on the free
    /// coordinates, from the symmetric eigenproblem `A psi = omega^2 psi` with
    /// `A = M^(-1/2) K M^(-1/2)` (`M` is diagonal and positive) and `phi = M^(-1/2) psi`.
    ///
    /// Eigenvalues below `1e-12` of the largest are round-off of rigid-body modes and are
    /// reported as `omega = 0`. The damping ratio is the modal projection
    /// `phi^T C phi / (2 omega)`, exact when `C` is diagonal in the modes and otherwise the
    /// usual approximation ignoring the modes' coupling through `C`. Where frequencies
    /// repeat (isotropic bearings with the mesh open) the shapes are one M-orthonormal basis
    /// of the mode space, and the damping ratios refer to that basis.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `stiffness` if the eigensolver does not converge
    /// (not expected for the finite matrices [`GearPair::linearize`] produces).
    pub fn modes(&self) -> Result<Modes> {
        let free = &self.free;
        let modes = diagonal_mass_modes(
            6,
            free,
            |i| self.mass[(i, i)],
            |i, j| self.stiffness[(i, j)],
            self.stiffness.amax(),
        )?
        .into_iter()
        .map(|(omega, shape)| {
            let shape = Vector6::from_iterator(shape.iter().copied());
            let modal_damping = (shape.transpose() * self.damping * shape)[(0, 0)];
            Mode {
                frequency: omega / (2.0 * PI),
                angular_frequency: omega,
                damping_ratio: (omega > 0.0).then(|| modal_damping / (2.0 * omega)),
                modal_damping,
                shape,
            }
        })
        .collect();
        Ok(Modes {
            modes,
            free_coordinates: free.clone(),
        })
    }
}

impl GearPair {
    /// The pair linearised about the contact state `at`: mass, stiffness and damping
    /// matrices and the free coordinates (`docs/theory.md` section 9).
    ///
    /// `K` holds the bearing springs and, for each closed flank, `k_t G_f^T G_f` with the
    /// tangent stiffness `k_t` of the contact law at the flank's penetration and mesh
    /// stiffness ([`ContactLaw::tangent_stiffness`]) and the gap gradient `G_f`
    /// ([`GearGeometry::gap_gradient`](crate::GearGeometry::gap_gradient)); `C` the bearing
    /// dampers, the shaft damping `C_s` on `theta_g` and `c_t G_f^T G_f`
    /// ([`ContactLaw::tangent_damping`]). A closed flank's gap is set to `s (eta + u)`
    /// (`s` the flank's sign), where the penetration is `u`. Friction, the drag torque and
    /// the pinion drive's torque do not enter: the drag and drive torques are constant in
    /// `q`, and Coulomb friction has no linearisation about sticking teeth.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming
    /// - `penetration` if it is not positive and finite, or if a closed flank is not in
    ///   contact at it (`eta + u` rounds to `eta`, or a custom law's `in_contact` says so);
    /// - `pinion_angle` if it is not finite;
    /// - `mesh_stiffness` if the given value, or the pair's model at the pinion angle, is not
    ///   a valid stiffness (positive, finite, at most `1e15 N/m`);
    /// - `tangent_stiffness` or `tangent_damping` if the contact law's value at a closed
    ///   flank is negative or not finite, or makes a matrix entry overflow.
    ///
    /// # Examples
    /// ```
    /// use geardyn::{Flank, GearPair};
    /// use geardyn::pair::Linearization;
    ///
    /// let pair = GearPair::table1();
    /// let lin = pair.linearize(&Linearization::closed(Flank::Drive))?;
    /// // Dion's law at u = 2 eta has the tangent Delta K; at pinion angle 0 K = K_d.
    /// assert!((lin.tangent_stiffness(Flank::Drive) - 4.0 / 3.0 * 10.3e8).abs() < 1.0);
    /// assert!(pair.linearize(&Linearization::closed(Flank::Drive).penetration(-1e-6)).is_err());
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn linearize(&self, at: &Linearization) -> Result<LinearizedPair> {
        let eta = self.contact.half_backlash();
        let penetration = match at.penetration {
            None => 2.0 * eta,
            Some(u) if u > 0.0 && u.is_finite() => u,
            Some(u) => {
                return Err(Error::invalid(
                    "penetration",
                    u,
                    "expected a positive, finite penetration [m] of the closed flanks",
                ));
            }
        };
        let mut mesh_stiffness = [0.0; 2];
        let mut tangent_stiffness = [0.0; 2];
        let mut tangent_damping = [0.0; 2];
        for flank in Flank::BOTH {
            let f = flank.index();
            [mesh_stiffness[f], tangent_stiffness[f], tangent_damping[f]] =
                self.linearized_flank(at, flank, penetration)?;
        }
        let (stiffness, damping) =
            self.linearized_matrices(at, tangent_stiffness, tangent_damping)?;

        let pinion_fixed = at
            .pinion_fixed
            .unwrap_or(matches!(self.drive, PinionDrive::Prescribed(_)));
        let free = (0..6)
            .filter(|&j| !(pinion_fixed && j == coord::THETA_P))
            .filter(|&j| !(at.rigid_bearings && j >= coord::X_P))
            .collect();
        Ok(LinearizedPair {
            contact: at.contact,
            penetration,
            mass: self.mass_matrix(),
            stiffness,
            damping,
            free,
            mesh_stiffness,
            tangent_stiffness,
            tangent_damping,
        })
    }

    /// The mesh stiffness, the contact law's tangent stiffness and its tangent damping of
    /// `flank` for [`GearPair::linearize`] (the tangents 0 if the flank is open).
    fn linearized_flank(
        &self,
        at: &Linearization,
        flank: Flank,
        penetration: f64,
    ) -> Result<[f64; 3]> {
        let eta = self.contact.half_backlash();
        let k = match at.stiffness {
            MeshStiffnessSource::Value(k) => k,
            MeshStiffnessSource::PinionAngle(angle) => {
                if !angle.is_finite() {
                    return Err(Error::invalid(
                        "pinion_angle",
                        angle,
                        "expected a finite pinion angle [rad]",
                    ));
                }
                self.stiffness.stiffness(flank, angle)
            }
        };
        if let Some(reason) = stiffness_problem(k) {
            let reason = match at.stiffness {
                MeshStiffnessSource::Value(_) => reason.to_string(),
                MeshStiffnessSource::PinionAngle(angle) => format!(
                    "the stiffness model gives this on the {flank:?} flank at pinion angle \
                     {angle} rad; {reason}"
                ),
            };
            return Err(Error::invalid("mesh_stiffness", k, reason));
        }
        if !at.contact.engages(flank) {
            return Ok([k, 0.0, 0.0]);
        }
        let gap = flank.sign() * (eta + penetration);
        if !self.contact.in_contact(flank, gap) {
            return Err(Error::invalid(
                "penetration",
                penetration,
                format!(
                    "the {flank:?} flank is not in contact at this penetration (gap {gap} m \
                     with half backlash {eta} m)"
                ),
            ));
        }
        let kt = self.contact.tangent_stiffness(flank, gap, k);
        if !(kt >= 0.0 && kt.is_finite()) {
            return Err(Error::invalid(
                "tangent_stiffness",
                kt,
                format!(
                    "the contact law's tangent stiffness on the {flank:?} flank at \
                     penetration {penetration} m must be non-negative and finite [N/m]"
                ),
            ));
        }
        let ct = self.contact.tangent_damping(flank, gap, k);
        if !(ct >= 0.0 && ct.is_finite()) {
            return Err(Error::invalid(
                "tangent_damping",
                ct,
                format!(
                    "the contact law's tangent damping on the {flank:?} flank at \
                     penetration {penetration} m must be non-negative and finite [N s/m]"
                ),
            ));
        }
        Ok([k, kt, ct])
    }

    /// The stiffness and damping matrices of [`GearPair::linearize`] from the closed flanks'
    /// tangents.
    fn linearized_matrices(
        &self,
        at: &Linearization,
        tangent_stiffness: [f64; 2],
        tangent_damping: [f64; 2],
    ) -> Result<(Matrix6<f64>, Matrix6<f64>)> {
        let mut stiffness = Matrix6::zeros();
        let mut damping = Matrix6::zeros();
        for j in 0..4 {
            stiffness[(2 + j, 2 + j)] = self.bearing_stiffness[j];
            damping[(2 + j, 2 + j)] = self.bearing_damping[j];
        }
        damping[(coord::THETA_G, coord::THETA_G)] = self.shaft_damping;
        for flank in Flank::BOTH {
            let f = flank.index();
            if !at.contact.engages(flank) {
                continue;
            }
            let g = Vector6::from(self.gradient[f]);
            let outer = g * g.transpose();
            stiffness += outer * tangent_stiffness[f];
            damping += outer * tangent_damping[f];
        }
        // The bearing terms are finite (the builder checks them): only a mesh term can
        // overflow, k_t or c_t times a squared base radius.
        for (name, matrix, values) in [
            ("tangent_stiffness", &stiffness, tangent_stiffness),
            ("tangent_damping", &damping, tangent_damping),
        ] {
            if matrix.iter().any(|x| !x.is_finite()) {
                return Err(Error::invalid(
                    name,
                    values[0].max(values[1]),
                    "the linearised mesh term overflows the matrices",
                ));
            }
        }

        Ok((stiffness, damping))
    }

    /// The natural frequencies, damping ratios and mode shapes of the pair linearised about
    /// `at`: [`GearPair::linearize`] followed by [`LinearizedPair::modes`].
    ///
    /// # Errors
    /// As [`GearPair::linearize`].
    ///
    /// # Examples
    /// The torsional mesh mode with rigid bearings and a free pinion is
    /// `sqrt(k_t / m_eff)`, next to the rigid-body rotation of the pair:
    /// ```
    /// use geardyn::{Flank, GearPair};
    /// use geardyn::pair::Linearization;
    ///
    /// let pair = GearPair::table1();
    /// let at = Linearization::closed(Flank::Drive)
    ///     .mesh_stiffness(8.8e8)
    ///     .pinion_fixed(false)
    ///     .rigid_bearings(true);
    /// let modes = pair.modes(&at)?;
    /// let kt = 4.0 / 3.0 * 8.8e8; // Dion's tangent at the default u = 2 eta
    /// let omega = (kt / pair.effective_mass()).sqrt();
    /// assert_eq!(modes.modes[0].angular_frequency, 0.0);
    /// assert!((modes.modes[1].angular_frequency - omega).abs() < 1e-9 * omega);
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn modes(&self, at: &Linearization) -> Result<Modes> {
        self.linearize(at)?.modes()
    }
}
