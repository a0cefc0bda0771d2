//! A periodic, piecewise-linear table over one mesh cycle, shared by the tabulated
//! stiffness and load-sharing models.

use crate::error::{Error, Result};

/// Relative tolerance with which a table's first and last angles must meet `0` and the
/// period.
const COVER_TOL: f64 = 1e-9;

/// Reduces `angle` into `[0, period)`.
///
/// `angle - period * floor(angle / period)` rather than `rem_euclid`: it runs on the
/// integrator's hot path, where the division and `floor` are several times cheaper than
/// `fmod`, and for the angles of a simulation (a few thousand periods at most) it differs
/// from the exact remainder by an ulp of `angle`. Results that round to `period` or below
/// 0 are folded back into the interval.
#[inline]
pub(crate) fn cycle_phase(angle: f64, period: f64) -> f64 {
    cycle_phase_inv(angle, period, 1.0 / period)
}

/// [`cycle_phase`] with the reciprocal of the period precomputed, for the hot path (a
/// multiplication instead of a division; the folding below absorbs the extra rounding).
#[inline]
pub(crate) fn cycle_phase_inv(angle: f64, period: f64, inv_period: f64) -> f64 {
    let q = angle * inv_period;
    // floor(q) through a truncating conversion (one instruction; `f64::floor` is a library
    // call on targets without SSE4.1), for the |q| < 2^62 of any simulation.
    let k = if q.abs() < 4.6e18 {
        let t = q as i64 as f64;
        if t > q { t - 1.0 } else { t }
    } else {
        q.floor()
    };
    let r = angle - period * k;
    if r >= period {
        r - period
    } else if r < 0.0 {
        // Only for |r| within an ulp of 0 or of `period`.
        let s = r + period;
        if s >= period { 0.0 } else { s }
    } else {
        r
    }
}

/// Samples of a periodic curve over one period `[0, period]`, interpolated linearly.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PeriodicTable {
    angles: Vec<f64>,
    values: Vec<f64>,
    period: f64,
}

impl PeriodicTable {
    /// Validates and builds a table. `angles` must be finite and strictly increasing, start
    /// at 0 and end at `period` (both to a relative `1e-9`); every value must pass `check`,
    /// which returns the reason when it does not.
    pub(crate) fn new(
        name: &'static str,
        period: f64,
        mut angles: Vec<f64>,
        values: Vec<f64>,
        check: impl Fn(f64) -> Option<&'static str>,
    ) -> Result<Self> {
        let bad = |reason: String| Error::InvalidTable { name, reason };
        if angles.len() != values.len() {
            return Err(bad(format!(
                "{} angles but {} values",
                angles.len(),
                values.len()
            )));
        }
        if angles.len() < 2 {
            return Err(bad(format!(
                "{} points: at least 2 are needed, at angles 0 and one mesh cycle",
                angles.len()
            )));
        }
        for (i, &a) in angles.iter().enumerate() {
            if !a.is_finite() {
                return Err(bad(format!(
                    "angle [{i}] = {} is not finite",
                    crate::error::Value::from(a)
                )));
            }
            if i > 0 && !(a > angles[i - 1]) {
                return Err(bad(format!(
                    "angles not strictly increasing: [{}] = {} then [{i}] = {a}",
                    i - 1,
                    angles[i - 1]
                )));
            }
        }
        for (i, &v) in values.iter().enumerate() {
            if let Some(reason) = check(v) {
                return Err(bad(format!(
                    "value [{i}] = {}: {reason}",
                    crate::error::Value::from(v)
                )));
            }
        }
        let n = angles.len();
        let (first, last) = (angles[0], angles[n - 1]);
        if first.abs() > COVER_TOL * period || (last - period).abs() > COVER_TOL * period {
            return Err(bad(format!(
                "angles span [{first}, {last}] rad: they must cover one mesh cycle, \
                 from 0 to {period} rad"
            )));
        }
        angles[0] = 0.0;
        angles[n - 1] = period;
        Ok(PeriodicTable {
            angles,
            values,
            period,
        })
    }

    /// The interpolated value at `angle` (reduced into one period). Allocation-free,
    /// `O(log n)`.
    #[inline]
    pub(crate) fn eval(&self, angle: f64) -> f64 {
        let r = cycle_phase(angle, self.period);
        let n = self.angles.len();
        let i = self.angles.partition_point(|&a| a <= r).clamp(1, n - 1);
        let (a0, a1) = (self.angles[i - 1], self.angles[i]);
        let (v0, v1) = (self.values[i - 1], self.values[i]);
        v0 + (v1 - v0) * ((r - a0) / (a1 - a0))
    }

    /// The slope of the interpolant at `angle` (that of the segment holding it).
    #[inline]
    pub(crate) fn slope(&self, angle: f64) -> f64 {
        let r = cycle_phase(angle, self.period);
        let n = self.angles.len();
        let i = self.angles.partition_point(|&a| a <= r).clamp(1, n - 1);
        (self.values[i] - self.values[i - 1]) / (self.angles[i] - self.angles[i - 1])
    }

    /// Whether the curve jumps at the cycle boundary (its first and last values differ).
    pub(crate) fn jumps_at_origin(&self) -> bool {
        self.values[0] != self.values[self.values.len() - 1]
    }

    /// The sampled values.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// The sampled angles \[rad\].
    pub(crate) fn angles(&self) -> &[f64] {
        &self.angles
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn positive(v: f64) -> Option<&'static str> {
        if v.is_finite() && v > 0.0 {
            None
        } else {
            Some("must be positive and finite")
        }
    }

    #[test]
    fn interpolates_linearly_and_periodically() {
        let t = PeriodicTable::new("t", 2.0, vec![0.0, 1.0, 2.0], vec![1.0, 3.0, 1.0], positive)
            .unwrap();
        assert!((t.eval(0.5) - 2.0).abs() < 1e-15);
        assert!((t.eval(1.5) - 2.0).abs() < 1e-15);
        assert!((t.eval(2.5) - 2.0).abs() < 1e-15);
        assert!((t.eval(-0.5) - 2.0).abs() < 1e-15);
        assert!((t.eval(1.0) - 3.0).abs() < 1e-15);
        assert!(!t.jumps_at_origin());
    }

    #[test]
    fn cycle_phase_stays_below_the_period() {
        let p = 0.3;
        for a in [
            -1e-300,
            -1e-18,
            0.0,
            p,
            10.0 * p,
            -p,
            1e3 * p + 1e-13,
            -7.0 * p - 1e-15,
        ] {
            let r = cycle_phase(a, p);
            assert!((0.0..p).contains(&r), "{a} -> {r}");
            let exact = a.rem_euclid(p);
            let d = (r - exact).abs().min(p - (r - exact).abs());
            assert!(
                d <= 4.0 * f64::EPSILON * a.abs().max(p),
                "{a}: {r} vs {exact}"
            );
        }
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(PeriodicTable::new("t", 1.0, vec![0.0], vec![1.0], positive).is_err());
        assert!(PeriodicTable::new("t", 1.0, vec![0.0, 0.5], vec![1.0, 1.0], positive).is_err());
        assert!(PeriodicTable::new("t", 1.0, vec![0.0, 1.0], vec![1.0], positive).is_err());
        assert!(PeriodicTable::new("t", 1.0, vec![0.0, 0.0, 1.0], vec![1.0; 3], positive).is_err());
        assert!(PeriodicTable::new("t", 1.0, vec![0.0, 1.0], vec![1.0, -1.0], positive).is_err());
        assert!(
            PeriodicTable::new("t", 1.0, vec![0.0, f64::NAN], vec![1.0, 1.0], positive).is_err()
        );
    }
}
