//! Mesh stiffness models: the [`MeshStiffness`] trait and its implementations.
//!
//! Each flank reads the stiffness at its own phase angle (drive `theta_d = theta_p`, coast
//! `theta_c = phi_c - theta_p`, see [`GearGeometry::flank_angle`](crate::GearGeometry::flank_angle)),
//! which is what makes a time-varying mesh asymmetric: at the same pinion angle one flank can
//! be in double-tooth contact and the other in single-tooth contact.
//!
//! | model | stiffness |
//! |---|---|
//! | [`ConstantStiffness`] | time-invariant, `K_mean = K_d (sigma - 1) + K_s (2 - sigma)` (paper eq. 16) |
//! | [`RectangularStiffness`] | `K_d` in the double-tooth zone, `K_s` in the single-tooth zone |
//! | [`TabulatedStiffness`] | a user curve over one mesh cycle (e.g. from a finite-element model) |
//! | [`Iso6336Stiffness`] | ISO 6336-1 method B `c'` and `c_gamma_alpha`, as a rectangular curve |
//! | [`PotentialEnergyStiffness`] | from the teeth: potential-energy tooth compliances, body and Hertz, tabulated |
//!
//! Their constructors accept stiffnesses in `(0, 1e15]` N/m: real steel spur gear meshes
//! are below `1e11 N/m`, and far stiffer ones overflow the contact force or make the
//! integration intractably stiff.
//!
//! # References
//!
//! Chen, Shao & Lim (2012), section 2.1, eqs. 2-7 and 16, Figure 3.

mod constant;
mod excitation;
mod iso6336;
mod potential;
mod rectangular;
mod relief;
mod tabulated;
mod tooth;

pub use constant::ConstantStiffness;
pub use excitation::StaticTransmissionError;
#[cfg(feature = "serde")]
pub(crate) use iso6336::widest_transition;
pub use iso6336::{ISO_Q_COEFFICIENTS, ISO_STEEL_MODULUS, Iso6336Stiffness, q_prime};
pub use potential::{
    DEFAULT_ZONE_POINTS, MAX_ZONE_POINTS, PairCompliance, PotentialEnergyStiffness,
};
pub use rectangular::RectangularStiffness;
pub use relief::{ReliefShape, TipRelief, pair_separation};
pub use tabulated::TabulatedStiffness;
pub use tooth::{
    BODY_FIT_ANGLE, BODY_FIT_RATIO, ToothCompliance, ToothProfile, hertzian_stiffness,
};

use crate::geometry::{Flank, GearGeometry};
use std::sync::Arc;

/// A mesh stiffness: the stiffness `K` [N/m] each flank presents at a given pinion angle.
///
/// Implementations map the pinion angle to the flank's own phase angle themselves. The
/// required method is called from the right-hand side of the equations of motion, so it must
/// be cheap, allocation-free and infallible.
///
/// # Examples
///
/// A user model, stiffer on the drive flank:
///
/// ```
/// use geardyn::{Flank, MeshStiffness};
///
/// #[derive(Debug)]
/// struct Lopsided;
///
/// impl MeshStiffness for Lopsided {
///     fn stiffness(&self, flank: Flank, _pinion_angle: f64) -> f64 {
///         match flank {
///             Flank::Drive => 9e8,
///             Flank::Coast => 7e8,
///         }
///     }
/// }
///
/// assert!(Lopsided.stiffness(Flank::Drive, 0.3) > Lopsided.stiffness(Flank::Coast, 0.3));
/// assert!(Lopsided.period().is_none());
/// ```
pub trait MeshStiffness: Send + Sync + std::fmt::Debug {
    /// Stiffness of `flank` at the pinion angle `pinion_angle` \[rad\], in [N/m].
    fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64;

    /// The period [rad of pinion angle] if the stiffness is periodic (usually the mesh angle
    /// `theta_m`); `None` (the default) for a constant or aperiodic stiffness.
    fn period(&self) -> Option<f64> {
        None
    }

    /// Pinion angles in `[0, period)` \[rad\] at which this flank's stiffness jumps; they repeat
    /// with [`MeshStiffness::period`]. An integrator should stop on them. Default: none.
    fn jump_angles(&self, flank: Flank) -> Vec<f64> {
        let _ = flank;
        Vec::new()
    }

    /// The gear geometry the model was built for, if it depends on one; `None` (the
    /// default) for a model that does not. A pair refuses a model built for another
    /// geometry than its own.
    fn geometry(&self) -> Option<&GearGeometry> {
        None
    }
}

macro_rules! forward_mesh_stiffness {
    ($($ptr:ty),*) => {$(
        impl<T: MeshStiffness + ?Sized> MeshStiffness for $ptr {
            fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64 {
                (**self).stiffness(flank, pinion_angle)
            }
            fn period(&self) -> Option<f64> {
                (**self).period()
            }
            fn jump_angles(&self, flank: Flank) -> Vec<f64> {
                (**self).jump_angles(flank)
            }
            fn geometry(&self) -> Option<&GearGeometry> {
                (**self).geometry()
            }
        }
    )*};
}

forward_mesh_stiffness!(&T, Box<T>, Arc<T>);

model_enum! {
    /// The mesh stiffness model of a pair: a built-in model held by value (called without
    /// dynamic dispatch on the right-hand side) or a user model behind a trait object.
    ///
    /// Every built-in model converts into it, so the builder takes any of them:
    /// `GearPair::builder().stiffness(ConstantStiffness::table1())`; a user model goes in
    /// with [`StiffnessModel::custom`].
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{Flank, MeshStiffness, RectangularStiffness, StiffnessModel};
    ///
    /// let model = StiffnessModel::from(RectangularStiffness::table1());
    /// assert!((model.stiffness(Flank::Drive, 0.0) - 10.3e8).abs() < 1e-3);
    ///
    /// #[derive(Debug)]
    /// struct Stiff;
    /// impl MeshStiffness for Stiff {
    ///     fn stiffness(&self, _: Flank, _: f64) -> f64 {
    ///         2e9
    ///     }
    /// }
    /// assert!(StiffnessModel::custom(Stiff).is_custom());
    /// ```
    pub enum StiffnessModel: dyn MeshStiffness, each_stiffness {
        /// [`ConstantStiffness`]: the time-invariant model.
        Constant(ConstantStiffness),
        /// [`RectangularStiffness`]: the rectangular time-varying, asymmetric model.
        Rectangular(RectangularStiffness),
        /// [`TabulatedStiffness`]: a curve over one mesh cycle.
        Tabulated(TabulatedStiffness),
        /// [`PotentialEnergyStiffness`]: computed from the teeth, tabulated.
        PotentialEnergy(PotentialEnergyStiffness),
    }
}

impl MeshStiffness for StiffnessModel {
    #[inline]
    fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64 {
        each_stiffness!(self, m => m.stiffness(flank, pinion_angle))
    }
    fn period(&self) -> Option<f64> {
        each_stiffness!(self, m => m.period())
    }
    fn jump_angles(&self, flank: Flank) -> Vec<f64> {
        each_stiffness!(self, m => m.jump_angles(flank))
    }
    fn geometry(&self) -> Option<&GearGeometry> {
        each_stiffness!(self, m => MeshStiffness::geometry(m))
    }
}

/// Largest mesh stiffness accepted by the models of this module [N/m].
///
/// Steel spur gears have mesh stiffnesses of about `2e10 N/m` per metre of face width, so
/// real meshes stay below `1e11 N/m`. Far stiffer meshes make the contact frequency too
/// high to integrate in any useful time, and near `f64::MAX` the force `K u` overflows and
/// the equations of motion fill with NaN.
pub(crate) const MAX_STIFFNESS: f64 = 1e15;

/// Checks a stiffness value: positive, finite and at most [`MAX_STIFFNESS`].
pub(crate) fn check_stiffness(name: &'static str, value: f64) -> crate::error::Result<f64> {
    match stiffness_problem(value) {
        None => Ok(value),
        Some(reason) => Err(crate::error::Error::invalid(name, value, reason)),
    }
}

/// Why `value` is not an acceptable stiffness, or `None` if it is.
pub(crate) fn stiffness_problem(value: f64) -> Option<&'static str> {
    if !(value > 0.0 && value.is_finite()) {
        Some("expected a positive, finite stiffness [N/m]")
    } else if value > MAX_STIFFNESS {
        Some(
            "expected at most 1e15 N/m: real meshes are below 1e11 N/m, and stiffer ones \
             overflow the contact force or cannot be integrated",
        )
    } else {
        None
    }
}

/// The time-invariant mean stiffness `K_d (sigma - 1) + K_s (2 - sigma)` (paper eq. 16).
pub(crate) fn mean_stiffness(contact_ratio: f64, k_double: f64, k_single: f64) -> f64 {
    k_double * (contact_ratio - 1.0) + k_single * (2.0 - contact_ratio)
}
