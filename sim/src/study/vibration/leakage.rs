//! Window leakage: a peak that is a side lobe of a stronger line.
//!
//! A finite, windowed record of one line is not one spike: the window's transform puts
//! side lobes beside it (for the Hann window the first ones are 2.5 and 3.5 bins away,
//! about 2.7 % and 0.9 % of the line, and a line that decays during the record makes them
//! larger and lopsided). Such a lobe can pass the peak pick's threshold and look like a
//! line of its own.
//!
//! The rule: for each peak, every stronger peak within [`LEAKAGE_BINS`] bins (raw
//! resolution `1 / (N dt)`) is modelled as a pure line with its measured frequency,
//! amplitude, phase and decay rate; that line is synthesised over the same samples (the
//! skipped start included) and analysed by the same [`spectrum`] settings (skip, detrend,
//! window, padding). The largest amplitude the synthetic spectrum shows within half a bin
//! of the peak's frequency, scaled so that the synthetic line reads the stronger peak's
//! measured amplitude, is the leakage expected there. A peak no larger than
//! [`LEAKAGE_MARGIN`] times it cannot be told from that side lobe and is named leakage.
//!
//! The decay rate of a line is measured from the record itself: the windowed transform at
//! the line's frequency over the first and the second half of the analysed samples. For
//! one decaying line `A e^{−σt} cos(2π f t + φ)` the second half is the first times
//! `e^{−σ T/2}` (shifted in time), so `σ = ln(|X₁| / |X₂|) / (T/2)` exactly.

use std::f64::consts::PI;

use crate::spectrum::{Peak, SpectrumError, SpectrumOptions, spectrum};

/// How far from a stronger line a peak is examined as its side lobe (resolution bins).
pub const LEAKAGE_BINS: f64 = 8.0;
/// A peak up to this many times the expected side lobe is named leakage.
pub const LEAKAGE_MARGIN: f64 = 2.0;

/// A line as measured: frequency, amplitude, phase and decay rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecayingLine {
    /// The measured peak.
    pub peak: Peak,
    /// Its decay rate (1/s; negative when it grows), 0 when it could not be measured.
    pub decay_per_s: f64,
}

/// A peak named a side lobe of a stronger line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leakage {
    /// The stronger line's frequency (Hz).
    pub of_hz: f64,
    /// The stronger line's amplitude.
    pub of_amplitude: f64,
    /// The stronger line's measured decay rate (1/s).
    pub decay_per_s: f64,
    /// The side lobe the same analysis of that line alone shows at the peak (amplitude).
    pub expected_amplitude: f64,
}

/// The decay rate (1/s) of the line at `f_hz` in `samples` (taken every `dt`), from the
/// two halves of the record `opts` analyses (see the module documentation); `None` when
/// either half is too short or shows nothing at `f_hz`.
pub fn decay_rate(samples: &[f64], dt: f64, opts: &SpectrumOptions, f_hz: f64) -> Option<f64> {
    let skip_n = (opts.skip / dt - 1e-9).ceil().max(0.0) as usize;
    let kept = samples.get(skip_n..)?;
    let half = kept.len() / 2;
    let part = SpectrumOptions {
        skip: 0.0,
        ..opts.clone()
    };
    let amplitude = |x: &[f64]| spectrum(x, dt, &part).ok().map(|s| s.at_frequency(f_hz).0);
    let first = amplitude(&kept[..half])?;
    let second = amplitude(&kept[half..2 * half])?;
    (first > 0.0 && second > 0.0).then(|| (first / second).ln() / (half as f64 * dt))
}

/// The amplitude the analysis `opts` of `line` alone, over `n` samples every `dt`, shows
/// near `at_hz` (the largest within half a bin), relative to what it shows at the line's
/// own frequency: the side-lobe level of the window at that offset, decay included.
pub fn sidelobe_level(
    line: &DecayingLine,
    n: usize,
    dt: f64,
    opts: &SpectrumOptions,
    at_hz: f64,
) -> Result<f64, SpectrumError> {
    let skip = (opts.skip / dt - 1e-9).ceil().max(0.0) * dt;
    let (f, phase, sigma) = (line.peak.frequency_hz, line.peak.phase, line.decay_per_s);
    let samples: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            (-sigma * (t - skip)).exp() * (2.0 * PI * f * t + phase).cos()
        })
        .collect();
    let s = spectrum(&samples, dt, opts)?;
    let own = s.at_frequency(f).0;
    let half_bin = 0.5 * s.resolution_hz();
    let near = (-10..=10)
        .map(|k| s.at_frequency(at_hz + half_bin * k as f64 / 10.0).0)
        .fold(0.0, f64::max);
    Ok(if own > 0.0 { near / own } else { 0.0 })
}

/// Whether `peak` is a side lobe of one of the `stronger` lines (the module's rule): the
/// strongest such explanation, or `None`. `n` and `dt` are the record's sample count
/// (skip included) and interval, `opts` the analysis that gave the peaks.
pub fn leakage_of(
    peak: &Peak,
    stronger: &[DecayingLine],
    n: usize,
    dt: f64,
    opts: &SpectrumOptions,
) -> Option<Leakage> {
    let skip_n = (opts.skip / dt - 1e-9).ceil().max(0.0) as usize;
    let resolution = 1.0 / (n.saturating_sub(skip_n).max(1) as f64 * dt);
    stronger
        .iter()
        .filter(|l| l.peak.amplitude > peak.amplitude)
        .filter(|l| (l.peak.frequency_hz - peak.frequency_hz).abs() <= LEAKAGE_BINS * resolution)
        .filter_map(|l| {
            let level = sidelobe_level(l, n, dt, opts, peak.frequency_hz).ok()?;
            let expected = level * l.peak.amplitude;
            (peak.amplitude <= LEAKAGE_MARGIN * expected).then_some(Leakage {
                of_hz: l.peak.frequency_hz,
                of_amplitude: l.peak.amplitude,
                decay_per_s: l.decay_per_s,
                expected_amplitude: expected,
            })
        })
        .max_by(|a, b| a.expected_amplitude.total_cmp(&b.expected_amplitude))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::peaks;
    use crate::study::vibration::analysis::AnalysisOptions;

    const DT: f64 = 1e-3;
    const N: usize = 5000;

    /// `A e^{−σt} cos(2π f t)` sampled as the study samples (1 kHz, 5 s).
    fn decaying(a: f64, f: f64, sigma: f64) -> Vec<f64> {
        (0..N)
            .map(|k| {
                let t = k as f64 * DT;
                a * (-sigma * t).exp() * (2.0 * PI * f * t).cos()
            })
            .collect()
    }

    /// The study's peaks of `x` with the decay rate of each.
    fn lines(x: &[f64], opts: &AnalysisOptions) -> Vec<DecayingLine> {
        let s = spectrum(x, DT, &opts.spectrum).unwrap();
        peaks(&s, &opts.peaks)
            .into_iter()
            .map(|peak| DecayingLine {
                peak,
                decay_per_s: decay_rate(x, DT, &opts.spectrum, peak.frequency_hz).unwrap(),
            })
            .collect()
    }

    #[test]
    fn the_decay_rate_of_one_line_is_measured_exactly() {
        let opts = AnalysisOptions::default();
        let x = decaying(1.0, 1.5252, 0.29);
        let sigma = decay_rate(&x, DT, &opts.spectrum, 1.5252).unwrap();
        // The detrend (a least-squares line per half) perturbs it slightly.
        assert!((sigma - 0.29).abs() < 0.01, "{sigma}");
        let steady = decay_rate(&decaying(1.0, 20.0, 0.0), DT, &opts.spectrum, 20.0).unwrap();
        assert!(steady.abs() < 1e-3, "{steady}");
    }

    #[test]
    fn the_side_lobe_of_a_decaying_line_is_named_leakage() {
        // A 1.5252 Hz line decaying at 0.29 1/s, analysed as the study does: the Hann
        // window's side lobe shows as a peak near 2.28 Hz at about 1 % of the line.
        let opts = AnalysisOptions::default();
        let x = decaying(1.0, 1.5252, 0.29);
        let found = lines(&x, &opts);
        let main = found[0];
        assert!((main.peak.frequency_hz - 1.5252).abs() < 0.01, "{found:?}");
        let lobe = found
            .iter()
            .find(|l| (l.peak.frequency_hz - 2.277).abs() < 0.05)
            .unwrap_or_else(|| panic!("no side-lobe peak near 2.28 Hz: {found:?}"));
        let ratio = lobe.peak.amplitude / main.peak.amplitude;
        assert!((0.005..0.02).contains(&ratio), "{ratio}");
        let named = leakage_of(&lobe.peak, &found, N, DT, &opts.spectrum)
            .expect("the side lobe is leakage");
        assert!((named.of_hz - main.peak.frequency_hz).abs() < 1e-12);
        assert!((named.decay_per_s - 0.29).abs() < 0.01, "{named:?}");
        // The main line itself is no one's side lobe.
        assert!(leakage_of(&main.peak, &found, N, DT, &opts.spectrum).is_none());
    }

    #[test]
    fn a_real_line_beside_a_strong_one_is_not_leakage() {
        // The same decaying line plus a steady 2.30 Hz line at 5 % of it: the peak there
        // is five times the side lobe, a line of its own.
        let opts = AnalysisOptions::default();
        let strong = decaying(1.0, 1.5252, 0.29);
        let weak = decaying(0.05, 2.30, 0.0);
        let x: Vec<f64> = strong.iter().zip(&weak).map(|(a, b)| a + b).collect();
        let found = lines(&x, &opts);
        let line = found
            .iter()
            .find(|l| (l.peak.frequency_hz - 2.30).abs() < 0.05)
            .unwrap_or_else(|| panic!("no line near 2.30 Hz: {found:?}"));
        assert!(leakage_of(&line.peak, &found, N, DT, &opts.spectrum).is_none());
    }
}
