//! One-sided amplitude spectra of uniformly sampled real signals.

use std::fmt;
use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};

use super::bands::Spectrum;
use super::window::Window;
use crate::error::{Error, Result};

/// Computes one-sided amplitude spectra, keeping the FFT plan, the window and the work
/// buffers for repeated use on signals of the same length.
///
/// Settings (infallible, chainable):
///
/// | setting | default | meaning |
/// |---|---|---|
/// | [`window`](Self::window) | [`Window::Hann`] | window applied before the transform |
/// | [`detrend`](Self::detrend) | `false` | subtract the arithmetic mean first |
///
/// # Definition
///
/// For samples `x[n]`, `n = 0..N`, taken at the sample rate `f_s`, with the window `w[n]`
/// and `S_1 = sum w[n]`, the transform is `X_k = sum_n (x[n] - m) w[n] exp(-2 pi i k n / N)`,
/// `m` the mean of `x` when detrending and 0 otherwise. Bin `k = 0..=floor(N/2)` lies at the
/// frequency `k f_s / N` and has the amplitude
///
/// ```text
/// a_k = c_k |X_k| / S_1,   c_k = 1 for k = 0 and, when N is even, for the Nyquist bin k = N/2,
///                          c_k = 2 otherwise,
/// ```
///
/// in the signal's own unit. So a sine `a sin(2 pi f t + phi)` with `f` on a bin reads `a`
/// (for any window, provided `f` is at least `K` bins from 0 and from Nyquist, `K` the
/// window's number of cosine terms, see [`Window`]); the DC bin reads the magnitude of the
/// window-weighted mean; a tone exactly at Nyquist, `a cos(pi n + phi)`, reads `a |cos phi|`
/// (the part that the samples can see) and is not doubled.
///
/// # Examples
///
/// ```
/// use geardyn::signal::{SpectrumAnalyzer, Window};
/// use std::f64::consts::PI;
///
/// # fn main() -> geardyn::Result<()> {
/// let fs = 2048.0;
/// let mut analyzer = SpectrumAnalyzer::new().window(Window::FlatTop).detrend(true);
/// for f in [100.0, 316.7] {
///     // 316.7 Hz falls between bins: the flat top still reads the amplitude within 0.1 %.
///     let x: Vec<f64> = (0..2048).map(|n| 1e-6 * (2.0 * PI * f * n as f64 / fs).cos()).collect();
///     let s = analyzer.analyze(&x, fs)?;
///     let peak = s.peaks(1, 0.0)?[0];
///     assert!((peak.amplitude - 1e-6).abs() < 1.5e-9);
///     assert!((peak.frequency - f).abs() < 0.5 * s.resolution());
/// }
/// # Ok(())
/// # }
/// ```
pub struct SpectrumAnalyzer {
    window: Window,
    detrend: bool,
    planner: RealFftPlanner<f64>,
    plan: Option<Arc<dyn RealToComplex<f64>>>,
    window_values: Vec<f64>,
    window_sum: f64,
    window_sum_sq: f64,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl fmt::Debug for SpectrumAnalyzer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SpectrumAnalyzer")
            .field("window", &self.window)
            .field("detrend", &self.detrend)
            .field("planned_len", &self.plan.as_ref().map(|p| p.len()))
            .finish_non_exhaustive()
    }
}

impl Default for SpectrumAnalyzer {
    fn default() -> Self {
        Self::new()
    }
}

impl SpectrumAnalyzer {
    /// An analyzer with the defaults listed in the type's docs (Hann window, no detrending).
    pub fn new() -> Self {
        SpectrumAnalyzer {
            window: Window::default(),
            detrend: false,
            planner: RealFftPlanner::new(),
            plan: None,
            window_values: Vec::new(),
            window_sum: 0.0,
            window_sum_sq: 0.0,
            input: Vec::new(),
            output: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// Sets the window (default [`Window::Hann`]).
    #[must_use]
    pub fn window(mut self, window: Window) -> Self {
        if window != self.window {
            self.window = window;
            self.plan = None;
        }
        self
    }

    /// Subtracts the signal's arithmetic mean before windowing (default `false`).
    ///
    /// Dynamic transmission errors and displacements carry a large static part; removing it
    /// keeps the window's leakage of the DC line out of the low-frequency bins.
    #[must_use]
    pub fn detrend(mut self, detrend: bool) -> Self {
        self.detrend = detrend;
        self
    }

    /// The window in use.
    pub fn current_window(&self) -> Window {
        self.window
    }

    /// Whether the mean is removed.
    pub fn is_detrending(&self) -> bool {
        self.detrend
    }

    /// Plans the transform and fills the window for signals of length `len`, unless that
    /// is already done.
    fn prepare(&mut self, len: usize) {
        if self.plan.as_ref().is_some_and(|p| p.len() == len) {
            return;
        }
        let plan = self.planner.plan_fft_forward(len);
        self.input = plan.make_input_vec();
        self.output = plan.make_output_vec();
        self.scratch = plan.make_scratch_vec();
        self.window_values.resize(len, 0.0);
        self.window.fill(&mut self.window_values);
        self.window_sum = self.window_values.iter().sum();
        self.window_sum_sq = self.window_values.iter().map(|w| w * w).sum();
        self.plan = Some(plan);
    }

    /// The one-sided amplitude spectrum of `signal`, sampled at `sample_rate` \[Hz\].
    ///
    /// The plan and buffers are kept, so analysing further signals of the same length
    /// allocates only the returned [`Spectrum`].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming
    /// - `sample_rate` if it is not positive and finite, or if the resolution
    ///   `sample_rate / N` is below the smallest normal `f64` (`f64::MIN_POSITIVE`; below
    ///   it the bin frequencies lose their precision and round to 0, as for
    ///   `sample_rate = 5e-324`);
    /// - `signal` (with its length as the value) if it has fewer than 2 samples;
    /// - `signal` (with the sample as the value) if a sample is NaN or infinite, or if the
    ///   samples are so large that the transform overflows.
    pub fn analyze(&mut self, signal: &[f64], sample_rate: f64) -> Result<Spectrum> {
        let resolution = checked_resolution(signal, sample_rate)?;
        let len = signal.len();
        self.prepare(len);
        let mean = if self.detrend {
            signal.iter().sum::<f64>() / len as f64
        } else {
            0.0
        };
        for ((dst, &x), &w) in self.input.iter_mut().zip(signal).zip(&self.window_values) {
            *dst = (x - mean) * w;
        }
        let plan = self.plan.as_ref().expect("planned above");
        plan.process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .expect("buffers are made by the plan, so their lengths match");

        let nyquist = len.is_multiple_of(2).then_some(len / 2);
        let amplitudes: Vec<f64> = self
            .output
            .iter()
            .enumerate()
            .map(|(k, z)| {
                let c = if k == 0 || Some(k) == nyquist {
                    1.0
                } else {
                    2.0
                };
                c * z.norm() / self.window_sum
            })
            .collect();
        if amplitudes.iter().any(|a| !a.is_finite()) {
            let max = signal.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            return Err(Error::invalid(
                "signal",
                max,
                "samples too large: the transform overflows",
            ));
        }
        // `k * (f_s / N)`, not `k * f_s / N`: the product `k * f_s` overflows for rates
        // near `f64::MAX`.
        let frequencies = (0..amplitudes.len())
            .map(|k| {
                if Some(k) == nyquist {
                    0.5 * sample_rate
                } else {
                    k as f64 * resolution
                }
            })
            .collect();
        Ok(Spectrum {
            frequencies,
            amplitudes,
            resolution,
            sample_rate,
            sample_count: len,
            window: self.window,
            detrended: self.detrend,
            noise_bandwidth: len as f64 * self.window_sum_sq / (self.window_sum * self.window_sum),
        })
    }
}

/// The resolution `sample_rate / N` of a spectrum of `signal`, after checking the rate, the
/// length and the samples (the errors of [`SpectrumAnalyzer::analyze`]).
fn checked_resolution(signal: &[f64], sample_rate: f64) -> Result<f64> {
    if !(sample_rate > 0.0 && sample_rate.is_finite()) {
        return Err(Error::invalid(
            "sample_rate",
            sample_rate,
            "expected a positive, finite sample rate [Hz]",
        ));
    }
    let len = signal.len();
    if len < 2 {
        return Err(Error::invalid(
            "signal",
            len,
            "a spectrum needs at least 2 samples",
        ));
    }
    // The bin frequencies are `k * resolution`, at most `sample_rate / 2`: finite for a
    // finite rate, but only meaningful for a normal resolution.
    let resolution = sample_rate / len as f64;
    if !(resolution >= f64::MIN_POSITIVE) {
        return Err(Error::invalid(
            "sample_rate",
            sample_rate,
            format!(
                "the resolution sample_rate / {len} = {resolution:e} Hz is below the \
                 smallest normal f64"
            ),
        ));
    }
    if let Some((i, &x)) = signal.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Error::invalid(
            "signal",
            x,
            format!("sample {i} is not finite"),
        ));
    }
    Ok(resolution)
}

/// One-shot form of [`SpectrumAnalyzer::analyze`]: the one-sided amplitude spectrum of
/// `signal` sampled at `sample_rate` \[Hz\] with `window`, the mean removed first if
/// `detrend`. Use a [`SpectrumAnalyzer`] to analyse many signals.
///
/// # Examples
///
/// ```
/// use geardyn::signal::{Window, amplitude_spectrum};
///
/// # fn main() -> geardyn::Result<()> {
/// let s = amplitude_spectrum(&[1.0, -1.0, 1.0, -1.0], 4.0, Window::Rectangular, false)?;
/// assert_eq!(s.frequencies(), &[0.0, 1.0, 2.0]);
/// assert!((s.amplitudes()[2] - 1.0).abs() < 1e-15); // Nyquist, not doubled
/// # Ok(())
/// # }
/// ```
///
/// # Errors
///
/// As [`SpectrumAnalyzer::analyze`].
pub fn amplitude_spectrum(
    signal: &[f64],
    sample_rate: f64,
    window: Window,
    detrend: bool,
) -> Result<Spectrum> {
    SpectrumAnalyzer::new()
        .window(window)
        .detrend(detrend)
        .analyze(signal, sample_rate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::Peak;
    use approx::assert_abs_diff_eq;
    use std::f64::consts::PI;

    fn tone(len: usize, fs: f64, f: f64, amplitude: f64, phase: f64) -> Vec<f64> {
        (0..len)
            .map(|n| amplitude * (2.0 * PI * f * n as f64 / fs + phase).sin())
            .collect()
    }

    #[test]
    fn analyzer_reuses_its_plan_and_follows_length_changes() {
        let mut an = SpectrumAnalyzer::new().window(Window::Rectangular);
        let a = an.analyze(&tone(64, 64.0, 5.0, 1.0, 0.0), 64.0).unwrap();
        let b = an.analyze(&tone(100, 100.0, 7.0, 2.0, 0.3), 100.0).unwrap();
        let c = an.analyze(&tone(64, 64.0, 5.0, 1.0, 0.0), 64.0).unwrap();
        assert_eq!(a, c);
        assert_eq!(b.len(), 51);
        assert_abs_diff_eq!(b.amplitudes()[7], 2.0, epsilon = 1e-12);
    }

    #[test]
    fn off_bin_tone_frequency_is_interpolated() {
        let fs = 1000.0;
        let f = 100.3;
        let s = amplitude_spectrum(&tone(1000, fs, f, 1.0, 0.2), fs, Window::Hann, false).unwrap();
        let p = s.peaks(1, 0.0).unwrap()[0];
        assert_eq!(p.bin, 100);
        assert_abs_diff_eq!(p.frequency, f, epsilon = 0.05);
    }

    #[test]
    fn peaks_respect_separation_and_count() {
        let fs = 1000.0;
        let x: Vec<f64> = tone(1000, fs, 100.0, 1.0, 0.0)
            .iter()
            .zip(tone(1000, fs, 103.0, 0.8, 0.0))
            .zip(tone(1000, fs, 300.0, 0.5, 0.0))
            .map(|((a, b), c)| a + b + c)
            .collect();
        let s = amplitude_spectrum(&x, fs, Window::Hann, false).unwrap();
        let all = s.peaks(10, 0.0).unwrap();
        assert_eq!(all.len(), 3);
        let sep = s.peaks(10, 5.0).unwrap();
        assert_eq!(sep.len(), 2);
        assert_abs_diff_eq!(sep[0].frequency, 100.0, epsilon = 1e-9);
        assert_abs_diff_eq!(sep[1].frequency, 300.0, epsilon = 1e-9);
        assert_eq!(s.peaks(0, 0.0).unwrap().len(), 0);
    }

    #[test]
    fn analyzer_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<SpectrumAnalyzer>();
        check::<Spectrum>();
        check::<Peak>();
    }
}
