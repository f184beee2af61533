//! The chart's layout as a user sees it: legends beside the data, zoomed panels on long
//! histories, the floor named, colours that stand out.

use super::*;
use crate::plot::{ImageFormat, Zoom, line_plot_bytes};

/// The relative luminance of an sRGB colour (WCAG 2).
fn luminance(c: RGBColor) -> f64 {
    let lin = |v: u8| {
        let v = f64::from(v) / 255.0;
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
}

#[test]
fn every_series_colour_stands_out_on_white() {
    for c in PALETTE {
        let contrast = 1.05 / (luminance(c) + 0.05);
        assert!(contrast >= 3.0, "{c:?}: contrast {contrast:.2}");
    }
}

/// The numbers of attribute `name` of every `<tag …>` in `svg`.
fn numbers(svg: &str, tag: &str, name: &str) -> Vec<Vec<f64>> {
    svg.match_indices(&format!("<{tag} "))
        .filter_map(|(start, _)| {
            let element = &svg[start..start + svg[start..].find('>')?];
            let at = element.find(&format!(" {name}=\""))? + name.len() + 3;
            let value = &element[at..at + element[at..].find('"')?];
            Some(
                value
                    .split([' ', ','])
                    .filter_map(|v| v.parse().ok())
                    .collect(),
            )
        })
        .collect()
}

/// The x of the legend's frame: the last stroked, unfilled rectangle.
fn legend_left(svg: &str) -> f64 {
    let rects: Vec<&str> = svg
        .match_indices("<rect ")
        .map(|(s, _)| &svg[s..s + svg[s..].find('>').unwrap()])
        .filter(|r| r.contains("fill=\"none\""))
        .collect();
    let frame = rects.last().expect("a legend frame");
    let at = frame.find(" x=\"").unwrap() + 4;
    frame[at..at + frame[at..].find('"').unwrap()]
        .parse()
        .unwrap()
}

#[test]
fn the_legend_is_right_of_every_data_point() {
    // The imbalance sweep's shape: the largest point at the upper right corner, where a
    // legend inside the axes would sit.
    let xs: Vec<f64> = (0..9).map(|k| 5.0 * f64::from(k)).collect();
    let ys: Vec<f64> = xs.iter().map(|x| 0.002 * x).collect();
    let series = [
        Series {
            style: SeriesStyle::Points,
            ..Series::line("simulated 1P amplitude", xs.clone(), ys.clone())
        },
        Series::line("least-squares line", xs, ys),
    ];
    let svg = line_plot_bytes(
        ["sweep", "mass difference (g)", "amplitude (mm)"],
        &series,
        &PlotOptions::default(),
        ImageFormat::Svg,
    )
    .unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let left = legend_left(&svg);
    let circles = numbers(&svg, "circle", "cx");
    // The nine data markers plus the legend's sample.
    assert_eq!(circles.len(), 10);
    let mut data_x: Vec<f64> = circles.iter().map(|c| c[0]).collect();
    data_x.sort_by(f64::total_cmp);
    assert!(
        data_x[8] + 3.0 < left,
        "a marker at {} under the legend at {left}",
        data_x[8]
    );
    assert!(data_x[9] > left, "the legend's own sample");
    for line in numbers(&svg, "polyline", "points") {
        let xs: Vec<f64> = line.iter().step_by(2).copied().collect();
        let inside = xs.iter().all(|&x| x < left);
        let beside = xs.iter().all(|&x| x > left);
        assert!(inside || beside, "a line crosses the legend: {xs:?}");
    }
}

fn history(seconds: f64) -> Series {
    let xs: Vec<f64> = (0..=(seconds * 1000.0) as usize)
        .map(|k| k as f64 * 1e-3)
        .collect();
    let ys = xs
        .iter()
        .map(|t| (2.0 * std::f64::consts::PI * 28.0 * t).sin() * 0.01 - 0.05 * t)
        .collect();
    Series::line("z", xs, ys)
}

#[test]
fn a_long_history_gets_a_zoomed_panel_and_a_short_one_does_not() {
    let opts = PlotOptions {
        zoom: Zoom::Auto,
        ..PlotOptions::default()
    };
    let labels = ["z", "time (s)", "z (mm)"];
    // A flat series of rounding noise beside it does not set the window.
    let noise = Series::line(
        "noise",
        history(5.0).xs,
        (0..=5000)
            .map(|k| if k % 2 == 0 { 1e-15 } else { -1e-15 })
            .collect(),
    );
    let long = line_plot_bytes(
        labels,
        &[history(5.0), noise.clone()],
        &opts,
        ImageFormat::Svg,
    )
    .unwrap();
    let long = String::from_utf8(long).unwrap();
    assert!(long.contains("zoom: the shaded window"), "no zoom caption");
    assert!(
        long.contains("height=\"850\""),
        "the picture grows for the panel"
    );
    // The zoomed window is the last eight periods of 28 Hz.
    let data = visible(&[history(5.0), noise]);
    let (a, b) = auto_zoom(&data, (0.0, 5.0)).unwrap();
    assert!((b - 5.0).abs() < 1e-12);
    assert!(((b - a) - 8.0 / 28.0).abs() < 0.02, "window {a}..{b}");
    let short = line_plot_bytes(labels, &[history(1.0)], &opts, ImageFormat::Svg).unwrap();
    let short = String::from_utf8(short).unwrap();
    assert!(!short.contains("zoom:"));
    assert!(short.contains("height=\"500\""));
}

fn visible(series: &[Series]) -> Vec<Vec<(f64, f64)>> {
    series
        .iter()
        .map(|s| s.xs.iter().copied().zip(s.ys.iter().copied()).collect())
        .collect()
}

#[test]
fn the_floor_is_drawn_and_named() {
    let f: Vec<f64> = (0..200).map(|k| 0.5 * f64::from(k)).collect();
    let amp: Vec<f64> = f
        .iter()
        .map(|&x| {
            if x < 60.0 {
                1e-2 / (1.0 + (x - 28.0f64).powi(2))
            } else {
                1e-12
            }
        })
        .collect();
    let opts = PlotOptions {
        log_y: true,
        floor: Some(Floor {
            value: 1e-6,
            label: "integration tolerance".into(),
        }),
        ..PlotOptions::default()
    };
    let svg = line_plot_bytes(
        ["s", "frequency (Hz)", "amplitude (mm)"],
        &[Series::line("x", f, amp)],
        &opts,
        ImageFormat::Svg,
    )
    .unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let texts = texts(&svg);
    assert!(
        texts.iter().any(|t| t == "integration tolerance"),
        "{texts:?}"
    );
    // The data under the floor are drawn, not hidden: the y axis reaches 1e-12.
    assert!(texts.iter().any(|t| t == "1e-12"), "{texts:?}");
}

/// The text of every `<text>` element of `svg`.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text ")
        .skip(1)
        .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim().to_string()))
        .collect()
}
