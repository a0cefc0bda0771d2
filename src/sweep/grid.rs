//! Parameter grids and sample-time helpers.

use crate::error::{Error, Result};

/// A cartesian product of named parameter axes, for [`sweep`](super::sweep).
///
/// Points are stored flat and come back as `&[f64]` with one value per axis, in the order
/// the axes were added, in row-major order: the last axis varies fastest. A grid without
/// axes, or with an empty axis, has no points; a grid has at most [`Grid::MAX_POINTS`]
/// points ([`Grid::try_axis`] refuses an axis that would make it larger).
///
/// # Examples
///
/// ```
/// use geardyn::sweep::{Grid, linspace};
///
/// # fn main() -> geardyn::Result<()> {
/// let grid = Grid::new()
///     .axis("f_e", vec![30.0, 60.0])
///     .axis("A", linspace(0.0, 1000.0, 3)?);
/// assert_eq!(grid.len(), 6);
/// assert_eq!(grid.shape(), vec![2, 3]);
/// let points: Vec<&[f64]> = grid.points().collect();
/// assert_eq!(points[0], &[30.0, 0.0]);
/// assert_eq!(points[1], &[30.0, 500.0]);
/// assert_eq!(points[3], &[60.0, 0.0]);
/// assert_eq!(grid.axis_values("A"), Some(&[0.0, 500.0, 1000.0][..]));
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Grid {
    names: Vec<String>,
    axes: Vec<Vec<f64>>,
    points: Vec<f64>,
}

impl Grid {
    /// A grid without axes (and so without points).
    pub fn new() -> Self {
        Self::default()
    }

    /// Most points a grid may have: 2^24 = 16 777 216.
    ///
    /// The points are stored (one `f64` per axis each), so a larger product of axis lengths
    /// would take gigabytes; a sweep over that many points is out of reach anyway.
    pub const MAX_POINTS: usize = 1 << 24;

    /// Adds an axis named `name` with the given values (as the new fastest-varying axis).
    ///
    /// The infallible form of [`try_axis`](Self::try_axis), for grids whose size is known
    /// to be reasonable; use [`try_axis`](Self::try_axis) for axes from user input.
    ///
    /// # Panics
    ///
    /// If [`try_axis`](Self::try_axis) would return an error: the grid already has an axis
    /// named `name` (the name would be ambiguous in [`axis_values`](Self::axis_values)), or
    /// the grid would have more than [`Grid::MAX_POINTS`] points. Both are programming
    /// errors; the panic happens before anything is allocated for the points.
    #[must_use]
    pub fn axis(self, name: impl Into<String>, values: Vec<f64>) -> Self {
        match self.try_axis(name, values) {
            Ok(grid) => grid,
            Err(e) => panic!("{e}"),
        }
    }

    /// Adds an axis named `name` with the given values (as the new fastest-varying axis),
    /// or says why it cannot.
    ///
    /// # Examples
    ///
    /// ```
    /// use geardyn::sweep::Grid;
    ///
    /// # fn main() -> geardyn::Result<()> {
    /// let grid = Grid::new().try_axis("f_e", vec![30.0, 60.0])?;
    /// assert!(grid.clone().try_axis("f_e", vec![1.0]).is_err()); // name taken
    /// let big = vec![0.0; 1 << 13];
    /// let grid = grid.try_axis("a", big.clone())?; // 2^14 points
    /// assert!(grid.try_axis("b", big).is_err()); // 2^27 > Grid::MAX_POINTS
    /// # Ok(())
    /// # }
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming
    /// - `name` (with the index of the existing axis as the value) if the grid already has
    ///   an axis of that name;
    /// - `values` (with the number of values as the value) if the grid would have more than
    ///   [`Grid::MAX_POINTS`] points (the product of the axis lengths, checked for
    ///   overflow). The grid is unchanged by a failed call; it is consumed, though, so clone
    ///   it first to keep it.
    pub fn try_axis(mut self, name: impl Into<String>, values: Vec<f64>) -> Result<Self> {
        let name = name.into();
        if let Some(i) = self.axis_index(&name) {
            return Err(Error::invalid(
                "name",
                name.clone(),
                format!("grid axis `{name}` is already defined (axis {i})"),
            ));
        }
        let len = if self.axes.is_empty() {
            Some(values.len())
        } else {
            self.len().checked_mul(values.len())
        };
        if len.is_none_or(|len| len > Self::MAX_POINTS) {
            return Err(Error::invalid(
                "values",
                values.len(),
                format!(
                    "an axis `{name}` of this length on a grid of shape {:?} gives more than \
                     Grid::MAX_POINTS = {} points",
                    self.shape(),
                    Self::MAX_POINTS
                ),
            ));
        }
        self.names.push(name);
        self.axes.push(values);
        self.points = self.build_points();
        Ok(self)
    }

    fn build_points(&self) -> Vec<f64> {
        let dims = self.axes.len();
        let len = self.len();
        let mut points = Vec::with_capacity(len * dims);
        let mut index = vec![0usize; dims];
        for _ in 0..len {
            points.extend(index.iter().zip(&self.axes).map(|(&i, axis)| axis[i]));
            for d in (0..dims).rev() {
                index[d] += 1;
                if index[d] < self.axes[d].len() {
                    break;
                }
                index[d] = 0;
            }
        }
        points
    }

    /// Number of points: the product of the axis lengths (0 without axes), at most
    /// [`Grid::MAX_POINTS`].
    pub fn len(&self) -> usize {
        if self.axes.is_empty() {
            0
        } else {
            self.axes.iter().map(Vec::len).product()
        }
    }

    /// Whether the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of axes.
    pub fn dimensions(&self) -> usize {
        self.axes.len()
    }

    /// Length of each axis, in the order the axes were added.
    pub fn shape(&self) -> Vec<usize> {
        self.axes.iter().map(Vec::len).collect()
    }

    /// Names of the axes, in the order they were added.
    pub fn names(&self) -> Vec<&str> {
        self.names.iter().map(String::as_str).collect()
    }

    /// The values of the axis named `name`, if there is one.
    pub fn axis_values(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.axes[i].as_slice())
    }

    /// Position of the axis named `name` within each point, if there is one.
    pub fn axis_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The points in row-major order (last axis fastest), each with one value per axis.
    pub fn points(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        // `max(1)` keeps `chunks_exact` valid for a grid without axes (whose point list is
        // empty anyway).
        self.points.chunks_exact(self.axes.len().max(1))
    }

    /// Point number `i` in row-major order, or `None` past the end.
    pub fn point(&self, i: usize) -> Option<&[f64]> {
        let d = self.axes.len();
        (i < self.len()).then(|| &self.points[i * d..(i + 1) * d])
    }

    /// The per-axis indices of point number `i` (the inverse of the row-major numbering),
    /// or `None` past the end.
    pub fn multi_index(&self, i: usize) -> Option<Vec<usize>> {
        if i >= self.len() {
            return None;
        }
        let mut rest = i;
        let mut index = vec![0; self.axes.len()];
        for (d, axis) in self.axes.iter().enumerate().rev() {
            index[d] = rest % axis.len();
            rest /= axis.len();
        }
        Some(index)
    }
}

fn check_finite(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(name, value, "expected a finite value"))
    }
}

/// `n` evenly spaced values from `start` to `end`, both included (`[start]` for `n = 1`,
/// empty for `n = 0`). The first value is `start` and the last `end` exactly; the values
/// in between are finite and monotone (non-decreasing for `start <= end`, non-increasing
/// otherwise) and lie between the two, even when `end - start` overflows (as for
/// `linspace(-f64::MAX, f64::MAX, n)`).
///
/// # Examples
///
/// ```
/// # fn main() -> geardyn::Result<()> {
/// assert_eq!(geardyn::sweep::linspace(0.0, 1.0, 5)?, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
/// assert_eq!(geardyn::sweep::linspace(-f64::MAX, f64::MAX, 3)?, vec![-f64::MAX, 0.0, f64::MAX]);
/// # Ok(())
/// # }
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `start` or `end` if it is not finite.
pub fn linspace(start: f64, end: f64, n: usize) -> Result<Vec<f64>> {
    check_finite("start", start)?;
    check_finite("end", end)?;
    Ok(match n {
        0 => Vec::new(),
        1 => vec![start],
        _ => {
            let intervals = (n - 1) as f64;
            // `start + i * step` is monotone in `i` (rounding is monotone). When the span
            // `end - start` overflows, both ends are halved first and the half step is added
            // twice: each half span is at most `f64::MAX`.
            let span = end - start;
            let (step, repeats) = if span.is_finite() {
                (span / intervals, 1.0)
            } else {
                ((0.5 * end - 0.5 * start) / intervals, 2.0)
            };
            let (lo, hi) = (start.min(end), start.max(end));
            (0..n)
                .map(|i| match i {
                    0 => start,
                    i if i == n - 1 => end,
                    _ => {
                        let offset = i as f64 * step;
                        let value = if repeats == 1.0 {
                            start + offset
                        } else {
                            start + offset + offset
                        };
                        // Rounding may step a hair past `end`; keep the values between
                        // the ends so that they stay monotone up to the exact last one.
                        value.clamp(lo, hi)
                    }
                })
                .collect()
        }
    })
}

/// `n` geometrically spaced values from `start` to `end`, both included and both positive
/// (evenly spaced on a log axis; `[start]` for `n = 1`, empty for `n = 0`). Unlike NumPy's
/// `logspace` the arguments are the end values, not their exponents. The first and last
/// values are `start` and `end` exactly, and the values in between are monotone and lie
/// between the two (so they stay finite and positive even for ends at the limits of the
/// `f64` range, such as `logspace(f64::MIN_POSITIVE, f64::MAX, n)`).
///
/// # Examples
///
/// ```
/// # fn main() -> geardyn::Result<()> {
/// let v = geardyn::sweep::logspace(10.0, 1000.0, 3)?;
/// assert!((v[1] - 100.0).abs() < 1e-12 && v[2] == 1000.0);
/// # Ok(())
/// # }
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `start` or `end` if it is not positive and finite.
pub fn logspace(start: f64, end: f64, n: usize) -> Result<Vec<f64>> {
    for (name, value) in [("start", start), ("end", end)] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(Error::invalid(
                name,
                value,
                "expected a positive, finite value for a logarithmic axis",
            ));
        }
    }
    let exponents = linspace(start.ln(), end.ln(), n)?;
    let last = exponents.len().saturating_sub(1);
    let (lo, hi) = (start.min(end), start.max(end));
    Ok(exponents
        .into_iter()
        .enumerate()
        .map(|(i, e)| match i {
            0 => start,
            i if i == last => end,
            // The rounded logarithm of an end near the limits of the range can make `exp`
            // overflow or underflow; clamping keeps the values in `[lo, hi]`.
            _ => e.exp().clamp(lo, hi),
        })
        .collect())
}

/// Most times [`poincare_times`] returns: 1e7 (80 MB).
pub const MAX_POINCARE_TIMES: f64 = 1e7;

/// Sample times for a Poincaré section \[s\]: once per excitation `period` \[s\], starting at
/// `t_transient` \[s\] (when the transient has died out) and ending at the last such time not
/// after `t_end` \[s\]: `t_k = t_transient + k period` for `k = 0, 1, ...`.
///
/// Sampling a periodic response at these times gives one point, a period-n response n
/// points, a chaotic one a scattered cloud: the vertical slices of a bifurcation diagram.
/// The times are computed from `k` directly (no accumulated rounding), and a time within
/// `1e-9` periods of `t_end` still counts, so `t_end = t_transient + 10 period` gives 11 times.
///
/// # Examples
///
/// ```
/// # fn main() -> geardyn::Result<()> {
/// let period = 1.0 / 30.0; // 30 Hz excitation
/// let t = geardyn::sweep::poincare_times(0.5, period, 1.0)?;
/// assert_eq!(t.len(), 16);
/// assert!((t[15] - 1.0).abs() < 1e-12);
/// # Ok(())
/// # }
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `period` if it is not positive and finite, if it
/// gives more than [`MAX_POINCARE_TIMES`] times, or if it is too fine for the floating-point resolution of
/// the times: when there are at least two times and `period` is below
/// `f64::EPSILON / 2` times the larger of `|t_transient|` and `|t_end|` (half the spacing
/// of the `f64` values there, at least), or when two consecutive times round to the same
/// value (as for `poincare_times(1e16, 0.5, 1e16 + 4.0)`, where `t` is resolved to 2 s);
/// `t_transient` or `t_end` if one is not finite. `t_end < t_transient` gives no times.
pub fn poincare_times(t_transient: f64, period: f64, t_end: f64) -> Result<Vec<f64>> {
    check_finite("t_transient", t_transient)?;
    check_finite("t_end", t_end)?;
    if !(period > 0.0 && period.is_finite()) {
        return Err(Error::invalid(
            "period",
            period,
            "expected a positive, finite period [s]",
        ));
    }
    if t_end < t_transient {
        return Ok(Vec::new());
    }
    let count = ((t_end - t_transient) / period + 1e-9).floor();
    if count >= MAX_POINCARE_TIMES {
        return Err(Error::invalid(
            "period",
            period,
            format!(
                "gives {count:.3e} sample times up to t_end = {t_end:e} s: more than {MAX_POINCARE_TIMES:e} \
                 ({} MB)",
                (MAX_POINCARE_TIMES as usize * 8) >> 20
            ),
        ));
    }
    // The spacing of the `f64` values near the largest time is at least `resolution`; a
    // period below it cannot separate consecutive times there (or only by rounding them a
    // whole spacing apart), so refuse that before allocating, and check the rounded times
    // themselves for the cases close to it.
    let t_max = t_transient.abs().max(t_end.abs());
    let resolution = 0.5 * t_max * f64::EPSILON;
    let too_fine = || {
        Error::invalid(
            "period",
            period,
            format!(
                "below the time resolution (f64 spacing at least {resolution:e} s near t = {t_max} s): \
                 consecutive sample times would not be strictly increasing"
            ),
        )
    };
    if count >= 1.0 && period < resolution {
        return Err(too_fine());
    }
    let mut times = Vec::new();
    times
        .try_reserve_exact(count as usize + 1)
        .map_err(|_| Error::invalid("period", period, "cannot allocate the sample times"))?;
    times.extend((0..=count as usize).map(|k| t_transient + k as f64 * period));
    if times.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(too_fine());
    }
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn multi_index_inverts_the_numbering() {
        let g = Grid::new()
            .axis("a", vec![1.0, 2.0])
            .axis("b", vec![3.0, 4.0, 5.0])
            .axis("c", vec![6.0, 7.0]);
        for (i, p) in g.points().enumerate() {
            let idx = g.multi_index(i).unwrap();
            assert_eq!(idx[0] * 6 + idx[1] * 2 + idx[2], i);
            assert_eq!(p, g.point(i).unwrap());
            assert_eq!(p[1], g.axis_values("b").unwrap()[idx[1]]);
        }
        assert_eq!(g.multi_index(12), None);
        assert_eq!(g.point(12), None);
    }

    #[test]
    fn degenerate_grids_have_no_points() {
        assert_eq!(Grid::new().len(), 0);
        assert_eq!(Grid::new().points().count(), 0);
        let g = Grid::new().axis("a", vec![1.0]).axis("b", vec![]);
        assert!(g.is_empty());
        assert_eq!(g.points().count(), 0);
    }

    #[test]
    #[should_panic(expected = "already defined")]
    fn duplicate_axis_names_panic() {
        let _ = Grid::new().axis("a", vec![1.0]).axis("a", vec![2.0]);
    }

    #[test]
    fn spacing_helpers_validate() {
        assert!(linspace(f64::NAN, 1.0, 3).is_err());
        assert!(logspace(0.0, 1.0, 3).is_err());
        assert!(poincare_times(0.0, 0.0, 1.0).is_err());
        assert!(poincare_times(0.0, 1e-12, 1e6).is_err());
        assert!(poincare_times(1.0, 0.1, 0.5).unwrap().is_empty());
        assert_eq!(linspace(2.0, 3.0, 1).unwrap(), vec![2.0]);
        assert!(logspace(1.0, 2.0, 0).unwrap().is_empty());
    }
}
