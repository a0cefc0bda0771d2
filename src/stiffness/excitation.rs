//! Static transmission-error excitation `e_f(theta)`: the unloaded separation that each
//! flank's contact must close before it carries load (tooth modifications, errors).

use crate::error::{Error, Result};
use crate::geometry::{Flank, GearGeometry};
use crate::numerics::PeriodicTable;

/// Largest static transmission error accepted \[m\].
const MAX_TE: f64 = 1e-3;

fn te_problem(v: f64) -> Option<&'static str> {
    if !(v.abs() <= MAX_TE) {
        Some("expected a finite transmission error of at most 1e-3 m in magnitude")
    } else {
        None
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Curve {
    Table(PeriodicTable),
    /// `(k z_p, a_k, phi_k)` per harmonic.
    Harmonics(Vec<(f64, f64, f64)>),
}

impl Curve {
    fn value_and_slope(&self, theta: f64) -> (f64, f64) {
        match self {
            Curve::Table(t) => (t.eval(theta), t.slope(theta)),
            Curve::Harmonics(h) => h.iter().fold((0.0, 0.0), |(v, s), &(w, a, p)| {
                let (sn, cs) = (w * theta + p).sin_cos();
                (v + a * cs, s - a * w * sn)
            }),
        }
    }
}

/// A static transmission-error excitation per flank, over the flank's own phase angle
/// `theta_f` (drive `theta_p`, coast `phi_c - theta_p`): the flank's gap enters its contact
/// law as `delta_f - e_f(theta_f)` on the drive flank and `delta_c + e_c(theta_c)` on the
/// coast flank, i.e. a positive `e_f` is a separation the flank must close before it
/// carries load (tip relief, profile errors). Its rate `de_f/dt` enters the gap rate.
///
/// # Examples
///
/// Two mesh harmonics, the same on both flanks:
///
/// ```
/// use geardyn::{Flank, GearGeometry, StaticTransmissionError};
///
/// let g = GearGeometry::table1();
/// let te = StaticTransmissionError::harmonics(&g, &[1e-6, 0.3e-6], &[0.0, 0.0])?;
/// assert!((te.value(Flank::Drive, 0.0) - 1.3e-6).abs() < 1e-18);
/// assert!((te.value(Flank::Coast, g.coast_phase()) - 1.3e-6).abs() < 1e-18);
/// # Ok::<(), geardyn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StaticTransmissionError {
    drive: Curve,
    coast: Curve,
    coast_phase: f64,
}

impl StaticTransmissionError {
    /// A table of `values` \[m\] at the flank phase angles `angles` \[rad\] over one mesh
    /// cycle `[0, theta_m]` (as [`TabulatedStiffness::new`](crate::TabulatedStiffness::new)),
    /// for both flanks.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidTable`] (named `transmission_error`) for a table that does not cover
    /// one cycle, is not increasing, or has a value above `1e-3 m` in magnitude.
    pub fn from_table(geometry: &GearGeometry, angles: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        let t = PeriodicTable::new(
            "transmission_error",
            geometry.mesh_angle(),
            angles,
            values,
            te_problem,
        )?;
        Ok(StaticTransmissionError {
            drive: Curve::Table(t.clone()),
            coast: Curve::Table(t),
            coast_phase: geometry.coast_phase(),
        })
    }

    /// Per-flank tables `[drive, coast]`, each as in [`StaticTransmissionError::from_table`].
    ///
    /// # Errors
    ///
    /// As [`StaticTransmissionError::from_table`].
    pub fn from_tables(
        geometry: &GearGeometry,
        drive: (Vec<f64>, Vec<f64>),
        coast: (Vec<f64>, Vec<f64>),
    ) -> Result<Self> {
        let tm = geometry.mesh_angle();
        Ok(StaticTransmissionError {
            drive: Curve::Table(PeriodicTable::new(
                "transmission_error",
                tm,
                drive.0,
                drive.1,
                te_problem,
            )?),
            coast: Curve::Table(PeriodicTable::new(
                "transmission_error",
                tm,
                coast.0,
                coast.1,
                te_problem,
            )?),
            coast_phase: geometry.coast_phase(),
        })
    }

    /// A sum of mesh harmonics `e(theta_f) = sum_k a_k cos(k z_p theta_f + phi_k)` (`k = 1,
    /// 2, ...`), amplitudes \[m\] and phases \[rad\], for both flanks.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] named `harmonics` when the lengths differ, a phase is
    /// not finite, or the amplitudes add up to more than `1e-3 m`.
    pub fn harmonics(geometry: &GearGeometry, amplitudes: &[f64], phases: &[f64]) -> Result<Self> {
        let total: f64 = amplitudes.iter().map(|a| a.abs()).sum();
        if amplitudes.len() != phases.len()
            || !phases.iter().all(|p| p.is_finite())
            || te_problem(total).is_some()
        {
            return Err(Error::invalid(
                "harmonics",
                total,
                "expected as many finite phases as amplitudes, amplitudes adding up to at most 1e-3 m",
            ));
        }
        let z = f64::from(geometry.pinion_teeth());
        let h: Vec<(f64, f64, f64)> = amplitudes
            .iter()
            .zip(phases)
            .enumerate()
            .map(|(k, (&a, &p))| ((k + 1) as f64 * z, a, p))
            .collect();
        Ok(StaticTransmissionError {
            drive: Curve::Harmonics(h.clone()),
            coast: Curve::Harmonics(h),
            coast_phase: geometry.coast_phase(),
        })
    }

    /// `e_f` \[m\] of `flank` at the pinion angle `pinion_angle` \[rad\].
    pub fn value(&self, flank: Flank, pinion_angle: f64) -> f64 {
        self.value_and_slope(flank, pinion_angle).0
    }

    /// `(e_f, de_f / d theta_p)` \[m, m/rad\] of `flank` at the pinion angle.
    #[inline]
    pub fn value_and_slope(&self, flank: Flank, pinion_angle: f64) -> (f64, f64) {
        match flank {
            Flank::Drive => self.drive.value_and_slope(pinion_angle),
            Flank::Coast => {
                let (v, s) = self.coast.value_and_slope(self.coast_phase - pinion_angle);
                (v, -s)
            }
        }
    }

    /// The gaps and gap rates the contact law sees: `delta_f - s_f e_f` and
    /// `d delta_f/dt - s_f de_f/dt` with the flank sign `s_f` (+1 drive, -1 coast).
    #[inline]
    pub(crate) fn adjust(
        &self,
        pinion_angle: f64,
        pinion_speed: f64,
        gap: [f64; 2],
        rate: [f64; 2],
    ) -> ([f64; 2], [f64; 2]) {
        let mut g = gap;
        let mut r = rate;
        for flank in Flank::BOTH {
            let (e, de) = self.value_and_slope(flank, pinion_angle);
            let i = flank.index();
            g[i] -= flank.sign() * e;
            r[i] -= flank.sign() * de * pinion_speed;
        }
        (g, r)
    }
}
