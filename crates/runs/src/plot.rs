//! Line charts with plotters, written as PNG and SVG side by side.
//!
//! A figure is a row (or 2×2 grid) of [`Panel`]s, each a set of labelled [`Series`], drawn on a
//! plotters chart: its coordinates (linear, or `log_scale` for log axes), its mesh and tick
//! labels (a log axis's decades read 10ⁿ), its secondary coordinates for a second x axis on top
//! ([`TopAxis`]) that the series marked `top` are plotted against, its `ErrorBar`s for the
//! absolute errors a series' points may carry, and its series labels for the legend, placed
//! with `SeriesLabelPosition` in the corner of the plot area that no series crosses, else to
//! the right of it. Titles, axis labels and legend texts are set by [`markup`](crate::markup)
//! (sub- and superscripts, DejaVu Sans with STIX General for the glyphs it lacks, both
//! embedded). The SVG is drawn [`SVG_SCALE`] times larger and shown at the PNG's size through
//! its `viewBox`, so its coordinates have sub-pixel precision.
//!
//! Kept here, where plotters has nothing for it: clipping lines to the plot area (plotters
//! moves a point beyond it onto its edge, so that a line leaving it would run along the
//! edge), cutting lines where they turn back sharply (the joins of plotters' thick lines
//! overshoot there), the compound dash patterns of the paper's figures (plotters dashes with
//! one dash length and one gap) and ticks for log axes shorter than two decades (plotters'
//! log coordinates have a tick per decade only).

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::chart::DualCoordChartContext;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::element::{DashedPathElement, Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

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
    /// On/off lengths in pixels at scale 1 (empty: solid; one pair: a uniform pattern,
    /// which plotters draws; more: a compound one, cut here).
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

/// Palette colour `i`, black for none.
fn color(i: Option<usize>) -> RGBColor {
    i.map_or(BLACK, |i| PALETTE[i % PALETTE.len()])
}

/// Register the embedded fonts with plotters (once).
fn register_fonts() {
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
}

/// Write `stem.png` and `stem.svg` holding `panels`.
pub fn render(stem: &Path, title: &str, panels: &[Panel]) -> Result<Vec<PathBuf>, CliError> {
    register_fonts();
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
type ElementResult<DB> = Result<(), DrawingErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draw the figure on `root`: its title, then the panels in `rows` × `cols`.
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
        top.draw(&Markup::new(
            title,
            f64::from(size * scale),
            at,
            HPos::Center,
        ))?;
        body
    };
    for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
        draw_panel(area, panel, scale)?;
    }
    Ok(())
}

/// A marked-up label as a plotters element: its anchor `h` (left, centre or right end) and its
/// vertical middle at its one point; `vertical`: reading upwards (a y-axis label).
struct Markup {
    text: String,
    size: f64,
    at: BackendCoord,
    h: HPos,
    vertical: bool,
}

impl Markup {
    /// `text` at `size`, reading to the right.
    fn new(text: &str, size: f64, at: BackendCoord, h: HPos) -> Self {
        Self {
            text: text.to_owned(),
            size,
            at,
            h,
            vertical: false,
        }
    }

    /// The same label reading upwards.
    fn upwards(self) -> Self {
        Self {
            vertical: true,
            ..self
        }
    }
}

impl<'b> PointCollection<'b, BackendCoord> for &'b Markup {
    type Point = &'b BackendCoord;
    type IntoIter = std::iter::Once<&'b BackendCoord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for Markup {
    /// Draw the label's runs (and fraction bars) with its anchor at its point.
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> ElementResult<DB> {
        let Some(at) = points.next() else {
            return Ok(());
        };
        /// The baseline lies this fraction of the size below the middle of the capitals.
        const MIDDLE_TO_BASELINE: f64 = 0.31;
        let (size, vertical) = (self.size, self.vertical);
        let (runs, width) = markup::layout(&self.text, size);
        let start = match self.h {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        // (u, v) in the label's frame to backend pixels
        let px = |u: f64, v: f64| {
            let (dx, dy) = if vertical { (v, -u) } else { (u, v) };
            (at.0 + dx.round() as i32, at.1 + dy.round() as i32)
        };
        for r in runs {
            if let Some(len) = r.bar {
                // a bar from (u, baseline) along the text
                let v = r.baseline + MIDDLE_TO_BASELINE * size;
                let width = (markup::BAR_THICKNESS * r.size).round().max(1.0) as u32;
                let style = ShapeStyle::from(BLACK).stroke_width(width);
                let (u0, u1) = (start + r.x, start + r.x + len);
                backend.draw_path([px(u0, v), px(u1, v)], &style)?;
                continue;
            }
            let mut style = TextStyle::from((markup::family(r.font), r.size).into_font())
                .pos(Pos::new(HPos::Left, VPos::Top));
            if vertical {
                style = style.transform(FontTransform::Rotate270);
            }
            // the run's top-left (plotters puts the baseline half the size below a text's top)
            let v = MIDDLE_TO_BASELINE * size + r.baseline - r.size / 2.0;
            backend.draw_text(&r.text, &style, px(start + r.x, v))?;
        }
        Ok(())
    }
}

/// A line in a series' style as a plotters element: its points in any coordinates, drawn in
/// the backend's pixels by [`stroke`].
struct Stroke<C> {
    points: Vec<C>,
    style: ShapeStyle,
    dash: Dash,
    scale: u32,
}

impl<'b, C: 'b> PointCollection<'b, C> for &'b Stroke<C> {
    type Point = &'b C;
    type IntoIter = &'b [C];
    fn point_iter(self) -> Self::IntoIter {
        &self.points
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Stroke<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        points: I,
        backend: &mut DB,
        dim: (u32, u32),
    ) -> ElementResult<DB> {
        stroke(backend, points, self.style, self.dash, self.scale, dim)
    }
}

/// Draw the pixel polyline `points` with `style` in the pattern `dash` at `scale`, cut at sharp
/// turns ([`pixel_pieces`]): solid as a path, a uniform pattern by plotters'
/// `DashedPathElement` (what `DashedLineSeries` draws), a compound one by [`dashed`].
fn stroke<DB: DrawingBackend>(
    backend: &mut DB,
    points: impl Iterator<Item = BackendCoord>,
    style: ShapeStyle,
    dash: Dash,
    scale: u32,
    dim: (u32, u32),
) -> ElementResult<DB> {
    let on_off: Vec<f64> = dash
        .pattern()
        .iter()
        .map(|v| v * f64::from(scale))
        .collect();
    for piece in pixel_pieces(points) {
        match on_off[..] {
            [] => backend.draw_path(piece, &style)?,
            [on, off] => {
                let element = DashedPathElement::new(piece.clone(), on as i32, off as i32, style);
                element.draw(piece.into_iter(), backend, dim)?;
            }
            _ => {
                for part in dashed(&piece, &on_off) {
                    backend.draw_path(part, &style)?;
                }
            }
        }
    }
    Ok(())
}

/// Plot units (log₁₀ of the value on a log axis), where lines are straight and clipped.
fn transform(v: f64, log: bool) -> Option<f64> {
    let t = if log {
        (v > 0.0).then(|| v.log10())?
    } else {
        v
    };
    t.is_finite().then_some(t)
}

/// The padded span of `values` (plot units).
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

/// One axis of a chart: plotters' linear coordinates, or its logarithmic ones (`log_scale`).
enum Axis {
    Linear(RangedCoordf64),
    Log(LogCoord<f64>),
}

impl Axis {
    /// The axis over `span` in plot units.
    fn new(span: (f64, f64), log: bool) -> Self {
        if log {
            Self::Log(
                (value(span.0, true)..value(span.1, true))
                    .log_scale()
                    .into(),
            )
        } else {
            Self::Linear((span.0..span.1).into())
        }
    }

    /// Plotters' log coordinates where they span two decades or more (their key points are
    /// decades then), else none (they would have a tick or two: the axis takes linear ones).
    fn decades(&self) -> Option<&LogCoord<f64>> {
        match self {
            Self::Log(c) if c.range().end / c.range().start >= 100.0 => Some(c),
            _ => None,
        }
    }

    /// A tick label: a decade as 10ⁿ, any other value by [`tick`].
    fn label(&self, v: f64) -> String {
        let r = self.range();
        match self.decades() {
            Some(_) if (v.log10() - v.log10().round()).abs() < 1e-9 => {
                format!("10{}", superscript(v.log10().round() as i64))
            }
            _ => tick(v, r.end - r.start),
        }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        match self {
            Self::Linear(c) => c.map(value, limit),
            Self::Log(c) => c.map(value, limit),
        }
    }

    /// Plotters' key points: a log axis's decades; on a log axis spanning less than two
    /// decades the values 1, 2, 5 × 10ᵏ where there are three or more, else plotters' linear
    /// key points of its range.
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        match (self, self.decades()) {
            (_, Some(c)) => c.key_points(hint),
            (Self::Linear(c), None) => c.key_points(hint),
            (Self::Log(c), None) => {
                let round = one_two_five(c.range());
                if round.len() >= 3 {
                    round
                } else {
                    RangedCoordf64::from(c.range()).key_points(hint)
                }
            }
        }
    }

    fn range(&self) -> Range<f64> {
        match self {
            Self::Linear(c) => c.range(),
            Self::Log(c) => c.range(),
        }
    }
}

/// The values 1, 2, 5 × 10ᵏ in `r` (ticks of a log axis too short for plotters' decades).
fn one_two_five(r: Range<f64>) -> Vec<f64> {
    let (first, last) = (r.start.log10().floor() as i32, r.end.log10().ceil() as i32);
    (first..=last)
        .flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10_f64.powi(k)))
        .filter(|v| r.contains(v))
        .collect()
}

/// `e` in Unicode superscript digits (DejaVu Sans has them), a minus as ⁻.
fn superscript(e: i64) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let digits = e.unsigned_abs().to_string();
    let sign = (e < 0).then_some('⁻');
    sign.into_iter()
        .chain(digits.chars().map(|d| DIGITS[d as usize - '0' as usize]))
        .collect()
}

/// An axis-aligned box [x0, x1] × [y0, y1].
#[derive(Debug, Clone, Copy)]
struct Rect {
    x: (f64, f64),
    y: (f64, f64),
}
/// The part of segment a → b inside `r` (Liang–Barsky), as parameters 0 ≤ t0 ≤ t1 ≤ 1: lines
/// are clipped here (plotters moves points beyond its drawing area onto the area's edge).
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

/// `piece` cut into its "on" stretches by the pattern `on_off` (pixels, alternating): for the
/// compound patterns ([`Dash::DotDashed`], [`Dash::DotDotDotDashed`]) that plotters' dashed
/// lines, one dash length and one gap, cannot draw.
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

/// The value at `u` plot units.
fn value(u: f64, log: bool) -> f64 {
    if log { 10_f64.powf(u) } else { u }
}

/// A polyline in plot units.
type Line = Vec<(f64, f64)>;

/// A series in plot units (log₁₀ applied on log axes), broken where a point has no finite value.
struct Prepared<'a> {
    series: &'a Series,
    /// Runs of consecutive valid points.
    runs: Vec<Line>,
    /// Upper and lower edge of a band.
    band: Option<(Line, Line)>,
    /// Error bars (x, lower end, y, upper end); a lower end below a log axis's zero is −∞.
    bars: Vec<(f64, f64, f64, f64)>,
}

impl Prepared<'_> {
    /// Every x, y in plot units (the bars' finite ends included).
    fn values(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let band = self.band.iter().flat_map(|(u, l)| u.iter().chain(l));
        let bars = self
            .bars
            .iter()
            .flat_map(|&(x, lo, _, hi)| [(x, lo), (x, hi)])
            .filter(|v| v.1.is_finite());
        self.runs.iter().flatten().chain(band).copied().chain(bars)
    }
}

/// `s` in plot units on axes log in x (`log_x`) and y (`log_y`).
fn prepare(s: &Series, log_x: bool, log_y: bool) -> Prepared<'_> {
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
            transform(y, log_y).map(|y| (x, lo, y, hi))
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

/// Spacing around the plot area, pixels at scale 1.
const MARGIN: i32 = 12;
/// Legend: sample line length, padding, row pitch and text size, pixels at scale 1.
const SAMPLE: i32 = 30;
const PAD: i32 = 6;
const ROW: f64 = 16.0;
const LEGEND_TEXT: f64 = 12.0;
/// Clearance between the legend and any series, pixels at scale 1.
const CLEAR: i32 = 8;
/// The legend's distance from the edges of the plot area's corner it is in, pixels at scale 1.
const INSET: i32 = 5;

/// A panel's axes in plot units.
struct Spans {
    x: (f64, f64),
    top: Option<(f64, f64)>,
    y: (f64, f64),
}

impl Spans {
    /// The plot units' box of a series on the top axis (`top`) or the bottom one.
    fn rect(&self, top: bool) -> Rect {
        let x = if top {
            self.top.unwrap_or(self.x)
        } else {
            self.x
        };
        Rect { x, y: self.y }
    }
}

/// The y axis's span: the paper's range, else the quantile range, else all values.
fn y_span(p: &Panel, prepared: &[Prepared]) -> (f64, f64) {
    let ys = || prepared.iter().flat_map(|q| q.values().map(|v| v.1));
    let paper = p
        .y_range
        .and_then(|(lo, hi)| Some((transform(lo, p.log_y)?, transform(hi, p.log_y)?)));
    match (p.clip_quantile, paper) {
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
    }
}

/// A panel's chart: the bottom x and the y axis as primary coordinates, the top x axis (the
/// bottom one again where there is none) and the y axis as secondary ones.
type Chart<'a, DB> =
    DualCoordChartContext<'a, DB, Cartesian2d<Axis, Axis>, Cartesian2d<Axis, Axis>>;

/// The chart of `p` over `spans` on `area`, with `right` extra pixels right of it (for a legend).
fn build_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    p: &Panel,
    spans: &Spans,
    right: i32,
    scale: u32,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let s = scale as i32;
    let caption = if p.title.is_empty() { 0 } else { 26 * s };
    let top_area = if p.top_x.is_some() { 44 * s } else { 0 };
    let chart = ChartBuilder::on(area)
        .margin(MARGIN * s)
        .margin_top(MARGIN * s + caption)
        .margin_right(MARGIN * s + right)
        .x_label_area_size(44 * s)
        .y_label_area_size(64 * s)
        .top_x_label_area_size(top_area)
        .build_cartesian_2d(Axis::new(spans.x, p.log_x), Axis::new(spans.y, p.log_y))?;
    let top = match (&p.top_x, spans.top) {
        (Some(t), Some(span)) => Axis::new(span, t.log),
        _ => Axis::new(spans.x, p.log_x),
    };
    Ok(chart.set_secondary_coord(top, Axis::new(spans.y, p.log_y)))
}

/// Whether the series of `p` against the top axis (`top`) or the bottom one are on log x, y
/// axes.
fn logs(p: &Panel, top: bool) -> (bool, bool) {
    let top_log = p.top_x.as_ref().is_some_and(|t| t.log);
    (if top { top_log } else { p.log_x }, p.log_y)
}

/// Plot units of a series on the top axis (`top`) or the bottom one to pixels of the plot area.
fn pixel_map<'c, DB: DrawingBackend>(
    chart: &'c Chart<DB>,
    p: &'c Panel,
) -> impl Fn(bool, (f64, f64)) -> (f64, f64) + 'c {
    let base = chart.plotting_area().get_base_pixel();
    move |top, (u, v)| {
        let area = if top {
            chart.secondary_plotting_area()
        } else {
            chart.plotting_area()
        };
        let (log_x, log_y) = logs(p, top);
        let q = area.map_coordinate(&(value(u, log_x), value(v, log_y)));
        (f64::from(q.0 - base.0), f64::from(q.1 - base.1))
    }
}

/// Whether any drawn series crosses the pixel box `r` of the plot area.
fn crosses(prepared: &[Prepared], to_px: &dyn Fn(bool, (f64, f64)) -> (f64, f64), r: Rect) -> bool {
    prepared.iter().any(|p| {
        let band = p.band.iter().flat_map(|(u, l)| [u.clone(), l.clone()]);
        let bars = p
            .bars
            .iter()
            .map(|&(x, lo, _, hi)| vec![(x, lo.max(-1e300)), (x, hi)]);
        p.runs.iter().cloned().chain(band).chain(bars).any(|line| {
            let px: Vec<(f64, f64)> = line.into_iter().map(|q| to_px(p.series.top, q)).collect();
            px.iter()
                .any(|&q| q.0 >= r.x.0 && q.0 <= r.x.1 && q.1 >= r.y.0 && q.1 <= r.y.1)
                || px.windows(2).any(|w| clip_segment(w[0], w[1], r).is_some())
        })
    })
}

/// The legend's rows (marked-up text, stroke, pattern) and its box size in pixels.
struct Legend {
    rows: Vec<(String, ShapeStyle, Dash)>,
    size: (i32, i32),
    /// Space for the sample line, widened where a marked-up text is wider than its plain text.
    sample_area: i32,
}

/// The font plotters sizes the legend by: the labels' plain text, transparent, its line pitch
/// the legend's row height (the marked-up text is drawn over it by [`draw_legend`]'s entries).
fn legend_font(scale: u32) -> TextStyle<'static> {
    let size = ROW * f64::from(scale) / 1.25;
    TextStyle::from((markup::MAIN_FAMILY, size).into_font()).color(&TRANSPARENT)
}

/// The legend of the labelled `series` (none when none is).
fn legend(series: &[Series], scale: u32) -> Option<Legend> {
    let rows: Vec<(String, ShapeStyle, Dash)> = series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| (s.label.clone(), s.stroke(scale), s.dash))
        .collect();
    if rows.is_empty() {
        return None;
    }
    let s = scale as i32;
    let font = legend_font(scale);
    let mut plain = MultiLineText::<_, String>::new((0, 0), &font);
    for r in &rows {
        plain.push_line(markup::plain(&r.0));
    }
    let (w, h) = plain.estimate_dimension().ok()?;
    let text_size = LEGEND_TEXT * f64::from(scale);
    let marked = rows
        .iter()
        .map(|r| markup::width(&r.0, text_size).ceil() as i32)
        .max()
        .unwrap_or(0);
    let sample_area = (SAMPLE + PAD) * s + (marked - w).max(0);
    Some(Legend {
        size: (w + sample_area + 2 * PAD * s, h + 2 * PAD * s),
        rows,
        sample_area,
    })
}

/// The first corner of the plot area (upper right, upper left, lower right, lower left) where
/// the legend, with a clearance, crosses no series: its position for plotters' series labels,
/// [`INSET`] from the corner's edges (plotters' own corners are 5 pixels in at any scale, under
/// a pixel in the SVG).
fn free_corner<DB: DrawingBackend>(
    chart: &Chart<DB>,
    p: &Panel,
    prepared: &[Prepared],
    l: &Legend,
    scale: u32,
) -> Option<SeriesLabelPosition> {
    let (w, h) = chart.plotting_area().dim_in_pixel();
    let to_px = pixel_map(chart, p);
    let (s, clear) = (scale as i32, f64::from(CLEAR * scale as i32));
    let (right, bottom) = (
        w as i32 - l.size.0 - INSET * s,
        h as i32 - l.size.1 - INSET * s,
    );
    [
        (right, INSET * s),
        (INSET * s, INSET * s),
        (right, bottom),
        (INSET * s, bottom),
    ]
    .into_iter()
    .find(|&(x, y)| {
        let (x, y) = (f64::from(x), f64::from(y));
        let r = Rect {
            x: (x - clear, x + f64::from(l.size.0) + clear),
            y: (y - clear, y + f64::from(l.size.1) + clear),
        };
        !crosses(prepared, &to_px, r)
    })
    .map(|(x, y)| SeriesLabelPosition::Coordinate(x, y))
}

/// Draw `series` on the secondary coordinates (the top axis's) where `top`, else the primary
/// ones.
macro_rules! on_axes {
    ($chart:expr, $top:expr, $series:expr) => {
        if $top {
            $chart.draw_secondary_series($series)?;
        } else {
            $chart.draw_series($series)?;
        }
    };
}

/// Draw panel `p` on `area`: its axes spanning its series (raised where the legend needs
/// room), the series, the legend.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    scale: u32,
) -> DrawResult<DB> {
    let prepared: Vec<Prepared> = p
        .series
        .iter()
        .map(|q| {
            let (log_x, log_y) = logs(p, q.top);
            prepare(q, log_x, log_y)
        })
        .collect();
    let xs = |top: bool| {
        range(
            prepared
                .iter()
                .filter(|q| q.series.top == top)
                .flat_map(|q| q.values().map(|v| v.0)),
        )
    };
    let mut spans = Spans {
        x: xs(false),
        top: p.top_x.as_ref().map(|_| xs(true)),
        y: y_span(p, &prepared),
    };
    let legend = legend(&p.series, scale);
    let mut chart = build_chart(area, p, &spans, 0, scale)?;
    let mut corner = legend
        .as_ref()
        .and_then(|l| free_corner(&chart, p, &prepared, l, scale));
    if let (Some(l), None) = (&legend, &corner) {
        // no free corner: raise the top of the y axis until the legend fits above the data
        // (when it takes less than half the height), else put it right of the plot area
        let (_, h) = chart.plotting_area().dim_in_pixel();
        let f = f64::from(l.size.1 + 2 * (CLEAR + INSET) * scale as i32) / f64::from(h);
        if f < 0.5 {
            spans.y.1 = spans.y.0 + (spans.y.1 - spans.y.0) / (1.0 - f);
            chart = build_chart(area, p, &spans, 0, scale)?;
            corner = free_corner(&chart, p, &prepared, l, scale);
        }
    }
    if let (Some(l), None) = (&legend, &corner) {
        chart = build_chart(area, p, &spans, l.size.0 + 3 * MARGIN * scale as i32, scale)?;
    }
    draw_axes(area, &mut chart, p, &spans, scale)?;
    for q in &prepared {
        draw_series(
            &mut chart,
            q,
            spans.rect(q.series.top),
            logs(p, q.series.top),
            scale,
        )?;
    }
    match (legend, corner) {
        (Some(l), Some(at)) => draw_legend(&mut chart, l, at, scale),
        (Some(l), None) => {
            // plotters keeps series labels inside their plot area: the legend gets a chart of
            // its own right of the panel's
            let (px, py) = chart.plotting_area().get_pixel_range();
            let base = area.get_base_pixel();
            let x = px.end - base.0 + 2 * MARGIN * scale as i32;
            let strip = area.clone().shrink(
                (x, py.start - base.1),
                (l.size.0 as u32 + 1, l.size.1 as u32 + 1),
            );
            let mut beside = ChartBuilder::on(&strip)
                .build_cartesian_2d(Axis::new((0.0, 1.0), false), Axis::new((0.0, 1.0), false))?;
            draw_legend(&mut beside, l, SeriesLabelPosition::Coordinate(0, 0), scale)
        }
        (None, _) => Ok(()),
    }
}

/// The mesh, tick labels and axes (the top one too), the axis labels and the title.
fn draw_axes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut Chart<DB>,
    p: &Panel,
    spans: &Spans,
    scale: u32,
) -> DrawResult<DB> {
    let s = scale as i32;
    let (x_axis, y_axis) = (Axis::new(spans.x, p.log_x), Axis::new(spans.y, p.log_y));
    let x_format = |v: &f64| x_axis.label(*v);
    let y_format = |v: &f64| y_axis.label(*v);
    let tick_style = (markup::MAIN_FAMILY, 13 * scale);
    let axis_style = ShapeStyle::from(BLACK).stroke_width(scale);
    chart
        .configure_mesh()
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(tick_style)
        .axis_style(axis_style)
        .bold_line_style(ShapeStyle::from(BLACK.mix(0.1)).stroke_width(scale))
        .light_line_style(TRANSPARENT)
        .draw()?;
    let (px, py) = chart.plotting_area().get_pixel_range();
    let (w, h) = (px.end - px.start, py.end - py.start);
    // titles and axis labels, in the panel's coordinates
    let panel = area.get_base_pixel();
    let (left, top) = (px.start - panel.0, py.start - panel.1);
    let mid_x = left + w / 2;
    let desc = f64::from(15 * scale);
    let x_label = Markup::new(&p.x_label, desc, (mid_x, top + h + 34 * s), HPos::Center);
    area.draw(&x_label)?;
    let y_at = (left - 54 * s, top + h / 2);
    area.draw(&Markup::new(&p.y_label, desc, y_at, HPos::Center).upwards())?;
    let mut title_at = top - 16 * s;
    if let (Some(t), Some(span)) = (&p.top_x, spans.top) {
        let top_axis = Axis::new(span, t.log);
        let top_format = |v: &f64| top_axis.label(*v);
        chart
            .configure_secondary_axes()
            .x_label_formatter(&top_format)
            .label_style(tick_style)
            .axis_style(axis_style)
            .draw()?;
        area.draw(&Markup::new(
            &t.label,
            desc,
            (mid_x, top - 34 * s),
            HPos::Center,
        ))?;
        title_at -= 44 * s;
    }
    if !p.title.is_empty() {
        let size = f64::from(18 * scale);
        area.draw(&Markup::new(
            &p.title,
            size,
            (mid_x, title_at),
            HPos::Center,
        ))?;
    }
    Ok(())
}

/// One series clipped to `data` (plot units, log flags `logs`): its band, its line pieces and
/// its error bars (plotters' `ErrorBar`: caps at both ends and a ring at the point, the ends
/// that lie beyond the axes cut at them).
fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    q: &Prepared,
    data: Rect,
    logs: (bool, bool),
    scale: u32,
) -> DrawResult<DB> {
    let top = q.series.top;
    let c = color(q.series.color);
    let to_value = |&(u, v): &(f64, f64)| (value(u, logs.0), value(v, logs.1));
    if let Some((upper, lower)) = &q.band {
        let clamp =
            |&(u, v): &(f64, f64)| (u.clamp(data.x.0, data.x.1), v.clamp(data.y.0, data.y.1));
        let outline: Vec<(f64, f64)> = upper
            .iter()
            .chain(lower.iter().rev())
            .map(|p| to_value(&clamp(p)))
            .collect();
        on_axes!(chart, top, [Polygon::new(outline, c.mix(0.18).filled())]);
        return Ok(());
    }
    let (style, dash) = (q.series.stroke(scale), q.series.dash);
    let lines = q
        .runs
        .iter()
        .flat_map(|run| clip_polyline(run, data))
        .map(|piece| Stroke {
            points: piece.iter().map(to_value).collect(),
            style,
            dash,
            scale,
        });
    on_axes!(chart, top, lines);
    let bar_style = ShapeStyle::from(c).stroke_width(scale);
    let (y0, y1) = data.y;
    let bars = q
        .bars
        .iter()
        .filter(|b| (data.x.0..=data.x.1).contains(&b.0) && b.1 <= y1 && b.3 >= y0)
        .map(|&(x, lo, y, hi)| {
            // no caps (nor plotters' ring at the point) on a bar cut at an axis: a cap there
            // would read as its end
            let cap = if lo < y0 || hi > y1 { 0 } else { 6 * scale };
            let [lo, y, hi] = [lo, y, hi].map(|v| value(v.clamp(y0, y1), logs.1));
            ErrorBar::new_vertical(value(x, logs.0), lo, y, hi, bar_style, cap)
        });
    on_axes!(chart, top, bars);
    Ok(())
}

/// The legend at `at`, by plotters' series labels: one entry per row, its sample line and
/// marked-up text composed onto plotters' `EmptyElement`.
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<Axis, Axis>>,
    l: Legend,
    at: SeriesLabelPosition,
    scale: u32,
) -> DrawResult<DB> {
    let s = scale as i32;
    for (text, style, dash) in l.rows {
        let plain = markup::plain(&text);
        let size = LEGEND_TEXT * f64::from(scale);
        // at the point plotters gives an entry (the sample's left end, the row's middle): the
        // sample line, then the marked-up text over the transparent plain one
        let entry = move |at: BackendCoord| {
            let points = vec![(0, -s), (SAMPLE * s, -s)];
            let sample = Stroke {
                points,
                style,
                dash,
                scale,
            };
            let text_at = ((SAMPLE + PAD) * s, 0);
            EmptyElement::at(at) + sample + Markup::new(&text, size, text_at, HPos::Left)
        };
        chart
            .draw_series(std::iter::empty::<Stroke<(f64, f64)>>())?
            .label(plain)
            .legend(entry);
    }
    chart
        .configure_series_labels()
        .position(at)
        .margin(PAD * s)
        .legend_area_size(l.sample_area)
        .label_font(legend_font(scale))
        .background_style(WHITE.mix(0.9).filled())
        .border_style(ShapeStyle::from(BLACK.mix(0.3)).stroke_width(scale))
        .draw()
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

    #[test]
    fn log_ticks_read_as_powers_of_ten_and_a_narrow_log_axis_has_ticks() {
        let wide = Axis::new((9.0, 15.0), true);
        assert_eq!(wide.label(1e9), "10⁹");
        assert_eq!(wide.label(1e-12), "10⁻¹²");
        let points = wide.key_points(10);
        assert!(points.iter().all(|v| wide.label(*v).starts_with("10")));
        assert!(points.len() >= 4, "{points:?}");
        // 1.5 … 45, less than two decades: 2, 5, 10, 20, 10 read as 10
        let narrow = Axis::new((1.5_f64.log10(), 45_f64.log10()), true);
        assert_eq!(narrow.key_points(10), vec![2.0, 5.0, 10.0, 20.0]);
        assert_eq!(narrow.label(10.0), "10");
        // 1.1 … 2.5: linear steps
        let short = Axis::new((1.1_f64.log10(), 2.5_f64.log10()), true);
        let points = short.key_points(10);
        assert!(points.len() >= 4, "{points:?}");
        assert!(points.iter().all(|v| (1.1..=2.5).contains(v)));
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
    fn a_line_wholly_outside_is_not_drawn() {
        assert!(clip_polyline(&[(2.0, 0.0), (3.0, 1.0)], BOX).is_empty());
        assert!(clip_polyline(&[(-1.0, 2.0), (2.0, 2.0)], BOX).is_empty());
    }

    #[test]
    fn a_bar_reaching_zero_on_a_log_axis_runs_from_minus_infinity() {
        let series = Series {
            points: vec![(1.0, 10.0), (2.0, 1.0)],
            errors: Some(vec![Some(2.0), Some(2.0)]),
            ..Series::default()
        };
        let bars = prepare(&series, false, true).bars;
        assert_eq!(bars[0], (1.0, 8_f64.log10(), 1.0, 12_f64.log10()));
        assert_eq!(bars[1], (2.0, f64::NEG_INFINITY, 0.0, 3_f64.log10()));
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

    const SIZE: (u32, u32) = (800, 440);

    /// `panel` drawn at scale 1 as RGB pixels.
    fn pixels(panel: Panel) -> Vec<u8> {
        register_fonts();
        let mut buf = vec![0; (SIZE.0 * SIZE.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
            draw_all(&root, "", &[panel], 1, 1, 1).unwrap();
            root.present().unwrap();
        }
        buf
    }

    /// The colour of pixel (x, y).
    fn at(buf: &[u8], (x, y): (u32, u32)) -> [u8; 3] {
        let i = ((y * SIZE.0 + x) * 3) as usize;
        [buf[i], buf[i + 1], buf[i + 2]]
    }

    /// Whether pixel (x, y) has exactly colour `c`.
    fn is(buf: &[u8], p: (u32, u32), c: RGBColor) -> bool {
        at(buf, p) == [c.0, c.1, c.2]
    }

    /// The pixels whose colour passes `test`.
    fn where_(buf: &[u8], test: impl Fn([u8; 3]) -> bool) -> Vec<(u32, u32)> {
        (0..SIZE.1)
            .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
            .filter(|&p| test(at(buf, p)))
            .collect()
    }

    /// The pixels of colour `c`.
    fn of_color(buf: &[u8], c: RGBColor) -> Vec<(u32, u32)> {
        where_(buf, |q| q == [c.0, c.1, c.2])
    }

    /// A panel of one unlabelled line through `points` in palette colour 0, y over 0 … 2.
    fn line_panel(points: Vec<(f64, f64)>, dash: Dash, errors: Option<Errors>) -> Panel {
        Panel {
            y_range: Some((0.0, 2.0)),
            series: vec![Series {
                points,
                color: Some(0),
                dash,
                errors,
                ..Series::default()
            }],
            ..Panel::default()
        }
    }

    /// The fraction of the columns between the first and last that the line's colour covers.
    fn on_fraction(dash: Dash) -> f64 {
        let buf = pixels(line_panel(vec![(0.0, 1.0), (1.0, 1.0)], dash, None));
        let mut columns: Vec<u32> = of_color(&buf, PALETTE[0]).iter().map(|p| p.0).collect();
        columns.sort_unstable();
        columns.dedup();
        let span = columns[columns.len() - 1] - columns[0] + 1;
        columns.len() as f64 / f64::from(span)
    }

    #[test]
    fn a_dashed_line_has_gaps_at_its_patterns_on_fraction() {
        assert!(on_fraction(Dash::Solid) > 0.99);
        for dash in [
            Dash::Dashed,
            Dash::Dotted,
            Dash::DotDashed,
            Dash::DotDotDotDashed,
        ] {
            // the on lengths, up to a pixel more each (the caps of 2-pixel strokes)
            let period = dash.pattern().iter().sum::<f64>();
            let on = dash.pattern().iter().step_by(2).sum::<f64>();
            let caps = dash.pattern().len() as f64 / 2.0;
            let (lo, hi) = (on / period - 0.02, (on + caps) / period + 0.02);
            let f = on_fraction(dash);
            assert!((lo..hi).contains(&f), "{dash:?}: {f} outside {lo} … {hi}");
        }
    }

    /// The rows of the line's colour in column `x`.
    fn rows_at(buf: &[u8], x: u32) -> (u32, u32) {
        let rows: Vec<u32> = (0..SIZE.1)
            .filter(|&y| is(buf, (x, y), PALETTE[0]))
            .collect();
        (rows[0], rows[rows.len() - 1])
    }

    #[test]
    fn error_bars_span_y_plus_minus_error() {
        // y = 1 ± 0.5 on a 0 … 2 axis: the bar reaches a quarter of the height either side;
        // 1 ± 1.5 is cut at both edges
        let points = vec![(0.0, 1.0), (0.25, 1.0), (0.5, 1.0), (1.0, 1.0)];
        let errors = Some(vec![None, Some(1.5), Some(0.5), None]);
        let buf = pixels(line_panel(points, Dash::Solid, errors));
        let columns = || of_color(&buf, PALETTE[0]).into_iter().map(|p| p.0);
        let (first, last) = (columns().min().unwrap(), columns().max().unwrap());
        let (line_top, _) = rows_at(&buf, first);
        let (bar_top, bar_bottom) = rows_at(&buf, (first + last) / 2);
        let (up, down) = (line_top - bar_top, bar_bottom - line_top);
        assert!(
            up > 60 && up.abs_diff(down) <= 2,
            "{bar_top} {line_top} {bar_bottom}"
        );
        let (cut_top, cut_bottom) = rows_at(&buf, first + (last - first) / 4);
        let edges = (line_top - 2 * up, line_top + 2 * down);
        assert!(cut_top.abs_diff(edges.0) <= 2 && cut_bottom.abs_diff(edges.1) <= 2);
        // no bar where a point has no error: the line's width only
        let (a, b) = rows_at(&buf, first + 20);
        assert!(b - a < 4, "{a} … {b}");
    }

    #[test]
    fn the_legend_goes_where_no_curve_is() {
        // a rising diagonal leaves the upper left and lower right corners free
        let mut panel = line_panel(vec![(0.0, 0.0), (1.0, 2.0)], Dash::Solid, None);
        panel.series[0].label = "a rising line".into();
        let buf = pixels(panel);
        // the box: its top edge is the row with the most of its border's grey, its left edge
        // the first column of that row's grey
        let grey = where_(&buf, |[r, g, b]| {
            r == g && g == b && (170..190).contains(&r)
        });
        let count = |row: u32| grey.iter().filter(|p| p.1 == row).count();
        let top = (0..SIZE.1).max_by_key(|&row| count(row)).unwrap();
        let row: Vec<u32> = grey.iter().filter(|p| p.1 == top).map(|p| p.0).collect();
        let x = (row[0], row[row.len() - 1]);
        let column = grey.iter().filter(|p| p.0 == x.0).map(|p| p.1);
        let y = (top, column.max().unwrap());
        assert!(
            x.1 - x.0 > 60 && y.1 - y.0 > 15,
            "no legend box: {x:?} × {y:?}"
        );
        // inside the box only the sample line has the curve's colour
        let sample_end = x.0 + (PAD + SAMPLE + 2) as u32;
        for p in of_color(&buf, PALETTE[0]) {
            let inside = (x.0..=x.1).contains(&p.0) && (y.0..=y.1).contains(&p.1);
            assert!(
                !inside || p.0 <= sample_end,
                "curve at {p:?} in the legend {x:?} × {y:?}"
            );
        }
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
