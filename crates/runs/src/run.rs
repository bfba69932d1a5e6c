//! `deltac run` and `deltac collect`: plan, evaluate missing points, assemble results.
//!
//! The store's promises (see docs/cli.md): a directory belongs to one run file (`.lock` for
//! writers, the run file's path and run id in `resolved.toml`); a point is reused only when its
//! file passes [`points::validate`]; results of a rejected run or a failed collect are removed
//! before anything is validated; `results.json`, `results.csv` and the figure are written
//! under a `results.incomplete` marker that is removed once all of them are in place.

use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use deltac::Evaluator;

use crate::atomic::{clean_temporaries, create_new, write_atomic};
use crate::error::CliError;
use crate::evaluate::{self, Context};
use crate::lock::{Lock, Purpose};
use crate::output::{self, Record};
use crate::points::{self, Found, Shard, StoredPoint};
use crate::resolve::{self, Loaded, Overrides, Point, Tables};
use crate::results::{JSON_POINTS, Results};
use crate::schema::{FigureKind, Provenance, RunFile};
use crate::store::{Appender, Store};
use crate::sweep::{Sweep, SweepError};
use crate::{convergence, figures, plot, progress, schedule, traces};

/// Options of `deltac run`.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// `--out`: overrides `output.dir`.
    pub out: Option<PathBuf>,
    /// `--shard K/N`.
    pub shard: Shard,
    /// `--threads`: rayon threads (default: all cores; at most the cores there are).
    pub threads: Option<usize>,
    /// `--shells-count`, `--shells-safety`.
    pub overrides: Overrides,
    /// `--no-plots`.
    pub no_plots: bool,
    /// `--quiet`: no progress bar.
    pub quiet: bool,
    /// `--max-cost`: the most estimated CPU seconds of shell runs a run may start (default
    /// [`schedule::DEFAULT_MAX_COST`]); bounds the run, changes no point.
    pub max_cost: Option<f64>,
    /// Write `results.json` whatever `output.json` and the size say (`deltac.run` in Python
    /// returns its points).
    pub json: bool,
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
    /// Companion points (convergence estimates) evaluated now.
    pub companions: usize,
    /// Of those, points whose stored file failed validation (each named on stderr).
    pub recomputed: usize,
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
    /// [`points::key`] of the inputs and data files.
    pub key: String,
}

/// Points planned per parallel task.
const PLAN_CHUNK: usize = 4096;

/// The distinct points of a run, in sweep order, as positions in its [`Sweep`] with their
/// keys: about 16 bytes a point. [`Plan::planned`] resolves one again (tables are cached).
#[derive(Debug)]
pub struct Plan {
    sweep: Sweep,
    file: PathBuf,
    base_dir: PathBuf,
    tables: Tables,
    ov: Overrides,
    /// (position in the sweep, key) of each distinct point.
    entries: Vec<(usize, u64)>,
}

/// A sweep error as one line naming the key.
fn sweep_error(file: &Path, e: SweepError) -> CliError {
    let key = if e.key == "sweep" {
        "sweep".to_string()
    } else {
        format!("sweep.zip ({})", e.key)
    };
    CliError::Invalid {
        file: file.to_path_buf(),
        key,
        value: "list".to_string(),
        allowed: e.reason,
    }
}

impl Plan {
    /// Check `[output]`, the sweep's structure, every value of every list (one probe point
    /// per value), the point count, then every point; duplicates (after dropping keys that do
    /// not apply) are kept once, at their first position.
    ///
    /// # Errors
    /// The first invalid key or point in sweep order.
    pub fn new(loaded: &Loaded, ov: Overrides) -> Result<Plan, CliError> {
        output::check_output(loaded)?;
        let file = loaded.file.clone();
        let sweep = Sweep::new(&loaded.run).map_err(|e| sweep_error(&file, e))?;
        let tables = Tables::default();
        let base_dir = loaded.base_dir.clone();
        for probe in sweep.probes() {
            resolve::resolve(&file, &base_dir, &tables, &probe, ov)?;
        }
        let total = sweep.count().map_err(|e| sweep_error(&file, e))?;
        let chunks: Vec<Result<Vec<(usize, u64)>, CliError>> = (0..total.div_ceil(PLAN_CHUNK))
            .into_par_iter()
            .map(|c| {
                (c * PLAN_CHUNK..total.min((c + 1) * PLAN_CHUNK))
                    .map(|n| {
                        let point =
                            resolve::resolve(&file, &base_dir, &tables, &sweep.point(n), ov)?;
                        let inputs = output::inputs(&point);
                        Ok((
                            n,
                            points::key_hash(points::PHYSICS, &inputs, &point.files.contents),
                        ))
                    })
                    .collect()
            })
            .collect();
        let mut seen = HashSet::with_capacity(total);
        let mut entries = Vec::with_capacity(total);
        for chunk in chunks {
            entries.extend(chunk?.into_iter().filter(|(_, h)| seen.insert(*h)));
        }
        Ok(Plan {
            sweep,
            file,
            base_dir,
            tables,
            ov,
            entries,
        })
    }

    /// Number of distinct points.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the plan has no point (never: a sweep has at least one).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The key of point `j`.
    pub fn key(&self, j: usize) -> String {
        format!("{:016x}", self.entries[j].1)
    }

    /// The key of point `j` as a number.
    fn hash(&self, j: usize) -> u64 {
        self.entries[j].1
    }

    /// Point `j`, resolved.
    ///
    /// # Errors
    /// A data file that changed since planning.
    pub fn planned(&self, j: usize) -> Result<Planned, CliError> {
        let point = resolve::resolve(
            &self.file,
            &self.base_dir,
            &self.tables,
            &self.sweep.point(self.entries[j].0),
            self.ov,
        )?;
        let inputs = output::inputs(&point);
        let key = points::key(&inputs, &point.files.contents);
        if key != self.key(j) {
            return Err(CliError::Output {
                path: self.file.clone(),
                message: format!("point {j}: its inputs changed while the run was planned"),
            });
        }
        Ok(Planned { point, inputs, key })
    }

    /// FNV-1a/64 of the run file's path and every key, in order (see [`Provenance::run_id`]).
    fn run_id(&self, file: &str) -> String {
        let mut text = format!("{file}\n");
        for (_, k) in &self.entries {
            let _ = writeln!(text, "{k:016x}");
        }
        format!("{:016x}", crate::hash::fnv1a64(text.as_bytes()))
    }
}

/// Every point of a loaded run file, resolved (see [`Plan::new`]).
///
/// # Errors
/// As [`Plan::new`].
pub fn plan(loaded: &Loaded, ov: Overrides) -> Result<Vec<Planned>, CliError> {
    let plan = Plan::new(loaded, ov)?;
    (0..plan.len()).map(|j| plan.planned(j)).collect()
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

/// The run file as recorded in `resolved.toml`: its absolute path where it exists.
fn identity(file: &Path) -> String {
    file.canonicalize()
        .unwrap_or_else(|_| file.to_path_buf())
        .to_string_lossy()
        .into_owned()
}

/// The comment that opens `resolved.toml`: what it is, and the units a reader cannot guess.
const RESOLVED_HEADER: &str = "\
# Written by deltac: the run file with every default made explicit, and its points.
# Units: masses in M_sun/h, lengths in Mpc/h, k in h/Mpc. shells.inner_radius is the
# reflecting sphere r_in as a fraction of X_c, the outer shell's radius when the centre
# collapses (App. C; docs/cli.md's [shells] table); the safety factors are dimensionless.

";

/// `resolved.toml`: the run with its defaults (`output.plots` and `output.json` false above
/// [`JSON_POINTS`] points unless set), its provenance and its point count and run id.
fn resolved_text(
    loaded: &Loaded,
    dir: &Path,
    plan: &Plan,
    ov: Overrides,
) -> Result<String, CliError> {
    let path = dir.join("resolved.toml");
    let mut run: RunFile = resolve::with_defaults(loaded);
    run.output.dir = Some(dir.to_string_lossy().into_owned());
    let file = identity(&loaded.file);
    run.deltac = Some(Provenance {
        version: env!("CARGO_PKG_VERSION").to_string(),
        source: stem(&loaded.file),
        base_dir: loaded.base_dir.to_string_lossy().into_owned(),
        shells_count: ov.shells_count,
        shells_safety: ov.shells_safety,
        run_id: Some(plan.run_id(&file)),
        file: Some(file),
        points: Some(plan.len() as u64),
    });
    run.points = None;
    let bulk = plan.len() > JSON_POINTS;
    run.output.plots.get_or_insert(!bulk);
    run.output.json.get_or_insert(!bulk);
    let mut text = String::from(RESOLVED_HEADER);
    text += &toml::to_string(&run).map_err(|e| CliError::output(&path, e))?;
    Ok(text)
}

/// The parsed `resolved.toml` of `dir`, `None` if there is none.
fn existing(dir: &Path) -> Result<Option<Loaded>, CliError> {
    let path = dir.join("resolved.toml");
    match std::fs::symlink_metadata(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        _ => resolve::load(&path).map(Some),
    }
}

/// Names that mark a directory as deltac's: a run's files, or a run's leftovers (a results
/// file without its run is a stale result, removed by the next run).
const RUN_DIRECTORY_MARKS: &[&str] = &[
    "resolved.toml",
    "points",
    ".lock",
    "results.incomplete",
    "shards",
    "results.csv",
    "results.json",
    "results.parquet",
];

/// Refuse an output directory that is a file, or an existing directory with other files and
/// no mark of a deltac run (`--out /` or `--out ~`: a run writes `points/` and results there
/// and replaces its results set).
///
/// # Errors
/// [`CliError::Output`] naming the directory.
fn check_out_dir(dir: &Path) -> Result<(), CliError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotADirectory && dir.is_file() => {
            return Err(CliError::output(
                dir,
                "is a file, not a directory: give --out a new or empty directory",
            ));
        }
        // a path below a file, or one this process may not read: creating the directory
        // says which
        Err(_) => return Ok(()),
    };
    let names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    let ours = names
        .iter()
        .any(|n| RUN_DIRECTORY_MARKS.contains(&n.as_str()));
    if names.is_empty() || ours {
        return Ok(());
    }
    Err(CliError::output(
        dir,
        format!(
            "holds {} other file(s) and no deltac run (no resolved.toml or points/): give --out \
             a new or empty directory",
            names.len()
        ),
    ))
}

/// Refuse a directory that belongs to another run file than `file`.
fn check_owner(dir: &Path, resolved: Option<&Loaded>, file: &str) -> Result<(), CliError> {
    let owner = resolved
        .and_then(|l| l.run.deltac.as_ref())
        .and_then(|p| p.file.clone());
    match owner {
        Some(owner) if owner != file => Err(CliError::output(
            dir,
            format!(
                "holds the run of {owner}, not {file}: a directory belongs to one run file (use another --out)"
            ),
        )),
        _ => Ok(()),
    }
}

/// The results marker: present while a results set is incomplete.
const INCOMPLETE: &str = "results.incomplete";

/// The files of a results set of run files named `stems`.
fn results_files(dir: &Path, stems: &[String]) -> Vec<PathBuf> {
    let mut files = vec![
        dir.join("results.json"),
        dir.join("results.csv"),
        dir.join("results.parquet"),
    ];
    for s in stems {
        for ext in ["png", "svg", "csv"] {
            files.push(dir.join(format!("{s}.{ext}")));
        }
    }
    files
}

/// Remove the results set of `resolved` (the directory's `resolved.toml`) and of `stem`,
/// leaving the `results.incomplete` marker until every file is gone.
fn remove_results(dir: &Path, resolved: Option<&Loaded>, stem: &str) -> Result<(), CliError> {
    let mut stems = vec![stem.to_string()];
    if let Some(p) = resolved.and_then(|l| l.run.deltac.as_ref())
        && p.source != stem
    {
        stems.push(p.source.clone());
    }
    let files: Vec<PathBuf> = results_files(dir, &stems)
        .into_iter()
        .filter(|f| f.exists())
        .collect();
    let marker = dir.join(INCOMPLETE);
    if files.is_empty() {
        // a marker alone is what a run killed before its first results file leaves
        return match std::fs::remove_file(&marker) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(CliError::io(&marker, "removing the marker", &e))
            }
            _ => Ok(()),
        };
    }
    write_atomic(&marker, b"results are being removed\n")?;
    for f in files {
        match std::fs::remove_file(&f) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(CliError::io(&f, "removing the old results", &e));
            }
            _ => {}
        }
    }
    std::fs::remove_file(&marker).map_err(|e| CliError::io(&marker, "removing the marker", &e))
}

/// Refuse a thread count the machine cannot run.
fn check_threads(threads: Option<usize>) -> Result<(), CliError> {
    let Some(n) = threads else { return Ok(()) };
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    if (1..=cores).contains(&n) {
        Ok(())
    } else {
        Err(CliError::Argument {
            flag: "--threads",
            value: n.to_string(),
            allowed: format!("allowed 1 to {cores} (the cores of this machine)"),
        })
    }
}

/// `deltac run FILE`. A file that does not load still removes the results it had written
/// into its (default or `--out`) directory.
pub fn run(file: &Path, opts: &RunOptions) -> Result<RunSummary, CliError> {
    match resolve::load(file) {
        Ok(loaded) => run_loaded(&loaded, opts),
        Err(e) => {
            let dir = opts
                .out
                .clone()
                .unwrap_or_else(|| Path::new("out").join(stem(file)));
            if opts.shard == Shard::WHOLE
                && let Ok(Some(resolved)) = existing(&dir)
                && check_owner(&dir, Some(&resolved), &identity(file)).is_ok()
                && let Ok(_lock) = Lock::acquire(&dir)
            {
                remove_results(&dir, Some(&resolved), &stem(file))?;
            }
            Err(e)
        }
    }
}

/// A shard's record of the run it belongs to: `DIR/shards/K-of-N`, holding the run id.
fn shard_marker(dir: &Path, shard: Shard) -> PathBuf {
    dir.join("shards")
        .join(format!("{}-of-{}", shard.index, shard.count))
}

/// [`run`] of a run file already parsed (from a file or, in Python, from a dict).
pub fn run_loaded(loaded: &Loaded, opts: &RunOptions) -> Result<RunSummary, CliError> {
    run_loaded_with(loaded, opts, &Evaluator::new())
}

/// [`run_loaded`] with the library stages remembered by `eval` (`deltac reproduce` shares
/// one between its estimate and its runs, so that no ν solve is repeated).
pub fn run_loaded_with(
    loaded: &Loaded,
    opts: &RunOptions,
    eval: &Evaluator,
) -> Result<RunSummary, CliError> {
    check_threads(opts.threads)?;
    let file = loaded.file.as_path();
    let dir = out_dir(loaded, &opts.out);
    let whole = opts.shard == Shard::WHOLE;
    check_out_dir(&dir)?;
    // A shard plans before it takes the lock, which then covers only its setup (resolved.toml
    // and its shard record): shards of one run on one --out wait for each other's setup.
    let shard_plan = match whole {
        true => None,
        false => Some(Plan::new(loaded, opts.overrides)?),
    };
    let purpose = match whole {
        true => Purpose::Run,
        false => Purpose::ShardSetup,
    };
    let lock = Lock::acquire_for(&dir, purpose)?;
    let before = existing(&dir)?;
    let me = identity(file);
    check_owner(&dir, before.as_ref(), &me)?;
    clean_temporaries(&dir);
    clean_temporaries(&dir.join("points"));
    if whole {
        // a run that fails must leave no results: remove them before validating
        remove_results(&dir, before.as_ref(), &stem(file))?;
    }
    let plan = match shard_plan {
        Some(plan) => plan,
        None => Plan::new(loaded, opts.overrides)?,
    };
    let text = resolved_text(loaded, &dir, &plan, opts.overrides)?;
    let resolved_path = dir.join("resolved.toml");
    let run_id = plan.run_id(&me);
    if whole {
        write_atomic(&resolved_path, text.as_bytes())?;
        let shards = dir.join("shards");
        if shards.is_dir() {
            std::fs::remove_dir_all(&shards)
                .map_err(|e| CliError::io(&shards, "removing the shard records", &e))?;
        }
    } else {
        // the first shard owns resolved.toml; the others check they run the same points
        let mut theirs = before
            .as_ref()
            .and_then(|l| l.run.deltac.as_ref())
            .and_then(|p| p.run_id.clone());
        if before.is_none() && !create_new(&resolved_path, text.as_bytes())? {
            // another shard created it since we looked: compare with its run
            let now = existing(&dir)?;
            check_owner(&dir, now.as_ref(), &me)?;
            theirs = now
                .as_ref()
                .and_then(|l| l.run.deltac.as_ref())
                .and_then(|p| p.run_id.clone());
        }
        match theirs {
            Some(id) if id != run_id => {
                return Err(CliError::output(
                    &dir,
                    format!(
                        "holds shards of another version of {me} (run id {id}, this one {run_id}):                          collect or remove them first, or use another --out"
                    ),
                ));
            }
            _ => {}
        }
        write_atomic(
            &shard_marker(&dir, opts.shard),
            format!("{run_id}\n").as_bytes(),
        )?;
    }
    let resolved = resolve::parse(&resolved_path, &text, loaded.base_dir.clone())?;
    // shards share the directory: only whole runs keep the lock until their results are in
    let lock = if whole { Some(lock) } else { None };
    let figure = loaded.run.output.figure.unwrap_or(FigureKind::DeltaC);
    let with_traces = traces::needed(figure) && plots(loaded, plan.len());
    let ctx = Context {
        file: loaded.file.clone(),
        max_cost: opts.max_cost.unwrap_or(schedule::DEFAULT_MAX_COST),
    };
    let pool = match opts.threads {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| CliError::Argument {
                    flag: "--threads",
                    value: n.to_string(),
                    allowed: e.to_string(),
                })?,
        ),
        None => None,
    };
    let store = Store::open(&dir)?;
    let (todo, recomputed) = in_pool(pool.as_ref(), || {
        jobs(&plan, Some(&store), opts.shard, with_traces, eval)
    })?;
    drop(store);
    let threads = opts
        .threads
        .unwrap_or_else(rayon::current_num_threads)
        .max(1);
    let shell_runs = todo.iter().filter(|j| j.cost > 0.0).count();
    let total_cost: f64 = todo.iter().map(|j| j.cost).sum();
    schedule::check_cost(
        file,
        shell_runs,
        total_cost,
        opts.max_cost,
        threads,
        opts.quiet,
    )?;
    let record_shells = loaded.run.output.record_shells.clone();
    let started = Instant::now();
    let bar = progress::bar(todo.len(), &stem(file), opts.quiet);
    let appender = Appender::new(&dir);
    let early = std::sync::atomic::AtomicUsize::new(0);
    let work = || -> Vec<Result<(), CliError>> {
        schedule::costliest_first(
            &todo,
            |j| j.cost,
            |j| {
                let stored = match &j.companion {
                    None => plan.planned(j.index).and_then(|p| {
                        let kind = with_traces.then_some(figure);
                        let shells = record_shells.as_deref();
                        evaluate_point(eval, &ctx, j.index, &p, kind, shells)
                    }),
                    Some(c) => evaluate_companion(eval, &ctx, j.index, c),
                };
                if let Ok(p) = &stored
                    && j.companion.is_none()
                    && started_early_under_auto(&p.record)
                {
                    early.fetch_add(1, Ordering::Relaxed);
                }
                let result = stored.and_then(|stored| appender.append(&stored));
                bar.inc(1);
                result
            },
        )
    };
    let results = in_pool(pool.as_ref(), work);
    bar.finish_and_clear();
    appender.finish()?;
    let elapsed = started.elapsed();
    // failures in plan order (the jobs' order), whatever order they ran in
    let failures: Vec<CliError> = results.into_iter().filter_map(Result::err).collect();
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
    let early = early.into_inner();
    if early > 0 {
        eprintln!(
            "deltac: note: {early} shell point(s) started early (a = 10⁻³) under shells.start = \
             \"auto\": at their shells.count and shells.inner_radius the paper's t₀ does not \
             exist (the innermost shell does not reach the inner sphere before the outer \
             turn-around, or turns around inside it); the early start costs more steps (the estimate counted them; column \
             shell_start). Set shells.start = \"t0\" to refuse such points instead"
        );
    }
    let evaluated = todo.iter().filter(|j| j.companion.is_none()).count();
    let companions = todo.len() - evaluated;
    let figures = if whole {
        let figures = assemble(&dir, &resolved, &plan, !opts.no_plots, opts.json)?;
        Store::open(&dir)?.compact()?;
        figures
    } else {
        Vec::new()
    };
    drop(lock);
    Ok(RunSummary {
        dir,
        total: plan.len(),
        evaluated,
        companions,
        recomputed,
        complete: whole,
        elapsed,
        figures,
    })
}

/// What a run of `loaded` with `opts` would cost before it starts: the number of shell runs
/// to do (points and companions, of `opts.shard`; with `reuse`, skipping the valid points
/// stored in its output directory) and their expected CPU seconds ([`schedule::shell_seconds`]).
/// `deltac reproduce` sums it over its run files to check the cap once, before any runs;
/// `eval` remembers the profiles made on the way for the runs ([`run_loaded_with`]).
///
/// # Errors
/// The run file's points cannot be planned, or a stored point cannot be read.
pub fn estimate(
    loaded: &Loaded,
    opts: &RunOptions,
    reuse: bool,
    eval: &Evaluator,
) -> Result<(usize, f64), CliError> {
    let plan = Plan::new(loaded, opts.overrides)?;
    let figure = loaded.run.output.figure.unwrap_or(FigureKind::DeltaC);
    let with_traces = traces::needed(figure) && plots(loaded, plan.len());
    let dir = out_dir(loaded, &opts.out);
    let store = reuse.then(|| Store::open(&dir)).transpose()?;
    let (todo, _) = jobs(&plan, store.as_ref(), opts.shard, with_traces, eval)?;
    let runs = todo.iter().filter(|j| j.cost > 0.0).count();
    Ok((runs, todo.iter().map(|j| j.cost).sum()))
}

/// `f` on `pool` (`--threads`), else on the global pool.
fn in_pool<R: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> R + Send) -> R {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Whether a shell point's record says `auto` took the early start.
fn started_early_under_auto(rec: &Record) -> bool {
    rec.get("start_rule").csv() == "auto" && rec.get("shell_start").csv() == "early"
}

/// Whether a run draws its figure: `output.plots`, by default for runs of at most
/// [`JSON_POINTS`] points.
fn plots(loaded: &Loaded, points: usize) -> bool {
    loaded.run.output.plots.unwrap_or(points <= JSON_POINTS)
}

/// A point to evaluate: a planned point of the run (resolved again when it runs, so that a
/// sweep of 10⁶ points holds no 10⁶ resolved points), or a companion of one.
#[derive(Debug)]
struct Job {
    /// The plan position of the point (of the primary point, for a companion).
    index: usize,
    /// The companion; `None` for the plan's point `index`, which gets the figure's curves.
    companion: Option<Box<Planned>>,
    /// Expected CPU seconds of its shell runs (0 where none runs).
    cost: f64,
}

impl Planned {
    /// A point with its inputs record and key.
    pub fn of(point: Point) -> Planned {
        let inputs = output::inputs(&point);
        let key = points::key(&inputs, &point.files.contents);
        Planned { point, inputs, key }
    }
}

/// Whether the shell code will run for a point, as far as its cost is concerned.
#[derive(Debug, Clone, Copy)]
enum ShellPlan {
    /// It will, for these expected CPU seconds on this machine.
    Planned(f64),
    /// It did: the point is stored, its profile is made (a ν solve for peaks) only if a
    /// companion still has to run.
    Stored,
}

/// Whether the shell code will run for `point`: from its stored record when there is one,
/// else from the library at stage `profile` (remembered by `eval` for the evaluation).
/// `None` for no shell run, or where the profile cannot be made (the evaluation then reports
/// why).
fn shell_run(eval: &Evaluator, point: &Point, stored: Option<&Record>) -> Option<ShellPlan> {
    point.shells.as_ref()?;
    if let Some(rec) = stored {
        return (rec.get("method").csv() == "shells").then_some(ShellPlan::Stored);
    }
    shell_seconds(eval, point).map(ShellPlan::Planned)
}

/// The expected CPU seconds on this machine of `point`'s shell run, from the start it will
/// take (`Evaluator::shell_cost`: `auto` at N shells may fall back to the costly early
/// start); `None` where none runs or the profile cannot be made.
fn shell_seconds(eval: &Evaluator, point: &Point) -> Option<f64> {
    point.shells.as_ref()?;
    let cosmology = cosmo::Cosmology::new(point.cosmology).ok()?;
    let context = eval.context(&cosmology, point.z_c, point.seed).ok()?;
    let estimate = eval
        .shell_cost(&context, &evaluate::request(point))
        .ok()??;
    Some(schedule::seconds(&estimate))
}

/// A point of a shard, looked up in the store.
struct Owned {
    /// Its plan position.
    index: usize,
    /// The point, kept where its shell runs need a cost or companions.
    planned: Option<Box<Planned>>,
    /// Whether a valid stored point serves it.
    stored: bool,
    /// Whether its shell code runs.
    run: Option<ShellPlan>,
    /// Whether a stored point failed validation.
    invalid: bool,
}

/// What `shard` has to evaluate, with the number of stored points that failed validation:
/// its points without a valid stored row (and those stored without the curves the figure
/// needs), and the missing companions of its shell points (`convergence = "estimate"`),
/// each with its expected cost; every key once. The store is read in parallel chunks.
fn jobs(
    plan: &Plan,
    store: Option<&Store>,
    shard: Shard,
    with_traces: bool,
    eval: &Evaluator,
) -> Result<(Vec<Job>, usize), CliError> {
    let mine: Vec<usize> = (0..plan.len()).filter(|&j| shard.owns(j)).collect();
    let looked: Vec<Result<Vec<Owned>, CliError>> = mine
        .par_chunks(PLAN_CHUNK)
        .map(|chunk| {
            chunk
                .iter()
                .map(|&index| {
                    let p = plan.planned(index)?;
                    let (found, invalid) = stored_point(store, &p)?;
                    // a stored point is reused unless the figure needs curves it lacks
                    let stored = found.filter(|s| {
                        !with_traces || !s.traces.is_empty() || p.point.final_.is_none()
                    });
                    let run = shell_run(eval, &p.point, stored.as_ref().map(|s| &s.record));
                    Ok(Owned {
                        index,
                        planned: run.is_some().then(|| Box::new(p)),
                        stored: stored.is_some(),
                        run,
                        invalid,
                    })
                })
                .collect()
        })
        .collect();
    let mut owned = Vec::with_capacity(mine.len());
    for chunk in looked {
        owned.extend(chunk?);
    }
    drop(mine);
    let mut recomputed = owned.iter().filter(|o| o.invalid).count();
    // a companion that is a point of this shard is evaluated once, as that point
    let mut seen: HashSet<u64> = owned.iter().map(|o| plan.hash(o.index)).collect();
    let mut jobs = Vec::new();
    for o in owned {
        let cost = |point: &Point| shell_seconds(eval, point).unwrap_or(0.0);
        let Some(p) = o.planned else {
            if !o.stored {
                jobs.push(Job {
                    index: o.index,
                    companion: None,
                    cost: 0.0,
                });
            }
            continue;
        };
        if !o.stored {
            let refine = p
                .point
                .convergence
                .is_some_and(|c| c.mode == crate::schema::ConvergenceMode::Refine);
            // a refined point runs its first companions itself; its further rounds (up to
            // max_shells and min_safety) are not estimated (docs/cli.md)
            let factor = if refine { 2.0 } else { 1.0 };
            let own = match o.run {
                Some(ShellPlan::Planned(seconds)) => seconds,
                _ => 0.0,
            };
            jobs.push(Job {
                index: o.index,
                companion: None,
                cost: factor * own,
            });
        }
        for point in convergence::companions(&p.point).into_iter().flatten() {
            let c = Planned::of(point);
            let key = u64::from_str_radix(&c.key, 16).unwrap_or_default();
            if !seen.insert(key) {
                continue;
            }
            let (found, invalid) = stored_point(store, &c)?;
            recomputed += usize::from(invalid);
            if found.is_some() {
                continue;
            }
            jobs.push(Job {
                index: o.index,
                cost: cost(&c.point),
                companion: Some(Box::new(c)),
            });
        }
    }
    Ok((jobs, recomputed))
}

/// The valid stored point of `p` (none without a store), and whether a stored row of it
/// failed validation (reported: it is recomputed).
fn stored_point(
    store: Option<&Store>,
    p: &Planned,
) -> Result<(Option<StoredPoint>, bool), CliError> {
    let Some(store) = store else {
        return Ok((None, false));
    };
    Ok(match store.read(&p.key, &p.inputs)? {
        Found::Valid(s) => (Some(s), false),
        Found::Absent => (None, false),
        Found::Invalid(why) => {
            eprintln!("deltac: warning: {why}; recomputing it");
            (None, true)
        }
    })
}

/// Every planned point of a loaded run evaluated in memory with `eval`, in sweep order, each
/// with every column (as the points of `results.json`), on the current rayon pool. Nothing is
/// written. No point starts once `cancel` is set; the result is then `None`.
///
/// # Errors
/// The first failed point, as `deltac run` reports it.
pub fn records(
    loaded: &Loaded,
    plan: &[Planned],
    eval: &Evaluator,
    cancel: &AtomicBool,
) -> Result<Option<Vec<Record>>, CliError> {
    let ctx = Context {
        file: loaded.file.clone(),
        max_cost: schedule::DEFAULT_MAX_COST,
    };
    let records: Vec<Option<Record>> = plan
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            if cancel.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let mut rec = evaluate_point(eval, &ctx, i, p, None, None)?.record;
            let companions = match rec.get("method").csv().as_str() {
                "shells" => convergence::companions(&p.point),
                _ => None,
            };
            let companions = companions
                .map(|[a, b]| {
                    let [a, b] = [a, b].map(Planned::of);
                    let (a, b) = rayon::join(
                        || evaluate_companion(eval, &ctx, i, &a),
                        || evaluate_companion(eval, &ctx, i, &b),
                    );
                    Ok::<_, CliError>([a?.record, b?.record])
                })
                .transpose()?;
            with_estimate(&ctx.file, i, &p.point, &mut rec, companions.as_ref())?;
            Ok(Some(output::full_record(&rec)))
        })
        .collect::<Result<_, CliError>>()?;
    Ok(records.into_iter().collect())
}

/// The results record of `point` from its stored record `rec`: the convergence policy's
/// input columns and, for a shell point with companions (their records `companions`), the
/// estimate columns.
///
/// # Errors
/// A companion that does not fit the point (see `convergence::add_estimate`), naming it.
fn with_estimate(
    file: &Path,
    index: usize,
    point: &Point,
    rec: &mut Record,
    companions: Option<&[Record; 2]>,
) -> Result<(), CliError> {
    convergence::add_policy(rec, point);
    let (Some([fewer, larger]), Some(c)) = (companions, point.convergence) else {
        return Ok(());
    };
    convergence::add_estimate(rec, fewer, larger, c.tolerance).map_err(|message| {
        CliError::Physics {
            file: file.to_path_buf(),
            index,
            what: "convergence estimate".to_string(),
            message,
        }
    })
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
    let (out, record, seconds) =
        evaluate::evaluate(eval, ctx, index, &point, planned.inputs.clone())?;
    evaluate::warn_energy(ctx, index, &out);
    let traces = match kind {
        Some(kind) => traces::traces(eval, ctx, index, &point, &out, kind)?,
        None => traces::Traces::new(),
    };
    Ok(StoredPoint {
        key: planned.key.clone(),
        record,
        traces,
        seconds,
    })
}

/// Evaluates a companion point of point `index` (no curves, and no energy warning: its
/// drift is part of what the estimate measures).
fn evaluate_companion(
    eval: &Evaluator,
    ctx: &Context,
    index: usize,
    planned: &Planned,
) -> Result<StoredPoint, CliError> {
    let (_, record, seconds) =
        evaluate::evaluate(eval, ctx, index, &planned.point, planned.inputs.clone())?;
    Ok(StoredPoint {
        key: planned.key.clone(),
        record,
        traces: traces::Traces::new(),
        seconds,
    })
}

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

/// Point positions as ranges, `0-4, 9, 12-15`.
fn ranges(positions: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < positions.len() {
        let start = positions[i];
        while i + 1 < positions.len() && positions[i + 1] == positions[i] + 1 {
            i += 1;
        }
        out.push(if positions[i] == start {
            start.to_string()
        } else {
            format!("{start}-{}", positions[i])
        });
        i += 1;
    }
    out.join(", ")
}

/// `deltac collect DIR`: merge the stored points of `DIR/resolved.toml`'s plan into results.
///
/// The directory is locked; its old results are removed first; every shard marker must carry
/// the run id of `resolved.toml`; the points are planned again from `resolved.toml` and must
/// give its listed keys (else a data file or the physics changed since the run); every point
/// stored point must pass validation. The store's finished segments are then merged.
pub fn collect(dir: &Path, plots: bool) -> Result<Vec<PathBuf>, CliError> {
    let _lock = Lock::acquire(dir)?;
    let path = dir.join("resolved.toml");
    let loaded = resolve::load(&path)?;
    let stem = loaded
        .run
        .deltac
        .as_ref()
        .map_or_else(|| "figure".to_string(), |p| p.source.clone());
    remove_results(dir, Some(&loaded), &stem)?;
    let provenance = loaded.run.deltac.clone().unwrap_or_default();
    let (Some(count), Some(file)) = (provenance.points, provenance.file.as_deref()) else {
        return Err(CliError::output(
            &path,
            "records no point count (not written by this `deltac run`, or cut short); run the \
             run file again",
        ));
    };
    let run_id = provenance.run_id.clone();
    if let Ok(entries) = std::fs::read_dir(dir.join("shards")) {
        let mut foreign: Vec<String> = entries
            .filter_map(Result::ok)
            .filter(|e| {
                let id = std::fs::read_to_string(e.path()).unwrap_or_default();
                Some(id.trim()) != run_id.as_deref()
            })
            .map(|e| e.file_name().to_string_lossy().replace("-of-", "/"))
            .collect();
        foreign.sort();
        if !foreign.is_empty() {
            return Err(CliError::output(
                dir,
                format!(
                    "holds shards of different run files: shard(s) {} ran another run than resolved.toml (run id {});                      rerun them into this directory or collect each run in its own",
                    foreign.join(", "),
                    run_id.unwrap_or_default()
                ),
            ));
        }
    }
    let plan = Plan::new(&loaded, overrides_of(&loaded))?;
    if plan.len() as u64 != count {
        return Err(CliError::output(
            &path,
            format!(
                "records {count} points but its sweep has {}; rerun the run file",
                plan.len()
            ),
        ));
    }
    if Some(plan.run_id(file)) != run_id {
        return Err(CliError::output(
            &path,
            "its points are not what their inputs give now: a data file or the physics of \
             deltac changed since the run (or resolved.toml was edited); rerun the run file",
        ));
    }
    let figures = assemble(dir, &loaded, &plan, plots, false)?;
    Store::open(dir)?.compact()?;
    Ok(figures)
}

/// Points read from the store at once, in parallel, by [`assemble`].
const ASSEMBLY_BATCH: usize = 4096;

/// A point of the plan as the store holds it.
enum Stored {
    /// Its results record (with its estimate columns) and curves.
    Found(Record, traces::Traces),
    /// It (or a companion it needs) has no row.
    Missing,
    /// It (or a companion) failed validation: why.
    Invalid(String),
}

/// Point `j` of `plan` from `store`, with its estimate from its companions.
///
/// # Errors
/// An OS error reading the store, a data file changed since planning, or companions that do
/// not fit the point.
fn stored_result(
    store: &Store,
    loaded: &Loaded,
    plan: &Plan,
    j: usize,
) -> Result<Stored, CliError> {
    let p = plan.planned(j)?;
    let mut s = match store.read(&p.key, &p.inputs)? {
        Found::Valid(s) => s,
        Found::Absent => return Ok(Stored::Missing),
        Found::Invalid(why) => return Ok(Stored::Invalid(why)),
    };
    let companions = match s.record.get("method").csv().as_str() {
        "shells" => convergence::companions(&p.point),
        _ => None,
    };
    let needed = companions.is_some();
    let mut found = Vec::new();
    for c in companions.into_iter().flatten().map(Planned::of) {
        match store.read(&c.key, &c.inputs)? {
            Found::Valid(c) => found.push(c.record),
            Found::Absent => return Ok(Stored::Missing),
            Found::Invalid(why) => return Ok(Stored::Invalid(format!("companion: {why}"))),
        }
    }
    let companions: Option<[Record; 2]> = found.try_into().ok();
    if needed && companions.is_none() {
        return Ok(Stored::Missing);
    }
    with_estimate(
        &loaded.file,
        j,
        &p.point,
        &mut s.record,
        companions.as_ref(),
    )?;
    Ok(Stored::Found(s.record, s.traces))
}

/// Read every stored point of `plan` (validated) and write the results set of `loaded` (the
/// run's `resolved.toml`): the results files are streamed into temporaries while the points
/// are read, and moved into place under the `results.incomplete` marker once every point was
/// found. Only a figure keeps the records in memory. `json` writes `results.json` whatever
/// `output.json` says.
fn assemble(
    dir: &Path,
    loaded: &Loaded,
    plan: &Plan,
    plots: bool,
    json: bool,
) -> Result<Vec<PathBuf>, CliError> {
    let store = Store::open(dir)?;
    let mut run = loaded.run.clone();
    run.points = None;
    let run_json = serde_json::to_value(&run).map_err(|e| CliError::output(dir, e))?;
    let json = json || run.output.json.unwrap_or(plan.len() <= JSON_POINTS);
    let table = run.output.figure == Some(FigureKind::Table);
    let draw = plots && self::plots(loaded, plan.len());
    let keep = table || draw;
    let mut results = Some(Results::create(dir, &run_json, json)?);
    let mut records = Vec::new();
    let mut curves = Vec::new();
    let (mut missing, mut invalid) = (Vec::new(), Vec::new());
    for start in (0..plan.len()).step_by(ASSEMBLY_BATCH) {
        let end = plan.len().min(start + ASSEMBLY_BATCH);
        let batch: Vec<Result<Stored, CliError>> = (start..end)
            .into_par_iter()
            .map(|j| stored_result(&store, loaded, plan, j))
            .collect();
        for (j, found) in (start..end).zip(batch) {
            match found? {
                Stored::Missing => missing.push(j),
                Stored::Invalid(why) => invalid.push((j, why)),
                Stored::Found(_, _) if !missing.is_empty() || !invalid.is_empty() => {
                    // the results will not be written: only the scan for the message goes on
                    results = None;
                }
                Stored::Found(record, traces) => {
                    if let Some(r) = results.as_mut() {
                        r.push(&record)?;
                    }
                    if keep {
                        records.push(record);
                        curves.push(traces);
                    }
                }
            }
        }
    }
    missing.dedup();
    if !missing.is_empty() || !invalid.is_empty() {
        let mut msg = String::new();
        if !missing.is_empty() {
            let _ = write!(
                msg,
                "{} of {} points not computed yet: point(s) {}",
                missing.len(),
                plan.len(),
                ranges(&missing)
            );
        }
        if let Some((j, why)) = invalid.first() {
            let sep = if msg.is_empty() { "" } else { "; " };
            let positions: Vec<usize> = invalid.iter().map(|(j, _)| *j).collect();
            let _ = write!(
                msg,
                "{sep}{} stored point(s) invalid: point(s) {} (point {j}: {why})",
                invalid.len(),
                ranges(&positions)
            );
        }
        msg.push_str("; run the missing shards (or the run file) again");
        return Err(CliError::output(dir.join("points"), msg));
    }
    write_atomic(&dir.join(INCOMPLETE), b"results are being written\n")?;
    if let Some(r) = results {
        r.finish()?;
    }
    let name = run
        .deltac
        .as_ref()
        .map_or_else(|| "figure".to_string(), |p| p.source.clone());
    let figures = if let Some(table) = figures::table_csv(loaded, &records) {
        let path = dir.join(format!("{name}.csv"));
        write_atomic(&path, table.as_bytes())?;
        vec![path]
    } else if !draw {
        Vec::new()
    } else if let Some(panels) = figures::panels(loaded, &records, &curves)? {
        let title = run.output.title.clone().unwrap_or_default();
        plot::render(&dir.join(&name), &title, &panels)?
    } else {
        Vec::new()
    };
    let marker = dir.join(INCOMPLETE);
    std::fs::remove_file(&marker).map_err(|e| CliError::io(&marker, "removing the marker", &e))?;
    Ok(figures)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let text = resolved_text(&loaded, &dir, &Plan::new(&loaded, ov).unwrap(), ov).unwrap();
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("resolved.toml");
        std::fs::write(&path, text).unwrap();
        let again = resolve::load(&path).unwrap();
        let replanned = plan(&again, overrides_of(&again)).unwrap();
        let keys = |p: &[Planned]| p.iter().map(|q| q.key.clone()).collect::<Vec<_>>();
        assert_eq!(keys(&replanned), keys(&original));
        assert_eq!(original.len(), 60); // 5 zipped (M, M_f) × 12 z_c (fig_results_realistic)
        let recorded = again.run.deltac.as_ref().and_then(|p| p.points);
        assert_eq!(recorded, Some(60));
        // the sweep, not a table per point: the file does not grow with the points
        assert!(
            !std::fs::read_to_string(&path)
                .unwrap()
                .contains("[[points]]")
        );
    }

    #[test]
    fn missing_points_are_named_as_ranges() {
        assert_eq!(ranges(&[0, 1, 2, 3, 4, 9, 12, 13, 14, 15]), "0-4, 9, 12-15");
        assert_eq!(ranges(&[7]), "7");
    }
}
