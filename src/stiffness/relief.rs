//! Tip relief (ISO 21771 terms): the unloaded separation of a modified tooth pair.

use crate::error::{Error, Result};
use crate::geometry::GearGeometry;

/// The shape of a tip relief over its extent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReliefShape {
    /// Straight: `C_a (1 - d / L_a)` at roll distance `d` into the extent from the tip.
    Linear,
    /// Parabolic: `C_a (1 - d / L_a)^2`.
    Parabolic,
}

/// A tip relief of one gear: amount `C_a` \[m\] at the tip, extent `L_a` \[m\] along the
/// line of action measured from the tip contact point (the end of active profile), and
/// shape (ISO 21771: tip relief `C_a`, length of tip relief `L_Ca`).
///
/// # Examples
///
/// ```
/// use geardyn::{ReliefShape, TipRelief};
///
/// let relief = TipRelief::new(10e-6, 1.5e-3, ReliefShape::Linear)?;
/// assert!((relief.deviation(0.0) - 10e-6).abs() < 1e-18); // at the tip
/// assert!((relief.deviation(0.75e-3) - 5e-6).abs() < 1e-18);
/// assert_eq!(relief.deviation(2e-3), 0.0); // below the extent
/// assert!(TipRelief::new(10e-6, 0.0, ReliefShape::Linear).is_err());
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipRelief {
    amount: f64,
    extent: f64,
    shape: ReliefShape,
}

impl TipRelief {
    /// A relief of `amount` \[m\] over `extent` \[m\] of the line of action from the tip.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `relief_amount` when negative or not finite, or
    /// above 1 mm (a relief is microns to tens of microns); `relief_extent` when not
    /// positive and finite. [`TipRelief::check_fits`] checks the extent against a geometry.
    pub fn new(amount: f64, extent: f64, shape: ReliefShape) -> Result<Self> {
        if !(0.0..=1e-3).contains(&amount) {
            return Err(Error::invalid(
                "relief_amount",
                amount,
                "expected a tip relief amount in [0, 1e-3] m",
            ));
        }
        if !(extent > 0.0 && extent.is_finite()) {
            return Err(Error::invalid(
                "relief_extent",
                extent,
                "expected a positive, finite relief extent [m]",
            ));
        }
        Ok(TipRelief {
            amount,
            extent,
            shape,
        })
    }

    /// Relief amount `C_a` \[m\].
    pub fn amount(&self) -> f64 {
        self.amount
    }

    /// Relief extent `L_a` along the line of action \[m\].
    pub fn extent(&self) -> f64 {
        self.extent
    }

    /// The relief's shape.
    pub fn shape(&self) -> ReliefShape {
        self.shape
    }

    /// The material removed \[m\] (normal to the profile, along the line of action) at roll
    /// distance `from_tip` \[m\] below the tip contact point: 0 past the extent.
    pub fn deviation(&self, from_tip: f64) -> f64 {
        if !(from_tip < self.extent) {
            return 0.0;
        }
        let u = 1.0 - from_tip.max(0.0) / self.extent;
        match self.shape {
            ReliefShape::Linear => self.amount * u,
            ReliefShape::Parabolic => self.amount * u * u,
        }
    }

    /// Checks that the relief is no longer than the active profile `s_d - s_a` of
    /// `geometry`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `relief_extent` when longer.
    pub fn check_fits(&self, geometry: &GearGeometry) -> Result<()> {
        let profile = geometry.end_of_contact() - geometry.start_of_contact();
        if self.extent > profile {
            return Err(Error::invalid(
                "relief_extent",
                self.extent,
                format!("expected a relief no longer than the active profile, {profile} m"),
            ));
        }
        Ok(())
    }
}

/// The unloaded separation \[m\] of a tooth pair at `s` \[m\] on the line of action (from T1)
/// from the tip reliefs `[pinion, gear]`: the pinion's tip meets the gear at `s_d`, the
/// gear's at `s_a`.
pub fn pair_separation(geometry: &GearGeometry, reliefs: [Option<&TipRelief>; 2], s: f64) -> f64 {
    let pinion = reliefs[0].map_or(0.0, |r| r.deviation(geometry.end_of_contact() - s));
    let gear = reliefs[1].map_or(0.0, |r| r.deviation(s - geometry.start_of_contact()));
    pinion + gear
}
