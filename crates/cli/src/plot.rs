//! Line charts with plotters, written as PNG and SVG side by side.
//!
//! A figure is a row (or 2×2 grid) of [`Panel`]s, each a set of labelled [`Series`]. Log axes
//! are drawn by plotting log₁₀ of the data, with the axis label saying so. The text font is
//! DejaVu Sans, embedded in the binary (assets/fonts, Bitstream Vera licence).

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::error::CliError;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// The line pattern of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// Continuous.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// (x, y) in data units.
    pub points: Vec<(f64, f64)>,
    /// Colour index into the palette; `None` is black.
    pub color: Option<usize>,
    /// Line pattern.
    pub dash: Dash,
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
    /// Scale the y axis to the points between this quantile and its complement and draw
    /// the points beyond at the axis edge (for profiles that diverge at the centre).
    pub clip_quantile: Option<f64>,
    /// The curves.
    pub series: Vec<Series>,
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
        // The embedded font is valid TrueType; a failure would only lose the text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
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
        draw_all(&root, title, panels, cols, rows).map_err(|e| CliError::output(&png, e))?;
        root.present().map_err(|e| CliError::output(&png, e))?;
    }
    {
        let root = SVGBackend::new(&svg_tmp, size).into_drawing_area();
        draw_all(&root, title, panels, cols, rows).map_err(|e| CliError::output(&svg, e))?;
        root.present().map_err(|e| CliError::output(&svg, e))?;
    }
    for (from, to) in [(&png_tmp, &png), (&svg_tmp, &svg)] {
        std::fs::rename(from, to).map_err(|e| CliError::output(to, e))?;
    }
    Ok(vec![png, svg])
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_all<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    cols: usize,
    rows: usize,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let body = if title.is_empty() {
        root.clone()
    } else {
        root.titled(title, ("sans-serif", 24))?
    };
    for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
        draw_panel(area, panel)?;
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

/// The corner whose quarter of the axes holds the fewest data points (ties: upper right).
fn legend_corner(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    /// Fraction of each axis a legend box is taken to cover.
    const BOX: f64 = 0.45;
    let (wx, wy) = (BOX * (x.1 - x.0), BOX * (y.1 - y.0));
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            (x.1 - wx, x.1),
            (y.1 - wy, y.1),
        ),
        (
            SeriesLabelPosition::UpperLeft,
            (x.0, x.0 + wx),
            (y.1 - wy, y.1),
        ),
        (
            SeriesLabelPosition::LowerRight,
            (x.1 - wx, x.1),
            (y.0, y.0 + wy),
        ),
        (
            SeriesLabelPosition::LowerLeft,
            (x.0, x.0 + wx),
            (y.0, y.0 + wy),
        ),
    ];
    let inside = |(bx, by): ((f64, f64), (f64, f64))| {
        points
            .iter()
            .filter(|p| p.0 >= bx.0 && p.0 <= bx.1 && p.1 >= by.0 && p.1 <= by.1)
            .count()
    };
    corners
        .into_iter()
        .min_by_key(|(_, bx, by)| inside((*bx, *by)))
        .map_or(SeriesLabelPosition::UpperRight, |c| c.0)
}

/// A tick label with as many digits as the axis span needs, in exponent form for tiny or
/// huge spans.
fn tick(v: f64, span: f64) -> String {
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

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult<DB> {
    let curves: Vec<(&Series, Vec<(f64, f64)>)> = p
        .series
        .iter()
        .map(|s| {
            let pts = s
                .points
                .iter()
                .filter_map(|&(x, y)| Some((transform(x, p.log_x)?, transform(y, p.log_y)?)))
                .collect();
            (s, pts)
        })
        .collect();
    let (x0, x1) = range(curves.iter().flat_map(|(_, v)| v.iter().map(|q| q.0)));
    let (y0, y1) = match p.clip_quantile {
        Some(q) => {
            let mut ys: Vec<f64> = curves
                .iter()
                .flat_map(|(_, v)| v.iter().map(|p| p.1))
                .collect();
            ys.sort_by(f64::total_cmp);
            let at = |f: f64| {
                ys.get(((ys.len() as f64 - 1.0) * f).round() as usize)
                    .copied()
            };
            range([at(q), at(1.0 - q)].into_iter().flatten())
        }
        None => range(curves.iter().flat_map(|(_, v)| v.iter().map(|q| q.1))),
    };
    let curves: Vec<(&Series, Vec<(f64, f64)>)> = curves
        .into_iter()
        .map(|(s, v)| {
            (
                s,
                v.into_iter().map(|(x, y)| (x, y.clamp(y0, y1))).collect(),
            )
        })
        .collect();
    let label = |l: &str, log: bool| {
        if log {
            format!("log₁₀ {l}")
        } else {
            l.to_string()
        }
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let y_format = |v: &f64| tick(*v, y1 - y0);
    let x_format = |v: &f64| tick(*v, x1 - x0);
    chart
        .configure_mesh()
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .x_desc(label(&p.x_label, p.log_x))
        .y_desc(label(&p.y_label, p.log_y))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let all_points: Vec<(f64, f64)> = curves.iter().flat_map(|(_, v)| v.iter().copied()).collect();
    let mut any_label = false;
    for (s, pts) in curves {
        let style = ShapeStyle::from(color(s.color)).stroke_width(2);
        let anno = match s.dash {
            Dash::Solid => chart.draw_series(LineSeries::new(pts, style))?,
            Dash::Dashed => chart.draw_series(DashedLineSeries::new(pts, 9, 6, style))?,
            Dash::Dotted => chart.draw_series(DashedLineSeries::new(pts, 2, 4, style))?,
        };
        if !s.label.is_empty() {
            any_label = true;
            let style = ShapeStyle::from(color(s.color)).stroke_width(2);
            let anno = anno.label(&s.label);
            match s.dash {
                Dash::Solid => {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
                }
                Dash::Dashed => {
                    anno.legend(move |(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + 18, y)], 5, 3, style)
                    });
                }
                Dash::Dotted => {
                    anno.legend(move |(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + 18, y)], 2, 3, style)
                    });
                }
            }
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 12))
            .position(legend_corner(&all_points, (x0, x1), (y0, y1)))
            .draw()?;
    }
    Ok(())
}
