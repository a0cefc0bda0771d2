//! The potential-energy (PE) mesh stiffness, computed once from the teeth into a periodic
//! table per mesh cycle.

use super::rectangular::zone_jump_angles;
use super::tooth::{ToothCompliance, ToothProfile, hertzian_stiffness};
use super::{MeshStiffness, stiffness_problem};
use crate::error::{Error, Result};
use crate::geometry::{Flank, GearBlank, GearGeometry, Material};
use crate::numerics::cycle_phase_inv;
use std::f64::consts::PI;

/// Default number of table points in each contact zone of the mesh cycle.
pub const DEFAULT_ZONE_POINTS: usize = 10;

/// Largest number of table points per contact zone: beyond it the zone polynomial's
/// monomial coefficients grow (as `2^points`) until rounding, not interpolation, limits
/// the accuracy; 20 points already reach `1e-13` relative.
pub const MAX_ZONE_POINTS: usize = 24;

/// One mesh cycle as one polynomial per contact zone: the double-tooth zone `[0, dz]` and
/// the single-tooth zone `[dz, theta_m]`, so that the jump where a pair leaves is exact and
/// the curve is smooth inside each zone (no interpolation kinks for the integrator's error
/// estimate to trip on).
#[derive(Debug, Clone, PartialEq)]
struct ZonedTable {
    period: f64,
    inv_period: f64,
    split: f64,
    double: ZonePolynomial,
    single: ZonePolynomial,
}

impl ZonedTable {
    #[inline]
    fn eval(&self, angle: f64) -> f64 {
        let r = cycle_phase_inv(angle, self.period, self.inv_period);
        if r < self.split {
            self.double.eval(r)
        } else {
            self.single.eval(r)
        }
    }
}

/// The Chebyshev-Lobatto points `(a + b) / 2 + (b - a) / 2 cos(pi j / (n - 1))`,
/// `j = 0..n`, of `[a, b]` (from `b` down to `a`), `n >= 2`.
fn lobatto_points(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    let (mid, half, deg) = ((a + b) / 2.0, (b - a) / 2.0, (n - 1) as f64);
    (0..n).map(move |j| mid + half * (PI * j as f64 / deg).cos())
}

/// One contact zone's curve: the polynomial of degree `n - 1` through its values at the
/// zone's `n` Chebyshev-Lobatto points, in `t = (r - start) scale - 1` (so `t` runs over
/// `[-1, 1]`), held as monomial coefficients (ascending powers) for Horner's rule.
#[derive(Debug, Clone, PartialEq)]
struct ZonePolynomial {
    start: f64,
    scale: f64,
    points: usize,
    coefficients: Box<[f64]>,
}

impl ZonePolynomial {
    /// The interpolant over `[start, end]` of `values` at [`lobatto_points`]`(start, end,
    /// values.len())`.
    fn new(start: f64, end: f64, values: &[f64]) -> Self {
        let n = values.len();
        let deg = (n - 1) as f64;
        let edge = |j: usize| if j == 0 || j == n - 1 { 0.5 } else { 1.0 };
        // Chebyshev coefficients of the interpolant (a discrete cosine transform).
        let chebyshev = (0..n).map(|k| {
            let sum: f64 = (0..n)
                .map(|j| edge(j) * values[j] * (PI * (j * k) as f64 / deg).cos())
                .sum();
            2.0 * edge(k) * sum / deg
        });
        // Their monomial form: T_0 = 1, T_1 = t, T_{k+1} = 2 t T_k - T_{k-1}.
        let mut basis = vec![vec![0.0; n]; n];
        basis[0][0] = 1.0;
        basis[1][1] = 1.0;
        for k in 2..n {
            for i in 0..n {
                let up = if i > 0 {
                    2.0 * basis[k - 1][i - 1]
                } else {
                    0.0
                };
                basis[k][i] = up - basis[k - 2][i];
            }
        }
        let mut coefficients = vec![0.0; n];
        for (c, t_k) in chebyshev.zip(&basis) {
            for (a, &p) in coefficients.iter_mut().zip(t_k) {
                *a += c * p;
            }
        }
        if n % 2 == 1 {
            coefficients.push(0.0);
        }
        ZonePolynomial {
            start,
            scale: 2.0 / (end - start),
            points: n,
            coefficients: coefficients.into_boxed_slice(),
        }
    }

    /// `p(t)` as `E(t^2) + t O(t^2)`: two independent Horner chains of half the length,
    /// so the latency is about half of plain Horner's (the coefficients are padded to an
    /// even count).
    #[inline]
    fn eval(&self, r: f64) -> f64 {
        let t = (r - self.start) * self.scale - 1.0;
        let t2 = t * t;
        let (mut even, mut odd) = (0.0, 0.0);
        for pair in self.coefficients.chunks_exact(2).rev() {
            even = even * t2 + pair[0];
            odd = odd * t2 + pair[1];
        }
        even + t * odd
    }

    /// The mean over the zone, `(1 / 2) integral_{-1}^{1} p(t) dt`, exact.
    fn mean(&self) -> f64 {
        let even = self.coefficients.iter().enumerate().step_by(2);
        even.map(|(k, &a)| a / (k + 1) as f64).sum()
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
/// construction, into one polynomial per contact zone, interpolating the curve at the
/// zone's `points` Chebyshev-Lobatto points and read by Horner's rule on the hot path
/// (no search, no interpolation kinks inside a zone); it jumps where a pair enters (phase 0) and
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
    /// (2 to [`MAX_ZONE_POINTS`]): the curve in each zone is the polynomial of degree
    /// `points - 1` through its values at the zone's Chebyshev-Lobatto points. The curve
    /// is analytic inside a zone, so the error falls geometrically with `points`: for the
    /// paper's gears 8 points keep it below `1e-6` relative, the default 10 below `5e-8`
    /// and 14 below `1e-9` (tested; `docs/theory.md`, section 10).
    ///
    /// # Errors
    ///
    /// As [`PotentialEnergyStiffness::new`]; [`Error::InvalidParameter`] named `points`
    /// when not in `2..=MAX_ZONE_POINTS`.
    pub fn with_points(
        geometry: &GearGeometry,
        blanks: [GearBlank; 2],
        materials: [Material; 2],
        points: usize,
    ) -> Result<Self> {
        if !(2..=MAX_ZONE_POINTS).contains(&points) {
            return Err(Error::invalid(
                "points",
                points as f64,
                "expected 2 to 24 table points per contact zone",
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
        let teeth = Box::new([pinion, gear]);
        let (rpb, lambda) = (geometry.pinion_base_radius(), geometry.base_pitch());
        let (tm, dz) = (geometry.mesh_angle(), geometry.double_contact_angle());
        let mesh = |r: f64, double: bool| {
            let s = sa + r * rpb;
            let pair = |s| pair_stiffness(geometry, &teeth, hertz, s);
            pair(s) + if double { pair(s + lambda) } else { 0.0 }
        };
        let double: Vec<f64> = lobatto_points(0.0, dz, points)
            .map(|r| mesh(r, true))
            .collect();
        let single: Vec<f64> = lobatto_points(dz, tm, points)
            .map(|r| mesh(r, false))
            .collect();
        if let Some(&bad) = double
            .iter()
            .chain(&single)
            .find(|&&v| stiffness_problem(v).is_some())
        {
            return Err(Error::invalid(
                "stiffness",
                bad,
                "the computed mesh stiffness is not a positive, finite value below 1e15 N/m",
            ));
        }
        let table = ZonedTable {
            period: tm,
            inv_period: 1.0 / tm,
            split: dz,
            double: ZonePolynomial::new(0.0, dz, &double),
            single: ZonePolynomial::new(dz, tm, &single),
        };
        Ok(PotentialEnergyStiffness {
            geometry: geometry.clone(),
            teeth,
            hertz,
            table,
        })
    }

    /// Stiffness [N/m] of one tooth pair in contact at `s` \[m\] from the pinion's
    /// tangency point T1, computed from the integrals (not the table).
    pub fn single_pair(&self, s: f64) -> f64 {
        pair_stiffness(&self.geometry, &self.teeth, self.hertz, s)
    }

    /// The parts of [`PotentialEnergyStiffness::single_pair`]'s compliance at `s` \[m\]
    /// from T1: Hertz and each tooth's bending, shear, axial and fillet-foundation
    /// compliances [m/N].
    pub fn pair_compliance(&self, s: f64) -> PairCompliance {
        pair_compliance(&self.geometry, &self.teeth, self.hertz, s)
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

    /// Number of table points (interpolation points) per contact zone.
    pub fn points(&self) -> usize {
        self.table.double.points
    }

    /// Means of the tabulated curve over the double- and the single-tooth zone and over
    /// the whole cycle [N/m] (exact integrals of the zone polynomials).
    pub fn means(&self) -> (f64, f64, f64) {
        let (d, s) = (self.table.double.mean(), self.table.single.mean());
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

/// Stiffness [N/m] of one tooth pair of `teeth` (`[pinion, gear]`) in contact at `s` \[m\]
/// from the pinion's tangency point T1: Hertz and both teeth in series.
fn pair_stiffness(g: &GearGeometry, teeth: &[ToothProfile; 2], hertz: f64, s: f64) -> f64 {
    pair_compliance(g, teeth, hertz, s).stiffness()
}

/// The compliance parts of one tooth pair of `teeth` (`[pinion, gear]`) in contact at `s`
/// \[m\]: the pinion at pressure angle `atan(s / R_pb)`, the gear at `atan((L_T - s) / R_gb)`.
fn pair_compliance(
    g: &GearGeometry,
    teeth: &[ToothProfile; 2],
    hertz: f64,
    s: f64,
) -> PairCompliance {
    let ap = (s / g.pinion_base_radius()).atan();
    let ag = ((g.line_of_action_length() - s) / g.gear_base_radius()).atan();
    PairCompliance {
        hertz: 1.0 / hertz,
        pinion: teeth[0].compliance(ap),
        gear: teeth[1].compliance(ag),
    }
}

/// The compliances [m/N] of one tooth pair in contact, in series: the Hertzian contact and
/// each tooth's bending, shear, axial and fillet-foundation parts, for a unit force along
/// the line of action ([`PotentialEnergyStiffness::pair_compliance`]).
///
/// # Examples
///
/// ```
/// use geardyn::{GearBlank, GearGeometry, Material, PotentialEnergyStiffness};
///
/// let g = GearGeometry::table1();
/// let blank = GearBlank::new(0.0254, 0.020)?;
/// let k = PotentialEnergyStiffness::new(&g, [blank; 2], [Material::steel(); 2])?;
/// let s = 0.5 * (g.start_of_contact() + g.end_of_contact());
/// let parts = k.pair_compliance(s);
/// assert!((parts.stiffness() / k.single_pair(s) - 1.0).abs() < 1e-15);
/// // a rigid body (no fillet-foundation term) is stiffer
/// assert!(parts.rigid_body_stiffness() > parts.stiffness());
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCompliance {
    /// The Hertzian contact, `1 / k_h`.
    pub hertz: f64,
    /// The pinion's tooth.
    pub pinion: ToothCompliance,
    /// The gear's tooth.
    pub gear: ToothCompliance,
}

impl PairCompliance {
    /// The pair's stiffness [N/m]: the inverse of the sum of all parts.
    pub fn stiffness(&self) -> f64 {
        1.0 / (self.hertz + self.pinion.total() + self.gear.total())
    }

    /// The tooth-only stiffness [N/m] of the same pair on rigid gear bodies: the Hertzian
    /// contact and both teeth's bending, shear and axial parts in series, without the
    /// fillet-foundation parts (the model of Yang & Lin 1987 and Tian 2004, before Sainsot
    /// et al. 2004 added the body).
    pub fn rigid_body_stiffness(&self) -> f64 {
        let tooth = |c: &ToothCompliance| c.bending + c.shear + c.axial;
        1.0 / (self.hertz + tooth(&self.pinion) + tooth(&self.gear))
    }
}
