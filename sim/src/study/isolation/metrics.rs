//! Figures of the camera's motion: displacement statistics over the paper's time spans,
//! line-of-sight jitter and motion blur in pixels, isolator stroke and damper force.

use serde::{Deserialize, Serialize};

/// The population standard deviation of `x` (0 for fewer than two samples).
pub fn std_dev(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// `x` less its least-squares line in `t`: the motion about its drift (a free vehicle's
/// rigid-body drift is no vibration). Fewer than two samples are returned as they are.
pub fn detrend(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len().min(x.len());
    if n < 2 {
        return x.to_vec();
    }
    let nf = n as f64;
    let tm = t[..n].iter().sum::<f64>() / nf;
    let xm = x[..n].iter().sum::<f64>() / nf;
    let (mut stt, mut stx) = (0.0, 0.0);
    for k in 0..n {
        stt += (t[k] - tm) * (t[k] - tm);
        stx += (t[k] - tm) * (x[k] - xm);
    }
    let slope = if stt > 0.0 { stx / stt } else { 0.0 };
    (0..n).map(|k| x[k] - xm - slope * (t[k] - tm)).collect()
}

/// The standard deviation of `x` about its least-squares line in `t`.
pub fn std_about_trend(t: &[f64], x: &[f64]) -> f64 {
    std_dev(&detrend(t, x))
}

/// The root mean square of `x` (0 when empty).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The largest absolute value of `x`.
pub fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The samples of `x` whose time lies in `[from, to)` (`to` included when it is the end).
pub fn span<'a>(t: &[f64], x: &'a [f64], from: f64, to: f64) -> &'a [f64] {
    let eps = 1e-9;
    let i0 = t.partition_point(|&s| s < from - eps);
    let i1 = t.partition_point(|&s| s < to - eps);
    let i1 = if i1 + 1 == t.len() && (t[i1] - to).abs() <= eps {
        t.len()
    } else {
        i1
    };
    &x[i0.min(x.len())..i1.min(x.len())]
}

/// The time spans of the paper's Figs 9-11: the first half second (the start-up
/// transient), the first second, and from 1 s to the end (the steady vibration).
pub const FIRST_HALF_SECOND: (f64, f64) = (0.0, 0.5);
/// See [`FIRST_HALF_SECOND`].
pub const FIRST_SECOND: (f64, f64) = (0.0, 1.0);
/// Start of the steady span (s).
pub const STEADY_FROM: f64 = 1.0;

/// The one criterion of the study: the table's cells, the ANFIS target and the ranking of
/// the strategies all use it, as stated in [`JITTER_DEFINITION`].
pub const JITTER_DEFINITION: &str = "camera jitter in steady state: the RMS over the 0.5 s \
    windows from 1 s on (a steady periodic response: over its windows from 0) of \
    sqrt(std(y_cam)^2 + std(z_cam)^2), each window's displacement about its own \
    least-squares line (m)";

/// The criterion's window (s): the loop's scheduling window, so that a window of the table's
/// steady response and a window of a closed-loop run are measured alike.
pub const JITTER_WINDOW_S: f64 = 0.5;

/// `sqrt(std(y)² + std(z)²)` of each `window`-second span of `t` from `from` on, each
/// about its own least-squares line (the last span may be shorter). Rocking slower than a
/// window is mostly taken out with each window's line; vibration is not.
pub fn window_jitter(t: &[f64], y: &[f64], z: &[f64], from: f64, window: f64) -> Vec<f64> {
    let t_end = t.last().copied().unwrap_or(0.0);
    let mut windows = Vec::new();
    let mut a = from;
    while a < t_end - 1e-9 {
        let b = (a + window).min(t_end);
        let tw = span(t, t, a, b);
        windows.push(
            std_about_trend(tw, span(t, y, a, b)).hypot(std_about_trend(tw, span(t, z, a, b))),
        );
        a = b;
    }
    windows
}

/// The criterion ([`JITTER_DEFINITION`]) of a run: the RMS of its [`window_jitter`] from
/// `from` on (m); 0 for a run shorter than `from`.
pub fn steady_jitter(t: &[f64], y: &[f64], z: &[f64], from: f64) -> f64 {
    rms(&window_jitter(t, y, z, from, JITTER_WINDOW_S))
}

/// Camera displacement figures on one axis: the displacement about the run's
/// least-squares line (the platform starts in its static equilibrium; the line takes out
/// the drift of a free vehicle, and is nearly zero for a mount that does not drift).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AxisMetrics {
    /// Standard deviation over the whole run (m).
    pub std_m: f64,
    /// Largest |displacement| over the whole run (m).
    pub peak_m: f64,
    /// Standard deviation over 0-0.5 s (m).
    pub std_0_0p5_m: f64,
    /// Standard deviation over 0-1 s (m).
    pub std_0_1_m: f64,
    /// Standard deviation from 1 s to the end (m).
    pub std_steady_m: f64,
    /// Largest |displacement| over 0-0.5 s (m).
    pub peak_0_0p5_m: f64,
    /// Largest |displacement| from 1 s to the end (m).
    pub peak_steady_m: f64,
}

impl AxisMetrics {
    /// The figures of `x` sampled at `t`, displacement about the run's least-squares line.
    pub fn of(t: &[f64], x: &[f64]) -> AxisMetrics {
        let d = detrend(t, x);
        let t_end = t.last().copied().unwrap_or(0.0);
        AxisMetrics {
            std_m: std_dev(&d),
            peak_m: peak(&d),
            std_0_0p5_m: std_dev(span(t, &d, FIRST_HALF_SECOND.0, FIRST_HALF_SECOND.1)),
            std_0_1_m: std_dev(span(t, &d, FIRST_SECOND.0, FIRST_SECOND.1)),
            std_steady_m: std_dev(span(t, &d, STEADY_FROM, t_end)),
            peak_0_0p5_m: peak(span(t, &d, FIRST_HALF_SECOND.0, FIRST_HALF_SECOND.1)),
            peak_steady_m: peak(span(t, &d, STEADY_FROM, t_end)),
        }
    }
}

/// A camera for converting angles to pixels: `pixels` across a horizontal field of view
/// of `fov_deg`, and an exposure time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Image width (pixels).
    pub pixels: f64,
    /// Horizontal field of view (degrees).
    pub fov_deg: f64,
    /// Exposure time (s).
    pub exposure_s: f64,
}

impl Default for Camera {
    /// 640 px over a 60° field of view, 10 ms exposure.
    fn default() -> Self {
        Camera {
            pixels: 640.0,
            fov_deg: 60.0,
            exposure_s: 0.01,
        }
    }
}

impl Camera {
    /// Pixels per radian of line-of-sight angle (small angles).
    pub fn pixels_per_rad(&self) -> f64 {
        self.pixels / self.fov_deg.to_radians()
    }
}

/// Line-of-sight figures from the pan and tilt angles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LosMetrics {
    /// Standard deviation of the line of sight, `sqrt(std(pan)² + std(tilt)²)` (rad).
    pub jitter_rad: f64,
    /// The same in pixels.
    pub jitter_px: f64,
    /// Motion blur: the root mean square, over every exposure start, of the line of
    /// sight's angular change during one exposure (pixels).
    pub blur_rms_px: f64,
    /// The largest such change (pixels).
    pub blur_peak_px: f64,
}

impl LosMetrics {
    /// The figures of pan and tilt angles sampled every `dt` seconds.
    pub fn of(pan: &[f64], tilt: &[f64], dt: f64, camera: &Camera) -> LosMetrics {
        let jitter = std_dev(pan).hypot(std_dev(tilt));
        let lag = (camera.exposure_s / dt).round().max(1.0) as usize;
        let blur: Vec<f64> = (lag..pan.len().min(tilt.len()))
            .map(|i| (pan[i] - pan[i - lag]).hypot(tilt[i] - tilt[i - lag]))
            .collect();
        let px = camera.pixels_per_rad();
        LosMetrics {
            jitter_rad: jitter,
            jitter_px: jitter * px,
            blur_rms_px: rms(&blur) * px,
            blur_peak_px: peak(&blur) * px,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sampled_sine_has_the_closed_form_deviation() {
        let dt = 1e-3;
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * dt).collect();
        let w = 2.0 * std::f64::consts::PI * 10.0;
        let x: Vec<f64> = t.iter().map(|t| 0.3 * (w * t).cos()).collect();
        let m = AxisMetrics::of(&t, &x);
        // 20 whole periods of a cosine: no trend to take out, and the deviation of the
        // samples is A/sqrt(2) up to the end point.
        assert!((m.std_m - 0.3 / 2f64.sqrt()).abs() < 0.003, "{}", m.std_m);
        assert!((m.peak_m - 0.3).abs() < 1e-3, "{}", m.peak_m);
        assert_eq!(span(&t, &x, 0.0, 0.5).len(), 500);
        assert_eq!(span(&t, &x, 1.0, 2.0).len(), 1001);
    }

    #[test]
    fn a_line_is_all_trend() {
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        let x: Vec<f64> = t.iter().map(|t| 3.0 - 2.0 * t).collect();
        assert!(std_about_trend(&t, &x) < 1e-14);
        let wiggle: Vec<f64> = t
            .iter()
            .zip(&x)
            .map(|(t, x)| x + (40.0 * t).sin())
            .collect();
        assert!(std_about_trend(&t, &wiggle) > 0.5);
    }

    #[test]
    fn blur_of_a_steady_turn_is_rate_times_exposure() {
        let dt = 1e-3;
        let rate = 0.02; // rad/s
        let pan: Vec<f64> = (0..1000).map(|k| rate * k as f64 * dt).collect();
        let tilt = vec![0.0; 1000];
        let cam = Camera::default();
        let los = LosMetrics::of(&pan, &tilt, dt, &cam);
        let expected = rate * cam.exposure_s * cam.pixels_per_rad();
        assert!((los.blur_rms_px - expected).abs() < 1e-9 * expected.max(1.0));
        assert!((los.blur_peak_px - expected).abs() < 1e-9 * expected.max(1.0));
    }
}
