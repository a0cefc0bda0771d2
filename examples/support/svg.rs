//! A small, dependency-free SVG plot writer for the examples.
//!
//! Include it from an example with
//!
//! ```ignore
//! #[path = "support/svg.rs"]
//! mod svg;
//! ```
//!
//! and build figures of vertically stacked panels:
//!
//! ```ignore
//! let fig = svg::Figure::new(900.0, 600.0)
//!     .title("Dynamic transmission error")
//!     .panel(
//!         svg::Axes::new()
//!             .x_label("t [s]")
//!             .y_label("DTE [um]")
//!             .line("time-varying", &t, &dte)
//!             .dashed_line("+eta", &[t0, t1], &[20.0, 20.0]),
//!     )
//!     .panel(svg::Axes::new().log_y(true).line("spectrum", &f, &a));
//! fig.save("dte.svg")?;
//! ```
//!
//! Panels hold line series, scatter series (bifurcation diagrams: many small points) and
//! at most one heat map with a colour bar (a rattle map, with a threshold curve drawn
//! over it as a line). Non-finite points are skipped (lines break there), on a log axis
//! so are non-positive values; empty series and constant data give a valid, if plain, plot.
#![allow(dead_code)]

use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// Default series colours (the Tableau 10 palette).
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// Anchor colours of the heat-map colour scale (viridis), low to high.
const VIRIDIS: [(f64, f64, f64); 9] = [
    (68.0, 1.0, 84.0),
    (71.0, 44.0, 122.0),
    (59.0, 81.0, 139.0),
    (44.0, 113.0, 142.0),
    (33.0, 144.0, 141.0),
    (39.0, 173.0, 129.0),
    (92.0, 200.0, 99.0),
    (170.0, 220.0, 50.0),
    (253.0, 231.0, 37.0),
];

const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";
const FIGURE_TITLE_HEIGHT: f64 = 34.0;
const MARGIN_LEFT: f64 = 78.0;
const MARGIN_RIGHT: f64 = 24.0;
const MARGIN_TOP: f64 = 30.0;
const MARGIN_BOTTOM: f64 = 48.0;
const COLORBAR_SPACE: f64 = 90.0;
/// Pixels per tick label wanted along the x axis and along the y axis.
const X_TICK_SPACING: f64 = 90.0;
const Y_TICK_SPACING: f64 = 45.0;
/// Margin around the data, as a fraction of its span: above and below, and left and right
/// when dots are drawn.
const Y_MARGIN: f64 = 0.04;
const DOT_MARGIN: f64 = 0.02;

/// Number of ticks wanted over `pixels`.
fn tick_target(pixels: f64, spacing: f64) -> usize {
    ((pixels / spacing).floor() as usize).clamp(2, 10)
}

/// Style of a line series.
#[derive(Debug, Clone)]
pub struct LineStyle {
    /// CSS colour; `None` takes the next palette colour.
    pub color: Option<String>,
    /// Stroke width [px].
    pub width: f64,
    /// Dashed instead of solid.
    pub dashed: bool,
}

impl Default for LineStyle {
    fn default() -> Self {
        LineStyle {
            color: None,
            width: 1.5,
            dashed: false,
        }
    }
}

#[derive(Debug, Clone)]
enum Kind {
    Line { width: f64, dashed: bool },
    Scatter { radius: f64 },
}

#[derive(Debug, Clone)]
struct Series {
    name: String,
    x: Vec<f64>,
    y: Vec<f64>,
    color: Option<String>,
    kind: Kind,
}

#[derive(Debug, Clone)]
struct Heatmap {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    label: String,
}

/// One panel: axes with their series, an optional heat map, labels and ranges.
#[derive(Debug, Clone, Default)]
pub struct Axes {
    title: Option<String>,
    x_label: Option<String>,
    y_label: Option<String>,
    log_y: bool,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
    legend: bool,
    series: Vec<Series>,
    heatmap: Option<Heatmap>,
}

impl Axes {
    /// Empty axes with a legend (shown when a series has a name).
    pub fn new() -> Self {
        Axes {
            legend: true,
            ..Default::default()
        }
    }

    /// Panel title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Label of the x axis.
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = Some(label.into());
        self
    }

    /// Label of the y axis.
    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.y_label = Some(label.into());
        self
    }

    /// Logarithmic y axis (non-positive values are skipped).
    pub fn log_y(mut self, log: bool) -> Self {
        self.log_y = log;
        self
    }

    /// Fixed x range instead of the data's.
    pub fn x_range(mut self, min: f64, max: f64) -> Self {
        self.x_range = Some((min, max));
        self
    }

    /// Fixed y range instead of the data's.
    pub fn y_range(mut self, min: f64, max: f64) -> Self {
        self.y_range = Some((min, max));
        self
    }

    /// Show or hide the legend.
    pub fn legend(mut self, show: bool) -> Self {
        self.legend = show;
        self
    }

    /// A solid line in the next palette colour. Extra points of the longer slice are ignored.
    pub fn line(self, name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.styled_line(name, x, y, LineStyle::default())
    }

    /// A dashed line in the next palette colour.
    pub fn dashed_line(self, name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        let style = LineStyle {
            dashed: true,
            ..LineStyle::default()
        };
        self.styled_line(name, x, y, style)
    }

    /// A line with an explicit style.
    pub fn styled_line(
        mut self,
        name: impl Into<String>,
        x: &[f64],
        y: &[f64],
        style: LineStyle,
    ) -> Self {
        let n = x.len().min(y.len());
        self.series.push(Series {
            name: name.into(),
            x: x[..n].to_vec(),
            y: y[..n].to_vec(),
            color: style.color,
            kind: Kind::Line {
                width: style.width,
                dashed: style.dashed,
            },
        });
        self
    }

    /// Small dots (radius 1.2 px) in the next palette colour.
    pub fn scatter(self, name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.styled_scatter(name, x, y, None, 1.2)
    }

    /// Dots with an explicit colour and radius [px].
    pub fn styled_scatter(
        mut self,
        name: impl Into<String>,
        x: &[f64],
        y: &[f64],
        color: Option<&str>,
        radius: f64,
    ) -> Self {
        let n = x.len().min(y.len());
        self.series.push(Series {
            name: name.into(),
            x: x[..n].to_vec(),
            y: y[..n].to_vec(),
            color: color.map(str::to_owned),
            kind: Kind::Scatter { radius },
        });
        self
    }

    /// A heat map of `z` over the cell centres `x` and `y`, with a colour bar labelled
    /// `label`. `z` has `x.len() * y.len()` values with the y index fastest,
    /// `z[ix * y.len() + iy]`: the order of a `Grid` with the axes (x, y). Non-finite
    /// values are left blank. Replaces an earlier heat map of these axes.
    ///
    /// # Panics
    ///
    /// If `z.len() != x.len() * y.len()`.
    pub fn heatmap(mut self, x: &[f64], y: &[f64], z: &[f64], label: impl Into<String>) -> Self {
        assert_eq!(
            z.len(),
            x.len() * y.len(),
            "heat map needs x.len() * y.len() values"
        );
        self.heatmap = Some(Heatmap {
            x: x.to_vec(),
            y: y.to_vec(),
            z: z.to_vec(),
            label: label.into(),
        });
        self
    }
}

/// A figure: a title and panels stacked vertically, written as one SVG file.
#[derive(Debug, Clone)]
pub struct Figure {
    width: f64,
    height: f64,
    title: Option<String>,
    panels: Vec<Axes>,
}

impl Figure {
    /// An empty figure of `width` x `height` pixels (each at least 100).
    pub fn new(width: f64, height: f64) -> Self {
        let size = |v: f64| if v.is_finite() { v.max(100.0) } else { 100.0 };
        Figure {
            width: size(width),
            height: size(height),
            title: None,
            panels: Vec::new(),
        }
    }

    /// Figure title, above the panels.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Appends a panel below the existing ones.
    pub fn panel(mut self, axes: Axes) -> Self {
        self.panels.push(axes);
        self
    }

    /// Appends a panel below the existing ones (in place).
    pub fn add(&mut self, axes: Axes) {
        self.panels.push(axes);
    }

    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let mut out = String::new();
        let (w, h) = (self.width, self.height);
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="{FONT}">"#
        );
        let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let mut top = 0.0;
        if let Some(title) = &self.title {
            let _ = writeln!(
                out,
                r#"<text x="{:.1}" y="24" font-size="18" font-weight="bold" text-anchor="middle">{}</text>"#,
                w / 2.0,
                escape(title)
            );
            top = FIGURE_TITLE_HEIGHT;
        }
        let n = self.panels.len().max(1) as f64;
        let panel_height = (h - top) / n;
        for (i, axes) in self.panels.iter().enumerate() {
            let frame = Rect {
                x: 0.0,
                y: top + i as f64 * panel_height,
                w,
                h: panel_height,
            };
            draw_axes(&mut out, axes, frame, i);
        }
        out.push_str("</svg>\n");
        out
    }

    /// Writes the SVG document to `path`.
    pub fn save(&self, path: impl AsRef<Path>) -> io::Result<()> {
        std::fs::write(path, self.to_svg())
    }
}

#[derive(Debug, Clone, Copy)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

/// A linear map from data to pixels along one axis (on log10 values for a log axis).
#[derive(Debug, Clone, Copy)]
struct Scale {
    lo: f64,
    hi: f64,
    px_lo: f64,
    px_hi: f64,
    log: bool,
}

impl Scale {
    /// Data value to the axis' own coordinate (log10 on a log axis); `None` where the value
    /// cannot be shown.
    fn coord(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        if self.log {
            (v > 0.0).then(|| v.log10())
        } else {
            Some(v)
        }
    }

    /// Axis coordinate to pixels.
    fn px_of_coord(&self, c: f64) -> f64 {
        self.px_lo + (c - self.lo) / (self.hi - self.lo) * (self.px_hi - self.px_lo)
    }

    fn px(&self, v: f64) -> Option<f64> {
        self.coord(v).map(|c| self.px_of_coord(c))
    }
}

/// The range of the finite (and, on a log axis, positive) values, in axis coordinates.
fn data_range<'a>(values: impl Iterator<Item = &'a f64>, log: bool) -> Option<(f64, f64)> {
    let probe = Scale {
        lo: 0.0,
        hi: 1.0,
        px_lo: 0.0,
        px_hi: 1.0,
        log,
    };
    values
        .filter_map(|&v| probe.coord(v))
        .fold(None, |acc, c| match acc {
            None => Some((c, c)),
            Some((lo, hi)) => Some((lo.min(c), hi.max(c))),
        })
}

/// Widens a degenerate or missing range so that the axis is drawable.
fn padded(range: Option<(f64, f64)>, log: bool) -> (f64, f64) {
    match range {
        // Nothing to show: a unit range (one decade on a log axis).
        None => (0.0, 1.0),
        Some((lo, hi)) if hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) => {
            let d = if log {
                0.5
            } else if lo == 0.0 {
                1.0
            } else {
                0.1 * lo.abs()
            };
            (lo - d, hi + d)
        }
        Some((lo, hi)) => (lo, hi),
    }
}

/// Widens `(lo, hi)` by `fraction` of its span on both sides.
fn widened((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    let d = fraction * (hi - lo);
    (lo - d, hi + d)
}

/// Cell edges around the centres `c` (midpoints; the end cells mirror their neighbour).
fn cell_edges(c: &[f64]) -> Vec<f64> {
    match c.len() {
        0 => Vec::new(),
        1 => {
            let d = if c[0] == 0.0 { 0.5 } else { 0.05 * c[0].abs() };
            vec![c[0] - d, c[0] + d]
        }
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            for i in 0..n - 1 {
                e.push(0.5 * (c[i] + c[i + 1]));
            }
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

/// "Nice" tick positions (1, 2, 2.5, 5 times a power of ten) covering `[lo, hi]`, about
/// `target` of them and at least two where the range allows, and their spacing.
fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || span.is_infinite() {
        return (vec![lo], 1.0);
    }
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    // Candidate steps from fine to coarse; start at the first not finer than `raw`, and go
    // finer again while fewer than two ticks fall in the range.
    let steps: Vec<f64> = [0.5, 1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .collect();
    let mut i = steps
        .iter()
        .position(|&s| s >= raw)
        .unwrap_or(steps.len() - 1);
    loop {
        let step = steps[i];
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        if last > first || i == 0 {
            let ticks = (first..=last)
                .map(|k| {
                    let v = k as f64 * step;
                    if v.abs() < 1e-9 * step { 0.0 } else { v }
                })
                .collect();
            return (ticks, step);
        }
        i -= 1;
    }
}

/// Ticks of a log axis whose coordinates are `[lo, hi]` in log10: decades, or 1-2-5 within
/// a decade span too short to show two decades.
fn log_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let (a, b) = (lo.floor() as i32, hi.ceil() as i32);
    let decades: Vec<f64> = (a..=b)
        .map(|k| k as f64)
        .filter(|&c| c >= lo - 1e-9 && c <= hi + 1e-9)
        .collect();
    let step = ((b - a) as usize).div_ceil(target.max(1)).max(1);
    if decades.len() >= 2 {
        return decades.into_iter().step_by(step).collect();
    }
    let mut ticks = Vec::new();
    for k in a..=b {
        for m in [1.0, 2.0, 5.0] {
            let c = k as f64 + f64::log10(m);
            if c >= lo - 1e-9 && c <= hi + 1e-9 {
                ticks.push(c);
            }
        }
    }
    ticks
}

/// Decimal digits needed to write multiples of `step` (one more for steps like 2.5).
fn decimals_of(step: f64) -> i32 {
    let mut decimals = -step.log10().floor() as i32;
    let scaled = step * 10f64.powi(decimals);
    if (scaled - scaled.round()).abs() > 1e-6 {
        decimals += 1;
    }
    decimals
}

/// A tick label for `v` on a linear axis with tick spacing `step`: plain decimals for
/// moderate magnitudes, else scientific with as many digits as the spacing needs.
fn format_tick(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let exponent = a.log10().floor() as i32;
        let digits = (exponent + decimals_of(step)).clamp(0, 6) as usize;
        let text = format!("{v:.digits$e}");
        // Drop trailing zeros of the mantissa: 1.50e-6 -> 1.5e-6, 1.0e-6 -> 1e-6.
        return match text.split_once('e') {
            Some((mantissa, exp)) if mantissa.contains('.') => {
                let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
                format!("{mantissa}e{exp}")
            }
            _ => text,
        };
    }
    let decimals = decimals_of(step).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A tick label for the log10 coordinate `c`.
fn format_log_tick(c: f64) -> String {
    let k = (c + 1e-9).floor();
    let v = (10f64.powf(c - k)).round() * 10f64.powf(k);
    if (-2.0..=4.0).contains(&k) {
        format_tick(v, 10f64.powf(k))
    } else {
        let m = (10f64.powf(c - k)).round();
        if m == 1.0 {
            format!("1e{k}")
        } else {
            format!("{m}e{k}")
        }
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn viridis(t: f64) -> String {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

fn draw_axes(out: &mut String, axes: &Axes, frame: Rect, index: usize) {
    let right = MARGIN_RIGHT
        + if axes.heatmap.is_some() {
            COLORBAR_SPACE
        } else {
            0.0
        };
    let top = MARGIN_TOP;
    let plot = Rect {
        x: frame.x + MARGIN_LEFT,
        y: frame.y + top,
        w: (frame.w - MARGIN_LEFT - right).max(10.0),
        h: (frame.h - top - MARGIN_BOTTOM).max(10.0),
    };

    // Ranges: explicit ones win, else the data's (heat map cells included).
    let heat_x_edges = axes.heatmap.as_ref().map(|m| cell_edges(&m.x));
    let heat_y_edges = axes.heatmap.as_ref().map(|m| cell_edges(&m.y));
    let xs = axes
        .series
        .iter()
        .flat_map(|s| s.x.iter())
        .chain(heat_x_edges.iter().flatten());
    let ys = axes
        .series
        .iter()
        .flat_map(|s| s.y.iter())
        .chain(heat_y_edges.iter().flatten());
    // Data ranges get a margin so that nothing sits on the frame, except where a heat map
    // fills the plot; lines run to the left and right edges, dots do not.
    let has_heatmap = axes.heatmap.is_some();
    let has_dots = axes
        .series
        .iter()
        .any(|s| matches!(s.kind, Kind::Scatter { .. }));
    let x_margin = if has_dots && !has_heatmap {
        DOT_MARGIN
    } else {
        0.0
    };
    let y_margin = if has_heatmap { 0.0 } else { Y_MARGIN };
    let x_range = match axes.x_range {
        Some(r) if r.0.is_finite() && r.1.is_finite() && r.1 > r.0 => r,
        _ => widened(padded(data_range(xs, false), false), x_margin),
    };
    let y_range = match axes.y_range {
        Some((lo, hi)) if axes.log_y && lo > 0.0 && hi > lo && hi.is_finite() => {
            (lo.log10(), hi.log10())
        }
        Some(r) if !axes.log_y && r.0.is_finite() && r.1.is_finite() && r.1 > r.0 => r,
        _ => widened(padded(data_range(ys, axes.log_y), axes.log_y), y_margin),
    };
    let sx = Scale {
        lo: x_range.0,
        hi: x_range.1,
        px_lo: plot.x,
        px_hi: plot.x + plot.w,
        log: false,
    };
    let sy = Scale {
        lo: y_range.0,
        hi: y_range.1,
        px_lo: plot.y + plot.h,
        px_hi: plot.y,
        log: axes.log_y,
    };

    // Title.
    if let Some(title) = &axes.title {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="14" font-weight="bold" text-anchor="middle">{}</text>"#,
            plot.x + plot.w / 2.0,
            plot.y - 10.0,
            escape(title)
        );
    }

    // Grid lines and ticks.
    let (x_ticks, x_step) = nice_ticks(sx.lo, sx.hi, tick_target(plot.w, X_TICK_SPACING));
    let y_target = tick_target(plot.h, Y_TICK_SPACING);
    let y_ticks: Vec<(f64, String)> = if axes.log_y {
        log_ticks(sy.lo, sy.hi, y_target)
            .into_iter()
            .map(|c| (c, format_log_tick(c)))
            .collect()
    } else {
        let (t, step) = nice_ticks(sy.lo, sy.hi, y_target);
        t.into_iter().map(|v| (v, format_tick(v, step))).collect()
    };
    let _ = writeln!(out, r##"<g stroke="#e0e0e0" stroke-width="1">"##);
    for &v in &x_ticks {
        let px = sx.px_of_coord(v);
        let _ = writeln!(
            out,
            r#"<line x1="{px:.2}" y1="{:.2}" x2="{px:.2}" y2="{:.2}"/>"#,
            plot.y,
            plot.y + plot.h
        );
    }
    for (c, _) in &y_ticks {
        let py = sy.px_of_coord(*c);
        let _ = writeln!(
            out,
            r#"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}"/>"#,
            plot.x,
            plot.x + plot.w
        );
    }
    out.push_str("</g>\n");

    // Plot content, clipped to the plot area.
    let clip = format!("clip{index}");
    let _ = writeln!(
        out,
        r#"<clipPath id="{clip}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
        plot.x, plot.y, plot.w, plot.h
    );
    let _ = writeln!(out, r#"<g clip-path="url(#{clip})">"#);
    let mut z_range = None;
    if let Some(map) = &axes.heatmap {
        z_range = Some(draw_heatmap(
            out,
            map,
            heat_x_edges.as_deref().unwrap_or(&[]),
            heat_y_edges.as_deref().unwrap_or(&[]),
            &sx,
            &sy,
        ));
    }
    let mut colors = Vec::with_capacity(axes.series.len());
    for (i, s) in axes.series.iter().enumerate() {
        let color = s
            .color
            .clone()
            .unwrap_or_else(|| PALETTE[i % PALETTE.len()].to_owned());
        draw_series(out, s, &color, &sx, &sy);
        colors.push(color);
    }
    out.push_str("</g>\n");

    // Frame, tick marks and labels.
    let _ = writeln!(
        out,
        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="black" stroke-width="1"/>"#,
        plot.x, plot.y, plot.w, plot.h
    );
    let _ = writeln!(out, r#"<g font-size="11" fill="black">"#);
    for &v in &x_ticks {
        let px = sx.px_of_coord(v);
        let y0 = plot.y + plot.h;
        let _ = writeln!(
            out,
            r#"<line x1="{px:.2}" y1="{y0:.2}" x2="{px:.2}" y2="{:.2}" stroke="black"/><text x="{px:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            y0 + 5.0,
            y0 + 18.0,
            escape(&format_tick(v, x_step))
        );
    }
    for (c, label) in &y_ticks {
        let py = sy.px_of_coord(*c);
        let _ = writeln!(
            out,
            r#"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}" stroke="black"/><text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            plot.x - 5.0,
            plot.x,
            plot.x - 8.0,
            py + 4.0,
            escape(label)
        );
    }
    out.push_str("</g>\n");
    if let Some(label) = &axes.x_label {
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{:.2}" font-size="12" text-anchor="middle">{}</text>"#,
            plot.x + plot.w / 2.0,
            plot.y + plot.h + 38.0,
            escape(label)
        );
    }
    if let Some(label) = &axes.y_label {
        let (x, y) = (frame.x + 16.0, plot.y + plot.h / 2.0);
        let _ = writeln!(
            out,
            r#"<text x="{x:.2}" y="{y:.2}" font-size="12" text-anchor="middle" transform="rotate(-90 {x:.2} {y:.2})">{}</text>"#,
            escape(label)
        );
    }

    if let (Some(map), Some(z)) = (&axes.heatmap, z_range) {
        draw_colorbar(out, map, z, plot);
    }
    if axes.legend {
        draw_legend(out, axes, &colors, plot);
    }
}

fn draw_series(out: &mut String, s: &Series, color: &str, sx: &Scale, sy: &Scale) {
    match s.kind {
        Kind::Line { width, dashed } => {
            let mut d = String::new();
            let mut pen_down = false;
            for (&x, &y) in s.x.iter().zip(&s.y) {
                match (sx.px(x), sy.px(y)) {
                    (Some(px), Some(py)) => {
                        let _ = write!(d, "{}{px:.2} {py:.2} ", if pen_down { "L" } else { "M" });
                        pen_down = true;
                    }
                    _ => pen_down = false,
                }
            }
            if d.is_empty() {
                return;
            }
            let dash = if dashed {
                r#" stroke-dasharray="6 4""#
            } else {
                ""
            };
            let _ = writeln!(
                out,
                r#"<path d="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linejoin="round"{dash}/>"#,
                d.trim_end(),
                escape(color)
            );
        }
        Kind::Scatter { radius } => {
            let _ = writeln!(out, r#"<g fill="{}">"#, escape(color));
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if let (Some(px), Some(py)) = (sx.px(x), sy.px(y)) {
                    let _ = writeln!(
                        out,
                        r#"<circle cx="{px:.1}" cy="{py:.1}" r="{radius:.2}"/>"#
                    );
                }
            }
            out.push_str("</g>\n");
        }
    }
}

/// Draws the cells and returns the colour scale's range.
fn draw_heatmap(
    out: &mut String,
    map: &Heatmap,
    x_edges: &[f64],
    y_edges: &[f64],
    sx: &Scale,
    sy: &Scale,
) -> (f64, f64) {
    let (lo, hi) = padded(data_range(map.z.iter(), false), false);
    let ny = map.y.len();
    for ix in 0..map.x.len() {
        for iy in 0..ny {
            let z = map.z[ix * ny + iy];
            if !z.is_finite() {
                continue;
            }
            let corners = (
                sx.px(x_edges[ix]),
                sx.px(x_edges[ix + 1]),
                sy.px(y_edges[iy]),
                sy.px(y_edges[iy + 1]),
            );
            if let (Some(x0), Some(x1), Some(y0), Some(y1)) = corners {
                // Overlap by a fraction of a pixel so no seams show between cells.
                let _ = writeln!(
                    out,
                    r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{}"/>"#,
                    x0.min(x1),
                    y0.min(y1),
                    (x1 - x0).abs() + 0.5,
                    (y1 - y0).abs() + 0.5,
                    viridis((z - lo) / (hi - lo))
                );
            }
        }
    }
    (lo, hi)
}

fn draw_colorbar(out: &mut String, map: &Heatmap, (lo, hi): (f64, f64), plot: Rect) {
    let x = plot.x + plot.w + 16.0;
    let w = 16.0;
    let steps = 64;
    let dh = plot.h / steps as f64;
    for i in 0..steps {
        let t = (i as f64 + 0.5) / steps as f64;
        let y = plot.y + plot.h - (i + 1) as f64 * dh;
        let _ = writeln!(
            out,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{:.2}" fill="{}"/>"#,
            dh + 0.5,
            viridis(t)
        );
    }
    let _ = writeln!(
        out,
        r#"<rect x="{x:.2}" y="{:.2}" width="{w:.2}" height="{:.2}" fill="none" stroke="black"/>"#,
        plot.y, plot.h
    );
    let (ticks, step) = nice_ticks(lo, hi, tick_target(plot.h, Y_TICK_SPACING));
    for v in ticks {
        let py = plot.y + plot.h - (v - lo) / (hi - lo) * plot.h;
        let _ = writeln!(
            out,
            r#"<line x1="{:.2}" y1="{py:.2}" x2="{:.2}" y2="{py:.2}" stroke="black"/><text x="{:.2}" y="{:.2}" font-size="11">{}</text>"#,
            x + w,
            x + w + 4.0,
            x + w + 6.0,
            py + 4.0,
            escape(&format_tick(v, step))
        );
    }
    if !map.label.is_empty() {
        let (lx, ly) = (x + w + 62.0, plot.y + plot.h / 2.0);
        let _ = writeln!(
            out,
            r#"<text x="{lx:.2}" y="{ly:.2}" font-size="12" text-anchor="middle" transform="rotate(-90 {lx:.2} {ly:.2})">{}</text>"#,
            escape(&map.label)
        );
    }
}

fn draw_legend(out: &mut String, axes: &Axes, colors: &[String], plot: Rect) {
    let entries: Vec<(usize, &Series)> = axes
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .collect();
    if entries.is_empty() {
        return;
    }
    let longest = entries
        .iter()
        .map(|(_, s)| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let (row, pad) = (16.0, 6.0);
    let w = 36.0 + 6.5 * longest as f64 + pad;
    let h = row * entries.len() as f64 + pad;
    let x0 = plot.x + plot.w - w - 8.0;
    let y0 = plot.y + 8.0;
    let _ = writeln!(
        out,
        r##"<g font-size="11"><rect x="{x0:.2}" y="{y0:.2}" width="{w:.2}" height="{h:.2}" fill="white" fill-opacity="0.85" stroke="#999"/>"##
    );
    for (row_index, (i, s)) in entries.iter().enumerate() {
        let y = y0 + pad / 2.0 + row * (row_index as f64 + 0.5);
        let color = escape(&colors[*i]);
        match s.kind {
            Kind::Line { width, dashed } => {
                let dash = if dashed {
                    r#" stroke-dasharray="6 4""#
                } else {
                    ""
                };
                let _ = writeln!(
                    out,
                    r#"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{color}" stroke-width="{width:.2}"{dash}/>"#,
                    x0 + pad,
                    x0 + pad + 22.0
                );
            }
            Kind::Scatter { .. } => {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.2}" cy="{y:.2}" r="3" fill="{color}"/>"#,
                    x0 + pad + 11.0
                );
            }
        }
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{:.2}">{}</text>"#,
            x0 + pad + 28.0,
            y + 4.0,
            escape(&s.name)
        );
    }
    out.push_str("</g>\n");
}
