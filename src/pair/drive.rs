//! The pinion drive: prescribed motion (the paper's idling case) or an applied torque.

use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

use crate::error::{Error, Result};

/// Prescribed pinion motion around a mean speed: `thetaddot_p = A sin(2 pi f_e t)`.
///
/// Integrating twice, with `w = 2 pi f_e`,
/// `thetadot_p = Omega - (A / w) cos(w t)` and
/// `theta_p = theta_p0 + Omega t - (A / w^2) sin(w t)`.
///
/// # References
/// Chen, Shao & Lim (2012), eq. 17; `docs/theory.md` section 6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrescribedMotion {
    mean_speed: f64,
    amplitude: f64,
    frequency: f64,
    initial_angle: f64,
    omega: f64,
}

impl PrescribedMotion {
    /// Motion with mean speed `Omega` \[rad/s\], acceleration amplitude `A` \[rad/s^2\],
    /// excitation frequency `f_e` \[Hz\] and pinion angle `theta_p0` \[rad\] at `t = 0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a value is not finite, if `A` is negative, if `f_e`
    /// is not positive, if `2 pi f_e` overflows (`f_e` above about 2.9e307 Hz), or if `f_e`
    /// is so low that the angle ripple `A / w^2` overflows.
    ///
    /// # Examples
    /// ```
    /// use geardyn::PrescribedMotion;
    /// let m = PrescribedMotion::new(0.0, 1000.0, 30.0, 0.0)?;
    /// assert!(m.speed(0.0) < 0.0); // thetadot_p(0) = -A / w
    /// # Ok::<(), geardyn::Error>(())
    /// ```
    pub fn new(
        mean_speed: f64,
        accel_amplitude: f64,
        excitation_frequency: f64,
        initial_angle: f64,
    ) -> Result<Self> {
        if !mean_speed.is_finite() {
            return Err(Error::invalid("mean_speed", mean_speed, "must be finite"));
        }
        if !(accel_amplitude >= 0.0) || !accel_amplitude.is_finite() {
            return Err(Error::invalid(
                "accel_amplitude",
                accel_amplitude,
                "must be finite and non-negative",
            ));
        }
        if !(excitation_frequency > 0.0) || !excitation_frequency.is_finite() {
            return Err(Error::invalid(
                "excitation_frequency",
                excitation_frequency,
                "must be finite and positive",
            ));
        }
        if !initial_angle.is_finite() {
            return Err(Error::invalid(
                "initial_angle",
                initial_angle,
                "must be finite",
            ));
        }
        let omega = 2.0 * PI * excitation_frequency;
        if !omega.is_finite() {
            return Err(Error::invalid(
                "excitation_frequency",
                excitation_frequency,
                "too high: the angular frequency 2 pi f_e overflows",
            ));
        }
        if !(accel_amplitude / (omega * omega)).is_finite() {
            // The angle's ripple A / w^2 must be a number.
            return Err(Error::invalid(
                "excitation_frequency",
                excitation_frequency,
                "too low for the amplitude: the angle ripple A / w^2 overflows",
            ));
        }
        Ok(Self {
            mean_speed,
            amplitude: accel_amplitude,
            frequency: excitation_frequency,
            initial_angle,
            omega: 2.0 * PI * excitation_frequency,
        })
    }

    /// The paper's idling case: 1000 rpm, `A = 1000 rad/s^2`, `f_e = 30 Hz`, `theta_p0 = 0`.
    pub fn paper() -> Self {
        Self::new(1000.0 * PI / 30.0, 1000.0, 30.0, 0.0).expect("valid preset")
    }

    /// Mean speed `Omega` \[rad/s\].
    pub fn mean_speed(&self) -> f64 {
        self.mean_speed
    }
    /// Acceleration amplitude `A` \[rad/s^2\].
    pub fn accel_amplitude(&self) -> f64 {
        self.amplitude
    }
    /// Excitation frequency `f_e` \[Hz\].
    pub fn excitation_frequency(&self) -> f64 {
        self.frequency
    }
    /// Pinion angle at `t = 0` \[rad\].
    pub fn initial_angle(&self) -> f64 {
        self.initial_angle
    }

    /// Pinion angle `theta_p(t)` \[rad\].
    #[inline]
    pub fn angle(&self, t: f64) -> f64 {
        let w = self.omega;
        self.initial_angle + self.mean_speed * t - self.amplitude / (w * w) * (w * t).sin()
    }

    /// Pinion speed `thetadot_p(t)` \[rad/s\].
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        self.mean_speed - self.amplitude / self.omega * (self.omega * t).cos()
    }

    /// Pinion acceleration `thetaddot_p(t)` \[rad/s^2\].
    #[inline]
    pub fn acceleration(&self, t: f64) -> f64 {
        self.amplitude * (self.omega * t).sin()
    }

    /// Angle, speed and acceleration at `t`, sharing one `sin_cos`.
    #[inline]
    pub(crate) fn kinematics(&self, t: f64) -> (f64, f64, f64) {
        let w = self.omega;
        let (s, c) = crate::numerics::fastmath::sin_cos(w * t);
        let a_w = self.amplitude / w;
        (
            self.initial_angle + self.mean_speed * t - a_w / w * s,
            self.mean_speed - a_w * c,
            self.amplitude * s,
        )
    }

    /// The times in `(t0, t1)` at which the pinion angle passes `phase + k * period` for
    /// any integer `k`, appended to `out` in increasing order, until `out` holds `limit`
    /// times.
    ///
    /// `theta_p(t)` is split into pieces on which it is monotonic (between the zeros of
    /// `thetadot_p`), taken one excitation cycle at a time, and each crossing is found by
    /// bisection to the resolution of `t`.
    pub(crate) fn crossing_times(
        &self,
        phase: f64,
        period: f64,
        t0: f64,
        t1: f64,
        limit: usize,
        out: &mut Vec<f64>,
    ) {
        if !(t1 > t0) || !(period > 0.0) || out.len() >= limit {
            return;
        }
        let query = Crossings {
            phase,
            period,
            span: (t0, t1),
            limit,
        };
        let w = self.omega;
        let mut a = t0;
        // Critical points: cos(w t) = Omega w / A.
        let c = self.mean_speed * w / self.amplitude;
        if self.amplitude > 0.0 && c.abs() < 1.0 {
            let base = c.acos();
            let t_cycle = 2.0 * PI / w;
            let k0 = (t0 / t_cycle).floor() - 1.0;
            // A counted loop: far from t = 0 (t / t_cycle beyond 2^53) `k + 1 == k`.
            let cycles = ((t1 - t0) / t_cycle).ceil() + 3.0;
            let cycles = if cycles.is_finite() { cycles as u64 } else { 0 };
            for i in 0..cycles {
                let start = (k0 + i as f64) * t_cycle;
                if start > t1 {
                    break;
                }
                // base / w < (2 pi - base) / w: the cuts come in increasing order.
                for r in [base / w, (2.0 * PI - base) / w] {
                    let tc = start + r;
                    if tc > a && tc < t1 {
                        self.piece_crossings(&query, a, tc, out);
                        a = tc;
                        if out.len() >= limit {
                            return;
                        }
                    }
                }
            }
        }
        self.piece_crossings(&query, a, t1, out);
    }

    /// The crossings of [`crossing_times`](Self::crossing_times) on `[a, b]`, where the
    /// angle is monotonic, that lie in the open span of `query`.
    fn piece_crossings(&self, query: &Crossings, a: f64, b: f64, out: &mut Vec<f64>) {
        let Crossings {
            phase,
            period,
            span,
            limit,
        } = *query;
        let (ta, tb) = (self.angle(a), self.angle(b));
        let (lo, hi) = if ta <= tb { (ta, tb) } else { (tb, ta) };
        let (k_lo, k_hi) = (
            ((lo - phase) / period).ceil(),
            ((hi - phase) / period).floor(),
        );
        if !(k_lo <= k_hi) {
            return;
        }
        // At most `limit - len` crossings are wanted; count in f64, since the angle
        // range can exceed what an integer holds.
        let room = limit.saturating_sub(out.len()) as f64;
        let count = (k_hi - k_lo + 1.0).min(room);
        let rising = tb >= ta;
        let first = out.len();
        for j in 0..count as u64 {
            // From the side the piece starts on, so that a truncated piece keeps its
            // earliest crossings.
            let k = if rising {
                k_lo + j as f64
            } else {
                k_hi - j as f64
            };
            let target = phase + k * period;
            if let Some(t) = self.bisect(target, a, b, rising)
                && t > span.0
                && t < span.1
            {
                out.push(t);
            }
        }
        debug_assert!(out[first..].windows(2).all(|w| w[0] <= w[1]));
    }

    /// Solves `theta_p(t) = target` on `[a, b]`, where `theta_p` is monotonic.
    fn bisect(&self, target: f64, mut a: f64, mut b: f64, rising: bool) -> Option<f64> {
        // The right-hand side's own evaluation of the angle, so both agree on the side of
        // the jump at the stop time. `f` rises through the root on [a, b].
        let sign = if rising { 1.0 } else { -1.0 };
        let f = |t: f64| {
            let (angle, speed, _) = self.kinematics(t);
            (sign * (angle - target), sign * speed)
        };
        let (fa, fb) = (f(a).0, f(b).0);
        if fa > 0.0 || fb < 0.0 {
            return None;
        }
        // Safeguarded Newton: a Newton step when it stays inside the bracket, else
        // bisection; a handful of iterations instead of fifty bisections.
        let mut t = if fb > fa {
            a + (b - a) * (-fa / (fb - fa))
        } else {
            0.5 * (a + b)
        };
        for _ in 0..100 {
            let (ft, dt) = f(t);
            if ft < 0.0 {
                a = t;
            } else {
                b = t;
            }
            let newton = t - ft / dt;
            let next = if dt > 0.0 && newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            if next == t || next <= a || next >= b {
                break;
            }
            t = next;
        }
        // The first representable time at or past the crossing.
        let mut t = b;
        for _ in 0..8 {
            let before = t.next_down();
            if before > a && f(before).0 >= 0.0 {
                t = before;
            } else {
                break;
            }
        }
        Some(t)
    }
}

/// What [`PrescribedMotion::crossing_times`] looks for: the pinion angles
/// `phase + k period` \[rad\], crossed in the open time `span` \[s\], at most `limit` of
/// them in the output.
#[derive(Debug, Clone, Copy)]
struct Crossings {
    phase: f64,
    period: f64,
    span: (f64, f64),
    limit: usize,
}

/// A user-supplied pinion torque `T_p(t)` \[N m\].
pub type TorqueFn = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// How the pinion is driven.
#[derive(Clone)]
#[non_exhaustive]
pub enum PinionDrive {
    /// The pinion follows a prescribed motion; its torsional equation only reports the
    /// torque needed to drive it. The paper's idling case.
    Prescribed(PrescribedMotion),
    /// A torque `T_p(t)` \[N m\] is applied to the pinion and its torsional equation is
    /// integrated.
    Torque(TorqueFn),
}

impl PinionDrive {
    /// An applied torque from a closure.
    ///
    /// # Examples
    /// ```
    /// use geardyn::PinionDrive;
    /// let drive = PinionDrive::torque(|t| 2.0 + (100.0 * t).sin());
    /// assert!(matches!(drive, PinionDrive::Torque(_)));
    /// ```
    pub fn torque(f: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        PinionDrive::Torque(Arc::new(f))
    }
}

impl fmt::Debug for PinionDrive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PinionDrive::Prescribed(m) => f.debug_tuple("Prescribed").field(m).finish(),
            PinionDrive::Torque(_) => f.write_str("Torque(<fn>)"),
        }
    }
}

impl From<PrescribedMotion> for PinionDrive {
    fn from(m: PrescribedMotion) -> Self {
        PinionDrive::Prescribed(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn kinematics_are_consistent() {
        let m = PrescribedMotion::new(50.0, 1000.0, 30.0, 0.3).unwrap();
        for &t in &[0.0, 0.01, 0.0123, 0.2] {
            let h = 1e-6;
            let d = (m.angle(t + h) - m.angle(t - h)) / (2.0 * h);
            assert_relative_eq!(d, m.speed(t), max_relative = 1e-7);
            let a = (m.speed(t + h) - m.speed(t - h)) / (2.0 * h);
            assert_relative_eq!(a, m.acceleration(t), epsilon = 1e-4);
            let (th, om, al) = m.kinematics(t);
            assert_relative_eq!(th, m.angle(t), max_relative = 1e-14);
            assert_relative_eq!(om, m.speed(t), max_relative = 1e-14);
            assert_relative_eq!(al, m.acceleration(t), epsilon = 1e-12);
        }
    }

    /// Crossing times hit the target angles, in order, for monotonic and oscillating motion.
    #[test]
    fn crossing_times_hit_targets() {
        for &(speed, amp) in &[(104.7, 1000.0), (0.0, 1000.0), (3.0, 1000.0), (10.0, 0.0)] {
            let m = PrescribedMotion::new(speed, amp, 30.0, 0.01).unwrap();
            let (phase, period) = (0.02, 0.0125);
            let mut out = Vec::new();
            m.crossing_times(phase, period, 0.0, 0.2, usize::MAX, &mut out);
            assert!(out.windows(2).all(|w| w[0] < w[1]), "sorted: {out:?}");
            for &t in &out {
                let r = ((m.angle(t) - phase) / period).round();
                let target = phase + r * period;
                assert!((m.angle(t) - target).abs() < 1e-12, "t = {t}");
            }
            // Count by sampling sign changes of the periodic distance.
            let n = 200_000;
            let mut count = 0;
            let g = |t: f64| (PI * (m.angle(t) - phase) / period).sin();
            let mut prev = g(0.0);
            for i in 1..=n {
                let cur = g(0.2 * i as f64 / n as f64);
                if (prev < 0.0) != (cur < 0.0) {
                    count += 1;
                }
                prev = cur;
            }
            assert_eq!(out.len(), count, "speed {speed}, amp {amp}");
        }
    }

    /// Each crossing time is the first representable time at or past the crossing, as the
    /// right-hand side evaluates the angle: the angle has reached the target there (on the
    /// side it moves to) and has not one `f64` earlier.
    #[test]
    fn crossing_times_are_the_first_representable_time_past_the_target() {
        for &(speed, amp) in &[(104.7, 1000.0), (0.0, 1000.0), (3.0, 1000.0)] {
            let m = PrescribedMotion::new(speed, amp, 30.0, 0.01).unwrap();
            let (phase, period) = (0.02, 0.0125);
            let mut out = Vec::new();
            m.crossing_times(phase, period, 0.0, 0.2, usize::MAX, &mut out);
            assert!(!out.is_empty());
            for &t in &out {
                let (angle, speed, _) = m.kinematics(t);
                let sign = speed.signum();
                let target = phase + ((angle - phase) / period).round() * period;
                assert!(sign * (angle - target) >= 0.0, "t = {t}");
                let before = m.kinematics(t.next_down()).0;
                assert!(sign * (before - target) < 0.0, "t = {t}");
            }
        }
    }
}
