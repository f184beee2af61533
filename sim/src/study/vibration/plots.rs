//! The study's pictures (SVG or PNG): time histories like the paper's Figures 7–8, spectra like
//! its Figures 3–4, and the sweeps.

use super::VibrationStudy;
use super::runs::{Axis, SignalId};
use super::sweeps::SweepKind;
use crate::plot::{Floor, PictureDir, PlotOptions, Series, SeriesStyle, Zoom};
use crate::spectrum::{SpectrumOptions, spectrum as fft};
use crate::study::StudyError;

/// A written picture: file name (relative to the output folder) and caption.
pub type Figure = (String, String);

/// The cases drawn, in drawing order.
const DRAWN: [&str; 3] = ["main_rotor_only", "paper_start", "balanced"];

/// The imbalance sweep's picture (a file stem: `.svg` or `.png` is added).
const SWEEP_IMBALANCE: &str = "sweep_imbalance";
/// The rotor speed sweep's picture.
const SWEEP_ROTOR_SPEED: &str = "sweep_rotor_speed";

/// The time history's picture along `axis`.
fn time_stem(axis: Axis) -> String {
    format!("time_{}", SignalId::cm_position(axis).axis_name())
}

/// The spectrum's picture along `axis`.
fn spectrum_stem(axis: Axis) -> String {
    format!("spectrum_{}", SignalId::cm_position(axis).axis_name())
}

/// Every picture [`write_all`] writes for a study of `config` (file stems): the time
/// histories and spectra, and the pictures of the sweeps it runs.
pub fn stems(config: &super::VibrationConfig) -> Vec<String> {
    let mut stems = Vec::new();
    for axis in [Axis::X, Axis::Z] {
        stems.push(time_stem(axis));
        stems.push(spectrum_stem(axis));
    }
    if !config.imbalance_masses.is_empty() {
        stems.push(SWEEP_IMBALANCE.to_string());
    }
    if !config.omegas.is_empty() {
        stems.push(SWEEP_ROTOR_SPEED.to_string());
    }
    stems
}

/// Writes every picture; returns their names and captions.
pub fn write_all(study: &VibrationStudy, out: &PictureDir) -> Result<Vec<Figure>, StudyError> {
    let mut figures = Vec::new();
    for axis in [Axis::X, Axis::Z] {
        figures.push(time_history(study, out, axis)?);
        figures.push(spectrum(study, out, axis)?);
    }
    for sweep in &study.sweeps {
        match sweep.kind {
            SweepKind::Imbalance => figures.push(imbalance(study, out)?),
            SweepKind::RotorSpeed => figures.push(rotor_speed(study, out)?),
            SweepKind::LagSpring => {}
        }
    }
    Ok(figures)
}

/// Fuselage mass-centre displacement along one axis, mean removed, in millimetres.
fn time_history(
    study: &VibrationStudy,
    out: &PictureDir,
    axis: Axis,
) -> Result<Figure, StudyError> {
    let id = SignalId::cm_position(axis);
    let mut series = Vec::new();
    for name in DRAWN {
        if let Some(case) = study.case(name) {
            let v = case.run.signal(id);
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            series.push(Series::line(
                name,
                case.run.t.clone(),
                v.iter().map(|a| 1e3 * (a - mean)).collect(),
            ));
        }
    }
    let a = id.axis_name();
    let file = out.file(&time_stem(axis));
    let title = format!(
        "Fuselage vibration along {} (mass centre)",
        a.to_uppercase()
    );
    out.line_plot(
        &file,
        &title,
        "time (s)",
        &format!("{a} displacement (mm)"),
        &series,
        &PlotOptions {
            zoom: Zoom::Auto,
            ..PlotOptions::default()
        },
    )?;
    Ok((
        file,
        format!(
            "Fuselage mass-centre displacement along {} against time (cf. the paper's Figure {}).",
            a.to_uppercase(),
            if axis == Axis::X { 7 } else { 8 }
        ),
    ))
}

/// Amplitude spectra of the mass-centre position along one axis, logarithmic amplitude:
/// the FFT bins without zero padding (the padded transform only interpolates between
/// them, and drawn it is a band of ripples between interpolation nulls), every value as
/// computed, with the integrator's absolute tolerance drawn as the level below which a
/// line is numerical noise.
fn spectrum(study: &VibrationStudy, out: &PictureDir, axis: Axis) -> Result<Figure, StudyError> {
    let id = SignalId::cm_position(axis);
    let unpadded = SpectrumOptions {
        pad_factor: 1,
        ..study.config.analysis.spectrum.clone()
    };
    let mut series = Vec::new();
    for name in DRAWN {
        if let Some(case) = study.case(name) {
            let s = fft(case.run.signal(id), case.run.spec.dt_out, &unpadded)
                .map_err(|e| format!("{name}: {} spectrum: {e}", id.column()))?;
            let keep = s
                .freqs
                .iter()
                .take_while(|&&f| f <= study.config.analysis.plot_max_hz)
                .count();
            series.push(Series::line(
                name,
                s.freqs[..keep].to_vec(),
                s.amps[..keep].iter().map(|v| 1e3 * v).collect(),
            ));
        }
    }
    let atol_mm = 1e3 * super::runs::integrator().atol;
    let a = id.axis_name();
    let file = out.file(&spectrum_stem(axis));
    let opts = PlotOptions {
        log_y: true,
        x_range: Some((0.0, study.config.analysis.plot_max_hz)),
        floor: Some(Floor {
            value: atol_mm,
            label: format!(
                "noise: below atol, {} mm",
                crate::plot::axis::significant(atol_mm, 3)
            ),
        }),
        ..PlotOptions::default()
    };
    out.line_plot(
        &file,
        &format!("Spectrum of the fuselage motion along {}", a.to_uppercase()),
        "frequency (Hz)",
        &format!("{a} amplitude (mm)"),
        &series,
        &opts,
    )?;
    Ok((
        file,
        format!(
            "Amplitude spectrum of the mass-centre position along {} (cf. the paper's Figure {}): the FFT bins without zero padding; the shaded band is below the integrator's absolute tolerance, where a value is numerical noise.",
            a.to_uppercase(),
            if axis == Axis::X { 3 } else { 4 }
        ),
    ))
}

fn imbalance(study: &VibrationStudy, out: &PictureDir) -> Result<Figure, StudyError> {
    let sweep = study
        .sweeps
        .iter()
        .find(|s| s.kind == SweepKind::Imbalance)
        .ok_or("no imbalance sweep")?;
    let mb = study.rotor.blades[0].mass;
    let ok: Vec<_> = sweep
        .points
        .iter()
        .filter(|p| p.failure.is_none())
        .collect();
    let xs: Vec<f64> = ok.iter().map(|p| 1e3 * (p.value - mb)).collect();
    let ys: Vec<f64> = ok
        .iter()
        .map(|p| 1e3 * p.one_p_x.map_or(0.0, |q| q.amplitude))
        .collect();
    let mut series = vec![Series {
        style: SeriesStyle::Points,
        ..Series::line("simulated 1P amplitude", xs.clone(), ys)
    }];
    if let Some((_, slope, intercept)) = sweep.fit {
        series.push(Series::line(
            "least-squares line",
            xs.clone(),
            xs.iter()
                .map(|x| 1e3 * (intercept + slope * x / 1e3))
                .collect(),
        ));
    }
    let file = out.file(SWEEP_IMBALANCE);
    out.line_plot(
        &file,
        "1P amplitude against the imbalance",
        "mass difference Mb2 - Mb (g)",
        "1P amplitude of x (mm)",
        &series,
        &PlotOptions::default(),
    )?;
    Ok((file, "The 1P amplitude of the fuselage's x motion against the blade mass difference, with its least-squares line.".into()))
}

fn rotor_speed(study: &VibrationStudy, out: &PictureDir) -> Result<Figure, StudyError> {
    let sweep = study
        .sweeps
        .iter()
        .find(|s| s.kind == SweepKind::RotorSpeed)
        .ok_or("no rotor speed sweep")?;
    let ok: Vec<_> = sweep
        .points
        .iter()
        .filter(|p| p.failure.is_none())
        .collect();
    let xs: Vec<f64> = ok.iter().map(|p| p.one_p_hz).collect();
    let top: Vec<f64> = ok
        .iter()
        .map(|p| p.x_peaks.first().map_or(f64::NAN, |q| q.frequency_hz))
        .collect();
    let series = vec![
        Series {
            style: SeriesStyle::Points,
            ..Series::line("dominant x peak", xs.clone(), top)
        },
        Series::line("1P = Omega / 2 pi", xs.clone(), xs.clone()),
    ];
    let file = out.file(SWEEP_ROTOR_SPEED);
    out.line_plot(
        &file,
        "Dominant line against the rotor speed",
        "Omega / 2 pi (Hz)",
        "peak frequency (Hz)",
        &series,
        &PlotOptions::default(),
    )?;
    Ok((
        file,
        "The dominant line of the x spectrum follows the rotor speed.".into(),
    ))
}
