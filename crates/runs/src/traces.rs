//! The curves a figure draws for one point, computed with the point and stored in its point
//! file, so that figures are drawn from stored results only: the initial profile, the x → y
//! mapping, the turn-around state, the Watson et al. mass-function rescaling and the shell
//! code's tracks and energy history.

use std::collections::BTreeMap;

use deltac::{Evaluator, Outcome};

use crate::error::CliError;
use crate::evaluate::{self, Context};
use crate::resolve::Point;
use crate::schema::FigureKind;

/// Named curves of one point, each a list of (x, y).
pub type Traces = BTreeMap<String, Vec<(f64, f64)>>;

/// Number of samples along x for profile curves.
const SAMPLES: usize = 200;
/// Samples of the turn-around figures: geometric in x from this value to 0.1 (so the centre,
/// where steep profiles pile up, is resolved) …
const TA_X_MIN: f64 = 0.02;
/// … with this many points, then evenly spaced from 0.1 to 1 with [`SAMPLES`] points.
const TA_INNER_SAMPLES: usize = 30;
/// Halo masses (M_⊙/h) of the mass-function figure: 10⁹ … 10¹⁵ as in fig:mass_func.
const MASS_FUNCTION_RANGE: (f64, f64) = (1e9, 1e15);
/// Points per mass-function curve.
const MASS_FUNCTION_SAMPLES: u32 = 60;

/// Shells drawn by the shell-example figure when `output.record_shells` is absent: spread
/// from the innermost to the outermost (fractions of N).
const EXAMPLE_SHELL_FRACTIONS: [f64; 6] = [0.0, 0.01, 0.05, 0.2, 0.5, 1.0];

/// Steps between the samples of a shell-example run (shellsim's `energy_interval`; its
/// default, 1000, would give a few dozen samples of a reduced-resolution run). The energy
/// error of those runs is therefore the maximum over every tenth step.
pub const EXAMPLE_SAMPLE_INTERVAL: u64 = 10;
/// At most this many samples of each shell-example curve are stored (evenly thinned).
const TRACE_POINTS: usize = 2000;

/// Every k-th point of `points` (and the last) so that at most [`TRACE_POINTS`] remain.
fn thin(points: impl ExactSizeIterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let n = points.len();
    let step = n.div_ceil(TRACE_POINTS).max(1);
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(n / step + 2);
    for (i, p) in points.enumerate() {
        if i % step == 0 || i + 1 == n {
            out.push(p);
        }
    }
    out
}

/// Whether figures of `kind` draw stored traces.
pub fn needed(kind: FigureKind) -> bool {
    matches!(
        kind,
        FigureKind::InitialProfiles
            | FigureKind::Mapping
            | FigureKind::TurnaroundState
            | FigureKind::MassFunction
            | FigureKind::ShellExample
    )
}

/// The shells a shell-example figure follows in a run of `n` shells.
pub fn recorded_shells(record_shells: Option<&[u64]>, n: usize) -> Vec<usize> {
    let mut list: Vec<usize> = match record_shells {
        Some(list) => list
            .iter()
            .map(|&i| usize::try_from(i).unwrap_or(usize::MAX).min(n - 1))
            .collect(),
        None => EXAMPLE_SHELL_FRACTIONS
            .iter()
            .map(|f| ((f * n as f64) as usize).min(n - 1))
            .collect(),
    };
    list.dedup();
    list
}

/// The traces of point `index` for a figure of `kind`, from its outcome.
pub fn traces(
    eval: &Evaluator,
    ctx: &Context,
    index: usize,
    p: &Point,
    out: &Outcome,
    kind: FigureKind,
) -> Result<Traces, CliError> {
    let mut t = Traces::new();
    let fail = |what: &str, e: &dyn std::fmt::Display| CliError::Physics {
        file: ctx.file.clone(),
        index,
        what: what.to_string(),
        message: e.to_string().replace('\n', " "),
    };
    let cosmology =
        cosmo::Cosmology::new(p.cosmology).map_err(|e| fail("cosmology for the figure", &e))?;
    match kind {
        FigureKind::ShellExample => {
            if let Some(s) = &out.shells {
                for track in s.tracks.iter() {
                    let name = |q: &str| format!("{q}/x={:.3}", track.x);
                    let q = &track.points;
                    t.insert(name("radius"), thin(q.iter().map(|q| (q.time, q.radius))));
                    t.insert(
                        name("velocity"),
                        thin(q.iter().map(|q| (q.time, q.velocity))),
                    );
                    t.insert(
                        name("mass"),
                        thin(q.iter().map(|q| (q.time, q.enclosed_mass))),
                    );
                }
                let energy = s.energy_history.iter();
                t.insert(
                    "energy".into(),
                    thin(energy.map(|e| (e.time, e.relative_change))),
                );
            }
        }
        FigureKind::MassFunction => {
            let Some(dc) = out.delta_c else {
                return Ok(t);
            };
            let z = p.z_c;
            let spectrum = peaks::EisensteinHu::new(&cosmology, peaks::EhForm::Wiggles)
                .map_err(|e| fail("Eisenstein & Hu spectrum for the figure", &e))?;
            let growth = cosmology
                .growth(1.0 / (1.0 + z))
                .and_then(|d| Ok(d / cosmology.growth(1.0)?))
                .map_err(|e| fail(&format!("growth factor (collapse.z_c = {z})"), &e))?;
            let (lo, hi) = MASS_FUNCTION_RANGE;
            let mut pts = Vec::new();
            let mut misread = Vec::new();
            for i in 0..=MASS_FUNCTION_SAMPLES {
                let m = lo * (hi / lo).powf(f64::from(i) / f64::from(MASS_FUNCTION_SAMPLES));
                let sigma = peaks::sigma_top_hat_mass(&spectrum, &cosmology, m)
                    .map_err(|e| fail(&format!("σ(M) at M = {m:e}"), &e))?
                    * growth;
                let g = virial::watson_rescaling(
                    &cosmology,
                    virial::Overdensity::Critical(dc.critical),
                    sigma,
                    z,
                )
                .map_err(|e| fail(&format!("Watson rescaling (Δ_c = {})", dc.critical), &e))?;
                pts.push((m, g));
                // the same number taken as relative to the mean density (the errata's reading)
                let g = virial::watson_rescaling(
                    &cosmology,
                    virial::Overdensity::Mean(dc.critical),
                    sigma,
                    z,
                )
                .map_err(|e| fail(&format!("Watson rescaling (Δ_c = {})", dc.critical), &e))?;
                misread.push((m, g));
            }
            t.insert("watson".into(), pts);
            t.insert("watson_critical_as_mean".into(), misread);
        }
        FigureKind::InitialProfiles | FigureKind::Mapping | FigureKind::TurnaroundState => {
            let context = eval
                .context(&cosmology, p.z_c, p.seed)
                .map_err(|e| evaluate::cli_error(ctx, index, e))?;
            let profile = eval
                .profile(&context, &p.initial)
                .map_err(|e| evaluate::cli_error(ctx, index, e))?;
            if kind == FigureKind::InitialProfiles {
                let xs: Vec<f64> = (0..=SAMPLES).map(|i| i as f64 / SAMPLES as f64).collect();
                t.insert(
                    "shape".into(),
                    xs.iter().map(|&x| (x, profile.shape(x))).collect(),
                );
                t.insert(
                    "local_shape".into(),
                    xs.iter().map(|&x| (x, profile.local_shape(x))).collect(),
                );
            } else {
                let analytic = deltac::AnalyticCollapse::new(
                    &cosmology,
                    profile.as_ref(),
                    context.seed().value(),
                )
                .map_err(|e| fail("analytic mapping for the figure", &e))?;
                turnaround_traces(&analytic, &mut t)
                    .map_err(|e| fail("analytic mapping for the figure", &e))?;
            }
        }
        _ => {}
    }
    Ok(t)
}

/// The mapping y(x) and the turn-around state (𝓋²_ta of eq:v_def, ϱ_ta and 𝓜_ta against y)
/// on the figure grid, from the analytic mapping.
fn turnaround_traces(
    analytic: &deltac::AnalyticCollapse,
    t: &mut Traces,
) -> Result<(), deltac::CollapseError> {
    let inner = (0..TA_INNER_SAMPLES)
        .map(|i| TA_X_MIN * (0.1 / TA_X_MIN).powf(i as f64 / TA_INNER_SAMPLES as f64));
    let outer = (0..=SAMPLES).map(|i| 0.1 + 0.9 * i as f64 / SAMPLES as f64);
    let xs: Vec<f64> = inner.chain(outer).collect();
    let shells = xs
        .iter()
        .map(|&x| analytic.shell(x))
        .collect::<Result<Vec<_>, _>>()?;
    let n = xs.len();
    let mut mapping = vec![(0.0, 0.0)];
    let mut velocity_squared = Vec::with_capacity(n);
    let mut density = Vec::with_capacity(n);
    let mut mass = vec![(0.0, 0.0)];
    for i in 0..n {
        let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let s = &shells[i];
        mapping.push((xs[i], s.y));
        velocity_squared.push((s.y, s.velocity_squared));
        // ϱ_ta = d𝓜/d(y³) by centred differences of x³ against y³ (eq:varrho_ta).
        density.push((
            s.y,
            (xs[hi].powi(3) - xs[lo].powi(3)) / (shells[hi].y.powi(3) - shells[lo].y.powi(3)),
        ));
        mass.push((s.y, xs[i].powi(3)));
    }
    t.insert("mapping".into(), mapping);
    t.insert("velocity_squared".into(), velocity_squared);
    t.insert("density".into(), density);
    t.insert("mass".into(), mass);
    Ok(())
}
