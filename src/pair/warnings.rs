//! Readable warnings about parameters that compute but are physically doubtful.
//!
//! The policy (see `docs/limits.md`): a value outside any meaning, or one the arithmetic
//! cannot carry, is a hard error of the builder or the run; a value that is possible but
//! far from any real gear pair is a [`Warning`], which the user may read or ignore.

use std::f64::consts::PI;
use std::fmt;

use crate::contact::ContactModel;
use crate::error::Value;
use crate::pair::{GearPair, PinionDrive, Simulation};
use crate::stiffness::StiffnessModel;

/// Density of steel \[kg/m^3\], for the blank estimates of the warnings.
const STEEL_DENSITY: f64 = 7850.0;

/// A physically doubtful parameter: its name (as the builder's errors name it), its value
/// and what is doubtful about it.
///
/// # Examples
/// ```
/// use geardyn::GearPair;
/// assert!(GearPair::table1().warnings().is_empty());
/// let heavy = GearPair::builder().inertia(1.0, 8.3602e-3).build()?;
/// let w = &heavy.warnings()[0];
/// assert_eq!(w.parameter, "pinion_inertia");
/// assert!(w.to_string().contains("solid disc"), "{w}");
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Warning {
    /// The parameter's name.
    pub parameter: &'static str,
    /// Its value.
    pub value: f64,
    /// What is doubtful, with the figure it was compared with.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` = {}: {}",
            self.parameter,
            Value::from(self.value),
            self.message
        )
    }
}

/// Pushes a warning if `ratio` is outside `[low, high]`.
fn outside(
    out: &mut Vec<Warning>,
    (parameter, value): (&'static str, f64),
    ratio: f64,
    (low, high): (f64, f64),
    message: impl FnOnce() -> String,
) {
    if !(ratio >= low && ratio <= high) {
        out.push(Warning {
            parameter,
            value,
            message: message(),
        });
    }
}

impl GearPair {
    /// Warnings about parameters that build and run but are far from any real gear pair
    /// (thresholds in `docs/limits.md`):
    ///
    /// - an inertia outside 0.1 to 10 times that of a solid disc of the gear's mass and
    ///   pitch diameter, `m r_p^2 / 2`;
    /// - a mass whose steel disc of the pitch diameter would be thinner than one module or
    ///   wider than 500 modules (the face width it implies);
    /// - a bearing stiffness outside 1e4 to 1e12 N/m;
    /// - a rectangular stiffness with `k_single > k_double`, or a Dion exponent outside 1
    ///   to 3/2;
    /// - a pitch-line speed above 200 m/s, an excitation frequency outside 0.01 Hz to
    ///   100 kHz, or an initial pinion angle beyond 1000 rad (prescribed motion).
    ///
    /// An empty list for the paper's Table 1 pair.
    pub fn warnings(&self) -> Vec<Warning> {
        let mut out = Vec::new();
        let g = &self.geometry;
        let radii = [g.pinion_pitch_radius(), g.gear_pitch_radius()];
        let names = [
            ("pinion_inertia", "pinion_mass"),
            ("gear_inertia", "gear_mass"),
        ];
        for i in 0..2 {
            let (j, m, r) = (self.inertia[i], self.mass[i], radii[i]);
            let disc = 0.5 * m * r * r;
            outside(&mut out, (names[i].0, j), j / disc, (0.1, 10.0), || {
                format!(
                    "{:.3}x the inertia of a solid disc of the mass and pitch diameter ({} kg m^2)",
                    j / disc,
                    Value::from(disc)
                )
            });
            let width = m / (STEEL_DENSITY * PI * r * r);
            outside(
                &mut out,
                (names[i].1, m),
                width / g.module(),
                (1.0, 500.0),
                || {
                    format!(
                        "a steel disc of the pitch diameter would be {} m wide ({:.3} modules)",
                        Value::from(width),
                        width / g.module()
                    )
                },
            );
        }
        for (j, &k) in self.bearing_stiffness.iter().enumerate() {
            outside(&mut out, (BEARING[j], k), k, (1e4, 1e12), || {
                "outside 1e4 to 1e12 N/m, the range of real bearings and shafts".into()
            });
        }
        self.mesh_warnings(&mut out);
        if let PinionDrive::Prescribed(m) = &self.drive {
            let v = m.mean_speed().abs() * radii[0];
            outside(
                &mut out,
                ("mean_speed", m.mean_speed()),
                v,
                (0.0, 200.0),
                || {
                    format!(
                        "a pitch-line speed of {} m/s, above 200 m/s",
                        Value::from(v)
                    )
                },
            );
            let f = m.excitation_frequency();
            outside(
                &mut out,
                ("excitation_frequency", f),
                f,
                (0.01, 1e5),
                || "outside 0.01 Hz to 100 kHz".into(),
            );
            let a = m.initial_angle();
            outside(&mut out, ("initial_angle", a), a.abs(), (0.0, 1e3), || {
                "beyond 1000 rad: the angle loses digits of the mesh period".into()
            });
        }
        out
    }
}

impl GearPair {
    /// The mesh's warnings: a single-pair stiffness above the double-pair one (one tooth
    /// pair carrying the load stiffer than two), and a Dion exponent outside the physical
    /// range 1 (line contact, linear) to 3/2 (Hertzian point contact).
    fn mesh_warnings(&self, out: &mut Vec<Warning>) {
        if let StiffnessModel::Rectangular(r) = self.stiffness() {
            let (single, double) = (r.k_single(), r.k_double());
            outside(
                out,
                ("k_single", single),
                single / double,
                (0.0, 1.0),
                || {
                    format!(
                        "above k_double = {} N/m: one tooth pair in contact would be stiffer than two",
                        Value::from(double)
                    )
                },
            );
        }
        if let ContactModel::Dion(d) = self.contact() {
            let e = d.exponent();
            outside(out, ("exponent", e), e, (1.0, 1.5), || {
                "outside 1 to 3/2, the range of the contact-type exponent (linear to Hertzian point contact)".into()
            });
        }
    }
}

const BEARING: [&str; 4] = [
    "bearing_stiffness.pinion_x",
    "bearing_stiffness.gear_x",
    "bearing_stiffness.pinion_y",
    "bearing_stiffness.gear_y",
];

impl Simulation {
    /// Warnings about settings that run but are probably not meant: an output grid with
    /// only the `t = 0` sample (`(t_end - t_start) sample_rate < 1`), or a relative
    /// tolerance below 1e-13 (near the rounding of the state).
    ///
    /// # Examples
    /// ```
    /// use geardyn::Simulation;
    /// assert!(Simulation::new(0.1).warnings().is_empty());
    /// assert_eq!(Simulation::new(1e-5).warnings()[0].parameter, "sample_rate");
    /// ```
    pub fn warnings(&self) -> Vec<Warning> {
        let mut out = Vec::new();
        let samples = (self.get_t_end() - self.get_t_start()) * self.get_sample_rate();
        outside(
            &mut out,
            ("sample_rate", self.get_sample_rate()),
            samples,
            (1.0, f64::INFINITY),
            || format!("{samples:.3} sample intervals over the run: only the t = 0 sample"),
        );
        let rtol = self.get_solver().get_rtol();
        outside(&mut out, ("rtol", rtol), rtol, (1e-13, 1.0), || {
            "below 1e-13: near the rounding of the state, steps may fail".into()
        });
        out
    }
}
