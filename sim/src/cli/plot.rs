//! `kanesim plot RESULT.csv --y NAME[,NAME…] [--x t] [--model M] [--out FILE.svg|FILE.png]
//! [--title T] [--log-y] [--zoom auto|none|T0,T1] [--size WxH]`: a chart of columns of
//! any CSV file kanesim writes, SVG or PNG by the extension of `--out` (default: the
//! input's name with `.svg`, beside it). With `--model`, the axes carry the units of the
//! model's coordinates, speeds and outputs (kanesim's CSV files are in SI units).

use std::path::{Path, PathBuf};

use clap::Args;

use crate::cli::CliError;
use crate::io::Output;
use crate::io::csv::{CsvTable, read_csv};
use crate::plot::units::{column_unit, with_unit};
use crate::plot::{ImageFormat, PlotOptions, Series, Zoom, line_plot_bytes};

/// Arguments of `kanesim plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The CSV file (a header row naming the columns, then rows of numbers).
    pub csv: PathBuf,
    /// The columns to plot against --x, separated by commas.
    #[arg(long, value_name = "NAME[,NAME...]", required = true)]
    pub y: String,
    /// The column of the x axis.
    #[arg(long, default_value = "t")]
    pub x: String,
    /// The model the CSV was simulated from: the axes get its units.
    #[arg(long, value_name = "MODEL.mdl")]
    pub model: Option<PathBuf>,
    /// The picture: FILE.svg or FILE.png (default: the CSV's name with .svg, beside it).
    /// The input is never overwritten.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub out: Option<PathBuf>,
    /// The title (default: the columns and the file's name).
    #[arg(long)]
    pub title: Option<String>,
    /// A logarithmic y axis (values <= 0 are left out).
    #[arg(long)]
    pub log_y: bool,
    /// A zoomed second panel: auto (for a long history against t), none, or T0,T1.
    #[arg(long, default_value = "auto", value_name = "auto|none|T0,T1")]
    pub zoom: String,
    /// The picture's size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "900x500", value_name = "WxH")]
    pub size: String,
}

/// Runs `kanesim plot`.
pub fn run(args: &PlotArgs) -> Result<(), CliError> {
    let out_path = match &args.out {
        Some(p) => p.clone(),
        None => args.csv.with_extension("svg"),
    };
    if out_path.as_os_str() == "-" {
        return Err("--out -: a picture is written to a file (FILE.svg or FILE.png)".into());
    }
    let format = ImageFormat::of_path(&out_path).map_err(|e| format!("--out {e}"))?;
    let mut inputs: Vec<&Path> = vec![&args.csv];
    if let Some(m) = &args.model {
        inputs.push(m);
    }
    let out = Output::check("--out", Some(&out_path), &inputs)?;
    let size = parse_size(&args.size)?;
    let names = y_names(&args.y)?;
    let table = read_csv(&args.csv).map_err(|e| {
        let text = e.to_string();
        if text.contains(&args.csv.display().to_string()) {
            text
        } else {
            format!("{}: {text}", args.csv.display())
        }
    })?;
    let model = args.model.as_deref().map(load_ir).transpose()?;
    let unit = |name: &str| -> Option<String> {
        match &model {
            Some(m) => column_unit(m, name),
            // Every CSV kanesim writes has its time in seconds.
            None => (name == "t").then(|| "s".to_string()),
        }
    };
    let xs = column(&table, &args.x, "--x", &args.csv)?;
    let mut series = Vec::new();
    for name in &names {
        let ys = column(&table, name, "--y", &args.csv)?;
        let label = if names.len() > 1 {
            with_unit(name, unit(name).as_deref())
        } else {
            name.clone()
        };
        series.push(Series::line(label, xs.clone(), ys));
    }
    for name in std::iter::once(&args.x).chain(&names) {
        if unit(name).is_none() {
            crate::note!(
                "kanesim: no unit known for column `{name}`{}",
                if model.is_some() {
                    " (the model does not tell it)"
                } else {
                    " (give --model MODEL.mdl for the units of a simulation's columns)"
                }
            );
        }
    }
    let x_label = with_unit(&args.x, unit(&args.x).as_deref());
    let y_label = y_axis_label(&names, &unit);
    let file_name = args.csv.file_name().map_or_else(
        || args.csv.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let title = args
        .title
        .clone()
        .unwrap_or_else(|| format!("{} against {} ({file_name})", names.join(", "), args.x));
    let opts = PlotOptions {
        log_y: args.log_y,
        size,
        zoom: parse_zoom(&args.zoom, &args.x)?,
        ..PlotOptions::default()
    };
    let bytes = line_plot_bytes([&title, &x_label, &y_label], &series, &opts, format)
        .map_err(|e| format!("{}: {e}", args.csv.display()))?;
    out.write_all(&bytes)?;
    crate::note!(
        "kanesim: wrote {} ({} rows, {} series)",
        out.shown().display(),
        table.n_rows(),
        names.len()
    );
    Ok(())
}

/// The names of `--y`, checked: none empty, none twice.
fn y_names(text: &str) -> Result<Vec<String>, CliError> {
    let names: Vec<String> = text.split(',').map(|s| s.trim().to_string()).collect();
    if names.iter().any(String::is_empty) {
        return Err(CliError::Failed(format!(
            "--y {text}: an empty column name (give NAME[,NAME...])"
        )));
    }
    for (k, n) in names.iter().enumerate() {
        if names[..k].contains(n) {
            return Err(CliError::Failed(format!(
                "--y {text}: the column `{n}` is named twice"
            )));
        }
    }
    Ok(names)
}

/// The column `name` of `table`, or an error naming the option, the column and the
/// columns there are.
fn column(table: &CsvTable, name: &str, option: &str, csv: &Path) -> Result<Vec<f64>, CliError> {
    table.column(name).ok_or_else(|| {
        CliError::Failed(format!(
            "{option} {name}: {} has no column `{name}`; its columns are: {}",
            csv.display(),
            table.header.join(", ")
        ))
    })
}

/// The IR of the model at `path` (a default name with no such file: the compiled-in
/// model).
fn load_ir(path: &Path) -> Result<modeldsl::Model, CliError> {
    let text = crate::study::builtin::model_text(path).map_err(|e| format!("--model {e}"))?;
    let shown = path.display().to_string();
    modeldsl::compile(&text, &shown)
        .map_err(|d| CliError::Failed(format!("--model {shown}: the model is invalid:\n{d}")))
}

/// The y axis's title: the column and its unit; for several, their names and the unit
/// they share, or a pointer to the legend's units.
fn y_axis_label(names: &[String], unit: &dyn Fn(&str) -> Option<String>) -> String {
    let units: Vec<Option<String>> = names.iter().map(|n| unit(n)).collect();
    if names.len() == 1 {
        return with_unit(&names[0], units[0].as_deref());
    }
    let joined = names.join(", ");
    let shown = if joined.chars().count() <= 40 {
        joined
    } else {
        "values".to_string()
    };
    if units.iter().all(|u| u.is_some() && *u == units[0]) {
        with_unit(&shown, units[0].as_deref())
    } else {
        format!("{shown} (units in the legend)")
    }
}

/// `--size WxH`: both sides whole numbers of pixels, 100 to 4096.
fn parse_size(text: &str) -> Result<(u32, u32), CliError> {
    let bad = || format!("--size {text}: give WIDTHxHEIGHT in pixels, each 100 to 4096");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |s: &str| {
        s.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (100..=4096).contains(v))
    };
    Ok((side(w).ok_or_else(bad)?, side(h).ok_or_else(bad)?))
}

/// `--zoom`: auto (a zoomed panel for a long history against `t` only), none, or a
/// window T0,T1 with T0 < T1.
fn parse_zoom(text: &str, x: &str) -> Result<Zoom, CliError> {
    match text.trim() {
        "auto" => Ok(if x == "t" { Zoom::Auto } else { Zoom::None }),
        "none" => Ok(Zoom::None),
        window => {
            let bad = || format!("--zoom {text}: give auto, none, or T0,T1 with T0 < T1");
            let (a, b) = window.split_once(',').ok_or_else(bad)?;
            let (a, b): (f64, f64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            );
            if a.is_finite() && b.is_finite() && a < b {
                Ok(Zoom::Window(a, b))
            } else {
                Err(bad().into())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_are_checked_by_name() {
        assert_eq!(parse_size("640x480").unwrap(), (640, 480));
        assert!(
            parse_size("0x480")
                .unwrap_err()
                .to_string()
                .contains("--size 0x480")
        );
        assert!(parse_size("big").is_err());
        assert_eq!(parse_zoom("auto", "t").unwrap(), Zoom::Auto);
        assert_eq!(parse_zoom("auto", "f_hz").unwrap(), Zoom::None);
        assert_eq!(parse_zoom("4.5, 5", "t").unwrap(), Zoom::Window(4.5, 5.0));
        assert!(
            parse_zoom("5,4", "t")
                .unwrap_err()
                .to_string()
                .contains("--zoom 5,4")
        );
        assert!(y_names("a,,b").unwrap_err().to_string().contains("empty"));
        assert!(y_names("a,a").unwrap_err().to_string().contains("twice"));
        assert_eq!(y_names(" a , b").unwrap(), vec!["a", "b"]);
    }

    #[test]
    fn the_y_title_shares_a_unit_or_points_to_the_legend() {
        let unit = |n: &str| match n {
            "x" | "y" => Some("m".to_string()),
            "w" => Some("rad/s".to_string()),
            _ => None,
        };
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(y_axis_label(&names(&["x"]), &unit), "x (m)");
        assert_eq!(y_axis_label(&names(&["x", "y"]), &unit), "x, y (m)");
        assert_eq!(
            y_axis_label(&names(&["x", "w"]), &unit),
            "x, w (units in the legend)"
        );
        assert_eq!(y_axis_label(&names(&["q"]), &unit), "q");
    }
}
