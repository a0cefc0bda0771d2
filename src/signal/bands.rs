//! The result of a spectrum analysis: amplitudes per bin, band amplitudes and energies,
//! peaks.

use super::window::Window;
use crate::error::{Error, Result};

/// Relative amplitude below which [`Spectrum::peaks`] takes a local maximum for rounding
/// noise: far below any physical content (240 dB under the largest line), far above the
/// transform's rounding errors (about `1e-16` relative).
const PEAK_FLOOR: f64 = 1e-12;

/// Bins closer than this fraction of the resolution to a band edge count as inside the band.
const BAND_EDGE_SLACK: f64 = 1e-9;

/// A local maximum of a [`Spectrum`], from [`Spectrum::peaks`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Peak {
    /// Index of the bin holding the maximum.
    pub bin: usize,
    /// Frequency \[Hz\], refined by interpolating a parabola through the logarithms of the
    /// amplitudes of the bin and its two neighbours (exact for a Gaussian peak shape, and
    /// within a few hundredths of a bin for a tone under the Hann window); the bin's own
    /// frequency at the ends of the axis.
    pub frequency: f64,
    /// Amplitude of the bin [signal unit], not interpolated (use [`Window::FlatTop`] to read
    /// tones between bins accurately).
    pub amplitude: f64,
}

/// A one-sided amplitude spectrum, from [`SpectrumAnalyzer::analyze`](super::SpectrumAnalyzer::analyze).
///
/// Besides the amplitudes `a_k` (see [`SpectrumAnalyzer`](super::SpectrumAnalyzer) for their definition), it gives
/// each bin the mean-square power
///
/// ```text
/// P_k = a_k^2 / (c_k B),   B = N sum(w^2) / sum(w)^2  (the noise bandwidth [bins]),
/// ```
///
/// with `c_k = 2` for the interior bins and 1 for DC and Nyquist. `P_k = |X_k|^2 c_k /
/// (N sum(w^2))` is the usual periodogram normalisation: for a rectangular window
/// `sum_k P_k` over the whole axis is the signal's mean square (Parseval), so its variance
/// when detrended; for any window `sum_k P_k = sum_n (x[n] w[n])^2 / sum_n w[n]^2`, the
/// window-weighted mean square, which the spreading of a tone over its main lobe does not
/// change. See [`band_energy`](Self::band_energy) and [`band_amplitude`](Self::band_amplitude).
///
/// # Examples
///
/// ```
/// use geardyn::signal::{Window, amplitude_spectrum};
/// use std::f64::consts::PI;
///
/// # fn main() -> geardyn::Result<()> {
/// // Two tones, 0.3 at 40 Hz and 0.4 at 90 Hz, one second at 512 Hz.
/// let x: Vec<f64> = (0..512)
///     .map(|n| {
///         let t = n as f64 / 512.0;
///         0.3 * (2.0 * PI * 40.0 * t).sin() + 0.4 * (2.0 * PI * 90.0 * t).sin()
///     })
///     .collect();
/// let s = amplitude_spectrum(&x, 512.0, Window::Hann, true)?;
/// // The band around both tones holds the power of both: sqrt(0.3^2 + 0.4^2) = 0.5.
/// assert!((s.band_amplitude(30.0, 100.0)? - 0.5).abs() < 1e-12);
/// assert!((s.band_energy(30.0, 100.0)? - 0.125).abs() < 1e-12);
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    pub(super) frequencies: Vec<f64>,
    pub(super) amplitudes: Vec<f64>,
    pub(super) resolution: f64,
    pub(super) sample_rate: f64,
    pub(super) sample_count: usize,
    pub(super) window: Window,
    pub(super) detrended: bool,
    pub(super) noise_bandwidth: f64,
}

impl Spectrum {
    /// Bin frequencies `k f_s / N` \[Hz\], from 0 up to Nyquist (`f_s / 2`, included for an
    /// even number of samples).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// Bin amplitudes [signal unit], as defined in [`SpectrumAnalyzer`](super::SpectrumAnalyzer).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }

    /// Frequency resolution (bin spacing) `f_s / N` \[Hz\].
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The sample rate of the analysed signal \[Hz\].
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate
    }

    /// Number of samples of the analysed signal.
    pub fn sample_count(&self) -> usize {
        self.sample_count
    }

    /// Number of bins, `floor(N / 2) + 1`.
    pub fn len(&self) -> usize {
        self.amplitudes.len()
    }

    /// Always `false`: a spectrum has at least two bins.
    pub fn is_empty(&self) -> bool {
        self.amplitudes.is_empty()
    }

    /// The window that was applied.
    pub fn window(&self) -> Window {
        self.window
    }

    /// Whether the mean was removed before the transform.
    pub fn is_detrended(&self) -> bool {
        self.detrended
    }

    /// Equivalent noise bandwidth `B = N sum(w^2) / sum(w)^2` of the window as applied
    /// \[bins\] (1 for the rectangular window, 1.5 for Hann).
    pub fn noise_bandwidth(&self) -> f64 {
        self.noise_bandwidth
    }

    /// Mean-square power `P_k` of bin `k` [signal unit^2] (see the type's docs).
    fn power(&self, k: usize) -> f64 {
        let edge = k == 0 || (self.sample_count.is_multiple_of(2) && k == self.sample_count / 2);
        let c = if edge { 1.0 } else { 2.0 };
        self.amplitudes[k] * self.amplitudes[k] / (c * self.noise_bandwidth)
    }

    /// The bins whose frequency lies in `[f_lo, f_hi]`.
    fn band(&self, f_lo: f64, f_hi: f64) -> Result<std::ops::Range<usize>> {
        if !f_lo.is_finite() {
            return Err(Error::invalid(
                "f_lo",
                f_lo,
                "expected a finite frequency [Hz]",
            ));
        }
        if !f_hi.is_finite() {
            return Err(Error::invalid(
                "f_hi",
                f_hi,
                "expected a finite frequency [Hz]",
            ));
        }
        if f_lo >= f_hi {
            return Err(Error::invalid(
                "f_lo",
                f_lo,
                format!(
                    "expected less than f_hi = {} [Hz]",
                    crate::error::Value::from(f_hi)
                ),
            ));
        }
        // Bins within a rounding error of an edge belong to the band, so that edges
        // computed as multiples of the resolution catch their bins.
        let slack = BAND_EDGE_SLACK * self.resolution;
        let start = self.frequencies.partition_point(|&f| f < f_lo - slack);
        let end = self.frequencies.partition_point(|&f| f <= f_hi + slack);
        Ok(start..end.max(start))
    }

    /// Mean-square power of the signal in the band `f_lo <= f <= f_hi` [signal unit^2]:
    /// `sum_k P_k` over the bins in the band (see the type's docs for `P_k`). Both edges are
    /// included, with a slack of `1e-9` bins for rounding, so `band_energy(0.0, f_s / 2.0)`
    /// covers the whole axis.
    ///
    /// Over the whole axis it is the signal's mean square for a rectangular window
    /// (Parseval), and its variance when the spectrum was detrended. For other windows the
    /// noise-bandwidth factor `1 / B` in `P_k` makes the sum the window-weighted mean
    /// square, so a tone of amplitude `a` whose main lobe lies in the band contributes
    /// `a^2 / 2` whatever the window, and a stationary signal its mean square on average.
    /// A band narrower than a window's main lobe catches only part of a tone.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `f_lo` or `f_hi` if one is not finite, or `f_lo`
    /// if `f_lo >= f_hi`; `signal` if the power overflows (amplitudes above about 1e154).
    /// A band without bins is not an error: its energy is 0.
    pub fn band_energy(&self, f_lo: f64, f_hi: f64) -> Result<f64> {
        let energy: f64 = self.band(f_lo, f_hi)?.map(|k| self.power(k)).sum();
        if !energy.is_finite() {
            return Err(Error::invalid(
                "signal",
                energy,
                "the band's power overflows: amplitudes above about 1e154 cannot be squared",
            ));
        }
        Ok(energy)
    }

    /// RMS-summed amplitude in the band `f_lo <= f <= f_hi` [signal unit]:
    /// `sqrt(2 band_energy(f_lo, f_hi))`, the amplitude of the single sine that carries the
    /// band's power.
    ///
    /// When the band holds neither the DC nor the Nyquist bin this is
    /// `sqrt(sum_k a_k^2 / B)`: the plain root-sum-square of the bin amplitudes corrected by
    /// the window's noise bandwidth `B` \[bins\] (a windowed tone spreads over its main lobe,
    /// with `sum a_k^2 = B a^2`). So a tone of amplitude `a` whose main lobe lies in the band
    /// reads `a`, several tones `sqrt(sum a_i^2)`, for every window. (A constant `c`, in the
    /// DC bin, reads `sqrt(2) |c|` under this definition.)
    ///
    /// # Errors
    ///
    /// As [`band_energy`](Self::band_energy).
    pub fn band_amplitude(&self, f_lo: f64, f_hi: f64) -> Result<f64> {
        // `sqrt(2 E)` as `sqrt(E) sqrt(2)`: `2 E` overflows for a finite energy above
        // `f64::MAX / 2`.
        Ok(self.band_energy(f_lo, f_hi)?.sqrt() * std::f64::consts::SQRT_2)
    }

    /// Index of the bin nearest to `frequency` \[Hz\].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `frequency` if it is not finite or lies outside
    /// `[0, f_s / 2]`.
    pub fn nearest_bin(&self, frequency: f64) -> Result<usize> {
        let nyquist = self.sample_rate / 2.0;
        if !(frequency >= 0.0 && frequency <= nyquist) {
            return Err(Error::invalid(
                "frequency",
                frequency,
                format!(
                    "expected a frequency in [0, {}] [Hz]",
                    crate::error::Value::from(nyquist)
                ),
            ));
        }
        let k = (frequency / self.resolution).round() as usize;
        Ok(k.min(self.len() - 1))
    }

    /// Amplitude of the bin nearest to `frequency` [signal unit].
    ///
    /// # Errors
    ///
    /// As [`nearest_bin`](Self::nearest_bin).
    pub fn amplitude_at(&self, frequency: f64) -> Result<f64> {
        Ok(self.amplitudes[self.nearest_bin(frequency)?])
    }

    /// The `count` largest local maxima, largest first, each at least
    /// `min_separation` \[Hz\] from every larger one that was kept.
    ///
    /// A bin is a local maximum when its amplitude is larger than its left neighbour's and
    /// not smaller than its right neighbour's (so a flat top of two equal bins counts
    /// once); the first and the last bin compare with their one neighbour. Maxima below
    /// `1e-12` times the largest amplitude (`PEAK_FLOOR`) are the transform's rounding noise
    /// and are not reported, so an all-zero spectrum has no peaks.
    /// Equal amplitudes keep the lower frequency first. Fewer than `count` peaks come back
    /// when the spectrum has fewer.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `min_separation` if it is negative or not finite.
    pub fn peaks(&self, count: usize, min_separation: f64) -> Result<Vec<Peak>> {
        if !(min_separation >= 0.0 && min_separation.is_finite()) {
            return Err(Error::invalid(
                "min_separation",
                min_separation,
                "expected a non-negative, finite separation [Hz]",
            ));
        }
        let a = &self.amplitudes;
        let last = a.len() - 1;
        let floor = PEAK_FLOOR * a.iter().fold(0.0_f64, |m, &x| m.max(x));
        let mut candidates: Vec<Peak> = (0..=last)
            .filter(|&k| {
                a[k] > floor && (k == 0 || a[k] > a[k - 1]) && (k == last || a[k] >= a[k + 1])
            })
            .map(|k| Peak {
                bin: k,
                frequency: self.interpolated_frequency(k),
                amplitude: a[k],
            })
            .collect();
        candidates.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
        let mut kept: Vec<Peak> = Vec::with_capacity(count.min(candidates.len()));
        for c in candidates {
            if kept.len() == count {
                break;
            }
            if kept
                .iter()
                .all(|p| (p.frequency - c.frequency).abs() >= min_separation)
            {
                kept.push(c);
            }
        }
        Ok(kept)
    }

    /// Frequency of the vertex of the parabola through the log-amplitudes of bins
    /// `k - 1, k, k + 1` \[Hz\]; a plain parabola through the amplitudes when a neighbour is
    /// negligible (a bin-centred tone under the rectangular window).
    fn interpolated_frequency(&self, k: usize) -> f64 {
        let a = &self.amplitudes;
        if k == 0 || k + 1 >= a.len() {
            return k as f64 * self.resolution;
        }
        let (l, c, r) = (a[k - 1], a[k], a[k + 1]);
        let (l, c, r) = if l.min(r) > 1e-9 * c {
            (l.ln(), c.ln(), r.ln())
        } else {
            (l, c, r)
        };
        let curvature = l - 2.0 * c + r;
        let offset = if curvature < 0.0 {
            (0.5 * (l - r) / curvature).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        (k as f64 + offset) * self.resolution
    }
}
