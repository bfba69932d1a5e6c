//! Figures drawn from the curves stored with each point (`traces`): initial profiles, the
//! x → y mapping, the turn-around state, the mass-function rescaling and the shell-code
//! example.

use crate::figures::{axis_label, groups, pretty, short, style, varying};
use crate::output::Record;
use crate::plot::{Dash, Panel, Series};
use crate::resolve::Loaded;
use crate::schema::FigureKind;
use crate::traces::Traces;

/// The stored curve `name` of a point (empty if it has none).
fn curve(t: &Traces, name: &str) -> Vec<(f64, f64)> {
    t.get(name).cloned().unwrap_or_default()
}

/// f_Δ/f_178 (Watson et al. 2013) against M for each point's Δ_c, σ(M) from the embedded
/// Eisenstein & Hu spectrum of the point's cosmology, scaled to z_c with the exact growth.
pub fn mass_function(loaded: &Loaded, records: &[Record], traces: &[Traces]) -> Vec<Panel> {
    let others = varying(loaded, records);
    let mut series = Vec::new();
    for (index, (rec, t)) in records.iter().zip(traces).enumerate() {
        let pts = curve(t, "watson");
        if pts.is_empty() {
            continue;
        }
        let label = others
            .iter()
            .map(|k| format!("{} = {}", short(k), pretty(rec.get(k))))
            .collect::<Vec<_>>()
            .join(", ");
        series.push(Series {
            label,
            points: pts,
            color: Some(index),
            dash: Dash::Solid,
        });
    }
    vec![Panel {
        title: String::new(),
        x_label: axis_label("mass_msun_h"),
        y_label: "f_Δ / f_178 (Watson et al. 2013)".into(),
        log_x: true,
        log_y: false,
        series,
        clip_quantile: None,
    }]
}

/// Trajectories, velocities and enclosed masses of the recorded shells, and the energy error,
/// of each shell-code point.
pub fn shell_example(records: &[Record], traces: &[Traces]) -> Vec<Panel> {
    let mut panels: Vec<Panel> = [
        ("H₀ t", "radius r / R₀"),
        ("H₀ t", "velocity v / (R₀ H₀ Ω_m / 2)"),
        ("H₀ t", "enclosed mass m / M₀"),
        ("H₀ t", "energy change (E − E₀) / |E₀|"),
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
                    dash: Dash::Solid,
                });
            }
        }
        panels[3].series.push(Series {
            label: String::new(),
            points: curve(t, "energy"),
            color: None,
            dash: Dash::Solid,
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
    for (rec, t) in records.iter().zip(traces) {
        let key = panel_by
            .iter()
            .map(|k| format!("{} = {}", short(k), pretty(rec.get(k))))
            .collect::<Vec<_>>()
            .join(", ");
        let (label, idx) = group_list
            .iter()
            .find(|g| g.2.iter().any(|r| std::ptr::eq(*r, rec)))
            .map(|g| (g.0.clone(), g.1.clone()))
            .unwrap_or_default();
        let (color, _) = style(&idx[idx.len().saturating_sub(1)..]);
        let (_, dash) = if idx.len() > 1 {
            style(&idx)
        } else {
            (None, Dash::Solid)
        };
        let slot = match panels.iter().position(|p| p.0 == key) {
            Some(i) => i,
            None => {
                panels.push((key.clone(), blank_panels(kind, n_panels, &key)));
                panels.len() - 1
            }
        };
        let target = &mut panels[slot].1;
        let series = |points: Vec<(f64, f64)>, dash: Dash| Series {
            label: label.clone(),
            points,
            color,
            dash,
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
                for (panel, name) in target.iter_mut().zip(["velocity", "density", "mass"]) {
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
            "initial radius x = r_i/R_i",
            "δ̄_i(x)/δ̄_i(R_i) (solid), δ_i(x)/δ̄_i(R_i) (dashed)",
        )],
        FigureKind::Mapping => &[(
            "initial radius x = r_i/R_i",
            "turn-around radius y = r_ta/R_ta",
        )],
        _ => &[
            (
                "y = r/R_ta",
                "velocity v_ta (eq:v_def; clipped at the centre)",
            ),
            ("y = r/R_ta", "density ϱ_ta / mean (clipped at the centre)"),
            ("y = r/R_ta", "enclosed mass M_ta(y)/M"),
        ],
    };
    labels
        .iter()
        .take(n)
        .map(|(x, y)| Panel {
            title: title.to_string(),
            x_label: x.to_string(),
            y_label: y.to_string(),
            // the turn-around density spans many decades near the centre
            log_y: y.starts_with("density"),
            // steep profiles at the no-crossing limit diverge at the centre
            clip_quantile: y.contains("clipped").then_some(TA_CLIP_QUANTILE),
            ..Panel::default()
        })
        .collect()
}
