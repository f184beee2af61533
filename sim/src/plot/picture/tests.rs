//! The PNG path against the SVG path: the same chart, the same size, the same pixels
//! where the SVG draws the data.

use super::super::{PlotOptions, Series, line_plot, line_plot_bytes, series_colour};
use super::*;

/// A decoded PNG: size and 8-bit RGB pixels.
struct Bitmap {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Bitmap {
    fn decode(bytes: &[u8]) -> Bitmap {
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        let mut reader = png::Decoder::new(bytes).read_info().expect("a PNG header");
        let mut rgb = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut rgb).expect("PNG image data");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        rgb.truncate(info.buffer_size());
        Bitmap {
            width: info.width,
            height: info.height,
            rgb,
        }
    }

    fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let k = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]]
    }

    /// Whether a pixel within `r` of (x, y) has the colour `c` (within 60 per channel:
    /// antialiasing blends the line's edges with the background).
    fn has_near(&self, (x, y): (i64, i64), r: i64, c: [u8; 3]) -> bool {
        (-r..=r).any(|dy| {
            (-r..=r).any(|dx| {
                let (px, py) = (x + dx, y + dy);
                px >= 0
                    && py >= 0
                    && px < i64::from(self.width)
                    && py < i64::from(self.height)
                    && self
                        .pixel(px as u32, py as u32)
                        .iter()
                        .zip(c)
                        .all(|(&a, b)| a.abs_diff(b) <= 60)
            })
        })
    }
}

fn chirp() -> Series {
    let xs: Vec<f64> = (0..300).map(|i| f64::from(i) * 0.01).collect();
    let ys = xs.iter().map(|t| (6.0 * t * t).sin() * 2e-3).collect();
    Series::line("fuselage z", xs, ys)
}

/// The value of attribute `name` in every `<tag …>` of `svg`.
fn attributes<'a>(svg: &'a str, tag: &str, name: &str) -> Vec<&'a str> {
    svg.match_indices(&format!("<{tag} "))
        .filter_map(|(start, _)| {
            let element = &svg[start..start + svg[start..].find('>')?];
            let at = element.find(&format!(" {name}=\""))? + name.len() + 3;
            Some(&element[at..at + element[at..].find('"')?])
        })
        .collect()
}

#[test]
fn the_png_is_the_svg_chart_drawn_in_pixels() {
    let labels = ["Fuselage z", "time (s)", "z (m)"];
    let opts = PlotOptions::default();
    let series = [chirp()];
    let svg = line_plot_bytes(labels, &series, &opts, ImageFormat::Svg).unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let png = line_plot_bytes(labels, &series, &opts, ImageFormat::Png).unwrap();
    let bitmap = Bitmap::decode(&png);
    // The same size as the SVG says it is.
    assert_eq!(
        attributes(&svg, "svg", "width")[0],
        bitmap.width.to_string()
    );
    assert_eq!(
        attributes(&svg, "svg", "height")[0],
        bitmap.height.to_string()
    );
    // Not one flat colour: white background, black axes and text, a coloured line.
    let mut colours = std::collections::BTreeSet::new();
    for p in bitmap.rgb.chunks(3) {
        colours.insert([p[0], p[1], p[2]]);
    }
    assert!(colours.len() > 20, "{} colours", colours.len());
    assert_eq!(bitmap.pixel(0, 0), [255, 255, 255], "white background");
    // Every vertex of the SVG's data polyline is drawn in the PNG, in the line's colour,
    // at the same place.
    let rgb = series_colour(0);
    let colour = [rgb.0, rgb.1, rgb.2];
    // The data line is the longest polyline (the others are the legend's sample).
    let points = attributes(&svg, "polyline", "points")
        .into_iter()
        .max_by_key(|p| p.len())
        .unwrap();
    let vertices: Vec<(i64, i64)> = points
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    assert!(vertices.len() > 100, "{} vertices", vertices.len());
    // (Except under the legend box, the rectangles after the background, which the SVG
    // draws over the line too.)
    let number = |v: &str| v.parse::<i64>().unwrap();
    let [xs, ys, ws, hs] = ["x", "y", "width", "height"].map(|a| attributes(&svg, "rect", a));
    let covered = |(x, y): (i64, i64)| {
        (1..xs.len()).any(|k| {
            let (x0, y0) = (number(xs[k]), number(ys[k]));
            (x0 - 2..=x0 + number(ws[k]) + 2).contains(&x)
                && (y0 - 2..=y0 + number(hs[k]) + 2).contains(&y)
        })
    };
    assert!(xs.len() >= 2, "the legend box");
    let mut checked = 0;
    for &v in vertices.iter().filter(|&&v| !covered(v)) {
        assert!(bitmap.has_near(v, 1, colour), "no line pixel at {v:?}");
        checked += 1;
    }
    assert!(checked > 100, "{checked} vertices checked");
    // And the line is not everywhere: the plot's upper left corner inside the axes is
    // background (the chirp starts at zero, mid-height).
    let (x0, _) = vertices[0];
    assert!(!bitmap.has_near((x0 + 5, 60), 2, colour));
}

#[test]
fn text_is_drawn_in_the_png() {
    // The same chart with and without a long title differs in the title's band only.
    let opts = PlotOptions::default();
    let with = line_plot_bytes(
        ["A long title here", "t (s)", "y"],
        &[chirp()],
        &opts,
        ImageFormat::Png,
    );
    let without = line_plot_bytes(["", "t (s)", "y"], &[chirp()], &opts, ImageFormat::Png);
    let (with, without) = (
        Bitmap::decode(&with.unwrap()),
        Bitmap::decode(&without.unwrap()),
    );
    // (Left of the legend's column, which starts at the top.)
    let dark = |b: &Bitmap, rows: std::ops::Range<u32>| {
        rows.flat_map(|y| (0..b.width * 6 / 10).map(move |x| (x, y)))
            .filter(|&(x, y)| b.pixel(x, y).iter().all(|&c| c < 128))
            .count()
    };
    assert!(
        dark(&with, 0..30) > dark(&without, 0..30) + 100,
        "title glyphs"
    );
    assert_eq!(dark(&without, 0..10), 0, "the margin above the axes");
}

#[test]
fn pictures_are_written_by_extension_and_byte_identical_on_rerun() {
    let dir = tempfile::tempdir().unwrap();
    let opts = PlotOptions::default();
    let write = |name: &str| {
        let path = dir.path().join(name);
        line_plot(&path, "t", "x (s)", "y (m)", &[chirp()], &opts).unwrap();
        std::fs::read(path).unwrap()
    };
    let png = write("a.png");
    assert_eq!(png, write("b.PNG"));
    assert_eq!(Bitmap::decode(&png).width, opts.size.0);
    let svg = write("a.svg");
    assert!(svg.starts_with(b"<svg"));
    assert_eq!(
        ImageFormat::of_path(Path::new("x.Svg")).unwrap(),
        ImageFormat::Svg
    );
    let e = ImageFormat::of_path(Path::new("plot.pdf")).unwrap_err();
    assert!(
        e.to_string().contains("plot.pdf") && e.to_string().contains(".svg or .png"),
        "{e}"
    );
    assert!(ImageFormat::of_path(Path::new("noext")).is_err());
}

#[test]
fn an_empty_or_huge_picture_is_refused() {
    struct Blank;
    impl Drawing for Blank {
        fn draw<DB: DrawingBackend>(&self, _: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
            Ok(())
        }
    }
    assert!(render(&Blank, (0, 10), ImageFormat::Png).is_err());
    let e = render(&Blank, (5000, 5000), ImageFormat::Png).unwrap_err();
    assert!(e.to_string().contains("5000 x 5000"), "{e}");
    assert!(
        matches!(
            e,
            PlotError::Size {
                width: 5000,
                height: 5000
            }
        ),
        "{e:?}"
    );
    let png = render(&Blank, (3, 2), ImageFormat::Png).unwrap();
    let b = Bitmap::decode(&png);
    assert_eq!((b.width, b.height), (3, 2));
    assert!(b.rgb.iter().all(|&c| c == 255));
}
