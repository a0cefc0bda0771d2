//! Dion's smoothed backlash contact law.

use super::{ContactLaw, Tension, check_damping, check_half_backlash};
use crate::error::{Error, Result};
use crate::geometry::Flank;
use std::f64::consts::PI;

/// Number of terms of the series for the potential inside the smoothing zone; the terms
/// decay like `pi^(2k) / (2k)!`, below `1e-19` of the sum by `k = 18`.
const SERIES_TERMS: u32 = 20;

/// Largest accepted `(2 eta)^(1 - Delta)`: times any accepted mesh stiffness (at most
/// `1e15 N/m`) it leaves some 190 orders of magnitude before `F_k` overflows.
const MAX_FACTOR: f64 = 1e100;

/// Dion's contact law for a flank with backlash, smoothed at the onset of contact.
///
/// With the penetration `u > 0`, the flank's sign `s`, the flank's current stiffness `K`,
/// half backlash `eta`, smoothing width `eps`, exponent `Delta` and damping `C_m`:
///
/// ```text
/// F_k  = s K u (u / (2 eta))^(Delta - 1) = s K (2 eta)^(1 - Delta) u^Delta
/// F_c  = C_m d(delta)/dt
/// w(u) = (1 - cos(pi u / eps)) / 2  for u < eps,  1 beyond
/// N_f  = w(u) (F_k + F_c)           (0 out of contact)
/// ```
///
/// `K` is thus the secant stiffness at a penetration of `2 eta`. The force is continuous in
/// the gap everywhere, and `w` joins 1 with zero slope at `u = eps`. By default the damping
/// term may make the force pull as the teeth separate (the paper's law); see [`Tension`].
///
/// # Examples
///
/// ```
/// use geardyn::{ContactLaw, DionContact, Flank};
///
/// let law = DionContact::paper();
/// let (eta, k) = (law.half_backlash(), 8.8e8);
/// // At a penetration of 2 eta, beyond the smoothing zone, F = K * 2 eta.
/// let f = law.elastic_force(Flank::Drive, 3.0 * eta, k);
/// assert!((f - k * 2.0 * eta).abs() < 1e-9 * f);
/// assert!(law.force(Flank::Coast, -3.0 * eta, 0.0, k) < 0.0);
/// assert!(law.force(Flank::Drive, 0.0, 1.0, k).abs() < 1e-15); // inside the backlash
/// ```
///
/// # References
///
/// Chen, Shao & Lim (2012), eqs. 8-12; Dion et al. (2009).
#[derive(Debug, Clone, PartialEq)]
pub struct DionContact {
    half_backlash: f64,
    smoothing: f64,
    exponent: f64,
    damping: f64,
    tension: Tension,
    /// `(2 eta)^(1 - Delta)`, so that `F_k = K factor u^Delta`.
    factor: f64,
    /// `pi / eps`.
    pi_over_eps: f64,
    /// `[0, eps]`.
    boundaries: [f64; 2],
    /// How `u^Delta` is evaluated (a cheaper form for the usual exponents).
    power: Power,
}

/// `u^Delta` for the exponents in common use, without `powf` where a root does the job:
/// it is the costliest operation of the force on the integrator's hot path.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Power {
    One,
    FourThirds,
    ThreeHalves,
    General(f64),
}

impl Power {
    fn of(exponent: f64) -> Self {
        let near = |x: f64| (exponent - x).abs() <= 4.0 * f64::EPSILON * x;
        if exponent == 1.0 {
            Power::One
        } else if near(4.0 / 3.0) {
            Power::FourThirds
        } else if near(1.5) {
            Power::ThreeHalves
        } else {
            Power::General(exponent)
        }
    }

    #[inline]
    fn eval(self, u: f64) -> f64 {
        match self {
            Power::One => u,
            Power::FourThirds => u * crate::numerics::fastmath::cbrt(u),
            Power::ThreeHalves => u * u.sqrt(),
            Power::General(e) => u.powf(e),
        }
    }
}

impl DionContact {
    /// Dion's law with half backlash `eta` \[m\], smoothing width `eps` \[m\], contact-type
    /// exponent `Delta` (4/3 in the paper; 3/2 point contact, 10/9 line contact) and mesh
    /// damping `C_m` [N s/m]; [`Tension::Allowed`].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if `half_backlash` is not positive, finite and normal,
    /// `smoothing` is not in `(0, 2 eta)` (it must be narrower than the backlash) or so
    /// small that `pi / eps` overflows, `exponent` is below 1 or not finite, or `damping` is
    /// negative or not finite. The `exponent` is also rejected when the law's constant
    /// `(2 eta)^(1 - Delta)` exceeds `1e100` or `(2 eta)^Delta` is not a normal number: the
    /// force would overflow (NaN in the equations of motion) or lose its precision. With a
    /// backlash of micrometres this allows exponents up to about 20, far above the physical
    /// range (1 to 3/2).
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::DionContact;
    ///
    /// assert!(DionContact::new(20e-6, 1e-6, 1.5, 67.0).is_ok());
    /// assert!(DionContact::new(20e-6, 50e-6, 1.5, 67.0).is_err()); // eps > backlash
    /// assert!(DionContact::new(20e-6, 1e-6, 0.9, 67.0).is_err()); // Delta < 1
    /// assert!(DionContact::new(20e-6, 1e-6, 400.0, 67.0).is_err()); // (2 eta)^(1 - Delta) = inf
    /// ```
    pub fn new(half_backlash: f64, smoothing: f64, exponent: f64, damping: f64) -> Result<Self> {
        let eta = check_half_backlash(half_backlash)?;
        if !(smoothing > 0.0 && smoothing < 2.0 * eta) {
            return Err(Error::invalid(
                "smoothing",
                smoothing,
                format!(
                    "expected a smoothing width in (0, backlash) = (0, {}) m",
                    2.0 * eta
                ),
            ));
        }
        let pi_over_eps = PI / smoothing;
        if !pi_over_eps.is_finite() {
            return Err(Error::invalid(
                "smoothing",
                smoothing,
                "the smoothing width is so small that pi / eps overflows",
            ));
        }
        if !(exponent >= 1.0 && exponent.is_finite()) {
            return Err(Error::invalid(
                "exponent",
                exponent,
                "expected a finite contact-type exponent >= 1",
            ));
        }
        // F_k = K factor u^Delta must stay finite for every accepted stiffness (at most
        // 1e15 N/m) and exact at u = 2 eta, where it is K 2 eta: bound the factor and keep
        // (2 eta)^Delta a normal number.
        let factor = (2.0 * eta).powf(1.0 - exponent);
        let at_backlash = (2.0 * eta).powf(exponent);
        if !(factor > 0.0 && factor <= MAX_FACTOR && at_backlash.is_normal()) {
            // Blame whichever of the two is further (by ratio) from the paper's value.
            let (name, value) = if (eta / 20e-6).ln().abs() > (exponent * 0.75).ln().abs() {
                ("half_backlash", eta)
            } else {
                ("exponent", exponent)
            };
            return Err(Error::invalid(
                name,
                value,
                format!(
                    "with a backlash of {} m the law's constant (2 eta)^(1 - Delta) = \
                     {factor:.3e} and (2 eta)^Delta = {at_backlash:.3e}: expected at most \
                     {MAX_FACTOR:e} and a normal number (the force would overflow)",
                    2.0 * eta
                ),
            ));
        }
        let damping = check_damping(damping)?;
        Ok(DionContact {
            half_backlash: eta,
            smoothing,
            exponent,
            damping,
            tension: Tension::Allowed,
            factor,
            pi_over_eps,
            boundaries: [0.0, smoothing],
            power: Power::of(exponent),
        })
    }

    /// The paper's law: backlash 40 um (`eta = 20e-6 m`), `eps = 1e-6 m`, `Delta = 4/3`,
    /// `C_m = 67 N s/m`.
    ///
    /// # Examples
    ///
    /// ```
    /// let law = geardyn::DionContact::paper();
    /// assert!((law.exponent() - 4.0 / 3.0).abs() < 1e-15);
    /// ```
    ///
    /// # References
    ///
    /// Chen, Shao & Lim (2012), Table 1 and section 3.1.
    pub fn paper() -> Self {
        DionContact::new(20e-6, 1e-6, 4.0 / 3.0, 67.0).expect("the paper's parameters are valid")
    }

    /// The same law with another treatment of tension (see [`Tension`]).
    #[must_use]
    pub fn with_tension(mut self, tension: Tension) -> Self {
        self.tension = tension;
        self
    }

    /// Smoothing width `eps` \[m\].
    pub fn smoothing(&self) -> f64 {
        self.smoothing
    }

    /// Contact-type exponent `Delta` [-].
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// Mesh damping `C_m` [N s/m].
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// How tension is treated.
    pub fn tension(&self) -> Tension {
        self.tension
    }

    /// The smoothing weight `w(u)` at penetration `u > 0`.
    #[inline]
    fn weight(&self, u: f64) -> f64 {
        if u < self.smoothing {
            crate::numerics::fastmath::haversin(self.pi_over_eps * u)
        } else {
            1.0
        }
    }

    /// `integral_0^u w(v) v^Delta dv` for `0 <= u <= eps`, from the Taylor series of the
    /// cosine: `u^(Delta+1) sum_k (-1)^(k+1) x^(2k) / (2 (2k)! (Delta + 2k + 1))`, `x = pi u /
    /// eps <= pi`. The series converges to machine precision in 20 terms, losing less than
    /// one digit to cancellation.
    fn smoothed_moment(&self, u: f64) -> f64 {
        let x2 = (self.pi_over_eps * u).powi(2);
        let d1 = self.exponent + 1.0;
        let mut term = 1.0; // (-1)^(k+1) x^(2k) / (2k)!, from k = 1
        let mut sum = 0.0;
        for k in 1..=SERIES_TERMS {
            let k2 = f64::from(2 * k);
            term *= if k == 1 {
                x2 / 2.0
            } else {
                -x2 / ((k2 - 1.0) * k2)
            };
            sum += term / (d1 + k2);
        }
        0.5 * sum * u.powf(d1)
    }
}

impl ContactLaw for DionContact {
    fn half_backlash(&self) -> f64 {
        self.half_backlash
    }

    #[inline]
    fn force(&self, flank: Flank, gap: f64, gap_rate: f64, stiffness: f64) -> f64 {
        let u = self.penetration(flank, gap);
        if !(u > 0.0) {
            return 0.0;
        }
        let sign = flank.sign();
        let elastic = sign * stiffness * self.factor * self.power.eval(u);
        let damping = self.damping * gap_rate;
        self.weight(u) * self.tension.combine(sign, elastic, damping)
    }

    #[inline]
    fn elastic_force(&self, flank: Flank, gap: f64, stiffness: f64) -> f64 {
        let u = self.penetration(flank, gap);
        if !(u > 0.0) {
            return 0.0;
        }
        flank.sign() * self.weight(u) * stiffness * self.factor * self.power.eval(u)
    }

    /// `K (2 eta)^(1 - Delta) integral_0^u w(v) v^Delta dv`: a convergent series inside the
    /// smoothing zone, plus the closed form `(u^(Delta+1) - eps^(Delta+1)) / (Delta + 1)`
    /// beyond it.
    fn potential(&self, flank: Flank, gap: f64, stiffness: f64) -> f64 {
        let u = self.penetration(flank, gap);
        if !(u > 0.0) {
            return 0.0;
        }
        let eps = self.smoothing;
        let d1 = self.exponent + 1.0;
        let moment = if u <= eps {
            self.smoothed_moment(u)
        } else {
            self.smoothed_moment(eps) + (u.powf(d1) - eps.powf(d1)) / d1
        };
        stiffness * self.factor * moment
    }

    fn zone_boundaries(&self) -> &[f64] {
        &self.boundaries
    }

    /// `K (2 eta)^(1 - Delta) (w'(u) u^Delta + w(u) Delta u^(Delta - 1))`, with
    /// `w'(u) = (pi / (2 eps)) sin(pi u / eps)` inside the smoothing zone and 0 beyond it;
    /// `Delta K` at `u = 2 eta`. The damping term does not enter: at zero gap rate it
    /// vanishes, and so does its slope in the gap.
    fn tangent_stiffness(&self, flank: Flank, gap: f64, stiffness: f64) -> f64 {
        let u = self.penetration(flank, gap);
        if !(u > 0.0) {
            return 0.0;
        }
        let power = self.power.eval(u);
        let mut slope = self.weight(u) * self.exponent * power / u;
        if u < self.smoothing {
            slope += 0.5 * self.pi_over_eps * (self.pi_over_eps * u).sin() * power;
        }
        stiffness * self.factor * slope
    }

    /// `C_m w(u)`: at zero gap rate and positive penetration every [`Tension`] option
    /// passes the damping force through unchanged.
    fn tangent_damping(&self, flank: Flank, gap: f64, _stiffness: f64) -> f64 {
        let u = self.penetration(flank, gap);
        if !(u > 0.0) {
            return 0.0;
        }
        self.damping * self.weight(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For `Delta = 1` the moment has a closed form:
    /// `u^2/4 - (eps/pi) (u sin x / 2 + (eps/pi)(cos x - 1) / 2)`, `x = pi u / eps`.
    #[test]
    fn series_matches_closed_form_for_linear_exponent() {
        let law = DionContact::new(20e-6, 1e-6, 1.0, 0.0).unwrap();
        let eps = 1e-6;
        for i in 1..=20 {
            let u = eps * f64::from(i) / 20.0;
            let x = PI * u / eps;
            let c = eps / PI;
            let exact = u * u / 4.0 - 0.5 * c * (u * x.sin() + c * (x.cos() - 1.0));
            let got = law.smoothed_moment(u);
            // The closed form cancels (u^2/4 against the rest) for small u: bound by u^2.
            assert!(
                (got - exact).abs() <= 1e-14 * u * u,
                "u = {u}: {got} vs {exact}"
            );
        }
    }
}
