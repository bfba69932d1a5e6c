//! What each run's figure shows: panels built from its stored records (and, for profile,
//! mapping, mass-function and shell figures, from the curves stored with each point).
//!
//! Lines: the x axis is `output.x` (default: the swept column with most values); every
//! combination of the other swept columns is one line, coloured by the last of them and dashed
//! by the first when there are two or more.

use crate::curves;
use crate::error::CliError;
use crate::legend::{axis_label, dash_of, dashes, groups, others_than, short, style, varying};
use crate::output::Record;
use crate::plot::{Dash, Errors, Panel, Series, TopAxis};
use crate::resolve::Loaded;
use crate::schema::FigureKind;
use crate::traces::Traces;

/// The column holding the absolute error of column `y` (null where it has none).
pub fn error_column(y: &str) -> String {
    format!("{y}_error")
}

fn curve(rs: &[&Record], x: &str, y: &str) -> Vec<(f64, f64)> {
    with_errors(rs, x, y).0
}

/// The points (x, y) of `rs` in increasing x, and the errors of y from `<y>_error` when any
/// record has one.
fn with_errors(rs: &[&Record], x: &str, y: &str) -> (Vec<(f64, f64)>, Option<Errors>) {
    let e = error_column(y);
    let mut pts: Vec<((f64, f64), Option<f64>)> = rs
        .iter()
        .filter_map(|r| Some(((r.num(x)?, r.num(y)?), r.num(&e))))
        .collect();
    pts.sort_by(|a, b| a.0.0.total_cmp(&b.0.0));
    let (pts, errors): (Vec<(f64, f64)>, Vec<Option<f64>>) = pts.into_iter().unzip();
    let any = errors.iter().any(Option::is_some);
    (pts, any.then_some(errors))
}

/// Lines of column `y` against `x`, one per group of the other varying columns.
fn lines(loaded: &Loaded, records: &[Record], x: &str, y: &str, prefix: &str) -> Vec<Series> {
    let others = others_than(loaded, records, x);
    let dashes = dashes(loaded);
    let mut series: Vec<Series> = Vec::new();
    for (label, idx, rs) in groups(loaded, records, &others) {
        let (points, errors) = with_errors(&rs, x, y);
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
            errors,
            ..Series::default()
        });
    }
    series
}

/// The records of halos that virialize inside their turn-around radius: a realistic halo
/// beyond it (`inside_turnaround = "no"`) is outside the model's domain and is left out of
/// Δ_c figures (a gap in its line), never drawn as if it were a result.
pub fn inside_turnaround(records: &[Record]) -> Vec<Record> {
    records
        .iter()
        .filter(|r| r.get("inside_turnaround").csv() != "no")
        .cloned()
        .collect()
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

/// Axis labels joined by commas, each once, a bracketed suffix they all share ("[uniform
/// sphere]") said once at the end.
fn joined(labels: &[String]) -> String {
    let mut distinct: Vec<String> = Vec::new();
    for l in labels {
        if !distinct.contains(l) {
            distinct.push(l.clone());
        }
    }
    let labels = &distinct[..];
    let suffix = labels
        .first()
        .and_then(|l| l.rfind(" [").map(|i| l[i..].to_string()))
        .filter(|s| labels.iter().all(|l| l.ends_with(s.as_str())));
    match suffix {
        Some(s) if labels.len() > 1 => {
            let heads: Vec<&str> = labels.iter().map(|l| &l[..l.len() - s.len()]).collect();
            format!("{}{s}", heads.join(", "))
        }
        _ => labels.join(", "),
    }
}

/// A black reference line of column `y` (deduplicated in x).
fn reference(records: &[Record], x: &str, y: &str, label: &str, dash: Dash) -> Option<Series> {
    let (pts, errors) = with_errors(&records.iter().collect::<Vec<_>>(), x, y);
    let mut pairs: Vec<((f64, f64), Option<f64>)> = match &errors {
        Some(e) => pts.into_iter().zip(e.iter().copied()).collect(),
        None => pts.into_iter().map(|p| (p, None)).collect(),
    };
    pairs.dedup_by(|a, b| a.0.0 == b.0.0);
    let (points, e): (Vec<(f64, f64)>, Vec<Option<f64>>) = pairs.into_iter().unzip();
    (!points.is_empty()).then(|| Series {
        label: label.to_string(),
        points,
        color: None,
        dash,
        errors: errors.map(|_| e),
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
            let records = &inside_turnaround(records);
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
            // `output.dashes` are the y columns' patterns when a panel has several, else
            // those of the lines (the values of the first varying column, as elsewhere)
            let per_column = spec.iter().any(|c| c.len() > 2);
            let mut k = 0;
            let mut panels: Vec<Panel> = Vec::new();
            for (x, ys) in spec.iter().filter_map(|cols| cols.split_first()) {
                let mut series: Vec<Series> = ys
                    .iter()
                    .enumerate()
                    .flat_map(|(i, y)| {
                        let prefix = if ys.len() > 1 { short(y) } else { "" };
                        let mut s = lines(loaded, records, x, y, prefix);
                        // the y columns' patterns: `output.dashes` in panel order, else
                        // solid, dashed, dotted within each panel
                        let dash = match styles.get(k) {
                            Some(d) if per_column => Some(*d),
                            Some(_) => None,
                            None if ys.len() > 1 => {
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
                let y_labels: Vec<String> = ys.iter().map(|y| axis_label(y)).collect();
                match panels.last_mut() {
                    // onto the previous panel's top axis
                    Some(prev) if out.top_x.as_deref() == Some(x.as_str()) => {
                        let prefix = format!("{} (top axis)", short(x));
                        for s in &mut series {
                            s.top = true;
                            s.label = if s.label.is_empty() {
                                prefix.clone()
                            } else {
                                format!("{}, against {prefix}", s.label)
                            };
                        }
                        prev.series.extend(series);
                        prev.top_x = Some(TopAxis {
                            label: axis_label(x),
                            log: log_x,
                        });
                        prev.y_label = joined(&[prev.y_label.clone(), joined(&y_labels)]);
                    }
                    _ => panels.push(Panel {
                        x_label: axis_label(x),
                        y_label: joined(&y_labels),
                        log_x,
                        log_y,
                        series,
                        ..Panel::default()
                    }),
                }
            }
            panels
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
        let (m, errors) = with_errors(&rs, x, mean);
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
            errors,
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
    use crate::output::{INPUT_COLUMNS, Scalar};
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
                max_cost: crate::schedule::DEFAULT_MAX_COST,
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
            // every character of every title, axis label and legend is in the embedded fonts
            let mut texts = vec![loaded.run.output.title.clone().unwrap_or_default()];
            for p in &panels {
                texts.extend([p.title.clone(), p.x_label.clone(), p.y_label.clone()]);
                texts.extend(p.top_x.iter().map(|t| t.label.clone()));
                texts.extend(p.series.iter().map(|s| s.label.clone()));
            }
            for t in &texts {
                let missing = crate::markup::missing(t);
                assert!(
                    missing.is_empty(),
                    "{name}: no glyph for {missing:?} in {t:?}"
                );
            }
            for (k, p) in panels.iter().enumerate() {
                assert!(
                    p.series.iter().any(|s| s.points.len() >= 2),
                    "{name}: panel {k} ({}) has no line",
                    p.y_label
                );
            }
            checked += 1;
        }
        // the paper's 14 figures, fig:density_profiles_gen in two run files (top and bottom
        // panels), and the three that go beyond the paper (issue 19's realistic halos)
        assert_eq!(
            checked,
            15 + 3,
            "the paper has 14 figures, and three go beyond it"
        );
    }

    /// A record of a β sweep with the given y columns (`None`: null).
    fn rec(beta: f64, cols: &[(&str, Option<f64>)]) -> Record {
        let mut r = Record::from(vec![("beta", Scalar::num(beta))]);
        for (c, v) in cols {
            r.set(c, v.map_or(Scalar::Null, Scalar::num));
        }
        r
    }

    fn beta_run(output: &str) -> Loaded {
        let text = format!(
            "[cosmology]\npreset = \"eds\"\n[initial]\nprofile = \"power-law\"\n\
             beta = [1, 2, 3]\ncentral_ratio = 1.5\n[final]\nprofile = \"nfw\"\n\
             concentration = 5\n[output]\n{output}"
        );
        crate::resolve::parse(std::path::Path::new("t.toml"), &text, ".".into()).unwrap()
    }

    #[test]
    fn a_column_with_an_error_column_gets_error_bars_in_every_record_figure() {
        // records out of x order, one without an error (null): the errors follow their points
        let records = vec![
            rec(
                3.0,
                &[("delta_c", Some(120.0)), ("delta_c_error", Some(3.0))],
            ),
            rec(
                1.0,
                &[("delta_c", Some(100.0)), ("delta_c_error", Some(2.0))],
            ),
            rec(2.0, &[("delta_c", Some(110.0)), ("delta_c_error", None)]),
        ];
        // the same records with one more column
        let with = |column: &str, value: f64| -> Vec<Record> {
            records
                .iter()
                .map(|r| {
                    let mut r = r.clone();
                    r.set(column, Scalar::num(value));
                    r
                })
                .collect()
        };
        let with_ratio = with("radius_ratio", 0.5);
        let want = Some(vec![Some(2.0), None, Some(3.0)]);
        // figure = "delta-c": the Δ_c panel has bars, the radius panel (no error column) none
        let figs = panels(&beta_run("top_hat = false"), &with_ratio, &[])
            .unwrap()
            .unwrap();
        assert_eq!(figs[1].series[0].points[0], (1.0, 100.0));
        assert_eq!(figs[1].series[0].errors, want);
        assert_eq!(figs[0].series[0].errors, None);
        // figure = "columns"
        let loaded = beta_run("figure = \"columns\"\npanels = [[\"beta\", \"delta_c\"]]");
        let figs = panels(&loaded, &records, &[]).unwrap().unwrap();
        assert_eq!(figs[0].series[0].errors, want);
        // figure = "bands": the mean's errors
        let bands = with("delta_c_sigma", 1.0);
        let loaded =
            beta_run("figure = \"bands\"\npanels = [[\"beta\", \"delta_c\", \"delta_c_sigma\"]]");
        let p = bands_panel(
            &loaded,
            &bands,
            "beta",
            "delta_c",
            "delta_c_sigma",
            false,
            false,
        );
        assert_eq!(p.series[1].errors, want);
        // and the figure draws
        let dir = std::env::temp_dir().join(format!("deltac-errbars-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = crate::plot::render(&dir.join("f"), "Δ_{c} ± error", &figs).unwrap();
        assert!(files.iter().all(|f| f.is_file()));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_top_x_that_is_no_column_is_refused_naming_the_key() {
        let loaded =
            beta_run("figure = \"columns\"\npanels = [[\"beta\", \"delta_c\"]]\ntop_x = \"conc\"");
        let e = crate::output::check_output(&loaded)
            .unwrap_err()
            .to_string();
        assert!(e.contains("output.top_x") && e.contains("\"conc\""), "{e}");
    }

    #[test]
    fn every_sweepable_key_maps_to_an_input_column() {
        let mut run = RunFile::default();
        for (dotted, _) in run.axes() {
            let col = crate::legend::flat_name(dotted);
            assert!(
                INPUT_COLUMNS.contains(&col.as_str()),
                "{dotted} -> {col} is not an input column"
            );
        }
    }
}
