//! The isolation study's pictures (SVG or PNG): analogues of the paper's Figs 9–11 (the camera
//! without isolation, the dominant frequencies per window, ANFIS against passive), the
//! reference table as a heat map of the best damping, and transmissibility curves.

use crate::plot::heat::{ColourScale, HeatMap};
use crate::plot::{PictureDir, PlotOptions, Series, SeriesStyle, Zoom};
use crate::study::StudyError;

use super::closed_loop::Strategy;
use super::metrics::detrend;
use super::platform::names;
use super::{IsolationStudy, ScenarioResult};

/// A written picture: file name and caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name inside the output folder.
    pub file: String,
    /// One-line caption.
    pub caption: String,
}

/// Fig. 9's picture (a file stem: `.svg` or `.png` is added).
const FIG9: &str = "fig9_camera_z_rigid";
/// Fig. 10's picture.
const FIG10: &str = "fig10_dominant_frequency";
/// Fig. 11's picture.
const FIG11: &str = "fig11_anfis_vs_passive";
/// The two-tone scenario's ANFIS against passive.
const TWO_TONE: &str = "two_tone_anfis_vs_passive";
/// The reference table's heat map.
const TABLE_BEST_C: &str = "table_best_c";
/// The transmissibility curves.
const TRANSMISSIBILITY: &str = "transmissibility";

/// Every picture [`write_all`] can write (file stems).
pub const STEMS: [&str; 6] = [FIG9, FIG10, FIG11, TWO_TONE, TABLE_BEST_C, TRANSMISSIBILITY];

/// Writes every picture; returns their names and captions.
pub fn write_all(study: &IsolationStudy, out: &PictureDir) -> Result<Vec<Figure>, StudyError> {
    let mut figures = Vec::new();
    if let Some(paper) = study.scenario("paper_free") {
        figures.push(camera_without_isolation(paper, out)?);
        figures.push(dominant_frequencies(paper, out)?);
        figures.push(anfis_against_passive(paper, out, &out.file(FIG11))?);
    }
    if let Some(tt) = study.scenario("two_tone") {
        figures.push(anfis_against_passive(tt, out, &out.file(TWO_TONE))?);
    }
    figures.push(heat_map(study, out)?);
    figures.push(transmissibility(study, out)?);
    Ok(figures)
}

/// Displacement about the least-squares line (as the figures measure it), in mm.
fn mm(t: &[f64], v: &[f64]) -> Vec<f64> {
    detrend(t, v).iter().map(|x| x * 1e3).collect()
}

fn camera_z(s: &ScenarioResult, strategy: Strategy) -> Option<(Vec<f64>, Vec<f64>)> {
    let run = s.run(strategy)?;
    let t = run.trajectory.t.clone();
    let z = mm(&t, &run.trajectory.series(names::CAMERA[1])?);
    Some((t, z))
}

/// Fig. 9: the camera's vertical displacement with the isolator replaced by a rigid mount,
/// with the mount's own motion.
fn camera_without_isolation(s: &ScenarioResult, out: &PictureDir) -> Result<Figure, StudyError> {
    let file = &out.file(FIG9);
    let (t, z) = camera_z(s, Strategy::Rigid).ok_or("no rigid-mount run")?;
    let series = vec![
        Series::line("mount z", s.mount.t.clone(), mm(&s.mount.t, &s.mount.z)),
        Series::line("camera z, rigid mount", t, z),
    ];
    out.line_plot(
        file,
        "Camera vertical displacement without isolation (paper_free scenario)",
        "time (s)",
        "displacement about its trend (mm)",
        &series,
        &PlotOptions {
            zoom: Zoom::Auto,
            ..PlotOptions::default()
        },
    )?;
    Ok(Figure {
        file: file.into(),
        caption: "Fig. 9 analogue: camera z without isolation (rigid mount), paper_free scenario"
            .into(),
    })
}

/// Fig. 10: the dominant frequencies the FFT found per window.
fn dominant_frequencies(s: &ScenarioResult, out: &PictureDir) -> Result<Figure, StudyError> {
    let file = &out.file(FIG10);
    let run = s.run(Strategy::Anfis).ok_or("no ANFIS run")?;
    let pick = |f: fn(&super::closed_loop::Decision) -> Option<f64>| {
        let (mut ts, mut fs) = (Vec::new(), Vec::new());
        for d in &run.schedule {
            if let Some(v) = f(d) {
                ts.push(d.t_s);
                fs.push(v);
            }
        }
        (ts, fs)
    };
    let (ty, fy) = pick(|d| d.f_y_hz);
    let (tz, fz) = pick(|d| d.f_z_hz);
    let series = vec![
        Series {
            name: "f_z (vertical)".into(),
            xs: tz,
            ys: fz,
            style: SeriesStyle::LinePoints,
        },
        Series {
            name: "f_y (lateral)".into(),
            xs: ty,
            ys: fy,
            style: SeriesStyle::LinePoints,
        },
    ];
    out.line_plot(
        file,
        "Dominant mount frequency of the window before each decision (paper_free scenario)",
        "decision time (s)",
        "frequency (Hz)",
        &series,
        &PlotOptions::default(),
    )?;
    Ok(Figure {
        file: file.into(),
        caption: "Fig. 10 analogue: dominant frequencies from the 0.5 s FFTs, paper_free scenario"
            .into(),
    })
}

/// Fig. 11: camera z with the ANFIS schedule against the nominal and best passive dampers.
fn anfis_against_passive(
    s: &ScenarioResult,
    out: &PictureDir,
    file: &str,
) -> Result<Figure, StudyError> {
    let mut series = Vec::new();
    for (strategy, label) in [
        (Strategy::PassiveNominal, "passive, nominal C"),
        (Strategy::PassiveBest, "passive, best C"),
        (Strategy::Anfis, "ANFIS schedule"),
    ] {
        if let Some((t, z)) = camera_z(s, strategy) {
            series.push(Series::line(label, t, z));
        }
    }
    let title = format!(
        "Camera vertical displacement, ANFIS against passive ({})",
        s.scenario.name
    );
    // The slow rocking every strategy carries dominates the whole record; the last half
    // second, zoomed, shows what the dampers change.
    let t_end = series
        .iter()
        .filter_map(|s| s.xs.last().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    let zoom = if t_end.is_finite() && t_end > 1.0 {
        Zoom::Window(t_end - 0.5, t_end)
    } else {
        Zoom::None
    };
    out.line_plot(
        file,
        &title,
        "time (s)",
        "displacement about its trend (mm)",
        &series,
        &PlotOptions {
            zoom,
            ..PlotOptions::default()
        },
    )?;
    Ok(Figure {
        file: file.into(),
        caption: format!(
            "Fig. 11 analogue: camera z, ANFIS-scheduled against passive damping, {} scenario",
            s.scenario.name
        ),
    })
}

/// Transmissibility of the isolator alone, vertical axis, for several dampings (closed
/// form; the test `the_isolator_alone_has_the_closed_form_transmissibility` checks the
/// simulated platform against it).
fn transmissibility(study: &IsolationStudy, out: &PictureDir) -> Result<Figure, StudyError> {
    let file = &out.file(TRANSMISSIBILITY);
    let (m, k) = (study.platform.payload_kg, study.platform.stiffness[1]);
    let freqs: Vec<f64> = (0..=600).map(|i| 0.5 + i as f64 * 0.1).collect();
    let series: Vec<Series> = [0.5, 2.0, 4.0, 8.0, 16.0, 32.0]
        .iter()
        .map(|&c| {
            let ys = freqs
                .iter()
                .map(|f| {
                    let w = 2.0 * std::f64::consts::PI * f;
                    (k * k + (c * w).powi(2)).sqrt()
                        / ((k - m * w * w).powi(2) + (c * w).powi(2)).sqrt()
                })
                .collect();
            Series::line(format!("C = {c} N s/m"), freqs.clone(), ys)
        })
        .collect();
    let opts = PlotOptions {
        log_y: true,
        ..PlotOptions::default()
    };
    out.line_plot(
        file,
        "Isolator transmissibility |Z/Z_mount|, vertical axis (closed form)",
        "frequency (Hz)",
        "transmissibility",
        &series,
        &opts,
    )?;
    Ok(Figure {
        file: file.into(),
        caption: "Transmissibility of the vertical isolator for several dampings".into(),
    })
}

/// The reference table: best damping per cell, colour on a log scale over the range,
/// ticks at the cells' frequencies.
fn heat_map(study: &IsolationStudy, out: &PictureDir) -> Result<Figure, StudyError> {
    let file = &out.file(TABLE_BEST_C);
    let t = &study.table;
    let best = t.complete_best_c()?;
    let [lo, hi] = t.provenance.settings.c_range;
    let value = |i: usize, j: usize| best.get(j).and_then(|row| row.get(i)).copied();
    let drawing = HeatMap {
        title: "Reference table: best damping C",
        x_label: "vertical dominant frequency f_z (Hz)".into(),
        y_label: "lateral dominant frequency f_y (Hz)".into(),
        xs: &t.f_z_hz,
        ys: &t.f_y_hz,
        value: &value,
        scale: ColourScale {
            lo,
            hi,
            log: true,
            title: "best damping C (N s/m), log scale".into(),
        },
        missing: "",
    };
    out.write(file, &drawing, (820, 700))?;
    Ok(Figure {
        file: file.into(),
        caption: "The reference table: best C per pair of dominant frequencies (log colour scale)"
            .into(),
    })
}
