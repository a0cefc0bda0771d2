//! What a run will cost, known before it starts: the fewest steps its fastest rates and
//! its stop times need, how far the pinion angle goes, and how many bytes its response
//! takes. [`Simulation`](crate::pair::Simulation) refuses a run that cannot fit its step
//! or memory budget up front, instead of failing after minutes or aborting on allocation.

use super::builder::{C_NAMES, K_NAMES};
use crate::contact::ContactModel;
use crate::error::{Error, IntegrationError, Result};
use crate::pair::{GearPair, PinionDrive};

/// Largest step, in units of `1 / rate`, that an explicit Runge-Kutta method of the crate
/// keeps stable on a decaying mode of rate `rate` \[1/s\]: the real-axis stability limits
/// are about 2.8 (RK4), 3.3 (DOPRI5) and 6.0 (DOP853); 6 bounds them all, so the step
/// count `span rate / 6` is a floor, never an over-estimate.
const STABLE_STEP: f64 = 6.0;

/// Pinion angles past `period * 2^32` \[rad\] resolve the mesh period to worse than about
/// one part in a million (`f64` spacing `2^-52 |theta|`): stiffness steps and contact
/// events would be located on noise.
pub(crate) const ANGLE_PERIODS: f64 = 4_294_967_296.0;

/// The default of each parameter a rate is made of, to blame the one that is furthest
/// (by ratio) from it.
fn distance(value: f64, default: f64) -> f64 {
    (value.abs() / default).ln().abs()
}

/// A decay or oscillation rate of the pair \[1/s\] and the parameter that makes it large.
struct Rate {
    rate: f64,
    name: &'static str,
    value: f64,
    what: &'static str,
}

/// The rate `num / den` (or its square root when `sqrt`), blamed on whichever of the two
/// parameters is further from its default.
fn rate_of(
    (num_name, num, num_default): (&'static str, f64, f64),
    (den_name, den, den_default): (&'static str, f64, f64),
    sqrt: bool,
    what: &'static str,
) -> Rate {
    let r = num / den;
    let (name, value) = if distance(num, num_default) >= distance(den, den_default) {
        (num_name, num)
    } else {
        (den_name, den)
    };
    Rate {
        rate: if sqrt { r.sqrt() } else { r },
        name,
        value,
        what,
    }
}

/// The fastest rate of the paper's pair \[1/s\]: bearing damping over the pinion mass,
/// `1.8e5 / 0.96`.
const PAPER_RATE: f64 = 1.875e5;

const MASS_NAMES: [&str; 2] = ["pinion_mass", "gear_mass"];
const MASS_DEFAULTS: [f64; 2] = [0.96, 2.88];

impl GearPair {
    /// The fastest rate of the supports and the gear's shaft damping \[1/s\], with the
    /// parameter that makes it large.
    fn fastest_rate(&self) -> Rate {
        let mut fastest = rate_of(
            ("shaft_damping", self.shaft_damping, 0.025),
            ("gear_inertia", self.inertia[1], 8.3602e-3),
            false,
            "C_s / J_g",
        );
        for j in 0..4 {
            let m = (MASS_NAMES[j % 2], self.mass[j % 2], MASS_DEFAULTS[j % 2]);
            let k = rate_of(
                (K_NAMES[j], self.bearing_stiffness[j], 6.56e7),
                m,
                true,
                "sqrt(bearing stiffness / mass)",
            );
            let c = rate_of(
                (C_NAMES[j], self.bearing_damping[j], 1.8e5),
                m,
                false,
                "bearing damping / mass",
            );
            for r in [k, c] {
                if r.rate > fastest.rate {
                    fastest = r;
                }
            }
        }
        let mesh = self.mesh_damping_rate();
        if mesh.rate > fastest.rate {
            fastest = mesh;
        }
        fastest
    }

    /// The decay rate of the mesh damping `C_m` on the relative motion along the line of
    /// action \[1/s\]: `C_m` times the sum of the inverse masses and of `R_b^2 / J` of each
    /// integrated rotation, blamed on `C_m` or on the mass or inertia of the largest term.
    fn mesh_damping_rate(&self) -> Rate {
        let c = match &self.contact {
            ContactModel::Dion(d) => d.damping(),
            ContactModel::Linear(l) => l.damping(),
            _ => 0.0,
        };
        let torque = matches!(self.drive, PinionDrive::Torque(_));
        let terms = [
            (
                "pinion_mass",
                self.mass[0],
                1.0 / self.mass[0],
                MASS_DEFAULTS[0],
            ),
            (
                "gear_mass",
                self.mass[1],
                1.0 / self.mass[1],
                MASS_DEFAULTS[1],
            ),
            (
                "gear_inertia",
                self.inertia[1],
                self.rgb * self.rgb / self.inertia[1],
                8.3602e-3,
            ),
            (
                "pinion_inertia",
                self.inertia[0],
                if torque {
                    self.rpb * self.rpb / self.inertia[0]
                } else {
                    0.0
                },
                4.3659e-4,
            ),
        ];
        let sum: f64 = terms.iter().map(|t| t.2).sum();
        let (name, value, _, default) = terms
            .into_iter()
            .fold(terms[0], |a, b| if b.2 > a.2 { b } else { a });
        let blame = rate_of(("damping", c, 67.0), (name, value, default), false, "");
        Rate {
            rate: c * sum,
            what: "mesh damping C_m (1/m_p + 1/m_g + R_b^2/J)",
            ..blame
        }
    }

    /// The largest pinion angle |theta_p| \[rad\] over `[t0, t1]` under a prescribed
    /// motion (an upper bound), `None` under an applied torque.
    pub(crate) fn angle_bound(&self, t0: f64, t1: f64) -> Option<f64> {
        let PinionDrive::Prescribed(m) = &self.drive else {
            return None;
        };
        let w = 2.0 * std::f64::consts::PI * m.excitation_frequency();
        let a = m.accel_amplitude();
        let t = t0.abs().max(t1.abs());
        let by_ripple = m.mean_speed().abs() * t + 2.0 * a / (w * w);
        let by_speed = (m.mean_speed().abs() + a / w) * t;
        Some(m.initial_angle().abs() + by_ripple.min(by_speed))
    }

    /// The fewest stop times a prescribed motion has in `[t0, t1]`: each jump angle is
    /// passed at least `L / period - 1` times on a piece of monotonic motion of length
    /// `L` \[rad\], and the angle travels at least the larger of its net change and, over
    /// each whole excitation cycle, `max(|Omega|, 2 B / pi)` per unit time (`B = A / w`:
    /// the mean of `|Omega - B cos|` is at least both), in at most `2 cycles + 1` pieces.
    fn stop_time_floor(&self, t0: f64, t1: f64) -> f64 {
        let PinionDrive::Prescribed(m) = &self.drive else {
            return 0.0;
        };
        let per_period = (self.jumps[0].len() + self.jumps[1].len()) as f64;
        let f = m.excitation_frequency();
        let b = m.accel_amplitude() / (2.0 * std::f64::consts::PI * f);
        let cycles = ((t1 - t0) * f).floor();
        let net = (m.angle(t1) - m.angle(t0)).abs();
        let travelled =
            net.max(cycles / f * m.mean_speed().abs().max(2.0 * b / std::f64::consts::PI));
        per_period * (travelled / self.period - (2.0 * cycles + 1.0)).max(0.0)
    }

    /// Refuses a prescribed motion whose ripple has more excitation cycles over the span
    /// than the run has steps: no step resolves the drive (it would be aliased), and the
    /// stop times, found one cycle at a time, would take as long as the cycles.
    fn check_excitation_cycles(&self, span: f64, max_steps: usize) -> Result<()> {
        let PinionDrive::Prescribed(m) = &self.drive else {
            return Ok(());
        };
        let f = m.excitation_frequency();
        let cycles = span * f;
        if m.accel_amplitude() != 0.0 && !(cycles <= max_steps as f64) {
            return Err(Error::invalid(
                "excitation_frequency",
                f,
                format!(
                    "gives {cycles:.3e} excitation cycles over the run, above max_steps = {max_steps}: no step resolves the drive"
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a run over `[t0, t1]` that needs more than `max_steps` steps, or whose
    /// pinion angle would not resolve the mesh period, before any step is taken.
    pub(crate) fn check_budget(
        &self,
        t0: f64,
        t1: f64,
        max_steps: usize,
        adaptive: bool,
    ) -> Result<()> {
        let span = t1 - t0;
        let budget = max_steps as f64;
        let stops = self.stop_time_floor(t0, t1);
        if stops > budget {
            // Each stop time ends a step: the budget cannot be met (the error of a run
            // that used its budget up, at its start).
            return Err(IntegrationError::TooManySteps { t: t0, max_steps }.into());
        }
        if let Some(angle) = self.angle_bound(t0, t1)
            && !(angle <= ANGLE_PERIODS * self.period)
        {
            return Err(Error::invalid(
                "t_end",
                t1,
                format!(
                    "the pinion angle reaches {:e} rad: beyond 2^32 mesh periods f64 cannot resolve the mesh",
                    angle
                ),
            ));
        }
        self.check_excitation_cycles(span, max_steps)?;
        let fastest = self.fastest_rate();
        let steps = span * fastest.rate / STABLE_STEP;
        if adaptive && steps > budget {
            // A pair whose rates are those of a real one (at most 100 times the paper's
            // fastest, 1.9e5 1/s) cannot run that long: the end time is to blame.
            let (name, value) = if fastest.rate <= 100.0 * PAPER_RATE {
                ("t_end", t1)
            } else {
                (fastest.name, fastest.value)
            };
            return Err(Error::invalid(
                name,
                value,
                format!(
                    "{} = {:.3e} 1/s needs at least {steps:.3e} explicit steps over the run, above max_steps = {max_steps}",
                    fastest.what, fastest.rate
                ),
            ));
        }
        Ok(())
    }
}
