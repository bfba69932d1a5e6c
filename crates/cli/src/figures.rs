//! What each run's figure shows: panels built from its stored records (and, for profile,
//! mapping, mass-function and shell figures, from the curves stored with each point).
//!
//! Lines: the x axis is `output.x` (default: the swept column with most values); every
//! combination of the other swept columns is one line, coloured by the last of them and dashed
//! by the first when there are two or more.

use crate::curves;
use crate::error::CliError;
use crate::output::Record;
use crate::plot::{Dash, Panel, Series};
use crate::resolve::Loaded;
use crate::schema::{FigureKind, LineStyle};
use crate::sweep;
use crate::traces::Traces;

/// Flat column of a dotted run-file key.
pub fn flat_name(dotted: &str) -> String {
    match dotted {
        "cosmology.preset" => "preset".into(),
        "collapse.seed" => "seed_method".into(),
        "collapse.method" => "method_requested".into(),
        "initial.profile" => "initial_profile".into(),
        "initial.file" => "initial_file".into(),
        "final.profile" => "final_profile".into(),
        "final.file" => "final_file".into(),
        "shells.count" => "shell_count".into(),
        "shells.steps" => "step_scheme".into(),
        "shells.safety" => "safety_dyn".into(),
        other => other.rsplit('.').next().unwrap_or(other).to_string(),
    }
}

/// Axis label (with units) of a column.
pub fn axis_label(col: &str) -> String {
    match col {
        "z_c" => "collapse redshift z_c".into(),
        "beta" => "initial slope β".into(),
        "concentration" => "concentration c".into(),
        "mass_msun_h" => "halo mass M [M⊙/h]".into(),
        "smoothing_mass_msun_h" => "smoothing mass M_f [M⊙/h]".into(),
        "smoothing_mass_ratio" => "M_f / M".into(),
        "central_ratio" => "δ̄ᵢ(0) / δ̄ᵢ(Rᵢ)".into(),
        "central_ratio_max" => "(δ̄ᵢ(0) / δ̄ᵢ(Rᵢ))ₘₐₓ".into(),
        "radius_ratio" => "Rᵥᵢᵣ / Rₜₐ".into(),
        "delta_c" => "Δ_c (relative to critical)".into(),
        "delta_c_mean" => "Δ_c (relative to mean matter)".into(),
        "u_ta" => "Uₜₐ [uniform sphere]".into(),
        "k_ta" => "Kₜₐ [uniform sphere]".into(),
        "u_ta_lambda" => "Uₜₐ(Λ) [uniform sphere]".into(),
        "u_vir" => "Uᵥᵢᵣ [uniform sphere]".into(),
        "u_vir_lambda" => "Uᵥᵢᵣ(Λ) [uniform sphere]".into(),
        "sigma0" => "σ₀".into(),
        "gamma" => "γ".into(),
        "r_star" => "r∗ [Mpc/h]".into(),
        "nu" => "peak height ν".into(),
        "theta" => "θ".into(),
        "seed" => "seed δ̄ᵢ(Rᵢ)/aᵢ".into(),
        "nu_mean" => "mean peak height ν".into(),
        "theta_mean" => "mean θ".into(),
        other => other.to_string(),
    }
}

pub(crate) fn short(col: &str) -> &str {
    match col {
        "beta" => "β",
        "concentration" => "c",
        "mass_msun_h" => "M",
        "smoothing_mass_msun_h" => "M_f",
        "smoothing_mass_ratio" => "M_f/M",
        "central_ratio" => "δ̄(0)/δ̄(R)",
        "preset" => "cosmology",
        "final_profile" => "final",
        "initial_profile" => "initial",
        "k_ta" => "Kₜₐ",
        "u_ta" => "Uₜₐ",
        "u_ta_lambda" => "Uₜₐ(Λ)",
        "u_vir" => "Uᵥᵢᵣ",
        "u_vir_lambda" => "Uᵥᵢᵣ(Λ)",
        other => other,
    }
}

/// The swept columns that still vary across the run's records, in sweep order, with
/// `output.color_by` moved last (the last column sets the colours).
pub fn varying(loaded: &Loaded, records: &[Record]) -> Vec<String> {
    let mut cols: Vec<String> = Vec::new();
    for (dotted, _) in sweep::swept_keys(&loaded.run) {
        let col = flat_name(dotted);
        let first = records.first().map(|r| r.get(&col).csv());
        if records.iter().any(|r| Some(r.get(&col).csv()) != first) && !cols.contains(&col) {
            cols.push(col);
        }
    }
    if let Some(c) = &loaded.run.output.color_by
        && let Some(i) = cols.iter().position(|x| x == c)
    {
        let c = cols.remove(i);
        cols.push(c);
    }
    cols
}

/// The varying columns other than `x` and the columns zipped with it: one line each.
pub(crate) fn others_than(loaded: &Loaded, records: &[Record], x: &str) -> Vec<String> {
    let partners: Vec<String> = zipped_groups(loaded)
        .into_iter()
        .filter(|g| g.iter().any(|c| c == x))
        .flatten()
        .collect();
    varying(loaded, records)
        .into_iter()
        .filter(|c| c != x && !partners.contains(c))
        .collect()
}

/// A number for a legend: plain when moderate, else in exponent form.
pub(crate) fn pretty(v: &crate::output::Scalar) -> String {
    match v {
        crate::output::Scalar::Num(x) if *x != 0.0 && (x.abs() >= 1e4 || x.abs() < 1e-2) => {
            format!("{x:e}")
        }
        crate::output::Scalar::Num(x) => format!("{x}"),
        other => other.csv(),
    }
}

/// The `[sweep] zip` groups as flat column names: zipped columns share one line style.
fn zipped_groups(loaded: &Loaded) -> Vec<Vec<String>> {
    loaded
        .run
        .sweep
        .iter()
        .flat_map(|s| &s.zip)
        .map(|group| group.iter().map(|k| flat_name(k)).collect())
        .collect()
}

/// Groups of records sharing the values of `keys`, in first-appearance order, with a label
/// and the value index of each key that sets the style (zipped followers excluded).
pub(crate) fn groups<'a>(
    loaded: &Loaded,
    records: &'a [Record],
    keys: &[String],
) -> Vec<(String, Vec<usize>, Vec<&'a Record>)> {
    let zips = zipped_groups(loaded);
    // the style value of key i: its own value, or the joint value of its zip group (led by
    // its first member; the others are skipped)
    let style_value = |i: usize, values: &[String]| -> Option<String> {
        match zips.iter().find(|g| g.contains(&keys[i])) {
            Some(g) if g[0] != keys[i] && keys.contains(&g[0]) => None,
            Some(g) => Some(
                keys.iter()
                    .zip(values)
                    .filter(|(k, _)| g.contains(k))
                    .map(|(_, v)| v.as_str())
                    .collect::<Vec<_>>()
                    .join("|"),
            ),
            None => Some(values[i].clone()),
        }
    };
    let mut out: Vec<(String, Vec<usize>, Vec<&Record>)> = Vec::new();
    let mut seen: Vec<Vec<String>> = vec![Vec::new(); keys.len()];
    for r in records {
        let values: Vec<String> = keys.iter().map(|k| pretty(r.get(k))).collect();
        let label = keys
            .iter()
            .zip(&values)
            .filter(|(_, v)| !v.is_empty())
            .map(|(k, v)| format!("{} = {v}", short(k)))
            .collect::<Vec<_>>()
            .join(", ");
        let idx: Vec<usize> = (0..keys.len())
            .filter_map(|i| {
                let v = style_value(i, &values)?;
                let s = &mut seen[i];
                Some(match s.iter().position(|x| *x == v) {
                    Some(n) => n,
                    None => {
                        s.push(v);
                        s.len() - 1
                    }
                })
            })
            .collect();
        match out.iter_mut().find(|g| g.0 == label) {
            Some(g) => g.2.push(r),
            None => out.push((label, idx, vec![r])),
        }
    }
    out
}

/// The pattern a run file names.
pub(crate) fn dash_of(l: LineStyle) -> Dash {
    match l {
        LineStyle::Solid => Dash::Solid,
        LineStyle::Dashed => Dash::Dashed,
        LineStyle::Dotted => Dash::Dotted,
        LineStyle::DotDashed => Dash::DotDashed,
        LineStyle::DotDotDotDashed => Dash::DotDotDotDashed,
    }
}

/// `output.dashes` as patterns (empty when absent).
pub(crate) fn dashes(loaded: &Loaded) -> Vec<Dash> {
    loaded
        .run
        .output
        .dashes
        .iter()
        .flatten()
        .map(|l| dash_of(*l))
        .collect()
}

/// Colour and pattern of a line from the value indices of its style keys: the last key sets
/// the colour, the first the pattern (from `dashes` when given, which also dash a lone key).
pub(crate) fn style(idx: &[usize], dashes: &[Dash]) -> (Option<usize>, Dash) {
    const DASHES: [Dash; 3] = [Dash::Solid, Dash::Dashed, Dash::Dotted];
    let pick = |i: usize| {
        if dashes.is_empty() {
            DASHES[i % 3]
        } else {
            dashes[i % dashes.len()]
        }
    };
    match idx {
        [] => (Some(0), dashes.first().copied().unwrap_or_default()),
        [one] => (
            Some(*one),
            if dashes.is_empty() {
                Dash::Solid
            } else {
                pick(*one)
            },
        ),
        [first, rest @ ..] => {
            let colour = rest.iter().fold(0, |acc, &i| acc * 7 + i);
            (Some(colour), pick(*first))
        }
    }
}

fn curve(rs: &[&Record], x: &str, y: &str) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = rs
        .iter()
        .filter_map(|r| Some((r.num(x)?, r.num(y)?)))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// Lines of column `y` against `x`, one per group of the other varying columns.
fn lines(loaded: &Loaded, records: &[Record], x: &str, y: &str, prefix: &str) -> Vec<Series> {
    let others = others_than(loaded, records, x);
    let dashes = dashes(loaded);
    let mut series: Vec<Series> = Vec::new();
    for (label, idx, rs) in groups(loaded, records, &others) {
        let points = curve(&rs, x, y);
        if points.is_empty() || series.iter().any(|s| s.points == points) {
            continue;
        }
        let (color, dash) = style(&idx, &dashes);
        let label = match (prefix.is_empty(), label.is_empty()) {
            (true, _) => label,
            (false, true) => prefix.to_string(),
            (false, false) => format!("{prefix}: {label}"),
        };
        series.push(Series {
            label,
            points,
            color,
            dash,
            ..Series::default()
        });
    }
    series
}

fn x_column(loaded: &Loaded, records: &[Record]) -> String {
    if let Some(x) = &loaded.run.output.x {
        return x.clone();
    }
    let vary = varying(loaded, records);
    vary.iter()
        .max_by_key(|c| {
            let mut v: Vec<String> = records.iter().map(|r| r.get(c).csv()).collect();
            v.sort();
            v.dedup();
            v.len()
        })
        .cloned()
        .unwrap_or_else(|| "z_c".to_string())
}

/// A black reference line of column `y` (deduplicated in x).
fn reference(records: &[Record], x: &str, y: &str, label: &str, dash: Dash) -> Option<Series> {
    let mut pts = curve(&records.iter().collect::<Vec<_>>(), x, y);
    pts.dedup_by(|a, b| a.0 == b.0);
    (!pts.is_empty()).then(|| Series {
        label: label.to_string(),
        points: pts,
        color: None,
        dash,
        ..Series::default()
    })
}

/// The run's figure, or `None` for tables and runs without a figure.
pub fn panels(
    loaded: &Loaded,
    records: &[Record],
    traces: &[Traces],
) -> Result<Option<Vec<Panel>>, CliError> {
    let out = &loaded.run.output;
    let kind = out.figure.unwrap_or(FigureKind::DeltaC);
    let log_x = out.log_x.unwrap_or(false);
    let log_y = out.log_y.unwrap_or(false);
    Ok(Some(match kind {
        FigureKind::Table => return Ok(None),
        // a run that stops before the virial stage has no Δ_c to draw
        FigureKind::DeltaC if records.iter().all(|r| r.num("delta_c").is_none()) => {
            return Ok(None);
        }
        FigureKind::DeltaC => {
            let x = x_column(loaded, records);
            let top_hat_dash = out.top_hat_style.map_or(Dash::Dashed, dash_of);
            let mut panels = Vec::new();
            for (y, top_hat) in [
                ("radius_ratio", "radius_ratio_top_hat"),
                ("delta_c", "delta_c_top_hat"),
            ] {
                let mut series = lines(loaded, records, &x, y, "");
                if out.top_hat.unwrap_or(true) {
                    series.extend(reference(
                        records,
                        &x,
                        top_hat,
                        "standard top-hat",
                        top_hat_dash,
                    ));
                }
                panels.push(Panel {
                    x_label: axis_label(&x),
                    y_label: axis_label(y),
                    log_x,
                    log_y: log_y || (y == "delta_c" && out.log_delta_c.unwrap_or(false)),
                    series,
                    ..Panel::default()
                });
            }
            panels
        }
        FigureKind::Columns => {
            let spec = out.panels.clone().unwrap_or_default();
            let styles = dashes(loaded);
            let mut k = 0;
            spec.iter()
                .filter_map(|cols| cols.split_first())
                .map(|(x, ys)| {
                    let series = ys
                        .iter()
                        .flat_map(|y| {
                            let prefix = if ys.len() > 1 { short(y) } else { "" };
                            let mut s = lines(loaded, records, x, y, prefix);
                            // the y columns' patterns: `output.dashes` in panel order, else
                            // solid, dashed, dotted within each panel
                            let dash = match styles.get(k) {
                                Some(d) => Some(*d),
                                None if ys.len() > 1 => {
                                    let i = ys.iter().position(|c| c == y).unwrap_or(0);
                                    Some([Dash::Solid, Dash::Dashed, Dash::Dotted][i % 3])
                                }
                                None => None,
                            };
                            k += 1;
                            for line in s.iter_mut().filter(|_| dash.is_some()) {
                                line.dash = dash.unwrap_or_default();
                            }
                            s
                        })
                        .collect();
                    Panel {
                        title: String::new(),
                        x_label: axis_label(x),
                        y_label: ys
                            .iter()
                            .map(|y| axis_label(y))
                            .collect::<Vec<_>>()
                            .join(", "),
                        log_x,
                        log_y,
                        series,
                        ..Panel::default()
                    }
                })
                .collect()
        }
        FigureKind::InitialProfiles | FigureKind::Mapping | FigureKind::TurnaroundState => {
            curves::curves_figure(loaded, records, traces, kind)
        }
        FigureKind::Bands => {
            let spec = out.panels.clone().unwrap_or_default();
            spec.iter()
                .filter(|c| c.len() == 3)
                .map(|c| bands_panel(loaded, records, &c[0], &c[1], &c[2], log_x, log_y))
                .collect()
        }
        FigureKind::MassFunction => curves::mass_function(loaded, records, traces),
        FigureKind::ShellExample => curves::shell_example(records, traces),
    }))
}

/// Means against `x` with their ±1σ spread as a shaded band, one colour per group.
fn bands_panel(
    loaded: &Loaded,
    records: &[Record],
    x: &str,
    mean: &str,
    sigma: &str,
    log_x: bool,
    log_y: bool,
) -> Panel {
    let others = others_than(loaded, records, x);
    let dashes = dashes(loaded);
    let mut series = Vec::new();
    for (label, idx, rs) in groups(loaded, records, &others) {
        let (color, _) = style(&idx[idx.len().saturating_sub(1)..], &[]);
        let (_, dash) = style(&idx[..idx.len().min(1)], &dashes);
        let m = curve(&rs, x, mean);
        let s = curve(&rs, x, sigma);
        let shifted = |sign: f64| -> Vec<(f64, f64)> {
            m.iter()
                .zip(&s)
                .map(|(&(x, y), &(_, e))| (x, y + sign * e))
                .collect()
        };
        series.push(Series {
            points: shifted(1.0),
            band: Some(shifted(-1.0)),
            color,
            ..Series::default()
        });
        series.push(Series {
            label,
            points: m,
            color,
            dash,
            ..Series::default()
        });
    }
    Panel {
        x_label: axis_label(x),
        y_label: format!("{} (shaded: ±1σ)", axis_label(mean)),
        log_x,
        log_y,
        series,
        ..Panel::default()
    }
}

/// The table CSV of a `figure = "table"` run: `output.columns` of every record.
pub fn table_csv(loaded: &Loaded, records: &[Record]) -> Option<String> {
    let out = &loaded.run.output;
    if out.figure != Some(FigureKind::Table) {
        return None;
    }
    let cols = out.columns.clone()?;
    let mut text = cols.join(",");
    text.push('\n');
    for r in records {
        let row: Vec<String> = cols.iter().map(|c| r.get(c).csv()).collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    Some(text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::INPUT_COLUMNS;
    use crate::resolve::Overrides;
    use crate::schema::{Provenance, RunFile};
    use rayon::prelude::*;

    /// Shell settings of this test: enough for a figure, fast.
    const OV: Overrides = Overrides {
        shells_count: Some(100),
        shells_safety: Some(1e-2),
    };

    /// Every paper figure has at least one line of two or more points in every panel (a
    /// broken grouping draws single points, which is invisible in a PNG).
    #[test]
    fn every_paper_figure_draws_lines_in_every_panel() {
        let runs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../runs");
        let mut checked = 0;
        for entry in std::fs::read_dir(&runs).unwrap() {
            let path = entry.unwrap().path();
            let name = crate::run::stem(&path);
            if !name.starts_with("fig_") {
                continue;
            }
            let mut loaded = crate::resolve::load(&path).unwrap();
            loaded.run.deltac = Some(Provenance {
                version: String::new(),
                source: name.clone(),
                base_dir: loaded.base_dir.to_string_lossy().into_owned(),
                shells_count: OV.shells_count,
                shells_safety: OV.shells_safety,
                ..Provenance::default()
            });
            let plan = crate::run::plan(&loaded, OV).unwrap();
            let ctx = crate::evaluate::Context {
                file: loaded.file.clone(),
            };
            let eval = deltac::Evaluator::new();
            let kind = loaded
                .run
                .output
                .figure
                .filter(|k| crate::traces::needed(*k));
            let record_shells = loaded.run.output.record_shells.as_deref();
            let stored: Vec<_> = plan
                .par_iter()
                .enumerate()
                .map(|(i, p)| {
                    crate::run::evaluate_point(&eval, &ctx, i, p, kind, record_shells).unwrap()
                })
                .collect();
            let records: Vec<Record> = stored.iter().map(|s| s.record.clone()).collect();
            let traces: Vec<_> = stored.into_iter().map(|s| s.traces).collect();
            let panels = panels(&loaded, &records, &traces)
                .unwrap()
                .expect("a figure");
            assert!(!panels.is_empty(), "{name}: no panels");
            for (k, p) in panels.iter().enumerate() {
                assert!(
                    p.series.iter().any(|s| s.points.len() >= 2),
                    "{name}: panel {k} ({}) has no line",
                    p.y_label
                );
            }
            checked += 1;
        }
        // 14 figures, fig:density_profiles_gen in two run files (top and bottom panels)
        assert_eq!(checked, 15, "the paper has 14 figures");
    }

    #[test]
    fn every_sweepable_key_maps_to_an_input_column() {
        let mut run = RunFile::default();
        for (dotted, _) in run.axes() {
            let col = flat_name(dotted);
            assert!(
                INPUT_COLUMNS.contains(&col.as_str()),
                "{dotted} -> {col} is not an input column"
            );
        }
    }
}
