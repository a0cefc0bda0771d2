//! Rattle metrics of a simulated response.
//!
//! See [`RattleMetrics`] for the definitions and their sources.

use crate::error::{Error, Result};

use crate::geometry::Flank;

use crate::pair::{GearPair, Impact, PinionDrive, Response, ResponseObserver, Sample};

/// Rattle metrics of one response.
///
/// Definitions (all over the samples and impacts at or after a start time `t_from` \[s\],
/// so that a transient can be left out; the analysed window runs from the first sample at
/// or after `t_from` to the last sample, and lasts `T` \[s\]):
///
/// - **impacts per flank**: the contact onsets ([`Impact`]) the integrator located as
///   events, per flank; **per excitation cycle**: divided by the number of excitation
///   periods in the window, `f_e T`;
/// - **impact velocity**: the gap rate `|d delta / dt|` at onset [m/s] (the relative
///   approach speed of the flanks along their line of action);
/// - **impact energy**: `1/2 m v^2` \[J\] per impact with the mass `m` \[kg\] that the impact
///   has to stop, summed per flank. For a prescribed pinion motion (the paper's idling
///   case, eq. 17) the pinion is a motion source, so only the gear's inertia counts,
///   `m = J_g / R_gb^2`; for a torque-driven pinion the two free gears meet with the reduced
///   mass of the torsional mode, `m = 1 / (R_pb^2 / J_p + R_gb^2 / J_g)`
///   ([`GearPair::effective_mass`]). [`impact_mass`] picks the right one; lateral (bearing)
///   compliance is ignored in both;
/// - **single-sided sequences**: maximal runs of consecutive impacts on the same flank
///   (the paper's "single-sided impacts", section 3); a new sequence starts when the
///   impacting flank changes, which is a double-sided impact (a **side change**);
/// - **contact-time fraction**: share of the window's samples in which the flank is engaged;
/// - **rattle index**: RMS of the gear's angular acceleration about its mean [rad/s^2],
///   the rattle-severity measure of idle-gear studies (Brancati, Rocca & Russo, J. Sound
///   Vib. 303 (2007); Tangasawi, Theodossiades & Rahnejat, J. Sound Vib. 308 (2007)): the
///   housing hears the gear's acceleration through the bearings. Without rattle the gear
///   follows the pinion rigidly and the index is the kinematic value
///   `(R_pb / R_gb) A / sqrt(2)` of a prescribed motion `thetaddot_p = A sin(w t)`;
///   impacts raise it above that;
/// - **force RMS**: RMS of each flank's normal force and of each gear's bearing force \[N\]
///   (the paths into the housing).
///
/// The metrics are computed in one pass: [`RattleAccumulator`] is a
/// [`ResponseObserver`], so a long run can be reduced to its metrics without keeping its
/// samples ([`GearPair::simulate_with`]); [`RattleMetrics::new`] replays a stored
/// [`Response`] through the same accumulator.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RattleMetrics {
    /// Impacts `[drive, coast]`.
    pub impacts: [usize; 2],
    /// Impacts per excitation cycle `[drive, coast]` (0 for a window of zero length).
    pub impacts_per_cycle: [f64; 2],
    /// Mean impact velocity `[drive, coast]` [m/s] (0 without impacts).
    pub mean_impact_velocity: [f64; 2],
    /// Largest impact velocity `[drive, coast]` [m/s] (0 without impacts).
    pub max_impact_velocity: [f64; 2],
    /// Total impact energy `[drive, coast]` \[J\].
    pub impact_energy: [f64; 2],
    /// The single-sided sequences in time order: the flank and how many impacts it took.
    pub sequences: Vec<(Flank, usize)>,
    /// Number of contact side changes (double-sided impacts): `sequences.len() - 1`, or 0.
    pub side_changes: usize,
    /// Contact-time fraction `[drive, coast]` [-].
    pub contact_fraction: [f64; 2],
    /// RMS gear angular acceleration about its mean [rad/s^2].
    pub rattle_index: f64,
    /// RMS normal force `[drive, coast]` \[N\].
    pub mesh_force_rms: [f64; 2],
    /// RMS bearing force `[pinion, gear]` \[N\].
    pub bearing_force_rms: [f64; 2],
    /// Length of the analysed window `T` \[s\].
    pub duration: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

impl RattleMetrics {
    /// Computes the metrics of `response` from `t_from` \[s\] on.
    ///
    /// `impact_mass` \[kg\] weighs the impact energies (see [`impact_mass`] for the value
    /// that fits a pair); `excitation_frequency` \[Hz\] normalizes the impact counts.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `impact_mass` or `excitation_frequency` is not finite
    /// and positive, if `t_from` is NaN, or if no sample lies at or after `t_from`; and the errors of
    /// [`RattleAccumulator::finish`] for non-finite or overflowing data: a time that is not
    /// finite (`sample.t`, `impact.t`), a non-finite or overflowing impact velocity
    /// (`impact.velocity`), or a non-finite or overflowing sample value in the window
    /// (`sample.alpha_g`, `sample.force_drive`, `sample.force_coast`,
    /// `sample.bearing_force_pinion`, `sample.bearing_force_gear`).
    ///
    /// # Examples
    /// ```
    /// use geardyn::analysis::RattleMetrics;
    /// use geardyn::{Flank, Impact, Response, Sample};
    ///
    /// # fn main() -> geardyn::Result<()> {
    /// let mut response = Response::new(1e3);
    /// let mut s = geardyn::GearPair::table1().sample(0.0, &[0.0; 10]);
    /// for i in 0..=100 {
    ///     s.t = i as f64 * 1e-3; // 0.1 s at 1 kHz
    ///     response.push(&s);
    /// }
    /// response.push_impact(Impact::new(0.01, Flank::Drive, 0.02));
    /// response.push_impact(Impact::new(0.05, Flank::Coast, -0.04));
    /// let m = RattleMetrics::new(&response, 2.0, 30.0, 0.0)?;
    /// assert_eq!(m.impacts, [1, 1]);
    /// assert!((m.impacts_per_cycle[0] - 1.0 / 3.0).abs() < 1e-12); // 3 cycles in 0.1 s
    /// assert!((m.impact_energy[1] - 0.5 * 2.0 * 0.04 * 0.04).abs() < 1e-15);
    /// assert_eq!(m.side_changes, 1);
    /// # Ok(())
    /// # }
    /// ```
    pub fn new(
        response: &Response,
        impact_mass: f64,
        excitation_frequency: f64,
        t_from: f64,
    ) -> Result<Self> {
        let mut acc = RattleAccumulator::new(impact_mass, excitation_frequency, t_from)?;
        for sample in response.samples() {
            acc.on_sample(&sample);
        }
        for impact in response.impacts() {
            acc.on_impact(impact);
        }
        acc.finish()
    }

    /// Computes the metrics of a `response` of `pair` from `t_from` \[s\] on, with the pair's
    /// [`impact_mass`] and the excitation frequency of its prescribed pinion motion.
    ///
    /// # Errors
    /// As [`RattleMetrics::new`]; and [`Error::InvalidParameter`] naming `drive` if the
    /// pinion is torque-driven (then there is no excitation frequency to count cycles
    /// with: use [`RattleMetrics::new`]).
    pub fn of_pair(response: &Response, pair: &GearPair, t_from: f64) -> Result<Self> {
        Self::new(
            response,
            impact_mass(pair),
            excitation_frequency(pair)?,
            t_from,
        )
    }

    /// Total impacts per excitation cycle, both flanks together.
    pub fn total_impacts_per_cycle(&self) -> f64 {
        self.impacts_per_cycle[0] + self.impacts_per_cycle[1]
    }

    /// Mean length of the single-sided sequences on `flank` (0 if none).
    pub fn mean_sequence_length(&self, flank: Flank) -> f64 {
        let (runs, impacts) = self
            .sequences
            .iter()
            .filter(|(f, _)| *f == flank)
            .fold((0usize, 0usize), |(r, i), (_, n)| (r + 1, i + n));
        if runs == 0 {
            0.0
        } else {
            impacts as f64 / runs as f64
        }
    }
}

/// The mass \[kg\] whose relative motion a tooth impact of `pair` stops, for impact energies
/// `1/2 m v^2`: `J_g / R_gb^2` under a prescribed pinion motion (the pinion is a motion
/// source of unbounded inertia), the torsional reduced mass
/// [`GearPair::effective_mass`] `= 1 / (R_pb^2 / J_p + R_gb^2 / J_g)` under an applied
/// pinion torque. Lateral compliance is ignored.
///
/// # Examples
/// ```
/// let pair = geardyn::GearPair::table1();
/// let r_gb = pair.geometry().gear_base_radius();
/// let m = geardyn::analysis::impact_mass(&pair);
/// assert!((m - pair.inertia()[1] / (r_gb * r_gb)).abs() < 1e-12);
/// assert!(m > pair.effective_mass()); // the prescribed pinion does not recoil
/// ```
///
/// # References
/// Chen, Shao & Lim (2012), eqs. 14b and 17; `docs/theory.md` section 6.
pub fn impact_mass(pair: &GearPair) -> f64 {
    match pair.drive() {
        PinionDrive::Prescribed(_) => {
            let r_gb = pair.geometry().gear_base_radius();
            pair.inertia()[1] / (r_gb * r_gb)
        }
        _ => pair.effective_mass(),
    }
}

/// The excitation frequency of the pair's prescribed pinion motion \[Hz\].
pub(crate) fn excitation_frequency(pair: &GearPair) -> Result<f64> {
    match pair.drive() {
        PinionDrive::Prescribed(m) => Ok(m.excitation_frequency()),
        _ => Err(Error::invalid(
            "drive",
            "torque",
            "needs a prescribed pinion motion to define the excitation frequency",
        )),
    }
}

/// Reduces a stream of samples and impacts to [`RattleMetrics`] in one pass.
///
/// Pass it to [`GearPair::simulate_with`] to get a long run's metrics without keeping its
/// samples, then call [`RattleAccumulator::finish`]. Samples must arrive in time order;
/// impacts in time order among themselves (not necessarily interleaved with the samples).
/// A non-finite time, impact velocity or sample value cannot be reported when it arrives
/// (the [`ResponseObserver`] callbacks return nothing): the accumulator keeps the first
/// one and [`finish`](Self::finish) returns it as an error, so no NaN reaches the metrics.
///
/// # Examples
/// ```
/// use geardyn::analysis::{RattleAccumulator, impact_mass};
/// use geardyn::{Flank, GearPair, Simulation};
///
/// # fn main() -> geardyn::Result<()> {
/// let pair = GearPair::table1(); // A = 1000 rad/s^2 at 30 Hz: rattles
/// let mut acc = RattleAccumulator::new(impact_mass(&pair), 30.0, 0.02)?;
/// pair.simulate_with(&Simulation::new(0.06), &mut acc)?;
/// let metrics = acc.finish()?;
/// assert!(metrics.impacts[0] > 0 && metrics.impacts[1] > 0);
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RattleAccumulator {
    impact_mass: f64,
    excitation_frequency: f64,
    t_from: f64,
    first_t: Option<f64>,
    last_t: f64,
    samples: usize,
    engaged: [usize; 2],
    alpha_mean: f64,
    alpha_m2: f64,
    force_sq: [f64; 2],
    bearing_sq: [f64; 2],
    impacts: [usize; 2],
    velocity_sum: [f64; 2],
    velocity_max: [f64; 2],
    energy: [f64; 2],
    sequences: Vec<(Flank, usize)>,
    samples_seen: usize,
    impacts_seen: usize,
    invalid: Option<Invalid>,
}

/// The first non-finite input an accumulator received, reported by
/// [`RattleAccumulator::finish`].
#[derive(Debug, Clone, PartialEq)]
struct Invalid {
    name: &'static str,
    value: f64,
    reason: String,
}

impl RattleAccumulator {
    /// An empty accumulator for impact mass `impact_mass` \[kg\] (see [`impact_mass`]),
    /// excitation frequency `excitation_frequency` \[Hz\], counting from `t_from` \[s\] on.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `impact_mass` or `excitation_frequency` is not finite
    /// and positive, or if `t_from` is NaN.
    pub fn new(impact_mass: f64, excitation_frequency: f64, t_from: f64) -> Result<Self> {
        if !(impact_mass > 0.0) || !impact_mass.is_finite() {
            return Err(Error::invalid(
                "impact_mass",
                impact_mass,
                "must be finite and positive [kg]",
            ));
        }
        if !(excitation_frequency > 0.0) || !excitation_frequency.is_finite() {
            return Err(Error::invalid(
                "excitation_frequency",
                excitation_frequency,
                "must be finite and positive [Hz]",
            ));
        }
        if t_from.is_nan() {
            return Err(Error::invalid("t_from", t_from, "must not be NaN [s]"));
        }
        Ok(Self {
            impact_mass,
            excitation_frequency,
            t_from,
            first_t: None,
            last_t: f64::NEG_INFINITY,
            samples: 0,
            engaged: [0; 2],
            alpha_mean: 0.0,
            alpha_m2: 0.0,
            force_sq: [0.0; 2],
            bearing_sq: [0.0; 2],
            impacts: [0; 2],
            velocity_sum: [0.0; 2],
            velocity_max: [0.0; 2],
            energy: [0.0; 2],
            sequences: Vec::new(),
            samples_seen: 0,
            impacts_seen: 0,
            invalid: None,
        })
    }

    /// An accumulator for `pair`: its [`impact_mass`] and the excitation frequency of its
    /// prescribed pinion motion.
    ///
    /// # Errors
    /// As [`RattleAccumulator::new`]; [`Error::InvalidParameter`] naming `drive` if the
    /// pinion is torque-driven.
    pub fn for_pair(pair: &GearPair, t_from: f64) -> Result<Self> {
        Self::new(impact_mass(pair), excitation_frequency(pair)?, t_from)
    }

    /// Keeps the first invalid input for [`finish`](Self::finish) (the observer callbacks
    /// cannot return errors).
    fn reject(&mut self, name: &'static str, value: f64, reason: String) {
        if self.invalid.is_none() {
            self.invalid = Some(Invalid {
                name,
                value,
                reason,
            });
        }
    }

    /// The metrics of everything received so far.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming
    /// - the first non-finite input received, if any: `sample.t` or `impact.t` for a time
    ///   that is NaN or infinite (anywhere in the stream), `impact.velocity` for the
    ///   velocity of an impact in the window, `sample.alpha_g`, `sample.force_drive`, `sample.force_coast`,
    ///   `sample.bearing_force_pinion` or `sample.bearing_force_gear` for a sample value in
    ///   the window; the reason gives the sample's or impact's index in the stream;
    /// - `t_from` if no sample at or after it arrived;
    /// - `excitation_frequency` if it is so low that the impacts per cycle overflow;
    /// - `impact.velocity` (with the largest impact velocity), `sample.t` (with the last
    ///   time), or the sample value's name (with its RMS) if finite inputs are so large that
    ///   a metric overflows (an impact energy, the window's length, an RMS).
    pub fn finish(&self) -> Result<RattleMetrics> {
        if let Some(Invalid {
            name,
            value,
            reason,
        }) = &self.invalid
        {
            return Err(Error::invalid(name, *value, reason.clone()));
        }
        let Some(first) = self.first_t else {
            return Err(Error::invalid(
                "t_from",
                self.t_from,
                "no sample at or after this time [s]",
            ));
        };
        let n = self.samples as f64;
        let duration = self.last_t - first;
        let cycles = self.excitation_frequency * duration;
        let per_cycle = |f: usize| {
            if cycles > 0.0 {
                self.impacts[f] as f64 / cycles
            } else {
                0.0
            }
        };
        if !(per_cycle(0).is_finite() && per_cycle(1).is_finite()) {
            return Err(Error::invalid(
                "excitation_frequency",
                self.excitation_frequency,
                format!("too low: {cycles:e} cycles in the window, impacts per cycle overflow"),
            ));
        }
        let mean_velocity = |f: usize| {
            if self.impacts[f] == 0 {
                0.0
            } else {
                self.velocity_sum[f] / self.impacts[f] as f64
            }
        };
        let rms = |sq: f64| (sq / n).sqrt();
        let metrics = RattleMetrics {
            impacts: self.impacts,
            impacts_per_cycle: [per_cycle(0), per_cycle(1)],
            mean_impact_velocity: [mean_velocity(0), mean_velocity(1)],
            max_impact_velocity: self.velocity_max,
            impact_energy: self.energy,
            sequences: self.sequences.clone(),
            side_changes: self.sequences.len().saturating_sub(1),
            contact_fraction: [self.engaged[0] as f64 / n, self.engaged[1] as f64 / n],
            rattle_index: (self.alpha_m2 / n).max(0.0).sqrt(),
            mesh_force_rms: [rms(self.force_sq[0]), rms(self.force_sq[1])],
            bearing_force_rms: [rms(self.bearing_sq[0]), rms(self.bearing_sq[1])],
            duration,
            samples: self.samples,
        };
        let overflow = |name: &'static str, value: f64| {
            Err(Error::invalid(
                name,
                value,
                "finite inputs so large that a metric overflows",
            ))
        };
        let max_velocity = self.velocity_max[0].max(self.velocity_max[1]);
        if !metrics
            .impact_energy
            .iter()
            .chain(&metrics.mean_impact_velocity)
            .all(|x| x.is_finite())
        {
            return overflow("impact.velocity", max_velocity);
        }
        if !metrics.duration.is_finite() {
            return overflow("sample.t", self.last_t);
        }
        for (name, value) in [
            ("sample.alpha_g", metrics.rattle_index),
            ("sample.force_drive", metrics.mesh_force_rms[0]),
            ("sample.force_coast", metrics.mesh_force_rms[1]),
            ("sample.bearing_force_pinion", metrics.bearing_force_rms[0]),
            ("sample.bearing_force_gear", metrics.bearing_force_rms[1]),
        ] {
            if !value.is_finite() {
                return overflow(name, value);
            }
        }
        Ok(metrics)
    }
}

impl ResponseObserver for RattleAccumulator {
    fn on_sample(&mut self, s: &Sample) {
        let index = self.samples_seen;
        self.samples_seen += 1;
        if !s.t.is_finite() {
            self.reject(
                "sample.t",
                s.t,
                format!("sample {index}: time not finite [s]"),
            );
            return;
        }
        if !(s.t >= self.t_from) {
            return;
        }
        for (name, value) in [
            ("sample.alpha_g", s.alpha_g),
            ("sample.force_drive", s.force_drive),
            ("sample.force_coast", s.force_coast),
            ("sample.bearing_force_pinion", s.bearing_force_pinion),
            ("sample.bearing_force_gear", s.bearing_force_gear),
        ] {
            if !value.is_finite() {
                self.reject(
                    name,
                    value,
                    format!("sample {index} at t = {} s: not finite", s.t),
                );
                return;
            }
        }
        if self.first_t.is_none() {
            self.first_t = Some(s.t);
        }
        self.last_t = s.t;
        self.samples += 1;
        for (f, flank) in Flank::BOTH.into_iter().enumerate() {
            self.engaged[f] += usize::from(s.contact.engages(flank));
        }
        // Welford's update of the mean and the sum of squared deviations.
        let delta = s.alpha_g - self.alpha_mean;
        self.alpha_mean += delta / self.samples as f64;
        self.alpha_m2 += delta * (s.alpha_g - self.alpha_mean);
        self.force_sq[0] += s.force_drive * s.force_drive;
        self.force_sq[1] += s.force_coast * s.force_coast;
        self.bearing_sq[0] += s.bearing_force_pinion * s.bearing_force_pinion;
        self.bearing_sq[1] += s.bearing_force_gear * s.bearing_force_gear;
    }

    fn on_impact(&mut self, impact: &Impact) {
        let index = self.impacts_seen;
        self.impacts_seen += 1;
        if !impact.t.is_finite() {
            self.reject(
                "impact.t",
                impact.t,
                format!("impact {index}: time not finite [s]"),
            );
            return;
        }
        if !(impact.t >= self.t_from) {
            return;
        }
        if !impact.velocity.is_finite() {
            self.reject(
                "impact.velocity",
                impact.velocity,
                format!("impact {index} at t = {} s: not finite [m/s]", impact.t),
            );
            return;
        }
        let f = match impact.flank {
            Flank::Drive => 0,
            Flank::Coast => 1,
        };
        let v = impact.velocity.abs();
        self.impacts[f] += 1;
        self.velocity_sum[f] += v;
        self.velocity_max[f] = self.velocity_max[f].max(v);
        self.energy[f] += 0.5 * self.impact_mass * v * v;
        match self.sequences.last_mut() {
            Some((flank, n)) if *flank == impact.flank => *n += 1,
            _ => self.sequences.push((impact.flank, 1)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_the_two_pass_variance() {
        let mut acc = RattleAccumulator::new(1.0, 10.0, 0.0).unwrap();
        let pair = GearPair::table1();
        let mut s = pair.sample(0.0, &pair.initial_state());
        let values: Vec<f64> = (0..50).map(|i| 1e4 + (i as f64 * 0.7).sin()).collect();
        for (i, &a) in values.iter().enumerate() {
            s.t = i as f64;
            s.alpha_g = a;
            acc.on_sample(&s);
        }
        let mean = values.iter().sum::<f64>() / 50.0;
        let var = values.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / 50.0;
        let m = acc.finish().unwrap();
        approx::assert_relative_eq!(m.rattle_index, var.sqrt(), max_relative = 1e-9);
    }

    #[test]
    fn impacts_before_the_window_are_ignored() {
        let mut acc = RattleAccumulator::new(1.0, 10.0, 1.0).unwrap();
        for t in [0.5, 1.0, 1.5] {
            acc.on_impact(&Impact {
                t,
                flank: Flank::Coast,
                velocity: -1.0,
            });
        }
        assert!(acc.finish().is_err()); // no sample yet
        let pair = GearPair::table1();
        acc.on_sample(&pair.sample(2.0, &pair.initial_state()));
        let m = acc.finish().unwrap();
        assert_eq!(m.impacts, [0, 2]);
        assert_eq!(m.sequences, vec![(Flank::Coast, 2)]);
    }
}
