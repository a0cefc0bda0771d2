//! Sweeps of a gear pair: Poincaré sections, streamed rattle metrics, grid sweeps.

use super::metrics::{RattleAccumulator, RattleMetrics};
use super::{Grid, Parallelism, sweep};
use crate::{Error, GearPair, ResponseObserver, Result, Sample, Simulation};

/// The pair's state once per excitation period after a transient: a Poincaré section.
///
/// The run starts at `simulation`'s start time `t_0` with its initial state, method and
/// tolerances; its end time and sample rate are replaced. It lasts
/// `transient_periods + periods` periods of `1 / excitation_frequency` and returns the
/// samples at `t_k = t_0 + k / f_e` for `k = transient_periods + 1, ...,
/// transient_periods + periods` — the end of each of the `periods` periods after the
/// transient — taken from the integrator's dense output. The samples are streamed, so
/// only the `periods` returned ones are kept.
///
/// A period-1 response gives one repeated point, a period-n response n points, a chaotic
/// one a cloud: the vertical slices of a bifurcation diagram. With a prescribed pinion
/// motion `thetaddot_p = A sin(2 pi f_e t)` and `t_0 = 0` every `t_k` has the same
/// excitation phase.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `excitation_frequency` if it is not finite and
/// positive, `periods` if it is 0, `transient_periods` if the period count overflows;
/// and every error of [`GearPair::simulate_with`].
///
/// # Examples
/// ```
/// use geardyn::analysis::poincare_samples;
/// use geardyn::{GearPair, Simulation};
///
/// # fn main() -> geardyn::Result<()> {
/// let pair = GearPair::table1();
/// let points = poincare_samples(&pair, &Simulation::new(1.0), 30.0, 2, 3)?;
/// assert_eq!(points.len(), 3);
/// assert!((points[0].t - 3.0 / 30.0).abs() < 1e-12);
/// assert!((points[2].t - 5.0 / 30.0).abs() < 1e-12);
/// # Ok(())
/// # }
/// ```
///
/// # References
/// Chen, Shao & Lim (2012), eq. 17 (the excitation whose period the section samples).
pub fn poincare_samples(
    pair: &GearPair,
    simulation: &Simulation,
    excitation_frequency: f64,
    transient_periods: usize,
    periods: usize,
) -> Result<Vec<Sample>> {
    let f_e = excitation_frequency;
    if !(f_e > 0.0) || !f_e.is_finite() {
        return Err(Error::invalid(
            "excitation_frequency",
            f_e,
            "must be finite and positive [Hz]",
        ));
    }
    if periods == 0 {
        return Err(Error::invalid("periods", 0.0, "must be at least 1"));
    }
    let total = transient_periods.checked_add(periods).ok_or_else(|| {
        Error::invalid(
            "transient_periods",
            transient_periods as f64,
            "transient_periods + periods overflows",
        )
    })?;
    let t0 = simulation.start();
    // A millionth of a period past the last section time, so that rounding in the
    // sample-time arithmetic cannot drop the last point.
    let t_end = t0 + (total as f64 + 1e-6) / f_e;
    let sim = simulation.clone().sample_rate(f_e).t_end(t_end);
    let mut keep = Section {
        skip: transient_periods + 1,
        seen: 0,
        points: Vec::with_capacity(periods),
        max: periods,
    };
    pair.simulate_with(&sim, &mut keep)?;
    Ok(keep.points)
}

/// The dynamic transmission error \[m\] of [`poincare_samples`]: one value per excitation
/// period after the transient, the ordinate of a bifurcation diagram of the paper's DTE
/// (eq. 13).
///
/// # Errors
/// As [`poincare_samples`].
///
/// # Examples
/// ```
/// use geardyn::analysis::poincare_section;
/// use geardyn::{GearPair, PrescribedMotion, Simulation};
///
/// # fn main() -> geardyn::Result<()> {
/// // Below the rattle threshold the gear follows the pinion: once the transient has
/// // died out, the section is a single point, with the drive flank pressed in.
/// let pair = GearPair::builder()
///     .mean_stiffness(10.3e8, 6.2e8)
///     .drive(PrescribedMotion::new(1000.0 * std::f64::consts::PI / 30.0, 200.0, 30.0, 0.0)?)
///     .build()?;
/// let dte = poincare_section(&pair, &Simulation::new(1.0), 30.0, 4, 3)?;
/// assert!(dte.iter().all(|&d| d > pair.half_backlash()));
/// assert!((dte[2] - dte[1]).abs() < 1e-3 * pair.half_backlash());
/// # Ok(())
/// # }
/// ```
pub fn poincare_section(
    pair: &GearPair,
    simulation: &Simulation,
    excitation_frequency: f64,
    transient_periods: usize,
    periods: usize,
) -> Result<Vec<f64>> {
    Ok(poincare_samples(
        pair,
        simulation,
        excitation_frequency,
        transient_periods,
        periods,
    )?
    .iter()
    .map(|s| s.dte)
    .collect())
}

/// Keeps samples `skip ..` (counting the initial one as 0), at most `max` of them.
struct Section {
    skip: usize,
    seen: usize,
    points: Vec<Sample>,
    max: usize,
}

impl ResponseObserver for Section {
    fn on_sample(&mut self, sample: &Sample) {
        if self.seen >= self.skip && self.points.len() < self.max {
            self.points.push(*sample);
        }
        self.seen += 1;
    }
}

/// Simulates `pair` and reduces the run to its [`RattleMetrics`] from `t_from` \[s\] on,
/// without keeping the samples (the impact mass and excitation frequency of the pair, see
/// [`RattleAccumulator::for_pair`]).
///
/// # Errors
/// As [`RattleAccumulator::for_pair`], [`GearPair::simulate_with`] and
/// [`RattleAccumulator::finish`].
///
/// # Examples
/// ```
/// use geardyn::analysis::rattle_metrics;
/// use geardyn::{GearPair, Simulation};
///
/// # fn main() -> geardyn::Result<()> {
/// let m = rattle_metrics(&GearPair::table1(), &Simulation::new(0.08), 0.03)?;
/// assert!(m.total_impacts_per_cycle() > 1.0); // the paper's case rattles
/// # Ok(())
/// # }
/// ```
pub fn rattle_metrics(
    pair: &GearPair,
    simulation: &Simulation,
    t_from: f64,
) -> Result<RattleMetrics> {
    let mut acc = RattleAccumulator::for_pair(pair, t_from)?;
    pair.simulate_with(simulation, &mut acc)?;
    acc.finish()
}

/// Runs `run` on every point of `grid` and returns the results in the grid's row-major
/// order; [`sweep`] over [`Grid::points`].
///
/// The closure gets one value per axis, in the order the axes were added; it typically
/// builds a pair from the point with [`GearPair::builder`], so any builder parameter can
/// be swept. As with [`sweep`], the results depend only on the points, so they are the
/// same sequentially and on any number of threads.
///
/// # Examples
///
/// Impacts per cycle of the paper's pair over the shaft damping `C_s` and the excitation
/// amplitude `A`:
///
/// ```
/// use geardyn::analysis::{Grid, Parallelism, rattle_metrics, sweep_grid};
/// use geardyn::{CoulombFriction, GearPair, PrescribedMotion, Simulation};
///
/// # fn main() -> geardyn::Result<()> {
/// let grid = Grid::new()
///     .axis("C_s", vec![0.025, 0.05])
///     .axis("A", vec![200.0, 1000.0]);
/// let omega = 1000.0 * std::f64::consts::PI / 30.0; // 1000 rpm
/// let sim = Simulation::new(0.06);
/// let results = sweep_grid(&grid, Parallelism::Threads(2), &|_, _| {}, |p| {
///     let pair = GearPair::builder()
///         .friction(CoulombFriction::none())
///         .shaft_damping(p[0])
///         .drive(PrescribedMotion::new(omega, p[1], 30.0, 0.0)?)
///         .build()?;
///     let metrics = rattle_metrics(&pair, &sim, 0.03)?;
///     Ok::<_, geardyn::Error>((pair.rattle_threshold()?, metrics.total_impacts_per_cycle()))
/// });
/// for (p, r) in grid.points().zip(results) {
///     let (a_crit, impacts) = r?;
///     // Rattle (impacts after the transient) exactly where A exceeds the threshold.
///     assert_eq!(impacts > 0.0, p[1] > a_crit, "C_s = {}, A = {}", p[0], p[1]);
/// }
/// # Ok(())
/// # }
/// ```
pub fn sweep_grid<R: Send>(
    grid: &Grid,
    parallelism: Parallelism,
    progress: &(dyn Fn(usize, usize) + Sync),
    run: impl Fn(&[f64]) -> R + Sync,
) -> Vec<R> {
    let points: Vec<&[f64]> = grid.points().collect();
    sweep(&points, parallelism, progress, |p| run(p))
}
