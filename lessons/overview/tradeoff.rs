//! The lecture's table as one picture: every technique's knob swept over its range,
//! each state's cost (GPU time of its passes, or memory) against its share of wrong
//! pixels, and the Pareto front of the points. This file is the pure part: which
//! states are measured ([`plan`]), the front ([`pareto_front`]) and the figures'
//! forms (CSV, SVG). The GPU side that measures them a few at a time is
//! [`super::sweep`]; the plot itself is [`super::plot_ui`].

use crate::course::lesson::{LessonDesc, State};
use crate::course::lessons;
use crate::state::params::{Kind, Value};

/// One curve of the plot: a technique with its variant's settings; its knob is the
/// lesson's resolution ([`LessonDesc::resolution`]).
#[derive(Clone, Copy, Debug)]
pub struct Curve {
    pub lesson: &'static str,
    /// The variant's name in the CSV and the legend ("" where it has one only).
    pub variant: &'static str,
    /// The settings (`key`, value) that make the variant, over the tile's state.
    pub set: &'static [(&'static str, Value)],
}

/// Every curve, in the registry's order: each technique's variants where they
/// change the answer (`OverviewEntry::variants`: the filters of a shadow map, the
/// volumes' counting), one curve where it declares none.
pub fn curves() -> &'static [Curve] {
    static CURVES: std::sync::LazyLock<Vec<Curve>> = std::sync::LazyLock::new(|| {
        lessons::techniques()
            .flat_map(|desc| {
                let variants = desc.overview.as_ref().map_or(&[][..], |entry| entry.variants);
                let one = Curve { lesson: desc.id, variant: "", set: &[] };
                let each = variants.iter().map(|v| Curve { lesson: desc.id, variant: v.name, set: v.set });
                let each: Vec<Curve> = each.collect();
                if each.is_empty() {
                    vec![one]
                } else {
                    each
                }
            })
            .collect()
    });
    &CURVES
}

/// The sweep stops texture knobs at this side: a 4096² depth map is 64 MB, the
/// next one 256 MB, more than a phone's browser gives a page.
pub const MAX_TEXTURE_KNOB: u32 = 4096;

/// The view size every point is measured at, in the app and by default in the CLI
/// (16:9; 130 000 rays for each truth).
pub const SIZE: (u32, u32) = (480, 270);

/// A state to measure: one value of one curve's knob.
#[derive(Clone)]
pub struct PointSpec {
    /// Index into [`curves`].
    pub curve: usize,
    pub desc: &'static LessonDesc,
    /// The lesson's key of the knob (`map-size`, `cells`, ...).
    pub knob: &'static str,
    pub value: u32,
    pub state: State,
}

impl PointSpec {
    pub fn curve(&self) -> &'static Curve {
        &curves()[self.curve]
    }
}

/// The knob's values: powers of two from its minimum to its largest (and both ends).
pub fn knob_values(min: u32, max: u32) -> Vec<u32> {
    let (min, max) = (min.max(1), max.max(min.max(1)));
    let mut values = vec![min];
    let mut v = min.next_power_of_two();
    if v == min {
        v *= 2;
    }
    while v < max {
        values.push(v);
        v *= 2;
    }
    if max != min {
        values.push(max);
    }
    values
}

/// Every point of the sweep on the overview's state `overview` (its light, plane and
/// camera, the techniques' tile settings), ordered so that each curve's cheap end
/// comes first: the first value of every curve, then the second of every curve, and
/// so on, so the plot has all its curves early.
pub fn plan(overview: &State, max_texture: u32) -> Vec<PointSpec> {
    let mut per_curve: Vec<Vec<PointSpec>> = Vec::new();
    for (index, curve) in curves().iter().enumerate() {
        let Some(desc) = lessons::find(curve.lesson) else { continue };
        let Some(spec) = desc.resolution_spec() else { continue };
        let Kind::Size { min, texture, .. } = spec.kind else { continue };
        let Some(mut tile) = desc.tile_state(overview, max_texture) else { continue };
        for (key, value) in curve.set {
            if let Err(e) = tile.change(crate::course::state::Change::Setting(key, *value)) {
                log::warn!("trade-off plot, {}: {key}={value}: {e}", curve.lesson);
            }
        }
        let cap = spec.size_cap(max_texture).unwrap_or(min);
        let cap = if texture { cap.min(MAX_TEXTURE_KNOB as i32) } else { cap };
        let points = knob_values(min as u32, cap as u32)
            .into_iter()
            .map(|value| {
                let mut state = tile.clone();
                state.set_value(spec.key, Value::Int(value as i32));
                PointSpec { curve: index, desc, knob: spec.key, value, state }
            })
            .collect();
        per_curve.push(points);
    }
    let longest = per_curve.iter().map(Vec::len).max().unwrap_or(0);
    let mut iters: Vec<_> = per_curve.into_iter().map(Vec::into_iter).collect();
    let mut out = Vec::new();
    for _ in 0..longest {
        out.extend(iters.iter_mut().filter_map(Iterator::next));
    }
    out
}

/// What one state measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub technique: &'static str,
    pub variant: &'static str,
    pub knob: &'static str,
    pub value: u32,
    /// The GPU time of the technique's passes (median of its timed frames), where
    /// the device times passes.
    pub gpu_ms: Option<f64>,
    /// The CPU time of recording a frame (median).
    pub cpu_ms: f64,
    /// What the technique keeps for its shadows (`Lesson::memory_bytes`).
    pub memory_bytes: u64,
    pub error_pct: f64,
    pub false_pct: f64,
    pub missed_pct: f64,
}

impl Point {
    /// The cost the plot puts on x: GPU time where timed, else the CPU time of
    /// recording the frame (labelled so).
    pub fn cost_ms(&self) -> f64 {
        self.gpu_ms.unwrap_or(self.cpu_ms)
    }

    /// The curve's name in the legend: "shadow-maps pcf", "vertex-shadows".
    pub fn curve_name(&self) -> String {
        if self.variant.is_empty() {
            self.technique.to_string()
        } else {
            format!("{} {}", self.technique, self.variant)
        }
    }
}

/// What the plot puts on x.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    Time,
    Memory,
}

impl Axis {
    pub fn of(self, p: &Point) -> f64 {
        match self {
            Axis::Time => p.cost_ms(),
            Axis::Memory => p.memory_bytes as f64,
        }
    }
}

/// The points no other point beats on both counts (less or equal x and y, one of
/// them strictly less): their indices, by x ascending (ties: the lower y).
pub fn pareto_front(xy: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> =
        (0..xy.len()).filter(|&i| xy[i].0.is_finite() && xy[i].1.is_finite()).collect();
    order.sort_by(|&a, &b| xy[a].0.total_cmp(&xy[b].0).then(xy[a].1.total_cmp(&xy[b].1)));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if xy[i].1 < best {
            best = xy[i].1;
            front.push(i);
        }
    }
    front
}

/// The CSV's header line (`shadowlab tradeoff --out FILE.csv`).
pub const CSV_HEADER: &str =
    "technique,variant,knob,value,gpu_ms,cpu_ms,memory_bytes,error_pct,false_pct,missed_pct";

/// The points as CSV, one line per point after the header; `gpu_ms` is empty where
/// the device does not time passes.
pub fn csv(points: &[Point]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for p in points {
        out.push_str(&format!(
            "{},{},{},{},{},{:.3},{},{:.3},{:.3},{:.3}\n",
            p.technique,
            p.variant,
            p.knob,
            p.value,
            p.gpu_ms.map_or(String::new(), |ms| format!("{ms:.3}")),
            p.cpu_ms,
            p.memory_bytes,
            p.error_pct,
            p.false_pct,
            p.missed_pct
        ));
    }
    out
}

/// The error axis is logarithmic; an error below this (%) is drawn on it.
pub const ERROR_FLOOR_PCT: f64 = 0.01;

/// A curve's colour (RGB), by its index in [`curves`].
pub fn colour(curve: usize) -> [u8; 3] {
    const COLOURS: [[u8; 3]; 8] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [23, 190, 207],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
    ];
    COLOURS[curve % COLOURS.len()]
}

/// The index in [`curves`] of a point's curve.
pub fn curve_index(p: &Point) -> usize {
    curves().iter().position(|c| c.lesson == p.technique && c.variant == p.variant).unwrap_or(0)
}

/// The plot as a standalone SVG (the landing pages' figure): log x (time in ms, or
/// memory in bytes), log error in % (floored at [`ERROR_FLOOR_PCT`]), a line per
/// curve in knob order, the Pareto front dashed, and `caption` under it (where
/// and how it was measured).
pub fn svg(points: &[Point], axis: Axis, caption: &str, timed_on_gpu: bool) -> String {
    let (w, left, right, top) = (760.0, 70.0, 200.0, 20.0);
    // The caption, wrapped at the figure's width (about 6.6 px a character at 12 px).
    let per_line = ((w - left - 10.0) / 6.6) as usize;
    let mut lines: Vec<String> = vec![String::new()];
    for word in caption.split_whitespace() {
        let last = lines.last_mut().expect("one line at least");
        if !last.is_empty() && last.len() + 1 + word.len() > per_line {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    let (ph, bottom) = (370.0, 64.0 + 15.0 * lines.len() as f64);
    let h = top + ph + bottom;
    let pw = w - left - right;
    let xs: Vec<f64> = points.iter().map(|p| axis.of(p).max(1e-6).log10()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.error_pct.max(ERROR_FLOOR_PCT).log10()).collect();
    let range = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() {
            (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
        } else {
            (0.0, 1.0)
        }
    };
    let (x0, x1) = range(&xs);
    let (y0, y1) = range(&ys);
    let px = |x: f64| left + (x - x0) / (x1 - x0) * pw;
    let py = |y: f64| top + ph - (y - y0) / (y1 - y0) * ph;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
    );
    // Decades on both axes.
    for d in (x0 as i32)..=(x1 as i32) {
        let x = px(d as f64);
        s.push_str(&format!(
            "<line x1=\"{x:.1}\" y1=\"{top}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>\
             <text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
            top + ph,
            top + ph + 16.0,
            decade_label(d, axis)
        ));
    }
    for d in (y0 as i32)..=(y1 as i32) {
        let y = py(d as f64);
        s.push_str(&format!(
            "<line x1=\"{left}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}%</text>\n",
            left + pw,
            left - 6.0,
            y + 4.0,
            trim(10f64.powi(d))
        ));
    }
    s.push_str(&format!(
        "<rect x=\"{left}\" y=\"{top}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#333\"/>\n\
         <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n\
         <text transform=\"translate(16 {:.1}) rotate(-90)\" text-anchor=\"middle\">wrong pixels (%, log; under 0.01% drawn at 0.01%)</text>\n",
        left + pw / 2.0,
        top + ph + 36.0,
        match (axis, timed_on_gpu) {
            (Axis::Time, true) => "GPU time of the technique's passes (ms, log)",
            (Axis::Time, false) => "CPU time to record the frame (ms, log; no GPU timer)",
            (Axis::Memory, _) => "memory for the shadows (bytes, log)",
        },
        top + ph / 2.0
    ));
    // A line per curve, in knob order, then its points.
    for (index, _) in curves().iter().enumerate() {
        let mut members: Vec<usize> =
            (0..points.len()).filter(|&i| curve_index(&points[i]) == index).collect();
        if members.is_empty() {
            continue;
        }
        members.sort_by_key(|&i| points[i].value);
        let [r, g, b] = colour(index);
        let path: Vec<String> =
            members.iter().map(|&i| format!("{:.1},{:.1}", px(xs[i]), py(ys[i]))).collect();
        s.push_str(&format!(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"rgb({r},{g},{b})\" stroke-width=\"1.5\"/>\n",
            path.join(" ")
        ));
        for &i in &members {
            let p = &points[i];
            s.push_str(&format!(
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"rgb({r},{g},{b})\"><title>{} {}={}: {:.3} ms, {} B, {:.3}% wrong</title></circle>\n",
                px(xs[i]),
                py(ys[i]),
                p.curve_name(),
                p.knob,
                p.value,
                p.cost_ms(),
                p.memory_bytes,
                p.error_pct
            ));
        }
        let ly = top + 14.0 + index as f64 * 18.0;
        s.push_str(&format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"rgb({r},{g},{b})\"/><text x=\"{:.1}\" y=\"{:.1}\">{}</text>\n",
            left + pw + 16.0,
            ly - 4.0,
            left + pw + 26.0,
            ly,
            if curves()[index].variant.is_empty() {
                curves()[index].lesson.to_string()
            } else {
                format!("{} {}", curves()[index].lesson, curves()[index].variant)
            }
        ));
    }
    let xy: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
    let front: Vec<String> =
        pareto_front(&xy).iter().map(|&i| format!("{:.1},{:.1}", px(xs[i]), py(ys[i]))).collect();
    if front.len() > 1 {
        s.push_str(&format!(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#000\" stroke-dasharray=\"5 4\" stroke-width=\"1.2\"/>\n",
            front.join(" ")
        ));
    }
    let ly = top + 14.0 + curves().len() as f64 * 18.0;
    s.push_str(&format!(
        "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#000\" stroke-dasharray=\"5 4\"/><text x=\"{:.1}\" y=\"{:.1}\">Pareto front</text>\n",
        left + pw + 10.0,
        ly - 4.0,
        left + pw + 22.0,
        ly - 4.0,
        left + pw + 26.0,
        ly
    ));
    for (k, line) in lines.iter().enumerate() {
        s.push_str(&format!(
            "<text x=\"{left}\" y=\"{:.1}\" fill=\"#555\">{}</text>\n",
            top + ph + 58.0 + k as f64 * 15.0,
            xml_escape(line)
        ));
    }
    s.push_str("</svg>\n");
    s
}

fn decade_label(d: i32, axis: Axis) -> String {
    match axis {
        Axis::Time => trim(10f64.powi(d)),
        Axis::Memory => match d {
            d if d >= 9 => format!("{} GB", trim(10f64.powi(d - 9))),
            d if d >= 6 => format!("{} MB", trim(10f64.powi(d - 6))),
            d if d >= 3 => format!("{} kB", trim(10f64.powi(d - 3))),
            d => trim(10f64.powi(d)),
        },
    }
}

/// 0.01, 0.1, 1, 10, 100: a decade without trailing zeros.
fn trim(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knob_values_are_powers_of_two_between_the_ends() {
        assert_eq!(knob_values(1, 256), [1, 2, 4, 8, 16, 32, 64, 128, 256]);
        assert_eq!(knob_values(16, 4096), [16, 32, 64, 128, 256, 512, 1024, 2048, 4096]);
        assert_eq!(knob_values(8, 100), [8, 16, 32, 64, 100]);
        assert_eq!(knob_values(3, 3), [3]);
        assert_eq!(knob_values(0, 0), [1]);
    }

    #[test]
    fn the_front_keeps_only_what_nothing_beats() {
        let xy = [(1.0, 10.0), (2.0, 5.0), (3.0, 6.0), (4.0, 1.0), (2.0, 5.0), (0.5, 20.0), (f64::NAN, 0.0)];
        assert_eq!(pareto_front(&xy), [5, 0, 1, 3]);
        assert!(pareto_front(&[]).is_empty());
    }

    #[test]
    fn the_plan_covers_every_curve_with_its_knob() {
        let overview = State::new(lessons::find("overview").unwrap(), 8192);
        let plan = plan(&overview, 8192);
        for (index, curve) in curves().iter().enumerate() {
            let points: Vec<&PointSpec> = plan.iter().filter(|p| p.curve == index).collect();
            assert!(points.len() >= 7, "{}: {} points", curve.lesson, points.len());
            for p in &points {
                assert_eq!(p.state.id(), curve.lesson);
                assert_eq!(p.state.value(p.knob), Some(Value::Int(p.value as i32)));
                // The point keeps the overview's light and camera.
                assert_eq!(p.state.common.light, overview.common.light);
                for (key, value) in curve.set {
                    assert_eq!(p.state.value(key), Some(*value), "{}: {key}", curve.lesson);
                }
            }
        }
        // The texture knobs stop at MAX_TEXTURE_KNOB; the cheap ends come first.
        assert!(plan.iter().filter(|p| p.knob == "map-size").all(|p| p.value <= MAX_TEXTURE_KNOB));
        assert!(plan[..curves().len()].iter().enumerate().all(|(i, p)| p.curve == i));
        // A small device caps the map.
        assert!(super::plan(&overview, 1024).iter().all(|p| p.knob != "map-size" || p.value <= 1024));
    }

    fn point(technique: &'static str, variant: &'static str, value: u32, ms: f64, err: f64) -> Point {
        Point {
            technique,
            variant,
            knob: "map-size",
            value,
            gpu_ms: Some(ms),
            cpu_ms: 0.5,
            memory_bytes: u64::from(value) * u64::from(value) * 4,
            error_pct: err,
            false_pct: err / 2.0,
            missed_pct: err / 2.0,
        }
    }

    #[test]
    fn the_csv_has_a_line_per_point_under_its_header() {
        let mut p = point("shadow-maps", "pcf", 64, 1.25, 3.5);
        let text = csv(&[p.clone()]);
        assert_eq!(
            text,
            format!("{CSV_HEADER}\nshadow-maps,pcf,map-size,64,1.250,0.500,16384,3.500,1.750,1.750\n")
        );
        p.gpu_ms = None;
        assert!(csv(&[p]).lines().nth(1).unwrap().starts_with("shadow-maps,pcf,map-size,64,,0.500,"));
    }

    #[test]
    fn the_svg_draws_every_point_and_the_front() {
        let points = [
            point("shadow-maps", "pcf", 64, 1.0, 8.0),
            point("shadow-maps", "pcf", 128, 2.0, 2.0),
            point("vertex-shadows", "", 4, 0.5, 20.0),
            point("shadow-volumes", "z-fail", 8, 4.0, 0.0),
        ];
        let svg = svg(&points, Axis::Time, "measured on <lavapipe>", true);
        assert_eq!(svg.matches("<circle").count(), points.len() + 3, "points and 3 legend dots");
        assert!(svg.contains("stroke-dasharray=\"5 4\""));
        assert!(svg.contains("measured on &lt;lavapipe&gt;"));
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(super::svg(&[], Axis::Memory, "", false).contains("</svg>"));
    }
}
