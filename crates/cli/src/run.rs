//! `deltac run` and `deltac collect`: resolve, evaluate missing points, assemble results.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use deltac::Evaluator;

use crate::atomic::write_atomic;
use crate::error::CliError;
use crate::evaluate::{self, Context};
use crate::output::{self, Record, Scalar};
use crate::points::{self, Shard, StoredPoint};
use crate::resolve::{self, Loaded, Overrides, Point, Tables};
use crate::schema::{FigureKind, Provenance, RunFile};
use crate::{figures, plot, progress, sweep, traces};

/// Options of `deltac run`.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// `--out`: overrides `output.dir`.
    pub out: Option<PathBuf>,
    /// `--shard K/N`.
    pub shard: Shard,
    /// `--threads`: rayon threads (default: all cores).
    pub threads: Option<usize>,
    /// `--shells-count`, `--shells-safety`.
    pub overrides: Overrides,
    /// `--no-plots`.
    pub no_plots: bool,
    /// `--quiet`: no progress bar.
    pub quiet: bool,
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// The output directory.
    pub dir: PathBuf,
    /// Points in the run.
    pub total: usize,
    /// Points evaluated now (the rest were found on disk or belong to other shards).
    pub evaluated: usize,
    /// Whether `results.*` were written (a whole run, not a shard).
    pub complete: bool,
    /// Wall time of the evaluation.
    pub elapsed: Duration,
    /// Figure files written.
    pub figures: Vec<PathBuf>,
}

/// A resolved point with its inputs record and key.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The typed point.
    pub point: Point,
    /// Its input columns.
    pub inputs: Record,
    /// [`points::key`] of the inputs.
    pub key: String,
}

/// Expand and resolve every point of a loaded run file; duplicates (after dropping keys that
/// do not apply) are kept once, at their first position.
pub fn plan(loaded: &Loaded, ov: Overrides) -> Result<Vec<Planned>, CliError> {
    let expanded = sweep::expand(&loaded.run).map_err(|e| CliError::Invalid {
        file: loaded.file.clone(),
        key: format!("sweep.zip ({})", e.key),
        value: "list".to_string(),
        allowed: e.reason,
    })?;
    let mut out: Vec<Planned> = Vec::with_capacity(expanded.len());
    let tables = Tables::default();
    for single in &expanded {
        let point = resolve::resolve(&loaded.file, &loaded.base_dir, &tables, single, ov)?;
        let inputs = output::inputs(&point);
        let key = points::key(&inputs);
        if !out.iter().any(|p| p.key == key) {
            out.push(Planned { point, inputs, key });
        }
    }
    Ok(out)
}

/// The output directory: `--out`, else `output.dir`, else `out/<file stem>`.
fn out_dir(loaded: &Loaded, out: &Option<PathBuf>) -> PathBuf {
    out.clone()
        .or_else(|| loaded.run.output.dir.as_ref().map(PathBuf::from))
        .unwrap_or_else(|| Path::new("out").join(stem(&loaded.file)))
}

/// The run file's name without directory and extension.
pub fn stem(file: &Path) -> String {
    file.file_stem()
        .map_or_else(|| "run".to_string(), |s| s.to_string_lossy().into_owned())
}

/// `resolved.toml`: the run with its defaults, provenance and every point's key and inputs.
fn resolved_text(
    loaded: &Loaded,
    dir: &Path,
    plan: &[Planned],
    ov: Overrides,
) -> Result<String, CliError> {
    let mut run: RunFile = resolve::with_defaults(loaded);
    run.output.dir = Some(dir.to_string_lossy().into_owned());
    run.deltac = Some(Provenance {
        version: env!("CARGO_PKG_VERSION").to_string(),
        source: stem(&loaded.file),
        base_dir: loaded.base_dir.to_string_lossy().into_owned(),
        shells_count: ov.shells_count,
        shells_safety: ov.shells_safety,
    });
    run.points = Some(
        plan.iter()
            .map(|p| {
                let mut t = toml::Table::new();
                t.insert("key".into(), toml::Value::String(p.key.clone()));
                for (k, v) in p.inputs.iter() {
                    let value = match v {
                        Scalar::Null => continue,
                        Scalar::Num(x) => toml::Value::Float(*x),
                        Scalar::Int(n) => toml::Value::Integer(*n as i64),
                        Scalar::Text(s) => toml::Value::String(s.clone()),
                    };
                    t.insert(k.to_string(), value);
                }
                t
            })
            .collect(),
    );
    toml::to_string(&run).map_err(|e| CliError::output(dir.join("resolved.toml"), e))
}

/// `deltac run FILE`.
pub fn run(file: &Path, opts: &RunOptions) -> Result<RunSummary, CliError> {
    run_loaded(&resolve::load(file)?, opts)
}

/// [`run`] of a run file already parsed (from a file or, in Python, from a dict).
pub fn run_loaded(loaded: &Loaded, opts: &RunOptions) -> Result<RunSummary, CliError> {
    let file = loaded.file.as_path();
    let dir = out_dir(loaded, &opts.out);
    let plan = plan(loaded, opts.overrides)?;
    // A run that fails must leave no results file: remove stale ones first.
    for name in ["results.json", "results.csv"] {
        let p = dir.join(name);
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| CliError::output(&p, e))?;
        }
    }
    write_atomic(
        &dir.join("resolved.toml"),
        resolved_text(loaded, &dir, &plan, opts.overrides)?.as_bytes(),
    )?;
    let figure = loaded.run.output.figure.unwrap_or(FigureKind::DeltaC);
    let with_traces = traces::needed(figure) && loaded.run.output.plots.unwrap_or(true);
    let mut todo = Vec::new();
    for (i, p) in plan.iter().enumerate() {
        // A stored point is reused unless the figure needs curves it was stored without.
        let stored = points::read(&dir, &p.key)?
            .is_some_and(|s| !with_traces || !s.traces.is_empty() || p.point.final_.is_none());
        if opts.shard.owns(i) && !stored {
            todo.push((i, p));
        }
    }
    let record_shells = loaded.run.output.record_shells.clone();
    let eval = Evaluator::new();
    let started = Instant::now();
    let ctx = Context {
        file: loaded.file.clone(),
    };
    let bar = progress::bar(todo.len(), &stem(file), opts.quiet);
    let work = || -> Vec<(usize, Result<(), CliError>)> {
        todo.par_iter()
            .map(|(i, p)| {
                let result = evaluate_point(
                    &eval,
                    &ctx,
                    *i,
                    p,
                    with_traces.then_some(figure),
                    record_shells.as_deref(),
                )
                .and_then(|stored| points::write(&dir, &stored));
                bar.inc(1);
                (*i, result)
            })
            .collect()
    };
    let results = match opts.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| CliError::Argument {
                flag: "--threads",
                value: n.to_string(),
                allowed: e.to_string(),
            })?
            .install(work),
        None => work(),
    };
    bar.finish_and_clear();
    let elapsed = started.elapsed();
    let failures: Vec<CliError> = results.into_iter().filter_map(|(_, r)| r.err()).collect();
    let more = failures.len().saturating_sub(1);
    if let Some(first) = failures.into_iter().next() {
        return Err(if more > 0 {
            CliError::Several {
                first: Box::new(first),
                more,
            }
        } else {
            first
        });
    }
    let evaluated = todo.len();
    if opts.shard != Shard::WHOLE {
        return Ok(RunSummary {
            dir,
            total: plan.len(),
            evaluated,
            complete: false,
            elapsed,
            figures: Vec::new(),
        });
    }
    let figures = assemble(&dir, !opts.no_plots)?;
    Ok(RunSummary {
        dir,
        total: plan.len(),
        evaluated,
        complete: true,
        elapsed,
        figures,
    })
}

/// Every point of a loaded run evaluated in memory, in sweep order, each with every column
/// (as the points of `results.json`), on the current rayon pool. Nothing is written.
///
/// # Errors
/// The first invalid input or failed point, as `deltac run` reports it.
pub fn records(loaded: &Loaded, ov: Overrides) -> Result<Vec<Record>, CliError> {
    let plan = plan(loaded, ov)?;
    let ctx = Context {
        file: loaded.file.clone(),
    };
    let eval = Evaluator::new();
    plan.par_iter()
        .enumerate()
        .map(|(i, p)| {
            evaluate_point(&eval, &ctx, i, p, None, None).map(|s| output::full_record(&s.record))
        })
        .collect()
}

/// Evaluates one planned point, with the curves a figure of `kind` draws when given.
pub(crate) fn evaluate_point(
    eval: &Evaluator,
    ctx: &Context,
    index: usize,
    planned: &Planned,
    kind: Option<FigureKind>,
    record_shells: Option<&[u64]>,
) -> Result<StoredPoint, CliError> {
    let mut point = planned.point.clone();
    if let (Some(FigureKind::ShellExample), Some(s)) = (kind, point.shells.as_mut()) {
        s.record_shells = traces::recorded_shells(record_shells, s.count);
        s.energy_interval = traces::EXAMPLE_SAMPLE_INTERVAL;
    }
    let out = evaluate::outcome(eval, ctx, index, &point)?;
    let record = evaluate::record(ctx, index, &out, planned.inputs.clone())?;
    let traces = match kind {
        Some(kind) => traces::traces(eval, ctx, index, &point, &out, kind)?,
        None => traces::Traces::new(),
    };
    Ok(StoredPoint {
        key: planned.key.clone(),
        record,
        traces,
    })
}

/// `deltac collect DIR`: merge the point files listed in `DIR/resolved.toml` into results.
pub fn collect(dir: &Path, plots: bool) -> Result<Vec<PathBuf>, CliError> {
    assemble(dir, plots)
}

/// Read `resolved.toml` and every point file; write results (and the figure).
fn assemble(dir: &Path, plots: bool) -> Result<Vec<PathBuf>, CliError> {
    let loaded = resolve::load(&dir.join("resolved.toml"))?;
    let listed = loaded.run.points.clone().unwrap_or_default();
    let mut records = Vec::with_capacity(listed.len());
    let mut curves = Vec::with_capacity(listed.len());
    let mut missing = Vec::new();
    for (i, t) in listed.iter().enumerate() {
        let key = t.get("key").and_then(|k| k.as_str()).unwrap_or_default();
        match points::read(dir, key)? {
            Some(p) => {
                records.push(p.record);
                curves.push(p.traces);
            }
            None => missing.push((i, key.to_string())),
        }
    }
    if let Some((i, key)) = missing.first() {
        return Err(CliError::output(
            dir.join("points"),
            format!(
                "{} of {} points not computed yet (first: point {i}, {key}.json); run the missing shards",
                missing.len(),
                listed.len()
            ),
        ));
    }
    let mut run = loaded.run.clone();
    run.points = None;
    let run_json = serde_json::to_value(&run).map_err(|e| CliError::output(dir, e))?;
    output::write_results(dir, &run_json, &records)?;
    let name = run
        .deltac
        .as_ref()
        .map_or_else(|| "figure".to_string(), |p| p.source.clone());
    if let Some(table) = figures::table_csv(&loaded, &records) {
        let path = dir.join(format!("{name}.csv"));
        write_atomic(&path, table.as_bytes())?;
        return Ok(vec![path]);
    }
    if !(plots && run.output.plots.unwrap_or(true)) {
        return Ok(Vec::new());
    }
    let Some(panels) = figures::panels(&loaded, &records, &curves)? else {
        return Ok(Vec::new());
    };
    let title = run.output.title.clone().unwrap_or_default();
    plot::render(&dir.join(&name), &title, &panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The command-line overrides a `resolved.toml` was written with.
    fn overrides_of(loaded: &Loaded) -> Overrides {
        loaded
            .run
            .deltac
            .as_ref()
            .map_or_else(Overrides::default, |p| Overrides {
                shells_count: p.shells_count,
                shells_safety: p.shells_safety,
            })
    }

    #[test]
    fn resolved_toml_plans_the_same_points_as_its_source() {
        // `collect` and the figures re-plan from resolved.toml: it must give the same keys.
        let file =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../runs/fig_results_realistic.toml");
        let loaded = resolve::load(&file).unwrap();
        let ov = Overrides {
            shells_count: Some(100),
            shells_safety: Some(1e-2),
        };
        let original = plan(&loaded, ov).unwrap();
        let dir = std::env::temp_dir().join(format!("deltac-unit-resolved-{}", std::process::id()));
        let text = resolved_text(&loaded, &dir, &original, ov).unwrap();
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("resolved.toml");
        std::fs::write(&path, text).unwrap();
        let again = resolve::load(&path).unwrap();
        let replanned = plan(&again, overrides_of(&again)).unwrap();
        let keys = |p: &[Planned]| p.iter().map(|q| q.key.clone()).collect::<Vec<_>>();
        assert_eq!(keys(&replanned), keys(&original));
        assert_eq!(original.len(), 60); // 5 zipped (M, M_f) × 12 z_c (fig_results_realistic)
        let listed = again.run.points.as_ref().map_or(0, Vec::len);
        assert_eq!(listed, 60);
    }
}
