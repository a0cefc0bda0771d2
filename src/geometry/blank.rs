//! Materials and gear blanks: what the tooth-stiffness models and the blank's mass need
//! besides the involute geometry.

use crate::error::{Error, Result};
use std::f64::consts::PI;

/// An isotropic, linear-elastic gear material.
///
/// # Examples
///
/// ```
/// use geardyn::Material;
///
/// let steel = Material::new(206e9, 0.3, 7810.0)?;
/// assert!((steel.shear_modulus() - 206e9 / 2.6).abs() < 1.0);
/// assert!(Material::new(206e9, 0.5, 7810.0).is_err()); // incompressible: not accepted
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    youngs_modulus: f64,
    poisson_ratio: f64,
    density: f64,
}

impl Material {
    /// A material with Young's modulus `E` \[Pa\], Poisson's ratio `nu` [-] and density
    /// `rho` \[kg/m^3\].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `youngs_modulus` or `density` when not positive and
    /// finite, `poisson_ratio` when not in the open interval `(0, 0.5)`.
    pub fn new(youngs_modulus: f64, poisson_ratio: f64, density: f64) -> Result<Self> {
        if !(youngs_modulus > 0.0 && youngs_modulus.is_finite()) {
            return Err(Error::invalid(
                "youngs_modulus",
                youngs_modulus,
                "expected a positive, finite Young's modulus [Pa]",
            ));
        }
        if !(poisson_ratio > 0.0 && poisson_ratio < 0.5) {
            return Err(Error::invalid(
                "poisson_ratio",
                poisson_ratio,
                "expected a Poisson's ratio in (0, 0.5)",
            ));
        }
        if !(density > 0.0 && density.is_finite()) {
            return Err(Error::invalid(
                "density",
                density,
                "expected a positive, finite density [kg/m^3]",
            ));
        }
        Ok(Material {
            youngs_modulus,
            poisson_ratio,
            density,
        })
    }

    /// Gear steel: `E = 206 GPa`, `nu = 0.3`, `rho = 7810 kg/m^3` (the material of ROSS's
    /// gear-mesh regression fixture, and ISO 6336-1's reference `E = 206 000 N/mm^2`).
    pub fn steel() -> Self {
        Material {
            youngs_modulus: 206e9,
            poisson_ratio: 0.3,
            density: 7810.0,
        }
    }

    /// Young's modulus `E` \[Pa\].
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// Poisson's ratio `nu` [-].
    pub fn poisson_ratio(&self) -> f64 {
        self.poisson_ratio
    }

    /// Density `rho` \[kg/m^3\].
    pub fn density(&self) -> f64 {
        self.density
    }

    /// Shear modulus `G = E / (2 (1 + nu))` \[Pa\].
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

impl Default for Material {
    fn default() -> Self {
        Material::steel()
    }
}

/// The body of one gear: face width, bore, the basic-rack coefficients of its teeth and
/// its profile shift.
///
/// Defaults (from [`GearBlank::new`]): tip clearance (dedendum minus addendum) coefficient
/// `c = 0.25`, cutter tip radius `rho_f = c m / (1 - sin alpha)` (the largest that fits the
/// standard rack, what ROSS uses), profile shift `x = 0`.
///
/// # Examples
///
/// Mass and inertia of the blank of ROSS's fixture (62 teeth, module 2 mm, 20 mm wide, 35
/// mm bore), as a hollow cylinder out to the pitch circle:
///
/// ```
/// use geardyn::{GearBlank, Material};
///
/// let blank = GearBlank::new(0.020, 0.035)?;
/// let d = 62.0 * 2e-3;
/// assert!((blank.mass(&Material::steel(), d) - 1.7360332618790646).abs() < 1e-12);
/// assert!(GearBlank::new(0.0, 0.035).is_err());
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearBlank {
    face_width: f64,
    bore_diameter: f64,
    tip_clearance_coefficient: f64,
    cutter_tip_radius: Option<f64>,
    profile_shift: f64,
}

impl GearBlank {
    /// A blank of face width `b` \[m\] on a bore of diameter `d_i` \[m\] (0 for a solid disc).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `face_width` when not positive and finite,
    /// `bore_diameter` when negative or not finite. Whether the bore fits inside the root
    /// circle is checked where the teeth are known (the stiffness models).
    pub fn new(face_width: f64, bore_diameter: f64) -> Result<Self> {
        if !(face_width > 0.0 && face_width.is_finite()) {
            return Err(Error::invalid(
                "face_width",
                face_width,
                "expected a positive, finite face width [m]",
            ));
        }
        if !(bore_diameter >= 0.0 && bore_diameter.is_finite()) {
            return Err(Error::invalid(
                "bore_diameter",
                bore_diameter,
                "expected a finite bore diameter >= 0 [m]",
            ));
        }
        Ok(GearBlank {
            face_width,
            bore_diameter,
            tip_clearance_coefficient: 0.25,
            cutter_tip_radius: None,
            profile_shift: 0.0,
        })
    }

    /// Sets the tip clearance coefficient `c` (dedendum `h_f = (h_a + c) m`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `tip_clearance_coefficient` unless in `(0, 1)`.
    pub fn with_tip_clearance(mut self, coefficient: f64) -> Result<Self> {
        if !(coefficient > 0.0 && coefficient < 1.0) {
            return Err(Error::invalid(
                "tip_clearance_coefficient",
                coefficient,
                "expected a tip clearance coefficient in (0, 1)",
            ));
        }
        self.tip_clearance_coefficient = coefficient;
        Ok(self)
    }

    /// Sets the cutter (basic rack) tip radius `rho_f` \[m\]; the models check that it fits
    /// the rack (`rho_f <= c m / (1 - sin alpha)`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `cutter_tip_radius` when not positive and finite.
    pub fn with_cutter_tip_radius(mut self, radius: f64) -> Result<Self> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(Error::invalid(
                "cutter_tip_radius",
                radius,
                "expected a positive, finite cutter tip radius [m]",
            ));
        }
        self.cutter_tip_radius = Some(radius);
        Ok(self)
    }

    /// Sets the profile shift coefficient `x` [-] (used by the ISO 6336 model; the
    /// potential-energy model accepts only `x = 0`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `profile_shift` unless in `[-1, 1]`.
    pub fn with_profile_shift(mut self, x: f64) -> Result<Self> {
        if !(-1.0..=1.0).contains(&x) {
            return Err(Error::invalid(
                "profile_shift",
                x,
                "expected a profile shift coefficient in [-1, 1]",
            ));
        }
        self.profile_shift = x;
        Ok(self)
    }

    /// Face width `b` \[m\].
    pub fn face_width(&self) -> f64 {
        self.face_width
    }

    /// Bore diameter `d_i` \[m\].
    pub fn bore_diameter(&self) -> f64 {
        self.bore_diameter
    }

    /// Tip clearance coefficient `c` [-].
    pub fn tip_clearance_coefficient(&self) -> f64 {
        self.tip_clearance_coefficient
    }

    /// The cutter tip radius \[m\] if one was set; `None` means the largest that fits the
    /// rack, `c m / (1 - sin alpha)`.
    pub fn cutter_tip_radius(&self) -> Option<f64> {
        self.cutter_tip_radius
    }

    /// Profile shift coefficient `x` [-].
    pub fn profile_shift(&self) -> f64 {
        self.profile_shift
    }

    /// Mass `m = rho pi b (d^2 - d_i^2) / 4` \[kg\] of the blank as a hollow cylinder out to
    /// the diameter `d` \[m\] (the pitch diameter `m z`, as ROSS's `from_geometry` does).
    ///
    /// # References
    ///
    /// Friswell et al. (2010), *Dynamics of Rotating Machines*, appendix 1.
    pub fn mass(&self, material: &Material, outer_diameter: f64) -> f64 {
        let (d, di) = (outer_diameter, self.bore_diameter);
        material.density() * PI * self.face_width * (d * d - di * di) / 4.0
    }

    /// Polar moment of inertia `I_p = m (d^2 + d_i^2) / 8` \[kg m^2\] of the blank as in
    /// [`GearBlank::mass`].
    pub fn polar_inertia(&self, material: &Material, outer_diameter: f64) -> f64 {
        let (d, di) = (outer_diameter, self.bore_diameter);
        self.mass(material, outer_diameter) * (d * d + di * di) / 8.0
    }

    /// Diametral moment of inertia `I_d = I_p / 2 + m b^2 / 12` \[kg m^2\].
    pub fn diametral_inertia(&self, material: &Material, outer_diameter: f64) -> f64 {
        let b = self.face_width;
        self.polar_inertia(material, outer_diameter) / 2.0
            + self.mass(material, outer_diameter) * b * b / 12.0
    }
}
