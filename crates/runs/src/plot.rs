//! Line charts with plotters, written as PNG and SVG side by side.
//!
//! A figure is a row (or 2×2 grid) of [`Panel`]s, each a set of labelled [`Series`]. Log axes
//! are drawn by plotting log₁₀ of the data, with the axis label saying so. Titles, axis labels
//! and legends are set by [`markup`](crate::markup) (sub- and superscripts, DejaVu Sans with
//! STIX General for the glyphs it lacks, both embedded). A panel may have a second x axis on
//! top ([`TopAxis`]) for the series marked `top`. A series whose points carry absolute errors
//! is drawn with vertical error bars.
//!
//! Lines are clipped to their plot area, cut where they turn back sharply (plotters' joins
//! of thick lines overshoot there) and dashed here, in pixels. The SVG is drawn
//! [`SVG_SCALE`] times larger and shown at the PNG's size through its `viewBox`, so its
//! coordinates have sub-pixel precision. The legend goes into the corner of the plot area
//! that no series crosses, else to the right of it.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::CliError;
use crate::markup;

static REGISTER: Once = Once::new();

/// The SVG is drawn at this multiple of the PNG's size and scaled back by its viewBox:
/// coordinates to 1/8 pixel.
pub const SVG_SCALE: u32 = 8;

/// The line pattern of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dash {
    /// Continuous.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash, dot.
    DotDashed,
    /// Dash and three dots (the paper's "dot-dot-dot dashed").
    DotDotDotDashed,
}

impl Dash {
    /// On/off lengths in pixels at scale 1 (empty: solid).
    fn pattern(self) -> &'static [f64] {
        match self {
            Self::Solid => &[],
            Self::Dashed => &[9.0, 5.0],
            Self::Dotted => &[2.0, 4.0],
            Self::DotDashed => &[9.0, 4.0, 2.0, 4.0],
            Self::DotDotDotDashed => &[9.0, 4.0, 2.0, 4.0, 2.0, 4.0, 2.0, 4.0],
        }
    }
}

/// One curve, or one shaded band.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// (x, y) in data units (for a band: its upper edge).
    pub points: Vec<(f64, f64)>,
    /// A shaded band between `points` and this lower edge (same x values), drawn translucent
    /// and without an outline.
    pub band: Option<Vec<(f64, f64)>>,
    /// Colour index into the palette; `None` is black.
    pub color: Option<usize>,
    /// Line pattern.
    pub dash: Dash,
    /// Drawn thin and pale (a comparison behind the main curves).
    pub faint: bool,
    /// Plotted against the panel's top x axis ([`Panel::top_x`]).
    pub top: bool,
    /// Absolute error of each point's y (same length as `points`; `None` where it has none):
    /// drawn as a vertical bar y ± error.
    pub errors: Option<Errors>,
}

/// Absolute errors of a series' y values, one per point (`None`: that point has none).
pub type Errors = Vec<Option<f64>>;

impl Series {
    /// Stroke colour and width at `scale`.
    fn stroke(&self, scale: u32) -> ShapeStyle {
        let c = color(self.color);
        if self.faint {
            ShapeStyle::from(c.mix(0.6)).stroke_width(scale)
        } else {
            ShapeStyle::from(c).stroke_width(2 * scale)
        }
    }
}

/// One set of axes.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the axes.
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// Plot log₁₀ x.
    pub log_x: bool,
    /// Plot log₁₀ y.
    pub log_y: bool,
    /// Scale the y axis to the points between this quantile and its complement; the curves
    /// beyond are clipped (for profiles that diverge at the centre).
    pub clip_quantile: Option<f64>,
    /// The y axis spans at least this range (data units, before the log): a paper's range.
    pub y_range: Option<(f64, f64)>,
    /// A second x axis along the top, for the series marked `top`.
    pub top_x: Option<TopAxis>,
    /// The curves.
    pub series: Vec<Series>,
}

/// The top x axis of a panel: its own variable and range, the y axis shared.
#[derive(Debug, Clone, Default)]
pub struct TopAxis {
    /// Axis label, with units.
    pub label: String,
    /// Plot log₁₀ of it.
    pub log: bool,
}

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

fn color(i: Option<usize>) -> RGBColor {
    i.map_or(BLACK, |i| PALETTE[i % PALETTE.len()])
}

/// Write `stem.png` and `stem.svg` holding `panels`.
pub fn render(stem: &Path, title: &str, panels: &[Panel]) -> Result<Vec<PathBuf>, CliError> {
    REGISTER.call_once(|| {
        // The embedded fonts are valid TrueType (markup's tests); a failure would only lose
        // the text.
        let _ = plotters::style::register_font(
            markup::MAIN_FAMILY,
            FontStyle::Normal,
            markup::MAIN_FONT,
        );
        let _ = plotters::style::register_font(
            markup::FALLBACK_FAMILY,
            FontStyle::Normal,
            markup::FALLBACK_FONT,
        );
    });
    let (cols, rows) = match panels.len() {
        4 => (2, 2),
        n => (n.max(1), 1),
    };
    let size = (
        (560 * cols as u32).max(800),
        440 * rows as u32 + if title.is_empty() { 0 } else { 40 },
    );
    let with = |suffix: String| {
        let mut p = stem.as_os_str().to_owned();
        p.push(suffix);
        PathBuf::from(p)
    };
    let png = with(".png".into());
    let svg = with(".svg".into());
    // drawn under a temporary name (keeping the extension the bitmap encoder goes by), then
    // renamed into place, like every other output file
    let tmp = |ext: &str| with(format!(".tmp{}.{ext}", std::process::id()));
    let (png_tmp, svg_tmp) = (tmp("png"), tmp("svg"));
    {
        let root = BitMapBackend::new(&png_tmp, size).into_drawing_area();
        draw_all(&root, title, panels, cols, rows, 1).map_err(|e| CliError::output(&png, e))?;
        root.present().map_err(|e| CliError::output(&png, e))?;
    }
    let mut text = String::new();
    {
        let big = (size.0 * SVG_SCALE, size.1 * SVG_SCALE);
        let root = SVGBackend::with_string(&mut text, big).into_drawing_area();
        draw_all(&root, title, panels, cols, rows, SVG_SCALE)
            .map_err(|e| CliError::output(&svg, e))?;
        root.present().map_err(|e| CliError::output(&svg, e))?;
    }
    let text = shown_at(&text, size);
    std::fs::write(&svg_tmp, text).map_err(|e| CliError::io(&svg, "writing the figure", &e))?;
    for (from, to) in [(&png_tmp, &png), (&svg_tmp, &svg)] {
        std::fs::rename(from, to)
            .map_err(|e| CliError::io(to, "moving the drawn figure into place", &e))?;
    }
    Ok(vec![png, svg])
}

/// The SVG text with its displayed size set to `size`, its viewBox left at the drawn size.
fn shown_at(svg: &str, size: (u32, u32)) -> String {
    let (w, h) = (size.0 * SVG_SCALE, size.1 * SVG_SCALE);
    svg.replacen(
        &format!("<svg width=\"{w}\" height=\"{h}\""),
        &format!("<svg width=\"{}\" height=\"{}\"", size.0, size.1),
        1,
    )
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_all<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    cols: usize,
    rows: usize,
    scale: u32,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let body = if title.is_empty() {
        root.clone()
    } else {
        // the largest size up to 24 px at which the title fits the figure's width
        let (w, _) = root.dim_in_pixel();
        let width = f64::from(w) * 0.96;
        let mut size = 24;
        while size > 10 && markup::width(title, f64::from(size * scale)) > width {
            size -= 1;
        }
        let (top, body) = root.split_vertically(40 * scale);
        let at = (w as i32 / 2, 20 * scale as i32);
        label(
            &top,
            title,
            f64::from(size * scale),
            at,
            HPos::Center,
            false,
        )?;
        body
    };
    for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
        draw_panel(area, panel, scale)?;
    }
    Ok(())
}

/// Draw the marked-up label `text` at `size` with its anchor `h` (left, centre or right end)
/// and its vertical middle at `at`; `vertical`: reading upwards (a y-axis label).
fn label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    at: (i32, i32),
    h: HPos,
    vertical: bool,
) -> DrawResult<DB> {
    /// The baseline lies this fraction of the size below the middle of the capitals.
    const MIDDLE_TO_BASELINE: f64 = 0.31;
    let (runs, width) = markup::layout(text, size);
    let start = match h {
        HPos::Left => 0.0,
        HPos::Center => -width / 2.0,
        HPos::Right => -width,
    };
    for r in runs {
        // the run's top-left in the label's frame (plotters puts the baseline half the size
        // below a text's top)
        let (u, v) = (
            start + r.x,
            MIDDLE_TO_BASELINE * size + r.baseline - r.size / 2.0,
        );
        let (dx, dy) = if vertical { (v, -u) } else { (u, v) };
        if let Some(len) = r.bar {
            // a bar from (u, baseline) along the text
            let y = r.baseline + MIDDLE_TO_BASELINE * size;
            let at_px = |t: f64| {
                let (du, dv) = (start + r.x + t, y);
                let (dx, dy) = if vertical { (dv, -du) } else { (du, dv) };
                (at.0 + dx.round() as i32, at.1 + dy.round() as i32)
            };
            let width = (markup::BAR_THICKNESS * r.size).round().max(1.0) as u32;
            let style = ShapeStyle::from(BLACK).stroke_width(width);
            area.draw(&PathElement::new([at_px(0.0), at_px(len)], style))?;
            continue;
        }
        let mut style = TextStyle::from((markup::family(r.font), r.size).into_font())
            .pos(Pos::new(HPos::Left, VPos::Top));
        if vertical {
            style = style.transform(FontTransform::Rotate270);
        }
        let pos = (at.0 + dx.round() as i32, at.1 + dy.round() as i32);
        area.draw(&Text::new(r.text, pos, style))?;
    }
    Ok(())
}

fn transform(v: f64, log: bool) -> Option<f64> {
    let t = if log {
        (v > 0.0).then(|| v.log10())?
    } else {
        v
    };
    t.is_finite().then_some(t)
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.04 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// An axis-aligned box [x0, x1] × [y0, y1].
#[derive(Debug, Clone, Copy)]
struct Rect {
    x: (f64, f64),
    y: (f64, f64),
}

/// The part of segment a → b inside `r` (Liang–Barsky), as parameters 0 ≤ t0 ≤ t1 ≤ 1.
fn clip_segment(a: (f64, f64), b: (f64, f64), r: Rect) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - r.x.0),
        (dx, r.x.1 - a.0),
        (-dy, a.1 - r.y.0),
        (dy, r.y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// The pieces of the polyline `points` inside `r` (a piece ends where the line leaves).
fn clip_polyline(points: &[(f64, f64)], r: Rect) -> Vec<Vec<(f64, f64)>> {
    let lerp =
        |a: (f64, f64), b: (f64, f64), t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        match clip_segment(a, b, r) {
            Some((t0, t1)) => {
                if t0 > 0.0 || current.is_empty() {
                    if current.len() > 1 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(lerp(a, b, t0));
                }
                current.push(lerp(a, b, t1));
                if t1 < 1.0 {
                    pieces.push(std::mem::take(&mut current));
                }
            }
            None => {
                if current.len() > 1 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

/// Pixel polyline without repeated pixels, cut at turns sharper than 120° (where the joins of
/// plotters' thick lines would shoot out of the curve).
fn pixel_pieces(points: impl Iterator<Item = (i32, i32)>) -> Vec<Vec<(i32, i32)>> {
    /// cos of the largest turn drawn as one join.
    const SHARPEST_COS: f64 = -0.5;
    let mut pieces = Vec::new();
    let mut current: Vec<(i32, i32)> = Vec::new();
    for p in points {
        if current.last() == Some(&p) {
            continue;
        }
        if let [.., a, b] = current[..] {
            let u = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
            let v = (f64::from(p.0 - b.0), f64::from(p.1 - b.1));
            let cos = (u.0 * v.0 + u.1 * v.1) / (u.0.hypot(u.1) * v.0.hypot(v.1));
            if cos < SHARPEST_COS {
                pieces.push(std::mem::replace(&mut current, vec![b]));
            }
        }
        current.push(p);
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

/// `piece` cut into its "on" stretches by the pattern `on_off` (pixels, alternating).
fn dashed(piece: &[(i32, i32)], on_off: &[f64]) -> Vec<Vec<(i32, i32)>> {
    if on_off.is_empty() {
        return vec![piece.to_vec()];
    }
    let at = |a: (i32, i32), b: (i32, i32), t: f64| {
        (
            (f64::from(a.0) + t * f64::from(b.0 - a.0)).round() as i32,
            (f64::from(a.1) + t * f64::from(b.1 - a.1)).round() as i32,
        )
    };
    let mut out = Vec::new();
    let (mut k, mut left) = (0usize, on_off[0]);
    let mut current = vec![piece[0]];
    for w in piece.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1));
        let mut done = 0.0;
        while len - done > left {
            done += left;
            let p = at(a, b, done / len);
            if k % 2 == 0 {
                current.push(p);
                out.push(std::mem::take(&mut current));
            } else {
                current = vec![p];
            }
            k = (k + 1) % on_off.len();
            left = on_off[k];
        }
        left -= len - done;
        if k % 2 == 0 {
            current.push(b);
        }
    }
    if k % 2 == 0 && current.len() > 1 {
        out.push(current);
    }
    out
}

/// A tick label with as many digits as the axis span needs, in exponent form for tiny or
/// huge spans.
fn tick(v: f64, span: f64) -> String {
    // a tick at rounding distance from zero (the axis range's float arithmetic) is zero
    let v = if v.abs() < 1e-9 * span { 0.0 } else { v };
    if span > 0.0 && !(1e-2..1e5).contains(&span) {
        return format!("{v:.1e}");
    }
    let digits = if span > 0.0 {
        (1.0 - span.log10().floor()).clamp(0.0, 4.0) as usize
    } else {
        2
    };
    format!("{v:.digits$}")
}

/// Round values (1, 2 or 5 times a power of ten apart, 4 to 10 of them) in [lo, hi].
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return Vec::new();
    }
    let unit = 10_f64.powf((span / 10.0).log10().ceil());
    let step = [0.1, 0.2, 0.5, 1.0]
        .into_iter()
        .map(|f| f * unit)
        .find(|s| span / s <= 10.0)
        .unwrap_or(unit);
    // (an end at rounding distance from a tick keeps it)
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A polyline in plot coordinates.
type Line = Vec<(f64, f64)>;

/// A series in plot coordinates (log applied), broken where a point has no finite value.
struct Prepared<'a> {
    series: &'a Series,
    /// Runs of consecutive valid points.
    runs: Vec<Vec<(f64, f64)>>,
    /// Upper and lower edge of a band.
    band: Option<(Line, Line)>,
    /// Error bars (x, lower end, upper end); a lower end below a log axis's zero is −∞.
    bars: Vec<(f64, f64, f64)>,
}

impl Prepared<'_> {
    /// Every x, y in plot coordinates (the bars' finite ends included).
    fn values(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let band = self.band.iter().flat_map(|(u, l)| u.iter().chain(l));
        let bars = self
            .bars
            .iter()
            .flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)])
            .filter(|v| v.1.is_finite());
        self.runs.iter().flatten().chain(band).copied().chain(bars)
    }

    /// Move x from the range `from` of the top axis onto the range `to` of the bottom one.
    fn onto(&mut self, from: (f64, f64), to: (f64, f64)) {
        let f = |x: f64| to.0 + (x - from.0) / (from.1 - from.0) * (to.1 - to.0);
        for p in self.runs.iter_mut().flatten() {
            p.0 = f(p.0);
        }
        if let Some((u, l)) = &mut self.band {
            for p in u.iter_mut().chain(l.iter_mut()) {
                p.0 = f(p.0);
            }
        }
        for b in &mut self.bars {
            b.0 = f(b.0);
        }
    }
}

fn prepare<'a>(s: &'a Series, log_x: bool, log_y: bool) -> Prepared<'a> {
    let t = |&(x, y): &(f64, f64)| Some((transform(x, log_x)?, transform(y, log_y)?));
    let bars = s
        .errors
        .iter()
        .flat_map(|e| s.points.iter().zip(e))
        .filter_map(|(&(x, y), e)| {
            let e = e.filter(|e| e.is_finite() && *e > 0.0)?;
            let x = transform(x, log_x)?;
            let hi = transform(y + e, log_y)?;
            let lo = transform(y - e, log_y).unwrap_or(f64::NEG_INFINITY);
            transform(y, log_y).map(|_| (x, lo, hi))
        })
        .collect();
    let mut runs = vec![Vec::new()];
    for p in &s.points {
        match t(p) {
            Some(q) => runs.last_mut().map_or((), |r| r.push(q)),
            None => runs.push(Vec::new()),
        }
    }
    runs.retain(|r| !r.is_empty());
    let band = s.band.as_ref().map(|lower| {
        let pair: Vec<((f64, f64), (f64, f64))> = s
            .points
            .iter()
            .zip(lower)
            .filter_map(|(u, l)| Some((t(u)?, t(l)?)))
            .collect();
        pair.into_iter().unzip()
    });
    Prepared {
        series: s,
        runs,
        band,
        bars,
    }
}

/// Legend geometry in pixels at the panel's scale.
struct Legend {
    rows: Vec<(String, ShapeStyle, Dash)>,
    width: i32,
    row_height: i32,
    sample: i32,
    pad: i32,
}

impl Legend {
    fn height(&self) -> i32 {
        self.row_height * self.rows.len() as i32 + self.pad
    }
}

fn legend(series: &[Series], font_size: f64, scale: u32) -> Option<Legend> {
    let rows: Vec<(String, ShapeStyle, Dash)> = series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| (s.label.clone(), s.stroke(scale), s.dash))
        .collect();
    let scale = scale as i32;
    if rows.is_empty() {
        return None;
    }
    let text_w = rows
        .iter()
        .map(|r| markup::width(&r.0, font_size).ceil() as i32)
        .max()
        .unwrap_or(0);
    let (sample, pad) = (30 * scale, 6 * scale);
    Some(Legend {
        width: sample + 3 * pad + text_w,
        row_height: 16 * scale,
        sample,
        pad,
        rows,
    })
}

/// Whether any drawn series crosses the pixel box `r`.
fn crosses(prepared: &[Prepared], to_px: &dyn Fn((f64, f64)) -> (f64, f64), r: Rect) -> bool {
    let edges = prepared.iter().flat_map(|p| {
        let band = p.band.iter().flat_map(|(u, l)| [u.clone(), l.clone()]);
        let bars = p
            .bars
            .iter()
            .map(|&(x, lo, hi)| vec![(x, lo.max(-1e300)), (x, hi)]);
        p.runs.iter().cloned().chain(band).chain(bars)
    });
    for line in edges {
        let px: Vec<(f64, f64)> = line.into_iter().map(to_px).collect();
        if px
            .iter()
            .any(|&q| q.0 >= r.x.0 && q.0 <= r.x.1 && q.1 >= r.y.0 && q.1 <= r.y.1)
            || px.windows(2).any(|w| clip_segment(w[0], w[1], r).is_some())
        {
            return true;
        }
    }
    false
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    scale: u32,
) -> DrawResult<DB> {
    let s = scale as i32;
    let top_log = p.top_x.as_ref().is_some_and(|t| t.log);
    let mut prepared: Vec<Prepared> = p
        .series
        .iter()
        .map(|q| prepare(q, if q.top { top_log } else { p.log_x }, p.log_y))
        .collect();
    let xs = |top: bool| {
        let v: Vec<f64> = prepared
            .iter()
            .filter(|q| q.series.top == top)
            .flat_map(|q| q.values().map(|v| v.0).collect::<Vec<_>>())
            .collect();
        range(v.into_iter())
    };
    let (x0, x1) = xs(false);
    let top_range = p.top_x.as_ref().map(|_| xs(true));
    if let Some(t) = top_range {
        for q in prepared.iter_mut().filter(|q| q.series.top) {
            q.onto(t, (x0, x1));
        }
    }
    let ys = || prepared.iter().flat_map(|q| q.values().map(|v| v.1));
    let paper = p
        .y_range
        .and_then(|(lo, hi)| Some((transform(lo, p.log_y)?, transform(hi, p.log_y)?)));
    let (y0, mut y1) = match (p.clip_quantile, paper) {
        (_, Some(r)) => r,
        (Some(q), None) => {
            let mut v: Vec<f64> = ys().collect();
            v.sort_by(f64::total_cmp);
            let at = |f: f64| {
                v.get(((v.len() as f64 - 1.0) * f).round() as usize)
                    .copied()
            };
            range([at(q), at(1.0 - q)].into_iter().flatten())
        }
        (None, None) => range(ys()),
    };
    let axis_text = |l: &str, log: bool| {
        if log {
            format!("log₁₀ {l}")
        } else {
            l.to_string()
        }
    };
    let legend_size = f64::from(12 * scale);
    let legend = legend(&p.series, legend_size, scale);
    // plot area estimate, to place the legend before the chart is built
    let (margin, x_area, y_area) = (12 * s, 44 * s, 64 * s);
    let top_area = if p.top_x.is_some() { 44 * s } else { 0 };
    let caption = if p.title.is_empty() { 0 } else { 26 * s };
    let (aw, ah) = area.dim_in_pixel();
    let (pw, ph) = (
        f64::from(aw as i32 - 2 * margin - y_area),
        f64::from(ah as i32 - 2 * margin - x_area - caption - top_area),
    );
    let inset = f64::from(4 * s);
    // a margin around the box: the plot-area estimate is not exact
    let m = f64::from(12 * s);
    let free_corner = |y1: f64| {
        let to_est = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0) * pw, (y1 - y) / (y1 - y0) * ph);
        legend.as_ref().and_then(|l| {
            // 10% larger than drawn: the estimate of the plot area is not exact
            let (w, h) = (1.1 * f64::from(l.width), 1.1 * f64::from(l.height()));
            [(false, false), (true, false), (false, true), (true, true)]
                .into_iter()
                .find(|&(left, bottom)| {
                    let x = if left { inset } else { pw - inset - w };
                    let y = if bottom { ph - inset - h } else { inset };
                    let r = Rect {
                        x: (x - m, x + w + m),
                        y: (y - m, y + h + m),
                    };
                    !crosses(&prepared, &to_est, r)
                })
        })
    };
    let mut corner = free_corner(y1);
    if let (Some(l), None) = (&legend, corner) {
        // no free corner: raise the top of the y axis until the legend fits above the data
        // (when it takes less than half the height), else put it right of the plot area
        let f = (f64::from(l.height()) + 2.0 * m + inset) / ph;
        if f < 0.5 {
            y1 = y0 + (y1 - y0) / (1.0 - f);
            corner = free_corner(y1);
        }
    }
    let data = Rect {
        x: (x0, x1),
        y: (y0, y1),
    };
    let right = match (&legend, corner) {
        (Some(l), None) => l.width + 3 * margin,
        _ => 0,
    };
    let mut chart = ChartBuilder::on(area)
        .margin(margin)
        .margin_top(margin + caption + top_area)
        .margin_right(margin + right)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let y_format = |v: &f64| tick(*v, y1 - y0);
    let x_format = |v: &f64| tick(*v, x1 - x0);
    let tick_style = ("sans-serif", 13 * scale);
    let axis_style = ShapeStyle::from(BLACK).stroke_width(scale);
    chart
        .configure_mesh()
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(tick_style)
        .axis_style(axis_style)
        .bold_line_style(ShapeStyle::from(BLACK.mix(0.1)).stroke_width(scale))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let plot = chart.plotting_area().strip_coord_spec();
    let (px, py) = plot.get_pixel_range();
    let (w, h) = (f64::from(px.end - px.start), f64::from(py.end - py.start));
    // titles and axis labels, in the panel's coordinates
    let panel = area.get_base_pixel();
    let (left, top) = (px.start - panel.0, py.start - panel.1);
    let mid_x = left + w as i32 / 2;
    let desc = f64::from(15 * scale);
    label(
        area,
        &axis_text(&p.x_label, p.log_x),
        desc,
        (mid_x, top + h as i32 + 34 * s),
        HPos::Center,
        false,
    )?;
    label(
        area,
        &axis_text(&p.y_label, p.log_y),
        desc,
        (left - y_area + 10 * s, top + h as i32 / 2),
        HPos::Center,
        true,
    )?;
    if let (Some(t), Some((a0, a1))) = (&p.top_x, top_range) {
        // the top axis: its line, outward ticks and their values
        let (right_x, tick_len) = (left + w as i32, 5 * s);
        area.draw(&PathElement::new([(left, top), (right_x, top)], axis_style))?;
        let font =
            TextStyle::from(tick_style.into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
        for v in nice_ticks(a0, a1) {
            let x = left + ((v - a0) / (a1 - a0) * w).round() as i32;
            area.draw(&PathElement::new(
                [(x, top), (x, top - tick_len)],
                axis_style,
            ))?;
            let at = (x, top - tick_len - 2 * s);
            area.draw(&Text::new(tick(v, a1 - a0), at, font.clone()))?;
        }
        label(
            area,
            &axis_text(&t.label, t.log),
            desc,
            (mid_x, top - 34 * s),
            HPos::Center,
            false,
        )?;
    }
    if !p.title.is_empty() {
        let at = (mid_x, top - top_area - 16 * s);
        label(
            area,
            &p.title,
            f64::from(18 * scale),
            at,
            HPos::Center,
            false,
        )?;
    }
    let to_px = |(x, y): (f64, f64)| {
        (
            ((x - x0) / (x1 - x0) * w).round() as i32,
            ((y1 - y) / (y1 - y0) * h).round() as i32,
        )
    };
    for q in &prepared {
        let c = color(q.series.color);
        if let Some((upper, lower)) = &q.band {
            let clamp = |v: &(f64, f64)| to_px((v.0.clamp(x0, x1), v.1.clamp(y0, y1)));
            let outline: Vec<(i32, i32)> =
                upper.iter().chain(lower.iter().rev()).map(clamp).collect();
            plot.draw(&Polygon::new(outline, c.mix(0.18).filled()))?;
            continue;
        }
        let style = q.series.stroke(scale);
        let on_off: Vec<f64> = q
            .series
            .dash
            .pattern()
            .iter()
            .map(|v| v * f64::from(scale))
            .collect();
        for run in &q.runs {
            for piece in clip_polyline(run, data) {
                for part in pixel_pieces(piece.into_iter().map(to_px)) {
                    for stroke in dashed(&part, &on_off) {
                        plot.draw(&PathElement::new(stroke, style))?;
                    }
                }
            }
        }
        let bar_style = ShapeStyle::from(c).stroke_width(scale);
        for segment in error_bars(&q.bars, data, &to_px, 3 * s) {
            plot.draw(&PathElement::new(segment, bar_style))?;
        }
    }
    if let Some(l) = legend {
        match corner {
            Some((left, bottom)) => {
                // the corner of the actual plot area
                let inset = 4 * s;
                let x = if left {
                    inset
                } else {
                    w as i32 - inset - l.width
                };
                let y = if bottom {
                    h as i32 - inset - l.height()
                } else {
                    inset
                };
                draw_legend(&plot, &l, (x, y), legend_size, scale)?;
            }
            None => {
                // right of the plot area, in the panel's own coordinates
                let at = (left + w as i32 + 2 * margin, top);
                draw_legend(area, &l, at, legend_size, scale)?;
            }
        }
    }
    Ok(())
}

/// The pixel segments of error bars (x, lower, upper) inside `data`: the bar, and a cap of
/// half-width `cap` at each end that lies inside.
fn error_bars(
    bars: &[(f64, f64, f64)],
    data: Rect,
    to_px: &dyn Fn((f64, f64)) -> (i32, i32),
    cap: i32,
) -> Vec<Vec<(i32, i32)>> {
    let mut out = Vec::new();
    for &(x, lo, hi) in bars {
        let lo_in = lo.max(data.y.0 - 1.0);
        let Some((t0, t1)) = clip_segment((x, lo_in), (x, hi), data) else {
            continue;
        };
        let y = |t: f64| lo_in + t * (hi - lo_in);
        let (a, b) = (to_px((x, y(t0))), to_px((x, y(t1))));
        out.push(vec![a, b]);
        for (end, inside) in [(a, t0 == 0.0 && lo.is_finite()), (b, t1 == 1.0)] {
            if inside {
                out.push(vec![(end.0 - cap, end.1), (end.0 + cap, end.1)]);
            }
        }
    }
    out
}

fn draw_legend<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    l: &Legend,
    (x, y): (i32, i32),
    font_size: f64,
    scale: u32,
) -> DrawResult<DB> {
    let s = scale as i32;
    plot.draw(&Rectangle::new(
        [(x, y), (x + l.width, y + l.height())],
        WHITE.mix(0.9).filled(),
    ))?;
    plot.draw(&Rectangle::new(
        [(x, y), (x + l.width, y + l.height())],
        ShapeStyle::from(BLACK.mix(0.3)).stroke_width(scale),
    ))?;
    for (i, (text, style, dash)) in l.rows.iter().enumerate() {
        let mid = y + l.pad + l.row_height * i as i32 + l.row_height / 2 - s;
        let sample = [(x + l.pad, mid), (x + l.pad + l.sample, mid)];
        let on_off: Vec<f64> = dash
            .pattern()
            .iter()
            .map(|v| v * f64::from(scale))
            .collect();
        for stroke in dashed(&sample, &on_off) {
            plot.draw(&PathElement::new(stroke, *style))?;
        }
        let pos = (x + 2 * l.pad + l.sample, mid);
        label(plot, text, font_size, pos, HPos::Left, false)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tick_at_rounding_distance_from_zero_reads_zero() {
        // fig:example's energy axis put a tick at 3.4e-21 on a span of 2e-5
        assert_eq!(tick(3.4e-21, 2e-5), "0.0e0");
        assert_eq!(tick(-2e-6, 2e-5), "-2.0e-6");
        assert_eq!(tick(0.5, 1.0), "0.5");
    }

    const BOX: Rect = Rect {
        x: (0.0, 1.0),
        y: (0.0, 1.0),
    };

    #[test]
    fn a_spike_out_of_the_box_is_cut_at_the_edge() {
        // up through the top edge at x = 0.5 and back: two pieces ending exactly on y = 1
        let pieces = clip_polyline(&[(0.0, 0.5), (0.5, 1.5), (1.0, 0.5)], BOX);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], vec![(0.0, 0.5), (0.25, 1.0)]);
        assert_eq!(pieces[1], vec![(0.75, 1.0), (1.0, 0.5)]);
        for p in pieces.iter().flatten() {
            assert!(p.0 >= 0.0 && p.0 <= 1.0 && p.1 >= 0.0 && p.1 <= 1.0);
        }
    }

    #[test]
    fn error_bars_are_capped_inside_the_box_and_cut_at_its_edges() {
        let to_px = |(x, y): (f64, f64)| {
            (
                (x * 100.0).round() as i32,
                ((1.0 - y) * 100.0).round() as i32,
            )
        };
        // 0.2 … 0.6 at x = 0.5: the bar and a cap at each end
        let s = error_bars(&[(0.5, 0.2, 0.6)], BOX, &to_px, 3);
        assert_eq!(
            s,
            vec![
                vec![(50, 80), (50, 40)],
                vec![(47, 80), (53, 80)],
                vec![(47, 40), (53, 40)]
            ]
        );
        // from −∞ (y − error ≤ 0 on a log axis) through the top: cut at both edges, no caps
        let s = error_bars(&[(0.5, f64::NEG_INFINITY, 1.5)], BOX, &to_px, 3);
        assert_eq!(s, vec![vec![(50, 100), (50, 0)]]);
        // a log axis: y ± e with y − e ≤ 0 has its lower end at −∞
        let series = Series {
            points: vec![(1.0, 10.0), (2.0, 1.0)],
            errors: Some(vec![Some(2.0), Some(2.0)]),
            ..Series::default()
        };
        let bars = prepare(&series, false, true).bars;
        assert_eq!(bars[0], (1.0, 8_f64.log10(), 12_f64.log10()));
        assert_eq!(bars[1], (2.0, f64::NEG_INFINITY, 3_f64.log10()));
    }

    #[test]
    fn nice_ticks_are_round_and_inside() {
        assert_eq!(nice_ticks(0.3, 20.7), vec![5.0, 10.0, 15.0, 20.0]);
        // a span of 0.4: steps of 0.05 (eight ticks), not 0.01
        let t: Vec<i64> = nice_ticks(-0.05, 0.35)
            .iter()
            .map(|v| (v * 100.0).round() as i64)
            .collect();
        assert_eq!(t, vec![-5, 0, 5, 10, 15, 20, 25, 30, 35]);
    }

    #[test]
    fn a_line_wholly_outside_is_not_drawn() {
        assert!(clip_polyline(&[(2.0, 0.0), (3.0, 1.0)], BOX).is_empty());
        assert!(clip_polyline(&[(-1.0, 2.0), (2.0, 2.0)], BOX).is_empty());
    }

    #[test]
    fn sharp_reversals_and_repeated_pixels_split_the_path() {
        // repeated pixels (zero-length segments give plotters NaN joins) are dropped; the
        // 180° reversal at (10, 0) starts a new piece that shares the vertex
        let pieces = pixel_pieces([(0, 0), (5, 0), (5, 0), (10, 0), (2, 0)].into_iter());
        assert_eq!(
            pieces,
            vec![vec![(0, 0), (5, 0), (10, 0)], vec![(10, 0), (2, 0)]]
        );
    }

    #[test]
    fn dashes_cover_the_on_fraction_of_the_length() {
        // 100 px with 10 on / 10 off: five strokes of 10 px
        let strokes = dashed(&[(0, 0), (100, 0)], &[10.0, 10.0]);
        assert_eq!(strokes.len(), 5);
        let on: i32 = strokes.iter().map(|s| s[s.len() - 1].0 - s[0].0).sum();
        assert_eq!(on, 50);
    }

    #[test]
    fn the_svg_is_shown_at_the_png_size_with_its_drawn_viewbox() {
        let text = format!(
            "<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {0} {1}\">",
            800 * SVG_SCALE,
            440 * SVG_SCALE
        );
        let shown = shown_at(&text, (800, 440));
        assert!(shown.starts_with("<svg width=\"800\" height=\"440\""));
        assert!(shown.contains(&format!(
            "viewBox=\"0 0 {} {}\"",
            800 * SVG_SCALE,
            440 * SVG_SCALE
        )));
    }
}
