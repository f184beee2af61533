//! One-sided amplitude and phase spectra of uniformly sampled signals, and their peaks.
//!
//! # What the numbers mean
//!
//! The samples `x[0], x[1], …` are taken at `t = 0, dt, 2 dt, …` (time relative to the
//! first sample given). [`spectrum`] drops the start-up transient (`skip` seconds), removes
//! the mean and the least-squares linear trend, applies a window (Hann by default; all
//! windows are the symmetric forms), zero-pads to a power of two times `pad_factor`, and
//! takes a real FFT. Amplitudes are scaled by the window's coherent gain, so a sinusoid of
//! amplitude `A` reads `A` at its bin (up to the window's scalloping loss between bins).
//!
//! A sinusoid is written `A cos(2π f t + φ)`; its **phase** `φ` is at `t = 0`, the time of
//! the first sample given (not of the first sample kept after `skip`). At a bin frequency
//! the spectrum's phase is that of a cosine exactly at the bin. [`peaks`] measures
//! amplitude and phase of each peak by evaluating the windowed discrete-time Fourier
//! transform at the interpolated frequency itself, which removes both the scalloping loss
//! and the phase ramp `2π δ c / N` that a frequency offset `δ` bins from a bin causes (with
//! `c` the window's centre). A residual frequency error `Δf` still turns into a phase error
//! of about `2π Δf T_c`, with `T_c` the time from `t = 0` to the centre of the analysed
//! record: the phase at the origin is only as good as the frequency.
//!
//! Peak location: local maxima of the zero-padded amplitude spectrum above a threshold
//! relative to the largest, kept greedily from the largest down with a minimum separation;
//! each is located between bins by a parabola through the logarithms of the three
//! amplitudes around it (exact for a Gaussian lobe, and close for the Hann lobe once
//! zero-padded), then polished by the same parabola through the transform evaluated
//! directly at a tenth and a fiftieth of a bin around the estimate.

mod peaks;
#[cfg(test)]
mod tests;

pub use peaks::{Peak, PeakOptions, peak_near, peaks};

use std::f64::consts::PI;
use std::fmt;

use realfft::RealFftPlanner;

/// A tapering window applied before the transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// Hann (raised cosine): low leakage, main lobe ±2 bins. The default.
    #[default]
    Hann,
    /// Hamming: lower first side lobe than Hann, slower side-lobe decay.
    Hamming,
    /// No taper: the narrowest main lobe, high leakage.
    Rectangular,
}

impl Window {
    /// The symmetric window of length `n` (symmetric about `(n - 1) / 2`).
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        if n < 2 {
            return vec![1.0; n];
        }
        let m = (n - 1) as f64;
        (0..n)
            .map(|i| {
                let c = (2.0 * PI * i as f64 / m).cos();
                match self {
                    Window::Hann => 0.5 - 0.5 * c,
                    Window::Hamming => 0.54 - 0.46 * c,
                    Window::Rectangular => 1.0,
                }
            })
            .collect()
    }

    /// The lower-case name (`hann`, `hamming`, `rectangular`).
    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Hamming => "hamming",
            Window::Rectangular => "rectangular",
        }
    }
}

impl std::str::FromStr for Window {
    type Err = crate::choice::UnknownChoice;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "hann" | "hanning" => Ok(Window::Hann),
            "hamming" => Ok(Window::Hamming),
            "rectangular" | "rect" | "none" => Ok(Window::Rectangular),
            other => Err(crate::choice::UnknownChoice {
                what: "window",
                given: other.into(),
                expected: "hann, hamming or rectangular",
            }),
        }
    }
}

/// How to compute a spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumOptions {
    /// The window.
    pub window: Window,
    /// The transform length is the next power of two at or above the number of samples
    /// kept, times this factor (rounded up to a power of two; at least 1).
    pub pad_factor: usize,
    /// Seconds of start-up transient to discard from the beginning.
    pub skip: f64,
    /// Remove the mean and the least-squares linear trend (otherwise the samples are used
    /// as they are).
    pub detrend: bool,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            window: Window::Hann,
            pad_factor: 4,
            skip: 0.0,
            detrend: true,
        }
    }
}

/// Why a spectrum could not be computed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpectrumError(pub String);

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SpectrumError {}

/// A one-sided spectrum on the zero-padded frequency grid `k / (n_fft dt)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequencies (Hz), from 0 to the Nyquist frequency.
    pub freqs: Vec<f64>,
    /// Amplitudes (units of the signal), corrected for the window's coherent gain.
    pub amps: Vec<f64>,
    /// Phases (rad, in (-π, π]) of a cosine at each bin, referred to `t = 0`.
    pub phases: Vec<f64>,
    /// Sample interval (s).
    pub dt: f64,
    /// Number of samples analysed (after `skip`).
    pub n_samples: usize,
    /// Transform length (with zero-padding).
    pub n_fft: usize,
    /// Time of the first analysed sample (s): the skipped span.
    pub t_start: f64,
    /// The window used.
    pub window: Window,
    /// Detrended, windowed samples (kept for evaluating the transform between bins).
    windowed: Vec<f64>,
    /// Sum of the window coefficients (the coherent gain times `n_samples`).
    window_sum: f64,
}

impl Spectrum {
    /// The frequency resolution of the record, `1 / (n_samples dt)` (Hz): one "bin" in
    /// the sense of accuracy statements (the padded grid is finer).
    pub fn resolution_hz(&self) -> f64 {
        1.0 / (self.n_samples as f64 * self.dt)
    }

    /// Spacing of the zero-padded frequency grid (Hz).
    pub fn grid_hz(&self) -> f64 {
        1.0 / (self.n_fft as f64 * self.dt)
    }

    /// The windowed discrete-time Fourier transform at frequency `f` (Hz), scaled so that a
    /// cosine `A cos(2π f t + φ)` gives `(amplitude, phase) = (A, φ)` with `φ` referred to
    /// `t = 0`.
    pub fn at_frequency(&self, f: f64) -> (f64, f64) {
        let (re, im) = self.transform(f);
        let amp = 2.0 * re.hypot(im) / self.window_sum;
        let phase = wrap_phase(im.atan2(re) - 2.0 * PI * f * self.t_start);
        (amp, phase)
    }

    /// Real and imaginary part of `Σ y[n] e^{-2πi f n dt}` over the windowed samples. The
    /// phasor is advanced by complex multiplication and re-seeded exactly every 256
    /// samples, which keeps the rounding error near 1e-13 at a fraction of the cost of a
    /// sine and cosine per sample.
    pub(crate) fn transform(&self, f: f64) -> (f64, f64) {
        let w = 2.0 * PI * f * self.dt;
        let (step_im, step_re) = (-w).sin_cos();
        let (mut re, mut im) = (0.0, 0.0);
        for (block, chunk) in self.windowed.chunks(256).enumerate() {
            let (mut zi, mut zr) = (-w * (block * 256) as f64).sin_cos();
            for y in chunk {
                re += y * zr;
                im += y * zi;
                (zr, zi) = (zr * step_re - zi * step_im, zr * step_im + zi * step_re);
            }
        }
        (re, im)
    }
}

/// Computes the one-sided amplitude and phase spectrum of `samples` taken every `dt`
/// seconds (see the module documentation for what is done to them first).
pub fn spectrum(
    samples: &[f64],
    dt: f64,
    opts: &SpectrumOptions,
) -> Result<Spectrum, SpectrumError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SpectrumError(format!(
            "sample interval must be positive, got {dt}"
        )));
    }
    if !(opts.skip.is_finite() && opts.skip >= 0.0) {
        return Err(SpectrumError(format!(
            "skip must be a non-negative time, got {}",
            opts.skip
        )));
    }
    if let Some(i) = samples.iter().position(|v| !v.is_finite()) {
        return Err(SpectrumError(format!(
            "sample {i} is {} (not finite)",
            samples[i]
        )));
    }
    let skip_n = (opts.skip / dt - 1e-9).ceil().max(0.0) as usize;
    let kept = samples.get(skip_n..).unwrap_or(&[]);
    if kept.len() < 4 {
        return Err(SpectrumError(format!(
            "{} samples left after skipping {} s; need at least 4",
            kept.len(),
            opts.skip
        )));
    }
    let n = kept.len();
    let mut y = kept.to_vec();
    if opts.detrend {
        remove_linear_trend(&mut y);
    }
    let w = opts.window.coefficients(n);
    let window_sum: f64 = w.iter().sum();
    for (v, wi) in y.iter_mut().zip(&w) {
        *v *= wi;
    }
    let pad = opts.pad_factor.max(1).next_power_of_two();
    let n_fft = n
        .checked_next_power_of_two()
        .and_then(|p| p.checked_mul(pad))
        .ok_or_else(|| SpectrumError("record too long to transform".to_string()))?;
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n_fft);
    let mut input = fft.make_input_vec();
    input[..n].copy_from_slice(&y);
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output)
        .map_err(|e| SpectrumError(format!("FFT failed: {e}")))?;
    let t_start = skip_n as f64 * dt;
    let df = 1.0 / (n_fft as f64 * dt);
    let last = output.len() - 1;
    let mut freqs = Vec::with_capacity(output.len());
    let mut amps = Vec::with_capacity(output.len());
    let mut phases = Vec::with_capacity(output.len());
    for (k, z) in output.iter().enumerate() {
        let f = k as f64 * df;
        let scale = if k == 0 || k == last { 1.0 } else { 2.0 };
        freqs.push(f);
        amps.push(scale * z.norm() / window_sum);
        phases.push(wrap_phase(z.arg() - 2.0 * PI * f * t_start));
    }
    Ok(Spectrum {
        freqs,
        amps,
        phases,
        dt,
        n_samples: n,
        n_fft,
        t_start,
        window: opts.window,
        windowed: y,
        window_sum,
    })
}

/// Subtracts the least-squares line `a + b n` from `y`.
fn remove_linear_trend(y: &mut [f64]) {
    let n = y.len() as f64;
    let mean_i = (n - 1.0) / 2.0;
    let mean_y = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in y.iter().enumerate() {
        let di = i as f64 - mean_i;
        sxy += di * (v - mean_y);
        sxx += di * di;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    for (i, v) in y.iter_mut().enumerate() {
        *v -= mean_y + slope * (i as f64 - mean_i);
    }
}

/// Wraps an angle into (-π, π].
pub fn wrap_phase(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI { r - 2.0 * PI } else { r }
}
