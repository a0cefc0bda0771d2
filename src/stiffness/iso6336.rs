//! ISO 6336-1 (method B) single-tooth and mesh stiffness, as a rectangular (or trapezoidal)
//! mesh curve.

use super::{MeshStiffness, RectangularStiffness, StiffnessModel, TabulatedStiffness};
use crate::error::{Error, Result};
use crate::geometry::{Flank, GearBlank, GearGeometry, Material};

/// The coefficients `C_1 .. C_9` of the `q'` series [mm um / N] (ISO 6336-1:2006, Table 8).
pub const ISO_Q_COEFFICIENTS: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];

/// Young's modulus of the steel the ISO stiffness values refer to \[Pa\].
pub const ISO_STEEL_MODULUS: f64 = 206e9;

/// `1 N / (mm um)`, the unit of ISO 6336's stiffness per face width, in \[N/m^2\].
const ISO_UNIT: f64 = 1e9;

/// ISO 6336-1 method B stiffness of a spur pair: the theoretical single-tooth stiffness
/// `c'_th = 1 / q'` from the `q'` series (with the profile shifts `x_1`, `x_2` of the
/// blanks), the single-tooth stiffness `c' = c'_th C_M C_R C_B (E / E_steel)` and the mesh
/// stiffness `c_gamma_alpha = c' (0.75 eps_alpha + 0.25)`, all per unit face width in
/// ISO's unit N/(mm um); then a rectangular mesh curve of face width `b` with `K_s = c' b`
/// and `K_d = 1.75 c' b`, whose cycle mean is `c_gamma_alpha b`.
///
/// Corrections: `C_M = 0.8` (solid-disc theory to measured gears); `C_R = 1` (a blank
/// without a web); `C_B = [1 + 0.5 (1.2 - h_fP / m)] [1 - 0.02 (20 - alpha[deg])]` with the
/// basic rack dedendum `h_fP = (h_a + c) m`, averaged over the two gears; `E` is
/// `2 E_1 E_2 / (E_1 + E_2)`. The line load is taken as at least 100 N/mm (no load
/// correction).
///
/// # Examples
///
/// ```
/// use geardyn::{GearBlank, GearGeometry, Iso6336Stiffness, Material, MeshStiffness, Flank};
///
/// let g = GearGeometry::table1();
/// let blank = GearBlank::new(0.020, 0.016)?;
/// let iso = Iso6336Stiffness::new(&g, [blank; 2], [Material::steel(); 2])?;
/// assert!((iso.theoretical_single_tooth() - 16.45).abs() < 0.01); // N/(mm um)
/// assert!((iso.stiffness(Flank::Drive, 0.0) / iso.stiffness(Flank::Drive, 0.3) - 1.75).abs() < 1e-12);
/// # Ok::<(), geardyn::Error>(())
/// ```
///
/// # References
///
/// ISO 6336-1:2006, *Calculation of load capacity of spur and helical gears, part 1*,
/// section 9 (method B); `docs/theory.md`, section 10.
#[derive(Debug, Clone, PartialEq)]
pub struct Iso6336Stiffness {
    c_theoretical: f64,
    c_single: f64,
    c_mesh: f64,
    corrections: [f64; 3],
    rectangular: RectangularStiffness,
}

impl Iso6336Stiffness {
    /// The ISO 6336-1 stiffness of `geometry` with the blanks and materials `[pinion, gear]`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `profile_shift` when `q'` is not positive (shifts far
    /// outside the series' range); the errors of [`RectangularStiffness::new`].
    pub fn new(
        geometry: &GearGeometry,
        blanks: [GearBlank; 2],
        materials: [Material; 2],
    ) -> Result<Self> {
        let z1 = f64::from(geometry.pinion_teeth());
        let z2 = f64::from(geometry.gear_teeth());
        let (x1, x2) = (blanks[0].profile_shift(), blanks[1].profile_shift());
        let q = q_prime(z1, z2, x1, x2);
        if !(q > 0.0) {
            return Err(Error::invalid(
                "profile_shift",
                x1,
                "the profile shifts give no positive flexibility q' in ISO 6336-1's series",
            ));
        }
        let c_theoretical = 1.0 / q;
        let alpha_deg = geometry.pressure_angle().to_degrees();
        let ha = geometry.addendum_coefficient();
        let cb = |b: &GearBlank| {
            let hfp = ha + b.tip_clearance_coefficient();
            (1.0 + 0.5 * (1.2 - hfp)) * (1.0 - 0.02 * (20.0 - alpha_deg))
        };
        let c_b = 0.5 * (cb(&blanks[0]) + cb(&blanks[1]));
        let (e1, e2) = (materials[0].youngs_modulus(), materials[1].youngs_modulus());
        let e_ratio = 2.0 * e1 * e2 / (e1 + e2) / ISO_STEEL_MODULUS;
        let (c_m, c_r) = (0.8, 1.0);
        let c_single = c_theoretical * c_m * c_r * c_b * e_ratio;
        let sigma = geometry.contact_ratio();
        let c_mesh = c_single * (0.75 * sigma + 0.25);
        let width = blanks[0].face_width().min(blanks[1].face_width());
        let k_single = c_single * ISO_UNIT * width;
        let rectangular = RectangularStiffness::new(geometry, 1.75 * k_single, k_single)?;
        Ok(Iso6336Stiffness {
            c_theoretical,
            c_single,
            c_mesh,
            corrections: [c_m, c_r, c_b],
            rectangular,
        })
    }

    /// Theoretical single-tooth stiffness `c'_th = 1 / q'` [N/(mm um)].
    pub fn theoretical_single_tooth(&self) -> f64 {
        self.c_theoretical
    }

    /// Single-tooth stiffness `c'` [N/(mm um)].
    pub fn single_tooth(&self) -> f64 {
        self.c_single
    }

    /// Mesh stiffness `c_gamma_alpha = c' (0.75 eps_alpha + 0.25)` [N/(mm um)].
    pub fn mesh(&self) -> f64 {
        self.c_mesh
    }

    /// The corrections `[C_M, C_R, C_B]` [-].
    pub fn corrections(&self) -> [f64; 3] {
        self.corrections
    }

    /// The rectangular mesh curve (`K_s = c' b`, `K_d = 1.75 c' b`) [N/m].
    pub fn rectangular(&self) -> &RectangularStiffness {
        &self.rectangular
    }

    /// The same levels with trapezoidal transitions: each jump of the rectangle (a pair
    /// entering at phase 0, one leaving at `(sigma - 1) theta_m`) becomes a linear ramp of
    /// width `transition` \[rad of pinion angle\] centred on it, so the curve is
    /// continuous, still `K_d` and `K_s` between the ramps, and keeps the cycle mean
    /// `c_gamma_alpha b`. Each flank reads it at its own phase angle, so the coast flank
    /// keeps the coast phase.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `transition` unless `0 < transition < min((sigma -
    /// 1) theta_m, (2 - sigma) theta_m)` (a ramp must fit inside each zone).
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::{Flank, GearBlank, GearGeometry, Iso6336Stiffness, Material, MeshStiffness};
    ///
    /// let g = GearGeometry::table1();
    /// let iso = Iso6336Stiffness::new(&g, [GearBlank::new(0.020, 0.016)?; 2], [Material::steel(); 2])?;
    /// let trapezoid = iso.trapezoidal(0.1 * g.mesh_angle())?;
    /// let (kd, ks) = (iso.rectangular().k_double(), iso.rectangular().k_single());
    /// assert!((trapezoid.stiffness(Flank::Drive, 0.0) - 0.5 * (kd + ks)).abs() < 1e-3);
    /// assert!(trapezoid.jump_angles(Flank::Drive).is_empty());
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn trapezoidal(&self, transition: f64) -> Result<TabulatedStiffness> {
        let g = self.rectangular.geometry();
        let (tm, dz) = (g.mesh_angle(), g.double_contact_angle());
        let widest = widest_transition(g);
        if !(transition > 0.0 && transition < widest) {
            return Err(Error::invalid(
                "transition",
                transition,
                format!("expected a ramp width in (0, {widest}) rad, inside each contact zone"),
            ));
        }
        let (kd, ks) = (self.rectangular.k_double(), self.rectangular.k_single());
        let (h, mid) = (transition / 2.0, 0.5 * (kd + ks));
        let angles = vec![0.0, h, dz - h, dz + h, tm - h, tm];
        TabulatedStiffness::new(g, angles, vec![mid, kd, kd, ks, ks, mid])
    }
}

/// The bound on [`Iso6336Stiffness::trapezoidal`]'s ramp width for geometry `g`: the shorter
/// of the double- and single-contact zones, `min(sigma - 1, 2 - sigma) theta_m` \[rad\].
pub(crate) fn widest_transition(g: &GearGeometry) -> f64 {
    let (tm, dz) = (g.mesh_angle(), g.double_contact_angle());
    dz.min(tm - dz)
}

/// ISO 6336-1's flexibility series
/// `q' = C1 + C2/z1 + C3/z2 + C4 x1 + C5 x1/z1 + C6 x2 + C7 x2/z2 + C8 x1^2 + C9 x2^2`
/// [mm um / N] for the (virtual) tooth numbers `z1`, `z2` and profile shifts `x1`, `x2`.
pub fn q_prime(z1: f64, z2: f64, x1: f64, x2: f64) -> f64 {
    let c = ISO_Q_COEFFICIENTS;
    c[0] + c[1] / z1
        + c[2] / z2
        + c[3] * x1
        + c[4] * x1 / z1
        + c[5] * x2
        + c[6] * x2 / z2
        + c[7] * x1 * x1
        + c[8] * x2 * x2
}

impl MeshStiffness for Iso6336Stiffness {
    #[inline]
    fn stiffness(&self, flank: Flank, pinion_angle: f64) -> f64 {
        self.rectangular.stiffness(flank, pinion_angle)
    }
    fn period(&self) -> Option<f64> {
        self.rectangular.period()
    }
    fn jump_angles(&self, flank: Flank) -> Vec<f64> {
        self.rectangular.jump_angles(flank)
    }
    fn geometry(&self) -> Option<&GearGeometry> {
        MeshStiffness::geometry(&self.rectangular)
    }
}

/// The ISO model runs as its rectangular curve (no extra variant on the hot path).
impl From<Iso6336Stiffness> for StiffnessModel {
    fn from(model: Iso6336Stiffness) -> Self {
        StiffnessModel::Rectangular(model.rectangular)
    }
}
