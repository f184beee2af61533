//! The page of a [`Scene`]: one HTML file with the scene as JSON in a data `<script>`
//! element and the renderer (`view.js`, `view.css`) inline. Its Content-Security-Policy
//! allows no request at all (`default-src 'none'`), so opening it loads nothing.
//!
//! Every text from the model (its name, title, body and point names) is written through
//! [`codegen::emit::escape`]: [`html_text`] in the markup, and the JSON through
//! [`json_in_script`], which leaves no `<`, `>`, `&` or line separator in the data.

use std::fmt::Write as _;

use codegen::emit::escape::{html_text, json_in_script};

use super::{SPEEDS, Scene};

/// The renderer: reads the data element, draws on the canvas, runs the controls.
const VIEW_JS: &str = include_str!("view.js");
/// The page's style.
const VIEW_CSS: &str = include_str!("view.css");

/// A number with at most `decimals` decimals, trailing zeros dropped (`-0` as `0`).
fn fixed(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" { "0".into() } else { s }
}

/// A string as JSON (quoted and escaped).
fn json_str(s: &str) -> String {
    serde_json::Value::String(s.to_string()).to_string()
}

/// A list of numbers written by `f`.
fn list(values: &[f64], f: &dyn Fn(f64) -> String) -> String {
    let items: Vec<String> = values.iter().map(|&v| f(v)).collect();
    format!("[{}]", items.join(","))
}

/// The decimals that write a position to 10⁻⁵ of `radius`.
fn position_decimals(radius: f64) -> usize {
    (-(radius * 1e-5).log10()).ceil().clamp(0.0, 12.0) as usize
}

/// The scene as JSON (numbers trimmed, see the module's notes).
pub fn scene_json(scene: &Scene) -> String {
    let exact = |v: f64| crate::io::Shortest(v).to_string();
    let dp = position_decimals(scene.radius);
    let pos = move |v: f64| fixed(v, dp);
    let mut s = String::new();
    let _ = write!(
        s,
        "{{\"model\":{},\"title\":{},",
        json_str(&scene.model),
        json_str(scene.title.as_deref().unwrap_or(""))
    );
    let _ = write!(
        s,
        "\"center\":{},\"radius\":{},\"up\":{},\"speed\":{},",
        list(&scene.center, &exact),
        exact(scene.radius),
        list(&scene.up, &exact),
        exact(scene.speed)
    );
    let _ = write!(s, "\"speeds\":{},\"bodies\":[", list(&SPEEDS, &exact));
    for (i, b) in scene.bodies.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let points: Vec<String> = b
            .points
            .iter()
            .map(|p| {
                format!(
                    "{{\"name\":{},\"at\":{}}}",
                    json_str(&p.name),
                    list(&p.offset, &exact)
                )
            })
            .collect();
        let _ = write!(
            s,
            "{{\"name\":{},\"parent\":{},\"free\":{},\"mass\":{},\"cm\":{},\"points\":[{}]}}",
            json_str(&b.name),
            b.parent.map_or(-1, |p| p as i64),
            b.free_joint,
            exact(b.mass),
            list(&b.cm, &exact),
            points.join(",")
        );
    }
    let _ = write!(s, "],\"t\":{},\"frames\":[", list(&scene.t, &exact));
    for (k, frame) in scene.frames.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        s.push('[');
        for (b, pose) in frame.iter().enumerate() {
            if b > 0 {
                s.push(',');
            }
            let o: Vec<String> = pose.origin.iter().map(|&v| pos(v)).collect();
            let q: Vec<String> = pose.quaternion.iter().map(|&v| fixed(v, 5)).collect();
            let _ = write!(s, "{},{}", o.join(","), q.join(","));
        }
        s.push(']');
    }
    s.push_str("]}");
    s
}

/// The whole page.
pub fn page(scene: &Scene) -> String {
    let heading = match &scene.title {
        Some(t) => format!("{} — {}", scene.model, t),
        None => scene.model.clone(),
    };
    let heading = html_text(&heading);
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    s.push_str(
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; \
         script-src 'unsafe-inline'; style-src 'unsafe-inline'\">\n",
    );
    s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    let _ = writeln!(s, "<title>{heading} (kanesim animate)</title>");
    let _ = writeln!(s, "<style>\n{VIEW_CSS}</style>\n</head>\n<body>");
    let _ = writeln!(
        s,
        "<div id=\"bar\"><span id=\"name\">{heading}</span>\n\
         <button id=\"play\" type=\"button\">pause</button>\n\
         <input id=\"time\" type=\"range\" step=\"any\" aria-label=\"time\">\n\
         <label>speed <select id=\"speed\"></select></label>\n\
         <span id=\"clock\"></span>\n\
         <label><input id=\"labels\" type=\"checkbox\" checked> labels</label></div>"
    );
    s.push_str("<canvas id=\"view\"></canvas>\n");
    s.push_str("<noscript>This page draws the motion with JavaScript.</noscript>\n");
    let _ = writeln!(
        s,
        "<script type=\"application/json\" id=\"kanesim-data\">{}</script>",
        json_in_script(&scene_json(scene))
    );
    let _ = writeln!(s, "<script>\n{VIEW_JS}</script>\n</body>\n</html>");
    s
}
