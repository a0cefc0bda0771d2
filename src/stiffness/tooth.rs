//! One tooth as a non-uniform cantilever on its involute-and-fillet profile: the
//! potential-energy compliances of bending, shear and axial compression, and the
//! fillet-foundation (gear body) compliance of Sainsot et al. (2004).

use crate::error::{Error, Result};
use crate::geometry::{GearBlank, Material, check_teeth, check_tooth_form};
use crate::numerics::Quadrature;
use std::f64::consts::FRAC_PI_2;

/// Sainsot et al.'s curve-fit coefficients `(A, B, C, D, E, F)` of `L*`, `M*`, `P*`, `Q*`
/// as functions of `h_f = r_f / r_int` and `theta_f`:
/// `X* = A / theta_f^2 + B h_f^2 + C h_f / theta_f + D / theta_f + E h_f + F`.
const BODY_FIT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Range of each fitted coefficient over the cases Sainsot et al. fitted (as ROSS checks
/// them); outside, the fit extrapolates.
const BODY_FIT_RANGE: [(f64, f64); 4] = [(6.82, 6.94), (1.08, 3.29), (2.56, 13.47), (0.141, 0.62)];

/// Range of `h_f = r_f / r_int` over which Sainsot et al. fitted the body coefficients.
pub const BODY_FIT_RATIO: (f64, f64) = (1.4, 7.0);

/// Range of the root half-angle `theta_f` \[rad\] over which Sainsot et al. fitted them.
pub const BODY_FIT_ANGLE: (f64, f64) = (0.01, 0.12);

/// The four compliances of one tooth for a unit force along the line of action [m/N].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothCompliance {
    /// Bending, `1 / k_b`.
    pub bending: f64,
    /// Shear, `1 / k_s`.
    pub shear: f64,
    /// Axial compression, `1 / k_a`.
    pub axial: f64,
    /// Fillet foundation (gear body), `1 / k_f` (Sainsot et al. 2004).
    pub foundation: f64,
}

impl ToothCompliance {
    /// The sum of the four [m/N]; its inverse is the tooth's stiffness.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// One gear's tooth: its profile (involute from the generating rack, trochoidal fillet
/// of the rack's tip radius), material and blank, and the potential-energy compliance at
/// any contact point on its involute.
///
/// The contact point is named by its profile pressure angle `alpha` (the angle whose
/// tangent is the roll distance over the base radius, `tan alpha = s / R_b`).
///
/// # Examples
///
/// ROSS's fixture tooth (62 teeth, module 2 mm, 20 degrees, 20 mm wide, 35 mm bore):
///
/// ```
/// use geardyn::{GearBlank, Material, ToothProfile};
///
/// let blank = GearBlank::new(0.020, 0.035)?;
/// let tooth = ToothProfile::new(2e-3, 62, 20f64.to_radians(), 1.0, &blank, &Material::steel())?;
/// assert!((tooth.root_radius() - 0.0595).abs() < 1e-15);
/// let root = tooth.stiffness(tooth.start_pressure_angle());
/// let tip = tooth.stiffness(tooth.tip_pressure_angle());
/// assert!(root > tip); // the tooth is stiffer loaded near its root
/// # Ok::<(), geardyn::Error>(())
/// ```
///
/// # References
///
/// Yang & Lin (1987); Tian (2004); Chen & Shao (2011); Ma et al. (2014) (the involute and
/// fillet cantilever); Sainsot, Velex & Duverger (2004) (the body). See `docs/theory.md`,
/// section 10.
#[derive(Debug, Clone, PartialEq)]
pub struct ToothProfile {
    teeth: u32,
    pressure_angle: f64,
    base_radius: f64,
    pitch_radius: f64,
    tip_radius: f64,
    root_radius: f64,
    bore_radius: f64,
    cutter_tip_radius: f64,
    root_angle: f64,
    base_angle: f64,
    fillet_a: f64,
    fillet_b: f64,
    start_pressure_angle: f64,
    tip_pressure_angle: f64,
    face_width: f64,
    youngs_modulus: f64,
    shear_modulus: f64,
    body: [f64; 4],
    extrapolated: bool,
    quadrature: Quadrature,
}

fn involute(a: f64) -> f64 {
    a.tan() - a
}

impl ToothProfile {
    /// The tooth of a gear with module `m` \[m\], `z` teeth, pressure angle `alpha` \[rad\]
    /// and addendum coefficient `h_a`, cut in `blank` of `material`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `module`, `teeth`, `pressure_angle` or
    /// `addendum_coefficient` as [`GearGeometry::new`](crate::GearGeometry::new);
    /// `bore_diameter` when the bore reaches the root circle (`d_i >= 2 r_f`);
    /// `cutter_tip_radius` when it does not fit the rack (`rho_f > c m / (1 - sin alpha)`);
    /// `profile_shift` when not 0 (the profile here is the standard one);
    /// [`Error::InvalidGeometry`] for undercut teeth (the rack's straight flank ends below
    /// the base circle).
    pub fn new(
        module: f64,
        teeth: u32,
        pressure_angle: f64,
        addendum_coefficient: f64,
        blank: &GearBlank,
        material: &Material,
    ) -> Result<Self> {
        if !(module > 0.0 && module.is_finite()) {
            return Err(Error::invalid(
                "module",
                module,
                "expected a positive, finite module [m]",
            ));
        }
        check_teeth("teeth", teeth)?;
        check_tooth_form(pressure_angle, addendum_coefficient)?;
        if blank.profile_shift() != 0.0 {
            return Err(Error::invalid(
                "profile_shift",
                blank.profile_shift(),
                "the potential-energy tooth model takes standard teeth (x = 0); use the \
                 ISO 6336 model for profile-shifted gears",
            ));
        }
        let z = f64::from(teeth);
        let (sin_a, cos_a) = pressure_angle.sin_cos();
        let tan_a = sin_a / cos_a;
        let ha = addendum_coefficient * module;
        let c = blank.tip_clearance_coefficient() * module;
        let pitch_radius = module * z / 2.0;
        let base_radius = pitch_radius * cos_a;
        let tip_radius = pitch_radius + ha;
        let root_radius = pitch_radius - (ha + c);
        let rho_max = c / (1.0 - sin_a);
        let rho = blank.cutter_tip_radius().unwrap_or(rho_max);
        if rho > rho_max * (1.0 + 1e-12) {
            return Err(Error::invalid(
                "cutter_tip_radius",
                rho,
                format!("expected at most c m / (1 - sin alpha) = {rho_max} m"),
            ));
        }
        let bore_radius = blank.bore_diameter() / 2.0;
        if !(bore_radius < root_radius) {
            return Err(Error::invalid(
                "bore_diameter",
                blank.bore_diameter(),
                format!(
                    "expected a bore inside the root circle, diameter < {}",
                    2.0 * root_radius
                ),
            ));
        }
        let leg = base_radius * tan_a - ha / sin_a;
        if !(leg > 0.0) {
            return Err(Error::InvalidGeometry {
                reason: format!(
                    "{teeth} teeth at pressure angle {pressure_angle} rad are undercut: the \
                     involute would start below the base circle"
                ),
            });
        }
        let start_radius = (leg * leg + base_radius * base_radius).sqrt();
        let rho_m = rho / module;
        let root_angle =
            (FRAC_PI_2 + 2.0 * tan_a * (addendum_coefficient - rho_m) + 2.0 * rho_m / cos_a) / z;
        let hf_ratio = if bore_radius > 0.0 {
            root_radius / bore_radius
        } else {
            f64::INFINITY
        };
        let body = BODY_FIT.map(|[a, b, cc, d, e, f]| {
            let h = hf_ratio.min(BODY_FIT_RATIO.1 * 10.0);
            a / (root_angle * root_angle)
                + b * h * h
                + cc * h / root_angle
                + d / root_angle
                + e * h
                + f
        });
        let extrapolated = !(BODY_FIT_RATIO.0..=BODY_FIT_RATIO.1).contains(&hf_ratio)
            || !(BODY_FIT_ANGLE.0..=BODY_FIT_ANGLE.1).contains(&root_angle)
            || body
                .iter()
                .zip(BODY_FIT_RANGE)
                .any(|(v, (lo, hi))| !(lo..=hi).contains(v));
        Ok(ToothProfile {
            teeth,
            pressure_angle,
            base_radius,
            pitch_radius,
            tip_radius,
            root_radius,
            bore_radius,
            cutter_tip_radius: rho,
            root_angle,
            base_angle: std::f64::consts::PI / (2.0 * z) + involute(pressure_angle),
            fillet_a: ha + c - rho,
            fillet_b: std::f64::consts::PI * module / 4.0 + ha * tan_a + rho * cos_a,
            start_pressure_angle: (base_radius / start_radius).acos(),
            tip_pressure_angle: (base_radius / tip_radius).acos(),
            face_width: blank.face_width(),
            youngs_modulus: material.youngs_modulus(),
            shear_modulus: material.shear_modulus(),
            body,
            extrapolated,
            quadrature: Quadrature::new(16, 4),
        })
    }

    /// Number of teeth `z`.
    pub fn teeth(&self) -> u32 {
        self.teeth
    }

    /// Base radius `r_b` \[m\].
    pub fn base_radius(&self) -> f64 {
        self.base_radius
    }

    /// Pitch radius `r_p = m z / 2` \[m\].
    pub fn pitch_radius(&self) -> f64 {
        self.pitch_radius
    }

    /// Tip radius `r_a = r_p + h_a m` \[m\].
    pub fn tip_radius(&self) -> f64 {
        self.tip_radius
    }

    /// Root radius `r_f = r_p - (h_a + c) m` \[m\].
    pub fn root_radius(&self) -> f64 {
        self.root_radius
    }

    /// Cutter tip radius `rho_f` \[m\].
    pub fn cutter_tip_radius(&self) -> f64 {
        self.cutter_tip_radius
    }

    /// Half-angle of the tooth at the root circle,
    /// `theta_f = (pi / 2 + 2 tan(alpha) (h_a - rho_f / m) + 2 rho_f / (m cos alpha)) / z` \[rad\].
    pub fn root_angle(&self) -> f64 {
        self.root_angle
    }

    /// Half-angle of the tooth at the base circle, `theta_b = pi / (2 z) + inv(alpha)` \[rad\].
    pub fn base_angle(&self) -> f64 {
        self.base_angle
    }

    /// The fillet (trochoid) constants `(a, b)` \[m\]: `a = (h_a + c) m - rho_f`,
    /// `b = pi m / 4 + h_a m tan(alpha) + rho_f cos(alpha)`.
    pub fn fillet_constants(&self) -> (f64, f64) {
        (self.fillet_a, self.fillet_b)
    }

    /// Profile pressure angle where the involute starts (end of the fillet) \[rad\].
    pub fn start_pressure_angle(&self) -> f64 {
        self.start_pressure_angle
    }

    /// Profile pressure angle at the tip circle, `acos(r_b / r_a)` \[rad\].
    pub fn tip_pressure_angle(&self) -> f64 {
        self.tip_pressure_angle
    }

    /// Sainsot et al.'s body coefficients `[L*, M*, P*, Q*]` for this blank.
    pub fn body_coefficients(&self) -> [f64; 4] {
        self.body
    }

    /// Whether the body coefficients extrapolate Sainsot et al.'s fit: `h_f = r_f / r_int`
    /// outside [`BODY_FIT_RATIO`], `theta_f` outside [`BODY_FIT_ANGLE`], or a coefficient
    /// outside the range of the fitted cases. The result is then less certain (a solid
    /// disc, `r_int = 0`, always extrapolates); see `docs/theory.md`, section 10.
    pub fn body_fit_extrapolated(&self) -> bool {
        self.extrapolated
    }

    /// Involute point at the parameter `tau` (the force angle at that point): half
    /// thickness `x`, radial position `y`, and `dy/dtau` \[m\].
    fn involute_point(&self, tau: f64) -> (f64, f64, f64) {
        let (s, c) = tau.sin_cos();
        let u = tau + self.base_angle;
        let rb = self.base_radius;
        (rb * (u * c - s), rb * (u * s + c), rb * u * c)
    }

    /// Fillet point at the rack angle `gamma`: `x`, `y` and `dy/dgamma` \[m\].
    fn fillet_point(&self, gamma: f64) -> (f64, f64, f64) {
        let (a1, b1, rp, rho) = (
            self.fillet_a,
            self.fillet_b,
            self.pitch_radius,
            self.cutter_tip_radius,
        );
        let (sg, cg) = gamma.sin_cos();
        let cot = cg / sg;
        let phi = (a1 * cot + b1) / rp;
        let dphi = -a1 / (sg * sg) / rp;
        let arm = a1 / sg + rho;
        let darm = -a1 * cg / (sg * sg);
        let (sp, cp) = phi.sin_cos();
        let (sd, cd) = (gamma - phi).sin_cos();
        let x = rp * sp - arm * cd;
        let y = rp * cp - arm * sd;
        let dy = -rp * sp * dphi - darm * sd - arm * cd * (1.0 - dphi);
        (x, y, dy)
    }

    /// The four compliances [m/N] for a unit force along the line of action at the contact
    /// point of profile pressure angle `alpha` \[rad\] (in
    /// `[start_pressure_angle, tip_pressure_angle]` on a real contact).
    pub fn compliance(&self, alpha: f64) -> ToothCompliance {
        let tau_op = alpha.tan() - self.base_angle;
        let (x_op, y_op, _) = self.involute_point(tau_op);
        let (sb, cb) = tau_op.sin_cos();
        let (e, g, w) = (self.youngs_modulus, self.shear_modulus, self.face_width);
        let term = |x: f64, y: f64| {
            let area = 2.0 * x * w;
            let inertia = 2.0 / 3.0 * x * x * x * w;
            let arm = cb * (y_op - y) - x_op * sb;
            [
                arm * arm / (e * inertia),
                1.2 * cb * cb / (g * area),
                sb * sb / (e * area),
            ]
        };
        let mut parts = [0.0; 3];
        for (k, part) in parts.iter_mut().enumerate() {
            let fillet = self
                .quadrature
                .integrate(FRAC_PI_2, self.pressure_angle, |gamma| {
                    let (x, y, dy) = self.fillet_point(gamma);
                    term(x, y)[k] * dy
                });
            let tau_c = self.start_pressure_angle.tan() - self.base_angle;
            let flank = self.quadrature.integrate(tau_c, tau_op, |tau| {
                let (x, y, dy) = self.involute_point(tau);
                term(x, y)[k] * dy
            });
            *part = fillet + flank;
        }
        let [l, m, p, q] = self.body;
        let sf = 2.0 * self.root_radius * self.root_angle;
        let u = (y_op - self.root_radius) / sf;
        let tb = sb / cb;
        let foundation = cb * cb / (e * w) * (l * u * u + m * u + p * (1.0 + q * tb * tb));
        ToothCompliance {
            bending: parts[0],
            shear: parts[1],
            axial: parts[2],
            foundation,
        }
    }

    /// The tooth's stiffness `1 / (1/k_b + 1/k_s + 1/k_a + 1/k_f)` [N/m] at the contact
    /// point of profile pressure angle `alpha` \[rad\].
    pub fn stiffness(&self, alpha: f64) -> f64 {
        1.0 / self.compliance(alpha).total()
    }
}

/// Hertzian contact stiffness of two teeth of face width `b` \[m\]:
/// `k_h = pi b / (2 ((1 - nu_1^2) / E_1 + (1 - nu_2^2) / E_2))`, which for one material is
/// Yang & Lin's `pi E b / (4 (1 - nu^2))` [N/m], independent of the contact position.
pub fn hertzian_stiffness(face_width: f64, pinion: &Material, gear: &Material) -> f64 {
    let c = |m: &Material| (1.0 - m.poisson_ratio().powi(2)) / m.youngs_modulus();
    std::f64::consts::PI * face_width / (2.0 * (c(pinion) + c(gear)))
}
