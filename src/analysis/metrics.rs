//! Rattle metrics of a simulated response.
//!
//! Definitions (all over the samples and impacts at or after `t_from`):
//!
//! - **impacts per flank**: contact onsets located by the integrator, per flank;
//!   **per excitation cycle**: divided by the number of excitation periods `f_e (t_end -
//!   t_from)`;
//! - **impact velocity**: the gap rate `|d delta / dt|` at onset;
//! - **impact energy**: `1/2 m_eff v^2` with the pair's effective mass along the line of
//!   action, `m_eff = 1 / (R_pb^2 / J_p + R_gb^2 / J_g)` — the kinetic energy of the
//!   relative torsional motion the impact has to absorb (lateral compliance ignored);
//! - **single-sided sequences**: maximal runs of consecutive impacts on the same flank; a
//!   new sequence starts when the impacting flank changes (a double-sided impact);
//! - **contact-time fraction**: share of the samples in which the flank is engaged;
//! - **rattle index**: RMS of the gear's angular acceleration about its mean, the common
//!   rattle-severity measure of idle-gear studies (for example Kadmiri, Rigaud,
//!   Perret-Liaudet & Vary, J. Sound Vib. 331 (2012)): the housing hears the gear's
//!   acceleration through the bearings;
//! - **force RMS**: RMS of each flank's normal force and of each gear's bearing force.

use crate::{Error, Flank, Impact, Response, Result};

/// Rattle metrics of one response; see the [module docs](self) for the definitions.
#[derive(Debug, Clone, PartialEq)]
pub struct RattleMetrics {
    /// Impacts `[drive, coast]`.
    pub impacts: [usize; 2],
    /// Impacts per excitation cycle `[drive, coast]`.
    pub impacts_per_cycle: [f64; 2],
    /// Mean impact velocity `[drive, coast]` [m/s] (0 without impacts).
    pub mean_impact_velocity: [f64; 2],
    /// Largest impact velocity `[drive, coast]` [m/s].
    pub max_impact_velocity: [f64; 2],
    /// Total impact energy `[drive, coast]` [J].
    pub impact_energy: [f64; 2],
    /// The single-sided sequences in time order: the flank and how many impacts it took.
    pub sequences: Vec<(Flank, usize)>,
    /// Number of contact side changes (double-sided impacts).
    pub side_changes: usize,
    /// Contact-time fraction `[drive, coast]`.
    pub contact_fraction: [f64; 2],
    /// RMS gear angular acceleration about its mean [rad/s^2].
    pub rattle_index: f64,
    /// RMS normal force `[drive, coast]` [N].
    pub mesh_force_rms: [f64; 2],
    /// RMS bearing force `[pinion, gear]` [N].
    pub bearing_force_rms: [f64; 2],
    /// Length of the analysed window [s].
    pub duration: f64,
}

impl RattleMetrics {
    /// Computes the metrics of `response` from `t_from` on.
    ///
    /// `effective_mass` [kg] (see [`GearPair::effective_mass`](crate::GearPair::effective_mass))
    /// weighs the impact energies; `excitation_frequency` [Hz] normalizes the impact counts.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `effective_mass` or `excitation_frequency` is not
    /// finite and positive, or if no sample lies at or after `t_from`.
    pub fn new(
        response: &Response,
        effective_mass: f64,
        excitation_frequency: f64,
        t_from: f64,
    ) -> Result<Self> {
        if !(effective_mass > 0.0) || !effective_mass.is_finite() {
            return Err(Error::invalid(
                "effective_mass",
                effective_mass,
                "must be finite and positive",
            ));
        }
        if !(excitation_frequency > 0.0) || !excitation_frequency.is_finite() {
            return Err(Error::invalid(
                "excitation_frequency",
                excitation_frequency,
                "must be finite and positive",
            ));
        }
        let start = response
            .t
            .iter()
            .position(|&t| t >= t_from)
            .ok_or_else(|| Error::invalid("t_from", t_from, "no sample at or after this time"))?;
        let t_end = *response.t.last().expect("non-empty");
        let duration = t_end - response.t[start];
        let cycles = excitation_frequency * duration;
        let impacts: Vec<&Impact> = response.impacts.iter().filter(|i| i.t >= t_from).collect();

        let mut count = [0usize; 2];
        let mut v_sum = [0.0; 2];
        let mut v_max = [0.0f64; 2];
        let mut energy = [0.0; 2];
        let mut sequences: Vec<(Flank, usize)> = Vec::new();
        for imp in &impacts {
            let f = flank_index(imp.flank);
            let v = imp.velocity.abs();
            count[f] += 1;
            v_sum[f] += v;
            v_max[f] = v_max[f].max(v);
            energy[f] += 0.5 * effective_mass * v * v;
            match sequences.last_mut() {
                Some((flank, n)) if *flank == imp.flank => *n += 1,
                _ => sequences.push((imp.flank, 1)),
            }
        }
        let side_changes = sequences.len().saturating_sub(1);
        let mean = |f: usize| {
            if count[f] == 0 {
                0.0
            } else {
                v_sum[f] / count[f] as f64
            }
        };

        let window = start..response.len();
        let rms = |x: &[f64]| {
            let s = &x[window.clone()];
            (s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64).sqrt()
        };
        let alpha = &response.alpha_g[window.clone()];
        let alpha_mean = alpha.iter().sum::<f64>() / alpha.len() as f64;
        let rattle_index = (alpha
            .iter()
            .map(|a| (a - alpha_mean) * (a - alpha_mean))
            .sum::<f64>()
            / alpha.len() as f64)
            .sqrt();
        Ok(RattleMetrics {
            impacts: count,
            impacts_per_cycle: if cycles > 0.0 {
                [count[0] as f64 / cycles, count[1] as f64 / cycles]
            } else {
                [0.0; 2]
            },
            mean_impact_velocity: [mean(0), mean(1)],
            max_impact_velocity: v_max,
            impact_energy: energy,
            sequences,
            side_changes,
            contact_fraction: [
                response.contact_fraction(Flank::Drive, t_from),
                response.contact_fraction(Flank::Coast, t_from),
            ],
            rattle_index,
            mesh_force_rms: [rms(&response.force_drive), rms(&response.force_coast)],
            bearing_force_rms: [
                rms(&response.bearing_force_pinion),
                rms(&response.bearing_force_gear),
            ],
            duration,
        })
    }

    /// Mean length of the single-sided sequences on `flank` (0 if none).
    pub fn mean_sequence_length(&self, flank: Flank) -> f64 {
        let runs: Vec<usize> = self
            .sequences
            .iter()
            .filter(|(f, _)| *f == flank)
            .map(|(_, n)| *n)
            .collect();
        if runs.is_empty() {
            0.0
        } else {
            runs.iter().sum::<usize>() as f64 / runs.len() as f64
        }
    }
}

fn flank_index(flank: Flank) -> usize {
    match flank {
        Flank::Drive => 0,
        Flank::Coast => 1,
    }
}
