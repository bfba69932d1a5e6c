//! Figures drawn from the curves stored with each point (`traces`): initial profiles, the
//! x → y mapping, the turn-around state, the mass-function rescaling and the shell-code
//! example.

use crate::legend::{axis_label, dashes, groups, pretty, short, style, varying};
use crate::output::Record;
use crate::plot::{Dash, Panel, Series};
use crate::resolve::Loaded;
use crate::schema::FigureKind;
use crate::traces::Traces;

/// The stored curve `name` of a point (empty if it has none).
fn curve(t: &Traces, name: &str) -> Vec<(f64, f64)> {
    t.get(name).cloned().unwrap_or_default()
}

/// The legend entry of the comparison curves of [`mass_function`].
pub const CRITICAL_AS_MEAN: &str = "Δ_{c}(critical) used as Δ_{mean} (thin dashed)";

/// The panel a record goes to: "k = v, …" over the `panel_by` columns.
fn panel_key(panel_by: &[String], rec: &Record) -> String {
    panel_by
        .iter()
        .map(|k| format!("{} = {}", short(k), pretty(rec.get(k))))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Index of the panel titled `key` in `panels`, added by `blank` when absent.
fn slot<T>(panels: &mut Vec<(String, T)>, key: &str, blank: impl FnOnce() -> T) -> usize {
    match panels.iter().position(|p| p.0 == key) {
        Some(i) => i,
        None => {
            panels.push((key.to_string(), blank()));
            panels.len() - 1
        }
    }
}

/// f_Δ/f_178 (Watson et al. 2013) against M for each point's Δ_c, σ(M) from the embedded
/// Eisenstein & Hu spectrum of the point's cosmology, scaled to z_c with the exact growth;
/// one panel per value of the `panel_by` columns (fig:mass_func: z_c = 0, 1, 3). Beside each
/// curve, thin and dashed in its colour, the same fit with Δ_c relative to the *critical*
/// density passed as if it were relative to the mean: the reading that gives the paper's
/// "factor of a few".
pub fn mass_function(loaded: &Loaded, records: &[Record], traces: &[Traces]) -> Vec<Panel> {
    let panel_by = loaded.run.output.panel_by.clone().unwrap_or_default();
    let others: Vec<String> = varying(loaded, records)
        .into_iter()
        .filter(|c| !panel_by.contains(c))
        .collect();
    let group_list = groups(loaded, records, &others);
    let dashes = dashes(loaded);
    let mut panels: Vec<(String, Panel)> = Vec::new();
    for (rec, t) in records.iter().zip(traces) {
        let pts = curve(t, "watson");
        // a halo beyond its turn-around radius is outside the model's domain (figures)
        if pts.is_empty() || rec.get("inside_turnaround").csv() == "no" {
            continue;
        }
        let key = panel_key(&panel_by, rec);
        let (label, idx) = group_of(&group_list, rec);
        let (color, dash) = style(&idx, &dashes);
        let i = slot(&mut panels, &key, || Panel {
            title: key.clone(),
            x_label: axis_label("mass_msun_h"),
            y_label: "f_{Δ} / f_{178} (Watson et al. 2013)".into(),
            log_x: true,
            log_y: loaded.run.output.log_y.unwrap_or(false),
            ..Panel::default()
        });
        let panel = &mut panels[i].1;
        panel.series.push(Series {
            label,
            points: pts,
            color,
            dash,
            ..Series::default()
        });
        let misread = curve(t, "watson_critical_as_mean");
        if !misread.is_empty() {
            panel.series.push(Series {
                points: misread,
                color,
                dash: Dash::Dashed,
                faint: true,
                ..Series::default()
            });
        }
    }
    for (_, p) in &mut panels {
        if p.series.iter().any(|s| s.faint) {
            // a legend-only entry for the comparison curves
            p.series.push(Series {
                label: CRITICAL_AS_MEAN.into(),
                dash: Dash::Dashed,
                faint: true,
                ..Series::default()
            });
        }
    }
    panels.into_iter().map(|(_, p)| p).collect()
}

/// The legend label and style indices of the group holding `rec`.
fn group_of(
    group_list: &[(String, Vec<usize>, Vec<&Record>)],
    rec: &Record,
) -> (String, Vec<usize>) {
    group_list
        .iter()
        .find(|g| g.2.iter().any(|r| std::ptr::eq(*r, rec)))
        .map(|g| (g.0.clone(), g.1.clone()))
        .unwrap_or_default()
}

/// Trajectories, velocities and enclosed masses of the recorded shells, and the energy error,
/// of each shell-code point.
pub fn shell_example(records: &[Record], traces: &[Traces]) -> Vec<Panel> {
    let mut panels: Vec<Panel> = [
        ("H_{0} t", "radius r / R_{0}"),
        ("H_{0} t", "velocity v / (R_{0} H_{0} Ω_{m} / 2)"),
        ("H_{0} t", "enclosed mass m / M_{0}"),
        ("H_{0} t", "energy change (E − E_{0}) / |E_{0}|"),
    ]
    .iter()
    .map(|(x, y)| Panel {
        x_label: x.to_string(),
        y_label: y.to_string(),
        ..Panel::default()
    })
    .collect();
    for (rec, t) in records.iter().zip(traces) {
        if rec.get("method").csv() != "shells" {
            continue;
        }
        // One colour per recorded shell, in the order of their initial radius.
        let mut shells: Vec<(f64, String)> = t
            .keys()
            .filter_map(|k| k.strip_prefix("radius/x="))
            .filter_map(|x| Some((x.parse::<f64>().ok()?, x.to_string())))
            .collect();
        shells.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (k, (_, x)) in shells.iter().enumerate() {
            for (panel, q) in panels.iter_mut().zip(["radius", "velocity", "mass"]) {
                panel.series.push(Series {
                    label: format!("x = {x}"),
                    points: curve(t, &format!("{q}/x={x}")),
                    color: Some(k),
                    ..Series::default()
                });
            }
        }
        panels[3].series.push(Series {
            points: curve(t, "energy"),
            color: None,
            ..Series::default()
        });
    }
    panels
}

/// Fraction of samples left out of the turn-around panels' y range at each end.
const TA_CLIP_QUANTILE: f64 = 0.02;

/// Profile, mapping and turn-around-state figures from each point's stored curves.
pub fn curves_figure(
    loaded: &Loaded,
    records: &[Record],
    traces: &[Traces],
    kind: FigureKind,
) -> Vec<Panel> {
    let vary = varying(loaded, records);
    let panel_by = loaded.run.output.panel_by.clone().unwrap_or_default();
    let others: Vec<String> = vary
        .iter()
        .filter(|c| !panel_by.contains(c))
        .cloned()
        .collect();
    let n_panels = match kind {
        FigureKind::TurnaroundState => 3,
        _ => 1,
    };
    let mut panels: Vec<(String, Vec<Panel>)> = Vec::new();
    let group_list = groups(loaded, records, &others);
    let dashes = dashes(loaded);
    for (rec, t) in records.iter().zip(traces) {
        let key = panel_key(&panel_by, rec);
        let (label, idx) = group_of(&group_list, rec);
        let (color, dash) = style(&idx, &dashes);
        let i = slot(&mut panels, &key, || blank_panels(kind, n_panels, &key));
        let target = &mut panels[i].1;
        let series = |points: Vec<(f64, f64)>, dash: Dash| Series {
            label: label.clone(),
            points,
            color,
            dash,
            ..Series::default()
        };
        match kind {
            FigureKind::InitialProfiles => {
                target[0]
                    .series
                    .push(series(curve(t, "shape"), Dash::Solid));
                let mut local = series(curve(t, "local_shape"), Dash::Dashed);
                local.label = String::new();
                target[0].series.push(local);
            }
            FigureKind::Mapping => target[0].series.push(series(curve(t, "mapping"), dash)),
            FigureKind::TurnaroundState => {
                for (panel, name) in target
                    .iter_mut()
                    .zip(["velocity_squared", "density", "mass"])
                {
                    panel.series.push(series(curve(t, name), dash));
                }
            }
            _ => {}
        }
    }
    panels.into_iter().flat_map(|(_, p)| p).collect()
}

fn blank_panels(kind: FigureKind, n: usize, title: &str) -> Vec<Panel> {
    let labels: &[(&str, &str)] = match kind {
        FigureKind::InitialProfiles => &[(
            "initial radius x = r_{i}/R_{i}",
            "δ̄_{i}(x)/δ̄_{i}(R_{i}) (solid), δ_{i}(x)/δ̄_{i}(R_{i}) (dashed)",
        )],
        FigureKind::Mapping => &[(
            "initial radius x = r_{i}/R_{i}",
            "turn-around radius y = r_{ta}/R_{ta}",
        )],
        _ => &[
            (
                "y = r/R_{ta}",
                "squared velocity 𝓋^{2}_{ta} (eq:v\\_def; clipped near y = 1)",
            ),
            (
                "y = r/R_{ta}",
                "density ϱ_{ta} / mean (clipped at the centre)",
            ),
            ("y = r/R_{ta}", "enclosed mass 𝓜_{ta}(y)/M"),
        ],
    };
    labels
        .iter()
        .take(n)
        .map(|(x, y)| Panel {
            title: title.to_string(),
            x_label: x.to_string(),
            y_label: y.to_string(),
            // the turn-around density and v² span many decades near the centre
            log_y: y.starts_with("density") || y.starts_with("squared"),
            // steep profiles at the no-crossing limit diverge at the centre
            clip_quantile: y.contains("clipped").then_some(TA_CLIP_QUANTILE),
            ..Panel::default()
        })
        .collect()
}
